//! The dumps of a run as the analyses need them: every frame's positions, atoms in the order of
//! their ids, unwrapped through the periodic sides, frames in step order.
//!
//! The report's dumps (Appendix C, `dump ... id type x y z vx vy vz`) have no image flags: a bead
//! crossing a periodic side jumps by a box length between two dumps. Its Matlab and C programs
//! read LAMMPS's `compute displace/atom` instead; here the displacement is rebuilt from the
//! positions. With `ix iy iz` (or `xu yu zu`) the unwrapping is exact; without them it is done by
//! the minimum image between successive frames, which is exact as long as no bead moves more than
//! half a box length between two dumps (always true in a vibrated pile: beads move less than a
//! diameter per period). Which of the two was used is said in every output.
//!
//! Files are read in parallel (one file per task), since one frame of 10,000 beads takes tens of
//! milliseconds to gunzip and parse and a full run has 1,000 of them.

use rayon::prelude::*;
use sable_core::dump_read::{DumpKind, DumpReader, Snapshot};
use sable_core::error::{Diag, Result};
use std::collections::HashMap;

/// How the unwrapped positions were obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unwrap {
    /// `x + ix*Lx` from the image flags
    ImageFlags,
    /// `xu yu zu` written by LAMMPS
    Unwrapped,
    /// the minimum image between successive frames (no image flags in the dump)
    MinimumImage,
    /// no periodic dimension: nothing to unwrap
    NotPeriodic,
}

impl Unwrap {
    pub fn describe(self) -> &'static str {
        match self {
            Unwrap::ImageFlags => "unwrapped with the image flags ix iy iz (exact)",
            Unwrap::Unwrapped => "unwrapped coordinates xu yu zu of the dump (exact)",
            Unwrap::MinimumImage => {
                "no image flags in the dump: unwrapped by the minimum image between successive frames (exact while no bead moves half a box length between two dumps)"
            }
            Unwrap::NotPeriodic => "no periodic dimension: positions as written",
        }
    }
    pub fn short(self) -> &'static str {
        match self {
            Unwrap::ImageFlags => "image flags",
            Unwrap::Unwrapped => "xu yu zu",
            Unwrap::MinimumImage => "minimum image between frames",
            Unwrap::NotPeriodic => "not periodic",
        }
    }
}

/// The frames of one run.
pub struct Frames {
    /// the files read, in step order
    pub files: Vec<String>,
    pub steps: Vec<i64>,
    /// the atoms kept (present in every frame), sorted
    pub ids: Vec<i64>,
    /// per frame, per atom (in `ids` order): unwrapped position
    pub pos: Vec<Vec<[f64; 3]>>,
    /// per frame: box
    pub lo: Vec<[f64; 3]>,
    pub hi: Vec<[f64; 3]>,
    /// periodic dimensions (boundary `pp`) of the first frame
    pub periodic: [bool; 3],
    pub unwrap: Unwrap,
    /// things the user should know (atoms dropped, duplicate steps ...)
    pub notes: Vec<String>,
    /// frames left out (off the step grid), each naming its file and step: printed as warnings
    pub warnings: Vec<String>,
    /// where the box of dumps without one (dump xyz) was taken from, None when they had it
    pub box_source: Option<String>,
}

/// One frame as read: step, box, and (id, position, image) per atom.
struct Raw {
    /// a dump xyz frame (ids are row ranks)
    xyz: bool,
    file: String,
    step: i64,
    lo: [f64; 3],
    hi: [f64; 3],
    periodic: [bool; 3],
    ids: Vec<i64>,
    x: Vec<[f64; 3]>,
    how: Unwrap,
}

/// The position columns of a snapshot: (columns of x y z, scaled?, already unwrapped?)
fn position_columns(s: &Snapshot) -> Result<([usize; 3], bool, bool)> {
    for (names, scaled, unwrapped) in [
        (["xu", "yu", "zu"], false, true),
        (["x", "y", "z"], false, false),
        (["xsu", "ysu", "zsu"], true, true),
        (["xs", "ys", "zs"], true, false),
    ] {
        let c: Vec<Option<usize>> = names.iter().map(|n| s.numeric_col(n)).collect();
        if c.iter().all(|k| k.is_some()) {
            return Ok((
                [c[0].unwrap(), c[1].unwrap(), c[2].unwrap()],
                scaled,
                unwrapped,
            ));
        }
    }
    Err(Diag::new(format!(
        "{}:{}: the snapshot of step {} has no positions (columns x y z, xu yu zu, xs ys zs or xsu ysu zsu); its columns are: {}",
        s.path,
        s.line,
        s.step,
        s.columns.join(" ")
    )))
}

