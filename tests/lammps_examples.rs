//! LAMMPS's own granular decks, run unchanged (issue 19): the decks come from the installed
//! LAMMPS package (scripts/install-lammps.sh puts the PyPI `lammps` package in V/, with its
//! benchmark decks under `lammps/share/lammps/bench/`), are copied into a fresh folder and run
//! there by LAMMPS 22 Jul 2025 and by sable; the thermo tables are compared to the printed
//! digit. Without LAMMPS these tests skip, except under CI=true, where they fail.

mod common;
use common::*;
use std::path::PathBuf;
use std::process::Command;

/// The benchmark folder of the installed LAMMPS package (`V/lib/python3.X/site-packages/lammps/
/// share/lammps/bench`), or None (skip) when LAMMPS is not installed outside CI.
fn bench_dir() -> Option<PathBuf> {
    lammps()?;
    let lib = root().join("V/lib");
    let dir = std::fs::read_dir(&lib)
        .unwrap_or_else(|e| panic!("{}: {e}", lib.display()))
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("site-packages/lammps/share/lammps/bench"))
        .find(|p| p.join("in.chute").is_file());
    Some(dir.unwrap_or_else(|| {
        panic!(
            "no lammps/share/lammps/bench/in.chute under {}",
            lib.display()
        )
    }))
}

/// Runs `deck` of the benchmark folder, with `files` beside it, through `who` ("lammps" or
/// "sable") on one thread in a fresh folder; `args` go on the command line.
fn run_bench(who: &str, deck: &str, files: &[&str], args: &[&str]) -> Run {
    let bench = bench_dir().expect("checked by the caller");
    let dir = fresh_dir(&format!("examples-{deck}-{who}"));
    for f in std::iter::once(&deck).chain(files) {
        std::fs::copy(bench.join(f), dir.join(f)).unwrap();
    }
    let mut c = if who == "lammps" {
        Command::new(root().join("scripts/lmp"))
    } else {
        Command::new(env!("CARGO_BIN_EXE_sable"))
    };
    let o = c
        .args(["-in", deck, "-log", "log.lammps"])
        .args(args)
        .env("OMP_NUM_THREADS", "1")
        .current_dir(&dir)
        .output()
        .unwrap();
    let r = Run {
        dir,
        stdout: String::from_utf8_lossy(&o.stdout).to_string(),
        stderr: String::from_utf8_lossy(&o.stderr).to_string(),
        ok: o.status.success(),
    };
    assert!(r.ok, "{who} failed on {deck}:\n{}\n{}", r.stdout, r.stderr);
    r
}

/// The thermo tables of a screen output: each header line and the rows under it, as printed.
fn thermo_tables(screen: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut in_table = false;
    for l in screen.lines() {
        let t = l.trim_start();
        if t.starts_with("Step ") {
            in_table = true;
            v.push(l.trim_end().to_string());
        } else if in_table
            && t.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<i64>().is_ok())
        {
            v.push(l.trim_end().to_string());
        } else {
            in_table = false;
        }
    }
    v
}

/// `bench/in.chute` (32,000 beads down a chute inclined at 26 degrees, a frozen base of type 2,
/// `group active subtract all bottom`, `neigh_modify exclude group`, `fix gravity ... chute`)
/// runs unchanged, and its thermo table (step, atoms, ke, erotate/sphere, volume at steps 0 and
/// 100) is LAMMPS's to every printed digit: at step 100 KinEng 784292.08, c_1 1571.0968, Volume
/// 29834.707, the numbers the issue quotes from LAMMPS.
#[test]
fn bench_chute_runs_unchanged_as_lammps() {
    if bench_dir().is_none() {
        return;
    }
    let l = run_bench("lammps", "in.chute", &["data.chute"], &[]);
    let s = run_bench("sable", "in.chute", &["data.chute"], &[]);
    let (tl, ts) = (thermo_tables(&l.stdout), thermo_tables(&s.stdout));
    assert_eq!(tl.len(), 3, "LAMMPS's thermo table:\n{}", l.stdout);
    assert_eq!(ts, tl, "sable's thermo table differs from LAMMPS's");
    let last: Vec<&str> = ts[2].split_whitespace().collect();
    assert_eq!(
        last,
        ["100", "32000", "784292.08", "1571.0968", "29834.707"]
    );
}
