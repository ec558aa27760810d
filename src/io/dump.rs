//! `dump xyz` and `dump custom`, text or gzip, one file or one file per snapshot (`*`), in LAMMPS
//! 2025's formats (docs/lammps-semantics/runtime.md section 4).
//!
//! Files written once per snapshot go to a temporary name first and are renamed when complete, so
//! a killed run never leaves a truncated file that looks whole.

use crate::commands::args::Args;
use crate::compute::ComputeKind;
use crate::error::{Diag, Result};
use crate::input::expr::c_format;
use crate::sim::Sim;
use flate2::write::GzEncoder;
use flate2::Compression;
use std::fs::File;
use std::io::{BufWriter, Write};

#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Id,
    Type,
    Proc,
    Procp1,
    Element,
    Mass,
    /// x y z (component 0..2), as stored (possibly just outside the periodic box between rebuilds)
    X(usize),
    /// xs ys zs: scaled
    Xs(usize),
    /// xu yu zu: unwrapped
    Xu(usize),
    /// xsu ysu zsu
    Xsu(usize),
    /// ix iy iz
    Image(usize),
    V(usize),
    F(usize),
    Radius,
    Diameter,
    Omega(usize),
    Torque(usize),
    /// per-atom compute value: id, column (0-based; None for a per-atom vector)
    Compute(String, Option<usize>),
}

impl Column {
    fn is_int(&self) -> bool {
        matches!(
            self,
            Column::Id | Column::Type | Column::Proc | Column::Procp1 | Column::Image(_)
        )
    }
}

/// The columns of `dump custom`.
pub const KEYWORDS: &[&str] = &[
    "id", "type", "proc", "procp1", "element", "mass", "x", "y", "z", "xs", "ys", "zs", "xu", "yu",
    "zu", "xsu", "ysu", "zsu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "radius",
    "diameter", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz",
];

fn parse_column(sim: &Sim, w: &str) -> Result<Column> {
    let xyz = |c: char| (c as u8 - b'x') as usize;
    let last = w.chars().last().unwrap_or(' ');
    Ok(match w {
        "id" => Column::Id,
        "type" => Column::Type,
        "proc" => Column::Proc,
        "procp1" => Column::Procp1,
        "element" => Column::Element,
        "mass" => Column::Mass,
        "x" | "y" | "z" => Column::X(xyz(last)),
        "xs" | "ys" | "zs" => Column::Xs(xyz(w.chars().next().unwrap())),
        "xu" | "yu" | "zu" => Column::Xu(xyz(w.chars().next().unwrap())),
        "xsu" | "ysu" | "zsu" => Column::Xsu(xyz(w.chars().next().unwrap())),
        "ix" | "iy" | "iz" => Column::Image(xyz(last)),
        "vx" | "vy" | "vz" => Column::V(xyz(last)),
        "fx" | "fy" | "fz" => Column::F(xyz(last)),
        "radius" => Column::Radius,
        "diameter" => Column::Diameter,
        "omegax" | "omegay" | "omegaz" => Column::Omega(xyz(last)),
        "tqx" | "tqy" | "tqz" => Column::Torque(xyz(last)),
        "mol" | "q" | "mux" | "muy" | "muz" | "mu" | "angmomx" | "angmomy" | "angmomz" => {
            return Err(Diag::new("atom_style sphere has no such per-atom property (LAMMPS: Dumping an atom property that isn't allocated)").word(w))
        }
        _ if w.starts_with("c_") => {
            let rest = &w[2..];
            let (id, col) = match rest.find('[') {
                None => (rest, None),
                Some(k) => {
                    let inner = rest[k + 1..]
                        .strip_suffix(']')
                        .ok_or_else(|| Diag::new("expected c_ID[index] with a closing bracket").word(w))?;
                    let i: usize = inner
                        .parse()
                        .ok()
                        .filter(|&i| i >= 1)
                        .ok_or_else(|| Diag::new("expected a positive column index in brackets").word(w))?;
                    (&rest[..k], Some(i - 1))
                }
            };
            let c = sim.computes.get(id).ok_or_else(|| {
                let mut d = Diag::new("no compute with this ID").word(w);
                if let Some(h) = crate::error::did_you_mean(id, sim.computes.keys().map(|s| s.as_str())) {
                    d = d.help(h);
                }
                d
            })?;
            let ncols = c.spec().peratom_cols;
            if ncols == 0 {
                return Err(Diag::new(format!("compute {id} ({}) has no per-atom values", c.style)).word(w));
            }
            match col {
                None => return Err(Diag::new(format!("compute {id} has {ncols} per-atom columns: write c_{id}[1] .. c_{id}[{ncols}]")).word(w)),
                Some(k) if k >= ncols => {
                    return Err(Diag::new(format!("compute {id} has {ncols} per-atom columns")).word(w))
                }
                _ => {}
            }
            Column::Compute(id.to_string(), col)
        }
        _ if w.starts_with("v_") || w.starts_with("f_") || w.starts_with("i_") || w.starts_with("d_") => {
            return Err(Diag::new("sable does not support this dump column yet").word(w))
        }
        _ => {
            let mut d = Diag::new("unknown dump custom column").word(w);
            if let Some(h) = crate::error::did_you_mean(w, KEYWORDS.iter().copied()) {
                d = d.help(h);
            }
            return Err(d);
        }
    })
}

