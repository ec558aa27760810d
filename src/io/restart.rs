//! Restart files: sable's own versioned binary format with a checksum (documented in
//! docs/restart-format.md), and `read_restart`.
//!
//! As in LAMMPS (docs/lammps-semantics/runtime.md 5.3), a restart file holds the box, units, time
//! step, atoms, groups, the pair style with its coefficients and the contact history of pairs, and
//! the per-atom arrays of fixes (the wall contact history of `fix wall/gran`), which are given back
//! to a fix defined later with the same ID and style. Fixes, computes, dumps, thermo and neighbor
//! settings are not stored: the deck gives them again. (The file and command of each dump are
//! listed, so that a resumed run knows which dumps continue their files.)

use crate::atoms::{ExtraArray, NewAtom, V3};
use crate::domain::{Bound, Domain};
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::io::OutputPointers;
use crate::pair::gran::GranParams;
use crate::pair::gran_hooke_history::GranPair;
use crate::pair::hybrid::Hybrid;
use crate::pair::{GranLaw, PairStyle};
use crate::units::Units;
use sable_core::restart_header::{checked_body, Reader, MAGIC};
pub use sable_core::restart_header::{read_header, Header, FORMAT_VERSION};

/// Per-atom arrays and pair history read from a restart file, waiting for their owner.
#[derive(Clone, Debug, Default)]
pub struct Pending {
    /// (fix ID, fix style, array)
    pub fix_arrays: Vec<(String, String, ExtraArray)>,
    /// moving walls: (fix ID, wall motion as text, time origin), and the step of the file
    pub wall_origins: Vec<(String, String, i64)>,
    pub step: i64,
    /// forces and torques at the step of the file, with the settings that made them
    pub forces: Option<(String, Vec<[f64; 6]>)>,
    /// checksum of the atoms as read (a command that changes them voids the stored forces)
    pub atoms_crc: u32,
    /// the dumps defined when the file was written: (file as the deck wrote it, the command's
    /// words after `dump`). The same dump in a run resumed from the file continues its file
    /// instead of replacing it (format 5)
    pub dumps: Vec<(String, String)>,
    /// the number of runs done when the file was read: only dumps defined before the first run
    /// after it has ended continue their files
    pub runs: usize,
}

/// Checksum of everything forces depend on per atom.
pub(crate) fn atoms_crc(a: &crate::atoms::Atoms) -> u32 {
    let mut h = crc32fast::Hasher::new();
    for i in 0..a.len() {
        h.update(&a.tag[i].to_le_bytes());
        h.update(&a.type_[i].to_le_bytes());
        h.update(&a.mask[i].to_le_bytes());
        for v in [a.x[i], a.v[i], a.omega[i]] {
            for c in [v.x, v.y, v.z] {
                h.update(&c.to_le_bytes());
            }
        }
        h.update(&a.radius[i].to_le_bytes());
        h.update(&a.rmass[i].to_le_bytes());
    }
    h.finalize()
}

/// What the forces depend on besides the atoms: pair style and coefficients, the fixes (in
/// order, as written), the time step. Equal fingerprints: the forces of the file are the
/// forces a new setup would compute, but for round-off and the half-step velocities.
pub(crate) fn force_fingerprint(sim: &dyn OutputPointers) -> String {
    let mut s = String::new();
    if let Some(p) = sim.gran() {
        s.push_str(&format!("pair {} {:?} {:?};", p.style, p.p, p.coeff_set));
    }
    if let Some(l) = sim.lub() {
        s.push_str(&format!("lubricate {l:?};"));
    }
    if let Some(g) = sim
        .pair_style()
        .and_then(crate::pair::find::<crate::pair::granular::PairGranular>)
    {
        s.push_str(&format!("granular {g:?};"));
    }
    if let Some(h) = sim.pair_hybrid() {
        // (the form of the format-4 files: the names of the sub-styles)
        s.push_str(&format!(
            "hybrid Hybrid {{ overlay: {}, subs: {:?} }};",
            h.overlay,
            h.sub_names()
        ));
    }
    for f in sim.fixes().values() {
        s.push_str(&format!("fix {};", f.text));
        if let Some(t) = f.state.time_origin() {
            s.push_str(&format!("origin {t};"));
        }
    }
    s.push_str(&format!("dt {:?}", sim.sys().dt.to_bits()));
    s
}

