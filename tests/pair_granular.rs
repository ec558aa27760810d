//! `pair_style granular` against real LAMMPS 22 Jul 2025 (issue 19, point 2): 48 overlapping
//! beads of two types with random velocities and spins, each sub-model in turn, per-type-pair
//! coefficients with LAMMPS's mixing, 20 steps of `fix nve/sphere` with a neighbor rebuild on
//! every step (so the contact history is carried across rebuilds, capped and rescaled); the
//! forces and torques of every atom on every step agree with LAMMPS's to 1e-10 (relative, or
//! against 1e-3 of the column's largest value where the value is near zero); on 48 beads in
//! chains, where no bead touches more than two, the dumps are LAMMPS's byte for byte. LAMMPS is
//! installed by scripts/install-lammps.sh when missing; without it these tests skip, except
//! under CI=true, where they fail.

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

/// 48 beads on a jittered 4 x 4 x 3 lattice of spacing 0.78, types alternating, diameters
/// 0.8-1.0 (type 1) and 0.6-0.75 (type 2), densities 1-2, velocities up to 5 and spins up to
/// 10 per component: most neighbours overlap, a few by more than the others.
fn beads() -> String {
    let mut r = Lcg(12345);
    let mut atoms = String::new();
    let mut vels = String::new();
    let mut n = 0;
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..3 {
                n += 1;
                let t = 1 + (i + j + k) % 2;
                let d = if t == 1 {
                    0.8 + 0.2 * r.next()
                } else {
                    0.6 + 0.15 * r.next()
                };
                let rho = 1.0 + r.next();
                let x: Vec<f64> = [i, j, k]
                    .iter()
                    .map(|&c| c as f64 * 0.78 + 0.1 * (r.next() - 0.5))
                    .collect();
                atoms.push_str(&format!(
                    "{n} {t} {d:.17e} {rho:.17e} {:.17e} {:.17e} {:.17e}\n",
                    x[0], x[1], x[2]
                ));
                let v: Vec<f64> = (0..3).map(|_| 10.0 * (r.next() - 0.5)).collect();
                let w: Vec<f64> = (0..3).map(|_| 20.0 * (r.next() - 0.5)).collect();
                vels.push_str(&format!(
                    "{n} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}\n",
                    v[0], v[1], v[2], w[0], w[1], w[2]
                ));
            }
        }
    }
    format!(
        "beads for the pair granular checks\n\n{n} atoms\n2 atom types\n\n-2 5 xlo xhi\n-2 5 ylo yhi\n\
         -2 5 zlo zhi\n\nAtoms # sphere\n\n{atoms}\nVelocities\n\n{vels}"
    )
}

/// 48 beads in 12 short chains of 4 along x, the chains 3 apart in y and z (they never meet):
/// types at random, diameters as [`beads`], each bead overlapping the next in its chain by up
/// to 10 % of their radius sum along a direction a little off x, velocities up to 1 and spins
/// up to 10 per component. No bead touches more than two others, so however the force of its
/// contacts is summed (sable's neighbor rows are in the order of its bins, LAMMPS's in the
/// order of its stencil) the sum is the same double: the dumps test the contact law alone, to
/// the bit.
fn chains() -> String {
    let mut r = Lcg(2024);
    let mut atoms = String::new();
    let mut vels = String::new();
    let mut n = 0;
    for c in 0..12 {
        let (y, z) = ((c % 4) as f64 * 3.0 - 1.0, (c / 4) as f64 * 3.0 - 1.0);
        let mut p = [-1.5, y, z];
        let mut rprev = 0.0;
        for b in 0..4 {
            n += 1;
            let t = 1 + (r.next() < 0.5) as usize;
            let d = if t == 1 {
                0.8 + 0.2 * r.next()
            } else {
                0.6 + 0.15 * r.next()
            };
            let rho = 1.0 + r.next();
            if b > 0 {
                let gap = (rprev + 0.5 * d) * (1.0 - 0.1 * r.next());
                let (a, e) = (0.4 * (r.next() - 0.5), 0.4 * (r.next() - 0.5));
                let u = [1.0, a, e];
                let m = (1.0 + a * a + e * e).sqrt();
                for k in 0..3 {
                    p[k] += gap * u[k] / m;
                }
            }
            rprev = 0.5 * d;
            atoms.push_str(&format!(
                "{n} {t} {d:.17e} {rho:.17e} {:.17e} {:.17e} {:.17e}\n",
                p[0], p[1], p[2]
            ));
            let v: Vec<f64> = (0..3).map(|_| 2.0 * (r.next() - 0.5)).collect();
            let w: Vec<f64> = (0..3).map(|_| 20.0 * (r.next() - 0.5)).collect();
            vels.push_str(&format!(
                "{n} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}\n",
                v[0], v[1], v[2], w[0], w[1], w[2]
            ));
        }
    }
    format!(
        "chains for the pair granular checks\n\n{n} atoms\n2 atom types\n\n-3 3 xlo xhi\n-3 10 ylo yhi\n\
         -3 7 zlo zhi\n\nAtoms # sphere\n\n{atoms}\nVelocities\n\n{vels}"
    )
}

