//! `fix addforce`: add a force to every atom of the group (doc `fix_addforce.rst`, LAMMPS
//! `src/fix_addforce.cpp`).
//!
//! `fix ID group addforce fx fy fz [every N] [region R] [energy v_e]`: each component a number
//! or `v_name`, an equal-style variable (one value for all atoms) or an atom-style one (a value
//! per atom); there is no `NULL` (0 adds nothing).
//!
//! What LAMMPS does, and sable with it (tests/new_fixes.rs: reference/lammps/addforce, the same
//! bits until the first bead-bead contact, then the contacts' round-off; atom-style variables,
//! `energy`, regions and `every` against LAMMPS run live, the same bits):
//!
//! * A `post_force` fix, in the order the fixes were defined: it sees the pair forces and those
//!   of the post_force fixes defined before it; at a run's setup it acts too (LAMMPS
//!   `FixAddForce::setup` calls `post_force`).
//! * `every N`: on a step that is not a multiple of N (at setup too) it does nothing at all:
//!   no force, no variable evaluated, and its outputs keep the values of the last step it
//!   acted on.
//! * When it acts: a moving region takes its place now (`Region::prematch`); the variables are
//!   evaluated once per call, x, y, z then the energy (LAMMPS wraps them in
//!   `clearstep_compute` / `addstep_compute`); then for each atom of the group (and inside the
//!   region) in atom order, with u its unwrapped position: the scalar takes `-(fx ux + fy uy +
//!   fz uz)` in one subtraction when all three are numbers, `-fx ux`, `-fy uy`, `-fz uz` in
//!   three when any is a variable, or the atom's value of the `energy` variable; the vector takes
//!   the atom's force before the addition; then the force is added.
//! * Outputs: `f_ID` the scalar (the "potential energy" of the added force), `f_ID[1..3]` the
//!   group's total force before the addition, all extensive (divided by the atom count under
//!   `thermo_modify norm yes`).
//!
//! Not in sable: `fix_modify ID energy yes` (the fix's energy in thermo `pe`) and `virial yes`:
//! `fix_modify` is not a sable command yet, so thermo `pe` stays 0 (the scalar is `f_ID`);
//! `minimize` and rRESPA do not exist in sable.
//!
//! The helpers for components and their variables are shared with `fix setforce`.

use crate::domain::Region;
use crate::engine::system::System;
use crate::error::{Diag, Origin, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen, StepCtx};
use crate::input::args::Args;
use crate::pointers::{is_equal_style, is_per_atom_style, Pointers};
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "addforce",
        status: Status::Partial,
        summary: "add a force (numbers, equal- or atom-style variables) to a group, with its energy and the group's force before",
        usage: "fix ID group addforce fx fy fz [every N] [region R] [energy v_e]",
        notes: "each of `fx fy fz` a number or `v_name` (equal- or atom-style variable, evaluated \
        each time the fix acts); `every N` (on other steps nothing is added and `f_ID` keeps the \
        last values), `region R` (the atom must be inside when the fix acts; a moving region \
        takes its place then), `energy v_e` (atom-style: the per-atom energy summed into the \
        scalar; only with a variable force, as LAMMPS). `post_force` in fix order, at a run's \
        setup too. `f_ID`: the energy -F.x summed over the group (unwrapped positions; \
        LAMMPS's rounding, one sum for numbers, three subtractions with variables), \
        `f_ID[1..3]`: the group's force before the addition; extensive: \
        reference/lammps/addforce, the same bits until the beads touch, then within 1e-11 (the \
        contacts' round-off, not the fix's); atom-style variables, `energy`, static and moving \
        regions and `every` the same bits as LAMMPS (tests/new_fixes.rs). Not yet: `fix_modify ID energy \
        yes`/`virial yes` (`fix_modify` is not a sable command yet: thermo `pe` stays 0, read the \
        energy as `f_ID`)",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(AddForce::parse(f.args, sim)?))
}

const XYZ: [&str; 3] = ["x", "y", "z"];

/// One force component of `fix addforce` or `fix setforce`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Comp {
    /// `NULL` (setforce only): the component is left alone
    Null,
    Const(f64),
    /// `v_name`: the variable's name
    Var(String),
}

