//! Neighbor list: binning over the occupied part of the box, a half list in CSR form, rebuilt by
//! the skin criterion, with per-pair contact history carried across rebuilds by atom ids
//! (LAMMPS `neighbor.cpp`, `npair_half_size_bin_newtoff.cpp`, `fix_neigh_history.cpp`).
//!
//! Periodic images are handled without ghost atoms: each listed pair stores which periodic image
//! of `j` is the near one (minimum image at build time). Atoms are wrapped into the box only at
//! rebuilds, as LAMMPS does, so between rebuilds the stored image stays valid.

use crate::atoms::{Atoms, V3};
use crate::domain::Domain;
use crate::error::{Diag, Result};
use rayon::prelude::*;
use std::collections::HashMap;

/// Atom ids to indices of the previous build: a table when ids are dense (the usual case), a
/// hash map otherwise.
enum TagIndex {
    Dense(Vec<u32>),
    Sparse(HashMap<i64, u32>),
}

impl TagIndex {
    fn new(tags: &[i64]) -> TagIndex {
        let max = tags.iter().copied().max().unwrap_or(0);
        let min = tags.iter().copied().min().unwrap_or(0);
        if min >= 0 && (max as usize) < 4 * tags.len() + 1024 {
            let mut t = vec![u32::MAX; max as usize + 1];
            for (i, &g) in tags.iter().enumerate() {
                t[g as usize] = i as u32;
            }
            TagIndex::Dense(t)
        } else {
            TagIndex::Sparse(
                tags.iter()
                    .enumerate()
                    .map(|(i, &g)| (g, i as u32))
                    .collect(),
            )
        }
    }
    fn get(&self, tag: i64) -> Option<usize> {
        match self {
            TagIndex::Dense(t) => t
                .get(usize::try_from(tag).ok()?)
                .filter(|&&i| i != u32::MAX)
                .map(|&i| i as usize),
            TagIndex::Sparse(m) => m.get(&tag).map(|&i| i as usize),
        }
    }
}

/// The list of the previous build, to carry shear history by atom ids.
struct OldList<'a> {
    offsets: &'a [u32],
    j: &'a [u32],
    h: &'a [[f64; 3]],
    index: TagIndex,
}

impl OldList<'_> {
    /// Pair (ti, tj) in the old list: its index, and whether it was listed as (tj, ti).
    fn find_at(&self, ti: i64, tj: i64) -> Option<(usize, bool)> {
        let (oi, oj) = (self.index.get(ti)?, self.index.get(tj)?);
        let row = |a: usize, b: usize| {
            (self.offsets[a] as usize..self.offsets[a + 1] as usize)
                .find(|&k| self.j[k] as usize == b)
        };
        if let Some(k) = row(oi, oj) {
            return Some((k, false));
        }
        row(oj, oi).map(|k| (k, true))
    }

    /// The shear of pair (ti, tj) in a list of one history block per pair, negated when it was
    /// listed as (tj, ti).
    #[cfg(test)]
    fn find(&self, ti: i64, tj: i64) -> Option<[f64; 3]> {
        self.find_at(ti, tj).map(|(k, flip)| {
            let s = self.h[k];
            if flip {
                [-s[0], -s[1], -s[2]]
            } else {
                s
            }
        })
    }
}

/// Copy the history `blocks` of an old pair into a new one, turned by `flip` (per value, the
/// factor when the pair's owner changed: LAMMPS's `transfer_history`; empty: all -1).
fn transfer(dst: &mut [[f64; 3]], src: &[[f64; 3]], flipped: bool, flip: &[f64]) {
    dst.copy_from_slice(src);
    if flipped {
        for (b, d) in dst.iter_mut().enumerate() {
            for (c, v) in d.iter_mut().enumerate() {
                *v *= flip.get(3 * b + c).copied().unwrap_or(-1.0);
            }
        }
    }
}

/// Multiply a pair's history values by `factors` (one per value; missing ones are 1).
fn turn(dst: &mut [[f64; 3]], factors: &[f64]) {
    for (b, d) in dst.iter_mut().enumerate() {
        for (c, v) in d.iter_mut().enumerate() {
            *v *= factors.get(3 * b + c).copied().unwrap_or(1.0);
        }
    }
}

/// The image index of no periodic shift ([`NeighList::shift`]).
const NO_SHIFT: u8 = 13;

/// Which atom of a pair LAMMPS's neighbor list makes the pair's `i` (its owner), for the history
/// values LAMMPS negates when a pair's owner changes and sable keeps as they are
/// ([`NeighList::hist_flip_owner`]: pair granular's rolling and twisting values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OwnerRule {
    /// `newton on` (LAMMPS `half/bin/newton`): the pair belongs to the atom from whose bin the
    /// other's (image's) bin is in the upper half stencil (further in z, else in y, else in x),
    /// within one bin the lower atom index, or for an image in the same bin the atom below it;
    /// `newton off` (`half/bin/newtoff`): the lower atom index, and a pair across a periodic
    /// face is kept by both atoms, each its own copy that never turns
    pub newton: bool,
    /// LAMMPS's neighbor bin size: half its largest neighbor cutoff (`NBinStandard::setup_bins`)
    pub binsize: f64,
}

/// `neighbor SKIN bin` and `neigh_modify delay/every/check/once`.
#[derive(Clone, Debug, PartialEq)]
pub struct NeighSettings {
    /// None: the default of the unit system (LAMMPS: 0.3 lj, 0.001 si), see the run's `choose_skin`
    pub skin: Option<f64>,
    /// no build until this many steps since the last one (LAMMPS `neighbor->delay`)
    pub delay: i64,
    /// a build considered only every this many steps (LAMMPS `neighbor->every`)
    pub every: i64,
    /// build only when an atom has moved more than half the skin since the last build (LAMMPS
    /// `neighbor->dist_check`)
    pub check: bool,
    /// build only at the setup of a run, never during it (LAMMPS `neighbor->build_once`)
    pub once: bool,
    /// `neigh_modify exclude`: pairs left out of the list
    pub exclude: Vec<Exclude>,
    /// `neighbor SKIN multi`: LAMMPS bins each collection of sizes apart; sable's size list
    /// (r_i + r_j + skin per pair) gives the same pairs, and `neigh_modify collection/*` is
    /// checked against it
    pub multi: bool,
}

/// One `neigh_modify exclude` rule (doc `neigh_modify.rst`): the pairs it matches are never
/// listed, so they never interact.
#[derive(Clone, Debug, PartialEq)]
pub enum Exclude {
    /// `exclude type M N`: an atom of type M with one of type N (either order)
    Type(i32, i32),
    /// `exclude group G1 G2`: an atom of G1 with one of G2 (either order), as group bits
    Group(u32, u32),
}

impl Exclude {
    #[inline]
    fn matches(&self, ti: i32, tj: i32, mi: u32, mj: u32) -> bool {
        match *self {
            Exclude::Type(a, b) => (ti == a && tj == b) || (ti == b && tj == a),
            Exclude::Group(a, b) => (mi & a != 0 && mj & b != 0) || (mi & b != 0 && mj & a != 0),
        }
    }
}

impl Default for NeighSettings {
    /// LAMMPS 2025 defaults: delay 0, every 1, check yes.
    fn default() -> Self {
        NeighSettings {
            skin: None,
            delay: 0,
            every: 1,
            check: true,
            once: false,
            exclude: Vec::new(),
            multi: false,
        }
    }
}

/// The shift of `j`'s image: index into a 27-entry table (-1, 0, +1 box lengths per dimension).
fn shift_index(s: [i32; 3]) -> u8 {
    ((s[0] + 1) * 9 + (s[1] + 1) * 3 + (s[2] + 1)) as u8
}

/// The neighbor bins of one bin coordinate along one dimension, in scan order (-1, 0, +1;
/// wrapped in periodic dimensions, dropped beyond a fixed face, distinct): runs of consecutive
/// coordinates `lo..hi` with the periodic image `s` of the atoms in them.
#[derive(Clone, Copy, Default)]
struct Near {
    n: u8,
    run: [(u32, u32, i8); 3],
}

