//! `fix pour`: insert granular particles into a region, with LAMMPS 2025's random stream and draw
//! order, so that the same seed gives the same beads (doc `fix_pour.rst`). The algorithm is in
//! [`core`], checked bit for bit against LAMMPS 22 Jul 2025; this file connects it to the deck
//! (parsing, the 2013 `diam LO HI` form) and to the engine (insertion in `pre_exchange`).

pub mod core;
pub mod params;

use self::core::{Pour, PourGravity, PourParams, RegionInfo, RegionShape};
use crate::atoms::{NewAtom, V3};
use crate::domain::Shape;
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::input::args::{parse_f64, Args};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "pour",
        status: Status::Partial,
        summary: "pour granular particles into a region, LAMMPS's random stream",
        usage: "fix ID group pour N type seed keyword values ...",
        notes: "`region` (block, or z `cylinder` with LAMMPS's draws in its disc), `diam \
        one/range/poly` (and the 2013 `diam LO HI`), `dens`, `vol`, `rate`, `vel`, `id`, `ignore`; \
        global scalar `f_ID` = beads inserted",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(PourFix::parse(sim, f.args, f.groupbit, f.id)?))
}

#[derive(Clone, Debug)]
pub struct PourFix {
    pub params: PourParams,
    /// set up at the first run (LAMMPS computes the schedule then, with the dt of that run)
    pub pour: Option<Pour>,
    pub defined_step: i64,
    pub groupbit: u32,
    /// the line printed once the schedule is known
    pub info_printed: bool,
    /// the column of molecule IDs (`fix property/atom mol`), found at run setup
    molcol: Option<crate::atoms::ColumnId>,
    /// `id next`: the largest molecule ID so far
    maxmol_next: Option<i64>,
}

impl PartialEq for PourFix {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params && self.defined_step == other.defined_step
    }
}

const KEYWORDS: &[&str] = &[
    "region", "diam", "dens", "vol", "rate", "vel", "id", "ignore", "mol", "molfrac", "rigid",
    "shake",
];

/// `lo` at word `i` must not exceed `hi` at word `i + 1`.
fn ordered(a: &Args, i: usize, lo: f64, hi: f64, what: &str) -> Result<()> {
    if lo > hi {
        return Err(
            Diag::new(format!("expected {what} LO HI with LO <= HI")).word(format!(
                "{} {}",
                a.w[i].text,
                a.w[i + 1].text
            )),
        );
    }
    Ok(())
}

