//! Issue 18, point 5: `fix viscous`, `fix addforce` and `fix setforce` against LAMMPS 22 Jul
//! 2025. Each test runs a reference deck of reference/lammps/<case> through sable and compares
//! every thermo column and every dumped value with LAMMPS's log.lammps and dump (both written
//! with %.17g, so equal text is equal bits); then the errors of bad input.
//!
//! Two tiers (reference/TOLERANCES.md):
//!
//! * Bit for bit, on every thermo row and dump frame before the first bead-bead contact of the
//!   LAMMPS trajectory (`exact_before`, measured on a per-step LAMMPS dump of the same deck):
//!   there the forces are gravity and the fix alone, and the fixes follow LAMMPS's order of
//!   operations, so not one bit may differ (a product rounded in another order, one sum where
//!   LAMMPS makes three subtractions, the full velocity where LAMMPS uses the half-step one:
//!   each shows here).
//! * Then, to the end of the runs, `TOL` = 1e-9 of the column's largest magnitude in the
//!   frame or thermo table. The contacts make the difference: a contact across a periodic
//!   side is computed twice by LAMMPS (newton off: once from each atom, each with its own
//!   ghost position, the two forces one ulp apart) and once by sable, and the collisions of
//!   the 27 beads amplify that ulp to 1e-11 of the column scale by the end of the runs. This
//!   is the pair style's, not the fixes': the viscous deck without its fix drifts as far
//!   (2.7e-12 on the forces). 1e-9 is 100 times the measured drift; a wrong drag or force is
//!   1e-4 of the forces or more (the half-step against the full velocity: dt/2 * a ~ 1e-4).
//!
//! Two thermo columns are never compared bit for bit, for reasons outside the fixes, both in
//! src/io/thermo.rs: `KinEng` (sable computes `T * 0.5 * dof * kB` left to right, LAMMPS `T *
//! (0.5 * dof * kB)`: one ulp at step 0 already), and `v_name` (sable's thermo reads an
//! equal-style variable through its %.15g text, LAMMPS's `compute_equal` does not: 1e-15
//! relative). The fixes themselves read the variable without the text (the forces are exact).
//!
//! The decks are run as they are, but for lines sable cannot read yet, replaced by lines of
//! the same meaning (each replacement says why; the test checks that the replaced line is in
//! the deck, and that sable's groups have the atom counts of LAMMPS's log).

mod common;
use common::*;
use sable::io::dump_read::{read_custom, read_thermo, Frame};

/// Tolerance after the first contact, of the column's largest magnitude (see the top).
const TOL: f64 = 1e-9;
/// `v_name` columns: a %.15g round trip in sable's thermo is at most 5e-15 of the value.
const TOL_TEXT: f64 = 1e-14;

/// A reference case and how sable runs it.
struct Case {
    name: &'static str,
    dump: &'static str,
    /// (line of the deck, the line sable runs, why)
    edits: &'static [(&'static str, &'static str, &'static str)],
    /// the first step with a bead-bead contact in LAMMPS's trajectory
    exact_before: i64,
    /// thermo columns not compared (with the reason, asserted by the case's test)
    skip: &'static [&'static str],
}

fn deck_text(c: &Case) -> String {
    let path = reference(c.name).join(format!("in.{}", c.name));
    let mut text = std::fs::read_to_string(path).unwrap();
    for (from, to, why) in c.edits {
        let n = text.lines().filter(|l| l == from).count();
        assert_eq!(
            n, 1,
            "{}: the line '{from}' ({why}) is not in the deck once",
            c.name
        );
        text = text
            .lines()
            .map(|l| if l == *from { *to } else { l })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n";
    }
    text
}

fn run_case(c: &Case) -> Run {
    let src = fresh_dir(&format!("new-fixes-deck-{}", c.name));
    let deck = src.join(format!("in.{}", c.name));
    std::fs::write(&deck, deck_text(c)).unwrap();
    let data = vec![reference(c.name).join("data.beads")];
    let r = run_sable(
        &format!("new-fixes-{}", c.name),
        &deck,
        &data,
        &["-log", "log.lammps"],
    );
    assert!(
        r.ok,
        "sable failed on {}:\n{}\n{}",
        c.name, r.stdout, r.stderr
    );
    // the groups hold the atoms LAMMPS's hold (`group ... subtract` in viscous and setforce)
    let counts = |log: &str| -> Vec<String> {
        log.lines()
            .filter(|l| l.contains("atoms in group"))
            .map(str::to_string)
            .collect()
    };
    let lammps = std::fs::read_to_string(reference(c.name).join("log.lammps")).unwrap();
    assert_eq!(
        counts(&r.log()),
        counts(&lammps),
        "{}: group counts",
        c.name
    );
    r
}

