//! Fast C `%g` and `%.Ng` for dumps: a frame of 10,000 beads has 70,000 numbers, and the general
//! printf of src/input/expr.rs (exact for every format) takes microseconds each. These produce
//! the same text as C's printf (checked against it in the tests below) from Rust's exactly
//! rounded float formatting.

use std::fmt::Write;

/// Append `v` formatted as C's `%.{prec}g` (`%g` is prec 6).
pub fn push_g(out: &mut String, v: f64, prec: usize) {
    let p = prec.max(1);
    if !v.is_finite() {
        out.push_str(if v.is_nan() {
            if v.is_sign_negative() {
                "-nan"
            } else {
                "nan"
            }
        } else if v < 0.0 {
            "-inf"
        } else {
            "inf"
        });
        return;
    }
    if v == 0.0 {
        out.push_str(if v.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    // the digits and decimal exponent after rounding to p significant digits (C: style e with
    // precision p-1 gives X; style f with precision p-1-X has the same digits)
    SCRATCH.with(|b| {
        let mut e = b.borrow_mut();
        e.clear();
        let _ = write!(e, "{:.*e}", p - 1, v);
        let (mant, exp) = e.split_once('e').expect("exponent");
        let x: i32 = exp.parse().expect("exponent digits");
        let neg = mant.starts_with('-');
        let digits: &str = &mant[usize::from(neg)..];
        if x < -4 || x >= p as i32 {
            out.push_str(strip_zeros(mant));
            out.push('e');
            out.push(if x < 0 { '-' } else { '+' });
            let a = x.unsigned_abs();
            if a < 10 {
                out.push('0');
            }
            let _ = write!(out, "{a}");
            return;
        }
        if neg {
            out.push('-');
        }
        // digits = "d.ddd" (or "d" when p == 1)
        let (d0, rest) = (&digits[..1], digits.get(2..).unwrap_or(""));
        let start = out.len();
        if x >= 0 {
            let k = x as usize;
            out.push_str(d0);
            out.push_str(&rest[..k.min(rest.len())]);
            if rest.len() > k {
                out.push('.');
                out.push_str(&rest[k..]);
            }
        } else {
            out.push_str("0.");
            for _ in 0..(-x - 1) {
                out.push('0');
            }
            out.push_str(d0);
            out.push_str(rest);
        }
        if out[start..].contains('.') {
            let t = out.trim_end_matches('0').len();
            out.truncate(t);
            if out.ends_with('.') {
                out.pop();
            }
        }
    });
}

thread_local! {
    static SCRATCH: std::cell::RefCell<String> = std::cell::RefCell::new(String::with_capacity(40));
}

/// Remove trailing zeros of a fraction, and the point if nothing is left after it.
fn strip_zeros(s: &str) -> &str {
    if !s.contains('.') {
        return s;
    }
    let t = s.trim_end_matches('0');
    t.strip_suffix('.').unwrap_or(t)
}

/// If `fmt` is exactly `%g` or `%.Ng`, its precision.
pub fn plain_g(fmt: &str) -> Option<usize> {
    if fmt == "%g" {
        return Some(6);
    }
    let n = fmt.strip_prefix("%.")?.strip_suffix('g')?;
    n.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::expr::c_format;

    #[test]
    fn same_text_as_c_printf() {
        let mut s = 0x9E3779B97F4A7C15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut vals = vec![
            0.0,
            -0.0,
            1.0,
            0.5,
            100000.0,
            1000000.0,
            999999.5,
            0.0001,
            0.00001,
            1e-300,
            1e300,
            123456789.0,
            0.1,
            2.5,
            -3.75e-7,
        ];
        for _ in 0..20_000 {
            let bits = next();
            let v = f64::from_bits(bits);
            if v.is_finite() {
                vals.push(v);
            }
            // values of the size dumps hold
            vals.push(
                ((next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
                    * 10f64.powi((next() % 12) as i32 - 6),
            );
        }
        for v in vals {
            for p in [6usize, 8, 15, 17] {
                let mut out = String::new();
                push_g(&mut out, v, p);
                let want = c_format(&format!("%.{p}g"), v).unwrap();
                assert_eq!(out, want, "{v:e} with %.{p}g");
            }
        }
    }
}
