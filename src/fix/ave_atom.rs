//! `fix ID group ave/atom Nevery Nrepeat Nfreq value1 ...` (doc `fix_ave_atom.rst`, LAMMPS
//! `FixAveAtom`): per-atom time averages of `x y z vx vy vz fx fy fz`, `c_ID`, `c_ID[i]`, `f_ID`,
//! `f_ID[i]`, read by dumps and `compute reduce` as `f_ID` / `f_ID[i]`.
//!
//! The sums are built in the same per-atom array that readers see, as LAMMPS's: between the
//! window's first sample and its last, a reader would see partial sums, which is why LAMMPS (and
//! sable) let only readers on multiples of Nfreq read it. The array moves with the atoms
//! ([`crate::atoms::Atoms::extra`], `fix:<ID>`); atoms out of the group keep 0.

use super::every::Every;
use crate::commands::args::Args;
use crate::compute::eval::PerAtomRef;
use crate::error::{Diag, Result};
use crate::sim::Sim;

#[derive(Clone, Debug, PartialEq, Default)]
pub struct AveAtom {
    pub every: Every,
    pub values: Vec<PerAtomRef>,
}

impl AveAtom {
    pub fn parse(sim: &Sim, a: &Args) -> Result<AveAtom> {
        let every = Every::parse(a, sim.sys.step)?;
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
    pub fn ncols(&self) -> usize {
        if self.values.len() == 1 {
            0
        } else {
            self.values.len()
        }
    }

    /// `FixAveAtom::end_of_step` (also called at run setup).
    pub fn end_of_step(&mut self, sim: &mut Sim, id: &str, groupbit: u32) -> Result<()> {
        let Some(s) = self.every.due(sim.sys.step, "ave/atom")? else {
            return Ok(());
        };
        let nv = self.values.len();
        let mut cols = Vec::with_capacity(nv);
        for v in &self.values {
            cols.push(crate::compute::eval::peratom_values(sim, v)?);
        }
        let key = format!("fix:{id}");
        let n = sim.sys.atoms.len();
        let mask = sim.sys.atoms.mask.clone();
        let e = sim.sys.atoms.extra_mut(&key, nv);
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