/// The deck: the beads, `pair_style granular` with `coeffs`, `steps` steps of nve/sphere, a
/// dump of the forces and torques on every step.
fn deck(coeffs: &str, steps: usize) -> String {
    format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\n\
         read_data data.beads\nneighbor 0.1 bin\nneigh_modify delay 0 every 1 check no\n\
         pair_style granular\n{coeffs}\ntimestep 2e-4\nfix 1 all nve/sphere\n\
         dump d all custom 1 dump.t id fx fy fz tqx tqy tqz\n\
         dump_modify d sort id format float %.17g\nrun {steps}\n"
    )
}

/// Run `deck` with `data` as data.beads through LAMMPS and sable; None without LAMMPS.
fn both(name: &str, deck: &str, data: &str) -> Option<(Run, Run)> {
    both_ok(&format!("granular-{name}"), deck, &[("data.beads", data)])
}

const COLUMNS: [&str; 6] = ["fx", "fy", "fz", "tqx", "tqy", "tqz"];

/// Every force and torque of every atom on every step within `tol` of LAMMPS's: relative to
/// the value, or to 1e-3 of the column's largest magnitude on that step where the value is
/// smaller (a sum of contacts that nearly cancel). Returns the worst error.
fn assert_same_forces(l: &Run, s: &Run, tol: f64, steps: usize) -> f64 {
    let (fl, fs) = (l.frames("dump.t"), s.frames("dump.t"));
    assert_eq!(fl.len(), steps + 1, "LAMMPS frames");
    assert_eq!(fs.len(), fl.len(), "sable frames");
    let mut worst = 0.0f64;
    let mut nonzero = 0;
    for (a, b) in fl.iter().zip(&fs) {
        assert_eq!(a.step, b.step);
        let (ra, rb) = (a.by_id().unwrap(), b.by_id().unwrap());
        assert_eq!(ra.len(), rb.len());
        for c in COLUMNS {
            let (ka, kb) = (a.col(c).unwrap(), b.col(c).unwrap());
            let cmax = ra.values().map(|r| r[ka].abs()).fold(0.0, f64::max);
            for (id, r) in &ra {
                let (x, y) = (r[ka], rb[id][kb]);
                if x != 0.0 {
                    nonzero += 1;
                }
                let e = (x - y).abs() / x.abs().max(1e-3 * cmax).max(1e-300);
                assert!(
                    e <= tol,
                    "step {} atom {id} {c}: LAMMPS {x:e}, sable {y:e} (error {e:.2e} > {tol:e})",
                    a.step
                );
                worst = worst.max(e);
            }
        }
    }
    assert!(nonzero > 100, "the set-up has hardly any contact");
    worst
}

