//! The command lines of the analyses, parsed by clap: every analysis declares its options with
//! their help (so `--help` lists exactly what the parser accepts), and the options every
//! analysis of dumps has are declared once here, under one name each: the dumps (files,
//! folders, or patterns with `*` quoted or expanded by the shell), `--out`, `--no-plots`, the
//! box of a dump without one (`--box`, `--boundary`, `--box-from`), `--all-frames`, and in
//! [`runs_args`] `--run LABEL DUMP...` and `--label`.
//!
//! The parsed line is handed to the analysis as [`super::frames::Args`] (options by their long
//! name), so that the analyses read it as they did before clap.

use super::frames::{Args, RunArg};
use clap::{Arg, ArgAction, Command};

/// A flag (no value).
pub fn flag(name: &'static str, help: &'static str) -> Arg {
    Arg::new(name)
        .long(name)
        .action(ArgAction::SetTrue)
        .help(help)
}

/// An option taking one value (numbers may be negative: `--floor -0.5`).
pub fn opt(name: &'static str, value: &'static str, help: &'static str) -> Arg {
    Arg::new(name)
        .long(name)
        .value_name(value)
        .num_args(1)
        .allow_negative_numbers(true)
        .help(help)
}

/// The command of an analysis of dumps: `sable analyze NAME`, with the options they all share.
/// `out` is the default output folder.
pub fn dumps_command(
    name: &'static str,
    about: &'static str,
    out: &'static str,
    after: &'static str,
) -> Command {
    Command::new(name)
        .bin_name(format!("sable analyze {name}"))
        .about(about)
        .after_help(after)
        .disable_version_flag(true)
        .arg(
            Arg::new("dumps")
                .value_name("DUMP")
                .num_args(0..)
                .action(ArgAction::Append)
                .help(
                    "dump files (dump custom or dump xyz, text or gzip), folders of them, or \
                     patterns with '*' in the file name, quoted ('dump/dump_vib_*.gz') or \
                     expanded by the shell",
                ),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .short('o')
                .value_name("DIR")
                .num_args(1)
                .help(format!("output folder [default: {out}]")),
        )
        .arg(flag("no-plots", "tables only, no figures").visible_alias("no-plot"))
        .arg(flag(
            "all-frames",
            "keep the frames off the dumps' step grid (a frame written at Ctrl-C), which are \
                 otherwise left out with a warning",
        ))
        .arg(
            Arg::new("box")
                .long("box")
                .num_args(6)
                .value_names(["XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"])
                .allow_negative_numbers(true)
                .help(
                    "the box of dumps that have none (dump xyz); by default it is read from the \
                     run's log.lammps beside the dump (or in the folder above)",
                ),
        )
        .arg(
            Arg::new("boundary")
                .long("boundary")
                .num_args(3)
                .value_names(["X", "Y", "Z"])
                .help(
                    "with --box: the boundary as LAMMPS's boundary command (p p fm) [default: \
                     that of the log, else p p f]",
                ),
        )
        .arg(opt(
            "box-from",
            "FILE",
            "read the box of dumps that have none from this LAMMPS log, data file or sable \
             restart file",
        ))
}

/// The options of analyses that place beads in layers and time in periods: `--diameter`
/// ([`diameter_arg`]), `--floor` ([`floor_arg`]), `--period` and `--timestep` ([`time_args`]).
pub fn geometry_args(cmd: Command) -> Command {
    time_args(cmd.arg(diameter_arg()).arg(floor_arg()))
}

/// `--diameter D`: the bead diameter in the dump's length unit, the unit of every length the
/// analyses write (frames.rs, `Frames::in_diameters`).
pub fn diameter_arg() -> Arg {
    opt(
        "diameter",
        "D",
        "bead diameter, in the dump's length unit: the layer thickness, and the unit of every \
         length written (tables, figures, printed values) [default: 1]",
    )
}

/// `--floor Z`, the same for every analysis.
pub fn floor_arg() -> Arg {
    opt(
        "floor",
        "Z",
        "height of the floor at the dumps, in the dump's length unit [default: 0: the report \
         dumps when the floor is at its lowest, eq. 4.1]",
    )
}

/// `--period T` and `--timestep DT`: times in periods.
pub fn time_args(cmd: Command) -> Command {
    cmd.arg(opt(
        "period",
        "T",
        "the vibration period in time units; times are in periods [default: the interval \
         between dumps (the spacing of their steps), as the report dumps once per period]",
    ))
    .arg(opt(
        "timestep",
        "DT",
        "the deck's timestep [default: 0.001, the report's]",
    ))
}

/// `--label NAME`: the name of a single run in the tables and legends.
pub fn label_arg() -> Arg {
    opt(
        "label",
        "NAME",
        "the name of the run in the tables and legends [default: the dumps' file name without \
         its step and extension]",
    )
}

/// `--run LABEL DUMP...` (a run, one of several in one analysis) and `--label` (the name of
/// a single run), the same for every analysis.
pub fn runs_args(cmd: Command) -> Command {
    cmd.arg(
        Arg::new("run")
            .long("run")
            .num_args(2..)
            .action(ArgAction::Append)
            .value_names(["LABEL", "DUMP"])
            .help(
                "a run: its label (KEY=VALUE,...: A= amplitude and T= period are read by the \
                 scalings of msd) and its dumps; repeat for each run",
            ),
    )
    .arg(label_arg())
}

/// Parse an analysis' command line. Ok(None): `--help` was printed (exit 0); Err: the exit
/// status of a bad command line (2), the message printed.
pub fn parse(cmd: &Command, args: &[String]) -> Result<Option<Args>, i32> {
    let name = cmd.get_bin_name().unwrap_or("sable analyze").to_string();
    let m = match cmd
        .clone()
        .try_get_matches_from(std::iter::once(name.clone()).chain(args.iter().cloned()))
    {
        Ok(m) => m,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    Ok(None)
                }
                _ => {
                    let _ = e.print();
                    Err(2)
                }
            };
        }
    };
    let mut a = Args::default();
    for arg in cmd.get_arguments() {
        let id = arg.get_id().as_str();
        if matches!(id, "dumps" | "run" | "help") {
            continue;
        }
        let key = format!("--{id}");
        if matches!(arg.get_action(), ArgAction::SetTrue) {
            if m.get_flag(id) {
                a.flags.push(key);
            }
        } else if let Some(v) = m.get_many::<String>(id) {
            let v: Vec<&str> = v.map(|s| s.as_str()).collect();
            a.opts.push((key, v.join(" ")));
        }
    }
    let dumps: Vec<String> = m
        .get_many::<String>("dumps")
        .map(|v| v.cloned().collect())
        .unwrap_or_default();
    a.words = dumps.clone();
    if !dumps.is_empty() {
        a.runs.push(RunArg {
            label: a.get("--label").map(String::from),
            patterns: dumps,
        });
    }
    if let Ok(Some(occ)) = m.try_get_occurrences::<String>("run") {
        for o in occ {
            let v: Vec<String> = o.cloned().collect();
            a.runs.push(RunArg {
                label: Some(v[0].clone()),
                patterns: v[1..].to_vec(),
            });
        }
    }
    Ok(Some(a))
}
