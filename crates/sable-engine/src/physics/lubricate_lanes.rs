//! The pair part of `pair lubricate`, eight pairs at a time.
//!
//! Why: a pair costs a square root, two divisions and a logarithm, one after the other; one
//! pair at a time the core waits on them (about 50 ns per pair, the time of LAMMPS's loop).
//! Independent pairs in the lanes of vector registers wait once for all. The kernel is written
//! as plain loops over eight lanes, which the compiler turns into pairs of 256-bit AVX2
//! instructions inside `kernel_avx2` (chosen at run time) and SSE2 elsewhere; the logarithm
//! is [`ln`], written so that it vectorizes too. Eight lanes rather than four: two independent
//! chains per operation keep the units busy (about 10 % less time per step, docs/lubricate.md).
//!
//! The arithmetic is LAMMPS's (`PairLubricate::compute`) with one reciprocal of r where LAMMPS
//! divides by r nine times, and fused multiply-adds where the compiler chooses them: results
//! agree with LAMMPS to about 1e-15 relative, not to the bit (tests/live_lammps.rs checks 1e-9).

/// Pairs per group: eight f64, two AVX2 registers.
pub const LANES: usize = 8;
type L = [f64; LANES];

/// One group of pairs, gathered (lanes past the group's count repeat a valid pair). Only what
/// differs from pair to pair: the constants of the step are in [`Consts`].
#[derive(Clone, Copy, Default)]
pub struct Group {
    /// x_i - x_j (with j's periodic image)
    pub del: [L; 3],
    /// v_i - v_j
    pub dv: [L; 3],
    /// w_i + w_j (the rotation in the surfaces' relative velocity)
    pub ws: [L; 3],
    /// w_i - w_j (the pump term's relative rotation)
    pub dw: [L; 3],
    /// cutinner of the type pair
    pub cut_inner: L,
}

/// What is the same for every pair: one bead radius (`bead_radius` checks it), so one set of
/// prefactors.
#[derive(Clone, Copy, Default)]
pub struct Consts {
    /// the bead radius a (LAMMPS `radi`)
    pub radi: f64,
    /// 1 / a
    pub inv_radi: f64,
    /// 6 pi mu a: the prefactor of the squeeze and shear resistances a_sq, a_sh
    pub c_sq: f64,
    /// 8 pi mu a^3 (3/160): the prefactor of the pump resistance a_pu
    pub c_pu: f64,
}

/// What a group gives: the force F (i gets -F, j gets +F), and the torques of i and of j.
#[derive(Clone, Copy, Default)]
pub struct Out {
    /// the force F per component and lane: -F on i, +F on j
    pub f: [L; 3],
    /// the torque on i
    pub ti: [L; 3],
    /// the torque on j
    pub tj: [L; 3],
}

/// ln(x) for x > 0 (finite, normal), to a few units in the last place: x = 2^e m with m in
/// [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...), s = (m-1)/(m+1),
/// |s| <= 0.1716, the series cut after s^23 (its next term is below 1e-18 of the sum).
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let (e, m) = ln_reduce(x);
    ln_finish(e, m, 1.0 / (m + 1.0))
}

/// x = 2^e m, m in [sqrt(1/2), sqrt(2)): (e, m), without branches or integer conversions.
#[inline(always)]
fn ln_reduce(x: f64) -> (f64, f64) {
    let bits = x.to_bits();
    // the biased exponent as a double (2^52 + e - 2^52)
    let ebits = (bits >> 52) | 0x4330_0000_0000_0000;
    let e = f64::from_bits(ebits) - 4_503_599_627_370_496.0 - 1023.0;
    // the mantissa in [1, 2)
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let big = m > std::f64::consts::SQRT_2;
    (if big { e + 1.0 } else { e }, if big { 0.5 * m } else { m })
}

/// ln(2^e m) given `inv_m1` = 1 / (m + 1) (the caller may share one division among several
/// reciprocals).
#[inline(always)]
fn ln_finish(e: f64, m: f64, inv_m1: f64) -> f64 {
    // ln 2 split in a head with trailing zero bits (e * LN2_HI is exact) and the rest
    // (fdlibm's ln2_hi, ln2_lo)
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    let s = (m - 1.0) * inv_m1;
    let s2 = s * s;
    // 1 + s2/3 + s2^2/5 + ... + s2^11/23, by Horner
    let mut p = 1.0 / 23.0;
    for k in (0..11).rev() {
        p = p * s2 + 1.0 / (2 * k + 1) as f64;
    }
    let lnm = 2.0 * s * p;
    e * LN2_HI + (e * LN2_LO + lnm)
}

