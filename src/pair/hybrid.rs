//! `pair_style hybrid` and `hybrid/overlay` (LAMMPS `PairHybrid`, `PairHybridOverlay`): several
//! sub-styles, each computed over the type pairs `pair_coeff` gives it, in the order written.
//! With plain `hybrid` a type pair has one sub-style; with `hybrid/overlay` the sub-styles add.
//! sable takes one granular sub-style and lubricate at most once (the engine computes the
//! granular law, then lubrication: the order of sub-styles LAMMPS's decks write).

use super::{
    find,
    gran_hooke_history::GranPair,
    lubricate::{self, Lubricate},
    table::{entry_of, styles, NOT_YET},
    type_bounds, Created, GranLaw, PairEntry, PairStyle,
};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::style::{Status, StyleInfo};

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "hybrid",
        status: Status::Done,
        summary: "several pair styles, each type pair assigned one of them by pair_coeff",
        usage: "pair_style hybrid STYLE1 ARGS1 STYLE2 ARGS2 ...",
        notes: "sub-styles as above; each type pair one style",
    },
    create: |a, ntypes| Hybrid::create(false, a, ntypes),
};

pub const ENTRY_OVERLAY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "hybrid/overlay",
        status: Status::Done,
        summary: "several pair styles added on the type pairs pair_coeff assigns them",
        usage: "pair_style hybrid/overlay STYLE1 ARGS1 STYLE2 ARGS2 ...",
        notes: "sub-styles as above, added in the order written",
    },
    create: |a, ntypes| Hybrid::create(true, a, ntypes),
};

/// The sub-styles in the order written (LAMMPS computes them in this order).
#[derive(Debug)]
pub struct Hybrid {
    pub overlay: bool,
    pub(crate) subs: Vec<Box<dyn PairStyle>>,
}

impl Hybrid {
    /// The style's name.
    pub fn name(&self) -> &'static str {
        if self.overlay {
            "hybrid/overlay"
        } else {
            "hybrid"
        }
    }

    /// The sub-styles' names, in order.
    pub fn sub_names(&self) -> Vec<&str> {
        self.subs.iter().map(|s| s.style()).collect()
    }

    /// LAMMPS `PairHybrid::settings`: a word that names a pair style starts the next
    /// sub-style's arguments. `a`: the words after `hybrid`.
    fn create(overlay: bool, a: &Args, ntypes: usize) -> Result<Created> {
        let name = if overlay { "hybrid/overlay" } else { "hybrid" };
        // sub-styles start at the words that name a pair style
        let starts: Vec<usize> = (0..a.len())
            .filter(|&k| {
                let w = a.get(k).unwrap_or("");
                styles().contains_key(w) || NOT_YET.contains(&w)
            })
            .collect();
        if starts.first() != Some(&0) {
            return Err(Diag::new(format!(
                "pair_style {name}: expected the sub-styles and their arguments ({})",
                "gran/hooke/history Kn ... lubricate mu ..."
            ))
            .word(a.get(0).unwrap_or("(nothing)").to_string()));
        }
        let mut h = Hybrid {
            overlay,
            subs: Vec::new(),
        };
        let mut warnings = Vec::new();
        for (m, &k) in starts.iter().enumerate() {
            let end = starts.get(m + 1).copied().unwrap_or(a.len());
            let sub = a.slice(k, end);
            let sname = sub.word(0, "a pair style")?;
            let entry = entry_of(sname)?;
            // what sable's force passes take, checked before the sub-style's own words are
            if std::ptr::eq(entry, &ENTRY) || std::ptr::eq(entry, &ENTRY_OVERLAY) {
                return Err(Diag::new("a hybrid pair style cannot hold another hybrid").word(sname));
            }
            let has = |t: fn(&dyn PairStyle) -> bool| h.subs.iter().any(|o| t(o.as_ref()));
            if GranLaw::of_style(sname).is_some() && has(|p| find::<GranPair>(p).is_some()) {
                return Err(Diag::new("sable takes one granular sub-style in a hybrid").word(sname));
            }
            if std::ptr::eq(entry, &lubricate::ENTRY) && has(|p| find::<Lubricate>(p).is_some()) {
                return Err(Diag::new("sable takes lubricate once in a hybrid").word(sname));
            }
            let (s, w) = (entry.create)(&sub.from(1), ntypes)?;
            warnings.extend(w);
            h.subs.push(s);
        }
        Ok((Box::new(h), warnings))
    }
}

impl PairStyle for Hybrid {
    fn style(&self) -> &str {
        self.name()
    }

