//! `fix pour`: insert granular particles into a region, with LAMMPS 2025's random stream and draw
//! order, so that the same seed gives the same beads (doc `fix_pour.rst`). The algorithm is in
//! [`core`], checked bit for bit against LAMMPS 22 Jul 2025; this file connects it to the deck
//! (parsing, the 2013 `diam LO HI` form) and to the engine (insertion in `pre_exchange`).

pub mod core;

use self::core::{Pour, PourGravity, PourParams, RegionInfo, RegionShape};
use crate::atoms::{NewAtom, V3};
use crate::commands::args::Args;
use crate::domain::Shape;
use crate::error::{did_you_mean, Diag, Result};
use crate::fix::FixKind;
use crate::sim::Sim;

#[derive(Clone, Debug)]
pub struct PourFix {
    pub params: PourParams,
    /// set up at the first run (LAMMPS computes the schedule then, with the dt of that run)
    pub pour: Option<Pour>,
    pub defined_step: i64,
    pub groupbit: u32,
    /// the line printed once the schedule is known
    pub info_printed: bool,
}

impl PartialEq for PourFix {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params && self.defined_step == other.defined_step
    }
}

/// Words each keyword takes after it (for the pre-scan that names unknown keywords).
fn keyword_arity(args: &[&str], i: usize) -> Option<usize> {
    Some(match args[i] {
        "region" | "id" | "rate" | "rigid" | "shake" | "mol" | "molfrac" => 1,
        "ignore" => 0,
        "dens" | "vol" => 2,
        "vel" => 5,
        "diam" => match args.get(i + 1).copied() {
            Some("one") => 2,
            Some("range") => 3,
            Some("poly") => {
                let n: usize = args.get(i + 2)?.parse().ok()?;
                2 + 2 * n
            }
            _ => 2,
        },
        _ => return None,
    })
}

const KEYWORDS: &[&str] = &[
    "region", "diam", "dens", "vol", "rate", "vel", "id", "ignore", "mol", "molfrac", "rigid",
    "shake",
];

impl PourFix {
    pub fn parse(sim: &mut Sim, a: &Args, groupbit: u32, id: &str) -> Result<PourFix> {
        let mut words: Vec<String> = a.w.iter().map(|w| w.text.clone()).collect();
        if words.len() < 3 {
            return Err(Diag::new(
                "expected N type seed followed by keywords (region ID is required)",
            ));
        }
        // The 2013 form `diam LO HI`: a number right after `diam`.
        let mut legacy_note = None;
        if let Some(k) = words.iter().position(|w| w == "diam") {
            if words
                .get(k + 1)
                .is_some_and(|w| crate::commands::args::parse_f64(w).is_some())
            {
                let before = words.join(" ");
                let modern = core::modernize_legacy_pour(&before).map_err(Diag::new)?;
                legacy_note = Some(format!(
                    "legacy 'fix {id} {} pour {before}' (diam LO HI) means 'fix {id} {} pour {modern}' in LAMMPS 2025",
                    sim.groups.names[groupbit.trailing_zeros() as usize].as_deref().unwrap_or("all"),
                    sim.groups.names[groupbit.trailing_zeros() as usize].as_deref().unwrap_or("all"),
                ));
                words = modern.split_whitespace().map(|s| s.to_string()).collect();
            }
        }
        let refs: Vec<&str> = words.iter().map(|s| s.as_str()).collect();
        // name unknown or truncated keywords precisely before the LAMMPS-order checks
        for k in 0..3 {
            if crate::commands::args::parse_i64(refs[k]).is_none() {
                let what = [
                    "N (the number of particles)",
                    "the atom type",
                    "the random seed",
                ][k];
                return Err(Diag::new(format!("expected {what} (an integer)")).word(refs[k]));
            }
        }
        let mut i = 3;
        while i < refs.len() {
            match keyword_arity(&refs, i) {
                Some(n) => {
                    if i + n >= refs.len() + usize::from(n == 0) && n > 0 {
                        return Err(Diag::new(format!("keyword {} needs {n} value(s)", refs[i]))
                            .word(refs[i]));
                    }
                    i += 1 + n;
                }
                None => {
                    let w = refs[i];
                    let mut d = Diag::new(format!(
                        "unknown keyword: expected one of {}",
                        KEYWORDS.join(", ")
                    ))
                    .word(w);
                    if "region".starts_with(w) && !w.is_empty() {
                        let last = sim
                            .regions
                            .keys()
                            .last()
                            .cloned()
                            .unwrap_or_else(|| "ID".into());
                        d = d.help(format!(
                            "did you mean 'region {last}'? (the report's printed page cuts this line at 'reg')"
                        ));
                    } else if let Some(h) = did_you_mean(w, KEYWORDS.iter().copied()) {
                        d = d.help(h);
                    }
                    return Err(d);
                }
            }
        }
        let lattice = sim.lattice.clone();
        let regions = &sim.regions;
        let lookup = |rid: &str| -> Option<RegionInfo> {
            let r = regions.get(rid)?;
            let _ = &lattice;
            Some(match &r.shape {
                Shape::Block { lo, hi } => RegionInfo {
                    shape: RegionShape::Block { lo: *lo, hi: *hi },
                    has_bbox: r.inside,
                    dynamic: false,
                },
            })
        };
        let params = PourParams::parse(&refs, sim.ntypes as i32, &lookup).map_err(|m| {
            let mut d = Diag::new(m.clone());
            if m.contains("region") && m.contains("does not exist") {
                if let Some(k) = refs.iter().position(|w| *w == "region") {
                    let w = refs.get(k + 1).copied().unwrap_or("");
                    d = d.word(w);
                    if let Some(h) = did_you_mean(w, sim.regions.keys().map(|s| s.as_str())) {
                        d = d.help(h);
                    }
                }
            }
            d
        })?;
        if let Some(n) = legacy_note {
            sim.note_once(&n);
        }
        Ok(PourFix {
            params,
            pour: None,
            defined_step: sim.step,
            groupbit,
            info_printed: false,
        })
    }

