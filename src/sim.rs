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
use crate::input::variables::{self, Variables};
use crate::io::dump::Dump;
use crate::io::output::Output;
use crate::io::restart::Pending;
use crate::io::thermo::Thermo;
use crate::io::OutputPointers;
use crate::pair::gran_hooke_history::GranPair;
use crate::pair::hybrid::Hybrid;
use crate::pair::lubricate::Lubricate;
use crate::pair::PairStyle;
use crate::pointers::Bead;
use crate::pointers::{Parts, Pointers};
use crate::units::Units;
use indexmap::IndexMap;
use std::time::Instant;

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
    /// `-stability stop|warn|off`: what the run's stability checks do (engine::stability)
    pub stability: crate::run::stability::Mode,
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
    pub control: crate::input::Control,
}

impl Sim {
    /// The granular contact law of the pair style, alone or a hybrid's sub-style.
    pub fn gran(&self) -> Option<&GranPair> {
        self.pair.as_deref().and_then(crate::pair::find)
    }

    /// The pair style's lubrication, alone or a hybrid's sub-style.
    pub fn lub(&self) -> Option<&Lubricate> {
        self.pair.as_deref().and_then(crate::pair::find)
    }

    /// The pair style's sub-styles, if it is a hybrid.
    pub fn pair_hybrid(&self) -> Option<&Hybrid> {
        self.pair.as_deref().and_then(crate::pair::find)
    }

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

    /// LAMMPS `Region::prematch`: a moving region's variables evaluated now, for the command
    /// about to match atoms against it (a static region is left as it is).
    pub(crate) fn prematch_region(&mut self, id: &str) -> Result<()> {
        let Some(m) = self.regions.get(id).and_then(|r| r.motion.clone()) else {
            return Ok(());
        };
        let mut d = [0.0; 3];
        for (k, v) in m.dvar.iter().enumerate() {
            if let Some(name) = v {
                d[k] = crate::input::variables::compute_equal(self, name)?;
            }
        }
        let theta = match &m.theta_var {
            Some(name) => crate::input::variables::compute_equal(self, name)?,
            None => 0.0,
        };
        if let Some(mm) = self.regions.get_mut(id).and_then(|r| r.motion.as_mut()) {
            mm.d = d;
            mm.theta = theta;
        }
        Ok(())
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

/// The styles reach the deck through [`Pointers`], as LAMMPS's styles reach the `LAMMPS`
/// instance's parts through theirs.
impl Pointers for Sim {
    fn sys(&self) -> &System {
        &self.sys
    }
    fn sys_mut(&mut self) -> &mut System {
        &mut self.sys
    }
    fn units(&self) -> Units {
        self.units
    }
    fn dimension(&self) -> usize {
        self.dimension
    }
    fn ntypes(&self) -> usize {
        self.ntypes
    }
    fn atom_style(&self) -> Option<&str> {
        self.atom_style.as_deref()
    }
    fn boundary(&self) -> &Boundary {
        &self.boundary
    }
    fn lattice(&self) -> &Lattice {
        &self.lattice
    }
    fn groups(&self) -> &Groups {
        &self.groups
    }
    fn regions(&self) -> &IndexMap<String, Region> {
        &self.regions
    }
    fn region(&self, id: &str) -> Result<&Region> {
        Sim::region(self, id)
    }
    fn prematch_region(&mut self, id: &str) -> Result<()> {
        Sim::prematch_region(self, id)
    }
    fn pair_style(&self) -> Option<&dyn PairStyle> {
        self.pair.as_deref()
    }
    fn newton_pair(&self) -> bool {
        self.newton_pair
    }
    fn comm_vel(&self) -> bool {
        self.comm_vel
    }
    fn virial(&self) -> Option<[f64; 6]> {
        self.virial
    }
    fn vatom(&self) -> Option<&[[f64; 6]]> {
        self.vatom.as_deref()
    }
    fn fixes(&self) -> &IndexMap<String, Fix> {
        &self.fixes
    }
    fn fixes_mut(&mut self) -> &mut IndexMap<String, Fix> {
        &mut self.fixes
    }
    fn computes(&self) -> &IndexMap<String, Compute> {
        &self.computes
    }
    fn computes_mut(&mut self) -> &mut IndexMap<String, Compute> {
        &mut self.computes
    }
    fn read_epoch(&self) -> u64 {
        self.read_epoch
    }
    fn next_read_epoch(&mut self) {
        self.read_epoch += 1;
    }
    fn running(&self) -> bool {
        self.running
    }
    fn nruns(&self) -> usize {
        self.nruns
    }
    fn check_mode(&self) -> bool {
        self.check_mode
    }
    fn check_bead(&self) -> Option<Bead> {
        self.check_bead.clone()
    }
    fn create_dirs(&self) -> bool {
        self.create_dirs
    }
    fn line(&mut self, text: &str) {
        self.out.line(text);
    }
    fn note_once(&mut self, text: &str) {
        Sim::note_once(self, text);
    }
    fn warn(&mut self, text: &str) {
        Sim::warn(self, text);
    }
    fn warn_once(&mut self, text: &str) {
        Sim::warn_once(self, text);
    }
    fn variable_style(&self, name: &str) -> Option<&'static str> {
        self.vars.map.get(name).map(|v| v.style())
    }
    fn variable_names(&self) -> Vec<&str> {
        self.vars.map.keys().map(|s| s.as_str()).collect()
    }
    fn compute_equal(&mut self, name: &str) -> Result<f64> {
        variables::compute_equal(self, name)
    }
    fn compute_atom(&mut self, name: &str) -> Result<Vec<f64>> {
        variables::compute_atom(self, name)
    }
    fn compute_vector(&mut self, name: &str) -> Result<Vec<f64>> {
        variables::compute_vector(self, name)
    }
    fn evaluate_equal(&mut self, name: &str) -> Result<f64> {
        variables::evaluate_equal(self, name)
    }
    fn evaluate_text(&mut self, text: &str) -> Result<f64> {
        variables::evaluate_text(self, text)
    }
    fn substitute(&mut self, text: &str) -> Result<String> {
        crate::commands::substitute_all(self, text)
    }
    fn parts(&mut self) -> Parts<'_> {
        Parts {
            sys: &mut self.sys,
            units: &mut self.units,
            units_set: &mut self.units_set,
            atom_style: &mut self.atom_style,
            dimension: &mut self.dimension,
            boundary: &mut self.boundary,
            newton_pair: &mut self.newton_pair,
            comm_vel: &mut self.comm_vel,
            ntypes: &mut self.ntypes,
            groups: &mut self.groups,
            regions: &mut self.regions,
            pair: &mut self.pair,
            fixes: &mut self.fixes,
            computes: &mut self.computes,
        }
    }
}

