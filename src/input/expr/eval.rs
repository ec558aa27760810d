//! Evaluation of the AST: what the engine provides ([`ExprContext`]) and the arithmetic of
//! operators, math functions and reductions, with LAMMPS's checks.

use crate::printf::c_format;

use super::ast::{BinaryOp, Index, MaskFn, Node, NodeKind, Reduction, Span, UnaryOp, VectorSource};
use super::functions::{unknown_name_message, MathFn};
use super::ExprError;

// ============================================================================================
// What the engine provides
// ============================================================================================

/// The timestep state that ramp(), stagger(), logfreq*(), stride*(), vdisplace(), swiggle()
/// and cwiggle() read (LAMMPS `update->ntimestep`, `beginstep`, `endstep`, `whichflag`, `dt`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// Current timestep.
    pub step: i64,
    /// First step of the current run (or of the last run, between runs; `run N start M`
    /// moves it). 0 before any run.
    pub begin: i64,
    /// Last step of the current run (or the `stop` value of `run N stop M`).
    pub end: i64,
    /// True during a run or minimization; ramp() returns its first argument otherwise.
    pub running: bool,
    /// Timestep size.
    pub dt: f64,
    /// True if a fix dt/reset exists: vdisplace/swiggle/cwiggle are then an error.
    pub dt_reset: bool,
}

/// Everything a formula needs that is not arithmetic. Every method has a default that means
/// "not available in this context" (an error for the formula that uses it).
///
/// Error strings returned by the engine are passed on as the message of the [`ExprError`],
/// with the position of the item that asked.
pub trait ExprContext {
    /// A thermo keyword (step, time, atoms, dt, ke, pe, etotal, temp, press, vol, lx, xlo, ...,
    /// cpu, elapsed, ...). `None` = not a thermo keyword: the evaluator then reports an unknown
    /// name with a suggestion. LAMMPS errors with "Variable evaluation before simulation box is
    /// defined" when no box exists yet: return that as `Some(Err(..))`.
    fn thermo(&mut self, keyword: &str) -> Option<Result<f64, String>> {
        let _ = keyword;
        None
    }

    /// `v_name`. Note that LAMMPS passes equal-style (and index/string/...) variables through
    /// text: the value is printed with `%.15g` and read back, so `v_a` carries only 15
    /// significant digits (see [`equal_style_round_trip`]); internal-style variables are read
    /// directly. A non-numeric string value is the error "Non-numeric variable value".
    fn variable(&mut self, name: &str) -> Result<f64, String> {
        Err(format!("variable '{name}' is not available here"))
    }

    /// `v_name[i]`: element i (1-based) of a vector-style variable, or the value of atom ID i
    /// of an atom-style/atomfile-style variable.
    fn variable_vector_element(&mut self, name: &str, index: u64) -> Result<f64, String> {
        let _ = index;
        Err(format!("variable '{name}' is not available here"))
    }

    /// `c_ID` (`index` None: global scalar) or `c_ID[i]` (element i of the global vector).
    fn compute(&mut self, id: &str, index: Option<u64>) -> Result<f64, String> {
        let _ = index;
        Err(format!("compute '{id}' is not available here"))
    }

    /// `c_ID[i][j]`: global array element.
    fn compute_array(&mut self, id: &str, row: u64, col: u64) -> Result<f64, String> {
        let _ = (row, col);
        Err(format!("compute '{id}' is not available here"))
    }

    /// `C_ID[atom]` (col None, per-atom vector) or `C_ID[atom][col]` (per-atom array).
    /// LAMMPS gives 0.0 for an atom ID that does not exist (but errors above the largest ID).
    fn compute_peratom(&mut self, id: &str, atom: u64, col: Option<u64>) -> Result<f64, String> {
        let _ = (atom, col);
        Err(format!("compute '{id}' is not available here"))
    }

    /// `f_ID` / `f_ID[i]`.
    fn fix(&mut self, id: &str, index: Option<u64>) -> Result<f64, String> {
        let _ = index;
        Err(format!("fix '{id}' is not available here"))
    }

    /// `f_ID[i][j]`.
    fn fix_array(&mut self, id: &str, row: u64, col: u64) -> Result<f64, String> {
        let _ = (row, col);
        Err(format!("fix '{id}' is not available here"))
    }

