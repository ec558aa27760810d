//! When the run sorts the atoms (LAMMPS `Atom::setup_sort_bins` and the schedule of
//! `Verlet::setup` and `Verlet::run`): the bin size from the neighbor cutoff of the run's pair
//! styles, fixed at its setup, and a sort on the first rebuild at or after the next sort step.
//! The sort itself is [`crate::engine::sort`].

use crate::error::Result;
use crate::pointers::Pointers;
use crate::sim::Sim;

/// LAMMPS's `neighbor->cutneighmax` for the granular pair styles (`Neighbor::init` over
/// `PairGranHookeHistory::init_one`): per type pair, the sum of the largest radii of the two
/// types, among the atoms at the start of the run and the beads the first `fix pour` will
/// insert, plus the skin; 0 without a pair style or without any radius.
pub fn cutneighmax(sim: &Sim) -> f64 {
    // pair lubricate: its largest cutoff (LAMMPS: the largest cutforce of all pair styles)
    let lub = crate::pair::lubricate::init_style::plan(sim)
        .ok()
        .flatten()
        .map_or(0.0, |p| p.cutmax + sim.skin());
    let granular = sim
        .pair
        .as_deref()
        .and_then(crate::pair::find::<crate::pair::granular::PairGranular>);
    if sim.gran().is_none() && granular.is_none() {
        return lub;
    }
    let rmax_atoms = sim.sys.atoms.radius.iter().copied().fold(0.0, f64::max);
    // `modify->find_fix_by_style("^pour")`: the first pour fix only
    let rmax_pour = crate::fix::first_insert_radius(sim).unwrap_or(0.0);
    let r = rmax_atoms.max(rmax_pour);
    // Pair::init keeps cutsq = cut*cut, Neighbor::init takes its square root
    // pair granular: the JKR pull-off distance on top (LAMMPS init_one), the largest of the
    // type pairs'
    let pulloff = granular
        .and_then(|g| g.table(sim.ntypes).ok())
        .map_or(0.0, |t| {
            t.models
                .iter()
                .map(|m| m.pulloff_distance(r, r))
                .fold(0.0, f64::max)
        });
    let cut = r + r + pulloff;
    let cutoff = (cut * cut).sqrt();
    if cutoff > 0.0 {
        (cutoff + sim.skin()).max(lub)
    } else {
        lub
    }
}

/// Called at every neighbor-list rebuild, after the periodic wrap, the shrink-wrap and the
/// removal of lost atoms, before the list build (LAMMPS: between `comm->exchange()` and
/// `comm->borders()`). At the setup of a run (its first rebuild) it fixes the bin size and
/// sorts; later it sorts once the step has reached `next`.
pub(crate) fn at_rebuild(sim: &mut Sim) -> Result<()> {
    if sim.sys.sort.freq <= 0 {
        return Ok(());
    }
    if sim.sys.step == sim.run_first {
        // Atom::setup -> setup_sort_bins
        let b = if sim.sys.sort.binsize > 0.0 {
            sim.sys.sort.binsize
        } else {
            0.5 * cutneighmax(sim)
        };
        if b == 0.0 {
            // for good, as LAMMPS (its sortfreq becomes 0)
            sim.sys.sort.freq = 0;
            // (`sable check` pours no beads: with none, the cutoff of the run's is not known)
            if !(sim.check_mode && sim.sys.atoms.is_empty()) {
                sim.warn("No pairwise cutoff or binsize set. Atom sorting therefore disabled.");
            }
            return Ok(());
        }
        sim.sys.sort.run_binsize = b;
    } else if sim.sys.step < sim.sys.sort.next {
        return Ok(());
    }
    let dimension = sim.dimension;
    let Some(perm) = crate::engine::sort::sort(&mut sim.sys, dimension)? else {
        return Ok(());
    };
    // per-atom fix data from a restart file not yet claimed by its fix moves with the atoms too
    // (LAMMPS keeps it in atom->extra, which Atom::sort copies along)
    let n = perm.len();
    for (_, _, e) in &mut sim.pending.fix_arrays {
        let w = e.width;
        if e.data.len() == n * w {
            let old = std::mem::take(&mut e.data);
            e.data = perm
                .iter()
                .flat_map(|&i| old[i * w..(i + 1) * w].iter().copied())
                .collect();
        }
    }
    Ok(())
}
