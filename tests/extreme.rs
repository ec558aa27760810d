//! Stiff and extreme cases (issue 4, point 5): the ranges of the report's annex A (kn 350 to
//! 1e6, gamma_n 0.52 to 100), the report's resonance (A = 3), a short period (T = 3), and time
//! steps at the stability limit and beyond. Each run either finishes with physically consistent
//! results (no energy gained without input, no bead through the floor, no NaN) or stops with a
//! message naming the step, the atom, what happened and the likely cause (issue 17, point 2: an
//! energy gain stops a run only when the time step explains it).

mod common;
use common::*;
use sable::io::dump_read::read_custom;

/// 27 beads on a 3 x 3 x 3 grid above the floor of a periodic 3.3 x 3.3 box, falling from rest.
fn deck(kn: f64, gn: f64, dt: f64, steps: i64, wiggle: Option<(f64, f64)>) -> String {
    let mut d = String::from(
        "units si\natom_style sphere\nboundary p p fm\ncomm_modify vel yes\n\
         region box block 0 3.3 0 3.3 -0.5 30 units box\ncreate_box 1 box\n",
    );
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                let (x, y, z) = (
                    0.55 + 1.1 * i as f64,
                    0.55 + 1.1 * j as f64,
                    1.0 + 1.2 * k as f64 + 0.03 * i as f64,
                );
                d.push_str(&format!("create_atoms 1 single {x} {y} {z} units box\n"));
            }
        }
    }
    let w = wiggle.map_or(String::new(), |(a, t)| format!(" wiggle z {a} {t}"));
    d.push_str(&format!(
        "neighbor 0.2 bin\npair_style gran/hooke/history {kn} NULL {gn} NULL 0.5 0\npair_coeff * *\n\
         timestep {dt}\nfix 1 all nve/sphere\nfix 2 all gravity 1 vector 0 0 -1\n\
         fix floor all wall/gran {kn} NULL {gn} NULL 0.5 0 zplane 0.0 NULL{w}\n\
         dump d all custom 50 d.dump id mass radius x y z vx vy vz omegax omegay omegaz\n\
         dump_modify d sort id format float %.17g\nthermo 1000\nrun {steps}\n"
    ));
    d
}

struct Outcome {
    finished: bool,
    stderr: String,
    /// standard output and error
    screen: String,
    frames: Vec<sable::io::dump_read::Frame>,
}

fn run(name: &str, text: &str) -> Outcome {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("in.deck"), text).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let frames = read_custom(dir.join("d.dump").to_str().unwrap()).unwrap_or_default();
    Outcome {
        finished: o.status.success(),
        stderr: String::from_utf8_lossy(&o.stderr).to_string(),
        screen: String::from_utf8_lossy(&o.stdout).to_string()
            + &String::from_utf8_lossy(&o.stderr),
        frames,
    }
}

/// kinetic (translation + rotation) + gravitational energy of a frame
fn energy(f: &sable::io::dump_read::Frame) -> f64 {
    let c = |n| f.col(n).unwrap();
    let (m, r, z) = (c("mass"), c("radius"), c("z"));
    let v = [c("vx"), c("vy"), c("vz")];
    let w = [c("omegax"), c("omegay"), c("omegaz")];
    f.rows
        .iter()
        .map(|row| {
            let v2: f64 = v.iter().map(|&k| row[k] * row[k]).sum();
            let w2: f64 = w.iter().map(|&k| row[k] * row[k]).sum();
            0.5 * row[m] * v2 + 0.5 * 0.4 * row[m] * row[r] * row[r] * w2 + row[m] * row[z]
        })
        .sum()
}

/// The checks every outcome must pass; returns a one-line summary.
fn consistent(o: &Outcome, input: bool) -> String {
    for f in &o.frames {
        for row in &f.rows {
            assert!(
                row.iter().all(|x| x.is_finite()),
                "non-finite value in a dump at step {}",
                f.step
            );
        }
        let (z, r) = (f.col("z").unwrap(), f.col("radius").unwrap());
        for row in &f.rows {
            assert!(
                row[z] > 0.0 && row[z] > -row[r],
                "a bead below the floor at step {}",
                f.step
            );
        }
    }
    if !o.finished {
        let e = &o.stderr;
        assert!(
            e.contains("at step") && e.contains("atom") && e.contains("likely cause"),
            "unclear stop:\n{e}"
        );
        return format!("stopped: {}", e.lines().last().unwrap_or(""));
    }
    if !input {
        // without input, kinetic + potential energy never exceeds its start (elastic energy >= 0),
        // but for velocity Verlet's error, O((w0 dt)^2) of the energy in contacts: 1% allowed
        // (a gain the time step explains stops the run; one it does not is only a warning)
        let e0 = energy(&o.frames[0]);
        for f in &o.frames {
            let e = energy(f);
            assert!(
                e <= e0 + 0.01 * e0.abs(),
                "energy grew from {e0} to {e} at step {}:\n{}",
                f.step,
                o.screen
            );
        }
        let last = energy(o.frames.last().unwrap());
        return format!("finished, energy {:.4} -> {:.4}", e0, last);
    }
    "finished".into()
}

#[test]
fn annex_a_stiffness_and_damping_ranges() {
    let mut report = Vec::new();
    for kn in [350.0, 5200.0, 1e5, 1e6] {
        for gn in [0.52, 5.2, 100.0] {
            let o = run(
                &format!("extreme-kn{kn}-gn{gn}"),
                &deck(kn, gn, 1e-3, 8000, None),
            );
            report.push(format!(
                "kn {kn:>9} gamma_n {gn:>5}: {}",
                consistent(&o, false)
            ));
        }
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn resonance_amplitude_and_short_period() {
    for (name, a, t) in [("resonance A=3 T=10", 3.0, 10.0), ("period T=3", 1.0, 3.0)] {
        let o = run(
            &format!("extreme-{a}-{t}"),
            &deck(5200.0, 5.2, 1e-3, 30000, Some((a, t))),
        );
        let s = consistent(&o, true);
        eprintln!("{name}: {s}");
        assert!(o.finished, "{name}: {}", o.stderr);
    }
}

#[test]
fn time_step_at_and_beyond_the_stability_limit() {
    // bead-bead: meff = m/2, stability limit 2/sqrt(kn/meff)
    let kn = 5200.0;
    let meff = std::f64::consts::PI / 12.0;
    let limit = 2.0 / (kn / meff).sqrt();
    for f in [0.5, 0.9, 1.0, 1.5, 3.0] {
        let dt = f * limit;
        let steps = (8.0 / dt) as i64;
        let o = run(&format!("extreme-dt{f}"), &deck(kn, 5.2, dt, steps, None));
        let s = consistent(&o, false);
        eprintln!("dt = {f} x limit ({dt:.3e}): {s}");
        if f >= 1.5 {
            assert!(
                !o.finished,
                "dt = {f} x the stability limit should not give a run that finishes"
            );
        }
        if f <= 0.5 {
            assert!(o.finished, "dt = {f} x the limit is stable: {}", o.stderr);
        }
    }
}
