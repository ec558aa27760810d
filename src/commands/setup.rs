//! Setup commands: units, atom style, box, regions, atoms, groups, per-atom values.

use super::args::{parse_f64, Args};
use crate::atoms::{NewAtom, V3};
use crate::domain::{parse_boundary_word, Domain, Lattice, Region, Shape};
use crate::error::{Diag, Result};
use crate::sim::Sim;
use crate::units::Units;

fn no_box_yet(sim: &Sim, what: &str) -> Result<()> {
    if sim.domain.is_some() && what == "create_box" {
        return Err(Diag::new(
            "the simulation box already exists (create_box, read_data and read_restart create it once)",
        ));
    }
    if sim.domain.is_some() {
        return Err(Diag::new(format!(
            "{what} must come before the simulation box is created (create_box, read_data, read_restart)"
        )));
    }
    Ok(())
}

pub fn units(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "lj|si")?;
    no_box_yet(sim, "units")?;
    let u = match a.word(0, "a unit style")? {
        "lj" => Units::Lj,
        "si" => Units::Si,
        w if crate::units::NOT_YET.contains(&w) => {
            return Err(Diag::new(format!(
                "sable does not support units {w} yet: expected lj or si (granular decks use one of them)"
            ))
            .word(w))
        }
        _ => return Err(a.unknown_keyword(0, &["lj", "si"])),
    };
    sim.units = u;
    sim.units_set = true;
    sim.dt = u.default_dt();
    Ok(())
}

pub fn atom_style(sim: &mut Sim, a: &Args) -> Result<()> {
    no_box_yet(sim, "atom_style")?;
    let s = a.word(0, "an atom style")?;
    if s != "sphere" {
        if ATOM_STYLES_NOT_YET.contains(&s) {
            return Err(Diag::new(format!(
                "sable does not support atom_style {s} yet: expected sphere (granular particles)"
            ))
            .word(s));
        }
        let mut d = Diag::new("unknown atom style: expected sphere").word(s);
        let known = ATOM_STYLES_NOT_YET.iter().chain(&["sphere"]).copied();
        if let Some(h) = crate::error::did_you_mean(s, known) {
            d = d.help(h);
        }
        return Err(d);
    }
    if a.len() > 1 {
        // sphere 0|1: dynamic radius flag (LAMMPS 2023+); accepted
        let f = a.choice(1, "the dynamic radius flag", &["0", "1"])?;
        let _ = f;
        a.count(1, 2, "sphere [0|1]")?;
    }
    sim.atom_style = Some(s.to_string());
    Ok(())
}

/// LAMMPS atom styles other than sphere.
pub(crate) const ATOM_STYLES_NOT_YET: &[&str] = &[
    "amoeba",
    "angle",
    "atomic",
    "body",
    "bond",
    "bpm/sphere",
    "charge",
    "dielectric",
    "dipole",
    "dpd",
    "edpd",
    "electron",
    "ellipsoid",
    "full",
    "hybrid",
    "line",
    "mdpd",
    "molecular",
    "oxdna",
    "peri",
    "rheo",
    "rheo/thermal",
    "smd",
    "sph",
    "spin",
    "tdpd",
    "template",
    "tri",
    "wavepacket",
];

pub fn dimension(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "2|3")?;
    no_box_yet(sim, "dimension")?;
    match a.int(0, "the dimension")? {
        3 => Ok(()),
        2 => Err(Diag::new("sable supports 3d simulations only").word("2")),
        _ => Err(Diag::new("expected 2 or 3").word(a.w[0].text.clone())),
    }?;
    sim.dimension = 3;
    Ok(())
}

pub fn boundary(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(3, 3, "x y z (each p, f, s, m or two letters like fm)")?;
    no_box_yet(sim, "boundary")?;
    for d in 0..3 {
        let w = a.word(d, "a boundary")?;
        sim.boundary[d] = parse_boundary_word(w).ok_or_else(|| {
            Diag::new("expected a boundary: p, f, s, m, or two of f s m for the lo and hi faces (p must be on both)")
                .word(w)
        })?;
    }
    Ok(())
}

pub fn newton(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 2, "on|off [on|off]")?;
    let p = a.choice(0, "the pair newton flag", &["on", "off"])?;
    if a.has(1) {
        a.choice(1, "the bond newton flag", &["on", "off"])?;
    }
    sim.newton_pair = p == "on";
    Ok(())
}

/// `comm_modify` keywords (shared with the 2013 `communicate`), checked from word `k` on;
/// returns the last `vel` setting given, if any.
fn comm_keywords(a: &Args, mut k: usize) -> Result<Option<bool>> {
    let mut vel = None;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "mode" => {
                a.choice(k + 1, "the communication mode", &["single", "multi"])?;
                k += 2;
            }
            "vel" => {
                vel = Some(a.yes_no(k + 1, "vel")?);
                k += 2;
            }
            "cutoff" => {
                a.non_negative(k + 1, "the ghost cutoff")?;
                k += 2;
            }
            "group" => {
                a.word(k + 1, "a group ID")?;
                k += 2;
            }
            _ => return Err(a.unknown_keyword(k, &["mode", "vel", "cutoff", "group"])),
        }
    }
    Ok(vel)
}

