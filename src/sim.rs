//! The state a deck builds, command by command (LAMMPS's `LAMMPS` instance with its `Domain`,
//! `Atom`, `Force`, `Modify`, `Output`, `Update` and `Neighbor` parts).
//!
//! Commands validate their arguments and record settings here; nothing heavy happens until a
//! `run`, when [`crate::run::plan::Plan`] decides what the engine must compute.

use crate::compute::Compute;
use crate::domain::{Bound, Boundary, Domain, Lattice, Region};
use crate::engine::system::System;
use crate::error::{Diag, Origin, Result};
use crate::fix::Fix;
use crate::group::Groups;
use crate::input::variables::Variables;
use crate::io::dump::Dump;
use crate::io::output::Output;
use crate::io::restart::Pending;
use crate::io::thermo::Thermo;
use crate::pair::PairStyle;
use crate::pointers::Bead;
use crate::units::Units;
use indexmap::IndexMap;
use std::time::Instant;

mod impls;

// moved down to the layers that use them, kept here under their old paths
pub use crate::engine::Timers;
pub use crate::io::RestartSettings;

pub struct Sim {
    /// what the engine steps: atoms, box, neighbor lists, sort, step and time
    pub sys: crate::engine::system::System,
    pub units: Units,
    pub units_set: bool,
    pub atom_style: Option<String>,
    pub dimension: usize,
    pub boundary: Boundary,
    pub newton_pair: bool,
    pub comm_vel: bool,
    /// `comm_style tiled` (LAMMPS `comm->style`): no effect on one process, but LAMMPS's tiled
    /// communication refuses a contact history with newton on, and `rcb` balancing needs it
    pub comm_tiled: bool,
    /// `neighbor SKIN multi` was given (what `comm_modify mode multi` needs in LAMMPS)
    pub neighbor_multi: bool,
    pub lattice: Lattice,
    pub ntypes: usize,
    pub groups: Groups,
    pub regions: IndexMap<String, Region>,
    /// the pair style (LAMMPS `force->pair`)
    pub pair: Option<Box<dyn PairStyle>>,
    /// Counts the readers of computes (each thermo line, dump frame, averaging or print fix
    /// invocation, command): LAMMPS clears its computes' "invoked" flags at the start of each
    /// such reader (`Modify::clearstep_compute`), so a compute read twice by one reader is
    /// computed once and read by two readers twice. Computes with a state that changes when they
    /// are computed (`msd average yes`) key their cached value on it.
    pub read_epoch: u64,
    pub fixes: IndexMap<String, Fix>,
    pub computes: IndexMap<String, Compute>,
    pub dumps: IndexMap<String, Dump>,
    pub thermo: Thermo,
    pub restart: Option<RestartSettings>,
    pub vars: Variables,
    pub out: Output,
    pub timers: Timers,
    pub started: Instant,
    /// start of the current run's loop (thermo `cpu`: seconds since, 0 at the setup output)
    pub loop_started: Option<Instant>,
    /// the command being executed, for run-time error messages
    pub current: Option<(Origin, String)>,
    /// one-line notes already printed (legacy forms, chosen defaults), printed once each
    pub notes_done: std::collections::HashSet<String>,
    /// the deck's own directory-creating policy: make output folders that do not exist
    pub create_dirs: bool,
    /// runs so far (the first run prints the neighbor-list info block)
    pub nruns: usize,
    /// First step of the current/last run and its last step (for `run ... start/stop`).
    pub run_first: i64,
    pub run_last: i64,
    /// inside a run (formulas like ramp() depend on it)
    pub running: bool,
    /// number of threads for the engine
    pub nthreads: usize,
    /// `-stop-after N`: each run stops after at most N steps (a quick look at a long deck)
    pub max_run_steps: Option<i64>,
    /// the run was stopped by a signal
    pub interrupted: bool,
    /// `-stability stop|warn|off`: what the run's stability checks do (run::stability)
    pub stability: crate::run::stability::mode::Mode,
    /// `sable check`: commands are validated and recorded, `run` prints the plan instead of
    /// running, nothing is written
    pub check_mode: bool,
    /// in check mode, the bead sample of the previous run (atoms are not created there)
    pub check_bead: Option<Bead>,
    /// pair virial (xx yy zz xy xz yz) of the current step, when output needed it
    pub virial: Option<[f64; 6]>,
    /// per-atom pair virial of the current step, when a dumped stress/atom needs it
    pub vatom: Option<Vec<[f64; 6]>>,
    /// per-atom fix data read from a restart file, waiting for its fix
    pub pending: crate::io::restart::Pending,
    /// the input reader's state: jumps, labels, `next`, `quit`
    pub control: crate::input::control::Control,
}

