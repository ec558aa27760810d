//! `sable translate DECK [-o OUT] [--check]`: writes a deck in LAMMPS 22 Jul 2025 syntax.
//!
//! Every 2013 form sable accepts (docs/commands.md, "Legacy (2013) forms") is replaced by the
//! 2025 form sable's one-line note names for it; the builders of those forms are shared with the
//! command handlers ([`settings::modern_communicate`], [`wall_gran::modern_wall_gran`],
//! [`pour::modern_pour_words`], [`modify::modern_compute_modify`],
//! [`compute::stress_atom::modern_stress_atom`]), so the translation and the note cannot disagree. Everything
//! else is copied byte for byte: comments, blank lines, `&` continuations, spacing, line ends.
//! A rewritten command keeps its trailing comment, and the line before it says what it was:
//! `# sable translate: was '<old command>'`. When the words on the continuation lines of a
//! rewritten command are unchanged (the wall of `fix ... wall/gran ... &` / `zplane 0.0 2000.0`),
//! those lines are kept as written.
//!
//! The 2013 `wall/gran` takes its contact model from the pair style defined before it, as in
//! sable's engine: the translator follows the `pair_style` lines in file order (and in the files
//! an `include` names, which it reads for that only; it does not translate them).
//!
//! The translator does not run the deck: it does not evaluate variables, so a legacy command
//! holding a `$` reference is left unchanged with a warning, and a 2013 wall whose pair style
//! comes from a restart file cannot be translated (warning). Such lines make the exit status 1.

use crate::commands::{delete_atoms, modify, settings};
use crate::compute;
use crate::error::{Diag, Origin, Result};
use crate::fix::pour;
use crate::fix::wall_gran::{self, WallGran, WallLaw};
use crate::input::args::{parse_f64, Args};
use crate::input::lexer::{self, LogicalLine, Word};
use crate::pair::gran_hooke_history::GranPair;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

const USAGE: &str = "usage: sable translate DECK [-o OUT] [--check] [--granular]
  writes DECK in LAMMPS 22 Jul 2025 syntax to standard output (or OUT);
  --check: write nothing, list the lines that would change, exit 1 if there are any;
  --granular: also write the pair styles gran/hooke, gran/hooke/history and gran/hertz/history
  as pair_style granular with the equivalent sub-models (the same forces but for round-off and
  the history's rotation; the torques' lever arm is R - overlap/2 instead of R)";

/// How deep `include`d files are followed (for their pair styles).
const MAX_INCLUDE_DEPTH: usize = 16;

/// One command rewritten in 2025 syntax.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// the line of the deck where the command starts (1-based, in the input)
    pub line: usize,
    /// the command as written, without its comment, white space collapsed
    pub old: String,
    /// its LAMMPS 2025 form on one line: the text of sable's one-line note for it
    pub new: String,
}

/// A legacy command the translator had to leave as it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Untranslated {
    pub line: usize,
    pub old: String,
    pub reason: String,
}

/// The result of translating one deck.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Translation {
    /// the deck in 2025 syntax
    pub text: String,
    pub changes: Vec<Change>,
    pub untranslated: Vec<Untranslated>,
    /// `file:line: message`: translations that are not exactly the 2013 physics, included files
    /// (not translated), legacy lines left unchanged
    pub warnings: Vec<String>,
    /// `file:line: message`: what LAMMPS needs beside the deck (folders, restart files)
    pub notes: Vec<String>,
    /// folders the deck writes into, which LAMMPS (unlike sable) does not create
    pub folders: Vec<String>,
    /// the files named by `include` commands, as written
    pub includes: Vec<String>,
    /// the restart files read by `read_restart`, as written
    pub restart_files: Vec<String>,
    /// the error LAMMPS 2025 stops this deck with, when sable knows it refuses the deck
    /// (granular walls with pair lubricate)
    pub lammps_refuses: Option<String>,
}

impl Translation {
    /// Did the translation change nothing and leave no legacy line behind?
    pub fn is_modern(&self) -> bool {
        self.changes.is_empty() && self.untranslated.is_empty()
    }
}

