//! `compute ID group chunk/atom bin/1d dim origin delta [keywords]` (and `bin/2d`, `bin/3d` with
//! two or three `dim origin delta` triples) and `chunk/atom type` (doc
//! `compute_chunk_atom.rst`, LAMMPS `ComputeChunkAtom`): the chunk of each atom, 1..N, or 0 for
//! an atom in no chunk. The report's layers are `bin/1d z lower 1.0`: slabs along z whose
//! averages `fix ave/chunk` writes.
//!
//! Bins (`setup_xyz_bins`): from the origin (lower, center, upper or a coordinate) edges every
//! `delta` cover the box (or the `bound` range) along `dim`; the last bin may stick out. An atom
//! takes bin floor((x - offset)/delta), its coordinate wrapped once into a periodic box. With
//! `discard mixed` (the default for bins) an atom below the first bin is put in it when the low
//! bound is the box edge and dropped when it is a given coordinate; an atom beyond the last bin is
//! dropped (LAMMPS's test of the upper flag is always true there). `units lattice` (LAMMPS's
//! default) scales delta, a numeric origin and bounds by the lattice spacing (1 without a lattice).
//! With two or three dimensions each is binned so (`atom2bin2d`, `atom2bin3d`), and the chunk is
//! i1 n2 n3 + i2 n3 + i3 + 1: the first dimension given varies slowest.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "chunk/atom",
        status: Status::Partial,
        summary: "per-atom chunk index (bins along one, two or three of x, y, z: layers, maps, bricks; spherical or cylindrical shells; or the atom type) for fix ave/chunk; the number of chunks as a global scalar",
        usage: "compute ID group chunk/atom bin/1d|bin/2d|bin/3d|bin/sphere|bin/cylinder|type args [units box|lattice] [bound dim lo hi] [discard mixed|yes|no] [nchunk once|every] [pbc yes|no]",
        notes: "`bin/1d dim lower|center|upper|coord delta`, and `bin/2d`, `bin/3d` with two or \
        three such triples (the first dimension varies slowest; Coord1..Coord3 in fix \
        ave/chunk), with `units box|lattice` (default lattice, as LAMMPS), `bound` per \
        dimension, `discard mixed|yes|no`, `nchunk once|every`; `type`: reference/lammps/analysis \
        (layers, slabs, an x-z map, bricks), identical. `bin/sphere x y z rmin rmax n` and \
        `bin/cylinder dim origin delta c1 c2 rmin rmax n` (shells, times layers along the axis; \
        `pbc yes`; each shell's own volume for densities; with units lattice LAMMPS scales a \
        cylinder's axis bins but not its axis position and radii, and sable says so): \
        reference/lammps/chunk_shells, identical. molecule, compress, region, limit, units \
        reduced not yet",
    },
    create,
};

