//! `fix`: the fix styles, each in its own file with its table entry ([`FixEntry`]), the trait
//! every style implements ([`FixStyle`]: LAMMPS's `Fix` base class) and the per-hook lists the
//! engine calls in LAMMPS's order (`Verlet::run`: initial_integrate, pre_exchange on rebuild
//! steps, post_force, final_integrate, end_of_step), as LAMMPS's `Modify::list_init` builds
//! them from each fix's `setmask`. The engine never names a style: it calls the hooks a fix's
//! mask lists and asks its capabilities (integrates time, adds energy, next step it inserts on,
//! largest radius it inserts, frozen group, restart state).

pub mod addforce;
pub mod ave_atom;
pub mod ave_chunk;
pub mod ave_time;
pub mod balance;
pub mod enforce2d;
pub mod every;
pub mod freeze;
pub mod granular;
pub mod gravity;
pub mod move_fix;
pub mod nve;
pub mod nve_sphere;
pub mod pour;
pub mod print;
pub mod property_atom;
pub mod rigid_small;
pub mod setforce;
pub mod table;
pub mod viscous;
pub mod wall_gran;
pub mod wall_gran_region;

use crate::atoms::ColumnId;
use crate::compute::eval::PerAtomRef;
use crate::engine::system::System;
use crate::error::{Diag, Origin, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::StyleInfo;
use indexmap::IndexMap;
use std::any::Any;

/// The hooks a fix asks to be called at (LAMMPS `FixConst`, returned by `Fix::setmask`).
pub mod mask {
    pub(crate) const INITIAL_INTEGRATE: u32 = 1 << 0;
    pub(crate) const PRE_EXCHANGE: u32 = 1 << 1;
    pub(crate) const POST_FORCE: u32 = 1 << 2;
    pub(crate) const FINAL_INTEGRATE: u32 = 1 << 3;
    pub(crate) const END_OF_STEP: u32 = 1 << 4;
    /// sable's own: `prepare` (evaluate the deck's variables) before each of its hooks
    pub(crate) const PREPARE: u32 = 1 << 5;
    /// LAMMPS `PRE_NEIGHBOR` (and `setup_pre_neighbor`): after the wrap and sort of a rebuild,
    /// before the list build
    pub(crate) const PRE_NEIGHBOR: u32 = 1 << 6;
    /// a `setup` of its own at the run's setup force call (LAMMPS `Fix::setup`, called in fix
    /// order with the other fixes' setup, which for the force fixes is their `post_force`)
    pub(crate) const SETUP: u32 = 1 << 7;
}

/// The table entry of a fix style, next to its code in the style's file: its documentation
/// and its constructor (LAMMPS's `FixStyle(name, class)` macro).
pub struct FixEntry {
    pub info: StyleInfo,
    /// Parse the words after the style name: the fix's state, or an error naming the word.
    pub create: fn(&mut dyn Pointers, &FixArgs) -> Result<Box<dyn FixStyle>>,
}

/// What a fix constructor is given beside the deck: the fix's ID and group, and the words
/// after the style name.
pub struct FixArgs<'a> {
    pub id: &'a str,
    pub group: &'a str,
    pub groupbit: u32,
    /// the words after the style name
    pub args: &'a Args<'a>,
    /// `fix ID group style`, as written (for the modern form of a legacy command)
    pub header: &'a str,
}

/// The per-step values a hook is given: LAMMPS's `update->ntimestep`, `update->dt`, the fix's
/// group bit and per-atom column, and what the plan decided for the step.
pub struct StepCtx {
    pub step: i64,
    pub dt: f64,
    pub groupbit: u32,
    /// the fix's per-atom column, if it registered one ([`FixStyle::column`])
    pub column: Option<ColumnId>,
    /// false on the setup force call (no history increment, as LAMMPS's `setup` with
    /// `history_update = 0`)
    pub update: bool,
    /// torques and angular velocities are integrated (the plan's `rotation`)
    pub rotation: bool,
    /// angular velocity enters the contacts (the plan's `omega`)
    pub omega: bool,
    /// set by a wall when an atom's centre went through it: the engine stops the run and names
    /// the cause
    pub crossed: Option<Crossing>,
    /// warnings to print once the hook is done
    pub warnings: Vec<String>,
}

