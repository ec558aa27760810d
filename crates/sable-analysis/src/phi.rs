//! `sable analyze phi`: the volume fraction ("compacité") of the report's §5.1: its profile
//! through horizontal slices, the bulk average, and its evolution over the frames with a test of
//! the steady state (§5.1.3).
//!
//! Each slice at height z_h is cut by the beads whose centre z_b is within a radius of it; a bead
//! covers the disc A_i = π((D/2)² - dz²), dz = |z_b - z_h| (eqs. 5.3-5.4), and the slice's
//! volume fraction is Φ_h = Σ A_i / L² (eqs. 5.2, 5.5, 5.6): the exact area of the section,
//! whatever the slice thickness, as in the report's Matlab program (3,000 slices by default).
//! The sides are periodic, so a disc cut by a side is whole on the other side: L² is the box's
//! Lx·Ly.
//!
//! The bulk value leaves out the bottom 10 diameters (the floor orders the first layers, fig.
//! 5.4) and the surface; the report's Φ = Σ Φ_h (§5.1.3) is this mean over the slices kept.

use super::cli;
use super::frames::{self, fmt_g, Args, Clock, Frames, LoadOptions};
use super::plot::{self, num, Figure, Kind, Series};
use rayon::prelude::*;
use sable_core::error::{Diag, Result};

/// The command line of `sable analyze phi`.
pub fn command() -> clap::Command {
    let c = cli::dumps_command(
        "phi",
        "The volume fraction of the report's §5.1: the profile Φ_h through horizontal slices \
         (eqs. 5.2-5.6, the exact disc cut by each slice), the bulk average, and Φ against \
         time with a steady-state test.",
        "phi-out",
        "Steady state: Φ is steady from the earliest frame (tried at every 5% of the run, up to \
its half) after which a straight-line fit of Φ against time drifts, over that window, by \
less than the scatter of Φ about the line (its standard deviation): Φ no longer drifts, \
within its noise. The output states the start, Φ's mean and scatter there, or that no such \
window exists.

Outputs (in DIR): profile.csv (height, Φ_h averaged over the frames, of the first and of the \
last frame), phi_time.csv (per frame: step, period, bulk Φ, surface height), \
profile.png/.svg (fig. 5.4), phi_time.png/.svg (fig. 5.5).

Example:
  sable analyze phi --run A=1.5 'vib_A1.5/dump/dump_vib_*.gz' \\
                    --run A=2 'vib_A2/dump/dump_vib_*.gz'",
    );
    cli::runs_args(cli::geometry_args(c))
        .arg(cli::opt(
            "slices",
            "N",
            "number of slices from the floor to the top of the pile [default: 3000, the report's]",
        ))
        .arg(cli::opt(
            "top",
            "Z",
            "top of the slices, in the dump's length unit [default: the highest bead's top over \
             the frames]",
        ))
        .arg(cli::opt(
            "bottom",
            "B",
            "diameters above the floor left out of the bulk average [default: 10, §5.1.2]",
        ))
        .arg(cli::opt(
            "surface",
            "S",
            "diameters below the surface left out of the bulk average [default: 2]; the \
             surface is the highest slice where Φ_h is still half the pile's median",
        ))
        .arg(
            cli::opt(
                "bulk",
                "A:B",
                "the heights of the bulk average, in the dump's length unit, instead of \
                 --bottom/--surface",
            )
            .allow_hyphen_values(true),
        )
}

