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

use crate::commands::args::Args;
use crate::error::{Diag, Result};
use crate::sim::Sim;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Origin {
    Lower,
    Center,
    Upper,
    Coord(f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discard {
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

#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    /// `bin/1d`, `bin/2d`, `bin/3d`: one triple per dimension, in the order given
    Bin(Vec<BinSpec>),
    Type,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ChunkAtom {
    pub style: Style,
    pub units: Units,
    /// `bound dim lo hi` for x, y, z: None = the box edge
    pub bound: [(Option<f64>, Option<f64>); 3],
    pub discard: Discard,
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
pub struct Bins {
    pub layers: Vec<Layer>,
    /// the box volume times delta / box length for each dimension: the same for every bin, a
    /// partial last one too
    pub volume: f64,
}

impl Bins {
    pub fn nchunk(&self) -> usize {
        self.layers.iter().map(|l| l.nbins).product()
    }
}

/// What `fix ave/chunk` needs besides the chunk of each atom.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub nchunk: usize,
    /// the centre of each bin (Coord1, Coord2, Coord3: `ncoord` per chunk, chunk-major), None for
    /// styles without coordinates
    pub coord: Option<Vec<f64>>,
    pub ncoord: usize,
    /// the volume of a bin (for density/number and density/mass)
    pub volume: Option<f64>,
    /// the bins (bin styles)
    pub bins: Option<Bins>,
}

fn lattice_scale(sim: &Sim, units: Units, dim: usize) -> f64 {
    match units {
        Units::Lattice => sim.lattice.spacing[dim],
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
            "type" => (Style::Type, 1),
            "bin/sphere" | "bin/cylinder" | "molecule" => {
                return Err(Diag::new(
                    "sable does not support this chunk style yet (bin/1d, bin/2d, bin/3d and type are done)",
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
                    let Style::Bin(specs) = &c.style else {
                        return Err(Diag::new("bound applies to bin styles only").word("bound"));
                    };
                    let d = s.choice(k + 1, "a dimension", &["x", "y", "z"])?;
                    let dim = (d.as_bytes()[0] - b'x') as usize;
                    if !specs.iter().any(|b| b.dim == dim) {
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
                "compress" | "pbc" => {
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

/// `ComputeChunkAtom::setup_xyz_bins`: the layers of every binned dimension and the volume of a
/// bin.
fn setup_bins(sim: &Sim, c: &ChunkAtom) -> Result<Bins> {
    let Style::Bin(specs) = &c.style else {
        unreachable!("bins of a bin style")
    };
    let d = sim.domain()?;
    let mut volume = d.volume();
    let mut layers = Vec::with_capacity(specs.len());
    for b in specs {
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
fn setup_layer(sim: &Sim, c: &ChunkAtom, b: &BinSpec) -> Result<Layer> {
    let BinSpec { dim, origin, delta } = *b;
    let d = sim.domain()?;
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

/// The chunk of every atom (0: none) and the layout, for compute `id` of group `bit`. The bins
/// of `nchunk once` are kept in the compute after the first call.
pub fn assign(sim: &mut Sim, id: &str, bit: u32, c: &ChunkAtom) -> Result<(Vec<usize>, Layout)> {
    assign_in(sim, id, bit, c, None)
}

/// [`assign`] into given bins (`fix ave/chunk` keeps the bins of a window's first sample).
pub fn assign_in(
    sim: &mut Sim,
    id: &str,
    bit: u32,
    c: &ChunkAtom,
    given: Option<&Bins>,
) -> Result<(Vec<usize>, Layout)> {
    let a = &sim.atoms;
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
                nchunk: sim.ntypes,
                coord: None,
                ncoord: 0,
                volume: None,
                bins: None,
            };
            Ok((ids, layout))
        }
        Style::Bin(_) => {
            let bins = match (given, &c.frozen) {
                (Some(b), _) | (None, Some(b)) => b.clone(),
                (None, None) => setup_bins(sim, c)?,
            };
            if c.nchunk_once && c.frozen.is_none() {
                if let Some(super::ComputeKind::ChunkAtom(ch)) =
                    sim.computes.get_mut(id).map(|c| &mut c.kind)
                {
                    ch.frozen = Some(bins.clone());
                }
            }
            let a = &sim.atoms;
            let d = sim.domain()?;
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
                bins: Some(bins),
            };
            Ok((ids, layout))
        }
    }
}
