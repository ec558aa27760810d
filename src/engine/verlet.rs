//! `run N`: LAMMPS's Verlet integrator loop (`src/verlet.cpp`), with the same order of operations
//! per step so that fixes see the same state as in LAMMPS:
//!
//! 1. `step += 1`; initial integrate (first half-kick and drift)
//! 2. neighbor decision (skin criterion, or forced by `fix pour` / a restart step); on a rebuild:
//!    insertion (`pre_exchange`), periodic wrap, shrink-wrap, removal of lost atoms, list build
//! 3. forces: clear, pair, then `post_force` fixes in input order (gravity, walls)
//! 4. final integrate (second half-kick)
//! 5. output: thermo, dumps, restart files
//!
//! Setup (before the first step) wraps atoms, builds the list and computes forces once without
//! updating contact history, then writes the step-0 output.

use crate::error::{Diag, Result};
use crate::fix::FixKind;
use crate::plan::Plan;
use crate::sim::Sim;
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

/// Set by SIGINT/SIGTERM (registered by the command-line program): the run stops at the end of
/// the current step, writes a restart file and a last dump frame, and says where they are.
pub fn stop_flag() -> Arc<AtomicBool> {
    static F: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    F.get_or_init(|| Arc::new(AtomicBool::new(false))).clone()
}

/// The `run` command's options.
#[derive(Clone, Debug, Default)]
pub struct RunSpec {
    pub nsteps: i64,
    /// `start`/`stop` bounds for time-dependent settings (accepted; used by thermo `elaplong`)
    pub start: Option<i64>,
    pub stop: Option<i64>,
    /// `pre no` is accepted: sable always does the full setup (a neighbor rebuild and a force
    /// call), which changes nothing but round-off
    pub pre: bool,
    /// `post no`: print only the Loop time line
    pub post: bool,
}

pub fn run(sim: &mut Sim, spec: &RunSpec) -> Result<()> {
    let plan = Plan::new(sim);
    check(sim)?;
    sim.run_first = sim.step;
    sim.run_last = sim.step + spec.nsteps;
    sim.running = true;
    let nsteps = match sim.max_run_steps {
        Some(m) if m < spec.nsteps => {
            sim.note_once(&format!(
                "-stop-after {m}: each run stops after {m} steps (this one asks for {})",
                spec.nsteps
            ));
            m
        }
        _ => spec.nsteps,
    };
    sim.run_last = sim.step + nsteps;
    let stop = stop_flag();
    let r = (|| -> Result<f64> {
        setup(sim, &plan)?;
        sim.timers = Default::default();
        let t0 = Instant::now();
        let mut progress = Progress::new(sim.step, nsteps);
        for _ in 0..nsteps {
            step(sim, &plan)?;
            progress.tick(sim.step);
            if stop.load(Ordering::Relaxed) {
                progress.done();
                return Err(interrupt(sim));
            }
        }
        progress.done();
        Ok(t0.elapsed().as_secs_f64())
    })();
    sim.running = false;
    // fold the elapsed steps into the simulated time (LAMMPS Update::update_time)
    sim.atime = sim.time();
    sim.atime_step = sim.step;
    let loop_time = r?;
    if spec.post {
        crate::io::thermo::finish_run(sim, &plan, nsteps, loop_time);
    } else {
        // `run ... post no`: the Loop time line only
        let line = format!(
            "Loop time of {} on {} procs for {} steps with {} atoms\n",
            crate::input::expr::c_format("%.6g", loop_time).unwrap_or_default(),
            sim.nthreads,
            nsteps,
            sim.atoms.len()
        );
        sim.out.line(&line);
    }
    sim.nruns += 1;
    Ok(())
}

/// LAMMPS `init()` checks that a user can act on.
fn check(sim: &mut Sim) -> Result<()> {
    if let Some(p) = &sim.pair {
        if !p.all_set(sim.ntypes) {
            return Err(Diag::new(
                "not all pair coefficients are set: add 'pair_coeff * *'",
            ));
        }
        if !sim.comm_vel {
            sim.note_once(
                "LAMMPS stops here (granular pair styles need 'comm_modify vel yes'); sable does not need ghost velocities and goes on",
            );
        }
    }
    if sim.dt <= 0.0 {
        return Err(Diag::new("the time step must be positive"));
    }
    Ok(())
}

