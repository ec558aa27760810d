//! Pair styles (LAMMPS `Pair`, src/pair.h): the [`PairStyle`] trait, the table gathered from
//! each style's entry, and what they share.
//!
//! A pair style is one file: its struct, its `PairStyle` implementation (LAMMPS's `settings`,
//! `coeff`, `init`) and `pub const ENTRY: PairEntry` (name, status, summary, usage, notes,
//! constructor), listed once in [`ENTRIES`]. The engine asks a style for its capabilities, the
//! contact law it computes ([`PairStyle::granular`], whose kernels in [`gran`] and [`lanes`]
//! are generic over the law, as LIGGGHTS's `NormalModel<HOOKE>`) and its lubrication
//! ([`PairStyle::lubricate`]); a hybrid answers for its sub-styles.

pub mod gran_hertz_history;
pub mod gran_hooke;
pub mod gran_hooke_history;
pub mod hybrid;
pub mod lubricate;

// the contact laws, in the crate sable-engine
pub use sable_engine::physics::{gran, lanes, lubricate_lanes};

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::style::StyleInfo;
use indexmap::IndexMap;
use std::sync::OnceLock;

pub use gran::GranLaw;
pub use gran_hooke_history::GranPair;
pub use hybrid::Hybrid;
pub use lubricate::Lubricate;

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

/// Every pair style of sable, in the order of docs/commands.md.
const ENTRIES: &[&PairEntry] = &[
    &gran_hooke::ENTRY,
    &gran_hooke_history::ENTRY,
    &gran_hertz_history::ENTRY,
    &lubricate::ENTRY,
    &hybrid::ENTRY,
    &hybrid::ENTRY_OVERLAY,
];

/// The pair styles by name, gathered from the entries of their files.
pub fn styles() -> &'static IndexMap<&'static str, &'static PairEntry> {
    static T: OnceLock<IndexMap<&'static str, &'static PairEntry>> = OnceLock::new();
    T.get_or_init(|| ENTRIES.iter().map(|e| (e.info.name, *e)).collect())
}

/// A pair style (LAMMPS `Pair`). The methods without a default are the ones every style has;
/// the capabilities default to "not this kind".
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
        let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, ntypes)?;
        let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, ntypes)?;
        self.fit(ntypes);
        if self.coeff_range(ilo, ihi, jlo, jhi, &a.from(2))? == 0 {
            return Err(Diag::new("these type ranges select no pair I <= J").word(a.joined()));
        }
        Ok(())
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

    /// The granular contact law this style computes, alone or as a hybrid's sub-style (the
    /// walls of `fix wall/gran` take it in its 2013 form).
    fn granular(&self) -> Option<&GranPair> {
        None
    }

    /// The lubrication this style computes, alone or as a hybrid's sub-style.
    fn lubricate(&self) -> Option<&Lubricate> {
        None
    }

    /// The sub-styles, for a hybrid.
    fn hybrid(&self) -> Option<&Hybrid> {
        None
    }
}

/// The table entry of a style name, or an error that says whether LAMMPS has it.
pub fn entry_of(name: &str) -> Result<&'static PairEntry> {
    match styles().get(name) {
        Some(s) => Ok(s),
        None => {
            if NOT_YET.contains(&name) {
                return Err(Diag::new("sable does not support this pair style yet")
                    .word(name)
                    .help("see docs/commands.md for what is supported"));
            }
            let mut d = Diag::new(format!(
                "unknown pair style: expected one of {}",
                styles().keys().copied().collect::<Vec<_>>().join(", ")
            ))
            .word(name);
            if let Some(h) = crate::error::did_you_mean(name, styles().keys().copied()) {
                d = d.help(h);
            }
            Err(d)
        }
    }
}

/// `pair_style NAME ...`: the new style (LAMMPS `Force::create_pair` and `settings`).
pub fn create(a: &Args, ntypes: usize) -> Result<Created> {
    let name = a.word(0, "a pair style")?;
    (entry_of(name)?.create)(&a.from(1), ntypes)
}

/// A per-type-pair table of `pair_coeff`'s flags (LAMMPS `setflag`), 1-based, upper triangle.
pub(crate) fn flags(ntypes: usize) -> Vec<Vec<bool>> {
    vec![vec![false; ntypes + 1]; ntypes + 1]
}

