//! Pairs of atoms closer than a cutoff, for the computes that count neighbours on output steps
//! (`contact/atom`, `coord/atom`). LAMMPS builds them an "occasional" neighbor list; sable
//! bins the atoms in cells at least `cutoff` wide and looks at the 27 cells around each atom,
//! so that they never depend on the state of the engine's own list (its skin, its last build).

use crate::atoms::V3;
use crate::domain::Domain;

/// Call `f(i, j, rsq)` once for every pair `i < j` (atom indices) whose minimum-image distance
/// squared is below `cutoff^2`. A periodic box shorter than two cutoffs would hold two images
/// of the same pair within the cutoff; this counts the nearest one (LAMMPS counts each image).
pub(crate) fn for_each_pair_within(
    dom: &Domain,
    x: &[V3],
    cutoff: f64,
    mut f: impl FnMut(usize, usize, f64),
) {
    let n = x.len();
    if n < 2 || cutoff.is_nan() || cutoff <= 0.0 {
        return;
    }
    let cutsq = cutoff * cutoff;
    // the cell grid spans the atoms (a shrink-wrapped or fixed face may have atoms just outside)
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in x {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let prd = dom.prd();
    let mut ncell = [1usize; 3];
    let mut size = [1.0f64; 3];
    for k in 0..3 {
        if dom.periodic(k) {
            lo[k] = dom.boxlo[k];
            hi[k] = dom.boxhi[k];
        }
        let len = (hi[k] - lo[k]).max(0.0);
        // at most about 2 cells per atom in each direction keeps memory linear in N
        let cap = (2.0 * (n as f64).cbrt()).ceil().max(1.0) as usize;
        let m = ((len / cutoff).floor() as usize).clamp(1, cap.max(1));
        ncell[k] = m;
        size[k] = if len > 0.0 { len / m as f64 } else { 1.0 };
    }
    let cell_of = |p: &V3| -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let t = ((p[k] - lo[k]) / size[k]).floor();
            let t = if t.is_finite() { t as i64 } else { 0 };
            c[k] = t.clamp(0, ncell[k] as i64 - 1) as usize;
        }
        c
    };
    let idx = |c: [usize; 3]| (c[2] * ncell[1] + c[1]) * ncell[0] + c[0];
    let total = ncell[0] * ncell[1] * ncell[2];
    // atoms sorted by cell (counting sort), in index order within a cell
    let mut start = vec![0usize; total + 1];
    let cells: Vec<usize> = x.iter().map(|p| idx(cell_of(p))).collect();
    for &c in &cells {
        start[c + 1] += 1;
    }
    for c in 0..total {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; n];
    for (i, &c) in cells.iter().enumerate() {
        order[fill[c]] = i;
        fill[c] += 1;
    }
    let mut around: Vec<usize> = Vec::with_capacity(27);
    for i in 0..n {
        let c = cell_of(&x[i]);
        around.clear();
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let mut nb = [0usize; 3];
                    let mut ok = true;
                    for (k, d) in [dx, dy, dz].into_iter().enumerate() {
                        let t = c[k] as i64 + d;
                        let m = ncell[k] as i64;
                        nb[k] = if (0..m).contains(&t) {
                            t as usize
                        } else if dom.periodic(k) {
                            t.rem_euclid(m) as usize
                        } else {
                            ok = false;
                            0
                        };
                    }
                    if ok {
                        around.push(idx(nb));
                    }
                }
            }
        }
        // a periodic direction with fewer than 3 cells reaches the same cell twice
        around.sort_unstable();
        around.dedup();
        for &cell in &around {
            for &j in &order[start[cell]..start[cell + 1]] {
                if j <= i {
                    continue;
                }
                let mut d = x[i] - x[j];
                for k in 0..3 {
                    if dom.periodic(k) && d[k].abs() > 0.5 * prd[k] {
                        d[k] -= prd[k] * (d[k] / prd[k]).round();
                    }
                }
                let rsq = d.norm_squared();
                if rsq < cutsq {
                    f(i, j, rsq);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Bound, Domain};

    // Against all pairs: random points in a box periodic in x and y, fixed in z.
    #[test]
    fn finds_the_pairs_that_all_pairs_find() {
        let (p, f) = (Bound::Periodic, Bound::Fixed);
        let b = [[p, p], [p, p], [f, f]];
        let dom = Domain::new([0.0; 3], [5.0, 4.0, 6.0], b);
        let mut r = crate::random::park::RanPark::new(12345).unwrap();
        let x: Vec<V3> = (0..400)
            .map(|_| V3::new(5.0 * r.uniform(), 4.0 * r.uniform(), 6.0 * r.uniform()))
            .collect();
        for cut in [0.3, 1.0, 1.7, 2.6] {
            let mut got = Vec::new();
            for_each_pair_within(&dom, &x, cut, |i, j, _| got.push((i, j)));
            got.sort_unstable();
            let mut want = Vec::new();
            for i in 0..x.len() {
                for j in i + 1..x.len() {
                    let mut d = x[i] - x[j];
                    dom.minimum_image(&mut d);
                    if d.norm_squared() < cut * cut {
                        want.push((i, j));
                    }
                }
            }
            assert_eq!(got, want, "cutoff {cut}");
        }
    }
}