struct W(Vec<u8>);
impl W {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }
}

fn body(sim: &dyn OutputPointers) -> Vec<u8> {
    let mut w = W(Vec::new());
    let d = sim.sys().domain.as_ref().expect("box");
    w.str(env!("CARGO_PKG_VERSION"));
    w.str(sim.units().name());
    w.str(sim.atom_style().unwrap_or("sphere"));
    w.u64(sim.dimension() as u64);
    for dim in 0..3 {
        for side in 0..2 {
            w.u8(d.boundary[dim][side].letter() as u8);
        }
    }
    for arr in [d.boxlo, d.boxhi, d.minlo, d.minhi, d.small] {
        for v in arr {
            w.f64(v);
        }
    }
    w.u64(sim.ntypes() as u64);
    w.i64(sim.sys().step);
    w.f64(sim.sys().dt);
    w.f64(sim.sys().atime);
    w.i64(sim.sys().atime_step);
    w.u8(sim.comm_vel() as u8);
    w.u8(sim.newton_pair() as u8);
    for n in &sim.groups().names {
        w.str(n.as_deref().unwrap_or(""));
    }
    match sim.gran() {
        None => w.u8(0),
        Some(p) => {
            w.u8(1);
            w.str(&p.style);
            for v in [p.p.kn, p.p.kt, p.p.gamman, p.p.gammat, p.p.xmu] {
                w.f64(v);
            }
            w.i64(p.p.dampflag as i64);
            w.u8(p.p.limit_damping as u8);
            w.u64(p.coeff_set.len() as u64);
            for row in &p.coeff_set {
                for &b in row {
                    w.u8(b as u8);
                }
            }
        }
    }
    // pair lubricate and the hybrid (format 4)
    match sim.lub() {
        None => w.u8(0),
        Some(l) => {
            w.u8(1);
            for v in [l.mu, l.cut_inner_global, l.cut_global] {
                w.f64(v);
            }
            for b in [l.flaglog, l.flagfld, l.flag_hi, l.flag_vf] {
                w.u8(b as u8);
            }
            w.str(match &l.frame {
                crate::pair::lubricate::FluidFrame::Lab => "",
                crate::pair::lubricate::FluidFrame::Wall(id) => id,
            });
            w.u64(l.set.len() as u64);
            for i in 0..l.set.len() {
                for j in 0..l.set.len() {
                    w.u8(l.set[i][j] as u8);
                    w.f64(l.cut_inner[i][j]);
                    w.f64(l.cut[i][j]);
                }
            }
        }
    }
    match sim.pair_hybrid() {
        None => w.u8(0),
        Some(h) => {
            w.u8(1);
            w.u8(h.overlay as u8);
            w.str(&h.sub_names().join(" "));
        }
    }
    let a = &sim.sys().atoms;
    w.u64(a.len() as u64);
    for i in 0..a.len() {
        w.i64(a.tag[i]);
        w.i64(a.type_[i] as i64);
        w.u32(a.mask[i]);
        for v in [a.x[i], a.v[i], a.omega[i]] {
            w.f64(v.x);
            w.f64(v.y);
            w.f64(v.z);
        }
        w.f64(a.radius[i]);
        w.f64(a.rmass[i]);
        for k in 0..3 {
            w.i64(a.image[i][k] as i64);
        }
    }
    // per-atom arrays of fixes (not computes: those are not in restart files, as LAMMPS)
    let fixes: Vec<(&ExtraArray, String)> = a
        .extra
        .iter()
        .filter_map(|e| {
            let id = e.owner.strip_prefix("fix:")?;
            sim.fixes().get(id).map(|f| (e, f.style.clone()))
        })
        .collect();
    w.u64(fixes.len() as u64);
    for (e, style) in fixes {
        w.str(e.owner.strip_prefix("fix:").unwrap());
        w.str(&style);
        w.u64(e.width as u64);
        for &v in &e.data {
            w.f64(v);
        }
    }
    let h = sim.sys().neigh.history_by_tags();
    // the 3 values of the gran/* styles here; pair granular's wider history at the end (6)
    let width = h.first().map_or(3, |e| e.2.len());
    let (h, wide) = if width == 3 {
        (h, Vec::new())
    } else {
        (Vec::new(), h)
    };
    w.u64(h.len() as u64);
    for (ti, tj, s) in h {
        w.i64(ti);
        w.i64(tj);
        for v in s {
            w.f64(v);
        }
    }
    // the time origin of moving walls (sable only: LAMMPS restarts a wiggle's phase at the step
    // the fix is defined again), so that a run resumed from this file is the same run
    let walls: Vec<(String, String, i64)> = sim
        .fixes()
        .values()
        // a moving wall's time origin; fix move's (LAMMPS writes it to the file in
        // write_restart, and a fix of the same ID and style takes it back)
        .filter_map(|f| {
            f.state
                .restart_state()
                .map(|st| (f.id.clone(), st.key, st.time_origin))
        })
        .collect();
    w.u64(walls.len() as u64);
    for (id, m, t) in walls {
        w.str(&id);
        w.str(&m);
        w.i64(t);
    }
    // the forces and torques of this step, so that a run resumed from the file continues
    // exactly (LAMMPS recomputes them at setup from the full-step velocities, which changes
    // velocity-dependent forces: damping, and the friction cap)
    w.str(&force_fingerprint(sim));
    for i in 0..a.len() {
        for v in [a.f[i], a.torque[i]] {
            w.f64(v.x);
            w.f64(v.y);
            w.f64(v.z);
        }
    }
    // the dumps writing their files (format 5), each with its command: the same dump in a run
    // resumed from this file continues its file
    let dumps: Vec<&crate::io::dump::Dump> = sim
        .dumps()
        .values()
        .filter(|d| d.id != crate::io::dump::WRITE_DUMP_ID)
        .collect();
    w.u64(dumps.len() as u64);
    for d in dumps {
        w.str(&d.file);
        w.str(&d.command);
    }
    // (format 6) pair history of another width than 3 (pair granular)
    if wide.is_empty() {
        w.u64(0);
    } else {
        w.u64(width as u64);
        w.u64(wide.len() as u64);
        for (ti, tj, s) in wide {
            w.i64(ti);
            w.i64(tj);
            s.iter().for_each(|&v| w.f64(v));
        }
    }
    // (format 6) pair granular, alone: its models (LAMMPS PairGranular::write_restart)
    match sim
        .pair_style()
        .and_then(crate::pair::find::<crate::pair::granular::PairGranular>)
        .filter(|_| sim.pair_hybrid().is_none())
    {
        None => w.u8(0),
        Some(g) => {
            w.u8(1);
            w.f64(g.cutoff_global);
            w.u64(g.defined.len() as u64);
            for d in &g.defined {
                let m = &d.model;
                w.str(m.normal.kind.name());
                m.normal.c.iter().for_each(|&v| w.f64(v));
                w.str(m.damping.name());
                w.str(m.tangential.kind.name());
                m.tangential.c.iter().for_each(|&v| w.f64(v));
                w.u8(m.rolling.is_some() as u8);
                m.rolling.unwrap_or_default().iter().for_each(|&v| w.f64(v));
                w.str(m.twisting.map_or("", |t| t.kind.name()));
                m.twisting
                    .map_or([0.0; 4], |t| t.c)
                    .iter()
                    .for_each(|&v| w.f64(v));
                w.u8(m.limit_damping as u8);
                w.f64(d.cutoff);
                w.str(&d.words);
            }
            w.u64(g.index.len() as u64);
            for row in &g.index {
                for c in row {
                    w.i64(c.map_or(-1, |m| m as i64));
                }
            }
        }
    }
    w.0
}

