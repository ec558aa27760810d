//! Reading LAMMPS `dump custom` files (text or gzip, one or many snapshots), for comparisons and
//! analysis. Atoms are keyed by id so that dumps in any row order compare.

use crate::error::{Diag, Result};
use std::collections::BTreeMap;
use std::io::Read;

#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub step: i64,
    pub boundary: String,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub columns: Vec<String>,
    /// rows as read, in file order
    pub rows: Vec<Vec<f64>>,
}

impl Frame {
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
    /// rows by atom id (needs an `id` column)
    pub fn by_id(&self) -> Result<BTreeMap<i64, &Vec<f64>>> {
        let k = self
            .col("id")
            .ok_or_else(|| Diag::new("the dump has no id column"))?;
        Ok(self.rows.iter().map(|r| (r[k] as i64, r)).collect())
    }
}

/// Read the whole text of a file, gunzipping `.gz` (also multi-member gzip).
pub fn read_text(path: &str) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Diag::new(format!("cannot read {path}: {e}")))?;
    if path.ends_with(".gz") {
        let mut s = String::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_string(&mut s)
            .map_err(|e| Diag::new(format!("cannot gunzip {path}: {e}")))?;
        Ok(s)
    } else {
        String::from_utf8(bytes).map_err(|_| Diag::new(format!("{path} is not text")))
    }
}

/// All snapshots of a `dump custom` file.
pub fn read_custom(path: &str) -> Result<Vec<Frame>> {
    let text = read_text(path)?;
    let lines: Vec<&str> = text.lines().collect();
    let bad = |i: usize, m: &str| Diag::new(format!("{path}:{}: {m}", i + 1));
    let mut frames = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim().is_empty() {
            i += 1;
            continue;
        }
        if lines[i] != "ITEM: TIMESTEP" {
            return Err(bad(i, "expected 'ITEM: TIMESTEP'"));
        }
        let step = lines
            .get(i + 1)
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| bad(i + 1, "expected the step"))?;
        let n: usize = lines
            .get(i + 3)
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| bad(i + 3, "expected the atom count"))?;
        let bb = lines
            .get(i + 4)
            .ok_or_else(|| bad(i + 4, "expected BOX BOUNDS"))?;
        let boundary = bb
            .strip_prefix("ITEM: BOX BOUNDS")
            .ok_or_else(|| bad(i + 4, "expected BOX BOUNDS"))?
            .trim()
            .to_string();
        let mut lo = [0.0; 3];
        let mut hi = [0.0; 3];
        for d in 0..3 {
            let w: Vec<f64> = lines
                .get(i + 5 + d)
                .ok_or_else(|| bad(i + 5 + d, "expected box bounds"))?
                .split_whitespace()
                .map(|x| x.parse().map_err(|_| bad(i + 5 + d, "bad box bound")))
                .collect::<Result<_>>()?;
            lo[d] = w[0];
            hi[d] = w[1];
        }
        let head = lines
            .get(i + 8)
            .ok_or_else(|| bad(i + 8, "expected ITEM: ATOMS"))?;
        let columns: Vec<String> = head
            .strip_prefix("ITEM: ATOMS")
            .ok_or_else(|| bad(i + 8, "expected ITEM: ATOMS"))?
            .split_whitespace()
            .map(|s| s.to_string())
            .collect();
        let mut rows = Vec::with_capacity(n);
        for k in 0..n {
            let l = lines
                .get(i + 9 + k)
                .ok_or_else(|| bad(i + 9 + k, "the snapshot ends early"))?;
            let r: Vec<f64> = l
                .split_whitespace()
                .map(|x| {
                    x.parse()
                        .map_err(|_| bad(i + 9 + k, &format!("not a number: '{x}'")))
                })
                .collect::<Result<_>>()?;
            if r.len() != columns.len() {
                return Err(bad(i + 9 + k, "wrong number of columns"));
            }
            rows.push(r);
        }
        frames.push(Frame {
            step,
            boundary,
            lo,
            hi,
            columns,
            rows,
        });
        i += 9 + n;
    }
    Ok(frames)
}

/// Thermo tables of a LAMMPS (or sable) log: for each run, the header words and rows.
pub fn read_thermo(log: &str) -> Vec<(Vec<String>, Vec<Vec<f64>>)> {
    let mut out = Vec::new();
    let mut cur: Option<(Vec<String>, Vec<Vec<f64>>)> = None;
    for l in log.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"Step") {
            if let Some(c) = cur.take() {
                out.push(c);
            }
            cur = Some((w.iter().map(|s| s.to_string()).collect(), Vec::new()));
            continue;
        }
        if let Some((h, rows)) = &mut cur {
            if l.starts_with("Loop time") {
                out.push(cur.take().unwrap());
                continue;
            }
            let v: Vec<f64> = w.iter().filter_map(|x| x.parse().ok()).collect();
            if v.len() == h.len() && w.len() == h.len() {
                rows.push(v);
            }
        }
    }
    if let Some(c) = cur {
        out.push(c);
    }
    out
}
