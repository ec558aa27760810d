//! `pair lubricate` where LAMMPS cannot go (issue 7, points 3 and 6), against analytic results:
//! the fluid's frame, the fluid volume of a container cut by granular walls, and the stability
//! limit `sable check` states. (Against LAMMPS itself: tests/live_lammps.rs.)

mod common;
use common::*;
use std::f64::consts::PI;

/// Write `deck` into a fresh folder and run it.
fn run(name: &str, deck: &str, args: &[&str]) -> Run {
    let dir = fresh_dir(&format!("lubricate-{name}-deck"));
    let path = dir.join("in.deck");
    std::fs::write(&path, deck).unwrap();
    run_sable(name, &path, &[], args)
}

/// The last frame of a dump, one row per atom: (column values by name).
fn last(r: &Run, f: &str, col: &str) -> Vec<f64> {
    let frames = r.frames(f);
    let fr = frames.last().unwrap();
    let k = fr.col(col).unwrap();
    fr.rows.iter().map(|row| row[k]).collect()
}

const HEAD: &str = "units lj\natom_style sphere\nboundary f f f\ncomm_modify vel yes\n\
    region box block 0 10 0 10 -40 10 units box\ncreate_box 1 box\nneighbor 0.3 bin\n";

#[test]
fn fluid_moving_with_a_wall_carries_the_beads() {
    // one bead far from a floor that slides at 0.5 along x (`shear x 0.5`): in a fluid moving
    // with that wall (sable's `fluid ID`) the drag -R0 (v - u) brings it to u = 0.5; in LAMMPS's
    // fluid at rest (`fluid lab`) it stays at rest. Velocity Verlet relaxes the half-step
    // velocity by (1 - R0 dt / m) per step: after 4000 steps (40 relaxation times) it is u to
    // 1e-12. The granular wall is there too, which LAMMPS refuses with pair lubricate
    for (frame, expect) in [("floor", 0.5), ("lab", 0.0)] {
        let deck = format!(
            "{HEAD}create_atoms 1 single 5 5 0 units box\n\
             pair_style lubricate 1.0 1 1 1.01 1.5 fluid {frame}\npair_coeff * *\n\
             timestep 0.001\nfix int all nve/sphere\n\
             fix floor all wall/gran hooke/history 2000 NULL 50 NULL 0.5 1 zplane -30 NULL shear x 0.5\n\
             dump d all custom 4000 d.dump id vx vy vz\ndump_modify d format float %.17g\nrun 4000\n"
        );
        let r = run(&format!("frame-{frame}"), &deck, &[]);
        assert!(r.ok, "{}\n{}", r.stdout, r.stderr);
        let vx = last(&r, "d.dump", "vx")[0];
        assert!((vx - expect).abs() < 1e-12, "fluid {frame}: vx = {vx}");
        if frame == "floor" {
            assert!(
                r.stdout.contains("moving with the wall of fix floor"),
                "the plan states the fluid's frame:\n{}",
                r.stdout
            );
        }
    }
}

#[test]
fn volume_fraction_uses_the_box_between_granular_walls() {
    // 20 beads poured under gravity into a fluid between two wall/gran planes at z = -30 and
    // z = 8 (the box is -40..10): they settle at m g / R0 with R0 = 6 pi mu a (1 + 2.725 phi -
    // 6.583 phi^2) and phi the beads' volume over the volume between the walls (10 x 10 x 38),
    // to 1e-9 (LAMMPS cuts its box by FixWall planes only, and refuses granular walls here)
    let deck = format!(
        "{HEAD}pair_style lubricate 1.0 1 1 1.01 1.5\npair_coeff * *\ntimestep 0.001\n\
         fix grav all gravity 1.0 vector 0 0 -1\nfix int all nve/sphere\n\
         fix walls all wall/gran hooke/history 2000 NULL 50 NULL 0.5 1 zplane -30 8\n\
         region ins block 1 9 1 9 0 7 units box\n\
         fix ins all pour 20 1 4767548 vol 0.05 50 diam one 1.0 dens 1.0 1.0 region ins\n\
         dump d all custom 2000 d.dump id vz\ndump_modify d format float %.17g\nrun 2000\n"
    );
    let r = run("walls-volume", &deck, &[]);
    assert!(r.ok, "{}\n{}", r.stdout, r.stderr);
    let m = PI / 6.0;
    let phi = 20.0 * m / (10.0 * 10.0 * 38.0);
    let r0 = 6.0 * PI * 0.5 * (1.0 + 2.725 * phi - 6.583 * phi * phi);
    let vt = -m / r0;
    let vz = last(&r, "d.dump", "vz");
    assert_eq!(vz.len(), 20);
    for v in vz {
        assert!(((v - vt) / vt).abs() < 1e-9, "vz {v} against {vt}");
    }
}

