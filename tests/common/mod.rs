//! Shared helpers of the integration tests: run the `sable` binary on a deck in a fresh folder,
//! read the dumps and logs it writes, compare them with LAMMPS's committed outputs.
#![allow(dead_code)]

use sable::io::dump_read::{read_custom, Frame};
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn reference(case: &str) -> PathBuf {
    root().join("reference/lammps").join(case)
}

pub struct Run {
    pub dir: PathBuf,
    pub stdout: String,
    pub stderr: String,
    pub ok: bool,
}

impl Run {
    pub fn log(&self) -> String {
        std::fs::read_to_string(self.dir.join("log.lammps")).unwrap_or_default()
    }
    pub fn path(&self, f: &str) -> String {
        self.dir.join(f).to_string_lossy().to_string()
    }
    pub fn frames(&self, f: &str) -> Vec<Frame> {
        read_custom(&self.path(f))
            .unwrap_or_else(|e| panic!("{e}\nstdout:\n{}\nstderr:\n{}", self.stdout, self.stderr))
    }
}

/// A fresh empty folder for one test.
pub fn fresh_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("runs")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Copy `deck` and `files` into `dir` and run `sable -in deck` there.
fn run_in_dir(dir: PathBuf, deck: &Path, files: &[&Path], extra_args: &[&str]) -> Run {
    let deck_name = deck.file_name().unwrap();
    std::fs::copy(deck, dir.join(deck_name)).unwrap();
    for f in files {
        std::fs::copy(f, dir.join(f.file_name().unwrap())).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_sable"))
        .arg("-in")
        .arg(deck_name)
        .args(extra_args)
        // the control_flow deck prints it through a getenv-style variable
        .env("SABLE_CONTROL_FLOW_TEST", "hello")
        .current_dir(&dir)
        .output()
        .expect("run sable");
    Run {
        dir,
        stdout: String::from_utf8_lossy(&out.stdout).to_string(),
        stderr: String::from_utf8_lossy(&out.stderr).to_string(),
        ok: out.status.success(),
    }
}

/// Copy `files` into a fresh folder and run `sable -in deck` there.
pub fn run_sable(name: &str, deck: &Path, files: &[PathBuf], extra_args: &[&str]) -> Run {
    let files: Vec<&Path> = files.iter().map(|f| f.as_path()).collect();
    run_in_dir(fresh_dir(name), deck, &files, extra_args)
}

/// Runs `deck` with sable (`-log log.lammps`) in a fresh folder `name/<case>` whose sibling
/// `make_pile/` holds the settled pile of reference/lammps/make_pile, as the decks that read
/// `../make_pile/pile.data` expect; `extra` files are copied next to the deck. Panics unless
/// sable succeeds.
pub fn run_beside_pile(name: &str, case: &str, deck: &Path, extra: &[&Path]) -> Run {
    let top = fresh_dir(name);
    let dir = top.join(case);
    let pile = top.join("make_pile");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&pile).unwrap();
    std::fs::copy(
        reference("make_pile").join("pile.data"),
        pile.join("pile.data"),
    )
    .unwrap();
    let r = run_in_dir(dir, deck, extra, &["-log", "log.lammps"]);
    assert!(
        r.ok,
        "sable failed on {deck:?}:\n{}\n{}",
        r.stdout, r.stderr
    );
    r
}

/// Run a LAMMPS reference deck (case folder `reference/lammps/<case>`, deck `in.<case>` and its
/// data files) through sable, unchanged.
pub fn run_reference_deck(case: &str) -> Run {
    let dir = reference(case);
    let mut data = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("data.")
        {
            data.push(p);
        }
    }
    let r = run_sable(
        &format!("ref-{case}"),
        &dir.join(format!("in.{case}")),
        &data,
        &["-log", "log.lammps"],
    );
    assert!(r.ok, "sable failed on {case}:\n{}\n{}", r.stdout, r.stderr);
    r
}

/// Largest difference between two sets of frames, per column, relative to the largest magnitude
/// of that column in the frame (so values crossing zero are compared on the column's scale).
/// Atoms are matched by id, frames by step; positions are compared modulo the periodic box.
pub struct Diff {
    pub worst_rel: f64,
    pub where_: String,
    pub frames: usize,
}

