//! The LAMMPS 2025 granular sub-model framework (doc `pair_granular.rst`; source
//! `granular_model.cpp`, `gran_sub_mod_normal.cpp`, `gran_sub_mod_damping.cpp`,
//! `gran_sub_mod_tangential.cpp`, `gran_sub_mod_rolling.cpp`, `gran_sub_mod_twisting.cpp`;
//! spec in docs/lammps-semantics/granular.md section 3), shared by `pair_style granular` and
//! `fix wall/gran granular` (and the 2025 mapping of the wall's named forms).
//!
//! A [`GranularModel`] is one set of sub-models with their coefficients: normal (`hooke`,
//! `hertz`, `hertz/material`, `dmt`, `jkr`), damping (`velocity`, `mass_velocity`,
//! `viscoelastic`, `tsuji`, `coeff_restitution`), tangential (`linear_nohistory`,
//! `linear_history`, `mindlin`, `mindlin/force`, `mindlin_rescale`, `mindlin_rescale/force`, and
//! the `*_classic` forms the named walls map to), rolling (`sds`), twisting (`marshall`, `sds`).
//! Its raw coefficients are kept as given (for mixing and restart files); [`GranularModel::init`]
//! derives what the contact uses, as LAMMPS's `coeffs_to_local` and `init` do.
//!
//! Every expression is written in LAMMPS's order of operations (left to right unless
//! bracketed): the results agree with LAMMPS to the bit where the inputs do.

use crate::physics::gran::Bodies;

/// LAMMPS's `EPSILON` of the history models (rotation of the history into the tangent plane).
pub const EPSILON: f64 = 1e-10;
const FOURTHIRDS: f64 = 4.0 / 3.0;
const TWOTHIRDS: f64 = 2.0 / 3.0;
const PI: f64 = std::f64::consts::PI;
const TWOPI: f64 = 2.0 * std::f64::consts::PI;
// LAMMPS's literals, as written there (they round to the same doubles)
#[allow(clippy::excessive_precision)]
const JKRPREFIX: f64 = 1.2277228507842888; // cbrt(3 pi^2 / 16)
#[allow(clippy::excessive_precision)]
const PI27SQ: f64 = 266.479318829412648029; // 27 pi^2
#[allow(clippy::excessive_precision)]
const THREEROOT3: f64 = 5.19615242270663202362; // 3 sqrt(3)
#[allow(clippy::excessive_precision)]
const SIXROOT6: f64 = 14.69693845669906728801; // 6 sqrt(6)
#[allow(clippy::excessive_precision)]
const INVROOT6: f64 = 0.40824829046386307274; // 1 / sqrt(6)
#[allow(clippy::excessive_precision)]
const TWOROOTFIVEBYSIX: f64 = 1.82574185835055380345; // 2 sqrt(5/6)
#[allow(clippy::excessive_precision)]
const ROOTTHREEBYTWO: f64 = 1.22474487139158894067; // sqrt(3/2)

