//! `velocity` (doc `velocity.rst`, LAMMPS `src/velocity.cpp`): `create`, `set`, `scale`, `ramp`,
//! `zero`. `create` draws from LAMMPS's Park-Miller generator in LAMMPS's order (`loop all`:
//! one triplet per atom ID 1..N, whether or not the atom is in the group; `loop local`: the
//! group's atoms in memory order after 100 warm-up draws; `loop geom`: the generator reset from
//! each atom's position), so the same seed gives LAMMPS's velocities.

use crate::atoms::V3;
use crate::error::{Diag, Result};
use crate::group::{omega, Members};
use crate::input::args::Args;
use crate::random::park::RanPark;
use crate::sim::Sim;

/// LAMMPS `Velocity` options.
struct Options {
    gaussian: bool,
    sum: bool,
    mom: bool,
    rot: bool,
    /// the temperature compute (`temp ID`), else one on the velocity group
    temp: Option<String>,
    loop_: Loop,
    lattice_units: bool,
}

#[derive(Clone, Copy, PartialEq)]
enum Loop {
    All,
    Local,
    Geom,
}

const KEYWORDS: &[&str] = &[
    "dist", "sum", "mom", "rot", "temp", "bias", "loop", "rigid", "units",
];

fn options(sim: &Sim, a: &Args, from: usize) -> Result<Options> {
    let mut o = Options {
        gaussian: false,
        sum: false,
        mom: true,
        rot: false,
        temp: None,
        loop_: Loop::All,
        lattice_units: true,
    };
    let mut k = from;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "dist" => {
                o.gaussian =
                    a.choice(k + 1, "the distribution", &["uniform", "gaussian"])? == "gaussian"
            }
            "sum" => o.sum = a.yes_no(k + 1, "sum")?,
            "mom" => o.mom = a.yes_no(k + 1, "mom")?,
            "rot" => o.rot = a.yes_no(k + 1, "rot")?,
            "temp" => {
                let id = a.word(k + 1, "a temperature compute ID")?;
                crate::compute::eval::require_temperature(sim, id)?;
                o.temp = Some(id.to_string());
            }
            "bias" => {
                if a.yes_no(k + 1, "bias")? {
                    return Err(Diag::new(
                        "bias yes needs a temperature compute with a bias (temp/partial, ...), which sable does not have",
                    )
                    .word("bias"));
                }
            }
            "loop" => {
                o.loop_ = match a.choice(k + 1, "the loop style", &["all", "local", "geom"])? {
                    "all" => Loop::All,
                    "local" => Loop::Local,
                    _ => Loop::Geom,
                }
            }
            "rigid" => {
                return Err(Diag::new("sable has no rigid-body fixes").word("rigid"));
            }
            "units" => {
                o.lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice"
            }
            _ => return Err(a.unknown_keyword(k, KEYWORDS)),
        }
        k += 2;
    }
    Ok(o)
}

/// The temperature of the group as LAMMPS's `ComputeTemp` gives it (sum m v^2 / (dof kB),
/// dof = 3 N - 3), or of the compute named by `temp`.
fn temperature(sim: &mut Sim, bit: u32, temp: &Option<String>) -> Result<f64> {
    if let Some(id) = temp {
        // LAMMPS Velocity: temperature->init(), setup(), then compute_scalar()
        crate::compute::eval::init(sim, id)?;
        return crate::compute::eval::scalar(sim, id);
    }
    let n = sim.sys.atoms.mask.iter().filter(|&&m| m & bit != 0).count();
    // the temp compute velocity makes (LAMMPS ComputeTemp::dof_compute): dim N - dim
    let dim = sim.dimension as f64;
    let dof = dim * n as f64 - dim;
    Ok(crate::compute::temperature(
        &sim.sys.atoms,
        bit,
        dof,
        sim.units.boltz(),
    ))
}

fn rescale(sim: &mut Sim, bit: u32, t_old: f64, t_new: f64) -> Result<()> {
    if t_old == 0.0 {
        return Err(Diag::new(
            "the group's temperature is 0: it cannot be rescaled (LAMMPS: Attempting to rescale a 0.0 temperature)",
        ));
    }
    let factor = (t_new / t_old).sqrt();
    for i in 0..sim.sys.atoms.len() {
        if sim.sys.atoms.mask[i] & bit != 0 {
            sim.sys.atoms.v[i] *= factor;
        }
    }
    Ok(())
}

