//! `fix setforce`: set force components of every atom of the group (doc `fix_setforce.rst`,
//! LAMMPS `src/fix_setforce.cpp`).
//!
//! `fix ID group setforce fx fy fz [region R]`: each component a number, `NULL` (left alone)
//! or `v_name`, an equal-style variable (one value for all atoms) or an atom-style one (a value
//! per atom).
//!
//! What LAMMPS does, and sable with it (tests/new_fixes.rs: reference/lammps/setforce, the same
//! bits until the first bead-bead contact, then the contacts' round-off; atom-style variables
//! and regions against LAMMPS run live, the same bits):
//!
//! * A `post_force` fix, every step and at a run's setup (LAMMPS `FixSetForce::setup` calls
//!   `post_force`), in the order the fixes were defined: it sets what the pair forces and the
//!   post_force fixes defined before it (gravity) made, and the fixes defined after it add to
//!   the value it set (`fix viscous` after it gives `f = value - gamma v`).
//! * When it acts: a moving region takes its place now (`Region::prematch`); the variables are
//!   evaluated once per step, x, y, z (LAMMPS wraps them in `clearstep_compute` /
//!   `addstep_compute`); then for each atom of the group (and inside the region) in atom order,
//!   the vector takes the atom's force before the fix, all three components (NULL ones too),
//!   and the non-NULL components are set.
//! * Torques are not touched: beads held by `setforce 0 0 0` still turn under contact torques.
//!   Nor are the degrees of freedom of temperatures changed.
//! * Output: `f_ID[1..3]`, the group's total force before the fix set it, extensive (divided by
//!   the atom count under `thermo_modify norm yes`); no scalar, no energy.
//!
//! `minimize` and rRESPA (where LAMMPS zeroes the components at the inner levels) do not exist
//! in sable. The component and variable helpers are those of `fix addforce`.

use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::addforce::{var_style, Comp, RegionRef, Value, VarStyle};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "setforce",
        status: Status::Done,
        summary: "set force components of a group (numbers, NULL, equal- or atom-style variables), with the group's force before",
        usage: "fix ID group setforce fx fy fz [region R]",
        notes: "each of `fx fy fz` a number, `NULL` (left alone) or `v_name` (equal- or \
        atom-style variable, evaluated every step); `region R` (the atom must be inside; a \
        moving region takes its place when the fix acts). `post_force` in fix order, at a run's \
        setup too: the fixes defined after it add to the value it set. Torques are not touched. \
        `f_ID[1..3]`: the group's force before the fix (all three components), extensive: \
        reference/lammps/setforce, the same bits until the beads touch (`f_ID[1..3]` to the \
        end), then within 1e-12 (the contacts' round-off, not the fix's); atom-style \
        variables and static and moving regions the same bits as LAMMPS (tests/new_fixes.rs). \
        rRESPA and `minimize` do not \
        exist in sable",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(SetForce::parse(f.args, sim)?))
}

const XYZ: [&str; 3] = ["x", "y", "z"];

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SetForce {
    pub comp: [Comp; 3],
    pub region: Option<RegionRef>,
    /// the styles of the variables, found at each run's setup
    styles: [Option<VarStyle>; 3],
    /// the variables' values of this step (`prepare`)
    values: [Value; 3],
    /// LAMMPS `foriginal`: the group's force before the fix
    foriginal: [f64; 3],
}