/// The C library's `cbrt`, which LAMMPS calls. Rust's `f64::cbrt` is not it: the binary links
/// `compiler_builtins`' port of musl's under the same name, which is correctly rounded where
/// glibc's is not (glibc 2.36: `cbrt(54383.27242996068)` is 37.8868453893524, one ulp below the
/// correctly rounded 37.88684538935241). glibc's `cbrtf64` is its `cbrt` under a name nothing
/// else defines (glibc 2.27 on). JKR's contact radius and pull-off distance take their cube
/// roots here, so they round as LAMMPS's do on the same C library.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn cbrt(x: f64) -> f64 {
    #[link(name = "m")]
    unsafe extern "C" {
        fn cbrtf64(x: f64) -> f64;
    }
    // SAFETY: cbrt is a pure function of a double
    unsafe { cbrtf64(x) }
}
/// The cube root (no glibc to follow: Rust's own).
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn cbrt(x: f64) -> f64 {
    x.cbrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn len(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn scale(s: f64, a: [f64; 3]) -> [f64; 3] {
    [s * a[0], s * a[1], s * a[2]]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn get3(h: &[f64], at: usize) -> [f64; 3] {
    [h[at], h[at + 1], h[at + 2]]
}
fn set3(h: &mut [f64], at: usize, v: [f64; 3]) {
    h[at..at + 3].copy_from_slice(&v);
}

/// LAMMPS `MathSpecial::powint`: x^n by binary exponentiation, in its order of products.
pub fn powint(x: f64, n: u32) -> f64 {
    let (mut yy, mut ww, mut n) = (x, 1.0, n);
    while n != 0 {
        if n & 1 != 0 {
            ww *= yy;
        }
        n >>= 1;
        yy *= yy;
    }
    ww
}

/// Project `h` onto the plane normal to `n`, keeping its length (LAMMPS `rotate_rescale_vec`).
pub fn rotate_rescale(h: &mut [f64; 3], n: [f64; 3]) {
    let r = dot(*h, n);
    let m0 = len(*h);
    *h = sub(*h, scale(r, n));
    let m1 = len(*h);
    let f = if m1 > 0.0 { m0 / m1 } else { 0.0 };
    *h = scale(f, *h);
}

/// LAMMPS `GranSubMod::mix_geom`.
pub fn mix_geom(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}
/// LAMMPS `GranSubMod::mix_stiffnessE`: the effective Young's modulus of two materials.
pub fn mix_stiffness_e(e1: f64, e2: f64, nu1: f64, nu2: f64) -> f64 {
    let f1 = (1.0 - nu1 * nu1) / e1;
    let f2 = (1.0 - nu2 * nu2) / e2;
    1.0 / (f1 + f2)
}
/// LAMMPS `GranSubMod::mix_stiffnessG`: the effective shear modulus of two materials.
pub fn mix_stiffness_g(e1: f64, e2: f64, nu1: f64, nu2: f64) -> f64 {
    let f1 = 2.0 * (2.0 - nu1) * (1.0 + nu1) / e1;
    let f2 = 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2;
    1.0 / (f1 + f2)
}
/// LAMMPS `GranSubMod::mix_stiffnessE_wall`.
pub fn mix_stiffness_e_wall(e: f64, nu: f64) -> f64 {
    let f = 2.0 * (1.0 - nu * nu);
    e / f
}
/// LAMMPS `GranSubMod::mix_stiffnessG_wall`.
pub fn mix_stiffness_g_wall(e: f64, nu: f64) -> f64 {
    let f = 4.0 * (2.0 - nu) * (1.0 + nu);
    e / f
}

/// Which body the contact's partner is (LAMMPS `contact_type`): the stiffness of the material
/// models mixes the material with itself for a pair, with a rigid wall for a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// two beads (`pair_style granular`)
    Pair,
    /// a bead and a wall (`fix wall/gran`, `fix wall/gran/region`)
    Wall,
}

/// The normal sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    /// `hooke k damp`: F = k delta
    Hooke,
    /// `hertz k damp`: F = k a delta
    Hertz,
    /// `hertz/material E damp nu`: F = 4/3 E_eff a delta
    HertzMaterial,
    /// `dmt E damp nu cohesion`: Hertz minus the DMT pull-off 4 pi w R
    Dmt,
    /// `jkr E damp nu cohesion`: the JKR law, in contact up to the pull-off distance
    Jkr,
}

impl NormalKind {
    /// Every normal model, in the order of the docs.
    pub const ALL: [NormalKind; 5] = [
        NormalKind::Hooke,
        NormalKind::Hertz,
        NormalKind::HertzMaterial,
        NormalKind::Dmt,
        NormalKind::Jkr,
    ];
    /// The model's name in the deck.
    pub fn name(self) -> &'static str {
        match self {
            NormalKind::Hooke => "hooke",
            NormalKind::Hertz => "hertz",
            NormalKind::HertzMaterial => "hertz/material",
            NormalKind::Dmt => "dmt",
            NormalKind::Jkr => "jkr",
        }
    }
    /// How many coefficients follow the name.
    pub fn ncoeffs(self) -> usize {
        match self {
            NormalKind::Hooke | NormalKind::Hertz => 2,
            NormalKind::HertzMaterial => 3,
            NormalKind::Dmt | NormalKind::Jkr => 4,
        }
    }
    /// What the coefficients are, for messages and the docs.
    pub fn usage(self) -> &'static str {
        match self {
            NormalKind::Hooke | NormalKind::Hertz => "k damp",
            NormalKind::HertzMaterial => "E damp poisson",
            NormalKind::Dmt | NormalKind::Jkr => "E damp poisson cohesion",
        }
    }
    /// Young's modulus and Poisson's ratio are given (LAMMPS `material_properties`).
    pub fn material(self) -> bool {
        !matches!(self, NormalKind::Hooke | NormalKind::Hertz)
    }
    /// The normal force can be attractive (LAMMPS `cohesive_flag`).
    pub fn cohesive(self) -> bool {
        matches!(self, NormalKind::Dmt | NormalKind::Jkr)
    }
}

/// The damping sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingKind {
    /// P = damp
    Velocity,
    /// P = damp meff
    MassVelocity,
    /// P = damp meff a (LAMMPS's default when `damping` is not given)
    Viscoelastic,
    /// P = c(damp) sqrt(meff F_n / delta), c a polynomial in the restitution coefficient
    Tsuji,
    /// the Tsuji form with c from the coefficient of restitution (Hookean or Hertzian)
    CoeffRestitution,
}

impl DampingKind {
    /// Every damping model, in the order of the docs.
    pub const ALL: [DampingKind; 5] = [
        DampingKind::Velocity,
        DampingKind::MassVelocity,
        DampingKind::Viscoelastic,
        DampingKind::Tsuji,
        DampingKind::CoeffRestitution,
    ];
    /// The model's name in the deck.
    pub fn name(self) -> &'static str {
        match self {
            DampingKind::Velocity => "velocity",
            DampingKind::MassVelocity => "mass_velocity",
            DampingKind::Viscoelastic => "viscoelastic",
            DampingKind::Tsuji => "tsuji",
            DampingKind::CoeffRestitution => "coeff_restitution",
        }
    }
}

/// The tangential sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialKind {
    /// `linear_nohistory xt mu`: damping only, capped by Coulomb friction
    LinearNoHistory,
    /// `linear_history k xt mu`: a spring on the accumulated displacement
    LinearHistory,
    /// the 2025 mapping of the wall's named `hooke/history` (the spring scaled by a)
    LinearHistoryClassic,
    /// the 2025 mapping of the wall's named `hertz/history` (the same code)
    MindlinClassic,
    /// `mindlin k|NULL xt mu`: spring k a on the displacement
    Mindlin,
    /// `mindlin/force`: the history is the elastic force, incremented by -k a dt vtr
    MindlinForce,
    /// `mindlin_rescale`: the displacement shrinks with the contact radius on unloading
    MindlinRescale,
    /// `mindlin_rescale/force`: both
    MindlinRescaleForce,
}