fn rebuild(sim: &mut Sim, plan: &Plan) -> Result<()> {
    let t = Instant::now();
    let domain = sim.domain.as_mut().expect("run needs a box");
    domain.pbc(&mut sim.atoms);
    domain.reset_box(&sim.atoms);
    if let Some(keep) = domain.keep_mask(&sim.atoms) {
        sim.atoms.retain(&keep);
    }
    let t1 = Instant::now();
    sim.timers.comm += (t1 - t).as_secs_f64();
    let domain = sim.domain.as_ref().unwrap();
    sim.neigh
        .build(&sim.atoms, domain, plan.skin, plan.pair_history)?;
    sim.timers.neigh += t1.elapsed().as_secs_f64();
    Ok(())
}

/// Forces at the current positions. `update` false in setup.
fn forces(sim: &mut Sim, plan: &Plan, update: bool) {
    let t = Instant::now();
    crate::engine::force::clear(&mut sim.atoms, plan.rotation);
    // virials only on the steps whose output reads them
    let mut virial = [0.0; 6];
    let want_virial = crate::io::thermo::needs_virial(sim);
    let mut vatom = if crate::io::dump::needs_peratom_virial(sim) {
        Some(vec![[0.0; 6]; sim.atoms.len()])
    } else {
        None
    };
    crate::engine::force::pair_compute(
        plan,
        &mut sim.neigh,
        &mut sim.atoms,
        sim.dt,
        update,
        crate::engine::force::Virial {
            global: want_virial.then_some(&mut virial),
            peratom: vatom.as_deref_mut(),
        },
    );
    sim.virial = want_virial.then_some(virial);
    sim.vatom = vatom;
    let t1 = Instant::now();
    sim.timers.pair += (t1 - t).as_secs_f64();
    let step = sim.step;
    let dt = sim.dt;
    for f in sim.fixes.values_mut() {
        match &mut f.kind {
            FixKind::Gravity(g) => g.post_force(&mut sim.atoms, f.groupbit),
            FixKind::WallGran(w) => {
                let key = format!("fix:{}", f.id);
                let atoms = &mut sim.atoms;
                if w.has_history() {
                    // take the history column out while the wall works on the atoms
                    let k = atoms
                        .extra
                        .iter()
                        .position(|e| e.owner == key)
                        .expect("wall history array");
                    let mut h = std::mem::take(&mut atoms.extra[k].data);
                    w.post_force(
                        atoms,
                        f.groupbit,
                        Some(&mut h),
                        step,
                        dt,
                        update,
                        plan.rotation,
                    );
                    atoms.extra[k].data = h;
                } else {
                    w.post_force(atoms, f.groupbit, None, step, dt, update, plan.rotation);
                }
            }
            _ => {}
        }
    }
    sim.timers.modify += t1.elapsed().as_secs_f64();
}

/// Virials at the setup of a resumed run, without touching the forces or the contact history:
/// a force call on copies.
fn forces_virial_only(sim: &mut Sim, plan: &Plan) {
    let (f, t) = (sim.atoms.f.clone(), sim.atoms.torque.clone());
    let hist = sim.neigh.history.clone();
    let walls: Vec<_> = sim.atoms.extra.clone();
    forces(sim, plan, false);
    sim.atoms.f = f;
    sim.atoms.torque = t;
    sim.neigh.history = hist;
    sim.atoms.extra = walls;
}

fn setup(sim: &mut Sim, plan: &Plan) -> Result<()> {
    crate::io::thermo::print_setup(sim, plan);
    for c in sim.computes.values_mut() {
        c.count_dof(&sim.atoms);
    }
    crate::fix::pour::setup_run(sim)?;
    rebuild(sim, plan)?;
    // LAMMPS counts builds and dangerous builds per run, the setup build excluded
    sim.neigh.nbuilds = 0;
    sim.neigh.ndanger = 0;
    if crate::io::restart::resume_forces(sim) {
        sim.note_once("the run continues from the restart file with its forces (same settings): the resumed run is the run that wrote it");
        // the output of this step may still need virials
        if crate::io::thermo::needs_virial(sim) || crate::io::dump::needs_peratom_virial(sim) {
            forces_virial_only(sim, plan);
        }
    } else {
        forces(sim, plan, false);
    }
    crate::io::thermo::setup_output(sim)?;
    Ok(())
}

