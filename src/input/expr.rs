//! LAMMPS equal-style formulas: parsed once into an AST, evaluated as often as needed.
//!
//! This covers the formula language of `variable NAME equal FORMULA`, of immediate variables
//! `$(FORMULA)` / `$(FORMULA:%fmt)` and of every command argument that takes `v_name`.
//! The semantics follow LAMMPS 22 Jul 2025: `doc/src/variable.rst` (sections "Numbers,
//! constants, and thermo keywords", "Math Operators", "Math Functions", "Group and Region
//! Functions", "Special Functions", "Feature Functions", "Atom Values and Vectors", "Compute /
//! Fix / Variable References", "Immediate Evaluation of Variables") and what `Variable::evaluate()`
//! does in `src/variable.cpp`; where the two disagree, the behaviour of the LAMMPS binary wins
//! (the `lammps_*` tests hold values printed by it).
//!
//! Everything that is arithmetic lives here. Everything that needs the simulation (thermo
//! keywords, computes, fixes, groups, regions, atoms, the random generators, the timestep) is
//! asked of the engine through [`ExprContext`], whose methods all have defaults meaning
//! "not available in this context".
//!
//! Parsing is done with `nom` 8. The grammar (lowest precedence first, every binary level
//! left-associative, exactly like LAMMPS's operator-precedence stack, which reduces while the
//! stacked operator has precedence `>=` the incoming one):
//!
//! ```text
//! formula  = or
//! or       = and  { ("||" | "|^") and }      precedence 1
//! and      = eq   { "&&" eq }                precedence 2
//! eq       = rel  { ("==" | "!=") rel }      precedence 3
//! rel      = add  { ("<" | "<=" | ">" | ">=") add }   precedence 4
//! add      = mul  { ("+" | "-") mul }        precedence 5
//! mul      = pow  { ("*" | "/" | "%") pow }  precedence 6
//! pow      = unary { "^" unary }             precedence 7 (left-assoc: 2^3^2 = 64)
//! unary    = ("-" | "!") unary | primary     precedence 8 (so -2^2 = 4)
//! primary  = number | "(" formula ")" | name-item
//! ```
//!
//! Typical use:
//!
//! ```ignore
//! let e = expr::parse("v_T0 + ramp(0,100)*sqrt(step)")?;   // once, at `variable ... equal`
//! let value = e.eval(&mut engine_context)?;                // every time it is needed
//! let text = expr::format_immediate(value, Some("%.6g"))?; // for $(...:%.6g)
//! ```
//!
//! Per-atom (atom-style) evaluation is not implemented yet, but the AST already keeps per-atom
//! items ([`NodeKind::AtomVector`], per-atom compute/fix/custom references, masks) as their own
//! nodes; scalar evaluation rejects them with "per-atom value in an equal-style formula".

use std::fmt;

use nom::bytes::complete::{tag, take_while, take_while1};
use nom::character::complete::{one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::error::{ErrorKind, ParseError};
use nom::sequence::pair;
use nom::{IResult, Parser};

use crate::printf::{c_format, FormatError};

// ============================================================================================
// Errors
// ============================================================================================

/// An error in a formula, found while parsing or while evaluating it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// Byte offset in the formula text where the problem is.
    pub pos: usize,
    /// The offending token (operator, name, number, function call...), as written.
    pub word: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl ExprError {
    fn new(pos: usize, word: impl Into<String>, message: impl Into<String>) -> Self {
        ExprError {
            pos,
            word: word.into(),
            message: message.into(),
        }
    }

    /// The formula on one line and a caret under the offending position on the next.
    pub fn caret(&self, formula: &str) -> String {
        let pos = self.pos.min(formula.len());
        let col = formula[..pos].chars().count();
        format!("{formula}\n{}^", " ".repeat(col))
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExprError {}

/// A bad printf format (of `$(formula:%fmt)`), with its position and word as they are.
impl From<FormatError> for ExprError {
    fn from(e: FormatError) -> Self {
        ExprError::new(e.pos, e.word, e.message)
    }
}

// ============================================================================================
// AST
// ============================================================================================

/// Byte range `[start, end)` of a node in the formula text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-x`
    Neg,
    /// `!x`: 1 if x is 0, else 0
    Not,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    Xor,
}

impl BinaryOp {
    /// LAMMPS precedence level (variable.cpp constructor): 1 = loosest, 7 = `^`.
    /// Unary `-` and `!` are level 8.
    pub fn precedence(self) -> u8 {
        use BinaryOp::*;
        match self {
            Or | Xor => 1,
            And => 2,
            Eq | Ne => 3,
            Lt | Le | Gt | Ge => 4,
            Add | Sub => 5,
            Mul | Div | Mod => 6,
            Pow => 7,
        }
    }

    pub fn symbol(self) -> &'static str {
        use BinaryOp::*;
        match self {
            Add => "+",
            Sub => "-",
            Mul => "*",
            Div => "/",
            Mod => "%",
            Pow => "^",
            Lt => "<",
            Le => "<=",
            Gt => ">",
            Ge => ">=",
            Eq => "==",
            Ne => "!=",
            And => "&&",
            Or => "||",
            Xor => "|^",
        }
    }
}

/// Math functions: their arguments are formulas themselves (variable.rst "Math Functions").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MathFn {
    Sqrt,
    Exp,
    Ln,
    Log,
    Abs,
    Sign,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Random,
    Normal,
    Ceil,
    Floor,
    Round,
    Ternary,
    Ramp,
    Stagger,
    Logfreq,
    Logfreq2,
    Logfreq3,
    Stride,
    Stride2,
    Vdisplace,
    Swiggle,
    Cwiggle,
}

/// (name, function, signature). The arity is the number of commas in the signature + 1.
const MATH_FUNCS: &[(&str, MathFn, &str)] = &[
    ("sqrt", MathFn::Sqrt, "sqrt(x)"),
    ("exp", MathFn::Exp, "exp(x)"),
    ("ln", MathFn::Ln, "ln(x)"),
    ("log", MathFn::Log, "log(x)"),
    ("abs", MathFn::Abs, "abs(x)"),
    ("sign", MathFn::Sign, "sign(x)"),
    ("sin", MathFn::Sin, "sin(x)"),
    ("cos", MathFn::Cos, "cos(x)"),
    ("tan", MathFn::Tan, "tan(x)"),
    ("asin", MathFn::Asin, "asin(x)"),
    ("acos", MathFn::Acos, "acos(x)"),
    ("atan", MathFn::Atan, "atan(x)"),
    ("atan2", MathFn::Atan2, "atan2(y,x)"),
    ("random", MathFn::Random, "random(lo,hi,seed)"),
    ("normal", MathFn::Normal, "normal(mu,sigma,seed)"),
    ("ceil", MathFn::Ceil, "ceil(x)"),
    ("floor", MathFn::Floor, "floor(x)"),
    ("round", MathFn::Round, "round(x)"),
    ("ternary", MathFn::Ternary, "ternary(cond,x,y)"),
    ("ramp", MathFn::Ramp, "ramp(x,y)"),
    ("stagger", MathFn::Stagger, "stagger(x,y)"),
    ("logfreq", MathFn::Logfreq, "logfreq(x,y,z)"),
    ("logfreq2", MathFn::Logfreq2, "logfreq2(x,y,z)"),
    ("logfreq3", MathFn::Logfreq3, "logfreq3(x,y,z)"),
    ("stride", MathFn::Stride, "stride(x,y,z)"),
    ("stride2", MathFn::Stride2, "stride2(x,y,z,a,b,c)"),
    ("vdisplace", MathFn::Vdisplace, "vdisplace(x,y)"),
    ("swiggle", MathFn::Swiggle, "swiggle(x,y,z)"),
    ("cwiggle", MathFn::Cwiggle, "cwiggle(x,y,z)"),
];

impl MathFn {
    fn entry(self) -> &'static (&'static str, MathFn, &'static str) {
        MATH_FUNCS
            .iter()
            .find(|e| e.1 == self)
            .expect("every MathFn is in MATH_FUNCS")
    }
    pub fn name(self) -> &'static str {
        self.entry().0
    }
    pub fn signature(self) -> &'static str {
        self.entry().2
    }
    pub fn arity(self) -> usize {
        self.signature().matches(',').count() + 1
    }
}

/// What the second argument of a group function is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum GroupArg {
    None,
    /// x, y or z
    Dim,
    /// xmin, xmax, ymin, ymax, zmin, zmax
    Dir,
    /// xx, yy, zz, xy, yz, xz
    DimDim,
}

/// Group functions (variable.rst "Group and Region Functions"); an extra last argument makes
/// them region functions.
const GROUP_FUNCS: &[(&str, GroupArg)] = &[
    ("count", GroupArg::None),
    ("mass", GroupArg::None),
    ("charge", GroupArg::None),
    ("xcm", GroupArg::Dim),
    ("vcm", GroupArg::Dim),
    ("fcm", GroupArg::Dim),
    ("bound", GroupArg::Dir),
    ("gyration", GroupArg::None),
    ("ke", GroupArg::None),
    ("angmom", GroupArg::Dim),
    ("torque", GroupArg::Dim),
    ("inertia", GroupArg::DimDim),
    ("omega", GroupArg::Dim),
];

/// Special functions (variable.rst "Special Functions"); their arguments are not formulas.
const SPECIAL_FUNCS: &[&str] = &[
    "sum",
    "min",
    "max",
    "ave",
    "trap",
    "slope",
    "sort",
    "rsort",
    "gmask",
    "rmask",
    "grmask",
    "next",
    "is_file",
    "is_os",
    "extract_setting",
    "label2type",
    "is_typelabel",
    "is_timeout",
];

/// Feature functions (variable.rst "Feature Functions").
const FEATURE_FUNCS: &[&str] = &["is_available", "is_active", "is_defined"];

/// Atom properties that can be indexed by atom ID, `x[123]` (variable.rst "Atom Values").
/// LAMMPS 22 Jul 2025 also accepts `radius[i]`.
pub const ATOM_VALUES: &[&str] = &[
    "id", "mass", "type", "mol", "radius", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "q",
];

/// Atom properties usable as per-atom vectors in atom-style formulas.
pub const ATOM_VECTORS: &[&str] = ATOM_VALUES;

/// Named constants (variable.rst "Numbers, constants, and thermo keywords"); `version` is
/// asked of the context.
const CONSTANTS: &[(&str, f64)] = &[
    ("PI", std::f64::consts::PI),
    ("yes", 1.0),
    ("no", 0.0),
    ("on", 1.0),
    ("off", 0.0),
    ("true", 1.0),
    ("false", 0.0),
];

/// thermo_style custom keywords, used only to suggest corrections for misspelt names.
const THERMO_KEYWORDS: &[&str] = &[
    "step",
    "elapsed",
    "elaplong",
    "dt",
    "time",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "timeremain",
    "atoms",
    "temp",
    "press",
    "pe",
    "ke",
    "etotal",
    "evdwl",
    "ecoul",
    "epair",
    "ebond",
    "eangle",
    "edihed",
    "eimp",
    "emol",
    "elong",
    "etail",
    "enthalpy",
    "ecouple",
    "econserve",
    "vol",
    "density",
    "lx",
    "ly",
    "lz",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "xy",
    "xz",
    "yz",
    "xlat",
    "ylat",
    "zlat",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "pxx",
    "pyy",
    "pzz",
    "pxy",
    "pxz",
    "pyz",
    "fmax",
    "fnorm",
    "nbuild",
    "ndanger",
    "cella",
    "cellb",
    "cellc",
    "cellalpha",
    "cellbeta",
    "cellgamma",
];

/// Reductions of a global vector to a scalar: sum(), min(), max(), ave(), trap(), slope().
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduction {
    Sum,
    Min,
    Max,
    Ave,
    Trap,
    Slope,
}

/// The argument of sum()/min()/.../sort(): a global vector.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum VectorSource {
    /// `c_ID` (global vector) or `c_ID[N]` (column N of a global array, 1-based).
    Compute { id: String, column: Option<usize> },
    /// `f_ID` or `f_ID[N]`.
    Fix { id: String, column: Option<usize> },
    /// `v_name`, a vector-style variable.
    Variable { name: String },
}

/// Mask functions, only meaningful per atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaskFn {
    /// gmask(group)
    Group,
    /// rmask(region)
    Region,
    /// grmask(group,region)
    GroupRegion,
}

