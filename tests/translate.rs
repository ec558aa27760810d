//! `sable translate` (issue 4, point 1): 2013 decks written in LAMMPS 2025 syntax.
//!
//! (a) each legacy form of docs/commands.md's table gives the exact 2025 text, which is also the
//!     text of the one-line note sable prints when it runs the 2013 line;
//! (b) comments, continuations and untouched lines are copied byte for byte;
//! (c) a 2025 deck is left as it is (and a translation translated again too);
//! (d) every deck of reference/decks/, tests/decks/ (with tests/decks/restart/) and tests/live/,
//!     translated and shortened to `run 10`, runs on real LAMMPS 22 Jul 2025 with exit status 0
//!     and no ERROR. A deck that reads a restart file gets one made by LAMMPS first: a tiny deck
//!     (atom_style sphere, `newton off`, three beads; `tiny_restart_deck`) writes a LAMMPS restart
//!     under the name the deck reads (`depart_10mil`, `pile.restart`, `half.6000`), since the
//!     restart files of the decks that write them appear only after their full length and
//!     sable's own restart files are not LAMMPS's format. The folders the deck writes into
//!     (`./dump`, `./initialisation`: the translation lists them) are made first, as LAMMPS
//!     needs. `tests/live/lost.in` is a template: its `POLICY` is replaced by `warn` and by
//!     `ignore` (`error` stops LAMMPS with an ERROR by design). LAMMPS is installed by
//!     scripts/install-lammps.sh; without it (d) skips, except under CI=true, where it fails.

mod common;
use common::*;
use sable::tools::translate::{translate_text, Translation};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The box and the pair style the legacy lines below need to run on sable.
fn prelude(pair: &str) -> String {
    format!(
        "units si
atom_style sphere
boundary p p fm
newton off
region reg block -10 10 -10 10 -0.5 200 units box
create_box 1 reg
pair_style {pair}
pair_coeff * *
region slab block -9 9 -9 9 150 199 units box
"
    )
}

const HOOKE_HISTORY: &str = "gran/hooke/history 5200 NULL 5.2 NULL 0.5 0";

fn tr(deck: &str) -> Translation {
    translate_text("t.in", deck).unwrap_or_else(|e| panic!("{e}\n{deck}"))
}

/// The captured screen output of sable running `deck`, which must succeed.
fn sable_output(deck: &str) -> String {
    let (sim, r) = sable::run_deck_text("t.in", deck);
    let out = sim.out.capture.clone().unwrap_or_default();
    if let Err(e) = r {
        panic!("sable failed: {e}\n{out}\n{deck}");
    }
    out
}

/// Translate `line` after `prelude`: it must be the only change, its 2025 text `expected`, and
/// sable's note for the 2013 line must name the same text; sable must run the 2025 line too.
fn check_form(prelude: &str, line: &str, expected: &str) -> Translation {
    check_form_with(prelude, line, expected, true)
}

fn check_form_with(prelude: &str, line: &str, expected: &str, sable_runs_it: bool) -> Translation {
    let deck = format!("{prelude}{line}\n");
    let t = tr(&deck);
    assert_eq!(t.changes.len(), 1, "{:?}", t.changes);
    let c = &t.changes[0];
    assert_eq!(c.line, prelude.lines().count() + 1);
    assert_eq!(c.old, line.split_whitespace().collect::<Vec<_>>().join(" "));
    assert_eq!(c.new, expected);
    assert_eq!(
        t.text,
        format!("{prelude}# sable translate: was '{}'\n{expected}\n", c.old)
    );
    let out = sable_output(&deck);
    let note = format!("means '{expected}' in LAMMPS 2025");
    assert!(
        out.lines()
            .any(|l| l.starts_with("sable: legacy") && l.contains(&note)),
        "no note {note:?} in sable's output:\n{out}"
    );
    if sable_runs_it {
        // the 2025 line runs on sable too, with no legacy note
        let out = sable_output(&t.text);
        assert!(!out.contains("sable: legacy"), "{out}");
    }
    t
}

// ---------------------------------------------------------------------------------------------
// (a) the legacy forms

