//! The run's stability checks, and the cause they name when a run blows up.
//!
//! Two checks stop a run whatever else: a bead whose position or velocity is not a finite
//! number, and a bead that moves farther than its radius in one step (beyond that, contacts are
//! crossed rather than resolved: no granular result means anything). A third, on the mechanical
//! energy, stops a run only when the time step explains the energy it gains (dt at half the
//! stability limit of a contact or beyond: no such run is physically fine), and otherwise only
//! warns: a run can gain energy for reasons no check can list (a fix the watch does not know, a
//! deck that changes velocities between runs), and a check must never stop a run that is
//! physically fine.
//!
//! When a run is stopped, the named cause must be the true one. A start with two beads at one
//! point, or deeply overlapping, throws them apart whatever the time step: the message says so,
//! and names the pair. Only when the start explains nothing is the time step, the damping, or
//! the stiffness of a wall named, from the contact time scales of src/scales.rs.
//!
//! `-stability stop|warn|off` on the command line: `warn` turns the stop on a bead moving farther
//! than its radius into a warning (non-finite values still stop: nothing after them means
//! anything), `off` checks nothing, as LAMMPS, and lets dumps write NaN.

use crate::error::{Diag, Result};
use crate::pointers::Pointers;
use crate::run::plan::Plan;
use crate::sim::Sim;

pub mod mode;

pub use mode::Mode;

/// A pair of beads that overlapped at the start of the run: (ids, centre distance, contact
/// distance r_i + r_j).
#[derive(Clone, Debug, PartialEq)]
struct StartOverlap {
    tags: (i64, i64),
    dist: f64,
    contact: f64,
    /// the last step at which a blow-up of one of the two beads is put down to this start:
    /// ten times the pair's release time pi sqrt(meff/kn) after it (the overlap is spent by
    /// then); for two beads at one point, the whole run
    until: i64,
}

/// What the checks of one run keep: the bad overlaps at its start, the energy watch.
pub struct Checks {
    mode: Mode,
    start: Vec<StartOverlap>,
    energy: EnergyWatch,
    warned_step: bool,
}

/// Pairs whose overlap at the start exceeds this fraction of their contact distance are named
/// as the cause of a blow-up (a 20 % overlap of equal beads is 40 % of a radius).
const DEEP_OVERLAP: f64 = 0.2;

impl Checks {
    /// At the end of a run's setup (the neighbor list built, the setup forces computed).
    pub fn new(sim: &Sim, plan: &Plan) -> Checks {
        let mut start = Vec::new();
        let a = &sim.sys.atoms;
        for_each_touching(sim, |_, i, j, dist, contact| {
            if dist <= 1e-9 * contact {
                start.push(StartOverlap {
                    tags: (a.tag[i], a.tag[j]),
                    dist,
                    contact,
                    until: i64::MAX,
                });
            } else if contact - dist > DEEP_OVERLAP * contact {
                // beads that overlap exert no force without a pair style: no cause then
                let Some((law, p)) = plan.pair else {
                    return;
                };
                let meff = a.rmass[i] * a.rmass[j] / (a.rmass[i] + a.rmass[j]);
                let mut kn = p.kn;
                if law == crate::pair::GranLaw::HertzHistory {
                    kn *= ((contact - dist) * a.radius[i] * a.radius[j] / contact).sqrt();
                }
                let release = std::f64::consts::PI * (meff / kn).sqrt();
                start.push(StartOverlap {
                    tags: (a.tag[i], a.tag[j]),
                    dist,
                    contact,
                    until: sim
                        .sys
                        .step
                        .saturating_add((10.0 * release / sim.sys.dt).ceil().min(1e15) as i64),
                });
            }
        });
        // the deepest first
        start.sort_by(|a, b| (a.dist / a.contact).total_cmp(&(b.dist / b.contact)));
        Checks {
            mode: sim.stability,
            start,
            energy: EnergyWatch::new(sim, plan),
            warned_step: false,
        }
    }

