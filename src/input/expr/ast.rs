//! The AST of a formula: [`Expr`] (the text and its root [`Node`]), the node kinds and the
//! operators.

use std::fmt;

use super::eval::{eval_node, ExprContext};
use super::functions::MathFn;
use super::ExprError;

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

    pub(crate) fn symbol(self) -> &'static str {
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
    pub(super) text: String,
    pub(super) root: Node,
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
    pub(crate) fn eval(&self, ctx: &mut dyn ExprContext) -> Result<f64, ExprError> {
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
