//! The LAMMPS 2025 granular sub-model framework, as `fix wall/gran` uses it (doc
//! `pair_granular.rst`, source `granular_model.cpp`, `gran_sub_mod_normal.cpp`,
//! `gran_sub_mod_damping.cpp`, `gran_sub_mod_tangential.cpp`; spec in
//! docs/lammps-semantics/granular.md section 3).
//!
//! Covers the `granular` form (`normal hooke|hertz|hertz/material`, `damping velocity|
//! mass_velocity|viscoelastic|tsuji`, `tangential linear_nohistory|linear_history`) and the 2025
//! mapping of the named forms: `hooke` -> hooke + linear_nohistory + mass_velocity,
//! `hooke/history` -> hooke + linear_history_classic + mass_velocity, `hertz/history` -> hertz +
//! mindlin_classic + viscoelastic. The `*_classic` tangential models scale the spring by the
//! contact radius a = sqrt(overlap * R), which the 2013 law (and the pair styles) do not.

use crate::error::{Diag, Result};
use crate::input::args::{parse_f64, Args};
use crate::pair::gran::{Bodies, Effect, GranParams};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normal {
    /// F = k delta
    Hooke { k: f64 },
    /// F = k a delta
    Hertz { k: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Damping {
    /// P = damp
    Velocity,
    /// P = damp meff
    MassVelocity,
    /// P = damp meff a
    Viscoelastic,
    /// P = c(e) sqrt(meff F_n / delta)
    Tsuji { c: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tangential {
    LinearNoHistory {
        xt: f64,
        mu: f64,
    },
    LinearHistory {
        k: f64,
        xt: f64,
        mu: f64,
    },
    /// 2025 mapping of the named `hooke/history` (and, with viscoelastic damping, `hertz/history`
    /// as mindlin_classic: the same code)
    LinearHistoryClassic {
        k: f64,
        xt: f64,
        mu: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct GranularModel {
    pub normal: Normal,
    /// the normal model's damping coefficient
    pub damp: f64,
    pub damping: Damping,
    pub tangential: Tangential,
    pub limit_damping: bool,
    /// the named 2025 form this was mapped from, if any
    pub classic: Option<&'static str>,
}

const EPSILON: f64 = 1e-10;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]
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

/// Project `h` onto the plane normal to `n`, keeping its length (LAMMPS `rotate_rescale`).
fn rotate_rescale(h: &mut [f64; 3], n: [f64; 3]) {
    let r = dot(*h, n);
    let m0 = len(*h);
    *h = sub(*h, scale(r, n));
    let m1 = len(*h);
    let f = if m1 > 0.0 { m0 / m1 } else { 0.0 };
    *h = scale(f, *h);
}

impl GranularModel {
    pub fn has_history(&self) -> bool {
        !matches!(self.tangential, Tangential::LinearNoHistory { .. })
    }

    /// A one-line note when the 2025 named form differs from the 2013 law.
    pub fn note(&self) -> Option<String> {
        match self.classic {
            Some(s @ ("hooke/history" | "hertz/history")) => Some(format!(
                "fix wall/gran {s} follows LAMMPS 2025, whose tangential spring is scaled by \
                 sqrt(overlap*R): it differs from the 2013 wall law (write the 2013 form, numbers \
                 right after wall/gran, for the report's law)"
            )),
            _ => None,
        }
    }

    /// Parse the model part of `fix ... wall/gran MODEL ...`; returns the model and the number of
    /// words used (the wall style follows).
    pub fn parse_wall_model(a: &Args) -> Result<(GranularModel, usize)> {
        let style = a.word(0, "a wall model")?;
        match style {
            "hooke" | "hooke/history" | "hertz/history" => {
                let s = a.from(1);
                let GranParams {
                    kn,
                    kt,
                    gamman: gn,
                    gammat: gt,
                    xmu: mu,
                    ..
                } = crate::pair::gran_hooke_history::parse_params(&s)?;
                if gn == 0.0 {
                    return Err(Diag::new(
                        "gamma_n = 0 makes LAMMPS 2025 compute gamma_t/gamma_n = 0/0 (NaN \
                         tangential forces); give gamma_n > 0 or use the granular form",
                    )
                    .word(s.w[2].text.clone()));
                }
                let xt = gt / gn;
                let mut used = 7;
                let limit_damping = s.get(6) == Some("limit_damping");
                if limit_damping {
                    used += 1;
                }
                let (normal, damping, tangential) = match style {
                    "hooke" => (
                        Normal::Hooke { k: kn },
                        Damping::MassVelocity,
                        Tangential::LinearNoHistory { xt, mu },
                    ),
                    "hooke/history" => (
                        Normal::Hooke { k: kn },
                        Damping::MassVelocity,
                        Tangential::LinearHistoryClassic { k: kt, xt, mu },
                    ),
                    _ => (
                        Normal::Hertz { k: kn },
                        Damping::Viscoelastic,
                        Tangential::LinearHistoryClassic { k: kt, xt, mu },
                    ),
                };
                Ok((
                    GranularModel {
                        normal,
                        damp: gn,
                        damping,
                        tangential,
                        limit_damping,
                        classic: Some(match style {
                            "hooke" => "hooke",
                            "hooke/history" => "hooke/history",
                            _ => "hertz/history",
                        }),
                    },
                    used,
                ))
            }
            "granular" => Self::parse_granular(a),
            _ => {
                Err(a.unknown_keyword(0, &["hooke", "hooke/history", "hertz/history", "granular"]))
            }
        }
    }

    fn parse_granular(a: &Args) -> Result<(GranularModel, usize)> {
        let mut k = 1;
        let nm = a.word(k, "a normal model (hooke, hertz, hertz/material)")?;
        let (normal, damp) = match nm {
            "hooke" | "hertz" => {
                let kk = a.non_negative(k + 1, "the normal stiffness k")?;
                let d = a.non_negative(k + 2, "the normal damping")?;
                k += 3;
                (
                    if nm == "hooke" {
                        Normal::Hooke { k: kk }
                    } else {
                        Normal::Hertz { k: kk }
                    },
                    d,
                )
            }
            "hertz/material" => {
                let e = a.positive(k + 1, "Young's modulus E")?;
                let d = a.non_negative(k + 2, "the normal damping")?;
                let nu = a.f64(k + 3, "Poisson's ratio")?;
                k += 4;
                // wall: E_eff = E / (2 (1 - nu^2)), k = 4/3 E_eff (mix_stiffnessE_wall)
                let eeff = e / (2.0 * (1.0 - nu * nu));
                (
                    Normal::Hertz {
                        k: 4.0 / 3.0 * eeff,
                    },
                    d,
                )
            }
            "dmt" | "jkr" => {
                return Err(Diag::new("sable does not support this normal model yet").word(nm))
            }
            _ => return Err(a.unknown_keyword(k, &["hooke", "hertz", "hertz/material"])),
        };
        let mut damping = Damping::Viscoelastic; // LAMMPS default when no damping keyword
        let mut tangential = None;
        let mut limit_damping = false;
        while let Some(w) = a.get(k) {
            match w {
                "damping" => {
                    let d = a.word(k + 1, "a damping model")?;
                    damping = match d {
                        "velocity" => Damping::Velocity,
                        "mass_velocity" => Damping::MassVelocity,
                        "viscoelastic" => Damping::Viscoelastic,
                        "tsuji" => {
                            let e = damp;
                            let mut c = 1.2728 - 4.2783 * e + 11.087 * e * e;
                            c += -22.348 * e * e * e + 27.467 * e.powi(4);
                            c += -18.022 * e.powi(5) + 4.8218 * e.powi(6);
                            Damping::Tsuji { c }
                        }
                        _ => {
                            return Err(a.unknown_keyword(
                                k + 1,
                                &["velocity", "mass_velocity", "viscoelastic", "tsuji"],
                            ))
                        }
                    };
                    k += 2;
                }
                "tangential" => {
                    let t = a.word(k + 1, "a tangential model")?;
                    tangential = Some(match t {
                        "linear_nohistory" => {
                            let xt = a.non_negative(k + 2, "the tangential damping ratio xt")?;
                            let mu = a.non_negative(k + 3, "the friction coefficient")?;
                            k += 4;
                            Tangential::LinearNoHistory { xt, mu }
                        }
                        "linear_history" => {
                            let kt = a.non_negative(k + 2, "the tangential stiffness")?;
                            let xt = a.non_negative(k + 3, "the tangential damping ratio xt")?;
                            let mu = a.non_negative(k + 4, "the friction coefficient")?;
                            k += 5;
                            Tangential::LinearHistory { k: kt, xt, mu }
                        }
                        s if s.starts_with("mindlin") => {
                            return Err(Diag::new(
                                "sable does not support mindlin tangential models yet",
                            )
                            .word(s))
                        }
                        _ => {
                            return Err(
                                a.unknown_keyword(k + 1, &["linear_nohistory", "linear_history"])
                            )
                        }
                    });
                }
                "rolling" | "twisting" | "heat" => {
                    return Err(Diag::new(
                        "sable does not support rolling, twisting or heat sub-models yet",
                    )
                    .word(w))
                }
                "limit_damping" => {
                    limit_damping = true;
                    k += 1;
                }
                _ => break,
            }
        }
        let tangential = tangential.ok_or_else(|| {
            Diag::new("the granular wall model needs a tangential model (LAMMPS: Must specify tangential granular model)")
                .help("add e.g. 'tangential linear_history KT XGAMMAT MU'")
        })?;
        if let Some(w) = a.get(k) {
            if parse_f64(w).is_some() {
                return Err(Diag::new("too many coefficients for this model").word(w));
            }
        }
        Ok((
            GranularModel {
                normal,
                damp,
                damping,
                tangential,
                limit_damping,
                classic: None,
            },
            k,
        ))
    }

    fn needs_contact_radius(&self) -> bool {
        matches!(self.normal, Normal::Hertz { .. })
            || matches!(self.damping, Damping::Viscoelastic)
            || matches!(self.tangential, Tangential::LinearHistoryClassic { .. })
    }

    /// One wall contact (`GranularModel::calculate_forces` with radj = 0, the wall as body j;
    /// docs/lammps-semantics/granular.md 3.1). `c.radj` is the wall's radius term (0 for planes);
    /// Reff = R_i for a plane.
    pub fn wall_contact(&self, c: &Bodies, h: &mut [f64; 3], update: bool, dt: f64) -> Effect {
        self.wall_contact_at(c, c.rsq.sqrt(), h, update, dt)
    }

    /// [`wall_contact`](Self::wall_contact) at the contact distance `r`: sqrt(rsq) for a plane or
    /// `zcylinder` wall, the region's own distance for `wall/gran/region` (LAMMPS 2025
    /// `GranularModel::calculate_forces` takes r as given for WALLREGION contacts).
    pub fn wall_contact_at(
        &self,
        c: &Bodies,
        r: f64,
        h: &mut [f64; 3],
        update: bool,
        dt: f64,
    ) -> Effect {
        let d = c.del;
        let rinv = 1.0 / r;
        let radsum = c.radi;
        let reff = if c.radj == 0.0 {
            c.radi
        } else {
            c.radi * c.radj / (c.radi + c.radj)
        };
        let delta = radsum - r;
        let dr = delta * reff;
        let vr = sub(c.vi, c.vj);
        let n = scale(rinv, d);
        let vnnr = dot(vr, n);
        let vn = scale(vnnr, n);
        let vt = sub(vr, vn);
        let wr = add(scale(c.radi, c.omegai), scale(c.radj, c.omegaj));
        let vtr = sub(vt, cross(wr, n));
        let vrel = len(vtr);
        let a = if self.needs_contact_radius() {
            dr.sqrt()
        } else {
            0.0
        };
        let fnel = match self.normal {
            Normal::Hooke { k } => k * delta,
            Normal::Hertz { k } => (k * a) * delta,
        };
        let meff = c.meff;
        let p = match self.damping {
            Damping::Velocity => self.damp,
            Damping::MassVelocity => self.damp * meff,
            Damping::Viscoelastic => (self.damp * meff) * a,
            Damping::Tsuji { c } => {
                if delta > 0.0 {
                    c * (meff * fnel / delta).max(0.0).sqrt()
                } else {
                    0.0
                }
            }
        };
        let fd = -p * vnnr;
        let mut fntot = fnel + fd;
        if self.limit_damping && fntot < 0.0 {
            fntot = 0.0;
        }
        let fncrit = fntot.abs();
        let fs = match self.tangential {
            Tangential::LinearNoHistory { xt, mu } => {
                let damp_t = xt * p;
                let fcrit = mu * fncrit;
                let fsmag = damp_t * vrel;
                let ft = if vrel != 0.0 {
                    fcrit.min(fsmag) / vrel
                } else {
                    0.0
                };
                scale(-ft, vtr)
            }
            Tangential::LinearHistory { k, xt, mu } => {
                let damp_t = xt * p;
                let fcrit = fncrit * mu;
                if update {
                    let rr = dot(*h, n);
                    if rr.abs() * k > EPSILON * fcrit {
                        rotate_rescale(h, n);
                    }
                    *h = add(*h, scale(dt, vtr));
                }
                let mut fs = scale(-k, *h);
                fs = sub(fs, scale(damp_t, vtr));
                cap(&mut fs, h, len(*h), fcrit, damp_t, vtr, k)
            }
            Tangential::LinearHistoryClassic { k, xt, mu } => {
                let damp_t = xt * p;
                let fcrit = fncrit * mu;
                if update {
                    *h = add(*h, scale(dt, vtr));
                }
                let m = len(*h);
                if update {
                    let rr = dot(*h, n);
                    *h = sub(*h, scale(rr, n));
                }
                let mut fs = scale((-k) * a, *h);
                fs = sub(fs, scale(damp_t, vtr));
                cap(&mut fs, h, m, fcrit, damp_t, vtr, k)
            }
        };
        let f = add(scale(fntot, n), fs);
        Effect {
            f,
            tor: cross(n, fs),
        }
    }
}

/// Coulomb cap of the 2025 tangential models: if |fs| > F_crit, rescale the force and set the
/// history to the displacement that gives the capped force (divided by k only).
fn cap(
    fs: &mut [f64; 3],
    h: &mut [f64; 3],
    hmag: f64,
    fcrit: f64,
    damp_t: f64,
    vtr: [f64; 3],
    k: f64,
) -> [f64; 3] {
    let fsmag = len(*fs);
    if fsmag > fcrit {
        if hmag != 0.0 {
            let q = fcrit * (1.0 / fsmag);
            *h = scale(q, *fs);
            *h = add(*h, scale(damp_t, vtr));
            *h = scale(-1.0 / k, *h);
            *fs = scale(q, *fs);
        } else {
            *fs = [0.0; 3];
        }
    }
    *fs
}