    /// `F_ID[atom]` / `F_ID[atom][col]`.
    fn fix_peratom(&mut self, id: &str, atom: u64, col: Option<u64>) -> Result<f64, String> {
        let _ = (atom, col);
        Err(format!("fix '{id}' is not available here"))
    }

    /// A whole global vector, for sum(), min(), max(), ave(), trap(), slope() (the reductions
    /// themselves are done here, as LAMMPS does them).
    fn global_vector(&mut self, source: &VectorSource) -> Result<Vec<f64>, String> {
        let what = match source {
            VectorSource::Compute { id, .. } => format!("compute '{id}'"),
            VectorSource::Fix { id, .. } => format!("fix '{id}'"),
            VectorSource::Variable { name } => format!("vector-style variable '{name}'"),
        };
        Err(format!("{what} is not available here"))
    }

    /// Group function without region: `func` is count, mass, charge, xcm, vcm, fcm, bound,
    /// gyration, ke, angmom, torque, inertia or omega; `args` = `[group]` or `[group, dim]` with
    /// dim already checked (x/y/z, xmin..zmax, xx..xz). LAMMPS errors: "Group {} in variable
    /// formula does not exist".
    fn group_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
        let _ = (func, args);
        None
    }

    /// The region form: same `func` and `args` as [`group_function`](Self::group_function),
    /// for the atoms of the group that are also in `region`.
    fn region_function(
        &mut self,
        func: &str,
        args: &[&str],
        region: &str,
    ) -> Option<Result<f64, String>> {
        let _ = (func, args, region);
        None
    }

    /// `x[123]`-style atom value: `name` is one of [`super::functions::ATOM_VALUES`]. LAMMPS gives 0.0 for an
    /// atom ID that does not exist, errors for an ID above the largest one ("Variable atom ID
    /// is too large") and without an atom map.
    fn atom_value(&mut self, name: &str, atom: u64) -> Result<f64, String> {
        let _ = atom;
        Err(format!("atom property '{name}' is not available here"))
    }

    /// `d_name[atom]`, `i2_name[atom][col]`, ... (`name` with its prefix).
    fn custom_atom_value(
        &mut self,
        name: &str,
        atom: u64,
        col: Option<u64>,
    ) -> Result<f64, String> {
        let _ = (atom, col);
        Err(format!(
            "Invalid custom atom property reference {name} in variable formula"
        ))
    }

    /// One uniform deviate in [0,1) from the equal-style RanMars generator. LAMMPS creates
    /// that generator on first use with `seed` and ignores the seed afterwards; the seed is
    /// checked (> 0, else "Invalid math function in variable formula") only at creation.
    fn random_uniform(&mut self, seed: i32) -> Result<f64, String> {
        let _ = seed;
        Err("random() needs the random-number generator, which is not available here".into())
    }

    /// One standard Gaussian deviate (RanMars::gaussian) from the same generator as
    /// [`random_uniform`](Self::random_uniform), same seeding rules.
    fn random_normal(&mut self, seed: i32) -> Result<f64, String> {
        let _ = seed;
        Err("normal() needs the random-number generator, which is not available here".into())
    }

    /// In an atom-style evaluation, the current atom's `x`, `vx`, `mass` ...; None outside one
    /// (the evaluator then says the name is per-atom).
    fn atom_vector(&mut self, name: &str) -> Option<Result<f64, String>> {
        let _ = name;
        None
    }

    /// In an atom-style evaluation, gmask(group) / rmask(region) / grmask(group,region) of the
    /// current atom (1 or 0); None outside one.
    fn mask(&mut self, group: Option<&str>, region: Option<&str>) -> Option<Result<f64, String>> {
        let _ = (group, region);
        None
    }

    /// The timestep state for the time-dependent functions.
    fn step_info(&mut self) -> Option<StepInfo> {
        None
    }

    /// next(name), is_os(regex), extract_setting(keyword), label2type(kind,label),
    /// is_typelabel(kind,label), is_timeout(), is_available(category,name),
    /// is_active(category,feature), is_defined(category,id) and py_name(args...).
    /// The arguments are the raw strings (trimmed, except for label2type/is_typelabel).
    /// Feature functions return 1.0 or 0.0.
    fn special_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
        let _ = (func, args);
        None
    }

    /// is_file(path): 1 if the file can be opened for reading.
    fn is_file(&mut self, path: &str) -> bool {
        std::fs::File::open(path).is_ok()
    }

    /// The `version` constant: LAMMPS's numeric version (22 Jul 2025 = 20250722).
    fn lammps_version(&self) -> f64 {
        20250722.0
    }
}

