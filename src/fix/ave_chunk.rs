//! `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID value1 ... [norm all|sample|none]
//! [ave one|running|window M] [adof N] [cdof N] [file F] [format F] [title1..3 T]` (doc
//! `fix_ave_chunk.rst`, LAMMPS `FixAveChunk`): per-chunk averages of per-atom values, the chunks
//! of a `compute chunk/atom` (the report's layers along z).
//!
//! Values: `vx vy vz fx fy fz`, `density/number`, `density/mass`, `mass`, `temp`, `c_ID`,
//! `c_ID[i]`, `f_ID`, `f_ID[i]` of per-atom computes and fixes. With `norm all` (the default) a
//! value is the sum over the Nrepeat samples divided by the total count; densities are the sum
//! over the bin volume and Nrepeat; `temp` is sum m v^2 / ((Nrepeat cdof + adof count) kB).
//!
//! File (LAMMPS 2025's text): three header lines, then for each output `step nchunk total` and a
//! row per chunk `  index coord count values...` (`%d %g %g`, values in `format`, " %g").

use super::every::{Across, Every, Output};
use crate::compute::chunk_atom::ChunkAtom;
use crate::compute::eval::PerAtomRef;
use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::printf::c_format;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "ave/chunk",
        status: Status::Partial,
        summary: "per-chunk (layer) averages of per-atom values over a compute chunk/atom, to a file; norm all/sample/none, ave one/running/window",
        usage: "fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID vx ... density/number density/mass mass temp c_ID f_ID [norm all|sample|none] [ave ...] [adof N] [cdof N] [file F] [format F] [title1 T]",
        notes: "values `vx vy vz fx fy fz density/number density/mass mass temp c_ID c_ID[i] \
        c_ID[*] f_ID v_name` (atom-style); `norm all|sample|none`, `ave one|running|window M`, \
        `adof`, `cdof`, `file`, `append`, `overwrite` (with ave running), `format`, `title1..3`; \
        chunks laid out at each window's first sample; LAMMPS refuses two ave/chunk fixes that \
        use one chunk compute with different `ave` settings, sable lets each keep its own \
        windows; `bias` not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(AveChunk::parse(sim, f.args, f.id, f.group)?))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    V(usize),
    F(usize),
    DensityNumber,
    DensityMass,
    Mass,
    Temp,
    PerAtom(PerAtomRef),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) enum Norm {
    #[default]
    All,
    Sample,
    None,
}

#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct AveChunk {
    pub every: Every,
    pub chunk: String,
    pub values: Vec<Value>,
    pub names: Vec<String>,
    pub norm: Norm,
    /// `ave`, `file`, `format`, `title1..3`
    pub out: Output,
    pub adof: f64,
    pub cdof: f64,
    /// the window: chunk layout, per-chunk counts and value sums (chunk-major)
    pub window: Option<Window>,
    pub across: Across,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Window {
    pub layout: crate::compute::chunk_atom::Layout,
    pub count: Vec<f64>,
    pub sum: Vec<f64>,
}

pub(crate) const KEYWORDS: &[&str] = &[
    "norm",
    "ave",
    "adof",
    "cdof",
    "file",
    "format",
    "title1",
    "title2",
    "title3",
    "bias",
    "append",
    "overwrite",
];

