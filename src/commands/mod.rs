//! The command table: every input command sable accepts, in one place, with its status and the
//! function that executes it. A command that LAMMPS has but sable does not gets "not supported
//! yet", anything else "unknown command" with the closest valid name.

pub mod args;
mod control;
mod force;
pub(crate) mod modify;
mod output;
pub(crate) mod setup;
mod velocity;

pub(crate) use control::substitute_all;

use crate::error::{did_you_mean, Diag, Origin, Result};
use crate::input::lexer::Word;
use crate::sim::Sim;
use args::Args;
use indexmap::IndexMap;
use std::sync::OnceLock;

pub type Handler = fn(&mut Sim, &Args) -> Result<()>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Done,
    /// accepted, with the listed parts missing
    Partial(&'static str),
    /// a 2013 command: accepted, with the modern form it stands for
    Legacy(&'static str),
}

pub struct CommandSpec {
    pub name: &'static str,
    pub handler: Handler,
    /// needs a simulation box (after create_box / read_data / read_restart)
    pub needs_box: bool,
    pub status: Status,
    pub summary: &'static str,
}

macro_rules! cmd {
    ($name:expr, $h:path, $box:expr, $status:expr, $summary:expr) => {
        CommandSpec {
            name: $name,
            handler: $h,
            needs_box: $box,
            status: $status,
            summary: $summary,
        }
    };
}

pub fn table() -> &'static IndexMap<&'static str, CommandSpec> {
    use Status::*;
    static T: OnceLock<IndexMap<&'static str, CommandSpec>> = OnceLock::new();
    T.get_or_init(|| {
        let list = [
            // --- setup: units, box, atoms
            cmd!(
                "units",
                setup::units,
                false,
                Partial("lj and si only"),
                "unit system"
            ),
            cmd!(
                "atom_style",
                setup::atom_style,
                false,
                Partial("sphere only"),
                "per-atom attributes"
            ),
            cmd!(
                "dimension",
                setup::dimension,
                false,
                Partial("3 only"),
                "2d or 3d"
            ),
            cmd!("boundary", setup::boundary, false, Done, "p f s m per face"),
            cmd!(
                "newton",
                setup::newton,
                false,
                Done,
                "accepted; sable computes each pair once"
            ),
            cmd!(
                "communicate",
                setup::communicate,
                false,
                Legacy("comm_modify mode single vel yes"),
                "2013 name of comm_modify"
            ),
            cmd!(
                "comm_modify",
                setup::comm_modify,
                false,
                Partial("mode single, vel, cutoff"),
                "communication settings"
            ),
            cmd!(
                "atom_modify",
                setup::atom_modify,
                false,
                Partial("map, sort accepted"),
                "atom map and sorting"
            ),
            cmd!(
                "package",
                setup::package,
                false,
                Partial("omp: the number of threads; other packages ignored"),
                "accelerator package settings"
            ),
            cmd!(
                "lattice",
                setup::lattice,
                false,
                Partial("none sc bcc fcc diamond, spacing only"),
                "lattice for units lattice"
            ),
            cmd!(
                "region",
                setup::region,
                false,
                Partial("block cylinder sphere plane union intersect"),
                "geometric region"
            ),
            cmd!(
                "create_box",
                setup::create_box,
                false,
                Done,
                "simulation box from a region"
            ),
            cmd!(
                "create_atoms",
                setup::create_atoms,
                true,
                Partial("single"),
                "create atoms"
            ),
            cmd!(
                "read_data",
                crate::io::data::read_data_cmd,
                false,
                Partial("atom_style sphere"),
                "atoms from a data file"
            ),
            cmd!(
                "write_data",
                crate::io::data::write_data_cmd,
                true,
                Partial("atom_style sphere"),
                "atoms to a data file"
            ),
            cmd!(
                "set",
                setup::set,
                true,
                Partial("diameter density mass omega vx vy vz type"),
                "per-atom values"
            ),
            cmd!("velocity", velocity::velocity, true, Done, "velocities"),
            cmd!(
                "delete_atoms",
                setup::delete_atoms,
                true,
                Partial("group, region, overlap; compress"),
                "delete atoms"
            ),
            cmd!(
                "displace_atoms",
                setup::displace_atoms,
                true,
                Partial("move, random; units"),
                "move atoms"
            ),
            cmd!(
                "group",
                setup::group,
                true,
                Partial("id type region delete clear"),
                "named sets of atoms"
            ),
            cmd!(
                "mass",
                setup::mass,
                true,
                Done,
                "refused for atom_style sphere (per-atom mass)"
            ),
            // --- force field, neighbors, time
            cmd!(
                "pair_style",
                force::pair_style,
                false,
                Partial("gran/hooke gran/hooke/history gran/hertz/history"),
                "pairwise interaction"
            ),
            cmd!(
                "pair_coeff",
                force::pair_coeff,
                true,
                Done,
                "per type pair coefficients"
            ),
            cmd!(
                "neighbor",
                force::neighbor,
                false,
                Done,
                "skin and build style"
            ),
            cmd!(
                "neigh_modify",
                force::neigh_modify,
                false,
                Partial("delay every check once"),
                "neighbor rebuild rules"
            ),
            cmd!("timestep", force::timestep, false, Done, "time step"),
            cmd!(
                "reset_timestep",
                force::reset_timestep,
                true,
                Done,
                "set the step counter"
            ),
            // --- fixes and computes
            cmd!(
                "fix",
                modify::fix,
                true,
                Partial("see fix styles"),
                "operations applied during the run"
            ),
            cmd!("unfix", modify::unfix, false, Done, "delete a fix"),
            cmd!(
                "compute",
                modify::compute,
                true,
                Partial("see compute styles"),
                "computed quantities"
            ),
            cmd!(
                "uncompute",
                modify::uncompute,
                false,
                Done,
                "delete a compute"
            ),
            cmd!(
                "compute_modify",
                modify::compute_modify,
                false,
                Partial("dynamic/dof, extra/dof (and 2013 dynamic)"),
                "compute settings"
            ),
            // --- output
            cmd!(
                "thermo",
                output::thermo,
                false,
                Done,
                "thermo output interval"
            ),
            cmd!(
                "thermo_style",
                output::thermo_style,
                false,
                Partial("custom, one"),
                "thermo columns"
            ),
            cmd!(
                "thermo_modify",
                output::thermo_modify,
                false,
                Partial("norm lost flush format temp"),
                "thermo options"
            ),
            cmd!(
                "dump",
                output::dump,
                true,
                Partial("xyz custom"),
                "per-atom output"
            ),
            cmd!(
                "dump_modify",
                output::dump_modify,
                false,
                Partial("sort format first every element"),
                "dump options"
            ),
            cmd!("undump", output::undump, false, Done, "delete a dump"),
            cmd!(
                "write_dump",
                crate::io::dump::write_dump,
                true,
                Done,
                "write one dump snapshot now"
            ),
            cmd!(
                "restart",
                output::restart,
                false,
                Done,
                "periodic restart files"
            ),
            cmd!(
                "write_restart",
                output::write_restart,
                true,
                Done,
                "write a restart file now"
            ),
            cmd!(
                "read_restart",
                crate::io::restart::read_restart_cmd,
                false,
                Done,
                "state from a restart file"
            ),
            // --- control
            cmd!(
                "variable",
                control::variable,
                false,
                Partial("all but atom, atomfile, vector, python"),
                "variables"
            ),
            cmd!("print", control::print, false, Done, "print text"),
            cmd!(
                "include",
                control::include,
                false,
                Done,
                "read another input file"
            ),
            cmd!("echo", control::echo, false, Done, "echo commands"),
            cmd!(
                "label",
                control::label,
                false,
                Done,
                "a place a jump can go to"
            ),
            cmd!(
                "jump",
                control::jump,
                false,
                Done,
                "read on from a label, or another file (SELF: this one)"
            ),
            cmd!(
                "next",
                control::next,
                false,
                Done,
                "next value of index, loop, universe, uloop, file variables"
            ),
            cmd!(
                "if",
                control::if_then,
                false,
                Done,
                "if BOOLEAN then CMDS [elif BOOLEAN CMDS ...] [else CMDS]"
            ),
            cmd!("quit", control::quit, false, Done, "stop reading input"),
            cmd!(
                "clear",
                control::clear,
                false,
                Done,
                "delete the simulation; keep variables"
            ),
            cmd!(
                "shell",
                control::shell,
                false,
                Partial("cd, mkdir, rm, rmdir, mv, putenv; no other program"),
                "file-system commands"
            ),
            cmd!("log", control::log, false, Done, "switch the log file"),
            cmd!(
                "run",
                control::run,
                true,
                Partial("N, upto"),
                "run the dynamics"
            ),
        ];
        list.into_iter().map(|c| (c.name, c)).collect()
    })
}

/// LAMMPS commands sable knows of but does not implement yet.
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "angle_coeff",
    "angle_style",
    "angle_write",
    "balance",
    "bond_coeff",
    "bond_style",
    "bond_write",
    "change_box",
    "comm_style",
    "create_bonds",
    "delete_bonds",
    "dielectric",
    "dihedral_coeff",
    "dihedral_style",
    "dihedral_write",
    "dynamical_matrix",
    "fitpod",
    "fix_modify",
    "geturl",
    "group2ndx",
    "hyper",
    "improper_coeff",
    "improper_style",
    "info",
    "kim",
    "kspace_modify",
    "kspace_style",
    "labelmap",
    "mdi",
    "min_modify",
    "min_style",
    "minimize",
    "molecule",
    "ndx2group",
    "neb",
    "neb/spin",
    "pair_modify",
    "pair_write",
    "partition",
    "plugin",
    "prd",
    "processors",
    "python",
    "read_dump",
    "region2vmd",
    "replicate",
    "rerun",
    "reset_atom_ids",
    "reset_atoms",
    "reset_ids",
    "reset_mol_ids",
    "run_style",
    "special_bonds",
    "suffix",
    "tad",
    "temper",
    "temper/grem",
    "temper/npt",
    "third_order",
    "timer",
    "write_coeff",
];

