//! `fix wall/gran/region`: the surface of a region as a frictional granular wall (doc
//! `fix_wall_gran_region.rst`; LAMMPS `src/GRANULAR/fix_wall_gran_region.cpp`).
//!
//! The contact laws are those of `fix wall/gran` ([`WallLaw`], 2013 and 2025 syntax), applied to
//! every point of the region's surface a bead touches ([`Region::surface`]): the inner faces of
//! a `side in` region (a bead may touch several at once, e.g. the floor and the side of a
//! cylinder), the nearest outer point of a `side out` one. A bead is considered only while its
//! centre is in the region (`Region::match`; with an `open` face every bead is).
//!
//! Contact history, as LAMMPS keeps it: per bead, the number of wall contacts, the face
//! (`iwall`) of each, and the law's history values per contact (3 for the 2013 laws, the
//! model's `size_history` for the 2025 ones, the JKR touch flag first); a contact keeps its
//! history as long as the bead keeps touching the same face, whatever the other faces do, and
//! across neighbor rebuilds (it is a per-atom array, sorted and saved in restart files with the
//! atoms).
//!
//! LAMMPS refuses `wiggle` and `shear` here ("Cannot wiggle or shear with fix
//! wall/gran/region"); a moving wall is a region with `move`/`rotate` (`Region::motion`). As
//! LAMMPS's `post_force` does for a dynamic region: its variables are evaluated once per force
//! call (`Region::prematch`, here in the fix's `prepare`), the wall's velocity is the difference
//! of the displacement and the angle from the previous call over dt (`Region::set_velocity`,
//! zero at step 0 and whenever the previous call was this step), and each contact takes the
//! velocity of its point (`Region::velocity_contact`). A region deleted and defined again
//! between runs is looked up again at the next run (`FixWallGranRegion::init`): LAMMPS warns
//! and resets its motion (the previous displacement and angle to 0), and keeps the contact
//! history, face by face. LAMMPS tells the regions apart by address, and a region defined right
//! after its delete often takes the freed one (no warning then); sable warns at every
//! redefinition ([`Region::serial`]). The motion is the same either way: a new region's
//! previous displacement and angle are 0 from its constructor.

use crate::atoms::Atoms;
use crate::domain::{Contact, Motion, Region, Shape};
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::wall_gran::{self, WallLaw};
use crate::fix::{mask, ColumnSpec, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pair::gran::Bodies;
use crate::pair::gran_hooke_history::GranPair;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "wall/gran/region",
        status: Status::Partial,
        summary: "the surface of a block, cylinder or cone region (open faces too) or of a union or intersect of them, static or moving, as a frictional wall (2013 and 2025 syntax), per-face contact history",
        usage: "fix ID group wall/gran/region model params region RID",
        notes: "the contact laws of `wall/gran` (2013 and 2025 forms) on the surface of a \
        `block`, `cylinder` or `cone` region, `side in` (every inner face a bead touches, up to 3 \
        at once for a block, 2 for a cylinder or cone) or `side out` (the nearest outer point), \
        open faces left out (LAMMPS's `surface_interior`/`surface_exterior` operation for \
        operation, the y cone's end contacts along z as LAMMPS's); a `union` or `intersect` of \
        them (LAMMPS's contacts of each region on the combined surface, walls numbered by \
        `cmax`; moving regions inside move its surface, and its contacts have no wall velocity, \
        as LAMMPS 22 Jul 2025 gives them none; a union seen from outside refused: LAMMPS gives \
        it no force): tests/live region_cone_wall.in, region_mixer.in, region_cone_faces.in, \
        byte-identical dumps; the 2025 `granular` sub-models of `wall/gran` (jkr, the \
        rescaled Mindlin models, rolling, twisting: tests/wall_granular.rs on a cylinder, \
        byte-identical dumps; JKR's contacts sought within the radius, as LAMMPS's \
        `pulloff_distance(R, 0)` is 0); contact history \
        per face, the model's `size_history` values each, kept across neighbor rebuilds and in \
        restart files, in LAMMPS's slot order \
        (`update_contacts`); the 2013 law on a curved face projects the shear history where the \
        2025 line rotates it, so the printed 2025 line is exact on flat faces only; \
        a region with `move`/`rotate` moves the wall: its velocity at each contact point is \
        LAMMPS's (the displacement and angle differenced over dt, zero at a run's setup when the \
        region continues; the angular velocity is the angle's rate times the axis as given, not \
        made unit length, as LAMMPS's `set_velocity`); a region deleted and defined again between \
        runs warns and resets its motion, and the contact history is kept (LAMMPS `init`; LAMMPS \
        warns only when the new region's address differs from the old one's, which a region \
        defined right after its delete often reuses: granregion.box warns once for its four \
        redefinitions, sable four times; the motion is the same, a new region starts from rest); \
        not kept in restart files (LAMMPS keeps the previous displacement there); \
        `wiggle`/`shear` refused (LAMMPS too), `contacts`/`temperature` not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    let w = WallGranRegion::parse(f.args, sim.gran(), f.header, sim.regions())?;
    if let Some(m) = &w.modern_form {
        let curved = curved(&w.region);
        sim.note_once(&format!(
            "legacy 'fix {} wall/gran/region {}' (model from the pair style) means '{m}' in LAMMPS 2025{}",
            f.header,
            f.args.joined(),
            if curved { wall_gran::CURVED } else { "" }
        ));
    }
    if let WallLaw::Granular(m) = &w.law {
        if let Some(n) = m.note() {
            sim.note_once(&n);
        }
    }
    Ok(Box::new(w))
}

