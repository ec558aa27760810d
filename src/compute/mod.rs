//! `compute`: the styles sable implements, in one table, and their evaluation.
//!
//! LAMMPS creates three computes at start, `thermo_temp` (temp), `thermo_press` (pressure) and
//! `thermo_pe` (pe), which thermo output uses; sable does the same so that `compute_modify
//! thermo_temp ...` works as in LAMMPS.

use crate::atoms::Atoms;
use crate::commands::args::Args;
use crate::error::{Diag, Result};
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
    /// global scalar, global vector length, per-atom columns
    pub scalar: bool,
    pub peratom_cols: usize,
}

pub fn styles() -> &'static IndexMap<&'static str, ComputeSpec> {
    static T: OnceLock<IndexMap<&'static str, ComputeSpec>> = OnceLock::new();
    T.get_or_init(|| {
        let mut m = IndexMap::new();
        for s in [
            ComputeSpec {
                name: "temp",
                summary: "kinetic temperature",
                scalar: true,
                peratom_cols: 0,
            },
            ComputeSpec {
                name: "pe",
                summary: "potential energy (0 for granular pair styles)",
                scalar: true,
                peratom_cols: 0,
            },
            ComputeSpec {
                name: "pressure",
                summary: "pressure from a temperature compute",
                scalar: true,
                peratom_cols: 0,
            },
            ComputeSpec {
                name: "ke",
                summary: "translational kinetic energy",
                scalar: true,
                peratom_cols: 0,
            },
            ComputeSpec {
                name: "erotate/sphere",
                summary: "rotational kinetic energy of spheres",
                scalar: true,
                peratom_cols: 0,
            },
            ComputeSpec {
                name: "stress/atom",
                summary: "per-atom stress times volume (xx yy zz xy xz yz)",
                scalar: false,
                peratom_cols: 6,
            },
            ComputeSpec {
                name: "displace/atom",
                summary: "per-atom displacement (dx dy dz |d|)",
                scalar: false,
                peratom_cols: 4,
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
}

/// Compute styles LAMMPS has that sable does not implement yet.
pub const NOT_YET: &[&str] = &[
    "msd",
    "reduce",
    "com",
    "property/atom",
    "pair/local",
    "contact/atom",
    "coord/atom",
    "chunk/atom",
    "voronoi/atom",
    "rdf",
    "temp/sphere",
    "erotate/sphere/atom",
    "ke/atom",
    "group/group",
    "count/type",
    "heat/flux",
    "centro/atom",
    "cluster/atom",
    "fragment/atom",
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
                let kw = [
                    "ke", "pair", "bond", "angle", "dihedral", "improper", "kspace", "fix",
                    "virial",
                ];
                let (temp, rest) = match s.get(0) {
                    None => {
                        return Err(Diag::new(
                            "expected a temperature compute ID (or NULL) and optional keywords",
                        ))
                    }
                    Some(w) if kw.contains(&w) => {
                        warn(format!(
                            "legacy form 'compute {id} {group} stress/atom {}' means 'compute {id} {group} stress/atom NULL {}' in LAMMPS 2025",
                            s.joined(),
                            s.joined()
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
                        _ => return Err(rest.unknown_keyword(k, &kw)),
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