/// Pair granular as [`body`] writes it (format 6).
fn read_granular(r: &mut Reader) -> Result<crate::pair::granular::PairGranular> {
    use crate::engine::physics::granular::{
        Coeffs, ContactKind, DampingKind, GranularModel, NormalKind, TangentialKind, TwistingKind,
    };
    let bad = |w: &str| Diag::new(format!("restart file: unknown granular sub-model {w}"));
    let cutoff_global = r.f64()?;
    let n = r.len(1 << 20)?;
    let mut defined = Vec::with_capacity(n);
    for _ in 0..n {
        let nn = r.str()?;
        let nk = NormalKind::ALL
            .into_iter()
            .find(|k| k.name() == nn)
            .ok_or_else(|| bad(&nn))?;
        let mut nc = [0.0; 4];
        for v in nc.iter_mut() {
            *v = r.f64()?;
        }
        let dn = r.str()?;
        let dk = DampingKind::ALL
            .into_iter()
            .find(|k| k.name() == dn)
            .ok_or_else(|| bad(&dn))?;
        let tn = r.str()?;
        let tk = TangentialKind::NAMED
            .into_iter()
            .find(|k| k.name() == tn)
            .ok_or_else(|| bad(&tn))?;
        let mut tc = [0.0; 4];
        for v in tc.iter_mut() {
            *v = r.f64()?;
        }
        let has_rolling = r.u8()? != 0;
        let rc = [r.f64()?, r.f64()?, r.f64()?];
        let wn = r.str()?;
        let mut wc = [0.0; 4];
        for v in wc.iter_mut() {
            *v = r.f64()?;
        }
        let mut m = GranularModel::new(
            Coeffs { kind: nk, c: nc },
            dk,
            Coeffs { kind: tk, c: tc },
            ContactKind::Pair,
        );
        m.rolling = has_rolling.then_some(rc);
        m.twisting = match wn.as_str() {
            "" => None,
            "marshall" => Some(Coeffs {
                kind: TwistingKind::Marshall,
                c: wc,
            }),
            "sds" => Some(Coeffs {
                kind: TwistingKind::Sds,
                c: wc,
            }),
            w => return Err(bad(w)),
        };
        m.limit_damping = r.u8()? != 0;
        m.init()
            .map_err(|e| Diag::new(format!("restart file: granular model: {e}")))?;
        let cutoff = r.f64()?;
        let words = r.str()?;
        defined.push(crate::pair::granular::Defined {
            model: m,
            words,
            cutoff,
        });
    }
    let m = r.len(1 << 16)?;
    let mut index = vec![vec![None; m]; m];
    for row in index.iter_mut() {
        for c in row.iter_mut() {
            let v = r.i64()?;
            *c = if v < 0 {
                None
            } else if (v as usize) < n {
                Some(v as usize)
            } else {
                return Err(Diag::new(
                    "restart file: a granular model index out of range",
                ));
            };
        }
    }
    Ok(crate::pair::granular::PairGranular {
        cutoff_global,
        defined,
        index,
    })
}

