//! `sable analyze voronoi`: the Voronoi volume of each bead (report §5.2, figures 5.8 and 5.9).
//!
//! Cells come from voro++ (through the voro_rs crate), the library LAMMPS's
//! `compute voronoi/atom` uses: a container periodic where the dump's box is periodic (x and y
//! of the report's box), bounded by planes elsewhere (z: the floor and the top). Beads near the
//! floor and the free surface are left out (their cells are cut by the container), the volumes
//! are normalised as Aste does, u = (V − Vmin)/(⟨V⟩ − Vmin), and the k-gamma of Aste and the
//! gamma law of eq. 5.7 are fitted (maximum likelihood and least squares on the histogram).
//! Outputs: per-bead table, histogram with the fitted densities, summary, PNG and SVG figures.

pub mod gamma;
mod plot;

use crate::plot::num;
use gamma::Estimate;
use sable_core::dump_read::{DumpKind, DumpReader, Snapshot};
use sable_core::error::{Diag, Result};
use std::io::Write;
use voro_rs::prelude::*;

/// One line of help for `sable analyze`.
pub const ABOUT: &str = "Voronoi volume of each bead, Aste's u, gamma fits (eq. 5.7, fig. 5.8-5.9)";

/// The smallest Voronoi cell of equal spheres of diameter D, in D³: the regular dodecahedron
/// whose inscribed sphere is the bead (Aste): (15 + 7√5)/4 a³ with the inradius
/// a/2 √((25 + 11√5)/10) = D/2. About 0.6938.
pub fn vmin_dodecahedron() -> f64 {
    let s5 = 5f64.sqrt();
    let a = 1.0 / ((25.0 + 11.0 * s5) / 10.0).sqrt(); // edge for D = 1
    (15.0 + 7.0 * s5) / 4.0 * a * a * a
}

/// The command line of `sable analyze voronoi`.
pub fn command() -> clap::Command {
    use super::cli::{flag, opt};
    let c = super::cli::dumps_command(
        "voronoi",
        "The Voronoi volume of each bead (voro++, as LAMMPS's compute voronoi/atom), periodic \
         where the dump's box is periodic; Aste's u = (V - Vmin)/(<V> - Vmin); fits of the \
         k-gamma of Aste P(u) = k^k/G(k) u^(k-1) e^(-ku) and of the gamma law of the report \
         (eq. 5.7) f(u) = u^(a-1) e^(-u/b) / (b^a G(a)).",
        "voronoi",
        "A FOLDER stands for the dump files in it, as for every analysis. The snapshots of a \
series are taken in step order, those off the dumps' step grid left out (--all-frames), then \
selected by --from/--to (periods) or --from-step/--to-step, then one in --every.

Outputs in DIR: cells.csv (series, step, id, z, V, u, kept), histogram.csv (densities and \
fitted laws), summary.csv (per series: beads kept, <V>, Vmin, fits with their standard \
errors), voronoi.png and voronoi.svg; the summary is also printed.

Examples:
  sable analyze voronoi 'dump/dump_vib_*.gz' --from 10 --every 10
  sable analyze voronoi --run 'A = 1' A1/dump --run 'A = 2' A2/dump",
    )
    .arg(opt(
        "diameter",
        "D",
        "bead diameter, in the dump's length unit [default: from a radius or diameter column, \
         else 1]",
    ))
    .arg(super::cli::floor_arg());
    super::cli::runs_args(super::cli::time_args(c))
        .arg(opt(
            "vmin",
            "V",
            "Vmin in D^3 [default: 0.6938, the regular dodecahedron of Aste]",
        ))
        .arg(opt(
            "bottom",
            "H",
            "leave out beads less than H diameters above the floor [default: 10]",
        ))
        .arg(opt(
            "top",
            "H",
            "leave out beads less than H diameters below the free surface [default: 3]",
        ))
        .arg(opt(
            "surface",
            "Z",
            "free surface height [default: mean z of the highest Lx*Ly/D^2 beads + D/2]",
        ))
        .arg(flag("all", "keep every bead (no layer left out)"))
        .arg(opt(
            "walls",
            "beads|box",
            "non-periodic bounds of the container: planes tangent to the outermost beads \
             (default), or the dump's box (as LAMMPS's compute voronoi/atom)",
        ))
        .arg(flag(
            "radical",
            "radical (Laguerre) tessellation with the beads' radii (needs a radius or diameter \
             column)",
        ))
        .arg(opt(
            "from",
            "P",
            "skip snapshots before period P from the first one (as displacement's --from)",
        ))
        .arg(opt(
            "to",
            "P",
            "skip snapshots after period P from the first one",
        ))
        .arg(opt("from-step", "STEP", "skip snapshots before this step"))
        .arg(opt("to-step", "STEP", "skip snapshots after this step"))
        .arg(opt(
            "every",
            "N",
            "keep one snapshot in N, in step order (after --from/--to)",
        ))
        .arg(opt("bins", "N", "histogram bins [default: 60]"))
        .arg(opt("umax", "U", "histogram range 0..U [default: 3]"))
        .arg(flag(
            "series",
            "each DUMP or FOLDER argument is its own series (figure 5.9), as --run LABEL \
             DUMP... for each; otherwise all snapshots are pooled into one",
        ))
        .arg(opt(
            "labels",
            "A,B,...",
            "with --series, the labels of the series [default: the file or folder names]",
        ))
        .arg(flag(
            "no-cells",
            "do not write the per-bead table cells.csv",
        ))
        .arg(opt(
            "font",
            "FILE",
            "TrueType font for the figures' text [default: DejaVuSans if found]",
        ))
}

