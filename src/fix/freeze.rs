//! `fix freeze`: beads that do not move (doc `fix_freeze.rst`, LAMMPS `src/GRANULAR/fix_freeze.cpp`).
//!
//! At `post_force`, in fix order, the force and torque of the group's atoms are set to zero, so
//! an integrator leaves them where they are (at rest if they start at rest). The granular pair
//! styles see the group too: a contact with a frozen bead uses the other bead's mass as the
//! effective mass (`meff = mj` when i is frozen, `meff = mi` when j is; LAMMPS's
//! `freeze_group_bit`), as for a wall of infinite mass. Walls of frozen beads are how the
//! report's fluid study runs on LAMMPS 2025 (issue 7). The fix's global vector (the force on the
//! group before it is zeroed) is not provided yet.

use crate::atoms::Atoms;
use crate::commands::args::Args;
use crate::error::{Diag, Result};

#[derive(Clone, Debug, PartialEq)]
pub struct Freeze;

impl Freeze {
    pub fn parse(a: &Args) -> Result<Freeze> {
        if !a.is_empty() {
            return Err(
                Diag::new("fix freeze takes no arguments after the style").word(a.word(0, "")?)
            );
        }
        Ok(Freeze)
    }

    /// f = 0 and torque = 0 for the group's atoms.
    pub fn post_force(&self, atoms: &mut Atoms, groupbit: u32) {
        let Atoms {
            mask, f, torque, ..
        } = atoms;
        for ((m, f), t) in mask.iter().zip(f.iter_mut()).zip(torque.iter_mut()) {
            if m & groupbit != 0 {
                *f = Default::default();
                *t = Default::default();
            }
        }
    }
}