    /// After each step: every bead finite, none moved farther than its radius.
    pub(crate) fn after_step(&mut self, sim: &mut Sim, plan: &Plan) -> Result<()> {
        if self.mode == Mode::Off {
            return Ok(());
        }
        if let Some(i) = first_bad_atom(sim) {
            let finite = is_finite(sim, i);
            if finite && self.mode == Mode::Warn {
                if !self.warned_step {
                    self.warned_step = true;
                    let msg = format!(
                        "{} (-stability warn: the run goes on, and later contacts may be crossed)",
                        self.message(sim, i)
                    );
                    sim.warn_once(&msg);
                }
            } else {
                return Err(Diag::new(self.message(sim, i)).at_step(sim.sys.step));
            }
        }
        match self.energy.check(sim, plan) {
            Some(Verdict::Warn(w)) => sim.warn_once(&w),
            Some(Verdict::Stop(m)) if self.mode == Mode::Stop => {
                return Err(Diag::new(m).at_step(sim.sys.step))
            }
            Some(Verdict::Stop(m)) => {
                self.energy.warned = true;
                sim.warn_once(&format!("{m} (-stability warn: the run goes on)"));
            }
            None => {}
        }
        Ok(())
    }

    /// The message of a stop on atom `i`: what happened, and its true cause.
    fn message(&self, sim: &Sim, i: usize) -> String {
        format!(
            "the run went unstable: {}; {}",
            what_happened(sim, i),
            self.cause(sim, i)
        )
    }

    /// The true cause, in this order: two beads started at one point (nothing else then
    /// matters); a time step beyond a contact's stability limit; a deep overlap at the start
    /// of one of this bead's pairs, while its elastic energy is being released; the other time
    /// step causes; a fix move that sets this bead; else what to look for.
    fn cause(&self, sim: &Sim, i: usize) -> String {
        let tag = sim.sys.atoms.tag[i];
        let mine =
            |p: &&StartOverlap| (p.tags.0 == tag || p.tags.1 == tag) && sim.sys.step <= p.until;
        if let Some(p) = self.start.iter().filter(mine).find(|p| p.until == i64::MAX) {
            return format!(
                "cause: a bad start, not the time step: atoms {} and {} started at the same point (distance {}), where the contact has no direction and the force is kn times the whole contact distance {}; move or delete one of them (e.g. delete_atoms overlap)",
                p.tags.0, p.tags.1, g4(p.dist), g4(p.contact)
            );
        }
        let dt = dt_cause(sim);
        if let Some(c) = dt
            .as_ref()
            .filter(|c| c.contains("is beyond the stability limit"))
        {
            return c.clone();
        }
        if let Some(p) = self.start.iter().find(mine) {
            let deep = self.start.iter().filter(mine).count();
            return format!(
                "cause: a bad start, not the time step: atoms {} and {} started {:.0}% into each other (centres {} apart for a contact at {}), and their elastic energy, about kn delta^2/2, threw them apart; create the beads apart or remove the overlaps (delete_atoms overlap){}",
                p.tags.0,
                p.tags.1,
                100.0 * (1.0 - p.dist / p.contact),
                g4(p.dist),
                g4(p.contact),
                if deep > 1 {
                    format!(" ({deep} pairs of this bead overlapped that deeply at the start)")
                } else {
                    String::new()
                }
            );
        }
        if let Some(c) = dt {
            return c;
        }
        if !is_finite(sim, i) {
            if let Some(f) = sim
                .fixes
                .values()
                .find(|f| f.state.prescribes_motion() && sim.sys.atoms.mask[i] & f.groupbit != 0)
            {
                return format!(
                    "likely cause: the motion of fix {} move, which sets this atom's position and velocity (a variable of it not finite at this step?)",
                    f.id
                );
            }
        }
        likely_cause(sim)
    }
}

/// What went wrong with atom `i`, in words.
fn what_happened(sim: &Sim, i: usize) -> String {
    let a = &sim.sys.atoms;
    let (v, x, r) = (a.v[i], a.x[i], a.radius[i]);
    let what = if is_finite(sim, i) {
        format!(
            "moved {} in one step, more than its radius {} (speed {})",
            g4(v.norm() * sim.sys.dt),
            r,
            g4(v.norm())
        )
    } else {
        "has a non-finite position or velocity".to_string()
    };
    format!(
        "atom {} {what} at x = ({:.6}, {:.6}, {:.6})",
        a.tag[i], x.x, x.y, x.z
    )
}

