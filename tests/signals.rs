//! Stopping and resuming runs without losing or damaging a file, on real `sable` processes:
//! signals (SIGINT, SIGTERM, SIGHUP, a second SIGINT), the documented resume recipe, a run
//! killed outright, two runs in one folder, a full disk, progress lines.
//!
//! The decks: the small pile of tests/decks/restart (100 beads on a vibrating floor, as the
//! report's vibration deck) with its dumps as in reference/decks/report/in.vibrate: one file per
//! snapshot (`dump/dump_vib_*.gz`), one gzip file of many frames (`dump/xyz_vib.gz`), and a text
//! file of many frames (`dump/vib.txt`).

mod common;
use common::*;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SABLE: &str = env!("CARGO_BIN_EXE_sable");

/// A folder holding the settled pile `pile.restart` (written by tests/decks/restart/pile.in).
fn pile_dir(name: &str) -> PathBuf {
    let dir = fresh_dir(name);
    for f in ["walls.in", "pile.in"] {
        std::fs::copy(root().join("tests/decks/restart").join(f), dir.join(f)).unwrap();
    }
    sable_ok(&dir, &["-in", "pile.in", "-log", "none"]);
    dir
}

/// The vibration deck: read `start`, the dumps, a run of `run`, the full state at the end.
fn vib_deck(start: &str, extra: &str, run: &str) -> String {
    format!(
        "read_restart {start}
include walls.in
thermo 1000
{extra}
dump id all custom 500 dump/dump_vib_*.gz id type x y z vx vy vz
dump 1 all xyz 2000 dump/xyz_vib.gz
dump t all custom 1000 dump/vib.txt id x y z
run {run}
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"
    )
}

/// A running sable, killed if the test fails before it ends.
struct Running(Child);
impl Running {
    fn id(&self) -> u32 {
        self.0.id()
    }
    fn wait(&mut self) -> std::io::Result<std::process::ExitStatus> {
        self.0.wait()
    }
}
impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Start `sable -in deck` in `dir`, standard output and error to files (nothing blocks on a
/// full pipe), and `args`.
fn spawn(dir: &Path, deck: &str, args: &[&str]) -> Running {
    let tag = deck.replace('.', "_");
    Running(
        Command::new(SABLE)
            .args(["-in", deck])
            .args(args)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(dir.join(format!("{tag}.stdout"))).unwrap())
            .stderr(std::fs::File::create(dir.join(format!("{tag}.stderr"))).unwrap())
            .spawn()
            .unwrap(),
    )
}

/// Run `sable ARGS` in `dir` to its end; it must succeed. Its standard output.
fn sable_ok(dir: &Path, args: &[&str]) -> String {
    let o = Command::new(SABLE)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "sable {args:?} in {dir:?}: {out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// Run `sable ARGS` in `dir` to its end; it must stop on an error (exit status 1). Its standard
/// error.
fn sable_fails(dir: &Path, args: &[&str]) -> String {
    let o = Command::new(SABLE)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "sable {args:?} in {dir:?}: {e}");
    e
}

fn read(p: &Path) -> String {
    String::from_utf8_lossy(&std::fs::read(p).unwrap_or_default()).to_string()
}

/// Wait until `f` holds for the text of `path` (at most 60 s, so that a slow machine passes
/// and a broken program fails).
fn wait_for(path: &Path, what: &str, f: impl Fn(&str) -> bool) {
    let t = Instant::now();
    while !f(&read(path)) {
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "waited 60 s for {what} in {}:\n{}",
            path.display(),
            read(path)
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The largest thermo step in a log text.
fn last_thermo_step(log: &str) -> i64 {
    log.lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() >= 4).then(|| w[0].parse::<i64>().ok()).flatten()
        })
        .max()
        .unwrap_or(0)
}

fn kill(child: &Running, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success(), "kill {sig}");
}

/// The whole text of a dump file (gzip or not), panicking unless it decodes to the end.
fn whole_text(p: &Path) -> String {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut s = String::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_string(&mut s)
            .unwrap_or_else(|e| panic!("{} does not gunzip to its end: {e}", p.display()));
        s
    } else {
        String::from_utf8(bytes).unwrap()
    }
}

/// The steps of the frames of a dump text, checking that every frame is whole.
fn frame_steps(p: &Path) -> Vec<i64> {
    let text = whole_text(p);
    let frames = sable::io::frames::frames_of(text.as_bytes());
    assert_eq!(
        frames.last().map_or(0, |f| f.1),
        text.len(),
        "{} ends with a frame cut short",
        p.display()
    );
    frames.iter().map(|f| f.0).collect()
}

/// Every file of a folder (recursively), with its bytes.
fn files(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut m = std::collections::BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            m.insert(
                p.file_name().unwrap().to_string_lossy().to_string(),
                std::fs::read(&p).unwrap(),
            );
        }
    }
    m
}

