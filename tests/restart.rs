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
        e.contains("interrupted by SIGINT at the end of step"),
        "{e}"
    );
    // the restart file it names reads back, and the last frame it names exists
    let rst = e
        .split("restart file ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .trim()
        .to_string();
    let frame = e
        .split("off the dumps' step grids, in ")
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

#[test]
fn fix_move_continues_from_a_restart_file() {
    // tests/live/move.in (a floor driven by fix move variable) run 3000 steps straight, and
    // 2000 steps, restart, 1000 more in a new process: the fix of the same ID and style takes
    // back its original positions and time origin (LAMMPS restart_peratom, restart_global), so
    // the floor goes on along z = A (1 - cos 2 PI t/T) and the two runs agree bit for bit
    let dir = fresh_dir("restart-move");
    std::fs::copy(
        root().join("tests/live/data.freeze"),
        dir.join("data.freeze"),
    )
    .unwrap();
    let deck = std::fs::read_to_string(root().join("tests/live/move.in")).unwrap();
    assert!(deck.contains("run 5000"));
    let straight = deck
        .replace(
            "dump d all custom 500 move.*.dump",
            "dump d all custom 3000 move.*.dump",
        )
        .replace("run 5000", "restart 2000 half.*\nrun 3000");
    std::fs::write(dir.join("straight.in"), straight).unwrap();
    let o = sable(&dir, "straight.in");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::rename(dir.join("move.3000.dump"), dir.join("straight.dump")).unwrap();
    // the second deck: the settings the file does not hold, and the fixes again
    let mut second = String::from("read_restart half.2000\n");
    for l in deck.lines() {
        let w = l.split_whitespace().next().unwrap_or("");
        if [
            "neighbor",
            "neigh_modify",
            "comm_modify",
            "timestep",
            "fix",
            "variable",
            "thermo",
            "thermo_style",
            "thermo_modify",
            "dump",
            "dump_modify",
        ]
        .contains(&w)
        {
            second.push_str(&l.replace("custom 500", "custom 1000"));
            second.push('\n');
        }
    }
    second.push_str("run 1000\n");
    std::fs::write(dir.join("second.in"), second).unwrap();
    let o = sable(&dir, "second.in");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("fix style: move, fix ID: mv"), "{out}");
    let a = std::fs::read_to_string(dir.join("straight.dump")).unwrap();
    let b = std::fs::read_to_string(dir.join("move.3000.dump")).unwrap();
    // the floor is at z = 1 - cos(2 PI 3/8) = 1.7071... (it would be elsewhere with the time
    // origin or the original positions of the second deck)
    let frames =
        sable::io::dump_read::read_custom(dir.join("move.3000.dump").to_str().unwrap()).unwrap();
    let kz = frames[0].col("z").unwrap();
    let z1 = frames[0].by_id().unwrap()[&1][kz];
    let want = 1.0 - (2.0 * std::f64::consts::PI * 3.0 / 8.0).cos();
    assert!((z1 - want).abs() < 1e-12, "floor at {z1}, expected {want}");
    assert!(a == b, "the restarted run differs from the straight run");
}

