//! `create_box` (doc `create_box.rst`): the simulation box from a region.

use super::settings::no_box_yet;
use crate::domain::Domain;
use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::sim::Sim;

pub fn create_box(sim: &mut Sim, a: &Args) -> Result<()> {
    no_box_yet(sim, "create_box")?;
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
    sim.sys.domain = Some(Domain::new(lo, hi, sim.boundary));
    sim.ntypes = n;
    sim.out.line(&format!(
        "Created orthogonal box = ({} {} {}) to ({} {} {})",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    ));
    Ok(())
}
