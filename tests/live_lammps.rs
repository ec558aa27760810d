//! Checks that run real LAMMPS 22 Jul 2025 next to sable on the same deck. LAMMPS is installed by
//! scripts/install-lammps.sh when missing; without it these tests skip, except under CI=true,
//! where they fail.

mod common;
use common::*;
use std::process::Command;

/// Run `deck` (text) with files in a fresh folder, through LAMMPS and through sable.
fn both(name: &str, deck: &str, files: &[&str]) -> Option<(Run, Run)> {
    both_decks(name, deck, deck, files)
}

/// [`both`] with a deck for each: `lammps_deck` on LAMMPS, `sable_deck` on sable.
fn both_decks(
    name: &str,
    lammps_deck: &str,
    sable_deck: &str,
    files: &[&str],
) -> Option<(Run, Run)> {
    let lmp = lammps()?;
    let mut out = Vec::new();
    for who in ["lammps", "sable"] {
        let dir = fresh_dir(&format!("live-{name}-{who}"));
        let deck = if who == "lammps" {
            lammps_deck
        } else {
            sable_deck
        };
        std::fs::write(dir.join("in.deck"), deck).unwrap();
        for f in files {
            std::fs::copy(root().join("tests/live").join(f), dir.join(f)).unwrap();
        }
        let mut c = if who == "lammps" {
            Command::new(&lmp)
        } else {
            Command::new(env!("CARGO_BIN_EXE_sable"))
        };
        let o = c
            .args(["-in", "in.deck", "-log", "log.lammps"])
            .current_dir(&dir)
            .output()
            .unwrap();
        out.push(Run {
            dir,
            stdout: String::from_utf8_lossy(&o.stdout).to_string(),
            stderr: String::from_utf8_lossy(&o.stderr).to_string(),
            ok: o.status.success(),
        });
    }
    let s = out.pop().unwrap();
    let l = out.pop().unwrap();
    Some((l, s))
}

/// The thermo lines (headers and rows) and ERROR/WARNING lines of a screen output, with LAMMPS's
/// source locations removed.
fn screen_lines(s: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut in_table = false;
    for l in s.lines() {
        let t = l.trim_start();
        if t.starts_with("Step") {
            in_table = true;
        }
        if t.starts_with("Loop time") {
            in_table = false;
        }
        if t.starts_with("WARNING: Lost") || t.starts_with("ERROR") && t.contains("Lost atoms") {
            // the message itself, without LAMMPS's source location or sable's file:line and step
            let kind = if t.starts_with("ERROR") {
                "ERROR"
            } else {
                "WARNING"
            };
            let msg = &t[t.find("Lost atoms").unwrap()..];
            let msg = msg.split(" (").next().unwrap();
            v.push(format!("{kind}: {msg}"));
        } else if in_table && !t.starts_with("WARNING") && !t.starts_with("For more information") {
            v.push(l.to_string());
        }
    }
    v
}

#[test]
fn lost_atoms_policies_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/lost.in")).unwrap();
    for policy in ["warn", "ignore", "error"] {
        let Some((l, s)) = both(
            &format!("lost-{policy}"),
            &deck.replace("POLICY", policy),
            &[],
        ) else {
            return;
        };
        assert_eq!(l.ok, s.ok, "{policy}: exit status");
        let (a, b) = (screen_lines(&l.stdout), screen_lines(&s.stdout));
        let a: Vec<String> = a.into_iter().chain(screen_lines(&l.stderr)).collect();
        let b: Vec<String> = b.into_iter().chain(screen_lines(&s.stderr)).collect();
        assert_eq!(
            b, a,
            "{policy}: sable\n{}\n{}\nLAMMPS\n{}\n{}",
            s.stdout, s.stderr, l.stdout, l.stderr
        );
    }
}

#[test]
fn thermo_keywords_and_formats_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/thermo.in")).unwrap();
    let Some((l, s)) = both("thermo", &deck, &["data.collide"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let (a, b) = (screen_lines(&l.stdout), screen_lines(&s.stdout));
    assert!(a.len() > 12);
    // cpu-like columns do not exist in this deck: every line must be the same text
    assert_eq!(b, a);
}

#[test]
fn write_data_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/thermo.in")).unwrap();
    let Some((l, s)) = both("write-data", &deck, &["data.collide"]) else {
        return;
    };
    assert!(l.ok && s.ok);
    let body = |r: &Run| -> Vec<String> {
        std::fs::read_to_string(r.dir.join("out.data"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|x| x.to_string())
            .collect()
    };
    // everything after the first (comment) line: counts, box, Atoms and Velocities, text for text
    assert_eq!(body(&s), body(&l));
}

#[test]
fn committed_reference_is_what_this_lammps_writes() {
    let Some(lmp) = lammps() else { return };
    let case = "collide_hooke_history";
    let dir = fresh_dir("live-reference");
    for f in ["in.collide_hooke_history", "data.collide"] {
        std::fs::copy(reference(case).join(f), dir.join(f)).unwrap();
    }
    let o = Command::new(lmp)
        .args(["-in", "in.collide_hooke_history", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success());
    let fresh = std::fs::read_to_string(dir.join("dump.collide")).unwrap();
    let committed = std::fs::read_to_string(reference(case).join("dump.collide")).unwrap();
    assert!(
        fresh == committed,
        "reference/lammps/{case} is stale: rerun scripts/make-reference.sh {case}"
    );
}

#[test]
fn dump_modify_first_every_element_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/dump_modify.in")).unwrap();
    let Some((l, s)) = both("dump-modify", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}", s.stdout, s.stderr);
    let names = files_of(&l, |n| {
        n.ends_with(".xyz") || n.contains(".dump") || n.starts_with("late.")
    });
    assert!(names.len() >= 4, "{names:?}");
    assert_same_files(&l, &s, &names);
}

/// The names of the files of `r`'s folder that `keep` keeps, sorted.
fn files_of(r: &Run, keep: impl Fn(&str) -> bool) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(&r.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| keep(n))
        .collect();
    names.sort();
    names
}

/// Each of `names` in sable's folder has the bytes of LAMMPS's.
fn assert_same_files(l: &Run, s: &Run, names: &[String]) {
    for n in names {
        let a = std::fs::read_to_string(l.dir.join(n)).unwrap();
        let b =
            std::fs::read_to_string(s.dir.join(n)).unwrap_or_else(|_| panic!("sable wrote no {n}"));
        assert_eq!(b, a, "{n}");
    }
}

/// `dump atom` (LAMMPS `DumpAtom`): `id type xs ys zs` by default, `x y z` after `dump_modify
/// scale no`, the image flags after `image yes` (beads that crossed the periodic sides), one
/// file per snapshot and `write_dump ... atom`: every file the same bytes as LAMMPS's.
#[test]
fn dump_atom_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/dump_atom.in")).unwrap();
    let Some((l, s)) = both("dump-atom", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}", s.stdout, s.stderr);
    let names = files_of(&l, |n| n.ends_with(".dump"));
    assert_eq!(names.len(), 6, "{names:?}");
    let b = std::fs::read_to_string(l.dir.join("b.dump")).unwrap();
    assert!(
        b.contains("ITEM: ATOMS id type x y z ix iy iz"),
        "LAMMPS's header:\n{b}"
    );
    // the beads went through the periodic sides: some image flag is not 0
    assert!(
        b.lines()
            .skip_while(|l| !l.starts_with("ITEM: ATOMS"))
            .skip(1)
            .any(|l| l.split_whitespace().skip(5).any(|w| w != "0")),
        "no image flag moved:\n{b}"
    );
    assert_same_files(&l, &s, &names);
}

