//! `compute ID group ke` (doc `compute_ke.rst`, LAMMPS `ComputeKE`): the translational kinetic
//! energy of the group, 1/2 sum m v^2.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "ke",
        status: Status::Done,
        summary: "translational kinetic energy, global scalar (extensive)",
        usage: "compute ID group ke",
        notes: "",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    c.args.count(0, 0, "ID group ke")?;
    Ok(Box::new(Ke))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ke;

impl ComputeStyle for Ke {
    fn shape(&self) -> Shape {
        Shape::scalar(true)
    }
    fn extensive(&self, _idx: Option<usize>) -> bool {
        true
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        Ok(0.5 * super::sum_mv2(&sim.sys().atoms, c.groupbit))
    }
}
