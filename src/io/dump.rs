//! `dump xyz` and `dump custom`, text or gzip, one file or one file per snapshot (`*`), in LAMMPS
//! 2025's formats (docs/lammps-semantics/runtime.md section 4).
//!
//! No file is ever seen half-written under its final name (crates/sable-core/src/files.rs): a file
//! per snapshot is written to `NAME.part` and renamed when complete; a file of many frames is
//! `NAME.part` while the dump is open and renamed at its close (src/io/frames.rs). A run resumed
//! from a restart file written while a dump wrote its files continues them, when it is the same
//! dump (the same command, stored in the file): the frames already there are kept and no frame is
//! written twice ([`continues`]). The frame written when a signal stops a run is off
//! the dump's step grid: it goes to a file of its own, `NAME.interrupted`, outside the series.

use crate::compute::attr::Attr;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::io::OutputPointers;
use crate::printf::c_format;
use flate2::write::GzEncoder;
use flate2::Compression;
use std::io::Write;

/// What a `dump custom` column shows: an attribute, a per-atom compute or a per-atom fix.
pub(crate) type Column = crate::compute::eval::PerAtomRef;

fn is_int(c: &Column) -> bool {
    matches!(c, Column::Attr(a) if a.is_int())
}

/// One word of `dump custom` into its columns (`c_ID[*]` gives one per column, named
/// `c_ID[1]` ... as LAMMPS's header names them).
fn parse_columns(sim: &dyn OutputPointers, w: &str) -> Result<Vec<(String, Column)>> {
    if crate::compute::attr::NOT_IN_SPHERE.contains(&w) {
        return Err(Diag::new("atom_style sphere has no such per-atom property (LAMMPS: Dumping an atom property that isn't allocated)").word(w));
    }
    if w.starts_with("i_") || w.starts_with("d_") {
        return Err(Diag::new(
            "sable does not support this dump column yet (custom per-atom properties)",
        )
        .word(w));
    }
    if crate::compute::attr::Attr::parse(w).is_none()
        && !w.starts_with("c_")
        && !w.starts_with("f_")
        && !w.starts_with("v_")
    {
        let mut d = Diag::new("unknown dump custom column").word(w);
        if let Some(h) = crate::error::did_you_mean(w, crate::compute::attr::NAMES.iter().copied())
        {
            d = d.help(h);
        }
        return Err(d);
    }
    let refs = crate::compute::eval::parse_peratom_ref(sim, w)?;
    let base = &w[..w.find('[').unwrap_or(w.len())];
    let wild = w.ends_with("[*]");
    Ok(refs
        .into_iter()
        .map(|r| {
            let name = match (&r, wild) {
                (Column::Compute(_, Some(k)) | Column::Fix(_, Some(k)), true) => {
                    format!("{base}[{}]", k + 1)
                }
                _ => w.to_string(),
            };
            (name, r)
        })
        .collect())
}

#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    Xyz,
    Custom(Vec<(String, Column)>),
    /// `dump local`: rows of local computes (pair/local, property/local)
    Local(Vec<(String, LocalColumn)>),
}

/// A `dump local` column: `index` (1..N) or a local compute's vector or column (0-based).
#[derive(Clone, Debug, PartialEq)]
pub enum LocalColumn {
    Index,
    Compute(String, Option<usize>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sort {
    Off,
    Id,
    /// column (0-based), ascending?
    Column(usize, bool),
}

pub struct Dump {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: Style,
    pub every: i64,
    pub file: String,
    pub sort: Sort,
    pub first: bool,
    pub last_step: Option<i64>,
    pub format_int: Option<String>,
    pub format_float: Option<String>,
    pub format_line: Option<Vec<String>>,
    pub format_col: Vec<Option<String>>,
    pub element: Vec<String>,
    pub append: bool,
    pub pad: usize,
    /// `dump_modify skip v_name`: skip a snapshot when the variable is non-zero
    pub skip: Option<String>,
    /// the open file of a dump of many frames
    pub frames: Option<crate::io::frames::FrameFile>,
    /// this run continues the dump's files (decided when it first writes): see [`continues`]
    pub resume: Option<bool>,
    /// the command that defined it, the words after `dump` (stored in restart files: only the
    /// same dump continues a file after `read_restart`)
    pub command: String,
    /// the number of runs done when it was defined
    pub runs_before: usize,
    /// `dump atom`: its `scale` and `image` settings (its columns are those of a custom dump)
    pub atom: Option<AtomOptions>,
}

/// The settings of a `dump atom` (LAMMPS `DumpAtom`: `scale_flag`, `image_flag`), which decide
/// its columns: `id type xs ys zs` by default, `x y z` with `dump_modify scale no`, and
/// `ix iy iz` after them with `image yes`. The values are written as a custom dump writes these
/// columns (LAMMPS's `pack_scale_noimage` and `DumpCustom::pack_xs` compute `(x - boxlo) /
/// xprd` alike, both with `%d` and `%g`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtomOptions {
    /// positions scaled to the box (`xs ys zs`)
    pub scale: bool,
    /// the image flags after the positions
    pub image: bool,
}

impl Default for AtomOptions {
    fn default() -> Self {
        AtomOptions {
            scale: true,
            image: false,
        }
    }
}

impl AtomOptions {
    /// The columns of a dump atom with these settings.
    fn columns(&self) -> Vec<(String, Column)> {
        let pos = if self.scale {
            ["xs", "ys", "zs"]
        } else {
            ["x", "y", "z"]
        };
        let image: &[&str] = if self.image { &["ix", "iy", "iz"] } else { &[] };
        ["id", "type"]
            .iter()
            .chain(&pos)
            .chain(image)
            .map(|w| {
                let attr = crate::compute::attr::Attr::parse(w).expect("a per-atom attribute");
                (w.to_string(), Column::Attr(attr))
            })
            .collect()
    }
}

impl std::fmt::Debug for Dump {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Dump({} {} every {} -> {})",
            self.id, self.group, self.every, self.file
        )
    }
}

