//! `fix ID group ave/time Nevery Nrepeat Nfreq value1 ... [mode scalar|vector] [ave one|running|
//! window M] [start S] [file F] [format F] [title1 T] [title2 T] [title3 T]` (doc
//! `fix_ave_time.rst`, LAMMPS `FixAveTime`): time averages of global values (`c_ID`, `c_ID[i]`,
//! `f_ID`, `f_ID[i]`, `v_name`), written to a file and read back as `f_ID` / `f_ID[i]`.
//!
//! File (LAMMPS 2025's text): `# Time-averaged data for fix ID`, then `# TimeStep v1 v2 ...`
//! (mode scalar) or `# TimeStep Number-of-rows` and `# Row v1 ...` (mode vector); each output is
//! the step followed by `format` (default " %g") for each value, or in mode vector a line
//! `step nrows` and one line per row, its 1-based index then the values.

use super::every::{Across, Every, Output};
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen};
use crate::input::args::Args;
use crate::pointers::{is_equal_style, Pointers};
use crate::printf::c_format;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "ave/time",
        status: Status::Partial,
        summary: "time averages of global values (computes, fixes, equal-style variables) to a file and to f_ID; mode scalar or vector, ave one/running/window",
        usage: "fix ID group ave/time Nevery Nrepeat Nfreq c_ID c_ID[i] f_ID v_name ... [mode scalar|vector] [ave one|running|window M] [start S] [file F] [format F] [title1 T]",
        notes: "LAMMPS's Nevery/Nrepeat/Nfreq schedule and file text; `mode scalar` (wildcards \
        expanded) and `mode vector` on global vectors; `ave one|running|window M`, `start`, \
        `file`, `append`, `overwrite` (with ave running), `off M`, `format`, `title1..3` (the \
        header written at the first output, as LAMMPS; reference/lammps/ave_outputs, identical); \
        read as `f_ID`, `f_ID[i]` (0 before the first average); global arrays not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(AveTime::parse(sim, f.args, f.id)?))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Input {
    /// a compute's global scalar (None) or vector element (0-based); in mode vector, None is
    /// the whole global vector
    Compute(String, Option<usize>),
    Fix(String, Option<usize>),
    /// an equal-style variable
    Var(String),
    /// element i (1-based) of a vector-style variable
    VarElement(String, usize),
    /// a whole vector-style variable (mode vector)
    VarVector(String),
}

#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct AveTime {
    pub every: Every,
    /// `ave`, `file`, `format`, `title1..3`
    pub out: Output,
    pub vector_mode: bool,
    pub inputs: Vec<Input>,
    /// the value words after wildcard expansion, for the file header
    pub names: Vec<String>,
    /// sums of the current window (mode vector: row-major, nrows x inputs)
    pub sum: Vec<f64>,
    pub nrows: usize,
    pub across: Across,
    /// the last written averages (what f_ID reads; None before the first output)
    pub last: Option<Vec<f64>>,
    /// `off M`: the inputs (0-based, after wildcard expansion) given as they are, not averaged
    pub off: Vec<usize>,
    /// the file header, written at the first output as LAMMPS writes it (None once written)
    pub header: Option<String>,
}

pub(crate) const KEYWORDS: &[&str] = &[
    "mode",
    "ave",
    "start",
    "file",
    "format",
    "title1",
    "title2",
    "title3",
    "off",
    "overwrite",
    "append",
];