impl TangentialKind {
    /// The models a deck can name (not the classic mappings), in the order of the docs.
    pub const NAMED: [TangentialKind; 6] = [
        TangentialKind::LinearNoHistory,
        TangentialKind::LinearHistory,
        TangentialKind::Mindlin,
        TangentialKind::MindlinForce,
        TangentialKind::MindlinRescale,
        TangentialKind::MindlinRescaleForce,
    ];
    /// The model's name (LAMMPS's).
    pub fn name(self) -> &'static str {
        match self {
            TangentialKind::LinearNoHistory => "linear_nohistory",
            TangentialKind::LinearHistory => "linear_history",
            TangentialKind::LinearHistoryClassic => "linear_history_classic",
            TangentialKind::MindlinClassic => "mindlin_classic",
            TangentialKind::Mindlin => "mindlin",
            TangentialKind::MindlinForce => "mindlin/force",
            TangentialKind::MindlinRescale => "mindlin_rescale",
            TangentialKind::MindlinRescaleForce => "mindlin_rescale/force",
        }
    }
    /// How many coefficients follow the name.
    pub fn ncoeffs(self) -> usize {
        match self {
            TangentialKind::LinearNoHistory => 2,
            _ => 3,
        }
    }
    /// What the coefficients are.
    pub fn usage(self) -> &'static str {
        match self {
            TangentialKind::LinearNoHistory => "xt mu",
            TangentialKind::LinearHistory => "k xt mu",
            _ => "k|NULL xt mu",
        }
    }
    fn mindlin(self) -> bool {
        matches!(
            self,
            TangentialKind::Mindlin
                | TangentialKind::MindlinForce
                | TangentialKind::MindlinRescale
                | TangentialKind::MindlinRescaleForce
        )
    }
    fn force_form(self) -> bool {
        matches!(
            self,
            TangentialKind::MindlinForce | TangentialKind::MindlinRescaleForce
        )
    }
    fn rescale(self) -> bool {
        matches!(
            self,
            TangentialKind::MindlinRescale | TangentialKind::MindlinRescaleForce
        )
    }
    /// History values (LAMMPS `size_history`).
    pub fn history(self) -> usize {
        match self {
            TangentialKind::LinearNoHistory => 0,
            k if k.rescale() => 4,
            _ => 3,
        }
    }
}

/// The twisting sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwistingKind {
    /// `marshall`: coefficients from the tangential model and the contact radius
    Marshall,
    /// `sds k damp mu`
    Sds,
}

impl TwistingKind {
    /// The model's name in the deck.
    pub fn name(self) -> &'static str {
        match self {
            TwistingKind::Marshall => "marshall",
            TwistingKind::Sds => "sds",
        }
    }
}

/// A sub-model's name and raw coefficients, as given (NULL stored as -1, as LAMMPS).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coeffs<K> {
    /// which model
    pub kind: K,
    /// its coefficients (the unused tail is zero)
    pub c: [f64; 4],
}

/// Where each sub-model's history starts in a contact's history values (LAMMPS
/// `history_index`), and the JKR touch flag's slot (sable keeps it with the history, as the
/// wall does; LAMMPS's pair keeps it in the neighbor list's flags).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HistIndex {
    /// the tangential model's values
    pub tangential: usize,
    /// the rolling model's values
    pub rolling: usize,
    /// the twisting model's value
    pub twisting: usize,
    /// the touch flag of a model in contact beyond touching (JKR)
    pub touch: usize,
}

/// What a contact does: the force on i (minus it on j) and the torques on i and j.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// the force on i (LAMMPS `forces`)
    pub f: [f64; 3],
    /// the torque on i (LAMMPS `torquesi`)
    pub ti: [f64; 3],
    /// the torque on j (LAMMPS `torquesj`; zero for a wall)
    pub tj: [f64; 3],
}

/// One LAMMPS `GranularModel`: the sub-models, their coefficients, and what `init` derives.
#[derive(Clone, Debug, PartialEq)]
pub struct GranularModel {
    /// the normal model and its coefficients
    pub normal: Coeffs<NormalKind>,
    /// the damping model (no coefficients of its own)
    pub damping: DampingKind,
    /// the tangential model and its coefficients
    pub tangential: Coeffs<TangentialKind>,
    /// the rolling model (`sds k gamma mu`), if any
    pub rolling: Option<[f64; 3]>,
    /// the twisting model and its coefficients (`sds k damp mu`; none for `marshall`)
    pub twisting: Option<Coeffs<TwistingKind>>,
    /// `limit_damping`: the normal force is never attractive
    pub limit_damping: bool,
    /// pair or wall: how the material stiffnesses are mixed
    pub contact: ContactKind,
    /// the normal coefficients are the mix of two types' (LAMMPS `mixed_coefficients`)
    pub mixed: bool,
    /// where the history values are
    pub hist: HistIndex,
    d: Derived,
}

/// What `coeffs_to_local` and `init` derive from the coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Derived {
    /// normal stiffness (4/3 E_eff for the material models)
    kn: f64,
    /// the normal model's damping coefficient
    damp: f64,
    emod: f64,
    poiss: f64,
    cohesion: f64,
    /// JKR's effective modulus
    emix: f64,
    /// the damping model's coefficient (Tsuji's polynomial, the restitution's factor)
    dampc: f64,
    /// tangential stiffness (Mindlin NULL: 8 G_eff), damping ratio, friction
    kt: f64,
    xt: f64,
    mut_: f64,
    /// twisting sds, or marshall's tangential k and mu
    ktw: f64,
    dtw: f64,
    mutw: f64,
}

impl GranularModel {
    /// A model from its sub-models; [`GranularModel::init`] must follow.
    pub fn new(
        normal: Coeffs<NormalKind>,
        damping: DampingKind,
        tangential: Coeffs<TangentialKind>,
        contact: ContactKind,
    ) -> GranularModel {
        GranularModel {
            normal,
            damping,
            tangential,
            rolling: None,
            twisting: None,
            limit_damping: false,
            contact,
            mixed: false,
            hist: HistIndex::default(),
            d: Derived::default(),
        }
    }

