//! `sable compare` (src/tools/compare.rs) on the committed LAMMPS dumps and on dumps built here:
//! exit status, the worst value against one computed here independently, periodic images,
//! patterns, dump xyz, frame selection, JSON output and bad input.

mod common;

use common::{fresh_dir, reference, root};
use sable::io::dump_read::read_custom;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

fn compare(args: &[&str]) -> Out {
    let out = Command::new(env!("CARGO_BIN_EXE_sable"))
        .arg("compare")
        .args(args)
        .current_dir(root())
        .output()
        .expect("run sable compare");
    let o = Out {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).to_string(),
        stderr: String::from_utf8_lossy(&out.stderr).to_string(),
    };
    assert!(
        !o.stderr.contains("panicked"),
        "sable compare panicked on {args:?}:\n{}",
        o.stderr
    );
    o
}

fn json(args: &[&str]) -> (i32, J) {
    let mut a = args.to_vec();
    a.push("--json");
    let o = compare(&a);
    let j = parse_json(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "output of {args:?} is not JSON: {e}\n{}\n{}",
            o.stdout, o.stderr
        )
    });
    (o.code, j)
}

fn s(p: &Path) -> String {
    p.to_string_lossy().to_string()
}

fn collide(case: &str) -> String {
    s(&reference(case).join("dump.collide"))
}

// ------------------------------------------------------------------------------------------
// a tiny JSON parser (no serde in this crate)

#[derive(Debug, Clone, PartialEq)]
enum J {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<J>),
    Obj(Vec<(String, J)>),
}

impl J {
    fn get(&self, k: &str) -> &J {
        match self {
            J::Obj(v) => v
                .iter()
                .find(|(n, _)| n == k)
                .map(|(_, x)| x)
                .unwrap_or_else(|| panic!("no key {k}")),
            _ => panic!("not an object looking for {k}"),
        }
    }
    fn arr(&self) -> &[J] {
        match self {
            J::Arr(v) => v,
            _ => panic!("not an array: {self:?}"),
        }
    }
    fn num(&self) -> f64 {
        match self {
            J::Num(x) => *x,
            _ => panic!("not a number: {self:?}"),
        }
    }
    fn str(&self) -> &str {
        match self {
            J::Str(x) => x,
            _ => panic!("not a string: {self:?}"),
        }
    }
}

fn parse_json(text: &str) -> Result<J, String> {
    let b = text.as_bytes();
    let mut i = 0;
    let v = value(b, &mut i)?;
    ws(b, &mut i);
    if i != b.len() {
        return Err(format!("text after the value at byte {i}"));
    }
    Ok(v)
}

fn ws(b: &[u8], i: &mut usize) {
    while *i < b.len() && b[*i].is_ascii_whitespace() {
        *i += 1;
    }
}

fn value(b: &[u8], i: &mut usize) -> Result<J, String> {
    ws(b, i);
    let rest = &b[*i..];
    let lit = |w: &str, v: J, i: &mut usize| -> Result<J, String> {
        if rest.starts_with(w.as_bytes()) {
            *i += w.len();
            Ok(v)
        } else {
            Err(format!("bad literal at byte {i}"))
        }
    };
    match rest.first() {
        None => Err("unexpected end".into()),
        Some(b'n') => lit("null", J::Null, i),
        Some(b't') => lit("true", J::Bool(true), i),
        Some(b'f') => lit("false", J::Bool(false), i),
        Some(b'"') => string(b, i).map(J::Str),
        Some(b'[') => {
            *i += 1;
            let mut v = Vec::new();
            ws(b, i);
            if b.get(*i) == Some(&b']') {
                *i += 1;
                return Ok(J::Arr(v));
            }
            loop {
                v.push(value(b, i)?);
                ws(b, i);
                match b.get(*i) {
                    Some(b',') => *i += 1,
                    Some(b']') => {
                        *i += 1;
                        return Ok(J::Arr(v));
                    }
                    _ => return Err(format!("expected , or ] at byte {i}")),
                }
            }
        }
        Some(b'{') => {
            *i += 1;
            let mut v = Vec::new();
            ws(b, i);
            if b.get(*i) == Some(&b'}') {
                *i += 1;
                return Ok(J::Obj(v));
            }
            loop {
                ws(b, i);
                let k = string(b, i)?;
                ws(b, i);
                if b.get(*i) != Some(&b':') {
                    return Err(format!("expected : at byte {i}"));
                }
                *i += 1;
                let x = value(b, i)?;
                if v.iter().any(|(n, _): &(String, J)| *n == k) {
                    return Err(format!("duplicate key {k}"));
                }
                v.push((k, x));
                ws(b, i);
                match b.get(*i) {
                    Some(b',') => *i += 1,
                    Some(b'}') => {
                        *i += 1;
                        return Ok(J::Obj(v));
                    }
                    _ => return Err(format!("expected , or }} at byte {i}")),
                }
            }
        }
        Some(_) => {
            // JSON number grammar: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
            let start = *i;
            let digits = |i: &mut usize| {
                let s = *i;
                while *i < b.len() && b[*i].is_ascii_digit() {
                    *i += 1;
                }
                *i > s
            };
            if b.get(*i) == Some(&b'-') {
                *i += 1;
            }
            if b.get(*i) == Some(&b'0') {
                *i += 1;
            } else if !digits(i) {
                return Err(format!("bad number at byte {start}"));
            }
            if b.get(*i) == Some(&b'.') {
                *i += 1;
                if !digits(i) {
                    return Err(format!("bad fraction at byte {start}"));
                }
            }
            if matches!(b.get(*i), Some(b'e') | Some(b'E')) {
                *i += 1;
                if matches!(b.get(*i), Some(b'+') | Some(b'-')) {
                    *i += 1;
                }
                if !digits(i) {
                    return Err(format!("bad exponent at byte {start}"));
                }
            }
            let t = std::str::from_utf8(&b[start..*i]).map_err(|e| e.to_string())?;
            t.parse().map(J::Num).map_err(|e| format!("{t}: {e}"))
        }
    }
}