/// The LAMMPS 2025 form of the 2013 `communicate STYLE keywords...` (`a`: the words after
/// `communicate`), checked as sable checks it: `comm_modify mode STYLE keywords...`. Shared by
/// the `communicate` handler (its one-line note) and `sable translate`.
pub fn modern_communicate(a: &Args) -> Result<String> {
    let mode = a.choice(0, "the communication style", &["single", "multi"])?;
    comm_keywords(a, 1)?;
    let rest = a.from(1).joined();
    Ok(format!(
        "comm_modify mode {mode}{}{rest}",
        if rest.is_empty() { "" } else { " " }
    ))
}

pub fn communicate(sim: &mut Sim, a: &Args) -> Result<()> {
    let modern = modern_communicate(a)?;
    if let Some(v) = comm_keywords(a, 1)? {
        sim.comm_vel = v;
    }
    sim.note_once(&format!(
        "legacy 'communicate {}' means '{modern}' in LAMMPS 2025",
        a.joined()
    ));
    Ok(())
}

pub fn comm_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.is_empty() {
        return Err(Diag::new("expected keywords: mode, vel, cutoff, group"));
    }
    if let Some(v) = comm_keywords(a, 0)? {
        sim.comm_vel = v;
    }
    Ok(())
}

pub fn atom_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    let mut k = 0;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "map" => {
                a.choice(k + 1, "the map style", &["array", "hash", "yes"])?;
                k += 2;
            }
            "sort" => {
                // LAMMPS Atom::modify_params: frequency (0: off) and bin size (0: half the
                // neighbor cutoff), used by the spatial sort (src/engine/sort.rs)
                let freq = a.int_min(k + 1, 0, "the sort frequency")?;
                let binsize = a.non_negative(k + 2, "the sort bin size")?;
                if sim.sort.first_group {
                    return Err(Diag::new(
                        "atom_modify sort and first options cannot be used together (as in LAMMPS)",
                    )
                    .word(a.w[k].text.clone()));
                }
                sim.sort.freq = freq;
                sim.sort.binsize = binsize;
                k += 3;
            }
            "first" => {
                // accepted, no reordering; a group other than `all` turns sorting off, as LAMMPS
                let g = a.word(k + 1, "a group ID")?;
                sim.sort.first_group = g != "all";
                if sim.sort.first_group {
                    sim.sort.freq = 0;
                }
                k += 2;
            }
            "id" => {
                a.yes_no(k + 1, "id")?;
                k += 2;
            }
            _ => return Err(a.unknown_keyword(k, &["map", "sort", "first", "id"])),
        }
    }
    Ok(())
}

/// `package omp N [keywords]` sets the number of threads (0: `OMP_NUM_THREADS`, else every
/// core), as LAMMPS's OPENMP package does (doc `package.rst`); the other packages and the omp
/// keywords tune LAMMPS's accelerators and mean nothing for sable's one engine.
pub fn package(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.choice(
        0,
        "a package style",
        &["omp", "gpu", "kokkos", "intel", "opt"],
    )?;
    if style != "omp" {
        sim.note_once(&format!("package {style} ignored: sable has one engine"));
        return Ok(());
    }
    let n = a.int_min(
        1,
        0,
        "the number of threads (0: OMP_NUM_THREADS or every core)",
    )?;
    sim.nthreads = if n == 0 {
        crate::threads::from_environment()
    } else {
        n as usize
    };
    Ok(())
}