/// The error for a non-finite atom met outside a run's checks (a dump written between runs),
/// with the same cause.
pub(crate) fn non_finite(sim: &Sim) -> Option<Diag> {
    if sim.stability == Mode::Off {
        return None;
    }
    let i = (0..sim.sys.atoms.len()).find(|&i| !is_finite(sim, i))?;
    Some(
        Diag::new(format!(
            "the run went unstable: {} (no dump written); {}",
            what_happened(sim, i),
            likely_cause(sim)
        ))
        .at_step(sim.sys.step),
    )
}

fn is_finite(sim: &Sim, i: usize) -> bool {
    finite(&sim.sys.atoms, i)
}

/// Atom `i`'s position and velocity are finite numbers.
fn finite(a: &crate::atoms::Atoms, i: usize) -> bool {
    let (v, x) = (a.v[i], a.x[i]);
    (v.x + v.y + v.z + x.x + x.y + x.z).is_finite()
}

/// The first atom that is not finite or moved farther than its radius in this step.
fn first_bad_atom(sim: &Sim) -> Option<usize> {
    let dt = sim.sys.dt;
    let a = &sim.sys.atoms;
    // (on the atoms alone: Sim is not Sync)
    let bad = |i: usize| !finite(a, i) || (a.radius[i] > 0.0 && a.v[i].norm() * dt > a.radius[i]);
    // chunks scanned in parallel, the lowest index kept (rayon's `find_first` checks a shared
    // flag at every item, which cost a tenth of a 2-thread step)
    const MIN_CHUNK: usize = 4096;
    if crate::threads::split(a.len(), MIN_CHUNK) {
        use rayon::prelude::*;
        let chunk = crate::threads::chunk_len(a.len(), MIN_CHUNK);
        (0..a.len().div_ceil(chunk))
            .into_par_iter()
            .filter_map(|c| (c * chunk..((c + 1) * chunk).min(a.len())).find(|&i| bad(i)))
            .min()
    } else {
        (0..a.len()).find(|&i| bad(i))
    }
}

/// Every pair of the granular neighbor list whose beads touch: (pair index, i, j, centre
/// distance, r_i + r_j). Nothing when the list does not match the atoms (no list yet).
fn for_each_touching(sim: &Sim, mut f: impl FnMut(usize, usize, usize, f64, f64)) {
    let (nl, a) = (&sim.sys.neigh, &sim.sys.atoms);
    if nl.offsets.len() != a.len() + 1 || nl.pi.len() != nl.npairs() {
        return;
    }
    for k in 0..nl.npairs() {
        let (i, j, d) = nl.del(k, &a.x);
        let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let contact = a.radius[i] + a.radius[j];
        if dist < contact {
            f(k, i, j, dist, contact);
        }
    }
}

/// Watches the mechanical energy of a run into which no fix puts energy: kinetic, rotational,
/// gravitational (from unwrapped positions, so that gravity along a periodic axis counts the
/// work it does) and the elastic energy of the bead-bead contacts (normal springs, Hooke
/// kn delta^2/2 or Hertz 2/5 kn sqrt(R*) delta^(5/2), and the tangential springs of the shear
/// history). Without input it can only decrease, up to velocity Verlet's O((w0 dt)^2) error;
/// a growth by more than 5 % stops the run when the time step explains it, and is otherwise
/// reported once, as a warning ([`EnergyWatch::check`]).
struct EnergyWatch {
    /// why it is off, None when on
    off: Option<String>,
    g: [f64; 3],
    e0: f64,
    pe_min: f64,
    natoms: usize,
    since: i64,
    warned: bool,
}

