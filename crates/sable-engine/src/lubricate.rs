//! The lubrication kernel of `pair_style lubricate` (LAMMPS `PairLubricate::compute`, COLLOID
//! package): the isotropic FLD terms of every listed atom and the Ball-Melrose pair terms over
//! the style's neighbor list, from the plain values of a [`LubPlan`] and a [`LubStep`]. The
//! style (its settings, coefficients and the plan it makes from the deck) is the root crate's
//! `pair::lubricate`.

use std::f64::consts::PI;

/// Everything the pair loop needs, fixed for a run (the volume fraction may change per step).
#[derive(Clone, Debug, PartialEq)]
pub struct LubPlan {
    /// the fluid's dynamic viscosity (LAMMPS `PairLubricate::mu`)
    pub mu: f64,
    /// the log terms of the resistances (shear, pump, and squeeze's log part) and their torques
    /// (LAMMPS `flaglog`); without them only the 1/h squeeze term
    pub flaglog: bool,
    /// the isotropic FLD terms -R0 (v - u) and -RT0 w on the atoms of the style's list (LAMMPS
    /// `flagfld`)
    pub flagfld: bool,
    /// the pair terms over the style's list (LAMMPS `flagHI`); without them only the isotropic
    /// ones
    pub flag_hi: bool,
    /// the beads' radius (monodisperse)
    pub rad: f64,
    /// the number of atom types: the per-type-pair tables below are ntypes x ntypes, 0-based,
    /// row-major ([`LubPlan::pair_index`])
    pub ntypes: usize,
    /// per type pair: the cutoff squared (LAMMPS `PairLubricate::cutsq`)
    pub cutsq: Vec<f64>,
    /// per type pair: the inner cutoff, below which r counts as it (LAMMPS `cut_inner`)
    pub cut_inner: Vec<f64>,
    /// per type pair: lubricate acts on the pair (alone: every pair; under `pair_style hybrid`:
    /// the pairs `pair_coeff` assigned to it)
    pub on: Vec<bool>,
    /// per type (0-based): the type has a lubricated pair, so its atoms are in the style's list
    /// and get the isotropic terms (LAMMPS hybrid skip lists: `iskip`)
    pub in_list: Vec<bool>,
    /// the list cutoff (largest cutoff of an active pair)
    pub cutmax: f64,
}

/// Per-step inputs of the lubricate loop.
pub struct LubStep {
    /// LAMMPS `R0`, the isotropic translational resistance 6 pi mu a c_F(phi), at this step's
    /// volume fraction
    pub r0: f64,
    /// LAMMPS `RT0`, the isotropic rotational resistance 8 pi mu a^3 c_T(phi), at this step's
    /// volume fraction
    pub rt0: f64,
    /// the fluid's velocity
    pub u: [f64; 3],
}

impl LubPlan {
    /// cutoff^2 when every lubricated type pair has the same one
    pub fn uniform_cutsq(&self) -> Option<f64> {
        self.uniform(&self.cutsq)
    }

    /// cutinner when every lubricated type pair has the same one
    pub fn uniform_cut_inner(&self) -> Option<f64> {
        self.uniform(&self.cut_inner)
    }

    /// The value of a per-type-pair table over the lubricated pairs, when it is one value.
    fn uniform(&self, table: &[f64]) -> Option<f64> {
        let mut it = self
            .on
            .iter()
            .zip(table)
            .filter(|(o, _)| **o)
            .map(|(_, c)| *c);
        let first = it.next()?;
        it.all(|c| c == first).then_some(first)
    }

    /// The index of the type pair (`ti`, `tj`), types 1-based, in the per-type-pair tables:
    /// `(ti - 1) ntypes + tj - 1`.
    #[inline]
    pub fn pair_index(&self, ti: i32, tj: i32) -> usize {
        (ti as usize - 1) * self.ntypes + tj as usize - 1
    }
}

/// The volume fraction of `n` beads of radius `rad` in the fluid volume `vol` (LAMMPS:
/// natoms (4/3) pi a^3 / vol_T), 0 without a volume.
pub fn volume_fraction(n: f64, rad: f64, vol: f64) -> f64 {
    if vol > 0.0 {
        n * (4.0 / 3.0) * PI * rad.powi(3) / vol
    } else {
        0.0
    }
}

