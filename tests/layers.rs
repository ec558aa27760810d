//! The direction of the imports (docs/architecture.md): `scripts/layers.py --baseline` measures
//! the file-level import graph against the layer map (scripts/layers.txt) and fails when a
//! number of the ratchet grows (imports running up the layers, the largest import circle, the
//! files in circles, files in no layer) beyond scripts/layers-baseline.json. The three crates of
//! the workspace below the styles (crates/sable-core, crates/sable-engine, crates/sable-analysis)
//! are enforced by the compiler; this test holds the rest from getting worse.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `python3 scripts/layers.py --baseline ... --root ROOT`: its status and its output; None when
/// python3 is missing outside CI (under CI=true that fails the test).
fn layers(repo: &Path) -> Option<(bool, String)> {
    let out = Command::new("python3")
        .arg(root().join("scripts/layers.py"))
        .args(["--root"])
        .arg(repo)
        .args(["--layers"])
        .arg(root().join("scripts/layers.txt"))
        .args(["--baseline"])
        .arg(root().join("scripts/layers-baseline.json"))
        .output();
    match out {
        Ok(o) => Some((
            o.status.success(),
            format!(
                "{}{}",
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            ),
        )),
        Err(e) => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "python3 is needed for scripts/layers.py: {e}"
            );
            eprintln!("skipped: python3 not found ({e})");
            None
        }
    }
}

fn last_lines(s: &str) -> String {
    let v: Vec<&str> = s.lines().collect();
    v[v.len().saturating_sub(30)..].join("\n")
}

#[test]
fn no_import_runs_up_beyond_the_baseline() {
    let Some((ok, out)) = layers(&root()) else {
        return;
    };
    assert!(
        ok,
        "scripts/layers.py --baseline failed:\n{}",
        last_lines(&out)
    );
}

/// The same check on a copy of the sources where a pair style imports the deck's `Sim`: one
/// more upward import, which the check must refuse. (In the crates the compiler refuses it.)
#[test]
fn an_upward_import_is_refused() {
    let tmp = std::env::temp_dir().join(format!("sable-layers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    for dir in ["src", "crates"] {
        copy_tree(&root().join(dir), &tmp.join(dir));
    }
    let f = tmp.join("src/pair/gran_hooke.rs");
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, format!("use crate::sim::Sim;\n{text}")).unwrap();
    let r = layers(&tmp);
    let _ = std::fs::remove_dir_all(&tmp);
    let Some((ok, out)) = r else {
        return;
    };
    assert!(
        !ok,
        "an import of src/sim.rs from src/pair/gran_hooke.rs passed:\n{}",
        last_lines(&out)
    );
    assert!(
        out.contains("src/pair/gran_hooke.rs -> src/sim.rs"),
        "{}",
        last_lines(&out)
    );
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            copy_tree(&p, &to.join(e.file_name()));
        } else if p.extension().is_some_and(|x| x == "rs" || x == "toml") {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}
