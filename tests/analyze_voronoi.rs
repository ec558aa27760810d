//! `sable analyze voronoi` (report §5.2): cell volumes of perfect lattices, the same volumes as
//! LAMMPS's `compute voronoi/atom` on the same frame (LAMMPS 22 Jul 2025, skipped when it cannot
//! be installed, except under CI=true), the k-gamma fit on samples of a known law, bad input.

mod common;
use common::*;
use sable::analyze::voronoi::{cell_volumes, gamma, vmin_dodecahedron};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Points of a cubic lattice with `basis` (in cell units), n³ cells of side a.
fn lattice(a: f64, n: usize, basis: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for b in basis {
                    p.push([
                        (i as f64 + b[0]) * a,
                        (j as f64 + b[1]) * a,
                        (k as f64 + b[2]) * a,
                    ]);
                }
            }
        }
    }
    p
}

fn worst_relative(v: &[f64], want: f64) -> f64 {
    v.iter()
        .map(|x| (x - want).abs() / want)
        .fold(0.0, f64::max)
}

const FCC: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];
const BCC: [[f64; 3]; 2] = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]];

#[test]
fn lattice_cells_are_exact() {
    let a = 1.3;
    let n = 5;
    let l = a * n as f64;
    // FCC: rhombic dodecahedra of a³/4; BCC: truncated octahedra of a³/2 (fully periodic)
    for (name, basis, want) in [
        ("fcc", &FCC[..], a * a * a / 4.0),
        ("bcc", &BCC[..], a * a * a / 2.0),
    ] {
        let p = lattice(a, n, basis);
        let v = cell_volumes(&p, None, [0.0; 3], [l; 3], [true; 3]).unwrap();
        let w = worst_relative(&v, want);
        eprintln!("{name}, periodic: worst relative error {w:e}");
        assert!(w < 1e-12, "{name}: worst relative error {w:e}");
        // the same lattice shifted off the box corner and up by a, periodic in x, y only,
        // between walls at z = a/2 and z = (n + 1) a: the layers next to the walls are cut, the
        // inner ones are whole
        let shift = 0.37 * a;
        let p: Vec<[f64; 3]> = p
            .iter()
            .map(|q| [q[0] + shift, q[1] - shift, q[2] + a])
            .collect();
        let v = cell_volumes(
            &p,
            None,
            [0.0, 0.0, 0.5 * a],
            [l, l, l + a],
            [true, true, false],
        )
        .unwrap();
        let inner: Vec<f64> = v
            .iter()
            .zip(&p)
            .filter(|(_, q)| q[2] > 1.9 * a && q[2] < l - 0.4 * a)
            .map(|(v, _)| *v)
            .collect();
        assert!(!inner.is_empty());
        let w = worst_relative(&inner, want);
        eprintln!("{name}, between walls: worst relative error {w:e} (inner cells)");
        assert!(
            w < 1e-12,
            "{name} between walls: worst relative error {w:e}"
        );
        let total: f64 = v.iter().sum();
        let vol = l * l * (l + 0.5 * a);
        assert!((total - vol).abs() < 1e-9 * vol, "{name}: sum {total}");
    }
    // the smallest cell of equal spheres (Aste): the regular dodecahedron around a bead of D = 1
    assert!((vmin_dodecahedron() - 0.693_786).abs() < 1e-6);
}

/// A `dump custom` text of points in a box (boundary words `bb`), %.17g.
fn write_dump(path: &Path, p: &[[f64; 3]], lo: [f64; 3], hi: [f64; 3], bb: &str) {
    let mut s = format!(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {bb}\n",
        p.len()
    );
    for d in 0..3 {
        s.push_str(&format!("{:.16e} {:.16e}\n", lo[d], hi[d]));
    }
    s.push_str("ITEM: ATOMS id type x y z\n");
    for (i, q) in p.iter().enumerate() {
        s.push_str(&format!("{} 1 {:?} {:?} {:?}\n", i + 1, q[0], q[1], q[2]));
    }
    std::fs::write(path, s).unwrap();
}

