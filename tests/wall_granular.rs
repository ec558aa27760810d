//! `fix wall/gran granular` and `fix wall/gran/region granular` with the sub-models whose wall
//! history is more than 3 values per atom (the JKR touch flag, mindlin_rescale's contact
//! radius, rolling, twisting), against real LAMMPS 22 Jul 2025: 36 beads that never meet each
//! other (a pair style that never acts), dropped with spins and sideways velocities on a plane or into a
//! cylinder region (floor and side: two contacts at once), some thrown off the wall so that
//! the cohesive contacts break; 400 steps of nve/sphere, x v omega f torque dumped on every
//! step, byte for byte LAMMPS's dumps (each bead meets its walls alone: the same doubles). A
//! run resumed from a restart file carries the wall history on. LAMMPS is installed by
//! scripts/install-lammps.sh when missing; without it these tests skip, except under CI=true,
//! where they fail.

mod common;
use common::*;
use std::process::Command;

/// A reproducible generator (Knuth's MMIX LCG), for the bead set-up.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 36 beads of diameter 0.8-1.0, density 1-2, 2 apart: on a 6 x 6 grid over a z plane at 0
/// (`cyl` false), or over the floor of a cylinder of radius 6 around z (`cyl` true: the
/// outer beads of the grid pushed against its side). Heights from overlapping the floor by up
/// to 4 % of the radius to 4 % above it; velocities: sideways up to 1, down up to 1, and
/// every fourth bead thrown up at 1.5-3.5; spins up to 10 per component.
fn beads(cyl: bool) -> String {
    let mut r = Lcg(if cyl { 77 } else { 4242 });
    let mut atoms = String::new();
    let mut vels = String::new();
    let mut n = 0;
    for i in 0..6 {
        for j in 0..6 {
            n += 1;
            let d = 0.8 + 0.2 * r.next();
            let rad = 0.5 * d;
            let rho = 1.0 + r.next();
            let mut x = [
                (i as f64 - 2.5) * 2.0 + 0.2 * (r.next() - 0.5),
                (j as f64 - 2.5) * 2.0 + 0.2 * (r.next() - 0.5),
                rad * (0.96 + 0.08 * r.next()),
            ];
            if cyl {
                // the outer ring against the side (radius 6): overlapping it by up to 4 %
                let rho_xy = (x[0] * x[0] + x[1] * x[1]).sqrt();
                if rho_xy > 5.0 {
                    let to = 6.0 - rad * (0.96 + 0.08 * r.next());
                    x[0] *= to / rho_xy;
                    x[1] *= to / rho_xy;
                }
            }
            let mut v: Vec<f64> = (0..3).map(|_| 2.0 * (r.next() - 0.5)).collect();
            v[2] = if n % 4 == 0 {
                1.5 + 2.0 * r.next()
            } else {
                -r.next()
            };
            let w: Vec<f64> = (0..3).map(|_| 20.0 * (r.next() - 0.5)).collect();
            atoms.push_str(&format!(
                "{n} 1 {d:.17e} {rho:.17e} {:.17e} {:.17e} {:.17e}\n",
                x[0], x[1], x[2]
            ));
            vels.push_str(&format!(
                "{n} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}\n",
                v[0], v[1], v[2], w[0], w[1], w[2]
            ));
        }
    }
    format!(
        "beads for the granular wall checks\n\n{n} atoms\n1 atom types\n\n-7 7 xlo xhi\n-7 7 ylo yhi\n\
         -1 12 zlo zhi\n\nAtoms # sphere\n\n{atoms}\nVelocities\n\n{vels}"
    )
}

/// The deck: the beads, a pair style that never acts (they stay 2 apart), gravity, the wall `wall` (a fix line), `steps` steps of
/// nve/sphere, x v omega f torque dumped on every step.
fn deck(wall: &str, steps: usize) -> String {
    format!(
        "units si\natom_style sphere\nboundary f f f\ncomm_modify vel yes\n\
         read_data data.beads\nregion cyl cylinder z 0 0 6 0 11 side in units box\n\
         pair_style granular\npair_coeff * * hooke 1e3 1 tangential linear_nohistory 0 0\ntimestep 2e-4\nfix 1 all nve/sphere\nfix g all gravity 9.81 vector 0 0 -1\n\
         {wall}\n\
         dump d all custom 1 dump.t id radius mass x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n\
         dump_modify d sort id format float %.17g\nrun {steps}\n"
    )
}

