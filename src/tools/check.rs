//! `sable check DECK [-var NAME VALUE ...]`: reads and validates the whole deck, makes no step
//! and writes nothing. At each `run` it prints the plan (styles, what will be computed, what is
//! left out and why) and the time scales, restitution and overlaps of the contact models
//! (src/scales.rs), with warnings where the report's rules are broken; then it starts the run
//! as the run does ([`crate::run::verlet::start`]: the run's checks, its setup, the outputs
//! of its first step), so that check and run refuse the same decks with the same error
//! (docs/input-language.md lists what that start checks). What the deck writes is kept in memory
//! for the deck's own readers (src/io/scratch.rs), never written.

use crate::error::Result;
use crate::io::output::Output;
use crate::run::plan::Plan;
use crate::run::verlet::RunSpec;
use crate::sim::Sim;

const USAGE: &str = "usage: sable check DECK [-var NAME VALUE ...]";

const HELP: &str = "usage: sable check DECK [-var NAME VALUE ...]

Reads and validates the whole deck as a run would, runs nothing and writes nothing. At each
run it prints the plan (styles, what will be computed, what is left out and why) and the time
scales of the contact models (contact time, restitution, overlaps under gravity), with
warnings where the report's rules are broken. Exit status 0 when the deck is valid, 1 when it
is not (the error names file, line, command and word), 2 for a bad command line.

  DECK                     the input deck
  -var, -v NAME VALUE ...  set an index variable, as sable -var (LAMMPS's -var)
  -h, --help               this text
";

pub fn main(args: &[String]) -> i32 {
    if args
        .iter()
        .any(|a| matches!(a.as_str(), "-h" | "-help" | "--help"))
    {
        print!("{HELP}");
        return 0;
    }
    let Some(deck) = args.first().filter(|a| !a.starts_with('-')) else {
        eprintln!("{USAGE}");
        return 2;
    };
    let out = Output {
        screen: Some(Box::new(std::io::stdout())),
        echo: crate::io::output::Echo::None,
        ..Output::default()
    };
    let mut sim = Sim::new(out);
    sim.check_mode = true;
    // what the deck writes is kept in memory for its own readers (src/io/scratch.rs)
    crate::scratch::enable();
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "-var" | "-v" if i + 2 < args.len() + 1 && i + 2 <= args.len() => {
                let mut vals = Vec::new();
                let mut j = i + 2;
                while j < args.len() && !args[j].starts_with('-') {
                    vals.push(args[j].clone());
                    j += 1;
                }
                if vals.is_empty() {
                    eprintln!("-var needs a name and at least one value\n{USAGE}");
                    return 2;
                }
                if let Err(e) = sim.vars.set_index(&args[i + 1], vals) {
                    eprintln!("{e}");
                    return 2;
                }
                i = j;
            }
            w => {
                eprintln!("unknown option '{w}'\n{USAGE}");
                return 2;
            }
        }
    }
    sim.out.line(&format!(
        "sable check {deck}: reads the deck, runs nothing, writes nothing"
    ));
    match crate::input::run_file(&mut sim, deck) {
        Ok(()) => {
            let n = sim
                .notes_done
                .iter()
                .filter(|s| s.starts_with("W:"))
                .count();
            sim.out.line(&format!("{deck}: valid; {n} warning(s)"));
            sim.out.flush();
            0
        }
        Err(e) => {
            sim.out.flush();
            eprintln!("{e}");
            1
        }
    }
}

/// What `run` does in check mode: the plan and the time scales of this run, then the run's own
/// start ([`crate::run::verlet::start`]: its checks, its setup and the outputs of its first
/// step, no file written), so that a deck the run refuses before its first step is refused
/// here with the same error; no step is made.
pub(crate) fn report_run(sim: &mut Sim, spec: &RunSpec) -> Result<()> {
    let (origin, _) = sim.current.clone().unwrap_or_default();
    let plan = Plan::new(sim);
    let o = &mut sim.out;
    o.line("");
    o.line(&format!(
        "== run {} at {origin} (steps {} to {}) ==",
        spec.nsteps,
        sim.sys.step,
        sim.sys.step + spec.nsteps
    ));
    if let Some(p) = sim
        .pair
        .as_deref()
        .and_then(crate::pair::find::<crate::pair::gran_hooke_history::GranPair>)
    {
        o.line(&format!(
            "pair_style {}: kn {} kt {} gamma_n {} gamma_t {} xmu {}",
            p.style, p.p.kn, p.p.kt, p.p.gamman, p.p.gammat, p.p.xmu
        ));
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
