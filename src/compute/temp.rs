//! `compute ID group temp` (doc `compute_temp.rst`, LAMMPS `ComputeTemp`): the kinetic
//! temperature of the group, sum m v^2 / (dof kB), with dof = d N - extra/dof (d the dimension) counted at run
//! setup (`dof_compute`), or at every evaluation with `compute_modify dynamic/dof yes`.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, DofSettings, Shape};
use crate::error::{Diag, Result};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "temp",
        status: Status::Done,
        summary: "kinetic temperature, global scalar",
        usage: "compute ID group temp",
        notes: "`thermo_temp` exists by default; `dynamic/dof`",
    },
    create,
};

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    c.args.count(0, 0, "ID group temp")?;
    Ok(Box::new(Temp {
        settings: DofSettings::for_dimension(sim.dimension()),
        dof: 0.0,
        natoms: 0,
    }))
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Temp {
    pub settings: DofSettings,
    /// the degrees of freedom of the last count
    pub dof: f64,
    /// the atoms of the last count
    pub natoms: usize,
}

impl Temp {
    /// LAMMPS `ComputeTemp::dof_compute`: dimension N - extra.
    /// less the fixes' (rigid bodies: `fix_dof`).
    fn count(&mut self, sim: &dyn Pointers, groupbit: u32) {
        let n = super::group_count(&sim.sys().atoms, groupbit);
        let fix_dof = crate::fix::fix_dof(sim, groupbit);
        self.natoms = n;
        self.dof = sim.dimension() as f64 * n as f64 - (self.settings.extra_dof + fix_dof);
    }
}

impl ComputeStyle for Temp {
    fn shape(&self) -> Shape {
        Shape::scalar(true)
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
        self.count(sim, c.groupbit);
        Ok(())
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        if self.settings.dynamic {
            self.count(sim, c.groupbit);
        }
        if self.dof < 0.0 && self.natoms > 0 {
            return Err(Diag::new(format!(
                "compute {} (temp) has {} degrees of freedom for its {} atoms{} (LAMMPS: Temperature compute degrees of freedom < 0)",
                c.id,
                self.dof,
                self.natoms,
                if crate::fix::fix_dof(sim, c.groupbit) > 0.0 {
                    ": the rigid bodies' constraints remove more than the 2 or 3 per atom it counts (fix rigid/small removes the spheres' rotations too): use compute temp/sphere, as LAMMPS's 2025 examples do (thermo_modify temp)"
                } else {
                    ""
                }
            ))
            .word(c.id.clone()));
        }
        Ok(super::temperature(
            &sim.sys().atoms,
            c.groupbit,
            self.dof,
            sim.units().boltz(),
        ))
    }
}
