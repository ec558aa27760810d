//! File patterns: the files a dump argument with `*` in its file name stands for, in the order
//! of the number the `*` stands for (as LAMMPS numbers `dump ... dump_*.gz`), for `sable compare`
//! (src/tools/compare.rs) and `sable analyze` (crates/sable-analysis/src/frames.rs).

use crate::error::{Diag, Result};

/// The files an argument stands for, in step order.
pub fn resolve(arg: &str) -> Result<Vec<String>> {
    if !arg.contains('*') || std::path::Path::new(arg).is_file() {
        return Ok(vec![arg.to_string()]);
    }
    let (dir, name) = match arg.rfind('/') {
        Some(i) => (&arg[..i + 1], &arg[i + 1..]),
        None => ("", arg),
    };
    if dir.contains('*') {
        return Err(Diag::new(format!(
            "{arg}: only the file name of a pattern may hold '*', not its folder"
        )));
    }
    let folder = if dir.is_empty() { "." } else { dir };
    let entries = std::fs::read_dir(folder).map_err(|e| {
        Diag::new(format!(
            "cannot read the folder '{folder}' of the pattern {arg}: {e}"
        ))
    })?;
    let mut found: Vec<(Option<i64>, String)> = Vec::new();
    for e in entries.flatten() {
        let Ok(file) = e.file_name().into_string() else {
            continue;
        };
        let Some(star) = glob(name, &file) else {
            continue;
        };
        let path = format!("{dir}{file}");
        if std::path::Path::new(&path).is_file() {
            found.push((star.parse().ok(), path));
        }
    }
    if found.is_empty() {
        return Err(Diag::new(format!("no file matches {arg}")));
    }
    // numbered files by their number, then the others by name
    found.sort_by(|x, y| match (x.0, y.0) {
        (Some(a), Some(b)) => a.cmp(&b).then_with(|| x.1.cmp(&y.1)),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => x.1.cmp(&y.1),
    });
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// Does `name` match the pattern (each '*' any text)? Returns the text of the first '*'.
fn glob(pattern: &str, name: &str) -> Option<String> {
    let parts: Vec<&str> = pattern.split('*').collect();
    let first = parts[0];
    let last = parts[parts.len() - 1];
    if name.len() < first.len() + last.len() || !name.starts_with(first) || !name.ends_with(last) {
        return None;
    }
    let inner = &name[first.len()..name.len() - last.len()];
    // the middle parts, leftmost first
    let mut pos = 0;
    let mut star_end = inner.len();
    for (k, p) in parts[1..parts.len() - 1].iter().enumerate() {
        let at = inner[pos..].find(p)? + pos;
        if k == 0 {
            star_end = at;
        }
        pos = at + p.len();
    }
    Some(inner[..star_end].to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_matches_and_captures_the_star() {
        assert_eq!(glob("dump_*.gz", "dump_100.gz").as_deref(), Some("100"));
        assert_eq!(glob("dump_*.gz", "dump_.gz").as_deref(), Some(""));
        assert_eq!(glob("dump_*.gz", "dump_1.txt"), None);
        assert_eq!(glob("a*b*c", "aXXbYYc").as_deref(), Some("XX"));
        assert_eq!(glob("*", "x").as_deref(), Some("x"));
        assert_eq!(glob("ab*ba", "aba"), None);
    }
}