/// The lubrication forces and torques, added to `atoms.f` and `atoms.torque` (LAMMPS
/// `PairLubricate::compute`): the isotropic terms of every atom of the style's list, then the
/// pairs of the list eight at a time ([`crate::physics::lubricate_lanes`]), added in list order;
/// on several threads through per-pair slots (`pairs_parallel`), with the same bits.
/// `torques`: the run integrates rotation. `virial`: xx yy zz xy xz yz, global and per atom.
pub fn compute(
    lp: &LubPlan,
    st: &LubStep,
    nl: &crate::neighbor::NeighList,
    atoms: &mut crate::atoms::Atoms,
    torques: bool,
    mut virial: Option<&mut [f64; 6]>,
    mut vatom: Option<&mut [[f64; 6]]>,
) {
    use crate::physics::lubricate_lanes::{kernel, Consts, Group, Out, LANES};
    let n = atoms.len();
    let crate::atoms::Atoms {
        x,
        v,
        omega,
        type_,
        f,
        torque,
        ..
    } = atoms;
    if lp.flagfld {
        for i in 0..n {
            if !lp.in_list[type_[i] as usize - 1] {
                continue;
            }
            let (vi, wi) = (v[i], omega[i]);
            f[i].x -= st.r0 * (vi.x - st.u[0]);
            f[i].y -= st.r0 * (vi.y - st.u[1]);
            f[i].z -= st.r0 * (vi.z - st.u[2]);
            if torques {
                torque[i].x -= st.rt0 * wi.x;
                torque[i].y -= st.rt0 * wi.y;
                torque[i].z -= st.rt0 * wi.z;
            }
        }
    }
    if !lp.flag_hi || nl.offsets.len() != n + 1 {
        return;
    }
    let (mu, flaglog) = (lp.mu, lp.flaglog);
    let with_torque = flaglog && torques;
    // pass 1: the listed pairs inside their cutoff, found without a branch (about 60 % of the
    // list is inside, in no predictable order); the list holds only lubricated type pairs
    // (plan.lub_exclude)
    let np = nl.npairs();
    // (the buffer of the pairs found is kept between steps)
    let mut ks = KS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    ks.clear();
    ks.resize(np, 0);
    let mut m = 0;
    if let Some(cutsq) = lp.uniform_cutsq() {
        for k in 0..np {
            let (_, _, [d0, d1, d2]) = nl.del(k, x);
            let rsq = d0 * d0 + d1 * d1 + d2 * d2;
            ks[m] = k as u32;
            m += (rsq < cutsq) as usize;
        }
    } else {
        for k in 0..np {
            let (i, j, [d0, d1, d2]) = nl.del(k, x);
            let p = lp.pair_index(type_[i], type_[j]);
            let rsq = d0 * d0 + d1 * d1 + d2 * d2;
            ks[m] = k as u32;
            m += (lp.on[p] && rsq < lp.cutsq[p]) as usize;
        }
    }
    ks.truncate(m);
    // pad to whole groups with the last pair (the kernel computes the padding lanes, the
    // sums below skip them)
    if m > 0 {
        let last = ks[m - 1];
        ks.resize(m.next_multiple_of(LANES), last);
    }
    // every index in the list is below n (the list was built for these atoms: offsets.len()
    // is n + 1, checked above); the loops below index without bounds checks on that ground
    debug_assert!(nl.j.iter().all(|&j| (j as usize) < n));
    debug_assert!(nl.pi.iter().all(|&i| (i as usize) < n));
    debug_assert!(nl.shift.iter().all(|&s| (s as usize) < 27));
    // the resistances' prefactors (LAMMPS: 6 pi mu a, 8 pi mu a^3 3/160)
    let radi = lp.rad;
    let consts = Consts {
        radi,
        inv_radi: 1.0 / radi,
        c_sq: 6.0 * PI * mu * radi,
        c_pu: 8.0 * PI * mu * radi * radi * radi * (3.0 / 160.0),
    };
    let cut_inner_all = lp.uniform_cut_inner();
    // the running sums of the current row's atom i
    let mut cur_i = usize::MAX;
    let mut acc = [0.0f64; 6];
    let flush =
        |i: usize, acc: &[f64; 6], f: &mut [crate::atoms::V3], torque: &mut [crate::atoms::V3]| {
            if i != usize::MAX {
                f[i].x += acc[0];
                f[i].y += acc[1];
                f[i].z += acc[2];
                if with_torque {
                    torque[i].x += acc[3];
                    torque[i].y += acc[4];
                    torque[i].z += acc[5];
                }
            }
        };
    let src = Source {
        nl,
        x,
        v,
        omega,
        type_,
        lp,
        cut_inner_all,
    };
    if crate::threads::split(m, PAR_PAIRS) {
        pairs_parallel(&src, &ks, m, &consts, flaglog, with_torque, f, torque);
        if virial.is_some() || vatom.is_some() {
            tally_parallel(&src, &ks[..m], virial, vatom);
        }
        KS.with(|c| *c.borrow_mut() = ks);
        return;
    }
    // pass 2: groups of LANES pairs, in batches, then their sums in list order
    const BATCH: usize = 32;
    let mut groups = [Group::default(); BATCH];
    let mut outs = [Out::default(); BATCH];
    let mut ij = [(0u32, 0u32); BATCH * LANES];
    for (bi, batch) in ks.chunks(BATCH * LANES).enumerate() {
        let ng = batch.len() / LANES;
        for (gi, lanes) in batch.chunks_exact(LANES).enumerate() {
            let (i, j) = fill(&mut groups[gi], lanes, &src);
            ij[gi * LANES..(gi + 1) * LANES]
                .copy_from_slice(&std::array::from_fn::<_, LANES, _>(|l| (i[l], j[l])));
        }
        kernel(&groups[..ng], &consts, flaglog, &mut outs[..ng]);
        // the real pairs of this batch (not the padding)
        let nreal = (m - bi * BATCH * LANES).min(BATCH * LANES);
        for (q, &(i, j)) in ij[..nreal].iter().enumerate() {
            let (gi, l) = (q / LANES, q % LANES);
            let (i, j) = (i as usize, j as usize);
            let out = &outs[gi];
            let fp = [out.f[0][l], out.f[1][l], out.f[2][l]];
            // i's sums stay in registers along its row (LAMMPS's fxtmp): adding to f[i] in
            // memory pair after pair waits on the previous store each time
            if i != cur_i {
                flush(cur_i, &acc, f, torque);
                cur_i = i;
                acc = [0.0; 6];
            }
            acc[0] -= fp[0];
            acc[1] -= fp[1];
            acc[2] -= fp[2];
            // SAFETY: j < n (above)
            let fj = unsafe { f.get_unchecked_mut(j) };
            fj.x += fp[0];
            fj.y += fp[1];
            fj.z += fp[2];
            if with_torque {
                acc[3] += out.ti[0][l];
                acc[4] += out.ti[1][l];
                acc[5] += out.ti[2][l];
                // SAFETY: j < n (above)
                let tj = unsafe { torque.get_unchecked_mut(j) };
                tj.x += out.tj[0][l];
                tj.y += out.tj[1][l];
                tj.z += out.tj[2][l];
            }
            if virial.is_some() || vatom.is_some() {
                // LAMMPS ev_tally_xyz with the force on i, -F
                let g = &groups[gi];
                let del = [g.del[0][l], g.del[1][l], g.del[2][l]];
                tally(del, fp, i, j, virial.as_deref_mut(), vatom.as_deref_mut());
            }
        }
    }
    flush(cur_i, &acc, f, torque);
    KS.with(|c| *c.borrow_mut() = ks);
}

