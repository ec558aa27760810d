//! `compute ID group msd [com yes|no] [average yes|no]` (doc `compute_msd.rst`, LAMMPS
//! `ComputeMSD`): the mean square displacement of the group from the positions the atoms had
//! when the compute was defined, a global vector of 4: <dx^2>, <dy^2>, <dz^2>, <dr^2>.
//!
//! The reference positions are the unwrapped positions at definition (LAMMPS stores them in a
//! `fix STORE/ATOM`, which moves with the atoms; sable keeps them in a per-atom column of
//! [`crate::atoms::Atoms::extra`], owner `compute:<ID>`, reached by its handle). With `com yes` the group's centre of mass then is subtracted from them
//! and its centre of mass now from the current positions, so that a drift of the whole group
//! does not count. The average is over the group's atom count taken when a run is set up
//! (`ComputeMSD::init`), as is the group's mass for `com yes`.
//!
//! With `average yes` the reference is the running average of the positions the compute has
//! seen: at each evaluation the reference first takes in the current (unwrapped, com-removed)
//! position, ref = (ref n + x) / (n + 1), n counting evaluations from 1 at definition, and the
//! displacement is then taken from the updated reference (what LAMMPS 22 Jul 2025 prints: with
//! beads at constant speed v the first steps give (2/3 v)^2, (1.25 v)^2, (1.8 v)^2 ...). As in
//! LAMMPS the reference moves once per reader (a thermo line, a dump frame, a fix ave/time or
//! print invocation: [`crate::pointers::Pointers::read_epoch`]), however many of its values that reader
//! takes, so two readers on one step move it twice.

use super::{ComputeArgs, ComputeEntry, ComputeInfo, ComputeStyle, Shape};
use crate::atoms::ColumnId;
use crate::error::Result;
use crate::group::Members;
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: ComputeEntry = ComputeEntry {
    info: StyleInfo {
        name: "msd",
        status: Status::Done,
        summary: "mean square displacement from the positions at definition, global vector <dx2> <dy2> <dz2> <dr2>; `com yes` removes the drift of the group",
        usage: "compute ID group msd [com yes|no] [average yes|no]",
        notes: "`com yes|no`; reference = unwrapped positions at definition (less the group's \
        centre of mass with `com yes`), count and mass of the group at run setup; `average yes`: \
        the reference is the running average of the positions, moved once per reader (thermo \
        line, dump frame, fix invocation) as LAMMPS moves it: reference/lammps/msd_average, \
        identical",
    },
    create,
};

