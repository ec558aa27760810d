//! `compute ID group temp/sphere [dof all|rotate]` (doc `compute_temp_sphere.rst`, LAMMPS
//! `ComputeTempSphere`): the temperature of the group's spheres from their translational and
//! rotational kinetic energy (`dof all`, the default) or the rotational one alone (`dof
//! rotate`), with I = 0.4 m R^2.
//!
//! Degrees of freedom (`dof_compute`), counted at run setup, and at every evaluation with
//! `compute_modify dynamic/dof yes`: per atom of the group 6 (`all`) or 3 (`rotate`) for a
//! sphere, 3 or 0 for a point particle (radius 0), in 2d 3 or 1 per disc and 2 or 0 per point;
//! then less extra/dof, which is the dimension by default
//! and 0 for `dof rotate` (LAMMPS 2025 sets it so in the constructor; a later `compute_modify
//! extra/dof` replaces it in both modes), and less the fixes' (fix rigid/small's constraints; before, none of sable's fixes removed
//! any). A negative count with atoms in the group is an error, as in LAMMPS.
//!
//! Scalar: sum (v.v) m + (w.w) 0.4 m R R per atom, in atom order and with LAMMPS's grouping of
//! the products, times 1 / (dof kB) (0 with no degree of freedom); intensive. Vector of 6 (xx
//! yy zz xy xz yz, energy units, no 1/2): m va vb + I wa wb per atom with I = 0.4 m R R computed
//! once per atom (a grouping other than the scalar's); extensive. With `dof rotate` both keep
//! the rotational terms only. As a temperature compute it may be the thermo temperature
//! (`thermo_modify temp`): thermo `ke` is then T dof kB / 2, translation and rotation, and the
//! thermo pressure's kinetic term dof kB T / (3 V).
//!
//! `bias` (a velocity bias from another temperature compute) is not supported yet: sable has
//! no temperature compute with a bias.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, DofSettings, Shape};
use crate::atoms::Atoms;
use crate::error::{Diag, Result};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "temp/sphere",
        status: Status::Partial,
        summary: "temperature of spheres from translational and rotational kinetic energy (or \
        rotational only), global scalar, and the kinetic energy tensor, global vector of 6",
        usage: "compute ID group temp/sphere [bias ID] [dof all|rotate]",
        notes: "`dof all|rotate` (6 or 3 degrees of freedom per sphere, 3 or 0 per point \
        particle; `dof rotate` sets extra/dof to 0 as LAMMPS 2025 does), `compute_modify \
        extra/dof` and `dynamic/dof`, I = 0.4 m R^2; usable as `thermo_modify temp` (thermo ke \
        and press from its dof) and `velocity temp`; reference/lammps/temp_sphere: every column \
        to the bit until the pair sums part the trajectories by round-off (2e-14 after), the \
        same degrees of freedom on every row. `bias` not yet",
    },
    create,
};

