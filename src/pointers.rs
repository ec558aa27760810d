//! [`Pointers`]: what a style reaches of the deck (LAMMPS's `Pointers` class, src/pointers.h,
//! which every style derives from to reach `atom`, `domain`, `force`, `modify`, `update`,
//! `input->variable`).
//!
//! The deck ([`crate::sim::Sim`]) implements it; the styles (fixes, computes, pair styles) and
//! the outputs take `&mut dyn Pointers` instead of the deck itself, so that nothing below the
//! deck names it (issue 18): the dependency points from the deck down to this trait. Its
//! methods are called at hook granularity (once per fix or compute and step), never per atom or
//! per pair: a loop over atoms takes its columns once, before the loop.

use crate::compute::Compute;
use crate::domain::{Boundary, Lattice, Region};
use crate::engine::system::System;
use crate::error::Result;
use crate::fix::Fix;
use crate::group::Groups;
use crate::pair::gran_hooke_history::GranPair;
use crate::pair::hybrid::Hybrid;
use crate::pair::lubricate::Lubricate;
use crate::pair::PairStyle;
use crate::units::Units;
use indexmap::IndexMap;

/// The deck as a style sees it. Reads are methods; the few writes go through the `_mut`
/// methods or [`Pointers::parts`] (several parts borrowed at once).
pub trait Pointers {
    // --- Atom, Domain, Update, Neighbor: what the engine steps

    fn sys(&self) -> &System;
    fn sys_mut(&mut self) -> &mut System;
    fn units(&self) -> Units;
    fn dimension(&self) -> usize;
    /// the number of atom types (LAMMPS `atom->ntypes`)
    fn ntypes(&self) -> usize;
    fn atom_style(&self) -> Option<&str>;
    fn boundary(&self) -> &Boundary;
    fn lattice(&self) -> &Lattice;
    fn groups(&self) -> &Groups;
    fn regions(&self) -> &IndexMap<String, Region>;
    /// Region `id`, or the error naming the defined ones.
    fn region(&self, id: &str) -> Result<&Region>;
    /// LAMMPS `Region::prematch`: a moving region's variables evaluated now.
    fn prematch_region(&mut self, id: &str) -> Result<()>;
    /// Molecule template `id` (LAMMPS `atom->find_molecule`), or the error naming the defined
    /// ones.
    fn molecule(&self, id: &str) -> Result<std::sync::Arc<crate::molecule::Molecule>>;

    // --- Force

    /// The pair style (LAMMPS `force->pair`).
    fn pair_style(&self) -> Option<&dyn PairStyle>;
    /// The granular contact law of the pair style, alone or a hybrid's sub-style.
    fn gran(&self) -> Option<&GranPair> {
        self.pair_style().and_then(crate::pair::find)
    }
    /// The pair style's lubrication, alone or a hybrid's sub-style.
    fn lub(&self) -> Option<&Lubricate> {
        self.pair_style().and_then(crate::pair::find)
    }
    /// The pair style's sub-styles, if it is a hybrid.
    fn pair_hybrid(&self) -> Option<&Hybrid> {
        self.pair_style().and_then(crate::pair::find)
    }
    fn newton_pair(&self) -> bool;
    /// `comm_style tiled` (LAMMPS `comm->style == Comm::TILED`).
    fn comm_tiled(&self) -> bool;
    fn comm_vel(&self) -> bool;
    /// pair virial (xx yy zz xy xz yz) of the current step, when output needed it
    fn virial(&self) -> Option<[f64; 6]>;
    /// per-atom pair virial of the current step, when a dumped stress/atom needs it
    fn vatom(&self) -> Option<&[[f64; 6]]>;

    // --- Modify

    fn fixes(&self) -> &IndexMap<String, Fix>;
    fn fixes_mut(&mut self) -> &mut IndexMap<String, Fix>;
    fn computes(&self) -> &IndexMap<String, Compute>;
    fn computes_mut(&mut self) -> &mut IndexMap<String, Compute>;
    /// The count of the readers of computes so far (`Sim::read_epoch`).
    fn read_epoch(&self) -> u64;
    /// A new reader of computes starts (LAMMPS `Modify::clearstep_compute`).
    fn next_read_epoch(&mut self);

    // --- the run

