//! `fix balance` (LAMMPS `src/fix_balance.cpp`, doc `fix_balance.rst`) and the words it shares
//! with the `balance` command (LAMMPS `Balance::options`, `src/balance.cpp`).
//!
//! `fix ID group balance Nfreq thresh shift dimstr Niter stopthresh [keyword value ...]` or
//! `... Nfreq thresh rcb [keyword value ...]`, keywords `weight`, `sort`, `out`, `old`: checked as
//! LAMMPS 22 Jul 2025's constructor checks them. In a one-process run there is nothing to
//! balance; what stays of LAMMPS's fix on one process is kept:
//!
//! - with Nfreq > 0 it forces a neighbor rebuild on every multiple of Nfreq (LAMMPS sets
//!   `force_reneighbor` and `next_reneighbor`), so the rebuilds, and with them the atom sorts,
//!   fall on the same steps as LAMMPS's;
//! - at each run's setup and on each of those rebuilds (Nfreq 0: on every rebuild) it measures
//!   the imbalance: the atoms of the one process over their mean, 1.0 (LAMMPS
//!   `Balance::imbalance_factor`, 1.0 with no atoms too), and the atom count;
//! - a rebalance happens when the imbalance exceeds `thresh`, so on one process only when
//!   `thresh < 1.0`: then the imbalance before and after is 1.0, the shift iterations are one per
//!   dimension of `dimstr` (none without atoms), and the `out` file gets the one box.
//!
//! Its outputs are LAMMPS's: `f_ID` the imbalance after the last rebalance (0 before any),
//! `f_ID[1]` the largest atom count of a process at the last measure, `f_ID[2]` the shift
//! iterations of the last rebalance, `f_ID[3]` the imbalance before it (0 before any); all
//! intensive.

use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "balance",
        status: Status::Done,
        summary: "dynamic load balancing (nothing to balance on one process)",
        usage: "fix ID group balance Nfreq thresh shift dimstr Niter stopthresh | rcb [weight ...] [sort yes|no] [out file] [old]",
        notes: "every word checked as LAMMPS's constructor does (Nfreq >= 0, Niter > 0, \
        stopthresh >= 1.0, dimstr of distinct x y z, `rcb` only with `comm_style tiled`, \
        `weight group|time|neigh|var|store` with their words counted, groups and variables \
        existing; `weight var` with Nfreq 0 refused). On one process: it forces a neighbor \
        rebuild every Nfreq steps as LAMMPS does; `f_ID` (imbalance after the last rebalance), \
        `f_ID[1]` (atoms of the process at the last check), `f_ID[2]` (shift iterations), \
        `f_ID[3]` (imbalance before the last rebalance) are LAMMPS's one-process values: a \
        rebalance happens only with thresh < 1.0, then 1.0, one iteration per shift dimension, \
        1.0; the `out` file gets LAMMPS's one box per rebalance. Not kept: the count of atoms \
        lost on the rebalance step itself (sable counts them before their removal) and the \
        weights' effect on the counts",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    let b = FixBalance::parse(sim, f.args)?;
    if let Some(path) = &b.opts.out {
        crate::fix::create_output_file(sim, path, "", "fix balance output")?;
    }
    sim.note_once(
        "fix balance: a one-process run has nothing to balance (it forces LAMMPS's rebuilds every \
         Nfreq steps and gives LAMMPS's one-process outputs); it balances with MPI",
    );
    Ok(Box::new(b))
}

/// The optional words after the style of `balance` and `fix balance` (LAMMPS
/// `Balance::options`).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Options {
    /// a `weight` was given (LAMMPS `wtflag`)
    pub weighted: bool,
    /// a `weight var` was given (LAMMPS `varflag`)
    pub var: bool,
    /// the `out` file
    pub out: Option<String>,
}

