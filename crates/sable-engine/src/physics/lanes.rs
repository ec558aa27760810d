//! The granular contact laws over SIMD lanes: [`LANES`] contacts at a time, branch-free.
//!
//! The same arithmetic as the scalar kernels of [`crate::physics::gran`] (LAMMPS's order of
//! operations, operation for operation; no fused multiply-add, which Rust never introduces on
//! its own), written as loops over fixed-size arrays that the compiler turns into vector
//! instructions; the branches of the scalar code (Coulomb limit, zero shear, `limit_damping`)
//! become selects, so every lane gives the bits the scalar kernel gives (a test checks it on
//! random contacts). On x86-64 with AVX2 (detected at run time) the lanes are 256-bit vectors;
//! elsewhere the same code runs on 128-bit SSE2 vectors.

use crate::atoms::V3;
use crate::physics::gran::{self, Bodies, GranParams};

#[cfg(target_arch = "x86_64")]
#[path = "lanes_avx2.rs"]
mod avx2;

/// Contacts per group: four f64 fill an AVX2 register.
pub const LANES: usize = 4;

/// Which lane kernel: the frictionless normal force (any granular law; `hertz` scales it), or a
/// history law (`gran/hooke/history`, `gran/hertz/history` with `hertz`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LaneLaw {
    /// the normal force only, frictionless, no history ([`gran::normal_only`])
    NormalOnly {
        /// scaled by sqrt(overlap reff), as `gran/hertz/history`
        hertz: bool,
    },
    /// a history law: [`gran::hooke_history`], or [`gran::hertz_history`] with `hertz`
    History {
        /// `gran/hertz/history` (else `gran/hooke/history`)
        hertz: bool,
    },
}

/// What the kernels read: atom columns and the list's pair columns.
pub struct Contacts<'a> {
    /// per-atom positions (LAMMPS `atom->x`)
    pub x: &'a [V3],
    /// per-atom velocities (`atom->v`)
    pub v: &'a [V3],
    /// per-atom angular velocities (`atom->omega`)
    pub omega: &'a [V3],
    /// per-atom radii (`atom->radius`)
    pub radius: &'a [f64],
    /// per-atom masses (`atom->rmass`)
    pub rmass: &'a [f64],
    /// i of each listed pair
    pub pi: &'a [u32],
    /// j of each listed pair ([`crate::neighbor::NeighList::j`])
    pub j: &'a [u32],
    /// per listed pair: the index of j's periodic image in `shift_vec`
    pub shift: &'a [u8],
    /// the vector added to x_j for each image index
    /// ([`crate::neighbor::NeighList::shift_vec`])
    pub shift_vec: &'a [[f64; 3]; 27],
    /// omega is read (else taken as zero, as LAMMPS's omega is without `nve/sphere`)
    pub rotation: bool,
    /// per-atom group bits (LAMMPS `atom->mask`)
    pub mask: &'a [u32],
    /// the group bit of `fix freeze` (0 for none): a contact with a frozen bead takes the other
    /// bead's mass as its effective mass (LAMMPS `freeze_group_bit`)
    pub freeze_bit: u32,
}

impl Contacts<'_> {
    /// x_i - (x_j + image shift), as the serial loop computes it.
    #[inline(always)]
    fn del(&self, k: usize) -> (usize, usize, [f64; 3]) {
        let i = self.pi[k] as usize;
        let j = self.j[k] as usize;
        let s = self.shift_vec[self.shift[k] as usize];
        let (xi, xj) = (self.x[i], self.x[j]);
        (
            i,
            j,
            [
                xi.x - (xj.x + s[0]),
                xi.y - (xj.y + s[1]),
                xi.z - (xj.z + s[2]),
            ],
        )
    }

    /// LAMMPS's effective mass of a pair: `mi mj / (mi + mj)`, or the other bead's mass when
    /// one is frozen (j's test last, as LAMMPS: with both frozen it is `mi`).
    #[inline(always)]
    pub fn meff(&self, i: usize, j: usize, mi: f64, mj: f64) -> f64 {
        let mut meff = mi * mj / (mi + mj);
        if self.freeze_bit != 0 {
            if self.mask[i] & self.freeze_bit != 0 {
                meff = mj;
            }
            if self.mask[j] & self.freeze_bit != 0 {
                meff = mi;
            }
        }
        meff
    }

    /// The two bodies of listed pair `k` for the scalar kernels.
    pub fn bodies(&self, k: usize) -> Bodies {
        let (i, j, del) = self.del(k);
        let (mi, mj) = (self.rmass[i], self.rmass[j]);
        let (vi, vj) = (self.v[i], self.v[j]);
        let (wi, wj) = if self.rotation {
            (self.omega[i], self.omega[j])
        } else {
            Default::default()
        };
        Bodies {
            del,
            rsq: del[0] * del[0] + del[1] * del[1] + del[2] * del[2],
            radi: self.radius[i],
            radj: self.radius[j],
            vi: [vi.x, vi.y, vi.z],
            vj: [vj.x, vj.y, vj.z],
            omegai: [wi.x, wi.y, wi.z],
            omegaj: [wj.x, wj.y, wj.z],
            meff: self.meff(i, j, mi, mj),
        }
    }
}