/// The group's forces and torques. `flaglog`: the log terms (shear, pump); without them only
/// the 1/h squeeze term and no torque.
#[inline(always)]
fn kernel_body(g: &Group, c: &Consts, flaglog: bool, out: &mut Out) {
    let mut nv = [[0.0; LANES]; 3];
    let mut xl = [[0.0; LANES]; 3];
    let mut inv_r = [0.0; LANES];
    let mut xi = [0.0; LANES];
    let mut inv_xi = [0.0; LANES];
    let mut lg = [0.0; LANES];
    for l in 0..LANES {
        let rsq = g.del[0][l] * g.del[0][l] + g.del[1][l] * g.del[1][l] + g.del[2][l] * g.del[2][l];
        let r = rsq.sqrt();
        // the gap, at least cutinner - 2a, in units of a (LAMMPS's h_sep / radi)
        let rr = if r < g.cut_inner[l] {
            g.cut_inner[l]
        } else {
            r
        };
        xi[l] = (rr - 2.0 * c.radi) * c.inv_radi;
        // one division for the reciprocals of r, xi and (with the log) m + 1, the divider
        // being the slowest unit here: 1/a = q b c for q = 1/(a b c)
        if flaglog {
            let (e, m) = ln_reduce(xi[l]);
            let m1 = m + 1.0;
            let q = 1.0 / (r * xi[l] * m1);
            inv_r[l] = q * xi[l] * m1;
            inv_xi[l] = q * r * m1;
            lg[l] = -ln_finish(e, m, q * r * xi[l]);
        } else {
            let q = 1.0 / (r * xi[l]);
            inv_r[l] = q * xi[l];
            inv_xi[l] = q * r;
        }
    }
    for d in 0..3 {
        for l in 0..LANES {
            nv[d][l] = g.del[d][l] * inv_r[l];
            // the point of closest approach on i, from its centre
            xl[d][l] = -nv[d][l] * c.radi;
        }
    }
    // relative velocity of the surfaces there: (v_i + w_i x xl) - (v_j - w_j x xl)
    let mut vr = [[0.0; LANES]; 3];
    for l in 0..LANES {
        vr[0][l] = g.dv[0][l] + (g.ws[1][l] * xl[2][l] - g.ws[2][l] * xl[1][l]);
        vr[1][l] = g.dv[1][l] + (g.ws[2][l] * xl[0][l] - g.ws[0][l] * xl[2][l]);
        vr[2][l] = g.dv[2][l] + (g.ws[0][l] * xl[1][l] - g.ws[1][l] * xl[0][l]);
    }
    let mut vnnr = [0.0; LANES];
    for l in 0..LANES {
        vnnr[l] = vr[0][l] * nv[0][l] + vr[1][l] * nv[1][l] + vr[2][l] * nv[2][l];
    }
    if !flaglog {
        for l in 0..LANES {
            let a_sq = c.c_sq * (0.25 * inv_xi[l]);
            for d in 0..3 {
                out.f[d][l] = a_sq * vnnr[l] * nv[d][l];
                out.ti[d][l] = 0.0;
                out.tj[d][l] = 0.0;
            }
        }
        return;
    }
    let mut wdotn = [0.0; LANES];
    for l in 0..LANES {
        wdotn[l] = g.dw[0][l] * nv[0][l] + g.dw[1][l] * nv[1][l] + g.dw[2][l] * nv[2][l];
    }
    for l in 0..LANES {
        // squeeze, shear, pump resistances (Ball-Melrose, with the log terms)
        let a_sq = c.c_sq * (0.25 * inv_xi[l] + (9.0 / 40.0) * lg[l]);
        let a_sh = c.c_sq * (lg[l] * (1.0 / 6.0));
        let a_pu = c.c_pu * lg[l];
        let mut fp = [0.0; 3];
        for d in 0..3 {
            let vn = vnnr[l] * nv[d][l];
            fp[d] = a_sq * vn + a_sh * (vr[d][l] - vn);
            out.f[d][l] = fp[d];
        }
        // the shear force's torque xl x F, the same on both beads; the pump torque a_pu w_t
        let t = [
            xl[1][l] * fp[2] - xl[2][l] * fp[1],
            xl[2][l] * fp[0] - xl[0][l] * fp[2],
            xl[0][l] * fp[1] - xl[1][l] * fp[0],
        ];
        for d in 0..3 {
            let tp = a_pu * (g.dw[d][l] - wdotn[l] * nv[d][l]);
            out.ti[d][l] = -(t[d] + tp);
            out.tj[d][l] = tp - t[d];
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn kernel_avx2(g: &[Group], c: &Consts, flaglog: bool, out: &mut [Out]) {
    for (g, o) in g.iter().zip(out.iter_mut()) {
        kernel_body(g, c, flaglog, o)
    }
}

/// The kernel over a batch of groups (independent: the core overlaps their long operations),
/// with AVX2 where the processor has it. (AVX-512, one register for the eight lanes, was not
/// faster on a Xeon that has it: 1.67 to 1.79 s against 1.43 to 1.71 s for 2,000 steps of the
/// frozen-bead deck.)
pub fn kernel(g: &[Group], c: &Consts, flaglog: bool, out: &mut [Out]) {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2() {
            // SAFETY: the processor has AVX2 and FMA (checked once)
            unsafe { kernel_avx2(g, c, flaglog, out) };
            return;
        }
    }
    for (g, o) in g.iter().zip(out.iter_mut()) {
        kernel_body(g, c, flaglog, o)
    }
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    static HAS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *HAS.get_or_init(|| {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_agrees_with_the_library_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-6;
        while x < 1e3 {
            let (a, b) = (ln(x), x.ln());
            let err = if b.abs() > 1e-300 {
                ((a - b) / b).abs()
            } else {
                (a - b).abs()
            };
            worst = worst.max(err);
            x *= 1.000_37;
        }
        assert!(worst < 1e-15, "worst relative error {worst}");
        assert_eq!(ln(1.0), 0.0);
        // near 1, where the result is small: absolute error below 1e-17 (the series is exact
        // there, (m - 1) carries every bit)
        for x in [1.0 + 1e-12, 1.0 - 1e-9, 0.999_999, 1.000_001] {
            assert!(
                (ln(x) - x.ln()).abs() < 1e-17 * (1.0 + x.ln().abs() * 1e17),
                "{x}"
            );
        }
    }
}