/// Write a restart file at `path` (through a temporary name).
pub(crate) fn write_file(sim: &mut dyn OutputPointers, path: &str) -> Result<()> {
    // LAMMPS wraps atoms into the box before writing
    let sys = sim.sys_mut();
    if let Some(d) = sys.domain.as_mut() {
        d.pbc(&mut sys.atoms);
    }
    // pair history is written by atom ids (history_by_tags), whatever the atom order
    let b = body(sim);
    let mut out = Vec::with_capacity(b.len() + 32);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(b.len() as u64).to_le_bytes());
    out.extend_from_slice(&b);
    out.extend_from_slice(&crc32fast::hash(&b).to_le_bytes());
    crate::io::dump::write_whole_file(path, &out, false)
        .map_err(|e| Diag::new(format!("cannot write the restart file: {e}")).word(path))
}

/// The restart file of a run stopped before its end, by a signal (`why` = "interrupted") or by
/// `-stop-after` ("stop-after"): the deck's `restart` name at this step (the file a resumed
/// run looks for), else `sable-WHY.STEP.restart`. Its folder is made again if it was removed
/// during the run; if that fails, the write's error names the file.
pub(crate) fn stop_file(sim: &mut dyn OutputPointers, why: &str) -> String {
    let step = sim.sys().step;
    let path = match sim.restart() {
        Some(r) => r.roots[r.toggle % r.roots.len()].replace('*', &step.to_string()),
        None => format!("sable-{why}.{step}.restart"),
    };
    let _ = crate::pointers::ensure_parent_dir(sim, &path, "the restart file");
    path
}

