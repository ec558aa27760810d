//! `compute`: the compute styles, each in its own file with its table entry ([`ComputeEntry`]),
//! the trait every style implements ([`ComputeStyle`]: LAMMPS's `Compute` base class) and the
//! compute layer ([`eval`]) that thermo, formulas, dumps, `fix ave/*`, `compute reduce` and the
//! plan call to read a compute by its ID, without naming its style: its shape flags, its
//! scalar, vector, per-atom and local values, its degrees of freedom, its run setup, what it
//! needs the force computation to sum.
//!
//! LAMMPS creates three computes at start, `thermo_temp` (temp), `thermo_press` (pressure) and
//! `thermo_pe` (pe), which thermo output uses; sable does the same so that `compute_modify
//! thermo_temp ...` works as in LAMMPS.

pub mod attr;
pub mod cells;
pub mod chunk_atom;
pub mod com;
pub mod contact_atom;
pub mod coord_atom;
pub mod displace_atom;
pub mod erotate_sphere;
pub mod eval;
pub mod ke;
pub mod local;
pub mod msd;
pub mod pair_local;
pub mod pe;
pub mod pressure;
pub mod property_atom;
pub mod property_local;
pub mod reduce;
pub mod stress_atom;
pub mod table;
pub mod temp;
pub mod temp_sphere;

use crate::atoms::Atoms;
use crate::engine::force::Needs;
use crate::engine::system::System;
use crate::error::{Diag, Origin, Result};
use crate::fix::Reads;
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::StyleInfo;
use std::any::Any;

/// The table entry of a compute style, next to its code in the style's file: its documentation
/// and its constructor (LAMMPS's `ComputeStyle(name, class)` macro).
pub struct ComputeEntry {
    pub info: StyleInfo,
    /// Parse the words after the style name and do what LAMMPS's constructor does with the
    /// deck (check the IDs it names, store reference positions): the compute's state, or an
    /// error naming the word.
    pub create: fn(&mut dyn Pointers, &ComputeArgs) -> Result<Box<dyn ComputeStyle>>,
}

/// What a compute constructor is given beside the deck: the compute's ID and group, and the
/// words after the style name.
pub struct ComputeArgs<'a> {
    pub id: &'a str,
    pub group: &'a str,
    pub groupbit: u32,
    /// the words after the style name
    pub args: &'a Args<'a>,
    /// where the command is, for [`ComputeArgs::plain`]
    pub origin: &'a Origin,
}

impl ComputeArgs<'_> {
    /// An error of the deck rather than of the style's words (a compute it names does not
    /// exist, there is no box): given under `compute`, where errors of the words are given under
    /// `compute STYLE`.
    pub fn plain(&self, e: Diag) -> Diag {
        e.in_command(self.origin, "compute")
    }

    /// The owner name of its per-atom column in [`crate::atoms::Atoms::extra`].
    pub(crate) fn extra_key(&self) -> String {
        column_owner(self.id)
    }
}

/// The owner name of the per-atom column of compute `id` (displace/atom, msd: their reference
/// positions) in [`crate::atoms::Atoms::extra`]; the style reaches it by the handle it got.
pub(crate) fn column_owner(id: &str) -> String {
    format!("compute:{id}")
}

/// What a compute gives its readers (LAMMPS's `scalar_flag`, `size_vector`,
/// `size_peratom_cols`, `size_local_cols`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    pub scalar: bool,
    /// length of the global vector, 0 for none
    pub vector: usize,
    /// per-atom values: Some(0) a per-atom vector, Some(n) n columns, None none
    pub peratom: Option<usize>,
    /// local values (a row per pair): Some(0) a local vector, Some(n) n columns, None none
    pub local: Option<usize>,
}

impl Shape {
    /// A global scalar only (`scalar` true) or nothing yet (false): the base the styles add to.
    pub const fn scalar(scalar: bool) -> Shape {
        Shape {
            scalar,
            vector: 0,
            peratom: None,
            local: None,
        }
    }

    /// Columns of `n` values: a vector (0) for one, else `n` columns.
    pub const fn columns(n: usize) -> usize {
        if n == 1 {
            0
        } else {
            n
        }
    }
}

/// The `compute_modify` settings of a compute that counts degrees of freedom (LAMMPS
/// `Compute::extra_dof`, `dynamic_user`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DofSettings {
    /// `extra/dof N`: removed from the count (LAMMPS's default: the dimension)
    pub extra_dof: f64,
    /// `dynamic/dof yes`: the count is made again at every evaluation, not only at run setup
    pub dynamic: bool,
}

impl Default for DofSettings {
    fn default() -> Self {
        DofSettings::for_dimension(3)
    }
}

