//! Granular contact laws of LAMMPS's `pair_style gran/hooke`, `gran/hooke/history` and
//! `gran/hertz/history` (doc `pair_gran.rst`; source `src/GRANULAR/pair_gran_*.cpp`).
//!
//! The kernels hold only the contact mathematics; the loop over pairs, the neighbor list and the
//! history storage live in the engine. Operations are written component by component in the order
//! LAMMPS performs them, so that results agree with LAMMPS to round-off and the loop can later be
//! vectorised over lanes.
//!
//! Notation (LAMMPS's): `del = x_i - x_j`, `r = |del|`, overlap `radsum - r`; `vnnr = v_r . del`;
//! `meff` the effective mass; `ccel` the normal force divided by `r` (so the normal force on `i` is
//! `ccel * del`); the tangential force `fs` with the Coulomb limit `xmu * |ccel * r|`.
//!
//! A wall (`fix wall/gran` in its 2013 form) is the same law with body `j` the wall: `radj = 0` in
//! the rotation term and in `radsum`, `v_j` the wall velocity, `meff = m_i`.

/// Which contact law a granular pair style evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GranLaw {
    /// `gran/hooke` (LAMMPS `PairGranHooke`): no shear history
    Hooke,
    /// `gran/hooke/history` (LAMMPS `PairGranHookeHistory`)
    HookeHistory,
    /// `gran/hertz/history` (LAMMPS `PairGranHertzHistory`)
    HertzHistory,
}

impl GranLaw {
    /// Whether the law keeps a per-pair shear history (LAMMPS `Pair::history`): all but
    /// `gran/hooke`.
    pub fn has_history(self) -> bool {
        !matches!(self, GranLaw::Hooke)
    }

    /// The pair style that computes this law.
    pub fn style(self) -> &'static str {
        match self {
            GranLaw::Hooke => "gran/hooke",
            GranLaw::HookeHistory => "gran/hooke/history",
            GranLaw::HertzHistory => "gran/hertz/history",
        }
    }

    /// The law of a granular pair style's name (a restart file's).
    pub fn of_style(name: &str) -> Option<GranLaw> {
        [GranLaw::Hooke, GranLaw::HookeHistory, GranLaw::HertzHistory]
            .into_iter()
            .find(|l| l.style() == name)
    }
}

/// Coefficients shared by the three granular pair styles (`pair_style gran/* Kn Kt gamma_n
/// gamma_t xmu dampflag [limit_damping]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GranParams {
    /// `Kn`, the normal elastic constant (LAMMPS `PairGranHookeHistory::kn`): force/distance,
    /// pressure for Hertz
    pub kn: f64,
    /// `Kt`, the tangential elastic constant (LAMMPS `kt`; NULL in the deck: Kn 2/7)
    pub kt: f64,
    /// `gamma_n`, the normal damping (LAMMPS `gamman`): 1/time, 1/(time distance) for Hertz
    pub gamman: f64,
    /// `gamma_t`, the tangential damping (LAMMPS `gammat`; NULL: gamma_n/2; 0 with dampflag 0)
    pub gammat: f64,
    /// `xmu`, the friction coefficient: the tangential force is capped at `xmu` times the
    /// normal force (LAMMPS `xmu`)
    pub xmu: f64,
    /// `dampflag` as given, 0 or 1 (LAMMPS `dampflag`): 0 has already set `gammat` to 0; kept
    /// for restart files
    pub dampflag: i32,
    /// `limit_damping`: the normal force is never attractive (clamped at zero).
    pub limit_damping: bool,
}

/// The two bodies of one contact. For a wall, `radj = 0`, `omegaj = 0`, `vj` = wall velocity.
#[derive(Clone, Copy, Debug)]
pub struct Bodies {
    /// x_i - x_j
    pub del: [f64; 3],
    /// |del|^2 (LAMMPS `rsq`)
    pub rsq: f64,
    /// radius of i
    pub radi: f64,
    /// radius of j (0 for a wall)
    pub radj: f64,
    /// velocity of i
    pub vi: [f64; 3],
    /// velocity of j (the wall's velocity)
    pub vj: [f64; 3],
    /// angular velocity of i (zero when omega is not read)
    pub omegai: [f64; 3],
    /// angular velocity of j (zero for a wall)
    pub omegaj: [f64; 3],
    /// the effective mass (LAMMPS `meff`): mi mj / (mi + mj), the other bead's mass against a
    /// frozen one, mi against a wall
    pub meff: f64,
}