/// Has the region a curved face (a cylinder's or a cone's side, a sphere), where the 2013 and
/// 2025 laws part?
fn curved(r: &Region) -> bool {
    match &r.shape {
        Shape::Cylinder { .. } | Shape::Cone { .. } | Shape::Sphere { .. } => true,
        Shape::Union(rs) | Shape::Intersect(rs) => rs.iter().any(curved),
        _ => false,
    }
}

/// Values per bead of the history array for `tmax` contacts of `sh` history values each:
/// ncontact, walls[tmax], history[tmax][sh] (LAMMPS's `ncontact`, `walls`, `history_many`).
pub(crate) const fn width(tmax: usize, sh: usize) -> usize {
    1 + tmax + sh * tmax
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct WallGranRegion {
    pub law: WallLaw,
    /// the region's ID; the region itself is looked up again at every run (LAMMPS `init`)
    pub region_id: String,
    pub region: Region,
    /// the 2025 line of a 2013 line, to report
    pub modern_form: Option<String>,
    /// the motion of a moving region, as LAMMPS's `Region` keeps it
    pub vel: RegionVel,
    /// contacts kept per bead: the region's `tmax` when the fix was defined (LAMMPS sizes its
    /// arrays then)
    pub tmax: usize,
}

/// What LAMMPS's `Region` keeps of its motion for `set_velocity` and `velocity_contact`: the
/// displacement and angle of the previous call (`prev`, reset to 0 by `reset_vel`), the step
/// of the last call (`vel_timestep`, -1 at every run's init), the translational and angular
/// velocities and the moved rotation point (`rpoint`).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct RegionVel {
    prev: [f64; 4],
    vel_timestep: Option<i64>,
    v: [f64; 3],
    omega: [f64; 3],
    rpoint: [f64; 3],
}

impl RegionVel {
    /// LAMMPS `Region::set_velocity` at `step`, after the variables of `m` were evaluated.
    fn set(&mut self, m: &Motion, step: i64, dt: f64) {
        if self.vel_timestep == Some(step) {
            return;
        }
        self.vel_timestep = Some(step);
        if m.moves {
            for k in 0..3 {
                self.v[k] = if step > 0 {
                    (m.d[k] - self.prev[k]) / dt
                } else {
                    0.0
                };
                self.prev[k] = m.d[k];
            }
        }
        if m.theta_var.is_some() {
            for k in 0..3 {
                self.rpoint[k] = m.point[k] + m.d[k];
            }
            if step > 0 {
                let angvel = (m.theta - self.prev[3]) / dt;
                for k in 0..3 {
                    self.omega[k] = angvel * m.axis[k];
                }
            } else {
                self.omega = [0.0; 3];
            }
            self.prev[3] = m.theta;
        }
    }

    /// LAMMPS `Region::velocity_contact`: the wall's velocity at the contact point of a bead
    /// at `x` (the point is `x - del`).
    fn at(&self, m: &Motion, x: &[f64; 3], c: &Contact) -> [f64; 3] {
        let mut vw = [0.0; 3];
        if m.moves {
            vw = self.v;
        }
        if m.theta_var.is_some() {
            let xc = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
            let (o, p) = (&self.omega, &self.rpoint);
            vw[0] += o[1] * (xc[2] - p[2]) - o[2] * (xc[1] - p[1]);
            vw[1] += o[2] * (xc[0] - p[0]) - o[0] * (xc[2] - p[2]);
            vw[2] += o[0] * (xc[1] - p[1]) - o[1] * (xc[0] - p[0]);
        }
        vw
    }
}

