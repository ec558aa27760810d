//! Time scales, restitution and overlaps of a deck's contact models: the report's table 4.1
//! (period >> fall time >> damping time >> contact time >> dt, each a factor 10 apart) and its
//! annex A (below kn ~ 350 beads sink through the floor), computed from the deck so that a
//! user does not have to choose kn, gamma_n and dt by hand. `sable check` prints them; `sable -in`
//! prints the warnings before the first run.
//!
//! Linear (Hooke) contact with LAMMPS's damping `F = kn d - meff gamma_n v`: the overlap obeys
//! `d'' + gamma_n d' + (kn/meff) d = 0`, so `w0 = sqrt(kn/meff)`, `w_d = sqrt(w0^2 - gamma_n^2/4)`,
//! contact time `t_c = pi / w_d`, normal restitution `e = exp(-gamma_n/2 * t_c)`; over-damped when
//! `gamma_n/2 >= w0`. Velocity Verlet is stable for `dt < 2 / w0`.

use crate::fix::granular::{Damping, Normal};
use crate::fix::pour::core::{PourDiameter, PourRegion};
use crate::fix::wall_gran::WallLaw;
use crate::fix::FixKind;
use crate::pair::GranLaw;
use crate::sim::Sim;
use std::f64::consts::PI;

/// A typical bead of the deck: from its atoms, else from what `fix pour` will insert.
#[derive(Clone, Debug)]
pub struct Bead {
    pub d: f64,
    pub m: f64,
    /// atoms now plus atoms still to be poured
    pub count: f64,
}

pub fn bead(sim: &Sim) -> Option<Bead> {
    let a = &sim.atoms;
    let mut n = a.len() as f64;
    let (mut d, mut m) = if a.is_empty() {
        (0.0, 0.0)
    } else {
        (
            2.0 * a.radius.iter().sum::<f64>() / n,
            a.rmass.iter().sum::<f64>() / n,
        )
    };
    for f in sim.fixes.values() {
        if let FixKind::Pour(p) = &f.kind {
            let pd = match &p.params.diam {
                PourDiameter::One(x) => *x,
                PourDiameter::Range(lo, hi) => 0.5 * (lo + hi),
                PourDiameter::Poly(v) => v.iter().map(|(d, f)| d * f).sum(),
            };
            let rho = 0.5 * (p.params.dens.0 + p.params.dens.1);
            let pm = PI / 6.0 * pd * pd * pd * rho;
            let left = (p.params.n_insert - p.pour.as_ref().map_or(0, |q| q.inserted())) as f64;
            if n == 0.0 {
                d = pd;
                m = pm;
            }
            n += left;
        }
    }
    if d > 0.0 && m > 0.0 {
        return Some(Bead { d, m, count: n });
    }
    // `sable check` creates no atoms: the beads of an earlier run stand for them
    sim.check_bead.clone()
}

/// One linear contact: pair (meff = m/2) or wall (meff = m).
#[derive(Clone, Debug)]
pub struct Contact {
    pub what: String,
    pub kn: f64,
    pub gamman: f64,
    pub meff: f64,
    pub hertz: bool,
}

impl Contact {
    pub fn w0(&self) -> f64 {
        (self.kn / self.meff).sqrt()
    }
    pub fn overdamped(&self) -> bool {
        0.5 * self.gamman >= self.w0()
    }
    pub fn contact_time(&self) -> Option<f64> {
        let wd2 = self.w0().powi(2) - 0.25 * self.gamman * self.gamman;
        (wd2 > 0.0).then(|| PI / wd2.sqrt())
    }
    pub fn restitution(&self) -> Option<f64> {
        self.contact_time().map(|t| (-0.5 * self.gamman * t).exp())
    }
}

