//! `sable analyze` as a new user meets it (issue 17, points 3-6 and 13): every help is its
//! own and exits 0, options and dump arguments are shared, a failed analysis leaves no folder,
//! each analysis with its default figures stays within a memory bound, dumps without a box
//! (dump xyz) take it from the run's log, frames off the step grid are left out, and the
//! figures' ticks, lines and colours.

mod common;
use common::*;
use sable::analyze::frames::{on_grid, step_grid};
use sable::analyze::plot::{self, Axis, Figure, Kind, Series};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

fn sable(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// A reproducible generator (xorshift64*) with Gaussian and Student's t (ν = 4) draws.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    fn student4(&mut self) -> f64 {
        let z = self.gauss();
        let c: f64 = (0..4).map(|_| self.gauss().powi(2)).sum();
        z / (c / 4.0).sqrt()
    }
}

/// One snapshot of `dump custom ... id type x y z` (no image flags), wrapped into the periodic
/// 20 x 20 box centred on 0, as the report's deck writes it.
fn snapshot(step: i64, pos: &[[f64; 3]]) -> String {
    let mut s = format!(
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp fm\n-10 10\n-10 10\n-0.5 200\nITEM: ATOMS id type x y z\n",
        pos.len()
    );
    for (i, p) in pos.iter().enumerate() {
        let w = |v: f64| (v + 10.0).rem_euclid(20.0) - 10.0;
        s.push_str(&format!("{} 1 {} {} {}\n", i + 1, w(p[0]), w(p[1]), p[2]));
    }
    s
}

fn write_gz(path: &Path, text: &str) {
    let f = std::fs::File::create(path).unwrap();
    let mut g = flate2::write::GzEncoder::new(f, flate2::Compression::fast());
    g.write_all(text.as_bytes()).unwrap();
    g.finish().unwrap();
}

/// A pile of `n` beads in layers of 400 (20 x 20) moving by Student's t steps that grow with
/// height, `nf` frames 6300 steps apart, one gzip file per frame (dump_vib_STEP.gz). With
/// `outlier`, bead 8 runs 3 diameters per frame along x (a bead shot off the surface): the
/// displacements then span far beyond their width.
fn pile(dir: &Path, n: usize, nf: usize, outlier: bool) -> Vec<Vec<[f64; 3]>> {
    std::fs::create_dir_all(dir).unwrap();
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut p: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let (k, layer) = (i % 400, i / 400);
            [
                (k % 20) as f64 - 9.5 + 0.1 * (rng.uniform() - 0.5),
                (k / 20) as f64 - 9.5 + 0.1 * (rng.uniform() - 0.5),
                0.5 + 0.95 * layer as f64,
            ]
        })
        .collect();
    let mut all = Vec::new();
    for f in 0..nf {
        write_gz(
            &dir.join(format!("dump_vib_{}.gz", f * 6300)),
            &snapshot(f as i64 * 6300, &p),
        );
        all.push(p.clone());
        for (i, q) in p.iter_mut().enumerate() {
            let s = 0.01 * (1.0 + q[2] / 10.0);
            q[0] += s * rng.student4();
            q[1] += s * rng.student4();
            if outlier && i == 7 {
                q[0] += 3.0;
            }
        }
    }
    all
}

/// Every analysis with its defaults, as `sable analyze NAME DUMPS --out OUT`.
const ANALYSES: &[&[&str]] = &[
    &["phi", "--bottom", "2", "--surface", "1"],
    &["voronoi", "--bottom", "1", "--top", "1"],
    &["displacement"],
    &["trajectory", "--pick-layers", "1,3,5"],
    &["msd", "--layers", "each"],
];

fn font_found() -> bool {
    std::env::var("SABLE_FONT").is_ok()
        || [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        ]
        .iter()
        .any(|f| Path::new(f).is_file())
}