/// Check every word of `fix ... pour` (2013 or 2025 form) before the LAMMPS-order parse, so that
/// an error names the word and what was expected there. `sim`: the deck's state, for the atom
/// type range and the region (None for `sable translate`, which checks the syntax only);
/// `last_region`: the last region defined, for the help of a missing or cut `region` keyword.
pub fn check_words(
    sim: Option<&dyn Pointers>,
    a: &Args,
    last_region: Option<&str>,
    dimension: usize,
) -> Result<()> {
    for (k, what) in [
        "N (the number of particles)",
        "the atom type",
        "the random seed",
    ]
    .iter()
    .enumerate()
    {
        let v = a.int(k, what)?;
        if i32::try_from(v).is_err() {
            return Err(Diag::new(format!("expected {what} below 2^31")).word(a.w[k].text.clone()));
        }
    }
    let molecule_mode = (3..a.len()).any(|k| a.w[k].text == "mol");
    if let Some(sim) = sim {
        let ntypes = sim.ntypes() as i64;
        let t = a.int(1, "the atom type")?;
        if molecule_mode {
            // with mol, the type is an offset added to the template's types
            if !(0..=ntypes).contains(&t) {
                return Err(Diag::new(format!(
                    "expected the atom type offset in 0..{ntypes} (with mol it is added to the template's types)"
                ))
                .word(a.w[1].text.clone()));
            }
        } else if !(1..=ntypes).contains(&t) {
            return Err(Diag::new(format!("expected the atom type in 1..{ntypes}"))
                .word(a.w[1].text.clone()));
        }
    }
    if a.int(2, "the random seed")? <= 0 {
        return Err(Diag::new("expected the random seed > 0").word(a.w[2].text.clone()));
    }
    let mut region = false;
    let mut i = 3;
    while i < a.len() {
        let kw = a.w[i].text.as_str();
        match kw {
            "region" => {
                let rid = a.word(i + 1, "a region ID")?;
                if let Some(sim) = sim {
                    let r = sim.region(rid)?;
                    if r.motion.is_some() {
                        return Err(Diag::new(
                            "fix pour needs a static region (LAMMPS: Fix pour region cannot be dynamic)",
                        )
                        .word(r.id.clone()));
                    }
                    if !r.inside {
                        return Err(Diag::new(
                            "fix pour needs a region with side in (inserting outside a region is not possible)",
                        )
                        .word(r.id.clone()));
                    }
                }
                region = true;
                i += 2;
            }
            "diam" => {
                let style = a.word(i + 1, "a diameter style: one, range or poly")?;
                if parse_f64(style).is_some() {
                    // 2013: diam LO HI
                    let lo = a.positive(i + 1, "the smallest diameter")?;
                    let hi = a.positive(i + 2, "the largest diameter")?;
                    ordered(a, i + 1, lo, hi, "diam")?;
                    i += 3;
                } else {
                    match a.choice(i + 1, "a diameter style", &["one", "range", "poly"])? {
                        "one" => {
                            a.positive(i + 2, "the diameter")?;
                            i += 3;
                        }
                        "range" => {
                            let lo = a.positive(i + 2, "the smallest diameter")?;
                            let hi = a.positive(i + 3, "the largest diameter")?;
                            ordered(a, i + 2, lo, hi, "diam range")?;
                            i += 4;
                        }
                        _ => {
                            let n = a.int_min(i + 2, 1, "the number of diameters")?;
                            let mut j = i + 3;
                            for _ in 0..n {
                                a.positive(j, "a diameter")?;
                                a.non_negative(j + 1, "the fraction of this diameter")?;
                                j += 2;
                            }
                            i = j;
                        }
                    }
                }
            }
            "dens" => {
                let lo = a.positive(i + 1, "the smallest density")?;
                let hi = a.positive(i + 2, "the largest density")?;
                ordered(a, i + 1, lo, hi, "dens")?;
                i += 3;
            }
            "vol" => {
                a.positive(i + 1, "the volume fraction")?;
                a.int_min(i + 2, 1, "the number of insertion attempts")?;
                i += 3;
            }
            "rate" => {
                a.f64(i + 1, "the insertion rate")?;
                i += 2;
            }
            "vel" if dimension == 2 => {
                // 2d: vxlo vxhi vy (the y speed at the top of the region)
                let xlo = a.f64(i + 1, "vxlo")?;
                let xhi = a.f64(i + 2, "vxhi")?;
                ordered(a, i + 1, xlo, xhi, "vel vx")?;
                a.f64(i + 3, "vy")?;
                i += 4;
            }
            "vel" => {
                let xlo = a.f64(i + 1, "vxlo")?;
                let xhi = a.f64(i + 2, "vxhi")?;
                ordered(a, i + 1, xlo, xhi, "vel vx")?;
                let ylo = a.f64(i + 3, "vylo")?;
                let yhi = a.f64(i + 4, "vyhi")?;
                ordered(a, i + 3, ylo, yhi, "vel vy")?;
                a.f64(i + 5, "vz")?;
                i += 6;
            }
            "id" => {
                a.choice(i + 1, "the id style", &["max", "next"])?;
                i += 2;
            }
            "ignore" => i += 1,
            "mol" => {
                let mid = a.word(i + 1, "a molecule template ID")?;
                if let Some(sim) = sim {
                    let m = sim.molecule(mid)?;
                    let t = a.int(1, "the atom type")?;
                    if t + m.ntypes as i64 > sim.ntypes() as i64 {
                        return Err(Diag::new(format!(
                            "the template's types offset by {t} go beyond the box's {} atom types (LAMMPS: Invalid atom type in fix pour mol command)",
                            sim.ntypes()
                        ))
                        .word(mid));
                    }
                }
                i += 2;
            }
            "molfrac" => {
                if !(3..i).any(|k| a.w[k].text == "mol") {
                    return Err(Diag::new(
                        "molfrac needs the mol keyword before it (LAMMPS: must specify mol keyword before molfrac)",
                    )
                    .word(kw));
                }
                let f = a.positive(i + 1, "the fraction of the template's molecule")?;
                if (f - 1.0).abs() > 0.001 {
                    return Err(Diag::new(
                        "expected molfrac 1.0: sable's templates hold one molecule each, which every insertion takes (LAMMPS: Illegal fix pour command molfrac)",
                    )
                    .word(a.w[i + 1].text.clone()));
                }
                i += 2;
            }
            "rigid" => {
                if !(3..a.len()).any(|k| a.w[k].text == "mol") {
                    return Err(Diag::new(
                        "rigid needs the mol keyword: only molecules can be rigid bodies (LAMMPS: Cannot use fix pour rigid and not molecule)",
                    )
                    .word(kw));
                }
                a.word(i + 1, "the ID of a fix rigid/small")?;
                i += 2;
            }
            "shake" => {
                return Err(Diag::new(
                    "fix pour shake is not supported: sable's molecules have no bonds to constrain",
                )
                .word(kw))
            }
            _ => {
                let mut d = a.unknown_keyword(i, KEYWORDS);
                if !kw.is_empty() && "region".starts_with(kw) {
                    let last = last_region.unwrap_or("ID");
                    d = d.help(format!(
                        "did you mean 'region {last}'? the report's printed deck cuts this line at 'reg'"
                    ));
                }
                return Err(d);
            }
        }
    }
    if !region {
        let mut d = Diag::new(
            "missing keyword region: expected 'region ID', the region to insert into (LAMMPS: Must specify a region in fix pour)",
        );
        if let Some(last) = last_region {
            d = d.help(format!("for example 'region {last}'"));
        }
        return Err(d);
    }
    Ok(())
}

