//! The simulation box: bounds, boundary styles, periodic wrapping, shrink-wrapping and lost atoms
//! (LAMMPS `src/domain.cpp`, doc `boundary.rst`), the lattice spacing used by `units lattice`
//! (`lattice.rst`), and regions (`region.rst`).

use crate::atoms::{Atoms, V3};
use crate::error::{Diag, Result};

/// One face of the box (LAMMPS `boundary` letters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// `p`: periodic
    Periodic,
    /// `f`: fixed; atoms that cross it are lost
    Fixed,
    /// `s`: shrink-wrapped to the atoms
    Shrink,
    /// `m`: shrink-wrapped, but never smaller than the initial box
    ShrinkMin,
}

impl Bound {
    pub fn letter(self) -> char {
        match self {
            Bound::Periodic => 'p',
            Bound::Fixed => 'f',
            Bound::Shrink => 's',
            Bound::ShrinkMin => 'm',
        }
    }
    pub fn from_letter(c: char) -> Option<Bound> {
        Some(match c {
            'p' => Bound::Periodic,
            'f' => Bound::Fixed,
            's' => Bound::Shrink,
            'm' => Bound::ShrinkMin,
            _ => return None,
        })
    }
}

/// The `boundary` setting: [dim][lo, hi].
pub type Boundary = [[Bound; 2]; 3];

pub fn parse_boundary_word(w: &str) -> Option<[Bound; 2]> {
    let c: Vec<char> = w.chars().collect();
    match c.as_slice() {
        ['p'] => Some([Bound::Periodic; 2]),
        [a] => Bound::from_letter(*a).map(|b| [b, b]),
        [a, b] => {
            let (a, b) = (Bound::from_letter(*a)?, Bound::from_letter(*b)?);
            // a periodic face must be periodic on both sides
            if (a == Bound::Periodic) != (b == Bound::Periodic) {
                None
            } else {
                Some([a, b])
            }
        }
        _ => None,
    }
}

/// LAMMPS's `SMALL` in `Domain::set_initial_box`: shrink-wrapped faces sit this fraction of the
/// initial box length beyond the outermost atom.
const SHRINK_SMALL: f64 = 1.0e-4;

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub boundary: Boundary,
    /// initial bounds: the minimum extent of `m` faces
    pub minlo: [f64; 3],
    pub minhi: [f64; 3],
    /// shrink-wrap margin per dimension, fixed when the box is created
    pub small: [f64; 3],
}