/// What decides the model of a 2013 `wall/gran`: the last pair style seen.
#[derive(Clone, Debug)]
enum PairState {
    Undefined,
    Known(Box<GranPair>),
    /// a pair_style line sable rejects: its error (reported if a 2013 wall needs it)
    Invalid(Diag),
    /// not known without running the deck; says why
    Unknown(String),
}

#[derive(Clone, Debug)]
struct State {
    pair: PairState,
    /// region IDs defined so far (for fix pour's help on a cut `region` keyword)
    regions: Vec<String>,
    /// the `dimension` command's value (fix pour's `vel` takes 3 numbers in 2d, 5 in 3d)
    dimension: usize,
    /// folders where an included file is looked for when it is not found from the current one
    deck_dir: Option<PathBuf>,
}

/// The legacy forms, recognised by their words before any checking.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Legacy {
    Communicate,
    ComputeModify,
    StressAtom,
    WallGran,
    WallGranRegion,
    Pour,
    Porosity,
}

/// Is `w` a number, or a `$` reference that could be one?
fn number_or_dollar(w: &str) -> bool {
    w.contains('$') || parse_f64(w).is_some()
}

fn legacy_kind(w: &[&str]) -> Option<Legacy> {
    match (w[0], w.get(3).copied()) {
        ("communicate", _) => Some(Legacy::Communicate),
        ("delete_atoms", _) if w.get(1) == Some(&"porosity") => Some(Legacy::Porosity),
        ("compute_modify", _) => w
            .iter()
            .skip(2)
            .step_by(2)
            .any(|k| {
                modify::LEGACY_COMPUTE_MODIFY
                    .iter()
                    .any(|(old, _)| old == k)
            })
            .then_some(Legacy::ComputeModify),
        ("compute", Some("stress/atom")) => match w.get(4) {
            // 2013: no keyword meant every term; 2025 needs the temperature ID first
            None => Some(Legacy::StressAtom),
            Some(k) => (k.contains('$') || compute::stress_atom::STRESS_ATOM_KEYWORDS.contains(k))
                .then_some(Legacy::StressAtom),
        },
        ("fix", Some("wall/gran")) => w
            .get(4)
            .filter(|k| number_or_dollar(k))
            .map(|_| Legacy::WallGran),
        ("fix", Some("wall/gran/region")) => w
            .get(4)
            .filter(|k| number_or_dollar(k))
            .map(|_| Legacy::WallGranRegion),
        ("fix", Some("pour")) => {
            let rest = &w[4..];
            let k = rest.iter().position(|x| *x == "diam")?;
            rest.get(k + 1)
                .filter(|x| number_or_dollar(x))
                .map(|_| Legacy::Pour)
        }
        _ => None,
    }
}

/// A word that loses its meaning when written without quotes.
fn needs_quotes(w: &Word) -> bool {
    w.quoted
        && (w.text.is_empty()
            || w.text
                .chars()
                .any(|c| c.is_whitespace() || matches!(c, '#' | '"' | '\'' | '&' | '$')))
}

fn args<'a>(cmd: &'a str, w: &'a [Word], origin: &'a Origin) -> Args<'a> {
    Args { cmd, w, origin }
}

/// The folder part of a file name a command writes, if it has one other than `.`.
fn folder_of(file: &str) -> Option<String> {
    let p = Path::new(file).parent()?;
    let s = p.to_string_lossy().to_string();
    (!s.is_empty() && s != ".").then_some(s)
}

/// Translate a deck given as text; `name` is used in messages and to find included files.
pub fn translate_text(name: &str, text: &str) -> Result<Translation> {
    translate_text_with(name, text, false)
}

