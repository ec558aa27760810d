//! Reading LAMMPS `dump custom` files (text or gzip, one or many snapshots), for comparisons and
//! analysis. Atoms are keyed by id so that dumps in any row order compare.

use crate::error::{Diag, Result};
use std::collections::BTreeMap;
use std::io::Read;

/// One snapshot of a `dump custom` file, as [`read_custom`] reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// the `ITEM: TIMESTEP` value
    pub step: i64,
    /// the words after `ITEM: BOX BOUNDS` (`pp pp fm`)
    pub boundary: String,
    /// the first number of each box bounds line (of a triclinic box: the bounding box)
    pub lo: [f64; 3],
    /// the second number of each box bounds line
    pub hi: [f64; 3],
    /// the column names of `ITEM: ATOMS`
    pub columns: Vec<String>,
    /// rows as read, in file order
    pub rows: Vec<Vec<f64>>,
}

impl Frame {
    /// The index in each row of the column `name`, if the dump has it.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
    /// rows by atom id (needs an `id` column)
    pub fn by_id(&self) -> Result<BTreeMap<i64, &Vec<f64>>> {
        let k = self
            .col("id")
            .ok_or_else(|| Diag::new("the dump has no id column"))?;
        Ok(self.rows.iter().map(|r| (r[k] as i64, r)).collect())
    }
}

/// Read the whole text of a file, gunzipping gzip (recognised by its first bytes, whatever the
/// name: `x.gz.part`, `x.gz.1234.interrupted`; also multi-member gzip).
pub fn read_text(path: &str) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Diag::new(format!("cannot read {path}: {e}")))?;
    if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut s = String::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_string(&mut s)
            .map_err(|e| Diag::new(format!("cannot gunzip {path}: {e}")))?;
        Ok(s)
    } else {
        String::from_utf8(bytes).map_err(|_| Diag::new(format!("{path} is not text")))
    }
}

/// All snapshots of a `dump custom` file.
pub fn read_custom(path: &str) -> Result<Vec<Frame>> {
    let text = read_text(path)?;
    let lines: Vec<&str> = text.lines().collect();
    let bad = |i: usize, m: &str| Diag::new(format!("{path}:{}: {m}", i + 1));
    let mut frames = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim().is_empty() {
            i += 1;
            continue;
        }
        if lines[i] != "ITEM: TIMESTEP" {
            return Err(bad(i, "expected 'ITEM: TIMESTEP'"));
        }
        let step = lines
            .get(i + 1)
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| bad(i + 1, "expected the step"))?;
        let n: usize = lines
            .get(i + 3)
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| bad(i + 3, "expected the atom count"))?;
        let bb = lines
            .get(i + 4)
            .ok_or_else(|| bad(i + 4, "expected BOX BOUNDS"))?;
        let boundary = bb
            .strip_prefix("ITEM: BOX BOUNDS")
            .ok_or_else(|| bad(i + 4, "expected BOX BOUNDS"))?
            .trim()
            .to_string();
        let mut lo = [0.0; 3];
        let mut hi = [0.0; 3];
        for d in 0..3 {
            let w: Vec<f64> = lines
                .get(i + 5 + d)
                .ok_or_else(|| bad(i + 5 + d, "expected box bounds"))?
                .split_whitespace()
                .map(|x| x.parse().map_err(|_| bad(i + 5 + d, "bad box bound")))
                .collect::<Result<_>>()?;
            lo[d] = w[0];
            hi[d] = w[1];
        }
        let head = lines
            .get(i + 8)
            .ok_or_else(|| bad(i + 8, "expected ITEM: ATOMS"))?;
        let columns: Vec<String> = head
            .strip_prefix("ITEM: ATOMS")
            .ok_or_else(|| bad(i + 8, "expected ITEM: ATOMS"))?
            .split_whitespace()
            .map(|s| s.to_string())
            .collect();
        let mut rows = Vec::with_capacity(n);
        for k in 0..n {
            let l = lines
                .get(i + 9 + k)
                .ok_or_else(|| bad(i + 9 + k, "the snapshot ends early"))?;
            let r: Vec<f64> = l
                .split_whitespace()
                .map(|x| {
                    x.parse()
                        .map_err(|_| bad(i + 9 + k, &format!("not a number: '{x}'")))
                })
                .collect::<Result<_>>()?;
            if r.len() != columns.len() {
                return Err(bad(i + 9 + k, "wrong number of columns"));
            }
            rows.push(r);
        }
        frames.push(Frame {
            step,
            boundary,
            lo,
            hi,
            columns,
            rows,
        });
        i += 9 + n;
    }
    Ok(frames)
}

