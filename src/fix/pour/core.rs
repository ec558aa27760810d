//! Bead insertion of LAMMPS `fix pour` (GRANULAR package), reproduced so that
//! the same seed and parameters give the same beads as LAMMPS 22 Jul 2025
//! (same positions, radii, masses, velocities, same count per event), bit for
//! bit.  Engine independent: the caller supplies the existing atoms and the
//! box and receives the new beads.
//!
//! Scope: atom style sphere, 3-d and 2-d, single atoms or the molecules of
//! one template (`mol`, LAMMPS's MOLECULE mode: a random rotation about the
//! template's geometric center, every atom tested for overlap, each atom put
//! back into the periodic box with its image flags; no density draw), one
//! MPI rank (the LAMMPS algorithm is rank-independent, so this equals any
//! rank count). `shake` is refused.
//!
//! The parameters (`PourParams`) are parsed in [`super::params`]; the random stream is
//! LAMMPS's park generator (`crate::random::park`).
//!
//! References (read, not copied): LAMMPS `src/GRANULAR/fix_pour.cpp`,
//! `src/GRANULAR/fix_pour.h`, `src/domain.cpp` (minimum image),
//! `src/random_park.cpp`, doc page `doc/src/fix_pour.rst`.
//!
//! # Life cycle, mapped to LAMMPS
//!
//! * `PourParams::parse` ~ the fix constructor's argument parsing (errors
//!   carry LAMMPS's texts).
//! * `Pour::new` ~ the one-time part of `FixPour::init()`: in LAMMPS 2025 the
//!   insertion schedule (nper, nfreq, first step) is computed at the first
//!   `run`/`minimize` setup after the fix was defined, with the timestep and
//!   gravity valid *then* (fix for lammps/lammps issue #4338).  The generator
//!   is created (and warmed up with 30 draws) when the fix is defined; as no
//!   draw happens in between, creating it here is equivalent.
//! * `Pour::setup_run(step)` ~ `setup_pre_exchange()`: LAMMPS calls it in the
//!   setup of every `run` (not in `run N pre no` after the first run).  It
//!   moves the next insertion to `step + 1` if beads remain to be poured,
//!   so every new `run` starts with an insertion event, whatever the
//!   schedule.  Call it at the start of every such run (the first included).
//! * `Pour::recheck(gravity)` ~ the checks `init()` repeats at later runs.
//! * `Pour::insert(step, ...)` ~ `pre_exchange()`, called on every step on
//!   which LAMMPS reneighbors; it does nothing unless `step` is the
//!   scheduled insertion step.  In a velocity-Verlet step it runs after the
//!   first half-kick and the drift, *before* periodic wrapping, the neighbor
//!   build and the force computation.  So the existing positions to pass are
//!   the drifted, not yet wrapped ones; the new beads then take part in the
//!   force computation of the same step and receive only the closing
//!   half-kick (their dumped velocity at that step is `v0 + dt/2 * F/m`,
//!   position unchanged).
//!
//! # Atom IDs (done by the caller)
//!
//! Each accepted bead of an event gets ID `base + seq + 1`, `seq` being its
//! 0-based rank among the beads accepted in that event (`PouredBead::seq`),
//! in the order of `Insertion::beads`.  With `id max` (default) `base` is the
//! largest atom ID present at the event; with `id next` it is the largest ID
//! present at the first run setup plus every bead accepted since by this fix.
//! `Pour::id_base(current_max_id)` returns it (call it before `insert`).
//! Beads accepted but not created (see `Insertion::not_created`) still use
//! up their IDs, as in LAMMPS.

use crate::atoms::V3;
use crate::domain::{minimum_image, Domain};
use crate::random::park::{RanPark, RanParkState};

/// 4*pi/3 as LAMMPS's `MathConst::MY_4PI3` literal 4.18879020478639098461
/// rounds to double (shortest form of the same value; checked in tests).
const MY_4PI3: f64 = 4.188790204786391;
/// LAMMPS `MY_PI` (3.14159265358979323846) rounds to the std constant.
const MY_PI: f64 = std::f64::consts::PI;
/// Tolerance of the gravity direction test and of `molfrac` sums.
const EPSILON: f64 = 0.001;
/// Tolerance of the `diam poly` fraction sum.
/// Draws LAMMPS throws away right after seeding the generator.
const WARMUP_DRAWS: usize = 30;

pub use super::params::*;
// ---------------------------------------------------------------------------
// Gravity
// ---------------------------------------------------------------------------

/// Gravity as `fix gravity` stores it: a signed magnitude and a unit
/// direction.  Fix pour uses `grav = -magnitude * ftm2v` and requires the
/// direction to be (0, 0, -1) within 0.001 per component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PourGravity {
    pub magnitude: f64,
    pub direction: [f64; 3],
    /// LAMMPS `force->ftm2v` (1 for units si, cgs, lj, micro, nano).
    pub ftm2v: f64,
}

impl PourGravity {
    /// From `fix gravity MAG vector X Y Z` (3-d): the direction is
    /// normalised as fix gravity does (divide by the Euclidean length).
    pub fn from_fix_vector(magnitude: f64, dir: [f64; 3]) -> Self {
        let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        PourGravity {
            magnitude,
            direction: [dir[0] / len, dir[1] / len, dir[2] / len],
            ftm2v: 1.0,
        }
    }

    /// From the total acceleration vector.  Magnitude = Euclidean length.
    /// Exact for an axis-aligned vector; for a tilted one the length may
    /// differ from the deck's magnitude in the last bit (prefer
    /// `from_fix_vector`), and a negative magnitude cannot be expressed.
    pub fn from_vector(g: [f64; 3]) -> Self {
        let m = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        let direction = if m > 0.0 {
            [g[0] / m, g[1] / m, g[2] / m]
        } else {
            [0.0, 0.0, 0.0]
        };
        PourGravity {
            magnitude: m,
            direction,
            ftm2v: 1.0,
        }
    }