impl Dump {
    fn per_snapshot(&self) -> bool {
        self.file.contains('*')
    }
    fn gz(&self) -> bool {
        self.file.ends_with(".gz")
    }
    fn ncols(&self) -> usize {
        match &self.style {
            Style::Xyz => 4,
            Style::Custom(c) => c.len(),
            Style::Local(c) => c.len(),
        }
    }
    /// Whether this dump writes a snapshot at `step`: a multiple of its interval not written
    /// yet, or, at a run's setup, its first snapshot under `dump_modify first yes`.
    pub(crate) fn due_at(&self, step: i64, setup: bool) -> bool {
        (step % self.every == 0 && self.last_step != Some(step))
            || (setup && self.first && self.last_step.is_none())
    }
    fn file_for(&self, step: i64) -> String {
        if self.pad > 0 {
            self.file
                .replace('*', &format!("{:0width$}", step, width = self.pad))
        } else {
            self.file.replace('*', &step.to_string())
        }
    }
}

pub fn dump(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    let id = a.word(0, "a dump ID")?;
    let group = a.word(1, "a group ID")?;
    let groupbit = sim.groups().require(group)?;
    let style = a.word(2, "a dump style (atom, xyz, custom, local)")?;
    let every = a.int_min(3, 1, "the dump interval N (steps)")?;
    let file = a.word(4, "a file name")?.to_string();
    if sim.dumps().contains_key(id) {
        return Err(Diag::new("a dump with this ID already exists (use undump first)").word(id));
    }
    if file.contains('%') {
        return Err(Diag::new(
            "sable writes one process's files only: '%' in a dump name is not supported",
        )
        .word(file));
    }
    for ext in [".bz2", ".zst", ".xz", ".lzma", ".lz4", ".bin", ".lammpsbin"] {
        if file.ends_with(ext) {
            return Err(Diag::new("sable writes text and .gz dumps only").word(file));
        }
    }
    let mut atom = None;
    let style = match style {
        "atom" => {
            a.count(5, 5, "ID group atom N file")?;
            let o = AtomOptions::default();
            atom = Some(o);
            Style::Custom(o.columns())
        }
        "xyz" => {
            a.count(5, 5, "ID group xyz N file")?;
            Style::Xyz
        }
        "custom" => {
            if a.len() < 6 {
                return Err(Diag::new(
                    "dump custom needs at least one column after the file name",
                ));
            }
            let mut cols = Vec::new();
            for k in 5..a.len() {
                let w = a.word(k, "a column")?;
                cols.extend(parse_columns(sim, w)?);
            }
            Style::Custom(cols)
        }
        "local" => {
            if a.len() < 6 {
                return Err(Diag::new(
                    "dump local needs at least one column after the file name: index, c_ID, c_ID[i]",
                ));
            }
            let mut cols = Vec::new();
            for k in 5..a.len() {
                let w = a.word(k, "a column: index, c_ID or c_ID[i]")?;
                cols.extend(parse_local_columns(sim, w)?);
            }
            if !cols
                .iter()
                .any(|(_, c)| matches!(c, LocalColumn::Compute(..)))
            {
                return Err(Diag::new(
                    "dump local needs at least one c_ID column (LAMMPS: Dump local attributes contain no compute or fix)",
                ));
            }
            Style::Local(cols)
        }
        s if [
            "cfg", "dcd", "xtc", "grid", "image", "movie", "netcdf", "h5md", "yaml",
        ]
        .contains(&s) =>
        {
            return Err(Diag::new(
                "sable does not support this dump style yet (atom, xyz, custom and local only)",
            )
            .word(s))
        }
        _ => return Err(a.unknown_keyword(2, &["atom", "xyz", "custom", "local"])),
    };
    if let Some(other) = sim
        .dumps()
        .values()
        .find(|d| crate::files::same_path(&d.file, &file))
    {
        return Err(Diag::new(format!(
            "dump {} writes this file already: two dumps in one file would mix their frames",
            other.id
        ))
        .word(file));
    }
    crate::pointers::ensure_parent_dir(sim, &file, &format!("dump {id}"))?;
    // a second run writing the same files is refused, naming the first
    if id != WRITE_DUMP_ID {
        crate::files::lock_for_run(sim.check_mode(), &file)?;
    }
    let sort = if style == Style::Xyz {
        Sort::Id
    } else {
        Sort::Off
    };
    let ncols = match &style {
        Style::Xyz => 4,
        Style::Custom(c) => c.len(),
        Style::Local(c) => c.len(),
    };
    let runs_before = sim.nruns();
    sim.dumps_mut().insert(
        id.to_string(),
        Dump {
            id: id.to_string(),
            group: group.to_string(),
            groupbit,
            style,
            every,
            file,
            sort,
            first: false,
            last_step: None,
            format_int: None,
            format_float: None,
            format_line: None,
            format_col: vec![None; ncols],
            element: Vec::new(),
            append: false,
            pad: 0,
            skip: None,
            frames: None,
            resume: None,
            command: a.joined(),
            runs_before,
            atom,
        },
    );
    Ok(())
}

