//! Time scales, restitution and overlaps of a deck's contact models: the report's table 4.1
//! (period >> fall time >> damping time >> contact time >> dt, each a factor 10 apart) and its
//! annex A (below kn ~ 350 beads sink through the floor), computed from the deck so that a
//! user does not have to choose kn, gamma_n and dt by hand. `sable check` prints them; `sable -in`
//! prints the warnings before the first run.
//!
//! Linear (Hooke) contact with LAMMPS's damping `F = kn d - meff gamma_n v`: the overlap obeys
//! `d'' + gamma_n d' + (kn/meff) d = 0`, so `w0 = sqrt(kn/meff)`, `w_d = sqrt(w0^2 - gamma_n^2/4)`,
//! contact time `t_c = pi / w_d`, normal restitution `e = exp(-gamma_n/2 * t_c)`; over-damped when
//! `gamma_n/2 >= w0`. Velocity Verlet is stable for `dt < 2 / w0`. LAMMPS's `meff` is
//! `m_i m_j / (m_i + m_j)` for two beads (`pair_gran_hooke.cpp`) and `m_i` against a wall
//! (`fix_wall_gran.cpp`): on unequal beads the contact time grows and `e` falls with `meff`, so
//! both are given for the lightest and the heaviest pair that the deck's beads can form
//! ([`Extremes`]), and the stability, damping and resolution warnings are checked for each of
//! the two (the lightest pair has the shortest contact: it is the one that limits dt).
//!
//! The report's rule of a factor 10 between time scales ([`Report::rules`]) is advice for
//! choosing a model: `sable check` prints it; a run only says, once, that the check has some.

use crate::engine::physics::granular::{DampingKind, NormalKind};
use crate::fix::pour::core::{PourDiameter, PourRegion};
use crate::fix::pour::PourFix;
use crate::fix::wall_gran::WallGran;
use crate::fix::wall_gran::WallLaw;
use crate::fix::wall_gran_region::WallGranRegion;
use crate::pair::GranLaw;
use crate::pointers::{Bead, Pointers};
use std::f64::consts::PI;

pub fn bead(sim: &dyn Pointers) -> Option<Bead> {
    let a = &sim.sys().atoms;
    let mut n = a.len() as f64;
    let (mut d, mut m) = if a.is_empty() {
        (0.0, 0.0)
    } else {
        (
            2.0 * a.radius.iter().sum::<f64>() / n,
            a.rmass.iter().sum::<f64>() / n,
        )
    };
    for f in sim.fixes().values() {
        if let Some(p) = f.as_style::<PourFix>() {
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
    // `sable check` pours no beads: those of an earlier run's fix pour stand for them
    sim.check_bead()
}

/// The lightest and heaviest pairs of beads the deck can form, from its atoms and from what its
/// `fix pour`s will insert (the ends of their diameter and density ranges), and the lightest and
/// heaviest single bead (against a wall): `light_pair[0]` and `heavy_pair[1]`. (mass, diameter),
/// the lighter bead of each pair first.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Extremes {
    pub light_pair: [(f64, f64); 2],
    pub heavy_pair: [(f64, f64); 2],
}

impl Extremes {
    /// Are the beads all alike (one mass)?
    pub fn equal(&self) -> bool {
        let ms = [
            self.light_pair[0].0,
            self.light_pair[1].0,
            self.heavy_pair[0].0,
            self.heavy_pair[1].0,
        ];
        let (lo, hi) = ms
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &m| (a.min(m), b.max(m)));
        hi - lo <= 1e-12 * hi
    }
}

