//! `pair_style granular` (LAMMPS `PairGranular`, doc `pair_granular.rst`): per type pair, a
//! granular model of sub-models (normal, damping, tangential, rolling, twisting) given by
//! `pair_coeff I J normal ... [damping ...] tangential ... [rolling ...] [twisting ...]
//! [limit_damping] [cutoff C]`; unset pairs I != J take the mix of the models of I I and J J
//! (LAMMPS `init_one`, `GranularModel::mix_coeffs`). The sub-models' mathematics is
//! [`crate::engine::physics::granular`], which `fix wall/gran granular` uses too, and the
//! sub-model words are read here for both ([`parse_model`]).

use super::{flags, Created, PairEntry, PairStyle};
use crate::engine::physics::granular::{
    Coeffs, ContactKind, DampingKind, GranularModel, NormalKind, PairModels, TangentialKind,
    TwistingKind,
};
use crate::error::{did_you_mean, Diag, Result};
use crate::input::args::{parse_f64, Args};
use crate::style::{Status, StyleInfo};

pub const ENTRY: PairEntry = PairEntry {
    info: StyleInfo {
        name: "granular",
        status: Status::Done,
        summary: "granular contacts of sub-models per type pair (LAMMPS 2025 GranularModel)",
        usage: "pair_style granular [cutoff]; pair_coeff I J NORMAL coeffs [damping D] tangential T coeffs [rolling sds k gamma mu] [twisting marshall|sds k damp mu] [limit_damping] [cutoff C]",
        notes: "normal `hooke k damp`, `hertz k damp`, `hertz/material E damp nu`, `dmt E damp nu w`, \
                `jkr E damp nu w`; damping `velocity`, `mass_velocity`, `viscoelastic` (the default), \
                `tsuji`, `coeff_restitution`; tangential `linear_nohistory xt mu`, `linear_history k xt mu`, \
                `mindlin`, `mindlin/force`, `mindlin_rescale`, `mindlin_rescale/force` (`k|NULL xt mu`); \
                rolling `sds`; twisting `marshall`, `sds`. Unset pairs I J mix the models of I I and J J \
                (geometric means, the material moduli as LAMMPS mixes them); different sub-models are \
                refused. Contact history per pair carried across neighbor rebuilds and in restart \
                files. Not yet: `heat`, `synchronized_verlet`, `damping mdr`, normal `mdr`",
    },
    create: |a, ntypes| {
        let p = PairGranular::parse(a, ntypes)?;
        let c: Created = (Box::new(p), Vec::new());
        Ok(c)
    },
};

/// `pair_style granular`: the global cutoff, the models `pair_coeff` defined, and which model
/// each set type pair has.
#[derive(Clone, Debug, PartialEq)]
pub struct PairGranular {
    /// `pair_style granular CUTOFF` (LAMMPS `cutoff_global`; -1: from the radii)
    pub cutoff_global: f64,
    /// the models of the `pair_coeff` commands, in order, with their words (for restart files
    /// and messages) and their `cutoff`
    pub defined: Vec<Defined>,
    /// per type pair i <= j (1-based): the index in `defined` of its model
    pub index: Vec<Vec<Option<usize>>>,
}

/// One `pair_coeff` model.
#[derive(Clone, Debug, PartialEq)]
pub struct Defined {
    pub model: GranularModel,
    /// the words after `pair_coeff I J`
    pub words: String,
    /// `cutoff C` (-1: none)
    pub cutoff: f64,
}

/// The sub-model kinds, by LAMMPS's `SubModelType` order (for messages).
const KINDS: [&str; 5] = ["normal", "damping", "tangential", "rolling", "twisting"];

fn unknown_model(a: &Args, k: usize, kind: &str, names: &[&str]) -> Diag {
    let w = a.get(k).unwrap_or("");
    let mut d = Diag::new(format!(
        "unknown {kind} model (LAMMPS: Illegal model type {w}): expected one of {}",
        names.join(", ")
    ))
    .word(w);
    if let Some(h) = did_you_mean(w, names.iter().copied()) {
        d = d.help(h);
    }
    d
}

