//! The commands of the domain decomposition: `processors`, `comm_style`, `balance` (LAMMPS
//! `Comm::set_processors` in src/comm.cpp, `Input::comm_style` in src/input.cpp,
//! `Balance::command` in src/balance.cpp; LAMMPS 22 Jul 2025). sable runs one process: they are
//! checked word for word as LAMMPS checks them and change nothing but what LAMMPS itself does on
//! one process (the messages of `balance`, its wrap of the atoms into the box, its `out` file;
//! the refusal of a tiled communication with a contact history and newton on, at the run).

use crate::error::{Diag, Result};
use crate::fix::balance::{dumpout, options, shift_args};
use crate::input::args::Args;
use crate::sim::Sim;

/// `processors Px Py Pz [grid ...] [map ...] [part ...] [file ...]`.
pub fn processors(sim: &mut Sim, a: &Args) -> Result<()> {
    if sim.sys.domain.is_some() {
        return Err(Diag::new(
            "processors must come before the simulation box (as LAMMPS: Processors command after \
             simulation box is defined)",
        ));
    }
    a.count(3, usize::MAX, "Px Py Pz [keyword args ...]")?;
    let mut p = [0i64; 3];
    for (d, n) in p.iter_mut().enumerate() {
        if a.word(d, "a processor count")? != "*" {
            // (LAMMPS reads the counts as `int`)
            *n = a.int_range(d, 0, i32::MAX as i64, "* or a processor count (0 means *)")?;
        }
    }
    let product = p[0] as i128 * p[1] as i128 * p[2] as i128;
    if product != 0 && product != 1 {
        let d = (0..3).find(|&d| p[d] > 1).unwrap_or(0);
        return Err(Diag::new(format!(
            "this grid asks for {product} processes; sable runs one (as LAMMPS on one process: \
             Specified processors != physical processors)"
        ))
        .word(a.w[d].text.clone())
        .help("use * or 1 for each count"));
    }
    let mut numa = false;
    let mut cart = true;
    let mut k = 3;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "grid" => {
                let g = a.choice(
                    k + 1,
                    "a grid style",
                    &["onelevel", "twolevel", "numa", "custom"],
                )?;
                match g {
                    "twolevel" => {
                        if a.len() < k + 6 {
                            return Err(Diag::new("grid twolevel needs Nc Cx Cy Cz")
                                .word(a.w[k + 1].text.clone()));
                        }
                        let nc = a.int_min(k + 2, 1, "the cores per node (Nc > 0)")?;
                        let mut c = [0i64; 3];
                        for (d, n) in c.iter_mut().enumerate() {
                            if a.word(k + 3 + d, "a core count")? != "*" {
                                *n = a.int_min(k + 3 + d, 0, "* or a core count")?;
                            }
                        }
                        // LAMMPS ProcMap::twolevel_grid, at the box: one process is one core
                        if nc != 1 {
                            return Err(Diag::new(format!(
                                "{nc} cores per node on one process (as LAMMPS at the box: \
                                 Processors twogrid requires proc count be a multiple of core count)"
                            ))
                            .word(a.w[k + 2].text.clone()));
                        }
                        if let Some(d) = (0..3).find(|&d| c[d] > 1) {
                            return Err(Diag::new(
                                "a core grid larger than one process (as LAMMPS at the box: Could \
                                 not create twolevel 3d grid of processors)",
                            )
                            .word(a.w[k + 3 + d].text.clone()));
                        }
                        k += 6;
                    }
                    "custom" => {
                        let f = a.word(k + 2, "the custom grid file")?;
                        if std::fs::metadata(f).is_err() {
                            return Err(Diag::new(
                                "cannot open the custom grid file (as LAMMPS at the box: Cannot \
                                 open custom file)",
                            )
                            .word(f));
                        }
                        k += 3;
                    }
                    _ => {
                        numa = g == "numa";
                        if g == "onelevel" {
                            numa = false;
                        }
                        k += 2;
                    }
                }
            }
            "map" => {
                let m = a.choice(
                    k + 1,
                    "a map style",
                    &[
                        "cart",
                        "cart/reorder",
                        "xyz",
                        "xzy",
                        "yxz",
                        "yzx",
                        "zxy",
                        "zyx",
                    ],
                )?;
                cart = m == "cart";
                k += 2;
            }
            "part" => {
                if a.len() < k + 4 {
                    return Err(Diag::new("part needs Psend Precv cstyle").word("part"));
                }
                return Err(Diag::new(
                    "part couples partitions and sable runs one (as LAMMPS: Cannot use processors \
                     part command without using partitions)",
                )
                .word("part"));
            }
            "file" => {
                a.word(k + 1, "the output file name")?;
                k += 2;
            }
            _ => return Err(a.unknown_keyword(k, &["grid", "map", "part", "file"])),
        }
    }
    if numa && !cart {
        return Err(Diag::new(
            "grid numa takes only map cart (as LAMMPS: Processors grid numa and map style are \
             incompatible)",
        ));
    }
    sim.note_once(
        "processors: a one-process run has one grid, 1 by 1 by 1 (it becomes real with MPI)",
    );
    Ok(())
}