impl AveTime {
    pub fn parse(sim: &mut dyn Pointers, a: &Args, id: &str) -> Result<AveTime> {
        let mut every = Every::parse(a, sim.sys().step)?;
        let mut words = Vec::new();
        let mut k = 3;
        while let Some(w) = a.get(k) {
            if w.starts_with("c_") || w.starts_with("f_") || w.starts_with("v_") {
                words.push(w.to_string());
                k += 1;
            } else {
                break;
            }
        }
        if words.is_empty() {
            return Err(Diag::new(
                "expected values after Nevery Nrepeat Nfreq: c_ID, c_ID[i], f_ID, f_ID[i] or v_name (LAMMPS: No values from computes, fixes, or variables used in fix ave/time command)",
            ));
        }
        let mut t = AveTime {
            ..Default::default()
        };
        let mut off_words = Vec::new();
        while k < a.len() {
            if let Some(n) = t.out.keyword(a, k)? {
                k += n;
                continue;
            }
            match a.word(k, "a keyword")? {
                "mode" => {
                    t.vector_mode = a.choice(k + 1, "mode", &["scalar", "vector"])? == "vector";
                    k += 2;
                }
                "start" => {
                    every.start = a.int_min(k + 1, 0, "the start step")?;
                    every.nvalid = every.nextvalid(sim.sys().step);
                    k += 2;
                }
                "off" => {
                    let m =
                        a.int_min(k + 1, 1, "the number of a value not to average (1, 2, ...)")?;
                    off_words.push((m as usize, k + 1));
                    k += 2;
                }
                _ => return Err(a.unknown_keyword(k, KEYWORDS)),
            }
        }
        t.every = every;
        // inputs, with c_ID[*] expanded as LAMMPS does (in mode scalar: the vector's elements)
        for w in &words {
            let (prefix, body) = w.split_at(2);
            if prefix == "v_" {
                let (name, idx) = crate::compute::eval::split_ref(body).map_err(|d| d.word(w))?;
                let input = match (sim.variable_style(name), idx, t.vector_mode) {
                    (Some(v), None, false) if is_equal_style(v) => Input::Var(name.to_string()),
                    (Some("vector"), Some(Some(i)), false) => {
                        Input::VarElement(name.to_string(), i + 1)
                    }
                    (Some("vector"), None, true) => Input::VarVector(name.to_string()),
                    (Some("vector"), _, false) => {
                        return Err(Diag::new(format!(
                            "v_{name} is vector-style: write v_{name}[i] for one element, or use mode vector"
                        ))
                        .word(w))
                    }
                    (Some(v), _, _) => {
                        return Err(Diag::new(format!(
                            "fix ave/time reads equal-style variables (and vector-style ones: v_name[i], or mode vector), and this one is {v}-style"
                        ))
                        .word(w))
                    }
                    (None, _, _) => return Err(Diag::new("no variable with this name").word(w)),
                };
                t.inputs.push(input);
                t.names.push(w.clone());
                continue;
            }
            let (id, idx) = crate::compute::eval::split_ref(body).map_err(|d| d.word(w))?;
            let (scalar, vector) = global_shape(sim, prefix == "c_", id).map_err(|d| d.word(w))?;
            let mut push = |i: Option<usize>, name: String| {
                t.inputs.push(if prefix == "c_" {
                    Input::Compute(id.to_string(), i)
                } else {
                    Input::Fix(id.to_string(), i)
                });
                t.names.push(name);
            };
            match (t.vector_mode, idx) {
                (false, None) if scalar => push(None, w.clone()),
                (false, None) => {
                    return Err(Diag::new(format!(
                        "{id} gives no global scalar{}",
                        if vector > 0 { format!(": write {w}[1] .. {w}[{vector}], or mode vector") } else { String::new() }
                    ))
                    .word(w))
                }
                (false, Some(None)) => {
                    for i in 0..vector {
                        push(Some(i), format!("{prefix}{id}[{}]", i + 1));
                    }
                }
                (false, Some(Some(i))) if i < vector => push(Some(i), w.clone()),
                (false, Some(Some(i))) => {
                    return Err(Diag::new(format!(
                        "{id} has a global vector of {vector}: index {} is beyond it",
                        i + 1
                    ))
                    .word(w))
                }
                (true, None) if vector > 0 => {
                    if t.nrows != 0 && t.nrows != vector {
                        return Err(Diag::new(format!(
                            "in mode vector every value must have the same length ({} and {vector})",
                            t.nrows
                        ))
                        .word(w));
                    }
                    t.nrows = vector;
                    push(None, w.clone());
                }
                (true, _) => {
                    return Err(Diag::new(
                        "in mode vector sable reads whole global vectors (c_ID, f_ID); global arrays are not supported yet",
                    )
                    .word(w))
                }
            }
        }
        if t.vector_mode
            && t.inputs
                .iter()
                .any(|i| matches!(i, Input::Var(_) | Input::VarElement(..)))
        {
            return Err(Diag::new(
                "in mode vector the values are global vectors, not equal-style variables",
            ));
        }
        t.out.check("ave/time")?;
        for (m, at) in off_words {
            if m > t.inputs.len() {
                return Err(Diag::new(format!(
                    "off {m}: fix ave/time has {} values (LAMMPS: Invalid fix ave/time off column)",
                    t.inputs.len()
                ))
                .word(a.w[at].text.clone()));
            }
            t.off.push(m - 1);
        }
        if t.out.file.is_some() {
            let mut head = String::new();
            let title = |i: usize, dflt: String| t.out.title(i, dflt);
            head += &title(0, format!("# Time-averaged data for fix {id}"));
            head.push('\n');
            if t.vector_mode {
                head += &title(1, "# TimeStep Number-of-rows".into());
                head.push('\n');
                head += &title(2, format!("# Row {}", t.names.join(" ")));
            } else {
                head += &title(1, format!("# TimeStep {}", t.names.join(" ")));
            }
            head.push('\n');
            // the file is started now, its header written with the first output (LAMMPS)
            t.out.open(sim, "", "fix ave/time")?;
            t.header = Some(head);
        }
        Ok(t)
    }

