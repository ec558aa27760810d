//! `pair_style lubricate mu flaglog flagfld cutinner cutoff [flagHI flagVF]`: hydrodynamic
//! lubrication between spheres in a Newtonian fluid (LAMMPS `src/COLLOID/pair_lubricate.cpp`,
//! doc `pair_lubricate.rst`; Ball and Melrose, Physica A 247 (1997) 444).
//!
//! What it adds, per step (LAMMPS's order: for each atom i of the style's list, its isotropic
//! term, then its pairs):
//! - **FLD isotropic part** (`flagfld`): F_i = -R0 (v_i - u), T_i = -RT0 w_i, with the fluid
//!   velocity u = 0 (LAMMPS: the fluid is at rest in the lab frame) unless sable's `fluid FIXID`
//!   keyword makes it move with a wall; R0 = 6 pi mu a c_F(phi), RT0 = 8 pi mu a^3 c_T(phi), the
//!   volume-fraction polynomials of `init_style` (flaglog 0: c_F = 1 + 2.16 phi, c_T = 1;
//!   flaglog 1: c_F = 1 + 2.725 phi - 6.583 phi^2, c_T = 1 + 0.749 phi - 2.469 phi^2).
//! - **pair part** (`flagHI`), for each pair closer than `cutoff`: the gap h = r - 2a (r below
//!   `cutinner` counts as `cutinner`), xi = h / a, the velocities of the surfaces at the point of
//!   closest approach x_l = -a del / r, and the resistances
//!   a_sq = 6 pi mu a (1/(4 xi) + 9/40 ln(1/xi)) on the normal relative velocity (squeeze),
//!   a_sh = 6 pi mu a (1/6) ln(1/xi) on the tangential one (shear), a_pu = 8 pi mu a^3 (3/160)
//!   ln(1/xi) on the tangential part of w_i - w_j (pump); without `flaglog` only the 1/(4 xi)
//!   term. The force is -F on i and +F on j, the shear gives both the torque -(x_l x F), the
//!   pump -a_pu w_t on i and +a_pu w_t on j. No energy; the virial is del (x) F_i.
//!
//! Units: LAMMPS multiplies by `force->vxmu2f`, 1 in the lj and si units (the only ones sable
//! has), so it is left out.
//!
//! Where sable differs from LAMMPS 2025 (docs/lubricate.md):
//! - the bead radius is checked positive: LAMMPS's `radius_consistency` gives -1 for a type
//!   with no atoms, which with one type and an empty box (beads still to be poured) makes R0
//!   negative: anti-drag. sable takes the radius of the beads present, else of `fix pour`;
//! - the volume fraction follows the number of beads (LAMMPS fixes it at the start of the run),
//!   and the fluid volume is the container's: the box cut by `fix wall/gran` planes, cylinders
//!   and regions (LAMMPS accepts no granular wall with this style and cuts the box by `FixWall`
//!   planes only).

use crate::error::{Diag, Result};
use crate::input::args::Args;
use std::f64::consts::PI;

