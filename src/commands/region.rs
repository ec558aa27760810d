//! `region` (doc `region.rst`, LAMMPS `src/region_*.cpp`): `block`, `sphere`, `plane`, `union`,
//! `intersect`, `cylinder`, `prism`, `cone`, `ellipsoid`, `delete`, and the keywords `side`,
//! `units`, `open`, `move`, `rotate`.

use crate::domain::{Region, Shape};
use crate::error::{Diag, Result};
use crate::input::args::{parse_f64, Args};
use crate::sim::Sim;

/// A region coordinate: number, INF/-INF, or EDGE (the box face; needs a box).
fn coord(sim: &Sim, a: &Args, i: usize, dim: usize, hi: bool, what: &str) -> Result<(f64, bool)> {
    let w = a.word(i, what)?;
    const BIG: f64 = 1.0e20;
    match w {
        "INF" | "+INF" => Ok((if hi { BIG } else { -BIG }, false)),
        "-INF" => Ok((-BIG, false)),
        "EDGE" => {
            let d = sim.sys.domain.as_ref().ok_or_else(|| {
                Diag::new("EDGE needs a simulation box: define the box first or give a number")
                    .word(w)
            })?;
            Ok((if hi { d.boxhi[dim] } else { d.boxlo[dim] }, false))
        }
        _ => parse_f64(w)
            .map(|v| (v, true))
            .ok_or_else(|| Diag::new(format!("expected {what} (a number, INF or EDGE)")).word(w)),
    }
}