/// Every sub-model combination on the dense beads within 1e-10 of LAMMPS (sable's sums per
/// atom of several contacts go in another order: the two part by round-off, 3e-13 at most over
/// 20 steps), and on the chains to the bit, with newton off and on: the dumps are byte for
/// byte LAMMPS's.
fn check(name: &str, coeffs: &[&str]) {
    let steps = 20;
    let Some((l, s)) = both(name, &deck(&coeffs.join("\n"), steps), &beads()) else {
        return;
    };
    let worst = assert_same_forces(&l, &s, 1e-10, steps);
    eprintln!("{name}: worst relative difference {worst:.2e}");
    // the chains: 200 steps, newton off and on (LAMMPS's owner of a pair then follows its
    // bins, and it negates the rolling and twisting values when the owner changes)
    let steps = 200;
    for newton in ["off", "on"] {
        let name = format!("{name}-chains-{newton}");
        let d = deck(&coeffs.join("\n"), steps).replace("newton off", &format!("newton {newton}"));
        let (l, s) = both(&name, &d, &chains()).unwrap();
        assert_same_forces(&l, &s, 1e-10, steps);
        let a = std::fs::read_to_string(l.dir.join("dump.t")).unwrap();
        let b = std::fs::read_to_string(s.dir.join("dump.t")).unwrap();
        if let Some((k, (x, y))) = a
            .lines()
            .zip(b.lines())
            .enumerate()
            .find(|(_, (x, y))| x != y)
        {
            panic!(
                "{name}: dump line {} differs:\nLAMMPS {x}\nsable  {y}",
                k + 1
            );
        }
        assert_eq!(a, b, "{name}: the dumps differ");
    }
}

#[test]
fn hooke_velocity_linear_nohistory_mixed() {
    check(
        "vel_nohist",
        &[
            "pair_coeff 1 1 hooke 1e4 5 tangential linear_nohistory 0.5 0.1 damping velocity",
            "pair_coeff 2 2 hooke 2e4 3 tangential linear_nohistory 0.3 0.2 damping velocity",
        ],
    );
}

#[test]
fn hooke_mass_velocity_linear_history_limit_damping_mixed() {
    check(
        "mass_vel_hist",
        &[
            "pair_coeff 1 1 hooke 1e4 5 tangential linear_history 8e3 0.5 0.1 damping mass_velocity",
            "pair_coeff 2 2 hooke 2e4 3 tangential linear_history 5e3 0.3 0.2 damping mass_velocity limit_damping",
        ],
    );
}

#[test]
fn hertz_default_viscoelastic_mindlin_mixed() {
    check(
        "hertz_mindlin",
        &[
            "pair_coeff 1 1 hertz 1e5 5 tangential mindlin 1e5 0.5 0.1",
            "pair_coeff 2 2 hertz 2e5 3 tangential mindlin 5e4 0.3 0.2",
        ],
    );
}

#[test]
fn hertz_material_tsuji_mindlin_null_rolling_sds_twisting_marshall_mixed() {
    check(
        "mat_tsuji_roll_marshall",
        &[
            "pair_coeff 1 1 hertz/material 1e6 0.6 0.3 tangential mindlin NULL 0.5 0.1 damping tsuji rolling sds 200 2 0.1 twisting marshall",
            "pair_coeff 2 2 hertz/material 2e6 0.8 0.25 tangential mindlin NULL 0.3 0.2 damping tsuji rolling sds 100 1 0.2 twisting marshall",
        ],
    );
}

#[test]
fn dmt_mindlin_force_rolling_twisting_sds_mixed() {
    check(
        "dmt_force_sds",
        &[
            "pair_coeff 1 1 dmt 1e6 5 0.3 20 tangential mindlin/force 1e5 0.5 0.1 damping velocity rolling sds 200 2 0.1 twisting sds 50 0.5 0.05",
            "pair_coeff 2 2 dmt 2e6 3 0.25 10 tangential mindlin/force 5e4 0.3 0.2 damping velocity rolling sds 100 1 0.2 twisting sds 30 0.2 0.1",
        ],
    );
}

#[test]
fn jkr_mindlin_rescale_rolling_marshall_mixed() {
    check(
        "jkr_rescale",
        &[
            "pair_coeff 1 1 jkr 1e6 5 0.3 200 tangential mindlin_rescale NULL 0.5 0.1 rolling sds 200 2 0.1 twisting marshall",
            "pair_coeff 2 2 jkr 2e6 3 0.25 100 tangential mindlin_rescale NULL 0.3 0.2 rolling sds 100 1 0.2 twisting marshall",
        ],
    );
}

