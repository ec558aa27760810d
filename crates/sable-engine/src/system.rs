//! [`System`]: what the engine steps (LAMMPS's `Atom`, `Domain`, `Neighbor` and `Update` parts):
//! the per-atom columns, the box, the neighbor lists, the sort schedule, the step and the time.
//! The deck's other state (styles, outputs, variables, the reader) stays in the root crate's
//! `Sim`, which owns one `System`.

use crate::atoms::Atoms;
use crate::domain::Domain;
use crate::error::{Diag, Result};
use crate::neighbor::{NeighList, NeighSettings};
use crate::sort::AtomSort;

/// The state the Verlet step works on.
#[derive(Debug, Default)]
pub struct System {
    /// the per-atom columns (LAMMPS `Atom`)
    pub atoms: Atoms,
    /// LAMMPS `atom->natoms`: the count thermo compares with to detect lost atoms
    pub natoms: u64,
    /// the simulation box, once `create_box`, `read_data` or `read_restart` made it
    pub domain: Option<Domain>,
    /// the granular pair list (cutoff + skin), with its contact history
    pub neigh: NeighList,
    /// the list of the lubricated pairs (cutoff + skin), rebuilt with the granular one
    pub neigh_lub: NeighList,
    /// `neighbor` and `neigh_modify` settings
    pub neigh_settings: NeighSettings,
    /// `atom_modify sort` and the sort schedule (LAMMPS `Atom::sort`)
    pub sort: AtomSort,
    /// the time step (LAMMPS `update->dt`)
    pub dt: f64,
    /// the current step (LAMMPS `update->ntimestep`)
    pub step: i64,
    /// elapsed time at `atime_step` (LAMMPS `update->atime`)
    pub atime: f64,
    /// the step at which `atime` was last set (LAMMPS `update->atimestep`)
    pub atime_step: i64,
}

impl System {
    /// The box, or the error a command that needs one gives before it exists.
    pub fn domain(&self) -> Result<&Domain> {
        self.domain
            .as_ref()
            .ok_or_else(|| Diag::new("this command needs a simulation box: use create_box, read_data or read_restart first"))
    }

    /// elapsed simulated time (thermo keyword `time`)
    pub fn time(&self) -> f64 {
        self.atime + (self.step - self.atime_step) as f64 * self.dt
    }
}
