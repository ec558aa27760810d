//! The LAMMPS input language, lexical level (doc/src/Commands_parse.rst, rules 1-6).
//!
//! A deck is first cut into *logical lines* (rule 1: a trailing `&` joins the next line; rule 6: an
//! odd number of `"""` keeps reading, line breaks kept). At execution time each logical line has its
//! comment stripped (rule 2), its `$` references substituted (rule 3) and is then split into words
//! (rules 4-6), quotes removed. Substitution happens when the command is *executed*, not when the
//! file is read, because variables change as the deck runs (as in LAMMPS's `Input::parse`).

use crate::error::{Diag, Origin, Result};
pub use crate::input::text::Bad;
use nom::branch::alt;
use nom::bytes::complete::{tag, take_till1, take_until, take_while};
use nom::character::complete::{anychar, char};
use nom::combinator::recognize;
use nom::sequence::delimited;
use nom::{IResult, Parser};
use std::sync::Arc;

/// One command as read from the file: its text still raw (comments, `$`, quotes all present).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct LogicalLine {
    pub origin: Origin,
    pub text: String,
    /// a comment ended with `&`, so (as in LAMMPS) the next line became part of the comment
    pub swallowed_line: Option<usize>,
    /// the bytes of the file that are not text, at their offsets in `text`: allowed in the
    /// comment, an error anywhere else ([`check_bytes`], src/input/text.rs)
    pub bad: Vec<Bad>,
}

/// Cut a deck into logical lines.
pub(crate) fn logical_lines(file: &Arc<str>, src: &str) -> Result<Vec<LogicalLine>> {
    logical_lines_marked(file, src, &[])
}

/// Cut a decoded deck into logical lines, each with the bytes of `bad` that fall in it
/// ([`crate::input::text::decode`]).
pub(crate) fn logical_lines_marked(
    file: &Arc<str>,
    src: &str,
    bad: &[Bad],
) -> Result<Vec<LogicalLine>> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut cur_bad = Vec::new();
    let mut bad = bad.iter().peekable();
    let mut start_line = 0usize;
    let mut open = false; // are we inside a continued command?
    let mut swallowed = None;
    let mut offset = 0usize; // of this physical line in `src`
    for (i, raw) in src.split_inclusive('\n').enumerate() {
        let line_start = offset;
        offset += raw.len();
        let raw = raw.strip_suffix('\n').unwrap_or(raw);
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        if !open {
            start_line = i + 1;
            cur.clear();
            cur_bad.clear();
        }
        if open && triple_quotes_open(&cur) {
            // inside a triple-quoted argument, line breaks are kept (rule 6)
            cur.push('\n');
        }
        while let Some(b) = bad.next_if(|b| b.at < offset) {
            if b.at - line_start < line.len() {
                cur_bad.push(Bad {
                    at: cur.len() + b.at - line_start,
                    ..*b
                });
            }
        }
        cur.push_str(line);
        if triple_quotes_open(&cur) {
            open = true;
            continue;
        }
        // rule 1: the last printable character is '&': the next line replaces it, with no
        // separator. LAMMPS checks this before removing comments, so a comment ending in '&'
        // swallows the next line; sable does the same and says so.
        let trimmed = cur.trim_end();
        if trimmed.ends_with('&') {
            if ampersand_in_comment(trimmed) && swallowed.is_none() {
                swallowed = Some(i + 2);
            }
            let n = trimmed.len() - 1;
            cur.truncate(n);
            open = true;
            continue;
        }
        open = false;
        out.push(LogicalLine {
            origin: Origin {
                file: file.clone(),
                line: start_line,
            },
            text: std::mem::take(&mut cur),
            swallowed_line: swallowed.take(),
            bad: std::mem::take(&mut cur_bad),
        });
    }
    if open {
        let origin = Origin {
            file: file.clone(),
            line: start_line,
        };
        let msg = if triple_quotes_open(&cur) {
            "unterminated triple quote (\"\"\") at end of file"
        } else {
            "the last line ends with '&' but the file ends there"
        };
        return Err(Diag {
            origin: Some(origin),
            ..Diag::new(msg)
        });
    }
    Ok(out)
}