/// `restart N root`: the file of this step.
pub(crate) fn write_periodic(sim: &mut dyn OutputPointers) -> Result<()> {
    let r = sim.restart_mut().unwrap();
    let root = if r.roots.len() == 2 {
        let f = r.roots[r.toggle].clone();
        r.toggle = 1 - r.toggle;
        f
    } else {
        r.roots[0].clone()
    };
    let path = root.replace('*', &sim.sys().step.to_string());
    write_file(sim, &path)
}

/// `*` in a read_restart name: the file with the largest step.
fn resolve_star(pattern: &str) -> Result<String> {
    if !pattern.contains('*') {
        return Ok(pattern.to_string());
    }
    let p = std::path::Path::new(pattern);
    let dir = p
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = p.file_name().unwrap().to_string_lossy().to_string();
    let (pre, post) = name.split_once('*').unwrap();
    let mut best: Option<(i64, std::path::PathBuf)> = None;
    for e in std::fs::read_dir(dir)
        .map_err(|e| Diag::new(format!("cannot list {}: {e}", dir.display())).word(pattern))?
    {
        let e = e?;
        let f = e.file_name().to_string_lossy().to_string();
        if let Some(mid) = f.strip_prefix(pre).and_then(|r| r.strip_suffix(post)) {
            if let Ok(n) = mid.parse::<i64>() {
                if best.as_ref().is_none_or(|(b, _)| n > *b) {
                    best = Some((n, e.path()));
                }
            }
        }
    }
    best.map(|(_, p)| p.to_string_lossy().to_string())
        .ok_or_else(|| Diag::new("no restart file matches this pattern").word(pattern))
}

pub(crate) fn read_restart_cmd(sim: &mut dyn OutputPointers, a: &Args) -> Result<()> {
    a.count(1, 2, "FILE [remap]")?;
    let path = resolve_star(a.word(0, "a restart file name")?)?;
    if sim.sys().domain.is_some() {
        return Err(Diag::new(
            "read_restart must come before the box exists (no create_box/read_data before it)",
        ));
    }
    let bytes = match crate::scratch::read(&path) {
        // a file this deck wrote, in `sable check` (crates/sable-core/src/scratch.rs)
        Some(b) => b,
        None => std::fs::read(&path).map_err(|e| {
            Diag::new(format!("cannot read the restart file: {e}")).word(path.clone())
        })?,
    };
    read_bytes(sim, &bytes).map_err(|d| Diag {
        word: Some(path.clone()),
        ..d
    })?;
    Ok(())
}

