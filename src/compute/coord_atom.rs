//! `compute ID group coord/atom cutoff Rc [group G2] [types ...]` (doc `compute_coord_atom.rst`,
//! LAMMPS `ComputeCoordAtom`): for each atom of the group, the number of atoms of the second
//! group with a type in each range closer than the cutoff, one column per range, from the pairs
//! of [`super::cells::for_each_pair_within`].

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "coord/atom",
        status: Status::Partial,
        summary: "per-atom number of neighbours closer than a cutoff (cutoff style), by type range and second group",
        usage: "compute ID group coord/atom cutoff Rc [group group2-ID] [typeN ...]",
        notes: "`cutoff Rc [group G2] [type ranges ...]` (one column per range), distance < Rc, \
        Rc within the granular force cutoff (the sum of the two largest radii) as LAMMPS \
        requires; `orientorder` not yet",
    },
    create,
};

/// Parse, then check the second group and the type ranges (LAMMPS's constructor).
fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let mut co = CoordAtom::parse(c.args)?;
    sim.groups().require(&co.group2)?;
    co.resolve(sim.ntypes())?;
    Ok(Box::new(co))
}

/// `coord/atom cutoff Rc [group G2] [typeN ...]`: one count per type range.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CoordAtom {
    pub cutoff: f64,
    /// the second group (`group G2`; default all): only its atoms are counted as neighbours
    pub group2: String,
    /// inclusive type ranges, one column each; written `*` (all types) by default
    pub ranges: Vec<(String, Option<(i32, i32)>)>,
}

impl CoordAtom {
    pub fn parse(s: &Args) -> Result<CoordAtom> {
        match s.word(0, "a coordination style: cutoff")? {
            "cutoff" => {}
            "orientorder" => {
                return Err(Diag::new(
                    "sable does not support coord/atom orientorder yet (it needs compute orientorder/atom)",
                )
                .word("orientorder"))
            }
            _ => return Err(s.unknown_keyword(0, &["cutoff", "orientorder"])),
        }
        let cutoff = s.positive(1, "the cutoff distance")?;
        let mut k = 2;
        let mut group2 = "all".to_string();
        if s.get(k) == Some("group") {
            group2 = s.word(k + 1, "the ID of the second group")?.to_string();
            k += 2;
        }
        let mut ranges = Vec::new();
        while k < s.len() {
            let w = s.word(k, "an atom type or range (1, 2*3, *)")?;
            ranges.push((w.to_string(), None));
            k += 1;
        }
        if ranges.is_empty() {
            ranges.push(("*".to_string(), None));
        }
        Ok(CoordAtom {
            cutoff,
            group2,
            ranges,
        })
    }

    /// The type ranges against the number of types (LAMMPS `utils::bounds`).
    pub(crate) fn resolve(&mut self, ntypes: usize) -> Result<()> {
        for (w, r) in &mut self.ranges {
            let (lo, hi) = crate::pair::type_bounds(w, ntypes)?;
            *r = Some((lo as i32, hi as i32));
        }
        Ok(())
    }
}

impl ComputeStyle for CoordAtom {
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(Shape::columns(self.ranges.len())),
            ..Shape::scalar(false)
        }
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        coord_atom(sim, c.groupbit, self)
    }
}

/// The force cutoff of the granular pair styles (LAMMPS `PairGranHookeHistory::init_one`: the
/// sum of the two largest radii, poured beads included).
fn pair_cutforce(sim: &dyn Pointers) -> Option<f64> {
    sim.gran()?;
    let mut maxrad = sim.sys().atoms.radius.iter().copied().fold(0.0, f64::max);
    for f in sim.fixes().values() {
        if let Some(r) = f.state.max_insert_radius() {
            maxrad = maxrad.max(r);
        }
    }
    Some(2.0 * maxrad)
}

/// `ComputeCoordAtom::compute_peratom` (cstyle cutoff): for each atom of the group, the number
/// of atoms of `group2` with a type in each range closer than the cutoff (strictly).
pub(crate) fn coord_atom(sim: &dyn Pointers, bit: u32, c: &CoordAtom) -> Result<Vec<f64>> {
    // LAMMPS ComputeCoordAtom::init: a pair style, and a cutoff within its force cutoff
    let cutforce = pair_cutforce(sim).ok_or_else(|| {
        Diag::new("compute coord/atom needs a pair style (LAMMPS: Compute coord/atom requires a pair style be defined)")
    })?;
    if c.cutoff > cutforce {
        return Err(Diag::new(format!(
            "compute coord/atom: the cutoff {} is longer than the pair style's force cutoff {} (LAMMPS: Compute coord/atom cutoff is longer than pairwise cutoff)",
            c.cutoff, cutforce
        )));
    }
    let bit2 = sim.groups().require(&c.group2)?;
    let a = &sim.sys().atoms;
    let d = sim.sys().domain()?;
    let ncol = c.ranges.len();
    let ntypes = sim.ntypes() as i32;
    let ranges: Vec<(i32, i32)> = c
        .ranges
        .iter()
        .map(|(_, r)| r.unwrap_or((1, ntypes)))
        .collect();
    let mut count = vec![0.0; a.len() * ncol];
    super::cells::for_each_pair_within(d, &a.x, c.cutoff, |i, j, _| {
        for (k, &(lo, hi)) in ranges.iter().enumerate() {
            if a.mask[i] & bit != 0 && a.mask[j] & bit2 != 0 && (lo..=hi).contains(&a.type_[j]) {
                count[i * ncol + k] += 1.0;
            }
            if a.mask[j] & bit != 0 && a.mask[i] & bit2 != 0 && (lo..=hi).contains(&a.type_[i]) {
                count[j * ncol + k] += 1.0;
            }
        }
    });
    Ok(count)
}
