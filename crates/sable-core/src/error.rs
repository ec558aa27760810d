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
    /// the deck file, as messages name it
    pub file: Arc<str>,
    /// the line number, from 1
    pub line: usize,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// An error as sable reports it. `Display` writes
/// `ERROR: file:line: command: at step N: 'word': message (help)`, each part only if known, then
/// one `included from` line per `include`.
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

/// sable's `Result`: the error is a [`Diag`].
pub type Result<T, E = Diag> = std::result::Result<T, E>;

impl Diag {
    /// An error with its message only, every other field empty.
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
    /// With the offending word.
    pub fn word(mut self, w: impl Into<String>) -> Diag {
        self.word = Some(w.into());
        self
    }
    /// With a suggestion.
    pub fn help(mut self, h: impl Into<String>) -> Diag {
        self.help = Some(h.into());
        self
    }
    /// With the timestep of a run-time error.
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

/// A run of non-space characters longer than this is cut in an error (a 1 MB word, a formula
/// of a million characters): the message stays readable and its line short.
pub const LONG_WORD: usize = 100;
/// How much of a cut word is kept.
pub const CUT_TO: usize = 60;
/// The longest path Linux takes (PATH_MAX): a path, or a file with its line
/// (`/runs/.../dump_vib_6300.gz:11:`), up to this long is no pasted line but where the error
/// is, and is never cut.
pub const PATH_MAX: usize = 4096;

/// Whether a word of an error is a path or a `file:line:` location (quotes and punctuation
/// around it aside), short enough to be one.
fn is_location(t: &str) -> bool {
    if t.len() > PATH_MAX {
        return false;
    }
    let core = t.trim_matches(['\'', '"', '(', ')', ',', ';', '.']);
    let numbered = core
        .trim_end_matches(':')
        .rsplit_once(':')
        .is_some_and(|(_, n)| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
    core.contains('/') || numbered
}

/// `s` with every run of non-space characters longer than [`LONG_WORD`] cut to its first
/// [`CUT_TO`] characters, followed by `...` and its length; paths and `file:line:` locations
/// (`is_location`) are left whole, so that an error still says where it is.
pub fn cut_long_words(s: &str) -> std::borrow::Cow<'_, str> {
    let long = |t: &str| t.len() > LONG_WORD && t.chars().count() > LONG_WORD && !is_location(t);
    if !s.split(char::is_whitespace).any(long) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::new();
    for seg in s.split_inclusive(char::is_whitespace) {
        let t = seg.trim_end_matches(|c: char| c.is_whitespace());
        if long(t) {
            // a closing quote and colon after the word stay
            let tail = t.len() - t.trim_end_matches(['\'', '"', ':', ',', ')']).len();
            let tail = &t[t.len() - tail.min(3)..];
            out.extend(t.chars().take(CUT_TO));
            out.push_str(&format!("... ({} characters){tail}", t.chars().count()));
            out.push_str(&seg[t.len()..]);
        } else {
            out.push_str(seg);
        }
    }
    std::borrow::Cow::Owned(out)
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
            write!(f, "'{}': ", cut_long_words(w))?;
        }
        write!(f, "{}", cut_long_words(&self.message))?;
        if let Some(h) = &self.help {
            write!(f, " ({})", cut_long_words(h))?;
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
    // the edit distance costs len(word) x len(candidate): a huge word (a 1 MB line) is no typo
    const MAX: usize = 64;
    if word.len() > MAX {
        return None;
    }
    let mut best: Option<(&str, f64)> = None;
    for c in candidates.into_iter().filter(|c| c.len() <= MAX) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_words_are_cut_in_errors() {
        let w = "x".repeat(1_000_000);
        let d = Diag::new(format!("in formula '{w}': no such name")).word(w.clone());
        let s = d.to_string();
        let cut = format!("{}... (1000000 characters)", "x".repeat(CUT_TO));
        // the quoted formula is one run: its quote and 59 characters are kept
        let f = format!("'{}... (1000003 characters)':", "x".repeat(CUT_TO - 1));
        assert_eq!(s, format!("ERROR: '{cut}': in formula {f} no such name"));
        // short words and paths are left alone
        let d = Diag::new("cannot read it").word("/a/path/of/some/length/in.deck");
        assert_eq!(
            d.to_string(),
            "ERROR: '/a/path/of/some/length/in.deck': cannot read it"
        );
        assert!(closest(&w, ["xxx"]).is_none());
    }

    /// A long path and its line are never cut, in the message or as the word: an analysis error
    /// puts `{path}:{line}:` in its message, and a 130-character path lost its file and line.
    #[test]
    fn paths_and_their_lines_stay_whole_in_errors() {
        let path = format!(
            "/work/{}/dump/dump_vib_6300.gz",
            "runs-of-the-report".repeat(6)
        );
        assert!(path.len() > LONG_WORD);
        let d = Diag::new(format!("{path}:11: expected a number, not 'two'"));
        assert_eq!(
            d.to_string(),
            format!("ERROR: {path}:11: expected a number, not 'two'")
        );
        let d = Diag::new(format!("cannot read {path}: no such file")).help(path.clone());
        assert!(d.to_string().contains(&format!("{path}:")), "{d}");
        assert!(d.to_string().ends_with(&format!("({path})")), "{d}");
        let d = Diag::new("cannot read it").word(path.clone());
        assert_eq!(d.to_string(), format!("ERROR: '{path}': cannot read it"));
        // a path-like word of a megabyte (a formula full of '/') is still cut
        let huge = "a/".repeat(500_000);
        let d = Diag::new(format!("in formula '{huge}': bad"));
        assert!(d.to_string().len() < 200, "{} bytes", d.to_string().len());
        // so is a long word that is no path, unquoted in a message
        let d = Diag::new(format!("unknown style {}", "y".repeat(300)));
        assert!(d.to_string().contains("(300 characters)"), "{d}");
    }
}
