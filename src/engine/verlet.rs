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
    let nsteps = start(sim, spec, &plan)?;
    let stop = stop_flag();
    let r = crate::threads::run_in_pool(|| -> Result<f64> {
        sim.timers = Default::default();
        let t0 = Instant::now();
        sim.loop_started = Some(t0);
        let mut progress = Progress::new(sim.step, nsteps);
        let mut guard = EnergyGuard::new(sim);
        for _ in 0..nsteps {
            step(sim, &plan)?;
            guard.check(sim)?;
            progress.tick(sim.step);
            if stop.load(Ordering::Relaxed) {
                progress.done();
                return Err(interrupt(sim));
            }
        }
        progress.done();
        Ok(t0.elapsed().as_secs_f64())
    });
    end(sim);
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

/// What a run does before its first step: LAMMPS's `init()` checks of the deck ([`check`]) and
/// `setup()` (fix pour's insertion plan and region, the walls' regions, the output fixes, the
/// neighbor list, the forces, the outputs of the first step, which evaluate every thermo
/// keyword, dump column and variable they read). `sable check` goes through here too, writing no
/// file (src/tools/check.rs), so that a deck the run refuses before its first step is refused by
/// `sable check` with the same error. Gives the number of steps to run (`-stop-after`).
pub fn start(sim: &mut Sim, spec: &RunSpec, plan: &Plan) -> Result<i64> {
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
    let r = crate::threads::run_in_pool(|| setup(sim, plan));
    if r.is_err() {
        end(sim);
    }
    r.map(|()| nsteps)
}