/// Execute one command given as words (the first is the command name).
pub fn execute(sim: &mut Sim, origin: &Origin, words: &[Word]) -> Result<()> {
    let name = words[0].text.as_str();
    let spec = match table().get(name) {
        Some(s) => s,
        None => {
            let d = if NOT_YET.contains(&name) {
                Diag::new("sable does not support this LAMMPS command yet")
                    .word(name)
                    .help("see docs/commands.md for what is supported")
            } else {
                let mut d = Diag::new("unknown command").word(name);
                if let Some(h) = did_you_mean(name, table().keys().copied()) {
                    d = d.help(h);
                }
                d
            };
            return Err(Diag {
                origin: Some(origin.clone()),
                ..d
            });
        }
    };
    if spec.needs_box && sim.domain.is_none() {
        return Err(Diag::new(
            "this command needs a simulation box: use create_box, read_data or read_restart first",
        )
        .in_command(origin, name));
    }
    let args = Args {
        cmd: name,
        w: &words[1..],
        origin,
    };
    sim.current = Some((origin.clone(), name.to_string()));
    if !crate::input::CONTROL_COMMANDS.contains(&name) {
        sim.control.activity += 1;
    }
    sim.control.executed += 1;
    if let Some(b) = sim.control.budget.filter(|&b| sim.control.executed > b) {
        return Err(Diag::new(format!(
            "more than {b} commands executed: the command budget of this run is spent (a loop that never ends?)"
        ))
        .in_command(origin, name));
    }
    (spec.handler)(sim, &args).map_err(|e| e.in_command(origin, name))
}
