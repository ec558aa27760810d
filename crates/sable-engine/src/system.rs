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
    /// the mass each atom has in a contact (LAMMPS's granular pair styles and fix wall/gran:
    /// `rmass[i]`, or its rigid body's mass `mass_rigid[i]` when it is in one), set by a
    /// rigid-body fix at each neighbor build; empty: the atoms' own masses
    pub mass_rigid: Vec<f64>,
    /// molecules an inserting fix has just created, for the rigid-body fix that owns them
    /// (LAMMPS `FixRigidSmall::set_molecule`, which fix pour calls), taken by the run after the
    /// insertion
    pub new_molecules: Vec<NewMolecule>,
}

/// A molecule an inserting fix created from a template (LAMMPS `Fix::set_molecule`'s
/// arguments).
#[derive(Clone, Debug, PartialEq)]
pub struct NewMolecule {
    /// the ID of the fix that makes it a rigid body
    pub fix: String,
    /// the index of its first atom (its atoms are `first..end`)
    pub first: usize,
    /// one past the index of its last atom
    pub end: usize,
    /// the atom ID before its first atom's (its atoms are `tagprev + 1 ..`)
    pub tagprev: i64,
    /// where its geometric center was put
    pub xgeom: [f64; 3],
    /// the velocity of its atoms
    pub vcm: [f64; 3],
    /// its rotation from the template (about the geometric center)
    pub quat: [f64; 4],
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
