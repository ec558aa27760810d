//! `sable analyze displacement`: the distributions of the displacements δx and δxy = √(δx²+δy²)
//! over an interval, per layer, with fits of a Gaussian and of Student's t (report §5.3.1,
//! eq. 5.9, figs. 5.10-5.12); and `sable analyze trajectory`: the paths of chosen beads (§5.3.2,
//! figs. 5.13-5.14).
//!
//! Both fits are by maximum likelihood: the Gaussian's mean and standard deviation in closed
//! form; Student's t (location ⟨δx⟩, scale σ_x, degrees of freedom ν) by the EM iteration for
//! (⟨δx⟩, σ_x) at fixed ν, and a golden-section search of ν on the profile likelihood. The
//! report's eq. 5.9 prints the normalisation as Γ((ν+1)/2)/(σ√(νπ)); the density needs a
//! Γ(ν/2) more in the denominator, as written here. Which fits better is told by Akaike's
//! criterion AIC = 2k - 2 ln L (k = 2 and 3 parameters): the lower wins, so the t must earn its
//! third parameter.

use super::cli;
use super::frames::{self, fmt_g, layer_of, Args, Clock, Frames, Layers, LoadOptions};
use super::plot::{self, num, Figure, Kind, Series};
/// ln Γ (the Voronoi gamma fits' own), for eq. 5.9
pub use crate::voronoi::gamma::ln_gamma;
use sable_core::error::{Diag, Result};

/// The command line of `sable analyze displacement`.
pub fn command() -> clap::Command {
    let c = cli::dumps_command(
        "displacement",
        "Distributions of the displacements δx and δxy = √(δx²+δy²) of the report's §5.3.1 \
         over an interval, per layer (the layer at the start), with Gaussian and Student's t \
         fits of δx (eq. 5.9), their parameters, and which fits better (figs. 5.10-5.12).",
        "displacement-out",
        "Outputs: histograms.csv (layer, quantity dx|dxy, bin centre, density, the two fitted \
densities for dx), fits.csv (per layer: beads, ⟨δx⟩, the Gaussian's μ σ, the t's μ σ ν, ln L \
and AIC of each, the better one, ⟨δxy⟩ as in the insert of fig. 5.10), dx.png, dxy.png \
(figs. 5.11, 5.10), dx_fit.png (fig. 5.12, first layer, log scale). Both tables name the run \
in their first column. Lengths are in diameters (--diameter).

Example:
  sable analyze displacement 'dump/dump_vib_*.gz' --interval 10 --pool \\
                             --layers 5,10,15",
    );
    cli::runs_args(cli::geometry_args(c))
        .arg(cli::opt(
            "from",
            "P",
            "start of the interval, in periods from the first frame [default: 0]",
        ))
        .arg(cli::opt(
            "interval",
            "P",
            "its length in periods [default: to the last frame]",
        ))
        .arg(cli::flag(
            "pool",
            "pool every interval [P0 + kP, P0 + (k+1)P] of the run (more statistics)",
        ))
        .arg(cli::opt(
            "layers",
            "L",
            "all (the whole pile, default), each, N, A:B or A,B,C (layer n: thickness D, n = 1 \
             at the floor)",
        ))
        .arg(cli::opt("bins", "N", "histogram bins [default: 60]"))
}

/// The command line of `sable analyze trajectory`.
pub fn trajectory_command() -> clap::Command {
    let c = cli::dumps_command(
        "trajectory",
        "The paths of chosen beads (by id), unwrapped, relative to their start (report §5.3.2, \
         figs. 5.13-5.14). The ids are the first words (sable analyze trajectory 12 40 \
         DUMP...), or --ids, or --pick-layers.",
        "trajectory-out",
        "Outputs: trajectory.csv (run, id, step, period, x y z unwrapped, the displacement from \
the start, in diameters), trajectory_xy.png (fig. 5.14, x and y at one scale, each path from \
its start to a dot at its end), trajectory_z.png (z against time, fig. 5.13).

Example:
  sable analyze trajectory --pick-layers 5,25,45 'dump/dump_vib_*.gz'",
    );
    cli::runs_args(cli::geometry_args(c))
        .arg(cli::opt("ids", "A,B,C", "the ids of the beads"))
        .arg(cli::opt(
            "pick-layers",
            "L",
            "one bead per layer of L (5,25,45): the one nearest the box's axis at the first \
             frame (fig. 5.13: beads at three heights)",
        ))
}

