//! `fix viscous`: a drag force -gamma v on every atom of the group (doc `fix_viscous.rst`,
//! LAMMPS `src/fix_viscous.cpp`).
//!
//! `fix ID group viscous gamma [scale type ratio] ...`: gamma for every type, and for each
//! `scale` the type's gamma becomes `gamma * ratio` (one product, rounded once, at definition).
//! A later `scale` of the same type replaces the earlier one: factors multiply gamma, not each
//! other.
//!
//! A `post_force` fix: in the order the fixes were defined, after the pair forces and the
//! post_force fixes defined before it, `f -= gamma[type] v` component by component (the product
//! rounded, then subtracted). During a step `v` is the half-step velocity (after the first
//! half-kick); at a run's setup (LAMMPS `FixViscous::setup` calls `post_force`) the full
//! velocity. No global or per-atom output, no energy, no virial. Checked against LAMMPS on
//! reference/lammps/viscous (and setforce, where it follows `fix setforce`), tests/new_fixes.rs:
//! the same bits until the first bead-bead contact, then within 1e-11 of each column's scale
//! (the contacts' round-off, the same without the fix).

use crate::engine::system::System;
use crate::error::Result;
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "viscous",
        status: Status::Done,
        summary: "viscous drag -gamma v, gamma per atom type",
        usage: "fix ID group viscous gamma [scale type ratio ...]",
        notes: "`scale type ratio` (repeatable; the type's gamma is `gamma * ratio`, a later \
        `scale` of the same type replaces the earlier one, as LAMMPS: factors are not \
        compounded). `f -= gamma v` in `post_force`, in fix order, with the half-step velocity \
        (the full velocity at a run's setup, where LAMMPS calls it too): reference/lammps/viscous, \
        the same bits until the beads touch, then within 1e-11 (the contacts' round-off, not the \
        fix's). No output values, no energy; rRESPA and `minimize` do not \
        exist in sable",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(Viscous::parse(f.args, sim.ntypes())?))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Viscous {
    /// the gamma of the command
    pub gamma_one: f64,
    /// gamma per type (index 0 unused), `gamma_one * ratio` for the scaled types
    pub gamma: Vec<f64>,
}

impl Viscous {
    /// `gamma [scale type ratio] ...` (the words after `viscous`), for `ntypes` atom types.
    pub fn parse(a: &Args, ntypes: usize) -> Result<Viscous> {
        let gamma_one = a.f64(0, "gamma (the damping coefficient, force/velocity units)")?;
        let mut gamma = vec![gamma_one; ntypes + 1];
        let mut k = 1;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "scale" => {
                    let t = a.int_range(k + 1, 1, ntypes as i64, "an atom type after scale")?;
                    let ratio = a.f64(k + 2, "the scale ratio of the type's gamma")?;
                    gamma[t as usize] = gamma_one * ratio;
                    k += 3;
                }
                _ => return Err(a.unknown_keyword(k, &["scale"])),
            }
        }
        Ok(Viscous { gamma_one, gamma })
    }

    /// f -= gamma v for the group's atoms (LAMMPS `FixViscous::post_force`).
    pub(crate) fn apply(&self, sys: &mut System, groupbit: u32) {
        let a = &mut sys.atoms;
        let (mask, type_, v) = (&a.mask, &a.type_, &a.v);
        let gamma = &self.gamma;
        let body = |i0: usize, f: &mut [crate::atoms::V3]| {
            for (di, f) in f.iter_mut().enumerate() {
                let i = i0 + di;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let drag = gamma
                    .get(type_[i] as usize)
                    .copied()
                    .unwrap_or(self.gamma_one);
                f.x -= drag * v[i].x;
                f.y -= drag * v[i].y;
                f.z -= drag * v[i].z;
            }
        };
        // atom by atom, independent: split across threads in chunks (as fix gravity)
        const MIN_CHUNK: usize = 2048;
        let f = &mut a.f;
        if crate::threads::split(f.len(), MIN_CHUNK) {
            let chunk = crate::threads::chunk_len(f.len(), MIN_CHUNK);
            use rayon::prelude::*;
            f.par_chunks_mut(chunk)
                .enumerate()
                .for_each(|(c, f)| body(c * chunk, f));
        } else {
            body(0, f);
        }
    }

    fn describe(&self) -> String {
        let per: Vec<String> = self.gamma[1..]
            .iter()
            .enumerate()
            .map(|(t, g)| format!("{} {g}", t + 1))
            .collect();
        if self.gamma[1..].iter().all(|&g| g == self.gamma_one) {
            format!("gamma {}", self.gamma_one)
        } else {
            format!("gamma by type {}", per.join(", "))
        }
    }
}

impl FixStyle for Viscous {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        mask::POST_FORCE
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.apply(sys, c.groupbit);
        Ok(())
    }
    /// A negative gamma pushes atoms along their velocity: energy comes in.
    fn energy_input(&self, id: &str) -> Option<String> {
        self.gamma[1..]
            .iter()
            .any(|&g| g < 0.0)
            .then(|| format!("fix {id} viscous has a negative gamma (it accelerates atoms)"))
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        vec![format!(
            "fix {} viscous: drag -gamma v on group {} ({}), from the half-step velocity, after the post_force fixes defined before it",
            f.id,
            f.group,
            self.describe()
        )]
    }
}