#[test]
fn communicate_becomes_comm_modify() {
    let p = prelude(HOOKE_HISTORY);
    check_form(
        &p,
        "communicate single vel yes",
        "comm_modify mode single vel yes",
    );
    check_form(&p, "communicate     multi", "comm_modify mode multi");
}

#[test]
fn wall_gran_2013_under_hooke_history_is_the_granular_form() {
    let t = check_form(
        &prelude(HOOKE_HISTORY),
        "fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0",
        "fix zlower all wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0",
    );
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    // dampflag 1 with gamma_t NULL: gamma_t = gamma_n / 2, so the ratio 0.5; the wiggle follows
    let t = check_form(
        &prelude("gran/hooke/history 2000 NULL 50 NULL 0.5 1"),
        "fix w all wall/gran 2000 NULL 50 NULL 0.5 1 zplane 0 NULL wiggle z 1 6.3",
        "fix w all wall/gran granular hooke 2000 50 tangential linear_history 571.4285714285714 0.5 0.5 damping mass_velocity zplane 0 NULL wiggle z 1 6.3",
    );
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
}

#[test]
fn wall_gran_2013_under_hooke_is_linear_nohistory() {
    let t = check_form(
        &prelude("gran/hooke 5200 NULL 5.2 NULL 0.5 0"),
        "fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0",
        "fix zlower all wall/gran granular hooke 5200 5.2 tangential linear_nohistory 0 0.5 damping mass_velocity zplane 0.0 2000.0",
    );
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
}

#[test]
fn wall_gran_2013_under_hertz_history_is_the_nearest_form_with_a_warning() {
    // (sable itself does not run the `mindlin` line yet: "sable does not support mindlin
    // tangential models yet"; LAMMPS 2025 runs it)
    let p = prelude("gran/hertz/history 5200 NULL 5.2 NULL 0.5 0");
    let t = check_form_with(
        &p,
        "fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0",
        "fix zlower all wall/gran granular hertz 5200 5.2 tangential mindlin 1485.7142857142858 0 0.5 damping viscoelastic zplane 0.0 2000.0",
        false,
    );
    let line = p.lines().count() + 1;
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    let w = &t.warnings[0];
    assert!(w.starts_with(&format!("t.in:{line}: ")), "{w}");
    assert!(
        w.contains("does not reproduce the 2013 physics exactly"),
        "{w}"
    );
    assert!(w.contains("gran/hertz/history"), "{w}");
}

#[test]
fn wall_gran_2013_inexact_cases_warn() {
    // gamma_n = 0 with gamma_t > 0: the 2025 ratio form has no tangential damping
    let t = tr(&format!(
        "{}fix w all wall/gran 5200 NULL 0 3 0.5 1 zplane 0 NULL\n",
        prelude("gran/hooke/history 5200 NULL 0 3 0.5 1")
    ));
    assert_eq!(t.changes.len(), 1);
    assert!(
        t.warnings.iter().any(|w| w.contains("gamma_n = 0")),
        "{:?}",
        t.warnings
    );
    // limit_damping on the pair style applies to a 2013 wall in sable, not in the 2025 line
    let t = tr(&format!(
        "{}fix w all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0 NULL\n",
        prelude("gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 limit_damping")
    ));
    assert!(
        t.warnings.iter().any(|w| w.contains("limit_damping")),
        "{:?}",
        t.warnings
    );
}

#[test]
fn the_pair_style_before_the_wall_decides_its_model() {
    let deck = format!(
        "{}fix a all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 NULL
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0
fix b all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane NULL 100
",
        prelude("gran/hooke 5200 NULL 5.2 NULL 0.5 0")
    );
    let t = tr(&deck);
    let a = "fix a all wall/gran granular hooke 5200 5.2 tangential linear_nohistory 0 0.5 damping mass_velocity zplane 0.0 NULL";
    let b = "fix b all wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane NULL 100";
    let new: Vec<&str> = t.changes.iter().map(|c| c.new.as_str()).collect();
    assert_eq!(new, [a, b]);
    // the same as sable's engine says
    let out = sable_output(&deck);
    for m in [a, b] {
        assert!(out.contains(&format!("means '{m}'")), "{out}");
    }
}