/// Bounds of the container along a non-periodic dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Walls {
    /// planes tangent to the outermost beads (min − r, max + r)
    Beads,
    /// the dump's box bounds, as LAMMPS's compute voronoi/atom
    Box,
}

#[derive(Clone, Debug)]
struct Options {
    out: String,
    diameter: Option<f64>,
    vmin: f64,
    bottom: f64,
    top: f64,
    /// in the dump's unit, 0 by default as for every analysis
    floor: f64,
    surface: Option<f64>,
    all: bool,
    walls: Walls,
    radical: bool,
    /// --from/--to in periods from the first snapshot, --from-step/--to-step in steps
    from: Option<f64>,
    to: Option<f64>,
    from_step: Option<i64>,
    to_step: Option<i64>,
    every: usize,
    /// --timestep and --period, for the periods of --from/--to
    dt: f64,
    period: Option<f64>,
    bins: usize,
    umax: f64,
    cells: bool,
    plot: bool,
    font: Option<String>,
    /// the series: label, dumps
    groups: Vec<(String, Vec<String>)>,
    /// the box of dumps without one, frames off the step grid
    load: super::frames::LoadOptions,
}

fn parse(a: &super::frames::Args) -> Result<Options> {
    use super::frames::usage;
    fn num<T: std::str::FromStr>(
        a: &super::frames::Args,
        name: &str,
        what: &str,
    ) -> Result<Option<T>> {
        match a.get(name) {
            None => Ok(None),
            Some(s) => s
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| usage(format!("{name}: expected {what}, not '{s}'"))),
        }
    }
    fn positive(x: f64, name: &str) -> Result<f64> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(usage(format!(
                "{name}: expected a positive number, not {x}"
            )))
        }
    }
    fn non_negative(x: f64, name: &str) -> Result<f64> {
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(usage(format!("{name}: expected a number >= 0, not {x}")))
        }
    }
    let f = |name: &str| num::<f64>(a, name, "a number");
    let clock = super::frames::Clock::of_steps(a, &[])?;
    let o = Options {
        out: a.get("--out").unwrap_or("voronoi").to_string(),
        diameter: f("--diameter")?
            .map(|x| positive(x, "--diameter"))
            .transpose()?,
        vmin: non_negative(f("--vmin")?.unwrap_or_else(vmin_dodecahedron), "--vmin")?,
        bottom: non_negative(f("--bottom")?.unwrap_or(10.0), "--bottom")?,
        top: non_negative(f("--top")?.unwrap_or(3.0), "--top")?,
        floor: a.num("--floor", 0.0)?,
        surface: a.opt_num("--surface")?,
        all: a.has("--all"),
        walls: match a.get("--walls") {
            None | Some("beads") => Walls::Beads,
            Some("box") => Walls::Box,
            Some(w) => {
                return Err(usage(format!(
                    "--walls: expected 'beads' or 'box', not '{w}'"
                )))
            }
        },
        radical: a.has("--radical"),
        from: a.opt_num("--from")?,
        to: a.opt_num("--to")?,
        from_step: num(a, "--from-step", "a step")?,
        to_step: num(a, "--to-step", "a step")?,
        every: match num::<usize>(a, "--every", "a count >= 1")? {
            Some(0) => return Err(usage("--every: expected a count >= 1, not 0")),
            v => v.unwrap_or(1),
        },
        dt: clock.dt,
        period: (!clock.from_dump_interval).then(|| clock.period()),
        bins: match num::<usize>(a, "--bins", "a count >= 2")? {
            Some(b) if b < 2 => {
                return Err(usage(format!("--bins: expected a count >= 2, not {b}")))
            }
            v => v.unwrap_or(60),
        },
        umax: positive(f("--umax")?.unwrap_or(3.0), "--umax")?,
        cells: !a.has("--no-cells"),
        plot: !a.has("--no-plots"),
        font: a.get("--font").map(String::from),
        groups: groups(a)?,
        load: super::frames::LoadOptions::of(a)?,
    };
    Ok(o)
}