/// `dump_vib_*.gz` as a shell glob matches it: `dump_vib_` + anything + `.gz`.
fn in_series(name: &str) -> bool {
    name.starts_with("dump_vib_") && name.ends_with(".gz")
}

/// The restart file an interrupt message names.
fn restart_named(stderr: &str) -> String {
    stderr
        .split("restart file ")
        .nth(1)
        .unwrap_or_else(|| panic!("no restart file named:\n{stderr}"))
        .split(' ')
        .next()
        .unwrap()
        .to_string()
}

/// Point 6 of issue 17: the documented resume recipe (read_restart, the same dumps, `run N
/// upto`) after Ctrl-C keeps every frame once, in step order, and continues the run bit for
/// bit: the folder ends as an uninterrupted run's, byte for byte, plus the frames of the stop
/// step, which are named outside the series.
#[test]
fn resuming_after_ctrl_c_keeps_every_frame_once_and_continues_bit_for_bit() {
    let dir = pile_dir("signals-resume");
    std::fs::write(
        dir.join("vib.in"),
        vib_deck("pile.restart", "", "100000000"),
    )
    .unwrap();
    let mut child = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
    // the log is flushed at each thermo line: it shows how far the run is
    wait_for(&dir.join("log.lammps"), "thermo step 20000", |l| {
        last_thermo_step(l) >= 20000
    });
    kill(&child, "-INT");
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let e = read(&dir.join("vib_in.stderr"));
    assert!(e.contains("continues this one bit for bit"), "{e}");
    let rst = restart_named(&e);
    let stop: i64 = rst.split('.').nth(1).unwrap().parse().unwrap();
    // the frames of the stop step: named outside the series, not in the files of many frames
    // (a dump whose grid holds the stop step wrote its frame there already)
    let names: Vec<String> = files(&dir.join("dump")).into_keys().collect();
    let off: Vec<&String> = names
        .iter()
        .filter(|n| n.contains(".interrupted"))
        .collect();
    let expect = [500, 2000, 1000].iter().filter(|&&e| stop % e != 0).count();
    assert_eq!(off.len(), expect, "{names:?}");
    assert!(off.iter().all(|n| !in_series(n)), "{off:?}");
    assert!(!frame_steps(&dir.join("dump/xyz_vib.gz")).contains(&stop) || stop % 2000 == 0);
    // an off-grid frame is whole and at the stop step
    if stop % 2000 != 0 {
        let f = dir.join(format!("dump/xyz_vib.gz.{stop}.interrupted"));
        assert_eq!(frame_steps(&f), vec![stop]);
    }

    // resume with the recipe, 10,000 steps past the stop
    let end = (stop / 2000 + 5) * 2000;
    std::fs::write(
        dir.join("resume.in"),
        vib_deck(&rst, "", &format!("{end} upto")),
    )
    .unwrap();
    let out = sable_ok(&dir, &["-in", "resume.in", "-log", "log.resume"]);
    assert!(out.contains("so dump 1 keeps the"), "{out}");

    // the same run without a stop
    let straight = dir.join("straight");
    std::fs::create_dir_all(&straight).unwrap();
    for f in ["walls.in", "pile.restart"] {
        std::fs::copy(dir.join(f), straight.join(f)).unwrap();
    }
    std::fs::write(
        straight.join("vib.in"),
        vib_deck("pile.restart", "", &format!("{end} upto")),
    )
    .unwrap();
    sable_ok(&straight, &["-in", "vib.in", "-log", "none"]);

    assert!(
        std::fs::read(dir.join("final.dump")).unwrap()
            == std::fs::read(straight.join("final.dump")).unwrap(),
        "the resumed run is not the uninterrupted run bit for bit"
    );
    let mut a = files(&dir.join("dump"));
    a.retain(|n, _| !n.contains(".interrupted"));
    let b = files(&straight.join("dump"));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "not the same dump files"
    );
    for (n, bytes) in &b {
        assert!(&a[n] == bytes, "{n} differs from the uninterrupted run's");
    }
    // every frame once, in step order, before and after the stop
    let steps = frame_steps(&dir.join("dump/xyz_vib.gz"));
    let expect: Vec<i64> = (2..=end / 2000).map(|k| k * 2000).collect();
    assert_eq!(steps, expect);
    let steps = frame_steps(&dir.join("dump/vib.txt"));
    assert_eq!(
        steps,
        (3..=end / 1000).map(|k| k * 1000).collect::<Vec<_>>()
    );
}

const RESTART_EVERY: &str = "restart 5000 rst.*";