    /// LAMMPS `coeffs_to_local` of every sub-model and `GranularModel::init`: the derived
    /// coefficients, the checks (the message LAMMPS gives), and the history layout of a lone
    /// model (a pair style lays out its models' histories together: [`GranularModel::hist`]).
    pub fn init(&mut self) -> Result<(), String> {
        let c = self.normal.c;
        let mut d = Derived::default();
        let nk = self.normal.kind;
        match nk {
            NormalKind::Hooke | NormalKind::Hertz => {
                d.kn = c[0];
                d.damp = c[1];
                if d.kn < 0.0 || d.damp < 0.0 {
                    return Err(format!(
                        "Illegal {} normal model",
                        if nk == NormalKind::Hooke {
                            "Hooke"
                        } else {
                            "Hertz"
                        }
                    ));
                }
            }
            _ => {
                d.emod = c[0];
                d.damp = c[1];
                d.poiss = c[2];
                d.cohesion = if nk.cohesive() { c[3] } else { 0.0 };
                let e_eff = if self.mixed {
                    // mix_coeffs stored the mixed modulus in place of E
                    c[0]
                } else {
                    match self.contact {
                        ContactKind::Pair => mix_stiffness_e(d.emod, d.emod, d.poiss, d.poiss),
                        ContactKind::Wall => mix_stiffness_e_wall(d.emod, d.poiss),
                    }
                };
                d.kn = FOURTHIRDS * e_eff;
                d.emix = e_eff;
                let name = match nk {
                    NormalKind::HertzMaterial => "Hertz material",
                    NormalKind::Dmt => "DMT",
                    _ => "JKR",
                };
                if d.emod < 0.0 || d.damp < 0.0 {
                    return Err(format!("Illegal {name} normal model"));
                }
                // (sable's checks, where LAMMPS goes on with an infinite or NaN stiffness or a
                // repulsive "cohesion")
                if !(d.poiss > -1.0 && d.poiss < 1.0) {
                    return Err(format!(
                        "Illegal {name} normal model: Poisson's ratio {} must lie strictly between -1 and 1 (the modulus is E / (1 - nu^2)) (sable's check)",
                        d.poiss
                    ));
                }
                if d.cohesion < 0.0 {
                    return Err(format!(
                        "Illegal {name} normal model: the cohesion (surface energy) {} is negative (sable's check)",
                        d.cohesion
                    ));
                }
            }
        }
        d.dampc = match self.damping {
            DampingKind::Velocity | DampingKind::MassVelocity | DampingKind::Viscoelastic => d.damp,
            DampingKind::Tsuji => {
                let t = d.damp;
                let mut v = 1.2728 - 4.2783 * t + 11.087 * (t * t);
                v += -22.348 * (t * t * t) + 27.467 * powint(t, 4);
                v += -18.022 * powint(t, 5) + 4.8218 * powint(t, 6);
                v
            }
            DampingKind::CoeffRestitution => {
                // (a cohesive normal model is refused below, with LAMMPS's message)
                let valid = d.damp > 0.0 && d.damp <= 1.0;
                if !nk.cohesive() && !valid {
                    return Err(format!(
                        "Illegal coeff_restitution damping: the coefficient of restitution {} must be in (0, 1] (its log sets the damping) (sable's check)",
                        d.damp
                    ));
                }
                let logcor = d.damp.ln();
                if nk == NormalKind::Hooke {
                    -2.0 * logcor / (PI * PI + logcor * logcor).sqrt()
                } else {
                    let v = -ROOTTHREEBYTWO * TWOROOTFIVEBYSIX * logcor;
                    v / (PI * PI + logcor * logcor).sqrt()
                }
            }
        };
        let t = self.tangential.c;
        let tk = self.tangential.kind;
        match tk {
            TangentialKind::LinearNoHistory => {
                d.kt = 0.0;
                d.xt = t[0];
                d.mut_ = t[1];
                if d.xt < 0.0 || d.mut_ < 0.0 {
                    return Err("Illegal linear no history tangential model".into());
                }
            }
            TangentialKind::LinearHistory
            | TangentialKind::LinearHistoryClassic
            | TangentialKind::MindlinClassic => {
                (d.kt, d.xt, d.mut_) = (t[0], t[1], t[2]);
                if d.kt < 0.0 || d.xt < 0.0 || d.mut_ < 0.0 {
                    return Err("Illegal linear tangential model".into());
                }
            }
            _ => {
                (d.kt, d.xt, d.mut_) = (t[0], t[1], t[2]);
                if d.kt == -1.0 {
                    if !nk.material() {
                        return Err("Must either specify tangential stiffness or material \
                                    properties for normal model for the Mindlin tangential style"
                            .into());
                    }
                    d.kt = 8.0
                        * match self.contact {
                            ContactKind::Pair => mix_stiffness_g(d.emod, d.emod, d.poiss, d.poiss),
                            ContactKind::Wall => mix_stiffness_g_wall(d.emod, d.poiss),
                        };
                }
                if d.kt < 0.0 || d.xt < 0.0 || d.mut_ < 0.0 {
                    return Err("Illegal Mindlin tangential model".into());
                }
            }
        }
        if let Some([k, g, mu]) = self.rolling {
            if k < 0.0 || mu < 0.0 || g < 0.0 {
                return Err("Illegal SDS rolling model".into());
            }
        }
        match self.twisting {
            Some(Coeffs {
                kind: TwistingKind::Sds,
                c,
            }) => {
                (d.ktw, d.dtw, d.mutw) = (c[0], c[1], c[2]);
                if d.ktw < 0.0 || d.mutw < 0.0 || d.dtw < 0.0 {
                    return Err("Illegal SDS twisting model".into());
                }
            }
            Some(Coeffs {
                kind: TwistingKind::Marshall,
                ..
            }) => {
                d.ktw = d.kt;
                d.mutw = d.mut_;
            }
            None => {}
        }
        if nk.cohesive() {
            if matches!(
                self.damping,
                DampingKind::Tsuji | DampingKind::CoeffRestitution
            ) {
                return Err(format!(
                    "Cannot use {} model with a cohesive normal model, {}",
                    self.damping.name(),
                    nk.name()
                ));
            }
            if self.limit_damping {
                return Err(format!(
                    "Cannot limit damping with a cohesive normal model, {}",
                    nk.name()
                ));
            }
        }
        self.d = d;
        // a lone model's layout: the sub-models' values in LAMMPS's order; a wall's (LAMMPS
        // `FixWallGran::init`) starts with the JKR touch flag, a pair's keeps it last (its
        // common layout is [`PairModels::layout`]'s)
        let (t, r, w) = self.history_sizes();
        let o = (self.contact == ContactKind::Wall && self.beyond_contact()) as usize;
        self.hist = HistIndex {
            tangential: o,
            rolling: o + t,
            twisting: o + t + r,
            touch: if o == 1 { 0 } else { t + r + w },
        };
        Ok(())
    }

