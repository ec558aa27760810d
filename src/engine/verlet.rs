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
    check(sim)?;
    sim.run_first = sim.step;
    sim.run_last = sim.step + spec.nsteps;
    sim.running = true;
    let r = (|| -> Result<f64> {
        setup(sim, &plan)?;
        sim.timers = Default::default();
        let t0 = Instant::now();
        for _ in 0..spec.nsteps {
            step(sim, &plan)?;
        }
        Ok(t0.elapsed().as_secs_f64())
    })();
    sim.running = false;
    // fold the elapsed steps into the simulated time (LAMMPS Update::update_time)
    sim.atime = sim.time();
    sim.atime_step = sim.step;
    let loop_time = r?;
    if spec.post {
        crate::io::thermo::finish_run(sim, &plan, spec.nsteps, loop_time);
    } else {
        // `run ... post no`: the Loop time line only
        let line = format!(
            "Loop time of {} on {} procs for {} steps with {} atoms\n",
            crate::input::expr::c_format("%.6g", loop_time).unwrap_or_default(),
            sim.nthreads,
            spec.nsteps,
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
    // the virial only on steps whose output reads the pressure
    let mut virial = [0.0; 6];
    let want_virial = crate::io::thermo::needs_virial(sim);
    crate::engine::force::pair_compute(
        plan,
        &mut sim.neigh,
        &mut sim.atoms,
        sim.dt,
        update,
        want_virial.then_some(&mut virial),
    );
    sim.virial = want_virial.then_some(virial);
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
    forces(sim, plan, false);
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
