//! The compute layer: evaluating computes when something reads them (LAMMPS "invokes" a
//! compute for its consumer: thermo, a formula, a dump, `compute reduce`, `fix ave/*`), by ID,
//! through the [`super::ComputeStyle`] of the compute. sable's computes keep no cached value:
//! each read computes from the current state, which is what LAMMPS's invocation on the current
//! step gives.

use super::with_compute;
use crate::error::{Diag, Result};
use crate::pointers::Pointers;

/// Per-atom values, one row per atom in the current atom order: `ncols` 0 is a per-atom vector
/// (one value per atom), otherwise an array of `ncols` columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PerAtom {
    pub ncols: usize,
    pub data: Vec<f64>,
}

impl PerAtom {
    pub fn width(&self) -> usize {
        self.ncols.max(1)
    }
    /// Value of atom `i`, column `col` (None for a vector; 0-based).
    pub fn get(&self, i: usize, col: Option<usize>) -> f64 {
        self.data[i * self.width() + col.unwrap_or(0)]
    }
    /// These values, if column `col` (as resolved when the reader was defined) still exists: a
    /// compute or fix redefined since with fewer columns is an error, not a wrong read.
    pub fn checked(self, id: &str, col: Option<usize>) -> Result<PerAtom> {
        let ok = match col {
            None => self.ncols == 0,
            Some(c) => c < self.ncols,
        };
        if ok {
            Ok(self)
        } else {
            Err(Diag::new(format!(
                "{id} has changed since this command read it: it now gives {}",
                if self.ncols == 0 {
                    "a per-atom vector".to_string()
                } else {
                    format!("{} per-atom columns", self.ncols)
                }
            ))
            .word(id))
        }
    }

    /// One column as a vector over atoms.
    pub fn column(&self, col: Option<usize>) -> Vec<f64> {
        let w = self.width();
        let c = col.unwrap_or(0);
        self.data.chunks(w).map(|r| r[c]).collect()
    }
}

/// A per-atom quantity as the commands that read them name it: an attribute (`x`, `vx` ...),
/// `c_ID` / `c_ID[i]` of a per-atom compute, `f_ID` / `f_ID[i]` of a per-atom fix (`fix
/// ave/atom`). Column indices are 0-based; None reads a per-atom vector.
#[derive(Clone, Debug, PartialEq)]
pub enum PerAtomRef {
    Attr(super::attr::Attr),
    Compute(String, Option<usize>),
    Fix(String, Option<usize>),
    /// `v_name`: an atom-style variable
    Var(String),
}

/// `c_ID`, `c_ID[3]`, `c_ID[*]` into (ID, index): None = no brackets, Some(None) = `*`.
pub(crate) fn split_ref(w: &str) -> Result<(&str, Option<Option<usize>>)> {
    match w.find('[') {
        None => Ok((w, None)),
        Some(k) => {
            let inner = w[k + 1..]
                .strip_suffix(']')
                .ok_or_else(|| Diag::new("expected ID[index] with a closing bracket").word(w))?;
            if inner == "*" {
                return Ok((&w[..k], Some(None)));
            }
            let i: usize = inner.parse().ok().filter(|&i| i >= 1).ok_or_else(|| {
                Diag::new("expected a positive integer index (or *) in brackets").word(w)
            })?;
            Ok((&w[..k], Some(Some(i - 1))))
        }
    }
}

