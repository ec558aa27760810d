//! `replicate nx ny nz [bbox|bond/periodic]` (doc `replicate.rst`, LAMMPS `src/replicate.cpp`):
//! the system copied nx ny nz times into a box as many times larger.

use crate::atoms::{NewAtom, V3};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

/// LAMMPS's largest atom ID (`MAXTAGINT` of the default `smallbig` build the reference LAMMPS
/// is: 32-bit IDs), and the largest replication count (`MAXSMALLINT`).
const MAXTAGINT: i64 = i32::MAX as i64;

/// `replicate nx ny nz [bbox|bond/periodic]` as LAMMPS 22 Jul 2025 does it on one process
/// (`Replicate::command`, measured against it: tests/replicate.rs):
/// - the words: 3 or 4 of them ("Illegal replicate command" otherwise), integer factors each
///   above 0, their product at most 2^31 - 1, the fourth `bbox` or `bond/periodic`;
/// - refused in 2d with nz != 1, warned when a non-periodic dimension is replicated;
/// - refused when a fix or compute stores per-atom quantities (LAMMPS's `nextra_grow`: fix move,
///   ave/atom, wall/gran, wall/gran/region, compute msd and displace/atom, an atomfile variable,
///   the pair contact history once a run has set it up, per-atom fix data of a restart file
///   before the first run after it);
/// - the new box: `boxhi = boxlo + n L` in each dimension, then LAMMPS's `set_initial_box`
///   (the shrink-wrap margins from the new lengths, `s` faces moved out by them, `m` faces'
///   minima set to the new box);
/// - the atoms: images in the order ix, iy, iz (z innermost), the old atoms in their order in
///   each; image (ix, iy, iz) adds `(iz ny nx + iy nx + ix) maxtag` to the IDs and `ix Lx`,
///   `iy Ly`, `iz Lz` to the unwrapped positions (wrapped ones with image flags zeroed for
///   `bond/periodic`), then the position is wrapped into the new box with image flags from 0;
///   type, groups, velocity, spin, radius and mass are copied;
/// - `bbox` only changes how the work is split between processes: the same atoms, the same order.
pub fn replicate(sim: &mut Sim, a: &Args) -> Result<()> {
    if a.len() < 3 || a.len() > 4 {
        return Err(Diag::new(format!(
            "expected 3 replication factors and at most one keyword, got {} words (LAMMPS: \
             Illegal replicate command): usage: replicate nx ny nz [bbox|bond/periodic]",
            a.len()
        )));
    }
    let mut n = [0i64; 3];
    for (d, v) in n.iter_mut().enumerate() {
        *v = a.int(d, "a replication factor")?;
    }
    if n.iter().any(|&v| v <= 0) {
        let bad = (0..3).find(|&d| n[d] <= 0).unwrap();
        return Err(Diag::new(format!(
            "illegal replication grid {}x{}x{}: every factor must be > 0",
            n[0], n[1], n[2]
        ))
        .word(a.word(bad, "a replication factor")?));
    }
    let nrep = n[0] as i128 * n[1] as i128 * n[2] as i128;
    if nrep > i32::MAX as i128 {
        return Err(Diag::new(format!(
            "total number of replicas is too large: {}x{}x{} = {nrep}; replicate several times \
             instead",
            n[0], n[1], n[2]
        )));
    }
    let nrep = nrep as i64;
    sim.out.line(&format!(
        "Replication is creating a {}x{}x{} = {nrep} times larger system...",
        n[0], n[1], n[2]
    ));
    // bond/periodic: LAMMPS zeroes the image flags and replicates the wrapped positions (with
    // bbox, which it implies); bbox alone: the same atoms as without it
    let bond_periodic = match a.get(3) {
        None | Some("bbox") => false,
        Some("bond/periodic") => true,
        Some(_) => return Err(a.unknown_keyword(3, &["bbox", "bond/periodic"])),
    };
    if sim.dimension == 2 && n[2] != 1 {
        return Err(Diag::new("cannot replicate a 2d simulation in z").word(a.word(2, "nz")?));
    }
    let old = sim.sys.domain()?.clone();
    if (0..3).any(|d| n[d] > 1 && !old.periodic(d)) {
        sim.warn("Replicating in a non-periodic dimension");
    }
    if let Some(why) = peratom_storage(sim) {
        return Err(Diag::new(format!(
            "cannot replicate with fixes that store per-atom quantities ({why}; LAMMPS: Cannot \
             replicate with fixes that store per-atom quantities)"
        ))
        .help("unfix it (uncompute it) before replicate and define it again after"));
    }

    let natoms = sim.sys.natoms as i64;
    let maxtag = sim.sys.atoms.max_tag();
    // LAMMPS checks maxtag + (nrep - 1) natoms; the offsets are multiples of maxtag, so with
    // IDs that have gaps the largest new ID is nrep maxtag: both stay below LAMMPS's limit
    let largest =
        (maxtag as i128 + (nrep as i128 - 1) * natoms as i128).max(nrep as i128 * maxtag as i128);
    if largest >= MAXTAGINT as i128 {
        return Err(Diag::new(format!(
            "replicated system atom IDs are too big: up to {largest} (LAMMPS's IDs end at {MAXTAGINT})"
        ))
        .help("renumber the atoms (reset_atoms id) or replicate fewer times"));
    }

    // not in LAMMPS, which would start allocating: a system that cannot fit in the memory
    // there is is refused before any atom is made
    let need = expected_bytes(natoms, nrep);
    if let Some(avail) = available_memory().filter(|&m| need > m) {
        return Err(Diag::new(format!(
            "the replicated system of {} atoms needs about {:.1} GB, more than the {:.1} GB of \
             memory of this machine (sable's limit, so that it stops with this message rather \
             than being killed; LAMMPS has none)",
            natoms as i128 * nrep as i128,
            need as f64 / 1e9,
            avail as f64 / 1e9
        )));
    }

    // the new box (LAMMPS: boxhi = boxlo + n prd, print_box, then set_initial_box and
    // set_global_box)
    let old_prd = old.prd();
    let mut d = old.clone();
    for k in 0..3 {
        d.boxhi[k] = d.boxlo[k] + n[k] as f64 * old_prd[k];
    }
    let mut line = String::from("  orthogonal box = (");
    for (k, v) in d.boxlo.iter().chain(d.boxhi.iter()).enumerate() {
        if k == 3 {
            line.push_str(") to (");
        } else if k > 0 {
            line.push(' ');
        }
        crate::printf::push_g(&mut line, *v, 6);
    }
    line.push(')');
    sim.out.line(&line);
    d.set_initial_box();

    // the copies: images ix, iy, iz (z innermost), the old atoms in their order in each
    let at = std::mem::take(&mut sim.sys.atoms);
    let base: Vec<V3> = (0..at.len())
        .map(|i| {
            if bond_periodic {
                at.x[i]
            } else {
                old.unmap(&at.x[i], &at.image[i])
            }
        })
        .collect();
    let mut new = at.clone();
    new.retain(&vec![false; at.len()]);
    for ix in 0..n[0] {
        for iy in 0..n[1] {
            for iz in 0..n[2] {
                let offset = (iz * n[1] * n[0] + iy * n[0] + ix) * maxtag;
                let shift = [ix as f64, iy as f64, iz as f64];
                for (i, b) in base.iter().enumerate() {
                    let mut x = V3::new(
                        b.x + shift[0] * old_prd.x,
                        b.y + shift[1] * old_prd.y,
                        b.z + shift[2] * old_prd.z,
                    );
                    let mut image = [0i32; 3];
                    d.remap(&mut x, &mut image);
                    // the atom is kept if inside the new box (a periodic dimension always is,
                    // after the remap; LAMMPS widens the periodic sides by 1e-6 of the length;
                    // a NaN coordinate is outside, as LAMMPS's comparisons make it)
                    if (0..3).any(|k| !d.periodic(k) && !(d.boxlo[k]..d.boxhi[k]).contains(&x[k])) {
                        continue;
                    }
                    new.push(NewAtom {
                        tag: at.tag[i] + offset,
                        type_: at.type_[i],
                        x,
                        v: at.v[i],
                        omega: at.omega[i],
                        radius: at.radius[i],
                        rmass: at.rmass[i],
                        image,
                    });
                    *new.mask.last_mut().expect("just pushed") = at.mask[i];
                }
            }
        }
    }
    let total = new.len() as i64;
    let expected = natoms * nrep;
    sim.sys.atoms = new;
    if total != expected {
        // LAMMPS stops here too, with the new atoms in place
        sim.sys.natoms = total as u64;
        sim.sys.domain = Some(d);
        return Err(Diag::new(format!(
            "replicate did not assign all atoms correctly: {total} of {expected} are inside the \
             new box (atoms outside a non-periodic face of the old box?)"
        )));
    }
    sim.sys.domain = Some(d);
    sim.sys.natoms = total as u64;
    // new atoms, new indices: the neighbor lists are rebuilt at the next run (no contact
    // history can be lost: replicate refuses it above)
    sim.sys.neigh = Default::default();
    sim.sys.neigh_lub = Default::default();
    sim.out.line(&format!("  {total} atoms"));
    Ok(())
}

