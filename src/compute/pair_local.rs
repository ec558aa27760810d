//! `compute ID group pair/local value1 value2 ... [cutoff type|radius]` (doc
//! `compute_pair_local.rst`, LAMMPS `ComputePairLocal`): one row per pair of the group closer
//! than the pair cutoff, the values of the granular styles' single() ([`super::local`]).

use super::local::{self, PairValue};
use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "pair/local",
        status: Status::Partial,
        summary: "one row per pair closer than the pair cutoff: dist, eng, force, fx fy fz, p1..p10 of the granular single() (fs1 fs2 fs3 |fs| vn1 vn2 vn3 vt1 vt2 vt3); a local vector or array for dump local",
        usage: "compute ID group pair/local value1 value2 ... [cutoff type|radius]",
        notes: "`dist eng force fx fy fz p1..p10`, `cutoff type|radius`, on the granular styles \
        (their single(): the normal force `ccel`, the tangential force from the stored shear, not \
        rotated); rows sorted by the pair's atom IDs (LAMMPS's follow its binning); a pair across \
        a periodic side uses both atoms' end-of-step velocities, where LAMMPS uses its ghost's \
        mid-step velocity; lubricate and hybrid not yet",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let (values, radius) = local::parse_pair(c.args)?;
    Ok(Box::new(PairLocal { values, radius }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PairLocal {
    pub values: Vec<PairValue>,
    /// `cutoff radius`: pairs closer than the sum of their radii (else the type cutoff)
    pub radius: bool,
}

impl ComputeStyle for PairLocal {
    fn shape(&self) -> Shape {
        Shape {
            local: Some(Shape::columns(self.values.len())),
            ..Shape::scalar(false)
        }
    }
    fn compute_local(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        local::pair_local(sim, c.groupbit, &self.values, self.radius)
    }
}