pub fn undump(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    let id = a.word(0, "a dump ID")?;
    let mut d = sim
        .dumps_mut()
        .shift_remove(id)
        .ok_or_else(|| Diag::new("no dump with this ID").word(id))?;
    close(&mut d)
}

pub fn dump_modify(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    let id = a.word(0, "a dump ID")?;
    let ntypes = sim.ntypes();
    let d = sim
        .dumps_mut()
        .get_mut(id)
        .ok_or_else(|| Diag::new("no dump with this ID").word(id))?;
    if a.len() < 2 {
        return Err(Diag::new(
            "expected keywords: sort, format, first, every, element, append, pad",
        ));
    }
    let mut k = 1;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "sort" => {
                let w = a.word(k + 1, "off, id, or a column number N / -N")?;
                d.sort = match w {
                    "off" => Sort::Off,
                    "id" => Sort::Id,
                    _ => {
                        let n: i64 = w.parse().map_err(|_| {
                            Diag::new("expected off, id, or a column number").word(w)
                        })?;
                        let nc = d.ncols() as i64;
                        if n == 0 || n.abs() > nc {
                            return Err(
                                Diag::new(format!("sort column out of range 1..{nc}")).word(w)
                            );
                        }
                        Sort::Column((n.abs() - 1) as usize, n > 0)
                    }
                };
                k += 2;
            }
            "format" => {
                let what = a.word(k + 1, "line, int, float, none or a column number")?;
                match what {
                    "none" => {
                        d.format_int = None;
                        d.format_float = None;
                        d.format_line = None;
                        d.format_col = vec![None; d.ncols()];
                        k += 2;
                        continue;
                    }
                    "line" => {
                        let f = a.word(k + 2, "a quoted list of one format per column")?;
                        d.format_line = Some(f.split_whitespace().map(|s| s.to_string()).collect());
                    }
                    "int" | "float" => {
                        if d.style == Style::Xyz {
                            return Err(Diag::new("dump xyz takes format line only (LAMMPS: Unknown dump_modify format keyword)").word(what));
                        }
                        let f = a.word(k + 2, "a format such as %d or %.17g")?;
                        c_format(f, 1.0)
                            .map_err(|e| Diag::new(format!("bad format: {}", e.message)).word(f))?;
                        if what == "int" {
                            d.format_int = Some(f.to_string());
                        } else {
                            d.format_float = Some(f.to_string());
                        }
                    }
                    n => {
                        let f = a.word(k + 2, "a format")?;
                        let nc = d.ncols();
                        let i: usize =
                            n.parse()
                                .ok()
                                .filter(|&i| i >= 1 && i <= nc)
                                .ok_or_else(|| {
                                    Diag::new(format!(
                                    "expected line, int, float, none or a column number 1..{nc}"
                                ))
                                    .word(n)
                                })?;
                        d.format_col[i - 1] = Some(f.to_string());
                    }
                }
                k += 3;
            }
            "first" => {
                d.first = a.yes_no(k + 1, "first")?;
                k += 2;
            }
            "every" => {
                let w = a.word(k + 1, "the new interval")?;
                if w.starts_with("v_") {
                    return Err(
                        Diag::new("sable does not support a variable dump interval yet").word(w),
                    );
                }
                d.every = a.int_min(k + 1, 1, "the dump interval")?;
                k += 2;
            }
            "element" => {
                let mut names = Vec::new();
                for t in 0..ntypes {
                    names.push(
                        a.word(
                            k + 1 + t,
                            &format!("an element name for each of the {ntypes} atom types"),
                        )?
                        .to_string(),
                    );
                }
                d.element = names;
                k += 1 + ntypes;
            }
            "append" => {
                d.append = a.yes_no(k + 1, "append")?;
                k += 2;
            }
            "flush" => {
                a.yes_no(k + 1, "flush")?;
                k += 2;
            }
            "pad" => {
                d.pad = a.int_min(k + 1, 0, "the pad width")? as usize;
                k += 2;
            }
            "skip" => {
                let w = a.word(k + 1, "v_name (an equal-style variable)")?;
                let name = w.strip_prefix("v_").ok_or_else(|| {
                    Diag::new("dump_modify skip takes an equal-style variable v_name").word(w)
                })?;
                d.skip = Some(name.to_string());
                k += 2;
            }
            w @ ("scale" | "image") => {
                // LAMMPS `DumpAtom::modify_param`: only a dump atom has them
                let Some(mut o) = d.atom else {
                    return Err(Diag::new(format!(
                        "dump_modify {w} is a keyword of dump atom only (LAMMPS: Illegal dump_modify command)"
                    ))
                    .word(w));
                };
                let v = a.yes_no(k + 1, w)?;
                if w == "scale" {
                    o.scale = v;
                } else {
                    o.image = v;
                }
                d.atom = Some(o);
                d.style = Style::Custom(o.columns());
                d.format_col.resize(d.ncols(), None);
                k += 2;
            }
            w @ ("thresh" | "region" | "time" | "units" | "colname" | "delay" | "maxfiles"
            | "header" | "precision" | "buffer" | "refresh" | "pbc") => {
                return Err(
                    Diag::new("sable does not support this dump_modify keyword yet").word(w),
                )
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &[
                        "sort", "format", "first", "every", "element", "append", "pad", "flush",
                        "scale", "image",
                    ],
                ))
            }
        }
    }
    Ok(())
}

