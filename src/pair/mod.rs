//! `pair_style` and `pair_coeff`: the style table and the granular pair styles' settings.

pub mod gran;

use crate::commands::args::Args;
use crate::error::{Diag, Result};
use gran::GranParams;
use indexmap::IndexMap;
use std::sync::OnceLock;

/// Which contact law a granular pair style evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GranLaw {
    Hooke,
    HookeHistory,
    HertzHistory,
}

impl GranLaw {
    pub fn has_history(self) -> bool {
        !matches!(self, GranLaw::Hooke)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    /// the style name as written (`gran/hooke/history`)
    pub style: String,
    pub law: GranLaw,
    pub p: GranParams,
    /// `pair_coeff` set for type pair (i, j), 1-based, upper triangle
    pub coeff_set: Vec<Vec<bool>>,
}

pub struct PairSpec {
    pub name: &'static str,
    pub law: GranLaw,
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
                law: GranLaw::Hooke,
                summary: "Hookean contact, tangential damping only (no shear history)",
            },
            PairSpec {
                name: "gran/hooke/history",
                law: GranLaw::HookeHistory,
                summary: "Hookean contact with tangential shear history (Cundall-Strack spring)",
            },
            PairSpec {
                name: "gran/hertz/history",
                law: GranLaw::HertzHistory,
                summary: "Hertzian contact with tangential shear history",
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
}

/// Pair styles LAMMPS has that sable does not implement yet (for a clear message).
pub const NOT_YET: &[&str] = &[
    "granular",
    "lubricate",
    "lubricate/poly",
    "hybrid",
    "hybrid/overlay",
    "lj/cut",
    "soft",
    "zero",
    "brownian",
    "colloid",
    "yukawa/colloid",
    "dpd",
    "sph",
];

impl Pair {
    /// `pair_style gran/* Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`
    /// (LAMMPS `PairGranHookeHistory::settings`): Kt NULL means 2/7 Kn, gamma_t NULL means
    /// gamma_n/2, dampflag 0 turns tangential damping off whatever gamma_t says.
    pub fn from_style(a: &Args, ntypes: usize) -> Result<Pair> {
        let name = a.word(0, "a pair style")?;
        let spec = match styles().get(name) {
            Some(s) => s,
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
                return Err(d);
            }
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
        let kn = s.non_negative(0, "Kn (normal stiffness)")?;
        let kt = s.f64_or_null(1, "Kt (tangential stiffness)")?;
        let gamman = s.non_negative(2, "gamma_n (normal damping)")?;
        let gammat = s.f64_or_null(3, "gamma_t (tangential damping)")?;
        let xmu = s.non_negative(4, "xmu (friction coefficient)")?;
        if xmu > 10000.0 {
            return Err(Diag::new("expected xmu <= 10000").word(s.w[4].text.clone()));
        }
        let dampflag = s.int(5, "dampflag (0 or 1)")?;
        if !(0..=1).contains(&dampflag) {
            return Err(Diag::new("expected dampflag 0 or 1").word(s.w[5].text.clone()));
        }
        let limit_damping = match s.get(6) {
            None => false,
            Some("limit_damping") => true,
            Some(_) => return Err(s.unknown_keyword(6, &["limit_damping"])),
        };
        let kt = kt.unwrap_or(2.0 / 7.0 * kn);
        let mut gammat = gammat.unwrap_or(0.5 * gamman);
        if kt < 0.0 || gammat < 0.0 {
            return Err(Diag::new("Kt and gamma_t must be >= 0"));
        }
        if dampflag == 0 {
            gammat = 0.0;
        }
        Ok(Pair {
            style: spec.name.to_string(),
            law: spec.law,
            p: GranParams {
                kn,
                kt,
                gamman,
                gammat,
                xmu,
                dampflag: dampflag as i32,
                limit_damping,
            },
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