/// The words after `pour` in LAMMPS 2025 syntax when they hold the 2013 form `diam LO HI` (a
/// number right after `diam`, meaning a uniform range of diameters), None when they do not. The
/// modern form is `diam range LO HI`; with LO == HI it is `diam one LO`, the form a translation
/// gives (the two differ by one discarded random draw per bead, and neither reproduces the 2013
/// random stream, whose draw order was different). Shared by the one-line note of
/// [`PourFix::parse`] and `sable translate`.
pub fn modern_pour_words(words: &[String], dimension: usize) -> Result<Option<Vec<String>>> {
    let Some(k) = words.iter().position(|w| w == "diam") else {
        return Ok(None);
    };
    if words.get(k + 1).is_none_or(|w| parse_f64(w).is_none()) {
        return Ok(None);
    }
    let before = words.join(" ");
    let mut modern = core::modernize_legacy_pour(&before, dimension).map_err(Diag::new)?;
    let num = |i: usize| words.get(i).and_then(|w| parse_f64(w));
    if let (Some(lo), Some(hi)) = (num(k + 1), num(k + 2)) {
        if lo == hi {
            let mut w = words.to_vec();
            w[k + 1] = "one".into(); // w[k + 2] is the diameter
            modern = w.join(" ");
        }
    }
    Ok(Some(
        modern.split_whitespace().map(|s| s.to_string()).collect(),
    ))
}

impl PourFix {
    pub fn parse(sim: &mut dyn Pointers, a: &Args, groupbit: u32, id: &str) -> Result<PourFix> {
        let last_region = sim.regions().keys().last().map(|s| s.as_str());
        check_words(Some(sim), a, last_region, sim.dimension())?;
        let mut words: Vec<String> = a.w.iter().map(|w| w.text.clone()).collect();
        let mut legacy_note = None;
        if let Some(modern) = modern_pour_words(&words, sim.dimension())? {
            let (before, modern_text) = (words.join(" "), modern.join(" "));
            legacy_note = Some(format!(
                "legacy 'fix {id} {} pour {before}' (diam LO HI) means 'fix {id} {} pour {modern_text}' in LAMMPS 2025",
                sim.groups().names[groupbit.trailing_zeros() as usize].as_deref().unwrap_or("all"),
                sim.groups().names[groupbit.trailing_zeros() as usize].as_deref().unwrap_or("all"),
            ));
            words = modern;
        }
        let refs: Vec<&str> = words.iter().map(|s| s.as_str()).collect();
        let lattice = sim.lattice().clone();
        let regions = sim.regions();
        let lookup = |rid: &str| -> Option<RegionInfo> {
            let r = regions.get(rid)?;
            let _ = &lattice;
            Some(match &r.shape {
                Shape::Block { lo, hi } => RegionInfo {
                    shape: RegionShape::Block { lo: *lo, hi: *hi },
                    has_bbox: r.inside,
                    dynamic: false,
                },
                // LAMMPS RegCylinder: a bounding box for side in only
                Shape::Cylinder {
                    axis,
                    c1,
                    c2,
                    radius,
                    lo,
                    hi,
                } => RegionInfo {
                    shape: RegionShape::Cylinder {
                        axis: ['x', 'y', 'z'][*axis],
                        c1: *c1,
                        c2: *c2,
                        radius: *radius,
                        lo: *lo,
                        hi: *hi,
                    },
                    has_bbox: r.inside,
                    dynamic: false,
                },
                _ => RegionInfo {
                    shape: RegionShape::Other(r.style.to_string()),
                    has_bbox: r.bbox().is_some(),
                    dynamic: false,
                },
            })
        };
        let mut params = PourParams::parse(&refs, sim.ntypes() as i32, &lookup, sim.dimension())
            .map_err(Diag::new)?;
        if let Some(mid) = &params.mol {
            params.template = Some(sim.molecule(mid)?);
        }
        if let Some(n) = legacy_note {
            sim.note_once(&n);
        }
        Ok(PourFix {
            params,
            pour: None,
            defined_step: sim.sys().step,
            groupbit,
            info_printed: false,
            molcol: None,
            maxmol_next: None,
        })
    }

