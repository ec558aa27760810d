//! Thermo output and the run's log lines, in LAMMPS 2025's formats (`src/thermo.cpp`,
//! `src/finish.cpp`; docs/lammps-semantics/runtime.md section 3).
//!
//! Columns: floats `% -14.8g`, integers `%10d`, each followed by one space (integers by two),
//! the last column's trailing blank removed; headers centred in 14 (floats) or 11 (integers).

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::io::OutputPointers;
use crate::printf::c_format;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lost {
    Ignore,
    Warn,
    Error,
}

/// What one thermo column shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Col {
    /// a thermo keyword (step, atoms, ke, ...)
    Keyword(&'static str),
    /// `c_ID` or `c_ID[i]` (1-based)
    Compute(String, Option<usize>),
    /// `v_name`
    Variable(String),
    /// `v_name[i]` (1-based): an element of a vector-style variable, or atom i's value of an
    /// atom-style one
    VariableElement(String, usize),
    /// `f_ID` or `f_ID[i]` (1-based): a fix's global scalar or vector element
    Fix(String, Option<usize>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Thermo {
    /// `thermo N`; 0 = first and last step only
    pub every: i64,
    pub style: String,
    pub cols: Vec<(String, Col)>,
    /// `thermo_modify norm`; None = the unit system's default
    pub norm: Option<bool>,
    pub lost: Lost,
    pub lost_warned: bool,
    pub flush: bool,
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_line: Option<Vec<String>>,
    pub format_col: Vec<Option<String>>,
    /// thermo_modify temp: the compute used for temp/ke
    pub temp: String,
}

/// (keyword, header, integer?, extensive?)
pub(crate) const KEYWORDS: &[(&str, &str, bool, bool)] = &[
    ("step", "Step", true, false),
    ("elapsed", "Elapsed", true, false),
    ("elaplong", "Elaplong", true, false),
    ("dt", "Dt", false, false),
    ("time", "Time", false, false),
    ("cpu", "CPU", false, false),
    ("atoms", "Atoms", true, false),
    ("temp", "Temp", false, false),
    ("press", "Press", false, false),
    ("pe", "PotEng", false, true),
    ("ke", "KinEng", false, true),
    ("etotal", "TotEng", false, true),
    ("evdwl", "E_vdwl", false, true),
    ("ecoul", "E_coul", false, true),
    ("epair", "E_pair", false, true),
    ("ebond", "E_bond", false, true),
    ("eangle", "E_angle", false, true),
    ("edihed", "E_dihed", false, true),
    ("eimp", "E_impro", false, true),
    ("emol", "E_mol", false, true),
    ("elong", "E_long", false, true),
    ("etail", "E_tail", false, true),
    ("vol", "Volume", false, false),
    ("density", "Density", false, false),
    ("lx", "Lx", false, false),
    ("ly", "Ly", false, false),
    ("lz", "Lz", false, false),
    ("xlo", "Xlo", false, false),
    ("xhi", "Xhi", false, false),
    ("ylo", "Ylo", false, false),
    ("yhi", "Yhi", false, false),
    ("zlo", "Zlo", false, false),
    ("zhi", "Zhi", false, false),
    ("xlat", "Xlat", false, false),
    ("ylat", "Ylat", false, false),
    ("zlat", "Zlat", false, false),
    ("fmax", "Fmax", false, false),
    ("fnorm", "Fnorm", false, false),
    ("nbuild", "Nbuild", true, false),
    ("ndanger", "Ndanger", true, false),
];

impl Default for Thermo {
    fn default() -> Self {
        let mut t = Thermo {
            every: 0,
            style: "one".into(),
            cols: Vec::new(),
            norm: None,
            lost: Lost::Error,
            lost_warned: false,
            flush: false,
            format_float: None,
            format_int: None,
            format_line: None,
            format_col: Vec::new(),
            temp: "thermo_temp".into(),
        };
        for k in ["step", "temp", "epair", "emol", "etotal", "press"] {
            t.cols
                .push((k.to_string(), Col::Keyword(keyword(k).unwrap().0)));
        }
        t.format_col = vec![None; t.cols.len()];
        t
    }
}

fn keyword(k: &str) -> Option<(&'static str, &'static str, bool, bool)> {
    KEYWORDS.iter().find(|e| e.0 == k).copied()
}

/// Parse `c_ID`, `c_ID[i]`, `v_name`, or a keyword.
pub(crate) fn parse_col(w: &str) -> Result<Col> {
    if let Some(rest) = w.strip_prefix("c_") {
        let (id, idx) = split_index(rest, w)?;
        return Ok(Col::Compute(id.to_string(), idx));
    }
    if let Some(rest) = w.strip_prefix("v_") {
        return Ok(match split_index(rest, w)? {
            (name, None) => Col::Variable(name.to_string()),
            (name, Some(i)) => Col::VariableElement(name.to_string(), i),
        });
    }
    if let Some(rest) = w.strip_prefix("f_") {
        let (id, idx) = split_index(rest, w)?;
        return Ok(Col::Fix(id.to_string(), idx));
    }
    keyword(w).map(|k| Col::Keyword(k.0)).ok_or_else(|| {
        let mut d =
            Diag::new("unknown thermo keyword (expected a keyword, c_ID, c_ID[i] or v_name)")
                .word(w);
        if let Some(h) = crate::error::did_you_mean(w, KEYWORDS.iter().map(|k| k.0)) {
            d = d.help(h);
        }
        d
    })
}

fn split_index<'a>(s: &'a str, whole: &str) -> Result<(&'a str, Option<usize>)> {
    match s.find('[') {
        None => Ok((s, None)),
        Some(k) => {
            let inner = s[k + 1..].strip_suffix(']').ok_or_else(|| {
                Diag::new("expected ID[index] with a closing bracket").word(whole)
            })?;
            let i: usize = inner.parse().ok().filter(|&i| i >= 1).ok_or_else(|| {
                Diag::new("expected a positive integer index in brackets").word(whole)
            })?;
            Ok((&s[..k], Some(i)))
        }
    }
}

/// `thermo_style custom ...` / `one`: a new Thermo, as LAMMPS (earlier thermo_modify settings
/// are lost; the `thermo` interval is kept).
pub fn thermo_style(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    let style = a.choice(0, "a thermo style", &["one", "custom", "multi", "yaml"])?;
    let every = sim.thermo().every;
    let mut t = Thermo {
        every,
        ..Thermo::default()
    };
    match style {
        "one" => {}
        "custom" => {
            if a.len() < 2 {
                return Err(Diag::new("thermo_style custom needs at least one keyword"));
            }
            t.cols.clear();
            for k in 1..a.len() {
                let w = a.word(k, "a thermo keyword")?;
                t.cols.push((w.to_string(), parse_col(w)?));
            }
        }
        s => return Err(Diag::new("sable supports thermo_style one and custom only").word(s)),
    }
    t.style = style.to_string();
    t.format_col = vec![None; t.cols.len()];
    *sim.thermo_mut() = t;
    Ok(())
}

pub fn thermo_modify(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    if a.is_empty() {
        return Err(Diag::new(
            "expected keywords: norm, lost, flush, format, temp",
        ));
    }
    let mut k = 0;
    while k < a.len() {
        let t = sim.thermo_mut();
        match a.word(k, "a keyword")? {
            "norm" => {
                t.norm = Some(a.yes_no(k + 1, "norm")?);
                k += 2;
            }
            "lost" => {
                t.lost =
                    match a.choice(k + 1, "the lost-atom policy", &["ignore", "warn", "error"])? {
                        "ignore" => Lost::Ignore,
                        "warn" => Lost::Warn,
                        _ => Lost::Error,
                    };
                k += 2;
            }
            "lost/bond" => {
                a.choice(k + 1, "the lost-bond policy", &["ignore", "warn", "error"])?;
                k += 2;
            }
            "warn" => {
                a.word(k + 1, "a warning count or ignore/always/reset/default")?;
                k += 2;
            }
            "flush" => {
                t.flush = a.yes_no(k + 1, "flush")?;
                k += 2;
            }
            "line" => {
                let l = a.choice(k + 1, "the line style", &["one", "multi", "yaml"])?;
                if l != "one" {
                    return Err(Diag::new("sable supports thermo_modify line one only").word(l));
                }
                k += 2;
            }
            "temp" => {
                let id = a.word(k + 1, "a temperature compute ID")?;
                crate::compute::eval::require_temperature(sim, id)?;
                if sim.computes()[id].groupbit != 1 {
                    sim.warn("Temperature for thermo pressure is not for group all");
                }
                // LAMMPS Thermo::modify_params: the thermo pressure takes the new temperature
                // too (its kinetic term), and keeps it after a later thermo_style
                crate::compute::eval::reset_temperature(sim, "thermo_press", id)?;
                sim.thermo_mut().temp = id.to_string();
                k += 2;
            }
            "format" => {
                let what = a.word(k + 1, "line, int, float, none, a column number or keyword")?;
                match what {
                    "none" => {
                        t.format_float = None;
                        t.format_int = None;
                        t.format_line = None;
                        t.format_col = vec![None; t.cols.len()];
                        k += 2;
                        continue;
                    }
                    "line" => {
                        let f = a.word(k + 2, "a quoted list of formats")?;
                        t.format_line = Some(f.split_whitespace().map(|s| s.to_string()).collect());
                    }
                    "int" => {
                        let f = a.word(k + 2, "an integer format such as %8d")?;
                        if !f.contains('d') {
                            return Err(
                                Diag::new("the int format must contain a d conversion").word(f)
                            );
                        }
                        t.format_int = Some(f.to_string());
                    }
                    "float" => {
                        let f = a.word(k + 2, "a float format such as %.15g")?;
                        c_format(f, 1.0)
                            .map_err(|e| Diag::new(format!("bad format: {}", e.message)).word(f))?;
                        t.format_float = Some(f.to_string());
                    }
                    col => {
                        let f = a.word(k + 2, "a format")?;
                        let n = t.cols.len() as i64;
                        let idx = match col.parse::<i64>() {
                            Ok(i) if i >= 1 && i <= n => (i - 1) as usize,
                            Ok(i) if i < 0 && -i <= n => (n + i) as usize,
                            Ok(_) => {
                                return Err(Diag::new(format!("column number out of range 1..{n}"))
                                    .word(col))
                            }
                            Err(_) => {
                                t.cols.iter().position(|(w, _)| w == col).ok_or_else(|| {
                                    Diag::new("no thermo column with this keyword").word(col)
                                })?
                            }
                        };
                        t.format_col[idx] = Some(f.to_string());
                    }
                }
                k += 3;
            }
            "colname" | "press" | "triclinic/general" => {
                return Err(
                    Diag::new("sable does not support this thermo_modify keyword yet")
                        .word(a.w[k].text.clone()),
                )
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &["norm", "lost", "flush", "format", "temp", "line", "warn"],
                ))
            }
        }
    }
    Ok(())
}