/// `c_ID`, `c_ID[i]`, `c_ID[*]`, `f_ID...` or an attribute name, checked against the computes and
/// fixes that exist now; `[*]` gives every column, as LAMMPS's wildcard expansion.
pub(crate) fn parse_peratom_ref(sim: &dyn Pointers, w: &str) -> Result<Vec<PerAtomRef>> {
    if let Some(a) = super::attr::Attr::parse(w) {
        return Ok(vec![PerAtomRef::Attr(a)]);
    }
    if let Some(name) = w.strip_prefix("v_") {
        // an atom-style variable; checked when it is read, as LAMMPS does at run setup (a deck
        // may define it after the command that reads it)
        if name.contains('[') {
            return Err(Diag::new(
                "v_name[i] would read an atomfile-style variable, which sable does not support yet",
            )
            .word(w));
        }
        if let Some(v) = sim.variable_style(name) {
            if !crate::pointers::is_per_atom_style(v) {
                return Err(Diag::new(format!(
                    "variable {name} is {v}-style: per-atom values need an atom-style variable"
                ))
                .word(w));
            }
        }
        return Ok(vec![PerAtomRef::Var(name.to_string())]);
    }
    let is_compute = w.starts_with("c_");
    if !is_compute && !w.starts_with("f_") {
        return Err(Diag::new(
            "expected a per-atom value: an attribute (x, vx ...), c_ID, f_ID or v_name",
        )
        .word(w));
    }
    let (id, idx) = split_ref(&w[2..]).map_err(|d| d.word(w))?;
    let cols = if is_compute {
        peratom_columns(sim, id)
    } else {
        crate::fix::peratom_columns(sim, id)
    }
    .map_err(|d| d.word(w))?;
    let picks: Vec<Option<usize>> = match (idx, cols) {
        (None, 0) => vec![None],
        (None, n) => {
            let base = &w[..w.find('[').unwrap_or(w.len())];
            return Err(Diag::new(format!(
                "{id} has {n} per-atom columns: write {base}[1] .. {base}[{n}] or {base}[*]"
            ))
            .word(w));
        }
        (Some(_), 0) => {
            return Err(Diag::new(format!(
                "{id} gives a per-atom vector, not columns: write it without brackets"
            ))
            .word(w))
        }
        (Some(None), n) => (0..n).map(Some).collect(),
        (Some(Some(k)), n) if k >= n => {
            return Err(Diag::new(format!("{id} has {n} per-atom columns")).word(w))
        }
        (Some(Some(k)), _) => vec![Some(k)],
    };
    Ok(picks
        .into_iter()
        .map(|p| {
            if is_compute {
                PerAtomRef::Compute(id.to_string(), p)
            } else {
                PerAtomRef::Fix(id.to_string(), p)
            }
        })
        .collect())
}

/// The values of a per-atom quantity now, one per atom.
pub(crate) fn peratom_values(sim: &mut dyn Pointers, r: &PerAtomRef) -> Result<Vec<f64>> {
    Ok(match r {
        PerAtomRef::Attr(a) => {
            let sys = sim.sys();
            let d = sys.domain()?;
            (0..sys.atoms.len())
                .map(|i| a.value(&sys.atoms, d, i))
                .collect()
        }
        PerAtomRef::Compute(id, col) => peratom(sim, id)?.checked(id, *col)?.column(*col),
        PerAtomRef::Fix(id, col) => crate::fix::peratom(sim, id)?
            .checked(id, *col)?
            .column(*col),
        PerAtomRef::Var(name) => sim.compute_atom(name)?,
    })
}

fn find<'a>(sim: &'a dyn Pointers, id: &str) -> Result<&'a super::Compute> {
    sim.computes().get(id).ok_or_else(|| {
        let mut d = Diag::new("no compute with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.computes().keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        d
    })
}

/// The number of per-atom columns of compute `id` (0 for a per-atom vector), or an error when it
/// computes no per-atom values.
pub(crate) fn peratom_columns(sim: &dyn Pointers, id: &str) -> Result<usize> {
    let c = find(sim, id)?;
    match c.shape().peratom {
        Some(n) => Ok(n),
        None => Err(Diag::new(format!(
            "compute {id} ({}) computes no per-atom values",
            c.style
        ))),
    }
}

/// Per-atom values of compute `id` now (atoms out of its group get 0, as in LAMMPS).
pub fn peratom(sim: &mut dyn Pointers, id: &str) -> Result<PerAtom> {
    let c = find(sim, id)?;
    let ncols = match c.shape().peratom {
        Some(k) => k,
        None => {
            return Err(Diag::new(format!(
                "compute {id} ({}) computes no per-atom values",
                c.style
            ))
            .word(id))
        }
    };
    let data = with_compute(sim, id, |st, sim, c| st.compute_peratom(sim, c))?;
    Ok(PerAtom { ncols, data })
}

