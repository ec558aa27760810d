//! `sable check`: reads a deck, makes no step, writes nothing; prints the plan and the report's
//! time scales (table 4.1), restitution and overlaps (annex A), with warnings; `sable -in` prints
//! the same warnings before running, except the report's factor-10 rule, which only check lists.
//! Check starts each run as the run does (its checks and setup), so that both refuse the same
//! decks (every deck of tests/bad is also run through check by tests/errors.rs).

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
            sable::printf::c_format("%.4g", e).unwrap()
        )),
        "{out}"
    );
    assert!(
        out.contains(&format!(
            "contact time {}",
            sable::printf::c_format("%.4g", tc).unwrap()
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
    // `sable -in` prints the same warnings before it runs (the run itself then blows up or not),
    // but for the factor-10 rule of the report, for which it points to `sable check`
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
    let rule = "the report keeps a factor 10 between time scales";
    assert!(a.iter().any(|w| w.contains(rule)), "{out}");
    assert_eq!(
        before_run.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        a.iter()
            .filter(|w| !w.contains(rule))
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
    );
    assert!(
        run_out.contains("'sable check in.stiff' says where"),
        "{run_out}"
    );
}

/// The report's factor-10 rule between time scales is `sable check`'s: the report's own pour
/// deck prints two such warnings in check and none in a run, which says once where to look.
#[test]
fn factor_10_rules_are_checks_not_run_warnings() {
    let dir = fresh_dir("check-rules");
    std::fs::copy(
        root().join("reference/decks/report/in.pour"),
        dir.join("in.pour"),
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.pour", "-log", "none", "-stop-after", "10"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let run_out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{run_out}");
    assert!(
        !run_out
            .lines()
            .any(|l| l.starts_with("WARNING") && l.contains("factor 10")),
        "{run_out}"
    );
    assert_eq!(
        run_out.matches("'sable check in.pour' says where").count(),
        1,
        "{run_out}"
    );
    let (ok, out, _) = check(&dir.join("in.pour"), &dir);
    assert!(ok);
    assert_eq!(
        out.matches("the report keeps a factor 10 between time scales")
            .count(),
        2,
        "{out}"
    );
}

/// The case: a pour region above the box. The run refuses it at setup; check, which
/// goes through the same start of the run, refuses it with the same error instead of "valid".
#[test]
fn check_refuses_what_the_run_refuses_at_setup() {
    let dir = fresh_dir("check-setup");
    let deck = std::fs::read_to_string(root().join("reference/decks/report/in.pour"))
        .unwrap()
        .replace(
            "slab block -9 9 -9 9 150 199",
            "slab block -9 9 -9 9 150 250",
        );
    std::fs::write(dir.join("in.high"), deck).unwrap();
    let (ok, out, err) = check(std::path::Path::new("in.high"), &dir);
    assert!(!ok, "{out}");
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.high", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let run_err = String::from_utf8_lossy(&o.stderr);
    let first = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("ERROR"))
            .map(str::to_string)
    };
    assert!(
        err.contains("in.high:18: fix pour: 'slab': the insertion region must lie inside"),
        "{err}"
    );
    assert_eq!(first(&err), first(&run_err));
}

/// Two beads of diameters 1.0 and 1.4, densities 2 and 1 (gran/hooke, kn 2000, gamma_n 10):
/// LAMMPS's meff = m1 m2 / (m1 + m2) and its damping meff gamma_n vn give
/// `d'' + gamma_n d' + (kn/meff) d = 0`, so e = exp(-gamma_n/2 pi / w_d), w_d = sqrt(kn/meff -
/// gamma_n^2/4): 0.7600 (a "typical bead" of the mean mass gives 0.7574). Check prints it for
/// the one pair; the collision run by sable (and by LAMMPS 22 Jul 2025: 0.760014886837, the same
/// digits) rebounds with that e to 1.1e-5 at dt = 1e-5 (velocity Verlet's O(dt) damping
/// error): the test allows 1e-4.
#[test]
fn check_gives_the_contacts_of_the_lightest_and_heaviest_pairs() {
    use std::f64::consts::PI;
    let dir = fresh_dir("check-pairs");
    let deck = "units lj\natom_style sphere\natom_modify map array\nboundary f f f\n\
                region box block -5 5 -5 5 -5 5 units box\ncreate_box 2 box\n\
                create_atoms 1 single 0 0 0 units box\ncreate_atoms 2 single 1.3 0 0 units box\n\
                set atom 1 diameter 1.0 density 2\nset atom 2 diameter 1.4 density 1\n\
                pair_style gran/hooke 2000 NULL 10 NULL 0 0\npair_coeff * *\n\
                velocity all set 0 0 0\nset atom 1 vx 0.5\nset atom 2 vx -0.5\n\
                timestep 0.00001\nfix 1 all nve/sphere\nvariable vrel equal vx[2]-vx[1]\n\
                thermo_style custom step v_vrel\nthermo_modify format float %.12g\n\
                thermo 20000\nrun 20000\n";
    std::fs::write(dir.join("in.two"), deck).unwrap();
    let (m1, m2) = (PI / 6.0 * 2.0, PI / 6.0 * 1.4f64.powi(3));
    let contact = |meff: f64| {
        let wd = (2000.0 / meff - 25.0).sqrt();
        (PI / wd, (-5.0 * PI / wd).exp())
    };
    let (tc, e) = contact(m1 * m2 / (m1 + m2));
    assert!((e - 0.760).abs() < 5e-4 && (contact((m1 + m2) / 4.0).1 - 0.7574).abs() < 5e-5);
    let g = |v: f64| sable::printf::c_format("%.4g", v).unwrap();
    let (ok, out, err) = check(&dir.join("in.two"), &dir);
    assert!(ok, "{err}");
    let line = format!(
        "bead-bead (gran/hooke), the one pair: kn = 2000, gamma_n = 10, meff = {}: contact time {} ({} steps), restitution e = {}",
        g(m1 * m2 / (m1 + m2)),
        g(tc),
        g(tc / 1e-5),
        g(e)
    );
    assert!(out.contains(&line), "no '{line}' in\n{out}");
    // the run: the relative velocity goes from -1 to e
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.two", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let run_out = String::from_utf8_lossy(&o.stdout);
    let after: f64 = run_out
        .lines()
        .find_map(|l| l.trim().strip_prefix("20000 "))
        .unwrap_or_else(|| panic!("{run_out}"))
        .trim()
        .parse()
        .unwrap();
    assert!((after - e).abs() < 1e-4, "e = {after}, analytic {e}");
    // two more beads of diameter 1 and density 1: the lightest pair is two of them (meff m/2),
    // the heaviest the first two; against a wall, the lightest and the heaviest bead
    let deck4 = deck
        .replace(
            "create_atoms 2 single 1.3 0 0 units box\n",
            "create_atoms 2 single 1.3 0 0 units box\ncreate_atoms 1 single -3 0 0 units box\n\
             create_atoms 1 single 3 0 0 units box\n",
        )
        .replace(
            "fix 1 all nve/sphere\n",
            "fix 1 all nve/sphere\nfix w all wall/gran hooke 2000 NULL 10 NULL 0 0 zplane -4 4\n",
        );
    std::fs::write(dir.join("in.four"), deck4).unwrap();
    let (ok, out, err) = check(&dir.join("in.four"), &dir);
    assert!(ok, "{err}");
    let m3 = PI / 6.0;
    for (what, meff) in [
        ("bead-bead (gran/hooke), lightest pair", m3 / 2.0),
        ("bead-bead (gran/hooke), heaviest pair", m1 * m2 / (m1 + m2)),
        ("bead-wall (fix w), lightest bead", m3),
        ("bead-wall (fix w), heaviest bead", m2),
    ] {
        let (tc, e) = contact(meff);
        let line = format!(
            "{what}: kn = 2000, gamma_n = 10, meff = {}: contact time {} ({} steps), restitution e = {}",
            g(meff),
            g(tc),
            g(tc / 1e-5),
            g(e)
        );
        assert!(out.contains(&line), "no '{line}' in\n{out}");
    }
}

