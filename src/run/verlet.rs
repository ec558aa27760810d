//! `run N`: LAMMPS's Verlet integrator loop (`src/verlet.cpp`), with the same order of operations
//! per step so that fixes see the same state as in LAMMPS. The fixes are called through the
//! plan's per-hook lists, in definition order (LAMMPS `Modify::initial_integrate`, ...); the
//! loop names no style:
//!
//! 1. `step += 1`; the `initial_integrate` fixes (first half-kick and drift; a prescribed
//!    motion sets the positions and velocities of its group)
//! 2. neighbor decision (skin criterion, or forced by a fix's `next_reneighbor` / a restart
//!    step); on a rebuild: the `pre_exchange` fixes (insertion) and the new atoms' per-atom
//!    arrays, periodic wrap, shrink-wrap, removal of lost atoms, list build
//! 3. forces: clear, pair, then the `post_force` fixes (gravity, walls)
//! 4. the `final_integrate` fixes (second half-kick)
//! 5. the stability checks ([`crate::run::stability`]), the `end_of_step` fixes (ave/*,
//!    print), then output: thermo, dumps, restart files
//!
//! Setup (before the first step) wraps atoms, builds the list and computes forces once without
//! updating contact history, then writes the step-0 output. A signal stops the run at a step a
//! restart file continues bit for bit ([`crate::run::signals`]); the progress line is
//! [`crate::run::progress`].

