//! The history contact law (`gran/hooke/history`, `gran/hertz/history`) written in AVX2
//! intrinsics, four contacts per 256-bit register.
//!
//! Why by hand: the portable lane code of [`super::lanes`] leaves the compiler to build the
//! lanes from scalars, which it does through the stack (244 instructions per contact, most of
//! them moving data: docs/performance.md). Here each contact's vectors are formed in registers
//! (a 128-bit `[x, y]` load and a scalar `z` per bead, combined per contact before the 4 x 2
//! transpose), and the results are transposed back the same way.
//!
//! Every operation is the one of the scalar kernel, in its order (no fused multiply-add), so the
//! bits are the scalar kernel's: the test of [`super::lanes`] checks this kernel with the others.

#![cfg(target_arch = "x86_64")]

use super::{Contacts, LANES};
use crate::physics::gran::GranParams;
use std::arch::x86_64::*;

/// `[x, y]` and `z` of a 3-vector
#[derive(Clone, Copy)]
struct Xyz(__m128d, __m128d);

#[inline(always)]
unsafe fn load3(p: &[f64]) -> Xyz {
    debug_assert!(p.len() >= 3);
    Xyz(_mm_loadu_pd(p.as_ptr()), _mm_load_sd(p.as_ptr().add(2)))
}

#[inline(always)]
unsafe fn store3(p: &mut [f64; 3], v: Xyz) {
    _mm_storeu_pd(p.as_mut_ptr(), v.0);
    _mm_store_sd(p.as_mut_ptr().add(2), v.1);
}

/// Four `[x, y]` / `z` pairs into the vectors of x, of y and of z over the four lanes.
#[inline(always)]
unsafe fn transpose(a: [Xyz; 4]) -> [__m256d; 3] {
    let x01 = _mm_unpacklo_pd(a[0].0, a[1].0);
    let y01 = _mm_unpackhi_pd(a[0].0, a[1].0);
    let x23 = _mm_unpacklo_pd(a[2].0, a[3].0);
    let y23 = _mm_unpackhi_pd(a[2].0, a[3].0);
    let z01 = _mm_unpacklo_pd(a[0].1, a[1].1);
    let z23 = _mm_unpacklo_pd(a[2].1, a[3].1);
    [
        _mm256_set_m128d(x23, x01),
        _mm256_set_m128d(y23, y01),
        _mm256_set_m128d(z23, z01),
    ]
}

/// The inverse of [`transpose`].
#[inline(always)]
unsafe fn untranspose(v: [__m256d; 3]) -> [Xyz; 4] {
    let (xl, xh) = (_mm256_castpd256_pd128(v[0]), _mm256_extractf128_pd(v[0], 1));
    let (yl, yh) = (_mm256_castpd256_pd128(v[1]), _mm256_extractf128_pd(v[1], 1));
    let (zl, zh) = (_mm256_castpd256_pd128(v[2]), _mm256_extractf128_pd(v[2], 1));
    [
        Xyz(_mm_unpacklo_pd(xl, yl), zl),
        Xyz(_mm_unpackhi_pd(xl, yl), _mm_unpackhi_pd(zl, zl)),
        Xyz(_mm_unpacklo_pd(xh, yh), zh),
        Xyz(_mm_unpackhi_pd(xh, yh), _mm_unpackhi_pd(zh, zh)),
    ]
}

/// What one contact contributes before the transpose.
#[derive(Clone, Copy)]
struct Lane {
    del: Xyz,
    vr: Xyz,
    /// `radi * omega_i + radj * omega_j`
    wsum: Xyz,
    shear: Xyz,
    radi: f64,
    radj: f64,
    mi: f64,
    mj: f64,
    /// i, j frozen (`fix freeze`): all ones or zero, as a blend mask
    frozen_i: i64,
    frozen_j: i64,
}