    /// The history values of one wall contact (LAMMPS `FixWallGran`'s `size_history`: the
    /// sub-models' and the JKR touch flag).
    pub fn wall_history_size(&self) -> usize {
        let (t, r, w) = self.history_sizes();
        t + r + w + self.beyond_contact() as usize
    }

    /// The history values of the tangential, rolling and twisting models (LAMMPS
    /// `size_history`; twisting keeps 3, of which it uses the first).
    pub fn history_sizes(&self) -> (usize, usize, usize) {
        (
            self.tangential.kind.history(),
            if self.rolling.is_some() { 3 } else { 0 },
            if self.twisting.is_some() { 3 } else { 0 },
        )
    }

    /// The contact extends beyond touching (JKR; LAMMPS `beyond_contact`).
    pub fn beyond_contact(&self) -> bool {
        self.normal.kind == NormalKind::Jkr
    }

    /// The model keeps a history (or, for JKR, a touch flag).
    pub fn has_history(&self) -> bool {
        let (t, r, w) = self.history_sizes();
        t + r + w > 0 || self.beyond_contact()
    }

    /// The normal model's damping coefficient as derived (`get_damp`).
    pub fn normal_damp(&self) -> f64 {
        self.d.damp
    }

    /// The normal stiffness as derived (4/3 E_eff for the material models).
    pub fn normal_k(&self) -> f64 {
        self.d.kn
    }

    /// LAMMPS `GranularModel::mix_coeffs`: the model of an unset type pair from the models of
    /// its two types. `Err(which)`: the sub-models of that kind differ (0 normal, 1 damping,
    /// 2 tangential, 3 rolling, 4 twisting), which LAMMPS refuses.
    pub fn mix(a: &GranularModel, b: &GranularModel) -> Result<GranularModel, usize> {
        if a.normal.kind != b.normal.kind {
            return Err(0);
        }
        if a.damping != b.damping {
            return Err(1);
        }
        if a.tangential.kind != b.tangential.kind {
            return Err(2);
        }
        if a.rolling.is_some() != b.rolling.is_some() {
            return Err(3);
        }
        if a.twisting.map(|t| t.kind) != b.twisting.map(|t| t.kind) {
            return Err(4);
        }
        let (ni, nj) = (a.normal.c, b.normal.c);
        let mut m = a.clone();
        m.normal.c = [0.0; 4];
        match a.normal.kind {
            NormalKind::Hooke | NormalKind::Hertz => {
                for q in 0..2 {
                    m.normal.c[q] = mix_geom(ni[q], nj[q]);
                }
            }
            k => {
                m.normal.c[0] = mix_stiffness_e(ni[0], nj[0], ni[2], nj[2]);
                m.normal.c[1] = mix_geom(ni[1], nj[1]);
                m.normal.c[2] = mix_geom(ni[2], nj[2]);
                if k.cohesive() {
                    m.normal.c[3] = mix_geom(ni[3], nj[3]);
                }
                m.mixed = true;
            }
        }
        let (ti, tj) = (a.tangential.c, b.tangential.c);
        m.tangential.c = [0.0; 4];
        for q in 0..a.tangential.kind.ncoeffs() {
            m.tangential.c[q] = mix_geom(ti[q], tj[q]);
        }
        if a.tangential.kind.mindlin() && (ti[0] == -1.0 || tj[0] == -1.0) {
            m.tangential.c[0] = -1.0;
        }
        if let (Some(ri), Some(rj)) = (a.rolling, b.rolling) {
            m.rolling = Some(std::array::from_fn(|q| mix_geom(ri[q], rj[q])));
        }
        if let (Some(wi), Some(wj)) = (a.twisting, b.twisting) {
            let mut w = wi;
            w.c = std::array::from_fn(|q| mix_geom(wi.c[q], wj.c[q]));
            m.twisting = Some(w);
        }
        m.limit_damping = a.limit_damping || b.limit_damping;
        Ok(m)
    }

