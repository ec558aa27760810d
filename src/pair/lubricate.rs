//! `pair_style lubricate mu flaglog flagfld cutinner cutoff [flagHI flagVF]`: hydrodynamic
//! lubrication between spheres in a Newtonian fluid (LAMMPS `src/COLLOID/pair_lubricate.cpp`,
//! doc `pair_lubricate.rst`; Ball and Melrose, Physica A 247 (1997) 444).
//!
//! What it adds, per step (LAMMPS's order: for each atom i of the style's list, its isotropic
//! term, then its pairs):
//! - **FLD isotropic part** (`flagfld`): F_i = -R0 (v_i - u), T_i = -RT0 w_i, with the fluid
//!   velocity u = 0 (LAMMPS: the fluid is at rest in the lab frame) unless sable's `fluid FIXID`
//!   keyword makes it move with a wall; R0 = 6 pi mu a c_F(phi), RT0 = 8 pi mu a^3 c_T(phi), the
//!   volume-fraction polynomials of `init_style` (flaglog 0: c_F = 1 + 2.16 phi, c_T = 1;
//!   flaglog 1: c_F = 1 + 2.725 phi - 6.583 phi^2, c_T = 1 + 0.749 phi - 2.469 phi^2).
//! - **pair part** (`flagHI`), for each pair closer than `cutoff`: the gap h = r - 2a (r below
//!   `cutinner` counts as `cutinner`), xi = h / a, the velocities of the surfaces at the point of
//!   closest approach x_l = -a del / r, and the resistances
//!   a_sq = 6 pi mu a (1/(4 xi) + 9/40 ln(1/xi)) on the normal relative velocity (squeeze),
//!   a_sh = 6 pi mu a (1/6) ln(1/xi) on the tangential one (shear), a_pu = 8 pi mu a^3 (3/160)
//!   ln(1/xi) on the tangential part of w_i - w_j (pump); without `flaglog` only the 1/(4 xi)
//!   term. The force is -F on i and +F on j, the shear gives both the torque -(x_l x F), the
//!   pump -a_pu w_t on i and +a_pu w_t on j. No energy; the virial is del (x) F_i.
//!
//! Units: LAMMPS multiplies by `force->vxmu2f`, 1 in the lj and si units (the only ones sable
//! has), so it is left out.
//!
//! Where sable differs from LAMMPS 2025 (docs/lubricate.md):
//! - the bead radius is checked positive: LAMMPS's `radius_consistency` gives -1 for a type
//!   with no atoms, which with one type and an empty box (beads still to be poured) makes R0
//!   negative: anti-drag. sable takes the radius of the beads present, else of `fix pour`;
//! - the volume fraction follows the number of beads (LAMMPS fixes it at the start of the run),
//!   and the fluid volume is the container's: the box cut by `fix wall/gran` planes, cylinders
//!   and regions (LAMMPS accepts no granular wall with this style and cuts the box by `FixWall`
//!   planes only).

use super::{PairEntry, PairStyle};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::style::{Status, StyleInfo};
use std::f64::consts::PI;

pub mod init_style;

pub use sable_engine::lubricate::{compute, volume_fraction, LubPlan, LubStep};