/// [`translate_text`], and with `granular` the `gran/hooke`, `gran/hooke/history` and
/// `gran/hertz/history` pair styles written as `pair_style granular` with the equivalent
/// sub-models on each of their `pair_coeff` lines ([`crate::pair::granular::equivalent_of_gran`]).
pub fn translate_text_with(name: &str, text: &str, granular: bool) -> Result<Translation> {
    let file: Arc<str> = Arc::from(name);
    let lines = lexer::logical_lines(&file, text)?;
    let phys: Vec<&str> = text.split_inclusive('\n').collect();
    let mut st = State {
        pair: PairState::Undefined,
        regions: Vec::new(),
        dimension: 3,
        deck_dir: Path::new(name).parent().map(|p| p.to_path_buf()),
    };
    let mut t = Translation::default();
    // --granular: the sub-model words of the gran/* pair style in force
    let mut gran_words: Option<String> = None;
    for (k, l) in lines.iter().enumerate() {
        let first = l.origin.line - 1;
        let end = lines.get(k + 1).map_or(phys.len(), |n| n.origin.line - 1);
        let raw = &phys[first..end];
        let r = command(&mut st, &mut t, l, 0)?;
        let r = match r {
            None if granular => granular_form(&st, &mut t, l, &mut gran_words),
            r => r,
        };
        match r {
            None => t.text.extend(raw.iter().copied()),
            Some((old, new)) => {
                t.text.push_str(&rewrite(l, raw, &old, &new));
                t.changes.push(Change {
                    line: l.origin.line,
                    old,
                    new,
                });
            }
        }
    }
    // LAMMPS 2025's pair lubricate accepts one wall fix, a FixWall (PairLubricate::init_style):
    // granular walls stop the deck; sable runs it
    let (mut lub, mut walls) = (false, 0);
    for l in &lines {
        let code = l.text.split('#').next().unwrap_or("");
        let w: Vec<&str> = code.split_whitespace().collect();
        match w.first() {
            Some(&"pair_style") => lub = w.contains(&"lubricate"),
            Some(&"fix") if w.get(3).is_some_and(|s| s.starts_with("wall")) => walls += 1,
            _ => {}
        }
    }
    if lub && walls > 0 {
        let msg = if walls > 1 {
            "Cannot use multiple fix wall commands with pair lubricate"
        } else {
            "is not compatible with pair lubricate"
        };
        t.notes.push(format!(
            "{name}: LAMMPS 2025 stops this deck (\"{msg}\"): its pair lubricate takes no granular wall; sable runs it (docs/lubricate.md), and reference/lammps/lubricate_frozen has the same experiment with walls of frozen beads, which LAMMPS runs"
        ));
        t.lammps_refuses = Some(msg.to_string());
    }
    Ok(t)
}

/// `--granular`: a `pair_style gran/*` line as `pair_style granular`, and the `pair_coeff`
/// lines after it with the equivalent sub-models; `(old, new)` when the line is rewritten.
fn granular_form(
    st: &State,
    t: &mut Translation,
    l: &LogicalLine,
    gran_words: &mut Option<String>,
) -> Option<(String, String)> {
    let cmd = lexer::strip_comment(&l.text);
    let w: Vec<&str> = cmd.split_whitespace().collect();
    let old = w.join(" ");
    match w.first().copied() {
        Some("pair_style") => {
            *gran_words = None;
            let g = match &st.pair {
                PairState::Known(g) if w.get(1) == Some(&g.style.as_str()) => g,
                _ => return None,
            };
            match crate::pair::granular::equivalent_of_gran(g.law, &g.p) {
                Some(words) => {
                    *gran_words = Some(words);
                    Some((old, "pair_style granular".to_string()))
                }
                None => {
                    t.warnings.push(format!(
                        "{}: pair_style {} left as written: gamma_n = 0 with tangential damping has no pair granular equivalent",
                        l.origin, g.style
                    ));
                    None
                }
            }
        }
        Some("pair_coeff") if w.len() == 3 && !cmd.contains('$') => {
            let words = gran_words.as_ref()?;
            Some((old, format!("pair_coeff {} {} {words}", w[1], w[2])))
        }
        Some("clear") => {
            *gran_words = None;
            None
        }
        _ => None,
    }
}