    fn grav(&self) -> f64 {
        -self.magnitude * self.ftm2v
    }

    /// Fix pour drops beads along -z in 3d, along -y in 2d.
    fn check_direction(&self, dim2: bool) -> Result<(), String> {
        let [x, y, z] = self.direction;
        if dim2 {
            if x.abs() > EPSILON || (y + 1.0).abs() > EPSILON || z.abs() > EPSILON {
                return Err("Gravity must point in -y to use with fix pour in 2d".into());
            }
        } else if x.abs() > EPSILON || y.abs() > EPSILON || (z + 1.0).abs() > EPSILON {
            return Err("Gravity must point in -z to use with fix pour in 3d".into());
        }
        Ok(())
    }
}

impl From<[f64; 3]> for PourGravity {
    fn from(g: [f64; 3]) -> Self {
        PourGravity::from_vector(g)
    }
}

// ---------------------------------------------------------------------------
// Output types and saved state
// ---------------------------------------------------------------------------

/// One new bead.  Angular velocity is zero.
#[derive(Debug, Clone, PartialEq)]
pub struct PouredBead {
    pub x: [f64; 3],
    pub v: [f64; 3],
    pub omega: [f64; 3],
    pub radius: f64,
    pub rmass: f64,
    pub atom_type: i32,
    /// 0-based rank among the beads accepted in this event (ID offset).
    pub seq: usize,
    /// image flags (a molecule's atom put back into the periodic box)
    pub image: [i32; 3],
    /// molecule mode: the molecule of the event it belongs to and the template
    /// atom it is, 0-based
    pub mol_atom: Option<(usize, usize)>,
}

/// One molecule of an event (molecule mode): what the rigid-body fix needs
/// (LAMMPS `set_molecule`'s arguments).
#[derive(Debug, Clone, PartialEq)]
pub struct PouredMolecule {
    /// the position of its geometric center
    pub xgeom: [f64; 3],
    /// the velocity of its atoms
    pub v: [f64; 3],
    /// its rotation about the geometric center
    pub quat: [f64; 4],
    /// the `seq` of its first atom
    pub first_seq: usize,
}

/// Result of one call to `Pour::insert`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Insertion {
    pub step: i64,
    /// False if `step` was not an insertion step (nothing else is set).
    pub performed: bool,
    /// Beads aimed for in this event: min(nper, N - inserted so far).
    pub requested: i32,
    /// Beads placed without overlap; LAMMPS adds this to its count.
    pub accepted: i32,
    /// New beads to create, in LAMMPS's creation order.
    pub beads: Vec<PouredBead>,
    /// The molecules accepted (molecule mode), in order.
    pub molecules: Vec<PouredMolecule>,
    /// Accepted beads that LAMMPS does not create because their centre lies
    /// outside the current box (only possible if the box shrank below the
    /// region, e.g. shrink-wrapped boundaries).  LAMMPS still counts them
    /// (and its atom count then disagrees, which ends in a lost-atoms
    /// check); sable gets them reported here.
    pub not_created: usize,
    /// Existing atoms that took part in the overlap test.
    pub n_near: usize,
    /// Placement attempts used from the budget `requested * Nattempt`.
    pub attempts: i64,
    /// `Some("Fewer insertions than requested")` when accepted < requested,
    /// the warning LAMMPS prints.
    pub warning: Option<String>,
}

/// Everything needed to resume a pour exactly after a restart.  LAMMPS does
/// not store it (its restarts cannot continue a pour exactly); sable does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PourState {
    rng: RanParkState,
    ninserted: i32,
    next_step: i64,
    first_step: i64,
    next_id_base: i64,
}

impl PourState {
    /// Integer state of the Park–Miller generator.
    pub fn rng_seed(&self) -> i32 {
        self.rng.seed
    }
    pub fn set_rng_seed(&mut self, s: i32) {
        self.rng.seed = s;
    }
    /// Full generator state (fix pour never uses the Gaussian cache).
    pub fn rng_state(&self) -> RanParkState {
        self.rng
    }
    pub fn set_rng_state(&mut self, s: RanParkState) {
        self.rng = s;
    }
    /// Beads accepted so far (the fix's global scalar).
    pub fn inserted(&self) -> i32 {
        self.ninserted
    }
    pub fn set_inserted(&mut self, n: i32) {
        self.ninserted = n;
    }
    /// Next insertion step; 0 when the pour is complete.
    pub fn next_step(&self) -> i64 {
        self.next_step
    }
    pub fn set_next_step(&mut self, s: i64) {
        self.next_step = s;
    }
    /// Step of the first insertion (origin of the `rate` motion).
    pub fn first_step(&self) -> i64 {
        self.first_step
    }
    pub fn set_first_step(&mut self, s: i64) {
        self.first_step = s;
    }
    /// ID base for the next event under `id next`.
    pub fn next_id_base(&self) -> i64 {
        self.next_id_base
    }
    pub fn set_next_id_base(&mut self, b: i64) {
        self.next_id_base = b;
    }
    /// One-line text form: `rng_seed inserted next_step first_step next_id_base`.
    pub fn to_text(&self) -> String {
        format!(
            "{} {} {} {} {}",
            self.rng.seed, self.ninserted, self.next_step, self.first_step, self.next_id_base
        )
    }
    pub fn from_text(s: &str) -> Result<PourState, String> {
        let w: Vec<&str> = s.split_whitespace().collect();
        if w.len() != 5 {
            return Err(format!("bad fix pour state '{s}'"));
        }
        let e = |x: &str| format!("bad fix pour state field '{x}'");
        Ok(PourState {
            rng: RanParkState {
                seed: w[0].parse().map_err(|_| e(w[0]))?,
                has_cached_gaussian: false,
                cached_gaussian: 0.0,
            },
            ninserted: w[1].parse().map_err(|_| e(w[1]))?,
            next_step: w[2].parse().map_err(|_| e(w[2]))?,
            first_step: w[3].parse().map_err(|_| e(w[3]))?,
            next_id_base: w[4].parse().map_err(|_| e(w[4]))?,
        })
    }
}

