//! C printf of one double, the one implementation for the whole crate (thermo, dump, print,
//! fix ave/*, `$(...:%fmt)`, messages).
//!
//! [`c_format`] is the general printf: literal text, `%%` and exactly one conversion, every flag,
//! width and precision, rounded exactly on the binary value as glibc does. Its exact decimal
//! expansion takes microseconds per number, too slow for dumps (a frame of 10,000 beads has
//! 70,000 numbers), so `%g` and `%.Ng` also have a fast path, [`push_g`] (with [`plain_g`] to
//! recognise those formats), which produces the same text from Rust's exactly rounded float
//! formatting (checked against [`c_format`] in the tests below).
//!
//! This is the lowest layer of the crate: it uses nothing of it.

use std::fmt;
use std::fmt::Write;

/// An error in a printf format: `pos` is the byte offset of the offending conversion in the
/// format, `word` the format from there on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FormatError {
    /// Byte offset in the format where the problem is.
    pub pos: usize,
    /// The offending conversion and what follows it, as written.
    pub word: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl FormatError {
    fn new(pos: usize, word: impl Into<String>, message: impl Into<String>) -> Self {
        FormatError {
            pos,
            word: word.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for FormatError {}

// ============================================================================================
// The general printf
// ============================================================================================

#[derive(Clone, Copy, Debug, Default)]
struct Spec {
    minus: bool,
    plus: bool,
    space: bool,
    alt: bool,
    zero: bool,
    width: usize,
    prec: Option<usize>,
    conv: char,
}

/// C printf of one double: literal text, `%%`, and exactly one conversion among
/// `%d %i %f %F %e %E %g %G`, with flags `- + space # 0`, a width and a precision (length
/// modifiers `h l L q j z t` are ignored). `%d`/`%i` print the value truncated toward zero.
/// Rounding is exact, on the binary value, ties to even, as glibc does (`%.0f` of 2.5 is "2").
pub fn c_format(fmt: &str, value: f64) -> Result<String, FormatError> {
    let mut out = String::new();
    let mut rest = fmt;
    let mut converted = false;
    while let Some(k) = rest.find('%') {
        out.push_str(&rest[..k]);
        let start = fmt.len() - rest.len() + k;
        let b = &rest.as_bytes()[k + 1..];
        let mut j = 0;
        let mut sp = Spec::default();
        while j < b.len() {
            match b[j] {
                b'-' => sp.minus = true,
                b'+' => sp.plus = true,
                b' ' => sp.space = true,
                b'#' => sp.alt = true,
                b'0' => sp.zero = true,
                _ => break,
            }
            j += 1;
        }
        let bad = |msg: String| FormatError::new(start, &fmt[start..], msg);
        while j < b.len() && b[j].is_ascii_digit() {
            sp.width = sp
                .width
                .saturating_mul(10)
                .saturating_add((b[j] - b'0') as usize);
            j += 1;
        }
        if j < b.len() && b[j] == b'.' {
            j += 1;
            let mut p = 0usize;
            while j < b.len() && b[j].is_ascii_digit() {
                p = p.saturating_mul(10).saturating_add((b[j] - b'0') as usize);
                j += 1;
            }
            sp.prec = Some(p);
        }
        if j < b.len() && b[j] == b'*' {
            return Err(bad(
                "'*' width or precision is not supported in a format".into()
            ));
        }
        while j < b.len() && b"hlLqjzt".contains(&b[j]) {
            j += 1;
        }
        let Some(&conv) = b.get(j) else {
            return Err(bad(format!("format '{fmt}' ends inside a conversion")));
        };
        let conv = conv as char;
        rest = &rest[k + 1 + j + 1..];
        if conv == '%' {
            out.push('%');
            continue;
        }
        if !"diuFfeEgG".contains(conv) || conv == 'u' {
            return Err(bad(format!(
                "unsupported conversion '%{conv}' in format '{fmt}': use %f, %e, %g (or %E, %F, %G) or %d"
            )));
        }
        if converted {
            return Err(bad(format!(
                "format '{fmt}' has more than one conversion for a single value"
            )));
        }
        converted = true;
        sp.conv = conv;
        out.push_str(&format_one(&sp, value));
    }
    out.push_str(rest);
    Ok(out)
}

fn format_one(sp: &Spec, v: f64) -> String {
    let upper = sp.conv.is_ascii_uppercase();
    let (neg, body, finite) = match sp.conv {
        'd' | 'i' => {
            let n = v.trunc() as i64; // saturating; NaN gives 0
            let mut d = n.unsigned_abs().to_string();
            if let Some(p) = sp.prec {
                if p == 0 && n == 0 {
                    d.clear();
                } else if d.len() < p {
                    d = "0".repeat(p - d.len()) + &d;
                }
            }
            (n < 0, d, sp.prec.is_none())
        }
        _ => {
            let neg = v.is_sign_negative();
            let a = v.abs();
            let body = if v.is_nan() {
                "nan".to_string()
            } else if v.is_infinite() {
                "inf".to_string()
            } else {
                let p = sp.prec.unwrap_or(6);
                match sp.conv.to_ascii_lowercase() {
                    'f' => fixed_str(a, p, sp.alt),
                    'e' => exp_str(a, p, sp.alt),
                    _ => general_str(a, p, sp.alt),
                }
            };
            let body = if upper {
                body.to_ascii_uppercase()
            } else {
                body
            };
            (neg, body, v.is_finite())
        }
    };
    let sign = if neg {
        "-"
    } else if sp.plus {
        "+"
    } else if sp.space {
        " "
    } else {
        ""
    };
    let len = sign.len() + body.len();
    if len >= sp.width {
        return format!("{sign}{body}");
    }
    let pad = sp.width - len;
    if sp.minus {
        format!("{sign}{body}{}", " ".repeat(pad))
    } else if sp.zero && finite {
        format!("{sign}{}{body}", "0".repeat(pad))
    } else {
        format!("{}{sign}{body}", " ".repeat(pad))
    }
}

/// Exact decimal expansion of a positive finite double: `value = 0.d1 d2 ... dn x 10^exp`,
/// digits 0..=9, d1 != 0, no trailing zeros.
fn exact_decimal(a: f64) -> (Vec<u8>, i32) {
    const BASE: u64 = 1_000_000_000;
    let bits = a.to_bits();
    let ebits = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if ebits == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), ebits - 1075)
    };
    // big integer in base 1e9, little-endian
    let mut big: Vec<u64> = Vec::new();
    let mut t = m;
    while t > 0 {
        big.push(t % BASE);
        t /= BASE;
    }
    let mul = |big: &mut Vec<u64>, k: u64| {
        let mut carry = 0u64;
        for limb in big.iter_mut() {
            let x = *limb * k + carry;
            *limb = x % BASE;
            carry = x / BASE;
        }
        while carry > 0 {
            big.push(carry % BASE);
            carry /= BASE;
        }
    };
    // value = m * 2^e = (m * 2^e) if e >= 0, else (m * 5^-e) * 10^e
    if e >= 0 {
        let mut r = e;
        while r >= 32 {
            mul(&mut big, 1u64 << 32);
            r -= 32;
        }
        mul(&mut big, 1u64 << r);
    } else {
        let mut r = -e;
        while r >= 13 {
            mul(&mut big, 1_220_703_125); // 5^13
            r -= 13;
        }
        mul(&mut big, 5u64.pow(r as u32));
    }
    let mut s = String::new();
    for (k, limb) in big.iter().rev().enumerate() {
        if k == 0 {
            s.push_str(&limb.to_string());
        } else {
            s.push_str(&format!("{limb:09}"));
        }
    }
    let mut digits: Vec<u8> = s.bytes().map(|c| c - b'0').collect();
    let exp = digits.len() as i32 + if e >= 0 { 0 } else { e };
    while digits.last() == Some(&0) {
        digits.pop();
    }
    (digits, exp)
}

