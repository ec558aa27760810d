//! fix, unfix, compute, uncompute, compute_modify.

use crate::error::{Diag, Result};
use crate::fix::{self, Fix};
use crate::input::args::Args;
use crate::sim::Sim;

fn check_id(id: &str, what: &str) -> Result<()> {
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(Diag::new(format!(
            "{what} IDs may contain only letters, digits and underscores"
        ))
        .word(id));
    }
    Ok(())
}

pub fn fix(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a fix ID")?;
    check_id(id, "fix")?;
    let group = a.word(1, "a group ID")?;
    let groupbit = sim.groups.require(group)?;
    let style = a.word(2, "a fix style")?;
    // LAMMPS allows fix property/atom before the box (it adds per-atom properties to the atom
    // style); every other fix needs the box
    if sim.sys.domain.is_none() && style != "property/atom" {
        return Err(Diag::new(
            "this command needs a simulation box: use create_box, read_data or read_restart first",
        ));
    }
    let rest = a.from(3);
    let header = format!("{id} {group}");
    let Some(entry) = fix::table::styles().get(style) else {
        let known: Vec<&str> = fix::table::styles().keys().copied().collect();
        return Err(crate::style::unknown_style(
            "fix",
            style,
            &known,
            fix::table::NOT_YET,
            "see docs/commands.md",
        ));
    };
    // errors in the arguments of a known style name the style: "fix pour: ..."
    let fa = fix::FixArgs {
        id,
        group,
        groupbit,
        args: &rest,
        header: &header,
    };
    let state =
        (entry.create)(sim, &fa).map_err(|e| e.in_command(a.origin, &format!("fix {style}")))?;
    if let Some(old) = sim.fixes.get(id) {
        if old.style != style {
            return Err(Diag::new(format!(
                "a fix with this ID already exists with style {}: replacing it needs the same style (LAMMPS rule)",
                old.style
            ))
            .word(id));
        }
    }
    let (origin, _) = sim.current.clone().unwrap_or_default();
    let f = Fix {
        info: fix::FixInfo {
            id: id.to_string(),
            group: group.to_string(),
            groupbit,
            style: style.to_string(),
            origin,
            text: a.joined(),
            column: None,
        },
        state,
    };
    let key = f.extra_key();
    let spec = f.state.column();
    sim.fixes.insert(id.to_string(), f);
    // its per-atom column: kept if the fix is being replaced by one of the same ID and style,
    // else created now and filled ([`fix::FixStyle::init_column`]); then a restart file's
    // column of a fix of the same ID and style takes its place (LAMMPS: same ID and style)
    if let Some(spec) = spec {
        let shaped = |sim: &Sim| {
            let n = sim.sys.atoms.len();
            sim.sys
                .atoms
                .extra(&key)
                .is_some_and(|e| e.width == spec.width && e.data.len() == spec.width * n)
        };
        let fill = |sim: &mut Sim| {
            if !shaped(sim) {
                sim.sys.atoms.remove_extra(&key);
            }
            let col = sim.sys.atoms.register_column(&key, spec.width);
            let f = sim.fixes.get_mut(id).expect("just inserted");
            f.column = Some(col);
            let c = fix::StepCtx::new(sim.sys.step, sim.sys.dt, f.groupbit, Some(col));
            f.state.init_column(&mut sim.sys, &c);
        };
        if !spec.restart {
            sim.sys.atoms.remove_extra(&key);
        }
        fill(sim);
        if spec.restart {
            crate::io::restart::claim_fix_array(sim, id, style);
            // an array of another shape (a restart file of another sable, a damaged file) is
            // not taken
            if shaped(sim) {
                sim.fixes[id].column = sim.sys.atoms.extra(&key).map(|e| e.id);
            } else {
                fill(sim);
            }
        }
    }
    crate::io::restart::claim_wall_origin(sim, id);
    Ok(())
}

