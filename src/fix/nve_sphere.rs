//! `fix nve/sphere`: velocity-Verlet for translation and rotation of finite-size spheres
//! (doc `fix_nve_sphere.rst`, LAMMPS `src/fix_nve_sphere.cpp`).
//!
//! Initial half: v += dt/2 F/m, x += dt v, omega += dt/2 T/I. Final half: the two kicks again.
//! I = 0.4 m R^2 for a solid sphere (`disc`: 0.5 m R^2, 2-d only). The divisions are written as
//! LAMMPS writes them (`dtfm = dtf / m`, `dtirotate = dtfrotate / (R^2 m)`) to agree to the bit.

use crate::atoms::{Atoms, V3};
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixStyle, StepCtx};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "nve/sphere",
        status: Status::Done,
        summary: "velocity-Verlet for position, velocity and angular velocity",
        usage: "fix ID group nve/sphere [disc]",
        notes: "`disc` (2d only: refused)",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(NveSphere::parse(f.args, sim.dimension())?))
}

/// Moment of inertia factor of a solid sphere.
pub(crate) const INERTIA_SPHERE: f64 = 0.4;

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NveSphere {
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

    /// Atom by atom (independent: split across threads in chunks). The half-kick of atom i is
    /// v += dtf/m F, omega += dtf/(I/(m R^2)) T / (m R^2), with LAMMPS's divisions (`dtfm = dtf /
    /// m`, `dtirotate = dtfrotate / (R^2 m)`).
    pub(crate) fn each(
        &self,
        atoms: &mut Atoms,
        groupbit: u32,
        dt: f64,
        rotate: bool,
        drift: bool,
    ) {
        let dtf = 0.5 * dt; // ftm2v = 1 in the unit systems sable supports
        let dtfrotate = dtf / self.inertia;
        let (mask, rmass, radius, f, torque) = (
            &atoms.mask,
            &atoms.rmass,
            &atoms.radius,
            &atoms.f,
            &atoms.torque,
        );
        let body = |i0: usize, x: &mut [V3], v: &mut [V3], w: &mut [V3]| {
            for di in 0..v.len() {
                let i = i0 + di;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let dtfm = dtf / rmass[i];
                let (vi, fi) = (&mut v[di], &f[i]);
                vi.x += dtfm * fi.x;
                vi.y += dtfm * fi.y;
                vi.z += dtfm * fi.z;
                if drift {
                    let xi = &mut x[di];
                    xi.x += dt * vi.x;
                    xi.y += dt * vi.y;
                    xi.z += dt * vi.z;
                }
                if rotate {
                    let r = radius[i];
                    let dtirotate = dtfrotate / (r * r * rmass[i]);
                    let (wi, ti) = (&mut w[di], &torque[i]);
                    wi.x += dtirotate * ti.x;
                    wi.y += dtirotate * ti.y;
                    wi.z += dtirotate * ti.z;
                }
            }
        };
        const MIN_CHUNK: usize = 2048;
        let n = atoms.v.len();
        let (x, v, w) = (&mut atoms.x, &mut atoms.v, &mut atoms.omega);
        if crate::threads::split(n, MIN_CHUNK) {
            let chunk = crate::threads::chunk_len(n, MIN_CHUNK);
            use rayon::prelude::*;
            x.par_chunks_mut(chunk)
                .zip(v.par_chunks_mut(chunk))
                .zip(w.par_chunks_mut(chunk))
                .enumerate()
                .for_each(|(c, ((x, v), w))| body(c * chunk, x, v, w));
        } else {
            body(0, x, v, w);
        }
    }
}

impl FixStyle for NveSphere {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        mask::INITIAL_INTEGRATE | mask::FINAL_INTEGRATE
    }
    /// First half: kick, then drift x += dt v (LAMMPS kicks v, drifts x, then kicks omega; the
    /// omega kick does not depend on x, so the order is the same computation).
    fn initial_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.each(&mut sys.atoms, c.groupbit, c.dt, c.rotation, true);
        Ok(())
    }
    /// Second half: kick.
    fn final_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.each(&mut sys.atoms, c.groupbit, c.dt, c.rotation, false);
        Ok(())
    }
    fn time_integrate(&self) -> bool {
        true
    }
    fn integrates_omega(&self) -> bool {
        true
    }
}
