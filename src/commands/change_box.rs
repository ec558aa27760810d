//! `change_box` (doc `change_box.rst`, LAMMPS `src/change_box.cpp`): the box's size and faces
//! changed by a sequence of operations, applied in the order given.

use crate::domain::{parse_boundary_word, Bound, Domain};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// One operation of the sequence (LAMMPS `ChangeBox::Operation`).
#[derive(Clone, Debug, PartialEq)]
enum Op {
    /// `x|y|z final lo hi`, `delta dlo dhi`, `scale f`; `volume` after it names the one or two
    /// dimensions that keep the volume (LAMMPS `vdim1`, `vdim2`)
    Xyz {
        dim: usize,
        how: Flavor,
        vdim: Vec<usize>,
    },
    /// `boundary x y z`
    Boundary(crate::domain::Boundary),
    /// `ortho`: the box is orthogonal already; only LAMMPS's checks remain
    Ortho,
    /// `set`: the box saved for a later `remap`
    Set,
    /// `remap`: the group's atoms from the saved box to the current one
    Remap,
}

#[derive(Clone, Debug, PartialEq)]
enum Flavor {
    Final(f64, f64),
    Delta(f64, f64),
    Scale(f64),
}

/// What `remap` maps from (LAMMPS `ChangeBox::save_box_state`: `boxlo` and `h_inv`).
struct Saved {
    boxlo: [f64; 3],
    h_inv: [f64; 3],
}

fn save(d: &Domain) -> Saved {
    let p = d.prd();
    Saved {
        boxlo: d.boxlo,
        h_inv: [1.0 / p.x, 1.0 / p.y, 1.0 / p.z],
    }
}

/// LAMMPS `Domain::print_box`: the bounds with 8 significant digits.
fn box_line(d: &Domain, prefix: &str) -> String {
    let mut line = format!("{prefix}orthogonal box = (");
    for (k, v) in d.boxlo.iter().chain(d.boxhi.iter()).enumerate() {
        if k == 3 {
            line.push_str(") to (");
        } else if k > 0 {
            line.push(' ');
        }
        crate::printf::push_g(&mut line, *v, 8);
    }
    line.push(')');
    line
}

/// LAMMPS `Domain::set_initial_box()` (no expansion) after a change: the bounds checked, the
/// shrink-wrap margins made 1e-4 of the new lengths, and the minimum of an `m` face made the
/// face as it is now (measured on LAMMPS 22 Jul 2025: an m face keeps the box of the last
/// change, tests/live/change_box.in).
fn set_initial_box(d: &mut Domain, a: &Args, k: usize) -> Result<()> {
    for dim in 0..3 {
        if d.boxlo[dim] >= d.boxhi[dim] {
            return Err(Diag::new(format!(
                "this operation leaves the box with {} lo {} >= hi {} (LAMMPS: Box bounds are invalid or missing)",
                ["x", "y", "z"][dim],
                d.boxlo[dim],
                d.boxhi[dim]
            ))
            .word(a.w[k].text.clone()));
        }
        d.small[dim] = 1.0e-4 * (d.boxhi[dim] - d.boxlo[dim]);
        if d.boundary[dim][0] == Bound::ShrinkMin {
            d.minlo[dim] = d.boxlo[dim];
        }
        if d.boundary[dim][1] == Bound::ShrinkMin {
            d.minhi[dim] = d.boxhi[dim];
        }
    }
    Ok(())
}

/// LAMMPS `ChangeBox::volume_preserve`: the lengths of `dims` scaled about their middles so that
/// the volume is `oldvol` again (both by the square root of the factor when there are two).
fn volume_preserve(d: &mut Domain, dims: &[usize], oldvol: f64) {
    // (in 2d the area, as the old volume is)
    let mut newvol = d.boxhi[0] - d.boxlo[0];
    newvol *= d.boxhi[1] - d.boxlo[1];
    if d.dimension == 3 {
        newvol *= d.boxhi[2] - d.boxlo[2];
    }
    let scale = oldvol / newvol;
    let f = if dims.len() == 1 { scale } else { scale.sqrt() };
    for &k in dims {
        let mid = 0.5 * (d.boxlo[k] + d.boxhi[k]);
        let delta = d.boxlo[k] - mid;
        d.boxlo[k] = mid + f * delta;
        let delta = d.boxhi[k] - mid;
        d.boxhi[k] = mid + f * delta;
    }
}

