//! `fix property/atom mol [ghost yes|no]`: molecule IDs for an atom style without them (doc
//! `fix_property_atom.rst`, LAMMPS `src/fix_property_atom.cpp`), what `fix rigid/small molecule`
//! groups atoms by and what `fix pour mol` numbers its molecules with.
//!
//! A per-atom column of integers kept as floats (exact below 2^53), 0 for the atoms there are
//! when the fix is defined and for atoms created without a molecule (LAMMPS `set_arrays`), moved
//! with the atoms and kept in restart files. `ghost yes` is accepted (sable has no ghost atoms).
//! The other properties (`q`, `rmass`, `temperature`, `heatflow`, `i_name`, `d_name`, ...) are
//! not yet.

use crate::atoms::ColumnId;
use crate::error::{Diag, Result};
use crate::fix::{ColumnSpec, FixArgs, FixEntry, FixStyle};
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "property/atom",
        status: Status::Partial,
        summary: "molecule IDs for atom style sphere (`mol`)",
        usage: "fix ID group property/atom mol [ghost yes|no]",
        notes: "`mol` only: a per-atom molecule ID (0 by default), kept in restart files, read \
        by `fix rigid/small molecule` and set by `fix pour mol`; `ghost` accepted (no ghost \
        atoms in sable); `q`, `rmass`, `temperature`, `heatflow`, `i_`/`d_`/`i2_`/`d2_` \
        custom properties not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    let a = f.args;
    if a.is_empty() {
        return Err(Diag::new(
            "expected a property: mol (LAMMPS: Illegal fix property/atom command)",
        ));
    }
    let mut mol = false;
    let mut k = 0;
    while k < a.len() {
        match a.word(k, "a property or keyword")? {
            "mol" => {
                if mol {
                    return Err(Diag::new("mol is given twice").word("mol"));
                }
                if molecule_column_fix(sim).is_some_and(|id| id != f.id) {
                    return Err(Diag::new(
                        "molecule IDs are already defined by another fix property/atom (LAMMPS: Fix property/atom mol when atom_style already has molecule attribute)",
                    )
                    .word("mol"));
                }
                mol = true;
                k += 1;
            }
            "ghost" => {
                a.yes_no(k + 1, "ghost")?;
                k += 2;
            }
            w @ ("q" | "rmass" | "temperature" | "heatflow") => {
                return Err(Diag::new(format!(
                    "fix property/atom {w} is not supported yet (sable has mol only)"
                ))
                .word(w))
            }
            w if w.starts_with("i_")
                || w.starts_with("d_")
                || w.starts_with("i2_")
                || w.starts_with("d2_") =>
            {
                return Err(Diag::new(
                    "custom per-atom properties are not supported yet (sable has mol only)",
                )
                .word(w))
            }
            _ => return Err(a.unknown_keyword(k, &["mol", "ghost"])),
        }
    }
    if !mol {
        return Err(Diag::new("expected a property before the keywords: mol"));
    }
    Ok(Box::new(PropertyAtom { mol }))
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PropertyAtom {
    pub mol: bool,
}

impl FixStyle for PropertyAtom {
    /// LAMMPS's fix sets `dynamic_group_allow`
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn setmask(&self) -> u32 {
        0
    }
    fn column(&self) -> Option<ColumnSpec> {
        Some(ColumnSpec {
            width: 1,
            restart: true,
        })
    }
}

/// The ID of the fix that holds the molecule IDs, if any.
fn molecule_column_fix(sim: &dyn Pointers) -> Option<String> {
    sim.fixes()
        .values()
        .find(|f| f.as_style::<PropertyAtom>().is_some_and(|p| p.mol))
        .map(|f| f.id.clone())
}

/// The column of molecule IDs (LAMMPS `atom->molecule`), if a `fix property/atom mol` defines
/// it.
pub(crate) fn molecule_column(sim: &dyn Pointers) -> Option<ColumnId> {
    sim.fixes()
        .values()
        .find(|f| f.as_style::<PropertyAtom>().is_some_and(|p| p.mol))
        .and_then(|f| f.column)
}