/// Marks which pairs of `base..base + slot.len()` touch (`rsq < (radi + radj)^2`, the serial
/// loop's test): `slot[k] = k + 1` where they do, 0 (the zero slot) where they do not, and
/// returns their indices. A pair that touches now but did not at the last force call (its slot
/// was 0) starts from a zero shear history: LAMMPS zeroes the history of every open pair at every
/// force call; zeroing it when the contact forms again gives the same values (the history of an
/// open pair is never read) without a pass over the history of every pair on every step.
///
/// A pair that touched at the last force call and does not now gets its force and torque slots
/// zeroed: so the slot of every open pair holds zeros and the per-atom gather reads a pair's slot
/// directly, without going through `slot`.
pub fn classify(
    ctx: &Contacts<'_>,
    base: usize,
    slot: &mut [u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
    mut hist: Option<&mut [[f64; 3]]>,
) -> Vec<u32> {
    let mut ks = vec![0u32; slot.len()];
    let mut m = 0;
    for (dk, t) in slot.iter_mut().enumerate() {
        let k = base + dk;
        let (i, j, del) = ctx.del(k);
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let radsum = ctx.radius[i] + ctx.radius[j];
        let yes = rsq < radsum * radsum;
        let was = *t != 0;
        // branch-free: half the pairs touch, in no predictable order
        *t = (k as u32 + 1) * yes as u32;
        ks[m] = k as u32;
        m += yes as usize;
        // a contact forming or breaking (rare, so a well-predicted branch)
        if yes != was {
            if yes {
                if let Some(h) = hist.as_deref_mut() {
                    h[dk] = [0.0; 3];
                }
            } else {
                f[dk] = [0.0; 3];
                tor[dk] = [0.0; 3];
            }
        }
    }
    ks.truncate(m);
    ks
}

/// One contact, gathered.
#[derive(Clone, Copy)]
struct OneLane {
    del: [f64; 3],
    rsq: f64,
    radi: f64,
    radj: f64,
    vr: [f64; 3],
    wi: [f64; 3],
    wj: [f64; 3],
    meff: f64,
    shear: [f64; 3],
}

/// One group of contacts, gathered.
#[derive(Clone, Copy, Default)]
struct Group {
    del: [[f64; LANES]; 3],
    rsq: [f64; LANES],
    radi: [f64; LANES],
    radj: [f64; LANES],
    vr: [[f64; LANES]; 3],
    wi: [[f64; LANES]; 3],
    wj: [[f64; LANES]; 3],
    meff: [f64; LANES],
    shear: [[f64; LANES]; 3],
}

/// Evaluates the touching pairs `ks` (absolute list indices, within the chunk that starts at
/// `base`), writing each pair's force and torque slot and its shear history.
// the chunk's slices are passed as they are split, not gathered in a struct
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    ctx: &Contacts<'_>,
    law: LaneLaw,
    p: &GranParams,
    base: usize,
    ks: &[u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
    hist: Option<&mut [[f64; 3]]>,
    update: bool,
    dt: f64,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above); `ks` indexes the chunk (classify)
            unsafe {
                match law {
                    LaneLaw::History { hertz } => {
                        avx2::history(ctx, p, hertz, base, ks, f, tor, hist, update, dt)
                    }
                    LaneLaw::NormalOnly { .. } => {
                        evaluate_avx2(ctx, law, p, base, ks, f, tor, hist, update, dt)
                    }
                }
            };
            return;
        }
    }
    evaluate_generic(ctx, law, p, base, ks, f, tor, hist, update, dt)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn evaluate_avx2(
    ctx: &Contacts<'_>,
    law: LaneLaw,
    p: &GranParams,
    base: usize,
    ks: &[u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
    hist: Option<&mut [[f64; 3]]>,
    update: bool,
    dt: f64,
) {
    evaluate_generic(ctx, law, p, base, ks, f, tor, hist, update, dt)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn evaluate_generic(
    ctx: &Contacts<'_>,
    law: LaneLaw,
    p: &GranParams,
    base: usize,
    ks: &[u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
    mut hist: Option<&mut [[f64; 3]]>,
    update: bool,
    dt: f64,
) {
    for group in ks.chunks(LANES) {
        // a short last group repeats its first contact in the unused lanes (results dropped)
        #[inline(always)]
        fn gather_lane(
            ctx: &Contacts<'_>,
            group: &[u32],
            hist: Option<&[[f64; 3]]>,
            base: usize,
            l: usize,
        ) -> OneLane {
            let k = group[if l < group.len() { l } else { 0 }] as usize;
            let (i, j, del) = ctx.del(k);
            let (vi, vj) = (ctx.v[i], ctx.v[j]);
            let (wi, wj) = if ctx.rotation {
                (ctx.omega[i], ctx.omega[j])
            } else {
                Default::default()
            };
            let (mi, mj) = (ctx.rmass[i], ctx.rmass[j]);
            let shear = match hist {
                Some(h) => h[k - base],
                None => [0.0; 3],
            };
            OneLane {
                del,
                rsq: del[0] * del[0] + del[1] * del[1] + del[2] * del[2],
                radi: ctx.radius[i],
                radj: ctx.radius[j],
                vr: [vi.x - vj.x, vi.y - vj.y, vi.z - vj.z],
                wi: [wi.x, wi.y, wi.z],
                wj: [wj.x, wj.y, wj.z],
                meff: ctx.meff(i, j, mi, mj),
                shear,
            }
        }
        let lane = |l: usize| gather_lane(ctx, group, hist.as_deref(), base, l);
        // the lanes are built from values in registers (array literals), not stored lane by
        // lane into memory and reloaded as vectors, which would stall store forwarding
        let (a, b, c, d) = (lane(0), lane(1), lane(2), lane(3));
        macro_rules! v {
            ($($f:tt)+) => {
                [a.$($f)+, b.$($f)+, c.$($f)+, d.$($f)+]
            };
        }
        let mut g = Group {
            del: [v!(del[0]), v!(del[1]), v!(del[2])],
            rsq: v!(rsq),
            radi: v!(radi),
            radj: v!(radj),
            vr: [v!(vr[0]), v!(vr[1]), v!(vr[2])],
            wi: [v!(wi[0]), v!(wi[1]), v!(wi[2])],
            wj: [v!(wj[0]), v!(wj[1]), v!(wj[2])],
            meff: v!(meff),
            shear: [v!(shear[0]), v!(shear[1]), v!(shear[2])],
        };
        let (ef, et) = match law {
            LaneLaw::NormalOnly { hertz } => (normal_only(p, &g, hertz), [[0.0; LANES]; 3]),
            LaneLaw::History { hertz } => history(p, &mut g, hertz, update, dt),
        };
        for (l, &k) in group.iter().enumerate() {
            let s = k as usize - base;
            f[s] = [ef[0][l], ef[1][l], ef[2][l]];
            tor[s] = [et[0][l], et[1][l], et[2][l]];
            if let Some(h) = hist.as_deref_mut() {
                h[s] = [g.shear[0][l], g.shear[1][l], g.shear[2][l]];
            }
        }
    }
}

type L3 = [[f64; LANES]; 3];

/// `gran::normal_only` over lanes.
#[inline(always)]
fn normal_only(p: &GranParams, g: &Group, hertz: bool) -> L3 {
    let mut out = [[0.0; LANES]; 3];
    for l in 0..LANES {
        let r = g.rsq[l].sqrt();
        let rinv = 1.0 / r;
        let rsqinv = 1.0 / g.rsq[l];
        let (dx, dy, dz) = (g.del[0][l], g.del[1][l], g.del[2][l]);
        let vnnr = g.vr[0][l] * dx + g.vr[1][l] * dy + g.vr[2][l] * dz;
        let damp = g.meff[l] * p.gamman * vnnr * rsqinv;
        let radsum = g.radi[l] + g.radj[l];
        let mut ccel = p.kn * (radsum - r) * rinv - damp;
        if hertz {
            ccel *= ((radsum - r) * g.radi[l] * g.radj[l] / radsum).sqrt();
        }
        if p.limit_damping {
            ccel = if ccel < 0.0 { 0.0 } else { ccel };
        }
        out[0][l] = dx * ccel;
        out[1][l] = dy * ccel;
        out[2][l] = dz * ccel;
    }
    out
}

/// `gran::hooke_history` / `gran::hertz_history` (pair, not wall) over lanes.
#[inline(always)]
fn history(p: &GranParams, g: &mut Group, hertz: bool, update: bool, dt: f64) -> (L3, L3) {
    let mut f = [[0.0; LANES]; 3];
    let mut tq = [[0.0; LANES]; 3];
    for l in 0..LANES {
        let rsq = g.rsq[l];
        let r = rsq.sqrt();
        let rinv = 1.0 / r;
        let rsqinv = 1.0 / rsq;
        let (delx, dely, delz) = (g.del[0][l], g.del[1][l], g.del[2][l]);
        let (radi, radj) = (g.radi[l], g.radj[l]);
        let radsum = radi + radj;
        // contact kinematics (gran::contact_kinematics)
        let (vr1, vr2, vr3) = (g.vr[0][l], g.vr[1][l], g.vr[2][l]);
        let vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
        let vn1 = delx * vnnr * rsqinv;
        let vn2 = dely * vnnr * rsqinv;
        let vn3 = delz * vnnr * rsqinv;
        let vt1 = vr1 - vn1;
        let vt2 = vr2 - vn2;
        let vt3 = vr3 - vn3;
        let wr1 = (radi * g.wi[0][l] + radj * g.wj[0][l]) * rinv;
        let wr2 = (radi * g.wi[1][l] + radj * g.wj[1][l]) * rinv;
        let wr3 = (radi * g.wi[2][l] + radj * g.wj[2][l]) * rinv;
        let vtr = [
            vt1 - (delz * wr2 - dely * wr3),
            vt2 - (delx * wr3 - delz * wr1),
            vt3 - (dely * wr1 - delx * wr2),
        ];
        // normal force
        let meff = g.meff[l];
        let damp = meff * p.gamman * vnnr * rsqinv;
        let mut ccel = p.kn * (radsum - r) * rinv - damp;
        let scale = if hertz {
            let polyhertz = ((radsum - r) * radi * radj / radsum).sqrt();
            ccel *= polyhertz;
            polyhertz
        } else {
            1.0
        };
        if p.limit_damping {
            ccel = if ccel < 0.0 { 0.0 } else { ccel };
        }
        // tangential (gran::tangential_history)
        let mut shear = [g.shear[0][l], g.shear[1][l], g.shear[2][l]];
        if update {
            for d in 0..3 {
                shear[d] += vtr[d] * dt;
            }
        }
        let shrsq = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
        let rsht = (shear[0] * delx + shear[1] * dely + shear[2] * delz) * rsqinv;
        if update {
            shear[0] -= rsht * delx;
            shear[1] -= rsht * dely;
            shear[2] -= rsht * delz;
        }
        let mg = meff * p.gammat;
        let mut fs = [
            -scale * (p.kt * shear[0] + mg * vtr[0]),
            -scale * (p.kt * shear[1] + mg * vtr[1]),
            -scale * (p.kt * shear[2] + mg * vtr[2]),
        ];
        let fsmag = (fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]).sqrt();
        let fn_ = p.xmu * (ccel * r).abs();
        // beyond the Coulomb limit: rescale the force and the spring to it; with no shear
        // (sqrt(shrsq) == 0 exactly when shrsq == 0) the force is zero
        let slip = fsmag > fn_;
        let ratio = fn_ / fsmag;
        let stretched = shrsq != 0.0;
        for d in 0..3 {
            let mgv = mg * vtr[d] / p.kt;
            let s_slip = ratio * (shear[d] + mgv) - mgv;
            let f_slip = if stretched { fs[d] * ratio } else { 0.0 };
            shear[d] = if slip && stretched { s_slip } else { shear[d] };
            fs[d] = if slip { f_slip } else { fs[d] };
        }
        for d in 0..3 {
            g.shear[d][l] = shear[d];
        }
        f[0][l] = delx * ccel + fs[0];
        f[1][l] = dely * ccel + fs[1];
        f[2][l] = delz * ccel + fs[2];
        tq[0][l] = rinv * (dely * fs[2] - delz * fs[1]);
        tq[1][l] = rinv * (delz * fs[0] - delx * fs[2]);
        tq[2][l] = rinv * (delx * fs[1] - dely * fs[0]);
    }
    (f, tq)
}

/// The scalar kernel of a lane law, for the test of bit equality.
pub fn scalar(
    law: LaneLaw,
    p: &GranParams,
    c: &Bodies,
    shear: &mut [f64; 3],
    dt: f64,
) -> gran::Effect {
    let radsum = c.radi + c.radj;
    match law {
        LaneLaw::NormalOnly { hertz } => gran::normal_only(p, c, radsum, hertz),
        LaneLaw::History { hertz: false } => gran::hooke_history(p, c, radsum, shear, true, dt),
        LaneLaw::History { hertz: true } => {
            gran::hertz_history(p, c, radsum, None, shear, true, dt)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atoms::V3;

    /// Random contacts (overlaps from tiny to large, sticking and sliding, zero shear, equal and
    /// unequal beads, with and without rotation) through the lanes and through the scalar
    /// kernels: the same bits.
    #[test]
    fn lanes_give_the_scalar_kernels_bits() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 203;
        let mut x = Vec::new();
        let mut v = Vec::new();
        let mut w = Vec::new();
        let mut rad = Vec::new();
        let mut m = Vec::new();
        for _ in 0..2 * n {
            x.push(V3::new(rnd(), rnd(), rnd()));
            v.push(V3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 3.0);
            w.push(V3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 10.0);
            rad.push(0.4 + 0.2 * rnd());
            m.push(0.5 + rnd());
        }
        // pair k: atoms 2k, 2k+1 placed at a random overlap along a random direction
        let mut pi = Vec::new();
        let mut pj = Vec::new();
        for k in 0..n {
            let (a, b) = (2 * k, 2 * k + 1);
            let dir = V3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let overlap = [1e-9, 1e-4, 0.01, 0.1][k % 4] * rnd();
            x[b] = x[a] - dir * (rad[a] + rad[b] - overlap);
            pi.push(a as u32);
            pj.push(b as u32);
        }
        let shift = vec![13u8; n];
        let shift_vec = [[0.0; 3]; 27];
        let mut hist0: Vec<[f64; 3]> = (0..n)
            .map(|k| match k % 3 {
                0 => [0.0; 3],
                1 => [1e-4 * rnd(), -1e-4 * rnd(), 1e-5 * rnd()],
                _ => [0.05 * rnd(), 0.05 * rnd(), -0.05 * rnd()],
            })
            .collect();
        // some beads frozen (group bit 2): their contacts take the other bead's mass
        let mask: Vec<u32> = (0..2 * n).map(|i| if i % 7 == 3 { 3 } else { 1 }).collect();
        for (rotation, freeze_bit) in [(true, 0), (false, 0), (true, 2)] {
            let ctx = Contacts {
                x: &x,
                v: &v,
                omega: &w,
                radius: &rad,
                rmass: &m,
                pi: &pi,
                j: &pj,
                shift: &shift,
                shift_vec: &shift_vec,
                rotation,
                mask: &mask,
                freeze_bit,
            };
            let ks: Vec<u32> = (0..n as u32).collect();
            for law in [
                LaneLaw::NormalOnly { hertz: false },
                LaneLaw::NormalOnly { hertz: true },
                LaneLaw::History { hertz: false },
                LaneLaw::History { hertz: true },
            ] {
                for limit in [false, true] {
                    let p = GranParams {
                        kn: 5200.0,
                        kt: 5200.0 * 2.0 / 7.0,
                        gamman: 5.2,
                        gammat: 2.6,
                        xmu: 0.5,
                        dampflag: 1,
                        limit_damping: limit,
                    };
                    // the dispatched kernel (AVX2 intrinsics where the CPU has them), then
                    // the portable lanes
                    for path in 0..2 {
                        let mut f = vec![[0.0; 3]; n];
                        let mut t = vec![[0.0; 3]; n];
                        let mut h = hist0.clone();
                        let run = if path == 0 {
                            evaluate
                        } else {
                            evaluate_generic
                        };
                        run(
                            &ctx,
                            law,
                            &p,
                            0,
                            &ks,
                            &mut f,
                            &mut t,
                            Some(&mut h),
                            true,
                            1e-3,
                        );
                        for k in 0..n {
                            let mut sh = hist0[k];
                            let e = scalar(law, &p, &ctx.bodies(k), &mut sh, 1e-3);
                            let bits = |a: [f64; 3]| a.map(f64::to_bits);
                            assert_eq!(
                                bits(f[k]),
                                bits(e.f),
                                "force, {law:?} pair {k} path {path}"
                            );
                            assert_eq!(bits(t[k]), bits(e.tor), "torque, {law:?} pair {k}");
                            if matches!(law, LaneLaw::History { .. }) {
                                assert_eq!(bits(h[k]), bits(sh), "shear, {law:?} pair {k}");
                            }
                        }
                    }
                }
            }
            hist0.reverse();
        }
    }
}