/// Parse the operations from word 1 on; returns them with the index of each one's first word,
/// and the index of the first word after them (the keywords).
fn parse_ops(sim: &Sim, a: &Args) -> Result<(Vec<(Op, usize)>, usize)> {
    let mut ops: Vec<(Op, usize)> = Vec::new();
    let mut k = 1;
    let dims = ["x", "y", "z"];
    while k < a.len() {
        let w = a.w[k].text.as_str();
        match w {
            "x" | "y" | "z" => {
                let dim = dims.iter().position(|&d| d == w).unwrap_or(0);
                if sim.dimension == 2 && dim == 2 {
                    return Err(Diag::new(
                        "a 2d box has no z to change (LAMMPS: Cannot change_box in z dimension for 2d simulation)",
                    )
                    .word(w));
                }
                let style = a.word(k + 1, &format!("a style for {w}: final, delta, scale or volume"))?;
                let how = match style {
                    "final" => Flavor::Final(
                        a.f64(k + 2, &format!("the final {w}lo"))?,
                        a.f64(k + 3, &format!("the final {w}hi"))?,
                    ),
                    "delta" => Flavor::Delta(
                        a.f64(k + 2, &format!("the change of {w}lo"))?,
                        a.f64(k + 3, &format!("the change of {w}hi"))?,
                    ),
                    "scale" => Flavor::Scale(a.f64(k + 2, &format!("the factor of the {w} length"))?),
                    "volume" => {
                        // the volume keeps what the operation before it changed (LAMMPS:
                        // Change_box volume used incorrectly)
                        let prev = ops.last_mut().and_then(|(op, _)| match op {
                            Op::Xyz { dim: pd, vdim, .. } if *pd != dim && vdim.len() < 2 => {
                                Some(vdim)
                            }
                            _ => None,
                        });
                        let Some(vdim) = prev else {
                            return Err(Diag::new(format!(
                                "'{w} volume' keeps the volume the x, y or z operation just before it changed, of another dimension, and at most two dimensions follow one (LAMMPS: Change_box volume used incorrectly)"
                            ))
                            .word(format!("{w} volume")));
                        };
                        vdim.push(dim);
                        k += 2;
                        continue;
                    }
                    _ => {
                        return Err(Diag::new(format!(
                            "expected final, delta, scale or volume after {w} (LAMMPS: Unknown change_box {w} argument: {style})"
                        ))
                        .word(style))
                    }
                };
                let n = if matches!(how, Flavor::Scale(_)) { 3 } else { 4 };
                ops.push((
                    Op::Xyz {
                        dim,
                        how,
                        vdim: Vec::new(),
                    },
                    k,
                ));
                k += n;
            }
            "xy" | "xz" | "yz" => {
                return Err(Diag::new(
                    "sable's boxes are orthogonal: a tilt factor needs a triclinic box (LAMMPS: Cannot change box tilt factors for orthogonal box)",
                )
                .word(w))
            }
            "triclinic" => {
                return Err(Diag::new(
                    "sable has orthogonal boxes only: change_box cannot make the box triclinic",
                )
                .word(w))
            }
            "boundary" => {
                let mut b = sim.boundary;
                for (d, slot) in b.iter_mut().enumerate() {
                    let bw = a.word(k + 1 + d, "three boundary words after boundary (x y z)")?;
                    *slot = parse_boundary_word(bw).ok_or_else(|| {
                        Diag::new("expected a boundary: p, f, s, m, or two of f s m for the lo and hi faces (p must be on both; LAMMPS: Illegal change_box command / Both sides of boundary must be periodic)")
                            .word(bw)
                    })?;
                }
                if sim.dimension == 2 && b[2][0] != Bound::Periodic {
                    return Err(Diag::new(
                        "a 2d box keeps z periodic (LAMMPS: Cannot change box z boundary to non-periodic for a 2d simulation)",
                    )
                    .word(a.w[k + 3].text.clone()));
                }
                ops.push((Op::Boundary(b), k));
                k += 4;
            }
            "ortho" => {
                ops.push((Op::Ortho, k));
                k += 1;
            }
            "set" => {
                ops.push((Op::Set, k));
                k += 1;
            }
            "remap" => {
                ops.push((Op::Remap, k));
                k += 1;
            }
            _ => break,
        }
    }
    if ops.is_empty() {
        return Err(a.unknown_keyword(
            k.min(a.len().saturating_sub(1)),
            &[
                "x",
                "y",
                "z",
                "xy",
                "xz",
                "yz",
                "boundary",
                "ortho",
                "triclinic",
                "set",
                "remap",
            ],
        ));
    }
    Ok((ops, k))
}

