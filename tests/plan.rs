//! What the plan leaves out changes no result (issue 5, point 4): a frictionless deck (xmu = 0
//! for the pair and the wall: no tangential force, no shear history, no pair torques, no wall
//! history) and a deck dumping per-atom stress every 100 steps (stress computed on those steps
//! only) give the same bytes as with `SABLE_PLAN=all`, which computes everything on every step.
//! A deck integrating with `fix nve` (no rotation) leaves out torques, with the same bytes.
//! The plan's notes, which `sable check` prints, say what was left out.

mod common;
use common::*;
use std::process::Command;

fn deck(xmu: f64) -> String {
    format!(
        "units si\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\n\
         read_data pile.data\nneighbor 0.2 bin\n\
         pair_style gran/hooke/history 5200 NULL 5.2 NULL {xmu} 0\npair_coeff * *\n\
         timestep 0.001\nfix 1 all nve/sphere\nfix 2 all gravity 1 vector 0 0 -1\n\
         fix zlower all wall/gran 5200 NULL 5.2 NULL {xmu} 0 zplane 0.0 2000.0 wiggle z 0.3 0.5\n\
         compute s all stress/atom NULL virial\n\
         thermo_style custom step atoms ke\nthermo 100\n\
         thermo_modify norm no format float %.17g\n\
         dump d all custom 100 d.dump id x y z vx vy vz omegax omegay omegaz fx fy fz c_s[1] c_s[3] c_s[6]\n\
         dump_modify d sort id format float %.17g\nrun 300\n"
    )
}

fn run(name: &str, text: &str, all: bool) -> (String, String) {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("in.t"), text).unwrap();
    std::fs::copy(
        reference("make_pile").join("pile.data"),
        dir.join("pile.data"),
    )
    .unwrap();
    let mut c = Command::new(env!("CARGO_BIN_EXE_sable"));
    c.args(["-in", "in.t", "-log", "log.lammps"])
        .current_dir(&dir);
    if all {
        c.env("SABLE_PLAN", "all");
    } else {
        c.env_remove("SABLE_PLAN");
    }
    let out = c.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{name}: {stdout}");
    (std::fs::read_to_string(dir.join("d.dump")).unwrap(), stdout)
}

fn same(a: &str, b: &str, what: &str) {
    assert_same_text(a, b, what, "the plan's run", "SABLE_PLAN=all");
}

#[test]
fn frictionless_deck_leaves_out_history_and_tangential_forces_with_the_same_results() {
    let (plan, out) = run("plan-frictionless", &deck(0.0), false);
    assert!(
        out.contains("no tangential force")
            && out.contains("wall shear history and tangential force left out"),
        "the plan should say what it left out:\n{out}"
    );
    let (all, out_all) = run("plan-frictionless-all", &deck(0.0), true);
    assert!(out_all.contains("SABLE_PLAN=all"), "{out_all}");
    same(&plan, &all, "xmu = 0");
    assert!(
        plan.lines().count() > 4 * 2000,
        "four frames of 2,000 beads"
    );
}

#[test]
fn stress_only_on_dump_steps_gives_the_same_stress() {
    let (plan, _) = run("plan-stress", &deck(0.5), false);
    let (all, _) = run("plan-stress-all", &deck(0.5), true);
    same(&plan, &all, "stress every 100 steps");
}

#[test]
fn fix_nve_leaves_out_torques_with_the_same_results() {
    let text = deck(0.5).replace("fix 1 all nve/sphere", "fix 1 all nve");
    assert!(text.contains("fix 1 all nve\n"));
    let (plan, out) = run("plan-nve", &text, false);
    assert!(out.contains("torques left out"), "{out}");
    let (all, _) = run("plan-nve-all", &text, true);
    same(&plan, &all, "fix nve");
}

#[test]
fn lubricate_at_zero_viscosity_is_left_out_with_the_same_results() {
    // mu = 0: every lubrication term is zero (pair terms and FLD drag), so the plan computes
    // none; the dump (forces and per-atom stress included) must be the same bytes as with the
    // zeros computed and added (SABLE_PLAN=all). (The deck without lubricate agrees only to
    // round-off: lubricate's larger cutoff makes the atom sort's bins larger, as LAMMPS's
    // cutneighmax does, so the atoms and the sums come in another order.)
    let text = deck(0.5).replace(
        "pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0\npair_coeff * *\n",
        "pair_style hybrid/overlay gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 lubricate 0.0 1 1 1.05 1.5\n\
         pair_coeff * * gran/hooke/history\npair_coeff * * lubricate\n",
    );
    assert!(text.contains("lubricate 0.0"));
    let (plan, out) = run("plan-lub0", &text, false);
    assert!(
        out.contains("mu 0, so every lubrication force and torque is zero: not computed"),
        "{out}"
    );
    let (all, out_all) = run("plan-lub0-all", &text, true);
    assert!(!out_all.contains("not computed, no list"), "{out_all}");
    same(&plan, &all, "lubricate mu 0");
}
