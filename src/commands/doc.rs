//! docs/commands.md, written from the tables: the command table ([`super::table`], with each
//! command's status, summary and notes), the style tables of pair, fix and compute with their
//! notes (each style's in its table entry,
//! next to its code), the dump columns, the thermo keywords and the lists of what sable does not
//! have yet. `sable commands --markdown` prints it;
//! tests/docs.rs fails when docs/commands.md differs (`SABLE_BLESS=1 cargo test --test docs`
//! rewrites it).

use super::Status;
use std::fmt::Write;

/// The status and notes of one style of a style table (pair, fix, compute): what docs/commands.md
/// says of it beside the table's summary. Kept here, one entry per style of the table, so that
/// the style tables stay as they are; tests/docs.rs checks that both list the same names.
#[derive(Clone, Copy)]
pub(crate) struct StyleDoc {
    pub name: &'static str,
    pub status: Status,
    pub notes: &'static str,
}

const INTRO: &str = "\
# Commands, styles and keywords

Everything sable accepts, with its status and the LAMMPS 22 Jul 2025 form. This file is written
by `sable commands --markdown` from sable's tables (the command table in `src/commands/mod.rs`,
the style notes in `src/commands/doc.rs`, the style tables of `src/pair/`, `src/fix/`,
`src/compute/`): edit those, not this file. `tests/docs.rs` fails when the file differs from
them; `SABLE_BLESS=1 cargo test --test docs` rewrites it.

Status: **done** = as LAMMPS 2025; **partial** = the part listed works, the rest gives an error
saying sable does not support it yet; **legacy** = a LAMMPS 2013 form, accepted and reported in one
line with the 2025 form it stands for. A LAMMPS command or style sable does not implement gives
\"sable does not support this ... yet\" (the last section lists them); a word LAMMPS does not know
gives \"unknown ...\" with the closest valid name.
";

