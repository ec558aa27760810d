//! Force field, neighbor lists and time: pair_style, pair_coeff, neighbor, neigh_modify,
//! timestep, reset_timestep.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// `pair_style NAME ...` (LAMMPS `Input::pair_style`): the same style again only re-reads its
/// settings, keeping its coefficients and the contact history; another style replaces it, and
/// its coefficients go with it.
pub fn pair_style(sim: &mut Sim, a: &Args) -> Result<()> {
    let name = a.word(0, "a pair style")?;
    crate::pair::table::entry_of(name)?;
    if let Some(p) = sim.pair.as_mut().filter(|p| p.style() == name) {
        if let Some(warnings) = p.settings(&a.from(1), sim.ntypes)? {
            for w in &warnings {
                sim.warn(w);
            }
            return Ok(());
        }
    }
    let (new, warnings) = crate::pair::table::create(a, sim.ntypes)?;
    for w in &warnings {
        sim.warn(w);
    }
    sim.pair = Some(new);
    sim.sys.neigh.history = None;
    sim.sys.neigh.built = false;
    sim.sys.neigh_lub = Default::default();
    Ok(())
}

/// `pair_coeff I J [args]`, or in a hybrid `pair_coeff I J STYLE [args]` (the style's
/// `coeff`).
pub fn pair_coeff(sim: &mut Sim, a: &Args) -> Result<()> {
    let n = sim.ntypes;
    let Some(p) = sim.pair.as_mut() else {
        return Err(Diag::new(
            "pair_coeff needs a pair style: use pair_style first",
        ));
    };
    p.coeff(a, n)
}

pub fn neighbor(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(2, 2, "SKIN bin|nsq|multi")?;
    let skin = a.non_negative(0, "the skin distance")?;
    let style = a.choice(
        1,
        "the neighbor style",
        &["bin", "nsq", "multi", "multi/old"],
    )?;
    if style != "bin" {
        sim.note_once(&format!(
            "neighbor style {style} is built as 'bin' (same pairs, faster)"
        ));
    }
    sim.sys.neigh_settings.skin = Some(skin);
    sim.neighbor_multi = style == "multi";
    Ok(())
}

pub fn neigh_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.is_empty() {
        return Err(Diag::new(
            "expected keywords: delay, every, check, once, ...",
        ));
    }
    let s = &mut sim.sys.neigh_settings;
    let mut k = 0;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "delay" => {
                s.delay = a.int_min(k + 1, 0, "the delay (steps)")?;
                k += 2;
            }
            "every" => {
                s.every = a.int_min(k + 1, 1, "every (steps)")?;
                k += 2;
            }
            "check" => {
                s.check = a.yes_no(k + 1, "check")?;
                k += 2;
            }
            "once" => {
                s.once = a.yes_no(k + 1, "once")?;
                k += 2;
            }
            "page" | "one" => {
                a.int_min(k + 1, 1, "a size")?;
                k += 2;
            }
            "binsize" => {
                a.non_negative(k + 1, "the bin size")?;
                k += 2;
            }
            "cluster" => {
                a.yes_no(k + 1, "cluster")?;
                k += 2;
            }
            "exclude" => {
                use crate::engine::neighbor::Exclude;
                match a.word(k + 1, "type, group, molecule/intra, molecule/inter or none")? {
                    "type" => {
                        let ntypes = sim.ntypes as i64;
                        let m = a.int_range(k + 2, 1, ntypes, "an atom type")? as i32;
                        let n = a.int_range(k + 3, 1, ntypes, "an atom type")? as i32;
                        s.exclude.push(Exclude::Type(m, n));
                        k += 4;
                    }
                    "group" => {
                        let g1 = a.word(k + 2, "a group ID")?.to_string();
                        let g2 = a.word(k + 3, "a group ID")?.to_string();
                        let (b1, b2) = (sim.groups.require(&g1)?, sim.groups.require(&g2)?);
                        s.exclude.push(Exclude::Group(b1, b2));
                        k += 4;
                    }
                    "none" => {
                        s.exclude.clear();
                        k += 2;
                    }
                    w @ ("molecule/intra" | "molecule/inter") => {
                        return Err(Diag::new(
                            "sable's atoms have no molecule IDs (atom_style sphere): expected type, group or none",
                        )
                        .word(w))
                    }
                    _ => {
                        return Err(a.unknown_keyword(
                            k + 1,
                            &["type", "group", "molecule/intra", "molecule/inter", "none"],
                        ))
                    }
                }
            }
            w @ ("include" | "collection/type" | "collection/interval") => {
                return Err(
                    Diag::new("sable does not support this neigh_modify keyword yet").word(w),
                )
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &[
                        "delay", "every", "check", "once", "page", "one", "binsize", "cluster",
                        "exclude",
                    ],
                ))
            }
        }
    }
    if s.every > 1 && s.delay % s.every != 0 {
        return Err(Diag::new(format!(
            "delay {} is not a multiple of every {}: expected a multiple (LAMMPS rule)",
            s.delay, s.every
        )));
    }
    Ok(())
}

pub fn timestep(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "dt")?;
    let dt = a.positive(0, "the time step")?;
    // LAMMPS FixMove::reset_dt, called once a run has been set up: the motion is a function of
    // (step - time origin) dt, which a new dt would make jump (LAMMPS refuses even the same dt)
    if sim.nruns > 0 {
        if let Some(f) = sim.fixes.values().find(|f| f.style == "move") {
            return Err(Diag::new(format!(
                "cannot change the time step after a run while fix {} move is defined (LAMMPS: \"Resetting timestep size is not allowed with fix move\"); unfix it first",
                f.id
            ))
            .word(a.w[0].text.clone()));
        }
    }
    // keep the elapsed time continuous (LAMMPS Update::update_time)
    sim.sys.atime = sim.time();
    sim.sys.atime_step = sim.sys.step;
    sim.sys.dt = dt;
    Ok(())
}

pub fn reset_timestep(sim: &mut Sim, a: &Args) -> Result<()> {
    let n = a.int_min(0, 0, "the new step number")?;
    let mut k = 1;
    let mut time = None;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "time" => {
                time = Some(a.non_negative(k + 1, "the time")?);
                k += 2;
            }
            _ => return Err(a.unknown_keyword(k, &["time"])),
        }
    }
    if let Some(f) = sim.fixes.values().find(|f| f.style == "pour") {
        return Err(Diag::new(format!(
            "cannot reset the timestep while the time-dependent fix {} ({}) is defined (LAMMPS refuses it too)",
            f.id, f.style
        )));
    }
    sim.sys.step = n;
    sim.sys.atime_step = n;
    if let Some(t) = time {
        sim.sys.atime = t;
    }
    Ok(())
}
