//! `fix nve/sphere`: velocity-Verlet for translation and rotation of finite-size spheres
//! (doc `fix_nve_sphere.rst`, LAMMPS `src/fix_nve_sphere.cpp`).
//!
//! Initial half: v += dt/2 F/m, x += dt v, omega += dt/2 T/I. Final half: the two kicks again.
//! I = 0.4 m R^2 for a solid sphere (`disc`: 0.5 m R^2, 2-d only). The divisions are written as
//! LAMMPS writes them (`dtfm = dtf / m`, `dtirotate = dtfrotate / (R^2 m)`) to agree to the bit.

use crate::atoms::Atoms;
use crate::commands::args::Args;
use crate::error::{Diag, Result};

/// Moment of inertia factor of a solid sphere.
pub const INERTIA_SPHERE: f64 = 0.4;

#[derive(Clone, Debug, PartialEq)]
pub struct NveSphere {
    pub inertia: f64,
}

impl NveSphere {
    pub fn parse(a: &Args, dimension: usize) -> Result<NveSphere> {
        let mut inertia = INERTIA_SPHERE;
        let mut k = 0;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "disc" => {
                    if dimension != 2 {
                        return Err(
                            Diag::new("fix nve/sphere disc requires a 2d simulation").word("disc")
                        );
                    }
                    inertia = 0.5;
                    k += 1;
                }
                "update" => {
                    let w = a.word(k + 1, "dipole or dipole/dlm")?;
                    return Err(Diag::new(
                        "update dipole is for atom styles with dipoles, which sable does not have",
                    )
                    .word(w));
                }
                _ => return Err(a.unknown_keyword(k, &["disc", "update"])),
            }
        }
        Ok(NveSphere { inertia })
    }

    /// Half-kick of atom i: v += dtf/m F, omega += dtf/(I/(m R^2)) T / (m R^2).
    #[inline(always)]
    fn kick(atoms: &mut Atoms, i: usize, dtf: f64, dtfrotate: f64, rotate: bool) {
        let dtfm = dtf / atoms.rmass[i];
        let (v, f) = (&mut atoms.v[i], &atoms.f[i]);
        v.x += dtfm * f.x;
        v.y += dtfm * f.y;
        v.z += dtfm * f.z;
        if rotate {
            let r = atoms.radius[i];
            let dtirotate = dtfrotate / (r * r * atoms.rmass[i]);
            let (w, t) = (&mut atoms.omega[i], &atoms.torque[i]);
            w.x += dtirotate * t.x;
            w.y += dtirotate * t.y;
            w.z += dtirotate * t.z;
        }
    }

    /// First half: kick, then drift x += dt v (LAMMPS kicks v, drifts x, then kicks omega; the
    /// omega kick does not depend on x, so the order is the same computation).
    pub fn initial_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64, rotate: bool) {
        let dtf = 0.5 * dt; // ftm2v = 1 in the unit systems sable supports
        let dtfrotate = dtf / self.inertia;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            Self::kick(atoms, i, dtf, dtfrotate, rotate);
            let (x, v) = (&mut atoms.x[i], &atoms.v[i]);
            x.x += dt * v.x;
            x.y += dt * v.y;
            x.z += dt * v.z;
        }
    }

    /// Second half: kick.
    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64, rotate: bool) {
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / self.inertia;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                Self::kick(atoms, i, dtf, dtfrotate, rotate);
            }
        }
    }
}