/// The 2013 forms and `sable translate` (prose: the forms are options of several commands).
const LEGACY: &str = "\
| 2013 form (report's decks) | LAMMPS 2025 form sable reports and computes |
|---|---|
| `communicate single vel yes` | `comm_modify mode single vel yes` |
| `fix ID g wall/gran Kn Kt gn gt xmu damp zplane lo hi ...` (model from the pair style) | with `gran/hooke/history`: `fix ID g wall/gran granular hooke Kn gn tangential linear_history Kt gt/gn xmu damping mass_velocity zplane lo hi ...` (the 2013 law: the pair law with the wall as second body, meff = bead mass); with `gran/hooke`: `granular hooke Kn gn tangential linear_nohistory gt/gn xmu damping mass_velocity`; with `gran/hertz/history`: the 2013 Hertz law (sable computes the 2013 law; the printed 2025 line is the nearest form). The same for `fix ID g wall/gran/region Kn Kt gn gt xmu damp region RID`, where the 2025 line is the 2013 law on flat faces only (on a cylinder's side the 2013 law projects the shear history on the tangent plane, the 2025 line rotates it) |
| `fix ID g pour N t seed diam LO HI ...` | `diam range LO HI` (`diam one D` when LO = HI); `dens LO HI` unchanged. Same random stream as LAMMPS 2025 for the modern form. |
| `compute_modify thermo_temp dynamic yes` | `compute_modify thermo_temp dynamic/dof yes` |
| `compute ID g stress/atom virial` (no temperature ID) | `compute ID g stress/atom NULL virial` |
| `delete_atoms porosity REGION F SEED` (2025 removed it) | `delete_atoms random fraction F no all REGION SEED` (the same draws: one per atom of the region, in atom order) |

The 2025 named wall models (`wall/gran hooke/history Kn Kt gn gt xmu damp ...`) are computed as
LAMMPS 2025 computes them, which is not the 2013 law (the tangential spring is scaled by
sqrt(overlap R)); sable says so in one line.

### `sable translate`

    sable translate DECK [-o OUT] [--check]

Writes DECK in LAMMPS 22 Jul 2025 syntax to standard output (or to the file OUT). Each 2013 form
of the table above becomes the 2025 form, with the same text as sable's one-line note for it
(the builders are shared with the command handlers). Two more 2013 forms are translated that
sable reads without a note: `compute_modify ... extra N` becomes `extra/dof N`, and
`stress/atom` with no keyword becomes `stress/atom NULL`. Everything else is copied byte for
byte: comments, blank lines, `&` continuations, spacing, line ends.

A rewritten command:
- keeps its trailing comment;
- gets the line `# sable translate: was '<old command>'` before it;
- keeps its continuation lines as written when their words are unchanged (the wall of a
  `wall/gran ... &` line).

A 2013 `wall/gran` takes its model from the `pair_style` defined before it, as in sable's engine.
The translator follows `pair_style` lines in file order, including those of `include`d files,
which it reads for that purpose only.

Messages go to standard error:
- **WARNING** when the 2025 line does not compute exactly the 2013 physics. This happens for a
  wall under `gran/hertz/history`, for gamma_n = 0 with gamma_t > 0, and for `limit_damping` on
  the pair style. It also happens for every translated `fix pour`: the same seed gives the beads
  of LAMMPS 2025 and of sable, not those of LAMMPS 2013.
- **WARNING** for each included file: it is not translated, so run `sable translate` on it too.
- **WARNING** for a legacy command that is left as written, so translate it by hand. This
  happens when it holds `$` references (the translator does not evaluate variables), or when a
  2013 wall takes its pair style from a restart file.
- **note** for what LAMMPS needs beside the deck:
  - the folders the deck writes into, which LAMMPS does not create;
  - the restart files it reads, which must be written by LAMMPS, not by sable.

Deck errors are reported as sable reports them (file:line, command, word, expectation), and
nothing is written. `--check` writes nothing and lists each line that would change as
`file:line: 'old' -> 'new'`.

Exit status:
- 0: done;
- 1: a deck error, a legacy command left as written, or (with `--check`) anything to change;
- 2: a usage error.

`tests/translate.rs` checks every form against sable's note. It also checks that every deck of
`reference/decks/`, `tests/decks/` and `tests/live/`, once translated and cut to `run 10`, runs
on LAMMPS 22 Jul 2025 with no ERROR. A deck that reads a restart file gets one first from a tiny
LAMMPS deck.
";

const DUMP_AFTER: &str =
    "and `c_ID`, `c_ID[k]`, `c_ID[*]` of per-atom computes, `f_ID`, `f_ID[k]` \
of per-atom fixes (`fix ave/atom`, on multiples of its Nfreq), `v_name` of atom-style variables. Default formats `%d` and `%g`, as \
LAMMPS; `dump_modify format float %.17g` for exact values.";

const THERMO_AFTER: &str = "`c_ID` (global scalar), `c_ID[i]` (global vector element: msd, com, \
reduce), `f_ID`, `f_ID[i]` (pour, ave/time; the thermo interval a multiple of the fix's Nfreq, \
as LAMMPS requires), `v_name`; extensive values (ke, reduce sums) divided by the atom count under \
`thermo_modify norm yes`. Formats as LAMMPS 2025 (`% -14.8g`, `%10d`).";

const COMMAND_LINE: &str = "\
`-in`, `-var`, `-log`, `-screen none`, `-echo`, `-stop-after N` (each run stops after N steps and leaves a restart file where it stopped, under the deck's `restart` name or `sable-stop-after.STEP.restart`, to go on from), `-stability stop|warn|off` (the run's stability checks: docs/design.md), `-progress SECONDS`; `-pk omp N` sets the number of threads (as `OMP_NUM_THREADS`; `-pk` of other packages is ignored); `-nocite`, `-sf` accepted and ignored.

`sable commands` lists the commands and styles with their status; `sable commands --markdown`
prints this file.
";

/// A table row: `|` in cells escaped (GitHub ends a cell at a bare `|`, even inside
/// backquotes).
fn row(out: &mut String, cells: &[&str]) {
    for c in cells {
        out.push('|');
        if !c.is_empty() {
            out.push(' ');
            out.push_str(&c.replace('|', "\\|"));
        }
        out.push(' ');
    }
    out.push_str("|\n");
}

/// A paragraph wrapped at 100 columns (at spaces; a code span may run over a line end).
fn wrap(text: &str) -> String {
    let mut out = String::new();
    let mut col = 0;
    for w in text.split(' ') {
        if col > 0 && col + 1 + w.len() > 100 {
            out.push('\n');
            col = 0;
        } else if col > 0 {
            out.push(' ');
            col += 1;
        }
        out.push_str(w);
        col += w.len();
    }
    out
}

/// `a`, `b`, `c`
fn names<'a>(list: impl IntoIterator<Item = &'a str>) -> String {
    list.into_iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The status and notes of styles, from their entries.
fn entry_docs<'a>(infos: impl Iterator<Item = &'a crate::style::StyleInfo>) -> Vec<StyleDoc> {
    infos
        .map(|s| StyleDoc {
            name: s.name,
            status: s.status,
            notes: s.notes,
        })
        .collect()
}

