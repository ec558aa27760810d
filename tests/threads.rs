//! Results do not depend on the number of threads, nor (beyond round-off) on how often the
//! neighbor list is rebuilt (issue 5, point 3).
//!
//! Threads: every parallel loop of the engine writes per-atom or per-pair slots and each atom
//! sums its pairs in list order (`engine::force`), so 1, 2 and 4 threads must give the same
//! bytes in a `%.17g` dump, step for step. The deck is large enough for every loop to be split
//! (2,000 beads, about 9,000 listed pairs: several chunks of each loop), with friction, spin,
//! a wiggling floor and per-atom stress.
//!
//! Skin: the skin changes which far pairs are listed, the order of the list and when it is
//! rebuilt, never which contacts are found; contact history must survive every rebuild. Skins
//! 0.2 and 0.5 on the same run must agree to round-off (the pile is shaken, so round-off
//! grows; 300 steps keep it far below the tolerance, while a lost history or a missed contact
//! shows at 1e-4 or more).

mod common;
use common::*;
use std::process::Command;

fn deck(skin: f64, sort: bool) -> String {
    format!(
        "units si\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\n\
         {}read_data pile.data\nneighbor {skin} bin\nneigh_modify delay 0\n\
         pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0\npair_coeff * *\n\
         timestep 0.001\nfix 1 all nve/sphere\nfix 2 all gravity 1 vector 0 0 -1\n\
         fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0 wiggle z 0.3 0.5\n\
         compute s all stress/atom NULL virial\n\
         thermo_style custom step atoms ke press\nthermo 100\n\
         thermo_modify norm no format float %.17g\n\
         dump d all custom 100 d.dump id x y z vx vy vz omegax omegay omegaz fx fy fz c_s[1] c_s[6]\n\
         dump_modify d sort id format float %.17g\nrun 300\n",
        if sort { "" } else { "atom_modify sort 0 0\n" }
    )
}

fn run(name: &str, text: &str, threads: usize) -> (String, String) {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("in.t"), text).unwrap();
    std::fs::copy(
        reference("make_pile").join("pile.data"),
        dir.join("pile.data"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.t", "-log", "log.lammps"])
        .env("OMP_NUM_THREADS", threads.to_string())
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{name}: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    assert!(
        log.contains(&format!("x {threads} OpenMP threads")),
        "{name}: the log should say {threads} threads:\n{log}"
    );
    (std::fs::read_to_string(dir.join("d.dump")).unwrap(), log)
}

#[test]
fn one_two_and_four_threads_give_the_same_bytes() {
    for sort in [false, true] {
        let text = deck(0.2, sort);
        let (one, _) = run(&format!("threads-1-{sort}"), &text, 1);
        assert!(one.lines().count() > 4 * 2000, "four frames of 2,000 beads");
        for n in [2, 4] {
            let (other, _) = run(&format!("threads-{n}-{sort}"), &text, n);
            assert_same_text(
                &one,
                &other,
                &format!("sort {sort}"),
                "1 thread",
                &format!("{n} threads"),
            );
        }
    }
}

/// The pile in a viscous fluid (`hybrid/overlay` with `lubricate`): the lubrication pairs run
/// on threads once more than 1,024 of them are inside the cutoff (here about 9,000), with the
/// per-atom stress and the pressure read, so that both virial paths run too.
fn lubricated_deck() -> String {
    let text = deck(0.2, true).replace(
        "pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0\npair_coeff * *\n",
        "pair_style hybrid/overlay gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 lubricate 1.0 1 1 1.05 1.5\n\
         pair_coeff * * gran/hooke/history\npair_coeff * * lubricate\n",
    );
    assert!(text.contains("lubricate 1.0"));
    text
}

#[test]
fn lubrication_on_one_and_two_threads_gives_the_same_bytes() {
    let text = lubricated_deck();
    let (one, log1) = run("threads-lub-1", &text, 1);
    assert!(one.lines().count() > 4 * 2000, "four frames of 2,000 beads");
    let (two, log2) = run("threads-lub-2", &text, 2);
    assert_same_text(&one, &two, "lubricated pile", "1 thread", "2 threads");
    // the pressure (the global virial, lubrication included) too
    let press = |log: &str| -> Vec<String> {
        log.lines()
            .filter(|l| {
                l.split_whitespace().count() == 4 && l.trim_start().starts_with(char::is_numeric)
            })
            .map(str::to_string)
            .collect()
    };
    assert_eq!(press(&log1).len(), 4, "{log1}");
    assert_eq!(press(&log1), press(&log2));
}

#[test]
fn skin_changes_rebuilds_not_physics() {
    let (a, la) = run("skin-0.2", &deck(0.2, true), 2);
    let (b, lb) = run("skin-0.5", &deck(0.5, true), 2);
    let builds = |log: &str| -> i64 {
        log.lines()
            .find_map(|l| l.strip_prefix("Neighbor list builds = "))
            .and_then(|v| v.trim().parse().ok())
            .unwrap()
    };
    assert!(
        builds(&la) > builds(&lb),
        "the larger skin should rebuild less often: {} vs {}",
        builds(&la),
        builds(&lb)
    );
    let dir = fresh_dir("skin-compare");
    std::fs::write(dir.join("a.dump"), a).unwrap();
    std::fs::write(dir.join("b.dump"), b).unwrap();
    let fa = sable::io::dump_read::read_custom(&dir.join("a.dump").to_string_lossy()).unwrap();
    let fb = sable::io::dump_read::read_custom(&dir.join("b.dump").to_string_lossy()).unwrap();
    let cols = [
        "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz",
    ];
    let d = compare_frames(&fa, &fb, &cols);
    assert_eq!(d.frames, 4);
    eprintln!(
        "skin 0.2 vs 0.5: largest relative difference {:.3e} at {}",
        d.worst_rel, d.where_
    );
    // round-off only: the sums run in another order (1e-16), amplified by the shaken pile's
    // contacts over 300 steps; a lost shear history or a missed contact gives 1e-4 or more
    assert!(
        d.worst_rel < 1e-8,
        "skin 0.2 and 0.5 differ by {:.3e} (relative to the column's scale) at {}",
        d.worst_rel,
        d.where_
    );
}