/// Run `deck` with `data` as data.beads through LAMMPS and sable; None without LAMMPS.
fn both(name: &str, deck: &str, data: &str) -> Option<(Run, Run)> {
    both_ok(
        &format!("wall-granular-{name}"),
        deck,
        &[("data.beads", data)],
    )
}

/// What the run did: (steps with a wall force on some bead, contacts that broke, beads with
/// a torque from the wall at some step).
fn activity(r: &Run) -> (usize, usize, usize) {
    let frames = r.frames("dump.t");
    let (mut forced, mut broke) = (0, 0);
    let mut torqued = std::collections::BTreeSet::new();
    let mut touching = std::collections::BTreeMap::new();
    for f in &frames {
        let rows = f.by_id().unwrap();
        let (fx, tq) = (f.col("fx").unwrap(), f.col("tqx").unwrap());
        let mut any = false;
        for (id, row) in &rows {
            let on = row[fx] != 0.0 || row[fx + 1] != 0.0;
            any |= on;
            if row[tq] != 0.0 {
                torqued.insert(*id);
            }
            if touching.insert(*id, on) == Some(true) && !on {
                broke += 1;
            }
        }
        forced += any as usize;
    }
    (forced, broke, torqued.len())
}

/// The dumps of LAMMPS and sable, line by line.
fn assert_same_dumps(name: &str, l: &Run, s: &Run, file: &str) {
    let a = std::fs::read_to_string(l.dir.join(file)).unwrap();
    let b = std::fs::read_to_string(s.dir.join(file)).unwrap();
    if let Some((k, (x, y))) = a
        .lines()
        .zip(b.lines())
        .enumerate()
        .find(|(_, (x, y))| x != y)
    {
        panic!(
            "{name}: {file} line {} differs:\nLAMMPS {x}\nsable  {y}",
            k + 1
        );
    }
    assert_eq!(a, b, "{name}: the dumps differ");
}

/// Steps at which a bead above the plane at 0 (z > its radius) is pulled down harder than
/// gravity: a JKR contact held beyond touching.
fn held_beyond_touching(r: &Run) -> usize {
    let mut n = 0;
    for f in r.frames("dump.t") {
        let (z, fz, rad, m) = (
            f.col("z").unwrap(),
            f.col("fz").unwrap(),
            f.col("radius").unwrap(),
            f.col("mass").unwrap(),
        );
        for row in f.by_id().unwrap().values() {
            if row[z] > row[rad] && row[fz] < -9.81 * row[m] * (1.0 + 1e-9) {
                n += 1;
            }
        }
    }
    n
}

fn check(name: &str, cyl: bool, wall: &str) -> Option<Run> {
    let steps = 400;
    let (l, s) = both(name, &deck(wall, steps), &beads(cyl))?;
    let (forced, broke, torqued) = activity(&l);
    eprintln!(
        "{name}: {forced} steps with wall forces, {broke} contacts broke, {torqued} beads torqued"
    );
    assert!(forced > steps / 2, "{name}: hardly any wall contact");
    assert!(broke >= 5, "{name}: too few contacts broke ({broke})");
    assert!(torqued >= 20, "{name}: too few beads torqued ({torqued})");
    assert_same_dumps(name, &l, &s, "dump.t");
    Some(l)
}

const JKR: &str = "granular jkr 1e6 5 0.3 2 tangential mindlin_rescale NULL 0.5 0.1 rolling sds 200 2 0.1 twisting marshall";
const DMT: &str = "granular dmt 1e6 5 0.3 2 tangential mindlin_rescale/force NULL 0.5 0.1 damping mass_velocity rolling sds 100 1 0.2 twisting sds 50 0.5 0.05";
const DMT_FORCE: &str = "granular dmt 2e6 3 0.25 1 tangential mindlin/force 1e5 0.3 0.2 damping velocity twisting sds 30 0.2 0.1";

#[test]
fn plane_jkr_mindlin_rescale_rolling_sds_twisting_marshall() {
    let Some(l) = check(
        "plane_jkr",
        false,
        &format!("fix w all wall/gran {JKR} zplane 0 NULL"),
    ) else {
        return;
    };
    let held = held_beyond_touching(&l);
    eprintln!("plane_jkr: {held} bead-steps held beyond touching");
    assert!(
        held >= 3,
        "the JKR wall contact should hold beyond touching ({held})"
    );
}