/// Pair styles LAMMPS has that sable does not implement yet (for a clear message).
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "adp",
    "agni",
    "aip/water/2dm",
    "airebo",
    "airebo/morse",
    "amoeba",
    "atm",
    "awpmd/cut",
    "beck",
    "body/nparticle",
    "body/rounded/polygon",
    "body/rounded/polyhedron",
    "bop",
    "born",
    "born/coul/dsf",
    "born/coul/dsf/cs",
    "born/coul/long",
    "born/coul/long/cs",
    "born/coul/msm",
    "born/coul/wolf",
    "born/coul/wolf/cs",
    "born/gauss",
    "bpm/spring",
    "brownian",
    "brownian/poly",
    "buck",
    "buck/coul/cut",
    "buck/coul/long",
    "buck/coul/long/cs",
    "buck/coul/msm",
    "buck/long/coul/long",
    "buck/mdf",
    "buck6d/coul/gauss/dsf",
    "buck6d/coul/gauss/long",
    "colloid",
    "comb",
    "comb3",
    "cosine/squared",
    "coul/ctip",
    "coul/cut",
    "coul/cut/dielectric",
    "coul/cut/global",
    "coul/cut/soft",
    "coul/debye",
    "coul/diel",
    "coul/dsf",
    "coul/exclude",
    "coul/long",
    "coul/long/cs",
    "coul/long/dielectric",
    "coul/long/soft",
    "coul/msm",
    "coul/shield",
    "coul/slater/cut",
    "coul/slater/long",
    "coul/streitz",
    "coul/tt",
    "coul/wolf",
    "coul/wolf/cs",
    "dispersion/d3",
    "dpd",
    "dpd/coul/slater/long",
    "dpd/ext",
    "dpd/ext/tstat",
    "dpd/fdt",
    "dpd/fdt/energy",
    "dpd/tstat",
    "drip",
    "dsmc",
    "e3b",
    "eam",
    "eam/alloy",
    "eam/cd",
    "eam/cd/old",
    "eam/fs",
    "eam/he",
    "edip",
    "edip/multi",
    "edpd",
    "eff/cut",
    "eim",
    "exp6/rx",
    "extep",
    "gauss",
    "gauss/cut",
    "gayberne",
    "granular",
    "gw",
    "gw/zbl",
    "harmonic/cut",
    "hbond/dreiding/lj",
    "hbond/dreiding/lj/angleoffset",
    "hbond/dreiding/morse",
    "hbond/dreiding/morse/angleoffset",
    "hdnnp",
    "hippo",
    "hybrid/molecular",
    "hybrid/scaled",
    "ilp/graphene/hbn",
    "ilp/tmd",
    "kim",
    "kolmogorov/crespi/full",
    "kolmogorov/crespi/z",
    "lcbop",
    "lebedeva/z",
    "lennard/mdf",
    "lepton",
    "lepton/coul",
    "lepton/sphere",
    "line/lj",
    "list",
    "lj/charmm/coul/charmm",
    "lj/charmm/coul/charmm/implicit",
    "lj/charmm/coul/long",
    "lj/charmm/coul/long/soft",
    "lj/charmm/coul/msm",
    "lj/charmmfsw/coul/charmmfsh",
    "lj/charmmfsw/coul/long",
    "lj/class2",
    "lj/class2/coul/cut",
    "lj/class2/coul/cut/soft",
    "lj/class2/coul/long",
    "lj/class2/coul/long/cs",
    "lj/class2/coul/long/soft",
    "lj/class2/soft",
    "lj/cubic",
    "lj/cut",
    "lj/cut/coul/cut",
    "lj/cut/coul/cut/dielectric",
    "lj/cut/coul/cut/soft",
    "lj/cut/coul/debye",
    "lj/cut/coul/debye/dielectric",
    "lj/cut/coul/dsf",
    "lj/cut/coul/long",
    "lj/cut/coul/long/cs",
    "lj/cut/coul/long/dielectric",
    "lj/cut/coul/long/soft",
    "lj/cut/coul/msm",
    "lj/cut/coul/msm/dielectric",
    "lj/cut/coul/wolf",
    "lj/cut/dipole/cut",
    "lj/cut/dipole/long",
    "lj/cut/dipole/sf",
    "lj/cut/soft",
    "lj/cut/sphere",
    "lj/cut/thole/long",
    "lj/cut/tip4p/cut",
    "lj/cut/tip4p/long",
    "lj/cut/tip4p/long/soft",
    "lj/expand",
    "lj/expand/coul/long",
    "lj/expand/sphere",
    "lj/gromacs",
    "lj/gromacs/coul/gromacs",
    "lj/long/coul/long",
    "lj/long/coul/long/dielectric",
    "lj/long/dipole/long",
    "lj/long/tip4p/long",
    "lj/mdf",
    "lj/pirani",
    "lj/relres",
    "lj/sdk",
    "lj/sdk/coul/long",
    "lj/sdk/coul/msm",
    "lj/sf",
    "lj/sf/dipole/sf",
    "lj/smooth",
    "lj/smooth/linear",
    "lj/spica",
    "lj/spica/coul/long",
    "lj/spica/coul/msm",
    "lj/switch3/coulgauss/long",
    "lj96/cut",
    "local/density",
    "lubricate/poly",
    "lubricateU",
    "lubricateU/poly",
    "mdpd",
    "mdpd/rhosum",
    "meam",
    "meam/c",
    "meam/ms",
    "meam/spline",
    "meam/sw/spline",
    "mesocnt",
    "mesocnt/viscous",
    "mgpt",
    "mie/cut",
    "mliap",
    "mm3/switch3/coulgauss/long",
    "momb",
    "morse",
    "morse/smooth/linear",
    "morse/soft",
    "multi/lucy",
    "multi/lucy/rx",
    "nb3b/harmonic",
    "nb3b/screened",
    "nm/cut",
    "nm/cut/coul/cut",
    "nm/cut/coul/long",
    "nm/cut/split",
    "none",
    "oxdna/coaxstk",
    "oxdna/excv",
    "oxdna/hbond",
    "oxdna/stk",
    "oxdna/xstk",
    "oxdna2/coaxstk",
    "oxdna2/dh",
    "oxdna2/excv",
    "oxdna2/hbond",
    "oxdna2/stk",
    "oxdna2/xstk",
    "oxrna2/coaxstk",
    "oxrna2/dh",
    "oxrna2/excv",
    "oxrna2/hbond",
    "oxrna2/stk",
    "oxrna2/xstk",
    "pace",
    "pace/extrapolation",
    "pedone",
    "peri/eps",
    "peri/lps",
    "peri/pmb",
    "peri/ves",
    "pod",
    "polymorphic",
    "python",
    "quip",
    "rann",
    "reaxff",
    "rebo",
    "rebomos",
    "resquared",
    "rheo",
    "rheo/solid",
    "saip/metal",
    "sdpd/taitwater/isothermal",
    "smatb",
    "smatb/single",
    "smd/hertz",
    "smd/tlsph",
    "smd/tri_surface",
    "smd/ulsph",
    "smtbq",
    "snap",
    "soft",
    "sph/heatconduction",
    "sph/idealgas",
    "sph/lj",
    "sph/rhosum",
    "sph/taitwater",
    "sph/taitwater/morris",
    "spin/dipole/cut",
    "spin/dipole/long",
    "spin/dmi",
    "spin/exchange",
    "spin/exchange/biquadratic",
    "spin/magelec",
    "spin/neel",
    "srp",
    "srp/react",
    "sw",
    "sw/angle/table",
    "sw/mod",
    "table",
    "table/rx",
    "tdpd",
    "tersoff",
    "tersoff/mod",
    "tersoff/mod/c",
    "tersoff/table",
    "tersoff/zbl",
    "thole",
    "threebody/table",
    "tip4p/cut",
    "tip4p/long",
    "tip4p/long/soft",
    "tracker",
    "tri/lj",
    "uf3",
    "ufm",
    "vashishta",
    "vashishta/table",
    "wf/cut",
    "ylz",
    "yukawa",
    "yukawa/colloid",
    "zbl",
    "zero",
];

/// LAMMPS `utils::bounds` for atom types: `3`, `*`, `2*`, `*4`, `2*4`.
pub fn type_bounds(s: &str, ntypes: usize) -> Result<(usize, usize)> {
    let bad = || {
        Diag::new(format!(
            "expected an atom type or a range (*, n*, *n, m*n) within 1..{ntypes}"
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
