//! The accuracy plot of docs/accuracy.md: error against timestep and against run time, for
//! sable and LAMMPS, from the table written by scripts/error-vs-dt.sh.
//!
//!     cargo run --release --example error_vs_dt -- CSV SLOPES PNG FONT
//!
//! CSV is docs/accuracy/error-vs-dt.csv, SLOPES docs/accuracy/slopes.csv (the fitted orders),
//! PNG the output, FONT a TrueType file for the labels (the script passes DejaVuSans from the
//! Debian package fonts-dejavu-core). Top row: error (RMS over the copies) against dt, one
//! panel per case, with guide lines of slope 1 and 2; bottom row: the same errors against the
//! run time of the run that made them (loop time, one thread). sable is drawn as lines with
//! filled dots, LAMMPS as open circles without lines: where the two agree the circles ring the
//! dots. The reference runs are not drawn. The legends give the fitted orders (slopes.csv):
//! over dt <= 1.25e-4 and over the brief's 4e-3 ... 2.5e-4.

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::collections::BTreeMap;
use std::error::Error;

/// One row of the table.
struct Row {
    case: String,
    measure: String,
    program: String,
    dt: f64,
    err: f64,
    loop_s: f64,
    reference: bool,
}

fn read_csv(path: &str) -> Result<Vec<BTreeMap<String, String>>, Box<dyn Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .ok_or("empty table")?
        .split(',')
        .map(str::to_string)
        .collect();
    Ok(lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect())
}

fn num(r: &BTreeMap<String, String>, k: &str) -> f64 {
    r.get(k).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// The panels: a title and the (case, measure, legend label) series drawn in it.
type Panel = (
    &'static str,
    &'static [(&'static str, &'static str, &'static str)],
);
const PANELS: [Panel; 3] = [
    (
        "bead on the floor (64 beads, first bounce)",
        &[
            ("bead", "restitution", "restitution e"),
            ("bead", "contact_time", "contact time"),
            ("bead0", "restitution", "e, no damping (control)"),
            ("bead0", "contact_time", "contact time, no damping"),
        ],
    ),
    (
        "oblique collision, friction and spin (64 copies)",
        &[
            ("collide", "restitution_n", "normal restitution"),
            ("collide", "contact_time", "contact time"),
            ("collide", "omega", "final angular velocities"),
            ("collide", "v_tangential", "final tangential velocities"),
        ],
    ),
    (
        "100-bead pile, t = 0.8 (8 piles)",
        &[
            ("pile", "positions", "positions (RMS, in d)"),
            ("pile", "e_lost", "energy dissipated"),
        ],
    ),
];