/// The fluid's velocity in the isotropic FLD term.
#[derive(Clone, Debug, PartialEq)]
pub enum FluidFrame {
    /// at rest in the lab frame (LAMMPS)
    Lab,
    /// moving with the wall of this fix (its wiggle velocity): a fluid carried by its container
    Wall(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Lubricate {
    /// dynamic viscosity
    pub mu: f64,
    pub flaglog: bool,
    pub flagfld: bool,
    pub cut_inner_global: f64,
    pub cut_global: f64,
    pub flag_hi: bool,
    pub flag_vf: bool,
    /// per type pair (1-based, both triangles after [`Lubricate::init`]): inner cutoff, cutoff
    pub cut_inner: Vec<Vec<f64>>,
    pub cut: Vec<Vec<f64>>,
    /// `pair_coeff` set this type pair (upper triangle)
    pub set: Vec<Vec<bool>>,
    pub frame: FluidFrame,
}

/// The style's words, for messages.
pub const USAGE: &str =
    "lubricate mu flaglog flagfld cutinner cutoff [flagHI flagVF] [fluid lab|FIXID]";

impl Lubricate {
    /// LAMMPS `PairLubricate::settings`: exactly 5 or 7 numbers; flagHI and flagVF default to 1;
    /// the log terms need the 1/r terms (flaglog 1 with flagHI 0: a warning, flagHI set to 1).
    /// sable's own keyword `fluid lab|FIXID` may follow. Returns the style and its warnings.
    pub fn parse(a: &Args, ntypes: usize) -> Result<(Lubricate, Vec<String>)> {
        // the numbers end where the keyword starts
        let nnum = (0..a.len())
            .find(|&k| a.get(k) == Some("fluid"))
            .unwrap_or(a.len());
        if nnum != 5 && nnum != 7 {
            return Err(Diag::new(format!(
                "pair_style lubricate takes 5 or 7 numbers ({USAGE}), found {nnum}"
            ))
            .word(a.joined()));
        }
        let mu = a.non_negative(0, "mu (the fluid's dynamic viscosity)")?;
        let flag = |k: usize, what: &str| -> Result<bool> { Ok(a.int(k, what)? != 0) };
        let flaglog = flag(1, "flaglog (0 or 1: the log terms)")?;
        let flagfld = flag(2, "flagfld (0 or 1: the isotropic FLD terms)")?;
        let cut_inner_global = a.positive(3, "cutinner (the smallest centre distance)")?;
        let cut_global = a.positive(4, "cutoff (the largest centre distance)")?;
        let (mut flag_hi, flag_vf) = if nnum == 7 {
            (
                flag(5, "flagHI (0 or 1: the pair terms) or the keyword fluid")?,
                flag(6, "flagVF (0 or 1: the volume-fraction correction)")?,
            )
        } else {
            (true, true)
        };
        let mut warnings = Vec::new();
        if flaglog && !flag_hi {
            warnings.push(
                "pair lubricate: the log terms need the 1/r terms: flagHI set to 1 (as LAMMPS)"
                    .to_string(),
            );
            flag_hi = true;
        }
        let mut frame = FluidFrame::Lab;
        let mut k = nnum;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "fluid" => {
                    let w = a.word(k + 1, "the fluid's frame: lab, or the ID of a wall fix")?;
                    frame = if w == "lab" {
                        FluidFrame::Lab
                    } else {
                        FluidFrame::Wall(w.to_string())
                    };
                    k += 2;
                }
                _ => return Err(a.unknown_keyword(k, &["fluid"])),
            }
        }
        let n = ntypes + 1;
        Ok((
            Lubricate {
                mu,
                flaglog,
                flagfld,
                cut_inner_global,
                cut_global,
                flag_hi,
                flag_vf,
                cut_inner: vec![vec![cut_inner_global; n]; n],
                cut: vec![vec![cut_global; n]; n],
                set: vec![vec![false; n]; n],
                frame,
            },
            warnings,
        ))
    }

    /// The same style again (LAMMPS `settings` on an allocated style): new globals, and the
    /// type pairs already set take the new global cutoffs.
    pub(crate) fn reset_settings(&mut self, new: Lubricate) {
        let set = std::mem::take(&mut self.set);
        let (ci, c) = (new.cut_inner_global, new.cut_global);
        *self = Lubricate { set, ..new };
        let n = self.set.len();
        self.cut_inner = vec![vec![ci; n]; n];
        self.cut = vec![vec![c; n]; n];
    }

    /// `pair_coeff I J [cutinner cutoff]` (LAMMPS `PairLubricate::coeff`); `args` are the
    /// words after I J (and after the sub-style name in a hybrid).
    pub fn coeff(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        a: &Args,
    ) -> Result<usize> {
        let (ci, c) = match a.len() {
            0 => (self.cut_inner_global, self.cut_global),
            2 => (a.positive(0, "cutinner")?, a.positive(1, "cutoff")?),
            _ => {
                return Err(Diag::new(
                    "pair_coeff I J for lubricate takes no coefficient or two: cutinner cutoff",
                )
                .word(a.joined()))
            }
        };
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.cut_inner[i][j] = ci;
                self.cut[i][j] = c;
                self.set[i][j] = true;
                count += 1;
            }
        }
        Ok(count)
    }

    /// Grow the tables to `ntypes` (a pair style defined before the box).
    pub fn fit(&mut self, ntypes: usize) {
        let n = ntypes + 1;
        if self.set.len() < n {
            let (ci, c) = (self.cut_inner_global, self.cut_global);
            self.cut_inner = vec![vec![ci; n]; n];
            self.cut = vec![vec![c; n]; n];
            self.set = vec![vec![false; n]; n];
        }
    }

    /// LAMMPS `init_one`: a type pair not set takes the geometric mixture of the two types'
    /// own cutoffs (`mix_distance` with the default `pair_modify mix geometric`).
    pub(crate) fn init_one(&self, i: usize, j: usize) -> (f64, f64) {
        let (i, j) = (i.min(j), i.max(j));
        if self.set[i][j] {
            (self.cut_inner[i][j], self.cut[i][j])
        } else {
            (
                (self.cut_inner[i][i] * self.cut_inner[j][j]).sqrt(),
                (self.cut[i][i] * self.cut[j][j]).sqrt(),
            )
        }
    }

    /// The isotropic FLD resistances (R0, RT0) for radius `a` and volume fraction `phi`
    /// (`init_style`; RS0 only enters the stress under `fix deform`, which sable does not have).
    pub fn isotropic(&self, a: f64, phi: f64) -> (f64, f64) {
        let mu = self.mu;
        let phi = if self.flag_vf { phi } else { 0.0 };
        if !self.flaglog {
            (
                6.0 * PI * mu * a * (1.0 + 2.16 * phi),
                8.0 * PI * mu * a.powi(3),
            )
        } else {
            (
                6.0 * PI * mu * a * (1.0 + 2.725 * phi - 6.583 * phi * phi),
                8.0 * PI * mu * a.powi(3) * (1.0 + 0.749 * phi - 2.469 * phi * phi),
            )
        }
    }
}

