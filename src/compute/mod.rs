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
use indexmap::IndexMap;
use std::any::Any;
use std::sync::OnceLock;

pub use stress_atom::{modern_stress_atom, STRESS_ATOM_KEYWORDS};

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

/// Every compute style of sable, in the order of docs/commands.md.
const ENTRIES: &[&ComputeEntry] = &[
    &temp::ENTRY,
    &temp_sphere::ENTRY,
    &pe::ENTRY,
    &pressure::ENTRY,
    &ke::ENTRY,
    &erotate_sphere::ENTRY,
    &stress_atom::ENTRY,
    &displace_atom::ENTRY,
    &msd::ENTRY,
    &com::ENTRY,
    &reduce::ENTRY,
    &property_atom::ENTRY,
    &contact_atom::ENTRY,
    &coord_atom::ENTRY,
    &pair_local::ENTRY,
    &property_local::ENTRY,
    &chunk_atom::ENTRY,
];

/// The compute styles by name, gathered from the entries of their files.
pub fn styles() -> &'static IndexMap<&'static str, &'static ComputeEntry> {
    static T: OnceLock<IndexMap<&'static str, &'static ComputeEntry>> = OnceLock::new();
    T.get_or_init(|| ENTRIES.iter().map(|e| (e.info.name, *e)).collect())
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
    /// `extra/dof N`: removed from the count (LAMMPS's default: the dimension, 3)
    pub extra_dof: f64,
    /// `dynamic/dof yes`: the count is made again at every evaluation, not only at run setup
    pub dynamic: bool,
}