    fn running(&self) -> bool;
    /// runs so far
    fn nruns(&self) -> usize;
    /// `sable check`: commands are validated and recorded, nothing is written
    fn check_mode(&self) -> bool;
    /// in check mode, the bead sample of the previous run
    fn check_bead(&self) -> Option<Bead>;
    /// make output folders that do not exist
    fn create_dirs(&self) -> bool;

    // --- messages (LAMMPS `utils::logmesg`, `Error::warning`)

    /// A line on the screen and in the log.
    fn line(&mut self, text: &str);
    /// A one-line note, printed once per distinct text.
    fn note_once(&mut self, text: &str);
    fn warn(&mut self, text: &str);
    /// A warning printed once per distinct text.
    fn warn_once(&mut self, text: &str);

    // --- Input and Variable

    /// The style word of variable `name` (`equal`, `atom`, `vector`, ...), if it exists.
    fn variable_style(&self, name: &str) -> Option<&'static str>;
    /// The names of the variables, for suggestions.
    fn variable_names(&self) -> Vec<&str>;
    /// LAMMPS `Variable::compute_equal` of variable `name`.
    fn compute_equal(&mut self, name: &str) -> Result<f64>;
    /// LAMMPS `Variable::compute_atom`: one value per atom.
    fn compute_atom(&mut self, name: &str) -> Result<Vec<f64>>;
    /// LAMMPS `Variable::compute_vector`.
    fn compute_vector(&mut self, name: &str) -> Result<Vec<f64>>;
    /// An equal-style variable as thermo and dumps read it (`v_name`).
    fn evaluate_equal(&mut self, name: &str) -> Result<f64>;
    /// A formula as text (`v_name[i]` ...).
    fn evaluate_text(&mut self, text: &str) -> Result<f64>;
    /// Text with `$x`, `${name}` and `$(formula)` substituted (LAMMPS `Input::substitute`).
    fn substitute(&mut self, text: &str) -> Result<String>;

    /// Several parts at once, for code that writes one while it reads another.
    fn parts(&mut self) -> Parts<'_>;
}

/// Disjoint borrows of the parts of the deck a style or an output writes.
pub struct Parts<'a> {
    pub sys: &'a mut System,
    pub units: &'a mut Units,
    pub units_set: &'a mut bool,
    pub atom_style: &'a mut Option<String>,
    pub dimension: &'a mut usize,
    pub boundary: &'a mut Boundary,
    pub newton_pair: &'a mut bool,
    pub comm_vel: &'a mut bool,
    pub ntypes: &'a mut usize,
    pub groups: &'a mut Groups,
    pub regions: &'a mut IndexMap<String, Region>,
    pub pair: &'a mut Option<Box<dyn PairStyle>>,
    pub fixes: &'a mut IndexMap<String, Fix>,
    pub computes: &'a mut IndexMap<String, Compute>,
}

/// Equal-style as the styles that read a number take it (`equal`, `internal`, `timer`).
pub(crate) fn is_equal_style(style: &str) -> bool {
    matches!(style, "equal" | "internal" | "timer")
}

/// One value per atom (`atom`, `atomfile`).
pub(crate) fn is_per_atom_style(style: &str) -> bool {
    matches!(style, "atom" | "atomfile")
}

/// Check (and create, with a note) the folder a file will be written into. LAMMPS only finds a
/// missing folder when it first writes there, which for a restart file can be hours into a run.
pub(crate) fn ensure_parent_dir(
    sim: &mut dyn Pointers,
    path: &str,
    what: &str,
) -> crate::error::Result<()> {
    if sim.check_mode() {
        return Ok(());
    }
    let p = std::path::Path::new(path);
    if let Some(dir) = p.parent() {
        if !dir.as_os_str().is_empty() && !dir.exists() {
            if sim.create_dirs() {
                std::fs::create_dir_all(dir).map_err(|e| {
                    crate::error::Diag::new(format!(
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
                return Err(crate::error::Diag::new(format!(
                    "the folder {} for {what} does not exist",
                    dir.display()
                ))
                .word(path));
            }
        }
    }
    Ok(())
}

/// A typical bead of the deck: from its atoms, else from what `fix pour` will insert.
#[derive(Clone, Debug)]
pub struct Bead {
    pub d: f64,
    pub m: f64,
    /// atoms now plus atoms still to be poured
    pub count: f64,
}
