//! What a run must compute, decided once from the deck's state before the run starts.
//!
//! LAMMPS's granular sub-models declare what they need (history size, rotation) and the model sums
//! it; sable does the same at the level of the whole deck: the plan knows whether pair shear
//! history, torques and rotation are needed, and the engine allocates and computes only that.
//! `sable check` prints it; every left-out item says why.

pub mod readers;

use crate::pair::gran::GranParams;
use crate::pair::GranLaw;
use crate::pointers::Pointers;
use crate::sim::Sim;

#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// the pair law and its coefficients, None without a pair style
    pub pair: Option<(GranLaw, GranParams)>,
    /// `pair_style granular`'s models per type pair (alone or in a hybrid), None without it
    /// or when its models are refused (the run's checks then give the error)
    pub models: Option<std::sync::Arc<crate::engine::physics::granular::PairModels>>,
    /// compute the tangential (friction) part of pair contacts
    pub pair_tangential: bool,
    /// keep per-pair shear history
    pub pair_history: bool,
    /// the group of `fix freeze` (0: none): contacts with its beads take the other bead's mass
    pub freeze_bit: u32,
    /// compute torques and integrate angular velocity
    pub rotation: bool,
    /// contacts read angular velocity: it is integrated, or some bead spins (its spin then stays
    /// as it is, as under LAMMPS's `fix nve`, and still enters the contact velocity)
    pub omega: bool,
    pub skin: f64,
    /// LAMMPS's neighbor bin size: half its largest neighbor cutoff (for the owner of a pair
    /// in its list, [`crate::engine::neighbor::OwnerRule`])
    pub lammps_binsize: f64,
    /// `pair lubricate` (alone or in a hybrid), None without it or when its settings are
    /// refused (the run's checks then give the error)
    pub lubricate: Option<crate::pair::lubricate::LubPlan>,
    /// pairs left out of the granular list: `neigh_modify exclude`, and in a plain hybrid the
    /// type pairs assigned to another sub-style
    pub gran_exclude: Vec<crate::engine::neighbor::Exclude>,
    /// pairs left out of the lubrication list: `neigh_modify exclude` and the type pairs
    /// lubricate is not assigned to
    pub lub_exclude: Vec<crate::engine::neighbor::Exclude>,
    /// every reader of results (thermo, dumps, fix ave/*, fix print) and what it needs: the
    /// torques, and on which steps the virials are summed
    pub readers: readers::Readers,
    /// what is computed and what is left out, and why
    pub notes: Vec<String>,
    /// the fixes of each hook, in definition order (LAMMPS `Modify::list_init`)
    pub hooks: crate::fix::HookLists,
}

