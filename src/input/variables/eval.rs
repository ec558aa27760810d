//! The evaluation of variables over the deck (LAMMPS `Variable::retrieve`, `compute_equal`,
//! `compute_atom`, `compute_vector`, `evaluate`): what needs the whole [`Sim`] (computes,
//! fixes, thermo keywords, other variables). The store and the `variable` command's parsing are
//! [`super`].

use super::*;
use crate::sim::Sim;

/// Puts the current set of atomfile-style variable `name` on the atoms (LAMMPS
/// `read_peratom`: every atom 0, then each listed ID its value; an ID above the largest is an
/// error). Called when the variable is defined and after each `next`.
pub(crate) fn atomfile_apply(sim: &mut Sim, name: &str) -> Result<()> {
    let Some(Var::AtomFile { sets, which, .. }) = sim.vars.map.get(name) else {
        return Ok(());
    };
    let set = sets[*which].clone().map_err(|m| Diag::new(m).word(name))?;
    let max = sim.sys.atoms.max_tag();
    let index: std::collections::HashMap<i64, usize> = sim
        .sys
        .atoms
        .tag
        .iter()
        .enumerate()
        .map(|(i, &t)| (t, i))
        .collect();
    let e = sim.sys.atoms.extra_mut(&format!("variable:{name}"), 1);
    e.data.iter_mut().for_each(|v| *v = 0.0);
    for (id, v, line) in set {
        if id <= 0 || id > max {
            return Err(Diag::new(format!(
                "line {line} of the file: atom ID {id} is not an atom ID (1 to {max}; LAMMPS: Invalid atom ID in variable file)"
            ))
            .word(name));
        }
        if let Some(&i) = index.get(&id) {
            e.data[i] = v;
        }
    }
    Ok(())
}

/// How deep variables may refer to variables (a variable that refers to itself would
/// otherwise overflow the stack; LAMMPS: "has a circular dependency").
const MAX_DEPTH: usize = 64;

/// The text of a variable (LAMMPS `Variable::retrieve`): `None` when there is no variable
/// of that name. Equal-style values are printed with `%.15g`, as LAMMPS prints them.
fn retrieve(sim: &mut Sim, name: &str, depth: usize) -> Result<Option<String>, String> {
    if depth > MAX_DEPTH {
        return Err(format!(
            "variable {name} refers to itself (a circular dependency)"
        ));
    }
    let Some(v) = sim.vars.map.get(name).cloned() else {
        return Ok(None);
    };
    let c_format = |f: &str, x: f64| crate::printf::c_format(f, x).map_err(|e| e.message);
    Ok(Some(match v {
        Var::Index { values, which, .. } => values[which].clone(),
        Var::Loop { which, pad, .. } => format!("{:0>pad$}", which + 1),
        Var::World(s) | Var::Str(s) => s,
        Var::Getenv(n) => std::env::var(&n).unwrap_or_default(),
        Var::File { values, which, .. } => values[which].clone(),
        Var::Format { var, fmt } => {
            let x = equal_value(sim, &var, depth + 1)?;
            c_format(&fmt, x)?
        }
        Var::Equal { .. } | Var::Internal { .. } => {
            let x = equal_value(sim, name, depth)?;
            c_format("%.15g", x)?
        }
        Var::Atom { .. } | Var::AtomFile { .. } => {
            return Err(format!(
                "variable {name} is atom-style: it has one value per atom, not a text or a number (read it as v_{name}[ID], or through a dump, compute reduce or fix ave/*)"
            ))
        }
        // LAMMPS: the elements in brackets, each with %.15g
        Var::Vector { .. } => {
            let v = vector_values(sim, name, depth)?;
            let parts: Result<Vec<String>, String> = v.iter().map(|x| c_format("%.15g", *x)).collect();
            format!("[{}]", parts?.join(","))
        }
    }))
}

