//! `lattice` (doc `lattice.rst`, LAMMPS `src/lattice.cpp`): a unit cell of basis atoms, its
//! primitive vectors, orientation, origin and scale; the spacings that `units lattice` uses;
//! the lattice <-> box transforms that `create_atoms box/region` loops with. The transforms are
//! LAMMPS's, operation for operation, so lattice sites land on the same bits.

use crate::error::{Diag, Result};

/// Styles sable knows (all of LAMMPS's).
pub const STYLES: &[&str] = &[
    "none", "sc", "bcc", "fcc", "hcp", "diamond", "sq", "sq2", "hex", "custom",
];

/// The lattice the last `lattice` command defined (LAMMPS `Lattice`), with its transforms
/// between lattice and box coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// the style word, one of [`STYLES`]
    pub style: String,
    /// the lattice constant in box units (in lj, from the reduced density)
    pub scale: f64,
    /// xlattice, ylattice, zlattice
    pub spacing: [f64; 3],
    /// basis atoms in fractions of the unit cell
    pub basis: Vec<[f64; 3]>,
    /// `origin x y z`, in lattice spacings: [`Lattice::lattice2box`] adds `spacing * origin`
    pub origin: [f64; 3],
    primitive: [[f64; 3]; 3],
    priminv: [[f64; 3]; 3],
    rotaterow: [[f64; 3]; 3],
    rotatecol: [[f64; 3]; 3],
}