/// Round `0.d1..dn x 10^exp` to its first `keep` digits (keep may be <= 0), ties to even.
/// Returns digits (trailing zeros implicit; empty = zero) and the new exponent.
fn round_digits(d: &[u8], exp: i32, keep: i32) -> (Vec<u8>, i32) {
    if keep >= d.len() as i32 {
        return (d.to_vec(), exp);
    }
    if keep < 0 {
        return (Vec::new(), exp);
    }
    let k = keep as usize;
    let next = d[k];
    let rest_nonzero = d[k + 1..].iter().any(|&x| x != 0);
    let last_odd = k > 0 && d[k - 1] % 2 == 1;
    let up = next > 5 || (next == 5 && (rest_nonzero || last_odd));
    let mut r = d[..k].to_vec();
    if !up {
        while r.last() == Some(&0) {
            r.pop();
        }
        return (r, exp);
    }
    let mut i = k;
    loop {
        if i == 0 {
            return (vec![1], exp + 1);
        }
        i -= 1;
        if r[i] == 9 {
            r[i] = 0;
        } else {
            r[i] += 1;
            break;
        }
    }
    while r.last() == Some(&0) {
        r.pop();
    }
    (r, exp)
}

fn digit_string(d: &[u8]) -> String {
    d.iter().map(|&x| (b'0' + x) as char).collect()
}