/// Each analysis with its default figures under a limit of 1 GB of address space (`ulimit -v`,
/// RLIMIT_AS). The data are small (2,000 beads, 11 frames: the test takes a second), but with a
/// bead shot far off: the δx figure's log axis then reached the fits' tails near 1e-300, and
/// plotters' log axis listed ticks until the machine's 24 GB were gone (issue 17, point 3; on
/// the code before the fix this test ends in an allocation failure at 4 GB).
#[test]
fn every_analysis_with_its_figures_stays_under_1_gb() {
    if !font_found() {
        eprintln!("no TrueType font: the figures are left out, so is this test");
        return;
    }
    let dir = fresh_dir("analyze-memory");
    pile(&dir.join("dump"), 2000, 11, true);
    let pattern = dir.join("dump").join("dump_vib_*.gz");
    for a in ANALYSES {
        let out = dir.join(format!("out-{}", a[0]));
        let mut cmd = Command::new("sh");
        cmd.arg("-c")
            .arg("ulimit -v 1048576 && exec \"$@\"")
            .arg("sh")
            .arg(env!("CARGO_BIN_EXE_sable"))
            .arg("analyze")
            .args(&a[..1])
            .arg(&pattern)
            .args(&a[1..])
            .arg("--out")
            .arg(&out)
            .env("OMP_NUM_THREADS", "2")
            .env("MALLOC_ARENA_MAX", "2");
        let o = cmd.output().unwrap();
        let (so, se) = (
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr),
        );
        assert!(
            o.status.success(),
            "{a:?} under 1 GB: {:?}\n{so}\n{se}",
            o.status
        );
        let pngs = std::fs::read_dir(&out)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "png")
            })
            .count();
        assert!(pngs >= 1, "{a:?}: no figure drawn\n{so}\n{se}");
        if a[0] == "displacement" {
            // the outlier is named, and the tables hold %g numbers, never 300-digit decimals
            assert!(so.contains("beyond the histogram's range"), "{so}");
            let t = std::fs::read_to_string(out.join("histograms.csv")).unwrap();
            let longest = t.split([',', '\n']).map(|f| f.len()).max().unwrap_or(0);
            assert!(longest <= 24, "a field of {longest} characters");
        }
    }
}

/// `sable --help` lists every subcommand and the run's options, exits 0; each subcommand's and
/// each analysis's `--help` exits 0 and is its own (names itself and its own options, not
/// another's).
#[test]
fn every_help_is_its_own_and_exits_0() {
    for h in ["--help", "-h", "-help"] {
        let (code, so, se) = sable(&[h]);
        assert_eq!(code, 0, "sable {h}: {se}");
        for w in [
            "check",
            "translate",
            "compare",
            "analyze",
            "units",
            "commands",
            "-in",
            "-var",
            "-log",
            "-stop-after",
        ] {
            assert!(so.contains(w), "sable {h} does not mention {w}:\n{so}");
        }
    }
    // (arguments, what the text must hold, what it must not)
    let cases: &[(&[&str], &[&str], &[&str])] = &[
        (&["check", "--help"], &["sable check DECK", "-var"], &[]),
        (&["translate", "--help"], &["sable translate DECK"], &[]),
        (&["compare", "--help"], &["sable compare A B", "--tol"], &[]),
        (&["units", "--help"], &["sable units", "--density"], &[]),
        (&["commands", "--help"], &["sable commands"], &[]),
        (
            &["analyze", "--help"],
            &["phi", "voronoi", "displacement", "trajectory", "msd"],
            &[],
        ),
        (
            &["analyze", "phi", "--help"],
            &["sable analyze phi", "--slices", "--out", "--box"],
            &["--pool", "--lags"],
        ),
        (
            &["analyze", "voronoi", "--help"],
            &["sable analyze voronoi", "--vmin", "--out", "--no-plots"],
            &["--slices"],
        ),
        (
            &["analyze", "displacement", "--help"],
            &["sable analyze displacement", "--pool", "--interval"],
            &["--pick-layers"],
        ),
        (
            &["analyze", "trajectory", "--help"],
            &["sable analyze trajectory", "--pick-layers", "--ids"],
            &["--pool", "--interval"],
        ),
        (
            &["analyze", "msd", "--help"],
            &["sable analyze msd", "--lags", "--com", "--all-frames"],
            &["--pool", "--vmin"],
        ),
        (&["help", "msd"], &[], &[]),
    ];
    for (args, has, hasnt) in cases {
        let (code, so, se) = sable(args);
        if args[0] == "help" {
            // `sable help SUB` for a SUB that does not exist is an error (2)
            assert_eq!(code, 2, "{args:?}: {so}{se}");
            continue;
        }
        assert_eq!(code, 0, "{args:?}: {se}");
        for w in *has {
            assert!(so.contains(w), "{args:?} lacks {w}:\n{so}");
        }
        for w in *hasnt {
            assert!(!so.contains(w), "{args:?} holds another's {w}:\n{so}");
        }
    }
    let (code, so, _) = sable(&["help", "check"]);
    assert!(code == 0 && so.contains("sable check DECK"), "{so}");
    // a mistyped subcommand is named, with the near one
    let (code, _, se) = sable(&["analyse", "msd"]);
    assert!(code == 2 && se.contains("'sable analyze'"), "{se}");
}