/// A fitted Gaussian.
#[derive(Clone, Copy, Debug)]
pub struct Gauss {
    pub mu: f64,
    pub sigma: f64,
    pub ln_l: f64,
}

impl Gauss {
    pub fn pdf(&self, x: f64) -> f64 {
        let z = (x - self.mu) / self.sigma;
        (-0.5 * z * z).exp() / (self.sigma * (2.0 * std::f64::consts::PI).sqrt())
    }
    pub fn aic(&self) -> f64 {
        4.0 - 2.0 * self.ln_l
    }
}

/// A fitted Student's t (eq. 5.9).
#[derive(Clone, Copy, Debug)]
pub struct StudentT {
    pub mu: f64,
    pub sigma: f64,
    pub nu: f64,
    pub ln_l: f64,
}

fn t_ln_norm(sigma: f64, nu: f64) -> f64 {
    ln_gamma((nu + 1.0) / 2.0)
        - ln_gamma(nu / 2.0)
        - sigma.ln()
        - 0.5 * (nu * std::f64::consts::PI).ln()
}

impl StudentT {
    pub fn pdf(&self, x: f64) -> f64 {
        let z = (x - self.mu) / self.sigma;
        (t_ln_norm(self.sigma, self.nu) - (self.nu + 1.0) / 2.0 * (1.0 + z * z / self.nu).ln())
            .exp()
    }
    pub fn aic(&self) -> f64 {
        6.0 - 2.0 * self.ln_l
    }
}

pub fn fit_gauss(x: &[f64]) -> Option<Gauss> {
    let n = x.len() as f64;
    if x.len() < 2 {
        return None;
    }
    let mu = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / n; // the MLE
    if var <= 0.0 {
        return None;
    }
    let sigma = var.sqrt();
    let ln_l = -0.5 * n * (2.0 * std::f64::consts::PI * var).ln() - 0.5 * n;
    Some(Gauss { mu, sigma, ln_l })
}

fn t_ln_l(x: &[f64], mu: f64, sigma: f64, nu: f64) -> f64 {
    let c = t_ln_norm(sigma, nu);
    x.iter()
        .map(|v| {
            let z = (v - mu) / sigma;
            c - (nu + 1.0) / 2.0 * (1.0 + z * z / nu).ln()
        })
        .sum()
}

/// EM for (μ, σ) at fixed ν, from a start.
fn t_em(x: &[f64], nu: f64, mut mu: f64, mut sigma: f64) -> (f64, f64) {
    let n = x.len() as f64;
    for _ in 0..500 {
        let (mut sw, mut swx) = (0.0, 0.0);
        let w: Vec<f64> = x
            .iter()
            .map(|v| {
                let z = (v - mu) / sigma;
                (nu + 1.0) / (nu + z * z)
            })
            .collect();
        for (wi, v) in w.iter().zip(x) {
            sw += wi;
            swx += wi * v;
        }
        let mu1 = swx / sw;
        let s2: f64 = w
            .iter()
            .zip(x)
            .map(|(wi, v)| wi * (v - mu1).powi(2))
            .sum::<f64>()
            / n;
        let s1 = s2.sqrt();
        let done = (mu1 - mu).abs() < 1e-12 * sigma && (s1 - sigma).abs() < 1e-12 * sigma;
        mu = mu1;
        sigma = s1;
        if done || sigma <= 0.0 {
            break;
        }
    }
    (mu, sigma)
}

