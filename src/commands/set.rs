//! `set` (doc `set.rst`, LAMMPS `src/set.cpp`): per-atom values of the atoms an atom, type,
//! group or region selects.

use crate::atoms::V3;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// LAMMPS `utils::bounds` for `set atom` and `set type`: `n`, `*`, `*n`, `n*`, `m*n`, from 1;
/// atom IDs have no upper bound (LAMMPS's is the largest tag it can hold), types end at
/// `max`. The colon ranges of `group` (`a:b`) are refused, as LAMMPS refuses them.
fn bounds(w: &str, max: i64, style: &str) -> Result<(i64, i64)> {
    let what = if style == "atom" {
        "atom ID"
    } else {
        "atom type"
    };
    let invalid = || {
        let hint = if w.contains(':') {
            format!(
                ": set takes '*' ranges, not group's colons: write {}",
                w.split(':').take(2).collect::<Vec<_>>().join("*")
            )
        } else {
            String::new()
        };
        Diag::new(format!(
            "expected an {what} or a range (n, *, *n, n*, m*n; from 1){hint} (LAMMPS: Invalid range string: {w})"
        ))
        .word(w)
    };
    let num = |t: &str| {
        t.parse::<i64>()
            .ok()
            .filter(|&v| v >= 1)
            .ok_or_else(invalid)
    };
    let (lo, hi) = match w.split_once('*') {
        Some((x, y)) => (
            if x.is_empty() { 1 } else { num(x)? },
            if y.is_empty() { max.max(1) } else { num(y)? },
        ),
        None => {
            let v = num(w)?;
            (v, v)
        }
    };
    let limit = if style == "atom" { i64::MAX } else { max };
    if lo > hi || hi > limit {
        return Err(Diag::new(format!(
            "the range is empty or past the last {what} (LAMMPS: Numeric index {} is out of bounds (1-{}))",
            if hi > limit { hi } else { lo },
            if hi > limit { limit } else { hi }
        ))
        .word(w));
    }
    Ok((lo, hi))
}