impl WallGranRegion {
    /// Parse everything after `wall/gran/region`: the law as `fix wall/gran`, then
    /// `region RID`. `regions` are the regions defined so far.
    pub fn parse(
        a: &Args,
        pair: Option<&GranPair>,
        header: &str,
        regions: &indexmap::IndexMap<String, Region>,
    ) -> Result<WallGranRegion> {
        let (law, rest, modern_form) = wall_gran::parse_law(a, pair, header, "wall/gran/region")?;
        let w = rest.word(0, "the wall style 'region' (then the region ID)")?;
        if w != "region" {
            if ["xplane", "yplane", "zplane", "zcylinder"].contains(&w) {
                return Err(Diag::new(format!(
                    "fix wall/gran/region takes 'region RID'; a {w} wall is fix wall/gran"
                ))
                .word(w));
            }
            return Err(rest.unknown_keyword(0, &["region"]));
        }
        let rid = rest.word(1, "a region ID")?;
        let region = lookup(regions, rid)?;
        if rest.len() > 2 {
            return Err(match rest.word(2, "a keyword")? {
                w @ ("wiggle" | "shear") => Diag::new(
                    "LAMMPS: Cannot wiggle or shear with fix wall/gran/region; a moving region wall is a region with 'move' or 'rotate'",
                )
                .word(w),
                w @ ("contacts" | "temperature") => Diag::new(
                    "sable does not support this fix wall/gran/region keyword yet",
                )
                .word(w),
                _ => rest.unknown_keyword(2, &["wiggle", "shear", "contacts"]),
            });
        }
        Ok(WallGranRegion {
            law,
            region_id: rid.to_string(),
            tmax: region.tmax(),
            region,
            modern_form,
            vel: RegionVel::default(),
        })
    }

    /// Does this wall keep contact history?
    pub(crate) fn has_history(&self) -> bool {
        match &self.law {
            WallLaw::Legacy { law, .. } => law.has_history() && !self.frictionless(),
            WallLaw::Granular(m) => m.has_history(),
        }
    }

    /// A 2013-law wall with xmu = 0 (as [`wall_gran::WallGran::frictionless`]).
    pub fn frictionless(&self) -> bool {
        matches!(&self.law, WallLaw::Legacy { p, .. } if p.xmu == 0.0)
            && !crate::engine::force::keep("wall")
    }

    /// The region again, as it is at the start of a run (LAMMPS `FixWallGranRegion::init`:
    /// "Region ID for fix wall/gran/region does not exist" if it was deleted). Returns true
    /// when it is another region than the last run's (deleted and defined again): its motion
    /// starts again from rest (LAMMPS `reset_vel`). Every run starts its velocity bookkeeping
    /// again (LAMMPS `Region::init`: `vel_timestep = -1`).
    pub(crate) fn refresh(&mut self, regions: &indexmap::IndexMap<String, Region>) -> Result<bool> {
        let region = lookup(regions, &self.region_id)?;
        if region.tmax() > self.tmax {
            return Err(Diag::new(format!(
                "region {} was defined again with more contacts per bead ({}) than when this fix was defined ({}): define the fix again after the region",
                self.region_id,
                region.tmax(),
                self.tmax
            ))
            .word(self.region_id.clone()));
        }
        let changed = region.serial != self.region.serial;
        self.region = region;
        if changed {
            self.vel.prev = [0.0; 4];
        }
        self.vel.vel_timestep = None;
        Ok(changed)
    }