impl StepCtx {
    /// The context of a hook call outside the Verlet step (definition, run setup, new atoms):
    /// everything computed, no history increment.
    pub fn new(step: i64, dt: f64, groupbit: u32, column: Option<ColumnId>) -> StepCtx {
        StepCtx {
            step,
            dt,
            groupbit,
            column,
            update: false,
            rotation: true,
            omega: true,
            crossed: None,
            warnings: Vec::new(),
        }
    }
}

/// An atom whose centre went through a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// the atom's index
    pub index: usize,
    /// the dimension of the wall's normal
    pub dim: usize,
    /// where the wall is along it
    pub wall: f64,
}

/// A per-atom column a fix keeps (LAMMPS `grow_arrays` with `restart_peratom`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ColumnSpec {
    /// values per atom
    pub width: usize,
    /// kept in restart files and taken back by a fix of the same ID and style; otherwise
    /// (fix ave/atom) the column starts at zero at each definition
    pub restart: bool,
}

/// A fix's global state in a restart file (LAMMPS `Fix::write_restart`): the time origin of a
/// moving wall or of `fix move`, under a key that says what it is the origin of.
#[derive(Clone, Debug, PartialEq)]
pub struct RestartState {
    pub key: String,
    pub time_origin: i64,
}

/// What a fix reads of the deck when it acts, for the plan (which quantities must be computed
/// on which steps).
pub enum Reads<'a> {
    Compute(&'a str),
    Variable(&'a str),
    PerAtom(&'a PerAtomRef),
    /// text with `$name` and `$(formula)` substitutions
    Text(&'a str),
}

/// When a fix reads what [`FixStyle::reads`] lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReadsWhen {
    /// on the steps it acts on ([`FixStyle::acts_on`]): an output fix
    ItsSteps,
    /// on every step (fix move's variables)
    EveryStep,
}

/// A fix style: its hooks (called when its [`FixStyle::setmask`] lists them, in definition
/// order) and its capabilities, with defaults meaning "does nothing of the kind". The hooks
/// the engine calls work on the [`System`]; the few that read the deck (variables, computes,
/// regions, other fixes: run setup, `prepare`, `end_of_step`) take the deck as
/// [`Pointers`](crate::pointers::Pointers), with this fix taken out of it while they run.
pub trait FixStyle: FixBase + std::fmt::Debug + Send + Sync + 'static {
    /// The hooks this fix is called at ([`mask`]).
    fn setmask(&self) -> u32;

    // --- hooks, in the order of a step

    /// The run's checks, before its plan (LAMMPS `Fix::init` errors a user can act on).
    fn init(&self, _sim: &dyn Pointers, _f: &FixInfo) -> Result<()> {
        Ok(())
    }

    /// Run setup (LAMMPS `init` and `setup`), with the deck: schedules start again, regions
    /// and gravity are taken as they are now.
    fn setup_run(&mut self, _sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        Ok(())
    }
    /// Right before its hook `hook` ([`mask`]), with the deck: evaluate the variables the hook
    /// uses, as LAMMPS evaluates them inside the hook (the state as the fixes before this one
    /// left it). Called when its mask has [`mask::PREPARE`].
    fn prepare(&mut self, _sim: &mut dyn Pointers, _f: &FixInfo, _hook: u32) -> Result<()> {
        Ok(())
    }
    fn initial_integrate(&mut self, _sys: &mut System, _c: &mut StepCtx) -> Result<()> {
        Ok(())
    }
    /// On a rebuild step, before the periodic wrap: insert atoms (fix pour). Returns the index
    /// of the first new atom, if it created any.
    fn pre_exchange(&mut self, _sys: &mut System, _c: &mut StepCtx) -> Result<Option<usize>> {
        Ok(None)
    }
    /// On a rebuild step after the wrap and the sort, before the list build (LAMMPS
    /// `pre_neighbor`); `setup`: at the run's setup (LAMMPS `setup_pre_neighbor`).
    fn pre_neighbor(&mut self, _sys: &mut System, _c: &mut StepCtx, _setup: bool) -> Result<()> {
        Ok(())
    }
    /// At the run's setup, after the forces, in fix order among the `post_force` fixes' setup
    /// calls (LAMMPS `Fix::setup`); mask [`mask::SETUP`].
    fn setup(&mut self, _sys: &mut System, _c: &mut StepCtx) -> Result<()> {
        Ok(())
    }
    fn post_force(&mut self, _sys: &mut System, _c: &mut StepCtx) -> Result<()> {
        Ok(())
    }
    /// A molecule an inserting fix has just created for this fix (LAMMPS `set_molecule`).
    fn set_molecule(
        &mut self,
        _sys: &mut System,
        _m: &crate::engine::system::NewMolecule,
    ) -> Result<()> {
        Ok(())
    }
    fn final_integrate(&mut self, _sys: &mut System, _c: &mut StepCtx) -> Result<()> {
        Ok(())
    }
    /// After final_integrate, before output, with the deck (the output fixes sample, average
    /// and write); also called at run setup, as LAMMPS's output fixes do in `setup`.
    fn end_of_step(&mut self, _sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        Ok(())
    }
    /// Atoms `first..` were just created (LAMMPS `set_arrays`): give them their column values.
    fn set_arrays(
        &self,
        _sys: &mut System,
        _c: &StepCtx,
        _first: usize,
        _f: &FixInfo,
    ) -> Result<()> {
        Ok(())
    }

    // --- capabilities

    /// May act on a dynamic group (LAMMPS `dynamic_group_allow`); a run refuses any other fix
    /// of one.
    fn dynamic_group_allow(&self) -> bool {
        false
    }
    /// Integrates positions and velocities (LAMMPS `time_integrate`).
    fn time_integrate(&self) -> bool {
        false
    }
    /// Integrates angular velocity too (so the plan computes torques).
    fn integrates_omega(&self) -> bool {
        false
    }
    /// Sets the positions and velocities of its atoms (a motion prescribed, not integrated).
    fn prescribes_motion(&self) -> bool {
        false
    }
    /// The degrees of freedom it removes from the temperature of the atoms of `groupbit`
    /// (LAMMPS `dof_flag` and `Fix::dof`): the constraints of rigid bodies.
    fn dof(&self, _sys: &System, _groupbit: u32) -> f64 {
        0.0
    }
    /// It has a 2d hook of its own that `fix enforce2d` must come after (LAMMPS
    /// `enforce2d_flag`: the rigid-body fixes).
    fn enforce2d_flag(&self) -> bool {
        false
    }
    /// The molecule template it uses (LAMMPS `extract("onemol")`), by ID.
    fn molecule_template(&self) -> Option<&str> {
        None
    }
    /// Puts energy into the system (a moving wall, a prescribed motion): why the run's energy
    /// watch is off.
    fn energy_input(&self, _id: &str) -> Option<String> {
        None
    }
    /// The acceleration it adds to every atom of its group (fix gravity).
    fn gravity(&self) -> Option<[f64; 3]> {
        None
    }
    /// Holds its group still; the granular pairs take the other bead's mass as effective mass
    /// (LAMMPS `freeze_group_bit`).
    fn freezes(&self) -> bool {
        false
    }
    /// The next step it must rebuild the neighbor lists on (LAMMPS `next_reneighbor`).
    fn next_reneighbor(&self) -> Option<i64> {
        None
    }
    /// The largest radius of the atoms it will insert (LAMMPS `extract("radius")` of fix pour).
    fn max_insert_radius(&self) -> Option<f64> {
        None
    }
    /// The per-atom column it keeps.
    fn column(&self) -> Option<ColumnSpec> {
        None
    }
    /// Does it store per-atom quantities (LAMMPS: a fix registered with `Atom::add_callback`,
    /// which `replicate` refuses)? Its column, if any; fix wall/gran and wall/gran/region say
    /// yes even without one, as LAMMPS's register their per-atom arrays with or without a
    /// contact history.
    fn stores_peratom(&self) -> bool {
        self.column().is_some()
    }
    /// Fill its column for the atoms there are when it is defined (fix move: `xoriginal`);
    /// zero by default.
    fn init_column(&self, _sys: &mut System, _c: &StepCtx) {}
    /// Its time origin (the step its motion starts from), for the restart compatibility check.
    fn time_origin(&self) -> Option<i64> {
        None
    }
    /// What it keeps in restart files.
    fn restart_state(&self) -> Option<RestartState> {
        None
    }
    /// Take back the state of a restart file (`same_step`: the run resumes on the file's step):
    /// whether it took it, and a note for the log.
    fn restart(
        &mut self,
        _state: &RestartState,
        _same_step: bool,
        _step: i64,
        _id: &str,
    ) -> (bool, Option<String>) {
        (false, None)
    }
    /// (global scalar?, global vector length): what `f_ID` and `f_ID[i]` read.
    fn global_shape(&self) -> (bool, usize) {
        (false, 0)
    }
    /// The global scalar (None) or vector element (0-based).
    fn global(&self, _idx: Option<usize>) -> f64 {
        0.0
    }
    /// Whether `f_ID[i]` is extensive (thermo divides it by the atom count under `norm yes`).
    fn extensive(&self, _sim: &dyn Pointers, _id: &str, _idx: Option<usize>) -> bool {
        false
    }
    /// Per-atom columns it gives readers (0: a per-atom vector), if any.
    fn peratom_columns(&self) -> Option<usize> {
        None
    }
    /// The interval its averages are made on: readers must read on its multiples.
    fn nfreq(&self) -> Option<i64> {
        None
    }
    /// Whether it acts (samples, writes) on `step`.
    fn acts_on(&self, _step: i64) -> bool {
        false
    }
    /// What it reads of the deck, and when.
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        None
    }
    /// What the plan says of it (`sable check`, the log).
    fn plan_notes(&self, _f: &FixInfo) -> Vec<String> {
        Vec::new()
    }
}

