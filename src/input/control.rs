//! The reader's state between commands: the deck's control flow (`jump`, `label`, `if`).

use crate::error::Origin;
use std::collections::HashMap;
use std::sync::Arc;

/// Where a `jump` goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// `jump SELF`: the start of the file being read
    SelfFile,
    /// `jump FILE`: another file, read in place of the current one (as LAMMPS)
    File(String),
}

/// The reader's state between commands (LAMMPS `Input`: `label_active`, `labelstr`,
/// `jump_skip`, `ifthenelse_flag`).
#[derive(Debug, Default)]
pub struct Control {
    /// `jump ... LABEL` is looking for `label LABEL`: commands are skipped, without `$`
    /// substitution, until it is found (the jump's origin is kept for the error when it is not)
    pub label: Option<(String, Origin)>,
    /// `next` ran out of values: the next `jump` is skipped, which ends the loop
    pub jump_skip: bool,
    /// a `jump` executed by the current line (inside an `if` too): applied once the line is done
    pub pending_jump: Option<Target>,
    /// `quit`: no more commands are read; the exit status
    pub quit: Option<i32>,
    /// `include` depth
    pub depth: usize,
    /// how many commands other than [`super::CONTROL_COMMANDS`] have run
    pub activity: u64,
    /// how many commands have run
    pub executed: u64,
    /// at most this many commands (None: no limit): the tests that run made-up decks set it,
    /// since a loop that does something on each pass (a run, a create_atoms) and never ends is
    /// a valid deck, which only a budget can stop
    pub budget: Option<u64>,
    /// the state at the last execution of each `jump` (by its file and line)
    pub seen: HashMap<(Arc<str>, usize), u64>,
}