// ---------------------------------------------------------------------------
// The fix
// ---------------------------------------------------------------------------

#[derive(Debug, Clone)]
enum Sizes {
    One(f64),
    Range(f64, f64),
    Poly(Vec<f64>, Vec<f64>),
}

/// A configured fix pour.
#[derive(Debug, Clone)]
pub struct Pour {
    params: PourParams,
    rng: RanPark,
    sizes: Sizes,
    radius_max: f64,
    // region, flattened
    cyl: bool,
    xlo: f64,
    xhi: f64,
    ylo: f64,
    yhi: f64,
    zlo: f64,
    zhi: f64,
    xc: f64,
    yc: f64,
    rc: f64,
    /// a 2d run: beads fall along -y from the block's top in y, at z = 0
    dim2: bool,
    /// molecule mode: the template's farthest atom surface from its center
    /// (LAMMPS `molradius_max`), the overlap margin of existing atoms
    molradius_max: f64,
    /// the largest radius of a new atom, for the overlap search
    rmax_new: f64,
    grav: f64,
    dt: f64,
    nper: i32,
    nfreq: i32,
    nfinal: i32,
    ninserted: i32,
    nfirst: i64,
    next_step: i64,
    next_id_base: i64,
    info: String,
}

impl Pour {
    /// Sets the fix up as LAMMPS does at the first run setup after its
    /// definition.  `definition_step` is the timestep then (LAMMPS forbids
    /// `reset_timestep` while a fix pour exists, so it is the step at which
    /// the fix was defined); `dt` the timestep size then; `dom` the
    /// simulation box (LAMMPS checks the region against the box when the
    /// fix is defined).
    ///
    /// Errors, as LAMMPS: region outside the box, zero beads per event,
    /// gravity not along -z.  In addition (sable only) a gravity magnitude
    /// <= 0 is refused: LAMMPS accepts it but then computes 0 steps between
    /// events and NaN velocities.
    pub fn new(
        params: PourParams,
        definition_step: i64,
        dt: f64,
        gravity: impl Into<PourGravity>,
        dom: &Domain,
    ) -> Result<Pour, String> {
        let gravity = gravity.into();
        let (box_lo, box_hi) = (dom.boxlo, dom.boxhi);

        // region geometry and its containment in the box
        let (cyl, xlo, xhi, ylo, yhi, zlo, zhi, xc, yc, rc) = match params.region {
            PourRegion::Block { lo, hi } => {
                if lo[0] < box_lo[0]
                    || hi[0] > box_hi[0]
                    || lo[1] < box_lo[1]
                    || hi[1] > box_hi[1]
                    || lo[2] < box_lo[2]
                    || hi[2] > box_hi[2]
                {
                    return Err("Insertion region extends outside simulation box".into());
                }
                (
                    false, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], 0.0, 0.0, 0.0,
                )
            }
            PourRegion::ZCylinder {
                center,
                radius,
                lo,
                hi,
            } => {
                let (xc, yc, rc) = (center[0], center[1], radius);
                if xc - rc < box_lo[0]
                    || xc + rc > box_hi[0]
                    || yc - rc < box_lo[1]
                    || yc + rc > box_hi[1]
                    || lo < box_lo[2]
                    || hi > box_hi[2]
                {
                    return Err("Insertion region extends outside simulation box".into());
                }
                (true, 0.0, 0.0, 0.0, 0.0, lo, hi, xc, yc, rc)
            }
        };

        // (a cylinder in 2d is refused by the parse)
        let dim2 = dom.dimension == 2 && !cyl;

        // generator: seeded at definition, 30 draws thrown away
        let mut rng =
            RanPark::new(params.seed).map_err(|_| "Illegal fix pour command".to_string())?;
        for _ in 0..WARMUP_DRAWS {
            rng.uniform();
        }

        let sizes = match &params.diam {
            PourDiameter::One(d) => Sizes::One(0.5 * d),
            PourDiameter::Range(a, b) => Sizes::Range(0.5 * a, 0.5 * b),
            PourDiameter::Poly(v) => Sizes::Poly(
                v.iter().map(|p| 0.5 * p.0).collect(),
                v.iter().map(|p| p.1).collect(),
            ),
        };
        let radius_max = params.max_radius();

        if gravity.magnitude <= 0.0 {
            return Err(format!(
                "fix pour needs a positive gravity magnitude, got {} (LAMMPS would insert beads with NaN velocities)",
                fmt_g(gravity.magnitude)
            ));
        }
        let grav = gravity.grav();

        // steps between events: time for a bead released at the top with
        // speed vz to reach the bottom of the (possibly moving) region
        // (in 2d: speed vy, along y)
        let (v_relative, delta) = if dim2 {
            (params.vy2 - params.rate, yhi - ylo)
        } else {
            (params.vz - params.rate, zhi - zlo)
        };
        let t = (-v_relative - (v_relative * v_relative - 2.0 * grav * delta).sqrt()) / grav;
        let nfreq = (t / dt + 0.5) as i32;

