//! `compute ID group stress/atom TEMP-ID [ke pair fix virial ...]` (doc
//! `compute_stress_atom.rst`, LAMMPS `ComputeStressAtom`): the per-atom stress times volume,
//! -(pair virial + m v_a v_b), 6 columns xx yy zz xy xz yz. The 2013 form had no temperature
//! compute ID: the keywords came first ([`modern_stress_atom`] writes its 2025 form).

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::engine::force::Needs;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "stress/atom",
        status: Status::Partial,
        summary: "per-atom stress times volume, 6 columns (xx yy zz xy xz yz)",
        usage: "compute ID group stress/atom temp-ID|NULL [ke] [pair] [fix] [virial]",
        notes:
            "both forms (2013 keywords without a temperature ID); ke, pair and fix (walls) terms; \
        read by every reader (dump custom, compute reduce, atom-style variables, fix ave/atom and \
        ave/chunk, through thermo, fix ave/time and fix print): the per-atom virial is summed on \
        the steps where its readers read, as LAMMPS's `addstep_compute`; against LAMMPS in \
        reference/lammps/readers",
    },
    create,
};

/// The LAMMPS 2025 form of the 2013 `compute ID group stress/atom KEYWORDS` (no temperature
/// compute ID; `keywords`: the words after `stress/atom`): the ID `NULL` goes first. Shared by
/// the one-line note of the constructor and `sable translate`.
pub fn modern_stress_atom(id: &str, group: &str, keywords: &str) -> String {
    let sep = if keywords.is_empty() { "" } else { " " };
    format!("compute {id} {group} stress/atom NULL{sep}{keywords}")
}

/// The keywords of `compute stress/atom` (after the temperature compute ID in 2025; the first
/// word in the 2013 form, which had no temperature compute ID).
pub const STRESS_ATOM_KEYWORDS: &[&str] = &[
    "ke", "pair", "bond", "angle", "dihedral", "improper", "kspace", "fix", "virial",
];

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StressAtom {
    pub temp: Option<String>,
    pub ke: bool,
    pub pair: bool,
    pub fix: bool,
}

impl StressAtom {
    /// Parse the words after `stress/atom` (`id`, `group`: for the note of a 2013 form, which
    /// `note` receives). `sable translate` checks a 2013 form with it.
    pub fn parse(id: &str, group: &str, s: &Args, note: &mut dyn FnMut(String)) -> Result<Self> {
        // 2025: stress/atom TEMP-ID [ke pair fix virial ...]; 2013 also allowed the keywords
        // without a temperature ID first.
        let kw = STRESS_ATOM_KEYWORDS;
        let (temp, rest) = match s.get(0) {
            None => {
                return Err(Diag::new(
                    "expected a temperature compute ID (or NULL) and optional keywords",
                ))
            }
            Some(w) if kw.contains(&w) => {
                note(format!(
                    "legacy form 'compute {id} {group} stress/atom {}' means '{}' in LAMMPS 2025",
                    s.joined(),
                    modern_stress_atom(id, group, &s.joined())
                ));
                (None, *s)
            }
            Some("NULL") => (None, s.from(1)),
            Some(w) => (Some(w.to_string()), s.from(1)),
        };
        let (mut ke, mut pair, mut fix) = (rest.is_empty(), rest.is_empty(), rest.is_empty());
        for k in 0..rest.len() {
            match rest.word(k, "a keyword")? {
                "ke" => ke = true,
                "pair" => pair = true,
                "fix" => fix = true,
                "virial" => {
                    pair = true;
                    fix = true;
                }
                "bond" | "angle" | "dihedral" | "improper" | "kspace" => {}
                _ => return Err(rest.unknown_keyword(k, kw)),
            }
        }
        Ok(StressAtom {
            temp,
            ke,
            pair,
            fix,
        })
    }
}

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let mut notes = Vec::new();
    let s = StressAtom::parse(c.id, c.group, c.args, &mut |n| notes.push(n))?;
    for n in notes {
        sim.note_once(&n);
    }
    if let Some(t) = &s.temp {
        if !sim.computes().contains_key(t) {
            return Err(c.plain(
                Diag::new("no compute with this ID (the temperature compute of stress/atom)")
                    .word(t.clone()),
            ));
        }
    }
    Ok(Box::new(s))
}

impl ComputeStyle for StressAtom {
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(6),
            ..Shape::scalar(false)
        }
    }
    fn needs(&self) -> Needs {
        Needs {
            vatom: self.pair,
            ..Needs::default()
        }
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        // LAMMPS ComputeStressAtom::compute_peratom: -(pair virial + m v_a v_b), a stress
        // times a volume, in the order xx yy zz xy xz yz. The per-atom virial is summed by
        // the force call of the steps its readers read (plan::readers).
        let (id, bit) = (&c.id, c.groupbit);
        let a = &sim.sys().atoms;
        let n = a.len();
        let vatom = sim.vatom().filter(|v| v.len() == n);
        if self.pair && vatom.is_none() {
            return Err(Diag::new(format!(
                "the per-atom virial of compute {id} (stress/atom) was not computed at step {}: it is summed on the steps where a dump, thermo, fix ave/* or fix print reads it, and this read is none of them (LAMMPS stops too: 'Per-atom virial was not tallied on needed timestep')",
                sim.sys().step
            ))
            .word(id.clone()));
        }
        const AB: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        let mut data = vec![0.0; n * 6];
        for i in 0..n {
            if a.mask[i] & bit == 0 {
                continue;
            }
            for (k, &(p, q)) in AB.iter().enumerate() {
                let mut s = 0.0;
                if let (true, Some(va)) = (self.pair, vatom) {
                    s += va[i][k];
                }
                if self.ke {
                    let v = a.v[i];
                    s += a.rmass[i] * v[p] * v[q];
                }
                data[i * 6 + k] = -s;
            }
        }
        Ok(data)
    }
}
