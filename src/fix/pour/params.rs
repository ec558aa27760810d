//! The parameters of `fix pour` (the words after `pour`, 2013 and 2025 forms), parsed as
//! LAMMPS's `FixPour` constructor parses them, with its error texts.

/// Tolerance of the `diam poly` fraction sum (LAMMPS `fix_pour.cpp` `SMALL`).
const SMALL: f64 = 1.0e-10;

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
    /// `vel vxlo vxhi vylo vyhi vz` (3d), `vel vxlo vxhi vy` (2d).
    pub vx: (f64, f64),
    pub vy: (f64, f64),
    pub vz: f64,
    /// the 2d form's `vy`: the y speed at the region top (LAMMPS `vy`, 0 in 3d)
    pub vy2: f64,
    /// `id max|next`.
    pub id_mode: PourIdMode,
    /// `ignore`: skip line/tri particles in the overlap test; no effect with
    /// atom style sphere, accepted and kept for completeness.
    pub ignore: bool,
    /// `mol ID`: insert molecules of this template (LAMMPS MOLECULE mode); the
    /// atom type is then an offset added to the template's types
    pub mol: Option<String>,
    /// `molfrac`: the cumulative fractions of the template's molecules (one
    /// molecule per template in sable: `[1.0]`)
    pub molfrac: Vec<f64>,
    /// `rigid ID`: the fix rigid/small that makes each molecule a body
    pub rigid: Option<String>,
    /// the template of `mol`, set by the fix from the deck's molecules
    pub template: Option<std::sync::Arc<crate::molecule::Molecule>>,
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
            vy2: 0.0,
            id_mode: PourIdMode::Max,
            ignore: false,
            mol: None,
            molfrac: Vec::new(),
            rigid: None,
            template: None,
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
        dimension: usize,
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
        let (mut vx, mut vy, mut vz, mut vy2) = ((0.0, 0.0), (0.0, 0.0), 0.0, 0.0);
        let mut id_mode = PourIdMode::Max;
        let mut ignore = false;
        let mut reg: Option<(String, RegionInfo)> = None;
        let mut rigid: Option<String> = None;
        let mut shake = false;
        let mut mol: Option<String> = None;
        let mut molfrac: Vec<f64> = Vec::new();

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
                "mol" => {
                    need(i, 2, "pour mol")?;
                    mol = Some(args[i + 1].to_string());
                    // one molecule per template in sable (LAMMPS: nset of the template)
                    molfrac = vec![1.0];
                    i += 2;
                }
                "molfrac" => {
                    if mol.is_none() {
                        return Err(
                            "Illegal fix pour command, must specify mol keyword before molfrac"
                                .into(),
                        );
                    }
                    need(i, 2, "pour molfrac")?;
                    let f = num_arg(args[i + 1])?;
                    if !(1.0 - EPSILON_MOLFRAC..=1.0 + EPSILON_MOLFRAC).contains(&f) {
                        return Err(format!("Illegal fix pour command molfrac: {}", fmt_g(f)));
                    }
                    molfrac = vec![1.0];
                    i += 2;
                }
                "rigid" => {
                    need(i, 2, "pour rigid")?;
                    rigid = Some(args[i + 1].to_string());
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
                "vel" if dimension == 2 => {
                    // LAMMPS 2d form: vxlo vxhi vy
                    need(i, 4, "pour vel")?;
                    let a = num_arg(args[i + 1])?;
                    let b = num_arg(args[i + 2])?;
                    vy2 = num_arg(args[i + 3])?;
                    if a > b {
                        return Err(format!(
                            "Illegal fix pour velocities: {} exceeds {}",
                            fmt_g(a),
                            fmt_g(b)
                        ));
                    }
                    vx = (a, b);
                    i += 4;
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

        if mol.is_none() && (atom_type <= 0 || atom_type > ntypes) {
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
                if dimension == 2 {
                    return Err("Must use a block region with fix pour for 2d simulations".into());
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
        if rigid.is_some() && mol.is_none() {
            return Err("Cannot use fix pour rigid and not molecule".into());
        }
        if shake && mol.is_none() {
            return Err("Cannot use fix pour shake and not molecule".into());
        }
        if shake {
            return Err("fix pour shake is not supported by sable (no bonds to constrain)".into());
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
            vy2,
            id_mode,
            ignore,
            mol,
            molfrac,
            rigid,
            template: None,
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
pub fn modernize_legacy_pour(line: &str, dimension: usize) -> Result<String, String> {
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
            // 2d: vxlo vxhi vy, as in 2025
            "vel" => take(&mut out, &mut i, if dimension == 2 { 4 } else { 6 }, "vel")?,
            "ignore" => take(&mut out, &mut i, 1, "ignore")?,
            other => return Err(format!("Illegal fix pour command argument: {other}")),
        }
    }
    Ok(out.join(" "))
}

// ---------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------

/// LAMMPS `utils::numeric`: a decimal floating-point literal, else an error.
/// The tolerance of a `molfrac` sum (LAMMPS `EPSILON` of fix pour).
const EPSILON_MOLFRAC: f64 = 0.001;

pub(super) fn num_arg(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if is_double(s) => Ok(v),
        _ => Err(format!(
            "Expected floating point parameter instead of '{s}' in input script or data file"
        )),
    }
}

/// LAMMPS `utils::inumeric`: an optionally signed integer literal.
pub(super) fn int_arg(s: &str) -> Result<i32, String> {
    let body = s.strip_prefix(['+', '-']).unwrap_or(s);
    match s.parse::<i32>() {
        Ok(v) if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) => Ok(v),
        _ => Err(format!(
            "Expected integer parameter instead of '{s}' in input script or data file"
        )),
    }
}

pub(super) fn is_double(s: &str) -> bool {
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
pub(super) fn fmt_g(v: f64) -> String {
    format!("{v}")
}
