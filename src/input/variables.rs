//! `variable`: named values and formulas (doc `variable.rst`), and how `$x`, `${name}` and
//! `$(expr)` are substituted (doc `Commands_parse.rst` rule 3).

use super::expr::{self, Expr, ExprContext};
use crate::error::{Diag, Result};
use crate::sim::Sim;
use indexmap::IndexMap;

#[derive(Clone, Debug)]
pub enum Var {
    /// `index`: a list of strings, the current one at `which`
    Index { values: Vec<String>, which: usize },
    /// `string`
    Str(String),
    /// `equal`: a formula evaluated when used
    Equal { text: String, expr: Expr },
}

impl Var {
    pub fn style(&self) -> &'static str {
        match self {
            Var::Index { .. } => "index",
            Var::Str(_) => "string",
            Var::Equal { .. } => "equal",
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Variables {
    pub map: IndexMap<String, Var>,
}

/// Styles LAMMPS has that sable does not implement yet.
pub const NOT_YET: &[&str] = &[
    "loop", "world", "universe", "uloop", "getenv", "file", "atomfile", "format", "atom", "vector",
    "python", "timer", "internal",
];

fn check_name(name: &str) -> Result<()> {
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(
            Diag::new("variable names may contain only letters, digits and underscores").word(name),
        );
    }
    Ok(())
}

impl Variables {
    /// `-var NAME v1 v2 ...` from the command line: an index variable defined before the deck,
    /// which the deck's own `variable NAME index ...` then does not override (as LAMMPS).
    pub fn set_index(&mut self, name: &str, values: Vec<String>) -> Result<()> {
        check_name(name)?;
        self.map
            .insert(name.to_string(), Var::Index { values, which: 0 });
        Ok(())
    }