fn create(_sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    Ok(Box::new(ChunkAtom::parse(c.args)?))
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Origin {
    Lower,
    Center,
    Upper,
    Coord(f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Discard {
    Mixed,
    Yes,
    No,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    Lattice,
    Box,
}

/// One `dim origin delta` triple of a bin style.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BinSpec {
    pub dim: usize,
    pub origin: Origin,
    pub delta: f64,
}

/// The radial part of `bin/sphere` and `bin/cylinder`: centre (x y z; a cylinder uses the two
/// coordinates across its axis), radii from `rmin` to `rmax` in `n` shells, `pbc yes` for the
/// distance by minimum image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radial {
    pub c: [f64; 3],
    pub rmin: f64,
    pub rmax: f64,
    pub n: usize,
}

impl Radial {
    /// Inner and outer radius of shell `i` (LAMMPS: the last one ends at rmax exactly).
    fn shell(&self, i: usize) -> (f64, f64) {
        let w = self.rmax - self.rmin;
        let rlo = self.rmin + i as f64 * w / self.n as f64;
        let mut rhi = self.rmin + (i + 1) as f64 * w / self.n as f64;
        if i == self.n - 1 {
            rhi = self.rmax;
        }
        (rlo, rhi)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    /// `bin/1d`, `bin/2d`, `bin/3d`: one triple per dimension, in the order given
    Bin(Vec<BinSpec>),
    /// `bin/sphere xorig yorig zorig rmin rmax nsbin`: spherical shells
    Sphere(Radial),
    /// `bin/cylinder dim origin delta c1 c2 rmin rmax ncbin`: layers along the axis times
    /// cylindrical shells (chunk = radial bin x axial count + axial bin + 1)
    Cylinder(BinSpec, Radial),
    Type,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ChunkAtom {
    pub style: Style,
    pub units: Units,
    /// `bound dim lo hi` for x, y, z: None = the box edge
    pub bound: [(Option<f64>, Option<f64>); 3],
    pub discard: Discard,
    /// `pbc yes`: distances to a sphere's centre or a cylinder's axis by minimum image
    pub pbc: bool,
    /// `nchunk once` given: the bins are laid out once, at the first use
    pub nchunk_once: bool,
    /// the bins of `nchunk once`, after the first use
    pub frozen: Option<Bins>,
}

/// Bins along one dimension, in box units.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub dim: usize,
    pub offset: f64,
    pub delta: f64,
    pub nbins: usize,
    /// whether the low bound is a given coordinate (an atom below it is dropped)
    pub low_given: bool,
}

/// The bins of a bin style: one [`Layer`] per dimension, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Bins {
    pub layers: Vec<Layer>,
    /// the box volume times delta / box length for each dimension: the same for every bin, a
    /// partial last one too
    pub volume: f64,
}

impl Bins {
    pub(crate) fn nchunk(&self) -> usize {
        self.layers.iter().map(|l| l.nbins).product()
    }
}

/// What `fix ave/chunk` needs besides the chunk of each atom.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Layout {
    pub nchunk: usize,
    /// the centre of each bin (Coord1, Coord2, Coord3: `ncoord` per chunk, chunk-major), None for
    /// styles without coordinates
    pub coord: Option<Vec<f64>>,
    pub ncoord: usize,
    /// the volume of a bin (for density/number and density/mass)
    pub volume: Option<f64>,
    /// the volume of each chunk when they differ (spherical and cylindrical shells)
    pub volumes: Option<Vec<f64>>,
    /// the bins (bin styles)
    pub bins: Option<Bins>,
}

fn lattice_scale(sim: &dyn Pointers, units: Units, dim: usize) -> f64 {
    match units {
        Units::Lattice => sim.lattice().spacing[dim],
        Units::Box => 1.0,
    }
}