/// `change_box group-ID op args ... [units box|lattice]` (LAMMPS `ChangeBox::command`): the
/// atoms are first wrapped into the periodic box and the shrink-wrapped faces brought to them;
/// then each operation in turn: `x|y|z final|delta` (in lattice spacings unless `units box`),
/// `scale` about the middle, `volume` after one of them (the dimensions named keep the volume
/// the one before changed), `boundary` (image flags of a dimension made non-periodic reset to
/// 0, with LAMMPS's warning), `ortho` (nothing to change: sable's boxes are orthogonal), `set`,
/// `remap` (the group's atoms mapped from the saved box to the current one, and that box
/// saved). Each size change prints the box as LAMMPS does. At the end the shrink-wrapped faces
/// are brought to the atoms again and every atom is brought into the periodic box; an atom
/// left outside a fixed face stays, and is lost at the next run, as LAMMPS's one process keeps
/// it. `xy`/`xz`/`yz` and `triclinic` are refused (no triclinic boxes in sable).
pub fn change_box(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.len() < 2 {
        return Err(Diag::new(
            "expected a group ID and one or more operations: x|y|z final|delta|scale|volume, boundary, ortho, set, remap",
        ));
    }
    let bit = sim.groups.require(a.word(0, "a group ID")?)?;
    let (ops, first_kw) = parse_ops(sim, a)?;
    // keywords: units (LAMMPS ChangeBox::options)
    let mut lattice_units = true;
    let mut k = first_kw;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "units" => {
                lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice";
                k += 2;
            }
            w @ ("x" | "y" | "z" | "xy" | "xz" | "yz" | "boundary" | "ortho" | "triclinic"
            | "set" | "remap") => {
                return Err(Diag::new(format!(
                    "the operations come before the units keyword (LAMMPS: Unknown change_box keyword: {w})"
                ))
                .word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["units"])),
        }
    }
    if ops.iter().any(|(op, _)| matches!(op, Op::Ortho)) && !sim.dumps.is_empty() {
        let k = ops
            .iter()
            .find(|(op, _)| matches!(op, Op::Ortho))
            .unwrap()
            .1;
        return Err(Diag::new(
            "undump the dumps first (LAMMPS: Cannot change box ortho/triclinic with dumps defined)",
        )
        .word(a.w[k].text.clone()));
    }
    // LAMMPS scales final and delta by the lattice spacings whenever an x, y or z operation
    // is there (its test compares the operation's style with FINAL and DELTA)
    let scale = if lattice_units && ops.iter().any(|(op, _)| matches!(op, Op::Xyz { .. })) {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    sim.out.line("Changing box ...");
    let mut d = sim.domain()?.clone();
    d.pbc(&mut sim.sys.atoms);
    d.reset_box(&sim.sys.atoms);
    let mut saved = save(&d);
    let move_atoms = ops.iter().any(|(op, _)| !matches!(op, Op::Ortho));
    for (op, k) in &ops {
        match op {
            Op::Xyz { dim, how, vdim } => {
                let dim = *dim;
                let p = d.prd();
                let volume = if sim.dimension == 2 {
                    p.x * p.y
                } else {
                    p.x * p.y * p.z
                };
                match how {
                    Flavor::Final(lo, hi) => {
                        d.boxlo[dim] = scale[dim] * lo;
                        d.boxhi[dim] = scale[dim] * hi;
                    }
                    Flavor::Delta(lo, hi) => {
                        d.boxlo[dim] += scale[dim] * lo;
                        d.boxhi[dim] += scale[dim] * hi;
                    }
                    Flavor::Scale(f) => {
                        let mid = 0.5 * (d.boxlo[dim] + d.boxhi[dim]);
                        let delta = d.boxlo[dim] - mid;
                        d.boxlo[dim] = mid + f * delta;
                        let delta = d.boxhi[dim] - mid;
                        d.boxhi[dim] = mid + f * delta;
                    }
                }
                if !vdim.is_empty() {
                    set_initial_box(&mut d, a, *k)?;
                    volume_preserve(&mut d, vdim, volume);
                }
                set_initial_box(&mut d, a, *k)?;
                sim.out.line(&box_line(&d, "  "));
            }
            Op::Boundary(b) => {
                // LAMMPS Domain::set_boundary (from change_box): the faces, and the image flags
                // of a dimension no longer periodic reset to 0
                let mut reset = false;
                for dim in 0..3 {
                    if b[dim][0] == Bound::Periodic {
                        continue;
                    }
                    for im in &mut sim.sys.atoms.image {
                        if im[dim] != 0 {
                            im[dim] = 0;
                            reset = true;
                        }
                    }
                }
                if reset {
                    sim.warn("Resetting image flags for non-periodic dimensions");
                }
                d.boundary = *b;
                sim.boundary = *b;
                set_initial_box(&mut d, a, *k)?;
            }
            Op::Ortho => sim.out.line(&box_line(&d, "  ")),
            Op::Set => saved = save(&d),
            Op::Remap => {
                // LAMMPS x2lamda with the saved box, then lamda2x with the current one
                let p = d.prd();
                let h = [p.x, p.y, p.z];
                let at = &mut sim.sys.atoms;
                for i in 0..at.len() {
                    if at.mask[i] & bit == 0 {
                        continue;
                    }
                    for dim in 0..3 {
                        let lamda = saved.h_inv[dim] * (at.x[i][dim] - saved.boxlo[dim]);
                        at.x[i][dim] = h[dim] * lamda + d.boxlo[dim];
                    }
                }
                saved = save(&d);
            }
        }
    }
    if d.shrink_wrapped() {
        d.reset_box(&sim.sys.atoms);
    }
    if move_atoms {
        for i in 0..sim.sys.atoms.len() {
            let (x, im) = (&mut sim.sys.atoms.x[i], &mut sim.sys.atoms.image[i]);
            d.remap(x, im);
        }
        d.reset_box(&sim.sys.atoms);
    }
    sim.sys.domain = Some(d);
    Ok(())
}