/// The largest difference of one column: absolute, and of the column's scale.
#[derive(Debug, Default)]
struct Worst {
    abs: f64,
    rel: f64,
    at: String,
}

impl Worst {
    fn add(&mut self, d: f64, scale: f64, at: impl FnOnce() -> String) {
        let rel = d / scale.max(1e-300);
        self.abs = self.abs.max(d);
        if rel > self.rel {
            self.rel = rel;
            self.at = at();
        }
    }
}

/// Thermo of sable's run against LAMMPS's log, column by column: the report of the largest
/// differences, and the failures.
fn compare_thermo(c: &Cmp, report: &mut Vec<String>, bad: &mut Vec<String>) {
    let lammps = read_thermo(&std::fs::read_to_string(c.lammps.join("log.lammps")).unwrap());
    let ours = read_thermo(&c.ours.log());
    assert_eq!(ours.len(), lammps.len(), "{}: number of runs", c.name);
    for (run, ((ha, ra), (hb, rb))) in lammps.iter().zip(&ours).enumerate() {
        assert_eq!(ha, hb, "{}: thermo header of run {}", c.name, run + 1);
        assert_eq!(
            ra.len(),
            rb.len(),
            "{}: thermo rows of run {}",
            c.name,
            run + 1
        );
        for (k, h) in ha.iter().enumerate() {
            if c.skip.contains(&h.as_str()) {
                continue;
            }
            let scale = ra.iter().map(|row| row[k].abs()).fold(0.0, f64::max);
            let text = h.starts_with("v_");
            let exact = !(text || h == "KinEng");
            let mut w = Worst::default();
            for (a, b) in ra.iter().zip(rb) {
                let (step, x, y) = (a[0] as i64, a[k], b[k]);
                assert_eq!(step, b[0] as i64, "{}: thermo steps", c.name);
                let d = (x - y).abs();
                w.add(d, scale, || {
                    format!("step {step}: LAMMPS {x:e}, sable {y:e}")
                });
                let ok = if exact && step < c.exact_before {
                    x.to_bits() == y.to_bits()
                } else if text {
                    d <= TOL_TEXT * x.abs()
                } else {
                    d <= TOL * scale
                };
                if !ok {
                    bad.push(format!(
                        "{} run {} thermo {h} step {step}: LAMMPS {x:?}, sable {y:?}{}",
                        c.name,
                        run + 1,
                        if exact && step < c.exact_before {
                            " (must be bit for bit before the first contact)"
                        } else {
                            ""
                        }
                    ));
                }
            }
            report.push(format!(
                "{} run {} thermo {h:12}: max abs {:.3e}, of the column scale {:.3e}{}",
                c.name,
                run + 1,
                w.abs,
                w.rel,
                if w.at.is_empty() {
                    " (identical)".to_string()
                } else {
                    format!(" ({})", w.at)
                }
            ));
        }
    }
}