/// A run killed outright (SIGKILL) leaves its files of many frames under `.part` names, never a
/// cut file under a final name; a run resumed from its last periodic restart file takes those
/// frames back, and ends as the uninterrupted run, byte for byte.
#[test]
fn a_killed_run_leaves_part_files_that_a_resumed_run_takes_back() {
    let dir = pile_dir("signals-kill9");
    std::fs::write(
        dir.join("vib.in"),
        vib_deck("pile.restart", RESTART_EVERY, "100000000"),
    )
    .unwrap();
    let mut child = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
    wait_for(&dir.join("log.lammps"), "thermo step 21000", |l| {
        last_thermo_step(l) >= 21000
    });
    kill(&child, "-KILL");
    let _ = child.wait();
    // final names: none of the files of many frames, each snapshot whole
    assert!(!dir.join("dump/xyz_vib.gz").exists());
    for (n, _) in files(&dir.join("dump")) {
        if in_series(&n) {
            frame_steps(&dir.join("dump").join(&n));
        }
    }
    // the .part files hold the frames so far (a frame cut by the kill is dropped on resume)
    let part = whole_or_cut(&dir.join("dump/xyz_vib.gz.part"));
    assert!(part >= 9, "{part} frames in xyz_vib.gz.part");
    // the latest restart file
    let latest = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let n = e.unwrap().file_name().to_string_lossy().to_string();
            n.strip_prefix("rst.")?.parse::<i64>().ok()
        })
        .max()
        .unwrap();
    let end = latest + 12000;
    std::fs::write(
        dir.join("resume.in"),
        vib_deck("rst.*", RESTART_EVERY, &format!("{end} upto")),
    )
    .unwrap();
    let out = sable_ok(&dir, &["-in", "resume.in", "-log", "log.resume"]);
    assert!(out.contains("dump/xyz_vib.gz.part"), "{out}");
    assert!(!dir.join("dump/xyz_vib.gz.part").exists());

    let straight = dir.join("straight");
    std::fs::create_dir_all(&straight).unwrap();
    for f in ["walls.in", "pile.restart"] {
        std::fs::copy(dir.join(f), straight.join(f)).unwrap();
    }
    // (a restart step rebuilds the lists: the uninterrupted run writes them too)
    std::fs::write(
        straight.join("vib.in"),
        vib_deck("pile.restart", RESTART_EVERY, &format!("{end} upto")),
    )
    .unwrap();
    sable_ok(&straight, &["-in", "vib.in", "-log", "none"]);
    for f in ["final.dump", "dump/xyz_vib.gz", "dump/vib.txt"] {
        assert!(
            std::fs::read(dir.join(f)).unwrap() == std::fs::read(straight.join(f)).unwrap(),
            "{f} differs from the uninterrupted run's"
        );
    }
}

/// The number of whole frames of a file that may end with a cut frame (gzip members are read
/// one by one: a cut last member is not counted).
fn whole_or_cut(p: &Path) -> usize {
    sable::io::frames::scan(p.to_str().unwrap()).unwrap().frames
}

/// Point 7: SIGINT, SIGTERM and SIGHUP each stop the run with a restart file that reads back,
/// whole dumps (every gzip file decodes to its end, every frame whole), a whole log that ends
/// with the message, and the exit status 128 + the signal's number.
#[test]
fn each_signal_leaves_whole_files_a_restart_file_and_128_plus_its_number() {
    for (sig, code, name) in [
        ("-INT", 130, "SIGINT"),
        ("-TERM", 143, "SIGTERM"),
        ("-HUP", 129, "SIGHUP"),
    ] {
        let dir = pile_dir(&format!("signals-{name}"));
        std::fs::write(
            dir.join("vib.in"),
            vib_deck("pile.restart", "", "100000000"),
        )
        .unwrap();
        let mut child = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
        wait_for(&dir.join("log.lammps"), "thermo step 5000", |l| {
            last_thermo_step(l) >= 5000
        });
        kill(&child, sig);
        assert_eq!(child.wait().unwrap().code(), Some(code), "{name}");
        check_whole_after_signal(&dir, name);
    }
}