/// What is between brackets: an integer (>= 1) or `v_name`, evaluated and truncated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Index {
    Literal(u64),
    Variable(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub kind: NodeKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// A number, or a constant (PI, yes, no, on, off, true, false) already replaced by its value.
    Number(f64),
    /// `version`: the numeric LAMMPS version, e.g. 20250722.
    Version,
    /// A thermo keyword (any name that is nothing else).
    Thermo(String),
    /// `( ... )`: evaluates to its content (kept for spans and for [`Expr::lammps_stack_depth`]).
    Paren(Box<Node>),
    Unary(UnaryOp, Box<Node>),
    Binary {
        op: BinaryOp,
        op_pos: usize,
        lhs: Box<Node>,
        rhs: Box<Node>,
    },
    Math(MathFn, Vec<Node>),
    /// count(g), xcm(g,x), ... with `region` for the region form count(g,R), xcm(g,x,R).
    Group {
        func: &'static str,
        group: String,
        arg: Option<String>,
        region: Option<String>,
    },
    Reduce {
        func: Reduction,
        source: VectorSource,
    },
    /// sort()/rsort(): vector-valued, not allowed in equal-style formulas.
    VectorValued {
        func: &'static str,
        source: VectorSource,
    },
    /// gmask()/rmask()/grmask(): per-atom only.
    Mask {
        func: MaskFn,
        group: Option<String>,
        region: Option<String>,
    },
    /// next(v), is_file(f), is_os(re), extract_setting(k), label2type(kind,label),
    /// is_typelabel(kind,label), is_timeout(), is_available(c,n), is_active(c,n),
    /// is_defined(c,id), py_name(...): raw string arguments handed to the context.
    Special {
        func: String,
        args: Vec<String>,
    },
    /// `c_ID`, `c_ID[i]`, `c_ID[i][j]` (global) or `C_ID[atom]`, `C_ID[atom][col]` (one atom's
    /// per-atom value). In an atom-style formula the lowercase forms `c_ID` / `c_ID[col]` will
    /// mean the per-atom vector / column instead.
    Compute {
        id: String,
        per_atom: bool,
        indices: Vec<Index>,
    },
    /// `f_ID`, `f_ID[i]`, `f_ID[i][j]`, `F_ID[atom]`, `F_ID[atom][col]`.
    Fix {
        id: String,
        per_atom: bool,
        indices: Vec<Index>,
    },
    /// `v_name` or `v_name[i]`.
    Variable {
        name: String,
        index: Option<Index>,
    },
    /// `x[123]`, `vx[v_n]`, ...: one atom's property, by atom ID.
    AtomValue {
        name: String,
        atom: Index,
    },
    /// `x`, `vx`, `mass`, `radius`, ...: a per-atom vector (atom-style formulas only).
    AtomVector(String),
    /// Custom per-atom property from fix property/atom: `i_name`, `d_name[ID]`,
    /// `i2_name[ID][col]`, ... (`name` is the full word, prefix included).
    CustomAtom {
        name: String,
        indices: Vec<Index>,
    },
}

/// A parsed formula: parse it once, evaluate it every step.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    text: String,
    root: Node,
}

impl Expr {
    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The root of the AST.
    pub fn root(&self) -> &Node {
        &self.root
    }

    /// Evaluate as an equal-style formula.
    ///
    /// Like LAMMPS, a final result of -0 is reported as 0 (LAMMPS prints `$(0*-1)` and
    /// `$(-0)` as `0` and even `$(-0.0:%.3f)` as `0.000`), while inner values keep their sign
    /// (`atan2(-0,-1)` is -PI in LAMMPS too).
    pub fn eval(&self, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
        let v = eval_node(&self.root, &self.text, ctx)?;
        Ok(if v == 0.0 { 0.0 } else { v })
    }
}

/// Size of the operator and value stacks of LAMMPS's Variable::evaluate() (MAXLEVEL).
pub const LAMMPS_MAXLEVEL: usize = 4;

impl Expr {
    /// The deepest operator or value stack LAMMPS needs to evaluate this formula (each
    /// parenthesis level and each function argument gets fresh stacks).
    ///
    /// LAMMPS 22 Jul 2025 keeps those stacks in fixed arrays of [`LAMMPS_MAXLEVEL`] = 4 entries
    /// and does not check them: a formula needing more (`-----1`, `0|^0 != 0<=1+!4`, ...)
    /// overflows them, and LAMMPS then returns a wrong value or a spurious "Invalid syntax"
    /// (both seen with the binary). This module always evaluates by the documented precedence;
    /// the engine can use this to warn that LAMMPS would not agree.
    pub fn lammps_stack_depth(&self) -> usize {
        fn walk(n: &Node, max: &mut usize) -> (usize, usize) {
            // (operators pending, values pending) while scanning `n` at its level
            let level = |n: &Node, max: &mut usize| {
                let (o, v) = walk(n, max);
                *max = (*max).max(o).max(v);
            };
            match &n.kind {
                NodeKind::Unary(_, a) => {
                    let (o, v) = walk(a, max);
                    (o + 1, v)
                }
                NodeKind::Binary { lhs, rhs, .. } => {
                    let (lo, lv) = walk(lhs, max);
                    let (ro, rv) = walk(rhs, max);
                    (lo.max(ro + 1), lv.max(rv + 1))
                }
                NodeKind::Paren(a) => {
                    level(a, max);
                    (0, 1)
                }
                NodeKind::Math(_, args) => {
                    for a in args {
                        level(a, max);
                    }
                    (0, 1)
                }
                _ => (0, 1),
            }
        }
        let mut max = 0;
        let (o, v) = walk(&self.root, &mut max);
        max.max(o).max(v)
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

// ============================================================================================
// Parser (nom 8)
// ============================================================================================

/// Parse a formula into an AST.
///
/// This reports at once some errors that LAMMPS only raises when the formula is first
/// evaluated (LAMMPS re-parses the text at every evaluation): an engine that wants LAMMPS's
/// leniency for variables that are defined but never used should call `parse` lazily.
pub fn parse(text: &str) -> Result<Expr, ExprError> {
    let g = Grammar { src: text };
    if ws(text).is_empty() {
        return Err(ExprError::new(
            0,
            "",
            "empty formula: expected a number, a name or '('",
        ));
    }
    match g.expr(text) {
        Ok((rest, root)) => {
            let rest = ws(rest);
            if rest.is_empty() {
                Ok(Expr {
                    text: text.to_string(),
                    root,
                })
            } else {
                Err(g.to_error(g.trailing(rest)))
            }
        }
        Err(nom::Err::Error(e)) => Err(g.to_error(g.missing_operand(e, ""))),
        Err(nom::Err::Failure(e)) => Err(g.to_error(e)),
        Err(nom::Err::Incomplete(_)) => Err(ExprError::new(0, text, "incomplete formula")),
    }
}

/// Parse error inside the nom machinery. `msg` empty = a plain "nothing matched here" error,
/// turned into a sentence by the caller that knows what was expected.
#[derive(Debug)]
struct PErr<'a> {
    at: &'a str,
    word: String,
    msg: String,
}

impl<'a> ParseError<&'a str> for PErr<'a> {
    fn from_error_kind(input: &'a str, _kind: ErrorKind) -> Self {
        PErr {
            at: input,
            word: String::new(),
            msg: String::new(),
        }
    }
    fn append(_input: &'a str, _kind: ErrorKind, other: Self) -> Self {
        other
    }
}

type PRes<'a, T> = IResult<&'a str, T, PErr<'a>>;

/// Binary operator levels, loosest first; longer symbols before their prefixes.
const LEVELS: &[&[(&str, BinaryOp)]] = &[
    &[("||", BinaryOp::Or), ("|^", BinaryOp::Xor)],
    &[("&&", BinaryOp::And)],
    &[("==", BinaryOp::Eq), ("!=", BinaryOp::Ne)],
    &[
        ("<=", BinaryOp::Le),
        (">=", BinaryOp::Ge),
        ("<", BinaryOp::Lt),
        (">", BinaryOp::Gt),
    ],
    &[("+", BinaryOp::Add), ("-", BinaryOp::Sub)],
    &[
        ("*", BinaryOp::Mul),
        ("/", BinaryOp::Div),
        ("%", BinaryOp::Mod),
    ],
    &[("^", BinaryOp::Pow)],
];

/// The C `isspace` set, which LAMMPS skips between tokens.
fn is_c_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

fn ws(i: &str) -> &str {
    i.trim_start_matches(is_c_space)
}

fn c_trim(s: &str) -> &str {
    s.trim_matches(is_c_space)
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

fn plural(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("{n} {one}")
    } else {
        format!("{n} {many}")
    }
}

struct Grammar<'a> {
    src: &'a str,
}

impl<'a> Grammar<'a> {
    /// Byte offset of a slice of the source.
    fn off(&self, s: &str) -> usize {
        (s.as_ptr() as usize).saturating_sub(self.src.as_ptr() as usize)
    }

    fn span(&self, from: &str, rest: &str) -> Span {
        Span {
            start: self.off(from),
            end: self.off(rest),
        }
    }