/// `n` coefficients of the model named at `k` (NULL is -1, as LAMMPS stores it).
fn coeffs(a: &Args, k: usize, n: usize, name: &str, usage: &str) -> Result<[f64; 4]> {
    let mut c = [0.0; 4];
    for (q, v) in c.iter_mut().enumerate().take(n) {
        let Some(w) = a.get(k + 1 + q) else {
            return Err(Diag::new(format!(
                "the {name} model takes {n} coefficients ({usage}) (LAMMPS: Insufficient arguments provided for {name} model)"
            ))
            .word(a.get(k + q).unwrap_or(name)));
        };
        *v = if w == "NULL" {
            -1.0
        } else {
            parse_f64(w).ok_or_else(|| {
                Diag::new(format!(
                    "the {name} model takes {n} coefficients ({usage}): expected coefficient {}, a number",
                    q + 1
                ))
                .word(w)
            })?
        };
    }
    Ok(c)
}

/// What [`parse_model`] read.
pub struct Parsed {
    pub model: GranularModel,
    /// the words it used
    pub used: usize,
    /// `cutoff C` (pair only), -1 if not given
    pub cutoff: f64,
}

/// The sub-model words of `pair_coeff I J ...` (`contact` Pair, every word must be one) or of
/// `fix wall/gran granular ...` (Wall: the first word that is no keyword ends them), from the
/// normal model's name at word 0 (LAMMPS `GranularModel::add_sub_model` and the keyword loops
/// of `PairGranular::coeff` and `FixWallGran`). The model is initialised (LAMMPS
/// `GranularModel::init`): its errors name the word they are about.
pub fn parse_model(a: &Args, contact: ContactKind) -> Result<Parsed> {
    let pair = contact == ContactKind::Pair;
    let normal_names: Vec<&str> = NormalKind::ALL.iter().map(|n| n.name()).collect();
    let nw = a.word(
        0,
        "a normal model (hooke, hertz, hertz/material, dmt, jkr) (LAMMPS: Must specify granular sub model name)",
    )?;
    let Some(nk) = NormalKind::ALL.into_iter().find(|n| n.name() == nw) else {
        if nw == "mdr" {
            return Err(Diag::new("sable does not support the mdr normal model yet").word(nw));
        }
        return Err(unknown_model(a, 0, "normal", &normal_names));
    };
    let nc = coeffs(a, 0, nk.ncoeffs(), nk.name(), nk.usage())?;
    let mut k = 1 + nk.ncoeffs();
    let mut damping = None;
    let mut tangential = None;
    let mut rolling = None;
    let mut twisting = None;
    let mut limit_damping = None;
    let mut cutoff = -1.0;
    // the word each sub-model was named by, for the errors of init
    let mut words: [String; 5] = [
        nw.to_string(),
        String::new(),
        String::new(),
        String::new(),
        String::new(),
    ];
    while let Some(w) = a.get(k) {
        match w {
            "damping" => {
                let names: Vec<&str> = DampingKind::ALL.iter().map(|d| d.name()).collect();
                let d = a.word(k + 1, "a damping model")?;
                let Some(dk) = DampingKind::ALL.into_iter().find(|x| x.name() == d) else {
                    if d == "mdr" {
                        return Err(
                            Diag::new("sable does not support the mdr damping model yet").word(d),
                        );
                    }
                    return Err(unknown_model(a, k + 1, "damping", &names));
                };
                damping = Some(dk);
                words[1] = d.to_string();
                k += 2;
            }
            "tangential" => {
                let names: Vec<&str> = TangentialKind::NAMED.iter().map(|t| t.name()).collect();
                let t = a.word(k + 1, "a tangential model")?;
                let Some(tk) = TangentialKind::NAMED.into_iter().find(|x| x.name() == t) else {
                    return Err(unknown_model(a, k + 1, "tangential", &names));
                };
                let c = coeffs(a, k + 1, tk.ncoeffs(), tk.name(), tk.usage())?;
                tangential = Some(Coeffs { kind: tk, c });
                words[2] = t.to_string();
                k += 2 + tk.ncoeffs();
            }
            "rolling" => {
                let r = a.word(k + 1, "a rolling model (sds)")?;
                if r != "sds" {
                    return Err(unknown_model(a, k + 1, "rolling", &["sds"]));
                }
                let c = coeffs(a, k + 1, 3, "sds", "k gamma mu")?;
                rolling = Some([c[0], c[1], c[2]]);
                words[3] = "rolling".into();
                k += 5;
            }
            "twisting" => {
                let t = a.word(k + 1, "a twisting model (marshall, sds)")?;
                match t {
                    "marshall" => {
                        twisting = Some(Coeffs {
                            kind: TwistingKind::Marshall,
                            c: [0.0; 4],
                        });
                        k += 2;
                    }
                    "sds" => {
                        let c = coeffs(a, k + 1, 3, "sds", "k damp mu")?;
                        twisting = Some(Coeffs {
                            kind: TwistingKind::Sds,
                            c,
                        });
                        k += 5;
                    }
                    _ => return Err(unknown_model(a, k + 1, "twisting", &["marshall", "sds"])),
                }
                words[4] = "twisting".into();
            }
            "heat" => {
                return Err(Diag::new("sable does not support heat sub-models yet").word(w));
            }
            "synchronized_verlet" if pair => {
                return Err(Diag::new("sable does not support synchronized_verlet yet").word(w));
            }
            "synchronized_verlet" | "cutoff" if !pair => {
                // (not pair: LAMMPS's FixWallGran keyword loop knows neither)
                return Err(Diag::new(format!(
                    "{w} is a pair_coeff keyword of pair_style granular; walls do not take it (LAMMPS: Unknown fix wall/gran keyword {w})"
                ))
                .word(w));
            }
            "limit_damping" => {
                limit_damping = Some(k);
                k += 1;
            }
            "cutoff" if pair => {
                let s = a.word(
                    k + 1,
                    "the cutoff (LAMMPS: Illegal pair_coeff command, not enough parameters for cutoff keyword)",
                )?;
                cutoff = parse_f64(s)
                    .ok_or_else(|| Diag::new("expected the cutoff (a number)").word(s))?;
                k += 2;
            }
            _ if pair => {
                if parse_f64(w).is_some() {
                    return Err(Diag::new(
                        "too many coefficients for the model before it (LAMMPS: Illegal pair_coeff command)",
                    )
                    .word(w));
                }
                let mut d = Diag::new(
                    "unknown pair_coeff keyword (LAMMPS: Illegal pair_coeff command): expected damping, tangential, rolling, twisting, limit_damping or cutoff",
                )
                .word(w);
                if let Some(h) = did_you_mean(
                    w,
                    [
                        "damping",
                        "tangential",
                        "rolling",
                        "twisting",
                        "limit_damping",
                        "cutoff",
                    ],
                ) {
                    d = d.help(h);
                }
                return Err(d);
            }
            _ => {
                if parse_f64(w).is_some() {
                    return Err(Diag::new("too many coefficients for the model before it").word(w));
                }
                break;
            }
        }
    }
    let tangential = tangential.ok_or_else(|| {
        Diag::new("no tangential model (LAMMPS: Must specify tangential granular model)")
            .word(nw)
            .help("add e.g. 'tangential linear_history KT XGAMMAT MU'")
    })?;
    // LAMMPS: without a damping keyword, viscoelastic
    let damping = damping.unwrap_or(DampingKind::Viscoelastic);
    if words[1].is_empty() {
        words[1] = "damping".into();
    }
    let mut model = GranularModel::new(Coeffs { kind: nk, c: nc }, damping, tangential, contact);
    model.rolling = rolling;
    model.twisting = twisting;
    model.limit_damping = limit_damping.is_some();
    if let Err(msg) = model.init() {
        let word = if msg.contains("limit damping") {
            "limit_damping".to_string()
        } else if msg.starts_with("Cannot use") || msg.contains("coeff_restitution") {
            words[1].clone()
        } else if msg.contains("rolling") {
            words[3].clone()
        } else if msg.contains("twisting") {
            words[4].clone()
        } else if msg.contains("tangential") {
            words[2].clone()
        } else {
            words[0].clone()
        };
        return Err(Diag::new(format!("LAMMPS: {msg}")).word(word));
    }
    Ok(Parsed {
        model,
        used: k,
        cutoff,
    })
}

