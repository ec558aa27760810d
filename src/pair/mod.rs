//! Pair styles (LAMMPS `Pair`, src/pair.h): the [`PairStyle`] trait, the table gathered from
//! each style's entry, and what they share.
//!
//! A pair style is one file: its struct, its `PairStyle` implementation (LAMMPS's `settings`,
//! `coeff`, `init`) and `pub const ENTRY: PairEntry` (name, status, summary, usage, notes,
//! constructor), listed once in [`table::ENTRIES`]. The run asks the style for what it computes
//! by type ([`find`]): the contact law of a [`gran_hooke_history::GranPair`], whose kernels in
//! [`gran`] and [`lanes`] are generic over the law (as LIGGGHTS's `NormalModel<HOOKE>`), the
//! lubrication of a [`lubricate::Lubricate`]; a hybrid answers for its sub-styles.

pub mod gran_hertz_history;
pub mod gran_hooke;
pub mod gran_hooke_history;
pub mod granular;
pub mod hybrid;
pub mod lubricate;
pub mod table;

// the contact laws, in the crate sable-engine
pub use sable_engine::physics::{gran, lanes, lubricate_lanes};

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::style::StyleInfo;

pub use gran::GranLaw;

/// The table entry of a pair style, next to its code in the style's file (LAMMPS's
/// `PairStyle(name, class)` macro).
pub struct PairEntry {
    pub info: StyleInfo,
    /// LAMMPS `Force::new_pair` then `Pair::settings`: the words after the style name (for a
    /// hybrid, its sub-styles and their words). Returns the style and LAMMPS's warnings.
    pub create: fn(&Args, usize) -> Result<Created>,
}

/// A new pair style and the warnings its settings gave.
pub type Created = (Box<dyn PairStyle>, Vec<String>);

/// A pair style (LAMMPS `Pair`). The methods without a default are the ones every style has;
/// by default a repeated `pair_style` makes the style anew (`settings`), `pair_coeff I J args`
/// takes the type ranges to [`PairStyle::coeff_range`], and a style has no sub-styles.
pub trait PairStyle: std::fmt::Debug + Send + Sync {
    /// The style's name as LAMMPS prints it (`gran/hooke/history`, `hybrid/overlay`).
    fn style(&self) -> &str;

    /// `pair_style` of this same style again (LAMMPS calls `settings` on the existing style):
    /// the new settings, the coefficients kept. `Ok(None)`: this style is made anew instead.
    fn settings(&mut self, _a: &Args, _ntypes: usize) -> Result<Option<Vec<String>>> {
        Ok(None)
    }

    /// `pair_coeff I J ...` (LAMMPS `Pair::coeff`): `a` is every word after `pair_coeff`.
    fn coeff(&mut self, a: &Args, ntypes: usize) -> Result<()> {
        coeff_types(self, a, ntypes)
    }

    /// The coefficients `rest` (the words after I J, and after the sub-style's name in a
    /// hybrid) for the type pairs `ilo..=ihi` x `jlo..=jhi` with I <= J. Returns how many
    /// pairs were set.
    fn coeff_range(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        rest: &Args,
    ) -> Result<usize>;

    /// Whether `pair_coeff` set the type pair `i <= j` (LAMMPS `setflag`).
    fn is_set(&self, i: usize, j: usize) -> bool;

    /// Clear the type pair `i <= j` (a plain hybrid gives it to another sub-style).
    fn unset(&mut self, i: usize, j: usize);

    /// Grow the per-type tables to `ntypes` (a pair style defined before the box).
    fn fit(&mut self, ntypes: usize);

    /// LAMMPS `Pair::init`: the checks before a run (every type pair has coefficients).
    fn init(&self, ntypes: usize) -> Result<()>;

    /// The style as its own type, for [`find`].
    fn as_any(&self) -> &dyn std::any::Any;

    /// The sub-styles of a hybrid, in order (none for the others).
    fn subs(&self) -> &[Box<dyn PairStyle>] {
        &[]
    }
}

/// `pair_coeff I J rest`: the type ranges `I J` (LAMMPS `utils::bounds`) given to the style's
/// [`PairStyle::coeff_range`] with the words after them; an error when they select no pair.
pub(crate) fn coeff_types<P: PairStyle + ?Sized>(p: &mut P, a: &Args, ntypes: usize) -> Result<()> {
    let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, ntypes)?;
    let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, ntypes)?;
    p.fit(ntypes);
    if p.coeff_range(ilo, ihi, jlo, jhi, &a.from(2))? == 0 {
        return Err(Diag::new("these type ranges select no pair I <= J").word(a.joined()));
    }
    Ok(())
}

/// The style of type `T` in `p`: `p` itself, or a hybrid's first sub-style of that type. How
/// the engine and the other styles ask for a capability (the granular contact law the walls
/// and the force pass take, the lubrication) without this module naming a style.
pub fn find<T: 'static>(p: &dyn PairStyle) -> Option<&T> {
    p.as_any()
        .downcast_ref::<T>()
        .or_else(|| p.subs().iter().find_map(|s| find::<T>(s.as_ref())))
}

/// A per-type-pair table of `pair_coeff`'s flags (LAMMPS `setflag`), 1-based, upper triangle.
pub(crate) fn flags(ntypes: usize) -> Vec<Vec<bool>> {
    vec![vec![false; ntypes + 1]; ntypes + 1]
}

/// LAMMPS `utils::bounds` for atom types: `3`, `*`, `2*`, `*4`, `2*4`.
pub fn type_bounds(s: &str, ntypes: usize) -> Result<(usize, usize)> {
    let bad = || {
        let lammps = if s.contains(':') {
            format!(" (LAMMPS: Invalid range string: {s})")
        } else {
            String::new()
        };
        Diag::new(format!(
            "expected an atom type or a range (*, n*, *n, m*n) within 1..{ntypes}{lammps}"
        ))
        .word(s)
    };
    let parse = |t: &str| t.parse::<usize>().map_err(|_| bad());
    let (lo, hi) = if let Some((a, b)) = s.split_once('*') {
        let lo = if a.is_empty() { 1 } else { parse(a)? };
        let hi = if b.is_empty() { ntypes } else { parse(b)? };
        (lo, hi)
    } else {
        let v = parse(s)?;
        (v, v)
    };
    if lo < 1 || hi > ntypes || lo > hi {
        return Err(bad());
    }
    Ok((lo, hi))
}
