//! `create_atoms` (doc `create_atoms.rst`, LAMMPS `src/create_atoms.cpp`): `single`, `box` and
//! `region` on the lattice, `random`.

use crate::atoms::{NewAtom, V3};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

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
    if d.dimension == 2 && p.z != 0.0 {
        return Err(Diag::new(
            "in 2d every atom sits at z = 0 (LAMMPS: Create_atoms single for 2d simulation requires z coord = 0.0)",
        )
        .word(a.w[4].text.clone()));
    }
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
    let tag = sim.sys.atoms.max_tag() + 1;
    sim.sys.atoms.push(NewAtom {
        tag,
        type_,
        x,
        v: V3::zeros(),
        omega: V3::zeros(),
        radius,
        rmass,
        image,
    });
    sim.sys.natoms += 1;
    // a fix move whose group takes it (group all) gives it its original position
    let last = sim.sys.atoms.len() - 1;
    crate::fix::set_arrays(sim, last)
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
    let mut lo: Vec<i64> = (0..3)
        .map(|k| lmin[k] as i64 - 1 - (lmin[k] < 0.0) as i64)
        .collect();
    let mut hi: Vec<i64> = (0..3).map(|k| lmax[k] as i64 + 1).collect();
    if d.dimension == 2 {
        // LAMMPS add_lattice: in 2d only the k = 0 plane of cells
        lo[2] = 0;
        hi[2] = 0;
    }
    let ncells =
        (0..3).map(|k| (hi[k] - lo[k] + 1) as f64).product::<f64>() * lat.basis.len() as f64;
    if ncells > 2.0e9 {
        return Err(Diag::new(format!(
            "the box holds about {ncells:.3e} lattice sites: too many (LAMMPS: Create_atoms lattice size overflow)"
        )));
    }
    let first = sim.sys.atoms.len();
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
                        if crate::input::variables::eval::compute_equal(sim, v)? == 0.0 {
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
        .line(&format!("Created {} atoms", sim.sys.atoms.len() - first));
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
    let zmid = d.boxlo[2] + 0.5 * (d.boxhi[2] - d.boxlo[2]);
    let mut r = crate::random::park::RanPark::new(seed as i32).map_err(Diag::new)?;
    for _ in 0..30 {
        r.uniform();
    }
    let first = sim.sys.atoms.len();
    let mut ninsert = 0;
    for _ in 0..n {
        let mut placed = None;
        for _ in 0..maxtry {
            let mut x = V3::new(
                lo[0] + r.uniform() * (hi[0] - lo[0]),
                lo[1] + r.uniform() * (hi[1] - lo[1]),
                lo[2] + r.uniform() * (hi[2] - lo[2]),
            );
            if d.dimension == 2 {
                // LAMMPS add_random: the z draw is made, then the atom goes on the plane
                x.z = zmid;
            }
            if region.as_ref().is_some_and(|reg| !reg.contains(&x)) {
                continue;
            }
            if let Some(o) = odistsq {
                let close = sim.sys.atoms.x.iter().any(|xi| {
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
        .line(&format!("Created {} atoms", sim.sys.atoms.len() - first));
    if ninsert < n {
        sim.warn(&format!("Only inserted {ninsert} particles out of {n}"));
    }
    Ok(())
}
