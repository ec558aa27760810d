//! Argument access for command handlers: every accessor names what it expected, so that a missing
//! or malformed word becomes an error with the word and the expectation (the dispatcher adds the
//! file, line and command).

use crate::error::{did_you_mean, Diag, Origin, Result};
use crate::input::lexer::Word;

#[derive(Clone, Copy)]
pub struct Args<'a> {
    /// the command name
    pub cmd: &'a str,
    /// the arguments after the command name
    pub w: &'a [Word],
    pub origin: &'a Origin,
}

/// Parse a number the way LAMMPS's `utils::numeric` accepts it: optional sign, digits, optional
/// fraction, optional exponent. Rejects `inf`, `nan`, `1.5x`, which Rust's parser would take or
/// LAMMPS would reject.
pub(crate) fn parse_f64(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    if b.is_empty() {
        return None;
    }
    let ok = b
        .iter()
        .all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok || !b.iter().any(|c| c.is_ascii_digit()) {
        return None;
    }
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// An integer as LAMMPS's `utils::inumeric`/`bnumeric`: digits with an optional sign.
pub(crate) fn parse_i64(s: &str) -> Option<i64> {
    let t = s.strip_prefix(['+', '-']).unwrap_or(s);
    if t.is_empty() || !t.bytes().all(|c| c.is_ascii_digit()) {
        return None;
    }
    s.parse::<i64>().ok()
}

impl<'a> Args<'a> {
    pub fn len(&self) -> usize {
        self.w.len()
    }
    pub fn is_empty(&self) -> bool {
        self.w.is_empty()
    }
    /// Arguments from `k` on.
    pub fn from(&self, k: usize) -> Args<'a> {
        Args {
            w: &self.w[k.min(self.w.len())..],
            ..*self
        }
    }
    /// Words `k..end`.
    pub fn slice(&self, k: usize, end: usize) -> Args<'a> {
        let end = end.min(self.w.len());
        Args {
            w: &self.w[k.min(end)..end],
            ..*self
        }
    }
    pub fn has(&self, i: usize) -> bool {
        i < self.w.len()
    }
    pub fn get(&self, i: usize) -> Option<&'a str> {
        self.w.get(i).map(|w| w.text.as_str())
    }

    /// Word `i`, or an error naming what was expected there. (Arguments taken with [`Args::from`]
    /// do not know the words before them: the message then names no position, the command or
    /// style in front of it says where.)
    pub fn word(&self, i: usize, what: &str) -> Result<&'a str> {
        self.get(i)
            .ok_or_else(|| match self.w.get(i.wrapping_sub(1)).or(self.w.last()) {
                None => Diag::new(format!("missing argument: expected {what}")),
                Some(after) => Diag::new(format!(
                    "missing argument after '{}': expected {what}",
                    after.text
                )),
            })
    }

    pub fn f64(&self, i: usize, what: &str) -> Result<f64> {
        let s = self.word(i, what)?;
        parse_f64(s).ok_or_else(|| Diag::new(format!("expected {what} (a number)")).word(s))
    }

    /// A number or `NULL` (None).
    pub(crate) fn f64_or_null(&self, i: usize, what: &str) -> Result<Option<f64>> {
        let s = self.word(i, what)?;
        if s == "NULL" {
            return Ok(None);
        }
        parse_f64(s)
            .map(Some)
            .ok_or_else(|| Diag::new(format!("expected {what} (a number or NULL)")).word(s))
    }

    pub(crate) fn positive(&self, i: usize, what: &str) -> Result<f64> {
        let v = self.f64(i, what)?;
        if v <= 0.0 {
            return Err(Diag::new(format!("expected {what} > 0")).word(self.w[i].text.clone()));
        }
        Ok(v)
    }

    pub(crate) fn non_negative(&self, i: usize, what: &str) -> Result<f64> {
        let v = self.f64(i, what)?;
        if v < 0.0 {
            return Err(Diag::new(format!("expected {what} >= 0")).word(self.w[i].text.clone()));
        }
        Ok(v)
    }

    pub fn int(&self, i: usize, what: &str) -> Result<i64> {
        let s = self.word(i, what)?;
        parse_i64(s).ok_or_else(|| Diag::new(format!("expected {what} (an integer)")).word(s))
    }

    pub(crate) fn int_min(&self, i: usize, min: i64, what: &str) -> Result<i64> {
        let v = self.int(i, what)?;
        if v < min {
            return Err(Diag::new(format!("expected {what} >= {min}")).word(self.w[i].text.clone()));
        }
        Ok(v)
    }

    /// An integer in `lo..=hi`.
    pub(crate) fn int_range(&self, i: usize, lo: i64, hi: i64, what: &str) -> Result<i64> {
        let v = self.int(i, what)?;
        if v < lo || v > hi {
            return Err(
                Diag::new(format!("expected {what} from {lo} to {hi}")).word(self.word(i, what)?)
            );
        }
        Ok(v)
    }

    /// `yes`/`no`
    pub(crate) fn yes_no(&self, i: usize, what: &str) -> Result<bool> {
        match self.word(i, what)? {
            "yes" => Ok(true),
            "no" => Ok(false),
            s => Err(Diag::new(format!("expected yes or no for {what}")).word(s)),
        }
    }

    /// Word `i` must be one of `choices`.
    pub(crate) fn choice(&self, i: usize, what: &str, choices: &[&'a str]) -> Result<&'a str> {
        let s = self.word(i, what)?;
        if choices.contains(&s) {
            return Ok(s);
        }
        let mut d = Diag::new(format!("expected {what}: one of {}", choices.join(", "))).word(s);
        if let Some(h) = did_you_mean(s, choices.iter().copied()) {
            d = d.help(h);
        }
        Err(d)
    }

    /// An error for an unknown keyword at `i`, suggesting the closest of `valid`.
    pub(crate) fn unknown_keyword(&self, i: usize, valid: &[&str]) -> Diag {
        let s = self.get(i).unwrap_or("");
        let mut d = Diag::new(format!(
            "unknown keyword: expected one of {}",
            valid.join(", ")
        ))
        .word(s);
        if let Some(h) = did_you_mean(s, valid.iter().copied()) {
            d = d.help(h);
        }
        d
    }

    /// Error unless exactly `n` arguments (or in `lo..=hi`).
    pub fn count(&self, lo: usize, hi: usize, usage: &str) -> Result<()> {
        if self.len() < lo {
            return Err(Diag::new(format!(
                "too few arguments ({}): usage: {} {usage}",
                self.len(),
                self.cmd
            )));
        }
        if self.len() > hi {
            return Err(Diag::new(format!(
                "too many arguments ({}): usage: {} {usage}",
                self.len(),
                self.cmd
            ))
            .word(self.w[hi].text.clone()));
        }
        Ok(())
    }

    /// The words joined back (for messages and echo).
    pub(crate) fn joined(&self) -> String {
        self.w
            .iter()
            .map(|w| w.text.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_as_lammps_accepts_them() {
        assert_eq!(parse_f64("1e-3"), Some(1e-3));
        assert_eq!(parse_f64(".5"), Some(0.5));
        assert_eq!(parse_f64("2."), Some(2.0));
        assert_eq!(parse_f64("inf"), None);
        assert_eq!(parse_f64("nan"), None);
        assert_eq!(parse_f64("1.5x"), None);
        assert_eq!(parse_f64("-"), None);
        assert_eq!(parse_i64("300719"), Some(300719));
        assert_eq!(parse_i64("3.0"), None);
    }
}
