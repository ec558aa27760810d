//! `sable compare A B`: the differences between two LAMMPS dumps, frame by frame and column by
//! column, with an exit status by a tolerance (issue 4). The measures, the matching rules and the
//! JSON schema are defined in `HELP` below; the dumps are read by
//! `crate::io::dump_read::DumpReader`, one snapshot at a time.

use crate::error::{did_you_mean, Diag, Result};
use crate::io::dump_read::{DumpKind, DumpReader, Snapshot};
use sable_core::patterns::resolve;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::io::Write as _;

const USAGE: &str = "usage: sable compare A B [--tol REL] [--atol ABS] [--columns C1,C2,...] \
[--frames first|last|all|STEP[,STEP...]] [--strict] [--json]";

const HELP: &str = r#"usage: sable compare A B [--tol REL] [--atol ABS] [--columns C1,C2,...]
                         [--frames first|last|all|STEP[,STEP...]] [--strict] [--json]

Compares two LAMMPS dumps and says, per frame and per column, how far apart they are.

A, B   a dump file, text or gzip (told by its first bytes): dump custom, dump atom, or
       dump xyz; or a pattern with '*' in the file name (one file per snapshot, as
       LAMMPS writes for 'dump ... dump_vib_*.gz'; quote it for the shell): the files
       matching it are read in the order of the number '*' stands for.

Matching
  frames   by timestep; a step written twice (two runs) pairs its first writes in A
           and B, then its second ones (dumps whose steps go back are matched in
           memory). Steps present in one dump only are listed.
  atoms    by the 'id' column when both dumps have one; otherwise (dump xyz has no
           ids) by their order within the frame, which the output says. Atoms present
           in one side of a frame only are listed and not compared.

Columns
  Compared: the columns both dumps have, except 'id' and columns of words (element
  names), or those of --columns. Positions are compared through periodic images:
    x y z (xs ys zs)  unwrapped with the image flags, x + ix*lx (+ iy*xy + iz*xz in a
                      triclinic box; xs + ix), when both dumps have ix iy iz; the
                      image flags used so are not compared themselves (name them in
                      --columns to compare them). Otherwise, in a dimension whose
                      boundary is 'pp' in both frames, the minimum image: the
                      difference is brought into [-L/2, L/2] with A's box length L of
                      the frame (1 for xs ys zs; x y z of a triclinic box are then
                      compared as written). Else as written.
    xu yu zu          as written; when only one dump has xu, it is compared with the
                      other's x + ix*lx if that dump has ix.

Measures, per frame and column, over the atoms present in both; a and b are the two
values of an atom, d = |a - b| (after unwrapping; NaN equals NaN, NaN against a number
is an infinite difference):
  S          the scale: the largest |a| or |b| of the column in that frame
  max|d|     largest d;   rms|d| = sqrt(mean of d^2)
  max rel    max|d| / S;  rms rel = rms|d| / S  (relative to the column's scale, so
             that values crossing zero are judged on the column's own size)
  max vrel   largest plain per-value relative difference d / max(|a|, |b|) (0 when
             a = b, at most 2 otherwise); rms vrel likewise. Not given (-) for
             positions, whose size depends on where the box origin is, nor for
             integer labels (id type mol proc procp1 ix iy iz).

Tolerance and exit status
  A value is within when d <= atol + tol * S; by default tol = atol = 0: every value
  must be equal. Exit 0 when every compared value is within, 1 when some is not, 2 for
  bad input: an unreadable or malformed file (the message gives file:line), a pattern
  that matches nothing, no common step, a step or column asked for that is missing,
  or, with --strict, different atom sets in a frame or (with --frames all) steps
  present in one dump only.
  The worst value is the largest multiple of its allowance atol + tol*S, or with no
  tolerance the largest max rel; the summary gives its step, atom, column, both
  values, d and d/S.

Options
  --tol REL        relative tolerance (of the column's scale S), e.g. 1e-9
  --atol ABS       absolute tolerance
  --columns LIST   compare these columns only (comma-separated; each must be in both
                   dumps, or be xu yu zu as above)
  --frames WHICH   first, last (the first or last common step), all (the default), or
                   a comma-separated list of steps, each of which must be in both
  --strict         different atom sets, or steps in one dump only, are bad input (2)
  --json           write JSON (below) instead of the table
  -h, --help       this text

Output
  A table with one row per frame x column (step, column, atoms compared, max|d|,
  rms|d|, max rel, rms rel, max vrel, rms vrel, the atom of max|d|, the number of
  values out of tolerance), after notes on the matching, and then a summary: the worst
  value and where, and the result.

JSON (--json): one object; numbers are JSON numbers, except the non-finite ones,
written "inf", "-inf" or "nan"; absent values are null.
  {"schema": "sable-compare/1",
   "a": SIDE, "b": SIDE,        SIDE = {"arg": pattern or file, "files": count,
                                        "kinds": ["dump custom"|"dump xyz"],
                                        "snapshots": count read}
   "tol": REL, "atol": ABS, "frames_selected": "all"|"first"|"last"|"0,100",
   "notes": [text],
   "frames": [{"step": S, "occurrence": 1, "matching": "id"|"order",
               "atoms": compared, "only_in_a": {"count": n, "ids": [first 20]},
               "only_in_b": {...},
               "columns": [{"name": C, "method": "as-written"|"minimum-image"|
                                      "image-flags"|"unwrapped-from-x",
                            "n": values, "scale": S, "max_abs": , "rms_abs": ,
                            "max_rel": , "rms_rel": , "max_value_rel": x|null,
                            "rms_value_rel": x|null, "out_of_tolerance": n,
                            "atom": id of max|d| | null, "a": , "b": }]}],
   "steps_only_in_a": [S...], "steps_only_in_b": [S...],
   "columns": [{"name": C, "frames": n, "n": values, "max_abs": , "rms_abs": ,
                "max_rel": , "max_value_rel": x|null, "out_of_tolerance": n,
                "worst_step": S|null, "worst_atom": id|null}],
   "worst": {"step": S|null, "occurrence": , "atom": id|null, "column": C|null,
             "a": , "b": , "abs": d, "rel": d/S, "value_rel": x|null, "scale": S,
             "allowance": atol+tol*S},
   "values": compared, "out_of_tolerance": n, "within": true|false, "exit": 0|1}
  With every value equal, "worst" has abs 0 and null step, atom and column.
"#;

/// Entry point: the arguments after `sable compare`; returns the exit status.
pub fn main(args: &[String]) -> i32 {
    let opts = match parse_args(args) {
        Ok(Some(o)) => o,
        Ok(None) => {
            let _ = std::io::stdout().write_all(HELP.as_bytes());
            return 0;
        }
        Err(m) => {
            eprintln!("sable compare: {m}\n{USAGE}\n(sable compare --help for the details)");
            return 2;
        }
    };
    match run(&opts) {
        Ok(report) => {
            let text = if opts.json {
                report.json(&opts)
            } else {
                report.table(&opts)
            };
            let mut out = std::io::stdout().lock();
            let _ = out.write_all(text.as_bytes());
            let _ = out.flush();
            if report.out_of_tolerance == 0 {
                0
            } else {
                1
            }
        }
        Err(e) => {
            eprintln!("sable compare: {e}");
            2
        }
    }
}

// ------------------------------------------------------------------------------------------
// options

#[derive(Clone, Debug, PartialEq)]
enum Frames {
    First,
    Last,
    All,
    Steps(Vec<i64>),
}

#[derive(Clone, Debug)]
struct Opts {
    a: String,
    b: String,
    tol: f64,
    atol: f64,
    columns: Option<Vec<String>>,
    frames: Frames,
    strict: bool,
    json: bool,
}

impl Opts {
    fn frames_text(&self) -> String {
        match &self.frames {
            Frames::First => "first".into(),
            Frames::Last => "last".into(),
            Frames::All => "all".into(),
            Frames::Steps(s) => s
                .iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(","),
        }
    }
    fn exact(&self) -> bool {
        self.tol == 0.0 && self.atol == 0.0
    }
}

const OPTIONS: &[&str] = &[
    "--tol",
    "--atol",
    "--columns",
    "--frames",
    "--strict",
    "--json",
    "--help",
];

/// The options, or None for --help.
fn parse_args(args: &[String]) -> std::result::Result<Option<Opts>, String> {
    let mut files = Vec::new();
    let mut o = Opts {
        a: String::new(),
        b: String::new(),
        tol: 0.0,
        atol: 0.0,
        columns: None,
        frames: Frames::All,
        strict: false,
        json: false,
    };
    let mut i = 0;
    let mut only_files = false;
    while i < args.len() {
        let w = args[i].as_str();
        if only_files || !w.starts_with('-') || w == "-" {
            files.push(w.to_string());
            i += 1;
            continue;
        }
        let (name, inline) = match w.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (w, None),
        };
        let mut value = |what: &str| -> std::result::Result<String, String> {
            if let Some(v) = &inline {
                return Ok(v.clone());
            }
            i += 1;
            args.get(i)
                .cloned()
                .ok_or_else(|| format!("'{name}' needs {what}"))
        };
        match name {
            "--" => only_files = true,
            "-h" | "-help" | "--help" => return Ok(None),
            "--tol" | "--atol" => {
                let v = value("a number")?;
                let x: f64 = v
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite() && *x >= 0.0)
                    .ok_or_else(|| format!("'{name}' takes a number >= 0, not '{v}'"))?;
                if name == "--tol" {
                    o.tol = x;
                } else {
                    o.atol = x;
                }
            }
            "--columns" => {
                let v = value("a comma-separated list of columns")?;
                let mut cols: Vec<String> = Vec::new();
                for c in v.split(',').map(|c| c.trim()).filter(|c| !c.is_empty()) {
                    if !cols.iter().any(|x| x == c) {
                        cols.push(c.to_string());
                    }
                }
                if cols.is_empty() {
                    return Err(format!("'--columns' names no column in '{v}'"));
                }
                o.columns = Some(cols);
            }
            "--frames" => {
                let v = value("first, last, all or a list of steps")?;
                o.frames = match v.as_str() {
                    "first" => Frames::First,
                    "last" => Frames::Last,
                    "all" => Frames::All,
                    list => {
                        let mut steps = Vec::new();
                        for s in list.split(',').map(|s| s.trim()) {
                            let n: i64 = s.parse().map_err(|_| {
                                format!(
                                    "'--frames' takes first, last, all or steps (integers) separated by commas, not '{v}'"
                                )
                            })?;
                            if !steps.contains(&n) {
                                steps.push(n);
                            }
                        }
                        Frames::Steps(steps)
                    }
                };
            }
            "--strict" => o.strict = true,
            "--json" => o.json = true,
            _ => {
                let hint = did_you_mean(name, OPTIONS.iter().copied())
                    .map(|h| format!(" ({h})"))
                    .unwrap_or_default();
                return Err(format!("unknown option '{w}'{hint}"));
            }
        }
        if matches!(name, "--strict" | "--json" | "--") && inline.is_some() {
            return Err(format!("'{name}' takes no value"));
        }
        i += 1;
    }
    if files.len() != 2 {
        return Err(format!(
            "two dumps are needed (A and B), {} given{}",
            files.len(),
            if files.len() > 2 {
                format!(
                    ": {} (quote a pattern with '*' for the shell)",
                    files.join(" ")
                )
            } else {
                String::new()
            }
        ));
    }
    o.a = files[0].clone();
    o.b = files[1].clone();
    Ok(Some(o))
}