impl ChunkAtom {
    pub fn parse(s: &Args) -> Result<ChunkAtom> {
        let styles = ["bin/1d", "bin/2d", "bin/3d", "type"];
        let style_word = s.word(0, "a chunk style: bin/1d, bin/2d, bin/3d or type")?;
        let (style, mut k) = match style_word {
            "bin/1d" | "bin/2d" | "bin/3d" => {
                let ndim = (style_word.as_bytes()[4] - b'0') as usize;
                let mut specs: Vec<BinSpec> = Vec::with_capacity(ndim);
                for j in 0..ndim {
                    let k0 = 1 + 3 * j;
                    let w = s.choice(k0, "a dimension", &["x", "y", "z"])?;
                    let dim = (w.as_bytes()[0] - b'x') as usize;
                    if specs.iter().any(|b| b.dim == dim) {
                        return Err(Diag::new(
                            "a dimension is binned twice (LAMMPS: Cannot use compute chunk/atom bin/2d or bin/3d with repeated dimensions)",
                        )
                        .word(w));
                    }
                    let what = "an origin: lower, center, upper or a coordinate";
                    let origin = match s.word(k0 + 1, what)? {
                        "lower" => Origin::Lower,
                        "center" => Origin::Center,
                        "upper" => Origin::Upper,
                        _ => Origin::Coord(s.f64(k0 + 1, what)?),
                    };
                    let delta = s.positive(k0 + 2, "the bin width delta")?;
                    specs.push(BinSpec { dim, origin, delta });
                }
                (Style::Bin(specs), 1 + 3 * ndim)
            }
            "bin/sphere" => {
                let mut c = [0.0; 3];
                for (k, v) in c.iter_mut().enumerate() {
                    *v = s.f64(1 + k, "the sphere's centre x y z")?;
                }
                let r = radial(s, 4, c)?;
                (Style::Sphere(r), 7)
            }
            "bin/cylinder" => {
                let w = s.choice(1, "the cylinder axis", &["x", "y", "z"])?;
                let dim = (w.as_bytes()[0] - b'x') as usize;
                let what = "an origin: lower, center, upper or a coordinate";
                let origin = match s.word(2, what)? {
                    "lower" => Origin::Lower,
                    "center" => Origin::Center,
                    "upper" => Origin::Upper,
                    _ => Origin::Coord(s.f64(2, what)?),
                };
                let delta = s.positive(3, "the bin width delta along the axis")?;
                let (a, b) = crate::domain::Shape::across(dim);
                let mut c = [0.0; 3];
                c[a] = s.f64(4, "the axis position c1")?;
                c[b] = s.f64(5, "the axis position c2")?;
                let r = radial(s, 6, c)?;
                (Style::Cylinder(BinSpec { dim, origin, delta }, r), 9)
            }
            "type" => (Style::Type, 1),
            "molecule" => {
                return Err(Diag::new(
                    "sable has no molecules: chunk/atom molecule needs a molecular atom style",
                )
                .word(style_word))
            }
            _ if style_word.starts_with("c_")
                || style_word.starts_with("f_")
                || style_word.starts_with("v_") =>
            {
                return Err(Diag::new(
                    "sable does not support chunk IDs from computes, fixes or variables yet",
                )
                .word(style_word))
            }
            _ => return Err(s.unknown_keyword(0, &styles)),
        };
        let mut c = ChunkAtom {
            style,
            units: Units::Lattice,
            bound: [(None, None); 3],
            pbc: false,
            discard: Discard::Mixed,
            nchunk_once: false,
            frozen: None,
        };
        if c.style == Style::Type {
            c.discard = Discard::Yes;
        }
        let keywords = [
            "units", "bound", "discard", "nchunk", "compress", "ids", "limit", "region", "pbc",
        ];
        while k < s.len() {
            match s.word(k, "a keyword")? {
                "units" => {
                    c.units = match s.choice(k + 1, "units", &["lattice", "box", "reduced"])? {
                        "lattice" => Units::Lattice,
                        "box" => Units::Box,
                        _ => {
                            return Err(Diag::new(
                                "sable does not support chunk/atom units reduced yet (use box or lattice)",
                            )
                            .word("reduced"))
                        }
                    };
                    k += 2;
                }
                "bound" => {
                    let dims: Vec<usize> = match &c.style {
                        Style::Bin(specs) => specs.iter().map(|b| b.dim).collect(),
                        Style::Cylinder(b, _) => vec![b.dim],
                        _ => {
                            return Err(Diag::new(
                                "bound applies to the styles with layers (bin/1d, bin/2d, bin/3d, bin/cylinder)",
                            )
                            .word("bound"))
                        }
                    };
                    let d = s.choice(k + 1, "a dimension", &["x", "y", "z"])?;
                    let dim = (d.as_bytes()[0] - b'x') as usize;
                    if !dims.contains(&dim) {
                        return Err(Diag::new(
                            "the bound dimension is not one of the binned dimensions (it would have no effect)",
                        )
                        .word(d));
                    }
                    let lo = match s.word(k + 2, "a low bound: lower or a coordinate")? {
                        "lower" => None,
                        _ => Some(s.f64(k + 2, "a low bound: lower or a coordinate")?),
                    };
                    let hi = match s.word(k + 3, "a high bound: upper or a coordinate")? {
                        "upper" => None,
                        _ => Some(s.f64(k + 3, "a high bound: upper or a coordinate")?),
                    };
                    c.bound[dim] = (lo, hi);
                    k += 4;
                }
                "discard" => {
                    c.discard = match s.choice(k + 1, "discard", &["mixed", "yes", "no"])? {
                        "mixed" => {
                            if c.style == Style::Type {
                                return Err(Diag::new(
                                    "discard mixed needs a bin style (LAMMPS: Compute chunk/atom without bins cannot use discard mixed)",
                                )
                                .word("mixed"));
                            }
                            Discard::Mixed
                        }
                        "yes" => Discard::Yes,
                        _ => Discard::No,
                    };
                    k += 2;
                }
                "nchunk" => {
                    c.nchunk_once = s.choice(k + 1, "nchunk", &["once", "every"])? == "once";
                    k += 2;
                }
                "pbc" => {
                    c.pbc = s.yes_no(k + 1, "pbc")?;
                    k += 2;
                }
                "compress" => {
                    if s.yes_no(k + 1, s.w[k].text.as_str())? {
                        return Err(Diag::new(format!(
                            "sable does not support chunk/atom {} yes yet",
                            s.w[k].text
                        ))
                        .word(s.w[k].text.clone()));
                    }
                    k += 2;
                }
                "ids" => {
                    if s.choice(k + 1, "ids", &["once", "nfreq", "every"])? != "every" {
                        return Err(Diag::new(
                            "sable does not support chunk/atom ids once|nfreq yet (chunks are assigned at every use)",
                        )
                        .word(s.w[k + 1].text.clone()));
                    }
                    k += 2;
                }
                "limit" | "region" => {
                    return Err(Diag::new(format!(
                        "sable does not support chunk/atom {} yet",
                        s.w[k].text
                    ))
                    .word(s.w[k].text.clone()))
                }
                _ => return Err(s.unknown_keyword(k, &keywords)),
            }
        }
        Ok(c)
    }
}

