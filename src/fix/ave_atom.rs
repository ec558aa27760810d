//! `fix ID group ave/atom Nevery Nrepeat Nfreq value1 ...` (doc `fix_ave_atom.rst`, LAMMPS
//! `FixAveAtom`): per-atom time averages of `x y z vx vy vz fx fy fz`, `c_ID`, `c_ID[i]`, `f_ID`,
//! `f_ID[i]`, read by dumps and `compute reduce` as `f_ID` / `f_ID[i]`.
//!
//! The sums are built in the same per-atom array that readers see, as LAMMPS's: between the
//! window's first sample and its last, a reader would see partial sums, which is why LAMMPS (and
//! sable) let only readers on multiples of Nfreq read it. The array moves with the atoms
//! ([`crate::atoms::Atoms::extra`], `fix:<ID>`); atoms out of the group keep 0.

use super::every::Every;
use crate::compute::eval::PerAtomRef;
use crate::error::{Diag, Result};
use crate::fix::{mask, ColumnSpec, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "ave/atom",
        status: Status::Partial,
        summary: "per-atom time averages (x..fz, per-atom computes and fixes), read as f_ID by dumps and compute reduce",
        usage: "fix ID group ave/atom Nevery Nrepeat Nfreq x vx fx c_ID c_ID[i] f_ID ...",
        notes: "values `x y z vx vy vz fx fy fz c_ID c_ID[i] c_ID[*] f_ID v_name` (atom-style); \
        readers (dumps, reduce) on multiples of Nfreq only, as LAMMPS",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(AveAtom::parse(sim, f.args)?))
}

#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct AveAtom {
    pub every: Every,
    pub values: Vec<PerAtomRef>,
}

impl AveAtom {
    pub fn parse(sim: &dyn Pointers, a: &Args) -> Result<AveAtom> {
        let every = Every::parse(a, sim.sys().step)?;
        let mut values = Vec::new();
        for k in 3..a.len() {
            let w = a.word(k, "a per-atom value")?;
            match w {
                "x" | "y" | "z" | "vx" | "vy" | "vz" | "fx" | "fy" | "fz" => {}
                _ if w.starts_with("c_") || w.starts_with("f_") || w.starts_with("v_") => {}
                _ => {
                    return Err(Diag::new(
                        "expected a per-atom value: x y z vx vy vz fx fy fz, c_ID, c_ID[i], f_ID or f_ID[i]",
                    )
                    .word(w))
                }
            }
            values.extend(crate::compute::eval::parse_peratom_ref(sim, w)?);
        }
        if values.is_empty() {
            return Err(Diag::new(
                "expected values after Nevery Nrepeat Nfreq: x vx fx, c_ID or f_ID",
            ));
        }
        Ok(AveAtom { every, values })
    }

    /// 0 for a per-atom vector (one value), else the number of columns.
    pub(crate) fn ncols(&self) -> usize {
        if self.values.len() == 1 {
            0
        } else {
            self.values.len()
        }
    }

    /// `FixAveAtom::end_of_step` (also called at run setup).
    fn sample(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        let groupbit = f.groupbit;
        let Some(s) = self.every.due(sim.sys().step, "ave/atom")? else {
            return Ok(());
        };
        let nv = self.values.len();
        let mut cols = Vec::with_capacity(nv);
        for v in &self.values {
            cols.push(crate::compute::eval::peratom_values(sim, v)?);
        }
        let n = sim.sys().atoms.len();
        let mask = sim.sys().atoms.mask.clone();
        let e = f
            .column
            .and_then(|c| sim.sys_mut().atoms.column_mut(c))
            .expect("fix ave/atom registers its column at definition");
        if s.first {
            e.data.iter_mut().for_each(|x| *x = 0.0);
        }
        for i in 0..n {
            if mask[i] & groupbit == 0 {
                continue;
            }
            for (j, c) in cols.iter().enumerate() {
                e.data[i * nv + j] += c[i];
            }
        }
        if s.last {
            let r = self.every.nrepeat as f64;
            for i in 0..n {
                if mask[i] & groupbit != 0 {
                    for j in 0..nv {
                        e.data[i * nv + j] /= r;
                    }
                }
            }
        }
        Ok(())
    }
}

impl FixStyle for AveAtom {
    fn setmask(&self) -> u32 {
        mask::END_OF_STEP
    }
    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        self.every.init(sim.sys().step);
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        self.sample(sim, f)
    }
    /// Its averages, which start at zero (LAMMPS keeps none in restart files).
    fn column(&self) -> Option<ColumnSpec> {
        Some(ColumnSpec {
            width: self.values.len(),
            restart: false,
        })
    }
    fn peratom_columns(&self) -> Option<usize> {
        Some(self.ncols())
    }
    fn nfreq(&self) -> Option<i64> {
        Some(self.every.nfreq)
    }
    fn acts_on(&self, step: i64) -> bool {
        self.every.nvalid == step
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        Some((
            ReadsWhen::ItsSteps,
            self.values.iter().map(Reads::PerAtom).collect(),
        ))
    }
}