/// Everything the pair loop needs, fixed for a run (the volume fraction may change per step).
#[derive(Clone, Debug, PartialEq)]
pub struct LubPlan {
    pub mu: f64,
    pub flaglog: bool,
    pub flagfld: bool,
    pub flag_hi: bool,
    /// the beads' radius (monodisperse)
    pub rad: f64,
    /// per type pair (0-based, ntypes x ntypes, row-major): cutoff^2, cutinner, and whether
    /// lubricate acts on the pair (hybrid assignment)
    pub ntypes: usize,
    pub cutsq: Vec<f64>,
    pub cut_inner: Vec<f64>,
    pub on: Vec<bool>,
    /// per type (0-based): the type has a lubricated pair, so its atoms are in the style's list
    /// and get the isotropic terms (LAMMPS hybrid skip lists: `iskip`)
    pub in_list: Vec<bool>,
    /// the list cutoff (largest cutoff of an active pair)
    pub cutmax: f64,
}

/// Per-step inputs of the lubricate loop.
pub struct LubStep {
    /// R0 and RT0 of this step (volume fraction of this step)
    pub r0: f64,
    pub rt0: f64,
    /// the fluid's velocity
    pub u: [f64; 3],
}

impl LubPlan {
    /// cutoff^2 when every lubricated type pair has the same one
    pub(crate) fn uniform_cutsq(&self) -> Option<f64> {
        self.uniform(&self.cutsq)
    }

    /// cutinner when every lubricated type pair has the same one
    pub(crate) fn uniform_cut_inner(&self) -> Option<f64> {
        self.uniform(&self.cut_inner)
    }

    /// The value of a per-type-pair table over the lubricated pairs, when it is one value.
    fn uniform(&self, table: &[f64]) -> Option<f64> {
        let mut it = self
            .on
            .iter()
            .zip(table)
            .filter(|(o, _)| **o)
            .map(|(_, c)| *c);
        let first = it.next()?;
        it.all(|c| c == first).then_some(first)
    }

    #[inline]
    pub(crate) fn pair_index(&self, ti: i32, tj: i32) -> usize {
        (ti as usize - 1) * self.ntypes + tj as usize - 1
    }
}

/// The bead radius lubricate works with: the one radius of the atoms present and of the beads
/// `fix pour` will insert (LAMMPS requires one radius for every type, `radius_consistency`).
/// None when there are no atoms and no pour (nothing to lubricate).
pub(crate) fn bead_radius(sim: &dyn crate::pointers::Pointers) -> Result<Option<f64>> {
    use crate::fix::pour::core::PourDiameter;
    let mut seen: Option<(f64, String)> = None;
    let check = |seen: &mut Option<(f64, String)>, r: f64, what: String| -> Result<()> {
        match seen {
            None => *seen = Some((r, what)),
            Some((r0, w0)) if *r0 != r => {
                return Err(Diag::new(format!(
                    "pair lubricate needs beads of one radius (LAMMPS: monodisperse particles): {w0} has radius {r0}, {what} has radius {r}"
                )))
            }
            _ => {}
        }
        Ok(())
    };
    let a = &sim.sys().atoms;
    for (i, &r) in a.radius.iter().enumerate() {
        if seen.as_ref().is_some_and(|(r0, _)| *r0 == r) {
            continue;
        }
        check(&mut seen, r, format!("atom {}", a.tag[i]))?;
    }
    for f in sim.fixes().values() {
        if let Some(p) = f.as_style::<crate::fix::pour::PourFix>() {
            match &p.params.diam {
                PourDiameter::One(d) => check(&mut seen, 0.5 * d, format!("fix {} pour", f.id))?,
                PourDiameter::Range(lo, hi) if lo == hi => {
                    check(&mut seen, 0.5 * lo, format!("fix {} pour", f.id))?
                }
                _ => {
                    return Err(Diag::new(format!(
                        "pair lubricate needs beads of one radius (LAMMPS: monodisperse particles): fix {} pours several diameters",
                        f.id
                    ))
                    .word(f.id.clone()))
                }
            }
        }
    }
    match seen {
        Some((r, what)) if r <= 0.0 => Err(Diag::new(format!(
            "pair lubricate needs beads of positive radius: {what} has radius {r}"
        ))),
        s => Ok(s.map(|(r, _)| r)),
    }
}

