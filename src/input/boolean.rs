//! The Boolean of `if` (doc `if.rst`; LAMMPS `Variable::evaluate_boolean`): numbers, bare
//! words compared as strings, `==`, `!=`, `<`, `<=`, `>`, `>=`, `&&`, `||`, `|^`, `!` and
//! parentheses, with no arithmetic. Numbers start with a digit, `.` or `-`; words with a letter
//! and go on with letters, digits and `_` (so `a-b` is not one word, as in LAMMPS). Strings
//! can only be compared with `==` and `!=`, and only with strings. The result is 1 or 0.

#[derive(Clone, Debug)]
enum Arg {
    Num(f64),
    Str(String),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Not,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
    Xor,
    Done,
}

impl Op {
    /// LAMMPS's order: `!` binds tightest, then the comparisons, equality, `&&`, `||` / `|^`.
    fn precedence(self) -> u8 {
        match self {
            Op::Done => 0,
            Op::Or | Op::Xor => 1,
            Op::And => 2,
            Op::Eq | Op::Ne => 3,
            Op::Lt | Op::Le | Op::Gt | Op::Ge => 4,
            Op::Not => 5,
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            Op::Not => "!",
            Op::Eq => "==",
            Op::Ne => "!=",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
            Op::And => "&&",
            Op::Or => "||",
            Op::Xor => "|^",
            Op::Done => "",
        }
    }
}

fn syntax(what: &str) -> String {
    format!("invalid Boolean syntax in if command: {what}")
}

/// Evaluates the Boolean `s`: 1.0 when true, 0.0 when false.
pub(crate) fn evaluate(s: &str) -> Result<f64, String> {
    eval_depth(s, 0)
}

