//! Control commands: variable, print, include, echo, log, run.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::input::lexer::{self, DollarRef};
use crate::input::variables;
use crate::io::output::Echo;
use crate::run::verlet::RunSpec;
use crate::sim::Sim;

pub fn variable(sim: &mut Sim, a: &Args) -> Result<()> {
    let name = a.word(0, "a variable name")?;
    let style = a.word(1, "a variable style (index, string, equal, delete)")?;
    let mut values: Vec<String> = a.w[2..].iter().map(|w| w.text.clone()).collect();
    if style == "string" && values.len() == 1 {
        // string variables substitute their own argument (LAMMPS Variable::set)
        values[0] = substitute_all(sim, &values[0])?;
    }
    let existed = sim.vars.map.contains_key(name);
    sim.vars.define(name, style, &values)?;
    if style == "atomfile" && !existed {
        if sim.sys.domain.is_none() {
            sim.vars.map.shift_remove(name);
            return Err(Diag::new(
                "an atomfile-style variable needs the atoms: define the box and the atoms first",
            )
            .word(style));
        }
        if let Err(e) = variables::eval::atomfile_apply(sim, name) {
            sim.vars.map.shift_remove(name);
            return Err(e);
        }
    }
    Ok(())
}

/// Command-side substitution of `$` references in an argument whose quotes were removed.
/// `$name` and `$(formula)` of `text` substituted now (print, fix print).
pub(crate) fn substitute_all(sim: &mut Sim, text: &str) -> Result<String> {
    lexer::substitute(text, |r| match r {
        DollarRef::Var(n) => variables::eval::substitute_var(sim, n),
        DollarRef::Immediate { expr, format } => {
            variables::eval::substitute_immediate(sim, expr, *format)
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
        // `sable check` keeps it for the deck's readers, writing nothing
        // (crates/sable-core/src/scratch.rs)
        if crate::scratch::write(&f, format!("{text}\n").as_bytes(), append) {
            return Ok(());
        }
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
    // an error inside the included file names its own file and line, then this include
    crate::input::run_file(sim, &f).map_err(|mut e| {
        if e.origin.is_some() {
            e.included_from.push(a.origin.clone());
        }
        e
    })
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
    if sim.check_mode {
        // its output stays on the screen
        return not_run(sim, "log");
    }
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
                if n < sim.sys.step {
                    return Err(Diag::new(format!(
                        "run {n} upto: the current step {} is already past {n}",
                        sim.sys.step
                    )));
                }
                spec.nsteps = n - sim.sys.step;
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
    if let Some(s) = spec.start.filter(|&s| s > sim.sys.step) {
        return Err(Diag::new(format!(
            "the start step {s} is after the first step of the run ({}): expected start <= {}",
            sim.sys.step, sim.sys.step
        ))
        .word(s.to_string()));
    }
    if let Some(s) = spec.stop.filter(|&s| {
        sim.sys
            .step
            .checked_add(spec.nsteps)
            .is_some_and(|end| s < end)
    }) {
        return Err(Diag::new(format!(
            "the stop step {s} is before the last step of the run ({}): expected stop >= {}",
            sim.sys.step + spec.nsteps,
            sim.sys.step + spec.nsteps
        ))
        .word(s.to_string()));
    }
    if sim.sys.step.checked_add(spec.nsteps).is_none() {
        return Err(Diag::new(format!(
            "too many timesteps: step {} + {} steps is past the largest step number 2^63-1 (LAMMPS: Too many timesteps)",
            sim.sys.step, spec.nsteps
        ))
        .word(a.w[0].text.clone()));
    }
    if sim.check_mode {
        return crate::run::check::report_run(sim, &spec);
    }
    let cut = sim.max_run_steps.filter(|&m| m < spec.nsteps);
    crate::run::verlet::run(sim, &spec)?;
    if let Some(m) = cut {
        stop_after_restart(sim, m, spec.nsteps - m);
    }
    Ok(())
}

/// `-stop-after N` cut a run short: a restart file where it stopped, as a run stopped by a
/// signal writes one ([`crate::io::restart::stop_file`]: under the deck's `restart` name, else
/// `sable-stop-after.STEP.restart`), so that the quick look can be continued. A file that cannot
/// be written is a warning: the run itself went well.
fn stop_after_restart(sim: &mut Sim, done: i64, left: i64) {
    let step = sim.sys.step;
    let path = crate::io::restart::stop_file(sim, "stop-after");
    match crate::io::restart::write_file(sim, &path) {
        Ok(()) => sim.out.line(&format!(
            "sable: -stop-after {done}: the run stopped at step {step}, {left} steps before its end; restart file {path} (go on with 'read_restart {path}', the deck's settings and 'run {left}')"
        )),
        Err(e) => sim.warn(&format!(
            "-stop-after {done}: the run stopped at step {step} but its restart file {path} could not be written: {}",
            e.message
        )),
    }
}

/// `label ID`: a place `jump FILE ID` can go to. Reached in the normal flow, it does nothing
/// (the search of a jump for its label is done by the reader, [`crate::input::run_source`]).
pub fn label(_sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    Ok(())
}

/// `jump FILE [LABEL]` (doc `jump.rst`): go on reading at the start of FILE (`SELF`: the file
/// being read), or at `label LABEL` in it. Skipped once after a `next` ran out of values.
pub fn jump(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 2, "FILE [LABEL]")?;
    if sim.control.jump_skip {
        sim.control.jump_skip = false;
        return Ok(());
    }
    let target = match a.word(0, "SELF or a file name")? {
        "SELF" => crate::input::control::Target::SelfFile,
        f => {
            if !crate::scratch::exists(f) {
                return Err(Diag::new("cannot open this input file: it does not exist")
                    .word(f)
                    .help("SELF jumps within the file being read"));
            }
            crate::input::control::Target::File(f.to_string())
        }
    };
    crate::input::control::Control::check_progress(sim, a.origin)?;
    if let Some(l) = a.get(1) {
        sim.control.label = Some((l.to_string(), a.origin.clone()));
    }
    sim.control.pending_jump = Some(target);
    Ok(())
}

/// `next V1 V2 ...` (doc `next.rst`): each variable to its next value; when one has none
/// left, it is deleted and the next `jump` is skipped.
pub fn next(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.is_empty() {
        return Err(Diag::new(
            "next needs the names of the variables to move on",
        ));
    }
    let names: Vec<&str> = a.w.iter().map(|w| w.text.as_str()).collect();
    let mut notes = Vec::new();
    let done = sim.vars.next(&names, &mut notes)?;
    // atomfile variables that moved on read their next set onto the atoms now
    for n in &names {
        if matches!(sim.vars.map.get(*n), Some(variables::Var::AtomFile { .. })) {
            variables::eval::atomfile_apply(sim, n)?;
        }
    }
    for n in notes {
        sim.out.line(&n);
    }
    if done {
        sim.control.jump_skip = true;
    }
    Ok(())
}

/// `if BOOLEAN then CMD... [elif BOOLEAN CMD...]... [else CMD...]` (doc `if.rst`, LAMMPS
/// `Input::ifthenelse`): the Boolean is substituted (it is quoted, so the line's
/// substitution left it alone) and evaluated; the commands of the first true branch run one
/// after the other, each substituted when it runs.
pub(crate) fn if_then(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.len() < 3 {
        return Err(Diag::new(
            "if needs a Boolean, then, and at least one command: if \"BOOLEAN\" then \"CMD\" ...",
        ));
    }
    if a.get(1) != Some("then") {
        return Err(Diag::new("expected 'then' after the Boolean").word(a.w[1].text.clone()));
    }
    let words: Vec<&str> = a.w.iter().map(|w| w.text.as_str()).collect();
    // (LAMMPS compares the words with their quotes removed: a quoted "else" is the keyword)
    let is_kw = |k: usize| words[k] == "elif" || words[k] == "else";
    // the branches: (condition, first command, one past the last)
    let mut k = 2;
    let mut cond: Option<&str> = Some(words[0]);
    loop {
        let first = k;
        while k < words.len() && !is_kw(k) {
            k += 1;
        }
        if first == k {
            return Err(Diag::new("a branch of this if has no command").word(
                words
                    .get(k)
                    .map(|s| s.to_string())
                    .unwrap_or_else(|| words[k - 1].to_string()),
            ));
        }
        let take = match cond {
            None => true,
            Some(b) => {
                let text = substitute_all(sim, b)?;
                crate::input::boolean::evaluate(&text).map_err(|m| Diag::new(m).word(text))? != 0.0
            }
        };
        if take {
            return run_commands(sim, a, &words[first..k]);
        }
        if k == words.len() {
            return Ok(());
        }
        if words[k] == "elif" {
            let b = words
                .get(k + 1)
                .ok_or_else(|| Diag::new("elif needs a Boolean and commands").word("elif"))?;
            cond = Some(b);
            k += 2;
        } else {
            cond = None;
            k += 1;
        }
    }
}

/// The commands of a taken `if` branch, as LAMMPS `Input::one` runs them: each echoed,
/// substituted and executed; while a `jump` among them looks for its label, only `label`
/// commands are looked at.
fn run_commands(sim: &mut Sim, a: &Args, cmds: &[&str]) -> Result<()> {
    for c in cmds {
        if sim.control.quit.is_some() {
            break;
        }
        let l = lexer::LogicalLine {
            origin: a.origin.clone(),
            text: c.to_string(),
            ..Default::default()
        };
        if sim.control.label.is_some() {
            crate::input::seek_label(sim, &l)?;
            continue;
        }
        crate::input::execute_line(sim, &l)?;
    }
    Ok(())
}

/// `quit [STATUS]`: stop reading input; sable exits with STATUS (0).
pub fn quit(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(0, 1, "[STATUS]")?;
    let status = match a.get(0) {
        None => 0,
        Some(_) => a.int_min(0, 0, "the exit status")? as i32,
    };
    sim.control.quit = Some(status);
    Ok(())
}

/// `clear` (LAMMPS `Input::clear`): everything is deleted (box, atoms, styles, fixes,
/// computes, dumps, groups, regions, the step count) except the variables, the reader's
/// state, the log and echo settings and the command-line settings.
pub fn clear(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(0, 0, "nothing")?;
    if let Some(e) = crate::io::dump::close_all(sim).into_iter().next() {
        return Err(e);
    }
    let out = std::mem::take(&mut sim.out);
    let mut fresh = Sim::new(out);
    std::mem::swap(&mut fresh.vars, &mut sim.vars);
    std::mem::swap(&mut fresh.control, &mut sim.control);
    std::mem::swap(&mut fresh.notes_done, &mut sim.notes_done);
    fresh.started = sim.started;
    fresh.nthreads = sim.nthreads;
    fresh.max_run_steps = sim.max_run_steps;
    fresh.stability = sim.stability;
    fresh.check_mode = sim.check_mode;
    fresh.create_dirs = sim.create_dirs;
    *sim = fresh;
    Ok(())
}

/// `shell CMD ARGS` (doc `shell.rst`): the file-system commands LAMMPS runs itself (cd,
/// mkdir, rm, rmdir, mv, putenv). A failure is a warning, as in LAMMPS. sable runs no other
/// program: LAMMPS would hand anything else to the system shell.
/// `sable check` changes no file: a command that would is validated, then not run, with a note.
fn not_run(sim: &mut Sim, what: &str) -> Result<()> {
    sim.note_once(&format!(
        "check: '{what}' is not run (sable check changes no file)"
    ));
    Ok(())
}

pub fn shell(sim: &mut Sim, a: &Args) -> Result<()> {
    let cmd = a.word(0, "a shell command (cd, mkdir, rm, rmdir, mv, putenv)")?;
    let args: Vec<&str> = a.w[1..].iter().map(|w| w.text.as_str()).collect();
    let need = |n: usize, what: &str| -> Result<()> {
        if args.len() < n {
            Err(Diag::new(format!("shell {cmd} needs {what}")).word(cmd))
        } else {
            Ok(())
        }
    };
    let mut failures = Vec::new();
    // `sable check` changes no file (cd and putenv change what the deck reads: they run)
    let dry = sim.check_mode && matches!(cmd, "mkdir" | "rm" | "rmdir" | "mv");
    match cmd {
        "cd" => {
            a.count(2, 2, "cd DIR")?;
            if let Err(e) = std::env::set_current_dir(args[0]) {
                failures.push((args[0].to_string(), e));
            }
        }
        "mkdir" => {
            need(1, "at least one folder")?;
            if dry {
                return not_run(sim, &format!("shell {cmd}"));
            }
            for d in &args {
                if let Err(e) = std::fs::create_dir_all(d) {
                    failures.push((d.to_string(), e));
                }
            }
        }
        "rm" => {
            need(1, "at least one file")?;
            if dry {
                return not_run(sim, &format!("shell {cmd}"));
            }
            for f in &args {
                if let Err(e) = std::fs::remove_file(f) {
                    failures.push((f.to_string(), e));
                }
            }
        }
        "rmdir" => {
            need(1, "at least one folder")?;
            if dry {
                return not_run(sim, &format!("shell {cmd}"));
            }
            for d in &args {
                if let Err(e) = std::fs::remove_dir(d) {
                    failures.push((d.to_string(), e));
                }
            }
        }
        "mv" => {
            a.count(3, 3, "mv OLD NEW")?;
            if dry {
                return not_run(sim, &format!("shell {cmd}"));
            }
            if let Err(e) = std::fs::rename(args[0], args[1]) {
                failures.push((args[0].to_string(), e));
            }
        }
        "putenv" => {
            need(1, "at least one NAME=VALUE")?;
            for kv in &args {
                let (k, v) = kv.split_once('=').unwrap_or((kv, ""));
                if k.is_empty() || k.contains('\0') || v.contains('\0') {
                    return Err(Diag::new("expected NAME=VALUE").word(*kv));
                }
                // SAFETY: sable's threads are rayon workers, which do not read the environment
                // while input commands run
                unsafe { std::env::set_var(k, v) };
            }
        }
        other => {
            return Err(Diag::new(
                "sable runs no other program: shell takes cd, mkdir, rm, rmdir, mv or putenv",
            )
            .word(other))
        }
    }
    for (what, e) in failures {
        sim.warn(&format!("shell {cmd} {what} failed: {e}"));
    }
    Ok(())
}
