//! Every deck in `tests/bad/` is wrong in one place. The line right under the faulty line starts
//! with `#^ ` and holds a piece of the expected message (a trailing `&`, which a deck testing
//! continuation at the end of the file needs, is not part of it). Each deck is run through the
//! `sable` binary in a fresh folder, with the other files of tests/bad it names (data files,
//! included files); the run must fail without
//! a panic and report `ERROR:`, `DECK:LINE:` of the faulty line and the expected text.
//! `sable check` must refuse each deck with the same error line as the run (check and run share
//! their validation: src/run/verlet.rs `start`), and write no file.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Expect {
    line: usize,
    text: String,
}

fn expectation(deck: &str) -> Result<Expect, String> {
    let marks: Vec<(usize, &str)> = deck
        .lines()
        .enumerate()
        .filter_map(|(i, l)| l.strip_prefix("#^").map(|t| (i + 1, t)))
        .collect();
    match marks.as_slice() {
        [(n, t)] if *n > 1 => {
            let t = t.trim();
            let t = t.strip_suffix('&').unwrap_or(t).trim_end();
            if t.is_empty() {
                return Err("the #^ line holds no expected text".into());
            }
            Ok(Expect {
                line: n - 1,
                text: t.to_string(),
            })
        }
        [] => Err("no #^ line".into()),
        _ => Err("exactly one #^ line, not on the first line, is expected".into()),
    }
}

/// The files of `dir` that the deck names (data files, included files), other than decks.
fn data_files(deck: &str, dir: &Path) -> Vec<PathBuf> {
    deck.split_whitespace()
        .filter(|w| !w.ends_with(".in") && !w.contains('/'))
        .map(|w| dir.join(w))
        .filter(|p| p.is_file())
        .collect()
}

/// `sable check DECK` in `dir`: its output, and whether it wrote, changed or removed a file.
struct Check {
    out: std::process::Output,
    files_changed: bool,
}

fn listing(dir: &Path) -> Vec<(PathBuf, u64)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.path(), e.metadata().map_or(0, |m| m.len()))
        })
        .collect();
    v.sort();
    v
}

fn check(dir: &Path, name: &str) -> Check {
    let before = listing(dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["check", name])
        .current_dir(dir)
        .output()
        .expect("run sable check");
    Check {
        out,
        files_changed: listing(dir) != before,
    }
}

/// Why `sable check` does not agree with the run's error, if it does not.
fn check_disagrees(c: &Check, run_stderr: &str) -> Option<String> {
    let err = String::from_utf8_lossy(&c.out.stderr);
    let first_error = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("ERROR:"))
            .map(str::to_string)
    };
    if c.files_changed {
        return Some("sable check changed the folder's files".into());
    }
    if c.out.status.code() != Some(1) || first_error(&err) != first_error(run_stderr) {
        return Some(format!(
            "sable check says otherwise (exit {:?}): {}",
            c.out.status.code(),
            err.trim_end()
        ));
    }
    None
}

#[test]
fn every_bad_deck_fails_with_its_message_at_its_line() {
    let bad = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let mut decks: Vec<PathBuf> = std::fs::read_dir(&bad)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "in"))
        .collect();
    decks.sort();
    assert!(decks.len() >= 40, "only {} bad decks", decks.len());
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad-decks");
    let mut failures = Vec::new();
    for deck in &decks {
        let name = deck.file_name().unwrap().to_string_lossy().to_string();
        // bytes: some decks hold Latin-1 or binary bytes on purpose
        let text = String::from_utf8_lossy(&std::fs::read(deck).unwrap()).to_string();
        let exp = match expectation(&text) {
            Ok(e) => e,
            Err(m) => {
                failures.push(format!("{name}: {m}"));
                continue;
            }
        };
        let dir = root.join(name.trim_end_matches(".in"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::copy(deck, dir.join(&name)).unwrap();
        for f in data_files(&text, &bad) {
            std::fs::copy(&f, dir.join(f.file_name().unwrap())).unwrap();
        }
        let chk = check(&dir, &name);
        let out = Command::new(env!("CARGO_BIN_EXE_sable"))
            .args(["-in", &name, "-log", "none"])
            .current_dir(&dir)
            .output()
            .expect("run sable");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let at = format!("{name}:{}:", exp.line);
        let mut wrong = Vec::new();
        match out.status.code() {
            Some(0) => wrong.push("exit code 0".to_string()),
            Some(101) => wrong.push("exit code 101 (a panic)".to_string()),
            None => wrong.push("killed by a signal".to_string()),
            Some(_) => {}
        }
        if !stderr.contains("ERROR:") {
            wrong.push("no 'ERROR:'".into());
        }
        if !stderr.contains(&at) {
            wrong.push(format!("no '{at}'"));
        }
        if !stderr.contains(&exp.text) {
            wrong.push(format!("no '{}'", exp.text));
        }
        // `sable check` of the same deck, run first: the same first error line, no file written
        if let Some(w) = check_disagrees(&chk, &stderr) {
            wrong.push(w);
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "{name}: {}\n    stderr: {}",
                wrong.join(", "),
                stderr.trim_end().replace('\n', "\n            ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad decks failed:\n{}",
        failures.len(),
        decks.len(),
        failures.join("\n")
    );
}