/// One logical line: follow the deck's state, and return `(old, new)` when it is rewritten.
/// `depth` > 0: a line of an included file, read for its pair style only.
fn command(
    st: &mut State,
    t: &mut Translation,
    l: &LogicalLine,
    depth: usize,
) -> Result<Option<(String, String)>> {
    let cmd = lexer::strip_comment(&l.text);
    let origin = &l.origin;
    let ctx = |d: Diag| Diag {
        origin: Some(origin.clone()),
        ..d
    };
    // the checks sable makes before a command runs: `$` references and quotes
    let mut dollar = false;
    lexer::substitute(cmd, |_| {
        dollar = true;
        Ok(String::new())
    })
    .map_err(ctx)?;
    let words = lexer::split_words(cmd).map_err(ctx)?;
    if words.is_empty() {
        return Ok(None);
    }
    let w: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
    follow_state(st, t, &words, &w, origin, dollar, depth);
    if depth > 0 {
        return Ok(None);
    }
    let Some(kind) = legacy_kind(&w) else {
        return Ok(None);
    };
    let old = cmd.split_whitespace().collect::<Vec<_>>().join(" ");
    let leave = |t: &mut Translation, reason: String| -> Result<Option<(String, String)>> {
        t.warnings.push(format!(
            "{origin}: not translated, left as written (translate it by hand): {reason}"
        ));
        t.untranslated.push(Untranslated {
            line: origin.line,
            old: old.clone(),
            reason,
        });
        Ok(None)
    };
    if dollar {
        return leave(
            t,
            "it holds '$' references, and sable translate does not evaluate variables".into(),
        );
    }
    if let Some(q) = words.iter().find(|w| needs_quotes(w)) {
        return leave(
            t,
            format!("the quoted word \"{}\" would have to be rewritten", q.text),
        );
    }
    let new = match kind {
        Legacy::Communicate => settings::modern_communicate(&args(w[0], &words[1..], origin))
            .map_err(|e| e.in_command(origin, "communicate"))?,
        Legacy::Porosity => delete_atoms::modern_porosity(&args(w[0], &words[1..], origin))
            .map_err(|e| e.in_command(origin, "delete_atoms"))?,
        Legacy::ComputeModify => modify::modern_compute_modify(&args(w[0], &words[1..], origin))
            .map_err(|e| e.in_command(origin, "compute_modify"))?,
        Legacy::StressAtom => {
            if words.len() == 4 {
                // 2013 `stress/atom` alone: every term, which 2025 writes `stress/atom NULL`
                compute::stress_atom::modern_stress_atom(w[1], w[2], "")
            } else {
                let a = args(w[0], &words[3..], origin);
                compute::stress_atom::StressAtom::parse(w[1], w[2], &a.from(1), &mut |_| {})
                    .map_err(|e| e.in_command(origin, "compute stress/atom"))?;
                compute::stress_atom::modern_stress_atom(w[1], w[2], &a.from(1).joined())
            }
        }
        Legacy::WallGran | Legacy::WallGranRegion => {
            let pair = match &st.pair {
                PairState::Known(p) => Some(p.as_ref()),
                // WallGran::parse gives sable's error
                PairState::Undefined => None,
                PairState::Invalid(d) => return Err(d.clone()),
                PairState::Unknown(why) => {
                    let why = why.clone();
                    return leave(
                        t,
                        format!(
                            "the 2013 fix wall/gran takes its contact model from the pair style, and {why} (put the pair_style line before this fix)"
                        ),
                    );
                }
            };
            let header = format!("{} {}", w[1], w[2]);
            let a = args(w[0], &words[4..], origin);
            let (law, modern) = if kind == Legacy::WallGran {
                let wall = WallGran::parse(&a, pair, &header, 0)
                    .map_err(|e| e.in_command(origin, "fix wall/gran"))?;
                if let (WallLaw::Legacy { .. }, wall_gran::WallGeom::ZCylinder { .. }) =
                    (&wall.law, wall.geom)
                {
                    t.warnings.push(format!(
                        "{origin}: on the curved zcylinder wall the LAMMPS 2025 line is not the 2013 law: the 2013 law projects the shear history on the tangent plane, the 2025 line rotates it"
                    ));
                }
                (wall.law, wall.modern_form)
            } else {
                // the law as wall/gran's; the region is the deck's business
                let (law, _, modern) = wall_gran::parse_law(&a, pair, &header, "wall/gran/region")
                    .map_err(|e| e.in_command(origin, "fix wall/gran/region"))?;
                if let WallLaw::Legacy { .. } = law {
                    t.warnings.push(format!(
                        "{origin}: on a curved face of the region (a cylinder's side) the LAMMPS 2025 line is not the 2013 law: the 2013 law projects the shear history on the tangent plane, the 2025 line rotates it (the same on flat faces)"
                    ));
                }
                (law, modern)
            };
            if let WallLaw::Legacy { law, p } = &law {
                if let Some(why) = wall_gran::modern_wall_gran_inexact(*law, p) {
                    t.warnings.push(format!(
                        "{origin}: the LAMMPS 2025 line does not reproduce the 2013 physics exactly: {why}"
                    ));
                }
            }
            modern.expect("a 2013 wall/gran has a modern form")
        }
        Legacy::Pour => {
            let a = args(w[0], &words[4..], origin);
            let in_pour = |e: Diag| e.in_command(origin, "fix pour");
            pour::check_words(
                None,
                &a,
                st.regions.last().map(|s| s.as_str()),
                st.dimension,
            )
            .map_err(in_pour)?;
            let rest: Vec<String> = w[4..].iter().map(|s| s.to_string()).collect();
            let modern = pour::modern_pour_words(&rest, st.dimension)
                .map_err(in_pour)?
                .expect("a 2013 diam has a modern form");
            t.warnings.push(format!(
                "{origin}: the same seed gives other beads than LAMMPS 2013 gave: LAMMPS changed the order of fix pour's random draws (and discards 30 first); the translated line gives the beads sable gives for the 2013 line, which are LAMMPS 2025's"
            ));
            format!("fix {} {} pour {}", w[1], w[2], modern.join(" "))
        }
    };
    Ok(Some((old, new)))
}