/// An analysis that fails (a dump with a word for a coordinate) leaves no output folder behind.
#[test]
fn a_failed_analysis_leaves_no_output_folder() {
    let dir = fresh_dir("analyze-no-folder");
    let bad = dir.join("bad.dump");
    std::fs::write(
        &bad,
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp fm\n0 5\n0 5\n0 5\nITEM: ATOMS id type x y z\n1 1 1 1 1\n2 1 2 two 1\n",
    )
    .unwrap();
    for a in ANALYSES {
        let out = dir.join(format!("out-{}", a[0]));
        let mut args: Vec<&str> = vec!["analyze", a[0], bad.to_str().unwrap()];
        args.extend(&a[1..]);
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 1, "{a:?}: {so}{se}");
        assert!(se.contains("bad.dump:11"), "{a:?}: {se}");
        assert!(!out.exists(), "{a:?} left {}", out.display());
    }
}

/// A quoted pattern, the list the shell expands it to, and the folder give the same tables, for
/// every analysis (voronoi refused the quoted pattern).
#[test]
fn quoted_patterns_expanded_lists_and_folders_alike() {
    let dir = fresh_dir("analyze-patterns");
    let frames = pile(&dir.join("dump"), 2000, 6, false);
    // the deck's dump xyz beside the frames, as the report's run writes it: a folder's dump
    // custom files are read, this one named and left out
    let mut xyz = String::new();
    for (k, p) in frames.iter().enumerate().step_by(5) {
        xyz.push_str(&format!("{}\n Atoms. Timestep: {}\n", p.len(), k * 6300));
        for q in p {
            xyz.push_str(&format!("1 {} {} {}\n", q[0], q[1], q[2]));
        }
    }
    write_gz(&dir.join("dump").join("xyz_vib.gz"), &xyz);
    let mut files: Vec<PathBuf> = (0..6)
        .map(|f| dir.join("dump").join(format!("dump_vib_{}.gz", f * 6300)))
        .collect();
    files.reverse(); // the shell sorts by name, not step: the frames are sorted by step
    let pattern = dir.join("dump").join("dump_vib_*.gz");
    let table = |a: &[&str]| match a[0] {
        "phi" => "phi_time.csv",
        "voronoi" => "summary.csv",
        "displacement" => "fits.csv",
        "trajectory" => "trajectory.csv",
        _ => "msd.csv",
    };
    for a in ANALYSES {
        let mut got = Vec::new();
        let sources: [Vec<String>; 3] = [
            vec![pattern.display().to_string()],
            files.iter().map(|f| f.display().to_string()).collect(),
            vec![dir.join("dump").display().to_string()],
        ];
        for (k, src) in sources.iter().enumerate() {
            let out = dir.join(format!("out-{}-{k}", a[0]));
            let mut args: Vec<&str> = vec!["analyze", a[0]];
            args.extend(src.iter().map(|s| s.as_str()));
            args.extend(&a[1..]);
            args.extend(["--label", "r", "--no-plots", "--out", out.to_str().unwrap()]);
            if a[0] == "voronoi" {
                args.retain(|w| *w != "--label" && *w != "r");
                args.extend(["--labels", "r"]);
            }
            let (code, so, se) = sable(&args);
            assert_eq!(code, 0, "{a:?} {k}: {so}{se}");
            if k == 2 {
                assert!(
                    format!("{so}{se}").contains("xyz_vib.gz"),
                    "{a:?}: {so}{se}"
                );
            }
            got.push(std::fs::read_to_string(out.join(table(a))).unwrap());
        }
        assert_eq!(got[0], got[1], "{a:?}: pattern and list differ");
        assert_eq!(got[0], got[2], "{a:?}: pattern and folder differ");
    }
}

