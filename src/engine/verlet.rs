//! `run N`: LAMMPS's Verlet integrator loop (`src/verlet.cpp`), with the same order of operations
//! per step so that fixes see the same state as in LAMMPS:
//!
//! 1. `step += 1`; initial integrate in fix order (first half-kick and drift; `fix move` sets
//!    the positions and velocities of its group)
//! 2. neighbor decision (skin criterion, or forced by `fix pour` / a restart step); on a rebuild:
//!    insertion (`pre_exchange`), periodic wrap, shrink-wrap, removal of lost atoms, list build
//! 3. forces: clear, pair, then `post_force` fixes in input order (gravity, walls)
//! 4. final integrate in fix order (second half-kick)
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
    let threads = crate::threads::ensure(sim.nthreads);
    if threads != sim.nthreads {
        sim.note_once(&format!(
            "{} threads asked for; sable keeps the {threads} of its first run",
            sim.nthreads
        ));
        sim.nthreads = threads;
    }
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
    let r = crate::threads::run_in_pool(|| -> Result<f64> {
        setup(sim, &plan)?;
        sim.timers = Default::default();
        let t0 = Instant::now();
        sim.loop_started = Some(t0);
        let mut progress = Progress::new(sim.step, nsteps);
        let mut checks = crate::engine::stability::Checks::new(sim, &plan);
        for _ in 0..nsteps {
            step(sim, &plan, &mut checks)?;
            progress.tick(sim.step);
            if stop.load(Ordering::Relaxed) {
                progress.done();
                return Err(interrupt(sim));
            }
        }
        progress.done();
        Ok(t0.elapsed().as_secs_f64())
    });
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
            1,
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
    crate::pair::check_coeffs(sim)?;
    crate::pair::lubricate::plan(sim)?;
    if (sim.pair.is_some() || sim.lubricate.is_some()) && !sim.comm_vel {
        sim.note_once(
            "LAMMPS stops here (granular and lubricate pair styles need 'comm_modify vel yes'); sable does not need ghost velocities and goes on",
        );
    }
    if sim.dt <= 0.0 {
        return Err(Diag::new("the time step must be positive"));
    }
    crate::fix::move_fix::check(sim)?;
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
    // spatial sort at setup and from the due step on (LAMMPS: after exchange, before borders)
    crate::engine::sort::at_rebuild(sim)?;
    let t1 = Instant::now();
    sim.timers.comm += (t1 - t).as_secs_f64();
    let domain = sim.domain.as_ref().unwrap();
    sim.neigh.build(
        &sim.atoms,
        domain,
        plan.skin,
        plan.pair_history,
        &plan.gran_exclude,
    )?;
    if let Some(lp) = &plan.lubricate {
        // lubricate's own list (LAMMPS: the sub-style's list in a hybrid), on the same steps
        sim.neigh_lub.fixed_cut = Some(lp.cutmax);
        sim.neigh_lub
            .build(&sim.atoms, domain, plan.skin, false, &plan.lub_exclude)?;
    }
    sim.timers.neigh += t1.elapsed().as_secs_f64();
    Ok(())
}

/// Forces at the current positions. `update` false in setup.
fn forces(sim: &mut Sim, plan: &Plan, update: bool) -> Result<()> {
    let t = Instant::now();
    // virials only on the steps where a reader reads them (every reader at the setup, where
    // the contact history is not updated)
    let mut virial = [0.0; 6];
    let due = plan.readers.due(sim, !update);
    let want_virial = due.virial;
    let mut vatom = if due.vatom || crate::plan::keep("stress") {
        Some(vec![[0.0; 6]; sim.atoms.len()])
    } else {
        None
    };
    let written = crate::engine::force::pair_compute(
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
    // LAMMPS's force_clear, for what the pair loop did not write
    crate::engine::force::clear(&mut sim.atoms, plan.rotation, written);
    // pair lubricate after the granular style (hybrid/overlay's order of sub-styles)
    if let Some(lp) = &plan.lubricate {
        let st = crate::pair::lubricate::step_inputs(sim, lp, sim.step);
        crate::pair::lubricate::compute(
            lp,
            &st,
            &sim.neigh_lub,
            &mut sim.atoms,
            plan.rotation,
            want_virial.then_some(&mut virial),
            vatom.as_deref_mut(),
        );
    }
    sim.virial = want_virial.then_some(virial);
    sim.vatom = vatom;
    let t1 = Instant::now();
    sim.timers.pair += (t1 - t).as_secs_f64();
    let step = sim.step;
    let dt = sim.dt;
    let mut crossed = None;
    for f in sim.fixes.values_mut() {
        match &mut f.kind {
            FixKind::Gravity(g) => g.post_force(&mut sim.atoms, f.groupbit),
            FixKind::Freeze(z) => z.post_force(&mut sim.atoms, f.groupbit),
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
                    let c = w.post_force(
                        atoms,
                        f.groupbit,
                        Some(&mut h),
                        step,
                        dt,
                        update,
                        plan.omega,
                    );
                    crossed = crossed.or(c.map(|c| (f.id.clone(), c)));
                    atoms.extra[k].data = h;
                } else {
                    let c = w.post_force(atoms, f.groupbit, None, step, dt, update, plan.omega);
                    crossed = crossed.or(c.map(|c| (f.id.clone(), c)));
                }
            }
            FixKind::WallGranRegion(w) => {
                let key = format!("fix:{}", f.id);
                let atoms = &mut sim.atoms;
                let r = if w.has_history() {
                    let k = atoms
                        .extra
                        .iter()
                        .position(|e| e.owner == key)
                        .expect("wall/gran/region history array");
                    let mut h = std::mem::take(&mut atoms.extra[k].data);
                    let r = w.post_force(atoms, f.groupbit, Some(&mut h), dt, update, plan.omega);
                    atoms.extra[k].data = h;
                    r
                } else {
                    w.post_force(atoms, f.groupbit, None, dt, update, plan.omega)
                };
                if let Err(e) = r {
                    sim.timers.modify += t1.elapsed().as_secs_f64();
                    return Err(e.at_step(step));
                }
            }
            _ => {}
        }
    }
    sim.timers.modify += t1.elapsed().as_secs_f64();
    match crossed {
        None => Ok(()),
        Some((id, c)) => {
            let i = c.index;
            let x = sim.atoms.x[i];
            let v = sim.atoms.v[i];
            Err(Diag::new(format!(
                "atom {} went through the wall of fix {id}: its centre is at {} = {:.6} beyond the wall at {:.6} (velocity ({:.4}, {:.4}, {:.4})); {}",
                sim.atoms.tag[i],
                ["x", "y", "z"][c.dim],
                x[c.dim],
                c.wall,
                v.x,
                v.y,
                v.z,
                through_wall_cause(sim)
            ))
            .at_step(sim.step))
        }
    }
}

