//! Output commands: thermo, thermo_style, thermo_modify, dump, dump_modify, undump, write_dump,
//! restart, write_restart, read_restart, read_data, write_data. The work is in `crate::io`,
//! which reaches the deck through `crate::io::OutputPointers`.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::{RestartSettings, Sim};

pub fn thermo(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::thermo::thermo_every(sim, a)
}
pub fn thermo_style(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::thermo::thermo_style(sim, a)
}
pub fn thermo_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::thermo::thermo_modify(sim, a)
}
pub fn dump(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::dump::dump(sim, a)
}
pub fn dump_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::dump::dump_modify(sim, a)
}
pub fn undump(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::dump::undump(sim, a)
}
pub fn write_dump(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::dump::write_dump(sim, a)
}
pub fn read_restart(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::restart::read_restart_cmd(sim, a)
}
pub fn read_data(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::data::read_data_cmd(sim, a)
}
pub fn write_data(sim: &mut Sim, a: &Args) -> Result<()> {
    crate::io::data::write_data_cmd(sim, a)
}

/// `restart 0`, `restart N root`, `restart N file1 file2` (LAMMPS appends `.*` to a root without
/// `*`, so `restart 5 myrst` writes `myrst.5`, `myrst.10`, ...).
pub fn restart(sim: &mut Sim, a: &Args) -> Result<()> {
    let n = a.int_min(0, 0, "the restart interval N (steps), 0 to stop")?;
    if n == 0 {
        a.count(1, 1, "0")?;
        sim.restart = None;
        return Ok(());
    }
    a.count(2, 3, "N root | N file1 file2")?;
    let mut roots: Vec<String> = Vec::new();
    for k in 1..a.len() {
        let w = a.word(k, "a file name")?;
        if w.contains('%') {
            return Err(
                Diag::new("sable writes one restart file per step: '%' is not supported").word(w),
            );
        }
        if w.ends_with(".mpiio") {
            return Err(Diag::new("MPI-IO restart files are not supported").word(w));
        }
        roots.push(w.to_string());
    }
    if roots.len() == 1 && !roots[0].contains('*') {
        roots[0].push_str(".*");
    }
    for r in roots.clone() {
        crate::pointers::ensure_parent_dir(sim, &r, "restart files")?;
        crate::files::lock_for_run(sim.check_mode, &r)?;
    }
    sim.restart = Some(RestartSettings {
        every: n,
        roots,
        toggle: 0,
    });
    Ok(())
}

pub fn write_restart(sim: &mut Sim, a: &Args) -> Result<()> {
    let f = a.word(0, "a file name")?;
    for k in 1..a.len() {
        match a.word(k, "a keyword")? {
            "noinit" => {}
            w @ ("fileper" | "nfile") => {
                return Err(Diag::new(
                    "sable writes a single restart file: this keyword is not supported",
                )
                .word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["noinit"])),
        }
    }
    let path = f.replace('*', &sim.sys.step.to_string());
    crate::pointers::ensure_parent_dir(sim, &path, "the restart file")?;
    crate::io::restart::write_file(sim, &path)
}