/// The series of the command line: the dumps given alone, pooled into one (named by `--label`)
/// or, with `--series`, one per argument (named by `--labels`); then one per `--run LABEL
/// DUMP...`, as every analysis takes its runs.
fn groups(a: &super::frames::Args) -> Result<Vec<(String, Vec<String>)>> {
    use super::frames::{usage, RunArg};
    let words = &a.words;
    let labels: Option<Vec<String>> = a
        .get("--labels")
        .map(|v| v.split(',').map(|s| s.trim().to_string()).collect());
    let mut out = Vec::new();
    if a.has("--series") && !words.is_empty() {
        if a.get("--label").is_some() {
            return Err(usage(
                "--label names a single series: with --series, give --labels A,B,...",
            ));
        }
        if let Some(l) = &labels {
            if l.len() != words.len() {
                return Err(usage(format!(
                    "--labels: {} label(s) for {} series",
                    l.len(),
                    words.len()
                )));
            }
        }
        for (i, w) in words.iter().enumerate() {
            let label = match &labels {
                Some(l) => l[i].clone(),
                None if w.contains('*') => super::frames::file_stem(w),
                None => std::path::Path::new(w.trim_end_matches('/'))
                    .file_name()
                    .map(|f| f.to_string_lossy().to_string())
                    .unwrap_or_else(|| w.clone()),
            };
            out.push((label, vec![w.clone()]));
        }
    } else if !words.is_empty() {
        let label = match (a.get("--label"), &labels) {
            (Some(l), _) => Some(l.to_string()),
            (None, Some(l)) if l.len() == 1 => Some(l[0].clone()),
            (None, Some(l)) => {
                return Err(usage(format!(
                    "--labels: {} label(s) for 1 series (--series makes each dump its own)",
                    l.len()
                )))
            }
            (None, None) => None,
        };
        let run = RunArg {
            label,
            patterns: words.clone(),
        };
        out.push((run.name(0), words.clone()));
    }
    // cli::parse made the words a run of their own, first
    for r in a.runs.iter().skip(usize::from(!words.is_empty())) {
        out.push((r.label.clone().unwrap_or_default(), r.patterns.clone()));
    }
    if out.is_empty() {
        return Err(usage("no dump given"));
    }
    Ok(out)
}

/// Voronoi cell volumes of points in an orthogonal box: `periodic` per dimension, else the
/// box's faces bound the cells. With `radii`, the radical (Laguerre) tessellation. A point
/// outside a non-periodic extent has no cell: its volume is NaN.
pub fn cell_volumes(
    pos: &[[f64; 3]],
    radii: Option<&[f64]>,
    lo: [f64; 3],
    hi: [f64; 3],
    periodic: [bool; 3],
) -> Result<Vec<f64>> {
    let n = pos.len();
    if n > i32::MAX as usize {
        return Err(Diag::new("too many points for voro++"));
    }
    for d in 0..3 {
        if !lo[d].is_finite() || !hi[d].is_finite() || hi[d] <= lo[d] {
            return Err(Diag::new(format!(
                "empty or invalid box along {}: {} .. {}",
                ["x", "y", "z"][d],
                lo[d],
                hi[d]
            )));
        }
    }
    // blocks of about 5 points (voro++'s advice), shaped like the box
    let len = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let side = (len[0] * len[1] * len[2] * 5.0 / n.max(1) as f64).cbrt();
    let grid = len.map(|l| ((l / side).round() as i64).clamp(1, 1 << 10) as i32);
    let mut out = vec![f64::NAN; n];
    macro_rules! run {
        ($con:expr, $of:path) => {{
            let mut con = $con;
            for (i, p) in pos.iter().enumerate() {
                let r = radii.map(|r| r[i]).unwrap_or(0.0);
                // wrapped here into the periodic box (voro++'s own wrapping converts to int:
                // a coordinate very far out would overflow it)
                let q: [f64; 3] = std::array::from_fn(|d| {
                    if periodic[d] && (p[d] < lo[d] || p[d] >= hi[d]) {
                        let w = lo[d] + (p[d] - lo[d]).rem_euclid(len[d]);
                        if w >= hi[d] {
                            lo[d]
                        } else {
                            w
                        }
                    } else {
                        p[d]
                    }
                });
                con.put(i as i32, q, r);
            }
            let mut lp = $of(&mut con);
            if lp.start() {
                loop {
                    let id = lp.particle_id() as usize;
                    let c: Option<VoroCellSgl> = con.compute_cell(&mut lp);
                    if let Some(mut c) = c {
                        out[id] = c.volume();
                    }
                    if !lp.inc() {
                        break;
                    }
                }
            }
        }};
    }
    if radii.is_some() {
        run!(
            ContainerRad::new(lo, hi, grid, periodic),
            LoopAll::of_container_rad
        );
    } else {
        run!(
            ContainerStd::new(lo, hi, grid, periodic),
            LoopAll::of_container_std
        );
    }
    Ok(out)
}

/// The cells of one snapshot.
struct FrameCells {
    step: i64,
    id: Vec<i64>,
    z: Vec<f64>,
    v: Vec<f64>,
    kept: Vec<bool>,
}

/// One series: its label and its snapshots' cells.
struct Series {
    label: String,
    frames: Vec<FrameCells>,
    diameter: f64,
    /// time spent in voro++
    tess_seconds: f64,
}

/// The first of `names` that the snapshot has as a numeric column.
fn column(s: &Snapshot, names: &[&str]) -> Option<(usize, &'static str)> {
    for n in names {
        if let Some(k) = s.numeric_col(n) {
            let kind = if n.ends_with('s') && n.len() == 2 {
                "scaled"
            } else {
                "plain"
            };
            return Some((k, kind));
        }
    }
    None
}

