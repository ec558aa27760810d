//! `fix move`: prescribed motion of a group (doc `fix_move.rst`, LAMMPS `src/fix_move.cpp`).
//! The module is not called `move`, a Rust keyword.
//!
//! The styles sable implements are `linear Vx Vy Vz`, `wiggle Ax Ay Az period` and `variable
//! v_dx v_dy v_dz v_vx v_vy v_vz` (equal-style variables), with the `units box|lattice` keyword
//! (default lattice; it scales `linear` velocities and `wiggle` amplitudes by the lattice
//! spacings and is ignored by `variable`, as the doc says). `rotate` and `transrot` are not
//! implemented yet.
//!
//! What LAMMPS does, and sable with it:
//!
//! * At definition the fix stores the unwrapped position of each atom of the group (its
//!   per-atom array `xoriginal`, zero for other atoms) and the current step as its time origin;
//!   `delta = (step - time_origin) dt`.
//! * `initial_integrate`, in fix order: for each component that the style prescribes, the
//!   position is set from `xoriginal` (`X0 + V delta`, `X0 + A sin(w delta)` with `w = 2 PI /
//!   period`, `X0 + dx`) and the velocity to its value (`V`, `A w cos(w delta)`, `vx`). A
//!   component left `NULL` is integrated as `fix nve` would (half kick from the force, then
//!   drift). For `variable`, a component with a velocity variable and no displacement variable
//!   gets that velocity and drifts with it (`x += dt v`); a component with a displacement
//!   variable and no velocity variable has its position set and its velocity left as it is.
//!   The new position is brought near the old one across periodic sides (`remap_near`).
//! * `final_integrate`: the second half kick for the `NULL` components only.
//! * Angular velocity is never touched by these styles (LAMMPS updates omega only for
//!   `rotate`/`transrot`): a moved sphere keeps the spin it had. Forces are not read for the
//!   prescribed components, so `fix freeze` on the same atoms (zero force and torque, and the
//!   other bead's mass as effective mass in their contacts) makes a moving wall of beads.
//! * Equal-style variables are evaluated once per step, at `initial_integrate`, with the step
//!   already advanced (LAMMPS `compute_equal`).
//! * Atoms created later in the group (`fix pour`, `create_atoms`) get the position they would
//!   have had at the time origin (`set_arrays`); for `variable` that is an error, as in LAMMPS.
//! * Restart files keep `xoriginal` and the time origin: a fix with the same ID and style defined
//!   after `read_restart` continues the motion (LAMMPS `restart_global`, `restart_peratom`).

use crate::atoms::{Atoms, V3};
use crate::domain::Domain;
use crate::engine::system::System;
use crate::error::{Diag, Result};
use crate::fix::{
    mask, ColumnSpec, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen, RestartState, StepCtx,
};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "move",
        status: Status::Partial,
        summary: "prescribed motion of a group: linear, wiggle, or equal-style variables for displacement and velocity",
        usage: "fix ID group move linear Vx Vy Vz | wiggle Ax Ay Az period | variable v_dx v_dy v_dz v_vx v_vy v_vz [units box|lattice]",
        notes: "styles `linear Vx Vy Vz`, `wiggle Ax Ay Az period`, `variable v_dx v_dy v_dz v_vx \
        v_vy v_vz` (equal-style variables, evaluated once per step at `initial_integrate`), any \
        component `NULL` (integrated as `fix nve`), `units box|lattice` (default lattice, ignored \
        by `variable`). Positions from the unwrapped positions stored at definition (`xoriginal`) \
        and the time origin (the step of the fix), velocities set, brought near the old position \
        across periodic sides (`remap_near`); `variable` with a displacement and no velocity \
        variable places the atom and leaves its velocity, with a velocity and no displacement \
        variable sets the velocity and drifts with it. Angular velocity is never touched (LAMMPS \
        turns beads only for `rotate`). With `fix freeze` on the same atoms: a moving wall of \
        beads. `xoriginal` and the time origin are kept in restart files; atoms created later in \
        the group get their original position (`set_arrays`; an error for `variable`, as LAMMPS). \
        Not yet: `rotate`, `transrot`, atom-style variables, the per-atom array `f_ID[1..3]`",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(Move::parse(f.args, sim)?))
}