/// What a contact does: `f` is the force on `i` (minus the force on `j`); the torque on `i` is
/// `-radi * tor` and on `j` is `-radj * tor` (LAMMPS's `tor1..3`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Effect {
    /// the force on i (LAMMPS `fx fy fz`); j gets minus it
    pub f: [f64; 3],
    /// LAMMPS `tor1 tor2 tor3`: the torque on i is `-radi * tor`, on j `-radj * tor`
    pub tor: [f64; 3],
}

/// Relative velocities at the contact: normal part removed, rotation added.
#[inline(always)]
fn contact_kinematics(c: &Bodies, rinv: f64, rsqinv: f64) -> (f64, [f64; 3]) {
    let [delx, dely, delz] = c.del;
    // relative translational velocity
    let vr1 = c.vi[0] - c.vj[0];
    let vr2 = c.vi[1] - c.vj[1];
    let vr3 = c.vi[2] - c.vj[2];
    // normal component
    let vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
    let vn1 = delx * vnnr * rsqinv;
    let vn2 = dely * vnnr * rsqinv;
    let vn3 = delz * vnnr * rsqinv;
    // tangential component
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    // relative rotational velocity
    let wr1 = (c.radi * c.omegai[0] + c.radj * c.omegaj[0]) * rinv;
    let wr2 = (c.radi * c.omegai[1] + c.radj * c.omegaj[1]) * rinv;
    let wr3 = (c.radi * c.omegai[2] + c.radj * c.omegaj[2]) * rinv;
    // relative velocity of the contact points, tangential part
    let vtr1 = vt1 - (delz * wr2 - dely * wr3);
    let vtr2 = vt2 - (delx * wr3 - delz * wr1);
    let vtr3 = vt3 - (dely * wr1 - delx * wr2);
    (vnnr, [vtr1, vtr2, vtr3])
}

#[inline(always)]
fn torque_of(del: [f64; 3], rinv: f64, fs: [f64; 3]) -> [f64; 3] {
    [
        rinv * (del[1] * fs[2] - del[2] * fs[1]),
        rinv * (del[2] * fs[0] - del[0] * fs[2]),
        rinv * (del[0] * fs[1] - del[1] * fs[0]),
    ]
}

/// Normal force only (frictionless contacts): spring and damping, no history, no torque;
/// `hertz` scales it by sqrt(overlap * reff) as gran/hertz/history.
#[inline(always)]
pub fn normal_only(p: &GranParams, c: &Bodies, radsum: f64, hertz: bool) -> Effect {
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
    Effect {
        f: [dx * ccel, dy * ccel, dz * ccel],
        tor: [0.0; 3],
    }
}

/// `gran/hooke`: Hookean normal force with velocity damping; tangential force is damping only,
/// limited by Coulomb friction (no history).
#[inline(always)]
pub fn hooke(p: &GranParams, c: &Bodies, radsum: f64) -> Effect {
    let r = c.rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / c.rsq;
    let (vnnr, vtr) = contact_kinematics(c, rinv, rsqinv);
    let vrel = (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]).sqrt();
    // normal force = Hookean contact + normal velocity damping
    let damp = c.meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    // tangential: damping, capped at the Coulomb limit
    let fn_ = p.xmu * (ccel * r).abs();
    let fs = c.meff * p.gammat * vrel;
    let ft = if vrel != 0.0 { fn_.min(fs) / vrel } else { 0.0 };
    let fs = [-ft * vtr[0], -ft * vtr[1], -ft * vtr[2]];
    Effect {
        f: [
            c.del[0] * ccel + fs[0],
            c.del[1] * ccel + fs[1],
            c.del[2] * ccel + fs[2],
        ],
        tor: torque_of(c.del, rinv, fs),
    }
}