/// The commands that change what a later 2013 wall means, or that LAMMPS needs something for.
fn follow_state(
    st: &mut State,
    t: &mut Translation,
    words: &[Word],
    w: &[&str],
    origin: &Origin,
    dollar: bool,
    depth: usize,
) {
    let top = depth == 0;
    match w[0] {
        "pair_style" => {
            st.pair = if dollar {
                PairState::Unknown(format!(
                    "the pair style at {origin} holds '$' references, which sable translate does not evaluate"
                ))
            } else {
                // (a hybrid's granular sub-style is the one a 2013 wall takes)
                match crate::pair::table::create(&args(w[0], &words[1..], origin), 0) {
                    Ok((p, _)) => match crate::pair::find::<GranPair>(p.as_ref()) {
                        Some(g) => PairState::Known(Box::new(g.clone())),
                        None => PairState::Invalid(
                            crate::error::Diag::new("the pair style has no granular style")
                                .in_command(origin, "pair_style"),
                        ),
                    },
                    Err(e) => PairState::Invalid(e.in_command(origin, "pair_style")),
                }
            };
        }
        "clear" => {
            st.pair = PairState::Undefined;
            st.regions.clear();
            st.dimension = 3;
        }
        "dimension" if w.len() > 1 => {
            if w[1] == "2" {
                st.dimension = 2;
            } else if w[1] == "3" {
                st.dimension = 3;
            }
        }
        "region" if w.len() > 2 => {
            st.regions.retain(|r| r != w[1]);
            if w[2] != "delete" {
                st.regions.push(w[1].to_string());
            }
        }
        "read_restart" => {
            let f = w.get(1).copied().unwrap_or("");
            st.pair = PairState::Unknown(format!(
                "it comes from the restart file '{f}' read at {origin}, which sable translate does not read"
            ));
            if top {
                t.restart_files.push(f.to_string());
                t.notes.push(format!(
                    "{origin}: LAMMPS reads only restart files written by LAMMPS: make '{f}' with LAMMPS (the deck that writes it, translated, run on LAMMPS), not with sable, whose restart files are its own format"
                ));
            }
        }
        "include" => {
            let f = w.get(1).copied().unwrap_or("");
            let found = include_path(st, f);
            if top {
                t.includes.push(f.to_string());
                t.warnings.push(format!(
                    "{origin}: the included file '{f}' is not translated: run sable translate on it too{}",
                    if found.is_none() {
                        " (not found: the pair style it may define is unknown here)"
                    } else {
                        ""
                    }
                ));
            }
            if dollar || depth >= MAX_INCLUDE_DEPTH {
                return;
            }
            if let Some(p) = found {
                if let Ok(text) = crate::input::read_deck(&p.to_string_lossy()).map(|t| t.text) {
                    let name: Arc<str> = Arc::from(p.to_string_lossy().as_ref());
                    if let Ok(lines) = lexer::logical_lines(&name, &text) {
                        for l in &lines {
                            // errors of an included file are its own translation's business
                            let _ = command(st, t, l, depth + 1);
                        }
                    }
                }
            }
        }
        _ if top => {
            // files a command writes: LAMMPS does not create their folders
            let files: Vec<&str> = match w[0] {
                "restart" if w.get(1).is_some_and(|n| *n != "0") => w
                    .iter()
                    .skip(2)
                    .take(2)
                    .copied()
                    .filter(|f| !matches!(*f, "fileper" | "nfile"))
                    .collect(),
                "dump" => w.get(5).into_iter().copied().collect(),
                "write_restart" | "write_data" | "log" => w.get(1).into_iter().copied().collect(),
                "write_dump" => w.get(3).into_iter().copied().collect(),
                _ => Vec::new(),
            };
            for f in files {
                if let Some(d) = folder_of(f) {
                    if !t.folders.contains(&d) {
                        t.notes.push(format!(
                            "{origin}: LAMMPS does not create folders (sable does): make '{d}' before running this deck on LAMMPS"
                        ));
                        t.folders.push(d);
                    }
                }
            }
        }
        _ => {}
    }
}

