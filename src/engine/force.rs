//! Pair forces over the neighbor list (LAMMPS `PairGran*::compute`).
//!
//! Each listed pair is evaluated once; the force on `j` is minus the force on `i` (the result of
//! LAMMPS's `newton off` double evaluation of ghost pairs is the same up to round-off).

use crate::atoms::Atoms;
use crate::engine::neighbor::NeighList;
use crate::pair::gran::{self, Bodies, GranParams};
use crate::pair::GranLaw;
use crate::plan::Plan;

/// Which virials the pair loop sums on this step (LAMMPS `vflag_global`, `vflag_atom`): the
/// global one for a printed pressure, the per-atom one for a dumped `compute stress/atom`.
#[derive(Default)]
pub struct Virial<'a> {
    /// xx yy zz xy xz yz
    pub global: Option<&'a mut [f64; 6]>,
    pub peratom: Option<&'a mut [[f64; 6]]>,
}

impl Virial<'_> {
    fn wanted(&self) -> bool {
        self.global.is_some() || self.peratom.is_some()
    }
}

/// Clear forces and torques (LAMMPS `Verlet::force_clear`).
pub fn clear(atoms: &mut Atoms, rotation: bool) {
    for f in &mut atoms.f {
        *f = Default::default();
    }
    if rotation {
        for t in &mut atoms.torque {
            *t = Default::default();
        }
    }
}

/// Accumulate pair forces. `update` is false on the setup force call: the shear history is then
/// not incremented (LAMMPS `shearupdate`). `virial` asks for the pair virial (global and/or per
/// atom), only on the steps whose output reads it.
pub fn pair_compute(
    plan: &Plan,
    nl: &mut NeighList,
    atoms: &mut Atoms,
    dt: f64,
    update: bool,
    virial: Virial<'_>,
) {
    let Some((law, p)) = plan.pair else { return };
    let rot = plan.rotation;
    if !plan.pair_tangential {
        let hertz = law == GranLaw::HertzHistory;
        let f = |c: &Bodies, radsum, _h: &mut [f64; 3]| normal_only(&p, c, radsum, hertz);
        pair_loop(nl, atoms, f, false, virial);
        return;
    }
    match law {
        GranLaw::Hooke => {
            let f = |c: &Bodies, radsum, _h: &mut [f64; 3]| gran::hooke(&p, c, radsum);
            pair_loop(nl, atoms, f, rot, virial)
        }
        GranLaw::HookeHistory => {
            let f = |c: &Bodies, radsum, h: &mut [f64; 3]| {
                gran::hooke_history(&p, c, radsum, h, update, dt)
            };
            pair_loop(nl, atoms, f, rot, virial)
        }
        GranLaw::HertzHistory => {
            let f = |c: &Bodies, radsum, h: &mut [f64; 3]| {
                gran::hertz_history(&p, c, radsum, false, h, update, dt)
            };
            pair_loop(nl, atoms, f, rot, virial)
        }
    }
}

/// Normal force only (frictionless contacts): spring and damping, no history, no torque;
/// `hertz` scales it by sqrt(overlap * reff) as gran/hertz/history.
#[inline(always)]
fn normal_only(p: &GranParams, c: &Bodies, radsum: f64, hertz: bool) -> gran::Effect {
    let r = c.rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / c.rsq;
    let [dx, dy, dz] = c.del;
    let vnnr = (c.vi[0] - c.vj[0]) * dx + (c.vi[1] - c.vj[1]) * dy + (c.vi[2] - c.vj[2]) * dz;
    let damp = c.meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    if hertz {
        ccel *= ((radsum - r) * c.radi * c.radj / radsum).sqrt();
    }
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    gran::Effect {
        f: [dx * ccel, dy * ccel, dz * ccel],
        tor: [0.0; 3],
    }
}

#[inline(always)]
fn pair_loop(
    nl: &mut NeighList,
    atoms: &mut Atoms,
    mut law: impl FnMut(&Bodies, f64, &mut [f64; 3]) -> gran::Effect,
    rotation: bool,
    mut virial: Virial<'_>,
) {
    let n = atoms.len();
    let mut dummy = [0.0; 3];
    let has_hist = nl.history.is_some();
    for i in 0..n.min(nl.offsets.len().saturating_sub(1)) {
        let xi = atoms.x[i];
        let radi = atoms.radius[i];
        let mi = atoms.rmass[i];
        for k in nl.offsets[i] as usize..nl.offsets[i + 1] as usize {
            let j = nl.j[k] as usize;
            let s = nl.shift_vec[nl.shift[k] as usize];
            let xj = atoms.x[j];
            let del = [
                xi.x - (xj.x + s[0]),
                xi.y - (xj.y + s[1]),
                xi.z - (xj.z + s[2]),
            ];
            let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
            let radj = atoms.radius[j];
            let radsum = radi + radj;
            if rsq >= radsum * radsum {
                if has_hist {
                    nl.history.as_mut().unwrap()[k] = [0.0; 3];
                }
                continue;
            }
            let mj = atoms.rmass[j];
            let (vi, vj) = (atoms.v[i], atoms.v[j]);
            let (wi, wj) = if rotation {
                (atoms.omega[i], atoms.omega[j])
            } else {
                Default::default()
            };
            let c = Bodies {
                del,
                rsq,
                radi,
                radj,
                vi: [vi.x, vi.y, vi.z],
                vj: [vj.x, vj.y, vj.z],
                omegai: [wi.x, wi.y, wi.z],
                omegaj: [wj.x, wj.y, wj.z],
                meff: mi * mj / (mi + mj),
            };
            let h = match nl.history.as_mut() {
                Some(h) => &mut h[k],
                None => &mut dummy,
            };
            let e = law(&c, radsum, h);
            if virial.wanted() {
                // LAMMPS ev_tally_xyz: v = del (x) F, half to each atom of the pair
                let w = [
                    del[0] * e.f[0],
                    del[1] * e.f[1],
                    del[2] * e.f[2],
                    del[0] * e.f[1],
                    del[0] * e.f[2],
                    del[1] * e.f[2],
                ];
                if let Some(v) = virial.global.as_deref_mut() {
                    for k in 0..6 {
                        v[k] += w[k];
                    }
                }
                if let Some(va) = virial.peratom.as_deref_mut() {
                    for k in 0..6 {
                        va[i][k] += 0.5 * w[k];
                        va[j][k] += 0.5 * w[k];
                    }
                }
            }
            let fi = &mut atoms.f[i];
            fi.x += e.f[0];
            fi.y += e.f[1];
            fi.z += e.f[2];
            let fj = &mut atoms.f[j];
            fj.x -= e.f[0];
            fj.y -= e.f[1];
            fj.z -= e.f[2];
            if rotation {
                let ti = &mut atoms.torque[i];
                ti.x -= radi * e.tor[0];
                ti.y -= radi * e.tor[1];
                ti.z -= radi * e.tor[2];
                let tj = &mut atoms.torque[j];
                tj.x -= radj * e.tor[0];
                tj.y -= radj * e.tor[1];
                tj.z -= radj * e.tor[2];
            }
        }
    }
}
