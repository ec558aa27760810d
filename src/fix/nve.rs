//! `fix nve`: velocity-Verlet for position and velocity (doc `fix_nve.rst`, LAMMPS
//! `src/fix_nve.cpp`): the translation half of `fix nve/sphere`, the same kicks and drift with
//! `dtfm = dtf / rmass`; angular velocity is left as it is.

use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::nve_sphere::{NveSphere, INERTIA_SPHERE};
use crate::fix::{mask, FixArgs, FixEntry, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "nve",
        status: Status::Done,
        summary: "velocity-Verlet for position and velocity (angular velocity kept as it is)",
        usage: "fix ID group nve",
        notes:
            "no arguments; moves the beads without turning them (angular velocity kept as it is \
        and read by the contacts; torques computed only when a dump writes them)",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(Nve::parse(f.args)?))
}

/// `fix nve`: translation only.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Nve;

impl Nve {
    pub fn parse(a: &Args) -> Result<Nve> {
        if !a.is_empty() {
            return Err(
                Diag::new("fix nve takes no arguments after the style").word(a.word(0, "")?)
            );
        }
        Ok(Nve)
    }

    fn half(&self, sys: &mut System, c: &StepCtx, drift: bool) {
        NveSphere {
            inertia: INERTIA_SPHERE,
        }
        .each(&mut sys.atoms, c.groupbit, c.dt, false, drift);
    }
}

impl FixStyle for Nve {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        mask::INITIAL_INTEGRATE | mask::FINAL_INTEGRATE
    }
    fn initial_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.half(sys, c, true);
        Ok(())
    }
    fn final_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.half(sys, c, false);
        Ok(())
    }
    fn time_integrate(&self) -> bool {
        true
    }
}
