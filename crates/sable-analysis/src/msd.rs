//! `sable analyze msd`: the mean square displacement of the report's §5.4 ("déplacement
//! quadratique moyen", <dqm²>), per layer, with its log-log slope α and diffusion coefficient,
//! and the report's scalings over several runs (figures 5.22-5.27).
//!
//! For a lag τ (in periods) and a time origin t, each bead of layer n (its layer taken at t)
//! contributes dqm² = Σ_i [x_i(t+τ) - x_i(t)]², i over x,y (eq. 5.14) or x,y,z (eq. 5.11); the
//! mean is over the N_c beads and the N_t origins, eq. 5.15: <dqm²> = Σ dqm² / (N_c N_t).
//! Lags follow eq. 5.16 (dτ = 10^floor(log10 τ): 1..10, 20..100, 200..1000) or every lag; the
//! origins are every τ (eq. 5.17, the report's choice: no displacement counted twice) or every
//! frame (more statistics at the same cost per pair), or the first frame only (as LAMMPS's
//! `compute msd`). Positions are unwrapped (crates/sable-analysis/src/frames.rs says how).
//!
//! A drift can be taken out of the displacements: the whole pile's centre of mass (`--com`, as
//! LAMMPS's `compute msd ... com yes`) or each layer's own (`--com layer`: the mean displacement
//! of the layer's beads between t and t+τ, so a layer moving as a block gives 0). [`heights`]
//! gives the mean z of each layer's beads per frame, the layers taken at the first frame
//! (height.csv), to follow a layer's height next to its MSD.

use super::cli;
use super::frames::{self, fmt_g, layer_of, Args, Clock, Frames, Layers, LoadOptions};
use super::plot::{self, linear_fit, num, Figure, Kind, Series};
use rayon::prelude::*;
use sable_core::error::{Diag, Result};

/// The command line of `sable analyze msd`.
pub fn command() -> clap::Command {
    let c = cli::dumps_command(
        "msd",
        "The mean square displacement ⟨dqm²⟩ of the report's §5.4 (eqs. 5.11-5.17), per layer, \
         with its log-log slope α and diffusion coefficient D, and the scalings over several \
         runs (figs. 5.18-5.27).",
        "msd-out",
        "Positions: with ix iy iz in the dump they are unwrapped exactly, without them by the \
minimum image between frames (said in the output).

Outputs (in DIR): msd.csv (run, layer, lag, time, ⟨dqm²⟩ and its x, y, z parts, pairs), \
fits.csv (α, D per run and layer), msd.png/.svg (log-log, figs. 5.18-5.21, 5.25); height.csv \
(run, layer, step, time in periods, mean z of the layer's beads, their number; the layer of a \
bead taken at the first frame, as the report's layers) and height.png; with several labelled \
runs scaling.csv and scaling_{A,T,Af2,Af_sq}.png/.svg (figs. 5.22-5.24); with several layers \
depth.csv, depth.png (fig. 5.26) and depth_scaled.png (fig. 5.27).

D is the slope of a straight-line fit ⟨dqm²⟩ = 2 d D t + c over the fit range (d components: \
eq. 5.12 with α = 1 gives 6Dt in 3D, 4Dt in x,y), in diameters² per time unit √(D/g).

Examples:
  sable analyze msd 'dump/dump_vib_*.gz' --layers 3:15 --fit 1:20 --com
  sable analyze msd --run A=1,T=10 'A1/dump_vib_*.gz' \\
                    --run A=2,T=10 'A2/dump_vib_*.gz'",
    );
    cli::runs_args(cli::geometry_args(c))
        .arg(cli::opt(
            "layers",
            "L",
            "all (the whole pile, default), each (every layer), N, A:B or A,B,C; layer n has \
             thickness D, n = 1 at the floor, a bead's layer is taken at the time origin \
             (report §5.4.2)",
        ))
        .arg(cli::opt(
            "dims",
            "xy|xyz|x|y|z",
            "components summed [default: xy, the report's choice, §5.4.3]",
        ))
        .arg(cli::opt(
            "amplitude",
            "A",
            "with --dims ..z: subtract the floor's height A(1-cos(2πt/T)) (eq. 4.1) at each \
             dump (not needed when dumps are at whole periods)",
        ))
        .arg(cli::opt(
            "lags",
            "report|all|L1,L2,..",
            "eq. 5.16's schedule (default), every lag, or a list (periods)",
        ))
        .arg(cli::opt(
            "origins",
            "tau|frame|first",
            "origins every τ (eq. 5.17, default), every frame, or the first frame only (as \
             LAMMPS's compute msd)",
        ))
        .arg(cli::opt(
            "fit",
            "A:B",
            "lags (periods) of the log-log fit for α and of D, A <= B [default: 1 to half the \
             run's length, whatever lags --lags computes]",
        ))
        .arg(
            clap::Arg::new("com")
                .long("com")
                .value_name("pile|layer")
                .num_args(0..=1)
                .require_equals(true)
                .default_missing_value("pile")
                .value_parser(["pile", "layer"])
                .help(
                    "subtract a drift between t and t+τ (--com pile and --com layer are read \
                     too). pile (--com alone): the drift of the \
                     whole pile's centre of mass (as LAMMPS's compute msd ... com yes), a pile \
                     sliding on the floor otherwise adds |drift|² to every layer. layer: the \
                     drift of each layer's own centre of mass (the beads of the layer at t), so \
                     a layer moving as a block gives 0 (with --dims ..z the floor's motion is \
                     then taken out too)",
                ),
        )
        .arg(cli::opt(
            "at",
            "P",
            "the lag (periods) of the scalings [default: 200, the report's]",
        ))
        .arg(cli::opt(
            "nmax",
            "N",
            "the top layer for the depth scaling (n_max - n)⟨dqm²⟩ (fig. 5.27) [default: the \
             layer of the highest bead at the first frame]",
        ))
}