#[test]
fn plane_dmt_mindlin_rescale_force_rolling_twisting_sds() {
    check(
        "plane_dmt",
        false,
        &format!("fix w all wall/gran {DMT} zplane 0 NULL"),
    );
}

#[test]
fn region_cylinder_jkr_mindlin_rescale_rolling_sds_twisting_marshall() {
    check(
        "region_jkr",
        true,
        &format!("fix w all wall/gran/region {JKR} region cyl"),
    );
}

#[test]
fn region_cylinder_dmt_mindlin_force_twisting_sds() {
    check(
        "region_dmt",
        true,
        &format!("fix w all wall/gran/region {DMT_FORCE} region cyl"),
    );
}

#[test]
fn zcylinder_dmt_mindlin_rescale_force_rolling_twisting_sds() {
    check(
        "zcyl_dmt",
        true,
        &format!("fix w all wall/gran {DMT} zcylinder 6\nfix f all wall/gran {DMT} zplane 0 NULL"),
    );
}

/// The wall history (JKR touch flag, mindlin_rescale's 4 values, rolling's 3, twisting's 3:
/// 11 per atom on the plane, 1 + 2 + 2 x 11 per atom on the cylinder region) is written to the
/// restart file: a run resumed from the file of step 150 of a 300-step run ends where
/// LAMMPS's resumed from its own file does, to the bit (not exactly where the whole run does:
/// the setup force call after read_restart recomputes a capped tangential force from the
/// capped history, LAMMPS's as sable's), and one whose wall (another ID) starts without the
/// history does not.
#[test]
fn a_resumed_run_continues_the_wall_history_as_lammps() {
    let Some(lmp) = lammps() else {
        return;
    };
    for (name, cyl, wall) in [
        ("plane", false, format!("wall/gran {JKR} zplane 0 NULL")),
        ("region", true, format!("wall/gran/region {JKR} region cyl")),
    ] {
        let dump = "write_dump all custom DUMP id x y z vx vy vz omegax omegay omegaz fx fy fz \
                    tqx tqy tqz modify sort id format float %.17g\n";
        let whole = deck(&format!("fix w all {wall}"), 300)
            .replace(
                "dump d all custom 1 dump.t id radius mass x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n",
                "restart 150 r.*\n",
            )
            .replace("dump_modify d sort id format float %.17g\n", "")
            + &dump.replace("DUMP", "whole.dump");
        let resumed = |id: &str, out: &str| {
            format!(
                "read_restart r.150\nregion cyl cylinder z 0 0 6 0 11 side in units box\n\
                 pair_style granular\npair_coeff * * hooke 1e3 1 tangential linear_nohistory 0 0\n\
                 fix 1 all nve/sphere\nfix g all gravity 9.81 vector 0 0 -1\nfix {id} all {wall}\nrun 150\n"
            ) + &dump.replace("DUMP", out)
        };
        let mut dirs = Vec::new();
        for who in ["lammps", "sable"] {
            let dir = fresh_dir(&format!("wall-granular-restart-{name}-{who}"));
            std::fs::write(dir.join("data.beads"), beads(cyl)).unwrap();
            for (f, text) in [
                ("whole.in", whole.clone()),
                ("resumed.in", resumed("w", "resumed.dump")),
                ("fresh.in", resumed("w2", "fresh.dump")),
            ] {
                std::fs::write(dir.join(f), &text).unwrap();
                let mut c = if who == "lammps" {
                    Command::new(&lmp)
                } else {
                    Command::new(env!("CARGO_BIN_EXE_sable"))
                };
                let o = c
                    .args(["-in", f, "-log", "none"])
                    .current_dir(&dir)
                    .output()
                    .unwrap();
                let out = String::from_utf8_lossy(&o.stdout).to_string();
                assert!(
                    o.status.success(),
                    "{who} {name} {f}: {out}{}",
                    String::from_utf8_lossy(&o.stderr)
                );
                if f == "resumed.in" {
                    assert!(
                        out.contains("Resetting peratom fix info"),
                        "{who} {name}: {out}"
                    );
                }
            }
            dirs.push(dir);
        }
        let read = |d: &std::path::Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
        for f in ["whole.dump", "resumed.dump", "fresh.dump"] {
            assert_eq!(
                read(&dirs[0], f),
                read(&dirs[1], f),
                "{name}: sable's {f} differs from LAMMPS's"
            );
        }
        assert_ne!(
            read(&dirs[1], "resumed.dump"),
            read(&dirs[1], "fresh.dump"),
            "{name}: a wall without its history should not end the same"
        );
    }
}