/// The ids of a dump frame, in the order of the file.
fn dump_ids(path: &std::path::Path) -> Vec<i64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    for l in lines.by_ref() {
        if l.starts_with("ITEM: ATOMS") {
            break;
        }
    }
    lines
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn atom_sort_gives_the_unsorted_dump_order_of_lammps() {
    // a gas with setups, sorts every 1000 steps, then every 300 with a given bin size, then
    // none; a pour with a shrink-wrapped top
    for (deck, files, prefix) in [
        ("sort.in", &["data.sort"][..], "sort."),
        ("sort_pour.in", &[][..], "pour."),
    ] {
        let text = std::fs::read_to_string(root().join("tests/live").join(deck)).unwrap();
        let Some((l, s)) = both(deck.trim_end_matches(".in"), &text, files) else {
            return;
        };
        assert!(
            l.ok && s.ok,
            "{deck}: {}\n{}\n{}",
            l.stderr,
            s.stdout,
            s.stderr
        );
        let mut steps: Vec<i64> = std::fs::read_dir(&l.dir)
            .unwrap()
            .filter_map(|e| {
                let n = e.unwrap().file_name().to_string_lossy().to_string();
                n.strip_prefix(prefix)?.strip_suffix(".dump")?.parse().ok()
            })
            .collect();
        steps.sort();
        assert!(
            steps.len() >= 8 && *steps.last().unwrap() >= 3000,
            "{deck}: {steps:?}"
        );
        let mut orders = Vec::new();
        for step in &steps {
            let n = format!("{prefix}{step}.dump");
            let a = std::fs::read_to_string(l.dir.join(&n)).unwrap();
            let b = std::fs::read_to_string(s.dir.join(&n))
                .unwrap_or_else(|_| panic!("sable wrote no {n}"));
            assert_eq!(b, a, "{deck}: {n}");
            orders.push(dump_ids(&l.dir.join(&n)));
        }
        // both decks create their atoms in id order: frames in another order show sorts
        let shuffled = orders.iter().filter(|o| o.windows(2).any(|w| w[0] > w[1]));
        assert!(shuffled.count() >= 3, "{deck}: no sort seen");
    }
}