impl Plan {
    pub fn new(sim: &Sim) -> Plan {
        let mut notes = Vec::new();
        let pair = sim.gran().map(|p| (p.law, p.p));
        let mut pair_tangential = false;
        let mut pair_history = false;
        if let Some((law, p)) = pair {
            // The Coulomb limit xmu*|Fn| bounds the tangential force: with xmu = 0 it is zero
            // whatever the history; without history the only tangential force is damping.
            pair_tangential = p.xmu > 0.0 && (law.has_history() && p.kt > 0.0 || p.gammat > 0.0);
            if keep("tangential") {
                pair_tangential = true;
            }
            pair_history = law.has_history() && pair_tangential;
            if !pair_tangential {
                notes.push(format!(
                    "pair {}: no tangential force (xmu = {}, gamma_t = {}): shear history and pair torques left out",
                    sim.gran().unwrap().style,
                    p.xmu,
                    p.gammat
                ));
            } else if pair_history {
                notes.push(
                    "pair: normal force, tangential spring with shear history, torques".into(),
                );
            } else {
                notes.push("pair: normal force, tangential damping (no history), torques".into());
            }
        }
        let models = sim
            .pair
            .as_deref()
            .and_then(crate::pair::find::<crate::pair::granular::PairGranular>)
            .and_then(|g| g.table(sim.ntypes).ok());
        if let Some(t) = &models {
            pair_history = t.width > 0;
            notes.push(format!(
                "pair granular: {} model(s) over the type pairs, {} history value(s) per contact{}",
                t.models.len(),
                t.width,
                if t.models.iter().any(|m| m.beyond_contact()) {
                    " (JKR: contacts hold to the pull-off distance)"
                } else {
                    ""
                }
            ));
        }
        let models = models.map(std::sync::Arc::new);
        let integrates_omega = sim.fixes.values().any(|f| f.state.integrates_omega());
        // (`fix nve` moves the beads without turning them)
        let readers = readers::Readers::new(sim);
        let torque_readers: Vec<String> = readers
            .list
            .iter()
            .filter(|(_, n)| n.torque)
            .map(|(r, _)| r.to_string())
            .collect();
        let rotation = integrates_omega || !torque_readers.is_empty() || keep("rotation");
        if !integrates_omega && !torque_readers.is_empty() {
            notes.push(format!(
                "rotation: no fix integrates angular velocity, but {} read torques: torques computed",
                torque_readers.join(", ")
            ));
        }
        for (r, n) in &readers.list {
            // (thermo's `press` column, in LAMMPS's default thermo style, goes unsaid)
            if n.vatom || n.virial && *r != readers::Reader::Thermo {
                let what: Vec<&str> = n.names().into_iter().filter(|w| *w != "torques").collect();
                notes.push(format!(
                    "{r} reads {}: summed on its output steps",
                    what.join(" and ")
                ));
            }
        }
        let spins = sim
            .sys
            .atoms
            .omega
            .iter()
            .any(|w| w.x != 0.0 || w.y != 0.0 || w.z != 0.0);
        let omega = rotation || spins;
        if !rotation {
            notes.push(format!(
                "rotation: no fix integrates angular velocity and nothing reads torques: torques left out{}",
                if spins {
                    " (the beads' spins stay as they are and enter the contact velocities)"
                } else {
                    " (no bead spins: angular velocity left out of the contacts)"
                }
            ));
        }
        for f in sim.fixes.values() {
            notes.extend(f.state.plan_notes(&f.info));
            // LAMMPS's doc: atoms of fix move should not be integrated by another fix too
            if f.state.prescribes_motion() {
                for g in sim.fixes.values() {
                    if g.id != f.id
                        && g.state.time_integrate()
                        && sim
                            .sys
                            .atoms
                            .mask
                            .iter()
                            .any(|m| m & f.groupbit != 0 && m & g.groupbit != 0)
                    {
                        notes.push(format!(
                            "fix {} {}: atoms of group {} are also integrated by fix {} {} (group {}): they move twice per step, as in LAMMPS",
                            f.id, f.style, f.group, g.id, g.style, g.group
                        ));
                    }
                }
            }
        }
        let kept = kept();
        if kept.len() == ITEMS.len() {
            notes.push(
                "SABLE_PLAN=all: everything computed (tangential forces, history, torques, per-atom stress every step, wall history, lubrication with mu 0), to measure what the plan saves"
                    .into(),
            );
        } else if !kept.is_empty() {
            notes.push(format!(
                "SABLE_PLAN: computed although not needed: {} (to measure what the plan saves)",
                kept.join(", ")
            ));
        }
        if let Ok(v) = std::env::var("SABLE_PLAN") {
            for w in v.split(',').map(str::trim) {
                if w != "all" && !ITEMS.contains(&w) {
                    notes.push(format!(
                        "SABLE_PLAN: '{w}' is not an item (all, {}): ignored",
                        ITEMS.join(", ")
                    ));
                }
            }
        }
        let lubricate = crate::pair::lubricate::init_style::plan(sim).ok().flatten();
        let mut gran_exclude = sim.sys.neigh_settings.exclude.clone();
        let mut lub_exclude = sim.sys.neigh_settings.exclude.clone();
        let nt = sim.ntypes;
        if let (Some(_), Some(g)) = (sim.pair_hybrid(), sim.gran()) {
            for i in 1..=nt {
                for j in i..=nt {
                    if !crate::pair::PairStyle::is_set(g, i, j) {
                        gran_exclude
                            .push(crate::engine::neighbor::Exclude::Type(i as i32, j as i32));
                    }
                }
            }
        }
        if let Some(lp) = &lubricate {
            for i in 1..=nt {
                for j in i..=nt {
                    if !lp.on[(i - 1) * nt + j - 1] {
                        lub_exclude
                            .push(crate::engine::neighbor::Exclude::Type(i as i32, j as i32));
                    }
                }
            }
            let l = sim.lub().unwrap();
            let (vol, what) = crate::pair::lubricate::init_style::fluid_volume(sim, sim.sys.step);
            let phi =
                crate::pair::lubricate::volume_fraction(sim.sys.atoms.len() as f64, lp.rad, vol);
            let (r0, rt0) = l.isotropic(lp.rad, phi);
            notes.push(format!(
                "pair lubricate: mu {}, bead radius {}, pair terms {} (cutinner/cutoff per type pair), {}",
                l.mu,
                lp.rad,
                if !l.flag_hi {
                    "off".to_string()
                } else if l.flaglog {
                    "squeeze 1/h + log, shear and pump (flaglog 1)".to_string()
                } else {
                    "squeeze 1/h only (flaglog 0)".to_string()
                },
                if l.flagfld {
                    format!(
                        "isotropic FLD drag R0 = {}, RT0 = {} at volume fraction {phi:.4} ({} beads in {what}, volume {}{}), fluid {}",
                        g6(r0),
                        g6(rt0),
                        sim.sys.atoms.len(),
                        g6(vol),
                        if l.flag_vf { "" } else { "; flagVF 0: correction off" },
                        match &l.frame {
                            crate::pair::lubricate::FluidFrame::Lab => "at rest in the lab frame (as LAMMPS)".to_string(),
                            crate::pair::lubricate::FluidFrame::Wall(id) => format!("moving with the wall of fix {id}"),
                        }
                    )
                } else {
                    "no isotropic FLD terms (flagfld 0)".to_string()
                }
            ));
        }
        // mu = 0: every lubrication force and torque is 6 pi mu a (...) = 0 (pair terms and
        // FLD drag alike), so neither they nor their neighbor list are computed; adding the
        // zeros would change no bit of the forces (a sum is never -0.0)
        let lubricate = match lubricate {
            Some(lp) if lp.mu == 0.0 && !keep("lubricate") => {
                notes.push(
                    "pair lubricate: mu 0, so every lubrication force and torque is zero: not computed, no list for it"
                        .into(),
                );
                None
            }
            other => other,
        };
        Plan {
            readers,
            lubricate,
            gran_exclude,
            lub_exclude,
            pair,
            models,
            pair_tangential,
            pair_history,
            rotation,
            omega,
            freeze_bit: crate::fix::freeze_bit(sim),
            hooks: crate::fix::HookLists::new(&sim.fixes),
            skin: choose_skin(sim).0,
            lammps_binsize: 0.5 * crate::run::sort::cutneighmax(sim),
            notes,
        }
    }
}