/// The radii of `bin/sphere` and `bin/cylinder` from word `k`: rmin rmax n (LAMMPS: rmin >= 0,
/// rmin < rmax, n >= 1).
fn radial(s: &Args, k: usize, c: [f64; 3]) -> Result<Radial> {
    let rmin = s.non_negative(k, "the inner radius rmin")?;
    let rmax = s.f64(k + 1, "the outer radius rmax")?;
    if rmax.is_nan() || rmax <= rmin {
        return Err(
            Diag::new("expected rmax > rmin (LAMMPS: Illegal compute chunk/atom command)")
                .word(s.w[k + 1].text.clone()),
        );
    }
    let n = s.int_range(k + 2, 1, 10_000_000, "the number of shells (1 or more)")? as usize;
    Ok(Radial { c, rmin, rmax, n })
}

/// The shell of radius `r` (LAMMPS: discard mixed and no clamp it into the shells, yes drops
/// it outside).
fn radial_bin(r: f64, rad: &Radial, inv: f64, discard: Discard) -> Option<usize> {
    let mut bin = ((r - rad.rmin) * inv) as i64;
    if r < rad.rmin {
        bin -= 1;
    }
    let last = rad.n as i64 - 1;
    match discard {
        Discard::Mixed | Discard::No => Some(bin.clamp(0, last) as usize),
        Discard::Yes => (0..=last).contains(&bin).then_some(bin as usize),
    }
}

/// `ComputeChunkAtom::setup_xyz_bins`: the layers of every binned dimension and the volume of a
/// bin.
fn setup_bins(sim: &dyn Pointers, c: &ChunkAtom) -> Result<Bins> {
    let specs = match &c.style {
        Style::Bin(specs) => specs.clone(),
        Style::Cylinder(b, _) => vec![*b],
        _ => unreachable!("bins of a bin style"),
    };
    let d = sim.sys().domain()?;
    let mut volume = d.volume();
    let mut layers = Vec::with_capacity(specs.len());
    for b in &specs {
        let l = setup_layer(sim, c, b)?;
        volume *= l.delta / d.prd()[l.dim];
        layers.push(l);
    }
    let total = layers.iter().map(|l| l.nbins as f64).product::<f64>();
    const MAX_CHUNKS: f64 = 1.0e7;
    if total > MAX_CHUNKS {
        return Err(Diag::new(format!(
            "{total:e} bins in all: more than sable allows ({MAX_CHUNKS:e}); check the widths and the units (lattice by default)"
        )));
    }
    Ok(Bins { layers, volume })
}