pub fn lattice(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.word(0, "a lattice style")?;
    let scale = a.positive(1, "the lattice scale")?;
    if style == "none" && a.len() > 2 {
        return Err(Diag::new("lattice none takes only its scale").word(a.w[2].text.clone()));
    }
    let mut o = crate::lattice::LatticeArgs::new();
    let three = |k: usize, what: &str| -> Result<[f64; 3]> {
        Ok([a.f64(k, what)?, a.f64(k + 1, what)?, a.f64(k + 2, what)?])
    };
    let fraction = |v: [f64; 3], k: usize, what: &str| -> Result<[f64; 3]> {
        for (d, x) in v.iter().enumerate() {
            if !(0.0..1.0).contains(x) {
                return Err(Diag::new(format!(
                    "{what} coordinates are fractions of the cell: expected 0 <= x < 1"
                ))
                .word(a.w[k + d].text.clone()));
            }
        }
        Ok(v)
    };
    let mut k = 2;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "origin" => {
                o.origin = Some(fraction(
                    three(k + 1, "an origin coordinate")?,
                    k + 1,
                    "origin",
                )?);
                k += 4;
            }
            "orient" => {
                let d = match a.choice(k + 1, "the orient dimension", &["x", "y", "z"])? {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                for c in 0..3 {
                    o.orient[d][c] = a.int(k + 2 + c, "an integer orient component")?;
                }
                k += 5;
            }
            "spacing" => {
                o.spacing = Some(three(k + 1, "a lattice spacing")?);
                k += 4;
            }
            w @ ("a1" | "a2" | "a3") => {
                let i = (w.as_bytes()[1] - b'1') as usize;
                o.a[i] = Some(three(k + 1, "a primitive vector component")?);
                k += 4;
            }
            "basis" => {
                o.basis.push(fraction(
                    three(k + 1, "a basis coordinate")?,
                    k + 1,
                    "basis",
                )?);
                k += 4;
            }
            "triclinic/general" => {
                return Err(Diag::new("sable has no triclinic boxes").word("triclinic/general"))
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &["origin", "orient", "spacing", "a1", "a2", "a3", "basis"],
                ))
            }
        }
    }
    sim.lattice = Lattice::new(style, scale, sim.units == Units::Lj, sim.dimension, &o)?;
    if style != "none" {
        // LAMMPS prints {:.8}: 8 significant digits
        let mut line = String::from("Lattice spacing in x,y,z =");
        for v in sim.lattice.spacing {
            line.push(' ');
            crate::printf::push_g(&mut line, v, 8);
        }
        sim.out.line(&line);
    }
    Ok(())
}