/// Integer and fraction digits of `a >= 0` rounded to `p` decimals.
fn fixed_parts(a: f64, p: usize) -> (String, String) {
    if a == 0.0 {
        return ("0".into(), "0".repeat(p));
    }
    let (d, e) = exact_decimal(a);
    let (r, re) = round_digits(&d, e, e.saturating_add(p as i32));
    if r.is_empty() {
        return ("0".into(), "0".repeat(p));
    }
    let total = (re + p as i32) as usize;
    let mut all = r;
    all.resize(total.max(all.len()), 0);
    if re > 0 {
        let re = re as usize;
        (digit_string(&all[..re]), digit_string(&all[re..]))
    } else {
        let mut frac = "0".repeat((-re) as usize);
        frac.push_str(&digit_string(&all));
        frac.truncate(p);
        ("0".into(), frac)
    }
}

fn fixed_str(a: f64, p: usize, alt: bool) -> String {
    let (int, frac) = fixed_parts(a, p);
    if p > 0 || alt {
        format!("{int}.{frac}")
    } else {
        int
    }
}

/// `p+1` significant digits of `a >= 0` and the decimal exponent of the first one.
fn sig_digits(a: f64, p: usize) -> (Vec<u8>, i32) {
    if a == 0.0 {
        return (vec![0; p + 1], 0);
    }
    let (d, e) = exact_decimal(a);
    let (mut r, re) = round_digits(&d, e, (p + 1) as i32);
    r.resize(p + 1, 0);
    (r, re - 1)
}

fn exp_str(a: f64, p: usize, alt: bool) -> String {
    let (d, x) = sig_digits(a, p);
    let mut s = digit_string(&d[..1]);
    if p > 0 || alt {
        s.push('.');
    }
    s.push_str(&digit_string(&d[1..]));
    let sign = if x < 0 { '-' } else { '+' };
    format!("{s}e{sign}{:02}", x.unsigned_abs())
}

fn general_str(a: f64, p: usize, alt: bool) -> String {
    let p = p.max(1);
    let x = sig_digits(a, p - 1).1;
    let mut s = if (p as i32) > x && x >= -4 {
        fixed_str(a, (p as i32 - 1 - x) as usize, alt)
    } else {
        exp_str(a, p - 1, alt)
    };
    if !alt {
        let (mant, exp) = match s.find('e') {
            Some(k) => (s[..k].to_string(), s[k..].to_string()),
            None => (s.clone(), String::new()),
        };
        let mant = if mant.contains('.') {
            mant.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            mant
        };
        s = mant + &exp;
    }
    s
}