pub fn set(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.choice(
        0,
        "what to set (atom, type, group, region)",
        &["atom", "type", "group", "region"],
    )?;
    let id = a.word(1, "an ID or range")?;
    let n = sim.sys.atoms.len();
    let sel: Vec<bool> = match style {
        "group" => {
            let b = sim.groups.require(id)?;
            sim.sys.atoms.mask.iter().map(|m| m & b != 0).collect()
        }
        "region" => {
            sim.region(id)?;
            sim.prematch_region(id)?;
            let r = sim.region(id)?;
            sim.sys.atoms.x.iter().map(|p| r.contains(p)).collect()
        }
        "atom" | "type" => {
            let max = if style == "atom" {
                sim.sys.atoms.max_tag()
            } else {
                sim.ntypes as i64
            };
            let (lo, hi) = bounds(id, max, style)?;
            (0..n)
                .map(|i| {
                    let v = if style == "atom" {
                        sim.sys.atoms.tag[i]
                    } else {
                        sim.sys.atoms.type_[i] as i64
                    };
                    v >= lo && v <= hi
                })
                .collect()
        }
        _ => unreachable!(),
    };
    sim.out.line("Setting atom values ...");
    let mut k = 2;
    if !a.has(k) {
        return Err(Diag::new("expected a keyword and value(s) to set"));
    }
    let count = sel.iter().filter(|&&s| s).count();
    while k < a.len() {
        let kw = a.word(k, "a keyword")?;
        // LAMMPS Set::varparse: a value written v_name is an atom-style variable, evaluated
        // for every atom before the keyword sets anything
        let nvals = match kw {
            "diameter" | "density" | "mass" | "vx" | "vy" | "vz" | "x" | "y" | "z" | "type"
            | "mol" => 1,
            "omega" => 3,
            _ => 0,
        };
        let mut vars: [Option<Vec<f64>>; 3] = [None, None, None];
        for (j, slot) in vars.iter_mut().enumerate().take(nvals) {
            if let Some(name) = a.get(k + 1 + j).and_then(|w| w.strip_prefix("v_")) {
                let w = a.word(k + 1 + j, "a value")?;
                if !sim
                    .vars
                    .map
                    .get(name)
                    .is_some_and(crate::input::variables::Var::is_per_atom)
                {
                    return Err(Diag::new(
                        "set takes a number or v_name of an atom-style variable here",
                    )
                    .word(w));
                }
                *slot = Some(crate::input::variables::eval::compute_atom(sim, name)?);
            }
        }
        // the value of argument j for atom i: the variable's, or the number written
        let num = |j: usize, what: &str| -> Result<Option<f64>> {
            if vars[j].is_some() {
                return Ok(None);
            }
            a.f64(k + 1 + j, what).map(Some)
        };
        let pick = |j: usize, c: Option<f64>, i: usize| -> f64 {
            c.unwrap_or_else(|| vars[j].as_ref().map_or(0.0, |v| v[i]))
        };
        let molcol = crate::fix::property_atom::molecule_column(&*sim);
        let at = &mut sim.sys.atoms;
        // LAMMPS counts the atoms changed for the type/* keywords, the atoms selected otherwise
        let mut made = count;
        match kw {
            "mol" => {
                // molecule IDs, kept by fix property/atom mol (LAMMPS: atom->molecule)
                let Some(col) = molcol else {
                    return Err(Diag::new(
                        "the atoms have no molecule IDs: define them with 'fix ID all property/atom mol' first (LAMMPS: Cannot set attribute mol for atom style sphere)",
                    )
                    .word(kw));
                };
                let m0 = if vars[0].is_some() {
                    None
                } else {
                    Some(a.int_min(k + 1, 0, "a molecule ID (0 or more)")? as f64)
                };
                let sel_i: Vec<usize> = (0..n).filter(|&i| sel[i]).collect();
                let vals: Vec<f64> = sel_i.iter().map(|&i| pick(0, m0, i).trunc()).collect();
                if let Some(c) = at.column_mut(col) {
                    for (&i, v) in sel_i.iter().zip(vals) {
                        c.data[i] = v;
                    }
                }
                k += 2;
            }
            "diameter" => {
                let d = num(0, "the diameter")?;
                for i in (0..n).filter(|&i| sel[i]) {
                    let v = pick(0, d, i);
                    if v.is_nan() || v < 0.0 {
                        return Err(Diag::new(format!(
                            "diameter {v} for atom {} (LAMMPS: Invalid diameter in set command)",
                            at.tag[i]
                        ))
                        .word(a.w[k + 1].text.clone()));
                    }
                    at.radius[i] = 0.5 * v;
                }
                k += 2;
            }
            "density" | "density/disc" => {
                if kw == "density/disc" {
                    return Err(Diag::new("density/disc is for 2d simulations").word(kw));
                }
                let rho0 = num(0, "the density")?;
                if rho0.is_some() {
                    a.positive(k + 1, "the density")?;
                }
                for i in (0..n).filter(|&i| sel[i]) {
                    let rho = pick(0, rho0, i);
                    if rho.is_nan() || rho <= 0.0 {
                        return Err(Diag::new(format!(
                            "density {rho} for atom {} (LAMMPS: Invalid density in set command)",
                            at.tag[i]
                        ))
                        .word(a.w[k + 1].text.clone()));
                    }
                    let r = at.radius[i];
                    // LAMMPS Set: finite-size sphere: mass = 4 pi/3 r^3 rho; point: mass = rho
                    at.rmass[i] = if r > 0.0 {
                        4.0 * std::f64::consts::PI / 3.0 * r * r * r * rho
                    } else {
                        rho
                    };
                }
                k += 2;
            }
            "mass" => {
                let m0 = num(0, "the mass")?;
                if m0.is_some() {
                    a.positive(k + 1, "the mass")?;
                }
                for i in (0..n).filter(|&i| sel[i]) {
                    let m = pick(0, m0, i);
                    if m.is_nan() || m <= 0.0 {
                        return Err(Diag::new(format!(
                            "mass {m} for atom {} (LAMMPS: Invalid mass in set command)",
                            at.tag[i]
                        ))
                        .word(a.w[k + 1].text.clone()));
                    }
                    at.rmass[i] = m;
                }
                k += 2;
            }
            "omega" => {
                let w = [num(0, "omega x")?, num(1, "omega y")?, num(2, "omega z")?];
                for i in (0..n).filter(|&i| sel[i]) {
                    at.omega[i] = V3::new(pick(0, w[0], i), pick(1, w[1], i), pick(2, w[2], i));
                }
                k += 4;
            }
            "vx" | "vy" | "vz" | "x" | "y" | "z" => {
                let v0 = num(0, kw)?;
                let c = ["x", "y", "z"]
                    .iter()
                    .position(|s| kw.ends_with(s))
                    .unwrap();
                for i in (0..n).filter(|&i| sel[i]) {
                    let v = pick(0, v0, i);
                    if kw.starts_with('v') {
                        at.v[i][c] = v;
                    } else {
                        at.x[i][c] = v;
                    }
                }
                k += 2;
            }
            "type" => {
                let t0 = if vars[0].is_some() {
                    None
                } else {
                    Some(a.int(k + 1, "an atom type")? as f64)
                };
                for i in (0..n).filter(|&i| sel[i]) {
                    // LAMMPS: a variable's value truncated to an integer type
                    let t = pick(0, t0, i) as i64;
                    if t < 1 || t as usize > sim.ntypes {
                        return Err(Diag::new(format!(
                            "expected an atom type in 1..{}, found {t} (LAMMPS: Invalid value in set command)",
                            sim.ntypes
                        ))
                        .word(a.w[k + 1].text.clone()));
                    }
                    at.type_[i] = t as i32;
                }
                k += 2;
            }
            "type/ratio" | "type/subset" => {
                // LAMMPS Set: exactly floor(fraction x eligible) or N of the selected atoms
                // take the type, chosen by RanMars(seed) select_subset in atom order
                let t = a.int_range(k + 1, 1, sim.ntypes as i64, "an atom type")?;
                let target = if kw == "type/ratio" {
                    let f = a.f64(k + 2, "the fraction")?;
                    if !(0.0..=1.0).contains(&f) {
                        return Err(
                            Diag::new("expected a fraction in 0..1").word(a.w[k + 2].text.clone())
                        );
                    }
                    (f * count as f64) as usize
                } else {
                    let m = a.int_min(k + 2, 0, "the number of atoms")? as usize;
                    if m > count {
                        return Err(Diag::new(format!(
                            "type/subset {m} is more than the {count} atoms selected (LAMMPS: Set type/subset value exceeds eligible atoms)"
                        ))
                        .word(a.w[k + 2].text.clone()));
                    }
                    m
                };
                let seed = a.int_range(k + 3, 1, 900_000_000, "a random seed (1 to 900000000)")?;
                let mut r = crate::random::mars::RanMars::new(seed as i32).map_err(Diag::new)?;
                let mut flag = r.select_subset(target, count).into_iter();
                made = 0;
                for i in (0..n).filter(|&i| sel[i]) {
                    if flag.next().unwrap_or(false) {
                        at.type_[i] = t as i32;
                        made += 1;
                    }
                }
                k += 4;
            }
            "type/fraction" => {
                // LAMMPS Set: the generator reset from each selected atom's position, the atom
                // takes the type when its draw is below the fraction
                let t = a.int_range(k + 1, 1, sim.ntypes as i64, "an atom type")?;
                let frac = a.f64(k + 2, "the fraction")?;
                if !(0.0..=1.0).contains(&frac) {
                    return Err(
                        Diag::new("expected a fraction in 0..1").word(a.w[k + 2].text.clone())
                    );
                }
                let seed = a.int_range(k + 3, 1, i32::MAX as i64, "a positive random seed")?;
                let mut r = crate::random::park::RanPark::new(1).map_err(Diag::new)?;
                made = 0;
                for i in (0..n).filter(|&i| sel[i]) {
                    let x = at.x[i];
                    r.reset_coord(seed as i32, [x.x, x.y, x.z]);
                    if r.uniform() >= frac {
                        continue;
                    }
                    at.type_[i] = t as i32;
                    made += 1;
                }
                k += 4;
            }
            "image" => {
                let im = [
                    a.int(k + 1, "image x")?,
                    a.int(k + 2, "image y")?,
                    a.int(k + 3, "image z")?,
                ];
                for i in (0..n).filter(|&i| sel[i]) {
                    at.image[i] = [im[0] as i32, im[1] as i32, im[2] as i32];
                }
                k += 4;
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &[
                        "mol",
                        "diameter",
                        "density",
                        "mass",
                        "omega",
                        "vx",
                        "vy",
                        "vz",
                        "x",
                        "y",
                        "z",
                        "type",
                        "type/fraction",
                        "type/ratio",
                        "type/subset",
                        "image",
                    ],
                ))
            }
        }
        sim.out.line(&format!("  {made} settings made for {kw}"));
    }
    Ok(())
}