    /// `pair_coeff I J STYLE [args]` (LAMMPS `PairHybrid::coeff`): with plain `hybrid` the type
    /// pair is assigned to this sub-style alone, with `hybrid/overlay` it is added to those it
    /// has; `none` clears it.
    fn coeff(&mut self, a: &Args, ntypes: usize) -> Result<()> {
        let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, ntypes)?;
        let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, ntypes)?;
        let names = self.sub_names().join(", ");
        let style = a.word(
            2,
            &format!(
                "the sub-style of pair_style {}: one of {names}, or none",
                self.name()
            ),
        )?;
        let chosen = self.subs.iter().position(|s| s.style() == style);
        if style != "none" && chosen.is_none() {
            return Err(Diag::new(format!(
                "expected a sub-style of pair_style {}: one of {names}, or none",
                self.name()
            ))
            .word(style));
        }
        let rest = a.from(3);
        // the sub-style's own checks first, then the hybrid bookkeeping
        for s in self.subs.iter_mut() {
            s.fit(ntypes);
        }
        match chosen {
            Some(k) => {
                if self.subs[k].coeff_range(ilo, ihi, jlo, jhi, &rest)? == 0 {
                    return Err(
                        Diag::new("these type ranges select no pair I <= J").word(a.joined())
                    );
                }
            }
            None => rest.count(0, 0, "nothing after none")?,
        }
        if !self.overlay || chosen.is_none() {
            for (k, s) in self.subs.iter_mut().enumerate() {
                if Some(k) == chosen {
                    continue;
                }
                for i in ilo..=ihi {
                    for j in jlo.max(i)..=jhi {
                        s.unset(i, j);
                    }
                }
            }
        }
        Ok(())
    }

    /// Never called: a hybrid is no hybrid's sub-style ([`Hybrid::create`] refuses it), and its
    /// own `pair_coeff` goes through [`PairStyle::coeff`] above.
    fn coeff_range(
        &mut self,
        _ilo: usize,
        _ihi: usize,
        _jlo: usize,
        _jhi: usize,
        _rest: &Args,
    ) -> Result<usize> {
        unreachable!("a hybrid pair style is never a sub-style")
    }

    /// A type pair is set when one of the sub-styles has it.
    fn is_set(&self, i: usize, j: usize) -> bool {
        self.subs.iter().any(|s| s.is_set(i, j))
    }

    fn unset(&mut self, i: usize, j: usize) {
        for s in self.subs.iter_mut() {
            s.unset(i, j);
        }
    }

    fn fit(&mut self, ntypes: usize) {
        for s in self.subs.iter_mut() {
            s.fit(ntypes);
        }
    }

    /// Every type pair has a sub-style (LAMMPS `Pair::init`, "All pair coeffs are not set"),
    /// and every sub-style is used ("Pair hybrid sub-style ... is not used").
    fn init(&self, ntypes: usize) -> Result<()> {
        let nt = ntypes;
        for i in 1..=nt {
            for j in i..=nt {
                if !self.is_set(i, j) {
                    return Err(Diag::new(format!(
                        "not all pair coefficients are set: type pair {i} {j} has no sub-style of pair_style {}",
                        self.name()
                    ))
                    .help(format!("add 'pair_coeff {i} {j} STYLE' or 'pair_coeff {i} {j} none'")));
                }
            }
        }
        for sub in &self.subs {
            let used = (1..=nt).any(|i| (i..=nt).any(|j| sub.is_set(i, j)));
            if !used {
                return Err(Diag::new(format!(
                    "pair hybrid sub-style {} is not used: no pair_coeff assigns it a type pair{}",
                    sub.style(),
                    if self.overlay {
                        ""
                    } else {
                        " (with plain hybrid, a later pair_coeff on the same types replaces it: hybrid/overlay adds the styles)"
                    }
                ))
                .word(sub.style().to_string()));
            }
        }
        Ok(())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn subs(&self) -> &[Box<dyn PairStyle>] {
        &self.subs
    }
}

#[cfg(test)]
mod tests {
    use crate::pair::PairStyle;
    use crate::pointers::Pointers;

    const BOX: &str = "units lj\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 3 b\n";
    const SUBS: &str = "gran/hooke/history 2000 NULL 50 NULL 0.5 1 lubricate 1 1 1 1.05 1.5";

    /// type pairs (I, J), I <= J
    type Pairs = Vec<(usize, usize)>;

    /// The type pairs each sub-style has after the `pair_coeff` lines, as LAMMPS's
    /// `PairHybrid::coeff` assigns them (worked out by hand from its rules: plain hybrid gives a
    /// pair to one sub-style, overlay adds, `none` clears).
    fn assigned(style: &str, coeffs: &str) -> (Pairs, Pairs) {
        let deck = format!("{BOX}pair_style {style} {SUBS}\n{coeffs}");
        let (sim, r) = crate::run_deck_text("hybrid.in", &deck);
        r.unwrap();
        let pairs = |s: &dyn PairStyle| {
            let mut v = Vec::new();
            for i in 1..=3 {
                for j in i..=3 {
                    if s.is_set(i, j) {
                        v.push((i, j));
                    }
                }
            }
            v
        };
        (
            pairs(sim.gran().unwrap()),
            pairs(sim.lub().unwrap() as &dyn PairStyle),
        )
    }

    #[test]
    fn plain_hybrid_gives_each_type_pair_one_sub_style() {
        let (g, l) = assigned(
            "hybrid",
            "pair_coeff * * gran/hooke/history\npair_coeff 1 2 lubricate\npair_coeff 3 3 none\n",
        );
        assert_eq!(g, vec![(1, 1), (1, 3), (2, 2), (2, 3)]);
        assert_eq!(l, vec![(1, 2)]);
    }

    #[test]
    fn overlay_adds_and_none_clears() {
        let (g, l) = assigned(
            "hybrid/overlay",
            "pair_coeff * * gran/hooke/history\npair_coeff 1 2* lubricate\npair_coeff 3 3 none\n",
        );
        assert_eq!(g, vec![(1, 1), (1, 2), (1, 3), (2, 2), (2, 3)]);
        assert_eq!(l, vec![(1, 2), (1, 3)]);
    }

    #[test]
    fn a_run_needs_every_sub_style_used() {
        let deck =
            format!("{BOX}pair_style hybrid {SUBS}\npair_coeff * * gran/hooke/history\nrun 0\n");
        let (_, r) = crate::run_deck_text("hybrid.in", &deck);
        let e = r.unwrap_err();
        assert!(
            e.message.contains("sub-style lubricate is not used"),
            "{}",
            e.message
        );
    }
}