/// Shared tangential part of the history laws: accumulate the shear displacement, rotate it into
/// the tangent plane, compute the spring-dashpot force scaled by `scale` (1 for Hooke, the Hertz
/// factor for Hertz) and apply the Coulomb limit, rescaling the stored displacement so that the
/// spring is consistent with the limited force (pair_gran.rst: "history effects").
// a hot inline kernel: its inputs are passed as values, not gathered in a struct
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn tangential_history(
    p: &GranParams,
    c: &Bodies,
    vtr: [f64; 3],
    ccel: f64,
    r: f64,
    rsqinv: f64,
    scale: f64,
    shear: &mut [f64; 3],
    update: bool,
    dt: f64,
) -> [f64; 3] {
    let [delx, dely, delz] = c.del;
    if update {
        shear[0] += vtr[0] * dt;
        shear[1] += vtr[1] * dt;
        shear[2] += vtr[2] * dt;
    }
    let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
    // rotate shear displacements into the current tangent plane (no rescaling of its length)
    let mut rsht = shear[0] * delx + shear[1] * dely + shear[2] * delz;
    rsht *= rsqinv;
    if update {
        shear[0] -= rsht * delx;
        shear[1] -= rsht * dely;
        shear[2] -= rsht * delz;
    }
    let mg = c.meff * p.gammat;
    let mut fs = [
        -scale * (p.kt * shear[0] + mg * vtr[0]),
        -scale * (p.kt * shear[1] + mg * vtr[1]),
        -scale * (p.kt * shear[2] + mg * vtr[2]),
    ];
    let fsmag = (fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]).sqrt();
    let fn_ = p.xmu * (ccel * r).abs();
    if fsmag > fn_ {
        if shrmag != 0.0 {
            let ratio = fn_ / fsmag;
            for k in 0..3 {
                shear[k] = ratio * (shear[k] + mg * vtr[k] / p.kt) - mg * vtr[k] / p.kt;
                fs[k] *= ratio;
            }
        } else {
            fs = [0.0; 3];
        }
    }
    fs
}

/// `gran/hooke/history`: Hookean normal force with velocity damping; tangential spring on the
/// accumulated shear displacement plus damping, Coulomb-limited.
#[inline(always)]
pub fn hooke_history(
    p: &GranParams,
    c: &Bodies,
    radsum: f64,
    shear: &mut [f64; 3],
    update: bool,
    dt: f64,
) -> Effect {
    let r = c.rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / c.rsq;
    let (vnnr, vtr) = contact_kinematics(c, rinv, rsqinv);
    let damp = c.meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let fs = tangential_history(p, c, vtr, ccel, r, rsqinv, 1.0, shear, update, dt);
    Effect {
        f: [
            c.del[0] * ccel + fs[0],
            c.del[1] * ccel + fs[1],
            c.del[2] * ccel + fs[2],
        ],
        tor: torque_of(c.del, rinv, fs),
    }
}

/// `gran/hertz/history`: as hooke/history with normal and tangential forces scaled by
/// `sqrt(overlap * reff)`, `reff = radi*radj/radsum` for a pair, `radi` for a flat wall (`wall`),
/// evaluated in LAMMPS's order: `sqrt((radsum-r)*radi*radj/radsum)`, `sqrt((radius-r)*radius)`.
#[inline(always)]
pub fn hertz_history(
    p: &GranParams,
    c: &Bodies,
    radsum: f64,
    rwall: Option<f64>,
    shear: &mut [f64; 3],
    update: bool,
    dt: f64,
) -> Effect {
    let r = c.rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / c.rsq;
    let (vnnr, vtr) = contact_kinematics(c, rinv, rsqinv);
    let damp = c.meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    let polyhertz = if let Some(rwall) = rwall {
        // a wall: flat (rwall = 0) or curved, as the 2013 FixWallGran::hertz_history
        if rwall == 0.0 {
            ((radsum - r) * c.radi).sqrt()
        } else {
            ((radsum - r) * c.radi * rwall / (rwall + c.radi)).sqrt()
        }
    } else {
        ((radsum - r) * c.radi * c.radj / radsum).sqrt()
    };
    ccel *= polyhertz;
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let fs = tangential_history(p, c, vtr, ccel, r, rsqinv, polyhertz, shear, update, dt);
    Effect {
        f: [
            c.del[0] * ccel + fs[0],
            c.del[1] * ccel + fs[1],
            c.del[2] * ccel + fs[2],
        ],
        tor: torque_of(c.del, rinv, fs),
    }
}