/// The bins along one dimension (the per-dimension part of `setup_xyz_bins`).
fn setup_layer(sim: &dyn Pointers, c: &ChunkAtom, b: &BinSpec) -> Result<Layer> {
    let BinSpec { dim, origin, delta } = *b;
    let d = sim.sys().domain()?;
    let scale = lattice_scale(sim, c.units, dim);
    let (boxlo, boxhi) = (d.boxlo[dim], d.boxhi[dim]);
    let delta = delta * scale;
    let lo = c.bound[dim].0.map_or(boxlo, |v| v * scale);
    let hi = c.bound[dim].1.map_or(boxhi, |v| v * scale);
    let inv = 1.0 / delta;
    let org = match origin {
        Origin::Lower => lo,
        Origin::Upper => hi,
        Origin::Center => 0.5 * (lo + hi),
        Origin::Coord(v) => v * scale,
    };
    // the first edge at or below lo, the last at or above hi, on the grid through the origin
    let binlo = if org < lo {
        let n = ((lo - org) * inv) as i64;
        org + n as f64 * delta
    } else {
        let n = ((org - lo) * inv) as i64;
        let mut l = org - n as f64 * delta;
        if l > lo {
            l -= delta;
        }
        l
    };
    let binhi = if org >= hi {
        let n = ((org - hi) * inv) as i64;
        org - n as f64 * delta
    } else {
        let n = ((hi - org) * inv) as i64;
        let mut h = org + n as f64 * delta;
        if h < hi {
            h += delta;
        }
        h
    };
    if binlo > binhi {
        return Err(Diag::new(
            "invalid bin bounds: the low bound is above the high bound (LAMMPS: Invalid bin bounds in compute chunk/atom)",
        ));
    }
    let nbins = ((binhi - binlo) * inv + 0.5).floor();
    // a bin count that would not fit in memory is a mistake in delta or the units
    const MAX_BINS: f64 = 1.0e7;
    if nbins.is_nan() || nbins > MAX_BINS {
        return Err(Diag::new(format!(
            "{} bins of width {delta} along the box: more than sable allows ({MAX_BINS:e}); check delta and the units (lattice by default)",
            if nbins.is_finite() { format!("{nbins:e}") } else { "too many".into() }
        )));
    }
    let nbins = nbins as usize;
    Ok(Layer {
        dim,
        offset: binlo,
        delta,
        nbins,
        low_given: c.bound[dim].0.is_some(),
    })
}

/// The chunk of every atom (0: none) and the layout, for chunk/atom `c` of group `bit`. The
/// bins of `nchunk once` are kept in `c` after the first call.
pub(crate) fn assign(
    sim: &mut dyn Pointers,
    bit: u32,
    c: &mut ChunkAtom,
) -> Result<(Vec<usize>, Layout)> {
    assign_in(sim, bit, c, None)
}

/// The bins to assign into: those given (a window's first sample), those kept by `nchunk once`,
/// or new ones; the first ones laid out are kept in `c` under `nchunk once`.
fn layout_bins(sim: &dyn Pointers, c: &mut ChunkAtom, given: Option<&Bins>) -> Result<Bins> {
    let bins = match (given, &c.frozen) {
        (Some(b), _) | (None, Some(b)) => b.clone(),
        (None, None) => setup_bins(sim, c)?,
    };
    if c.nchunk_once && c.frozen.is_none() {
        c.frozen = Some(bins.clone());
    }
    Ok(bins)
}

/// The chunks of chunk/atom compute `id` now, into the bins given (`fix ave/chunk` keeps the
/// bins of a window's first sample), for the commands that read chunks.
pub(crate) fn assign_of(
    sim: &mut dyn Pointers,
    id: &str,
    given: Option<&Bins>,
) -> Result<(Vec<usize>, Layout)> {
    super::with_compute(sim, id, |st, sim, c| {
        let ch = st
            .as_any_mut()
            .downcast_mut::<ChunkAtom>()
            .ok_or_else(|| Diag::new("this compute is not a chunk/atom compute").word(id))?;
        assign_in(sim, c.groupbit, ch, given)
    })
}