/// Where [`fill`] reads a pair's data.
struct Source<'a> {
    nl: &'a crate::neighbor::NeighList,
    x: &'a [crate::atoms::V3],
    v: &'a [crate::atoms::V3],
    omega: &'a [crate::atoms::V3],
    type_: &'a [i32],
    lp: &'a LubPlan,
    cut_inner_all: Option<f64>,
}

/// Gathers the pairs `lanes` (list indices) into `g`; returns their i and j.
#[inline(always)]
fn fill(
    g: &mut crate::physics::lubricate_lanes::Group,
    lanes: &[u32],
    src: &Source<'_>,
) -> (
    [u32; crate::physics::lubricate_lanes::LANES],
    [u32; crate::physics::lubricate_lanes::LANES],
) {
    use crate::physics::lubricate_lanes::LANES;
    let Source {
        nl, x, v, omega, ..
    } = *src;
    let mut is = [0u32; LANES];
    let mut js = [0u32; LANES];
    for (l, &k) in lanes.iter().enumerate().take(LANES) {
        let k = k as usize;
        // SAFETY: k < npairs (the lanes hold list indices), i, j < n and shift < 27 (the
        // list was built for these atoms: checked by compute)
        let (i, j, s, xi, xj, vi, vj, wi, wj) = unsafe {
            let i = *nl.pi.get_unchecked(k) as usize;
            let j = *nl.j.get_unchecked(k) as usize;
            let s = *nl
                .shift_vec
                .get_unchecked(*nl.shift.get_unchecked(k) as usize);
            (
                i,
                j,
                s,
                x.get_unchecked(i),
                x.get_unchecked(j),
                v.get_unchecked(i),
                v.get_unchecked(j),
                omega.get_unchecked(i),
                omega.get_unchecked(j),
            )
        };
        is[l] = i as u32;
        js[l] = j as u32;
        g.del[0][l] = xi.x - (xj.x + s[0]);
        g.del[1][l] = xi.y - (xj.y + s[1]);
        g.del[2][l] = xi.z - (xj.z + s[2]);
        g.dv[0][l] = vi.x - vj.x;
        g.dv[1][l] = vi.y - vj.y;
        g.dv[2][l] = vi.z - vj.z;
        g.ws[0][l] = wi.x + wj.x;
        g.ws[1][l] = wi.y + wj.y;
        g.ws[2][l] = wi.z + wj.z;
        g.dw[0][l] = wi.x - wj.x;
        g.dw[1][l] = wi.y - wj.y;
        g.dw[2][l] = wi.z - wj.z;
        g.cut_inner[l] = match src.cut_inner_all {
            Some(c) => c,
            None => src.lp.cut_inner[src.lp.pair_index(src.type_[i], src.type_[j])],
        };
    }
    (is, js)
}