/// The value of an equal-style (or internal) variable as LAMMPS's `compute_equal` gives it:
/// the formula evaluated, with no text round trip.
fn equal_value(sim: &mut Sim, name: &str, depth: usize) -> Result<f64, String> {
    match sim.vars.map.get(name).cloned() {
        Some(Var::Equal { text, expr }) => {
            let mut c = Ctx::new(sim, depth + 1);
            expr.eval(&mut c)
                .map_err(|e| format!("variable {name}: in formula '{text}': {}", e.message))
        }
        Some(Var::Internal { value, .. }) => Ok(value),
        Some(v) => Err(format!(
            "variable {name} is {}-style, not equal-style",
            v.style()
        )),
        None => Err(format!("no variable named {name}")),
    }
}

/// The values of atom-style variable `name` for every atom (LAMMPS `Variable::compute_atom`):
/// its formula evaluated once per atom, the per-atom computes and fixes it reads evaluated once.
fn atom_values(sim: &mut Sim, name: &str, depth: usize) -> Result<Vec<f64>, String> {
    let (text, e) = match sim.vars.map.get(name) {
        Some(Var::Atom { text, expr }) => (text.clone(), expr.clone()),
        Some(Var::AtomFile { .. }) => {
            let n = sim.sys.atoms.len();
            return Ok(match sim.sys.atoms.extra(&format!("variable:{name}")) {
                Some(e) if e.data.len() == n => e.data.clone(),
                _ => vec![0.0; n],
            });
        }
        Some(v) => {
            return Err(format!(
                "variable {name} is {}-style, not atom-style (per-atom values need an atom-style variable)",
                v.style()
            ))
        }
        None => return Err(format!("no variable named {name}")),
    };
    // rmask/grmask: the moving regions take their place now, once for all atoms (LAMMPS
    // prematches them when the formula is read)
    let ids: Vec<String> = sim
        .regions
        .iter()
        .filter(|(_, r)| r.motion.is_some())
        .map(|(id, _)| id.clone())
        .collect();
    for id in ids {
        sim.prematch_region(&id).map_err(|d| d.message)?;
    }
    let n = sim.sys.atoms.len();
    let mut c = Ctx::new(sim, depth + 1);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        c.atom = Some(i);
        out.push(
            e.eval(&mut c)
                .map_err(|e| format!("variable {name}: in formula '{text}': {}", e.message))?,
        );
    }
    Ok(out)
}

/// The elements of vector-style variable `name` (LAMMPS `Variable::compute_vector`): a list
/// as given, or the formula evaluated for each element of the global vectors it reads (one
/// element when it reads none).
fn vector_values(sim: &mut Sim, name: &str, depth: usize) -> Result<Vec<f64>, String> {
    if depth > MAX_DEPTH {
        return Err(format!(
            "variable {name} refers to itself (a circular dependency)"
        ));
    }
    let (text, e) = match sim.vars.map.get(name) {
        Some(Var::Vector {
            values: Some(v), ..
        }) => return Ok(v.clone()),
        Some(Var::Vector {
            text,
            expr: Some(e),
            ..
        }) => (text.clone(), e.clone()),
        Some(v) => {
            return Err(format!(
                "variable {name} is {}-style, not vector-style",
                v.style()
            ))
        }
        None => return Err(format!("no variable named {name}")),
    };
    let mut c = Ctx::new(sim, depth + 1);
    let fail = |e: expr::ExprError| format!("variable {name}: in formula '{text}': {}", e.message);
    c.element = Some((0, None));
    let first = e.eval(&mut c).map_err(fail)?;
    let n = c.element.and_then(|(_, len)| len).unwrap_or(1);
    let mut out = Vec::with_capacity(n);
    out.push(first);
    for k in 1..n {
        c.element = Some((k, Some(n)));
        out.push(e.eval(&mut c).map_err(fail)?);
    }
    Ok(out)
}

/// The elements of vector-style variable `name` now (thermo `v_name[i]`, fix ave/time).
pub(crate) fn compute_vector(sim: &mut Sim, name: &str) -> Result<Vec<f64>> {
    vector_values(sim, name, 0).map_err(|m| Diag::new(m).word(format!("v_{name}")))
}

