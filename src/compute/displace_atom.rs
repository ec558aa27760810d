//! `compute ID group displace/atom` (doc `compute_displace_atom.rst`, LAMMPS
//! `ComputeDisplaceAtom`): each atom's displacement from its unwrapped position when the compute
//! was defined (or when the atom was created later: `set_arrays`), 4 columns dx dy dz |d|. The
//! reference positions are a per-atom column of width 3 ([`crate::atoms::Atoms::extra`], owner
//! `compute:<ID>`), which moves with the atoms.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::atoms::ColumnId;
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "displace/atom",
        status: Status::Done,
        summary: "per-atom displacement, 4 columns (dx dy dz |d|)",
        usage: "compute ID group displace/atom",
        notes: "dx dy dz |d| from the position when defined (or at insertion)",
    },
    create,
};

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    c.args.count(0, 0, "ID group displace/atom")?;
    // reference: the unwrapped position now (LAMMPS ComputeDisplaceAtom constructor)
    let d = sim.sys().domain().map_err(|e| c.plain(e))?.clone();
    let a = &sim.sys().atoms;
    let xu: Vec<[f64; 3]> = (0..a.len())
        .map(|i| {
            let u = d.unmap(&a.x[i], &a.image[i]);
            [u.x, u.y, u.z]
        })
        .collect();
    let e = sim.sys_mut().atoms.extra_mut(&c.extra_key(), 3);
    for (i, u) in xu.iter().enumerate() {
        e.data[3 * i..3 * i + 3].copy_from_slice(u);
    }
    Ok(Box::new(DisplaceAtom { column: e.id }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DisplaceAtom {
    /// the reference positions, 3 per atom
    pub column: ColumnId,
}

impl ComputeStyle for DisplaceAtom {
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(4),
            ..Shape::scalar(false)
        }
    }
    fn set_arrays(&self, sys: &mut System, _c: &ComputeInfo, first: usize) {
        let Some(d) = sys.domain.as_ref() else {
            return;
        };
        let n = sys.atoms.len();
        let xu: Vec<crate::atoms::V3> = (first..n)
            .map(|i| d.unmap(&sys.atoms.x[i], &sys.atoms.image[i]))
            .collect();
        if let Some(e) = sys.atoms.column_mut(self.column) {
            for (k, u) in xu.iter().enumerate() {
                let i = first + k;
                e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
            }
        }
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        let d = sim.sys().domain()?;
        let a = &sim.sys().atoms;
        let n = a.len();
        let r = match a.column(self.column) {
            Some(e) if e.data.len() == 3 * n => &e.data,
            _ => {
                return Err(Diag::new(
                    "compute displace/atom has lost its reference positions: define it again",
                )
                .word(c.id.clone()))
            }
        };
        let mut data = vec![0.0; 4 * n];
        for i in 0..n {
            if a.mask[i] & c.groupbit != 0 {
                let u = d.unmap(&a.x[i], &a.image[i]);
                let dd = [u.x - r[3 * i], u.y - r[3 * i + 1], u.z - r[3 * i + 2]];
                data[4 * i..4 * i + 3].copy_from_slice(&dd);
                data[4 * i + 3] = (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]).sqrt();
            }
        }
        Ok(data)
    }
}