/// The runs of bin coordinates next to `c` along a dimension of `nb` bins. `image`: the image
/// follows from the wrap (else it is 0, and left to the per-pair minimum image); `merge`: join
/// consecutive coordinates of the same image into one run (the x dimension, whose neighbors are
/// adjacent in the bin order).
fn near(c: usize, nb: usize, periodic: bool, image: bool, merge: bool) -> Near {
    let mut out = Near::default();
    let mut seen = [0usize; 3];
    let mut m = 0;
    for off in [-1i64, 0, 1] {
        let mut k = c as i64 + off;
        let mut s = 0i8;
        if periodic {
            if k < 0 {
                s = -1;
            } else if k >= nb as i64 {
                s = 1;
            }
            k = k.rem_euclid(nb as i64);
        } else if k < 0 || k >= nb as i64 {
            continue;
        }
        if !image {
            s = 0;
        }
        let k = k as usize;
        if seen[..m].contains(&k) {
            continue;
        }
        seen[m] = k;
        m += 1;
        let n = out.n as usize;
        if merge && n > 0 && out.run[n - 1].1 as usize == k && out.run[n - 1].2 == s {
            out.run[n - 1].1 += 1;
        } else {
            out.run[n] = (k as u32, k as u32 + 1, s);
            out.n += 1;
        }
    }
    out
}

/// The atoms binned for one build: bin `b` holds slots `start[b]..start[b+1]`, each slot the
/// atom index (ascending within a bin) and its position and radius.
struct Grid {
    nb: [usize; 3],
    start: Vec<u32>,
    ids: Vec<u32>,
    xr: Vec<[f64; 4]>,
    cells: Vec<[u32; 3]>,
    near: [Vec<Near>; 3],
}

/// What the pair test of one build needs besides the grid.
struct PairCtx<'a> {
    x: &'a [V3],
    radius: &'a [f64],
    skin: f64,
    prd: [f64; 3],
    half: [f64; 3],
    /// the periodic dimensions where the image is found per pair (fewer than 3 bins, or atoms
    /// outside the box)
    per_pair: [bool; 3],
    shift_vec: &'a [[f64; 3]; 27],
    /// the list's fixed cutoff, None for a size list
    fixed: Option<f64>,
}

/// The pairs (j > i) of atom i, appended at `js[*len..]`, `sh[*len..]` (the vectors are grown
/// as needed and only their first `*len` entries are meaningful), in the order of the scan of
/// the neighbor bins in z, y, x order and of the atoms of each bin.
#[inline(always)]
fn row<const PER_PAIR: bool>(
    g: &Grid,
    c: &PairCtx,
    i: usize,
    js: &mut Vec<u32>,
    sh: &mut Vec<u8>,
    len: &mut usize,
) {
    let xi = c.x[i];
    let (xi0, xi1, xi2) = (xi.x, xi.y, xi.z);
    let ri = c.radius[i];
    let cell = g.cells[i];
    let nz = g.near[2][cell[2] as usize];
    let ny = g.near[1][cell[1] as usize];
    let nx = g.near[0][cell[0] as usize];
    let mut n = *len;
    let iu = i as u32;
    for &(z, _, sz) in &nz.run[..nz.n as usize] {
        for &(y, _, sy) in &ny.run[..ny.n as usize] {
            let base = (z as usize * g.nb[1] + y as usize) * g.nb[0];
            for &(x0, x1, sx) in &nx.run[..nx.n as usize] {
                let mut a = g.start[base + x0 as usize] as usize;
                let b = g.start[base + x1 as usize] as usize;
                // atoms j <= i are not listed: skip the leading ones without loading them
                // (within a bin ids ascend; the later ones are tested below)
                while a < b && g.ids[a] <= iu {
                    a += 1;
                }
                if a == b {
                    continue;
                }
                if js.len() < n + (b - a) {
                    let m = (n + (b - a)).max(2 * js.len()).max(64);
                    js.resize(m, 0);
                    sh.resize(m, 0);
                }
                let s0 = shift_index([sx as i32, sy as i32, sz as i32]);
                let v = c.shift_vec[s0 as usize];
                let ids = &g.ids[a..b];
                let xr = &g.xr[a..b];
                for (&jj, p) in ids.iter().zip(xr) {
                    let mut d0 = (xi0 - p[0]) - v[0];
                    let mut d1 = (xi1 - p[1]) - v[1];
                    let mut d2 = (xi2 - p[2]) - v[2];
                    let mut s = s0;
                    if PER_PAIR {
                        let mut del = [d0, d1, d2];
                        for d in 0..3 {
                            if c.per_pair[d] {
                                let w = [9u8, 3, 1][d];
                                if del[d] > c.half[d] {
                                    s += w;
                                    del[d] -= c.prd[d];
                                } else if del[d] < -c.half[d] {
                                    s -= w;
                                    del[d] += c.prd[d];
                                }
                            }
                        }
                        [d0, d1, d2] = del;
                    }
                    let rsq = d0 * d0 + d1 * d1 + d2 * d2;
                    // a size list (granular: r_i + r_j) or a fixed cutoff (lubricate)
                    let cutij = match c.fixed {
                        None => ri + p[3] + c.skin,
                        Some(cf) => cf + c.skin,
                    };
                    if (jj > iu) & (rsq <= cutij * cutij) {
                        js[n] = jj;
                        sh[n] = s;
                        n += 1;
                    }
                }
            }
        }
    }
    *len = n;
}

/// A half neighbor list (LAMMPS `NeighList`, built as `npair_half_size_bin_newtoff`): the pairs
/// (i, j > i) in CSR rows by i, each with the periodic image of j, the per-pair shear history
/// of `FixNeighHistory`, and the state of the skin criterion.
#[derive(Clone, Debug, Default)]
pub struct NeighList {
    /// pairs of atom i are `offsets[i]..offsets[i+1]` in `j` and `shift`
    pub offsets: Vec<u32>,
    /// `j` of each listed pair (an atom index, above the pair's `i`: a half list)
    pub j: Vec<u32>,
    /// per listed pair: the index in `shift_vec` of j's near periodic image,
    /// `9 (sx + 1) + 3 (sy + 1) + (sz + 1)` for -1, 0, +1 box lengths along x, y, z
    pub shift: Vec<u8>,
    /// the vector added to x_j for each shift index
    pub shift_vec: [[f64; 3]; 27],
    /// per-pair shear history (3 values), None when the pair style keeps none
    pub history: Option<Vec<[f64; 3]>>,
    /// positions at the last build, for the skin criterion
    pub xhold: Vec<V3>,
    /// atom ids at the last build: list indices refer to this order, which atoms inserted,
    /// deleted or re-sorted since may have changed
    pub tag_hold: Vec<i64>,
    /// steps since the last build (LAMMPS `ago`)
    pub ago: i64,
    /// builds in the current run, its setup build excluded (LAMMPS `neighbor->ncalls`, thermo
    /// `nbuild`)
    pub nbuilds: u64,
    /// dangerous builds in the current run: an atom had moved more than half the skin on the
    /// first step a build was allowed (LAMMPS `neighbor->ndanger`)
    pub ndanger: u64,
    /// the skin the list was built for
    pub skin: f64,
    /// a build has run since the pair style was defined: only then does a build carry the
    /// previous list's history
    pub built: bool,
    /// pair history read from a restart file, (tag_i, tag_j, the history values), used at the
    /// next build
    pub restored: Vec<(i64, i64, Vec<f64>)>,
    /// `i` of each listed pair (the CSR row, for work split by pairs)
    pub pi: Vec<u32>,
    /// the pairs where each atom is `j`, in list order: `jpairs[jpairs_off[a]..jpairs_off[a+1]]`
    pub jpairs_off: Vec<u32>,
    /// the list indices of the pairs where each atom is `j`, grouped by atom (see `jpairs_off`)
    pub jpairs: Vec<u32>,
    /// per-pair results of the force passes (engine::force)
    pub slots: PairSlots,
    /// a list of the pairs closer than this cutoff + skin (a pair style with a cutoff, such
    /// as lubricate), instead of r_i + r_j + skin (the granular styles' size list)
    pub fixed_cut: Option<f64>,
    /// history blocks of 3 values per pair (0 is taken as 1): pair k's history is
    /// `history[k * blocks..(k + 1) * blocks]` (`pair_style granular` keeps more than the
    /// 3 values of the gran/* styles)
    pub hist_blocks: usize,
    /// per history value, the factor it takes when the pair's owner changes (LAMMPS
    /// `transfer_history_factor`); empty: all -1 (the shear displacement turns with the pair)
    pub hist_flip: Vec<f64>,
    /// per history value, the factor it takes when LAMMPS's owner of the pair changes
    /// ([`OwnerRule`]), on top of `hist_flip` when sable's does; empty: none
    pub hist_flip_owner: Vec<f64>,
    /// how LAMMPS's owner of a pair is found (used with `hist_flip_owner`)
    pub owner_rule: Option<OwnerRule>,
    /// per listed pair, the id of LAMMPS's owner atom (-1: a copy that never turns); empty
    /// without `owner_rule`
    owner: Vec<i64>,
}