/// What a stopped run leaves: a log ending with the interrupt message (after its last thermo
/// line), a restart file that reads back, every dump file whole.
fn check_whole_after_signal(dir: &Path, name: &str) {
    let e = read(&dir.join("vib_in.stderr"));
    assert!(
        e.contains(&format!("interrupted by {name} at the end of step")),
        "{e}"
    );
    let log = read(&dir.join("log.lammps"));
    let last = log.lines().last().unwrap_or("");
    assert!(
        last.contains(&format!("interrupted by {name}")),
        "{name}: the log ends with {last:?}"
    );
    assert!(last_thermo_step(&log) >= 5000, "{name}: {log}");
    let rst = restart_named(&e);
    std::fs::write(
        dir.join("check.in"),
        format!("read_restart {rst}\ninclude walls.in\nrun 0\n"),
    )
    .unwrap();
    let o = Command::new(SABLE)
        .args(["-in", "check.in", "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let names: Vec<String> = files(&dir.join("dump")).into_keys().collect();
    assert!(names.iter().all(|n| !n.ends_with(".part")), "{names:?}");
    for n in &names {
        let steps = frame_steps(&dir.join("dump").join(n));
        assert!(!steps.is_empty(), "{name}: {n} has no frame");
    }
    assert!(names.contains(&"xyz_vib.gz".to_string()), "{names:?}");
    // no lock file is left
    let hidden: Vec<String> = files(dir)
        .into_keys()
        .chain(files(&dir.join("dump")).into_keys())
        .filter(|n| n.ends_with(".lock"))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
}

/// Point 7: a second SIGINT soon after the first hurries the stop (the run stops at the end of
/// the step it is in, instead of going on to a sorting rebuild) and cuts nothing: every file is
/// still whole. On 4,096 beads, sorted every 4,000 steps, so that the stop the first signal
/// asks for is a few seconds away and the second signal comes well before it: the run must
/// stop before the next sorting step, and its restart file say that it continues the run to
/// round-off only (a run that ignored the second signal would stop at the sorting step, bit for
/// bit).
#[test]
fn a_second_sigint_hurries_the_stop_and_truncates_nothing() {
    const SORT: i64 = 4000;
    let dir = fresh_dir("signals-double");
    std::fs::write(
        dir.join("big.in"),
        format!(
            "atom_style sphere
boundary p p fm
newton off
comm_modify vel yes
atom_modify sort {SORT} 0.0
region box block 0 16 0 16 -0.5 40 units box
create_box 1 box
lattice sc 1.0
region fill block 0 16 0 16 0.5 16.5 units box
create_atoms 1 region fill
set group all diameter 0.95
set group all density 1.0
velocity all create 0.1 4928459 loop geom
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0
pair_coeff * *
neighbor 0.2 bin
timestep 0.001
fix 1 all nve/sphere
fix 2 all gravity 1 vector 0 0 -1
fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0 wiggle z 0.5 2.0
thermo 100
dump id all custom 200 dump/dump_*.gz id type x y z vx vy vz
dump 1 all xyz 500 dump/all.xyz.gz
run 100000000
"
        ),
    )
    .unwrap();
    let mut child = spawn(&dir, "big.in", &["-log", "log.lammps"]);
    // the first signal just after a sorting step, so that the next one is far
    wait_for(
        &dir.join("log.lammps"),
        "a thermo step just past a sorting step",
        |l| {
            let s = last_thermo_step(l);
            s >= 300 && (100..=800).contains(&(s % SORT))
        },
    );
    kill(&child, "-INT");
    // the first signal is seen at the end of a step; the second comes while the run goes on
    // to its stopping step (two signals sent at once would be delivered as one)
    wait_for(&dir.join("log.lammps"), "the first signal's note", |l| {
        l.contains("sable: SIGINT at step")
    });
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let e = read(&dir.join("big_in.stderr"));
    let step_after = |text: &str, key: &str| -> i64 {
        text.split(key)
            .nth(1)
            .and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no '{key}N' in:\n{text}"))
    };
    let log = read(&dir.join("log.lammps"));
    let first = step_after(&log, "sable: SIGINT at step ");
    let stop = step_after(&e, "interrupted by SIGINT at the end of step ");
    let next_sort = (first / SORT + 1) * SORT;
    assert!(
        stop >= first && stop < next_sort,
        "the first SIGINT came at step {first}, the run stopped at {stop}: not before the next sorting step {next_sort}, so the second SIGINT did not hurry it\n{e}"
    );
    assert!(
        e.contains("stopped before a sorting list rebuild: a run resumed from it continues this one to round-off"),
        "{e}"
    );
    assert!(log
        .lines()
        .last()
        .unwrap()
        .contains("interrupted by SIGINT"));
    let rst = restart_named(&e);
    assert!(dir.join(&rst).exists(), "{rst}");
    let names: Vec<String> = files(&dir.join("dump")).into_keys().collect();
    assert!(names.iter().all(|n| !n.ends_with(".part")), "{names:?}");
    for n in &names {
        frame_steps(&dir.join("dump").join(n));
    }
}

/// Point 7: with standard error not a terminal (batch, nohup), a progress line every
/// `-progress N` seconds: step, percent, recent speed, time left.
#[test]
fn progress_lines_come_every_n_seconds_when_stderr_is_not_a_terminal() {
    let dir = pile_dir("signals-progress");
    std::fs::write(
        dir.join("vib.in"),
        vib_deck("pile.restart", "", "100000000"),
    )
    .unwrap();
    let mut child = spawn(&dir, "vib.in", &["-log", "none", "-progress", "1"]);
    let err = dir.join("vib_in.stderr");
    wait_for(&err, "two progress lines", |e| {
        e.matches("steps/s").count() >= 2
    });
    kill(&child, "-TERM");
    assert_eq!(child.wait().unwrap().code(), Some(143));
    let e = read(&err);
    let line = e.lines().find(|l| l.contains("steps/s")).unwrap();
    assert!(
        line.starts_with("sable: step ") && line.contains("of 100003000") && line.contains(" left"),
        "{line}"
    );
}

/// A terminal with unlimited scrollback, enough of one to see what a person sees: text
/// overwrites, `\r` goes to the start of the row, `\n` down one row, `ESC [ n A` / `B` up /
/// down n rows, `ESC [ K` clears to the end of the row and `ESC [ 2 K` the whole row; other
/// escape sequences are skipped. Returns the rows.
fn screen_lines(raw: &str) -> Vec<String> {
    let mut rows: Vec<Vec<char>> = vec![Vec::new()];
    let (mut row, mut col) = (0usize, 0usize);
    let mut it = raw.chars().peekable();
    while let Some(c) = it.next() {
        match c {
            '\n' => {
                row += 1;
                col = 0;
                if rows.len() <= row {
                    rows.push(Vec::new());
                }
            }
            '\r' => col = 0,
            '\u{1b}' => {
                if it.peek() != Some(&'[') {
                    continue;
                }
                it.next();
                let mut arg = String::new();
                let mut cmd = ' ';
                for d in it.by_ref() {
                    if d.is_ascii_alphabetic() {
                        cmd = d;
                        break;
                    }
                    arg.push(d);
                }
                let n: usize = arg.parse().unwrap_or(1);
                match cmd {
                    'A' => row = row.saturating_sub(n),
                    'B' => {
                        row += n;
                        while rows.len() <= row {
                            rows.push(Vec::new());
                        }
                    }
                    'K' if arg == "2" => rows[row].clear(),
                    'K' => rows[row].truncate(col),
                    _ => {}
                }
            }
            c => {
                let r = &mut rows[row];
                while r.len() < col {
                    r.push(' ');
                }
                if col < r.len() {
                    r[col] = c;
                } else {
                    r.push(c);
                }
                col += 1;
            }
        }
    }
    rows.into_iter()
        .map(|r| r.into_iter().collect::<String>().trim_end().to_string())
        .collect()
}

/// Point 7: on a terminal (a pseudo-terminal made by `script`), the progress line is cleared
/// before each thermo line: no thermo line is glued to a piece of progress line.
#[test]
fn on_a_terminal_thermo_lines_are_not_glued_to_the_progress_line() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: no `script` (util-linux) to run sable on a pseudo-terminal");
        return;
    }
    let dir = pile_dir("signals-tty");
    // about two seconds of thermo lines every 2,000 steps
    std::fs::write(
        dir.join("vib.in"),
        vib_deck("pile.restart", "thermo 2000", "300000"),
    )
    .unwrap();
    let o = Command::new("script")
        .args(["-qfec", &format!("{SABLE} -in vib.in"), "/dev/null"])
        .current_dir(&dir)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let raw = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{raw}");
    assert!(
        raw.contains("steps/s"),
        "no progress line was drawn:\n{raw}"
    );
    let screen = screen_lines(&raw);
    // the thermo rows, from the log
    let log = read(&dir.join("log.lammps"));
    let thermo: Vec<&str> = log
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .and_then(|w| w.parse::<i64>().ok())
                .is_some_and(|s| s % 2000 == 0 && s > 0)
                && l.split_whitespace().count() == 6
        })
        .map(|l| l.trim_end())
        .collect();
    assert!(thermo.len() >= 100, "{} thermo lines", thermo.len());
    // each is a row of its own on the screen, whole, with nothing before or after it
    let rows: std::collections::HashSet<&str> = screen.iter().map(|r| r.as_str()).collect();
    for t in &thermo {
        if !rows.contains(t) {
            let seen = screen
                .iter()
                .find(|r| r.contains(t.trim()))
                .map_or("nowhere".to_string(), |r| format!("{r:?}"));
            panic!("the thermo line {t:?} is not a row of its own; the screen shows it as {seen}");
        }
    }
}