/// A context with nothing in it: pure-math formulas only.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoContext;

impl ExprContext for NoContext {}

/// What LAMMPS does to the value of an equal-style variable when another formula reads it as
/// `v_name` (or `${name}`): Variable::retrieve() prints it with `%.15g` and the formula reads
/// the text back with atof, so only 15 significant digits survive.
pub fn equal_style_round_trip(v: f64) -> f64 {
    let s = c_format("%.15g", v).unwrap_or_default();
    s.parse::<f64>().unwrap_or(v)
}

// ============================================================================================
// Evaluation
// ============================================================================================

/// INT64_MAX reduced so that it survives the round trip through a double (variable.cpp
/// MAXBIGINT_DOUBLE): what stride()/stride2() return once the last step is passed.
pub(super) const MAXBIGINT_DOUBLE: f64 = (i64::MAX - 512) as f64;

/// Initial value of min() / max() reductions (variable.cpp BIG).
const BIG: f64 = 1.0e20;

fn text_of(text: &str, span: Span) -> &str {
    text.get(span.start..span.end).unwrap_or("")
}

fn err_at(n: &Node, text: &str, message: impl Into<String>) -> ExprError {
    ExprError::new(n.span.start, text_of(text, n.span), message)
}

/// Shortest way to show a number in a message.
fn show(v: f64) -> String {
    c_format("%.15g", v).unwrap_or_else(|_| v.to_string())
}

/// One binary operator on two scalars, with LAMMPS's checks.
pub fn apply_binary(op: BinaryOp, a: f64, b: f64) -> Result<f64, String> {
    let truth = |t: bool| if t { 1.0 } else { 0.0 };
    Ok(match op {
        BinaryOp::Add => a + b,
        BinaryOp::Sub => a - b,
        BinaryOp::Mul => a * b,
        BinaryOp::Div => {
            if b == 0.0 {
                return Err("division by zero".into());
            }
            a / b
        }
        BinaryOp::Mod => {
            if b == 0.0 {
                return Err("modulo by zero (x % 0)".into());
            }
            a % b // same as C fmod: the sign of the dividend
        }
        BinaryOp::Pow => {
            if b == 0.0 {
                1.0 // even 0^0 and NaN^0
            } else if a == 0.0 && b < 0.0 {
                return Err(format!(
                    "invalid power: 0 raised to the negative power {}",
                    show(b)
                ));
            } else {
                a.powf(b)
            }
        }
        BinaryOp::Lt => truth(a < b),
        BinaryOp::Le => truth(a <= b),
        BinaryOp::Gt => truth(a > b),
        BinaryOp::Ge => truth(a >= b),
        BinaryOp::Eq => truth(a == b),
        BinaryOp::Ne => truth(a != b),
        BinaryOp::And => truth(a != 0.0 && b != 0.0),
        BinaryOp::Or => truth(a != 0.0 || b != 0.0),
        BinaryOp::Xor => truth((a == 0.0) != (b == 0.0)),
    })
}

fn resolve_index(
    ix: &Index,
    n: &Node,
    text: &str,
    ctx: &mut dyn ExprContext,
) -> Result<u64, ExprError> {
    match ix {
        Index::Literal(k) => Ok(*k),
        Index::Variable(name) => {
            let v = ctx.variable(name).map_err(|m| err_at(n, text, m))?;
            let k = v.trunc();
            if k.is_nan() || k < 1.0 {
                return Err(err_at(
                    n,
                    text,
                    format!(
                        "index v_{name} = {} between brackets must be a positive integer",
                        show(v)
                    ),
                ));
            }
            Ok(k as u64)
        }
    }
}

/// The (at most two, as the parser guarantees) bracket indices of a reference.
fn resolve_indices(
    indices: &[Index],
    n: &Node,
    text: &str,
    ctx: &mut dyn ExprContext,
) -> Result<[u64; 2], ExprError> {
    let mut ix = [0u64; 2];
    for (slot, i) in ix.iter_mut().zip(indices) {
        *slot = resolve_index(i, n, text, ctx)?;
    }
    Ok(ix)
}