fn triple_quotes_open(s: &str) -> bool {
    s.matches("\"\"\"").count() % 2 == 1
}

/// A trailing '&' after a '#' outside quotes is part of a comment.
fn ampersand_in_comment(s: &str) -> bool {
    strip_comment(s).len() < s.len()
}

/// Quote state while scanning a line.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Quote {
    None,
    Single,
    Double,
    Triple,
}

/// Walk `s` calling `f(byte_index, quote_state_before)` for each char; `f` returns false to stop.
fn scan_quotes(s: &str, mut f: impl FnMut(usize, Quote) -> bool) {
    let b = s.as_bytes();
    let mut q = Quote::None;
    let mut i = 0;
    while i < b.len() {
        if !f(i, q) {
            return;
        }
        match q {
            Quote::None => {
                if b[i..].starts_with(b"\"\"\"") {
                    q = Quote::Triple;
                    i += 3;
                    continue;
                } else if b[i] == b'"' {
                    q = Quote::Double;
                } else if b[i] == b'\'' {
                    q = Quote::Single;
                }
            }
            Quote::Triple => {
                if b[i..].starts_with(b"\"\"\"") {
                    q = Quote::None;
                    i += 3;
                    continue;
                }
            }
            Quote::Double => {
                if b[i] == b'"' {
                    q = Quote::None;
                }
            }
            Quote::Single => {
                if b[i] == b'\'' {
                    q = Quote::None;
                }
            }
        }
        i += 1;
    }
}

/// Rule 2: everything from the first `#` outside quotes is a comment.
pub(crate) fn strip_comment(s: &str) -> &str {
    let mut cut = s.len();
    scan_quotes(s, |i, q| {
        if q == Quote::None && s.as_bytes()[i] == b'#' {
            cut = i;
            false
        } else {
            true
        }
    });
    &s[..cut]
}

/// A byte that is not text in the part of `l` that is executed (`code`, its text without the
/// comment) is an error naming its line (which may be a continuation line of the command), its
/// column and the word it is in.
pub(crate) fn check_bytes(l: &LogicalLine, code: &str) -> Result<()> {
    let Some(b) = l.bad.iter().find(|b| b.at < code.len()) else {
        return Ok(());
    };
    let word_start = code[..b.at].rfind(char::is_whitespace).map_or(0, |k| {
        k + code[k..].chars().next().map_or(1, char::len_utf8)
    });
    let word_end = code[b.at..]
        .find(char::is_whitespace)
        .map_or(code.len(), |k| b.at + k);
    // the byte's own line (a continuation line of the command, maybe), and its column
    Err(Diag {
        origin: Some(Origin {
            line: b.line,
            ..l.origin.clone()
        }),
        ..crate::input::text::bad_byte_error(b)
            .word(code[word_start..word_end].trim_matches(['"', '\'']))
    })
}

/// A `$` reference found in a line (rule 3).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum DollarRef<'a> {
    /// `$x` or `${name}`
    Var(&'a str),
    /// `$(expr)` or `$(expr:%fmt)`
    Immediate {
        expr: &'a str,
        format: Option<&'a str>,
    },
}

/// Parse the text right after a `$`: `{name}`, `(expr[:fmt])` with balanced parentheses, or one
/// character. Returns the reference and the number of bytes consumed after the `$`.
fn dollar_ref(input: &str) -> IResult<&str, DollarRef<'_>> {
    if input.starts_with('(') {
        return immediate(input);
    }
    let braced = delimited(char('{'), take_until("}"), char('}')).map(DollarRef::Var);
    let single = recognize(anychar).map(DollarRef::Var);
    alt((braced, immediate, single)).parse(input)
}

