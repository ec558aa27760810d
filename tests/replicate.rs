//! `replicate` against real LAMMPS 22 Jul 2025 (issue 19): LAMMPS's own benchmark
//! `bench/in.chute.scaled`, unchanged, scaled 2 x 2 (thermo to every printed digit), the atoms
//! right after a replicate of beads with image flags (dumps byte for byte, with and without
//! `sort id`, for no keyword, `bbox` and `bond/periodic`), and which fixes and computes both
//! refuse. LAMMPS is installed by scripts/install-lammps.sh when missing; without it these tests
//! skip, except under CI=true, where they fail.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Run `deck` (a file in `dir`) in `dir` with LAMMPS or sable, with `args` after it.
fn run_in(lammps: Option<&Path>, dir: &Path, deck: &str, args: &[&str]) -> Run {
    let mut c = match lammps {
        Some(l) => Command::new(l),
        None => Command::new(env!("CARGO_BIN_EXE_sable")),
    };
    let o = c
        .args(["-in", deck, "-log", "log.lammps"])
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    Run {
        dir: dir.to_path_buf(),
        stdout: String::from_utf8_lossy(&o.stdout).to_string(),
        stderr: String::from_utf8_lossy(&o.stderr).to_string(),
        ok: o.status.success(),
    }
}

/// The benchmark folder of the installed LAMMPS package (V/lib/python3.*/site-packages/lammps/
/// share/lammps/bench).
fn bench_dir() -> PathBuf {
    let lib = root().join("V/lib");
    for e in std::fs::read_dir(&lib).unwrap() {
        let p = e
            .unwrap()
            .path()
            .join("site-packages/lammps/share/lammps/bench");
        if p.join("in.chute.scaled").is_file() {
            return p;
        }
    }
    panic!("no bench/in.chute.scaled under {lib:?}");
}

/// The thermo table of a screen output: the header and rows, from `Step` to `Loop time`.
fn thermo_rows(s: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut on = false;
    for l in s.lines() {
        let t = l.trim_start();
        if t.starts_with("Step") {
            on = true;
        }
        if t.starts_with("Loop time") {
            on = false;
        }
        if on && !t.starts_with("WARNING") {
            v.push(l.trim_end().to_string());
        }
    }
    v
}

#[test]
fn chute_benchmark_scaled_2x2_as_lammps() {
    let Some(lmp) = lammps() else { return };
    let bench = bench_dir();
    let mut out = Vec::new();
    for who in ["lammps", "sable"] {
        let dir = fresh_dir(&format!("replicate-chute-{who}"));
        for f in ["in.chute.scaled", "data.chute"] {
            std::fs::copy(bench.join(f), dir.join(f)).unwrap();
        }
        let exe = (who == "lammps").then_some(lmp.as_path());
        let r = run_in(
            exe,
            &dir,
            "in.chute.scaled",
            &["-var", "x", "2", "-var", "y", "2"],
        );
        assert!(r.ok, "{who} failed:\n{}\n{}", r.stdout, r.stderr);
        out.push(r);
    }
    let (l, s) = (thermo_rows(&out[0].stdout), thermo_rows(&out[1].stdout));
    assert_eq!(l.len(), 3, "LAMMPS's thermo table:\n{}", out[0].stdout);
    assert!(l[1].contains("128000"), "4 x 32000 atoms: {l:?}");
    assert_eq!(l, s, "thermo of in.chute.scaled -var x 2 -var y 2");
}

const BEADS: &str = "LAMMPS data file: beads with image flags

7 atoms
2 atom types

-1.5 2.5 xlo xhi
0 3.3 ylo yhi
0 4 zlo zhi

Atoms

1 1 1.0 1.0 0.1 0.2 0.5 0 0 0
2 1 0.8 2.0 2.4999999 3.2 1.5 1 -1 0
3 2 1.2 1.0 -1.5 0.0 2.5 -2 3 0
4 1 0.9 1.5 0.7 1.7 3.5 33 0 0
5 2 1.0 1.0 1.3 2.9 1.0 -1 1 0
9 1 0.7 3.0 -0.3 0.4 2.2 0 2 0
6 1 1.1 1.0 2.0 1.1 0.9 5 -4 0

Velocities

1 0.1 0.2 0.3 1 2 3
2 -0.5 0 0.25 0 0 1
3 0 0 0 0 0 0
4 1e-3 2e-3 -3e-3 0.5 0.5 0.5
5 7 8 9 -1 -2 -3
9 0.3 0.3 0.3 0 1 0
6 -1 -2 -3 4 5 6
";

/// Beads with image flags from -4 to 33, IDs with a gap (maxtag 9 of 7 atoms), a shrink-wrapped
/// top: replicated 2 3 1, then dumped at once, unsorted (LAMMPS's order) and sorted, all atoms
/// and a group (the masks), with the box bounds to 17 digits.
fn beads_deck(keyword: &str) -> String {
    format!(
        "units lj
atom_style sphere
boundary p p fs
read_data data.beads
group light type 1
replicate 2 3 1 {keyword}
write_dump all custom all.dump id type x y z ix iy iz vx vy vz omegax omegay omegaz radius mass
write_dump all custom sorted.dump id type x y z ix iy iz vx modify sort id format float %.17g
write_dump light custom light.dump id type x y z ix iy iz modify format float %.17g
write_dump all custom full.dump id type x y z ix iy iz vx vy vz omegax omegay omegaz radius mass modify format float %.17g
print \"natoms $(count(all)) $(atoms) box $(xlo:%.17g) $(xhi:%.17g) $(ylo:%.17g) $(yhi:%.17g) $(zlo:%.17g) $(zhi:%.17g)\"
"
    )
}

