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
    snapshot_in(step, pos, 1.0)
}

/// [`snapshot`] in a length unit `scale` times smaller than the diameter: every coordinate and
/// the box multiplied by `scale` (by 2: exact in binary).
fn snapshot_in(step: i64, pos: &[[f64; 3]], scale: f64) -> String {
    let mut s = format!(
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp fm\n{} {}\n{} {}\n{} {}\nITEM: ATOMS id type x y z\n",
        pos.len(),
        -10.0 * scale,
        10.0 * scale,
        -10.0 * scale,
        10.0 * scale,
        -0.5 * scale,
        200.0 * scale
    );
    for (i, p) in pos.iter().enumerate() {
        let w = |v: f64| ((v + 10.0).rem_euclid(20.0) - 10.0) * scale;
        s.push_str(&format!(
            "{} 1 {} {} {}\n",
            i + 1,
            w(p[0]),
            w(p[1]),
            p[2] * scale
        ));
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
    Pile {
        n,
        nf,
        outlier,
        ..Pile::default()
    }
    .write(dir)
}

/// The pile of [`pile`], with its other settings.
struct Pile {
    n: usize,
    nf: usize,
    outlier: bool,
    /// the length unit of the dump, in diameters (see [`snapshot_in`])
    scale: f64,
    /// raised by this many diameters (its lowest beads at 0.5 + lift)
    lift: f64,
    /// uniform steps instead of Student's t (tails lighter than a Gaussian's)
    uniform: bool,
}

impl Default for Pile {
    fn default() -> Pile {
        Pile {
            n: 1200,
            nf: 6,
            outlier: false,
            scale: 1.0,
            lift: 0.0,
            uniform: false,
        }
    }
}

impl Pile {
    fn write(&self, dir: &Path) -> Vec<Vec<[f64; 3]>> {
        std::fs::create_dir_all(dir).unwrap();
        let mut rng = Rng(0x9E3779B97F4A7C15);
        let mut p: Vec<[f64; 3]> = (0..self.n)
            .map(|i| {
                let (k, layer) = (i % 400, i / 400);
                [
                    (k % 20) as f64 - 9.5 + 0.1 * (rng.uniform() - 0.5),
                    (k / 20) as f64 - 9.5 + 0.1 * (rng.uniform() - 0.5),
                    0.5 + self.lift + 0.95 * layer as f64,
                ]
            })
            .collect();
        let mut all = Vec::new();
        for f in 0..self.nf {
            write_gz(
                &dir.join(format!("dump_vib_{}.gz", f * 6300)),
                &snapshot_in(f as i64 * 6300, &p, self.scale),
            );
            all.push(p.clone());
            for (i, q) in p.iter_mut().enumerate() {
                let s = 0.01 * (1.0 + q[2] / 10.0);
                if self.uniform {
                    q[0] += s * (rng.uniform() - 0.5);
                    q[1] += s * (rng.uniform() - 0.5);
                } else {
                    q[0] += s * rng.student4();
                    q[1] += s * rng.student4();
                }
                if self.outlier && i == 7 {
                    q[0] += 3.0;
                }
            }
        }
        all
    }
}

/// Every analysis with its defaults, as `sable analyze NAME DUMPS --out OUT`.
const ANALYSES: &[&[&str]] = &[
    &["phi", "--bottom", "2", "--surface", "1"],
    &["voronoi", "--bottom", "1", "--top", "1"],
    &["displacement"],
    &["trajectory", "--pick-layers", "1,3,5"],
    &["msd", "--layers", "each"],
];

/// Whether the figures can be drawn: a TrueType font is found as `sable analyze` finds it
/// (plot::font_path: $SABLE_FONT, the usual paths, fontconfig). Without one the tests of the
/// figures are skipped, except under CI=true, where they fail: a CI machine without a font
/// would pass them without looking at a figure.
fn font_found() -> bool {
    if plot::font_path().is_some() {
        return true;
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!("no TrueType font for the figures (install fonts-dejavu-core, or set SABLE_FONT)");
    }
    false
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
        // each PNG reads back as the 1000 x 700 RGB image drawn
        for e in std::fs::read_dir(&out).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "png") {
                let d = png::Decoder::new(std::fs::File::open(&p).unwrap());
                let r = d.read_info().unwrap();
                let i = r.info();
                assert_eq!((i.width, i.height), (1000, 700), "{}", p.display());
                assert_eq!(i.color_type, png::ColorType::Rgb, "{}", p.display());
            }
        }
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
/// every analysis, with the same options (voronoi refused the quoted pattern, took `--labels`
/// for `--label`, and thinned `--every` in the order of the files).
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
                // one snapshot in two, in step order whatever the order of the files
                args.extend(["--every", "2"]);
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
write_restart pour.restart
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
        "--from-step",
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
    // the same line as phi's
    let line = |s: &str| {
        s.lines()
            .find_map(|l| l.find("box of the dump xyz").map(|k| l[k..].to_string()))
    };
    assert_eq!(
        line(&so3),
        line(&so),
        "voronoi and phi say the box differently"
    );
    // a folder of dump xyz files, with --box: read as phi reads it
    std::fs::create_dir_all(dir.join("xyz")).unwrap();
    std::fs::copy(&xyz, dir.join("xyz").join("pour.xyz")).unwrap();
    let (code, so4, se) = sable(&[
        "analyze",
        "voronoi",
        dir.join("xyz").to_str().unwrap(),
        "--box",
        "-3",
        "3",
        "-3",
        "3",
        "-0.5",
        "40",
        "--boundary",
        "p",
        "p",
        "fm",
        "--from-step",
        "5000",
        "--all",
        "--no-plots",
        "--out",
        dir.join("voronoi-folder").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so4}{se}");
    assert!(so4.contains("from --box"), "{so4}");
    // the box of the run's restart file (its header, checked as read_restart checks it)
    let out5 = dir.join("phi-restart");
    let restart = dir.join("pour.restart");
    let (code, so5, se) = sable(&[
        "analyze",
        "phi",
        xyz.to_str().unwrap(),
        "--box-from",
        restart.to_str().unwrap(),
        "--bulk",
        "0:40",
        "--no-plots",
        "--out",
        out5.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so5}{se}");
    let said = line(&so5).unwrap();
    assert!(
        said.contains("(-3 -3 ") && said.contains("restart file") && said.contains("pp pp fm"),
        "{said}"
    );
    // a damaged restart file (one byte of its atoms changed) is refused, not read
    let mut b = std::fs::read(&restart).unwrap();
    let k = b.len() - 100;
    b[k] ^= 0x40;
    let bad = dir.join("bad.restart");
    std::fs::write(&bad, &b).unwrap();
    let (code, so6, se) = sable(&[
        "analyze",
        "phi",
        xyz.to_str().unwrap(),
        "--box-from",
        bad.to_str().unwrap(),
        "--no-plots",
        "--out",
        dir.join("phi-bad").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{so6}{se}");
    assert!(
        se.contains("bad.restart") && se.contains("checksum"),
        "{se}"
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

// ---------------------------------------------------------------------------------------------
// The review of the analyses (findings 1-15 of the review of issue 17's analysis part).

/// Run `sable analyze ARGS` with these extra environment variables.
fn sable_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// The distinct values of column `col` of a CSV table (no quoted fields).
fn column(path: &Path, col: &str) -> BTreeSet<String> {
    let t = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = t.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head
        .iter()
        .position(|h| *h == col)
        .unwrap_or_else(|| panic!("{}: no column {col} in {head:?}", path.display()));
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_string())
        .collect()
}

fn set(v: &[&str]) -> BTreeSet<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The files of a series of dumps as a shell expands `dump_vib_*.gz`: sorted by name, so that
/// dump_vib_12600 comes before dump_vib_6300.
fn shell_order(dir: &Path, nf: usize) -> Vec<String> {
    let mut v: Vec<String> = (0..nf)
        .map(|f| {
            dir.join(format!("dump_vib_{}.gz", f * 6300))
                .display()
                .to_string()
        })
        .collect();
    v.sort();
    v
}

/// `voronoi --every 2` keeps one snapshot in two in step order, whatever order the files come
/// in: the quoted pattern, the shell's expansion (dump_vib_12600 before dump_vib_6300) and the
/// folder keep the same snapshots, steps 0, 12600 and 25200 of 0..31500, and call none of a
/// regular series off its step grid (it thinned in file order, then judged the grid of what
/// was left).
#[test]
fn voronoi_every_counts_snapshots_in_step_order() {
    let dir = fresh_dir("analyze-every");
    let dumps = dir.join("dump");
    pile(&dumps, 1200, 6, false);
    let sources = [
        vec![dumps.join("dump_vib_*.gz").display().to_string()],
        shell_order(&dumps, 6),
        vec![dumps.display().to_string()],
    ];
    let mut summaries = Vec::new();
    for (k, src) in sources.iter().enumerate() {
        let out = dir.join(format!("out-{k}"));
        let mut args = vec!["analyze", "voronoi"];
        args.extend(src.iter().map(|s| s.as_str()));
        args.extend([
            "--every", "2", "--bottom", "1", "--top", "1", "--label", "r",
        ]);
        args.push("--no-plots");
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 0, "{k}: {so}{se}");
        assert!(!se.contains("warning"), "{k}: {se}");
        assert_eq!(
            column(&out.join("cells.csv"), "step"),
            set(&["0", "12600", "25200"]),
            "source {k}"
        );
        summaries.push(std::fs::read_to_string(out.join("summary.csv")).unwrap());
    }
    assert_eq!(summaries[0], summaries[1]);
    assert_eq!(summaries[0], summaries[2]);
}

/// Lengths are in diameters: the same pile dumped in a unit half the diameter (every coordinate
/// and the box doubled) and read with `--diameter 2` gives the tables of the pile dumped in
/// diameters, byte for byte (doubling and halving are exact in binary); `--diameter 0` or `-1`
/// is a bad command line for every analysis that has it.
#[test]
fn diameter_is_the_length_unit_of_every_output() {
    let dir = fresh_dir("analyze-diameter");
    for (name, scale) in [("d1", 1.0), ("d2", 2.0)] {
        Pile {
            n: 1200,
            nf: 5,
            scale,
            ..Pile::default()
        }
        .write(&dir.join(name));
    }
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["phi", "--bottom", "1", "--surface", "1"],
            &["profile.csv", "phi_time.csv"],
        ),
        (&["displacement"], &["fits.csv", "histograms.csv"]),
        (&["trajectory", "--pick-layers", "1,3"], &["trajectory.csv"]),
        (
            &["msd", "--layers", "each"],
            &["msd.csv", "fits.csv", "height.csv"],
        ),
    ];
    for (a, tables) in cases {
        let mut got = Vec::new();
        for (name, d) in [("d1", "1"), ("d2", "2")] {
            let out = dir.join(format!("out-{}-{name}", a[0]));
            let src = dir.join(name);
            let mut args = vec!["analyze", a[0], src.to_str().unwrap()];
            args.extend(&a[1..]);
            args.extend(["--diameter", d, "--label", "r", "--no-plots"]);
            args.extend(["--out", out.to_str().unwrap()]);
            let (code, so, se) = sable(&args);
            assert_eq!(code, 0, "{a:?} D = {d}: {so}{se}");
            got.push(
                tables
                    .iter()
                    .map(|t| std::fs::read_to_string(out.join(t)).unwrap())
                    .collect::<Vec<_>>(),
            );
        }
        for (k, t) in tables.iter().enumerate() {
            assert!(got[0][k] == got[1][k], "{a:?}: {t} differs with D = 2");
        }
        for d in ["0", "-1"] {
            let src = dir.join("d1");
            let mut args = vec!["analyze", a[0], src.to_str().unwrap()];
            args.extend(&a[1..]);
            args.extend(["--diameter", d, "--no-plots"]);
            let out = dir.join("out-bad");
            args.extend(["--out", out.to_str().unwrap()]);
            let (code, so, se) = sable(&args);
            assert_eq!(code, 2, "{a:?} --diameter {d}: {so}{se}");
            assert!(se.contains("--diameter"), "{a:?}: {se}");
        }
    }
}

/// A run label whose value is not a finite number (`A=nan`, `A=inf`) is left out of the
/// scalings: no panic in sorting the points of the figures.
#[test]
fn run_parameters_that_are_not_finite_numbers_do_not_panic() {
    let dir = fresh_dir("analyze-nan");
    pile(&dir.join("dump"), 800, 4, false);
    let d = dir.join("dump").display().to_string();
    for bad in ["A=nan", "A=inf"] {
        let out = dir.join(format!("out-{bad}"));
        let (code, so, se) = sable(&[
            "analyze",
            "msd",
            "--run",
            bad,
            &d,
            "--run",
            "A=2",
            &d,
            "--run",
            "A=3",
            &d,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{bad}: {so}{se}");
        assert!(!se.contains("panicked"), "{se}");
        let t = std::fs::read_to_string(out.join("scaling.csv")).unwrap();
        let row = t.lines().find(|l| l.starts_with(bad)).unwrap();
        assert_eq!(row.split(',').nth(2), Some(""), "A of {bad}: {row}");
    }
}

/// Every analysis takes a single run's name as `--label NAME` and a run as `--run NAME
/// DUMP...`, with the same tables, each naming the run; voronoi selects snapshots with
/// `--from`/`--to` in periods as displacement does (and `--from-step`/`--to-step` in steps),
/// its floor is 0 by default as every analysis's, and it says when `--box` is not used.
#[test]
fn every_analysis_takes_the_same_options() {
    let dir = fresh_dir("analyze-options");
    let dumps = dir.join("dump");
    pile(&dumps, 2000, 6, false);
    let pattern = dumps.join("dump_vib_*.gz").display().to_string();
    // (analysis, its main table, the column naming the run)
    let table = |a: &str| match a {
        "phi" => ("phi_time.csv", "run"),
        "voronoi" => ("summary.csv", "series"),
        "displacement" => ("fits.csv", "run"),
        "trajectory" => ("trajectory.csv", "run"),
        _ => ("msd.csv", "run"),
    };
    for a in ANALYSES {
        let (t, col) = table(a[0]);
        let mut got = Vec::new();
        for how in ["label", "run"] {
            let out = dir.join(format!("out-{}-{how}", a[0]));
            let mut args = vec!["analyze", a[0]];
            if how == "label" {
                args.extend([pattern.as_str(), "--label", "r"]);
            } else {
                args.extend(["--run", "r", pattern.as_str()]);
            }
            args.extend(&a[1..]);
            args.extend(["--no-plots", "--out", out.to_str().unwrap()]);
            let (code, so, se) = sable(&args);
            assert_eq!(code, 0, "{a:?} --{how}: {so}{se}");
            assert_eq!(column(&out.join(t), col), set(&["r"]), "{a:?} --{how}");
            got.push(std::fs::read_to_string(out.join(t)).unwrap());
        }
        assert_eq!(got[0], got[1], "{a:?}: --label and --run differ");
    }
    // voronoi's snapshots by period (6300 steps), and by step
    for (k, sel) in [
        &["--from", "1", "--to", "3"][..],
        &["--from-step", "6300", "--to-step", "18900"][..],
    ]
    .iter()
    .enumerate()
    {
        let out = dir.join(format!("out-select-{k}"));
        let mut args = vec!["analyze", "voronoi", pattern.as_str()];
        args.extend(sel.iter());
        args.extend(["--bottom", "1", "--top", "1", "--no-plots"]);
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 0, "{sel:?}: {so}{se}");
        assert_eq!(
            column(&out.join("cells.csv"), "step"),
            set(&["6300", "12600", "18900"]),
            "{sel:?}"
        );
    }
    // the floor: 0 by default, not the lowest bead (a pile raised by 3 diameters)
    Pile {
        lift: 3.0,
        ..Pile::default()
    }
    .write(&dir.join("raised"));
    let raised = dir.join("raised").display().to_string();
    let mut kept = Vec::new();
    for floor in [&[][..], &["--floor", "0"][..]] {
        let out = dir.join(format!("out-floor-{}", floor.len()));
        let mut args = vec!["analyze", "voronoi", raised.as_str(), "--bottom", "4"];
        args.extend(floor.iter());
        args.extend(["--top", "0", "--no-plots", "--out", out.to_str().unwrap()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 0, "{floor:?}: {so}{se}");
        kept.push(column(&out.join("summary.csv"), "kept"));
    }
    assert_eq!(kept[0], kept[1], "voronoi's default floor is not 0");
    // --box given for dumps that have one
    let out = dir.join("out-box");
    let (code, so, se) = sable(&[
        "analyze",
        "voronoi",
        &pattern,
        "--box",
        "-10",
        "10",
        "-10",
        "10",
        "0",
        "30",
        "--no-plots",
        "--bottom",
        "1",
        "--top",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    assert!(
        format!("{so}{se}").contains("--box / --box-from not used"),
        "{so}{se}"
    );
}

/// A folder of a live run holds the dump being written under its temporary name
/// (`dump_vib_25200.gz.part`, crates/sable-core/src/files.rs): it is left out with a note, not read
/// as a broken gzip file.
#[test]
fn a_live_run_s_part_files_are_left_out() {
    let dir = fresh_dir("analyze-part");
    let dumps = dir.join("dump");
    let frames = pile(&dumps, 800, 5, false);
    // the fifth frame half written
    let whole = std::fs::read(dumps.join("dump_vib_25200.gz")).unwrap();
    std::fs::remove_file(dumps.join("dump_vib_25200.gz")).unwrap();
    std::fs::write(
        dumps.join("dump_vib_25200.gz.part"),
        &whole[..whole.len() / 2],
    )
    .unwrap();
    assert_eq!(frames.len(), 5);
    for src in [
        dumps.display().to_string(),
        dumps.join("dump_vib_*").display().to_string(),
    ] {
        let out = dir.join("out");
        let (code, so, se) = sable(&[
            "analyze",
            "msd",
            &src,
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{src}: {so}{se}");
        assert!(so.contains("4 frames (steps 0..18900)"), "{so}");
        assert!(
            format!("{so}{se}").contains("dump_vib_25200.gz.part"),
            "the .part file is not named: {so}{se}"
        );
    }
}

/// The period is the step grid's spacing: with a Ctrl-C frame kept (`--all-frames`) it is
/// still 6300 steps, not the 937 between the first two frames.
#[test]
fn the_period_is_the_spacing_of_the_step_grid() {
    let dir = fresh_dir("analyze-period");
    let dumps = dir.join("dump");
    let frames = pile(&dumps, 800, 5, false);
    write_gz(&dumps.join("dump_vib_937.gz"), &snapshot(937, &frames[0]));
    for all in [false, true] {
        let out = dir.join(format!("out-{all}"));
        let mut args = vec!["analyze", "msd", dumps.to_str().unwrap(), "--no-plots"];
        if all {
            args.push("--all-frames");
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 0, "{so}{se}");
        assert!(
            so.contains("period T = 6.3 (6300 steps"),
            "--all-frames {all}: {so}"
        );
    }
}

/// Option values the analyses refuse are bad command lines (exit status 2, one prefix), like
/// clap's own errors.
#[test]
fn bad_option_values_are_command_line_errors() {
    let dir = fresh_dir("analyze-bad-options");
    pile(&dir.join("dump"), 800, 4, false);
    let d = dir.join("dump").display().to_string();
    let out = dir.join("out").display().to_string();
    let cases: &[(&[&str], &str)] = &[
        (&["msd", "--com=foo"], "--com"),
        (&["msd", "--fit", "5:1"], "--fit"),
        (&["msd", "--nmax", "1e300"], "--nmax"),
        (&["msd", "--nmax", "2.5"], "--nmax"),
        (&["msd", "--at", "0"], "--at"),
        (&["msd", "--layers", "0"], "--layers"),
        (&["msd", "--lags", "sometimes"], "--lags"),
        (&["displacement", "--bins", "1"], "--bins"),
        (&["displacement", "--interval", "-1"], "--interval"),
        (&["phi", "--slices", "0"], "--slices"),
        (&["voronoi", "--bins", "1"], "--bins"),
        (&["trajectory", "--ids", "x"], "--ids"),
        (&["msd", "--timestep", "abc"], "--timestep"),
    ];
    for (a, opt) in cases {
        let mut args = vec!["analyze", a[0], d.as_str()];
        args.extend(&a[1..]);
        args.extend(["--no-plots", "--out", out.as_str()]);
        let (code, so, se) = sable(&args);
        assert_eq!(code, 2, "{a:?}: {so}{se}");
        assert!(se.contains(opt), "{a:?}: {se}");
        let prefix = format!("sable analyze {}:", a[0]);
        assert!(se.matches(&prefix).count() <= 1, "{a:?}: {se}");
        assert!(!se.contains("ERROR: sable analyze"), "{a:?}: {se}");
        assert!(!Path::new(&out).exists(), "{a:?} left an output folder");
    }
}

/// Tick labels of one axis: (value, pixel).
type Ticks = Vec<(f64, f64)>;

/// The numeric tick labels of an SVG figure's axes: (x-axis ticks, y-axis ticks), each as
/// (value, pixel).
fn svg_ticks(svg: &str) -> (Ticks, Ticks) {
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for t in svg.split("<text ").skip(1) {
        let attr = |k: &str| -> Option<f64> {
            t.split(&format!("{k}=\""))
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()
        };
        let body = t
            .split('>')
            .nth(1)
            .unwrap_or("")
            .split('<')
            .next()
            .unwrap_or("");
        let Ok(v) = body.trim().parse::<f64>() else {
            continue;
        };
        if t.contains("text-anchor=\"end\"") {
            ys.push((v, attr("y").unwrap()));
        } else if t.contains("text-anchor=\"middle\"") {
            xs.push((v, attr("x").unwrap()));
        }
    }
    (xs, ys)
}

/// The legend's texts of an SVG figure (those left-anchored, beside the data).
fn svg_legend(svg: &str) -> Vec<String> {
    svg.split("<text ")
        .skip(1)
        .filter(|t| t.contains("text-anchor=\"start\""))
        .map(|t| {
            t.split('>')
                .nth(1)
                .unwrap_or("")
                .split('<')
                .next()
                .unwrap_or("")
                .trim()
                .to_string()
        })
        .collect()
}

/// The figures as published: the x-y trajectories at equal scales with the beads' layers in
/// the legend and their start marked; each voronoi series' fit named by its series; msd's
/// default fit range is half the run; a Student's t at its bound on ν says so.
#[test]
fn figures_as_a_scientist_would_publish_them() {
    let dir = fresh_dir("analyze-figures");
    let dumps = dir.join("dump");
    Pile {
        n: 1200,
        nf: 20,
        uniform: true,
        ..Pile::default()
    }
    .write(&dumps);
    let d = dumps.display().to_string();
    let out = dir.join("traj");
    let (code, so, se) = sable(&[
        "analyze",
        "trajectory",
        &d,
        "--pick-layers",
        "1,3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    let fonts = font_found();
    let svg = std::fs::read_to_string(out.join("trajectory_xy.svg")).unwrap_or_default();
    let (xs, ys) = svg_ticks(&svg);
    assert!(!fonts || (xs.len() >= 2 && ys.len() >= 2), "{xs:?} {ys:?}");
    let scale = |t: &[(f64, f64)]| {
        let (a, b) = (t[0], t[t.len() - 1]);
        ((b.1 - a.1) / (b.0 - a.0)).abs()
    };
    if fonts {
        let (sx, sy) = (scale(&xs), scale(&ys));
        assert!(
            (sx / sy - 1.0).abs() < 0.02,
            "pixels per diameter: {sx} along x, {sy} along y"
        );
        let legend = svg_legend(&svg).join(" | ");
        assert!(
            legend.contains("layer 1") && legend.contains("layer 3"),
            "{legend}"
        );
        assert!(legend.contains("start"), "{legend}");
    }
    // two voronoi series: each fit's legend entry names its series
    let out = dir.join("vor");
    let (code, so, se) = sable(&[
        "analyze",
        "voronoi",
        "--run",
        "first",
        &shell_order(&dumps, 20)[0],
        "--run",
        "last",
        dumps.join("dump_vib_119700.gz").to_str().unwrap(),
        "--bottom",
        "1",
        "--top",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    if fonts {
        let legend = svg_legend(&std::fs::read_to_string(out.join("voronoi.svg")).unwrap());
        let fits: Vec<&String> = legend.iter().filter(|l| l.contains("k = ")).collect();
        assert_eq!(fits.len(), 2, "{legend:?}");
        assert!(
            fits[0].starts_with("first") && fits[1].starts_with("last"),
            "{legend:?}"
        );
    }
    // msd: 19 periods, lags 1..10 of eq. 5.16: the fit runs to half the run (9), not to half
    // the largest lag (5)
    let out = dir.join("msd");
    let (code, so, se) = sable(&[
        "analyze",
        "msd",
        &d,
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    assert_eq!(column(&out.join("fits.csv"), "fit_to"), set(&["9"]), "{so}");
    // uniform steps over one period, tails lighter than a Gaussian's: Student's t runs to its
    // bound on ν, said as such
    let out = dir.join("disp");
    let (code, so, se) = sable(&[
        "analyze",
        "displacement",
        &d,
        "--interval",
        "1",
        "--layers",
        "2",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    assert!(so.contains("at its bound"), "{so}");
    assert!(!so.contains("ν = 1000.000"), "{so}");
}

/// cells.csv writes V and u as every table does (C's %g, the digits that read back the same
/// double); printed numbers are trimmed (7.7636e-4, not 7.76360e-4).
#[test]
fn voronoi_cells_and_printed_numbers_in_g_form() {
    use sable::analyze::frames::fmt_g;
    assert_eq!(fmt_g(7.7636e-4), "7.7636e-4");
    assert_eq!(fmt_g(2.5e-7), "2.5e-7");
    assert_eq!(fmt_g(1.0e7), "1e7");
    assert_eq!(fmt_g(0.125), "0.125");
    let dir = fresh_dir("analyze-cells-g");
    pile(&dir.join("dump"), 800, 2, false);
    let out = dir.join("out");
    let (code, so, se) = sable(&[
        "analyze",
        "voronoi",
        dir.join("dump").to_str().unwrap(),
        "--all",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{so}{se}");
    let t = std::fs::read_to_string(out.join("cells.csv")).unwrap();
    for l in t.lines().skip(1).take(200) {
        let w: Vec<&str> = l.split(',').collect();
        for v in [w[4], w[5]] {
            let x: f64 = v.parse().unwrap();
            assert_eq!(v, plot::num(x), "{l}");
        }
    }
}

/// `sable units` with several bad options names the first in the order of its help, every
/// time (it named a random one).
#[test]
fn units_names_the_first_bad_option() {
    let mut args = vec!["units"];
    for o in [
        "--velocity",
        "--viscosity",
        "--gamman",
        "--kn",
        "--timestep",
        "--amplitude",
        "--period",
        "--g",
        "--density",
        "--diameter",
    ] {
        args.extend([o, "x"]);
    }
    for _ in 0..3 {
        let (code, _, se) = sable(&args);
        assert_eq!(code, 2, "{se}");
        assert!(se.contains("--diameter: expected"), "{se}");
    }
}

/// The examples of every analysis's help can be pasted: on an 80-column terminal no example
/// command is cut in two by clap's wrapping.
#[test]
fn help_examples_stay_whole_on_80_columns() {
    for a in ["phi", "voronoi", "displacement", "trajectory", "msd"] {
        let (code, so, se) = sable_env(&["analyze", a, "--help"], &[("COLUMNS", "80")]);
        assert_eq!(code, 0, "{se}");
        let lines: Vec<&str> = so.lines().collect();
        let at = lines
            .iter()
            .position(|l| l.trim_start().starts_with("Example"))
            .unwrap_or_else(|| panic!("{a}: no example in\n{so}"));
        let mut commands = Vec::new();
        let mut cur = String::new();
        for l in &lines[at + 1..] {
            let t = l.trim();
            if t.is_empty() {
                continue;
            }
            cur.push_str(t.trim_end_matches('\\').trim_end());
            cur.push(' ');
            if !t.ends_with('\\') {
                commands.push(std::mem::take(&mut cur));
            }
        }
        assert!(!commands.is_empty(), "{a}: {so}");
        for c in &commands {
            assert!(
                c.starts_with(&format!("sable analyze {a} ")),
                "{a}: an example line that is not a whole command: '{c}'\n{so}"
            );
            assert_eq!(c.matches('\'').count() % 2, 0, "{a}: '{c}'");
        }
    }
}