/// Run `sable analyze voronoi ARGS` in `dir`.
fn analyze(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .arg("analyze")
        .arg("voronoi")
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// cells.csv: id → V
fn cells(path: &Path) -> BTreeMap<i64, f64> {
    let t = std::fs::read_to_string(path).unwrap();
    let mut lines = t.lines();
    assert_eq!(lines.next().unwrap(), "series,step,id,z,V,u,kept");
    lines
        .map(|l| {
            let w: Vec<&str> = l.split(',').collect();
            (w[2].parse().unwrap(), w[4].parse().unwrap())
        })
        .collect()
}

#[test]
fn lattice_through_the_command() {
    let dir = fresh_dir("voronoi-fcc");
    // a³/4 above Vmin = 0.694 (u needs <V> > Vmin)
    let a = 1.5;
    let n = 4;
    let l = a * n as f64;
    let p = lattice(a, n, &FCC);
    write_dump(&dir.join("fcc.dump"), &p, [0.0; 3], [l; 3], "pp pp pp");
    let (ok, out, err) = analyze(&dir, &["--all", "--no-plot", "-o", "out", "fcc.dump"]);
    assert!(ok, "{out}\n{err}");
    let v = cells(&dir.join("out/cells.csv"));
    assert_eq!(v.len(), p.len());
    let vals: Vec<f64> = v.values().copied().collect();
    let w = worst_relative(&vals, a * a * a / 4.0);
    assert!(w < 1e-12, "worst relative error {w:e}");
    // beads outside the periodic box (as in a dump between two re-neighborings, or unwrapped
    // coordinates) are wrapped: the same cells
    let moved: Vec<[f64; 3]> = p
        .iter()
        .enumerate()
        .map(|(i, q)| {
            let s = [(i % 3) as f64 - 1.0, (i % 5) as f64 - 2.0, (i % 2) as f64];
            [q[0] + s[0] * l, q[1] + s[1] * l, q[2] + s[2] * l]
        })
        .collect();
    write_dump(
        &dir.join("moved.dump"),
        &moved,
        [0.0; 3],
        [l; 3],
        "pp pp pp",
    );
    let (ok, out, err) = analyze(&dir, &["--all", "--no-plot", "-o", "moved", "moved.dump"]);
    assert!(ok, "{out}\n{err}");
    let vals: Vec<f64> = cells(&dir.join("moved/cells.csv"))
        .values()
        .copied()
        .collect();
    assert_eq!(vals.len(), p.len());
    let w = worst_relative(&vals, a * a * a / 4.0);
    assert!(w < 1e-12, "moved beads: worst relative error {w:e}");
}

/// 300 random beads in a box periodic in x and y; z bounded by the box (fixed, or shrink-wrapped
/// as the report's `p p fm`). The ghost cutoff (4 D) covers every cell.
fn deck(zb: &str) -> String {
    format!(
        "units lj\natom_style sphere\nboundary p p {zb}\nregion box block 0 6 0 5 0 7\n\
         create_box 1 box\ncreate_atoms 1 random 300 4711 NULL\nset type 1 diameter 1.0\n\
         pair_style zero 1.0\npair_coeff * *\ncomm_modify cutoff 4.0\n\
         compute v all voronoi/atom\n\
         dump d all custom 1 dump.voro id x y z c_v[1]\ndump_modify d format float %.17g\n\
         run 0\n"
    )
}

/// Run LAMMPS on `deck` in a fresh folder, then `sable analyze voronoi ARGS dump.voro`; the
/// worst relative difference of the volumes (LAMMPS's column `c_v[1]`) over all beads.
fn against_lammps(lmp: &Path, name: &str, deck: &str, args: &[&str]) -> f64 {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("in.voro"), deck).unwrap();
    let o = Command::new(lmp)
        .args(["-in", "in.voro", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "LAMMPS failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let mut a = args.to_vec();
    a.extend(["--no-plot", "-o", "out", "dump.voro"]);
    let (ok, out, err) = analyze(&dir, &a);
    assert!(ok, "{out}\n{err}");
    let ours = cells(&dir.join("out/cells.csv"));
    let frame =
        &sable::io::dump_read::read_custom(&dir.join("dump.voro").to_string_lossy()).unwrap()[0];
    let (kid, kv) = (frame.col("id").unwrap(), frame.col("c_v[1]").unwrap());
    assert_eq!(ours.len(), frame.rows.len());
    let mut worst: f64 = 0.0;
    let mut total = 0.0;
    for r in &frame.rows {
        let v = ours[&(r[kid] as i64)];
        worst = worst.max((v - r[kv]).abs() / r[kv]);
        total += r[kv];
    }
    let box_volume: f64 = (0..3).map(|d| frame.hi[d] - frame.lo[d]).product();
    assert!((total - box_volume).abs() < 1e-9 * box_volume);
    worst
}

#[test]
fn radical_volumes_as_lammps_with_radius() {
    let Some(lmp) = lammps() else { return };
    // beads of diameters 0.8 .. 1.2, compute voronoi/atom radius v_r
    let deck = deck("f")
        .replace(
            "set type 1 diameter 1.0",
            "variable d atom 0.8+0.4*random(0,1,123)\nset atom * diameter v_d\n\
             variable r atom radius",
        )
        .replace("voronoi/atom", "voronoi/atom radius v_r")
        .replace("id x y z c_v[1]", "id x y z radius c_v[1]");
    let worst = against_lammps(
        &lmp,
        "voronoi-lammps-radical",
        &deck,
        &["--all", "--walls", "box", "--radical"],
    );
    eprintln!("radical, p p f: worst relative difference to LAMMPS {worst:e}");
    assert!(worst < 1e-9, "radical: worst relative difference {worst:e}");
}

#[test]
fn same_volumes_as_lammps_compute_voronoi_atom() {
    let Some(lmp) = lammps() else { return };
    for zb in ["f", "fm"] {
        let worst = against_lammps(
            &lmp,
            &format!("voronoi-lammps-{zb}"),
            &deck(zb),
            &["--all", "--walls", "box"],
        );
        eprintln!("boundary p p {zb}: worst relative difference to LAMMPS {worst:e}");
        assert!(
            worst < 1e-9,
            "p p {zb}: worst relative difference {worst:e}"
        );
    }
}

/// splitmix64 → uniform (0, 1)
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    /// Gamma(shape k, scale 1/k): mean 1 (Marsaglia-Tsang, k ≥ 1)
    fn k_gamma(&mut self, k: f64) -> f64 {
        let d = k - 1.0 / 3.0;
        let c = 1.0 / (9.0 * d).sqrt();
        loop {
            let x = self.normal();
            let v = (1.0 + c * x).powi(3);
            if v <= 0.0 {
                continue;
            }
            let u = self.uniform();
            if u.ln() < 0.5 * x * x + d - d * v + d * v.ln() {
                return d * v / k;
            }
        }
    }
}

/// ln Γ, ψ, ψ' and P(a, x) against known values
#[test]
fn special_functions_of_the_fits() {
    // Γ(5) = 24, Γ(1/2) = √π
    assert!((gamma::ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    assert!((gamma::ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
    // ψ(1) = −γ, ψ'(1) = π²/6
    assert!((gamma::digamma(1.0) + 0.577_215_664_901_532_9).abs() < 1e-13);
    assert!((gamma::trigamma(1.0) - std::f64::consts::PI.powi(2) / 6.0).abs() < 1e-12);
    // P(1, x) = 1 − e^−x
    for x in [0.1, 1.0, 3.0, 20.0] {
        assert!((gamma::gamma_p(1.0, x) - (1.0 - (-x).exp())).abs() < 1e-13);
    }
    // integer a: P(n, x) = 1 − e^−x Σ_{j<n} x^j / j!
    for x in [3.0, 12.0, 30.0] {
        let (mut term, mut sum) = (1.0, 1.0);
        for j in 1..12 {
            term *= x / j as f64;
            sum += term;
        }
        let p = 1.0 - (-x).exp() * sum;
        assert!((gamma::gamma_p(12.0, x) - p).abs() < 1e-12, "{x}");
    }
}

#[test]
fn k_fit_recovers_a_known_k_gamma() {
    let k = 12.0;
    let mut rng = Rng(20130701);
    // one large sample: k within 3 standard errors (maximum likelihood and least squares)
    let u: Vec<f64> = (0..20_000).map(|_| rng.k_gamma(k)).collect();
    let e = gamma::fit_k_mle(&u).unwrap();
    eprintln!("k ML = {} ± {}", e.value, e.error);
    assert!((e.value - k).abs() < 3.0 * e.error, "{e:?}");
    // the standard error of k from the Fisher information, about √(2k²/n) for large k
    assert!((e.error - (2.0 * k * k / 20_000.0f64).sqrt()).abs() < 0.05 * e.error);
    let (a, b) = gamma::fit_gamma_mle(&u).unwrap();
    assert!((a.value - k).abs() < 3.0 * a.error, "{a:?}");
    assert!((b.value - 1.0 / k).abs() < 3.0 * b.error, "{b:?}");
    let bins = 60;
    let w = 3.0 / bins as f64;
    let mut h = vec![0.0; bins];
    for &x in &u {
        if ((x / w) as usize) < bins {
            h[(x / w) as usize] += 1.0 / (u.len() as f64 * w);
        }
    }
    let c: Vec<f64> = (0..=bins).map(|i| i as f64 * w).collect();
    let l = gamma::fit_k_lsq(&c, &h).unwrap();
    eprintln!("k LS = {} ± {}", l.value, l.error);
    assert!((l.value - k).abs() < 3.0 * l.error.max(e.error), "{l:?}");
    let (la, lb) = gamma::fit_gamma_lsq(&c, &h, a.value, b.value).unwrap();
    assert!((la.value - k).abs() < 3.0 * la.error.max(a.error), "{la:?}");
    assert!((la.value * lb.value - 1.0).abs() < 0.02, "{la:?} {lb:?}");
    // the stated error is the spread: 60 samples of 2000
    let fits: Vec<f64> = (0..60)
        .map(|_| {
            let u: Vec<f64> = (0..2000).map(|_| rng.k_gamma(k)).collect();
            gamma::fit_k_mle(&u).unwrap().value
        })
        .collect();
    let m = fits.iter().sum::<f64>() / fits.len() as f64;
    let sd = (fits.iter().map(|f| (f - m).powi(2)).sum::<f64>() / (fits.len() - 1) as f64).sqrt();
    let stated = (2.0 * k * k / 2000.0f64).sqrt();
    eprintln!("60 fits of 2000: mean {m}, sd {sd}, stated error {stated}");
    assert!(
        sd > 0.7 * stated && sd < 1.3 * stated,
        "sd {sd} vs {stated}"
    );
}

#[test]
fn bad_input_is_reported_not_panicked() {
    let dir = fresh_dir("voronoi-bad");
    std::fs::write(
        dir.join("bad.dump"),
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 2\n0 2\n0 2\n\
         ITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n2 1 1.5 oops 1.5\n",
    )
    .unwrap();
    let (ok, _, err) = analyze(&dir, &["--all", "--no-plot", "bad.dump"]);
    assert!(!ok);
    assert!(err.contains("bad.dump:11"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // no id column
    std::fs::write(
        dir.join("noid.dump"),
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ff\n0 2\n0 2\n0 2\n\
         ITEM: ATOMS type x y z\n1 0.5 0.5 0.5\n",
    )
    .unwrap();
    let (ok, _, err) = analyze(&dir, &["--all", "--no-plot", "noid.dump"]);
    assert!(
        !ok && err.contains("noid.dump") && err.contains("id column"),
        "{err}"
    );
    // a Vmin above the mean cell (the report's 0.964 D³ on a dense lattice): the volumes are
    // written, u and the fits are not, with a warning
    let p = lattice(1.2, 3, &FCC);
    write_dump(&dir.join("fcc.dump"), &p, [0.0; 3], [3.6; 3], "pp pp pp");
    let (ok, out, err) = analyze(
        &dir,
        &[
            "--all",
            "--no-plot",
            "--vmin",
            "0.964",
            "-o",
            "o964",
            "fcc.dump",
        ],
    );
    assert!(
        ok && err.contains("WARNING") && err.contains("Vmin"),
        "{err}"
    );
    assert!(
        out.contains("no fit") && !err.contains("panicked"),
        "{out}\n{err}"
    );
    assert_eq!(cells(&dir.join("o964/cells.csv")).len(), p.len());
    // options
    let (ok, _, err) = analyze(&dir, &["--bins", "x", "fcc.dump"]);
    assert!(!ok && err.contains("--bins"), "{err}");
    let (ok, _, err) = analyze(&dir, &["--walls", "glass", "fcc.dump"]);
    assert!(!ok && err.contains("--walls"), "{err}");
    let (ok, _, err) = analyze(&dir, &["missing.dump"]);
    assert!(!ok && err.contains("missing.dump"), "{err}");
}
