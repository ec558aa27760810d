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
use crate::io::dump_read::{DumpReader, Snapshot};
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
}

/// One frame as read: step, box, and (id, position, image) per atom.
struct Raw {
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

fn raw_of(s: Snapshot) -> Result<Raw> {
    if !s.has_box {
        return Err(Diag::new(format!(
            "{}:{}: the snapshot has no orthogonal box (a dump xyz or a general triclinic box): the analyses need the box of a dump custom",
            s.path, s.line
        )));
    }
    if s.tilt.is_some() {
        return Err(Diag::new(format!(
            "{}:{}: a triclinic box: the analyses handle orthogonal boxes only",
            s.path, s.line
        )));
    }
    let idc = s.numeric_col("id").ok_or_else(|| {
        Diag::new(format!(
            "{}:{}: the snapshot has no 'id' column: beads are followed from frame to frame by their id (dump custom ... id x y z)",
            s.path, s.line
        ))
    })?;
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
        let id = s.value(r, idc);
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

/// The files of the arguments (files or patterns with `*`), in the order given.
pub fn expand(patterns: &[String]) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for p in patterns {
        files.extend(crate::tools::compare::resolve(p)?);
    }
    Ok(files)
}

/// Read a run: every snapshot of the files (or patterns), atoms by id, positions unwrapped.
pub fn load(patterns: &[String]) -> Result<Frames> {
    let files = expand(patterns)?;
    if files.is_empty() {
        return Err(Diag::new("no dump file given"));
    }
    // one task per file: each file is gunzipped and parsed by one thread
    let per_file: Vec<Result<Vec<Raw>>> = files
        .par_iter()
        .map(|f| {
            let mut r = DumpReader::open(f)?;
            let mut v = Vec::new();
            while let Some(s) = r.next_snapshot()? {
                v.push(raw_of(s)?);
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
    assemble(raws)
}

fn assemble(mut raws: Vec<Raw>) -> Result<Frames> {
    let mut notes = Vec::new();
    raws.sort_by_key(|r| r.step); // stable: a step written twice keeps its first write first
    let before = raws.len();
    raws.dedup_by_key(|r| r.step);
    if raws.len() < before {
        notes.push(format!(
            "{} snapshot(s) of a step already read were left out (a step written twice: the first write is kept)",
            before - raws.len()
        ));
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
    pub fn name(&self, k: usize) -> String {
        self.label.clone().unwrap_or_else(|| {
            if k == 0 {
                "run".into()
            } else {
                format!("run{}", k + 1)
            }
        })
    }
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
    /// Parse `args`: `valued` options take the next word, `flags` none; `--run LABEL` starts a
    /// new run; other words are dumps (or, with `words_first`, the leading numbers are words).
    pub fn parse(args: &[String], valued: &[&str], flags: &[&str], who: &str) -> Result<Args> {
        let mut a = Args::default();
        let mut cur = RunArg::default();
        let mut i = 0;
        while i < args.len() {
            let w = args[i].as_str();
            if w == "--run" {
                let label = args.get(i + 1).ok_or_else(|| {
                    Diag::new(format!(
                        "sable analyze {who}: --run needs a label (like A=1,T=10) and then the dumps of that run"
                    ))
                })?;
                if !cur.patterns.is_empty() || cur.label.is_some() {
                    a.runs.push(std::mem::take(&mut cur));
                }
                cur.label = Some(label.clone());
                i += 2;
                continue;
            }
            if let Some(opt) = w.strip_prefix("--") {
                let (name, inline) = match opt.split_once('=') {
                    Some((n, v)) => (n, Some(v.to_string())),
                    None => (opt, None),
                };
                let full = format!("--{name}");
                if valued.contains(&full.as_str()) {
                    let v = match inline {
                        Some(v) => v,
                        None => {
                            i += 1;
                            args.get(i).cloned().ok_or_else(|| {
                                Diag::new(format!("sable analyze {who}: {full} needs a value"))
                            })?
                        }
                    };
                    a.opts.insert(full, v);
                } else if flags.contains(&full.as_str()) {
                    a.flags.push(full);
                } else {
                    let all: Vec<&str> = valued
                        .iter()
                        .chain(flags.iter())
                        .copied()
                        .chain(["--run", "--help"])
                        .collect();
                    let near = crate::error::closest(&full, all.iter().copied());
                    return Err(Diag::new(format!(
                        "sable analyze {who}: unknown option '{full}'{} (sable analyze {who} --help)",
                        near.map(|n| format!(" (did you mean '{n}'?)"))
                            .unwrap_or_default()
                    )));
                }
            } else {
                cur.patterns.push(w.to_string());
            }
            i += 1;
        }
        if !cur.patterns.is_empty() || cur.label.is_some() {
            a.runs.push(cur);
        }
        for (k, r) in a.runs.iter().enumerate() {
            if r.patterns.is_empty() {
                return Err(Diag::new(format!(
                    "sable analyze {who}: the run '{}' has no dump file",
                    r.name(k)
                )));
            }
        }
        Ok(a)
    }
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
    /// The output folder (created).
    pub fn out_dir(&self, default: &str) -> Result<std::path::PathBuf> {
        let d = std::path::PathBuf::from(self.get("--out").unwrap_or(default));
        std::fs::create_dir_all(&d).map_err(|e| {
            Diag::new(format!(
                "cannot create the output folder {}: {e}",
                d.display()
            ))
        })?;
        Ok(d)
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

/// Print a diagnostic and give the exit status of bad input.
/// The entry point of an analysis: `--help` prints `help`, else `run`, an error is reported as
/// [`fail`] does.
pub fn entry(who: &str, help: &str, args: &[String], run: fn(&[String]) -> Result<()>) -> i32 {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{help}");
        return 0;
    }
    match run(args) {
        Ok(()) => 0,
        Err(e) => fail(who, e),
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