fn string(b: &[u8], i: &mut usize) -> Result<String, String> {
    if b.get(*i) != Some(&b'"') {
        return Err(format!("expected a string at byte {i}"));
    }
    *i += 1;
    let mut out = Vec::new();
    while let Some(&c) = b.get(*i) {
        *i += 1;
        match c {
            b'"' => return String::from_utf8(out).map_err(|e| e.to_string()),
            b'\\' => {
                let e = *b.get(*i).ok_or("unfinished escape")?;
                *i += 1;
                match e {
                    b'"' | b'\\' | b'/' => out.push(e),
                    b'n' => out.push(b'\n'),
                    b't' => out.push(b'\t'),
                    b'r' => out.push(b'\r'),
                    b'b' => out.push(8),
                    b'f' => out.push(12),
                    b'u' => {
                        let h = std::str::from_utf8(b.get(*i..*i + 4).ok_or("short \\u")?)
                            .map_err(|e| e.to_string())?;
                        let c = u32::from_str_radix(h, 16).map_err(|e| e.to_string())?;
                        *i += 4;
                        let ch = char::from_u32(c).ok_or("bad \\u")?;
                        out.extend_from_slice(ch.to_string().as_bytes());
                    }
                    _ => return Err(format!("bad escape at byte {i}")),
                }
            }
            c if c < 0x20 => return Err(format!("control character in a string at byte {i}")),
            c => out.push(c),
        }
    }
    Err("unfinished string".into())
}

#[test]
fn the_json_checker_itself() {
    let j = parse_json(r#" {"a": [1, -2.5e-3, "x\"\u0041"], "b": null, "c": true} "#).unwrap();
    assert_eq!(j.get("a").arr()[1].num(), -2.5e-3);
    assert_eq!(j.get("a").arr()[2].str(), "x\"A");
    assert!(parse_json("{\"a\": 01}").is_err());
    assert!(parse_json("[1,]").is_err());
    assert!(parse_json("{\"a\": 1} x").is_err());
    assert!(parse_json("{\"a\": nan}").is_err());
}

// ------------------------------------------------------------------------------------------
// building dumps

/// A `dump custom` snapshot.
fn snapshot(step: i64, boundary: &str, lo: f64, hi: f64, cols: &str, rows: &[&str]) -> String {
    let mut t = format!(
        "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {boundary}\n",
        rows.len()
    );
    for _ in 0..3 {
        t.push_str(&format!("{lo:e} {hi:e}\n"));
    }
    t.push_str(&format!("ITEM: ATOMS {cols}\n"));
    for r in rows {
        t.push_str(r);
        t.push('\n');
    }
    t
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    s(&p)
}

/// The snapshots of a `dump custom` text, each as its lines.
fn snapshots_of(text: &str) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = Vec::new();
    for l in text.lines() {
        if l == "ITEM: TIMESTEP" {
            out.push(Vec::new());
        }
        out.last_mut().unwrap().push(l.to_string());
    }
    out
}

