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
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "freeze",
        status: Status::Partial,
        summary:
            "beads held still: zero force and torque; contacts with them use the other bead's mass",
        usage: "fix ID group freeze",
        notes: "no arguments; force and torque of the group zeroed at `post_force` (fix order), \
        contacts with a frozen bead take the other bead's mass (LAMMPS `freeze_group_bit`), one \
        `fix freeze` per deck; its global vector (`f_ID[1..3]`, the force before zeroing) not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    // LAMMPS: "More than one fix freeze" (the pair styles read one freeze group)
    if let Some(other) = sim
        .fixes()
        .values()
        .find(|o| o.state.freezes() && o.id != f.id)
    {
        return Err(Diag::new(format!(
            "more than one fix freeze: fix {} already freezes group {} (the granular pair styles take one frozen group)",
            other.id, other.group
        ))
        .word(f.id));
    }
    Ok(Box::new(Freeze::parse(f.args)?))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Freeze;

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
    fn zero(&self, atoms: &mut Atoms, groupbit: u32) {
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

impl FixStyle for Freeze {
    fn setmask(&self) -> u32 {
        mask::POST_FORCE
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.zero(&mut sys.atoms, c.groupbit);
        Ok(())
    }
    fn freezes(&self) -> bool {
        true
    }
    fn plan_notes(&self, f: &crate::fix::FixInfo) -> Vec<String> {
        vec![format!(
            "fix {} freeze: group {} held still; its contacts take the other bead's mass as effective mass",
            f.id, f.group
        )]
    }
}
