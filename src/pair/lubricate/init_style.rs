//! What `pair_style lubricate` takes from the deck (LAMMPS `PairLubricate::init_style`): the
//! one bead radius of the atoms and of the beads `fix pour` will insert, the volume of the
//! fluid (the box, or the container its walls make), the run's [`LubPlan`] and, at each step,
//! the volume fraction and the fluid's velocity ([`LubStep`]). The style's settings and
//! coefficients are [`super`].

use super::{volume_fraction, FluidFrame, LubPlan, LubStep};
use crate::error::{Diag, Result};
use crate::pair::PairStyle;
use std::f64::consts::PI;

/// The bead radius lubricate works with: the one radius of the atoms present and of the beads
/// `fix pour` will insert (LAMMPS requires one radius for every type, `radius_consistency`).
/// None when there are no atoms and no pour (nothing to lubricate).
pub(crate) fn bead_radius(sim: &dyn crate::pointers::Pointers) -> Result<Option<f64>> {
    use crate::fix::pour::core::PourDiameter;
    let mut seen: Option<(f64, String)> = None;
    let check = |seen: &mut Option<(f64, String)>, r: f64, what: String| -> Result<()> {
        match seen {
            None => *seen = Some((r, what)),
            Some((r0, w0)) if *r0 != r => {
                return Err(Diag::new(format!(
                    "pair lubricate needs beads of one radius (LAMMPS: monodisperse particles): {w0} has radius {r0}, {what} has radius {r}"
                )))
            }
            _ => {}
        }
        Ok(())
    };
    let a = &sim.sys().atoms;
    for (i, &r) in a.radius.iter().enumerate() {
        if seen.as_ref().is_some_and(|(r0, _)| *r0 == r) {
            continue;
        }
        check(&mut seen, r, format!("atom {}", a.tag[i]))?;
    }
    for f in sim.fixes().values() {
        if let Some(p) = f.as_style::<crate::fix::pour::PourFix>() {
            match &p.params.diam {
                PourDiameter::One(d) => check(&mut seen, 0.5 * d, format!("fix {} pour", f.id))?,
                PourDiameter::Range(lo, hi) if lo == hi => {
                    check(&mut seen, 0.5 * lo, format!("fix {} pour", f.id))?
                }
                _ => {
                    return Err(Diag::new(format!(
                        "pair lubricate needs beads of one radius (LAMMPS: monodisperse particles): fix {} pours several diameters",
                        f.id
                    ))
                    .word(f.id.clone()))
                }
            }
        }
    }
    match seen {
        Some((r, what)) if r <= 0.0 => Err(Diag::new(format!(
            "pair lubricate needs beads of positive radius: {what} has radius {r}"
        ))),
        s => Ok(s.map(|(r, _)| r)),
    }
}

/// The fluid's volume, the container's: the box, cut by the positions of the `fix wall/gran`
/// planes at `step`; a cylinder wall (`wall/gran ... zcylinder R`, or `wall/gran/region` on a
/// cylinder region with the beads inside) makes the cross-section across its axis pi R^2, and a
/// region wall's extent (block faces, cylinder caps) cuts the box too. (LAMMPS cuts the box by
/// the planes of its one `FixWall`, `PairLubricate::init_style`.) Also says what it is.
pub(crate) fn fluid_volume(sim: &dyn crate::pointers::Pointers, step: i64) -> (f64, String) {
    container(sim, step, true)
}

/// The volume of [`fluid_volume`] alone (every step: no text built).
pub(crate) fn fluid_volume_only(sim: &dyn crate::pointers::Pointers, step: i64) -> f64 {
    container(sim, step, false).0
}