/// Which drift `--com` takes out of the displacements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Com {
    /// none (the default)
    No,
    /// the whole pile's centre of mass (`--com`, `--com pile`; LAMMPS `compute msd ... com yes`)
    Pile,
    /// each layer's own centre of mass, the layer's beads at the time origin (`--com layer`)
    Layer,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Lags {
    Report,
    All,
    List(Vec<f64>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origins {
    Tau,
    Frame,
    First,
}

#[derive(Clone, Debug)]
pub struct Options {
    pub diameter: f64,
    pub floor: f64,
    pub layers: Layers,
    pub dims: [bool; 3],
    pub amplitude: Option<f64>,
    pub lags: Lags,
    pub origins: Origins,
    /// the drift subtracted from the displacements
    pub com: Com,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            diameter: 1.0,
            floor: 0.0,
            layers: Layers::All,
            dims: [true, true, false],
            amplitude: None,
            lags: Lags::Report,
            origins: Origins::Tau,
            com: Com::No,
        }
    }
}

/// One point of a curve.
#[derive(Clone, Debug)]
pub struct Point {
    pub lag: f64,
    /// time in time units
    pub time: f64,
    pub msd: f64,
    /// per component (x, y, z), whatever `dims`
    pub parts: [f64; 3],
    /// (bead, origin) pairs averaged
    pub pairs: usize,
    pub origins: usize,
}

/// The curve of one layer (None: the whole pile).
#[derive(Clone, Debug)]
pub struct Curve {
    pub layer: Option<i64>,
    pub points: Vec<Point>,
}

/// Lags of eq. 5.16 up to `max`: dτ = 10^floor(log10 τ).
pub fn report_lags(max: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut t: i64 = 1;
    let mut step: i64 = 1;
    while t as f64 <= max + 1e-9 {
        v.push(t as f64);
        if t >= 10 * step {
            step *= 10;
        }
        t += step;
    }
    v
}

/// The highest layer holding a bead at frame `f`.
pub fn top_layer(fr: &Frames, f: usize, floor: f64, diameter: f64) -> i64 {
    (0..fr.natoms())
        .map(|i| layer_of(fr.wrapped(f, i)[2], floor, diameter))
        .max()
        .unwrap_or(1)
}

