//! Pair forces over the neighbor list (LAMMPS `PairGran*::compute`), in three passes that give
//! the same bits whatever the number of threads:
//!
//! 1. **contacts**, in parallel over fixed chunks of the list: which listed pairs touch
//!    (`rsq < radsum^2`; the shear history of the others is reset, as LAMMPS does), then the
//!    contact law on the touching ones only, four at a time in SIMD lanes where the law has a
//!    lane kernel ([`crate::physics::lanes`]). Each pair's force and torque go to its own slot.
//! 2. **gather**, in parallel over atoms: each atom sums the slots of its pairs in list order,
//!    which is the order in which the one-loop scatter `f[i] += F; f[j] -= F` over the half list
//!    adds them (the pairs where the atom is `j` come first: their `i` is smaller). So the
//!    result does not depend on how the work is split, and equals the serial loop to the bit.
//! 3. **virial**, serially and only on the steps whose output reads a pressure or a per-atom
//!    stress (LAMMPS `vflag`), in list order.
//!
//! Each listed pair is evaluated once; the force on `j` is minus the force on `i` (the result of
//! LAMMPS's `newton off` double evaluation of ghost pairs is the same up to round-off).

use crate::atoms::Atoms;
use crate::neighbor::NeighList;
use crate::physics::gran::{self, Bodies, GranLaw, GranParams};
use crate::physics::granular::PairModels;
use crate::physics::lanes::{self, Contacts, LaneLaw};
use rayon::prelude::*;

/// Pairs per work item of pass 1 and atoms per work item of pass 2: large enough that the
/// scheduling cost is small, small enough for two threads to balance.
const PAIR_CHUNK: usize = 2048;
const ATOM_CHUNK: usize = 1024;

/// What the run's plan decided for the pair loop (LAMMPS: the pair style's settings and the
/// `newton`/`rotation` flags its `compute` reads), as plain values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// the contact law and its coefficients, None without a granular pair style
    pub pair: Option<(GranLaw, GranParams)>,
    /// compute the tangential (friction) part of the contacts
    pub pair_tangential: bool,
    /// torques are computed and angular velocities integrated
    pub rotation: bool,
    /// angular velocity enters the contact velocity
    pub omega: bool,
    /// the group bit of `fix freeze` (0: none): contacts with its beads take the other bead's
    /// mass
    pub freeze_bit: u32,
}

/// What a reader needs that the force computation may otherwise leave out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// per-atom torques (`tqx tqy tqz`): every step of the run, as they are a step's sum
    pub torque: bool,
    /// the global pair virial (`press`, `compute pressure`) on the steps the reader reads
    pub virial: bool,
    /// the per-atom pair virial (`compute stress/atom`) on the steps the reader reads
    pub vatom: bool,
}

impl Needs {
    /// What either needs.
    pub fn or(&mut self, o: Needs) {
        self.torque |= o.torque;
        self.virial |= o.virial;
        self.vatom |= o.vatom;
    }
    /// Whether it needs anything.
    pub fn any(&self) -> bool {
        self.torque || self.virial || self.vatom
    }
    /// The quantities, by name, for the plan's notes.
    pub fn names(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if self.torque {
            v.push("torques");
        }
        if self.virial {
            v.push("the pair virial");
        }
        if self.vatom {
            v.push("the per-atom virial");
        }
        v
    }
}

/// What the plan may leave out, by the names `SABLE_PLAN` takes.
pub const ITEMS: &[&str] = &["tangential", "rotation", "stress", "wall", "lubricate"];

/// `SABLE_PLAN=all` in the environment: compute everything the plan would leave out; or a comma
/// list of [`ITEMS`] to compute (`SABLE_PLAN=stress`): pair tangential force and history,
/// torques, per-atom stress on every step, frictionless-wall history, lubrication at mu = 0.
/// For the benchmark of
/// what leaving each out saves (scripts/bench.sh, docs/performance.md); results are the same.
pub fn keep(item: &str) -> bool {
    static LIST: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    let list = LIST.get_or_init(|| match std::env::var("SABLE_PLAN") {
        Ok(v) if v == "all" => ITEMS.iter().map(|s| s.to_string()).collect(),
        Ok(v) => v.split(',').map(|s| s.trim().to_string()).collect(),
        Err(_) => Vec::new(),
    });
    list.iter().any(|s| s == item)
}