/// An included file as sable finds it (from the current folder), else next to the deck.
fn include_path(st: &State, f: &str) -> Option<PathBuf> {
    if f.is_empty() || f.contains('$') {
        return None;
    }
    let p = PathBuf::from(f);
    if p.is_file() {
        return Some(p);
    }
    let q = st.deck_dir.as_ref()?.join(f);
    q.is_file().then_some(q)
}

/// A physical line without its line end (as the lexer reads it).
fn content(s: &str) -> &str {
    let c = s
        .strip_suffix('\n')
        .map(|x| x.strip_suffix('\r').unwrap_or(x))
        .unwrap_or(s);
    c.strip_suffix('\r').unwrap_or(c)
}

fn line_end(s: &str) -> &str {
    &s[content(s).len()..]
}

/// The text replacing the physical lines `raw` of the logical line `l`: the marker comment, then
/// `new` with the trailing comment of the command and, where their words are unchanged, the
/// continuation lines as written.
fn rewrite(l: &LogicalLine, raw: &[&str], old: &str, new: &str) -> String {
    let indent: String = raw[0]
        .chars()
        .take_while(|c| *c == ' ' || *c == '\t')
        .collect();
    let nl = if line_end(raw[0]) == "\r\n" {
        "\r\n"
    } else {
        "\n"
    };
    let mut out = format!("{indent}# sable translate: was '{old}'{nl}");
    // where each physical line starts in the logical text (as the lexer joins them)
    let mut starts = Vec::with_capacity(raw.len());
    let mut joined = String::new();
    for (i, s) in raw.iter().enumerate() {
        starts.push(joined.len());
        let c = content(s);
        if i + 1 < raw.len() {
            match c.trim_end().strip_suffix('&') {
                Some(p) => joined.push_str(p),
                None => joined.push_str(c),
            }
        } else {
            joined.push_str(c);
        }
    }
    let last_end = line_end(raw[raw.len() - 1]);
    let cstart = lexer::strip_comment(&l.text).len();
    if joined != l.text {
        // a triple-quoted argument spans the lines: one line, the comment on it
        let comment = l.text[cstart..].replace('\n', " ");
        let sep = if comment.is_empty() { "" } else { " " };
        out.push_str(&format!("{indent}{new}{sep}{comment}{last_end}"));
        return out;
    }
    let new_words: Vec<&str> = new.split(' ').filter(|s| !s.is_empty()).collect();
    // keep continuation lines k.. as written when their words end the new command unchanged
    for k in 1..raw.len() {
        if starts[k] >= cstart {
            break;
        }
        let at_boundary = joined[..starts[k]].ends_with(char::is_whitespace)
            || joined[starts[k]..].starts_with(char::is_whitespace);
        let Ok(tail) = lexer::split_words(&joined[starts[k]..cstart]) else {
            continue;
        };
        let n = tail.len();
        if at_boundary
            && n > 0
            && new_words.len() > n
            && tail
                .iter()
                .zip(&new_words[new_words.len() - n..])
                .all(|(a, b)| !a.quoted && a.text == *b)
        {
            let head = new_words[..new_words.len() - n].join(" ");
            out.push_str(&format!("{indent}{head} &{}", line_end(raw[k - 1])));
            for s in &raw[k..] {
                out.push_str(s);
            }
            return out;
        }
    }
    out.push_str(&indent);
    out.push_str(new);
    if cstart < l.text.len() {
        // the comment, as written from its '#' (with any lines it swallowed), after the same
        // white space as before
        let p = (0..raw.len()).rev().find(|&i| starts[i] <= cstart).unwrap();
        let before = &joined[..cstart];
        let ws = &before[before.trim_end().len()..];
        out.push_str(if ws.is_empty() { " " } else { ws });
        out.push_str(&raw[p][cstart - starts[p]..]);
        for s in &raw[p + 1..] {
            out.push_str(s);
        }
    } else {
        out.push_str(last_end);
    }
    out
}