const COLORS: [RGBColor; 4] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(150, 60, 170),
];

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 5 {
        return Err("usage: error_vs_dt CSV SLOPES PNG FONT".into());
    }
    let font: &'static [u8] = Box::leak(std::fs::read(&args[4])?.into_boxed_slice());
    register_font("sans-serif", FontStyle::Normal, font).map_err(|_| "font not readable")?;

    let rows: Vec<Row> = read_csv(&args[1])?
        .iter()
        .map(|r| Row {
            case: r["case"].clone(),
            measure: r["measure"].clone(),
            program: r["program"].clone(),
            dt: num(r, "dt"),
            err: num(r, "err_rms"),
            loop_s: num(r, "loop_s"),
            reference: r.get("role").map(|s| s == "reference").unwrap_or(false),
        })
        .collect();
    // order by (case, measure, program, range)
    let mut order: BTreeMap<(String, String, String, String), f64> = BTreeMap::new();
    for r in read_csv(&args[2])? {
        order.insert(
            (
                r["case"].clone(),
                r["measure"].clone(),
                r["program"].clone(),
                r["range"].clone(),
            ),
            num(&r, "order"),
        );
    }

    let root = BitMapBackend::new(&args[3], (1950, 1250)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(60);
    title.draw(&Text::new(
        "Error against timestep and run time: sable (lines, dots) and LAMMPS 22 Jul 2025 \
         (open circles); kn 5200, gamma_n 5.2, xmu 0.5, d 1, density 1, g 1",
        (20, 18),
        ("sans-serif", 26).into_font(),
    ))?;
    let panels = body.split_evenly((2, 3));

    for (c, (case_title, measures)) in PANELS.iter().enumerate() {
        let pts = |case: &str, m: &str, p: &str, by_time: bool| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.case == case && r.measure == m && r.program == p && !r.reference)
                .filter(|r| r.err > 0.0)
                .map(|r| (if by_time { r.loop_s } else { r.dt }, r.err))
                .collect()
        };
        let all: Vec<(f64, f64)> = measures
            .iter()
            .flat_map(|(case, m, _)| {
                let mut v = pts(case, m, "sable", false);
                v.extend(pts(case, m, "lammps", false));
                v
            })
            .collect();
        let times: Vec<f64> = measures
            .iter()
            .flat_map(|(case, m, _)| {
                let mut v: Vec<f64> = pts(case, m, "sable", true).iter().map(|p| p.0).collect();
                v.extend(pts(case, m, "lammps", true).iter().map(|p| p.0));
                v
            })
            .collect();
        if all.is_empty() {
            continue;
        }
        let fold = |it: &mut dyn Iterator<Item = f64>, lo: bool| {
            it.fold(if lo { f64::MAX } else { f64::MIN }, |a, b| {
                if lo {
                    a.min(b)
                } else {
                    a.max(b)
                }
            })
        };
        let dt_lo = fold(&mut all.iter().map(|p| p.0), true) / 1.6;
        let dt_hi = fold(&mut all.iter().map(|p| p.0), false) * 1.6;
        let e_lo = fold(&mut all.iter().map(|p| p.1), true) / 3.0;
        // room for the guide lines drawn below the data at the largest dt (see below)
        let y_guide = all
            .iter()
            .filter(|p| p.0 >= dt_hi / 1.6 * 0.99)
            .fold(f64::MAX, |a, p| a.min(p.1))
            / 10.0;
        let e_lo = e_lo.min(y_guide / 256.0 / 1.5);
        let e_hi = fold(&mut all.iter().map(|p| p.1), false) * 6.0;
        let t_lo = fold(&mut times.iter().copied(), true) / 1.6;
        let t_hi = fold(&mut times.iter().copied(), false) * 1.6;

        for by_time in [false, true] {
            let area = &panels[c + if by_time { 3 } else { 0 }];
            let (x_lo, x_hi) = if by_time {
                (t_lo, t_hi)
            } else {
                (dt_lo, dt_hi)
            };
            let caption = if by_time {
                format!("{case_title}: error vs run time")
            } else {
                format!("{case_title}: error vs dt")
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(75)
                .build_cartesian_2d((x_lo..x_hi).log_scale(), (e_lo..e_hi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc(if by_time {
                    "run time of the run (loop time, s, one thread)"
                } else {
                    "timestep dt"
                })
                .y_desc("error (RMS over copies)")
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 16))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(205, 205, 205))
                .draw()?;

            if !by_time {
                // guide lines of slope 1 and 2, from below the data at the largest dt down
                // to the left (lower right of the panel, which the data leave empty)
                let x0 = dt_hi / 1.6;
                let y0 = y_guide;
                let grey = RGBColor(120, 120, 120);
                for (p, label) in [(1.0, "slope 1"), (2.0, "slope 2")] {
                    let x1 = x0 / 16.0;
                    chart.draw_series(DashedLineSeries::new(
                        vec![(x0, y0), (x1, y0 * (x1 / x0).powf(p))],
                        6,
                        5,
                        grey.stroke_width(1),
                    ))?;
                    let xl = x0 / 3.0;
                    chart.draw_series(std::iter::once(Text::new(
                        label,
                        (xl, y0 * (xl / x0).powf(p) / 1.5),
                        ("sans-serif", 14).into_font().color(&grey),
                    )))?;
                }
            }

            for (k, (case, m, label)) in measures.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                let s = pts(case, m, "sable", by_time);
                let l = pts(case, m, "lammps", by_time);
                let get = |p: &str, range: &str| {
                    order
                        .get(&(
                            case.to_string(),
                            m.to_string(),
                            p.to_string(),
                            range.to_string(),
                        ))
                        .copied()
                        .unwrap_or(f64::NAN)
                };
                let (sa, la) = (get("sable", "asymptotic"), get("lammps", "asymptotic"));
                let (sb, lb) = (get("sable", "brief"), get("lammps", "brief"));
                let mut legend =
                    format!("{label}: order {sa:.2} (dt <= 1.25e-4), {sb:.2} (4e-3..2.5e-4)");
                if (sa - la).abs() > 0.005 || (sb - lb).abs() > 0.005 {
                    legend += &format!(" (LAMMPS {la:.2}, {lb:.2})");
                }
                let legend = if by_time { label.to_string() } else { legend };
                chart
                    .draw_series(LineSeries::new(s.clone(), color.stroke_width(2)))?
                    .label(legend)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                    });
                chart.draw_series(s.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
                chart.draw_series(l.iter().map(|&p| Circle::new(p, 7, color.stroke_width(1))))?;
            }
            chart
                .configure_series_labels()
                .position(if by_time {
                    SeriesLabelPosition::LowerLeft
                } else {
                    SeriesLabelPosition::UpperLeft
                })
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font(("sans-serif", 14))
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}