/// Cells of one snapshot, with the beads kept for the statistics.
/// Also returns the bead diameter and the time spent in voro++ (seconds).
fn frame_cells(s: &Snapshot, o: &Options) -> Result<(FrameCells, f64, f64)> {
    let at = |m: String| Diag::new(format!("{}:{}: {m}", s.path, s.line));
    if !s.has_box {
        return Err(at(
            "this snapshot has no orthogonal box (a dump xyz without --box, or a general \
             triclinic box): the Voronoi analysis needs the box"
                .into(),
        ));
    }
    if s.tilt.is_some_and(|t| t.iter().any(|&v| v != 0.0)) {
        return Err(at(
            "triclinic box: only orthogonal boxes are supported (as in compute voronoi/atom)"
                .into(),
        ));
    }
    // dump xyz has no ids: its rows are written sorted by id, so the rank stands for the id
    let id = match s.kind {
        DumpKind::Xyz => None,
        _ => Some(s.numeric_col("id").ok_or_else(|| {
            at(format!(
                "expected an id column (columns: {})",
                s.columns.join(" ")
            ))
        })?),
    };
    let mut xyz = [(0usize, ""); 3];
    for (d, names) in [["x", "xu", "xs"], ["y", "yu", "ys"], ["z", "zu", "zs"]]
        .iter()
        .enumerate()
    {
        xyz[d] = column(s, names).ok_or_else(|| {
            at(format!(
                "expected a {} column ({}; columns: {})",
                names[0],
                names.join(", "),
                s.columns.join(" ")
            ))
        })?;
    }
    let rad = s
        .numeric_col("radius")
        .map(|k| (k, 1.0))
        .or_else(|| s.numeric_col("diameter").map(|k| (k, 0.5)));
    let n = s.natoms;
    let mut pos = Vec::with_capacity(n);
    let mut ids = Vec::with_capacity(n);
    let mut radii = Vec::new();
    for r in 0..n {
        let bad = |what: &str, v: f64| {
            Diag::new(format!(
                "{}:{}: expected {what}, not {v}",
                s.path,
                s.row_line(r)
            ))
        };
        let i = id.map_or((r + 1) as f64, |c| s.value(r, c));
        if !i.is_finite() || i.fract() != 0.0 {
            return Err(bad("an integer atom id", i));
        }
        ids.push(i as i64);
        let mut p = [0.0; 3];
        for d in 0..3 {
            let v = s.value(r, xyz[d].0);
            if !v.is_finite() {
                return Err(bad("a finite coordinate", v));
            }
            p[d] = if xyz[d].1 == "scaled" {
                s.lo[d] + v * s.length(d)
            } else {
                v
            };
        }
        pos.push(p);
        if let Some((k, f)) = rad {
            let v = s.value(r, k) * f;
            if !(v.is_finite() && v > 0.0) {
                return Err(bad("a positive radius", v));
            }
            radii.push(v);
        }
    }
    if o.radical && rad.is_none() {
        return Err(at(
            "--radical needs a radius or diameter column in the dump".into(),
        ));
    }
    let diameter = match (o.diameter, rad) {
        (Some(d), _) => d,
        (None, Some(_)) if n > 0 => 2.0 * radii.iter().sum::<f64>() / n as f64,
        _ => 1.0,
    };
    let periodic: [bool; 3] = std::array::from_fn(|d| s.boundary_of(d).starts_with('p'));
    let (mut lo, mut hi) = (s.lo, s.hi);
    if o.walls == Walls::Beads && n > 0 {
        for d in 0..3 {
            if !periodic[d] {
                let r = |i: usize| {
                    if radii.is_empty() {
                        diameter / 2.0
                    } else {
                        radii[i]
                    }
                };
                lo[d] = (0..n)
                    .map(|i| pos[i][d] - r(i))
                    .fold(f64::INFINITY, f64::min);
                hi[d] = (0..n)
                    .map(|i| pos[i][d] + r(i))
                    .fold(f64::NEG_INFINITY, f64::max);
            }
        }
    }
    let t = std::time::Instant::now();
    let v = cell_volumes(
        &pos,
        if o.radical { Some(&radii) } else { None },
        lo,
        hi,
        periodic,
    )
    .map_err(|e| at(e.message))?;
    let tess = t.elapsed().as_secs_f64();
    let outside = v.iter().filter(|x| x.is_nan()).count();
    if outside > 0 {
        let first = v.iter().position(|x| x.is_nan()).unwrap();
        eprintln!(
            "sable analyze voronoi: WARNING: {}:{}: {outside} bead(s) have no cell, left out \
             (outside the container along a non-periodic axis, or at the same place as another \
             bead; first: id {} at line {})",
            s.path,
            s.line,
            ids[first],
            s.row_line(first)
        );
    }
    let z: Vec<f64> = pos.iter().map(|p| p[2]).collect();
    let kept = if o.all || n == 0 {
        v.iter().map(|x| !x.is_nan()).collect()
    } else {
        let floor = o.floor;
        let surface = o.surface.unwrap_or_else(|| {
            // one layer: Lx Ly / D² beads
            let layer = if periodic[0] && periodic[1] {
                (s.length(0) * s.length(1) / (diameter * diameter)).round() as usize
            } else {
                1
            }
            .clamp(1, n);
            let mut zs = z.clone();
            zs.sort_by(|a, b| b.total_cmp(a));
            zs[..layer].iter().sum::<f64>() / layer as f64 + diameter / 2.0
        });
        let (zlo, zhi) = (floor + o.bottom * diameter, surface - o.top * diameter);
        z.iter()
            .zip(&v)
            .map(|(&z, v)| !v.is_nan() && z >= zlo && z <= zhi)
            .collect()
    };
    Ok((
        FrameCells {
            step: s.step,
            id: ids,
            z,
            v,
            kept,
        },
        diameter,
        tess,
    ))
}

