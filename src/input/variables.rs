//! `variable`: named values and formulas (doc `variable.rst`, LAMMPS `Variable::set`,
//! `Variable::next`, `Variable::retrieve`), and how `$x`, `${name}` and `$(expr)` are substituted
//! (doc `Commands_parse.rst` rule 3).
//!
//! sable runs one partition, as LAMMPS without `-partition`: a `world` variable takes exactly
//! one value, `universe` and `uloop` step through their values as `index` and `loop` do.

use super::expr::{self, Expr, ExprContext};
use crate::error::{Diag, Result};
use indexmap::IndexMap;

pub mod eval;

#[derive(Clone, Debug)]
pub enum Var {
    /// `index` (and `universe`, one partition): a list of strings, the current one at `which`
    Index {
        values: Vec<String>,
        which: usize,
        universe: bool,
    },
    /// `loop N1 N2 [pad]` (and `uloop N [pad]`): the value is `which + 1`, up to `last`;
    /// `pad` is the width of `last` in digits, or 0
    Loop {
        which: i64,
        last: i64,
        pad: usize,
        universe: bool,
    },
    /// `world`: one value per partition, so one value here
    World(String),
    /// `string`
    Str(String),
    /// `getenv NAME`: the environment variable, read at each use ("" when it is not set)
    Getenv(String),
    /// `file PATH`: the file's values (the first word of each line that is not blank or a
    /// comment), the current one at `which`
    File {
        path: String,
        values: Vec<String>,
        which: usize,
    },
    /// `atomfile PATH`: per-atom values read from the file (doc `variable.rst`, LAMMPS
    /// `VarReader::read_peratom`), set by set: a line with the count N, then N lines `ID value`
    /// (comments allowed, no blank line inside a set); atoms not listed get 0. The values of
    /// the current set live with the atoms (`Atoms::extra`, owner `variable:NAME`), as LAMMPS's
    /// fix STORE keeps them: they follow atoms through sorting and renumbering, and atoms made
    /// later have 0. `next` reads the next set. A set that cannot be read is kept as its
    /// error, given when the deck reaches it.
    AtomFile {
        path: String,
        sets: Vec<AtomFileSet>,
        which: usize,
    },
    /// `format NAME FMT`: the equal-style variable NAME printed with the C format FMT
    Format { var: String, fmt: String },
    /// `equal`: a formula evaluated when used
    Equal { text: String, expr: Expr },
    /// `atom`: a formula evaluated for each atom (per-atom vectors x, vx, mass ..., per-atom
    /// computes and fixes, gmask/rmask); read by dumps, compute reduce, fix ave/* as `v_name`,
    /// and in formulas as `v_name[ID]`
    Atom { text: String, expr: Expr },
    /// `vector`: a list `[1,2,3]`, or a formula evaluated element by element over the global
    /// vectors it reads (c_ID, f_ID, other vector variables), the scalars in it the same for
    /// every element; read as `v_name[i]`, `sum(v_name)` ..., by thermo and fix ave/time
    Vector {
        text: String,
        expr: Option<Expr>,
        values: Option<Vec<f64>>,
    },
    /// `internal` and `timer`: a number (`timer`: the wall-clock time when it was set)
    Internal { value: f64, timer: bool },
}

impl Var {
    /// Atom-style and atomfile-style variables have one value per atom.
    pub(crate) fn is_per_atom(&self) -> bool {
        matches!(self, Var::Atom { .. } | Var::AtomFile { .. })
    }