/// Every dumped value of sable's run against LAMMPS's dump (atoms by id, frames by step,
/// positions modulo the periodic box).
fn compare_dump(c: &Cmp, report: &mut Vec<String>, bad: &mut Vec<String>) {
    let lammps = read_custom(c.lammps.join(c.dump).to_str().unwrap()).unwrap();
    let ours = c.ours.frames(c.dump);
    let steps = |f: &[Frame]| f.iter().map(|f| f.step).collect::<Vec<_>>();
    assert_eq!(steps(&ours), steps(&lammps), "{}: dump frames", c.name);
    let cols = lammps[0].columns.clone();
    let mut worst: Vec<Worst> = cols.iter().map(|_| Worst::default()).collect();
    for (fa, fb) in lammps.iter().zip(&ours) {
        assert_eq!(fa.columns, fb.columns, "{}: dump columns", c.name);
        let (ra, rb) = (fa.by_id().unwrap(), fb.by_id().unwrap());
        assert_eq!(
            ra.keys().collect::<Vec<_>>(),
            rb.keys().collect::<Vec<_>>(),
            "{}: atom ids at step {}",
            c.name,
            fa.step
        );
        for (k, col) in cols.iter().enumerate() {
            let scale = ra.values().map(|row| row[k].abs()).fold(0.0, f64::max);
            let dim = ["x", "y", "z"].iter().position(|x| x == col);
            for (id, a) in &ra {
                let (x, y) = (a[k], rb[id][k]);
                let mut d = (x - y).abs();
                if let Some(m) = dim {
                    let l = fa.hi[m] - fa.lo[m];
                    d = d.min((d - l).abs());
                }
                let step = fa.step;
                worst[k].add(d, scale, || {
                    format!("step {step} atom {id}: LAMMPS {x:e}, sable {y:e}")
                });
                let ok = if step < c.exact_before {
                    x.to_bits() == y.to_bits()
                } else {
                    d <= TOL * scale
                };
                if !ok {
                    bad.push(format!(
                        "{} dump step {step} atom {id} {col}: LAMMPS {x:?}, sable {y:?}{}",
                        c.name,
                        if step < c.exact_before {
                            " (must be bit for bit before the first contact)"
                        } else {
                            ""
                        }
                    ));
                }
            }
        }
    }
    for (col, w) in cols.iter().zip(&worst) {
        report.push(format!(
            "{} dump {col:8}: max abs {:.3e}, of the column scale {:.3e}{}",
            c.name,
            w.abs,
            w.rel,
            if w.at.is_empty() {
                " (identical)".to_string()
            } else {
                format!(" ({})", w.at)
            }
        ));
    }
}

/// Runs case `c` and compares it with LAMMPS; panics with the first failures.
fn same_as_lammps(c: &Case) -> Run {
    let r = run_case(c);
    compare(&Cmp {
        name: c.name,
        lammps: reference(c.name),
        ours: &r,
        dump: c.dump,
        exact_before: c.exact_before,
        skip: c.skip,
    });
    r
}

/// What is compared: sable's run `ours` against LAMMPS's log.lammps and dump in `lammps`.
struct Cmp<'a> {
    name: &'a str,
    lammps: std::path::PathBuf,
    ours: &'a Run,
    dump: &'a str,
    exact_before: i64,
    skip: &'a [&'a str],
}

/// Thermo and dump of `c`; panics with the first failures.
fn compare(c: &Cmp) {
    let (mut report, mut bad) = (Vec::new(), Vec::new());
    compare_thermo(c, &mut report, &mut bad);
    compare_dump(c, &mut report, &mut bad);
    eprintln!("{}", report.join("\n"));
    assert!(
        bad.is_empty(),
        "{}: {} values differ from LAMMPS beyond the tolerance, first:\n{}",
        c.name,
        bad.len(),
        bad[..bad.len().min(10)].join("\n")
    );
}

/// Runs `deck` (text) through LAMMPS (scripts/lmp, as tests/live_lammps.rs: skipped when LAMMPS
/// cannot be installed, a failure under CI=true) and through sable, in fresh folders with the
/// beads of reference/lammps/`data_case`, and compares every value bit for bit: these decks
/// are short enough that no two beads touch.
fn live(name: &str, deck: &str, data_case: &str, dump: &str) {
    let Some(lmp) = lammps() else { return };
    let data = reference(data_case).join("data.beads");
    let ldir = fresh_dir(&format!("new-fixes-live-{name}-lammps"));
    std::fs::write(ldir.join("in.deck"), deck).unwrap();
    std::fs::copy(&data, ldir.join("data.beads")).unwrap();
    let o = std::process::Command::new(&lmp)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .env("OMP_NUM_THREADS", "1")
        .current_dir(&ldir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "LAMMPS failed on {name}:\n{}",
        std::fs::read_to_string(ldir.join("log.lammps")).unwrap_or_default()
    );
    let src = fresh_dir(&format!("new-fixes-live-{name}-deck"));
    std::fs::write(src.join("in.deck"), deck).unwrap();
    let r = run_sable(
        &format!("new-fixes-live-{name}-sable"),
        &src.join("in.deck"),
        &[data],
        &["-log", "log.lammps"],
    );
    assert!(r.ok, "sable failed on {name}:\n{}\n{}", r.stdout, r.stderr);
    compare(&Cmp {
        name,
        lammps: ldir,
        ours: &r,
        dump,
        exact_before: i64::MAX,
        skip: &[],
    });
}