/// Which virials the pair loop sums on this step (LAMMPS `vflag_global`, `vflag_atom`): the
/// global one for a printed pressure, the per-atom one for a dumped `compute stress/atom`.
#[derive(Default)]
pub struct Virial<'a> {
    /// the global pair virial (LAMMPS `virial`), xx yy zz xy xz yz, added to
    pub global: Option<&'a mut [f64; 6]>,
    /// the per-atom pair virial (LAMMPS `vatom`), per atom xx yy zz xy xz yz, added to
    pub peratom: Option<&'a mut [[f64; 6]]>,
}

impl Virial<'_> {
    fn wanted(&self) -> bool {
        self.global.is_some() || self.peratom.is_some()
    }
}

/// Clear forces and torques (LAMMPS `Verlet::force_clear`), those the pair loop did not write.
pub fn clear(atoms: &mut Atoms, rotation: bool, written: Written) {
    if !written.force {
        atoms.f.fill(Default::default());
    }
    if rotation && !written.torque {
        atoms.torque.fill(Default::default());
    }
}

/// One work item of pass 1: the first pair index, and the chunk's slices of the slot indices,
/// forces, torques and shear history.
type Chunk<'a> = (
    usize,
    &'a mut [u32],
    &'a mut [[f64; 3]],
    &'a mut [[f64; 3]],
    Option<&'a mut [[f64; 3]]>,
);

/// What pass 1 evaluates for a touching pair.
#[derive(Clone, Copy)]
enum Kernel {
    /// a lane kernel (`pair::lanes`)
    Lanes(LaneLaw),
    /// `gran/hooke` with friction: the scalar kernel, contact by contact
    Hooke,
}