fn step(sim: &mut Sim, plan: &Plan) -> Result<()> {
    sim.step += 1;
    let dt = sim.dt;
    let t = Instant::now();
    for f in sim.fixes.values() {
        if let FixKind::NveSphere(n) = &f.kind {
            n.initial_integrate(&mut sim.atoms, f.groupbit, dt, plan.rotation);
        }
    }
    sim.timers.modify += t.elapsed().as_secs_f64();

    // neighbor decision: forced by an insertion or a restart step, else the skin criterion
    let forced = sim
        .fixes
        .values()
        .any(|f| matches!(&f.kind, FixKind::Pour(p) if p.next_step() == Some(sim.step)))
        || sim
            .restart
            .as_ref()
            .is_some_and(|r| sim.step % r.every == 0);
    let t = Instant::now();
    let rebuild_now = forced || sim.neigh.decide(&sim.neigh_settings, &sim.atoms);
    sim.timers.neigh += t.elapsed().as_secs_f64();
    if rebuild_now {
        let t = Instant::now();
        crate::fix::pour::pre_exchange(sim)?;
        sim.timers.modify += t.elapsed().as_secs_f64();
        rebuild(sim, plan)?;
    }
    forces(sim, plan, true);
    let t = Instant::now();
    for f in sim.fixes.values() {
        if let FixKind::NveSphere(n) = &f.kind {
            n.final_integrate(&mut sim.atoms, f.groupbit, dt, plan.rotation);
        }
    }
    sim.timers.modify += t.elapsed().as_secs_f64();
    check_stable(sim)?;
    let t = Instant::now();
    crate::io::thermo::step_output(sim)?;
    sim.timers.output += t.elapsed().as_secs_f64();
    Ok(())
}

/// A run that goes unstable stops with a clear message instead of writing NaN.
fn check_stable(sim: &Sim) -> Result<()> {
    // cheap: test the sum of forces, which is NaN if any component is
    if sim.step % 16 != 0 {
        return Ok(());
    }
    for i in 0..sim.atoms.len() {
        let v = sim.atoms.v[i];
        let x = sim.atoms.x[i];
        if !(v.x + v.y + v.z + x.x + x.y + x.z).is_finite() {
            return Err(Diag::new(format!(
                "the run went unstable: atom {} has a non-finite position or velocity; the time step \
                 ({}) is probably too large for the contact stiffness (check the contact time \
                 pi*sqrt(m/kn) against dt)",
                sim.atoms.tag[i], sim.dt
            ))
            .at_step(sim.step));
        }
    }
    Ok(())
}

/// Stop on a signal: a restart file and a last frame of every dump at this step, then an error
/// that says where they are.
fn interrupt(sim: &mut Sim) -> Diag {
    let step = sim.step;
    let path = match &sim.restart {
        Some(r) => r.roots[r.toggle % r.roots.len()].replace('*', &step.to_string()),
        None => format!("sable-interrupted.{step}.restart"),
    };
    let mut said = Vec::new();
    match crate::io::restart::write_file(sim, &path) {
        Ok(()) => said.push(format!("restart file {path}")),
        Err(e) => said.push(format!("no restart file ({})", e.message)),
    }
    match crate::io::dump::write_last_frames(sim) {
        Ok(files) if !files.is_empty() => {
            said.push(format!("last dump frames in {}", files.join(", ")))
        }
        Ok(_) => {}
        Err(e) => said.push(format!("no last dump frame ({})", e.message)),
    }
    sim.interrupted = true;
    sim.out.flush();
    Diag::new(format!(
        "interrupted by a signal at the end of step {step}: {}; resume with 'read_restart {path}'",
        said.join("; ")
    ))
    .at_step(step)
}

/// The progress line on standard error (only when it is a terminal): step, percent, speed, time
/// left.
struct Progress {
    on: bool,
    start_step: i64,
    total: i64,
    t0: Instant,
    last: Instant,
}

impl Progress {
    fn new(start_step: i64, total: i64) -> Progress {
        let now = Instant::now();
        Progress {
            on: std::io::stderr().is_terminal() && total > 0,
            start_step,
            total,
            t0: now,
            last: now,
        }
    }
    fn tick(&mut self, step: i64) {
        if !self.on || step % 16 != 0 {
            return;
        }
        let now = Instant::now();
        if (now - self.last).as_secs_f64() < 0.5 {
            return;
        }
        self.last = now;
        let done = step - self.start_step;
        let rate = done as f64 / (now - self.t0).as_secs_f64().max(1e-9);
        let left = ((self.total - done) as f64 / rate.max(1e-9)) as u64;
        let _ = write!(
            std::io::stderr(),
            "\rstep {step} ({:.1}%), {rate:.0} steps/s, {}:{:02}:{:02} left   ",
            100.0 * done as f64 / self.total as f64,
            left / 3600,
            (left / 60) % 60,
            left % 60
        );
    }
    fn done(&mut self) {
        if self.on {
            let _ = writeln!(std::io::stderr());
            self.on = false;
        }
    }
}
