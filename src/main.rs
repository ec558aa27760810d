//! The `sable` command line, following LAMMPS's: `sable -in FILE [-var NAME VALUE ...]
//! [-log FILE|none] [-screen none] [-echo none|screen|log|both]`; without `-in` the deck is read
//! from standard input.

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
}

const USAGE: &str = "usage: sable [-in FILE] [-var NAME VALUE ...] [-log FILE|none] [-screen none] [-echo none|screen|log|both] [-nocite] [-sf STYLE] [-pk STYLE ARGS] [-stop-after STEPS]";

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
            "-h" | "-help" | "--help" => return Err(USAGE.into()),
            w => return Err(format!("unknown command-line option '{w}'\n{USAGE}")),
        }
    }
    Ok(c)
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
    // subcommands: sable translate | compare | check | analyze | units | commands ...
    let sub: Option<fn(&[String]) -> i32> = match args.first().map(|s| s.as_str()) {
        Some("translate") => Some(sable::tools::translate::main),
        Some("compare") => Some(sable::tools::compare::main),
        Some("check") => Some(sable::tools::check::main),
        Some("analyze") => Some(sable::analyze::main),
        Some("units") => Some(sable::analyze::units::main),
        Some("commands") => Some(sable::commands::doc::main),
        _ => None,
    };
    if let Some(f) = sub {
        return ExitCode::from(f(&args[1..]).clamp(0, 255) as u8);
    }
    let cli = match parse_cli(&args) {
        Ok(c) => c,
        Err(m) => {
            eprintln!("{m}");
            return ExitCode::from(2);
        }
    };
    let mut out = Output::default();
    if cli.screen {
        out.screen = Some(Box::new(std::io::stdout()));
    }
    out.echo = cli.echo;
    if let Some(l) = &cli.log {
        if let Err(e) = out.open_log(l, false) {
            eprintln!("ERROR: cannot open the log file {l}: {e}");
            return ExitCode::from(1);
        }
    }
    let mut sim = Sim::new(out);
    sim.max_run_steps = cli.stop_after;
    if let Some(n) = cli.threads {
        sim.nthreads = n;
    }
    // SIGINT/SIGTERM: stop at the end of the step, with a restart file (a second signal kills)
    let flag = sable::engine::verlet::stop_flag();
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let _ = signal_hook::flag::register_conditional_shutdown(sig, 130, flag.clone());
        let _ = signal_hook::flag::register(sig, flag.clone());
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
    sable::io::dump::close_all(&mut sim);
    match result {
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
            }
            sim.out.flush();
            eprintln!("{msg}");
            ExitCode::from(if sim.interrupted { 130 } else { 1 })
        }
    }
}