    /// The name of the sub-model of kind `which` (see [`GranularModel::mix`]).
    pub fn sub_name(&self, which: usize) -> &'static str {
        match which {
            0 => self.normal.kind.name(),
            1 => self.damping.name(),
            2 => self.tangential.kind.name(),
            3 => {
                if self.rolling.is_some() {
                    "sds"
                } else {
                    "none"
                }
            }
            _ => self.twisting.map_or("none", |t| t.kind.name()),
        }
    }

    /// LAMMPS `pulloff_distance`: how far beyond touching (centre distance minus the radii) a
    /// JKR contact holds, for beads of radii `radi` and `radj`; 0 for the other models.
    pub fn pulloff_distance(&self, radi: f64, radj: f64) -> f64 {
        if !self.beyond_contact() {
            return 0.0;
        }
        let reff = radi * radj / (radi + radj);
        if reff <= 0.0 {
            return 0.0;
        }
        let d = &self.d;
        JKRPREFIX * cbrt(reff * d.cohesion * d.cohesion / (d.emix * d.emix))
    }

    /// LAMMPS `GranSubModNormal::touch`: whether the bodies touch, `rsq` their squared centre
    /// distance, `touching` whether they touched at the last evaluation (JKR holds on to the
    /// pull-off distance).
    pub fn touch(&self, rsq: f64, radsum: f64, reff: f64, touching: bool) -> bool {
        if self.beyond_contact() && touching {
            let d = &self.d;
            let delta_pulloff =
                JKRPREFIX * cbrt(reff * d.cohesion * d.cohesion / (d.emix * d.emix));
            let dist = radsum + delta_pulloff;
            rsq < dist * dist
        } else {
            rsq < radsum * radsum
        }
    }

    fn needs_contact_radius(&self) -> bool {
        self.normal.kind != NormalKind::Hooke
            || self.damping == DampingKind::Viscoelastic
            || self.tangential.kind != TangentialKind::LinearNoHistory
                && self.tangential.kind != TangentialKind::LinearHistory
            || matches!(
                self.twisting,
                Some(Coeffs {
                    kind: TwistingKind::Marshall,
                    ..
                })
            )
    }

    /// JKR's contact radius (`GranSubModNormalJKR::calculate_contact_radius`).
    fn jkr_contact_radius(&self, dr: f64, reff: f64) -> f64 {
        let (w, emix) = (self.d.cohesion, self.d.emix);
        let r2 = reff * reff;
        let dr2 = dr * dr;
        let t0 = w * w * r2 * r2 * emix;
        let t1 = PI27SQ * t0;
        let t2 = 8.0 * dr * dr2 * emix * emix * emix;
        let t3 = 4.0 * dr2 * emix;
        let sqrt1 = f64_max(0.0, t0 * (t1 + 2.0 * t2));
        let t4 = cbrt(t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt());
        let t5 = t3 / t4 + t4 / emix;
        let sqrt2 = f64_max(0.0, 2.0 * dr + t5);
        let t6 = sqrt2.sqrt();
        let sqrt3 = f64_max(0.0, 4.0 * dr - t5 + SIXROOT6 * w * PI * r2 / (emix * t6));
        INVROOT6 * (t6 + sqrt3.sqrt())
    }

    /// LAMMPS `GranularModel::calculate_forces` for a touching contact: `c` the two bodies
    /// (`c.del` = x_i - x_j, for a wall the vector to it), `r` the centre distance, `radsum`
    /// and `reff` as `check_contact` gives them, `h` the contact's history values (laid out by
    /// [`GranularModel::hist`]), `update` false in the setup force call (LAMMPS
    /// `history_update`).
    #[allow(clippy::too_many_arguments)]
    pub fn calculate(
        &self,
        c: &Bodies,
        r: f64,
        radsum: f64,
        reff: f64,
        h: &mut [f64],
        update: bool,
        dt: f64,
    ) -> Forces {
        let d = &self.d;
        let rinv = 1.0 / r;
        let delta = radsum - r;
        let dr = delta * reff;
        let vr = sub(c.vi, c.vj);
        let n = scale(rinv, c.del);
        let vnnr = dot(vr, n);
        let vn = scale(vnnr, n);
        let vt = sub(vr, vn);
        let wr = [
            c.radi * c.omegai[0] + c.radj * c.omegaj[0],
            c.radi * c.omegai[1] + c.radj * c.omegaj[1],
            c.radi * c.omegai[2] + c.radj * c.omegaj[2],
        ];
        let vtr = sub(vt, cross(wr, n));
        let vrel = len(vtr);
        let a = if !self.needs_contact_radius() {
            0.0
        } else if self.normal.kind == NormalKind::Jkr {
            self.jkr_contact_radius(dr, reff)
        } else {
            dr.sqrt()
        };
        // normal
        let mut f_pulloff = 0.0;
        let fnormal = match self.normal.kind {
            NormalKind::Hooke => d.kn * delta,
            NormalKind::Hertz | NormalKind::HertzMaterial => d.kn * a * delta,
            NormalKind::Dmt => {
                let fne = d.kn * a * delta;
                f_pulloff = 4.0 * PI * d.cohesion * reff;
                fne - f_pulloff
            }
            NormalKind::Jkr => {
                let a2 = a * a;
                let fne = d.kn * a * a2 / reff
                    - TWOPI * a2 * (4.0 * d.cohesion * d.emix / (PI * a)).sqrt();
                f_pulloff = 3.0 * PI * d.cohesion * reff;
                fne
            }
        };
        // damping
        let meff = c.meff;
        let p = match self.damping {
            DampingKind::Velocity => d.dampc,
            DampingKind::MassVelocity => d.dampc * meff,
            DampingKind::Viscoelastic => d.dampc * meff * a,
            DampingKind::Tsuji | DampingKind::CoeffRestitution => {
                let s = if delta > 0.0 {
                    f64_max(0.0, meff * fnormal / delta)
                } else {
                    0.0
                };
                d.dampc * s.sqrt()
            }
        };
        let fdamp = -p * vnnr;
        let mut fntot = fnormal + fdamp;
        if self.limit_damping && fntot < 0.0 {
            fntot = 0.0;
        }
        let fncrit = if self.normal.kind.cohesive() {
            (fnormal + 2.0 * f_pulloff).abs()
        } else {
            fntot.abs()
        };
        // tangential
        let damp_t = d.xt * p;
        let ti = self.hist.tangential;
        let fs = match self.tangential.kind {
            TangentialKind::LinearNoHistory => {
                let fscrit = d.mut_ * fncrit;
                let fsmag = damp_t * vrel;
                let ft = if vrel != 0.0 {
                    (if fscrit < fsmag { fscrit } else { fsmag }) / vrel
                } else {
                    0.0
                };
                scale(-ft, vtr)
            }
            TangentialKind::LinearHistory => {
                let k = d.kt;
                let fscrit = fncrit * d.mut_;
                let mut hs = get3(h, ti);
                if update {
                    let rsht = dot(hs, n);
                    if rsht.abs() * k > EPSILON * fscrit {
                        rotate_rescale(&mut hs, n);
                    }
                    hs = add(hs, scale(dt, vtr));
                }
                let mut fs = scale(-k, hs);
                fs = sub(fs, scale(damp_t, vtr));
                let hmag = len(hs);
                cap(&mut fs, &mut hs, hmag, fscrit, damp_t, vtr, Some(k));
                set3(h, ti, hs);
                fs
            }
            TangentialKind::LinearHistoryClassic | TangentialKind::MindlinClassic => {
                let k = d.kt;
                let fscrit = fncrit * d.mut_;
                let mut hs = get3(h, ti);
                if update {
                    hs = add(hs, scale(dt, vtr));
                }
                let m = len(hs);
                if update {
                    let rr = dot(hs, n);
                    hs = sub(hs, scale(rr, n));
                }
                let mut fs = scale(-k * a, hs);
                fs = sub(fs, scale(damp_t, vtr));
                cap(&mut fs, &mut hs, m, fscrit, damp_t, vtr, Some(k));
                set3(h, ti, hs);
                fs
            }
            tk => {
                let force = tk.force_form();
                let fscrit = fncrit * d.mut_;
                let k_scaled = d.kt * a;
                let mut hs = get3(h, ti);
                if tk.rescale() && a < h[ti + 3] {
                    hs = scale(a / h[ti + 3], hs);
                }
                if update {
                    let rsht = dot(hs, n);
                    let frame = if force {
                        rsht.abs() > EPSILON * fscrit
                    } else {
                        rsht.abs() * k_scaled > EPSILON * fscrit
                    };
                    if frame {
                        rotate_rescale(&mut hs, n);
                    }
                    let inc = if force {
                        scale(-k_scaled * dt, vtr)
                    } else {
                        scale(dt, vtr)
                    };
                    hs = add(hs, inc);
                    if tk.rescale() {
                        h[ti + 3] = a;
                    }
                }
                let mut fs = scale(-damp_t, vtr);
                if !force {
                    fs = sub(fs, scale(k_scaled, hs));
                } else {
                    fs = add(fs, hs);
                }
                let hmag = len(hs);
                cap(
                    &mut fs,
                    &mut hs,
                    hmag,
                    fscrit,
                    damp_t,
                    vtr,
                    (!force).then_some(k_scaled),
                );
                set3(h, ti, hs);
                fs
            }
        };
        let f = add(scale(fntot, n), fs);
        let t0 = scale(-1.0, cross(n, fs));
        let (mut tqi, mut tqj) = match self.contact {
            ContactKind::Pair => (
                scale(c.radi - 0.5 * delta, t0),
                scale(c.radj - 0.5 * delta, t0),
            ),
            ContactKind::Wall => (scale(c.radi, t0), [0.0; 3]),
        };
        let relrot = sub(c.omegai, c.omegaj);
        if let Some([k, gamma, mu]) = self.rolling {
            let vrl = [
                reff * (relrot[1] * n[2] - relrot[2] * n[1]),
                reff * (relrot[2] * n[0] - relrot[0] * n[2]),
                reff * (relrot[0] * n[1] - relrot[1] * n[0]),
            ];
            let ri = self.hist.rolling;
            let frcrit = mu * fncrit;
            let mut ht = get3(h, ri);
            if update {
                let rolldotn = dot(ht, n);
                if rolldotn.abs() * k > EPSILON * frcrit {
                    rotate_rescale(&mut ht, n);
                }
                ht = add(ht, scale(dt, vrl));
            }
            let mut fr = [
                -k * ht[0] + -gamma * vrl[0],
                -k * ht[1] + -gamma * vrl[1],
                -k * ht[2] + -gamma * vrl[2],
            ];
            let magfr = len(fr);
            if magfr > frcrit {
                let rollmag = len(ht);
                if rollmag != 0.0 {
                    let k_inv = 1.0 / k;
                    let magfr_inv = 1.0 / magfr;
                    ht = scale(-frcrit * k_inv * magfr_inv, fr);
                    ht = add(ht, scale(-gamma * k_inv, vrl));
                    fr = scale(frcrit * magfr_inv, fr);
                } else {
                    fr = [0.0; 3];
                }
            }
            if update {
                set3(h, ri, ht);
            }
            let torroll = scale(reff, cross(n, fr));
            tqi = add(tqi, torroll);
            if self.contact == ContactKind::Pair {
                tqj = sub(tqj, torroll);
            }
        }
        if let Some(tw) = self.twisting {
            let magtwist = dot(relrot, n);
            let (k, damp, mu) = match tw.kind {
                TwistingKind::Sds => (d.ktw, d.dtw, d.mutw),
                TwistingKind::Marshall => (
                    0.5 * d.ktw * a * a,
                    0.5 * damp_t * a * a,
                    TWOTHIRDS * d.mutw * a,
                ),
            };
            let wi = self.hist.twisting;
            if update {
                h[wi] += magtwist * dt;
            }
            let mut m = -k * h[wi] - damp * magtwist;
            let sign = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
            let mtcrit = mu * fncrit;
            if m.abs() > mtcrit {
                h[wi] = (mtcrit * sign - damp * magtwist) / k;
                m = -mtcrit * sign;
            }
            let tortwist = scale(m, n);
            tqi = add(tqi, tortwist);
            if self.contact == ContactKind::Pair {
                tqj = sub(tqj, tortwist);
            }
        }
        Forces {
            f,
            ti: tqi,
            tj: tqj,
        }
    }
}