#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    Xyz,
    Custom(Vec<(String, Column)>),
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
    /// open writer of a single-file dump
    pub writer: Option<Box<dyn Write + Send>>,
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
        }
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

/// Check (and create, with a note) the folder a file will be written into. LAMMPS only finds a
/// missing folder when it first writes there, which for a restart file can be hours into a run.
pub fn ensure_parent_dir(sim: &mut Sim, path: &str, what: &str) -> Result<()> {
    if sim.check_mode {
        return Ok(());
    }
    let p = std::path::Path::new(path);
    if let Some(dir) = p.parent() {
        if !dir.as_os_str().is_empty() && !dir.exists() {
            if sim.create_dirs {
                std::fs::create_dir_all(dir).map_err(|e| {
                    Diag::new(format!(
                        "cannot create the folder {} for {what}: {e}",
                        dir.display()
                    ))
                    .word(path)
                })?;
                sim.note_once(&format!(
                    "created the folder {} for {what} (LAMMPS would stop with an error when it first writes there)",
                    dir.display()
                ));
            } else {
                return Err(Diag::new(format!(
                    "the folder {} for {what} does not exist",
                    dir.display()
                ))
                .word(path));
            }
        }
    }
    Ok(())
}

pub fn dump(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a dump ID")?;
    let group = a.word(1, "a group ID")?;
    let groupbit = sim.groups.require(group)?;
    let style = a.word(2, "a dump style (xyz, custom)")?;
    let every = a.int_min(3, 1, "the dump interval N (steps)")?;
    let file = a.word(4, "a file name")?.to_string();
    if sim.dumps.contains_key(id) {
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
    let style = match style {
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
                cols.push((w.to_string(), parse_column(sim, w)?));
            }
            Style::Custom(cols)
        }
        s if [
            "atom", "cfg", "dcd", "xtc", "local", "grid", "image", "movie", "netcdf", "h5md",
            "yaml",
        ]
        .contains(&s) =>
        {
            return Err(Diag::new(
                "sable does not support this dump style yet (xyz and custom only)",
            )
            .word(s))
        }
        _ => return Err(a.unknown_keyword(2, &["xyz", "custom"])),
    };
    ensure_parent_dir(sim, &file, &format!("dump {id}"))?;
    let sort = if style == Style::Xyz {
        Sort::Id
    } else {
        Sort::Off
    };
    let ncols = match &style {
        Style::Xyz => 4,
        Style::Custom(c) => c.len(),
    };
    sim.dumps.insert(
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
            writer: None,
        },
    );
    Ok(())
}

