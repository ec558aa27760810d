//! `mass` (doc `mass.rst`): refused, as LAMMPS refuses it for atom_style sphere.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

pub fn mass(_sim: &mut Sim, _a: &Args) -> Result<()> {
    Err(Diag::new(
        "atom_style sphere has a mass per atom, not per type: set it with 'set ... density' or 'set ... mass'",
    ))
}
