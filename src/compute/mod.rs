//! `compute`: the styles sable implements, in one table, and their evaluation.
//!
//! LAMMPS creates three computes at start, `thermo_temp` (temp), `thermo_press` (pressure) and
//! `thermo_pe` (pe), which thermo output uses; sable does the same so that `compute_modify
//! thermo_temp ...` works as in LAMMPS.

pub mod attr;
pub mod cells;
pub mod chunk_atom;
pub mod eval;
pub mod local;
pub mod msd;
pub mod neighbors;
pub mod reduce;

use crate::atoms::Atoms;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use indexmap::IndexMap;
use std::sync::OnceLock;

#[derive(Clone, Debug, PartialEq)]
pub enum ComputeKind {
    /// `temp`: kinetic temperature. `dynamic`: recount the degrees of freedom at every
    /// evaluation (`compute_modify dynamic/dof yes`); otherwise they are counted at run setup.
    Temp {
        dynamic: bool,
        extra_dof: f64,
        dof: f64,
    },
    /// `pe`: potential energy (granular pair styles have none: 0)
    Pe,
    /// `pressure TEMP-ID`
    Pressure { temp: String },
    /// `ke`: translational kinetic energy of the group
    Ke,
    /// `erotate/sphere`: rotational kinetic energy 1/2 I w^2, I = 0.4 m R^2
    ErotateSphere,
    /// `stress/atom TEMP-ID virial`: per-atom stress times volume (6 values)
    StressAtom {
        temp: Option<String>,
        ke: bool,
        pair: bool,
        fix: bool,
    },
    /// `displace/atom`: displacement from the position when the compute was defined (4 values)
    DisplaceAtom,
    /// `msd [com yes]`: mean square displacement, a global vector of 4
    Msd(msd::Msd),
    /// `com`: centre of mass of the group, a global vector of 3 (`masstotal` from the run setup)
    Com { masstotal: f64 },
    /// `reduce MODE inputs...`
    Reduce(Box<reduce::Reduce>),
    /// `property/atom attributes...`
    PropertyAtom { attrs: Vec<attr::Attr> },
    /// `contact/atom [group2]`
    ContactAtom { group2: String },
    /// `coord/atom cutoff Rc [group G2] [types...]`
    CoordAtom(Box<neighbors::CoordAtom>),
    /// `chunk/atom bin/1d ...`
    ChunkAtom(Box<chunk_atom::ChunkAtom>),
    /// `pair/local values... [cutoff type|radius]`: one row per pair
    PairLocal {
        values: Vec<local::PairValue>,
        radius: bool,
    },
    /// `property/local patom1 patom2 ptype1 ptype2 [cutoff type|radius]`
    PropertyLocal {
        values: Vec<local::PropertyValue>,
        radius: bool,
    },
}

/// What a compute gives its readers (LAMMPS's `scalar_flag`, `size_vector`,
/// `size_peratom_cols`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    pub scalar: bool,
    /// length of the global vector, 0 for none
    pub vector: usize,
    /// per-atom values: Some(0) a per-atom vector, Some(n) n columns, None none
    pub peratom: Option<usize>,
    /// local values (a row per pair): Some(0) a local vector, Some(n) n columns, None none
    pub local: Option<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Compute {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: String,
    pub kind: ComputeKind,
}

pub struct ComputeSpec {
    pub name: &'static str,
    pub summary: &'static str,
}

