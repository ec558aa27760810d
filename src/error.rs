//! One diagnostic type for every error sable reports.
//!
//! LAMMPS reports `ERROR: <message> (src/file.cpp:line)` and the last command. A physicist needs
//! more: which file and line of *their* deck, which command, the word that is wrong and what was
//! expected there. Every error in sable carries those fields; run-time errors add the step.

use std::fmt;
use std::sync::Arc;

/// Where a command came from: the deck file and the line of its first physical line.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Origin {
    pub file: Arc<str>,
    pub line: usize,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Diag {
    /// File and line of the command; `None` for errors outside any deck (command line, I/O).
    pub origin: Option<Origin>,
    /// The command name (`fix pour`, `pair_style`, ...).
    pub command: Option<String>,
    /// The offending word, as written in the deck.
    pub word: Option<String>,
    /// What is wrong / what was expected.
    pub message: String,
    /// A suggestion: the closest valid keyword, the modern form, ...
    pub help: Option<String>,
    /// The timestep for errors raised while running.
    pub step: Option<i64>,
    /// The `include` commands that led to the file of `origin`, innermost first.
    pub included_from: Vec<Origin>,
}

pub type Result<T, E = Diag> = std::result::Result<T, E>;

impl Diag {
    pub fn new(message: impl Into<String>) -> Diag {
        Diag {
            origin: None,
            command: None,
            word: None,
            message: message.into(),
            help: None,
            step: None,
            included_from: Vec::new(),
        }
    }
    pub fn word(mut self, w: impl Into<String>) -> Diag {
        self.word = Some(w.into());
        self
    }
    pub fn help(mut self, h: impl Into<String>) -> Diag {
        self.help = Some(h.into());
        self
    }
    pub fn at_step(mut self, step: i64) -> Diag {
        self.step = Some(step);
        self
    }
    /// Fill in the origin and command if not already set (the innermost context wins).
    pub fn in_command(mut self, origin: &Origin, command: &str) -> Diag {
        if self.origin.is_none() {
            self.origin = Some(origin.clone());
        }
        if self.command.is_none() {
            self.command = Some(command.to_string());
        }
        self
    }
}

impl fmt::Display for Diag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ERROR: ")?;
        if let Some(o) = &self.origin {
            write!(f, "{o}: ")?;
        }
        if let Some(c) = &self.command {
            write!(f, "{c}: ")?;
        }
        if let Some(s) = self.step {
            write!(f, "at step {s}: ")?;
        }
        if let Some(w) = &self.word {
            write!(f, "'{w}': ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(h) = &self.help {
            write!(f, " ({h})")?;
        }
        // the include chain, innermost first, as compilers print it
        for o in &self.included_from {
            write!(f, "\n  included from {o}: include")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diag {}

impl From<std::io::Error> for Diag {
    fn from(e: std::io::Error) -> Diag {
        Diag::new(e.to_string())
    }
}

/// The closest candidate by edit distance, if it is close enough to be a plausible typo.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let score = strsim::normalized_damerau_levenshtein(word, c);
        // prefix matches ("reg" for "region") count as close
        let score = if c.starts_with(word) && word.len() >= 2 {
            score.max(0.75)
        } else {
            score
        };
        if best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.filter(|&(_, s)| s >= 0.5).map(|(c, _)| c)
}

/// "did you mean 'x'?" for an unknown word, or None.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean '{c}'?"))
}