impl AveChunk {
    pub fn parse(sim: &mut dyn Pointers, a: &Args, id: &str, group: &str) -> Result<AveChunk> {
        let every = Every::parse(a, sim.sys().step)?;
        let chunk = a.word(3, "the ID of a compute chunk/atom")?;
        match sim.computes().get(chunk) {
            Some(c) if c.as_style::<ChunkAtom>().is_some() => {}
            Some(_) => {
                return Err(Diag::new("this compute is not a chunk/atom compute").word(chunk))
            }
            None => {
                let mut d = Diag::new("no compute with this ID (expected a chunk/atom compute)")
                    .word(chunk);
                if let Some(h) =
                    crate::error::did_you_mean(chunk, sim.computes().keys().map(|s| s.as_str()))
                {
                    d = d.help(h);
                }
                return Err(d);
            }
        }
        let mut t = AveChunk {
            every,
            chunk: chunk.to_string(),
            adof: sim.dimension() as f64,
            ..Default::default()
        };
        let mut k = 4;
        while let Some(w) = a.get(k) {
            let v = match w {
                "vx" | "vy" | "vz" => Value::V((w.as_bytes()[1] - b'x') as usize),
                "fx" | "fy" | "fz" => Value::F((w.as_bytes()[1] - b'x') as usize),
                "density/number" => Value::DensityNumber,
                "density/mass" => Value::DensityMass,
                "mass" => Value::Mass,
                "temp" => Value::Temp,
                _ if w.starts_with("c_") || w.starts_with("f_") || w.starts_with("v_") => {
                    let refs = crate::compute::eval::parse_peratom_ref(sim, w)?;
                    let base = &w[..w.find('[').unwrap_or(w.len())];
                    let wild = w.ends_with("[*]");
                    for r in refs {
                        let name = match (&r, wild) {
                            (PerAtomRef::Compute(_, Some(i)) | PerAtomRef::Fix(_, Some(i)), true) => {
                                format!("{base}[{}]", i + 1)
                            }
                            _ => w.to_string(),
                        };
                        t.names.push(name);
                        t.values.push(Value::PerAtom(r));
                    }
                    k += 1;
                    continue;
                }
                "x" | "y" | "z" => {
                    return Err(Diag::new(
                        "fix ave/chunk has no x, y, z values (as LAMMPS): use c_ID of a compute property/atom",
                    )
                    .word(w))
                }
                _ => break,
            };
            t.values.push(v);
            t.names.push(w.to_string());
            k += 1;
        }
        if t.values.is_empty() {
            return Err(Diag::new(
                "expected values after the chunk compute: vx vy vz fx fy fz density/number density/mass mass temp c_ID f_ID",
            ));
        }
        while k < a.len() {
            if let Some(n) = t.out.keyword(a, k)? {
                k += n;
                continue;
            }
            match a.word(k, "a keyword")? {
                "norm" => {
                    t.norm = match a.choice(k + 1, "norm", &["all", "sample", "none"])? {
                        "all" => Norm::All,
                        "sample" => Norm::Sample,
                        _ => Norm::None,
                    };
                    k += 2;
                }
                "adof" => {
                    t.adof = a.non_negative(k + 1, "the degrees of freedom per atom")?;
                    k += 2;
                }
                "cdof" => {
                    t.cdof = a.non_negative(k + 1, "the degrees of freedom per chunk")?;
                    k += 2;
                }
                "bias" => {
                    return Err(
                        Diag::new("sable does not support fix ave/chunk bias yet").word("bias")
                    )
                }
                _ => {
                    let mut d = a.unknown_keyword(k, KEYWORDS);
                    d.message = format!(
                        "{} (or a value: vx vy vz fx fy fz density/number density/mass mass temp c_ID f_ID)",
                        d.message
                    );
                    return Err(d);
                }
            }
        }
        t.out.check("ave/chunk")?;
        if t.out.file.is_some() {
            let ncoord = sim
                .computes()
                .get(chunk)
                .and_then(|c| c.as_style::<ChunkAtom>())
                .map_or(0, ChunkAtom::ncoord);
            let coords: String = (1..=ncoord).map(|j| format!("Coord{j} ")).collect();
            let lines = [
                format!("# Chunk-averaged data for fix {id} and group {group}"),
                "# Timestep Number-of-chunks Total-count".to_string(),
                format!("# Chunk {coords}Ncount {}", t.names.join(" ")),
            ];
            let mut head = String::new();
            for (i, l) in lines.into_iter().enumerate() {
                head += &t.out.title(i, l);
                head.push('\n');
            }
            t.out.open(sim, &head, "fix ave/chunk")?;
        }
        Ok(t)
    }

