//! Checks of `sable analyze` (issue 6): each analysis against a case whose answer is known
//! exactly or statistically, with the tolerance stated where it is asserted.

mod common;
use common::*;
use sable::analyze::frames::{self, Layers};
use sable::analyze::msd::{self, Lags, Origins};
use std::io::Write;
use std::process::Command;

/// A small reproducible generator (xorshift64*) with Gaussian draws (Box-Muller).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

fn sable(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// Rows of a CSV written by sable analyze, as maps column -> text.
fn csv(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| head.iter().cloned().zip(csv_fields(l)).collect())
        .collect()
}

/// The fields of one CSV line (RFC 4180 quotes: run labels hold commas).
fn csv_fields(l: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = l.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

#[test]
fn run_labels_with_commas_stay_one_csv_field() {
    // two labelled runs (labels KEY=VALUE,... hold commas): each CSV row keeps its label in one
    // field, so the columns after it are where the header says (a lattice drifting by 0.3 per
    // frame: msd = 0.09 lag^2 in each run)
    let dir = fresh_dir("analyze-labels");
    let base: Vec<[f64; 3]> = (0..16)
        .map(|i| [(i % 4) as f64 + 0.5, (i / 4) as f64 + 0.5, 0.5])
        .collect();
    let steps: Vec<i64> = (0..5).map(|k| k * 1000).collect();
    let pos: Vec<Vec<[f64; 3]>> = (0..5)
        .map(|t| {
            base.iter()
                .map(|p| [p[0] + 0.3 * t as f64, p[1], p[2]])
                .collect()
        })
        .collect();
    write_dump(&dir.join("d.txt"), &steps, &pos, 8.0, true);
    let d = dir.join("d.txt");
    let out = dir.join("out");
    let (ok, so, se) = sable(&[
        "analyze",
        "msd",
        "--run",
        "A=1,T=10",
        d.to_str().unwrap(),
        "--run",
        "A=2,T=10",
        d.to_str().unwrap(),
        "--lags",
        "all",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(ok, "{so}\n{se}");
    let rows = csv(&out.join("msd.csv"));
    assert_eq!(rows.len(), 2 * 4);
    for r in &rows {
        assert!(r["run"] == "A=1,T=10" || r["run"] == "A=2,T=10", "{r:?}");
        let t = f(r, "lag_periods");
        assert!((f(r, "msd") - 0.09 * t * t).abs() < 1e-12, "{r:?}");
    }
}

fn f(r: &std::collections::HashMap<String, String>, k: &str) -> f64 {
    r[k].parse()
        .unwrap_or_else(|_| panic!("column {k}: '{}'", r[k]))
}

/// Write frames as a `dump custom` file (gzip when the name ends in .gz), wrapped into the box
/// in x and y, with image flags or without.
fn write_dump(path: &std::path::Path, steps: &[i64], pos: &[Vec<[f64; 3]>], l: f64, flags: bool) {
    let mut s = String::new();
    for (k, st) in steps.iter().enumerate() {
        s.push_str(&format!(
            "ITEM: TIMESTEP\n{st}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp fm\n0 {l}\n0 {l}\n-0.5 200\nITEM: ATOMS id type x y z{}\n",
            pos[k].len(),
            if flags { " ix iy iz" } else { "" }
        ));
        // rows in reverse id order: the analyses must match atoms by id
        for (i, p) in pos[k].iter().enumerate().rev() {
            let ix = (p[0] / l).floor();
            let iy = (p[1] / l).floor();
            let (x, y) = (p[0] - ix * l, p[1] - iy * l);
            if flags {
                s.push_str(&format!(
                    "{} 1 {x:.15} {y:.15} {:.15} {ix} {iy} 0\n",
                    i + 1,
                    p[2]
                ));
            } else {
                s.push_str(&format!("{} 1 {x:.15} {y:.15} {:.15}\n", i + 1, p[2]));
            }
        }
    }
    let file = std::fs::File::create(path).unwrap();
    if path.extension().is_some_and(|e| e == "gz") {
        let mut g = flate2::write::GzEncoder::new(file, flate2::Compression::fast());
        g.write_all(s.as_bytes()).unwrap();
        g.finish().unwrap();
    } else {
        std::io::BufWriter::new(file)
            .write_all(s.as_bytes())
            .unwrap();
    }
}

/// Random walks with a known diffusion coefficient: <dqm²>_xy = 4 D t, so α = 1 and D back.
#[test]
fn msd_of_random_walks_gives_alpha_1_and_d() {
    let (n, nf, d, dt_period) = (3000usize, 401usize, 0.02f64, 1.0f64);
    let sigma = (2.0 * d * dt_period).sqrt(); // per component and per period
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut pos = vec![vec![[0.0; 3]; n]];
    for p in pos[0].iter_mut() {
        *p = [rng.uniform() * 20.0, rng.uniform() * 20.0, 5.0];
    }
    for f in 1..nf {
        let mut p = pos[f - 1].clone();
        for q in p.iter_mut() {
            q[0] += sigma * rng.gauss();
            q[1] += sigma * rng.gauss();
        }
        pos.push(p);
    }
    // one period = 1000 steps of 0.001: t in periods and in time units coincide
    let steps: Vec<i64> = (0..nf as i64).map(|k| k * 1000).collect();
    let fr = frames::from_positions(
        steps,
        pos,
        [0.0; 3],
        [20.0, 20.0, 200.0],
        [true, true, false],
    );
    let clock = frames::Clock {
        dt: 0.001,
        period_steps: 1000.0,
        from_dump_interval: true,
    };
    let o = msd::Options {
        origins: Origins::Frame,
        ..msd::Options::default()
    };
    let c = msd::compute(&fr, &clock, &o).unwrap();
    let lags: Vec<f64> = c[0].points.iter().map(|p| p.lag).collect();
    // eq. 5.16's schedule up to 400
    assert_eq!(
        &lags[..12],
        &[1., 2., 3., 4., 5., 6., 7., 8., 9., 10., 20., 30.]
    );
    assert_eq!(*lags.last().unwrap(), 400.0);
    let fit = msd::fit(&c[0], 1.0, 100.0, 2).unwrap();
    eprintln!(
        "random walk: alpha = {}, D = {} (true 0.02)",
        fit.alpha, fit.d
    );
    assert!(
        (fit.alpha - 1.0).abs() < 0.02,
        "alpha = {} (1 within 2%)",
        fit.alpha
    );
    assert!(
        (fit.d - d).abs() < 0.03 * d,
        "D = {} (0.02 within 3%)",
        fit.d
    );
    // origins every τ (eq. 5.17) give the same answer with less statistics
    let o = msd::Options::default();
    let c = msd::compute(&fr, &clock, &o).unwrap();
    let fit = msd::fit(&c[0], 1.0, 100.0, 2).unwrap();
    assert!(
        (fit.alpha - 1.0).abs() < 0.02,
        "origins tau: alpha = {}",
        fit.alpha
    );
    assert!(
        (fit.d - d).abs() < 0.05 * d,
        "origins tau: D = {} (0.02 within 5%)",
        fit.d
    );
}

/// A lattice drifting at a constant velocity through the periodic sides, dumped wrapped without
/// image flags (gzip): unwrapping by the minimum image must give <dqm²> = |v|² t² exactly
/// (α = 2), the same as with image flags; layers are those of the lattice planes.
#[test]
fn msd_of_a_drifting_lattice_through_the_periodic_sides() {
    let dir = fresh_dir("analyze-drift");
    let (l, v) = (6.0, [0.37, -0.21]);
    let mut base = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..4 {
                base.push([i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5]);
            }
        }
    }
    let steps: Vec<i64> = (0..40).map(|k| k * 6300).collect();
    let pos: Vec<Vec<[f64; 3]>> = (0..40)
        .map(|t| {
            base.iter()
                .map(|p| [p[0] + v[0] * t as f64, p[1] + v[1] * t as f64, p[2]])
                .collect()
        })
        .collect();
    for (name, flags) in [("wrapped.gz", false), ("flags.txt", true)] {
        write_dump(&dir.join(name), &steps, &pos, l, flags);
        let out = dir.join(format!("out-{name}"));
        let (ok, so, se) = sable(&[
            "analyze",
            "msd",
            dir.join(name).to_str().unwrap(),
            "--layers",
            "each",
            "--lags",
            "all",
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ]);
        assert!(ok, "{so}\n{se}");
        if flags {
            assert!(so.contains("image flags ix iy iz"), "{so}");
        } else {
            assert!(so.contains("minimum image"), "{so}");
        }
        let rows = csv(&out.join("msd.csv"));
        assert_eq!(rows.len(), 4 * 39, "4 layers x 39 lags");
        let v2 = v[0] * v[0] + v[1] * v[1];
        for r in &rows {
            let t = f(r, "lag_periods");
            let want = v2 * t * t;
            assert!(
                (f(r, "msd") - want).abs() < 1e-9 * want.max(1.0),
                "{r:?}: want {want}"
            );
            assert_eq!(f(r, "pairs") as usize % 36, 0, "36 beads per layer");
        }
        let fits = csv(&out.join("fits.csv"));
        for r in &fits {
            assert!((f(r, "alpha") - 2.0).abs() < 1e-9, "{r:?}");
        }
        // --com: the drift is the centre of mass's: nothing is left
        let (ok, so, se) = sable(&[
            "analyze",
            "msd",
            dir.join(name).to_str().unwrap(),
            "--com",
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ]);
        assert!(ok && so.contains("centre of mass subtracted"), "{so}\n{se}");
        for r in &csv(&out.join("msd.csv")) {
            assert!(f(r, "msd").abs() < 1e-20, "{r:?}");
        }
    }
}

/// One gzip file per frame through a `*` pattern, as the report's deck writes them: the files are
/// read in step order whatever their names sort as (dump_900 before dump_1000), and give the same
/// table as one file holding every frame.
#[test]
fn msd_reads_a_pattern_of_one_file_per_frame() {
    let dir = fresh_dir("analyze-pattern");
    let mut rng = Rng(11);
    let l = 8.0;
    let mut pos = vec![(0..100)
        .map(|_| {
            [
                rng.uniform() * l,
                rng.uniform() * l,
                0.5 + rng.uniform() * 4.0,
            ]
        })
        .collect::<Vec<[f64; 3]>>()];
    for _ in 1..15 {
        let mut p = pos.last().unwrap().clone();
        for q in p.iter_mut() {
            q[0] += 0.3 * rng.gauss();
            q[1] += 0.3 * rng.gauss();
        }
        pos.push(p);
    }
    let steps: Vec<i64> = (0..15).map(|k| k * 100).collect();
    write_dump(&dir.join("all.txt"), &steps, &pos, l, false);
    std::fs::create_dir_all(dir.join("dump")).unwrap();
    for (k, st) in steps.iter().enumerate() {
        let name = dir.join("dump").join(format!("dump_vib_{st}.gz"));
        write_dump(&name, &[*st], std::slice::from_ref(&pos[k]), l, false);
    }
    let mut tables = Vec::new();
    for src in [dir.join("all.txt"), dir.join("dump").join("dump_vib_*.gz")] {
        let out = dir.join(format!("out{}", tables.len()));
        let (ok, so, se) = sable(&[
            "analyze",
            "msd",
            src.to_str().unwrap(),
            "--lags",
            "all",
            "--origins",
            "frame",
            "--layers",
            "each",
            "--label",
            "r",
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ]);
        assert!(ok, "{so}\n{se}");
        assert!(so.contains("15 frames (steps 0..1400)"), "{so}");
        tables.push(std::fs::read_to_string(out.join("msd.csv")).unwrap());
    }
    assert_eq!(tables[0], tables[1]);
    assert!(tables[0].lines().count() > 14);
}

/// Bad input names the file and line.
#[test]
fn msd_bad_input_names_file_and_line() {
    let dir = fresh_dir("analyze-bad");
    let p = dir.join("bad.dump");
    std::fs::write(
        &p,
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp fm\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0 0 0\n2 0 zero 0\n",
    )
    .unwrap();
    let (ok, _, se) = sable(&[
        "analyze",
        "msd",
        p.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(se.contains("bad.dump:11") && se.contains("zero"), "{se}");
    let (ok, _, se) = sable(&["analyze", "msd", "--lags", "sometimes", p.to_str().unwrap()]);
    assert!(!ok && se.contains("--lags"), "{se}");
    let (ok, _, se) = sable(&["analyze", "msd", "--layer", "3", p.to_str().unwrap()]);
    // clap's suggestion
    assert!(
        !ok && se.contains("similar argument exists: '--layers'"),
        "{se}"
    );
    let (ok, _, se) = sable(&["analyze", "msd", dir.join("none_*.gz").to_str().unwrap()]);
    assert!(!ok && se.contains("no file matches"), "{se}");
}

/// The whole group's <dqm²> from LAMMPS's own dump equals LAMMPS's `compute msd` on the same run
/// (tests/analyze/in.msd: 300 beads on a vibrated floor, crossing the periodic sides; dump every
/// 100 steps with ix iy iz, printed with %.17g; compute msd printed with %.16g by fix ave/time).
/// Tolerance 1e-12 relative: the positions are printed to 17 digits (round-off 1e-16 of a
/// coordinate of a few diameters), the msd to 16.
#[test]
fn msd_of_the_whole_group_equals_lammps_compute_msd() {
    let Some(lmp) = lammps() else { return };
    let dir = fresh_dir("analyze-lammps-msd");
    std::fs::copy(root().join("tests/analyze/in.msd"), dir.join("in.msd")).unwrap();
    let o = Command::new(&lmp)
        .args(["-in", "in.msd", "-log", "log.lammps"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let out = dir.join("out");
    let (ok, so, se) = sable(&[
        "analyze",
        "msd",
        dir.join("dump.msd").to_str().unwrap(),
        "--dims",
        "xyz",
        "--lags",
        "all",
        "--origins",
        "first",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(ok, "{so}\n{se}");
    let ours = csv(&out.join("msd.csv"));
    let theirs: Vec<Vec<f64>> = std::fs::read_to_string(dir.join("msd.txt"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    assert_eq!(theirs.len(), 31);
    assert_eq!(ours.len(), 30, "lags 1..30 dump intervals");
    let mut worst = 0.0f64;
    for r in &ours {
        let step = (f(r, "lag_periods") * 100.0).round();
        let t = theirs
            .iter()
            .find(|t| t[0] == step)
            .expect("a LAMMPS row at that step");
        for (col, k) in [("msd_x", 1), ("msd_y", 2), ("msd_z", 3), ("msd", 4)] {
            let rel = (f(r, col) - t[k]).abs() / t[k].abs();
            worst = worst.max(rel);
            assert!(
                rel < 1e-12,
                "step {step} {col}: sable {} LAMMPS {}",
                f(r, col),
                t[k]
            );
        }
    }
    eprintln!("sable analyze msd vs LAMMPS compute msd: worst relative difference {worst:e}");
}

#[test]
fn layers_parse_as_a_physicist_writes_them() {
    assert_eq!(frames::parse_layers("all").unwrap(), Layers::All);
    assert_eq!(
        frames::parse_layers("10:12").unwrap(),
        Layers::List(vec![10, 11, 12])
    );
    assert_eq!(
        frames::parse_layers("5,25,45").unwrap(),
        Layers::List(vec![5, 25, 45])
    );
    assert!(frames::parse_layers("0").is_err());
    assert_eq!(msd::report_lags(1000.0).len(), 28);
    let _ = Lags::All;
}

use sable::analyze::phi;

/// FCC positions (touching beads of diameter 1: cube edge √2) in an m×m×k block of cells,
/// resting on the floor z = 0.
fn fcc(m: usize, k: usize) -> (Vec<[f64; 3]>, f64) {
    let a = 2f64.sqrt();
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let mut v = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for l in 0..k {
                for b in basis {
                    v.push([
                        (i as f64 + b[0] + 0.25) * a,
                        (j as f64 + b[1] + 0.25) * a,
                        0.5 + (l as f64 + b[2]) * a,
                    ]);
                }
            }
        }
    }
    (v, m as f64 * a)
}

/// A perfect FCC crystal: Φ = π/(3√2) = 0.74048. Over whole periods of its layering (a/2),
/// the mean of the slices is the crystal's fraction: 1e-4 from the library (slices inside the
/// window, midpoint rule over whole periods), 1e-3 from the command line (--bulk on the default
/// 3,000-slice grid, whose end slices straddle the window's ends).
#[test]
fn phi_of_a_perfect_fcc_crystal() {
    let want = std::f64::consts::PI / (3.0 * 2f64.sqrt());
    let (pos, l) = fcc(4, 12);
    let a = 2f64.sqrt();
    let zs: Vec<f64> = pos.iter().map(|p| p[2]).collect();
    let (z0, z1) = (0.5 + 3.0 * a, 0.5 + 9.0 * a); // 12 periods of a/2 inside the crystal
    let p = phi::profile(&zs, 0.5, l * l, z0, z1, 3000);
    let m = p.iter().sum::<f64>() / p.len() as f64;
    eprintln!("FCC: library mean {m} (want {want})");
    assert!(
        (m - want).abs() < 1e-4,
        "FCC Φ {m}, want {want} within 1e-4"
    );
    // the command line on a dump of it
    let dir = fresh_dir("analyze-fcc");
    write_dump(
        &dir.join("fcc.dump"),
        &[0],
        std::slice::from_ref(&pos),
        l,
        false,
    );
    let out = dir.join("out");
    let bulk = format!("{z0}:{z1}");
    let (ok, so, se) = sable(&[
        "analyze",
        "phi",
        dir.join("fcc.dump").to_str().unwrap(),
        "--bulk",
        &bulk,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{so}\n{se}");
    let rows = csv(&out.join("phi_time.csv"));
    let b = f(&rows[0], "phi_bulk");
    eprintln!("FCC: command line bulk {b}");
    assert!(
        (b - want).abs() < 1e-3,
        "FCC bulk Φ {b}, want {want} within 1e-3\n{so}"
    );
    // the default window (10 diameters above the floor to 2 below the surface) is not a whole
    // number of periods: within 2%
    let (ok, so, _) = sable(&[
        "analyze",
        "phi",
        dir.join("fcc.dump").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(ok);
    let b = f(&csv(&out.join("phi_time.csv"))[0], "phi_bulk");
    assert!((b - want).abs() < 0.02 * want, "default window: {b}\n{so}");
}

/// One bead: each slice's Φ_h is its exact disc π(R² - dz²)/L² (eq. 5.4), and the slices add up
/// to the bead's volume πD³/6 (to the midpoint rule's error at the two end slices: 5.6e-6
/// relative with slices of D/300; asserted 1e-5).
#[test]
fn phi_of_a_single_bead_is_its_exact_sections() {
    let (l, zb, r) = (5.0, 3.2, 0.5);
    let (z0, z1, n) = (0.0, 10.0, 3000);
    let p = phi::profile(&[zb], r, l * l, z0, z1, n);
    let z = phi::heights(z0, z1, n);
    let mut vol = 0.0;
    for (zh, ph) in z.iter().zip(&p) {
        let dz = zh - zb;
        let exact = if dz.abs() < r {
            std::f64::consts::PI * (r * r - dz * dz) / (l * l)
        } else {
            0.0
        };
        assert!((ph - exact).abs() < 1e-15, "slice at {zh}: {ph} vs {exact}");
        vol += ph * (z1 - z0) / n as f64 * l * l;
    }
    let want = std::f64::consts::PI / 6.0;
    eprintln!("single bead: volume from the slices {vol}, exact {want}");
    assert!((vol - want).abs() < 1e-5 * want, "volume {vol} vs {want}");
}

/// The steady-state test: Φ relaxing as 0.62 + 0.02(1 - e^{-t/50}) with noise 0.001 is steady
/// after a few relaxation times, with the plateau's value; a steady ramp never is.
#[test]
fn phi_steady_state_test() {
    let mut rng = Rng(42);
    let t: Vec<f64> = (0..1000).map(|k| k as f64).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|t| 0.62 + 0.02 * (1.0 - (-t / 50.0).exp()) + 0.001 * rng.gauss())
        .collect();
    let s = phi::steady(&t, &v).unwrap();
    let k = s.start.expect("steady");
    eprintln!("steady from period {}: {} ± {}", t[k], s.mean, s.scatter);
    assert!((100.0..=400.0).contains(&t[k]), "start {}", t[k]);
    assert!((s.mean - 0.64).abs() < 0.001, "plateau {}", s.mean);
    let ramp: Vec<f64> = t
        .iter()
        .map(|t| 0.6 + 1e-5 * t + 0.001 * rng.gauss())
        .collect();
    assert!(phi::steady(&t, &ramp).unwrap().start.is_none());
}

/// `sable units`: the report's worked example for 100 µm glass beads (§4.2.2, eq. 5.18).
/// T, f, dt and the viscosity factor to the report's 3 printed digits (0.5%); γn to its one
/// digit (4e-6: 3.909e-6, within 3%); kn to 2% (1.224 against the report's 1.24, which rounds
/// the bead mass up to 1.27e-9 kg).
#[test]
fn units_worked_example_of_the_report() {
    use sable::analyze::units::{convert, parse_length, Units, Values};
    let d = parse_length("100um").unwrap();
    assert!((d - 1e-4).abs() < 1e-18);
    let u = Units::new(d, 2400.0, 9.81);
    let c = convert(&u, &Values::default());
    let near = |x: f64, want: f64, tol: f64, what: &str| {
        assert!(
            (x - want).abs() <= tol * want,
            "{what}: {x} vs the report's {want}"
        );
    };
    near(u.time, 3.19e-3, 0.005, "T_chute");
    near(c.period, 3.19e-2, 0.005, "T");
    near(c.frequency, 31.3, 0.005, "f");
    near(c.timestep, 3.19e-6, 0.005, "dt");
    near(u.bead_mass(), 1.257e-9, 0.001, "bead mass");
    near(c.kn, 1.24, 0.02, "kn");
    near(c.gamman, 4e-6, 0.03, "γn");
    near(
        c.viscosity_report,
        3.9e-3,
        0.01,
        "viscosity factor of eq. 5.18",
    );
    // the command line prints them
    let (ok, so, se) = sable(&["units", "--diameter", "100um", "--density", "2400"]);
    assert!(ok, "{se}");
    for s in [
        "3.193e-2 s",
        "31.3 Hz",
        "1.224e0 kg/s²",
        "3.909e-6 kg/s",
        "3.936e-3 kg/(m s)",
    ] {
        assert!(so.contains(s), "missing {s} in\n{so}");
    }
    let (ok, _, se) = sable(&["units", "--diametre", "1mm"]);
    assert!(
        !ok && se.contains("similar argument exists: '--diameter'"),
        "{se}"
    );
}

/// The fits of §5.3.1: samples of Student's t (ν = 4, σ = 0.02) give back ν within 10% and σ
/// within 3%, and the t wins on AIC; Gaussian samples make the Gaussian win (the t's extra
/// parameter is not earned: ν runs to its bound or AIC is within 2 in the Gaussian's favour).
#[test]
fn displacement_fits_tell_student_from_gauss() {
    use sable::analyze::displacement::{fit_gauss, fit_student, ln_gamma};
    assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
    assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    let mut rng = Rng(7);
    let (nu, sigma, n) = (4usize, 0.02, 20000);
    let t: Vec<f64> = (0..n)
        .map(|_| {
            let z = rng.gauss();
            let chi2: f64 = (0..nu).map(|_| rng.gauss().powi(2)).sum();
            0.001 + sigma * z / (chi2 / nu as f64).sqrt()
        })
        .collect();
    let ft = fit_student(&t).unwrap();
    let fg = fit_gauss(&t).unwrap();
    eprintln!(
        "t samples: nu = {} sigma = {} mu = {}; AIC t {} gauss {}",
        ft.nu,
        ft.sigma,
        ft.mu,
        ft.aic(),
        fg.aic()
    );
    assert!((ft.nu - 4.0).abs() < 0.4, "nu = {}", ft.nu);
    assert!(
        (ft.sigma - sigma).abs() < 0.03 * sigma,
        "sigma = {}",
        ft.sigma
    );
    assert!(ft.aic() < fg.aic());
    let g: Vec<f64> = (0..n).map(|_| 0.01 * rng.gauss()).collect();
    let ft = fit_student(&g).unwrap();
    let fg = fit_gauss(&g).unwrap();
    eprintln!(
        "gauss samples: nu = {}; AIC t {} gauss {}",
        ft.nu,
        ft.aic(),
        fg.aic()
    );
    assert!(fg.aic() <= ft.aic(), "Gauss must win on Gaussian samples");
    assert!((fg.sigma - 0.01).abs() < 0.02 * 0.01);
}

/// The command line of displacement and trajectory on the drifting lattice: every bead moves by
/// the drift (δx exactly, the histogram collapses), and a trajectory is the straight line.
#[test]
fn displacement_and_trajectory_command_lines() {
    let dir = fresh_dir("analyze-disp");
    let mut rng = Rng(3);
    let l = 6.0;
    let base: Vec<[f64; 3]> = (0..200)
        .map(|_| {
            [
                rng.uniform() * l,
                rng.uniform() * l,
                0.5 + rng.uniform() * 5.0,
            ]
        })
        .collect();
    let mut pos = vec![base.clone()];
    for _ in 1..20 {
        let mut p = pos.last().unwrap().clone();
        for q in p.iter_mut() {
            q[0] += 0.05 * rng.gauss() + 0.4;
            q[1] += 0.05 * rng.gauss();
        }
        pos.push(p);
    }
    let steps: Vec<i64> = (0..20).map(|k| k * 100).collect();
    write_dump(&dir.join("walk.gz"), &steps, &pos, l, false);
    let out = dir.join("out");
    let (ok, so, se) = sable(&[
        "analyze",
        "displacement",
        dir.join("walk.gz").to_str().unwrap(),
        "--interval",
        "1",
        "--pool",
        "--layers",
        "each",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{so}\n{se}");
    let fits = csv(&out.join("fits.csv"));
    assert!(fits.len() >= 5, "{fits:?}");
    let all: f64 = fits.iter().map(|r| f(r, "beads")).sum();
    assert_eq!(
        all as usize,
        200 * 19,
        "every bead in one layer per interval"
    );
    for r in &fits {
        if f(r, "beads") > 300.0 {
            assert!((f(r, "gauss_mu") - 0.4).abs() < 0.01, "{r:?}");
            assert!((f(r, "gauss_sigma") - 0.05).abs() < 0.005, "{r:?}");
        }
    }
    let (ok, so, se) = sable(&[
        "analyze",
        "trajectory",
        "7",
        "12",
        dir.join("walk.gz").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{so}\n{se}");
    let rows = csv(&out.join("trajectory.csv"));
    assert_eq!(rows.len(), 40);
    let last = rows
        .iter()
        .find(|r| r["id"] == "7" && r["step"] == "1900")
        .unwrap();
    let want = pos[19][6][0] - pos[0][6][0];
    assert!(
        (f(last, "dx") - want).abs() < 1e-9,
        "unwrapped dx {} vs {want}",
        f(last, "dx")
    );
}

/// Three layers of 16 beads, each layer moving as a block by its own vector per period (layer 1
/// along x, layer 2 along y while rising and falling by 0.2, layer 3 along x and y with each bead
/// also off by ±e in x per period, half one way and half the other). With lag k periods (xy):
/// the plain <dqm²> of a layer is |d|² k² (+ e² k² in layer 3: the ± cross terms cancel);
/// `--com layer` takes each layer's own mean motion out and leaves 0, and e² k² in layer 3;
/// `--com pile` takes the mean of the whole pile, |d - d_pile|² k² (+ e² k²). The mean height of
/// each layer per frame is its starting mean plus its known rise.
fn layered_blocks() -> (frames::Frames, frames::Clock, [[f64; 3]; 3], f64, Vec<f64>) {
    let d = [[0.3, 0.0, 0.0], [0.0, -0.25, 0.0], [0.15, 0.1, 0.0]];
    let e = 0.05;
    let rise = |f: usize| if f % 2 == 1 { 0.2 } else { 0.0 };
    let mut base = Vec::new();
    for l in 0..3 {
        for i in 0..4 {
            for j in 0..4 {
                base.push((l, [i as f64 * 1.1, j as f64 * 1.1, l as f64 + 0.3]));
            }
        }
    }
    let nf = 21;
    let pos: Vec<Vec<[f64; 3]>> = (0..nf)
        .map(|f| {
            base.iter()
                .enumerate()
                .map(|(k, (l, p))| {
                    let t = f as f64;
                    let mut q = [p[0] + d[*l][0] * t, p[1] + d[*l][1] * t, p[2]];
                    if *l == 1 {
                        q[2] += rise(f);
                    }
                    if *l == 2 {
                        q[0] += if k % 2 == 0 { e } else { -e } * t;
                    }
                    q
                })
                .collect()
        })
        .collect();
    let heights: Vec<f64> = (0..nf)
        .flat_map(|f| (0..3).map(move |l| l as f64 + 0.3 + if l == 1 { rise(f) } else { 0.0 }))
        .collect();
    let steps: Vec<i64> = (0..nf as i64).map(|k| k * 1000).collect();
    let fr = frames::from_positions(
        steps,
        pos,
        [0.0; 3],
        [100.0, 100.0, 100.0],
        [true, true, false],
    );
    let clock = frames::Clock {
        dt: 0.001,
        period_steps: 1000.0,
        from_dump_interval: true,
    };
    (fr, clock, d, e, heights)
}

#[test]
fn msd_without_the_drift_of_each_layer_and_the_mean_height_of_each_layer() {
    let (fr, clock, d, e, heights) = layered_blocks();
    let pile = [
        (d[0][0] + d[1][0] + d[2][0]) / 3.0,
        (d[0][1] + d[1][1] + d[2][1]) / 3.0,
    ];
    let norm2 = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
    for com in [msd::Com::No, msd::Com::Layer, msd::Com::Pile] {
        let o = msd::Options {
            layers: Layers::Each,
            lags: Lags::All,
            origins: Origins::Frame,
            com,
            ..msd::Options::default()
        };
        let curves = msd::compute(&fr, &clock, &o).unwrap();
        assert_eq!(curves.len(), 3, "{com:?}: three layers");
        for c in &curves {
            let l = (c.layer.unwrap() - 1) as usize;
            let spread = if l == 2 { e * e } else { 0.0 };
            let per = match com {
                msd::Com::No => norm2([d[l][0], d[l][1]]) + spread,
                msd::Com::Layer => spread,
                msd::Com::Pile => norm2([d[l][0] - pile[0], d[l][1] - pile[1]]) + spread,
            };
            assert_eq!(c.points.len(), 20, "{com:?}: lags 1..20");
            for p in &c.points {
                let want = per * p.lag * p.lag;
                assert!(
                    (p.msd - want).abs() < 1e-12 * want.max(1.0),
                    "{com:?} layer {}: lag {}: {} want {want}",
                    l + 1,
                    p.lag,
                    p.msd
                );
                assert_eq!(p.pairs % 16, 0);
            }
        }
    }
    // the plain MSD of layer 1 is |d|² τ² = 0.09 τ², and removing its drift leaves exactly 0
    let o = msd::Options {
        layers: Layers::List(vec![1]),
        lags: Lags::All,
        com: msd::Com::Layer,
        ..msd::Options::default()
    };
    let c = msd::compute(&fr, &clock, &o).unwrap();
    assert!(
        c[0].points.iter().all(|p| p.msd.abs() < 1e-24),
        "{:?}",
        c[0]
    );
    // mean heights: layers at the first frame, one row per layer and frame
    let o = msd::Options {
        layers: Layers::Each,
        ..msd::Options::default()
    };
    let h = msd::heights(&fr, &clock, &o);
    assert_eq!(h.len(), 3 * 21);
    for r in &h {
        let l = (r.layer.unwrap() - 1) as usize;
        let f = (r.step / 1000) as usize;
        assert_eq!(r.beads, 16);
        assert!((r.periods - f as f64).abs() < 1e-12);
        assert!(
            (r.mean_z - heights[3 * f + l]).abs() < 1e-12,
            "layer {} frame {f}: {} want {}",
            l + 1,
            r.mean_z,
            heights[3 * f + l]
        );
    }
    // the whole pile (--layers all): its mean height
    let h = msd::heights(&fr, &clock, &msd::Options::default());
    assert_eq!(h.len(), 21);
    assert!(
        (h[1].mean_z - (0.3 + 1.5 + 2.3) / 3.0).abs() < 1e-12,
        "{:?}",
        h[1]
    );
}

#[test]
fn msd_com_layer_on_the_command_line_and_height_csv() {
    let (fr, _, _, e, heights) = layered_blocks();
    let dir = fresh_dir("analyze-com-layer");
    write_dump(&dir.join("blocks.txt"), &fr.steps, &fr.pos, 100.0, true);
    let p = dir.join("blocks.txt");
    for (words, spread3) in [
        (vec!["--com", "layer"], e * e),
        (vec!["--com=layer"], e * e),
        (vec!["--com"], -1.0),
        (vec!["--com", "pile"], -1.0),
    ] {
        let out = dir.join("out");
        let mut args = vec!["analyze", "msd", "--layers", "each", "--lags", "all"];
        args.extend(words.iter());
        args.extend([
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ]);
        let (ok, so, se) = sable(&args);
        assert!(ok, "{words:?}: {so}\n{se}");
        let rows = csv(&out.join("msd.csv"));
        assert_eq!(rows.len(), 3 * 20, "{words:?}");
        if spread3 >= 0.0 {
            assert!(so.contains("each layer's own centre of mass"), "{so}");
            for r in &rows {
                let t = f(r, "lag_periods");
                let want = if r["layer"] == "3" {
                    spread3 * t * t
                } else {
                    0.0
                };
                assert!((f(r, "msd") - want).abs() < 1e-9, "{words:?} {r:?}");
            }
        } else {
            assert!(so.contains("the pile's centre of mass"), "{so}");
        }
        let h = csv(&out.join("height.csv"));
        assert_eq!(h.len(), 3 * 21);
        for r in &h {
            let (l, fr_) = (
                r["layer"].parse::<usize>().unwrap() - 1,
                f(r, "step") as usize / 1000,
            );
            assert!(
                (f(r, "mean_z") - heights[3 * fr_ + l]).abs() < 1e-9,
                "{r:?}"
            );
            assert_eq!(f(r, "beads") as usize, 16);
            assert!((f(r, "time_periods") - fr_ as f64).abs() < 1e-12);
        }
    }
    // a bad value is clap's bad command line, with the values it takes
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["analyze", "msd", "--com=layers", p.to_str().unwrap()])
        .output()
        .unwrap();
    let se = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{se}");
    assert!(
        se.contains("'layers'") && se.contains("pile, layer"),
        "{se}"
    );
}