fn join(frames: &[Vec<String>]) -> String {
    let mut t = String::new();
    for f in frames {
        for l in f {
            t.push_str(l);
            t.push('\n');
        }
    }
    t
}

fn gunzip(p: &Path) -> String {
    let mut s = String::new();
    std::io::Read::read_to_string(
        &mut flate2::read::MultiGzDecoder::new(std::fs::File::open(p).unwrap()),
        &mut s,
    )
    .unwrap();
    s
}

/// The vib_small snapshot files in step order.
fn vib_files() -> Vec<PathBuf> {
    let mut v: Vec<(i64, PathBuf)> = std::fs::read_dir(reference("vib_small"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let n = p.file_name()?.to_str()?.to_string();
            let step = n
                .strip_prefix("dump_vib_")?
                .strip_suffix(".gz")?
                .parse()
                .ok()?;
            Some((step, p))
        })
        .collect();
    v.sort();
    v.into_iter().map(|(_, p)| p).collect()
}

// ------------------------------------------------------------------------------------------
// the committed LAMMPS dumps

#[test]
fn a_dump_against_itself_is_exit_0_worst_0() {
    let d = collide("collide_hooke");
    let o = compare(&[&d, &d]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("worst: 0 (every compared value equal)"),
        "{}",
        o.stdout
    );
    assert!(o
        .stdout
        .contains("result: 0 of 9632 values out of tolerance: exit 0"));
    // one row per frame x column: 301 frames x 16 columns (all but id)
    let rows = o
        .stdout
        .lines()
        .filter(|l| {
            l.split_whitespace().count() == 11 && l.trim_start().starts_with(char::is_numeric)
        })
        .count();
    assert_eq!(rows, 301 * 16);

    let (code, j) = json(&[&d, &d]);
    assert_eq!(code, 0);
    assert_eq!(j.get("schema").str(), "sable-compare/1");
    assert_eq!(j.get("worst").get("abs").num(), 0.0);
    assert_eq!(j.get("worst").get("step"), &J::Null);
    assert_eq!(j.get("within"), &J::Bool(true));
    assert_eq!(j.get("values").num(), 9632.0);
    assert_eq!(j.get("frames").arr().len(), 301);
    assert_eq!(j.get("columns").arr().len(), 16);
    assert_eq!(j.get("frames").arr()[0].get("matching").str(), "id");
}

/// The largest difference relative to the column's largest magnitude in the frame (both
/// dumps), over every frame, column but id and atom: computed here from `read_custom`.
struct Worst {
    step: i64,
    atom: i64,
    column: String,
    a: f64,
    b: f64,
    d: f64,
    rel: f64,
    out: usize,
}

fn independent_worst(pa: &str, pb: &str) -> Worst {
    let (fa, fb) = (read_custom(pa).unwrap(), read_custom(pb).unwrap());
    assert_eq!(fa.len(), fb.len());
    let mut w = Worst {
        step: 0,
        atom: 0,
        column: String::new(),
        a: 0.0,
        b: 0.0,
        d: 0.0,
        rel: 0.0,
        out: 0,
    };
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.step, y.step);
        let (ra, rb): (BTreeMap<_, _>, BTreeMap<_, _>) = (x.by_id().unwrap(), y.by_id().unwrap());
        for c in &x.columns {
            if c == "id" {
                continue;
            }
            let (ka, kb) = (x.col(c).unwrap(), y.col(c).unwrap());
            let scale = ra
                .values()
                .map(|r| r[ka].abs())
                .chain(rb.values().map(|r| r[kb].abs()))
                .fold(0.0, f64::max);
            for (id, r) in &ra {
                let (va, vb) = (r[ka], rb[id][kb]);
                let d = (va - vb).abs();
                if d > 0.0 {
                    w.out += 1;
                    let rel = d / scale;
                    if rel > w.rel {
                        w = Worst {
                            step: x.step,
                            atom: *id,
                            column: c.clone(),
                            a: va,
                            b: vb,
                            d,
                            rel,
                            out: w.out,
                        };
                    }
                }
            }
        }
    }
    w
}