/// `(expr)` with nested parentheses; a `:%fmt` suffix at depth 0 is the output format.
fn immediate(input: &str) -> IResult<&str, DollarRef<'_>> {
    let (rest, _) = char('(').parse(input)?;
    let mut depth = 1usize;
    for (i, c) in rest.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    let inner = &rest[..i];
                    let (expr, format) = match inner.rfind(":%") {
                        Some(k) => (&inner[..k], Some(&inner[k + 1..])),
                        None => (inner, None),
                    };
                    return Ok((&rest[i + 1..], DollarRef::Immediate { expr, format }));
                }
            }
            _ => {}
        }
    }
    Err(nom::Err::Error(nom::error::Error::new(
        input,
        nom::error::ErrorKind::Char,
    )))
}

/// Rule 3: replace every `$` reference outside quotes by what `resolve` returns for it.
/// The replaced text is not scanned again (LAMMPS forbids nested `$`).
pub(crate) fn substitute(
    s: &str,
    mut resolve: impl FnMut(&DollarRef<'_>) -> Result<String>,
) -> Result<String> {
    let mut positions = Vec::new();
    scan_quotes(s, |i, q| {
        if q == Quote::None && s.as_bytes()[i] == b'$' {
            positions.push(i);
        }
        true
    });
    if positions.is_empty() {
        return Ok(s.to_string());
    }
    let mut out = String::with_capacity(s.len() + 16);
    let mut last = 0;
    for p in positions {
        if p < last {
            continue; // inside a reference already consumed, e.g. $(a$b)
        }
        out.push_str(&s[last..p]);
        let after = &s[p + 1..];
        if after.is_empty() {
            return Err(Diag::new("a '$' at the end of the line has no variable name").word("$"));
        }
        if after.starts_with('{') && !after.contains('}') {
            return Err(Diag::new("this '${' is never closed: expected ${name}").word(&s[p..]));
        }
        match dollar_ref(after) {
            Ok((rest, r)) => {
                // name the reference as written (`${name}`, not `$name`)
                let written = &s[p..s.len() - rest.len()];
                let value = resolve(&r).map_err(|mut d| {
                    if matches!(r, DollarRef::Var(_))
                        && d.word.as_deref().is_some_and(|w| w.starts_with('$'))
                    {
                        d.word = Some(written.to_string());
                    }
                    d
                })?;
                out.push_str(&value);
                last = s.len() - rest.len();
            }
            Err(_) => {
                return Err(
                    Diag::new("unbalanced parentheses in immediate variable $(...)").word(&s[p..]),
                )
            }
        }
    }
    out.push_str(&s[last..]);
    Ok(out)
}

/// One argument after quote removal. `quoted` says it was written inside quotes (a quoted `NULL`
/// or a quoted number is still a word, but some commands care).
#[derive(Clone, Debug, PartialEq)]
pub struct Word {
    pub text: String,
    pub quoted: bool,
}

fn word_quoted(input: &str) -> IResult<&str, &str> {
    alt((
        delimited(tag("\"\"\""), take_until("\"\"\""), tag("\"\"\"")),
        delimited(char('"'), take_while(|c| c != '"'), char('"')),
        delimited(char('\''), take_while(|c| c != '\''), char('\'')),
    ))
    .parse(input)
}

fn word_bare(input: &str) -> IResult<&str, &str> {
    take_till1(|c: char| c.is_whitespace()).parse(input)
}

/// Rules 4-6: split a (comment-stripped, substituted) line into words.
pub(crate) fn split_words(s: &str) -> Result<Vec<Word>> {
    let mut words = Vec::new();
    let mut rest = s.trim_start();
    while !rest.is_empty() {
        let starts_quote = rest.starts_with('"') || rest.starts_with('\'');
        if starts_quote {
            match word_quoted(rest) {
                Ok((r, w)) => {
                    if let Some(c) = r.chars().next().filter(|c| !c.is_whitespace()) {
                        // the quoted word and the character after it (which may be multi-byte)
                        return Err(Diag::new(
                            "a closing quote must be followed by a space or the end of the line",
                        )
                        .word(&rest[..rest.len() - r.len() + c.len_utf8()]));
                    }
                    words.push(Word {
                        text: w.to_string(),
                        quoted: true,
                    });
                    rest = r;
                }
                Err(_) => {
                    return Err(Diag::new("this quote is never closed on the line").word(rest))
                }
            }
        } else {
            let (r, w) = word_bare(rest).expect("non-empty, non-space input has a bare word");
            words.push(Word {
                text: w.to_string(),
                quoted: false,
            });
            rest = r;
        }
        rest = rest.trim_start();
    }
    Ok(words)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(s: &str) -> Vec<(usize, String)> {
        logical_lines(&Arc::from("t"), s)
            .unwrap()
            .into_iter()
            .map(|l| (l.origin.line, l.text))
            .collect()
    }

    #[test]
    fn continuation_joins_lines_and_keeps_first_line_number() {
        let l = lines("a 1\nfix z all wall/gran 1 &\n   zplane 0 1\nb");
        assert_eq!(l.len(), 3);
        assert_eq!(l[1].0, 2);
        assert_eq!(split_words(&l[1].1).unwrap().len(), 8);
        assert_eq!(l[2].0, 4);
    }

    #[test]
    fn ampersand_at_end_of_comment_swallows_next_line_as_lammps() {
        let l = logical_lines(&Arc::from("t"), "a 1 # comment &\nb 2\nc 3").unwrap();
        assert_eq!(l.len(), 2);
        assert_eq!(strip_comment(&l[0].text).trim(), "a 1");
        assert_eq!(l[0].swallowed_line, Some(2));
        // no separator is inserted
        let l = lines("print ab&\ncd");
        assert_eq!(l[0].1, "print abcd");
    }

    #[test]
    fn triple_quotes_span_lines_with_breaks() {
        let l = lines("print \"\"\"\nline one\nline two\n\"\"\"\nnext");
        assert_eq!(l.len(), 2);
        let w = split_words(&l[0].1).unwrap();
        assert_eq!(w[1].text, "\nline one\nline two\n");
    }

    #[test]
    fn comments_respect_quotes() {
        assert_eq!(strip_comment("print 'a # b' # c"), "print 'a # b' ");
        assert_eq!(strip_comment("run 10#x"), "run 10");
    }

    #[test]
    fn substitution_forms() {
        let r = substitute("a $x ${long} $(1+2:%.3f) '$y'", |r| {
            Ok(match r {
                DollarRef::Var(n) => format!("<{n}>"),
                DollarRef::Immediate { expr, format } => format!("[{expr}|{format:?}]"),
            })
        })
        .unwrap();
        assert_eq!(r, "a <x> <long> [1+2|Some(\"%.3f\")] '$y'");
        let r = substitute("$xx", |r| match r {
            DollarRef::Var(n) => Ok(format!("<{n}>")),
            _ => unreachable!(),
        });
        assert_eq!(r.unwrap(), "<x>x");
    }

    #[test]
    fn unbalanced_immediate_is_an_error() {
        assert!(substitute("a $(1+(2)", |_| Ok(String::new())).is_err());
    }

    #[test]
    fn words_and_quotes() {
        let w = split_words("print \"a b\" 'c' d").unwrap();
        assert_eq!(
            w.iter().map(|w| w.text.as_str()).collect::<Vec<_>>(),
            ["print", "a b", "c", "d"]
        );
        assert!(w[1].quoted && !w[3].quoted);
        assert!(split_words("print \"a b").is_err());
        assert!(split_words("print \"a\"b").is_err());
        // a multi-byte character right after the closing quote (a panic before)
        let e = split_words("print \"a\"\u{e9}t\u{e9}").unwrap_err();
        assert_eq!(e.word.as_deref(), Some("\"a\"\u{e9}"));
    }
}