impl EnergyWatch {
    fn new(sim: &Sim, plan: &Plan) -> EnergyWatch {
        // energy input: a moving wall, atoms driven by fix move, a fluid that moves with a wall
        let mut off = None;
        for f in sim.fixes.values() {
            if let Some(why) = f.state.energy_input(&f.id) {
                off = Some(why);
            }
        }
        if let Some(l) = sim.lub() {
            if let crate::pair::lubricate::FluidFrame::Wall(id) = &l.frame {
                off = Some(format!(
                    "the lubricating fluid moves with the wall of fix {id}"
                ));
            }
        }
        if sim.stability == Mode::Off {
            off = Some("-stability off".into());
        }
        let g = crate::fix::total_gravity(sim);
        let mut e = EnergyWatch {
            off,
            g,
            e0: 0.0,
            pe_min: 0.0,
            natoms: 0,
            since: sim.sys.step,
            warned: false,
        };
        e.reset(sim, plan);
        e
    }

    fn unwrapped(sim: &Sim, i: usize) -> crate::atoms::V3 {
        match &sim.sys.domain {
            Some(d) => d.unmap(&sim.sys.atoms.x[i], &sim.sys.atoms.image[i]),
            None => sim.sys.atoms.x[i],
        }
    }

    fn potential(&self, x: &crate::atoms::V3) -> f64 {
        -(self.g[0] * x.x + self.g[1] * x.y + self.g[2] * x.z)
    }

    fn energy(&self, sim: &Sim, plan: &Plan) -> f64 {
        let a = &sim.sys.atoms;
        let mut e = 0.0;
        for i in 0..a.len() {
            let (v, w, r, m) = (a.v[i], a.omega[i], a.radius[i], a.rmass[i]);
            e += 0.5 * m * v.norm_squared()
                + 0.2 * m * r * r * w.norm_squared()
                + m * (self.potential(&Self::unwrapped(sim, i)) - self.pe_min);
        }
        e + elastic_energy(sim, plan)
    }

    fn reset(&mut self, sim: &Sim, plan: &Plan) {
        self.pe_min = (0..sim.sys.atoms.len())
            .map(|i| self.potential(&Self::unwrapped(sim, i)))
            .fold(f64::INFINITY, f64::min);
        if !self.pe_min.is_finite() {
            self.pe_min = 0.0;
        }
        self.e0 = self.energy(sim, plan);
        self.natoms = sim.sys.atoms.len();
        self.since = sim.sys.step;
    }

    /// Every 100 steps: whether the energy grew. It stops the run only when the time step
    /// explains the growth (a run with dt at half its stability limit or beyond is not fine);
    /// otherwise it warns, once.
    fn check(&mut self, sim: &Sim, plan: &Plan) -> Option<Verdict> {
        if self.off.is_some() || self.warned || sim.sys.step % 100 != 0 {
            return None;
        }
        if sim.sys.atoms.len() != self.natoms {
            // beads inserted or lost: a new reference
            self.reset(sim, plan);
            return None;
        }
        let e = self.energy(sim, plan);
        if e.is_nan() || e <= 1.05 * self.e0 + 1e-12 {
            return None;
        }
        let a = &sim.sys.atoms;
        let (i, _) = (0..a.len())
            .map(|i| (i, a.v[i].norm()))
            .fold((0, -1.0), |b, c| if c.1 > b.1 { c } else { b });
        let grew = format!(
            "the mechanical energy grew from {:.6e} to {:.6e} ({:+.1}%) between steps {} and {}, with no fix that adds energy (kinetic, rotational, gravitational and contact elastic energy counted); the fastest atom is {} at speed {:.4e}",
            self.e0,
            e,
            100.0 * (e / self.e0 - 1.0),
            self.since,
            sim.sys.step,
            a.tag[i],
            a.v[i].norm()
        );
        if let Some(cause) = dt_cause(sim) {
            return Some(Verdict::Stop(format!(
                "the run went unstable: {grew}; {cause}"
            )));
        }
        self.warned = true;
        Some(Verdict::Warn(format!(
            "{grew}. No time scale of the contacts explains it (the time step is well within their stability limits): energy put in by something this watch does not count (a wall's elastic energy is not counted)? The run goes on: it stops only on a non-finite value or a bead moving farther than its radius in one step (-stability off silences this)"
        )))
    }
}

/// What the energy watch found.
enum Verdict {
    Warn(String),
    Stop(String),
}

