//! The simulation box: bounds, boundary styles, periodic wrapping, shrink-wrapping and lost atoms
//! (LAMMPS `src/domain.cpp`, doc `boundary.rst`), the lattice spacing used by `units lattice`
//! (`lattice.rst`), and regions (`region.rst`).

use crate::atoms::{Atoms, V3};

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
    /// The letter of this face in `boundary` (and in dump headers and restart files).
    pub fn letter(self) -> char {
        match self {
            Bound::Periodic => 'p',
            Bound::Fixed => 'f',
            Bound::Shrink => 's',
            Bound::ShrinkMin => 'm',
        }
    }
    /// The face of a `boundary` letter; None for any other character.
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

/// One word of the `boundary` command (LAMMPS `Domain::set_boundary`): one letter for both
/// faces, two for the lower and upper one. None for any other letter or length, and for a
/// dimension periodic on one side only (LAMMPS: "Both sides of boundary must be periodic").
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

/// The simulation box (LAMMPS `Domain`, orthogonal boxes only): its bounds, its faces and what
/// shrink-wrapping keeps of the initial box.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// the lower corner (LAMMPS `boxlo`)
    pub boxlo: [f64; 3],
    /// the upper corner (LAMMPS `boxhi`)
    pub boxhi: [f64; 3],
    /// the faces, as the `boundary` command set them
    pub boundary: Boundary,
    /// initial bounds: the minimum extent of `m` faces
    pub minlo: [f64; 3],
    /// as `minlo`, the upper side
    pub minhi: [f64; 3],
    /// shrink-wrap margin per dimension, fixed when the box is created
    pub small: [f64; 3],
    /// 2 or 3 (LAMMPS `Domain::dimension`, set by the `dimension` command before the box). In
    /// 2d z is periodic and every atom sits at z = 0: nothing interacts across z (LAMMPS makes
    /// no ghost atoms in z, `Comm::setup` sets `maxneed[2] = 0`).
    pub dimension: usize,
}

