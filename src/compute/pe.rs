//! `compute ID group pe` (doc `compute_pe.rst`, LAMMPS `ComputePE`): the potential energy,
//! which the granular pair styles do not have: 0.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "pe",
        status: Status::Done,
        summary: "potential energy (0 for granular pair styles), global scalar",
        usage: "compute ID group pe [pair] [fix] ...",
        notes: "",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, _c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    Ok(Box::new(Pe))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pe;

impl ComputeStyle for Pe {
    fn shape(&self) -> Shape {
        Shape::scalar(true)
    }
    fn extensive(&self, _idx: Option<usize>) -> bool {
        true
    }
    fn compute_scalar(&mut self, _sim: &mut dyn Pointers, _c: &ComputeInfo) -> Result<f64> {
        Ok(0.0)
    }
}
