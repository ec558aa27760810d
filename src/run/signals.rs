//! The signals that stop a run (SIGINT, SIGTERM, SIGHUP): what the handlers record, and how a run
//! or a deck stops on one without losing anything: the run goes on to the next step that
//! rebuilds the neighbor lists and sorts the atoms (so that the restart file continues it bit
//! for bit), then writes a restart file and a last frame of every dump and stops with a message
//! that says how to resume (docs/running-the-report.md).

use crate::error::{Diag, Result};
use crate::sim::Sim;
use std::sync::atomic::{AtomicI32, AtomicUsize, Ordering};
use std::time::Instant;

/// The signals that stop a run (SIGINT, SIGTERM, SIGHUP), as the command-line program's
/// handlers record them: the first one's number and how many came. Handlers only store here
/// (async-signal-safe); the run loop and the input reader look at it.
pub struct Signals {
    pub first: AtomicI32,
    pub count: AtomicUsize,
}

pub fn signals() -> &'static Signals {
    static S: Signals = Signals {
        first: AtomicI32::new(0),
        count: AtomicUsize::new(0),
    };
    &S
}

/// Record a signal (called from the signal handler: atomics only).
pub fn on_signal(sig: i32) {
    let s = signals();
    let _ = s
        .first
        .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst);
    s.count.fetch_add(1, Ordering::SeqCst);
}

/// The first stopping signal received, if any.
pub fn signal_received() -> Option<i32> {
    match signals().first.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// `SIGINT`, `SIGTERM`, `SIGHUP` or `signal N`.
pub(crate) fn signal_name(sig: i32) -> String {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    match sig {
        SIGHUP => "SIGHUP".into(),
        SIGINT => "SIGINT".into(),
        SIGTERM => "SIGTERM".into(),
        n => format!("signal {n}"),
    }
}

/// Between commands: a signal that came outside a run stops the deck here, with a restart
/// file of the state when there is one.
pub fn check_signal(sim: &mut Sim) -> Result<()> {
    if sim.interrupted || sim.check_mode {
        return Ok(());
    }
    let Some(sig) = signal_received() else {
        return Ok(());
    };
    if sim.sys.domain.is_some() {
        return Err(interrupt(sim, sig, Resumable::BetweenCommands));
    }
    sim.interrupted = true;
    Err(Diag::new(format!(
        "stopped by {} before this command (no box yet: nothing to save)",
        signal_name(sig)
    )))
}

/// How a restart file written on a signal continues the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Resumable {
    /// written at a step where the lists were rebuilt and the atoms sorted: bit for bit
    Exact,
    /// elsewhere in a run: the same physics, round-off apart
    Close,
    /// between two commands
    BetweenCommands,
}

/// A run told to stop: it goes on to the next step that rebuilds the neighbor lists and sorts
/// the atoms, so that the restart file continues it bit for bit, for at most `max_steps` steps
/// or `max_secs` seconds; a second signal stops it at the end of the current step.
pub(crate) struct Stopping {
    since_step: i64,
    since: Instant,
    max_steps: i64,
}

impl Stopping {
    const MAX_SECS: f64 = 10.0;
    pub(crate) fn start(sim: &mut Sim, sig: i32) -> Stopping {
        let max_steps = (2 * sim.sys.sort.freq).max(1000);
        sim.out.line(&format!(
            "sable: {} at step {}: the run stops at the next step that rebuilds the neighbor lists and sorts the atoms (at most {max_steps} steps or {} s from now), so that it can be resumed bit for bit; a second signal stops it at the end of the current step",
            signal_name(sig),
            sim.sys.step,
            Self::MAX_SECS
        ));
        sim.out.flush_log();
        Stopping {
            since_step: sim.sys.step,
            since: Instant::now(),
            max_steps,
        }
    }
    pub(crate) fn expired(&self, sim: &Sim) -> bool {
        sim.sys.step - self.since_step >= self.max_steps
            || self.since.elapsed().as_secs_f64() >= Self::MAX_SECS
    }
}

/// Stop on a signal: a restart file and a last frame of every dump at this step (each in a file
/// of its own, outside the dump's series), then an error that says where they are and how to
/// resume.
pub(crate) fn interrupt(sim: &mut Sim, sig: i32, how: Resumable) -> Diag {
    sim.interrupted = true;
    let step = sim.sys.step;
    let path = crate::io::restart::stop_file(sim, "interrupted");
    let mut said = Vec::new();
    match crate::io::restart::write_file(sim, &path) {
        Ok(()) => said.push(format!(
            "restart file {path} ({})",
            match how {
                Resumable::Exact => "a run resumed from it continues this one bit for bit",
                Resumable::Close =>
                    "stopped before a sorting list rebuild: a run resumed from it continues this one to round-off",
                Resumable::BetweenCommands => "the state between two commands",
            }
        )),
        Err(e) => said.push(format!("no restart file ({})", e.message)),
    }
    match crate::io::dump::write_last_frames(sim) {
        Ok(files) if !files.is_empty() => said.push(format!(
            "the frames of this step, off the dumps' step grids, in {}",
            files.join(", ")
        )),
        Ok(_) => {}
        Err(e) => said.push(format!("no last dump frame ({})", e.message)),
    }
    sim.out.flush();
    Diag::new(format!(
        "interrupted by {} at the end of step {step}: {}; resume with 'read_restart {path}' and the deck's settings, dumps and 'run N upto' (docs/running-the-report.md)",
        signal_name(sig),
        said.join("; ")
    ))
    .at_step(step)
}