/// The fluid's volume, the container's: the box, cut by the positions of the `fix wall/gran`
/// planes at `step`; a cylinder wall (`wall/gran ... zcylinder R`, or `wall/gran/region` on a
/// cylinder region with the beads inside) makes the cross-section across its axis pi R^2, and a
/// region wall's extent (block faces, cylinder caps) cuts the box too. (LAMMPS cuts the box by
/// the planes of its one `FixWall`, `PairLubricate::init_style`.) Also says what it is.
pub(crate) fn fluid_volume(sim: &dyn crate::pointers::Pointers, step: i64) -> (f64, String) {
    container(sim, step, true)
}

/// The volume of [`fluid_volume`] alone (every step: no text built).
pub(crate) fn fluid_volume_only(sim: &dyn crate::pointers::Pointers, step: i64) -> f64 {
    container(sim, step, false).0
}

/// The container's volume, and when `describe` what it is.
fn container(sim: &dyn crate::pointers::Pointers, step: i64, describe: bool) -> (f64, String) {
    use crate::domain::Shape;
    use crate::fix::wall_gran::{WallGeom, WallGran};
    use crate::fix::wall_gran_region::WallGranRegion;
    let Some(d) = sim.sys().domain.as_ref() else {
        return (0.0, "no box".into());
    };
    let mut lo = d.boxlo;
    let mut hi = d.boxhi;
    let mut cut = |dim: usize, a: f64, b: f64| {
        if a > lo[dim] && a < hi[dim] {
            lo[dim] = a;
        }
        if b < hi[dim] && b > lo[dim] {
            hi[dim] = b;
        }
    };
    // (axis, radius) of the narrowest cylinder wall
    let mut cylinder: Option<(usize, f64)> = None;
    let mut walls = Vec::new();
    for f in sim.fixes().values() {
        // the container: the planes and cylinders of the walls, the faces of a region wall
        let wall = f.as_style::<WallGran>();
        let region_wall = f.as_style::<WallGranRegion>().filter(|w| w.region.inside);
        if let Some(w) = wall {
            let (wlo, whi, _) = w.wall_state(step, sim.sys().dt);
            match w.geom {
                WallGeom::Plane { dim, .. } => cut(dim, wlo, whi),
                WallGeom::ZCylinder { radius } => {
                    if cylinder.is_none_or(|(_, r)| radius < r) {
                        cylinder = Some((2, radius));
                    }
                }
            }
            if describe {
                walls.push(format!("fix {}", f.id));
            }
        } else if let Some(w) = region_wall {
            match w.region.shape {
                Shape::Block { lo: blo, hi: bhi } => {
                    for k in 0..3 {
                        cut(k, blo[k], bhi[k]);
                    }
                }
                Shape::Cylinder {
                    axis,
                    radius,
                    lo: clo,
                    hi: chi,
                    ..
                } => {
                    cut(axis, clo, chi);
                    if cylinder.is_none_or(|(_, r)| radius < r) {
                        cylinder = Some((axis, radius));
                    }
                }
                // (a wall region is a block or a cylinder: fix wall/gran/region refuses others)
                _ => {}
            }
            if describe {
                walls.push(format!("fix {}", f.id));
            }
        }
    }
    let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let v = match cylinder {
        Some((axis, r)) => {
            let (a, b) = Shape::across(axis);
            // (a cylinder wider than the box: the box's cross-section)
            (PI * r * r).min(ext[a] * ext[b]) * ext[axis]
        }
        None => ext[0] * ext[1] * ext[2],
    };
    if !describe {
        return (v, String::new());
    }
    let shape = match cylinder {
        Some((_, r)) => format!("a cylinder of radius {r}"),
        None => "the box".to_string(),
    };
    let what = if walls.is_empty() {
        shape
    } else {
        format!("{shape} cut by the walls of {}", walls.join(", "))
    };
    (v, what)
}

/// The run's lubrication plan, or None without `pair lubricate`.
pub fn plan(sim: &dyn crate::pointers::Pointers) -> Result<Option<LubPlan>> {
    let Some(l) = sim.lubricate() else {
        return Ok(None);
    };
    let nt = sim.ntypes();
    let mut on = vec![false; nt * nt];
    let mut cutsq = vec![0.0; nt * nt];
    let mut cut_inner = vec![0.0; nt * nt];
    let mut cutmax: f64 = 0.0;
    let mut lf = l.clone();
    lf.fit(nt);
    for i in 1..=nt {
        for j in 1..=nt {
            let (a, b) = (i.min(j), i.max(j));
            let active = if sim.pair_hybrid().is_some() {
                lf.set[a][b]
            } else {
                // alone: every type pair, unset ones mixed from the diagonal (init_one)
                true
            };
            let (ci, c) = lf.init_one(a, b);
            let k = (i - 1) * nt + (j - 1);
            on[k] = active;
            cutsq[k] = c * c;
            cut_inner[k] = ci;
            if active {
                cutmax = cutmax.max(c);
            }
        }
    }
    let in_list = (0..nt).map(|i| (0..nt).any(|j| on[i * nt + j])).collect();
    let rad = bead_radius(sim)?.unwrap_or(0.0);
    if let FluidFrame::Wall(id) = &l.frame {
        match sim
            .fixes()
            .get(id)
            .and_then(|f| f.as_style::<crate::fix::wall_gran::WallGran>())
        {
            Some(_) => {}
            None => {
                return Err(Diag::new(
                    "pair lubricate 'fluid': expected lab or the ID of a fix wall/gran",
                )
                .word(id.clone()))
            }
        }
    }
    Ok(Some(LubPlan {
        mu: l.mu,
        flaglog: l.flaglog,
        flagfld: l.flagfld,
        flag_hi: l.flag_hi,
        rad,
        ntypes: nt,
        cutsq,
        cut_inner,
        on,
        in_list,
        cutmax,
    }))
}

