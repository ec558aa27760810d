//! The outputs of the analyses: CSV tables (one header line, comma-separated, numbers in full
//! precision) and figures, each written twice, as PNG (to look at) and SVG (to put in a report).
//!
//! The figures are drawn with plotters; its text needs a TrueType font, read at run time (no
//! system font library): `$SABLE_FONT`, else DejaVu Sans or Liberation Sans where Debian and
//! other systems install them. Without a font the tables are still written and the figures are
//! left out, which the output says.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};
use sable_core::error::{Diag, Result};
use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;

/// Make the folder of an output file if it is not there yet (outputs are written only once an
/// analysis has its results: a failed one leaves no empty folder).
pub fn ensure_dir(file: &Path) -> Result<()> {
    match file.parent() {
        Some(d) if !d.as_os_str().is_empty() && !d.is_dir() => {
            std::fs::create_dir_all(d).map_err(|e| {
                Diag::new(format!(
                    "cannot create the output folder {}: {e}",
                    d.display()
                ))
            })
        }
        _ => Ok(()),
    }
}

/// Write a CSV table.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
    ensure_dir(path)?;
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        // RFC 4180: a field holding a comma or a quote is quoted (run labels are KEY=VALUE,...)
        let fields: Vec<String> = r
            .iter()
            .map(|f| {
                if f.contains(',') || f.contains('"') {
                    format!("\"{}\"", f.replace('"', "\"\""))
                } else {
                    f.clone()
                }
            })
            .collect();
        s.push_str(&fields.join(","));
        s.push('\n');
    }
    let mut f = std::fs::File::create(path)
        .map_err(|e| Diag::new(format!("cannot write {}: {e}", path.display())))?;
    f.write_all(s.as_bytes())
        .map_err(|e| Diag::new(format!("cannot write {}: {e}", path.display())))
}

/// A number for a table: C's `%g` form (as LAMMPS writes numbers) with as many significant
/// digits as it takes to read the same double back, at most 17: `0.1`, `1e-300`, `6300`,
/// `2.5e+20`, never a 300-digit decimal. NaN is an empty field.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        return String::new();
    }
    let mut s = String::new();
    if !x.is_finite() || x == 0.0 {
        sable_core::printf::push_g(&mut s, x, 6);
        return s;
    }
    // Rust's `{:e}` is the shortest text that reads back to x: its digits are the precision
    let e = format!("{x:e}");
    let (mant, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let digits = mant.chars().filter(|c| c.is_ascii_digit()).count();
    // %g writes an integer such as 10 in plain form only with a precision of its digits
    let p = if (0..17).contains(&exp) {
        digits.max(exp as usize + 1)
    } else {
        digits
    };
    sable_core::printf::push_g(&mut s, x, p.clamp(1, 17));
    s
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// a data line, 1 pixel wide (wider lines get spikes at sharp turns in the bitmap backend,
    /// where it miters the joins of a noisy path)
    Line,
    /// a smooth curve (a fit), 2 pixels wide
    Curve,
    Points,
    LinePoints,
    /// a thin grey dashed line (guides: slopes, averages)
    Guide,
    /// a dashed curve (a second fit), 2 pixels wide
    Dashed,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub pts: Vec<(f64, f64)>,
    pub kind: Kind,
    /// the ordered value the series stands for (a layer number): with [`Figure::colorbar`] its
    /// colour is taken from a continuous colour map by this value
    pub value: Option<f64>,
    /// a colour of its own (a fit drawn in the colour of its data)
    pub colour: Option<(u8, u8, u8)>,
}

impl Series {
    pub fn new(label: impl Into<String>, pts: Vec<(f64, f64)>, kind: Kind) -> Series {
        Series {
            label: label.into(),
            pts,
            kind,
            value: None,
            colour: None,
        }
    }
    /// Draw the series in this colour (see [`palette`]).
    pub fn coloured(mut self, c: (u8, u8, u8)) -> Series {
        self.colour = Some(c);
        self
    }
    /// The series stands for `v` of an ordered set (layer `v`): coloured by the colour map.
    pub fn valued(mut self, v: f64) -> Series {
        self.value = Some(v);
        self
    }
}

