//! `compute ID group reduce MODE input1 input2 ...` (doc `compute_reduce.rst`, LAMMPS
//! `ComputeReduce`): per-atom values reduced over the atoms of the group to one number each. One
//! input gives a global scalar, several (or a wildcard `c_ID[*]` over several columns) a global
//! vector, in input order.
//!
//! Inputs: `x y z vx vy vz fx fy fz`, `c_ID` / `c_ID[i]` / `c_ID[*]` of a per-atom compute,
//! `f_ID` / `f_ID[i]` / `f_ID[*]` of a per-atom fix (`fix ave/atom`), `v_name` of an atom-style
//! variable. Modes: `sum min max ave
//! sumsq avesq sumabs aveabs maxabs`; the averages divide by the group's atom count (nothing is
//! divided for an empty group, and min/max of no atom are LAMMPS's +-1e20). `maxabs` is the
//! largest |value|. `minabs` is refused: LAMMPS 22 Jul 2025 gives 1e20 for it whatever the values
//! (checked: vx = -5, 2, 3 gives 1e+20), so no deck can rely on it.
//!
//! `replace vec1 vec2` (min and max modes): input vec1 reports its own value at the atom where
//! input vec2 has its min or max (the first such atom in atom order). `inputs peratom` is the
//! default; `inputs local` reduces the rows of local computes instead (`c_ID`, `c_ID[i]`,
//! `c_ID[*]` of pair/local or property/local: the largest contact force, the mean overlap ...),
//! every row counted whatever the group, as LAMMPS does.

use super::eval::PerAtomRef;
use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::{Diag, Result};
use crate::fix::Reads;
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "reduce",
        status: Status::Partial,
        summary: "sum, min, max, ave, sumsq, avesq, sumabs, aveabs or maxabs over the group of x..fz, per-atom computes, fixes and atom-style variables; a scalar for one input, else a vector",
        usage: "compute ID group reduce mode input1 input2 ... [replace vec1 vec2] [inputs peratom|local]",
        notes: "modes `sum min max ave sumsq avesq sumabs aveabs maxabs`; inputs `x y z vx vy vz \
        fx fy fz`, `c_ID`, `c_ID[i]`, `c_ID[*]`, `f_ID`, `f_ID[i]` of per-atom computes and \
        fixes, `v_name` of atom-style variables; `replace vec1 vec2` (min/max: vec1's value at \
        vec2's extreme atom); `inputs peratom`, and `inputs local` over the rows of pair/local \
        and property/local (`c_ID`, `c_ID[i]`, `c_ID[*]`; every row, whatever the group: the \
        closest pair, the mean pair distance in reference/lammps/analysis); the sums are \
        extensive (thermo `norm yes` divides them). `minabs` refused: LAMMPS 22 Jul 2025 gives \
        1e20 for it whatever the values. With several inputs LAMMPS 22 Jul 2025 also gets \
        `sumabs` wrong (values near 1e-319) and `aveabs` (the sum, not divided by the count), \
        where sable gives the sums and averages of one input each (measured: \
        reference/lammps/readers/SOURCE.md)",
    },
    create,
};

/// Parse, then resolve the inputs against the computes and fixes that exist now (as LAMMPS's
/// constructor expands wildcards and checks the IDs).
fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let mut r = Reduce::parse(c.args)?;
    r.resolve(sim)?;
    Ok(Box::new(r))
}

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
    MaxAbs,
}

pub const MODES: &[&str] = &[
    "sum", "min", "max", "ave", "sumsq", "avesq", "sumabs", "aveabs", "minabs", "maxabs",
];