/// Pairs found inside the cutoff per work item of the threaded path (and the least for
/// threads to be worth their start).
const PAR_PAIRS: usize = 1024;

/// The pair terms on several threads, with the same bits as the serial loop of [`compute`]:
/// the groups are evaluated in parallel chunks into one slot per pair, then each atom adds its
/// slots in the serial loop's order (as j, the rows before its own in list order, added to
/// f one by one; then its own row summed from zero and added once, LAMMPS's fxtmp), in
/// parallel chunks of atoms.
#[allow(clippy::too_many_arguments)]
fn pairs_parallel(
    src: &Source<'_>,
    ks: &[u32],
    m: usize,
    consts: &crate::physics::lubricate_lanes::Consts,
    flaglog: bool,
    with_torque: bool,
    f: &mut [crate::atoms::V3],
    torque: &mut [crate::atoms::V3],
) {
    use crate::physics::lubricate_lanes::{kernel, Group, Out, LANES};
    use rayon::prelude::*;
    let nl = src.nl;
    let mut sc = SLOTS.with(|c| std::mem::take(&mut *c.borrow_mut()));
    // pair q of the compacted list is lane q % LANES of outs[q / LANES]; slot[k] = q + 1 for a
    // list pair k inside the cutoff, 0 outside
    sc.outs.clear();
    sc.outs.resize(ks.len() / LANES, Out::default());
    sc.slot.clear();
    sc.slot.resize(nl.npairs(), 0);
    for (q, &k) in ks[..m].iter().enumerate() {
        sc.slot[k as usize] = q as u32 + 1;
    }
    let groups_per_item = crate::threads::chunk_len(ks.len() / LANES, PAR_PAIRS / LANES);
    sc.outs
        .par_chunks_mut(groups_per_item)
        .zip(ks.par_chunks(groups_per_item * LANES))
        .for_each(|(outs, ks)| {
            const BATCH: usize = 32;
            let mut groups = [Group::default(); BATCH];
            for (outs, ks) in outs.chunks_mut(BATCH).zip(ks.chunks(BATCH * LANES)) {
                for (g, lanes) in groups.iter_mut().zip(ks.chunks_exact(LANES)) {
                    fill(g, lanes, src);
                }
                kernel(&groups[..outs.len()], consts, flaglog, outs);
            }
        });
    let (outs, slot) = (&sc.outs, &sc.slot);
    let get = |s: u32, what: usize| {
        let q = s as usize - 1;
        let o = &outs[q / LANES];
        let l = q % LANES;
        let a = match what {
            0 => &o.f,
            1 => &o.ti,
            _ => &o.tj,
        };
        [a[0][l], a[1][l], a[2][l]]
    };
    let body = |a0: usize, f: &mut [crate::atoms::V3], t: &mut [crate::atoms::V3]| {
        for (da, fa) in f.iter_mut().enumerate() {
            let a = a0 + da;
            let js = &nl.jpairs[nl.jpairs_off[a] as usize..nl.jpairs_off[a + 1] as usize];
            let row = nl.offsets[a] as usize..nl.offsets[a + 1] as usize;
            // as j: f[j] += F, torque[j] += tj, pair by pair
            for &k in js {
                let s = slot[k as usize];
                if s != 0 {
                    let fp = get(s, 0);
                    fa.x += fp[0];
                    fa.y += fp[1];
                    fa.z += fp[2];
                    if with_torque {
                        let tj = get(s, 2);
                        t[da].x += tj[0];
                        t[da].y += tj[1];
                        t[da].z += tj[2];
                    }
                }
            }
            // as i: the row's sums from zero, added once
            let mut acc = [0.0f64; 6];
            let mut any = false;
            for k in row {
                let s = slot[k];
                if s != 0 {
                    any = true;
                    let fp = get(s, 0);
                    acc[0] -= fp[0];
                    acc[1] -= fp[1];
                    acc[2] -= fp[2];
                    if with_torque {
                        let ti = get(s, 1);
                        acc[3] += ti[0];
                        acc[4] += ti[1];
                        acc[5] += ti[2];
                    }
                }
            }
            if any {
                fa.x += acc[0];
                fa.y += acc[1];
                fa.z += acc[2];
                if with_torque {
                    t[da].x += acc[3];
                    t[da].y += acc[4];
                    t[da].z += acc[5];
                }
            }
        }
    };
    let n = f.len();
    let chunk = crate::threads::chunk_len(n, 256);
    if with_torque {
        f.par_chunks_mut(chunk)
            .zip(torque.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, (f, t))| body(c * chunk, f, t));
    } else {
        f.par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(c, f)| body(c * chunk, f, &mut []));
    }
    SLOTS.with(|c| *c.borrow_mut() = sc);
}