/// LAMMPS `INERTIA`: the moment of inertia of a solid sphere over m R^2.
const INERTIA: f64 = 0.4;

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let s = c.args;
    let mut rotate = false;
    let mut k = 0;
    while k < s.len() {
        match s.word(k, "a keyword: dof or bias")? {
            "dof" => {
                rotate = s.choice(k + 1, "the degrees of freedom", &["all", "rotate"])? == "rotate"
            }
            "bias" => {
                s.word(k + 1, "the ID of a temperature compute with a bias")?;
                return Err(Diag::new(
                    "sable does not support compute temp/sphere bias yet (it has no temperature compute with a velocity bias)",
                )
                .word("bias"));
            }
            _ => return Err(s.unknown_keyword(k, &["dof", "bias"])),
        }
        k += 2;
    }
    // LAMMPS: "when computing only the rotational temperature, do not remove DOFs for
    // translation as set by default"
    let settings = DofSettings {
        extra_dof: if rotate { 0.0 } else { sim.dimension() as f64 },
        dynamic: false,
    };
    Ok(Box::new(TempSphere {
        rotate,
        settings,
        dof: 0.0,
    }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TempSphere {
    /// `dof rotate`: the rotational degrees of freedom only
    pub rotate: bool,
    pub settings: DofSettings,
    /// the degrees of freedom of the last count
    pub dof: f64,
}

impl TempSphere {
    /// LAMMPS `ComputeTempSphere::dof_compute`: in 3d 6 or 3 per sphere, 3 or 0 per point
    /// particle; in 2d 3 or 1 per disc, 2 or 0 per point; less extra/dof.
    fn count(
        &mut self,
        atoms: &Atoms,
        c: &ComputeInfo,
        dimension: usize,
        fix_dof: f64,
    ) -> Result<()> {
        let mut count = 0usize;
        let mut natoms = 0usize;
        for i in 0..atoms.len() {
            if atoms.mask[i] & c.groupbit == 0 {
                continue;
            }
            natoms += 1;
            count += match (atoms.radius[i] == 0.0, self.rotate, dimension == 2) {
                (true, false, false) => 3,
                (true, true, _) => 0,
                (false, false, false) => 6,
                (false, true, false) => 3,
                (true, false, true) => 2,
                (false, false, true) => 3,
                (false, true, true) => 1,
            };
        }
        // less the fixes' (rigid bodies: LAMMPS `fix_dof`)
        self.dof = count as f64 - (self.settings.extra_dof + fix_dof);
        if self.dof < 0.0 && natoms > 0 {
            return Err(Diag::new(format!(
                "compute {} (temp/sphere) has {} degrees of freedom for its {natoms} atoms: lower compute_modify extra/dof (LAMMPS: Temperature compute degrees of freedom < 0)",
                c.id, self.dof
            ))
            .word(c.id.clone()));
        }
        Ok(())
    }
}

impl ComputeStyle for TempSphere {
    fn shape(&self) -> Shape {
        Shape {
            vector: 6,
            ..Shape::scalar(true)
        }
    }
    /// The scalar is intensive, the tensor extensive (LAMMPS `extscalar` 0, `extvector` 1).
    fn extensive(&self, idx: Option<usize>) -> bool {
        idx.is_some()
    }
    fn tempflag(&self) -> bool {
        true
    }
    fn dof(&self) -> f64 {
        self.dof
    }
    fn dof_settings(&mut self) -> Option<&mut DofSettings> {
        Some(&mut self.settings)
    }
    fn init(&mut self, sim: &dyn Pointers, c: &ComputeInfo) -> Result<()> {
        self.count(
            &sim.sys().atoms,
            c,
            sim.dimension(),
            crate::fix::fix_dof(sim, c.groupbit),
        )
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        let a = &sim.sys().atoms;
        let mut t = 0.0;
        for i in 0..a.len() {
            if a.mask[i] & c.groupbit == 0 {
                continue;
            }
            let (v, w, m, r) = (&a.v[i], &a.omega[i], a.rmass[i], a.radius[i]);
            if !self.rotate {
                t += (v.x * v.x + v.y * v.y + v.z * v.z) * m;
            }
            t += (w.x * w.x + w.y * w.y + w.z * w.z) * INERTIA * m * r * r;
        }
        if self.settings.dynamic {
            self.count(
                &sim.sys().atoms,
                c,
                sim.dimension(),
                crate::fix::fix_dof(sim, c.groupbit),
            )?;
        }
        // tfactor = mvv2e / (dof kB), mvv2e = 1 in the units sable has
        let tfactor = if self.dof > 0.0 {
            1.0 / (self.dof * sim.units().boltz())
        } else {
            0.0
        };
        Ok(t * tfactor)
    }
    fn compute_vector(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        let a = &sim.sys().atoms;
        let mut t = [0.0; 6];
        for i in 0..a.len() {
            if a.mask[i] & c.groupbit == 0 {
                continue;
            }
            let (v, w, m, r) = (&a.v[i], &a.omega[i], a.rmass[i], a.radius[i]);
            if !self.rotate {
                t[0] += m * v.x * v.x;
                t[1] += m * v.y * v.y;
                t[2] += m * v.z * v.z;
                t[3] += m * v.x * v.y;
                t[4] += m * v.x * v.z;
                t[5] += m * v.y * v.z;
            }
            let inertia = INERTIA * m * r * r;
            t[0] += inertia * w.x * w.x;
            t[1] += inertia * w.y * w.y;
            t[2] += inertia * w.z * w.z;
            t[3] += inertia * w.x * w.y;
            t[4] += inertia * w.x * w.z;
            t[5] += inertia * w.y * w.z;
        }
        // times mvv2e = 1
        Ok(t.to_vec())
    }
}