enum StreamErr {
    Bad(Diag),
    /// a step smaller than the one before it: the dumps are matched in memory instead
    Unordered,
}

impl From<Diag> for StreamErr {
    fn from(d: Diag) -> StreamErr {
        StreamErr::Bad(d)
    }
}

/// The snapshots of one side, file after file.
struct Stream {
    files: Vec<String>,
    next_file: usize,
    reader: Option<DumpReader>,
    in_file: usize,
    check_order: bool,
    last: Option<i64>,
    count: usize,
    kinds: Vec<DumpKind>,
    unknown_steps: Vec<String>,
    steps_seen: (Option<i64>, Option<i64>),
}

impl Stream {
    fn new(files: Vec<String>, check_order: bool) -> Stream {
        Stream {
            files,
            next_file: 0,
            reader: None,
            in_file: 0,
            check_order,
            last: None,
            count: 0,
            kinds: Vec::new(),
            unknown_steps: Vec::new(),
            steps_seen: (None, None),
        }
    }

    fn next(&mut self) -> std::result::Result<Option<Snapshot>, StreamErr> {
        loop {
            if self.reader.is_none() {
                if self.next_file == self.files.len() {
                    return Ok(None);
                }
                self.reader = Some(DumpReader::open(&self.files[self.next_file])?);
                self.next_file += 1;
                self.in_file = 0;
            }
            let Some(r) = self.reader.as_mut() else {
                continue;
            };
            match r.next_snapshot()? {
                Some(s) => {
                    self.in_file += 1;
                    if self.check_order && self.last.is_some_and(|l| s.step < l) {
                        return Err(StreamErr::Unordered);
                    }
                    self.last = Some(s.step);
                    self.count += 1;
                    if !self.kinds.contains(&s.kind) {
                        self.kinds.push(s.kind);
                    }
                    if !s.step_known && !self.unknown_steps.contains(&s.path) {
                        self.unknown_steps.push(s.path.clone());
                    }
                    let (lo, hi) = &mut self.steps_seen;
                    *lo = Some(lo.map_or(s.step, |v| v.min(s.step)));
                    *hi = Some(hi.map_or(s.step, |v| v.max(s.step)));
                    return Ok(Some(s));
                }
                None => {
                    if self.in_file == 0 {
                        return Err(StreamErr::Bad(Diag::new(format!(
                            "{}: no snapshot in the file (empty)",
                            r.path()
                        ))));
                    }
                    self.reader = None;
                }
            }
        }
    }
}

// ------------------------------------------------------------------------------------------
// the comparison of one frame

#[derive(Clone, Copy, Debug, PartialEq)]
enum Method {
    Plain,
    MinImage,
    Images,
    /// one side's xu against the other's x + ix*lx
    Derived,
}

impl Method {
    fn name(self) -> &'static str {
        match self {
            Method::Plain => "as-written",
            Method::MinImage => "minimum-image",
            Method::Images => "image-flags",
            Method::Derived => "unwrapped-from-x",
        }
    }
}