    /// The value of input `k` now (row `row` in mode vector).
    fn value(sim: &mut dyn Pointers, input: &Input, row: Option<usize>) -> Result<f64> {
        match input {
            Input::Compute(id, i) => crate::compute::eval::global(sim, id, row.or(*i)),
            Input::Fix(id, i) => super::global(sim, id, row.or(*i)),
            Input::Var(name) => sim.compute_equal(name),
            Input::VarElement(name, i) => sim.evaluate_text(&format!("v_{name}[{i}]")),
            Input::VarVector(name) => {
                let v = sim.compute_vector(name)?;
                let r = row.unwrap_or(0);
                v.get(r).copied().ok_or_else(|| {
                    Diag::new(format!(
                        "v_{name} has {} elements where the other values of mode vector have more",
                        v.len()
                    ))
                    .word(format!("v_{name}"))
                })
            }
        }
    }

    /// `FixAveTime::end_of_step` (also called at run setup).
    pub(crate) fn end_of_step(&mut self, sim: &mut dyn Pointers) -> Result<()> {
        let Some(s) = self.every.due(sim.sys().step, "ave/time")? else {
            return Ok(());
        };
        // a vector-style variable's length is known when it is first evaluated
        if self.vector_mode && self.nrows == 0 {
            if let Some(Input::VarVector(name)) = self
                .inputs
                .iter()
                .find(|i| matches!(i, Input::VarVector(_)))
                .cloned()
            {
                self.nrows = sim.compute_vector(&name)?.len();
            }
        }
        let width = if self.vector_mode {
            self.nrows * self.inputs.len()
        } else {
            self.inputs.len()
        };
        if s.first || self.sum.len() != width {
            self.sum = vec![0.0; width];
        }
        let n = self.inputs.len();
        for k in 0..n {
            // an `off` value is the last sample, not a sum
            let off = self.off.contains(&k);
            if self.vector_mode {
                for r in 0..self.nrows {
                    let v = Self::value(sim, &self.inputs[k], Some(r))?;
                    let s = &mut self.sum[r * n + k];
                    *s = if off { v } else { *s + v };
                }
            } else {
                let v = Self::value(sim, &self.inputs[k], None)?;
                let s = &mut self.sum[k];
                *s = if off { v } else { *s + v };
            }
        }
        if !s.last {
            return Ok(());
        }
        let is_off = |j: usize| self.off.contains(&(j % n));
        let one: Vec<f64> = self
            .sum
            .iter()
            .enumerate()
            .map(|(j, v)| {
                if is_off(j) {
                    *v
                } else {
                    v / self.every.nrepeat as f64
                }
            })
            .collect();
        let (mut out, _) = self.across.add(self.out.ave, one.clone());
        for (j, o) in out.iter_mut().enumerate() {
            if is_off(j) {
                *o = one[j];
            }
        }
        if let Some(head) = self.header.take() {
            self.out.write(&head)?;
            // overwrite rewrites what follows the header
            self.out.filepos = self
                .out
                .file
                .as_ref()
                .and_then(|f| std::fs::metadata(f).ok())
                .map(|m| m.len());
        }
        if self.out.file.is_some() {
            let mut text = String::new();
            if self.vector_mode {
                text += &format!("{} {}\n", sim.sys().step, self.nrows);
                for r in 0..self.nrows {
                    text += &(r + 1).to_string();
                    for k in 0..n {
                        text += &self.fmt(out[r * n + k])?;
                    }
                    text.push('\n');
                }
            } else {
                text += &sim.sys().step.to_string();
                for v in &out {
                    text += &self.fmt(*v)?;
                }
                text.push('\n');
            }
            self.out.write(&text)?;
        }
        self.last = Some(out);
        Ok(())
    }