// ============================================================================================
// The fast path of `%g` and `%.Ng`
// ============================================================================================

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

    #[test]
    fn c_format_g() {
        let cases: &[(&str, f64, &str)] = &[
            ("%g", 100000.0, "100000"),
            ("%g", 1000000.0, "1e+06"),
            ("%g", 0.0001, "0.0001"),
            ("%g", 0.00001, "1e-05"),
            ("%g", 0.5, "0.5"),
            ("%g", 1.0, "1"),
            ("%g", 0.0, "0"),
            ("%g", -0.0, "-0"),
            ("%.3g", 1.0, "1"),
            ("%#.3g", 1.0, "1.00"),
            ("%#.3g", 0.0, "0.00"),
            ("%#g", 123.0, "123.000"),
            ("%.0g", 123.0, "1e+02"),
            ("%.3g", 12345.6789, "1.23e+04"),
            ("%.3g", 0.0001234, "0.000123"),
            ("%.3g", 0.00001234, "1.23e-05"),
            ("%.6g", 123456.0, "123456"),
            ("%.6g", 1234567.0, "1.23457e+06"),
            ("%.6g", 9.9999996, "10"),
            ("%.2g", 0.0009999, "0.001"),
            ("%.3g", 1e-5, "1e-05"),
            ("%.10g", 0.000123456, "0.000123456"),
            ("%.20g", 1e15, "1000000000000000"),
            ("%.20g", 1e16, "10000000000000000"),
            ("%.3g", 123456789.0, "1.23e+08"),
            ("%.3G", 1e-10, "1E-10"),
            ("%g", 1e100, "1e+100"),
            ("%.17g", 0.1, "0.10000000000000001"),
            ("%.17g", 1.0 / 3.0, "0.33333333333333331"),
            ("%.15g", 1.0 / 3.0, "0.333333333333333"),
            ("%.20g", 5e-324, "4.9406564584124654418e-324"),
            ("%.17g", f64::MAX, "1.7976931348623157e+308"),
        ];
        for &(f, v, want) in cases {
            assert_eq!(c_format(f, v).unwrap(), want, "{f} of {v:e}");
        }
    }

    #[test]
    fn c_format_f_and_e() {
        let cases: &[(&str, f64, &str)] = &[
            ("%f", 1.0, "1.000000"),
            ("%.0f", 2.5, "2"), // ties to even, on the exact binary value
            ("%.0f", 3.5, "4"),
            ("%.0f", 0.5, "0"),
            ("%.0f", 1.5, "2"),
            ("%.0f", -0.4, "-0"),
            ("%.1f", 0.15, "0.1"), // 0.1499999999999999944...
            ("%.1f", 0.25, "0.2"),
            ("%.1f", 0.35, "0.3"),
            ("%.2f", 2.675, "2.67"),
            ("%.3f", 999.9999, "1000.000"),
            ("%.3f", 0.0004, "0.000"),
            ("%.3f", 0.0005, "0.001"), // 0.0005000000000000000104
            ("%.3f", 1e22, "10000000000000000000000.000"),
            ("%.0f", 2f64.powi(70), "1180591620717411303424"),
            ("%#.0f", 3.0, "3."),
            ("%10.4f", 1.0, "    1.0000"),
            ("%-10.4f|", 1.0, "1.0000    |"),
            ("%08.3f", 1.0, "0001.000"),
            ("%012.3f", -123.456, "-0000123.456"),
            ("%+.2f", 1.0, "+1.00"),
            ("% .3f", 1.0, " 1.000"),
            ("% .3f", -1.0, "-1.000"),
            ("%5.0f", 1.5, "    2"),
            (
                "%.50f",
                std::f64::consts::PI,
                "3.14159265358979311599796346854418516159057617187500",
            ),
            ("%e", 1.0, "1.000000e+00"),
            ("%.3e", 0.0, "0.000e+00"),
            ("%.3e", 1e100, "1.000e+100"),
            ("%.3e", 1e-100, "1.000e-100"),
            ("%.0e", 0.5, "5e-01"),
            ("%.0e", 1.5, "2e+00"),
            ("%.0e", 2.5, "2e+00"),
            ("%.0e", 5e-5, "5e-05"),
            ("%#.0e", 5.0, "5.e+00"),
            ("%.1e", 99.99, "1.0e+02"),
            ("%12.3e", 123.456, "   1.235e+02"),
            ("% 10.3e", 1.0, " 1.000e+00"),
            ("%.3E", 1.0, "1.000E+00"),
            ("%.2e", 9.995, "9.99e+00"), // 9.9949999...
        ];
        for &(f, v, want) in cases {
            assert_eq!(c_format(f, v).unwrap(), want, "{f} of {v:e}");
        }
    }

    #[test]
    fn c_format_d_special_values_and_text() {
        let cases: &[(&str, f64, &str)] = &[
            ("%d", 3.7, "3"),
            ("%d", -3.7, "-3"),
            ("%5d", 42.0, "   42"),
            ("%-5d|", 42.0, "42   |"),
            ("%05d", -42.0, "-0042"),
            ("%+d", 7.0, "+7"),
            ("%.3d", 7.0, "007"),
            ("%.0d", 0.0, ""),
            ("%8.3d", 7.0, "     007"),
            ("%i", 12.0, "12"),
            ("%ld", 1e12, "1000000000000"),
            ("%f", f64::INFINITY, "inf"),
            ("%e", f64::NEG_INFINITY, "-inf"),
            ("%G", f64::INFINITY, "INF"),
            ("%g", f64::NAN, "nan"),
            ("%g", -f64::NAN, "-nan"),
            ("%06.2f", f64::INFINITY, "   inf"),
            ("%+g", f64::INFINITY, "+inf"),
            ("T = %.2f K", 300.0, "T = 300.00 K"),
            ("100%% %.1f", 0.5, "100% 0.5"),
            ("no conversion", 1.0, "no conversion"),
        ];
        for &(f, v, want) in cases {
            assert_eq!(c_format(f, v).unwrap(), want, "{f} of {v:e}");
        }
        assert!(c_format("%x", 1.0)
            .unwrap_err()
            .message
            .contains("unsupported conversion"));
        assert!(c_format("%s", 1.0).is_err());
        assert!(c_format("%f %f", 1.0)
            .unwrap_err()
            .message
            .contains("more than one"));
        assert!(c_format("%*d", 1.0).is_err());
        assert!(c_format("abc %", 1.0).is_err());
    }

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

    /// The fast path is c_format's `%.Ng`, byte for byte: zeros and their sign, subnormals,
    /// every power of ten from 1e-330 to 1e310 and its two neighbours, the values that round up
    /// to a power of ten from 1e-6 to 1e23 (where `%g` switches between fixed and exponent
    /// notation, and where the carry adds a digit), exact ties (rounded to even), random bit
    /// patterns, every precision from 0 to 17 and a few above, inf and nan of both signs.
    #[test]
    fn fast_g_is_c_format_g() {
        let mut vals = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            1.0,
            -1.0,
            0.1,
            -0.1,
            1.0 / 3.0,
            -2.0 / 3.0,
            std::f64::consts::PI,
            -std::f64::consts::E,
        ];
        // subnormals, the largest one included
        for bits in [1u64, 2, 3, 7, 1000, 123_456_789, 1 << 40, (1 << 52) - 1] {
            vals.push(f64::from_bits(bits));
            vals.push(-f64::from_bits(bits));
        }
        for e in -330..=310 {
            let t: f64 = format!("1e{e}").parse().unwrap();
            vals.extend([t, t.next_up(), t.next_down(), -t]);
        }
        // 10^k - half a unit of the p-th digit: rounds to 10^k, with p significant digits
        for k in -6..=23 {
            for p in 1..=17 {
                let b: f64 = format!("{}.5e{}", "9".repeat(p), k - p as i32)
                    .parse()
                    .unwrap();
                vals.extend([b, b.next_up(), b.next_down(), -b]);
            }
        }
        // exact binary ties at some digit: (2m+1)/2^j, and multiples of 5
        for j in 0..=24 {
            for m in 0..200u32 {
                vals.push(f64::from(2 * m + 1) / f64::from(1u32 << j));
            }
        }
        for n in 1..=2000u32 {
            vals.push(f64::from(5 * n));
            vals.push(-f64::from(5 * n) * 1000.0);
        }
        let mut s = 0x2545F4914F6CDD1Du64;
        for _ in 0..2000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            vals.push(f64::from_bits(s));
        }
        let precisions: Vec<usize> = (0..=17).chain([20, 25, 40]).collect();
        for &v in &vals {
            for &p in &precisions {
                let mut out = String::new();
                push_g(&mut out, v, p);
                let want = c_format(&format!("%.{p}g"), v).unwrap();
                assert_eq!(out, want, "{v:e} with %.{p}g");
            }
            let mut out = String::new();
            push_g(&mut out, v, plain_g("%g").unwrap());
            assert_eq!(out, c_format("%g", v).unwrap(), "{v:e} with %g");
        }
    }

    #[test]
    fn plain_g_formats() {
        assert_eq!(plain_g("%g"), Some(6));
        assert_eq!(plain_g("%.0g"), Some(0));
        assert_eq!(plain_g("%.17g"), Some(17));
        for f in [
            "%G", "%.3G", "%10g", "%-g", "%#.3g", "%.3f", "x %g", "%g x", "%.g",
        ] {
            assert_eq!(plain_g(f), None, "{f}");
        }
    }
}
