//! Reading the text files of a deck (the deck itself, `include`, `jump FILE`, standard input,
//! file and atomfile variables, data files) as bytes, as LAMMPS does (`fgets`, no decoding).
//!
//! LAMMPS has no encoding: it strips a comment (`#` outside quotes) before it looks at the bytes,
//! so a Latin-1 accent in a comment is never seen; then (22 Jul 2025, `Input::parse`,
//! `utils::utf8_subst`) it replaces the non-ASCII UTF-8 characters it knows a lookalike for and
//! drops or garbles the other non-ASCII bytes, with one warning ("Detected non-ASCII characters
//! in input"), so `units l\xe9j` runs as `units lj`. sable keeps the first rule and refuses the
//! second: a byte that is not text
//! (part of no UTF-8 character, or a control character) is allowed in a comment and is an error
//! naming its file, line and column anywhere else, where it would change what a word means.
//! A file with a NUL byte is not a text file at all (a restart or gzip file, a UTF-16 text):
//! it is refused whole, naming the first line that holds a byte that is not text.
//!
//! The decoded text shows a non-UTF-8 byte as the Windows-1252 character it stands for (a
//! superset of Latin-1, the encodings of French text written before UTF-8), so that the echo
//! of a comment in the log reads as its author wrote it; where the bytes were is kept aside.

use crate::error::{Diag, Result};

/// A byte that is not text, at byte offset `at` of the decoded text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bad {
    pub at: usize,
    pub byte: u8,
    /// its line in the file and its column (in characters), from 1
    pub line: usize,
    pub column: usize,
}

/// A file's text, with the places of the bytes that are not text.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Text {
    pub text: String,
    pub bad: Vec<Bad>,
}

/// Windows-1252 at 0x80..0x9F (the WHATWG table); None where it is undefined. 0xA0..0xFF are
/// Latin-1, which is Unicode's first 256 code points.
const CP1252_80: [Option<char>; 32] = [
    Some('\u{20AC}'),
    None,
    Some('\u{201A}'),
    Some('\u{0192}'),
    Some('\u{201E}'),
    Some('\u{2026}'),
    Some('\u{2020}'),
    Some('\u{2021}'),
    Some('\u{02C6}'),
    Some('\u{2030}'),
    Some('\u{0160}'),
    Some('\u{2039}'),
    Some('\u{0152}'),
    None,
    Some('\u{017D}'),
    None,
    None,
    Some('\u{2018}'),
    Some('\u{2019}'),
    Some('\u{201C}'),
    Some('\u{201D}'),
    Some('\u{2022}'),
    Some('\u{2013}'),
    Some('\u{2014}'),
    Some('\u{02DC}'),
    Some('\u{2122}'),
    Some('\u{0161}'),
    Some('\u{203A}'),
    Some('\u{0153}'),
    None,
    Some('\u{017E}'),
    Some('\u{0178}'),
];

/// The character a non-UTF-8 byte stands for in Windows-1252 / Latin-1.
fn cp1252(b: u8) -> Option<char> {
    match b {
        0x80..=0x9F => CP1252_80[(b - 0x80) as usize],
        0xA0..=0xFF => Some(b as char),
        _ => None,
    }
}

/// A control character that has no place in a word (whitespace ones are word separators).
fn is_control(b: u8) -> bool {
    matches!(b, 0x00..=0x08 | 0x0E..=0x1F | 0x7F)
}

/// Decode a file's bytes. `name` names the file in the error for a binary file.
pub fn decode(name: &str, bytes: &[u8]) -> Result<Text> {
    // a UTF-8 byte order mark (Windows editors write one) is not part of the first command
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut text = String::with_capacity(bytes.len());
    let mut bad = Vec::new();
    let mut line = 1usize;
    let mut column = 1usize; // of the next character, on `line`
    for chunk in bytes.utf8_chunks() {
        for c in chunk.valid().chars() {
            if c == '\0' {
                return Err(not_text(name, bytes, &bad, line));
            }
            if c.is_ascii() && is_control(c as u8) {
                bad.push(Bad {
                    at: text.len(),
                    byte: c as u8,
                    line,
                    column,
                });
            }
            text.push(c);
            column += 1;
            if c == '\n' {
                line += 1;
                column = 1;
            }
        }
        for &b in chunk.invalid() {
            bad.push(Bad {
                at: text.len(),
                byte: b,
                line,
                column,
            });
            text.push(cp1252(b).unwrap_or(char::REPLACEMENT_CHARACTER));
            column += 1;
        }
        // mostly not text: 1000 bytes that are not text, more than a quarter of the text
        // decoded so far (its UTF-8 length, in which a replaced byte counts two or three), is
        // a binary file; a French text has a few accents in a hundred characters
        if bad.len() >= 1000 && 4 * bad.len() > text.len() {
            return Err(not_text(name, bytes, &bad, 0));
        }
    }
    Ok(Text { text, bad })
}

/// The error for a file with a NUL byte (first met on line `nul_line`), or mostly not text
/// (`nul_line` 0): it names the first line holding a byte that is not text.
fn not_text(name: &str, bytes: &[u8], bad: &[Bad], nul_line: usize) -> Diag {
    let count = bytes.iter().filter(|&&b| b == 0).count();
    let utf16 = bytes.starts_with(b"\xFF\xFE") || bytes.starts_with(b"\xFE\xFF");
    let what = if nul_line > 0 {
        format!(
            "it holds {count} NUL byte{} (the first on line {nul_line})",
            if count == 1 { "" } else { "s" }
        )
    } else {
        format!("{} of its first bytes are not text", bad.len())
    };
    Diag::new(format!(
        "{name}:{}: this is not a text file: {what}{}",
        bad.first().map_or(nul_line, |b| b.line),
        if utf16 {
            "; it looks like UTF-16 text: save it as UTF-8"
        } else {
            "; is it a restart, dump.gz or other binary file?"
        }
    ))
}