/// The settings of the reference decks, for the live decks.
const LIVE_HEAD: &str = "units           si
atom_style      sphere
atom_modify     map array
boundary        p p p
newton          off
comm_modify     mode single vel yes
read_data       data.beads
neighbor        0.2 bin
neigh_modify    delay 0
pair_style      gran/hooke/history 5200 NULL 5.2 NULL 0.5 1
pair_coeff      * *
timestep        5e-4
group           A type 1
group           B type 2
group           C type 3
fix             1 all nve/sphere
";

// ---------------------------------------------------------------------------------------------
// Bad input: a small deck on the reference beads, the faulty line last but `run 0`.

const HEAD: &str = "units si
atom_style sphere
boundary p p p
comm_modify vel yes
read_data data.beads
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 1
pair_coeff * *
timestep 5e-4
fix 1 all nve/sphere
";

/// Runs HEAD + `lines` + `run 0`; the run must fail at line `line` of the deck (1-based,
/// counted from the first of `lines`) with an error holding every text of `want`, without a
/// panic.
fn refused(name: &str, lines: &str, line: usize, want: &[&str]) {
    let src = fresh_dir(&format!("new-fixes-bad-{name}"));
    let deck = src.join("in.bad");
    std::fs::write(&deck, format!("{HEAD}{lines}\nrun 0\n")).unwrap();
    let data = vec![reference("viscous").join("data.beads")];
    let r = run_sable(&format!("new-fixes-bad-run-{name}"), &deck, &data, &[]);
    let out = format!("{}{}", r.stdout, r.stderr);
    assert!(!r.ok, "{name}: sable accepted the deck:\n{out}");
    assert!(!out.contains("panicked"), "{name}: a panic:\n{out}");
    let err = out
        .lines()
        .find(|l| l.starts_with("ERROR:"))
        .unwrap_or_else(|| panic!("{name}: no ERROR line:\n{out}"));
    let at = format!("in.bad:{}:", HEAD.lines().count() + line);
    assert!(err.contains(&at), "{name}: not at {at}: {err}");
    for w in want {
        assert!(err.contains(w), "{name}: '{w}' not in: {err}");
    }
}

// ---------------------------------------------------------------------------------------------
// fix viscous

const VISCOUS: Case = Case {
    name: "viscous",
    dump: "dump.viscous",
    edits: &[],
    exact_before: 128,
    skip: &[],
};

/// Per-type gamma (`scale`, the later replacing the earlier), after gravity, on a group:
/// reference/lammps/viscous.
#[test]
fn viscous_is_lammps_viscous() {
    same_as_lammps(&VISCOUS);
}

#[test]
fn viscous_bad_input_is_refused() {
    refused(
        "viscous-no-gamma",
        "fix 3 all viscous",
        1,
        &["expected gamma"],
    );
    refused(
        "viscous-gamma-word",
        "fix 3 all viscous fast",
        1,
        &["'fast'", "expected gamma", "(a number)"],
    );
    refused(
        "viscous-type",
        "fix 3 all viscous 1.0 scale 4 0.5",
        1,
        &["'4'", "an atom type after scale from 1 to 3"],
    );
    refused(
        "viscous-ratio",
        "fix 3 all viscous 1.0 scale 1",
        1,
        &["scale ratio"],
    );
    refused(
        "viscous-keyword",
        "fix 3 all viscous 1.0 scal 1 0.5",
        1,
        &["'scal'", "unknown keyword", "scale"],
    );
}

// ---------------------------------------------------------------------------------------------
// fix addforce

const ADDFORCE: Case = Case {
    name: "addforce",
    dump: "dump.addforce",
    edits: &[(
        "fix_modify      push energy yes",
        "# fix_modify push energy yes: not in sable yet (thermo pe stays 0; see below)",
        "fix_modify is not a sable command yet",
    )],
    exact_before: 116,
    skip: &["PotEng"],
};