/// The range of ν searched by [`fit_student`].
pub const NU_MIN: f64 = 0.3;
pub const NU_MAX: f64 = 1000.0;

impl StudentT {
    /// ν ran to an end of its search range: above, the data have no heavier tails than a
    /// Gaussian's (the t tends to the Gaussian as ν grows); below, tails heavier than any t's.
    pub fn at_bound(&self) -> Option<f64> {
        if self.nu > 0.99 * NU_MAX {
            Some(NU_MAX)
        } else if self.nu < 1.01 * NU_MIN {
            Some(NU_MIN)
        } else {
            None
        }
    }
    /// ν for the outputs: `ν = 3.21`, or at its bound, said as such.
    pub fn nu_text(&self, digits: usize) -> String {
        match self.at_bound() {
            Some(b) if b == NU_MAX => format!("ν at its bound {b} (the Gaussian limit)"),
            Some(b) => format!("ν at its bound {b}"),
            None => format!("ν = {:.digits$}", self.nu),
        }
    }
}

/// Maximum-likelihood Student's t: ν searched in [NU_MIN, NU_MAX] = [0.3, 1000] (log scale).
pub fn fit_student(x: &[f64]) -> Option<StudentT> {
    if x.len() < 3 {
        return None;
    }
    let mut s: Vec<f64> = x.to_vec();
    s.sort_by(f64::total_cmp);
    let med = s[s.len() / 2];
    let mut dev: Vec<f64> = s.iter().map(|v| (v - med).abs()).collect();
    dev.sort_by(f64::total_cmp);
    let mad = 1.4826 * dev[dev.len() / 2];
    let sigma0 = if mad > 0.0 {
        mad
    } else {
        fit_gauss(x).map(|g| g.sigma)?
    };
    let prof = |lnu: f64| -> (f64, f64, f64) {
        let nu = lnu.exp();
        let (m, sg) = t_em(x, nu, med, sigma0);
        (t_ln_l(x, m, sg, nu), m, sg)
    };
    // golden section on ln ν (maximising ln L)
    let (mut a, mut b) = (NU_MIN.ln(), NU_MAX.ln());
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let mut fc = prof(c).0;
    let mut fd = prof(d).0;
    for _ in 0..40 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = prof(c).0;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = prof(d).0;
        }
    }
    let lnu = (a + b) / 2.0;
    let (ln_l, mu, sigma) = prof(lnu);
    Some(StudentT {
        mu,
        sigma,
        nu: lnu.exp(),
        ln_l,
    })
}

/// The range of a histogram of `x`: from the smallest to the largest value, unless a few
/// outliers would squeeze the data into a few of the bins: then the central 99.9% of the
/// values widened by 5 times its width on each side. Returns (lo, hi, values outside).
pub fn histogram_range(x: &[f64]) -> (f64, f64, usize) {
    let mut s: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
    if s.is_empty() {
        return (-0.5, 0.5, 0);
    }
    s.sort_by(f64::total_cmp);
    let (lo, hi) = (s[0], s[s.len() - 1]);
    if hi <= lo {
        return (lo - 0.5, hi + 0.5, 0);
    }
    let q = |p: f64| s[((s.len() - 1) as f64 * p).round() as usize];
    let (a, b) = (q(0.0005), q(0.9995));
    let w = b - a;
    if w > 0.0 && hi - lo > 11.0 * w {
        let (a, b) = ((a - 5.0 * w).max(lo), (b + 5.0 * w).min(hi));
        let out = s.iter().filter(|&&v| v < a || v > b).count();
        return (a, b, out);
    }
    (lo, hi, 0)
}

