//! Decks as users have them: French decks of 2013 with Latin-1 accents in their comments (and in
//! their data and variable files), binary files given as text, words of a megabyte, and a quick
//! look with `-stop-after` that must be possible to continue.

mod common;
use common::*;
use std::path::Path;
use std::process::{Command, Output};

fn sable(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// A deck with accented comments everywhere a comment can be (its own lines, after commands,
/// in an included file, in a data file's title and comments, in a file variable's file); the
/// same text in Latin-1 (with Windows-1252's oe ligature and em dash: the encodings of French
/// text before UTF-8) and in UTF-8. One bead thrown down onto another, which it bounces off.
fn twin(dir: &Path, latin1: bool) {
    let enc = |s: &str| -> Vec<u8> {
        if latin1 {
            s.chars()
                .map(|c| match c {
                    '\u{153}' => 0x9C,
                    '\u{2014}' => 0x97,
                    c => u8::try_from(c as u32).unwrap(),
                })
                .collect()
        } else {
            s.as_bytes().to_vec()
        }
    };
    let deck = "# Dépôt de deux billes : la première est lancée sur la seconde (éèàçôù)\n\
                units si   # unités SI\n\
                atom_style sphere\n\
                boundary f f f\n\
                read_data billes.data   # données : deux billes\n\
                include reglages.in   # réglages communs\n\
                variable h file hauteurs.txt   # hauteur de départ\n\
                velocity all set 0 0 0\n\
                set atom 1 z ${h} vz -2   # la première, plus haut, lancée vers le bas\n\
                fix 1 all nve/sphere\n\
                thermo_style custom step ke   # énergie cinétique\n\
                thermo_modify format float %.15g\n\
                thermo 100\n\
                dump d all custom 200 billes.dump id x y z vx vy vz\n\
                dump_modify d sort id format float %.17g\n\
                run 1000   # choc et rebond\n";
    let settings = "# réglages communs (contact de Hooke amorti)\n\
                    pair_style gran/hooke 2000 NULL 10 NULL 0.5 0   # raideur élevée\n\
                    pair_coeff * *\n\
                    timestep 0.0005   # pas de temps\n";
    let data = "Deux billes de verre \u{2014} fichier écrit à la main (c\u{153}ur du tas)\n\n\
                2 atoms   # deux atomes\n1 atom types\n\n\
                -5 5 xlo xhi\n-5 5 ylo yhi\n-1 10 zlo zhi   # hauteur\n\n\
                Atoms # sphere\n\n\
                1 1 1.0 2.5 0 0 3   # première\n\
                2 1 1.0 2.5 0.1 0 1.5   # deuxième\n";
    let heights = "# hauteurs (première bille)\n2.7 # départ\n";
    std::fs::write(dir.join("in.billes"), enc(deck)).unwrap();
    std::fs::write(dir.join("billes.data"), enc(data)).unwrap();
    std::fs::write(dir.join("reglages.in"), enc(settings)).unwrap();
    std::fs::write(dir.join("hauteurs.txt"), enc(heights)).unwrap();
}

/// A Latin-1 commented deck runs as its UTF-8 twin: the same thermo lines, the same dump bytes,
/// and the same log (its echo shows the comments as their author wrote them).
#[test]
fn a_latin1_commented_deck_runs_as_its_utf8_twin() {
    let mut logs = Vec::new();
    let mut dumps = Vec::new();
    for latin1 in [false, true] {
        let dir = fresh_dir(if latin1 { "twin-latin1" } else { "twin-utf8" });
        twin(&dir, latin1);
        // the Latin-1 deck is not UTF-8 (what made sable refuse it whole before)
        let bytes = std::fs::read(dir.join("in.billes")).unwrap();
        assert_eq!(String::from_utf8(bytes).is_err(), latin1);
        let o = sable(&dir, &["-in", "in.billes"]);
        assert!(
            o.status.success(),
            "latin1 {latin1}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
        // the bead fell and bounced: kinetic energy changed
        assert!(log.contains("\n      1000 "), "{log}");
        logs.push(
            log.lines()
                .filter(|l| !l.contains("time") && !l.contains('%') && !l.contains('|'))
                .map(str::to_string)
                .collect::<Vec<_>>(),
        );
        dumps.push(std::fs::read(dir.join("billes.dump")).unwrap());
    }
    assert!(logs[0].iter().any(|l| l.contains("# Dépôt de deux billes")));
    assert_eq!(logs[0], logs[1]);
    assert!(dumps[0].len() > 1000);
    assert!(dumps[0] == dumps[1], "the dumps differ");
}

/// A binary file given as a deck, an included file or a data file: an error naming the file
/// and its first line holding a byte that is not text, not "stream did not contain valid UTF-8".
#[test]
fn a_binary_file_is_refused_at_its_first_bad_line() {
    let dir = fresh_dir("binary-input");
    // a gzip stream (what a dump.gz holds) after two lines of text
    let mut gz = b"line one\nline two\n".to_vec();
    gz.extend_from_slice(&[
        0x1f, 0x8b, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x03, b'\n',
    ]);
    std::fs::write(dir.join("frames.gz"), &gz).unwrap();
    let o = sable(&dir, &["-in", "frames.gz", "-log", "none"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("ERROR: frames.gz:3: this is not a text file: it holds 6 NUL bytes"),
        "{e}"
    );
    std::fs::write(
        dir.join("in.data"),
        "units si\natom_style sphere\nread_data frames.gz\n",
    )
    .unwrap();
    let o = sable(&dir, &["-in", "in.data", "-log", "none"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("ERROR: in.data:3: read_data: frames.gz:3: this is not a text file"),
        "{e}"
    );
    // from standard input too
    let mut c = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-log", "none"])
        .current_dir(&dir)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    c.stdin.take().unwrap().write_all(&gz).unwrap();
    let o = c.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("ERROR: <stdin>:3: this is not a text file"),
        "{e}"
    );
}

/// A word of a megabyte (a line pasted by mistake) in any place: the error shows its first 60
/// characters and its length, and comes at once (the did-you-mean search skips it).
#[test]
fn a_megabyte_word_is_cut_in_errors() {
    let dir = fresh_dir("huge-word");
    let w = "x".repeat(1_000_000);
    let boxed = "units si\natom_style sphere\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n";
    for (name, deck) in [
        ("command", format!("{w} 1\n")),
        ("keyword", format!("units {w}\n")),
        ("style", format!("{boxed}fix 1 all {w}\n")),
        ("formula", format!("variable a equal {w}\nprint $a\n")),
        ("function", format!("variable a equal {w}(1)\nprint $a\n")),
        (
            "region",
            format!("{boxed}region {w} block 0 1 0 1 0 1\nregion r2 intersect 2 {w}y {w}\n"),
        ),
        ("variable", format!("print ${{{w}}}\n")),
        ("label", format!("jump SELF {w}\n")),
    ] {
        std::fs::write(dir.join("in.huge"), &deck).unwrap();
        let o = sable(&dir, &["-in", "in.huge", "-log", "none", "-echo", "none"]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(1),
            "{name}: {}",
            &e[..e.len().min(500)]
        );
        assert!(
            e.len() < 2000 && e.contains("characters)"),
            "{name}: {} bytes: {}",
            e.len(),
            &e[..e.len().min(500)]
        );
        // the word's first 60 characters (after a quote or `${`, which count)
        assert!(e.contains(&format!("{}...", "x".repeat(57))), "{name}: {e}");
    }
}

/// `-stop-after N` writes a restart file where it cut the run, and says so: continued from it
/// in a new process, the run ends as the deck with its run split at that step (bit for bit).
#[test]
fn stop_after_leaves_a_restart_file_to_continue_from() {
    let dir = fresh_dir("stop-after");
    for f in ["walls.in", "pile.in"] {
        std::fs::copy(root().join("tests/decks/restart").join(f), dir.join(f)).unwrap();
    }
    let o = sable(&dir, &["-in", "pile.in", "-log", "none"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dump = "write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz \
                modify sort id format float %.17g\n";
    let deck =
        |runs: &str, from: &str| format!("read_restart {from}\ninclude walls.in\n{runs}{dump}");
    std::fs::write(dir.join("in.long"), deck("run 6000\n", "pile.restart")).unwrap();
    std::fs::write(
        dir.join("in.split"),
        deck("run 3000\nrun 3000\n", "pile.restart"),
    )
    .unwrap();
    // pile.in ends at step 3000: the quick look stops at 6000
    let o = sable(
        &dir,
        &["-in", "in.long", "-log", "none", "-stop-after", "3000"],
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = "sable-stop-after.6000.restart";
    assert!(
        out.contains(&format!(
            "the run stopped at step 6000, 3000 steps before its end; restart file {file}"
        )),
        "{out}"
    );
    assert!(dir.join(file).is_file());
    std::fs::write(dir.join("in.more"), deck("run 3000\n", file)).unwrap();
    let o = sable(&dir, &["-in", "in.more", "-log", "none"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let continued = std::fs::read(dir.join("final.dump")).unwrap();
    let o = sable(&dir, &["-in", "in.split", "-log", "none"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let split = std::fs::read(dir.join("final.dump")).unwrap();
    assert!(continued.len() > 5000);
    assert!(
        continued == split,
        "the continued run differs from the split run"
    );
}

/// A command-line argument that is not UTF-8 (a Latin-1 `-var` value typed in a Latin-1
/// terminal): a usage error naming it, not a panic.
#[test]
fn a_latin1_command_line_argument_is_a_usage_error() {
    use std::os::unix::ffi::OsStrExt;
    let dir = fresh_dir("latin1-arg");
    std::fs::write(dir.join("in.print"), "print ${x}\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.print", "-var", "x"])
        .arg(std::ffi::OsStr::from_bytes(b"caf\xe9"))
        .current_dir(&dir)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("ERROR: command-line argument 5 ('caf\u{FFFD}') is not UTF-8 text"),
        "{e}"
    );
}