impl Domain {
    /// A box of these bounds and faces: the `m` minima are these bounds, the shrink-wrap margins
    /// 1e-4 of each length (LAMMPS `SMALL` in `Domain::set_initial_box`).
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
            dimension: 3,
        }
    }
    /// The same box for a `dimension` 2 or 3 run.
    pub fn with_dimension(mut self, dimension: usize) -> Domain {
        self.dimension = dimension;
        self
    }
    /// LAMMPS `Domain::set_initial_box` with expandflag 1, on a box whose bounds were just set
    /// (`replicate`): the shrink-wrap margins become 1e-4 of the lengths, `s` faces move out by
    /// them and the `m` faces' minima become the bounds.
    pub fn set_initial_box(&mut self) {
        for d in 0..3 {
            self.small[d] = SHRINK_SMALL * (self.boxhi[d] - self.boxlo[d]);
            match self.boundary[d][0] {
                Bound::Shrink => self.boxlo[d] -= self.small[d],
                Bound::ShrinkMin => self.minlo[d] = self.boxlo[d],
                _ => {}
            }
            match self.boundary[d][1] {
                Bound::Shrink => self.boxhi[d] += self.small[d],
                Bound::ShrinkMin => self.minhi[d] = self.boxhi[d],
                _ => {}
            }
        }
    }
    /// Is dimension `d` (0, 1, 2 for x, y, z) periodic?
    pub fn periodic(&self, d: usize) -> bool {
        self.boundary[d][0] == Bound::Periodic
    }
    /// The box lengths, `boxhi - boxlo` (LAMMPS `prd`).
    pub fn prd(&self) -> V3 {
        V3::new(
            self.boxhi[0] - self.boxlo[0],
            self.boxhi[1] - self.boxlo[1],
            self.boxhi[2] - self.boxlo[2],
        )
    }
    /// The product of the three box lengths (of x and y in 2d).
    pub fn volume(&self) -> f64 {
        let p = self.prd();
        // LAMMPS: thermo `vol`, the pressure and the chunk bins take the area in 2d
        if self.dimension == 2 {
            p.x * p.y
        } else {
            p.x * p.y * p.z
        }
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

    /// Bring a point into the periodic box, any number of box lengths away, updating its image
    /// flags (LAMMPS `Domain::remap`, orthogonal box).
    pub fn remap(&self, x: &mut V3, image: &mut [i32; 3]) {
        for d in 0..3 {
            if !self.periodic(d) || !x[d].is_finite() {
                continue;
            }
            let (lo, hi) = (self.boxlo[d], self.boxhi[d]);
            let prd = hi - lo;
            // one box length at a time, as LAMMPS; a point a billion lengths away is left where
            // it is (it would take that long) and is lost at the next run's setup
            let lengths = ((x[d] - lo) / prd).floor();
            if lengths.abs() > 1.0e9 {
                continue;
            }
            // over a million lengths away (LAMMPS would loop a length at a time for as long
            // as it takes): all of them at once; nearer, the loop below, as LAMMPS's
            if lengths.abs() > 1.0e6 {
                x[d] -= lengths * prd;
                image[d] = image[d].saturating_add(lengths as i32);
            }
            while x[d] < lo {
                x[d] += prd;
                image[d] -= 1;
            }
            while x[d] >= hi {
                x[d] -= prd;
                image[d] += 1;
            }
            x[d] = x[d].max(lo);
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

    /// The minimum image of the separation `d` in the periodic dimensions (LAMMPS
    /// `Domain::minimum_image`): [`minimum_image`] with this box's flags and lengths.
    pub fn minimum_image(&self, d: &mut V3) {
        let p = self.prd();
        minimum_image(self.periodic_flags(), [p.x, p.y, p.z], d);
    }

    /// Which dimensions are periodic, x y z.
    pub fn periodic_flags(&self) -> [bool; 3] {
        [self.periodic(0), self.periodic(1), self.periodic(2)]
    }
}

/// LAMMPS's `MAXIMGCOUNT` (`domain.cpp`): `Domain::minimum_image` stops the run ("Atoms have
/// moved too far apart") on a separation over this many box lengths.
const MAX_IMAGE_COUNT: f64 = 16.0;

/// The minimum image of the separation `d` in the dimensions flagged `periodic`, `prd` the box
/// lengths (LAMMPS `Domain::minimum_image`, orthogonal box). The one minimum image of sable:
/// [`Domain::minimum_image`] is this one with the box's flags and lengths, and code that keeps
/// only those (fix pour's overlap search, the cell pairs of the computes) calls it directly.
pub fn minimum_image(
    periodic: [bool; 3],
    prd: [f64; 3],
    d: &mut impl std::ops::IndexMut<usize, Output = f64>,
) {
    for k in 0..3 {
        if periodic[k] {
            d[k] = minimum_image_1d(d[k], prd[k]);
        }
    }
}

/// One dimension of [`minimum_image`]: the image of the separation `d` within half of the period
/// `p`, by LAMMPS's loop, a period per pass, to the bit. An infinite separation (or not a
/// number) stays as it is; one over 16 periods (where LAMMPS stops, see `MAX_IMAGE_COUNT`: a
/// bead a bad deck threw away) is first brought near at once, as the loop would take as many
/// passes as periods.
pub fn minimum_image_1d(mut d: f64, p: f64) -> f64 {
    if !d.is_finite() {
        return d;
    }
    if d.abs() > MAX_IMAGE_COUNT * p {
        d -= p * (d / p).round();
    }
    let half = 0.5 * p;
    while d.abs() > half {
        if d < 0.0 {
            d += p;
        } else {
            d -= p;
        }
    }
    d
}

pub use crate::lattice::Lattice;

mod surface;

/// A region's geometry, already in box units.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// `block xlo xhi ylo yhi zlo zhi` (LAMMPS `region_block.cpp`)
    Block {
        /// the lower corner, `xlo ylo zlo`
        lo: [f64; 3],
        /// the upper corner, `xhi yhi zhi`
        hi: [f64; 3],
    },
    /// `cylinder dim c1 c2 radius lo hi` (LAMMPS `region_cylinder.cpp`): `axis` 0/1/2 for x/y/z;
    /// `c1`, `c2` the centre in the two other dimensions, in increasing order (y z for an x axis,
    /// x z for y, x y for z); `lo`, `hi` the extent along the axis.
    Cylinder {
        /// the axis: 0, 1, 2 for x, y, z
        axis: usize,
        /// the centre in the first dimension across the axis ([`Shape::across`])
        c1: f64,
        /// the centre in the second dimension across the axis
        c2: f64,
        /// the radius
        radius: f64,
        /// the lower end along the axis
        lo: f64,
        /// the upper end along the axis
        hi: f64,
    },
    /// `sphere x y z radius` (LAMMPS `region_sphere.cpp`)
    Sphere {
        /// the centre
        c: [f64; 3],
        /// the radius
        radius: f64,
    },
    /// `plane px py pz nx ny nz`: the half-space on the normal's side of the point (LAMMPS
    /// `region_plane.cpp`; the normal unit length)
    Plane {
        /// the point
        p: [f64; 3],
        /// the normal, of unit length
        n: [f64; 3],
    },
    /// `prism xlo xhi ylo yhi zlo zhi xy xz yz` (LAMMPS `region_prism.cpp`): the parallelepiped
    /// on the edges a = (xhi-xlo, 0, 0), b = (xy, yhi-ylo, 0), c = (xz, yz, zhi-zlo) from `lo`;
    /// `hinv` the upper triangle of the inverse of the edge matrix (h00 h01 h02 h11 h12 h22 order)
    Prism {
        /// `xlo ylo zlo`
        lo: [f64; 3],
        /// `xhi yhi zhi`
        hi: [f64; 3],
        /// the tilts `xy xz yz`
        tilt: [f64; 3],
        /// the inverse of the edge matrix, upper triangle (h00 h01 h02 h11 h12 h22)
        hinv: [f64; 6],
    },
    /// `cone dim c1 c2 radlo radhi lo hi` (LAMMPS `region_cone.cpp`): the axis and centre as a
    /// cylinder's; the radius goes linearly from `radlo` at `lo` to `radhi` at `hi`.
    Cone {
        /// the axis: 0, 1, 2 for x, y, z
        axis: usize,
        /// the centre in the first dimension across the axis ([`Shape::across`])
        c1: f64,
        /// the centre in the second dimension across the axis
        c2: f64,
        /// the radius at `lo`
        radlo: f64,
        /// the radius at `hi`
        radhi: f64,
        /// the lower end along the axis
        lo: f64,
        /// the upper end along the axis
        hi: f64,
    },
    /// `ellipsoid x y z a b c` (LAMMPS `region_ellipsoid.cpp`): semi-axes a, b, c along x, y, z.
    Ellipsoid {
        /// the centre
        c: [f64; 3],
        /// the semi-axes a, b, c
        abc: [f64; 3],
    },
    /// `union N ID...`: a point any of the regions matches (LAMMPS `region_union.cpp`)
    Union(Vec<Region>),
    /// `intersect N ID...`: a point all of the regions match (`region_intersect.cpp`)
    Intersect(Vec<Region>),
}

impl Shape {
    /// The two dimensions across the axis of a cylinder, in LAMMPS's order (c1, c2).
    pub fn across(axis: usize) -> (usize, usize) {
        match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        }
    }
}