pub fn region(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a region ID")?;
    if id == "delete" {
        return Err(Diag::new("region delete: use 'region ID delete'").word(id));
    }
    let style = a.word(1, "a region style")?;
    if style == "delete" {
        sim.regions
            .shift_remove(id)
            .ok_or_else(|| Diag::new("no region with this ID").word(id))?;
        return Ok(());
    }
    if sim.regions.contains_key(id) {
        return Err(Diag::new("a region with this ID already exists").word(id));
    }
    let (shape, (inside, open), style) = match style {
        "block" => {
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            let mut scale_lo = [false; 3];
            let mut scale_hi = [false; 3];
            let names = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"];
            for d in 0..3 {
                (lo[d], scale_lo[d]) = coord(sim, a, 2 + 2 * d, d, false, names[2 * d])?;
                (hi[d], scale_hi[d]) = coord(sim, a, 3 + 2 * d, d, true, names[2 * d + 1])?;
            }
            // keywords, then lattice scaling of the numeric bounds
            // any of the six faces may be open (region.rst: 1 2 = xlo xhi, 3 4 = y, 5 6 = z)
            let (inside, lattice_units, open) = region_keywords(a, 8)?;
            if lattice_units {
                let s = sim.lattice.spacing;
                for d in 0..3 {
                    if scale_lo[d] {
                        lo[d] *= s[d];
                    }
                    if scale_hi[d] {
                        hi[d] *= s[d];
                    }
                }
            }
            for d in 0..3 {
                if lo[d] > hi[d] {
                    return Err(Diag::new(format!(
                        "expected {} <= {}",
                        names[2 * d],
                        names[2 * d + 1]
                    ))
                    .word(format!(
                        "{} {}",
                        a.w[2 + 2 * d].text,
                        a.w[3 + 2 * d].text
                    )));
                }
            }
            (Shape::Block { lo, hi }, (inside, open), "block")
        }
        "cylinder" => region_cylinder(sim, a)?,
        "sphere" => {
            // LAMMPS RegSphere: the centre scaled by the lattice spacings, the radius by x's
            let (inside, lattice_units, open) = region_keywords(a, 6)?;
            no_open(&open)?;
            let s = if lattice_units {
                sim.lattice.spacing
            } else {
                [1.0; 3]
            };
            let c = [
                s[0] * a.f64(2, "the centre x")?,
                s[1] * a.f64(3, "the centre y")?,
                s[2] * a.f64(4, "the centre z")?,
            ];
            let radius = s[0] * a.non_negative(5, "the radius")?;
            (Shape::Sphere { c, radius }, (inside, [false; 6]), "sphere")
        }
        "plane" => {
            // LAMMPS RegPlane: point and normal scaled by the lattice spacings, the normal
            // then made unit length
            let (inside, lattice_units, open) = region_keywords(a, 8)?;
            no_open(&open)?;
            let s = if lattice_units {
                sim.lattice.spacing
            } else {
                [1.0; 3]
            };
            let mut p = [0.0; 3];
            let mut n = [0.0; 3];
            for k in 0..3 {
                p[k] = s[k] * a.f64(2 + k, "a point coordinate")?;
                n[k] = s[k] * a.f64(5 + k, "a normal component")?;
            }
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len == 0.0 {
                return Err(Diag::new("the plane's normal has zero length")
                    .word(format!("{} {} {}", a.w[5].text, a.w[6].text, a.w[7].text)));
            }
            for v in &mut n {
                *v /= len;
            }
            (Shape::Plane { p, n }, (inside, [false; 6]), "plane")
        }
        "union" | "intersect" => {
            // LAMMPS: at least 2 ("Illegal region union command")
            let count = a.int_min(2, 2, "the number of regions")? as usize;
            if a.len() < 3 + count {
                return Err(Diag::new(format!(
                    "expected {count} region IDs after the count, found {} (LAMMPS: Illegal region {style} command: missing argument(s))",
                    a.len().saturating_sub(3)
                ))
                .word(a.w[2].text.clone()));
            }
            let mut subs = Vec::with_capacity(count);
            for k in 0..count {
                let rid = a.word(3 + k, "a region ID")?;
                if rid == id {
                    return Err(Diag::new("a region cannot contain itself").word(rid));
                }
                subs.push(sim.region(rid)?.clone());
            }
            let (inside, _, open) = region_keywords(a, 3 + count)?;
            no_open(&open)?;
            if style == "union" {
                (Shape::Union(subs), (inside, [false; 6]), "union")
            } else {
                (Shape::Intersect(subs), (inside, [false; 6]), "intersect")
            }
        }
        "prism" => region_prism(sim, a)?,
        "cone" => region_cone(sim, a)?,
        "ellipsoid" => {
            // LAMMPS RegEllipsoid: centre and semi-axes scaled by the x, y, z spacings
            let (inside, lattice_units, open) = region_keywords(a, 8)?;
            no_open(&open)?;
            let s = if lattice_units {
                sim.lattice.spacing
            } else {
                [1.0; 3]
            };
            let mut c = [0.0; 3];
            let mut abc = [0.0; 3];
            let names = ["x", "y", "z"];
            for k in 0..3 {
                for (i, what) in [(2 + k, "centre"), (5 + k, "semi-axis")] {
                    let w = a.word(i, "a number")?;
                    if w.starts_with("v_") {
                        return Err(Diag::new(
                            "sable does not support variable ellipsoid dimensions yet: expected a number",
                        )
                        .word(w));
                    }
                    let v = s[k] * a.f64(i, &format!("the {what}'s {}", names[k]))?;
                    if what == "centre" {
                        c[k] = v;
                    } else if v < 0.0 {
                        return Err(Diag::new(
                            "expected a semi-axis >= 0 (LAMMPS: Illegal region ellipsoid command)",
                        )
                        .word(w));
                    } else {
                        abc[k] = v;
                    }
                }
            }
            (
                Shape::Ellipsoid { c, abc },
                (inside, [false; 6]),
                "ellipsoid",
            )
        }
        _ => {
            return Err(a.unknown_keyword(
                1,
                &[
                    "block",
                    "cylinder",
                    "cone",
                    "sphere",
                    "ellipsoid",
                    "plane",
                    "prism",
                    "union",
                    "intersect",
                ],
            ))
        }
    };
    // where the keywords start, for each style
    let first_keyword = match style {
        "sphere" => 6,
        "cone" => 9,
        "prism" => 11,
        "union" | "intersect" => 3 + a.int(2, "the number of regions").unwrap_or(0).max(0) as usize,
        _ => 8,
    };
    let motion = region_motion(sim, a, first_keyword)?;
    // a moving region inside one is fine: it moves within it (LAMMPS RegUnion::pretransform)
    if let Shape::Union(_) | Shape::Intersect(_) = &shape {
        if motion.is_some() {
            return Err(Diag::new(
                "a union or intersect region cannot move (LAMMPS: Region union or intersect cannot be dynamic)",
            )
            .word(style));
        }
    }
    sim.regions.insert(
        id.to_string(),
        Region {
            id: id.to_string(),
            style,
            shape,
            inside,
            open,
            motion,
            serial: NEXT_SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        },
    );
    Ok(())
}

