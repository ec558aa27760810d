//! Force field, neighbor lists and time: pair_style, pair_coeff, neighbor, neigh_modify,
//! timestep, reset_timestep.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pair::{type_bounds, PairStyles};
use crate::sim::Sim;

pub fn pair_style(sim: &mut Sim, a: &Args) -> Result<()> {
    let new = PairStyles::parse(a, sim.ntypes)?;
    for w in &new.warnings {
        sim.warn(w);
    }
    let same_gran_alone = new.hybrid.is_none()
        && sim.pair_hybrid.is_none()
        && sim.lubricate.is_none()
        && matches!((&sim.pair, &new.gran), (Some(o), Some(n)) if o.style == n.style);
    let same_lub_alone = new.hybrid.is_none()
        && sim.pair_hybrid.is_none()
        && sim.pair.is_none()
        && new.gran.is_none()
        && sim.lubricate.is_some()
        && new.lub.is_some();
    if same_gran_alone {
        // LAMMPS: the same style again only re-reads the settings; coefficients and the
        // contact history are kept (the 2013 vibration deck does this after read_restart).
        let (old, n) = (sim.pair.as_mut().unwrap(), new.gran.unwrap());
        old.law = n.law;
        old.p = n.p;
    } else if same_lub_alone {
        // (LAMMPS `PairLubricate::settings`: the type pairs set take the new global cutoffs)
        sim.lubricate
            .as_mut()
            .unwrap()
            .reset_settings(new.lub.unwrap());
    } else {
        // a new style: LAMMPS deletes the old one, its coefficients with it
        sim.pair = new.gran;
        sim.lubricate = new.lub;
        sim.pair_hybrid = new.hybrid;
        sim.sys.neigh.history = None;
        sim.sys.neigh.built = false;
        sim.sys.neigh_lub = Default::default();
    }
    Ok(())
}

/// `pair_coeff I J [args]`, or in a hybrid `pair_coeff I J STYLE [args]` (LAMMPS
/// `PairHybrid::coeff`: with plain `hybrid` the type pair is assigned to this sub-style alone,
/// with `hybrid/overlay` it is added to those it has; `none` clears it).
pub fn pair_coeff(sim: &mut Sim, a: &Args) -> Result<()> {
    let n = sim.ntypes;
    if sim.pair.is_none() && sim.lubricate.is_none() {
        return Err(Diag::new(
            "pair_coeff needs a pair style: use pair_style first",
        ));
    }
    if let Some(h) = sim.pair_hybrid.clone() {
        let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, n)?;
        let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, n)?;
        let style = a.word(
            2,
            &format!(
                "the sub-style of pair_style {}: one of {}, or none",
                h.name(),
                h.subs.join(", ")
            ),
        )?;
        if style != "none" && !h.subs.iter().any(|s| s == style) {
            return Err(Diag::new(format!(
                "expected a sub-style of pair_style {}: one of {}, or none",
                h.name(),
                h.subs.join(", ")
            ))
            .word(style));
        }
        let is_gran = sim.pair.as_ref().is_some_and(|p| p.style == style);
        let is_lub = style == "lubricate";
        let rest = a.from(3);
        // the sub-style's own checks first, then the hybrid bookkeeping
        if is_gran {
            rest.count(0, 0, "nothing after the granular sub-style's name")?;
        }
        if is_lub {
            let l = sim.lubricate.as_mut().unwrap();
            l.fit(n);
            let count = l.coeff(ilo, ihi, jlo, jhi, &rest)?;
            if count == 0 {
                return Err(Diag::new("these type ranges select no pair I <= J").word(a.joined()));
            }
        } else if style == "none" {
            rest.count(0, 0, "nothing after none")?;
        }
        if let Some(g) = sim.pair.as_mut() {
            g.fit(n);
        }
        if let Some(l) = sim.lubricate.as_mut() {
            l.fit(n);
        }
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                if let Some(g) = sim.pair.as_mut() {
                    if is_gran {
                        g.coeff_set[i][j] = true;
                    } else if !h.overlay || style == "none" {
                        g.coeff_set[i][j] = false;
                    }
                }
                if let Some(l) = sim.lubricate.as_mut() {
                    if !is_lub && (!h.overlay || style == "none") {
                        l.set[i][j] = false;
                    }
                }
            }
        }
        return Ok(());
    }
    if let Some(p) = sim.pair.as_mut() {
        return p.coeff(a, n);
    }
    let l = sim.lubricate.as_mut().unwrap();
    l.fit(n);
    let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, n)?;
    let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, n)?;
    if l.coeff(ilo, ihi, jlo, jhi, &a.from(2))? == 0 {
        return Err(Diag::new("these type ranges select no pair I <= J").word(a.joined()));
    }
    Ok(())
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
