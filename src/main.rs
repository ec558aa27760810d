//! The `sable` command line, following LAMMPS's: `sable -in FILE [-var NAME VALUE ...]
//! [-log FILE|none] [-screen none] [-echo none|screen|log|both]`; without `-in` the deck is read
//! from standard input. LAMMPS's single-dash options are parsed here by hand (clap does not
//! model `-var NAME V1 V2`); the subcommands (`sable check|translate|compare|analyze|units|
//! commands`) parse their own options, and `sable --help` lists them all.

use sable::io::output::{Echo, Output};
use sable::{Diag, Sim};
use std::io::Read;
use std::process::ExitCode;

struct Cli {
    input: Option<String>,
    vars: Vec<(String, Vec<String>)>,
    log: Option<String>,
    screen: bool,
    echo: Echo,
    notes: Vec<String>,
    stop_after: Option<i64>,
    /// -pk omp N
    threads: Option<usize>,
    /// -stability stop|warn|off
    stability: sable::run::stability::Mode,
    /// -progress N: seconds between progress lines when standard error is not a terminal
    progress: Option<u64>,
    /// -h, -help, --help: print the help and stop
    help: bool,
}

const USAGE: &str = "usage: sable [-in FILE] [-var NAME VALUE ...] [-log FILE|none] [-screen none] [-echo none|screen|log|both] [-nocite] [-sf STYLE] [-pk STYLE ARGS] [-stop-after STEPS] [-stability stop|warn|off] [-progress SECONDS]";

fn parse_cli(args: &[String]) -> Result<Cli, String> {
    let mut c = Cli {
        input: None,
        vars: Vec::new(),
        log: Some("log.lammps".into()),
        screen: true,
        echo: Echo::Log,
        notes: Vec::new(),
        stop_after: None,
        threads: None,
        stability: Default::default(),
        progress: None,
        help: false,
    };
    let mut i = 0;
    let need = |i: usize, what: &str| -> Result<String, String> {
        args.get(i + 1)
            .cloned()
            .ok_or_else(|| format!("'{}' needs {what}\n{USAGE}", args[i]))
    };
    while i < args.len() {
        match args[i].as_str() {
            "-in" | "-i" => {
                c.input = Some(need(i, "a file name")?);
                i += 2;
            }
            "-var" | "-v" => {
                let name = need(i, "a variable name and at least one value")?;
                let mut vals = vec![need(i + 1, "at least one value")?];
                let mut j = i + 3;
                while j < args.len() && !args[j].starts_with('-') {
                    vals.push(args[j].clone());
                    j += 1;
                }
                c.vars.push((name, vals));
                i = j;
            }
            "-log" | "-l" => {
                let f = need(i, "a file name or none")?;
                c.log = if f == "none" { None } else { Some(f) };
                i += 2;
            }
            "-screen" | "-sc" => {
                let f = need(i, "none")?;
                if f != "none" {
                    return Err(format!("-screen takes 'none' only (sable writes the screen to standard output), not '{f}'"));
                }
                c.screen = false;
                i += 2;
            }
            "-echo" | "-e" => {
                c.echo = match need(i, "none, screen, log or both")?.as_str() {
                    "none" => Echo::None,
                    "screen" => Echo::Screen,
                    "log" => Echo::Log,
                    "both" => Echo::Both,
                    w => return Err(format!("-echo takes none, screen, log or both, not '{w}'")),
                };
                i += 2;
            }
            "-nocite" | "-nc" => i += 1,
            "-stop-after" => {
                let n = need(i, "a number of steps")?;
                c.stop_after =
                    Some(n.parse().ok().filter(|&v: &i64| v >= 0).ok_or_else(|| {
                        format!("-stop-after takes a number of steps, not '{n}'")
                    })?);
                i += 2;
            }
            "-stability" => {
                let w = need(i, "stop, warn or off")?;
                c.stability = sable::run::stability::Mode::parse(&w).ok_or_else(|| {
                    format!("-stability takes stop, warn or off, not '{w}'\n{USAGE}")
                })?;
                i += 2;
            }
            "-progress" => {
                let n = need(i, "a number of seconds")?;
                c.progress = Some(n.parse().map_err(|_| {
                    format!("-progress takes a number of seconds between progress lines (0: none), not '{n}'")
                })?);
                i += 2;
            }
            "-sf" | "-suffix" => {
                let s = need(i, "a suffix style")?;
                c.notes.push(format!(
                    "-sf {s} ignored: sable has one engine, threaded by itself"
                ));
                i += 2;
            }
            "-pk" | "-package" => {
                let s = need(i, "a package style")?;
                let mut j = i + 2;
                while j < args.len() && !args[j].starts_with('-') {
                    j += 1;
                }
                if s == "omp" {
                    // -pk omp N: the number of threads (0: OMP_NUM_THREADS or every core)
                    let n = args.get(i + 2).and_then(|v| v.parse::<usize>().ok());
                    match n {
                        Some(0) => c.threads = None,
                        Some(n) => c.threads = Some(n),
                        None => {
                            return Err(format!(
                                "-pk omp needs a number of threads, not '{}'\n{USAGE}",
                                args.get(i + 2).map(String::as_str).unwrap_or("")
                            ))
                        }
                    }
                    if j > i + 3 {
                        c.notes
                            .push(format!("-pk omp: {} ignored", args[i + 3..j].join(" ")));
                    }
                } else {
                    c.notes
                        .push(format!("-pk {s} {} ignored", args[i + 2..j].join(" ")));
                }
                i = j;
            }
            "-h" | "-help" | "--help" => {
                c.help = true;
                i += 1;
            }
            w if i == 0 && !w.starts_with('-') => {
                let names = SUBCOMMANDS.iter().map(|s| s.0).chain(["help"]);
                let near = sable::error::closest(w, names)
                    .map(|n| format!(" (did you mean 'sable {n}'?)"))
                    .unwrap_or_default();
                return Err(format!(
                    "unknown subcommand '{w}'{near}: sable --help lists them; a deck is run with sable -in FILE\n{USAGE}"
                ));
            }
            w => return Err(format!("unknown command-line option '{w}'\n{USAGE}")),
        }
    }
    Ok(c)
}