        // beads per event from the volume fraction
        // (in 2d: areas, the region's rectangle and the largest disc)
        let volume = if dim2 {
            (xhi - xlo) * (yhi - ylo)
        } else if !cyl {
            let mut dy = yhi - ylo;
            if dy < 2.0 * radius_max {
                dy = 2.0 * radius_max;
            }
            (xhi - xlo) * dy * (zhi - zlo)
        } else {
            MY_PI * rc * rc * (zhi - zlo)
        };
        let molradius_max = params.template.as_ref().map_or(0.0, |m| m.molradius);
        let rmax_new = match &params.template {
            Some(m) => (0..m.natoms())
                .map(|i| m.radius_of(i))
                .fold(radius_max, f64::max),
            None => radius_max,
        };
        let volume_one = match &sizes {
            _ if params.template.is_some() && dim2 => MY_PI * molradius_max * molradius_max,
            _ if params.template.is_some() => {
                MY_4PI3 * molradius_max * molradius_max * molradius_max
            }
            Sizes::One(_) | Sizes::Range(..) if dim2 => MY_PI * radius_max * radius_max,
            Sizes::One(_) | Sizes::Range(..) => MY_4PI3 * radius_max * radius_max * radius_max,
            Sizes::Poly(r, f) => {
                let mut s = 0.0;
                for k in 0..r.len() {
                    s += if dim2 {
                        (MY_PI * r[k] * r[k]) * f[k]
                    } else {
                        (MY_4PI3 * r[k] * r[k] * r[k]) * f[k]
                    };
                }
                s
            }
        };
        let nper = (params.vol_fraction * volume / volume_one) as i32;
        if nper == 0 {
            return Err("Fix pour insertion count per timestep is 0".into());
        }
        let nfinal =
            (definition_step + 1 + (params.n_insert as i64 - 1) / nper as i64 * nfreq as i64)
                as i32;
        let info = format!(
            "Particle insertion: {} every {} steps, {} by step {}",
            nper, nfreq, params.n_insert, nfinal
        );

        // LAMMPS prints the line above, then checks the direction
        gravity.check_direction(dim2)?;

