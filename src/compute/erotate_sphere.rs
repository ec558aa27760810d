//! `compute ID group erotate/sphere` (doc `compute_erotate_sphere.rst`, LAMMPS
//! `ComputeERotateSphere`): the rotational kinetic energy of the group's spheres, 1/2 I w^2 with
//! I = 0.4 m R^2.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::atoms::Atoms;
use crate::error::Result;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "erotate/sphere",
        status: Status::Done,
        summary: "rotational kinetic energy of spheres, global scalar (extensive)",
        usage: "compute ID group erotate/sphere",
        notes: "1/2 I w^2, I = 0.4 m R^2",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    c.args.count(0, 0, "ID group erotate/sphere")?;
    Ok(Box::new(ErotateSphere))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ErotateSphere;

/// 1/2 * 0.4 * sum m R^2 w^2 (LAMMPS multiplies by INERTIA*0.5 at the end)
pub(crate) fn erotate_sphere(atoms: &Atoms, groupbit: u32) -> f64 {
    let mut e = 0.0;
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit != 0 {
            let w = &atoms.omega[i];
            let r = atoms.radius[i];
            e += (w.x * w.x + w.y * w.y + w.z * w.z) * r * r * atoms.rmass[i];
        }
    }
    e * 0.5 * 0.4
}

impl ComputeStyle for ErotateSphere {
    fn shape(&self) -> Shape {
        Shape::scalar(true)
    }
    fn extensive(&self, _idx: Option<usize>) -> bool {
        true
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        Ok(erotate_sphere(&sim.sys().atoms, c.groupbit))
    }
}
