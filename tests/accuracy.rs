//! Observed order of accuracy of sable's integrator against the analytic solution: the `bead`
//! and `bead0` cases of `scripts/error-vs-dt.sh` (docs/accuracy.md), ported from
//! `scripts/error-vs-dt/evd.py` (`bead_setup`, `oscillator`, `bead_measures`, `fit_slope`) so that
//! no python runs at test time.
//!
//! 64 beads (d = 1, density 1, m = pi/6, g = 1) fall onto the report's floor (kn 5200, the 2013
//! `wall/gran` law in 2025 syntax, deck template `scripts/error-vs-dt/bead.in`) and touch it at
//! speed 1, at 64 evenly spaced places within a step; the first bounce's restitution and contact
//! time of each bead are read from the free flights before and after the contact, and the error
//! at a dt is the RMS over the beads against the exact damped oscillator with gravity inside the
//! contact.
//!
//! What is checked and why:
//! - `fix nve/sphere` is velocity Verlet, second order for a force that depends on positions
//!   only: the undamped control (gamma_n = 0) must show order 2 in both measures.
//! - The normal damping force -gamma_n m_eff v_n uses the half-step velocity (forces are computed
//!   between the two half kicks) and switches on with a jump at first touch: with the report's
//!   gamma_n = 5.2 the integrator is first order, as LAMMPS's is (docs/accuracy.md). The test
//!   asserts that order, an absolute bound on the error at the report's dt = 1e-3, and that every
//!   error equals the committed `docs/accuracy/error-vs-dt.csv` (sable rows) to 1%: the runs are
//!   deterministic, so a change there is a change of the integrator or of the contact law.

mod common;
use common::*;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::process::Command;

const KN: f64 = 5200.0;
const GAMMA_N: f64 = 5.2;
const G: f64 = 1.0;
const MASS: f64 = PI / 6.0; // d = 1, density 1
const R: f64 = 0.5;
const NCOPY: usize = 64;
const T_END: f64 = 0.6;

/// The timesteps, 4e-3 / 2^k as evd.py makes them (so the decks are the committed runs'): the
/// brief's 1e-3 ... 1.25e-4 and two finer. With only the four, the undamped restitution's fitted
/// order is 2.26 (its per-dt error still wobbles by a factor ~1.5 about the dt^2 line: 5.9e-4,
/// 1.8e-4, 1.6e-5, 7.0e-6), too close to the bound 2.3; down to 3.125e-5 it is 2.02 and the
/// damped orders are 1.09 and 1.07, nearer their asymptotic 0.85 and 1.01. The six runs are
/// 37,800 steps of 64 beads per case, well under a second in release.
const DTS: [f64; 6] = [
    4e-3 / 4.0,
    4e-3 / 8.0,
    4e-3 / 16.0,
    4e-3 / 32.0,
    4e-3 / 64.0,
    4e-3 / 128.0,
];

