//! The per-atom attributes of `atom_style sphere` by their LAMMPS names, as `dump custom`,
//! `compute property/atom`, `compute reduce` (x, vx, fx ...) and `fix ave/chunk` read them
//! (doc `dump.rst`, `compute_property_atom.rst`). One table, so that every command that takes
//! an attribute name accepts the same names and gives the same values.

use crate::atoms::Atoms;
use crate::domain::Domain;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attr {
    Id,
    Type,
    Proc,
    Procp1,
    Element,
    Mass,
    /// x y z (component 0..2), as stored (possibly just outside the periodic box between rebuilds)
    X(usize),
    /// xs ys zs: scaled
    Xs(usize),
    /// xu yu zu: unwrapped
    Xu(usize),
    /// xsu ysu zsu
    Xsu(usize),
    /// ix iy iz
    Image(usize),
    V(usize),
    F(usize),
    Radius,
    Diameter,
    Omega(usize),
    Torque(usize),
}

/// Every attribute name, in LAMMPS's documentation order.
pub(crate) const NAMES: &[&str] = &[
    "id", "type", "proc", "procp1", "element", "mass", "x", "y", "z", "xs", "ys", "zs", "xu", "yu",
    "zu", "xsu", "ysu", "zsu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "radius",
    "diameter", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz",
];

/// LAMMPS attributes that `atom_style sphere` does not carry (LAMMPS: "Dumping an atom property
/// that isn't allocated", "Compute property/atom for atom property that isn't allocated").
pub(crate) const NOT_IN_SPHERE: &[&str] = &[
    "mol", "q", "mux", "muy", "muz", "mu", "angmomx", "angmomy", "angmomz",
];

impl Attr {
    pub fn parse(w: &str) -> Option<Attr> {
        let xyz = |c: u8| (c - b'x') as usize;
        let b = w.as_bytes();
        let (first, last) = (*b.first()?, *b.last()?);
        Some(match w {
            "id" => Attr::Id,
            "type" => Attr::Type,
            "proc" => Attr::Proc,
            "procp1" => Attr::Procp1,
            "element" => Attr::Element,
            "mass" => Attr::Mass,
            "x" | "y" | "z" => Attr::X(xyz(last)),
            "xs" | "ys" | "zs" => Attr::Xs(xyz(first)),
            "xu" | "yu" | "zu" => Attr::Xu(xyz(first)),
            "xsu" | "ysu" | "zsu" => Attr::Xsu(xyz(first)),
            "ix" | "iy" | "iz" => Attr::Image(xyz(last)),
            "vx" | "vy" | "vz" => Attr::V(xyz(last)),
            "fx" | "fy" | "fz" => Attr::F(xyz(last)),
            "radius" => Attr::Radius,
            "diameter" => Attr::Diameter,
            "omegax" | "omegay" | "omegaz" => Attr::Omega(xyz(last)),
            "tqx" | "tqy" | "tqz" => Attr::Torque(xyz(last)),
            _ => return None,
        })
    }

    /// Written as an integer by dumps (`%d`).
    pub(crate) fn is_int(&self) -> bool {
        matches!(
            self,
            Attr::Id | Attr::Type | Attr::Proc | Attr::Procp1 | Attr::Image(_)
        )
    }

    /// The value of atom `i` (LAMMPS `DumpCustom::pack_*`, `ComputePropertyAtom::pack_*`).
    pub fn value(&self, atoms: &Atoms, dom: &Domain, i: usize) -> f64 {
        let prd = dom.prd();
        match *self {
            Attr::Id => atoms.tag[i] as f64,
            Attr::Type => atoms.type_[i] as f64,
            Attr::Proc => 0.0,
            Attr::Procp1 => 1.0,
            Attr::Element => 0.0,
            Attr::Mass => atoms.rmass[i],
            Attr::X(k) => atoms.x[i][k],
            Attr::Xs(k) => (atoms.x[i][k] - dom.boxlo[k]) / prd[k],
            Attr::Xu(k) => atoms.x[i][k] + atoms.image[i][k] as f64 * prd[k],
            Attr::Xsu(k) => (atoms.x[i][k] - dom.boxlo[k]) / prd[k] + atoms.image[i][k] as f64,
            Attr::Image(k) => atoms.image[i][k] as f64,
            Attr::V(k) => atoms.v[i][k],
            Attr::F(k) => atoms.f[i][k],
            Attr::Radius => atoms.radius[i],
            Attr::Diameter => 2.0 * atoms.radius[i],
            Attr::Omega(k) => atoms.omega[i][k],
            Attr::Torque(k) => atoms.torque[i][k],
        }
    }
}