/// `sable check` writes, changes and removes no file, whatever the deck asks: print and fix
/// print files, a log, fix ave/time and ave/chunk files (new or appended), dumps (their first
/// frame is made at the run's setup), restart and data files, shell mkdir/rm/mv.
#[test]
fn check_writes_nothing() {
    let dir = fresh_dir("check-nothing");
    std::fs::write(dir.join("keep.txt"), "a file the deck removes\n").unwrap();
    let deck = "units si\natom_style sphere\nboundary f f f\nregion box block -5 5 -5 5 0 10 units box\n\
                create_box 1 box\ncreate_atoms 1 single 0 0 5 units box\ncreate_atoms 1 single 0 0 7 units box\n\
                pair_style gran/hooke 2000 NULL 50 NULL 0 0\npair_coeff * *\nfix 1 all nve/sphere\n\
                print hello file p.txt\nprint hello append keep.txt\nlog l.txt\nshell mkdir d\n\
                shell rm keep.txt\nshell mv keep.txt moved.txt\n\
                compute k all ke\nfix a all ave/time 1 1 1 c_k file t.txt\n\
                fix b all ave/time 1 1 1 c_k append keep.txt\n\
                compute ch all chunk/atom bin/1d z lower 1\nfix c all ave/chunk 1 1 1 ch vz file c.txt\n\
                fix pr all print 1 \"x\" file f.txt\nfix pa all print 1 \"x\" append keep.txt\n\
                dump d all custom 1 d.txt id x\ndump x all xyz 1 x.*.xyz\nrestart 5 r.*\n\
                run 10\nwrite_restart w.restart\nwrite_data w.data\nwrite_dump all custom wd.txt id x\n";
    std::fs::write(dir.join("in.write"), deck).unwrap();
    let (ok, out, err) = check(&dir.join("in.write"), &dir);
    assert!(ok, "{out}\n{err}");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert_eq!(names, ["in.write", "keep.txt"]);
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt")).unwrap(),
        "a file the deck removes\n"
    );
    // what the deck writes and reads back, the check reads from memory: a restart file, a data
    // file, an included file written by print
    let back = "units si\natom_style sphere\nboundary f f f\nregion box block -5 5 -5 5 0 10 units box\n\
                create_box 1 box\ncreate_atoms 1 single 0 0 5 units box\nrun 0\n\
                write_restart back.restart\nwrite_data back.data\nprint \"print read-back\" file back.in\n\
                clear\nread_restart back.restart\ninclude back.in\nrun 0\nclear\natom_style sphere\n\
                read_data back.data\nrun 0\nprint \"atoms $(count(all))\"\n";
    std::fs::write(dir.join("in.back"), back).unwrap();
    let (ok, out, err) = check(std::path::Path::new("in.back"), &dir);
    assert!(ok, "{out}\n{err}");
    assert!(
        out.contains("\nread-back\n") && out.contains("\natoms 1\n"),
        "{out}"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
    // the deck itself runs and writes (so that the check above has something to leave out)
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.write", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "p.txt",
        "l.txt",
        "t.txt",
        "c.txt",
        "f.txt",
        "d.txt",
        "x.0.xyz",
        "r.5",
        "w.restart",
        "w.data",
        "wd.txt",
        "d",
    ] {
        assert!(dir.join(f).exists(), "the run did not write {f}");
    }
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
