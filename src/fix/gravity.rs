//! `fix gravity`: a force m g on every atom of the group (doc `fix_gravity.rst`, LAMMPS
//! `src/fix_gravity.cpp`). Styles `vector x y z` (direction normalised), `spherical phi theta`,
//! `chute angle`; the acceleration is `magnitude * unit direction`. In 2d the direction lies in
//! the xy plane (LAMMPS `FixGravity::set_acceleration`).

use crate::atoms::Atoms;
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "gravity",
        status: Status::Done,
        summary: "gravitational force m g",
        usage: "fix ID group gravity magnitude vector x y z | spherical phi theta | chute angle",
        notes: "`vector`, `spherical`, `chute`",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(Gravity::parse(f.args, sim.dimension())?))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Gravity {
    pub magnitude: f64,
    /// unit direction
    pub dir: [f64; 3],
    /// magnitude * dir: the acceleration (LAMMPS `xacc, yacc, zacc`)
    pub acc: [f64; 3],
}

impl Gravity {
    /// The direction as LAMMPS's `set_acceleration` makes it: in 2d from the x and y parts alone
    /// (`spherical` and `chute` give (sin theta, cos theta, 0), `vector` normalises x y).
    pub fn parse(a: &Args, dimension: usize) -> Result<Gravity> {
        let magnitude = a.f64(0, "the gravity magnitude")?;
        let style = a.choice(1, "a gravity style", &["vector", "spherical", "chute"])?;
        let deg = std::f64::consts::PI / 180.0;
        let dir = match style {
            "vector" => {
                a.count(5, 5, "ID group gravity magnitude vector x y z")?;
                let (x, y, z) = (
                    a.f64(2, "x of the direction")?,
                    a.f64(3, "y of the direction")?,
                    a.f64(4, "z of the direction")?,
                );
                if dimension == 2 {
                    let len = (x * x + y * y).sqrt();
                    if len == 0.0 {
                        return Err(Diag::new(
                            "the gravity direction has no x or y part: a 2d run uses only those (LAMMPS would give NaN forces)",
                        )
                        .word(format!("{x} {y} {z}")));
                    }
                    [x / len, y / len, 0.0]
                } else {
                    let len = (x * x + y * y + z * z).sqrt();
                    if len == 0.0 {
                        return Err(Diag::new("the gravity direction vector is zero")
                            .word(format!("{x} {y} {z}")));
                    }
                    [x / len, y / len, z / len]
                }
            }
            "spherical" => {
                a.count(4, 4, "ID group gravity magnitude spherical phi theta")?;
                let phi = a.f64(2, "phi (degrees)")?;
                let theta = a.f64(3, "theta (degrees)")?;
                spherical(phi, theta, deg, dimension)
            }
            _ => {
                a.count(3, 3, "ID group gravity magnitude chute angle")?;
                let vert = a.f64(2, "the chute angle (degrees)")?;
                spherical(0.0, 180.0 - vert, deg, dimension)
            }
        };
        Ok(Gravity {
            magnitude,
            dir,
            acc: [magnitude * dir[0], magnitude * dir[1], magnitude * dir[2]],
        })
    }

    /// f += m g, atom by atom (independent: split across threads in chunks).
    pub fn add(&self, atoms: &mut Atoms, groupbit: u32) {
        let [ax, ay, az] = self.acc;
        let (mask, rmass) = (&atoms.mask, &atoms.rmass);
        let body = |i0: usize, f: &mut [crate::atoms::V3]| {
            for (di, f) in f.iter_mut().enumerate() {
                let i = i0 + di;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let m = rmass[i];
                f.x += m * ax;
                f.y += m * ay;
                f.z += m * az;
            }
        };
        const MIN_CHUNK: usize = 2048;
        let f = &mut atoms.f;
        if crate::threads::split(f.len(), MIN_CHUNK) {
            let chunk = crate::threads::chunk_len(f.len(), MIN_CHUNK);
            use rayon::prelude::*;
            f.par_chunks_mut(chunk)
                .enumerate()
                .for_each(|(c, f)| body(c * chunk, f));
        } else {
            body(0, f);
        }
    }
}

impl FixStyle for Gravity {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        mask::POST_FORCE
    }
    fn post_force(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.add(&mut sys.atoms, c.groupbit);
        Ok(())
    }
    fn gravity(&self) -> Option<[f64; 3]> {
        Some(self.acc)
    }
}

fn spherical(phi: f64, theta: f64, deg: f64, dimension: usize) -> [f64; 3] {
    if dimension == 2 {
        return [(deg * theta).sin(), (deg * theta).cos(), 0.0];
    }
    [
        (deg * theta).sin() * (deg * phi).cos(),
        (deg * theta).sin() * (deg * phi).sin(),
        (deg * theta).cos(),
    ]
}