/// The key of fix move's time origin in restart files.
const MOVE_ORIGIN: &str = "fix move";

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum MoveStyle {
    /// `linear Vx Vy Vz` (velocities already scaled by the lattice for `units lattice`)
    Linear { v: [Option<f64>; 3] },
    /// `wiggle Ax Ay Az period`; `omega_rotate = 2 PI / period`
    Wiggle {
        a: [Option<f64>; 3],
        period: f64,
        omega_rotate: f64,
    },
    /// `variable v_dx v_dy v_dz v_vx v_vy v_vz`: variable names without `v_`
    Variable {
        d: [Option<String>; 3],
        v: [Option<String>; 3],
    },
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Move {
    pub style: MoveStyle,
    /// the step the fix was defined (or restored from a restart file)
    pub time_origin: i64,
    /// the variables evaluated for this step (`prepare`)
    values: Values,
}

/// The values of the variables of a `variable` style at this step (None: NULL).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Values {
    pub d: [Option<f64>; 3],
    pub v: [Option<f64>; 3],
}

const XYZ: [&str; 3] = ["x", "y", "z"];

impl Move {
    /// `fix ID group move STYLE args [units box|lattice]` (`a`: the words after `move`).
    pub fn parse(a: &Args, sim: &dyn Pointers) -> Result<Move> {
        let style = a.word(0, "a fix move style: linear, wiggle, variable or rotate")?;
        let (mut style, mut k) = match style {
            "linear" => {
                let mut v = [None; 3];
                for (d, vd) in v.iter_mut().enumerate() {
                    *vd = a.f64_or_null(1 + d, &format!("V{} (velocity component)", XYZ[d]))?;
                }
                (MoveStyle::Linear { v }, 4)
            }
            "wiggle" => {
                let mut am = [None; 3];
                for (d, ad) in am.iter_mut().enumerate() {
                    *ad = a.f64_or_null(1 + d, &format!("A{} (amplitude component)", XYZ[d]))?;
                }
                let period = a.positive(4, "the period of the wiggle")?;
                (
                    MoveStyle::Wiggle {
                        a: am,
                        period,
                        // LAMMPS: MY_2PI / period
                        omega_rotate: std::f64::consts::TAU / period,
                    },
                    5,
                )
            }
            "variable" => {
                let mut names: [Option<String>; 6] = Default::default();
                let what = ["v_dx", "v_dy", "v_dz", "v_vx", "v_vy", "v_vz"];
                for (j, n) in names.iter_mut().enumerate() {
                    let w = a.word(
                        1 + j,
                        &format!(
                            "{} (an equal-style variable reference v_name, or NULL)",
                            what[j]
                        ),
                    )?;
                    if w == "NULL" {
                        continue;
                    }
                    match w.strip_prefix("v_") {
                        Some(name) if !name.is_empty() => *n = Some(name.to_string()),
                        _ => {
                            return Err(Diag::new(format!(
                                "expected {} as a variable reference v_name or NULL",
                                what[j]
                            ))
                            .word(w))
                        }
                    }
                }
                let [dx, dy, dz, vx, vy, vz] = names;
                (
                    MoveStyle::Variable {
                        d: [dx, dy, dz],
                        v: [vx, vy, vz],
                    },
                    7,
                )
            }
            "rotate" | "transrot" => {
                return Err(Diag::new(
                    "sable does not support this fix move style yet (linear, wiggle, variable)",
                )
                .word(style))
            }
            s => {
                let valid = ["linear", "wiggle", "rotate", "transrot", "variable"];
                let mut d = Diag::new(
                    "unknown fix move style: expected linear, wiggle, rotate, transrot or variable",
                )
                .word(s);
                if let Some(h) = crate::error::did_you_mean(s, valid.iter().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        };
        // optional keywords
        let mut lattice = true;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                "units" => {
                    lattice = a.choice(k + 1, "units", &["box", "lattice"])? == "lattice";
                    k += 2;
                }
                _ => return Err(a.unknown_keyword(k, &["units"])),
            }
        }
        // 2-d: no motion out of the plane (LAMMPS "Fix move cannot set ... z motion for 2d")
        if sim.dimension() == 2 {
            let bad = match &style {
                MoveStyle::Linear { v } => v[2].is_some_and(|z| z != 0.0),
                MoveStyle::Wiggle { a, .. } => a[2].is_some_and(|z| z != 0.0),
                MoveStyle::Variable { d, v } => d[2].is_some() || v[2].is_some(),
            };
            if bad {
                return Err(Diag::new(
                    "fix move cannot set z motion in a 2d simulation (give NULL or 0 for z)",
                )
                .word(a.get(0).unwrap_or("")));
            }
        }
        // units lattice: velocities and amplitudes in lattice spacings (not for variable)
        if lattice {
            let s = sim.lattice().spacing;
            match &mut style {
                MoveStyle::Linear { v } => {
                    for d in 0..3 {
                        if let Some(x) = &mut v[d] {
                            *x *= s[d];
                        }
                    }
                }
                MoveStyle::Wiggle { a, .. } => {
                    for d in 0..3 {
                        if let Some(x) = &mut a[d] {
                            *x *= s[d];
                        }
                    }
                }
                MoveStyle::Variable { .. } => {}
            }
        }
        Ok(Move {
            style,
            time_origin: sim.sys().step,
            values: Values::default(),
        })
    }