#[test]
fn the_pair_style_of_an_included_file_decides_too() {
    let dir = fresh_dir("translate-include");
    std::fs::write(
        dir.join("pair.in"),
        "pair_style gran/hooke 5200 NULL 5.2 NULL 0.5 0\npair_coeff * *\n",
    )
    .unwrap();
    let deck = "units si\natom_style sphere\nregion reg block -1 1 -1 1 0 2 units box\ncreate_box 1 reg\ninclude pair.in\nfix w all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0 NULL\n";
    let name = dir.join("in.deck");
    std::fs::write(&name, deck).unwrap();
    let t = translate_text(name.to_str().unwrap(), deck).unwrap();
    assert_eq!(t.includes, ["pair.in"]);
    assert!(
        t.warnings
            .iter()
            .any(|w| w.contains(":5: the included file 'pair.in' is not translated")),
        "{:?}",
        t.warnings
    );
    assert_eq!(t.changes.len(), 1);
    assert!(
        t.changes[0].new.contains("linear_nohistory"),
        "{:?}",
        t.changes
    );
}

#[test]
fn pour_diam_lo_hi_becomes_one_or_range() {
    let p = prelude(HOOKE_HISTORY);
    let t = check_form(
        &p,
        "fix insert all pour 10000 1 300719 diam 1 1 vol 0.3 100 dens 1 1 region slab",
        "fix insert all pour 10000 1 300719 diam one 1 vol 0.3 100 dens 1 1 region slab",
    );
    // the random stream is LAMMPS 2025's, not 2013's: said once, naming the line
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    assert!(t.warnings[0].starts_with(&format!("t.in:{}: ", p.lines().count() + 1)));
    check_form(
        &p,
        "fix ins all pour 500 1 4767548 diam 0.8 1.2 vol 0.3 100 dens 0.9 1.1 region slab",
        "fix ins all pour 500 1 4767548 diam range 0.8 1.2 vol 0.3 100 dens 0.9 1.1 region slab",
    );
}

#[test]
fn compute_modify_dynamic_becomes_dynamic_dof() {
    check_form(
        &prelude(HOOKE_HISTORY),
        "compute_modify thermo_temp dynamic yes",
        "compute_modify thermo_temp dynamic/dof yes",
    );
}

#[test]
fn compute_modify_extra_becomes_extra_dof() {
    // 2013 `extra` (LAMMPS 2025: "does not support compute_modify extra"); sable accepts it
    // without a note, so only the translation is checked, and that both forms run on sable
    let deck = format!(
        "{}compute_modify thermo_temp extra 2 dynamic no\n",
        prelude(HOOKE_HISTORY)
    );
    let t = tr(&deck);
    assert_eq!(t.changes.len(), 1);
    assert_eq!(
        t.changes[0].new,
        "compute_modify thermo_temp extra/dof 2 dynamic/dof no"
    );
    sable_output(&deck);
    sable_output(&t.text);
}

#[test]
fn stress_atom_without_temperature_gets_null() {
    check_form(
        &prelude(HOOKE_HISTORY),
        "compute spa all stress/atom virial",
        "compute spa all stress/atom NULL virial",
    );
    check_form(
        &prelude(HOOKE_HISTORY),
        "compute s all stress/atom ke pair",
        "compute s all stress/atom NULL ke pair",
    );
    // 2013 `stress/atom` alone (every term) is `stress/atom NULL` in 2025; sable reads only the
    // latter
    let t = tr(&format!(
        "{}compute s all stress/atom\n",
        prelude(HOOKE_HISTORY)
    ));
    assert_eq!(t.changes[0].new, "compute s all stress/atom NULL");
    sable_output(&t.text);
}