/// The serial of the next region defined ([`Region::serial`]).
static NEXT_SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// Open faces: sable has them on blocks, cylinders and cones (region.rst).
fn no_open(open: &[bool; 6]) -> Result<()> {
    match open.iter().position(|&o| o) {
        Some(k) => Err(Diag::new(
            "sable supports open faces on block, cylinder and cone regions only",
        )
        .word(format!("open {}", k + 1))),
        None => Ok(()),
    }
}

/// `side in|out`, `units box|lattice` (default lattice, as LAMMPS), `open N` (any number of
/// times, N in 1..6; region.rst), `move`/`rotate` not yet. Returns (side in, lattice, open faces).
fn region_keywords(a: &Args, mut k: usize) -> Result<(bool, bool, [bool; 6])> {
    let mut inside = true;
    let mut lattice = true;
    let mut open = [false; 6];
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "side" => {
                inside = a.choice(k + 1, "side", &["in", "out"])? == "in";
                k += 2;
            }
            "units" => {
                lattice = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice";
                k += 2;
            }
            "open" => {
                let f = a.int(k + 1, "the number of the open face (1 to 6)")?;
                if !(1..=6).contains(&f) {
                    return Err(Diag::new("expected the number of the open face, 1 to 6")
                        .word(a.w[k + 1].text.clone()));
                }
                open[f as usize - 1] = true;
                k += 2;
            }
            // read by region_motion
            "move" => k += 4,
            "rotate" => k += 8,
            _ => return Err(a.unknown_keyword(k, &["side", "units", "open", "move", "rotate"])),
        }
    }
    Ok((inside, lattice, open))
}

/// The `move v_x v_y v_z` and `rotate v_theta Px Py Pz Rx Ry Rz` keywords of a region (LAMMPS
/// `Region::options`): displacement components `NULL` or `v_name`, the angle `v_name`, the point
/// scaled by the lattice spacings under `units lattice` (the displacements are not), the axis
/// made unit length. None for a static region.
fn region_motion(sim: &Sim, a: &Args, mut k: usize) -> Result<Option<Box<crate::domain::Motion>>> {
    let var = |k: usize, null_ok: bool, what: &str| -> Result<Option<String>> {
        let w = a.word(k, what)?;
        if null_ok && w == "NULL" {
            return Ok(None);
        }
        match w.strip_prefix("v_") {
            Some(n) if !n.is_empty() => Ok(Some(n.to_string())),
            _ => Err(Diag::new(format!(
                "expected {what}: v_name of an equal-style variable{}",
                if null_ok { " or NULL" } else { "" }
            ))
            .word(w)),
        }
    };
    let mut m = crate::domain::Motion {
        dvar: [None, None, None],
        theta_var: None,
        point: [0.0; 3],
        runit: [0.0; 3],
        axis: [0.0; 3],
        moves: false,
        d: [0.0; 3],
        theta: 0.0,
        origin: a.origin.clone(),
    };
    let mut dynamic = false;
    let mut lattice = true;
    // the keywords, from the first one (region_keywords has checked the others)
    while k < a.len() {
        match a.w[k].text.as_str() {
            "units" => {
                lattice = a.get(k + 1) == Some("lattice");
                k += 2;
            }
            "side" | "open" => k += 2,
            "move" => {
                for d in 0..3 {
                    m.dvar[d] = var(k + 1 + d, true, "a displacement variable")?;
                }
                m.moves = true;
                dynamic = true;
                k += 4;
            }
            "rotate" => {
                m.theta_var = var(k + 1, false, "an angle variable (radians)")?;
                for d in 0..3 {
                    m.point[d] = a.f64(k + 2 + d, "the rotation point")?;
                    m.runit[d] = a.f64(k + 5 + d, "the rotation axis")?;
                }
                m.axis = m.runit;
                let len = m.runit.iter().map(|v| v * v).sum::<f64>().sqrt();
                if len == 0.0 {
                    return Err(Diag::new(
                        "the rotation axis has zero length (LAMMPS: Region cannot have 0 length rotation vector)",
                    )
                    .word(format!("{} {} {}", a.w[k + 5].text, a.w[k + 6].text, a.w[k + 7].text)));
                }
                for v in &mut m.runit {
                    *v /= len;
                }
                dynamic = true;
                k += 8;
            }
            _ => break,
        }
    }
    if !dynamic {
        return Ok(None);
    }
    if lattice {
        for d in 0..3 {
            m.point[d] *= sim.lattice.spacing[d];
        }
    }
    Ok(Some(Box::new(m)))
}