/// [`assign`] into given bins (`fix ave/chunk` keeps the bins of a window's first sample).
pub(crate) fn assign_in(
    sim: &mut dyn Pointers,
    bit: u32,
    c: &mut ChunkAtom,
    given: Option<&Bins>,
) -> Result<(Vec<usize>, Layout)> {
    let a = &sim.sys().atoms;
    let n = a.len();
    let mut ids = vec![0usize; n];
    match c.style {
        Style::Type => {
            for i in 0..n {
                if a.mask[i] & bit != 0 {
                    ids[i] = a.type_[i] as usize;
                }
            }
            let layout = Layout {
                nchunk: sim.ntypes(),
                coord: None,
                ncoord: 0,
                volume: None,
                volumes: None,
                bins: None,
            };
            Ok((ids, layout))
        }
        Style::Bin(_) => {
            let bins = layout_bins(sim, c, given)?;
            let a = &sim.sys().atoms;
            let d = sim.sys().domain()?;
            'atoms: for i in 0..n {
                if a.mask[i] & bit == 0 {
                    continue;
                }
                let mut chunk = 0usize;
                for l in &bins.layers {
                    let k = l.dim;
                    let mut x = a.x[i][k];
                    if d.periodic(k) {
                        let prd = d.prd()[k];
                        if x < d.boxlo[k] {
                            x += prd;
                        }
                        if x >= d.boxhi[k] {
                            x -= prd;
                        }
                    }
                    let mut ibin = ((x - l.offset) * (1.0 / l.delta)) as i64;
                    if x < l.offset {
                        ibin -= 1;
                    }
                    let last = l.nbins as i64 - 1;
                    let ibin = match c.discard {
                        Discard::Mixed => {
                            if ibin < 0 && !l.low_given {
                                0
                            } else if ibin < 0 || ibin > last {
                                continue 'atoms;
                            } else {
                                ibin
                            }
                        }
                        Discard::No => ibin.clamp(0, last.max(0)),
                        Discard::Yes => {
                            if ibin < 0 || ibin > last {
                                continue 'atoms;
                            }
                            ibin
                        }
                    };
                    chunk = chunk * l.nbins + ibin as usize;
                }
                ids[i] = chunk + 1;
            }
            // the centres, the first dimension varying slowest (setup_xyz_bins)
            let nchunk = bins.nchunk();
            let ncoord = bins.layers.len();
            let mut coord = Vec::with_capacity(nchunk * ncoord);
            for m in 0..nchunk {
                let mut rest = m;
                let mut c = vec![0.0; ncoord];
                for (j, l) in bins.layers.iter().enumerate().rev() {
                    let i = rest % l.nbins.max(1);
                    rest /= l.nbins.max(1);
                    c[j] = l.offset + (i as f64 + 0.5) * l.delta;
                }
                coord.extend(c);
            }
            let layout = Layout {
                nchunk,
                coord: Some(coord),
                ncoord,
                volume: Some(bins.volume),
                volumes: None,
                bins: Some(bins),
            };
            Ok((ids, layout))
        }
        Style::Sphere(r0) => {
            // units lattice: the centre by each dimension's spacing, the radii by x's
            let sc = [0, 1, 2].map(|k| lattice_scale(sim, c.units, k));
            let r = Radial {
                c: [r0.c[0] * sc[0], r0.c[1] * sc[1], r0.c[2] * sc[2]],
                rmin: r0.rmin * sc[0],
                rmax: r0.rmax * sc[0],
                n: r0.n,
            };
            let d = sim.sys().domain()?;
            let (prd, half) = (d.prd(), d.prd() * 0.5);
            let inv = r.n as f64 / (r.rmax - r.rmin);
            for i in 0..n {
                if a.mask[i] & bit == 0 {
                    continue;
                }
                // LAMMPS's atom2binsphere remaps y and z on x's tests (its code compares
                // xremap for all three): kept, so that the shells hold LAMMPS's atoms
                let x = a.x[i];
                let mut p = [x.x, x.y, x.z];
                for k in 0..3 {
                    if d.periodic(k) {
                        if x.x < d.boxlo[k] {
                            p[k] += prd[k];
                        }
                        if x.x >= d.boxhi[k] {
                            p[k] -= prd[k];
                        }
                    }
                }
                let mut del = [p[0] - r.c[0], p[1] - r.c[1], p[2] - r.c[2]];
                if c.pbc {
                    for k in 0..3 {
                        if d.periodic(k) && del[k].abs() > half[k] {
                            del[k] += if del[k] < 0.0 { prd[k] } else { -prd[k] };
                        }
                    }
                }
                let rr = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
                let Some(bin) = radial_bin(rr, &r, inv, c.discard) else {
                    continue;
                };
                ids[i] = bin + 1;
            }
            let coord = (0..r.n)
                .map(|m| {
                    let (lo, hi) = r.shell(m);
                    0.5 * (lo + hi)
                })
                .collect();
            let volumes = (0..r.n)
                .map(|m| {
                    let (lo, hi) = r.shell(m);
                    let f = 4.0 / 3.0 * std::f64::consts::PI;
                    f * hi * hi * hi - f * lo * lo * lo
                })
                .collect();
            let layout = Layout {
                nchunk: r.n,
                coord: Some(coord),
                ncoord: 1,
                volume: None,
                volumes: Some(volumes),
                bins: None,
            };
            Ok((ids, layout))
        }
        Style::Cylinder(b, r) => {
            // the layers along the axis first (atom2bin1d), then the shells around it. With
            // units lattice LAMMPS 22 Jul 2025 scales the axis bins but not the axis position
            // and radii (its constructor's branch for them is never reached): the same here
            let (a1, a2) = crate::domain::Shape::across(b.dim);
            if c.units == Units::Lattice
                && (lattice_scale(sim, c.units, a1) != 1.0
                    || lattice_scale(sim, c.units, a2) != 1.0)
            {
                sim.note_once(
                    "chunk/atom bin/cylinder with units lattice: the axis position and radii are read in box units, as LAMMPS 22 Jul 2025 reads them (only the bins along the axis are scaled by the lattice)",
                );
            }
            let bins = layout_bins(sim, c, given)?;
            let mut one_d = ChunkAtom {
                style: Style::Bin(vec![b]),
                ..c.clone()
            };
            let (axial, _) = assign_in(sim, bit, &mut one_d, Some(&bins))?;
            let a = &sim.sys().atoms;
            let d = sim.sys().domain()?;
            let (prd, half) = (d.prd(), d.prd() * 0.5);
            let (c1, c2) = crate::domain::Shape::across(b.dim);
            let ncplane = bins.nchunk();
            let inv = r.n as f64 / (r.rmax - r.rmin);
            for i in 0..n {
                if axial[i] == 0 {
                    continue;
                }
                let kbin = axial[i] - 1;
                let mut dd = [0.0; 2];
                for (j, k) in [c1, c2].into_iter().enumerate() {
                    let mut x = a.x[i][k];
                    if d.periodic(k) {
                        if x < d.boxlo[k] {
                            x += prd[k];
                        }
                        if x >= d.boxhi[k] {
                            x -= prd[k];
                        }
                    }
                    dd[j] = x - r.c[k];
                    if c.pbc && d.periodic(k) && dd[j].abs() > half[k] {
                        dd[j] += if dd[j] < 0.0 { prd[k] } else { -prd[k] };
                    }
                }
                let rr = (dd[0] * dd[0] + dd[1] * dd[1]).sqrt();
                let Some(rbin) = radial_bin(rr, &r, inv, c.discard) else {
                    continue;
                };
                ids[i] = rbin * ncplane + kbin + 1;
            }
            let l = &bins.layers[0];
            let slab = l.delta;
            let mut coord = Vec::with_capacity(2 * r.n * ncplane);
            let mut volumes = Vec::with_capacity(r.n * ncplane);
            for m in 0..r.n {
                let (lo, hi) = r.shell(m);
                let area = std::f64::consts::PI * hi * hi - std::f64::consts::PI * lo * lo;
                for j in 0..ncplane {
                    coord.push(0.5 * (lo + hi));
                    coord.push(l.offset + (j as f64 + 0.5) * l.delta);
                    volumes.push(area * slab);
                }
            }
            let layout = Layout {
                nchunk: r.n * ncplane,
                coord: Some(coord),
                ncoord: 2,
                volume: None,
                volumes: Some(volumes),
                bins: Some(bins),
            };
            Ok((ids, layout))
        }
    }
}

impl ChunkAtom {
    /// The coordinates `fix ave/chunk` writes per chunk (Coord1 ..): one per binned dimension,
    /// the radius of a shell, both for a cylinder's, none for `type`.
    pub(crate) fn ncoord(&self) -> usize {
        match &self.style {
            Style::Bin(specs) => specs.len(),
            Style::Sphere(_) => 1,
            Style::Cylinder(..) => 2,
            Style::Type => 0,
        }
    }
}

impl ComputeStyle for ChunkAtom {
    /// The per-atom chunk index, and the number of chunks as a scalar.
    fn shape(&self) -> Shape {
        Shape {
            peratom: Some(0),
            ..Shape::scalar(true)
        }
    }
    fn compute_scalar(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        Ok(assign(sim, c.groupbit, self)?.1.nchunk as f64)
    }
    fn compute_peratom(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        let (ids, _) = assign(sim, c.groupbit, self)?;
        Ok(ids.iter().map(|&k| k as f64).collect())
    }
}
