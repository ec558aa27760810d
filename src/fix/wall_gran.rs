//! `fix wall/gran`: frictional walls for granular particles (doc `fix_wall_gran.rst`).
//!
//! Two generations of syntax are accepted:
//! - **2013 (legacy)**: `wall/gran Kn Kt gamma_n gamma_t xmu dampflag wallstyle args ...`; the
//!   contact law is the pair style's (hooke, hooke/history, hertz/history) with the wall as the
//!   second body: `meff = m_i`, the wall's radius drops out, the wall velocity is `v_j`. This is
//!   the law of the report's decks and sable evaluates it with the pair kernels of
//!   [`crate::pair::gran`].
//! - **2025**: `wall/gran fstyle params wallstyle args ...` with fstyle `hooke`, `hooke/history`,
//!   `hertz/history` (LAMMPS 2025 maps these onto its granular sub-models; `hooke/history` then
//!   scales the tangential spring by sqrt(overlap*R), which the 2013 law does not: see
//!   ../shared/notes/lammps-legacy.md 2b), or `granular` with sub-model keywords.
//!
//! Wall styles: `xplane|yplane|zplane lo hi` (either may be NULL). Only the nearer plane acts on a
//! given atom. `wiggle dim A T` moves the wall as `lo + A (1 - cos(2 pi t / T))` with t counted
//! from the step the fix was defined (report eq. 4.1); `shear dim v` gives it a velocity.

use crate::atoms::{Atoms, V3};
use crate::engine::physics::granular::Forces;
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::granular::GranularModel;
use crate::fix::{mask, ColumnSpec, FixArgs, FixEntry, FixInfo, FixStyle, RestartState, StepCtx};
use crate::input::args::Args;
use crate::pair::gran::{self, Bodies, Effect, GranParams};
use crate::pair::gran_hooke_history::GranPair;
use crate::pair::GranLaw;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "wall/gran",
        status: Status::Partial,
        summary: "frictional plane and z-cylinder walls (2013 and 2025 syntax), wiggle and shear",
        usage: "fix ID group wall/gran model params xplane|yplane|zplane lo hi | zcylinder R [wiggle dim A T] [shear dim v]",
        notes: "2013 form (model from the pair style) and 2025 forms `hooke`, `hooke/history`, \
        `hertz/history`, `granular` (the sub-models of pair granular: normal `hooke hertz \
        hertz/material dmt jkr`, damping `velocity mass_velocity viscoelastic tsuji \
        coeff_restitution`, tangential `linear_nohistory linear_history mindlin mindlin/force \
        mindlin_rescale mindlin_rescale/force`, rolling `sds`, twisting `marshall sds`, \
        `limit_damping`; the per-atom history sized from the model as LAMMPS's (the JKR touch \
        flag first), JKR's contact held to its pull-off distance: tests/wall_granular.rs, dumps \
        byte for byte LAMMPS's; not yet: `heat`, `contacts`, `temperature`); walls `xplane \
        yplane zplane` (lo, hi or NULL) and `zcylinder R` (around \
        the z axis, on beads inside and outside; the Hertz laws take the curvature rwall = -2R \
        inside, +2R outside); `wiggle dim A T` (`z` only for `zcylinder`, whose velocity moves, \
        not its position), `shear dim v` (`z` only for `zcylinder`: LAMMPS 2025 adds each bead's \
        rotation velocity of a rotating cylinder to the next beads', not reproduced)",
    },
    create,
};

