//! Spatial sort of the atoms, as LAMMPS's `Atom::sort` (src/atom.cpp) with the bins of
//! `Atom::setup_sort_bins` and the settings of `atom_modify sort Nfreq binsize`.
//!
//! Atoms are reordered by bin of a regular grid over the box (on one process LAMMPS's sub-domain
//! is the box), bins in x-fastest order, atoms of one bin in their current order. Two reasons:
//! atoms close in space become close in memory (the neighbor gathers of the pair loop hit the
//! cache), and unsorted dumps list atoms in the order LAMMPS lists them, since LAMMPS sorts by
//! default every 1000 steps.
//!
//! Schedule (LAMMPS `Verlet::setup` and `Verlet::run`): every run sorts once at its setup, then
//! on the first reneighboring step at or after `next`; each sort sets
//! `next = (step / freq) * freq + freq`. Nothing of it goes into restart files: after
//! `read_restart` the setup sorts and computes `next` from the current step, as LAMMPS does.
//!
//! Moving atoms between rebuilds is safe: the neighbor list carries pair history by atom ids,
//! and every other per-atom array (wall contact history, `compute displace/atom` references) is
//! an [`crate::atoms::Atoms::extra`] column that [`crate::atoms::Atoms::permute`] moves along.

use crate::atoms::V3;
use crate::error::{Diag, Result};
use crate::system::System;

/// LAMMPS's default sort frequency (`Atom::Atom`: `sortfreq = 1000`).
pub const DEFAULT_FREQ: i64 = 1000;

/// `atom_modify sort` and the state of the schedule (LAMMPS `Atom::sortfreq`, `userbinsize`,
/// `nextsort`).
#[derive(Clone, Debug, PartialEq)]
pub struct AtomSort {
    /// steps between sorts; 0: no sorting
    pub freq: i64,
    /// the user's bin size; 0: half the neighbor cutoff
    pub binsize: f64,
    /// the first step at which a rebuild sorts again (LAMMPS `nextsort`)
    pub next: i64,
    /// `atom_modify first GROUP` with a group other than `all`: LAMMPS turns sorting off then,
    /// and refuses a later `atom_modify sort`
    pub first_group: bool,
    /// the bin size of the current run, fixed at its setup (LAMMPS computes it in
    /// `Atom::setup` from the neighbor cutoff of `Neighbor::init`, which holds for the run)
    pub run_binsize: f64,
}

impl Default for AtomSort {
    fn default() -> Self {
        AtomSort {
            freq: DEFAULT_FREQ,
            binsize: 0.0,
            next: 0,
            first_group: false,
            run_binsize: 0.0,
        }
    }
}

/// The sort grid (LAMMPS `bboxlo`, `nbinx/y/z`, `bininvx/y/z`).
#[derive(Clone, Debug, PartialEq)]
pub struct Bins {
    /// the grid's lower corner (LAMMPS `bboxlo`)
    pub lo: [f64; 3],
    /// bins per dimension (LAMMPS `nbinx nbiny nbinz`)
    pub n: [usize; 3],
    /// inverse bin lengths per dimension (LAMMPS `bininvx bininvy bininvz`)
    pub inv: [f64; 3],
}

impl Bins {
    /// The grid of `Atom::setup_sort_bins` for the box `lo..hi`: `n = (int)(length / binsize)`
    /// bins per dimension (at least 1, one along z in 2d), each of length `length / n`.
    pub fn new(lo: [f64; 3], hi: [f64; 3], binsize: f64, dimension: usize) -> Result<Bins> {
        let bininv = 1.0 / binsize;
        let mut n = [1usize; 3];
        let mut inv = [0.0; 3];
        for d in 0..3 {
            let len = hi[d] - lo[d];
            // C's truncating (int) cast, as LAMMPS's static_cast<int>
            let k = (len * bininv).trunc();
            if k.is_nan() || k >= i32::MAX as f64 {
                return Err(too_many_bins(binsize));
            }
            n[d] = (k as usize).max(1);
            if d == 2 && dimension == 2 {
                n[d] = 1;
            }
            inv[d] = n[d] as f64 / len;
        }
        if (n[0] as f64) * (n[1] as f64) * (n[2] as f64) > i32::MAX as f64 {
            return Err(too_many_bins(binsize));
        }
        Ok(Bins { lo, n, inv })
    }