/// Point 8: a second run started in the folder of a live run, writing the same files, is
/// refused at once and names the first (pid, deck); the first goes on untouched. A lock left
/// by a run killed outright is taken over.
#[test]
fn a_second_run_in_the_same_folder_is_refused_naming_the_first() {
    let dir = pile_dir("signals-two-runs");
    let print = r#"fix p all print 1000 "step $(step)" file steps.txt screen no"#;
    std::fs::write(
        dir.join("vib.in"),
        vib_deck("pile.restart", print, "100000000"),
    )
    .unwrap();
    std::fs::write(dir.join("other.in"), vib_deck("pile.restart", "", "2000")).unwrap();
    std::fs::write(
        dir.join("print.in"),
        vib_deck("pile.restart", print, "2000"),
    )
    .unwrap();
    let mut first = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
    wait_for(&dir.join("log.lammps"), "thermo step 5000", |l| {
        last_thermo_step(l) >= 5000
    });
    // the same log: refused before it is touched
    let e = sable_fails(&dir, &["-in", "other.in"]);
    let pid = first.id().to_string();
    assert!(
        e.contains("another sable run is writing log.lammps")
            && e.contains(&format!("pid {pid} (deck vib.in"))
            && e.contains(dir.to_str().unwrap()),
        "{e}"
    );
    // another log, the same dumps: refused at the dump, naming the run
    let e = sable_fails(&dir, &["-in", "other.in", "-log", "other.log"]);
    assert!(
        e.contains("another sable run is writing dump/dump_vib_*.gz") && e.contains(&pid),
        "{e}"
    );
    // a fix's output file, before any dump
    let e = sable_fails(&dir, &["-in", "print.in", "-log", "print.log"]);
    assert!(
        e.contains("another sable run is writing steps.txt") && e.contains(&pid),
        "{e}"
    );
    // the first run's log still grows, and ends whole
    let n = last_thermo_step(&read(&dir.join("log.lammps")));
    wait_for(&dir.join("log.lammps"), "the first run going on", |l| {
        last_thermo_step(l) > n + 2000
    });
    kill(&first, "-TERM");
    assert_eq!(first.wait().unwrap().code(), Some(143));
    let names: Vec<String> = files(&dir.join("dump")).into_keys().collect();
    for n in &names {
        frame_steps(&dir.join("dump").join(n));
    }
    // a run killed outright leaves its lock files; the next run takes them over (the first
    // run's log goes first, so that the wait below reads the new run's)
    std::fs::remove_file(dir.join("log.lammps")).unwrap();
    let mut killed = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
    wait_for(&dir.join("log.lammps"), "thermo step 5000", |l| {
        last_thermo_step(l) >= 5000
    });
    kill(&killed, "-KILL");
    let _ = killed.wait();
    assert!(dir.join(".log.lammps.lock").exists());
    sable_ok(&dir, &["-in", "other.in"]);
    assert!(!dir.join(".log.lammps.lock").exists());
}