pub fn undump(sim: &mut Sim, a: &Args) -> Result<()> {
    a.count(1, 1, "ID")?;
    let id = a.word(0, "a dump ID")?;
    let mut d = sim
        .dumps
        .shift_remove(id)
        .ok_or_else(|| Diag::new("no dump with this ID").word(id))?;
    if let Some(w) = d.writer.as_mut() {
        w.flush()?;
    }
    Ok(())
}

pub fn dump_modify(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a dump ID")?;
    let ntypes = sim.ntypes;
    let d = sim
        .dumps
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
            w @ ("thresh" | "region" | "time" | "units" | "colname" | "delay" | "maxfiles"
            | "header" | "scale" | "image" | "precision" | "buffer" | "refresh" | "pbc") => {
                return Err(
                    Diag::new("sable does not support this dump_modify keyword yet").word(w),
                )
            }
            _ => {
                return Err(a.unknown_keyword(
                    k,
                    &[
                        "sort", "format", "first", "every", "element", "append", "pad", "flush",
                    ],
                ))
            }
        }
    }
    Ok(())
}

/// Write every dump that is due at this step. `setup`: the call at the start of a run (where
/// `dump_modify first yes` also counts).
pub fn write_due(sim: &mut Sim, setup: bool) -> Result<()> {
    let step = sim.step;
    let ids: Vec<String> = sim
        .dumps
        .values()
        .filter(|d| {
            (step % d.every == 0 && d.last_step != Some(step))
                || (setup && d.first && d.last_step.is_none())
        })
        .map(|d| d.id.clone())
        .collect();
    for id in ids {
        if let Some(v) = sim.dumps[&id].skip.clone() {
            if crate::input::variables::evaluate_equal(sim, &v)? != 0.0 {
                continue;
            }
        }
        check_finite(sim)?;
        write_one(sim, &id)?;
    }
    Ok(())
}

/// `write_dump group style file args [modify keyword values ...]`: one snapshot now.
pub fn write_dump(sim: &mut Sim, a: &Args) -> Result<()> {
    if sim.check_mode {
        return Ok(());
    }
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
    let id = "__write_dump__";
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
    if let Some(mut d) = sim.dumps.shift_remove(id) {
        if let Some(wr) = d.writer.as_mut() {
            wr.flush()?;
        }
    }
    r
}

/// Never write NaN into a dump: stop with a clear message instead.
fn check_finite(sim: &Sim) -> Result<()> {
    for i in 0..sim.atoms.len() {
        let (x, v) = (sim.atoms.x[i], sim.atoms.v[i]);
        if !(x.x + x.y + x.z + v.x + v.y + v.z).is_finite() {
            return Err(Diag::new(format!(
                "the run went unstable: atom {} has a non-finite position or velocity (no dump written); \
                 the time step ({}) is probably too large for the contact stiffness",
                sim.atoms.tag[i], sim.dt
            ))
            .at_step(sim.step));
        }
    }
    Ok(())
}

