//! What the plan leaves out changes no result (issue 5, point 4; issue 17, point 1: whatever reads
//! it, through any path, at the end of this file): a frictionless deck (xmu = 0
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

/// The decks of the repository: every `in.*` and `*.in` under reference/ and tests/.
fn every_deck() -> Vec<std::path::PathBuf> {
    fn walk(d: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if p.is_dir() {
                walk(&p, out);
            } else if name.starts_with("in.") || name.ends_with(".in") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&root().join("reference"), &mut v);
    walk(&root().join("tests"), &mut v);
    v
}

/// A log or screen without what changes from run to run (timings) or with SABLE_PLAN (the
/// plan's own notes).
fn without_timings(s: &str) -> String {
    const SKIP: &[&str] = &[
        "Loop time",
        "Performance:",
        "Section |",
        "Pair    |",
        "Neigh   |",
        "Comm    |",
        "Output  |",
        "Modify  |",
        "Other   |",
        "Total wall time",
        "sable plan:",
        "MPI task timing",
    ];
    s.lines()
        .filter(|l| !SKIP.iter().any(|k| l.starts_with(k)) && !l.contains("CPU use"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Run `deck` (a path under the repository) in a copy of its folder under `top`, beside a
/// `make_pile/pile.data`, for at most `steps` steps per run; returns the files it wrote or
/// changed (name, bytes) and its screen output.
fn run_copy(
    deck: &std::path::Path,
    top: &std::path::Path,
    all: bool,
    steps: i64,
) -> (Vec<(String, Vec<u8>)>, String) {
    let rel = deck.parent().unwrap().strip_prefix(root()).unwrap();
    let dir = top.join(rel);
    std::fs::create_dir_all(&dir).unwrap();
    let mut before = std::collections::HashMap::new();
    for e in std::fs::read_dir(deck.parent().unwrap()).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            let data = std::fs::read(&p).unwrap();
            std::fs::write(dir.join(p.file_name().unwrap()), &data).unwrap();
            before.insert(p.file_name().unwrap().to_string_lossy().to_string(), data);
        }
    }
    let pile = dir.parent().unwrap().join("make_pile");
    std::fs::create_dir_all(&pile).unwrap();
    let _ = std::fs::copy(
        reference("make_pile").join("pile.data"),
        pile.join("pile.data"),
    );
    let mut c = Command::new(env!("CARGO_BIN_EXE_sable"));
    c.arg("-in")
        .arg(deck.file_name().unwrap())
        .args(["-log", "log.plan-sweep", "-stop-after", &steps.to_string()])
        .env("SABLE_CONTROL_FLOW_TEST", "hello")
        .current_dir(&dir);
    if all {
        c.env("SABLE_PLAN", "all");
    } else {
        c.env_remove("SABLE_PLAN");
    }
    let out = c.output().unwrap();
    let mut files = Vec::new();
    let mut stack = vec![dir.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let name = p.strip_prefix(&dir).unwrap().to_string_lossy().to_string();
            let data = std::fs::read(&p).unwrap();
            if before.get(&name) != Some(&data) {
                files.push((name, data));
            }
        }
    }
    files.sort();
    let screen =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (files, screen)
}

#[test]
fn every_deck_gives_the_same_bytes_when_the_plan_computes_everything() {
    // Each deck of the repository (the reference cases, the report's decks, tests/live,
    // tests/decks, tests/bad, the fuzz corpus) runs twice, as planned and with SABLE_PLAN=all
    // (torques, shear history, per-atom stress on every step ...), each run cut to 2,000 steps:
    // every file either run writes must be the same bytes, and the logs and screens the same
    // lines but for the timings and the plan's notes. A reader the plan does not know of (a
    // torque read through a compute, a stress through compute reduce) fails this.
    let decks = every_deck();
    assert!(decks.len() > 900, "found only {} decks", decks.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(deck) = decks.get(k) else { break };
                let top = fresh_dir(&format!("plan-sweep/{k}"));
                let (fa, sa) = run_copy(deck, &top.join("plan"), false, 2000);
                let (fb, sb) = run_copy(deck, &top.join("all"), true, 2000);
                let name = deck.strip_prefix(root()).unwrap().display().to_string();
                let names =
                    |f: &[(String, Vec<u8>)]| f.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
                let mut bad = Vec::new();
                if names(&fa) != names(&fb) {
                    bad.push(format!(
                        "{name}: files {:?} against {:?}",
                        names(&fa),
                        names(&fb)
                    ));
                } else {
                    for ((n, a), (_, b)) in fa.iter().zip(&fb) {
                        let same = if n.starts_with("log.") {
                            without_timings(&String::from_utf8_lossy(a))
                                == without_timings(&String::from_utf8_lossy(b))
                        } else {
                            a == b
                        };
                        if !same {
                            bad.push(format!("{name}: {n} differs"));
                        }
                    }
                }
                if without_timings(&sa) != without_timings(&sb) {
                    bad.push(format!("{name}: the screen output differs"));
                }
                if bad.is_empty() {
                    let _ = std::fs::remove_dir_all(&top);
                }
                failures.lock().unwrap().extend(bad);
            });
        }
    });
    let f = failures.into_inner().unwrap();
    assert!(f.is_empty(), "{} differences:\n{}", f.len(), f.join("\n"));
    eprintln!("{} decks: the same bytes with SABLE_PLAN=all", decks.len());
}