/// A region coordinate: number, INF/-INF, or EDGE (the box face; needs a box).
fn coord(sim: &Sim, a: &Args, i: usize, dim: usize, hi: bool, what: &str) -> Result<(f64, bool)> {
    let w = a.word(i, what)?;
    const BIG: f64 = 1.0e20;
    match w {
        "INF" | "+INF" => Ok((if hi { BIG } else { -BIG }, false)),
        "-INF" => Ok((-BIG, false)),
        "EDGE" => {
            let d = sim.domain.as_ref().ok_or_else(|| {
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
            let (inside, lattice_units, open) = region_keywords(a, 8)?;
            if let Some(k) = open.iter().position(|&o| o) {
                return Err(Diag::new(
                    "sable supports open faces on cylinder regions only (a block with open faces is not implemented yet)",
                )
                .word(format!("open {}", k + 1)));
            }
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
            (Shape::Block { lo, hi }, (inside, [false; 6]), "block")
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
            let count = a.int_min(2, 1, "the number of regions")? as usize;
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
    if let Shape::Union(rs) | Shape::Intersect(rs) = &shape {
        if motion.is_some() {
            return Err(Diag::new(
                "a union or intersect region cannot move (LAMMPS: Region union or intersect cannot be dynamic)",
            )
            .word(style));
        }
        if let Some(r) = rs.iter().find(|r| r.motion.is_some()) {
            return Err(Diag::new(
                "sable does not support a moving region inside a union or intersect yet",
            )
            .word(r.id.clone()));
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
        },
    );
    Ok(())
}

/// Open faces: sable has them on cylinders only.
fn no_open(open: &[bool; 6]) -> Result<()> {
    match open.iter().position(|&o| o) {
        Some(k) => Err(
            Diag::new("sable supports open faces on cylinder regions only")
                .word(format!("open {}", k + 1)),
        ),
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
                dynamic = true;
                k += 4;
            }
            "rotate" => {
                m.theta_var = var(k + 1, false, "an angle variable (radians)")?;
                for d in 0..3 {
                    m.point[d] = a.f64(k + 2 + d, "the rotation point")?;
                    m.runit[d] = a.f64(k + 5 + d, "the rotation axis")?;
                }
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
    no_open(&open)?;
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
        let d = sim.domain.as_ref().ok_or_else(|| {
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

pub fn create_box(sim: &mut Sim, a: &Args) -> Result<()> {
    no_box_yet(sim, "create_box")?;
    if sim.atom_style.is_none() {
        sim.atom_style = Some("sphere".into());
        sim.note_once("no atom_style given: using atom_style sphere");
    }
    let n = a.int_min(0, 1, "the number of atom types")? as usize;
    let rid = a.word(1, "a region ID")?;
    let r = sim.region(rid)?.clone();
    let mut k = 2;
    while k < a.len() {
        let w = a.word(k, "a keyword")?;
        if w.starts_with("extra/") {
            a.int_min(k + 1, 0, "a count")?;
            k += 2;
        } else {
            return Err(a.unknown_keyword(k, &["extra/bond/per/atom", "extra/special/per/atom"]));
        }
    }
    // LAMMPS create_box: the region's extent (a region without one is refused)
    let Some((lo, hi)) = r.bbox() else {
        return Err(Diag::new(
            "create_box needs a region with a bounding box (a side out cylinder has none)",
        )
        .word(rid));
    };
    for d in 0..3 {
        if hi[d] - lo[d] >= 1.0e19 {
            return Err(
                Diag::new("create_box needs a bounded region: INF bounds are not allowed")
                    .word(rid),
            );
        }
    }
    sim.domain = Some(Domain::new(lo, hi, sim.boundary));
    sim.ntypes = n;
    sim.out.line(&format!(
        "Created orthogonal box = ({} {} {}) to ({} {} {})",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    ));
    Ok(())
}

pub fn create_atoms(sim: &mut Sim, a: &Args) -> Result<()> {
    let t = a.int(0, "an atom type")?;
    if t < 1 || t as usize > sim.ntypes {
        return Err(
            Diag::new(format!("expected an atom type in 1..{}", sim.ntypes))
                .word(a.w[0].text.clone()),
        );
    }
    let style = a.word(1, "a style (single, random)")?;
    if style == "random" {
        return create_atoms_random(sim, a, t as i32);
    }
    if style == "box" || style == "region" {
        return create_atoms_lattice(sim, a, t as i32, style == "region");
    }
    if style != "single" {
        if style == "mesh" {
            return Err(Diag::new("sable does not support create_atoms mesh yet").word(style));
        }
        return Err(a.unknown_keyword(1, &["single", "random", "box", "region"]));
    }
    let mut p = V3::new(a.f64(2, "x")?, a.f64(3, "y")?, a.f64(4, "z")?);
    let mut lattice_units = true;
    let mut remap = false;
    let mut k = 5;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "units" => {
                lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice";
                k += 2;
            }
            "remap" => {
                remap = a.yes_no(k + 1, "remap")?;
                k += 2;
            }
            w @ ("mol" | "basis" | "ratio" | "subset" | "var" | "set" | "rotate" | "overlap"
            | "maxtry") => {
                return Err(
                    Diag::new("sable does not support this create_atoms keyword yet").word(w),
                )
            }
            _ => return Err(a.unknown_keyword(k, &["units", "remap"])),
        }
    }
    if lattice_units {
        let s = sim.lattice.spacing;
        p = V3::new(p.x * s[0], p.y * s[1], p.z * s[2]);
    }
    let d = sim.domain()?.clone();
    let mut image = [0; 3];
    if remap {
        for k in 0..3 {
            if d.periodic(k) {
                let l = d.boxhi[k] - d.boxlo[k];
                // one box length per step, as LAMMPS: bounded so that the loop ends
                if ((p[k] - d.boxlo[k]) / l).abs() > 1.0e6 {
                    return Err(Diag::new(format!(
                        "the point is more than a million box lengths away along {}: remap cannot bring it into the box",
                        ["x", "y", "z"][k]
                    ))
                    .word(a.w[2 + k].text.clone()));
                }
            }
        }
        d.remap(&mut p, &mut image);
    }
    let inside = (0..3).all(|k| p[k] >= d.boxlo[k] && p[k] < d.boxhi[k]);
    let mut created = 0;
    if inside {
        add_default_atom(sim, t as i32, p, image)?;
        created = 1;
    }
    sim.out.line(&format!("Created {created} atoms"));
    if created == 0 {
        sim.warn("create_atoms single: the point is outside the box, no atom created (use remap yes for periodic dimensions)");
    }
    Ok(())
}

/// One atom of atom_style sphere with LAMMPS's defaults (diameter 1, density 1, at rest), the
/// next atom ID (LAMMPS `tag_extend`: above the largest).
fn add_default_atom(sim: &mut Sim, type_: i32, x: V3, image: [i32; 3]) -> Result<()> {
    let radius = 0.5;
    let rmass = 4.0 * std::f64::consts::PI / 3.0 * radius * radius * radius;
    let tag = sim.atoms.max_tag() + 1;
    sim.atoms.push(NewAtom {
        tag,
        type_,
        x,
        v: V3::zeros(),
        omega: V3::zeros(),
        radius,
        rmass,
        image,
    });
    sim.natoms += 1;
    // a fix move whose group takes it (group all) gives it its original position
    crate::fix::move_fix::new_atoms(sim, sim.atoms.len() - 1)
}

/// `create_atoms TYPE box|region RID [basis M TYPE]... [units ...]` (LAMMPS
/// `CreateAtoms::add_lattice` and `loop_lattice`): every lattice site in the box (in the
/// region), looping k, j, i over the cells whose lattice-space bounding box covers the box
/// (cut to an inside region's bounding box) and m over the basis; a periodic side keeps one of
/// two images on the boundary (the box is shifted down by 1e-6 of its length on the low side,
/// 2e-6 on the high side, as LAMMPS's).
fn create_atoms_lattice(sim: &mut Sim, a: &Args, type_: i32, with_region: bool) -> Result<()> {
    let lat = sim.lattice.clone();
    if lat.basis.is_empty() {
        return Err(Diag::new(
            "create_atoms box and region place atoms on the lattice, and there is none: use the lattice command first",
        ));
    }
    let region = if with_region {
        let r = a.word(2, "a region ID")?;
        sim.prematch_region(r)?;
        Some(
            sim.regions
                .get(r)
                .ok_or_else(|| Diag::new("no region with this ID").word(r))?
                .clone(),
        )
    } else {
        None
    };
    let mut basistype = vec![type_; lat.basis.len()];
    let mut k = if with_region { 3 } else { 2 };
    // `subset N seed` / `ratio F seed`: (count or fraction, seed)
    let mut subset: Option<(Option<u64>, f64, i64)> = None;
    let mut var: Option<String> = None;
    let mut set_vars: [Option<String>; 3] = [None, None, None];
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "subset" => {
                let n = a.int_min(k + 1, 0, "the number of lattice sites to fill")? as u64;
                let seed = a.int_range(k + 2, 1, 900_000_000, "a random seed (1 to 900000000)")?;
                subset = Some((Some(n), 0.0, seed));
                k += 3;
            }
            "ratio" => {
                let f = a.f64(k + 1, "the fraction of lattice sites to fill")?;
                if !(0.0..=1.0).contains(&f) {
                    return Err(Diag::new(
                        "expected a fraction from 0 to 1 (LAMMPS: Illegal create_atoms command)",
                    )
                    .word(a.w[k + 1].text.clone()));
                }
                let seed = a.int_range(k + 2, 1, 900_000_000, "a random seed (1 to 900000000)")?;
                subset = Some((None, f, seed));
                k += 3;
            }
            "var" => {
                let v = a.word(k + 1, "the name of an equal-style variable")?;
                match sim.vars.map.get(v) {
                    Some(crate::input::variables::Var::Equal { .. }) => {}
                    Some(other) => {
                        return Err(Diag::new(format!(
                            "create_atoms var needs an equal-style variable, not a {}-style one",
                            other.style()
                        ))
                        .word(v))
                    }
                    None => return Err(Diag::new("no variable with this name").word(v)),
                }
                var = Some(v.to_string());
                k += 2;
            }
            "set" => {
                let dim = a.choice(k + 1, "x, y or z", &["x", "y", "z"])?;
                let v = a.word(k + 2, "the name of an internal-style variable")?;
                if !matches!(
                    sim.vars.map.get(v),
                    Some(crate::input::variables::Var::Internal { timer: false, .. })
                ) {
                    return Err(Diag::new(
                        "create_atoms set needs an internal-style variable (variable NAME internal 0)",
                    )
                    .word(v));
                }
                set_vars[(dim.as_bytes()[0] - b'x') as usize] = Some(v.to_string());
                k += 3;
            }
            "basis" => {
                let m = a.int_range(k + 1, 1, lat.basis.len() as i64, "a basis atom")?;
                let t = a.int_range(k + 2, 1, sim.ntypes as i64, "an atom type")?;
                basistype[m as usize - 1] = t as i32;
                k += 3;
            }
            // units only scales single and random positions and overlap
            "units" => {
                a.choice(k + 1, "units", &["box", "lattice"])?;
                k += 2;
            }
            w @ ("mol" | "rotate" | "remap" | "overlap" | "maxtry") => {
                return Err(Diag::new(format!(
                    "sable does not support this create_atoms keyword with {} yet",
                    a.w[1].text
                ))
                .word(w))
            }
            _ => {
                return Err(
                    a.unknown_keyword(k, &["basis", "units", "subset", "ratio", "var", "set"])
                )
            }
        }
    }
    if set_vars.iter().any(|v| v.is_some()) && var.is_none() {
        return Err(Diag::new(
            "create_atoms set needs var (LAMMPS: Cannot use create_atoms set unless var is used)",
        )
        .word("set"));
    }
    let d = sim.domain()?.clone();
    const EPSILON: f64 = 1.0e-6;
    let (mut sublo, mut subhi) = (d.boxlo, d.boxhi);
    for k in 0..3 {
        if d.periodic(k) {
            let eps = (d.boxhi[k] - d.boxlo[k]) * EPSILON;
            sublo[k] -= eps;
            subhi[k] -= 2.0 * eps;
        }
    }
    let (mut blo, mut bhi) = (d.boxlo, d.boxhi);
    if let Some((rlo, rhi)) = region.as_ref().filter(|r| r.inside).and_then(|r| r.bbox()) {
        for k in 0..3 {
            if rlo[k] > blo[k] {
                blo[k] = if rlo[k] > bhi[k] { bhi[k] } else { rlo[k] };
            }
            if rhi[k] < bhi[k] {
                bhi[k] = if rhi[k] < blo[k] { blo[k] } else { rhi[k] };
            }
        }
    }
    let (mut lmin, mut lmax) = ([1.0e30f64; 3], [-1.0e30f64; 3]);
    for c in 0..8 {
        let p = [
            if c & 1 == 0 { blo[0] } else { bhi[0] },
            if c & 2 == 0 { blo[1] } else { bhi[1] },
            if c & 4 == 0 { blo[2] } else { bhi[2] },
        ];
        let q = lat.box2lattice(p);
        for k in 0..3 {
            lmin[k] = q[k].min(lmin[k]);
            lmax[k] = q[k].max(lmax[k]);
        }
    }
    // C's static_cast<int> truncates toward zero: one more cell below a negative minimum
    let lo: Vec<i64> = (0..3)
        .map(|k| lmin[k] as i64 - 1 - (lmin[k] < 0.0) as i64)
        .collect();
    let hi: Vec<i64> = (0..3).map(|k| lmax[k] as i64 + 1).collect();
    let ncells =
        (0..3).map(|k| (hi[k] - lo[k] + 1) as f64).product::<f64>() * lat.basis.len() as f64;
    if ncells > 2.0e9 {
        return Err(Diag::new(format!(
            "the box holds about {ncells:.3e} lattice sites: too many (LAMMPS: Create_atoms lattice size overflow)"
        )));
    }
    let first = sim.atoms.len();
    // the sites that pass, in LAMMPS's loop order (loop_lattice): then all of them, or the
    // subset LAMMPS's select_subset picks (RanMars seeded with the given seed)
    let mut sites: Vec<(i32, V3)> = Vec::new();
    for kk in lo[2]..=hi[2] {
        for j in lo[1]..=hi[1] {
            for i in lo[0]..=hi[0] {
                for (m, b) in lat.basis.iter().enumerate() {
                    let x = lat.lattice2box([i as f64 + b[0], j as f64 + b[1], kk as f64 + b[2]]);
                    let xv = V3::new(x[0], x[1], x[2]);
                    if region.as_ref().is_some_and(|r| !r.contains(&xv)) {
                        continue;
                    }
                    if let Some(v) = &var {
                        // CreateAtoms::vartest: the internal variables take the site, then the
                        // equal-style variable decides (0: no atom)
                        for (d, name) in set_vars.iter().enumerate() {
                            if let Some(name) = name {
                                if let Some(crate::input::variables::Var::Internal {
                                    value, ..
                                }) = sim.vars.map.get_mut(name)
                                {
                                    *value = x[d];
                                }
                            }
                        }
                        if crate::input::variables::compute_equal(sim, v)? == 0.0 {
                            continue;
                        }
                    }
                    if (0..3).any(|k| x[k] < sublo[k] || x[k] >= subhi[k]) {
                        continue;
                    }
                    sites.push((basistype[m], xv));
                }
            }
        }
    }
    let chosen = match subset {
        None => vec![true; sites.len()],
        Some((count, frac, seed)) => {
            let nlatt = sites.len();
            let n = match count {
                Some(n) => n as usize,
                None => (frac * nlatt as f64) as usize,
            };
            if n > nlatt {
                return Err(Diag::new(format!(
                    "subset {n} is more than the {nlatt} lattice sites (LAMMPS: Create_atoms subset size > # of lattice sites)"
                ))
                .word("subset"));
            }
            let mut r = crate::random::mars::RanMars::new(seed as i32).map_err(Diag::new)?;
            r.select_subset(n, nlatt)
        }
    };
    for ((t, xv), keep) in sites.into_iter().zip(chosen) {
        if keep {
            add_default_atom(sim, t, xv, [0; 3])?;
        }
    }
    sim.out
        .line(&format!("Created {} atoms", sim.atoms.len() - first));
    Ok(())
}

/// `create_atoms TYPE random N SEED REGION|NULL [overlap D] [maxtry M] [units box|lattice]`
/// (LAMMPS `CreateAtoms::add_random`): Park-Miller with LAMMPS's seed and 30 warm-up draws;
/// each atom up to `maxtry` (1000, LAMMPS's code; its doc says 10) tries of x, y, z uniform in the box (cut to the region's
/// bounding box when it is an inside region), accepted if inside the region and, with
/// `overlap`, farther than D (times the lattice spacing with units lattice) from every atom,
/// those just created included (minimum image across periodic sides).
fn create_atoms_random(sim: &mut Sim, a: &Args, type_: i32) -> Result<()> {
    let n = a.int_min(2, 0, "the number of atoms")?;
    let seed = a.int(3, "the random seed")?;
    if seed <= 0 || seed > i32::MAX as i64 {
        return Err(
            Diag::new("the seed must be a positive 32-bit integer").word(a.w[3].text.clone())
        );
    }
    let rname = a.word(4, "a region ID or NULL")?;
    let region = if rname == "NULL" {
        None
    } else {
        sim.prematch_region(rname)?;
        Some(
            sim.regions
                .get(rname)
                .ok_or_else(|| Diag::new("no region with this ID").word(rname))?
                .clone(),
        )
    };
    // maxtry: 1000 in LAMMPS's code (create_atoms.cpp DEFAULT_MAXTRY), though its doc page says 10
    let (mut overlap, mut maxtry, mut lattice_units) = (None, 1000, true);
    let mut k = 5;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "overlap" => {
                let d = a.f64(k + 1, "the overlap distance")?;
                if d <= 0.0 {
                    return Err(
                        Diag::new("expected an overlap distance > 0").word(a.w[k + 1].text.clone())
                    );
                }
                overlap = Some(d);
            }
            "maxtry" => maxtry = a.int_min(k + 1, 1, "the number of tries")?,
            "units" => lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice",
            w @ ("mol" | "basis" | "ratio" | "subset" | "var" | "set" | "rotate" | "remap") => {
                return Err(Diag::new(
                    "sable does not support this create_atoms keyword with random yet",
                )
                .word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["overlap", "maxtry", "units"])),
        }
        k += 2;
    }
    let odistsq = overlap.map(|d| {
        let d = if lattice_units {
            d * sim.lattice.spacing[0]
        } else {
            d
        };
        d * d
    });
    let d = sim.domain()?.clone();
    let (mut lo, mut hi) = (d.boxlo, d.boxhi);
    if let Some((rlo, rhi)) = region.as_ref().filter(|r| r.inside).and_then(|r| r.bbox()) {
        for k in 0..3 {
            lo[k] = lo[k].max(rlo[k]);
            hi[k] = hi[k].min(rhi[k]);
        }
    }
    if (0..3).any(|k| lo[k] > hi[k]) {
        return Err(Diag::new("the region does not overlap the box (LAMMPS: No overlap of box and region for create_atoms)").word(rname));
    }
    let mut r = crate::random::park::RanPark::new(seed as i32).map_err(Diag::new)?;
    for _ in 0..30 {
        r.uniform();
    }
    let first = sim.atoms.len();
    let mut ninsert = 0;
    for _ in 0..n {
        let mut placed = None;
        for _ in 0..maxtry {
            let x = V3::new(
                lo[0] + r.uniform() * (hi[0] - lo[0]),
                lo[1] + r.uniform() * (hi[1] - lo[1]),
                lo[2] + r.uniform() * (hi[2] - lo[2]),
            );
            if region.as_ref().is_some_and(|reg| !reg.contains(&x)) {
                continue;
            }
            if let Some(o) = odistsq {
                let close = sim.atoms.x.iter().any(|xi| {
                    let mut del = x - xi;
                    d.minimum_image(&mut del);
                    del.x * del.x + del.y * del.y + del.z * del.z < o
                });
                if close {
                    continue;
                }
            }
            placed = Some(x);
            break;
        }
        let Some(x) = placed else { continue };
        ninsert += 1;
        if (0..3).all(|k| x[k] >= d.boxlo[k] && x[k] < d.boxhi[k]) {
            add_default_atom(sim, type_, x, [0; 3])?;
        }
    }
    sim.out
        .line(&format!("Created {} atoms", sim.atoms.len() - first));
    if ninsert < n {
        sim.warn(&format!("Only inserted {ninsert} particles out of {n}"));
    }
    Ok(())
}

/// Parse `a`, `a:b`, `a*b`, `*`, `a:b:c` as LAMMPS's id/type ranges.
fn int_range(s: &str, max: i64) -> Option<(i64, i64, i64)> {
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
            for m in &mut sim.atoms.mask {
                *m &= !b;
            }
            return Ok(());
        }
        "clear" => {
            let b = sim.groups.require(id)?;
            for m in &mut sim.atoms.mask {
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
            sim.atoms.x.iter().map(|p| r.contains(p)).collect()
        }
        "type" => {
            let t: Vec<i64> = sim.atoms.type_.iter().map(|&t| t as i64).collect();
            select_by(&t, a, 2, "atom type", sim.ntypes as i64)?
        }
        "id" => {
            let max = sim.atoms.max_tag();
            select_by(&sim.atoms.tag.clone(), a, 2, "atom id", max)?
        }
        "empty" => vec![false; sim.atoms.len()],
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
    for (m, s) in sim.atoms.mask.iter_mut().zip(&sel) {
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

pub fn mass(_sim: &mut Sim, _a: &Args) -> Result<()> {
    Err(Diag::new(
        "atom_style sphere has a mass per atom, not per type: set it with 'set ... density' or 'set ... mass'",
    ))
}

pub fn set(sim: &mut Sim, a: &Args) -> Result<()> {
    let style = a.choice(
        0,
        "what to set (atom, type, group, region)",
        &["atom", "type", "group", "region"],
    )?;
    let id = a.word(1, "an ID or range")?;
    let n = sim.atoms.len();
    let sel: Vec<bool> = match style {
        "group" => {
            let b = sim.groups.require(id)?;
            sim.atoms.mask.iter().map(|m| m & b != 0).collect()
        }
        "region" => {
            sim.region(id)?;
            sim.prematch_region(id)?;
            let r = sim.region(id)?;
            sim.atoms.x.iter().map(|p| r.contains(p)).collect()
        }
        "atom" | "type" => {
            let max = if style == "atom" {
                sim.atoms.max_tag()
            } else {
                sim.ntypes as i64
            };
            let (lo, hi, _) = int_range(id, max).ok_or_else(|| {
                Diag::new(format!("expected an {style} ID or range (n, a*b, *)")).word(id)
            })?;
            (0..n)
                .map(|i| {
                    let v = if style == "atom" {
                        sim.atoms.tag[i]
                    } else {
                        sim.atoms.type_[i] as i64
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
            "diameter" | "density" | "mass" | "vx" | "vy" | "vz" | "x" | "y" | "z" | "type" => 1,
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
                *slot = Some(crate::input::variables::compute_atom(sim, name)?);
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
        let at = &mut sim.atoms;
        // LAMMPS counts the atoms changed for the type/* keywords, the atoms selected otherwise
        let mut made = count;
        match kw {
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
pub fn modern_porosity(a: &Args) -> Result<String> {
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
    let at = &sim.atoms;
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
    let n0 = sim.atoms.len();
    let mut n = n0;
    let (dead, mut k): (Vec<bool>, usize) = match style {
        "group" => {
            let b = sim.groups.require(a.word(1, "a group ID")?)?;
            (sim.atoms.mask.iter().map(|m| m & b != 0).collect(), 2)
        }
        "region" => {
            let rid = a.word(1, "a region ID")?;
            sim.region(rid)?;
            sim.prematch_region(rid)?;
            let r = sim.region(rid)?;
            (sim.atoms.x.iter().map(|p| r.contains(p)).collect(), 2)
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
            d.pbc(&mut sim.atoms);
            if let Some(keep) = d.keep_mask(&sim.atoms) {
                let lost: Vec<bool> = keep.iter().map(|k| !k).collect();
                let order = lammps_delete_order(&lost);
                sim.warn(&format!(
                    "delete_atoms overlap: {} atoms outside the fixed box faces are lost (as LAMMPS loses them)",
                    n - order.len()
                ));
                sim.atoms.permute(&order);
                n = sim.atoms.len();
            }
            // LAMMPS `delete_overlap`, over a full neighbor list in atom order: atom i of
            // group 1 goes if an atom j of group 2 is closer than the cutoff and, when j is an
            // atom of the box, j has not gone already; when the pair is close only across a
            // periodic side (j a ghost image in LAMMPS), i stays if it is also in group 2, j in
            // group 1 and i's ID is the larger. The distance is taken from the lower ID to the
            // higher, as LAMMPS takes it. Whether i goes depends only on which j qualify, not
            // on their order, so the candidates j come from a cell list (every pair within a
            // cutoff padded by 1e-9, the exact test below decides).
            let at = &sim.atoms;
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
            let v = crate::input::variables::compute_atom(sim, w)?;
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
    sim.atoms.permute(&order);
    if compress {
        for (i, t) in sim.atoms.tag.iter_mut().enumerate() {
            *t = i as i64 + 1;
        }
        if ndel > 0 {
            sim.neigh = Default::default();
            sim.neigh_lub = Default::default();
        }
    }
    sim.natoms = sim.atoms.len() as u64;
    sim.out.line(&format!(
        "Deleted {ndel} atoms, new total = {}",
        sim.atoms.len()
    ));
    Ok(())
}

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
                        crate::input::variables::compute_atom(sim, name)?
                    } else {
                        vec![crate::input::variables::compute_equal(sim, name)?; sim.atoms.len()]
                    };
                    let at = &mut sim.atoms;
                    for (i, dx) in shifts.iter().enumerate().take(at.len()) {
                        if at.mask[i] & bit != 0 {
                            at.x[i][dim] += s[dim] * dx;
                        }
                    }
                } else {
                    let delta = s[dim] * a.f64(2 + dim, "a displacement")?;
                    let at = &mut sim.atoms;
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
            let at = &mut sim.atoms;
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
            let at = &mut sim.atoms;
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
            let at = &mut sim.atoms;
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
    for i in 0..sim.atoms.len() {
        let (x, im) = (&mut sim.atoms.x[i], &mut sim.atoms.image[i]);
        d.remap(x, im);
    }
    Ok(())
}