/// The mean square displacement curves of a run.
pub fn compute(fr: &Frames, clock: &Clock, o: &Options) -> Result<Vec<Curve>> {
    if fr.len() < 2 {
        return Err(Diag::new(
            "the mean square displacement needs at least two frames",
        ));
    }
    let step0 = fr.steps[0];
    let last = *fr.steps.last().unwrap();
    let ps = clock.period_steps;
    let max_lag = ((last - step0) as f64 / ps + 1e-9).floor();
    if max_lag < 1.0 {
        return Err(Diag::new(format!(
            "the dumps span {} steps, less than one period ({} steps): no lag to compute (--period)",
            last - step0,
            fmt_g(ps)
        )));
    }
    let lags: Vec<f64> = match &o.lags {
        Lags::Report => report_lags(max_lag),
        Lags::All => (1..=max_lag as i64).map(|l| l as f64).collect(),
        Lags::List(v) => v.iter().copied().filter(|&l| l <= max_lag + 1e-9).collect(),
    };
    // which layers: slot 0 the whole pile or each wanted layer
    let nmax = top_layer(fr, 0, o.floor, o.diameter).clamp(1, 100_000);
    let wanted: Vec<Option<i64>> = match &o.layers {
        Layers::All => vec![None],
        Layers::Each => (1..=nmax).map(Some).collect(),
        Layers::List(v) => v.iter().map(|&n| Some(n)).collect(),
    };
    let layered = o.layers != Layers::All;
    let top = wanted
        .iter()
        .flatten()
        .copied()
        .max()
        .unwrap_or(0)
        .max(nmax)
        + 2;
    let mut slot_of = vec![usize::MAX; top as usize + 1];
    for (s, w) in wanted.iter().enumerate() {
        if let Some(n) = w {
            slot_of[*n as usize] = s;
        }
    }
    let nslots = wanted.len();
    let n = fr.natoms();
    // the layer of each bead at each frame (a bead's layer is that of its time origin)
    let layer_slot: Vec<Vec<u32>> = if layered {
        (0..fr.len())
            .into_par_iter()
            .map(|f| {
                (0..n)
                    .map(|i| {
                        let l = layer_of(fr.wrapped(f, i)[2], o.floor, o.diameter);
                        if l >= 1 && (l as usize) < slot_of.len() {
                            slot_of[l as usize] as u32
                        } else {
                            u32::MAX
                        }
                    })
                    .collect()
            })
            .collect()
    } else {
        Vec::new()
    };
    // the floor's height at a step (eq. 4.1), subtracted from z when asked
    let zfloor = |step: i64| -> f64 {
        match o.amplitude {
            Some(a) => {
                let t = step as f64 / ps;
                a * (1.0 - (2.0 * std::f64::consts::PI * t).cos())
            }
            None => 0.0,
        }
    };
    let step_of_lag = |lag: f64| (lag * ps).round() as i64;
    // the centre of mass of all beads (equal masses) per frame, for --com
    let com: Vec<[f64; 3]> = if o.com == Com::Pile {
        fr.pos
            .par_iter()
            .map(|p| {
                let mut c = [0.0; 3];
                for q in p {
                    for d in 0..3 {
                        c[d] += q[d];
                    }
                }
                c.map(|v| v / p.len() as f64)
            })
            .collect()
    } else {
        vec![[0.0; 3]; fr.len()]
    };
    // per lag: per slot [sx, sy, sz], pairs, origins
    type Acc = (Vec<[f64; 3]>, Vec<usize>, usize);
    let per_lag: Vec<Acc> = lags
        .par_iter()
        .map(|&lag| {
            let dl = step_of_lag(lag);
            let mut sums = vec![[0.0f64; 3]; nslots];
            let mut cnt = vec![0usize; nslots];
            let mut norig = 0;
            if dl < 1 {
                // a lag shorter than one step: nothing to pair
                return (sums, cnt, norig);
            }
            // origins: eq. 5.17 (every τ from the first frame), every frame, or the first
            let origins: Vec<usize> = match o.origins {
                Origins::First => vec![0],
                Origins::Frame => (0..fr.len()).collect(),
                Origins::Tau => {
                    let mut v = Vec::new();
                    let mut s = step0;
                    while s + dl <= last {
                        if let Some(f) = fr.frame_of(s) {
                            v.push(f);
                        }
                        s += dl;
                    }
                    v
                }
            };
            for f0 in origins {
                let Some(f1) = fr.frame_of(fr.steps[f0] + dl) else {
                    continue;
                };
                norig += 1;
                let dc = [
                    com[f1][0] - com[f0][0],
                    com[f1][1] - com[f0][1],
                    com[f1][2] - com[f0][2],
                ];
                let dzf = zfloor(fr.steps[f1]) - zfloor(fr.steps[f0]) + dc[2];
                let (p0, p1) = (&fr.pos[f0], &fr.pos[f1]);
                if o.com == Com::Layer {
                    // each slot's own mean displacement first (the beads of the slot at f0),
                    // then the spread about it: two passes, no cancellation of a large drift
                    let ls = if layered { Some(&layer_slot[f0]) } else { None };
                    let slot = |i: usize| ls.map_or(0, |ls| ls[i]);
                    let mut mean = vec![[0.0f64; 3]; nslots];
                    let mut m = vec![0usize; nslots];
                    for i in 0..n {
                        let s = slot(i);
                        if s == u32::MAX {
                            continue;
                        }
                        let s = s as usize;
                        for d in 0..3 {
                            mean[s][d] += p1[i][d] - p0[i][d];
                        }
                        m[s] += 1;
                    }
                    for s in 0..nslots {
                        if m[s] > 0 {
                            mean[s] = mean[s].map(|v| v / m[s] as f64);
                        }
                    }
                    for i in 0..n {
                        let s = slot(i);
                        if s == u32::MAX {
                            continue;
                        }
                        let s = s as usize;
                        for d in 0..3 {
                            let dd = p1[i][d] - p0[i][d] - mean[s][d];
                            sums[s][d] += dd * dd;
                        }
                        cnt[s] += 1;
                    }
                } else if layered {
                    let ls = &layer_slot[f0];
                    for i in 0..n {
                        let s = ls[i];
                        if s == u32::MAX {
                            continue;
                        }
                        let s = s as usize;
                        let dx = p1[i][0] - p0[i][0] - dc[0];
                        let dy = p1[i][1] - p0[i][1] - dc[1];
                        let dz = p1[i][2] - p0[i][2] - dzf;
                        sums[s][0] += dx * dx;
                        sums[s][1] += dy * dy;
                        sums[s][2] += dz * dz;
                        cnt[s] += 1;
                    }
                } else {
                    let mut a = [0.0f64; 3];
                    for i in 0..n {
                        let dx = p1[i][0] - p0[i][0] - dc[0];
                        let dy = p1[i][1] - p0[i][1] - dc[1];
                        let dz = p1[i][2] - p0[i][2] - dzf;
                        a[0] += dx * dx;
                        a[1] += dy * dy;
                        a[2] += dz * dz;
                    }
                    for d in 0..3 {
                        sums[0][d] += a[d];
                    }
                    cnt[0] += n;
                }
            }
            (sums, cnt, norig)
        })
        .collect();
    let mut curves: Vec<Curve> = wanted
        .iter()
        .map(|&w| Curve {
            layer: w,
            points: Vec::new(),
        })
        .collect();
    for (k, &lag) in lags.iter().enumerate() {
        let (sums, cnt, norig) = &per_lag[k];
        for s in 0..nslots {
            if cnt[s] == 0 {
                continue;
            }
            let m = cnt[s] as f64;
            let parts = [sums[s][0] / m, sums[s][1] / m, sums[s][2] / m];
            let msd = (0..3).filter(|&d| o.dims[d]).map(|d| parts[d]).sum();
            curves[s].points.push(Point {
                lag,
                time: step_of_lag(lag) as f64 * clock.dt,
                msd,
                parts,
                pairs: cnt[s],
                origins: *norig,
            });
        }
    }
    Ok(curves)
}