/// The end of a run, or of its check: not running any more, and the elapsed steps folded into
/// the simulated time (LAMMPS Update::update_time).
pub fn end(sim: &mut Sim) {
    sim.running = false;
    sim.atime = sim.time();
    sim.atime_step = sim.step;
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
    // virials only on the steps whose output reads them
    let mut virial = [0.0; 6];
    let want_virial = crate::io::thermo::needs_virial(sim);
    let mut vatom = if crate::io::dump::needs_peratom_virial(sim) || crate::plan::keep("stress") {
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
    let cause = likely_cause(sim);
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
        if crate::io::thermo::needs_virial(sim) || crate::io::dump::needs_peratom_virial(sim) {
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

fn step(sim: &mut Sim, plan: &Plan) -> Result<()> {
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
    check_stable(sim)?;
    let t = Instant::now();
    crate::fix::end_of_step(sim)?;
    sim.timers.modify += t.elapsed().as_secs_f64();
    let t = Instant::now();
    crate::io::thermo::step_output(sim)?;
    sim.timers.output += t.elapsed().as_secs_f64();
    Ok(())
}

/// A run that goes unstable stops at once with a clear message instead of writing NaN: every
/// step, each atom must have a finite position and velocity and must not move more than its
/// radius in one step (beyond that, contacts are crossed rather than resolved).
fn check_stable(sim: &Sim) -> Result<()> {
    let dt = sim.dt;
    let a = &sim.atoms;
    let bad = |i: usize| {
        let (v, x, r) = (a.v[i], a.x[i], a.radius[i]);
        let finite = (v.x + v.y + v.z + x.x + x.y + x.z).is_finite();
        !finite || (r > 0.0 && v.norm() * dt > r)
    };
    // the first bad atom: chunks scanned in parallel, the lowest index kept (rayon's
    // `find_first` checks a shared flag at every item, which cost a tenth of a 2-thread step)
    const MIN_CHUNK: usize = 4096;
    let first = if crate::threads::split(a.len(), MIN_CHUNK) {
        use rayon::prelude::*;
        let chunk = crate::threads::chunk_len(a.len(), MIN_CHUNK);
        (0..a.len().div_ceil(chunk))
            .into_par_iter()
            .filter_map(|c| (c * chunk..((c + 1) * chunk).min(a.len())).find(|&i| bad(i)))
            .min()
    } else {
        (0..a.len()).find(|&i| bad(i))
    };
    if let Some(i) = first {
        let v = sim.atoms.v[i];
        let x = sim.atoms.x[i];
        let r = sim.atoms.radius[i];
        let finite = (v.x + v.y + v.z + x.x + x.y + x.z).is_finite();
        let step_len = v.norm() * dt;
        let what = if finite {
            format!(
                "moved {} in one step, more than its radius {} (speed {})",
                crate::input::expr::c_format("%.4g", step_len).unwrap_or_default(),
                r,
                crate::input::expr::c_format("%.4g", v.norm()).unwrap_or_default()
            )
        } else {
            "has a non-finite position or velocity".to_string()
        };
        return Err(Diag::new(format!(
            "the run went unstable: atom {} {what} at x = ({:.6}, {:.6}, {:.6}); {}",
            sim.atoms.tag[i],
            x.x,
            x.y,
            x.z,
            likely_cause(sim)
        ))
        .at_step(sim.step));
    }
    Ok(())
}

/// Watches the mechanical energy of a run without energy input (no moving wall, no fix move; insertions
/// reset the reference): kinetic + rotational + gravitational energy above the lowest bead of
/// the start. Without input it can only decrease (elastic energy >= 0, contacts dissipate),
/// up to velocity Verlet's O((w0 dt)^2) error; a growth by more than 5% is an instability.
struct EnergyGuard {
    on: bool,
    g: [f64; 3],
    /// reference potential: min over atoms of -m g.x per unit mass, at the start
    e0: f64,
    pe_min: f64,
    natoms: usize,
    since: i64,
}

impl EnergyGuard {
    fn new(sim: &Sim) -> EnergyGuard {
        // energy input: a moving wall, or atoms driven by fix move (work done on the grains)
        let input = sim.fixes.values().any(|f| match &f.kind {
            FixKind::WallGran(w) => w.motion().is_some(),
            FixKind::Move(_) => true,
            _ => false,
        });
        let mut g = [0.0; 3];
        for f in sim.fixes.values() {
            if let FixKind::Gravity(gr) = &f.kind {
                for k in 0..3 {
                    g[k] += gr.acc[k];
                }
            }
        }
        let mut e = EnergyGuard {
            on: !input,
            g,
            e0: 0.0,
            pe_min: 0.0,
            natoms: 0,
            since: sim.step,
        };
        e.reset(sim);
        e
    }
    fn potential(&self, x: &crate::atoms::V3) -> f64 {
        -(self.g[0] * x.x + self.g[1] * x.y + self.g[2] * x.z)
    }
    fn energy(&self, sim: &Sim) -> f64 {
        let a = &sim.atoms;
        let mut e = 0.0;
        for i in 0..a.len() {
            let (v, w, r, m) = (a.v[i], a.omega[i], a.radius[i], a.rmass[i]);
            e += 0.5 * m * v.norm_squared()
                + 0.2 * m * r * r * w.norm_squared()
                + m * (self.potential(&a.x[i]) - self.pe_min);
        }
        e
    }
    fn reset(&mut self, sim: &Sim) {
        self.pe_min = sim
            .atoms
            .x
            .iter()
            .map(|x| self.potential(x))
            .fold(f64::INFINITY, f64::min);
        if !self.pe_min.is_finite() {
            self.pe_min = 0.0;
        }
        self.e0 = self.energy(sim);
        self.natoms = sim.atoms.len();
        self.since = sim.step;
    }
    fn check(&mut self, sim: &Sim) -> Result<()> {
        if !self.on || sim.step % 100 != 0 {
            return Ok(());
        }
        if sim.atoms.len() != self.natoms {
            // beads inserted or lost: a new reference
            self.reset(sim);
            return Ok(());
        }
        let e = self.energy(sim);
        if e > 1.05 * self.e0 + 1e-12 {
            let a = &sim.atoms;
            let (i, _) = (0..a.len())
                .map(|i| (i, a.v[i].norm()))
                .fold((0, -1.0), |b, c| if c.1 > b.1 { c } else { b });
            return Err(Diag::new(format!(
                "the run went unstable: the energy grew from {:.6e} to {:.6e} ({:+.1}%) between steps {} and {} with no input (no moving wall, no fix move, no insertion); the fastest atom is {} at speed {:.4e}; {}",
                self.e0,
                e,
                100.0 * (e / self.e0 - 1.0),
                self.since,
                sim.step,
                a.tag[i],
                a.v[i].norm(),
                likely_cause(sim)
            ))
            .at_step(sim.step));
        }
        Ok(())
    }
}

/// The likely cause of a blow-up, from the contact models (src/scales.rs).
fn likely_cause(sim: &Sim) -> String {
    let Some(b) = crate::scales::bead(sim) else {
        return "the time step is probably too large".into();
    };
    for c in crate::scales::contacts(sim, &b) {
        let w0 = c.w0();
        if sim.dt >= 0.5 * 2.0 / w0 {
            return format!(
                "likely cause: dt = {} is {:.0}% of the stability limit 2/sqrt(kn/meff) = {:.3e} of the {} contact (kn = {}): a contact lasts only {:.1} steps; lower dt below {:.3e}",
                sim.dt,
                100.0 * sim.dt * w0 / 2.0,
                2.0 / w0,
                c.what,
                c.kn,
                c.contact_time().map_or(0.0, |t| t / sim.dt),
                0.1 * std::f64::consts::PI / w0
            );
        }
        if sim.dt >= 2.0 / w0 {
            return format!(
                "likely cause: dt = {} is beyond the stability limit 2/sqrt(kn/meff) = {:.3e} of the {} contact (kn = {}): lower dt below {:.3e}",
                sim.dt, 2.0 / w0, c.what, c.kn, 0.1 * std::f64::consts::PI / w0
            );
        }
        if c.gamman * sim.dt >= 1.0 {
            return format!(
                "likely cause: gamma_n * dt = {:.3} for the {} contact: the damping is too strong for dt (keep gamma_n dt well below 1)",
                c.gamman * sim.dt,
                c.what
            );
        }
    }
    format!(
        "likely cause: the time step ({}) is too large for the contact stiffness, or a contact overlaps more than a radius (see 'sable check' for the time scales)",
        sim.dt
    )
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