impl Comp {
    /// Component `d` at word `i`: a number, `v_name`, or `NULL` when `null` allows it.
    pub fn parse(a: &Args, i: usize, d: usize, style: &str, null: bool) -> Result<Comp> {
        let what = format!("f{} (the force's {} component)", XYZ[d], XYZ[d]);
        let w = a.word(i, &what)?;
        if let Some(name) = w.strip_prefix("v_") {
            if name.is_empty() {
                return Err(Diag::new(format!(
                    "expected {what} as v_name: the variable name is missing"
                ))
                .word(w));
            }
            return Ok(Comp::Var(name.to_string()));
        }
        if w == "NULL" {
            if null {
                return Ok(Comp::Null);
            }
            return Err(Diag::new(format!(
                "fix {style} takes no NULL: write 0 to add nothing along {}",
                XYZ[d]
            ))
            .word(w));
        }
        crate::input::args::parse_f64(w)
            .map(Comp::Const)
            .ok_or_else(|| {
                Diag::new(format!(
                    "expected {what}: a number{}, or v_name (an equal- or atom-style variable)",
                    if null { ", NULL" } else { "" }
                ))
                .word(w)
            })
    }

    pub fn variable(&self) -> Option<&str> {
        match self {
            Comp::Var(n) => Some(n),
            _ => None,
        }
    }

    /// As written: a number, `NULL` or `v_name`.
    pub(crate) fn describe(&self) -> String {
        match self {
            Comp::Null => "NULL".into(),
            Comp::Const(v) => format!("{v}"),
            Comp::Var(n) => format!("v_{n}"),
        }
    }
}

/// How a variable of a force component is evaluated (LAMMPS `equalstyle` / `atomstyle`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum VarStyle {
    /// one value for all atoms (`equal`, `internal`)
    Equal,
    /// one value per atom (`atom`, `atomfile`)
    Atom,
}

/// The style of variable `name` read by fix `style` as `what` (LAMMPS `init`: it must exist and
/// be equal- or atom-style; `atom_only` for addforce's `energy`).
pub(crate) fn var_style(
    sim: &dyn Pointers,
    name: &str,
    what: &str,
    style: &str,
    atom_only: bool,
    origin: &Origin,
) -> Result<VarStyle> {
    let word = format!("v_{name}");
    let cmd = format!("fix {style}");
    let kind = if atom_only {
        "an atom-style"
    } else {
        "an equal- or atom-style"
    };
    match sim.variable_style(name) {
        None => {
            let mut d = Diag::new(format!(
                "no variable with this name ({what} of fix {style}): define it as {kind} variable"
            ))
            .word(word);
            if let Some(h) = crate::error::did_you_mean(name, sim.variable_names()) {
                d = d.help(h);
            }
            Err(d.in_command(origin, &cmd))
        }
        Some(v) if is_per_atom_style(v) => Ok(VarStyle::Atom),
        Some(v) if is_equal_style(v) && !atom_only => Ok(VarStyle::Equal),
        Some(v) => Err(Diag::new(format!(
            "{what} of fix {style} must be {kind} variable, not {v}-style"
        ))
        .word(word)
        .in_command(origin, &cmd)),
    }
}

/// The value of a component for atom `i`: its number, or its variable's value now.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) enum Value {
    #[default]
    None,
    One(f64),
    PerAtom(Vec<f64>),
}

impl Value {
    pub fn at(&self, i: usize) -> f64 {
        match self {
            Value::None => 0.0,
            Value::One(v) => *v,
            Value::PerAtom(v) => v.get(i).copied().unwrap_or(0.0),
        }
    }

    /// Variable `name` of style `st` now (LAMMPS `compute_equal` / `compute_atom`).
    pub(crate) fn eval(sim: &mut dyn Pointers, name: &str, st: VarStyle) -> Result<Value> {
        Ok(match st {
            VarStyle::Equal => Value::One(sim.compute_equal(name)?),
            VarStyle::Atom => Value::PerAtom(sim.compute_atom(name)?),
        })
    }
}

/// `region R` of a force fix: the ID (checked at definition and at each run, as LAMMPS's
/// constructor and `init`) and the region as it is when the fix acts (`prematch`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RegionRef {
    pub id: String,
    pub now: Option<Region>,
}

impl RegionRef {
    /// The region now, its motion evaluated (LAMMPS `region->prematch()`).
    pub(crate) fn prematch(&mut self, sim: &mut dyn Pointers) -> Result<()> {
        sim.region(&self.id)?;
        sim.prematch_region(&self.id)?;
        self.now = Some(sim.region(&self.id)?.clone());
        Ok(())
    }