/// The status and notes of the pair styles, from their entries.
fn pair_docs() -> Vec<StyleDoc> {
    entry_docs(crate::pair::table::styles().values().map(|e| &e.info))
}

/// The status and notes of the fix styles, from their entries.
fn fix_docs() -> Vec<StyleDoc> {
    entry_docs(crate::fix::table::styles().values().map(|e| &e.info))
}

/// The status and notes of the compute styles, from their entries.
fn compute_docs() -> Vec<StyleDoc> {
    entry_docs(crate::compute::table::styles().values().map(|e| &e.info))
}

fn style_notes<'a>(docs: &'a [StyleDoc], name: &str) -> Option<&'a StyleDoc> {
    docs.iter().find(|d| d.name == name)
}

/// One row of a style table; a style with no entry in the notes is shown as such (and
/// [`problems`] reports it).
fn style_row(out: &mut String, docs: &[StyleDoc], name: &str, what: &str) {
    let (status, notes) = match style_notes(docs, name) {
        Some(d) => (d.status.word(), d.notes),
        None => ("?", "(no notes yet in src/commands/doc.rs)"),
    };
    row(out, &[&format!("`{name}`"), status, what, notes]);
}

/// One style table (its kind, its (name, summary) pairs) and the notes of its styles here.
struct StyleTable {
    kind: &'static str,
    notes_const: &'static str,
    styles: Vec<(&'static str, &'static str)>,
    docs: Vec<StyleDoc>,
}

fn style_tables() -> [StyleTable; 3] {
    [
        StyleTable {
            kind: "pair",
            notes_const: "the style's ENTRY",
            styles: crate::pair::table::styles()
                .values()
                .map(|e| (e.info.name, e.info.summary))
                .collect(),
            docs: pair_docs(),
        },
        StyleTable {
            kind: "fix",
            // (a fix style's notes are in its table entry, next to its code)
            notes_const: "the style's ENTRY",
            styles: crate::fix::table::styles()
                .values()
                .map(|e| (e.info.name, e.info.summary))
                .collect(),
            docs: fix_docs(),
        },
        StyleTable {
            kind: "compute",
            // (a compute style's notes are in its table entry, next to its code)
            notes_const: "the style's ENTRY",
            styles: crate::compute::table::styles()
                .values()
                .map(|e| (e.info.name, e.info.summary))
                .collect(),
            docs: compute_docs(),
        },
    ]
}

/// What is wrong between the style tables and their notes here: a style with no notes, notes of
/// a style that does not exist, a legacy status. Empty when all is well.
pub fn problems() -> Vec<String> {
    let mut p = Vec::new();
    for t in style_tables() {
        let (kind, konst, docs) = (t.kind, t.notes_const, &t.docs);
        let names: Vec<&str> = t.styles.iter().map(|s| s.0).collect();
        for n in &names {
            if style_notes(docs, n).is_none() {
                p.push(format!(
                    "{kind} style '{n}' has no entry in {konst} (src/commands/doc.rs): add its status and notes"
                ));
            }
        }
        for d in docs {
            if !names.contains(&d.name) {
                p.push(format!(
                    "{konst} (src/commands/doc.rs) has notes for '{}', which is not a {kind} style of sable's table",
                    d.name
                ));
            }
            if let Status::Legacy(_) = d.status {
                p.push(format!(
                    "{konst}: '{}' is a style, not a legacy command",
                    d.name
                ));
            }
        }
    }
    p
}

