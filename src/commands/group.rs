//! `group` (doc `group.rst`): `region`, `type`, `id`, `molecule`, `variable`, `include
//! molecule`, `empty`, `delete`, `clear`, `subtract`, `union`, `intersect`, `dynamic`, `static`;
//! and the run's updates of the dynamic groups (LAMMPS `FixGroup`, [`update_dynamic`]).

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// Parse `a`, `a:b`, `a*b`, `*`, `a:b:c` as LAMMPS's id/type ranges.
fn int_range(s: &str) -> Option<(i64, i64, i64)> {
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
fn select_by(values: &[i64], a: &Args, k: usize, what: &str) -> Result<Vec<bool>> {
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
        let r = int_range(w).ok_or_else(|| {
            Diag::new(format!(
                "expected {what} values or ranges (n, a:b, a:b:step)"
            ))
            .word(w)
        })?;
        // LAMMPS: a step of 0 is "Illegal range increment value", a negative one a syntax error
        if r.2 < 1 {
            return Err(Diag::new(format!(
                "the step of a range must be a positive integer (LAMMPS: {})",
                if r.2 == 0 {
                    "Illegal range increment value".to_string()
                } else {
                    format!("Incorrect range string '{w}'")
                }
            ))
            .word(w));
        }
        ranges.push(r);
    }
    Ok(values
        .iter()
        .map(|&v| {
            ranges
                .iter()
                // (i128: a user's lo near i64::MIN cannot overflow the difference)
                .any(|&(lo, hi, st)| {
                    v >= lo && v <= hi && (v as i128 - lo as i128) % st as i128 == 0
                })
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
            select_by(&t, a, 2, "atom type")?
        }
        "id" => select_by(&sim.sys.atoms.tag.clone(), a, 2, "atom id")?,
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
            // molecule IDs exist with a fix property/atom mol (LAMMPS: atom attribute molecule)
            if style == "include" {
                a.count(3, 3, "ID include molecule")?;
                a.choice(
                    2,
                    "what to include (LAMMPS: Unknown group include keyword)",
                    &["molecule"],
                )?;
            }
            let Some(col) = crate::fix::property_atom::molecule_column(&*sim) else {
                return Err(Diag::new(format!(
                    "the atoms have no molecule IDs: define them with 'fix ID all property/atom mol' (LAMMPS: Group {}molecule command requires atom attribute molecule)",
                    if style == "include" { "include " } else { "" }
                ))
                .word(style));
            };
            let mol: Vec<i64> = match sim.sys.atoms.column(col) {
                Some(c) => c.data.iter().map(|&m| m as i64).collect(),
                None => vec![0; sim.sys.atoms.len()],
            };
            if style == "molecule" {
                select_by(&mol, a, 2, "molecule ID")?
            } else {
                // LAMMPS Group::add_molecules: every atom whose molecule ID is one of the
                // group's atoms'
                let bit = sim.groups.find_or_create(id)?;
                let ids: std::collections::HashSet<i64> = mol
                    .iter()
                    .zip(&sim.sys.atoms.mask)
                    .filter(|(_, &m)| m & bit != 0)
                    .map(|(&id, _)| id)
                    .collect();
                mol.iter().map(|m| ids.contains(m)).collect()
            }
        }
        "subtract" | "union" | "intersect" => return combine(sim, a, id, style),
        "dynamic" => return dynamic(sim, a, id),
        "static" => {
            // LAMMPS: the group keeps the atoms it has now, and its rule is dropped
            a.count(2, 2, "ID static (LAMMPS: Illegal group static command)")?;
            let bit = sim.groups.find_or_create(id)?;
            sim.groups.dynamic[bit.trailing_zeros() as usize] = None;
            report(sim, id, bit);
            return Ok(());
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

/// `group ID dynamic PARENT [region R] [var V] [property P] [every N]` (LAMMPS
/// `Group::assign` and the `FixGroup` it creates): the rule is kept and applied by the run
/// ([`update_dynamic`]); the group's atoms stay as they are until then, and nothing is
/// printed, as in LAMMPS.
fn dynamic(sim: &mut Sim, a: &Args, id: &str) -> Result<()> {
    if a.len() < 3 {
        return Err(Diag::new(
            "expected the parent group after 'dynamic' (LAMMPS: Illegal group command)",
        )
        .word("dynamic"));
    }
    let parent = a.word(2, "the parent group ID")?;
    if parent == id {
        return Err(Diag::new(
            "a dynamic group cannot be its own parent (LAMMPS: Group dynamic cannot reference itself)",
        )
        .word(parent));
    }
    sim.groups.require(parent)?;
    if id == "all" {
        return Err(Diag::new("group all cannot be made dynamic").word(id));
    }
    let mut rule = crate::group::Dynamic {
        parent: parent.to_string(),
        region: None,
        var: None,
        every: 1,
    };
    let mut k = 3;
    while k < a.len() {
        let kw = a.word(k, "a keyword (region, var, property, every)")?;
        if !["region", "var", "property", "every"].contains(&kw) {
            return Err(a.unknown_keyword(k, &["region", "var", "property", "every"]));
        }
        let w = a.word(k + 1, &format!("a value after '{kw}' (LAMMPS: Illegal group dynamic {kw} command: missing argument(s))"))?;
        match kw {
            "region" => {
                if !sim.regions.contains_key(w) {
                    return Err(Diag::new(format!(
                        "no region with this ID (LAMMPS: Region {w} for dynamic group {id} does not exist)"
                    ))
                    .word(w));
                }
                rule.region = Some(w.to_string());
            }
            "var" => {
                if !sim.vars.map.contains_key(w) {
                    return Err(Diag::new(format!(
                        "no variable with this name (LAMMPS: Variable '{w}' for dynamic group {id} does not exist)"
                    ))
                    .word(w));
                }
                rule.var = Some(w.to_string());
            }
            "property" => {
                // the custom per-atom vectors of fix property/atom (i_name, d_name), which
                // sable does not have: none exists
                return Err(Diag::new(format!(
                    "no custom per-atom vector with this name: sable's fix property/atom defines mol only (LAMMPS: Custom per-atom property vector {w} for dynamic group {id} does not exist)"
                ))
                .word(w));
            }
            _ => {
                let n = a.int(k + 1, "an integer number of steps after 'every'")?;
                if n <= 0 {
                    return Err(Diag::new(format!(
                        "expected a number of steps > 0 (LAMMPS: Illegal every value {n} for dynamic group {id})"
                    ))
                    .word(w));
                }
                rule.every = n;
            }
        }
        k += 2;
    }
    let bit = sim.groups.find_or_create(id)?;
    sim.groups.dynamic[bit.trailing_zeros() as usize] = Some(rule);
    Ok(())
}

/// The checks of a run's init on the dynamic groups (LAMMPS `FixGroup::init` and
/// `Modify::init`): the parent is static, the region and the atom-style variable exist, and
/// every fix of a dynamic group allows one ([`crate::fix::FixStyle::dynamic_group_allow`]).
pub(crate) fn check_dynamic(sim: &Sim) -> Result<()> {
    for (slot, rule) in sim.groups.dynamic.iter().enumerate() {
        let Some(rule) = rule else { continue };
        let name = sim.groups.names[slot].as_deref().unwrap_or("");
        let pbit = sim.groups.require(&rule.parent).map_err(|_| {
            Diag::new(format!(
                "the parent group {} of dynamic group {name} no longer exists",
                rule.parent
            ))
        })?;
        if sim.groups.is_dynamic(pbit) {
            return Err(Diag::new(format!(
                "the parent group {} of dynamic group {name} is dynamic itself (LAMMPS: Dynamic group parent group {} cannot be dynamic)",
                rule.parent, rule.parent
            )));
        }
        if let Some(r) = &rule.region {
            if !sim.regions.contains_key(r) {
                return Err(Diag::new(format!(
                    "region {r} of dynamic group {name} no longer exists (LAMMPS: Region {r} for dynamic group does not exist)"
                )));
            }
        }
        if let Some(v) = &rule.var {
            match sim.vars.map.get(v) {
                None => {
                    return Err(Diag::new(format!(
                        "variable {v} of dynamic group {name} no longer exists (LAMMPS: Variable '{v}' for dynamic group does not exist)"
                    )))
                }
                Some(var) if var.style() != "atom" => {
                    return Err(Diag::new(format!(
                        "variable {v} of dynamic group {name} is {}-style: a dynamic group takes an atom-style variable (LAMMPS: Variable for dynamic group is of incompatible style)",
                        var.style()
                    )))
                }
                Some(_) => {}
            }
        }
    }
    for f in sim.fixes.values() {
        if sim.groups.is_dynamic(f.groupbit) && !f.state.dynamic_group_allow() {
            return Err(Diag::new(format!(
                "fix {} {} acts on dynamic group {}, which it does not allow (LAMMPS: Fix {} does not allow use with a dynamic group)",
                f.id, f.style, f.group, f.style
            )));
        }
    }
    Ok(())
}

/// Apply the rules of the dynamic groups (LAMMPS `FixGroup::set_group`): all of them at a run's
/// setup (`setup`), else those whose `every` divides the step. The atom-style variable is
/// evaluated for all atoms, the region's motion brought to the step first.
pub(crate) fn update_dynamic(sim: &mut Sim, setup: bool) -> Result<()> {
    for slot in 0..sim.groups.dynamic.len() {
        let Some(rule) = sim.groups.dynamic[slot].clone() else {
            continue;
        };
        if !setup && sim.sys.step % rule.every != 0 {
            continue;
        }
        let bit = 1u32 << slot;
        let pbit = sim.groups.require(&rule.parent)?;
        let var = match &rule.var {
            Some(v) => Some(crate::input::variables::eval::compute_atom(sim, v)?),
            None => None,
        };
        let inside: Option<Vec<bool>> = match &rule.region {
            Some(r) => {
                sim.prematch_region(r)?;
                let reg = sim.region(r)?;
                Some(sim.sys.atoms.x.iter().map(|p| reg.contains(p)).collect())
            }
            None => None,
        };
        for (i, m) in sim.sys.atoms.mask.iter_mut().enumerate() {
            let member = *m & pbit != 0
                && inside.as_ref().is_none_or(|v| v[i])
                && var.as_ref().is_none_or(|v| v[i] != 0.0);
            if member {
                *m |= bit;
            } else {
                *m &= !bit;
            }
        }
    }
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
        let b = sim.groups.require(a.word(k, "a group ID")?)?;
        if sim.groups.is_dynamic(b) {
            return Err(Diag::new(format!(
                "group {style} takes static groups only: this one is dynamic (LAMMPS: {})",
                match style {
                    "subtract" => "Cannot subtract dynamic groups",
                    "union" => "Cannot union groups from a dynamic group",
                    _ => "Cannot intersect groups using a dynamic group",
                }
            ))
            .word(a.w[k].text.clone()));
        }
        bits.push(b);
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