/// What stores per-atom quantities that replicate cannot copy, as LAMMPS's check of
/// `nextra_grow`, `nextra_restart` and `nextra_store` finds it, or None.
fn peratom_storage(sim: &Sim) -> Option<String> {
    if let Some(f) = sim.fixes.values().find(|f| f.state.stores_peratom()) {
        return Some(format!("fix {} {}", f.info.id, f.info.style));
    }
    if let Some(e) = sim.sys.atoms.extra.first() {
        return Some(e.owner.replacen(':', " ", 1));
    }
    // LAMMPS's pair gran/*/history creates its fix NEIGH_HISTORY at the first run's set-up
    if sim.sys.neigh.built && sim.sys.neigh.history.is_some() {
        return Some("the contact history of the pair style (LAMMPS's fix NEIGH_HISTORY)".into());
    }
    // a restart file's per-atom fix data, until the first run after it (LAMMPS frees it then)
    if sim.nruns == sim.pending.runs
        && (!sim.pending.fix_arrays.is_empty() || !sim.sys.neigh.restored.is_empty())
    {
        return Some("per-atom fix data from the restart file".into());
    }
    None
}

/// A generous estimate of the memory `n nrep` atoms take in a run: their columns (about 170
/// bytes) and the neighbor lists, contact history and scratch a run adds.
fn expected_bytes(natoms: i64, nrep: i64) -> u64 {
    (natoms.max(0) as u64)
        .saturating_mul(nrep.max(0) as u64)
        .saturating_mul(400)
}

/// `MemTotal` of /proc/meminfo in bytes, where there is one: the machine's memory, the same
/// whatever else runs (`MemAvailable` would make the same deck pass or fail by the moment).
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}
