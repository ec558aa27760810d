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

use crate::error::{Diag, Result};
use crate::io::dump_read::{DumpKind, DumpReader, Snapshot};
use rayon::prelude::*;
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

/// [`expand`], and notes on the files of folders left out: a folder of the report's run holds
/// the `dump custom` frames and the deck's `dump xyz` (xyz_vib.gz) side by side; its `dump
/// custom` files are read, the others (dump xyz, logs, restart files) named and left out. A
/// folder of `dump xyz` files only is read whole.
pub fn expand_noted(patterns: &[String]) -> Result<(Vec<String>, Vec<String>)> {
    let mut files = Vec::new();
    let mut notes = Vec::new();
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
            let custom: Vec<String> = v.iter().filter(|f| starts_custom(f)).cloned().collect();
            if !custom.is_empty() && custom.len() < v.len() {
                let left: Vec<&str> = v
                    .iter()
                    .filter(|f| !custom.contains(f))
                    .map(|f| f.as_str())
                    .collect();
                notes.push(format!(
                    "in the folder {p}, {} file(s) that are not dump custom left out: {}",
                    left.len(),
                    left.join(" ")
                ));
                v = custom;
            }
            if v.is_empty() {
                return Err(Diag::new(format!("the folder {p} has no file")));
            }
            files.extend(v);
            continue;
        }
        let found = crate::tools::compare::resolve(p)?;
        if found.len() == 1 && !std::path::Path::new(&found[0]).exists() {
            return Err(Diag::new(format!("{p}: no such file")));
        }
        files.extend(found);
    }
    Ok((files, notes))
}