#[test]
fn hertz_material_coeff_restitution_mindlin_rescale_force_mixed() {
    check(
        "cor_rescale_force",
        &[
            "pair_coeff 1 1 hertz/material 1e6 0.6 0.3 tangential mindlin_rescale/force NULL 0.5 0.1 damping coeff_restitution",
            "pair_coeff 2 2 hertz/material 2e6 0.8 0.25 tangential mindlin_rescale/force 1e5 0.3 0.2 damping coeff_restitution",
        ],
    );
}

#[test]
fn hooke_coeff_restitution_and_an_explicit_cross_pair() {
    check(
        "hooke_cor_explicit",
        &[
            "pair_coeff * * hooke 1e4 0.7 tangential linear_history 8e3 0.5 0.1 damping coeff_restitution",
            "pair_coeff 1 2 hooke 3e4 0.5 tangential linear_history 2e3 0.2 0.3 damping mass_velocity twisting sds 50 0.5 0.05 limit_damping",
        ],
    );
}

/// The JKR contact radius is a cube root: glibc's, as LAMMPS's (one ulp from Rust's here and
/// there), seen through the viscoelastic damping and linear_nohistory's tangential force.
#[test]
fn jkr_viscoelastic_linear_nohistory_mixed() {
    check(
        "jkr_nohist",
        &[
            "pair_coeff 1 1 jkr 1e6 5 0.3 200 tangential linear_nohistory 0.5 0.1",
            "pair_coeff 2 2 jkr 2e6 3 0.25 100 tangential linear_nohistory 0.3 0.2",
        ],
    );
}

#[test]
fn dmt_mass_velocity_mindlin_rescale_force_twisting_marshall_mixed() {
    check(
        "dmt_rescale_force_marshall",
        &[
            "pair_coeff 1 1 dmt 1e6 5 0.3 20 tangential mindlin_rescale/force NULL 0.5 0.1 damping mass_velocity twisting marshall",
            "pair_coeff 2 2 dmt 2e6 3 0.25 10 tangential mindlin_rescale/force 5e4 0.3 0.2 damping mass_velocity twisting marshall",
        ],
    );
}

#[test]
fn jkr_velocity_mindlin_force_rolling_twisting_sds_mixed() {
    check(
        "jkr_force_sds",
        &[
            "pair_coeff 1 1 jkr 1e6 5 0.3 200 tangential mindlin/force NULL 0.5 0.1 damping velocity rolling sds 200 2 0.1 twisting sds 50 0.5 0.05",
            "pair_coeff 2 2 jkr 2e6 3 0.25 100 tangential mindlin/force 1e5 0.3 0.2 damping velocity rolling sds 100 1 0.2 twisting sds 30 0.2 0.1",
        ],
    );
}

#[test]
fn hertz_viscoelastic_linear_history_twisting_sds_mixed() {
    check(
        "visco_twsds",
        &[
            "pair_coeff 1 1 hertz 1e5 5 tangential linear_history 8e3 0.5 0.1 damping viscoelastic twisting sds 50 0.5 0.05",
            "pair_coeff 2 2 hertz 2e5 3 tangential linear_history 5e3 0.3 0.2 damping viscoelastic twisting sds 30 0.2 0.1",
        ],
    );
}

