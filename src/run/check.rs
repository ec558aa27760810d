//! What `run N` does under `sable check` (src/tools/check.rs): the plan and the time scales of
//! the run, then the run's own start, so that check and run refuse the same decks; no step is
//! made and nothing is written.

use crate::error::Result;
use crate::pointers::Pointers;
use crate::run::plan::Plan;
use crate::run::verlet::RunSpec;
use crate::sim::Sim;

/// What `run` does in check mode: the plan and the time scales of this run, then the run's own
/// start ([`crate::run::verlet::start`]: its checks, its setup and the outputs of its first
/// step, no file written), so that a deck the run refuses before its first step is refused
/// here with the same error; no step is made.
pub(crate) fn report_run(sim: &mut Sim, spec: &RunSpec) -> Result<()> {
    let (origin, _) = sim.current.clone().unwrap_or_default();
    let plan = Plan::new(sim);
    let pair = sim.gran().map(|g| {
        let p = &g.p;
        format!(
            "pair_style {}: kn {} kt {} gamma_n {} gamma_t {} xmu {}",
            g.style, p.kn, p.kt, p.gamman, p.gammat, p.xmu
        )
    });
    let o = &mut sim.out;
    o.line("");
    o.line(&format!(
        "== run {} at {origin} (steps {} to {}) ==",
        spec.nsteps,
        sim.sys.step,
        sim.sys.step + spec.nsteps
    ));
    if let Some(line) = &pair {
        o.line(line);
    }
    for f in sim.fixes.values() {
        o.line(&format!("fix {} {} {}", f.id, f.group, f.style));
    }
    o.line(&format!("neighbor skin {}", plan.skin));
    if let (_, Some(n)) = crate::run::plan::choose_skin(sim) {
        sim.out.line(&format!("  ({n})"));
    }
    for n in &plan.notes {
        sim.out.line(&format!("plan: {n}"));
    }
    let r = crate::scales::analyse(sim);
    for l in &r.lines {
        sim.out.line(l);
    }
    for w in r.warnings.iter().chain(&r.rules) {
        sim.warn_once(w);
    }
    crate::run::verlet::start(sim, spec, &plan)?;
    // the state after the run is not known: the step counter, the clock and the count of runs
    // go on as if it ran, and the beads it would have made are remembered
    sim.sys.step += spec.nsteps;
    crate::run::verlet::end(sim);
    sim.nruns += 1;
    if let Some(b) = crate::scales::bead(sim) {
        sim.check_bead = Some(b);
    }
    Ok(())
}