        Ok(Pour {
            rng,
            sizes,
            radius_max,
            cyl,
            xlo,
            xhi,
            ylo,
            yhi,
            zlo,
            zhi,
            xc,
            yc,
            rc,
            dim2,
            molradius_max,
            rmax_new,
            grav,
            dt,
            nper,
            nfreq,
            nfinal,
            ninserted: 0,
            nfirst: definition_step + 1,
            next_step: definition_step + 1,
            next_id_base: 0,
            info,
            params,
        })
    }

    /// The line LAMMPS prints at setup, without newline, e.g.
    /// `Particle insertion: 9096 every 9899 steps, 10000 by step 9900`.
    pub fn info_line(&self) -> &str {
        &self.info
    }
    pub fn params(&self) -> &PourParams {
        &self.params
    }
    /// Beads per event.
    pub fn nper(&self) -> i32 {
        self.nper
    }
    /// Steps between events.
    pub fn nfreq(&self) -> i32 {
        self.nfreq
    }
    /// Last step of the schedule as printed ("by step ...").
    pub fn nfinal(&self) -> i32 {
        self.nfinal
    }
    /// Beads accepted so far (the fix's global scalar).
    pub fn inserted(&self) -> i32 {
        self.ninserted
    }
    /// Next insertion step, or None when the pour is complete.
    pub fn next_insertion_step(&self) -> Option<i64> {
        if self.next_step > 0 && self.ninserted < self.params.n_insert {
            Some(self.next_step)
        } else {
            None
        }
    }
    /// Largest bead radius this fix inserts; LAMMPS's granular pair styles
    /// include it in their cutoff (for the fix's atom type).
    pub fn max_radius(&self) -> f64 {
        self.radius_max
    }
    /// Radius the fix reports for atom type `itype` (LAMMPS `extract("radius")`):
    /// the max radius for its own type, 0 otherwise.
    pub fn radius_for_type(&self, itype: i32) -> f64 {
        if itype == self.params.atom_type {
            self.radius_max
        } else {
            0.0
        }
    }

    /// Start of a run (LAMMPS `setup_pre_exchange`): if beads remain, the
    /// next insertion happens at `step + 1`.  Call at the setup of every run
    /// (including the first; not for `run N pre no` after the first run).
    pub fn setup_run(&mut self, step: i64) {
        self.next_step = if self.ninserted < self.params.n_insert {
            step + 1
        } else {
            0
        };
    }

    /// Checks LAMMPS repeats at every later run setup.
    pub fn recheck(&self, gravity: impl Into<PourGravity>) -> Result<(), String> {
        let g = gravity.into();
        if g.grav() != self.grav {
            return Err("Gravity changed since fix pour was created".into());
        }
        g.check_direction(self.dim2)
    }

    /// LAMMPS refuses a `timestep` command with a fix pour once any run has
    /// been made: this is its message.
    pub fn timestep_change_error() -> &'static str {
        "Cannot change timestep with fix pour"
    }

    /// For `id next`: the largest atom ID at the first run setup (LAMMPS
    /// looks it up once, then counts).  Ignored under `id max`.
    pub fn set_initial_max_id(&mut self, max_id: i64) {
        self.next_id_base = max_id;
    }

    /// Base of the IDs of the next event: bead k gets `base + seq + 1`.
    pub fn id_base(&self, current_max_id: i64) -> i64 {
        match self.params.id_mode {
            PourIdMode::Max => current_max_id,
            PourIdMode::Next => self.next_id_base,
        }
    }

    pub fn state(&self) -> PourState {
        PourState {
            rng: self.rng.full_state(),
            ninserted: self.ninserted,
            next_step: self.next_step,
            first_step: self.nfirst,
            next_id_base: self.next_id_base,
        }
    }

    /// Restores a saved state into a fix rebuilt with the same parameters,
    /// timestep and gravity.
    pub fn restore_state(&mut self, st: &PourState) -> Result<(), String> {
        self.rng = RanPark::from_state(st.rng)?;
        self.ninserted = st.ninserted;
        self.next_step = st.next_step;
        self.nfirst = st.first_step;
        self.next_id_base = st.next_id_base;
        Ok(())
    }

    /// Insertion event (LAMMPS `pre_exchange`).  Does nothing unless `step`
    /// is the scheduled step; call it on every step (a missed scheduled
    /// step stalls the pour, as it would in LAMMPS).  `existing_x` are the positions of all atoms
    /// at that point of the step (drifted, not yet wrapped into the periodic
    /// box) and `existing_radius` their radii; `dom` the current box.
    pub fn insert(
        &mut self,
        step: i64,
        existing_x: &[[f64; 3]],
        existing_radius: &[f64],
        dom: &Domain,
    ) -> Insertion {
        assert_eq!(existing_x.len(), existing_radius.len());
        if self.next_step <= 0 || self.next_step != step {
            return Insertion {
                step,
                ..Default::default()
            };
        }

        let mut nnew = self.nper;
        if self.ninserted + nnew > self.params.n_insert {
            nnew = self.params.n_insert - self.ninserted;
        }

        // current z extent (y in 2d) of the (possibly moving) region
        let shift = (step - self.nfirst) as f64 * self.dt * self.params.rate;
        let (lo_current, hi_current) = if self.dim2 {
            (self.ylo + shift, self.yhi + shift)
        } else {
            (self.zlo + shift, self.zhi + shift)
        };

        let (box_lo, box_hi) = (dom.boxlo, dom.boxhi);

        // existing atoms that could touch a new bead
        let mut near = NearList::new(self.rmax_new, dom);
        for (x, &r) in existing_x.iter().zip(existing_radius) {
            if self.could_overlap(x, r, lo_current, hi_current, dom) {
                near.push(*x, r);
            }
        }
        let n_near = near.len();
        near.build(lo_current, hi_current, self);

        let p = self.params.clone();
        let maxiter = nnew.wrapping_mul(p.max_attempt);
        let mut attempt: i32 = 0;
        let mut nsuccess = 0;
        let mut beads = Vec::new();
        let mut not_created = 0usize;

        if let Some(t) = p.template.clone() {
            return self
                .insert_molecules(step, &t, nnew, near, n_near, lo_current, hi_current, dom);
        }
        while nsuccess < nnew {
            let rn = self.rng.uniform();
            let h = hi_current - rn * rn * (hi_current - lo_current);
            let radtmp = sample_radius(&self.sizes, &mut self.rng);

            let mut placed = None;
            while attempt < maxiter {
                attempt += 1;
                let c = self.random_xy(h);
                if !near.overlaps(c, radtmp) {
                    placed = Some(c);
                    break;
                }
            }
            let Some(coord) = placed else { break };

            let seq = nsuccess as usize;
            nsuccess += 1;
            near.add(coord, radtmp);

            // velocity: random xy, z as if fallen from the region top (2d: random x, y as
            // if fallen, vz = 0)
            let (vx, vy, vz) = if self.dim2 {
                let vx = p.vx.0 + self.rng.uniform() * (p.vx.1 - p.vx.0);
                let vy = -(p.vy2 * p.vy2 + 2.0 * self.grav * (coord[1] - hi_current)).sqrt();
                (vx, vy, 0.0)
            } else {
                let vx = p.vx.0 + self.rng.uniform() * (p.vx.1 - p.vx.0);
                let vy = p.vy.0 + self.rng.uniform() * (p.vy.1 - p.vy.0);
                let vz = -(p.vz * p.vz + 2.0 * self.grav * (coord[2] - hi_current)).sqrt();
                (vx, vy, vz)
            };
            // density: one draw even if lo == hi
            let dens = p.dens.0 + self.rng.uniform() * (p.dens.1 - p.dens.0);

            // LAMMPS creates the atom only if inside the box, or above it (along z, y in 2d)
            let inside = |d: usize| coord[d] >= box_lo[d] && coord[d] < box_hi[d];
            let up = if self.dim2 { 1 } else { 2 };
            let created =
                (0..3).filter(|&d| d != up).all(inside) && (inside(up) || coord[up] >= box_hi[up]);
            if created {
                beads.push(PouredBead {
                    x: coord,
                    v: [vx, vy, vz],
                    omega: [0.0; 3],
                    radius: radtmp,
                    rmass: 4.0 * MY_PI / 3.0 * radtmp * radtmp * radtmp * dens,
                    atom_type: p.atom_type,
                    seq,
                    image: [0; 3],
                    mol_atom: None,
                });
            } else {
                not_created += 1;
            }
        }

        self.ninserted += nsuccess;
        self.next_id_base += nsuccess as i64;
        let warning = if nsuccess < nnew {
            Some("Fewer insertions than requested".to_string())
        } else {
            None
        };
        self.schedule_next();

        Insertion {
            step,
            performed: true,
            requested: nnew,
            accepted: nsuccess,
            beads,
            molecules: Vec::new(),
            not_created,
            n_near,
            attempts: attempt as i64,
            warning,
        }
    }

    /// The molecule mode of [`Pour::insert`] (LAMMPS `pre_exchange` with
    /// `mode == MOLECULE`): per attempt a point at height h, the molfrac draw,
    /// the rotation axis (3 draws in 3d; +z in 2d) and angle; every atom of
    /// the turned molecule tested against the listed ones; per molecule the
    /// velocity draws (no density: the template's masses).
    #[allow(clippy::too_many_arguments)]
    fn insert_molecules(
        &mut self,
        step: i64,
        t: &crate::molecule::Molecule,
        nnew: i32,
        mut near: NearList,
        n_near: usize,
        lo_current: f64,
        hi_current: f64,
        dom: &Domain,
    ) -> Insertion {
        use crate::rigid_math as mx;
        let p = self.params.clone();
        let natom = t.natoms();
        let maxiter = nnew.wrapping_mul(p.max_attempt);
        let mut attempt: i32 = 0;
        let mut nsuccess = 0;
        let mut beads = Vec::new();
        let mut molecules = Vec::new();
        let mut not_created = 0usize;
        let mut seq = 0usize;
        let (box_lo, box_hi) = (dom.boxlo, dom.boxhi);
        let up = if self.dim2 { 1 } else { 2 };
        while nsuccess < nnew {
            let rn = self.rng.uniform();
            let h = hi_current - rn * rn * (hi_current - lo_current);
            let mut placed = None;
            while attempt < maxiter {
                attempt += 1;
                let coord = self.random_xy(h);
                // which molecule of the template (one in sable): the draw is made
                let rng = self.rng.uniform();
                let mut imol = 0;
                while imol + 1 < p.molfrac.len() && rng > p.molfrac[imol] {
                    imol += 1;
                }
                let mut r = if self.dim2 {
                    [0.0, 0.0, 1.0]
                } else {
                    [
                        self.rng.uniform() - 0.5,
                        self.rng.uniform() - 0.5,
                        self.rng.uniform() - 0.5,
                    ]
                };
                let theta = self.rng.uniform() * 2.0 * MY_PI;
                mx::norm3(&mut r);
                let quat = mx::axisangle_to_quat(&r, theta);
                let rotmat = mx::quat_to_mat(&quat);
                let mut coords = Vec::with_capacity(natom);
                for i in 0..natom {
                    let c = mx::matvec(&rotmat, &t.dx[i]);
                    let mut x = V3::new(c[0] + coord[0], c[1] + coord[1], c[2] + coord[2]);
                    let mut img = [0i32; 3];
                    dom.remap(&mut x, &mut img);
                    coords.push(([x.x, x.y, x.z], t.radius_of(i), img));
                }
                if !coords.iter().any(|(x, rad, _)| near.overlaps(*x, *rad)) {
                    placed = Some((coord, quat, coords));
                    break;
                }
            }
            let Some((coord, quat, coords)) = placed else {
                break;
            };
            nsuccess += 1;
            for (x, rad, _) in &coords {
                near.add(*x, *rad);
            }
            let v = if self.dim2 {
                let vx = p.vx.0 + self.rng.uniform() * (p.vx.1 - p.vx.0);
                let vy = -(p.vy2 * p.vy2 + 2.0 * self.grav * (coord[1] - hi_current)).sqrt();
                [vx, vy, 0.0]
            } else {
                let vx = p.vx.0 + self.rng.uniform() * (p.vx.1 - p.vx.0);
                let vy = p.vy.0 + self.rng.uniform() * (p.vy.1 - p.vy.0);
                let vz = -(p.vz * p.vz + 2.0 * self.grav * (coord[2] - hi_current)).sqrt();
                [vx, vy, vz]
            };
            molecules.push(PouredMolecule {
                xgeom: coord,
                v,
                quat,
                first_seq: seq,
            });
            for (m, (x, rad, img)) in coords.into_iter().enumerate() {
                let inside = |d: usize| x[d] >= box_lo[d] && x[d] < box_hi[d];
                let created =
                    (0..3).filter(|&d| d != up).all(inside) && (inside(up) || x[up] >= box_hi[up]);
                if created {
                    beads.push(PouredBead {
                        x,
                        v,
                        omega: [0.0; 3],
                        radius: rad,
                        rmass: t.mass_of(m),
                        atom_type: p.atom_type + t.types[m],
                        seq: seq + m,
                        image: img,
                        mol_atom: Some((molecules.len() - 1, m)),
                    });
                } else {
                    not_created += 1;
                }
            }
            seq += natom;
        }
        self.ninserted += nsuccess;
        self.next_id_base += seq as i64;
        let warning = (nsuccess < nnew).then(|| "Fewer insertions than requested".to_string());
        self.schedule_next();
        Insertion {
            step,
            performed: true,
            requested: nnew,
            accepted: nsuccess,
            beads,
            molecules,
            not_created,
            n_near,
            attempts: attempt as i64,
            warning,
        }
    }

    /// The next event nfreq steps on, or none once every bead is in (end of LAMMPS's
    /// `pre_exchange`).
    fn schedule_next(&mut self) {
        if self.ninserted < self.params.n_insert {
            self.next_step += self.nfreq as i64;
        } else {
            self.next_step = 0;
        }
    }

    /// LAMMPS `FixPour::overlap(i)`: keep an existing atom if its centre is
    /// within (its radius + radius_max) of the region's bounding box
    /// (periodic wrap included), for a cylinder of the disc.
    fn could_overlap(
        &self,
        x: &[f64; 3],
        r: f64,
        lo_current: f64,
        hi_current: f64,
        dom: &Domain,
    ) -> bool {
        let delta = if self.params.template.is_some() {
            r + self.molradius_max
        } else {
            r + self.radius_max
        };
        if self.dim2 {
            if outside(dom, 0, x[0], self.xlo - delta, self.xhi + delta) {
                return false;
            }
            if outside(dom, 1, x[1], lo_current - delta, hi_current + delta) {
                return false;
            }
        } else if !self.cyl {
            if outside(dom, 0, x[0], self.xlo - delta, self.xhi + delta) {
                return false;
            }
            if outside(dom, 1, x[1], self.ylo - delta, self.yhi + delta) {
                return false;
            }
            if outside(dom, 2, x[2], lo_current - delta, hi_current + delta) {
                return false;
            }
        } else {
            let mut d = V3::new(x[0] - self.xc, x[1] - self.yc, 0.0);
            dom.minimum_image(&mut d);
            let rsq = d[0] * d[0] + d[1] * d[1];
            let rr = self.rc + delta;
            if rsq > rr * rr {
                return false;
            }
            if outside(dom, 2, x[2], lo_current - delta, hi_current + delta) {
                return false;
            }
        }
        true
    }

    /// A random point at height h: uniform in the block's xy rectangle, or
    /// in the cylinder's disc by rejection from its bounding square.
    fn random_xy(&mut self, h: f64) -> [f64; 3] {
        if self.dim2 {
            // 2d: uniform in x, at height h along y, on the plane z = 0
            let x = self.xlo + self.rng.uniform() * (self.xhi - self.xlo);
            [x, h, 0.0]
        } else if !self.cyl {
            let x = self.xlo + self.rng.uniform() * (self.xhi - self.xlo);
            let y = self.ylo + self.rng.uniform() * (self.yhi - self.ylo);
            [x, y, h]
        } else {
            let (r1, r2) = loop {
                let r1 = self.rng.uniform() - 0.5;
                let r2 = self.rng.uniform() - 0.5;
                if r1 * r1 + r2 * r2 < 0.25 {
                    break (r1, r2);
                }
            };
            [
                self.xc + 2.0 * r1 * self.rc,
                self.yc + 2.0 * r2 * self.rc,
                h,
            ]
        }
    }
}