/// Two beads closer than the inner cutoff (r = 1.004 < 1.01) approaching each other: the
/// squeeze resistance is then constant, a_sq = 6 pi mu a / (4 xi), xi = (1.01 - 1) / a, and so
/// is the isotropic drag R0: the relative velocity decays by (1 - (R0 + 2 a_sq) dt / m) per
/// step, which is stable below dt = 2 m / (R0 + 2 a_sq), the limit `sable check` gives "for one
/// pair".
fn pair_deck(dt: f64) -> String {
    format!(
        "{HEAD}create_atoms 1 single 5 5 0 units box\ncreate_atoms 1 single 6.004 5 0 units box\n\
         set atom 1 vx 1e-6\nset atom 2 vx -1e-6\n\
         pair_style lubricate 3.0 0 1 1.01 1.5\npair_coeff * *\ntimestep {dt}\n\
         fix int all nve/sphere\n\
         dump d all custom 200 d.dump id vx\ndump_modify d format float %.17g\nrun 200\n"
    )
}

#[test]
fn stability_limit_of_a_lubricated_pair_is_where_sable_check_puts_it() {
    let (mu, a, m) = (3.0, 0.5, PI / 6.0);
    let xi = (1.01 - 1.0) / a;
    let a_sq = 6.0 * PI * mu * a / (4.0 * xi);
    let phi = 2.0 * m / (10.0 * 10.0 * 50.0);
    let r0 = 6.0 * PI * mu * a * (1.0 + 2.16 * phi);
    let limit = 2.0 * m / (r0 + 2.0 * a_sq);
    // what sable check says
    let dir = fresh_dir("lubricate-check");
    std::fs::write(dir.join("in.deck"), pair_deck(1e-4)).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["check", "in.deck"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let line = text
        .lines()
        .find(|l| l.contains("largest stable dt"))
        .unwrap_or_else(|| panic!("no stability line:\n{text}"));
    let said: f64 = line
        .split(", ")
        .find(|p| p.ends_with("for one pair"))
        .and_then(|p| p.split_whitespace().next())
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(
        ((said - limit) / limit).abs() < 1e-3,
        "{said} against {limit}"
    );
    // and what the dynamics does on each side of it: 200 steps at 0.95 and 1.05 of the limit
    // (factors |1 - 1.9| = 0.9 and |1 - 2.1| = 1.1 per step)
    let below = run("pair-below", &pair_deck(0.95 * limit), &[]);
    assert!(below.ok, "{}\n{}", below.stdout, below.stderr);
    let v = last(&below, "d.dump", "vx");
    assert!(
        v[0].abs() < 1e-6 * 0.9f64.powi(150),
        "below the limit: vx {}",
        v[0]
    );
    let above = run("pair-above", &pair_deck(1.05 * limit), &[]);
    let grown = if above.ok {
        last(&above, "d.dump", "vx")[0].abs()
    } else {
        f64::INFINITY
    };
    assert!(
        grown > 1e-6 * 1.1f64.powi(150),
        "above the limit: vx {grown}"
    );
}

#[test]
fn volume_fraction_uses_the_cylinder_of_the_walls() {
    // the same settling inside granular cylinders of radius 4 on the z axis, closed by
    // wall/gran planes at z = -30 and 8: the fluid's volume is pi 4^2 x 38; once with
    // `wall/gran ... zcylinder 4`, once with `wall/gran/region` on a cylinder region (whose caps
    // at -35 and 9 lie beyond the planes). The beads settle at m g / R0 with that volume
    // fraction, to 1e-9
    let m = PI / 6.0;
    let phi = 20.0 * m / (PI * 16.0 * 38.0);
    let r0 = 6.0 * PI * 0.5 * (1.0 + 2.725 * phi - 6.583 * phi * phi);
    let vt = -m / r0;
    for (name, wall) in [
        (
            "zcylinder",
            "fix side all wall/gran hooke/history 2000 NULL 50 NULL 0.5 1 zcylinder 4.0\n",
        ),
        (
            "region",
            "region cyl cylinder z 0 0 4.0 -35 9 units box\n\
             fix side all wall/gran/region hooke/history 2000 NULL 50 NULL 0.5 1 region cyl\n",
        ),
    ] {
        let deck = format!(
            "units lj\natom_style sphere\nboundary f f f\ncomm_modify vel yes\n\
             region box block -5 5 -5 5 -40 10 units box\ncreate_box 1 box\nneighbor 0.3 bin\n\
             pair_style lubricate 1.0 1 1 1.01 1.5\npair_coeff * *\ntimestep 0.001\n\
             fix grav all gravity 1.0 vector 0 0 -1\nfix int all nve/sphere\n\
             fix walls all wall/gran hooke/history 2000 NULL 50 NULL 0.5 1 zplane -30 8\n{wall}\
             region ins cylinder z 0 0 3 0 7 units box\n\
             fix ins all pour 20 1 4767548 vol 0.1 50 diam one 1.0 dens 1.0 1.0 region ins\n\
             dump d all custom 2000 d.dump id vz\ndump_modify d format float %.17g\nrun 2000\n"
        );
        let r = run(&format!("cylinder-{name}"), &deck, &[]);
        assert!(r.ok, "{name}: {}\n{}", r.stdout, r.stderr);
        assert!(r.stdout.contains("a cylinder of radius 4"), "{}", r.stdout);
        let vz = last(&r, "d.dump", "vz");
        assert_eq!(vz.len(), 20, "{name}");
        for v in vz {
            assert!(((v - vt) / vt).abs() < 1e-9, "{name}: vz {v} against {vt}");
        }
    }
}