/// The outputs reach the deck through [`OutputPointers`].
impl OutputPointers for Sim {
    fn out(&mut self) -> &mut Output {
        &mut self.out
    }
    fn thermo(&self) -> &Thermo {
        &self.thermo
    }
    fn thermo_mut(&mut self) -> &mut Thermo {
        &mut self.thermo
    }
    fn dumps(&self) -> &IndexMap<String, Dump> {
        &self.dumps
    }
    fn dumps_mut(&mut self) -> &mut IndexMap<String, Dump> {
        &mut self.dumps
    }
    fn restart(&self) -> Option<&RestartSettings> {
        self.restart.as_ref()
    }
    fn restart_mut(&mut self) -> Option<&mut RestartSettings> {
        self.restart.as_mut()
    }
    fn pending(&self) -> &Pending {
        &self.pending
    }
    fn pending_mut(&mut self) -> &mut Pending {
        &mut self.pending
    }
    fn timers(&self) -> &Timers {
        &self.timers
    }
    fn loop_started(&self) -> Option<Instant> {
        self.loop_started
    }
    fn nthreads(&self) -> usize {
        self.nthreads
    }
    fn run_first(&self) -> i64 {
        self.run_first
    }
    fn run_last(&self) -> i64 {
        self.run_last
    }
    fn current(&self) -> Option<&(Origin, String)> {
        self.current.as_ref()
    }
    fn non_finite(&self) -> Option<Diag> {
        crate::run::stability::non_finite(self)
    }
    fn choose_skin(&self) -> (f64, Option<String>) {
        crate::run::plan::choose_skin(self)
    }
}