/// `weight ...`, `sort yes|no`, `out file`, `old` from word `k` on (`what`: `balance` or `fix
/// balance`, for the messages).
pub(crate) fn options(sim: &dyn Pointers, a: &Args, mut k: usize) -> Result<Options> {
    let mut o = Options::default();
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "weight" => {
                o.weighted = true;
                let style = a.choice(
                    k + 1,
                    "a weight style",
                    &["group", "time", "neigh", "var", "store"],
                )?;
                k += 2;
                match style {
                    "group" => {
                        let n = a.int_min(k, 1, "the number of weighted groups")? as usize;
                        for g in 0..n {
                            let name = a.word(k + 1 + 2 * g, "a group ID")?;
                            if sim.groups().bit(name).is_none() {
                                return Err(Diag::new(
                                    "no group with this ID for the balance weight",
                                )
                                .word(name));
                            }
                            a.positive(k + 2 + 2 * g, "the group's weight factor")?;
                        }
                        k += 1 + 2 * n;
                    }
                    "time" | "neigh" => {
                        a.positive(k, "the weight factor")?;
                        k += 1;
                    }
                    "var" => {
                        o.var = true;
                        let name = a.word(k, "an atom-style variable name")?;
                        if sim.variable_style(name).is_none() {
                            return Err(Diag::new(
                                "no variable with this name for the balance weight (as LAMMPS: \
                                 Variable name for balance weight does not exist)",
                            )
                            .word(name));
                        }
                        k += 1;
                    }
                    _ => {
                        a.word(k, "the name of the stored weights")?;
                        k += 1;
                    }
                }
            }
            "sort" => {
                a.yes_no(k + 1, "sort")?;
                k += 2;
            }
            "out" => {
                o.out = Some(a.word(k + 1, "the output file name")?.to_string());
                k += 2;
            }
            "old" => k += 1,
            _ => return Err(a.unknown_keyword(k, &["weight", "sort", "out", "old"])),
        }
    }
    Ok(o)
}

/// `shift dimstr Niter stopthresh` at word `k` (the `shift`): the dimension string, checked as
/// LAMMPS checks it (at most 3 of x y z, each once).
pub(crate) fn shift_args(a: &Args, k: usize) -> Result<String> {
    if a.len() < k + 4 {
        return Err(Diag::new("shift needs dimstr Niter stopthresh").word(a.w[k].text.clone()));
    }
    let dims = a.word(k + 1, "the dimensions to shift (x, y, z)")?;
    if dims.len() > 3 {
        return Err(Diag::new("expected at most 3 dimensions (x, y, z) to shift").word(dims));
    }
    a.int_min(k + 2, 1, "the number of shift iterations (Niter > 0)")?;
    let stop = a.f64(k + 3, "the stop threshold")?;
    if stop < 1.0 {
        return Err(Diag::new("expected a stop threshold >= 1.0").word(a.w[k + 3].text.clone()));
    }
    for (i, c) in dims.chars().enumerate() {
        if !matches!(c, 'x' | 'y' | 'z') || dims[i + 1..].contains(c) {
            return Err(Diag::new(format!(
                "invalid dimension string {dims}: each of x, y, z at most once"
            ))
            .word(dims));
        }
    }
    Ok(dims.to_string())
}

