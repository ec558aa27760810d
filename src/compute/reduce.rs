//! `compute ID group reduce MODE input1 input2 ...` (doc `compute_reduce.rst`, LAMMPS
//! `ComputeReduce`): per-atom values reduced over the atoms of the group to one number each. One
//! input gives a global scalar, several (or a wildcard `c_ID[*]` over several columns) a global
//! vector, in input order.
//!
//! Inputs: `x y z vx vy vz fx fy fz`, `c_ID` / `c_ID[i]` / `c_ID[*]` of a per-atom compute,
//! `f_ID` / `f_ID[i]` / `f_ID[*]` of a per-atom fix (`fix ave/atom`), `v_name` of an atom-style
//! variable. Modes: `sum min max ave
//! sumsq avesq sumabs aveabs`; the averages divide by the group's atom count (nothing is divided
//! for an empty group, and min/max of no atom are LAMMPS's +-1e20).

use super::eval::PerAtomRef;
use crate::commands::args::Args;
use crate::error::{Diag, Result};
use crate::sim::Sim;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Sum,
    Min,
    Max,
    Ave,
    SumSq,
    AveSq,
    SumAbs,
    AveAbs,
}

pub const MODES: &[&str] = &[
    "sum", "min", "max", "ave", "sumsq", "avesq", "sumabs", "aveabs",
];

/// LAMMPS `ComputeReduce`'s starting values for min and max
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub struct Reduce {
    pub mode: Mode,
    pub inputs: Vec<PerAtomRef>,
    /// the words as written, for `c_ID[*]` expansion at run setup
    pub words: Vec<String>,
}

impl Reduce {
    pub fn parse(s: &Args) -> Result<Reduce> {
        let mode = match s.choice(0, "a reduce mode", MODES)? {
            "sum" => Mode::Sum,
            "min" => Mode::Min,
            "max" => Mode::Max,
            "ave" => Mode::Ave,
            "sumsq" => Mode::SumSq,
            "avesq" => Mode::AveSq,
            "sumabs" => Mode::SumAbs,
            _ => Mode::AveAbs,
        };
        let mut words = Vec::new();
        for k in 1..s.len() {
            let w = s.word(k, "an input")?;
            match w {
                "replace" | "inputs" => {
                    return Err(
                        Diag::new(format!("sable does not support compute reduce {w} yet")).word(w),
                    )
                }
                "x" | "y" | "z" | "vx" | "vy" | "vz" | "fx" | "fy" | "fz" => {}
                _ if w.starts_with("c_") || w.starts_with("f_") => {
                    super::eval::split_ref(&w[2..]).map_err(|d| d.word(w))?;
                }
                _ if w.starts_with("v_") => {}
                _ => {
                    let mut d = Diag::new(
                        "expected an input: x y z vx vy vz fx fy fz, c_ID, c_ID[i], f_ID or f_ID[i]",
                    )
                    .word(w);
                    if let Some(h) = crate::error::did_you_mean(
                        w,
                        ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"],
                    ) {
                        d = d.help(h);
                    }
                    return Err(d);
                }
            }
            words.push(w.to_string());
        }
        if words.is_empty() {
            return Err(Diag::new(
                "expected at least one input after the mode (x, vx, c_ID, f_ID ...)",
            ));
        }
        Ok(Reduce {
            mode,
            inputs: Vec::new(),
            words,
        })
    }

    /// Resolve the inputs against the computes and fixes that exist now (at definition, as
    /// LAMMPS's constructor expands wildcards and checks the IDs).
    pub fn resolve(&mut self, sim: &Sim) -> Result<()> {
        let mut inputs = Vec::new();
        for w in &self.words {
            inputs.extend(super::eval::parse_peratom_ref(sim, w)?);
        }
        self.inputs = inputs;
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.inputs.len()
    }
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }
}

/// `ComputeReduce::compute_vector` (or `compute_scalar` with one input).
pub fn evaluate(sim: &mut Sim, groupbit: u32, r: &Reduce) -> Result<Vec<f64>> {
    let mut out = Vec::with_capacity(r.inputs.len());
    for input in &r.inputs {
        let values = super::eval::peratom_values(sim, input)?;
        let atoms = &sim.atoms;
        let mut n = 0usize;
        let mut acc = match r.mode {
            Mode::Min => BIG,
            Mode::Max => -BIG,
            _ => 0.0,
        };
        for (i, &v) in values.iter().enumerate() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            n += 1;
            match r.mode {
                Mode::Sum | Mode::Ave => acc += v,
                Mode::SumSq | Mode::AveSq => acc += v * v,
                Mode::SumAbs | Mode::AveAbs => acc += v.abs(),
                Mode::Min => acc = acc.min(v),
                Mode::Max => acc = acc.max(v),
            }
        }
        if matches!(r.mode, Mode::Ave | Mode::AveSq | Mode::AveAbs) && n > 0 {
            acc /= n as f64;
        }
        out.push(acc);
    }
    Ok(out)
}