impl NeighList {
    /// The id of LAMMPS's owner atom of every listed pair ([`OwnerRule`]), -1 for a copy that
    /// never turns. With newton on, the atoms are binned as LAMMPS bins them
    /// (`NBinStandard::setup_bins`, `coord2bin`: bins fitted to the box, of about `binsize`),
    /// the periodic image of j at `x_j + shift`, as LAMMPS's ghost.
    fn lammps_owners(&self, rule: OwnerRule, atoms: &Atoms, domain: &Domain) -> Vec<i64> {
        let np = self.j.len();
        let tag = &atoms.tag;
        if !rule.newton {
            return (0..np)
                .map(|k| {
                    if self.shift[k] == NO_SHIFT {
                        tag[self.pi[k] as usize]
                    } else {
                        -1
                    }
                })
                .collect();
        }
        let (lo, hi) = (domain.boxlo, domain.boxhi);
        let bbox: [f64; 3] = std::array::from_fn(|d| hi[d] - lo[d]);
        let opt = if rule.binsize > 0.0 {
            rule.binsize
        } else {
            bbox[0]
        };
        let binsizeinv = 1.0 / opt;
        let mut nbin = [1i64; 3];
        let mut inv = [0.0; 3];
        for d in 0..3 {
            let mut n = (bbox[d] * binsizeinv) as i32 as i64;
            if d == 2 && domain.dimension == 2 {
                n = 1;
            }
            nbin[d] = n.max(1);
            inv[d] = 1.0 / (bbox[d] / nbin[d] as f64);
        }
        let bin = |x: [f64; 3]| -> [i64; 3] {
            std::array::from_fn(|d| {
                if x[d] >= hi[d] {
                    ((x[d] - hi[d]) * inv[d]) as i32 as i64 + nbin[d]
                } else if x[d] >= lo[d] {
                    (((x[d] - lo[d]) * inv[d]) as i32 as i64).min(nbin[d] - 1)
                } else {
                    ((x[d] - lo[d]) * inv[d]) as i32 as i64 - 1
                }
            })
        };
        (0..np)
            .map(|k| {
                let (i, j) = (self.pi[k] as usize, self.j[k] as usize);
                let v = self.shift_vec[self.shift[k] as usize];
                let (pi, pj) = (atoms.x[i], atoms.x[j]);
                let xi = [pi.x, pi.y, pi.z];
                let xj = [pj.x + v[0], pj.y + v[1], pj.z + v[2]];
                let (ci, cj) = (bin(xi), bin(xj));
                let d = [cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]];
                let i_owns = if d[2] != 0 {
                    d[2] > 0
                } else if d[1] != 0 {
                    d[1] > 0
                } else if d[0] != 0 {
                    d[0] > 0
                } else if self.shift[k] == NO_SHIFT {
                    // one bin: the lower index first in its list (j > i in sable's list)
                    true
                } else {
                    // a ghost in i's own bin is i's if it is above and to the right
                    !(xj[2] < xi[2]
                        || xj[2] == xi[2] && (xj[1] < xi[1] || xj[1] == xi[1] && xj[0] < xi[0]))
                };
                if i_owns {
                    tag[i]
                } else {
                    tag[j]
                }
            })
            .collect()
    }

    /// The number of listed pairs (LAMMPS: the sum of `numneigh`).
    pub fn npairs(&self) -> usize {
        self.j.len()
    }

    /// History blocks of 3 values per pair ([`NeighList::hist_blocks`], at least 1).
    pub fn blocks(&self) -> usize {
        self.hist_blocks.max(1)
    }

    /// Pair `k`'s atoms i and j and `del = x_i - x_j` (LAMMPS's `delx dely delz`), with j at
    /// its near periodic image: `x_j + shift`, in that order of operations.
    #[inline(always)]
    pub fn del(&self, k: usize, x: &[V3]) -> (usize, usize, [f64; 3]) {
        let (i, j) = (self.pi[k] as usize, self.j[k] as usize);
        let s = self.shift_vec[self.shift[k] as usize];
        let (xi, xj) = (x[i], x[j]);
        (
            i,
            j,
            [
                xi.x - (xj.x + s[0]),
                xi.y - (xj.y + s[1]),
                xi.z - (xj.z + s[2]),
            ],
        )
    }

    /// LAMMPS `Neighbor::decide` without the forced cases (handled by the caller): counts `ago`
    /// and applies delay/every/check.
    pub fn decide(&mut self, s: &NeighSettings, atoms: &Atoms) -> bool {
        self.ago += 1;
        if self.ago >= s.delay && self.ago % s.every.max(1) == 0 {
            if s.once {
                return false;
            }
            if !s.check {
                return true;
            }
            let trigger = 0.25 * self.skin * self.skin;
            let far = |(x, h): (&V3, &V3)| (x - h).norm_squared() > trigger;
            let moved = if crate::threads::split(atoms.len(), 4096) {
                let chunk = crate::threads::chunk_len(atoms.len(), 4096);
                atoms
                    .x
                    .par_chunks(chunk)
                    .zip(self.xhold.par_chunks(chunk))
                    .any(|(x, h)| x.iter().zip(h).any(far))
            } else {
                atoms.x.iter().zip(&self.xhold).any(far)
            };
            if moved && self.ago == s.delay.max(s.every) {
                self.ndanger += 1;
            }
            moved
        } else {
            false
        }
    }

    /// Build the list for pairs closer than `r_i + r_j + skin`, carrying the shear history of
    /// pairs that were listed before by their atom ids.
    pub fn build(
        &mut self,
        atoms: &Atoms,
        domain: &Domain,
        skin: f64,
        with_history: bool,
        exclude: &[Exclude],
    ) -> Result<()> {
        let n = atoms.len();
        let rmax = atoms.radius.iter().copied().fold(0.0, f64::max);
        let cut = match self.fixed_cut {
            None => 2.0 * rmax + skin,
            Some(c) => c + skin,
        }
        .max(1e-300);
        let prd = domain.prd();
        // in 2d nothing interacts across z (LAMMPS makes no ghosts in z): z is binned as a
        // fixed dimension, one bin at the plane z = 0
        let periodic = [
            domain.periodic(0),
            domain.periodic(1),
            domain.periodic(2) && domain.dimension == 3,
        ];
        for d in 0..3 {
            if periodic[d] && prd[d] < 2.0 * cut {
                return Err(Diag::new(format!(
                    "the periodic box length {} along {} is less than twice the neighbor cutoff \
                     {cut} ({} + skin): sable needs at least two cutoffs per periodic length",
                    prd[d],
                    ["x", "y", "z"][d],
                    if self.fixed_cut.is_some() {
                        "pair cutoff"
                    } else {
                        "largest diameter"
                    }
                )));
            }
        }
        for (s, v) in self.shift_vec.iter_mut().enumerate() {
            let sx = (s / 9) as f64 - 1.0;
            let sy = ((s / 3) % 3) as f64 - 1.0;
            let sz = (s % 3) as f64 - 1.0;
            *v = [sx * prd.x, sy * prd.y, sz * prd.z];
        }

        // bins over the occupied region (periodic dims: the whole box)
        let mut amin = [f64::INFINITY; 3];
        let mut amax = [f64::NEG_INFINITY; 3];
        for p in &atoms.x {
            for d in 0..3 {
                amin[d] = amin[d].min(p[d]);
                amax[d] = amax[d].max(p[d]);
            }
        }
        let mut lo = [0.0; 3];
        let mut nb = [1usize; 3];
        let mut inv = [0.0; 3];
        let mut ext = [0.0; 3];
        for d in 0..3 {
            let (a, b) = if periodic[d] {
                (domain.boxlo[d], domain.boxhi[d])
            } else if n == 0 {
                (0.0, 1.0)
            } else {
                (amin[d], amax[d])
            };
            lo[d] = a;
            ext[d] = (b - a).max(0.0);
            nb[d] = ((ext[d] / cut).floor() as usize).clamp(1, 1 << 20);
        }
        // never more than a few bins per atom: a tiny cutoff (no atoms yet, or the SI default
        // skin with small beads) in a tall box would otherwise ask for billions of bins
        let max_bins = 8 * n.max(1) + 64;
        while nb[0] * nb[1] * nb[2] > max_bins {
            for k in nb.iter_mut() {
                *k = k.div_ceil(2);
            }
        }
        for d in 0..3 {
            inv[d] = if ext[d] > 0.0 {
                nb[d] as f64 / ext[d]
            } else {
                0.0
            };
        }
        let nbins = nb[0] * nb[1] * nb[2];
        // `t as usize` is floor(t) clamped at 0 (negative and NaN give 0), as LAMMPS's bins
        let bin_of = |p: &V3| -> [u32; 3] {
            let mut c = [0u32; 3];
            for d in 0..3 {
                let t = (p[d] - lo[d]) * inv[d];
                c[d] = (t as usize).min(nb[d] - 1) as u32;
            }
            c
        };
        let flat = |c: [u32; 3]| (c[2] as usize * nb[1] + c[1] as usize) * nb[0] + c[0] as usize;
        let mut start = vec![0u32; nbins + 1];
        let cells: Vec<[u32; 3]> = atoms.x.iter().map(bin_of).collect();
        for &c in &cells {
            start[flat(c) + 1] += 1;
        }
        for b in 0..nbins {
            start[b + 1] += start[b];
        }
        let mut fill = start[..nbins].to_vec();
        let mut ids = vec![0u32; n];
        let mut xr = vec![[0.0; 4]; n];
        for (i, &c) in cells.iter().enumerate() {
            let b = flat(c);
            let s = fill[b] as usize;
            fill[b] += 1;
            ids[s] = i as u32;
            let p = atoms.x[i];
            xr[s] = [p.x, p.y, p.z, atoms.radius[i]];
        }
        drop(fill);
        // the periodic image of a neighbor follows from the wrap of its bin coordinate when
        // there are at least 3 bins (no bin is then a neighbor on both sides) and every atom is
        // in the box; else the minimum image is found per pair
        let mut per_pair = [false; 3];
        for d in 0..3 {
            per_pair[d] = periodic[d]
                && (nb[d] < 3 || !(amin[d] >= domain.boxlo[d] && amax[d] <= domain.boxhi[d]));
        }
        let near: [Vec<Near>; 3] = std::array::from_fn(|d| {
            (0..nb[d])
                .map(|c| near(c, nb[d], periodic[d], !per_pair[d], d == 0))
                .collect()
        });
        let grid = Grid {
            nb,
            start,
            ids,
            xr,
            cells,
            near,
        };
        let ctx = PairCtx {
            x: &atoms.x,
            radius: &atoms.radius,
            skin,
            prd: [prd.x, prd.y, prd.z],
            half: [0.5 * prd.x, 0.5 * prd.y, 0.5 * prd.z],
            per_pair,
            shift_vec: &self.shift_vec,
            fixed: self.fixed_cut,
        };
        let any_per_pair = per_pair.iter().any(|&b| b);
        // the pairs of atoms lo..hi, in the order the serial loop finds them
        let rows = |lo_i: usize, hi_i: usize| -> (Vec<u32>, Vec<u32>, Vec<u8>) {
            let mut cnt = Vec::with_capacity(hi_i - lo_i);
            let cap = 8 * (hi_i - lo_i) + 64;
            let mut js = vec![0u32; cap];
            let mut sh = vec![0u8; cap];
            let mut len = 0;
            for i in lo_i..hi_i {
                let before = len;
                if any_per_pair {
                    row::<true>(&grid, &ctx, i, &mut js, &mut sh, &mut len);
                } else {
                    row::<false>(&grid, &ctx, i, &mut js, &mut sh, &mut len);
                }
                if !exclude.is_empty() {
                    // neigh_modify exclude: drop the row's excluded pairs, keeping the order
                    let (ti, mi) = (atoms.type_[i], atoms.mask[i]);
                    let mut kept = before;
                    for m in before..len {
                        let j = js[m] as usize;
                        let (tj, mj) = (atoms.type_[j], atoms.mask[j]);
                        if !exclude.iter().any(|e| e.matches(ti, tj, mi, mj)) {
                            js[kept] = js[m];
                            sh[kept] = sh[m];
                            kept += 1;
                        }
                    }
                    len = kept;
                }
                cnt.push((len - before) as u32);
            }
            js.truncate(len);
            sh.truncate(len);
            (cnt, js, sh)
        };
        const ROWS: usize = 1024;
        let parts: Vec<(Vec<u32>, Vec<u32>, Vec<u8>)> = if crate::threads::split(n, ROWS) {
            (0..n.div_ceil(ROWS))
                .into_par_iter()
                .map(|c| rows(c * ROWS, ((c + 1) * ROWS).min(n)))
                .collect()
        } else {
            vec![rows(0, n)]
        };
        drop(grid);
        let old_offsets = std::mem::take(&mut self.offsets);
        let old_j = std::mem::take(&mut self.j);
        let mut old_hist = self.history.take();
        // the history of pairs that were open at the last force call is stale (it is reset
        // lazily, when a contact forms: engine::force): zero it before carrying
        let nb = self.blocks();
        if let Some(oh) = old_hist.as_mut() {
            self.slots.zero_stale(oh, nb);
        }
        self.offsets.reserve(n + 1);
        self.offsets.push(0);
        let total: usize = parts.iter().map(|p| p.1.len()).sum();
        self.j.reserve(total);
        self.shift.clear();
        self.shift.reserve(total);
        self.pi.clear();
        self.pi.reserve(total);
        let mut i = 0u32;
        let mut last = 0u32;
        for (cnt, js, sh) in parts {
            for c in cnt {
                last += c;
                self.offsets.push(last);
                self.pi.extend(std::iter::repeat_n(i, c as usize));
                i += 1;
            }
            self.j.extend_from_slice(&js);
            self.shift.extend_from_slice(&sh);
        }
        let np = self.j.len();
        // the pairs of each atom as j, in list order (a counting sort of j)
        self.jpairs_off.clear();
        self.jpairs_off.resize(n + 1, 0);
        for &j in &self.j {
            self.jpairs_off[j as usize + 1] += 1;
        }
        for a in 0..n {
            self.jpairs_off[a + 1] += self.jpairs_off[a];
        }
        self.jpairs.clear();
        self.jpairs.resize(np, 0);
        {
            let mut fill = self.jpairs_off[..n].to_vec();
            for (k, &j) in self.j.iter().enumerate() {
                self.jpairs[fill[j as usize] as usize] = k as u32;
                fill[j as usize] += 1;
            }
        }

        // LAMMPS's owner of each pair, to turn the values it turns when that changes
        let old_owner = std::mem::take(&mut self.owner);
        if let (Some(rule), true) = (
            self.owner_rule,
            with_history && !self.hist_flip_owner.is_empty(),
        ) {
            self.owner = self.lammps_owners(rule, atoms, domain);
        }
        let owners = (old_owner.len() == old_j.len() && !self.owner.is_empty()).then_some((
            &old_owner,
            &self.owner,
            &self.hist_flip_owner,
        ));
        let owner_turn = |s: &mut [[f64; 3]], q: usize, k: usize| {
            if let Some((old, new, f)) = owners {
                if old[q] != new[k] && old[q] >= 0 && new[k] >= 0 {
                    turn(s, f);
                }
            }
        };
        // carry the shear history of pairs listed before, found by atom ids
        self.history = if with_history {
            let mut h = vec![[0.0; 3]; np * nb];
            let restored = std::mem::take(&mut self.restored);
            let flip = &self.hist_flip;
            if let (Some(oh), true) = (
                &old_hist,
                self.built
                    && old_hist
                        .as_ref()
                        .is_some_and(|o| o.len() == old_j.len() * nb),
            ) {
                const PAIRS: usize = 4096;
                let (offsets, js, pi) = (&self.offsets, &self.j, &self.pi);
                let index = TagIndex::new(&self.tag_hold);
                let same_order = self.tag_hold == atoms.tag
                    && old_offsets.len() == n + 1
                    && (0..n).all(|i| index.get(atoms.tag[i]) == Some(i));
                if same_order {
                    // the same atoms (distinct ids) in the same order: old row i is new row i's
                    // old row, and (j > i in both) a pair can only be in it, mostly in the same
                    // order
                    let carry = |(c, hc): (usize, &mut [[f64; 3]])| {
                        let k0 = c * PAIRS;
                        let mut cur_i = usize::MAX;
                        let (mut o0, mut o1, mut at) = (0, 0, 0);
                        for (dk, s) in hc.chunks_mut(nb).enumerate() {
                            let k = k0 + dk;
                            let i = pi[k] as usize;
                            if i != cur_i {
                                cur_i = i;
                                o0 = old_offsets[i] as usize;
                                o1 = old_offsets[i + 1] as usize;
                                at = o0;
                            }
                            let j = js[k];
                            let hit = if at < o1 && old_j[at] == j {
                                Some(at)
                            } else {
                                (o0..o1).find(|&q| old_j[q] == j)
                            };
                            if let Some(q) = hit {
                                s.copy_from_slice(&oh[q * nb..(q + 1) * nb]);
                                owner_turn(s, q, k);
                                at = q + 1;
                            }
                        }
                    };
                    if crate::threads::split(np, PAIRS) {
                        h.par_chunks_mut(PAIRS * nb).enumerate().for_each(carry);
                    } else {
                        h.chunks_mut(PAIRS * nb).enumerate().for_each(carry);
                    }
                } else {
                    let old = OldList {
                        offsets: &old_offsets,
                        j: &old_j,
                        h: oh,
                        index,
                    };
                    let tags = &atoms.tag;
                    let carry = |(c, hc): (usize, &mut [[f64; 3]])| {
                        let k0 = c * PAIRS;
                        for (dk, s) in hc.chunks_mut(nb).enumerate() {
                            let k = k0 + dk;
                            let i = pi[k] as usize;
                            debug_assert!(k >= offsets[i] as usize);
                            if let Some((q, flipped)) = old.find_at(tags[i], tags[js[k] as usize]) {
                                transfer(s, &old.h[q * nb..(q + 1) * nb], flipped, flip);
                                owner_turn(s, q, k);
                            }
                        }
                    };
                    if crate::threads::split(np, PAIRS) {
                        h.par_chunks_mut(PAIRS * nb).enumerate().for_each(carry);
                    } else {
                        h.chunks_mut(PAIRS * nb).enumerate().for_each(carry);
                    }
                }
            }
            if !restored.is_empty() {
                let m: HashMap<(i64, i64), Vec<f64>> =
                    restored.into_iter().map(|(a, b, s)| ((a, b), s)).collect();
                let blocks = |s: &[f64]| -> Vec<[f64; 3]> {
                    (0..nb)
                        .map(|b| std::array::from_fn(|c| s.get(3 * b + c).copied().unwrap_or(0.0)))
                        .collect()
                };
                for k in 0..np {
                    let (ti, tj) = (
                        atoms.tag[self.pi[k] as usize],
                        atoms.tag[self.j[k] as usize],
                    );
                    let dst = &mut h[k * nb..(k + 1) * nb];
                    // the first id of a written pair is LAMMPS's owner when it was written
                    let was = if let Some(s) = m.get(&(ti, tj)) {
                        transfer(dst, &blocks(s), false, flip);
                        ti
                    } else if let Some(s) = m.get(&(tj, ti)) {
                        transfer(dst, &blocks(s), true, flip);
                        tj
                    } else {
                        continue;
                    };
                    let now = self.owner.get(k).copied().unwrap_or(-1);
                    if now >= 0 && now != was {
                        turn(dst, &self.hist_flip_owner);
                    }
                }
            }
            Some(h)
        } else {
            None
        };
        // every carried or restored history is live until the next force call says otherwise
        self.slots.all_live(np);
        self.xhold.clear();
        self.xhold.extend_from_slice(&atoms.x);
        self.tag_hold.clear();
        self.tag_hold.extend_from_slice(&atoms.tag);
        self.ago = 0;
        self.nbuilds += 1;
        self.skin = skin;
        self.built = true;
        Ok(())
    }

    /// Contact history keyed by atom ids, as stored in restart files: (tag_i, tag_j, the
    /// pair's history values, 3 per block). With an [`OwnerRule`], i is LAMMPS's owner of the
    /// pair and the values are on its side (as LAMMPS writes its partners' values), so the build
    /// after the restart turns what LAMMPS's does if the owner is another then.
    pub fn history_by_tags(&self) -> Vec<(i64, i64, Vec<f64>)> {
        let tags = &self.tag_hold;
        let nb = self.blocks();
        let mut out = Vec::new();
        if let Some(h) = &self.history {
            let np = h.len() / nb;
            for i in 0..self.offsets.len().saturating_sub(1) {
                for k in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                    let hk = &h[k * nb..(k + 1) * nb];
                    if hk.iter().any(|b| *b != [0.0; 3]) && self.slots.live(k, np) {
                        let (ti, tj) = (tags[i], tags[self.j[k] as usize]);
                        let mut v: Vec<f64> = hk.iter().flatten().copied().collect();
                        if self.owner.len() == np && self.owner[k] == tj {
                            // LAMMPS's owner first, the values turned to its side
                            for (m, x) in v.iter_mut().enumerate() {
                                *x *= self.hist_flip.get(m).copied().unwrap_or(-1.0);
                            }
                            out.push((tj, ti, v));
                        } else {
                            out.push((ti, tj, v));
                        }
                    }
                }
            }
        }
        out
    }
}