/// What every fix style has without writing it: a copy of itself and its own type (for
/// [`Fix::as_style`]), given to every `FixStyle` that is `Clone`.
pub trait FixBase {
    fn clone_box(&self) -> Box<dyn FixStyle>;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: FixStyle + Clone> FixBase for T {
    fn clone_box(&self) -> Box<dyn FixStyle> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Clone for Box<dyn FixStyle> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// A fix as the deck defined it: who it is (ID, group, style, where) and its style's state.
#[derive(Clone, Debug)]
pub struct Fix {
    pub info: FixInfo,
    /// the style's state and hooks
    pub state: Box<dyn FixStyle>,
}

/// The identity of a fix, what its hooks may name in messages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FixInfo {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: String,
    pub origin: Origin,
    /// the command's words after `fix` (for restart files: whether a resumed run has the same
    /// forces as the run that wrote the file)
    pub text: String,
    /// its per-atom column, once registered
    pub column: Option<ColumnId>,
}

impl std::ops::Deref for Fix {
    type Target = FixInfo;
    fn deref(&self) -> &FixInfo {
        &self.info
    }
}

impl std::ops::DerefMut for Fix {
    fn deref_mut(&mut self) -> &mut FixInfo {
        &mut self.info
    }
}

impl Fix {
    /// The key of this fix's per-atom arrays in [`crate::atoms::Atoms::extra`] (the name
    /// restart files keep them by).
    pub(crate) fn extra_key(&self) -> String {
        format!("fix:{}", self.id)
    }

