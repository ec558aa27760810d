//! The granular model of `fix wall/gran` and `fix wall/gran/region` in their 2025 forms (doc
//! `fix_wall_gran.rst`; source `granular_model.cpp` `define_classic_model`, spec in
//! docs/lammps-semantics/granular.md sections 2 and 3): the `granular` form, whose sub-model
//! words are read by `pair_style granular`'s parser ([`crate::pair::granular::parse_model`]),
//! and the 2025 mapping of the named forms: `hooke` -> hooke + linear_nohistory +
//! mass_velocity, `hooke/history` -> hooke + linear_history_classic + mass_velocity,
//! `hertz/history` -> hertz + mindlin_classic + viscoelastic. The `*_classic` tangential models
//! scale the spring by the contact radius a = sqrt(overlap * R), which the 2013 law (and the
//! pair styles) do not. The mathematics is the pair style's
//! ([`crate::engine::physics::granular`]), with the wall as body j.

use crate::engine::physics::granular::{
    Coeffs, ContactKind, DampingKind, Forces, NormalKind, TangentialKind,
};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pair::gran::{Bodies, GranParams};

/// A wall's 2025 granular model, and the named form it was mapped from.
#[derive(Clone, Debug, PartialEq)]
pub struct GranularModel {
    pub model: crate::engine::physics::granular::GranularModel,
    /// the named 2025 form this was mapped from, if any
    pub classic: Option<&'static str>,
}

impl GranularModel {
    pub fn has_history(&self) -> bool {
        self.model.has_history()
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
                let (normal, damping, tangential, classic) = match style {
                    "hooke" => (
                        NormalKind::Hooke,
                        DampingKind::MassVelocity,
                        Coeffs {
                            kind: TangentialKind::LinearNoHistory,
                            c: [xt, mu, 0.0, 0.0],
                        },
                        "hooke",
                    ),
                    "hooke/history" => (
                        NormalKind::Hooke,
                        DampingKind::MassVelocity,
                        Coeffs {
                            kind: TangentialKind::LinearHistoryClassic,
                            c: [kt, xt, mu, 0.0],
                        },
                        "hooke/history",
                    ),
                    _ => (
                        NormalKind::Hertz,
                        DampingKind::Viscoelastic,
                        Coeffs {
                            kind: TangentialKind::MindlinClassic,
                            c: [kt, xt, mu, 0.0],
                        },
                        "hertz/history",
                    ),
                };
                let mut model = crate::engine::physics::granular::GranularModel::new(
                    Coeffs {
                        kind: normal,
                        c: [kn, gn, 0.0, 0.0],
                    },
                    damping,
                    tangential,
                    ContactKind::Wall,
                );
                model.limit_damping = limit_damping;
                model
                    .init()
                    .map_err(|m| Diag::new(format!("LAMMPS: {m}")).word(style))?;
                Ok((
                    GranularModel {
                        model,
                        classic: Some(classic),
                    },
                    used,
                ))
            }
            "granular" => {
                let p = crate::pair::granular::parse_model(&a.from(1), ContactKind::Wall)?;
                Ok((
                    GranularModel {
                        model: p.model,
                        classic: None,
                    },
                    1 + p.used,
                ))
            }
            _ => {
                Err(a.unknown_keyword(0, &["hooke", "hooke/history", "hertz/history", "granular"]))
            }
        }
    }

    /// One wall contact at the contact distance `r` (LAMMPS 2025 `GranularModel::
    /// calculate_forces` with the wall as body j: sqrt(rsq) for a plane or `zcylinder` wall, the
    /// region's own distance for `wall/gran/region`). `c.radj` is the wall's radius term (0 for
    /// planes): Reff = R_i for a plane, R_i radj / (R_i + radj) else.
    pub fn wall_contact_at(
        &self,
        c: &Bodies,
        r: f64,
        h: &mut [f64],
        update: bool,
        dt: f64,
    ) -> Forces {
        let reff = wall_reff(c.radi, c.radj);
        self.model.calculate(c, r, c.radi, reff, h, update, dt)
    }

    /// History values per wall contact (LAMMPS `FixWallGran`'s `size_history`).
    pub fn history_size(&self) -> usize {
        self.model.wall_history_size()
    }

    /// LAMMPS `GranularModel::check_contact` for a wall (WALL and WALLREGION): does a bead of
    /// radius `radi` touch the wall of radius term `radj` at squared distance `rsq`? `h` the
    /// contact's history: JKR reads its touch flag and holds on to the pull-off distance, and
    /// sets the flag when touching. The caller zeroes the history when not touching.
    pub fn wall_touch(&self, rsq: f64, radi: f64, radj: f64, h: Option<&mut [f64]>) -> bool {
        let m = &self.model;
        if !m.beyond_contact() {
            return rsq < radi * radi;
        }
        // (a JKR wall always keeps a history; without one, the contact is a new one)
        let t = m.hist.touch;
        let held = h.as_deref().is_some_and(|h| h[t] != 0.0);
        let touch = m.touch(rsq, radi, wall_reff(radi, radj), held);
        if let (true, Some(h)) = (touch, h) {
            h[t] = 1.0;
        }
        touch
    }

    /// LAMMPS `pulloff_distance(radi, 0.0)`, what `fix wall/gran/region` adds to the radius
    /// when it asks the region for contacts (0: the effective radius of a zero radius is 0).
    pub fn region_pulloff(&self, radi: f64) -> f64 {
        self.model.pulloff_distance(radi, 0.0)
    }
}

/// The effective radius of a wall contact: R_i for a flat wall, R_i radj / (R_i + radj) else.
fn wall_reff(radi: f64, radj: f64) -> f64 {
    if radj == 0.0 {
        radi
    } else {
        radi * radj / (radi + radj)
    }
}