    pub fn next_step(&self) -> Option<i64> {
        self.pour.as_ref().and_then(|p| p.next_insertion_step())
    }

    pub fn max_radius(&self) -> f64 {
        self.params.max_radius()
    }
}

/// The (single, constant) gravity fix pour needs.
fn gravity(sim: &Sim) -> Result<PourGravity> {
    let gs: Vec<_> = sim
        .fixes
        .values()
        .filter_map(|f| match &f.kind {
            FixKind::Gravity(g) => Some(g),
            _ => None,
        })
        .collect();
    match gs.as_slice() {
        [g] => Ok(PourGravity {
            magnitude: g.magnitude,
            direction: g.dir,
            ftm2v: 1.0,
        }),
        [] => Err(Diag::new(
            "fix pour needs a fix gravity (LAMMPS: There must be a fix gravity with fix pour)",
        )),
        _ => Err(Diag::new("fix pour needs exactly one fix gravity")),
    }
}

/// Run setup: build the schedule at the first run (LAMMPS computes it then) and move the next
/// event to the first step of this run (LAMMPS `setup_pre_exchange`).
pub fn setup_run(sim: &mut Sim) -> Result<()> {
    let ids: Vec<String> = sim
        .fixes
        .values()
        .filter(|f| matches!(f.kind, FixKind::Pour(_)))
        .map(|f| f.id.clone())
        .collect();
    if ids.is_empty() {
        return Ok(());
    }
    let g = gravity(sim)?;
    let d = sim.domain()?.clone();
    let periodic = [d.periodic(0), d.periodic(1), d.periodic(2)];
    let (step, dt, maxtag) = (sim.step, sim.dt, sim.atoms.max_tag());
    let mut lines = Vec::new();
    for id in ids {
        let f = sim.fixes.get_mut(&id).unwrap();
        let FixKind::Pour(p) = &mut f.kind else {
            unreachable!()
        };
        match &p.pour {
            None => {
                let mut pour = Pour::new(
                    p.params.clone(),
                    p.defined_step,
                    dt,
                    g,
                    d.boxlo,
                    d.boxhi,
                    periodic,
                )
                .map_err(|m| Diag::new(m).in_command(&f.origin, "fix pour"))?;
                pour.set_initial_max_id(maxtag);
                lines.push(pour.info_line().to_string());
                p.pour = Some(pour);
            }
            Some(pour) => pour
                .recheck(g)
                .map_err(|m| Diag::new(m).in_command(&f.origin, "fix pour"))?,
        }
        p.pour.as_mut().unwrap().setup_run(step);
    }
    for l in lines {
        sim.out.line(&l);
    }
    Ok(())
}

/// Insertion events due at this step (LAMMPS `FixPour::pre_exchange`), before the periodic wrap.
pub fn pre_exchange(sim: &mut Sim) -> Result<()> {
    let step = sim.step;
    let due: Vec<String> = sim
        .fixes
        .values()
        .filter(|f| matches!(&f.kind, FixKind::Pour(p) if p.next_step() == Some(step)))
        .map(|f| f.id.clone())
        .collect();
    for id in due {
        let d = sim.domain()?.clone();
        let xs: Vec<[f64; 3]> = sim.atoms.x.iter().map(|p| [p.x, p.y, p.z]).collect();
        let maxtag = sim.atoms.max_tag();
        let f = sim.fixes.get_mut(&id).unwrap();
        let FixKind::Pour(p) = &mut f.kind else {
            unreachable!()
        };
        let groupbit = p.groupbit;
        let pour = p.pour.as_mut().expect("pour set up at run setup");
        let ins = pour.insert(step, &xs, &sim.atoms.radius, d.boxlo, d.boxhi);
        let base = pour.id_base(maxtag);
        let first_new = sim.atoms.len();
        for b in &ins.beads {
            sim.atoms.push(NewAtom {
                tag: base + b.seq as i64 + 1,
                type_: b.atom_type,
                x: V3::new(b.x[0], b.x[1], b.x[2]),
                v: V3::new(b.v[0], b.v[1], b.v[2]),
                omega: V3::new(b.omega[0], b.omega[1], b.omega[2]),
                radius: b.radius,
                rmass: b.rmass,
                image: [0; 3],
            });
        }
        let n = sim.atoms.len();
        for i in first_new..n {
            sim.atoms.mask[i] |= groupbit;
        }
        sim.natoms += ins.beads.len() as u64;
        init_new_atoms(sim, first_new);
        if let Some(w) = ins.warning {
            sim.warn(&w);
        }
    }
    Ok(())
}

/// Per-atom arrays of computes that start from the atom's creation (compute displace/atom: the
/// reference is the position at insertion, as LAMMPS's `set_arrays`).
pub fn init_new_atoms(sim: &mut Sim, first: usize) {
    let Some(d) = sim.domain.clone() else { return };
    let keys: Vec<String> = sim
        .computes
        .values()
        .filter(|c| matches!(c.kind, crate::compute::ComputeKind::DisplaceAtom))
        .map(|c| format!("compute:{}", c.id))
        .collect();
    for key in keys {
        let n = sim.atoms.len();
        let xu: Vec<V3> = (first..n)
            .map(|i| d.unmap(&sim.atoms.x[i], &sim.atoms.image[i]))
            .collect();
        let e = sim.atoms.extra_mut(&key, 3);
        for (k, u) in xu.iter().enumerate() {
            let i = first + k;
            e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
        }
    }
}
