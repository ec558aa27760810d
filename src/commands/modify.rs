//! fix, unfix, compute, uncompute, compute_modify.

use super::args::Args;
use crate::compute::{Compute, ComputeKind};
use crate::error::{Diag, Result};
use crate::fix::{self, Fix, FixKind};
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

/// What the note of a 2013 wall adds for a curved wall (fix_wall_gran.rst: the 2025 models; the
/// 2013 kernels project the shear history on the tangent plane, LAMMPS 2025 rotates it).
const CURVED: &str = " on flat faces; on the curved one the 2013 law (computed) projects the shear history on the tangent plane where the 2025 line rotates it";

pub fn fix(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a fix ID")?;
    check_id(id, "fix")?;
    let group = a.word(1, "a group ID")?;
    let groupbit = sim.groups.require(group)?;
    let style = a.word(2, "a fix style")?;
    let rest = a.from(3);
    let header = format!("{id} {group}");
    // errors in the arguments of a known style name the style: "fix pour: ..."
    let in_style = |e: Diag| e.in_command(a.origin, &format!("fix {style}"));
    let kind = match style {
        "nve/sphere" => FixKind::NveSphere(
            fix::nve_sphere::NveSphere::parse(&rest, sim.dimension).map_err(in_style)?,
        ),
        "nve" => FixKind::Nve(fix::nve_sphere::Nve::parse(&rest).map_err(in_style)?),
        "freeze" => {
            // LAMMPS: "More than one fix freeze" (the pair styles read one freeze group)
            if let Some(other) = sim
                .fixes
                .values()
                .find(|f| matches!(f.kind, FixKind::Freeze(_)) && f.id != id)
            {
                return Err(Diag::new(format!(
                    "more than one fix freeze: fix {} already freezes group {} (the granular pair styles take one frozen group)",
                    other.id, other.group
                ))
                .word(id));
            }
            FixKind::Freeze(fix::freeze::Freeze::parse(&rest).map_err(in_style)?)
        }
        "gravity" => FixKind::Gravity(fix::gravity::Gravity::parse(&rest).map_err(in_style)?),
        "wall/gran" => {
            let w =
                fix::wall_gran::WallGran::parse(&rest, sim.pair.as_ref(), &header, sim.sys.step)
                    .map_err(in_style)?;
            if let fix::wall_gran::WallGeom::ZCylinder { .. } = w.geom {
                // LAMMPS: Cannot use wall in periodic dimension
                if let Some(d) = &sim.sys.domain {
                    if d.periodic(0) || d.periodic(1) {
                        return Err(in_style(
                            Diag::new(
                                "a zcylinder wall needs x and y non-periodic (LAMMPS: Cannot use wall in periodic dimension)",
                            )
                            .word("zcylinder"),
                        ));
                    }
                }
            }
            if let Some(m) = &w.modern_form {
                let curved = matches!(w.geom, fix::wall_gran::WallGeom::ZCylinder { .. });
                sim.note_once(&format!(
                    "legacy 'fix {header} wall/gran {}' (model from the pair style) means '{m}' in LAMMPS 2025{}",
                    rest.joined(),
                    if curved { CURVED } else { "" }
                ));
            }
            if let fix::wall_gran::WallLaw::Granular(m) = &w.law {
                if let Some(n) = m.note() {
                    sim.note_once(&n);
                }
            }
            FixKind::WallGran(Box::new(w))
        }
        "wall/gran/region" => {
            let w = fix::wall_gran_region::WallGranRegion::parse(
                &rest,
                sim.pair.as_ref(),
                &header,
                &sim.regions,
            )
            .map_err(in_style)?;
            if let Some(m) = &w.modern_form {
                let curved = matches!(w.region.shape, crate::domain::Shape::Cylinder { .. });
                sim.note_once(&format!(
                    "legacy 'fix {header} wall/gran/region {}' (model from the pair style) means '{m}' in LAMMPS 2025{}",
                    rest.joined(),
                    if curved { CURVED } else { "" }
                ));
            }
            if let fix::wall_gran::WallLaw::Granular(m) = &w.law {
                if let Some(n) = m.note() {
                    sim.note_once(&n);
                }
            }
            FixKind::WallGranRegion(Box::new(w))
        }
        "move" => FixKind::Move(Box::new(
            fix::move_fix::Move::parse(&rest, sim).map_err(in_style)?,
        )),
        "pour" => {
            let p = fix::pour::PourFix::parse(sim, &rest, groupbit, id).map_err(in_style)?;
            FixKind::Pour(Box::new(p))
        }
        "ave/time" => FixKind::AveTime(Box::new(
            fix::ave_time::AveTime::parse(sim, &rest, id).map_err(in_style)?,
        )),
        "ave/chunk" => FixKind::AveChunk(Box::new(
            fix::ave_chunk::AveChunk::parse(sim, &rest, id, group).map_err(in_style)?,
        )),
        "ave/atom" => FixKind::AveAtom(Box::new(
            fix::ave_atom::AveAtom::parse(sim, &rest).map_err(in_style)?,
        )),
        "print" => FixKind::Print(Box::new(
            fix::print::Print::parse(sim, &rest, id).map_err(in_style)?,
        )),
        s => {
            if fix::NOT_YET.contains(&s) {
                return Err(Diag::new("sable does not support this fix style yet")
                    .word(s)
                    .help("see docs/commands.md"));
            }
            let mut d = Diag::new(format!(
                "unknown fix style: expected one of {}",
                fix::styles().keys().copied().collect::<Vec<_>>().join(", ")
            ))
            .word(s);
            if let Some(h) = crate::error::did_you_mean(s, fix::styles().keys().copied()) {
                d = d.help(h);
            }
            return Err(d);
        }
    };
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
        id: id.to_string(),
        group: group.to_string(),
        groupbit,
        style: style.to_string(),
        kind,
        origin,
        text: a.joined(),
    };
    // per-atom arrays: created now (zero), or kept if the fix is being replaced by one of the
    // same ID and style, or restored from a restart file (LAMMPS: same ID and style)
    let width = match &f.kind {
        FixKind::WallGran(w) if w.has_history() => Some(3),
        FixKind::WallGranRegion(w) if w.has_history() => Some(fix::wall_gran_region::WIDTH),
        _ => None,
    };
    let key = f.extra_key();
    // fix ave/atom: its per-atom averages start at zero (LAMMPS keeps none in restart files)
    let averages = match &f.kind {
        FixKind::AveAtom(a) => Some(a.values.len()),
        _ => None,
    };
    sim.fixes.insert(id.to_string(), f);
    if let Some(nv) = averages {
        sim.sys.atoms.remove_extra(&key);
        sim.sys.atoms.extra_mut(&key, nv);
    }
    if let Some(width) = width {
        crate::io::restart::claim_fix_array(sim, id, style);
        // an array of another width (a restart file of another sable) starts again from zero
        if sim.sys.atoms.extra(&key).is_some_and(|e| e.width != width) {
            sim.sys.atoms.remove_extra(&key);
        }
        sim.sys.atoms.extra_mut(&key, width);
    }
    if style == "move" {
        // xoriginal: the unwrapped positions now, unless a restart file gives them back
        crate::fix::move_fix::store_xoriginal(sim, id);
        crate::io::restart::claim_fix_array(sim, id, style);
        // an array of another shape (a damaged or foreign file) is not taken
        let n = sim.sys.atoms.len();
        if sim
            .sys
            .atoms
            .extra
            .iter()
            .any(|e| e.owner == key && (e.width != 3 || e.data.len() != 3 * n))
        {
            sim.sys.atoms.remove_extra(&key);
            crate::fix::move_fix::store_xoriginal(sim, id);
        }
    }
    crate::io::restart::claim_wall_origin(sim, id);
    Ok(())
}