#[test]
fn fix_nve_keeps_spins_and_computes_dumped_torques_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/nve.in")).unwrap();
    let Some((l, s)) = both("nve", &deck, &["data.collide"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let mut names: Vec<String> = std::fs::read_dir(&l.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".dump"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 12, "{names:?}");
    let mut torque_seen = false;
    for n in names {
        let a = std::fs::read_to_string(l.dir.join(&n)).unwrap();
        let b = std::fs::read_to_string(s.dir.join(&n))
            .unwrap_or_else(|_| panic!("sable wrote no {n}"));
        assert_eq!(b, a, "{n}");
        if n.starts_with("tq.") {
            // the last three columns are the torques: some must be non-zero
            torque_seen |= a
                .lines()
                .skip_while(|l| !l.starts_with("ITEM: ATOMS"))
                .skip(1)
                .any(|l| {
                    l.split_whitespace()
                        .skip(4)
                        .any(|w| w.parse::<f64>().unwrap() != 0.0)
                });
        }
    }
    assert!(torque_seen, "the deck should make torques");
}

#[test]
fn fix_freeze_floor_of_beads_as_lammps() {
    // frozen beads hold still (zero force and torque under nve/sphere) and a contact with one
    // takes the grain's mass as its effective mass; LAMMPS evaluates the pairs that cross the
    // periodic sides twice (newton off, ghost atoms), which after 2,000 steps of a chaotic pile
    // differs from sable's single evaluation in the last bits: 1e-9 of each column's scale
    let deck = std::fs::read_to_string(root().join("tests/live/freeze.in")).unwrap();
    let Some((l, s)) = both("freeze", &deck, &["data.freeze"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let frames = |dir: &std::path::Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with("freeze.") && n.ends_with(".dump"))
            .collect();
        names.sort();
        names
            .iter()
            .flat_map(|n| sable::io::dump_read::read_custom(dir.join(n).to_str().unwrap()).unwrap())
            .collect::<Vec<_>>()
    };
    let (fl, fs) = (frames(&l.dir), frames(&s.dir));
    assert_eq!(fl.len(), 17, "frames 0..4000 every 250");
    let cols = [
        "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz",
    ];
    let d = compare_frames(&fl, &fs, &cols);
    assert!(d.worst_rel < 1e-9, "{} ({})", d.worst_rel, d.where_);
    // the floor (ids 1-36) never moved and carries no force; grains reached it
    let first = fs[0].by_id().unwrap();
    let mut touched = false;
    for f in &fs {
        let (kx, kz, kf) = (
            f.col("x").unwrap(),
            f.col("z").unwrap(),
            f.col("fz").unwrap(),
        );
        for (id, r) in f.by_id().unwrap() {
            if id <= 36 {
                assert_eq!(r[kx], first[&id][kx], "frozen bead {id} moved");
                assert_eq!(r[kf], 0.0, "frozen bead {id} has a force");
            } else {
                touched |= r[kz] < 1.0;
            }
        }
    }
    assert!(touched, "no grain reached the frozen floor");
}

#[test]
fn neigh_modify_exclude_type_and_group_as_lammps() {
    let text = std::fs::read_to_string(root().join("tests/live/exclude.in")).unwrap();
    for (name, rule) in [
        ("exclude-type", "exclude type 1 2"),
        ("exclude-group", "exclude group two one"),
    ] {
        assert!(text.contains("exclude type 1 2"));
        let deck = text.replace("exclude type 1 2", rule);
        let Some((l, s)) = both(name, &deck, &["data.collide"]) else {
            return;
        };
        assert!(
            l.ok && s.ok,
            "{rule}: {}\n{}\n{}",
            l.stderr,
            s.stdout,
            s.stderr
        );
        let mut names: Vec<String> = std::fs::read_dir(&l.dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with("exclude.") && n.ends_with(".dump"))
            .collect();
        names.sort();
        assert_eq!(names.len(), 11, "{names:?}");
        for n in &names {
            let a = std::fs::read_to_string(l.dir.join(n)).unwrap();
            let b = std::fs::read_to_string(s.dir.join(n))
                .unwrap_or_else(|_| panic!("sable wrote no {n}"));
            assert_eq!(b, a, "{rule}: {n}");
        }
        // they went through each other: bead 1 (from the left) ends right of bead 2, moving on
        let last =
            sable::io::dump_read::read_custom(s.dir.join("exclude.2000.dump").to_str().unwrap())
                .unwrap();
        let rows = last[0].by_id().unwrap();
        let kx = last[0].col("x").unwrap();
        assert!(
            rows[&1][kx] > rows[&2][kx] + 0.85,
            "{rule}: the beads did not pass through"
        );
    }
}

#[test]
fn pair_lubricate_forces_and_torques_as_lammps() {
    // 64 beads with random velocities and spins (tests/live/data.lub), at gaps from overlap to
    // beyond the cutoff, across the periodic sides: lubricate alone with each of its flags, with
    // per-type cutoffs, and under hybrid and hybrid/overlay with gran/hooke/history. sable sums
    // the pairs in another order than LAMMPS (and evaluates each pair once where LAMMPS, with
    // newton off, evaluates the pairs across periodic sides twice): the forces and torques agree
    // to 1e-9 of each column's largest value, at step 0 and after 40 steps
    let deck = std::fs::read_to_string(root().join("tests/live/lubricate.in")).unwrap();
    let cases: [(&str, &str, &str); 7] = [
        ("log-fld", "lubricate 1.5 1 1 1.01 1.5", "* *"),
        ("nolog", "lubricate 2.0 0 1 1.05 1.6", "* *"),
        (
            "nofld",
            "lubricate 2.0 1 0 1.05 1.6",
            "1 1 1.02 1.4\npair_coeff 2 2 1.1 1.8",
        ),
        ("fld-only-novf", "lubricate 2.0 0 1 1.05 1.6 0 0", "* *"),
        ("hi-vf", "lubricate 0.7 1 1 1.03 1.45 1 1", "* *"),
        (
            "overlay",
            "hybrid/overlay gran/hooke/history 2000 NULL 50 NULL 0.5 1 lubricate 1.5 1 1 1.01 1.5",
            "* * gran/hooke/history\npair_coeff 1 1 lubricate",
        ),
        (
            "hybrid",
            "hybrid gran/hooke/history 2000 NULL 50 NULL 0.5 1 lubricate 1.5 1 1 1.01 1.5",
            "* * gran/hooke/history\npair_coeff 1 1 lubricate",
        ),
    ];
    for (name, style, coeff) in cases {
        let d = deck
            .replace(
                "pair_style      lubricate 1.5 1 1 1.01 1.5",
                &format!("pair_style {style}"),
            )
            .replace("pair_coeff      * *", &format!("pair_coeff {coeff}"));
        assert!(
            d.contains(style),
            "{name}: the deck's pair_style line changed"
        );
        let Some((l, s)) = both(&format!("lub-{name}"), &d, &["data.lub"]) else {
            return;
        };
        assert!(
            l.ok && s.ok,
            "{name}: {}\n{}\n{}",
            l.stderr,
            s.stdout,
            s.stderr
        );
        let frames = |dir: &std::path::Path| {
            (0..=40)
                .step_by(10)
                .map(|k| {
                    sable::io::dump_read::read_custom(
                        dir.join(format!("lub.{k}.dump")).to_str().unwrap(),
                    )
                    .unwrap()
                    .remove(0)
                })
                .collect::<Vec<_>>()
        };
        let (fl, fs) = (frames(&l.dir), frames(&s.dir));
        let cols = [
            "x", "vx", "vz", "omegay", "fx", "fy", "fz", "tqx", "tqy", "tqz",
        ];
        let diff = compare_frames(&fl, &fs, &cols);
        assert!(
            diff.worst_rel < 1e-9,
            "{name}: {} ({})",
            diff.worst_rel,
            diff.where_
        );
        // the forces are not trivial: lubrication changed them from the start
        let f0 = fs[0].col("fx").unwrap();
        assert!(
            fs[0].rows.iter().any(|r| r[f0].abs() > 1e-3),
            "{name}: no force at step 0"
        );
    }
}

#[test]
fn lubricate_before_pour_drags_in_sable_and_pushes_in_lammps() {
    // tests/live/lub_pour.in: 20 beads poured into an empty box where pair lubricate (mu = 1)
    // is already set. LAMMPS takes the radius as -1, R0 < 0: the beads accelerate, its kinetic
    // energy explodes and the beads leave the box. sable uses the poured beads' radius: every
    // bead settles at the Stokes speed m g / R0 with R0 = 6 pi mu a (1 + 2.725 phi - 6.583
    // phi^2), phi the beads' volume over the box's, to 1e-9
    let deck = std::fs::read_to_string(root().join("tests/live/lub_pour.in")).unwrap();
    let Some((l, s)) = both("lub-pour", &deck, &[]) else {
        return;
    };
    assert!(s.ok, "{}\n{}", s.stdout, s.stderr);
    let ke = |out: &str| -> Vec<(i64, f64)> {
        let mut v = Vec::new();
        let mut on = false;
        for line in out.lines() {
            let w: Vec<&str> = line.split_whitespace().collect();
            if w.first() == Some(&"Step") {
                on = true;
                continue;
            }
            if on && w.len() == 3 {
                if let (Ok(a), Ok(k)) = (w[1].parse::<i64>(), w[2].parse::<f64>()) {
                    v.push((a, k));
                    continue;
                }
            }
            on = false;
        }
        v
    };
    let (kl, ks) = (ke(&l.stdout), ke(&s.stdout));
    // LAMMPS: by step 200 the kinetic energy is far above what falling 2000 steps could give
    // (m g h < 20 * 0.53 * 10), and beads are lost
    assert!(
        kl.iter().any(|&(n, k)| n < 20 || k > 1e3),
        "LAMMPS no longer shows the anti-drag: {kl:?}"
    );
    assert_eq!(ks.last().unwrap().0, 20, "sable lost beads: {ks:?}");
    let f = &sable::io::dump_read::read_custom(s.dir.join("pour.2000.dump").to_str().unwrap())
        .unwrap()[0];
    let (m, a, mu) = (std::f64::consts::PI / 6.0, 0.5, 1.0);
    let phi = 20.0 * m / (10.0 * 10.0 * 50.0);
    let r0 = 6.0 * std::f64::consts::PI * mu * a * (1.0 + 2.725 * phi - 6.583 * phi * phi);
    let vt = -m * 1.0 / r0;
    let kz = f.col("vz").unwrap();
    assert_eq!(f.rows.len(), 20);
    for r in &f.rows {
        assert!(
            ((r[kz] - vt) / vt).abs() < 1e-9,
            "vz {} against {vt}",
            r[kz]
        );
    }
}

/// The frames `prefix.*.dump` of a run folder, in step order.
fn dump_frames(dir: &std::path::Path, prefix: &str) -> Vec<sable::io::dump_read::Frame> {
    let mut names: Vec<(i64, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with(prefix) && n.ends_with(".dump"))
        .map(|n| {
            let step = n[prefix.len()..n.len() - 5].parse().unwrap();
            (step, n)
        })
        .collect();
    names.sort();
    names
        .iter()
        .flat_map(|(_, n)| {
            sable::io::dump_read::read_custom(dir.join(n).to_str().unwrap()).unwrap()
        })
        .collect()
}

#[test]
fn fix_move_drives_a_frozen_floor_as_lammps() {
    // tests/live/move.in: the frozen floor of freeze.in driven by fix move variable (z = A (1 -
    // cos 2 PI t/T) and its velocity), then the same deck with a wiggle (x and z, the floor
    // spinning: fix move leaves omega alone) and with a linear motion whose x crosses the
    // periodic side. The floor must follow the formula to the bit; the grains agree to 1e-9 of
    // each column's scale: LAMMPS evaluates the pairs across periodic sides twice (newton off,
    // ghosts), which differs in the last bits and grows in the chaotic pile (measured worst:
    // 5.6e-11 at step 5000 for variable, 5.3e-11 for linear; the wiggle, with faster impacts,
    // would reach 2e-9 at step 5000, so that case stops at 4000: 1.5e-12; the displacement-only
    // and velocity-only variable cases, 3000 steps: 4e-14 and 4e-12)
    let text = std::fs::read_to_string(root().join("tests/live/move.in")).unwrap();
    let line = "fix mv floor move variable NULL NULL v_dzf NULL NULL v_vzf";
    assert!(text.contains(line) && text.contains("run 5000"));
    let wiggle = text
        .replace(line, "fix mv floor move wiggle 0.3 NULL 0.5 2.0 units box")
        .replace("run 5000", "set group floor omega 0.5 -1.0 2.0\nrun 4000");
    let linear = text.replace(line, "fix mv floor move linear 0.2 NULL 0.1");
    // LAMMPS's combinations: a displacement variable alone places the floor and leaves its
    // velocity (zero here); a velocity variable alone sets it and drifts with it
    let placed = text
        .replace(
            line,
            "fix mv floor move variable NULL NULL v_dzf NULL NULL NULL",
        )
        .replace("run 5000", "run 3000");
    let driven = text
        .replace(
            line,
            "fix mv floor move variable NULL NULL NULL NULL NULL v_vzf",
        )
        .replace("run 5000", "run 3000");
    let cases: [(&str, &str, i64); 5] = [
        ("move-variable", &text, 5000),
        ("move-wiggle", &wiggle, 4000),
        ("move-linear", &linear, 5000),
        ("move-placed", &placed, 3000),
        ("move-driven", &driven, 3000),
    ];
    for (name, deck, last) in cases {
        let Some((l, s)) = both(name, deck, &["data.freeze"]) else {
            return;
        };
        assert!(
            l.ok && s.ok,
            "{name}: {}\n{}\n{}",
            l.stderr,
            s.stdout,
            s.stderr
        );
        // the same neighbor list builds: a floor bead set across a periodic side without being
        // brought back near its old position (remap_near) would trigger a rebuild every step
        let builds = |out: &str| {
            out.lines()
                .find(|l| l.starts_with("Neighbor list builds"))
                .map(str::to_string)
        };
        assert_eq!(builds(&s.stdout), builds(&l.stdout), "{name}");
        assert!(builds(&l.stdout).is_some());
        let (fl, fs) = (dump_frames(&l.dir, "move."), dump_frames(&s.dir, "move."));
        assert_eq!(
            fl.len() as i64,
            last / 500 + 1,
            "{name}: frames 0..{last} every 500"
        );
        let cols = [
            "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz",
        ];
        let d = compare_frames(&fl, &fs, &cols);
        eprintln!("{name}: worst {:.3e} ({})", d.worst_rel, d.where_);
        assert!(d.worst_rel < 1e-9, "{name}: {} ({})", d.worst_rel, d.where_);
        // the floor (ids 1-36) is where the formula puts it, bit for bit as LAMMPS, and moved
        let mut moved = false;
        let mut touched = false;
        for (a, b) in fl.iter().zip(&fs) {
            let (ra, rb) = (a.by_id().unwrap(), b.by_id().unwrap());
            let kz = a.col("z").unwrap();
            for id in 1..=36 {
                for c in cols {
                    let k = a.col(c).unwrap();
                    assert_eq!(
                        ra[&id][k], rb[&id][k],
                        "{name}: floor bead {id} {c} at step {}",
                        a.step
                    );
                }
                moved |= (ra[&id][kz] - 0.0).abs() > 0.05;
            }
            for (id, r) in &ra {
                // a grain is in contact with the floor bead under it
                touched |= *id > 36 && r[kz] < ra[&1][kz] + 1.0;
            }
        }
        assert!(moved, "{name}: the floor did not move");
        assert!(touched, "{name}: no grain reached the floor");
    }
}

#[test]
fn lubricated_vibration_with_walls_of_beads_as_lammps() {
    // the report's fluid experiment with walls of frozen beads, the form LAMMPS 2025 runs
    // (reference/lammps/lubricate_frozen/in.lubricate_frozen: 1000 grains, 1018 wall beads, the floor
    // driven by fix move, hybrid/overlay gran/hooke/history + lubricate mu = 1): two periods
    // (16,000 steps). The viscous pile is not chaotic, so round-off does not grow: every grain's
    // position and velocity agree to 1e-9 of the column's scale at both periods
    let Some(lmp) = lammps() else { return };
    let src = root().join("reference/lammps/lubricate_frozen");
    let mut dirs = Vec::new();
    for who in ["lammps", "sable"] {
        let dir = fresh_dir(&format!("live-lubricate-frozen-{who}"));
        for f in ["in.lubricate_frozen", "vibpile.data"] {
            std::fs::copy(src.join(f), dir.join(f)).unwrap();
        }
        let bin = if who == "lammps" {
            lmp.clone()
        } else {
            std::path::PathBuf::from(env!("CARGO_BIN_EXE_sable"))
        };
        let o = Command::new(bin)
            .args([
                "-in",
                "in.lubricate_frozen",
                "-var",
                "nper",
                "2",
                "-log",
                "log.lammps",
            ])
            .env("OMP_NUM_THREADS", "1")
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{who}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        dirs.push(dir);
    }
    let read = |d: &std::path::Path| {
        sable::io::dump_read::read_custom(d.join("vib.dump").to_str().unwrap()).unwrap()
    };
    let (fl, fs) = (read(&dirs[0]), read(&dirs[1]));
    assert_eq!(fl.len(), 3, "frames at periods 0, 1, 2");
    let d = compare_frames(&fl, &fs, &["x", "y", "z", "vx", "vy", "vz"]);
    assert!(d.worst_rel < 1e-9, "{} ({})", d.worst_rel, d.where_);
    // the floor did shake the pile: the grains moved
    let z0 = fs[0].col("z").unwrap();
    let moved = fs[0]
        .rows
        .iter()
        .zip(&fs[2].rows)
        .map(|(a, b)| (a[z0] - b[z0]).abs())
        .fold(0.0, f64::max);
    assert!(moved > 0.5, "largest vertical displacement {moved}");
}

const GEOM_COLUMNS: [&str; 12] = [
    "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz",
];

/// Run a deck of tests/live (for sable with `sable_edit` applied) on both, compare every frame
/// `prefix*.dump` up to step `upto` (the same atoms, each column within `tol` of its scale;
/// `beads` at the end) and give sable's frames for the deck's own checks.
fn region_wall_case(
    deck: &str,
    prefix: &str,
    frames: usize,
    beads: usize,
    tol: f64,
    upto: i64,
    sable_edit: &dyn Fn(&str) -> String,
) -> Option<Vec<sable::io::dump_read::Frame>> {
    let text = std::fs::read_to_string(root().join("tests/live").join(deck)).unwrap();
    let (l, s) = both_decks(deck.trim_end_matches(".in"), &text, &sable_edit(&text), &[])?;
    assert!(
        l.ok && s.ok,
        "{deck}: {}\n{}\n{}",
        l.stderr,
        s.stdout,
        s.stderr
    );
    let (fl, fs) = (dump_frames(&l.dir, prefix), dump_frames(&s.dir, prefix));
    assert_eq!(fl.len(), frames, "{deck}: frames");
    assert_eq!(fs.len(), frames, "{deck}: sable's frames");
    // the same atoms in every frame: the pours inserted the same beads
    let early = |f: &[sable::io::dump_read::Frame]| -> Vec<sable::io::dump_read::Frame> {
        f.iter().filter(|f| f.step <= upto).cloned().collect()
    };
    let d = compare_frames(&early(&fl), &early(&fs), &GEOM_COLUMNS);
    eprintln!(
        "{deck}: worst relative difference {:.3e} ({})",
        d.worst_rel, d.where_
    );
    assert!(d.worst_rel < tol, "{deck}: {} ({})", d.worst_rel, d.where_);
    let last = fs.last().unwrap();
    assert_eq!(last.rows.len(), beads, "{deck}: beads at the end");
    Some(fs)
}

/// Over all frames: beads whose distance to the z axis is within their radius of `r`, and those
/// of them also within their radius of the floor z = `floor`.
fn touching_cylinder(frames: &[sable::io::dump_read::Frame], r: f64, floor: f64) -> (usize, usize) {
    let (mut side, mut rim) = (0, 0);
    for f in frames {
        let k = |c: &str| f.col(c).unwrap();
        let (kr, kx, ky, kz) = (k("radius"), k("x"), k("y"), k("z"));
        for row in &f.rows {
            let rxy = row[kx].hypot(row[ky]);
            if (r - rxy).abs() < row[kr] {
                side += 1;
                if row[kz] - floor < row[kr] {
                    rim += 1;
                }
            }
        }
    }
    (side, rim)
}

#[test]
fn pour_into_a_cylinder_region_inside_a_region_cup_as_lammps() {
    // fix pour into a z cylinder region (LAMMPS's random draws for a disc), the side of an
    // open-ended cylinder region as wall (fix wall/gran/region, 2025 hooke/history) and a
    // zplane floor: byte-identical dumps to step 6500; from then on a bead-bead contact sum
    // differs from LAMMPS in its last bit (as in the plane-walled pour, where the first such
    // bit appears at step 6752) and the pile's chaos grows it: 1.2e-11 at step 7500
    let Some(fs) = region_wall_case("pour_cylinder.in", "cyl.", 16, 142, 1e-9, 7500, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (side, _) = touching_cylinder(&fs, 3.0, 0.0);
    assert!(side > 20, "the cup's side was touched {side} times");
}

#[test]
fn cup_with_a_floor_two_contacts_per_bead_hertz_as_lammps() {
    // a cylinder region open at the top: beads rolling and sliding around the rim touch the
    // side and the bottom cap at once (two contacts, each with its history: the floor's comes
    // first, then the side's, which LAMMPS's update_contacts keys by face); hertz/history's
    // curved wall (R_eff = R rwall / (R + rwall), rwall = -2 R_cup): byte-identical dumps
    let Some(fs) = region_wall_case("cup_hertz.in", "cup.", 25, 7, 1e-12, 6000, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (side, rim) = touching_cylinder(&fs, 3.0, 0.0);
    assert!(rim > 20, "side {side}, rim {rim}");
}

#[test]
fn box_and_post_region_walls_granular_model_as_lammps() {
    // a side in block (floor and four sides; edges and corners: two or three contacts) and a
    // side out cylinder (its convex side, rwall = +2 R, and its flat top) as walls, the LAMMPS
    // 2025 granular Hertz model with friction; first bead-bead bit at step 4701, 1.3e-10 at 7500
    let Some(fs) = region_wall_case("box_post.in", "box.", 16, 150, 1e-9, 7500, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (post, _) = touching_cylinder(&fs, 1.0, 0.0);
    assert!(post > 0, "nothing touched the post");
}

#[test]
fn zcylinder_wall_wiggling_along_z_as_lammps() {
    // fix wall/gran hertz/history zcylinder 3 wiggle z: contact normal from the axis, rwall =
    // -2 R inside, the wall's velocity along z (its position does not move); byte-identical
    // to step 6500, 3.6e-11 at step 8000
    let Some(fs) = region_wall_case("zcylinder_wiggle.in", "zcyl.", 17, 142, 1e-9, 8000, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (side, _) = touching_cylinder(&fs, 3.0, 0.0);
    assert!(side > 20, "the cylinder was touched {side} times");
}

/// Run a moving-region deck of tests/live on both: the thermo tables equal to every printed
/// digit, and every dump `prefix*.dump` (`frames` of them) byte-identical to LAMMPS's. Gives
/// sable's run and its frames.
fn moving_region_case(
    deck: &str,
    prefix: &str,
    frames: usize,
) -> Option<(Run, Vec<sable::io::dump_read::Frame>)> {
    let text = std::fs::read_to_string(root().join("tests/live").join(deck)).unwrap();
    let (l, s) = both(deck.trim_end_matches(".in"), &text, &[])?;
    assert!(
        l.ok && s.ok,
        "{deck}: {}\n{}\n{}",
        l.stderr,
        s.stdout,
        s.stderr
    );
    let (tl, ts) = (screen_lines(&l.stdout), screen_lines(&s.stdout));
    assert!(tl.len() > 40, "{deck}: {} thermo lines", tl.len());
    assert_eq!(tl, ts, "{deck}: thermo");
    let mut names: Vec<String> = std::fs::read_dir(&l.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with(prefix) && n.ends_with(".dump"))
        .collect();
    names.sort();
    assert_eq!(names.len(), frames, "{deck}: LAMMPS's dumps");
    for n in &names {
        let a = std::fs::read_to_string(l.dir.join(n)).unwrap();
        let b = std::fs::read_to_string(s.dir.join(n))
            .unwrap_or_else(|_| panic!("{deck}: sable wrote no {n}"));
        assert_same_text(&a, &b, n, "LAMMPS", "sable");
    }
    let fs = dump_frames(&s.dir, prefix);
    Some((s, fs))
}

/// The largest |value| of column `c` over the frames.
fn max_abs(frames: &[sable::io::dump_read::Frame], c: &str) -> f64 {
    frames
        .iter()
        .flat_map(|f| {
            let k = f.col(c).unwrap();
            f.rows.iter().map(move |r| r[k].abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn rotating_region_wall_hooke_history_as_lammps() {
    // a block container swinging about z (region rotate v_theta), continued into a second run,
    // then deleted and defined again rotating about 1 1 1: LAMMPS's wall velocity at each
    // contact point (Region::set_velocity, velocity_contact), its history by face: thermo
    // equal, dumps byte-identical over all 2500 steps
    let Some((s, fs)) = moving_region_case("region_rotate.in", "rot.", 26) else {
        return;
    };
    // the tilted rotation spins the beads about x
    assert!(
        max_abs(&fs, "omegax") > 0.1,
        "omegax {}",
        max_abs(&fs, "omegax")
    );
    assert!(
        s.stdout
            .contains("WARNING: Region properties for region container changed between runs, resetting its motion"),
        "{}",
        s.stdout
    );
}

#[test]
fn sliding_and_turning_region_wall_hooke_as_lammps() {
    // a block container sliding along x (region move v_xm NULL NULL) under a hooke wall (no
    // history), then defined again moving in x and y and rotating about z (the rotation point
    // moves with it): thermo equal, dumps byte-identical over all 2000 steps
    let Some((_, fs)) = moving_region_case("region_move.in", "mov.", 21) else {
        return;
    };
    assert!(max_abs(&fs, "vx") > 0.3, "vx {}", max_abs(&fs, "vx"));
}

#[test]
fn funnel_of_an_open_cone_over_a_plug_as_lammps() {
    // a union of a cone open at both ends and a cylinder open at its top (the plug) as one
    // hertz/history wall: beads slide down the cone's side, through its opening, onto the plug;
    // the plug defined again open and the beads fall out: thermo equal, the 25 dumps
    // byte-identical over the 6000 steps
    let Some((_, fs)) = moving_region_case("region_cone_wall.in", "fun.", 25) else {
        return;
    };
    let at = |step: i64| fs.iter().find(|f| f.step == step).unwrap();
    // at step 4000 every bead is in the plugged cylinder (radius 1.2, z 0 to 3), six of them
    // on its floor (their radius, 0.35, above it)
    let f = at(4000);
    let (x, y, z) = (
        f.col("x").unwrap(),
        f.col("y").unwrap(),
        f.col("z").unwrap(),
    );
    assert_eq!(f.rows.len(), 12);
    assert!(
        f.rows
            .iter()
            .all(|r| r[z] > 0.3 && r[z] < 3.0 && r[x].hypot(r[y]) < 1.2),
        "in the plug"
    );
    assert_eq!(f.rows.iter().filter(|r| r[z] < 0.4).count(), 6);
    // and at step 6000 all have left through the open bottom
    assert_eq!(at(6000).rows.len(), 0);
}

#[test]
fn mixer_of_turning_paddles_in_an_intersect_as_lammps() {
    // an intersect of a cylinder and two turning blocks side out (the paddles of
    // in.granregion.mixer) as one hertz/history wall: the paddles' faces push the beads round;
    // thermo equal, the 21 dumps byte-identical over 5000 steps
    let Some((_, fs)) = moving_region_case("region_mixer.in", "fun.", 21) else {
        return;
    };
    // the paddles set the beads on the floor moving (they start at rest)
    assert!(max_abs(&fs, "vx") > 0.5, "vx {}", max_abs(&fs, "vx"));
}

#[test]
fn cone_block_and_intersect_faces_as_lammps() {
    // walls of cones along x, y and z (inside, ends closed; outside), of blocks with an open
    // face (inside and outside: the nearest of the closed faces) and of an intersect seen from
    // outside, each on its own beads: thermo equal (lost atoms too), the 17 dumps
    // byte-identical over 4000 steps
    let Some((_, fs)) = moving_region_case("region_cone_faces.in", "fun.", 17) else {
        return;
    };
    // bead 4 rolled into the y cone's cap, which LAMMPS pushes along z (region_cone.cpp)
    let f = fs.iter().find(|f| f.step == 1000).unwrap();
    let (id, vz) = (f.col("id").unwrap(), f.col("vz").unwrap());
    let b4 = f.rows.iter().find(|r| r[id] == 4.0).unwrap();
    assert!(b4[vz] > 0.5, "bead 4 vz {}", b4[vz]);
    // three beads leave the box (thermo_modify lost ignore), as in LAMMPS
    assert_eq!(fs.last().unwrap().rows.len(), 9);
}

#[test]
fn change_box_as_lammps() {
    // tests/live/change_box.in: final/delta (lattice and box units), scale, volume by one and
    // two dimensions, set and remap of a group, faces made s, m, f and periodic again, ortho:
    // the box lines printed after each change, the image-flag warning and the five data files
    // (after their comment line) as LAMMPS's
    let deck = std::fs::read_to_string(root().join("tests/live/change_box.in")).unwrap();
    let Some((l, s)) = both("change-box", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}", l.stdout, s.stderr);
    let boxes = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.contains("orthogonal box =") && !l.contains("using box units"))
            .map(|l| l.to_string())
            .chain(
                out.lines()
                    .filter(|l| l.starts_with("WARNING: Resetting image flags"))
                    .map(|l| l.split(" (").next().unwrap().to_string()),
            )
            .collect()
    };
    let (bl, bs) = (boxes(&l.stdout), boxes(&s.stdout));
    assert_eq!(bl.len(), 10, "{bl:?}");
    assert_eq!(bl, bs);
    for i in 1..=5 {
        let body = |r: &Run| -> Vec<String> {
            std::fs::read_to_string(r.dir.join(format!("cb{i}.data")))
                .unwrap()
                .lines()
                .skip(1)
                .map(|x| x.to_string())
                .collect()
        };
        assert_eq!(body(&s), body(&l), "cb{i}.data");
    }
}

#[test]
fn group_forms_as_lammps() {
    // tests/live/group_forms.in: id and type lists, ranges with a step, comparisons, a region,
    // an atom-style variable, clear, delete again, subtract/union/intersect: every "N atoms in
    // group" line as LAMMPS's
    let deck = std::fs::read_to_string(root().join("tests/live/group_forms.in")).unwrap();
    let Some((l, s)) = both("group-forms", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}", l.stdout, s.stderr);
    let counts = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|l| l.contains("atoms in group"))
            .map(|l| l.trim().to_string())
            .collect()
    };
    let (cl, cs) = (counts(&l.stdout), counts(&s.stdout));
    assert_eq!(cl.len(), 16, "{cl:?}");
    assert_eq!(cl, cs);
}

/// Over all frames of the `region_flat_faces.in` bin (x, y in [-2.5, 2.5], floor z = 0): beads
/// within their radius of two faces, and of three (a corner).
fn in_edges_and_corners(frames: &[sable::io::dump_read::Frame]) -> (usize, usize) {
    let (mut edge, mut corner) = (0, 0);
    for f in frames {
        let k = |c: &str| f.col(c).unwrap();
        for row in &f.rows {
            let r = row[k("radius")];
            let near = [
                2.5 - row[k("x")].abs() < r,
                2.5 - row[k("y")].abs() < r,
                row[k("z")] < r,
            ];
            let n = near.iter().filter(|&&b| b).count();
            edge += usize::from(n >= 2);
            corner += usize::from(n == 3);
        }
    }
    (edge, corner)
}

#[test]
fn block_region_wall_edges_and_corners_as_lammps() {
    // a side in block under a tilted gravity: beads slide along the sides into a corner, with
    // two and then three contacts (the floor's, then the sides' as they come: LAMMPS's slot
    // order, kept by sable), the 2025 granular hooke line: byte-identical dumps
    let Some(fs) = region_wall_case("region_flat_faces.in", "old.", 25, 5, 1e-13, 6000, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (edge, corner) = in_edges_and_corners(&fs);
    assert!(edge > 5 && corner > 0, "edges {edge}, corners {corner}");
}

#[test]
fn region_wall_in_2013_form_as_its_lammps_2025_line() {
    // sable runs the 2013 form (numbers right after wall/gran/region: the pair style's law, the
    // 2013 kernels, which take sqrt(r^2) where LAMMPS 2025 takes the region's r, and round in
    // another order), LAMMPS the 2025 line sable's note gives for it, on the deck of the test
    // above: the same law, 2.3e-16 at step 250, 3.2e-11 at step 5000 (until then compared);
    // at step 6000 the two laws part (0.13), one of them taking a slip the other does not
    let modern = "granular hooke 5200 50 tangential linear_history 1485.7142857142858 0 0.5 \
                  damping mass_velocity";
    let edit = |t: &str| {
        assert!(t.contains(modern));
        t.replace(modern, "5200 NULL 50 NULL 0.5 0")
    };
    let Some(fs) = region_wall_case("region_flat_faces.in", "old.", 25, 5, 1e-9, 5000, &edit)
    else {
        return;
    };
    let (edge, _) = in_edges_and_corners(&fs);
    assert!(edge > 5, "edges {edge}");
}

#[test]
fn region_cylinder_inside_as_lammps() {
    // group region on a grid of points, many on the surfaces: axes x, y, z, side out, an open
    // face, INF and EDGE ends, units lattice; the "N atoms in group" lines
    let deck = std::fs::read_to_string(root().join("tests/live/region_cylinder.in")).unwrap();
    let Some((l, s)) = both("region-cylinder", &deck, &["data.grid"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let groups = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|x| x.contains("atoms in group"))
            .map(|x| x.trim().to_string())
            .collect()
    };
    let (a, b) = (groups(&l.stdout), groups(&s.stdout));
    assert_eq!(a.len(), 6, "{}", l.stdout);
    assert_eq!(b, a);
}

#[test]
fn region_walls_along_x_and_y_as_lammps() {
    // a horizontal pipe (cylinder region along x, closed: side and caps) and a bar across its
    // bottom (side out cylinder along y), hertz/history: byte-identical dumps
    let Some(fs) = region_wall_case("pipe.in", "pipe.", 121, 5, 1e-12, 6000, &|t| t.to_string())
    else {
        return;
    };
    let (mut side, mut cap, mut bar) = (0, 0, 0);
    for f in &fs {
        let k = |c: &str| f.col(c).unwrap();
        for row in &f.rows {
            let (r, x, y, z) = (row[k("radius")], row[k("x")], row[k("y")], row[k("z")]);
            side += usize::from(2.0 - y.hypot(z) < r);
            cap += usize::from(4.0 - x.abs() < r);
            bar += usize::from((x - 0.5).hypot(z + 2.0) - 0.6 < r);
        }
    }
    assert!(
        side > 20 && cap > 0 && bar > 0,
        "side {side}, cap {cap}, bar {bar}"
    );
}

#[test]
fn zcylinder_wall_from_outside_as_lammps() {
    // beads rolling on the floor into a zcylinder post of radius 1 from outside (rwall = +2R)
    // and one bead inside it (-2R), the 2025 granular Hertz model: byte-identical dumps
    let Some(fs) = region_wall_case("zcylinder_post.in", "post.", 101, 5, 1e-12, 5000, &|t| {
        t.to_string()
    }) else {
        return;
    };
    let (mut outside, mut inside) = (0, 0);
    for f in &fs {
        let k = |c: &str| f.col(c).unwrap();
        for row in &f.rows {
            let (r, rxy) = (row[k("radius")], row[k("x")].hypot(row[k("y")]));
            outside += usize::from(rxy > 1.0 && rxy - 1.0 < r);
            inside += usize::from(rxy < 1.0 && 1.0 - rxy < r);
        }
    }
    assert!(
        outside > 0 && inside > 0,
        "outside {outside}, inside {inside}"
    );
}

#[test]
fn torques_read_through_computes_under_lubricate_as_lammps() {
    // tests/decks/torque_readers.in: gran/hooke/history and pair lubricate, fix nve (nothing
    // integrates rotation), the torques read only through compute property/atom (a dump, compute
    // reduce in thermo and in fix ave/time, an atom-style variable): the torques are computed
    // and agree with LAMMPS's to 1e-9 of each column's largest value (issue 17, point 1)
    let deck = std::fs::read_to_string(root().join("tests/decks/torque_readers.in")).unwrap();
    let Some((l, s)) = both("torque-readers", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let frames = |dir: &std::path::Path| {
        (0..=100)
            .step_by(20)
            .map(|k| {
                sable::io::dump_read::read_custom(
                    dir.join(format!("tq.{k}.dump")).to_str().unwrap(),
                )
                .unwrap()
                .remove(0)
            })
            .collect::<Vec<_>>()
    };
    let (fl, fs) = (frames(&l.dir), frames(&s.dir));
    let diff = compare_frames(&fl, &fs, &["c_tq[1]", "c_tq[2]", "c_tq[3]", "v_tqa"]);
    assert_eq!(diff.frames, 6);
    assert!(
        diff.worst_rel < 1e-9,
        "{} ({})",
        diff.worst_rel,
        diff.where_
    );
    let k = fs[5].col("v_tqa").unwrap();
    assert!(
        fs[5].rows.iter().any(|r| r[k] > 0.1),
        "the torques are not trivial"
    );
    let thermo = |t: &str| -> Vec<Vec<f64>> {
        screen_lines(t)
            .iter()
            .filter(|l| l.split_whitespace().all(|w| w.parse::<f64>().is_ok()))
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .collect()
    };
    let (tl, ts) = (thermo(&l.stdout), thermo(&s.stdout));
    assert_eq!(tl.len(), 6, "{}", l.stdout);
    assert_eq!(tl.len(), ts.len());
    for c in 1..tl[0].len() {
        let scale = tl.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        for (a, b) in tl.iter().zip(&ts) {
            assert!(
                (a[c] - b[c]).abs() <= 1e-9 * scale,
                "thermo column {c}: {} against {}",
                a[c],
                b[c]
            );
        }
    }
}

#[test]
fn torques_read_by_fix_move_and_after_the_run_as_lammps() {
    // tests/decks/torque_move.in: fix nve, the torques of a colliding pair read by a fix move
    // variable in the middle of each step (it moves a third bead) and, after the run, by
    // write_dump and print: the same numbers as LAMMPS, to 1e-12 of each column's largest value
    // (issue 17, point 1: sable once gave zeros there)
    let deck = std::fs::read_to_string(root().join("tests/decks/torque_move.in")).unwrap();
    let Some((l, s)) = both("torque-move", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let read = |dir: &std::path::Path, f: &str| {
        sable::io::dump_read::read_custom(dir.join(f).to_str().unwrap()).unwrap()
    };
    let d = compare_frames(
        &read(&l.dir, "after.dump"),
        &read(&s.dir, "after.dump"),
        &["tqz"],
    );
    assert!(
        d.frames == 1 && d.worst_rel < 1e-12,
        "{} ({})",
        d.worst_rel,
        d.where_
    );
    let (ml, ms) = (read(&l.dir, "mover.dump"), read(&s.dir, "mover.dump"));
    assert_eq!(ml.len(), 31);
    let d = compare_frames(&ml, &ms, &["x"]);
    assert!(d.worst_rel < 1e-12, "{} ({})", d.worst_rel, d.where_);
    let x = ms.last().unwrap();
    assert!(
        (x.rows[0][x.col("x").unwrap()] - 3.0).abs() > 0.01,
        "the torques moved bead 3"
    );
    let line = |t: &str| {
        t.lines()
            .find(|l| l.starts_with("after the run"))
            .map(str::to_string)
            .unwrap_or_default()
    };
    assert_eq!(line(&l.stdout), line(&s.stdout));
    let printed: f64 = line(&s.stdout)
        .rsplit(' ')
        .next()
        .and_then(|w| w.parse().ok())
        .unwrap_or(0.0);
    assert!(printed.abs() > 1.0, "{}", line(&s.stdout));
}

#[test]
fn flow_down_a_periodic_chute_as_lammps() {
    // tests/decks/chute_periodic.in: gravity tilted along the periodic x axis does work for
    // 12,000 steps (the second run of LAMMPS's examples/pour does the same), which sable's old
    // energy guard took for an instability. Both codes run to the end; the kinetic energy
    // agrees to the printed digits (1e-7) while the flow is laminar (up to step 5,000), then the
    // trajectories part at round-off and it agrees to 3 % (measured: 1.9 % at step 12,000)
    let deck = std::fs::read_to_string(root().join("tests/decks/chute_periodic.in")).unwrap();
    let Some((l, s)) = both("chute-periodic", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let rows = |t: &str| -> Vec<Vec<f64>> {
        screen_lines(t)
            .iter()
            .filter(|l| l.split_whitespace().all(|w| w.parse::<f64>().is_ok()))
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .collect()
    };
    let (rl, rs) = (rows(&l.stdout), rows(&s.stdout));
    assert_eq!(rl.len(), 13, "{}", l.stdout);
    assert_eq!(rl.len(), rs.len());
    for (a, b) in rl.iter().zip(&rs) {
        assert_eq!(a[0], b[0]);
        let rel = (a[2] - b[2]).abs() / a[2];
        let tol = if a[0] <= 5000.0 { 1e-7 } else { 0.03 };
        assert!(
            rel <= tol,
            "step {}: ke {} against LAMMPS {}",
            a[0],
            b[2],
            a[2]
        );
    }
    assert!(rl.last().unwrap()[2] > 10.0 * rl[0][2], "gravity did work");
}

/// processors, comm_style, balance and fix balance on one process: the thermo table (with fix
/// balance's scalar and vector), balance's lines and the `out` file as LAMMPS's; with newton on,
/// LAMMPS's tiled communication stops the run at its first rebuild, and sable at the same row.
#[test]
fn decomposition_commands_as_lammps() {
    let deck = std::fs::read_to_string(root().join("tests/live/parallel.in")).unwrap();
    let Some((l, s)) = both("parallel", &deck, &[]) else {
        return;
    };
    assert!(
        l.ok && s.ok,
        "sable\n{}\n{}\nLAMMPS\n{}\n{}",
        s.stdout,
        s.stderr,
        l.stdout,
        l.stderr
    );
    let table = |o: &str| -> Vec<String> {
        screen_lines(o)
            .into_iter()
            .filter(|l| {
                !l.starts_with("Loop") && !l.starts_with("ERROR") && !l.starts_with("Last input")
            })
            .collect()
    };
    assert_eq!(table(&s.stdout), table(&l.stdout));
    assert!(table(&s.stdout).len() > 10);
    // balance's lines on one process, the time left out
    let stats = |o: &str| -> Vec<String> {
        o.lines()
            .filter(|l| {
                l.starts_with("Balancing")
                    || l.starts_with("  iteration")
                    || l.starts_with("  initial/final")
                    || l.contains(" cuts:")
                    || l.starts_with(" rebalancing time:")
            })
            .map(|l| {
                if l.starts_with(" rebalancing") {
                    "time".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect()
    };
    assert_eq!(stats(&s.stdout), stats(&l.stdout));
    let out = |r: &Run| std::fs::read_to_string(r.dir.join("balance.txt")).unwrap();
    assert_eq!(out(&s), out(&l));
    assert!(out(&s).matches("ITEM: CUBES").count() > 10);

    let on = deck
        .replace("newton off\n", "")
        .replace("thermo 250", "thermo 10");
    let Some((l, s)) = both("parallel-newton-on", &on, &[]) else {
        return;
    };
    // LAMMPS stops at its first neighbor rebuild; sable, with no ghost atoms to communicate,
    // goes on and says where LAMMPS would have stopped: the rows LAMMPS printed are sable's first
    assert!(!l.ok, "{}", l.stdout);
    assert!(s.ok, "{}\n{}", s.stdout, s.stderr);
    let (ts, tl) = (table(&s.stdout), table(&l.stdout));
    assert!(tl.len() > 1 && ts.len() > tl.len(), "{tl:?}\n{ts:?}");
    assert_eq!(ts[..tl.len()], tl[..]);
    let said = |r: &Run| {
        format!("{}{}", r.stdout, r.stderr)
            .contains("Reverse comm fix variable not yet supported by CommTiled")
    };
    assert!(said(&l) && said(&s), "{}\n{}", s.stdout, s.stderr);
}

#[test]
fn pour_2d_discs_as_lammps() {
    // dimension 2: fix pour's 2d form (vel vxlo vxhi vy, beads dropped along -y at z = 0),
    // gravity spherical 0 -180 (its x part is sin(pi) ~ 1e-16, as LAMMPS's), nve/sphere disc,
    // enforce2d, wall/gran planes; thermo with temp/sphere's 2d dof and the 2d pressure. The
    // thermo rows equal LAMMPS's to 15 digits through step 8000 of 10000, dumps within 1e-9
    // (byte-identical through step 6000); then the pile's chaos parts them (1e-14 at 8500)
    let text = std::fs::read_to_string(root().join("tests/live/pour_2d.in")).unwrap();
    let Some((l, s)) = both("pour-2d", &text, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let rows = |out: &str| -> Vec<String> {
        screen_lines(out)
            .into_iter()
            .filter(|r| {
                r.split_whitespace()
                    .next()
                    .and_then(|w| w.parse::<i64>().ok())
                    .is_some_and(|n| n <= 8000)
            })
            .collect()
    };
    let (a, b) = (rows(&l.stdout), rows(&s.stdout));
    assert_eq!(a.len(), 17, "{a:?}");
    assert_eq!(b, a);
    let (fl, fs) = (dump_frames(&l.dir, "p2d."), dump_frames(&s.dir, "p2d."));
    assert_eq!((fl.len(), fs.len()), (21, 21));
    let early = |f: &[sable::io::dump_read::Frame]| -> Vec<sable::io::dump_read::Frame> {
        f.iter().filter(|f| f.step <= 8000).cloned().collect()
    };
    let d = compare_frames(&early(&fl), &early(&fs), &GEOM_COLUMNS);
    assert!(d.worst_rel < 1e-9, "{} ({})", d.worst_rel, d.where_);
    assert_eq!(fs.last().unwrap().rows.len(), 300);
    // in the plane: z, vz and the in-plane spins stay 0; the discs spin about z
    for c in ["z", "vz", "omegax", "omegay", "fz"] {
        assert_eq!(max_abs(&fs, c), 0.0, "{c}");
    }
    assert!(
        max_abs(&fs, "omegaz") > 0.1,
        "omegaz {}",
        max_abs(&fs, "omegaz")
    );
}

#[test]
fn setup_2d_commands_as_lammps() {
    // 2d set-up: a hex lattice fills only the z = 0 plane of cells (LAMMPS add_lattice: klo =
    // khi = 0), create_atoms random puts discs on the mid-plane, velocity create keeps vz = 0
    // and scales with 2N - 2 degrees of freedom; then a periodic hertz/history run with the 2d
    // pressure. Step 0 is equal to every printed digit; the run's periodic contacts are
    // evaluated once by sable and twice by LAMMPS (newton off), which parts the last bits, so
    // the rows agree to 1e-12 and the final atoms (by id) to 1e-9
    let text = std::fs::read_to_string(root().join("tests/live/setup_2d.in")).unwrap();
    let Some((l, s)) = both("setup-2d", &text, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let rows = |out: &str| -> Vec<Vec<f64>> {
        screen_lines(out)
            .iter()
            .filter_map(|r| {
                let v: Vec<f64> = r
                    .split_whitespace()
                    .filter_map(|w| w.parse().ok())
                    .collect();
                (v.len() == 6).then_some(v)
            })
            .collect()
    };
    let (a, b) = (rows(&l.stdout), rows(&s.stdout));
    assert_eq!(a.len(), 11, "{}", l.stdout);
    assert_eq!(a[0], b[0], "step 0");
    assert_eq!(a[0][1], 92.0, "72 lattice sites and 20 random discs");
    for (x, y) in a.iter().zip(&b) {
        for (p, q) in x.iter().zip(y) {
            assert!((p - q).abs() <= 1e-12 * p.abs().max(1.0), "{x:?}\n{y:?}");
        }
    }
    let atoms = |r: &Run| -> Vec<Vec<f64>> {
        let t = std::fs::read_to_string(r.dir.join("out.data")).unwrap();
        let mut v: Vec<Vec<f64>> = t
            .split("Atoms # sphere")
            .nth(1)
            .unwrap()
            .split("Velocities")
            .next()
            .unwrap()
            .lines()
            .filter_map(|l| {
                let w: Vec<f64> = l
                    .split_whitespace()
                    .filter_map(|w| w.parse().ok())
                    .collect();
                (w.len() == 10).then_some(w)
            })
            .collect();
        v.sort_by(|p, q| p[0].total_cmp(&q[0]));
        v
    };
    let (da, db) = (atoms(&l), atoms(&s));
    assert_eq!(da.len(), 92);
    for (x, y) in da.iter().zip(&db) {
        // id type diameter density x y z ix iy iz; z = 0 on the plane
        assert_eq!(x[6], 0.0);
        assert_eq!(
            (x[0], x[1], x[2], x[7], x[8], x[9]),
            (y[0], y[1], y[2], y[7], y[8], y[9])
        );
        for k in 3..7 {
            assert!((x[k] - y[k]).abs() < 1e-9, "{x:?}\n{y:?}");
        }
    }
}

/// The thermo rows (lines starting with a step number) of a screen output.
fn thermo_rows(out: &str) -> Vec<String> {
    screen_lines(out)
        .into_iter()
        .filter(|r| {
            r.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<i64>().is_ok())
        })
        .collect()
}

#[test]
fn rigid_bodies_poured_2d_as_lammps() {
    // 2d: L-shaped bodies of five discs of two sizes and masses (molecule file of sable's own),
    // poured with fix pour mol ... rigid (rotation about z, each atom tested for overlap),
    // integrated by fix rigid/small molecule mol (body mass in the hertz/history contacts and
    // walls, the spheres' spin from the body, its 2d hook), thermo ke from temp/sphere less
    // the bodies' constraints; a second run sets the bodies up again from their atoms. Every
    // thermo row (15 digits) of both runs and every dump file (15 digits, 11 frames through step
    // 5000) are the bytes of LAMMPS's
    let text = std::fs::read_to_string(root().join("tests/live/rigid_2d.in")).unwrap();
    let Some((l, s)) = both("rigid-2d", &text, &["ell2d.mol"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let (a, b) = (thermo_rows(&l.stdout), thermo_rows(&s.stdout));
    assert_eq!(a.len(), 17 + 5, "{a:?}");
    assert_eq!(b, a);
    let names = files_of(&l, |n| n.starts_with("r2d.") && n.ends_with(".dump"));
    assert_eq!(names.len(), 11);
    assert_same_files(&l, &s, &names);
    // the bodies were poured: 3 events of 7 bodies of 5 atoms
    assert!(
        a.last().unwrap().split_whitespace().nth(1) == Some("105"),
        "{a:?}"
    );
    // the summary lines of the template and the fix, as LAMMPS prints them
    for line in [
        "  5 atoms with max type 2",
        "  0 rigid bodies with 0 atoms",
        "  2.2825424 = max distance from body owner to body atom",
    ] {
        assert!(l.stdout.contains(line), "LAMMPS: {line}\n{}", l.stdout);
        assert!(s.stdout.contains(line), "sable: {line}\n{}", s.stdout);
    }
}

#[test]
fn rigid_bodies_poured_3d_as_lammps() {
    // 3d: bodies of four spheres out of a plane, poured with random 3d rotations onto a
    // hooke/history floor between side walls, fix rigid/small molecule mol, temp/sphere less 6
    // per body kept; a second run sets them up again (reinit), then a new fix rigid/small makes
    // the bodies again from the molecule IDs (owners by bounding-box center). Every thermo row
    // (15 digits) of the three runs and every dump file (13 frames through step 6000) are the
    // bytes of LAMMPS's
    let text = std::fs::read_to_string(root().join("tests/live/rigid_3d.in")).unwrap();
    let Some((l, s)) = both("rigid-3d", &text, &["bent3d.mol"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let (a, b) = (thermo_rows(&l.stdout), thermo_rows(&s.stdout));
    assert_eq!(a.len(), 17 + 5 + 5, "{a:?}");
    assert_eq!(b, a);
    let names = files_of(&l, |n| n.starts_with("r3d.") && n.ends_with(".dump"));
    assert_eq!(names.len(), 13);
    assert_same_files(&l, &s, &names);
    for line in [
        "  12 rigid bodies with 48 atoms",
        "  1.3453624 = max distance from body owner to body atom",
    ] {
        assert!(l.stdout.contains(line), "LAMMPS: {line}");
        assert!(s.stdout.contains(line), "sable: {line}");
    }
}

#[test]
fn pour_2d_molecules_rigid_as_lammps() {
    // what LAMMPS's examples/pour/in.pour.2d.molecule does, in a deck of sable's own (its own
    // box, molecule, seed and stiffness): zigzag bodies of five discs poured in 2d with fix
    // pour mol ... rigid, rigid/small, hertz/history pair and walls, enforce2d, temp/sphere
    // with the bodies' degrees of freedom removed; 6000 steps: thermo rows at 15 digits equal
    // LAMMPS's
    let deck =
        "dimension 2\natom_style sphere\natom_modify map array\nboundary f fm p\nnewton off\n\
        comm_modify vel yes cutoff 2.5\nfix prop all property/atom mol ghost yes\n\
        region reg block 0 80 0 40 -0.5 0.5 units box\ncreate_box 1 reg\nneighbor 0.2 bin\n\
        neigh_modify delay 0\npair_style gran/hertz/history 3000.0 NULL 80.0 NULL 0.4 1\n\
        pair_coeff * *\ntimestep 0.001\nfix 2 all gravity 1.0 spherical 0.0 -180.0\n\
        fix xwalls all wall/gran hertz/history 3000.0 NULL 80.0 NULL 0 1 xplane 0 80\n\
        fix ywalls all wall/gran hertz/history 3000.0 NULL 80.0 NULL 0 1 yplane 0 NULL\n\
        molecule zig zigzag.mol\nfix 3 all rigid/small molecule mol zig\n\
        region slab block 3.0 77.0 24 29.5 -0.5 0.5 units box\n\
        fix ins all pour 300 0 8675309 vol 0.7 10 region slab mol zig rigid 3\n\
        fix 4 all enforce2d\ncompute 1 all erotate/sphere\ncompute Tsphere all temp/sphere\n\
        thermo_style custom step atoms ke c_1 vol\n\
        thermo_modify lost ignore norm no temp Tsphere format float %.15g\n\
        compute_modify Tsphere dynamic/dof yes\nthermo 500\nrun 6000\n";
    let Some((l, s)) = both("pour-2d-molecule", deck, &["zigzag.mol"]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let (a, b) = (thermo_rows(&l.stdout), thermo_rows(&s.stdout));
    assert_eq!(a.len(), 13, "{a:?}");
    assert_eq!(b, a);
}

#[test]
fn drum_of_cylinder_and_planes_as_lammps() {
    // tests/live/drum_planes.in: a cylinder and two plane walls (granular hertz/material and
    // the classic hertz/history) turning about the drum's axis: thermo equal, dumps
    // byte-identical over all 4500 steps
    let Some((_, fs)) = moving_region_case("drum_planes.in", "drum.", 10) else {
        return;
    };
    assert!(max_abs(&fs, "vx") > 0.2, "vx {}", max_abs(&fs, "vx"));
}

#[test]
fn sphere_walls_as_lammps() {
    // tests/live/sphere_walls.in: a sliding, turning bowl (sphere side in, hooke/history), a
    // ball seen from outside (granular) in a cage (sphere side in, hertz/history): thermo
    // equal, dumps byte-identical over 3000 steps
    let Some((_, fs)) = moving_region_case("sphere_walls.in", "sph.", 7) else {
        return;
    };
    assert!(max_abs(&fs, "vx") > 0.1, "vx {}", max_abs(&fs, "vx"));
}

#[test]
fn dynamic_groups_as_lammps() {
    // tests/live/dynamic_group.in: a group by region updated every step and pushed by a fix
    // addforce, one by an atom-style variable every 7 steps, delete_atoms of each between runs,
    // group static, group molecule and include molecule: the group lines and every thermo row
    let deck = std::fs::read_to_string(root().join("tests/live/dynamic_group.in")).unwrap();
    let Some((l, s)) = both("dynamic-group", &deck, &[]) else {
        return;
    };
    assert!(l.ok && s.ok, "{}\n{}\n{}", l.stderr, s.stdout, s.stderr);
    let lines = |out: &str| -> Vec<String> {
        out.lines()
            .filter(|x| x.contains("atoms in group") || x.starts_with("Deleted"))
            .map(|x| x.to_string())
            .collect()
    };
    assert_eq!(lines(&l.stdout), lines(&s.stdout));
    assert_eq!(lines(&l.stdout).len(), 6, "{}", l.stdout);
    let (tl, ts) = (thermo_rows(&l.stdout), thermo_rows(&s.stdout));
    assert!(tl.len() > 30, "{} rows", tl.len());
    assert_eq!(tl, ts);
    // the slab's group filled and emptied, the variable's group thinned between updates
    assert!(
        tl.iter().any(|r| r.split_whitespace().nth(3) == Some("98")),
        "{tl:?}"
    );
}