/// `region ID prism xlo xhi ylo yhi zlo zhi xy xz yz [keywords]` (LAMMPS `region_prism.cpp`):
/// bounds as a block's (INF, EDGE; INF is 1e200 here), tilts plain numbers scaled by the x
/// spacing (xy, xz) and the y spacing (yz); a tilt is refused along a dimension infinite at both
/// ends; the inverse of the edge matrix as LAMMPS computes it.
fn region_prism(sim: &Sim, a: &Args) -> Result<RegionParts> {
    const PRISM_BIG: f64 = 1.0e200;
    let names = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"];
    let (inside, lattice_units, open) = region_keywords(a, 11)?;
    no_open(&open)?;
    let s = if lattice_units {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        for (k, out) in [(2 + 2 * d, &mut lo[d]), (3 + 2 * d, &mut hi[d])] {
            let (v, scaled) = coord(sim, a, k, d, k % 2 == 1, names[k - 2])?;
            *out = if !scaled {
                // INF is LAMMPS's prism BIG (EDGE is the box face, unscaled)
                if v.abs() == 1.0e20 {
                    v.signum() * PRISM_BIG
                } else {
                    v
                }
            } else {
                s[d] * v
            };
        }
    }
    let xy = s[0] * a.f64(8, "the xy tilt")?;
    let xz = s[0] * a.f64(9, "the xz tilt")?;
    let yz = s[1] * a.f64(10, "the yz tilt")?;
    for d in 0..3 {
        if lo[d] >= hi[d] {
            return Err(Diag::new(format!(
                "expected {} < {} (LAMMPS: Illegal region prism {}: {} >= {}: {})",
                names[2 * d],
                names[2 * d + 1],
                names[2 * d],
                lo[d],
                names[2 * d + 1],
                hi[d]
            ))
            .word(format!("{} {}", a.w[2 + 2 * d].text, a.w[3 + 2 * d].text)));
        }
    }
    let infinite = |d: usize| lo[d] == -PRISM_BIG && hi[d] == PRISM_BIG;
    for (tilt, word, dims, name) in [
        (xy, 8, [0, 1], "xy"),
        (xz, 9, [0, 2], "xz"),
        (yz, 10, [1, 2], "yz"),
    ] {
        for d in dims {
            if tilt != 0.0 && infinite(d) {
                return Err(Diag::new(format!(
                    "a non-zero {name} tilt needs a finite {} size (LAMMPS: Illegal region prism non-zero {name} tilt with infinite {} size)",
                    ["x", "y", "z"][d],
                    ["x", "y", "z"][d]
                ))
                .word(a.w[word].text.clone()));
            }
        }
    }
    let (h00, h01, h02, h11, h12, h22) = (hi[0] - lo[0], xy, xz, hi[1] - lo[1], yz, hi[2] - lo[2]);
    let hinv = [
        1.0 / h00,
        -h01 / (h00 * h11),
        (h01 * h12 - h02 * h11) / (h00 * h11 * h22),
        1.0 / h11,
        -h12 / (h11 * h22),
        1.0 / h22,
    ];
    Ok((
        Shape::Prism {
            lo,
            hi,
            tilt: [xy, xz, yz],
            hinv,
        },
        (inside, [false; 6]),
        "prism",
    ))
}

