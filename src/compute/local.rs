//! The rows of the local computes, one per pair of atoms, which `dump local` writes: `compute
//! pair/local` (doc `compute_pair_local.rst`, LAMMPS `ComputePairLocal`; its style in
//! [`super::pair_local`]) and `compute property/local patom1 patom2 ptype1 ptype2` (doc
//! `compute_property_local.rst`; [`super::property_local`]).
//!
//! The rows are the pairs of atoms both in the group closer than the pair cutoff (`cutoff type`,
//! the default: the granular force cutoff, the sum of the two types' largest radii) or than the
//! sum of their radii (`cutoff radius`), each pair once. Both computes list the pairs in the same
//! order, so that their rows match in a dump; the order itself is sable's (LAMMPS's follows its
//! neighbor binning), and which atom of a pair is `i` too: a comparison with LAMMPS matches rows
//! by `patom1 patom2` and flips the sign of the vector columns of swapped pairs.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PairValue {
    Dist,
    Eng,
    Force,
    /// fx fy fz (0..2)
    F(usize),
    /// pN: the single() extra value N (0-based)
    P(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PropertyValue {
    Patom1,
    Patom2,
    Ptype1,
    Ptype2,
}

/// The number of extra values of the granular styles' single() (LAMMPS `single_extra`).
pub(crate) const GRAN_EXTRA: usize = 10;

pub(crate) fn parse_pair(s: &Args) -> Result<(Vec<PairValue>, bool)> {
    let mut values = Vec::new();
    let mut radius = false;
    let mut k = 0;
    while k < s.len() {
        let w = s.word(k, "a value: dist eng force fx fy fz pN")?;
        let v = match w {
            "dist" => PairValue::Dist,
            "eng" => PairValue::Eng,
            "force" => PairValue::Force,
            "fx" | "fy" | "fz" => PairValue::F((w.as_bytes()[1] - b'x') as usize),
            "cutoff" => {
                radius = s.choice(k + 1, "cutoff", &["type", "radius"])? == "radius";
                k += 2;
                continue;
            }
            _ if w.starts_with('p') && w[1..].parse::<usize>().is_ok() => {
                let n: usize = w[1..].parse().unwrap();
                if n == 0 || n > GRAN_EXTRA {
                    return Err(Diag::new(format!(
                        "the granular pair styles give p1 .. p{GRAN_EXTRA} (fs1 fs2 fs3 |fs| vn1 vn2 vn3 vt1 vt2 vt3)"
                    ))
                    .word(w));
                }
                PairValue::P(n - 1)
            }
            _ => {
                return Err(s.unknown_keyword(
                    k,
                    &["dist", "eng", "force", "fx", "fy", "fz", "p1", "cutoff"],
                ))
            }
        };
        values.push(v);
        k += 1;
    }
    if values.is_empty() {
        return Err(Diag::new(
            "expected at least one value: dist eng force fx fy fz pN",
        ));
    }
    Ok((values, radius))
}

pub(crate) fn parse_property(s: &Args) -> Result<(Vec<PropertyValue>, bool)> {
    let mut out = Vec::new();
    let mut radius = false;
    let mut k = 0;
    while k < s.len() {
        if s.get(k) == Some("cutoff") {
            radius = s.choice(k + 1, "cutoff", &["type", "radius"])? == "radius";
            k += 2;
            continue;
        }
        out.push(match s.word(k, "a local property")? {
            "patom1" => PropertyValue::Patom1,
            "patom2" => PropertyValue::Patom2,
            "ptype1" => PropertyValue::Ptype1,
            "ptype2" => PropertyValue::Ptype2,
            w if w.starts_with("batom") || w.starts_with("aatom") || w.starts_with("datom") || w.starts_with("iatom") || w.starts_with("natom") || w.starts_with("ntype") || w.starts_with("btype") || w.starts_with("atype") || w.starts_with("dtype") || w.starts_with("itype") => {
                return Err(Diag::new(
                    "sable has no bonds, angles or dihedrals: property/local gives the pair properties patom1 patom2 ptype1 ptype2",
                )
                .word(w))
            }
            _ => {
                return Err(s.unknown_keyword(
                    k,
                    &["patom1", "patom2", "ptype1", "ptype2", "cutoff"],
                ))
            }
        });
        k += 1;
    }
    if out.is_empty() {
        return Err(Diag::new(
            "expected at least one property: patom1 patom2 ptype1 ptype2",
        ));
    }
    Ok((out, radius))
}

/// The pairs (i, j, del = x_i - x_j, rsq) of atoms both in group `bit` that a local compute lists.
/// A listed pair: atom indices i and j, del = x_i - x_j (minimum image), r^2.
type Row = (usize, usize, [f64; 3], f64);

fn pairs(sim: &dyn Pointers, bit: u32, radius: bool) -> Result<Vec<Row>> {
    if sim.gran().is_none() {
        return Err(Diag::new(
            "a pair local compute needs a granular pair style (LAMMPS: No pair style is defined for compute pair/local)",
        ));
    }
    let a = &sim.sys().atoms;
    let d = sim.sys().domain()?;
    // the largest radius of each type (the granular styles' maxrad_dynamic), poured beads too
    let ntypes = sim.ntypes();
    let mut maxrad = vec![0.0f64; ntypes + 1];
    for i in 0..a.len() {
        let t = (a.type_[i] as usize).min(ntypes);
        maxrad[t] = maxrad[t].max(a.radius[i]);
    }
    for f in sim.fixes().values() {
        // (LAMMPS: `extract("radius", itype)` of the pour fix)
        if let Some(p) = f.as_style::<crate::fix::pour::PourFix>() {
            let t = (p.params.atom_type.max(0) as usize).min(ntypes);
            maxrad[t] = maxrad[t].max(p.max_radius());
        }
    }
    let top = maxrad.iter().copied().fold(0.0, f64::max);
    let mut out = Vec::new();
    crate::compute::cells::for_each_pair_within(d, &a.x, 2.0 * top, |i, j, rsq| {
        if a.mask[i] & bit == 0 || a.mask[j] & bit == 0 {
            return;
        }
        let cut = if radius {
            a.radius[i] + a.radius[j]
        } else {
            let (ti, tj) = (a.type_[i] as usize, a.type_[j] as usize);
            maxrad[ti.min(ntypes)] + maxrad[tj.min(ntypes)]
        };
        if rsq < cut * cut {
            let mut del = a.x[i] - a.x[j];
            d.minimum_image(&mut del);
            out.push((i, j, [del.x, del.y, del.z], rsq));
        }
    });
    // one order whatever the cell layout: by the atom IDs of the pair
    out.sort_by_key(|&(i, j, _, _)| (a.tag[i], a.tag[j]));
    Ok(out)
}

/// `compute pair/local`: one row per pair, `values.len()` columns.
pub(crate) fn pair_local(
    sim: &dyn Pointers,
    bit: u32,
    values: &[PairValue],
    radius: bool,
) -> Result<Vec<f64>> {
    let rows = pairs(sim, bit, radius)?;
    let p = sim.gran().expect("checked by pairs()");
    let a = &sim.sys().atoms;
    let freeze = crate::fix::freeze_bit(sim);
    // the shear history of each listed pair, by atom IDs (the engine's list, as LAMMPS's
    // single() reads the history of the pair style's own list)
    let mut shear: std::collections::HashMap<(i64, i64), [f64; 3]> = Default::default();
    for (ti, tj, s) in sim.sys().neigh.history_by_tags() {
        shear.insert((ti, tj), [s[0], s[1], s[2]]);
    }
    let needs_single = values.iter().any(|v| *v != PairValue::Dist);
    let mut out = Vec::with_capacity(rows.len() * values.len());
    for (i, j, del, rsq) in rows {
        let (fpair, extra) = if needs_single {
            let (mi, mj) = (a.rmass[i], a.rmass[j]);
            let mut meff = mi * mj / (mi + mj);
            if a.mask[i] & freeze != 0 {
                meff = mj;
            }
            if a.mask[j] & freeze != 0 {
                meff = mi;
            }
            let v3 = |v: crate::atoms::V3| [v.x, v.y, v.z];
            let s = match (
                shear.get(&(a.tag[i], a.tag[j])),
                shear.get(&(a.tag[j], a.tag[i])),
            ) {
                (Some(s), _) => *s,
                (None, Some(s)) => [-s[0], -s[1], -s[2]],
                _ => [0.0; 3],
            };
            let b = crate::pair::gran::Bodies {
                del,
                rsq,
                radi: a.radius[i],
                radj: a.radius[j],
                vi: v3(a.v[i]),
                vj: v3(a.v[j]),
                omegai: v3(a.omega[i]),
                omegaj: v3(a.omega[j]),
                meff,
            };
            crate::pair::gran::single(p.law, &p.p, &b, s)
        } else {
            (0.0, [0.0; GRAN_EXTRA])
        };
        let r = rsq.sqrt();
        for v in values {
            out.push(match *v {
                PairValue::Dist => r,
                PairValue::Eng => 0.0,
                PairValue::Force => r * fpair,
                PairValue::F(k) => del[k] * fpair,
                PairValue::P(n) => extra[n],
            });
        }
    }
    Ok(out)
}

/// `compute property/local`: the same rows as pair/local.
pub(crate) fn property_local(
    sim: &dyn Pointers,
    bit: u32,
    values: &[PropertyValue],
    radius: bool,
) -> Result<Vec<f64>> {
    let rows = pairs(sim, bit, radius)?;
    let a = &sim.sys().atoms;
    let mut out = Vec::with_capacity(rows.len() * values.len());
    for (i, j, _, _) in rows {
        for v in values {
            out.push(match v {
                PropertyValue::Patom1 => a.tag[i] as f64,
                PropertyValue::Patom2 => a.tag[j] as f64,
                PropertyValue::Ptype1 => a.type_[i] as f64,
                PropertyValue::Ptype2 => a.type_[j] as f64,
            });
        }
    }
    Ok(out)
}