/// Φ_h at the centres of `n` slices between `z0` and `z1` (eqs. 5.2-5.6).
pub fn profile(zs: &[f64], radius: f64, area: f64, z0: f64, z1: f64, n: usize) -> Vec<f64> {
    let h = (z1 - z0) / n as f64;
    let mut phi = vec![0.0; n];
    let r2 = radius * radius;
    for &zb in zs {
        // slices k with |z0 + (k + 1/2) h - zb| < R
        let ka = ((zb - radius - z0) / h - 0.5).ceil().max(0.0) as i64;
        let kb = ((zb + radius - z0) / h - 0.5).floor().min(n as f64 - 1.0) as i64;
        for k in ka..=kb {
            let dz = z0 + (k as f64 + 0.5) * h - zb; // eq. 5.3
            let a = r2 - dz * dz;
            if a > 0.0 {
                phi[k as usize] += a; // eq. 5.4 without π, applied once below
            }
        }
    }
    let f = std::f64::consts::PI / area;
    for p in phi.iter_mut() {
        *p *= f; // eqs. 5.5-5.6
    }
    phi
}

/// Slice heights (centres).
pub fn heights(z0: f64, z1: f64, n: usize) -> Vec<f64> {
    let h = (z1 - z0) / n as f64;
    (0..n).map(|k| z0 + (k as f64 + 0.5) * h).collect()
}

/// The surface: the highest slice where Φ_h is at least half the median of the nonzero Φ_h
/// above `above`.
pub fn surface(z: &[f64], phi: &[f64], above: f64) -> f64 {
    let mut v: Vec<f64> = z
        .iter()
        .zip(phi)
        .filter(|(z, p)| **z >= above && **p > 0.0)
        .map(|(_, p)| *p)
        .collect();
    if v.is_empty() {
        v = phi.iter().copied().filter(|p| *p > 0.0).collect();
    }
    if v.is_empty() {
        return z.first().copied().unwrap_or(0.0);
    }
    v.sort_by(f64::total_cmp);
    let half = v[v.len() / 2] / 2.0;
    z.iter()
        .zip(phi)
        .rev()
        .find(|(_, p)| **p >= half)
        .map(|(z, _)| *z)
        .unwrap_or(z[0])
}

/// Mean of Φ_h over heights in [a, b].
pub fn mean_between(z: &[f64], phi: &[f64], a: f64, b: f64) -> Option<f64> {
    let (mut s, mut n) = (0.0, 0usize);
    for (z, p) in z.iter().zip(phi) {
        if *z >= a && *z <= b {
            s += p;
            n += 1;
        }
    }
    (n > 0).then(|| s / n as f64)
}

/// The result of the steady-state test.
#[derive(Clone, Debug)]
pub struct Steady {
    /// index of the first frame of the steady window, None when Φ drifts in every window
    pub start: Option<usize>,
    pub mean: f64,
    pub scatter: f64,
    /// |slope| × window length of the window tested last (the steady one, or the last half)
    pub drift: f64,
}

/// The steady-state test (see HELP): windows [k, n) for k at every 5% of the run up to its half.
pub fn steady(t: &[f64], phi: &[f64]) -> Option<Steady> {
    let n = t.len();
    if n < 10 {
        return None;
    }
    let mut last = None;
    for j in 0..=10 {
        let k = j * n / 20;
        let pts: Vec<(f64, f64)> = (k..n).map(|i| (t[i], phi[i])).collect();
        let (b, c, _) = plot::linear_fit(&pts)?;
        let m = pts.len() as f64;
        let scatter = (pts
            .iter()
            .map(|p| (p.1 - (c + b * p.0)).powi(2))
            .sum::<f64>()
            / (m - 2.0))
            .sqrt();
        let drift = b.abs() * (t[n - 1] - t[k]);
        let mean = pts.iter().map(|p| p.1).sum::<f64>() / m;
        let sd = (pts.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / (m - 1.0)).sqrt();
        let s = Steady {
            start: Some(k),
            mean,
            scatter: sd,
            drift,
        };
        if drift < scatter {
            return Some(s);
        }
        last = Some(Steady { start: None, ..s });
    }
    last
}

struct RunPhi {
    name: String,
    z: Vec<f64>,
    mean: Vec<f64>,
    periods: Vec<f64>,
    bulk: Vec<f64>,
}