fn raw_of(mut s: Snapshot, fallback: Option<&BoxInfo>) -> Result<Raw> {
    if !s.has_box {
        match (s.kind, fallback) {
            (DumpKind::Xyz, Some(b)) => {
                s.lo = b.lo;
                s.hi = b.hi;
                s.boundary = b.boundary.clone();
                s.has_box = true;
            }
            (DumpKind::Xyz, None) => {
                return Err(Diag::new(format!(
                    "{}:{}: a dump xyz snapshot has no box, and no box was found for it: give --box XLO XHI YLO YHI ZLO ZHI, or --box-from the run's log, data or restart file",
                    s.path, s.line
                )))
            }
            _ => {
                return Err(Diag::new(format!(
                    "{}:{}: a general triclinic box: the analyses handle orthogonal boxes only",
                    s.path, s.line
                )))
            }
        }
    }
    if s.tilt.is_some() {
        return Err(Diag::new(format!(
            "{}:{}: a triclinic box: the analyses handle orthogonal boxes only",
            s.path, s.line
        )));
    }
    // dump xyz has no ids: LAMMPS (and sable) write it sorted by id, so the k-th row of a frame
    // is the bead of the k-th smallest id; right while no bead is lost (load() says so)
    let idc = match s.kind {
        DumpKind::Xyz => None,
        _ => Some(s.numeric_col("id").ok_or_else(|| {
            Diag::new(format!(
                "{}:{}: the snapshot has no 'id' column: beads are followed from frame to frame by their id (dump custom ... id x y z)",
                s.path, s.line
            ))
        })?),
    };
    let (pc, scaled, unwrapped) = position_columns(&s)?;
    let img: Option<[usize; 3]> = match (
        s.numeric_col("ix"),
        s.numeric_col("iy"),
        s.numeric_col("iz"),
    ) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    let mut periodic = [false; 3];
    for (d, p) in periodic.iter_mut().enumerate() {
        *p = s.boundary_of(d) == "pp";
    }
    let len = [s.length(0), s.length(1), s.length(2)];
    let n = s.natoms;
    let mut ids = Vec::with_capacity(n);
    let mut x = Vec::with_capacity(n);
    for r in 0..n {
        let id = match idc {
            Some(c) => s.value(r, c),
            None => (r + 1) as f64,
        };
        if id.fract() != 0.0 || !id.is_finite() {
            return Err(Diag::new(format!(
                "{}:{}: the id '{id}' is not an integer",
                s.path,
                s.row_line(r)
            )));
        }
        ids.push(id as i64);
        let mut p = [0.0; 3];
        for d in 0..3 {
            let v = s.value(r, pc[d]);
            if !v.is_finite() {
                return Err(Diag::new(format!(
                    "{}:{}: position {} is not a finite number",
                    s.path,
                    s.row_line(r),
                    s.columns[pc[d]]
                )));
            }
            p[d] = if scaled { s.lo[d] + v * len[d] } else { v };
            if let (false, Some(ic)) = (unwrapped, img) {
                p[d] += s.value(r, ic[d]) * len[d];
            }
        }
        x.push(p);
    }
    let how = if unwrapped {
        Unwrap::Unwrapped
    } else if img.is_some() {
        Unwrap::ImageFlags
    } else if periodic.iter().any(|&p| p) {
        Unwrap::MinimumImage
    } else {
        Unwrap::NotPeriodic
    };
    Ok(Raw {
        xyz: s.kind == DumpKind::Xyz,
        file: s.path.clone(),
        step: s.step,
        lo: s.lo,
        hi: s.hi,
        periodic,
        ids,
        x,
        how,
    })
}

/// The files of the arguments, in the order given: a file; a folder (its files, in natural
/// order: dump_9 before dump_10); or a pattern with `*` in the file name, quoted (expanded here,
/// in the order of the number '*' stands for) or already expanded by the shell.
pub fn expand(patterns: &[String]) -> Result<Vec<String>> {
    expand_noted(patterns).map(|(f, _)| f)
}

/// [`expand`], and notes on the files left out. A folder of the report's run holds the `dump
/// custom` frames and the deck's `dump xyz` (xyz_vib.gz) side by side: its `dump custom` files
/// are read, the others (dump xyz, logs, restart files) named and left out; a folder without
/// `dump custom` files is read for its `dump xyz` files (the pour deck's). A file a run is still
/// writing (`NAME.part`, crates/sable-core/src/files.rs: a dump is renamed when whole) is left out
/// wherever it comes from, with a note: it ends in the middle of a frame.
pub fn expand_noted(patterns: &[String]) -> Result<(Vec<String>, Vec<String>)> {
    let mut files = Vec::new();
    let mut notes = Vec::new();
    let mut open = Vec::new();
    for p in patterns {
        let path = std::path::Path::new(p);
        if path.is_dir() {
            let mut v: Vec<String> = std::fs::read_dir(path)
                .map_err(|e| Diag::new(format!("cannot read the folder {p}: {e}")))?
                .filter_map(|e| e.ok())
                .filter(|e| e.path().is_file())
                .map(|e| e.path().to_string_lossy().to_string())
                .collect();
            v.sort_by_key(|f| natural_key(f));
            let (part, v): (Vec<String>, Vec<String>) = v.into_iter().partition(|f| is_part(f));
            open.extend(part);
            let kinds: Vec<Option<DumpKind>> = v.iter().map(|f| sniff(f)).collect();
            let want = if kinds.contains(&Some(DumpKind::Custom)) {
                DumpKind::Custom
            } else {
                DumpKind::Xyz
            };
            let (keep, left): (Vec<_>, Vec<_>) = v
                .into_iter()
                .zip(kinds)
                .partition(|(_, k)| *k == Some(want));
            if keep.is_empty() {
                return Err(Diag::new(format!(
                    "the folder {p} has no dump file (dump custom or dump xyz){}",
                    if open.is_empty() {
                        String::new()
                    } else {
                        format!(", only dumps a run is writing: {}", open.join(" "))
                    }
                )));
            }
            if !left.is_empty() {
                let names: Vec<&str> = left.iter().map(|(f, _)| f.as_str()).collect();
                notes.push(format!(
                    "in the folder {p}, {} file(s) that are not {} left out: {}",
                    names.len(),
                    want.name(),
                    names.join(" ")
                ));
            }
            files.extend(keep.into_iter().map(|(f, _)| f));
            continue;
        }
        let found = sable_core::patterns::resolve(p)?;
        if found.len() == 1 && !std::path::Path::new(&found[0]).exists() {
            return Err(Diag::new(format!("{p}: no such file")));
        }
        let (part, found): (Vec<String>, Vec<String>) = found.into_iter().partition(|f| is_part(f));
        open.extend(part);
        files.extend(found);
    }
    if !open.is_empty() {
        if files.is_empty() {
            return Err(Diag::new(format!(
                "no whole dump file: {} is still being written by a run (NAME.part is renamed NAME when whole)",
                open.join(" ")
            )));
        }
        notes.push(format!(
            "{} file(s) a run is still writing left out (NAME.part is renamed NAME when whole): {}",
            open.len(),
            open.join(" ")
        ));
    }
    Ok((files, notes))
}

/// A file a run is still writing: sable writes every file as `NAME.part` and renames it `NAME`
/// when it is whole (crates/sable-core/src/files.rs).
fn is_part(path: &str) -> bool {
    path.ends_with(".part")
}

