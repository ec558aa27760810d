//! Reading and executing decks: the lexical rules in [`lexer`], variables in [`variables`],
//! formulas in [`expr`].

pub mod expr;
pub mod lexer;
pub mod variables;

use crate::error::{Diag, Result};
use crate::sim::Sim;
use lexer::{DollarRef, LogicalLine};
use std::sync::Arc;

/// How deep `include` may nest (a file that includes itself would otherwise overflow the stack).
const MAX_INCLUDE_DEPTH: usize = 64;

thread_local! {
    static DEPTH: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Run every command of a file (`-in FILE`, `include FILE`).
pub fn run_file(sim: &mut Sim, path: &str) -> Result<()> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Diag::new(format!("cannot read the input file: {e}")).word(path))?;
    let depth = DEPTH.get();
    if depth >= MAX_INCLUDE_DEPTH {
        return Err(Diag::new(format!(
            "input files nested more than {MAX_INCLUDE_DEPTH} deep: does this file include itself?"
        ))
        .word(path));
    }
    DEPTH.set(depth + 1);
    let r = run_source(sim, path, &text);
    DEPTH.set(depth);
    r
}

/// Run every command of a deck given as text, named `name` in messages.
pub fn run_source(sim: &mut Sim, name: &str, text: &str) -> Result<()> {
    let file: Arc<str> = Arc::from(name);
    let lines = lexer::logical_lines(&file, text)?;
    for l in &lines {
        execute_line(sim, l)?;
    }
    Ok(())
}

/// One command: echo, comment removal, `$` substitution, word split, dispatch.
pub fn execute_line(sim: &mut Sim, l: &LogicalLine) -> Result<()> {
    sim.out.echo_command(&l.text);
    if let Some(n) = l.swallowed_line {
        sim.warn(&format!(
            "{}:{}: a comment ends with '&', so line {n} is part of the comment (as in LAMMPS) and is not executed",
            l.origin.file, l.origin.line
        ));
    }
    let text = lexer::strip_comment(&l.text);
    let ctx = |d: Diag| Diag {
        origin: Some(l.origin.clone()),
        ..d
    };
    let substituted = lexer::substitute(text, |r| match r {
        DollarRef::Var(name) => variables::substitute_var(sim, name),
        DollarRef::Immediate { expr, format } => {
            variables::substitute_immediate(sim, expr, *format)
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