/// Thermo tables of a LAMMPS (or sable) log: for each run, the header words and rows.
pub fn read_thermo(log: &str) -> Vec<(Vec<String>, Vec<Vec<f64>>)> {
    let mut out = Vec::new();
    let mut cur: Option<(Vec<String>, Vec<Vec<f64>>)> = None;
    for l in log.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            if let Some(c) = cur.take() {
                out.push(c);
            }
            cur = Some((w.iter().map(|s| s.to_string()).collect(), Vec::new()));
            continue;
        }
        if let Some((h, rows)) = &mut cur {
            if l.starts_with("Loop time") {
                out.push(cur.take().unwrap());
                continue;
            }
            let v: Vec<f64> = w.iter().filter_map(|x| x.parse().ok()).collect();
            if v.len() == h.len() && w.len() == h.len() {
                rows.push(v);
            }
        }
    }
    if let Some(c) = cur {
        out.push(c);
    }
    out
}

// ---------------------------------------------------------------------------------------------
// A streaming reader of `dump custom` (and `dump atom`, same layout) and `dump xyz` files, text
// or gzip, one snapshot at a time, for `sable compare` (src/tools/compare.rs). Unlike
// `read_custom` it keeps one snapshot in memory, reads the optional `ITEM: UNITS` and
// `ITEM: TIME` items and triclinic boxes, accepts words in the `element` / `type` columns, and
// every error names the file and line.

/// The kind of a dump file, told by its first line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpKind {
    /// `dump custom` or `dump atom`: `ITEM:` headers, atoms with their columns.
    Custom,
    /// `dump xyz`: the atom count, a comment line (`Atoms. Timestep: N`), `type x y z` rows.
    Xyz,
}

impl DumpKind {
    /// The dump style, as messages name it.
    pub fn name(self) -> &'static str {
        match self {
            DumpKind::Custom => "dump custom",
            DumpKind::Xyz => "dump xyz",
        }
    }
}

/// Columns that may hold words (element names, type labels) instead of numbers.
pub const TEXT_COLUMNS: &[&str] = &["element", "type", "typelabel"];

/// One snapshot read by [`DumpReader`]; the values are stored row after row.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// the file it comes from
    pub path: String,
    /// the kind of that file
    pub kind: DumpKind,
    /// the `ITEM: TIMESTEP` value, or the `Timestep:` of a `dump xyz` comment line
    pub step: i64,
    /// false for a `dump xyz` snapshot whose comment line names no timestep: `step` is then the
    /// snapshot's rank in its file (0, 1, ...)
    pub step_known: bool,
    /// the boundary words of `ITEM: BOX BOUNDS` (`pp`, `fm`, ...), one per dimension; empty when
    /// the file has no box (`dump xyz`)
    pub boundary: Vec<String>,
    /// false for `dump xyz` and for general triclinic boxes (`abc origin`)
    pub has_box: bool,
    /// the box (for a triclinic box: its edges, not the bounding box of the header)
    pub lo: [f64; 3],
    /// as `lo`, the upper side
    pub hi: [f64; 3],
    /// `xy xz yz` of a triclinic box
    pub tilt: Option<[f64; 3]>,
    /// the column names of `ITEM: ATOMS` (`type x y z` for `dump xyz`)
    pub columns: Vec<String>,
    /// per column: some value was a word (stored as NaN)
    pub text: Vec<bool>,
    /// the number of atom rows
    pub natoms: usize,
    /// `natoms` rows of one value per column, in file order (NaN for a word)
    pub values: Vec<f64>,
    /// line of the snapshot's first line (1-based)
    pub line: usize,
    /// line of the first atom row (1-based)
    pub first_row_line: usize,
}

impl Snapshot {
    /// The index of the column `name`, if the dump has it.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
    /// a column that holds numbers only
    pub fn numeric_col(&self, name: &str) -> Option<usize> {
        self.col(name).filter(|&k| !self.text[k])
    }
    /// The value of atom row `row` (0-based, in file order) in column `col`.
    pub fn value(&self, row: usize, col: usize) -> f64 {
        self.values[row * self.columns.len() + col]
    }
    /// file line of an atom row (0-based row)
    pub fn row_line(&self, row: usize) -> usize {
        self.first_row_line + row
    }
    /// box length along dimension `d`
    pub fn length(&self, d: usize) -> f64 {
        self.hi[d] - self.lo[d]
    }
    /// the boundary word of dimension `d` ("" when unknown)
    pub fn boundary_of(&self, d: usize) -> &str {
        self.boundary.get(d).map(|s| s.as_str()).unwrap_or("")
    }
}