/// Read and decode a file; `cannot` starts the error when it cannot be read ("cannot read the
/// input file").
pub fn read(path: &str, cannot: &str) -> Result<Text> {
    // what `sable check` would have written, if the deck wrote it
    // (crates/sable-core/src/scratch.rs)
    if let Some(b) = crate::scratch::read(path) {
        return decode(path, &b);
    }
    let bytes = std::fs::read(path).map_err(|e| Diag::new(format!("{cannot}: {e}")).word(path))?;
    decode(path, &bytes)
}

/// The error for a byte that is not text, outside a comment: its column and what to do (the
/// caller names the file and line).
pub(crate) fn bad_byte_error(b: &Bad) -> Diag {
    let what = if is_control(b.byte) {
        format!("control character 0x{:02X}", b.byte)
    } else {
        match cp1252(b.byte) {
            Some(c) => format!(
                "byte 0x{:02X} is not UTF-8 text (it is '{c}' in Latin-1/Windows-1252)",
                b.byte
            ),
            None => format!("byte 0x{:02X} is not UTF-8 text", b.byte),
        }
    };
    Diag::new(format!(
        "column {}: {what}; outside comments the file must be UTF-8 (as in LAMMPS, a comment may hold any byte)",
        b.column
    ))
    .help("convert the file with 'iconv -f latin1 -t utf-8 FILE > NEW', or remove the character")
}

/// The lines of a file whose comments run from `#` to the end of the line (data files, file and
/// atomfile variables): each line as text, or the error for a byte that is not text before its
/// `#`. The first `skip` lines (a data file's title) may hold anything but NUL.
pub(crate) fn commented_lines(name: &str, t: &Text, skip: usize) -> Result<Vec<String>> {
    let mut out = Vec::new();
    let mut bad = t.bad.iter().peekable();
    let mut start = 0usize;
    for (i, raw) in t.text.split_inclusive('\n').enumerate() {
        let end = start + raw.len();
        let l = raw.strip_suffix('\n').unwrap_or(raw);
        let l = l.strip_suffix('\r').unwrap_or(l);
        let cut = l.find('#').unwrap_or(l.len());
        while let Some(b) = bad.next_if(|b| b.at < end) {
            if i >= skip && b.at - start < cut {
                let d = bad_byte_error(b);
                return Err(Diag {
                    message: format!("{name}:{}: {}", b.line, d.message),
                    ..d
                });
            }
        }
        out.push(l.to_string());
        start = end;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin1_bytes_are_decoded_and_located() {
        let t = decode("f", b"# caf\xe9\nunits lj\nprint \xe9t\xe9\n").unwrap();
        assert_eq!(t.text, "# caf\u{e9}\nunits lj\nprint \u{e9}t\u{e9}\n");
        let at: Vec<_> = t
            .bad
            .iter()
            .map(|b| (b.at, b.byte, b.line, b.column))
            .collect();
        assert_eq!(at, [(5, 0xE9, 1, 6), (23, 0xE9, 3, 7), (26, 0xE9, 3, 9)]);
        // valid UTF-8 is kept as it is, with nothing to report
        let t = decode("f", "print \"\u{e9}t\u{e9} \u{153}\"\n".as_bytes()).unwrap();
        assert!(t.bad.is_empty());
        // Windows-1252's oe ligature, and a byte order mark
        let t = decode("f", b"\xEF\xBB\xBFc\x9cur\n").unwrap();
        assert_eq!(t.text, "c\u{153}ur\n");
    }

    #[test]
    fn a_file_with_nul_bytes_is_refused_at_its_first_bad_line() {
        let e = decode("x.bin", b"text\nmore\n\x7fELF\x02\x00\x00\n").unwrap_err();
        assert!(e
            .message
            .starts_with("x.bin:3: this is not a text file: it holds 2 NUL bytes"));
        let e = decode("u16", b"\xFF\xFEu\x00n\x00").unwrap_err();
        assert!(e.message.contains("UTF-16"), "{}", e.message);
        // no NUL, but mostly bytes that are not text
        let mut junk = b"a title\n".to_vec();
        junk.extend((0..8000u32).map(|k| 0x80 + (k % 100) as u8));
        let e = decode("junk", &junk).unwrap_err();
        assert_eq!(
            e.message,
            "junk:2: this is not a text file: 1000 of its first bytes are not text; is it a restart, dump.gz or other binary file?"
        );
        // a long Latin-1 text is text
        let fr =
            b"une ligne \xe9crite en fran\xe7ais, avec ses accents \xe0 et l\xe0\n".repeat(200);
        assert_eq!(decode("fr", &fr).unwrap().bad.len(), 800);
    }

    #[test]
    fn commented_lines_allow_anything_in_comments_and_the_title() {
        let t = decode("d", b"titre \xe9\x01\n 2 atoms # d\xe9j\xe0\n").unwrap();
        let l = commented_lines("d", &t, 1).unwrap();
        assert_eq!(l[1], " 2 atoms # d\u{e9}j\u{e0}");
        let t = decode("d", b"titre\n 2 at\xf4ms\n").unwrap();
        let e = commented_lines("d", &t, 1).unwrap_err();
        assert!(
            e.message.starts_with("d:2: column 6: byte 0xF4"),
            "{}",
            e.message
        );
    }
}
