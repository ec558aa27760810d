//! `fix rigid/small molecule`: each molecule a rigid body (doc `fix_rigid.rst`, LAMMPS
//! `src/RIGID/fix_rigid_small.cpp`), integrated as LAMMPS's `FixRigidSmall` integrates it.
//!
//! A body is the atoms of one molecule ID (`fix property/atom mol`) of the fix's group, owned by
//! the atom nearest the center of its bounding box (`create_bodies`), or a molecule `fix pour
//! mol ... rigid ID` inserts from the template of `mol ID` (`set_molecule`). At each run's setup
//! its mass, center of mass, inertia tensor (the spheres' own 2/5 m r^2 included), principal
//! axes (Jacobi rotations, smallest moment first; in 2d the z axis last), quaternion and the
//! atoms' body-frame displacements are computed from the atoms (`setup_bodies_static`), then its
//! velocity and angular momentum (`setup_bodies_dynamic`), and the forces and torques are summed
//! (`setup`). Each step: velocity-Verlet of the center of mass and the angular momentum, the
//! orientation by LAMMPS's Richardson iteration, the atoms' positions and velocities (and the
//! spheres' angular velocities) set from the body (`set_xv`, `set_v`); forces and torques summed
//! from the atoms' forces and their own torques after every `post_force` fix
//! (`compute_forces_and_torques`). In 2d the body stays in the plane (its own `enforce2d`).
//! Temperature computes lose the body's constrained degrees of freedom (`dof`), and the granular
//! pair styles and walls take the body's mass as the atom's in a contact (`mass_rigid`,
//! refreshed at each neighbor build). Every sum runs over the atoms in their order, as
//! LAMMPS's, so a run follows LAMMPS's to the bit.
//!
//! Not yet: `custom`, `langevin`, `infile`, `reinit no`, `gravity`, the thermostat and barostat
//! styles, `fix_modify bodyforces early`; the rigid bodies' share of the virial (the pressure
//! leaves it out), periodic bodies across a box change.

use crate::atoms::{ColumnId, V3};
use crate::engine::system::{NewMolecule, System};
use crate::error::{Diag, Result};
use crate::fix::{mask, ColumnSpec, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::molecule::Molecule;
use crate::pointers::Pointers;
use crate::rigid_math::{self as mx, Quat, Vec3, SINERTIA};
use crate::style::{Status, StyleInfo};
use std::collections::HashMap;
use std::sync::Arc;

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "rigid/small",
        status: Status::Partial,
        summary:
            "each molecule a rigid body: velocity-Verlet of its center of mass and angular momentum",
        usage: "fix ID group rigid/small molecule [mol template-ID]",
        notes:
            "bodies by molecule ID (`fix property/atom mol`) and from `fix pour mol ... rigid`; \
        LAMMPS's `FixRigidSmall` operation for operation (Jacobi principal axes, Richardson \
        quaternion update, set_xv/set_v, the spheres' spin from the body, 2d hook, the removed \
        degrees of freedom in temperature computes, the body mass in granular contacts); \
        `reinit yes` (the default). Not yet: `custom`, `langevin`, `infile`, `reinit no`, \
        `gravity`, `temp`/`iso`/... (rigid/n?t/small), the bodies' virial (pressure leaves it \
        out), f_ID",
    },
    create,
};

const TOLERANCE: f64 = 1.0e-6;

/// The per-atom column of the fix: the owner's atom ID (0: in no body), the displacement in the
/// body frame, the image flags relative to the body's (LAMMPS `xcmimage`, centred on 0), and
/// whether the atom is a sphere (LAMMPS `eflags & SPHERE`).
const W: usize = 8;
const TAG: usize = 0;
const DISP: usize = 1;
const XIMG: usize = 4;
const SPHERE: usize = 7;

/// One rigid body (LAMMPS `FixRigidSmall::Body`).
#[derive(Clone, Debug, Default, PartialEq)]
struct Body {
    /// the atom ID of the atom that owns it
    owner: i64,
    mass: f64,
    natoms: usize,
    xcm: Vec3,
    vcm: Vec3,
    fcm: Vec3,
    torque: Vec3,
    angmom: Vec3,
    omega: Vec3,
    inertia: Vec3,
    ex: Vec3,
    ey: Vec3,
    ez: Vec3,
    quat: Quat,
    xgc: Vec3,
    xgc_body: Vec3,
    /// the body's image flags (LAMMPS `image`, centred on 0)
    image: [i32; 3],
}