fn eval_depth(s: &str, depth: usize) -> Result<f64, String> {
    if depth > 64 {
        return Err(syntax("parentheses nested too deep"));
    }
    let b = s.as_bytes();
    let mut i = 0;
    let mut args: Vec<Arg> = Vec::new();
    let mut ops: Vec<Op> = Vec::new();
    let mut expect_arg = true;
    loop {
        let c = b.get(i).copied();
        match c {
            Some(c) if c.is_ascii_whitespace() => i += 1,
            Some(b'(') => {
                if !expect_arg {
                    return Err(syntax("'(' where an operator was expected"));
                }
                let mut level = 0;
                let mut j = i;
                loop {
                    match b.get(j) {
                        None => return Err(syntax("unbalanced parentheses")),
                        Some(b'(') => level += 1,
                        Some(b')') => {
                            level -= 1;
                            if level == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    j += 1;
                }
                args.push(Arg::Num(eval_depth(&s[i + 1..j], depth + 1)?));
                expect_arg = false;
                i = j + 1;
            }
            Some(c) if c.is_ascii_digit() || c == b'.' || c == b'-' => {
                if !expect_arg {
                    return Err(syntax(&format!(
                        "a number at '{}' where an operator was expected",
                        &s[i..]
                    )));
                }
                let start = i;
                i += 1;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                    i += 1;
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    i += 1;
                    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                        i += 1;
                    }
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                args.push(Arg::Num(atof(&s[start..i])));
                expect_arg = false;
            }
            Some(c) if c.is_ascii_alphabetic() => {
                if !expect_arg {
                    return Err(syntax(&format!(
                        "the word at '{}' where an operator was expected",
                        &s[i..]
                    )));
                }
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                args.push(Arg::Str(s[start..i].to_string()));
                expect_arg = false;
            }
            None | Some(b'<' | b'>' | b'=' | b'!' | b'&' | b'|') => {
                let next = b.get(i + 1).copied();
                let (op, len) = match (c, next) {
                    (None, _) => (Op::Done, 0),
                    (Some(b'='), Some(b'=')) => (Op::Eq, 2),
                    (Some(b'!'), Some(b'=')) => (Op::Ne, 2),
                    (Some(b'!'), _) => (Op::Not, 1),
                    (Some(b'<'), Some(b'=')) => (Op::Le, 2),
                    (Some(b'<'), _) => (Op::Lt, 1),
                    (Some(b'>'), Some(b'=')) => (Op::Ge, 2),
                    (Some(b'>'), _) => (Op::Gt, 1),
                    (Some(b'&'), Some(b'&')) => (Op::And, 2),
                    (Some(b'|'), Some(b'|')) => (Op::Or, 2),
                    (Some(b'|'), Some(b'^')) => (Op::Xor, 2),
                    _ => {
                        return Err(syntax(&format!(
                            "'{}' is not an operator (expected == != < <= > >= && || |^ !)",
                            &s[i..(i + 2).min(s.len())]
                        )))
                    }
                };
                i += len;
                if op == Op::Not && expect_arg {
                    ops.push(op);
                    continue;
                }
                if expect_arg {
                    return Err(syntax(if op == Op::Done {
                        "it ends where a value was expected"
                    } else {
                        "an operator where a value was expected"
                    }));
                }
                expect_arg = true;
                while let Some(&top) = ops.last() {
                    if top.precedence() < op.precedence() {
                        break;
                    }
                    ops.pop();
                    reduce(top, &mut args)?;
                }
                if op == Op::Done {
                    break;
                }
                ops.push(op);
            }
            Some(_) => {
                return Err(syntax(&format!(
                    "unexpected character '{}' (arithmetic is not allowed in an if Boolean: use $(...) for it)",
                    &s[i..].chars().next().unwrap_or(' ')
                )))
            }
        }
    }
    match (args.as_slice(), ops.is_empty()) {
        ([Arg::Num(v)], true) => Ok(*v),
        ([Arg::Str(w)], true) => Err(syntax(&format!(
            "'{w}' is a word, not a number or a comparison"
        ))),
        _ => Err(syntax("incomplete expression")),
    }
}

/// C `atof` of a number token ("-" or "." alone read as 0, as atof reads them).
fn atof(t: &str) -> f64 {
    t.parse().unwrap_or_else(|_| {
        // the longest prefix that parses
        (1..t.len())
            .rev()
            .find_map(|n| t[..n].parse().ok())
            .unwrap_or(0.0)
    })
}

fn reduce(op: Op, args: &mut Vec<Arg>) -> Result<(), String> {
    let truth = |x: bool| Arg::Num(if x { 1.0 } else { 0.0 });
    let b = args.pop().ok_or_else(|| syntax("missing value"))?;
    if op == Op::Not {
        return match b {
            Arg::Num(v) => {
                args.push(truth(v == 0.0));
                Ok(())
            }
            Arg::Str(w) => Err(syntax(&format!("! applies to a number, not to '{w}'"))),
        };
    }
    let a = args.pop().ok_or_else(|| syntax("missing value"))?;
    let r = match (&a, &b, op) {
        (Arg::Num(x), Arg::Num(y), _) => match op {
            Op::Eq => truth(x == y),
            Op::Ne => truth(x != y),
            Op::Lt => truth(x < y),
            Op::Le => truth(x <= y),
            Op::Gt => truth(x > y),
            Op::Ge => truth(x >= y),
            Op::And => truth(*x != 0.0 && *y != 0.0),
            Op::Or => truth(*x != 0.0 || *y != 0.0),
            Op::Xor => truth((*x == 0.0) != (*y == 0.0)),
            Op::Not | Op::Done => unreachable!(),
        },
        (Arg::Str(x), Arg::Str(y), Op::Eq) => truth(x == y),
        (Arg::Str(x), Arg::Str(y), Op::Ne) => truth(x != y),
        (Arg::Str(_), Arg::Str(_), _) => {
            return Err(syntax(&format!(
                "strings can be compared with == and != only, not {}",
                op.symbol()
            )))
        }
        (x, y, _) => {
            let show = |v: &Arg| match v {
                Arg::Num(n) => n.to_string(),
                Arg::Str(s) => format!("'{s}'"),
            };
            return Err(syntax(&format!(
                "{} {} {} compares a number with a word",
                show(x),
                op.symbol(),
                show(y)
            )));
        }
    };
    args.push(r);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::evaluate;

    #[test]
    fn numbers_comparisons_and_logic() {
        assert_eq!(evaluate("1 < 2").unwrap(), 1.0);
        assert_eq!(evaluate("2 <= 1").unwrap(), 0.0);
        assert_eq!(evaluate("-1.5e1 == -15").unwrap(), 1.0);
        // && binds tighter than ||; ! tighter than both
        assert_eq!(evaluate("1 || 0 && 0").unwrap(), 1.0);
        assert_eq!(evaluate("!0 && (1 > 2 || 3 >= 3)").unwrap(), 1.0);
        assert_eq!(evaluate("1 |^ 1").unwrap(), 0.0);
        assert_eq!(evaluate("0.5").unwrap(), 0.5);
    }

    #[test]
    fn strings_with_equality_only() {
        assert_eq!(evaluate("abc == abc").unwrap(), 1.0);
        assert_eq!(evaluate("abc != ab_c").unwrap(), 1.0);
        assert!(evaluate("abc < abd")
            .unwrap_err()
            .contains("== and != only"));
        assert!(evaluate("abc == 1")
            .unwrap_err()
            .contains("compares a number with a word"));
        // as LAMMPS: a dash splits a word
        assert!(evaluate("axial-xx == axial-xx").is_err());
    }

    #[test]
    fn malformed() {
        for s in ["", "1 <", "(1 < 2", "1 2", "1 + 1 > 0", "1 = 1", "1 & 1"] {
            assert!(evaluate(s).is_err(), "{s}");
        }
    }
}