pub fn styles() -> &'static IndexMap<&'static str, ComputeSpec> {
    static T: OnceLock<IndexMap<&'static str, ComputeSpec>> = OnceLock::new();
    T.get_or_init(|| {
        let mut m = IndexMap::new();
        for s in [
            ComputeSpec {
                name: "temp",
                summary: "kinetic temperature, global scalar",
            },
            ComputeSpec {
                name: "pe",
                summary: "potential energy (0 for granular pair styles), global scalar",
            },
            ComputeSpec {
                name: "pressure",
                summary: "pressure from a temperature compute, global scalar",
            },
            ComputeSpec {
                name: "ke",
                summary: "translational kinetic energy, global scalar (extensive)",
            },
            ComputeSpec {
                name: "erotate/sphere",
                summary: "rotational kinetic energy of spheres, global scalar (extensive)",
            },
            ComputeSpec {
                name: "stress/atom",
                summary: "per-atom stress times volume, 6 columns (xx yy zz xy xz yz)",
            },
            ComputeSpec {
                name: "displace/atom",
                summary: "per-atom displacement, 4 columns (dx dy dz |d|)",
            },
            ComputeSpec {
                name: "msd",
                summary: "mean square displacement from the positions at definition, global vector <dx2> <dy2> <dz2> <dr2>; `com yes` removes the drift of the group",
            },
            ComputeSpec {
                name: "com",
                summary: "centre of mass of the group (unwrapped), global vector of 3",
            },
            ComputeSpec {
                name: "reduce",
                summary: "sum, min, max, ave, sumsq, avesq, sumabs, aveabs or maxabs over the group of x..fz, per-atom computes, fixes and atom-style variables; a scalar for one input, else a vector",
            },
            ComputeSpec {
                name: "property/atom",
                summary: "per-atom attributes (id type mass x xu ix vx fx radius diameter omegax tqx ...): a vector for one, else columns",
            },
            ComputeSpec {
                name: "contact/atom",
                summary: "per-atom number of touching beads (distance <= sum of radii), optionally of a second group",
            },
            ComputeSpec {
                name: "coord/atom",
                summary: "per-atom number of neighbours closer than a cutoff (cutoff style), by type range and second group",
            },
            ComputeSpec {
                name: "pair/local",
                summary: "one row per pair closer than the pair cutoff: dist, eng, force, fx fy fz, p1..p10 of the granular single() (fs1 fs2 fs3 |fs| vn1 vn2 vn3 vt1 vt2 vt3); a local vector or array for dump local",
            },
            ComputeSpec {
                name: "property/local",
                summary: "the atom IDs and types (patom1 patom2 ptype1 ptype2) of the rows of pair/local, for dump local",
            },
            ComputeSpec {
                name: "chunk/atom",
                summary: "per-atom chunk index (bins along one, two or three of x, y, z: layers, maps, bricks; spherical or cylindrical shells; or the atom type) for fix ave/chunk; the number of chunks as a global scalar",
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
}

/// Compute styles LAMMPS has that sable does not implement yet.
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "ackland/atom",
    "adf",
    "aggregate/atom",
    "angle",
    "angle/local",
    "angmom/chunk",
    "ave/sphere/atom",
    "basal/atom",
    "body/local",
    "bond",
    "bond/local",
    "born/matrix",
    "centro/atom",
    "centroid/stress/atom",
    "chunk/spread/atom",
    "cluster/atom",
    "cna/atom",
    "cnp/atom",
    "com/chunk",
    "composition/atom",
    "count/type",
    "damage/atom",
    "dihedral",
    "dihedral/local",
    "dilatation/atom",
    "dipole",
    "dipole/chunk",
    "dipole/tip4p",
    "dipole/tip4p/chunk",
    "dpd",
    "dpd/atom",
    "edpd/temp/atom",
    "efield/atom",
    "efield/wolf/atom",
    "entropy/atom",
    "erotate/asphere",
    "erotate/rigid",
    "erotate/sphere/atom",
    "event/displace",
    "fabric",
    "fep",
    "fep/ta",
    "force/tally",
    "fragment/atom",
    "gaussian/grid/local",
    "global/atom",
    "group/group",
    "gyration",
    "gyration/chunk",
    "gyration/shape",
    "gyration/shape/chunk",
    "heat/flux",
    "heat/flux/tally",
    "heat/flux/virial/tally",
    "hexorder/atom",
    "hma",
    "improper",
    "improper/local",
    "inertia/chunk",
    "ke/atom",
    "ke/atom/eff",
    "ke/eff",
    "ke/rigid",
    "mliap",
    "momentum",
    "msd/chunk",
    "msd/nongauss",
    "nbond/atom",
    "omega/chunk",
    "orientorder/atom",
    "pace",
    "pair",
    "pe/atom",
    "pe/mol/tally",
    "pe/tally",
    "plasticity/atom",
    "pod/atom",
    "pod/global",
    "pod/local",
    "podd/atom",
    "pressure/alchemy",
    "pressure/cylinder",
    "pressure/uef",
    "property/chunk",
    "property/grid",
    "ptm/atom",
    "rattlers/atom",
    "rdf",
    "reaxff/atom",
    "reduce/chunk",
    "reduce/region",
    "rheo/property/atom",
    "rigid/local",
    "saed",
    "slcsa/atom",
    "slice",
    "smd/contact/radius",
    "smd/damage",
    "smd/hourglass/error",
    "smd/internal/energy",
    "smd/plastic/strain",
    "smd/plastic/strain/rate",
    "smd/rho",
    "smd/tlsph/defgrad",
    "smd/tlsph/dt",
    "smd/tlsph/num/neighs",
    "smd/tlsph/shape",
    "smd/tlsph/strain",
    "smd/tlsph/strain/rate",
    "smd/tlsph/stress",
    "smd/triangle/vertices",
    "smd/ulsph/effm",
    "smd/ulsph/num/neighs",
    "smd/ulsph/strain",
    "smd/ulsph/strain/rate",
    "smd/ulsph/stress",
    "smd/vol",
    "sna/atom",
    "sna/grid",
    "sna/grid/local",
    "snad/atom",
    "snap",
    "snav/atom",
    "sph/e/atom",
    "sph/rho/atom",
    "sph/t/atom",
    "spin",
    "stress/cartesian",
    "stress/cylinder",
    "stress/mop",
    "stress/mop/profile",
    "stress/spherical",
    "stress/tally",
    "tdpd/cc/atom",
    "temp/asphere",
    "temp/body",
    "temp/chunk",
    "temp/com",
    "temp/cs",
    "temp/deform",
    "temp/deform/eff",
    "temp/drude",
    "temp/eff",
    "temp/partial",
    "temp/profile",
    "temp/ramp",
    "temp/region",
    "temp/region/eff",
    "temp/rotate",
    "temp/sphere",
    "temp/uef",
    "ti",
    "torque/chunk",
    "vacf",
    "vacf/chunk",
    "vcm/chunk",
    "viscosity/cos",
    "voronoi/atom",
    "xrd",
];

/// The LAMMPS 2025 form of the 2013 `compute ID group stress/atom KEYWORDS` (no temperature
/// compute ID; `keywords`: the words after `stress/atom`): the ID `NULL` goes first. Shared by
/// the one-line note of [`Compute::parse`] and `sable translate`.
pub fn modern_stress_atom(id: &str, group: &str, keywords: &str) -> String {
    let sep = if keywords.is_empty() { "" } else { " " };
    format!("compute {id} {group} stress/atom NULL{sep}{keywords}")
}

/// The keywords of `compute stress/atom` (after the temperature compute ID in 2025; the first
/// word in the 2013 form, which had no temperature compute ID).
pub const STRESS_ATOM_KEYWORDS: &[&str] = &[
    "ke", "pair", "bond", "angle", "dihedral", "improper", "kspace", "fix", "virial",
];

impl Compute {
    /// Parse `compute ID group style args`; `warn` receives the one-line note for legacy forms.
    pub fn parse(
        id: &str,
        group: &str,
        groupbit: u32,
        a: &Args,
        warn: &mut dyn FnMut(String),
    ) -> Result<Compute> {
        let style = a.word(0, "a compute style")?;
        let s = a.from(1);
        let kind = match style {
            "temp" => {
                s.count(0, 0, "ID group temp")?;
                ComputeKind::Temp {
                    dynamic: false,
                    extra_dof: 3.0,
                    dof: 0.0,
                }
            }
            "pe" => ComputeKind::Pe,
            "pressure" => {
                let t = s.word(0, "the ID of a temperature compute")?;
                ComputeKind::Pressure {
                    temp: t.to_string(),
                }
            }
            "ke" => {
                s.count(0, 0, "ID group ke")?;
                ComputeKind::Ke
            }
            "erotate/sphere" => {
                s.count(0, 0, "ID group erotate/sphere")?;
                ComputeKind::ErotateSphere
            }
            "stress/atom" => {
                // 2025: stress/atom TEMP-ID [ke pair fix virial ...]; 2013 also allowed the
                // keywords without a temperature ID first.
                let kw = STRESS_ATOM_KEYWORDS;
                let (temp, rest) = match s.get(0) {
                    None => {
                        return Err(Diag::new(
                            "expected a temperature compute ID (or NULL) and optional keywords",
                        ))
                    }
                    Some(w) if kw.contains(&w) => {
                        warn(format!(
                            "legacy form 'compute {id} {group} stress/atom {}' means '{}' in LAMMPS 2025",
                            s.joined(),
                            modern_stress_atom(id, group, &s.joined())
                        ));
                        (None, s)
                    }
                    Some("NULL") => (None, s.from(1)),
                    Some(w) => (Some(w.to_string()), s.from(1)),
                };
                let (mut ke, mut pair, mut fix) =
                    (rest.is_empty(), rest.is_empty(), rest.is_empty());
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
                ComputeKind::StressAtom {
                    temp,
                    ke,
                    pair,
                    fix,
                }
            }
            "displace/atom" => {
                s.count(0, 0, "ID group displace/atom")?;
                ComputeKind::DisplaceAtom
            }
            "msd" => ComputeKind::Msd(msd::Msd::parse(&s)?),
            "com" => {
                s.count(0, 0, "ID group com")?;
                ComputeKind::Com { masstotal: 0.0 }
            }
            "reduce" => ComputeKind::Reduce(Box::new(reduce::Reduce::parse(&s)?)),
            "property/atom" => {
                if s.is_empty() {
                    return Err(Diag::new(
                        "expected at least one attribute (id, x, vx, radius ...)",
                    ));
                }
                let mut attrs = Vec::new();
                for k in 0..s.len() {
                    let w = s.word(k, "an attribute")?;
                    match attr::Attr::parse(w) {
                        Some(a) if !matches!(a, attr::Attr::Element) => attrs.push(a),
                        _ if attr::NOT_IN_SPHERE.contains(&w) => {
                            return Err(Diag::new("atom_style sphere has no such per-atom property (LAMMPS: Compute property/atom for atom property that isn't allocated)").word(w))
                        }
                        _ => {
                            let mut d = Diag::new("expected a per-atom attribute (id type mass x y z xu ix vx fx radius diameter omegax tqx ...)").word(w);
                            if let Some(h) = crate::error::did_you_mean(w, attr::NAMES.iter().copied()) {
                                d = d.help(h);
                            }
                            return Err(d);
                        }
                    }
                }
                ComputeKind::PropertyAtom { attrs }
            }
            "contact/atom" => {
                s.count(0, 1, "ID group contact/atom [group2-ID]")?;
                ComputeKind::ContactAtom {
                    group2: s.get(0).unwrap_or("all").to_string(),
                }
            }
            "coord/atom" => ComputeKind::CoordAtom(Box::new(neighbors::CoordAtom::parse(&s)?)),
            "chunk/atom" => ComputeKind::ChunkAtom(Box::new(chunk_atom::ChunkAtom::parse(&s)?)),
            "pair/local" => {
                let (values, radius) = local::parse_pair(&s)?;
                ComputeKind::PairLocal { values, radius }
            }
            "property/local" => {
                let (values, radius) = local::parse_property(&s)?;
                ComputeKind::PropertyLocal { values, radius }
            }
            other => {
                if NOT_YET.contains(&other) {
                    return Err(Diag::new("sable does not support this compute style yet")
                        .word(other)
                        .help("see docs/commands.md"));
                }
                let mut d = Diag::new(format!(
                    "unknown compute style: expected one of {}",
                    styles().keys().copied().collect::<Vec<_>>().join(", ")
                ))
                .word(other);
                if let Some(h) = crate::error::did_you_mean(other, styles().keys().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        };
        Ok(Compute {
            id: id.to_string(),
            group: group.to_string(),
            groupbit,
            style: style.to_string(),
            kind,
        })
    }

    pub fn spec(&self) -> &'static ComputeSpec {
        &styles()[self.style.as_str()]
    }

    /// What this compute gives its readers.
    pub fn shape(&self) -> Shape {
        eval::shape(&self.kind)
    }

    /// An extensive global value (thermo divides it by the atom count under `thermo_modify norm
    /// yes`): energies, and the sums of `compute reduce` (LAMMPS `extscalar`, `extvector`).
    pub fn extensive(&self) -> bool {
        use reduce::Mode::*;
        match &self.kind {
            ComputeKind::Ke | ComputeKind::ErotateSphere | ComputeKind::Pe => true,
            ComputeKind::Reduce(r) => matches!(r.mode, Sum | SumSq | SumAbs),
            _ => false,
        }
    }

    /// Count degrees of freedom for `temp` (LAMMPS `ComputeTemp::dof_compute`: 3 N - extra).
    pub fn count_dof(&mut self, atoms: &Atoms) {
        if let ComputeKind::Temp { extra_dof, dof, .. } = &mut self.kind {
            let n = atoms
                .mask
                .iter()
                .filter(|&&m| m & self.groupbit != 0)
                .count();
            *dof = 3.0 * n as f64 - *extra_dof;
        }
    }
}

/// LAMMPS `ComputeTemp::compute_scalar`: sum m v^2 / (dof kB), 0 with no degree of freedom.
pub fn temperature(atoms: &Atoms, groupbit: u32, dof: f64, boltz: f64) -> f64 {
    let tfactor = if dof > 0.0 { 1.0 / (dof * boltz) } else { 0.0 };
    sum_mv2(atoms, groupbit) * tfactor
}

/// sum m v^2 over the group (twice the kinetic energy, mvv2e = 1)
pub fn sum_mv2(atoms: &Atoms, groupbit: u32) -> f64 {
    let mut t = 0.0;
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit != 0 {
            let v = &atoms.v[i];
            t += (v.x * v.x + v.y * v.y + v.z * v.z) * atoms.rmass[i];
        }
    }
    t
}

/// `erotate/sphere`: 1/2 * 0.4 * sum m R^2 w^2 (LAMMPS multiplies by INERTIA*0.5 at the end)
pub fn erotate_sphere(atoms: &Atoms, groupbit: u32) -> f64 {
    let mut e = 0.0;
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit != 0 {
            let w = &atoms.omega[i];
            let r = atoms.radius[i];
            e += (w.x * w.x + w.y * w.y + w.z * w.z) * r * r * atoms.rmass[i];
        }
    }
    e * 0.5 * 0.4
}

/// Per-atom arrays of computes that start from the atom's creation (compute displace/atom: the
/// reference is the position at insertion, as LAMMPS's `set_arrays`).
pub fn set_arrays(sim: &mut crate::sim::Sim, first: usize) {
    let Some(d) = sim.sys.domain.clone() else {
        return;
    };
    let keys: Vec<String> = sim
        .computes
        .values()
        .filter(|c| matches!(c.kind, crate::compute::ComputeKind::DisplaceAtom))
        .map(|c| format!("compute:{}", c.id))
        .collect();
    for key in keys {
        let n = sim.sys.atoms.len();
        let xu: Vec<crate::atoms::V3> = (first..n)
            .map(|i| d.unmap(&sim.sys.atoms.x[i], &sim.sys.atoms.image[i]))
            .collect();
        let e = sim.sys.atoms.extra_mut(&key, 3);
        for (k, u) in xu.iter().enumerate() {
            let i = first + k;
            e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
        }
    }
}
