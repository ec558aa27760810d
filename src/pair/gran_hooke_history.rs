//! `pair_style gran/hooke/history` (LAMMPS `PairGranHookeHistory`): Hookean contacts with a
//! tangential spring carried per contact (the Cundall-Strack shear history). Its struct,
//! [`GranPair`], is shared by `gran/hooke` and `gran/hertz/history`, as LAMMPS's two classes
//! derive from this one; the contact mathematics is in [`super::gran`].

use super::gran::{GranLaw, GranParams};
use super::{flags, Created, PairEntry, PairStyle};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::style::{Status, StyleInfo};

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "gran/hooke/history",
        status: Status::Done,
        summary: "Hookean contact with tangential shear history (Cundall-Strack spring)",
        usage: "pair_style gran/hooke/history Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]",
        notes: "shear history per contact, carried across neighbor rebuilds by atom ids",
    },
    create: |a, ntypes| GranPair::create(GranLaw::HookeHistory, a, ntypes),
};

/// The six numbers `Kn Kt gamma_n gamma_t xmu dampflag` shared by the granular pair styles
/// and by `fix wall/gran` in its 2013 form and its named 2025 forms (LAMMPS
/// `PairGranHookeHistory::settings`, `GranularModel::define_classic_model`): Kt NULL is
/// `Kn*2/7` (in that order of operations), gamma_t NULL is `gamma_n/2`, dampflag 0 sets
/// gamma_t to 0 whatever was given. `limit_damping` is left off for the caller to set.
pub fn parse_params(a: &Args) -> Result<GranParams> {
    let kn = a.non_negative(0, "Kn (normal stiffness)")?;
    let kt = a.f64_or_null(1, "Kt (tangential stiffness) or NULL")?;
    let gamman = a.non_negative(2, "gamma_n (normal damping)")?;
    let gammat = a.f64_or_null(3, "gamma_t (tangential damping) or NULL")?;
    let xmu = a.non_negative(4, "xmu (friction coefficient)")?;
    if xmu > 10000.0 {
        return Err(Diag::new("expected xmu <= 10000").word(a.w[4].text.clone()));
    }
    let dampflag = a.int(5, "dampflag (0 or 1)")?;
    if !(0..=1).contains(&dampflag) {
        return Err(Diag::new("expected dampflag 0 or 1").word(a.w[5].text.clone()));
    }
    let kt = kt.unwrap_or((kn * 2.0) / 7.0);
    let gammat = if dampflag == 0 {
        0.0
    } else {
        gammat.unwrap_or(0.5 * gamman)
    };
    if kt < 0.0 || gammat < 0.0 {
        return Err(Diag::new("expected Kt >= 0 and gamma_t >= 0")
            .word(format!("{} {}", a.w[1].text, a.w[3].text)));
    }
    Ok(GranParams {
        kn,
        kt,
        gamman,
        gammat,
        xmu,
        dampflag: dampflag as i32,
        limit_damping: false,
    })
}

/// A granular pair style: its law, its coefficients, and the type pairs `pair_coeff` set.
#[derive(Clone, Debug, PartialEq)]
pub struct GranPair {
    /// the style name as written (`gran/hooke/history`)
    pub style: String,
    pub law: GranLaw,
    pub p: GranParams,
    /// `pair_coeff` set for type pair (i, j), 1-based, upper triangle
    pub coeff_set: Vec<Vec<bool>>,
}

impl GranPair {
    /// `pair_style gran/* Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`
    /// (LAMMPS `PairGranHookeHistory::settings`): Kt NULL means 2/7 Kn, gamma_t NULL means
    /// gamma_n/2, dampflag 0 turns tangential damping off whatever gamma_t says. `a`: the words
    /// after the style name.
    pub fn parse(law: GranLaw, a: &Args, ntypes: usize) -> Result<GranPair> {
        let style = law.style();
        a.count(
            6,
            7,
            &format!("{style} Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]"),
        )?;
        let mut p = parse_params(a)?;
        p.limit_damping = match a.get(6) {
            None => false,
            Some("limit_damping") => true,
            Some(_) => return Err(a.unknown_keyword(6, &["limit_damping"])),
        };
        Ok(GranPair {
            style: style.to_string(),
            law,
            p,
            coeff_set: flags(ntypes),
        })
    }

