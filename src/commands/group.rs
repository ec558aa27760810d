//! `group` (doc `group.rst`): `region`, `type`, `id`, `empty`, `delete`, `clear`; the id/type
//! ranges it reads are shared with `set`.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// Parse `a`, `a:b`, `a*b`, `*`, `a:b:c` as LAMMPS's id/type ranges.
pub(super) fn int_range(s: &str, max: i64) -> Option<(i64, i64, i64)> {
    if let Some((x, y)) = s.split_once('*') {
        let lo = if x.is_empty() { 1 } else { x.parse().ok()? };
        let hi = if y.is_empty() { max } else { y.parse().ok()? };
        return Some((lo, hi, 1));
    }
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [a] => {
            let v = a.parse().ok()?;
            Some((v, v, 1))
        }
        [a, b] => Some((a.parse().ok()?, b.parse().ok()?, 1)),
        [a, b, c] => Some((a.parse().ok()?, b.parse().ok()?, c.parse().ok()?)),
        _ => None,
    }
}

/// Which atoms an id/type list selects: values and ranges, or a logical comparison.
fn select_by(values: &[i64], a: &Args, k: usize, what: &str, max: i64) -> Result<Vec<bool>> {
    let op = a.word(
        k,
        &format!("{what} values or ranges, or a comparison (<, >, <=, >=, ==, !=, <>)"),
    )?;
    if ["<", ">", "<=", ">=", "==", "!=", "<>"].contains(&op) {
        let x = a.int(k + 1, what)?;
        let y = if op == "<>" { a.int(k + 2, what)? } else { 0 };
        return Ok(values
            .iter()
            .map(|&v| match op {
                "<" => v < x,
                ">" => v > x,
                "<=" => v <= x,
                ">=" => v >= x,
                "==" => v == x,
                "!=" => v != x,
                _ => v >= x && v <= y,
            })
            .collect());
    }
    let mut ranges = Vec::new();
    for i in k..a.len() {
        let w = a.w[i].text.as_str();
        let r = int_range(w, max).ok_or_else(|| {
            Diag::new(format!(
                "expected {what} values or ranges (n, a:b, a:b:step, a*b)"
            ))
            .word(w)
        })?;
        ranges.push(r);
    }
    Ok(values
        .iter()
        .map(|&v| {
            ranges
                .iter()
                .any(|&(lo, hi, st)| v >= lo && v <= hi && (v - lo) % st.max(1) == 0)
        })
        .collect())
}

pub fn group(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a group ID")?;
    let style = a.word(1, "a group style (region, type, id, delete, clear)")?;
    let sel: Vec<bool> = match style {
        "delete" => {
            let b = sim.groups.delete(id)?;
            for m in &mut sim.sys.atoms.mask {
                *m &= !b;
            }
            return Ok(());
        }
        "clear" => {
            let b = sim.groups.require(id)?;
            for m in &mut sim.sys.atoms.mask {
                *m &= !b;
            }
            return Ok(());
        }
        "region" => {
            a.count(3, 3, "ID region REGION-ID")?;
            let rid = a.word(2, "a region ID")?;
            sim.region(rid)?;
            sim.prematch_region(rid)?;
            let r = sim.region(rid)?;
            sim.sys.atoms.x.iter().map(|p| r.contains(p)).collect()
        }
        "type" => {
            let t: Vec<i64> = sim.sys.atoms.type_.iter().map(|&t| t as i64).collect();
            select_by(&t, a, 2, "atom type", sim.ntypes as i64)?
        }
        "id" => {
            let max = sim.sys.atoms.max_tag();
            select_by(&sim.sys.atoms.tag.clone(), a, 2, "atom id", max)?
        }
        "empty" => vec![false; sim.sys.atoms.len()],
        s if [
            "subtract",
            "union",
            "intersect",
            "dynamic",
            "static",
            "molecule",
            "variable",
            "include",
        ]
        .contains(&s) =>
        {
            return Err(Diag::new("sable does not support this group style yet").word(s))
        }
        _ => {
            return Err(a.unknown_keyword(1, &["region", "type", "id", "delete", "clear", "empty"]))
        }
    };
    let bit = sim.groups.find_or_create(id)?;
    let mut n = 0;
    for (m, s) in sim.sys.atoms.mask.iter_mut().zip(&sel) {
        if *s {
            *m |= bit;
        }
        if *m & bit != 0 {
            n += 1;
        }
    }
    sim.out.line(&format!("{n} atoms in group {id}"));
    Ok(())
}