/// Pair forces into `atoms.f` and `atoms.torque`. Returns which of the two it wrote for every
/// atom (the gather assigns the sums, which equals adding them to cleared arrays: a sum that
/// starts at +0.0 is never -0.0); the caller clears the others (LAMMPS `force_clear`) and runs
/// the fixes' `post_force` after. `mass_rigid`: the masses of the atoms in contacts, their rigid
/// bodies' for the atoms in one ([`crate::system::System::mass_rigid`]; empty: `atoms.rmass`).
/// `update` is false on the setup force call: the shear history is then not incremented
/// (LAMMPS `shearupdate`). `virial` asks for the pair virial (global and/or per atom), only on
/// the steps whose output reads it.
pub fn pair_compute(
    plan: &Params,
    nl: &mut NeighList,
    atoms: &mut Atoms,
    mass_rigid: &[f64],
    dt: f64,
    update: bool,
    virial: Virial<'_>,
) -> Written {
    let Some((law, p)) = plan.pair else {
        return Written::default();
    };
    let rot = plan.omega;
    let kernel = if !plan.pair_tangential {
        Kernel::Lanes(LaneLaw::NormalOnly {
            hertz: law == GranLaw::HertzHistory,
        })
    } else {
        match law {
            GranLaw::Hooke => Kernel::Hooke,
            GranLaw::HookeHistory => Kernel::Lanes(LaneLaw::History { hertz: false }),
            GranLaw::HertzHistory => Kernel::Lanes(LaneLaw::History { hertz: true }),
        }
    };
    let torques = plan.rotation && plan.pair_tangential;
    let npairs = nl.npairs();
    if nl.offsets.len() < atoms.len() + 1 {
        return Written::default(); // no list yet (no atoms when it was built)
    }
    let slots = &mut nl.slots;
    // neighbor builds size the slots (PairSlots::all_live); should they not, every pair counts
    // as live and every slot is zero
    if slots.slot.len() != npairs || slots.f.len() != npairs + 1 || slots.tor.len() != npairs + 1 {
        slots.slot.resize(npairs, 1);
        for v in [&mut slots.f, &mut slots.tor] {
            v.clear();
            v.resize(npairs + 1, [0.0; 3]);
        }
    }

    // pass 1: contacts, chunk by chunk
    {
        let ctx = Contacts {
            x: &atoms.x,
            v: &atoms.v,
            omega: &atoms.omega,
            radius: &atoms.radius,
            rmass: contact_masses(&atoms.rmass, mass_rigid),
            pi: &nl.pi,
            j: &nl.j,
            shift: &nl.shift,
            shift_vec: &nl.shift_vec,
            rotation: rot,
            mask: &atoms.mask,
            freeze_bit: plan.freeze_bit,
        };
        let mut hist_rest: &mut [[f64; 3]] = match nl.history.as_mut() {
            Some(h) => h.as_mut_slice(),
            None => &mut [],
        };
        let has_hist = !hist_rest.is_empty();
        let pair_chunk = crate::threads::chunk_len(npairs, PAIR_CHUNK);
        let mut items = Vec::with_capacity(npairs.div_ceil(pair_chunk));
        let chunks = slots
            .slot
            .chunks_mut(pair_chunk)
            .zip(slots.f[1..].chunks_mut(pair_chunk))
            .zip(slots.tor[1..].chunks_mut(pair_chunk));
        for (c, ((touch, f), tor)) in chunks.enumerate() {
            let h = if has_hist {
                let (a, b) = std::mem::take(&mut hist_rest).split_at_mut(touch.len());
                hist_rest = b;
                Some(a)
            } else {
                None
            };
            items.push((c * pair_chunk, touch, f, tor, h));
        }
        let work = |(base, touch, f, tor, h): Chunk<'_>| {
            let mut h = h;
            let ks = lanes::classify(&ctx, base, touch, f, tor, h.as_deref_mut());
            match kernel {
                Kernel::Lanes(law) => {
                    lanes::evaluate(&ctx, law, &p, base, &ks, f, tor, h, update, dt)
                }
                Kernel::Hooke => hooke_scalar(&ctx, &p, base, &ks, f, tor),
            }
        };
        if crate::threads::split(npairs, PAIR_CHUNK) {
            items.into_par_iter().for_each(work);
        } else {
            items.into_iter().for_each(work);
        }
    }

    // pass 2: gather, atom by atom, in list order
    gather(nl, atoms, torques, plan.freeze_bit);

    // pass 3: virial, in list order
    if virial.wanted() {
        tally_virial(nl, atoms, virial);
    }
    Written {
        force: true,
        torque: torques,
    }
}

/// One work item of the `pair_style granular` pass: the first pair index, and the chunk's
/// slices of the slot indices, forces, torques on i and on j, and history blocks.
type ModelChunk<'a> = (
    usize,
    &'a mut [u32],
    &'a mut [[f64; 3]],
    &'a mut [[f64; 3]],
    &'a mut [[f64; 3]],
    &'a mut [[f64; 3]],
);