impl Domain {
    pub fn new(boxlo: [f64; 3], boxhi: [f64; 3], boundary: Boundary) -> Domain {
        let mut small = [0.0; 3];
        for d in 0..3 {
            small[d] = SHRINK_SMALL * (boxhi[d] - boxlo[d]);
        }
        Domain {
            boxlo,
            boxhi,
            boundary,
            minlo: boxlo,
            minhi: boxhi,
            small,
        }
    }
    pub fn periodic(&self, d: usize) -> bool {
        self.boundary[d][0] == Bound::Periodic
    }
    pub fn prd(&self) -> V3 {
        V3::new(
            self.boxhi[0] - self.boxlo[0],
            self.boxhi[1] - self.boxlo[1],
            self.boxhi[2] - self.boxlo[2],
        )
    }
    pub fn volume(&self) -> f64 {
        let p = self.prd();
        p.x * p.y * p.z
    }
    /// Any shrink-wrapped face? (LAMMPS `nonperiodic == 2`)
    pub fn shrink_wrapped(&self) -> bool {
        self.boundary
            .iter()
            .flatten()
            .any(|b| matches!(b, Bound::Shrink | Bound::ShrinkMin))
    }
    /// The boundary as dump headers print it: `pp pp fm`.
    pub fn boundary_string(&self) -> String {
        self.boundary
            .iter()
            .map(|[a, b]| format!("{}{}", a.letter(), b.letter()))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Wrap atoms into the periodic box, counting images (LAMMPS `Domain::pbc`). Called only on
    /// reneighboring steps, as in LAMMPS, so between rebuilds atoms may sit slightly outside.
    pub fn pbc(&self, atoms: &mut Atoms) {
        for d in 0..3 {
            if !self.periodic(d) {
                continue;
            }
            let (lo, hi) = (self.boxlo[d], self.boxhi[d]);
            let prd = hi - lo;
            for i in 0..atoms.len() {
                let x = &mut atoms.x[i][d];
                if *x < lo {
                    *x += prd;
                    atoms.image[i][d] -= 1;
                }
                if *x >= hi {
                    *x -= prd;
                    atoms.image[i][d] += 1;
                    *x = x.max(lo);
                }
            }
        }
    }

    /// Shrink-wrap non-periodic `s`/`m` faces to the atoms (LAMMPS `Domain::reset_box`).
    pub fn reset_box(&mut self, atoms: &Atoms) {
        if !self.shrink_wrapped() || atoms.is_empty() {
            return;
        }
        for d in 0..3 {
            if self.periodic(d) {
                continue;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in &atoms.x {
                lo = lo.min(p[d]);
                hi = hi.max(p[d]);
            }
            match self.boundary[d][0] {
                Bound::Shrink => self.boxlo[d] = lo - self.small[d],
                Bound::ShrinkMin => self.boxlo[d] = (lo - self.small[d]).min(self.minlo[d]),
                _ => {}
            }
            match self.boundary[d][1] {
                Bound::Shrink => self.boxhi[d] = hi + self.small[d],
                Bound::ShrinkMin => self.boxhi[d] = (hi + self.small[d]).max(self.minhi[d]),
                _ => {}
            }
        }
    }

    /// Atoms whose centre is outside a non-periodic face are lost (LAMMPS `Comm::exchange` with
    /// one process: the atom is sent to no neighbour). Returns the keep mask, or None if all stay.
    pub fn keep_mask(&self, atoms: &Atoms) -> Option<Vec<bool>> {
        let mut keep: Option<Vec<bool>> = None;
        for d in 0..3 {
            if self.periodic(d) {
                continue;
            }
            let (lo, hi) = (self.boxlo[d], self.boxhi[d]);
            for (i, p) in atoms.x.iter().enumerate() {
                if p[d] < lo || p[d] >= hi {
                    keep.get_or_insert_with(|| vec![true; atoms.len()])[i] = false;
                }
            }
        }
        keep
    }

    /// Unwrapped position from wrapped position and image flags.
    pub fn unmap(&self, x: &V3, image: &[i32; 3]) -> V3 {
        let p = self.prd();
        V3::new(
            x.x + image[0] as f64 * p.x,
            x.y + image[1] as f64 * p.y,
            x.z + image[2] as f64 * p.z,
        )
    }

    /// Minimum-image convention in periodic dimensions.
    pub fn minimum_image(&self, d: &mut V3) {
        let p = self.prd();
        for k in 0..3 {
            if self.periodic(k) {
                let half = 0.5 * p[k];
                if d[k].abs() > half {
                    if d[k] < 0.0 {
                        while d[k] < -half {
                            d[k] += p[k];
                        }
                    } else {
                        while d[k] > half {
                            d[k] -= p[k];
                        }
                    }
                }
            }
        }
    }
}

/// The `lattice` command, as far as `units lattice` needs it: the spacings.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    pub style: String,
    pub scale: f64,
    pub spacing: [f64; 3],
}

impl Default for Lattice {
    /// LAMMPS starts with `lattice none 1.0`.
    fn default() -> Self {
        Lattice {
            style: "none".into(),
            scale: 1.0,
            spacing: [1.0; 3],
        }
    }
}

impl Lattice {
    /// Basis atoms per unit cell of the cubic lattices.
    pub fn basis_count(style: &str) -> Option<usize> {
        Some(match style {
            "sc" => 1,
            "bcc" => 2,
            "fcc" => 4,
            "diamond" => 8,
            _ => return None,
        })
    }
    /// In `units lj` the scale is a reduced density and the cubic cell edge is (nbasis/rho)^(1/3);
    /// in every other unit system it is the edge itself (lattice.rst).
    pub fn new(style: &str, scale: f64, lj_units: bool) -> Result<Lattice> {
        if scale <= 0.0 {
            return Err(Diag::new("the lattice scale must be positive").word(scale.to_string()));
        }
        let a = if style == "none" {
            scale
        } else {
            let n = Lattice::basis_count(style).ok_or_else(|| {
                Diag::new("expected a lattice style: none, sc, bcc, fcc or diamond")
                    .word(style)
                    .help("other lattice styles are not supported yet")
            })?;
            if lj_units {
                (n as f64 / scale).powf(1.0 / 3.0)
            } else {
                scale
            }
        };
        Ok(Lattice {
            style: style.into(),
            scale,
            spacing: [a; 3],
        })
    }
}

/// A region's geometry, already in box units.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Block { lo: [f64; 3], hi: [f64; 3] },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub style: &'static str,
    pub shape: Shape,
    /// `side in` (default) or `side out`
    pub inside: bool,
}