    /// Forces and torques of the region's surface on the atoms of the group (LAMMPS
    /// `FixWallGranRegion::post_force`; the velocity of a moving region's wall was set for this
    /// step, [`RegionVel::set`]). `history` is
    /// the per-atom array of [`width`] values when the law keeps history; `update` is false
    /// during setup. Errs if a bead touches more faces than the region allows.
    #[allow(clippy::too_many_arguments)]
    pub fn forces(
        &self,
        atoms: &mut Atoms,
        groupbit: u32,
        mut history: Option<&mut [f64]>,
        dt: f64,
        update: bool,
        rotate: bool,
    ) -> Result<()> {
        let region = &self.region;
        let tmax = region.tmax();
        let sh = self.law.history_size();
        let (hmax, width) = (self.tmax, width(self.tmax, sh));
        let frictionless = self.frictionless();
        let legacy = matches!(self.law, WallLaw::Legacy { .. });
        let mut contact = Vec::with_capacity(region.cmax());
        // LAMMPS's c2r[]: the history slot of each contact
        let mut c2r = vec![0usize; hmax];
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let x = atoms.x[i];
            if !region.contains(&x) {
                continue;
            }
            let radius = atoms.radius[i];
            // LAMMPS asks for the contacts within radius + pulloff_distance(radius, 0), which
            // is the radius (JKR's pull-off distance of a zero radius is 0)
            let reach = match &self.law {
                WallLaw::Granular(m) => radius + m.region_pulloff(radius),
                WallLaw::Legacy { .. } => radius,
            };
            let nc = region.surface(&x, reach, &mut contact);
            if nc > tmax {
                return Err(Diag::new(format!(
                    "atom {} touches {nc} faces of region {} at once, more than the {tmax} a bead can (LAMMPS: Too many wall/gran/region contacts for one particle): the region is too small for its beads",
                    atoms.tag[i], region.id
                )));
            }
            // LAMMPS's history maintenance: c2r[] maps to the history slots
            c2r.fill(0);
            if let Some(h) = history.as_deref_mut() {
                let h = &mut h[width * i..width * (i + 1)];
                if nc == 0 {
                    h[0] = 0.0;
                    continue;
                }
                if nc == 1 {
                    c2r[0] = 0;
                    let iwall = contact[0].iwall as f64;
                    if h[0] == 0.0 {
                        h[0] = 1.0;
                        h[1] = iwall;
                        h[1 + hmax..1 + hmax + sh].fill(0.0);
                    } else if h[0] > 1.0 || iwall != h[1] {
                        update_contacts(h, hmax, sh, &contact[..nc], &mut c2r);
                    }
                } else {
                    update_contacts(h, hmax, sh, &contact[..nc], &mut c2r);
                }
            }
            for (ic, ct) in contact.iter().enumerate().take(nc) {
                let slot = width * i + 1 + hmax + sh * c2r[ic];
                let rsq = ct.r * ct.r;
                // LAMMPS 2025 GranularModel::check_contact (WALLREGION): touching if
                // r^2 < R^2 (JKR: its own test, its touch flag first in the contact's history);
                // the 2013 law takes every contact the region reports
                if !legacy
                    && !self.law.touch(
                        rsq,
                        radius,
                        ct.radius,
                        history.as_deref_mut().map(|h| &mut h[slot..slot + sh]),
                    )
                {
                    if let Some(h) = history.as_deref_mut() {
                        h[slot..slot + sh].fill(0.0);
                    }
                    continue;
                }
                // a union's or intersect's contacts take its own velocity, which LAMMPS 22
                // Jul 2025 never sets (Region::velocity_contact is not virtual there): a
                // moving region inside one moves the wall's surface but gives its contacts no
                // velocity (measured: a bead on a turning paddle of an intersect is not dragged)
                let vj = match &region.motion {
                    Some(m) => self.vel.at(m, &[x.x, x.y, x.z], ct),
                    None => [0.0; 3],
                };
                let om = if rotate {
                    atoms.omega[i]
                } else {
                    Default::default()
                };
                let c = Bodies {
                    del: ct.del,
                    rsq,
                    radi: radius,
                    radj: 0.0,
                    vi: [atoms.v[i].x, atoms.v[i].y, atoms.v[i].z],
                    vj,
                    omegai: [om.x, om.y, om.z],
                    omegaj: [0.0; 3],
                    meff: atoms.rmass[i],
                };
                let h: Option<&mut [f64]> = history.as_deref_mut().map(|h| &mut h[slot..slot + sh]);
                let e = self
                    .law
                    .contact(&c, ct.r, ct.radius, frictionless, h, update, dt);
                let f = &mut atoms.f[i];
                f.x += e.f[0];
                f.y += e.f[1];
                f.z += e.f[2];
                let t = &mut atoms.torque[i];
                t.x += e.ti[0];
                t.y += e.ti[1];
                t.z += e.ti[2];
            }
        }
        Ok(())
    }
}