pub fn main(args: &[String]) -> i32 {
    frames::entry(command(), "phi-out", args, run)
}

/// Per-frame profiles of a run on one slice grid.
pub fn profiles(fr: &Frames, d: f64, z0: f64, z1: f64, n: usize) -> Vec<Vec<f64>> {
    (0..fr.len())
        .into_par_iter()
        .map(|f| {
            let zs: Vec<f64> = (0..fr.natoms()).map(|i| fr.wrapped(f, i)[2]).collect();
            let area = (fr.hi[f][0] - fr.lo[f][0]) * (fr.hi[f][1] - fr.lo[f][1]);
            profile(&zs, d / 2.0, area, z0, z1, n)
        })
        .collect()
}

fn run(a: &Args) -> Result<()> {
    if a.runs.is_empty() {
        return Err(frames::usage("no dump given"));
    }
    // lengths in diameters: the frames are divided by --diameter as they are read, and so are
    // the heights given in the dump's unit (--floor, --top, --bulk)
    let unit = frames::diameter(a)?;
    let d = 1.0;
    let floor = a.num("--floor", 0.0)? / unit;
    let nsl = a.num("--slices", 3000.0)?;
    if !(1.0..=1e7).contains(&nsl) || nsl.fract() != 0.0 {
        return Err(frames::usage(format!(
            "--slices: expected a whole number from 1 to 10,000,000, not '{}'",
            a.get("--slices").unwrap_or_default()
        )));
    }
    let nsl = nsl as usize;
    let bottom = a.num("--bottom", 10.0)?;
    let surf_cut = a.num("--surface", 2.0)?;
    let bulk = match a.get("--bulk") {
        Some(v) => {
            let (x, y) = frames::parse_range(v, "--bulk")?;
            Some((x.map(|x| x / unit), y.map(|y| y / unit)))
        }
        None => None,
    };
    let top_given = a.opt_num("--top")?.map(|t| t / unit);
    let out = a.out_path("phi-out");
    let lo = LoadOptions::of(a)?;
    let mut runs = Vec::new();
    let mut prow = Vec::new();
    let mut trow = Vec::new();
    for (k, r) in a.runs.iter().enumerate() {
        let name = r.name(k);
        let mut fr = frames::load_with(&r.patterns, &lo)?;
        fr.in_diameters(unit);
        let clock = Clock::of(a, &fr)?;
        frames::tell("phi", &format!("{name}: "), &fr);
        let top = match top_given {
            Some(t) => t,
            None => {
                let mut m = f64::NEG_INFINITY;
                for f in 0..fr.len() {
                    for i in 0..fr.natoms() {
                        m = m.max(fr.wrapped(f, i)[2]);
                    }
                }
                m + d / 2.0
            }
        };
        if top <= floor {
            return Err(Diag::new(format!(
                "the top of the slices ({} D) is not above the floor ({} D): --top, --floor",
                fmt_g(top),
                fmt_g(floor)
            )));
        }
        let z = heights(floor, top, nsl);
        let prof = profiles(&fr, d, floor, top, nsl);
        let mut mean = vec![0.0; nsl];
        for p in &prof {
            for (m, v) in mean.iter_mut().zip(p) {
                *m += v / prof.len() as f64;
            }
        }
        let mut periods = Vec::new();
        let mut bulks = Vec::new();
        for (f, p) in prof.iter().enumerate() {
            let zs = surface(&z, p, floor + bottom * d);
            let (lo, hi) = match bulk {
                Some((x, y)) => (
                    x.unwrap_or(floor + bottom * d),
                    y.unwrap_or(zs - surf_cut * d),
                ),
                None => (floor + bottom * d, zs - surf_cut * d),
            };
            let b = mean_between(&z, p, lo, hi).ok_or_else(|| {
                Diag::new(format!(
                    "{name}, step {}: no slice between the heights {} and {} for the bulk average (the pile is {} high: --bottom, --surface or --bulk)",
                    fr.steps[f],
                    fmt_g(lo),
                    fmt_g(hi),
                    fmt_g(zs - floor)
                ))
            })?;
            let t = clock.periods(fr.steps[f], fr.steps[0]);
            periods.push(t);
            bulks.push(b);
            trow.push(vec![
                name.clone(),
                fr.steps[f].to_string(),
                num(t),
                num(b),
                num(zs),
                num(lo),
                num(hi),
            ]);
            if f + 1 == fr.len() {
                println!(
                    "{name}: last frame (step {}): bulk Φ = {:.5} between heights {} and {} (surface at {}, {} slices of {})",
                    fr.steps[f],
                    b,
                    fmt_g(lo),
                    fmt_g(hi),
                    fmt_g(zs),
                    nsl,
                    fmt_g((top - floor) / nsl as f64)
                );
            }
        }
        for i in 0..nsl {
            prow.push(vec![
                name.clone(),
                num(z[i]),
                num(mean[i]),
                num(prof[0][i]),
                num(prof[prof.len() - 1][i]),
            ]);
        }
        let all_mean = bulks.iter().sum::<f64>() / bulks.len() as f64;
        println!(
            "{name}: bulk Φ over the {} frames: mean {:.5}; {}",
            bulks.len(),
            all_mean,
            clock.describe()
        );
        match steady(&periods, &bulks) {
            None => println!(
                "{name}: steady state: not tested (fewer than 10 frames)"
            ),
            Some(s) => match s.start {
                Some(k) => println!(
                    "{name}: steady state: yes, from period {} (frame {k}): Φ = {:.5} ± {:.5} (scatter); drift over the window {:.2e} < scatter about the trend",
                    fmt_g(periods[k]),
                    s.mean,
                    s.scatter,
                    s.drift
                ),
                None => println!(
                    "{name}: steady state: no: Φ still drifts by {:.2e} over the last half of the run, more than its scatter {:.2e}",
                    s.drift, s.scatter
                ),
            },
        }
        runs.push(RunPhi {
            name,
            z,
            mean,
            periods,
            bulk: bulks,
        });
    }
    plot::write_csv(
        &out.join("profile.csv"),
        &["run", "height", "phi_mean", "phi_first", "phi_last"],
        &prow,
    )?;
    plot::write_csv(
        &out.join("phi_time.csv"),
        &[
            "run",
            "step",
            "period",
            "phi_bulk",
            "surface",
            "bulk_from",
            "bulk_to",
        ],
        &trow,
    )?;
    let mut written = vec![
        out.join("profile.csv").display().to_string(),
        out.join("phi_time.csv").display().to_string(),
    ];
    if !a.has("--no-plots") {
        let fig = Figure {
            title: "Volume fraction against height (fig. 5.4)".into(),
            xlabel: "height z (D)".into(),
            ylabel: "volume fraction Φ_h, mean over the frames".into(),
            series: runs
                .iter()
                .map(|r| {
                    Series::new(
                        r.name.clone(),
                        r.z.iter().copied().zip(r.mean.iter().copied()).collect(),
                        Kind::Line,
                    )
                })
                .collect(),
            ..Figure::default()
        };
        written.extend(plot::figure(&out.join("profile"), &fig)?);
        let fig = Figure {
            title: "Bulk volume fraction against time (fig. 5.5)".into(),
            xlabel: "time (periods T)".into(),
            ylabel: "bulk volume fraction Φ".into(),
            series: runs
                .iter()
                .map(|r| {
                    Series::new(
                        r.name.clone(),
                        r.periods
                            .iter()
                            .copied()
                            .zip(r.bulk.iter().copied())
                            .collect(),
                        Kind::LinePoints,
                    )
                })
                .collect(),
            ..Figure::default()
        };
        written.extend(plot::figure(&out.join("phi_time"), &fig)?);
    }
    println!("written: {}", written.join(" "));
    Ok(())
}