/// Point 9 on a real full disk: a 200 kB tmpfs holding the log and the dumps. The error names
/// the file, no `.part` file is left, the log ends with the message (the space of the cut
/// frame is given back first), the file of many frames keeps its whole frames under its name.
/// Needs the right to mount (root, as CI): run as root with `CI=true` (the CI job), a tmpfs that
/// cannot be mounted fails the test, so that the test cannot stop running unseen; elsewhere it
/// is skipped with a message.
#[test]
fn a_full_disk_names_the_file_leaves_no_part_file_and_the_log_gets_the_message() {
    let base = pile_dir("signals-full");
    let mnt = base.join("small");
    std::fs::create_dir_all(&mnt).unwrap();
    let m = Command::new("mount")
        .args([
            "-t",
            "tmpfs",
            "-o",
            "size=200k",
            "tmpfs",
            mnt.to_str().unwrap(),
        ])
        .output();
    if !m.as_ref().is_ok_and(|m| m.status.success()) {
        let why = m
            .map(|m| String::from_utf8_lossy(&m.stderr).trim().to_string())
            .unwrap_or_else(|e| e.to_string());
        // SAFETY: geteuid has no preconditions and cannot fail
        let root = unsafe { libc::geteuid() } == 0;
        let ci = std::env::var("CI").is_ok_and(|v| v == "true");
        assert!(
            !(root && ci),
            "as root in CI a small tmpfs must mount, for the real full-disk test: {why}"
        );
        eprintln!(
            "skipped: cannot mount a small tmpfs here ({why}); the /dev/full test still runs"
        );
        return;
    }
    struct Unmount(PathBuf);
    impl Drop for Unmount {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(&self.0).status();
        }
    }
    let _u = Unmount(mnt.clone());
    for f in ["walls.in", "pile.restart"] {
        std::fs::copy(base.join(f), mnt.join(f)).unwrap();
    }
    std::fs::write(mnt.join("vib.in"), vib_deck("pile.restart", "", "1000000")).unwrap();
    let e = sable_fails(&mnt, &["-in", "vib.in", "-log", "log.lammps"]);
    assert!(
        e.contains("No space left on device") && e.contains("dump/"),
        "{e}"
    );
    let names: Vec<String> = files(&mnt.join("dump")).into_keys().collect();
    assert!(names.iter().all(|n| !n.ends_with(".part")), "{names:?}");
    for n in &names {
        frame_steps(&mnt.join("dump").join(n));
    }
    assert!(names.contains(&"xyz_vib.gz".to_string()), "{names:?}");
    let log = read(&mnt.join("log.lammps"));
    let last = log.lines().last().unwrap_or("");
    assert!(
        last.contains("No space left on device") && last.contains("dump/"),
        "the log ends with {last:?}"
    );
}

/// A device like /dev/full in `dir` (`mknod`, as root), so that a sable that wrongly renames
/// over its target damages only the test's folder; /dev/full itself where mknod is refused
/// (there a non-root user cannot replace it either).
fn full_device(dir: &Path) -> String {
    let p = dir.join("full");
    let made = Command::new("mknod")
        .args([p.to_str().unwrap(), "c", "1", "7"])
        .status()
        .is_ok_and(|s| s.success());
    if made {
        p.to_string_lossy().to_string()
    } else {
        "/dev/full".to_string()
    }
}