/// A subcommand: its name, one line of help, its entry point (the words after its name; returns
/// the exit status).
type Sub = (&'static str, &'static str, fn(&[String]) -> i32);

/// The subcommands, as `sable --help` lists them.
const SUBCOMMANDS: &[Sub] = &[
    (
        "check",
        "read and validate a deck, run nothing: the plan, time scales, restitution, warnings",
        sable::tools::check::main,
    ),
    (
        "translate",
        "write a deck in LAMMPS 22 Jul 2025 syntax (--check: list the lines that would change)",
        sable::tools::translate::main,
    ),
    (
        "compare",
        "compare two dumps frame by frame and column by column, exit status by a tolerance",
        sable::tools::compare::main,
    ),
    (
        "analyze",
        "the report's chapter 5 on dumps: phi, voronoi, displacement, trajectory, msd",
        sable::analyze::main,
    ),
    (
        "units",
        "the report's dimensionless units in SI (§4.2.2)",
        sable::analyze::units::main,
    ),
    (
        "commands",
        "list every command and style sable accepts, with its status",
        sable::commands::doc::main,
    ),
];

/// `sable --help`: the run's options and the subcommands.
fn help() -> String {
    let mut s = format!(
        "{}: runs LAMMPS input decks for granular matter on its own DEM engine.

usage: sable [-in FILE] [-var NAME VALUE ...] [-log FILE|none] [-screen none] [-echo ...] ...
       sable SUBCOMMAND [options]      (sable SUBCOMMAND --help for its own)

Running a deck (LAMMPS's command-line options; without -in the deck is read from standard input):
  -in, -i FILE              the input deck
  -var, -v NAME VALUE ...   set an index variable (as the deck's variable NAME index VALUE ...)
  -log, -l FILE|none        the log file [default: log.lammps]
  -screen, -sc none         write nothing to the screen
  -echo, -e none|screen|log|both   echo the deck's commands [default: log]
  -nocite, -nc              accepted (sable writes no citation file)
  -sf STYLE                 accepted and ignored (sable has one engine)
  -pk omp N                 the number of threads (0: OMP_NUM_THREADS, else every core); other
                            -pk packages are accepted and ignored
  -stop-after STEPS         end every run after at most STEPS steps (a quick look at a long deck),
                            with a restart file to go on from
  -stability stop|warn|off  the run's stability checks [default: stop]: stop on a non-finite
                            value, a bead moving farther than its radius in a step, or an energy
                            gain the time step explains; warn: only warn on those two (a
                            non-finite value still stops); off: check nothing, as LAMMPS
  -progress SECONDS         seconds between progress lines when standard error is not a
                            terminal [default: 60; 0: none]
  -h, -help, --help         this text

Subcommands:
",
        format_args!("sable {}", env!("CARGO_PKG_VERSION"))
    );
    for (name, about, _) in SUBCOMMANDS {
        s.push_str(&format!("  {name:<10} {about}\n"));
    }
    s.push_str("  help SUB   the help of a subcommand (as sable SUB --help)\n");
    s
}

fn main() -> ExitCode {
    // an argument that is not UTF-8 (a Latin-1 -var value) is an error naming it, not a panic
    let mut args: Vec<String> = Vec::new();
    for (k, a) in std::env::args_os().skip(1).enumerate() {
        match a.into_string() {
            Ok(s) => args.push(s),
            Err(a) => {
                eprintln!(
                    "ERROR: command-line argument {} ('{}') is not UTF-8 text: write it in UTF-8",
                    k + 1,
                    a.to_string_lossy()
                );
                return ExitCode::from(2);
            }
        }
    }
    // subcommands: sable translate | compare | check | analyze | units | commands | help ...
    if let Some(first) = args.first() {
        if let Some((_, _, f)) = SUBCOMMANDS.iter().find(|s| s.0 == first) {
            // Rust ignores SIGPIPE, so that printing to a closed pipe panics: the tools take
            // back the default, and `sable analyze ... | head` ends quietly when head does.
            // (A run keeps ignoring it: a closed screen must not kill it without its restart
            // file.)
            // SAFETY: setting a signal's disposition to its default before any thread starts
            unsafe {
                libc::signal(libc::SIGPIPE, libc::SIG_DFL);
            }
            return ExitCode::from(f(&args[1..]).clamp(0, 255) as u8);
        }
        if first == "help" {
            return match args.get(1) {
                None => {
                    print!("{}", help());
                    ExitCode::SUCCESS
                }
                Some(sub) => match SUBCOMMANDS.iter().find(|s| s.0 == sub) {
                    Some((_, _, f)) => {
                        let mut rest: Vec<String> = args[2..].to_vec();
                        rest.push("--help".into());
                        ExitCode::from(f(&rest).clamp(0, 255) as u8)
                    }
                    None => {
                        eprintln!("sable help: no subcommand '{sub}' (sable --help lists them)");
                        ExitCode::from(2)
                    }
                },
            };
        }
    }
    let cli = match parse_cli(&args) {
        Ok(c) => c,
        Err(m) => {
            say(&m);
            return ExitCode::from(2);
        }
    };
    if cli.help {
        print!("{}", help());
        return ExitCode::SUCCESS;
    }
    // SIGINT (Ctrl-C), SIGTERM and SIGHUP (a closed terminal or ssh session): the run stops at
    // a step it can be resumed from, with a restart file; a second signal stops it at the end
    // of the current step. No signal ends the process in the middle of a write: the handler
    // only records it (docs/running-the-report.md).
    for sig in [
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
    ] {
        // SAFETY: the handler only stores to atomics, which is async-signal-safe
        let _ = unsafe {
            signal_hook::low_level::register(sig, move || sable::run::signals::on_signal(sig))
        };
    }
    if let Some(n) = cli.progress {
        sable::run::progress::set_progress_interval(n);
    }
    sable::files::set_owner(cli.input.as_deref().unwrap_or("<stdin>"));
    sable::files::enable_locks();
    let code = run(&cli);
    sable::files::release_locks();
    code
}

/// A line on standard error that never panics (after SIGHUP the terminal is gone).
fn say(m: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{m}");
}

fn run(cli: &Cli) -> ExitCode {
    let mut out = Output::default();
    if cli.screen {
        out.screen = Some(Box::new(std::io::stdout()));
    }
    out.echo = cli.echo;
    if let Some(l) = &cli.log {
        if let Err(e) = out.open_log(l, false) {
            say(&format!("ERROR: cannot open the log file {l}: {e}"));
            return ExitCode::from(1);
        }
    }
    let mut sim = Sim::new(out);
    sim.max_run_steps = cli.stop_after;
    sim.stability = cli.stability;
    if let Some(n) = cli.threads {
        sim.nthreads = n;
    }
    sim.out.line(&sable::banner());
    for n in &cli.notes {
        sim.out.line(&format!("sable: {n}"));
    }
    let mut result: Result<(), Diag> = Ok(());
    for (name, vals) in &cli.vars {
        if let Err(e) = sim.vars.set_index(name, vals.clone()) {
            result = Err(e);
        }
    }
    if result.is_ok() {
        result = match &cli.input {
            Some(f) => sable::input::run_file(&mut sim, f),
            None => {
                // bytes, as a deck file (src/input/text.rs)
                let mut b = Vec::new();
                match std::io::stdin().read_to_end(&mut b) {
                    Ok(_) => match sable::input::text::decode("<stdin>", &b) {
                        Ok(t) => sable::input::run_text(&mut sim, "<stdin>", &t),
                        Err(e) => Err(e),
                    },
                    Err(e) => Err(Diag::new(format!("cannot read standard input: {e}"))),
                }
            }
        };
    }
    // a signal during the last command, after the last run
    if result.is_ok() && sim.control.quit.is_none() {
        result = sable::run::signals::check_signal(&mut sim);
    }
    // every file of many frames gets its final name, cut back to its last whole frame; each
    // file that cannot is said in the log and on standard error, after the deck's own error
    let mut closing = sable::io::dump::close_all(&mut sim);
    if result.is_ok() && !closing.is_empty() {
        result = Err(closing.remove(0));
    }
    let signal = sable::run::signals::signal_received().filter(|_| sim.interrupted);
    let ok = result.is_ok();
    let code = match result {
        Ok(()) if sim.control.quit.is_some() => {
            // LAMMPS `quit N` ends at once with status N, without the wall-time line
            sim.out.flush();
            ExitCode::from(sim.control.quit.unwrap_or(0).clamp(0, 255) as u8)
        }
        Ok(()) => {
            let t = sim.started.elapsed().as_secs();
            sim.out.line(&format!(
                "Total wall time: {}:{:02}:{:02}",
                t / 3600,
                (t / 60) % 60,
                t % 60
            ));
            sim.out.flush();
            ExitCode::SUCCESS
        }
        Err(e) => {
            let msg = e.to_string();
            if let Some(w) = &mut sim.out.log {
                use std::io::Write;
                let _ = writeln!(w, "{msg}");
                for c in &closing {
                    let _ = writeln!(w, "{c}");
                }
            }
            sim.out.flush();
            say(&msg);
            // a run stopped by a signal exits as the signal would have: 128 + its number
            // (130 SIGINT, 143 SIGTERM, 129 SIGHUP), as shells report it
            ExitCode::from(match signal {
                Some(s) => (128 + s).clamp(0, 255) as u8,
                None => 1,
            })
        }
    };
    for e in &closing {
        say(&e.to_string());
    }
    if let Some(e) = &sim.out.log_error {
        say(&format!("sable: {e}: the log is incomplete"));
        if ok {
            // the thermo record is lost: not a success
            return ExitCode::from(1);
        }
    }
    code
}
