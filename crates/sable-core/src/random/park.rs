//! Park–Miller "minimal standard" random number generator, reproducing the
//! generator LAMMPS calls `RanPark` (LAMMPS 22 Jul 2025, `src/random_park.cpp`)
//! to the last bit.
//!
//! The generator is a multiplicative congruential generator
//! `s <- 16807 * s mod (2^31 - 1)`, evaluated with Schrage's trick so that
//! every intermediate value fits in a signed 32-bit integer.  A uniform
//! deviate is `s * (1 / (2^31 - 1))`: LAMMPS multiplies by the reciprocal
//! (computed once in double precision) rather than dividing, and we do the
//! same because the two differ in the last bit for some states.
//!
//! Used by LAMMPS (and therefore by sable) for `fix pour`, `fix deposit`,
//! `create_atoms random`, `displace_atoms random`, `set type/fraction`,
//! `velocity ... loop geom`, and others.
//!
//! Only `std` is used so this file can be dropped into any crate.

/// Multiplier of the Park–Miller generator.
const IA: i32 = 16807;
/// Modulus 2^31 - 1 (a Mersenne prime).
const IM: i32 = 2147483647;
/// Schrage decomposition of the modulus: IM = IA * IQ + IR.
const IQ: i32 = 127773;
const IR: i32 = 2836;
/// Reciprocal of the modulus, rounded once to double, as LAMMPS's `AM` macro.
const AM: f64 = 1.0 / (IM as f64);

/// Everything needed to resume a `RanPark` stream exactly (the integer state
/// and the cached second Gaussian value of the polar method).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RanParkState {
    /// Current integer state, in 1..=2^31-2.
    pub seed: i32,
    /// True when `gaussian()` holds an unused second value.
    pub has_cached_gaussian: bool,
    /// The cached second Gaussian value (meaningful only if the flag is set).
    pub cached_gaussian: f64,
}

/// Park–Miller generator with the exact arithmetic of LAMMPS's `RanPark`.
#[derive(Debug, Clone)]
pub struct RanPark {
    seed: i32,
    save: bool,
    second: f64,
}

impl RanPark {
    /// Creates a generator from a strictly positive seed.  LAMMPS refuses a
    /// seed <= 0 ("Invalid seed for Park random # generator"), since 0 is a
    /// fixed point of the recurrence; we return the same message as an error.
    pub fn new(seed: i32) -> Result<Self, String> {
        if seed <= 0 {
            return Err("Invalid seed for Park random # generator".to_string());
        }
        Ok(RanPark {
            seed,
            save: false,
            second: 0.0,
        })
    }