/// The container's volume, and when `describe` what it is.
fn container(sim: &dyn crate::pointers::Pointers, step: i64, describe: bool) -> (f64, String) {
    use crate::domain::Shape;
    use crate::fix::wall_gran::{WallGeom, WallGran};
    use crate::fix::wall_gran_region::WallGranRegion;
    let Some(d) = sim.sys().domain.as_ref() else {
        return (0.0, "no box".into());
    };
    let mut lo = d.boxlo;
    let mut hi = d.boxhi;
    let mut cut = |dim: usize, a: f64, b: f64| {
        if a > lo[dim] && a < hi[dim] {
            lo[dim] = a;
        }
        if b < hi[dim] && b > lo[dim] {
            hi[dim] = b;
        }
    };
    // (axis, radius) of the narrowest cylinder wall
    let mut cylinder: Option<(usize, f64)> = None;
    let mut walls = Vec::new();
    for f in sim.fixes().values() {
        // the container: the planes and cylinders of the walls, the faces of a region wall
        let wall = f.as_style::<WallGran>();
        let region_wall = f.as_style::<WallGranRegion>().filter(|w| w.region.inside);
        if let Some(w) = wall {
            let (wlo, whi, _) = w.wall_state(step, sim.sys().dt);
            match w.geom {
                WallGeom::Plane { dim, .. } => cut(dim, wlo, whi),
                WallGeom::ZCylinder { radius } => {
                    if cylinder.is_none_or(|(_, r)| radius < r) {
                        cylinder = Some((2, radius));
                    }
                }
            }
            if describe {
                walls.push(format!("fix {}", f.id));
            }
        } else if let Some(w) = region_wall {
            match w.region.shape {
                Shape::Block { lo: blo, hi: bhi } => {
                    for k in 0..3 {
                        cut(k, blo[k], bhi[k]);
                    }
                }
                Shape::Cylinder {
                    axis,
                    radius,
                    lo: clo,
                    hi: chi,
                    ..
                } => {
                    cut(axis, clo, chi);
                    if cylinder.is_none_or(|(_, r)| radius < r) {
                        cylinder = Some((axis, radius));
                    }
                }
                // (a wall region is a block or a cylinder: fix wall/gran/region refuses others)
                _ => {}
            }
            if describe {
                walls.push(format!("fix {}", f.id));
            }
        }
    }
    let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let v = match cylinder {
        Some((axis, r)) => {
            let (a, b) = Shape::across(axis);
            // (a cylinder wider than the box: the box's cross-section)
            (PI * r * r).min(ext[a] * ext[b]) * ext[axis]
        }
        None => ext[0] * ext[1] * ext[2],
    };
    if !describe {
        return (v, String::new());
    }
    let shape = match cylinder {
        Some((_, r)) => format!("a cylinder of radius {r}"),
        None => "the box".to_string(),
    };
    let what = if walls.is_empty() {
        shape
    } else {
        format!("{shape} cut by the walls of {}", walls.join(", "))
    };
    (v, what)
}

/// The run's lubrication plan, or None without `pair lubricate`.
pub fn plan(sim: &dyn crate::pointers::Pointers) -> Result<Option<LubPlan>> {
    let Some(l) = sim.lub() else {
        return Ok(None);
    };
    let nt = sim.ntypes();
    let mut on = vec![false; nt * nt];
    let mut cutsq = vec![0.0; nt * nt];
    let mut cut_inner = vec![0.0; nt * nt];
    let mut cutmax: f64 = 0.0;
    let mut lf = l.clone();
    lf.fit(nt);
    for i in 1..=nt {
        for j in 1..=nt {
            let (a, b) = (i.min(j), i.max(j));
            let active = if sim.pair_hybrid().is_some() {
                lf.set[a][b]
            } else {
                // alone: every type pair, unset ones mixed from the diagonal (init_one)
                true
            };
            let (ci, c) = lf.init_one(a, b);
            let k = (i - 1) * nt + (j - 1);
            on[k] = active;
            cutsq[k] = c * c;
            cut_inner[k] = ci;
            if active {
                cutmax = cutmax.max(c);
            }
        }
    }
    let in_list = (0..nt).map(|i| (0..nt).any(|j| on[i * nt + j])).collect();
    let rad = bead_radius(sim)?.unwrap_or(0.0);
    if let FluidFrame::Wall(id) = &l.frame {
        match sim
            .fixes()
            .get(id)
            .and_then(|f| f.as_style::<crate::fix::wall_gran::WallGran>())
        {
            Some(_) => {}
            None => {
                return Err(Diag::new(
                    "pair lubricate 'fluid': expected lab or the ID of a fix wall/gran",
                )
                .word(id.clone()))
            }
        }
    }
    Ok(Some(LubPlan {
        mu: l.mu,
        flaglog: l.flaglog,
        flagfld: l.flagfld,
        flag_hi: l.flag_hi,
        rad,
        ntypes: nt,
        cutsq,
        cut_inner,
        on,
        in_list,
        cutmax,
    }))
}

/// The per-step constants: the volume fraction of this step's beads in this step's fluid
/// volume, R0 and RT0, the fluid's velocity.
pub(crate) fn step_inputs(sim: &dyn crate::pointers::Pointers, lp: &LubPlan, step: i64) -> LubStep {
    let l = sim.lub().expect("lubricate");
    let vol = fluid_volume_only(sim, step);
    let (r0, rt0) = l.isotropic(
        lp.rad,
        volume_fraction(sim.sys().atoms.len() as f64, lp.rad, vol),
    );
    let mut u = [0.0; 3];
    if let FluidFrame::Wall(id) = &l.frame {
        if let Some(w) = sim
            .fixes()
            .get(id)
            .and_then(|f| f.as_style::<crate::fix::wall_gran::WallGran>())
        {
            u = w.wall_state(step, sim.sys().dt).2;
        }
    }
    LubStep { r0, rt0, u }
}