/// What a file begins as, gzipped or not, from its first bytes: a `dump custom` (or `dump
/// atom`) file, `ITEM: TIMESTEP`; a `dump xyz` file, a first line holding the atom count; or
/// neither (None: a log, a deck, a restart file).
pub fn sniff(path: &str) -> Option<DumpKind> {
    use std::io::{BufRead, Read};
    let f = std::fs::File::open(path).ok()?;
    let mut r = std::io::BufReader::new(f);
    let gz = r
        .fill_buf()
        .map(|b| b.starts_with(&[0x1f, 0x8b]))
        .unwrap_or(false);
    let mut head = Vec::with_capacity(64);
    let _ = if gz {
        flate2::read::MultiGzDecoder::new(r)
            .take(64)
            .read_to_end(&mut head)
    } else {
        r.take(64).read_to_end(&mut head)
    };
    if head.starts_with(b"ITEM: TIMESTEP") {
        return Some(DumpKind::Custom);
    }
    let first = head.split(|&b| b == b'\n').next()?;
    let count = std::str::from_utf8(first).ok()?.trim();
    (head.contains(&b'\n') && !count.is_empty() && count.parse::<u64>().is_ok())
        .then_some(DumpKind::Xyz)
}

/// Sort key with digit runs compared as numbers (dump_9 before dump_10).
pub fn natural_key(s: &str) -> Vec<(String, u128)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut digits = String::new();
    for c in s.chars() {
        if c.is_ascii_digit() {
            digits.push(c);
        } else {
            if !digits.is_empty() {
                out.push((
                    std::mem::take(&mut text),
                    digits.parse().unwrap_or(u128::MAX),
                ));
                digits.clear();
            }
            text.push(c);
        }
    }
    out.push((text, digits.parse().unwrap_or(0)));
    out
}

/// How to read a run: the box of dumps without one, and whether frames off the grid are kept.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `--box`: xlo xhi ylo yhi zlo zhi
    pub bounds: Option<[f64; 6]>,
    /// `--boundary`: the three words of LAMMPS's boundary command
    pub boundary: Option<[String; 3]>,
    /// `--box-from FILE`
    pub box_from: Option<String>,
    /// `--all-frames`
    pub all_frames: bool,
}

impl LoadOptions {
    pub fn of(a: &Args) -> Result<LoadOptions> {
        let bounds = match a.get("--box") {
            None => None,
            Some(v) => {
                let n: Vec<f64> = v.split_whitespace().filter_map(parse_num).collect();
                if n.len() != 6 || n[1] <= n[0] || n[3] <= n[2] || n[5] <= n[4] {
                    return Err(usage(format!(
                        "--box: expected six numbers XLO XHI YLO YHI ZLO ZHI with each lo below its hi, not '{v}'"
                    )));
                }
                Some([n[0], n[1], n[2], n[3], n[4], n[5]])
            }
        };
        let boundary = match a.get("--boundary") {
            None => None,
            Some(v) => Some(parse_boundary(v).ok_or_else(|| {
                usage(format!(
                    "--boundary: expected three words of p f s m as LAMMPS's boundary command (p p fm), not '{v}'"
                ))
            })?),
        };
        Ok(LoadOptions {
            bounds,
            boundary,
            box_from: a.get("--box-from").map(String::from),
            all_frames: a.has("--all-frames"),
        })
    }
}

fn parse_boundary(v: &str) -> Option<[String; 3]> {
    let w: Vec<&str> = v.split_whitespace().collect();
    let ok = |s: &str| {
        !s.is_empty()
            && s.len() <= 2
            && s.chars().all(|c| "pfsm".contains(c))
            && (s == "p" || !s.contains('p'))
    };
    (w.len() == 3 && w.iter().all(|s| ok(s))).then(|| [w[0].into(), w[1].into(), w[2].into()])
}

/// A box for dumps that have none, and where it came from.
#[derive(Clone, Debug)]
pub struct BoxInfo {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// per dimension as in a dump's BOX BOUNDS: `pp`, `ff`, `fm` ...
    pub boundary: Vec<String>,
    /// one line for the user: the file (and line) it was read from
    pub source: String,
}

impl BoxInfo {
    /// The line every analysis prints for it: `box of the dump xyz: (lo) to (hi), boundary
    /// ..., from SOURCE`.
    pub fn describe(&self) -> String {
        let v = |x: &[f64; 3]| x.map(fmt_g).join(" ");
        format!(
            "box of the dump xyz: ({}) to ({}), boundary {}, from {}",
            v(&self.lo),
            v(&self.hi),
            self.boundary.join(" "),
            self.source
        )
    }
}

/// The note of an analysis given `--box` or `--box-from` for dumps that have their own box.
pub const BOX_NOT_USED: &str = "--box / --box-from not used: the dumps have their own box";

/// `p` -> `pp`, `fm` -> `fm`, `f` -> `ff`: a dump's per-dimension boundary words.
fn dump_boundary(w: &str) -> String {
    match w.len() {
        1 => format!("{w}{w}"),
        _ => w.to_string(),
    }
}

/// The box of dumps without one (dump xyz): `--box`, else `--box-from FILE`, else the log of
/// the run found beside the dump (`log.lammps` in its folder, or one or two folders up, where
/// the deck ran when it dumps into ./dump/).
pub fn find_box(o: &LoadOptions, dump: &str) -> Result<BoxInfo> {
    let with_boundary = |mut b: BoxInfo| {
        if let Some(w) = &o.boundary {
            b.boundary = w.iter().map(|w| dump_boundary(w)).collect();
        }
        b
    };
    if let Some(n) = o.bounds {
        let b = BoxInfo {
            lo: [n[0], n[2], n[4]],
            hi: [n[1], n[3], n[5]],
            boundary: vec!["pp".into(), "pp".into(), "ff".into()],
            source: "--box".into(),
        };
        return Ok(with_boundary(b));
    }
    if let Some(f) = &o.box_from {
        return box_of_file(f).map(with_boundary);
    }
    let dir = std::path::Path::new(dump)
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default();
    let mut tried = Vec::new();
    let mut d = Some(dir.as_path());
    for _ in 0..3 {
        let Some(here) = d else { break };
        let log = if here.as_os_str().is_empty() {
            std::path::PathBuf::from("log.lammps")
        } else {
            here.join("log.lammps")
        };
        if log.is_file() {
            return box_of_file(&log.display().to_string()).map(with_boundary);
        }
        tried.push(log.display().to_string());
        d = here.parent();
    }
    Err(Diag::new(format!(
        "{dump}: a dump xyz has no box, and no log.lammps of its run was found ({}): give --box XLO XHI YLO YHI ZLO ZHI [--boundary p p fm], or --box-from the run's log, data or restart file",
        tried.join(", ")
    )))
}