/// LAMMPS's `single()` of the granular pair styles (`PairGranHookeHistory::single`,
/// `PairGranHooke::single`, `PairGranHertzHistory::single`), which `compute pair/local` reads:
/// `fforce` (the normal force over r, `ccel`) and the 10 extra values `fs1 fs2 fs3 |fs| vn1 vn2
/// vn3 vt1 vt2 vt3` (tangential force, normal and tangential relative velocities without the
/// rotation term). The stored shear is read as it is, neither rotated nor updated. A pair not in
/// contact gives zeros.
pub fn single(law: GranLaw, p: &GranParams, c: &Bodies, shear: [f64; 3]) -> (f64, [f64; 10]) {
    let radsum = c.radi + c.radj;
    if c.rsq >= radsum * radsum {
        return (0.0, [0.0; 10]);
    }
    let [delx, dely, delz] = c.del;
    let r = c.rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / c.rsq;
    let vr = [c.vi[0] - c.vj[0], c.vi[1] - c.vj[1], c.vi[2] - c.vj[2]];
    let vnnr = vr[0] * delx + vr[1] * dely + vr[2] * delz;
    let vn = [
        delx * vnnr * rsqinv,
        dely * vnnr * rsqinv,
        delz * vnnr * rsqinv,
    ];
    let vt = [vr[0] - vn[0], vr[1] - vn[1], vr[2] - vn[2]];
    let (_, vtr) = contact_kinematics(c, rinv, rsqinv);
    let damp = c.meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    let polyhertz = if law == GranLaw::HertzHistory {
        let h = ((radsum - r) * c.radi * c.radj / radsum).sqrt();
        ccel *= h;
        h
    } else {
        1.0
    };
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let fnorm = p.xmu * (ccel * r).abs();
    let (fs1, fs2, fs3, fs) = match law {
        GranLaw::Hooke => {
            let vrel = (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]).sqrt();
            let fsd = c.meff * p.gammat * vrel;
            let ft = if vrel != 0.0 {
                fnorm.min(fsd) / vrel
            } else {
                0.0
            };
            let f = [-ft * vtr[0], -ft * vtr[1], -ft * vtr[2]];
            (
                f[0],
                f[1],
                f[2],
                (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt(),
            )
        }
        _ => {
            let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
            let mut f1 = -polyhertz * (p.kt * shear[0] + c.meff * p.gammat * vtr[0]);
            let mut f2 = -polyhertz * (p.kt * shear[1] + c.meff * p.gammat * vtr[1]);
            let mut f3 = -polyhertz * (p.kt * shear[2] + c.meff * p.gammat * vtr[2]);
            let mut fs = (f1 * f1 + f2 * f2 + f3 * f3).sqrt();
            if fs > fnorm {
                if shrmag != 0.0 {
                    f1 *= fnorm / fs;
                    f2 *= fnorm / fs;
                    f3 *= fnorm / fs;
                    fs *= fnorm / fs;
                } else {
                    (f1, f2, f3, fs) = (0.0, 0.0, 0.0, 0.0);
                }
            }
            (f1, f2, f3, fs)
        }
    };
    (
        ccel,
        [fs1, fs2, fs3, fs, vn[0], vn[1], vn[2], vt[0], vt[1], vt[2]],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> GranParams {
        GranParams {
            kn: 5200.0,
            kt: 5200.0 * 2.0 / 7.0,
            gamman: 5.2,
            gammat: 2.6,
            xmu: 0.5,
            dampflag: 1,
            limit_damping: false,
        }
    }

    fn head_on(vn: f64) -> Bodies {
        Bodies {
            del: [0.0, 0.0, 0.99],
            rsq: 0.99 * 0.99,
            radi: 0.5,
            radj: 0.5,
            vi: [0.0, 0.0, vn],
            vj: [0.0; 3],
            omegai: [0.0; 3],
            omegaj: [0.0; 3],
            meff: 0.25,
        }
    }

    #[test]
    fn normal_force_is_spring_plus_damping() {
        let p = params();
        let e = hooke(&p, &head_on(-1.0), 1.0);
        // kn*overlap + meff*gamman*(approach speed)
        let expect = 5200.0 * 0.01 + 0.25 * 5.2 * 1.0;
        assert!((e.f[2] - expect).abs() < 1e-12 * expect);
        assert_eq!(e.f[0], 0.0);
    }

    #[test]
    fn limit_damping_never_attracts() {
        let mut p = params();
        p.limit_damping = true;
        // separating fast: the damping exceeds the spring
        let e = hooke(&p, &head_on(100.0), 1.0);
        assert_eq!(e.f[2], 0.0);
        p.limit_damping = false;
        assert!(hooke(&p, &head_on(100.0), 1.0).f[2] < 0.0);
    }

    #[test]
    fn sliding_is_capped_at_coulomb_and_history_rescaled() {
        let p = params();
        let mut c = head_on(0.0);
        c.vi = [100.0, 0.0, 0.0];
        let mut shear = [0.0; 3];
        let e = hooke_history(&p, &c, 1.0, &mut shear, true, 1e-3);
        let fnorm = 5200.0 * 0.01;
        let ft = (e.f[0] * e.f[0] + e.f[1] * e.f[1]).sqrt();
        assert!((ft - 0.5 * fnorm).abs() < 1e-9, "{ft}");
        // the stored spring reproduces the capped force: kt*s + meff*gt*v = |F|
        let spring = -(p.kt * shear[0] + 0.25 * p.gammat * 100.0);
        assert!((spring - e.f[0]).abs() < 1e-9);
        // torque on i opposes the slip: tor = n x F_t, n = +z, F_t = -x  => tor_y < 0
        assert!(e.tor[1] < 0.0);
    }

    #[test]
    fn hertz_scales_by_sqrt_overlap_reff() {
        let p = params();
        let mut s1 = [0.0; 3];
        let mut s2 = [0.0; 3];
        let c = head_on(0.0);
        let h = hooke_history(&p, &c, 1.0, &mut s1, true, 1e-3);
        let z = hertz_history(&p, &c, 1.0, None, &mut s2, true, 1e-3);
        let factor = (0.01f64 * 0.25).sqrt();
        assert!((z.f[2] - h.f[2] * factor).abs() < 1e-12);
    }

    #[test]
    fn hertz_wall_takes_the_curvature_of_a_curved_wall() {
        // a bead of radius 0.5 pressed 0.01 into a wall: flat, inside a cylinder of radius 3
        // (rwall = -6: concave, a larger contact), outside it (rwall = +6: convex, smaller)
        let p = params();
        let c = Bodies {
            del: [0.0, 0.0, 0.49],
            rsq: 0.49 * 0.49,
            radj: 0.0,
            meff: 0.5,
            ..head_on(0.0)
        };
        let fz =
            |rwall: f64| hertz_history(&p, &c, 0.5, Some(rwall), &mut [0.0; 3], true, 1e-3).f[2];
        let flat = fz(0.0);
        let hertz = 5200.0 * 0.01 * (0.01f64 * 0.5).sqrt();
        assert!((flat - hertz).abs() < 1e-14 * hertz, "{flat} {hertz}");
        // sqrt(overlap R rwall / (rwall + R)) in place of sqrt(overlap R)
        for rwall in [-6.0, 6.0] {
            let expect = flat * (rwall / (rwall + 0.5f64)).sqrt();
            assert!((fz(rwall) - expect).abs() < 1e-14 * flat, "{rwall}");
        }
        assert!(fz(-6.0) > flat && fz(6.0) < flat);
    }
}