#[test]
fn every_reader_of_torques_and_virials_matches_lammps() {
    // reference/lammps/readers: torques read through compute property/atom (dump, compute
    // reduce in thermo and in fix print) with fix nve (nothing integrates rotation), the
    // per-atom virial through compute reduce, a variable, fix ave/atom, fix ave/time and fix
    // print on steps between the thermo steps, the pair virial through compute pressure in a
    // variable; against LAMMPS 22 Jul 2025 to 1e-9 of each column's largest value (sable sums
    // each atom's pairs in another order: the trajectories part at round-off and grow apart to
    // 4e-10 in 600 steps of the sheared pile)
    let r = run_beside_pile(
        "plan-readers",
        "readers",
        &reference("readers").join("in.readers"),
        &[],
    );
    let cols = [
        "x", "y", "z", "fx", "fy", "fz", "c_tq[1]", "c_tq[2]", "c_tq[3]", "c_s[3]", "f_avs",
    ];
    let l = sable::io::dump_read::read_custom(
        reference("readers")
            .join("dump.readers.gz")
            .to_str()
            .unwrap(),
    )
    .unwrap();
    let s = r.frames("dump.readers.gz");
    let d = compare_frames(&l, &s, &cols);
    eprintln!(
        "readers: {} frames, largest relative difference {:.3e} ({})",
        d.frames, d.worst_rel, d.where_
    );
    assert_eq!(d.frames, 4);
    assert!(d.worst_rel <= 1e-9, "{}", d.where_);
    let tq = s[3].col("c_tq[1]").unwrap();
    assert!(
        s[3].rows.iter().any(|row| row[tq].abs() > 1.0),
        "the torques are not trivial"
    );
    // the tables and the thermo lines: each number within 1e-9 of LAMMPS's, relative to its
    // column's largest value
    let thermo = |log: &str| -> String {
        let mut out = String::new();
        let mut on = false;
        for l in log.lines() {
            if l.trim_start().starts_with("Step") {
                on = true;
                continue;
            } else if l.starts_with("Loop time") {
                on = false;
            }
            if on {
                out += l;
                out.push('\n');
            }
        }
        out
    };
    let lammps_log = std::fs::read_to_string(reference("readers").join("log.lammps")).unwrap();
    let tables = [
        ("thermo".to_string(), thermo(&lammps_log), thermo(&r.log())),
        (
            "print.txt".to_string(),
            std::fs::read_to_string(reference("readers").join("print.txt")).unwrap(),
            std::fs::read_to_string(r.dir.join("print.txt")).unwrap(),
        ),
        (
            "avt.txt".to_string(),
            std::fs::read_to_string(reference("readers").join("avt.txt")).unwrap(),
            std::fs::read_to_string(r.dir.join("avt.txt")).unwrap(),
        ),
    ];
    for (f, theirs, ours) in tables {
        let rows = |t: &str| -> Vec<Vec<f64>> {
            t.lines()
                .filter(|l| !l.starts_with('#'))
                .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
                .collect()
        };
        let (a, b) = (rows(&theirs), rows(&ours));
        assert_eq!(a.len(), b.len(), "{f}: rows");
        assert!(a.len() >= 6, "{f}: {} rows", a.len());
        for k in 0..a[0].len() {
            let scale = a.iter().map(|r| r[k].abs()).fold(0.0, f64::max).max(1e-300);
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x[k] - y[k]).abs() / scale)
                .fold(0.0, f64::max);
            eprintln!("readers {f} column {}: {worst:.3e}", k + 1);
            assert!(
                worst <= 1e-9,
                "{f}: column {} differs by {worst:.3e}",
                k + 1
            );
        }
    }
}