    fn fail<T>(&self, at: &'a str, word: &str, msg: impl Into<String>) -> PRes<'a, T> {
        Err(nom::Err::Failure(PErr {
            at,
            word: word.to_string(),
            msg: msg.into(),
        }))
    }

    fn to_error(&self, e: PErr<'a>) -> ExprError {
        ExprError::new(self.off(e.at), e.word, e.msg)
    }

    /// The first token at `at`, for error messages.
    fn token(at: &str) -> &str {
        let mut it = at.char_indices();
        match it.next() {
            None => "",
            Some((_, c)) if is_name_char(c) || c == '.' => {
                let end = at
                    .find(|c: char| !(is_name_char(c) || c == '.'))
                    .unwrap_or(at.len());
                &at[..end]
            }
            Some((_, c)) => &at[..c.len_utf8()],
        }
    }

    /// A plain (recoverable) error from `primary` means "no value here": turn it into a sentence.
    /// `after` names what precedes the missing value ("'+'", "'('"...); empty = formula start.
    fn missing_operand(&self, e: PErr<'a>, after: &str) -> PErr<'a> {
        if !e.msg.is_empty() {
            return e;
        }
        let at = ws(e.at);
        let word = Self::token(at).to_string();
        let place = if after.is_empty() {
            "at the start of the formula".to_string()
        } else {
            format!("after {after}")
        };
        let msg = if at.is_empty() {
            format!("the formula ends {place}: a value is missing")
        } else if after == "'*'" && word == "*" {
            "'**' is not an operator: use '^' for powers".to_string()
        } else if word == "$" {
            format!(
                "expected a value {place}, found '$': $name and $(...) are substituted in the \
                 input line before a formula is evaluated"
            )
        } else {
            format!("expected a value (number, name or '(') {place}, found '{word}'")
        };
        PErr { at, word, msg }
    }

    /// Run an operand parser and make "nothing here" a hard error.
    fn required<T>(&self, r: PRes<'a, T>, after: &str) -> PRes<'a, T> {
        match r {
            Err(nom::Err::Error(e)) => Err(nom::Err::Failure(self.missing_operand(e, after))),
            other => other,
        }
    }

    /// Error for text left over after a complete value.
    fn trailing(&self, rest: &'a str) -> PErr<'a> {
        let c = rest.chars().next().unwrap_or(' ');
        let word = Self::token(rest).to_string();
        let msg = match c {
            ')' => "unbalanced parenthesis: this ')' has no matching '('".to_string(),
            '(' => "missing operator before '(' (multiplication needs an explicit '*')".to_string(),
            '=' => "'=' is not an operator: use '==' to compare".to_string(),
            '&' => "'&' is not an operator: use '&&' for logical and".to_string(),
            '|' => "'|' is not an operator: use '||' (or) or '|^' (exclusive or)".to_string(),
            '!' => "'!' (logical not) can only stand before a value".to_string(),
            '[' => "'[' must directly follow a name, as in x[12], c_ID[2] or v_name[3]".to_string(),
            ',' => "',' is only allowed between the arguments of a function".to_string(),
            ':' => "unexpected ':' (a format is only allowed at the end of $(formula:%fmt))"
                .to_string(),
            c if is_name_char(c) || c == '.' => {
                format!("missing operator before '{word}': two values in a row")
            }
            c => format!("unexpected character '{c}' in formula"),
        };
        PErr {
            at: rest,
            word,
            msg,
        }
    }

    fn expr(&self, i: &'a str) -> PRes<'a, Node> {
        self.binary(i, 0)
    }

    fn binary(&self, i: &'a str, level: usize) -> PRes<'a, Node> {
        if level == LEVELS.len() {
            return self.unary(i);
        }
        let (mut rest, mut lhs) = self.binary(i, level + 1)?;
        'next_op: loop {
            let j = ws(rest);
            for &(sym, op) in LEVELS[level] {
                let r: PRes<'a, &'a str> = tag(sym).parse(j);
                if let Ok((after, _)) = r {
                    let what = format!("'{sym}'");
                    let (k, rhs) = self.required(self.binary(after, level + 1), &what)?;
                    let span = Span {
                        start: lhs.span.start,
                        end: rhs.span.end,
                    };
                    lhs = Node {
                        kind: NodeKind::Binary {
                            op,
                            op_pos: self.off(j),
                            lhs: Box::new(lhs),
                            rhs: Box::new(rhs),
                        },
                        span,
                    };
                    rest = k;
                    continue 'next_op;
                }
            }
            break;
        }
        Ok((rest, lhs))
    }

    fn unary(&self, i: &'a str) -> PRes<'a, Node> {
        let j = ws(i);
        let (op, after, what) = if let Some(r) = j.strip_prefix('-') {
            (UnaryOp::Neg, r, "unary '-'")
        } else if j.starts_with('!') && !j.starts_with("!=") {
            (UnaryOp::Not, &j[1..], "'!'")
        } else {
            return self.primary(j);
        };
        let (k, arg) = self.required(self.unary(after), what)?;
        let span = Span {
            start: self.off(j),
            end: arg.span.end,
        };
        Ok((
            k,
            Node {
                kind: NodeKind::Unary(op, Box::new(arg)),
                span,
            },
        ))
    }

    fn primary(&self, i: &'a str) -> PRes<'a, Node> {
        let i = ws(i);
        match i.chars().next() {
            Some('(') => self.paren(i),
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(i),
            Some(c) if c.is_ascii_alphabetic() => self.word(i),
            Some('+') => self.fail(i, "+", "LAMMPS formulas have no unary '+': remove it"),
            _ => Err(nom::Err::Error(PErr::from_error_kind(i, ErrorKind::Alt))),
        }
    }

    fn paren(&self, i: &'a str) -> PRes<'a, Node> {
        let inner = &i[1..];
        if ws(inner).starts_with(')') {
            return self.fail(i, "()", "empty parentheses '()': put a formula inside");
        }
        let (rest, node) = self.required(self.expr(inner), "'('")?;
        let rest = ws(rest);
        if let Some(after) = rest.strip_prefix(')') {
            return Ok((
                after,
                Node {
                    kind: NodeKind::Paren(Box::new(node)),
                    span: self.span(i, after),
                },
            ));
        }
        if rest.is_empty() {
            return self.fail(i, "(", "unbalanced parenthesis: this '(' is never closed");
        }
        Err(nom::Err::Failure(self.trailing(rest)))
    }

    /// A number as LAMMPS scans it: `[0-9.]+` then optionally `[eE][+-]?[0-9]*`; the value is
    /// the longest prefix of that text that is a valid C floating literal (LAMMPS hands the
    /// token to std::stod), so `1.2.3` is 1.2 and `1e` is 1, as in LAMMPS.
    fn number(&self, i: &'a str) -> PRes<'a, Node> {
        let (rest, lexeme) = recognize(pair(
            take_while1(|c: char| c.is_ascii_digit() || c == '.'),
            opt(pair(
                one_of("eE"),
                pair(opt(one_of("+-")), take_while(|c: char| c.is_ascii_digit())),
            )),
        ))
        .parse(i)?;
        let Some(value) = strtod_prefix(lexeme) else {
            return self.fail(i, lexeme, format!("'{lexeme}' is not a number"));
        };
        // std::stod throws (and LAMMPS aborts) when the value overflows or underflows.
        if value.is_infinite() || (value != 0.0 && value.abs() < f64::MIN_POSITIVE) {
            return self.fail(
                i,
                lexeme,
                format!("number {lexeme} is out of the range of a double-precision number"),
            );
        }
        Ok((
            rest,
            Node {
                kind: NodeKind::Number(value),
                span: self.span(i, rest),
            },
        ))
    }

    fn word(&self, i: &'a str) -> PRes<'a, Node> {
        let (rest, w) = recognize(pair(
            satisfy(|c: char| c.is_ascii_alphabetic()),
            take_while(is_name_char),
        ))
        .parse(i)?;

        // compute and fix references
        for (lower, upper, what, is_compute) in
            [("c_", "C_", "compute", true), ("f_", "F_", "fix", false)]
        {
            if let Some(id) = w.strip_prefix(lower).or_else(|| w.strip_prefix(upper)) {
                let per_atom = w.starts_with(upper);
                if id.is_empty() {
                    return self.fail(i, w, format!("'{w}' has no {what} ID after the prefix"));
                }
                let (rest, indices) = self.indices(rest, 2, w)?;
                if per_atom && indices.is_empty() {
                    let p = &upper[..1];
                    return self.fail(
                        i,
                        w,
                        format!(
                            "'{w}' (capital {p}) reads per-atom data of one atom and needs an atom ID: \
                             {w}[atomID] or {w}[atomID][column]"
                        ),
                    );
                }
                let (id, span) = (id.to_string(), self.span(i, rest));
                let kind = if is_compute {
                    NodeKind::Compute {
                        id,
                        per_atom,
                        indices,
                    }
                } else {
                    NodeKind::Fix {
                        id,
                        per_atom,
                        indices,
                    }
                };
                return Ok((rest, Node { kind, span }));
            }
        }

        // variable references
        if let Some(name) = w.strip_prefix("v_") {
            if name.is_empty() {
                return self.fail(i, w, "'v_' has no variable name after the prefix");
            }
            let (rest, mut indices) = self.indices(rest, 1, w)?;
            let kind = NodeKind::Variable {
                name: name.to_string(),
                index: indices.pop(),
            };
            return Ok((
                rest,
                Node {
                    kind,
                    span: self.span(i, rest),
                },
            ));
        }

        // custom per-atom properties: i_name, d_name, i2_name, d2_name
        if let Some(p) = ["i_", "d_", "i2_", "d2_"]
            .iter()
            .find(|p| w.starts_with(*p))
        {
            if w.len() == p.len() {
                return self.fail(i, w, format!("'{w}' has no property name after the prefix"));
            }
            let (rest, indices) = self.indices(rest, 2, w)?;
            let kind = NodeKind::CustomAtom {
                name: w.to_string(),
                indices,
            };
            return Ok((
                rest,
                Node {
                    kind,
                    span: self.span(i, rest),
                },
            ));
        }

        // function call: the '(' must follow the name immediately
        if rest.starts_with('(') {
            return self.call(i, w, rest);
        }
        if rest != ws(rest) && ws(rest).starts_with('(') && is_function_name(w) {
            return self.fail(
                i,
                w,
                format!("no space is allowed between the function name '{w}' and its '('"),
            );
        }

        // atom value x[123]
        if rest.starts_with('[') {
            if !ATOM_VALUES.contains(&w) {
                return self.fail(
                    i,
                    w,
                    format!(
                        "'{w}[...]': '{w}' is not an atom property that can be indexed by atom ID \
                         (those are {})",
                        ATOM_VALUES.join(", ")
                    ),
                );
            }
            let (rest, atom) = self.index(rest)?;
            if rest.starts_with('[') {
                return self.fail(rest, "[", format!("'{w}[ID]' takes a single [atom ID]"));
            }
            let kind = NodeKind::AtomValue {
                name: w.to_string(),
                atom,
            };
            return Ok((
                rest,
                Node {
                    kind,
                    span: self.span(i, rest),
                },
            ));
        }

        let span = self.span(i, rest);
        let kind = if ATOM_VECTORS.contains(&w) {
            NodeKind::AtomVector(w.to_string())
        } else if w == "version" {
            NodeKind::Version
        } else if let Some(&(_, v)) = CONSTANTS.iter().find(|(n, _)| *n == w) {
            NodeKind::Number(v)
        } else {
            NodeKind::Thermo(w.to_string())
        };
        Ok((rest, Node { kind, span }))
    }

    /// Zero or more `[index]` right after a name (no space allowed, as in LAMMPS).
    fn indices(&self, mut i: &'a str, max: usize, owner: &str) -> PRes<'a, Vec<Index>> {
        let mut v = Vec::new();
        while i.starts_with('[') {
            if v.len() == max {
                let n = plural(max, "[index]", "[index] pairs");
                return self.fail(i, "[", format!("'{owner}' takes at most {n}"));
            }
            let (r, ix) = self.index(i)?;
            v.push(ix);
            i = r;
        }
        Ok((i, v))
    }

    /// `[123]` or `[v_name]` (LAMMPS int_between_brackets: no formulas inside).
    fn index(&self, i: &'a str) -> PRes<'a, Index> {
        let body = &i[1..];
        let Some(close) = body.find(']') else {
            return self.fail(i, "[", "unbalanced bracket: this '[' is never closed");
        };
        let content = &body[..close];
        let rest = &body[close + 1..];
        if content.is_empty() {
            return self.fail(
                i,
                "[]",
                "empty brackets '[]': put an integer index or v_name inside",
            );
        }
        if let Some(name) = content.strip_prefix("v_") {
            if name.is_empty() || !name.chars().all(is_name_char) {
                return self.fail(
                    body,
                    content,
                    "variable name between brackets must be letters, numbers or underscores",
                );
            }
            return Ok((rest, Index::Variable(name.to_string())));
        }
        if !content.chars().all(|c| c.is_ascii_digit()) {
            return self.fail(
                body,
                content,
                format!(
                    "only an integer or v_name is allowed between brackets, not '{content}' \
                     (LAMMPS does not evaluate formulas there: define a variable and write [v_name])"
                ),
            );
        }
        let Ok(n) = content.parse::<u64>() else {
            return self.fail(body, content, format!("index {content} is too large"));
        };
        if n == 0 {
            return self.fail(
                body,
                content,
                "index between brackets must be positive (they start at 1)",
            );
        }
        Ok((rest, Index::Literal(n)))
    }

    /// Arguments of a math function: formulas separated by commas, at most 6 (MAXFUNCARG).
    fn formula_args(&self, open: &'a str, name: &str) -> PRes<'a, Vec<Node>> {
        let mut i = &open[1..];
        let mut args = Vec::new();
        if let Some(after) = ws(i).strip_prefix(')') {
            return Ok((after, args));
        }
        loop {
            let j = ws(i);
            if j.starts_with(',') || j.starts_with(')') {
                return self.fail(j, Self::token(j), format!("empty argument in {name}(...)"));
            }
            let (k, a) = self.required(self.expr(j), &format!("'{name}('"))?;
            args.push(a);
            let k = ws(k);
            if let Some(r) = k.strip_prefix(',') {
                if args.len() == 6 {
                    return self.fail(
                        k,
                        ",",
                        format!("too many arguments to {name}(): at most 6 are allowed"),
                    );
                }
                i = r;
            } else if let Some(r) = k.strip_prefix(')') {
                return Ok((r, args));
            } else if k.is_empty() {
                return self.fail(
                    open,
                    "(",
                    format!("unbalanced parenthesis: '{name}(' is never closed"),
                );
            } else {
                let t = self.trailing(k);
                let msg = format!(
                    "expected ',' or ')' in the arguments of {name}(): {}",
                    t.msg
                );
                return Err(nom::Err::Failure(PErr { msg, ..t }));
            }
        }
    }

    /// Arguments that are not formulas: the text between the parentheses split at top-level
    /// commas and trimmed (LAMMPS parse_args). Also returns the raw text between the parens.
    fn raw_args(&self, open: &'a str, name: &str) -> PRes<'a, (Vec<&'a str>, &'a str)> {
        let body = &open[1..];
        let mut depth = 0usize;
        let mut start = 0usize;
        let mut args = Vec::new();
        for (k, c) in body.char_indices() {
            match c {
                '(' => depth += 1,
                ')' if depth > 0 => depth -= 1,
                ')' => {
                    args.push(c_trim(&body[start..k]));
                    if args.len() > 6 {
                        return self.fail(
                            open,
                            name,
                            format!("too many arguments to {name}(): at most 6 are allowed"),
                        );
                    }
                    return Ok((&body[k + 1..], (args, &body[..k])));
                }
                ',' if depth == 0 => {
                    args.push(c_trim(&body[start..k]));
                    start = k + 1;
                }
                _ => {}
            }
        }
        self.fail(
            open,
            "(",
            format!("unbalanced parenthesis: '{name}(' is never closed"),
        )
    }

    fn call(&self, start: &'a str, name: &'a str, open: &'a str) -> PRes<'a, Node> {
        // math functions
        if let Some(&(_, f, sig)) = MATH_FUNCS.iter().find(|e| e.0 == name) {
            let (rest, args) = self.formula_args(open, name)?;
            if args.len() != f.arity() {
                return self.fail(
                    start,
                    name,
                    format!(
                        "{name}() takes {} ({sig}), but {} given",
                        plural(f.arity(), "argument", "arguments"),
                        plural(args.len(), "was", "were")
                    ),
                );
            }
            return Ok((
                rest,
                Node {
                    kind: NodeKind::Math(f, args),
                    span: self.span(start, rest),
                },
            ));
        }

        let (rest, (args, contents)) = self.raw_args(open, name)?;
        let span = self.span(start, rest);
        let node = |kind| Ok((rest, Node { kind, span }));

        // group and region functions
        if let Some(&(func, garg)) = GROUP_FUNCS.iter().find(|e| e.0 == name) {
            let base = if garg == GroupArg::None { 1 } else { 2 };
            let sig = match garg {
                GroupArg::None => format!("{func}(group) or {func}(group,region)"),
                GroupArg::Dim => format!("{func}(group,dim) or {func}(group,dim,region), dim = x, y or z"),
                GroupArg::Dir => format!(
                    "{func}(group,dir) or {func}(group,dir,region), dir = xmin, xmax, ymin, ymax, zmin or zmax"
                ),
                GroupArg::DimDim => format!(
                    "{func}(group,dimdim) or {func}(group,dimdim,region), dimdim = xx, yy, zz, xy, yz or xz"
                ),
            };
            if args.len() != base && args.len() != base + 1 {
                return self.fail(start, name, format!("wrong number of arguments: use {sig}"));
            }
            if args[0].is_empty() {
                return self.fail(start, name, format!("missing group ID: use {sig}"));
            }
            let arg = if base == 2 {
                let a = args[1];
                let ok: &[&str] = match garg {
                    GroupArg::Dim => &["x", "y", "z"],
                    GroupArg::Dir => &["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"],
                    _ => &["xx", "yy", "zz", "xy", "yz", "xz"],
                };
                if !ok.contains(&a) {
                    let at = if a.is_empty() { start } else { a };
                    return self.fail(
                        at,
                        a,
                        format!("invalid argument '{a}' to {func}(): use {sig}"),
                    );
                }
                Some(a.to_string())
            } else {
                None
            };
            let region = if args.len() == base + 1 {
                let r = args[base];
                if r.is_empty() {
                    return self.fail(start, name, format!("missing region ID: use {sig}"));
                }
                Some(r.to_string())
            } else {
                None
            };
            return node(NodeKind::Group {
                func,
                group: args[0].to_string(),
                arg,
                region,
            });
        }

        // special functions
        if SPECIAL_FUNCS.contains(&name) || FEATURE_FUNCS.contains(&name) || name.starts_with("py_")
        {
            let want = |n: usize, sig: &str| -> Result<(), nom::Err<PErr<'a>>> {
                if args.len() != n || args.iter().any(|a| a.is_empty()) {
                    Err(nom::Err::Failure(PErr {
                        at: start,
                        word: name.to_string(),
                        msg: format!("invalid {name}() call: use {sig}"),
                    }))
                } else {
                    Ok(())
                }
            };
            let reduction = match name {
                "sum" => Some(Reduction::Sum),
                "min" => Some(Reduction::Min),
                "max" => Some(Reduction::Max),
                "ave" => Some(Reduction::Ave),
                "trap" => Some(Reduction::Trap),
                "slope" => Some(Reduction::Slope),
                _ => None,
            };
            if reduction.is_some() || name == "sort" || name == "rsort" {
                want(1, &format!("{name}(c_ID), {name}(c_ID[N]), {name}(f_ID), {name}(f_ID[N]) or {name}(v_name)"))?;
                let source = self.vector_source(args[0], name)?;
                return match reduction {
                    Some(func) => node(NodeKind::Reduce { func, source }),
                    None => {
                        let func = if name == "sort" { "sort" } else { "rsort" };
                        node(NodeKind::VectorValued { func, source })
                    }
                };
            }
            let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
            match name {
                "gmask" => {
                    want(1, "gmask(group)")?;
                    return node(NodeKind::Mask {
                        func: MaskFn::Group,
                        group: Some(args[0].into()),
                        region: None,
                    });
                }
                "rmask" => {
                    want(1, "rmask(region)")?;
                    return node(NodeKind::Mask {
                        func: MaskFn::Region,
                        group: None,
                        region: Some(args[0].into()),
                    });
                }
                "grmask" => {
                    want(2, "grmask(group,region)")?;
                    return node(NodeKind::Mask {
                        func: MaskFn::GroupRegion,
                        group: Some(args[0].into()),
                        region: Some(args[1].into()),
                    });
                }
                "next" | "is_file" | "is_os" | "extract_setting" => {
                    let sig = match name {
                        "next" => "next(name) with the name of a file- or atomfile-style variable",
                        "is_file" => "is_file(path)",
                        "is_os" => "is_os(regex)",
                        _ => "extract_setting(keyword)",
                    };
                    want(1, sig)?;
                }
                "label2type" | "is_typelabel" => {
                    // The label may contain commas: split at the first one only, untrimmed,
                    // like LAMMPS.
                    let Some(comma) = contents.find(',') else {
                        return self.fail(
                            start,
                            name,
                            format!("invalid {name}() call: use {name}(kind,label)"),
                        );
                    };
                    let kind = &contents[..comma];
                    let label = &contents[comma + 1..];
                    if !["atom", "bond", "angle", "dihedral", "improper"].contains(&kind) {
                        return self.fail(
                            contents,
                            kind,
                            format!("invalid kind '{kind}' in {name}(): use atom, bond, angle, dihedral or improper"),
                        );
                    }
                    return node(NodeKind::Special {
                        func: name.to_string(),
                        args: strings(&[kind, label]),
                    });
                }
                "is_timeout" => {
                    if !c_trim(contents).is_empty() {
                        return self.fail(start, name, "is_timeout() takes no arguments");
                    }
                    return node(NodeKind::Special {
                        func: name.to_string(),
                        args: vec![],
                    });
                }
                "is_available" => want(2, "is_available(category,name)")?,
                "is_active" => want(2, "is_active(category,feature)")?,
                "is_defined" => want(2, "is_defined(category,id)")?,
                _ => {} // py_name(...): passed through
            }
            return node(NodeKind::Special {
                func: name.to_string(),
                args: strings(&args),
            });
        }

        // unknown function
        self.fail(start, name, unknown_function_message(name))
    }

    /// `c_ID`, `c_ID[N]`, `f_ID`, `f_ID[N]` or `v_name` (lowercase only, N an integer).
    fn vector_source(&self, arg: &'a str, func: &str) -> Result<VectorSource, nom::Err<PErr<'a>>> {
        let bad = |msg: String| {
            nom::Err::Failure(PErr {
                at: arg,
                word: arg.to_string(),
                msg,
            })
        };
        let usage =
            format!("{func}() needs a global vector: c_ID, c_ID[N], f_ID, f_ID[N] or v_name");
        let (kind, body) = if let Some(b) = arg.strip_prefix("c_") {
            ('c', b)
        } else if let Some(b) = arg.strip_prefix("f_") {
            ('f', b)
        } else if let Some(b) = arg.strip_prefix("v_") {
            ('v', b)
        } else {
            return Err(bad(format!("{usage}, not '{arg}'")));
        };
        let (id, column) = match body.find('[') {
            None => (body, None),
            Some(k) => {
                let (rest, ix) = self.index(&body[k..])?;
                if !rest.is_empty() {
                    return Err(bad(format!("unexpected text after ']' in '{arg}'")));
                }
                match ix {
                    Index::Literal(n) => (&body[..k], Some(n as usize)),
                    Index::Variable(_) => {
                        return Err(bad(format!(
                            "only an integer column is allowed in {func}(), not '{arg}'"
                        )))
                    }
                }
            }
        };
        if id.is_empty() {
            return Err(bad(format!("{usage}: the ID is missing in '{arg}'")));
        }
        Ok(match kind {
            'c' => VectorSource::Compute {
                id: id.to_string(),
                column,
            },
            'f' => VectorSource::Fix {
                id: id.to_string(),
                column,
            },
            _ => {
                if column.is_some() {
                    return Err(bad(format!(
                        "{func}() takes a whole vector-style variable, v_name, not an element '{arg}'"
                    )));
                }
                VectorSource::Variable {
                    name: id.to_string(),
                }
            }
        })
    }
}

/// strtod on the longest valid prefix of a LAMMPS number token; None if there is none.
fn strtod_prefix(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    let (mut k, mut ndigits) = (0usize, 0usize);
    while k < b.len() && b[k].is_ascii_digit() {
        k += 1;
        ndigits += 1;
    }
    if k < b.len() && b[k] == b'.' {
        k += 1;
        while k < b.len() && b[k].is_ascii_digit() {
            k += 1;
            ndigits += 1;
        }
    }
    if ndigits == 0 {
        return None;
    }
    let mut end = k;
    if k < b.len() && (b[k] == b'e' || b[k] == b'E') {
        let mut m = k + 1;
        if m < b.len() && (b[m] == b'+' || b[m] == b'-') {
            m += 1;
        }
        let first = m;
        while m < b.len() && b[m].is_ascii_digit() {
            m += 1;
        }
        if m > first {
            end = m;
        }
    }
    s[..end].parse::<f64>().ok()
}

fn is_function_name(w: &str) -> bool {
    MATH_FUNCS.iter().any(|e| e.0 == w)
        || GROUP_FUNCS.iter().any(|e| e.0 == w)
        || SPECIAL_FUNCS.contains(&w)
        || FEATURE_FUNCS.contains(&w)
}

fn all_function_names() -> impl Iterator<Item = &'static str> {
    MATH_FUNCS
        .iter()
        .map(|e| e.0)
        .chain(GROUP_FUNCS.iter().map(|e| e.0))
        .chain(SPECIAL_FUNCS.iter().copied())
        .chain(FEATURE_FUNCS.iter().copied())
}

fn unknown_function_message(name: &str) -> String {
    if THERMO_KEYWORDS.contains(&name) {
        return format!(
            "'{name}' is a thermo keyword, not a function: write '{name}' without parentheses"
        );
    }
    if name == "version" || CONSTANTS.iter().any(|c| c.0 == name) {
        return format!(
            "'{name}' is a constant, not a function: write '{name}' without parentheses"
        );
    }
    if ATOM_VECTORS.contains(&name) {
        return format!("'{name}' is an atom property, not a function: write {name}[atomID] for one atom's value");
    }
    let kind = if GROUP_FUNCS.iter().any(|e| closest_ok(name, e.0)) {
        "group"
    } else {
        "math"
    };
    match closest(name, all_function_names()) {
        Some(s) => format!("unknown {kind} function '{name}': did you mean '{s}'?"),
        None => {
            format!(
            "unknown function '{name}()': the math functions are {}; the group functions are {}; \
             the special functions are {}, {}",
            MATH_FUNCS.iter().map(|e| e.0).collect::<Vec<_>>().join(", "),
            GROUP_FUNCS.iter().map(|e| e.0).collect::<Vec<_>>().join(", "),
            SPECIAL_FUNCS.join(", "),
            FEATURE_FUNCS.join(", ")
        )
        }
    }
}

/// Edit distance with adjacent transpositions (optimal string alignment), for suggestions:
/// "tmep" is 1 away from "temp".
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

fn closest_ok(word: &str, cand: &str) -> bool {
    if word.len() > 64 {
        return false;
    }
    let limit = if word.chars().count() <= 3 { 1 } else { 2 };
    edit_distance(&word.to_ascii_lowercase(), &cand.to_ascii_lowercase()) <= limit
}

fn closest<'c>(word: &str, cands: impl Iterator<Item = &'c str>) -> Option<&'c str> {
    // no name is that long: a huge word (a 1 MB line) is no typo, and the distance would cost
    // its length times each candidate's
    if word.len() > 64 {
        return None;
    }
    let lw = word.to_ascii_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in cands {
        if c == word {
            continue;
        }
        let d = edit_distance(&lw, &c.to_ascii_lowercase());
        if closest_ok(word, c) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|b| b.1)
}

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

    /// `x[123]`-style atom value: `name` is one of [`ATOM_VALUES`]. LAMMPS gives 0.0 for an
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
const MAXBIGINT_DOUBLE: f64 = (i64::MAX - 512) as f64;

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

fn eval_node(n: &Node, text: &str, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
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

fn unknown_name_message(k: &str) -> String {
    if THERMO_KEYWORDS.contains(&k) {
        return format!("thermo keyword '{k}' is not available here");
    }
    if let Some(rest) = k.strip_prefix("V_") {
        return format!(
            "unknown name '{k}': variable references are written with a lowercase v, v_{rest}"
        );
    }
    let consts = CONSTANTS
        .iter()
        .map(|c| c.0)
        .chain(std::iter::once("version"));
    if let Some(s) = closest(k, THERMO_KEYWORDS.iter().copied().chain(consts)) {
        return format!("unknown thermo keyword '{k}': did you mean '{s}'?");
    }
    if let Some(s) = closest(k, all_function_names()) {
        return format!("unknown thermo keyword '{k}': did you mean the function '{s}(...)'?");
    }
    format!(
        "unknown thermo keyword '{k}' (names in a formula are thermo keywords unless they start \
         with c_, f_ or v_, are constants like PI, or are followed by '(' or '[')"
    )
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

// ============================================================================================
// immediate variables, and the formats LAMMPS accepts
// ============================================================================================

/// Split the inside of `$( ... )` into formula and format the way LAMMPS (input.cpp
/// substitute()) does: the format starts after the LAST ':' if that ':' is followed by '%'.
pub fn split_immediate(inner: &str) -> (&str, Option<&str>) {
    match inner.rfind(':') {
        Some(k) if inner[k + 1..].starts_with('%') => (&inner[..k], Some(&inner[k + 1..])),
        _ => (inner, None),
    }
}

/// How LAMMPS prints an immediate variable `$(formula)` (format None, default `%.20g`) or
/// `$(formula:%fmt)`.
///
/// LAMMPS only accepts formats in which it finds `%[0-9 ]*\.[0-9]+[efgEFG]` (a precision is
/// required, flags other than space and `0` are not, `%d` is not); anything before or after is
/// printed as text (`$(1:%.3f m)` gives `1.000 m`). The format is cut to 63 bytes and the
/// result to 255 bytes, as LAMMPS's fixed buffers do.
pub fn format_immediate(value: f64, fmt: Option<&str>) -> Result<String, ExprError> {
    let f = match fmt {
        None => "%.20g",
        Some(f) => {
            let mut end = f.len().min(63);
            while !f.is_char_boundary(end) {
                end -= 1;
            }
            &f[..end]
        }
    };
    if !lammps_immediate_format_ok(f) {
        return Err(ExprError::new(
            0,
            f,
            format!(
                "Incorrect conversion in format string '{f}': LAMMPS accepts here only \
                 %[width].precision followed by e, f, g, E, F or G (e.g. %.6g, %12.4f, %.3e); \
                 it rejects %d, a missing precision and flags like '-', '+' or '#'"
            ),
        ));
    }
    let mut s = c_format(f, value)?;
    if s.len() > 255 {
        let mut end = 255;
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        s.truncate(end);
    }
    Ok(s)
}

/// LAMMPS's check on immediate-variable formats: a regex *search* for
/// `%[0-9 ]*\.[0-9]+[efgEFG]` (utils::strmatch is not anchored).
fn lammps_immediate_format_ok(f: &str) -> bool {
    let b = f.as_bytes();
    (0..b.len()).filter(|&k| b[k] == b'%').any(|k| {
        let mut j = k + 1;
        while j < b.len() && (b[j].is_ascii_digit() || b[j] == b' ') {
            j += 1;
        }
        if j >= b.len() || b[j] != b'.' {
            return false;
        }
        j += 1;
        let first = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j > first && j < b.len() && b"efgEFG".contains(&b[j])
    })
}

/// The check LAMMPS applies to the format of `variable NAME format VAR FMT`:
/// the whole string must match `^% ?-?[0-9]*\.?[0-9]*[efgEFG]$`.
pub fn check_format_variable(f: &str) -> Result<(), ExprError> {
    let b = f.as_bytes();
    let mut j = 0;
    let ok = (|| {
        if b.first() != Some(&b'%') {
            return false;
        }
        j = 1;
        if b.get(j) == Some(&b' ') {
            j += 1;
        }
        if b.get(j) == Some(&b'-') {
            j += 1;
        }
        while b.get(j).is_some_and(|c| c.is_ascii_digit()) {
            j += 1;
        }
        if b.get(j) == Some(&b'.') {
            j += 1;
        }
        while b.get(j).is_some_and(|c| c.is_ascii_digit()) {
            j += 1;
        }
        j + 1 == b.len() && b"efgEFG".contains(&b[j])
    })();
    if ok {
        Ok(())
    } else {
        Err(ExprError::new(
            0,
            f,
            format!(
                "Incorrect conversion in format string '{f}': a format variable takes exactly one \
                 %[ ][-][width][.precision] e, f, g, E, F or G conversion and nothing else"
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// A small engine stand-in.
    #[derive(Default)]
    struct Ctx {
        thermo: HashMap<&'static str, f64>,
        vars: HashMap<String, f64>,
        vecs: HashMap<String, Vec<f64>>,
        step: Option<StepInfo>,
        uniform: Vec<f64>,
        gauss: Vec<f64>,
        seeds: Vec<i32>,
        calls: Vec<String>,
    }

    impl ExprContext for Ctx {
        fn thermo(&mut self, k: &str) -> Option<Result<f64, String>> {
            self.thermo.get(k).map(|&v| Ok(v))
        }
        fn variable(&mut self, name: &str) -> Result<f64, String> {
            self.calls.push(format!("v_{name}"));
            self.vars.get(name).copied().ok_or(format!(
                "Invalid variable reference v_{name} in variable formula"
            ))
        }
        fn variable_vector_element(&mut self, name: &str, i: u64) -> Result<f64, String> {
            let v = self.vecs.get(name).ok_or("no such vector")?;
            v.get(i as usize - 1)
                .copied()
                .ok_or_else(|| "Invalid index into vector-style variable".into())
        }
        fn compute(&mut self, id: &str, index: Option<u64>) -> Result<f64, String> {
            Ok(match index {
                None => 100.0 + id.len() as f64,
                Some(i) => 200.0 + i as f64,
            })
        }
        fn compute_array(&mut self, _id: &str, r: u64, c: u64) -> Result<f64, String> {
            Ok((10 * r + c) as f64)
        }
        fn compute_peratom(&mut self, _id: &str, a: u64, c: Option<u64>) -> Result<f64, String> {
            Ok(1000.0 * a as f64 + c.unwrap_or(0) as f64)
        }
        fn fix(&mut self, _id: &str, index: Option<u64>) -> Result<f64, String> {
            Ok(-(index.unwrap_or(0) as f64))
        }
        fn fix_array(&mut self, _id: &str, r: u64, c: u64) -> Result<f64, String> {
            Ok(-((10 * r + c) as f64))
        }
        fn fix_peratom(&mut self, _id: &str, a: u64, c: Option<u64>) -> Result<f64, String> {
            Ok(-(1000.0 * a as f64 + c.unwrap_or(0) as f64))
        }
        fn global_vector(&mut self, s: &VectorSource) -> Result<Vec<f64>, String> {
            let key = match s {
                VectorSource::Compute { id, column } => format!(
                    "c_{id}{}",
                    column.map(|c| format!("[{c}]")).unwrap_or_default()
                ),
                VectorSource::Fix { id, column } => format!(
                    "f_{id}{}",
                    column.map(|c| format!("[{c}]")).unwrap_or_default()
                ),
                VectorSource::Variable { name } => format!("v_{name}"),
            };
            self.vecs
                .get(&key)
                .cloned()
                .ok_or(format!("no vector {key}"))
        }
        fn group_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
            self.calls.push(format!("{func}({})", args.join(",")));
            if args[0] != "all" {
                return Some(Err(format!(
                    "Group {} in variable formula does not exist",
                    args[0]
                )));
            }
            Some(Ok(2.0))
        }
        fn region_function(
            &mut self,
            func: &str,
            args: &[&str],
            region: &str,
        ) -> Option<Result<f64, String>> {
            self.calls
                .push(format!("{func}({};{region})", args.join(",")));
            Some(Ok(1.0))
        }
        fn atom_value(&mut self, name: &str, atom: u64) -> Result<f64, String> {
            Ok(match name {
                "x" => 1.5 * atom as f64,
                "mass" => 2.0,
                _ => 0.0,
            })
        }
        fn custom_atom_value(
            &mut self,
            name: &str,
            atom: u64,
            col: Option<u64>,
        ) -> Result<f64, String> {
            Ok(name.len() as f64 * 100.0 + atom as f64 + 0.5 * col.unwrap_or(0) as f64)
        }
        fn random_uniform(&mut self, seed: i32) -> Result<f64, String> {
            if self.seeds.is_empty() && seed <= 0 {
                return Err("Invalid math function in variable formula".into());
            }
            self.seeds.push(seed);
            Ok(self.uniform.remove(0))
        }
        fn random_normal(&mut self, seed: i32) -> Result<f64, String> {
            self.seeds.push(seed);
            Ok(self.gauss.remove(0))
        }
        fn step_info(&mut self) -> Option<StepInfo> {
            self.step
        }
        fn special_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
            self.calls.push(format!("{func}[{}]", args.join("|")));
            match func {
                "is_defined" | "is_active" | "is_available" | "is_timeout" => Some(Ok(1.0)),
                "next" => Some(Ok(42.0)),
                "label2type" => Some(Ok(3.0)),
                _ => None,
            }
        }
    }

    fn ev(s: &str) -> f64 {
        let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
        e.eval(&mut NoContext)
            .unwrap_or_else(|e| panic!("eval {s:?}: {e:?}"))
    }

    fn ev_ctx(s: &str, ctx: &mut Ctx) -> f64 {
        let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
        e.eval(ctx).unwrap_or_else(|e| panic!("eval {s:?}: {e:?}"))
    }

    fn perr(s: &str) -> ExprError {
        match parse(s) {
            Ok(e) => panic!("{s:?} parsed as {:?}", e.root()),
            Err(e) => e,
        }
    }

    fn eerr_ctx(s: &str, ctx: &mut Ctx) -> ExprError {
        let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
        match e.eval(ctx) {
            Ok(v) => panic!("{s:?} evaluated to {v}"),
            Err(e) => e,
        }
    }

    fn eerr(s: &str) -> ExprError {
        eerr_ctx(s, &mut Ctx::default())
    }

    fn g17(v: f64) -> String {
        c_format("%.17g", v).unwrap()
    }

    // ---------------------------------------------------------------- precedence, associativity

    #[test]
    fn precedence_levels() {
        assert_eq!(ev("1+2*3"), 7.0);
        assert_eq!(ev("(1+2)*3"), 9.0);
        assert_eq!(ev("2*3^2"), 18.0);
        assert_eq!(ev("1+2<4"), 1.0); // + before <
        assert_eq!(ev("3<2==0"), 1.0); // < before ==
        assert_eq!(ev("1==1&&0"), 0.0); // == before &&
        assert_eq!(ev("1||0&&0"), 1.0); // && before ||
        assert_eq!(ev("0&&1||1"), 1.0);
        assert_eq!(ev("2*3%4"), 2.0); // * and % same level, left to right
        assert_eq!(ev("10 % 3 * 2"), 2.0);
    }

    #[test]
    fn unary_binds_tighter_than_power() {
        // variable.rst "Math Operators": -2^2 is 4
        assert_eq!(ev("-2^2"), 4.0);
        assert_eq!(ev("-(2^2)"), -4.0);
        assert_eq!(ev("2^-2"), 0.25);
        assert_eq!(ev("-2^-2"), 0.25);
        assert_eq!(ev("2*-3^2"), 18.0);
        assert_eq!(ev("1 - -2^2"), -3.0);
        assert_eq!(ev("--2"), 2.0);
        assert_eq!(ev("!0+1"), 2.0);
        assert_eq!(ev("!2+1"), 1.0);
        assert_eq!(ev("!!3"), 1.0);
        assert_eq!(ev("-!0"), -1.0);
        assert_eq!(ev("!-1"), 0.0);
    }

    #[test]
    fn every_level_is_left_associative() {
        assert_eq!(ev("2^3^2"), 64.0);
        assert_eq!(ev("2 ^ 2 ^ 3"), 64.0);
        assert_eq!(ev("2^-1^-1"), 2.0);
        assert_eq!(ev("10-3-2"), 5.0);
        assert_eq!(ev("64/4/2"), 8.0);
        assert_eq!(ev("7%4%2"), 1.0);
        assert_eq!(ev("3>2>1"), 0.0);
        assert_eq!(ev("1==1==1"), 1.0);
        assert_eq!(ev("1||1|^1"), 0.0); // (1||1)|^1
        assert_eq!(ev("1|^1||1"), 1.0);
    }

    #[test]
    fn comparisons_and_logic_return_one_or_zero() {
        for (f, v) in [
            ("2<3", 1.0),
            ("3<3", 0.0),
            ("3<=3", 1.0),
            ("4>3", 1.0),
            ("3>3", 0.0),
            ("3>=3", 1.0),
            ("2==2", 1.0),
            ("2!=2", 0.0),
            ("1 == 1.0", 1.0),
            ("0.1+0.2 == 0.3", 0.0),
            ("5&&-2", 1.0),
            ("5&&0", 0.0),
            ("0||0", 0.0),
            ("0||3", 1.0),
            ("2 |^ 3", 0.0),
            ("0|^3", 1.0),
            ("0|^0", 0.0),
            ("!0", 1.0),
            ("!7", 0.0),
        ] {
            assert_eq!(ev(f), v, "{f}");
        }
        // NaN compares false, is "true" for && and !
        assert_eq!(ev("(-1)^0.5 == (-1)^0.5"), 0.0);
        assert_eq!(ev("(-1)^0.5 != 1"), 1.0);
        assert_eq!(ev("!((-1)^0.5)"), 0.0);
    }

    #[test]
    fn whitespace_is_skipped_between_tokens() {
        assert_eq!(ev(" \t1 +\n2 *\r3 "), 7.0);
        assert_eq!(ev("sqrt( 4 )"), 2.0);
    }

    // ---------------------------------------------------------------- numbers and constants

    #[test]
    fn number_forms() {
        for (f, v) in [
            ("1e-3", 1e-3),
            (".5", 0.5),
            ("2.", 2.0),
            ("1E+5", 1e5),
            ("1.e2", 100.0),
            ("007", 7.0),
            (".5e1", 5.0),
            ("2.5e+2", 250.0),
            ("3.0E-20", 3.0e-20),
            ("0", 0.0),
            // LAMMPS scans [0-9.]+ and an exponent, then std::stod takes the longest valid prefix
            ("1.2.3", 1.2),
            ("1e", 1.0),
            ("1e+", 1.0),
        ] {
            assert_eq!(ev(f), v, "{f}");
        }
        assert_eq!(ev("123456789012345678901234"), 1.2345678901234568e23);
        assert_eq!(ev("2.2250738585072014e-308"), f64::MIN_POSITIVE);
    }

    #[test]
    fn constants() {
        assert_eq!(ev("PI"), std::f64::consts::PI);
        assert_eq!(ev("yes+on+true"), 3.0);
        assert_eq!(ev("no+off+false"), 0.0);
        assert_eq!(ev("version"), 20250722.0);
        assert_eq!(ev("version >= 20250722"), 1.0);
    }

    #[test]
    fn negative_zero_result_is_reported_as_zero() {
        assert_eq!(ev("0*-1").to_bits(), 0.0f64.to_bits());
        assert_eq!(ev("-0").to_bits(), 0.0f64.to_bits());
        // ... but inner values keep their sign, as in LAMMPS: atan2(-0,-1) = -PI
        assert_eq!(ev("atan2(0*-1,-1)"), -std::f64::consts::PI);
    }

    // ---------------------------------------------------------------- math functions

    #[test]
    fn math_functions() {
        let pi = std::f64::consts::PI;
        for (f, v) in [
            ("sqrt(16)", 4.0),
            ("exp(0)", 1.0),
            ("exp(1)", 1f64.exp()),
            ("ln(1)", 0.0),
            ("ln(2)", 2f64.ln()),
            ("log(1000)", 3.0),
            ("abs(-3)", 3.0),
            ("abs(3)", 3.0),
            ("sign(-2.5)", -1.0),
            ("sign(0)", 1.0),
            ("sign(0*-1)", 1.0),
            ("sign(3)", 1.0),
            ("sin(PI/2)", 1.0),
            ("cos(0)", 1.0),
            ("tan(0)", 0.0),
            ("asin(1)", pi / 2.0),
            ("acos(1)", 0.0),
            ("atan(1)", pi / 4.0),
            ("atan2(1,1)", pi / 4.0),
            ("atan2(-1,-1)", -3.0 * pi / 4.0),
            ("ceil(2.1)", 3.0),
            ("ceil(-2.5)", -2.0),
            ("floor(-2.5)", -3.0),
            ("floor(2.9)", 2.0),
            ("round(2.5)", 3.0),
            ("round(-2.5)", -2.0),
            ("round(-2.6)", -3.0),
            ("round(2.4999)", 2.0),
            ("ternary(1,2,3)", 2.0),
            ("ternary(0,2,3)", 3.0),
            ("ternary(2>1, 10, 20)", 10.0),
            ("ternary(-0.5,2,3)", 2.0),
            ("ternary(2,3,4)*2", 6.0),
        ] {
            assert_eq!(ev(f), v, "{f}");
        }
        assert!(ev("ln((-1)^0.5)").is_nan()); // NaN passes the <= 0 check, as in LAMMPS
        assert_eq!(ev("sign((-1)^0.5)"), -1.0); // NaN >= 0 is false
    }

    #[test]
    fn ternary_evaluates_only_the_chosen_branch() {
        // LAMMPS: ternary(1,2,sqrt(-1)) = 2 and ternary(0,1/0,3) = 3
        assert_eq!(ev("ternary(1,2,sqrt(-1))"), 2.0);
        assert_eq!(ev("ternary(0,1/0,3)"), 3.0);
        let mut c = Ctx {
            uniform: vec![0.25, 0.5],
            ..Default::default()
        };
        assert_eq!(
            ev_ctx("ternary(1,2,random(0,1,5))+random(0,1,5)", &mut c),
            2.25
        );
        assert_eq!(c.uniform, vec![0.5]);
    }

    #[test]
    fn power_rules() {
        assert_eq!(ev("0^0"), 1.0);
        assert_eq!(ev("((-1)^0.5)^0"), 1.0); // exponent 0 gives 1 before anything else
        assert_eq!(ev("0^2"), 0.0);
        assert!(ev("(-8)^(1/3)").is_nan());
        assert_eq!(ev("2^0.5^2"), 2.0000000000000004);
    }

    #[test]
    fn modulo_is_fmod() {
        assert_eq!(ev("-7%3"), -1.0);
        assert_eq!(ev("7.5%-2"), 1.5);
        assert_eq!(ev("-7.5%2"), -1.5);
    }

    #[test]
    fn random_and_normal_use_the_context_generator() {
        let mut c = Ctx {
            uniform: vec![0.25],
            gauss: vec![-1.5],
            ..Default::default()
        };
        assert_eq!(ev_ctx("random(2,4,123)", &mut c), 2.5);
        assert_eq!(ev_ctx("normal(1,2,7.9)", &mut c), -2.0);
        assert_eq!(c.seeds, vec![123, 7]); // seeds are truncated to int
                                           // the first seed must be positive (checked by the context, as LAMMPS does at creation)
        let e = eerr_ctx(
            "random(0,1,0)",
            &mut Ctx {
                uniform: vec![0.5],
                ..Default::default()
            },
        );
        assert!(e.message.contains("Invalid math function"), "{e:?}");
        let e = eerr_ctx(
            "normal(0,-1,5)",
            &mut Ctx {
                gauss: vec![0.5],
                ..Default::default()
            },
        );
        assert!(e.message.contains("sigma"), "{e:?}");
        assert_eq!(e.word, "normal(0,-1,5)");
    }

    fn at(step: i64, begin: i64, end: i64) -> Ctx {
        Ctx {
            step: Some(StepInfo {
                step,
                begin,
                end,
                running: true,
                dt: 0.005,
                dt_reset: false,
            }),
            ..Default::default()
        }
    }

    #[test]
    fn time_dependent_functions() {
        let mut c = at(50, 0, 100);
        assert_eq!(ev_ctx("ramp(1,3)", &mut c), 2.0);
        let mut c = at(0, 0, 100);
        c.step.as_mut().unwrap().running = false;
        assert_eq!(ev_ctx("ramp(1,3)", &mut c), 1.0); // between runs: x
        let mut c = at(7, 5, 5); // begin == end: delta is not divided (LAMMPS quirk)
        assert_eq!(ev_ctx("ramp(1,3)", &mut c), 5.0);
        // doc examples: stagger(1000,100) -> 100,1000,1100,2000,2100
        let seq = |f: &str, steps: &[i64]| -> Vec<f64> {
            steps.iter().map(|&s| ev_ctx(f, &mut at(s, 0, 0))).collect()
        };
        assert_eq!(
            seq("stagger(1000,100)", &[0, 100, 1000, 1100, 2050]),
            vec![100.0, 1000.0, 1100.0, 2000.0, 2100.0]
        );
        assert_eq!(
            seq("logfreq(100,4,10)", &[0, 100, 200, 399, 400, 1000, 4000]),
            vec![100.0, 200.0, 300.0, 400.0, 1000.0, 2000.0, 10000.0]
        );
        assert_eq!(
            seq("logfreq2(100,18,10)", &[0, 100, 150, 950, 1000]),
            vec![100.0, 150.0, 200.0, 1000.0, 1500.0]
        );
        assert_eq!(
            seq("stride(1000,2000,100)", &[0, 1000, 1950]),
            vec![1000.0, 1100.0, 2000.0]
        );
        assert_eq!(
            seq("stride(1000,2000,100)", &[2000]),
            vec![MAXBIGINT_DOUBLE]
        );
        assert_eq!(
            seq(
                "stride2(1000,2000,100,1350,1360,1)",
                &[0, 1200, 1300, 1350, 1359, 1360, 1400]
            ),
            vec![1000.0, 1300.0, 1350.0, 1351.0, 1360.0, 1400.0, 1500.0]
        );
        let mut c = at(40, 0, 0);
        assert_eq!(ev_ctx("vdisplace(1,2)", &mut c), 1.0 + 2.0 * 40.0 * 0.005);
        let mut c = at(40, 20, 0);
        let omega = 2.0 * std::f64::consts::PI / 0.3;
        assert_eq!(
            ev_ctx("swiggle(1,2,0.3)", &mut c),
            1.0 + 2.0 * (omega * 20.0 * 0.005).sin()
        );
        assert_eq!(
            ev_ctx("cwiggle(1,2,0.3)", &mut c),
            1.0 + 2.0 * (1.0 - (omega * 20.0 * 0.005).cos())
        );
    }

    // ---------------------------------------------------------------- engine-provided items

    #[test]
    fn thermo_keywords_and_references() {
        let mut c = Ctx::default();
        c.thermo.insert("vol", 1000.0);
        c.thermo.insert("step", 20.0);
        c.vars.insert("a".into(), 2.5);
        c.vars.insert("n".into(), 2.7);
        c.vecs.insert("vec".into(), vec![10.0, 20.0, 30.0]);
        assert_eq!(ev_ctx("vol/10*step", &mut c), 2000.0);
        assert_eq!(ev_ctx("v_a*2", &mut c), 5.0);
        assert_eq!(ev_ctx("v_vec[2]+v_vec[v_n]", &mut c), 40.0); // v_n = 2.7 truncates to 2
        assert_eq!(ev_ctx("c_thermo_temp", &mut c), 100.0 + 11.0);
        assert_eq!(ev_ctx("c_p[3]", &mut c), 203.0);
        assert_eq!(ev_ctx("c_p[3][2]", &mut c), 32.0);
        assert_eq!(ev_ctx("C_pe[7]", &mut c), 7000.0);
        assert_eq!(ev_ctx("C_pe[7][2]", &mut c), 7002.0);
        assert_eq!(
            ev_ctx("f_1+f_1[2]+f_1[1][2]+F_1[3]+F_1[3][1]", &mut c),
            -(0.0 + 2.0 + 12.0 + 3000.0 + 3001.0)
        );
        assert_eq!(ev_ctx("x[4]+mass[1]", &mut c), 8.0);
        assert_eq!(ev_ctx("x[v_n]", &mut c), 3.0);
        assert_eq!(ev_ctx("d_foo[2]", &mut c), 502.0);
        assert_eq!(ev_ctx("i2_bar[2][4]", &mut c), 604.0);
    }

    #[test]
    fn group_and_region_functions() {
        let mut c = Ctx::default();
        assert_eq!(
            ev_ctx(
                "count(all)+xcm(all,x)+bound( all , zmax )+inertia(all,xy)",
                &mut c
            ),
            8.0
        );
        assert_eq!(ev_ctx("count(all,box)+vcm(all,z,box)", &mut c), 2.0);
        assert_eq!(
            c.calls,
            [
                "count(all)",
                "xcm(all,x)",
                "bound(all,zmax)",
                "inertia(all,xy)",
                "count(all;box)",
                "vcm(all,z;box)"
            ]
        );
        let e = eerr_ctx("mass(nogroup)", &mut c);
        assert_eq!(
            e.message,
            "Group nogroup in variable formula does not exist"
        );
        assert_eq!(e.word, "mass(nogroup)");
        // "ke" is the thermo keyword, "ke(all)" the group function
        c.thermo.insert("ke", 0.5);
        assert_eq!(ev_ctx("ke+ke(all)", &mut c), 2.5);
    }

    #[test]
    fn reductions_follow_lammps() {
        let mut c = Ctx::default();
        c.vecs.insert("c_v".into(), vec![1.0, 2.0, 4.0]);
        c.vecs.insert("f_a[2]".into(), vec![3.0, 1.0]);
        c.vecs.insert("v_w".into(), vec![]);
        c.vecs.insert("c_big".into(), vec![3e20, 5e20]);
        c.vecs.insert("c_one".into(), vec![7.0]);
        assert_eq!(ev_ctx("sum(c_v)", &mut c), 7.0);
        assert_eq!(ev_ctx("min(c_v)+max(f_a[2])", &mut c), 4.0);
        assert_eq!(ev_ctx("ave(c_v)", &mut c), 7.0 / 3.0);
        assert_eq!(ev_ctx("trap(c_v)", &mut c), 7.0 - 2.5);
        assert_eq!(ev_ctx("slope(c_v)", &mut c), 1.5);
        assert_eq!(ev_ctx("slope(c_one)", &mut c), 1e20);
        assert_eq!(ev_ctx("min(c_big)", &mut c), 1e20); // min starts from BIG = 1e20
        assert_eq!(ev_ctx("sum(v_w)", &mut c), 0.0);
        assert!(eerr_ctx("ave(v_w)", &mut c)
            .message
            .contains("empty vector"));
        assert!(eerr_ctx("sort(c_v)", &mut c)
            .message
            .contains("returns a vector"));
    }

    #[test]
    fn special_and_feature_functions() {
        let mut c = Ctx::default();
        assert_eq!(
            ev_ctx(
                "is_defined(variable,a)+is_active(package , omp)+is_available(command,run)",
                &mut c
            ),
            3.0
        );
        assert_eq!(ev_ctx("next(f)+is_timeout()", &mut c), 43.0);
        assert_eq!(ev_ctx("label2type(atom,C1,x)", &mut c), 3.0);
        assert_eq!(
            c.calls,
            [
                "is_defined[variable|a]",
                "is_active[package|omp]",
                "is_available[command|run]",
                "next[f]",
                "is_timeout[]",
                "label2type[atom|C1,x]"
            ]
        );
        assert_eq!(ev_ctx("is_file(/nonexistent/file/x)", &mut c), 0.0);
        assert!(eerr_ctx("is_os(Linux)", &mut c)
            .message
            .contains("not available"));
        assert!(eerr_ctx("gmask(all)", &mut c)
            .message
            .contains("atom-style"));
    }

    #[test]
    fn both_sides_of_logic_operators_are_evaluated() {
        let mut c = Ctx {
            uniform: vec![0.1, 0.2],
            ..Default::default()
        };
        ev_ctx("0 && random(0,1,3) || random(0,1,3)", &mut c);
        assert!(c.uniform.is_empty());
    }

    #[test]
    fn per_atom_items_are_rejected_in_scalar_evaluation() {
        for f in ["x", "vx*2", "radius", "d_foo"] {
            let e = eerr(f);
            assert!(e.message.starts_with("per-atom value"), "{f}: {e:?}");
        }
    }

    #[test]
    fn lammps_stack_depth_flags_formulas_lammps_gets_wrong() {
        // LAMMPS 22 Jul 2025: "----1" -> 1 and "!!!!0" -> 0 (fine), but "-----1" and
        // "!!!!!!0" -> "Invalid syntax in variable formula", "0|^0 != 0<=1+!4" -> 0 (should
        // be 1), "0|^0 != 0<=1" -> 1 (fine): its stacks hold 4 entries.
        let d = |f: &str| parse(f).unwrap().lammps_stack_depth();
        assert_eq!(d("----1"), 4);
        assert_eq!(d("!!!!0"), 4);
        assert_eq!(d("-----1"), 5);
        assert_eq!(d("0|^0 != 0<=1"), 4);
        assert_eq!(d("0|^0 != 0<=1+!4"), 5);
        assert_eq!(ev("0|^0 != 0<=1+!4"), 1.0); // the documented precedence
        assert_eq!(d("0|^(0 != 0<=1+!4)"), 4); // parentheses get fresh stacks
        assert_eq!(d("1+2+3+4+5+6"), 2);
        assert_eq!(d("sqrt(1+2*3^4)"), 4);
    }

    #[test]
    fn ast_is_reusable() {
        let e = parse("v_a*2").unwrap();
        let mut c = Ctx::default();
        c.vars.insert("a".into(), 1.0);
        assert_eq!(e.eval(&mut c).unwrap(), 2.0);
        c.vars.insert("a".into(), 4.0);
        assert_eq!(e.eval(&mut c).unwrap(), 8.0);
        assert_eq!(e.text(), "v_a*2");
    }

    // ---------------------------------------------------------------- errors

    fn check(e: &ExprError, pos: usize, word: &str, msg_part: &str) {
        assert_eq!((e.pos, e.word.as_str()), (pos, word), "{e:?}");
        assert!(
            e.message.contains(msg_part),
            "{:?} does not contain {msg_part:?}",
            e.message
        );
    }

    #[test]
    fn parse_errors() {
        check(
            &perr("sqr(2)"),
            0,
            "sqr",
            "unknown math function 'sqr': did you mean 'sqrt'?",
        );
        check(&perr("1+(2*3"), 2, "(", "unbalanced parenthesis");
        check(&perr("1+2)"), 3, ")", "unbalanced parenthesis");
        check(&perr(""), 0, "", "empty formula");
        check(&perr("   "), 0, "", "empty formula");
        check(&perr("1+"), 2, "", "ends after '+'");
        check(&perr("1 + * 2"), 4, "*", "expected a value");
        check(&perr("()"), 0, "()", "empty parentheses");
        check(&perr("+1"), 0, "+", "no unary '+'");
        check(&perr("2 3"), 2, "3", "missing operator");
        check(&perr("2 (3)"), 2, "(", "missing operator before '('");
        check(&perr("2x"), 1, "x", "missing operator");
        check(&perr("1e5e5"), 3, "e5", "missing operator");
        check(&perr("1,2"), 1, ",", "between the arguments");
        check(&perr("2=3"), 1, "=", "use '=='");
        check(&perr("2&3"), 1, "&", "use '&&'");
        check(&perr("2|3"), 1, "|", "'||'");
        check(&perr("1 ! 2"), 2, "!", "'!'");
        check(&perr("a ? b"), 2, "?", "unexpected character '?'");
        check(&perr("."), 0, ".", "not a number");
        check(&perr(".e5"), 0, ".e5", "not a number");
        check(&perr("1e400"), 0, "1e400", "out of the range");
        check(&perr("1e-310"), 0, "1e-310", "out of the range");
        check(&perr("sqrt (4)"), 0, "sqrt", "no space is allowed");
        check(
            &perr("sqrt()"),
            0,
            "sqrt",
            "takes 1 argument (sqrt(x)), but 0 were given",
        );
        check(&perr("sqrt(1,2)"), 0, "sqrt", "but 2 were given");
        check(&perr("atan2(1,)"), 8, ")", "empty argument");
        check(&perr("1+atan2(1"), 7, "(", "'atan2(' is never closed");
        check(&perr("ternary(1,2)"), 0, "ternary", "takes 3 arguments");
        check(&perr("stride2(1,2,3,4,5,6,7)"), 19, ",", "at most 6");
        check(
            &perr("vol(1)"),
            0,
            "vol",
            "is a thermo keyword, not a function",
        );
        check(&perr("PI(1)"), 0, "PI", "is a constant");
        check(&perr("xcm(all)"), 0, "xcm", "xcm(group,dim)");
        check(&perr("xcm(all,q)"), 8, "q", "invalid argument 'q' to xcm()");
        check(&perr("bound(all,xlo)"), 10, "xlo", "xmin");
        check(&perr("count()"), 0, "count", "missing group ID");
        check(&perr("sum(x)"), 4, "x", "needs a global vector");
        check(
            &perr("sum(v_a[2])"),
            4,
            "v_a[2]",
            "whole vector-style variable",
        );
        check(&perr("is_timeout(1)"), 0, "is_timeout", "no arguments");
        check(&perr("label2type(atoms,C)"), 11, "atoms", "invalid kind");
        check(
            &perr("is_active(pair)"),
            0,
            "is_active",
            "is_active(category,feature)",
        );
        check(&perr("x[]"), 1, "[]", "empty brackets");
        check(&perr("x[0]"), 2, "0", "must be positive");
        check(&perr("x[1+2]"), 2, "1+2", "only an integer or v_name");
        check(&perr("x[1"), 1, "[", "never closed");
        check(&perr("c_p[1][2][3]"), 9, "[", "at most 2");
        check(&perr("v_a[1][2]"), 6, "[", "at most 1");
        check(&perr("foo[1]"), 0, "foo", "not an atom property");
        check(&perr("C_pe"), 0, "C_pe", "needs an atom ID");
        check(&perr("c_"), 0, "c_", "no compute ID");
        check(&perr("v_"), 0, "v_", "no variable name");
        check(
            &perr("x[v_a-b]"),
            2,
            "v_a-b",
            "letters, numbers or underscores",
        );
    }

    #[test]
    fn evaluation_errors() {
        check(&eerr("1/0"), 1, "/", "division by zero");
        check(
            &eerr("2 / (1-1)"),
            2,
            "/",
            "division by zero: '(1-1)' evaluates to 0",
        );
        check(&eerr("5%0"), 1, "%", "modulo by zero");
        check(&eerr("0^-1"), 1, "^", "0 raised to the negative power -1");
        check(
            &eerr("1+sqrt(-1)"),
            2,
            "sqrt(-1)",
            "sqrt() of negative value -1",
        );
        check(
            &eerr("ln(0)"),
            0,
            "ln(0)",
            "ln() of zero or negative value 0",
        );
        check(
            &eerr("log(-2)"),
            0,
            "log(-2)",
            "log() of zero or negative value -2",
        );
        check(&eerr("asin(2)"), 0, "asin(2)", "outside [-1,1]");
        check(&eerr("acos(-1.5)"), 0, "acos(-1.5)", "outside [-1,1]");
        check(
            &eerr("stagger(100,1000)"),
            0,
            "stagger(100,1000)",
            "x > y > 0",
        );
        check(
            &eerr("logfreq(100,10,10)"),
            0,
            "logfreq(100,10,10)",
            "y < z",
        );
        check(&eerr("stride(5,1,1)"), 0, "stride(5,1,1)", "x <= y");
        check(
            &eerr("ramp(1,2)"),
            0,
            "ramp(1,2)",
            "needs the current timestep",
        );
        check(
            &eerr_ctx("swiggle(1,2,0)", &mut at(5, 0, 10)),
            0,
            "swiggle(1,2,0)",
            "period z must not be 0",
        );
        check(
            &eerr_ctx("logfreq3(10,25,1000)", &mut at(1001, 0, 2000)),
            0,
            "logfreq3(10,25,1000)",
            "past the last step",
        );
        check(
            &eerr_ctx("logfreq2(10,5,1)", &mut at(20, 0, 0)),
            0,
            "logfreq2(10,5,1)",
            "never advances",
        );
        let mut c = at(5, 0, 10);
        c.step.as_mut().unwrap().dt_reset = true;
        check(
            &eerr_ctx("vdisplace(1,2)", &mut c),
            0,
            "vdisplace(1,2)",
            "fix dt/reset",
        );
        check(&eerr("2*foo"), 2, "foo", "unknown thermo keyword 'foo'");
        check(&eerr("tmep"), 0, "tmep", "did you mean 'temp'?");
        check(&eerr("pi*2"), 0, "pi", "did you mean 'PI'?");
        check(
            &eerr("v_nope+1"),
            0,
            "v_nope",
            "Invalid variable reference v_nope",
        );
        check(
            &eerr("x"),
            0,
            "x",
            "per-atom value in an equal-style formula",
        );
        check(&eerr("x[v_nope]"), 0, "x[v_nope]", "v_nope");
        let mut c = Ctx::default();
        c.vars.insert("z".into(), 0.4);
        check(
            &eerr_ctx("x[v_z]", &mut c),
            0,
            "x[v_z]",
            "must be a positive integer",
        );
        check(
            &eerr("gmask(all)"),
            0,
            "gmask(all)",
            "only be used in atom-style",
        );
        let none = |f: &str| parse(f).unwrap().eval(&mut NoContext).unwrap_err();
        check(&none("count(all)"), 0, "count(all)", "not available here");
        check(&none("is_os(x)"), 0, "is_os(x)", "not available here");
        check(
            &none("c_foo"),
            0,
            "c_foo",
            "compute 'foo' is not available here",
        );
        check(
            &none("vol"),
            0,
            "vol",
            "thermo keyword 'vol' is not available here",
        );
        check(
            &none("random(0,1,5)"),
            0,
            "random(0,1,5)",
            "not available here",
        );
    }

    #[test]
    fn caret_points_at_the_problem() {
        let e = perr("1 + sqr(2)");
        assert_eq!(e.caret("1 + sqr(2)"), "1 + sqr(2)\n    ^");
    }

    // ---------------------------------------------------------------- formatting

    #[test]
    fn immediate_format_rules() {
        // default %.20g
        assert_eq!(
            format_immediate(1.0 / 3.0, None).unwrap(),
            "0.33333333333333331483"
        );
        assert_eq!(format_immediate(100.0, None).unwrap(), "100");
        assert_eq!(format_immediate(1e21, None).unwrap(), "1e+21");
        // accepted forms (regex search for %[0-9 ]*\.[0-9]+[efgEFG])
        assert_eq!(format_immediate(1.0, Some("%.3f m")).unwrap(), "1.000 m");
        assert_eq!(format_immediate(1.0, Some("%10.4f")).unwrap(), "    1.0000");
        assert_eq!(format_immediate(1.0, Some("%08.3f")).unwrap(), "0001.000");
        assert_eq!(format_immediate(1.0, Some("% .3f")).unwrap(), " 1.000");
        assert_eq!(format_immediate(1.0, Some("%.3f%%")).unwrap(), "1.000%");
        assert_eq!(format_immediate(1.0, Some("%.3F")).unwrap(), "1.000");
        // rejected by LAMMPS: "Incorrect conversion in format string"
        for f in ["%g", "%d", "%5.1d", "%-10.4f", "%+.3e", "%#.3g", "%f"] {
            let e = format_immediate(1.0, Some(f)).unwrap_err();
            assert!(
                e.message
                    .starts_with("Incorrect conversion in format string"),
                "{f}"
            );
        }
        // result is cut at 255 bytes (LAMMPS snprintf into a 256-byte buffer)
        let long = format_immediate(1.0, Some("%.300f")).unwrap();
        assert_eq!(long.len(), 255);
        assert!(long.starts_with("1.000"));
        // splitting $(...) text
        assert_eq!(split_immediate("v_a/2:%.3f"), ("v_a/2", Some("%.3f")));
        assert_eq!(split_immediate("1:x%.3f"), ("1:x%.3f", None));
        assert_eq!(split_immediate("1:%1.3e:%.2f"), ("1:%1.3e", Some("%.2f")));
        assert_eq!(split_immediate("1+2"), ("1+2", None));
    }

    #[test]
    fn format_variable_rule() {
        for f in ["%.15g", "%g", "%10.4f", "% -10.4f", "%e", "%.3E", "%5G"] {
            assert!(check_format_variable(f).is_ok(), "{f}");
        }
        for f in ["%d", "%.3f m", "x%g", "%+g", "%#g", "%-.3f%%"] {
            assert!(check_format_variable(f).is_err(), "{f}");
        }
    }

    #[test]
    fn equal_style_values_are_passed_through_15_digits() {
        // LAMMPS 22 Jul 2025:  variable a equal 1/3 ; variable b equal v_a*3-1
        //                      print "$(v_b:%.17g) $(v_a:%.17g)"
        // printed: -1.1102230246251601e-15 0.33333333333333298
        let a = equal_style_round_trip(1.0 / 3.0);
        assert_eq!(g17(a), "0.33333333333333298");
        let mut c = Ctx::default();
        c.vars.insert("a".into(), a);
        let b = ev_ctx("v_a*3-1", &mut c);
        assert_eq!(g17(equal_style_round_trip(b)), "-1.1102230246251601e-15");
    }

    // ---------------------------------------------------------------- against LAMMPS

    /// Ground truth from LAMMPS 22 Jul 2025 (pip wheel 2025.7.22.4). For each formula F the
    /// deck had `variable aN equal "F"` and `print "$(F:%.17g)|$(v_aN:%.17g)|$(F)"`; the three
    /// printed fields are kept: full value, value read back through v_aN (15 digits), and the
    /// default %.20g form.
    const LAMMPS_FORMULAS: &[(&str, &str, &str, &str)] = &[
        ("1+2*3^2-4/8", "18.5", "18.5", "18.5"),
        ("-2^2+3*-1", "1", "1", "1"),
        ("2^3^2", "64", "64", "64"),
        ("2^-3^2", "0.015625", "0.015625", "0.015625"),
        ("1||1|^1", "0", "0", "0"),
        ("1|^1||1", "1", "1", "1"),
        ("7%4%2", "1", "1", "1"),
        ("2*3%4", "2", "2", "2"),
        ("-7.5%2", "-1.5", "-1.5", "-1.5"),
        ("10-3-2", "5", "5", "5"),
        ("64/4/2", "8", "8", "8"),
        ("!0+!5*3", "1", "1", "1"),
        ("1<2==1&&3>=3", "1", "1", "1"),
        ("1 - -2^2", "-3", "-3", "-3"),
        (
            "(1.5e-3+.5)*2.-1E+2",
            "-98.997",
            "-98.997",
            "-98.996999999999999886",
        ),
        (
            "sqrt(2)*exp(-1.5)+ln(10)-log(2)",
            "2.3171087959864547",
            "2.3171087959864498",
            "2.3171087959864546946",
        ),
        ("sin(PI/6)+cos(PI/3)+tan(PI/4)", "2", "2", "2"),
        (
            "asin(0.5)+acos(-0.25)+atan(3)+atan2(-1,-2)",
            "0.91817608534454198",
            "0.91817608534454198",
            "0.91817608534454198121",
        ),
        (
            "ceil(-2.5)+floor(-2.5)*10+round(-3.5)*100+round(3.49999)*1000",
            "2668",
            "2668",
            "2668",
        ),
        (
            "abs(-3.25)*sign(-0.1)+ternary(0.0,1,2)",
            "-1.25",
            "-1.25",
            "-1.25",
        ),
        (
            "1/3",
            "0.33333333333333331",
            "0.33333333333333298",
            "0.33333333333333331483",
        ),
        (
            "0.1*3",
            "0.30000000000000004",
            "0.29999999999999999",
            "0.30000000000000004441",
        ),
        (
            "exp(700)",
            "1.0142320547350045e+304",
            "1.014232054735e+304",
            "1.0142320547350044928e+304",
        ),
        (
            "2^0.5",
            "1.4142135623730951",
            "1.4142135623731",
            "1.4142135623730951455",
        ),
        (
            "ln(1e-300)",
            "-690.77552789821368",
            "-690.77552789821402",
            "-690.77552789821368151",
        ),
        ("(2>1)*7+(1>2)*5+(1!=1)*3+(2<=2)", "8", "8", "8"),
        (
            "2^0.5^2",
            "2.0000000000000004",
            "2",
            "2.0000000000000004441",
        ),
        (
            "0.1+0.2",
            "0.30000000000000004",
            "0.29999999999999999",
            "0.30000000000000004441",
        ),
        (
            "PI",
            "3.1415926535897931",
            "3.14159265358979",
            "3.141592653589793116",
        ),
        (
            "1e-5",
            "1.0000000000000001e-05",
            "1.0000000000000001e-05",
            "1.0000000000000000818e-05",
        ),
        (
            "2^64",
            "1.8446744073709552e+19",
            "1.8446744073709601e+19",
            "18446744073709551616",
        ),
        (
            "123456789012345678901234",
            "1.2345678901234569e+23",
            "1.23456789012346e+23",
            "1.234567890123456858e+23",
        ),
    ];

    #[test]
    fn lammps_formulas() {
        for &(f, full, via_v, default) in LAMMPS_FORMULAS {
            let v = ev(f);
            assert_eq!(g17(v), full, "{f}");
            assert_eq!(g17(equal_style_round_trip(v)), via_v, "{f} through v_");
            assert_eq!(
                format_immediate(v, None).unwrap(),
                default,
                "{f} with %.20g"
            );
        }
        // printed by LAMMPS as "-nan" (NaN sign bit set by pow) and "inf"
        assert!(ev("-3^0.5").is_nan());
        assert!(ev("(-8)^(1/3)").is_nan());
        assert_eq!(format_immediate(ev("1e308*10"), None).unwrap(), "inf");
        assert_eq!(format_immediate(ev("-0.5"), Some("%.0f")).unwrap(), "-0");
        assert_eq!(format_immediate(ev("0*-1"), Some("%.3f")).unwrap(), "0.000");
    }

    /// Random formulas (generated by a script, 8600 in all, every one whose LAMMPS stack depth
    /// is <= 4 agreed to the last printed digit); these 50 are kept. Ground truth from LAMMPS
    /// 22 Jul 2025, deck lines `print "R<n>|$(F:%.17g)"`.
    const LAMMPS_RANDOM: &[(&str, &str)] = &[
        ("asin(sin(10^ 1.5/2))", "-0.10342503289293009"),
        (
            "round(floor(6.02e23^1.5!= 123456.789 |^1.^2))---1.5e1",
            "-15",
        ),
        (
            "log(1+abs((sign(!.25))/(0.5+abs(sign(1.25e-3)^2))%(1.5+abs((4)))))",
            "0.22184874961635634",
        ),
        ("7+ceil(- 0.5) -sign(6.02e23)", "6"),
        ("atan2(7!=1.25e-3,cos(123456.789))", "1.51916970996627"),
        ("(ln(1+abs((0.1))))", "0.095310179804324935"),
        ("tan(2.5E+0)*(4)", "-2.9880891889546413"),
        ("(atan2(1.5e1,1))^1.5", "1.8448904097800676"),
        (
            "(exp(sin((!123456.789<=1.25e-3+ sign(123456.789/0.5)))))",
            "2.319776824715853",
        ),
        ("acos(sin(1.!=2<2<=1e-2))", "1.5707963267948966"),
        ("asin(sin((1E5)))/2", "0.017878208354286752"),
        ("(1.) * acos(sin(1.25e-3))", "1.5695463267948966"),
        (
            "atan(cos((.25>(1e-2))) <=!(2* 0.1 >=7))",
            "0.78539816339744828",
        ),
        ("atan2(1.25e-3,0.5)", "0.0024999947916861977"),
        ("ceil(tan(1E5)|| 1.5e1) /-4", "-0.25"),
        ("atan2(!!1,((.25)))", "1.3258176636680326"),
        ("atan(3.<=7^1.5)", "0.78539816339744828"),
        ("sin(1.5e1 - 1.5e1|^4 !=.25^2)", "0.8414709848078965"),
        ("ln(1+abs(-round(2.5E+0 % 7)))", "1.3862943611198906"),
        (
            "atan2(1.25e-3,(3./ 7)|^sign((0.5))&& (123456.789))",
            "1.5707963267948966",
        ),
        ("cos(1 !=3.- !1E5) *-(10)/ -4", "1.3507557646703494"),
        (
            "(! 1< (0.5))* ternary(1.<=4 -1.5e1 +.25,6.02e23>0.5/7,round(10+0.5))",
            "11",
        ),
        (
            "abs(log(1+abs(exp(sin(4|^2))))!=10 +0.5>= 1.5e1 ==1.^3)/ 3",
            "0.33333333333333331",
        ),
        ("(exp(sin(-1e-2))^1.5)", "0.98511218587984706"),
        (
            "sin(2.5E+0-1.&&(3.)|^-2.5E+0 ^2*0>2.5E+0)",
            "0.8414709848078965",
        ),
        (
            "((1e-2)*asin(sin((1E5||1.25e-3)<=acos(sin(1e-2))!=sin(2))))",
            "0.01",
        ),
        ("acos(sin(((1.5e1))))", "0.86283305884593053"),
        ("(ceil(ln(1+abs(123456.789))))", "12"),
        ("(acos(sin(0< 0)))", "1.5707963267948966"),
        ("sqrt(abs(1.5e1))", "3.872983346207417"),
        ("log(1+abs(123456.789%2^3))", "0.25261034056841863"),
        ("((acos(sin(ceil(0.5^1.5)))))/ 0.5", "1.1415926535897933"),
        ("(0.5)*acos(sin(1))", "0.28539816339744833"),
        ("acos(sin(0)) % 7", "1.5707963267948966"),
        ("asin(sin((0.5)))", "0.5"),
        (
            "acos(sin(asin(sin(7|^ 123456.789))))^2",
            "2.4674011002723395",
        ),
        ("sqrt(abs(2-1E5 !=-1e-2))^ 1.5/7", "0.14285714285714285"),
        (
            "acos(sin(10* 2^3> asin(sin(0.5)) |^1e-2-123456.789^ 2))",
            "1.5707963267948966",
        ),
        ("!1E5*10*1e-2+6.02e23/0.5", "1.204e+24"),
        ("acos(sin(round(1.25e-3)))", "1.5707963267948966"),
        ("atan(-(6.02e23>1E5% 3))", "-0.78539816339744828"),
        ("-acos(sin(4 <=1E5))", "-0.57079632679489667"),
        ("sign(2||1e-2+0.5^2) -123456.789/0.5", "-246912.57800000001"),
        (
            "atan(! !4==2.5E+0 ^0.5+ acos(sin(7))%2>=(!7/ 2))",
            "0.78539816339744828",
        ),
        ("(((sin(1E5 !=4))))", "0.8414709848078965"),
        ("(.25)/(0.5+abs(1))%(1.5+abs(1E5))", "0.16666666666666666"),
        ("acos(sin(1.5e1))", "0.86283305884593053"),
        ("acos(sin(cos(1)))", "1.0304940209267568"),
        ("(cos(exp(sin(!3.))))", "0.54030230586813977"),
        ("asin(sin(0.5^2))", "0.25"),
    ];

    #[test]
    fn lammps_random_formulas() {
        for &(f, want) in LAMMPS_RANDOM {
            let e = parse(f).unwrap();
            assert!(e.lammps_stack_depth() <= LAMMPS_MAXLEVEL, "{f}");
            let v = e.eval(&mut NoContext).unwrap();
            assert_eq!(format_immediate(v, Some("%.17g")).unwrap(), want, "{f}");
        }
    }

    /// From LAMMPS 22 Jul 2025: `print "[F] => [$(F:FMT)]"` for each (F, FMT).
    const LAMMPS_FORMATS: &[(&str, &str, &str)] = &[
        ("1e-5", "%.3g", "1e-05"),
        ("123.456", "%12.3e", "   1.235e+02"),
        ("-123.456", "%012.3f", "-0000123.456"),
        ("0.000123456", "%.10g", "0.000123456"),
        ("1e15", "%.20g", "1000000000000000"),
        ("123456789", "%.3g", "1.23e+08"),
        ("5e-5", "%.0e", "5e-05"),
        ("0.15", "%.1f", "0.1"),
        ("0.25", "%.1f", "0.2"),
        ("0.35", "%.1f", "0.3"),
        ("2.675", "%.2f", "2.67"),
        ("1", "% 10.3e", " 1.000e+00"),
        ("-1", "% .3f", "-1.000"),
        ("1.5", "%5.0f", "    2"),
        ("999.9999", "%.3f", "1000.000"),
        ("99.99", "%.1e", "1.0e+02"),
        ("0.0009999", "%.2g", "0.001"),
        ("2.5", "%.0f", "2"),
        ("3.5", "%.0f", "4"),
        ("2.5", "%.0e", "2e+00"),
        ("12345.6789", "%.3g", "1.23e+04"),
        ("9.9999996", "%.6g", "10"),
        ("1", "%.3fabc", "1.000abc"),
        ("1e22", "%.3f", "10000000000000000000000.000"),
        ("2^70", "%.0f", "1180591620717411303424"),
        (
            "PI",
            "%.50f",
            "3.14159265358979311599796346854418516159057617187500",
        ),
        ("-0.4", "%.0f", "-0"),
        ("-0", "%.3f", "0.000"),
    ];

    #[test]
    fn lammps_formats() {
        for &(f, fmt, want) in LAMMPS_FORMATS {
            assert_eq!(
                format_immediate(ev(f), Some(fmt)).unwrap(),
                want,
                "$({f}:{fmt})"
            );
        }
    }

    /// LAMMPS 22 Jul 2025, deck: a 2-atom box, `timestep 0.005`, the variables
    ///   r=ramp(1,3) vd=vdisplace(1,2) sw=swiggle(1,2,0.3) cw=cwiggle(1,2,0.3)
    ///   sg=stagger(100,30) lf=logfreq(10,4,10) l2=logfreq2(10,18,10) l3=logfreq3(10,25,1000)
    ///   st=stride(20,150,25) s2=stride2(0,300,50,60,80,3) ds=stride(0,10,5)
    /// `thermo_style custom step v_r ... v_ds`, `thermo_modify format float %.17g`,
    /// `thermo 10`, `run 100 start 0 stop 200`. These are its thermo lines.
    const LAMMPS_RUN: &str = "
         0  1 1 1 1 30 10 10 10 20 50 5
        10  1.1000000000000001 1.1000000000000001 2.7320508075688776 2 30 20 15 13 20 50 9.2233720368547748e+18
        20  1.2 1.2 2.7320508075688767 4 30 30 25 22 45 50 9.2233720368547748e+18
        30  1.3 1.3 1.0000000000000002 5 100 40 35 32 45 50 9.2233720368547748e+18
        40  1.3999999999999999 1.3999999999999999 -0.73205080756887764 3.9999999999999991 100 100 45 47 45 50 9.2233720368547748e+18
        50  1.5 1.5 -0.73205080756887719 1.9999999999999998 100 100 55 57 70 60 9.2233720368547748e+18
        60  1.6000000000000001 1.6000000000000001 0.99999999999999956 1 100 100 65 69 70 63 9.2233720368547748e+18
        70  1.7 1.7000000000000002 2.7320508075688776 2.0000000000000004 100 100 75 83 95 72 9.2233720368547748e+18
        80  1.8 1.8 2.7320508075688767 4.0000000000000018 100 100 85 83 95 100 9.2233720368547748e+18
        90  1.8999999999999999 1.8999999999999999 0.99999999999999722 5 100 100 95 100 95 100 9.2233720368547748e+18
       100  2 2 -0.73205080756887742 3.9999999999999996 130 200 150 122 120 150 9.2233720368547748e+18";

    #[test]
    fn lammps_time_dependent_run() {
        let formulas = [
            "ramp(1,3)",
            "vdisplace(1,2)",
            "swiggle(1,2,0.3)",
            "cwiggle(1,2,0.3)",
            "stagger(100,30)",
            "logfreq(10,4,10)",
            "logfreq2(10,18,10)",
            "logfreq3(10,25,1000)",
            "stride(20,150,25)",
            "stride2(0,300,50,60,80,3)",
            "stride(0,10,5)",
        ];
        let parsed: Vec<Expr> = formulas.iter().map(|f| parse(f).unwrap()).collect();
        for line in LAMMPS_RUN.lines().filter(|l| !l.trim().is_empty()) {
            let cols: Vec<&str> = line.split_whitespace().collect();
            let step: i64 = cols[0].parse().unwrap();
            let mut c = at(step, 0, 200);
            for (k, e) in parsed.iter().enumerate() {
                // thermo prints floats with %.17g and integer-valued ones as integers
                let v = e.eval(&mut c).unwrap();
                assert_eq!(g17(v), cols[k + 1], "{} at step {step}", formulas[k]);
            }
        }
        // after the run (not running any more, begin = 0, step = 100): LAMMPS printed
        // "after: 1 2 -0.73205080756887742" for ramp(1,3) vdisplace(1,2) swiggle(1,2,0.3)
        let mut c = at(100, 0, 200);
        c.step.as_mut().unwrap().running = false;
        assert_eq!(ev_ctx("ramp(1,3)", &mut c), 1.0);
        assert_eq!(g17(ev_ctx("vdisplace(1,2)", &mut c)), "2");
        assert_eq!(
            g17(ev_ctx("swiggle(1,2,0.3)", &mut c)),
            "-0.73205080756887742"
        );
    }

    #[test]
    fn lammps_maxbigint_double() {
        // what stride() returns past its end: 9223372036854775807-512 as a double
        assert_eq!(
            format_immediate(MAXBIGINT_DOUBLE, Some("%.0f")).unwrap(),
            "9223372036854774784"
        );
    }
}