impl DofSettings {
    /// LAMMPS `Compute::Compute` and `reset_extra_dof`: extra/dof is the dimension (the
    /// `dimension` command resets it on the computes that exist, such as `thermo_temp`).
    pub fn for_dimension(dimension: usize) -> DofSettings {
        DofSettings {
            extra_dof: dimension as f64,
            dynamic: false,
        }
    }
}

/// A compute style: its shape flags and the values it computes when a reader invokes it, with
/// defaults meaning "gives nothing of the kind". The evaluations take the deck as
/// [`Pointers`] (a compute
/// reads atoms, the box, the neighbour pairs, other computes and variables), with this compute
/// taken out of it while they run ([`with_compute`]); the compute layer ([`eval`]) checks the
/// shape before it calls them.
pub trait ComputeStyle: ComputeBase + std::fmt::Debug + Send + Sync + 'static {
    // --- what it gives

    /// What its readers may read (LAMMPS `scalar_flag`, `size_vector`, `size_peratom_cols`,
    /// `local_flag`).
    fn shape(&self) -> Shape;
    /// Its global scalar (`idx` None) or vector element `idx` is extensive: thermo divides it by
    /// the atom count under `thermo_modify norm yes` (LAMMPS `extscalar`, `extvector`).
    fn extensive(&self, _idx: Option<usize>) -> bool {
        false
    }
    /// It computes a temperature: `thermo_modify temp`, `velocity temp` and `compute
    /// pressure` may use it (LAMMPS `tempflag`).
    fn tempflag(&self) -> bool {
        false
    }
    /// The degrees of freedom of a temperature compute, as last counted (LAMMPS `dof`): the
    /// kinetic energy of thermo `ke` and the kinetic term of a pressure.
    fn dof(&self) -> f64 {
        0.0
    }
    /// Its `compute_modify extra/dof` and `dynamic/dof` settings, if it counts degrees of
    /// freedom.
    fn dof_settings(&mut self) -> Option<&mut DofSettings> {
        None
    }

    /// Take `id` as its temperature compute (LAMMPS `reset_extra_compute_fix`, which
    /// `thermo_modify temp` calls on the thermo pressure): false if it has none.
    fn reset_temperature(&mut self, _id: &str) -> bool {
        false
    }

    // --- run setup and new atoms

    /// Run setup (LAMMPS `init` and `setup`): count degrees of freedom, group atoms and masses;
    /// an error stops the run before it starts.
    fn init(&mut self, _sim: &dyn Pointers, _c: &ComputeInfo) -> Result<()> {
        Ok(())
    }
    /// Atoms `first..` were just created (LAMMPS `set_arrays`): give them their column values.
    fn set_arrays(&self, _sys: &mut System, _c: &ComputeInfo, _first: usize) {}

    // --- evaluation, when a reader invokes it

    fn compute_scalar(&mut self, _sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<f64> {
        Err(c.gives_no("global scalar"))
    }
    /// The whole global vector.
    fn compute_vector(&mut self, _sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        Err(c.gives_no("global vector"))
    }
    /// The per-atom values, atom-major, `max(1, columns)` per atom (atoms out of the group 0).
    fn compute_peratom(&mut self, _sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        Err(c.gives_no("per-atom values"))
    }
    /// The local values, row-major, `max(1, columns)` per row.
    fn compute_local(&mut self, _sim: &mut dyn Pointers, c: &ComputeInfo) -> Result<Vec<f64>> {
        Err(c.gives_no("local values"))
    }

    // --- for the plan

    /// What it needs the force computation to sum (torques, the pair virial, the per-atom
    /// virial), beside what the quantities it [`reads`](ComputeStyle::reads) need.
    fn needs(&self) -> Needs {
        Needs::default()
    }
    /// What else of the deck it reads when it is evaluated (its temperature compute, its
    /// inputs).
    fn reads(&self) -> Vec<Reads<'_>> {
        Vec::new()
    }
}

impl Clone for Box<dyn ComputeStyle> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The `clone_box`, `as_any` and `as_any_mut` of a style that is `Clone`.
/// What every compute style has without writing it: a copy of itself and its own type (for
/// `as_style`), given to every `ComputeStyle` that is `Clone`.
pub trait ComputeBase {
    fn clone_box(&self) -> Box<dyn ComputeStyle>;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: ComputeStyle + Clone> ComputeBase for T {
    fn clone_box(&self) -> Box<dyn ComputeStyle> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// A compute as the deck defined it: who it is (ID, group, style) and its style's state.
#[derive(Clone, Debug)]
pub struct Compute {
    pub info: ComputeInfo,
    /// the style's state and evaluations
    pub state: Box<dyn ComputeStyle>,
}

/// The identity of a compute, what its evaluations may name in messages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ComputeInfo {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: String,
}

impl ComputeInfo {
    /// The owner name of its per-atom column in [`crate::atoms::Atoms::extra`] (uncompute
    /// removes it by that name).
    pub(crate) fn extra_key(&self) -> String {
        column_owner(&self.id)
    }