impl Plan {
    /// What the pair loop is given of the plan.
    pub fn force_params(&self) -> crate::engine::force::Params {
        crate::engine::force::Params {
            pair: self.pair,
            pair_tangential: self.pair_tangential,
            rotation: self.rotation,
            omega: self.omega,
            freeze_bit: self.freeze_bit,
        }
    }
}

pub use crate::engine::force::{keep, ITEMS};

/// The items `SABLE_PLAN` asks to compute, for the plan's notes (empty when unset).
fn kept() -> Vec<&'static str> {
    ITEMS.iter().copied().filter(|i| keep(i)).collect()
}

/// The neighbor skin: the deck's, else LAMMPS's default for the units, unless that default is
/// tiny against the beads (the SI default 0.001 with the report's dimensionless d = 1 beads makes
/// LAMMPS rebuild its list almost every step). Then sable uses a tenth of the largest diameter:
/// the skin changes how often the list is rebuilt, never which contacts are found.
/// Returns the skin and, when sable chose it, the reason.
pub(crate) fn choose_skin(sim: &Sim) -> (f64, Option<String>) {
    if let Some(s) = sim.sys.neigh_settings.skin {
        return (s, None);
    }
    let default = sim.units.default_skin();
    let rmax_atoms = sim.sys.atoms.radius.iter().copied().fold(0.0, f64::max);
    let rmax_pour = sim
        .fixes
        .values()
        .filter_map(|f| f.state.max_insert_radius())
        .fold(0.0, f64::max);
    let auto = 0.2 * rmax_atoms.max(rmax_pour);
    if auto > default {
        (
            auto,
            Some(format!(
                "no 'neighbor' command: LAMMPS's default skin for units {} ({default}) would rebuild the \
                 neighbor list almost every step; sable uses {auto} (a tenth of the largest diameter): \
                 same contacts, fewer rebuilds",
                sim.units.name()
            )),
        )
    } else {
        (default, None)
    }
}

/// `%.6g`, for the notes
fn g6(v: f64) -> String {
    crate::printf::c_format("%.6g", v).unwrap_or_default()
}