/// Numbers (with `fix_modify energy yes` in LAMMPS's deck), an equal-style variable, `every
/// 3`, then `thermo_modify norm yes` (the scalar and vector extensive): reference/lammps/
/// addforce.
#[test]
fn addforce_is_lammps_addforce() {
    let r = same_as_lammps(&ADDFORCE);
    // PotEng: LAMMPS's is f_push (fix_modify push energy yes, granular pairs have none);
    // sable has no fix_modify yet, so its pe is 0, and the energy is read as f_push
    let lammps =
        read_thermo(&std::fs::read_to_string(reference("addforce").join("log.lammps")).unwrap());
    for ((h, rows), (_, ours)) in lammps.iter().zip(read_thermo(&r.log())) {
        let pe = h.iter().position(|c| c == "PotEng").unwrap();
        let push = h.iter().position(|c| c == "f_push").unwrap();
        for (a, b) in rows.iter().zip(&ours) {
            assert_eq!(a[pe].to_bits(), a[push].to_bits(), "LAMMPS: pe = f_push");
            assert_eq!(b[pe], 0.0, "sable: pe is 0 without fix_modify energy");
        }
    }
}

/// Atom-style variables for a component and for `energy`, an equal-style one, `every 2` and
/// `every 3`, a static region and one that moves (region move v_dz), against LAMMPS run live:
/// every value bit for bit.
#[test]
fn addforce_atom_variables_energy_and_regions_as_lammps() {
    let deck = format!(
        "{LIVE_HEAD}variable        ax atom 0.2*x-0.1*vy
variable        ay equal 0.05*cos(step*0.03)
variable        e atom -0.1*x*x-0.05*y
variable        dz equal 0.5*sin(step*0.02)
region          half block 0 1.65 -1.65 1.65 -1.65 1.65 units box
region          slab block -1.65 1.65 -1.65 1.65 -0.5 0.5 move NULL NULL v_dz units box
fix             a A addforce v_ax v_ay 0.1 energy v_e
fix             b B addforce 0.2 -0.1 v_ax region half every 2
fix             c C addforce v_ay 0.0 0.3 region slab every 3
thermo_style    custom step atoms f_a f_a[1] f_a[2] f_a[3] f_b f_b[1] f_b[2] f_b[3] f_c f_c[1] f_c[2] f_c[3]
thermo_modify   norm no format float %.17g
thermo          5
dump            1 all custom 5 dump.live id type x y z vx vy vz fx fy fz
dump_modify     1 sort id format float %.17g
run             100
"
    );
    live("addforce", &deck, "addforce", "dump.live");
}

#[test]
fn addforce_bad_input_is_refused() {
    refused(
        "addforce-null",
        "fix 2 all addforce 1.0 NULL 0.0",
        1,
        &["'NULL'", "takes no NULL", "write 0"],
    );
    refused(
        "addforce-missing",
        "fix 2 all addforce 1.0 0.0",
        1,
        &["missing argument", "fz"],
    );
    refused(
        "addforce-word",
        "fix 2 all addforce 1.0 0.0 up",
        1,
        &["'up'", "fz", "a number, or v_name"],
    );
    refused(
        "addforce-every",
        "fix 2 all addforce 1.0 0.0 0.0 every 0",
        1,
        &["'0'", "every", ">= 1"],
    );
    refused(
        "addforce-region",
        "fix 2 all addforce 1.0 0.0 0.0 region nowhere",
        1,
        &["'nowhere'", "no region"],
    );
    refused(
        "addforce-energy-word",
        "fix 2 all addforce v_f 0.0 0.0 energy e",
        1,
        &["'e'", "v_name", "atom-style"],
    );
    refused(
        "addforce-keyword",
        "fix 2 all addforce 1.0 0.0 0.0 evry 2",
        1,
        &["'evry'", "unknown keyword", "every"],
    );
    // at the run (LAMMPS's init): the fix's line is named
    refused(
        "addforce-no-variable",
        "fix 2 all addforce v_nope 0.0 0.0",
        1,
        &["'v_nope'", "no variable", "fx of fix addforce"],
    );
    refused(
        "addforce-string-variable",
        "variable s string abc\nfix 2 all addforce v_s 0.0 0.0",
        2,
        &["'v_s'", "equal- or atom-style", "not string-style"],
    );
    refused(
        "addforce-energy-equal",
        "variable f equal 1.0\nvariable e equal 0.0\nfix 2 all addforce v_f 0.0 0.0 energy v_e",
        3,
        &[
            "'v_e'",
            "energy of fix addforce",
            "atom-style",
            "not equal-style",
        ],
    );
    refused(
        "addforce-energy-constant",
        "variable e atom 0.0\nfix 2 all addforce 1.0 0.0 0.0 energy v_e",
        2,
        &["'v_e'", "variable force only"],
    );
    // fix_modify energy yes: not in sable yet
    refused(
        "addforce-fix-modify",
        "fix 2 all addforce 1.0 0.0 0.0\nfix_modify 2 energy yes",
        2,
        &["'fix_modify'", "does not support this LAMMPS command yet"],
    );
}

