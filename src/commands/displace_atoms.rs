//! `displace_atoms` (doc `displace_atoms.rst`, LAMMPS `src/displace_atoms.cpp`): `move`,
//! `ramp`, `random`, `rotate`.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// `displace_atoms G move dx dy dz | ramp ddim dlo dhi dim clo chi | random dx dy dz seed |
/// rotate Px Py Pz Rx Ry Rz theta [units box|lattice]` (doc `displace_atoms.rst`, LAMMPS
/// `DisplaceAtoms`):
/// - `move`: each of dx dy dz a number or `v_name` (equal-style: one shift; atom-style: one per
///   atom), applied a dimension at a time as LAMMPS does, so that the variable for y sees the
///   atoms already moved in x;
/// - `ramp`: the shift along `ddim` goes from dlo to dhi as the coordinate along `dim` goes from
///   clo to chi, clamped outside;
/// - `random`: the generator is reset from each atom's position, then dx (2u - 1) per dimension;
/// - `rotate`: right-hand rule by theta degrees about the axis R through P, on the unwrapped
///   position (image flags reset to 0). Spins are not rotated (LAMMPS rotates only quaternions
///   and line angles, which spheres do not have);
///
/// then every atom is brought back into the periodic box (LAMMPS `Domain::remap`, any number of
/// box lengths).
pub fn displace_atoms(sim: &mut Sim, a: &Args) -> Result<()> {
    let bit = sim.groups.require(a.word(0, "a group ID")?)?;
    let style = a.choice(
        1,
        "move, ramp, random or rotate",
        &["move", "ramp", "random", "rotate"],
    )?;
    let (nargs, last) = match style {
        "move" => (5, "dz"),
        "ramp" => (8, "the high coordinate"),
        "random" => (6, "a random seed"),
        _ => (9, "the rotation angle in degrees"),
    };
    // a short command fails here, before any atom moves
    a.word(nargs - 1, last)?;
    let mut lattice_units = true;
    let mut k = nargs;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "units" => lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice",
            _ => return Err(a.unknown_keyword(k, &["units"])),
        }
        k += 2;
    }
    let s = if lattice_units {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    let dim_of = |i: usize| -> Result<usize> {
        Ok(match a.choice(i, "a dimension", &["x", "y", "z"])? {
            "x" => 0,
            "y" => 1,
            _ => 2,
        })
    };
    match style {
        "move" => {
            for dim in 0..3 {
                let w = a.word(2 + dim, "a displacement")?;
                if let Some(name) = w.strip_prefix("v_") {
                    use crate::input::variables::Var;
                    let per_atom = match sim.vars.map.get(name) {
                        Some(Var::Atom { .. } | Var::AtomFile { .. }) => true,
                        Some(Var::Equal { .. } | Var::Internal { .. }) => false,
                        Some(v) => {
                            return Err(Diag::new(format!(
                                "expected an equal- or atom-style variable, not {}-style",
                                v.style()
                            ))
                            .word(w))
                        }
                        None => return Err(Diag::new("no variable with this name").word(w)),
                    };
                    let shifts = if per_atom {
                        crate::input::variables::eval::compute_atom(sim, name)?
                    } else {
                        vec![
                            crate::input::variables::eval::compute_equal(sim, name)?;
                            sim.sys.atoms.len()
                        ]
                    };
                    let at = &mut sim.sys.atoms;
                    for (i, dx) in shifts.iter().enumerate().take(at.len()) {
                        if at.mask[i] & bit != 0 {
                            at.x[i][dim] += s[dim] * dx;
                        }
                    }
                } else {
                    let delta = s[dim] * a.f64(2 + dim, "a displacement")?;
                    let at = &mut sim.sys.atoms;
                    for i in 0..at.len() {
                        if at.mask[i] & bit != 0 {
                            at.x[i][dim] += delta;
                        }
                    }
                }
            }
        }
        "ramp" => {
            let ddim = dim_of(2)?;
            let (dlo, dhi) = (
                s[ddim] * a.f64(3, "the low displacement")?,
                s[ddim] * a.f64(4, "the high displacement")?,
            );
            let cdim = dim_of(5)?;
            let (clo, chi) = (
                s[cdim] * a.f64(6, "the low coordinate")?,
                s[cdim] * a.f64(7, "the high coordinate")?,
            );
            let at = &mut sim.sys.atoms;
            for i in 0..at.len() {
                if at.mask[i] & bit != 0 {
                    // LAMMPS's MAX(f, 0) then MIN(f, 1), written as its macros are (a NaN
                    // fraction, when clo = chi, becomes 0)
                    let f = (at.x[i][cdim] - clo) / (chi - clo);
                    let f = if f > 0.0 { f } else { 0.0 };
                    let f = if f < 1.0 { f } else { 1.0 };
                    at.x[i][ddim] += dlo + f * (dhi - dlo);
                }
            }
        }
        "random" => {
            let mut del = [0.0; 3];
            for (dim, v) in del.iter_mut().enumerate() {
                *v = s[dim] * a.f64(2 + dim, "a displacement")?;
            }
            let seed = a.int_range(5, 1, i32::MAX as i64, "a positive random seed")?;
            let mut r = crate::random::park::RanPark::new(seed as i32).map_err(Diag::new)?;
            let at = &mut sim.sys.atoms;
            for i in 0..at.len() {
                if at.mask[i] & bit != 0 {
                    let x = at.x[i];
                    r.reset_coord(seed as i32, [x.x, x.y, x.z]);
                    at.x[i].x += del[0] * 2.0 * (r.uniform() - 0.5);
                    at.x[i].y += del[1] * 2.0 * (r.uniform() - 0.5);
                    at.x[i].z += del[2] * 2.0 * (r.uniform() - 0.5);
                }
            }
        }
        _ => {
            let mut p = [0.0; 3];
            let mut axis = [0.0; 3];
            for d in 0..3 {
                p[d] = s[d] * a.f64(2 + d, "a coordinate of the rotation point")?;
                axis[d] = a.f64(5 + d, "a component of the rotation axis")?;
            }
            let theta = a.f64(8, "the rotation angle in degrees")?;
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 || !len.is_finite() {
                return Err(Diag::new("the rotation axis has zero length").word(a.word(5, "")?));
            }
            let r = [axis[0] / len, axis[1] / len, axis[2] / len];
            let angle = std::f64::consts::PI / 180.0 * theta;
            let (cosine, sine) = (angle.cos(), angle.sin());
            let d = sim.domain()?.clone();
            let at = &mut sim.sys.atoms;
            for i in 0..at.len() {
                if at.mask[i] & bit == 0 {
                    continue;
                }
                // X = P + C + A cos(theta) + B sin(theta): C the projection of X - P on R,
                // A the rest, B = R x A (the comment block of LAMMPS's rotate)
                let x = d.unmap(&at.x[i], &at.image[i]);
                at.image[i] = [0; 3];
                let dv = [x.x - p[0], x.y - p[1], x.z - p[2]];
                let ddotr = dv[0] * r[0] + dv[1] * r[1] + dv[2] * r[2];
                let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
                let av = [dv[0] - c[0], dv[1] - c[1], dv[2] - c[2]];
                let b = [
                    r[1] * av[2] - r[2] * av[1],
                    r[2] * av[0] - r[0] * av[2],
                    r[0] * av[1] - r[1] * av[0],
                ];
                for k in 0..3 {
                    at.x[i][k] = p[k] + c[k] + (av[k] * cosine + b[k] * sine);
                }
            }
        }
    }
    let d = sim.domain()?.clone();
    for i in 0..sim.sys.atoms.len() {
        let (x, im) = (&mut sim.sys.atoms.x[i], &mut sim.sys.atoms.image[i]);
        d.remap(x, im);
    }
    Ok(())
}