impl Sim {
    pub fn new(out: Output) -> Sim {
        let units = Units::Lj;
        let mut s = Sim {
            sys: crate::engine::system::System {
                dt: units.default_dt(),
                ..Default::default()
            },
            units,
            units_set: false,
            atom_style: None,
            dimension: 3,
            boundary: [[Bound::Periodic; 2]; 3],
            newton_pair: true,
            comm_vel: false,
            comm_tiled: false,
            neighbor_multi: false,
            lattice: Lattice::default(),
            ntypes: 0,
            groups: Groups::default(),
            regions: IndexMap::new(),
            pair: None,
            read_epoch: 0,
            fixes: IndexMap::new(),
            computes: IndexMap::new(),
            dumps: IndexMap::new(),
            thermo: Thermo::default(),
            restart: None,
            vars: Variables::default(),
            out,
            timers: Timers::default(),
            started: Instant::now(),
            loop_started: None,
            current: None,
            notes_done: Default::default(),
            create_dirs: true,
            nruns: 0,
            run_first: 0,
            run_last: 0,
            running: false,
            nthreads: crate::threads::from_environment(),
            pending: Default::default(),
            virial: None,
            max_run_steps: None,
            interrupted: false,
            stability: Default::default(),
            check_mode: false,
            check_bead: None,
            vatom: None,
            control: Default::default(),
        };
        s.add_default_computes();
        s
    }

    /// LAMMPS creates `thermo_temp`, `thermo_press` and `thermo_pe` with the Output class.
    pub(crate) fn add_default_computes(&mut self) {
        for c in crate::compute::table::defaults() {
            self.computes.insert(c.id.clone(), c);
        }
    }

    pub(crate) fn domain(&self) -> Result<&Domain> {
        self.sys.domain()
    }

    /// elapsed simulated time (thermo keyword `time`)
    pub fn time(&self) -> f64 {
        self.sys.time()
    }

    /// The skin the engine uses: the deck's, else LAMMPS's default for the units.
    pub fn skin(&self) -> f64 {
        self.sys
            .neigh_settings
            .skin
            .unwrap_or(self.units.default_skin())
    }

    /// Print a one-line note once per distinct text.
    pub(crate) fn note_once(&mut self, text: &str) {
        if self.notes_done.insert(text.to_string()) {
            self.out.line(&format!("sable: {text}"));
        }
    }

    pub fn warn(&mut self, text: &str) {
        self.out.warning(text);
    }

    /// A warning printed once per distinct text.
    pub(crate) fn warn_once(&mut self, text: &str) {
        if self.notes_done.insert(format!("W:{text}")) {
            self.out.warning(text);
        }
    }

    pub fn region(&self, id: &str) -> Result<&Region> {
        self.regions.get(id).ok_or_else(|| {
            let mut d = Diag::new(format!(
                "no region with this ID{}",
                if self.regions.is_empty() {
                    String::new()
                } else {
                    format!(
                        ": defined regions are {}",
                        self.regions.keys().cloned().collect::<Vec<_>>().join(", ")
                    )
                }
            ))
            .word(id);
            if let Some(h) = crate::error::did_you_mean(id, self.regions.keys().map(|s| s.as_str()))
            {
                d = d.help(h);
            }
            d
        })
    }
}