/// A histogram as a density: (bin centres, densities).
pub fn histogram(x: &[f64], bins: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let w = (hi - lo) / bins as f64;
    let mut c = vec![0usize; bins];
    for &v in x {
        let k = ((v - lo) / w).floor();
        if k >= 0.0 && (k as usize) < bins {
            c[k as usize] += 1;
        } else if v == hi {
            c[bins - 1] += 1;
        }
    }
    let n = x.len() as f64;
    (0..bins)
        .map(|k| (lo + (k as f64 + 0.5) * w, c[k] as f64 / (n * w)))
        .collect()
}

pub fn main(args: &[String]) -> i32 {
    frames::entry(command(), "displacement-out", args, run)
}

/// The (origin, end) frame pairs of the interval options.
fn pairs(a: &Args, fr: &Frames, clock: &Clock) -> Result<Vec<(usize, usize)>> {
    let from = a.num("--from", 0.0)?;
    let s0 = fr.steps[0] + (from * clock.period_steps).round() as i64;
    let last = *fr.steps.last().unwrap();
    let len = match a.opt_num("--interval")? {
        Some(p) if p > 0.0 => (p * clock.period_steps).round() as i64,
        Some(_) => {
            return Err(frames::usage(format!(
                "--interval: expected a positive number of periods, not '{}'",
                a.get("--interval").unwrap_or_default()
            )))
        }
        None => last - s0,
    };
    let mut v = Vec::new();
    let mut s = s0;
    while s + len <= last && len > 0 {
        match (fr.frame_of(s), fr.frame_of(s + len)) {
            (Some(f0), Some(f1)) => v.push((f0, f1)),
            _ if v.is_empty() && !a.has("--pool") => {
                return Err(Diag::new(format!(
                    "no frame at step {} or {} (the interval's ends): --from and --interval are in periods of {} steps",
                    s,
                    s + len,
                    fmt_g(clock.period_steps)
                )))
            }
            _ => {}
        }
        if !a.has("--pool") {
            break;
        }
        s += len;
    }
    if v.is_empty() {
        return Err(Diag::new(
            "the interval does not fit in the run (--from, --interval)",
        ));
    }
    Ok(v)
}