    /// Which components this fix sets (the others are integrated as `fix nve`).
    pub(crate) fn prescribed(&self) -> [bool; 3] {
        let mut p = [false; 3];
        for (d, pd) in p.iter_mut().enumerate() {
            *pd = match &self.style {
                MoveStyle::Linear { v } => v[d].is_some(),
                MoveStyle::Wiggle { a, .. } => a[d].is_some(),
                MoveStyle::Variable { d: dv, v } => dv[d].is_some() || v[d].is_some(),
            };
        }
        p
    }

    /// The names of the variables the fix reads (for the run's checks).
    pub fn variables(&self) -> Vec<(String, &'static str)> {
        let mut out = Vec::new();
        if let MoveStyle::Variable { d, v } = &self.style {
            let what = ["v_dx", "v_dy", "v_dz", "v_vx", "v_vy", "v_vz"];
            for (j, n) in d.iter().chain(v.iter()).enumerate() {
                if let Some(n) = n {
                    out.push((n.clone(), what[j]));
                }
            }
        }
        out
    }

    /// A one-line description for the plan's notes.
    pub(crate) fn describe(&self) -> String {
        let comp = |o: &[Option<f64>; 3]| {
            o.iter()
                .map(|x| x.map_or("NULL".to_string(), |v| format!("{v}")))
                .collect::<Vec<_>>()
                .join(" ")
        };
        match &self.style {
            MoveStyle::Linear { v } => format!("linear velocity ({})", comp(v)),
            MoveStyle::Wiggle { a, period, .. } => {
                format!("wiggle amplitude ({}) period {period}", comp(a))
            }
            MoveStyle::Variable { d, v } => {
                let n = |o: &Option<String>| o.as_ref().map_or("NULL".into(), |s| format!("v_{s}"));
                format!(
                    "variable displacement ({} {} {}) velocity ({} {} {})",
                    n(&d[0]),
                    n(&d[1]),
                    n(&d[2]),
                    n(&v[0]),
                    n(&v[1]),
                    n(&v[2])
                )
            }
        }
    }