#[test]
fn delete_atoms_porosity_becomes_random_fraction() {
    let p = format!(
        "{}lattice sc 2.0\ncreate_atoms 1 box\nregion ball sphere 0 0 20 6 units box\n",
        prelude(HOOKE_HISTORY)
    );
    check_form(
        &p,
        "delete_atoms porosity ball 0.4 8081",
        "delete_atoms random fraction 0.4 no all ball 8081",
    );
    check_form(
        &p,
        "delete_atoms porosity ball 0.4 8081 compress no",
        "delete_atoms random fraction 0.4 no all ball 8081 compress no",
    );
}

#[test]
fn every_form_of_the_table_is_covered() {
    // the 2013 forms named in the first column of docs/commands.md's legacy table
    let doc = std::fs::read_to_string(root().join("docs/commands.md")).unwrap();
    let section = doc.split("## Legacy (2013) forms").nth(1).unwrap();
    let table: Vec<&str> = section
        .split("\n## ")
        .next()
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("| `"))
        .collect();
    let starts = [
        "| `communicate",
        "| `fix ID g wall/gran",
        "| `fix ID g pour",
        "| `compute_modify",
        "| `compute ID g stress/atom",
        "| `delete_atoms porosity",
    ];
    assert_eq!(table.len(), starts.len(), "{table:#?}");
    for (row, s) in table.iter().zip(starts) {
        assert!(row.starts_with(s), "{row} (tests above cover {s})");
    }
}

// ---------------------------------------------------------------------------------------------
// the layout of rewritten lines, variables, errors

#[test]
fn a_rewritten_line_keeps_its_comment_indent_and_continuation_lines() {
    let deck = format!(
        "{}  fix   zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 &\r\n      zplane 0.0 2000.0 &\r\n   wiggle z 1 6.3   # the floor\r\ncommunicate single vel yes   # ghosts # twice\n",
        prelude(HOOKE_HISTORY)
    );
    let t = tr(&deck);
    assert_eq!(
        t.text,
        format!(
            "{}  # sable translate: was 'fix zlower all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0 wiggle z 1 6.3'\r\n  fix zlower all wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity &\r\n      zplane 0.0 2000.0 &\r\n   wiggle z 1 6.3   # the floor\r\n# sable translate: was 'communicate single vel yes'\ncomm_modify mode single vel yes   # ghosts # twice\n",
            prelude(HOOKE_HISTORY)
        )
    );
    // a continuation inside the rewritten words: one line, the comment kept
    let deck = "compute_modify thermo_temp &\n  dynamic yes # dof\n";
    let t = translate_text("t.in", deck).unwrap();
    assert_eq!(
        t.text,
        "# sable translate: was 'compute_modify thermo_temp dynamic yes'\ncompute_modify thermo_temp dynamic/dof yes # dof\n"
    );
    // the last line of a file without a line end stays without one
    let t = translate_text("t.in", "communicate single vel yes").unwrap();
    assert_eq!(
        t.text,
        "# sable translate: was 'communicate single vel yes'\ncomm_modify mode single vel yes"
    );
}

#[test]
fn legacy_lines_with_variables_are_left_with_a_warning() {
    let deck = "variable v string yes\ncommunicate single vel ${v}\n";
    let t = translate_text("t.in", deck).unwrap();
    assert_eq!(t.text, deck);
    assert!(t.changes.is_empty());
    assert_eq!(t.untranslated.len(), 1);
    assert_eq!(t.untranslated[0].line, 2);
    assert!(
        t.warnings[0].starts_with("t.in:2: not translated"),
        "{:?}",
        t.warnings
    );
    // `$` in a comment or in quotes is no reference
    let t = translate_text("t.in", "communicate single vel yes # costs $5\n").unwrap();
    assert_eq!(t.changes.len(), 1);
}

#[test]
fn a_2013_wall_after_read_restart_needs_its_pair_style() {
    let deck = "read_restart depart\nfix w all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0 NULL\n";
    let t = translate_text("t.in", deck).unwrap();
    assert_eq!(t.text, deck);
    assert_eq!(t.untranslated.len(), 1);
    assert!(t.untranslated[0].reason.contains("restart file 'depart'"));
    assert_eq!(t.restart_files, ["depart"]);
    assert!(
        t.notes[0].contains("restart files written by LAMMPS"),
        "{:?}",
        t.notes
    );
}