fn run(a: &Args) -> Result<()> {
    let run = a.one_run("displacement")?;
    // lengths in diameters: the frames are divided by --diameter as they are read
    let unit = frames::diameter(a)?;
    let d = 1.0;
    let floor = a.num("--floor", 0.0)? / unit;
    let bins = a.num("--bins", 60.0)?;
    if !(2.0..=1e6).contains(&bins) || bins.fract() != 0.0 {
        return Err(frames::usage(format!(
            "--bins: expected a whole number from 2 to 1,000,000, not '{}'",
            a.get("--bins").unwrap_or_default()
        )));
    }
    let bins = bins as usize;
    let layers = frames::parse_layers(a.get("--layers").unwrap_or("all"))?;
    let out = a.out_path("displacement-out");
    let load = LoadOptions::of(a)?;
    let mut fr = frames::load_with(&run.patterns, &load)?;
    fr.in_diameters(unit);
    let clock = Clock::of(a, &fr)?;
    frames::tell("displacement", "", &fr);
    println!("{}", clock.describe());
    let pr = pairs(a, &fr, &clock)?;
    println!(
        "interval: {} pair(s) of frames, {} periods each (steps {}..{} first)",
        pr.len(),
        fmt_g(clock.periods(fr.steps[pr[0].1], fr.steps[pr[0].0])),
        fr.steps[pr[0].0],
        fr.steps[pr[0].1]
    );
    let top = (0..fr.natoms())
        .map(|i| layer_of(fr.wrapped(pr[0].0, i)[2], floor, d))
        .max()
        .unwrap_or(1);
    let wanted: Vec<Option<i64>> = match &layers {
        Layers::All => vec![None],
        Layers::Each => (1..=top.clamp(1, 100_000)).map(Some).collect(),
        Layers::List(v) => v.iter().map(|&n| Some(n)).collect(),
    };
    let mut samples: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); wanted.len()];
    for &(f0, f1) in &pr {
        for i in 0..fr.natoms() {
            let l = layer_of(fr.wrapped(f0, i)[2], floor, d);
            let dx = fr.pos[f1][i][0] - fr.pos[f0][i][0];
            let dy = fr.pos[f1][i][1] - fr.pos[f0][i][1];
            for (k, w) in wanted.iter().enumerate() {
                if w.is_none_or(|n| n == l) {
                    samples[k].0.push(dx);
                    samples[k].1.push((dx * dx + dy * dy).sqrt());
                }
            }
        }
    }
    let lname = |w: Option<i64>| w.map(|n| n.to_string()).unwrap_or_else(|| "all".into());
    let rname = run.name(0);
    let mut hrows = Vec::new();
    let mut frows = Vec::new();
    let mut fig_dx = Figure {
        title: "Distribution of δx (fig. 5.11)".into(),
        xlabel: "δx (D)".into(),
        ylabel: "P(δx) (1/D)".into(),
        logy: true,
        ..Figure::default()
    };
    let mut fig_dxy = Figure {
        title: "Distribution of δxy (fig. 5.10)".into(),
        xlabel: "δxy (D)".into(),
        ylabel: "P(δxy) (1/D)".into(),
        ..Figure::default()
    };
    if wanted.len() > plot::LEGEND_MAX {
        fig_dx.colorbar = Some("layer n".into());
        fig_dxy.colorbar = Some("layer n".into());
    }
    let mut fit_fig: Option<Figure> = None;
    for (k, w) in wanted.iter().enumerate() {
        let (dx, dxy) = &samples[k];
        if dx.len() < 3 {
            println!("layer {}: {} bead(s): no distribution", lname(*w), dx.len());
            continue;
        }
        let g = fit_gauss(dx);
        let t = fit_student(dx);
        let (lo, hi, outside) = histogram_range(dx);
        if outside > 0 {
            println!(
                "layer {}: {outside} of {} δx beyond the histogram's range {}..{} (more than 5 times the central 99.9% from it: outliers, counted in the fits and the density's normalisation)",
                lname(*w),
                dx.len(),
                fmt_g(lo),
                fmt_g(hi)
            );
        }
        let h = histogram(dx, bins, lo, hi);
        for &(x, p) in &h {
            hrows.push(vec![
                rname.clone(),
                lname(*w),
                "dx".into(),
                num(x),
                num(p),
                g.map(|g| num(g.pdf(x))).unwrap_or_default(),
                t.map(|t| num(t.pdf(x))).unwrap_or_default(),
            ]);
        }
        let hxy_hi = histogram_range(dxy).1.max(1e-12);
        let hxy = histogram(dxy, bins, 0.0, hxy_hi);
        for &(x, p) in &hxy {
            hrows.push(vec![
                rname.clone(),
                lname(*w),
                "dxy".into(),
                num(x),
                num(p),
                String::new(),
                String::new(),
            ]);
        }
        let mean_dx = dx.iter().sum::<f64>() / dx.len() as f64;
        let mean_dxy = dxy.iter().sum::<f64>() / dxy.len() as f64;
        let better = match (g, t) {
            (Some(g), Some(t)) => {
                if t.aic() < g.aic() {
                    "student"
                } else {
                    "gauss"
                }
            }
            _ => "",
        };
        if let (Some(g), Some(t)) = (g, t) {
            println!(
                "layer {}: {} beads, <δx> = {}, <δxy> = {}; Gauss μ = {} σ = {} (AIC {:.1}); Student μ = {} σ = {} {} (AIC {:.1}): {} fits better (ΔAIC = {:.1})",
                lname(*w),
                dx.len(),
                fmt_g(mean_dx),
                fmt_g(mean_dxy),
                fmt_g(g.mu),
                fmt_g(g.sigma),
                g.aic(),
                fmt_g(t.mu),
                fmt_g(t.sigma),
                t.nu_text(3),
                t.aic(),
                if better == "student" { "Student's t" } else { "the Gaussian" },
                (g.aic() - t.aic()).abs()
            );
        }
        frows.push(vec![
            rname.clone(),
            lname(*w),
            dx.len().to_string(),
            num(mean_dx),
            num(mean_dxy),
            g.map(|g| num(g.mu)).unwrap_or_default(),
            g.map(|g| num(g.sigma)).unwrap_or_default(),
            g.map(|g| num(g.ln_l)).unwrap_or_default(),
            g.map(|g| num(g.aic())).unwrap_or_default(),
            t.map(|t| num(t.mu)).unwrap_or_default(),
            t.map(|t| num(t.sigma)).unwrap_or_default(),
            t.map(|t| num(t.nu)).unwrap_or_default(),
            t.map(|t| num(t.ln_l)).unwrap_or_default(),
            t.map(|t| num(t.aic())).unwrap_or_default(),
            better.into(),
        ]);
        let label = match w {
            Some(n) => format!("layer {n}"),
            None => format!("{}, all layers", run.name(0)),
        };
        // many layers: lines only, 60 markers a layer would hide one another
        let kind = if wanted.len() > plot::LEGEND_MAX {
            Kind::Line
        } else {
            Kind::LinePoints
        };
        let (a, b) = (
            Series::new(label.clone(), h.clone(), kind),
            Series::new(label, hxy, kind),
        );
        // many ordered layers: a colour map and a colour bar, not a palette and a legend
        let (a, b) = match w {
            Some(n) if wanted.len() > plot::LEGEND_MAX => {
                (a.valued(*n as f64), b.valued(*n as f64))
            }
            _ => (a, b),
        };
        fig_dx.series.push(a);
        fig_dxy.series.push(b);
        if fit_fig.is_none() {
            let xs: Vec<f64> = (0..400)
                .map(|i| lo + (hi - lo) * i as f64 / 399.0)
                .collect();
            // the fitted densities down to a tenth of the smallest density one bead makes in a
            // bin: below that the curves say nothing the data can show (a Gaussian's tail
            // reaches 1e-300 within the range of a few outliers)
            let floor = 0.1 / (dx.len() as f64 * (hi - lo) / bins as f64);
            let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
                xs.iter()
                    .map(|&x| (x, f(x)))
                    .map(|(x, p)| (x, if p >= floor { p } else { f64::NAN }))
                    .collect()
            };
            let mut s = vec![Series::new(
                match w {
                    Some(n) => format!("δx, layer {n}"),
                    None => format!("δx, {}", run.name(0)),
                },
                h.iter().copied().filter(|p| p.1 > 0.0).collect(),
                Kind::Points,
            )];
            if let Some(g) = g {
                s.push(Series::new(
                    format!("Gauss σ = {}", fmt_g(g.sigma)),
                    curve(&|x| g.pdf(x)),
                    Kind::Curve,
                ));
            }
            if let Some(t) = t {
                s.push(Series::new(
                    format!("Student σ = {}, {}", fmt_g(t.sigma), t.nu_text(2)),
                    curve(&|x| t.pdf(x)),
                    Kind::Curve,
                ));
            }
            fit_fig = Some(Figure {
                title: "δx with Gaussian and Student's t fits (fig. 5.12, eq. 5.9)".into(),
                xlabel: "δx (D)".into(),
                ylabel: "P(δx) (1/D)".into(),
                logy: true,
                series: s,
                ..Figure::default()
            });
        }
    }
    plot::write_csv(
        &out.join("histograms.csv"),
        &[
            "run", "layer", "quantity", "bin", "density", "gauss", "student",
        ],
        &hrows,
    )?;
    plot::write_csv(
        &out.join("fits.csv"),
        &[
            "run",
            "layer",
            "beads",
            "mean_dx",
            "mean_dxy",
            "gauss_mu",
            "gauss_sigma",
            "gauss_lnL",
            "gauss_AIC",
            "student_mu",
            "student_sigma",
            "student_nu",
            "student_lnL",
            "student_AIC",
            "better",
        ],
        &frows,
    )?;
    let mut written = vec![
        out.join("histograms.csv").display().to_string(),
        out.join("fits.csv").display().to_string(),
    ];
    if !a.has("--no-plots") {
        written.extend(plot::figure(&out.join("dx"), &fig_dx)?);
        written.extend(plot::figure(&out.join("dxy"), &fig_dxy)?);
        if let Some(f) = fit_fig {
            written.extend(plot::figure(&out.join("dx_fit"), &f)?);
        }
    }
    println!("written: {}", written.join(" "));
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// sable analyze trajectory