/// LAMMPS `ComputeReduce`'s starting values for min and max
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub struct Reduce {
    pub mode: Mode,
    pub inputs: Vec<PerAtomRef>,
    /// the words as written, for `c_ID[*]` expansion at run setup
    pub words: Vec<String>,
    /// `replace vec1 vec2` pairs, 0-based input indices into the expanded inputs
    pub replace: Vec<(usize, usize)>,
    /// `inputs local`: the inputs are columns of local computes (ID, column; None = a vector)
    pub local: bool,
    pub local_inputs: Vec<(String, Option<usize>)>,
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
            "aveabs" => Mode::AveAbs,
            "maxabs" => Mode::MaxAbs,
            _ => {
                return Err(Diag::new(
                    "compute reduce minabs gives 1e20 whatever the values in LAMMPS 22 Jul 2025, so sable refuses it: reduce an atom-style variable abs(...) with min instead",
                )
                .word("minabs"))
            }
        };
        let mut words = Vec::new();
        let mut replace_words = Vec::new();
        let mut local = false;
        let mut k = 1;
        while k < s.len() {
            let w = s.word(k, "an input")?;
            match w {
                "replace" => {
                    if !matches!(mode, Mode::Min | Mode::Max) {
                        return Err(Diag::new(
                            "replace needs the min or max mode (LAMMPS: Compute reduce replace requires min or max mode)",
                        )
                        .word(w));
                    }
                    let a = s.int_min(
                        k + 1,
                        1,
                        "vec1, the input whose value is replaced (1, 2, ...)",
                    )?;
                    let b =
                        s.int_min(k + 2, 1, "vec2, the input whose min or max picks the atom")?;
                    replace_words.push((a as usize, b as usize, k + 1));
                    k += 3;
                    continue;
                }
                "inputs" => {
                    local = s.choice(k + 1, "inputs", &["peratom", "local"])? == "local";
                    k += 2;
                    continue;
                }
                _ if !replace_words.is_empty() => {
                    return Err(Diag::new(
                        "expected a keyword (replace, inputs) after replace: the inputs come first",
                    )
                    .word(w))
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
            k += 1;
        }
        let mut replace = Vec::new();
        for (a, b, at) in replace_words {
            // checked against the inputs as written; wildcards expand later, as in LAMMPS the
            // indices count the expanded inputs (checked again when they are resolved)
            if a == b {
                return Err(Diag::new(
                    "replace needs two different inputs (LAMMPS: Illegal compute reduce replace)",
                )
                .word(s.w[at].text.clone()));
            }
            replace.push((a - 1, b - 1));
        }
        for (i, (a, b)) in replace.iter().enumerate() {
            if replace.iter().skip(i + 1).any(|(c, _)| c == a)
                || replace.iter().any(|(c, _)| c == b)
            {
                return Err(Diag::new(
                    "an input is replaced twice, or the input that picks the atom is itself replaced (LAMMPS: Invalid replace values in compute reduce)",
                )
                .word(format!("replace {} {}", a + 1, b + 1)));
            }
        }
        if words.is_empty() {
            return Err(Diag::new(
                "expected at least one input after the mode (x, vx, c_ID, f_ID ...)",
            ));
        }
        if local {
            if let Some(w) = words.iter().find(|w| !w.starts_with("c_")) {
                return Err(Diag::new(
                    "with inputs local every input is c_ID or c_ID[i] of a local compute (pair/local, property/local) (LAMMPS: Compute reduce inputs must be all local)",
                )
                .word(w.clone()));
            }
        }
        Ok(Reduce {
            mode,
            inputs: Vec::new(),
            words,
            replace,
            local,
            local_inputs: Vec::new(),
        })
    }

    /// Resolve the inputs against the computes and fixes that exist now (at definition, as
    /// LAMMPS's constructor expands wildcards and checks the IDs).
    pub fn resolve(&mut self, sim: &dyn Pointers) -> Result<()> {
        if self.local {
            let mut li = Vec::new();
            for w in &self.words {
                let (id, idx) = super::eval::split_ref(&w[2..]).map_err(|d| d.word(w.clone()))?;
                let c = sim
                    .computes()
                    .get(id)
                    .ok_or_else(|| Diag::new("no compute with this ID").word(w.clone()))?;
                let Some(ncols) = c.shape().local else {
                    return Err(Diag::new(format!(
                        "compute {id} ({}) computes no local values (LAMMPS: Compute reduce compute does not calculate local values)",
                        c.style
                    ))
                    .word(w.clone()));
                };
                match idx {
                    None if ncols == 0 => li.push((id.to_string(), None)),
                    None => {
                        return Err(Diag::new(format!(
                            "compute {id} gives {ncols} local columns: write {w}[i] or {w}[*]"
                        ))
                        .word(w.clone()))
                    }
                    Some(None) => {
                        for j in 0..ncols.max(1) {
                            li.push((id.to_string(), (ncols > 0).then_some(j)));
                        }
                    }
                    Some(Some(j)) if ncols > 0 && j < ncols => li.push((id.to_string(), Some(j))),
                    Some(Some(j)) => {
                        return Err(Diag::new(format!(
                            "compute {id} gives {} local column(s): index {} is beyond them",
                            ncols.max(1),
                            j + 1
                        ))
                        .word(w.clone()))
                    }
                }
            }
            if let Some((a, b)) = self
                .replace
                .iter()
                .find(|(a, b)| *a >= li.len() || *b >= li.len())
            {
                return Err(Diag::new(format!(
                    "replace {} {}: the compute has {} inputs",
                    a + 1,
                    b + 1,
                    li.len()
                ))
                .word("replace"));
            }
            self.local_inputs = li;
            return Ok(());
        }
        let mut inputs = Vec::new();
        for w in &self.words {
            inputs.extend(super::eval::parse_peratom_ref(sim, w)?);
        }
        if let Some((a, b)) = self
            .replace
            .iter()
            .find(|(a, b)| *a >= inputs.len() || *b >= inputs.len())
        {
            return Err(Diag::new(format!(
                "replace {} {}: the compute has {} inputs",
                a + 1,
                b + 1,
                inputs.len()
            ))
            .word("replace"));
        }
        self.inputs = inputs;
        Ok(())
    }

    pub fn len(&self) -> usize {
        if self.local {
            self.local_inputs.len()
        } else {
            self.inputs.len()
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// `ComputeReduce::compute_vector` (or `compute_scalar` with one input).
pub fn evaluate(sim: &mut dyn Pointers, groupbit: u32, r: &Reduce) -> Result<Vec<f64>> {
    let mut out = Vec::with_capacity(r.len());
    // the atom (or row) of each input's min or max (for replace)
    let mut at: Vec<Option<usize>> = Vec::with_capacity(r.len());
    let mut all_values: Vec<Vec<f64>> = Vec::new();
    // local computes evaluated once each, however many of their columns are read
    let mut tables: std::collections::HashMap<String, super::eval::PerAtom> = Default::default();
    for m in 0..r.len() {
        let (values, every_row) = if r.local {
            let (id, col) = &r.local_inputs[m];
            if !tables.contains_key(id) {
                let t = super::eval::local(sim, id)?;
                tables.insert(id.clone(), t);
            }
            let t = &tables[id];
            let rows = t.data.len() / t.width();
            (
                (0..rows).map(|i| t.get(i, *col)).collect::<Vec<f64>>(),
                true,
            )
        } else {
            (super::eval::peratom_values(sim, &r.inputs[m])?, false)
        };
        let atoms = &sim.sys().atoms;
        let mut n = 0usize;
        let mut index = None;
        let mut acc = match r.mode {
            Mode::Min => BIG,
            Mode::Max => -BIG,
            _ => 0.0,
        };
        for (i, &v) in values.iter().enumerate() {
            if !every_row && atoms.mask[i] & groupbit == 0 {
                continue;
            }
            n += 1;
            match r.mode {
                Mode::Sum | Mode::Ave => acc += v,
                Mode::SumSq | Mode::AveSq => acc += v * v,
                Mode::SumAbs | Mode::AveAbs => acc += v.abs(),
                Mode::MaxAbs => acc = acc.max(v.abs()),
                Mode::Min => {
                    if v < acc {
                        acc = v;
                        index = Some(i);
                    }
                }
                Mode::Max => {
                    if v > acc {
                        acc = v;
                        index = Some(i);
                    }
                }
            }
        }
        if matches!(r.mode, Mode::Ave | Mode::AveSq | Mode::AveAbs) && n > 0 {
            acc /= n as f64;
        }
        out.push(acc);
        at.push(index);
        if !r.replace.is_empty() {
            all_values.push(values);
        }
    }
    for &(a, b) in &r.replace {
        if let Some(i) = at[b] {
            out[a] = all_values[a][i];
        }
    }
    Ok(out)
}

impl ComputeStyle for Reduce {
    fn shape(&self) -> Shape {
        Shape {
            vector: if self.len() == 1 { 0 } else { self.len() },
            ..Shape::scalar(self.len() == 1)
        }
    }
    /// The sums are extensive (LAMMPS `extscalar`/`extvector` 1 for sum modes).
    fn extensive(&self, _idx: Option<usize>) -> bool {
        matches!(self.mode, Mode::Sum | Mode::SumSq | Mode::SumAbs)
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        Ok(evaluate(sim, c.groupbit, self)?[0])
    }
    fn compute_vector(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        evaluate(sim, c.groupbit, self)
    }
    fn reads(&self) -> Vec<Reads<'_>> {
        let mut v: Vec<Reads> = self.inputs.iter().map(Reads::PerAtom).collect();
        v.extend(self.local_inputs.iter().map(|(id, _)| Reads::Compute(id)));
        v
    }
}