    /// `xoriginal` of atom `i` created at `step` (LAMMPS `set_arrays`): its unwrapped position,
    /// moved back to the time origin for `linear` and `wiggle`. None for `variable` after the
    /// time origin.
    pub(crate) fn xoriginal_of(
        &self,
        x: &V3,
        image: &[i32; 3],
        domain: &Domain,
        step: i64,
        dt: f64,
    ) -> Option<V3> {
        let mut xo = domain.unmap(x, image);
        if step == self.time_origin {
            return Some(xo);
        }
        let delta = (step - self.time_origin) as f64 * dt;
        match &self.style {
            MoveStyle::Linear { v } => {
                for d in 0..3 {
                    if let Some(vd) = v[d] {
                        xo[d] -= vd * delta;
                    }
                }
            }
            MoveStyle::Wiggle {
                a, omega_rotate, ..
            } => {
                let sine = (omega_rotate * delta).sin();
                for d in 0..3 {
                    if let Some(ad) = a[d] {
                        xo[d] -= ad * sine;
                    }
                }
            }
            MoveStyle::Variable { .. } => return None,
        }
        Some(xo)
    }

    /// The first half of the step for the group's atoms (LAMMPS `FixMove::initial_integrate`).
    /// `xoriginal`: the fix's per-atom array (3 per atom); `vals`: the variables at this step.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn first_half(
        &self,
        atoms: &mut Atoms,
        groupbit: u32,
        xoriginal: &[f64],
        domain: &Domain,
        step: i64,
        dt: f64,
        vals: &Values,
    ) {
        let dtf = 0.5 * dt; // ftm2v = 1 in the unit systems sable supports
        let dtv = dt;
        let delta = (step - self.time_origin) as f64 * dt;
        // per component: Some((x, v)) sets both, or a rule below
        enum Rule {
            /// x = xoriginal + dx, v = vx
            Set(f64, f64),
            /// x = xoriginal + dx, v unchanged
            Place(f64),
            /// v = vx, x += dt v
            Drive(f64),
            /// as fix nve
            Nve,
        }
        let mut rule = [Rule::Nve, Rule::Nve, Rule::Nve];
        match &self.style {
            MoveStyle::Linear { v } => {
                for d in 0..3 {
                    if let Some(vd) = v[d] {
                        rule[d] = Rule::Set(vd * delta, vd);
                    }
                }
            }
            MoveStyle::Wiggle {
                a, omega_rotate, ..
            } => {
                let arg = omega_rotate * delta;
                let (sine, cosine) = (arg.sin(), arg.cos());
                for d in 0..3 {
                    if let Some(ad) = a[d] {
                        rule[d] = Rule::Set(ad * sine, ad * omega_rotate * cosine);
                    }
                }
            }
            MoveStyle::Variable { .. } => {
                for d in 0..3 {
                    rule[d] = match (vals.d[d], vals.v[d]) {
                        (Some(dx), Some(vx)) => Rule::Set(dx, vx),
                        (Some(dx), None) => Rule::Place(dx),
                        (None, Some(vx)) => Rule::Drive(vx),
                        (None, None) => Rule::Nve,
                    };
                }
            }
        }
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            for (d, r) in rule.iter().enumerate() {
                let (x, v) = (&mut atoms.x[i][d], &mut atoms.v[i][d]);
                match *r {
                    Rule::Set(dx, vx) => {
                        *v = vx;
                        *x = xoriginal[3 * i + d] + dx;
                    }
                    Rule::Place(dx) => *x = xoriginal[3 * i + d] + dx,
                    Rule::Drive(vx) => {
                        *v = vx;
                        *x += dtv * *v;
                    }
                    Rule::Nve => {
                        let dtfm = dtf / atoms.rmass[i];
                        *v += dtfm * atoms.f[i][d];
                        *x += dtv * *v;
                    }
                }
            }
            remap_near(domain, &mut atoms.x[i], &xold);
        }
    }

    /// The second half kick, for the components the fix does not prescribe.
    pub(crate) fn second_half(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let p = self.prescribed();
        if p.iter().all(|&b| b) {
            return;
        }
        let dtf = 0.5 * dt;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            for d in 0..3 {
                if !p[d] {
                    let dtfm = dtf / atoms.rmass[i];
                    atoms.v[i][d] += dtfm * atoms.f[i][d];
                }
            }
        }
    }
}