/// The force passes of `pair_style granular` (LAMMPS `PairGranular::compute`): as
/// [`pair_compute`], with the contact of each pair given by its types' model (LAMMPS
/// `GranularModel::check_contact` and `calculate_forces`), the history of `models.width`
/// values per pair in `models.blocks()` blocks, and torques on i and j of their own. A JKR
/// contact holds beyond touching while its touch flag (the history's last value) is set.
#[allow(clippy::too_many_arguments)]
pub fn granular_compute(
    models: &PairModels,
    plan: &Params,
    nl: &mut NeighList,
    atoms: &mut Atoms,
    mass_rigid: &[f64],
    dt: f64,
    update: bool,
    virial: Virial<'_>,
) -> Written {
    if nl.offsets.len() < atoms.len() + 1 {
        return Written::default();
    }
    let npairs = nl.npairs();
    let nb = models.blocks();
    let slots = &mut nl.slots;
    if slots.slot.len() != npairs || slots.f.len() != npairs + 1 || slots.tor.len() != npairs + 1 {
        slots.slot.resize(npairs, 1);
        for v in [&mut slots.f, &mut slots.tor] {
            v.clear();
            v.resize(npairs + 1, [0.0; 3]);
        }
    }
    if slots.tor_j.len() != npairs + 1 {
        slots.tor_j.clear();
        slots.tor_j.resize(npairs + 1, [0.0; 3]);
    }
    {
        let ctx = Contacts {
            x: &atoms.x,
            v: &atoms.v,
            omega: &atoms.omega,
            radius: &atoms.radius,
            rmass: contact_masses(&atoms.rmass, mass_rigid),
            pi: &nl.pi,
            j: &nl.j,
            shift: &nl.shift,
            shift_vec: &nl.shift_vec,
            rotation: plan.omega,
            mask: &atoms.mask,
            freeze_bit: plan.freeze_bit,
        };
        let types = &atoms.type_;
        let mut hist_rest: &mut [[f64; 3]] = match nl.history.as_mut() {
            Some(h) if nb > 0 && h.len() == npairs * nb => h.as_mut_slice(),
            _ => &mut [],
        };
        let has_hist = !hist_rest.is_empty();
        let pair_chunk = crate::threads::chunk_len(npairs, PAIR_CHUNK);
        let mut items: Vec<ModelChunk<'_>> = Vec::with_capacity(npairs.div_ceil(pair_chunk));
        let chunks = slots
            .slot
            .chunks_mut(pair_chunk)
            .zip(slots.f[1..].chunks_mut(pair_chunk))
            .zip(slots.tor[1..].chunks_mut(pair_chunk))
            .zip(slots.tor_j[1..].chunks_mut(pair_chunk));
        for (c, (((touch, f), ti), tj)) in chunks.enumerate() {
            let h = if has_hist {
                let (a, b) = std::mem::take(&mut hist_rest).split_at_mut(touch.len() * nb);
                hist_rest = b;
                a
            } else {
                &mut []
            };
            items.push((c * pair_chunk, touch, f, ti, tj, h));
        }
        let work = |(base, touch, f, ti, tj, h): ModelChunk<'_>| {
            let mut none: [f64; 0] = [];
            for (dk, t) in touch.iter_mut().enumerate() {
                let k = base + dk;
                let c = ctx.bodies(k);
                let m = models.model(
                    types[ctx.pi[k] as usize] as usize,
                    types[ctx.j[k] as usize] as usize,
                );
                let hk: &mut [f64] = if has_hist {
                    h[dk * nb..(dk + 1) * nb].as_flattened_mut()
                } else {
                    &mut none
                };
                let radsum = c.radi + c.radj;
                let reff = c.radi * c.radj / radsum;
                let was = *t != 0;
                let beyond = m.beyond_contact() && has_hist;
                let before = was && (!beyond || hk[m.hist.touch] != 0.0);
                if !m.touch(c.rsq, radsum, reff, before) {
                    *t = 0;
                    if was {
                        f[dk] = [0.0; 3];
                        ti[dk] = [0.0; 3];
                        tj[dk] = [0.0; 3];
                    }
                    continue;
                }
                if !was {
                    // a contact forming: its history starts at zero (LAMMPS zeroes the history
                    // of every open pair)
                    hk.fill(0.0);
                }
                *t = k as u32 + 1;
                if beyond {
                    hk[m.hist.touch] = 1.0;
                }
                let e = m.calculate(&c, c.rsq.sqrt(), radsum, reff, hk, update, dt);
                f[dk] = e.f;
                ti[dk] = e.ti;
                tj[dk] = e.tj;
            }
        };
        if crate::threads::split(npairs, PAIR_CHUNK) {
            items.into_par_iter().for_each(work);
        } else {
            items.into_iter().for_each(work);
        }
    }
    let torques = plan.rotation;
    gather_models(nl, atoms, torques, plan.freeze_bit);
    if virial.wanted() {
        tally_virial(nl, atoms, virial);
    }
    Written {
        force: true,
        torque: torques,
    }
}