#[derive(Clone, Debug)]
pub(crate) struct RigidSmall {
    id: String,
    dimension: usize,
    /// the molecule IDs' column (`fix property/atom mol`)
    molcol: ColumnId,
    template: Option<Arc<Molecule>>,
    template_id: Option<String>,
    bodies: Vec<Body>,
    /// the body of each atom, -1 for none (LAMMPS `atom2body`), as of the last neighbor build
    atom2body: Vec<i32>,
    /// LAMMPS `extended`: some atom of a body is finite-size
    extended: bool,
    /// LAMMPS `setupflag`: the bodies have been set up by a run
    setupflag: bool,
    /// LAMMPS `nbody`
    nbody: usize,
    /// the bodies made when the fix was defined: (owner index, owner tag) per atom, applied to
    /// the column when it is registered ([`FixStyle::init_column`])
    initial: Vec<(usize, i64)>,
    gravity_warned: bool,
}

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    let a = f.args;
    sim.line("Fix rigid/small setup ...");
    match a.word(0, "a body style: molecule")? {
        "molecule" => {}
        "custom" => {
            return Err(Diag::new(
                "fix rigid/small custom is not supported yet (bodies by molecule ID only)",
            )
            .word("custom"))
        }
        _ => return Err(a.unknown_keyword(0, &["molecule"])),
    }
    let Some(molcol) = crate::fix::property_atom::molecule_column(sim) else {
        return Err(Diag::new(
            "fix rigid/small molecule needs molecule IDs: define 'fix ID all property/atom mol' first (LAMMPS: Fix rigid/small requires atom attribute molecule)",
        )
        .word("molecule"));
    };
    let mut template = None;
    let mut template_id = None;
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "mol" => {
                let mid = a.word(k + 1, "a molecule template ID")?;
                let m = sim.molecule(mid)?;
                let mut m = (*m).clone();
                m.compute_rigid().map_err(|e| e.word(mid))?;
                template = Some(Arc::new(m));
                template_id = Some(mid.to_string());
                k += 2;
            }
            "reinit" => {
                if !a.yes_no(k + 1, "reinit")? {
                    return Err(Diag::new(
                        "fix rigid/small reinit no is not supported yet (sable sets the bodies up again at each run, as reinit yes)",
                    )
                    .word(a.w[k + 1].text.clone()));
                }
                k += 2;
            }
            w @ ("langevin" | "infile" | "gravity" | "temp" | "iso" | "aniso" | "x" | "y"
            | "z" | "couple" | "dilate" | "tparam" | "pchain") => {
                return Err(Diag::new(format!(
                    "fix rigid/small keyword {w} is not supported yet (sable integrates NVE rigid bodies only)"
                ))
                .word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["mol", "reinit"])),
        }
    }
    let mut fix = RigidSmall {
        id: f.id.to_string(),
        dimension: sim.dimension(),
        molcol,
        template,
        template_id,
        bodies: Vec::new(),
        atom2body: Vec::new(),
        extended: false,
        setupflag: false,
        nbody: 0,
        initial: Vec::new(),
        gravity_warned: false,
    };
    let maxextent = fix.create_bodies(sim.sys(), f.groupbit)?;
    sim.line("  create bodies CPU = 0.000 seconds");
    let natoms = fix.initial.len();
    sim.line(&format!(
        "  {} rigid bodies with {} atoms\n  {} = max distance from body owner to body atom",
        fix.nbody,
        natoms,
        crate::printf::c_format("%.8g", maxextent).unwrap_or_default()
    ));
    Ok(Box::new(fix))
}

/// LAMMPS `Domain::unmap` with relative image flags.
/// The image counts of atom `i`, as the fix's column keeps them.
fn ximg(col: &[f64], i: usize) -> [f64; 3] {
    [
        col[i * W + XIMG],
        col[i * W + XIMG + 1],
        col[i * W + XIMG + 2],
    ]
}

fn unmap(x: &V3, img: [f64; 3], prd: &V3) -> Vec3 {
    [
        x.x + img[0] * prd.x,
        x.y + img[1] * prd.y,
        x.z + img[2] * prd.z,
    ]
}