/// Move `xnew` by whole periods in the periodic dimensions so that it is the image closest to
/// `xold` (LAMMPS `Domain::remap_near`, orthogonal box): a position set from the unwrapped
/// `xoriginal` stays next to where the atom was, and `pbc` wraps it at the next rebuild.
pub fn remap_near(domain: &Domain, xnew: &mut V3, xold: &V3) {
    let prd = domain.prd();
    for d in 0..3 {
        if !domain.periodic(d) {
            continue;
        }
        let (p, half) = (prd[d], 0.5 * prd[d]);
        if !(xnew[d] - xold[d]).is_finite() {
            continue;
        }
        if xnew[d] - xold[d] > p {
            let n = ((xnew[d] - xold[d]) / p) as i64;
            xnew[d] -= n as f64 * p;
        }
        while xnew[d] - xold[d] > half {
            xnew[d] -= p;
        }
        if xold[d] - xnew[d] > p {
            let n = ((xold[d] - xnew[d]) / p) as i64;
            xnew[d] += n as f64 * p;
        }
        while xold[d] - xnew[d] > half {
            xnew[d] += p;
        }
    }
}

impl FixStyle for Move {
    fn setmask(&self) -> u32 {
        let prepare = match self.style {
            MoveStyle::Variable { .. } => mask::PREPARE,
            _ => 0,
        };
        mask::INITIAL_INTEGRATE | mask::FINAL_INTEGRATE | prepare
    }