/// `region ID cone dim c1 c2 radlo radhi lo hi [keywords]` (LAMMPS `region_cone.cpp`): scaled as
/// a cylinder (the radii by the x spacing, y for an x axis). The ends as LAMMPS 2025 reads them:
/// lo a number, `INF` or `EDGE`; hi a number, or `INF`/`EDGE` — but once lo is `INF` or `EDGE`,
/// LAMMPS takes hi from the box edge (or `INF`) whatever number is written (its code tests lo's
/// word for EDGE), and along y it takes an `INF` hi as the box edge: sable reads them the same
/// way and warns where the number written is not the one used.
fn region_cone(sim: &mut Sim, a: &Args) -> Result<RegionParts> {
    let dw = a.word(2, "the cone axis x, y or z")?;
    let axis = match dw {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => {
            return Err(Diag::new(
                "expected the cone axis x, y or z (LAMMPS: Illegal region cone axis)",
            )
            .word(dw))
        }
    };
    let (d1, d2) = Shape::across(axis);
    let names = ["x", "y", "z"];
    let num = |i: usize, what: String| -> Result<f64> {
        let w = a.word(i, &what)?;
        if w.starts_with("v_") {
            return Err(Diag::new("expected a number (cones have no variable dimensions)").word(w));
        }
        a.f64(i, &what)
    };
    let (inside, lattice_units, open) = region_keywords(a, 9)?;
    if let Some(k) = open.iter().skip(3).position(|&o| o) {
        return Err(Diag::new(format!(
            "a cone has faces 1 (lo end), 2 (hi end) and 3 (side) only (LAMMPS: Illegal region cone open face: {})",
            k + 4
        ))
        .word(format!("open {}", k + 4)));
    }
    let s = if lattice_units {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    let rs = if axis == 0 { s[1] } else { s[0] };
    let c1 = s[d1] * num(3, format!("the centre's {} coordinate c1", names[d1]))?;
    let c2 = s[d2] * num(4, format!("the centre's {} coordinate c2", names[d2]))?;
    let radlo = rs * num(5, "the radius at lo".to_string())?;
    let radhi = rs * num(6, "the radius at hi".to_string())?;
    const BIG: f64 = 1.0e20;
    let (wlo, whi) = (
        a.word(7, "lo (a number, INF or EDGE)")?,
        a.word(8, "hi (a number, INF or EDGE)")?,
    );
    let edge = |hi: bool, w: &str| -> Result<f64> {
        let d = sim.sys.domain.as_ref().ok_or_else(|| {
            Diag::new("INF and EDGE need a simulation box: define the box first or give a number")
                .word(w)
        })?;
        Ok(if hi { d.boxhi[axis] } else { d.boxlo[axis] })
    };
    let lo = match wlo {
        "INF" => {
            edge(false, wlo)?;
            -BIG
        }
        "EDGE" => edge(false, wlo)?,
        _ => s[axis] * num(7, "lo (a number, INF or EDGE)".to_string())?,
    };
    let hi = if whi == "INF" || wlo == "EDGE" {
        let box_hi = edge(true, whi)?;
        let v = if whi == "INF" && axis != 1 {
            BIG
        } else {
            box_hi
        };
        if whi != "INF" && whi != "EDGE" {
            sim.warn(&format!(
                "region cone: hi {whi} is read as the box edge {v}, as LAMMPS 2025 reads it after lo EDGE"
            ));
        } else if whi == "INF" && axis == 1 {
            sim.warn(&format!(
                "region cone: hi INF along y is read as the box edge {v}, as LAMMPS 2025 reads it"
            ));
        }
        v
    } else if whi == "EDGE" {
        return Err(Diag::new(
            "LAMMPS 2025's region cone takes hi EDGE only after lo INF or EDGE (it reports \"Expected floating point parameter\"): write the box edge as a number",
        )
        .word(whi));
    } else {
        s[axis] * num(8, "hi (a number, INF or EDGE)".to_string())?
    };
    if radlo < 0.0 || radhi < 0.0 || (radlo == 0.0 && radhi == 0.0) {
        return Err(Diag::new(
            "expected radii >= 0, not both 0 (LAMMPS: Illegal radius in region cone command)",
        )
        .word(format!("{} {}", a.w[5].text, a.w[6].text)));
    }
    if hi == lo {
        return Err(Diag::new(
            "expected lo != hi (LAMMPS: Illegal cone length in region cone command)",
        )
        .word(format!("{wlo} {whi}")));
    }
    Ok((
        Shape::Cone {
            axis,
            c1,
            c2,
            radlo,
            radhi,
            lo,
            hi,
        },
        (inside, open),
        "cone",
    ))
}

/// `region ID cylinder dim c1 c2 radius lo hi [keywords]` (LAMMPS `region_cylinder.cpp`): c1 and
/// c2 are scaled by the lattice spacings of the two dimensions across the axis, the radius by
/// the x spacing (y for an x axis), lo and hi by the axis's spacing; INF and EDGE as for a block.
/// A parsed region: shape, (side in, open faces), style name.
type RegionParts = (Shape, (bool, [bool; 6]), &'static str);

fn region_cylinder(sim: &Sim, a: &Args) -> Result<RegionParts> {
    let dw = a.word(2, "the cylinder axis x, y or z")?;
    let axis = match dw {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => {
            return Err(Diag::new(
                "expected the cylinder axis x, y or z (LAMMPS: Illegal region cylinder axis)",
            )
            .word(dw))
        }
    };
    let (d1, d2) = Shape::across(axis);
    let names = ["x", "y", "z"];
    let num = |i: usize, what: String| -> Result<f64> {
        let w = a.word(i, &what)?;
        if w.starts_with("v_") {
            return Err(Diag::new(
                "sable does not support variable cylinder dimensions yet: expected a number",
            )
            .word(w));
        }
        a.f64(i, &what)
    };
    let mut c1 = num(3, format!("the centre's {} coordinate c1", names[d1]))?;
    let mut c2 = num(4, format!("the centre's {} coordinate c2", names[d2]))?;
    let mut radius = num(5, "the cylinder radius".to_string())?;
    // LAMMPS's cylinder takes INF (-BIG for lo) and EDGE for its ends, not -INF or +INF
    for i in [6, 7] {
        if let Some(w @ ("-INF" | "+INF")) = a.get(i) {
            return Err(Diag::new(
                "expected a number, INF or EDGE: the ends of a LAMMPS cylinder take INF (infinite on that side), not a signed INF",
            )
            .word(w));
        }
    }
    let (mut lo, scale_lo) = coord(sim, a, 6, axis, false, "lo (the lower end along the axis)")?;
    let (mut hi, scale_hi) = coord(sim, a, 7, axis, true, "hi (the upper end along the axis)")?;
    let (inside, lattice_units, open) = region_keywords(a, 8)?;
    if let Some(k) = open.iter().skip(3).position(|&o| o) {
        return Err(Diag::new(
            "a cylinder has faces 1 (lo cap), 2 (hi cap) and 3 (side) only (LAMMPS: Illegal region cylinder open face)",
        )
        .word(format!("open {}", k + 4)));
    }
    if lattice_units {
        let s = sim.lattice.spacing;
        c1 *= s[d1];
        c2 *= s[d2];
        radius *= if axis == 0 { s[1] } else { s[0] };
        if scale_lo {
            lo *= s[axis];
        }
        if scale_hi {
            hi *= s[axis];
        }
    }
    if radius <= 0.0 {
        return Err(Diag::new(
            "expected a cylinder radius > 0 (LAMMPS: Illegal radius in region cylinder command)",
        )
        .word(a.w[5].text.clone()));
    }
    Ok((
        Shape::Cylinder {
            axis,
            c1,
            c2,
            radius,
            lo,
            hi,
        },
        (inside, open),
        "cylinder",
    ))
}