/// Global scalar (`idx` None) or element `idx` (0-based) of the global vector of compute `id`.
pub fn global(sim: &mut dyn Pointers, id: &str, idx: Option<usize>) -> Result<f64> {
    let c = find(sim, id).map_err(|d| d.word(format!("c_{id}")))?;
    let shape = c.shape();
    let what = |c: &super::Compute| format!("compute {id} ({})", c.style);
    match idx {
        None if !shape.scalar => {
            let msg = if shape.vector > 0 {
                format!(
                    "{} computes a global vector of {}: write c_{id}[1] .. c_{id}[{}]",
                    what(c),
                    shape.vector,
                    shape.vector
                )
            } else {
                format!("{} computes per-atom values, not a global scalar", what(c))
            };
            return Err(Diag::new(msg).word(format!("c_{id}")));
        }
        Some(k) if k >= shape.vector => {
            let msg = if shape.vector == 0 {
                format!("{} has no global vector", what(c))
            } else {
                format!(
                    "{} has a global vector of {}: index {} is beyond it",
                    what(c),
                    shape.vector,
                    k + 1
                )
            };
            return Err(Diag::new(msg).word(format!("c_{id}[{}]", k + 1)));
        }
        _ => {}
    }
    match idx {
        None => with_compute(sim, id, |st, sim, c| st.compute_scalar(sim, c)),
        Some(k) => Ok(with_compute(sim, id, |st, sim, c| st.compute_vector(sim, c))?[k]),
    }
}

/// The global scalar of compute `id` (LAMMPS `compute_scalar`), as thermo's `temp`, `ke` and
/// `press`, a pressure's temperature and `velocity` read it.
pub fn scalar(sim: &mut dyn Pointers, id: &str) -> Result<f64> {
    let c = sim
        .computes()
        .get(id)
        .ok_or_else(|| Diag::new("no compute with this ID").word(format!("c_{id}")))?;
    if !c.shape().scalar {
        return Err(Diag::new(format!(
            "compute {id} ({}) computes per-atom values, not a scalar",
            c.style
        ))
        .word(format!("c_{id}")));
    }
    with_compute(sim, id, |st, sim, c| st.compute_scalar(sim, c))
}

/// The degrees of freedom of temperature compute `id` as last counted (0 for a compute that
/// is none): thermo's `ke`, a pressure's kinetic term.
pub fn dof(sim: &dyn Pointers, id: &str) -> f64 {
    sim.computes().get(id).map_or(0.0, |c| c.state.dof())
}

/// Whether compute `id` computes a temperature (LAMMPS `tempflag`): `thermo_modify temp`,
/// `velocity temp`. The error names the word: no such compute, or not a temperature.
pub(crate) fn require_temperature(sim: &dyn Pointers, id: &str) -> Result<()> {
    match sim.computes().get(id) {
        Some(c) if c.state.tempflag() => Ok(()),
        Some(_) => Err(Diag::new("this compute does not compute a temperature").word(id)),
        None => Err(Diag::new("no compute with this ID").word(id)),
    }
}

/// Give the pressure compute `press` the temperature compute `temp` (LAMMPS
/// `reset_extra_compute_fix`, as `thermo_modify temp` does to the thermo pressure); nothing if
/// there is no compute `press`.
pub(crate) fn reset_temperature(sim: &mut dyn Pointers, press: &str, temp: &str) -> Result<()> {
    let Some(c) = sim.computes_mut().get_mut(press) else {
        return Ok(());
    };
    if c.state.reset_temperature(temp) {
        Ok(())
    } else {
        Err(Diag::new(format!(
            "compute {press} ({}) has no temperature compute to replace (LAMMPS: Compute does not allow an extra compute or fix to be reset)",
            c.style
        ))
        .word(temp))
    }
}

/// Local values of compute `id` now: one row per pair, `ncols` columns (0: a local vector).
pub fn local(sim: &mut dyn Pointers, id: &str) -> Result<PerAtom> {
    let c = find(sim, id)?;
    let ncols = match c.shape().local {
        Some(n) => n,
        None => {
            return Err(Diag::new(format!(
                "compute {id} ({}) computes no local values (dump local reads pair/local and property/local)",
                c.style
            ))
            .word(id))
        }
    };
    let data = with_compute(sim, id, |st, sim, c| st.compute_local(sim, c))?;
    Ok(PerAtom { ncols, data })
}

/// Run setup of compute `id` (LAMMPS `Compute::init` and `setup`): counts of degrees of
/// freedom, group counts and masses. `velocity` sets up its temperature compute so.
pub fn init(sim: &mut dyn Pointers, id: &str) -> Result<()> {
    with_compute(sim, id, |st, sim, c| st.init(sim, c))
}

/// Run setup of every compute, in definition order.
pub(crate) fn init_all(sim: &mut dyn Pointers) -> Result<()> {
    let ids: Vec<String> = sim.computes().keys().cloned().collect();
    for id in ids {
        init(sim, &id)?;
    }
    Ok(())
}
