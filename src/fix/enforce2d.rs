//! `fix enforce2d`: keep a 2d run in its plane (doc `fix_enforce2d.rst`, LAMMPS
//! `src/fix_enforce2d.cpp`).
//!
//! At `post_force`, in fix order (so after the forces of the fixes defined before it), and in
//! the run's setup: vz = 0 and fz = 0, and for finite-size particles the in-plane components of
//! the angular velocity and the torque, omega_x = omega_y = 0 and tau_x = tau_y = 0. A disc then
//! only spins about z. The run's integrator does the rest: with fz = 0 and vz = 0 a bead at z = 0
//! stays there. LAMMPS asks for the fix to come after the fixes that have their own 2d hook
//! (`enforce2d_flag`: fix rigid/small), and refuses it in 3d. LAMMPS's enforce2d then calls
//! their hook; sable's rigid fix applies its own at its setup and final integration, where
//! LAMMPS applies it too, which leaves the same bodies (nothing reads them in between).

use crate::atoms::{Atoms, V3};
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "enforce2d",
        status: Status::Done,
        summary: "keeps a 2d run in its plane: vz, fz, and the in-plane omega and torque are zero",
        usage: "fix ID group enforce2d",
        notes: "no arguments; at `post_force` in fix order and at setup: vz = fz = 0, omega_x = \
        omega_y = 0, torque_x = torque_y = 0 (LAMMPS `FixEnforce2D::post_force`); 2d runs only",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    if !f.args.is_empty() {
        return Err(
            Diag::new("fix enforce2d takes no arguments after the style").word(f.args.word(0, "")?),
        );
    }
    Ok(Box::new(Enforce2d))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Enforce2d;

impl Enforce2d {
    fn apply(atoms: &mut Atoms, groupbit: u32) {
        let Atoms {
            mask,
            v,
            f,
            omega,
            torque,
            ..
        } = atoms;
        for i in 0..mask.len() {
            if mask[i] & groupbit != 0 {
                v[i].z = 0.0;
                f[i].z = 0.0;
                omega[i] = V3::new(0.0, 0.0, omega[i].z);
                torque[i] = V3::new(0.0, 0.0, torque[i].z);
            }
        }
    }
}

impl FixStyle for Enforce2d {
    fn setmask(&self) -> u32 {
        mask::POST_FORCE
    }
    fn init(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<()> {
        if sim.dimension() == 3 {
            return Err(Diag::new(
                "fix enforce2d is for 2d runs: this one is 3d (LAMMPS: Cannot use fix enforce2d with 3d simulation)",
            )
            .word(f.id.clone()));
        }
        // LAMMPS FixEnforce2D::init: the fixes with a 2d hook of their own (rigid bodies) come
        // first, as enforce2d calls their hook after its own zeroing
        let mut seen_self = false;
        for g in sim.fixes().values() {
            if g.id == f.id {
                seen_self = true;
            } else if seen_self && g.state.enforce2d_flag() {
                return Err(Diag::new(format!(
                    "fix {} must be defined after fix {} {} (LAMMPS: Fix enforce2d must be defined after fix {})",
                    f.id, g.id, g.style, g.style
                ))
                .word(f.id.clone()));
            }
        }
        Ok(())
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        Self::apply(&mut sys.atoms, c.groupbit);
        Ok(())
    }
}