    /// The number of bins (LAMMPS `nbins`).
    pub fn count(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// The bin of a position, LAMMPS's `iz*nbiny*nbinx + iy*nbinx + ix` with each index clamped
    /// to the grid (atoms may sit slightly outside the box).
    pub fn of(&self, x: &V3) -> usize {
        let mut c = [0usize; 3];
        for d in 0..3 {
            let t = (x[d] - self.lo[d]) * self.inv[d];
            // static_cast<int> on x86-64: truncation, and INT_MIN for values it cannot hold
            // (NaN included), which the clamp then sends to bin 0
            let k = if t > -2147483649.0 && t < 2147483648.0 {
                t as i64
            } else {
                i32::MIN as i64
            };
            c[d] = k.clamp(0, self.n[d] as i64 - 1) as usize;
        }
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }
}

fn too_many_bins(binsize: f64) -> Diag {
    Diag::new(format!(
        "too many atom sorting bins (bin size {binsize}; LAMMPS stops here too: 'Too many atom sorting bins')"
    ))
    .help("give a larger bin size with 'atom_modify sort 1000 SIZE', or turn sorting off with 'atom_modify sort 0 0'")
}

/// The sorted order: `perm[k]` is the current index of the atom that goes to place `k`. Atoms
/// go by increasing bin, and within a bin keep their current order (LAMMPS links each bin's
/// atoms in increasing index). None when the order does not change.
pub fn permutation(x: &[V3], bins: &Bins) -> Option<Vec<usize>> {
    let n = x.len();
    let nbins = bins.count();
    let bin: Vec<usize> = x.iter().map(|p| bins.of(p)).collect();
    if bin.windows(2).all(|w| w[0] <= w[1]) {
        return None;
    }
    let perm = if nbins <= 4 * n + 1024 {
        // counting sort, stable
        let mut start = vec![0usize; nbins + 1];
        for &b in &bin {
            start[b + 1] += 1;
        }
        for b in 0..nbins {
            start[b + 1] += start[b];
        }
        let mut perm = vec![0usize; n];
        for (i, &b) in bin.iter().enumerate() {
            perm[start[b]] = i;
            start[b] += 1;
        }
        perm
    } else {
        // far more bins than atoms: a stable sort by bin, the same order without the per-bin
        // array
        let mut perm: Vec<usize> = (0..n).collect();
        perm.sort_by_key(|&i| bin[i]);
        perm
    };
    Some(perm)
}

/// The step from which rebuilds sort again after a sort at `step` (LAMMPS `Atom::sort`).
pub fn next_step(step: i64, freq: i64) -> i64 {
    (step / freq) * freq + freq
}

/// LAMMPS `Atom::sort`: set the next step, then reorder the atoms by bin (of the bin size
/// the run's setup fixed, [`AtomSort::run_binsize`]). Returns the permutation applied (atom
/// `k` of the new order was atom `perm[k]`), for the caller's other per-atom data.
pub fn sort(sys: &mut System, dimension: usize) -> Result<Option<Vec<usize>>> {
    sys.sort.next = next_step(sys.step, sys.sort.freq);
    let Some(d) = sys.domain.as_ref() else {
        return Ok(None);
    };
    // the bins follow the box (LAMMPS re-does them at each sort when the box changes, else they
    // are those of the setup, over the same box)
    let bins = Bins::new(d.boxlo, d.boxhi, sys.sort.run_binsize, dimension)?;
    if bins.count() == 1 {
        return Ok(None);
    }
    let Some(perm) = permutation(&sys.atoms.x, &bins) else {
        return Ok(None);
    };
    sys.atoms.permute(&perm);
    Ok(Some(perm))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> V3 {
        V3::new(x, y, z)
    }

    #[test]
    fn bins_as_setup_sort_bins() {
        // 10 / 3 = 3.33 bins: 3, each 10/3 long; 2d: one bin along z
        let b = Bins::new([0.0, 0.0, -1.0], [10.0, 1.0, 1.0], 3.0, 3).unwrap();
        assert_eq!(b.n, [3, 1, 1]);
        assert_eq!(b.inv[0], 3.0 / 10.0);
        let b2 = Bins::new([0.0; 3], [10.0, 10.0, 10.0], 1.0, 2).unwrap();
        assert_eq!(b2.n, [10, 10, 1]);
        // outside the box: clamped to the edge bins
        assert_eq!(b.of(&v(-5.0, 0.0, 0.0)), 0);
        assert_eq!(b.of(&v(15.0, 0.0, 0.0)), 2);
        assert_eq!(b.of(&v(f64::NAN, 0.0, 0.0)), 0);
        assert!(Bins::new([0.0; 3], [1e6; 3], 1e-3, 3).is_err());
    }

    #[test]
    fn permutation_is_stable_by_bin_and_none_when_sorted() {
        // 4 x 2 x 1 bins of size 1 over [0,4) x [0,2) x [0,1)
        let b = Bins::new([0.0; 3], [4.0, 2.0, 1.0], 1.0, 3).unwrap();
        assert_eq!(b.n, [4, 2, 1]);
        let x = vec![
            v(3.5, 0.5, 0.5), // bin 3
            v(0.2, 1.5, 0.5), // bin 4
            v(0.9, 0.1, 0.5), // bin 0
            v(3.1, 0.9, 0.5), // bin 3
            v(0.1, 0.2, 0.5), // bin 0
            v(2.0, 1.0, 0.5), // bin 6
        ];
        let p = permutation(&x, &b).unwrap();
        // by bin, then the current order within a bin
        assert_eq!(p, [2, 4, 0, 3, 1, 5]);
        let sorted: Vec<V3> = p.iter().map(|&i| x[i]).collect();
        assert_eq!(permutation(&sorted, &b), None);
        // the sparse path gives the same order
        let fine = Bins::new([0.0; 3], [4.0, 2.0, 1.0], 1e-2, 3).unwrap();
        assert!(fine.count() > 4 * x.len() + 1024);
        let pf = permutation(&x, &fine).unwrap();
        let mut expect: Vec<usize> = (0..x.len()).collect();
        expect.sort_by_key(|&i| fine.of(&x[i]));
        assert_eq!(pf, expect);
    }

    #[test]
    fn schedule_as_lammps() {
        let s = AtomSort::default();
        assert_eq!((s.freq, s.binsize, s.next), (1000, 0.0, 0));
        for (step, next) in [(0, 1000), (999, 1000), (1000, 2000), (1537, 2000)] {
            assert_eq!(next_step(step, s.freq), next);
        }
        assert_eq!(next_step(1537, 7), 1540);
    }
}
