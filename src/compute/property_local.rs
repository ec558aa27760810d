//! `compute ID group property/local patom1 patom2 ptype1 ptype2 [cutoff type|radius]` (doc
//! `compute_property_local.rst`, LAMMPS `ComputePropertyLocal`): the atom IDs and types of the
//! rows of pair/local, in the same order ([`super::local`]).

use super::local::{self, PropertyValue};
use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "property/local",
        status: Status::Partial,
        summary: "the atom IDs and types (patom1 patom2 ptype1 ptype2) of the rows of pair/local, for dump local",
        usage: "compute ID group property/local attribute1 attribute2 ... [cutoff type|radius]",
        notes: "`patom1 patom2 ptype1 ptype2`, `cutoff type|radius`: the rows of pair/local; \
        bond, angle, dihedral and improper properties do not apply (no bonds)",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let (values, radius) = local::parse_property(c.args)?;
    Ok(Box::new(PropertyLocal { values, radius }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PropertyLocal {
    pub values: Vec<PropertyValue>,
    /// `cutoff radius`: pairs closer than the sum of their radii (else the type cutoff)
    pub radius: bool,
}

impl ComputeStyle for PropertyLocal {
    fn shape(&self) -> Shape {
        Shape {
            local: Some(Shape::columns(self.values.len())),
            ..Shape::scalar(false)
        }
    }
    fn compute_local(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        local::property_local(sim, c.groupbit, &self.values, self.radius)
    }
}