/// A snapshot as first read: its step, where it is (file, rank in the file), and whether it is
/// a dump xyz without a box.
#[derive(Clone, Copy, Debug)]
struct Head {
    step: i64,
    file: usize,
    rank: usize,
    no_box: bool,
}

/// Read and tessellate the snapshots of the dumps of one series. The dumps are read twice: once
/// for their steps (every file, one file per thread), so that the snapshots are put in step
/// order, those off the step grid left out, and `--from`/`--to`/`--every` applied to that
/// order, whatever the order of the files (a shell sorts dump_vib_12600 before dump_vib_6300);
/// then for the selected snapshots, tessellated in batches, one snapshot per thread
/// (`OMP_NUM_THREADS`, else every core). Parsing a snapshot costs a tenth of tessellating it.
fn read_series(label: String, args: &[String], o: &Options) -> Result<Series> {
    use rayon::prelude::*;
    let (files, notes) = super::frames::expand_noted(args)?;
    for n in notes {
        println!("note: {n}");
    }
    let threads = sable_core::threads::ensure(sable_core::threads::from_environment());
    let heads: Vec<Result<Vec<Head>>> = sable_core::threads::run_in_pool(|| {
        files
            .par_iter()
            .enumerate()
            .map(|(k, f)| {
                let mut r = DumpReader::open(f)?;
                let mut v = Vec::new();
                while let Some(s) = r.next_snapshot()? {
                    v.push(Head {
                        step: s.step,
                        file: k,
                        rank: v.len(),
                        no_box: s.kind == DumpKind::Xyz && !s.has_box,
                    });
                }
                if v.is_empty() {
                    return Err(Diag::new(format!("{f}: no snapshot in the file")));
                }
                Ok(v)
            })
            .collect()
    });
    let mut all = Vec::new();
    for h in heads {
        all.extend(h?);
    }
    // in step order (stable: a step written twice keeps its first write, as every analysis)
    all.sort_by_key(|h| h.step);
    let before = all.len();
    all.dedup_by_key(|h| h.step);
    if all.len() < before {
        println!(
            "note: {} snapshot(s) of a step already read were left out (a step written twice: the first write is kept)",
            before - all.len()
        );
    }
    // snapshots off the step grid of the series (a frame written at Ctrl-C)
    let which: Vec<(&str, i64)> = all
        .iter()
        .map(|h| (files[h.file].as_str(), h.step))
        .collect();
    let (on, grid_notes, warnings) = super::frames::grid_filter(&which, o.load.all_frames);
    for n in grid_notes {
        println!("note: {n}");
    }
    for w in warnings {
        eprintln!("sable analyze voronoi: warning: {w}");
    }
    let all: Vec<Head> = all
        .into_iter()
        .zip(on)
        .filter(|(_, g)| *g)
        .map(|(h, _)| h)
        .collect();
    // --from/--to in periods from the first snapshot, --from-step/--to-step, then --every
    let steps: Vec<i64> = all.iter().map(|h| h.step).collect();
    let clock = super::frames::Clock::new(o.dt, o.period, &steps);
    let step0 = steps.first().copied().unwrap_or(0);
    if o.from.is_some() || o.to.is_some() {
        println!("series {label}: {}", clock.describe());
    }
    let eps = 1e-9;
    let selected: Vec<Head> = all
        .into_iter()
        .filter(|h| {
            let p = clock.periods(h.step, step0);
            o.from.is_none_or(|f| p >= f - eps)
                && o.to.is_none_or(|t| p <= t + eps)
                && o.from_step.is_none_or(|f| h.step >= f)
                && o.to_step.is_none_or(|t| h.step <= t)
        })
        .enumerate()
        .filter(|(k, _)| k.is_multiple_of(o.every))
        .map(|(_, h)| h)
        .collect();
    if selected.is_empty() {
        return Err(Diag::new(format!(
            "series {label}: no snapshot selected in {} (--from, --to, --from-step, --to-step)",
            args.join(" ")
        )));
    }
    // the box of dumps without one (dump xyz), found once
    let fallback = match selected.iter().find(|h| h.no_box) {
        Some(h) => {
            let b = super::frames::find_box(&o.load, &files[h.file])?;
            println!("{}", b.describe());
            Some(b)
        }
        None => None,
    };
    if fallback.is_none() && (o.load.bounds.is_some() || o.load.box_from.is_some()) {
        println!("note: {}", super::frames::BOX_NOT_USED);
    }
    // the second reading: the selected snapshots, file by file
    let mut wanted: Vec<Vec<usize>> = vec![Vec::new(); files.len()];
    for h in &selected {
        wanted[h.file].push(h.rank);
    }
    let mut frames = Vec::new();
    let mut diameter = None;
    let mut tess = 0.0;
    let mut batch: Vec<Snapshot> = Vec::new();
    let mut flush = |batch: &mut Vec<Snapshot>| -> Result<()> {
        let done: Vec<Result<(FrameCells, f64, f64)>> = if threads > 1 && batch.len() > 1 {
            sable_core::threads::run_in_pool(|| {
                batch.par_iter().map(|s| frame_cells(s, o)).collect()
            })
        } else {
            batch.iter().map(|s| frame_cells(s, o)).collect()
        };
        batch.clear();
        for r in done {
            let (f, d, t) = r?;
            diameter.get_or_insert(d);
            tess += t;
            frames.push(f);
        }
        Ok(())
    };
    for (k, ranks) in wanted.iter_mut().enumerate() {
        if ranks.is_empty() {
            continue;
        }
        ranks.sort_unstable();
        let mut r = DumpReader::open(&files[k])?;
        let mut rank = 0;
        let mut next = 0;
        while next < ranks.len() {
            let Some(mut snap) = r.next_snapshot()? else {
                break;
            };
            if rank == ranks[next] {
                next += 1;
                if let (true, Some(b)) = (snap.kind == DumpKind::Xyz && !snap.has_box, &fallback) {
                    snap.lo = b.lo;
                    snap.hi = b.hi;
                    snap.boundary = b.boundary.clone();
                    snap.has_box = true;
                }
                batch.push(snap);
                if batch.len() >= 2 * threads {
                    flush(&mut batch)?;
                }
            }
            rank += 1;
        }
    }
    flush(&mut batch)?;
    // in step order, whatever the order of the files: the pooled sums are then the same for a
    // pattern and its expansion
    frames.sort_by_key(|f| f.step);
    Ok(Series {
        label,
        frames,
        diameter: diameter.unwrap_or(1.0),
        tess_seconds: tess,
    })
}

