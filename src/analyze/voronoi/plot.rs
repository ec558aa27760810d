//! The figures of `sable analyze voronoi` (as the report's 5.8 and 5.9): the normalised
//! distribution of the Voronoi volumes, one marker per histogram bin, with the fitted k-gamma
//! (maximum likelihood, solid line) of each series, and for a single series also the
//! least-squares gamma law of eq. 5.7 (dashed). Drawn as PNG and SVG.

use super::{gamma, Stats};
use crate::error::{Diag, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::Path;
use std::sync::OnceLock;

/// Fonts tried when --font is not given (Debian's fonts-dejavu-core and a few usual places).
const FONTS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/Library/Fonts/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

static FONT: OnceLock<std::result::Result<(), String>> = OnceLock::new();

fn load_font(explicit: Option<&str>) -> Result<()> {
    FONT.get_or_init(|| {
        let candidates: Vec<&str> = match explicit {
            Some(f) => vec![f],
            None => FONTS.to_vec(),
        };
        for f in &candidates {
            if let Ok(bytes) = std::fs::read(f) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                return register_font("sans-serif", FontStyle::Normal, bytes)
                    .map_err(|_| format!("{f} is not a TrueType font"));
            }
        }
        Err(match explicit {
            Some(f) => format!("cannot read the font {f}"),
            None => format!(
                "no font found for the figures' text (tried {}); give one with --font FILE or \
                 leave the figures out with --no-plot",
                FONTS.join(", ")
            ),
        })
    })
    .clone()
    .map_err(Diag::new)
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    all: &[Stats],
    umax: f64,
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let bins = all.first().map(|s| s.hist.len()).unwrap_or(1);
    let width = umax / bins as f64;
    let samples = 400;
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (1..=samples)
            .map(|i| {
                let u = umax * i as f64 / samples as f64;
                (u, f(u))
            })
            .collect()
    };
    let mut ymax: f64 = 0.0;
    for s in all {
        ymax = ymax.max(s.hist.iter().copied().fold(0.0, f64::max));
        if let Some(k) = s.k_mle {
            ymax = ymax.max(gamma::k_gamma_pdf(k.value, (k.value - 1.0) / k.value));
        }
    }
    let ymax = if ymax > 0.0 { ymax * 1.12 } else { 1.0 };
    let caption = if all.len() == 1 {
        let s = &all[0];
        format!(
            "Voronoi cells: {} cells, {} snapshot(s), Vmin = {:.3} D³",
            s.kept, s.frames, s.vmin_d3
        )
    } else {
        format!("Voronoi cells: {} series", all.len())
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..umax, 0f64..ymax)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("u = (V − Vmin) / (<V> − Vmin)")
        .y_desc("P(u)")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    for (i, s) in all.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let label = if all.len() == 1 {
            format!("histogram ({} bins)", s.hist.len())
        } else {
            s.label.clone()
        };
        chart
            .draw_series(
                s.hist
                    .iter()
                    .enumerate()
                    .map(|(b, &h)| Circle::new(((b as f64 + 0.5) * width, h), 3, c.filled())),
            )
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        if let Some(k) = s.k_mle {
            chart
                .draw_series(LineSeries::new(
                    curve(&|u| gamma::k_gamma_pdf(k.value, u)),
                    c.stroke_width(2),
                ))
                .map_err(err)?
                .label(format!("k-gamma (ML): k = {:.2} ± {:.2}", k.value, k.error))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        if all.len() == 1 {
            if let Some((a, b)) = s.ab_lsq {
                let g = RGBColor(60, 60, 60);
                chart
                    .draw_series(DashedLineSeries::new(
                        curve(&|u| gamma::gamma_pdf(a.value, b.value, u)),
                        8,
                        5,
                        g.stroke_width(2),
                    ))
                    .map_err(err)?
                    .label(format!(
                        "gamma, eq. 5.7 (LS): a = {:.2} ± {:.2}, b = {:.4} ± {:.4}",
                        a.value, a.error, b.value, b.error
                    ))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], g.stroke_width(2))
                    });
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Draw voronoi.png and voronoi.svg in `dir`; returns the files written.
pub fn draw(dir: &Path, all: &[Stats], umax: f64, font: Option<&str>) -> Result<Vec<String>> {
    load_font(font)?;
    let size = (900u32, 620u32);
    let png = dir.join("voronoi.png");
    let svg = dir.join("voronoi.svg");
    draw_on(
        BitMapBackend::new(&png, size).into_drawing_area(),
        all,
        umax,
    )
    .map_err(|e| Diag::new(format!("cannot draw {}: {e}", png.display())))?;
    draw_on(SVGBackend::new(&svg, size).into_drawing_area(), all, umax)
        .map_err(|e| Diag::new(format!("cannot draw {}: {e}", svg.display())))?;
    Ok(vec![png.display().to_string(), svg.display().to_string()])
}