/// The contact models of the deck, as linear contacts (Hertz: see `hertz`, evaluated at the
/// overlap of a bead resting under its own weight).
pub fn contacts(sim: &Sim, b: &Bead) -> Vec<Contact> {
    let mut v = Vec::new();
    if let Some(p) = &sim.pair {
        v.push(Contact {
            what: format!("bead-bead ({})", p.style),
            kn: p.p.kn,
            gamman: p.p.gamman,
            meff: b.m / 2.0,
            hertz: p.law == GranLaw::HertzHistory,
        });
    }
    for f in sim.fixes.values() {
        let law = match &f.kind {
            FixKind::WallGran(w) => &w.law,
            FixKind::WallGranRegion(w) => &w.law,
            _ => continue,
        };
        {
            let (kn, gamman, hertz) = match law {
                WallLaw::Legacy { law, p } => (p.kn, p.gamman, *law == GranLaw::HertzHistory),
                WallLaw::Granular(g) => {
                    let (k, hz) = match g.normal {
                        Normal::Hooke { k } => (k, false),
                        Normal::Hertz { k } => (k, true),
                    };
                    // damping `velocity` is not scaled by meff: express it as gamma_n = damp/m
                    let gn = match g.damping {
                        Damping::Velocity => g.damp / b.m,
                        _ => g.damp,
                    };
                    (k, gn, hz)
                }
            };
            v.push(Contact {
                what: format!("bead-wall (fix {})", f.id),
                kn,
                gamman,
                meff: b.m,
                hertz,
            });
        }
    }
    v
}

/// The analysis as text lines and warnings.
pub struct Report {
    pub lines: Vec<String>,
    pub warnings: Vec<String>,
}

fn g_of(sim: &Sim) -> Option<f64> {
    let mut acc = [0.0; 3];
    let mut any = false;
    for f in sim.fixes.values() {
        if let FixKind::Gravity(g) = &f.kind {
            any = true;
            for k in 0..3 {
                acc[k] += g.acc[k];
            }
        }
    }
    any.then(|| (acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]).sqrt())
}

fn fmt(v: f64) -> String {
    crate::input::expr::c_format("%.4g", v).unwrap_or_default()
}