/// How one side's value of a compared column is got.
#[derive(Clone, Copy, Debug)]
enum Get {
    Col(usize),
    /// coordinate column, image flag columns, dimension, scaled coordinates
    Unwrap {
        coord: usize,
        img: [Option<usize>; 3],
        dim: usize,
        scaled: bool,
    },
}

impl Get {
    fn value(self, s: &Snapshot, row: usize) -> f64 {
        match self {
            Get::Col(k) => s.value(row, k),
            Get::Unwrap {
                coord,
                img,
                dim,
                scaled,
            } => {
                let x = s.value(row, coord);
                let im = |d: usize| img[d].map_or(0.0, |k| s.value(row, k));
                if scaled {
                    return x + im(dim);
                }
                let [xy, xz, yz] = s.tilt.unwrap_or([0.0; 3]);
                match dim {
                    0 => x + im(0) * s.length(0) + im(1) * xy + im(2) * xz,
                    1 => x + im(1) * s.length(1) + im(2) * yz,
                    _ => x + im(2) * s.length(2),
                }
            }
        }
    }
}

struct Plan {
    name: String,
    method: Method,
    ga: Get,
    gb: Get,
    period: f64,
    value_rel: bool,
}

const IMAGES: [&str; 3] = ["ix", "iy", "iz"];
const LABELS: &[&str] = &["id", "type", "mol", "proc", "procp1", "ix", "iy", "iz"];

/// (dimension, scaled) of a wrapped coordinate column
fn coordinate(name: &str) -> Option<(usize, bool)> {
    match name {
        "x" => Some((0, false)),
        "y" => Some((1, false)),
        "z" => Some((2, false)),
        "xs" => Some((0, true)),
        "ys" => Some((1, true)),
        "zs" => Some((2, true)),
        _ => None,
    }
}

fn is_position(name: &str) -> bool {
    coordinate(name).is_some() || matches!(name, "xu" | "yu" | "zu" | "xsu" | "ysu" | "zsu")
}

/// The getter unwrapping coordinate `coord` of side `s`, if its image flags are there.
fn unwrapper(s: &Snapshot, coord: usize, dim: usize, scaled: bool) -> Option<Get> {
    let mut img = [None; 3];
    img[dim] = Some(s.numeric_col(IMAGES[dim])?);
    if !scaled {
        if !s.has_box {
            return None;
        }
        // a triclinic box needs the flags of the dimensions whose tilts move this one
        let [xy, xz, yz] = s.tilt.unwrap_or([0.0; 3]);
        let needs: &[(usize, f64)] = match dim {
            0 => &[(1, xy), (2, xz)],
            1 => &[(2, yz)],
            _ => &[],
        };
        for &(d, t) in needs {
            if t != 0.0 {
                img[d] = Some(s.numeric_col(IMAGES[d])?);
            }
        }
    }
    Some(Get::Unwrap {
        coord,
        img,
        dim,
        scaled,
    })
}

fn side_name(s: &Snapshot, which: char) -> String {
    format!("{which} ({})", s.path)
}

/// Which columns to compare in this pair of frames and how; notes on the choices.
fn plan_columns(
    a: &Snapshot,
    b: &Snapshot,
    wanted: &Option<Vec<String>>,
    notes: &mut Vec<String>,
) -> Result<Vec<Plan>> {
    let plan_one = |name: &str, notes: &mut Vec<String>| -> Option<Plan> {
        let value_rel = !is_position(name) && !LABELS.contains(&name);
        if let (Some(ka), Some(kb)) = (a.numeric_col(name), b.numeric_col(name)) {
            let plain = Plan {
                name: name.to_string(),
                method: Method::Plain,
                ga: Get::Col(ka),
                gb: Get::Col(kb),
                period: 0.0,
                value_rel,
            };
            let Some((dim, scaled)) = coordinate(name) else {
                return Some(plain);
            };
            if let (Some(ga), Some(gb)) =
                (unwrapper(a, ka, dim, scaled), unwrapper(b, kb, dim, scaled))
            {
                note(
                    notes,
                    format!(
                        "{name}: unwrapped with the image flags of both dumps ({}); the flags are not compared themselves",
                        if scaled { "xs + ix" } else { "x + ix * box length" }
                    ),
                );
                return Some(Plan {
                    method: Method::Images,
                    ga,
                    gb,
                    ..plain
                });
            }
            let periodic =
                a.has_box && b.has_box && a.boundary_of(dim) == "pp" && b.boundary_of(dim) == "pp";
            if periodic && (scaled || (a.tilt.is_none() && b.tilt.is_none())) {
                note(
                    notes,
                    format!(
                        "{name}: minimum image (boundary pp), with the box length of A's frame{}",
                        if scaled { " (1 in scaled units)" } else { "" }
                    ),
                );
                return Some(Plan {
                    method: Method::MinImage,
                    period: if scaled { 1.0 } else { a.length(dim) },
                    ..plain
                });
            }
            let why = if !a.has_box || !b.has_box {
                let s = if a.has_box { b } else { a };
                if s.kind == DumpKind::Xyz {
                    format!("{} is a dump xyz, which has no box", s.path)
                } else {
                    format!("{} has a general triclinic box", s.path)
                }
            } else if periodic {
                "triclinic box: minimum image not applied".to_string()
            } else if a.boundary_of(dim) == b.boundary_of(dim) {
                format!("boundary {}", or_unknown(a.boundary_of(dim)))
            } else {
                format!(
                    "boundary {} in A, {} in B",
                    or_unknown(a.boundary_of(dim)),
                    or_unknown(b.boundary_of(dim))
                )
            };
            note(notes, format!("{name}: compared as written ({why})"));
            return Some(plain);
        }
        // xu yu zu in one dump only, against the other's unwrapped x y z
        let dim = ["xu", "yu", "zu"].iter().position(|c| *c == name)?;
        let coord = ["x", "y", "z"][dim];
        let derive = |s: &Snapshot| -> Option<Get> {
            match s.numeric_col(name) {
                Some(k) => Some(Get::Col(k)),
                None => unwrapper(s, s.numeric_col(coord)?, dim, false),
            }
        };
        let (ga, gb) = (derive(a)?, derive(b)?);
        let from = if matches!(ga, Get::Col(_)) { 'B' } else { 'A' };
        note(
            notes,
            format!(
                "{name}: {from}'s {coord} + {}*l{coord} against the other's {name}",
                IMAGES[dim]
            ),
        );
        Some(Plan {
            name: name.to_string(),
            method: Method::Derived,
            ga,
            gb,
            period: 0.0,
            value_rel: false,
        })
    };

    let mut plans = Vec::new();
    if let Some(list) = wanted {
        for c in list {
            if let Some(p) = plan_one(c, notes) {
                plans.push(p);
                continue;
            }
            let words = |s: &Snapshot| s.col(c).is_some_and(|k| s.text[k]);
            if words(a) || words(b) {
                return Err(Diag::new(format!(
                    "column '{c}' holds words at step {} ({}), not numbers: sable compare compares numbers",
                    a.step,
                    if words(a) { &a.path } else { &b.path }
                )));
            }
            let (s, which) = if a.col(c).is_none() {
                (a, 'A')
            } else {
                (b, 'B')
            };
            let hint = did_you_mean(c, s.columns.iter().map(|x| x.as_str()))
                .map(|h| format!("; {h}"))
                .unwrap_or_default();
            return Err(Diag::new(format!(
                "column '{c}' (--columns) is not in {} at step {} (its columns: {}{hint})",
                side_name(s, which),
                s.step,
                s.columns.join(" ")
            )));
        }
        return Ok(plans);
    }
    let mut skipped_words = Vec::new();
    for (k, name) in a.columns.iter().enumerate() {
        if name == "id" || plans.iter().any(|p: &Plan| &p.name == name) {
            continue;
        }
        let Some(kb) = b.col(name) else {
            continue;
        };
        if a.text[k] || b.text[kb] {
            skipped_words.push(name.clone());
            continue;
        }
        if let Some(d) = IMAGES.iter().position(|c| c == name) {
            // used to unwrap a coordinate of both dumps?
            let used = [["x", "y", "z"][d], ["xs", "ys", "zs"][d]].iter().any(|c| {
                let (ca, cb) = (a.numeric_col(c), b.numeric_col(c));
                match (ca, cb) {
                    (Some(ca), Some(cb)) => {
                        let scaled = c.ends_with('s');
                        unwrapper(a, ca, d, scaled).is_some()
                            && unwrapper(b, cb, d, scaled).is_some()
                    }
                    _ => false,
                }
            });
            if used {
                continue;
            }
        }
        if let Some(p) = plan_one(name, notes) {
            plans.push(p);
        }
    }
    for name in ["xu", "yu", "zu"] {
        if a.col(name).is_some() != b.col(name).is_some() {
            if let Some(p) = plan_one(name, notes) {
                plans.push(p);
            }
        }
    }
    if !skipped_words.is_empty() {
        note(
            notes,
            format!(
                "{}: words (element names), not compared",
                skipped_words.join(" ")
            ),
        );
    }
    Ok(plans)
}