    /// The constructor of the three granular entries.
    pub(crate) fn create(law: GranLaw, a: &Args, ntypes: usize) -> Result<Created> {
        Ok((Box::new(GranPair::parse(law, a, ntypes)?), Vec::new()))
    }

    /// Every type pair has coefficients (LAMMPS: "All pair coeffs are not set").
    pub fn all_set(&self, ntypes: usize) -> bool {
        (1..=ntypes).all(|i| (i..=ntypes).all(|j| self.is_set(i, j)))
    }
}

impl PairStyle for GranPair {
    fn style(&self) -> &str {
        &self.style
    }

    /// The same style again re-reads the settings and keeps the coefficients and the contact
    /// history (the 2013 vibration deck does this after read_restart).
    fn settings(&mut self, a: &Args, ntypes: usize) -> Result<Option<Vec<String>>> {
        let n = GranPair::parse(self.law, a, ntypes)?;
        self.p = n.p;
        Ok(Some(Vec::new()))
    }

    /// `pair_coeff I J`: no coefficients, only the type pairs (`*`, `n*`, `*n`, `m*n` ranges as
    /// LAMMPS's `utils::bounds`).
    fn coeff(&mut self, a: &Args, ntypes: usize) -> Result<()> {
        a.count(2, 2, "I J (granular styles take no per-type coefficients)")?;
        super::coeff_types(self, a, ntypes)
    }

    fn coeff_range(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        rest: &Args,
    ) -> Result<usize> {
        rest.count(0, 0, "nothing after the granular sub-style's name")?;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.coeff_set[i][j] = true;
                count += 1;
            }
        }
        Ok(count)
    }

    fn is_set(&self, i: usize, j: usize) -> bool {
        self.coeff_set.get(i).and_then(|r| r.get(j)) == Some(&true)
    }

    fn unset(&mut self, i: usize, j: usize) {
        self.coeff_set[i][j] = false;
    }

    fn fit(&mut self, ntypes: usize) {
        if self.coeff_set.len() < ntypes + 1 {
            self.coeff_set = flags(ntypes);
        }
    }

    fn init(&self, ntypes: usize) -> Result<()> {
        if !self.all_set(ntypes) {
            return Err(Diag::new(
                "not all pair coefficients are set: add 'pair_coeff * *'",
            ));
        }
        Ok(())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use crate::pointers::Pointers;
    const BOX: &str = "units lj\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 3 b\n";

    /// A `pair_style` of the same granular style again re-reads the settings and keeps the
    /// coefficients (LAMMPS `Input::pair_style` calls `settings` on the existing style).
    #[test]
    fn the_same_style_again_keeps_the_coefficients() {
        let deck = format!(
            "{BOX}pair_style gran/hooke/history 2000 NULL 50 NULL 0.5 1\npair_coeff * *\n\
             pair_style gran/hooke/history 3000 NULL 50 NULL 0.5 1\n"
        );
        let (sim, r) = crate::run_deck_text("again.in", &deck);
        r.unwrap();
        let g = sim.gran().unwrap();
        assert_eq!(g.p.kn, 3000.0);
        // Kt NULL: 2/7 of the new Kn
        assert_eq!(g.p.kt, 3000.0 * 2.0 / 7.0);
        assert!(g.all_set(3));
    }

    /// Another style replaces it, and its coefficients go with it ("All pair coeffs are not
    /// set" at the run).
    #[test]
    fn another_style_drops_the_coefficients() {
        let deck = format!(
            "{BOX}pair_style gran/hooke/history 2000 NULL 50 NULL 0.5 1\npair_coeff * *\n\
             pair_style gran/hertz/history 3000 NULL 50 NULL 0.5 1\n"
        );
        let (sim, r) = crate::run_deck_text("another.in", &deck);
        r.unwrap();
        let g = sim.gran().unwrap();
        assert_eq!(g.style, "gran/hertz/history");
        assert!(!g.all_set(3));
    }
}