/// Reads the snapshots of one dump file in order.
pub struct DumpReader {
    path: String,
    input: Box<dyn std::io::BufRead>,
    gz: bool,
    line: usize,
    buf: String,
    kind: Option<DumpKind>,
    rank: usize,
}

/// boundary words, has a box, lo, hi, tilts
type BoxBounds = (Vec<String>, bool, [f64; 3], [f64; 3], Option<[f64; 3]>);

fn at(path: &str, line: usize, m: impl std::fmt::Display) -> Diag {
    Diag::new(format!("{path}:{line}: {m}"))
}

impl DumpReader {
    /// Open a dump file; gzip is recognised by its first bytes (whatever the name).
    pub fn open(path: &str) -> Result<DumpReader> {
        use std::io::BufRead;
        if std::path::Path::new(path).is_dir() {
            return Err(Diag::new(format!("{path} is a folder, not a dump file")));
        }
        let f =
            std::fs::File::open(path).map_err(|e| Diag::new(format!("cannot read {path}: {e}")))?;
        let mut r = std::io::BufReader::with_capacity(1 << 16, f);
        let head = r
            .fill_buf()
            .map_err(|e| Diag::new(format!("cannot read {path}: {e}")))?;
        let gz = head.starts_with(&[0x1f, 0x8b]);
        let input: Box<dyn std::io::BufRead> = if gz {
            Box::new(std::io::BufReader::with_capacity(
                1 << 16,
                flate2::bufread::MultiGzDecoder::new(r),
            ))
        } else {
            Box::new(r)
        };
        Ok(DumpReader {
            path: path.to_string(),
            input,
            gz,
            line: 0,
            buf: String::new(),
            kind: None,
            rank: 0,
        })
    }

    /// The path the file was opened by.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The kind of the file, known once the first snapshot is read.
    pub fn kind(&self) -> Option<DumpKind> {
        self.kind
    }

    /// Next line into `self.buf` (without its end of line); false at the end of the file.
    fn read_line(&mut self) -> Result<bool> {
        self.buf.clear();
        match self.input.read_line(&mut self.buf) {
            Ok(0) => Ok(false),
            Ok(_) => {
                self.line += 1;
                while self.buf.ends_with('\n') || self.buf.ends_with('\r') {
                    self.buf.pop();
                }
                Ok(true)
            }
            Err(e) => Err(if self.gz {
                Diag::new(format!(
                    "cannot gunzip {} (after line {}): {e}",
                    self.path, self.line
                ))
            } else if e.kind() == std::io::ErrorKind::InvalidData {
                at(
                    &self.path,
                    self.line + 1,
                    "not text (a dump file is text or gzip)",
                )
            } else {
                Diag::new(format!("cannot read {}: {e}", self.path))
            }),
        }
    }

    fn bad(&self, m: impl std::fmt::Display) -> Diag {
        at(&self.path, self.line, m)
    }

    /// The line after an item line, parsed; `what` names it in the error.
    fn item_value<T: std::str::FromStr>(&mut self, item: &str, what: &str) -> Result<T> {
        if !self.read_line()? {
            return Err(at(
                &self.path,
                self.line + 1,
                format!("the file ends after 'ITEM: {item}' (expected {what})"),
            ));
        }
        self.buf.trim().parse().map_err(|_| {
            self.bad(format!(
                "expected {what} after 'ITEM: {item}', not '{}'",
                self.buf.trim()
            ))
        })
    }

    /// The next snapshot, or None at the end of the file.
    pub fn next_snapshot(&mut self) -> Result<Option<Snapshot>> {
        loop {
            if !self.read_line()? {
                return Ok(None);
            }
            if !self.buf.trim().is_empty() {
                break;
            }
        }
        let kind = match self.kind {
            Some(k) => k,
            None => {
                let t = self.buf.trim();
                let k = if t.starts_with("ITEM:") {
                    DumpKind::Custom
                } else if t.parse::<usize>().is_ok() {
                    DumpKind::Xyz
                } else {
                    return Err(self.bad(
                        "neither a dump custom file (it starts with 'ITEM: TIMESTEP') nor a dump xyz file (it starts with the atom count)",
                    ));
                };
                self.kind = Some(k);
                k
            }
        };
        let s = match kind {
            DumpKind::Custom => self.custom_snapshot()?,
            DumpKind::Xyz => self.xyz_snapshot()?,
        };
        self.rank += 1;
        Ok(Some(s))
    }

