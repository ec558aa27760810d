//! Input and output files: thermo and log lines, dumps, data files, restart files.

pub mod data;
pub mod dump;

pub mod frames;
pub mod output;
pub mod restart;

pub mod thermo;

// the reader of LAMMPS dumps, in the primitives crate (crates/sable-core) as `sable analyze` reads
// dumps too
pub use sable_core::dump_read;

use crate::io::dump::Dump;
use crate::io::output::Output;
use crate::io::restart::Pending;
use crate::io::thermo::Thermo;
use crate::pointers::Pointers;
use indexmap::IndexMap;

/// `restart N root [root2]`
#[derive(Clone, Debug, PartialEq)]
pub struct RestartSettings {
    pub every: i64,
    pub roots: Vec<String>,
    /// which of two toggled files comes next
    pub toggle: usize,
}

/// What the outputs reach of the deck: what the styles reach ([`Pointers`]) and LAMMPS's
/// `output` (thermo, dumps, restart settings), the log, and the run's clocks. The deck
/// ([`crate::sim::Sim`]) implements it; the outputs take `&mut dyn OutputPointers`, which
/// coerces to `&mut dyn Pointers` for the styles they read.
pub trait OutputPointers: Pointers {
    /// the screen and the log
    fn out(&mut self) -> &mut Output;
    fn thermo(&self) -> &Thermo;
    fn thermo_mut(&mut self) -> &mut Thermo;
    fn dumps(&self) -> &IndexMap<String, Dump>;
    fn dumps_mut(&mut self) -> &mut IndexMap<String, Dump>;
    fn restart(&self) -> Option<&RestartSettings>;
    fn restart_mut(&mut self) -> Option<&mut RestartSettings>;
    /// per-atom fix data and forces read from a restart file, waiting for their readers
    fn pending(&self) -> &Pending;
    fn pending_mut(&mut self) -> &mut Pending;
    fn timers(&self) -> &crate::engine::Timers;
    /// start of the current run's loop (thermo `cpu`)
    fn loop_started(&self) -> Option<std::time::Instant>;
    /// number of threads for the engine
    fn nthreads(&self) -> usize;
    /// First step of the current/last run and its last step.
    fn run_first(&self) -> i64;
    fn run_last(&self) -> i64;
    /// the command being executed, for messages
    fn current(&self) -> Option<&(crate::error::Origin, String)>;
    /// The run's check for atoms that are not finite numbers (`run::stability`), for the
    /// outputs that would write them.
    fn non_finite(&self) -> Option<crate::error::Diag>;
    /// The skin the plan chooses and, when it is not LAMMPS's default, why (`run::plan::choose_skin`).
    fn choose_skin(&self) -> (f64, Option<String>);
}