    /// `FixAveChunk::end_of_step` (also called at run setup).
    fn sample(&mut self, sim: &mut dyn Pointers, groupbit: u32) -> Result<()> {
        let Some(s) = self.every.due(sim.sys().step, "ave/chunk")? else {
            return Ok(());
        };
        let cid = self.chunk.clone();
        match sim.computes().get(&cid) {
            Some(c) if c.as_style::<ChunkAtom>().is_some() => {}
            Some(_) => return Err(Diag::new("this compute is not a chunk/atom compute").word(cid)),
            None => {
                return Err(
                    Diag::new("the chunk/atom compute of fix ave/chunk was deleted").word(cid),
                )
            }
        }
        // the chunks are laid out at the window's first sample and kept through the window
        // (LAMMPS locks the chunk compute for the window)
        let fixed = if s.first {
            None
        } else {
            self.window.as_ref().and_then(|w| w.layout.bins.clone())
        };
        let (ids, layout) = crate::compute::chunk_atom::assign_of(sim, &cid, fixed.as_ref())?;
        let nv = self.values.len();
        if s.first || self.window.is_none() {
            self.window = Some(Window {
                count: vec![0.0; layout.nchunk],
                sum: vec![0.0; layout.nchunk * nv],
                layout: layout.clone(),
            });
        }
        // per-atom values read by this sample
        let mut columns: Vec<Option<Vec<f64>>> = Vec::with_capacity(nv);
        for v in &self.values {
            columns.push(match v {
                Value::PerAtom(r) => Some(crate::compute::eval::peratom_values(sim, r)?),
                _ => None,
            });
        }
        let w = self.window.as_mut().unwrap();
        let nchunk = w.count.len();
        let a = &sim.sys().atoms;
        let mut count = vec![0.0; nchunk];
        let mut sum = vec![0.0; nchunk * nv];
        for (i, &c) in ids.iter().enumerate() {
            if c == 0 || c > nchunk || a.mask[i] & groupbit == 0 {
                continue;
            }
            let m = c - 1;
            count[m] += 1.0;
            for (j, v) in self.values.iter().enumerate() {
                sum[m * nv + j] += match v {
                    Value::V(k) => a.v[i][*k],
                    Value::F(k) => a.f[i][*k],
                    Value::DensityNumber => 1.0,
                    Value::DensityMass | Value::Mass => a.rmass[i],
                    Value::Temp => a.rmass[i] * a.v[i].norm_squared(),
                    Value::PerAtom(_) => columns[j].as_ref().unwrap()[i],
                };
            }
        }
        let vols = w.layout.volumes.clone();
        let vscalar = w.layout.volume.unwrap_or(0.0);
        let volume_of = |m: usize| vols.as_ref().map_or(vscalar, |v| v[m]);
        let boltz = sim.units().boltz();
        match self.norm {
            Norm::Sample => {
                // each sample normalised, then the samples added
                for m in 0..nchunk {
                    if count[m] == 0.0 {
                        continue;
                    }
                    for (j, v) in self.values.iter().enumerate() {
                        let x = sum[m * nv + j];
                        w.sum[m * nv + j] += match v {
                            Value::DensityNumber | Value::DensityMass => x / volume_of(m),
                            Value::Temp => x / ((self.cdof + self.adof * count[m]) * boltz),
                            _ => x / count[m],
                        };
                    }
                    w.count[m] += count[m];
                }
            }
            _ => {
                for m in 0..nchunk {
                    w.count[m] += count[m];
                    for j in 0..nv {
                        w.sum[m * nv + j] += sum[m * nv + j];
                    }
                }
            }
        }
        if !s.last {
            return Ok(());
        }
        // the window's averages: per chunk, the count then the values
        let nrep = self.every.nrepeat as f64;
        let mut one = vec![0.0; nchunk * (nv + 1)];
        for m in 0..nchunk {
            let c = w.count[m];
            one[m * (nv + 1)] = c / nrep;
            for (j, v) in self.values.iter().enumerate() {
                let x = w.sum[m * nv + j];
                one[m * (nv + 1) + 1 + j] = match self.norm {
                    Norm::Sample => x / nrep,
                    Norm::None => match v {
                        Value::DensityNumber | Value::DensityMass => x / volume_of(m) / nrep,
                        Value::Temp if c > 0.0 => x / ((nrep * self.cdof + self.adof * c) * boltz),
                        _ => x / nrep,
                    },
                    Norm::All => {
                        if c == 0.0 {
                            0.0
                        } else {
                            match v {
                                Value::DensityNumber | Value::DensityMass => {
                                    x / volume_of(m) / nrep
                                }
                                Value::Temp => x / ((nrep * self.cdof + self.adof * c) * boltz),
                                _ => x / c,
                            }
                        }
                    }
                };
            }
        }
        let (out, sums) = self.across.add(self.out.ave, one);
        if self.out.file.is_some() {
            // LAMMPS's Total-count: the counts summed over the outputs averaged, not divided
            let total: f64 = (0..nchunk).map(|m| sums[m * (nv + 1)]).sum();
            let mut text = format!("{} {} {}\n", sim.sys().step, nchunk, total);
            for m in 0..nchunk {
                text += &format!("  {}", m + 1);
                if let Some(coord) = &w.layout.coord {
                    let nc = w.layout.ncoord;
                    for c in &coord[m * nc..(m + 1) * nc] {
                        text += &c_format(" %g", *c).unwrap_or_default();
                    }
                }
                text += &c_format(" %g", out[m * (nv + 1)]).unwrap_or_default();
                for j in 0..nv {
                    text += &c_format(&self.out.format, out[m * (nv + 1) + 1 + j])
                        .map_err(|e| Diag::new(e.message).word(self.out.format.clone()))?;
                }
                text.push('\n');
            }
            self.out.write(&text)?;
        }
        Ok(())
    }
}

impl FixStyle for AveChunk {
    fn setmask(&self) -> u32 {
        mask::END_OF_STEP
    }
    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        self.every.init(sim.sys().step);
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut dyn Pointers, f: &FixInfo) -> Result<()> {
        self.sample(sim, f.groupbit)
    }
    fn acts_on(&self, step: i64) -> bool {
        self.every.nvalid == step
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        let mut r = vec![Reads::Compute(&self.chunk)];
        for v in &self.values {
            if let Value::PerAtom(p) = v {
                r.push(Reads::PerAtom(p));
            }
        }
        Some((ReadsWhen::ItsSteps, r))
    }
}