fn read_bytes(sim: &mut dyn OutputPointers, bytes: &[u8]) -> Result<()> {
    let (version, b) = checked_body(bytes)?;
    let mut r = Reader::new(b);
    let written_by = r.str()?;
    let units = match r.str()?.as_str() {
        "lj" => Units::Lj,
        "si" => Units::Si,
        u => {
            return Err(Diag::new(format!(
                "unknown units '{u}' in the restart file"
            )))
        }
    };
    let style = r.str()?;
    let dim = r.u64()? as usize;
    let mut boundary = [[Bound::Periodic; 2]; 3];
    for d in boundary.iter_mut() {
        for s in d.iter_mut() {
            *s = Bound::from_letter(r.u8()? as char)
                .ok_or_else(|| Diag::new("bad boundary in restart file"))?;
        }
    }
    let mut arrs = [[0.0; 3]; 5];
    for arr in arrs.iter_mut() {
        for v in arr.iter_mut() {
            *v = r.f64()?;
        }
    }
    let ntypes = r.u64()? as usize;
    let step = r.i64()?;
    let dt = r.f64()?;
    let atime = r.f64()?;
    let atime_step = r.i64()?;
    let comm_vel = r.u8()? != 0;
    let newton = r.u8()? != 0;
    let mut groups = Vec::new();
    for _ in 0..crate::group::MAX_GROUPS {
        let g = r.str()?;
        groups.push(if g.is_empty() { None } else { Some(g) });
    }
    let pair = if r.u8()? == 1 {
        let style = r.str()?;
        let law = match GranLaw::of_style(&style) {
            Some(law) => law,
            None => {
                return Err(Diag::new(format!(
                    "unknown pair style {style} in restart file"
                )))
            }
        };
        let kn = r.f64()?;
        let kt = r.f64()?;
        let gamman = r.f64()?;
        let gammat = r.f64()?;
        let xmu = r.f64()?;
        let dampflag = r.i64()? as i32;
        let limit_damping = r.u8()? != 0;
        let m = r.len(1 << 16)?;
        let mut coeff_set = vec![vec![false; m]; m];
        for row in coeff_set.iter_mut() {
            for c in row.iter_mut() {
                *c = r.u8()? != 0;
            }
        }
        Some(GranPair {
            style,
            law,
            p: GranParams {
                kn,
                kt,
                gamman,
                gammat,
                xmu,
                dampflag,
                limit_damping,
            },
            coeff_set,
        })
    } else {
        None
    };
    let lubricate = if r.u8()? == 1 {
        let (mu, cut_inner_global, cut_global) = (r.f64()?, r.f64()?, r.f64()?);
        let (flaglog, flagfld, flag_hi, flag_vf) =
            (r.u8()? != 0, r.u8()? != 0, r.u8()? != 0, r.u8()? != 0);
        let frame = match r.str()? {
            s if s.is_empty() => crate::pair::lubricate::FluidFrame::Lab,
            s => crate::pair::lubricate::FluidFrame::Wall(s),
        };
        let m = r.len(1 << 16)?;
        let mut set = vec![vec![false; m]; m];
        let mut cut_inner = vec![vec![0.0; m]; m];
        let mut cut = vec![vec![0.0; m]; m];
        for i in 0..m {
            for j in 0..m {
                set[i][j] = r.u8()? != 0;
                cut_inner[i][j] = r.f64()?;
                cut[i][j] = r.f64()?;
            }
        }
        Some(crate::pair::lubricate::Lubricate {
            mu,
            flaglog,
            flagfld,
            cut_inner_global,
            cut_global,
            flag_hi,
            flag_vf,
            cut_inner,
            cut,
            set,
            frame,
        })
    } else {
        None
    };
    let hybrid = if r.u8()? == 1 {
        let overlay = r.u8()? != 0;
        let subs: Vec<String> = r.str()?.split(' ').map(str::to_string).collect();
        Some((overlay, subs))
    } else {
        None
    };
    // the pair style of the file: its granular sub-style and its lubrication, held by the
    // hybrid when there is one, in the order of its sub-styles
    let mut restoring = Vec::new();
    if let Some(p) = &pair {
        restoring.push(format!("  restoring pair style {} from restart", p.style));
    }
    let pair_style: Option<Box<dyn PairStyle>> = match hybrid {
        None => {
            if lubricate.is_some() {
                restoring.push("  restoring pair style lubricate from restart".to_string());
            }
            match (pair, lubricate) {
                (Some(g), None) => Some(Box::new(g)),
                (None, Some(l)) => Some(Box::new(l)),
                (None, None) => None,
                (Some(_), Some(_)) => {
                    return Err(Diag::new(
                        "restart file: a granular style and lubricate without a hybrid",
                    ))
                }
            }
        }
        Some((overlay, names)) => {
            let (mut g, mut l) = (pair, lubricate);
            let mut subs: Vec<Box<dyn PairStyle>> = Vec::new();
            for n in &names {
                let bad = || {
                    Diag::new(format!(
                        "restart file: hybrid sub-style {n} is not in the file"
                    ))
                };
                if n == "lubricate" {
                    subs.push(Box::new(l.take().ok_or_else(bad)?));
                } else {
                    subs.push(Box::new(
                        g.take().filter(|g| g.style == *n).ok_or_else(bad)?,
                    ));
                }
            }
            if g.is_some() || l.is_some() {
                return Err(Diag::new(format!(
                    "restart file: a pair style that is not one of the hybrid's sub-styles ({})",
                    names.join(", ")
                )));
            }
            let h = Hybrid { overlay, subs };
            restoring.push(format!(
                "  restoring pair style {} ({}) from restart",
                h.name(),
                names.join(", ")
            ));
            Some(Box::new(h))
        }
    };
    let natoms = r.len(1 << 34)?;
    let mut atoms = crate::atoms::Atoms::default();
    for _ in 0..natoms {
        let tag = r.i64()?;
        let type_ = r.i64()? as i32;
        let mask = r.u32()?;
        let mut v3 = [V3::zeros(); 3];
        for v in v3.iter_mut() {
            *v = V3::new(r.f64()?, r.f64()?, r.f64()?);
        }
        let radius = r.f64()?;
        let rmass = r.f64()?;
        let image = [r.i64()? as i32, r.i64()? as i32, r.i64()? as i32];
        atoms.push(NewAtom {
            tag,
            type_,
            x: v3[0],
            v: v3[1],
            omega: v3[2],
            radius,
            rmass,
            image,
        });
        *atoms.mask.last_mut().unwrap() = mask;
    }
    let nfix = r.len(1 << 20)?;
    let mut pending = Pending::default();
    for _ in 0..nfix {
        let id = r.str()?;
        let fstyle = r.str()?;
        let width = r.len(1 << 10)?;
        let mut data = Vec::with_capacity(width * natoms);
        for _ in 0..width * natoms {
            data.push(r.f64()?);
        }
        pending.fix_arrays.push((
            id.clone(),
            fstyle,
            ExtraArray::detached(format!("fix:{id}"), width, data),
        ));
    }
    let nh = r.len(1 << 34)?;
    let mut hist = Vec::with_capacity(nh);
    for _ in 0..nh {
        let ti = r.i64()?;
        let tj = r.i64()?;
        hist.push((ti, tj, vec![r.f64()?, r.f64()?, r.f64()?]));
    }
    let nw = r.len(1 << 20)?;
    for _ in 0..nw {
        let id = r.str()?;
        let m = r.str()?;
        let t = r.i64()?;
        pending.wall_origins.push((id, m, t));
    }
    pending.step = step;
    let fp = r.str()?;
    let mut ft = Vec::with_capacity(natoms);
    for _ in 0..natoms {
        let mut v = [0.0; 6];
        for x in v.iter_mut() {
            *x = r.f64()?;
        }
        ft.push(v);
    }
    pending.forces = Some((fp, ft));
    if version >= 5 {
        let nd = r.len(1 << 20)?;
        for _ in 0..nd {
            let file = r.str()?;
            let command = r.str()?;
            pending.dumps.push((file, command));
        }
    }
    let mut pair_style = pair_style;
    if version >= 6 {
        let width = r.len(1 << 10)?;
        if width > 0 {
            let nw = r.len(1 << 34)?;
            for _ in 0..nw {
                let ti = r.i64()?;
                let tj = r.i64()?;
                let mut v = Vec::with_capacity(width);
                for _ in 0..width {
                    v.push(r.f64()?);
                }
                hist.push((ti, tj, v));
            }
        }
    }
    if version >= 6 && r.u8()? == 1 {
        let g = read_granular(&mut r)?;
        if pair_style.is_some() {
            return Err(Diag::new(
                "restart file: pair granular and another pair style without a hybrid",
            ));
        }
        restoring.push("  restoring pair style granular from restart".to_string());
        pair_style = Some(Box::new(g));
    }
    if !r.at_end() {
        return Err(Diag::new("the restart file has unexpected trailing data"));
    }
    // apply
    sim.out().line("Reading restart file ...");
    sim.out()
        .line(&format!("  restart file written by sable {written_by}"));
    *sim.parts().units = units;
    *sim.parts().units_set = true;
    *sim.parts().atom_style = Some(style.clone());
    sim.out()
        .line(&format!("  restoring atom style {style} from restart"));
    *sim.parts().dimension = dim;
    *sim.parts().boundary = boundary;
    let mut d = Domain::new(arrs[0], arrs[1], boundary).with_dimension(dim);
    d.minlo = arrs[2];
    d.minhi = arrs[3];
    d.small = arrs[4];
    sim.out().line(&format!(
        "  orthogonal box = ({} {} {}) to ({} {} {})",
        d.boxlo[0], d.boxlo[1], d.boxlo[2], d.boxhi[0], d.boxhi[1], d.boxhi[2]
    ));
    sim.sys_mut().domain = Some(d);
    *sim.parts().ntypes = ntypes;
    sim.sys_mut().step = step;
    sim.sys_mut().dt = dt;
    sim.sys_mut().atime = atime;
    sim.sys_mut().atime_step = atime_step;
    *sim.parts().comm_vel = comm_vel;
    *sim.parts().newton_pair = newton;
    sim.parts().groups.names = groups;
    // LAMMPS's restart files keep the names only: every group read is static
    sim.parts().groups.dynamic = vec![None; sim.parts().groups.names.len()];
    for line in &restoring {
        sim.out().line(line);
    }
    *sim.parts().pair = pair_style;
    sim.sys_mut().neigh_lub = Default::default();
    sim.sys_mut().atoms = atoms;
    sim.sys_mut().natoms = natoms as u64;
    sim.out().line(&format!("  {natoms} atoms"));
    sim.sys_mut().neigh = Default::default();
    sim.sys_mut().neigh.restored = hist;
    pending.atoms_crc = atoms_crc(&sim.sys().atoms);
    pending.runs = sim.nruns();
    *sim.pending_mut() = pending;
    Ok(())
}