    fn custom_snapshot(&mut self) -> Result<Snapshot> {
        let start = self.line;
        let mut step: Option<i64> = None;
        let mut natoms: Option<usize> = None;
        let mut boxed: Option<BoxBounds> = None;
        let columns: Vec<String>;
        loop {
            let item = match self.buf.trim().strip_prefix("ITEM:") {
                Some(r) => r.trim().to_string(),
                None => {
                    return Err(self.bad(format!(
                        "expected an 'ITEM:' line, not '{}'",
                        shorten(self.buf.trim())
                    )))
                }
            };
            if item == "TIMESTEP" {
                step = Some(self.item_value(&item, "the timestep (an integer)")?);
            } else if item == "UNITS" {
                let _: String = self.item_value(&item, "the units")?;
            } else if item == "TIME" {
                let _: f64 = self.item_value(&item, "the time (a number)")?;
            } else if item == "NUMBER OF ATOMS" {
                natoms = Some(self.item_value(&item, "the number of atoms")?);
            } else if let Some(rest) = item.strip_prefix("BOX BOUNDS") {
                boxed = Some(self.box_bounds(rest)?);
            } else if let Some(rest) = item.strip_prefix("ATOMS") {
                columns = rest.split_whitespace().map(|s| s.to_string()).collect();
                break;
            } else if item.starts_with("NUMBER OF ENTRIES") || item.starts_with("ENTRIES") {
                return Err(self.bad(
                    "a dump local file: sable compare reads dump custom, dump atom and dump xyz files",
                ));
            } else {
                return Err(self.bad(format!("unexpected 'ITEM: {item}'")));
            }
            if !self.read_line()? {
                return Err(at(
                    &self.path,
                    self.line + 1,
                    "the file ends inside the header of a snapshot (expected 'ITEM: ATOMS')",
                ));
            }
        }
        let step =
            step.ok_or_else(|| self.bad("'ITEM: ATOMS' without 'ITEM: TIMESTEP' before it"))?;
        let natoms = natoms
            .ok_or_else(|| self.bad("'ITEM: ATOMS' without 'ITEM: NUMBER OF ATOMS' before it"))?;
        if columns.is_empty() {
            return Err(self.bad("'ITEM: ATOMS' names no column"));
        }
        let (boundary, has_box, lo, hi, tilt) =
            boxed.unwrap_or((Vec::new(), false, [0.0; 3], [0.0; 3], None));
        let (text, values, first_row_line) = self.rows(&columns, natoms, step)?;
        Ok(Snapshot {
            path: self.path.clone(),
            kind: DumpKind::Custom,
            step,
            step_known: true,
            boundary,
            has_box,
            lo,
            hi,
            tilt,
            columns,
            text,
            natoms,
            values,
            line: start,
            first_row_line,
        })
    }

    /// `ITEM: BOX BOUNDS [xy xz yz | abc origin] b b b` and its three lines.
    fn box_bounds(&mut self, rest: &str) -> Result<BoxBounds> {
        let words: Vec<&str> = rest.split_whitespace().collect();
        let triclinic = words.contains(&"xy");
        let general = words.contains(&"abc");
        let boundary: Vec<String> = words
            .iter()
            .filter(|w| !matches!(**w, "xy" | "xz" | "yz" | "abc" | "origin"))
            .map(|w| w.to_string())
            .collect();
        let need = if general {
            4
        } else if triclinic {
            3
        } else {
            2
        };
        let mut v = [[0.0; 4]; 3];
        for row in v.iter_mut() {
            if !self.read_line()? {
                return Err(at(
                    &self.path,
                    self.line + 1,
                    "the file ends inside the box bounds",
                ));
            }
            let w: Vec<&str> = self.buf.split_whitespace().collect();
            if w.len() < need {
                return Err(self.bad(format!(
                    "expected {need} numbers (box bounds), not '{}'",
                    shorten(self.buf.trim())
                )));
            }
            for (k, x) in w.iter().take(need).enumerate() {
                row[k] = x
                    .parse()
                    .map_err(|_| self.bad(format!("bad box bound '{x}'")))?;
            }
        }
        let mut lo = [v[0][0], v[1][0], v[2][0]];
        let mut hi = [v[0][1], v[1][1], v[2][1]];
        if general {
            return Ok((boundary, false, lo, hi, None));
        }
        let tilt = if triclinic {
            // the header gives the bounding box; the box itself is inside it by the tilts
            let (xy, xz, yz) = (v[0][2], v[1][2], v[2][2]);
            lo[0] -= 0.0f64.min(xy).min(xz).min(xy + xz);
            hi[0] -= 0.0f64.max(xy).max(xz).max(xy + xz);
            lo[1] -= 0.0f64.min(yz);
            hi[1] -= 0.0f64.max(yz);
            Some([xy, xz, yz])
        } else {
            None
        };
        Ok((boundary, true, lo, hi, tilt))
    }

