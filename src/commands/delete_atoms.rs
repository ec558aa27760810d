//! `delete_atoms` (doc `delete_atoms.rst`, LAMMPS `src/delete_atoms.cpp`): `group`, `region`,
//! `overlap`, `random`, `variable` and the 2013 `porosity`.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// LAMMPS's order after deleting atoms (`DeleteAtoms`: each deleted atom's slot takes the last
/// atom): the surviving atoms' old indices in their new order.
fn lammps_delete_order(dead: &[bool]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..dead.len()).collect();
    let (mut i, mut n) = (0, dead.len());
    while i < n {
        if dead[idx[i]] {
            idx[i] = idx[n - 1];
            n -= 1;
        } else {
            i += 1;
        }
    }
    idx.truncate(n);
    idx
}

/// The LAMMPS 2025 form of the 2013 `delete_atoms porosity REGION FRACTION SEED [keywords]`
/// (2025 removed it): `delete_atoms random fraction FRACTION no all REGION SEED`, the same draws
/// (one per atom of the region, in atom order, from `RanMars(seed)`). Shared by the handler's
/// one-line note and `sable translate`.
pub(crate) fn modern_porosity(a: &Args) -> Result<String> {
    let rid = a.word(1, "a region ID")?;
    let fraction = a.word(2, "the fraction of atoms to delete")?;
    a.f64(2, "the fraction of atoms to delete")?;
    let seed = a.word(3, "a random seed")?;
    a.int_range(3, 1, 900_000_000, "a random seed (1 to 900000000)")?;
    let rest = a.from(4).joined();
    Ok(format!(
        "delete_atoms random fraction {fraction} no all {rid} {seed}{}{rest}",
        if rest.is_empty() { "" } else { " " }
    ))
}

/// `delete_atoms random fraction F yes|no | count N yes|no  G  R|NULL  SEED` (doc
/// `delete_atoms.rst`, LAMMPS `DeleteAtoms::delete_random`): the eligible atoms are those of
/// group G inside region R. `fraction F no` draws once per eligible atom (deleted when u <= F);
/// `fraction F yes` deletes exactly floor(F n) of them and `count N` exactly N (more than n:
/// a warning, or with `yes` an error), chosen by LAMMPS's `select_subset`, so that the same seed
/// deletes the same atoms.
fn delete_random(sim: &mut Sim, a: &Args) -> Result<Vec<bool>> {
    let style = a.choice(1, "fraction or count", &["fraction", "count"])?;
    let (fraction, count, flag) = if style == "fraction" {
        let f = a.f64(2, "a fraction from 0 to 1")?;
        if !(0.0..=1.0).contains(&f) {
            return Err(Diag::new("expected a fraction from 0 to 1").word(a.word(2, "a fraction")?));
        }
        (f, 0, a.yes_no(3, "exact")?)
    } else {
        let n = a.int_range(2, 0, i64::MAX, "a number of atoms (0 or more)")?;
        (0.0, n as u64, a.yes_no(3, "error")?)
    };
    let bit = sim.groups.require(a.word(4, "a group ID")?)?;
    let rid = a.word(5, "a region ID or NULL")?;
    let seed = a.int_range(6, 1, 900_000_000, "a random seed (1 to 900000000)")?;
    let region = if rid == "NULL" {
        None
    } else {
        sim.region(rid)?;
        sim.prematch_region(rid)?;
        Some(sim.region(rid)?)
    };
    let mut rng = crate::random::mars::RanMars::new(seed as i32).map_err(Diag::new)?;
    let at = &sim.sys.atoms;
    let eligible: Vec<bool> = (0..at.len())
        .map(|i| at.mask[i] & bit != 0 && region.is_none_or(|r| r.contains(&at.x[i])))
        .collect();
    if style == "fraction" && !flag {
        return Ok(eligible
            .iter()
            .map(|&e| e && rng.uniform() <= fraction)
            .collect());
    }
    let n = eligible.iter().filter(|&&e| e).count();
    let target = if style == "fraction" {
        (fraction * n as f64) as usize
    } else if count > n as u64 {
        let msg = format!("delete_atoms count of {count} exceeds the number of eligible atoms {n}");
        if flag {
            return Err(Diag::new(msg).word(a.word(2, "")?));
        }
        sim.warn(&msg);
        n
    } else {
        count as usize
    };
    let mut chosen = rng.select_subset(target, n).into_iter();
    Ok(eligible
        .iter()
        .map(|&e| e && chosen.next().unwrap_or(false))
        .collect())
}