/// The statistics of one series.
pub struct Stats {
    pub label: String,
    pub frames: usize,
    pub beads: usize,
    pub kept: usize,
    pub diameter: f64,
    /// Vmin in D³ and absolute
    pub vmin_d3: f64,
    pub vmin: f64,
    pub mean_v: f64,
    pub std_v: f64,
    /// kept cells with u ≤ 0 (V ≤ Vmin, overlapping beads), left out of the fits
    pub nonpositive: usize,
    pub k_mle: Option<Estimate>,
    pub ab_mle: Option<(Estimate, Estimate)>,
    pub k_lsq: Option<Estimate>,
    pub ab_lsq: Option<(Estimate, Estimate)>,
    /// Kolmogorov-Smirnov distance of the u samples to the k-gamma of k_mle
    pub ks: f64,
    /// R² of the histogram against the k-gamma of k_mle
    pub r2: f64,
    /// k (maximum likelihood) of each snapshot alone: count, mean, standard deviation
    pub k_snapshots: (usize, f64, f64),
    /// histogram densities (bins of [0, umax])
    pub hist: Vec<f64>,
}

fn stats(s: &Series, o: &Options) -> Result<(Stats, Vec<Vec<f64>>)> {
    let d3 = s.diameter.powi(3);
    let vmin = o.vmin * d3;
    let kept: Vec<f64> = s
        .frames
        .iter()
        .flat_map(|f| f.v.iter().zip(&f.kept).filter(|(_, &k)| k).map(|(&v, _)| v))
        .collect();
    let beads = s.frames.iter().map(|f| f.v.len()).sum();
    if kept.is_empty() {
        return Err(Diag::new(format!(
            "series {}: no bead kept (the pile, above the floor at z = {}, is thinner than \
             --bottom + --top = {} D; use smaller values, --floor, or --all)",
            s.label,
            o.floor,
            o.bottom + o.top
        )));
    }
    let n = kept.len() as f64;
    let mean_v = kept.iter().sum::<f64>() / n;
    let std_v = (kept.iter().map(|v| (v - mean_v).powi(2)).sum::<f64>() / n).sqrt();
    // u is undefined when <V> <= Vmin: the volumes are still written, without u or fits
    let defined = mean_v > vmin;
    if !defined {
        eprintln!(
            "sable analyze voronoi: WARNING: series {}: the mean cell <V> = {:.4} D^3 is not \
             larger than Vmin = {:.4} D^3, so u = (V - Vmin)/(<V> - Vmin) is undefined: volumes \
             written, no u and no fit (the report's 0.964 D^3 exceeds the mean cell of a dense \
             pile; Aste's Vmin, the default, is 0.694 D^3)",
            s.label,
            mean_v / d3,
            o.vmin
        );
    }
    let us: Vec<Vec<f64>> = s
        .frames
        .iter()
        .map(|f| {
            f.v.iter()
                .map(|v| {
                    if defined {
                        (v - vmin) / (mean_v - vmin)
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect();
    let mut u: Vec<f64> = s
        .frames
        .iter()
        .zip(&us)
        .flat_map(|(f, u)| u.iter().zip(&f.kept).filter(|(_, &k)| k).map(|(&u, _)| u))
        .collect();
    // k of each snapshot alone: their spread tells how far the pooled error (which takes the
    // cells as independent) can be trusted when snapshots repeat nearly the same cells
    let per_snapshot: Vec<f64> = s
        .frames
        .iter()
        .zip(&us)
        .filter_map(|(f, u)| {
            let u: Vec<f64> = u
                .iter()
                .zip(&f.kept)
                .filter(|(&u, &k)| k && u > 0.0)
                .map(|(&u, _)| u)
                .collect();
            gamma::fit_k_mle(&u).map(|e| e.value)
        })
        .collect();
    let k_snapshots = match per_snapshot.len() {
        0 => (0, f64::NAN, f64::NAN),
        n => {
            let m = per_snapshot.iter().sum::<f64>() / n as f64;
            let sd = if n > 1 {
                (per_snapshot.iter().map(|k| (k - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
            } else {
                f64::NAN
            };
            (n, m, sd)
        }
    };
    let nonpositive = u.iter().filter(|&&x| x <= 0.0).count();
    u.retain(|&x| x > 0.0);
    u.sort_by(f64::total_cmp);
    let width = o.umax / o.bins as f64;
    let mut hist = vec![0.0; o.bins];
    for &x in &u {
        let b = (x / width) as usize;
        if b < o.bins {
            hist[b] += 1.0;
        }
    }
    let total = (u.len() + nonpositive) as f64;
    if total > 0.0 {
        for h in &mut hist {
            *h /= total * width;
        }
    }
    let edges: Vec<f64> = (0..=o.bins).map(|i| i as f64 * width).collect();
    let fit = u.len() >= 2;
    let k_mle = gamma::fit_k_mle(&u);
    let ab_mle = gamma::fit_gamma_mle(&u);
    let k_lsq = gamma::fit_k_lsq(&edges, &hist).filter(|_| fit);
    let (a0, b0) = ab_mle
        .map(|(a, b)| (a.value, b.value))
        .unwrap_or((12.0, 1.0 / 12.0));
    let ab_lsq = gamma::fit_gamma_lsq(&edges, &hist, a0, b0).filter(|_| fit);
    let (ks, r2) = match k_mle {
        Some(k) => {
            let mean_h = hist.iter().sum::<f64>() / hist.len() as f64;
            let ss: f64 = hist.iter().map(|h| (h - mean_h).powi(2)).sum();
            let res: f64 = edges
                .windows(2)
                .zip(&hist)
                .map(|(w, &h)| (h - gamma::k_gamma_bin(k.value, w[0], w[1])).powi(2))
                .sum();
            (gamma::ks_k_gamma(&u, k.value), 1.0 - res / ss)
        }
        None => (f64::NAN, f64::NAN),
    };
    Ok((
        Stats {
            label: s.label.clone(),
            frames: s.frames.len(),
            beads,
            kept: kept.len(),
            diameter: s.diameter,
            vmin_d3: o.vmin,
            vmin,
            mean_v,
            std_v,
            nonpositive,
            k_mle,
            ab_mle,
            k_lsq,
            ab_lsq,
            ks,
            r2,
            k_snapshots,
            hist,
        },
        us,
    ))
}

/// An estimate and its standard error as table fields (empty when there is no fit, as NaN
/// is in every table).
fn fmt_est(e: Option<Estimate>) -> (String, String) {
    match e {
        Some(e) => (num(e.value), num(e.error)),
        None => (String::new(), String::new()),
    }
}

/// A label as one CSV field (RFC 4180: quoted when it holds a comma or a quote), as
/// plot::write_csv writes it.
fn csv_field(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn create(path: &std::path::Path) -> Result<std::io::BufWriter<std::fs::File>> {
    crate::plot::ensure_dir(path)?;
    std::fs::File::create(path)
        .map(std::io::BufWriter::new)
        .map_err(|e| Diag::new(format!("cannot write {}: {e}", path.display())))
}

fn write_err(path: &std::path::Path) -> impl Fn(std::io::Error) -> Diag + '_ {
    move |e| Diag::new(format!("cannot write {}: {e}", path.display()))
}

fn run(o: &Options) -> Result<()> {
    let groups = o.groups.clone();
    // the folder and cells.csv are made once the first series is read: a failed analysis
    // leaves no empty folder
    let dir = std::path::Path::new(&o.out);
    let mut all = Vec::new();
    let cells_path = dir.join("cells.csv");
    let mut cells = None;
    for (label, args) in groups {
        let t = std::time::Instant::now();
        let series = read_series(label, &args, o)?;
        let elapsed = t.elapsed().as_secs_f64();
        let (st, us) = stats(&series, o)?;
        if o.cells && cells.is_none() {
            let mut w = create(&cells_path)?;
            writeln!(w, "series,step,id,z,V,u,kept").map_err(write_err(&cells_path))?;
            cells = Some(w);
        }
        if let Some(w) = cells.as_mut() {
            for (f, u) in series.frames.iter().zip(&us) {
                for i in 0..f.v.len() {
                    writeln!(
                        w,
                        "{},{},{},{},{},{},{}",
                        csv_field(&series.label),
                        f.step,
                        f.id[i],
                        num(f.z[i]),
                        num(f.v[i]),
                        num(u[i]),
                        f.kept[i] as u8
                    )
                    .map_err(write_err(&cells_path))?;
                }
            }
        }
        eprintln!(
            "sable analyze voronoi: series {}: {} snapshot(s), {} cells in {:.3} s (voro++ {:.3} s, summed over snapshots)",
            st.label, st.frames, st.beads, elapsed, series.tess_seconds
        );
        all.push(st);
    }
    if let Some(mut w) = cells {
        w.flush().map_err(write_err(&cells_path))?;
    }
    write_histogram(&dir.join("histogram.csv"), &all, o)?;
    write_summary(&dir.join("summary.csv"), &all)?;
    for s in &all {
        print_summary(s);
    }
    if o.plot {
        match plot::draw(dir, &all, o.umax, o.font.as_deref()) {
            Ok(files) => {
                for f in files {
                    eprintln!("sable analyze voronoi: wrote {f}");
                }
            }
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

fn write_histogram(path: &std::path::Path, all: &[Stats], o: &Options) -> Result<()> {
    let mut w = create(path)?;
    let e = write_err(path);
    let mut head = String::from("u_lo,u_hi,u");
    for s in all {
        for c in ["density", "k_gamma_mle", "k_gamma_lsq", "gamma_lsq"] {
            head.push(',');
            head.push_str(&csv_field(&format!("{}:{c}", s.label)));
        }
    }
    writeln!(w, "{head}").map_err(&e)?;
    let width = o.umax / o.bins as f64;
    for b in 0..o.bins {
        let (lo, hi) = (b as f64 * width, (b + 1) as f64 * width);
        let c = 0.5 * (lo + hi);
        let mut line = format!("{},{},{}", num(lo), num(hi), num(c));
        for s in all {
            let f = |k: Option<Estimate>| {
                k.map(|k| num(gamma::k_gamma_bin(k.value, lo, hi)))
                    .unwrap_or_default()
            };
            let g = s
                .ab_lsq
                .map(|(a, b)| num(gamma::gamma_bin(a.value, b.value, lo, hi)))
                .unwrap_or_default();
            line.push_str(&format!(
                ",{},{},{},{}",
                num(s.hist[b]),
                f(s.k_mle),
                f(s.k_lsq),
                g
            ));
        }
        writeln!(w, "{line}").map_err(&e)?;
    }
    w.flush().map_err(&e)
}

fn write_summary(path: &std::path::Path, all: &[Stats]) -> Result<()> {
    let mut w = create(path)?;
    let e = write_err(path);
    writeln!(
        w,
        "series,snapshots,beads,kept,diameter,vmin_D3,vmin,mean_V,std_V,u_nonpositive,\
         k_mle,k_mle_err,a_mle,a_mle_err,b_mle,b_mle_err,k_lsq,k_lsq_err,a_lsq,a_lsq_err,\
         b_lsq,b_lsq_err,ks_k_mle,r2_k_mle,k_snapshots,k_snapshot_mean,k_snapshot_sd"
    )
    .map_err(&e)?;
    for s in all {
        let (k, ke) = fmt_est(s.k_mle);
        let (a, ae) = fmt_est(s.ab_mle.map(|x| x.0));
        let (b, be) = fmt_est(s.ab_mle.map(|x| x.1));
        let (kl, kle) = fmt_est(s.k_lsq);
        let (al, ale) = fmt_est(s.ab_lsq.map(|x| x.0));
        let (bl, ble) = fmt_est(s.ab_lsq.map(|x| x.1));
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{k},{ke},{a},{ae},{b},{be},{kl},{kle},\
             {al},{ale},{bl},{ble},{},{},{},{},{}",
            csv_field(&s.label),
            s.frames,
            s.beads,
            s.kept,
            num(s.diameter),
            num(s.vmin_d3),
            num(s.vmin),
            num(s.mean_v),
            num(s.std_v),
            s.nonpositive,
            num(s.ks),
            num(s.r2),
            s.k_snapshots.0,
            num(s.k_snapshots.1),
            num(s.k_snapshots.2)
        )
        .map_err(&e)?;
    }
    w.flush().map_err(&e)
}

fn print_summary(s: &Stats) {
    let pm = |e: Option<Estimate>| {
        e.map(|e| format!("{:.3} ± {:.3}", e.value, e.error))
            .unwrap_or_else(|| "no fit".into())
    };
    let d3 = s.diameter.powi(3);
    println!("series {}", s.label);
    println!(
        "  snapshots {}, cells {}, kept {} (u <= 0: {})",
        s.frames, s.beads, s.kept, s.nonpositive
    );
    println!(
        "  <V> = {:.5} D^3 (sd {:.5}), Vmin = {:.4} D^3 (Aste's dodecahedron is 0.6938)",
        s.mean_v / d3,
        s.std_v / d3,
        s.vmin_d3
    );
    println!(
        "  k-gamma, maximum likelihood: k = {} (KS distance {:.4}, histogram R² {:.4})",
        pm(s.k_mle),
        s.ks,
        s.r2
    );
    println!(
        "  k-gamma, least squares on the histogram: k = {}",
        pm(s.k_lsq)
    );
    println!(
        "  gamma (eq. 5.7), maximum likelihood: a = {}, b = {}",
        pm(s.ab_mle.map(|x| x.0)),
        pm(s.ab_mle.map(|x| x.1))
    );
    println!(
        "  gamma (eq. 5.7), least squares on the histogram: a = {}, b = {}",
        pm(s.ab_lsq.map(|x| x.0)),
        pm(s.ab_lsq.map(|x| x.1))
    );
}

/// Entry point: the words after `sable analyze voronoi`.
pub fn main(args: &[String]) -> i32 {
    super::frames::entry(command(), "voronoi", args, |a| run(&parse(a)?))
}