    pub fn next_step(&self) -> Option<i64> {
        self.pour.as_ref().and_then(|p| p.next_insertion_step())
    }

    /// The largest radius it inserts (LAMMPS `extract("radius")`): with `mol`, the template's
    /// largest atom.
    pub fn max_radius(&self) -> f64 {
        match &self.params.template {
            Some(t) => (0..t.natoms()).map(|i| t.radius_of(i)).fold(0.0, f64::max),
            None => self.params.max_radius(),
        }
    }
}

/// The largest molecule ID (LAMMPS `FixPour::find_maxid`), 0 without molecule IDs.
fn max_molecule(sys: &System, col: Option<crate::atoms::ColumnId>) -> i64 {
    col.and_then(|c| sys.atoms.column(c))
        .map_or(0, |e| e.data.iter().fold(0.0f64, |m, &v| m.max(v)) as i64)
}

/// The (single, constant) gravity fix pour needs.
fn gravity(sim: &dyn Pointers) -> Result<PourGravity> {
    // LAMMPS: `modify->find_fix_by_style("^gravity")`, whose magnitude and direction it reads
    let gs: Vec<_> = sim
        .fixes()
        .values()
        .filter_map(|f| f.as_style::<crate::fix::gravity::Gravity>())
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

/// The errors of the schedule, in words a user can act on (with LAMMPS's message).
fn setup_error(m: String, region: &str) -> Diag {
    match m.as_str() {
        "Fix pour insertion count per timestep is 0" => Diag::new(format!(
            "no bead fits in the insertion region: its volume times the volume fraction is less than one bead of the largest diameter (LAMMPS: {m})"
        ))
        .word(region),
        "Insertion region extends outside simulation box" => Diag::new(format!(
            "the insertion region must lie inside the simulation box (LAMMPS: {m})"
        ))
        .word(region),
        _ => Diag::new(m),
    }
}

impl FixStyle for PourFix {
    fn setmask(&self) -> u32 {
        mask::PRE_EXCHANGE
    }

    /// Run setup: build the schedule at the first run (LAMMPS computes it then) and move the
    /// next event to the first step of this run (LAMMPS `setup_pre_exchange`).
    fn setup_run(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        // (LAMMPS checks at the run: the error names the run command)
        let g = gravity(sim)?;
        let d = sim.sys().domain()?.clone();
        let (step, dt, maxtag) = (sim.sys().step, sim.sys().dt, sim.sys().atoms.max_tag());
        match &self.pour {
            None => {
                let mut pour = Pour::new(self.params.clone(), self.defined_step, dt, g, &d)
                    .map_err(|m| {
                        setup_error(m, &self.params.region_id).in_command(&f.origin, "fix pour")
                    })?;
                pour.set_initial_max_id(maxtag);
                sim.line(pour.info_line());
                self.pour = Some(pour);
            }
            Some(pour) => pour
                .recheck(g)
                .map_err(|m| Diag::new(m).in_command(&f.origin, "fix pour"))?,
        }
        self.pour.as_mut().unwrap().setup_run(step);
        // molecule mode: the molecule IDs, and the rigid fix with the same template (LAMMPS
        // FixPour::init)
        if self.params.template.is_some() {
            self.molcol = crate::fix::property_atom::molecule_column(sim);
            if self.params.id_mode == crate::fix::pour::core::PourIdMode::Next
                && self.maxmol_next.is_none()
            {
                self.maxmol_next = Some(max_molecule(sim.sys(), self.molcol));
            }
        }
        if let Some(rid) = &self.params.rigid {
            let Some(r) = sim.fixes().get(rid) else {
                return Err(Diag::new(format!(
                    "fix pour rigid {rid}: no fix with this ID (LAMMPS: Fix pour rigid fix {rid} does not exist)"
                ))
                .word(rid.clone())
                .in_command(&f.origin, "fix pour"));
            };
            if r.state.molecule_template() != self.params.mol.as_deref() {
                return Err(Diag::new(format!(
                    "fix pour uses molecule template {} but fix {rid} ({}) uses {} (LAMMPS: Fix pour and fix rigid/small not using same molecule template ID)",
                    self.params.mol.as_deref().unwrap_or("none"),
                    r.style,
                    r.state.molecule_template().unwrap_or("none")
                ))
                .word(rid.clone())
                .in_command(&f.origin, "fix pour"));
            }
        }
        Ok(())
    }

    /// The insertion event due at this step (LAMMPS `FixPour::pre_exchange`), before the
    /// periodic wrap.
    fn pre_exchange(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<Option<usize>> {
        if self.next_step() != Some(c.step) {
            return Ok(None);
        }
        let d = sys.domain()?.clone();
        let xs: Vec<[f64; 3]> = sys.atoms.x.iter().map(|p| [p.x, p.y, p.z]).collect();
        let maxtag = sys.atoms.max_tag();
        let groupbit = self.groupbit;
        let pour = self.pour.as_mut().expect("pour set up at run setup");
        let ins = pour.insert(c.step, &xs, &sys.atoms.radius, &d);
        let base = pour.id_base(maxtag);
        let first_new = sys.atoms.len();
        // molecule mode: the k-th molecule of the event takes the IDs after the largest so far
        // (LAMMPS: maxmol + 1, or + the template's own IDs, then maxmol += their count)
        let maxmol = match self.maxmol_next {
            Some(m) => m,
            None => max_molecule(sys, self.molcol),
        };
        let template = self.params.template.clone();
        let mut firsts: Vec<Option<(usize, usize)>> = vec![None; ins.molecules.len()];
        for b in &ins.beads {
            let i = sys.atoms.len();
            sys.atoms.push(NewAtom {
                tag: base + b.seq as i64 + 1,
                type_: b.atom_type,
                x: V3::new(b.x[0], b.x[1], b.x[2]),
                v: V3::new(b.v[0], b.v[1], b.v[2]),
                omega: V3::new(b.omega[0], b.omega[1], b.omega[2]),
                radius: b.radius,
                rmass: b.rmass,
                image: b.image,
            });
            if let (Some((k, m)), Some(t)) = (b.mol_atom, &template) {
                firsts[k].get_or_insert((i, i)).1 = i + 1;
                if let Some(e) = self.molcol.and_then(|c| sys.atoms.column_mut(c)) {
                    let base_id = maxmol + k as i64 * t.nmolecules;
                    e.data[i] = match &t.molecule {
                        Some(ids) => (base_id + ids[m]) as f64,
                        None => (base_id + 1) as f64,
                    };
                }
            }
        }
        let n = sys.atoms.len();
        for i in first_new..n {
            sys.atoms.mask[i] |= groupbit;
        }
        if let Some(t) = &template {
            if let Some(m) = self.maxmol_next.as_mut() {
                *m += t.nmolecules * ins.molecules.len() as i64;
            }
            if let Some(rid) = &self.params.rigid {
                for (m, first) in ins.molecules.iter().zip(&firsts) {
                    // (a molecule none of whose atoms was created makes no body)
                    let Some(&(first, end)) = first.as_ref() else {
                        continue;
                    };
                    sys.new_molecules.push(crate::engine::system::NewMolecule {
                        fix: rid.clone(),
                        first,
                        end,
                        tagprev: base + m.first_seq as i64,
                        xgeom: m.xgeom,
                        vcm: m.v,
                        quat: m.quat,
                    });
                }
            }
        }
        sys.natoms += ins.beads.len() as u64;
        c.warnings.extend(ins.warning);
        Ok((n > first_new).then_some(first_new))
    }

    fn next_reneighbor(&self) -> Option<i64> {
        self.next_step()
    }
    fn max_insert_radius(&self) -> Option<f64> {
        Some(self.max_radius())
    }
    /// `f_ID`: the beads inserted so far.
    fn global_shape(&self) -> (bool, usize) {
        (true, 0)
    }
    fn global(&self, _idx: Option<usize>) -> f64 {
        self.pour.as_ref().map_or(0.0, |p| p.inserted() as f64)
    }
}