/// Whether a file begins as a `dump custom` (or `dump atom`) file does, `ITEM: TIMESTEP`,
/// gzipped or not: its first bytes only are read.
fn starts_custom(path: &str) -> bool {
    use std::io::{BufRead, Read};
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut r = std::io::BufReader::new(f);
    let gz = r
        .fill_buf()
        .map(|b| b.starts_with(&[0x1f, 0x8b]))
        .unwrap_or(false);
    let mut head = Vec::with_capacity(14);
    let _ = if gz {
        flate2::read::MultiGzDecoder::new(r)
            .take(14)
            .read_to_end(&mut head)
    } else {
        r.take(14).read_to_end(&mut head)
    };
    head.starts_with(b"ITEM: TIMESTEP")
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
                    return Err(Diag::new(format!(
                        "--box: expected six numbers XLO XHI YLO YHI ZLO ZHI with each lo below its hi, not '{v}'"
                    )));
                }
                Some([n[0], n[1], n[2], n[3], n[4], n[5]])
            }
        };
        let boundary = match a.get("--boundary") {
            None => None,
            Some(v) => Some(parse_boundary(v).ok_or_else(|| {
                Diag::new(format!(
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

/// The boundary and box of a sable restart file's header (docs/restart-format.md, items 1-3).
fn box_of_restart(path: &str, b: &[u8]) -> Result<BoxInfo> {
    let bad = || {
        Diag::new(format!(
            "{path}: a damaged sable restart file (its header is cut)"
        ))
    };
    let mut at = 14 + 4 + 8;
    let mut take = |n: usize| -> Result<&[u8]> {
        let s = b.get(at..at + n).ok_or_else(bad)?;
        at += n;
        Ok(s)
    };
    for _ in 0..3 {
        let len = u64::from_le_bytes(take(8)?.try_into().map_err(|_| bad())?) as usize;
        if len > 1 << 20 {
            return Err(bad());
        }
        take(len)?;
    }
    take(8)?;
    let letters: Vec<char> = take(6)?.iter().map(|&c| c as char).collect();
    let mut f = [0.0; 6];
    for v in f.iter_mut() {
        *v = f64::from_le_bytes(take(8)?.try_into().map_err(|_| bad())?);
    }
    let boundary: Vec<String> = (0..3)
        .map(|d| format!("{}{}", letters[2 * d], letters[2 * d + 1]))
        .collect();
    Ok(BoxInfo {
        lo: [f[0], f[1], f[2]],
        hi: [f[3], f[4], f[5]],
        source: format!("{path} (restart file; boundary {})", boundary.join(" ")),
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
        fr.notes
            .push("--box / --box-from not used: the dumps have their own box".into());
    }
    fr.box_source = fallback.map(|b| {
        format!(
            "box of the dump xyz: ({} {} {}) to ({} {} {}), boundary {}, from {}",
            fmt_g(b.lo[0]),
            fmt_g(b.lo[1]),
            fmt_g(b.lo[2]),
            fmt_g(b.hi[0]),
            fmt_g(b.hi[1]),
            fmt_g(b.hi[2]),
            b.boundary.join(" "),
            b.source
        )
    });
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
    let steps: Vec<i64> = raws.iter().map(|r| r.step).collect();
    let on = on_grid(&steps);
    if on.iter().any(|&g| !g) {
        let grid = step_grid(&steps).map_or(0, |g| g.0);
        let mut kept = Vec::with_capacity(raws.len());
        for (k, r) in raws.into_iter().enumerate() {
            if !on[k] {
                if all_frames {
                    notes.push(format!(
                        "{} step {}: off the step grid of the other frames (every {grid} steps), kept (--all-frames)",
                        r.file, r.step
                    ));
                    kept.push(r);
                } else {
                    warnings.push(format!(
                        "{} step {}: left out, off the step grid of the other frames (every {grid} steps): a frame written when a run was interrupted? (--all-frames keeps it)",
                        r.file, r.step
                    ));
                }
            } else {
                kept.push(r);
            }
        }
        raws = kept;
    }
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
    /// `KEY=VALUE` of the label (`A=1,T=10`), as a number.
    pub fn param(&self, key: &str) -> Option<f64> {
        self.label.as_ref()?.split([',', ' ']).find_map(|kv| {
            let (k, v) = kv.split_once('=')?;
            if k.trim() == key {
                v.trim().parse().ok()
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
    pub opts: HashMap<String, String>,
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
        self.opts.get(opt).map(|s| s.as_str())
    }
    /// A number option.
    pub fn num(&self, opt: &str, default: f64) -> Result<f64> {
        match self.get(opt) {
            None => Ok(default),
            Some(v) => parse_num(v)
                .ok_or_else(|| Diag::new(format!("{opt}: expected a number, not '{v}'"))),
        }
    }
    pub fn opt_num(&self, opt: &str) -> Result<Option<f64>> {
        match self.get(opt) {
            None => Ok(None),
            Some(_) => self.num(opt, 0.0).map(Some),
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
            [] => Err(Diag::new(format!(
                "no dump given (sable analyze {who} --help)"
            ))),
            _ => Err(Diag::new(format!(
                "give the dumps of one run (sable analyze {who} --help)"
            ))),
        }
    }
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

/// `A:B` as two numbers (either may be empty: None).
pub fn parse_range(v: &str, opt: &str) -> Result<(Option<f64>, Option<f64>)> {
    let (a, b) = v
        .split_once(':')
        .ok_or_else(|| Diag::new(format!("{opt}: expected a range A:B, not '{v}'")))?;
    let p = |s: &str| -> Result<Option<f64>> {
        if s.trim().is_empty() {
            Ok(None)
        } else {
            parse_num(s)
                .map(Some)
                .ok_or_else(|| Diag::new(format!("{opt}: '{s}' in '{v}' is not a number")))
        }
    };
    Ok((p(a)?, p(b)?))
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
        Diag::new(format!(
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
/// does (1), and an output folder it made and left empty is removed.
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

pub fn fail(who: &str, e: Diag) -> i32 {
    eprintln!("sable analyze {who}: {e}");
    1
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
        let dt = a.num("--timestep", 0.001)?;
        if dt <= 0.0 {
            return Err(Diag::new("--timestep must be positive"));
        }
        match a.opt_num("--period")? {
            Some(t) if t > 0.0 => Ok(Clock {
                dt,
                period_steps: t / dt,
                from_dump_interval: false,
            }),
            Some(_) => Err(Diag::new("--period must be positive")),
            None => {
                let iv = f
                    .interval()
                    .or_else(|| (f.len() >= 2).then(|| f.steps[1] - f.steps[0]));
                match iv {
                    Some(iv) if iv > 0 => Ok(Clock {
                        dt,
                        period_steps: iv as f64,
                        from_dump_interval: true,
                    }),
                    _ => Ok(Clock {
                        dt,
                        period_steps: 1.0,
                        from_dump_interval: true,
                    }),
                }
            }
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
            self.dt,
            if self.from_dump_interval {
                ", taken as the interval between dumps (the report dumps once per period; --period T to say otherwise)"
            } else {
                ""
            }
        )
    }
}

/// A number in the shortest of plain and exponent forms, 6 significant digits.
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let s = format!("{:.6}", x);
        let digits = 6 - (a.log10().floor() as i32 + 1);
        let s = if digits >= 0 {
            format!("{:.*}", digits.max(0) as usize, x)
        } else {
            s
        };
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{:.5e}", x)
    }
}