pub fn compare_frames(a: &[Frame], b: &[Frame], columns: &[&str]) -> Diff {
    let bmap: std::collections::HashMap<i64, &Frame> = b.iter().map(|f| (f.step, f)).collect();
    let mut worst = 0.0f64;
    let mut where_ = String::new();
    let mut n = 0;
    for fa in a {
        let fb = bmap
            .get(&fa.step)
            .unwrap_or_else(|| panic!("step {} missing from the second dump", fa.step));
        let ra = fa.by_id().unwrap();
        let rb = fb.by_id().unwrap();
        assert_eq!(
            ra.keys().collect::<Vec<_>>(),
            rb.keys().collect::<Vec<_>>(),
            "different atom ids at step {}",
            fa.step
        );
        n += 1;
        let periodic: Vec<bool> = fa.boundary.split_whitespace().map(|s| s == "pp").collect();
        for c in columns {
            let (ka, kb) = (
                fa.col(c).unwrap_or_else(|| panic!("no column {c}")),
                fb.col(c).unwrap(),
            );
            let scale = ra
                .values()
                .map(|r| r[ka].abs())
                .fold(0.0, f64::max)
                .max(1e-300);
            let dim = ["x", "y", "z"].iter().position(|x| x == c);
            for (id, r) in &ra {
                let mut d = (r[ka] - rb[id][kb]).abs();
                if let Some(k) = dim {
                    if periodic.get(k) == Some(&true) {
                        let l = fa.hi[k] - fa.lo[k];
                        d = d.min((d - l).abs());
                    }
                }
                let rel = d / scale;
                if rel > worst {
                    worst = rel;
                    where_ = format!(
                        "step {} atom {id} column {c}: {} vs {}",
                        fa.step, r[ka], rb[id][kb]
                    );
                }
            }
        }
    }
    Diff {
        worst_rel: worst,
        where_,
        frames: n,
    }
}

/// Panics unless two texts (dumps) are byte-identical, naming the first differing line of each.
pub fn assert_same_text(a: &str, b: &str, what: &str, name_a: &str, name_b: &str) {
    if a != b {
        let line = a
            .lines()
            .zip(b.lines())
            .position(|(x, y)| x != y)
            .unwrap_or(0);
        panic!(
            "{what}: {name_b} differs from {name_a} at dump line {}:\n  {name_a}: {}\n  {name_b}: {}",
            line + 1,
            a.lines().nth(line).unwrap_or(""),
            b.lines().nth(line).unwrap_or("")
        );
    }
}

/// The LAMMPS wrapper (scripts/lmp, installed by scripts/install-lammps.sh when missing), or
/// None (skip) when LAMMPS cannot be installed outside CI; under CI=true the test fails instead.
pub fn lammps() -> Option<PathBuf> {
    let ok = Command::new(root().join("scripts/install-lammps.sh"))
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if ok {
        return Some(root().join("scripts/lmp"));
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "LAMMPS is needed for this test and could not be installed (scripts/install-lammps.sh)"
        );
    }
    eprintln!("LAMMPS not available: test skipped");
    None
}

/// Run `deck` (as in.deck, with the files `(name, text)` beside it) through LAMMPS and then
/// sable, each in its own fresh folder `{name}-lammps`, `{name}-sable`, with `-log log.lammps`;
/// each must succeed. None without LAMMPS (which fails instead under CI=true, see [`lammps`]).
pub fn both_ok(name: &str, deck: &str, files: &[(&str, &str)]) -> Option<(Run, Run)> {
    let lmp = lammps()?;
    let mut out = Vec::new();
    for who in ["lammps", "sable"] {
        let dir = fresh_dir(&format!("{name}-{who}"));
        std::fs::write(dir.join("in.deck"), deck).unwrap();
        for (f, text) in files {
            std::fs::write(dir.join(f), text).unwrap();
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
        let r = Run {
            dir,
            stdout: String::from_utf8_lossy(&o.stdout).to_string(),
            stderr: String::from_utf8_lossy(&o.stderr).to_string(),
            ok: o.status.success(),
        };
        assert!(r.ok, "{who} failed on {name}:\n{}\n{}", r.stdout, r.stderr);
        out.push(r);
    }
    let s = out.pop().unwrap();
    let l = out.pop().unwrap();
    Some((l, s))
}