#[test]
fn lubricate_and_hybrid_survive_a_restart_file() {
    // 64 spinning beads under hybrid/overlay gran/hooke/history + lubricate with per-type
    // cutoffs: 20 steps and a restart file, then 20 more after read_restart without any
    // pair_style: the pair styles come back from the file, bit for bit the run of the same
    // restart file with the pair_style and pair_coeff lines given again. (Against the straight
    // 40-step run it agrees to 1e-3 only: the resumed setup recomputes the forces, which for
    // lubrication depend on the velocities, from the full-step ones; restart-format.md, item 11)
    let data = root().join("tests/live/data.lub");
    let head = "units lj\natom_style sphere\nboundary p p f\ncomm_modify vel yes\n";
    let pair = "neighbor 0.3 bin\n\
        pair_style hybrid/overlay gran/hooke/history 2000 NULL 50 NULL 0.5 1 lubricate 1.5 1 1 1.01 1.5\n\
        pair_coeff * * gran/hooke/history\npair_coeff 1 1 lubricate 1.02 1.45\n";
    let tail = "fix int all nve/sphere\ntimestep 0.0005\n";
    let dump = "dump d all custom 20 end.*.dump id x y z vx vy vz omegax omegay omegaz\n\
                dump_modify d format float %.17g\n";
    let straight = format!("{head}read_data data.lub\n{pair}{tail}{dump}run 40\n");
    let first =
        format!("{head}read_data data.lub\n{pair}{tail}run 20\nwrite_restart lub.restart\n");
    let second = format!("{head}read_restart lub.restart\n{tail}{dump}run 20\n");
    let again = format!("{head}read_restart lub.restart\n{pair}{tail}{dump}run 20\n");
    let dir = fresh_dir("restart-lub-decks");
    for (n, d) in [
        ("straight.in", &straight),
        ("first.in", &first),
        ("second.in", &second),
        ("again.in", &again),
    ] {
        std::fs::write(dir.join(n), d).unwrap();
    }
    let a = run_sable(
        "restart-lub-a",
        &dir.join("straight.in"),
        std::slice::from_ref(&data),
        &[],
    );
    assert!(a.ok, "{}\n{}", a.stdout, a.stderr);
    let b = run_sable("restart-lub-b", &dir.join("first.in"), &[data], &[]);
    assert!(b.ok, "{}\n{}", b.stdout, b.stderr);
    let file = [b.dir.join("lub.restart")];
    let c = run_sable("restart-lub-c", &dir.join("second.in"), &file, &[]);
    assert!(c.ok, "{}\n{}", c.stdout, c.stderr);
    assert!(
        c.stdout
            .contains("restoring pair style hybrid/overlay (gran/hooke/history, lubricate)"),
        "{}",
        c.stdout
    );
    let e = run_sable("restart-lub-again", &dir.join("again.in"), &file, &[]);
    assert!(e.ok, "{}\n{}", e.stdout, e.stderr);
    let cols = [
        "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz",
    ];
    let (fc, fe) = (c.frames("end.40.dump"), e.frames("end.40.dump"));
    let d = compare_frames(&fe, &fc, &cols);
    assert!(d.worst_rel == 0.0, "{} ({})", d.worst_rel, d.where_);
    let d = compare_frames(&a.frames("end.40.dump"), &fc, &cols);
    assert!(d.worst_rel < 1e-3, "{} ({})", d.worst_rel, d.where_);
}

/// The steps of the frames of a dump text file, checking that it ends on a whole frame.
fn steps_of(p: &std::path::Path) -> Vec<i64> {
    let text = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let frames = sable::io::frames::frames_of(&text);
    assert_eq!(
        frames.last().map_or(0, |f| f.1),
        text.len(),
        "{}",
        p.display()
    );
    frames.iter().map(|f| f.0).collect()
}