/// The fluid's velocity in the isotropic FLD term.
#[derive(Clone, Debug, PartialEq)]
pub enum FluidFrame {
    /// at rest in the lab frame (LAMMPS)
    Lab,
    /// moving with the wall of this fix (its wiggle velocity): a fluid carried by its container
    Wall(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Lubricate {
    /// dynamic viscosity
    pub mu: f64,
    pub flaglog: bool,
    pub flagfld: bool,
    pub cut_inner_global: f64,
    pub cut_global: f64,
    pub flag_hi: bool,
    pub flag_vf: bool,
    /// per type pair (1-based; `pair_coeff` sets the upper triangle, `init_one` mixes the
    /// others): inner cutoff, cutoff
    pub cut_inner: Vec<Vec<f64>>,
    pub cut: Vec<Vec<f64>>,
    /// `pair_coeff` set this type pair (upper triangle)
    pub set: Vec<Vec<bool>>,
    pub frame: FluidFrame,
}

/// The style's words, for messages.
pub const USAGE: &str =
    "lubricate mu flaglog flagfld cutinner cutoff [flagHI flagVF] [fluid lab|FIXID]";

impl Lubricate {
    /// LAMMPS `PairLubricate::settings`: exactly 5 or 7 numbers; flagHI and flagVF default to 1;
    /// the log terms need the 1/r terms (flaglog 1 with flagHI 0: a warning, flagHI set to 1).
    /// sable's own keyword `fluid lab|FIXID` may follow. Returns the style and its warnings.
    pub fn parse(a: &Args, ntypes: usize) -> Result<(Lubricate, Vec<String>)> {
        // the numbers end where the keyword starts
        let nnum = (0..a.len())
            .find(|&k| a.get(k) == Some("fluid"))
            .unwrap_or(a.len());
        if nnum != 5 && nnum != 7 {
            return Err(Diag::new(format!(
                "pair_style lubricate takes 5 or 7 numbers ({USAGE}), found {nnum}"
            ))
            .word(a.joined()));
        }
        let mu = a.non_negative(0, "mu (the fluid's dynamic viscosity)")?;
        let flag = |k: usize, what: &str| -> Result<bool> { Ok(a.int(k, what)? != 0) };
        let flaglog = flag(1, "flaglog (0 or 1: the log terms)")?;
        let flagfld = flag(2, "flagfld (0 or 1: the isotropic FLD terms)")?;
        let cut_inner_global = a.positive(3, "cutinner (the smallest centre distance)")?;
        let cut_global = a.positive(4, "cutoff (the largest centre distance)")?;
        let (mut flag_hi, flag_vf) = if nnum == 7 {
            (
                flag(5, "flagHI (0 or 1: the pair terms) or the keyword fluid")?,
                flag(6, "flagVF (0 or 1: the volume-fraction correction)")?,
            )
        } else {
            (true, true)
        };
        let mut warnings = Vec::new();
        if flaglog && !flag_hi {
            warnings.push(
                "pair lubricate: the log terms need the 1/r terms: flagHI set to 1 (as LAMMPS)"
                    .to_string(),
            );
            flag_hi = true;
        }
        let mut frame = FluidFrame::Lab;
        let mut k = nnum;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "fluid" => {
                    let w = a.word(k + 1, "the fluid's frame: lab, or the ID of a wall fix")?;
                    frame = if w == "lab" {
                        FluidFrame::Lab
                    } else {
                        FluidFrame::Wall(w.to_string())
                    };
                    k += 2;
                }
                _ => return Err(a.unknown_keyword(k, &["fluid"])),
            }
        }
        let n = ntypes + 1;
        Ok((
            Lubricate {
                mu,
                flaglog,
                flagfld,
                cut_inner_global,
                cut_global,
                flag_hi,
                flag_vf,
                cut_inner: vec![vec![cut_inner_global; n]; n],
                cut: vec![vec![cut_global; n]; n],
                set: vec![vec![false; n]; n],
                frame,
            },
            warnings,
        ))
    }

    /// The same style again (LAMMPS `settings` on an allocated style): new globals, and the
    /// type pairs already set take the new global cutoffs.
    pub(crate) fn reset_settings(&mut self, new: Lubricate) {
        let set = std::mem::take(&mut self.set);
        let (ci, c) = (new.cut_inner_global, new.cut_global);
        *self = Lubricate { set, ..new };
        let n = self.set.len();
        self.cut_inner = vec![vec![ci; n]; n];
        self.cut = vec![vec![c; n]; n];
    }

    /// LAMMPS `init_one`: a type pair not set takes the geometric mixture of the two types'
    /// own cutoffs (`mix_distance` with the default `pair_modify mix geometric`).
    pub(crate) fn init_one(&self, i: usize, j: usize) -> (f64, f64) {
        let (i, j) = (i.min(j), i.max(j));
        if self.set[i][j] {
            (self.cut_inner[i][j], self.cut[i][j])
        } else {
            (
                (self.cut_inner[i][i] * self.cut_inner[j][j]).sqrt(),
                (self.cut[i][i] * self.cut[j][j]).sqrt(),
            )
        }
    }

    /// The isotropic FLD resistances (R0, RT0) for radius `a` and volume fraction `phi`
    /// (`init_style`; RS0 only enters the stress under `fix deform`, which sable does not have).
    pub fn isotropic(&self, a: f64, phi: f64) -> (f64, f64) {
        let mu = self.mu;
        let phi = if self.flag_vf { phi } else { 0.0 };
        if !self.flaglog {
            (
                6.0 * PI * mu * a * (1.0 + 2.16 * phi),
                8.0 * PI * mu * a.powi(3),
            )
        } else {
            (
                6.0 * PI * mu * a * (1.0 + 2.725 * phi - 6.583 * phi * phi),
                8.0 * PI * mu * a.powi(3) * (1.0 + 0.749 * phi - 2.469 * phi * phi),
            )
        }
    }
}

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "lubricate",
        status: Status::Done,
        summary: "hydrodynamic lubrication in a viscous fluid (Ball-Melrose pair terms, FLD isotropic drag)",
        usage: "pair_style lubricate mu flaglog flagfld cutinner cutoff [flagHI flagVF] [fluid lab|FIXID]",
        notes: "`mu flaglog flagfld cutinner cutoff [flagHI flagVF]` as LAMMPS (COLLOID package), \
        forces and torques to 1e-13 of LAMMPS; units lj and si (`vxmu2f` = 1); no `fix deform` \
        streaming (sable has no fix deform); sable adds `fluid lab|FIXID` (the fluid at rest, or \
        moving with a `wall/gran` wall) and runs with granular walls, which LAMMPS refuses: see \
        docs/lubricate.md",
    },
    create: |a, ntypes| {
        let (l, w) = Lubricate::parse(a, ntypes)?;
        Ok((Box::new(l), w))
    },
};