/// One point of contact between a sphere and a region's surface (LAMMPS `Region::Contact`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// distance from the surface point to the sphere's centre
    pub r: f64,
    /// the vector from the surface point to the centre
    pub del: [f64; 3],
    /// the surface's curvature term for the granular contact laws: 0 for a flat face, -2R on the
    /// inner side of a cylinder of radius R (concave), +2R on its outer side (convex); -2 times
    /// the local radius on a cone's side, inside and (as LAMMPS's region_cone.cpp has it)
    /// outside
    pub radius: f64,
    /// which face (the key of the contact history): block 0..5 = xlo xhi ylo yhi zlo zhi;
    /// cylinder and cone 0 = lo cap, 1 = hi cap, 2 = curved side (inside); 0 for any exterior
    /// contact; in a union or intersect, the sub-region's face plus the `cmax` of the
    /// sub-regions before it (inside), or the sub-region's index (outside)
    pub iwall: i32,
}

/// A region of the `region` command (doc `region.rst`, LAMMPS `Region`).
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// the region ID
    pub id: String,
    /// the style word (`block`, `cylinder`, `union`, ...)
    pub style: &'static str,
    /// the geometry
    pub shape: Shape,
    /// `side in` (default) or `side out`
    pub inside: bool,
    /// `open N` faces (LAMMPS `open_faces`, face N at index N-1): blocks, cylinders, cones
    pub open: [bool; 6],
    /// `move` / `rotate`: a region that moves with equal-style variables (LAMMPS `dynamic`)
    pub motion: Option<Box<Motion>>,
    /// which definition of the ID this is: a region deleted and defined again is another
    /// region, as LAMMPS's `Region*` is another pointer (fix wall/gran/region resets its motion)
    pub serial: u64,
}