/// The box of a LAMMPS log (its last `orthogonal box = (...) to (...)` line, and the last
/// `boundary` command echoed before it), data file (`xlo xhi` ... header lines) or sable
/// restart file (docs/restart-format.md).
pub fn box_of_file(path: &str) -> Result<BoxInfo> {
    let bytes = std::fs::read(path).map_err(|e| Diag::new(format!("cannot read {path}: {e}")))?;
    if bytes.starts_with(b"SABLE-RESTART\n") {
        return box_of_restart(path, &bytes);
    }
    let text = String::from_utf8_lossy(&bytes);
    let nums = |s: &str| -> Vec<f64> {
        s.split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',')
            .filter_map(|w| w.parse::<f64>().ok())
            .collect()
    };
    // a log: "Created orthogonal box = (-10 -10 -0.5) to (10 10 200)", read_data's and
    // read_restart's "  orthogonal box = (...) to (...)"
    let mut found: Option<(usize, [f64; 6])> = None;
    let mut boundary: Option<(usize, [String; 3])> = None;
    let mut boundary_at_box = None;
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("boundary") {
            let rest = rest.split('#').next().unwrap_or("");
            if let Some(b) = parse_boundary(rest) {
                boundary = Some((k + 1, b));
            }
        }
        if let Some(i) = t.find("orthogonal box = (") {
            let v = nums(&t[i + "orthogonal box = ".len()..]);
            if v.len() == 6 {
                found = Some((k + 1, [v[0], v[3], v[1], v[4], v[2], v[5]]));
                boundary_at_box = boundary.clone();
            }
        }
    }
    if let Some((line, n)) = found {
        let (bnd, said) = match boundary_at_box {
            Some((bl, b)) => (
                b.iter().map(|w| dump_boundary(w)).collect::<Vec<_>>(),
                format!("boundary {} of line {bl}", b.join(" ")),
            ),
            None => (
                vec!["pp".into(), "pp".into(), "ff".into()],
                "no boundary command in the log: taken as p p f (--boundary to say otherwise)"
                    .to_string(),
            ),
        };
        let shrink = bnd.iter().any(|w| w.contains('s') || w.contains('m'));
        return Ok(BoxInfo {
            lo: [n[0], n[2], n[4]],
            hi: [n[1], n[3], n[5]],
            boundary: bnd,
            source: format!(
                "{path} line {line}; {said}{}",
                if shrink {
                    " (a shrink-wrapped side moves during the run: its bounds are the log's, at that line)"
                } else {
                    ""
                }
            ),
        });
    }
    // a data file: "xlo xhi" header lines
    let mut b = [f64::NAN; 6];
    for line in text.lines().take(200) {
        let w: Vec<&str> = line.split_whitespace().collect();
        for (d, (lo, hi)) in [("xlo", "xhi"), ("ylo", "yhi"), ("zlo", "zhi")]
            .iter()
            .enumerate()
        {
            if w.len() >= 4 && w[2] == *lo && w[3] == *hi {
                if let (Ok(a), Ok(c)) = (w[0].parse::<f64>(), w[1].parse::<f64>()) {
                    b[2 * d] = a;
                    b[2 * d + 1] = c;
                }
            }
        }
    }
    if b.iter().all(|v| v.is_finite()) {
        return Ok(BoxInfo {
            lo: [b[0], b[2], b[4]],
            hi: [b[1], b[3], b[5]],
            // a data file does not say the boundary: the report's
            boundary: vec!["pp".into(), "pp".into(), "ff".into()],
            source: format!("{path} (data file; its boundary is not in it: taken as p p f, --boundary to say otherwise)"),
        });
    }
    Err(Diag::new(format!(
        "{path}: no box in it (expected a LAMMPS log with an 'orthogonal box = (...) to (...)' line, a data file with xlo xhi lines, or a sable restart file)"
    )))
}

/// The boundary and box of a sable restart file's header (docs/restart-format.md, items 1-3),
/// the file checked whole first (magic, version, length, checksum) as `read_restart` checks it.
fn box_of_restart(path: &str, b: &[u8]) -> Result<BoxInfo> {
    let h = sable_core::restart_header::read_header(b)
        .map_err(|e| Diag::new(format!("{path}: {}", e.message)))?;
    let boundary: Vec<String> = h
        .boundary
        .iter()
        .map(|s| format!("{}{}", s[0], s[1]))
        .collect();
    Ok(BoxInfo {
        lo: h.boxlo,
        hi: h.boxhi,
        source: format!(
            "{path} (restart file of step {}; boundary {})",
            h.step,
            boundary.join(" ")
        ),
        boundary,
    })
}

/// Read a run: every snapshot of the files (or patterns), atoms by id, positions unwrapped.
pub fn load(patterns: &[String]) -> Result<Frames> {
    load_with(patterns, &LoadOptions::default())
}