pub fn analyse(sim: &Sim) -> Report {
    let mut lines = Vec::new();
    let mut warnings = Vec::new();
    let Some(b) = bead(sim) else {
        return Report {
            lines: vec!["no beads yet (no atoms, no fix pour): no time scales".into()],
            warnings,
        };
    };
    let g = g_of(sim);
    let dt = sim.dt;
    lines.push(format!(
        "typical bead: d = {}, m = {} ({} beads{})",
        fmt(b.d),
        fmt(b.m),
        b.count,
        if sim.atoms.is_empty() {
            ", from fix pour"
        } else {
            ""
        }
    ));
    // the vibration
    let mut period = None;
    for f in sim.fixes.values() {
        if let FixKind::WallGran(w) = &f.kind {
            if let Some(wg) = w.wiggle {
                period = Some(wg.period);
                let om = 2.0 * PI / wg.period;
                let gamma = g.map(|g| wg.amplitude * om * om / g);
                lines.push(format!(
                    "vibration (fix {}): A = {}, T = {}, peak speed A w = {}{}",
                    f.id,
                    fmt(wg.amplitude),
                    fmt(wg.period),
                    fmt(wg.amplitude * om),
                    gamma.map_or(String::new(), |x| format!(
                        ", Gamma = A w^2 / g = {}",
                        fmt(x)
                    ))
                ));
            }
        }
    }
    let cs = contacts(sim, &b);
    // report table 4.1, with the first contact model for the damping and contact times
    let mut scales: Vec<(&str, f64)> = Vec::new();
    if let Some(t) = period {
        scales.push(("vibration period T", t));
    }
    if let Some(g) = g {
        scales.push(("fall time sqrt(d/g)", (b.d / g).sqrt()));
    }
    if let Some(c) = cs.first() {
        // the report's damping time m/gamma_n (with LAMMPS's gamma_n in 1/time: the amplitude
        // of a contact decays as exp(-gamma_n t / 2), so 2/gamma_n is the decay time)
        if c.gamman > 0.0 {
            scales.push(("damping time m/gamma_n (report)", b.m / c.gamman));
        }
        if let Some(t) = c.contact_time() {
            scales.push(("contact time pi/w_d (bead-bead)", t));
        }
    }
    scales.push(("time step dt", dt));
    lines.push("time scales (report table 4.1: each should be 10 times the next):".into());
    for (k, (name, v)) in scales.iter().enumerate() {
        let ratio = scales.get(k + 1).map(|(_, w)| v / w);
        lines.push(format!(
            "  {name:<34} {:>10}{}",
            fmt(*v),
            ratio.map_or(String::new(), |r| format!("   x {} the next", fmt(r)))
        ));
        if let Some(r) = ratio {
            if r < 10.0 {
                warnings.push(format!(
                    "{name} ({}) is only {} times the {} ({}): the report keeps a factor 10 between time scales",
                    fmt(*v),
                    fmt(r),
                    scales[k + 1].0,
                    fmt(scales[k + 1].1)
                ));
            }
        }
    }
    // restitution, stability, resolution
    for c in &cs {
        if c.hertz {
            lines.push(format!(
                "{}: Hertzian, kn = {}: contact time and restitution depend on the impact speed (not estimated)",
                c.what,
                fmt(c.kn)
            ));
            continue;
        }
        let w0 = c.w0();
        match (c.contact_time(), c.restitution()) {
            (Some(tc), Some(e)) => lines.push(format!(
                "{}: kn = {}, gamma_n = {}, meff = {}: contact time {} ({} steps), restitution e = {}",
                c.what,
                fmt(c.kn),
                fmt(c.gamman),
                fmt(c.meff),
                fmt(tc),
                fmt(tc / dt),
                fmt(e)
            )),
            _ => {
                lines.push(format!("{}: over-damped (gamma_n/2 = {} >= w0 = {}): no rebound", c.what, fmt(c.gamman / 2.0), fmt(w0)));
            }
        }
        if c.overdamped() {
            warnings.push(format!(
                "{}: over-damped contact (gamma_n/2 = {} >= sqrt(kn/meff) = {}): beads do not rebound; lower gamma_n below {}",
                c.what,
                fmt(c.gamman / 2.0),
                fmt(w0),
                fmt(2.0 * w0)
            ));
        }
        if c.gamman * dt >= 1.0 {
            warnings.push(format!(
                "{}: gamma_n * dt = {} >= 1: the damping itself is not resolved by the time step (velocity Verlet needs gamma_n dt well below 2)",
                c.what,
                fmt(c.gamman * dt)
            ));
        }
        if dt >= 2.0 / w0 {
            warnings.push(format!(
                "{}: dt = {} is beyond the stability limit 2/sqrt(kn/meff) = {} of velocity Verlet: the run will blow up",
                c.what,
                fmt(dt),
                fmt(2.0 / w0)
            ));
        } else if let Some(tc) = c.contact_time() {
            if tc / dt < 10.0 {
                warnings.push(format!(
                    "{}: a contact lasts only {} steps (contact time {}, dt {}): restitution and forces are poorly resolved; use dt <= {}",
                    c.what,
                    fmt(tc / dt),
                    fmt(tc),
                    fmt(dt),
                    fmt(tc / 20.0)
                ));
            }
        }
    }
    if let Some(l) = lubrication_stability(sim, &b) {
        lines.extend(l.0);
        warnings.extend(l.1);
    }
    // overlaps (report annex A)
    if let (Some(g), Some(wall)) = (g, cs.iter().find(|c| c.what.starts_with("bead-wall"))) {
        if let Some(dom) = &sim.domain {
            let p = dom.prd();
            let area = p.x * p.y;
            // beads of the bottom layer: a dense layer covers ~80% of the floor
            let layer = (0.8 * area / (PI / 4.0 * b.d * b.d)).max(1.0);
            let weight = b.count * b.m * g;
            let f = weight / layer.min(b.count.max(1.0));
            let delta = f / wall.kn;
            lines.push(format!(
                "overlap at the floor under the pile's weight: {} ({}% of d; {} per bottom bead)",
                fmt(delta),
                fmt(100.0 * delta / b.d),
                fmt(f)
            ));
            if delta > 0.05 * b.d {
                warnings.push(format!(
                    "beads at the bottom overlap the floor by {} ({}% of d) under the pile's weight: raise kn above {} for 1%",
                    fmt(delta),
                    fmt(100.0 * delta / b.d),
                    fmt(f / (0.01 * b.d))
                ));
            }
            // impact of poured beads (undamped estimate v sqrt(m/kn))
            for fx in sim.fixes.values() {
                if let FixKind::Pour(pp) = &fx.kind {
                    let top = match &pp.params.region {
                        PourRegion::Block { hi, .. } => hi[2],
                        PourRegion::ZCylinder { hi, .. } => *hi,
                    };
                    let v = (2.0 * g * (top - dom.boxlo[2]).max(0.0)).sqrt();
                    let di = v * (wall.meff / wall.kn).sqrt();
                    lines.push(format!(
                        "impact of a poured bead on the floor: v = {} (fall from z = {}), overlap up to {} ({}% of d)",
                        fmt(v),
                        fmt(top),
                        fmt(di),
                        fmt(100.0 * di / b.d)
                    ));
                    if di > 0.5 * b.d {
                        warnings.push(format!(
                            "a poured bead hits the floor at v = {} and can overlap it by {} (more than its radius): it may go through the floor; kn above {} keeps it under the radius (report annex A)",
                            fmt(v),
                            fmt(di),
                            fmt(wall.meff * v * v / (0.25 * b.d * b.d))
                        ));
                    }
                }
            }
        }
    }
    Report { lines, warnings }
}