/// Radius of the next bead: fixed, uniform in [lo, hi], or a poly class
/// picked by walking the cumulative fractions until they reach the draw.
fn sample_radius(sizes: &Sizes, rng: &mut RanPark) -> f64 {
    match sizes {
        Sizes::One(r) => *r,
        Sizes::Range(lo, hi) => lo + rng.uniform() * (hi - lo),
        Sizes::Poly(r, f) => {
            let value = rng.uniform();
            let mut i = 0;
            let mut sum = 0.0;
            // LAMMPS walks without a bound (fractions summing to 1 within
            // 1e-10 could in principle let it run past the end); stop at
            // the last class instead.
            while sum < value && i < r.len() {
                sum += f[i];
                i += 1;
            }
            r[i.max(1) - 1]
        }
    }
}

// ---------------------------------------------------------------------------
// Periodic box helper (LAMMPS FixPour::outside)
// ---------------------------------------------------------------------------

/// True if `value` lies outside [lo, hi] along `dim`, where in a
/// periodic dimension the interval may wrap around the box.
fn outside(dom: &Domain, dim: usize, value: f64, lo: f64, hi: f64) -> bool {
    let outside_range = value < lo || value > hi;
    if !outside_range || !dom.periodic(dim) {
        return outside_range;
    }
    let (boxlo, boxhi) = (dom.boxlo[dim], dom.boxhi[dim]);
    let prd = boxhi - boxlo;
    if (lo < boxlo && hi > boxhi) || (hi - lo) > prd {
        false
    } else if lo < boxlo {
        value > hi && value < lo + prd
    } else if hi > boxhi {
        value < lo && value > hi - prd
    } else {
        true
    }
}