impl Default for Lattice {
    /// LAMMPS starts with `lattice none 1.0`.
    fn default() -> Self {
        Lattice {
            style: "none".into(),
            scale: 1.0,
            spacing: [1.0; 3],
            basis: Vec::new(),
            origin: [0.0; 3],
            primitive: [[0.0; 3]; 3],
            priminv: [[0.0; 3]; 3],
            rotaterow: [[0.0; 3]; 3],
            rotatecol: [[0.0; 3]; 3],
        }
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// What the `lattice` command gives, parsed (`orient` defaults to x y z: [`LatticeArgs::new`]).
#[derive(Clone, Debug)]
pub struct LatticeArgs {
    /// `origin x y z`, fractions of a spacing (None: 0 0 0)
    pub origin: Option<[f64; 3]>,
    /// `orient x|y|z i j k`: the lattice directions along the box x, y, z axes
    pub orient: [[i64; 3]; 3],
    /// `spacing dx dy dz`, multiplied by the scale (None: the box extent of the unit cell)
    pub spacing: Option<[f64; 3]>,
    /// `a1`, `a2`, `a3`: the primitive vectors of `lattice custom` (None: the style's own, unit
    /// vectors for custom)
    pub a: [Option<[f64; 3]>; 3],
    /// the `basis x y z` atoms of `lattice custom`, in fractions of the unit cell
    pub basis: Vec<[f64; 3]>,
}

impl LatticeArgs {
    /// No keyword given: `orient x 1 0 0 orient y 0 1 0 orient z 0 0 1`, nothing else.
    pub fn new() -> Self {
        LatticeArgs {
            origin: None,
            orient: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            spacing: None,
            a: [None; 3],
            basis: Vec::new(),
        }
    }
}

impl Default for LatticeArgs {
    fn default() -> Self {
        Self::new()
    }
}

impl Lattice {
    /// `lattice STYLE SCALE keywords`: `lj_units` makes SCALE a reduced density.
    pub fn new(
        style: &str,
        scale: f64,
        lj_units: bool,
        dimension: usize,
        o: &LatticeArgs,
    ) -> Result<Lattice> {
        if scale <= 0.0 {
            return Err(Diag::new("the lattice scale must be positive").word(scale.to_string()));
        }
        if style == "none" {
            return Ok(Lattice {
                scale,
                spacing: [scale; 3],
                ..Default::default()
            });
        }
        let two_d = ["sq", "sq2", "hex"].contains(&style);
        if style != "custom" && two_d != (dimension == 2) {
            return Err(Diag::new(format!(
                "lattice {style} does not fit a {dimension}d simulation (LAMMPS: Lattice style incompatible with simulation dimension)"
            ))
            .word(style));
        }
        let mut basis: Vec<[f64; 3]> = match style {
            "sc" | "sq" => vec![[0.0, 0.0, 0.0]],
            "bcc" => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            "fcc" => vec![
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 0.0, 0.5],
                [0.0, 0.5, 0.5],
            ],
            "hcp" => vec![
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 5.0 / 6.0, 0.5],
                [0.0, 1.0 / 3.0, 0.5],
            ],
            "sq2" | "hex" => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]],
            "diamond" => vec![
                [0.0, 0.0, 0.0],
                [0.0, 0.5, 0.5],
                [0.5, 0.0, 0.5],
                [0.5, 0.5, 0.0],
                [0.25, 0.25, 0.25],
                [0.25, 0.75, 0.75],
                [0.75, 0.25, 0.75],
                [0.75, 0.75, 0.25],
            ],
            "custom" => Vec::new(),
            s => {
                let mut d = Diag::new(format!(
                    "unknown lattice style: expected one of {}",
                    STYLES.join(", ")
                ))
                .word(s);
                if let Some(h) = crate::error::did_you_mean(s, STYLES.iter().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        };
        let mut a1 = [1.0, 0.0, 0.0];
        let mut a2 = [0.0, 1.0, 0.0];
        let mut a3 = [0.0, 0.0, 1.0];
        if style == "hex" {
            a2[1] = 3.0f64.sqrt();
        }
        if style == "hcp" {
            a2[1] = 3.0f64.sqrt();
            a3[2] = (8.0f64 / 3.0).sqrt();
        }
        if style != "custom" && (o.a.iter().any(|v| v.is_some()) || !o.basis.is_empty()) {
            return Err(Diag::new("a1, a2, a3 and basis are for lattice custom only").word(style));
        }
        for (k, v) in [&mut a1, &mut a2, &mut a3].into_iter().enumerate() {
            if let Some(x) = o.a[k] {
                *v = x;
            }
        }
        basis.extend(o.basis.iter().copied());
        if basis.is_empty() {
            return Err(Diag::new(
                "lattice custom needs at least one basis atom (basis x y z)",
            ));
        }
        let [ox, oy, oz] = o.orient;
        let idot = |a: [i64; 3], b: [i64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        if idot(ox, oy) != 0 || idot(oy, oz) != 0 || idot(ox, oz) != 0 {
            return Err(Diag::new("the orient vectors are not orthogonal (LAMMPS: Lattice orient vectors are not orthogonal)"));
        }
        let xy = [
            ox[1] * oy[2] - ox[2] * oy[1],
            ox[2] * oy[0] - ox[0] * oy[2],
            ox[0] * oy[1] - ox[1] * oy[0],
        ];
        if idot(xy, oz) <= 0 {
            return Err(Diag::new(
                "the orient vectors are not right-handed: x cross y must point along z",
            ));
        }
        for (p, q) in [(&a1, &a2), (&a2, &a3), (&a1, &a3)] {
            let c = cross(p, q);
            if dot(&c, &c).sqrt() == 0.0 {
                return Err(Diag::new(
                    "two lattice primitive vectors are collinear (or one is zero)",
                ));
            }
        }
        if dimension == 2 {
            if o.origin.is_some_and(|v| v[2] != 0.0) {
                return Err(Diag::new("the lattice origin z must be 0 in 2d"));
            }
            if a1[2] != 0.0 || a2[2] != 0.0 || a3[0] != 0.0 || a3[1] != 0.0 {
                return Err(Diag::new("lattice a1, a2, a3 do not fit a 2d simulation"));
            }
            if ox[2] != 0 || oy[2] != 0 || oz[0] != 0 || oz[1] != 0 {
                return Err(Diag::new(
                    "lattice orient vectors do not fit a 2d simulation",
                ));
            }
            if basis.iter().any(|b| b[2] != 0.0) {
                return Err(Diag::new("lattice basis z coordinates must be 0 in 2d"));
            }
        }
        if let Some(s) = o.spacing {
            if s.iter().any(|&v| v <= 0.0) {
                return Err(Diag::new("lattice spacings must be positive"));
            }
        }
        // lj: the scale is a reduced density, a = (nbasis / (V_cell rho*))^(1/dim)
        let scale = if lj_units {
            let volume = dot(&a1, &cross(&a2, &a3)).abs();
            (basis.len() as f64 / volume / scale).powf(1.0 / dimension as f64)
        } else {
            scale
        };
        let mut l = Lattice {
            style: style.into(),
            scale,
            spacing: [0.0; 3],
            basis,
            origin: o.origin.unwrap_or([0.0; 3]),
            ..Default::default()
        };
        l.setup_transform(&a1, &a2, &a3, [ox, oy, oz])?;
        match o.spacing {
            Some(s) => l.spacing = [s[0] * scale, s[1] * scale, s[2] * scale],
            None => {
                // the box-space extent of the unit cell's 8 corners (spacings 0 meanwhile, so
                // that the origin shift plays no part)
                let (mut lo, mut hi) = ([1.0e30; 3], [-1.0e30; 3]);
                for c in [
                    [0.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0],
                    [1.0, 1.0, 0.0],
                    [0.0, 0.0, 1.0],
                    [1.0, 0.0, 1.0],
                    [0.0, 1.0, 1.0],
                    [1.0, 1.0, 1.0],
                ] {
                    let p = l.lattice2box(c);
                    for k in 0..3 {
                        lo[k] = p[k].min(lo[k]);
                        hi[k] = p[k].max(hi[k]);
                    }
                }
                l.spacing = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
            }
        }
        Ok(l)
    }

    fn setup_transform(
        &mut self,
        a: &[f64; 3],
        b: &[f64; 3],
        c: &[f64; 3],
        orient: [[i64; 3]; 3],
    ) -> Result<()> {
        let p = [[a[0], b[0], c[0]], [a[1], b[1], c[1]], [a[2], b[2], c[2]]];
        let det =
            p[0][0] * p[1][1] * p[2][2] + p[0][1] * p[1][2] * p[2][0] + p[0][2] * p[1][0] * p[2][1]
                - p[0][0] * p[1][2] * p[2][1]
                - p[0][1] * p[1][0] * p[2][2]
                - p[0][2] * p[1][1] * p[2][0];
        if det == 0.0 {
            return Err(Diag::new("degenerate lattice primitive vectors"));
        }
        let mut q = [[0.0; 3]; 3];
        q[0][0] = (p[1][1] * p[2][2] - p[1][2] * p[2][1]) / det;
        q[1][0] = (p[1][2] * p[2][0] - p[1][0] * p[2][2]) / det;
        q[2][0] = (p[1][0] * p[2][1] - p[1][1] * p[2][0]) / det;
        q[0][1] = (p[0][2] * p[2][1] - p[0][1] * p[2][2]) / det;
        q[1][1] = (p[0][0] * p[2][2] - p[0][2] * p[2][0]) / det;
        q[2][1] = (p[0][1] * p[2][0] - p[0][0] * p[2][1]) / det;
        q[0][2] = (p[0][1] * p[1][2] - p[0][2] * p[1][1]) / det;
        q[1][2] = (p[0][2] * p[1][0] - p[0][0] * p[1][2]) / det;
        q[2][2] = (p[0][0] * p[1][1] - p[0][1] * p[1][0]) / det;
        self.primitive = p;
        self.priminv = q;
        for (r, o) in orient.iter().enumerate() {
            let lensq = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
            let length = (lensq as f64).sqrt();
            if length == 0.0 {
                return Err(Diag::new("a lattice orient vector has zero length"));
            }
            for k in 0..3 {
                self.rotaterow[r][k] = o[k] as f64 / length;
                self.rotatecol[k][r] = self.rotaterow[r][k];
            }
        }
        Ok(())
    }

    /// Lattice coordinates to box coordinates (LAMMPS `Lattice::lattice2box`).
    pub fn lattice2box(&self, x: [f64; 3]) -> [f64; 3] {
        let p = &self.primitive;
        let s = self.scale;
        let x1 = (p[0][0] * x[0] + p[0][1] * x[1] + p[0][2] * x[2]) * s;
        let y1 = (p[1][0] * x[0] + p[1][1] * x[1] + p[1][2] * x[2]) * s;
        let z1 = (p[2][0] * x[0] + p[2][1] * x[1] + p[2][2] * x[2]) * s;
        let r = &self.rotaterow;
        let xn = r[0][0] * x1 + r[0][1] * y1 + r[0][2] * z1;
        let yn = r[1][0] * x1 + r[1][1] * y1 + r[1][2] * z1;
        let zn = r[2][0] * x1 + r[2][1] * y1 + r[2][2] * z1;
        [
            xn + self.spacing[0] * self.origin[0],
            yn + self.spacing[1] * self.origin[1],
            zn + self.spacing[2] * self.origin[2],
        ]
    }

    /// Box coordinates to lattice coordinates (LAMMPS `Lattice::box2lattice`).
    pub fn box2lattice(&self, x: [f64; 3]) -> [f64; 3] {
        let x = [
            x[0] - self.spacing[0] * self.origin[0],
            x[1] - self.spacing[1] * self.origin[1],
            x[2] - self.spacing[2] * self.origin[2],
        ];
        let c = &self.rotatecol;
        let s = self.scale;
        let x1 = (c[0][0] * x[0] + c[0][1] * x[1] + c[0][2] * x[2]) / s;
        let y1 = (c[1][0] * x[0] + c[1][1] * x[1] + c[1][2] * x[2]) / s;
        let z1 = (c[2][0] * x[0] + c[2][1] * x[1] + c[2][2] * x[2]) / s;
        let q = &self.priminv;
        [
            q[0][0] * x1 + q[0][1] * y1 + q[0][2] * z1,
            q[1][0] * x1 + q[1][1] * y1 + q[1][2] * z1,
            q[2][0] * x1 + q[2][1] * y1 + q[2][2] * z1,
        ]
    }
}