pub fn unfix(sim: &mut Sim, a: &Args) -> Result<()> {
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
    let mut notes = Vec::new();
    let c =
        Compute::parse(id, group, groupbit, &a.from(2), &mut |s| notes.push(s)).map_err(|e| {
            // errors in the arguments of a known style name the style: "compute stress/atom: ..."
            match a.get(2) {
                Some(s) if crate::compute::styles().contains_key(s) => {
                    e.in_command(a.origin, &format!("compute {s}"))
                }
                _ => e,
            }
        })?;
    for n in notes {
        sim.note_once(&n);
    }
    if let ComputeKind::StressAtom { temp: Some(t), .. } = &c.kind {
        if !sim.computes.contains_key(t) {
            return Err(Diag::new(
                "no compute with this ID (the temperature compute of stress/atom)",
            )
            .word(t.clone()));
        }
    }
    if let ComputeKind::Pressure { temp } = &c.kind {
        if !sim.computes.contains_key(temp) {
            return Err(
                Diag::new("no compute with this ID (the temperature compute of pressure)")
                    .word(temp.clone()),
            );
        }
    }
    if matches!(c.kind, ComputeKind::DisplaceAtom) {
        // reference: the unwrapped position now (LAMMPS ComputeDisplaceAtom constructor)
        let key = format!("compute:{id}");
        let d = sim.sys.domain()?.clone();
        let xu: Vec<[f64; 3]> = (0..sim.sys.atoms.len())
            .map(|i| {
                let u = d.unmap(&sim.sys.atoms.x[i], &sim.sys.atoms.image[i]);
                [u.x, u.y, u.z]
            })
            .collect();
        let e = sim.sys.atoms.extra_mut(&key, 3);
        for (i, u) in xu.iter().enumerate() {
            e.data[3 * i..3 * i + 3].copy_from_slice(u);
        }
    }
    let mut c = c;
    // what the LAMMPS constructors check and set up at definition
    let in_style = |e: Diag| e.in_command(a.origin, &format!("compute {}", c.style));
    match &mut c.kind {
        ComputeKind::Reduce(r) => r.resolve(sim).map_err(in_style)?,
        ComputeKind::CoordAtom(co) => {
            sim.groups.require(&co.group2).map_err(in_style)?;
            co.resolve(sim.ntypes).map_err(in_style)?;
        }
        ComputeKind::ContactAtom { group2 } => {
            sim.groups.require(group2).map_err(in_style)?;
        }
        _ => {}
    }
    let is_msd = matches!(c.kind, ComputeKind::Msd(_));
    sim.computes.insert(id.to_string(), c);
    if is_msd {
        crate::compute::msd::store_reference(sim, id)?;
    }
    Ok(())
}