/// A dump continues its file after `read_restart` only when it is the dump that was writing it
/// when the file was written (the restart file stores each dump's command): another deck that
/// reads the file without `reset_timestep` and writes another dump to the same file name
/// replaces the file, as LAMMPS does; so does a dump defined again after `undump`, after the
/// first run of a resumed deck.
#[test]
fn only_the_dump_that_wrote_a_file_continues_it_after_read_restart() {
    let dir = setup("restart-dump-command");
    // the run that writes d.xyz (steps 3000 to 4000) and a restart file at its end
    std::fs::write(
        dir.join("first.in"),
        "read_restart pile.restart\ninclude walls.in\ndump 1 all xyz 100 d.xyz\nrun 1000\nwrite_restart r.restart\n",
    )
    .unwrap();
    let first = |dir: &std::path::Path| {
        let o = sable(dir, "first.in");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let steps: Vec<i64> = (30..=40).map(|k| k * 100).collect();
        assert_eq!(steps_of(&dir.join("d.xyz")), steps);
    };
    let range = |a: i64, b: i64| (a / 100..=b / 100).map(|k| k * 100).collect::<Vec<_>>();
    first(&dir);
    // another dump in the same file: the file is written anew, with a warning
    std::fs::write(
        dir.join("other.in"),
        "read_restart r.restart\ninclude walls.in\ndump 2 all custom 100 d.xyz id x y z\nrun 500\n",
    )
    .unwrap();
    let o = sable(&dir, "other.in");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(steps_of(&dir.join("d.xyz")), range(4000, 4500), "{out}");
    assert!(
        std::fs::read_to_string(dir.join("d.xyz"))
            .unwrap()
            .starts_with("ITEM: TIMESTEP"),
        "xyz frames of the first run are left in d.xyz"
    );
    assert!(
        out.contains("WARNING: dump 2 writes d.xyz")
            && out.contains("'dump 1 all xyz 100 d.xyz'")
            && out.contains("written anew"),
        "{out}"
    );
    // the same dump continues the file; defined again after undump, it writes it anew
    first(&dir);
    std::fs::write(
        dir.join("again.in"),
        "read_restart r.restart\ninclude walls.in\ndump 1 all xyz 100 d.xyz\nrun 500\nundump 1\ndump 1 all xyz 100 d.xyz\nrun 500\n",
    )
    .unwrap();
    let o = sable(&dir, "again.in");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("so dump 1 keeps the 11 frames of d.xyz"),
        "{out}"
    );
    assert_eq!(steps_of(&dir.join("d.xyz")), range(4500, 5000), "{out}");
}

/// A restart file of format version 4 (no list of dumps) is still read: the file of
/// tests/decks/restart/pile.in with its (empty) dump list taken off, version 4, its length and
/// checksum made again. Its dumps are written anew.
#[test]
fn a_version_4_restart_file_is_still_read() {
    let dir = setup("restart-v4");
    let good = std::fs::read(dir.join("pile.restart")).unwrap();
    let magic = b"SABLE-RESTART\n".len();
    assert_eq!(
        u32::from_le_bytes(good[magic..magic + 4].try_into().unwrap()),
        6
    );
    let n = u64::from_le_bytes(good[magic + 4..magic + 12].try_into().unwrap()) as usize;
    let body = &good[magic + 12..magic + 12 + n];
    // pile.in defines no dump: its list is one u64 0 near the end of the body, followed by
    // format 6's two items: no wider pair history (u64 0), no pair granular (u8 0)
    assert_eq!(&body[n - 17..], &[0u8; 17]);
    let body = &body[..n - 17];
    let mut v4 = good[..magic].to_vec();
    v4.extend_from_slice(&4u32.to_le_bytes());
    v4.extend_from_slice(&(body.len() as u64).to_le_bytes());
    v4.extend_from_slice(body);
    v4.extend_from_slice(&crc32fast::hash(body).to_le_bytes());
    std::fs::write(dir.join("four.restart"), v4).unwrap();
    std::fs::write(
        dir.join("four.in"),
        "read_restart four.restart\ninclude walls.in\nrun 100\nwrite_dump all custom four.dump id x y z vx vy vz modify sort id format float %.17g\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("five.in"),
        "read_restart pile.restart\ninclude walls.in\nrun 100\nwrite_dump all custom five.dump id x y z vx vy vz modify sort id format float %.17g\n",
    )
    .unwrap();
    for d in ["four.in", "five.in"] {
        let o = sable(&dir, d);
        assert!(
            o.status.success(),
            "{d}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    assert!(
        std::fs::read(dir.join("four.dump")).unwrap()
            == std::fs::read(dir.join("five.dump")).unwrap(),
        "the version 4 file does not continue as the version 5 file"
    );
}