/// Python's `repr(float)` (evd.py `fmt`): the shortest text that reads back as the same f64.
/// Rust's `{:?}` is that too, with the same switch to an exponent (below 1e-4, from 1e16), but
/// spells the exponent `e-5` where python writes `e-05`: padded here, so the decks and data files
/// are the committed runs' text for text (but for the data file's title line).
fn fmt(x: f64) -> String {
    let s = format!("{x:?}");
    match s.split_once('e') {
        Some((m, e)) => {
            let (sign, digits) = e.strip_prefix('-').map_or(("+", e), |d| ("-", d));
            format!("{m}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

/// evd.py `bead_setup`: bead i (1..64) starts on the free fall from rest at z = 1 at time
/// 0.5 + s_i, s_i = (i - 0.5) dt / 64, so it touches the floor (z = R) at speed 1 at
/// t = 0.5 - s_i. Written as evd.py `write_data` writes it.
fn bead_data(dt: f64) -> String {
    let n = NCOPY as f64;
    let mut atoms = String::new();
    let mut vels = String::new();
    for i in 1..=NCOPY {
        let fi = i as f64;
        let s = 0.5 + (fi - 0.5) * dt / n;
        let x = -(n - 1.0) + 2.0 * (fi - 1.0);
        let z = 1.0 - 0.5 * G * s * s;
        atoms.push_str(&format!(
            "{i} 1 {} {} {} {} {}\n",
            fmt(1.0),
            fmt(1.0),
            fmt(x),
            fmt(0.0),
            fmt(z)
        ));
        vels.push_str(&format!(
            "{i} {} {} {} {} {} {}\n",
            fmt(0.0),
            fmt(0.0),
            fmt(-G * s),
            fmt(0.0),
            fmt(0.0),
            fmt(0.0)
        ));
    }
    let mut t = String::from("LAMMPS data file: error-vs-dt bead (tests/accuracy.rs)\n\n");
    t += &format!("{NCOPY} atoms\n1 atom types\n\n");
    for ((lo, hi), ax) in [(-(n + 1.0), n + 1.0), (-2.0, 2.0), (-0.5, 5.0)]
        .into_iter()
        .zip(["x", "y", "z"])
    {
        t += &format!("{} {} {ax}lo {ax}hi\n", fmt(lo), fmt(hi));
    }
    t += "\nAtoms # sphere\n\n";
    t += &atoms;
    t += "\nVelocities\n\n";
    t += &vels;
    t
}

/// evd.py `oscillator`: first bounce of delta'' + gamma delta' + w0sq delta = gravity,
/// delta(0) = 0, delta'(0) = v_in; (restitution, contact time) at the first return to delta = 0.
fn oscillator(v_in: f64, w0sq: f64, gravity: f64, gamma: f64) -> (f64, f64) {
    let beta = 0.5 * gamma;
    let w = (w0sq - beta * beta).sqrt();
    let deq = gravity / w0sq;
    let a = -deq;
    let b = (v_in + beta * a) / w;
    let delta = |t: f64| deq + (-beta * t).exp() * (a * (w * t).cos() + b * (w * t).sin());
    let ddelta = |t: f64| {
        let (c, s) = ((w * t).cos(), (w * t).sin());
        (-beta * t).exp() * (-beta * (a * c + b * s) + w * (-a * s + b * c))
    };
    let (mut lo, mut hi) = (0.5 * PI / w, 1.5 * PI / w);
    assert!(delta(lo) > 0.0 && 0.0 > delta(hi), "oscillator: no bracket");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if delta(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let tc = 0.5 * (lo + hi);
    (-ddelta(tc) / v_in, tc)
}

/// evd.py `fit_slope`: least-squares slope of log(err) against log(dt).
fn fit_slope(pts: &[(f64, f64)]) -> f64 {
    let xs: Vec<f64> = pts.iter().map(|p| p.0.ln()).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

/// Run the bead deck at `dt` with the floor's `gamma_n`; per bead (restitution, contact time)
/// as evd.py `bead_measures`: velocity Verlet is exact for a constant force, so the flights
/// before and after the contact are exact parabolas and their crossings of z = R are the
/// contact's start and end.
fn bead_run(case: &str, dt: f64, gamma_n: f64) -> Vec<(f64, f64)> {
    let nsteps = (T_END / dt).round() as i64;
    assert!(
        (T_END / dt - nsteps as f64).abs() < 1e-6,
        "T_END/dt not an integer at dt {dt}"
    );
    let template =
        std::fs::read_to_string(root().join("scripts/error-vs-dt/bead.in")).expect("bead.in");
    let deck = template
        .replace("@DT@", &fmt(dt))
        .replace("@NSTEPS@", &nsteps.to_string())
        .replace("@GAMMA_N@", &fmt(gamma_n));
    let dir = fresh_dir(&format!("accuracy-{case}-{dt:e}"));
    std::fs::write(dir.join("in.bead"), deck).unwrap();
    std::fs::write(dir.join("data.bead"), bead_data(dt)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.bead", "-log", "log.lammps"])
        .current_dir(&dir)
        .output()
        .expect("run sable");
    assert!(
        out.status.success(),
        "sable failed on {case} at dt {dt} in {}:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let frames = sable::io::dump_read::read_custom(&dir.join("dump.end").to_string_lossy())
        .unwrap_or_else(|e| panic!("dump of {case} at dt {dt}: {e}"));
    assert!(frames.len() >= 2, "{case} dt {dt}: fewer than 2 frames");
    let (first, last) = (&frames[0], &frames[frames.len() - 1]);
    assert_eq!(last.step, nsteps, "{case} dt {dt}: last frame's step");
    let (kz, kvz) = (first.col("z").unwrap(), first.col("vz").unwrap());
    let (a, b) = (first.by_id().unwrap(), last.by_id().unwrap());
    assert_eq!(a.len(), NCOPY, "{case} dt {dt}: beads in the first frame");
    assert_eq!(b.len(), NCOPY, "{case} dt {dt}: beads in the last frame");
    a.iter()
        .map(|(id, p)| {
            let q = b[id];
            let (z0, vz0, z1, vz1) = (p[kz], p[kvz], q[kz], q[kvz]);
            let v_in = (vz0 * vz0 + 2.0 * G * (z0 - R)).sqrt();
            let t0 = (v_in + vz0) / G;
            let v_out = (vz1 * vz1 + 2.0 * G * (z1 - R)).sqrt();
            let t1 = T_END - (v_out - vz1) / G;
            (v_out / v_in, t1 - t0)
        })
        .collect()
}

fn rms(xs: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = xs.collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// The sable rows of docs/accuracy/error-vs-dt.csv: (case, measure, dt as "%.6e") -> err_rms.
fn committed_errors() -> HashMap<(String, String, String), f64> {
    let path = root().join("docs/accuracy/error-vs-dt.csv");
    let text = std::fs::read_to_string(&path).expect("docs/accuracy/error-vs-dt.csv");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (c_case, c_meas, c_prog, c_dt, c_err) = (
        col("case"),
        col("measure"),
        col("program"),
        col("dt"),
        col("err_rms"),
    );
    let mut m = HashMap::new();
    for l in lines {
        let w: Vec<&str> = l.split(',').collect();
        if w.len() > c_err && w[c_prog] == "sable" && w[c_case].starts_with("bead") {
            let dt: f64 = w[c_dt].parse().unwrap();
            m.insert(
                (w[c_case].to_string(), w[c_meas].to_string(), dt_tag(dt)),
                w[c_err].parse().unwrap(),
            );
        }
    }
    m
}

/// evd.py `dt_tag` ("%.6e" in python, e.g. 1.000000e-03).
fn dt_tag(dt: f64) -> String {
    let s = format!("{dt:.6e}");
    let (mant, exp) = s.split_once('e').unwrap();
    let e: i32 = exp.parse().unwrap();
    format!("{mant}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

#[test]
fn integrator_order_against_the_exact_damped_oscillator() {
    let started = std::time::Instant::now();
    let w0sq = KN / MASS;
    // exact first bounce at v_in = 1 with gravity inside the contact (docs/accuracy/summary.txt:
    // e = 0.92026552, t_c = 0.03174528 s damped; undamped e = 1 exactly)
    let (e_g, tc_g) = oscillator(1.0, w0sq, G, GAMMA_N);
    let (_, tc_u) = oscillator(1.0, w0sq, G, 0.0);
    assert!(
        (e_g - 0.92026552).abs() < 1e-8 && (tc_g - 0.03174528).abs() < 1e-8,
        "exact damped bounce: measured e = {e_g:.8}, t_c = {tc_g:.8}, expected 0.92026552, \
         0.03174528 (docs/accuracy/summary.txt)"
    );
    let committed = committed_errors();

    // err[(case, measure)] = [(dt, RMS error over the beads)]
    let mut err: HashMap<(&str, &str), Vec<(f64, f64)>> = HashMap::new();
    let mut report = String::new();
    for (case, gamma, e_exact, tc_exact) in
        [("bead", GAMMA_N, e_g, tc_g), ("bead0", 0.0, 1.0, tc_u)]
    {
        for &dt in &DTS {
            let beads = bead_run(case, dt, gamma);
            // bead: relative errors; bead0: e - 1 (relative to the exact 1) and relative t_c
            let e_rms = rms(beads.iter().map(|b| (b.0 - e_exact) / e_exact));
            let tc_rms = rms(beads.iter().map(|b| (b.1 - tc_exact) / tc_exact));
            for (measure, v) in [("restitution", e_rms), ("contact_time", tc_rms)] {
                err.entry((case, measure)).or_default().push((dt, v));
                let key = (case.to_string(), measure.to_string(), dt_tag(dt));
                let c = *committed.get(&key).unwrap_or_else(|| {
                    panic!("no sable row {key:?} in docs/accuracy/error-vs-dt.csv")
                });
                report += &format!(
                    "{case:6} {measure:13} dt {dt:<10e} err {v:.6e} (committed {c:.6e})\n"
                );
                // deterministic: the committed error to 1% (the CSV holds 7 digits; the runs
                // gave the same dump three times there and agree with LAMMPS to 1.7e-19)
                assert!(
                    (v - c).abs() <= 0.01 * c,
                    "{case} {measure} at dt {dt}: measured RMS error {v:.6e}, expected the \
                     committed {c:.6e} of docs/accuracy/error-vs-dt.csv to 1%: the integrator \
                     or the contact law changed\n{report}"
                );
            }
        }
    }
    let orders: std::collections::BTreeMap<(&str, &str), f64> =
        err.iter().map(|(k, pts)| (*k, fit_slope(pts))).collect();
    for ((case, measure), o) in &orders {
        report += &format!("{case:6} {measure:13} order {o:.3}\n");
    }
    eprintln!("{report}");

    // the damped errors at the report's dt = 1e-3: measured 2.49e-3 (restitution) and 1.71e-3
    // (contact time), docs/accuracy.md; the bounds are twice those
    for (measure, bound) in [("restitution", 5.0e-3), ("contact_time", 3.5e-3)] {
        let v = err[&("bead", measure)][0];
        assert_eq!(v.0, 1e-3);
        assert!(
            v.1 < bound,
            "damped bead {measure} at dt = 1e-3: measured RMS relative error {:.3e}, expected \
             below {bound:.1e} (twice the 2.49e-3 / 1.71e-3 of docs/accuracy.md)\n{report}",
            v.1
        );
    }
    // orders over dt = 1e-3 ... 3.125e-5, from the committed CSV: damped restitution 1.09,
    // contact time 1.07 (first order: half-step velocity in the damping, jump at first touch);
    // undamped restitution 2.02, contact time 2.00 (velocity Verlet). Ranges: damped 0.7 ... 1.5,
    // undamped 1.8 ... 2.3.
    let (first, second) = ("first order (damping)", "second order (velocity Verlet)");
    for (case, measure, lo, hi, why) in [
        ("bead", "restitution", 0.7, 1.5, first),
        ("bead", "contact_time", 0.7, 1.5, first),
        ("bead0", "restitution", 1.8, 2.3, second),
        ("bead0", "contact_time", 1.8, 2.3, second),
    ] {
        let o = orders[&(case, measure)];
        assert!(
            (lo..=hi).contains(&o),
            "{case} {measure}: measured order {o:.3} over dt 1e-3 ... 3.125e-5, expected \
             {lo} ... {hi}, {why}\n{report}"
        );
    }
    eprintln!("accuracy: {:.2} s", started.elapsed().as_secs_f64());
}