/// `move v_x v_y v_z` and `rotate v_theta Px Py Pz Rx Ry Rz` (doc `region.rst`; LAMMPS
/// `Region::options`, `pretransform`, `inverse_transform`, `rotate`). The variables are
/// evaluated once per command that uses the region (`sable::sim::Sim::prematch_region`), and a
/// point matches when its inverse transform (displacement removed, then rotated back by theta
/// about the point P and unit axis R) is inside the unmoved shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// the displacement variables of `move` (None: NULL, or no `move`)
    pub dvar: [Option<String>; 3],
    /// the angle variable of `rotate` (radians, as LAMMPS passes it to sin and cos)
    pub theta_var: Option<String>,
    /// the rotation point P, scaled by the lattice spacings under `units lattice`
    pub point: [f64; 3],
    /// the rotation axis R, made unit length
    pub runit: [f64; 3],
    /// the rotation axis as given (LAMMPS `axis`: `Region::set_velocity` multiplies the angle's
    /// rate by it, not by `runit`)
    pub axis: [f64; 3],
    /// `move` was given, even as three NULLs (LAMMPS `moveflag`)
    pub moves: bool,
    /// the displacement of the last evaluation (0 for a NULL component)
    pub d: [f64; 3],
    /// the angle of the last evaluation (0 without `rotate`)
    pub theta: f64,
    /// the `region` command that made it move (for errors naming it)
    pub origin: crate::error::Origin,
}

impl Motion {
    /// LAMMPS `Region::rotate`: x rotated by `angle` about the point and the unit axis, split
    /// into the part along the axis and the part across it, in LAMMPS's order of operations.
    fn rotate(&self, x: &mut V3, angle: f64) {
        let (sine, cosine) = (angle.sin(), angle.cos());
        let (p, r) = (self.point, self.runit);
        let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
        let x0dotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
        let c = [x0dotr * r[0], x0dotr * r[1], x0dotr * r[2]];
        let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
        let b = [
            r[1] * a[2] - r[2] * a[1],
            r[2] * a[0] - r[0] * a[2],
            r[0] * a[1] - r[1] * a[0],
        ];
        for k in 0..3 {
            let disp = a[k] * cosine + b[k] * sine;
            x[k] = p[k] + c[k] + disp;
        }
    }

    /// LAMMPS `Region::inverse_transform`: the displacement removed, then rotated back.
    pub fn inverse(&self, p: &V3) -> V3 {
        let mut x = *p;
        if self.moves {
            x[0] -= self.d[0];
            x[1] -= self.d[1];
            x[2] -= self.d[2];
        }
        if self.theta_var.is_some() {
            self.rotate(&mut x, -self.theta);
        }
        x
    }

