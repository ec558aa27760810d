//! Evaluating computes when something reads them (LAMMPS "invokes" a compute for its consumer:
//! thermo, a formula, a dump, `compute reduce`, `fix ave/*`). sable's computes keep no cached
//! value: each read computes from the current state, which is what LAMMPS's invocation on the
//! current step gives.

use super::{ComputeKind, Shape};
use crate::error::{Diag, Result};
use crate::sim::Sim;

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
pub fn split_ref(w: &str) -> Result<(&str, Option<Option<usize>>)> {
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
pub fn parse_peratom_ref(sim: &Sim, w: &str) -> Result<Vec<PerAtomRef>> {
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
        if let Some(v) = sim.vars.map.get(name) {
            if !v.is_per_atom() {
                return Err(Diag::new(format!(
                    "variable {name} is {}-style: per-atom values need an atom-style variable",
                    v.style()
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
pub fn peratom_values(sim: &mut Sim, r: &PerAtomRef) -> Result<Vec<f64>> {
    Ok(match r {
        PerAtomRef::Attr(a) => {
            let d = sim.sys.domain()?;
            (0..sim.sys.atoms.len())
                .map(|i| a.value(&sim.sys.atoms, d, i))
                .collect()
        }
        PerAtomRef::Compute(id, col) => peratom(sim, id)?.checked(id, *col)?.column(*col),
        PerAtomRef::Fix(id, col) => crate::fix::peratom(sim, id)?
            .checked(id, *col)?
            .column(*col),
        PerAtomRef::Var(name) => crate::input::variables::compute_atom(sim, name)?,
    })
}

fn find<'a>(sim: &'a Sim, id: &str) -> Result<&'a super::Compute> {
    sim.computes.get(id).ok_or_else(|| {
        let mut d = Diag::new("no compute with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.computes.keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        d
    })
}

/// The number of per-atom columns of compute `id` (0 for a per-atom vector), or an error when it
/// computes no per-atom values.
pub fn peratom_columns(sim: &Sim, id: &str) -> Result<usize> {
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
pub fn peratom(sim: &mut Sim, id: &str) -> Result<PerAtom> {
    let c = find(sim, id)?.clone();
    let n = sim.sys.atoms.len();
    let bit = c.groupbit;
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
    let width = ncols.max(1);
    let mut data = vec![0.0; n * width];
    match &c.kind {
        ComputeKind::PropertyAtom { attrs } => {
            let d = sim.sys.domain()?;
            for i in 0..n {
                if sim.sys.atoms.mask[i] & bit != 0 {
                    for (k, a) in attrs.iter().enumerate() {
                        data[i * width + k] = a.value(&sim.sys.atoms, d, i);
                    }
                }
            }
        }
        ComputeKind::DisplaceAtom => {
            let d = sim.sys.domain()?;
            let a = &sim.sys.atoms;
            let r =
                match a.extra(&format!("compute:{id}")) {
                    Some(e) if e.data.len() == 3 * n => &e.data,
                    _ => return Err(Diag::new(
                        "compute displace/atom has lost its reference positions: define it again",
                    )
                    .word(id)),
                };
            for i in 0..n {
                if a.mask[i] & bit != 0 {
                    let u = d.unmap(&a.x[i], &a.image[i]);
                    let dd = [u.x - r[3 * i], u.y - r[3 * i + 1], u.z - r[3 * i + 2]];
                    data[4 * i..4 * i + 3].copy_from_slice(&dd);
                    data[4 * i + 3] = (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]).sqrt();
                }
            }
        }
        ComputeKind::ContactAtom { group2 } => {
            data = super::neighbors::contact_atom(sim, bit, group2)?;
        }
        ComputeKind::CoordAtom(co) => {
            data = super::neighbors::coord_atom(sim, bit, co)?;
        }
        ComputeKind::ChunkAtom(ch) => {
            let (ids, _) = super::chunk_atom::assign(sim, id, bit, ch)?;
            data = ids.iter().map(|&k| k as f64).collect();
        }
        ComputeKind::StressAtom { ke, pair, .. } => {
            // LAMMPS ComputeStressAtom::compute_peratom: -(pair virial + m v_a v_b), a stress
            // times a volume, in the order xx yy zz xy xz yz. The per-atom virial is summed by
            // the force call of the steps its readers read (plan::readers).
            let a = &sim.sys.atoms;
            let vatom = sim.vatom.as_deref().filter(|v| v.len() == n);
            if *pair && vatom.is_none() {
                return Err(Diag::new(format!(
                    "the per-atom virial of compute {id} (stress/atom) was not computed at step {}: it is summed on the steps where a dump, thermo, fix ave/* or fix print reads it, and this read is none of them (LAMMPS stops too: 'Per-atom virial was not tallied on needed timestep')",
                    sim.sys.step
                ))
                .word(id));
            }
            const AB: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
            for i in 0..n {
                if a.mask[i] & bit == 0 {
                    continue;
                }
                for (k, &(p, q)) in AB.iter().enumerate() {
                    let mut s = 0.0;
                    if let (true, Some(va)) = (*pair, vatom) {
                        s += va[i][k];
                    }
                    if *ke {
                        let v = a.v[i];
                        s += a.rmass[i] * v[p] * v[q];
                    }
                    data[i * 6 + k] = -s;
                }
            }
        }
        _ => unreachable!("shape() lists the per-atom computes"),
    }
    Ok(PerAtom { ncols, data })
}

/// Global scalar (`idx` None) or element `idx` (0-based) of the global vector of compute `id`.
pub fn global(sim: &mut Sim, id: &str, idx: Option<usize>) -> Result<f64> {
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
    let bit = c.groupbit;
    match c.kind.clone() {
        ComputeKind::Msd(_) => Ok(super::msd::evaluate(sim, id)?[idx.unwrap()]),
        ComputeKind::Com { masstotal } => {
            let m = crate::group::Members::of(sim, bit, None);
            Ok(m.xcm(masstotal)[idx.unwrap()])
        }
        ComputeKind::Reduce(r) => {
            let v = super::reduce::evaluate(sim, bit, &r)?;
            Ok(v[idx.unwrap_or(0)])
        }
        ComputeKind::ChunkAtom(ch) => {
            Ok(super::chunk_atom::assign(sim, id, bit, &ch)?.1.nchunk as f64)
        }
        _ => crate::io::thermo::compute_scalar(sim, id, idx),
    }
}

/// The shape of every compute kind: what consumers may read.
pub fn shape(kind: &ComputeKind) -> Shape {
    let scalar = |s| Shape {
        scalar: s,
        vector: 0,
        peratom: None,
        local: None,
    };
    match kind {
        ComputeKind::Temp { .. }
        | ComputeKind::Pe
        | ComputeKind::Pressure { .. }
        | ComputeKind::Ke
        | ComputeKind::ErotateSphere => scalar(true),
        ComputeKind::Msd(_) => Shape {
            vector: 4,
            ..scalar(false)
        },
        ComputeKind::Com { .. } => Shape {
            vector: 3,
            ..scalar(false)
        },
        ComputeKind::Reduce(r) => Shape {
            vector: if r.len() == 1 { 0 } else { r.len() },
            ..scalar(r.len() == 1)
        },
        ComputeKind::PairLocal { values, .. } => Shape {
            local: Some(if values.len() == 1 { 0 } else { values.len() }),
            ..scalar(false)
        },
        ComputeKind::PropertyLocal { values, .. } => Shape {
            local: Some(if values.len() == 1 { 0 } else { values.len() }),
            ..scalar(false)
        },
        ComputeKind::StressAtom { .. } => Shape {
            peratom: Some(6),
            ..scalar(false)
        },
        ComputeKind::DisplaceAtom => Shape {
            peratom: Some(4),
            ..scalar(false)
        },
        ComputeKind::PropertyAtom { attrs } => Shape {
            peratom: Some(if attrs.len() == 1 { 0 } else { attrs.len() }),
            ..scalar(false)
        },
        ComputeKind::ContactAtom { .. } => Shape {
            peratom: Some(0),
            ..scalar(false)
        },
        // the per-atom chunk index, and the number of chunks as a scalar
        ComputeKind::ChunkAtom(_) => Shape {
            peratom: Some(0),
            ..scalar(true)
        },
        ComputeKind::CoordAtom(c) => Shape {
            peratom: Some(if c.ranges.len() == 1 {
                0
            } else {
                c.ranges.len()
            }),
            ..scalar(false)
        },
    }
}

/// Local values of compute `id` now: one row per pair, `ncols` columns (0: a local vector).
pub fn local(sim: &mut Sim, id: &str) -> Result<PerAtom> {
    let c = find(sim, id)?;
    let bit = c.groupbit;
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
    let data = match &c.kind {
        ComputeKind::PairLocal { values, radius } => {
            super::local::pair_local(sim, bit, values, *radius)?
        }
        ComputeKind::PropertyLocal { values, radius } => {
            super::local::property_local(sim, bit, values, *radius)?
        }
        _ => unreachable!("shape() lists the local computes"),
    };
    Ok(PerAtom { ncols, data })
}

/// Run setup (LAMMPS `Compute::init`): counts of degrees of freedom, group counts and masses.
pub fn init_all(sim: &mut Sim) {
    let ids: Vec<String> = sim.computes.keys().cloned().collect();
    for id in ids {
        let mut c = sim.computes[&id].clone();
        match &mut c.kind {
            ComputeKind::Temp { .. } => c.count_dof(&sim.sys.atoms),
            ComputeKind::Msd(m) => super::msd::init(sim, c.groupbit, m),
            ComputeKind::Com { masstotal } => {
                *masstotal = crate::group::Members::of(sim, c.groupbit, None).mass()
            }
            _ => continue,
        }
        sim.computes[&id] = c;
    }
}
