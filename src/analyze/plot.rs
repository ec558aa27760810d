//! The outputs of the analyses: CSV tables (one header line, comma-separated, numbers in full
//! precision) and figures, each written twice, as PNG (to look at) and SVG (to put in a report).
//!
//! The figures are drawn with plotters; its text needs a TrueType font, read at run time (no
//! system font library): `$SABLE_FONT`, else DejaVu Sans or Liberation Sans where Debian and
//! other systems install them. Without a font the tables are still written and the figures are
//! left out, which the output says.

use crate::error::{Diag, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;

/// Write a CSV table.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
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

/// A number for a table: full precision, no trailing noise.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x:e}")
            .parse::<f64>()
            .map(|v| format!("{v}"))
            .unwrap_or_default()
    }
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
    /// a thin dashed-looking grey line (guides: slopes, averages)
    Guide,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub pts: Vec<(f64, f64)>,
    pub kind: Kind,
}

impl Series {
    pub fn new(label: impl Into<String>, pts: Vec<(f64, f64)>, kind: Kind) -> Series {
        Series {
            label: label.into(),
            pts,
            kind,
        }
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
}

const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The font, registered once; Err says why figures cannot be drawn.
fn font() -> std::result::Result<(), String> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let mut candidates: Vec<String> = Vec::new();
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
        for c in &candidates {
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

fn range(v: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for x in v {
        if x.is_finite() && (!log || x > 0.0) {
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo {
            return (lo / 2.0, hi * 2.0);
        }
        let f = (hi / lo).powf(0.04);
        (lo / f, hi * f)
    } else {
        if hi <= lo {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            return (lo - d, hi + d);
        }
        let m = (hi - lo) * 0.04;
        (lo - m, hi + m)
    }
}

/// Write `stem.png` and `stem.svg`; returns the files written (none without a font).
pub fn figure(stem: &Path, fig: &Figure) -> Result<Vec<String>> {
    if let Err(e) = font() {
        eprintln!("sable analyze: {e}");
        return Ok(Vec::new());
    }
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let size = (900, 640);
    {
        // drawn into memory and encoded here: adaptive row filters and the best zlib level make
        // the files about a third of plotters' own encoding (figures go into the docs)
        let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
            dispatch(root, fig).map_err(|e| Diag::new(format!("{}: {e}", png.display())))?;
        }
        write_png(&png, size.0, size.1, &buf)?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        dispatch(root, fig).map_err(|e| Diag::new(format!("{}: {e}", svg.display())))?;
    }
    Ok(vec![png.display().to_string(), svg.display().to_string()])
}

/// An 8-bit RGB PNG: each row filtered by the filter (None, Sub, Up, Average, Paeth) of least
/// absolute sum, the usual heuristic, then deflated at the best level.
fn write_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<()> {
    let stride = w as usize * 3;
    let mut raw = Vec::with_capacity((stride + 1) * h as usize);
    let zero = vec![0u8; stride];
    let mut cand = vec![0u8; stride];
    let mut best = vec![0u8; stride];
    for y in 0..h as usize {
        let row = &rgb[y * stride..(y + 1) * stride];
        let up = if y == 0 {
            &zero[..]
        } else {
            &rgb[(y - 1) * stride..y * stride]
        };
        let mut best_f = 0u8;
        let mut best_score = u64::MAX;
        for f in 0..5u8 {
            for i in 0..stride {
                let a = if i >= 3 { row[i - 3] } else { 0 };
                let b = up[i];
                let c = if i >= 3 { up[i - 3] } else { 0 };
                let pred = match f {
                    0 => 0,
                    1 => a,
                    2 => b,
                    3 => ((a as u16 + b as u16) / 2) as u8,
                    _ => {
                        let p = a as i16 + b as i16 - c as i16;
                        let (pa, pb, pc) = (
                            (p - a as i16).abs(),
                            (p - b as i16).abs(),
                            (p - c as i16).abs(),
                        );
                        if pa <= pb && pa <= pc {
                            a
                        } else if pb <= pc {
                            b
                        } else {
                            c
                        }
                    }
                };
                cand[i] = row[i].wrapping_sub(pred);
            }
            let score: u64 = cand.iter().map(|&v| (v as i8).unsigned_abs() as u64).sum();
            if score < best_score {
                best_score = score;
                best_f = f;
                best.copy_from_slice(&cand);
            }
        }
        raw.push(best_f);
        raw.extend_from_slice(&best);
    }
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(&raw)
        .map_err(|e| Diag::new(format!("{}: {e}", path.display())))?;
    let idat = z
        .finish()
        .map_err(|e| Diag::new(format!("{}: {e}", path.display())))?;
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut chunk = |kind: &[u8; 4], data: &[u8]| {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut crc = crc32fast::Hasher::new();
        crc.update(kind);
        crc.update(data);
        out.extend_from_slice(kind);
        out.extend_from_slice(data);
        out.extend_from_slice(&crc.finalize().to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&w.to_be_bytes());
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]); // 8 bits, RGB, deflate, adaptive filters, no interlace
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &idat);
    chunk(b"IEND", &[]);
    std::fs::write(path, out)
        .map_err(|e| Diag::new(format!("cannot write {}: {e}", path.display())))
}