// ---------------------------------------------------------------------------
// Overlap search.  LAMMPS tests a candidate against every listed bead and
// rejects it at the first pair with d^2 <= (r1 + r2)^2 (d by minimum image).
// The answer ("any overlap?") does not depend on the order of the list, so a
// cell grid that only skips pairs farther apart than any possible contact
// distance gives the same answer with the same floating-point test.
// ---------------------------------------------------------------------------

struct NearList {
    x: Vec<[f64; 3]>,
    r: Vec<f64>,
    /// Beads tested against every candidate (radius above the grid bound,
    /// or far outside the box in a periodic dimension).
    always: Vec<usize>,
    grid: Option<Grid>,
    rmax_new: f64,
    box_lo: [f64; 3],
    box_hi: [f64; 3],
    prd: [f64; 3],
    periodic: [bool; 3],
}

struct Grid {
    origin: [f64; 3],
    inv: f64,
    reach: f64,
    n: [i64; 3],
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn cell_of(&self, p: [f64; 3]) -> Option<usize> {
        let mut idx = [0i64; 3];
        for k in 0..3 {
            let c = ((p[k] - self.origin[k]) * self.inv).floor();
            if !(c >= 0.0 && (c as i64) < self.n[k]) {
                return None;
            }
            idx[k] = c as i64;
        }
        Some(((idx[2] * self.n[1] + idx[1]) * self.n[0] + idx[0]) as usize)
    }
}

impl NearList {
    fn new(rmax_new: f64, dom: &Domain) -> Self {
        let prd = dom.prd();
        NearList {
            x: Vec::new(),
            r: Vec::new(),
            always: Vec::new(),
            grid: None,
            rmax_new,
            box_lo: dom.boxlo,
            box_hi: dom.boxhi,
            prd: [prd.x, prd.y, prd.z],
            periodic: dom.periodic_flags(),
        }
    }

    fn len(&self) -> usize {
        self.x.len()
    }

    fn push(&mut self, x: [f64; 3], r: f64) {
        self.x.push(x);
        self.r.push(r);
    }