/// Per-pair results of pass 1, kept between steps to avoid reallocating.
#[derive(Clone, Debug, Default)]
pub struct PairSlots {
    /// per listed pair k: `k + 1` where the pair touches on this step, else 0, the index of a
    /// slot that stays zero (so the gather adds it without a branch: adding +0.0 to a sum that
    /// starts at +0.0 changes no bit)
    pub slot: Vec<u32>,
    /// force on i, per slot: slot 0, and the slot `k + 1` of every pair `k` open at the last
    /// force call, are zero (`lanes::classify` zeroes the slots of contacts that open); so the
    /// gather reads `f[k + 1]` whether the pair touches or not
    pub f: Vec<[f64; 3]>,
    /// LAMMPS's `tor1..3`: the torque on i is `-radi * tor`, on j `-radj * tor` (for
    /// `pair_style granular`: the torque on i itself)
    pub tor: Vec<[f64; 3]>,
    /// `pair_style granular` only: the torque on j, per slot (its torques on i and j differ
    /// by more than the lever arm: rolling and twisting)
    pub tor_j: Vec<[f64; 3]>,
}

impl PairSlots {
    /// Whether the shear history of pair `k` (of a list of `npairs`) is live: the pair touched
    /// at the last force call, or no force call has run since the list was built. LAMMPS resets
    /// the history of every open pair at every force call; sable resets it when the contact
    /// forms again (`lanes::classify`), which gives the same values without rewriting the
    /// history of every open pair on every step.
    pub fn live(&self, k: usize, npairs: usize) -> bool {
        self.slot.len() != npairs || self.slot[k] != 0
    }