fn create(sim: &mut dyn Pointers, c: &ComputeArgs) -> Result<Box<dyn ComputeStyle>> {
    let mut m = Msd::parse(c.args)?;
    if sim.groups().is_dynamic(c.groupbit) {
        return Err(c.plain(crate::error::Diag::new(format!(
            "compute msd takes a static group: group {} is dynamic (LAMMPS: Compute msd is not compatible with dynamic groups)",
            c.group
        ))));
    }
    m.column = Some(store_reference(sim, c, m.com).map_err(|e| c.plain(e))?);
    Ok(Box::new(m))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Msd {
    pub com: bool,
    /// `average yes`
    pub average: bool,
    /// evaluations taken into the running average (LAMMPS `naverage`, 1 at definition)
    pub naverage: f64,
    /// `average yes`: the reader ([`Pointers::read_epoch`]) of the last evaluation and its value
    pub last: Option<(u64, [f64; 4])>,
    /// group atom count and mass at the last run setup (LAMMPS `nmsd`, `masstotal`)
    pub nmsd: usize,
    pub masstotal: f64,
    /// the reference positions, 3 per atom
    pub column: Option<ColumnId>,
}

impl Msd {
    pub fn parse(s: &Args) -> Result<Msd> {
        let mut com = false;
        let mut average = false;
        let mut k = 0;
        while k < s.len() {
            match s.word(k, "a keyword: com or average")? {
                "com" => com = s.yes_no(k + 1, "com")?,
                "average" => average = s.yes_no(k + 1, "average")?,
                _ => return Err(s.unknown_keyword(k, &["com", "average"])),
            }
            k += 2;
        }
        Ok(Msd {
            com,
            average,
            naverage: 1.0,
            last: None,
            nmsd: 0,
            masstotal: 0.0,
            column: None,
        })
    }

    /// `ComputeMSD::compute_vector`; with `average yes` the running-average reference moves on
    /// (once per reader: a second read by the same reader gets the same value).
    fn evaluate(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<[f64; 4]> {
        let (id, bit) = (c.id.as_str(), c.groupbit);
        if !self.average {
            return self.vector(sim, id, bit);
        }
        if let Some((epoch, v)) = self.last {
            if epoch == sim.read_epoch() {
                return Ok(v);
            }
        }
        let d = sim.sys().domain()?.clone();
        let members = Members::of(&sim.sys().atoms, sim.sys().domain.as_ref(), bit, None);
        let cm = if self.com {
            members.xcm(self.masstotal)
        } else {
            crate::atoms::V3::zeros()
        };
        let n = sim.sys().atoms.len();
        let col = self.reference(id)?;
        if sim
            .sys()
            .atoms
            .column(col)
            .is_none_or(|e| e.data.len() != 3 * n)
        {
            return Err(lost_reference(id));
        }
        let index = members.index.clone();
        drop(members);
        let a = &mut sim.sys_mut().atoms;
        let mut r = a.take_column(col);
        let navfac = 1.0 / (self.naverage + 1.0);
        let mut s = [0.0; 4];
        for &i in &index {
            let u = d.unmap(&a.x[i], &a.image[i]);
            let xt = [u.x - cm.x, u.y - cm.y, u.z - cm.z];
            let mut del = [0.0; 3];
            for k in 0..3 {
                r[3 * i + k] = (r[3 * i + k] * self.naverage + xt[k]) * navfac;
                del[k] = xt[k] - r[3 * i + k];
            }
            let [dx, dy, dz] = del;
            tally(&mut s, dx, dy, dz);
        }
        a.put_column(col, r);
        per_atom(&mut s, self.nmsd);
        self.naverage += 1.0;
        self.last = Some((sim.read_epoch(), s));
        Ok(s)
    }

    fn reference(&self, id: &str) -> Result<ColumnId> {
        self.column.ok_or_else(|| lost_reference(id))
    }

    /// The mean square displacement from the fixed reference (`average no`).
    fn vector(&self, sim: &dyn Pointers, id: &str, groupbit: u32) -> Result<[f64; 4]> {
        let d = sim.sys().domain()?;
        let members = Members::of(&sim.sys().atoms, sim.sys().domain.as_ref(), groupbit, None);
        let cm = if self.com {
            members.xcm(self.masstotal)
        } else {
            crate::atoms::V3::zeros()
        };
        let a = &sim.sys().atoms;
        let r = match a.column(self.reference(id)?) {
            Some(e) if e.data.len() == 3 * a.len() => &e.data,
            _ => return Err(lost_reference(id)),
        };
        let mut s = [0.0; 4];
        for &i in &members.index {
            let u = d.unmap(&a.x[i], &a.image[i]);
            let dx = u.x - cm.x - r[3 * i];
            let dy = u.y - cm.y - r[3 * i + 1];
            let dz = u.z - cm.z - r[3 * i + 2];
            tally(&mut s, dx, dy, dz);
        }
        per_atom(&mut s, self.nmsd);
        Ok(s)
    }
}

impl ComputeStyle for Msd {
    fn shape(&self) -> Shape {
        Shape {
            vector: 4,
            ..Shape::scalar(false)
        }
    }
    /// `ComputeMSD::init`: the group's count and mass.
    fn init(&mut self, sim: &dyn Pointers, c: &ComputeInfo) -> Result<()> {
        self.last = None;
        let members = Members::of(
            &sim.sys().atoms,
            sim.sys().domain.as_ref(),
            c.groupbit,
            None,
        );
        self.nmsd = members.index.len();
        self.masstotal = members.mass();
        Ok(())
    }
    fn compute_vector(&mut self, sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        Ok(self.evaluate(sim, c)?.to_vec())
    }
}

/// The reference: unwrapped positions now, less the centre of mass with `com yes` (atoms out of
/// the group get 0, as LAMMPS's constructor gives them), in a new column: its handle.
fn store_reference(sim: &mut dyn Pointers, c: &ComputeArgs, com: bool) -> Result<ColumnId> {
    let bit = c.groupbit;
    let d = sim.sys().domain()?.clone();
    let cm = if com {
        let m = Members::of(&sim.sys().atoms, sim.sys().domain.as_ref(), bit, None);
        m.xcm(m.mass())
    } else {
        crate::atoms::V3::zeros()
    };
    let a = &sim.sys().atoms;
    let refs: Vec<[f64; 3]> = (0..a.len())
        .map(|i| {
            if a.mask[i] & bit == 0 {
                return [0.0; 3];
            }
            let u = d.unmap(&a.x[i], &a.image[i]) - cm;
            [u.x, u.y, u.z]
        })
        .collect();
    let e = sim.sys_mut().atoms.extra_mut(&c.extra_key(), 3);
    for (i, u) in refs.iter().enumerate() {
        e.data[3 * i..3 * i + 3].copy_from_slice(u);
    }
    Ok(e.id)
}

fn lost_reference(id: &str) -> crate::error::Diag {
    crate::error::Diag::new(
        "compute msd has lost its reference positions (the atoms were replaced since it was defined): define it again",
    )
    .word(id)
}

/// One atom's displacement added to the sums <dx^2> <dy^2> <dz^2> <dr^2>.
fn tally(s: &mut [f64; 4], dx: f64, dy: f64, dz: f64) {
    s[0] += dx * dx;
    s[1] += dy * dy;
    s[2] += dz * dz;
    s[3] += dx * dx + dy * dy + dz * dz;
}

/// The sums over the group's atom count at run setup (nothing divided for an empty group).
fn per_atom(s: &mut [f64; 4], nmsd: usize) {
    if nmsd > 0 {
        for v in s.iter_mut() {
            *v /= nmsd as f64;
        }
    }
}
