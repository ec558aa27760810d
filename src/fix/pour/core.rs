//! Bead insertion of LAMMPS `fix pour` (GRANULAR package), reproduced so that
//! the same seed and parameters give the same beads as LAMMPS 22 Jul 2025
//! (same positions, radii, masses, velocities, same count per event), bit for
//! bit.  Engine independent: the caller supplies the existing atoms and the
//! box and receives the new beads.
//!
//! Scope: atom style sphere, 3-d, single atoms (no `mol`/`molfrac`/`rigid`/
//! `shake`, which are rejected as unsupported), one MPI rank (the LAMMPS
//! algorithm is rank-independent, so this equals any rank count).
//!
//! Drop-in: this file expects `random_park.rs` as a sibling module (it
//! imports `crate::random::park`).  Only `std` is used.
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
const SMALL: f64 = 1.0e-10;
/// Draws LAMMPS throws away right after seeding the generator.
const WARMUP_DRAWS: usize = 30;

// ---------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------

/// Insertion volume, as fix pour sees the region.
#[derive(Debug, Clone, PartialEq)]
pub enum PourRegion {
    /// `region ID block xlo xhi ylo yhi zlo zhi`.
    Block { lo: [f64; 3], hi: [f64; 3] },
    /// `region ID cylinder z cx cy radius lo hi`.
    ZCylinder {
        center: [f64; 2],
        radius: f64,
        lo: f64,
        hi: f64,
    },
}

/// What the caller knows about a region named by the `region` keyword; it
/// lets `PourParams::parse` raise LAMMPS's errors in LAMMPS's order.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionInfo {
    pub shape: RegionShape,
    /// False for regions without a bounding box (e.g. `side out`).
    pub has_bbox: bool,
    /// True for moving/rotating/variable regions.
    pub dynamic: bool,
}

/// Region geometry in box units (with LAMMPS's default `units lattice`,
/// region coordinates are scaled by the lattice spacings first).
#[derive(Debug, Clone, PartialEq)]
pub enum RegionShape {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    /// Any-axis cylinder; `c1`, `c2` are the two transverse centre
    /// coordinates (x, y for a z cylinder).
    Cylinder {
        axis: char,
        c1: f64,
        c2: f64,
        radius: f64,
        lo: f64,
        hi: f64,
    },
    /// Any other style (sphere, prism, ...), by style name.
    Other(String),
}

/// The `diam` keyword.  Values are diameters as written in the deck; the
/// fix works with radii = 0.5 * diameter (exact in binary).
#[derive(Debug, Clone, PartialEq)]
pub enum PourDiameter {
    /// `diam one D`
    One(f64),
    /// `diam range Dlo Dhi`: uniform in radius between the two bounds.
    Range(f64, f64),
    /// `diam poly N D1 P1 ... DN PN`: (diameter, fraction) pairs.
    Poly(Vec<(f64, f64)>),
}

/// The `id` keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PourIdMode {
    /// Base IDs on the largest ID present at each insertion (default).
    Max,
    /// Find the largest ID once, then count up.
    Next,
}

/// Every fix pour setting meaningful for single spheres in 3-d.  Defaults
/// (doc page fix_pour, "Default"): diam one 1.0, dens 1.0 1.0, vol 0.25 50,
/// rate 0.0, vel 0 0 0 0 0, id max.
#[derive(Debug, Clone, PartialEq)]
pub struct PourParams {
    /// N: beads to insert in total.
    pub n_insert: i32,
    /// Atom type given to the beads.
    pub atom_type: i32,
    /// Seed of the Park–Miller generator (> 0).
    pub seed: i32,
    /// Region ID (for messages) and geometry.
    pub region_id: String,
    pub region: PourRegion,
    pub diam: PourDiameter,
    /// `dens lo hi`, density drawn uniformly (one draw per bead, always).
    pub dens: (f64, f64),
    /// `vol fraction Nattempt`.
    pub vol_fraction: f64,
    pub max_attempt: i32,
    /// `rate V`: speed of the insertion volume along z.
    pub rate: f64,
    /// `vel vxlo vxhi vylo vyhi vz`.
    pub vx: (f64, f64),
    pub vy: (f64, f64),
    pub vz: f64,
    /// `id max|next`.
    pub id_mode: PourIdMode,
    /// `ignore`: skip line/tri particles in the overlap test; no effect with
    /// atom style sphere, accepted and kept for completeness.
    pub ignore: bool,
}

impl PourParams {
    /// Parameters with the LAMMPS defaults and the given required values.
    pub fn with_defaults(
        n_insert: i32,
        atom_type: i32,
        seed: i32,
        region_id: &str,
        region: PourRegion,
    ) -> Self {
        PourParams {
            n_insert,
            atom_type,
            seed,
            region_id: region_id.to_string(),
            region,
            diam: PourDiameter::One(1.0),
            dens: (1.0, 1.0),
            vol_fraction: 0.25,
            max_attempt: 50,
            rate: 0.0,
            vx: (0.0, 0.0),
            vy: (0.0, 0.0),
            vz: 0.0,
            id_mode: PourIdMode::Max,
            ignore: false,
        }
    }

