//! The parser (nom 8): formula text to [`Expr`], with LAMMPS's precedence levels (see the
//! grammar in the module documentation of [`super`]) and an error message for each way a
//! formula can be wrong.

use nom::bytes::complete::{tag, take_while, take_while1};
use nom::character::complete::{one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::error::{ErrorKind, ParseError};
use nom::sequence::pair;
use nom::{IResult, Parser};

use super::ast::{
    BinaryOp, Expr, Index, MaskFn, Node, NodeKind, Reduction, Span, UnaryOp, VectorSource,
};
use super::functions::{
    is_function_name, unknown_function_message, GroupArg, ATOM_VALUES, ATOM_VECTORS, CONSTANTS,
    FEATURE_FUNCS, GROUP_FUNCS, MATH_FUNCS, SPECIAL_FUNCS,
};
use super::ExprError;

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