#[test]
fn hooke_against_hooke_history_reports_the_worst_value() {
    let (a, b) = (collide("collide_hooke"), collide("collide_hooke_history"));
    let w = independent_worst(&a, &b);
    assert!(w.rel > 0.0);

    let o = compare(&[&a, &b]);
    assert_eq!(o.code, 1, "{}\n{}", o.stdout, o.stderr);
    let line = o
        .stdout
        .lines()
        .find(|l| l.starts_with("worst: "))
        .expect("a worst line");
    let head = format!(
        "worst: step {}, atom {}, column {}: ",
        w.step, w.atom, w.column
    );
    assert!(line.starts_with(&head), "{line}\nexpected {head}");
    assert!(line.contains(&format!("A {}, B {}", w.a, w.b)), "{line}");
    assert!(line.contains(&format!("|d| = {} ", w.d)), "{line}");
    assert!(o.stdout.contains(&format!(
        "result: {} of 9632 values out of tolerance: exit 1",
        w.out
    )));

    let (code, j) = json(&[&a, &b]);
    assert_eq!(code, 1);
    let jw = j.get("worst");
    assert_eq!(jw.get("step").num(), w.step as f64);
    assert_eq!(jw.get("atom").num(), w.atom as f64);
    assert_eq!(jw.get("column").str(), w.column);
    assert_eq!(jw.get("a").num(), w.a);
    assert_eq!(jw.get("b").num(), w.b);
    assert_eq!(jw.get("abs").num(), w.d);
    assert_eq!(jw.get("rel").num(), w.rel);
    assert_eq!(j.get("within"), &J::Bool(false));
    assert_eq!(j.get("out_of_tolerance").num(), w.out as f64);
    // the per-column summary agrees with the frames
    let col = j
        .get("columns")
        .arr()
        .iter()
        .find(|c| c.get("name").str() == w.column)
        .unwrap();
    assert_eq!(col.get("max_rel").num(), w.rel);
    assert_eq!(col.get("frames").num(), 301.0);
}

#[test]
fn the_tolerance_decides_the_exit_status() {
    let (a, b) = (collide("collide_hooke"), collide("collide_hooke_history"));
    let w = independent_worst(&a, &b);
    // within when d <= tol * S for every value: the worst value has d / S = w.rel
    let above = format!("{:e}", w.rel * 1.000001);
    let below = format!("{:e}", w.rel * 0.999);
    assert_eq!(compare(&[&a, &b, "--tol", &above]).code, 0);
    assert_eq!(compare(&[&a, &b, "--tol", &below]).code, 1);
    assert_eq!(compare(&[&a, &b, "--atol", "1e9"]).code, 0);
    assert_eq!(compare(&[&a, &b, "--atol=1e-300"]).code, 1);
    // the values equal between the two decks are within any tolerance: type, and step 0
    assert_eq!(compare(&[&a, &b, "--columns", "type"]).code, 0);
    assert_eq!(compare(&[&a, &b, "--frames", "0"]).code, 0);
    let (_, j) = json(&[&a, &b, "--tol", &above]);
    assert_eq!(j.get("within"), &J::Bool(true));
    assert_eq!(j.get("worst").get("rel").num(), w.rel);
}