/// The per-step constants: the volume fraction of this step's beads in this step's fluid
/// volume, R0 and RT0, the fluid's velocity.
pub(crate) fn step_inputs(sim: &dyn crate::pointers::Pointers, lp: &LubPlan, step: i64) -> LubStep {
    let l = sim.lubricate().expect("lubricate");
    let vol = fluid_volume_only(sim, step);
    let (r0, rt0) = l.isotropic(
        lp.rad,
        volume_fraction(sim.sys().atoms.len() as f64, lp.rad, vol),
    );
    let mut u = [0.0; 3];
    if let FluidFrame::Wall(id) = &l.frame {
        if let Some(w) = sim
            .fixes()
            .get(id)
            .and_then(|f| f.as_style::<crate::fix::wall_gran::WallGran>())
        {
            u = w.wall_state(step, sim.sys().dt).2;
        }
    }
    LubStep { r0, rt0, u }
}

/// The volume fraction of `n` beads of radius `rad` in the fluid volume `vol` (LAMMPS:
/// natoms (4/3) pi a^3 / vol_T), 0 without a volume.
pub(crate) fn volume_fraction(n: f64, rad: f64, vol: f64) -> f64 {
    if vol > 0.0 {
        n * (4.0 / 3.0) * PI * rad.powi(3) / vol
    } else {
        0.0
    }
}