/// The `pair_coeff` words of `pair_style granular` equivalent to a `gran/*` style (doc
/// `pair_granular.rst`: the classic styles as sub-models): `hooke` -> hooke + linear_nohistory +
/// mass_velocity, `hooke/history` -> hooke + linear_history + mass_velocity, `hertz/history` ->
/// hertz + mindlin + viscoelastic, with xt = gamma_t / gamma_n. The same forces but for round-off
/// and the history's rotation (rescaled to its length in granular); the torques differ: the
/// lever arm of granular is R - overlap/2, of gran/* R. None where there is no equivalent
/// (gamma_n = 0 with tangential damping).
pub fn equivalent_of_gran(
    law: crate::pair::GranLaw,
    p: &crate::pair::gran::GranParams,
) -> Option<String> {
    use crate::pair::GranLaw;
    let xt = if p.gammat == 0.0 {
        0.0
    } else if p.gamman == 0.0 {
        return None;
    } else {
        p.gammat / p.gamman
    };
    let mut s = match law {
        GranLaw::Hooke => format!(
            "hooke {} {} tangential linear_nohistory {xt} {} damping mass_velocity",
            p.kn, p.gamman, p.xmu
        ),
        GranLaw::HookeHistory => format!(
            "hooke {} {} tangential linear_history {} {xt} {} damping mass_velocity",
            p.kn, p.gamman, p.kt, p.xmu
        ),
        GranLaw::HertzHistory => format!(
            "hertz {} {} tangential mindlin {} {xt} {} damping viscoelastic",
            p.kn, p.gamman, p.kt, p.xmu
        ),
    };
    if p.limit_damping {
        s.push_str(" limit_damping");
    }
    Some(s)
}