/// What the note of a 2013 wall adds for a curved wall (fix_wall_gran.rst: the 2025 models; the
/// 2013 kernels project the shear history on the tangent plane, LAMMPS 2025 rotates it).
pub(crate) const CURVED: &str = " on flat faces; on the curved one the 2013 law (computed) projects the shear history on the tangent plane where the 2025 line rotates it";

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    let w = WallGran::parse(f.args, sim.gran(), f.header, sim.sys().step)?;
    if let WallGeom::ZCylinder { .. } = w.geom {
        // LAMMPS: Cannot use wall in periodic dimension
        if let Some(d) = &sim.sys().domain {
            if d.periodic(0) || d.periodic(1) {
                return Err(Diag::new(
                    "a zcylinder wall needs x and y non-periodic (LAMMPS: Cannot use wall in periodic dimension)",
                )
                .word("zcylinder"));
            }
        }
    }
    if let Some(m) = &w.modern_form {
        let curved = matches!(w.geom, WallGeom::ZCylinder { .. });
        sim.note_once(&format!(
            "legacy 'fix {} wall/gran {}' (model from the pair style) means '{m}' in LAMMPS 2025{}",
            f.header,
            f.args.joined(),
            if curved { CURVED } else { "" }
        ));
    }
    if let WallLaw::Granular(m) = &w.law {
        if let Some(n) = m.note() {
            sim.note_once(&n);
        }
    }
    Ok(Box::new(w))
}

/// LAMMPS's `BIG` for a NULL wall position
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum WallLaw {
    /// 2013 form: the pair law with the wall as body j
    Legacy { law: GranLaw, p: GranParams },
    /// 2025 `granular` form, or a 2025 named form mapped onto it
    Granular(Box<GranularModel>),
}

impl WallLaw {
    /// History values per contact: 3 for the 2013 laws, the model's `size_history` (with the
    /// JKR touch flag) for the 2025 ones.
    pub fn history_size(&self) -> usize {
        match self {
            WallLaw::Legacy { .. } => 3,
            WallLaw::Granular(m) => m.history_size(),
        }
    }

    /// Does the bead touch the wall (`rsq` the squared contact distance, `rwall` the wall's
    /// radius term)? The 2013 laws and the 2025 ones but JKR: r^2 < R^2 (strict); JKR as LAMMPS's
    /// `check_contact`, with its touch flag in `h` (set here when touching).
    pub fn touch(&self, rsq: f64, radi: f64, rwall: f64, h: Option<&mut [f64]>) -> bool {
        match self {
            WallLaw::Legacy { .. } => rsq < radi * radi,
            WallLaw::Granular(m) => m.wall_touch(rsq, radi, rwall, h),
        }
    }