/// Write every dump that is due at this step. `setup`: the call at the start of a run (where
/// `dump_modify first yes` also counts).
pub(crate) fn write_due(sim: &mut dyn OutputPointers, setup: bool) -> Result<()> {
    let step = sim.sys().step;
    let ids: Vec<String> = sim
        .dumps()
        .values()
        .filter(|d| d.due_at(step, setup))
        .map(|d| d.id.clone())
        .collect();
    for id in ids {
        if let Some(v) = sim.dumps()[&id].skip.clone() {
            if sim.evaluate_equal(&v)? != 0.0 {
                continue;
            }
        }
        check_finite(sim)?;
        write_one(sim, &id)?;
    }
    Ok(())
}

/// `write_dump group style file args [modify keyword values ...]`: one snapshot now.
pub fn write_dump(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    // in `sable check` the snapshot is made (its errors are the run's) but not written
    use crate::input::lexer::Word;
    let w = |s: &str| Word {
        text: s.to_string(),
        quoted: false,
    };
    let n = a.len();
    let m = (0..n).find(|&k| a.w[k].text == "modify").unwrap_or(n);
    if m < 3 {
        return Err(Diag::new(
            "usage: write_dump group style file [columns] [modify keyword values]",
        ));
    }
    let id = WRITE_DUMP_ID;
    let mut words = vec![w(id), a.w[0].clone(), a.w[1].clone(), w("1")];
    words.extend_from_slice(&a.w[2..m]);
    dump(
        sim,
        &Args {
            cmd: "write_dump",
            w: &words,
            origin: a.origin,
        },
    )?;
    let r = (|| {
        if m + 1 < n {
            let mut mw = vec![w(id)];
            mw.extend_from_slice(&a.w[m + 1..]);
            dump_modify(
                sim,
                &Args {
                    cmd: "write_dump",
                    w: &mw,
                    origin: a.origin,
                },
            )?;
        }
        check_finite(sim)?;
        write_one(sim, id)
    })();
    if let Some(mut d) = sim.dumps_mut().shift_remove(id) {
        close(&mut d)?;
    }
    r
}

/// The ID of the dump `write_dump` defines for its one snapshot.
pub(crate) const WRITE_DUMP_ID: &str = "__write_dump__";