impl SetForce {
    /// `fx fy fz [region R]` (the words after `setforce`).
    pub fn parse(a: &Args, sim: &dyn Pointers) -> Result<SetForce> {
        let comp = [
            Comp::parse(a, 0, 0, "setforce", true)?,
            Comp::parse(a, 1, 1, "setforce", true)?,
            Comp::parse(a, 2, 2, "setforce", true)?,
        ];
        let mut f = SetForce {
            comp,
            region: None,
            styles: [None; 3],
            values: Default::default(),
            foriginal: [0.0; 3],
        };
        let mut k = 3;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "region" => {
                    let id = a.word(k + 1, "a region ID after region")?;
                    sim.region(id)?;
                    f.region = Some(RegionRef {
                        id: id.to_string(),
                        now: None,
                    });
                }
                w @ ("every" | "energy") => {
                    return Err(Diag::new(format!(
                        "fix setforce has no '{w}' keyword (its only keyword is region; '{w}' is fix addforce's)"
                    ))
                    .word(w))
                }
                _ => return Err(a.unknown_keyword(k, &["region"])),
            }
            k += 2;
        }
        Ok(f)
    }

    fn variables(&self) -> impl Iterator<Item = &str> {
        self.comp.iter().filter_map(Comp::variable)
    }

    /// The styles of the variables (LAMMPS `FixSetForce::init`).
    fn resolve(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<[Option<VarStyle>; 3]> {
        let mut st = [None; 3];
        for d in 0..3 {
            if let Some(n) = self.comp[d].variable() {
                let what = format!("f{}", XYZ[d]);
                st[d] = Some(var_style(sim, n, &what, "setforce", false, &f.origin)?);
            }
        }
        if let Some(r) = &self.region {
            sim.region(&r.id)
                .map_err(|e| e.in_command(&f.origin, "fix setforce"))?;
        }
        Ok(st)
    }

    /// LAMMPS `FixSetForce::post_force`, once the variables are evaluated.
    pub fn set(&mut self, sys: &mut System, groupbit: u32) {
        self.foriginal = [0.0; 3];
        let a = &mut sys.atoms;
        let (comp, values) = (&self.comp, &self.values);
        // per component: None (NULL) or its value for atom i
        let value = |d: usize, i: usize| match &comp[d] {
            Comp::Null => None,
            Comp::Const(v) => Some(*v),
            Comp::Var(_) => Some(values[d].at(i)),
        };
        let fo = &mut self.foriginal;
        for i in 0..a.len() {
            if a.mask[i] & groupbit == 0 || RegionRef::excludes(&self.region, &a.x[i]) {
                continue;
            }
            fo[0] += a.f[i].x;
            fo[1] += a.f[i].y;
            fo[2] += a.f[i].z;
            for d in 0..3 {
                if let Some(v) = value(d, i) {
                    a.f[i][d] = v;
                }
            }
        }
    }
}

impl FixStyle for SetForce {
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

    /// LAMMPS `FixSetForce::init`: the variables exist and have a style the fix takes, the
    /// region exists.
    fn init(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<()> {
        self.resolve(sim, f).map(|_| ())
    }

    fn setup_run(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        self.styles = self.resolve(sim, f)?;
        Ok(())
    }

    /// The region now, then the variables (x, y, z), as LAMMPS's `post_force` evaluates them.
    fn prepare(&mut self, sim: &mut dyn Pointers, f: &FixInfo, hook: u32) -> Result<()> {
        if hook != mask::POST_FORCE {
            return Ok(());
        }
        let step = sim.sys().step;
        let ctx = |e: Diag| e.in_command(&f.origin, "fix setforce").at_step(step);
        if let Some(r) = &mut self.region {
            r.prematch(sim).map_err(ctx)?;
        }
        if self.variables().next().is_none() {
            return Ok(());
        }
        // LAMMPS clearstep_compute: the computes the formulas read are computed anew
        sim.next_read_epoch();
        for d in 0..3 {
            let name = self.comp[d].variable().map(str::to_string);
            self.values[d] = match (name, self.styles[d]) {
                (Some(n), Some(st)) => Value::eval(sim, &n, st).map_err(ctx)?,
                _ => Value::None,
            };
        }
        Ok(())
    }

    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.set(sys, c.groupbit);
        Ok(())
    }

    /// It replaces forces (the weight of its atoms among them): the energy watch cannot count
    /// the work done.
    fn energy_input(&self, id: &str) -> Option<String> {
        self.comp
            .iter()
            .any(|c| *c != Comp::Null)
            .then(|| format!("fix {id} setforce sets forces"))
    }
    /// `f_ID[1..3]`: the group's force before the fix.
    fn global_shape(&self) -> (bool, usize) {
        (false, 3)
    }
    fn global(&self, idx: Option<usize>) -> f64 {
        idx.and_then(|i| self.foriginal.get(i).copied())
            .unwrap_or(0.0)
    }
    fn extensive(&self, _sim: &dyn Pointers, _id: &str, _idx: Option<usize>) -> bool {
        true
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        let v: Vec<Reads> = self.variables().map(Reads::Variable).collect();
        (!v.is_empty()).then_some((ReadsWhen::EveryStep, v))
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        let c: Vec<String> = self.comp.iter().map(Comp::describe).collect();
        let mut s = format!(
            "fix {} setforce: sets the force of group {} to ({})",
            f.id,
            f.group,
            c.join(" ")
        );
        if let Some(r) = &self.region {
            s += &format!(" inside region {}", r.id);
        }
        s += "; torques left as they are, the fixes defined after it add to it";
        vec![s]
    }
}
