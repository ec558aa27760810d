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

mod ast;
mod eval;
mod functions;
mod grammar;
mod immediate;
#[cfg(test)]
mod tests;

use std::fmt;

use crate::printf::FormatError;

pub use ast::{
    BinaryOp, Expr, Index, MaskFn, Node, NodeKind, Reduction, Span, UnaryOp, VectorSource,
    LAMMPS_MAXLEVEL,
};
pub use eval::{apply_binary, equal_style_round_trip, ExprContext, NoContext, StepInfo};
pub use functions::{MathFn, ATOM_VALUES, ATOM_VECTORS};
pub use grammar::parse;
pub use immediate::{check_format_variable, format_immediate, split_immediate};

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