    fn fmt(&self, v: f64) -> Result<String> {
        c_format(&self.out.format, v)
            .map_err(|e| Diag::new(e.message).word(self.out.format.clone()))
    }

    /// `f_ID` (None) or `f_ID[i]`: the last average, 0 before the first (as LAMMPS).
    pub fn global(&self, idx: Option<usize>) -> f64 {
        let k = idx.unwrap_or(0);
        match &self.last {
            None => 0.0,
            Some(v) if self.vector_mode => v.get(k * self.inputs.len()).copied().unwrap_or(0.0),
            Some(v) => v.get(k).copied().unwrap_or(0.0),
        }
    }

    /// (scalar?, vector length) of what `f_ID` gives.
    pub fn shape(&self) -> (bool, usize) {
        if self.vector_mode {
            (false, self.nrows)
        } else if self.inputs.len() == 1 {
            (true, 0)
        } else {
            (false, self.inputs.len())
        }
    }
}

impl FixStyle for AveTime {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        mask::END_OF_STEP
    }
    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        self.every.init(sim.sys().step);
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        AveTime::end_of_step(self, sim)
    }
    fn global_shape(&self) -> (bool, usize) {
        self.shape()
    }
    fn global(&self, idx: Option<usize>) -> f64 {
        AveTime::global(self, idx)
    }
    /// Inherited from its input (LAMMPS `FixAveTime`: `extlist` from the computes and fixes).
    fn extensive(&self, sim: &dyn Pointers, id: &str, idx: Option<usize>) -> bool {
        let k = if self.vector_mode {
            0
        } else {
            idx.unwrap_or(0)
        };
        match self.inputs.get(k) {
            // a vector-mode input is read as a vector (extvector), else as written
            Some(Input::Compute(c, i)) => {
                let element = if self.vector_mode { Some(0) } else { *i };
                sim.computes().get(c).is_some_and(|c| c.extensive(element))
            }
            Some(Input::Fix(f, i)) if f != id => super::extensive(sim, f, *i),
            _ => false,
        }
    }
    fn nfreq(&self) -> Option<i64> {
        Some(self.every.nfreq)
    }
    fn acts_on(&self, step: i64) -> bool {
        self.every.nvalid == step
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        let r = self.inputs.iter().filter_map(|i| match i {
            Input::Compute(id, _) => Some(Reads::Compute(id)),
            Input::Var(n) | Input::VarElement(n, _) | Input::VarVector(n) => {
                Some(Reads::Variable(n))
            }
            // a fix's values are what it stored when it ran
            Input::Fix(..) => None,
        });
        Some((ReadsWhen::ItsSteps, r.collect()))
    }
}

/// (has a global scalar, global vector length) of compute (`compute` true) or fix `id`.
fn global_shape(sim: &dyn Pointers, compute: bool, id: &str) -> Result<(bool, usize)> {
    if compute {
        let c = sim
            .computes()
            .get(id)
            .ok_or_else(|| Diag::new("no compute with this ID"))?;
        let s = c.shape();
        Ok((s.scalar, s.vector))
    } else {
        super::global_shape(sim, id)
    }
}