/// The one box of a one-process decomposition, as LAMMPS's `Balance::dumpout` writes it (a
/// Pizza.py mdump snapshot: the 8 corners, then the one cube).
pub(crate) fn dumpout(sys: &System, step: i64) -> String {
    let g = |v: f64| crate::printf::c_format("%g", v).unwrap_or_default();
    let Some(d) = sys.domain.as_ref() else {
        return String::new();
    };
    let (lo, hi) = (d.boxlo, d.boxhi);
    let mut s = format!("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF NODES\n8\nITEM: BOX BOUNDS\n");
    for k in 0..3 {
        s += &format!("{} {}\n", g(lo[k]), g(hi[k]));
    }
    s += "ITEM: NODES\n";
    let corners = [
        [lo[0], lo[1], lo[2]],
        [hi[0], lo[1], lo[2]],
        [hi[0], hi[1], lo[2]],
        [lo[0], hi[1], lo[2]],
        [lo[0], lo[1], hi[2]],
        [hi[0], lo[1], hi[2]],
        [hi[0], hi[1], hi[2]],
        [lo[0], hi[1], hi[2]],
    ];
    for (m, c) in corners.iter().enumerate() {
        s += &format!("{} 1 {} {} {}\n", m + 1, g(c[0]), g(c[1]), g(c[2]));
    }
    s += &format!(
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF CUBES\n1\nITEM: CUBES\n1 1 1 2 3 4 5 6 7 8\n"
    );
    s
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FixBalance {
    nevery: i64,
    thresh: f64,
    /// the shift dimensions; None for rcb
    shift: Option<String>,
    opts: Options,
    /// LAMMPS's `lastbalance`, `next_reneighbor`
    last: Option<i64>,
    next: Option<i64>,
    /// LAMMPS's `imbfinal`, `maxloadperproc`, `itercount`, `imbprev`
    imbfinal: f64,
    maxload: f64,
    itercount: f64,
    imbprev: f64,
}

impl FixBalance {
    /// The words after `balance` (LAMMPS `FixBalance::FixBalance`).
    fn parse(sim: &dyn Pointers, a: &Args) -> Result<FixBalance> {
        a.count(
            3,
            usize::MAX,
            "Nfreq thresh shift dimstr Niter stopthresh | rcb [keyword value ...]",
        )?;
        let nevery = a.int_min(0, 0, "Nfreq (0 or more steps)")?;
        let thresh = a.f64(1, "the imbalance threshold")?;
        let style = a.choice(2, "a balance style", &["shift", "rcb"])?;
        let (shift, k) = if style == "shift" {
            (Some(shift_args(a, 2)?), 6)
        } else {
            (None, 3)
        };
        if shift.is_none() && !sim.comm_tiled() {
            return Err(Diag::new(
                "fix balance rcb needs comm_style tiled (as LAMMPS: Fix balance rcb cannot be used \
                 with comm_style brick)",
            )
            .word("rcb"));
        }
        let opts = options(sim, a, k)?;
        if opts.var && nevery == 0 {
            return Err(Diag::new(
                "fix balance with weight var needs Nfreq > 0 (as LAMMPS: Fix balance nevery = 0 \
                 cannot be used with weight var)",
            )
            .word(a.w[0].text.clone()));
        }
        Ok(FixBalance {
            nevery,
            thresh,
            shift,
            opts,
            last: None,
            next: None,
            imbfinal: 0.0,
            maxload: 0.0,
            itercount: 0.0,
            imbprev: 0.0,
        })
    }

    /// LAMMPS `setup_pre_exchange` / `pre_exchange` after their step checks: the imbalance of
    /// one process is 1.0; a rebalance when it exceeds thresh.
    fn check(&mut self, sys: &System, step: i64) -> Result<()> {
        if self.last == Some(step) {
            return Ok(());
        }
        self.last = Some(step);
        let natoms = sys.atoms.len();
        self.maxload = natoms as f64;
        let imbnow = 1.0;
        if imbnow > self.thresh {
            self.imbprev = imbnow;
            if let Some(d) = &self.shift {
                self.itercount = if natoms == 0 { 0.0 } else { d.len() as f64 };
            }
            if let Some(path) = &self.opts.out {
                crate::fix::append_output(path, &dumpout(sys, step))?;
            }
            self.imbfinal = 1.0;
        }
        if self.nevery > 0 {
            self.next = Some((step / self.nevery) * self.nevery + self.nevery);
        }
        Ok(())
    }
}

impl FixStyle for FixBalance {
    fn setmask(&self) -> u32 {
        mask::PRE_EXCHANGE
    }

    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        let step = sim.sys().step;
        self.check(sim.sys(), step)
    }

    fn pre_exchange(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<Option<usize>> {
        if self.nevery > 0 && self.next.is_some_and(|n| c.step < n) {
            return Ok(None);
        }
        self.check(sys, c.step)?;
        Ok(None)
    }

    fn next_reneighbor(&self) -> Option<i64> {
        self.next
    }

    fn global_shape(&self) -> (bool, usize) {
        (true, 3)
    }

    fn global(&self, idx: Option<usize>) -> f64 {
        match idx {
            None => self.imbfinal,
            Some(0) => self.maxload,
            Some(1) => self.itercount,
            _ => self.imbprev,
        }
    }

    fn plan_notes(&self, _f: &FixInfo) -> Vec<String> {
        vec![format!(
            "fix balance: one process, imbalance 1.0{}",
            if self.nevery > 0 {
                format!(
                    "; a neighbor rebuild every {} steps, as LAMMPS",
                    self.nevery
                )
            } else {
                String::new()
            }
        )]
    }
}
