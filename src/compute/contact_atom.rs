//! `compute ID group contact/atom [group2]` (doc `compute_contact_atom.rst`, LAMMPS
//! `ComputeContactAtom`): for each atom of the group, the number of atoms of the second group
//! (default all) it touches, from the pairs of [`super::cells::for_each_pair_within`].

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "contact/atom",
        status: Status::Done,
        summary: "per-atom number of touching beads (distance <= sum of radii), optionally of a second group",
        usage: "compute ID group contact/atom [group2-ID]",
        notes: "distance <= sum of radii (LAMMPS's test); optional second group",
    },
    create,
};

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let s = c.args;
    s.count(0, 1, "ID group contact/atom [group2-ID]")?;
    let group2 = s.get(0).unwrap_or("all").to_string();
    sim.groups().require(&group2)?;
    Ok(Box::new(ContactAtom { group2 }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ContactAtom {
    /// the second group: only its atoms are counted as contacts
    pub group2: String,
}

impl ComputeStyle for ContactAtom {
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(0),
            ..Shape::scalar(false)
        }
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        contact_atom(sim, c.groupbit, &self.group2)
    }
}

/// `ComputeContactAtom::compute_peratom`: for each atom of the group, the number of atoms of
/// `group2` it touches (distance not above the sum of the radii). Each pair counts for both atoms.
pub(crate) fn contact_atom(sim: &dyn Pointers, bit: u32, group2: &str) -> Result<Vec<f64>> {
    let bit2 = sim.groups().require(group2)?;
    let a = &sim.sys().atoms;
    let d = sim.sys().domain()?;
    let maxrad = a.radius.iter().copied().fold(0.0, f64::max);
    let mut count = vec![0.0; a.len()];
    // a touching pair is closer than 2 maxrad; nudged up so that exact touching is found
    let cut = 2.0 * maxrad * (1.0 + 1e-12) + f64::MIN_POSITIVE;
    super::cells::for_each_pair_within(d, &a.x, cut, |i, j, rsq| {
        let radsum = a.radius[i] + a.radius[j];
        if rsq <= radsum * radsum {
            if a.mask[i] & bit != 0 && a.mask[j] & bit2 != 0 {
                count[i] += 1.0;
            }
            if a.mask[j] & bit != 0 && a.mask[i] & bit2 != 0 {
                count[j] += 1.0;
            }
        }
    });
    Ok(count)
}