pub(crate) fn unfix(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    let id = a.word(0, "a fix ID")?;
    let f = sim.fixes.shift_remove(id).ok_or_else(|| {
        let mut d = Diag::new("no fix with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.fixes.keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        d
    })?;
    sim.sys.atoms.remove_extra(&f.extra_key());
    Ok(())
}

pub fn compute(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a compute ID")?;
    check_id(id, "compute")?;
    let group = a.word(1, "a group ID")?;
    let groupbit = sim.groups.require(group)?;
    if sim.computes.contains_key(id) {
        return Err(
            Diag::new("a compute with this ID already exists (use uncompute first)").word(id),
        );
    }
    let c = crate::compute::table::create(sim, id, group, groupbit, &a.from(2))?;
    sim.computes.insert(id.to_string(), c);
    Ok(())
}

pub(crate) fn uncompute(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    let id = a.word(0, "a compute ID")?;
    let c = sim
        .computes
        .shift_remove(id)
        .ok_or_else(|| Diag::new("no compute with this ID").word(id))?;
    sim.sys.atoms.remove_extra(&c.extra_key());
    Ok(())
}

pub fn compute_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a compute ID")?;
    if !sim.computes.contains_key(id) {
        let mut d = Diag::new("no compute with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.computes.keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        return Err(d);
    }
    if a.len() < 3 {
        return Err(Diag::new(
            "expected a keyword and a value: dynamic/dof yes|no, extra/dof N",
        ));
    }
    let mut k = 1;
    let mut note = None;
    while k < a.len() {
        let kw = a.word(k, "a keyword")?;
        let c = sim.computes.get_mut(id).unwrap();
        let style = c.style.clone();
        match (kw, c.state.dof_settings()) {
            ("dynamic/dof" | "dynamic", Some(d)) => {
                d.dynamic = a.yes_no(k + 1, kw)?;
                if kw == "dynamic" {
                    let v = a.w[k + 1].text.as_str();
                    note = Some(format!(
                        "legacy 'compute_modify {id} dynamic {v}' means '{}' in LAMMPS 2025",
                        modern_compute_modify_words(&[id, "dynamic", v])
                    ));
                }
                k += 2;
            }
            ("extra/dof" | "extra", Some(d)) => {
                d.extra_dof = a.f64(k + 1, "the extra degrees of freedom")?;
                k += 2;
            }
            ("dynamic/dof" | "dynamic" | "extra/dof" | "extra", None) => {
                return Err(Diag::new(format!(
                    "compute {id} (style {style}) has no degrees of freedom to modify"
                ))
                .word(kw))
            }
            _ => return Err(a.unknown_keyword(k, &["dynamic/dof", "extra/dof"])),
        }
    }
    if let Some(n) = note {
        sim.note_once(&n);
    }
    Ok(())
}

/// 2013 `compute_modify` keywords and their LAMMPS 2025 names (LAMMPS 2025 rejects the old ones:
/// "Compute thermo_temp temp does not support compute_modify dynamic command").
pub(crate) const LEGACY_COMPUTE_MODIFY: &[(&str, &str)] =
    &[("dynamic", "dynamic/dof"), ("extra", "extra/dof")];

/// `compute_modify ID KEYWORD VALUE ...` (`words`: the words after `compute_modify`) with every
/// 2013 keyword renamed to its 2025 name. Shared by the note of [`compute_modify`] and
/// `sable translate`.
pub(crate) fn modern_compute_modify_words(words: &[&str]) -> String {
    let mut out = vec!["compute_modify"];
    for (k, w) in words.iter().enumerate() {
        let renamed = if k % 2 == 1 {
            LEGACY_COMPUTE_MODIFY
                .iter()
                .find(|(old, _)| old == w)
                .map(|(_, new)| *new)
        } else {
            None
        };
        out.push(renamed.unwrap_or(w));
    }
    out.join(" ")
}

/// Check the keywords of `compute_modify` (`a`: the words after it) as [`compute_modify`] does,
/// without the computes of a run (which `sable translate` does not have), and return the line in
/// LAMMPS 2025 syntax.
pub(crate) fn modern_compute_modify(a: &Args) -> Result<String> {
    a.word(0, "a compute ID")?;
    if a.len() < 3 {
        return Err(Diag::new(
            "expected a keyword and a value: dynamic/dof yes|no, extra/dof N",
        ));
    }
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            kw @ ("dynamic/dof" | "dynamic") => {
                a.yes_no(k + 1, kw)?;
            }
            "extra/dof" | "extra" => {
                a.f64(k + 1, "the extra degrees of freedom")?;
            }
            _ => return Err(a.unknown_keyword(k, &["dynamic/dof", "extra/dof"])),
        }
        k += 2;
    }
    let words: Vec<&str> = a.w.iter().map(|w| w.text.as_str()).collect();
    Ok(modern_compute_modify_words(&words))
}