/// The models of `pair_style granular` per type pair, with their common history layout: what
/// the force pass takes (LAMMPS `models_list` and `types_indices`).
#[derive(Clone, Debug, PartialEq)]
pub struct PairModels {
    /// the number of atom types
    pub ntypes: usize,
    /// per type pair (1-based, both orders): the index of its model in `models`
    pub index: Vec<u32>,
    /// the models, initialised, with the common history layout
    pub models: Vec<GranularModel>,
    /// history values per pair (0: no history)
    pub width: usize,
    /// per history value, its factor when sable's i and j of the pair swap (sable's list
    /// orders a pair by atom index): -1 for the tangential displacement or force, which turn
    /// with the pair; +1 for mindlin_rescale's contact radius and the JKR touch flag, and for
    /// the rolling and twisting values, which do not (the rolling velocity and the twist rate
    /// are the same either way round)
    pub flip: Vec<f64>,
    /// per history value, its factor when LAMMPS's owner of the pair changes (LAMMPS
    /// `FixNeighHistory` negates every value then, `transfer_history_factor` aside): -1 for the
    /// rolling and twisting values, +1 for the rest (their turn is in `flip`, as the pair's
    /// frame in sable); empty without rolling and twisting models
    pub flip_owner: Vec<f64>,
}

impl PairModels {
    /// The model of atom types `ti`, `tj`.
    #[inline]
    pub fn model(&self, ti: usize, tj: usize) -> &GranularModel {
        &self.models[self.index[ti * (self.ntypes + 1) + tj] as usize]
    }
    /// History blocks of 3 values per pair.
    pub fn blocks(&self) -> usize {
        self.width.div_ceil(3)
    }
    /// Lay out the history of `models` together (LAMMPS `PairGranular::init_style`): each
    /// sub-model's values start at the same place in every model, after the largest of the
    /// sub-models before it; the JKR touch flag last. Returns the width and the factors of
    /// [`PairModels::flip`] and [`PairModels::flip_owner`].
    pub fn layout(models: &mut [GranularModel]) -> (usize, Vec<f64>, Vec<f64>) {
        let (mut t, mut r, mut w) = (0, 0, 0);
        let mut touch = false;
        let mut rescale = false;
        for m in models.iter() {
            let (a, b, c) = m.history_sizes();
            t = t.max(a);
            r = r.max(b);
            w = w.max(c);
            touch |= m.beyond_contact();
            rescale |= m.tangential.kind.rescale();
        }
        let hist = HistIndex {
            tangential: 0,
            rolling: t,
            twisting: t + r,
            touch: t + r + w,
        };
        for m in models.iter_mut() {
            m.hist = hist;
        }
        let width = t + r + w + touch as usize;
        let mut flip = vec![1.0; width];
        flip[..t].fill(-1.0);
        if rescale {
            flip[3] = 1.0;
        }
        let mut flip_owner = Vec::new();
        if r + w > 0 {
            flip_owner = vec![1.0; width];
            flip_owner[t..t + r + w].fill(-1.0);
        }
        (width, flip, flip_owner)
    }
}