// ---------------------------------------------------------------------------------------------
// fix setforce

const SETFORCE: Case = Case {
    name: "setforce",
    dump: "dump.setforce",
    edits: &[],
    exact_before: 141,
    skip: &[],
};

/// `setforce 0.0 0.0 0.0` on beads at rest (they never move, but turn), `setforce 0.0 NULL
/// v_fz` on others, between gravity (defined before: in the vectors) and viscous (defined
/// after: added to the set force): reference/lammps/setforce.
#[test]
fn setforce_is_lammps_setforce() {
    let r = same_as_lammps(&SETFORCE);
    // the frozen column never moves and keeps f = v = 0 exactly, while it turns
    let frames = r.frames("dump.setforce");
    let first = frames[0].by_id().unwrap();
    let col = |f: &Frame, c: &str| f.col(c).unwrap();
    let mut turned = false;
    for f in &frames {
        for (id, row) in f.by_id().unwrap() {
            if [5, 14, 23].contains(&id) {
                for c in ["x", "y", "z"] {
                    assert_eq!(row[col(f, c)], first[&id][col(f, c)], "atom {id} moved");
                }
                for c in ["vx", "vy", "vz", "fx", "fy", "fz"] {
                    assert_eq!(row[col(f, c)], 0.0, "atom {id} {c} at step {}", f.step);
                }
                turned |= row[col(f, "omegax")] != first[&id][col(f, "omegax")];
            }
        }
    }
    assert!(
        turned,
        "contacts turn the frozen beads (setforce leaves torques)"
    );
}

/// Atom- and equal-style variables, NULL, a static region and one that moves, with gravity
/// before and viscous after, against LAMMPS run live: every value bit for bit.
#[test]
fn setforce_atom_variables_and_regions_as_lammps() {
    let deck = format!(
        "{LIVE_HEAD}variable        sx atom -0.5*vx+0.1*y
variable        sz equal 0.2*sin(step*0.05)
variable        dx equal 0.6*sin(step*0.02)
region          right block 0 1.65 -1.65 1.65 -1.65 1.65 units box
region          slab block -0.5 0.5 -1.65 1.65 -1.65 1.65 move v_dx NULL NULL units box
fix             2 all gravity 1.0 vector 0 0 -1
fix             a A setforce v_sx NULL v_sz
fix             b B setforce 0.1 -0.2 NULL region right
fix             c C setforce NULL v_sx 0.0 region slab
fix             visc all viscous 0.5
thermo_style    custom step atoms f_a[1] f_a[2] f_a[3] f_b[1] f_b[2] f_b[3] f_c[1] f_c[2] f_c[3]
thermo_modify   norm no format float %.17g
thermo          5
dump            1 all custom 5 dump.live id type x y z vx vy vz fx fy fz omegax omegay omegaz
dump_modify     1 sort id format float %.17g
run             100
"
    );
    live("setforce", &deck, "setforce", "dump.live");
}

#[test]
fn setforce_bad_input_is_refused() {
    refused(
        "setforce-missing",
        "fix 2 all setforce 0.0 NULL",
        1,
        &["missing argument", "fz"],
    );
    refused(
        "setforce-word",
        "fix 2 all setforce 0.0 NULL zero",
        1,
        &["'zero'", "fz", "a number, NULL, or v_name"],
    );
    refused(
        "setforce-empty-name",
        "fix 2 all setforce v_ 0.0 0.0",
        1,
        &["'v_'", "variable name is missing"],
    );
    refused(
        "setforce-every",
        "fix 2 all setforce 0.0 0.0 0.0 every 2",
        1,
        &["'every'", "only keyword is region"],
    );
    refused(
        "setforce-region",
        "fix 2 all setforce 0.0 0.0 0.0 region",
        1,
        &["missing argument", "region ID"],
    );
    refused(
        "setforce-vector-variable",
        "variable v vector [1,2,3]\nfix 2 all setforce NULL NULL v_v",
        2,
        &["'v_v'", "fz of fix setforce", "not vector-style"],
    );
}