/// Pass 2 of [`granular_compute`]: as [`gather`], with the torques on i and j as the pairs give
/// them (LAMMPS `torque[i] += torquesi`, `torque[j] += torquesj`).
fn gather_models(nl: &NeighList, atoms: &mut Atoms, torques: bool, freeze_bit: u32) {
    let slots = &nl.slots;
    let mask = &atoms.mask;
    let body = |a0: usize, f: &mut [crate::atoms::V3], t: &mut [crate::atoms::V3]| {
        for (da, fa) in f.iter_mut().enumerate() {
            let a = a0 + da;
            if mask[a] & freeze_bit != 0 {
                *fa = Default::default();
                if torques {
                    t[da] = Default::default();
                }
                continue;
            }
            let mut s = [0.0; 3];
            let mut q = [0.0; 3];
            let js = &nl.jpairs[nl.jpairs_off[a] as usize..nl.jpairs_off[a + 1] as usize];
            for &k in js {
                let k = k as usize + 1;
                let e = slots.f[k];
                for d in 0..3 {
                    s[d] -= e[d];
                }
                if torques {
                    let w = slots.tor_j[k];
                    for d in 0..3 {
                        q[d] += w[d];
                    }
                }
            }
            for k in nl.offsets[a] as usize + 1..nl.offsets[a + 1] as usize + 1 {
                let e = slots.f[k];
                for d in 0..3 {
                    s[d] += e[d];
                }
                if torques {
                    let w = slots.tor[k];
                    for d in 0..3 {
                        q[d] += w[d];
                    }
                }
            }
            *fa = crate::atoms::V3::new(s[0], s[1], s[2]);
            if torques {
                t[da] = crate::atoms::V3::new(q[0], q[1], q[2]);
            }
        }
    };
    per_atom_chunks(&mut atoms.f, &mut atoms.torque, torques, body);
}

/// Which per-atom arrays [`pair_compute`] wrote in full.
#[derive(Clone, Copy, Debug, Default)]
pub struct Written {
    /// `atoms.f` holds every atom's pair force (else the caller clears it)
    pub force: bool,
    /// `atoms.torque` holds every atom's pair torque (else the caller clears it)
    pub torque: bool,
}

/// `gran/hooke` (tangential damping without history) through the scalar kernel.
fn hooke_scalar(
    ctx: &Contacts<'_>,
    p: &GranParams,
    base: usize,
    ks: &[u32],
    f: &mut [[f64; 3]],
    tor: &mut [[f64; 3]],
) {
    for &k in ks {
        let k = k as usize;
        let c: Bodies = ctx.bodies(k);
        let radsum = c.radi + c.radj;
        let e = gran::hooke(p, &c, radsum);
        f[k - base] = e.f;
        tor[k - base] = e.tor;
    }
}

