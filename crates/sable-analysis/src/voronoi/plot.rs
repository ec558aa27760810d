//! The figure of `sable analyze voronoi` (as the report's 5.8 and 5.9): the normalised
//! distribution of the Voronoi volumes, one marker per histogram bin, with the fitted k-gamma
//! (maximum likelihood, solid line) of each series, and for a single series also the
//! least-squares gamma law of eq. 5.7 (dashed). Drawn as PNG and SVG by the analyses' common
//! figure code (crates/sable-analysis/src/plot.rs: axes, ticks, legend beside the data).

use super::{gamma, Stats};
use crate::plot::{self as fig, Figure, Kind, Series};
use sable_core::error::Result;
use std::path::Path;

/// Draw voronoi.png and voronoi.svg in `dir`; returns the files written (none without a font,
/// which is said).
pub fn draw(dir: &Path, all: &[Stats], umax: f64, font: Option<&str>) -> Result<Vec<String>> {
    if let Some(f) = font {
        fig::use_font(f)?;
    }
    let samples = 400;
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (1..=samples)
            .map(|i| {
                let u = umax * i as f64 / samples as f64;
                (u, f(u))
            })
            .collect()
    };
    let mut series = Vec::new();
    for (i, s) in all.iter().enumerate() {
        // a series' histogram and its fit in one colour
        let c = fig::palette(i);
        let bins = s.hist.len().max(1);
        let width = umax / bins as f64;
        let label = if all.len() == 1 {
            format!("histogram ({} bins)", s.hist.len())
        } else {
            format!("{}: histogram", s.label)
        };
        series.push(
            Series::new(
                label,
                s.hist
                    .iter()
                    .enumerate()
                    .map(|(b, &h)| ((b as f64 + 0.5) * width, h))
                    .collect(),
                Kind::Points,
            )
            .coloured(c),
        );
        if let Some(k) = s.k_mle {
            // with several series, each fit names its series: the legend is read without the
            // colours
            let label = if all.len() == 1 {
                format!("k-gamma (ML): k = {:.2} ± {:.2}", k.value, k.error)
            } else {
                format!(
                    "{}: k = {:.2} ± {:.2} (k-gamma, ML)",
                    s.label, k.value, k.error
                )
            };
            series.push(
                Series::new(
                    label,
                    curve(&|u| gamma::k_gamma_pdf(k.value, u)),
                    Kind::Curve,
                )
                .coloured(c),
            );
        }
        if all.len() == 1 {
            if let Some((a, b)) = s.ab_lsq {
                series.push(
                    Series::new(
                        format!(
                            "gamma, eq. 5.7 (LS): a = {:.2} ± {:.2}, b = {:.4} ± {:.4}",
                            a.value, a.error, b.value, b.error
                        ),
                        curve(&|u| gamma::gamma_pdf(a.value, b.value, u)),
                        Kind::Dashed,
                    )
                    .coloured((60, 60, 60)),
                );
            }
        }
    }
    let title = if all.len() == 1 {
        let s = &all[0];
        format!(
            "Voronoi cells: {} cells, {} snapshot(s), Vmin = {:.3} D³",
            s.kept, s.frames, s.vmin_d3
        )
    } else {
        format!("Voronoi cells: {} series", all.len())
    };
    let f = Figure {
        title,
        xlabel: "u = (V − Vmin) / (⟨V⟩ − Vmin)".into(),
        ylabel: "P(u)".into(),
        series,
        xlim: Some((0.0, umax)),
        ymin: Some(0.0),
        ..Figure::default()
    };
    fig::figure(&dir.join("voronoi"), &f)
}