/// The elastic energy of the bead-bead contacts: the normal springs (Hooke kn delta^2/2, Hertz
/// 2/5 kn sqrt(R*) delta^(5/2), the integral of LAMMPS's kn delta sqrt(delta R*)) and the
/// tangential springs of the shear history (kt |s|^2/2, scaled by sqrt(delta R*) for Hertz).
fn elastic_energy(sim: &Sim, plan: &Plan) -> f64 {
    let Some((law, p)) = plan.pair else {
        return 0.0;
    };
    let hertz = law == crate::pair::GranLaw::HertzHistory;
    let hist = sim
        .sys
        .neigh
        .history
        .as_ref()
        .filter(|h| h.len() == sim.sys.neigh.npairs());
    let r = &sim.sys.atoms.radius;
    let mut e = 0.0;
    for_each_touching(sim, |k, i, j, dist, contact| {
        let delta = contact - dist;
        let poly = if hertz {
            (delta * r[i] * r[j] / contact).sqrt()
        } else {
            1.0
        };
        e += if hertz { 0.4 } else { 0.5 } * p.kn * delta * delta * poly;
        if let Some(h) = hist {
            let s = h[k];
            e += 0.5 * p.kt * poly * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        }
    });
    e
}

/// The likely cause of a blow-up when the start does not explain it, from the contact models
/// (src/scales.rs).
pub(crate) fn likely_cause(sim: &Sim) -> String {
    dt_cause(sim).unwrap_or_else(|| format!(
        "the time step ({}) is within the stability limits of the contacts ('sable check' gives the time scales): look for a force that grows without bound (a wall too soft for the impact, so that beads sink into it; a fix moving atoms too fast; beads inserted into each other)",
        sim.sys.dt
    ))
}

/// The time step as the cause, when it is: at least half the stability limit 2/sqrt(kn/meff)
/// of a contact (a contact then lasts fewer than about three steps, and velocity Verlet gains
/// energy from it), a damping gamma_n dt >= 1, or beyond the stability limit of the
/// lubrication drag.
pub(crate) fn dt_cause(sim: &Sim) -> Option<String> {
    let b = crate::scales::bead(sim)?;
    for c in crate::scales::contacts(sim, &b) {
        let w0 = c.w0();
        if sim.sys.dt >= 2.0 / w0 {
            return Some(format!(
                "likely cause: dt = {} is beyond the stability limit 2/sqrt(kn/meff) = {:.3e} of the {} contact (kn = {}): lower dt below {:.3e}",
                sim.sys.dt, 2.0 / w0, c.what, c.kn, 0.1 * std::f64::consts::PI / w0
            ));
        }
        if sim.sys.dt >= 0.5 * 2.0 / w0 {
            return Some(format!(
                "likely cause: dt = {} is {:.0}% of the stability limit 2/sqrt(kn/meff) = {:.3e} of the {} contact (kn = {}): a contact lasts only {:.1} steps; lower dt below {:.3e}",
                sim.sys.dt,
                100.0 * sim.sys.dt * w0 / 2.0,
                2.0 / w0,
                c.what,
                c.kn,
                c.contact_time().map_or(0.0, |t| t / sim.sys.dt),
                0.1 * std::f64::consts::PI / w0
            ));
        }
        if c.gamman * sim.sys.dt >= 1.0 {
            return Some(format!(
                "likely cause: gamma_n * dt = {:.3} for the {} contact: the damping is too strong for dt (keep gamma_n dt well below 1)",
                c.gamman * sim.sys.dt,
                c.what
            ));
        }
    }
    // the explicit integration of the lubrication drag, stable for dt below 2 m / (R0 + 2 z
    // a_sq) (src/scales.rs)
    if let Some((_, warnings)) = crate::scales::lubrication_stability(sim, &b) {
        if let Some(w) = warnings
            .iter()
            .find(|w| w.starts_with("pair lubricate: dt ="))
        {
            return Some(format!("likely cause: {w}"));
        }
    }
    None
}

/// `%.4g`
fn g4(v: f64) -> String {
    crate::printf::c_format("%.4g", v).unwrap_or_default()
}