/// Pass 2: each atom adds the slots of its pairs in list order (`nl.jpairs` first: the pairs
/// where it is `j`, with smaller `k`; then its own range as `i`), from a zero start as the
/// serial loop after `force_clear`. The slots of open pairs are zero, and adding +0.0 to a sum
/// that starts at +0.0 changes no bit (the sum is never -0.0).
/// The atoms of `fix freeze` (`freeze_bit`) get zero without the sum: the fix sets their force
/// and torque to zero at its `post_force`, and nothing before it reads them (the other
/// `post_force` fixes and lubricate only add; sable does not provide the fix's vector of the
/// force before zeroing). On the frozen-bead deck of the fluid study half the atoms are walls.
fn gather(nl: &NeighList, atoms: &mut Atoms, torques: bool, freeze_bit: u32) {
    let slots = &nl.slots;
    let radius = &atoms.radius;
    let mask = &atoms.mask;
    let body = |a0: usize, f: &mut [crate::atoms::V3], t: &mut [crate::atoms::V3]| {
        for (da, fa) in f.iter_mut().enumerate() {
            let a = a0 + da;
            if mask[a] & freeze_bit != 0 {
                *fa = Default::default();
                if torques {
                    t[da] = Default::default();
                }
                continue;
            }
            let (mut sx, mut sy, mut sz) = (0.0, 0.0, 0.0);
            let (mut tx, mut ty, mut tz) = (0.0, 0.0, 0.0);
            let ra = radius[a];
            let js = &nl.jpairs[nl.jpairs_off[a] as usize..nl.jpairs_off[a + 1] as usize];
            // open pairs' slots are zero: no branch, no indirection
            for &k in js {
                let k = k as usize + 1;
                let e = slots.f[k];
                sx -= e[0];
                sy -= e[1];
                sz -= e[2];
                if torques {
                    let q = slots.tor[k];
                    tx -= ra * q[0];
                    ty -= ra * q[1];
                    tz -= ra * q[2];
                }
            }
            for k in nl.offsets[a] as usize + 1..nl.offsets[a + 1] as usize + 1 {
                let e = slots.f[k];
                sx += e[0];
                sy += e[1];
                sz += e[2];
                if torques {
                    let q = slots.tor[k];
                    tx -= ra * q[0];
                    ty -= ra * q[1];
                    tz -= ra * q[2];
                }
            }
            // (the arrays are not cleared first: see pair_compute)
            fa.x = sx;
            fa.y = sy;
            fa.z = sz;
            if torques {
                let ta = &mut t[da];
                ta.x = tx;
                ta.y = ty;
                ta.z = tz;
            }
        }
    };
    per_atom_chunks(&mut atoms.f, &mut atoms.torque, torques, body);
}

/// Pass 3: LAMMPS `ev_tally_xyz`: v = del (x) F for each touching pair, half to each atom.
fn tally_virial(nl: &NeighList, atoms: &Atoms, mut virial: Virial<'_>) {
    let slots = &nl.slots;
    for k in 0..nl.npairs() {
        if slots.slot[k] == 0 {
            continue;
        }
        let (i, j, del) = nl.del(k, &atoms.x);
        let e = slots.f[k + 1];
        let w = [
            del[0] * e[0],
            del[1] * e[1],
            del[2] * e[2],
            del[0] * e[1],
            del[0] * e[2],
            del[1] * e[2],
        ];
        if let Some(v) = virial.global.as_deref_mut() {
            for m in 0..6 {
                v[m] += w[m];
            }
        }
        if let Some(va) = virial.peratom.as_deref_mut() {
            for m in 0..6 {
                va[i][m] += 0.5 * w[m];
                va[j][m] += 0.5 * w[m];
            }
        }
    }
}

/// Runs `body(first atom, forces, torques)` over the atoms in chunks of [`ATOM_CHUNK`], in
/// parallel when the run has threads (each atom's sum is its own: the same bits either way);
/// `torques` false passes empty torque slices.
fn per_atom_chunks<F>(
    f: &mut [crate::atoms::V3],
    t: &mut [crate::atoms::V3],
    torques: bool,
    body: F,
) where
    F: Fn(usize, &mut [crate::atoms::V3], &mut [crate::atoms::V3]) + Sync,
{
    let n = f.len();
    if crate::threads::split(n, ATOM_CHUNK) {
        let chunk = crate::threads::chunk_len(n, ATOM_CHUNK);
        if torques {
            f.par_chunks_mut(chunk)
                .zip(t.par_chunks_mut(chunk))
                .enumerate()
                .for_each(|(c, (f, t))| body(c * chunk, f, t));
        } else {
            f.par_chunks_mut(chunk)
                .enumerate()
                .for_each(|(c, f)| body(c * chunk, f, &mut []));
        }
    } else if torques {
        body(0, f, t);
    } else {
        body(0, f, &mut []);
    }
}

/// The mass of each atom in its contacts: its rigid body's when it is in one (LAMMPS
/// `mass_rigid`, [`crate::system::System::mass_rigid`], empty without rigid bodies), else its own.
fn contact_masses<'a>(rmass: &'a [f64], mass_rigid: &'a [f64]) -> &'a [f64] {
    if mass_rigid.len() == rmass.len() {
        mass_rigid
    } else {
        rmass
    }
}
