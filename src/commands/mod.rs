//! The command table: every input command sable accepts, in one place, with its status, the
//! function that executes it and its notes (docs/commands.md is generated from it: [`doc`]). A
//! command that LAMMPS has but sable does not gets "not supported yet", anything else "unknown
//! command" with the closest valid name.

mod change_box;
mod control;
mod create_atoms;
mod create_box;
pub(crate) mod delete_atoms;
mod displace_atoms;
pub mod doc;
mod force;
pub(crate) mod group;
mod lattice;
mod mass;
pub(crate) mod modify;
mod molecule;
mod output;
mod parallel;
mod region;
mod replicate;
mod set;
pub(crate) mod settings;
mod velocity;

pub(crate) use control::substitute_all;

use crate::error::{did_you_mean, Diag, Origin, Result};
use crate::input::args::Args;
use crate::input::lexer::Word;
use crate::sim::Sim;
use indexmap::IndexMap;
use std::sync::OnceLock;

pub(crate) type Handler = fn(&mut Sim, &Args) -> Result<()>;

pub use crate::style::Status;

pub struct CommandSpec {
    pub name: &'static str,
    pub handler: Handler,
    /// needs a simulation box (after create_box / read_data / read_restart)
    pub needs_box: bool,
    pub status: Status,
    /// what the command does, in a few words
    pub summary: &'static str,
    /// what sable accepts and how it differs from LAMMPS: the notes of docs/commands.md,
    /// which `sable commands --markdown` writes from this table ([`doc`])
    pub notes: &'static str,
}