/// The translator's error for `deck` is sable's error for it, text for text.
fn same_error_as_sable(deck: &str) -> String {
    let e = translate_text("t.in", deck)
        .err()
        .unwrap_or_else(|| panic!("no error from sable translate for\n{deck}"))
        .to_string();
    let (_, r) = sable::run_deck_text("t.in", deck);
    let s = r.expect_err("sable accepts the deck").to_string();
    assert_eq!(e, s);
    e
}

#[test]
fn deck_errors_are_sables_errors() {
    let p = prelude(HOOKE_HISTORY);
    let n = p.lines().count() + 1;
    let e = same_error_as_sable(&format!(
        "{p}fix zlower all wall/gran 5200 NULL abc NULL 0.5 0 zplane 0.0 2000.0\n"
    ));
    assert!(
        e.starts_with(&format!(
            "ERROR: t.in:{n}: fix wall/gran: 'abc': expected gamma_n"
        )),
        "{e}"
    );
    let e = same_error_as_sable(&format!(
        "{p}fix ins all pour 10 1 5 diam 2 1 region slab\n"
    ));
    assert!(
        e.contains("fix pour: '2 1': expected diam LO HI with LO <= HI"),
        "{e}"
    );
    let e = same_error_as_sable(&format!(
        "{p}fix ins all pour 10 1 5 diam 1 1 vol 0.3 100 dens 1 1 reg\n"
    ));
    assert!(e.contains("did you mean 'region slab'?"), "{e}");
    let e = same_error_as_sable(&format!("{p}communicate single vel maybe\n"));
    assert!(
        e.starts_with(&format!("ERROR: t.in:{n}: communicate: 'maybe'")),
        "{e}"
    );
    same_error_as_sable(&format!("{p}compute_modify thermo_temp dynamic maybe\n"));
    same_error_as_sable(&format!("{p}compute s all stress/atom virial nonsense\n"));
    same_error_as_sable(&format!("{p}communicate single vel \"yes\n"));
    // a 2013 wall with no pair style before it
    let e = same_error_as_sable(
        "units si\natom_style sphere\nregion r block 0 1 0 1 0 1 units box\ncreate_box 1 r\nfix w all wall/gran 1 NULL 1 NULL 0.5 0 zplane 0 NULL\n",
    );
    assert!(e.contains("no pair style is defined yet"), "{e}");
    // the pair style's own error when a 2013 wall needs it
    let e = same_error_as_sable(&format!(
        "{}fix w all wall/gran 1 NULL 1 NULL 0.5 0 zplane 0 NULL\n",
        prelude("gran/hooke/history 1 NULL 1 NULL 0.5")
    ));
    assert!(e.contains("t.in:7: pair_style"), "{e}");
    // the lexer's
    same_error_as_sable("units si &\n");
}

// ---------------------------------------------------------------------------------------------
// (b) untouched text, (c) 2025 decks

#[test]
fn a_deck_without_legacy_forms_is_copied_byte_for_byte() {
    let deck = concat!(
        "# a comment line, then a blank one, then white space only\n",
        "\n",
        "   \t \n",
        "units      si    # trailing comment\n",
        "atom_style sphere\r\n",
        "variable   a    string \"quoted # not a comment\"\n",
        "print      'single # quote'   # and a comment\n",
        "region     reg block -1 1 &\n",
        "           -1 1 &   \n",
        "  0 2   units box\n",
        "# a comment ending in & swallows the next line, as in LAMMPS &\n",
        "communicate single vel yes\n",
        "print \"\"\"\n",
        "communicate single vel yes\n",
        "\"\"\"\n",
        "\tcomm_modify mode single vel yes\n",
        "compute_modify thermo_temp dynamic/dof yes extra/dof 3\n",
        "fix w all wall/gran hooke/history 5200 NULL 5.2 NULL 0.5 0 zplane 0 NULL\n",
        "fix p all pour 10 1 5 diam one 1 region reg\n",
        "compute s all stress/atom NULL virial\n",
        "last line without a line end",
    );
    let t = translate_text("t.in", deck).unwrap();
    assert_eq!(t.text, deck);
    assert!(t.is_modern(), "{:?}", t.changes);
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
}