/// Entry point: the arguments after `sable translate`; returns the exit status (0: done;
/// 1: a deck error, nothing written, or a legacy line left as written, or with `--check`
/// anything to change; 2: usage).
pub fn main(args: &[String]) -> i32 {
    let mut deck = None;
    let mut out = None;
    let mut check = false;
    let mut granular = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "-o" => match args.get(i + 1) {
                Some(o) => {
                    out = Some(o.clone());
                    i += 2;
                }
                None => {
                    eprintln!("'-o' needs a file name\n{USAGE}");
                    return 2;
                }
            },
            "--check" => {
                check = true;
                i += 1;
            }
            "--granular" => {
                granular = true;
                i += 1;
            }
            "-h" | "-help" | "--help" => {
                println!("{USAGE}");
                return 0;
            }
            w if w.starts_with('-') && w != "-" => {
                eprintln!("unknown option '{w}'\n{USAGE}");
                return 2;
            }
            w => {
                if deck.is_some() {
                    eprintln!("one deck at a time: '{w}' is a second one\n{USAGE}");
                    return 2;
                }
                deck = Some(w.to_string());
                i += 1;
            }
        }
    }
    let Some(deck) = deck else {
        eprintln!("{USAGE}");
        return 2;
    };
    if check && out.is_some() {
        eprintln!("--check writes nothing: it takes no -o\n{USAGE}");
        return 2;
    }
    // bytes as a run reads them (src/input/text.rs); a Latin-1 byte comes out as UTF-8
    let text = match crate::input::read_deck(&deck) {
        Ok(t) => t.text,
        Err(e) => {
            eprintln!("{e}");
            return 1;
        }
    };
    let t = match translate_text_with(&deck, &text, granular) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{e}");
            return 1;
        }
    };
    for w in &t.warnings {
        eprintln!("WARNING: {w}");
    }
    for n in &t.notes {
        eprintln!("note: {n}");
    }
    if check {
        for c in &t.changes {
            println!("{deck}:{}: '{}' -> '{}'", c.line, c.old, c.new);
        }
        for u in &t.untranslated {
            println!(
                "{deck}:{}: '{}' (not translated: {})",
                u.line, u.old, u.reason
            );
        }
        let n = t.changes.len() + t.untranslated.len();
        if n == 0 {
            println!("{deck}: already in LAMMPS 2025 syntax");
        } else {
            println!("{deck}: {n} line(s) in LAMMPS 2013 syntax");
        }
        return i32::from(n > 0);
    }
    let written = match &out {
        Some(o) if Path::new(o).is_dir() => {
            eprintln!(
                "{}",
                Diag::new("this is a folder: -o takes the name of the file to write")
                    .word(o.as_str())
            );
            return 1;
        }
        Some(o) => std::fs::write(o, &t.text).map_err(|e| (o.as_str(), e)),
        None => {
            let mut so = std::io::stdout().lock();
            so.write_all(t.text.as_bytes())
                .and_then(|_| so.flush())
                .map_err(|e| ("standard output", e))
        }
    };
    if let Err((o, e)) = written {
        eprintln!(
            "{}",
            Diag::new(format!("cannot write the translation: {e}")).word(o)
        );
        return 1;
    }
    i32::from(!t.untranslated.is_empty())
}