/// Never write NaN into a dump: stop with a clear message instead.
fn check_finite(sim: &dyn OutputPointers) -> Result<()> {
    match sim.non_finite() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// One word of `dump local` into its columns (`c_ID[*]` gives one per column).
fn parse_local_columns(sim: &dyn OutputPointers, w: &str) -> Result<Vec<(String, LocalColumn)>> {
    if w == "index" {
        return Ok(vec![(w.to_string(), LocalColumn::Index)]);
    }
    let Some(body) = w.strip_prefix("c_") else {
        return Err(Diag::new(if w.starts_with("f_") {
            "sable's fixes give no local values: dump local reads index and c_ID of local computes"
        } else {
            "expected a dump local column: index, c_ID or c_ID[i] of a local compute"
        })
        .word(w));
    };
    let (id, idx) = crate::compute::eval::split_ref(body).map_err(|d| d.word(w))?;
    let c = sim
        .computes()
        .get(id)
        .ok_or_else(|| Diag::new("no compute with this ID").word(w))?;
    let n = c.shape().local.ok_or_else(|| {
        Diag::new(format!(
            "compute {id} ({}) computes no local values (pair/local and property/local do)",
            c.style
        ))
        .word(w)
    })?;
    let base = format!("c_{id}");
    Ok(match (idx, n) {
        (None, 0) => vec![(w.to_string(), LocalColumn::Compute(id.to_string(), None))],
        (None, n) => {
            return Err(Diag::new(format!(
                "compute {id} has {n} local columns: write {base}[1] .. {base}[{n}] or {base}[*]"
            ))
            .word(w))
        }
        (Some(_), 0) => {
            return Err(Diag::new(format!(
                "compute {id} gives a local vector: write it without brackets"
            ))
            .word(w))
        }
        (Some(None), n) => (0..n)
            .map(|k| {
                (
                    format!("{base}[{}]", k + 1),
                    LocalColumn::Compute(id.to_string(), Some(k)),
                )
            })
            .collect(),
        (Some(Some(k)), n) if k >= n => {
            return Err(Diag::new(format!("compute {id} has {n} local columns")).word(w))
        }
        (Some(Some(k)), _) => vec![(w.to_string(), LocalColumn::Compute(id.to_string(), Some(k)))],
    })
}

/// A `dump local` snapshot (LAMMPS `DumpLocal`): the header with `ITEM: NUMBER OF ENTRIES` and
/// `ITEM: ENTRIES`, then a row per pair, each value followed by one space (`%d` for the index,
/// `%g` for compute values unless dump_modify says otherwise).
fn local_text(sim: &mut dyn OutputPointers, id: &str) -> Result<String> {
    let cols = match &sim.dumps()[id].style {
        Style::Local(c) => c.clone(),
        _ => unreachable!("a local dump"),
    };
    let mut values: std::collections::HashMap<String, crate::compute::eval::PerAtom> =
        Default::default();
    let mut nrows: Option<usize> = None;
    for (name, c) in &cols {
        if let LocalColumn::Compute(cid, col) = c {
            if !values.contains_key(cid) {
                let v = crate::compute::eval::local(sim, cid)?;
                let n = v.data.len() / v.width();
                if nrows.is_some_and(|m| m != n) {
                    return Err(Diag::new(
                        "the local computes of this dump give different numbers of rows (LAMMPS: Dump local count is not consistent across input fields)",
                    )
                    .word(name.clone()));
                }
                nrows = Some(n);
                values.insert(cid.clone(), v);
            }
            let v = &values[cid];
            if col.is_some_and(|k| k >= v.ncols.max(1)) || (col.is_none() && v.ncols > 0) {
                return Err(Diag::new(format!(
                    "compute {cid} has changed since the dump was defined"
                ))
                .word(name.clone()));
            }
        }
    }
    let nrows = nrows.unwrap_or(0);
    let d = &sim.dumps()[id];
    let dom = sim.sys().domain()?;
    let mut s = format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ENTRIES\n{nrows}\nITEM: BOX BOUNDS {}\n",
        sim.sys().step,
        dom.boundary_string()
    );
    for k in 0..3 {
        s.push_str(&format!(
            "{} {}\n",
            fmt_e16(dom.boxlo[k]),
            fmt_e16(dom.boxhi[k])
        ));
    }
    let names: Vec<&str> = cols.iter().map(|(w, _)| w.as_str()).collect();
    s.push_str(&format!("ITEM: ENTRIES {}\n", names.join(" ")));
    let formats: Vec<String> = cols
        .iter()
        .enumerate()
        .map(|(k, (_, c))| {
            let int = *c == LocalColumn::Index;
            d.format_col[k]
                .clone()
                .or_else(|| {
                    if int {
                        d.format_int.clone()
                    } else {
                        d.format_float.clone()
                    }
                })
                .or_else(|| d.format_line.as_ref().and_then(|l| l.get(k).cloned()))
                .unwrap_or_else(|| if int { "%d".into() } else { "%g".into() })
        })
        .collect();
    for row in 0..nrows {
        for (k, (_, c)) in cols.iter().enumerate() {
            let v = match c {
                LocalColumn::Index => (row + 1) as f64,
                LocalColumn::Compute(cid, col) => values[cid].get(row, *col),
            };
            if formats[k] == "%d" {
                s.push_str(&(v as i64).to_string());
            } else {
                s.push_str(&c_format(&formats[k], v).map_err(|e| Diag::new(e.message))?);
            }
            s.push(' ');
        }
        s.push('\n');
    }
    Ok(s)
}