    pub fn style(&self) -> &'static str {
        match self {
            Var::Index {
                universe: false, ..
            } => "index",
            Var::Index { universe: true, .. } => "universe",
            Var::Loop {
                universe: false, ..
            } => "loop",
            Var::Loop { universe: true, .. } => "uloop",
            Var::World(_) => "world",
            Var::Str(_) => "string",
            Var::Getenv(_) => "getenv",
            Var::File { .. } => "file",
            Var::AtomFile { .. } => "atomfile",
            Var::Format { .. } => "format",
            Var::Equal { .. } => "equal",
            Var::Atom { .. } => "atom",
            Var::Vector { .. } => "vector",
            Var::Internal { timer: false, .. } => "internal",
            Var::Internal { timer: true, .. } => "timer",
        }
    }

    /// The state that `next` and redefinition change, for the never-ending-loop check of
    /// `jump` ([`crate::input::control::Control`]).
    fn fingerprint(&self, h: &mut impl std::hash::Hasher) {
        use std::hash::Hash;
        self.style().hash(h);
        match self {
            Var::Index { values, which, .. } => (values, which).hash(h),
            Var::Loop { which, last, .. } => (which, last).hash(h),
            Var::World(s) | Var::Str(s) | Var::Getenv(s) => s.hash(h),
            Var::File { path, which, .. } | Var::AtomFile { path, which, .. } => {
                (path, which).hash(h)
            }
            Var::Format { var, fmt } => (var, fmt).hash(h),
            Var::Equal { text, .. } | Var::Atom { text, .. } | Var::Vector { text, .. } => {
                text.hash(h)
            }
            Var::Internal { value, .. } => value.to_bits().hash(h),
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Variables {
    pub map: IndexMap<String, Var>,
    /// the generator of `random()` and `normal()` in formulas, created by the first call with
    /// its seed (LAMMPS `Variable::randomequal`; it lives with the variables, through `clear`)
    pub random_equal: Option<crate::random::mars::RanMars>,
}

/// Styles LAMMPS has that sable does not implement yet.
pub const NOT_YET: &[&str] = &["python"];

/// Every style of the `variable` command, as sable lists them.
pub const STYLES: &[&str] = &[
    "index", "loop", "world", "universe", "uloop", "string", "getenv", "file", "atomfile",
    "format", "equal", "atom", "vector", "internal", "timer", "delete",
];

fn check_name(name: &str) -> Result<()> {
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(
            Diag::new("variable names may contain only letters, digits and underscores").word(name),
        );
    }
    Ok(())
}

/// An integer argument of `loop`/`uloop`.
fn loop_int(w: &str) -> Result<i64> {
    w.parse::<i64>()
        .map_err(|_| Diag::new("expected an integer (the loop bound)").word(w))
}

/// The values of a `file` variable: each line with its comment (`#` to the end of the line)
/// removed and its ends trimmed, blank lines skipped (LAMMPS `VarReader::read_scalar`: a line
/// `two words` is the one value "two words").
fn file_values(path: &str) -> Result<Vec<String>> {
    let text = crate::input::text::read(path, "cannot open the file of a file-style variable")?;
    let lines = crate::input::text::commented_lines(path, &text, 0)?;
    Ok(lines
        .iter()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(str::to_string)
        .collect())
}

/// One set of an atomfile: (atom ID, value, line in the file) for each line, or why the set
/// cannot be read.
pub(crate) type AtomFileSet = std::result::Result<Vec<(i64, f64, usize)>, String>;

/// The sets of an atomfile-style variable's file (LAMMPS `VarReader::read_peratom`): each a
/// count line (the first line that is not blank once its comment is cut), then that many lines
/// `ID value`. Reading stops at the first set that cannot be read, which is kept as its error.
fn atomfile_sets(path: &str) -> Result<Vec<AtomFileSet>> {
    let text =
        crate::input::text::read(path, "cannot open the file of an atomfile-style variable")?;
    let lines = crate::input::text::commented_lines(path, &text, 0)?;
    let lines: Vec<&str> = lines.iter().map(|l| l.as_str()).collect();
    let cut = |l: &str| l.split('#').next().unwrap_or("").trim().to_string();
    let mut sets = Vec::new();
    let mut k = 0;
    loop {
        while k < lines.len() && cut(lines[k]).is_empty() {
            k += 1;
        }
        if k >= lines.len() {
            break;
        }
        let head = cut(lines[k]);
        let count = match head.split_whitespace().next().map(str::parse::<u64>) {
            Some(Ok(n)) => n as usize,
            _ => {
                sets.push(Err(format!(
                    "{path}:{}: expected the number of lines of the next set of values, found '{head}'",
                    k + 1
                )));
                break;
            }
        };
        k += 1;
        let mut set = Vec::with_capacity(count.min(1 << 20));
        let mut bad = None;
        for j in 0..count {
            let Some(l) = lines.get(k + j) else {
                bad = Some(format!(
                    "{path}: the file ends after {j} of the {count} lines of a set"
                ));
                break;
            };
            let t = cut(l);
            let mut w = t.split_whitespace();
            match (
                w.next().and_then(|x| x.parse::<i64>().ok()),
                w.next().and_then(crate::input::args::parse_f64),
            ) {
                (Some(id), Some(v)) => set.push((id, v, k + j + 1)),
                _ => {
                    bad = Some(format!(
                        "{path}:{}: expected 'atom-ID value', found '{}'",
                        k + j + 1,
                        l.trim()
                    ));
                    break;
                }
            }
        }
        match bad {
            Some(m) => {
                sets.push(Err(m));
                break;
            }
            None => sets.push(Ok(set)),
        }
        k += count;
    }
    Ok(sets)
}

impl Variables {
    /// `-var NAME v1 v2 ...` from the command line: an index variable defined before the deck,
    /// which the deck's own `variable NAME index ...` then does not override (as LAMMPS).
    pub fn set_index(&mut self, name: &str, values: Vec<String>) -> Result<()> {
        check_name(name)?;
        self.map.insert(
            name.to_string(),
            Var::Index {
                values,
                which: 0,
                universe: false,
            },
        );
        Ok(())
    }

    /// A hash of every variable's name, style and state.
    pub(crate) fn fingerprint(&self, h: &mut impl std::hash::Hasher) {
        use std::hash::Hash;
        for (k, v) in &self.map {
            k.hash(h);
            v.fingerprint(h);
        }
    }

    /// `variable NAME style args...`, with LAMMPS's rules for a name that exists: `index`,
    /// `loop`, `world`, `universe`, `uloop` and `file` leave it as it is (so that `-var` and
    /// the first pass of a loop win); the other styles replace a variable of their own style
    /// and refuse one of another style.
    pub(crate) fn define(&mut self, name: &str, style: &str, args: &[String]) -> Result<()> {
        check_name(name)?;
        if style == "delete" {
            if !args.is_empty() {
                return Err(Diag::new("variable NAME delete takes nothing more").word(&args[0]));
            }
            // LAMMPS: deleting a variable that does not exist is not an error
            self.map.shift_remove(name);
            return Ok(());
        }
        let keep_existing = [
            "index", "loop", "world", "universe", "uloop", "file", "atomfile",
        ];
        if keep_existing.contains(&style) && self.map.contains_key(name) {
            return Ok(());
        }
        if let Some(old) = self.map.get(name) {
            let same = old.style() == style;
            if !same {
                return Err(Diag::new(format!(
                    "variable {name} exists with style {}: it cannot be redefined with style {style} (delete it first)",
                    old.style()
                ))
                .word(style));
            }
        }
        // the words of an equal-, atom- or vector-style formula, parsed
        let formula = || -> Result<(String, Expr)> {
            if args.is_empty() {
                return Err(Diag::new(format!("variable {style} needs a formula")));
            }
            let text = args.join(" ");
            let e = expr::parse(&text).map_err(|e| formula_error(&text, &e))?;
            Ok((text, e))
        };
        let one = |what: &str| -> Result<&String> {
            match args {
                [a] => Ok(a),
                [] => Err(Diag::new(format!("variable {style} needs {what}"))),
                [_, extra, ..] => Err(Diag::new(format!(
                    "variable {style} takes one value, {what} (quote it if it has spaces)"
                ))
                .word(extra)),
            }
        };
        let var = match style {
            "index" | "universe" => {
                if args.is_empty() {
                    return Err(Diag::new(format!("variable {style} needs at least one value")));
                }
                Var::Index {
                    values: args.to_vec(),
                    which: 0,
                    universe: style == "universe",
                }
            }
            "loop" | "uloop" => {
                let pad_at = args.iter().position(|a| a == "pad");
                let nums = &args[..pad_at.unwrap_or(args.len())];
                if let Some(p) = pad_at {
                    if p + 1 != args.len() {
                        return Err(Diag::new("pad comes last").word(&args[p + 1]));
                    }
                }
                let max = if style == "loop" { 2 } else { 1 };
                let (first, last) = match nums {
                    [n] => (1, loop_int(n)?),
                    [a, b] if max == 2 => (loop_int(a)?, loop_int(b)?),
                    [] => {
                        return Err(Diag::new(format!(
                            "variable {style} needs the number of values: {style} N{} [pad]",
                            if max == 2 { " or loop N1 N2" } else { "" }
                        )))
                    }
                    _ => {
                        return Err(Diag::new(format!(
                            "too many values: expected {style} N{} [pad]",
                            if max == 2 { " or loop N1 N2" } else { "" }
                        ))
                        .word(&nums[max]))
                    }
                };
                if nums.len() == 1 && last <= 0 {
                    return Err(Diag::new("expected a loop count of 1 or more").word(&nums[0]));
                }
                if first > last || last < 0 {
                    return Err(Diag::new(format!(
                        "the first value {first} is above the last {last}: expected N1 <= N2"
                    ))
                    .word(&nums[0]));
                }
                Var::Loop {
                    which: first - 1,
                    last,
                    pad: if pad_at.is_some() {
                        last.to_string().len()
                    } else {
                        0
                    },
                    universe: style == "uloop",
                }
            }
            "world" => {
                if args.len() != 1 {
                    return Err(Diag::new(format!(
                        "a world variable takes one value per partition, and sable runs one partition: expected 1 value, found {}",
                        args.len()
                    ))
                    .word(args.get(1).cloned().unwrap_or_default()));
                }
                Var::World(args[0].clone())
            }
            "string" => Var::Str(one("its text")?.clone()),
            "getenv" => Var::Getenv(one("the name of an environment variable")?.clone()),
            "file" => {
                let path = one("a file name")?.clone();
                let values = file_values(&path)?;
                if values.is_empty() {
                    return Err(Diag::new("the file holds no value (only blank lines and comments)").word(path));
                }
                Var::File {
                    path,
                    values,
                    which: 0,
                }
            }
            "atomfile" => {
                let path = one("a file name")?.clone();
                let sets = atomfile_sets(&path)?;
                if sets.is_empty() {
                    return Err(Diag::new(
                        "the file holds no set of values (only blank lines and comments)",
                    )
                    .word(path));
                }
                Var::AtomFile {
                    path,
                    sets,
                    which: 0,
                }
            }
            "format" => {
                let (var, fmt) = match args {
                    [v, f] => (v, f),
                    _ => {
                        return Err(Diag::new(
                            "variable format takes two values: the name of an equal-style variable and a format such as %.3f",
                        ))
                    }
                };
                match self.map.get(var.as_str()) {
                    None => return Err(Diag::new("no variable with this name").word(var)),
                    Some(Var::Equal { .. } | Var::Internal { .. }) => {}
                    Some(v) => {
                        return Err(Diag::new(format!(
                            "a format variable prints an equal-style variable, not a {}-style one",
                            v.style()
                        ))
                        .word(var))
                    }
                }
                expr::check_format_variable(fmt)
                    .map_err(|e| Diag::new(e.message).word(fmt))?;
                Var::Format {
                    var: var.clone(),
                    fmt: fmt.clone(),
                }
            }
            "equal" => {
                let (text, expr) = formula()?;
                Var::Equal { text, expr }
            }
            "vector" => {
                if args.is_empty() {
                    return Err(Diag::new("variable vector needs a formula or a list [1,2,3]"));
                }
                let text = args.join(" ");
                let t = text.trim();
                if let Some(inner) = t.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
                    // LAMMPS: the elements of a list are numbers
                    let mut values = Vec::new();
                    for w in inner.split(',') {
                        values.push(w.trim().parse::<f64>().map_err(|_| {
                            Diag::new("expected a number in the list [v1,v2,...]").word(w.trim())
                        })?);
                    }
                    Var::Vector {
                        text,
                        expr: None,
                        values: Some(values),
                    }
                } else {
                    let (text, e) = formula()?;
                    Var::Vector {
                        text,
                        expr: Some(e),
                        values: None,
                    }
                }
            }
            "atom" => {
                let (text, expr) = formula()?;
                Var::Atom { text, expr }
            }
            "internal" => {
                let w = one("a number")?;
                let value = w
                    .parse::<f64>()
                    .map_err(|_| Diag::new("expected a number").word(w))?;
                Var::Internal {
                    value,
                    timer: false,
                }
            }
            "timer" => {
                if let Some(w) = args.first() {
                    return Err(Diag::new("variable timer takes no value").word(w));
                }
                let value = std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map(|d| d.as_secs_f64())
                    .unwrap_or(0.0);
                Var::Internal { value, timer: true }
            }
            s if NOT_YET.contains(&s) => {
                return Err(Diag::new(
                    "sable does not support this variable style yet (sable runs no Python: write the function as an equal- or atom-style formula)",
                )
                .word(s))
            }
            s => {
                let mut d = Diag::new(format!(
                    "unknown variable style: expected one of {}",
                    STYLES.join(", ")
                ))
                .word(s);
                if let Some(h) = crate::error::did_you_mean(s, STYLES.iter().copied()) {
                    d = d.help(h);
                }
                return Err(d);
            }
        };
        self.map.insert(name.to_string(), var);
        Ok(())
    }

    /// `next NAME...` (LAMMPS `Variable::next`): moves each variable to its next value.
    /// Returns true when one of them had no value left: that variable is deleted (so that it
    /// can be defined again) and the next `jump` is to be skipped, which ends a loop.
    /// The universe styles print LAMMPS's "Increment via next" line, returned in `notes`.
    pub fn next(&mut self, names: &[&str], notes: &mut Vec<String>) -> Result<bool> {
        if names.is_empty() {
            return Err(Diag::new("next needs at least one variable name"));
        }
        let mut first_style = None;
        for (k, n) in names.iter().enumerate() {
            let Some(v) = self.map.get(*n) else {
                let mut d = Diag::new("no variable with this name").word(*n);
                if let Some(h) = crate::error::did_you_mean(n, self.map.keys().map(|s| s.as_str()))
                {
                    d = d.help(h);
                }
                return Err(d);
            };
            if names[..k].contains(n) {
                return Err(Diag::new("this variable is listed twice").word(*n));
            }
            let s = v.style();
            let universe = |s: &str| s == "universe" || s == "uloop";
            match first_style {
                None => first_style = Some(s),
                Some(f) if f == s || (universe(f) && universe(s)) => {}
                Some(f) => {
                    return Err(Diag::new(format!(
                        "all variables of a next command must have the same style: {} is {f}-style, {n} is {s}-style",
                        names[0]
                    ))
                    .word(*n))
                }
            }
            if !matches!(
                v,
                Var::Index { .. } | Var::Loop { .. } | Var::File { .. } | Var::AtomFile { .. }
            ) {
                return Err(Diag::new(format!(
                    "next steps index, loop, universe, uloop, file and atomfile variables, not {s}-style ones"
                ))
                .word(*n));
            }
        }
        let mut exhausted = false;
        for n in names {
            let done = match self.map.get_mut(*n).expect("checked above") {
                Var::Index {
                    values,
                    which,
                    universe,
                } => {
                    *which += 1;
                    if *universe {
                        notes.push(format!(
                            "Increment via next: value {} on partition 0",
                            *which + 1
                        ));
                    }
                    *which >= values.len()
                }
                Var::Loop {
                    which,
                    last,
                    universe,
                    ..
                } => {
                    *which += 1;
                    if *universe {
                        notes.push(format!(
                            "Increment via next: value {} on partition 0",
                            *which + 1
                        ));
                    }
                    *which >= *last
                }
                Var::File { values, which, .. } => {
                    *which += 1;
                    *which >= values.len()
                }
                Var::AtomFile { sets, which, .. } => {
                    *which += 1;
                    *which >= sets.len()
                }
                _ => unreachable!("styles checked above"),
            };
            if done {
                exhausted = true;
                self.map.shift_remove(*n);
            }
        }
        Ok(exhausted)
    }
}

pub(crate) fn formula_error(text: &str, e: &expr::ExprError) -> Diag {
    Diag::new(format!("in formula '{text}': {}", e.message)).word(e.word.clone())
}