impl RigidSmall {
    /// LAMMPS `create_bodies` (one process): the atoms of the group by molecule ID, each body
    /// owned by the atom nearest the center of its bounding box (the lower ID on a tie). Gives
    /// the largest distance from an owner to an atom of its body (or the template's).
    fn create_bodies(&mut self, sys: &System, groupbit: u32) -> Result<f64> {
        let atoms = &sys.atoms;
        let mol = atoms
            .column(self.molcol)
            .map(|c| c.data.clone())
            .unwrap_or_else(|| vec![0.0; atoms.len()]);
        let dom = sys.domain.as_ref();
        let prd = dom.map(|d| d.prd()).unwrap_or_else(V3::zeros);
        // the bodies in the order of their first atom (LAMMPS's hash order does not matter:
        // only the owners are kept)
        let mut index: HashMap<i64, usize> = HashMap::new();
        let mut members: Vec<Vec<usize>> = Vec::new();
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let id = mol[i] as i64;
            let m = *index.entry(id).or_insert_with(|| {
                members.push(Vec::new());
                members.len() - 1
            });
            members[m].push(i);
        }
        let img = |i: usize| {
            let im = atoms.image[i];
            [im[0] as f64, im[1] as f64, im[2] as f64]
        };
        let mut rsqfar: f64 = 0.0;
        let mut owner_of = vec![-1i64; atoms.len()];
        for list in &members {
            let xs: Vec<Vec3> = list
                .iter()
                .map(|&i| unmap(&atoms.x[i], img(i), &prd))
                .collect();
            let mut lo = [1.0e20f64; 3];
            let mut hi = [-1.0e20f64; 3];
            for x in &xs {
                for d in 0..3 {
                    lo[d] = lo[d].min(x[d]);
                    hi[d] = hi[d].max(x[d]);
                }
            }
            if lo == hi {
                return Err(Diag::new(format!(
                    "molecule {} is a single particle (or its atoms coincide): a rigid body needs two or more (LAMMPS: One or more rigid bodies are a single particle)",
                    mol[list[0]] as i64
                )));
            }
            let ctr = [
                0.5 * (lo[0] + hi[0]),
                0.5 * (lo[1] + hi[1]),
                0.5 * (lo[2] + hi[2]),
            ];
            let mut best = 0;
            let mut rsqclose = 1.0e20;
            for (n, x) in xs.iter().enumerate() {
                let (dx, dy, dz) = (x[0] - ctr[0], x[1] - ctr[1], x[2] - ctr[2]);
                let rsq = dx * dx + dy * dy + dz * dz;
                if rsq <= rsqclose {
                    if rsq == rsqclose && atoms.tag[list[n]] > atoms.tag[list[best]] {
                        continue;
                    }
                    best = n;
                    rsqclose = rsq;
                }
            }
            let xown = xs[best];
            for x in &xs {
                let (dx, dy, dz) = (x[0] - xown[0], x[1] - xown[1], x[2] - xown[2]);
                rsqfar = rsqfar.max(dx * dx + dy * dy + dz * dz);
            }
            for &i in list {
                owner_of[i] = atoms.tag[list[best]];
            }
        }
        self.initial = (0..atoms.len())
            .filter(|&i| owner_of[i] >= 0)
            .map(|i| (i, owner_of[i]))
            .collect();
        // the bodies in the order of their owners among the atoms (LAMMPS `body[]`)
        self.bodies = (0..atoms.len())
            .filter(|&i| owner_of[i] == atoms.tag[i])
            .map(|i| Body {
                owner: atoms.tag[i],
                ..Default::default()
            })
            .collect();
        self.nbody = self.bodies.len();
        let mut maxextent = rsqfar.sqrt();
        if let Some(m) = &self.template {
            maxextent = maxextent.max(m.maxextent);
        }
        Ok(maxextent)
    }

    /// LAMMPS `reset_atom2body`: each atom's body by its owner's ID.
    fn reset_atom2body(&mut self, sys: &System, col: &[f64]) -> Result<()> {
        let atoms = &sys.atoms;
        let by_owner: HashMap<i64, usize> = self
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| (body.owner, b))
            .collect();
        self.atom2body.clear();
        self.atom2body.resize(atoms.len(), -1);
        for i in 0..atoms.len() {
            let t = col[i * W + TAG] as i64;
            if t != 0 {
                match by_owner.get(&t) {
                    Some(&b) => self.atom2body[i] = b as i32,
                    None => {
                        return Err(Diag::new(format!(
                            "rigid body atoms {} {} missing: the atom that owns the body is gone (lost through a wall or deleted) (LAMMPS: Rigid body atoms missing)",
                            atoms.tag[i], t
                        ))
                        .at_step(sys.step))
                    }
                }
            }
        }
        Ok(())
    }

    /// LAMMPS `pre_neighbor`: each body's center of mass back into the periodic box, the atoms'
    /// bodies, and their image flags relative to their body's (`image_shift`).
    fn pre_neighbor_bodies(&mut self, sys: &mut System, col: &mut [f64]) -> Result<()> {
        let dom = sys.domain()?.clone();
        for b in &mut self.bodies {
            let mut x = V3::new(b.xcm[0], b.xcm[1], b.xcm[2]);
            dom.remap(&mut x, &mut b.image);
            b.xcm = [x.x, x.y, x.z];
        }
        self.reset_atom2body(sys, col)?;
        for i in 0..sys.atoms.len() {
            let b = self.atom2body[i];
            if b < 0 {
                continue;
            }
            let bi = self.bodies[b as usize].image;
            for d in 0..3 {
                col[i * W + XIMG + d] = (sys.atoms.image[i][d] - bi[d]) as f64;
            }
        }
        Ok(())
    }

    /// The mass each atom has in a contact (LAMMPS `mass_rigid`, as the pair styles refresh it
    /// at a neighbor build).
    fn refresh_mass_rigid(&self, sys: &mut System) {
        let n = sys.atoms.len();
        let mut m = sys.atoms.rmass.clone();
        for (i, mi) in m.iter_mut().enumerate().take(n) {
            let b = self.atom2body[i];
            if b >= 0 && self.bodies[b as usize].mass > 0.0 {
                *mi = self.bodies[b as usize].mass;
            }
        }
        sys.mass_rigid = m;
    }

    /// LAMMPS `setup_bodies_static`.
    fn setup_bodies_static(&mut self, sys: &mut System, col: &mut [f64]) -> Result<()> {
        let n = sys.atoms.len();
        let dom = sys.domain()?.clone();
        let prd = dom.prd();
        // extended: a finite-size atom in a body, or a template with diameters
        let mut extended = false;
        for i in 0..n {
            if col[i * W + TAG] != 0.0 && sys.atoms.radius[i] > 0.0 {
                extended = true;
            }
        }
        if self.template.as_ref().is_some_and(|m| m.radius.is_some()) {
            extended = true;
        }
        self.extended = extended;
        if extended {
            for i in 0..n {
                col[i * W + SPHERE] = 0.0;
                if col[i * W + TAG] == 0.0 {
                    continue;
                }
                if sys.atoms.radius[i] > 0.0 {
                    col[i * W + SPHERE] = 1.0;
                }
            }
        }
        // xcmimage = the true image flags
        for i in 0..n {
            for d in 0..3 {
                col[i * W + XIMG + d] = sys.atoms.image[i][d] as f64;
            }
        }
        self.reset_atom2body(sys, col)?;
        for b in &mut self.bodies {
            b.xcm = [0.0; 3];
            b.xgc = [0.0; 3];
            b.mass = 0.0;
            b.natoms = 0;
        }
        for i in 0..n {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &mut self.bodies[bi as usize];
            let massone = sys.atoms.rmass[i];
            let u = unmap(&sys.atoms.x[i], ximg(col, i), &prd);
            b.xcm[0] += u[0] * massone;
            b.xcm[1] += u[1] * massone;
            b.xcm[2] += u[2] * massone;
            b.xgc[0] += u[0];
            b.xgc[1] += u[1];
            b.xgc[2] += u[2];
            b.mass += massone;
            b.natoms += 1;
        }
        for b in &mut self.bodies {
            for d in 0..3 {
                b.xcm[d] /= b.mass;
            }
            for d in 0..3 {
                b.xgc[d] /= b.natoms as f64;
            }
            b.vcm = [0.0; 3];
            b.angmom = [0.0; 3];
            b.image = [0; 3];
        }
        self.pre_neighbor_bodies(sys, col)?;
        // the inertia tensor about the center of mass
        let nb = self.bodies.len();
        let mut itensor = vec![[0.0f64; 6]; nb];
        for i in 0..n {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &self.bodies[bi as usize];
            let u = unmap(&sys.atoms.x[i], ximg(col, i), &prd);
            let (dx, dy, dz) = (u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]);
            let m = sys.atoms.rmass[i];
            let t = &mut itensor[bi as usize];
            t[0] += m * (dy * dy + dz * dz);
            t[1] += m * (dx * dx + dz * dz);
            t[2] += m * (dx * dx + dy * dy);
            t[3] -= m * dy * dz;
            t[4] -= m * dx * dz;
            t[5] -= m * dx * dy;
        }
        if extended {
            for i in 0..n {
                let bi = self.atom2body[i];
                if bi < 0 || col[i * W + SPHERE] == 0.0 {
                    continue;
                }
                let (m, r) = (sys.atoms.rmass[i], sys.atoms.radius[i]);
                let t = &mut itensor[bi as usize];
                t[0] += SINERTIA * m * r * r;
                t[1] += SINERTIA * m * r * r;
                t[2] += SINERTIA * m * r * r;
            }
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            let it = itensor[k];
            let (inertia, ex, ey, ez) =
                mx::principal_axes(&it, mx::Sort::Increasing, self.dimension == 2).ok_or_else(
                    || {
                        Diag::new("insufficient Jacobi rotations for a rigid body (LAMMPS: Insufficient Jacobi rotations for rigid body)")
                    },
                )?;
            b.inertia = inertia;
            b.ex = ex;
            b.ey = ey;
            b.ez = ez;
            b.quat = mx::exyz_to_q(&ex, &ey, &ez);
            let mut delta = V3::new(
                b.xgc[0] - b.xcm[0],
                b.xgc[1] - b.xcm[1],
                b.xgc[2] - b.xcm[2],
            );
            dom.minimum_image(&mut delta);
            let delta = [delta.x, delta.y, delta.z];
            b.xgc_body = mx::transpose_matvec_cols(&ex, &ey, &ez, &delta);
            b.xgc = [
                b.xcm[0] + delta[0],
                b.xcm[1] + delta[1],
                b.xcm[2] + delta[2],
            ];
        }
        // displacements in the body frame
        for i in 0..n {
            let bi = self.atom2body[i];
            if bi < 0 {
                for d in 0..3 {
                    col[i * W + DISP + d] = 0.0;
                }
                continue;
            }
            let b = &self.bodies[bi as usize];
            let u = unmap(&sys.atoms.x[i], ximg(col, i), &prd);
            let delta = [u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]];
            let dsp = mx::transpose_matvec_cols(&b.ex, &b.ey, &b.ez, &delta);
            col[i * W + DISP..i * W + DISP + 3].copy_from_slice(&dsp);
        }
        // the principal moments again from the displacements: LAMMPS's check
        let mut itensor = vec![[0.0f64; 6]; nb];
        for i in 0..n {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let d = &col[i * W + DISP..i * W + DISP + 3];
            let m = sys.atoms.rmass[i];
            let t = &mut itensor[bi as usize];
            t[0] += m * (d[1] * d[1] + d[2] * d[2]);
            t[1] += m * (d[0] * d[0] + d[2] * d[2]);
            t[2] += m * (d[0] * d[0] + d[1] * d[1]);
            t[3] -= m * d[1] * d[2];
            t[4] -= m * d[0] * d[2];
            t[5] -= m * d[0] * d[1];
            if extended && col[i * W + SPHERE] != 0.0 {
                let r = sys.atoms.radius[i];
                t[0] += SINERTIA * m * r * r;
                t[1] += SINERTIA * m * r * r;
                t[2] += SINERTIA * m * r * r;
            }
        }
        for (k, b) in self.bodies.iter().enumerate() {
            let t = itensor[k];
            let bad = (0..3).any(|d| {
                if b.inertia[d] == 0.0 {
                    t[d].abs() > TOLERANCE
                } else {
                    ((t[d] - b.inertia[d]) / b.inertia[d]).abs() > TOLERANCE
                }
            });
            let norm = (b.inertia[0] + b.inertia[1] + b.inertia[2]) / 3.0;
            if bad || (3..6).any(|d| (t[d] / norm).abs() > TOLERANCE) {
                return Err(Diag::new(format!(
                    "fix {}: bad principal moments of the body owned by atom {} (LAMMPS: Fix rigid/small: Bad principal moments)",
                    self.id, b.owner
                )));
            }
        }
        Ok(())
    }

    /// LAMMPS `setup_bodies_dynamic`: each body's velocity and angular momentum from its atoms'.
    fn setup_bodies_dynamic(&mut self, sys: &System, col: &[f64]) -> Result<()> {
        let dom = sys.domain()?;
        let prd = dom.prd();
        let atoms = &sys.atoms;
        for b in &mut self.bodies {
            b.vcm = [0.0; 3];
            b.angmom = [0.0; 3];
        }
        for i in 0..atoms.len() {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &mut self.bodies[bi as usize];
            let m = atoms.rmass[i];
            let v = atoms.v[i];
            b.vcm[0] += v.x * m;
            b.vcm[1] += v.y * m;
            b.vcm[2] += v.z * m;
            let u = unmap(&atoms.x[i], ximg(col, i), &prd);
            let (dx, dy, dz) = (u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]);
            b.angmom[0] += dy * m * v.z - dz * m * v.y;
            b.angmom[1] += dz * m * v.x - dx * m * v.z;
            b.angmom[2] += dx * m * v.y - dy * m * v.x;
        }
        if self.extended {
            for i in 0..atoms.len() {
                let bi = self.atom2body[i];
                if bi < 0 || col[i * W + SPHERE] == 0.0 {
                    continue;
                }
                let b = &mut self.bodies[bi as usize];
                let r = atoms.radius[i];
                let w = atoms.omega[i];
                b.angmom[0] += SINERTIA * atoms.rmass[i] * r * r * w.x;
                b.angmom[1] += SINERTIA * atoms.rmass[i] * r * r * w.y;
                b.angmom[2] += SINERTIA * atoms.rmass[i] * r * r * w.z;
            }
        }
        for b in &mut self.bodies {
            for d in 0..3 {
                b.vcm[d] /= b.mass;
            }
        }
        Ok(())
    }

    /// LAMMPS `compute_forces_and_torques` (and the force and torque sums of `setup`): every
    /// atom's force and its torque about the center of mass, then the spheres' own torques.
    fn sum_forces(&mut self, sys: &System, col: &[f64]) -> Result<()> {
        let prd = sys.domain()?.prd();
        let atoms = &sys.atoms;
        for b in &mut self.bodies {
            b.fcm = [0.0; 3];
            b.torque = [0.0; 3];
        }
        for i in 0..atoms.len() {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &mut self.bodies[bi as usize];
            let f = atoms.f[i];
            b.fcm[0] += f.x;
            b.fcm[1] += f.y;
            b.fcm[2] += f.z;
            let u = unmap(&atoms.x[i], ximg(col, i), &prd);
            let (dx, dy, dz) = (u[0] - b.xcm[0], u[1] - b.xcm[1], u[2] - b.xcm[2]);
            b.torque[0] += dy * f.z - dz * f.y;
            b.torque[1] += dz * f.x - dx * f.z;
            b.torque[2] += dx * f.y - dy * f.x;
        }
        if self.extended {
            for i in 0..atoms.len() {
                let bi = self.atom2body[i];
                if bi < 0 || col[i * W + SPHERE] == 0.0 {
                    continue;
                }
                let b = &mut self.bodies[bi as usize];
                let t = atoms.torque[i];
                b.torque[0] += t.x;
                b.torque[1] += t.y;
                b.torque[2] += t.z;
            }
        }
        Ok(())
    }

    /// LAMMPS `FixRigidSmall::enforce2d`: what must be zero in 2d.
    fn enforce2d(&mut self) {
        for b in &mut self.bodies {
            b.xcm[2] = 0.0;
            b.vcm[2] = 0.0;
            b.fcm[2] = 0.0;
            b.xgc[2] = 0.0;
            b.torque[0] = 0.0;
            b.torque[1] = 0.0;
            b.angmom[0] = 0.0;
            b.angmom[1] = 0.0;
            b.omega[0] = 0.0;
            b.omega[1] = 0.0;
        }
    }

    /// LAMMPS `set_xv`: the atoms' positions and velocities from their body, the spheres' spin.
    fn set_xv(&self, sys: &mut System, col: &[f64]) -> Result<()> {
        let prd = sys.domain()?.prd();
        let two_d = self.dimension == 2;
        let atoms = &mut sys.atoms;
        for i in 0..atoms.len() {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &self.bodies[bi as usize];
            let d = [
                col[i * W + DISP],
                col[i * W + DISP + 1],
                col[i * W + DISP + 2],
            ];
            let mut x = mx::matvec_cols(&b.ex, &b.ey, &b.ez, &d);
            let mut v = [
                b.omega[1] * x[2] - b.omega[2] * x[1] + b.vcm[0],
                b.omega[2] * x[0] - b.omega[0] * x[2] + b.vcm[1],
                b.omega[0] * x[1] - b.omega[1] * x[0] + b.vcm[2],
            ];
            if two_d {
                x[2] = 0.0;
                v[2] = 0.0;
            }
            let img = ximg(col, i);
            x[0] += b.xcm[0] - img[0] * prd.x;
            x[1] += b.xcm[1] - img[1] * prd.y;
            x[2] += b.xcm[2] - img[2] * prd.z;
            atoms.x[i] = V3::new(x[0], x[1], x[2]);
            atoms.v[i] = V3::new(v[0], v[1], v[2]);
        }
        if self.extended {
            for i in 0..atoms.len() {
                let bi = self.atom2body[i];
                if bi < 0 || col[i * W + SPHERE] == 0.0 {
                    continue;
                }
                let w = self.bodies[bi as usize].omega;
                atoms.omega[i] = V3::new(w[0], w[1], w[2]);
            }
        }
        Ok(())
    }

    /// LAMMPS `set_v`: the atoms' velocities from their body, the spheres' spin.
    fn set_v(&self, sys: &mut System, col: &[f64]) {
        let two_d = self.dimension == 2;
        let atoms = &mut sys.atoms;
        for i in 0..atoms.len() {
            let bi = self.atom2body[i];
            if bi < 0 {
                continue;
            }
            let b = &self.bodies[bi as usize];
            let d = [
                col[i * W + DISP],
                col[i * W + DISP + 1],
                col[i * W + DISP + 2],
            ];
            let delta = mx::matvec_cols(&b.ex, &b.ey, &b.ez, &d);
            let mut v = [
                b.omega[1] * delta[2] - b.omega[2] * delta[1] + b.vcm[0],
                b.omega[2] * delta[0] - b.omega[0] * delta[2] + b.vcm[1],
                b.omega[0] * delta[1] - b.omega[1] * delta[0] + b.vcm[2],
            ];
            if two_d {
                v[2] = 0.0;
            }
            atoms.v[i] = V3::new(v[0], v[1], v[2]);
        }
        if self.extended {
            for i in 0..atoms.len() {
                let bi = self.atom2body[i];
                if bi < 0 || col[i * W + SPHERE] == 0.0 {
                    continue;
                }
                let w = self.bodies[bi as usize].omega;
                atoms.omega[i] = V3::new(w[0], w[1], w[2]);
            }
        }
    }

    /// Work on the fix's column beside the atoms.
    fn with_column<R>(
        &mut self,
        sys: &mut System,
        c: &StepCtx,
        work: impl FnOnce(&mut Self, &mut System, &mut [f64]) -> Result<R>,
    ) -> Result<R> {
        let colid = c.column.expect("fix rigid/small registers its column");
        let mut col = sys.atoms.take_column(colid);
        if col.len() != sys.atoms.len() * W {
            col.resize(sys.atoms.len() * W, 0.0);
        }
        let r = work(self, sys, &mut col);
        sys.atoms.put_column(colid, col);
        r
    }
}