/// Two JKR beads pulled apart: the contact holds, attractive, beyond touching up to the
/// pull-off distance, then lets go (LAMMPS `GranSubModNormalJKR::touch`); every force and
/// torque is LAMMPS's to the bit.
#[test]
fn jkr_contact_holds_to_the_pulloff_distance() {
    let data = "two beads\n\n2 atoms\n1 atom types\n\n-2 3 xlo xhi\n-2 2 ylo yhi\n-2 2 zlo zhi\n\n\
                Atoms # sphere\n\n1 1 1.0 1.0 0.0 0.0 0.0\n2 1 1.0 1.0 0.999 0.0 0.0\n\n\
                Velocities\n\n1 -0.5 0 0 0 0 1\n2 0.5 0.01 0 0 0 -1\n";
    let steps = 60;
    let d = deck(
        "pair_coeff * * jkr 1e6 5 0.3 20 tangential mindlin NULL 0.5 0.1",
        steps,
    )
    .replace("id fx", "id x fx");
    let Some((l, s)) = both("jkr_pulloff", &d, data) else {
        return;
    };
    // (two beads: the same doubles)
    let (fl, fs) = (l.frames("dump.t"), s.frames("dump.t"));
    let mut attractive_apart = 0;
    for (a, b) in fl.iter().zip(&fs) {
        let (ra, rb) = (a.by_id().unwrap(), b.by_id().unwrap());
        let k = a.col("fx").unwrap();
        for c in COLUMNS {
            let (ka, kb) = (a.col(c).unwrap(), b.col(c).unwrap());
            for id in [1, 2] {
                let (x, y) = (ra[&id][ka], rb[&id][kb]);
                assert!(
                    x.to_bits() == y.to_bits(),
                    "step {} atom {id} {c}: LAMMPS {x:e}, sable {y:e}",
                    a.step
                );
            }
        }
        // apart (centres beyond the radius sum 1.0) and pulled together (fx of bead 1 > 0)
        let x = a.col("x").unwrap();
        if ra[&2][x] - ra[&1][x] > 1.0 && ra[&1][k] > 0.0 {
            attractive_apart += 1;
        }
    }
    assert!(
        attractive_apart > 3,
        "the JKR contact should hold beyond touching for a few steps ({attractive_apart})"
    );
    // and it lets go: the last steps have no force
    let last = fl.last().unwrap().by_id().unwrap()[&1][fl[0].col("fx").unwrap()];
    assert_eq!(
        last, 0.0,
        "the JKR contact should break beyond the pull-off distance"
    );
}