/// α (log-log slope, eq. 5.13) and D (linear fit, eq. 5.12 with α = 1) over lags [a, b].
#[derive(Clone, Debug)]
pub struct Fit {
    pub alpha: f64,
    pub d: f64,
    /// eq. 5.13's intercept: log10(<dqm²>) = log10(K) + α log10(t), K (2d D when α = 1)
    pub prefactor: f64,
    pub points: usize,
    pub from: f64,
    pub to: f64,
}

pub fn fit(c: &Curve, from: f64, to: f64, ndims: usize) -> Option<Fit> {
    let pts: Vec<&Point> = c
        .points
        .iter()
        .filter(|p| p.lag >= from - 1e-9 && p.lag <= to + 1e-9 && p.msd > 0.0)
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let lg: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| (p.time.log10(), p.msd.log10()))
        .collect();
    let (alpha, b, _) = linear_fit(&lg)?;
    let lin: Vec<(f64, f64)> = pts.iter().map(|p| (p.time, p.msd)).collect();
    let (slope, _, _) = linear_fit(&lin)?;
    Some(Fit {
        alpha,
        d: slope / (2.0 * ndims as f64),
        prefactor: 10f64.powf(b),
        points: pts.len(),
        from: pts[0].lag,
        to: pts[pts.len() - 1].lag,
    })
}

/// The options of the command line, lengths in diameters: the frames are divided by
/// `--diameter` as they are read ([`Frames::in_diameters`]), so the layers are one unit thick
/// and `--floor` and `--amplitude` (in the dump's unit) are divided too.
fn parse_opts(a: &Args) -> Result<Options> {
    let d = frames::diameter(a)?;
    let mut o = Options {
        diameter: 1.0,
        floor: a.num("--floor", 0.0)? / d,
        amplitude: a.opt_num("--amplitude")?.map(|x| x / d),
        com: match a.get("--com") {
            Some("layer") => Com::Layer,
            Some(_) => Com::Pile,
            None => Com::No,
        },
        ..Options::default()
    };
    if let Some(l) = a.get("--layers") {
        o.layers = frames::parse_layers(l)?;
    }
    if let Some(d) = a.get("--dims") {
        o.dims = match d {
            "xy" => [true, true, false],
            "xyz" => [true, true, true],
            "x" => [true, false, false],
            "y" => [false, true, false],
            "z" => [false, false, true],
            _ => {
                return Err(frames::usage(format!(
                    "--dims: expected xy, xyz, x, y or z, not '{d}'"
                )))
            }
        };
    }
    if let Some(l) = a.get("--lags") {
        o.lags = match l {
            "report" => Lags::Report,
            "all" => Lags::All,
            _ => {
                let v: Option<Vec<f64>> = l.split(',').map(frames::parse_num).collect();
                match v {
                    Some(v) if v.iter().all(|&x| x > 0.0) => Lags::List(v),
                    _ => {
                        return Err(frames::usage(format!(
                            "--lags: expected report, all or a list of lags in periods (1,2,5), not '{l}'"
                        )))
                    }
                }
            }
        };
    }
    if let Some(l) = a.get("--origins") {
        o.origins = match l {
            "tau" => Origins::Tau,
            "frame" => Origins::Frame,
            "first" => Origins::First,
            _ => {
                return Err(frames::usage(format!(
                    "--origins: expected tau, frame or first, not '{l}'"
                )))
            }
        };
    }
    Ok(o)
}