/// `comm_style brick|tiled` (further words are ignored, as LAMMPS ignores them).
pub fn comm_style(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.is_empty() {
        return Err(Diag::new("expected a communication style: brick or tiled"));
    }
    let s = a.choice(0, "a communication style", &["brick", "tiled"])?;
    sim.comm_tiled = s == "tiled";
    sim.note_once(
        "comm_style: a one-process run has no neighbor processes to communicate with (it becomes \
         real with MPI)",
    );
    Ok(())
}

/// `balance thresh style args ... [keyword value ...]`.
pub fn balance(sim: &mut Sim, a: &Args) -> Result<()> {
    // LAMMPS prints it before it reads a word
    sim.out.line("Balancing ...");
    a.count(
        2,
        usize::MAX,
        "thresh x|y|z|shift|rcb args ... [keyword value ...]",
    )?;
    let thresh = a.f64(0, "the imbalance threshold")?;
    #[derive(PartialEq)]
    enum Style {
        None,
        Xyz,
        Shift,
        Rcb,
    }
    let mut style = Style::None;
    let combine = |a: &Args, k: usize| {
        Diag::new("balance takes one style: x/y/z, shift or rcb (as LAMMPS: Must not combine multiple balancing styles)")
            .word(a.w[k].text.clone())
    };
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a balance style")? {
            "x" | "y" | "z" => {
                if style != Style::None && style != Style::Xyz {
                    return Err(combine(a, k));
                }
                style = Style::Xyz;
                let w = a.word(k + 1, "uniform or the cuts (none on one process)")?;
                // one process: no cut between processes, so nothing to read but `uniform`
                k += if w == "uniform" { 2 } else { 1 };
            }
            "shift" => {
                if style != Style::None {
                    return Err(combine(a, k));
                }
                style = Style::Shift;
                shift_args(a, k)?;
                k += 4;
            }
            "rcb" => {
                if style != Style::None {
                    return Err(combine(a, k));
                }
                style = Style::Rcb;
                k += 1;
            }
            _ => break,
        }
    }
    if style == Style::Rcb && !sim.comm_tiled {
        return Err(Diag::new(
            "balance rcb needs comm_style tiled (as LAMMPS: Balance rcb cannot be used with \
             comm_style brick)",
        )
        .word("rcb"));
    }
    let opts = options(sim, a, k)?;
    if let Some(path) = &opts.out {
        crate::fix::create_output_file(sim, path, "", "balance output")?;
    }
    // LAMMPS: pbc() and reset_box() of the atoms before it measures
    if let Some(d) = sim.sys.domain.as_mut() {
        d.pbc(&mut sim.sys.atoms);
        d.reset_box(&sim.sys.atoms);
    }
    let t0 = std::time::Instant::now();
    let natoms = sim.sys.atoms.len();
    // one process: its load over the mean load is 1.0 (LAMMPS imbalance_factor)
    let imbinit = 1.0;
    if imbinit >= thresh {
        if let Some(path) = &opts.out {
            crate::fix::append_output(path, &dumpout(&sim.sys, sim.sys.step))?;
        }
        if opts.weighted {
            sim.note_once(
                "balance with weights: sable does not print LAMMPS's weighted load statistics",
            );
        } else {
            let niter = if style == Style::Shift && natoms > 0 {
                1
            } else {
                0
            };
            let g8 = |v: f64| crate::printf::c_format("%.8g", v).unwrap_or_default();
            let load = g8(natoms as f64);
            let mut m = format!(
                " rebalancing time: {:.3} seconds\n  iteration count = {niter}\n  \
                 initial/final maximal load/proc = {load} {load}\n  \
                 initial/final imbalance factor  = 1 1\n",
                t0.elapsed().as_secs_f64()
            );
            if style != Style::Rcb {
                m += "  x cuts: 0 1\n  y cuts: 0 1\n  z cuts: 0 1\n";
            }
            sim.out.line(m.trim_end());
        }
    }
    sim.note_once("balance: a one-process run has nothing to balance (it becomes real with MPI)");
    Ok(())
}
