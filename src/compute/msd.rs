//! `compute ID group msd [com yes|no] [average yes|no]` (doc `compute_msd.rst`, LAMMPS
//! `ComputeMSD`): the mean square displacement of the group from the positions the atoms had
//! when the compute was defined, a global vector of 4: <dx^2>, <dy^2>, <dz^2>, <dr^2>.
//!
//! The reference positions are the unwrapped positions at definition (LAMMPS stores them in a
//! `fix STORE/ATOM`, which moves with the atoms; sable keeps them in [`crate::atoms::Atoms::extra`]
//! under `compute:<ID>`). With `com yes` the group's centre of mass then is subtracted from them
//! and its centre of mass now from the current positions, so that a drift of the whole group
//! does not count. The average is over the group's atom count taken when a run is set up
//! (`ComputeMSD::init`), as is the group's mass for `com yes`.

use crate::commands::args::Args;
use crate::error::Result;
use crate::group::Members;
use crate::sim::Sim;

#[derive(Clone, Debug, PartialEq)]
pub struct Msd {
    pub com: bool,
    /// group atom count and mass at the last run setup (LAMMPS `nmsd`, `masstotal`)
    pub nmsd: usize,
    pub masstotal: f64,
}

impl Msd {
    pub fn parse(s: &Args) -> Result<Msd> {
        let mut com = false;
        let mut k = 0;
        while k < s.len() {
            match s.word(k, "a keyword: com or average")? {
                "com" => com = s.yes_no(k + 1, "com")?,
                "average" => {
                    if s.yes_no(k + 1, "average")? {
                        return Err(crate::error::Diag::new(
                            "sable does not support compute msd average yes yet (displacements from the time-averaged position)",
                        )
                        .word("average"));
                    }
                }
                _ => return Err(s.unknown_keyword(k, &["com", "average"])),
            }
            k += 2;
        }
        Ok(Msd {
            com,
            nmsd: 0,
            masstotal: 0.0,
        })
    }
}

/// The reference: unwrapped positions now, less the centre of mass with `com yes` (atoms out of
/// the group get 0, as LAMMPS's constructor gives them).
pub fn store_reference(sim: &mut Sim, id: &str) -> Result<()> {
    let c = &sim.computes[id];
    let (bit, com) = match &c.kind {
        super::ComputeKind::Msd(m) => (c.groupbit, m.com),
        _ => return Ok(()),
    };
    let d = sim.domain()?.clone();
    let cm = if com {
        let m = Members::of(sim, bit, None);
        m.xcm(m.mass())
    } else {
        crate::atoms::V3::zeros()
    };
    let a = &sim.atoms;
    let refs: Vec<[f64; 3]> = (0..a.len())
        .map(|i| {
            if a.mask[i] & bit == 0 {
                return [0.0; 3];
            }
            let u = d.unmap(&a.x[i], &a.image[i]) - cm;
            [u.x, u.y, u.z]
        })
        .collect();
    let e = sim.atoms.extra_mut(&format!("compute:{id}"), 3);
    for (i, u) in refs.iter().enumerate() {
        e.data[3 * i..3 * i + 3].copy_from_slice(u);
    }
    Ok(())
}

/// `ComputeMSD::init`: the group's count and mass.
pub fn init(sim: &Sim, groupbit: u32, m: &mut Msd) {
    let members = Members::of(sim, groupbit, None);
    m.nmsd = members.index.len();
    m.masstotal = members.mass();
}

/// `ComputeMSD::compute_vector`.
pub fn vector(sim: &Sim, id: &str, groupbit: u32, m: &Msd) -> Result<[f64; 4]> {
    let d = sim.domain()?;
    let members = Members::of(sim, groupbit, None);
    let cm = if m.com {
        members.xcm(m.masstotal)
    } else {
        crate::atoms::V3::zeros()
    };
    let a = &sim.atoms;
    let r = match a.extra(&format!("compute:{id}")) {
        Some(e) if e.data.len() == 3 * a.len() => &e.data,
        _ => {
            return Err(crate::error::Diag::new(
                "compute msd has lost its reference positions (the atoms were replaced since it was defined): define it again",
            )
            .word(id))
        }
    };
    let mut s = [0.0; 4];
    for &i in &members.index {
        let u = d.unmap(&a.x[i], &a.image[i]);
        let dx = u.x - cm.x - r[3 * i];
        let dy = u.y - cm.y - r[3 * i + 1];
        let dz = u.z - cm.z - r[3 * i + 2];
        s[0] += dx * dx;
        s[1] += dy * dy;
        s[2] += dz * dz;
        s[3] += dx * dx + dy * dy + dz * dz;
    }
    if m.nmsd > 0 {
        for v in &mut s {
            *v /= m.nmsd as f64;
        }
    }
    Ok(s)
}