pub(crate) fn extremes(sim: &dyn Pointers) -> Option<Extremes> {
    // (mass, diameter, how many): the atoms by kind, then the ends of each pour's ranges
    let mut kinds: Vec<(f64, f64, f64)> = Vec::new();
    let a = &sim.sys().atoms;
    let mut by_kind: std::collections::BTreeMap<(u64, u64), f64> = Default::default();
    for i in 0..a.len() {
        *by_kind
            .entry((a.rmass[i].to_bits(), a.radius[i].to_bits()))
            .or_default() += 1.0;
    }
    for ((m, r), n) in by_kind {
        kinds.push((f64::from_bits(m), 2.0 * f64::from_bits(r), n));
    }
    for f in sim.fixes().values() {
        if let Some(p) = f.as_style::<PourFix>() {
            let left = (p.params.n_insert - p.pour.as_ref().map_or(0, |q| q.inserted())) as f64;
            if left <= 0.0 {
                continue;
            }
            let (dlo, dhi) = match &p.params.diam {
                PourDiameter::One(x) => (*x, *x),
                PourDiameter::Range(lo, hi) => (*lo, *hi),
                PourDiameter::Poly(v) => v
                    .iter()
                    .filter(|(_, f)| *f > 0.0)
                    .fold((f64::INFINITY, 0.0f64), |(a, b), (d, _)| {
                        (a.min(*d), b.max(*d))
                    }),
            };
            let mass = |d: f64, rho: f64| PI / 6.0 * d * d * d * rho;
            // a range of sizes reaches its ends as closely as one likes: each end pairs with
            // itself
            kinds.push((mass(dlo, p.params.dens.0), dlo, left));
            kinds.push((mass(dhi, p.params.dens.1), dhi, left));
        }
    }
    kinds.retain(|k| k.0 > 0.0 && k.0.is_finite());
    if kinds.is_empty() {
        return None;
    }
    kinds.sort_by(|a, b| a.0.total_cmp(&b.0));
    // the two lightest beads: the lightest kind with itself if it has two, else with the next
    // (lighter first)
    let pair = |ks: &[(f64, f64, f64)]| {
        let a = (ks[0].0, ks[0].1);
        if ks[0].2 >= 2.0 || ks.len() == 1 {
            [a, a]
        } else {
            let b = (ks[1].0, ks[1].1);
            if b.0 < a.0 {
                [b, a]
            } else {
                [a, b]
            }
        }
    };
    let light_pair = pair(&kinds);
    kinds.reverse();
    let heavy_pair = pair(&kinds);
    Some(Extremes {
        light_pair,
        heavy_pair,
    })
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
    pub(crate) fn overdamped(&self) -> bool {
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

/// A contact model of the deck: its stiffness and damping, for any bead.
#[derive(Clone, Debug)]
pub struct Model {
    pub what: String,
    pub kn: f64,
    /// gamma_n, or (damping `velocity` of the granular wall, not scaled by meff) damp
    pub gamman: f64,
    pub per_mass: bool,
    pub wall: bool,
    pub hertz: bool,
}

impl Model {
    /// The contact of two beads of masses `m1`, `m2` (a wall: `m2` is ignored).
    pub fn between(&self, m1: f64, m2: f64) -> Contact {
        let meff = if self.wall { m1 } else { m1 * m2 / (m1 + m2) };
        Contact {
            what: self.what.clone(),
            kn: self.kn,
            // damping `velocity` is not scaled by meff: express it as gamma_n = damp/m
            gamman: if self.per_mass {
                self.gamman / m1
            } else {
                self.gamman
            },
            meff,
            hertz: self.hertz,
        }
    }
}

/// The contact models of the deck (Hertz ones marked: see `hertz`).
pub fn models(sim: &dyn Pointers) -> Vec<Model> {
    let mut v = Vec::new();
    if let Some(p) = sim.gran() {
        v.push(Model {
            what: format!("bead-bead ({})", p.style),
            kn: p.p.kn,
            gamman: p.p.gamman,
            per_mass: false,
            wall: false,
            hertz: p.law == GranLaw::HertzHistory,
        });
    }
    for f in sim.fixes().values() {
        let law = if let Some(w) = f.as_style::<WallGran>() {
            &w.law
        } else if let Some(w) = f.as_style::<WallGranRegion>() {
            &w.law
        } else {
            continue;
        };
        let (kn, gamman, per_mass, hertz) = match law {
            WallLaw::Legacy { law, p } => (p.kn, p.gamman, false, *law == GranLaw::HertzHistory),
            WallLaw::Granular(g) => {
                let m = &g.model;
                (
                    m.normal_k(),
                    m.normal_damp(),
                    m.damping == DampingKind::Velocity,
                    m.normal.kind != NormalKind::Hooke,
                )
            }
        };
        v.push(Model {
            what: format!("bead-wall (fix {})", f.id),
            kn,
            gamman,
            per_mass,
            wall: true,
            hertz,
        });
    }
    v
}

/// The contact models of the deck, as linear contacts of the typical bead `b` (Hertz: see
/// `hertz`, evaluated at the overlap of a bead resting under its own weight).
pub fn contacts(sim: &dyn Pointers, b: &Bead) -> Vec<Contact> {
    models(sim).iter().map(|m| m.between(b.m, b.m)).collect()
}

/// The analysis as text lines and warnings.
pub struct Report {
    pub lines: Vec<String>,
    /// what may spoil or stop a run (instability, no rebound, a bead through the floor)
    pub warnings: Vec<String>,
    /// the report's factor 10 between time scales (table 4.1) where it is not kept: advice,
    /// printed by `sable check`
    pub rules: Vec<String>,
}

fn g_of(sim: &dyn Pointers) -> Option<f64> {
    let any = sim.fixes().values().any(|f| f.state.gravity().is_some());
    let acc = crate::fix::total_gravity(sim);
    any.then(|| (acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]).sqrt())
}

fn fmt(v: f64) -> String {
    crate::printf::c_format("%.4g", v).unwrap_or_default()
}

pub fn analyse(sim: &dyn Pointers) -> Report {
    let mut lines = Vec::new();
    let mut warnings = Vec::new();
    let mut rules = Vec::new();
    let Some(b) = bead(sim) else {
        return Report {
            lines: vec!["no beads yet (no atoms, no fix pour): no time scales".into()],
            warnings,
            rules,
        };
    };
    let g = g_of(sim);
    let dt = sim.sys().dt;
    lines.push(format!(
        "typical bead: d = {}, m = {} ({} beads{})",
        fmt(b.d),
        fmt(b.m),
        b.count,
        if sim.sys().atoms.is_empty() {
            ", from fix pour"
        } else {
            ""
        }
    ));
    // the vibration
    let mut period = None;
    for f in sim.fixes().values() {
        if let Some(w) = f.as_style::<WallGran>() {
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
    let ext = extremes(sim).filter(|e| !e.equal());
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
        // on unequal beads the shortest contact, of the lightest pair: the one dt must resolve
        let lightest = ext.as_ref().and_then(|e| {
            let m = models(sim).into_iter().next().filter(|m| !m.wall)?;
            m.between(e.light_pair[0].0, e.light_pair[1].0)
                .contact_time()
        });
        match lightest {
            Some(t) => scales.push(("contact time pi/w_d (lightest pair)", t)),
            None => {
                if let Some(t) = c.contact_time() {
                    scales.push(("contact time pi/w_d (bead-bead)", t));
                }
            }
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
                rules.push(format!(
                    "{name} ({}) is only {} times the {} ({}): the report keeps a factor 10 between time scales",
                    fmt(*v),
                    fmt(r),
                    scales[k + 1].0,
                    fmt(scales[k + 1].1)
                ));
            }
        }
    }
    // restitution, stability, resolution: of the typical bead's contact when the beads are
    // alike, else of the lightest and the heaviest pair (or bead, against a wall)
    if let Some(e) = &ext {
        let d = |p: &[(f64, f64); 2]| {
            if p[0] == p[1] {
                format!("two beads of d = {}, m = {}", fmt(p[0].1), fmt(p[0].0))
            } else {
                format!(
                    "d = {} and {}, m = {} and {}",
                    fmt(p[0].1),
                    fmt(p[1].1),
                    fmt(p[0].0),
                    fmt(p[1].0)
                )
            }
        };
        if e.light_pair == e.heavy_pair {
            lines.push(format!(
                "unequal beads: the one pair is {}",
                d(&e.light_pair)
            ));
        } else {
            lines.push(format!(
                "unequal beads: the lightest pair is {}, the heaviest {}",
                d(&e.light_pair),
                d(&e.heavy_pair)
            ));
        }
    }
    for model in models(sim) {
        let cases: Vec<Contact> = match &ext {
            None => vec![model.between(b.m, b.m)],
            Some(e) => {
                let (l, h) = if model.wall {
                    // a wall meets one bead: the lightest and the heaviest there are
                    ([e.light_pair[0].0; 2], [e.heavy_pair[1].0; 2])
                } else {
                    (
                        [e.light_pair[0].0, e.light_pair[1].0],
                        [e.heavy_pair[0].0, e.heavy_pair[1].0],
                    )
                };
                let mut v = vec![model.between(l[0], l[1])];
                v[0].what = format!(
                    "{}, {}",
                    model.what,
                    if model.wall {
                        "lightest bead"
                    } else {
                        "lightest pair"
                    }
                );
                if h != l {
                    let mut c = model.between(h[0], h[1]);
                    c.what = format!(
                        "{}, {}",
                        model.what,
                        if model.wall {
                            "heaviest bead"
                        } else {
                            "heaviest pair"
                        }
                    );
                    v.push(c);
                } else if !model.wall {
                    v[0].what = format!("{}, the one pair", model.what);
                }
                v
            }
        };
        for c in &cases {
            contact_lines(c, dt, &mut lines, &mut warnings);
        }
    }
    if let Some(l) = lubrication_stability(sim, &b) {
        lines.extend(l.0);
        warnings.extend(l.1);
    }
    // overlaps (report annex A)
    if let (Some(g), Some(wall)) = (g, cs.iter().find(|c| c.what.starts_with("bead-wall"))) {
        if let Some(dom) = &sim.sys().domain {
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
            for fx in sim.fixes().values() {
                if let Some(pp) = fx.as_style::<PourFix>() {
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
    Report {
        lines,
        warnings,
        rules,
    }
}

/// The lines and warnings of one linear contact: contact time, restitution, over-damping, the
/// stability and resolution of velocity Verlet at `dt`.
fn contact_lines(c: &Contact, dt: f64, lines: &mut Vec<String>, warnings: &mut Vec<String>) {
    if c.hertz {
        lines.push(format!(
            "{}: Hertzian, kn = {}: contact time and restitution depend on the impact speed (not estimated)",
            c.what,
            fmt(c.kn)
        ));
        return;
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
            lines.push(format!(
                "{}: over-damped (gamma_n/2 = {} >= w0 = {}): no rebound",
                c.what,
                fmt(c.gamman / 2.0),
                fmt(w0)
            ));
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

/// The largest stable time step with `pair lubricate`. Its forces are linear in the velocities:
/// under velocity Verlet (forces from the half-step velocities) a damping rate lambda is stable
/// for lambda dt < 2. A bead's rates sum its isotropic drag R0/m and, per neighbour at the inner
/// cutoff, 2 a_sq/m (the squeeze resistance there, on the relative velocity of two beads of
/// mass m): with z such neighbours lambda <= (R0 + 2 z a_sq)/m (Gershgorin's bound on the
/// resistance matrix, reached in a regular cluster). For z = 1 (two beads) it is exact.
pub(crate) fn lubrication_stability(
    sim: &dyn Pointers,
    b: &Bead,
) -> Option<(Vec<String>, Vec<String>)> {
    let l = sim.lub()?;
    let lp = crate::pair::lubricate::init_style::plan(sim).ok()??;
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
    let vol = crate::pair::lubricate::init_style::fluid_volume_only(sim, sim.sys().step);
    let n = b.count.max(sim.sys().atoms.len() as f64);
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
    let dt = sim.sys().dt;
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