/// The pour deck's own dump (`dump xyz`, no box): the analyses take the box from the run's
/// log.lammps beside it and say so, or from --box. A real sable run of a small pour: 300 beads
/// in a periodic 6 x 6 box, frames every 1000 steps. The check is the volume: the slices' Φ_h
/// integrated over the height times the box's area Lx·Ly is the beads' volume N·π/6 (the
/// sections are exact, the slices sample them 3000 times over the height), to 1e-3; a wrong
/// box area would be off by its ratio.
#[test]
fn dump_xyz_takes_the_box_of_its_run() {
    let dir = fresh_dir("analyze-xyz");
    let deck = "atom_style sphere
boundary p p fm
newton off
communicate single vel yes
units si
region reg block -3 3 -3 3 -0.5 40 units box
create_box 1 reg
neighbor 0.2 bin
neigh_modify delay 0
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0
pair_coeff * *
timestep 0.001
fix 1 all nve/sphere
fix 2 all gravity 1 vector 0 0 -1
fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0
region slab block -2.5 2.5 -2.5 2.5 10 35 units box
fix insert all pour 300 1 300719 diam 1 1 vol 0.3 100 dens 1 1 region slab
thermo 1000
dump 1 all xyz 1000 pour.xyz
run 6000
";
    std::fs::write(dir.join("in.pour"), deck).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.pour"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let xyz = dir.join("pour.xyz");
    let volume = |out: &Path, so: &str| {
        // beads followed: those in every frame (the pour inserts in batches)
        let n: f64 = so
            .split(" atoms from ")
            .next()
            .and_then(|s| s.rsplit("of ").next())
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("no count of beads followed in\n{so}"));
        let t = std::fs::read_to_string(out.join("profile.csv")).unwrap();
        let rows: Vec<Vec<f64>> = t
            .lines()
            .skip(1)
            .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
            .collect();
        let dz = rows[1][0] - rows[0][0];
        let v: f64 = rows.iter().map(|r| r[3]).sum::<f64>() * dz * 36.0;
        (v, n * std::f64::consts::PI / 6.0)
    };
    let out = dir.join("phi");
    let (code, so, se) = sable(&[
        "analyze",
        "phi",
        xyz.to_str().unwrap(),
        "--bulk",
        "0:40",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    let said = so
        .lines()
        .find(|l| l.contains("box of the dump xyz"))
        .unwrap_or_else(|| panic!("the box's source is not said:\n{so}"));
    assert!(
        said.contains("(-3 -3 -0.5) to (3 3 40)") && said.contains("log.lammps line"),
        "{said}"
    );
    assert!(said.contains("p p fm"), "{said}");
    let (v, want) = volume(&out, &so);
    assert!((v / want - 1.0).abs() < 1e-3, "volume {v} for {want}");
    // --box says so, and gives the same
    let out2 = dir.join("phi-box");
    let (code, so2, se) = sable(&[
        "analyze",
        "phi",
        xyz.to_str().unwrap(),
        "--box",
        "-3",
        "3",
        "-3",
        "3",
        "-0.5",
        "40",
        "--bulk",
        "0:40",
        "--no-plots",
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so2}{se}");
    assert!(so2.contains("from --box"), "{so2}");
    assert_eq!(
        std::fs::read_to_string(out.join("profile.csv")).unwrap(),
        std::fs::read_to_string(out2.join("profile.csv")).unwrap()
    );
    // voronoi reads it too (the beads of the last frames, all kept)
    let (code, so3, se) = sable(&[
        "analyze",
        "voronoi",
        xyz.to_str().unwrap(),
        "--from",
        "5000",
        "--all",
        "--no-plots",
        "--out",
        dir.join("voronoi").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so3}{se}");
    assert!(
        so3.contains("box of the dump xyz") && so3.contains("log.lammps line"),
        "{so3}"
    );
    // without the log, the error says what to give
    std::fs::remove_file(dir.join("log.lammps")).unwrap();
    let (code, _, se) = sable(&["analyze", "msd", xyz.to_str().unwrap(), "--no-plots"]);
    assert_eq!(code, 1);
    assert!(se.contains("--box") && se.contains("log.lammps"), "{se}");
}

/// A frame written at Ctrl-C (step 13537 among dumps every 6300 steps) is left out, with a
/// warning naming its file and step, by the analyses that read every frame (phi's time series,
/// msd's heights, voronoi's snapshots); --all-frames keeps it.
#[test]
fn frames_off_the_step_grid_are_left_out_with_a_warning() {
    let dir = fresh_dir("analyze-grid");
    let frames = pile(&dir.join("dump"), 1200, 6, false);
    write_gz(
        &dir.join("dump").join("dump_vib_13537.gz"),
        &snapshot(13537, &frames[2]),
    );
    let pattern = dir.join("dump").join("dump_vib_*.gz");
    let p = pattern.to_str().unwrap();
    for (a, table, rows) in [
        (
            &["phi", "--bottom", "1", "--surface", "1"][..],
            "phi_time.csv",
            6,
        ),
        (&["msd"][..], "height.csv", 6),
        (
            &["voronoi", "--bottom", "1", "--top", "1"][..],
            "cells.csv",
            6 * 1200,
        ),
    ] {
        for all in [false, true] {
            let out = dir.join(format!("out-{}-{all}", a[0]));
            let mut args = vec!["analyze", a[0], p];
            args.extend(&a[1..]);
            args.extend(["--no-plots", "--out", out.to_str().unwrap()]);
            if all {
                args.push("--all-frames");
            }
            let (code, so, se) = sable(&args);
            assert_eq!(code, 0, "{a:?}: {so}{se}");
            let n = std::fs::read_to_string(out.join(table))
                .unwrap()
                .lines()
                .count()
                - 1;
            if all {
                assert_eq!(n, rows + rows / 6, "{a:?} --all-frames: {n} rows");
                assert!(!se.contains("warning"), "{se}");
            } else {
                assert_eq!(n, rows, "{a:?}: {n} rows\n{so}{se}");
                assert!(
                    se.contains("warning") && se.contains("dump_vib_13537.gz step 13537"),
                    "{a:?}: {se}"
                );
            }
        }
    }
}

#[test]
fn step_grid_of_a_series() {
    let every: Vec<i64> = (0..10).map(|k| k * 6300).collect();
    assert!(on_grid(&every).iter().all(|&g| g));
    // an interrupt frame among them
    let mut s = every.clone();
    s.push(13537);
    let on = on_grid(&s);
    assert_eq!(on.iter().filter(|&&g| !g).count(), 1);
    assert!(!on[s.len() - 1]);
    assert_eq!(step_grid(&s), Some((6300, 0)));
    // a run resumed from that frame: its first dump is at the interrupt step, the others on
    // the dumps' multiples of 6300
    let resumed = [13537, 18900, 25200, 31500, 37800];
    assert_eq!(on_grid(&resumed), [false, true, true, true, true]);
    // a missing frame doubles one spacing: every frame is still on the grid
    assert!(on_grid(&[0, 100, 300, 400, 500]).iter().all(|&g| g));
    // too few frames to tell a grid: all kept
    assert!(on_grid(&[0, 100, 137]).iter().all(|&g| g));
}

#[test]
fn tick_labels_and_csv_numbers() {
    // a tick at 3.47e-18 on an axis from -1 to 1 prints 0; ticks are k x step, 0 exactly 0
    assert_eq!(plot::tick_label(3.47e-18, 0.2), "0");
    assert_eq!(plot::tick_label(-1.2e-17, 0.02), "0");
    let (t, step) = plot::linear_ticks(-1.0, 1.0, 8);
    assert_eq!(step, 0.5);
    assert!(t.contains(&0.0), "{t:?}");
    let labels: Vec<String> = t.iter().map(|&v| plot::tick_label(v, step)).collect();
    assert_eq!(labels, ["-1", "-0.5", "0", "0.5", "1"]);
    let (t, step) = plot::linear_ticks(-0.095, 0.085, 10);
    let labels: Vec<String> = t.iter().map(|&v| plot::tick_label(v, step)).collect();
    assert_eq!(
        labels,
        ["-0.08", "-0.06", "-0.04", "-0.02", "0", "0.02", "0.04", "0.06", "0.08"]
    );
    // an axis through zero from data never labels a tick with a float remainder
    let a = Axis::of([-0.0951, 0.0853, 0.01].into_iter(), false);
    assert!(a.labels.iter().all(|l| l.len() <= 6), "{:?}", a.labels);
    assert!(a.labels.contains(&"0".to_string()), "{:?}", a.labels);
    // a log axis over 300 decades shows 15 at most below its largest value
    let a = Axis::of([1e-300, 1e-3, 2.0].into_iter(), true);
    assert!(
        a.hi - a.lo <= plot::LOG_DECADES * 1.08 + 0.01,
        "{} .. {}",
        a.lo,
        a.hi
    );
    assert!(a.ticks.len() <= 10, "{:?}", a.labels);
    // CSV numbers: C's %g with the digits that read back the same double
    for (x, s) in [
        (1e-300, "1e-300"),
        (10.0, "10"),
        (6300.0, "6300"),
        (0.1, "0.1"),
        (-0.25, "-0.25"),
        (1.0 / 3.0, "0.3333333333333333"),
        (2.5e20, "2.5e+20"),
        (0.0, "0"),
    ] {
        assert_eq!(plot::num(x), s);
        assert_eq!(plot::num(x).parse::<f64>().unwrap(), x);
    }
}

#[test]
fn lines_break_at_empty_bins_and_layers_get_distinct_colours() {
    // a histogram with an empty bin on a log axis: two pieces, not one line across the gap
    let pts = [(0.0, 1.0), (1.0, 2.0), (2.0, 0.0), (3.0, 3.0), (4.0, 1.0)];
    let x = Axis::of(pts.iter().map(|p| p.0), false);
    let y = Axis::of(pts.iter().map(|p| p.1), true);
    let seg = plot::segments(&pts, &x, &y);
    assert_eq!(seg.len(), 2, "{seg:?}");
    assert_eq!((seg[0].len(), seg[1].len()), (2, 2));
    // on a linear axis the empty bin is a point at 0
    let y = Axis::of(pts.iter().map(|p| p.1), false);
    assert_eq!(plot::segments(&pts, &x, &y).len(), 1);
    // 22 ordered layers with a colour bar: 22 colours, each its own
    let fig = Figure {
        series: (1..=22)
            .map(|n| {
                Series::new(format!("layer {n}"), vec![(1.0, 1.0)], Kind::Line).valued(n as f64)
            })
            .collect(),
        colorbar: Some("layer n".into()),
        ..Figure::default()
    };
    let c = plot::colours(&fig);
    assert_eq!(c.iter().collect::<BTreeSet<_>>().len(), 22, "{c:?}");
    // in order along viridis: dark purple at the bottom layer, green towards the top
    assert_eq!(c[0], plot::viridis(0.0));
}

/// msd --layers each on a 25-layer pile: the figure draws each layer in its own colour (the
/// SVG's lines), where a palette of 10 cycled.
#[test]
fn msd_figure_of_many_layers_has_a_colour_each() {
    if !font_found() {
        eprintln!("no TrueType font: no figure to look at");
        return;
    }
    let dir = fresh_dir("analyze-colours");
    pile(&dir.join("dump"), 8800, 4, false); // 22 layers
    let out = dir.join("out");
    let (code, so, se) = sable(&[
        "analyze",
        "msd",
        dir.join("dump").to_str().unwrap(),
        "--layers",
        "each",
        "--lags",
        "all",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    let svg = std::fs::read_to_string(out.join("msd.svg")).unwrap();
    let colours: BTreeSet<&str> = svg
        .split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("stroke=\"").nth(1))
        .map(|s| &s[..7])
        .collect();
    // 22 layers, the slope guide, the axes
    assert!(
        colours.len() >= 22,
        "{} colours: {colours:?}",
        colours.len()
    );
    assert!(!svg.contains(">layer 1<"), "a legend entry per layer");
}