/// The virial of the threaded path, in list order, from the slots (LAMMPS ev_tally_xyz with
/// the force on i, -F), as the serial loop sums it.
fn tally_parallel(
    src: &Source<'_>,
    ks: &[u32],
    mut virial: Option<&mut [f64; 6]>,
    mut vatom: Option<&mut [[f64; 6]]>,
) {
    use crate::physics::lubricate_lanes::LANES;
    SLOTS.with(|c| {
        let sc = c.borrow();
        let nl = src.nl;
        for (q, &k) in ks.iter().enumerate() {
            let k = k as usize;
            let (i, j, del) = nl.del(k, src.x);
            let o = &sc.outs[q / LANES];
            let l = q % LANES;
            let fp = [o.f[0][l], o.f[1][l], o.f[2][l]];
            tally(del, fp, i, j, virial.as_deref_mut(), vatom.as_deref_mut());
        }
    });
}

/// One pair's virial (LAMMPS ev_tally_xyz with the force on i, -F): xx yy zz xy xz yz into the
/// global sum and half to each atom.
#[inline]
fn tally(
    del: [f64; 3],
    fp: [f64; 3],
    i: usize,
    j: usize,
    virial: Option<&mut [f64; 6]>,
    vatom: Option<&mut [[f64; 6]]>,
) {
    let w = [
        -del[0] * fp[0],
        -del[1] * fp[1],
        -del[2] * fp[2],
        -del[0] * fp[1],
        -del[0] * fp[2],
        -del[1] * fp[2],
    ];
    if let Some(gv) = virial {
        for q in 0..6 {
            gv[q] += w[q];
        }
    }
    if let Some(va) = vatom {
        for q in 0..6 {
            va[i][q] += 0.5 * w[q];
            va[j][q] += 0.5 * w[q];
        }
    }
}

/// The slots of [`pairs_parallel`], kept between steps.
#[derive(Default)]
struct Slots {
    outs: Vec<crate::physics::lubricate_lanes::Out>,
    slot: Vec<u32>,
}

thread_local! {
    static SLOTS: std::cell::RefCell<Slots> = std::cell::RefCell::new(Slots::default());
    /// [`compute`]'s list of the pairs inside their cutoff, reused from step to step
    static KS: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}
