//! `group` (doc `group.rst`): `region`, `type`, `id`, `variable`, `empty`, `delete`, `clear`,
//! `subtract`, `union`, `intersect`; the id/type ranges it reads are shared with `set`.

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

/// Which atoms an id/type list selects: values and ranges (`a`, `a:b`, `a:b:c`; LAMMPS's
/// group takes no `*`: "Incorrect range string"), or a logical comparison of one integer (two
/// for `<>`; LAMMPS: "Illegal group command" when the second is missing).
fn select_by(values: &[i64], a: &Args, k: usize, what: &str, max: i64) -> Result<Vec<bool>> {
    let op = a.word(
        k,
        &format!("{what} values or ranges, or a comparison (<, >, <=, >=, ==, !=, <>)"),
    )?;
    if ["<", ">", "<=", ">=", "==", "!=", "<>"].contains(&op) {
        let x = a.int(k + 1, what)?;
        let y = if op == "<>" {
            a.int(
                k + 2,
                &format!("the upper {what} of '<>' (two values: lo hi)"),
            )?
        } else {
            0
        };
        let n = if op == "<>" { 3 } else { 2 };
        if a.len() > k + n {
            return Err(Diag::new(format!(
                "'{op}' takes {} value{} (LAMMPS: Illegal group command)",
                n - 1,
                if n > 2 { "s" } else { "" }
            ))
            .word(a.w[k + n].text.clone()));
        }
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
        if w.contains('*') {
            return Err(Diag::new(format!(
                "expected {what} values or ranges (n, a:b, a:b:step): LAMMPS's group takes no '*' (Incorrect range string '{w}')"
            ))
            .word(w));
        }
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
    let style = a.word(
        1,
        "a group style (region, type, id, subtract, union, intersect, delete, clear, empty)",
    )?;
    let sel: Vec<bool> = match style {
        "delete" => {
            a.count(2, 2, "ID delete")?;
            let b = sim.groups.delete(id)?;
            for m in &mut sim.sys.atoms.mask {
                *m &= !b;
            }
            return Ok(());
        }
        "clear" => {
            if id == "all" {
                return Err(Diag::new(
                    "group all cannot be cleared (LAMMPS: Cannot clear group all)",
                )
                .word(id));
            }
            a.count(2, 2, "ID clear")?;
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
        "empty" => {
            a.count(2, 2, "ID empty")?;
            vec![false; sim.sys.atoms.len()]
        }
        "variable" => {
            // LAMMPS Group::assign: an atom-style variable, an atom in the group where it is
            // not zero
            a.count(3, 3, "ID variable NAME")?;
            let name = a.word(2, "an atom-style variable name")?;
            match sim.vars.map.get(name).map(|v| v.style()) {
                Some("atom") => {}
                None => {
                    let mut d = Diag::new(format!(
                        "no variable {name} (LAMMPS: Variable name {name} for group does not exist)"
                    ))
                    .word(name);
                    let known: Vec<&str> = sim.vars.map.keys().map(|s| s.as_str()).collect();
                    if let Some(h) = crate::error::did_you_mean(name, known.iter().copied()) {
                        d = d.help(h);
                    }
                    return Err(d);
                }
                Some(st) => {
                    return Err(Diag::new(format!(
                        "variable {name} is {st}-style; group variable takes an atom-style one (LAMMPS: Variable {name} for group is invalid style)"
                    ))
                    .word(name))
                }
            }
            let v = crate::input::variables::eval::compute_atom(sim, name)?;
            v.iter().map(|&x| x != 0.0).collect()
        }
        "molecule" | "include" => {
            // sable's atoms (atom_style sphere) carry no molecule IDs
            return Err(Diag::new(format!(
                "atom_style sphere has no molecule IDs (LAMMPS: Group {}molecule command requires atom attribute molecule)",
                if style == "include" { "include " } else { "" }
            ))
            .word(style));
        }
        "subtract" | "union" | "intersect" => return combine(sim, a, id, style),
        s if ["dynamic", "static"].contains(&s) => {
            return Err(Diag::new("sable does not support this group style yet").word(s))
        }
        _ => {
            return Err(a.unknown_keyword(
                1,
                &[
                    "region",
                    "type",
                    "id",
                    "variable",
                    "molecule",
                    "include",
                    "dynamic",
                    "static",
                    "delete",
                    "clear",
                    "empty",
                    "subtract",
                    "union",
                    "intersect",
                ],
            ))
        }
    };
    let bit = sim.groups.find_or_create(id)?;
    for (m, s) in sim.sys.atoms.mask.iter_mut().zip(&sel) {
        if *s {
            *m |= bit;
        }
    }
    report(sim, id, bit);
    Ok(())
}

/// LAMMPS's line after a group command: the atoms now in the group.
fn report(sim: &mut Sim, id: &str, bit: u32) {
    let n = sim.sys.atoms.mask.iter().filter(|&&m| m & bit != 0).count();
    sim.out.line(&format!("{n} atoms in group {id}"));
}

/// `group ID subtract|union|intersect G1 G2 ...` (LAMMPS `Group::assign`): the atoms of G1 less
/// those of any later group are added to ID, and then every atom of a later group leaves ID,
/// even one that was in it before (subtract, at least two groups); the atoms of any of the
/// groups (union, at least one) or of all of them (intersect, at least two) are added to ID.
fn combine(sim: &mut Sim, a: &Args, id: &str, style: &str) -> Result<()> {
    let least = if style == "union" { 1 } else { 2 };
    if a.len() < 2 + least {
        return Err(Diag::new(format!(
            "group {style} takes {least} group ID{} or more after the style",
            if least > 1 { "s" } else { "" }
        ))
        .word(style));
    }
    // the group is found or made first, as LAMMPS does (so it may be one of the list)
    let bit = sim.groups.find_or_create(id)?;
    let mut bits = Vec::with_capacity(a.len() - 2);
    for k in 2..a.len() {
        bits.push(sim.groups.require(a.word(k, "a group ID")?)?);
    }
    let mask = &mut sim.sys.atoms.mask;
    match style {
        "subtract" => {
            for m in mask.iter_mut() {
                if *m & bits[0] != 0 {
                    *m |= bit;
                }
            }
            for &other in &bits[1..] {
                for m in mask.iter_mut() {
                    if *m & other != 0 {
                        *m &= !bit;
                    }
                }
            }
        }
        "union" => {
            for m in mask.iter_mut() {
                if bits.iter().any(|&b| *m & b != 0) {
                    *m |= bit;
                }
            }
        }
        _ => {
            for m in mask.iter_mut() {
                if bits.iter().all(|&b| *m & b != 0) {
                    *m |= bit;
                }
            }
        }
    }
    report(sim, id, bit);
    Ok(())
}

#[cfg(test)]
mod tests {
    /// The group counts of `subtract`, `union` and `intersect` on ten atoms grouped by id, as
    /// LAMMPS's `Group::assign` makes them (counted by hand).
    #[test]
    fn subtract_union_intersect() {
        let deck = "units lj\natom_style sphere\nregion b block 0 10 0 1 0 1\ncreate_box 1 b\n\
                    lattice sc 1.0\ncreate_atoms 1 box\n\
                    group low id 1:5\ngroup even id 2:10:2\ngroup three id 3 6 9\n\
                    group a subtract all low\n\
                    group b subtract all low even\n\
                    group c union low three\n\
                    group d intersect low even\n\
                    group e intersect low even three\n\
                    group c2 id 10\ngroup c2 subtract all even\n";
        let (sim, r) = crate::run_deck_text("groups.in", deck);
        r.unwrap();
        let count = |g: &str| {
            let bit = sim.groups.require(g).unwrap();
            sim.sys.atoms.mask.iter().filter(|&&m| m & bit != 0).count()
        };
        assert_eq!(sim.sys.atoms.len(), 10);
        // 6..10
        assert_eq!(count("a"), 5);
        // 7, 9
        assert_eq!(count("b"), 2);
        // 1..5, 6, 9
        assert_eq!(count("c"), 7);
        // 2, 4
        assert_eq!(count("d"), 2);
        assert_eq!(count("e"), 0);
        // 10 was in c2 and is even: subtract takes it out (odd atoms 1,3,5,7,9 stay)
        assert_eq!(count("c2"), 5);
    }

    #[test]
    fn a_combination_needs_its_groups() {
        let deck = "units lj\natom_style sphere\nregion b block 0 2 0 1 0 1\ncreate_box 1 b\n\
                    group a subtract all\n";
        let (_, r) = crate::run_deck_text("groups.in", deck);
        let e = r.unwrap_err();
        assert!(e.message.contains("2 group IDs or more"), "{}", e.message);
        let deck = "units lj\natom_style sphere\nregion b block 0 2 0 1 0 1\ncreate_box 1 b\n\
                    group a union all nosuch\n";
        let (_, r) = crate::run_deck_text("groups.in", deck);
        let e = r.unwrap_err();
        assert_eq!(e.word.as_deref(), Some("nosuch"), "{}", e.message);
    }
}