pub fn trajectory_main(args: &[String]) -> i32 {
    frames::entry(trajectory_command(), "trajectory-out", args, trajectory)
}

fn trajectory(a: &Args) -> Result<()> {
    // leading whole numbers that are not files are bead ids, the other words the dumps
    let mut ids: Vec<i64> = Vec::new();
    let mut dumps = Vec::new();
    for w in &a.words {
        match w.parse::<i64>() {
            Ok(id) if dumps.is_empty() && !std::path::Path::new(w).exists() => ids.push(id),
            _ => dumps.push(w.clone()),
        }
    }
    if let Some(v) = a.get("--ids") {
        for w in v.split(',') {
            ids.push(w.trim().parse().map_err(|_| {
                frames::usage(format!("--ids: expected bead ids like 12,40,7, not '{v}'"))
            })?);
        }
    }
    // the run: the dumps after the ids, or one --run (cli::parse made the words a run too)
    let mut runs: Vec<frames::RunArg> = Vec::new();
    if !dumps.is_empty() {
        runs.push(frames::RunArg {
            label: a.get("--label").map(String::from),
            patterns: dumps,
        });
    }
    runs.extend(
        a.runs
            .iter()
            .skip(usize::from(!a.words.is_empty()))
            .cloned(),
    );
    let run = match runs.as_slice() {
        [r] => r.clone(),
        [] => return Err(frames::usage("no dump given")),
        _ => return Err(frames::usage(
            "sable analyze trajectory reads the dumps of one run (one --run, or the dumps alone)",
        )),
    };
    let name = run.name(0);
    // lengths in diameters: the frames are divided by --diameter as they are read
    let unit = frames::diameter(a)?;
    let d = 1.0;
    let floor = a.num("--floor", 0.0)? / unit;
    let picks = match a.get("--pick-layers") {
        None => None,
        Some(v) => match frames::parse_layers(v)? {
            Layers::List(ls) => Some(ls),
            _ => {
                return Err(frames::usage(format!(
                    "--pick-layers: give layers, like 5,25,45, not '{v}'"
                )))
            }
        },
    };
    if ids.is_empty() && picks.is_none() {
        return Err(frames::usage(
            "no bead chosen: give ids (sable analyze trajectory 12 40 DUMP...), --ids or --pick-layers",
        ));
    }
    let out = a.out_path("trajectory-out");
    let mut fr = frames::load_with(&run.patterns, &LoadOptions::of(a)?)?;
    fr.in_diameters(unit);
    let clock = Clock::of(a, &fr)?;
    frames::tell("trajectory", "", &fr);
    println!("{}", clock.describe());
    if let Some(ls) = picks {
        let cx = (fr.lo[0][0] + fr.hi[0][0]) / 2.0;
        let cy = (fr.lo[0][1] + fr.hi[0][1]) / 2.0;
        for n in ls {
            let r = |k: usize| {
                let p = fr.wrapped(0, k);
                (p[0] - cx).powi(2) + (p[1] - cy).powi(2)
            };
            let best = (0..fr.natoms())
                .filter(|&i| layer_of(fr.wrapped(0, i)[2], floor, d) == n)
                .min_by(|&i, &j| r(i).total_cmp(&r(j)));
            match best {
                Some(i) => {
                    println!("layer {n}: bead {} (nearest the box's axis)", fr.ids[i]);
                    ids.push(fr.ids[i]);
                }
                None => println!("layer {n}: no bead at the first frame"),
            }
        }
    }
    if ids.is_empty() {
        return Err(Diag::new(
            "no bead in the layers of --pick-layers at the first frame",
        ));
    }
    let mut rows = Vec::new();
    let mut xy = Vec::new();
    let mut ends = Vec::new();
    let mut zt = Vec::new();
    for (k, id) in ids.iter().enumerate() {
        let i = fr.ids.binary_search(id).map_err(|_| {
            Diag::new(format!(
                "bead {id} is not in every frame of the dumps (ids {}..{})",
                fr.ids[0],
                fr.ids[fr.natoms() - 1]
            ))
        })?;
        let p0 = fr.pos[0][i];
        let mut path = Vec::new();
        let mut zs = Vec::new();
        for f in 0..fr.len() {
            let p = fr.pos[f][i];
            let t = clock.periods(fr.steps[f], fr.steps[0]);
            rows.push(vec![
                name.clone(),
                id.to_string(),
                fr.steps[f].to_string(),
                num(t),
                num(p[0]),
                num(p[1]),
                num(p[2]),
                num(p[0] - p0[0]),
                num(p[1] - p0[1]),
                num(p[2] - p0[2]),
            ]);
            path.push((p[0] - p0[0], p[1] - p0[1]));
            zs.push((t, p[2]));
        }
        let span = path
            .iter()
            .map(|q| (q.0 * q.0 + q.1 * q.1).sqrt())
            .fold(0.0, f64::max);
        let last = path[path.len() - 1];
        let layer = layer_of(fr.wrapped(0, i)[2], floor, d);
        println!(
            "bead {id}: layer {layer} at the start; moved δx = {}, δy = {} (furthest {} from its start)",
            fmt_g(last.0),
            fmt_g(last.1),
            fmt_g(span)
        );
        // each bead in its colour, its end a dot of that colour
        let c = plot::palette(k);
        let label = format!("bead {id}, layer {layer}");
        xy.push(Series::new(label.clone(), path, Kind::Line).coloured(c));
        ends.push(Series::new("", vec![last], Kind::Points).coloured(c));
        zt.push(Series::new(label, zs, Kind::Line).coloured(c));
    }
    // every path starts at (0, 0): one black dot
    xy.extend(ends);
    xy.push(
        Series::new(
            "start (0, 0); each path ends at a dot of its colour",
            vec![(0.0, 0.0)],
            Kind::Points,
        )
        .coloured((0, 0, 0)),
    );
    plot::write_csv(
        &out.join("trajectory.csv"),
        &[
            "run", "id", "step", "period", "x", "y", "z", "dx", "dy", "dz",
        ],
        &rows,
    )?;
    let mut written = vec![out.join("trajectory.csv").display().to_string()];
    if !a.has("--no-plots") {
        written.extend(plot::figure(
            &out.join("trajectory_xy"),
            &Figure {
                title: format!("Trajectories in x, y from the start, {name} (fig. 5.14)"),
                xlabel: "x − x₀ (D)".into(),
                ylabel: "y − y₀ (D)".into(),
                series: xy,
                equal_scales: true,
                ..Figure::default()
            },
        )?);
        written.extend(plot::figure(
            &out.join("trajectory_z"),
            &Figure {
                title: format!("Height against time, {name} (fig. 5.13)"),
                xlabel: "time (periods T)".into(),
                ylabel: "z (D)".into(),
                series: zt,
                ..Figure::default()
            },
        )?);
    }
    println!("written: {}", written.join(" "));
    Ok(())
}