fn or_unknown(s: &str) -> &str {
    if s.is_empty() {
        "none"
    } else {
        s
    }
}

fn note(notes: &mut Vec<String>, n: String) {
    if !notes.contains(&n) {
        notes.push(n);
    }
}

/// Atoms of the two frames paired: by id, or by order.
struct Pairs {
    by_id: bool,
    /// the atom's label: its id (or, matched by order without ids, its row number from 1)
    labels: Vec<i64>,
    ia: Vec<usize>,
    ib: Vec<usize>,
    only_a: Vec<i64>,
    only_b: Vec<i64>,
}

fn ids(s: &Snapshot, k: usize) -> Result<Vec<(i64, usize)>> {
    let mut v = Vec::with_capacity(s.natoms);
    for r in 0..s.natoms {
        let x = s.value(r, k);
        if !(x.is_finite() && x.fract() == 0.0 && x.abs() < 9.007_199_254_740_992e15) {
            return Err(Diag::new(format!(
                "{}:{}: atom id '{x}' is not an integer",
                s.path,
                s.row_line(r)
            )));
        }
        v.push((x as i64, r));
    }
    v.sort_unstable();
    for w in v.windows(2) {
        if w[0].0 == w[1].0 {
            let (r1, r2) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            return Err(Diag::new(format!(
                "{}:{}: atom id {} appears twice in the snapshot of step {} (also line {})",
                s.path,
                s.row_line(r2),
                w[0].0,
                s.step,
                s.row_line(r1)
            )));
        }
    }
    Ok(v)
}

fn pair_atoms(a: &Snapshot, b: &Snapshot) -> Result<Pairs> {
    let mut p = Pairs {
        by_id: false,
        labels: Vec::new(),
        ia: Vec::new(),
        ib: Vec::new(),
        only_a: Vec::new(),
        only_b: Vec::new(),
    };
    let (ka, kb) = (a.numeric_col("id"), b.numeric_col("id"));
    if let (Some(ka), Some(kb)) = (ka, kb) {
        p.by_id = true;
        let (va, vb) = (ids(a, ka)?, ids(b, kb)?);
        let (mut i, mut j) = (0, 0);
        while i < va.len() || j < vb.len() {
            match (va.get(i), vb.get(j)) {
                (Some(x), Some(y)) if x.0 == y.0 => {
                    p.labels.push(x.0);
                    p.ia.push(x.1);
                    p.ib.push(y.1);
                    i += 1;
                    j += 1;
                }
                (Some(x), Some(y)) if x.0 < y.0 => {
                    p.only_a.push(x.0);
                    i += 1;
                }
                (Some(x), None) => {
                    p.only_a.push(x.0);
                    i += 1;
                }
                (_, Some(y)) => {
                    p.only_b.push(y.0);
                    j += 1;
                }
                (None, None) => break,
            }
        }
        return Ok(p);
    }
    // by order; labelled by the ids of the side that has them, else by row number
    let label = |r: usize| -> i64 {
        match (ka, kb) {
            (Some(k), _) if r < a.natoms => a.value(r, k) as i64,
            (_, Some(k)) if r < b.natoms => b.value(r, k) as i64,
            _ => r as i64 + 1,
        }
    };
    let n = a.natoms.min(b.natoms);
    for r in 0..n {
        p.labels.push(label(r));
        p.ia.push(r);
        p.ib.push(r);
    }
    p.only_a = (n..a.natoms).map(label).collect();
    p.only_b = (n..b.natoms).map(label).collect();
    Ok(p)
}

/// One value, located.
#[derive(Clone, Debug)]
struct Loc {
    step: i64,
    occurrence: usize,
    atom: i64,
    column: String,
    a: f64,
    b: f64,
    d: f64,
    rel: f64,
    value_rel: Option<f64>,
    scale: f64,
    allowance: f64,
    badness: f64,
}

struct ColStat {
    name: String,
    method: Method,
    n: usize,
    scale: f64,
    max_abs: f64,
    sum2: f64,
    rms_abs: f64,
    max_rel: f64,
    rms_rel: f64,
    vrel: Option<(f64, f64)>,
    out: usize,
    /// the value of largest d (None when all are equal)
    worst: Option<Loc>,
}

struct FrameStat {
    step: i64,
    occurrence: usize,
    by_id: bool,
    atoms: usize,
    only_a: Vec<i64>,
    only_b: Vec<i64>,
    columns: Vec<ColStat>,
}

fn difference(a: f64, b: f64, period: f64) -> f64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        return 0.0;
    }
    if a.is_nan() || b.is_nan() {
        return f64::INFINITY;
    }
    let r = a - b;
    if period > 0.0 && r.is_finite() {
        (r - period * (r / period).round()).abs()
    } else {
        r.abs()
    }
}