    /// Next uniform deviate in the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        // Schrage: IA*s mod IM = IA*(s mod IQ) - IR*(s div IQ), plus IM if < 0.
        // With s < 2^31 both products stay below 2^31 (max 2147480811).
        let k = self.seed / IQ;
        let mut s = IA * (self.seed - k * IQ) - IR * k;
        if s < 0 {
            s += IM;
        }
        self.seed = s;
        AM * (s as f64)
    }

    /// Standard normal deviate by the Marsaglia polar method.  Each pair of
    /// accepted uniforms yields two normals: the first call returns
    /// `v2 * fac` and caches `v1 * fac`, which the next call returns without
    /// drawing.  Candidates with s >= 1 or s == 0 are rejected.
    pub fn gaussian(&mut self) -> f64 {
        if self.save {
            self.save = false;
            return self.second;
        }
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        self.second = v1 * fac;
        self.save = true;
        v2 * fac
    }

    /// Restarts the stream from a new positive seed and drops any cached
    /// Gaussian value (LAMMPS `RanPark::reset(int)`).
    pub fn reset(&mut self, seed: i32) -> Result<(), String> {
        if seed <= 0 {
            return Err("Invalid seed for Park random # generator".to_string());
        }
        self.seed = seed;
        self.save = false;
        Ok(())
    }

    /// Reseeds from a base seed and a point, so that the numbers drawn for a
    /// given atom depend only on its coordinates (LAMMPS
    /// `RanPark::reset(int ibase, double *coord)`, used by `displace_atoms
    /// random`, `set type/fraction`, `velocity loop geom`, ...).
    ///
    /// The new state is Bob Jenkins' one-at-a-time hash of the 4 bytes of
    /// `ibase` followed by the 24 bytes of the three doubles, in memory
    /// order (little-endian on x86).  LAMMPS feeds the bytes through a plain
    /// `char`, which is signed on x86, so each byte is sign-extended before
    /// being added.  Only the low 27 bits of the hash are kept (mask
    /// 0x7ffffff, although the LAMMPS comment speaks of 31 bits); a zero
    /// result becomes 1.  Five uniforms are then discarded and the Gaussian
    /// cache is cleared.
    pub fn reset_coord(&mut self, ibase: i32, coord: [f64; 3]) {
        let mut hash: u32 = 0;
        let mut mix = |byte: u8| {
            hash = hash.wrapping_add((byte as i8) as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in ibase.to_le_bytes() {
            mix(b);
        }
        for c in coord {
            for b in c.to_le_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);

        let mut seed = (hash & 0x7ff_ffff) as i32;
        if seed == 0 {
            seed = 1;
        }
        self.seed = seed;
        for _ in 0..5 {
            self.uniform();
        }
        self.save = false;
    }

    /// Current integer state (LAMMPS `RanPark::state()`).
    pub fn state(&self) -> i32 {
        self.seed
    }

    /// Full state, including the cached Gaussian, for checkpointing.
    pub fn full_state(&self) -> RanParkState {
        RanParkState {
            seed: self.seed,
            has_cached_gaussian: self.save,
            cached_gaussian: self.second,
        }
    }

    /// Rebuilds a generator from a checkpointed state.
    pub fn from_state(st: RanParkState) -> Result<Self, String> {
        if st.seed <= 0 || st.seed == IM {
            return Err(format!("Invalid RanPark state {}", st.seed));
        }
        Ok(RanPark {
            seed: st.seed,
            save: st.has_cached_gaussian,
            second: st.cached_gaussian,
        })
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    #[test]
    fn rejects_non_positive_seed() {
        assert!(RanPark::new(0).is_err());
        assert!(RanPark::new(-5).is_err());
        let mut r = RanPark::new(1).unwrap();
        assert!(r.reset(0).is_err());
    }

    #[test]
    fn first_draw_from_seed_one() {
        let mut r = RanPark::new(1).unwrap();
        let u = r.uniform();
        assert_eq!(r.state(), 16807);
        assert_eq!(u.to_bits(), (AM * 16807.0).to_bits());
        assert_eq!(u, 7.826369259425611e-06);
        assert_eq!(r.uniform(), AM * 282475249.0);
    }

    #[test]
    fn park_miller_reference_state() {
        // Park & Miller (1988): from seed 1, the 10000th state is 1043618065.
        let mut r = RanPark::new(1).unwrap();
        for _ in 0..10000 {
            r.uniform();
        }
        assert_eq!(r.state(), 1043618065);
    }

    #[test]
    fn schrage_matches_wide_arithmetic() {
        let mut r = RanPark::new(300719).unwrap();
        let mut s: i64 = 300719;
        for _ in 0..100_000 {
            r.uniform();
            s = (s * 16807) % 2147483647;
            assert_eq!(r.state() as i64, s);
        }
        // largest possible state
        let mut r = RanPark::new(IM - 1).unwrap();
        r.uniform();
        assert_eq!(r.state() as i64, ((IM as i64 - 1) * 16807) % (IM as i64));
    }

    #[test]
    fn uniform_stays_in_open_interval() {
        let mut r = RanPark::new(12345).unwrap();
        for _ in 0..100_000 {
            let u = r.uniform();
            assert!(u > 0.0 && u < 1.0);
        }
    }

    #[test]
    fn gaussian_caches_second_value() {
        let mut r = RanPark::new(987654).unwrap();
        let mut w = RanPark::new(987654).unwrap();
        // replay the polar method by hand
        let (v1, v2, rsq) = loop {
            let v1 = 2.0 * w.uniform() - 1.0;
            let v2 = 2.0 * w.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                break (v1, v2, rsq);
            }
        };
        let fac = (-2.0 * rsq.ln() / rsq).sqrt();
        let g1 = r.gaussian();
        let st = r.state();
        let g2 = r.gaussian();
        assert_eq!(g1, v2 * fac);
        assert_eq!(g2, v1 * fac);
        // the second value consumed no uniforms
        assert_eq!(st, r.state());
        assert_eq!(st, w.state());
        // reset drops the cache
        r.gaussian();
        r.reset(987654).unwrap();
        assert_eq!(r.gaussian(), g1);
    }

    #[test]
    fn gaussian_moments_are_sane() {
        let mut r = RanPark::new(4242).unwrap();
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let g = r.gaussian();
            s1 += g;
            s2 += g * g;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
    }

    #[test]
    fn reset_coord_is_deterministic_and_position_dependent() {
        let mut a = RanPark::new(1).unwrap();
        let mut b = RanPark::new(99).unwrap();
        a.reset_coord(4567, [1.0, 2.0, 3.0]);
        b.reset_coord(4567, [1.0, 2.0, 3.0]);
        assert_eq!(a.state(), b.state());
        let s = a.state();
        b.reset_coord(4567, [1.0, 2.0, 3.0000000000000004]);
        assert_ne!(s, b.state());
    }

    #[test]
    fn reset_coord_known_values() {
        // Values checked against LAMMPS 22 Jul 2025 `displace_atoms random`
        // (see tests/lammps_pour.rs, case `displace_random`): here only the
        // hash itself is pinned, computed independently below.
        fn jenkins(bytes: &[u8]) -> u32 {
            let mut h: u32 = 0;
            for &b in bytes {
                h = h.wrapping_add(b as i8 as i32 as u32);
                h = h.wrapping_add(h << 10);
                h ^= h >> 6;
            }
            h = h.wrapping_add(h << 3);
            h ^= h >> 11;
            h.wrapping_add(h << 15)
        }
        let coord = [0.5f64, -1.25, 7.0];
        let mut bytes = 12345i32.to_le_bytes().to_vec();
        for c in coord {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
        let mut seed = (jenkins(&bytes) & 0x7ffffff) as i64;
        if seed == 0 {
            seed = 1;
        }
        for _ in 0..5 {
            seed = seed * 16807 % 2147483647;
        }
        let mut r = RanPark::new(3).unwrap();
        r.reset_coord(12345, coord);
        assert_eq!(r.state() as i64, seed);
    }

    #[test]
    fn reset_coord_matches_lammps_displace_atoms() {
        // LAMMPS 22 Jul 2025: `displace_atoms all random 0.3 0.2 0.1 87287
        // units box` moved the atom at x0 to x1 (x += d * 2 * (u - 0.5)
        // after reset(87287, x0)).
        let x0 = [-0.1698419061348968, 1.4670835907883397, 1.2739103796304718];
        let x1: [f64; 3] = [0.10547294561074722, 1.4782257834813675, 1.3073266754892314];
        let d = [0.3, 0.2, 0.1];
        let mut r = RanPark::new(1).unwrap();
        r.reset_coord(87287, x0);
        for k in 0..3 {
            let x = x0[k] + d[k] * 2.0 * (r.uniform() - 0.5);
            assert_eq!(x.to_bits(), x1[k].to_bits());
        }
    }

    #[test]
    fn warmed_up_stream_matches_lammps_fix_pour() {
        // LAMMPS 22 Jul 2025, fix pour seed 300719 (30 draws discarded):
        // the first bead of region block -9 9 -9 9 150 199 lies at
        // (-1.218668862347803, 1.8324305204825606, 169.96117796907708).
        let mut r = RanPark::new(300719).unwrap();
        for _ in 0..30 {
            r.uniform();
        }
        let u = r.uniform();
        let z = 199.0 - u * u * (199.0 - 150.0);
        let x = -9.0 + r.uniform() * (9.0 - -9.0);
        let y = -9.0 + r.uniform() * (9.0 - -9.0);
        assert_eq!(
            [x, y, z],
            [-1.218668862347803, 1.8324305204825606, 169.96117796907708]
        );
    }

    #[test]
    fn full_state_round_trip() {
        let mut r = RanPark::new(777).unwrap();
        r.gaussian();
        let st = r.full_state();
        let mut q = RanPark::from_state(st).unwrap();
        for _ in 0..10 {
            assert_eq!(r.gaussian().to_bits(), q.gaussian().to_bits());
        }
    }
}