impl PairGranular {
    /// `pair_style granular [cutoff]`
    pub fn parse(a: &Args, ntypes: usize) -> Result<PairGranular> {
        a.count(0, 1, "[cutoff]")?;
        let cutoff_global = match a.get(0) {
            None => -1.0,
            Some(_) => a.f64(0, "the global cutoff")?,
        };
        Ok(PairGranular {
            cutoff_global,
            defined: Vec::new(),
            index: vec![vec![None; ntypes + 1]; ntypes + 1],
        })
    }

    fn model_of(&self, i: usize, j: usize) -> Option<&Defined> {
        let (i, j) = (i.min(j), i.max(j));
        self.index
            .get(i)
            .and_then(|r| r.get(j))
            .copied()
            .flatten()
            .map(|m| &self.defined[m])
    }

    /// The model of every type pair, mixed where unset, with their common history layout
    /// (LAMMPS `init_style` and `init_one`). Errors as LAMMPS's: a type I without `pair_coeff
    /// I I`, an unset pair whose types' sub-models differ.
    pub fn table(&self, ntypes: usize) -> Result<PairModels> {
        for i in 1..=ntypes {
            if self.model_of(i, i).is_none() {
                return Err(Diag::new(format!(
                    "not all pair coefficients are set: type {i} has no 'pair_coeff {i} {i}' (LAMMPS: All pair coeffs are not set)"
                )));
            }
        }
        // the models of the pair_coeff commands come first: LAMMPS lays the history out over
        // them (init_style), before init_one mixes the unset pairs
        let mut models: Vec<GranularModel> = self.defined.iter().map(|d| d.model.clone()).collect();
        let nd = models.len();
        let mut index = vec![0u32; (ntypes + 1) * (ntypes + 1)];
        for i in 1..=ntypes {
            for j in i..=ntypes {
                let m = match self.index[i][j] {
                    Some(m) => m,
                    None => {
                        let a = &self.model_of(i, i).unwrap().model;
                        let b = &self.model_of(j, j).unwrap().model;
                        let mut mixed = GranularModel::mix(a, b).map_err(|which| {
                            Diag::new(format!(
                                "types {i} and {j} have different {} sub-models ({} and {}): LAMMPS cannot mix them (Granular pair style functional forms are different); set this pair with its own pair_coeff {i} {j}",
                                KINDS[which],
                                a.sub_name(which),
                                b.sub_name(which)
                            ))
                            .word(format!("pair_coeff {i} {j}"))
                        })?;
                        mixed.init().map_err(|msg| {
                            Diag::new(format!(
                                "the mixed model of types {i} and {j}: LAMMPS: {msg}"
                            ))
                        })?;
                        models.push(mixed);
                        models.len() - 1
                    }
                };
                index[i * (ntypes + 1) + j] = m as u32;
                index[j * (ntypes + 1) + i] = m as u32;
            }
        }
        // (a mixed model takes the history places of its own sub-models, as LAMMPS copies
        // them from type I's model)
        let (width, flip, flip_owner) = PairModels::layout(&mut models[..nd]);
        if nd > 0 {
            let hist = models[0].hist;
            for m in &mut models[nd..] {
                m.hist = hist;
            }
        }
        Ok(PairModels {
            ntypes,
            index,
            models,
            width,
            flip,
            flip_owner,
        })
    }
}

impl PairStyle for PairGranular {
    fn style(&self) -> &str {
        "granular"
    }

    /// `pair_style granular` again keeps the coefficients (LAMMPS calls `settings` on it).
    fn settings(&mut self, a: &Args, ntypes: usize) -> Result<Option<Vec<String>>> {
        self.cutoff_global = PairGranular::parse(a, ntypes)?.cutoff_global;
        Ok(Some(Vec::new()))
    }