    /// LAMMPS `Region::forward_transform`: rotated by theta about the unmoved point, then
    /// displaced.
    pub fn forward(&self, p: &V3) -> V3 {
        let mut x = *p;
        if self.theta_var.is_some() {
            self.rotate(&mut x, self.theta);
        }
        if self.moves {
            x[0] += self.d[0];
            x[1] += self.d[1];
            x[2] += self.d[2];
        }
        x
    }
}

impl Region {
    /// LAMMPS `RegBlock::inside` / `RegCylinder::inside`: boundaries count as inside.
    pub fn inside_shape(&self, p: &V3) -> bool {
        match &self.shape {
            Shape::Block { lo, hi } => (0..3).all(|d| p[d] >= lo[d] && p[d] <= hi[d]),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                let (a, b) = Shape::across(*axis);
                let del1 = p[a] - c1;
                let del2 = p[b] - c2;
                let dist = (del1 * del1 + del2 * del2).sqrt();
                dist <= *radius && p[*axis] >= *lo && p[*axis] <= *hi
            }
            Shape::Sphere { c, radius } => {
                let (dx, dy, dz) = (p[0] - c[0], p[1] - c[1], p[2] - c[2]);
                (dx * dx + dy * dy + dz * dz).sqrt() <= *radius
            }
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => {
                // RegCone::inside, operation for operation
                let (a, b) = Shape::across(*axis);
                let del1 = p[a] - c1;
                let del2 = p[b] - c2;
                let dist = (del1 * del1 + del2 * del2).sqrt();
                let x = p[*axis];
                let current = radlo + (x - lo) * (radhi - radlo) / (hi - lo);
                dist <= current && x >= *lo && x <= *hi
            }
            Shape::Ellipsoid { c, abc: [a, b, cc] } => {
                // RegEllipsoid::inside (3d): (bc dx)^2 + (ac dy)^2 + (ab dz)^2 <= (abc)^2
                let delx = b * cc * (p[0] - c[0]);
                let dely = a * cc * (p[1] - c[1]);
                let delz = a * b * (p[2] - c[2]);
                let r = delx * delx + dely * dely + delz * delz;
                r <= a * a * b * b * cc * cc
            }
            Shape::Plane { p: q, n } => {
                (p[0] - q[0]) * n[0] + (p[1] - q[1]) * n[1] + (p[2] - q[2]) * n[2] >= 0.0
            }
            Shape::Prism { lo, hinv, .. } => {
                // LAMMPS RegPrism::inside: reduced coordinates, each within [0, 1]
                let (dx, dy, dz) = (p[0] - lo[0], p[1] - lo[1], p[2] - lo[2]);
                let a = hinv[0] * dx + hinv[1] * dy + hinv[2] * dz;
                let b = hinv[3] * dy + hinv[4] * dz;
                let c = hinv[5] * dz;
                (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
            }
            Shape::Union(rs) => rs.iter().any(|r| r.contains(p)),
            Shape::Intersect(rs) => rs.iter().all(|r| r.contains(p)),
        }
    }
    /// Walls (`fix wall/gran/region`) and `fix pour` take these shapes only.
    pub fn is_block_or_cylinder(&self) -> bool {
        matches!(self.shape, Shape::Block { .. } | Shape::Cylinder { .. })
    }
    /// Any `open` face (LAMMPS `openflag`)?
    pub fn openflag(&self) -> bool {
        self.open.iter().any(|&o| o)
    }
    /// LAMMPS `Region::match`: a region with an open face matches every point (region.rst: open
    /// faces make the region usable only as a wall); otherwise `inside` XOR `side out`.
    pub fn contains(&self, p: &V3) -> bool {
        self.matches_as(p, self.inside)
    }
    /// Bounding box of the `side in` volume (the extent LAMMPS gives a region with `bboxflag`).
    /// A moving region has none in sable (the whole box is searched).
    pub fn bbox(&self) -> Option<([f64; 3], [f64; 3])> {
        if !self.inside || self.motion.is_some() {
            return None;
        }
        match &self.shape {
            // LAMMPS RegPrism: the lower corner shifted by the tilts that reach below it
            Shape::Prism { lo, hi, tilt, .. } => {
                let [xy, xz, yz] = *tilt;
                let mut xlo = lo[0].min(lo[0] + xy);
                xlo = xlo.min(xlo + xz);
                let ylo = lo[1].min(lo[1] + yz);
                let mut xhi = hi[0].max(hi[0] + xy);
                xhi = xhi.max(xhi + xz);
                let yhi = hi[1].max(hi[1] + yz);
                Some(([xlo, ylo, lo[2]], [xhi, yhi, hi[2]]))
            }
            Shape::Block { lo, hi } => Some((*lo, *hi)),
            Shape::Sphere { c, radius } => Some((
                [c[0] - radius, c[1] - radius, c[2] - radius],
                [c[0] + radius, c[1] + radius, c[2] + radius],
            )),
            Shape::Plane { .. } => None,
            Shape::Cone {
                axis,
                c1,
                c2,
                radlo,
                radhi,
                lo,
                hi,
            } => {
                let maxr = if radlo > radhi { *radlo } else { *radhi };
                let (a, b) = Shape::across(*axis);
                let (mut blo, mut bhi) = ([0.0; 3], [0.0; 3]);
                blo[*axis] = *lo;
                bhi[*axis] = *hi;
                blo[a] = c1 - maxr;
                bhi[a] = c1 + maxr;
                blo[b] = c2 - maxr;
                bhi[b] = c2 + maxr;
                Some((blo, bhi))
            }
            Shape::Ellipsoid { c, abc } => Some((
                [c[0] - abc[0], c[1] - abc[1], c[2] - abc[2]],
                [c[0] + abc[0], c[1] + abc[1], c[2] + abc[2]],
            )),
            // LAMMPS RegUnion: a box only when every region has one, around all of them
            Shape::Union(rs) => {
                let boxes: Option<Vec<_>> = rs.iter().map(|r| r.bbox()).collect();
                let boxes = boxes?;
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for (l, h) in boxes {
                    for k in 0..3 {
                        lo[k] = lo[k].min(l[k]);
                        hi[k] = hi[k].max(h[k]);
                    }
                }
                Some((lo, hi))
            }
            // RegIntersect: the overlap of the boxes of the regions that have one
            Shape::Intersect(rs) => {
                let boxes: Vec<_> = rs.iter().filter_map(|r| r.bbox()).collect();
                if boxes.is_empty() {
                    return None;
                }
                let mut lo = [f64::NEG_INFINITY; 3];
                let mut hi = [f64::INFINITY; 3];
                for (l, h) in boxes {
                    for k in 0..3 {
                        lo[k] = lo[k].max(l[k]);
                        hi[k] = hi[k].min(h[k]);
                    }
                }
                Some((lo, hi))
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                radius,
                lo,
                hi,
            } => {
                if !self.inside {
                    return None;
                }
                let (a, b) = Shape::across(*axis);
                let (mut blo, mut bhi) = ([0.0; 3], [0.0; 3]);
                blo[*axis] = *lo;
                bhi[*axis] = *hi;
                blo[a] = c1 - radius;
                bhi[a] = c1 + radius;
                blo[b] = c2 - radius;
                bhi[b] = c2 + radius;
                Some((blo, bhi))
            }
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

    fn cylinder(axis: usize, inside: bool, open: [bool; 6]) -> Region {
        Region {
            id: "c".into(),
            style: "cylinder",
            shape: Shape::Cylinder {
                axis,
                c1: 1.0,
                c2: -1.0,
                radius: 2.0,
                lo: 0.0,
                hi: 10.0,
            },
            inside,
            open,
            motion: None,
            serial: 0,
        }
    }

    #[test]
    fn cylinder_inside_counts_its_surface_for_any_axis() {
        // z axis through (1, -1): the side and the caps are inside (RegCylinder::inside)
        let z = cylinder(2, true, [false; 6]);
        assert!(z.contains(&V3::new(3.0, -1.0, 5.0)));
        assert!(z.contains(&V3::new(1.0, -1.0, 10.0)));
        assert!(!z.contains(&V3::new(3.0001, -1.0, 5.0)));
        assert!(!z.contains(&V3::new(1.0, -1.0, -0.1)));
        // x axis: c1, c2 are y, z
        let x = cylinder(0, true, [false; 6]);
        assert!(x.contains(&V3::new(5.0, 1.0, -1.0)));
        assert!(!x.contains(&V3::new(5.0, -1.0, 1.0)));
        // side out is the complement, but the surface itself matches neither way
        let out = cylinder(2, false, [false; 6]);
        assert!(out.contains(&V3::new(9.0, 0.0, 5.0)));
        assert!(!out.contains(&V3::new(3.0, -1.0, 5.0)));
        // an open face: every point matches (Region::match with openflag)
        let open = cylinder(2, true, [false, true, false, false, false, false]);
        assert!(open.contains(&V3::new(50.0, 0.0, 50.0)));
        assert_eq!(z.bbox(), Some(([-1.0, -3.0, 0.0], [3.0, 1.0, 10.0])));
        assert_eq!(out.bbox(), None);
        assert_eq!((z.tmax(), out.tmax()), (2, 1));
    }

    #[test]
    fn cylinder_surface_inside_at_the_rim_gives_side_then_cap() {
        let z = cylinder(2, true, [false; 6]);
        let mut c = Vec::new();
        // 0.3 from the side, 0.4 above the floor, radius 0.5: two contacts
        let n = z.surface(&V3::new(1.0 + 1.7, -1.0, 0.4), 0.5, &mut c);
        assert_eq!(n, 2);
        assert_eq!((c[0].iwall, c[1].iwall), (2, 0));
        assert!((c[0].r - 0.3).abs() < 1e-15 && c[0].radius == -4.0);
        // from the side's point to the centre: towards the axis
        assert!((c[0].del[0] + 0.3).abs() < 1e-15 && c[0].del[1] == 0.0 && c[0].del[2] == 0.0);
        assert_eq!((c[1].r, c[1].del, c[1].radius), (0.4, [0.0, 0.0, 0.4], 0.0));
        // the floor open: the side alone
        let o = cylinder(2, true, [true, false, false, false, false, false]);
        assert_eq!(o.surface(&V3::new(2.7, -1.0, 0.4), 0.5, &mut c), 1);
        assert_eq!(c[0].iwall, 2);
        // on the axis: no contact with the side (LAMMPS's r > 0 test)
        assert_eq!(z.surface(&V3::new(1.0, -1.0, 5.0), 3.0, &mut c), 0);
    }

    #[test]
    fn cylinder_surface_outside_side_is_convex_and_the_cap_flat() {
        let out = cylinder(2, false, [false; 6]);
        let mut c = Vec::new();
        // 0.2 beyond the side at mid height
        assert_eq!(out.surface(&V3::new(3.2, -1.0, 5.0), 0.5, &mut c), 1);
        assert!((c[0].r - 0.2).abs() < 1e-15 && c[0].radius == 4.0 && c[0].iwall == 0);
        // above the top cap, over the disc
        assert_eq!(out.surface(&V3::new(1.5, -1.0, 10.3), 0.5, &mut c), 1);
        assert!((c[0].r - 0.3).abs() < 1e-14 && c[0].radius == 0.0);
        assert!((c[0].del[2] - 0.3).abs() < 1e-14);
        // beyond the rim: the nearest point is the edge
        assert_eq!(out.surface(&V3::new(3.3, -1.0, 10.4), 0.6, &mut c), 1);
        assert!((c[0].r - 0.5).abs() < 1e-14);
        // too far
        assert_eq!(out.surface(&V3::new(3.6, -1.0, 5.0), 0.5, &mut c), 0);
    }

    #[test]
    fn rotated_block_surface_moves_the_contact_point_forward() {
        // a block turned a quarter about z: a bead near its turned y-hi face touches it along
        // +x in the box frame (LAMMPS Region::surface: inverse transform, then the contact
        // point forward), r the unmoved distance
        let m = Motion {
            dvar: [None, None, None],
            theta_var: Some("th".into()),
            point: [0.0; 3],
            runit: [0.0, 0.0, 1.0],
            axis: [0.0, 0.0, 1.0],
            moves: false,
            d: [0.0; 3],
            theta: std::f64::consts::FRAC_PI_2,
            origin: crate::error::Origin {
                file: "t".into(),
                line: 1,
            },
        };
        let b = Region {
            id: "b".into(),
            style: "block",
            shape: Shape::Block {
                lo: [0.0; 3],
                hi: [4.0; 3],
            },
            inside: true,
            open: [false; 6],
            motion: Some(Box::new(m)),
            serial: 0,
        };
        let x = V3::new(-3.8, 2.0, 2.0);
        assert!(b.contains(&x));
        let back = b
            .motion
            .as_ref()
            .unwrap()
            .forward(&b.motion.as_ref().unwrap().inverse(&x));
        assert!((back - x).norm() < 1e-14);
        let mut c = Vec::new();
        assert_eq!(b.surface(&x, 0.5, &mut c), 1);
        assert_eq!(c[0].iwall, 3);
        assert!((c[0].r - 0.2).abs() < 1e-12);
        assert!((c[0].del[0] - 0.2).abs() < 1e-12 && c[0].del[1].abs() < 1e-12);
    }

    #[test]
    fn block_surface_inside_a_corner_gives_three_faces() {
        let b = Region {
            id: "b".into(),
            style: "block",
            shape: Shape::Block {
                lo: [0.0; 3],
                hi: [4.0; 3],
            },
            inside: true,
            open: [false; 6],
            motion: None,
            serial: 0,
        };
        let mut c = Vec::new();
        let n = b.surface(&V3::new(0.3, 3.8, 0.4), 0.5, &mut c);
        assert_eq!(n, 3);
        assert_eq!((c[0].iwall, c[1].iwall, c[2].iwall), (0, 3, 4));
        assert_eq!(c[1].del, [0.0, -(4.0 - 3.8), 0.0]);
        assert_eq!(b.tmax(), 3);
        // outside a block: one contact, the nearest point (an edge here)
        let out = Region {
            inside: false,
            ..b.clone()
        };
        assert_eq!(out.surface(&V3::new(4.3, 4.4, 2.0), 0.6, &mut c), 1);
        assert!((c[0].r - 0.5).abs() < 1e-14 && c[0].radius == 0.0);
    }

    // Far and infinite separations (a bead a bad deck threw away) end at once: the image within
    // half a box for a far one, an infinite one left as it is (the fuzz test found
    // delete_atoms overlap looping here on such a bead, a box length per pass).
    #[test]
    fn minimum_image_of_far_and_infinite_separations_ends() {
        let (p, f) = (Bound::Periodic, Bound::Fixed);
        let dom = Domain::new([0.0; 3], [6.0, 4.0, 10.0], [[p, p], [p, p], [f, f]]);
        let mut d = V3::new(1.0e300, -3.0e17, 5.0e300);
        dom.minimum_image(&mut d);
        assert!(d.x.abs() <= 3.0 && d.y.abs() <= 2.0, "{d:?}");
        assert_eq!(d.z, 5.0e300, "a fixed dimension is left alone");
        let mut d = V3::new(f64::INFINITY, f64::NAN, 1.0);
        dom.minimum_image(&mut d);
        assert!(d.x.is_infinite() && d.y.is_nan());
        // near separations are LAMMPS's loop, to the bit
        let mut d = V3::new(7.5, -2.5, 0.0);
        dom.minimum_image(&mut d);
        assert_eq!((d.x, d.y), (7.5 - 6.0, -2.5 + 4.0));
    }
}