    /// The run's checks (LAMMPS `FixMove::init`): each variable exists and is equal-style.
    fn init(&self, sim: &dyn Pointers, f: &FixInfo) -> Result<()> {
        for (name, what) in self.variables() {
            let word = format!("v_{name}");
            match sim.variable_style(&name) {
                None => {
                    let mut d = Diag::new(format!(
                        "no variable with this name ({what} of fix move): define it with 'variable {name} equal ...'"
                    ))
                    .word(word);
                    if let Some(h) = crate::error::did_you_mean(&name, sim.variable_names()) {
                        d = d.help(h);
                    }
                    return Err(d.in_command(&f.origin, "fix move"));
                }
                Some(v) if v != "equal" => {
                    return Err(Diag::new(format!(
                        "{what} of fix move must be an equal-style variable, not {v}-style"
                    ))
                    .word(word)
                    .in_command(&f.origin, "fix move"))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// The variables at this step, evaluated as LAMMPS's `initial_integrate` does (the step
    /// already advanced, the state as the fixes before this one left it).
    fn prepare(&mut self, sim: &mut dyn Pointers, f: &FixInfo, hook: u32) -> Result<()> {
        let MoveStyle::Variable { d, v } = &self.style else {
            return Ok(());
        };
        if hook != mask::INITIAL_INTEGRATE {
            return Ok(());
        }
        let step = sim.sys().step;
        let mut eval = |name: &Option<String>| -> Result<Option<f64>> {
            name.as_ref()
                .map(|n| {
                    sim.compute_equal(n)
                        .map_err(|e| e.in_command(&f.origin, "fix move").at_step(step))
                })
                .transpose()
        };
        let mut vals = Values::default();
        for c in 0..3 {
            vals.d[c] = eval(&d[c])?;
            vals.v[c] = eval(&v[c])?;
        }
        self.values = vals;
        Ok(())
    }

    fn initial_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        let Some(col) = c.column else {
            return Ok(());
        };
        let xo = sys.atoms.take_column(col);
        let domain = sys.domain.as_ref().expect("run needs a box");
        self.first_half(
            &mut sys.atoms,
            c.groupbit,
            &xo,
            domain,
            c.step,
            c.dt,
            &self.values,
        );
        sys.atoms.put_column(col, xo);
        Ok(())
    }

    fn final_integrate(&mut self, sys: &mut System, c: &mut StepCtx) -> Result<()> {
        self.second_half(&mut sys.atoms, c.groupbit, c.dt);
        Ok(())
    }

    /// Atoms `first..` of the group get their `xoriginal` (LAMMPS `set_arrays`).
    fn set_arrays(&self, sys: &mut System, c: &StepCtx, first: usize, f: &FixInfo) -> Result<()> {
        let (Some(col), Some(domain)) = (c.column, sys.domain.clone()) else {
            return Ok(());
        };
        for i in first..sys.atoms.len() {
            if sys.atoms.mask[i] & c.groupbit == 0 {
                continue;
            }
            let u = self
                .xoriginal_of(&sys.atoms.x[i], &sys.atoms.image[i], &domain, c.step, c.dt)
                .ok_or_else(|| {
                    Diag::new(format!(
                        "atom {} is created in group {} of fix {} move variable after the fix was defined: LAMMPS cannot add atoms to fix move variable",
                        sys.atoms.tag[i], f.group, f.id
                    ))
                    .in_command(&f.origin, "fix move")
                    .at_step(c.step)
                })?;
            if let Some(e) = sys.atoms.column_mut(col) {
                e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
            }
        }
        Ok(())
    }

    fn time_integrate(&self) -> bool {
        true
    }
    fn prescribes_motion(&self) -> bool {
        true
    }
    fn energy_input(&self, id: &str) -> Option<String> {
        Some(format!("fix {id} move drives atoms"))
    }
    /// `xoriginal`, kept in restart files.
    fn column(&self) -> Option<ColumnSpec> {
        Some(ColumnSpec {
            width: 3,
            restart: true,
        })
    }
    /// At definition: the unwrapped positions of the group's atoms now (zero for the others).
    fn init_column(&self, sys: &mut System, c: &StepCtx) {
        let (Some(col), Some(domain)) = (c.column, sys.domain.clone()) else {
            return;
        };
        let a = &sys.atoms;
        let xo: Vec<V3> = (0..a.len())
            .map(|i| {
                if a.mask[i] & c.groupbit != 0 {
                    domain.unmap(&a.x[i], &a.image[i])
                } else {
                    V3::zeros()
                }
            })
            .collect();
        if let Some(e) = sys.atoms.column_mut(col) {
            for (i, u) in xo.iter().enumerate() {
                e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
            }
        }
    }
    fn time_origin(&self) -> Option<i64> {
        Some(self.time_origin)
    }
    /// LAMMPS writes its time origin to the file (`write_restart`).
    fn restart_state(&self) -> Option<RestartState> {
        Some(RestartState {
            key: MOVE_ORIGIN.to_string(),
            time_origin: self.time_origin,
        })
    }
    /// LAMMPS `FixMove::restart`: the time origin of the file, whatever the step now.
    fn restart(
        &mut self,
        st: &RestartState,
        _same_step: bool,
        _step: i64,
        _id: &str,
    ) -> (bool, Option<String>) {
        self.time_origin = st.time_origin;
        (true, None)
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        let MoveStyle::Variable { d, v } = &self.style else {
            return None;
        };
        let names = d.iter().chain(v).flatten().map(|n| Reads::Variable(n));
        Some((ReadsWhen::EveryStep, names.collect()))
    }
    fn plan_notes(&self, f: &FixInfo) -> Vec<String> {
        let free: Vec<&str> = XYZ
            .iter()
            .zip(self.prescribed())
            .filter(|(_, p)| !p)
            .map(|(c, _)| *c)
            .collect();
        vec![format!(
            "fix {} move: group {} follows {} from step {}{}; spins kept as they are (LAMMPS turns beads only for rotate); energy input, so the run's energy watch is off",
            f.id,
            f.group,
            self.describe(),
            self.time_origin,
            if free.is_empty() {
                String::new()
            } else {
                format!(" ({} integrated as fix nve)", free.join(", "))
            }
        )]
    }
}