fn per_atom_error(n: &Node, text: &str, name: &str) -> ExprError {
    err_at(
        n,
        text,
        format!(
            "per-atom value in an equal-style formula: '{name}' has one value per atom; \
             write {name}[atomID] for the value of one atom"
        ),
    )
}

pub(super) fn eval_node(n: &Node, text: &str, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
    let lift = |r: Result<f64, String>| r.map_err(|m| err_at(n, text, m));
    Ok(match &n.kind {
        NodeKind::Number(v) => *v,
        NodeKind::Version => ctx.lammps_version(),
        NodeKind::Paren(a) => eval_node(a, text, ctx)?,
        NodeKind::Thermo(k) => match ctx.thermo(k) {
            Some(r) => lift(r)?,
            None => return Err(err_at(n, text, unknown_name_message(k))),
        },
        NodeKind::Unary(op, a) => {
            let v = eval_node(a, text, ctx)?;
            match op {
                UnaryOp::Neg => -v,
                UnaryOp::Not => {
                    if v == 0.0 {
                        1.0
                    } else {
                        0.0
                    }
                }
            }
        }
        NodeKind::Binary {
            op,
            op_pos,
            lhs,
            rhs,
        } => {
            // Both sides are always evaluated, left first (no short-circuit in LAMMPS:
            // random() and next() advance even when the other side decides).
            let a = eval_node(lhs, text, ctx)?;
            let b = eval_node(rhs, text, ctx)?;
            apply_binary(*op, a, b).map_err(|m| {
                let rt = text_of(text, rhs.span);
                let m = if matches!(op, BinaryOp::Div | BinaryOp::Mod) && rt.parse::<f64>().is_err()
                {
                    format!("{m}: '{rt}' evaluates to 0")
                } else {
                    m
                };
                ExprError::new(*op_pos, op.symbol(), m)
            })?
        }
        NodeKind::Math(f, args) => eval_math(*f, args, n, text, ctx)?,
        NodeKind::Group {
            func,
            group,
            arg,
            region,
        } => {
            let both = [group.as_str(), arg.as_deref().unwrap_or("")];
            let a = if arg.is_some() { &both[..] } else { &both[..1] };
            let r = match region {
                None => ctx.group_function(func, a),
                Some(reg) => ctx.region_function(func, a, reg),
            };
            match r {
                Some(r) => lift(r)?,
                None => {
                    return Err(err_at(
                        n,
                        text,
                        format!("group function {func}() is not available here"),
                    ))
                }
            }
        }
        NodeKind::Reduce { func, source } => {
            let v = ctx.global_vector(source).map_err(|m| err_at(n, text, m))?;
            let is_var = matches!(source, VectorSource::Variable { .. });
            lift(reduce(*func, &v, is_var))?
        }
        NodeKind::VectorValued { func, .. } => {
            return Err(err_at(
                n,
                text,
                format!("{func}() returns a vector: it cannot be used in an equal-style formula"),
            ))
        }
        NodeKind::Mask {
            func,
            group,
            region,
        } => {
            if let Some(r) = ctx.mask(group.as_deref(), region.as_deref()) {
                return lift(r);
            }
            let name = match func {
                MaskFn::Group => "gmask",
                MaskFn::Region => "rmask",
                MaskFn::GroupRegion => "grmask",
            };
            return Err(err_at(
                n,
                text,
                format!("{name}() can only be used in atom-style variables"),
            ));
        }
        NodeKind::Special { func, args } => {
            if func == "is_file" {
                if ctx.is_file(&args[0]) {
                    1.0
                } else {
                    0.0
                }
            } else {
                let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
                match ctx.special_function(func, &a) {
                    Some(r) => lift(r)?,
                    None => return Err(err_at(n, text, format!("{func}() is not available here"))),
                }
            }
        }
        NodeKind::Compute {
            id,
            per_atom,
            indices,
        } => {
            let ix = resolve_indices(indices, n, text, ctx)?;
            let r = match (per_atom, indices.len()) {
                (false, 0) => ctx.compute(id, None),
                (false, 1) => ctx.compute(id, Some(ix[0])),
                (false, _) => ctx.compute_array(id, ix[0], ix[1]),
                (true, 1) => ctx.compute_peratom(id, ix[0], None),
                (true, _) => ctx.compute_peratom(id, ix[0], Some(ix[1])),
            };
            lift(r)?
        }
        NodeKind::Fix {
            id,
            per_atom,
            indices,
        } => {
            let ix = resolve_indices(indices, n, text, ctx)?;
            let r = match (per_atom, indices.len()) {
                (false, 0) => ctx.fix(id, None),
                (false, 1) => ctx.fix(id, Some(ix[0])),
                (false, _) => ctx.fix_array(id, ix[0], ix[1]),
                (true, 1) => ctx.fix_peratom(id, ix[0], None),
                (true, _) => ctx.fix_peratom(id, ix[0], Some(ix[1])),
            };
            lift(r)?
        }
        NodeKind::Variable { name, index } => match index {
            None => lift(ctx.variable(name))?,
            Some(ix) => {
                let i = resolve_index(ix, n, text, ctx)?;
                lift(ctx.variable_vector_element(name, i))?
            }
        },
        NodeKind::AtomValue { name, atom } => {
            let id = resolve_index(atom, n, text, ctx)?;
            lift(ctx.atom_value(name, id))?
        }
        NodeKind::AtomVector(name) => match ctx.atom_vector(name) {
            Some(r) => lift(r)?,
            None => return Err(per_atom_error(n, text, name)),
        },
        NodeKind::CustomAtom { name, indices } => {
            let ix = resolve_indices(indices, n, text, ctx)?;
            match indices.len() {
                0 => return Err(per_atom_error(n, text, name)),
                1 => lift(ctx.custom_atom_value(name, ix[0], None))?,
                _ => lift(ctx.custom_atom_value(name, ix[0], Some(ix[1])))?,
            }
        }
    })
}