fn is_char_device(p: &str) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

/// Point 9, always: a full device (as /dev/full) as the log, a dump and a restart file. Each
/// error names the file; the device stays a device, and nothing is created beside it.
#[test]
fn dev_full_errors_name_the_file() {
    let dir = pile_dir("signals-devfull");
    let full = full_device(&dir);
    // a dump to it: the run stops at its first frame, naming it
    std::fs::write(
        dir.join("d.in"),
        format!(
            "read_restart pile.restart\ninclude walls.in\ndump 1 all xyz 100 {full}\nrun 1000\n"
        ),
    )
    .unwrap();
    let e = sable_fails(&dir, &["-in", "d.in", "-log", "log.lammps"]);
    assert!(
        e.contains(&full) && e.contains("No space left on device"),
        "{e}"
    );
    assert!(read(&dir.join("log.lammps")).contains(&format!("'{full}': cannot write dump file")));
    assert!(is_char_device(&full));
    // a restart file
    std::fs::write(
        dir.join("r.in"),
        format!("read_restart pile.restart\nwrite_restart {full}\n"),
    )
    .unwrap();
    let e = sable_fails(&dir, &["-in", "r.in", "-log", "none"]);
    assert!(
        e.contains(&full) && e.contains("cannot write the restart file"),
        "{e}"
    );
    assert!(
        is_char_device(&full),
        "write_restart replaced the device {full}"
    );
    // the log: the run goes on, and says at the end that its log is incomplete
    std::fs::write(
        dir.join("l.in"),
        "read_restart pile.restart\ninclude walls.in\nthermo 100\nrun 2000\n",
    )
    .unwrap();
    let e = sable_fails(&dir, &["-in", "l.in", "-log", &full]);
    assert!(
        e.contains(&format!(
            "cannot write the log file {full}: No space left on device"
        )),
        "{e}"
    );
    assert!(is_char_device(&full));
    assert!(!Path::new(&format!("{full}.part")).exists());
}

/// At a stop on a signal, a dump whose frame of the stop step cannot be made does not cost the
/// other dumps theirs: each writes its own and the message names the one that failed. Here
/// the failing dump reads a `fix ave/atom` that LAMMPS lets be read only on multiples of its
/// Nfreq (9973: the run starts at step 3000, the signal comes after step 5000 and the run stops
/// within 2000 steps of it, so before step 9973), defined before a dump whose frame can be
/// made. Also: the restart
/// file of the stop goes under the deck's `restart` name even when its folder was removed
/// during the run (it is made again, as `-stop-after` does).
#[test]
fn a_dump_that_cannot_make_its_stop_frame_does_not_cost_the_others_theirs() {
    let dir = pile_dir("signals-last-frames");
    std::fs::write(
        dir.join("vib.in"),
        "read_restart pile.restart
include walls.in
thermo 1000
restart 1000000 rst/vib.*
fix ave all ave/atom 1 1 9973 vx
dump a all custom 9973 dump/ave.txt id f_ave
dump 1 all xyz 100000 dump/x.xyz
run 100000000
",
    )
    .unwrap();
    let mut child = spawn(&dir, "vib.in", &["-log", "log.lammps"]);
    wait_for(&dir.join("log.lammps"), "thermo step 5000", |l| {
        last_thermo_step(l) >= 5000
    });
    std::fs::remove_dir_all(dir.join("rst")).unwrap();
    kill(&child, "-INT");
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let e = read(&dir.join("vib_in.stderr"));
    let stop: i64 = e
        .split("at the end of step ")
        .nth(1)
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no stop step in:\n{e}"));
    assert_ne!(stop % 9973, 0, "the run stopped on a step of dump a: {e}");
    // the failing dump is named with its reason
    assert!(
        e.contains("dump a: fix ave (ave/atom) is read on step"),
        "{e}"
    );
    // the dump after it wrote its frame of the stop step, whole
    let f = dir.join(format!("dump/x.xyz.{stop}.interrupted"));
    assert_eq!(frame_steps(&f), vec![stop], "{e}");
    assert!(e.contains(&format!("dump/x.xyz.{stop}.interrupted")), "{e}");
    // the restart file, in the folder made again
    assert_eq!(restart_named(&e), format!("rst/vib.{stop}"), "{e}");
    assert!(dir.join(format!("rst/vib.{stop}")).is_file(), "{e}");
}