/// A fix just defined takes back its per-atom array from the restart file, if one has the same
/// ID and style (LAMMPS: "Resetting peratom fix info from restart file").
pub(crate) fn claim_fix_array(sim: &mut dyn OutputPointers, id: &str, style: &str) {
    if let Some(k) = sim
        .pending()
        .fix_arrays
        .iter()
        .position(|(i, s, _)| i == id && s == style)
    {
        let (_, _, arr) = sim.pending_mut().fix_arrays.remove(k);
        sim.sys_mut().atoms.adopt_column(arr);
        sim.out()
            .line("Resetting peratom fix info from restart file:");
        sim.out()
            .line(&format!("  fix style: {style}, fix ID: {id}"));
    }
}

/// A moving wall defined right after `read_restart` (same ID, same motion, no `reset_timestep`
/// in between) continues the wall motion of the run that wrote the file: its time origin is
/// taken back, so that the resumed run is the same run. LAMMPS would restart the phase.
pub(crate) fn claim_wall_origin(sim: &mut dyn OutputPointers, id: &str) {
    let Some(f) = sim.fixes().get(id) else { return };
    let Some(mine) = f.state.restart_state() else {
        return;
    };
    let Some(k) = sim
        .pending()
        .wall_origins
        .iter()
        .position(|(i, m, _)| i == id && *m == mine.key)
    else {
        return;
    };
    let st = crate::fix::RestartState {
        key: mine.key,
        time_origin: sim.pending().wall_origins[k].2,
    };
    let (same_step, step) = (sim.sys().step == sim.pending().step, sim.sys().step);
    let Some(f) = sim.fixes_mut().get_mut(id) else {
        return;
    };
    let (taken, note) = f.state.restart(&st, same_step, step, id);
    if taken {
        sim.pending_mut().wall_origins.remove(k);
    }
    if let Some(n) = note {
        sim.note_once(&n);
    }
}

/// At the setup of a run that starts where a restart file left off, with the same force
/// settings and the same atoms: put back the file's forces and torques instead of recomputing
/// them, so that the resumed run is the run that wrote the file. Returns true if it did.
pub(crate) fn resume_forces(sim: &mut dyn OutputPointers) -> bool {
    let Some((fp, ft)) = sim.pending_mut().forces.take() else {
        return false;
    };
    if sim.sys().step != sim.pending().step
        || ft.len() != sim.sys().atoms.len()
        || fp != force_fingerprint(sim)
        || atoms_crc(&sim.sys().atoms) != sim.pending().atoms_crc
    {
        return false;
    }
    let atoms = &mut sim.sys_mut().atoms;
    for (i, v) in ft.iter().enumerate() {
        atoms.f[i] = crate::atoms::V3::new(v[0], v[1], v[2]);
        atoms.torque[i] = crate::atoms::V3::new(v[3], v[4], v[5]);
    }
    true
}