/// The contact history of pair granular (here 11 values: mindlin_rescale's 4, rolling's 3,
/// twisting's 3 and the JKR touch flag) is written to restart files: a run resumed from the
/// file written at step 10 of a 20-step run ends with the same forces, to the bit.
#[test]
fn a_resumed_run_continues_the_contact_history_exactly() {
    let dir = fresh_dir("granular-restart");
    std::fs::write(dir.join("data.beads"), beads()).unwrap();
    let coeffs = "pair_coeff 1 1 jkr 1e6 5 0.3 200 tangential mindlin_rescale NULL 0.5 0.1 rolling sds 200 2 0.1 twisting marshall\n\
                  pair_coeff 2 2 jkr 2e6 3 0.25 100 tangential mindlin_rescale NULL 0.3 0.2 rolling sds 100 1 0.2 twisting marshall";
    let dump =
        "write_dump all custom DUMP id fx fy fz tqx tqy tqz modify sort id format float %.17g\n";
    let whole = deck(coeffs, 20)
        .replace(
            "dump d all custom 1 dump.t id fx fy fz tqx tqy tqz\n",
            "restart 10 r.*\n",
        )
        .replace("dump_modify d sort id format float %.17g\n", "")
        + &dump.replace("DUMP", "whole.dump");
    let resumed = "read_restart r.10\nneighbor 0.1 bin\nneigh_modify delay 0 every 1 check no\n\
                   pair_style granular\nfix 1 all nve/sphere\nrun 10\n"
        .to_string()
        + &dump.replace("DUMP", "resumed.dump");
    for (f, text) in [("whole.in", &whole), ("resumed.in", &resumed)] {
        std::fs::write(dir.join(f), text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_sable"))
            .args(["-in", f, "-log", "none"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(
            o.status.success(),
            "{f}: {out}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        if f == "resumed.in" {
            assert!(out.contains("restoring pair style granular"), "{out}");
        }
    }
    let a = std::fs::read_to_string(dir.join("whole.dump")).unwrap();
    let b = std::fs::read_to_string(dir.join("resumed.dump")).unwrap();
    assert_eq!(a, b, "the resumed run's forces differ from the whole run's");
}

/// Run `deck` with `data` as data.beads through LAMMPS alone; None without LAMMPS.
fn lammps_only(name: &str, deck: &str, data: &str) -> Option<Run> {
    let lmp = lammps()?;
    let dir = fresh_dir(&format!("granular-{name}"));
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    std::fs::write(dir.join("data.beads"), data).unwrap();
    let o = Command::new(&lmp)
        .args(["-in", "in.deck", "-log", "log.lammps"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let r = Run {
        dir,
        stdout: String::from_utf8_lossy(&o.stdout).to_string(),
        stderr: String::from_utf8_lossy(&o.stderr).to_string(),
        ok: o.status.success(),
    };
    assert!(r.ok, "LAMMPS failed on {name}:\n{}\n{}", r.stdout, r.stderr);
    Some(r)
}

/// `sable translate --granular` writes gran/hooke, gran/hooke/history and gran/hertz/history
/// as pair granular with the equivalent sub-models (pair_granular.rst): in LAMMPS, the
/// translated deck's forces at the setup (`run 0`: no history yet) are the original's to 1e-12
/// (round-off of the other order of operations); its torques are not, by the lever arm
/// (granular: R - overlap/2, gran/*: R), which the test measures: the ratio of the two stays
/// within the largest overlap over R of the set-up.
#[test]
fn translate_granular_gives_the_gran_styles_forces_in_lammps() {
    let cases = [
        (
            "gran/hooke 1e4 NULL 5 NULL 0.1 1",
            "hooke 10000 5 tangential linear_nohistory 0.5 0.1 damping mass_velocity",
        ),
        (
            "gran/hooke/history 1e4 NULL 5 2 0.1 1 limit_damping",
            "hooke 10000 5 tangential linear_history 2857.1428571428573 0.4 0.1 damping mass_velocity limit_damping",
        ),
        (
            "gran/hertz/history 1e5 4e4 5 NULL 0.1 1",
            "hertz 100000 5 tangential mindlin 40000 0.5 0.1 damping viscoelastic",
        ),
    ];
    for (k, (style, words)) in cases.iter().enumerate() {
        let original = deck("pair_coeff * *", 0)
            .replace("pair_style granular", &format!("pair_style {style}"));
        let t = sable::tools::translate::translate_text_with("in.deck", &original, true).unwrap();
        assert!(
            t.text.contains("pair_style granular\n")
                && t.text.contains(&format!("pair_coeff * * {words}\n")),
            "{style}: {}",
            t.text
        );
        let Some(a) = lammps_only(&format!("tr{k}-gran"), &original, &beads()) else {
            return;
        };
        let b = lammps_only(&format!("tr{k}-granular"), &t.text, &beads()).unwrap();
        let (fa, fb) = (a.frames("dump.t"), b.frames("dump.t"));
        let (ra, rb) = (fa[0].by_id().unwrap(), fb[0].by_id().unwrap());
        let mut worst_f = 0.0f64;
        for c in ["fx", "fy", "fz"] {
            let (ka, kb) = (fa[0].col(c).unwrap(), fb[0].col(c).unwrap());
            let cmax = ra.values().map(|r| r[ka].abs()).fold(0.0, f64::max);
            assert!(cmax > 1.0, "{style}: no contact force");
            for (id, r) in &ra {
                let e = (r[ka] - rb[id][kb]).abs() / r[ka].abs().max(1e-3 * cmax);
                worst_f = worst_f.max(e);
            }
        }
        assert!(worst_f < 1e-12, "{style}: forces differ by {worst_f:e}");
        let mut worst_t = 0.0f64;
        for c in ["tqx", "tqy", "tqz"] {
            let (ka, kb) = (fa[0].col(c).unwrap(), fb[0].col(c).unwrap());
            let cmax = ra.values().map(|r| r[ka].abs()).fold(0.0, f64::max);
            for (id, r) in &ra {
                worst_t = worst_t.max((r[ka] - rb[id][kb]).abs() / cmax);
            }
        }
        // overlaps up to ~0.15 of beads of radius >= 0.3: the lever arm differs by <= 25 %
        assert!(
            worst_t < 0.25,
            "{style}: torques differ by {worst_t:e} of their scale"
        );
        eprintln!("{style}: forces {worst_f:.1e}, torques {worst_t:.1e} (lever arm)");
    }
}