    /// Parses the words after `fix ID group pour`: `N type seed keyword
    /// values ...`.  `ntypes` is the number of atom types of the box;
    /// `region` resolves a region ID (None: no such region).
    ///
    /// Checks and messages follow LAMMPS 2025 in order; the check that the
    /// region lies inside the box is done by `Pour::new`.
    pub fn parse(
        args: &[&str],
        ntypes: i32,
        region: &dyn Fn(&str) -> Option<RegionInfo>,
    ) -> Result<PourParams, String> {
        if args.len() < 3 {
            return Err("Illegal fix pour command".into());
        }
        let n_insert = int_arg(args[0])?;
        let atom_type = int_arg(args[1])?;
        let seed = int_arg(args[2])?;
        if seed <= 0 {
            return Err("Illegal fix pour command".into());
        }

        let mut diam = PourDiameter::One(1.0);
        let mut dens = (1.0, 1.0);
        let mut vol_fraction = 0.25;
        let mut max_attempt = 50;
        let mut rate = 0.0;
        let (mut vx, mut vy, mut vz) = ((0.0, 0.0), (0.0, 0.0), 0.0);
        let mut id_mode = PourIdMode::Max;
        let mut ignore = false;
        let mut reg: Option<(String, RegionInfo)> = None;
        let mut rigid = false;
        let mut shake = false;

        let need = |i: usize, n: usize, what: &str| -> Result<(), String> {
            if i + n > args.len() {
                Err(format!("Illegal {what} command: missing argument(s)"))
            } else {
                Ok(())
            }
        };

        let mut i = 3;
        while i < args.len() {
            match args[i] {
                "region" => {
                    need(i, 2, "pour region")?;
                    let id = args[i + 1];
                    let info =
                        region(id).ok_or_else(|| format!("Fix pour region {id} does not exist"))?;
                    reg = Some((id.to_string(), info));
                    i += 2;
                }
                "mol" | "molfrac" => {
                    return Err(format!(
                        "fix pour keyword '{}' (molecule insertion) is not supported by sable",
                        args[i]
                    ));
                }
                "rigid" => {
                    need(i, 2, "pour rigid")?;
                    rigid = true;
                    i += 2;
                }
                "shake" => {
                    need(i, 2, "pour shake")?;
                    shake = true;
                    i += 2;
                }
                "id" => {
                    need(i, 2, "pour id")?;
                    id_mode = match args[i + 1] {
                        "max" => PourIdMode::Max,
                        "next" => PourIdMode::Next,
                        other => {
                            return Err(format!("Illegal fix pour command id argument: {other}"));
                        }
                    };
                    i += 2;
                }
                "ignore" => {
                    ignore = true;
                    i += 1;
                }
                "diam" => {
                    need(i, 2, "pour diam")?;
                    match args[i + 1] {
                        "one" => {
                            need(i, 3, "pour diam one")?;
                            diam = PourDiameter::One(num_arg(args[i + 2])?);
                            i += 3;
                        }
                        "range" => {
                            need(i, 4, "pour diam range")?;
                            let lo = num_arg(args[i + 2])?;
                            let hi = num_arg(args[i + 3])?;
                            if 0.5 * lo > 0.5 * hi {
                                return Err(format!(
                                    "Illegal fix pour radii: {} exceeds {}",
                                    fmt_g(0.5 * lo),
                                    fmt_g(0.5 * hi)
                                ));
                            }
                            diam = PourDiameter::Range(lo, hi);
                            i += 4;
                        }
                        "poly" => {
                            need(i, 3, "pour diam poly")?;
                            let npoly = int_arg(args[i + 2])?;
                            if npoly <= 0 {
                                return Err(format!("Illegal fix pour poly number: {npoly}"));
                            }
                            need(i, 3 + 2 * npoly as usize, "pour diam poly")?;
                            let mut v = Vec::with_capacity(npoly as usize);
                            let mut j = i + 3;
                            for _ in 0..npoly {
                                let d = num_arg(args[j])?;
                                let f = num_arg(args[j + 1])?;
                                j += 2;
                                if 0.5 * d <= 0.0 {
                                    return Err(format!(
                                        "Illegal fix pour poly radius: {}",
                                        fmt_g(0.5 * d)
                                    ));
                                }
                                if f < 0.0 {
                                    return Err(format!(
                                        "Illegal fix pour poly fraction: {}",
                                        fmt_g(f)
                                    ));
                                }
                                v.push((d, f));
                            }
                            let sum: f64 = v.iter().fold(0.0, |s, p| s + p.1);
                            if (sum - 1.0).abs() > SMALL {
                                return Err(
                                    "Fix pour polydisperse fractions do not sum to 1.0".into()
                                );
                            }
                            diam = PourDiameter::Poly(v);
                            i = j;
                        }
                        _ => return Err("Illegal fix pour command".into()),
                    }
                }
                "dens" => {
                    need(i, 3, "pour dens")?;
                    let lo = num_arg(args[i + 1])?;
                    let hi = num_arg(args[i + 2])?;
                    if lo > hi {
                        return Err(format!(
                            "Illegal fix pour densities: {} exceeds {}",
                            fmt_g(lo),
                            fmt_g(hi)
                        ));
                    }
                    dens = (lo, hi);
                    i += 3;
                }
                "vol" => {
                    need(i, 3, "pour vol")?;
                    vol_fraction = num_arg(args[i + 1])?;
                    max_attempt = int_arg(args[i + 2])?;
                    i += 3;
                }
                "rate" => {
                    need(i, 2, "pour rate")?;
                    rate = num_arg(args[i + 1])?;
                    i += 2;
                }
                "vel" => {
                    need(i, 6, "pour vel")?;
                    let a = num_arg(args[i + 1])?;
                    let b = num_arg(args[i + 2])?;
                    let c = num_arg(args[i + 3])?;
                    let d = num_arg(args[i + 4])?;
                    if a > b {
                        return Err(format!(
                            "Illegal fix pour x velocities: {} exceeds {}",
                            fmt_g(a),
                            fmt_g(b)
                        ));
                    }
                    if c > d {
                        return Err(format!(
                            "Illegal fix pour y velocities: {} exceeds {}",
                            fmt_g(c),
                            fmt_g(d)
                        ));
                    }
                    vx = (a, b);
                    vy = (c, d);
                    vz = num_arg(args[i + 5])?;
                    i += 6;
                }
                other => return Err(format!("Illegal fix pour command argument: {other}")),
            }
        }

        if atom_type <= 0 || atom_type > ntypes {
            return Err("Invalid atom type in fix pour command".into());
        }
        let (region_id, info) =
            reg.ok_or_else(|| "Must specify a region in fix pour".to_string())?;
        if !info.has_bbox {
            return Err(format!(
                "Fix pour region {region_id} does not support a bounding box"
            ));
        }
        if info.dynamic {
            return Err(format!("Fix pour region {region_id} cannot be dynamic"));
        }
        let region = match info.shape {
            RegionShape::Block { lo, hi } => PourRegion::Block { lo, hi },
            RegionShape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                if axis != 'z' {
                    return Err("Must use a z-axis cylinder region with fix pour".into());
                }
                PourRegion::ZCylinder {
                    center: [c1, c2],
                    radius,
                    lo,
                    hi,
                }
            }
            RegionShape::Other(_) => {
                return Err("Must use a block or cylinder region with fix pour".into());
            }
        };
        if rigid {
            return Err("Cannot use fix pour rigid and not molecule".into());
        }
        if shake {
            return Err("Cannot use fix pour shake and not molecule".into());
        }