    /// `variable NAME style args...`
    pub fn define(&mut self, name: &str, style: &str, args: &[String]) -> Result<()> {
        check_name(name)?;
        if style == "delete" {
            self.map
                .shift_remove(name)
                .ok_or_else(|| Diag::new("no variable with this name").word(name))?;
            return Ok(());
        }
        if let Some(old) = self.map.get(name) {
            if old.style() != style {
                return Err(Diag::new(format!(
                    "variable {name} exists with style {}: it cannot be redefined with style {style} (delete it first)",
                    old.style()
                ))
                .word(style));
            }
        }
        match style {
            "index" => {
                if args.is_empty() {
                    return Err(Diag::new("variable index needs at least one value"));
                }
                // an index variable that exists (e.g. from -var) is left alone
                self.map.entry(name.to_string()).or_insert(Var::Index {
                    values: args.to_vec(),
                    which: 0,
                });
            }
            "string" => {
                if args.len() != 1 {
                    return Err(Diag::new(
                        "variable string takes one value (quote it if it has spaces)",
                    ));
                }
                self.map.insert(name.to_string(), Var::Str(args[0].clone()));
            }
            "equal" => {
                if args.is_empty() {
                    return Err(Diag::new("variable equal needs a formula"));
                }
                let text = args.join(" ");
                let e = expr::parse(&text).map_err(|e| formula_error(&text, &e))?;
                self.map
                    .insert(name.to_string(), Var::Equal { text, expr: e });
            }
            s if NOT_YET.contains(&s) => {
                return Err(Diag::new(
                    "sable does not support this variable style yet (index, string, equal)",
                )
                .word(s))
            }
            s => {
                let valid = ["index", "string", "equal", "delete"];
                let mut d =
                    Diag::new("unknown variable style: expected index, string, equal or delete")
                        .word(s);
                if let Some(h) = crate::error::did_you_mean(s, valid.iter().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        }
        Ok(())
    }
}

pub fn formula_error(text: &str, e: &expr::ExprError) -> Diag {
    Diag::new(format!("in formula '{text}': {}", e.message)).word(e.word.clone())
}

/// The context formulas are evaluated in: thermo keywords, variables, computes of `sim`.
struct Ctx<'a> {
    sim: &'a mut Sim,
    depth: usize,
}

impl ExprContext for Ctx<'_> {
    fn thermo(&mut self, keyword: &str) -> Option<std::result::Result<f64, String>> {
        crate::io::thermo::keyword_value(self.sim, keyword).map(|r| r.map_err(|d| d.message))
    }
    fn variable(&mut self, name: &str) -> std::result::Result<f64, String> {
        if self.depth > 64 {
            return Err(format!(
                "variable {name} refers to itself (recursion too deep)"
            ));
        }
        match self.sim.vars.map.get(name).cloned() {
            None => Err(format!("no variable named {name}")),
            Some(Var::Equal { expr, .. }) => {
                let mut c = Ctx {
                    sim: self.sim,
                    depth: self.depth + 1,
                };
                let v = expr.eval(&mut c).map_err(|e| e.message)?;
                // LAMMPS passes v_name through text with %.15g
                Ok(expr::equal_style_round_trip(v))
            }
            Some(Var::Index { values, which }) => values[which]
                .parse()
                .map_err(|_| format!("variable {name} is not numeric: '{}'", values[which])),
            Some(Var::Str(s)) => s
                .parse()
                .map_err(|_| format!("variable {name} is not numeric: '{s}'")),
        }
    }
    fn atom_value(&mut self, name: &str, atom: u64) -> std::result::Result<f64, String> {
        let a = &self.sim.atoms;
        let max = a.max_tag();
        if atom as i64 > max {
            return Err(format!(
                "atom ID {atom} in {name}[{atom}] is larger than the largest ID {max}"
            ));
        }
        let Some(i) = a.tag.iter().position(|&t| t == atom as i64) else {
            return Ok(0.0); // LAMMPS: 0 for an ID that does not exist
        };
        Ok(match name {
            "id" => a.tag[i] as f64,
            "type" => a.type_[i] as f64,
            "mass" => a.rmass[i],
            "radius" => a.radius[i],
            "x" | "y" | "z" => a.x[i][(name.as_bytes()[0] - b'x') as usize],
            "vx" | "vy" | "vz" => a.v[i][(name.as_bytes()[1] - b'x') as usize],
            "fx" | "fy" | "fz" => a.f[i][(name.as_bytes()[1] - b'x') as usize],
            _ => return Err(format!("atom_style sphere has no per-atom '{name}'")),
        })
    }
    fn step_info(&mut self) -> Option<expr::StepInfo> {
        let s = &self.sim;
        Some(expr::StepInfo {
            step: s.step,
            begin: s.run_first,
            end: s.run_last,
            running: s.running,
            dt: s.dt,
            dt_reset: false,
        })
    }
    fn compute(&mut self, id: &str, index: Option<u64>) -> std::result::Result<f64, String> {
        crate::io::thermo::compute_scalar(self.sim, id, index.map(|i| i as usize))
            .map_err(|d| d.message)
    }
}

/// Evaluate a formula text now (immediate `$(...)`).
pub fn evaluate_text(sim: &mut Sim, text: &str) -> Result<f64> {
    let e = expr::parse(text).map_err(|e| formula_error(text, &e))?;
    let mut c = Ctx { sim, depth: 0 };
    e.eval(&mut c).map_err(|e| formula_error(text, &e))
}

/// Value of an equal-style (or numeric) variable.
pub fn evaluate_equal(sim: &mut Sim, name: &str) -> Result<f64> {
    let mut c = Ctx { sim, depth: 0 };
    c.variable(name)
        .map_err(|m| Diag::new(m).word(format!("v_{name}")))
}

/// Value of an equal-style variable as a fix reads it (LAMMPS `Variable::compute_equal`): the
/// formula evaluated directly, without the `%.15g` text round trip that a `v_name` inside
/// another formula goes through.
pub fn compute_equal(sim: &mut Sim, name: &str) -> Result<f64> {
    match sim.vars.map.get(name).cloned() {
        Some(Var::Equal { text, expr }) => {
            let mut c = Ctx { sim, depth: 0 };
            expr.eval(&mut c).map_err(|e| formula_error(&text, &e))
        }
        Some(v) => Err(Diag::new(format!(
            "expected an equal-style variable, not {}-style",
            v.style()
        ))
        .word(format!("v_{name}"))),
        None => Err(Diag::new("no variable with this name").word(format!("v_{name}"))),
    }
}

/// The text a `$name` reference becomes.
pub fn substitute_var(sim: &mut Sim, name: &str) -> Result<String> {
    match sim.vars.map.get(name).cloned() {
        None => {
            let mut d = Diag::new(
                "no variable with this name: define it with the variable command before this line",
            )
            .word(format!("${name}"));
            if let Some(h) =
                crate::error::did_you_mean(name, sim.vars.map.keys().map(|s| s.as_str()))
            {
                d = d.help(h);
            }
            Err(d)
        }
        Some(Var::Index { values, which }) => Ok(values[which].clone()),
        Some(Var::Str(s)) => Ok(s),
        Some(Var::Equal { text, expr }) => {
            let mut c = Ctx { sim, depth: 0 };
            let v = expr.eval(&mut c).map_err(|e| formula_error(&text, &e))?;
            expr::c_format("%.15g", v).map_err(|e| Diag::new(e.message))
        }
    }
}

/// The text `$(expr)` / `$(expr:fmt)` becomes.
pub fn substitute_immediate(sim: &mut Sim, text: &str, fmt: Option<&str>) -> Result<String> {
    let v = evaluate_text(sim, text)?;
    expr::format_immediate(v, fmt).map_err(|e| Diag::new(e.message).word(e.word))
}
