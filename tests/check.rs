//! `sable check`: reads a deck, runs nothing, writes nothing; prints the plan and the report's
//! time scales (table 4.1), restitution and overlaps (annex A), with warnings; `sable -in` prints
//! the same warnings before running.

mod common;
use common::*;
use std::process::Command;

fn check(deck: &std::path::Path, dir: &std::path::Path) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .arg("check")
        .arg(deck)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

#[test]
fn check_of_the_report_pour_deck() {
    let dir = fresh_dir("check-report");
    let (ok, out, err) = check(&root().join("reference/decks/report/in.pour"), &dir);
    assert!(ok, "{out}\n{err}");
    // nothing written: no log, no folder for the restart file
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    // the contact of the report: bead-wall e = exp(-gamma_n pi / (2 w_d)) with meff = m = pi/6
    let m = std::f64::consts::PI / 6.0;
    let wd = (5200.0 / m - 5.2f64 * 5.2 / 4.0).sqrt();
    let e = (-5.2 / 2.0 * std::f64::consts::PI / wd).exp();
    let tc = std::f64::consts::PI / wd;
    assert!(
        out.contains(&format!(
            "restitution e = {}",
            sable::input::expr::c_format("%.4g", e).unwrap()
        )),
        "{out}"
    );
    assert!(
        out.contains(&format!(
            "contact time {}",
            sable::input::expr::c_format("%.4g", tc).unwrap()
        )),
        "{out}"
    );
    for w in [
        "time scales (report table 4.1",
        "fall time sqrt(d/g)",
        "plan: pair: normal force, tangential spring with shear history",
        "impact of a poured bead",
    ] {
        assert!(out.contains(w), "no '{w}' in\n{out}");
    }
    // the report's damping time is only 4.5 contact times: a warning, as the report's rule says
    assert!(
        out.contains("WARNING: damping time m/gamma_n (report)"),
        "{out}"
    );
    assert!(out.contains("valid; 2 warning(s)"), "{out}");
}

#[test]
fn check_warns_on_soft_over_damped_and_unstable_contacts_and_run_says_the_same() {
    let dir = fresh_dir("check-stiff");
    let deck = "units si\natom_style sphere\nboundary p p fm\nregion reg block -3 3 -3 3 -0.5 200 units box\n\
                create_box 1 reg\npair_style gran/hooke/history 300 NULL 80 NULL 0.5 0\npair_coeff * *\n\
                fix 1 all nve/sphere\nfix 2 all gravity 1 vector 0 0 -1\n\
                fix 3 all wall/gran 300 NULL 80 NULL 0.5 0 zplane 0 NULL\n\
                region slab block -3 3 -3 3 150 199 units box\n\
                fix p all pour 100 1 1234 diam one 1 vol 0.3 50 dens 1 1 region slab\ntimestep 0.08\nrun 10\n";
    std::fs::write(dir.join("in.stiff"), deck).unwrap();
    let (ok, out, _) = check(&dir.join("in.stiff"), &dir);
    assert!(ok);
    for w in [
        "over-damped contact",
        "beyond the stability limit",
        "gamma_n * dt",
        "it may go through the floor",
    ] {
        assert!(out.contains(w), "no '{w}' in\n{out}");
    }
    // `sable -in` prints the same warnings before it runs (the run itself then blows up or not)
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.stiff", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let run_out = String::from_utf8_lossy(&o.stdout);
    let warnings = |s: &str| {
        s.lines()
            .filter(|l| l.starts_with("WARNING"))
            .map(|l| l.to_string())
            .collect::<Vec<_>>()
    };
    let (a, b) = (warnings(&out), warnings(&run_out));
    let before_run: Vec<&String> = b
        .iter()
        .filter(|w| !w.contains("Fewer insertions"))
        .collect();
    assert_eq!(
        before_run.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        a.iter().map(|s| s.as_str()).collect::<Vec<_>>()
    );
}

#[test]
fn check_reports_deck_errors_like_a_run() {
    let dir = fresh_dir("check-error");
    std::fs::write(
        dir.join("in.bad"),
        "units si\npair_style gran/hooke/history 5200\n",
    )
    .unwrap();
    let (ok, _, err) = check(&dir.join("in.bad"), &dir);
    assert!(!ok);
    assert!(
        err.contains("in.bad:2:") && err.contains("pair_style"),
        "{err}"
    );
}