/// C's `MAX(a, b)`: `a > b ? a : b`.
fn f64_max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The Coulomb cap of the history models: if |fs| > F_crit, the history becomes what gives the
/// capped force (`k`: divided by the stiffness; None for the force form) and the force is
/// rescaled; a zero history (`hmag`) gives no force.
fn cap(
    fs: &mut [f64; 3],
    h: &mut [f64; 3],
    hmag: f64,
    fcrit: f64,
    damp_t: f64,
    vtr: [f64; 3],
    k: Option<f64>,
) {
    let magfs = len(*fs);
    if magfs > fcrit {
        if hmag != 0.0 {
            let magfs_inv = 1.0 / magfs;
            *h = scale(fcrit * magfs_inv, *fs);
            *h = add(*h, scale(damp_t, vtr));
            if let Some(k) = k {
                *h = scale(-1.0 / k, *h);
            }
            *fs = scale(fcrit * magfs_inv, *fs);
        } else {
            *fs = [0.0; 3];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powint_is_binary_exponentiation() {
        let x = 0.37_f64;
        assert_eq!(powint(x, 4), (x * x) * (x * x));
        assert_eq!(powint(x, 5), x * ((x * x) * (x * x)));
        assert_eq!(powint(x, 6), (x * x) * ((x * x) * (x * x)));
    }

    #[test]
    fn mixing_a_model_with_itself_keeps_its_coefficients_but_the_material_modulus() {
        let mut m = GranularModel::new(
            Coeffs {
                kind: NormalKind::Hooke,
                c: [1000.0, 5.0, 0.0, 0.0],
            },
            DampingKind::MassVelocity,
            Coeffs {
                kind: TangentialKind::LinearHistory,
                c: [400.0, 0.5, 0.25, 0.0],
            },
            ContactKind::Pair,
        );
        m.init().unwrap();
        let mut mm = GranularModel::mix(&m, &m).unwrap();
        mm.init().unwrap();
        assert_eq!(mm.d, m.d);
        let mut other = m.clone();
        other.tangential.kind = TangentialKind::Mindlin;
        assert_eq!(GranularModel::mix(&m, &other), Err(2));
    }
}