/// Read a run as [`load`], with the box of dumps without one and the step grid of `o`.
pub fn load_with(patterns: &[String], o: &LoadOptions) -> Result<Frames> {
    let (files, folder_notes) = expand_noted(patterns)?;
    if files.is_empty() {
        return Err(Diag::new("no dump file given"));
    }
    // dumps without a box (dump xyz): the box is found once, from the first file
    let first_has_box = match DumpReader::open(&files[0])?.next_snapshot()? {
        Some(s) => s.has_box || s.kind != DumpKind::Xyz,
        None => true,
    };
    let fallback = if first_has_box {
        None
    } else {
        Some(find_box(o, &files[0])?)
    };
    let fb = fallback.as_ref();
    // one task per file: each file is gunzipped and parsed by one thread
    let per_file: Vec<Result<Vec<Raw>>> = files
        .par_iter()
        .map(|f| {
            let mut r = DumpReader::open(f)?;
            let mut v = Vec::new();
            while let Some(s) = r.next_snapshot()? {
                v.push(raw_of(s, fb)?);
            }
            if v.is_empty() {
                return Err(Diag::new(format!("{f}: no snapshot in the file")));
            }
            Ok(v)
        })
        .collect();
    let mut raws = Vec::new();
    for r in per_file {
        raws.extend(r?);
    }
    let mut fr = assemble(raws, o.all_frames)?;
    fr.notes.splice(0..0, folder_notes);
    if fallback.is_none() && (o.bounds.is_some() || o.box_from.is_some()) {
        fr.notes.push(BOX_NOT_USED.into());
    }
    fr.box_source = fallback.map(|b| b.describe());
    Ok(fr)
}

/// The step grid of a series of frames: the most common spacing between successive steps and,
/// on it, the most common phase (step mod spacing), so that a run resumed from a Ctrl-C frame
/// is judged by its regular frames. None (every frame on the grid) unless the spacing is seen
/// at least twice. `steps` in any order.
pub fn step_grid(steps: &[i64]) -> Option<(i64, i64)> {
    let mut sorted = steps.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    if sorted.len() < 3 {
        return None;
    }
    let mut count: HashMap<i64, usize> = HashMap::new();
    for w in sorted.windows(2) {
        *count.entry(w[1] - w[0]).or_insert(0) += 1;
    }
    // the most common spacing; among equals the smallest (a missing frame doubles a spacing)
    let (&d, &n) = count
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))?;
    if n < 2 || d <= 0 {
        return None;
    }
    let mut phase: HashMap<i64, usize> = HashMap::new();
    for s in &sorted {
        *phase.entry(s.rem_euclid(d)).or_insert(0) += 1;
    }
    let r = phase
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
        .map(|(&r, _)| r)?;
    Some((d, r))
}

/// Which frames are on the step grid of the series ([`step_grid`]).
pub fn on_grid(steps: &[i64]) -> Vec<bool> {
    match step_grid(steps) {
        Some((d, r)) => steps.iter().map(|s| s.rem_euclid(d) == r).collect(),
        None => vec![true; steps.len()],
    }
}

/// Which frames of a series, `(file, step)` in step order, are kept: those on its step grid
/// ([`on_grid`]), or every one with `--all-frames`; with the notes (frames off the grid kept)
/// and the warnings (frames left out) naming each one's file and step.
pub fn grid_filter(
    frames: &[(&str, i64)],
    all_frames: bool,
) -> (Vec<bool>, Vec<String>, Vec<String>) {
    let steps: Vec<i64> = frames.iter().map(|f| f.1).collect();
    let on = on_grid(&steps);
    let grid = step_grid(&steps).map_or(0, |g| g.0);
    let (mut notes, mut warnings) = (Vec::new(), Vec::new());
    for (&(file, step), &g) in frames.iter().zip(&on) {
        if g {
            continue;
        }
        if all_frames {
            notes.push(format!(
                "{file} step {step}: off the step grid of the other frames (every {grid} steps), kept (--all-frames)"
            ));
        } else {
            warnings.push(format!(
                "{file} step {step}: left out, off the step grid of the other frames (every {grid} steps): a frame written when a run was interrupted? (--all-frames keeps it)"
            ));
        }
    }
    let keep = on.iter().map(|&g| g || all_frames).collect();
    (keep, notes, warnings)
}