fn dims_name(d: [bool; 3]) -> String {
    ["x", "y", "z"]
        .iter()
        .zip(d)
        .filter(|(_, b)| *b)
        .map(|(n, _)| *n)
        .collect::<String>()
}

fn layer_name(l: Option<i64>) -> String {
    l.map(|n| n.to_string()).unwrap_or_else(|| "all".into())
}

/// Entry point: `sable analyze msd ...`.
pub fn main(args: &[String]) -> i32 {
    // `--com layer` (a space, as a physicist writes it) is `--com=layer`: --com alone stays a
    // flag, so that `--com DUMP` still reads DUMP
    frames::entry(command(), "msd-out", &com_words(args), run)
}

struct RunResult {
    name: String,
    a: Option<f64>,
    t: Option<f64>,
    curves: Vec<Curve>,
    nmax: i64,
}

/// `--com layer` and `--com pile` as `--com=layer` and `--com=pile`: `--com` alone stays as it
/// is (pile), so `--com DUMP` still reads DUMP; any other `--com=VALUE` is left to clap, which
/// refuses it as a bad command line (exit status 2).
fn com_words(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let w = args[i].as_str();
        match (w, args.get(i + 1).map(|s| s.as_str())) {
            ("--com", Some(v @ ("layer" | "pile"))) => {
                out.push(format!("--com={v}"));
                i += 1;
            }
            _ => out.push(w.to_string()),
        }
        i += 1;
    }
    out
}

/// A layer's points of a figure (None: the whole pile).
type LayerPoints = (Option<i64>, Vec<(f64, f64)>);

/// The mean height of each layer per frame (a bead's layer taken at the first frame).
#[derive(Clone, Debug)]
pub struct Height {
    /// None: the whole pile
    pub layer: Option<i64>,
    pub step: i64,
    /// (step - first step) / period
    pub periods: f64,
    /// mean z of the layer's beads (unwrapped, in the coordinates of the frames: diameters from the
    /// command line)
    pub mean_z: f64,
    pub beads: usize,
}

/// The mean z per frame of the beads of each layer of `o.layers`, the layers taken at the first
/// frame (the report's layers: a bead stays in the layer it started in). A layer with no bead
/// at the first frame gives no rows.
pub fn heights(fr: &Frames, clock: &Clock, o: &Options) -> Vec<Height> {
    if fr.is_empty() {
        return Vec::new();
    }
    let n = fr.natoms();
    let layer0: Vec<i64> = (0..n)
        .map(|i| layer_of(fr.wrapped(0, i)[2], o.floor, o.diameter))
        .collect();
    let nmax = top_layer(fr, 0, o.floor, o.diameter).clamp(1, 100_000);
    let wanted: Vec<Option<i64>> = match &o.layers {
        Layers::All => vec![None],
        Layers::Each => (1..=nmax).map(Some).collect(),
        Layers::List(v) => v.iter().map(|&n| Some(n)).collect(),
    };
    let step0 = fr.steps[0];
    let mut out = Vec::new();
    for w in wanted {
        let members: Vec<usize> = (0..n)
            .filter(|&i| w.is_none_or(|l| layer0[i] == l))
            .collect();
        if members.is_empty() {
            continue;
        }
        for f in 0..fr.len() {
            let z: f64 = members.iter().map(|&i| fr.pos[f][i][2]).sum();
            out.push(Height {
                layer: w,
                step: fr.steps[f],
                periods: (fr.steps[f] - step0) as f64 / clock.period_steps,
                mean_z: z / members.len() as f64,
                beads: members.len(),
            });
        }
    }
    out
}