enum Val {
    Int(i64),
    Float(f64),
}

/// The degrees of freedom of the thermo temperature (thermo `ke`: T dof kB / 2).
fn temp_dof(sim: &dyn OutputPointers) -> f64 {
    crate::compute::eval::dof(sim, &sim.thermo().temp)
}

fn norm_on(sim: &dyn OutputPointers) -> bool {
    let n = sim.sys().atoms.len();
    n > 0 && sim.thermo().norm.unwrap_or(sim.units().default_norm())
}

fn value(sim: &mut dyn OutputPointers, col: &Col) -> Result<Val> {
    let norm = norm_on(sim);
    let natoms = sim.sys().atoms.len() as f64;
    let nrm = |v: f64| if norm { v / natoms } else { v };
    Ok(match col {
        Col::Keyword(k) => {
            let d = sim.sys().domain.clone();
            let d = d.as_ref();
            let box_ = |f: &dyn Fn(&crate::domain::Domain) -> f64| d.map(f).unwrap_or(0.0);
            match *k {
                "step" => Val::Int(sim.sys().step),
                "elapsed" => Val::Int(sim.sys().step - sim.run_first()),
                "elaplong" => Val::Int(sim.sys().step - sim.run_first()),
                "dt" => Val::Float(sim.sys().dt),
                "time" => Val::Float(sim.sys().time()),
                // LAMMPS: wall time since the start of the run's loop (0 at its setup output)
                "cpu" => Val::Float(if sim.sys().step == sim.run_first() {
                    0.0
                } else {
                    sim.loop_started()
                        .map_or(0.0, |t| t.elapsed().as_secs_f64())
                }),
                "atoms" => Val::Int(sim.sys().atoms.len() as i64),
                "temp" => {
                    let t = sim.thermo().temp.clone();
                    Val::Float(crate::compute::eval::scalar(sim, &t)?)
                }
                "ke" => {
                    let t = sim.thermo().temp.clone();
                    let temp = crate::compute::eval::scalar(sim, &t)?;
                    // LAMMPS Thermo::compute_ke: `ke *= 0.5 * dof * boltz`, the factor first
                    let ke = temp * (0.5 * temp_dof(sim) * sim.units().boltz());
                    Val::Float(nrm(ke))
                }
                "pe" | "evdwl" | "ecoul" | "epair" | "ebond" | "eangle" | "edihed" | "eimp"
                | "emol" | "elong" | "etail" => Val::Float(0.0), // granular styles have no energy
                // etotal = pe + ke, and pe is 0
                "etotal" => {
                    let t = sim.thermo().temp.clone();
                    let temp = crate::compute::eval::scalar(sim, &t)?;
                    // LAMMPS Thermo::compute_ke: `ke *= 0.5 * dof * boltz`, the factor first
                    let ke = temp * (0.5 * temp_dof(sim) * sim.units().boltz());
                    Val::Float(nrm(ke))
                }
                "press" => Val::Float(crate::compute::eval::scalar(sim, "thermo_press")?),
                "vol" => Val::Float(box_(&|d| d.volume())),
                "density" => {
                    let m: f64 = sim.sys().atoms.rmass.iter().sum();
                    Val::Float(box_(&|d| m / d.volume()))
                }
                "lx" | "ly" | "lz" => {
                    let i = (k.as_bytes()[1] - b'x') as usize;
                    Val::Float(box_(&|d| d.boxhi[i] - d.boxlo[i]))
                }
                "xlo" | "ylo" | "zlo" => {
                    let i = (k.as_bytes()[0] - b'x') as usize;
                    Val::Float(box_(&|d| d.boxlo[i]))
                }
                "xhi" | "yhi" | "zhi" => {
                    let i = (k.as_bytes()[0] - b'x') as usize;
                    Val::Float(box_(&|d| d.boxhi[i]))
                }
                "xlat" | "ylat" | "zlat" => {
                    Val::Float(sim.lattice().spacing[(k.as_bytes()[0] - b'x') as usize])
                }
                "fmax" => Val::Float(
                    sim.sys()
                        .atoms
                        .f
                        .iter()
                        .map(|f| f.abs().max())
                        .fold(0.0, f64::max),
                ),
                "fnorm" => Val::Float(
                    sim.sys()
                        .atoms
                        .f
                        .iter()
                        .map(|f| f.norm_squared())
                        .sum::<f64>()
                        .sqrt(),
                ),
                "nbuild" => Val::Int(sim.sys().neigh.nbuilds as i64),
                "ndanger" => Val::Int(sim.sys().neigh.ndanger as i64),
                _ => unreachable!("keyword table"),
            }
        }
        Col::Compute(id, idx) => {
            let v = crate::compute::eval::global(sim, id, idx.map(|i| i - 1))?;
            let extensive = sim
                .computes()
                .get(id)
                .is_some_and(|c| c.extensive(idx.map(|i| i - 1)));
            Val::Float(if extensive { nrm(v) } else { v })
        }
        Col::Variable(name) => Val::Float(sim.evaluate_equal(name)?),
        Col::VariableElement(name, i) => Val::Float(sim.evaluate_text(&format!("v_{name}[{i}]"))?),
        Col::Fix(id, idx) => {
            let v = crate::fix::global(sim, id, idx.map(|i| i - 1))?;
            Val::Float(if crate::fix::extensive(sim, id, idx.map(|i| i - 1)) {
                nrm(v)
            } else {
                v
            })
        }
    })
}