impl FixStyle for RigidSmall {
    fn setmask(&self) -> u32 {
        mask::INITIAL_INTEGRATE | mask::FINAL_INTEGRATE | mask::PRE_NEIGHBOR | mask::SETUP
    }

    fn column(&self) -> Option<ColumnSpec> {
        Some(ColumnSpec {
            width: W,
            restart: false,
        })
    }

    /// The bodies found when the fix was defined: each atom's owner.
    fn init_column(&self, sys: &mut System, c: &StepCtx) {
        let Some(colid) = c.column else { return };
        let n = sys.atoms.len();
        if let Some(e) = sys.atoms.column_mut(colid) {
            if e.data.len() == n * W {
                for &(i, owner) in &self.initial {
                    e.data[i * W + TAG] = owner as f64;
                }
            }
        }
    }

    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        // LAMMPS init(): bodies from a template may consist of overlapped particles
        if self.template.is_some()
            && !self.gravity_warned
            && sim.fixes().values().any(|f| f.state.gravity().is_some())
        {
            sim.warn("Gravity may not be correctly applied to rigid bodies if they consist of overlapped particles");
            self.gravity_warned = true;
        }
        let n = sim
            .fixes()
            .values()
            .filter(|f| f.state.enforce2d_flag())
            .count();
        if n > 1 {
            sim.warn_once("More than one fix rigid command");
        }
        Ok(())
    }

    /// LAMMPS `setup_pre_neighbor` (the bodies set up again from their atoms, `reinit yes`)
    /// and `pre_neighbor`.
    fn pre_neighbor(&mut self, sys: &mut System, c: &mut StepCtx, setup: bool) -> Result<()> {
        self.with_column(sys, c, |me, sys, col| {
            if setup {
                me.setup_bodies_static(sys, col)?;
                me.setup_bodies_dynamic(sys, col)?;
                me.setupflag = true;
            } else {
                me.pre_neighbor_bodies(sys, col)?;
            }
            me.refresh_mass_rigid(sys);
            Ok(())
        })
    }

    /// LAMMPS `FixRigidSmall::setup`: forces and torques of the bodies, their angular
    /// velocities, and the atoms' velocities from them.
    fn setup(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.with_column(sys, c, |me, sys, col| {
            me.sum_forces(sys, col)?;
            if me.dimension == 2 {
                me.enforce2d();
            }
            for b in &mut me.bodies {
                b.omega = mx::angmom_to_omega(&b.angmom, &b.ex, &b.ey, &b.ez, &b.inertia);
            }
            me.set_v(sys, col);
            Ok(())
        })
    }

    fn initial_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        let dtf = 0.5 * c.dt;
        let dtv = c.dt;
        let dtq = 0.5 * c.dt;
        for b in &mut self.bodies {
            let dtfm = dtf / b.mass;
            b.vcm[0] += dtfm * b.fcm[0];
            b.vcm[1] += dtfm * b.fcm[1];
            b.vcm[2] += dtfm * b.fcm[2];
            b.xcm[0] += dtv * b.vcm[0];
            b.xcm[1] += dtv * b.vcm[1];
            b.xcm[2] += dtv * b.vcm[2];
            b.angmom[0] += dtf * b.torque[0];
            b.angmom[1] += dtf * b.torque[1];
            b.angmom[2] += dtf * b.torque[2];
            b.omega = mx::angmom_to_omega(&b.angmom, &b.ex, &b.ey, &b.ez, &b.inertia);
            mx::richardson(&mut b.quat, &b.angmom, &mut b.omega, &b.inertia, dtq);
            let (ex, ey, ez) = mx::q_to_exyz(&b.quat);
            b.ex = ex;
            b.ey = ey;
            b.ez = ez;
        }
        self.with_column(sys, c, |me, sys, col| me.set_xv(sys, col))
    }

    fn final_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        let dtf = 0.5 * c.dt;
        self.with_column(sys, c, |me, sys, col| {
            me.sum_forces(sys, col)?;
            if me.dimension == 2 {
                me.enforce2d();
            }
            for b in &mut me.bodies {
                let dtfm = dtf / b.mass;
                b.vcm[0] += dtfm * b.fcm[0];
                b.vcm[1] += dtfm * b.fcm[1];
                b.vcm[2] += dtfm * b.fcm[2];
                b.angmom[0] += dtf * b.torque[0];
                b.angmom[1] += dtf * b.torque[1];
                b.angmom[2] += dtf * b.torque[2];
                b.omega = mx::angmom_to_omega(&b.angmom, &b.ex, &b.ey, &b.ez, &b.inertia);
            }
            me.set_v(sys, col);
            Ok(())
        })
    }

    /// LAMMPS `set_molecule`: a body from the template, placed and turned by the inserting fix.
    fn set_molecule(&mut self, sys: &mut System, m: &NewMolecule) -> Result<()> {
        let t = self
            .template
            .clone()
            .expect("fix pour checks that the rigid fix has its template");
        self.nbody += 1;
        let colid = sys
            .atoms
            .extra(&format!("fix:{}", self.id))
            .map(|e| e.id)
            .expect("fix rigid/small registers its column");
        let mut col = sys.atoms.take_column(colid);
        let n = sys.atoms.len();
        col.resize(n * W, 0.0);
        for i in m.first..m.end.min(n) {
            let tag = sys.atoms.tag[i];
            col[i * W + TAG] = (m.tagprev + t.comatom as i64) as f64;
            let k = (tag - m.tagprev - 1) as usize;
            col[i * W + DISP..i * W + DISP + 3].copy_from_slice(&t.dxbody[k]);
            if self.extended {
                col[i * W + SPHERE] = if t.radius.is_some() { 1.0 } else { 0.0 };
            }
            if tag - m.tagprev == t.comatom as i64 {
                let rotmat = mx::quat_to_mat(&m.quat);
                let ctr2com = [
                    t.com[0] - t.center[0],
                    t.com[1] - t.center[1],
                    t.com[2] - t.center[2],
                ];
                let r = mx::matvec(&rotmat, &ctr2com);
                let quat = mx::quatquat(&m.quat, &t.quat);
                let (ex, ey, ez) = mx::q_to_exyz(&quat);
                let xgcb = mx::transpose_matvec_cols(&ex, &ey, &ez, &r);
                self.bodies.push(Body {
                    owner: tag,
                    mass: t.masstotal,
                    natoms: t.natoms(),
                    xcm: [r[0] + m.xgeom[0], r[1] + m.xgeom[1], r[2] + m.xgeom[2]],
                    vcm: m.vcm,
                    inertia: t.inertia,
                    quat,
                    ex,
                    ey,
                    ez,
                    xgc: m.xgeom,
                    xgc_body: [-xgcb[0], -xgcb[1], -xgcb[2]],
                    ..Default::default()
                });
            }
        }
        sys.atoms.put_column(colid, col);
        Ok(())
    }

    /// LAMMPS `FixRigidSmall::dof`: for each body wholly in the group, 3N + 6M - 6 in 3d (one
    /// less for a linear body), 2N + 3M - 3 in 2d, N point particles and M finite-size ones.
    fn dof(&self, sys: &System, groupbit: u32) -> f64 {
        if !self.setupflag {
            return 0.0;
        }
        let atoms = &sys.atoms;
        let col = self
            .atom2body
            .len()
            .eq(&atoms.len())
            .then(|| atoms.extra(&format!("fix:{}", self.id)))
            .flatten();
        let Some(col) = col else { return 0.0 };
        let mut counts = vec![[0i64; 3]; self.bodies.len()];
        for i in 0..atoms.len() {
            let b = self.atom2body[i];
            if b < 0 {
                continue;
            }
            let c = &mut counts[b as usize];
            c[2] += 1;
            if atoms.mask[i] & groupbit != 0 {
                if self.extended && col.data[i * W + SPHERE] != 0.0 {
                    c[1] += 1;
                } else {
                    c[0] += 1;
                }
            }
        }
        let mut n = 0i64;
        for (k, c) in counts.iter().enumerate() {
            if c[0] + c[1] != c[2] {
                continue;
            }
            if self.dimension == 3 {
                n += 3 * c[0] + 6 * c[1] - 6;
                let inertia = self.bodies[k].inertia;
                if inertia.contains(&0.0) {
                    n += 1;
                }
            } else {
                n += 2 * c[0] + 3 * c[1] - 3;
            }
        }
        n as f64
    }

    fn enforce2d_flag(&self) -> bool {
        true
    }
    fn molecule_template(&self) -> Option<&str> {
        self.template_id.as_deref()
    }
    fn time_integrate(&self) -> bool {
        true
    }
    fn integrates_omega(&self) -> bool {
        true
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        vec![format!(
            "fix {} rigid/small: {} bodies now; the pressure leaves out the bodies' constraint virial (LAMMPS adds it)",
            f.id,
            self.bodies.len()
        )]
    }
}
