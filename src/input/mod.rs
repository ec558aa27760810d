//! Reading and executing decks: the lexical rules in [`lexer`], variables in [`variables`],
//! formulas in [`expr`], and the reader that `jump`, `label`, `next`, `if`, `include` and
//! `quit` steer ([`Control`], LAMMPS `Input::file`).

pub mod args;
pub mod boolean;
pub mod control;
pub mod expr;
pub mod lexer;
pub mod text;
pub mod variables;

use control::{Control, Target};

use crate::error::{Diag, Origin, Result};
use crate::sim::Sim;
use lexer::{DollarRef, LogicalLine};
use std::sync::Arc;

/// How deep `include` may nest (a file that includes itself would otherwise overflow the stack).
const MAX_INCLUDE_DEPTH: usize = 64;

/// Commands that only steer the input or print: a loop made of them alone, coming back to the
/// same `jump` with every variable as it was, can never end ([`Control::check_progress`]).
pub(crate) const CONTROL_COMMANDS: &[&str] = &[
    "variable", "next", "jump", "label", "if", "print", "echo", "log", "include", "shell",
];

impl Control {
    /// A `jump` is about to loop back: if the state (every variable, the step, the atoms, the
    /// count of commands that did something) is the one of this jump's previous execution, the
    /// loop between them has changed nothing and will repeat for ever.
    pub(crate) fn check_progress(sim: &mut Sim, origin: &Origin) -> Result<()> {
        use std::hash::Hasher;
        let mut h = std::collections::hash_map::DefaultHasher::new();
        sim.vars.fingerprint(&mut h);
        h.write_i64(sim.sys.step);
        h.write_usize(sim.sys.atoms.len());
        h.write_u64(sim.control.activity);
        let fp = h.finish();
        let key = (origin.file.clone(), origin.line);
        if sim.control.seen.insert(key, fp) == Some(fp) {
            return Err(Diag::new(
                "this jump comes back with nothing changed since it last ran (no variable moved on, no command did anything): the loop would never end",
            )
            .help("a loop needs 'next' on its index or loop variable before the jump"));
        }
        Ok(())
    }
}

/// Run every command of a file (`-in FILE`, `include FILE`).
pub fn run_file(sim: &mut Sim, path: &str) -> Result<()> {
    let text = read_deck(path)?;
    if sim.control.depth >= MAX_INCLUDE_DEPTH {
        return Err(Diag::new(format!(
            "input files nested more than {MAX_INCLUDE_DEPTH} deep: does this file include itself?"
        ))
        .word(path));
    }
    sim.control.depth += 1;
    let r = run_text(sim, path, &text);
    sim.control.depth -= 1;
    r
}

/// A deck's bytes, decoded as src/input/text.rs says (any byte in a comment, a binary file
/// refused).
pub(crate) fn read_deck(path: &str) -> Result<text::Text> {
    text::read(path, "cannot read the input file")
}

/// Run every command of a deck given as text, named `name` in messages.
pub(crate) fn run_source(sim: &mut Sim, name: &str, text: &str) -> Result<()> {
    run_text(
        sim,
        name,
        &text::Text {
            text: text.to_string(),
            bad: Vec::new(),
        },
    )
}

/// Run every command of a decoded deck, named `name` in messages. The file is read as LAMMPS
/// reads it: line after line, `jump` moving the reading point (or replacing the file), `label`
/// ending the search of a `jump` for it.
pub fn run_text(sim: &mut Sim, name: &str, text: &text::Text) -> Result<()> {
    let mut file: Arc<str> = Arc::from(name);
    let mut lines = lexer::logical_lines_marked(&file, &text.text, &text.bad)?;
    let mut pos = 0;
    loop {
        if sim.control.quit.is_some() {
            return Ok(());
        }
        let Some(l) = lines.get(pos) else {
            if let Some((label, origin)) = sim.control.label.take() {
                return Err(Diag::new(format!(
                    "label {label} was not found in {file} (a jump looks for its label from the start of the file to its end)"
                ))
                .word(label)
                .in_command(&origin, "jump"));
            }
            return Ok(());
        };
        pos += 1;
        if sim.control.label.is_some() {
            seek_label(sim, l)?;
            continue;
        }
        // a signal that came between runs stops the deck before its next command
        crate::run::signals::check_signal(sim)?;
        execute_line(sim, l)?;
        if let Some(t) = sim.control.pending_jump.take() {
            if let Target::File(path) = t {
                let text = read_deck(&path).map_err(|d| d.in_command(&l.origin, "jump"))?;
                file = Arc::from(path.as_str());
                lines = lexer::logical_lines_marked(&file, &text.text, &text.bad)?;
            }
            pos = 0;
        }
    }
}

/// While a `jump` looks for its label: is this line `label LABEL`? (LAMMPS parses skipped
/// lines without substituting variables, which may not be defined yet.)
pub(crate) fn seek_label(sim: &mut Sim, l: &LogicalLine) -> Result<()> {
    let text = lexer::strip_comment(&l.text);
    let ctx = |d: Diag| Diag {
        origin: Some(l.origin.clone()),
        ..d
    };
    let words = lexer::split_words(text).map_err(ctx)?;
    if words.first().is_some_and(|w| w.text == "label") {
        let found = words.get(1).map(|w| w.text.as_str());
        if sim.control.label.as_ref().map(|(s, _)| s.as_str()) == found {
            sim.control.label = None;
        }
    }
    Ok(())
}

/// One command: echo, comment removal, `$` substitution, word split, dispatch.
pub(crate) fn execute_line(sim: &mut Sim, l: &LogicalLine) -> Result<()> {
    sim.out.echo_command(&l.text);
    if let Some(n) = l.swallowed_line {
        sim.warn(&format!(
            "{}:{}: a comment ends with '&', so line {n} is part of the comment (as in LAMMPS) and is not executed",
            l.origin.file, l.origin.line
        ));
    }
    let text = lexer::strip_comment(&l.text);
    lexer::check_bytes(l, text)?;
    let ctx = |d: Diag| Diag {
        origin: Some(l.origin.clone()),
        ..d
    };
    let substituted = lexer::substitute(text, |r| match r {
        DollarRef::Var(name) => variables::eval::substitute_var(sim, name),
        DollarRef::Immediate { expr, format } => {
            variables::eval::substitute_immediate(sim, expr, *format)
        }
    })
    .map_err(ctx)?;
    if substituted != text {
        sim.out.echo_command(&substituted);
    }
    let words = lexer::split_words(&substituted).map_err(ctx)?;
    if words.is_empty() {
        return Ok(());
    }
    crate::commands::execute(sim, &l.origin, &words)
}