fn dispatch<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> std::result::Result<(), String> {
    let xs = || fig.series.iter().flat_map(|s| s.pts.iter().map(|p| p.0));
    let ys = || fig.series.iter().flat_map(|s| s.pts.iter().map(|p| p.1));
    let (x0, x1) = range(xs(), fig.logx);
    let (y0, y1) = range(ys(), fig.logy);
    match (fig.logx, fig.logy) {
        (false, false) => draw(root, fig, x0..x1, y0..y1),
        (true, false) => draw(root, fig, (x0..x1).log_scale(), y0..y1),
        (false, true) => draw(root, fig, x0..x1, (y0..y1).log_scale()),
        (true, true) => draw(root, fig, (x0..x1).log_scale(), (y0..y1).log_scale()),
    }
}

fn draw<DB, X, Y>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    x: X,
    y: Y,
) -> std::result::Result<(), String>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&fig.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)
        .map_err(e)?;
    let label = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .x_labels(if fig.logx { 8 } else { 10 })
        .y_labels(if fig.logy { 8 } else { 10 })
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .x_desc(&fig.xlabel)
        .y_desc(&fig.ylabel)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    let ok = |p: &(f64, f64)| {
        p.0.is_finite() && p.1.is_finite() && (!fig.logx || p.0 > 0.0) && (!fig.logy || p.1 > 0.0)
    };
    let mut k = 0;
    let mut labelled = false;
    for s in &fig.series {
        let pts: Vec<(f64, f64)> = s.pts.iter().copied().filter(ok).collect();
        if pts.is_empty() {
            continue;
        }
        let c = if s.kind == Kind::Guide {
            RGBColor(90, 90, 90)
        } else {
            let c = COLORS[k % COLORS.len()];
            k += 1;
            c
        };
        let anno = match s.kind {
            Kind::Line | Kind::Guide | Kind::Curve => {
                let w = if s.kind == Kind::Curve { 2 } else { 1 };
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(w)))
                    .map_err(e)?
            }
            Kind::Points => chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(e)?,
            Kind::LinePoints => {
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(1)))
                    .map_err(e)?;
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(e)?
            }
        };
        if !s.label.is_empty() {
            labelled = true;
            let kind = s.kind;
            anno.label(&s.label).legend(move |(x, y)| {
                if kind == Kind::Points {
                    Circle::new((x + 10, y), 3, c.filled()).into_dyn()
                } else {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)).into_dyn()
                }
            });
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// A tick label: short, no trailing zeros, exponent form for very small or large values.
fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.to_string()
        }
    } else {
        let s = format!("{v:.2e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{e}")
    }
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