pub fn uncompute(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    let id = a.word(0, "a compute ID")?;
    sim.computes
        .shift_remove(id)
        .ok_or_else(|| Diag::new("no compute with this ID").word(id))?;
    sim.sys.atoms.remove_extra(&format!("compute:{id}"));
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
        match (kw, &mut c.kind) {
            ("dynamic/dof" | "dynamic", ComputeKind::Temp { dynamic, .. }) => {
                *dynamic = a.yes_no(k + 1, kw)?;
                if kw == "dynamic" {
                    let v = a.w[k + 1].text.as_str();
                    note = Some(format!(
                        "legacy 'compute_modify {id} dynamic {v}' means '{}' in LAMMPS 2025",
                        modern_compute_modify_words(&[id, "dynamic", v])
                    ));
                }
                k += 2;
            }
            ("extra/dof" | "extra", ComputeKind::Temp { extra_dof, .. }) => {
                *extra_dof = a.f64(k + 1, "the extra degrees of freedom")?;
                k += 2;
            }
            ("dynamic/dof" | "dynamic" | "extra/dof" | "extra", _) => {
                return Err(Diag::new(format!(
                    "compute {id} (style {}) has no degrees of freedom to modify",
                    c.style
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
pub const LEGACY_COMPUTE_MODIFY: &[(&str, &str)] =
    &[("dynamic", "dynamic/dof"), ("extra", "extra/dof")];

/// `compute_modify ID KEYWORD VALUE ...` (`words`: the words after `compute_modify`) with every
/// 2013 keyword renamed to its 2025 name. Shared by the note of [`compute_modify`] and
/// `sable translate`.
pub fn modern_compute_modify_words(words: &[&str]) -> String {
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
pub fn modern_compute_modify(a: &Args) -> Result<String> {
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