use crate::engine::neighbor::OwnerRule;
use crate::error::{Diag, Result};
use crate::fix::StepCtx;
use crate::pointers::Pointers;
use crate::run::plan::Plan;
use crate::run::progress::Progress;
use crate::run::signals::{interrupt, signal_received, signals, Resumable, Stopping};
use crate::sim::Sim;
use std::sync::atomic::Ordering;
use std::time::Instant;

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
    let r = crate::threads::run_in_pool(|| -> Result<f64> {
        sim.timers = Default::default();
        let t0 = Instant::now();
        sim.loop_started = Some(t0);
        let mut progress = Progress::new(sim, nsteps);
        let mut checks = crate::run::stability::Checks::new(sim, &plan);
        let mut stopping: Option<Stopping> = None;
        let r = (|| {
            for _ in 0..nsteps {
                let (builds, next_sort) = (sim.sys.neigh.nbuilds, sim.sys.sort.next);
                step(sim, &plan, &mut checks)?;
                progress.tick(sim);
                if let Some(sig) = signal_received() {
                    let st = stopping.get_or_insert_with(|| Stopping::start(sim, sig));
                    // a step that rebuilt the lists and sorted the atoms is one a restart file
                    // continues bit for bit: the resumed run's setup does the same
                    let exact = sim.sys.neigh.nbuilds != builds
                        && (sim.sys.sort.freq <= 0 || sim.sys.sort.next != next_sort);
                    let hurry = signals().count.load(Ordering::SeqCst) > 1;
                    if exact || hurry || st.expired(sim) || sim.sys.step == sim.run_last {
                        let how = if exact {
                            Resumable::Exact
                        } else {
                            Resumable::Close
                        };
                        return Err(interrupt(sim, sig, how));
                    }
                }
            }
            Ok(())
        })();
        progress.done(sim);
        r?;
        Ok(t0.elapsed().as_secs_f64())
    });
    end(sim);
    let loop_time = r?;
    if spec.post {
        crate::io::thermo::finish_run(sim, nsteps, loop_time);
    } else {
        // `run ... post no`: the Loop time line only
        let line = format!(
            "Loop time of {} on {} procs for {} steps with {} atoms\n",
            crate::printf::c_format("%.6g", loop_time).unwrap_or_default(),
            1,
            nsteps,
            sim.sys.atoms.len()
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
    sim.run_first = sim.sys.step;
    sim.run_last = sim.sys.step + spec.nsteps;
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
    sim.run_last = sim.sys.step + nsteps;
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
    sim.sys.atime = sim.time();
    sim.sys.atime_step = sim.sys.step;
}

/// LAMMPS `init()` checks that a user can act on.
fn check(sim: &mut Sim) -> Result<()> {
    if let Some(p) = &sim.pair {
        p.init(sim.ntypes)?;
    }
    crate::pair::lubricate::init_style::plan(sim)?;
    if sim.pair.is_some() && !sim.comm_vel {
        sim.note_once(
            "LAMMPS stops here (granular and lubricate pair styles need 'comm_modify vel yes'); sable does not need ghost velocities and goes on",
        );
    }
    // LAMMPS's tiled communication cannot reverse-communicate a contact history (CommTiled
    // has no `reverse_comm_variable`): with newton on, its FixNeighHistory stops the run at the
    // first neighbor rebuild. sable has no ghost atoms to communicate: the run is sound.
    if sim.comm_tiled && sim.newton_pair && sim.gran().is_some_and(|g| g.law.has_history()) {
        sim.note_once(
            "LAMMPS stops this run at its first neighbor rebuild (comm_style tiled with newton on cannot carry the contact history: Reverse comm fix variable not yet supported by CommTiled); sable has no ghost atoms and goes on",
        );
    }
    if sim.sys.dt <= 0.0 {
        return Err(Diag::new("the time step must be positive"));
    }
    for f in sim.fixes.values() {
        f.state.init(sim, &f.info)?;
    }
    Ok(())
}

fn rebuild(sim: &mut Sim, plan: &Plan, setup: bool) -> Result<()> {
    let t = Instant::now();
    let domain = sim.sys.domain.as_mut().expect("run needs a box");
    domain.pbc(&mut sim.sys.atoms);
    domain.reset_box(&sim.sys.atoms);
    if let Some(keep) = domain.keep_mask(&sim.sys.atoms) {
        sim.sys.atoms.retain(&keep);
    }
    // spatial sort at setup and from the due step on (LAMMPS: after exchange, before borders)
    crate::run::sort::at_rebuild(sim)?;
    // the pre_neighbor fixes (LAMMPS `Modify::pre_neighbor`, `setup_pre_neighbor` at setup):
    // the rigid bodies find their atoms again and give the contacts their masses
    sim.sys.mass_rigid.clear();
    for &k in &plan.hooks.pre_neighbor {
        let mut c = hook_ctx(sim, plan, k, !setup);
        let r = sim.fixes[k].state.pre_neighbor(&mut sim.sys, &mut c, setup);
        warn_all(sim, &c);
        r?;
    }
    let t1 = Instant::now();
    sim.timers.comm += (t1 - t).as_secs_f64();
    let domain = sim.sys.domain.as_ref().unwrap();
    // pair_style granular keeps more history values per contact than the gran/* styles
    let (blocks, flip, flip_owner) = match &plan.models {
        Some(m) => (m.blocks().max(1), m.flip.clone(), m.flip_owner.clone()),
        None => (1, Vec::new(), Vec::new()),
    };
    if sim.sys.neigh.hist_blocks.max(1) != blocks {
        // another layout: the history of the last run cannot be carried
        sim.sys.neigh.history = None;
    }
    sim.sys.neigh.hist_blocks = blocks;
    sim.sys.neigh.hist_flip = flip;
    // pair granular's rolling and twisting values, which LAMMPS negates when a pair's owner
    // changes: LAMMPS's owner of each pair, from its list's rule and bins
    sim.sys.neigh.owner_rule = (!flip_owner.is_empty()).then_some(OwnerRule {
        newton: sim.newton_pair,
        binsize: plan.lammps_binsize,
    });
    sim.sys.neigh.hist_flip_owner = flip_owner;
    sim.sys.neigh.build(
        &sim.sys.atoms,
        domain,
        plan.skin,
        plan.pair_history,
        &plan.gran_exclude,
    )?;
    if let Some(lp) = &plan.lubricate {
        // lubricate's own list (LAMMPS: the sub-style's list in a hybrid), on the same steps
        sim.sys.neigh_lub.fixed_cut = Some(lp.cutmax);
        sim.sys
            .neigh_lub
            .build(&sim.sys.atoms, domain, plan.skin, false, &plan.lub_exclude)?;
    }
    sim.timers.neigh += t1.elapsed().as_secs_f64();
    Ok(())
}

/// Forces at the current positions. `update` false in setup.
fn forces(sim: &mut Sim, plan: &Plan, update: bool) -> Result<()> {
    let t = Instant::now();
    // torques on a run's last step (and on every step once a signal asked the run to stop)
    // even when nothing in the run reads them: what comes after the run (write_dump, print, the
    // next run's first output) may, and LAMMPS's pair styles always compute them
    let with_torques;
    let plan = if !plan.rotation && (sim.sys.step == sim.run_last || signal_received().is_some()) {
        with_torques = Plan {
            rotation: true,
            ..plan.clone()
        };
        &with_torques
    } else {
        plan
    };
    // virials only on the steps where a reader reads them (every reader at the setup, where
    // the contact history is not updated)
    let mut virial = [0.0; 6];
    let due = plan.readers.due(sim, !update);
    let want_virial = due.virial;
    let mut vatom = if due.vatom || crate::run::plan::keep("stress") {
        Some(vec![[0.0; 6]; sim.sys.atoms.len()])
    } else {
        None
    };
    let v = crate::engine::force::Virial {
        global: want_virial.then_some(&mut virial),
        peratom: vatom.as_deref_mut(),
    };
    let written = match &plan.models {
        Some(m) => crate::engine::force::granular_compute(
            m,
            &plan.force_params(),
            &mut sim.sys.neigh,
            &mut sim.sys.atoms,
            &sim.sys.mass_rigid,
            sim.sys.dt,
            update,
            v,
        ),
        None => crate::engine::force::pair_compute(
            &plan.force_params(),
            &mut sim.sys.neigh,
            &mut sim.sys.atoms,
            &sim.sys.mass_rigid,
            sim.sys.dt,
            update,
            v,
        ),
    };
    // LAMMPS's force_clear, for what the pair loop did not write
    crate::engine::force::clear(&mut sim.sys.atoms, plan.rotation, written);
    // pair lubricate after the granular style (hybrid/overlay's order of sub-styles)
    if let Some(lp) = &plan.lubricate {
        let st = crate::pair::lubricate::init_style::step_inputs(sim, lp, sim.sys.step);
        crate::pair::lubricate::compute(
            lp,
            &st,
            &sim.sys.neigh_lub,
            &mut sim.sys.atoms,
            plan.rotation,
            want_virial.then_some(&mut virial),
            vatom.as_deref_mut(),
        );
    }
    sim.virial = want_virial.then_some(virial);
    sim.vatom = vatom;
    let t1 = Instant::now();
    sim.timers.pair += (t1 - t).as_secs_f64();
    // the post_force fixes in definition order (gravity, freeze, walls); at the setup, with the
    // fixes that have a setup of their own (LAMMPS `Modify::setup`: every fix's `setup`, which
    // for these is their `post_force`)
    // the dynamic groups take their atoms before the post_force fixes act (LAMMPS: FixGroup,
    // at the setup and on its steps, before the other fixes; measured against LAMMPS 22 Jul
    // 2025: after the step's reneighboring, before fix addforce of the group)
    crate::commands::group::update_dynamic(sim, !update)?;
    let mut crossed = None;
    let list = if update {
        &plan.hooks.post_force
    } else {
        &plan.hooks.setup
    };
    for &k in list {
        let mut c = hook_ctx(sim, plan, k, update);
        let r = if sim.fixes[k].has(crate::fix::mask::POST_FORCE) {
            prepare(sim, k, crate::fix::mask::POST_FORCE)
                .and_then(|()| sim.fixes[k].state.post_force(&mut sim.sys, &mut c))
        } else {
            sim.fixes[k].state.setup(&mut sim.sys, &mut c)
        };
        crossed = crossed.or(c.crossed.map(|c| (sim.fixes[k].id.clone(), c)));
        warn_all(sim, &c);
        if let Err(e) = r {
            sim.timers.modify += t1.elapsed().as_secs_f64();
            return Err(e);
        }
    }
    sim.timers.modify += t1.elapsed().as_secs_f64();
    match crossed {
        None => Ok(()),
        Some((id, c)) => {
            let i = c.index;
            let x = sim.sys.atoms.x[i];
            let v = sim.sys.atoms.v[i];
            Err(Diag::new(format!(
                "atom {} went through the wall of fix {id}: its centre is at {} = {:.6} beyond the wall at {:.6} (velocity ({:.4}, {:.4}, {:.4})); {}",
                sim.sys.atoms.tag[i],
                ["x", "y", "z"][c.dim],
                x[c.dim],
                c.wall,
                v.x,
                v.y,
                v.z,
                through_wall_cause(sim)
            ))
            .at_step(sim.sys.step))
        }
    }
}

/// Fix `k` evaluates the deck's values its hook `hook` uses, if it reads any
/// ([`crate::fix::mask::PREPARE`]).
fn prepare(sim: &mut Sim, k: usize, hook: u32) -> Result<()> {
    if !sim.fixes[k].has(crate::fix::mask::PREPARE) {
        return Ok(());
    }
    crate::fix::with_fix(sim, k, |st, sim, f| st.prepare(sim, f, hook))
}

/// The warnings a hook left in its context, printed once it is done.
fn warn_all(sim: &mut Sim, c: &StepCtx) {
    for w in &c.warnings {
        sim.warn(w);
    }
}

/// The context of a hook of fix `k` at this step.
fn hook_ctx(sim: &Sim, plan: &Plan, k: usize, update: bool) -> StepCtx {
    let f = &sim.fixes[k];
    StepCtx {
        update,
        rotation: plan.rotation,
        omega: plan.omega,
        ..StepCtx::new(sim.sys.step, sim.sys.dt, f.groupbit, f.column)
    }
}

/// Why a bead goes through a wall: the impact overlap v sqrt(m/kn) exceeds its radius (report
/// annex A: kn too soft), or the time step is too large.
fn through_wall_cause(sim: &Sim) -> String {
    if let Some(cause) = crate::run::stability::dt_cause(sim) {
        return cause;
    }
    "likely cause: the wall is too soft for the impact speed (the overlap at impact is about v sqrt(m/kn); report annex A: below kn ~ 350 beads sink through the floor) or dt is too large; see 'sable check'".to_string()
}

/// Virials at the setup of a resumed run, without touching the forces or the contact history:
/// a force call on copies.
fn forces_virial_only(sim: &mut Sim, plan: &Plan) {
    let (f, t) = (sim.sys.atoms.f.clone(), sim.sys.atoms.torque.clone());
    let hist = sim.sys.neigh.history.clone();
    let slots = sim.sys.neigh.slots.clone();
    let walls: Vec<_> = sim.sys.atoms.extra.clone();
    let _ = forces(sim, plan, false);
    sim.sys.atoms.f = f;
    sim.sys.atoms.torque = t;
    sim.sys.neigh.history = hist;
    sim.sys.neigh.slots = slots;
    sim.sys.atoms.extra = walls;
}

fn setup(sim: &mut Sim, plan: &Plan) -> Result<()> {
    crate::commands::group::check_dynamic(sim)?;
    crate::io::thermo::print_setup(sim, &plan.notes);
    crate::compute::eval::init_all(sim)?;
    crate::io::thermo::check_compatible(sim)?;
    crate::fix::setup_run(sim)?;
    rebuild(sim, plan, true)?;
    if !plan.hooks.pre_neighbor.is_empty() {
        // LAMMPS counts the degrees of freedom in the computes' setup, after the rigid bodies
        // are set up (`Modify::setup`)
        crate::compute::eval::init_all(sim)?;
    }
    // LAMMPS counts builds and dangerous builds per run, the setup build excluded
    sim.sys.neigh.nbuilds = 0;
    sim.sys.neigh.ndanger = 0;
    if crate::io::restart::resume_forces(sim) {
        sim.note_once("the run continues from the restart file with its forces (same settings): the resumed run is the run that wrote it");
        // the output of this step may still need virials
        let due = plan.readers.due(sim, true);
        if due.virial || due.vatom {
            forces_virial_only(sim, plan);
        }
        crate::commands::group::update_dynamic(sim, true)?;
    } else {
        forces(sim, plan, false)?;
    }
    // LAMMPS Modify::setup: the output fixes sample (and write) at a run's first step
    crate::fix::end_of_step(sim, &plan.hooks.end_of_step)?;
    crate::io::thermo::setup_output(sim)?;
    Ok(())
}

fn step(sim: &mut Sim, plan: &Plan, checks: &mut crate::run::stability::Checks) -> Result<()> {
    sim.sys.step += 1;
    let t = Instant::now();
    for &k in &plan.hooks.initial_integrate {
        prepare(sim, k, crate::fix::mask::INITIAL_INTEGRATE)?;
        let mut c = hook_ctx(sim, plan, k, true);
        let r = sim.fixes[k].state.initial_integrate(&mut sim.sys, &mut c);
        warn_all(sim, &c);
        r?;
    }
    sim.timers.modify += t.elapsed().as_secs_f64();

    // neighbor decision: forced by an insertion or a restart step, else the skin criterion
    let step = sim.sys.step;
    let forced = sim
        .fixes
        .values()
        .any(|f| f.state.next_reneighbor() == Some(step))
        || sim.restart.as_ref().is_some_and(|r| step % r.every == 0);
    let t = Instant::now();
    let rebuild_now = forced
        || sim
            .sys
            .neigh
            .decide(&sim.sys.neigh_settings, &sim.sys.atoms);
    sim.timers.neigh += t.elapsed().as_secs_f64();
    if rebuild_now {
        let t = Instant::now();
        for &k in &plan.hooks.pre_exchange {
            let mut c = hook_ctx(sim, plan, k, true);
            let first = sim.fixes[k].state.pre_exchange(&mut sim.sys, &mut c);
            warn_all(sim, &c);
            let first = first?;
            if let Some(first) = first {
                // the new atoms' per-atom arrays (LAMMPS `Modify::create_attribute`)
                crate::compute::set_arrays(sim, first);
                crate::fix::set_arrays(sim, first)?;
            }
        }
        // molecules just inserted become rigid bodies (LAMMPS: fix pour calls the rigid fix's
        // set_molecule)
        for m in std::mem::take(&mut sim.sys.new_molecules) {
            let Some(k) = sim.fixes.get_index_of(&m.fix) else {
                return Err(Diag::new(format!(
                    "no fix {} for the molecules of an insertion",
                    m.fix
                )));
            };
            sim.fixes[k].state.set_molecule(&mut sim.sys, &m)?;
        }
        sim.timers.modify += t.elapsed().as_secs_f64();
        rebuild(sim, plan, false)?;
    }
    forces(sim, plan, true)?;
    let t = Instant::now();
    for &k in &plan.hooks.final_integrate {
        let mut c = hook_ctx(sim, plan, k, true);
        let r = sim.fixes[k].state.final_integrate(&mut sim.sys, &mut c);
        warn_all(sim, &c);
        r?;
    }
    sim.timers.modify += t.elapsed().as_secs_f64();
    checks.after_step(sim, plan)?;
    let t = Instant::now();
    crate::fix::end_of_step(sim, &plan.hooks.end_of_step)?;
    sim.timers.modify += t.elapsed().as_secs_f64();
    let t = Instant::now();
    crate::io::thermo::step_output(sim)?;
    sim.timers.output += t.elapsed().as_secs_f64();
    Ok(())
}
