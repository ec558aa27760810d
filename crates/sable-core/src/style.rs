//! What every style table entry says of its style (LAMMPS's `style_*.h` registry, with the
//! documentation sable writes from it): the name, how much of LAMMPS's style sable has, a
//! summary, the 2025 usage line and the notes of docs/commands.md. A style's file holds its
//! entry beside its code; the tables of `sable commands` and docs/commands.md are gathered
//! from the entries (`fix::table::styles()`, `compute::table::styles()`, `pair::table::styles()`).

/// How much of LAMMPS's command or style sable implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// as LAMMPS 22 Jul 2025
    Done,
    /// the parts the notes list work; the rest gives "sable does not support ... yet"
    Partial,
    /// a 2013 command: accepted, with the modern form it stands for
    Legacy(&'static str),
}

impl Status {
    /// The word docs/commands.md shows.
    pub fn word(self) -> &'static str {
        match self {
            Status::Done => "done",
            Status::Partial => "partial",
            Status::Legacy(_) => "legacy",
        }
    }
}

/// The documentation of one style: its row of docs/commands.md and of `sable commands`.
#[derive(Clone, Copy, Debug)]
pub struct StyleInfo {
    /// the style name, as in the deck (`nve/sphere`)
    pub name: &'static str,
    /// how much of it sable implements
    pub status: Status,
    /// what it does, in a few words
    pub summary: &'static str,
    /// the 2025 syntax
    pub usage: &'static str,
    /// what sable accepts and how it differs from LAMMPS
    pub notes: &'static str,
}

/// The error for a `kind` style `name` that is not in its table: one LAMMPS has and sable does
/// not yet (in `not_yet`, with the help `see`), or an unknown one, listing the `known` names
/// with the closest of them as help.
pub fn unknown_style(
    kind: &str,
    name: &str,
    known: &[&str],
    not_yet: &[&str],
    see: &str,
) -> crate::error::Diag {
    use crate::error::{did_you_mean, Diag};
    if not_yet.contains(&name) {
        return Diag::new(format!("sable does not support this {kind} style yet"))
            .word(name)
            .help(see);
    }
    let d = Diag::new(format!(
        "unknown {kind} style: expected one of {}",
        known.join(", ")
    ))
    .word(name);
    match did_you_mean(name, known.iter().copied()) {
        Some(h) => d.help(h),
        None => d,
    }
}
