//! Restart files: exact (2N steps = N, restart, a new process, N more: bit for bit, with
//! friction, after the wall has moved), refused when damaged, written when a run is stopped.

mod common;
use common::*;
use std::process::Command;

fn sable(dir: &std::path::Path, deck: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", deck, "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap()
}

fn setup(name: &str) -> std::path::PathBuf {
    let dir = fresh_dir(name);
    for f in ["walls.in", "pile.in", "straight.in", "second.in"] {
        std::fs::copy(root().join("tests/decks/restart").join(f), dir.join(f)).unwrap();
    }
    let o = sable(&dir, "pile.in");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir
}

#[test]
fn restart_is_exact_with_friction_and_a_moving_wall() {
    let dir = setup("restart-exact");
    let o = sable(&dir, "straight.in");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::rename(dir.join("final.dump"), dir.join("straight.dump")).unwrap();
    let o = sable(&dir, "second.in");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the wall goes on moving with its phase, and the wall and pair histories come back
    assert!(
        out.contains("the wall motion continues from the restart file"),
        "{out}"
    );
    assert!(
        out.contains("fix style: wall/gran, fix ID: zlower"),
        "{out}"
    );
    let a = std::fs::read(dir.join("straight.dump")).unwrap();
    let b = std::fs::read(dir.join("final.dump")).unwrap();
    let frames =
        sable::io::dump_read::read_custom(dir.join("final.dump").to_str().unwrap()).unwrap();
    assert!(frames[0].rows.len() >= 90, "{} beads", frames[0].rows.len());
    // the floor has moved (amplitude 0.5, period 2: 1.5 periods) and beads rotate
    let w = frames[0].col("omegax").unwrap();
    assert!(frames[0].rows.iter().any(|r| r[w].abs() > 1e-3));
    assert!(a == b, "the restarted run differs from the straight run");
}

#[test]
fn damaged_restart_files_are_refused() {
    let dir = setup("restart-damaged");
    let good = std::fs::read(dir.join("pile.restart")).unwrap();
    let deck = "read_restart bad.restart\n";
    std::fs::write(dir.join("in.bad"), deck).unwrap();
    // one flipped bit in the middle, and a truncated copy
    let mut flipped = good.clone();
    let k = good.len() / 2;
    flipped[k] ^= 0x10;
    for (what, bytes, expect) in [
        ("flipped", flipped, "checksum"),
        ("truncated", good[..good.len() - 100].to_vec(), "truncated"),
        (
            "not a restart",
            b"hello".to_vec(),
            "not a sable restart file",
        ),
    ] {
        std::fs::write(dir.join("bad.restart"), bytes).unwrap();
        let o = sable(&dir, "in.bad");
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{what}: {e}");
        assert!(
            e.contains(expect) && e.contains("bad.restart"),
            "{what}: {e}"
        );
    }
}

#[test]
fn a_signal_stops_the_run_with_a_restart_file_and_a_last_frame() {
    let dir = setup("restart-signal");
    std::fs::write(
        dir.join("long.in"),
        "read_restart pile.restart\ninclude walls.in\ndump d all custom 100000 frame.*.gz id x y z\nrun 100000000\n",
    )
    .unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "long.in", "-log", "none"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let o = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(
        e.contains("interrupted by a signal at the end of step"),
        "{e}"
    );
    // the restart file it names reads back, and the last frame it names exists
    let rst = e
        .split("restart file ")
        .nth(1)
        .unwrap()
        .split(';')
        .next()
        .unwrap()
        .trim()
        .to_string();
    let frame = e
        .split("last dump frames in ")
        .nth(1)
        .unwrap()
        .split(';')
        .next()
        .unwrap()
        .trim()
        .to_string();
    assert!(dir.join(&frame).exists(), "{frame}");
    let step: i64 = rst.split('.').nth(1).unwrap().parse().unwrap();
    std::fs::write(
        dir.join("resume.in"),
        format!("read_restart {rst}\ninclude walls.in\nrun 100\n"),
    )
    .unwrap();
    let o = sable(&dir, "resume.in");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("{} ", step + 100)));
    // no half-written file is left
    for e in std::fs::read_dir(&dir).unwrap() {
        assert!(!e.unwrap().file_name().to_string_lossy().ends_with(".part"));
    }
}

/// The forces of the cup of tests/live/cup_hertz.in (beads around the rim of a cylinder region
/// wall, each touching its side and its floor): they follow a box and its atoms, from the deck
/// or from a restart file.
const CUP_FORCES: &str = "neighbor 0.2 bin
neigh_modify delay 0
fix 1 all nve/sphere
fix 2 all gravity 1 vector 0 0 -1
region cup cylinder z 0 0 3.0 0.0 9 units box open 2
fix cupw all wall/gran/region hertz/history 5200 NULL 5.2 NULL 0.5 0 region cup
";

#[test]
fn restart_keeps_the_contact_history_of_a_region_wall() {
    let dir = fresh_dir("restart-region-wall");
    let live = std::fs::read_to_string(root().join("tests/live/cup_hertz.in")).unwrap();
    // the box, the beads and the pair style of the live deck
    let start: String = live
        .lines()
        .take_while(|l| !l.starts_with("neighbor"))
        .chain(
            live.lines()
                .filter(|l| l.starts_with("pair_") || l.starts_with("timestep")),
        )
        .map(|l| format!("{l}\n"))
        .collect();
    let end = "write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz fx fy fz modify sort id format float %.17g\n";
    let straight = format!("{start}{CUP_FORCES}restart 2000 half.*\nrun 4000\n{end}");
    let second = format!("read_restart half.2000\n{CUP_FORCES}run 2000\n{end}");
    std::fs::write(dir.join("straight.in"), straight).unwrap();
    std::fs::write(dir.join("second.in"), second).unwrap();
    let o = sable(&dir, "straight.in");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::rename(dir.join("final.dump"), dir.join("straight.dump")).unwrap();
    let o = sable(&dir, "second.in");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("fix style: wall/gran/region, fix ID: cupw"),
        "{out}"
    );
    let a = std::fs::read(dir.join("straight.dump")).unwrap();
    let b = std::fs::read(dir.join("final.dump")).unwrap();
    assert!(a == b, "the restarted run differs from the straight run");
}