fn compare_frame(
    a: &Snapshot,
    b: &Snapshot,
    occurrence: usize,
    o: &Opts,
    notes: &mut Vec<String>,
) -> Result<FrameStat> {
    let pairs = pair_atoms(a, b)?;
    if !pairs.by_id {
        let why = |s: &Snapshot, w: char| {
            if s.kind == DumpKind::Xyz {
                format!("{w} is a dump xyz file, which has no atom ids")
            } else {
                format!("{w} has no id column")
            }
        };
        let which = match (a.numeric_col("id"), b.numeric_col("id")) {
            (None, None) if a.kind == DumpKind::Xyz && b.kind == DumpKind::Xyz => {
                "A and B are dump xyz files, which have no atom ids".to_string()
            }
            (None, None) => format!("{}; {}", why(a, 'A'), why(b, 'B')),
            (None, _) => why(a, 'A'),
            _ => why(b, 'B'),
        };
        note(
            notes,
            format!("atoms matched by their order within each frame: {which}"),
        );
    }
    let plans = plan_columns(a, b, &o.columns, notes)?;
    let n = pairs.labels.len();
    let mut columns = Vec::with_capacity(plans.len());
    let mut va = vec![0.0; n];
    let mut vb = vec![0.0; n];
    for p in &plans {
        let mut scale = 0.0f64;
        for i in 0..n {
            va[i] = p.ga.value(a, pairs.ia[i]);
            vb[i] = p.gb.value(b, pairs.ib[i]);
            for v in [va[i], vb[i]] {
                if v.is_finite() {
                    scale = scale.max(v.abs());
                }
            }
        }
        let allowance = o.atol + o.tol * scale;
        let rel_of = |d: f64| {
            if d == 0.0 {
                0.0
            } else if scale > 0.0 {
                d / scale
            } else {
                f64::INFINITY
            }
        };
        let (mut max_abs, mut sum2, mut out) = (0.0f64, 0.0f64, 0usize);
        let (mut vmax, mut vsum2) = (0.0f64, 0.0f64);
        let mut worst: Option<(usize, f64, Option<f64>)> = None;
        for i in 0..n {
            let d = difference(va[i], vb[i], p.period);
            let vr = if !p.value_rel || d == 0.0 {
                0.0
            } else {
                let m = va[i].abs().max(vb[i].abs());
                let r = d / m;
                if r.is_finite() {
                    r
                } else {
                    f64::INFINITY
                }
            };
            sum2 += d * d;
            vsum2 += vr * vr;
            vmax = vmax.max(vr);
            if d > allowance {
                out += 1;
            }
            if d > max_abs {
                max_abs = d;
                worst = Some((i, d, p.value_rel.then_some(vr)));
            }
        }
        let rms_abs = if n > 0 { (sum2 / n as f64).sqrt() } else { 0.0 };
        let worst = worst.map(|(i, d, vr)| Loc {
            step: a.step,
            occurrence,
            atom: pairs.labels[i],
            column: p.name.clone(),
            a: va[i],
            b: vb[i],
            d,
            rel: rel_of(d),
            value_rel: vr,
            scale,
            allowance,
            badness: if o.exact() {
                rel_of(d)
            } else if allowance > 0.0 {
                d / allowance
            } else {
                f64::INFINITY
            },
        });
        columns.push(ColStat {
            name: p.name.clone(),
            method: p.method,
            n,
            scale,
            max_abs,
            sum2,
            rms_abs,
            max_rel: rel_of(max_abs),
            rms_rel: rel_of(rms_abs),
            vrel: p.value_rel.then(|| {
                (
                    vmax,
                    if n > 0 {
                        (vsum2 / n as f64).sqrt()
                    } else {
                        0.0
                    },
                )
            }),
            out,
            worst,
        });
    }
    Ok(FrameStat {
        step: a.step,
        occurrence,
        by_id: pairs.by_id,
        atoms: n,
        only_a: pairs.only_a,
        only_b: pairs.only_b,
        columns,
    })
}

// ------------------------------------------------------------------------------------------
// the whole comparison

struct ColumnTotal {
    name: String,
    frames: usize,
    n: usize,
    sum2: f64,
    max_abs: f64,
    max_rel: f64,
    max_vrel: Option<f64>,
    out: usize,
    worst: Option<(i64, i64, f64)>,
}

struct Side {
    arg: String,
    files: usize,
    kinds: Vec<DumpKind>,
    snapshots: usize,
    complete: bool,
}

struct Report {
    a: Side,
    b: Side,
    notes: Vec<String>,
    frames: Vec<FrameStat>,
    only_a: Vec<i64>,
    only_b: Vec<i64>,
    totals: Vec<ColumnTotal>,
    worst: Option<Loc>,
    values: usize,
    out_of_tolerance: usize,
}

/// What the matching loop is told to do with each common step.
struct Collector<'o> {
    o: &'o Opts,
    notes: Vec<String>,
    frames: Vec<FrameStat>,
    only_a: Vec<i64>,
    only_b: Vec<i64>,
    last: Option<(Snapshot, Snapshot, usize)>,
    matched: BTreeSet<i64>,
}