    /// Sets up the grid over the region's bounding box widened by the
    /// existing beads' extent.
    fn build(&mut self, lo_current: f64, hi_current: f64, pour: &Pour) {
        let (mut lo, mut hi) = if pour.dim2 {
            (
                [pour.xlo, lo_current, pour.zlo],
                [pour.xhi, hi_current, pour.zhi],
            )
        } else if pour.cyl {
            (
                [pour.xc - pour.rc, pour.yc - pour.rc, lo_current],
                [pour.xc + pour.rc, pour.yc + pour.rc, hi_current],
            )
        } else {
            (
                [pour.xlo, pour.ylo, lo_current],
                [pour.xhi, pour.yhi, hi_current],
            )
        };
        for p in &self.x {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        // Contact distance bound for beads kept in the grid; a small
        // relative margin absorbs rounding in the exact test.
        let bound = 2.0 * self.rmax_new;
        let mut reach = bound * (1.0 + 1e-9) + 1e-12 * (1.0 + bound);
        let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        if reach.is_nan() || reach <= 0.0 || !ext.iter().all(|e| e.is_finite()) {
            self.grid = None;
            self.always = (0..self.x.len()).collect();
            return;
        }
        // cap the number of cells
        loop {
            let cells: f64 = ext.iter().map(|e| (e / reach).floor() + 1.0).product();
            if cells <= 4.0e6 {
                break;
            }
            reach *= 1.5;
        }
        let n = [
            (ext[0] / reach) as i64 + 1,
            (ext[1] / reach) as i64 + 1,
            (ext[2] / reach) as i64 + 1,
        ];
        let mut g = Grid {
            origin: lo,
            inv: 1.0 / reach,
            reach,
            n,
            cells: vec![Vec::new(); (n[0] * n[1] * n[2]) as usize],
        };
        let mut always = Vec::new();
        for i in 0..self.x.len() {
            if !self.grid_ok(i, bound) {
                always.push(i);
                continue;
            }
            match g.cell_of(self.x[i]) {
                Some(c) => g.cells[c].push(i as u32),
                None => always.push(i),
            }
        }
        self.always = always;
        self.grid = Some(g);
    }

    fn grid_ok(&self, i: usize, bound: f64) -> bool {
        if self.rmax_new + self.r[i] > bound {
            return false;
        }
        // Periodic images are searched one period away; beads beyond a
        // quarter period outside the box go to the brute-force list.
        for k in 0..3 {
            if self.periodic[k] {
                let q = 0.25 * self.prd[k];
                if self.x[i][k] < self.box_lo[k] - q || self.x[i][k] > self.box_hi[k] + q {
                    return false;
                }
            }
        }
        true
    }

    /// Adds an accepted bead.
    fn add(&mut self, x: [f64; 3], r: f64) {
        let i = self.x.len();
        self.push(x, r);
        let bound = 2.0 * self.rmax_new;
        let ok = self.grid_ok(i, bound);
        match (&mut self.grid, ok) {
            (Some(g), true) => match g.cell_of(x) {
                Some(c) => g.cells[c].push(i as u32),
                None => self.always.push(i),
            },
            _ => self.always.push(i),
        }
    }

    /// The LAMMPS overlap predicate for one pair.
    #[inline]
    fn hit(&self, j: usize, c: [f64; 3], rad: f64) -> bool {
        let mut d = [
            c[0] - self.x[j][0],
            c[1] - self.x[j][1],
            c[2] - self.x[j][2],
        ];
        minimum_image(self.periodic, self.prd, &mut d);
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let radsum = rad + self.r[j];
        rsq <= radsum * radsum
    }

    fn overlaps(&self, c: [f64; 3], rad: f64) -> bool {
        for &j in &self.always {
            if self.hit(j, c, rad) {
                return true;
            }
        }
        let Some(g) = &self.grid else { return false };
        // images of the candidate to search: itself, and one period away in
        // each periodic dimension
        let shifts = |k: usize| -> &'static [f64] {
            if self.periodic[k] {
                &[0.0, -1.0, 1.0]
            } else {
                &[0.0]
            }
        };
        for &sx in shifts(0) {
            for &sy in shifts(1) {
                for &sz in shifts(2) {
                    let q = [
                        c[0] + sx * self.prd[0],
                        c[1] + sy * self.prd[1],
                        c[2] + sz * self.prd[2],
                    ];
                    let mut lo = [0i64; 3];
                    let mut hi = [0i64; 3];
                    let mut empty = false;
                    for k in 0..3 {
                        let a = ((q[k] - g.reach - g.origin[k]) * g.inv).floor();
                        let b = ((q[k] + g.reach - g.origin[k]) * g.inv).floor();
                        let a = if a < 0.0 { 0 } else { a as i64 };
                        let b = if b >= g.n[k] as f64 {
                            g.n[k] - 1
                        } else {
                            b as i64
                        };
                        if a > b {
                            empty = true;
                            break;
                        }
                        lo[k] = a;
                        hi[k] = b;
                    }
                    if empty {
                        continue;
                    }
                    for iz in lo[2]..=hi[2] {
                        for iy in lo[1]..=hi[1] {
                            let row = (iz * g.n[1] + iy) * g.n[0];
                            for ix in lo[0]..=hi[0] {
                                for &j in &g.cells[(row + ix) as usize] {
                                    if self.hit(j as usize, c, rad) {
                                        return true;
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        false
    }

    /// Plain LAMMPS loop over every bead (reference for tests).
    #[cfg(test)]
    fn overlaps_brute(&self, c: [f64; 3], rad: f64) -> bool {
        (0..self.x.len()).any(|j| self.hit(j, c, rad))
    }
}

#[cfg(test)]
mod tests;