/// `delete_atoms group G | region R | overlap CUT G1 G2 [compress yes|no]` (doc
/// `delete_atoms.rst`, LAMMPS `DeleteAtoms`): the atoms go in LAMMPS's order (a deleted atom's
/// slot takes the last atom); with `compress yes` (the default) the IDs become 1..N in that
/// order, as LAMMPS's `tag_extend`. Renumbered IDs no longer match the contact history, which
/// is cleared (LAMMPS would look the old IDs up).
pub fn delete_atoms(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.choice(
        0,
        "group, region, overlap, random or variable",
        &[
            "group", "region", "overlap", "random", "variable", "porosity",
        ],
    )?;
    let n0 = sim.sys.atoms.len();
    let mut n = n0;
    let (dead, mut k): (Vec<bool>, usize) = match style {
        "group" => {
            let b = sim.groups.require(a.word(1, "a group ID")?)?;
            (sim.sys.atoms.mask.iter().map(|m| m & b != 0).collect(), 2)
        }
        "region" => {
            let rid = a.word(1, "a region ID")?;
            sim.region(rid)?;
            sim.prematch_region(rid)?;
            let r = sim.region(rid)?;
            (sim.sys.atoms.x.iter().map(|p| r.contains(p)).collect(), 2)
        }
        "overlap" => {
            let cut = a.positive(1, "the cutoff distance")?;
            let b1 = sim
                .groups
                .require(a.word(2, "the group of atoms to delete")?)?;
            let b2 = sim
                .groups
                .require(a.word(3, "the group of atoms to test against")?)?;
            let d = sim.domain()?.clone();
            // LAMMPS sets up the system first (pbc, then exchange): an atom outside a fixed
            // face is lost there, its slot taken by the last atom, and counts as deleted
            d.pbc(&mut sim.sys.atoms);
            if let Some(keep) = d.keep_mask(&sim.sys.atoms) {
                let lost: Vec<bool> = keep.iter().map(|k| !k).collect();
                let order = lammps_delete_order(&lost);
                sim.warn(&format!(
                    "delete_atoms overlap: {} atoms outside the fixed box faces are lost (as LAMMPS loses them)",
                    n - order.len()
                ));
                sim.sys.atoms.permute(&order);
                n = sim.sys.atoms.len();
            }
            // LAMMPS `delete_overlap`, over a full neighbor list in atom order: atom i of
            // group 1 goes if an atom j of group 2 is closer than the cutoff and, when j is an
            // atom of the box, j has not gone already; when the pair is close only across a
            // periodic side (j a ghost image in LAMMPS), i stays if it is also in group 2, j in
            // group 1 and i's ID is the larger. The distance is taken from the lower ID to the
            // higher, as LAMMPS takes it. Whether i goes depends only on which j qualify, not
            // on their order, so the candidates j come from a cell list (every pair within a
            // cutoff padded by 1e-9, the exact test below decides).
            let at = &sim.sys.atoms;
            let mut dead = vec![false; n];
            let cutsq = cut * cut;
            let mut near: Vec<Vec<usize>> = vec![Vec::new(); n];
            crate::compute::cells::for_each_pair_within(
                &d,
                &at.x,
                cut * (1.0 + 1e-9),
                |i, j, _| {
                    near[i].push(j);
                    near[j].push(i);
                },
            );
            let rsq = |i: usize, j: usize, image: bool| {
                let (a, b) = if at.tag[i] < at.tag[j] {
                    (i, j)
                } else {
                    (j, i)
                };
                let mut del = at.x[a] - at.x[b];
                if image {
                    d.minimum_image(&mut del);
                }
                del.x * del.x + del.y * del.y + del.z * del.z
            };
            for i in 0..n {
                if at.mask[i] & b1 == 0 {
                    continue;
                }
                for &j in &near[i] {
                    if at.mask[j] & b2 == 0 {
                        continue;
                    }
                    let owned = rsq(i, j, false) < cutsq;
                    if !owned && rsq(i, j, true) >= cutsq {
                        continue;
                    }
                    if owned {
                        if dead[j] {
                            continue;
                        }
                    } else if at.mask[i] & b2 != 0 && at.mask[j] & b1 != 0 && at.tag[i] > at.tag[j]
                    {
                        continue;
                    }
                    dead[i] = true;
                    break;
                }
            }
            (dead, 4)
        }
        "random" => (delete_random(sim, a)?, 7),
        "porosity" => {
            let modern = modern_porosity(a)?;
            sim.note_once(&format!(
                "legacy 'delete_atoms {}' means '{modern}' in LAMMPS 2025",
                a.joined()
            ));
            let rid = a.word(1, "a region ID")?;
            sim.region(rid)?;
            sim.prematch_region(rid)?;
            let r = sim.region(rid)?;
            let fraction = a.f64(2, "the fraction of atoms to delete")?;
            let seed = a.int_range(3, 1, 900_000_000, "a random seed (1 to 900000000)")?;
            let mut rng = crate::random::mars::RanMars::new(seed as i32).map_err(Diag::new)?;
            // LAMMPS 2013 delete_porosity: a draw for each atom in the region, in atom order
            let dead = sim
                .sys
                .atoms
                .x
                .iter()
                .map(|p| r.contains(p) && rng.uniform() <= fraction)
                .collect();
            (dead, 4)
        }
        "variable" => {
            let w = a.word(1, "an atom-style variable name")?;
            if !sim
                .vars
                .map
                .get(w)
                .is_some_and(crate::input::variables::Var::is_per_atom)
            {
                return Err(Diag::new("expected the name of an atom-style variable").word(w));
            }
            let v = crate::input::variables::eval::compute_atom(sim, w)?;
            (v.iter().map(|&f| f != 0.0).collect(), 2)
        }
        _ => unreachable!("delete_atoms styles are checked by choice above"),
    };
    let mut compress = true;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "compress" => compress = a.yes_no(k + 1, "compress")?,
            w @ ("bond" | "mol") => {
                return Err(Diag::new("sable has no bonds or molecules").word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["compress"])),
        }
        k += 2;
    }
    let order = lammps_delete_order(&dead);
    let ndel = n0 - order.len();
    sim.sys.atoms.permute(&order);
    if compress {
        for (i, t) in sim.sys.atoms.tag.iter_mut().enumerate() {
            *t = i as i64 + 1;
        }
        if ndel > 0 {
            sim.sys.neigh = Default::default();
            sim.sys.neigh_lub = Default::default();
        }
    }
    sim.sys.natoms = sim.sys.atoms.len() as u64;
    sim.out.line(&format!(
        "Deleted {ndel} atoms, new total = {}",
        sim.sys.atoms.len()
    ));
    Ok(())
}