/// Rows of a snapshot: (atom index, formatted text).
fn snapshot_text(sim: &Sim, d: &Dump) -> Result<String> {
    let atoms = &sim.atoms;
    let dom = sim.domain()?;
    let mut sel: Vec<usize> = (0..atoms.len())
        .filter(|&i| atoms.mask[i] & d.groupbit != 0)
        .collect();
    let prd = dom.prd();
    // per-atom compute values needed by columns
    let disp_ref = |id: &str| atoms.extra(&format!("compute:{id}")).map(|e| &e.data);
    // stress/atom computes read by this dump: group bit, kinetic term, pair term
    let mut stress = std::collections::HashMap::new();
    for c in sim.computes.values() {
        if let ComputeKind::StressAtom { ke, pair, .. } = c.kind {
            stress.insert(c.id.as_str(), (c.groupbit, ke, pair));
        }
    }
    let reads_stress = match &d.style {
        Style::Custom(cols) => cols
            .iter()
            .any(|(_, c)| matches!(c, Column::Compute(id, _) if stress.contains_key(id.as_str()))),
        _ => false,
    };
    let vatom = sim.vatom.as_deref().filter(|v| v.len() == atoms.len());
    if reads_stress && vatom.is_none() && stress.values().any(|s| s.2) {
        return Err(Diag::new(
            "compute stress/atom values exist only on the dump steps of a run (the per-atom virial is summed then)",
        )
        .word(d.id.clone()));
    }
    let value = |i: usize, c: &Column| -> f64 {
        match c {
            Column::Id => atoms.tag[i] as f64,
            Column::Type => atoms.type_[i] as f64,
            Column::Proc => 0.0,
            Column::Procp1 => 1.0,
            Column::Element => 0.0,
            Column::Mass => atoms.rmass[i],
            Column::X(k) => atoms.x[i][*k],
            Column::Xs(k) => (atoms.x[i][*k] - dom.boxlo[*k]) / prd[*k],
            Column::Xu(k) => atoms.x[i][*k] + atoms.image[i][*k] as f64 * prd[*k],
            Column::Xsu(k) => {
                (atoms.x[i][*k] - dom.boxlo[*k]) / prd[*k] + atoms.image[i][*k] as f64
            }
            Column::Image(k) => atoms.image[i][*k] as f64,
            Column::V(k) => atoms.v[i][*k],
            Column::F(k) => atoms.f[i][*k],
            Column::Radius => atoms.radius[i],
            Column::Diameter => 2.0 * atoms.radius[i],
            Column::Omega(k) => atoms.omega[i][*k],
            Column::Torque(k) => atoms.torque[i][*k],
            Column::Compute(id, col) if stress.contains_key(id.as_str()) => {
                // LAMMPS ComputeStressAtom: -(pair virial + m v_a v_b), stress times volume
                let (bit, ke, pair) = stress[id.as_str()];
                if atoms.mask[i] & bit == 0 {
                    return 0.0;
                }
                let k = col.unwrap_or(0);
                let mut s = 0.0;
                if pair {
                    s += vatom.map_or(0.0, |va| va[i][k]);
                }
                if ke {
                    let v = atoms.v[i];
                    let (a, b) = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)][k];
                    s += atoms.rmass[i] * v[a] * v[b];
                }
                -s
            }
            Column::Compute(id, col) => {
                let r = disp_ref(id).expect("displace/atom reference");
                let u = dom.unmap(&atoms.x[i], &atoms.image[i]);
                let dd = [u.x - r[3 * i], u.y - r[3 * i + 1], u.z - r[3 * i + 2]];
                match col.unwrap_or(0) {
                    k @ 0..=2 => dd[k],
                    _ => (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]).sqrt(),
                }
            }
        }
    };
    let cols: Vec<Column> = match &d.style {
        Style::Xyz => vec![Column::Type, Column::X(0), Column::X(1), Column::X(2)],
        Style::Custom(c) => c.iter().map(|(_, c)| c.clone()).collect(),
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
            s.push_str(&format!("{}\n Atoms. Timestep: {}\n", sel.len(), sim.step));
        }
        Style::Custom(c) => {
            s.push_str(&format!(
                "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n",
                sim.step,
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
                    if c.is_int() {
                        d.format_int.clone()
                    } else {
                        d.format_float.clone()
                    }
                })
                .or_else(|| d.format_line.as_ref().and_then(|l| l.get(k).cloned()))
                .unwrap_or_else(|| if c.is_int() { "%d".into() } else { "%g".into() })
        })
        .collect();
    let gprec: Vec<Option<usize>> = formats
        .iter()
        .map(|f| crate::io::cfmt::plain_g(f))
        .collect();
    for &i in &sel {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            if *c == Column::Element || (d.style == Style::Xyz && k == 0 && !d.element.is_empty()) {
                let t = atoms.type_[i] as usize;
                s.push_str(d.element.get(t - 1).map(|x| x.as_str()).unwrap_or("C"));
                continue;
            }
            let v = value(i, c);
            let f = &formats[k];
            if let Some(p) = gprec[k] {
                crate::io::cfmt::push_g(&mut s, v, p);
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

fn write_one(sim: &mut Sim, id: &str) -> Result<()> {
    let text = {
        let d = &sim.dumps[id];
        snapshot_text(sim, d)?
    };
    let step = sim.step;
    let d = sim.dumps.get_mut(id).unwrap();
    if d.per_snapshot() {
        let path = d.file_for(step);
        write_whole_file(&path, text.as_bytes(), d.gz())
            .map_err(|e| Diag::new(format!("cannot write dump file: {e}")).word(path.clone()))?;
    } else {
        if d.writer.is_none() {
            let f = std::fs::OpenOptions::new()
                .create(true)
                .write(true)
                .append(d.append)
                .truncate(!d.append)
                .open(&d.file)
                .map_err(|e| {
                    Diag::new(format!("cannot open dump file: {e}")).word(d.file.clone())
                })?;
            d.writer = Some(if d.gz() {
                Box::new(GzEncoder::new(BufWriter::new(f), Compression::fast()))
            } else {
                Box::new(BufWriter::new(f))
            });
        }
        let w = d.writer.as_mut().unwrap();
        w.write_all(text.as_bytes())
            .and_then(|_| w.flush())
            .map_err(|e| Diag::new(format!("cannot write dump file: {e}")).word(d.file.clone()))?;
    }
    d.last_step = Some(step);
    Ok(())
}

/// Write a complete file through a temporary name and rename it (never a truncated file).
pub fn write_whole_file(path: &str, data: &[u8], gz: bool) -> std::io::Result<()> {
    let tmp = format!("{path}.part");
    {
        let f = File::create(&tmp)?;
        if gz {
            let mut e = GzEncoder::new(BufWriter::new(f), Compression::fast());
            e.write_all(data)?;
            e.finish()?.flush()?;
        } else {
            let mut w = BufWriter::new(f);
            w.write_all(data)?;
            w.flush()?;
        }
    }
    std::fs::rename(&tmp, path)
}

/// Close every single-file dump (finishing gzip streams).
pub fn close_all(sim: &mut Sim) {
    for d in sim.dumps.values_mut() {
        if let Some(mut w) = d.writer.take() {
            let _ = w.flush();
            drop(w);
        }
    }
}

/// Does a dump written at this step read a `compute stress/atom` with a pair term (so the force
/// call must sum the per-atom virial)? Decided per step: the per-atom virial costs a third of
/// the pair loop, so it is only summed when it is written.
/// Whether any dump writes torques (`tqx tqy tqz`): then the pair loop computes them even when
/// nothing integrates angular velocity.
pub fn reads_torque(sim: &Sim) -> bool {
    sim.dumps.values().any(|d| match &d.style {
        Style::Custom(cols) => cols.iter().any(|(_, c)| matches!(c, Column::Torque(_))),
        _ => false,
    })
}

pub fn needs_peratom_virial(sim: &Sim) -> bool {
    let step = sim.step;
    sim.dumps.values().any(|d| {
        let due = (step % d.every == 0 && d.last_step != Some(step)) || (d.first && d.last_step.is_none());
        due && match &d.style {
            Style::Custom(cols) => cols.iter().any(|(_, c)| {
                matches!(c, Column::Compute(id, _)
                    if matches!(sim.computes.get(id).map(|c| &c.kind), Some(ComputeKind::StressAtom { pair: true, .. })))
            }),
            _ => false,
        }
    })
}

/// A frame of every dump at the current step, if not written yet (a run stopped by a signal).
/// Returns the files written.
pub fn write_last_frames(sim: &mut Sim) -> Result<Vec<String>> {
    let step = sim.step;
    let ids: Vec<String> = sim
        .dumps
        .values()
        .filter(|d| d.last_step != Some(step))
        .map(|d| d.id.clone())
        .collect();
    let mut files = Vec::new();
    for id in ids {
        check_finite(sim)?;
        write_one(sim, &id)?;
        let d = &sim.dumps[&id];
        files.push(if d.per_snapshot() {
            d.file_for(step)
        } else {
            d.file.clone()
        });
    }
    Ok(files)
}