impl PairStyle for Lubricate {
    fn style(&self) -> &str {
        "lubricate"
    }

    /// (LAMMPS `PairLubricate::settings`: the type pairs set take the new global cutoffs)
    fn settings(&mut self, a: &Args, ntypes: usize) -> Result<Option<Vec<String>>> {
        let (new, w) = Lubricate::parse(a, ntypes)?;
        self.reset_settings(new);
        Ok(Some(w))
    }

    /// `pair_coeff I J [cutinner cutoff]` (LAMMPS `PairLubricate::coeff`); `args` are the
    /// words after I J (and after the sub-style name in a hybrid).
    fn coeff_range(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        a: &Args,
    ) -> Result<usize> {
        let (ci, c) = match a.len() {
            0 => (self.cut_inner_global, self.cut_global),
            2 => (a.positive(0, "cutinner")?, a.positive(1, "cutoff")?),
            _ => {
                return Err(Diag::new(
                    "pair_coeff I J for lubricate takes no coefficient or two: cutinner cutoff",
                )
                .word(a.joined()))
            }
        };
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.cut_inner[i][j] = ci;
                self.cut[i][j] = c;
                self.set[i][j] = true;
                count += 1;
            }
        }
        Ok(count)
    }

    /// Grow the tables to `ntypes` (a pair style defined before the box).
    fn fit(&mut self, ntypes: usize) {
        let n = ntypes + 1;
        if self.set.len() < n {
            let (ci, c) = (self.cut_inner_global, self.cut_global);
            self.cut_inner = vec![vec![ci; n]; n];
            self.cut = vec![vec![c; n]; n];
            self.set = vec![vec![false; n]; n];
        }
    }

    fn is_set(&self, i: usize, j: usize) -> bool {
        self.set.get(i).and_then(|r| r.get(j)) == Some(&true)
    }

    fn unset(&mut self, i: usize, j: usize) {
        self.set[i][j] = false;
    }

    /// LAMMPS mixes the cutoffs of I J from I I and J J: those must be set.
    fn init(&self, ntypes: usize) -> Result<()> {
        if let Some(i) = (1..=ntypes).find(|&i| !self.is_set(i, i)) {
            return Err(Diag::new(format!(
                "not all pair coefficients are set: pair_coeff {i} {i} is missing"
            ))
            .help("add 'pair_coeff * *'"));
        }
        Ok(())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use crate::pair::PairStyle;
    use crate::pointers::Pointers;

    /// `pair_style lubricate` again (LAMMPS `PairLubricate::settings` on the existing style): the
    /// new globals, and the type pairs already set keep being set, with the new global cutoffs.
    #[test]
    fn the_same_style_again_keeps_the_type_pairs_with_the_new_cutoffs() {
        let deck = "units lj\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 2 b\n\
                    pair_style lubricate 1.0 1 1 1.05 1.5\npair_coeff 1 1 1.1 1.6\n\
                    pair_style lubricate 2.0 1 1 1.02 1.4\n";
        let (sim, r) = crate::run_deck_text("lub-again.in", deck);
        r.unwrap();
        let l = sim.lub().unwrap();
        assert_eq!(l.mu, 2.0);
        assert!(l.is_set(1, 1) && !l.is_set(1, 2) && !l.is_set(2, 2));
        assert_eq!((l.cut_inner[1][1], l.cut[1][1]), (1.02, 1.4));
    }

    /// LAMMPS's granular and lubricate pair styles refuse to run without ghost velocities
    /// (`comm_modify vel yes`); sable goes on and says so, for lubricate alone too.
    #[test]
    fn lubricate_alone_notes_the_ghost_velocities() {
        let deck = "units lj\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 1 b\n\
                    create_atoms 1 single 1 1 1\nset type 1 diameter 1.0\n\
                    pair_style lubricate 1.0 1 1 1.05 1.5\npair_coeff * *\nrun 0\n";
        let (sim, r) = crate::run_deck_text("lub-comm.in", deck);
        r.unwrap();
        let out = sim.out.capture.unwrap_or_default();
        assert!(out.contains("'comm_modify vel yes'"), "{out}");
    }
}