/// Decks under `dir` whose file names satisfy `pick`.
fn decks_in(dir: &str, pick: impl Fn(&str) -> bool) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && pick(&p.file_name().unwrap().to_string_lossy()))
        .collect();
    v.sort();
    v
}

fn translate_file(p: &Path) -> Translation {
    let text = std::fs::read_to_string(p).unwrap();
    translate_text(p.to_str().unwrap(), &text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_2025_deck_is_left_as_it_is() {
    let mut decks = vec![root().join("reference/decks/report/in.vibrate.2025")];
    for case in std::fs::read_dir(root().join("reference/lammps")).unwrap() {
        let case = case.unwrap().path();
        let name = case.file_name().unwrap().to_string_lossy().to_string();
        decks.push(case.join(format!("in.{name}")));
    }
    decks.extend(decks_in("tests/live", |n| n.ends_with(".in")));
    assert!(decks.len() > 20);
    for d in decks {
        let text = std::fs::read_to_string(&d).unwrap();
        let t = translate_file(&d);
        assert!(t.is_modern(), "{}: {:?}", d.display(), t.changes);
        assert_eq!(t.text, text, "{}", d.display());
    }
}

/// Every 2013 deck the tests and the report have.
fn decks_2013() -> Vec<PathBuf> {
    let mut v = decks_in("reference/decks/report", |n| n.starts_with("in."));
    v.extend(decks_in("tests/decks", |n| n.ends_with(".in")));
    v.extend(decks_in("tests/decks/restart", |n| n.ends_with(".in")));
    v
}

#[test]
fn a_translation_translated_again_is_unchanged() {
    for d in decks_2013() {
        let t = translate_file(&d);
        let again = translate_text(d.to_str().unwrap(), &t.text).unwrap();
        assert!(again.is_modern(), "{}: {:?}", d.display(), again.changes);
        assert_eq!(again.text, t.text, "{}", d.display());
    }
}

#[test]
fn the_report_decks_translate_as_committed() {
    // in.vibrate translated is the committed 2025 deck but for its header comment, the marker
    // comments and its `run` (the committed deck takes the length as a variable)
    let t = translate_file(&root().join("reference/decks/report/in.vibrate"));
    let committed =
        std::fs::read_to_string(root().join("reference/decks/report/in.vibrate.2025")).unwrap();
    let strip = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("run"))
            .map(|l| l.to_string())
            .collect()
    };
    assert_eq!(strip(&t.text), strip(&committed));
    let old: Vec<usize> = t.changes.iter().map(|c| c.line).collect();
    assert_eq!(old, [3, 10, 16, 17]);
}

// ---------------------------------------------------------------------------------------------
// the command line

fn sable(args: &[&str], dir: &Path) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