/// The per-atom values of atom-style variable `name` now, as dumps, compute reduce and fix
/// ave/* read `v_name`.
pub(crate) fn compute_atom(sim: &mut Sim, name: &str) -> Result<Vec<f64>> {
    atom_values(sim, name, 0).map_err(|m| Diag::new(m).word(format!("v_{name}")))
}

/// The context formulas are evaluated in: thermo keywords, variables, computes and groups of
/// `sim`.
struct Ctx<'a> {
    sim: &'a mut Sim,
    depth: usize,
    /// the atom (index) of an atom-style evaluation
    atom: Option<usize>,
    /// per-atom computes (true) and fixes (false) read by an atom-style evaluation, evaluated
    /// once for all atoms
    peratom: std::collections::HashMap<(bool, String), crate::compute::eval::PerAtom>,
    /// atom-style variables read by an atom-style evaluation
    atomvars: std::collections::HashMap<String, Vec<f64>>,
    /// the element of a vector-style evaluation, and the vector length found so far
    element: Option<(usize, Option<usize>)>,
    /// vector-style variables read by a vector-style evaluation
    vectors: std::collections::HashMap<String, Vec<f64>>,
}

impl<'a> Ctx<'a> {
    fn new(sim: &'a mut Sim, depth: usize) -> Ctx<'a> {
        Ctx {
            sim,
            depth,
            atom: None,
            peratom: Default::default(),
            atomvars: Default::default(),
            element: None,
            vectors: Default::default(),
        }
    }

    /// In a vector-style evaluation, element k of a global vector of length `n`: the first
    /// vector read sets the length, and every other must have it.
    fn element_of(&mut self, what: &str, n: usize) -> std::result::Result<Option<usize>, String> {
        let Some((k, len)) = self.element else {
            return Ok(None);
        };
        match len {
            None => self.element = Some((k, Some(n))),
            Some(m) if m != n => {
                return Err(format!(
                    "{what} has {n} elements where the formula's other vectors have {m} (LAMMPS: vector lengths must match)"
                ))
            }
            _ => {}
        }
        Ok(Some(k))
    }

    /// Column `col` (1-based; None: the per-atom vector) of per-atom compute (`compute`) or fix
    /// `id` at atom `i`.
    fn peratom_at(
        &mut self,
        compute: bool,
        id: &str,
        i: usize,
        col: Option<u64>,
    ) -> std::result::Result<f64, String> {
        let key = (compute, id.to_string());
        if !self.peratom.contains_key(&key) {
            let v = if compute {
                crate::compute::eval::peratom(self.sim, id)
            } else {
                crate::fix::peratom(self.sim, id)
            }
            .map_err(|d| d.message)?;
            self.peratom.insert(key.clone(), v);
        }
        let v = &self.peratom[&key];
        let p = if compute { "c" } else { "f" };
        match (col, v.ncols) {
            (None, 0) => Ok(v.get(i, None)),
            (None, n) => Err(format!(
                "{p}_{id} has {n} per-atom columns: write {p}_{id}[1] .. {p}_{id}[{n}]"
            )),
            (Some(_), 0) => Err(format!(
                "{p}_{id} is a per-atom vector: write it without an index"
            )),
            (Some(c), n) if c == 0 || c as usize > n => {
                Err(format!("{p}_{id} has {n} per-atom columns"))
            }
            (Some(c), _) => Ok(v.get(i, Some(c as usize - 1))),
        }
    }

    /// The values of atom-style variable `name` for every atom, once per evaluation.
    fn atom_variable(&mut self, name: &str) -> std::result::Result<&Vec<f64>, String> {
        if !self.atomvars.contains_key(name) {
            if self.depth > MAX_DEPTH {
                return Err(format!(
                    "variable {name} refers to itself (a circular dependency)"
                ));
            }
            let v = atom_values(self.sim, name, self.depth + 1)?;
            self.atomvars.insert(name.to_string(), v);
        }
        Ok(&self.atomvars[name])
    }

    /// LAMMPS creates the generator at the first random() or normal() with that call's seed and
    /// ignores the seeds of later calls.
    fn random_equal(
        &mut self,
        seed: i32,
    ) -> std::result::Result<&mut crate::random::mars::RanMars, String> {
        if self.sim.vars.random_equal.is_none() {
            self.sim.vars.random_equal = Some(crate::random::mars::RanMars::new(seed)?);
        }
        Ok(self.sim.vars.random_equal.as_mut().unwrap())
    }
}

impl ExprContext for Ctx<'_> {
    fn thermo(&mut self, keyword: &str) -> Option<std::result::Result<f64, String>> {
        crate::io::thermo::keyword_value(self.sim, keyword).map(|r| r.map_err(|d| d.message))
    }
    /// `v_name`: LAMMPS reads every variable through its text (`retrieve`, then `atof`),
    /// so an equal-style value carries the 15 digits of `%.15g`.
    fn variable(&mut self, name: &str) -> std::result::Result<f64, String> {
        if self.sim.vars.map.get(name).is_some_and(Var::is_per_atom) {
            return match self.atom {
                Some(i) => Ok(self.atom_variable(name)?[i]),
                None => Err(format!(
                    "variable {name} is atom-style (one value per atom): write v_{name}[ID] for one atom's value"
                )),
            };
        }
        if matches!(self.sim.vars.map.get(name), Some(Var::Vector { .. })) {
            if self.element.is_none() {
                return Err(format!(
                    "variable {name} is vector-style: write v_{name}[i] for one element"
                ));
            }
            if !self.vectors.contains_key(name) {
                let v = vector_values(self.sim, name, self.depth + 1)?;
                self.vectors.insert(name.to_string(), v);
            }
            let n = self.vectors[name].len();
            let k = self.element_of(&format!("v_{name}"), n)?.unwrap();
            return Ok(self.vectors[name][k]);
        }
        match retrieve(self.sim, name, self.depth + 1)? {
            None => Err(format!("no variable named {name}")),
            Some(s) => s.trim().parse().map_err(|_| {
                format!("variable {name} is not numeric: '{s}' (a formula needs a number)")
            }),
        }
    }
    fn atom_value(&mut self, name: &str, atom: u64) -> std::result::Result<f64, String> {
        let a = &self.sim.sys.atoms;
        let max = a.max_tag();
        if atom as i64 > max {
            return Err(format!(
                "atom ID {atom} in {name}[{atom}] is larger than the largest ID {max}"
            ));
        }
        let Some(i) = a.tag.iter().position(|&t| t == atom as i64) else {
            return Ok(0.0); // LAMMPS: 0 for an ID that does not exist
        };
        Ok(match name {
            "id" => a.tag[i] as f64,
            "type" => a.type_[i] as f64,
            "mass" => a.rmass[i],
            "radius" => a.radius[i],
            "x" | "y" | "z" => a.x[i][(name.as_bytes()[0] - b'x') as usize],
            "vx" | "vy" | "vz" => a.v[i][(name.as_bytes()[1] - b'x') as usize],
            "fx" | "fy" | "fz" => a.f[i][(name.as_bytes()[1] - b'x') as usize],
            _ => return Err(format!("atom_style sphere has no per-atom '{name}'")),
        })
    }
    /// `v_name[ID]` of an atom-style variable: the value of the atom with that ID (0 for an ID
    /// that does not exist, as LAMMPS).
    fn variable_vector_element(
        &mut self,
        name: &str,
        index: u64,
    ) -> std::result::Result<f64, String> {
        match self.sim.vars.map.get(name) {
            Some(Var::Atom { .. } | Var::AtomFile { .. }) => {
                let i = self.sim.sys.atoms.tag.iter().position(|&t| t == index as i64);
                let v = self.atom_variable(name)?;
                Ok(i.map_or(0.0, |i| v[i]))
            }
            Some(Var::Vector { .. }) => {
                let v = vector_values(self.sim, name, self.depth + 1)?;
                match (index as usize).checked_sub(1).and_then(|i| v.get(i)) {
                    Some(x) => Ok(*x),
                    None => Err(format!(
                        "v_{name}[{index}]: the vector has {} elements (indices start at 1)",
                        v.len()
                    )),
                }
            }
            Some(v) => Err(format!(
                "variable {name} is {}-style: v_{name}[i] reads an atom-style or vector-style variable",
                v.style()
            )),
            None => Err(format!("no variable named {name}")),
        }
    }
    /// `sum(c_ID)`, `max(f_ID)` ...: the whole global vector of a compute or fix.
    fn global_vector(
        &mut self,
        source: &expr::VectorSource,
    ) -> std::result::Result<Vec<f64>, String> {
        match source {
            expr::VectorSource::Compute { id, column: None } => {
                let n = self
                    .sim
                    .computes
                    .get(id)
                    .ok_or_else(|| format!("no compute with the ID {id}"))?
                    .shape()
                    .vector;
                if n == 0 {
                    return Err(format!("compute {id} has no global vector"));
                }
                (0..n)
                    .map(|k| crate::compute::eval::global(self.sim, id, Some(k)).map_err(|d| d.message))
                    .collect()
            }
            expr::VectorSource::Fix { id, column: None } => {
                let (_, n) = crate::fix::global_shape(self.sim, id).map_err(|d| d.message)?;
                if n == 0 {
                    return Err(format!("fix {id} has no global vector"));
                }
                (0..n)
                    .map(|k| crate::fix::global(self.sim, id, Some(k)).map_err(|d| d.message))
                    .collect()
            }
            expr::VectorSource::Compute { id, .. } | expr::VectorSource::Fix { id, .. } => Err(format!(
                "{id}[N] would be a column of a global array, which sable's computes and fixes do not have"
            )),
            expr::VectorSource::Variable { name } => vector_values(self.sim, name, self.depth + 1),
        }
    }
    fn atom_vector(&mut self, name: &str) -> Option<std::result::Result<f64, String>> {
        let i = self.atom?;
        let a = &self.sim.sys.atoms;
        Some(Ok(match name {
            "id" => a.tag[i] as f64,
            "type" => a.type_[i] as f64,
            "mass" => a.rmass[i],
            "radius" => a.radius[i],
            "x" | "y" | "z" => a.x[i][(name.as_bytes()[0] - b'x') as usize],
            "vx" | "vy" | "vz" => a.v[i][(name.as_bytes()[1] - b'x') as usize],
            "fx" | "fy" | "fz" => a.f[i][(name.as_bytes()[1] - b'x') as usize],
            _ => return Some(Err(format!("atom_style sphere has no per-atom '{name}'"))),
        }))
    }
    fn mask(
        &mut self,
        group: Option<&str>,
        region: Option<&str>,
    ) -> Option<std::result::Result<f64, String>> {
        let i = self.atom?;
        let inside = (|| -> std::result::Result<bool, String> {
            let mut ok = true;
            if let Some(g) = group {
                let bit = self.sim.groups.require(g).map_err(|d| d.message)?;
                ok &= self.sim.sys.atoms.mask[i] & bit != 0;
            }
            if let Some(r) = region {
                let reg = self
                    .sim
                    .regions
                    .get(r)
                    .ok_or_else(|| format!("no region named {r}"))?;
                ok &= reg.contains(&self.sim.sys.atoms.x[i]);
            }
            Ok(ok)
        })();
        Some(inside.map(|b| if b { 1.0 } else { 0.0 }))
    }
    fn random_uniform(&mut self, seed: i32) -> std::result::Result<f64, String> {
        Ok(self.random_equal(seed)?.uniform())
    }
    fn random_normal(&mut self, seed: i32) -> std::result::Result<f64, String> {
        Ok(self.random_equal(seed)?.gaussian())
    }
    fn step_info(&mut self) -> Option<expr::StepInfo> {
        let s = &self.sim;
        Some(expr::StepInfo {
            step: s.sys.step,
            begin: s.run_first,
            end: s.run_last,
            running: s.running,
            dt: s.sys.dt,
            dt_reset: false,
        })
    }
    fn compute(&mut self, id: &str, index: Option<u64>) -> std::result::Result<f64, String> {
        // computes are set up by a run (the temperature counts its degrees of freedom then)
        if !self.sim.running && self.sim.nruns == 0 {
            return Err(format!(
                "compute {id} in a formula before the first run: computes are set up by a run (LAMMPS: Variable formula compute cannot be invoked before initialization by a run)"
            ));
        }
        if index == Some(0) {
            return Err(format!("c_{id}[0]: indices start at 1"));
        }
        let shape = self.sim.computes.get(id).map(|c| c.shape());
        // in a vector-style formula c_ID of a compute with a global vector is its element
        if let (None, Some(sh)) = (index, shape) {
            if sh.vector > 0 && !sh.scalar {
                if let Some(k) = self.element_of(&format!("c_{id}"), sh.vector)? {
                    return crate::compute::eval::global(self.sim, id, Some(k))
                        .map_err(|d| d.message);
                }
            }
        }
        // in an atom-style formula c_ID / c_ID[k] of a per-atom compute is the current atom's
        if let (Some(i), Some(sh)) = (self.atom, shape) {
            if sh.peratom.is_some()
                && !(index.is_none() && sh.scalar)
                && !(index.is_some() && sh.vector > 0)
            {
                return self.peratom_at(true, id, i, index);
            }
        }
        // LAMMPS: c_ID[i] of a compute with no global vector but per-atom values is atom i's
        if let (Some(i), Some(sh)) = (index, shape) {
            if sh.vector == 0 && sh.peratom.is_some() {
                return self.compute_peratom(id, i, None);
            }
        }
        crate::compute::eval::global(self.sim, id, index.map(|i| i as usize - 1))
            .map_err(|d| d.message)
    }
    /// `c_ID[atom]` / `c_ID[atom][col]` of a per-atom compute: the value of the atom with that
    /// ID (0 for an ID that does not exist, as LAMMPS).
    fn compute_peratom(
        &mut self,
        id: &str,
        atom: u64,
        col: Option<u64>,
    ) -> std::result::Result<f64, String> {
        if !self.sim.running && self.sim.nruns == 0 {
            return Err(format!(
                "compute {id} in a formula before the first run: computes are set up by a run (LAMMPS: Variable formula compute cannot be invoked before initialization by a run)"
            ));
        }
        if col == Some(0) {
            return Err(format!("c_{id}[{atom}][0]: columns start at 1"));
        }
        let v = crate::compute::eval::peratom(self.sim, id).map_err(|d| d.message)?;
        let ncols = v.ncols;
        match (col, ncols) {
            (None, n) if n > 0 => {
                return Err(format!(
                    "compute {id} has {n} per-atom columns: write c_{id}[{atom}][1] .. [{n}]"
                ))
            }
            (Some(_), 0) => {
                return Err(format!(
                    "compute {id} gives a per-atom vector: write c_{id}[{atom}]"
                ))
            }
            (Some(c), n) if c as usize > n => {
                return Err(format!("compute {id} has {n} per-atom columns"))
            }
            _ => {}
        }
        match self
            .sim
            .sys
            .atoms
            .tag
            .iter()
            .position(|&t| t == atom as i64)
        {
            Some(i) => Ok(v.get(i, col.map(|c| c as usize - 1))),
            None => Ok(0.0),
        }
    }
    fn fix(&mut self, id: &str, index: Option<u64>) -> std::result::Result<f64, String> {
        if index.is_none() && self.element.is_some() {
            if let Ok((false, n)) = crate::fix::global_shape(self.sim, id) {
                if n > 0 {
                    let k = self.element_of(&format!("f_{id}"), n)?.unwrap();
                    return crate::fix::global(self.sim, id, Some(k)).map_err(|d| d.message);
                }
            }
        }
        if let Some(i) = self.atom {
            if crate::fix::peratom_columns(self.sim, id).is_ok() {
                return self.peratom_at(false, id, i, index);
            }
        }
        if index == Some(0) {
            return Err(format!("f_{id}[0]: indices start at 1"));
        }
        crate::fix::global(self.sim, id, index.map(|i| i as usize - 1)).map_err(|d| d.message)
    }
    fn group_function(
        &mut self,
        func: &str,
        args: &[&str],
    ) -> Option<std::result::Result<f64, String>> {
        Some(crate::group::function(
            &self.sim.sys.atoms,
            self.sim.sys.domain.as_ref(),
            &self.sim.groups,
            &self.sim.regions,
            func,
            args,
            None,
        ))
    }
    fn region_function(
        &mut self,
        func: &str,
        args: &[&str],
        region: &str,
    ) -> Option<std::result::Result<f64, String>> {
        // LAMMPS's region functions prematch the region (a moving one takes its place now)
        if self.sim.regions.contains_key(region) {
            if let Err(d) = self.sim.prematch_region(region) {
                return Some(Err(d.message));
            }
        }
        Some(crate::group::function(
            &self.sim.sys.atoms,
            self.sim.sys.domain.as_ref(),
            &self.sim.groups,
            &self.sim.regions,
            func,
            args,
            Some(region),
        ))
    }
}