    /// One bead-wall contact, shared by `fix wall/gran` and `fix wall/gran/region`. `c` has the
    /// wall as body j with `radj = 0`; `r` is the contact distance (LAMMPS 2025's region walls
    /// give it directly, the others sqrt(rsq)); `rwall` the wall's curvature term (0 flat, -2R
    /// inside a cylinder, +2R outside: the 2013 Hertz wall scales by sqrt(overlap R rwall /
    /// (rwall + R)), and LAMMPS 2025 makes it `radj`, so that R_eff = R rwall / (R + rwall)).
    /// `h` the contact's history when the law keeps one.
    #[allow(clippy::too_many_arguments)]
    pub fn contact(
        &self,
        c: &Bodies,
        r: f64,
        rwall: f64,
        frictionless: bool,
        h: Option<&mut [f64]>,
        update: bool,
        dt: f64,
    ) -> Forces {
        // the 2013 law's torque on i is -R_i tor (LAMMPS `torque[i] -= radius*tor`)
        let legacy = |e: Effect| Forces {
            f: e.f,
            ti: [
                -(c.radi * e.tor[0]),
                -(c.radi * e.tor[1]),
                -(c.radi * e.tor[2]),
            ],
            tj: [0.0; 3],
        };
        match self {
            // frictionless flat wall: the normal force alone (the Hertz wall keeps the full
            // kernel: its factor is sqrt(overlap * radius), not the pair form)
            WallLaw::Legacy { law, p } if frictionless && *law != GranLaw::HertzHistory => {
                legacy(gran::normal_only(p, c, c.radi, false))
            }
            WallLaw::Legacy { law, p } => {
                let mut none = [0.0; 3];
                let h: Option<&mut [f64; 3]> = h.map(|h| h.try_into().unwrap());
                legacy(match law {
                    GranLaw::Hooke => gran::hooke(p, c, c.radi),
                    GranLaw::HookeHistory => {
                        gran::hooke_history(p, c, c.radi, h.unwrap_or(&mut none), update, dt)
                    }
                    GranLaw::HertzHistory => gran::hertz_history(
                        p,
                        c,
                        c.radi,
                        Some(rwall),
                        h.unwrap_or(&mut none),
                        update,
                        dt,
                    ),
                })
            }
            WallLaw::Granular(m) => {
                let mut none = [0.0; 0];
                let mut cj = *c;
                cj.radj = rwall;
                m.wall_contact_at(&cj, r, h.unwrap_or(&mut none), update, dt)
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum WallGeom {
    /// dim 0/1/2, lo and hi positions (NULL: -BIG/+BIG)
    Plane { dim: usize, lo: f64, hi: f64 },
    /// `zcylinder R`: a cylinder of radius R around the z axis through x = y = 0, acting on
    /// beads inside and outside it (fix_wall_gran.rst)
    ZCylinder { radius: f64 },
}

impl WallGeom {
    /// LAMMPS's `wallstyle` number, compared with the wiggle axis: a plane moves only when it
    /// wiggles along its own normal; the cylinder (style 3) never moves, its velocity does.
    fn wallstyle(&self) -> usize {
        match self {
            WallGeom::Plane { dim, .. } => *dim,
            WallGeom::ZCylinder { .. } => 3,
        }
    }
}

/// A bead found on the far side of a wall plane (it went through).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Crossed {
    pub index: usize,
    /// the plane's position and axis
    pub wall: f64,
    pub dim: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Wiggle {
    pub dim: usize,
    pub amplitude: f64,
    pub period: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct WallGran {
    pub law: WallLaw,
    pub geom: WallGeom,
    pub wiggle: Option<Wiggle>,
    /// `shear dim vshear`
    pub shear: Option<(usize, f64)>,
    /// step at which the fix was defined (origin of the wiggle time)
    pub time_origin: i64,
    /// the modern form of a legacy line, to report
    pub modern_form: Option<String>,
}

fn dim_of(w: &str) -> Option<usize> {
    match w {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

const WALLSTYLES: &[&str] = &["xplane", "yplane", "zplane", "zcylinder", "region"];

impl WallGran {
    /// Parse everything after `wall/gran`. `pair` is the current pair style (the legacy form
    /// takes its law from it); `header` is `ID group` for the modern-form message.
    pub fn parse(a: &Args, pair: Option<&GranPair>, header: &str, step: i64) -> Result<WallGran> {
        let (law, rest, modern_form) = parse_law(a, pair, header, "wall/gran")?;
        Self::parse_wall(law, rest, modern_form, step)
    }

    /// The wall style and keywords, after the law.
    fn parse_wall(
        law: WallLaw,
        rest: Args,
        modern_form: Option<String>,
        step: i64,
    ) -> Result<WallGran> {
        // wall style
        let ws = rest.choice(0, "a wall style", WALLSTYLES)?;
        let (geom, mut k) = match ws {
            "zcylinder" => {
                let radius = rest.positive(1, "the cylinder radius")?;
                (WallGeom::ZCylinder { radius }, 2)
            }
            "region" => {
                return Err(Diag::new(
                    "the region wall is fix wall/gran/region: write 'fix ID group wall/gran/region MODEL ... region RID'",
                )
                .word("region"))
            }
            _ => {
                let dim = ["xplane", "yplane", "zplane"]
                    .iter()
                    .position(|s| *s == ws)
                    .unwrap();
                let lo = rest.f64_or_null(1, "the lower wall position (or NULL)")?;
                let hi = rest.f64_or_null(2, "the upper wall position (or NULL)")?;
                if let (Some(l), Some(h)) = (lo, hi) {
                    if l > h {
                        return Err(Diag::new(
                            "the lower wall is above the upper wall: expected lo <= hi",
                        )
                        .word(format!("{} {}", rest.w[1].text, rest.w[2].text)));
                    }
                }
                let geom = WallGeom::Plane {
                    dim,
                    lo: lo.unwrap_or(-BIG),
                    hi: hi.unwrap_or(BIG),
                };
                (geom, 3)
            }
        };
        let mut wiggle = None;
        let mut shear = None;
        while k < rest.len() {
            match rest.word(k, "a keyword")? {
                "wiggle" => {
                    let d = rest.word(k + 1, "the wiggle dimension x, y or z")?;
                    let dim = dim_of(d).ok_or_else(|| {
                        Diag::new("expected the wiggle dimension x, y or z").word(d)
                    })?;
                    let amplitude = rest.f64(k + 2, "the wiggle amplitude")?;
                    let period = rest.positive(k + 3, "the wiggle period")?;
                    wiggle = Some(Wiggle {
                        dim,
                        amplitude,
                        period,
                    });
                    k += 4;
                }
                "shear" => {
                    let d = rest.word(k + 1, "the shear dimension x, y or z")?;
                    let dim = dim_of(d).ok_or_else(|| {
                        Diag::new("expected the shear dimension x, y or z").word(d)
                    })?;
                    let v = rest.f64(k + 2, "the shear velocity")?;
                    shear = Some((dim, v));
                    k += 3;
                }
                "contacts" | "temperature" | "store_contacts" => {
                    return Err(
                        Diag::new("sable does not support this fix wall/gran keyword yet")
                            .word(rest.w[k].text.clone()),
                    )
                }
                _ => return Err(rest.unknown_keyword(k, &["wiggle", "shear"])),
            }
        }
        if wiggle.is_some() && shear.is_some() {
            return Err(Diag::new("cannot wiggle and shear the same wall").word("shear"));
        }
        match geom {
            WallGeom::Plane { dim, .. } => {
                if let Some((d, _)) = shear {
                    if d == dim {
                        return Err(Diag::new(
                            "a plane wall cannot be sheared along its own normal",
                        )
                        .word(["x", "y", "z"][d]));
                    }
                }
            }
            WallGeom::ZCylinder { .. } => {
                // LAMMPS: Invalid wiggle direction for fix wall/gran
                if let Some(w) = wiggle {
                    if w.dim != 2 {
                        return Err(Diag::new(
                            "a zcylinder wall wiggles along z only (LAMMPS: Invalid wiggle direction for fix wall/gran)",
                        )
                        .word(["x", "y", "z"][w.dim]));
                    }
                }
                if let Some((d, _)) = shear {
                    if d != 2 {
                        return Err(Diag::new(
                            "sable does not support a rotating zcylinder (shear x or y) yet: LAMMPS 2025 adds each bead's rotation velocity to the wall velocity of the next ones; shear z is supported",
                        )
                        .word(["x", "y", "z"][d]));
                    }
                }
            }
        }
        Ok(WallGran {
            law,
            geom,
            wiggle,
            shear,
            time_origin: step,
            modern_form,
        })
    }

    /// The wall's motion as text (`wiggle z 1 6.3`, `shear x 0.5`), None for a fixed wall.
    pub fn motion(&self) -> Option<String> {
        let d = ["x", "y", "z"];
        if let Some(w) = self.wiggle {
            Some(format!("wiggle {} {} {}", d[w.dim], w.amplitude, w.period))
        } else {
            self.shear.map(|(k, v)| format!("shear {} {v}", d[k]))
        }
    }

    /// Does this wall keep per-atom contact history ([`WallLaw::history_size`] values per atom)?
    pub(crate) fn has_history(&self) -> bool {
        match &self.law {
            WallLaw::Legacy { law, .. } => law.has_history() && !self.frictionless(),
            WallLaw::Granular(m) => m.has_history(),
        }
    }

    /// A 2013-law wall with xmu = 0: the Coulomb limit xmu |Fn| makes the tangential force zero
    /// whatever the shear, so neither the history nor the tangential force is computed (unless
    /// `SABLE_PLAN=all` or `wall` asks for them, to measure what leaving them out saves).
    pub fn frictionless(&self) -> bool {
        matches!(&self.law, WallLaw::Legacy { p, .. } if p.xmu == 0.0)
            && !crate::engine::force::keep("wall")
    }

    /// Wall positions and velocity at `step` (LAMMPS `FixWallGran::post_force` preamble).
    pub(crate) fn wall_state(&self, step: i64, dt: f64) -> (f64, f64, [f64; 3]) {
        let (lo, hi) = match self.geom {
            WallGeom::Plane { lo, hi, .. } => (lo, hi),
            WallGeom::ZCylinder { .. } => (0.0, 0.0),
        };
        let mut wlo = lo;
        let mut whi = hi;
        let mut vwall = [0.0; 3];
        if let Some(w) = self.wiggle {
            let omega = 2.0 * std::f64::consts::PI / w.period;
            let arg = omega * (step - self.time_origin) as f64 * dt;
            if w.dim == self.geom.wallstyle() {
                wlo = lo + w.amplitude - w.amplitude * arg.cos();
                whi = hi + w.amplitude - w.amplitude * arg.cos();
            }
            vwall[w.dim] = w.amplitude * omega * arg.sin();
        } else if let Some((d, v)) = self.shear {
            vwall[d] = v;
        }
        (wlo, whi, vwall)
    }

    /// Forces and torques of the wall on the atoms of the group. `history` is the per-atom array
    /// ([`WallLaw::history_size`] per atom) when the law keeps history; `update` is false
    /// during setup (no history increment on the setup force call, as LAMMPS).
    #[allow(clippy::too_many_arguments)]
    pub fn forces(
        &self,
        atoms: &mut Atoms,
        groupbit: u32,
        history: Option<&mut [f64]>,
        step: i64,
        dt: f64,
        update: bool,
        rotate: bool,
    ) -> Option<Crossed> {
        let (wlo, whi, vwall) = self.wall_state(step, dt);
        let dim = self.geom.wallstyle();
        let ctx = WallCtx {
            x: &atoms.x,
            v: &atoms.v,
            omega: &atoms.omega,
            radius: &atoms.radius,
            rmass: &atoms.rmass,
            mask: &atoms.mask,
            groupbit,
            wlo,
            whi,
            vwall,
            dim,
            update,
            rotate,
            dt,
        };
        // atom by atom, each independent: split in chunks across threads; the first atom
        // through the wall (lowest index) is the one reported
        let n = atoms.len();
        let chunk = crate::threads::chunk_len(n, 1024);
        let f = &mut atoms.f;
        let t = &mut atoms.torque;
        let hw = self.law.history_size();
        let mut hists: Vec<Option<&mut [f64]>> = match history {
            Some(h) => h.chunks_mut(hw * chunk).map(Some).collect(),
            None => (0..n.div_ceil(chunk)).map(|_| None).collect(),
        };
        if crate::threads::split(n, 1024) {
            use rayon::prelude::*;
            f.par_chunks_mut(chunk)
                .zip(t.par_chunks_mut(chunk))
                .zip(hists.par_iter_mut())
                .enumerate()
                .filter_map(|(c, ((f, t), h))| {
                    self.contacts(&ctx, c * chunk, f, t, h.as_deref_mut())
                })
                .min_by_key(|c| c.index)
        } else {
            f.chunks_mut(chunk)
                .zip(t.chunks_mut(chunk))
                .zip(hists.iter_mut())
                .enumerate()
                .filter_map(|(c, ((f, t), h))| {
                    self.contacts(&ctx, c * chunk, f, t, h.as_deref_mut())
                })
                .min_by_key(|c| c.index)
        }
    }

    /// The wall contacts of atoms `i0..i0 + f.len()`.
    fn contacts(
        &self,
        w: &WallCtx<'_>,
        i0: usize,
        fs: &mut [V3],
        ts: &mut [V3],
        mut hist: Option<&mut [f64]>,
    ) -> Option<Crossed> {
        let (wlo, whi, dim, dt, update) = (w.wlo, w.whi, w.dim, w.dt, w.update);
        let frictionless = self.frictionless();
        let mut crossed = None;
        for di in 0..fs.len() {
            let i = i0 + di;
            if w.mask[i] & w.groupbit == 0 {
                continue;
            }
            let radius = w.radius[i];
            // del: from the wall's nearest point to the centre; rwall: the wall's curvature term
            let (del, rsq, rwall) = match self.geom {
                WallGeom::Plane { .. } => {
                    let xi = w.x[i][dim];
                    let del1 = xi - wlo;
                    let del2 = whi - xi;
                    let d = if del1 < del2 { del1 } else { -del2 };
                    // a centre on the far side of the plane: the bead went through the wall
                    if (del1 < 0.0 || del2 < 0.0) && crossed.is_none() {
                        crossed = Some(Crossed {
                            index: i,
                            wall: if del1 < 0.0 { wlo } else { whi },
                            dim,
                        });
                    }
                    let mut del = [0.0; 3];
                    del[dim] = d;
                    (del, d * d, 0.0)
                }
                WallGeom::ZCylinder { radius: cylradius } => {
                    // LAMMPS FixWallGran::post_force, ZCYLINDER: the normal runs from the axis;
                    // beyond reach, a distance of R along z (never a contact)
                    let (x, y) = (w.x[i].x, w.x[i].y);
                    let delxy = (x * x + y * y).sqrt();
                    let delr = cylradius - delxy;
                    let (del, rwall) = if delr > radius {
                        ([0.0, 0.0, cylradius], 0.0)
                    } else {
                        // rwall = -2 R_c inside the cylinder (concave), +2 R_c outside
                        let rwall = if delxy < cylradius {
                            -2.0 * cylradius
                        } else {
                            2.0 * cylradius
                        };
                        ([-delr / delxy * x, -delr / delxy * y, 0.0], rwall)
                    };
                    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                    (del, rsq, rwall)
                }
            };
            let hw = self.law.history_size();
            let mut h: Option<&mut [f64]> =
                hist.as_deref_mut().map(|h| &mut h[hw * di..hw * (di + 1)]);
            if !self.law.touch(rsq, radius, rwall, h.as_deref_mut()) {
                if let Some(h) = h {
                    h.fill(0.0);
                }
                continue;
            }
            let om = if w.rotate {
                w.omega[i]
            } else {
                Default::default()
            };
            let c = Bodies {
                del,
                rsq,
                radi: radius,
                radj: 0.0,
                vi: [w.v[i].x, w.v[i].y, w.v[i].z],
                vj: w.vwall,
                omegai: [om.x, om.y, om.z],
                omegaj: [0.0; 3],
                meff: w.rmass[i],
            };
            let e = self
                .law
                .contact(&c, rsq.sqrt(), rwall, frictionless, h, update, dt);
            let f = &mut fs[di];
            f.x += e.f[0];
            f.y += e.f[1];
            f.z += e.f[2];
            let t = &mut ts[di];
            t.x += e.ti[0];
            t.y += e.ti[1];
            t.z += e.ti[2];
        }
        crossed
    }
}

impl FixStyle for WallGran {
    fn setmask(&self) -> u32 {
        mask::POST_FORCE
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        // an atom of a rigid body meets the wall with its body's mass (LAMMPS `mass_rigid`):
        // those masses stand in the mass column while the wall works
        let bodies = sys.mass_rigid.len() == sys.atoms.len() && !sys.mass_rigid.is_empty();
        if bodies {
            std::mem::swap(&mut sys.atoms.rmass, &mut sys.mass_rigid);
        }
        let r = self.post_force_masses(sys, c);
        if bodies {
            std::mem::swap(&mut sys.atoms.rmass, &mut sys.mass_rigid);
        }
        r
    }
    fn energy_input(&self, id: &str) -> Option<String> {
        self.motion().map(|_| format!("the wall of fix {id} moves"))
    }
    /// LAMMPS's FixWallGran registers its per-atom arrays whether or not the model keeps a
    /// history (`replicate` refuses it either way: measured on LAMMPS 22 Jul 2025).
    fn stores_peratom(&self) -> bool {
        true
    }
    fn column(&self) -> Option<ColumnSpec> {
        self.has_history().then_some(ColumnSpec {
            width: self.law.history_size(),
            restart: true,
        })
    }
    fn time_origin(&self) -> Option<i64> {
        Some(self.time_origin)
    }
    /// A moving wall keeps its time origin in the restart file, under its motion.
    fn restart_state(&self) -> Option<RestartState> {
        self.motion().map(|key| RestartState {
            key,
            time_origin: self.time_origin,
        })
    }
    /// A moving wall defined right after `read_restart` (same ID, same motion, no
    /// `reset_timestep`) continues from the file's time origin; LAMMPS would restart it.
    fn restart(
        &mut self,
        st: &RestartState,
        same_step: bool,
        step: i64,
        id: &str,
    ) -> (bool, Option<String>) {
        if !same_step {
            return (false, None);
        }
        if self.time_origin == st.time_origin {
            return (true, None);
        }
        self.time_origin = st.time_origin;
        (
            true,
            Some(format!(
                "fix {id}: the wall motion continues from the restart file (time origin step {}); LAMMPS would restart it at step {step}",
                st.time_origin
            )),
        )
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        if self.frictionless() {
            vec![format!(
                "fix {} wall/gran: xmu = 0: wall shear history and tangential force left out",
                f.id
            )]
        } else {
            Vec::new()
        }
    }
}

/// The contact law of `fix wall/gran` and `fix wall/gran/region` (`style`): the 2013 form
/// (numbers right after the style, law from the pair style) or the 2025 form. Returns the law,
/// the words after it (the wall), and for the 2013 form its 2025 line.
pub(crate) fn parse_law<'a>(
    a: &Args<'a>,
    pair: Option<&GranPair>,
    header: &str,
    style: &str,
) -> Result<(WallLaw, Args<'a>, Option<String>)> {
    let first = a.word(
        0,
        "a wall model (hooke, hooke/history, hertz/history, granular) or Kn",
    )?;
    let (law, rest, modern) = if crate::input::args::parse_f64(first).is_some() {
        // 2013: Kn Kt gamma_n gamma_t xmu dampflag, law from the pair style
        let pair = pair.ok_or_else(|| {
                Diag::new(
                    "the 2013 form of fix wall/gran (numbers right after wall/gran) takes its \
                     contact model from the pair style, and no pair style is defined yet",
                )
                .word(first)
                .help("put pair_style gran/... before this fix, or use the 2025 form 'wall/gran hooke/history Kn Kt ...'")
            })?;
        let p = legacy_params(a, pair)?;
        let rest = a.from(6);
        let wall_text = rest.joined();
        let modern = modern_wall_gran_style(header, style, pair.law, &p, &wall_text);
        (WallLaw::Legacy { law: pair.law, p }, rest, Some(modern))
    } else {
        let (model, used) = GranularModel::parse_wall_model(a)?;
        (WallLaw::Granular(Box::new(model)), a.from(used), None)
    };
    Ok((law, rest, modern))
}

/// What the wall contacts read: the atom columns and the wall's state on this step.
struct WallCtx<'a> {
    x: &'a [V3],
    v: &'a [V3],
    omega: &'a [V3],
    radius: &'a [f64],
    rmass: &'a [f64],
    mask: &'a [u32],
    groupbit: u32,
    wlo: f64,
    whi: f64,
    vwall: [f64; 3],
    dim: usize,
    update: bool,
    rotate: bool,
    dt: f64,
}

/// The six legacy numbers (the pair style's rules for NULL and dampflag, 2013
/// `FixWallGran::FixWallGran`); `limit_damping` follows the pair style.
fn legacy_params(a: &Args, pair: &GranPair) -> Result<GranParams> {
    let mut p = crate::pair::gran_hooke_history::parse_params(a)?;
    p.limit_damping = pair.p.limit_damping;
    Ok(p)
}

/// The LAMMPS 2025 line that computes the 2013 law (checked to 3e-13 for hooke/history in
/// ../shared/notes/lammps-legacy.md): `header` is `ID group`, `law` and `p` the pair style's law
/// and the wall's six numbers as sable reads them, `wall` the words after the six numbers.
/// Shared by the one-line note of the 2013 form and `sable translate`; where this line is not
/// the 2013 law, [`modern_wall_gran_inexact`] says why.
pub fn modern_wall_gran(header: &str, law: GranLaw, p: &GranParams, wall: &str) -> String {
    modern_wall_gran_style(header, "wall/gran", law, p, wall)
}

/// [`modern_wall_gran`] for `style` wall/gran or wall/gran/region.
pub(crate) fn modern_wall_gran_style(
    header: &str,
    style: &str,
    law: GranLaw,
    p: &GranParams,
    wall: &str,
) -> String {
    let xgammat = if p.gamman > 0.0 {
        p.gammat / p.gamman
    } else {
        0.0
    };
    let model = match law {
        GranLaw::Hooke => format!(
            "granular hooke {} {} tangential linear_nohistory {} {} damping mass_velocity",
            p.kn, p.gamman, xgammat, p.xmu
        ),
        GranLaw::HookeHistory => format!(
            "granular hooke {} {} tangential linear_history {} {} {} damping mass_velocity",
            p.kn, p.gamman, p.kt, xgammat, p.xmu
        ),
        GranLaw::HertzHistory => format!(
            "granular hertz {} {} tangential mindlin {} {} {} damping viscoelastic",
            p.kn, p.gamman, p.kt, xgammat, p.xmu
        ),
    };
    format!("fix {header} {style} {model} {wall}")
}

/// Why the line of [`modern_wall_gran`] does not compute exactly the 2013 law sable computes for
/// a 2013 wall, or None when it does (hooke and hooke/history with gamma_n > 0 and no
/// `limit_damping`).
pub(crate) fn modern_wall_gran_inexact(law: GranLaw, p: &GranParams) -> Option<String> {
    let mut why = Vec::new();
    if law == GranLaw::HertzHistory {
        why.push(
            "under gran/hertz/history the 2013 wall law has no exact LAMMPS 2025 form: the \
             granular hertz/mindlin/viscoelastic line is the nearest one, not checked against \
             the 2013 law (sable computes the 2013 law)"
                .to_string(),
        );
    }
    if p.gamman == 0.0 && p.gammat > 0.0 {
        why.push(format!(
            "gamma_n = 0 with gamma_t = {}: the 2025 line gives the tangential damping as a \
             fraction of the normal one, so the wall has none",
            p.gammat
        ));
    }
    if p.limit_damping {
        why.push(
            "the pair style has limit_damping, which sable applies to this wall too; the 2025 \
             line has no limit_damping"
                .to_string(),
        );
    }
    (!why.is_empty()).then(|| why.join("; "))
}

impl WallGran {
    /// [`FixStyle::post_force`] with the contact masses in place.
    fn post_force_masses(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        let atoms = &mut sys.atoms;
        let crossed = match c.column.filter(|_| self.has_history()) {
            Some(col) => {
                // the history column taken out while the wall works on the atoms
                let mut h = atoms.take_column(col);
                let r = self.forces(
                    atoms,
                    c.groupbit,
                    Some(&mut h),
                    c.step,
                    c.dt,
                    c.update,
                    c.omega,
                );
                atoms.put_column(col, h);
                r
            }
            None => self.forces(atoms, c.groupbit, None, c.step, c.dt, c.update, c.omega),
        };
        if let Some(x) = crossed {
            c.crossed = c.crossed.or(Some(crate::fix::Crossing {
                index: x.index,
                dim: x.dim,
                wall: x.wall,
            }));
        }
        Ok(())
    }
}
