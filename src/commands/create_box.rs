//! `create_box` (doc `create_box.rst`): the simulation box from a region.

use super::settings::no_box_yet;
use crate::domain::Domain;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

pub fn create_box(sim: &mut Sim, a: &Args) -> Result<()> {
    no_box_yet(sim, "create_box")?;
    if sim.dimension == 2 && sim.boundary[2][0] != crate::domain::Bound::Periodic {
        return Err(Diag::new(
            "a 2d simulation needs a periodic z: boundary ... p (LAMMPS: Cannot run 2d simulation with nonperiodic Z dimension)",
        ));
    }
    if sim.atom_style.is_none() {
        sim.atom_style = Some("sphere".into());
        sim.note_once("no atom_style given: using atom_style sphere");
    }
    let n = a.int_min(0, 1, "the number of atom types")? as usize;
    let rid = a.word(1, "a region ID")?;
    let r = sim.region(rid)?.clone();
    let mut k = 2;
    while k < a.len() {
        let w = a.word(k, "a keyword")?;
        if w.starts_with("extra/") {
            a.int_min(k + 1, 0, "a count")?;
            k += 2;
        } else {
            return Err(a.unknown_keyword(k, &["extra/bond/per/atom", "extra/special/per/atom"]));
        }
    }
    // LAMMPS create_box: the region's extent (a region without one is refused)
    let Some((lo, hi)) = r.bbox() else {
        return Err(Diag::new(
            "create_box needs a region with a bounding box (a side out cylinder has none)",
        )
        .word(rid));
    };
    for d in 0..3 {
        if hi[d] - lo[d] >= 1.0e19 {
            return Err(
                Diag::new("create_box needs a bounded region: INF bounds are not allowed")
                    .word(rid),
            );
        }
    }
    if sim.dimension == 2 && (lo[2] >= 0.0 || hi[2] <= 0.0) {
        return Err(Diag::new(format!(
            "in 2d the box's z bounds must straddle 0, where every atom sits; region {rid} spans z {} to {} (LAMMPS: Create_box region zlo/zhi for 2d simulation must straddle 0.0)",
            lo[2], hi[2]
        ))
        .word(rid));
    }
    sim.sys.domain = Some(Domain::new(lo, hi, sim.boundary).with_dimension(sim.dimension));
    sim.ntypes = n;
    sim.out.line(&format!(
        "Created orthogonal box = ({} {} {}) to ({} {} {})",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    ));
    Ok(())
}
