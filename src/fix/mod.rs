//! `fix`: the styles sable implements, in one table, and the per-step hooks the engine calls in
//! LAMMPS's order (`Verlet::run`: initial_integrate, pre_exchange on rebuild steps, post_force,
//! final_integrate).

pub mod granular;
pub mod gravity;
pub mod nve_sphere;
pub mod pour;
pub mod wall_gran;

use crate::error::Origin;
use indexmap::IndexMap;
use std::sync::OnceLock;

#[derive(Clone, Debug, PartialEq)]
pub enum FixKind {
    NveSphere(nve_sphere::NveSphere),
    Gravity(gravity::Gravity),
    WallGran(Box<wall_gran::WallGran>),
    Pour(Box<pour::PourFix>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fix {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: String,
    pub kind: FixKind,
    pub origin: Origin,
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
                name: "gravity",
                summary: "gravitational force m g",
                usage: "fix ID group gravity magnitude vector x y z | spherical phi theta | chute angle",
            },
            FixSpec {
                name: "wall/gran",
                summary: "frictional plane walls (2013 and 2025 syntax), wiggle and shear",
                usage: "fix ID group wall/gran model params xplane|yplane|zplane lo hi [wiggle dim A T] [shear dim v]",
            },
            FixSpec {
                name: "pour",
                summary: "pour granular particles into a region, LAMMPS's random stream",
                usage: "fix ID group pour N type seed keyword values ...",
            },
        ] {
            m.insert(s.name, s);
        }
        m
    })
}

/// Fix styles LAMMPS has that sable does not implement yet.
pub const NOT_YET: &[&str] = &[
    "nve",
    "nvt",
    "npt",
    "nph",
    "langevin",
    "viscous",
    "freeze",
    "move",
    "rigid",
    "rigid/small",
    "deposit",
    "wall/gran/region",
    "wall/region",
    "wall/reflect",
    "wall/lj93",
    "setforce",
    "addforce",
    "aveforce",
    "ave/time",
    "ave/chunk",
    "ave/atom",
    "ave/histo",
    "print",
    "deform",
    "spring",
    "recenter",
    "momentum",
    "enforce2d",
    "heat",
    "nve/limit",
    "temp/berendsen",
    "temp/rescale",
    "adapt",
    "store/state",
    "halt",
    "dt/reset",
    "efield",
    "oneway",
];