#[test]
fn a_pattern_against_itself() {
    let p = s(&reference("vib_small").join("dump_vib_*.gz"));
    let o = compare(&[&p, &p]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("(21 files, dump custom, 21 snapshots)"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("worst: 0"));
    // boundary pp pp fm: x y through the minimum image, z as written
    assert!(
        o.stdout.contains("note: x y: minimum image"),
        "{}",
        o.stdout
    );
    assert!(o
        .stdout
        .contains("note: z: compared as written (boundary fm)"));
    let (code, j) = json(&[&p, &p]);
    assert_eq!(code, 0);
    let steps: Vec<f64> = j
        .get("frames")
        .arr()
        .iter()
        .map(|f| f.get("step").num())
        .collect();
    let expected: Vec<f64> = (0..=20).map(|k| (k * 6300) as f64).collect();
    assert_eq!(steps, expected, "frames in step order");
    assert_eq!(j.get("a").get("files").num(), 21.0);
    assert_eq!(j.get("values").num(), 21.0 * 2000.0 * 7.0);
}

#[test]
fn a_pattern_against_one_file_of_all_snapshots_in_or_out_of_order() {
    let dir = fresh_dir("compare-concat");
    let files = vib_files();
    assert_eq!(files.len(), 21);
    let texts: Vec<String> = files.iter().map(|p| gunzip(p)).collect();
    let all = write(&dir, "all.dump", &texts.concat());
    let p = s(&reference("vib_small").join("dump_vib_*.gz"));
    let o = compare(&[&p, &all]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("compared: 21 frames x 7 columns"),
        "{}",
        o.stdout
    );
    // out of step order: matched in memory, by step
    let mut rev = texts.clone();
    rev.reverse();
    let back = write(&dir, "reversed.dump", &rev.concat());
    let o = compare(&[&back, &p]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("the steps of a dump go back"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("compared: 21 frames x 7 columns"));
    // one value changed in the last snapshot of the reversed file (step 0)
    let changed = rev[20].replacen(" 1 3.1112587247845296 ", " 1 3.1112587247845 ", 1);
    assert_ne!(changed, rev[20]);
    let mut rev2 = rev.clone();
    rev2[20] = changed;
    let back2 = write(&dir, "reversed2.dump", &rev2.concat());
    let (code, j) = json(&[&p, &back2]);
    assert_eq!(code, 1);
    let w = j.get("worst");
    assert_eq!(w.get("step").num(), 0.0);
    assert_eq!(w.get("atom").num(), 1.0);
    assert_eq!(w.get("column").str(), "x");
    assert_eq!(j.get("out_of_tolerance").num(), 1.0);
}

#[test]
fn gzip_and_text_compare_equal() {
    let dir = fresh_dir("compare-gz");
    let text = std::fs::read_to_string(collide("collide_hooke")).unwrap();
    let gz = dir.join("dump.collide.gz");
    let mut e = flate2::write::GzEncoder::new(
        std::fs::File::create(&gz).unwrap(),
        flate2::Compression::fast(),
    );
    e.write_all(text.as_bytes()).unwrap();
    e.finish().unwrap();
    // a gzip file is told by its bytes, not by its name
    let hidden = dir.join("gzipped-without-suffix");
    std::fs::copy(&gz, &hidden).unwrap();
    let d = collide("collide_hooke");
    assert_eq!(compare(&[&d, &s(&gz)]).code, 0);
    assert_eq!(compare(&[&s(&hidden), &d]).code, 0);
}

// ------------------------------------------------------------------------------------------
// periodic images

const PBOX: (f64, f64) = (-3.0, 3.0); // L = 6

#[test]
fn an_atom_moved_by_one_box_length_is_no_difference() {
    let dir = fresh_dir("compare-periodic");
    let (lo, hi) = PBOX;
    let cols = "id type x y z ix iy iz vx";
    // atom 2 moved by +L in x and -L in z, its image flags changed to match
    let a = write(
        &dir,
        "a.dump",
        &snapshot(
            0,
            "pp pp pp",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1 0 0 0 0.5", "2 1 -2.75 1.5 2.5 0 0 0 -0.5"],
        ),
    );
    let b = write(
        &dir,
        "b.dump",
        &snapshot(
            0,
            "pp pp pp",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1 0 0 0 0.5", "2 1 3.25 1.5 -3.5 -1 0 1 -0.5"],
        ),
    );
    let (code, j) = json(&[&a, &b]);
    assert_eq!(code, 0);
    let cs = j.get("frames").arr()[0].get("columns").arr();
    let names: Vec<&str> = cs.iter().map(|c| c.get("name").str()).collect();
    assert_eq!(
        names,
        ["type", "x", "y", "z", "vx"],
        "image flags used, not compared"
    );
    for c in cs {
        assert_eq!(c.get("max_abs").num(), 0.0, "{}", c.get("name").str());
    }
    assert_eq!(cs[1].get("method").str(), "image-flags");
    assert!(compare(&[&a, &b])
        .stdout
        .contains("unwrapped with the image flags"));
    // the flags themselves, when asked for
    let (code, j) = json(&[&a, &b, "--columns", "x,ix"]);
    assert_eq!(code, 1);
    assert_eq!(j.get("worst").get("column").str(), "ix");

    // without image flags: the minimum image of boundary pp
    let cols = "id type x y z";
    let a = write(
        &dir,
        "a2.dump",
        &snapshot(
            0,
            "pp pp pp",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1", "2 1 -2.75 1.5 2.5"],
        ),
    );
    let b = write(
        &dir,
        "b2.dump",
        &snapshot(
            0,
            "pp pp pp",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1", "2 1 3.25 1.5 -3.5"],
        ),
    );
    let (code, j) = json(&[&a, &b]);
    assert_eq!(code, 0);
    let cs = j.get("frames").arr()[0].get("columns").arr();
    assert_eq!(cs[1].get("method").str(), "minimum-image");
    assert_eq!(cs[1].get("max_abs").num(), 0.0);
    assert_eq!(cs[3].get("max_abs").num(), 0.0);

    // the same move across a fixed boundary is a difference of L
    let a = write(
        &dir,
        "a3.dump",
        &snapshot(
            0,
            "ff pp ff",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1", "2 1 -2.75 1.5 2.5"],
        ),
    );
    let b = write(
        &dir,
        "b3.dump",
        &snapshot(
            0,
            "ff pp ff",
            lo,
            hi,
            cols,
            &["1 1 0.5 0.25 -1", "2 1 3.25 1.5 -3.5"],
        ),
    );
    let (code, j) = json(&[&a, &b]);
    assert_eq!(code, 1);
    let cs = j.get("frames").arr()[0].get("columns").arr();
    assert_eq!(cs[1].get("method").str(), "as-written");
    assert_eq!(cs[1].get("max_abs").num(), 6.0);
    assert_eq!(cs[3].get("max_abs").num(), 6.0);
    assert_eq!(j.get("worst").get("atom").num(), 2.0);

    // xu in one dump only: against the other's x + ix * L
    let a = write(
        &dir,
        "a4.dump",
        &snapshot(0, "pp pp pp", lo, hi, "id xu", &["1 0.5", "2 -2.75"]),
    );
    let b = write(
        &dir,
        "b4.dump",
        &snapshot(0, "pp pp pp", lo, hi, "id x ix", &["1 0.5 0", "2 3.25 -1"]),
    );
    let (code, j) = json(&[&a, &b]);
    assert_eq!(code, 0);
    let c = &j.get("frames").arr()[0].get("columns").arr()[0];
    assert_eq!(c.get("name").str(), "xu");
    assert_eq!(c.get("method").str(), "unwrapped-from-x");
    assert_eq!(c.get("max_abs").num(), 0.0);
}

#[test]
fn the_committed_periodic_dump_unwraps_with_its_image_flags() {
    // collide_periodic wraps x into the box every step; its image flags undo it
    let d = collide("collide_periodic");
    let (code, j) = json(&[&d, &d]);
    assert_eq!(code, 0);
    let cs = j.get("frames").arr()[0].get("columns").arr();
    assert_eq!(cs[1].get("name").str(), "x");
    assert_eq!(cs[1].get("method").str(), "image-flags");
    assert!(!cs.iter().any(|c| c.get("name").str() == "ix"));
}

// ------------------------------------------------------------------------------------------
// dump xyz, frame selection, atoms and steps in one dump only

#[test]
fn dump_xyz_is_matched_by_order() {
    let x = s(&reference("pour_small").join("nom_du_fichier.xyz.gz"));
    let o = compare(&[&x, &x]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("(dump xyz, 12 snapshots)"),
        "{}",
        o.stdout
    );
    assert!(o
        .stdout
        .contains("atoms matched by their order within each frame: A and B are dump xyz files"));
    assert!(o.stdout.contains("x y z: compared as written"));
    // one coordinate changed: reported at its row
    let dir = fresh_dir("compare-xyz");
    let text = gunzip(Path::new(&x));
    let lines: Vec<&str> = text.lines().collect();
    let last = lines.iter().rposition(|l| l.contains("Timestep")).unwrap();
    let mut changed: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let row = last + 1 + 4; // the 5th atom of the last snapshot
    let w: Vec<&str> = lines[row].split_whitespace().collect();
    let z: f64 = w[3].parse().unwrap();
    changed[row] = format!("{} {} {} {}", w[0], w[1], w[2], z + 0.5);
    let y = write(&dir, "moved.xyz", &(changed.join("\n") + "\n"));
    let (code, j) = json(&[&x, &y]);
    assert_eq!(code, 1);
    let wj = j.get("worst");
    assert_eq!(wj.get("atom").num(), 5.0);
    assert_eq!(wj.get("column").str(), "z");
    assert!((wj.get("abs").num() - 0.5).abs() < 1e-12);
    assert_eq!(j.get("frames").arr()[0].get("matching").str(), "order");
}

#[test]
fn frames_first_last_and_steps() {
    let (a, b) = (collide("collide_hooke"), collide("collide_hooke_history"));
    let steps = |args: &[&str]| -> Vec<f64> {
        let mut v = vec![a.as_str(), b.as_str()];
        v.extend_from_slice(args);
        let (_, j) = json(&v);
        j.get("frames")
            .arr()
            .iter()
            .map(|f| f.get("step").num())
            .collect()
    };
    assert_eq!(steps(&["--frames", "first"]), [0.0]);
    assert_eq!(steps(&["--frames", "last"]), [300.0]);
    assert_eq!(steps(&["--frames", "200,100"]), [100.0, 200.0]);
    assert_eq!(steps(&["--frames", "all"]).len(), 301);
    let o = compare(&[&a, &b, "--frames", "100,5000"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("step 5000 (--frames) is in neither dump"),
        "{}",
        o.stderr
    );
}

#[test]
fn steps_in_one_dump_only_are_listed() {
    let dir = fresh_dir("compare-steps");
    let d = collide("collide_hooke");
    let frames = snapshots_of(&std::fs::read_to_string(&d).unwrap());
    let short = write(&dir, "first11.dump", &join(&frames[..11]));
    let o = compare(&[&d, &short]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("steps only in A: 290 (11, 12, 13"),
        "{}",
        o.stdout
    );
    let (_, j) = json(&[&d, &short]);
    assert_eq!(j.get("steps_only_in_a").arr().len(), 290);
    assert_eq!(j.get("steps_only_in_b").arr().len(), 0);
    let o = compare(&[&short, &d, "--strict"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("different steps (--strict)"),
        "{}",
        o.stderr
    );
    // no step in common
    let later = write(&dir, "later.dump", &join(&frames[200..]));
    let o = compare(&[&short, &later]);
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("no step in common"), "{}", o.stderr);
    assert!(o.stderr.contains("steps 0 to 10"), "{}", o.stderr);
    // a step written twice (two runs): first with first, second with second
    let twice = join(&[&frames[..6], &frames[5..11]].concat());
    let t = write(&dir, "twice.dump", &twice);
    let (code, j) = json(&[&t, &t]);
    assert_eq!(code, 0);
    let f = j.get("frames").arr();
    assert_eq!(f.len(), 12);
    assert_eq!(f[6].get("step").num(), 5.0);
    assert_eq!(f[6].get("occurrence").num(), 2.0);
}

#[test]
fn atoms_in_one_frame_side_only_are_listed() {
    let dir = fresh_dir("compare-atoms");
    let d = collide("collide_hooke");
    let mut frames = snapshots_of(&std::fs::read_to_string(&d).unwrap());
    // step 3 without atom 2
    assert_eq!(frames[3][1], "3");
    frames[3][3] = "1".into();
    frames[3].retain(|l| !l.starts_with("2 2 "));
    let b = write(&dir, "missing.dump", &join(&frames));
    let o = compare(&[&d, &b]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout
            .contains("step 3: atoms in one dump only: 1 only in A (ids 2); 1 compared"),
        "{}",
        o.stdout
    );
    let (_, j) = json(&[&d, &b]);
    let f = &j.get("frames").arr()[3];
    assert_eq!(f.get("atoms").num(), 1.0);
    assert_eq!(f.get("only_in_a").get("count").num(), 1.0);
    assert_eq!(f.get("only_in_a").get("ids").arr()[0].num(), 2.0);
    let o = compare(&[&d, &b, "--strict"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("different atoms at step 3 (--strict)"),
        "{}",
        o.stderr
    );
    // rows in another order still match by id
    let mut swapped = snapshots_of(&std::fs::read_to_string(&d).unwrap());
    swapped[7].swap(9, 10);
    let c = write(&dir, "swapped.dump", &join(&swapped));
    assert_eq!(compare(&[&d, &c]).code, 0);
}

#[test]
fn the_columns_option() {
    let (a, b) = (collide("collide_hooke"), collide("collide_hooke_history"));
    let (_, j) = json(&[&a, &b, "--columns", "x,vx"]);
    let names: Vec<&str> = j
        .get("columns")
        .arr()
        .iter()
        .map(|c| c.get("name").str())
        .collect();
    assert_eq!(names, ["x", "vx"]);
    let f = &j.get("frames").arr()[0];
    assert!(f.get("columns").arr()[1].get("max_value_rel").num() >= 0.0);
    assert_eq!(
        f.get("columns").arr()[0].get("max_value_rel"),
        &J::Null,
        "positions"
    );
    let o = compare(&[&a, &b, "--columns", "x,vxx"]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("column 'vxx' (--columns) is not in A"),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("dump.collide"), "{}", o.stderr);
    assert!(o.stderr.contains("did you mean 'vx'?"), "{}", o.stderr);
}

// ------------------------------------------------------------------------------------------
// bad input, help

fn bad(args: &[&str], needles: &[&str]) {
    let o = compare(args);
    assert_eq!(o.code, 2, "{args:?}\n{}\n{}", o.stdout, o.stderr);
    for n in needles {
        assert!(
            o.stderr.contains(n),
            "{args:?}: '{n}' not in:\n{}",
            o.stderr
        );
    }
}

#[test]
fn bad_input_is_exit_2_with_the_file_named() {
    let dir = fresh_dir("compare-bad");
    let d = collide("collide_hooke");
    let text = std::fs::read_to_string(&d).unwrap();
    let missing = s(&dir.join("no-such.dump"));
    bad(&[&d, &missing], &["cannot read", "no-such.dump"]);
    bad(&[&missing, &d], &["no-such.dump"]);

    // a bad number on line 10
    let mut lines: Vec<String> = text.lines().map(|l| l.to_string()).collect();
    lines[9] = lines[9].replacen(" 0.5 ", " 0.5x ", 1);
    let f = write(&dir, "badnum.dump", &(lines.join("\n") + "\n"));
    bad(
        &[&d, &f],
        &[&format!("{f}:10: not a number: '0.5x' (column vx)")],
    );
    // a missing value on line 22
    let mut lines: Vec<String> = text.lines().map(|l| l.to_string()).collect();
    lines[21] = lines[21].rsplit_once(' ').unwrap().0.to_string();
    let f = write(&dir, "short-line.dump", &(lines.join("\n") + "\n"));
    bad(
        &[&f, &d],
        &[&format!("{f}:22: 16 values on an atom line of step 1")],
    );
    // cut inside a snapshot
    let lines: Vec<&str> = text.lines().collect();
    let f = write(&dir, "cut.dump", &(lines[..32].join("\n") + "\n"));
    bad(
        &[&d, &f],
        &[&format!(
            "{f}:33: the file ends after 1 of the 2 atoms of step 2"
        )],
    );
    // a bad header
    let f = write(
        &dir,
        "header.dump",
        &text.replacen("ITEM: NUMBER OF ATOMS\n2", "ITEM: NUMBER OF ATOMS\ntwo", 1),
    );
    bad(
        &[&d, &f],
        &[&format!("{f}:4: expected the number of atoms")],
    );
    let f = write(
        &dir,
        "nobox.dump",
        &text.replacen(
            "-1.0000000000000000e+01 1.0000000000000000e+01\n",
            "-10\n",
            1,
        ),
    );
    bad(
        &[&d, &f],
        &[&format!("{f}:6: expected 2 numbers (box bounds)")],
    );
    // not a dump at all
    let f = write(&dir, "deck.in", "units si\natom_style sphere\n");
    bad(&[&d, &f], &[&format!("{f}:1: neither a dump custom file")]);
    let f = write(&dir, "empty.dump", "");
    bad(&[&f, &d], &[&format!("{f}: no snapshot in the file")]);
    let p = dir.join("binary.dump");
    std::fs::write(&p, [b'I', b'T', 0xff, 0xfe, b'\n']).unwrap();
    bad(&[&s(&p), &d], &[&s(&p), "not text"]);
    // damaged gzip
    let p = dir.join("damaged.gz");
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(text.as_bytes()).unwrap();
    let mut z = e.finish().unwrap();
    z.truncate(z.len() / 2);
    std::fs::write(&p, &z).unwrap();
    bad(&[&d, &s(&p)], &["damaged.gz"]);
    // a repeated atom id
    let mut fr = snapshots_of(&text);
    fr[2][10] = fr[2][10].replacen("2 2 ", "1 2 ", 1);
    let f = write(&dir, "dupid.dump", &join(&fr));
    bad(
        &[&d, &f],
        &[
            &format!("{f}:"),
            "atom id 1 appears twice in the snapshot of step 2",
        ],
    );
    // a folder, a pattern matching nothing, a pattern in a folder name
    bad(&[&d, &s(&dir)], &["is a folder"]);
    let nothing = s(&dir.join("dump_*.gz"));
    bad(&[&d, &nothing], &[&format!("no file matches {nothing}")]);
    bad(&[&d, "no*/dump.gz"], &["not its folder"]);
    // the command line
    bad(&[&d], &["two dumps are needed"]);
    bad(&[&d, &d, &d], &["two dumps are needed"]);
    bad(&[&d, &d, "--tol"], &["'--tol' needs a number"]);
    bad(
        &[&d, &d, "--tol", "x"],
        &["'--tol' takes a number >= 0, not 'x'"],
    );
    bad(
        &[&d, &d, "--frames", "middle"],
        &["'--frames' takes first, last, all"],
    );
    bad(
        &[&d, &d, "--jsn"],
        &["unknown option '--jsn'", "did you mean '--json'?"],
    );
}

#[test]
fn help() {
    for h in ["--help", "-h"] {
        let o = compare(&[h]);
        assert_eq!(o.code, 0);
        assert!(o.stdout.starts_with("usage: sable compare A B"));
        for w in [
            "max vrel",
            "--tol",
            "--atol",
            "--frames",
            "--strict",
            "minimum image",
            "\"worst\"",
        ] {
            assert!(o.stdout.contains(w), "{w} not in the help");
        }
    }
}