/// The contacts `ks` of the chunk starting at `base` (see `lanes::evaluate`).
///
/// # Safety
/// The CPU must have AVX2; `ks` must index the chunk's slices (as `lanes::classify` makes it).
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
pub unsafe fn history(
    ctx: &Contacts<'_>,
    p: &GranParams,
    hertz: bool,
    base: usize,
    ks: &[u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
    mut hist: Option<&mut [[f64; 3]]>,
    update: bool,
    dt: f64,
) {
    let zero3 = Xyz(_mm_setzero_pd(), _mm_setzero_pd());
    let one = _mm256_set1_pd(1.0);
    let zero = _mm256_setzero_pd();
    let kn = _mm256_set1_pd(p.kn);
    let kt = _mm256_set1_pd(p.kt);
    let gamman = _mm256_set1_pd(p.gamman);
    let gammat = _mm256_set1_pd(p.gammat);
    let xmu = _mm256_set1_pd(p.xmu);
    let dtv = _mm256_set1_pd(dt);
    let sign = _mm256_set1_pd(-0.0);
    for group in ks.chunks(LANES) {
        let lane = |l: usize| -> Lane {
            let k = group[if l < group.len() { l } else { 0 }] as usize;
            let i = *ctx.pi.get_unchecked(k) as usize;
            let j = *ctx.j.get_unchecked(k) as usize;
            let s = ctx.shift_vec[*ctx.shift.get_unchecked(k) as usize];
            let xi = load3(ctx.x.get_unchecked(i).as_slice());
            let xj = load3(ctx.x.get_unchecked(j).as_slice());
            let sv = load3(&s);
            // x_i - (x_j + shift)
            let del = Xyz(
                _mm_sub_pd(xi.0, _mm_add_pd(xj.0, sv.0)),
                _mm_sub_sd(xi.1, _mm_add_sd(xj.1, sv.1)),
            );
            let vi = load3(ctx.v.get_unchecked(i).as_slice());
            let vj = load3(ctx.v.get_unchecked(j).as_slice());
            let vr = Xyz(_mm_sub_pd(vi.0, vj.0), _mm_sub_sd(vi.1, vj.1));
            let radi = *ctx.radius.get_unchecked(i);
            let radj = *ctx.radius.get_unchecked(j);
            let (wi, wj) = if ctx.rotation {
                (
                    load3(ctx.omega.get_unchecked(i).as_slice()),
                    load3(ctx.omega.get_unchecked(j).as_slice()),
                )
            } else {
                (zero3, zero3)
            };
            let (ri, rj) = (_mm_set1_pd(radi), _mm_set1_pd(radj));
            let wsum = Xyz(
                _mm_add_pd(_mm_mul_pd(ri, wi.0), _mm_mul_pd(rj, wj.0)),
                _mm_add_sd(_mm_mul_sd(ri, wi.1), _mm_mul_sd(rj, wj.1)),
            );
            let shear = match hist.as_deref() {
                Some(h) => load3(h.get_unchecked(k - base)),
                None => zero3,
            };
            Lane {
                del,
                vr,
                wsum,
                shear,
                radi,
                radj,
                mi: *ctx.rmass.get_unchecked(i),
                mj: *ctx.rmass.get_unchecked(j),
                frozen_i: -((*ctx.mask.get_unchecked(i) & ctx.freeze_bit != 0) as i64),
                frozen_j: -((*ctx.mask.get_unchecked(j) & ctx.freeze_bit != 0) as i64),
            }
        };
        let ls = [lane(0), lane(1), lane(2), lane(3)];
        let [delx, dely, delz] = transpose(ls.map(|l| l.del));
        let [vr1, vr2, vr3] = transpose(ls.map(|l| l.vr));
        let [ws1, ws2, ws3] = transpose(ls.map(|l| l.wsum));
        let [mut sh0, mut sh1, mut sh2] = transpose(ls.map(|l| l.shear));
        let radi = _mm256_set_pd(ls[3].radi, ls[2].radi, ls[1].radi, ls[0].radi);
        let radj = _mm256_set_pd(ls[3].radj, ls[2].radj, ls[1].radj, ls[0].radj);
        let mi = _mm256_set_pd(ls[3].mi, ls[2].mi, ls[1].mi, ls[0].mi);
        let mj = _mm256_set_pd(ls[3].mj, ls[2].mj, ls[1].mj, ls[0].mj);

        // the scalar kernel, operation for operation (lanes::history)
        let rsq = _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(delx, delx), _mm256_mul_pd(dely, dely)),
            _mm256_mul_pd(delz, delz),
        );
        let mut meff = _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj));
        if ctx.freeze_bit != 0 {
            // a frozen bead: the other's mass (j's test last, as LAMMPS)
            let fi = _mm256_castsi256_pd(_mm256_set_epi64x(
                ls[3].frozen_i,
                ls[2].frozen_i,
                ls[1].frozen_i,
                ls[0].frozen_i,
            ));
            let fj = _mm256_castsi256_pd(_mm256_set_epi64x(
                ls[3].frozen_j,
                ls[2].frozen_j,
                ls[1].frozen_j,
                ls[0].frozen_j,
            ));
            meff = _mm256_blendv_pd(meff, mj, fi);
            meff = _mm256_blendv_pd(meff, mi, fj);
        }
        let r = _mm256_sqrt_pd(rsq);
        let rinv = _mm256_div_pd(one, r);
        let rsqinv = _mm256_div_pd(one, rsq);
        let radsum = _mm256_add_pd(radi, radj);
        let vnnr = _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(vr1, delx), _mm256_mul_pd(vr2, dely)),
            _mm256_mul_pd(vr3, delz),
        );
        let vn = |d: __m256d| _mm256_mul_pd(_mm256_mul_pd(d, vnnr), rsqinv);
        let vt1 = _mm256_sub_pd(vr1, vn(delx));
        let vt2 = _mm256_sub_pd(vr2, vn(dely));
        let vt3 = _mm256_sub_pd(vr3, vn(delz));
        let wr1 = _mm256_mul_pd(ws1, rinv);
        let wr2 = _mm256_mul_pd(ws2, rinv);
        let wr3 = _mm256_mul_pd(ws3, rinv);
        let vtr = [
            _mm256_sub_pd(
                vt1,
                _mm256_sub_pd(_mm256_mul_pd(delz, wr2), _mm256_mul_pd(dely, wr3)),
            ),
            _mm256_sub_pd(
                vt2,
                _mm256_sub_pd(_mm256_mul_pd(delx, wr3), _mm256_mul_pd(delz, wr1)),
            ),
            _mm256_sub_pd(
                vt3,
                _mm256_sub_pd(_mm256_mul_pd(dely, wr1), _mm256_mul_pd(delx, wr2)),
            ),
        ];
        // normal force
        let damp = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(meff, gamman), vnnr), rsqinv);
        let overlap = _mm256_sub_pd(radsum, r);
        let mut ccel = _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(kn, overlap), rinv), damp);
        let scale = if hertz {
            let polyhertz = _mm256_sqrt_pd(_mm256_div_pd(
                _mm256_mul_pd(_mm256_mul_pd(overlap, radi), radj),
                radsum,
            ));
            ccel = _mm256_mul_pd(ccel, polyhertz);
            polyhertz
        } else {
            one
        };
        if p.limit_damping {
            // ccel < 0 ? 0 : ccel
            let neg = _mm256_cmp_pd(ccel, zero, _CMP_LT_OQ);
            ccel = _mm256_blendv_pd(ccel, zero, neg);
        }
        // tangential
        if update {
            sh0 = _mm256_add_pd(sh0, _mm256_mul_pd(vtr[0], dtv));
            sh1 = _mm256_add_pd(sh1, _mm256_mul_pd(vtr[1], dtv));
            sh2 = _mm256_add_pd(sh2, _mm256_mul_pd(vtr[2], dtv));
        }
        let shrsq = _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(sh0, sh0), _mm256_mul_pd(sh1, sh1)),
            _mm256_mul_pd(sh2, sh2),
        );
        let rsht = _mm256_mul_pd(
            _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(sh0, delx), _mm256_mul_pd(sh1, dely)),
                _mm256_mul_pd(sh2, delz),
            ),
            rsqinv,
        );
        if update {
            sh0 = _mm256_sub_pd(sh0, _mm256_mul_pd(rsht, delx));
            sh1 = _mm256_sub_pd(sh1, _mm256_mul_pd(rsht, dely));
            sh2 = _mm256_sub_pd(sh2, _mm256_mul_pd(rsht, delz));
        }
        let mut sh = [sh0, sh1, sh2];
        let mg = _mm256_mul_pd(meff, gammat);
        // -scale * (kt shear + mg vtr)
        let nscale = _mm256_xor_pd(scale, sign);
        let mut fs = [0, 1, 2].map(|d| {
            _mm256_mul_pd(
                nscale,
                _mm256_add_pd(_mm256_mul_pd(kt, sh[d]), _mm256_mul_pd(mg, vtr[d])),
            )
        });
        let fsmag = _mm256_sqrt_pd(_mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(fs[0], fs[0]), _mm256_mul_pd(fs[1], fs[1])),
            _mm256_mul_pd(fs[2], fs[2]),
        ));
        // |ccel r|: clear the sign bit
        let fnv = _mm256_mul_pd(xmu, _mm256_andnot_pd(sign, _mm256_mul_pd(ccel, r)));
        let slip = _mm256_cmp_pd(fsmag, fnv, _CMP_GT_OQ);
        let ratio = _mm256_div_pd(fnv, fsmag);
        // shrsq != 0 (unordered: a NaN is "not equal", as in the scalar test)
        let stretched = _mm256_cmp_pd(shrsq, zero, _CMP_NEQ_UQ);
        let slip_stretched = _mm256_and_pd(slip, stretched);
        for d in 0..3 {
            let mgv = _mm256_div_pd(_mm256_mul_pd(mg, vtr[d]), kt);
            let s_slip = _mm256_sub_pd(_mm256_mul_pd(ratio, _mm256_add_pd(sh[d], mgv)), mgv);
            let f_slip = _mm256_and_pd(_mm256_mul_pd(fs[d], ratio), stretched);
            sh[d] = _mm256_blendv_pd(sh[d], s_slip, slip_stretched);
            fs[d] = _mm256_blendv_pd(fs[d], f_slip, slip);
        }
        let fx = _mm256_add_pd(_mm256_mul_pd(delx, ccel), fs[0]);
        let fy = _mm256_add_pd(_mm256_mul_pd(dely, ccel), fs[1]);
        let fz = _mm256_add_pd(_mm256_mul_pd(delz, ccel), fs[2]);
        let t0 = _mm256_mul_pd(
            rinv,
            _mm256_sub_pd(_mm256_mul_pd(dely, fs[2]), _mm256_mul_pd(delz, fs[1])),
        );
        let t1 = _mm256_mul_pd(
            rinv,
            _mm256_sub_pd(_mm256_mul_pd(delz, fs[0]), _mm256_mul_pd(delx, fs[2])),
        );
        let t2 = _mm256_mul_pd(
            rinv,
            _mm256_sub_pd(_mm256_mul_pd(delx, fs[1]), _mm256_mul_pd(dely, fs[0])),
        );
        let fo = untranspose([fx, fy, fz]);
        let to = untranspose([t0, t1, t2]);
        let so = untranspose(sh);
        for (l, &k) in group.iter().enumerate() {
            let s = k as usize - base;
            store3(f.get_unchecked_mut(s), fo[l]);
            store3(tor.get_unchecked_mut(s), to[l]);
            if let Some(h) = hist.as_deref_mut() {
                store3(h.get_unchecked_mut(s), so[l]);
            }
        }
    }
}