#[derive(Clone, Debug, Default)]
pub struct Figure {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub logx: bool,
    pub logy: bool,
    pub series: Vec<Series>,
    /// Some(label): the series with a [`Series::value`] are coloured by viridis over their
    /// values and explained by a colour bar with this label (ordered layers: 22 layers would
    /// cycle a 10-colour palette and fill a legend), not by legend entries
    pub colorbar: Option<String>,
    /// the x range, instead of the data's with a margin
    pub xlim: Option<(f64, f64)>,
    /// the bottom of a linear y axis (0 for a density), instead of the data's with a margin
    pub ymin: Option<f64>,
    /// one scale on both (linear) axes, a diameter as long along x as along y: a path in the
    /// plane (a trajectory) keeps its shape
    pub equal_scales: bool,
}

/// The most series a legend lists; ordered series beyond that get a colour bar instead.
pub const LEGEND_MAX: usize = 6;

/// Distinct colours for unordered series (matplotlib's "tab10").
const COLORS: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (255, 127, 14),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// The k-th colour of the palette of unordered series.
pub fn palette(k: usize) -> (u8, u8, u8) {
    COLORS[k % COLORS.len()]
}

/// Viridis (van der Walt and Smith's colour map of matplotlib: perceptually uniform, readable in
/// grey and by colour-blind readers) at t in [0, 1], from nine of its colours.
pub fn viridis(t: f64) -> (u8, u8, u8) {
    const V: [(f64, f64, f64); 9] = [
        (68.0, 1.0, 84.0),
        (72.0, 40.0, 120.0),
        (62.0, 73.0, 137.0),
        (49.0, 104.0, 142.0),
        (38.0, 130.0, 142.0),
        (31.0, 158.0, 137.0),
        (53.0, 183.0, 121.0),
        (110.0, 206.0, 88.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 8.0;
    let k = (t.floor() as usize).min(7);
    let f = t - k as f64;
    let (a, b) = (V[k], V[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour map's range used for series: its last, bright yellow tenth does not show on white.
const VIRIDIS_TOP: f64 = 0.9;

/// The colour of each series of a figure, in order: guides grey; with a colour bar, valued
/// series by viridis over the values; the others cycle [`COLORS`].
pub fn colours(fig: &Figure) -> Vec<(u8, u8, u8)> {
    let (vmin, vmax) = value_range(fig);
    let mut k = 0;
    fig.series
        .iter()
        .map(|s| match (s.kind, s.value, &fig.colorbar) {
            _ if s.colour.is_some() => s.colour.unwrap_or_default(),
            (Kind::Guide, _, _) => (90, 90, 90),
            (_, Some(v), Some(_)) => viridis(VIRIDIS_TOP * unit(v, vmin, vmax)),
            _ => {
                let c = COLORS[k % COLORS.len()];
                k += 1;
                c
            }
        })
        .collect()
}

fn value_range(fig: &Figure) -> (f64, f64) {
    let v = fig.series.iter().filter_map(|s| s.value);
    let lo = v.clone().fold(f64::INFINITY, f64::min);
    let hi = v.fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

fn unit(v: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        (v - lo) / (hi - lo)
    } else {
        0.5
    }
}

static FONT_FILE: OnceLock<String> = OnceLock::new();

/// Draw the figures' text with this TrueType file (`sable analyze voronoi --font FILE`), before
/// any figure is drawn.
pub fn use_font(path: &str) -> Result<()> {
    if !Path::new(path).is_file() {
        return Err(Diag::new(format!("cannot read the font {path}")));
    }
    let _ = FONT_FILE.set(path.to_string());
    Ok(())
}

/// The TrueType files tried for the figures' text, in order: `--font` (voronoi), `$SABLE_FONT`,
/// DejaVu Sans and Liberation Sans where Debian, Fedora and Arch install them, Arial on macOS,
/// and last, when none of those is there, the sans-serif font fontconfig names (`fc-match`),
/// where it is installed.
fn font_candidates() -> Vec<String> {
    let mut candidates: Vec<String> = Vec::new();
    if let Some(p) = FONT_FILE.get() {
        candidates.push(p.clone());
    }
    if let Ok(p) = std::env::var("SABLE_FONT") {
        candidates.push(p);
    }
    candidates.extend(
        [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
            "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
            "/Library/Fonts/Arial.ttf",
            "/System/Library/Fonts/Supplemental/Arial.ttf",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    if candidates.iter().any(|c| Path::new(c).is_file()) {
        return candidates;
    }
    if let Ok(o) = std::process::Command::new("fc-match")
        .args(["--format=%{file}", "sans-serif:style=Regular"])
        .stderr(std::process::Stdio::null())
        .output()
    {
        let f = String::from_utf8_lossy(&o.stdout).trim().to_string();
        if o.status.success() && (f.ends_with(".ttf") || f.ends_with(".otf")) {
            candidates.push(f);
        }
    }
    candidates
}

/// The font file the figures are drawn with, None when no candidate exists (the figures are
/// then left out).
pub fn font_path() -> Option<String> {
    font_candidates()
        .into_iter()
        .find(|c| Path::new(c).is_file())
}

/// The font, registered once; Err says why figures cannot be drawn.
fn font() -> std::result::Result<(), String> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        for c in &font_candidates() {
            if let Ok(bytes) = std::fs::read(c) {
                let font: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if register_font("sans-serif", FontStyle::Normal, font).is_ok() {
                    return Ok(());
                }
            }
        }
        Err("no TrueType font found (set SABLE_FONT to a .ttf file, or install fonts-dejavu-core): figures left out, tables written".into())
    })
    .clone()
}

// ---------------------------------------------------------------------------------------------
// Axes. Both kinds are drawn on a linear coordinate, a log axis in decades (log10 of the value),
// with ticks chosen here, not by plotters: plotters' own log axis lists ticks over every decade
// of its range (a density reaching 1e-300 in a Gaussian's tail made it allocate until the
// machine had no memory left), and its linear ticks are float sums (a tick at 0 printed as
// 3.47e-18).

/// An axis: its range and ticks in axis units (the value, or log10 of it), with their labels.
#[derive(Clone, Debug)]
pub struct Axis {
    pub log: bool,
    pub lo: f64,
    pub hi: f64,
    /// labelled ticks (axis units) and their labels
    pub ticks: Vec<f64>,
    pub labels: Vec<String>,
    /// grid lines (axis units)
    pub minor: Vec<f64>,
}

/// The most decades a log axis shows below its largest value: further down, a density or a fit
/// is no longer data (a Gaussian's tail at 1e-300).
pub const LOG_DECADES: f64 = 15.0;

impl Axis {
    /// The axis of these values (non-finite ones, and on a log axis those not > 0, left out).
    pub fn of(values: impl Iterator<Item = f64>, log: bool) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in values {
            if x.is_finite() && (!log || x > 0.0) {
                let u = if log { x.log10() } else { x };
                lo = lo.min(u);
                hi = hi.max(u);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = if log { (-1.0, 1.0) } else { (0.0, 1.0) };
        }
        if log {
            lo = lo.max(hi - LOG_DECADES);
        }
        if hi <= lo {
            let d = if log {
                0.5
            } else if lo == 0.0 {
                1.0
            } else {
                lo.abs() * 0.1
            };
            lo -= d;
            hi += d;
        } else {
            let m = (hi - lo) * 0.04;
            lo -= m;
            hi += m;
        }
        let mut a = Axis {
            log,
            lo,
            hi,
            ticks: Vec::new(),
            labels: Vec::new(),
            minor: Vec::new(),
        };
        if log {
            a.log_ticks();
        } else {
            let (t, step) = linear_ticks(lo, hi, 8);
            a.labels = t.iter().map(|&v| tick_label(v, step)).collect();
            a.ticks = t;
            a.minor = linear_ticks(lo, hi, 40).0;
        }
        a
    }

    /// A linear axis over exactly [lo, hi] (no margin).
    pub fn exact(lo: f64, hi: f64) -> Axis {
        let (t, step) = linear_ticks(lo, hi, 8);
        Axis {
            log: false,
            lo,
            hi,
            labels: t.iter().map(|&v| tick_label(v, step)).collect(),
            ticks: t,
            minor: linear_ticks(lo, hi, 40).0,
        }
    }

    fn log_ticks(&mut self) {
        let (lo, hi) = (self.lo, self.hi);
        let span = hi - lo;
        let (k0, k1) = (lo.ceil() as i64, hi.floor() as i64);
        let (f0, f1) = (lo.floor() as i64, hi.ceil() as i64);
        if span < 2.5 {
            // a few decades or less: 1, 2 and 5 of each decade, labelled as plain numbers
            for k in f0..=f1 {
                for m in [1.0f64, 2.0, 5.0] {
                    let u = m.log10() + k as f64;
                    if u >= lo && u <= hi {
                        self.ticks.push(u);
                        self.labels.push(decade_label(m, k, true));
                    }
                }
            }
        } else {
            // whole decades, one in `every` labelled so that at most about 8 are
            let every = ((k1 - k0 + 1) as f64 / 8.0).ceil().max(1.0) as i64;
            let plain = k0 >= -3 && k1 <= 4;
            for k in k0..=k1 {
                if k.rem_euclid(every) == 0 {
                    self.ticks.push(k as f64);
                    self.labels.push(decade_label(1.0, k, plain));
                }
            }
        }
        // grid: every decade, and 2..9 of each while the decades are few
        let ms: &[f64] = if span <= 6.0 {
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        } else {
            &[1.0]
        };
        for k in f0..=f1 {
            for &m in ms {
                let u = m.log10() + k as f64;
                if u >= lo && u <= hi {
                    self.minor.push(u);
                }
            }
        }
    }

    /// The label of a tick (axis units); empty for a value that is not a tick.
    pub fn label(&self, u: f64) -> String {
        match self
            .ticks
            .iter()
            .position(|&t| (t - u).abs() <= 1e-9 * (1.0 + t.abs()))
        {
            Some(k) => self.labels[k].clone(),
            None => String::new(),
        }
    }

    /// A value in axis units, if it can be drawn on this axis: not NaN nor infinite, > 0 on a
    /// log axis and not more than a decade below its range.
    pub fn to_axis(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.log && v <= 0.0) {
            return None;
        }
        let u = if self.log { v.log10() } else { v };
        (!self.log || u >= self.lo - 1.0).then_some(u)
    }
}

/// "Nice" ticks of [lo, hi], at most about `n`: multiples k·step of a step 1, 2 or 5 × 10^m,
/// each computed as k × step (not by adding steps up), so that a tick at zero is exactly 0.
pub fn linear_ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    if !lo.is_finite() || !hi.is_finite() || hi <= lo {
        return (vec![lo], 1.0);
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * mag);
    let (k0, k1) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    ((k0..=k1).map(|k| k as f64 * step).collect(), step)
}

/// The label of a linear tick `v` on a grid of `step`: as many decimals as the step needs, no
/// trailing zeros; a value within a millionth of a step of zero is 0 (never `3.47e-18`); very
/// large or very small values as m×10ⁿ.
pub fn tick_label(v: f64, step: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let step = if step > 0.0 && step.is_finite() {
        step
    } else {
        v.abs().max(1.0)
    };
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    if v.abs().max(step) >= 1e5 || step < 1e-4 {
        let e = v.abs().log10().floor() as i64;
        let m = v / 10f64.powi(e as i32);
        let dec = (e as f64 - step.log10().floor()).clamp(0.0, 6.0) as usize;
        let ms = trim(&format!("{m:.dec$}"));
        return match ms.as_str() {
            "1" => format!("10{}", superscript(e)),
            "-1" => format!("-10{}", superscript(e)),
            _ => format!("{ms}×10{}", superscript(e)),
        };
    }
    let dec = (-step.log10().floor()).max(0.0) as usize;
    let s = trim(&format!("{v:.dec$}"));
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// `m × 10^k` as a label: plain (0.001, 20, 5000) or as a power of ten (10⁻¹²).
fn decade_label(m: f64, k: i64, plain: bool) -> String {
    if plain && (-4..=5).contains(&k) {
        let dec = (-k).max(0) as usize;
        return trim(&format!("{:.dec$}", m * 10f64.powi(k as i32)));
    }
    if m == 1.0 {
        format!("10{}", superscript(k))
    } else {
        format!("{m}×10{}", superscript(k))
    }
}

fn superscript(k: i64) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Both axes widened about their middle to one scale, in axis units per pixel, for a plotting
/// area of `w` x `h` pixels: the larger of the two scales, so that all the data still show.
pub fn equal_scales(x: &Axis, y: &Axis, w: u32, h: u32) -> (Axis, Axis) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let u = ((x.hi - x.lo) / w).max((y.hi - y.lo) / h);
    let widen = |a: &Axis, px: f64| {
        let (m, half) = (0.5 * (a.lo + a.hi), 0.5 * u * px);
        Axis::exact(m - half, m + half)
    };
    (widen(x, w), widen(y, h))
}

/// The pieces of a series' line on these axes: a point that cannot be drawn (an empty bin on a
/// log axis, NaN) ends a piece, so that no line is drawn across it.
pub fn segments(pts: &[(f64, f64)], x: &Axis, y: &Axis) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for &(a, b) in pts {
        match (x.to_axis(a), y.to_axis(b)) {
            (Some(u), Some(v)) => cur.push((u, v)),
            _ if !cur.is_empty() => out.push(std::mem::take(&mut cur)),
            _ => {}
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The size of the figures, in pixels (PNG) and points (SVG).
const SIZE: (u32, u32) = (1000, 700);

/// Write `stem.png` and `stem.svg`; returns the files written (none without a font).
pub fn figure(stem: &Path, fig: &Figure) -> Result<Vec<String>> {
    if let Err(e) = font() {
        eprintln!("sable analyze: {e}");
        return Ok(Vec::new());
    }
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    ensure_dir(&png)?;
    {
        // drawn into memory and encoded by write_png: adaptive row filters and the best
        // compression (figures go into the docs)
        let mut buf = vec![255u8; SIZE.0 as usize * SIZE.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
            draw(root, fig).map_err(|e| Diag::new(format!("{}: {e}", png.display())))?;
        }
        write_png(&png, SIZE.0, SIZE.1, &buf)?;
    }
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(root, fig).map_err(|e| Diag::new(format!("{}: {e}", svg.display())))?;
    }
    Ok(vec![png.display().to_string(), svg.display().to_string()])
}

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

const FONT: &str = "sans-serif";

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let xa = match fig.xlim {
        Some((a, b)) if !fig.logx && b > a => Axis::exact(a, b),
        _ => Axis::of(
            fig.series.iter().flat_map(|s| s.pts.iter().map(|p| p.0)),
            fig.logx,
        ),
    };
    let mut ya = Axis::of(
        fig.series.iter().flat_map(|s| s.pts.iter().map(|p| p.1)),
        fig.logy,
    );
    if let Some(y0) = fig.ymin.filter(|&y0| !fig.logy && y0 < ya.hi) {
        ya = Axis::exact(y0, ya.hi);
    }
    let cols = colours(fig);
    let by_bar = |s: &Series| fig.colorbar.is_some() && s.value.is_some();
    // the legend: beside the data, never over it
    let legend: Vec<(usize, &Series)> = fig
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty() && !by_bar(s))
        .filter(|(_, s)| !segments(&s.pts, &xa, &ya).is_empty())
        .collect();
    let bar = fig.colorbar.is_some() && fig.series.iter().any(|s| s.value.is_some());
    let lines: Vec<Vec<String>> = legend.iter().map(|(_, s)| wrap(&s.label, 30)).collect();
    let text_w = lines
        .iter()
        .flatten()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0) as u32
        * 9
        + 60;
    let panel = match (bar, legend.is_empty()) {
        (true, _) => text_w.clamp(140, 360),
        (false, false) => text_w.clamp(120, 360),
        (false, true) => 0,
    };
    let body = root.titled(&fig.title, (FONT, 24)).map_err(e)?;
    let (w, _) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally(w.saturating_sub(panel));
    let builder = || {
        let mut b = ChartBuilder::on(&main);
        b.margin(12)
            .margin_right(24)
            .x_label_area_size(64)
            .y_label_area_size(100);
        b
    };
    let (xa, ya) = if fig.equal_scales && !fig.logx && !fig.logy {
        // the plotting area's size, from a chart that draws nothing
        let probe = builder()
            .build_cartesian_2d(0f64..1f64, 0f64..1f64)
            .map_err(e)?;
        let (px, py) = probe.plotting_area().get_pixel_range();
        let (pw, ph) = ((px.end - px.start).max(1), (py.end - py.start).max(1));
        equal_scales(&xa, &ya, pw as u32, ph as u32)
    } else {
        (xa, ya)
    };
    let xr = AxisCoord::of(&xa);
    let yr = AxisCoord::of(&ya);
    let mut chart = builder().build_cartesian_2d(xr, yr).map_err(e)?;
    let xl = |v: &f64| xa.label(*v);
    let yl = |v: &f64| ya.label(*v);
    chart
        .configure_mesh()
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
        .x_desc(&fig.xlabel)
        .y_desc(&fig.ylabel)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 20))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(212, 212, 212))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(e)?;
    for (s, &c) in fig.series.iter().zip(&cols) {
        let c = rgb(c);
        for seg in segments(&s.pts, &xa, &ya) {
            match s.kind {
                Kind::Line | Kind::Curve | Kind::LinePoints => {
                    let w = if s.kind == Kind::Curve { 2 } else { 1 };
                    chart
                        .draw_series(LineSeries::new(seg.clone(), c.stroke_width(w)))
                        .map_err(e)?;
                }
                Kind::Guide | Kind::Dashed => {
                    let w = if s.kind == Kind::Dashed { 2 } else { 1 };
                    chart
                        .draw_series(DashedLineSeries::new(seg.clone(), 8, 6, c.stroke_width(w)))
                        .map_err(e)?;
                }
                Kind::Points => {}
            }
            if matches!(s.kind, Kind::Points | Kind::LinePoints) {
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(e)?;
            } else if seg.len() == 1 {
                // a point between two gaps: a line of one point draws nothing
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, 2, c.filled())))
                    .map_err(e)?;
            }
        }
    }
    if panel > 0 {
        // the side panel, lined up with the data area
        let (_, py) = chart.plotting_area().get_pixel_range();
        let base = side.get_base_pixel().1;
        let (top, bottom) = (py.start - base + 4, py.end - base);
        let mut y = top + 6;
        let (entry, line) = (10, 20);
        let height: i32 = lines.iter().map(|l| entry + line * l.len() as i32).sum();
        if bar {
            let room = bottom - top - height - 40;
            colour_bar(&side, fig, top + 24, top + 24 + room.max(60)).map_err(e)?;
            y = top + 24 + room.max(60) + 34;
        }
        for ((k, s), text) in legend.iter().zip(&lines) {
            let c = rgb(cols[*k]);
            let x = 12;
            match s.kind {
                Kind::Points => {}
                Kind::Guide | Kind::Dashed => {
                    let w = if s.kind == Kind::Dashed { 2 } else { 1 };
                    for k in 0..3 {
                        side.draw(&PathElement::new(
                            vec![(x + 12 * k, y), (x + 12 * k + 7, y)],
                            c.stroke_width(w),
                        ))
                        .map_err(e)?
                    }
                }
                _ => side
                    .draw(&PathElement::new(
                        vec![(x, y), (x + 30, y)],
                        c.stroke_width(2),
                    ))
                    .map_err(e)?,
            }
            if matches!(s.kind, Kind::Points | Kind::LinePoints) {
                side.draw(&Circle::new((x + 15, y), 4, c.filled()))
                    .map_err(e)?;
            }
            for (j, t) in text.iter().enumerate() {
                side.draw(&Text::new(
                    t.clone(),
                    (x + 40, y + line * j as i32),
                    (FONT, 16)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(e)?;
            }
            y += entry + line * text.len() as i32;
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

/// A legend label in lines of at most about `n` characters, cut between words.
fn wrap(label: &str, n: usize) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut cur = String::new();
    for w in label.split(' ') {
        if !cur.is_empty() && cur.chars().count() + 1 + w.chars().count() > n {
            out.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(w);
    }
    out.push(cur);
    out
}

/// An [`Axis`] as plotters' coordinate: a linear map of [lo, hi] whose tick and grid lines
/// are the axis's own.
#[derive(Clone)]
struct AxisCoord {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    grid: Vec<f64>,
}

impl AxisCoord {
    fn of(a: &Axis) -> AxisCoord {
        AxisCoord {
            lo: a.lo,
            hi: a.hi,
            ticks: a.ticks.clone(),
            grid: a.minor.clone(),
        }
    }
}

impl Ranged for AxisCoord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = if self.hi > self.lo {
            (v - self.lo) / (self.hi - self.lo)
        } else {
            0.5
        };
        limit.0 + (t * (limit.1 - limit.0) as f64).round() as i32
    }
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.grid.clone()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// The colour bar of a figure's valued series, from pixel row `top` (largest value) to
/// `bottom`, with its label above and nice ticks of the values.
fn colour_bar<DB: DrawingBackend>(
    side: &DrawingArea<DB, Shift>,
    fig: &Figure,
    top: i32,
    bottom: i32,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (vmin, vmax) = value_range(fig);
    let (x0, x1) = (14, 38);
    let h = (bottom - top).max(1);
    for r in 0..h {
        let t = 1.0 - r as f64 / (h - 1).max(1) as f64;
        let t = if vmax > vmin { t } else { 0.5 };
        let c = rgb(viridis(VIRIDIS_TOP * t));
        side.draw(&Rectangle::new(
            [(x0, top + r), (x1, top + r + 1)],
            c.filled(),
        ))?;
    }
    side.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))?;
    let label = fig.colorbar.clone().unwrap_or_default();
    side.draw(&Text::new(
        label,
        (x0 - 4, top - 12),
        (FONT, 16)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    let (ticks, step) = if vmax > vmin {
        let (t, s) = linear_ticks(vmin, vmax, 6);
        // ordered values are layer numbers: no tick between two of them
        if s < 1.0 && vmin.fract() == 0.0 && vmax.fract() == 0.0 {
            linear_ticks(vmin, vmax, (vmax - vmin) as usize)
        } else {
            (t, s)
        }
    } else {
        (vec![vmin], 1.0)
    };
    for v in ticks {
        let y = if vmax > vmin {
            bottom - ((v - vmin) / (vmax - vmin) * (bottom - top) as f64).round() as i32
        } else {
            (top + bottom) / 2
        };
        side.draw(&PathElement::new(
            vec![(x1, y), (x1 + 5, y)],
            BLACK.stroke_width(1),
        ))?;
        side.draw(&Text::new(
            tick_label(v, step),
            (x1 + 9, y),
            (FONT, 16)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

/// An 8-bit RGB PNG by the `png` crate (the one plotters' own encoder goes through), with
/// adaptive row filters and its best compression: the figures go into the docs.
fn write_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<()> {
    let err =
        |e: &dyn std::fmt::Display| Diag::new(format!("cannot write {}: {e}", path.display()));
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut wr = enc.write_header().map_err(|e| err(&e))?;
        wr.write_image_data(rgb).map_err(|e| err(&e))?;
        wr.finish().map_err(|e| err(&e))?;
    }
    std::fs::write(path, out).map_err(|e| err(&e))
}

/// Least-squares straight line through points: (slope, intercept, r).
pub fn linear_fit(pts: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return None;
    }
    let b = sxy / sxx;
    let r = if syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        1.0
    };
    Some((b, my - b * mx, r))
}