    /// Atom at `x` is outside (skipped). No region taken yet: every atom is outside.
    pub(crate) fn excludes(r: &Option<RegionRef>, x: &crate::atoms::V3) -> bool {
        match r {
            None => false,
            Some(r) => r.now.as_ref().is_none_or(|g| !g.contains(x)),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct AddForce {
    pub comp: [Comp; 3],
    pub nevery: i64,
    pub region: Option<RegionRef>,
    /// `energy v_e`: the variable's name
    pub energy: Option<String>,
    /// the styles of the variables (x, y, z, energy), found at each run's setup
    styles: [Option<VarStyle>; 4],
    /// the variables' values of this call (`prepare`)
    values: [Value; 4],
    /// LAMMPS `foriginal`: the energy, then the group's force before the addition
    foriginal: [f64; 4],
}

impl AddForce {
    /// `fx fy fz [every N] [region R] [energy v_e]` (the words after `addforce`).
    pub fn parse(a: &Args, sim: &dyn Pointers) -> Result<AddForce> {
        let comp = [
            Comp::parse(a, 0, 0, "addforce", false)?,
            Comp::parse(a, 1, 1, "addforce", false)?,
            Comp::parse(a, 2, 2, "addforce", false)?,
        ];
        let mut f = AddForce {
            comp,
            nevery: 1,
            region: None,
            energy: None,
            styles: [None; 4],
            values: Default::default(),
            foriginal: [0.0; 4],
        };
        let mut k = 3;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "every" => {
                    f.nevery = a.int_min(k + 1, 1, "N after every (steps between additions)")?;
                }
                "region" => {
                    let id = a.word(k + 1, "a region ID after region")?;
                    sim.region(id)?;
                    f.region = Some(RegionRef {
                        id: id.to_string(),
                        now: None,
                    });
                }
                "energy" => {
                    let w = a.word(k + 1, "v_name (an atom-style variable) after energy")?;
                    match w.strip_prefix("v_") {
                        Some(n) if !n.is_empty() => f.energy = Some(n.to_string()),
                        _ => {
                            return Err(Diag::new(
                                "expected v_name (an atom-style variable giving each atom's energy) after energy",
                            )
                            .word(w))
                        }
                    }
                }
                _ => return Err(a.unknown_keyword(k, &["every", "region", "energy"])),
            }
            k += 2;
        }
        Ok(f)
    }

    fn variables(&self) -> impl Iterator<Item = &str> {
        self.comp
            .iter()
            .filter_map(Comp::variable)
            .chain(self.energy.as_deref())
    }

    fn has_variable(&self) -> bool {
        self.comp.iter().any(|c| c.variable().is_some())
    }

    /// The styles of the variables (LAMMPS `FixAddForce::init`).
    fn resolve(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<[Option<VarStyle>; 4]> {
        let mut st = [None; 4];
        for d in 0..3 {
            if let Some(n) = self.comp[d].variable() {
                let what = format!("f{}", XYZ[d]);
                st[d] = Some(var_style(sim, n, &what, "addforce", false, &f.origin)?);
            }
        }
        if let Some(n) = &self.energy {
            if !self.has_variable() {
                return Err(Diag::new(
                    "energy v_name goes with a variable force only: with fx fy fz all numbers the fix computes the energy itself, -(fx x + fy y + fz z) (LAMMPS: Cannot use variable energy with constant force in fix addforce)",
                )
                .word(format!("v_{n}"))
                .in_command(&f.origin, "fix addforce"));
            }
            st[3] = Some(var_style(sim, n, "energy", "addforce", true, &f.origin)?);
        }
        if let Some(r) = &self.region {
            sim.region(&r.id)
                .map_err(|e| e.in_command(&f.origin, "fix addforce"))?;
        }
        Ok(st)
    }

    /// LAMMPS `FixAddForce::post_force`, once the variables are evaluated.
    pub fn add(&mut self, sys: &mut System, groupbit: u32) {
        self.foriginal = [0.0; 4];
        let Some(domain) = sys.domain.as_ref() else {
            return;
        };
        let a = &mut sys.atoms;
        let varflag = self.has_variable();
        let fo = &mut self.foriginal;
        if !varflag {
            let val = |c: &Comp| match c {
                Comp::Const(v) => *v,
                _ => 0.0,
            };
            let (fx, fy, fz) = (val(&self.comp[0]), val(&self.comp[1]), val(&self.comp[2]));
            for i in 0..a.len() {
                if a.mask[i] & groupbit == 0 || RegionRef::excludes(&self.region, &a.x[i]) {
                    continue;
                }
                let u = domain.unmap(&a.x[i], &a.image[i]);
                fo[0] -= fx * u.x + fy * u.y + fz * u.z;
                fo[1] += a.f[i].x;
                fo[2] += a.f[i].y;
                fo[3] += a.f[i].z;
                a.f[i].x += fx;
                a.f[i].y += fy;
                a.f[i].z += fz;
            }
            return;
        }
        let comp = &self.comp;
        let values = &self.values;
        let value = |d: usize, i: usize| match &comp[d] {
            Comp::Const(v) => *v,
            _ => values[d].at(i),
        };
        let with_energy = self.energy.is_some();
        for i in 0..a.len() {
            if a.mask[i] & groupbit == 0 || RegionRef::excludes(&self.region, &a.x[i]) {
                continue;
            }
            let u = domain.unmap(&a.x[i], &a.image[i]);
            let (fx, fy, fz) = (value(0, i), value(1, i), value(2, i));
            if with_energy {
                fo[0] += values[3].at(i);
            } else {
                fo[0] -= fx * u.x;
                fo[0] -= fy * u.y;
                fo[0] -= fz * u.z;
            }
            fo[1] += a.f[i].x;
            fo[2] += a.f[i].y;
            fo[3] += a.f[i].z;
            a.f[i].x += fx;
            a.f[i].y += fy;
            a.f[i].z += fz;
        }
    }

    fn acts(&self, step: i64) -> bool {
        step % self.nevery == 0
    }
}

impl FixStyle for AddForce {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        let prepare = if self.region.is_some() || self.variables().next().is_some() {
            mask::PREPARE
        } else {
            0
        };
        mask::POST_FORCE | prepare
    }

    /// LAMMPS `FixAddForce::init`: the variables exist and have a style the fix takes, the
    /// region exists.
    fn init(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<()> {
        self.resolve(sim, f).map(|_| ())
    }

    fn setup_run(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        self.styles = self.resolve(sim, f)?;
        Ok(())
    }

    /// On the steps it acts on: the region now, then the variables (x, y, z, energy), as
    /// LAMMPS's `post_force` evaluates them.
    fn prepare(&mut self, sim: &mut dyn Pointers, f: &FixInfo, hook: u32) -> Result<()> {
        let step = sim.sys().step;
        if hook != mask::POST_FORCE || !self.acts(step) {
            return Ok(());
        }
        let ctx = |e: Diag| e.in_command(&f.origin, "fix addforce").at_step(step);
        if let Some(r) = &mut self.region {
            r.prematch(sim).map_err(ctx)?;
        }
        if self.variables().next().is_none() {
            return Ok(());
        }
        // LAMMPS clearstep_compute: the computes the formulas read are computed anew
        sim.next_read_epoch();
        let names: [Option<String>; 4] = [
            self.comp[0].variable().map(str::to_string),
            self.comp[1].variable().map(str::to_string),
            self.comp[2].variable().map(str::to_string),
            self.energy.clone(),
        ];
        for (k, name) in names.iter().enumerate() {
            self.values[k] = match (name, self.styles[k]) {
                (Some(n), Some(st)) => Value::eval(sim, n, st).map_err(ctx)?,
                _ => Value::None,
            };
        }
        Ok(())
    }

    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        if self.acts(c.step) {
            self.add(sys, c.groupbit);
        }
        Ok(())
    }

    fn energy_input(&self, id: &str) -> Option<String> {
        Some(format!("fix {id} addforce adds an external force"))
    }
    /// `f_ID` (the energy) and `f_ID[1..3]` (the group's force before the addition).
    fn global_shape(&self) -> (bool, usize) {
        (true, 3)
    }
    fn global(&self, idx: Option<usize>) -> f64 {
        match idx {
            None => self.foriginal[0],
            Some(i) => self.foriginal.get(i + 1).copied().unwrap_or(0.0),
        }
    }
    fn extensive(&self, _sim: &dyn Pointers, _id: &str, _idx: Option<usize>) -> bool {
        true
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        let v: Vec<Reads> = self.variables().map(Reads::Variable).collect();
        (!v.is_empty()).then_some((ReadsWhen::EveryStep, v))
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        let mut s = format!(
            "fix {} addforce: adds ({} {} {}) to group {}",
            f.id,
            self.comp[0].describe(),
            self.comp[1].describe(),
            self.comp[2].describe(),
            f.group
        );
        if let Some(r) = &self.region {
            s += &format!(" inside region {}", r.id);
        }
        if self.nevery > 1 {
            s += &format!(" every {} steps", self.nevery);
        }
        s += &format!(
            "; its energy is f_{}, not in thermo pe (fix_modify energy is not in sable yet)",
            f.id
        );
        vec![s]
    }
}