/// LAMMPS `Velocity::zero_momentum`: v -= vcm.
fn zero_momentum(sim: &mut Sim, bit: u32) -> Result<()> {
    let g = Members::of(&sim.sys.atoms, sim.sys.domain.as_ref(), bit, None);
    if g.index.is_empty() {
        return Err(Diag::new(
            "the group has no atoms: its momentum cannot be zeroed",
        ));
    }
    let vcm = g.vcm(g.mass());
    let idx = g.index;
    for i in idx {
        let v = &mut sim.sys.atoms.v[i];
        v.x -= vcm.x;
        v.y -= vcm.y;
        v.z -= vcm.z;
    }
    Ok(())
}

/// LAMMPS `Velocity::zero_rotation`: v -= w x r about the centre of mass.
fn zero_rotation(sim: &mut Sim, bit: u32) -> Result<()> {
    let g = Members::of(&sim.sys.atoms, sim.sys.domain.as_ref(), bit, None);
    if g.index.is_empty() {
        return Err(Diag::new(
            "the group has no atoms: its angular momentum cannot be zeroed",
        ));
    }
    let xcm = g.xcm(g.mass());
    let w = omega(g.angmom(xcm), &g.inertia(xcm)).map_err(Diag::new)?;
    let d: Vec<(usize, V3)> = g.index.iter().map(|&i| (i, g.unwrapped(i) - xcm)).collect();
    for (i, d) in d {
        let v = &mut sim.sys.atoms.v[i];
        v.x -= w.y * d.z - w.z * d.y;
        v.y -= w.z * d.x - w.x * d.z;
        v.z -= w.x * d.y - w.y * d.x;
    }
    Ok(())
}

pub fn velocity(sim: &mut Sim, a: &Args) -> Result<()> {
    let g = a.word(0, "a group ID")?;
    let bit = sim.groups.require(g)?;
    if sim.sys.atoms.is_empty() {
        return Err(Diag::new(
            "velocity needs atoms: none exist yet (LAMMPS: Velocity command with no atoms existing)",
        ));
    }
    let style = a.word(1, "a velocity style (set, zero)")?;
    match style {
        "set" => set(sim, a, bit),
        "zero" => zero(sim, a, bit),
        "create" => create(sim, a, bit),
        "scale" => scale(sim, a, bit),
        "ramp" => ramp(sim, a, bit),
        _ => Err(a.unknown_keyword(1, &["set", "zero", "create", "scale", "ramp"])),
    }
}

/// `velocity G set vx vy vz [units] [sum]`: NULL leaves a component as it is.
fn set(sim: &mut Sim, a: &Args, bit: u32) -> Result<()> {
    let mut comp = [None; 3];
    for d in 0..3 {
        let w = a.word(2 + d, "a velocity component or NULL")?;
        if w.starts_with("v_") {
            return Err(Diag::new("sable does not support variables in velocity set yet").word(w));
        }
        comp[d] = a.f64_or_null(2 + d, "a velocity component")?;
    }
    let mut lattice_units = true;
    let mut sum = false;
    let mut k = 5;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "units" => {
                lattice_units = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice";
                k += 2;
            }
            "sum" => {
                sum = a.yes_no(k + 1, "sum")?;
                k += 2;
            }
            w @ ("dist" | "mom" | "rot" | "temp" | "bias" | "loop" | "rigid") => {
                return Err(Diag::new("this keyword is not used by velocity set").word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["units", "sum"])),
        }
    }
    let s = if lattice_units {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    for i in 0..sim.sys.atoms.len() {
        if sim.sys.atoms.mask[i] & bit == 0 {
            continue;
        }
        for d in 0..3 {
            if let Some(v) = comp[d] {
                let v = v * s[d];
                if sum {
                    sim.sys.atoms.v[i][d] += v;
                } else {
                    sim.sys.atoms.v[i][d] = v;
                }
            }
        }
    }
    Ok(())
}