#[test]
fn replicated_beads_dump_as_lammps() {
    let Some(lmp) = lammps() else { return };
    for (name, keyword) in [("plain", ""), ("bbox", "bbox"), ("bond", "bond/periodic")] {
        let mut runs = Vec::new();
        for who in ["lammps", "sable"] {
            let dir = fresh_dir(&format!("replicate-beads-{name}-{who}"));
            std::fs::write(dir.join("data.beads"), BEADS).unwrap();
            std::fs::write(dir.join("in.rep"), beads_deck(keyword)).unwrap();
            let exe = (who == "lammps").then_some(lmp.as_path());
            let r = run_in(exe, &dir, "in.rep", &[]);
            assert!(r.ok, "{who} {name} failed:\n{}\n{}", r.stdout, r.stderr);
            runs.push(r);
        }
        for f in ["all.dump", "sorted.dump", "light.dump", "full.dump"] {
            let a = std::fs::read_to_string(runs[0].dir.join(f)).unwrap();
            let b = std::fs::read_to_string(runs[1].dir.join(f)).unwrap();
            // 6 x 7 atoms, of which 6 x 5 are of type 1 (group light)
            let n = if f == "light.dump" { "30" } else { "42" };
            assert_eq!(a.lines().nth(3), Some(n), "{name} {f}: the atom count");
            assert_same_text(
                &a,
                &b,
                &format!("replicate 2 3 1 {keyword}: {f}"),
                "LAMMPS",
                "sable",
            );
        }
        let line = |r: &Run| {
            r.stdout
                .lines()
                .find(|l| l.starts_with("natoms"))
                .map(String::from)
                .unwrap_or_default()
        };
        assert_eq!(line(&runs[0]), line(&runs[1]), "{name}: counts and box");
    }
}

#[test]
fn refusals_as_lammps() {
    let Some(lmp) = lammps() else { return };
    let head =
        "units lj\natom_style sphere\nboundary p p fs\nread_data data.beads\ncomm_modify vel yes\n";
    let history = "pair_style gran/hooke/history 2000 NULL 50 NULL 0.5 0\npair_coeff * *\n";
    // (name, commands before the replicate, refused?)
    let cases = [
        ("wall", "fix w all wall/gran hooke 2000 NULL 50 NULL 0.5 0 zplane 0 NULL\n".to_string(), true),
        ("wallhist", "fix w all wall/gran hooke/history 2000 NULL 50 NULL 0.5 0 zplane 0 NULL\n".into(), true),
        ("move", "fix m all move linear 1 0 0\n".into(), true),
        ("aveatom", "fix a all ave/atom 1 1 1 vx\n".into(), true),
        ("msd", "compute m all msd\n".into(), true),
        ("displace", "compute d all displace/atom\n".into(), true),
        ("history-run", format!("{history}run 0 post no\n"), true),
        ("history-norun", history.to_string(), false),
        (
            "history-replaced",
            format!("{history}run 0 post no\npair_style gran/hooke 2000 NULL 50 NULL 0.5 0\npair_coeff * *\n"),
            false,
        ),
        ("plain-fixes", "fix g all gravity 1 vector 0 0 -1\nfix n all nve/sphere\nfix f all freeze\nfix v all viscous 1\n".into(), false),
    ];
    for (name, setup, refused) in cases {
        let deck = format!("{head}{setup}replicate 2 1 1\nprint \"count $(count(all))\"\n");
        let mut runs = Vec::new();
        for who in ["lammps", "sable"] {
            let dir = fresh_dir(&format!("replicate-refuse-{name}-{who}"));
            std::fs::write(dir.join("data.beads"), BEADS).unwrap();
            std::fs::write(dir.join("in.rep"), &deck).unwrap();
            let exe = (who == "lammps").then_some(lmp.as_path());
            runs.push(run_in(exe, &dir, "in.rep", &[]));
        }
        let (l, s) = (&runs[0], &runs[1]);
        let said = |r: &Run, what: &str| (r.stdout.clone() + &r.stderr).contains(what);
        assert_eq!(
            said(
                l,
                "Cannot replicate with fixes that store per-atom quantities"
            ),
            refused,
            "{name}: LAMMPS\n{}",
            l.stdout
        );
        assert_eq!(
            said(
                s,
                "cannot replicate with fixes that store per-atom quantities"
            ),
            refused,
            "{name}: sable\n{}\n{}",
            s.stdout,
            s.stderr
        );
        assert_eq!(s.ok, !refused, "{name}: sable's exit status");
        if !refused {
            assert!(
                said(l, "count 14") && said(s, "count 14"),
                "{name}: 14 atoms"
            );
        }
    }
}