/// A union searched from outside: `side out`, or inside an intersect or union that is
/// (LAMMPS flips the sub-regions' sides for an outer search).
fn outer_union(r: &Region) -> Option<&Region> {
    fn find(r: &Region, inside: bool) -> Option<&Region> {
        match &r.shape {
            Shape::Union(_) if !inside => Some(r),
            Shape::Union(rs) | Shape::Intersect(rs) => rs
                .iter()
                .find_map(|s| find(s, if inside { s.inside } else { !s.inside })),
            _ => None,
        }
    }
    find(r, r.inside)
}

fn lookup(regions: &indexmap::IndexMap<String, Region>, rid: &str) -> Result<Region> {
    if let Some(r) = regions.get(rid) {
        if let Some(u) = r.unsupported_wall() {
            let a = if u.style.starts_with(['a', 'e', 'i', 'o', 'u']) {
                "an"
            } else {
                "a"
            };
            let inner = if u.id == rid {
                String::new()
            } else {
                format!(" (region {rid} holds region {}, {a} {})", u.id, u.style)
            };
            return Err(Diag::new(format!(
                "sable's wall/gran/region takes block, cylinder, cone, plane and sphere regions and unions and intersects of them, not {a} {} region yet{inner}",
                u.style
            ))
            .word(rid));
        }
        if let Some(u) = outer_union(r) {
            return Err(Diag::new(format!(
                "region {} is a union seen from outside (side out{}): LAMMPS 22 Jul 2025 gives such a wall no force (its RegUnion::surface_exterior stores 0 as the contact distance), so sable refuses it; an intersect of the regions with side out is the same surface",
                u.id,
                if u.id == rid { String::new() } else { format!(", inside region {rid}") }
            ))
            .word(rid));
        }
    }
    regions.get(rid).cloned().ok_or_else(|| {
        let known: Vec<&str> = regions.keys().map(|s| s.as_str()).collect();
        let mut d = Diag::new(format!(
            "no region with this ID for fix wall/gran/region (LAMMPS: Region {rid} for fix wall/gran/region does not exist){}",
            if known.is_empty() {
                String::new()
            } else {
                format!(": defined regions are {}", known.join(", "))
            }
        ))
        .word(rid);
        if let Some(h) = crate::error::did_you_mean(rid, known.iter().copied()) {
            d = d.help(h);
        }
        d
    })
}

/// LAMMPS `FixWallGranRegion::update_contacts` on one bead's history `h` (layout of [`width`]
/// for `tmax` contacts):
/// drop the stored contacts whose face is no longer touched (the last one is moved into the
/// gap), add the new faces with zero history, and fill `c2r`. LAMMPS writes the slot of an old
/// contact as `c2r[slot] = contact` but reads `c2r[contact]`; with at most two contacts the map
/// is its own inverse, and sable keeps LAMMPS's assignment so that three agree too.
fn update_contacts(h: &mut [f64], tmax: usize, sh: usize, contacts: &[Contact], c2r: &mut [usize]) {
    let walls = |h: &[f64], m: usize| h[1 + m];
    let mut iold = 0;
    while iold < h[0] as usize {
        let w = walls(h, iold);
        if !contacts.iter().any(|c| c.iwall as f64 == w) {
            let ilast = h[0] as usize - 1;
            let (a, b) = (1 + tmax + sh * iold, 1 + tmax + sh * ilast);
            for j in 0..sh {
                h[a + j] = h[b + j];
            }
            h[1 + iold] = h[1 + ilast];
            h[0] -= 1.0;
        } else {
            iold += 1;
        }
    }
    let nold = h[0] as usize;
    for (inew, c) in contacts.iter().enumerate() {
        let iwall = c.iwall as f64;
        match (0..nold).find(|&m| walls(h, m) == iwall) {
            Some(m) => c2r[m] = inew,
            None => {
                let iadd = h[0] as usize;
                c2r[iadd] = inew;
                h[1 + tmax + sh * iadd..1 + tmax + sh * iadd + sh].fill(0.0);
                h[1 + iadd] = iwall;
                h[0] += 1.0;
            }
        }
    }
}

