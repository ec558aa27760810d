//! `sable check DECK [-var NAME VALUE ...]`: reads and validates the whole deck, makes no step
//! and writes nothing. At each `run` it prints the plan (styles, what will be computed, what is
//! left out and why) and the time scales, restitution and overlaps of the contact models
//! (src/scales.rs), with warnings where the report's rules are broken; then it starts the run
//! as the run does ([`crate::run::verlet::start`]: the run's checks, its setup, the outputs
//! of its first step), so that check and run refuse the same decks with the same error
//! (docs/input-language.md lists what that start checks; the `run` of a check is
//! [`crate::run::check`]). What the deck writes is kept in memory
//! for the deck's own readers (crates/sable-core/src/scratch.rs), never written.

use crate::io::output::Output;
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
    // what the deck writes is kept in memory for its own readers (crates/sable-core/src/scratch.rs)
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
