//! `pair_style` and `pair_coeff`: the style table and the granular pair styles' settings.

pub mod gran;
pub mod lanes;
pub mod lubricate;
pub mod lubricate_lanes;

use crate::error::{Diag, Result};
use crate::input::args::Args;
use gran::GranParams;
use indexmap::IndexMap;
use std::sync::OnceLock;

pub use gran::GranLaw;

#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    /// the style name as written (`gran/hooke/history`)
    pub style: String,
    pub law: GranLaw,
    pub p: GranParams,
    /// `pair_coeff` set for type pair (i, j), 1-based, upper triangle
    pub coeff_set: Vec<Vec<bool>>,
}

/// What a pair style is: a granular contact law, lubrication, or a hybrid of sub-styles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairKind {
    Gran(GranLaw),
    Lubricate,
    /// `hybrid` (each type pair takes one sub-style) or `hybrid/overlay` (the sub-styles add)
    Hybrid {
        overlay: bool,
    },
}

pub struct PairSpec {
    pub name: &'static str,
    pub kind: PairKind,
    pub summary: &'static str,
}

/// Every pair style sable implements. Other LAMMPS pair styles give "not supported yet".
pub fn styles() -> &'static IndexMap<&'static str, PairSpec> {
    static T: OnceLock<IndexMap<&'static str, PairSpec>> = OnceLock::new();
    T.get_or_init(|| {
        let mut m = IndexMap::new();
        for s in [
            PairSpec {
                name: "gran/hooke",
                kind: PairKind::Gran(GranLaw::Hooke),
                summary: "Hookean contact, tangential damping only (no shear history)",
            },
            PairSpec {
                name: "gran/hooke/history",
                kind: PairKind::Gran(GranLaw::HookeHistory),
                summary: "Hookean contact with tangential shear history (Cundall-Strack spring)",
            },
            PairSpec {
                name: "gran/hertz/history",
                kind: PairKind::Gran(GranLaw::HertzHistory),
                summary: "Hertzian contact with tangential shear history",
            },
            PairSpec {
                name: "lubricate",
                kind: PairKind::Lubricate,
                summary: "hydrodynamic lubrication in a viscous fluid (Ball-Melrose pair terms, FLD isotropic drag)",
            },
            PairSpec {
                name: "hybrid",
                kind: PairKind::Hybrid { overlay: false },
                summary: "several pair styles, each type pair assigned one of them by pair_coeff",
            },
            PairSpec {
                name: "hybrid/overlay",
                kind: PairKind::Hybrid { overlay: true },
                summary: "several pair styles added on the type pairs pair_coeff assigns them",
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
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

impl Pair {
    /// `pair_style gran/* Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`
    /// (LAMMPS `PairGranHookeHistory::settings`): Kt NULL means 2/7 Kn, gamma_t NULL means
    /// gamma_n/2, dampflag 0 turns tangential damping off whatever gamma_t says.
    pub fn from_style(a: &Args, ntypes: usize) -> Result<Pair> {
        let name = a.word(0, "a pair style")?;
        let spec = spec_of(name)?;
        let PairKind::Gran(law) = spec.kind else {
            return Err(Diag::new("expected a granular pair style (gran/...)").word(name));
        };
        let s = a.from(1);
        s.count(
            6,
            7,
            &format!(
                "{} Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]",
                spec.name
            ),
        )?;
        let mut p = GranParams::parse(&s)?;
        p.limit_damping = match s.get(6) {
            None => false,
            Some("limit_damping") => true,
            Some(_) => return Err(s.unknown_keyword(6, &["limit_damping"])),
        };
        Ok(Pair {
            style: spec.name.to_string(),
            law,
            p,
            coeff_set: vec![vec![false; ntypes + 1]; ntypes + 1],
        })
    }

    /// `pair_coeff I J` for granular styles: no coefficients, only the type pairs (`*`, `n*`,
    /// `*n`, `m*n` ranges as LAMMPS's `utils::bounds`).
    pub fn coeff(&mut self, a: &Args, ntypes: usize) -> Result<()> {
        a.count(2, 2, "I J (granular styles take no per-type coefficients)")?;
        let (ilo, ihi) = type_bounds(a.word(0, "atom type I")?, ntypes)?;
        let (jlo, jhi) = type_bounds(a.word(1, "atom type J")?, ntypes)?;
        if self.coeff_set.len() < ntypes + 1 {
            self.coeff_set = vec![vec![false; ntypes + 1]; ntypes + 1];
        }
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.coeff_set[i][j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diag::new("these type ranges select no pair I <= J").word(a.joined()));
        }
        Ok(())
    }

    /// Grow the table to `ntypes` (a pair style defined before the box).
    pub fn fit(&mut self, ntypes: usize) {
        if self.coeff_set.len() < ntypes + 1 {
            self.coeff_set = vec![vec![false; ntypes + 1]; ntypes + 1];
        }
    }

    /// Every type pair has coefficients (LAMMPS: "All pair coeffs are not set").
    pub fn all_set(&self, ntypes: usize) -> bool {
        (1..=ntypes).all(|i| {
            (i..=ntypes).all(|j| {
                self.coeff_set
                    .get(i)
                    .is_some_and(|r| r.get(j) == Some(&true))
            })
        })
    }
}

/// The table entry of a style name, or an error that says whether LAMMPS has it.
pub fn spec_of(name: &str) -> Result<&'static PairSpec> {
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

/// `pair_style hybrid` or `hybrid/overlay`: the sub-styles in the order written (LAMMPS
/// computes them in this order).
#[derive(Clone, Debug, PartialEq)]
pub struct Hybrid {
    pub overlay: bool,
    pub subs: Vec<String>,
}

impl Hybrid {
    pub fn name(&self) -> &'static str {
        if self.overlay {
            "hybrid/overlay"
        } else {
            "hybrid"
        }
    }
}

/// What one `pair_style` command defines.
#[derive(Clone, Debug, PartialEq)]
pub struct PairStyles {
    /// the granular style (alone or as a sub-style)
    pub gran: Option<Pair>,
    pub lub: Option<lubricate::Lubricate>,
    pub hybrid: Option<Hybrid>,
    /// LAMMPS's warnings on these settings
    pub warnings: Vec<String>,
}

impl PairStyles {
    /// Parse the words after `pair_style` (LAMMPS `PairHybrid::settings` for a hybrid: a word
    /// that names a pair style starts the next sub-style's arguments).
    pub fn parse(a: &Args, ntypes: usize) -> Result<PairStyles> {
        let name = a.word(0, "a pair style")?;
        let spec = spec_of(name)?;
        let mut out = PairStyles {
            gran: None,
            lub: None,
            hybrid: None,
            warnings: Vec::new(),
        };
        let add = |out: &mut PairStyles, sub: &Args| -> Result<()> {
            let name = sub.word(0, "a pair style")?;
            match spec_of(name)?.kind {
                PairKind::Gran(_) => {
                    if out.gran.is_some() {
                        return Err(
                            Diag::new("sable takes one granular sub-style in a hybrid").word(name)
                        );
                    }
                    out.gran = Some(Pair::from_style(sub, ntypes)?);
                }
                PairKind::Lubricate => {
                    if out.lub.is_some() {
                        return Err(Diag::new("sable takes lubricate once in a hybrid").word(name));
                    }
                    let (l, w) = lubricate::Lubricate::parse(&sub.from(1), ntypes)?;
                    out.lub = Some(l);
                    out.warnings.extend(w);
                }
                PairKind::Hybrid { .. } => {
                    return Err(
                        Diag::new("a hybrid pair style cannot hold another hybrid").word(name)
                    )
                }
            }
            Ok(())
        };
        match spec.kind {
            PairKind::Hybrid { overlay } => {
                // sub-styles start at the words that name a pair style
                let starts: Vec<usize> = (1..a.len())
                    .filter(|&k| {
                        let w = a.get(k).unwrap_or("");
                        styles().contains_key(w) || NOT_YET.contains(&w)
                    })
                    .collect();
                if starts.first() != Some(&1) {
                    return Err(Diag::new(format!(
                        "pair_style {name}: expected the sub-styles and their arguments ({})",
                        "gran/hooke/history Kn ... lubricate mu ..."
                    ))
                    .word(a.get(1).unwrap_or("(nothing)").to_string()));
                }
                let mut subs = Vec::new();
                for (m, &k) in starts.iter().enumerate() {
                    let end = starts.get(m + 1).copied().unwrap_or(a.len());
                    let sub = a.slice(k, end);
                    subs.push(sub.word(0, "a pair style")?.to_string());
                    add(&mut out, &sub)?;
                }
                out.hybrid = Some(Hybrid { overlay, subs });
            }
            _ => add(&mut out, a)?,
        }
        Ok(out)
    }

    /// The style's name as LAMMPS prints it (`hybrid/overlay`, `lubricate`, `gran/hooke`).
    pub fn name(&self) -> String {
        if let Some(h) = &self.hybrid {
            h.name().to_string()
        } else if let Some(g) = &self.gran {
            g.style.clone()
        } else {
            "lubricate".to_string()
        }
    }
}

/// Before a run: every type pair has a style (LAMMPS `Pair::init`, "All pair coeffs are not
/// set"), and in a hybrid every sub-style is used ("Pair hybrid sub-style ... is not used").
pub fn check_coeffs(sim: &dyn crate::pointers::Pointers) -> Result<()> {
    let nt = sim.ntypes();
    let gran = |i: usize, j: usize| {
        sim.pair()
            .as_ref()
            .is_some_and(|p| p.coeff_set.get(i).and_then(|r| r.get(j)) == Some(&true))
    };
    let lub = |i: usize, j: usize| {
        sim.lubricate()
            .as_ref()
            .is_some_and(|l| l.set.get(i).and_then(|r| r.get(j)) == Some(&true))
    };
    if let Some(h) = sim.pair_hybrid() {
        for i in 1..=nt {
            for j in i..=nt {
                if !gran(i, j) && !lub(i, j) {
                    return Err(Diag::new(format!(
                        "not all pair coefficients are set: type pair {i} {j} has no sub-style of pair_style {}",
                        h.name()
                    ))
                    .help(format!("add 'pair_coeff {i} {j} STYLE' or 'pair_coeff {i} {j} none'")));
                }
            }
        }
        for sub in &h.subs {
            let used = (1..=nt).any(|i| {
                (i..=nt).any(|j| {
                    if sub == "lubricate" {
                        lub(i, j)
                    } else {
                        gran(i, j)
                    }
                })
            });
            if !used {
                return Err(Diag::new(format!(
                    "pair hybrid sub-style {sub} is not used: no pair_coeff assigns it a type pair{}",
                    if h.overlay {
                        ""
                    } else {
                        " (with plain hybrid, a later pair_coeff on the same types replaces it: hybrid/overlay adds the styles)"
                    }
                ))
                .word(sub.clone()));
            }
        }
        return Ok(());
    }
    if sim.pair().is_some_and(|p| !p.all_set(nt)) {
        return Err(Diag::new(
            "not all pair coefficients are set: add 'pair_coeff * *'",
        ));
    }
    if sim.lubricate().is_some() {
        // LAMMPS mixes the cutoffs of I J from I I and J J: those must be set
        if let Some(i) = (1..=nt).find(|&i| !lub(i, i)) {
            return Err(Diag::new(format!(
                "not all pair coefficients are set: pair_coeff {i} {i} is missing"
            ))
            .help("add 'pair_coeff * *'"));
        }
    }
    Ok(())
}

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