/// LAMMPS's reductions of a global vector (variable.cpp special_function), quirks included:
/// min() starts from 1e20 and max() from -1e20, slope() of a single point is 1e20.
fn reduce(func: Reduction, v: &[f64], is_variable: bool) -> Result<f64, String> {
    let n = v.len();
    let sum = || v.iter().fold(0.0, |acc, &x| acc + x);
    Ok(match func {
        Reduction::Sum => sum(),
        // MIN(a,b) = a < b ? a : b and MAX(a,b) = a > b ? a : b, as the C macros
        Reduction::Min => v.iter().fold(BIG, |a, &x| if a < x { a } else { x }),
        Reduction::Max => v.iter().fold(-BIG, |a, &x| if a > x { a } else { x }),
        Reduction::Ave => {
            if n == 0 && is_variable {
                return Err("cannot compute the average of an empty vector".into());
            }
            sum() / n as f64
        }
        Reduction::Trap => {
            if n == 0 {
                0.0
            } else {
                sum() - (0.5 * v[0] + 0.5 * v[n - 1])
            }
        }
        Reduction::Slope => {
            let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
            for (i, &y) in v.iter().enumerate() {
                let x = i as f64;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
            let nn = n as f64;
            let num = nn * sxy - sx * sy;
            let den = nn * sxx - sx * sx;
            if den != 0.0 {
                num / den
            } else {
                BIG
            }
        }
    })
}

fn eval_math(
    f: MathFn,
    args: &[Node],
    n: &Node,
    text: &str,
    ctx: &mut dyn ExprContext,
) -> Result<f64, ExprError> {
    // ternary() evaluates only the branch it returns (LAMMPS 22 Jul 2025 behaviour:
    // ternary(1,2,sqrt(-1)) is 2, and random() in the other branch is not drawn).
    if f == MathFn::Ternary {
        let c = eval_node(&args[0], text, ctx)?;
        return eval_node(if c != 0.0 { &args[1] } else { &args[2] }, text, ctx);
    }
    let mut v = [0.0f64; 6];
    for (k, a) in args.iter().enumerate() {
        v[k] = eval_node(a, text, ctx)?;
    }
    let name = f.name();
    let fail = |m: String| err_at(n, text, m);
    let bad = |cond: &str| fail(format!("invalid {}: {cond}", f.signature()));
    let step = |ctx: &mut dyn ExprContext| {
        ctx.step_info().ok_or_else(|| {
            fail(format!(
                "{name}() needs the current timestep, which is not available here"
            ))
        })
    };
    // static_cast<bigint>(double): truncation toward zero
    let iv = |x: f64| x as i64;
    Ok(match f {
        MathFn::Sqrt => {
            if v[0] < 0.0 {
                return Err(fail(format!("sqrt() of negative value {}", show(v[0]))));
            }
            v[0].sqrt()
        }
        MathFn::Exp => v[0].exp(),
        MathFn::Ln | MathFn::Log => {
            if v[0] <= 0.0 {
                return Err(fail(format!(
                    "{name}() of zero or negative value {}",
                    show(v[0])
                )));
            }
            if f == MathFn::Ln {
                v[0].ln()
            } else {
                v[0].log10()
            }
        }
        MathFn::Abs => v[0].abs(),
        MathFn::Sign => {
            if v[0] >= 0.0 {
                1.0
            } else {
                -1.0
            }
        }
        MathFn::Sin => v[0].sin(),
        MathFn::Cos => v[0].cos(),
        MathFn::Tan => v[0].tan(),
        MathFn::Asin | MathFn::Acos => {
            if v[0] < -1.0 || v[0] > 1.0 {
                return Err(fail(format!(
                    "{name}() argument {} is outside [-1,1]",
                    show(v[0])
                )));
            }
            if f == MathFn::Asin {
                v[0].asin()
            } else {
                v[0].acos()
            }
        }
        MathFn::Atan => v[0].atan(),
        MathFn::Atan2 => v[0].atan2(v[1]),
        MathFn::Random => {
            let u = ctx.random_uniform(v[2] as i32).map_err(fail)?;
            u * (v[1] - v[0]) + v[0]
        }
        MathFn::Normal => {
            if v[1] < 0.0 {
                return Err(fail(format!(
                    "normal(mu,sigma,seed): sigma = {} must not be negative",
                    show(v[1])
                )));
            }
            let g = ctx.random_normal(v[2] as i32).map_err(fail)?;
            v[0] + v[1] * g
        }
        MathFn::Ceil => v[0].ceil(),
        MathFn::Floor => v[0].floor(),
        // MYROUND: halves go up, so round(-2.5) = -2
        MathFn::Round => {
            let a = v[0];
            if a - a.floor() >= 0.5 {
                a.ceil()
            } else {
                a.floor()
            }
        }
        MathFn::Ternary => unreachable!("handled above"),
        MathFn::Ramp => {
            let s = step(ctx)?;
            if !s.running {
                v[0]
            } else {
                let mut delta = (s.step - s.begin) as f64;
                if delta != 0.0 && s.begin != s.end {
                    delta /= (s.end - s.begin) as f64;
                }
                v[0] + delta * (v[1] - v[0])
            }
        }
        MathFn::Stagger => {
            let (x, y) = (iv(v[0]), iv(v[1]));
            if x <= 0 || y <= 0 || x <= y {
                return Err(bad("x > y > 0 is required"));
            }
            let t = step(ctx)?.step;
            let lower = t / x * x;
            (if t - lower < y { lower + y } else { lower + x }) as f64
        }
        MathFn::Logfreq => {
            let (x, y, z) = (iv(v[0]), iv(v[1]), iv(v[2]));
            if x <= 0 || y <= 0 || z <= 0 || y >= z {
                return Err(bad("x, y, z > 0 and y < z are required"));
            }
            let t = step(ctx)?.step;
            if t < x {
                x as f64
            } else {
                let mut lower = x;
                while t >= z.saturating_mul(lower) {
                    lower *= z;
                }
                let multiple = t / lower;
                if multiple < y {
                    ((multiple + 1) * lower) as f64
                } else {
                    lower.saturating_mul(z) as f64
                }
            }
        }
        MathFn::Logfreq2 => {
            let (x, y, z) = (iv(v[0]), iv(v[1]), iv(v[2]));
            if x <= 0 || y <= 0 || z <= 0 {
                return Err(bad("x, y, z > 0 are required"));
            }
            let t = step(ctx)?.step;
            let mut value;
            if t < x {
                value = x as f64;
            } else {
                value = x as f64;
                let mut delta = x as f64 * (z as f64 - 1.0) / y as f64;
                if delta <= 0.0 {
                    // LAMMPS loops forever here
                    return Err(bad("z = 1 never advances past the first step"));
                }
                let mut count: i64 = 0;
                while t as f64 >= value {
                    value += delta;
                    count += 1;
                    if count % y == 0 {
                        delta *= z as f64;
                    }
                }
            }
            value.ceil()
        }
        MathFn::Logfreq3 => {
            let (x, y, z) = (iv(v[0]), iv(v[1]), iv(v[2]));
            if x <= 0 || y <= 1 || z <= 0 || z - x + 1 < y {
                return Err(bad("x, z > 0, y > 1 and z-x >= y-1 are required"));
            }
            let t = step(ctx)?.step;
            let mut value = x as f64;
            if t >= x {
                let mut logsp = x as f64;
                let factor = (z as f64 / x as f64).powf(1.0 / (y - 1) as f64);
                let mut linsp = x;
                while t as f64 >= value {
                    logsp *= factor;
                    linsp += 1;
                    if linsp as f64 > logsp {
                        value = linsp as f64;
                    } else {
                        value = logsp.ceil() - ((logsp.ceil() as i64 - 1) / z) as f64;
                    }
                }
            }
            if t > z {
                return Err(fail(format!(
                    "logfreq3(): the current step {t} is past the last step {z} of the sequence \
                     (LAMMPS: Calls to variable exceeded limit)"
                )));
            }
            value
        }
        MathFn::Stride => {
            let (x, y, z) = (iv(v[0]), iv(v[1]), iv(v[2]));
            if x < 0 || y < 0 || z <= 0 || x > y {
                return Err(bad("x, y >= 0, z > 0 and x <= y are required"));
            }
            let t = step(ctx)?.step;
            if t < x {
                x as f64
            } else if t < y {
                let value = (x + (t - x) / z * z + z) as f64;
                if value > y as f64 {
                    MAXBIGINT_DOUBLE
                } else {
                    value
                }
            } else {
                MAXBIGINT_DOUBLE
            }
        }
        MathFn::Stride2 => {
            let (x, y, z) = (iv(v[0]), iv(v[1]), iv(v[2]));
            let (a, b, c) = (iv(v[3]), iv(v[4]), iv(v[5]));
            if x < 0 || y < 0 || z <= 0 || x > y {
                return Err(bad("x, y >= 0, z > 0 and x <= y are required"));
            }
            if a < 0 || b < 0 || c <= 0 || a > b {
                return Err(bad("a, b >= 0, c > 0 and a <= b are required"));
            }
            if a < x || b > y {
                return Err(bad("the inner stride a..b must lie inside x..y"));
            }
            let t = step(ctx)?.step;
            let maxbig = MAXBIGINT_DOUBLE as i64;
            let istep = if t < x {
                x
            } else if t < y {
                if t < a || t > b {
                    let mut s = x + (t - x) / z * z + z;
                    if t < a && s > a {
                        s = a;
                    }
                    s
                } else {
                    let mut s = a + (t - a) / c * c + c;
                    if s > b {
                        s = x + (b - x) / z * z + z;
                        if s > y {
                            s = maxbig;
                        }
                    }
                    s
                }
            } else {
                maxbig
            };
            istep as f64
        }
        MathFn::Vdisplace | MathFn::Swiggle | MathFn::Cwiggle => {
            let s = step(ctx)?;
            if s.dt_reset {
                return Err(fail(format!(
                    "{name}() must not be used together with fix dt/reset"
                )));
            }
            let delta = (s.step - s.begin) as f64;
            match f {
                MathFn::Vdisplace => v[0] + v[1] * delta * s.dt,
                _ => {
                    if v[2] == 0.0 {
                        return Err(fail(format!(
                            "invalid {}: the period z must not be 0",
                            f.signature()
                        )));
                    }
                    let omega = 2.0 * std::f64::consts::PI / v[2];
                    if f == MathFn::Swiggle {
                        v[0] + v[1] * (omega * delta * s.dt).sin()
                    } else {
                        v[0] + v[1] * (1.0 - (omega * delta * s.dt).cos())
                    }
                }
            }
        }
    })
}