#[test]
fn command_line_stdout_o_and_check() {
    let pour = root().join("reference/decks/report/in.pour");
    let deck = pour.to_str().unwrap();
    let t = translate_file(&pour);
    let dir = fresh_dir("translate-cli");
    // standard output
    let (rc, out, err) = sable(&["translate", deck], &dir);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(out, t.text);
    assert!(
        err.contains("WARNING: ") && err.contains(":18: the same seed"),
        "{err}"
    );
    assert!(err.contains("make './initialisation'"), "{err}");
    // -o
    let (rc, out, _) = sable(&["translate", deck, "-o", "in.pour.2025"], &dir);
    assert_eq!((rc, out.as_str()), (0, ""));
    assert_eq!(
        std::fs::read_to_string(dir.join("in.pour.2025")).unwrap(),
        t.text
    );
    // --check: the lines, exit 1; on the translation: exit 0
    let (rc, out, _) = sable(&["translate", "--check", deck], &dir);
    assert_eq!(rc, 1);
    assert!(
        out.contains(":4: 'communicate single vel yes' -> 'comm_modify mode single vel yes'"),
        "{out}"
    );
    assert_eq!(
        out.lines().filter(|l| l.contains("' -> '")).count(),
        4,
        "{out}"
    );
    let (rc, out, _) = sable(&["translate", "--check", "in.pour.2025"], &dir);
    assert_eq!(rc, 0, "{out}");
    // a deck error: sable's message, exit 1, nothing written
    std::fs::write(dir.join("bad.in"), "communicate single vel maybe\n").unwrap();
    let (rc, out, err) = sable(&["translate", "bad.in"], &dir);
    assert_eq!((rc, out.as_str()), (1, ""));
    assert!(
        err.starts_with("ERROR: bad.in:1: communicate: 'maybe'"),
        "{err}"
    );
    // a line left as written: exit 1, the deck still written
    std::fs::write(dir.join("var.in"), "communicate single vel ${v}\n").unwrap();
    let (rc, out, err) = sable(&["translate", "var.in"], &dir);
    assert_eq!(rc, 1);
    assert_eq!(out, "communicate single vel ${v}\n");
    assert!(err.contains("var.in:1: not translated"), "{err}");
    // usage
    for a in [
        &["translate"][..],
        &["translate", "-x"],
        &["translate", deck, "--check", "-o", "x"],
    ] {
        assert_eq!(sable(a, &dir).0, 2, "{a:?}");
    }
    let (rc, _, err) = sable(&["translate", "missing.in"], &dir);
    assert_eq!(rc, 1);
    assert!(
        err.contains("'missing.in': cannot read the input file"),
        "{err}"
    );
}

// ---------------------------------------------------------------------------------------------
// (d) translated decks run on LAMMPS

/// Every `run N` becomes `run 10` (`run N upto`: 10 steps past the current one).
fn shorten(deck: &str) -> String {
    let mut step = 0i64;
    let mut out = String::new();
    for line in deck.split_inclusive('\n') {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("run") if w.len() >= 2 => {
                let upto = w.contains(&"upto");
                let n = if upto { step + 10 } else { 10 };
                step += 10;
                let mut v: Vec<String> = w.iter().map(|s| s.to_string()).collect();
                v[1] = n.to_string();
                out.push_str(&v.join(" "));
                out.push('\n');
            }
            Some("reset_timestep") => {
                if let Some(s) = w.get(1).and_then(|s| s.parse().ok()) {
                    step = s;
                }
                out.push_str(line);
            }
            _ => out.push_str(line),
        }
    }
    out
}

/// A LAMMPS deck writing a restart file `name`: atom_style sphere, three beads, `newton off` (a
/// deck may not change newton bond after reading it).
fn tiny_restart_deck(name: &str) -> String {
    format!(
        "units si
atom_style sphere
boundary p p fm
newton off
comm_modify vel yes
region reg block -3 3 -3 3 -0.5 30 units box
create_box 1 reg
create_atoms 1 single 0 0 0.6 units box
create_atoms 1 single 1.2 0 0.6 units box
create_atoms 1 single 0 1.2 0.6 units box
write_restart {name}
"
    )
}