fn header(t: &Thermo) -> String {
    let mut h = String::new();
    for (w, c) in &t.cols {
        let (name, int) = match c {
            Col::Keyword(k) => {
                let e = keyword(k).unwrap();
                (e.1.to_string(), e.2)
            }
            _ => (w.clone(), false),
        };
        if int {
            h.push_str(&format!("{name:^11} "));
        } else {
            h.push_str(&format!("{name:^14} "));
        }
    }
    h.pop();
    h
}

/// One thermo line (and the lost-atom check LAMMPS does first).
pub fn line(sim: &mut dyn OutputPointers) -> Result<String> {
    sim.next_read_epoch();
    lost_check(sim)?;
    let cols = sim.thermo().cols.clone();
    let mut out = String::new();
    let n = cols.len();
    for (i, (_, c)) in cols.iter().enumerate() {
        let v = value(sim, c)?;
        let t = sim.thermo();
        let user = t.format_col[i]
            .clone()
            .or_else(|| t.format_line.as_ref().and_then(|l| l.get(i).cloned()));
        let s = match v {
            Val::Int(x) => {
                let f = user
                    .or_else(|| t.format_int.clone())
                    .unwrap_or_else(|| "%10d ".into());
                c_format(&f, x as f64).map_err(|e| Diag::new(e.message))?
            }
            Val::Float(x) => {
                let f = user
                    .or_else(|| t.format_float.clone())
                    .unwrap_or_else(|| "% -14.8g".into());
                c_format(&f, x).map_err(|e| Diag::new(e.message))?
            }
        };
        out.push_str(&s);
        if i + 1 < n {
            out.push(' ');
        }
    }
    Ok(out)
}