    /// The style's state as its own type, for the few places that read one style's settings
    /// (pair lubricate and its walls, `sable check`'s scales).
    pub(crate) fn as_style<T: 'static>(&self) -> Option<&T> {
        self.state.as_any().downcast_ref()
    }

    pub fn as_style_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.state.as_any_mut().downcast_mut()
    }

    pub fn has(&self, hook: u32) -> bool {
        self.state.setmask() & hook != 0
    }
}

/// A style with no hooks: what stands in a fix's place while one of its deck hooks runs.
#[derive(Clone, Debug)]
struct Taken;

impl FixStyle for Taken {
    fn setmask(&self) -> u32 {
        0
    }
}

/// Run `hook` on fix `k` with the deck, the fix taken out of it meanwhile (as LAMMPS's fixes
/// read the rest of the deck through the `LAMMPS` pointer).
pub(crate) fn with_fix<R>(
    sim: &mut dyn Pointers,
    k: usize,
    hook: impl FnOnce(&mut dyn FixStyle, &mut dyn Pointers, &FixInfo) -> Result<R>,
) -> Result<R> {
    // state and identity moved out, not copied: this runs at every step for the output fixes
    let fix = &mut sim.fixes_mut()[k];
    let mut state = std::mem::replace(&mut fix.state, Box::new(Taken));
    let info = std::mem::take(&mut fix.info);
    let r = hook(state.as_mut(), sim, &info);
    let fix = &mut sim.fixes_mut()[k];
    fix.state = state;
    fix.info = info;
    r
}

/// The indices of the fixes whose mask has `hook`, in definition order (LAMMPS
/// `Modify::list_init`).
pub(crate) fn hook_list(fixes: &IndexMap<String, Fix>, hook: u32) -> Vec<usize> {
    (0..fixes.len()).filter(|&k| fixes[k].has(hook)).collect()
}

