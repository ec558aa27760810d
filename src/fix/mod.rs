//! `fix`: the styles sable implements, in one table, and the per-step hooks the engine calls in
//! LAMMPS's order (`Verlet::run`: initial_integrate, pre_exchange on rebuild steps, post_force,
//! final_integrate).

pub mod ave_atom;
pub mod ave_chunk;
pub mod ave_time;
pub mod every;
pub mod freeze;
pub mod granular;
pub mod gravity;
pub mod move_fix;
pub mod nve_sphere;
pub mod pour;
pub mod print;
pub mod wall_gran;
pub mod wall_gran_region;

use crate::error::Origin;
use indexmap::IndexMap;
use std::sync::OnceLock;

#[derive(Clone, Debug, PartialEq)]
pub enum FixKind {
    NveSphere(nve_sphere::NveSphere),
    Nve(nve_sphere::Nve),
    Freeze(freeze::Freeze),
    Gravity(gravity::Gravity),
    WallGran(Box<wall_gran::WallGran>),
    WallGranRegion(Box<wall_gran_region::WallGranRegion>),
    Pour(Box<pour::PourFix>),
    Move(Box<move_fix::Move>),
    AveTime(Box<ave_time::AveTime>),
    AveChunk(Box<ave_chunk::AveChunk>),
    AveAtom(Box<ave_atom::AveAtom>),
    Print(Box<print::Print>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fix {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: String,
    pub kind: FixKind,
    pub origin: Origin,
    /// the command's words after `fix` (for restart files: whether a resumed run has the same
    /// forces as the run that wrote the file)
    pub text: String,
}

impl Fix {
    /// The key of this fix's per-atom arrays in [`crate::atoms::Atoms::extra`].
    pub fn extra_key(&self) -> String {
        format!("fix:{}", self.id)
    }
}

pub struct FixSpec {
    pub name: &'static str,
    pub summary: &'static str,
    /// the 2025 syntax, for docs
    pub usage: &'static str,
}

/// Every fix style sable implements.
pub fn styles() -> &'static IndexMap<&'static str, FixSpec> {
    static T: OnceLock<IndexMap<&'static str, FixSpec>> = OnceLock::new();
    T.get_or_init(|| {
        let mut m = IndexMap::new();
        for s in [
            FixSpec {
                name: "nve/sphere",
                summary: "velocity-Verlet for position, velocity and angular velocity",
                usage: "fix ID group nve/sphere [disc]",
            },
            FixSpec {
                name: "nve",
                summary: "velocity-Verlet for position and velocity (angular velocity kept as it is)",
                usage: "fix ID group nve",
            },
            FixSpec {
                name: "freeze",
                summary: "beads held still: zero force and torque; contacts with them use the other bead's mass",
                usage: "fix ID group freeze",
            },
            FixSpec {
                name: "gravity",
                summary: "gravitational force m g",
                usage: "fix ID group gravity magnitude vector x y z | spherical phi theta | chute angle",
            },
            FixSpec {
                name: "wall/gran",
                summary: "frictional plane and z-cylinder walls (2013 and 2025 syntax), wiggle and shear",
                usage: "fix ID group wall/gran model params xplane|yplane|zplane lo hi | zcylinder R [wiggle dim A T] [shear dim v]",
            },
            FixSpec {
                name: "wall/gran/region",
                summary: "the surface of a static block or cylinder region as a frictional wall (2013 and 2025 syntax), per-face contact history",
                usage: "fix ID group wall/gran/region model params region RID",
            },
            FixSpec {
                name: "move",
                summary: "prescribed motion of a group: linear, wiggle, or equal-style variables for displacement and velocity",
                usage: "fix ID group move linear Vx Vy Vz | wiggle Ax Ay Az period | variable v_dx v_dy v_dz v_vx v_vy v_vz [units box|lattice]",
            },
            FixSpec {
                name: "pour",
                summary: "pour granular particles into a region, LAMMPS's random stream",
                usage: "fix ID group pour N type seed keyword values ...",
            },
            FixSpec {
                name: "ave/time",
                summary: "time averages of global values (computes, fixes, equal-style variables) to a file and to f_ID; mode scalar or vector, ave one/running/window",
                usage: "fix ID group ave/time Nevery Nrepeat Nfreq c_ID c_ID[i] f_ID v_name ... [mode scalar|vector] [ave one|running|window M] [start S] [file F] [format F] [title1 T]",
            },
            FixSpec {
                name: "ave/chunk",
                summary: "per-chunk (layer) averages of per-atom values over a compute chunk/atom, to a file; norm all/sample/none, ave one/running/window",
                usage: "fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID vx ... density/number density/mass mass temp c_ID f_ID [norm all|sample|none] [ave ...] [adof N] [cdof N] [file F] [format F] [title1 T]",
            },
            FixSpec {
                name: "ave/atom",
                summary: "per-atom time averages (x..fz, per-atom computes and fixes), read as f_ID by dumps and compute reduce",
                usage: "fix ID group ave/atom Nevery Nrepeat Nfreq x vx fx c_ID c_ID[i] f_ID ...",
            },
            FixSpec {
                name: "print",
                summary: "print a text with its variables and formulas substituted every N steps, to screen and file",
                usage: "fix ID group print N \"text\" [file F | append F] [screen yes|no] [title T]",
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
}

/// Fix styles LAMMPS has that sable does not implement yet.
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "accelerate/cos",
    "acks2/reaxff",
    "adapt",
    "adapt/fep",
    "add/heat",
    "addforce",
    "addtorque",
    "alchemy",
    "amoeba/bitorsion",
    "amoeba/pitorsion",
    "append/atoms",
    "atc",
    "atom/swap",
    "ave/correlate",
    "ave/correlate/long",
    "ave/grid",
    "ave/histo",
    "ave/histo/weight",
    "ave/moments",
    "aveforce",
    "balance",
    "bocs",
    "bond/break",
    "bond/create",
    "bond/create/angle",
    "bond/react",
    "bond/swap",
    "box/relax",
    "brownian",
    "brownian/asphere",
    "brownian/sphere",
    "charge/regulation",
    "cmap",
    "colvars",
    "controller",
    "damping/cundall",
    "deform",
    "deform/pressure",
    "deposit",
    "dpd/energy",
    "drag",
    "drude",
    "drude/transform/direct",
    "drude/transform/inverse",
    "dt/reset",
    "edpd/source",
    "efield",
    "efield/lepton",
    "efield/tip4p",
    "ehex",
    "electrode/conp",
    "electrode/conq",
    "electrode/thermo",
    "electron/stopping",
    "electron/stopping/fit",
    "enforce2d",
    "eos/cv",
    "eos/table",
    "eos/table/rx",
    "evaporate",
    "external",
    "ffl",
    "filter/corotate",
    "flow/gauss",
    "gcmc",
    "gjf",
    "gld",
    "gle",
    "grem",
    "halt",
    "heat",
    "heat/flow",
    "hmc",
    "hyper/global",
    "hyper/local",
    "imd",
    "indent",
    "ipi",
    "langevin",
    "langevin/drude",
    "langevin/eff",
    "langevin/spin",
    "lb/fluid",
    "lb/momentum",
    "lb/viscous",
    "lineforce",
    "manifoldforce",
    "mdi/qm",
    "mdi/qmmm",
    "meso/move",
    "mol/swap",
    "momentum",
    "momentum/chunk",
    "msst",
    "mvv/dpd",
    "mvv/edpd",
    "mvv/tdpd",
    "neb",
    "neb/spin",
    "neighbor/swap",
    "nonaffine/displacement",
    "nph",
    "nph/asphere",
    "nph/body",
    "nph/eff",
    "nph/sphere",
    "nphug",
    "npt",
    "npt/asphere",
    "npt/body",
    "npt/cauchy",
    "npt/eff",
    "npt/sphere",
    "npt/uef",
    "numdiff",
    "numdiff/virial",
    "nve/asphere",
    "nve/asphere/noforce",
    "nve/awpmd",
    "nve/body",
    "nve/bpm/sphere",
    "nve/dot",
    "nve/dotc/langevin",
    "nve/eff",
    "nve/limit",
    "nve/line",
    "nve/manifold/rattle",
    "nve/noforce",
    "nve/spin",
    "nve/tri",
    "nvk",
    "nvt",
    "nvt/asphere",
    "nvt/body",
    "nvt/eff",
    "nvt/manifold/rattle",
    "nvt/sllod",
    "nvt/sllod/eff",
    "nvt/sphere",
    "nvt/uef",
    "oneway",
    "orient/bcc",
    "orient/eco",
    "orient/fcc",
    "pafi",
    "pair",
    "phonon",
    "pimd",
    "pimd/langevin",
    "pimd/langevin/bosonic",
    "pimd/nvt",
    "pimd/nvt/bosonic",
    "planeforce",
    "plumed",
    "poems",
    "polarize/bem/gmres",
    "polarize/bem/icc",
    "polarize/functional",
    "precession/spin",
    "press/berendsen",
    "press/langevin",
    "propel/self",
    "property/atom",
    "python/invoke",
    "python/move",
    "qbmsst",
    "qeq/comb",
    "qeq/ctip",
    "qeq/dynamic",
    "qeq/fire",
    "qeq/point",
    "qeq/reaxff",
    "qeq/rel/reaxff",
    "qeq/shielded",
    "qeq/slater",
    "qmmm",
    "qtb",
    "qtpie/reaxff",
    "rattle",
    "reaxff/bonds",
    "reaxff/species",
    "recenter",
    "restrain",
    "rheo",
    "rheo/oxidation",
    "rheo/pressure",
    "rheo/thermal",
    "rheo/viscosity",
    "rhok",
    "rigid",
    "rigid/meso",
    "rigid/nph",
    "rigid/nph/small",
    "rigid/npt",
    "rigid/npt/small",
    "rigid/nve",
    "rigid/nve/small",
    "rigid/nvt",
    "rigid/nvt/small",
    "rigid/small",
    "rx",
    "saed/vtk",
    "set",
    "setforce",
    "setforce/spin",
    "sgcmc",
    "shake",
    "shardlow",
    "smd",
    "smd/adjust_dt",
    "smd/integrate_tlsph",
    "smd/integrate_ulsph",
    "smd/move_tri_surf",
    "smd/setvel",
    "smd/wall_surface",
    "sph",
    "sph/stationary",
    "spring",
    "spring/chunk",
    "spring/rg",
    "spring/self",
    "srd",
    "store/force",
    "store/state",
    "tdpd/source",
    "temp/berendsen",
    "temp/csld",
    "temp/csvr",
    "temp/rescale",
    "temp/rescale/eff",
    "tfmc",
    "tgnpt/drude",
    "tgnvt/drude",
    "thermal/conductivity",
    "ti/spring",
    "tmd",
    "ttm",
    "ttm/grid",
    "ttm/mod",
    "tune/kspace",
    "vector",
    "viscosity",
    "viscous",
    "viscous/sphere",
    "wall/body/polygon",
    "wall/body/polyhedron",
    "wall/colloid",
    "wall/ees",
    "wall/flow",
    "wall/harmonic",
    "wall/lepton",
    "wall/lj1043",
    "wall/lj126",
    "wall/lj93",
    "wall/morse",
    "wall/piston",
    "wall/reflect",
    "wall/reflect/stochastic",
    "wall/region",
    "wall/region/ees",
    "wall/srd",
    "wall/table",
    "widom",
];

/// Create (truncate) an output file of a fix and write its header (LAMMPS opens the file and
/// writes the header when the fix is defined).
pub fn create_output_file(
    sim: &mut crate::sim::Sim,
    path: &str,
    header: &str,
    what: &str,
) -> crate::error::Result<()> {
    // `sable check` keeps it for the deck's readers, writing nothing (src/io/scratch.rs)
    if crate::io::scratch::write(path, header.as_bytes(), false) {
        return Ok(());
    }
    crate::io::dump::ensure_parent_dir(sim, path, what)?;
    crate::io::files::lock_for_run(sim, path)?;
    std::fs::write(path, header).map_err(|e| {
        crate::error::Diag::new(format!("cannot open the {what} file: {e}")).word(path)
    })
}

/// Append one output to a fix's file (opened and closed each time: outputs are rare, and
/// nothing stays in a buffer if the run stops).
pub fn append_output(path: &str, text: &str) -> crate::error::Result<()> {
    use std::io::Write;
    if crate::io::scratch::write(path, text.as_bytes(), true) {
        return Ok(());
    }
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|e| {
            crate::error::Diag::new(format!("cannot write the output file: {e}")).word(path)
        })
}

fn find<'a>(sim: &'a crate::sim::Sim, id: &str) -> crate::error::Result<&'a Fix> {
    sim.fixes.get(id).ok_or_else(|| {
        let mut d = crate::error::Diag::new("no fix with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.fixes.keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        d
    })
}

/// Per-atom columns of fix `id` (0: a per-atom vector), or an error when it has none.
pub fn peratom_columns(sim: &crate::sim::Sim, id: &str) -> crate::error::Result<usize> {
    let f = find(sim, id)?;
    match &f.kind {
        FixKind::AveAtom(a) => Ok(a.ncols()),
        _ => Err(crate::error::Diag::new(format!(
            "fix {id} ({}) gives no per-atom values",
            f.style
        ))),
    }
}

/// The per-atom values of fix `id` (`fix ave/atom`: its last average). LAMMPS lets only
/// readers on multiples of Nfreq read it (between, the array holds partial sums).
pub fn peratom(
    sim: &mut crate::sim::Sim,
    id: &str,
) -> crate::error::Result<crate::compute::eval::PerAtom> {
    let f = find(sim, id)?;
    let ncols = peratom_columns(sim, id)?;
    if let FixKind::AveAtom(a) = &f.kind {
        if sim.running && sim.sys.step % a.every.nfreq != 0 {
            return Err(crate::error::Diag::new(format!(
                "fix {id} (ave/atom) is read on step {}, not a multiple of its Nfreq {} (LAMMPS: not computed at compatible time)",
                sim.sys.step, a.every.nfreq
            ))
            .word(id));
        }
    }
    let n = sim.sys.atoms.len();
    let width = ncols.max(1);
    let data = match sim.sys.atoms.extra(&f.extra_key()) {
        Some(e) if e.data.len() == n * width => e.data.clone(),
        _ => vec![0.0; n * width],
    };
    Ok(crate::compute::eval::PerAtom { ncols, data })
}

/// (global scalar?, global vector length) of fix `id`.
pub fn global_shape(sim: &crate::sim::Sim, id: &str) -> crate::error::Result<(bool, usize)> {
    let f = find(sim, id)?;
    Ok(match &f.kind {
        FixKind::Pour(_) => (true, 0),
        FixKind::AveTime(t) => t.shape(),
        _ => (false, 0),
    })
}

/// `f_ID` (None) or `f_ID[i]` (0-based): a fix's global scalar or vector element. `fix pour`
/// gives the beads inserted so far; `fix ave/time` its last average (0 before the first).
pub fn global(
    sim: &mut crate::sim::Sim,
    id: &str,
    idx: Option<usize>,
) -> crate::error::Result<f64> {
    use crate::error::Diag;
    let f = find(sim, id)?;
    let (scalar, vector) = global_shape(sim, id)?;
    let word = match idx {
        None => format!("f_{id}"),
        Some(i) => format!("f_{id}[{}]", i + 1),
    };
    match idx {
        None if !scalar => {
            return Err(Diag::new(if vector > 0 {
                format!("fix {id} ({}) gives a global vector of {vector}: write f_{id}[1] .. f_{id}[{vector}]", f.style)
            } else {
                format!("fix {id} ({}) computes no global scalar", f.style)
            })
            .word(word))
        }
        Some(i) if i >= vector => {
            return Err(Diag::new(if vector > 0 {
                format!("fix {id} ({}) has a global vector of {vector}: index {} is beyond it", f.style, i + 1)
            } else {
                format!("fix {id} ({}) has no global vector", f.style)
            })
            .word(word))
        }
        _ => {}
    }
    Ok(match &f.kind {
        FixKind::Pour(p) => p.pour.as_ref().map_or(0.0, |p| p.inserted() as f64),
        FixKind::AveTime(t) => t.global(idx),
        _ => unreachable!("global_shape lists the fixes with global values"),
    })
}

/// Whether `f_ID` / `f_ID[i]` is extensive (thermo divides it by the atom count under `norm
/// yes`): `fix ave/time` inherits it from its inputs.
pub fn extensive(sim: &crate::sim::Sim, id: &str, idx: Option<usize>) -> bool {
    match sim.fixes.get(id).map(|f| &f.kind) {
        Some(FixKind::AveTime(t)) => {
            let k = if t.vector_mode { 0 } else { idx.unwrap_or(0) };
            match t.inputs.get(k) {
                Some(ave_time::Input::Compute(c, _)) => {
                    sim.computes.get(c).is_some_and(|c| c.extensive())
                }
                Some(ave_time::Input::Fix(f, i)) if f != id => extensive(sim, f, *i),
                _ => false,
            }
        }
        _ => false,
    }
}

/// Run setup for the output fixes (LAMMPS `init`): schedules left behind start again.
pub fn init_output_fixes(sim: &mut crate::sim::Sim) {
    let step = sim.sys.step;
    for f in sim.fixes.values_mut() {
        match &mut f.kind {
            FixKind::AveTime(t) => t.every.init(step),
            FixKind::AveChunk(t) => t.every.init(step),
            FixKind::AveAtom(t) => t.every.init(step),
            FixKind::Print(p) => p.init(step),
            _ => {}
        }
    }
}

/// `Modify::end_of_step` (after final_integrate, before output), and the fixes' `setup`, which
/// LAMMPS's output fixes make an end_of_step call: every output fix in definition order.
pub fn end_of_step(sim: &mut crate::sim::Sim) -> crate::error::Result<()> {
    for k in 0..sim.fixes.len() {
        sim.read_epoch += 1;
        let f = &mut sim.fixes[k];
        let bit = f.groupbit;
        // the fix's state is taken out while it reads the rest of the deck, then put back
        match &mut f.kind {
            FixKind::AveTime(b) => {
                let mut st = std::mem::take(&mut **b);
                let r = st.end_of_step(sim);
                if let FixKind::AveTime(b) = &mut sim.fixes[k].kind {
                    **b = st;
                }
                r?
            }
            FixKind::AveChunk(b) => {
                let mut st = std::mem::take(&mut **b);
                let r = st.end_of_step(sim, bit);
                if let FixKind::AveChunk(b) = &mut sim.fixes[k].kind {
                    **b = st;
                }
                r?
            }
            FixKind::AveAtom(b) => {
                let mut st = std::mem::take(&mut **b);
                let id = sim.fixes[k].id.clone();
                let r = st.end_of_step(sim, &id, bit);
                if let FixKind::AveAtom(b) = &mut sim.fixes[k].kind {
                    **b = st;
                }
                r?
            }
            FixKind::Print(b) => {
                let mut st = std::mem::take(&mut **b);
                let r = st.end_of_step(sim);
                if let FixKind::Print(b) = &mut sim.fixes[k].kind {
                    **b = st;
                }
                r?
            }
            _ => {}
        }
    }
    Ok(())
}

/// LAMMPS's checks at run setup that readers of averaged values read them on the steps they are
/// made: "Thermo and fix not computed at compatible times", "Dump custom and fix not computed at
/// compatible times".
pub fn check_compatible(sim: &crate::sim::Sim) -> crate::error::Result<()> {
    use crate::error::Diag;
    let nfreq = |id: &str| match sim.fixes.get(id).map(|f| &f.kind) {
        Some(FixKind::AveTime(t)) => Some(t.every.nfreq),
        Some(FixKind::AveAtom(t)) => Some(t.every.nfreq),
        _ => None,
    };
    for (_, c) in &sim.thermo.cols {
        if let crate::io::thermo::Col::Fix(id, _) = c {
            if let Some(n) = nfreq(id) {
                if sim.thermo.every > 0 && sim.thermo.every % n != 0 {
                    return Err(Diag::new(format!(
                        "thermo every {} steps reads fix {id}, which averages every {n} steps: make the thermo interval a multiple of {n} (LAMMPS: Thermo and fix {id} not computed at compatible times)",
                        sim.thermo.every
                    ))
                    .word(format!("f_{id}")));
                }
            }
        }
    }
    for d in sim.dumps.values() {
        if let crate::io::dump::Style::Custom(cols) = &d.style {
            for (name, c) in cols {
                if let crate::io::dump::Column::Fix(id, _) = c {
                    if let Some(n) = nfreq(id) {
                        if d.every % n != 0 {
                            return Err(Diag::new(format!(
                                "dump {} every {} steps reads fix {id}, which averages every {n} steps: make the dump interval a multiple of {n} (LAMMPS: Dump custom and fix not computed at compatible times)",
                                d.id, d.every
                            ))
                            .word(name.clone()));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}