/// Why a bead goes through a wall: the impact overlap v sqrt(m/kn) exceeds its radius (report
/// annex A: kn too soft), or the time step is too large.
fn through_wall_cause(sim: &Sim) -> String {
    let cause = crate::engine::stability::likely_cause(sim);
    if cause.contains("stability limit") || cause.contains("damping is too strong") {
        return cause;
    }
    "likely cause: the wall is too soft for the impact speed (the overlap at impact is about v sqrt(m/kn); report annex A: below kn ~ 350 beads sink through the floor) or dt is too large; see 'sable check'".to_string()
}

/// Virials at the setup of a resumed run, without touching the forces or the contact history:
/// a force call on copies.
fn forces_virial_only(sim: &mut Sim, plan: &Plan) {
    let (f, t) = (sim.atoms.f.clone(), sim.atoms.torque.clone());
    let hist = sim.neigh.history.clone();
    let slots = sim.neigh.slots.clone();
    let walls: Vec<_> = sim.atoms.extra.clone();
    let _ = forces(sim, plan, false);
    sim.atoms.f = f;
    sim.atoms.torque = t;
    sim.neigh.history = hist;
    sim.neigh.slots = slots;
    sim.atoms.extra = walls;
}

fn setup(sim: &mut Sim, plan: &Plan) -> Result<()> {
    crate::io::thermo::print_setup(sim, plan);
    crate::compute::eval::init_all(sim);
    crate::fix::check_compatible(sim)?;
    crate::fix::init_output_fixes(sim);
    crate::fix::pour::setup_run(sim)?;
    crate::fix::wall_gran_region::setup_run(sim)?;
    rebuild(sim, plan)?;
    // LAMMPS counts builds and dangerous builds per run, the setup build excluded
    sim.neigh.nbuilds = 0;
    sim.neigh.ndanger = 0;
    if crate::io::restart::resume_forces(sim) {
        sim.note_once("the run continues from the restart file with its forces (same settings): the resumed run is the run that wrote it");
        // the output of this step may still need virials
        let due = plan.readers.due(sim, true);
        if due.virial || due.vatom {
            forces_virial_only(sim, plan);
        }
    } else {
        forces(sim, plan, false)?;
    }
    // LAMMPS Modify::setup: the output fixes sample (and write) at a run's first step
    crate::fix::end_of_step(sim)?;
    crate::io::thermo::setup_output(sim)?;
    Ok(())
}

fn step(sim: &mut Sim, plan: &Plan, checks: &mut crate::engine::stability::Checks) -> Result<()> {
    sim.step += 1;
    let dt = sim.dt;
    let t = Instant::now();
    for k in 0..sim.fixes.len() {
        let f = &sim.fixes[k];
        match &f.kind {
            FixKind::NveSphere(n) => {
                n.initial_integrate(&mut sim.atoms, f.groupbit, dt, plan.rotation)
            }
            FixKind::Nve(n) => n.initial_integrate(&mut sim.atoms, f.groupbit, dt),
            // evaluates its variables, which read the whole state: takes `sim`
            FixKind::Move(_) => crate::fix::move_fix::initial_integrate(sim, k)?,
            _ => {}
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
        let n0 = sim.atoms.len();
        crate::fix::pour::pre_exchange(sim)?;
        crate::fix::move_fix::new_atoms(sim, n0)?;
        sim.timers.modify += t.elapsed().as_secs_f64();
        rebuild(sim, plan)?;
    }
    forces(sim, plan, true)?;
    let t = Instant::now();
    for f in sim.fixes.values() {
        match &f.kind {
            FixKind::NveSphere(n) => {
                n.final_integrate(&mut sim.atoms, f.groupbit, dt, plan.rotation)
            }
            FixKind::Nve(n) => n.final_integrate(&mut sim.atoms, f.groupbit, dt),
            FixKind::Move(m) => m.final_integrate(&mut sim.atoms, f.groupbit, dt),
            _ => {}
        }
    }
    sim.timers.modify += t.elapsed().as_secs_f64();
    checks.after_step(sim, plan)?;
    let t = Instant::now();
    crate::fix::end_of_step(sim)?;
    sim.timers.modify += t.elapsed().as_secs_f64();
    let t = Instant::now();
    crate::io::thermo::step_output(sim)?;
    sim.timers.output += t.elapsed().as_secs_f64();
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