fn run_lammps(lmp: &Path, dir: &Path, deck: &str) -> (bool, String) {
    let o = Command::new(lmp)
        .args(["-in", deck, "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.success() && !text.contains("ERROR"), text)
}

#[test]
fn translated_decks_run_on_lammps() {
    let Some(lmp) = lammps() else { return };
    let mut decks = decks_2013();
    decks.extend(decks_in("tests/live", |n| n.ends_with(".in")));
    // a file other decks include (tests/decks/restart/walls.in) is no deck by itself: it runs,
    // translated, inside the decks that include it
    let included: Vec<PathBuf> = decks
        .iter()
        .flat_map(|d| {
            let from = d.parent().unwrap().to_path_buf();
            translate_file(d)
                .includes
                .into_iter()
                .map(move |i| from.join(i))
        })
        .collect();
    let mut ran = 0;
    for deck in decks {
        if included.contains(&deck) {
            continue;
        }
        let name = deck.file_name().unwrap().to_string_lossy().to_string();
        let from = deck.parent().unwrap();
        let t = translate_file(&deck);
        if let Some(msg) = &t.lammps_refuses {
            // a deck LAMMPS 2025 refuses (granular walls with pair lubricate): it stops with the
            // error sable names
            let dir = fresh_dir(&format!("translate-lammps-refused-{name}"));
            // (its data files named relative to the deck's folder)
            let text = shorten(&t.text).replace(
                "../../lammps/",
                &format!("{}/", root().join("reference/lammps").display()),
            );
            std::fs::write(dir.join(&name), text).unwrap();
            for e in std::fs::read_dir(from).unwrap() {
                let p = e.unwrap().path();
                let f = p.file_name().unwrap().to_string_lossy().to_string();
                // (and molecule files, which the rigid-body decks read)
                if f.starts_with("data.") || f.ends_with(".mol") {
                    std::fs::copy(&p, dir.join(&f)).unwrap();
                }
            }
            let (ok, log) = run_lammps(&lmp, &dir, &name);
            assert!(
                !ok && log.contains(msg.as_str()),
                "{name}: expected '{msg}':\n{log}"
            );
            continue;
        }
        let variants: Vec<(String, String)> = if t.text.contains("POLICY") {
            ["warn", "ignore"]
                .iter()
                .map(|p| (format!("{name}-{p}"), t.text.replace("POLICY", p)))
                .collect()
        } else {
            vec![(name.clone(), t.text.clone())]
        };
        for (label, text) in variants {
            let dir = fresh_dir(&format!("translate-lammps-{label}"));
            // the translation through the command line is the library's
            let (rc, out, err) =
                sable(&["translate", deck.to_str().unwrap(), "-o", "cli.in"], &dir);
            assert!(rc == 0, "{err}");
            assert_eq!(out, "");
            assert_eq!(std::fs::read_to_string(dir.join("cli.in")).unwrap(), t.text);
            std::fs::write(dir.join(&name), shorten(&text)).unwrap();
            // data files, included files (translated), folders, restart files made by LAMMPS
            for e in std::fs::read_dir(from).unwrap() {
                let p = e.unwrap().path();
                let f = p.file_name().unwrap().to_string_lossy().to_string();
                if f.starts_with("data.") || f.ends_with(".mol") {
                    std::fs::copy(&p, dir.join(&f)).unwrap();
                }
            }
            for inc in &t.includes {
                let it = translate_file(&from.join(inc));
                std::fs::write(dir.join(inc), shorten(&it.text)).unwrap();
            }
            for f in &t.folders {
                std::fs::create_dir_all(dir.join(f)).unwrap();
            }
            for r in &t.restart_files {
                let maker = format!("make-{r}.in");
                std::fs::write(dir.join(&maker), tiny_restart_deck(r)).unwrap();
                let (ok, log) = run_lammps(&lmp, &dir, &maker);
                assert!(
                    ok && dir.join(r).is_file(),
                    "restart {r} for {label}:\n{log}"
                );
            }
            let (ok, log) = run_lammps(&lmp, &dir, &name);
            assert!(
                ok,
                "{label}: LAMMPS failed on the translation\n{}\n--- LAMMPS:\n{log}",
                shorten(&text)
            );
            ran += 1;
        }
    }
    assert!(ran >= 12, "{ran} decks run");
}

#[test]
fn the_2013_region_wall_becomes_its_2025_line_as_sable_notes_it() {
    let deck = format!(
        "{}fix w all wall/gran/region 5200 NULL 5.2 NULL 0.5 0 region slab\n",
        prelude(HOOKE_HISTORY)
    );
    let t = tr(&deck);
    let modern = "fix w all wall/gran/region granular hooke 5200 5.2 tangential linear_history \
                  1485.7142857142858 0 0.5 damping mass_velocity region slab";
    assert_eq!(t.changes.len(), 1);
    assert_eq!(t.changes[0].new, modern);
    // exact on flat faces only: said once
    assert!(
        t.warnings.iter().any(|w| w.contains("curved face")),
        "{:?}",
        t.warnings
    );
    assert!(sable_output(&deck).contains(&format!("means '{modern}'")));
    sable_output(&t.text);
}