/// The per-hook lists of a run (LAMMPS `Modify::init`: `list_initial_integrate`, ...).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HookLists {
    pub initial_integrate: Vec<usize>,
    pub pre_exchange: Vec<usize>,
    pub post_force: Vec<usize>,
    /// the fixes called at the setup force call, in fix order: `post_force` (their LAMMPS
    /// `setup`) or `setup`
    pub setup: Vec<usize>,
    pub pre_neighbor: Vec<usize>,
    pub final_integrate: Vec<usize>,
    pub end_of_step: Vec<usize>,
}

impl HookLists {
    pub fn new(fixes: &IndexMap<String, Fix>) -> HookLists {
        HookLists {
            initial_integrate: hook_list(fixes, mask::INITIAL_INTEGRATE),
            pre_exchange: hook_list(fixes, mask::PRE_EXCHANGE),
            post_force: hook_list(fixes, mask::POST_FORCE),
            setup: hook_list(fixes, mask::POST_FORCE | mask::SETUP),
            pre_neighbor: hook_list(fixes, mask::PRE_NEIGHBOR),
            final_integrate: hook_list(fixes, mask::FINAL_INTEGRATE),
            end_of_step: hook_list(fixes, mask::END_OF_STEP),
        }
    }
}

/// The degrees of freedom the fixes remove from a temperature of group `groupbit` (LAMMPS
/// `Compute::adjust_dof_fix`).
pub(crate) fn fix_dof(sim: &dyn Pointers, groupbit: u32) -> f64 {
    let sys = sim.sys();
    sim.fixes()
        .values()
        .map(|f| f.state.dof(sys, groupbit))
        .sum()
}

/// The group bit of the fix that freezes atoms (0: none).
pub(crate) fn freeze_bit(sim: &dyn Pointers) -> u32 {
    sim.fixes()
        .values()
        .find(|f| f.state.freezes())
        .map_or(0, |f| f.groupbit)
}

/// The largest radius the first inserting fix will insert (LAMMPS
/// `modify->find_fix_by_style("^pour")`: the first pour fix only).
pub(crate) fn first_insert_radius(sim: &dyn Pointers) -> Option<f64> {
    sim.fixes()
        .values()
        .find_map(|f| f.state.max_insert_radius())
}

/// The total gravity of the deck's fixes.
pub(crate) fn total_gravity(sim: &dyn Pointers) -> [f64; 3] {
    let mut g = [0.0; 3];
    for f in sim.fixes().values() {
        if let Some(a) = f.state.gravity() {
            for k in 0..3 {
                g[k] += a[k];
            }
        }
    }
    g
}

/// Create (truncate) an output file of a fix and write its header (LAMMPS opens the file and
/// writes the header when the fix is defined).
pub(crate) fn create_output_file(
    sim: &mut dyn crate::pointers::Pointers,
    path: &str,
    header: &str,
    what: &str,
) -> crate::error::Result<()> {
    // `sable check` keeps it for the deck's readers, writing nothing
    // (crates/sable-core/src/scratch.rs)
    if crate::scratch::write(path, header.as_bytes(), false) {
        return Ok(());
    }
    crate::pointers::ensure_parent_dir(sim, path, what)?;
    crate::files::lock_for_run(sim.check_mode(), path)?;
    std::fs::write(path, header).map_err(|e| {
        crate::error::Diag::new(format!("cannot open the {what} file: {e}")).word(path)
    })
}

/// Append one output to a fix's file (opened and closed each time: outputs are rare, and
/// nothing stays in a buffer if the run stops).
pub(crate) fn append_output(path: &str, text: &str) -> crate::error::Result<()> {
    use std::io::Write;
    if crate::scratch::write(path, text.as_bytes(), true) {
        return Ok(());
    }
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|e| {
            crate::error::Diag::new(format!("cannot write the output file: {e}")).word(path)
        })
}

fn find<'a>(sim: &'a dyn Pointers, id: &str) -> Result<&'a Fix> {
    sim.fixes().get(id).ok_or_else(|| {
        let mut d = crate::error::Diag::new("no fix with this ID").word(id);
        if let Some(h) = crate::error::did_you_mean(id, sim.fixes().keys().map(|s| s.as_str())) {
            d = d.help(h);
        }
        d
    })
}

/// Per-atom columns of fix `id` (0: a per-atom vector), or an error when it has none.
pub(crate) fn peratom_columns(sim: &dyn Pointers, id: &str) -> Result<usize> {
    let f = find(sim, id)?;
    f.state
        .peratom_columns()
        .ok_or_else(|| Diag::new(format!("fix {id} ({}) gives no per-atom values", f.style)))
}

