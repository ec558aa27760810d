//! Control commands: variable, print, include, echo, log, run.

use super::args::Args;
use crate::engine::verlet::RunSpec;
use crate::error::{Diag, Result};
use crate::input::lexer::{self, DollarRef};
use crate::input::variables;
use crate::io::output::Echo;
use crate::sim::Sim;

pub fn variable(sim: &mut Sim, a: &Args) -> Result<()> {
    let name = a.word(0, "a variable name")?;
    let style = a.word(1, "a variable style (index, string, equal, delete)")?;
    let mut values: Vec<String> = a.w[2..].iter().map(|w| w.text.clone()).collect();
    if style == "string" && values.len() == 1 {
        // string variables substitute their own argument (LAMMPS Variable::set)
        values[0] = substitute_all(sim, &values[0])?;
    }
    sim.vars.define(name, style, &values)
}

/// Command-side substitution of `$` references in an argument whose quotes were removed.
fn substitute_all(sim: &mut Sim, text: &str) -> Result<String> {
    lexer::substitute(text, |r| match r {
        DollarRef::Var(n) => variables::substitute_var(sim, n),
        DollarRef::Immediate { expr, format } => {
            variables::substitute_immediate(sim, expr, *format)
        }
    })
}

pub fn print(sim: &mut Sim, a: &Args) -> Result<()> {
    let text = a.word(0, "the text to print (quote it if it has spaces)")?;
    let text = substitute_all(sim, text)?;
    let mut screen = true;
    let mut file: Option<(String, bool)> = None;
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "file" | "append" => {
                let f = a.word(k + 1, "a file name")?;
                file = Some((f.to_string(), a.w[k].text == "append"));
                k += 2;
            }
            "screen" => {
                screen = a.yes_no(k + 1, "screen")?;
                k += 2;
            }
            "universe" => {
                a.yes_no(k + 1, "universe")?;
                k += 2;
            }
            _ => return Err(a.unknown_keyword(k, &["file", "append", "screen", "universe"])),
        }
    }
    if screen {
        sim.out.line(&text);
    } else if let Some(w) = &mut sim.out.log {
        use std::io::Write;
        let _ = writeln!(w, "{text}");
    }
    if let Some((f, append)) = file {
        use std::io::Write;
        let mut h = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(&f)
            .map_err(|e| Diag::new(format!("cannot open the print file: {e}")).word(f.clone()))?;
        writeln!(h, "{text}").map_err(|e| Diag::new(e.to_string()).word(f))?;
    }
    Ok(())
}

pub fn include(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "FILE")?;
    let f = a.word(0, "a file name")?.to_string();
    crate::input::run_file(sim, &f)
}

pub fn echo(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "none|screen|log|both")?;
    sim.out.echo = match a.choice(0, "the echo mode", &["none", "screen", "log", "both"])? {
        "none" => Echo::None,
        "screen" => Echo::Screen,
        "log" => Echo::Log,
        _ => Echo::Both,
    };
    Ok(())
}

pub fn log(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 2, "FILE [append]")?;
    let f = a.word(0, "a file name or none")?;
    let append = match a.get(1) {
        None => false,
        Some("append") => true,
        Some(_) => return Err(a.unknown_keyword(1, &["append"])),
    };
    sim.out.flush();
    sim.out.log = None;
    if f != "none" {
        sim.out
            .open_log(f, append)
            .map_err(|e| Diag::new(format!("cannot open the log file: {e}")).word(f))?;
    }
    Ok(())
}

pub fn run(sim: &mut Sim, a: &Args) -> Result<()> {
    let n = a.int_min(0, 0, "the number of steps")?;
    let mut spec = RunSpec {
        nsteps: n,
        pre: true,
        post: true,
        ..Default::default()
    };
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "upto" => {
                if n < sim.step {
                    return Err(Diag::new(format!(
                        "run {n} upto: the current step {} is already past {n}",
                        sim.step
                    )));
                }
                spec.nsteps = n - sim.step;
                k += 1;
            }
            "start" => {
                spec.start = Some(a.int_min(k + 1, 0, "the start step")?);
                k += 2;
            }
            "stop" => {
                spec.stop = Some(a.int_min(k + 1, 0, "the stop step")?);
                k += 2;
            }
            "pre" => {
                spec.pre = a.yes_no(k + 1, "pre")?;
                k += 2;
            }
            "post" => {
                spec.post = a.yes_no(k + 1, "post")?;
                k += 2;
            }
            "every" => {
                return Err(Diag::new("sable does not support run ... every yet").word("every"))
            }
            _ => {
                return Err(a.unknown_keyword(k, &["upto", "start", "stop", "pre", "post", "every"]))
            }
        }
    }
    if let Some(s) = spec.start.filter(|&s| s > sim.step) {
        return Err(Diag::new(format!(
            "the start step {s} is after the first step of the run ({}): expected start <= {}",
            sim.step, sim.step
        ))
        .word(s.to_string()));
    }
    if let Some(s) = spec
        .stop
        .filter(|&s| sim.step.checked_add(spec.nsteps).is_some_and(|end| s < end))
    {
        return Err(Diag::new(format!(
            "the stop step {s} is before the last step of the run ({}): expected stop >= {}",
            sim.step + spec.nsteps,
            sim.step + spec.nsteps
        ))
        .word(s.to_string()));
    }
    if sim.step.checked_add(spec.nsteps).is_none() {
        return Err(Diag::new(format!(
            "too many timesteps: step {} + {} steps is past the largest step number 2^63-1 (LAMMPS: Too many timesteps)",
            sim.step, spec.nsteps
        ))
        .word(a.w[0].text.clone()));
    }
    if sim.check_mode {
        return crate::tools::check::report_run(sim, &spec);
    }
    crate::engine::verlet::run(sim, &spec)
}
