//! Immediate variables `$(formula:%fmt)` and the formats LAMMPS accepts there and in
//! `variable NAME format`.

use crate::printf::c_format;

use super::ExprError;

/// Split the inside of `$( ... )` into formula and format the way LAMMPS (input.cpp
/// substitute()) does: the format starts after the LAST ':' if that ':' is followed by '%'.
pub fn split_immediate(inner: &str) -> (&str, Option<&str>) {
    match inner.rfind(':') {
        Some(k) if inner[k + 1..].starts_with('%') => (&inner[..k], Some(&inner[k + 1..])),
        _ => (inner, None),
    }
}

/// How LAMMPS prints an immediate variable `$(formula)` (format None, default `%.20g`) or
/// `$(formula:%fmt)`.
///
/// LAMMPS only accepts formats in which it finds `%[0-9 ]*\.[0-9]+[efgEFG]` (a precision is
/// required, flags other than space and `0` are not, `%d` is not); anything before or after is
/// printed as text (`$(1:%.3f m)` gives `1.000 m`). The format is cut to 63 bytes and the
/// result to 255 bytes, as LAMMPS's fixed buffers do.
pub fn format_immediate(value: f64, fmt: Option<&str>) -> Result<String, ExprError> {
    let f = match fmt {
        None => "%.20g",
        Some(f) => {
            let mut end = f.len().min(63);
            while !f.is_char_boundary(end) {
                end -= 1;
            }
            &f[..end]
        }
    };
    if !lammps_immediate_format_ok(f) {
        return Err(ExprError::new(
            0,
            f,
            format!(
                "Incorrect conversion in format string '{f}': LAMMPS accepts here only \
                 %[width].precision followed by e, f, g, E, F or G (e.g. %.6g, %12.4f, %.3e); \
                 it rejects %d, a missing precision and flags like '-', '+' or '#'"
            ),
        ));
    }
    let mut s = c_format(f, value)?;
    if s.len() > 255 {
        let mut end = 255;
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        s.truncate(end);
    }
    Ok(s)
}

/// LAMMPS's check on immediate-variable formats: a regex *search* for
/// `%[0-9 ]*\.[0-9]+[efgEFG]` (utils::strmatch is not anchored).
fn lammps_immediate_format_ok(f: &str) -> bool {
    let b = f.as_bytes();
    (0..b.len()).filter(|&k| b[k] == b'%').any(|k| {
        let mut j = k + 1;
        while j < b.len() && (b[j].is_ascii_digit() || b[j] == b' ') {
            j += 1;
        }
        if j >= b.len() || b[j] != b'.' {
            return false;
        }
        j += 1;
        let first = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j > first && j < b.len() && b"efgEFG".contains(&b[j])
    })
}

/// The check LAMMPS applies to the format of `variable NAME format VAR FMT`:
/// the whole string must match `^% ?-?[0-9]*\.?[0-9]*[efgEFG]$`.
pub fn check_format_variable(f: &str) -> Result<(), ExprError> {
    let b = f.as_bytes();
    let mut j = 0;
    let ok = (|| {
        if b.first() != Some(&b'%') {
            return false;
        }
        j = 1;
        if b.get(j) == Some(&b' ') {
            j += 1;
        }
        if b.get(j) == Some(&b'-') {
            j += 1;
        }
        while b.get(j).is_some_and(|c| c.is_ascii_digit()) {
            j += 1;
        }
        if b.get(j) == Some(&b'.') {
            j += 1;
        }
        while b.get(j).is_some_and(|c| c.is_ascii_digit()) {
            j += 1;
        }
        j + 1 == b.len() && b"efgEFG".contains(&b[j])
    })();
    if ok {
        Ok(())
    } else {
        Err(ExprError::new(
            0,
            f,
            format!(
                "Incorrect conversion in format string '{f}': a format variable takes exactly one \
                 %[ ][-][width][.precision] e, f, g, E, F or G conversion and nothing else"
            ),
        ))
    }
}