/// `velocity G create T SEED [keywords]`.
fn create(sim: &mut Sim, a: &Args, bit: u32) -> Result<()> {
    let t_desired = a.f64(2, "the temperature")?;
    let seed = a.int(3, "the random seed")?;
    if seed <= 0 || seed > i32::MAX as i64 {
        return Err(
            Diag::new("the seed must be a positive 32-bit integer").word(a.w[3].text.clone())
        );
    }
    let o = options(sim, a, 4)?;
    let vhold: Option<Vec<V3>> = o.sum.then(|| sim.sys.atoms.v.clone());
    let draw = |r: &mut RanPark| -> [f64; 3] {
        if o.gaussian {
            [r.gaussian(), r.gaussian(), r.gaussian()]
        } else {
            [r.uniform() - 0.5, r.uniform() - 0.5, r.uniform() - 0.5]
        }
    };
    // LAMMPS Velocity::create: the z draw is made (the random stream is the same) but a 2d
    // run keeps vz = 0
    let vz_kept = if sim.dimension == 2 { 0.0 } else { 1.0 };
    let atoms = &mut sim.sys.atoms;
    let set = |atoms: &mut crate::atoms::Atoms, i: usize, v: [f64; 3]| {
        let factor = 1.0 / atoms.rmass[i].sqrt();
        atoms.v[i] = V3::new(v[0] * factor, v[1] * factor, vz_kept * (v[2] * factor));
    };
    match o.loop_ {
        Loop::All => {
            // one triplet for each ID 1..natoms: the IDs must be 1..N
            let n = atoms.len();
            let mut by_tag = vec![usize::MAX; n + 1];
            for (i, &t) in atoms.tag.iter().enumerate() {
                if t < 1 || t as usize > n || by_tag[t as usize] != usize::MAX {
                    return Err(Diag::new(
                        "velocity create loop all needs atom IDs 1 to N, each once (LAMMPS: Atom IDs must be consecutive for velocity create loop all): use loop geom",
                    ));
                }
                by_tag[t as usize] = i;
            }
            let mut r = RanPark::new(seed as i32).map_err(Diag::new)?;
            for &i in &by_tag[1..] {
                let v = draw(&mut r);
                if atoms.mask[i] & bit != 0 {
                    set(atoms, i, v);
                }
            }
        }
        Loop::Local => {
            // one process: the seed of rank 0
            let mut r = RanPark::new(seed as i32).map_err(Diag::new)?;
            for _ in 0..100 {
                r.uniform();
            }
            for i in 0..atoms.len() {
                if atoms.mask[i] & bit != 0 {
                    let v = draw(&mut r);
                    set(atoms, i, v);
                }
            }
        }
        Loop::Geom => {
            let mut r = RanPark::new(1).map_err(Diag::new)?;
            for i in 0..atoms.len() {
                if atoms.mask[i] & bit != 0 {
                    let x = atoms.x[i];
                    r.reset_coord(seed as i32, [x.x, x.y, x.z]);
                    let v = draw(&mut r);
                    set(atoms, i, v);
                }
            }
        }
    }
    if o.mom {
        zero_momentum(sim, bit)?;
    }
    if o.rot {
        zero_rotation(sim, bit)?;
    }
    let t = temperature(sim, bit, &o.temp)?;
    rescale(sim, bit, t, t_desired)?;
    if let Some(old) = vhold {
        for (i, vo) in old.iter().enumerate() {
            if sim.sys.atoms.mask[i] & bit != 0 {
                sim.sys.atoms.v[i] += vo;
            }
        }
    }
    Ok(())
}

/// `velocity G scale T`.
fn scale(sim: &mut Sim, a: &Args, bit: u32) -> Result<()> {
    let t_desired = a.f64(2, "the temperature")?;
    let o = options(sim, a, 3)?;
    let t = temperature(sim, bit, &o.temp)?;
    rescale(sim, bit, t, t_desired)
}

/// `velocity G ramp vdim vlo vhi dim clo chi`.
fn ramp(sim: &mut Sim, a: &Args, bit: u32) -> Result<()> {
    let vdim = match a.choice(2, "the velocity component", &["vx", "vy", "vz"])? {
        "vx" => 0,
        "vy" => 1,
        _ => 2,
    };
    let cdim = match a.choice(5, "the coordinate", &["x", "y", "z"])? {
        "x" => 0,
        "y" => 1,
        _ => 2,
    };
    let o = options(sim, a, 8)?;
    let s = if o.lattice_units {
        sim.lattice.spacing
    } else {
        [1.0; 3]
    };
    let (vlo, vhi) = (s[vdim] * a.f64(3, "vlo")?, s[vdim] * a.f64(4, "vhi")?);
    let (clo, chi) = (
        s[cdim] * a.f64(6, "the low coordinate")?,
        s[cdim] * a.f64(7, "the high coordinate")?,
    );
    for i in 0..sim.sys.atoms.len() {
        if sim.sys.atoms.mask[i] & bit != 0 {
            let fraction = ((sim.sys.atoms.x[i][cdim] - clo) / (chi - clo)).clamp(0.0, 1.0);
            let vramp = vlo + fraction * (vhi - vlo);
            if o.sum {
                sim.sys.atoms.v[i][vdim] += vramp;
            } else {
                sim.sys.atoms.v[i][vdim] = vramp;
            }
        }
    }
    Ok(())
}

/// `velocity G zero linear|angular`.
fn zero(sim: &mut Sim, a: &Args, bit: u32) -> Result<()> {
    let what = a.choice(2, "linear or angular", &["linear", "angular"])?;
    options(sim, a, 3)?;
    if what == "linear" {
        zero_momentum(sim, bit)
    } else {
        zero_rotation(sim, bit)
    }
}