macro_rules! cmd {
    ($name:expr, $h:path, $box:expr, $status:expr, $summary:expr, $notes:expr) => {
        CommandSpec {
            name: $name,
            handler: $h,
            needs_box: $box,
            status: $status,
            summary: $summary,
            notes: $notes,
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
                settings::units,
                false,
                Partial,
                "unit system",
                "`lj`, `si`"
            ),
            cmd!(
                "atom_style",
                settings::atom_style,
                false,
                Partial,
                "per-atom attributes",
                "`sphere`"
            ),
            cmd!(
                "dimension",
                settings::dimension,
                false,
                Done,
                "2d or 3d",
                "`2` or `3`, before the box. In 2d, as LAMMPS: z must be periodic and its bounds straddle 0; atoms sit at z = 0 (create_atoms single and read_data refuse others, random puts them on the mid-plane, lattices fill the k = 0 plane); velocity create keeps vz = 0; temperatures count 2 (discs: 3) degrees of freedom per atom less 2; thermo vol and the pressure use the area; gravity and fix pour work in the xy plane (fix pour's `vel vxlo vxhi vy`); nothing interacts across z. `fix enforce2d` and `nve/sphere disc` for granular discs: tests/live/pour_2d.in and setup_2d.in against LAMMPS"
            ),
            cmd!(
                "boundary",
                settings::boundary,
                false,
                Done,
                "boundary conditions of each face of the box",
                "`p f s m`, one or two letters per dimension"
            ),
            cmd!(
                "processors",
                parallel::processors,
                false,
                Done,
                "the grid of MPI processes",
                "`Px Py Pz` (each `*` or a count, 0 meaning `*`) and `grid onelevel|twolevel Nc \
                Cx Cy Cz|numa|custom file`, `map cart|cart/reorder|xyz|xzy|yxz|yzx|zxy|zyx`, `part`, \
                `file`, checked as LAMMPS's `Comm::set_processors`; one process: a grid whose \
                product is not 1 refused (LAMMPS: Specified processors != physical processors), \
                as after the box; `part` refused (one partition); `grid numa` with a map other \
                than `cart` refused. A one-time note: nothing changes on one process. LAMMPS \
                refuses a twolevel grid of more than one core and an unreadable custom file when \
                it makes the box: sable refuses them at this command; LAMMPS's `file` map (with \
                the host name) is not written, nor the custom file read; 2d grids do not arise \
                (sable is 3d)"
            ),
            cmd!(
                "comm_style",
                parallel::comm_style,
                false,
                Done,
                "brick or tiled communication",
                "`brick`, `tiled` (further words ignored, as LAMMPS); a one-time note: nothing \
                changes on one process. LAMMPS stops a run with `tiled`, a contact-history pair \
                style and newton on at its first neighbor rebuild (Reverse comm fix variable not \
                yet supported by CommTiled); sable, with no ghost atoms, goes on and says so. \
                `balance rcb` and `fix balance rcb` need `tiled`"
            ),
            cmd!(
                "balance",
                parallel::balance,
                true,
                Done,
                "static load balancing",
                "`thresh` then `x|y|z uniform` (no cuts to give on one process), `shift dimstr \
                Niter stopthresh`, `rcb` (with `comm_style tiled`), one style only, and `weight`, \
                `sort`, `out`, `old`, checked as LAMMPS's `Balance::command` and `options`. On \
                one process: LAMMPS's `Balancing ...` line; the atoms wrapped into the box and a \
                shrink-wrapped box fitted to them, as LAMMPS; with thresh <= 1.0 (the imbalance \
                of one process is 1.0) LAMMPS's statistics lines (iterations, loads, imbalance \
                1 1, cuts 0 1) and the `out` file's one box; LAMMPS's `init()` output (its \
                neighbor list summary) is not printed, nor the statistics with weights"
            ),
            cmd!(
                "newton",
                settings::newton,
                false,
                Done,
                "Newton's third law across processors, on or off",
                "accepted; sable evaluates each pair once either way"
            ),
            cmd!(
                "communicate",
                settings::communicate,
                false,
                Legacy("comm_modify mode single vel yes"),
                "2013 name of comm_modify",
                ""
            ),
            cmd!(
                "comm_modify",
                settings::comm_modify,
                false,
                Partial,
                "communication settings",
                "`mode`, `vel`, `cutoff`, `group` accepted (no ghost atoms in sable)"
            ),
            cmd!(
                "atom_modify",
                settings::atom_modify,
                false,
                Partial,
                "atom map and sorting",
                "`map`, `first`, `id` accepted (`first` GROUP turns sorting off, as LAMMPS); `sort \
                Nfreq binsize` done as LAMMPS's `Atom::sort` (default 1000 0: at each setup and on \
                the first rebuild at or after every 1000th step, bins of half the neighbor cutoff \
                over the box, stable within a bin), so unsorted dumps list atoms in LAMMPS's \
                order; `sort 0 0` turns it off"
            ),
            cmd!(
                "package",
                settings::package,
                false,
                Partial,
                "accelerator package settings",
                "`package omp N`: the number of threads (0: `OMP_NUM_THREADS`, else every core), \
                as `-pk omp N` on the command line; other packages (`gpu`, `kokkos`, `intel`, \
                `opt`) and the omp keywords are accepted and ignored: sable has one engine, \
                threaded by itself. Results do not depend on the number of threads"
            ),
            cmd!(
                "lattice",
                lattice::lattice,
                false,
                Done,
                "lattice of points for create_atoms and units lattice",
                "every style (`none sc bcc fcc hcp diamond sq sq2 hex custom`), `origin`, \
                `orient`, `spacing`, `a1 a2 a3`, `basis`; the scale a reduced density in lj units, \
                the lattice constant otherwise; LAMMPS's transforms operation for operation \
                (reference/lammps/create_lattice: the same sites to the bit); not \
                `triclinic/general` (sable has no triclinic box)"
            ),
            cmd!(
                "region",
                region::region,
                false,
                Partial,
                "geometric region",
                "`block`, `sphere x y z R`, `plane px py pz nx ny nz` (the normal's side; scaled \
                by the lattice, then unit length), `union N IDs`, `intersect N IDs` (any / all of \
                the regions match, each with its own side; a bounding box when LAMMPS has one: \
                reference/lammps/regions, the same atoms to the bit) and `cylinder dim c1 c2 \
                radius lo hi` (axis `x y z`; lo/hi a number, `INF` or `EDGE`, as LAMMPS: not \
                `-INF`), `side in/out`, `units box/lattice`, `open N` (blocks 1 to 6, cylinders and \
                cones 1|2|3: lo end, hi end, side; a region with an open face matches every point \
                and serves as a wall, as LAMMPS); union and intersect take 2 regions or more; `prism xlo xhi ylo yhi zlo zhi xy xz yz` (LAMMPS's inverse edge \
                matrix and bounding box; a tilt refused along an infinite dimension); `move v_x \
                v_y v_z` (NULL allowed) and `rotate v_theta Px Py Pz Rx Ry Rz` (radians, about P and \
                the unit axis) with equal-style variables evaluated when a command uses the region \
                (create_atoms, group, set, delete_atoms, count() and the other region functions, \
                rmask): reference/lammps/regions_move, the same atoms to the bit; a moving region \
                has no bounding box, so create_atoms random in one draws in the whole box, as \
                LAMMPS does there; `cone dim c1 c2 radlo radhi lo hi` (scaled as a cylinder; \
                after lo `INF`/`EDGE`, hi is the box edge whatever number is written, and an `INF` \
                hi along y is the box edge, as LAMMPS 2025 reads them: sable warns) and \
                `ellipsoid x y z a b c`: reference/lammps/regions_cone, the same atoms to the bit; \
                `region ID delete`; moving regions inside a union or intersect move there. Not yet: \
                variable shapes (`v_` in sphere, cylinder, cone, ellipsoid); `fix \
                wall/gran/region` takes blocks, cylinders, cones, planes and spheres, static or moving, and unions \
                and intersects of them (its wall then moves with the regions, as LAMMPS's), `fix \
                pour` static blocks and cylinders"
            ),
            cmd!(
                "create_box",
                create_box::create_box,
                false,
                Done,
                "simulation box from a region",
                ""
            ),
            cmd!(
                "create_atoms",
                create_atoms::create_atoms,
                true,
                Partial,
                "create atoms",
                "`single` (`units`, `remap`); `box` and `region` on the lattice as LAMMPS's \
                `add_lattice` (loop order, region bounding box, the 1e-6 shift of periodic sides; \
                `basis M TYPE`); `random N SEED REGION|NULL` with `overlap`, `maxtry` (default \
                1000, as LAMMPS's code; its doc says 10), `units` (LAMMPS's generator, 30 warm-up \
                draws: the same atoms to the bit). New atoms: diameter 1, density 1. Not yet: \
                `mesh`, `mol`, `rotate`. `subset N SEED` and `ratio F SEED` (LAMMPS's RanMars \
                select_subset over the sites in loop order), `var V` with `set x|y|z INTERNAL` \
                (each site tested by an equal-style variable) with box and region: \
                reference/lammps/create_subset, the same atoms to the bit"
            ),
            cmd!(
                "read_data",
                output::read_data,
                false,
                Partial,
                "atoms from a data file",
                "atom_style sphere: header, `Atoms`, `Velocities`"
            ),
            cmd!(
                "write_data",
                output::write_data,
                true,
                Partial,
                "atoms to a data file",
                "atom_style sphere, with `Velocities`"
            ),
            cmd!(
                "set",
                set::set,
                true,
                Partial,
                "per-atom values",
                "`atom type group region` (atom IDs and types as `n`, `*`, `*n`, `n*`, `m*n`; \
                group's `a:b` refused, as LAMMPS refuses it: Invalid range string) with `diameter \
                density mass omega vx vy vz x y z type mol image` (`mol` with a `fix property/atom \
                mol`), each number of the first ten may be `v_name` of an atom-style variable \
                (evaluated for every atom first, as LAMMPS's varparse); `type/fraction T F SEED` \
                (the generator reset from each position, as LAMMPS), `type/ratio T F SEED` and \
                `type/subset T N SEED` (exactly floor(F n) or N of the selected atoms, LAMMPS's \
                RanMars select_subset): reference/lammps/set_values and deck_build, the same \
                beads to the bit. Not yet: the other atom styles' keywords"
            ),
            cmd!(
                "velocity",
                velocity::velocity,
                true,
                Done,
                "set, scale or ramp velocities",
                "`create` (LAMMPS's generator and draw order: `loop all` one triplet per atom ID \
                1..N, `loop local` after 100 warm-up draws, `loop geom` reset from each position; \
                `dist uniform/gaussian`, `mom`, `rot`, `sum`, `temp ID`), `set` (with `units`, \
                `sum`), `scale`, `ramp` (`sum`, `units`), `zero linear/angular`: velocities equal \
                to LAMMPS's to the bit (reference/lammps/velocity_create); `bias yes` and `rigid` \
                refused (no biased temperature computes, no rigid bodies)"
            ),
            cmd!(
                "delete_atoms",
                delete_atoms::delete_atoms,
                true,
                Partial,
                "delete atoms",
                "`group`, `region`, `overlap CUT G1 G2` (LAMMPS's rules: atom order, a full list, \
                the ID rule across periodic sides; atoms outside a fixed face are lost first, as \
                LAMMPS's set-up loses them; candidates from a cell list: 30,000 beads in 0.5 s), \
                `random fraction F yes|no` and `random count N yes|no` with a group, a region or \
                NULL and a seed (LAMMPS's generator and its `select_subset` for exact counts), \
                `variable V` (atom-style, nonzero deletes), the 2013 `porosity R F SEED` (legacy: \
                `random fraction F no all R SEED`), `compress yes/no` (yes: IDs 1..N in LAMMPS's \
                order after deletion; the contact history is then cleared); atoms deleted in \
                LAMMPS's order (the last atom takes a deleted atom's slot): \
                reference/lammps/deck_build and deck_edit, the same atoms to the bit. Not yet: \
                `bond`/`mol` (no molecules); `condense` is newer than LAMMPS 22 Jul 2025, which \
                refuses it, and so does sable"
            ),
            cmd!(
                "replicate",
                replicate::replicate,
                true,
                Done,
                "copy the system nx ny nz times into a larger box",
                "`replicate nx ny nz [bbox|bond/periodic]` as LAMMPS 22 Jul 2025 on one process: \
                the new box `boxlo + n L` (shrink-wrapped faces moved out by 1e-4 of the new \
                lengths), the images in LAMMPS's order (x outermost, z innermost, the old atoms \
                in order in each), IDs offset by `(iz ny nx + iy nx + ix) maxtag`, positions \
                unwrapped by the image flags, shifted and wrapped into the new box with new \
                image flags; type, groups, velocity, spin, radius and mass copied: \
                tests/replicate.rs, the same dump and thermo as LAMMPS to every digit. `bbox` \
                gives the same atoms (it only changes LAMMPS's split between processes); \
                `bond/periodic` replicates the wrapped positions with image flags zeroed, as \
                LAMMPS does (sable has no bonds for it to rebuild). Refused, as LAMMPS refuses \
                them, with fixes or computes that store per-atom data (move, ave/atom, \
                wall/gran, wall/gran/region, msd, displace/atom, an atomfile variable), with \
                the pair contact history once a run has set it up, and with a restart file's \
                per-atom fix data before a run"
            ),
            cmd!(
                "change_box",
                change_box::change_box,
                true,
                Partial,
                "change the box's size and faces",
                "orthogonal boxes: `x|y|z final|delta|scale|volume`, `boundary`, `ortho`, \
                `set`, `remap`, `units lattice|box`, applied in the order given as LAMMPS \
                applies them (final and delta in lattice spacings whenever an x, y or z \
                operation is there, as LAMMPS scales them; the box printed after each size \
                change; image flags of a dimension made non-periodic reset with LAMMPS's \
                warning; an m face's minimum becomes the box at the change); the atoms wrapped \
                and the shrink-wrapped faces brought to them before and after: tests/live_lammps.rs \
                `change_box_as_lammps`, the data files identical; an atom left outside a fixed \
                face is lost at the next run, as on LAMMPS's one process. `xy`/`xz`/`yz` and \
                `triclinic` refused: no triclinic boxes in sable"
            ),
            cmd!(
                "displace_atoms",
                displace_atoms::displace_atoms,
                true,
                Done,
                "move atoms",
                "`move` (numbers, equal- or atom-style `v_` variables, a dimension at a time as \
                LAMMPS), `ramp`, `random` (the generator reset from each position), `rotate` \
                (degrees, right-hand rule, on unwrapped positions; spins are not turned, as LAMMPS \
                does not turn them), `units`; atoms brought back into the periodic box at once \
                however far they went: reference/lammps/deck_build and deck_edit, the same atoms \
                to the bit"
            ),
            cmd!(
                "group",
                group::group,
                true,
                Partial,
                "named sets of atoms",
                "`region`, `type`, `id` (lists, ranges `a:b:c` without `*` as LAMMPS, comparisons), \
                `variable` (atom-style, non-zero), `subtract`, `union`, `intersect` (as LAMMPS: \
                subtract also takes the later groups' atoms out of a group that had them), \
                `empty`, `delete`, `clear` (not of all): tests/live_lammps.rs `group_forms_as_lammps`, \
                the same counts; `molecule` (lists, ranges, comparisons) and `include molecule` with \
                the molecule IDs of a `fix property/atom mol` (refused without, as LAMMPS); \
                `dynamic PARENT region R var V every N` (LAMMPS's FixGroup: updated at each run's \
                setup and on the steps that are multiples of N, before the post_force fixes; \
                refused as LAMMPS refuses them: itself or a dynamic parent, in subtract/union/\
                intersect, by fixes that do not allow one such as freeze, move, pour, the walls, \
                ave/atom, ave/chunk, print, by compute msd; `property` finds no custom vector, which \
                sable has none of) and `static` (keeps its atoms): tests/live_lammps.rs \
                `dynamic_groups_as_lammps`, the same counts and thermo rows"
            ),
            cmd!(
                "molecule",
                molecule::molecule,
                false,
                Partial,
                "molecule template for rigid bodies and fix pour",
                "native format: a title, `N atoms` (and `0 bonds`, ...: no topology), `M mass`, \
                `x y z com`, `ixx iyy izz ixy ixz iyz inertia`; sections `Coords`, `Types`, \
                `Diameters`, `Masses`, `Molecules`; keywords `offset`, `toff` (atom types), \
                `scale`. Center, molradius, mass, center of mass and inertia as LAMMPS's \
                `Molecule` computes them; LAMMPS's summary lines. Not yet: JSON files, several \
                files under one ID, type labels; bonds, charges, dipoles, bodies refused"
            ),
            cmd!(
                "mass",
                mass::mass,
                true,
                Done,
                "per-type mass",
                "refused for atom_style sphere, as LAMMPS (per-atom mass)"
            ),
            // --- force field, neighbors, time
            cmd!(
                "pair_style",
                force::pair_style,
                false,
                Partial,
                "pairwise interaction",
                "`gran/hooke`, `gran/hooke/history`, `gran/hertz/history` (with `limit_damping`), \
                `lubricate`, `hybrid` and `hybrid/overlay` of these (one granular style, lubricate \
                once)"
            ),
            cmd!(
                "pair_coeff",
                force::pair_coeff,
                true,
                Done,
                "per type pair coefficients",
                "type pairs (`* *`, ranges); `lubricate`: optional `cutinner cutoff`; in a hybrid \
                `pair_coeff I J STYLE [args]` or `none` (plain `hybrid`: the type pair takes this \
                style alone; `hybrid/overlay`: it is added)"
            ),
            cmd!(
                "neighbor",
                force::neighbor,
                false,
                Done,
                "skin and build style",
                "skin and style (`bin`; `nsq`/`multi` built as bin)"
            ),
            cmd!(
                "neigh_modify",
                force::neigh_modify,
                false,
                Partial,
                "neighbor rebuild rules",
                "`delay every check once page one binsize cluster`; `exclude type M N`, `exclude \
                group G1 G2`, `exclude none` (pairs left out of the list, in LAMMPS's order \
                otherwise); `exclude molecule/...` refused (no molecule IDs); `collection/type N \
                list...` and `collection/interval N cut...` with `neighbor multi`, checked as \
                LAMMPS checks them (each type in one collection, cutoffs increasing; the same \
                pairs either way); `include` not yet"
            ),
            cmd!("timestep", force::timestep, false, Done, "time step", ""),
            cmd!(
                "reset_timestep",
                force::reset_timestep,
                true,
                Done,
                "set the step counter",
                "`time` keyword; refused with a fix pour defined, as LAMMPS"
            ),
            // --- fixes and computes
            cmd!(
                "fix",
                modify::fix,
                false,
                Partial,
                "operations applied during the run",
                "see fix styles"
            ),
            cmd!("unfix", modify::unfix, false, Done, "delete a fix", ""),
            cmd!(
                "compute",
                modify::compute,
                true,
                Partial,
                "computed quantities",
                "see compute styles"
            ),
            cmd!(
                "uncompute",
                modify::uncompute,
                false,
                Done,
                "delete a compute",
                ""
            ),
            cmd!(
                "compute_modify",
                modify::compute_modify,
                false,
                Partial,
                "compute settings",
                "`dynamic/dof`, `extra/dof` (and the 2013 `dynamic`, `extra`)"
            ),
            // --- output
            cmd!(
                "thermo",
                output::thermo,
                false,
                Done,
                "thermo output interval",
                ""
            ),
            cmd!(
                "thermo_style",
                output::thermo_style,
                false,
                Partial,
                "thermo columns",
                "`one`, `custom` (keywords below)"
            ),
            cmd!(
                "thermo_modify",
                output::thermo_modify,
                false,
                Partial,
                "thermo options",
                "`norm lost flush format temp line warn lost/bond`"
            ),
            cmd!(
                "dump",
                output::dump,
                true,
                Partial,
                "per-atom and per-pair output",
                "`atom` (`id type xs ys zs`; `dump_modify scale`, `image`), `xyz`, `custom`, \
                `local` (`index` and the columns of pair/local and property/local, LAMMPS's \
                ENTRIES format with a space after each value); `.gz`; \
                `*` for one file per snapshot; a file of many frames is `FILE.part` until its \
                dump closes, and a run resumed from a restart file continues the files \
                (docs/running-the-report.md)"
            ),
            cmd!(
                "dump_modify",
                output::dump_modify,
                false,
                Partial,
                "dump options",
                "`sort format first every element append flush pad skip`, and `scale image` of a dump atom"
            ),
            cmd!("undump", output::undump, false, Done, "delete a dump", ""),
            cmd!(
                "write_dump",
                output::write_dump,
                true,
                Done,
                "write one dump snapshot now",
                "with `modify` keywords"
            ),
            cmd!(
                "restart",
                output::restart,
                false,
                Done,
                "periodic restart files",
                "`restart N root` (`*` or `.step` appended), `restart N f1 f2`, `restart 0`"
            ),
            cmd!(
                "write_restart",
                output::write_restart,
                true,
                Done,
                "write a restart file now",
                "sable's own format (docs/restart-format.md)"
            ),
            cmd!(
                "read_restart",
                output::read_restart,
                false,
                Done,
                "state from a restart file",
                "sable restart files; `*` picks the latest step"
            ),
            // --- control
            cmd!(
                "variable",
                control::variable,
                false,
                Partial,
                "variables",
                "`index`, `loop` (with `pad`), `world` (one value: sable runs one partition), \
                `universe`, `uloop` (as `index` and `loop` on one partition, with LAMMPS's \
                `Increment via next` line), `string`, `getenv`, `file`, `format`, `equal` (the \
                full formula language: src/input/expr/), `internal`, `timer`, `delete`; LAMMPS's \
                rules for an existing name (index, loop, world, universe, uloop, file: left as \
                they are, so `-var` wins; the others replace their own style and refuse another). \
                Group and region functions (`count mass xcm vcm fcm bound gyration ke angmom \
                torque inertia omega`) as LAMMPS's `Group`. `atom`: a formula per atom (x ... fz, \
                mass, radius, type, id, per-atom computes and fixes, gmask/rmask/grmask, other \
                atom-style variables), read as `v_name` by dump custom, compute reduce, fix \
                ave/chunk and ave/atom, and as `v_name[ID]` in formulas. `random()` and \
                `normal()` with LAMMPS's RanMars stream (created by the first call's seed). \
                `vector`: a list `[1,2,3]` or a formula element by element over compute, fix and \
                vector-variable vectors, read as `v_name[i]` (formulas, thermo, fix ave/time), \
                `sum(v_name)` ..., `${name}` (`[v1,v2,...]`, %.15g each, as LAMMPS), whole in fix \
                ave/time mode vector. `atomfile`: per-atom values read set by set (a count \
                line, then `ID value` lines), kept with the atoms (they follow renumbering), \
                read like an atom-style variable; `next` reads the next set \
                (reference/lammps/atomfile, identical). Not yet: `python`"
            ),
            cmd!(
                "print",
                control::print,
                false,
                Done,
                "print text",
                "`file`, `append`, `screen`, `universe`"
            ),
            cmd!(
                "include",
                control::include,
                false,
                Done,
                "read another input file",
                ""
            ),
            cmd!("echo", control::echo, false, Done, "echo commands", ""),
            cmd!(
                "label",
                control::label,
                false,
                Done,
                "a place a jump can go to",
                ""
            ),
            cmd!(
                "jump",
                control::jump,
                false,
                Done,
                "read on from a label, or another file (SELF: this one)",
                "`SELF` or a file, with a label (searched from the start of the file, without `$` \
                substitution, as LAMMPS); skipped once after `next` ran out of values; a jump that \
                comes back with nothing changed since it last ran (no variable moved on, no \
                command other than the control commands) is an error: the loop would never end"
            ),
            cmd!(
                "next",
                control::next,
                false,
                Done,
                "next value of index, loop, universe, uloop, file variables",
                "`index loop universe uloop file` variables, several at once (same style); a \
                variable with no value left is deleted and the next `jump` skipped"
            ),
            cmd!(
                "if",
                control::if_then,
                false,
                Done,
                "if BOOLEAN then CMDS [elif BOOLEAN CMDS ...] [else CMDS]",
                "`then`, `elif`, `else`; the Boolean as LAMMPS's (`== != < <= > >= && || |^ !`, \
                parentheses, words compared with `==`/`!=`); commands substituted when they run"
            ),
            cmd!(
                "quit",
                control::quit,
                false,
                Done,
                "stop reading input",
                "with an exit status"
            ),
            cmd!(
                "clear",
                control::clear,
                false,
                Done,
                "delete the simulation; keep variables",
                "everything but the variables, the log and the reader's state"
            ),
            cmd!(
                "shell",
                control::shell,
                false,
                Partial,
                "file-system commands",
                "`cd mkdir rm rmdir mv putenv` (a failure is a warning, as LAMMPS); no other \
                program is run"
            ),
            cmd!(
                "log",
                control::log,
                false,
                Done,
                "switch the log file",
                "with `append`"
            ),
            cmd!(
                "run",
                control::run,
                true,
                Partial,
                "run the dynamics",
                "`N`, `upto`, `start`, `stop`, `post`; `pre no` accepted (sable always does the \
                full setup: same physics to round-off); `every` not yet"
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
    "bond_coeff",
    "bond_style",
    "bond_write",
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
    "ndx2group",
    "neb",
    "neb/spin",
    "pair_modify",
    "pair_write",
    "partition",
    "plugin",
    "prd",
    "python",
    "read_dump",
    "region2vmd",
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
pub(crate) fn execute(sim: &mut Sim, origin: &Origin, words: &[Word]) -> Result<()> {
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
    if spec.needs_box && sim.sys.domain.is_none() {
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
    sim.read_epoch += 1;
    (spec.handler)(sim, &args).map_err(|e| e.in_command(origin, name))
}