    /// `natoms` rows of `columns.len()` values.
    #[allow(clippy::type_complexity)]
    fn rows(
        &mut self,
        columns: &[String],
        natoms: usize,
        step: i64,
    ) -> Result<(Vec<bool>, Vec<f64>, usize)> {
        let ncol = columns.len();
        let text_ok: Vec<bool> = columns
            .iter()
            .map(|c| TEXT_COLUMNS.contains(&c.as_str()))
            .collect();
        let mut text = vec![false; ncol];
        let mut values = Vec::with_capacity(natoms.min(1 << 20).saturating_mul(ncol));
        let first = self.line + 1;
        for r in 0..natoms {
            if !self.read_line()? {
                return Err(at(
                    &self.path,
                    self.line + 1,
                    format!("the file ends after {r} of the {natoms} atoms of step {step}"),
                ));
            }
            for (k, tok) in self.buf.split_ascii_whitespace().enumerate() {
                if k == ncol {
                    break;
                }
                match tok.parse::<f64>() {
                    Ok(v) => values.push(v),
                    Err(_) if text_ok[k] => {
                        text[k] = true;
                        values.push(f64::NAN);
                    }
                    Err(_) => {
                        return Err(at(
                            &self.path,
                            self.line,
                            format!("not a number: '{}' (column {})", shorten(tok), columns[k]),
                        ))
                    }
                }
            }
            let n = self.buf.split_ascii_whitespace().count();
            if n != ncol {
                return Err(at(
                    &self.path,
                    self.line,
                    format!(
                        "{n} values on an atom line of step {step}, for the {ncol} columns ({})",
                        columns.join(" ")
                    ),
                ));
            }
        }
        Ok((text, values, first))
    }

    fn xyz_snapshot(&mut self) -> Result<Snapshot> {
        let start = self.line;
        let natoms: usize = self.buf.trim().parse().map_err(|_| {
            self.bad(format!(
                "expected the atom count of a dump xyz snapshot, not '{}'",
                shorten(self.buf.trim())
            ))
        })?;
        if !self.read_line()? {
            return Err(at(
                &self.path,
                self.line + 1,
                "the file ends before the comment line of a dump xyz snapshot",
            ));
        }
        let found = self
            .buf
            .split_once("Timestep:")
            .and_then(|(_, r)| r.split_whitespace().next())
            .and_then(|w| w.parse::<i64>().ok());
        let (step, step_known) = match found {
            Some(s) => (s, true),
            None => (self.rank as i64, false),
        };
        let columns: Vec<String> = ["type", "x", "y", "z"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let (text, values, first_row_line) = self.rows(&columns, natoms, step)?;
        Ok(Snapshot {
            path: self.path.clone(),
            kind: DumpKind::Xyz,
            step,
            step_known,
            boundary: Vec::new(),
            has_box: false,
            lo: [0.0; 3],
            hi: [0.0; 3],
            tilt: None,
            columns,
            text,
            natoms,
            values,
            line: start,
            first_row_line,
        })
    }
}

/// A word cut to 40 characters for messages.
fn shorten(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

/// All snapshots of a dump file (`dump custom`, `dump atom` or `dump xyz`, text or gzip).
pub fn read_snapshots(path: &str) -> Result<Vec<Snapshot>> {
    let mut r = DumpReader::open(path)?;
    let mut out = Vec::new();
    while let Some(s) = r.next_snapshot()? {
        out.push(s);
    }
    Ok(out)
}