/// The largest stable time step with `pair lubricate`. Its forces are linear in the velocities:
/// under velocity Verlet (forces from the half-step velocities) a damping rate lambda is stable
/// for lambda dt < 2. A bead's rates sum its isotropic drag R0/m and, per neighbour at the inner
/// cutoff, 2 a_sq/m (the squeeze resistance there, on the relative velocity of two beads of
/// mass m): with z such neighbours lambda <= (R0 + 2 z a_sq)/m (Gershgorin's bound on the
/// resistance matrix, reached in a regular cluster). For z = 1 (two beads) it is exact.
pub fn lubrication_stability(sim: &Sim, b: &Bead) -> Option<(Vec<String>, Vec<String>)> {
    let l = sim.lubricate.as_ref()?;
    let lp = crate::pair::lubricate::plan(sim).ok()??;
    let mut lines = Vec::new();
    let mut warnings = Vec::new();
    let a = 0.5 * b.d;
    let m = b.m;
    // the smallest inner cutoff among the lubricated type pairs gives the stiffest pair
    let ci = lp
        .on
        .iter()
        .zip(&lp.cut_inner)
        .filter(|(o, _)| **o)
        .map(|(_, c)| *c)
        .fold(f64::INFINITY, f64::min);
    if !ci.is_finite() {
        return None;
    }
    let vol = crate::pair::lubricate::fluid_volume_only(sim, sim.step);
    let n = b.count.max(sim.atoms.len() as f64);
    let phi = crate::pair::lubricate::volume_fraction(n, a, vol);
    let (r0, _) = l.isotropic(a, phi);
    let r0 = if l.flagfld { r0 } else { 0.0 };
    let xi = (ci - 2.0 * a) / a;
    if xi <= 0.0 {
        warnings.push(format!(
            "pair lubricate: cutinner {} is not beyond the bead diameter {}: the gap at the inner cutoff is {} and the squeeze resistance 1/h is infinite or negative; LAMMPS's decks use cutinner a little above the diameter (e.g. 1.05 d)",
            fmt(ci),
            fmt(b.d),
            fmt(ci - 2.0 * a)
        ));
        return Some((lines, warnings));
    }
    let a_sq = if l.flag_hi {
        let lg = if l.flaglog { (1.0 / xi).ln() } else { 0.0 };
        6.0 * PI * l.mu * a * (1.0 / 4.0 / xi + if l.flaglog { 9.0 / 40.0 * lg } else { 0.0 })
    } else {
        0.0
    };
    let dt_max = |z: f64| 2.0 * m / (r0 + 2.0 * z * a_sq);
    let dt = sim.dt;
    lines.push(format!(
        "lubrication: mu = {}, squeeze resistance at the inner cutoff {} (gap {} = {} a) a_sq = {}, isotropic drag R0 = {} (volume fraction {})",
        fmt(l.mu),
        fmt(ci),
        fmt(ci - 2.0 * a),
        fmt(xi),
        fmt(a_sq),
        fmt(r0),
        fmt(phi)
    ));
    if a_sq + r0 > 0.0 {
        lines.push(format!(
            "  largest stable dt (velocity Verlet, rates (R0 + 2 z a_sq)/m): {} with 6 neighbours at the inner cutoff (a settled pile), {} for one pair, {} for 12; this deck's dt = {}",
            fmt(dt_max(6.0)),
            fmt(dt_max(1.0)),
            fmt(dt_max(12.0)),
            fmt(dt)
        ));
        if dt >= dt_max(1.0) {
            warnings.push(format!(
                "pair lubricate: dt = {} is beyond the stability limit {} of two beads at the inner cutoff (2 m / (R0 + 2 a_sq)): the run will blow up; lower dt or raise cutinner",
                fmt(dt),
                fmt(dt_max(1.0))
            ));
        } else if dt >= dt_max(6.0) {
            warnings.push(format!(
                "pair lubricate: dt = {} is beyond {}, the stability limit of a bead with 6 neighbours at the inner cutoff: a dense pile may blow up; use dt < {} or raise cutinner",
                fmt(dt),
                fmt(dt_max(6.0)),
                fmt(dt_max(6.0))
            ));
        }
    }
    Some((lines, warnings))
}