/// The lubrication forces and torques, added to `atoms.f` and `atoms.torque` (LAMMPS
/// `PairLubricate::compute`): the isotropic terms of every atom of the style's list, then the
/// pairs of the list eight at a time ([`crate::pair::lubricate_lanes`]), added in list order;
/// on several threads through per-pair slots ([`pairs_parallel`]), with the same bits.
/// `torques`: the run integrates rotation. `virial`: xx yy zz xy xz yz, global and per atom.
pub fn compute(
    lp: &LubPlan,
    st: &LubStep,
    nl: &crate::engine::neighbor::NeighList,
    atoms: &mut crate::atoms::Atoms,
    torques: bool,
    mut virial: Option<&mut [f64; 6]>,
    mut vatom: Option<&mut [[f64; 6]]>,
) {
    use crate::pair::lubricate_lanes::{kernel, Consts, Group, Out, LANES};
    let n = atoms.len();
    let crate::atoms::Atoms {
        x,
        v,
        omega,
        type_,
        f,
        torque,
        ..
    } = atoms;
    if lp.flagfld {
        for i in 0..n {
            if !lp.in_list[type_[i] as usize - 1] {
                continue;
            }
            let (vi, wi) = (v[i], omega[i]);
            f[i].x -= st.r0 * (vi.x - st.u[0]);
            f[i].y -= st.r0 * (vi.y - st.u[1]);
            f[i].z -= st.r0 * (vi.z - st.u[2]);
            if torques {
                torque[i].x -= st.rt0 * wi.x;
                torque[i].y -= st.rt0 * wi.y;
                torque[i].z -= st.rt0 * wi.z;
            }
        }
    }
    if !lp.flag_hi || nl.offsets.len() != n + 1 {
        return;
    }
    let (mu, flaglog) = (lp.mu, lp.flaglog);
    let with_torque = flaglog && torques;
    // pass 1: the listed pairs inside their cutoff, found without a branch (about 60 % of the
    // list is inside, in no predictable order); the list holds only lubricated type pairs
    // (plan.lub_exclude)
    let np = nl.npairs();
    // (the buffer of the pairs found is kept between steps)
    let mut ks = KS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    ks.clear();
    ks.resize(np, 0);
    let mut m = 0;
    if let Some(cutsq) = lp.uniform_cutsq() {
        for k in 0..np {
            let (_, _, [d0, d1, d2]) = nl.del(k, x);
            let rsq = d0 * d0 + d1 * d1 + d2 * d2;
            ks[m] = k as u32;
            m += (rsq < cutsq) as usize;
        }
    } else {
        for k in 0..np {
            let (i, j, [d0, d1, d2]) = nl.del(k, x);
            let p = lp.pair_index(type_[i], type_[j]);
            let rsq = d0 * d0 + d1 * d1 + d2 * d2;
            ks[m] = k as u32;
            m += (lp.on[p] && rsq < lp.cutsq[p]) as usize;
        }
    }
    ks.truncate(m);
    // pad to whole groups with the last pair (the kernel computes the padding lanes, the
    // sums below skip them)
    if m > 0 {
        let last = ks[m - 1];
        ks.resize(m.next_multiple_of(LANES), last);
    }
    // every index in the list is below n (the list was built for these atoms: offsets.len()
    // is n + 1, checked above); the loops below index without bounds checks on that ground
    debug_assert!(nl.j.iter().all(|&j| (j as usize) < n));
    debug_assert!(nl.pi.iter().all(|&i| (i as usize) < n));
    debug_assert!(nl.shift.iter().all(|&s| (s as usize) < 27));
    // the resistances' prefactors (LAMMPS: 6 pi mu a, 8 pi mu a^3 3/160)
    let radi = lp.rad;
    let consts = Consts {
        radi,
        inv_radi: 1.0 / radi,
        c_sq: 6.0 * PI * mu * radi,
        c_pu: 8.0 * PI * mu * radi * radi * radi * (3.0 / 160.0),
    };
    let cut_inner_all = lp.uniform_cut_inner();
    // the running sums of the current row's atom i
    let mut cur_i = usize::MAX;
    let mut acc = [0.0f64; 6];
    let flush =
        |i: usize, acc: &[f64; 6], f: &mut [crate::atoms::V3], torque: &mut [crate::atoms::V3]| {
            if i != usize::MAX {
                f[i].x += acc[0];
                f[i].y += acc[1];
                f[i].z += acc[2];
                if with_torque {
                    torque[i].x += acc[3];
                    torque[i].y += acc[4];
                    torque[i].z += acc[5];
                }
            }
        };
    let src = Source {
        nl,
        x,
        v,
        omega,
        type_,
        lp,
        cut_inner_all,
    };
    if crate::threads::split(m, PAR_PAIRS) {
        pairs_parallel(&src, &ks, m, &consts, flaglog, with_torque, f, torque);
        if virial.is_some() || vatom.is_some() {
            tally_parallel(&src, &ks[..m], virial, vatom);
        }
        KS.with(|c| *c.borrow_mut() = ks);
        return;
    }
    // pass 2: groups of LANES pairs, in batches, then their sums in list order
    const BATCH: usize = 32;
    let mut groups = [Group::default(); BATCH];
    let mut outs = [Out::default(); BATCH];
    let mut ij = [(0u32, 0u32); BATCH * LANES];
    for (bi, batch) in ks.chunks(BATCH * LANES).enumerate() {
        let ng = batch.len() / LANES;
        for (gi, lanes) in batch.chunks_exact(LANES).enumerate() {
            let (i, j) = fill(&mut groups[gi], lanes, &src);
            ij[gi * LANES..(gi + 1) * LANES]
                .copy_from_slice(&std::array::from_fn::<_, LANES, _>(|l| (i[l], j[l])));
        }
        kernel(&groups[..ng], &consts, flaglog, &mut outs[..ng]);
        // the real pairs of this batch (not the padding)
        let nreal = (m - bi * BATCH * LANES).min(BATCH * LANES);
        for (q, &(i, j)) in ij[..nreal].iter().enumerate() {
            let (gi, l) = (q / LANES, q % LANES);
            let (i, j) = (i as usize, j as usize);
            let out = &outs[gi];
            let fp = [out.f[0][l], out.f[1][l], out.f[2][l]];
            // i's sums stay in registers along its row (LAMMPS's fxtmp): adding to f[i] in
            // memory pair after pair waits on the previous store each time
            if i != cur_i {
                flush(cur_i, &acc, f, torque);
                cur_i = i;
                acc = [0.0; 6];
            }
            acc[0] -= fp[0];
            acc[1] -= fp[1];
            acc[2] -= fp[2];
            // SAFETY: j < n (above)
            let fj = unsafe { f.get_unchecked_mut(j) };
            fj.x += fp[0];
            fj.y += fp[1];
            fj.z += fp[2];
            if with_torque {
                acc[3] += out.ti[0][l];
                acc[4] += out.ti[1][l];
                acc[5] += out.ti[2][l];
                // SAFETY: j < n (above)
                let tj = unsafe { torque.get_unchecked_mut(j) };
                tj.x += out.tj[0][l];
                tj.y += out.tj[1][l];
                tj.z += out.tj[2][l];
            }
            if virial.is_some() || vatom.is_some() {
                // LAMMPS ev_tally_xyz with the force on i, -F
                let g = &groups[gi];
                let del = [g.del[0][l], g.del[1][l], g.del[2][l]];
                tally(del, fp, i, j, virial.as_deref_mut(), vatom.as_deref_mut());
            }
        }
    }
    flush(cur_i, &acc, f, torque);
    KS.with(|c| *c.borrow_mut() = ks);
}