/// A deck that fails with files of many frames still open: each file that cannot get its
/// final name at the close (here its name is taken by a folder) is reported in the log, not
/// only on standard error, and its frames stay in its `.part` file. The same when the deck
/// itself went well: every close error reaches the log, not only the first.
#[test]
fn every_dump_close_error_reaches_the_log() {
    let dir = pile_dir("signals-close-errors");
    let deck = |tail: &str| {
        format!(
            "read_restart pile.restart
include walls.in
dump 1 all xyz 100 a.xyz
dump 2 all xyz 100 b.xyz
run 200
shell mkdir a.xyz b.xyz
{tail}"
        )
    };
    std::fs::write(dir.join("fail.in"), deck("no_such_command 1\n")).unwrap();
    std::fs::write(dir.join("ok.in"), deck("")).unwrap();
    for (name, deck) in [("fail", "fail.in"), ("ok", "ok.in")] {
        for d in ["a.xyz", "b.xyz"] {
            let _ = std::fs::remove_dir(dir.join(d));
        }
        let log = format!("{name}.log");
        let o = Command::new(SABLE)
            .args(["-in", deck, "-log", &log])
            .current_dir(&dir)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {e}");
        let log = read(&dir.join(&log));
        if name == "fail" {
            assert!(log.contains("no_such_command"), "{name}: {log}");
        }
        for f in ["a.xyz", "b.xyz"] {
            let said = format!("'{f}': cannot close dump file");
            assert!(e.contains(&said), "{name}: {said} not on stderr:\n{e}");
            assert!(log.contains(&said), "{name}: {said} not in the log:\n{log}");
            assert_eq!(
                frame_steps(&dir.join(format!("{f}.part"))),
                vec![3000, 3100, 3200],
                "{name}: {f}.part"
            );
        }
    }
}

/// Files are synced to the disk before they get their final name (after a power loss a file
/// renamed before its data reached the disk can be empty under its final name): under strace,
/// every rename of `NAME.part` to `NAME` (a restart file, a snapshot dump, a file of many
/// frames) comes after an fsync of that file. Skipped without strace, except under CI=true.
#[test]
fn every_file_is_synced_before_it_gets_its_final_name() {
    if Command::new("strace").arg("-V").output().is_err() {
        // (the machines of this project have Debian's strace; CI must run this check)
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true and no strace: install Debian's strace"
        );
        eprintln!("skipped: no strace to see the system calls");
        return;
    }
    let dir = pile_dir("signals-fsync");
    std::fs::write(
        dir.join("sync.in"),
        "read_restart pile.restart
include walls.in
dump s all xyz 100 snap.*.xyz
dump m all xyz 100 many.xyz.gz
run 200
write_restart end.restart
",
    )
    .unwrap();
    let o = Command::new("strace")
        .args([
            "-f",
            "-o",
            "trace.txt",
            "-e",
            "trace=openat,open,creat,fsync,fdatasync,rename,renameat,renameat2",
            SABLE,
            "-in",
            "sync.in",
            "-log",
            "none",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trace = read(&dir.join("trace.txt"));
    // the path each open descriptor names, and the .part files synced since they were opened
    let mut fds: std::collections::HashMap<String, String> = Default::default();
    let mut synced: std::collections::HashSet<String> = Default::default();
    let mut renamed = Vec::new();
    let quoted = |l: &str, k: usize| l.split('"').nth(2 * k + 1).unwrap_or("").to_string();
    for l in trace.lines() {
        // `PID  call(...) = result` (strace -f -o)
        let l = l.split_once(' ').map_or(l, |(pid, rest)| {
            if pid.chars().all(|c| c.is_ascii_digit()) {
                rest.trim_start()
            } else {
                l
            }
        });
        let ret = l.rsplit("= ").next().unwrap_or("").trim();
        if l.starts_with("openat(") || l.starts_with("open(") || l.starts_with("creat(") {
            let path = quoted(l, 0);
            if let Ok(fd) = ret.split(' ').next().unwrap_or("").parse::<i64>() {
                synced.remove(&path);
                fds.insert(fd.to_string(), path);
            }
        } else if l.starts_with("fsync(") || l.starts_with("fdatasync(") {
            let fd = l.split(['(', ')']).nth(1).unwrap_or("").to_string();
            if ret == "0" {
                if let Some(p) = fds.get(&fd) {
                    synced.insert(p.clone());
                }
            }
        } else if l.starts_with("rename") && ret == "0" {
            let (from, to) = (quoted(l, 0), quoted(l, 1));
            if from.ends_with(".part") {
                let part: Vec<&str> = trace
                    .lines()
                    .filter(|l| l.contains(".part") || l.contains("sync("))
                    .collect();
                assert!(
                    synced.contains(&from),
                    "{from} was renamed to {to} without an fsync since it was opened:\n{}",
                    part.join("\n")
                );
                renamed.push(to);
            }
        }
    }
    for f in [
        "snap.3000.xyz",
        "snap.3200.xyz",
        "many.xyz.gz",
        "end.restart",
    ] {
        assert!(
            renamed.iter().any(|r| r == f),
            "no rename to {f} seen: {renamed:?}"
        );
    }
}