fn assemble(mut raws: Vec<Raw>, all_frames: bool) -> Result<Frames> {
    let mut notes = Vec::new();
    let mut warnings = Vec::new();
    raws.sort_by_key(|r| r.step); // stable: a step written twice keeps its first write first
    let before = raws.len();
    raws.dedup_by_key(|r| r.step);
    if raws.len() < before {
        notes.push(format!(
            "{} snapshot(s) of a step already read were left out (a step written twice: the first write is kept)",
            before - raws.len()
        ));
    }
    // a frame written when the run was interrupted (Ctrl-C writes one last frame of every dump)
    // is off the dumps' step grid: left out, so that no lag or interval mixes it in
    let which: Vec<(&str, i64)> = raws.iter().map(|r| (r.file.as_str(), r.step)).collect();
    let (on, n, w) = grid_filter(&which, all_frames);
    notes.extend(n);
    warnings.extend(w);
    let mut k = 0;
    raws.retain(|_| {
        k += 1;
        on[k - 1]
    });
    // frames with no bead (a pour's first dump): nothing to follow
    let empty = raws.iter().filter(|r| r.ids.is_empty()).count();
    if empty > 0 && empty < raws.len() {
        notes.push(format!(
            "{empty} frame(s) without any bead left out (steps {})",
            raws.iter()
                .filter(|r| r.ids.is_empty())
                .map(|r| r.step.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        raws.retain(|r| !r.ids.is_empty());
    }
    if raws.is_empty() {
        return Err(Diag::new("no frame left to analyse"));
    }
    if raws[0].xyz {
        notes.push(
            "dump xyz has no atom ids: a bead is its rank in each frame (dump xyz is written sorted by id), right while no bead is lost between frames".into(),
        );
    }
    let how = raws[0].how;
    if let Some(r) = raws.iter().find(|r| r.how != how) {
        return Err(Diag::new(format!(
            "{} (step {}): its positions are {}, those of the first frame {}: every frame must have the same columns",
            r.file,
            r.step,
            r.how.short(),
            how.short()
        )));
    }
    let periodic = raws[0].periodic;
    // the atoms present in every frame
    let mut count: HashMap<i64, usize> = HashMap::with_capacity(raws[0].ids.len());
    for r in &raws {
        for &id in &r.ids {
            *count.entry(id).or_insert(0) += 1;
        }
    }
    let nf = raws.len();
    let mut ids: Vec<i64> = count
        .iter()
        .filter(|(_, &c)| c == nf)
        .map(|(&i, _)| i)
        .collect();
    ids.sort_unstable();
    let dup = count.values().any(|&c| c > nf);
    if dup {
        return Err(Diag::new(
            "an atom id appears twice in one snapshot: ids must be unique within a frame",
        ));
    }
    if ids.len() < count.len() {
        notes.push(format!(
            "{} atom(s) missing from some frames (lost, or poured in later) are left out; {} atoms followed",
            count.len() - ids.len(),
            ids.len()
        ));
    }
    if ids.is_empty() {
        return Err(Diag::new("no atom is present in every frame"));
    }
    let index: HashMap<i64, usize> = ids.iter().enumerate().map(|(k, &i)| (i, k)).collect();
    let n = ids.len();
    let mut files = Vec::with_capacity(nf);
    let mut steps = Vec::with_capacity(nf);
    let mut lo = Vec::with_capacity(nf);
    let mut hi = Vec::with_capacity(nf);
    let mut pos: Vec<Vec<[f64; 3]>> = raws
        .par_iter()
        .map(|r| {
            let mut p = vec![[0.0; 3]; n];
            for (k, &id) in r.ids.iter().enumerate() {
                if let Some(&j) = index.get(&id) {
                    p[j] = r.x[k];
                }
            }
            p
        })
        .collect();
    for r in &raws {
        files.push(r.file.clone());
        steps.push(r.step);
        lo.push(r.lo);
        hi.push(r.hi);
    }
    if how == Unwrap::MinimumImage {
        // unwrap frame after frame: the displacement between two frames is taken as its
        // minimum image in each periodic dimension
        for f in 1..nf {
            let (done, rest) = pos.split_at_mut(f);
            let prev = &done[f - 1];
            let cur = &mut rest[0];
            for d in 0..3 {
                if !periodic[d] {
                    continue;
                }
                let l = hi[f][d] - lo[f][d];
                for (c, p) in cur.iter_mut().zip(prev.iter()) {
                    let dx = c[d] - p[d];
                    c[d] -= l * (dx / l).round();
                }
            }
        }
    }
    Ok(Frames {
        files,
        steps,
        ids,
        pos,
        lo,
        hi,
        periodic,
        unwrap: how,
        notes,
        warnings,
        box_source: None,
    })
}

impl Frames {
    pub fn len(&self) -> usize {
        self.steps.len()
    }
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
    pub fn natoms(&self) -> usize {
        self.ids.len()
    }
    /// The frame of a step.
    pub fn frame_of(&self, step: i64) -> Option<usize> {
        self.steps.binary_search(&step).ok()
    }
    /// The steps between dumps when they are evenly spaced.
    pub fn interval(&self) -> Option<i64> {
        if self.steps.len() < 2 {
            return None;
        }
        let d = self.steps[1] - self.steps[0];
        if d > 0 && self.steps.windows(2).all(|w| w[1] - w[0] == d) {
            Some(d)
        } else {
            None
        }
    }
    /// Position of atom `i` in frame `f`, wrapped back into the box (for layers and slices).
    pub fn wrapped(&self, f: usize, i: usize) -> [f64; 3] {
        let mut p = self.pos[f][i];
        for d in 0..3 {
            if self.periodic[d] {
                let l = self.hi[f][d] - self.lo[f][d];
                p[d] -= l * ((p[d] - self.lo[f][d]) / l).floor();
            }
        }
        p
    }
    /// A one-line description for the outputs.
    pub fn summary(&self) -> String {
        format!(
            "{} frames (steps {}..{}) of {} atoms from {} file(s); positions {}",
            self.len(),
            self.steps[0],
            self.steps[self.len() - 1],
            self.natoms(),
            self.files.len().min(
                self.files
                    .iter()
                    .collect::<std::collections::BTreeSet<_>>()
                    .len()
            ),
            self.unwrap.describe()
        )
    }
}

/// Build frames from positions in memory (for tests and synthetic data): `steps`, per frame
/// per atom positions already unwrapped, one box for all frames.
pub fn from_positions(
    steps: Vec<i64>,
    pos: Vec<Vec<[f64; 3]>>,
    lo: [f64; 3],
    hi: [f64; 3],
    periodic: [bool; 3],
) -> Frames {
    let n = pos.first().map(|p| p.len()).unwrap_or(0);
    let nf = steps.len();
    Frames {
        files: vec!["<memory>".into(); nf],
        steps,
        ids: (1..=n as i64).collect(),
        pos,
        lo: vec![lo; nf],
        hi: vec![hi; nf],
        periodic,
        unwrap: Unwrap::Unwrapped,
        notes: Vec::new(),
        warnings: Vec::new(),
        box_source: None,
    }
}

// ---------------------------------------------------------------------------------------------
// The command lines of the analyses: options with values, flags, and the dumps of one or several
// runs (`--run LABEL DUMP...` groups, each label like `A=1,T=10`).

/// One run on the command line: its label and the dump files or patterns.
#[derive(Clone, Debug, Default)]
pub struct RunArg {
    pub label: Option<String>,
    pub patterns: Vec<String>,
}

impl RunArg {
    /// `KEY=VALUE` of the label (`A=1,T=10`), as a finite number (`A=nan` and `A=inf` are
    /// none: a scaling cannot place them).
    pub fn param(&self, key: &str) -> Option<f64> {
        self.label.as_ref()?.split([',', ' ']).find_map(|kv| {
            let (k, v) = kv.split_once('=')?;
            if k.trim() == key {
                parse_num(v)
            } else {
                None
            }
        })
    }
    /// The run's name in tables and legends: its label, else the dumps' file name without
    /// its extension and step (`dump_vib_*.gz` and `dump_vib_6300.gz` give `dump_vib`), with
    /// the folder when the file name says nothing more (`vib_A1/dump`).
    pub fn name(&self, k: usize) -> String {
        if let Some(l) = &self.label {
            return l.clone();
        }
        let stem = self
            .patterns
            .first()
            .map(|p| file_stem(p))
            .unwrap_or_default();
        if stem.is_empty() {
            format!("run {}", k + 1)
        } else {
            stem
        }
    }
}

/// A dump's name without folder, `.gz`, extension and trailing step or `*`.
pub fn file_stem(p: &str) -> String {
    let path = std::path::Path::new(p.trim_end_matches('/'));
    let name = path
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    let mut n = name.trim_end_matches(".gz").to_string();
    if let Some((head, ext)) = n.rsplit_once('.') {
        if !head.is_empty() && !ext.is_empty() && ext.chars().all(|c| c.is_ascii_alphabetic()) {
            n = head.to_string();
        }
    }
    let n = n
        .trim_end_matches(|c: char| c.is_ascii_digit() || c == '*')
        .trim_end_matches(['_', '.', '-'])
        .to_string();
    if n.is_empty() {
        // dump/0001.gz: the folder's name
        return path
            .parent()
            .and_then(|d| d.file_name())
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_default();
    }
    n
}

/// A parsed command line.
#[derive(Debug, Default)]
pub struct Args {
    /// options with a value, by long name (`--fit`), in the order of the command's declaration
    pub opts: Vec<(String, String)>,
    pub flags: Vec<String>,
    pub runs: Vec<RunArg>,
    /// positional words (for analyses that take other things than dumps, like bead ids)
    pub words: Vec<String>,
}

impl Args {
    pub fn has(&self, flag: &str) -> bool {
        self.flags.iter().any(|f| f == flag)
    }
    pub fn get(&self, opt: &str) -> Option<&str> {
        self.opts
            .iter()
            .find(|(k, _)| k == opt)
            .map(|(_, v)| v.as_str())
    }
    /// A number option (a bad one is a bad command line: [`usage`]).
    pub fn num(&self, opt: &str, default: f64) -> Result<f64> {
        match self.get(opt) {
            None => Ok(default),
            Some(v) => {
                parse_num(v).ok_or_else(|| usage(format!("{opt}: expected a number, not '{v}'")))
            }
        }
    }
    pub fn opt_num(&self, opt: &str) -> Result<Option<f64>> {
        match self.get(opt) {
            None => Ok(None),
            Some(_) => self.num(opt, 0.0).map(Some),
        }
    }
    /// A number option that must be above zero.
    pub fn positive(&self, opt: &str, default: f64) -> Result<f64> {
        let x = self.num(opt, default)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(usage(format!(
                "{opt}: expected a positive number, not '{}'",
                self.get(opt).unwrap_or_default()
            )))
        }
    }
    /// The output folder (`--out`, else `default`). It is made when the first output is
    /// written ([`super::plot::write_csv`], [`super::plot::figure`]), so that a failed analysis
    /// leaves no empty folder behind.
    pub fn out_path(&self, default: &str) -> std::path::PathBuf {
        std::path::PathBuf::from(self.get("--out").unwrap_or(default))
    }
    /// The one run of an analysis that takes one.
    pub fn one_run(&self, who: &str) -> Result<&RunArg> {
        match self.runs.as_slice() {
            [r] => Ok(r),
            [] => Err(usage("no dump given")),
            _ => Err(usage(format!(
                "sable analyze {who} reads the dumps of one run (one --run, or the dumps alone)"
            ))),
        }
    }
}

/// `--diameter D` (1 by default): the bead diameter, the unit of every length the analyses
/// write ([`Frames::in_diameters`]).
pub fn diameter(a: &Args) -> Result<f64> {
    a.positive("--diameter", 1.0)
}

impl Frames {
    /// Every position and box in units of the bead diameter `d`: the analyses write lengths in
    /// diameters, as the report's figures are (its decks set D = 1, where this changes nothing).
    pub fn in_diameters(&mut self, d: f64) {
        if d == 1.0 {
            return;
        }
        for f in self.pos.iter_mut() {
            for p in f.iter_mut() {
                *p = p.map(|v| v / d);
            }
        }
        for b in self.lo.iter_mut().chain(self.hi.iter_mut()) {
            *b = b.map(|v| v / d);
        }
    }
}

/// The help of an error that is a bad command line: [`entry`] exits with status 2 for it, as
/// clap does for its own errors, and points to the analysis' `--help`.
const USAGE: &str = "\u{1}usage";

/// A bad command line (a bad option value, a missing dump): exit status 2.
pub fn usage(message: impl Into<String>) -> Diag {
    Diag::new(message).help(USAGE)
}

/// Print what the user should know of a run's frames: the summary, the box of dumps without
/// one (standard output), notes, and frames left out (standard error, as warnings).
pub fn tell(who: &str, prefix: &str, fr: &Frames) {
    println!("{prefix}{}", fr.summary());
    if let Some(b) = &fr.box_source {
        println!("{prefix}{b}");
    }
    for n in &fr.notes {
        println!("{prefix}note: {n}");
    }
    for w in &fr.warnings {
        eprintln!("sable analyze {who}: warning: {w}");
    }
}

pub fn parse_num(v: &str) -> Option<f64> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// `A:B` as two numbers (either may be empty: None), A not above B.
pub fn parse_range(v: &str, opt: &str) -> Result<(Option<f64>, Option<f64>)> {
    let (a, b) = v
        .split_once(':')
        .ok_or_else(|| usage(format!("{opt}: expected a range A:B, not '{v}'")))?;
    let p = |s: &str| -> Result<Option<f64>> {
        if s.trim().is_empty() {
            Ok(None)
        } else {
            parse_num(s)
                .map(Some)
                .ok_or_else(|| usage(format!("{opt}: '{s}' in '{v}' is not a number")))
        }
    };
    let (a, b) = (p(a)?, p(b)?);
    if let (Some(x), Some(y)) = (a, b) {
        if x > y {
            return Err(usage(format!(
                "{opt}: the range '{v}' runs backwards: expected A:B with A <= B"
            )));
        }
    }
    Ok((a, b))
}

/// The layers of `--layers`: `all` (the whole pile, None), `each`, `N`, `A:B`, `A,B,C`.
#[derive(Clone, Debug, PartialEq)]
pub enum Layers {
    All,
    Each,
    List(Vec<i64>),
}

pub fn parse_layers(v: &str) -> Result<Layers> {
    let bad = || {
        usage(format!(
            "--layers: expected all, each, a layer N (1 at the floor), a range A:B or a list A,B,C, not '{v}'"
        ))
    };
    match v {
        "all" => return Ok(Layers::All),
        "each" => return Ok(Layers::Each),
        _ => {}
    }
    let mut out = Vec::new();
    for part in v.split(',') {
        if let Some((a, b)) = part.split_once(':') {
            let a: i64 = a.trim().parse().map_err(|_| bad())?;
            let b: i64 = b.trim().parse().map_err(|_| bad())?;
            if a < 1 || b < a {
                return Err(bad());
            }
            if b > 100_000 {
                return Err(bad());
            }
            out.extend(a..=b);
        } else {
            let n: i64 = part.trim().parse().map_err(|_| bad())?;
            if !(1..=100_000).contains(&n) {
                return Err(bad());
            }
            out.push(n);
        }
    }
    Ok(Layers::List(out))
}

/// The layer of a height (eq. 5.14's layers: thickness one diameter, 1 at the floor).
pub fn layer_of(z: f64, floor: f64, diameter: f64) -> i64 {
    ((z - floor) / diameter).floor() as i64 + 1
}

/// The entry point of an analysis: its command line parsed by `cmd` (`--help` prints the help
/// and gives 0, a bad command line 2), then `run`; an error of `run` is reported as [`fail`]
/// does (1, or 2 for a bad option value: [`usage`]), and an output folder it made and left
/// empty is removed.
pub fn entry(
    cmd: clap::Command,
    default_out: &str,
    args: &[String],
    run: fn(&Args) -> Result<()>,
) -> i32 {
    let who = cmd.get_name().to_string();
    let a = match super::cli::parse(&cmd, args) {
        Ok(Some(a)) => a,
        Ok(None) => return 0,
        Err(code) => return code,
    };
    let out = a.out_path(default_out);
    let existed = out.exists();
    match run(&a) {
        Ok(()) => 0,
        Err(e) => {
            if !existed && out.is_dir() {
                // only an empty folder: what the failed run wrote is kept
                let _ = std::fs::remove_dir(&out);
            }
            fail(&who, e)
        }
    }
}

/// Report an analysis' error on standard error; the exit status: 2 for a bad command line
/// ([`usage`], with a pointer to the analysis' `--help`), 1 otherwise.
pub fn fail(who: &str, mut e: Diag) -> i32 {
    let bad_line = e.help.as_deref() == Some(USAGE);
    if bad_line {
        e.help = Some(format!("sable analyze {who} --help"));
    }
    eprintln!("sable analyze {who}: {e}");
    if bad_line {
        2
    } else {
        1
    }
}

/// The clock of a run: the timestep and the steps of one vibration period. The report expresses
/// every time in periods (§5.4.2: "Nous avons décidé d'exprimer le temps en nombre de période").
#[derive(Clone, Copy, Debug)]
pub struct Clock {
    pub dt: f64,
    pub period_steps: f64,
    /// how the period was found, for the outputs
    pub from_dump_interval: bool,
}

impl Clock {
    /// From `--timestep` (default the report's 0.001) and `--period T` (in time units; default:
    /// the interval between dumps, since the report dumps once per period).
    pub fn of(a: &Args, f: &Frames) -> Result<Clock> {
        Clock::of_steps(a, &f.steps)
    }

    /// [`Clock::of`] for the steps of a series of snapshots (in any order). The interval
    /// between dumps is the spacing of their step grid ([`step_grid`]), so that a frame off the
    /// grid kept by `--all-frames` (a Ctrl-C frame 937 steps after the first) does not set it;
    /// without a grid (too few frames) the dumps' even spacing, else the largest spacing (a
    /// frame written between two regular ones splits a spacing in two), said as a guess.
    pub fn of_steps(a: &Args, steps: &[i64]) -> Result<Clock> {
        let dt = a.positive("--timestep", 0.001)?;
        let period = match a.opt_num("--period")? {
            Some(t) if t <= 0.0 => {
                return Err(usage(format!(
                    "--period: expected a positive time, not '{}'",
                    a.get("--period").unwrap_or_default()
                )))
            }
            t => t,
        };
        Ok(Clock::new(dt, period, steps))
    }

    /// The clock of timestep `dt` and period `period` (time units), else the interval between
    /// the dumps of `steps` ([`Clock::of_steps`]).
    pub fn new(dt: f64, period: Option<f64>, steps: &[i64]) -> Clock {
        if let Some(t) = period {
            return Clock {
                dt,
                period_steps: t / dt,
                from_dump_interval: false,
            };
        }
        let mut sorted = steps.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        let spacing = step_grid(&sorted)
            .map(|g| g.0)
            .or_else(|| sorted.windows(2).map(|w| w[1] - w[0]).max())
            .filter(|&d| d > 0)
            .unwrap_or(1);
        Clock {
            dt,
            period_steps: spacing as f64,
            from_dump_interval: true,
        }
    }
    /// The period in time units.
    pub fn period(&self) -> f64 {
        self.period_steps * self.dt
    }
    /// A step as periods since `step0`.
    pub fn periods(&self, step: i64, step0: i64) -> f64 {
        (step - step0) as f64 / self.period_steps
    }
    pub fn describe(&self) -> String {
        format!(
            "period T = {} ({} steps of dt = {}){}",
            fmt_g(self.period()),
            fmt_g(self.period_steps),
            fmt_g(self.dt),
            if self.from_dump_interval {
                ", taken as the interval between dumps (the spacing of their step grid, or their largest spacing when they have none: the report dumps once per period; --period T to say otherwise)"
            } else {
                ""
            }
        )
    }
}

/// A number in the shortest of plain and exponent forms, 6 significant digits, trailing zeros
/// trimmed (`0.125`, `7.7636e-4`, `1e7`).
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let trim = |s: &str| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (6 - (a.log10().floor() as i32 + 1)).max(0) as usize;
        trim(&format!("{x:.digits$}"))
    } else {
        let e = format!("{x:.5e}");
        let (m, p) = e.split_once('e').unwrap_or((&e, "0"));
        format!("{}e{p}", trim(m))
    }
}