impl Region {
    /// LAMMPS `Region::match`: boundaries count as inside (RegBlock::inside uses >= and <=).
    pub fn contains(&self, p: &V3) -> bool {
        let inside = match &self.shape {
            Shape::Block { lo, hi } => (0..3).all(|d| p[d] >= lo[d] && p[d] <= hi[d]),
        };
        inside == self.inside
    }
    /// Bounding box of the `side in` volume.
    pub fn bbox(&self) -> Option<([f64; 3], [f64; 3])> {
        match &self.shape {
            Shape::Block { lo, hi } => Some((*lo, *hi)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atoms::NewAtom;

    fn atoms_at(zs: &[f64]) -> Atoms {
        let mut a = Atoms::default();
        for (k, &z) in zs.iter().enumerate() {
            a.push(NewAtom {
                tag: k as i64 + 1,
                type_: 1,
                x: V3::new(0.0, 0.0, z),
                v: V3::zeros(),
                omega: V3::zeros(),
                radius: 0.5,
                rmass: 1.0,
                image: [0; 3],
            });
        }
        a
    }

    #[test]
    fn shrink_wrap_with_minimum_matches_lammps_rule() {
        let b = [
            [Bound::Periodic; 2],
            [Bound::Periodic; 2],
            [Bound::Fixed, Bound::ShrinkMin],
        ];
        let mut d = Domain::new([-10.0, -10.0, -0.5], [10.0, 10.0, 200.0], b);
        let a = atoms_at(&[1.0, 201.86]);
        d.reset_box(&a);
        // zhi = max(zmax + 1e-4 * 200.5, 200)
        assert!((d.boxhi[2] - (201.86 + 1e-4 * 200.5)).abs() < 1e-12);
        assert_eq!(d.boxlo[2], -0.5);
        let a = atoms_at(&[1.0, 20.0]);
        d.reset_box(&a);
        assert_eq!(d.boxhi[2], 200.0);
        let lost = d.keep_mask(&atoms_at(&[1.0, -0.6])).unwrap();
        assert_eq!(lost, [true, false]);
    }

    #[test]
    fn pbc_wraps_and_counts_images() {
        let b = [[Bound::Periodic; 2]; 3];
        let d = Domain::new([0.0; 3], [10.0; 3], b);
        let mut a = atoms_at(&[10.5, -0.25, 10.0]);
        d.pbc(&mut a);
        assert_eq!(a.x[0].z, 0.5);
        assert_eq!(a.image[0][2], 1);
        assert_eq!(a.x[1].z, 9.75);
        assert_eq!(a.image[1][2], -1);
        assert_eq!(a.x[2].z, 0.0);
    }

    #[test]
    fn boundary_words() {
        assert_eq!(
            parse_boundary_word("fm"),
            Some([Bound::Fixed, Bound::ShrinkMin])
        );
        assert_eq!(parse_boundary_word("pf"), None);
        assert_eq!(parse_boundary_word("x"), None);
    }
}