impl<'o> Collector<'o> {
    fn new(o: &'o Opts) -> Collector<'o> {
        Collector {
            o,
            notes: Vec::new(),
            frames: Vec::new(),
            only_a: Vec::new(),
            only_b: Vec::new(),
            last: None,
            matched: BTreeSet::new(),
        }
    }

    /// A common step; returns false when no further step is wanted.
    fn pair(&mut self, a: Snapshot, b: Snapshot, occurrence: usize) -> Result<bool> {
        self.matched.insert(a.step);
        match &self.o.frames {
            Frames::All => {
                let f = compare_frame(&a, &b, occurrence, self.o, &mut self.notes)?;
                self.frames.push(f);
                Ok(true)
            }
            Frames::First => {
                let f = compare_frame(&a, &b, occurrence, self.o, &mut self.notes)?;
                self.frames.push(f);
                Ok(false)
            }
            Frames::Last => {
                self.last = Some((a, b, occurrence));
                Ok(true)
            }
            Frames::Steps(list) => {
                if list.contains(&a.step) {
                    let f = compare_frame(&a, &b, occurrence, self.o, &mut self.notes)?;
                    self.frames.push(f);
                }
                Ok(true)
            }
        }
    }

    /// Both sides are past every wanted step.
    fn done_before(&self, next_a: Option<i64>, next_b: Option<i64>) -> bool {
        match &self.o.frames {
            Frames::Steps(list) => {
                let max = list.iter().copied().max().unwrap_or(i64::MIN);
                next_a.is_none_or(|s| s > max) && next_b.is_none_or(|s| s > max)
            }
            _ => false,
        }
    }

    fn finish(&mut self) -> Result<()> {
        if let Some((a, b, occ)) = self.last.take() {
            let f = compare_frame(&a, &b, occ, self.o, &mut self.notes)?;
            self.frames.push(f);
        }
        Ok(())
    }
}

/// Match the two streams by step, both in non-decreasing step order. Returns whether both
/// were read to their end.
fn match_streams(
    sa: &mut Stream,
    sb: &mut Stream,
    c: &mut Collector,
) -> std::result::Result<bool, StreamErr> {
    let mut a = sa.next()?;
    let mut b = sb.next()?;
    let mut prev: Option<(i64, usize)> = None;
    loop {
        if c.done_before(a.as_ref().map(|s| s.step), b.as_ref().map(|s| s.step)) {
            return Ok(a.is_none() && b.is_none());
        }
        match (a.take(), b.take()) {
            (None, None) => return Ok(true),
            (Some(x), None) => {
                c.only_a.push(x.step);
                a = sa.next()?;
            }
            (None, Some(y)) => {
                c.only_b.push(y.step);
                b = sb.next()?;
            }
            (Some(x), Some(y)) => {
                if x.step < y.step {
                    c.only_a.push(x.step);
                    b = Some(y);
                    a = sa.next()?;
                } else if x.step > y.step {
                    c.only_b.push(y.step);
                    a = Some(x);
                    b = sb.next()?;
                } else {
                    let occ = match prev {
                        Some((s, k)) if s == x.step => k + 1,
                        _ => 1,
                    };
                    prev = Some((x.step, occ));
                    if !c.pair(x, y, occ)? {
                        return Ok(false);
                    }
                    a = sa.next()?;
                    b = sb.next()?;
                }
            }
        }
    }
}

/// Match in memory, for dumps whose steps go back (several runs with reset_timestep).
fn match_in_memory(sa: &mut Stream, sb: &mut Stream, c: &mut Collector) -> Result<()> {
    let load = |s: &mut Stream| -> Result<BTreeMap<(i64, usize), Snapshot>> {
        let mut m = BTreeMap::new();
        let mut seen: BTreeMap<i64, usize> = BTreeMap::new();
        loop {
            match s.next() {
                Ok(Some(snap)) => {
                    let k = seen.entry(snap.step).or_insert(0);
                    *k += 1;
                    m.insert((snap.step, *k), snap);
                }
                Ok(None) => return Ok(m),
                Err(StreamErr::Bad(d)) => return Err(d),
                Err(StreamErr::Unordered) => {
                    return Err(Diag::new("internal: order checked in memory mode"))
                }
            }
        }
    };
    let mut ma = load(sa)?;
    let mut mb = load(sb)?;
    let keys: BTreeSet<(i64, usize)> = ma.keys().chain(mb.keys()).copied().collect();
    for key in keys {
        match (ma.remove(&key), mb.remove(&key)) {
            (Some(x), Some(y)) => {
                if !c.pair(x, y, key.1)? {
                    break;
                }
            }
            (Some(_), None) => c.only_a.push(key.0),
            (None, Some(_)) => c.only_b.push(key.0),
            (None, None) => {}
        }
    }
    Ok(())
}

fn run(o: &Opts) -> Result<Report> {
    let (fa, fb) = (resolve(&o.a)?, resolve(&o.b)?);
    let (na, nb) = (fa.len(), fb.len());
    let mut c = Collector::new(o);
    let mut sa = Stream::new(fa.clone(), true);
    let mut sb = Stream::new(fb.clone(), true);
    let complete = match match_streams(&mut sa, &mut sb, &mut c) {
        Ok(done) => done,
        Err(StreamErr::Bad(d)) => return Err(d),
        Err(StreamErr::Unordered) => {
            c = Collector::new(o);
            sa = Stream::new(fa, false);
            sb = Stream::new(fb, false);
            match_in_memory(&mut sa, &mut sb, &mut c)?;
            note(
                &mut c.notes,
                "the steps of a dump go back (several runs?): frames matched by step and rank of that step"
                    .to_string(),
            );
            true
        }
    };
    c.finish()?;
    let range = |s: &Stream| match s.steps_seen {
        (Some(lo), Some(hi)) => format!("steps {lo} to {hi}"),
        _ => "no step".into(),
    };
    if c.matched.is_empty() {
        return Err(Diag::new(format!(
            "no step in common: A ({}) has {} snapshots ({}), B ({}) has {} ({})",
            o.a,
            sa.count,
            range(&sa),
            o.b,
            sb.count,
            range(&sb)
        )));
    }
    if let Frames::Steps(list) = &o.frames {
        for s in list {
            if !c.matched.contains(s) {
                let in_a = c.only_a.contains(s);
                let in_b = c.only_b.contains(s);
                let where_ = match (in_a, in_b) {
                    (true, _) => format!("in A but not in B ({}; {})", o.b, range(&sb)),
                    (_, true) => format!("in B but not in A ({}; {})", o.a, range(&sa)),
                    _ => format!("in neither dump (A: {}, B: {})", range(&sa), range(&sb)),
                };
                return Err(Diag::new(format!("step {s} (--frames) is {where_}")));
            }
        }
    }
    for (s, w) in [(&sa, 'A'), (&sb, 'B')] {
        for p in &s.unknown_steps {
            note(
                &mut c.notes,
                format!(
                    "{w}: {p} names no timestep in its comment lines: its frames are numbered 0, 1, ... in file order"
                ),
            );
        }
    }
    if o.frames != Frames::All {
        c.only_a.clear();
        c.only_b.clear();
    }
    if o.strict {
        if !c.only_a.is_empty() || !c.only_b.is_empty() {
            return Err(Diag::new(format!(
                "different steps (--strict): {} only in A ({}), {} only in B ({})",
                c.only_a.len(),
                list_some(&c.only_a, 5),
                c.only_b.len(),
                list_some(&c.only_b, 5)
            )));
        }
        if let Some(f) = c
            .frames
            .iter()
            .find(|f| !f.only_a.is_empty() || !f.only_b.is_empty())
        {
            let what = if f.by_id { "atom ids" } else { "rows" };
            return Err(Diag::new(format!(
                "different atoms at step {} (--strict): {} {what} only in A ({}) [{}], {} only in B ({}) [{}]",
                f.step,
                f.only_a.len(),
                o.a,
                list_some(&f.only_a, 5),
                f.only_b.len(),
                o.b,
                list_some(&f.only_b, 5)
            )));
        }
    }
    // totals
    let mut totals: Vec<ColumnTotal> = Vec::new();
    let mut worst: Option<Loc> = None;
    let (mut values, mut out) = (0, 0);
    for f in &c.frames {
        for s in &f.columns {
            values += s.n;
            out += s.out;
            let k = match totals.iter().position(|t| t.name == s.name) {
                Some(k) => k,
                None => {
                    totals.push(ColumnTotal {
                        name: s.name.clone(),
                        frames: 0,
                        n: 0,
                        sum2: 0.0,
                        max_abs: 0.0,
                        max_rel: 0.0,
                        max_vrel: None,
                        out: 0,
                        worst: None,
                    });
                    totals.len() - 1
                }
            };
            let t = &mut totals[k];
            t.frames += 1;
            t.n += s.n;
            t.sum2 += s.sum2;
            t.out += s.out;
            t.max_rel = t.max_rel.max(s.max_rel);
            if let Some((m, _)) = s.vrel {
                t.max_vrel = Some(t.max_vrel.map_or(m, |x: f64| x.max(m)));
            }
            if let Some(w) = &s.worst {
                if s.max_abs > t.max_abs {
                    t.max_abs = s.max_abs;
                    t.worst = Some((w.step, w.atom, w.d));
                }
                if worst.as_ref().is_none_or(|x| w.badness > x.badness) {
                    worst = Some(w.clone());
                }
            }
        }
    }
    if values == 0 {
        note(
            &mut c.notes,
            "no value compared (no common column or no common atom)".to_string(),
        );
    }
    Ok(Report {
        a: Side {
            arg: o.a.clone(),
            files: na,
            kinds: sa.kinds.clone(),
            snapshots: sa.count,
            complete,
        },
        b: Side {
            arg: o.b.clone(),
            files: nb,
            kinds: sb.kinds.clone(),
            snapshots: sb.count,
            complete,
        },
        notes: merge_notes(&c.notes),
        frames: c.frames,
        only_a: c.only_a,
        only_b: c.only_b,
        totals,
        worst,
        values,
        out_of_tolerance: out,
    })
}

/// "x: why" and "y: why" become "x y: why".
fn merge_notes(notes: &[String]) -> Vec<String> {
    let mut out: Vec<(String, String)> = Vec::new();
    for n in notes {
        match n.split_once(": ") {
            Some((head, rest)) if !head.contains(' ') => {
                if let Some(o) = out.iter_mut().find(|o| o.1 == rest && !o.0.is_empty()) {
                    o.0.push(' ');
                    o.0.push_str(head);
                } else {
                    out.push((head.to_string(), rest.to_string()));
                }
            }
            _ => out.push((String::new(), n.clone())),
        }
    }
    out.into_iter()
        .map(|(h, r)| if h.is_empty() { r } else { format!("{h}: {r}") })
        .collect()
}

fn list_some(v: &[i64], n: usize) -> String {
    let mut s: Vec<String> = v.iter().take(n).map(|x| x.to_string()).collect();
    if v.len() > n {
        s.push("...".into());
    }
    s.join(", ")
}

// ------------------------------------------------------------------------------------------
// output

/// Short form for the table: C's `%.4g`.
fn short(v: f64) -> String {
    let mut s = String::new();
    crate::printf::push_g(&mut s, v, 4);
    s
}

/// Every digit needed to read the same double back.
fn full(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else if v == 0.0 || (1e-5..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn jnum(v: f64) -> String {
    if v.is_finite() {
        full(v)
    } else {
        format!("\"{}\"", full(v))
    }
}

fn jopt(v: Option<f64>) -> String {
    v.map_or("null".into(), jnum)
}

fn jstr(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for ch in s.chars() {
        match ch {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            '\r' => o.push_str("\\r"),
            '\t' => o.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn jints(v: &[i64]) -> String {
    let s: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    format!("[{}]", s.join(", "))
}

impl Side {
    fn describe(&self) -> String {
        let kinds: Vec<&str> = self.kinds.iter().map(|k| k.name()).collect();
        let files = if self.files > 1 {
            format!("{} files, ", self.files)
        } else {
            String::new()
        };
        format!(
            "{} ({files}{}, {} snapshots{})",
            self.arg,
            kinds.join(" and "),
            self.snapshots,
            if self.complete { "" } else { " read" }
        )
    }
    fn json(&self) -> String {
        let kinds: Vec<String> = self.kinds.iter().map(|k| jstr(k.name())).collect();
        format!(
            "{{\"arg\": {}, \"files\": {}, \"kinds\": [{}], \"snapshots\": {}}}",
            jstr(&self.arg),
            self.files,
            kinds.join(", "),
            self.snapshots
        )
    }
}

impl Report {
    fn tolerance_text(o: &Opts) -> String {
        if o.exact() {
            "exact (every value equal; --tol and --atol allow differences)".into()
        } else if o.atol == 0.0 {
            format!(
                "|d| <= {} * S (S: the column's largest magnitude in the frame)",
                full(o.tol)
            )
        } else if o.tol == 0.0 {
            format!("|d| <= {}", full(o.atol))
        } else {
            format!(
                "|d| <= {} + {} * S (S: the column's largest magnitude in the frame)",
                full(o.atol),
                full(o.tol)
            )
        }
    }

    fn table(&self, o: &Opts) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "A: {}", self.a.describe());
        let _ = writeln!(s, "B: {}", self.b.describe());
        let _ = writeln!(s, "tolerance: {}", Self::tolerance_text(o));
        for n in &self.notes {
            let _ = writeln!(s, "note: {n}");
        }
        for (v, w) in [(&self.only_a, 'A'), (&self.only_b, 'B')] {
            if !v.is_empty() {
                let _ = writeln!(s, "steps only in {w}: {} ({})", v.len(), list_some(v, 10));
            }
        }
        let uneven: Vec<&FrameStat> = self
            .frames
            .iter()
            .filter(|f| !f.only_a.is_empty() || !f.only_b.is_empty())
            .collect();
        for f in uneven.iter().take(10) {
            let what = if f.by_id { "ids" } else { "rows" };
            let mut parts = Vec::new();
            for (v, w) in [(&f.only_a, 'A'), (&f.only_b, 'B')] {
                if !v.is_empty() {
                    parts.push(format!(
                        "{} only in {w} ({what} {})",
                        v.len(),
                        list_some(v, 8)
                    ));
                }
            }
            let _ = writeln!(
                s,
                "step {}: atoms in one dump only: {}; {} compared",
                f.step,
                parts.join(", "),
                f.atoms
            );
        }
        if uneven.len() > 10 {
            let _ = writeln!(
                s,
                "... and {} more frames with atoms in one dump only",
                uneven.len() - 10
            );
        }
        let head = [
            "step", "column", "atoms", "max|d|", "rms|d|", "max rel", "rms rel", "max vrel",
            "rms vrel", "atom", "out",
        ];
        let mut rows: Vec<[String; 11]> = Vec::new();
        for f in &self.frames {
            let step = if f.occurrence > 1 {
                format!("{}#{}", f.step, f.occurrence)
            } else {
                f.step.to_string()
            };
            for c in &f.columns {
                let (vm, vr) = match c.vrel {
                    Some((m, r)) => (short(m), short(r)),
                    None => ("-".into(), "-".into()),
                };
                rows.push([
                    step.clone(),
                    c.name.clone(),
                    c.n.to_string(),
                    short(c.max_abs),
                    short(c.rms_abs),
                    short(c.max_rel),
                    short(c.rms_rel),
                    vm,
                    vr,
                    c.worst.as_ref().map_or("-".into(), |w| w.atom.to_string()),
                    c.out.to_string(),
                ]);
            }
        }
        let mut width: Vec<usize> = head.iter().map(|h| h.len()).collect();
        for r in &rows {
            for (k, x) in r.iter().enumerate() {
                width[k] = width[k].max(x.len());
            }
        }
        let line = |cells: &[&str]| -> String {
            let mut l = String::new();
            for (k, x) in cells.iter().enumerate() {
                if k > 0 {
                    l.push_str("  ");
                }
                if k == 1 {
                    let _ = write!(l, "{x:<w$}", w = width[k]);
                } else {
                    let _ = write!(l, "{x:>w$}", w = width[k]);
                }
            }
            l.trim_end().to_string()
        };
        let _ = writeln!(s, "{}", line(&head));
        for r in &rows {
            let cells: Vec<&str> = r.iter().map(|x| x.as_str()).collect();
            let _ = writeln!(s, "{}", line(&cells));
        }
        let ncols: BTreeSet<&str> = self
            .frames
            .iter()
            .flat_map(|f| f.columns.iter().map(|c| c.name.as_str()))
            .collect();
        let _ = writeln!(
            s,
            "compared: {} frames x {} columns, {} values; steps only in A: {}, only in B: {}",
            self.frames.len(),
            ncols.len(),
            self.values,
            self.only_a.len(),
            self.only_b.len()
        );
        match &self.worst {
            None => {
                let _ = writeln!(s, "worst: 0 (every compared value equal)");
            }
            Some(w) => {
                let step = if w.occurrence > 1 {
                    format!("{} (#{})", w.step, w.occurrence)
                } else {
                    w.step.to_string()
                };
                let _ = writeln!(
                    s,
                    "worst: step {step}, atom {}, column {}: A {}, B {}; |d| = {} = {} of the column's largest magnitude {}{}",
                    w.atom,
                    w.column,
                    full(w.a),
                    full(w.b),
                    full(w.d),
                    short(w.rel),
                    full(w.scale),
                    if o.exact() {
                        String::new()
                    } else {
                        format!(" ({} times the allowance {})", short(w.badness), short(w.allowance))
                    }
                );
            }
        }
        let _ = writeln!(
            s,
            "result: {} of {} values out of tolerance: exit {}",
            self.out_of_tolerance,
            self.values,
            if self.out_of_tolerance == 0 { 0 } else { 1 }
        );
        s
    }

    fn json(&self, o: &Opts) -> String {
        let mut s = String::new();
        s.push_str("{\n  \"schema\": \"sable-compare/1\",\n");
        let _ = writeln!(s, "  \"a\": {},", self.a.json());
        let _ = writeln!(s, "  \"b\": {},", self.b.json());
        let _ = writeln!(
            s,
            "  \"tol\": {}, \"atol\": {}, \"frames_selected\": {},",
            jnum(o.tol),
            jnum(o.atol),
            jstr(&o.frames_text())
        );
        let notes: Vec<String> = self.notes.iter().map(|n| jstr(n)).collect();
        let _ = writeln!(s, "  \"notes\": [{}],", notes.join(", "));
        s.push_str("  \"frames\": [");
        for (i, f) in self.frames.iter().enumerate() {
            s.push_str(if i == 0 { "\n" } else { ",\n" });
            let _ = write!(
                s,
                "    {{\"step\": {}, \"occurrence\": {}, \"matching\": {}, \"atoms\": {}, \
\"only_in_a\": {{\"count\": {}, \"ids\": {}}}, \"only_in_b\": {{\"count\": {}, \"ids\": {}}}, \"columns\": [",
                f.step,
                f.occurrence,
                jstr(if f.by_id { "id" } else { "order" }),
                f.atoms,
                f.only_a.len(),
                jints(&f.only_a[..f.only_a.len().min(20)]),
                f.only_b.len(),
                jints(&f.only_b[..f.only_b.len().min(20)]),
            );
            for (k, c) in f.columns.iter().enumerate() {
                s.push_str(if k == 0 { "\n" } else { ",\n" });
                let w = c.worst.as_ref();
                let _ = write!(
                    s,
                    "      {{\"name\": {}, \"method\": {}, \"n\": {}, \"scale\": {}, \"max_abs\": {}, \
\"rms_abs\": {}, \"max_rel\": {}, \"rms_rel\": {}, \"max_value_rel\": {}, \"rms_value_rel\": {}, \
\"out_of_tolerance\": {}, \"atom\": {}, \"a\": {}, \"b\": {}}}",
                    jstr(&c.name),
                    jstr(c.method.name()),
                    c.n,
                    jnum(c.scale),
                    jnum(c.max_abs),
                    jnum(c.rms_abs),
                    jnum(c.max_rel),
                    jnum(c.rms_rel),
                    jopt(c.vrel.map(|v| v.0)),
                    jopt(c.vrel.map(|v| v.1)),
                    c.out,
                    w.map_or("null".into(), |w| w.atom.to_string()),
                    jopt(w.map(|w| w.a)),
                    jopt(w.map(|w| w.b)),
                );
            }
            s.push_str("]}");
        }
        s.push_str("\n  ],\n");
        let _ = writeln!(s, "  \"steps_only_in_a\": {},", jints(&self.only_a));
        let _ = writeln!(s, "  \"steps_only_in_b\": {},", jints(&self.only_b));
        s.push_str("  \"columns\": [");
        for (k, t) in self.totals.iter().enumerate() {
            s.push_str(if k == 0 { "\n" } else { ",\n" });
            let _ = write!(
                s,
                "    {{\"name\": {}, \"frames\": {}, \"n\": {}, \"max_abs\": {}, \"rms_abs\": {}, \
\"max_rel\": {}, \"max_value_rel\": {}, \"out_of_tolerance\": {}, \"worst_step\": {}, \"worst_atom\": {}}}",
                jstr(&t.name),
                t.frames,
                t.n,
                jnum(t.max_abs),
                jnum(if t.n > 0 {
                    (t.sum2 / t.n as f64).sqrt()
                } else {
                    0.0
                }),
                jnum(t.max_rel),
                jopt(t.max_vrel),
                t.out,
                t.worst.map_or("null".into(), |w| w.0.to_string()),
                t.worst.map_or("null".into(), |w| w.1.to_string()),
            );
        }
        s.push_str("\n  ],\n");
        match &self.worst {
            Some(w) => {
                let _ = writeln!(
                    s,
                    "  \"worst\": {{\"step\": {}, \"occurrence\": {}, \"atom\": {}, \"column\": {}, \"a\": {}, \
\"b\": {}, \"abs\": {}, \"rel\": {}, \"value_rel\": {}, \"scale\": {}, \"allowance\": {}}},",
                    w.step,
                    w.occurrence,
                    w.atom,
                    jstr(&w.column),
                    jnum(w.a),
                    jnum(w.b),
                    jnum(w.d),
                    jnum(w.rel),
                    jopt(w.value_rel),
                    jnum(w.scale),
                    jnum(w.allowance)
                );
            }
            None => {
                s.push_str(
                    "  \"worst\": {\"step\": null, \"occurrence\": null, \"atom\": null, \"column\": null, \"a\": null, \
\"b\": null, \"abs\": 0, \"rel\": 0, \"value_rel\": null, \"scale\": null, \"allowance\": null},\n",
                );
            }
        }
        let within = self.out_of_tolerance == 0;
        let _ = writeln!(
            s,
            "  \"values\": {}, \"out_of_tolerance\": {}, \"within\": {}, \"exit\": {}",
            self.values,
            self.out_of_tolerance,
            within,
            if within { 0 } else { 1 }
        );
        s.push_str("}\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_image_and_nan() {
        assert_eq!(difference(2.5, -3.5, 6.0), 0.0);
        assert_eq!(difference(1.0, 1.5, 0.0), 0.5);
        assert_eq!(difference(f64::NAN, f64::NAN, 0.0), 0.0);
        assert_eq!(difference(f64::NAN, 1.0, 0.0), f64::INFINITY);
        assert_eq!(difference(f64::INFINITY, f64::INFINITY, 0.0), 0.0);
    }

    #[test]
    fn json_strings_are_escaped() {
        assert_eq!(jstr("a\"b\\c\n\u{1}"), "\"a\\\"b\\\\c\\n\\u0001\"");
        assert_eq!(jnum(f64::NAN), "\"nan\"");
        assert_eq!(jnum(1e-300), "1e-300");
        assert_eq!(jnum(0.5), "0.5");
    }

    #[test]
    fn options() {
        let a = |v: &[&str]| parse_args(&v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        assert!(a(&["x"]).is_err());
        assert!(a(&["--help"]).unwrap().is_none());
        let o = a(&[
            "x",
            "y",
            "--tol=1e-9",
            "--frames",
            "0,10",
            "--columns",
            "x,y,x",
        ])
        .unwrap()
        .unwrap();
        assert_eq!(o.tol, 1e-9);
        assert_eq!(o.frames, Frames::Steps(vec![0, 10]));
        assert_eq!(o.columns, Some(vec!["x".to_string(), "y".to_string()]));
        assert!(a(&["x", "y", "--tol", "-1"]).is_err());
        assert!(a(&["x", "y", "--frames", "end"]).is_err());
        assert!(a(&["x", "y", "--tool", "1"]).unwrap_err().contains("--tol"));
    }
}
