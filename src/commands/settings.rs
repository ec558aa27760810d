//! Settings: `units`, `atom_style`, `dimension`, `boundary` (each before the box is created),
//! `newton`, `comm_modify` and its 2013 name `communicate`, `atom_modify`, `package` (doc
//! `units.rst`, `atom_style.rst`, `dimension.rst`, `boundary.rst`, `newton.rst`,
//! `comm_modify.rst`, `atom_modify.rst`, `package.rst`).

use crate::domain::parse_boundary_word;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;
use crate::units::Units;

pub(super) fn no_box_yet(sim: &Sim, what: &str) -> Result<()> {
    if sim.sys.domain.is_some() && what == "create_box" {
        return Err(Diag::new(
            "the simulation box already exists (create_box, read_data and read_restart create it once)",
        ));
    }
    if sim.sys.domain.is_some() {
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
    sim.sys.dt = u.default_dt();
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
        if s == "granular" {
            // LAMMPS decks before 2010 (examples/pour of 2008) call it so; LAMMPS 2025 refuses
            // the name as well
            return Err(d.help(
                "atom_style granular is the pre-2010 name of atom_style sphere (with gran/hertzian and the old wall/gran words of those decks): write sphere",
            ));
        }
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

pub(crate) fn dimension(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "2|3")?;
    no_box_yet(sim, "dimension")?;
    // LAMMPS Domain: "Illegal simulation dimension" for anything but 2 or 3
    let d = a.int(0, "the dimension")?;
    if d != 2 && d != 3 {
        return Err(Diag::new("expected 2 or 3").word(a.w[0].text.clone()));
    }
    sim.dimension = d as usize;
    // LAMMPS Input::dimension: `reset_extra_dof` on every compute made before (thermo_temp)
    for c in sim.computes.values_mut() {
        if let Some(s) = c.state.dof_settings() {
            s.extra_dof = d as f64;
        }
    }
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
pub(crate) fn modern_communicate(a: &Args) -> Result<String> {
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
    // LAMMPS Comm::modify_params stops here when the neighbor style is not multi (in.granregion.
    // funnel does this with 'neighbor ... bin'); with no ghost atoms the mode changes nothing
    let multi =
        (0..a.len().saturating_sub(1)).any(|k| a.w[k].text == "mode" && a.w[k + 1].text == "multi");
    if multi && !sim.sys.neigh_settings.multi {
        sim.note_once(
            "comm_modify mode multi: LAMMPS 22 Jul 2025 stops here unless the neighbor style is multi (Cannot use comm mode 'multi' without 'multi' style neighbor lists); sable, with no ghost atoms, goes on",
        );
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
                // neighbor cutoff), used by the spatial sort (crates/sable-engine/src/sort.rs)
                let freq = a.int_min(k + 1, 0, "the sort frequency")?;
                let binsize = a.non_negative(k + 2, "the sort bin size")?;
                if sim.sys.sort.first_group {
                    return Err(Diag::new(
                        "atom_modify sort and first options cannot be used together (as in LAMMPS)",
                    )
                    .word(a.w[k].text.clone()));
                }
                sim.sys.sort.freq = freq;
                sim.sys.sort.binsize = binsize;
                k += 3;
            }
            "first" => {
                // accepted, no reordering; a group other than `all` turns sorting off, as LAMMPS
                let g = a.word(k + 1, "a group ID")?;
                sim.sys.sort.first_group = g != "all";
                if sim.sys.sort.first_group {
                    sim.sys.sort.freq = 0;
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