fn run(a: &Args) -> Result<()> {
    if a.runs.is_empty() {
        return Err(frames::usage("no dump given"));
    }
    let o = parse_opts(a)?;
    let d = frames::diameter(a)?;
    let out = a.out_path("msd-out");
    let load = LoadOptions::of(a)?;
    let at = a.positive("--at", 200.0)?;
    let (fit_from, fit_to) = match a.get("--fit") {
        Some(v) => frames::parse_range(v, "--fit")?,
        None => (None, None),
    };
    if fit_from.is_some_and(|x| x < 0.0) {
        return Err(frames::usage(format!(
            "--fit: lags are periods from 0 up, not '{}'",
            a.get("--fit").unwrap_or_default()
        )));
    }
    let nmax = match a.opt_num("--nmax")? {
        None => None,
        Some(v) if v.fract() == 0.0 && (1.0..=100_000.0).contains(&v) => Some(v as i64),
        Some(_) => {
            return Err(frames::usage(format!(
                "--nmax: expected a layer number from 1 to 100000, not '{}'",
                a.get("--nmax").unwrap_or_default()
            )))
        }
    };
    let ndims = o.dims.iter().filter(|&&b| b).count();
    let mut results = Vec::new();
    let mut rows = Vec::new();
    let mut fit_rows = Vec::new();
    let mut height_rows = Vec::new();
    let mut height_series = Vec::new();
    for (k, r) in a.runs.iter().enumerate() {
        let t0 = std::time::Instant::now();
        let mut fr = frames::load_with(&r.patterns, &load)?;
        fr.in_diameters(d);
        let t_read = t0.elapsed().as_secs_f64();
        let clock = Clock::of(a, &fr)?;
        let name = r.name(k);
        frames::tell("msd", &format!("{name}: "), &fr);
        println!("{name}: {}", clock.describe());
        let curves = compute(&fr, &clock, &o)?;
        let hs = heights(&fr, &clock, &o);
        let mut by_layer: Vec<LayerPoints> = Vec::new();
        for h in &hs {
            height_rows.push(vec![
                name.clone(),
                layer_name(h.layer),
                h.step.to_string(),
                num(h.periods),
                num(h.mean_z),
                h.beads.to_string(),
            ]);
            match by_layer.last_mut() {
                Some((l, pts)) if *l == h.layer => pts.push((h.periods, h.mean_z)),
                _ => by_layer.push((h.layer, vec![(h.periods, h.mean_z)])),
            }
        }
        for (l, pts) in by_layer {
            height_series.push(series_of(&name, a.runs.len(), l, pts, Kind::Line));
        }
        let nmax = nmax.unwrap_or_else(|| top_layer(&fr, 0, o.floor, o.diameter));
        println!(
            "{name}: <dqm²> over {} ({}), origins {}, lags {}{}; read {:.1} s, computed {:.1} s",
            dims_name(o.dims),
            if ndims == 3 { "eq. 5.11" } else { "eq. 5.14" },
            match o.origins {
                Origins::Tau => "every τ (eq. 5.17)",
                Origins::Frame => "every frame",
                Origins::First => "the first frame only",
            },
            match o.lags {
                Lags::Report => "of eq. 5.16".to_string(),
                Lags::All => "every period".to_string(),
                Lags::List(_) => "as listed".to_string(),
            },
            match o.com {
                Com::No => "",
                Com::Pile => ", the drift of the pile's centre of mass subtracted (--com pile)",
                Com::Layer =>
                    ", the drift of each layer's own centre of mass subtracted (--com layer)",
            },
            t_read,
            t0.elapsed().as_secs_f64() - t_read
        );
        // the fit's default range: lags 1 to half the run, whatever lags the schedule has
        let span = clock.periods(fr.steps[fr.len() - 1], fr.steps[0]);
        let from = fit_from.unwrap_or(1.0);
        let to = fit_to.unwrap_or((span / 2.0).max(from));
        for c in &curves {
            for p in &c.points {
                rows.push(vec![
                    name.clone(),
                    layer_name(c.layer),
                    num(p.lag),
                    num(p.time),
                    num(p.msd),
                    num(p.parts[0]),
                    num(p.parts[1]),
                    num(p.parts[2]),
                    p.pairs.to_string(),
                    p.origins.to_string(),
                ]);
            }
            match fit(c, from, to, ndims) {
                Some(f) => {
                    println!(
                        "{name}: layer {}: alpha = {:.4} (log-log fit over lags {}..{} periods, {} points), D = {} diameters²/time unit (<dqm²> = {}·D·t)",
                        layer_name(c.layer),
                        f.alpha,
                        fmt_g(f.from),
                        fmt_g(f.to),
                        f.points,
                        fmt_g(f.d),
                        2 * ndims
                    );
                    fit_rows.push(vec![
                        name.clone(),
                        layer_name(c.layer),
                        num(f.alpha),
                        num(f.d),
                        num(f.prefactor),
                        num(f.from),
                        num(f.to),
                        f.points.to_string(),
                        dims_name(o.dims),
                    ]);
                }
                None => println!(
                    "{name}: layer {}: fewer than two lags in the fit range {}..{}: no fit",
                    layer_name(c.layer),
                    fmt_g(from),
                    fmt_g(to)
                ),
            }
        }
        results.push(RunResult {
            name,
            a: r.param("A"),
            t: r.param("T").or(Some(clock.period())),
            curves,
            nmax,
        });
    }
    plot::write_csv(
        &out.join("msd.csv"),
        &[
            "run",
            "layer",
            "lag_periods",
            "time",
            "msd",
            "msd_x",
            "msd_y",
            "msd_z",
            "pairs",
            "origins",
        ],
        &rows,
    )?;
    plot::write_csv(
        &out.join("fits.csv"),
        &[
            "run",
            "layer",
            "alpha",
            "D",
            "prefactor",
            "fit_from",
            "fit_to",
            "points",
            "dims",
        ],
        &fit_rows,
    )?;
    plot::write_csv(
        &out.join("height.csv"),
        &["run", "layer", "step", "time_periods", "mean_z", "beads"],
        &height_rows,
    )?;
    let mut written = vec![
        out.join("msd.csv").display().to_string(),
        out.join("fits.csv").display().to_string(),
        out.join("height.csv").display().to_string(),
    ];
    let plots = !a.has("--no-plots");
    if plots && !height_series.is_empty() {
        let fig = Figure {
            title: "Mean height of each layer's beads (layers at the first frame)".into(),
            xlabel: "time (periods T)".into(),
            ylabel: "mean z (D)".into(),
            colorbar: colour_bar(&height_series),
            series: height_series,
            ..Figure::default()
        };
        written.extend(plot::figure(&out.join("height"), &fig)?);
    }
    let ylab = format!("⟨dqm²⟩ in {} (D²)", dims_name(o.dims));
    if plots {
        let mut fig = Figure {
            title: "Mean square displacement".into(),
            xlabel: "lag τ (periods T)".into(),
            ylabel: ylab.clone(),
            logx: true,
            logy: true,
            series: Vec::new(),
            colorbar: None,
            ..Figure::default()
        };
        for r in &results {
            for c in &r.curves {
                fig.series.push(series_of(
                    &r.name,
                    results.len(),
                    c.layer,
                    c.points.iter().map(|p| (p.lag, p.msd)).collect(),
                    Kind::LinePoints,
                ));
            }
        }
        fig.colorbar = colour_bar(&fig.series);
        // a guide of slope 1 (diffusion) through the first curve's first point
        if let Some(p) = results
            .first()
            .and_then(|r| r.curves.first())
            .and_then(|c| c.points.first())
        {
            let lmax = results
                .iter()
                .flat_map(|r| r.curves.iter().flat_map(|c| c.points.iter().map(|p| p.lag)))
                .fold(1.0, f64::max);
            fig.series.push(Series::new(
                "slope 1",
                vec![(p.lag, p.msd), (lmax, p.msd * lmax / p.lag)],
                Kind::Guide,
            ));
        }
        written.extend(plot::figure(&out.join("msd"), &fig)?);
    }
    // the value at lag `at` of a curve (the nearest lag, said when not exact)
    let value_at = |c: &Curve| -> Option<(f64, f64)> {
        c.points
            .iter()
            .min_by(|p, q| (p.lag - at).abs().total_cmp(&(q.lag - at).abs()))
            .map(|p| (p.lag, p.msd))
    };
    // scalings over runs (figs. 5.22-5.24): the first curve of each run
    if results.len() > 1 {
        let mut srows = Vec::new();
        let mut used_s = at;
        let mut pts: [Vec<(f64, f64)>; 4] = Default::default();
        for r in &results {
            let Some(c) = r.curves.first() else { continue };
            let Some((lag, m)) = value_at(c) else {
                continue;
            };
            used_s = lag;
            let f = r.t.map(|t| 1.0 / t);
            let af2 = r.a.zip(f).map(|(a, f)| a * f * f);
            let afsq = r.a.zip(f).map(|(a, f)| (a * f).powi(2));
            srows.push(vec![
                r.name.clone(),
                layer_name(c.layer),
                r.a.map(num).unwrap_or_default(),
                r.t.map(num).unwrap_or_default(),
                f.map(num).unwrap_or_default(),
                af2.map(num).unwrap_or_default(),
                afsq.map(num).unwrap_or_default(),
                num(lag),
                num(m),
                f.map(|f| num(m / f)).unwrap_or_default(),
            ]);
            if let Some(a) = r.a {
                pts[0].push((a, m));
            }
            if let Some(t) = r.t {
                pts[1].push((t, m));
            }
            if let Some(x) = af2 {
                pts[2].push((x, m));
            }
            if let (Some(x), Some(f)) = (afsq, f) {
                pts[3].push((x, m / f));
            }
        }
        plot::write_csv(
            &out.join("scaling.csv"),
            &[
                "run",
                "layer",
                "A",
                "T",
                "f",
                "Af2",
                "Af_sq",
                "lag",
                "msd",
                "msd_over_f",
            ],
            &srows,
        )?;
        written.push(out.join("scaling.csv").display().to_string());
        if plots {
            let specs = [
                ("scaling_A", "A (diameters)", "<dqm²>", "fig. 5.22"),
                ("scaling_T", "T (time units)", "<dqm²>", "fig. 5.23"),
                ("scaling_Af2", "A f²", "<dqm²>", "fig. 5.24"),
                ("scaling_Af_sq", "(A f)²", "<dqm²> / f", "fig. 5.24 insert"),
            ];
            for (k, (stem, xl, yl, which)) in specs.iter().enumerate() {
                let mut p = pts[k].clone();
                if p.len() < 2 {
                    continue;
                }
                p.sort_by(|a, b| a.0.total_cmp(&b.0));
                let fig = Figure {
                    title: format!("<dqm²> at period {} ({which})", fmt_g(used_s)),
                    xlabel: xl.to_string(),
                    ylabel: yl.to_string(),
                    logx: true,
                    logy: true,
                    series: vec![Series::new("", p, Kind::LinePoints)],
                    colorbar: None,
                    ..Figure::default()
                };
                written.extend(plot::figure(&out.join(stem), &fig)?);
            }
        }
    }
    // depth (figs. 5.25-5.27): runs with several layers
    for r in &results {
        let layered: Vec<&Curve> = r.curves.iter().filter(|c| c.layer.is_some()).collect();
        if layered.len() < 2 {
            continue;
        }
        let suffix = if results.len() > 1 {
            format!("_{}", sanitize(&r.name))
        } else {
            String::new()
        };
        let mut drows = Vec::new();
        let mut at_pts = Vec::new();
        let mut used = at;
        for c in &layered {
            let n = c.layer.unwrap();
            if let Some((lag, m)) = value_at(c) {
                drows.push(vec![
                    r.name.clone(),
                    n.to_string(),
                    num(lag),
                    num(m),
                    (r.nmax - n).to_string(),
                    num((r.nmax - n) as f64 * m),
                ]);
                at_pts.push((n as f64, m));
                used = lag;
            }
        }
        let stem = format!("depth{suffix}");
        plot::write_csv(
            &out.join(format!("{stem}.csv")),
            &["run", "layer", "lag", "msd", "nmax_minus_n", "scaled_msd"],
            &drows,
        )?;
        written.push(out.join(format!("{stem}.csv")).display().to_string());
        if let Some((b, c0, rr)) = linear_fit(&at_pts) {
            println!(
                "{}: <dqm²> at period {} against layer n: slope {} per layer, R = {:.4} (fig. 5.26; n_max = {})",
                r.name,
                fmt_g(used),
                fmt_g(b),
                rr,
                r.nmax
            );
            if plots {
                let (n0, n1) = (at_pts[0].0, at_pts[at_pts.len() - 1].0);
                let fig = Figure {
                    title: format!("<dqm²> at period {} against layer (fig. 5.26)", fmt_g(used)),
                    xlabel: "layer n".into(),
                    ylabel: ylab.clone(),
                    series: vec![
                        Series::new("", at_pts.clone(), Kind::Points),
                        Series::new(
                            format!("linear fit, R = {rr:.3}"),
                            vec![(n0, c0 + b * n0), (n1, c0 + b * n1)],
                            Kind::Curve,
                        ),
                    ],
                    colorbar: None,
                    ..Figure::default()
                };
                written.extend(plot::figure(&out.join(&stem), &fig)?);
            }
        }
        if plots {
            let fig = Figure {
                title: format!("(n_max - n) <dqm²>, n_max = {} (fig. 5.27)", r.nmax),
                xlabel: "lag τ (periods T)".into(),
                ylabel: "(n_max − n) ⟨dqm²⟩ (D²)".into(),
                logx: true,
                logy: true,
                series: layered
                    .iter()
                    .map(|c| {
                        let n = c.layer.unwrap();
                        series_of(
                            &r.name,
                            1,
                            Some(n),
                            c.points
                                .iter()
                                .map(|p| (p.lag, (r.nmax - n) as f64 * p.msd))
                                .collect(),
                            Kind::Line,
                        )
                    })
                    .collect(),
                colorbar: None,
                ..Figure::default()
            };
            let fig = Figure {
                colorbar: colour_bar(&fig.series),
                ..fig
            };
            written.extend(plot::figure(
                &out.join(format!("depth_scaled{suffix}")),
                &fig,
            )?);
        }
    }
    println!("written: {}", written.join(" "));
    Ok(())
}

/// The series of a layer's curve: labelled by the layer (and the run, with several runs);
/// a layer of a single run carries its number, for a colour map ([`colour_bar`]).
fn series_of(
    run: &str,
    runs: usize,
    layer: Option<i64>,
    pts: Vec<(f64, f64)>,
    kind: Kind,
) -> Series {
    let label = match (layer, runs > 1) {
        (Some(n), false) => format!("layer {n}"),
        (Some(n), true) => format!("{run}, layer {n}"),
        (None, _) => run.to_string(),
    };
    let s = Series::new(label, pts, kind);
    match layer {
        Some(n) if runs == 1 => s.valued(n as f64),
        _ => s,
    }
}

/// Layers of one run are ordered: more than [`plot::LEGEND_MAX`] of them are coloured by a
/// colour map with a colour bar (22 layers would cycle a 10-colour palette, their legend
/// would fill the figure); fewer keep distinct colours and a legend.
fn colour_bar(series: &[Series]) -> Option<String> {
    (series.iter().filter(|s| s.value.is_some()).count() > plot::LEGEND_MAX)
        .then(|| "layer n".to_string())
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