/// Rows of a snapshot: (atom index, formatted text).
fn snapshot_text(sim: &dyn OutputPointers, d: &Dump, peratom: &PerAtomValues) -> Result<String> {
    let atoms = &sim.sys().atoms;
    let dom = sim.sys().domain()?;
    let mut sel: Vec<usize> = (0..atoms.len())
        .filter(|&i| atoms.mask[i] & d.groupbit != 0)
        .collect();
    let value = |i: usize, c: &Column| -> f64 {
        match c {
            Column::Attr(a) => a.value(atoms, dom, i),
            Column::Compute(id, col) => peratom[&('c', id.clone())].get(i, *col),
            Column::Fix(id, col) => peratom[&('f', id.clone())].get(i, *col),
            Column::Var(name) => peratom[&('v', name.clone())].get(i, None),
        }
    };
    let cols: Vec<Column> = match &d.style {
        Style::Xyz => vec![
            Column::Attr(Attr::Type),
            Column::Attr(Attr::X(0)),
            Column::Attr(Attr::X(1)),
            Column::Attr(Attr::X(2)),
        ],
        Style::Custom(c) => c.iter().map(|(_, c)| c.clone()).collect(),
        Style::Local(_) => unreachable!("dump local is written by local_text"),
    };
    match d.sort {
        Sort::Off => {}
        Sort::Id => sel.sort_by_key(|&i| atoms.tag[i]),
        Sort::Column(k, asc) => {
            sel.sort_by(|&a, &b| {
                let (x, y) = (value(a, &cols[k]), value(b, &cols[k]));
                let o = x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal);
                if asc {
                    o
                } else {
                    o.reverse()
                }
            });
        }
    }
    let mut s = String::with_capacity(64 + sel.len() * 16 * cols.len());
    match &d.style {
        Style::Xyz => {
            s.push_str(&format!(
                "{}\n Atoms. Timestep: {}\n",
                sel.len(),
                sim.sys().step
            ));
        }
        Style::Local(_) => unreachable!("dump local is written by local_text"),
        Style::Custom(c) => {
            s.push_str(&format!(
                "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n",
                sim.sys().step,
                sel.len()
            ));
            s.push_str(&format!("ITEM: BOX BOUNDS {}\n", dom.boundary_string()));
            for k in 0..3 {
                s.push_str(&format!(
                    "{} {}\n",
                    fmt_e16(dom.boxlo[k]),
                    fmt_e16(dom.boxhi[k])
                ));
            }
            let names: Vec<&str> = c.iter().map(|(w, _)| w.as_str()).collect();
            s.push_str(&format!("ITEM: ATOMS {}\n", names.join(" ")));
        }
    }
    let formats: Vec<String> = cols
        .iter()
        .enumerate()
        .map(|(k, c)| {
            d.format_col[k]
                .clone()
                .or_else(|| {
                    if is_int(c) {
                        d.format_int.clone()
                    } else {
                        d.format_float.clone()
                    }
                })
                .or_else(|| d.format_line.as_ref().and_then(|l| l.get(k).cloned()))
                .unwrap_or_else(|| if is_int(c) { "%d".into() } else { "%g".into() })
        })
        .collect();
    let gprec: Vec<Option<usize>> = formats.iter().map(|f| crate::printf::plain_g(f)).collect();
    for &i in &sel {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            if *c == Column::Attr(Attr::Element)
                || (d.style == Style::Xyz && k == 0 && !d.element.is_empty())
            {
                let t = atoms.type_[i] as usize;
                s.push_str(d.element.get(t - 1).map(|x| x.as_str()).unwrap_or("C"));
                continue;
            }
            let v = value(i, c);
            let f = &formats[k];
            if let Some(p) = gprec[k] {
                crate::printf::push_g(&mut s, v, p);
            } else if f == "%d" {
                s.push_str(&(v as i64).to_string());
            } else {
                s.push_str(&c_format(f, v).map_err(|e| Diag::new(e.message))?);
            }
        }
        s.push('\n');
    }
    Ok(s)
}

/// `%-1.16e` as LAMMPS writes box bounds: `-5.0000000000000000e-01`
fn fmt_e16(v: f64) -> String {
    c_format("%-1.16e", v).unwrap_or_default()
}

/// `%g` (6 significant digits), the default float format of dumps.
pub fn fmt_g(v: f64) -> String {
    c_format("%g", v).unwrap_or_default()
}

/// The per-atom compute (`'c'`), fix (`'f'`) and atom-style variable (`'v'`) values a snapshot
/// reads, by ID or name.
type PerAtomValues = std::collections::HashMap<(char, String), crate::compute::eval::PerAtom>;