/// The whole of docs/commands.md.
pub fn commands_markdown() -> String {
    let mut o = String::new();
    o.push_str(INTRO);
    o.push_str("\n## Legacy (2013) forms\n\n");
    o.push_str(LEGACY);

    o.push_str("\n## Commands\n\n");
    o.push_str("| command | status | what it does | notes |\n|---|---|---|---|\n");
    for c in super::table().values() {
        let notes = match c.status {
            Status::Legacy(modern) if c.notes.is_empty() => {
                format!("2013 form of `{modern}` (see Legacy (2013) forms)")
            }
            Status::Legacy(modern) => {
                format!(
                    "2013 form of `{modern}` (see Legacy (2013) forms); {}",
                    c.notes
                )
            }
            _ => c.notes.to_string(),
        };
        row(
            &mut o,
            &[&format!("`{}`", c.name), c.status.word(), c.summary, &notes],
        );
    }

    o.push_str("\n## Pair styles\n\n");
    o.push_str("| style | status | what it does | notes |\n|---|---|---|---|\n");
    let pair_docs = pair_docs();
    for s in crate::pair::table::styles().values() {
        style_row(&mut o, &pair_docs, s.info.name, s.info.summary);
    }

    o.push_str("\n## Fix styles\n\n");
    o.push_str("| style | status | what it does | notes |\n|---|---|---|---|\n");
    let fix_docs = fix_docs();
    for e in crate::fix::table::styles().values() {
        let s = &e.info;
        style_row(
            &mut o,
            &fix_docs,
            s.name,
            &if s.usage.is_empty() {
                s.summary.to_string()
            } else {
                format!("{}: `{}`", s.summary, s.usage)
            },
        );
    }

    o.push_str("\n## Compute styles\n\n");
    o.push_str("| style | status | what it does | notes |\n|---|---|---|---|\n");
    // (the summary only: the compute table has never shown the usage lines of the entries)
    let compute_docs = compute_docs();
    for e in crate::compute::table::styles().values() {
        style_row(&mut o, &compute_docs, e.info.name, e.info.summary);
    }

    o.push_str("\n## Dump styles and columns\n\n");
    let text = format!(
        "`xyz` (sorted by id, `dump_modify element`), `custom` with the columns `{}` {DUMP_AFTER}",
        crate::compute::attr::NAMES.join(" ")
    );
    o.push_str(&wrap(&text));
    o.push('\n');

    o.push_str("\n## Thermo keywords\n\n");
    let kw: Vec<&str> = crate::io::thermo::KEYWORDS.iter().map(|k| k.0).collect();
    o.push_str(&wrap(&format!("`{}`, {THERMO_AFTER}", kw.join(" "))));
    o.push('\n');

    o.push_str("\n## Command line\n\n");
    o.push_str(COMMAND_LINE);

    o.push_str("\n## What sable does not have yet\n\n");
    o.push_str(&wrap(
        "LAMMPS 22 Jul 2025 has these; sable gives \"sable does not support this ... yet\" for each \
(the lists are in the code beside each table).",
    ));
    o.push('\n');
    let not_yet: [(&str, &[&str]); 7] = [
        ("Commands", super::NOT_YET),
        ("Pair styles", crate::pair::table::NOT_YET),
        ("Fix styles", crate::fix::table::NOT_YET),
        ("Compute styles", crate::compute::table::NOT_YET),
        ("Variable styles", crate::input::variables::NOT_YET),
        ("Unit systems", crate::units::NOT_YET),
        ("Atom styles", super::settings::ATOM_STYLES_NOT_YET),
    ];
    for (what, list) in not_yet {
        o.push('\n');
        let text = format!(
            "**{what}** ({}): {}.",
            list.len(),
            names(list.iter().copied())
        );
        o.push_str(&wrap(&text));
        o.push('\n');
    }
    o
}

const USAGE: &str = "usage: sable commands [--markdown]
  lists every command and style sable accepts, with its status;
  --markdown: prints docs/commands.md (generated from the same tables)";

/// `sable commands [--markdown]`.
pub fn main(args: &[String]) -> i32 {
    match args {
        [] => {
            let mut o = String::new();
            for c in super::table().values() {
                writeln!(o, "{:<16} {:<8} {}", c.name, c.status.word(), c.summary).unwrap();
            }
            for t in style_tables() {
                writeln!(o, "\n{} styles:", t.kind).unwrap();
                for (name, summary) in t.styles {
                    let st = style_notes(&t.docs, name).map_or("?", |d| d.status.word());
                    writeln!(o, "{name:<20} {st:<8} {summary}").unwrap();
                }
            }
            print!("{o}");
            0
        }
        [m] if m == "--markdown" => {
            print!("{}", commands_markdown());
            0
        }
        [h] if h == "-h" || h == "--help" => {
            println!("{USAGE}");
            0
        }
        _ => {
            eprintln!("{USAGE}");
            2
        }
    }
}