impl FixStyle for WallGranRegion {
    /// `prepare` only for a moving region (its variables are evaluated before each force
    /// call); the region is looked up again at each run's setup, before the first force call,
    /// and the bit is read at each call, so a region that starts moving at a run is followed.
    fn setmask(&self) -> u32 {
        if self.region.dynamic() {
            mask::POST_FORCE | mask::PREPARE
        } else {
            mask::POST_FORCE
        }
    }
    /// The run's checks: the variables of a moving region exist and are equal-style (LAMMPS
    /// `Region::init`: "Variable name for region does not exist", "Variable for region is not
    /// equal style"), before the step evaluates them.
    fn init(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<()> {
        let Some(r) = sim.regions().get(&self.region_id) else {
            return Ok(());
        };
        for m in r.motions() {
            for name in m.dvar.iter().chain(std::iter::once(&m.theta_var)).flatten() {
                let word = format!("v_{name}");
                let style = sim.variable_style(name);
                if style == Some("equal") {
                    continue;
                }
                let mut d = match style {
                None => Diag::new(format!(
                    "region {} of this wall moves with v_{name} ({}), and there is no variable {name} (LAMMPS: Variable name for region does not exist): define it with 'variable {name} equal ...'",
                    self.region_id, m.origin
                )),
                Some(v) => Diag::new(format!(
                    "region {} of this wall moves with v_{name} ({}), which is {v}-style, not equal-style (LAMMPS: Variable for region is not equal style)",
                    self.region_id, m.origin
                )),
            }
            .word(word);
                if style.is_none() {
                    if let Some(h) = crate::error::did_you_mean(name, sim.variable_names()) {
                        d = d.help(h);
                    }
                }
                return Err(d.in_command(&f.origin, "fix wall/gran/region"));
            }
        }
        Ok(())
    }
    /// Run setup: the region as it is now; another region of the ID than the last run's warns
    /// as LAMMPS does and resets its motion.
    fn setup_run(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        let changed = self
            .refresh(sim.regions())
            .map_err(|e| e.in_command(&f.origin, "fix wall/gran/region"))?;
        if changed {
            sim.warn(&format!(
                "Region properties for region {} changed between runs, resetting its motion",
                self.region_id
            ));
        }
        Ok(())
    }
    /// A moving region's variables at this force call (LAMMPS `Region::prematch` in
    /// `post_force`), for the step to see as plain numbers.
    fn prepare(&mut self, sim: &mut dyn Pointers, f: &FixInfo, hook: u32) -> Result<()> {
        if hook != mask::POST_FORCE || !self.region.dynamic() {
            return Ok(());
        }
        let step = sim.sys().step;
        sim.prematch_region(&self.region_id).map_err(|e| {
            e.in_command(&f.origin, "fix wall/gran/region")
                .at_step(step)
        })?;
        self.region.take_motion_state(sim.region(&self.region_id)?);
        Ok(())
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        if let Some(m) = &self.region.motion {
            self.vel.set(m, c.step, c.dt);
        }
        // an atom of a rigid body meets the wall with its body's mass (LAMMPS `mass_rigid`):
        // those masses stand in the mass column while the wall works
        let bodies = sys.mass_rigid.len() == sys.atoms.len() && !sys.mass_rigid.is_empty();
        if bodies {
            std::mem::swap(&mut sys.atoms.rmass, &mut sys.mass_rigid);
        }
        let atoms = &mut sys.atoms;
        let r = match c.column.filter(|_| self.has_history()) {
            Some(col) => {
                // the history column taken out while the wall works on the atoms
                let mut h = atoms.take_column(col);
                let r = self.forces(atoms, c.groupbit, Some(&mut h), c.dt, c.update, c.omega);
                atoms.put_column(col, h);
                r
            }
            None => self.forces(atoms, c.groupbit, None, c.dt, c.update, c.omega),
        };
        if bodies {
            std::mem::swap(&mut sys.atoms.rmass, &mut sys.mass_rigid);
        }
        r.map_err(|e| e.at_step(c.step))
    }
    fn energy_input(&self, id: &str) -> Option<String> {
        self.region.dynamic().then(|| {
            format!(
                "the wall of fix {id} moves (region {} ... move/rotate)",
                self.region_id
            )
        })
    }
    /// LAMMPS's FixWallGran registers its per-atom arrays whether or not the model keeps a
    /// history (`replicate` refuses it either way: measured on LAMMPS 22 Jul 2025).
    fn stores_peratom(&self) -> bool {
        true
    }
    fn column(&self) -> Option<ColumnSpec> {
        self.has_history().then_some(ColumnSpec {
            width: width(self.tmax, self.law.history_size()),
            restart: true,
        })
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        if self.frictionless() {
            vec![format!(
                "fix {} wall/gran/region: xmu = 0: wall shear history and tangential force left out",
                f.id
            )]
        } else {
            Vec::new()
        }
    }
}