/// Evaluate the per-atom computes and fixes the columns of dump `id` read.
fn peratom_values(sim: &mut dyn OutputPointers, id: &str) -> Result<PerAtomValues> {
    let mut wanted = Vec::new();
    if let Style::Custom(cols) = &sim.dumps()[id].style {
        for (_, c) in cols {
            match c {
                Column::Compute(cid, _) => wanted.push(('c', cid.clone())),
                Column::Fix(fid, _) => wanted.push(('f', fid.clone())),
                Column::Var(name) => wanted.push(('v', name.clone())),
                _ => {}
            }
        }
    }
    let mut m = PerAtomValues::new();
    for key in wanted {
        if m.contains_key(&key) {
            continue;
        }
        let v = match key.0 {
            'c' => crate::compute::eval::peratom(sim, &key.1)?,
            'f' => crate::fix::peratom(sim, &key.1)?,
            _ => crate::compute::eval::PerAtom {
                ncols: 0,
                data: sim.compute_atom(&key.1)?,
            },
        };
        m.insert(key, v);
    }
    // a compute or fix redefined since the dump was defined may have fewer columns now
    if let Style::Custom(cols) = &sim.dumps()[id].style {
        for (_, c) in cols {
            if let Column::Compute(cid, col) | Column::Fix(cid, col) = c {
                let key = (
                    if matches!(c, Column::Compute(..)) {
                        'c'
                    } else {
                        'f'
                    },
                    cid.clone(),
                );
                if let Some(v) = m.remove(&key) {
                    m.insert(key, v.checked(cid, *col)?);
                }
            }
        }
    }
    Ok(m)
}

/// The text of dump `id`'s snapshot at this step.
fn frame_text(sim: &mut dyn OutputPointers, id: &str) -> Result<String> {
    sim.next_read_epoch();
    if matches!(sim.dumps()[id].style, Style::Local(_)) {
        local_text(sim, id)
    } else {
        let peratom = peratom_values(sim, id)?;
        let d = &sim.dumps()[id];
        snapshot_text(sim, d, &peratom)
    }
}

/// Does this run continue the files of dump `id`? Yes when it is a resumed run of the dump
/// that was writing them: the state was read from a restart file written while a dump wrote
/// the same file with the same command (the restart file lists both), this dump was defined
/// before the first run after `read_restart` (a dump defined again after `undump`, later in
/// the deck, starts its file anew), and the step count goes on from the file's step (no
/// `reset_timestep` back). Then the frames already there are kept and none is written twice.
/// Otherwise the files are written anew, as LAMMPS does; a listed file written anew by another
/// dump command gets a warning, since its frames are replaced.
fn continues(sim: &mut dyn OutputPointers, id: &str) -> bool {
    if let Some(r) = sim.dumps()[id].resume {
        return r;
    }
    let d = &sim.dumps()[id];
    let listed = sim
        .pending()
        .dumps
        .iter()
        .find(|(f, _)| crate::files::same_path(f, &d.file))
        .map(|(_, c)| c.clone());
    let goes_on = sim.sys().step >= sim.pending().step && d.runs_before == sim.pending().runs;
    let r = match listed {
        Some(c) if goes_on && c == d.command => true,
        Some(c) if goes_on => {
            let w = format!(
                "dump {id} writes {}, which the restart file lists as written by 'dump {c}'; this one is 'dump {}', so the file is written anew, as LAMMPS does (give the dump its command as before to continue the file, or another file name to keep it)",
                d.file, d.command
            );
            sim.warn(&w);
            false
        }
        _ => false,
    };
    sim.dumps_mut().get_mut(id).unwrap().resume = Some(r);
    r
}

fn write_one(sim: &mut dyn OutputPointers, id: &str) -> Result<()> {
    let step = sim.sys().step;
    if sim.check_mode() {
        // `sable check` evaluates the snapshot (its errors are the run's) and writes nothing
        frame_text(sim, id)?;
        sim.dumps_mut().get_mut(id).unwrap().last_step = Some(step);
        return Ok(());
    }
    let resume = continues(sim, id);
    let d = &sim.dumps()[id];
    if d.per_snapshot() {
        let path = d.file_for(step);
        if resume && std::path::Path::new(&path).exists() {
            // a resumed run: the run that wrote the restart file wrote this frame already
            sim.note_once(&format!(
                "dump {id}: the run continues from the restart file; frame files of {} that are already there are kept, not written again",
                d.file
            ));
            sim.dumps_mut().get_mut(id).unwrap().last_step = Some(step);
            return Ok(());
        }
        let gz = d.gz();
        let text = frame_text(sim, id)?;
        write_whole_file(&path, text.as_bytes(), gz)
            .map_err(|e| Diag::new(format!("cannot write dump file: {e}")).word(path.clone()))?;
        sim.dumps_mut().get_mut(id).unwrap().last_step = Some(step);
        return Ok(());
    }
    if d.frames.is_none() {
        let how = if resume {
            crate::io::frames::Continue::Resume
        } else if d.append {
            crate::io::frames::Continue::Append
        } else {
            crate::io::frames::Continue::No
        };
        let f = crate::io::frames::FrameFile::open(&d.file, d.gz(), how)
            .map_err(|e| Diag::new(format!("cannot open dump file: {e}")).word(d.file.clone()))?;
        if !f.opened.is_empty() {
            let what = if resume {
                format!(
                    "the run continues from the restart file, so dump {id} {}; it writes the frames after step {}",
                    f.opened,
                    f.last_step.map_or("-".into(), |s| s.to_string())
                )
            } else {
                format!("dump {id} {}", f.opened)
            };
            sim.note_once(&what);
        }
        sim.dumps_mut().get_mut(id).unwrap().frames = Some(f);
    }
    let d = &sim.dumps()[id];
    let f = d.frames.as_ref().unwrap();
    if resume && f.last_step.is_some_and(|l| step <= l) {
        // already in the file, from the run that wrote the restart file
        sim.dumps_mut().get_mut(id).unwrap().last_step = Some(step);
        return Ok(());
    }
    let text = frame_text(sim, id)?;
    let d = sim.dumps_mut().get_mut(id).unwrap();
    let f = d.frames.as_mut().unwrap();
    if let Err(e) = f.write_frame(step, text.as_bytes()) {
        let kept = match f.last_step {
            Some(l) => format!(
                "its {} whole frames, up to step {l}, are kept in {}",
                f.frames, d.file
            ),
            None => format!("{} holds no frame", d.file),
        };
        let file = d.file.clone();
        // close now: the file gets its final name with its whole frames, and a full disk gets
        // the space of the cut frame back (for the log's last lines)
        let _ = close(d);
        return Err(Diag::new(format!("cannot write dump file: {e}; {kept}")).word(file));
    }
    d.last_step = Some(step);
    Ok(())
}

