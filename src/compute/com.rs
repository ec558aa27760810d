//! `compute ID group com` (doc `compute_com.rst`, LAMMPS `ComputeCOM`): the centre of mass of
//! the group from the unwrapped positions, a global vector of 3, with the group's mass taken at
//! run setup (`ComputeCOM::init`).

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::group::Members;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "com",
        status: Status::Done,
        summary: "centre of mass of the group (unwrapped), global vector of 3",
        usage: "compute ID group com",
        notes: "mass from the run setup, as LAMMPS",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    c.args.count(0, 0, "ID group com")?;
    Ok(Box::new(Com { masstotal: 0.0 }))
}

#[derive(Clone, Debug, PartialEq)]
pub struct Com {
    /// the group's mass at the last run setup
    pub masstotal: f64,
}

impl ComputeStyle for Com {
    fn shape(&self) -> Shape {
        Shape {
            vector: 3,
            ..Shape::scalar(false)
        }
    }
    fn init(&mut self, sim: &dyn Pointers, c: &ComputeInfo) -> Result<()> {
        self.masstotal = Members::of(
            &sim.sys().atoms,
            sim.sys().domain.as_ref(),
            c.groupbit,
            None,
        )
        .mass();
        Ok(())
    }
    fn compute_vector(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        let m = Members::of(
            &sim.sys().atoms,
            sim.sys().domain.as_ref(),
            c.groupbit,
            None,
        );
        let x = m.xcm(self.masstotal);
        Ok(vec![x[0], x[1], x[2]])
    }
}
