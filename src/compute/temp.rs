//! `compute ID group temp` (doc `compute_temp.rst`, LAMMPS `ComputeTemp`): the kinetic
//! temperature of the group, sum m v^2 / (dof kB), with dof = d N - extra/dof (d the dimension) counted at run
//! setup (`dof_compute`), or at every evaluation with `compute_modify dynamic/dof yes`.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, DofSettings, Shape};
use crate::error::Result;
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
    }))
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Temp {
    pub settings: DofSettings,
    /// the degrees of freedom of the last count
    pub dof: f64,
}

impl Temp {
    /// LAMMPS `ComputeTemp::dof_compute`: dimension N - extra.
    fn count(&mut self, atoms: &crate::atoms::Atoms, groupbit: u32, dimension: usize) {
        let n = super::group_count(atoms, groupbit);
        self.dof = dimension as f64 * n as f64 - self.settings.extra_dof;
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
        self.count(&sim.sys().atoms, c.groupbit, sim.dimension());
        Ok(())
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        if self.settings.dynamic {
            self.count(&sim.sys().atoms, c.groupbit, sim.dimension());
        }
        Ok(super::temperature(
            &sim.sys().atoms,
            c.groupbit,
            self.dof,
            sim.units().boltz(),
        ))
    }
}