impl Default for DofSettings {
    fn default() -> Self {
        DofSettings {
            extra_dof: 3.0,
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
    /// Create `compute ID group style args` from its table entry (`a`: the words from the style
    /// on); errors in the words of a known style name the style: "compute stress/atom: ...".
    pub fn create(
        sim: &mut dyn Pointers,
        id: &str,
        group: &str,
        groupbit: u32,
        a: &Args,
    ) -> Result<Compute> {
        let style = a.word(0, "a compute style")?;
        let entry = entry(style)?;
        let ca = ComputeArgs {
            id,
            group,
            groupbit,
            args: &a.from(1),
            origin: a.origin,
        };
        let state = (entry.create)(sim, &ca)
            .map_err(|e| e.in_command(a.origin, &format!("compute {style}")))?;
        Ok(Compute {
            info: ComputeInfo {
                id: id.to_string(),
                group: group.to_string(),
                groupbit,
                style: style.to_string(),
            },
            state,
        })
    }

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

/// The computes LAMMPS creates at start (with its Output class), which thermo output uses:
/// `thermo_temp` (temp), `thermo_press` (pressure on thermo_temp) and `thermo_pe` (pe), on
/// group `all`.
pub fn defaults() -> [Compute; 3] {
    let make = |id: &str, style: &str, state: Box<dyn ComputeStyle>| Compute {
        info: ComputeInfo {
            id: id.to_string(),
            group: "all".into(),
            groupbit: 1,
            style: style.to_string(),
        },
        state,
    };
    [
        make("thermo_temp", "temp", Box::<temp::Temp>::default()),
        make(
            "thermo_press",
            "pressure",
            Box::new(pressure::Pressure::new("thermo_temp")),
        ),
        make("thermo_pe", "pe", Box::new(pe::Pe)),
    ]
}

/// The entry of compute style `style`, or the error LAMMPS users get for a style sable does not
/// have ("does not support ... yet") or does not know (with the closest name).
pub fn entry(style: &str) -> Result<&'static ComputeEntry> {
    if let Some(e) = styles().get(style) {
        return Ok(e);
    }
    if NOT_YET.contains(&style) {
        return Err(Diag::new("sable does not support this compute style yet")
            .word(style)
            .help("see docs/commands.md"));
    }
    let mut d = Diag::new(format!(
        "unknown compute style: expected one of {}",
        styles().keys().copied().collect::<Vec<_>>().join(", ")
    ))
    .word(style);
    if let Some(h) = crate::error::did_you_mean(style, styles().keys().copied()) {
        d = d.help(h);
    }
    Err(d)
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

/// Compute styles LAMMPS has that sable does not implement yet.
/// (LAMMPS 22 Jul 2025, from its documentation lists and `lmp -h`; accelerated variants such as
/// `/omp` or `/kk` and styles LAMMPS itself has removed are left out.)
pub const NOT_YET: &[&str] = &[
    "ackland/atom",
    "adf",
    "aggregate/atom",
    "angle",
    "angle/local",
    "angmom/chunk",
    "ave/sphere/atom",
    "basal/atom",
    "body/local",
    "bond",
    "bond/local",
    "born/matrix",
    "centro/atom",
    "centroid/stress/atom",
    "chunk/spread/atom",
    "cluster/atom",
    "cna/atom",
    "cnp/atom",
    "com/chunk",
    "composition/atom",
    "count/type",
    "damage/atom",
    "dihedral",
    "dihedral/local",
    "dilatation/atom",
    "dipole",
    "dipole/chunk",
    "dipole/tip4p",
    "dipole/tip4p/chunk",
    "dpd",
    "dpd/atom",
    "edpd/temp/atom",
    "efield/atom",
    "efield/wolf/atom",
    "entropy/atom",
    "erotate/asphere",
    "erotate/rigid",
    "erotate/sphere/atom",
    "event/displace",
    "fabric",
    "fep",
    "fep/ta",
    "force/tally",
    "fragment/atom",
    "gaussian/grid/local",
    "global/atom",
    "group/group",
    "gyration",
    "gyration/chunk",
    "gyration/shape",
    "gyration/shape/chunk",
    "heat/flux",
    "heat/flux/tally",
    "heat/flux/virial/tally",
    "hexorder/atom",
    "hma",
    "improper",
    "improper/local",
    "inertia/chunk",
    "ke/atom",
    "ke/atom/eff",
    "ke/eff",
    "ke/rigid",
    "mliap",
    "momentum",
    "msd/chunk",
    "msd/nongauss",
    "nbond/atom",
    "omega/chunk",
    "orientorder/atom",
    "pace",
    "pair",
    "pe/atom",
    "pe/mol/tally",
    "pe/tally",
    "plasticity/atom",
    "pod/atom",
    "pod/global",
    "pod/local",
    "podd/atom",
    "pressure/alchemy",
    "pressure/cylinder",
    "pressure/uef",
    "property/chunk",
    "property/grid",
    "ptm/atom",
    "rattlers/atom",
    "rdf",
    "reaxff/atom",
    "reduce/chunk",
    "reduce/region",
    "rheo/property/atom",
    "rigid/local",
    "saed",
    "slcsa/atom",
    "slice",
    "smd/contact/radius",
    "smd/damage",
    "smd/hourglass/error",
    "smd/internal/energy",
    "smd/plastic/strain",
    "smd/plastic/strain/rate",
    "smd/rho",
    "smd/tlsph/defgrad",
    "smd/tlsph/dt",
    "smd/tlsph/num/neighs",
    "smd/tlsph/shape",
    "smd/tlsph/strain",
    "smd/tlsph/strain/rate",
    "smd/tlsph/stress",
    "smd/triangle/vertices",
    "smd/ulsph/effm",
    "smd/ulsph/num/neighs",
    "smd/ulsph/strain",
    "smd/ulsph/strain/rate",
    "smd/ulsph/stress",
    "smd/vol",
    "sna/atom",
    "sna/grid",
    "sna/grid/local",
    "snad/atom",
    "snap",
    "snav/atom",
    "sph/e/atom",
    "sph/rho/atom",
    "sph/t/atom",
    "spin",
    "stress/cartesian",
    "stress/cylinder",
    "stress/mop",
    "stress/mop/profile",
    "stress/spherical",
    "stress/tally",
    "tdpd/cc/atom",
    "temp/asphere",
    "temp/body",
    "temp/chunk",
    "temp/com",
    "temp/cs",
    "temp/deform",
    "temp/deform/eff",
    "temp/drude",
    "temp/eff",
    "temp/partial",
    "temp/profile",
    "temp/ramp",
    "temp/region",
    "temp/region/eff",
    "temp/rotate",
    "temp/uef",
    "ti",
    "torque/chunk",
    "vacf",
    "vacf/chunk",
    "vcm/chunk",
    "viscosity/cos",
    "voronoi/atom",
    "xrd",
];