        Ok(PourParams {
            n_insert,
            atom_type,
            seed,
            region_id,
            region,
            diam,
            dens,
            vol_fraction,
            max_attempt,
            rate,
            vx,
            vy,
            vz,
            id_mode,
            ignore,
        })
    }

    /// Largest radius the fix can insert (LAMMPS `radius_max`): D/2 for
    /// `one`, Dhi/2 for `range`, the largest D/2 for `poly`.
    pub fn max_radius(&self) -> f64 {
        match &self.diam {
            PourDiameter::One(d) => 0.5 * d,
            PourDiameter::Range(_, hi) => 0.5 * hi,
            PourDiameter::Poly(v) => v.iter().fold(0.0, |m: f64, p| m.max(0.5 * p.0)),
        }
    }
}

/// Rewrites a LAMMPS 2013 fix pour command into its 2025 form.
///
/// 2013's `diam LO HI` (two numbers, no style word) drew every radius
/// uniformly between LO/2 and HI/2, one draw per bead; its 2025 counterpart
/// is `diam range LO HI`, which also draws once per bead (2025 draw order).
/// Use it even when LO == HI: `diam one D` would skip that draw and shift
/// the whole random stream.  `dens LO HI` has the same meaning in both
/// versions and is kept.  Other words are copied; words are re-joined with
/// single spaces.  Accepts the whole `fix ID group pour ...` line or only
/// the words after `pour`.
///
/// Note: this only translates the syntax.  The 2013 code drew its numbers
/// in another order (radius with the height, then all positions, then
/// density, vx, vy), had no 30-draw warm-up, no minimum image in the
/// overlap test and a y-extent floor of 1 instead of one diameter; the
/// same seed therefore gives other beads in 2025.
pub fn modernize_legacy_pour(line: &str) -> Result<String, String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let start = if words.first() == Some(&"fix") {
        if words.len() < 4 || words[3] != "pour" {
            return Err("not a fix pour command".into());
        }
        4
    } else {
        0
    };
    if words.len() < start + 3 {
        return Err("Illegal fix pour command".into());
    }
    let mut out: Vec<String> = words[..start + 3].iter().map(|s| s.to_string()).collect();
    let mut i = start + 3;
    let take = |out: &mut Vec<String>, i: &mut usize, n: usize, kw: &str| -> Result<(), String> {
        if *i + n > words.len() {
            return Err(format!(
                "Illegal fix pour command: missing argument(s) for {kw}"
            ));
        }
        out.extend(words[*i..*i + n].iter().map(|s| s.to_string()));
        *i += n;
        Ok(())
    };
    while i < words.len() {
        match words[i] {
            "diam" => {
                let next = words.get(i + 1).copied().unwrap_or("");
                match next {
                    "one" => take(&mut out, &mut i, 3, "diam one")?,
                    "range" => take(&mut out, &mut i, 4, "diam range")?,
                    "poly" => {
                        let n: usize = words
                            .get(i + 2)
                            .and_then(|s| s.parse().ok())
                            .ok_or("Illegal fix pour diam poly count")?;
                        take(&mut out, &mut i, 3 + 2 * n, "diam poly")?
                    }
                    _ => {
                        if i + 3 > words.len() {
                            return Err("Illegal fix pour command: diam needs two values".into());
                        }
                        let lo = num_arg(words[i + 1])?;
                        let hi = num_arg(words[i + 2])?;
                        if lo > hi {
                            return Err(format!(
                                "legacy diam: {} exceeds {}",
                                words[i + 1],
                                words[i + 2]
                            ));
                        }
                        out.push("diam".into());
                        out.push("range".into());
                        out.push(words[i + 1].to_string());
                        out.push(words[i + 2].to_string());
                        i += 3;
                    }
                }
            }
            kw @ ("region" | "rate" | "id" | "mol" | "rigid" | "shake") => {
                take(&mut out, &mut i, 2, kw)?
            }
            kw @ ("dens" | "vol") => take(&mut out, &mut i, 3, kw)?,
            "vel" => take(&mut out, &mut i, 6, "vel")?,
            "ignore" => take(&mut out, &mut i, 1, "ignore")?,
            other => return Err(format!("Illegal fix pour command argument: {other}")),
        }
    }
    Ok(out.join(" "))
}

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

    fn check_direction(&self) -> Result<(), String> {
        let [x, y, z] = self.direction;
        if x.abs() > EPSILON || y.abs() > EPSILON || (z + 1.0).abs() > EPSILON {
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
        let v_relative = params.vz - params.rate;
        let delta = zhi - zlo;
        let t = (-v_relative - (v_relative * v_relative - 2.0 * grav * delta).sqrt()) / grav;
        let nfreq = (t / dt + 0.5) as i32;

        // beads per event from the volume fraction
        let volume = if !cyl {
            let mut dy = yhi - ylo;
            if dy < 2.0 * radius_max {
                dy = 2.0 * radius_max;
            }
            (xhi - xlo) * dy * (zhi - zlo)
        } else {
            MY_PI * rc * rc * (zhi - zlo)
        };
        let volume_one = match &sizes {
            Sizes::One(_) | Sizes::Range(..) => MY_4PI3 * radius_max * radius_max * radius_max,
            Sizes::Poly(r, f) => {
                let mut s = 0.0;
                for k in 0..r.len() {
                    s += (MY_4PI3 * r[k] * r[k] * r[k]) * f[k];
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
        gravity.check_direction()?;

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
        g.check_direction()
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

        // current z extent of the (possibly moving) region
        let shift = (step - self.nfirst) as f64 * self.dt * self.params.rate;
        let lo_current = self.zlo + shift;
        let hi_current = self.zhi + shift;

        let (box_lo, box_hi) = (dom.boxlo, dom.boxhi);

        // existing atoms that could touch a new bead
        let mut near = NearList::new(self.radius_max, dom);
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

            // velocity: random xy, z as if fallen from the region top
            let vx = p.vx.0 + self.rng.uniform() * (p.vx.1 - p.vx.0);
            let vy = p.vy.0 + self.rng.uniform() * (p.vy.1 - p.vy.0);
            let vz = -(p.vz * p.vz + 2.0 * self.grav * (coord[2] - hi_current)).sqrt();
            // density: one draw even if lo == hi
            let dens = p.dens.0 + self.rng.uniform() * (p.dens.1 - p.dens.0);

            // LAMMPS creates the atom only if inside the box, or above it
            let inside_xy = coord[0] >= box_lo[0]
                && coord[0] < box_hi[0]
                && coord[1] >= box_lo[1]
                && coord[1] < box_hi[1];
            let created = inside_xy
                && ((coord[2] >= box_lo[2] && coord[2] < box_hi[2]) || coord[2] >= box_hi[2]);
            if created {
                beads.push(PouredBead {
                    x: coord,
                    v: [vx, vy, vz],
                    omega: [0.0; 3],
                    radius: radtmp,
                    rmass: 4.0 * MY_PI / 3.0 * radtmp * radtmp * radtmp * dens,
                    atom_type: p.atom_type,
                    seq,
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
        if self.ninserted < self.params.n_insert {
            self.next_step += self.nfreq as i64;
        } else {
            self.next_step = 0;
        }

        Insertion {
            step,
            performed: true,
            requested: nnew,
            accepted: nsuccess,
            beads,
            not_created,
            n_near,
            attempts: attempt as i64,
            warning,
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
        let delta = r + self.radius_max;
        if !self.cyl {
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
        if !self.cyl {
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
        let (mut lo, mut hi) = if pour.cyl {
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

// ---------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------

/// LAMMPS `utils::numeric`: a decimal floating-point literal, else an error.
fn num_arg(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if is_double(s) => Ok(v),
        _ => Err(format!(
            "Expected floating point parameter instead of '{s}' in input script or data file"
        )),
    }
}

/// LAMMPS `utils::inumeric`: an optionally signed integer literal.
fn int_arg(s: &str) -> Result<i32, String> {
    let body = s.strip_prefix(['+', '-']).unwrap_or(s);
    match s.parse::<i32>() {
        Ok(v) if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) => Ok(v),
        _ => Err(format!(
            "Expected integer parameter instead of '{s}' in input script or data file"
        )),
    }
}

fn is_double(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let d0 = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - d0;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let f0 = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - f0;
    }
    if digits == 0 {
        return false;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let e0 = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == e0 {
            return false;
        }
    }
    i == b.len()
}

/// Shortest round-trip form, close to what LAMMPS's `{}` formatting prints.
fn fmt_g(v: f64) -> String {
    format!("{v}")
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

#[cfg(test)]
#[allow(clippy::excessive_precision, clippy::neg_multiply)]
mod tests {
    use super::*;
    use crate::domain::Bound;

    fn slab() -> PourRegion {
        PourRegion::Block {
            lo: [-9.0, -9.0, 150.0],
            hi: [9.0, 9.0, 199.0],
        }
    }
    const BLO: [f64; 3] = [-10.0, -10.0, -0.5];
    const BHI: [f64; 3] = [10.0, 10.0, 200.0];
    const PER: [bool; 3] = [true, true, false];

    /// A box periodic where `per` says, fixed elsewhere.
    fn boxed(lo: [f64; 3], hi: [f64; 3], per: [bool; 3]) -> Domain {
        let b = per.map(|p| {
            if p {
                [Bound::Periodic; 2]
            } else {
                [Bound::Fixed; 2]
            }
        });
        Domain::new(lo, hi, b)
    }

    fn report_box() -> Domain {
        boxed(BLO, BHI, PER)
    }

    fn report_params() -> PourParams {
        let mut p = PourParams::with_defaults(10000, 1, 300719, "slab", slab());
        p.diam = PourDiameter::One(1.0);
        p.vol_fraction = 0.3;
        p.max_attempt = 100;
        p.dens = (1.0, 1.0);
        p
    }

    fn regions(id: &str) -> Option<RegionInfo> {
        let shape = match id {
            "slab" => RegionShape::Block {
                lo: [-9.0, -9.0, 150.0],
                hi: [9.0, 9.0, 199.0],
            },
            "cyl" => RegionShape::Cylinder {
                axis: 'z',
                c1: 0.0,
                c2: 0.0,
                radius: 5.0,
                lo: 150.0,
                hi: 199.0,
            },
            "xcyl" => RegionShape::Cylinder {
                axis: 'x',
                c1: 0.0,
                c2: 170.0,
                radius: 5.0,
                lo: -5.0,
                hi: 5.0,
            },
            "sph" => RegionShape::Other("sphere".into()),
            "out" => {
                return Some(RegionInfo {
                    shape: RegionShape::Block {
                        lo: [-9.0; 3],
                        hi: [9.0; 3],
                    },
                    has_bbox: false,
                    dynamic: false,
                });
            }
            _ => return None,
        };
        Some(RegionInfo {
            shape,
            has_bbox: true,
            dynamic: false,
        })
    }

    fn parse(s: &str) -> Result<PourParams, String> {
        let w: Vec<&str> = s.split_whitespace().collect();
        PourParams::parse(&w, 1, &regions)
    }

    #[test]
    fn constants_match_lammps_literals() {
        assert_eq!(MY_PI, "3.14159265358979323846".parse::<f64>().unwrap());
        assert_eq!(MY_4PI3, "4.18879020478639098461".parse::<f64>().unwrap());
        // the mass formula (4*pi)/3 * r^3 * rho of a unit bead
        assert_eq!(
            (4.0 * MY_PI / 3.0 * 0.5 * 0.5 * 0.5 * 1.0f64).to_bits(),
            0.52359877559829882f64.to_bits()
        );
    }

    #[test]
    fn report_schedule() {
        let pour = Pour::new(report_params(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(pour.nper(), 9096);
        assert_eq!(pour.nfreq(), 9899);
        assert_eq!(pour.next_insertion_step(), Some(1));
        assert_eq!(
            pour.info_line(),
            "Particle insertion: 9096 every 9899 steps, 10000 by step 9900"
        );
        assert_eq!(pour.max_radius(), 0.5);
        assert_eq!(pour.radius_for_type(1), 0.5);
        assert_eq!(pour.radius_for_type(2), 0.0);
    }

    #[test]
    fn schedule_variants_seen_in_lammps() {
        // values printed by LAMMPS 22 Jul 2025 for the same settings
        let p = parse("100 1 5 region slab").unwrap();
        let pour = Pour::new(p.clone(), 0, 0.002, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(
            pour.info_line(),
            "Particle insertion: 7580 every 4950 steps, 100 by step 1"
        );
        let p2 = parse("5000 1 5 region slab vol 0.01 10").unwrap();
        let pour = Pour::new(p2, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(
            pour.info_line(),
            "Particle insertion: 303 every 9899 steps, 5000 by step 158385"
        );
        // thin slab: y extent raised to one max diameter
        let mut p3 = p.clone();
        p3.region = PourRegion::Block {
            lo: [-9.0, -0.25, 150.0],
            hi: [9.0, 0.25, 199.0],
        };
        p3.diam = PourDiameter::One(2.0);
        let pour = Pour::new(p3, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(pour.nper(), 105);
    }

    #[test]
    fn gravity_checks() {
        let p = report_params();
        let e = Pour::new(p.clone(), 0, 0.001, [0.0, 0.0, 1.0], &report_box()).unwrap_err();
        assert_eq!(e, "Gravity must point in -z to use with fix pour in 3d");
        let e = Pour::new(
            p.clone(),
            0,
            0.001,
            PourGravity::from_fix_vector(-1.0, [0.0, 0.0, 1.0]),
            &report_box(),
        );
        assert!(e.is_err());
        assert!(Pour::new(
            p.clone(),
            0,
            0.001,
            PourGravity::from_fix_vector(1.0, [0.001, 0.0, -1.0]),
            &report_box()
        )
        .is_ok());
        let e = Pour::new(
            p.clone(),
            0,
            0.001,
            PourGravity::from_fix_vector(1.0, [0.0015, 0.0, -1.0]),
            &report_box(),
        );
        assert_eq!(
            e.unwrap_err(),
            "Gravity must point in -z to use with fix pour in 3d"
        );
        let pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -9.81], &report_box()).unwrap();
        assert!(pour.recheck([0.0, 0.0, -9.81]).is_ok());
        assert_eq!(
            pour.recheck([0.0, 0.0, -9.8]).unwrap_err(),
            "Gravity changed since fix pour was created"
        );
    }

    #[test]
    fn region_and_count_errors() {
        let mut p = report_params();
        p.region = PourRegion::Block {
            lo: [-11.0, -9.0, 150.0],
            hi: [9.0, 9.0, 199.0],
        };
        assert_eq!(
            Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap_err(),
            "Insertion region extends outside simulation box"
        );
        let mut p = report_params();
        p.vol_fraction = 1e-5;
        assert_eq!(
            Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap_err(),
            "Fix pour insertion count per timestep is 0"
        );
    }

    #[test]
    fn parse_keywords_and_errors() {
        let p = parse("10000 1 300719 region slab diam one 1 vol 0.3 100 dens 1 1").unwrap();
        assert_eq!(p, report_params());
        let p = parse("10 1 5 region cyl diam poly 2 0.7 0.4 1.5 0.6 vel -1 1 -2 2 -0.5 rate 0.1 id next ignore").unwrap();
        assert_eq!(p.diam, PourDiameter::Poly(vec![(0.7, 0.4), (1.5, 0.6)]));
        assert_eq!(
            p.region,
            PourRegion::ZCylinder {
                center: [0.0, 0.0],
                radius: 5.0,
                lo: 150.0,
                hi: 199.0
            }
        );
        assert_eq!(
            (p.vx, p.vy, p.vz, p.rate, p.id_mode, p.ignore),
            ((-1.0, 1.0), (-2.0, 2.0), -0.5, 0.1, PourIdMode::Next, true)
        );
        assert_eq!(p.max_radius(), 0.75);

        let cases = [
            ("5 1 0 region slab", "Illegal fix pour command"),
            ("5 1", "Illegal fix pour command"),
            ("5 2 5 region slab", "Invalid atom type in fix pour command"),
            ("5 1 5", "Must specify a region in fix pour"),
            ("5 1 5 region nope", "Fix pour region nope does not exist"),
            (
                "5 1 5 region sph",
                "Must use a block or cylinder region with fix pour",
            ),
            (
                "5 1 5 region xcyl",
                "Must use a z-axis cylinder region with fix pour",
            ),
            (
                "5 1 5 region out",
                "Fix pour region out does not support a bounding box",
            ),
            (
                "5 1 5 region slab overlap 0.1",
                "Illegal fix pour command argument: overlap",
            ),
            ("5 1 5 reg slab", "Illegal fix pour command argument: reg"),
            ("5 1 5 region slab diam 1 1", "Illegal fix pour command"),
            (
                "5 1 5 region slab diam range 2 1",
                "Illegal fix pour radii: 1 exceeds 0.5",
            ),
            (
                "5 1 5 region slab diam poly 2 1 0.5 2 0.4",
                "Fix pour polydisperse fractions do not sum to 1.0",
            ),
            (
                "5 1 5 region slab dens 2 1",
                "Illegal fix pour densities: 2 exceeds 1",
            ),
            (
                "5 1 5 region slab vel 1 0 0 0 0",
                "Illegal fix pour x velocities: 1 exceeds 0",
            ),
            (
                "5 1 5 region slab id foo",
                "Illegal fix pour command id argument: foo",
            ),
            (
                "5 1 5 region slab vol 0.3",
                "Illegal pour vol command: missing argument(s)",
            ),
            (
                "5 1 5 region slab rigid foo",
                "Cannot use fix pour rigid and not molecule",
            ),
        ];
        for (s, msg) in cases {
            assert_eq!(parse(s).unwrap_err(), msg, "for '{s}'");
        }
        assert!(parse("5 1 5 region slab mol foo")
            .unwrap_err()
            .contains("not supported"));
    }

    #[test]
    fn legacy_translation() {
        assert_eq!(
            modernize_legacy_pour(
                "fix ins all pour 10000 1 300719 vol 0.3 100 diam 1 1 dens 1 1 region slab"
            )
            .unwrap(),
            "fix ins all pour 10000 1 300719 vol 0.3 100 diam range 1 1 dens 1 1 region slab"
        );
        assert_eq!(
            modernize_legacy_pour("10 1 5 diam 0.8 1.2").unwrap(),
            "10 1 5 diam range 0.8 1.2"
        );
        // already modern: unchanged
        let m = "10 1 5 region r diam poly 2 0.7 0.4 1.5 0.6 dens 1 2";
        assert_eq!(modernize_legacy_pour(m).unwrap(), m);
        assert_eq!(
            modernize_legacy_pour("10 1 5 region diam diam one 1").unwrap(),
            "10 1 5 region diam diam one 1"
        );
        assert!(modernize_legacy_pour("10 1 5 diam 1").is_err());
        assert!(modernize_legacy_pour("10 1 5 diam 2 1").is_err());
        // the translated line parses in 2025 syntax
        let t = modernize_legacy_pour("10000 1 300719 region slab diam 1 1 vol 0.3 100 dens 1 1")
            .unwrap();
        let p = parse(&t).unwrap();
        assert_eq!(p.diam, PourDiameter::Range(1.0, 1.0));
    }

    #[test]
    fn first_event_draw_order_by_hand() {
        // replay the documented draw order with a bare generator
        let mut p = report_params();
        p.n_insert = 3;
        let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        let ins = pour.insert(1, &[], &[], &report_box());
        let mut r = RanPark::new(300719).unwrap();
        for _ in 0..30 {
            r.uniform();
        }
        for b in &ins.beads {
            let u = r.uniform();
            let h = 199.0 - u * u * (199.0 - 150.0);
            let x = -9.0 + r.uniform() * 18.0;
            let y = -9.0 + r.uniform() * 18.0;
            let vx = 0.0 + r.uniform() * 0.0;
            let vy = 0.0 + r.uniform() * 0.0;
            let vz = -(0.0 + 2.0 * -1.0 * (h - 199.0f64)).sqrt();
            let d = 1.0 + r.uniform() * 0.0;
            assert_eq!(b.x, [x, y, h]);
            assert_eq!(b.v, [vx, vy, vz]);
            assert_eq!(b.rmass, 4.0 * MY_PI / 3.0 * 0.125 * d);
        }
        assert_eq!(ins.accepted, 3);
        assert_eq!(pour.next_insertion_step(), None);
        // not an insertion step any more
        assert!(!pour.insert(2, &[], &[], &report_box()).performed);
    }

    #[test]
    fn first_beads_match_lammps_dumps() {
        // first bead of two LAMMPS 22 Jul 2025 runs (dump at step 1)
        let mut pour =
            Pour::new(report_params(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        let ins = pour.insert(1, &[], &[], &report_box());
        assert_eq!(ins.accepted, 2073);
        assert_eq!(
            ins.beads[1].x,
            [-8.9113531428907784, 4.8877274346946393, 189.62124062487041]
        );
        assert_eq!(
            (ins.beads[1].radius, ins.beads[1].rmass),
            (0.5, 0.52359877559829882)
        );
        // `diam poly 3 0.6 0.3 1.0 0.5 1.4 0.2 dens 0.5 1.5 vol 0.25 80`, seed 777
        let p = parse(
            "4000 1 777 region slab diam poly 3 0.6 0.3 1.0 0.5 1.4 0.2 dens 0.5 1.5 vol 0.25 80",
        )
        .unwrap();
        let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(
            pour.info_line(),
            "Particle insertion: 6806 every 9899 steps, 4000 by step 1"
        );
        let ins = pour.insert(1, &[], &[], &report_box());
        assert_eq!(ins.accepted, 1634);
        let b = &ins.beads[0];
        assert_eq!(
            b.x,
            [7.6675693870836739, 6.8386887152859419, 194.00478826135929]
        );
        assert_eq!(
            (b.radius, b.rmass),
            (0.29999999999999999, 0.11990209103446726)
        );
        // dumped vz = v0 + (dt/2/m) * (m * -1)
        let dtfm = 0.0005 / b.rmass;
        assert_eq!(b.v[2] + dtfm * (0.0 + b.rmass * -1.0), -3.1612631162871745);
    }

    #[test]
    fn schedule_and_setup_run() {
        let mut p = report_params();
        p.vol_fraction = 0.01;
        p.max_attempt = 10;
        p.n_insert = 5000;
        let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        assert_eq!(pour.nper(), 303);
        pour.setup_run(0);
        let a = pour.insert(1, &[], &[], &report_box());
        assert!(a.performed && a.accepted == 303);
        assert_eq!(pour.next_insertion_step(), Some(1 + 9899));
        // a new run at step 3 inserts at step 4
        pour.setup_run(3);
        assert_eq!(pour.next_insertion_step(), Some(4));
    }

    #[test]
    fn state_round_trip_resumes_identically() {
        let mut p = report_params();
        p.n_insert = 40;
        p.vol_fraction = 0.001;
        let mut a = Pour::new(p.clone(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        let first = a.insert(1, &[], &[], &report_box());
        let st = a.state();
        let txt = st.to_text();
        let mut b = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
        b.restore_state(&PourState::from_text(&txt).unwrap())
            .unwrap();
        let step = a.next_insertion_step().unwrap();
        let xs: Vec<[f64; 3]> = first.beads.iter().map(|b| b.x).collect();
        let rs: Vec<f64> = first.beads.iter().map(|b| b.radius).collect();
        let ia = a.insert(step, &xs, &rs, &report_box());
        let ib = b.insert(step, &xs, &rs, &report_box());
        assert_eq!(ia, ib);
        assert_eq!(a.state(), b.state());
    }

    #[test]
    fn outside_wraps_in_periodic_dims() {
        let d = boxed([-10.0; 3], [10.0; 3], [true, false, true]);
        // plain interval
        assert!(!outside(&d, 0, 0.0, -1.0, 1.0));
        assert!(outside(&d, 0, 5.0, -1.0, 1.0));
        // interval sticking out below: [-10.5, 0] wraps to include (9.5, 10]
        assert!(!outside(&d, 0, 9.7, -10.5, 0.0));
        assert!(outside(&d, 0, 9.3, -10.5, 0.0));
        // non-periodic: no wrap
        assert!(outside(&d, 1, 9.7, -10.5, 0.0));
        // above
        assert!(!outside(&d, 2, -9.7, 0.0, 10.5));
        // covering everything
        assert!(!outside(&d, 0, 3.0, -11.0, 11.0));
        let mut v = [19.0, 19.0, -11.0];
        minimum_image(d.periodic_flags(), [20.0; 3], &mut v);
        assert_eq!(v, [-1.0, 19.0, 9.0]);
    }

    #[test]
    fn grid_agrees_with_plain_loop() {
        // random clouds, periodic and not, mixed radii
        let mut r = RanPark::new(2024).unwrap();
        for case in 0..6 {
            let per = [case % 2 == 0, case % 3 == 0, false];
            let dom = boxed([-5.0, -5.0, 0.0], [5.0, 5.0, 20.0], per);
            let mut p = report_params();
            p.region = PourRegion::Block {
                lo: [-5.0, -5.0, 5.0],
                hi: [5.0, 5.0, 15.0],
            };
            p.diam = PourDiameter::Range(0.4, 1.2);
            let pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &dom).unwrap();
            let mut near = NearList::new(pour.max_radius(), &dom);
            for _ in 0..300 {
                let x = [
                    -5.3 + 10.6 * r.uniform(),
                    -5.3 + 10.6 * r.uniform(),
                    4.0 + 12.0 * r.uniform(),
                ];
                let rad = if r.uniform() < 0.05 {
                    2.0
                } else {
                    0.2 + 0.4 * r.uniform()
                };
                near.push(x, rad);
            }
            near.build(5.0, 15.0, &pour);
            for _ in 0..3000 {
                let c = [
                    -5.0 + 10.0 * r.uniform(),
                    -5.0 + 10.0 * r.uniform(),
                    5.0 + 10.0 * r.uniform(),
                ];
                let rad = 0.2 + 0.4 * r.uniform();
                assert_eq!(near.overlaps(c, rad), near.overlaps_brute(c, rad));
                if r.uniform() < 0.05 && !near.overlaps(c, rad) {
                    near.add(c, rad);
                }
            }
        }
    }

    #[test]
    fn numbers_parse_like_lammps() {
        assert!(
            is_double("1")
                && is_double("-1.5e3")
                && is_double(".5")
                && is_double("5.")
                && is_double("+2E-2")
        );
        assert!(
            !is_double("")
                && !is_double(".")
                && !is_double("1e")
                && !is_double("abc")
                && !is_double("1.0x")
        );
        assert_eq!(int_arg("12").unwrap(), 12);
        assert!(int_arg("1.0").is_err());
    }
}