/// Write a complete file through a temporary name and rename it (never a truncated file; no
/// `.part` left when writing fails).
pub(crate) fn write_whole_file(path: &str, data: &[u8], gz: bool) -> std::io::Result<()> {
    // `sable check` keeps it for the deck's readers, writing nothing
    // (crates/sable-core/src/scratch.rs)
    if crate::scratch::write(path, data, false) {
        return Ok(());
    }
    crate::files::write_atomic(path, |w| {
        if gz {
            let mut e = GzEncoder::new(w, Compression::fast());
            e.write_all(data)?;
            e.finish()?;
            Ok(())
        } else {
            w.write_all(data)
        }
    })
}

/// Close a dump's file of many frames: cut back to its last whole frame, renamed to its name.
fn close(d: &mut Dump) -> Result<()> {
    if let Some(mut f) = d.frames.take() {
        f.close()
            .map_err(|e| Diag::new(format!("cannot close dump file: {e}")).word(d.file.clone()))?;
    }
    Ok(())
}

/// Close every dump (at the end of the deck, on an error or a signal): each file of many frames
/// gets its final name. Returns the errors.
pub fn close_all(sim: &mut dyn OutputPointers) -> Vec<Diag> {
    let mut errs = Vec::new();
    for d in sim.dumps_mut().values_mut() {
        if let Err(e) = close(d) {
            errs.push(e);
        }
    }
    errs
}

/// The file of the frame written when a signal stops a run at `step`: off the dump's step
/// grid, so outside its series (`dump_vib_*.gz` does not match `dump_vib_1234.gz.interrupted`)
/// and not in its file of many frames.
pub(crate) fn interrupted_name(d: &Dump, step: i64) -> String {
    if d.per_snapshot() {
        format!("{}.interrupted", d.file_for(step))
    } else {
        format!("{}.{step}.interrupted", d.file)
    }
}

/// A frame of every dump at the current step, if not written yet (a run stopped by a signal),
/// each in a file of its own ([`interrupted_name`]). Returns the files written. A dump whose
/// frame cannot be made or written does not cost the others theirs: each goes on, and the
/// error names every dump that failed, with its reason, and the files the others wrote.
pub(crate) fn write_last_frames(sim: &mut dyn OutputPointers) -> Result<Vec<String>> {
    let step = sim.sys().step;
    let ids: Vec<String> = sim
        .dumps()
        .values()
        .filter(|d| d.last_step != Some(step))
        .map(|d| d.id.clone())
        .collect();
    if ids.is_empty() {
        return Ok(Vec::new());
    }
    // never NaN in a dump: this stops every dump alike
    check_finite(sim)?;
    let mut files = Vec::new();
    let mut failed = Vec::new();
    for id in ids {
        let r = frame_text(sim, &id).and_then(|text| {
            let d = &sim.dumps()[&id];
            let path = interrupted_name(d, step);
            write_whole_file(&path, text.as_bytes(), d.gz())
                .map_err(|e| Diag::new(format!("cannot write dump file {path}: {e}")))?;
            Ok(path)
        });
        match r {
            Ok(path) => files.push(path),
            Err(e) => failed.push(format!("dump {id}: {}", e.message)),
        }
    }
    if failed.is_empty() {
        return Ok(files);
    }
    let mut m = failed.join("; ");
    if !files.is_empty() {
        m.push_str(&format!(
            "; the frames of this step of the other dumps, off their step grids, are in {}",
            files.join(", ")
        ));
    }
    Err(Diag::new(m))
}