/// The per-atom values of fix `id` (`fix ave/atom`: its last average). LAMMPS lets only
/// readers on multiples of Nfreq read it (between, the array holds partial sums).
pub fn peratom(sim: &mut dyn Pointers, id: &str) -> Result<crate::compute::eval::PerAtom> {
    let ncols = peratom_columns(sim, id)?;
    let f = find(sim, id)?;
    if let Some(nfreq) = f.state.nfreq() {
        if sim.running() && sim.sys().step % nfreq != 0 {
            return Err(Diag::new(format!(
                "fix {id} ({}) is read on step {}, not a multiple of its Nfreq {nfreq} (LAMMPS: not computed at compatible time)",
                f.style, sim.sys().step
            ))
            .word(id));
        }
    }
    let n = sim.sys().atoms.len();
    let width = ncols.max(1);
    let data = match f.column.and_then(|c| sim.sys().atoms.column(c)) {
        Some(e) if e.data.len() == n * width => e.data.clone(),
        _ => vec![0.0; n * width],
    };
    Ok(crate::compute::eval::PerAtom { ncols, data })
}

/// (global scalar?, global vector length) of fix `id`.
pub(crate) fn global_shape(sim: &dyn Pointers, id: &str) -> Result<(bool, usize)> {
    Ok(find(sim, id)?.state.global_shape())
}

/// `f_ID` (None) or `f_ID[i]` (0-based): a fix's global scalar or vector element. `fix pour`
/// gives the beads inserted so far; `fix ave/time` its last average (0 before the first).
pub fn global(sim: &mut dyn Pointers, id: &str, idx: Option<usize>) -> Result<f64> {
    let f = find(sim, id)?;
    let (scalar, vector) = f.state.global_shape();
    let word = match idx {
        None => format!("f_{id}"),
        Some(i) => format!("f_{id}[{}]", i + 1),
    };
    match idx {
        None if !scalar => {
            return Err(Diag::new(if vector > 0 {
                format!("fix {id} ({}) gives a global vector of {vector}: write f_{id}[1] .. f_{id}[{vector}]", f.style)
            } else {
                format!("fix {id} ({}) computes no global scalar", f.style)
            })
            .word(word))
        }
        Some(i) if i >= vector => {
            return Err(Diag::new(if vector > 0 {
                format!("fix {id} ({}) has a global vector of {vector}: index {} is beyond it", f.style, i + 1)
            } else {
                format!("fix {id} ({}) has no global vector", f.style)
            })
            .word(word))
        }
        _ => {}
    }
    Ok(f.state.global(idx))
}

/// Whether `f_ID` / `f_ID[i]` is extensive (thermo divides it by the atom count under `norm
/// yes`): `fix ave/time` inherits it from its inputs.
pub fn extensive(sim: &dyn Pointers, id: &str, idx: Option<usize>) -> bool {
    sim.fixes()
        .get(id)
        .is_some_and(|f| f.state.extensive(sim, id, idx))
}

/// Run setup of every fix, in definition order (LAMMPS `Modify::init` and `setup`): schedules
/// left behind start again, inserting fixes take the box and gravity, region walls their
/// region as it is now.
pub(crate) fn setup_run(sim: &mut dyn Pointers) -> Result<()> {
    for k in 0..sim.fixes().len() {
        with_fix(sim, k, |st, sim, f| st.setup_run(sim, f))?;
    }
    Ok(())
}

/// `Modify::end_of_step` (after final_integrate, before output), and the fixes' `setup`, which
/// LAMMPS's output fixes make an end_of_step call: every fix of the list, in definition order.
pub(crate) fn end_of_step(sim: &mut dyn Pointers, list: &[usize]) -> Result<()> {
    for &k in list {
        sim.next_read_epoch();
        with_fix(sim, k, |st, sim, f| st.end_of_step(sim, f))?;
    }
    Ok(())
}

/// Atoms `first..` were just created (`fix pour`, `create_atoms`): every fix gives them their
/// column values (LAMMPS `Modify::create_attribute` / `set_arrays`).
pub fn set_arrays(sim: &mut dyn Pointers, first: usize) -> Result<()> {
    if first >= sim.sys().atoms.len() {
        return Ok(());
    }
    let (step, dt) = (sim.sys().step, sim.sys().dt);
    let p = sim.parts();
    for f in p.fixes.values() {
        let c = StepCtx::new(step, dt, f.groupbit, f.column);
        f.state.set_arrays(p.sys, &c, first, &f.info)?;
    }
    Ok(())
}