    fn coeff_range(
        &mut self,
        ilo: usize,
        ihi: usize,
        jlo: usize,
        jhi: usize,
        rest: &Args,
    ) -> Result<usize> {
        if rest.is_empty() {
            return Err(Diag::new(
                "expected the sub-models after I J: a normal model and its coefficients, then the keywords (LAMMPS: Incorrect args for pair coefficients)",
            ));
        }
        let p = parse_model(rest, ContactKind::Pair)?;
        self.defined.push(Defined {
            model: p.model,
            words: rest.joined(),
            cutoff: p.cutoff,
        });
        let m = self.defined.len() - 1;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.index[i][j] = Some(m);
                count += 1;
            }
        }
        Ok(count)
    }

    fn is_set(&self, i: usize, j: usize) -> bool {
        self.index
            .get(i)
            .and_then(|r| r.get(j))
            .is_some_and(|m| m.is_some())
    }

    fn unset(&mut self, i: usize, j: usize) {
        self.index[i][j] = None;
    }

    fn fit(&mut self, ntypes: usize) {
        if self.index.len() < ntypes + 1 {
            self.index = flags(ntypes).iter().map(|r| vec![None; r.len()]).collect();
        }
    }

    fn init(&self, ntypes: usize) -> Result<()> {
        self.table(ntypes).map(|_| ())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    const BOX: &str = "units si\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 2 b\n";

    fn table(deck: &str) -> crate::error::Result<super::PairModels> {
        let (sim, r) = crate::run_deck_text("g.in", &format!("{BOX}{deck}"));
        r?;
        let p = crate::pair::find::<super::PairGranular>(sim.pair.as_deref().unwrap()).unwrap();
        p.table(2)
    }

    #[test]
    fn unset_pairs_mix_the_types_models_and_different_forms_are_refused() {
        let t = table(
            "pair_style granular\npair_coeff 1 1 hooke 1000 10 tangential linear_history 500 0.5 0.4\n\
             pair_coeff 2 2 hooke 4000 40 tangential linear_history 200 0.5 0.1 limit_damping\n",
        )
        .unwrap();
        let m = t.model(1, 2);
        assert_eq!(m.normal.c[0], (1000.0f64 * 4000.0).sqrt());
        assert_eq!(m.tangential.c[2], (0.4f64 * 0.1).sqrt());
        assert!(m.limit_damping);
        assert_eq!(t.width, 3);
        let e = table(
            "pair_style granular\npair_coeff 1 1 hooke 1000 10 tangential linear_history 500 0.5 0.4\n\
             pair_coeff 2 2 hertz 4000 40 tangential linear_history 200 0.5 0.1\n",
        )
        .unwrap_err();
        assert!(
            e.message
                .contains("different normal sub-models (hooke and hertz)"),
            "{e}"
        );
    }

    #[test]
    fn history_layout_is_shared_and_jkr_keeps_a_touch_flag() {
        let t = table(
            "pair_style granular\npair_coeff 1 1 jkr 1e6 0.3 0.3 0.05 tangential mindlin_rescale NULL 1 0.3 rolling sds 100 10 0.1\n\
             pair_coeff 2 2 jkr 1e6 0.3 0.3 0.05 tangential linear_history 500 0.5 0.4 twisting marshall\n",
        )
        .unwrap_err();
        // different tangential models: the 1 2 pair must be set
        assert!(t.message.contains("tangential"), "{t}");
        let t = table(
            "pair_style granular\npair_coeff * * jkr 1e6 0.3 0.3 0.05 tangential mindlin_rescale NULL 1 0.3 rolling sds 100 10 0.1\n\
             pair_coeff 2 2 jkr 1e6 0.3 0.3 0.05 tangential mindlin_rescale 500 0.5 0.4 rolling sds 1 1 1 twisting marshall\n",
        )
        .unwrap();
        // tangential 4 (rescale), rolling 3, twisting 3, the touch flag
        assert_eq!(t.width, 11);
        assert_eq!(t.flip[..4], [-1.0, -1.0, -1.0, 1.0]);
        assert_eq!(t.flip[4..], [1.0; 7]);
        // LAMMPS negates the rolling and twisting values when a pair's owner changes
        assert_eq!(t.flip_owner[..4], [1.0; 4]);
        assert_eq!(t.flip_owner[4..10], [-1.0; 6]);
        assert_eq!(t.flip_owner[10], 1.0);
        assert_eq!(t.model(1, 2).hist.twisting, 7);
    }
}