/// Evaluate a formula text now (immediate `$(...)`).
pub(crate) fn evaluate_text(sim: &mut Sim, text: &str) -> Result<f64> {
    let e = expr::parse(text).map_err(|e| formula_error(text, &e))?;
    let mut c = Ctx::new(sim, 0);
    e.eval(&mut c).map_err(|e| formula_error(text, &e))
}

/// Value of a variable read as a number (as `v_name` in a formula).
pub(crate) fn evaluate_equal(sim: &mut Sim, name: &str) -> Result<f64> {
    let mut c = Ctx::new(sim, 0);
    c.variable(name)
        .map_err(|m| Diag::new(m).word(format!("v_{name}")))
}

/// Value of an equal-style variable as a fix reads it (LAMMPS `Variable::compute_equal`): the
/// formula evaluated directly, without the `%.15g` text round trip that a `v_name` inside
/// another formula goes through.
pub fn compute_equal(sim: &mut Sim, name: &str) -> Result<f64> {
    match sim.vars.map.get(name) {
        Some(Var::Equal { .. } | Var::Internal { .. }) => {
            equal_value(sim, name, 0).map_err(|m| Diag::new(m).word(format!("v_{name}")))
        }
        Some(v) => Err(Diag::new(format!(
            "expected an equal-style variable, not {}-style",
            v.style()
        ))
        .word(format!("v_{name}"))),
        None => Err(Diag::new("no variable with this name").word(format!("v_{name}"))),
    }
}

/// The text a `$name` reference becomes.
pub(crate) fn substitute_var(sim: &mut Sim, name: &str) -> Result<String> {
    match retrieve(sim, name, 0) {
        Ok(Some(s)) => Ok(s),
        Err(m) => Err(Diag::new(m).word(format!("${{{name}}}"))),
        Ok(None) => {
            let mut d = Diag::new(
                "no variable with this name: define it with the variable command before this line",
            )
            .word(format!("${name}"));
            if let Some(h) =
                crate::error::did_you_mean(name, sim.vars.map.keys().map(|s| s.as_str()))
            {
                d = d.help(h);
            }
            Err(d)
        }
    }
}

/// The text `$(expr)` / `$(expr:fmt)` becomes.
pub(crate) fn substitute_immediate(sim: &mut Sim, text: &str, fmt: Option<&str>) -> Result<String> {
    let v = evaluate_text(sim, text)?;
    expr::format_immediate(v, fmt).map_err(|e| Diag::new(e.message).word(e.word))
}