    fn gives_no(&self, what: &str) -> Diag {
        Diag::new(format!(
            "compute {} ({}) computes no {what}",
            self.id, self.style
        ))
        .word(self.id.clone())
    }
}

impl std::ops::Deref for Compute {
    type Target = ComputeInfo;
    fn deref(&self) -> &ComputeInfo {
        &self.info
    }
}

impl Compute {
    /// What this compute gives its readers.
    pub fn shape(&self) -> Shape {
        self.state.shape()
    }

    /// An extensive global scalar (`idx` None) or vector element (thermo divides it by the atom
    /// count under `thermo_modify norm yes`): energies, and the sums of `compute reduce`
    /// (LAMMPS `extscalar`, `extvector`).
    pub fn extensive(&self, idx: Option<usize>) -> bool {
        self.state.extensive(idx)
    }

    /// The style's state as its own type, for the few places that read one style's settings
    /// (`fix ave/chunk` reading its chunk/atom compute).
    pub(crate) fn as_style<T: 'static>(&self) -> Option<&T> {
        self.state.as_any().downcast_ref()
    }

    pub fn as_style_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.state.as_any_mut().downcast_mut()
    }
}

/// A style with nothing: what stands in a compute's place while it is evaluated (its shape
/// kept, so that what its readers checked still holds).
#[derive(Clone, Debug)]
struct Taken(Shape);

impl ComputeStyle for Taken {
    fn shape(&self) -> Shape {
        self.0
    }
}

/// Run `f` on compute `id` with the deck, the compute taken out of it meanwhile (as LAMMPS's
/// computes read the rest of the deck through the `LAMMPS` pointer); a compute that reads
/// itself (through a variable) is an error, not an endless loop.
pub(crate) fn with_compute<R>(
    sim: &mut dyn Pointers,
    id: &str,
    f: impl FnOnce(&mut dyn ComputeStyle, &mut dyn Pointers, &ComputeInfo) -> Result<R>,
) -> Result<R> {
    let Some(c) = sim.computes_mut().get_mut(id) else {
        return Err(Diag::new("no compute with this ID").word(id));
    };
    if c.state.as_any().is::<Taken>() {
        return Err(Diag::new(format!(
            "compute {id} reads itself (through the values it is computed from)"
        ))
        .word(id));
    }
    let shape = c.state.shape();
    // state and identity moved out, not copied: this runs at every evaluation
    let mut state = std::mem::replace(&mut c.state, Box::new(Taken(shape)));
    let info = std::mem::take(&mut c.info);
    let r = f(state.as_mut(), sim, &info);
    if let Some(c) = sim.computes_mut().get_mut(id) {
        c.state = state;
        c.info = info;
    }
    r
}

/// Per-atom columns of computes that start from the atom's creation (compute displace/atom: the
/// reference is the position at insertion, as LAMMPS's `set_arrays`).
pub fn set_arrays(sim: &mut dyn Pointers, first: usize) {
    if sim.sys().domain.is_none() {
        return;
    }
    let p = sim.parts();
    for c in p.computes.values() {
        c.state.set_arrays(p.sys, &c.info, first);
    }
}

/// LAMMPS `ComputeTemp::compute_scalar`: sum m v^2 / (dof kB), 0 with no degree of freedom.
pub fn temperature(atoms: &Atoms, groupbit: u32, dof: f64, boltz: f64) -> f64 {
    let tfactor = if dof > 0.0 { 1.0 / (dof * boltz) } else { 0.0 };
    sum_mv2(atoms, groupbit) * tfactor
}

/// sum m v^2 over the group (twice the kinetic energy, mvv2e = 1)
pub(crate) fn sum_mv2(atoms: &Atoms, groupbit: u32) -> f64 {
    let mut t = 0.0;
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit != 0 {
            let v = &atoms.v[i];
            t += (v.x * v.x + v.y * v.y + v.z * v.z) * atoms.rmass[i];
        }
    }
    t
}

/// The atoms of the group (LAMMPS `group->count`).
pub(crate) fn group_count(atoms: &Atoms, groupbit: u32) -> usize {
    atoms.mask.iter().filter(|&&m| m & groupbit != 0).count()
}