    /// Zero the stale history entries (open at the last force call) of the list these slots
    /// belong to.
    pub fn zero_stale(&self, hist: &mut [[f64; 3]], blocks: usize) {
        if self.slot.len() * blocks == hist.len() {
            for (h, &s) in hist.chunks_mut(blocks).zip(&self.slot) {
                if s == 0 {
                    h.fill([0.0; 3]);
                }
            }
        }
    }

    /// A new list of `npairs`: every history entry is live; every force and torque slot is
    /// zero (classify zeroes those of the pairs found open at the first force call: they are,
    /// already).
    pub fn all_live(&mut self, npairs: usize) {
        self.slot.clear();
        self.slot.resize(npairs, 1);
        for v in [&mut self.f, &mut self.tor] {
            v.clear();
            v.resize(npairs + 1, [0.0; 3]);
        }
        // sized by the pass that uses it
        self.tor_j.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atoms::NewAtom;
    use crate::domain::{Bound, Boundary};

    fn atoms(pos: &[[f64; 3]]) -> Atoms {
        let mut a = Atoms::default();
        for (k, p) in pos.iter().enumerate() {
            a.push(NewAtom {
                tag: k as i64 + 1,
                type_: 1,
                x: V3::new(p[0], p[1], p[2]),
                v: V3::zeros(),
                omega: V3::zeros(),
                radius: 0.5,
                rmass: 1.0,
                image: [0; 3],
            });
        }
        a
    }

    fn brute_pairs(a: &Atoms, d: &Domain, skin: f64) -> Vec<(i64, i64)> {
        let mut v = Vec::new();
        for i in 0..a.len() {
            for j in i + 1..a.len() {
                let mut del = a.x[i] - a.x[j];
                d.minimum_image(&mut del);
                let c = a.radius[i] + a.radius[j] + skin;
                if del.norm_squared() <= c * c {
                    v.push((a.tag[i].min(a.tag[j]), a.tag[i].max(a.tag[j])));
                }
            }
        }
        v.sort();
        v
    }

    #[test]
    fn list_equals_brute_force_in_a_periodic_box_and_history_follows_tags() {
        let b = [
            [Bound::Periodic; 2],
            [Bound::Periodic; 2],
            [Bound::Fixed, Bound::ShrinkMin],
        ];
        let d = Domain::new([-3.0, -3.0, 0.0], [3.0, 3.0, 10.0], b);
        // a lattice-ish cloud, with atoms near the periodic faces
        let mut pos = Vec::new();
        let mut s = 12345u64;
        for _ in 0..300 {
            let mut r = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            pos.push([-3.0 + 6.0 * r(), -3.0 + 6.0 * r(), 10.0 * r()]);
        }
        let mut a = atoms(&pos);
        let mut nl = NeighList::default();
        nl.build(&a, &d, 0.2, true, &[]).unwrap();
        let mut got: Vec<(i64, i64)> = (0..a.len())
            .flat_map(|i| {
                let nl = &nl;
                let a = &a;
                (nl.offsets[i]..nl.offsets[i + 1]).map(move |k| {
                    let (ti, tj) = (a.tag[i], a.tag[nl.j[k as usize] as usize]);
                    (ti.min(tj), ti.max(tj))
                })
            })
            .collect();
        got.sort();
        assert_eq!(got, brute_pairs(&a, &d, 0.2));
        assert!(!got.is_empty());

        // give each pair a history value derived from its oriented tags, reverse the atom order,
        // rebuild: every pair must find its value back (negated when the orientation flipped)
        let h = nl.history.as_mut().unwrap();
        for i in 0..a.len() {
            for k in nl.offsets[i] as usize..nl.offsets[i + 1] as usize {
                let (ti, tj) = (a.tag[i] as f64, a.tag[nl.j[k] as usize] as f64);
                h[k] = [ti - tj, 0.0, 1.0 * (ti - tj)];
            }
        }
        let perm: Vec<usize> = (0..a.len()).rev().collect();
        a.permute(&perm);
        nl.build(&a, &d, 0.2, true, &[]).unwrap();
        let h = nl.history.as_ref().unwrap();
        for i in 0..a.len() {
            for k in nl.offsets[i] as usize..nl.offsets[i + 1] as usize {
                let (ti, tj) = (a.tag[i] as f64, a.tag[nl.j[k] as usize] as f64);
                assert_eq!(h[k], [ti - tj, 0.0, ti - tj]);
            }
        }
    }

    #[test]
    fn too_small_periodic_box_is_an_error() {
        let b = [[Bound::Periodic; 2]; 3];
        let d = Domain::new([0.0; 3], [2.0; 3], b);
        let a = atoms(&[[0.5, 0.5, 0.5]]);
        let mut nl = NeighList::default();
        assert!(nl.build(&a, &d, 0.2, false, &[]).is_err());
    }

    /// The build as it was before the binned stencils (the reference the list must equal).
    fn reference_build(
        nl: &mut NeighList,
        atoms: &Atoms,
        domain: &Domain,
        skin: f64,
        with_history: bool,
    ) -> Result<()> {
        let n = atoms.len();
        let rmax = atoms.radius.iter().copied().fold(0.0, f64::max);
        let cut = (2.0 * rmax + skin).max(1e-300);
        let prd = domain.prd();
        for d in 0..3 {
            if domain.periodic(d) && prd[d] < 2.0 * cut {
                return Err(Diag::new(format!(
                    "the periodic box length {} along {} is less than twice the neighbor cutoff \
                     {cut} (largest diameter + skin): sable needs at least two cutoffs per \
                     periodic length",
                    prd[d],
                    ["x", "y", "z"][d]
                )));
            }
        }
        for (s, v) in nl.shift_vec.iter_mut().enumerate() {
            let sx = (s / 9) as f64 - 1.0;
            let sy = ((s / 3) % 3) as f64 - 1.0;
            let sz = (s % 3) as f64 - 1.0;
            *v = [sx * prd.x, sy * prd.y, sz * prd.z];
        }

        // bins over the occupied region (periodic dims: the whole box)
        let mut lo = [0.0; 3];
        let mut nb = [1usize; 3];
        let mut inv = [0.0; 3];
        let mut ext = [0.0; 3];
        for d in 0..3 {
            let (a, b) = if domain.periodic(d) {
                (domain.boxlo[d], domain.boxhi[d])
            } else {
                let mut a = f64::INFINITY;
                let mut b = f64::NEG_INFINITY;
                for p in &atoms.x {
                    a = a.min(p[d]);
                    b = b.max(p[d]);
                }
                if n == 0 {
                    (0.0, 1.0)
                } else {
                    (a, b)
                }
            };
            lo[d] = a;
            ext[d] = (b - a).max(0.0);
            nb[d] = ((ext[d] / cut).floor() as usize).clamp(1, 1 << 20);
        }
        // never more than a few bins per atom: a tiny cutoff (no atoms yet, or the SI default
        // skin with small beads) in a tall box would otherwise ask for billions of bins
        let max_bins = 8 * n.max(1) + 64;
        while nb[0] * nb[1] * nb[2] > max_bins {
            for k in nb.iter_mut() {
                *k = k.div_ceil(2);
            }
        }
        for d in 0..3 {
            inv[d] = if ext[d] > 0.0 {
                nb[d] as f64 / ext[d]
            } else {
                0.0
            };
        }
        let nbins = nb[0] * nb[1] * nb[2];
        let bin_of = |p: &V3| -> [u32; 3] {
            let mut c = [0u32; 3];
            for d in 0..3 {
                let t = ((p[d] - lo[d]) * inv[d]).floor();
                c[d] = (t.max(0.0) as usize).min(nb[d] - 1) as u32;
            }
            c
        };
        let flat = |c: [usize; 3]| (c[2] * nb[1] + c[1]) * nb[0] + c[0];
        let mut count = vec![0u32; nbins + 1];
        let cells: Vec<[u32; 3]> = atoms.x.iter().map(bin_of).collect();
        for c in &cells {
            count[flat(c.map(|v| v as usize)) + 1] += 1;
        }
        for b in 0..nbins {
            count[b + 1] += count[b];
        }
        let start = count.clone();
        let mut fill = count;
        let mut sorted = vec![0u32; n];
        for (i, c) in cells.iter().enumerate() {
            let b = flat(c.map(|v| v as usize));
            sorted[fill[b] as usize] = i as u32;
            fill[b] += 1;
        }
        // the distinct neighbor bin coordinates of coordinate c along d (-1, 0, +1; wrapped
        // in periodic dimensions, dropped beyond a fixed face), at most 3
        let neigh_coords = |d: usize, c: usize| -> ([usize; 3], usize) {
            let mut v = [0usize; 3];
            let mut m = 0;
            for off in [-1i64, 0, 1] {
                let mut k = c as i64 + off;
                if domain.periodic(d) {
                    k = k.rem_euclid(nb[d] as i64);
                } else if k < 0 || k >= nb[d] as i64 {
                    continue;
                }
                if !v[..m].contains(&(k as usize)) {
                    v[m] = k as usize;
                    m += 1;
                }
            }
            (v, m)
        };

        let half = [0.5 * prd.x, 0.5 * prd.y, 0.5 * prd.z];
        let periodic = [domain.periodic(0), domain.periodic(1), domain.periodic(2)];
        // the pairs of atoms lo..hi, in the order the serial loop finds them
        let rows = |lo_i: usize, hi_i: usize| -> (Vec<u32>, Vec<u32>, Vec<u8>) {
            let mut cnt = Vec::with_capacity(hi_i - lo_i);
            let mut js = Vec::with_capacity(8 * (hi_i - lo_i));
            let mut sh = Vec::with_capacity(8 * (hi_i - lo_i));
            for i in lo_i..hi_i {
                let before = js.len();
                let xi = atoms.x[i];
                let ri = atoms.radius[i];
                let c = cells[i];
                let (bx, mx) = neigh_coords(0, c[0] as usize);
                let (by, my) = neigh_coords(1, c[1] as usize);
                let (bz, mz) = neigh_coords(2, c[2] as usize);
                for &z in &bz[..mz] {
                    for &y in &by[..my] {
                        for &x in &bx[..mx] {
                            let b = flat([x, y, z]);
                            for &jj in &sorted[start[b] as usize..start[b + 1] as usize] {
                                let j = jj as usize;
                                if j <= i {
                                    continue;
                                }
                                let xj = atoms.x[j];
                                let mut s = [0i32; 3];
                                let mut del = [xi.x - xj.x, xi.y - xj.y, xi.z - xj.z];
                                for d in 0..3 {
                                    if periodic[d] {
                                        if del[d] > half[d] {
                                            s[d] = 1;
                                            del[d] -= prd[d];
                                        } else if del[d] < -half[d] {
                                            s[d] = -1;
                                            del[d] += prd[d];
                                        }
                                    }
                                }
                                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                                let cutij = ri + atoms.radius[j] + skin;
                                if rsq <= cutij * cutij {
                                    js.push(jj);
                                    sh.push(shift_index(s));
                                }
                            }
                        }
                    }
                }
                cnt.push((js.len() - before) as u32);
            }
            (cnt, js, sh)
        };
        const ROWS: usize = 1024;
        let parts: Vec<(Vec<u32>, Vec<u32>, Vec<u8>)> = if crate::threads::split(n, ROWS) {
            (0..n.div_ceil(ROWS))
                .into_par_iter()
                .map(|c| rows(c * ROWS, ((c + 1) * ROWS).min(n)))
                .collect()
        } else {
            vec![rows(0, n)]
        };
        let old_offsets = std::mem::take(&mut nl.offsets);
        let old_j = std::mem::take(&mut nl.j);
        let old_hist = nl.history.take();
        nl.offsets.reserve(n + 1);
        nl.offsets.push(0);
        let total: usize = parts.iter().map(|p| p.1.len()).sum();
        nl.j.reserve(total);
        nl.shift.clear();
        nl.shift.reserve(total);
        for (cnt, js, sh) in parts {
            for c in cnt {
                let last = *nl.offsets.last().unwrap();
                nl.offsets.push(last + c);
            }
            nl.j.extend_from_slice(&js);
            nl.shift.extend_from_slice(&sh);
        }
        let np = nl.j.len();
        nl.pi.clear();
        nl.pi.reserve(np);
        for i in 0..n {
            let m = (nl.offsets[i + 1] - nl.offsets[i]) as usize;
            nl.pi.extend(std::iter::repeat_n(i as u32, m));
        }
        // the pairs of each atom as j, in list order (a counting sort of j)
        nl.jpairs_off.clear();
        nl.jpairs_off.resize(n + 1, 0);
        for &j in &nl.j {
            nl.jpairs_off[j as usize + 1] += 1;
        }
        for a in 0..n {
            nl.jpairs_off[a + 1] += nl.jpairs_off[a];
        }
        nl.jpairs.clear();
        nl.jpairs.resize(np, 0);
        {
            let mut fill = nl.jpairs_off.clone();
            for (k, &j) in nl.j.iter().enumerate() {
                nl.jpairs[fill[j as usize] as usize] = k as u32;
                fill[j as usize] += 1;
            }
        }

        // carry the shear history of pairs listed before, found by atom ids
        nl.history = if with_history {
            let mut h = vec![[0.0; 3]; np];
            let restored = std::mem::take(&mut nl.restored);
            if let (Some(oh), true) = (&old_hist, nl.built) {
                let old = OldList {
                    offsets: &old_offsets,
                    j: &old_j,
                    h: oh,
                    index: TagIndex::new(&nl.tag_hold),
                };
                let (tags, offsets, js) = (&atoms.tag, &nl.offsets, &nl.j);
                let carry = |(c, hc): (usize, &mut [[f64; 3]])| {
                    let k0 = c * PAIRS;
                    for (dk, s) in hc.iter_mut().enumerate() {
                        let k = k0 + dk;
                        let i = nl.pi[k] as usize;
                        debug_assert!(k >= offsets[i] as usize);
                        if let Some(v) = old.find(tags[i], tags[js[k] as usize]) {
                            *s = v;
                        }
                    }
                };
                const PAIRS: usize = 4096;
                if crate::threads::split(np, PAIRS) {
                    h.par_chunks_mut(PAIRS).enumerate().for_each(carry);
                } else {
                    h.chunks_mut(PAIRS).enumerate().for_each(carry);
                }
            }
            if !restored.is_empty() {
                let m: HashMap<(i64, i64), Vec<f64>> =
                    restored.into_iter().map(|(a, b, s)| ((a, b), s)).collect();
                for k in 0..np {
                    let (ti, tj) = (atoms.tag[nl.pi[k] as usize], atoms.tag[nl.j[k] as usize]);
                    if let Some(s) = m.get(&(ti, tj)) {
                        h[k] = [s[0], s[1], s[2]];
                    } else if let Some(s) = m.get(&(tj, ti)) {
                        h[k] = [-s[0], -s[1], -s[2]];
                    }
                }
            }
            Some(h)
        } else {
            None
        };
        nl.xhold.clear();
        nl.xhold.extend_from_slice(&atoms.x);
        nl.tag_hold.clear();
        nl.tag_hold.extend_from_slice(&atoms.tag);
        nl.ago = 0;
        nl.nbuilds += 1;
        nl.skin = skin;
        nl.built = true;
        Ok(())
    }

    struct Rng(u64);
    impl Rng {
        fn f(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn same<T: PartialEq + std::fmt::Debug>(a: &[T], b: &[T], what: &str) {
        if let Some(k) = (0..a.len().min(b.len())).find(|&k| a[k] != b[k]) {
            panic!("{what}: first difference at {k}: {:?} != {:?}", a[k], b[k]);
        }
        assert_eq!(a.len(), b.len(), "{what}: lengths");
    }

    fn assert_same(a: &NeighList, b: &NeighList, what: &str) {
        same(&a.offsets, &b.offsets, &format!("{what}: offsets"));
        same(&a.j, &b.j, &format!("{what}: j"));
        same(&a.shift, &b.shift, &format!("{what}: shift"));
        assert_eq!(a.shift_vec, b.shift_vec, "{what}: shift_vec");
        same(&a.pi, &b.pi, &format!("{what}: pi"));
        same(&a.jpairs_off, &b.jpairs_off, &format!("{what}: jpairs_off"));
        same(&a.jpairs, &b.jpairs, &format!("{what}: jpairs"));
        let (ha, hb) = (a.history.as_ref().unwrap(), b.history.as_ref().unwrap());
        same(ha, hb, &format!("{what}: history"));
        same(&a.tag_hold, &b.tag_hold, &format!("{what}: tag_hold"));
    }

    /// Builds with both implementations, then moves the atoms (staying in order: the fast
    /// history path), then reverses their order (the search by ids), comparing every time.
    fn compare(what: &str, d: &Domain, pos: &[[f64; 3]], rad: &[f64], tags: &[i64], skin: f64) {
        let mut a = Atoms::default();
        for (k, p) in pos.iter().enumerate() {
            a.push(NewAtom {
                tag: tags[k],
                type_: 1,
                x: V3::new(p[0], p[1], p[2]),
                v: V3::zeros(),
                omega: V3::zeros(),
                radius: rad[k],
                rmass: 1.0,
                image: [0; 3],
            });
        }
        let mut new = NeighList::default();
        let mut old = NeighList::default();
        let mut rng = Rng(99);
        for step in 0..4 {
            new.build(&a, d, skin, true, &[]).unwrap();
            reference_build(&mut old, &a, d, skin, true).unwrap();
            assert_same(&new, &old, &format!("{what}, step {step}"));
            assert!(!new.j.is_empty(), "{what}: no pairs");
            if step > 0 && what != "repeated ids" {
                let h = new.history.as_ref().unwrap();
                assert!(h.iter().any(|v| v[0] != 0.0), "{what}: no history carried");
            }
            // a history value per pair, the same in both lists
            for nl in [&mut new, &mut old] {
                let h = nl.history.as_mut().unwrap();
                for (k, v) in h.iter_mut().enumerate() {
                    if k % 3 != 0 {
                        *v = [k as f64 + 1.0, step as f64, -(k as f64)];
                    }
                }
            }
            if step == 2 {
                let perm: Vec<usize> = (0..a.len()).rev().collect();
                a.permute(&perm);
            } else {
                for x in a.x.iter_mut() {
                    for c in 0..3 {
                        x[c] += 0.1 * skin * (rng.f() - 0.5);
                    }
                }
            }
        }
    }

    /// name, box lo and hi, boundary, number of atoms, radius range
    type Case = (
        &'static str,
        [f64; 3],
        [f64; 3],
        Boundary,
        usize,
        (f64, f64),
    );

    fn run_cases() {
        let p = Bound::Periodic;
        let f = Bound::Fixed;
        let m = Bound::ShrinkMin;
        let skin = 0.2;
        let mut rng = Rng(7);
        // (name, lo, hi, boundary, number of atoms, radius range)
        let cases: Vec<Case> = vec![
            (
                "periodic cube",
                [-3.0; 3],
                [3.0; 3],
                [[p; 2]; 3],
                400,
                (0.5, 0.5),
            ),
            (
                "p p f",
                [0.0; 3],
                [6.0, 5.0, 7.0],
                [[p; 2], [p; 2], [f; 2]],
                500,
                (0.2, 0.6),
            ),
            (
                "f f m",
                [0.0; 3],
                [5.0, 6.0, 4.0],
                [[f; 2], [f; 2], [f, m]],
                400,
                (0.3, 0.5),
            ),
            // 1.2 cutoff: exactly 2 and 3 bins per periodic length
            (
                "2 bins",
                [0.0; 3],
                [2.4, 2.4, 6.0],
                [[p; 2], [p; 2], [f; 2]],
                60,
                (0.5, 0.5),
            ),
            (
                "3 bins",
                [0.0; 3],
                [3.6, 3.6, 3.6],
                [[p; 2]; 3],
                120,
                (0.5, 0.5),
            ),
            (
                "2 and 3 bins",
                [0.0; 3],
                [2.4, 3.6, 4.0],
                [[p; 2], [p; 2], [f; 2]],
                90,
                (0.5, 0.5),
            ),
            (
                "tall pour",
                [-10.0, -10.0, -0.5],
                [10.0, 10.0, 200.0],
                [[p; 2], [p; 2], [f, m]],
                3000,
                (0.5, 0.5),
            ),
            (
                "mixed radii, threads",
                [0.0; 3],
                [12.0, 12.0, 12.0],
                [[p; 2], [f; 2], [p; 2]],
                3000,
                (0.1, 0.6),
            ),
        ];
        for (name, lo, hi, b, natoms, (r0, r1)) in cases {
            let d = Domain::new(lo, hi, b);
            let prd = d.prd();
            let mut pos = Vec::new();
            let mut rad = Vec::new();
            for k in 0..natoms {
                let mut x = [0.0; 3];
                for c in 0..3 {
                    let mut t = rng.f();
                    if name == "tall pour" && c == 2 {
                        // two dense slabs, the rest empty
                        t = if k % 2 == 0 { 0.02 * t } else { 0.75 + 0.2 * t };
                    }
                    x[c] = lo[c] + prd[c] * t;
                }
                // every tenth atom on a bin face (or a box face) in some dimension
                if k % 10 == 0 {
                    let c = k / 10 % 3;
                    let nbin = ((prd[c] / (2.0 * r1 + skin)).floor()).max(1.0);
                    let q = (rng.f() * (nbin + 1.0)).floor();
                    x[c] = lo[c] + q * prd[c] / nbin;
                }
                pos.push(x);
                rad.push(r0 + (r1 - r0) * rng.f());
            }
            rad[0] = r1;
            let tags: Vec<i64> = (0..natoms as i64).map(|t| 3 * t + 5).collect();
            compare(name, &d, &pos, &rad, &tags, skin);
            if name == "periodic cube" {
                // atoms out of the periodic box (the image found per pair), repeated ids
                let mut out = pos.clone();
                for x in out.iter_mut().step_by(7) {
                    x[0] += 0.3 * prd[0];
                }
                compare("out of the box", &d, &out, &rad, &tags, skin);
                let same = vec![0i64; natoms];
                compare("repeated ids", &d, &pos, &rad, &same, skin);
            }
        }
    }

    #[test]
    fn build_equals_the_reference_build() {
        run_cases();
        // and with the rows and the history carry split over threads
        rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
            .install(run_cases);
    }
}