/// LAMMPS `Thermo::lost_check`: compare the atom count with the expected one.
fn lost_check(sim: &mut dyn OutputPointers) -> Result<()> {
    let now = sim.sys().atoms.len() as u64;
    if now == sim.sys().natoms {
        return Ok(());
    }
    match sim.thermo().lost {
        Lost::Ignore => {}
        Lost::Error => {
            return Err(Diag::new(format!(
                "Lost atoms: original {} current {} (atoms left through a fixed boundary; use thermo_modify lost ignore|warn to go on)",
                sim.sys().natoms, now
            ))
            .at_step(sim.sys().step))
        }
        Lost::Warn => {
            if !sim.thermo().lost_warned {
                sim.warn(&format!("Lost atoms: original {} current {}", sim.sys().natoms, now));
                sim.thermo_mut().lost_warned = true;
            }
        }
    }
    sim.sys_mut().natoms = now;
    Ok(())
}

/// LAMMPS's checks at run setup that readers of averaged values read them on the steps they are
/// made: "Thermo and fix not computed at compatible times", "Dump custom and fix not computed at
/// compatible times".
pub(crate) fn check_compatible(sim: &dyn crate::io::OutputPointers) -> crate::error::Result<()> {
    use crate::error::Diag;
    let nfreq = |id: &str| sim.fixes().get(id).and_then(|f| f.state.nfreq());
    let thermo = sim.thermo();
    for (_, c) in &thermo.cols {
        if let Col::Fix(id, _) = c {
            if let Some(n) = nfreq(id) {
                if thermo.every > 0 && thermo.every % n != 0 {
                    return Err(Diag::new(format!(
                        "thermo every {} steps reads fix {id}, which averages every {n} steps: make the thermo interval a multiple of {n} (LAMMPS: Thermo and fix {id} not computed at compatible times)",
                        thermo.every
                    ))
                    .word(format!("f_{id}")));
                }
            }
        }
    }
    for d in sim.dumps().values() {
        if let crate::io::dump::Style::Custom(cols) = &d.style {
            for (name, c) in cols {
                if let crate::io::dump::Column::Fix(id, _) = c {
                    if let Some(n) = nfreq(id) {
                        if d.every % n != 0 {
                            return Err(Diag::new(format!(
                                "dump {} every {} steps reads fix {id}, which averages every {n} steps: make the dump interval a multiple of {n} (LAMMPS: Dump custom and fix not computed at compatible times)",
                                d.id, d.every
                            ))
                            .word(name.clone()));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// The lines LAMMPS prints when a run starts, with the notes of the run's plan.
pub(crate) fn print_setup(sim: &mut dyn OutputPointers, plan_notes: &[String]) {
    if let (_, Some(note)) = sim.choose_skin() {
        sim.note_once(&note);
    }
    let r = crate::scales::analyse(sim);
    for w in r.warnings {
        sim.warn_once(&w);
    }
    // the report's factor 10 between time scales is advice for choosing the model: `sable
    // check` lists where it is not kept, a run says so once (src/scales.rs)
    if !r.rules.is_empty() && !sim.check_mode() {
        let deck = sim
            .current()
            .map_or("DECK".to_string(), |(o, _)| o.file.to_string());
        sim.note_once(&format!(
            "the time scales of this deck are not a factor 10 apart everywhere (the report's table 4.1): 'sable check {deck}' says where"
        ));
    }
    if sim.nruns() == 0 && !sim.check_mode() {
        for n in plan_notes {
            sim.out().line(&format!("sable plan: {n}"));
        }
    }
    let (units, step, dt) = (sim.units(), sim.sys().step, sim.sys().dt);
    let o = sim.out();
    o.screen_line("Setting up Verlet run ...");
    o.screen_line(&format!("  Unit style    : {}", units.name()));
    o.screen_line(&format!("  Current step  : {step}"));
    o.screen_line(&format!("  Time step     : {dt}"));
}

/// Output at setup: dumps (if the step is a multiple), then the thermo header and first line.
pub(crate) fn setup_output(sim: &mut dyn OutputPointers) -> Result<()> {
    crate::io::dump::write_due(sim, true)?;
    let mem = memory_mb(sim);
    sim.out().line(&format!(
        "Per MPI rank memory allocation (min/avg/max) = {mem:.4} | {mem:.4} | {mem:.4} Mbytes"
    ));
    let h = header(sim.thermo());
    sim.out().line(&h);
    let l = line(sim)?;
    sim.out().line(&l);
    sim.out().flush_log();
    Ok(())
}

/// Output after a step: dumps, restart files, thermo (LAMMPS `Output::write` order).
pub(crate) fn step_output(sim: &mut dyn OutputPointers) -> Result<()> {
    crate::io::dump::write_due(sim, false)?;
    if let Some(r) = sim.restart() {
        if sim.sys().step % r.every == 0 {
            crate::io::restart::write_periodic(sim)?;
        }
    }
    let every = sim.thermo().every;
    if (every > 0 && sim.sys().step % every == 0) || sim.sys().step == sim.run_last() {
        let l = line(sim)?;
        sim.out().line(&l);
        // the log is flushed at every thermo line (a run killed outright keeps its log up to
        // there); `thermo_modify flush yes` also flushes the screen
        sim.out().flush_log();
        if sim.thermo().flush {
            sim.out().flush();
        }
    }
    Ok(())
}

fn memory_mb(sim: &dyn OutputPointers) -> f64 {
    let n = sim.sys().atoms.len() as f64;
    let per_atom = 8.0 * (3.0 * 6.0 + 2.0) + 4.0 * 5.0 + 8.0;
    let pairs = sim.sys().neigh.npairs() as f64
        * (4.0
            + 1.0
            + if sim.sys().neigh.history.is_some() {
                24.0
            } else {
                0.0
            });
    (n * per_atom + pairs) / (1024.0 * 1024.0)
}

/// The end-of-run summary (LAMMPS `Finish::end`).
pub(crate) fn finish_run(sim: &mut dyn OutputPointers, nsteps: i64, loop_time: f64) {
    let natoms = sim.sys().atoms.len();
    let (units, dt, nthreads, t) = (
        sim.units(),
        sim.sys().dt,
        sim.nthreads(),
        sim.timers().clone(),
    );
    let sys = sim.sys();
    let (npairs, nbuilds, ndanger, check) = (
        sys.neigh.npairs(),
        sys.neigh.nbuilds,
        sys.neigh.ndanger,
        sys.neigh_settings.check,
    );
    let o = sim.out();
    o.line(&format!(
        "Loop time of {} on {} procs for {} steps with {} atoms",
        fmt_g6(loop_time),
        1,
        nsteps,
        natoms
    ));
    o.line("");
    if units == crate::units::Units::Lj && nsteps > 0 && loop_time > 0.0 {
        let tps = nsteps as f64 / loop_time;
        let tau_day = 86400.0 * tps * dt;
        let rate = tps * natoms as f64;
        let (r, p) = if rate >= 1e9 {
            (rate / 1e9, "G")
        } else if rate >= 1e6 {
            (rate / 1e6, "M")
        } else if rate >= 1e3 {
            (rate / 1e3, "k")
        } else {
            (rate, "")
        };
        o.line(&format!(
            "Performance: {tau_day:.3} tau/day, {tps:.3} timesteps/s, {r:.3} {p}atom-step/s"
        ));
    }
    o.line(&format!(
        "100.0% CPU use with 1 MPI tasks x {nthreads} OpenMP threads"
    ));
    o.line("");
    o.line("MPI task timing breakdown:");
    o.line("Section |  min time  |  avg time  |  max time  |%varavg| %total");
    o.line("---------------------------------------------------------------");
    let total = loop_time.max(1e-300);
    let rows = [
        ("Pair", t.pair),
        ("Neigh", t.neigh),
        ("Comm", t.comm),
        ("Output", t.output),
        ("Modify", t.modify),
    ];
    let mut sum = 0.0;
    for (name, v) in rows {
        sum += v;
        let g = fmt_g5(v);
        o.line(&format!(
            "{name:<8}| {g:<10} | {g:<10} | {g:<10} |{:6.1} |{:6.2}",
            0.0,
            100.0 * v / total
        ));
    }
    let other = (loop_time - sum).max(0.0);
    o.line(&format!(
        "Other   |            | {:<10} |            |       |{:6.2}",
        fmt_g4(other),
        100.0 * other / total
    ));
    o.line("");
    o.line(&format!("Total # of neighbors = {npairs}"));
    if natoms > 0 {
        o.line(&format!(
            "Ave neighs/atom = {}",
            c_format("%.8g", npairs as f64 / natoms as f64).unwrap_or_default()
        ));
    }
    o.line(&format!("Neighbor list builds = {nbuilds}"));
    if check {
        o.line(&format!("Dangerous builds = {ndanger}"));
    } else {
        o.line("Dangerous builds not checked");
    }
    o.line("");
}

fn fmt_g6(v: f64) -> String {
    c_format("%.6g", v).unwrap_or_default()
}
fn fmt_g5(v: f64) -> String {
    c_format("%.5g", v).unwrap_or_default()
}
fn fmt_g4(v: f64) -> String {
    c_format("%.4g", v).unwrap_or_default()
}

/// `thermo N`
pub(crate) fn thermo_every(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    a.count(1, 1, "N")?;
    let w = a.word(0, "the thermo interval")?;
    if w.starts_with("v_") {
        return Err(Diag::new("sable does not support a variable thermo interval yet").word(w));
    }
    sim.thermo_mut().every = a.int_min(0, 0, "the thermo interval (steps)")?;
    Ok(())
}

/// A thermo keyword's current value, for formulas (`variable x equal ke`): normalised as thermo
/// output is (LAMMPS `Thermo::evaluate_keyword`).
pub(crate) fn keyword_value(sim: &mut dyn OutputPointers, kw: &str) -> Option<Result<f64>> {
    let k = keyword(kw)?;
    if sim.sys().domain.is_none()
        && !matches!(k.0, "step" | "dt" | "time" | "elapsed" | "elaplong" | "cpu")
    {
        return Some(Err(Diag::new(
            "variable evaluation before the simulation box is defined",
        )
        .word(kw)));
    }
    // The temperature compute counts its degrees of freedom when a run sets it up: before the
    // first run LAMMPS refuses these keywords in formulas ("Thermo keyword in variable requires
    // thermo to use/init temp"), where sable would otherwise give 0.
    if !sim.running() && sim.nruns() == 0 && matches!(k.0, "temp" | "ke" | "etotal" | "press") {
        return Some(Err(Diag::new(format!(
            "thermo keyword {} in a formula before the first run: the temperature compute is set up by a run (LAMMPS refuses it too); use ke(group) or a compute",
            k.0
        ))
        .word(kw)));
    }
    Some(value(sim, &Col::Keyword(k.0)).map(|v| match v {
        Val::Int(i) => i as f64,
        Val::Float(f) => f,
    }))
}
