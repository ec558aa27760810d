//! `sable analyze`: the report's chapter 5 on dumps (volume fraction, Voronoi volumes,
//! displacement statistics, mean square displacement), each as CSV tables and PNG/SVG figures.
//!
//! One table lists the analyses (as `sable::commands` lists the deck's commands); each takes
//! the words after its name and returns the process exit status.
//!
//! A crate of its own on the primitives only (crates/sable-core: errors, printf, threads, the
//! readers of dumps and restart headers), so that the compiler refuses an import of the deck,
//! the engine or the tools (issue 18). The root crate re-exports it as `sable::analyze`.

// Errors are `Diag` values carrying file, line, command, word and help: large, but only on the
// cold path (hot loops never return `Result`), so boxing them would buy nothing.
#![allow(clippy::result_large_err)]
// Component loops `for d in 0..3` index several arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]

pub mod cli;
pub mod displacement;
pub mod frames;
pub mod msd;
pub mod phi;
pub mod plot;
pub mod units;
pub mod voronoi;

/// An analysis: its name after `sable analyze`, one line of help, its entry point.
pub struct Analysis {
    pub name: &'static str,
    pub about: &'static str,
    pub main: fn(&[String]) -> i32,
}

/// The analyses, in the order of the report's chapter 5.
pub const ANALYSES: &[Analysis] = &[
    Analysis {
        name: "phi",
        about: "volume fraction profile, bulk average, against time, steady state (§5.1)",
        main: phi::main,
    },
    Analysis {
        name: "voronoi",
        about: voronoi::ABOUT,
        main: voronoi::main,
    },
    Analysis {
        name: "displacement",
        about: "distributions of δx, δxy per layer, Gaussian and Student's t fits (§5.3.1)",
        main: displacement::main,
    },
    Analysis {
        name: "trajectory",
        about: "paths of chosen beads, unwrapped (§5.3.2)",
        main: displacement::trajectory_main,
    },
    Analysis {
        name: "msd",
        about: "mean square displacement per layer, slope and D, scalings (§5.4)",
        main: msd::main,
    },
];

/// Entry point: the arguments after `sable analyze`.
pub fn main(args: &[String]) -> i32 {
    let usage = || {
        let mut s = String::from(
            "usage: sable analyze ANALYSIS [options] DUMP...\n\nDUMP: dump files, folders of them, or patterns with '*' (quoted or expanded by\nthe shell). Every analysis takes --run LABEL DUMP..., --label, --out DIR,\n--no-plots, --box, --all-frames, --diameter (the unit of the lengths written).\n\nanalyses:\n",
        );
        for a in ANALYSES {
            s.push_str(&format!("  {:<14} {}\n", a.name, a.about));
        }
        s.push_str("(sable analyze ANALYSIS --help for its options)\n");
        s
    };
    match args.first().map(|s| s.as_str()) {
        None => {
            eprint!("{}", usage());
            2
        }
        Some("-h") | Some("--help") => {
            print!("{}", usage());
            0
        }
        Some("help") => match args
            .get(1)
            .and_then(|n| ANALYSES.iter().find(|a| a.name == n))
        {
            Some(a) => (a.main)(&["--help".to_string()]),
            None => {
                print!("{}", usage());
                0
            }
        },
        Some(name) => match ANALYSES.iter().find(|a| a.name == name) {
            Some(a) => (a.main)(&args[1..]),
            None => {
                let names: Vec<&str> = ANALYSES.iter().map(|a| a.name).collect();
                let near = sable_core::error::closest(name, names.iter().copied());
                eprintln!(
                    "sable analyze: unknown analysis '{name}'{}\n{}",
                    near.map(|n| format!(" (did you mean '{n}'?)"))
                        .unwrap_or_default(),
                    usage()
                );
                2
            }
        },
    }
}