/// Where [`fill`] reads a pair's data.
struct Source<'a> {
    nl: &'a crate::engine::neighbor::NeighList,
    x: &'a [crate::atoms::V3],
    v: &'a [crate::atoms::V3],
    omega: &'a [crate::atoms::V3],
    type_: &'a [i32],
    lp: &'a LubPlan,
    cut_inner_all: Option<f64>,
}

/// Gathers the pairs `lanes` (list indices) into `g`; returns their i and j.
#[inline(always)]
fn fill(
    g: &mut crate::pair::lubricate_lanes::Group,
    lanes: &[u32],
    src: &Source<'_>,
) -> (
    [u32; crate::pair::lubricate_lanes::LANES],
    [u32; crate::pair::lubricate_lanes::LANES],
) {
    use crate::pair::lubricate_lanes::LANES;
    let Source {
        nl, x, v, omega, ..
    } = *src;
    let mut is = [0u32; LANES];
    let mut js = [0u32; LANES];
    for (l, &k) in lanes.iter().enumerate().take(LANES) {
        let k = k as usize;
        // SAFETY: k < npairs (the lanes hold list indices), i, j < n and shift < 27 (the
        // list was built for these atoms: checked by compute)
        let (i, j, s, xi, xj, vi, vj, wi, wj) = unsafe {
            let i = *nl.pi.get_unchecked(k) as usize;
            let j = *nl.j.get_unchecked(k) as usize;
            let s = *nl
                .shift_vec
                .get_unchecked(*nl.shift.get_unchecked(k) as usize);
            (
                i,
                j,
                s,
                x.get_unchecked(i),
                x.get_unchecked(j),
                v.get_unchecked(i),
                v.get_unchecked(j),
                omega.get_unchecked(i),
                omega.get_unchecked(j),
            )
        };
        is[l] = i as u32;
        js[l] = j as u32;
        g.del[0][l] = xi.x - (xj.x + s[0]);
        g.del[1][l] = xi.y - (xj.y + s[1]);
        g.del[2][l] = xi.z - (xj.z + s[2]);
        g.dv[0][l] = vi.x - vj.x;
        g.dv[1][l] = vi.y - vj.y;
        g.dv[2][l] = vi.z - vj.z;
        g.ws[0][l] = wi.x + wj.x;
        g.ws[1][l] = wi.y + wj.y;
        g.ws[2][l] = wi.z + wj.z;
        g.dw[0][l] = wi.x - wj.x;
        g.dw[1][l] = wi.y - wj.y;
        g.dw[2][l] = wi.z - wj.z;
        g.cut_inner[l] = match src.cut_inner_all {
            Some(c) => c,
            None => src.lp.cut_inner[src.lp.pair_index(src.type_[i], src.type_[j])],
        };
    }
    (is, js)
}

/// Pairs found inside the cutoff per work item of the threaded path (and the least for
/// threads to be worth their start).
const PAR_PAIRS: usize = 1024;

