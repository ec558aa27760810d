//! `molecule ID file [keywords]`: read a molecule template ([`crate::molecule`]), as LAMMPS's
//! `Molecule::command`, and print its summary.

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::molecule::{Molecule, MoleculeOptions};
use crate::pointers::Pointers;
use crate::sim::Sim;

pub fn molecule(sim: &mut Sim, a: &Args) -> Result<()> {
    let id = a.word(0, "a molecule template ID")?;
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(Diag::new(
            "molecule template IDs may contain only letters, digits and underscores",
        )
        .word(id));
    }
    let file = a.word(1, "a molecule file name")?.to_string();
    if file.ends_with(".json") {
        return Err(Diag::new(
            "JSON molecule files are not supported yet: write the native format (title, N atoms, Coords, Types, Diameters, Masses)",
        )
        .word(file));
    }
    let mut opts = MoleculeOptions::default();
    let mut k = 2;
    while k < a.len() {
        match a.word(k, "a keyword")? {
            "offset" => {
                opts.toffset =
                    a.int_range(k + 1, 0, i32::MAX as i64, "the atom type offset")? as i32;
                for j in 2..=5 {
                    a.int_min(k + j, 0, "a type offset")?;
                }
                k += 6;
            }
            "toff" => {
                opts.toffset =
                    a.int_range(k + 1, 0, i32::MAX as i64, "the atom type offset")? as i32;
                k += 2;
            }
            "boff" | "aoff" | "doff" | "ioff" => {
                a.int_min(k + 1, 0, "a type offset")?;
                k += 2;
            }
            "scale" => {
                opts.scale = a.positive(k + 1, "the scale factor")?;
                k += 2;
            }
            w if !["offset", "toff", "scale"].contains(&w) && !w.is_empty() => {
                return Err(Diag::new(
                    "sable reads one file per molecule template: a set of files (several molecules under one ID) is not supported yet",
                )
                .word(w)
                .help("expected a keyword: offset, toff, boff, aoff, doff, ioff, scale"));
            }
            _ => return Err(a.unknown_keyword(k, &["offset", "toff", "scale"])),
        }
    }
    if sim.molecules.contains_key(id) {
        return Err(Diag::new(
            "a molecule template with this ID already exists (LAMMPS: Reuse of molecule template ID)",
        )
        .word(id));
    }
    let text = crate::input::text::read(&file, "cannot open the molecule file")?;
    let ntypes = if sim.sys.domain.is_some() {
        sim.ntypes
    } else {
        0
    };
    let m = Molecule::parse(id, &file, &text.text, opts, sim.dimension, ntypes)?;
    sim.line(&m.stats());
    sim.molecules.insert(id.to_string(), std::sync::Arc::new(m));
    Ok(())
}
