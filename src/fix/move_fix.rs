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
use crate::commands::args::Args;
use crate::domain::Domain;
use crate::error::{Diag, Result};
use crate::sim::Sim;

#[derive(Clone, Debug, PartialEq)]
pub enum MoveStyle {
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
pub struct Move {
    pub style: MoveStyle,
    /// the step the fix was defined (or restored from a restart file)
    pub time_origin: i64,
}

/// The values of the variables of a `variable` style at this step (None: NULL).
#[derive(Clone, Copy, Debug, Default)]
pub struct Values {
    pub d: [Option<f64>; 3],
    pub v: [Option<f64>; 3],
}

const XYZ: [&str; 3] = ["x", "y", "z"];

impl Move {
    /// `fix ID group move STYLE args [units box|lattice]` (`a`: the words after `move`).
    pub fn parse(a: &Args, sim: &Sim) -> Result<Move> {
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
        if sim.dimension == 2 {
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
            let s = sim.lattice.spacing;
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
            time_origin: sim.sys.step,
        })
    }

    /// Which components this fix sets (the others are integrated as `fix nve`).
    pub fn prescribed(&self) -> [bool; 3] {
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
    pub fn describe(&self) -> String {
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
    pub fn set_arrays(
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
    pub fn initial_integrate(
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
    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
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

/// The run's checks (LAMMPS `FixMove::init`): each variable exists and is equal-style.
pub fn check(sim: &Sim) -> Result<()> {
    for f in sim.fixes.values() {
        let crate::fix::FixKind::Move(m) = &f.kind else {
            continue;
        };
        for (name, what) in m.variables() {
            let word = format!("v_{name}");
            match sim.vars.map.get(&name) {
                None => {
                    let mut d = Diag::new(format!(
                        "no variable with this name ({what} of fix move): define it with 'variable {name} equal ...'"
                    ))
                    .word(word);
                    if let Some(h) =
                        crate::error::did_you_mean(&name, sim.vars.map.keys().map(|s| s.as_str()))
                    {
                        d = d.help(h);
                    }
                    return Err(d.in_command(&f.origin, "fix move"));
                }
                Some(v) if v.style() != "equal" => {
                    return Err(Diag::new(format!(
                        "{what} of fix move must be an equal-style variable, not {}-style",
                        v.style()
                    ))
                    .word(word)
                    .in_command(&f.origin, "fix move"))
                }
                Some(_) => {}
            }
        }
    }
    Ok(())
}

/// `initial_integrate` of the fix at index `k` of `sim.fixes`: the variables evaluated at this
/// step, then the atoms moved.
pub fn initial_integrate(sim: &mut Sim, k: usize) -> Result<()> {
    let mut vals = Values::default();
    let (names, origin) = {
        let f = &sim.fixes[k];
        let crate::fix::FixKind::Move(m) = &f.kind else {
            return Ok(());
        };
        match &m.style {
            MoveStyle::Variable { d, v } => (Some((d.clone(), v.clone())), f.origin.clone()),
            _ => (None, f.origin.clone()),
        }
    };
    if let Some((d, v)) = names {
        for c in 0..3 {
            if let Some(n) = &d[c] {
                vals.d[c] = Some(eval(sim, n, &origin)?);
            }
            if let Some(n) = &v[c] {
                vals.v[c] = Some(eval(sim, n, &origin)?);
            }
        }
    }
    let (step, dt) = (sim.sys.step, sim.sys.dt);
    let f = &sim.fixes[k];
    let crate::fix::FixKind::Move(m) = &f.kind else {
        return Ok(());
    };
    let key = f.extra_key();
    let Some(e) = sim.sys.atoms.extra.iter().position(|e| e.owner == key) else {
        return Ok(());
    };
    let xo = std::mem::take(&mut sim.sys.atoms.extra[e].data);
    let domain = sim.sys.domain.as_ref().expect("run needs a box");
    m.initial_integrate(&mut sim.sys.atoms, f.groupbit, &xo, domain, step, dt, &vals);
    sim.sys.atoms.extra[e].data = xo;
    Ok(())
}

fn eval(sim: &mut Sim, name: &str, origin: &crate::error::Origin) -> Result<f64> {
    let step = sim.sys.step;
    crate::input::variables::compute_equal(sim, name)
        .map_err(|e| e.in_command(origin, "fix move").at_step(step))
}

/// At definition: the unwrapped positions of the group's atoms now (zero for the others).
pub fn store_xoriginal(sim: &mut Sim, id: &str) {
    let Some(f) = sim.fixes.get(id) else { return };
    let (key, groupbit) = (f.extra_key(), f.groupbit);
    let Some(domain) = sim.sys.domain.clone() else {
        return;
    };
    let a = &sim.sys.atoms;
    let xo: Vec<V3> = (0..a.len())
        .map(|i| {
            if a.mask[i] & groupbit != 0 {
                domain.unmap(&a.x[i], &a.image[i])
            } else {
                V3::zeros()
            }
        })
        .collect();
    let e = sim.sys.atoms.extra_mut(&key, 3);
    for (i, u) in xo.iter().enumerate() {
        e.data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
    }
}

/// Atoms `first..` were just created (`fix pour`, `create_atoms`): each fix move gives those of
/// its group their `xoriginal` (LAMMPS `set_arrays`).
pub fn new_atoms(sim: &mut Sim, first: usize) -> Result<()> {
    if first >= sim.sys.atoms.len() {
        return Ok(());
    }
    let Some(domain) = sim.sys.domain.clone() else {
        return Ok(());
    };
    let (step, dt) = (sim.sys.step, sim.sys.dt);
    for f in sim.fixes.values() {
        let crate::fix::FixKind::Move(m) = &f.kind else {
            continue;
        };
        let key = f.extra_key();
        let Some(e) = sim.sys.atoms.extra.iter().position(|e| e.owner == key) else {
            continue;
        };
        for i in first..sim.sys.atoms.len() {
            if sim.sys.atoms.mask[i] & f.groupbit == 0 {
                continue;
            }
            let u = m
                .set_arrays(&sim.sys.atoms.x[i], &sim.sys.atoms.image[i], &domain, step, dt)
                .ok_or_else(|| {
                    Diag::new(format!(
                        "atom {} is created in group {} of fix {} move variable after the fix was defined: LAMMPS cannot add atoms to fix move variable",
                        sim.sys.atoms.tag[i], f.group, f.id
                    ))
                    .in_command(&f.origin, "fix move")
                    .at_step(step)
                })?;
            sim.sys.atoms.extra[e].data[3 * i..3 * i + 3].copy_from_slice(&[u.x, u.y, u.z]);
        }
    }
    Ok(())
}