/// The pair terms on several threads, with the same bits as the serial loop of [`compute`]:
/// the groups are evaluated in parallel chunks into one slot per pair, then each atom adds its
/// slots in the serial loop's order (as j, the rows before its own in list order, added to
/// f one by one; then its own row summed from zero and added once, LAMMPS's fxtmp), in
/// parallel chunks of atoms.
#[allow(clippy::too_many_arguments)]
fn pairs_parallel(
    src: &Source<'_>,
    ks: &[u32],
    m: usize,
    consts: &crate::pair::lubricate_lanes::Consts,
    flaglog: bool,
    with_torque: bool,
    f: &mut [crate::atoms::V3],
    torque: &mut [crate::atoms::V3],
) {
    use crate::pair::lubricate_lanes::{kernel, Group, Out, LANES};
    use rayon::prelude::*;
    let nl = src.nl;
    let mut sc = SLOTS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    // pair q of the compacted list is lane q % LANES of outs[q / LANES]; slot[k] = q + 1 for a
    // list pair k inside the cutoff, 0 outside
    sc.outs.clear();
    sc.outs.resize(ks.len() / LANES, Out::default());
    sc.slot.clear();
    sc.slot.resize(nl.npairs(), 0);
    for (q, &k) in ks[..m].iter().enumerate() {
        sc.slot[k as usize] = q as u32 + 1;
    }
    let groups_per_item = crate::threads::chunk_len(ks.len() / LANES, PAR_PAIRS / LANES);
    sc.outs
        .par_chunks_mut(groups_per_item)
        .zip(ks.par_chunks(groups_per_item * LANES))
        .for_each(|(outs, ks)| {
            const BATCH: usize = 32;
            let mut groups = [Group::default(); BATCH];
            for (outs, ks) in outs.chunks_mut(BATCH).zip(ks.chunks(BATCH * LANES)) {
                for (g, lanes) in groups.iter_mut().zip(ks.chunks_exact(LANES)) {
                    fill(g, lanes, src);
                }
                kernel(&groups[..outs.len()], consts, flaglog, outs);
            }
        });
    let (outs, slot) = (&sc.outs, &sc.slot);
    let get = |s: u32, what: usize| {
        let q = s as usize - 1;
        let o = &outs[q / LANES];
        let l = q % LANES;
        let a = match what {
            0 => &o.f,
            1 => &o.ti,
            _ => &o.tj,
        };
        [a[0][l], a[1][l], a[2][l]]
    };
    let body = |a0: usize, f: &mut [crate::atoms::V3], t: &mut [crate::atoms::V3]| {
        for (da, fa) in f.iter_mut().enumerate() {
            let a = a0 + da;
            let js = &nl.jpairs[nl.jpairs_off[a] as usize..nl.jpairs_off[a + 1] as usize];
            let row = nl.offsets[a] as usize..nl.offsets[a + 1] as usize;
            // as j: f[j] += F, torque[j] += tj, pair by pair
            for &k in js {
                let s = slot[k as usize];
                if s != 0 {
                    let fp = get(s, 0);
                    fa.x += fp[0];
                    fa.y += fp[1];
                    fa.z += fp[2];
                    if with_torque {
                        let tj = get(s, 2);
                        t[da].x += tj[0];
                        t[da].y += tj[1];
                        t[da].z += tj[2];
                    }
                }
            }
            // as i: the row's sums from zero, added once
            let mut acc = [0.0f64; 6];
            let mut any = false;
            for k in row {
                let s = slot[k];
                if s != 0 {
                    any = true;
                    let fp = get(s, 0);
                    acc[0] -= fp[0];
                    acc[1] -= fp[1];
                    acc[2] -= fp[2];
                    if with_torque {
                        let ti = get(s, 1);
                        acc[3] += ti[0];
                        acc[4] += ti[1];
                        acc[5] += ti[2];
                    }
                }
            }
            if any {
                fa.x += acc[0];
                fa.y += acc[1];
                fa.z += acc[2];
                if with_torque {
                    t[da].x += acc[3];
                    t[da].y += acc[4];
                    t[da].z += acc[5];
                }
            }
        }
    };
    let n = f.len();
    let chunk = crate::threads::chunk_len(n, 256);
    if with_torque {
        f.par_chunks_mut(chunk)
            .zip(torque.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, (f, t))| body(c * chunk, f, t));
    } else {
        f.par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(c, f)| body(c * chunk, f, &mut []));
    }
    SLOTS.with(|c| *c.borrow_mut() = sc);
}

/// The virial of the threaded path, in list order, from the slots (LAMMPS ev_tally_xyz with
/// the force on i, -F), as the serial loop sums it.
fn tally_parallel(
    src: &Source<'_>,
    ks: &[u32],
    mut virial: Option<&mut [f64; 6]>,
    mut vatom: Option<&mut [[f64; 6]]>,
) {
    use crate::pair::lubricate_lanes::LANES;
    SLOTS.with(|c| {
        let sc = c.borrow();
        let nl = src.nl;
        for (q, &k) in ks.iter().enumerate() {
            let k = k as usize;
            let (i, j, del) = nl.del(k, src.x);
            let o = &sc.outs[q / LANES];
            let l = q % LANES;
            let fp = [o.f[0][l], o.f[1][l], o.f[2][l]];
            tally(del, fp, i, j, virial.as_deref_mut(), vatom.as_deref_mut());
        }
    });
}

/// One pair's virial (LAMMPS ev_tally_xyz with the force on i, -F): xx yy zz xy xz yz into the
/// global sum and half to each atom.
#[inline]
fn tally(
    del: [f64; 3],
    fp: [f64; 3],
    i: usize,
    j: usize,
    virial: Option<&mut [f64; 6]>,
    vatom: Option<&mut [[f64; 6]]>,
) {
    let w = [
        -del[0] * fp[0],
        -del[1] * fp[1],
        -del[2] * fp[2],
        -del[0] * fp[1],
        -del[0] * fp[2],
        -del[1] * fp[2],
    ];
    if let Some(gv) = virial {
        for q in 0..6 {
            gv[q] += w[q];
        }
    }
    if let Some(va) = vatom {
        for q in 0..6 {
            va[i][q] += 0.5 * w[q];
            va[j][q] += 0.5 * w[q];
        }
    }
}

/// The slots of [`pairs_parallel`], kept between steps.
#[derive(Default)]
struct Slots {
    outs: Vec<crate::pair::lubricate_lanes::Out>,
    slot: Vec<u32>,
}

thread_local! {
    static SLOTS: std::cell::RefCell<Slots> = std::cell::RefCell::new(Slots::default());
    /// [`compute`]'s list of the pairs inside their cutoff, reused from step to step
    static KS: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}
