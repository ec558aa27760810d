//! docs/commands.md is generated from sable's tables (`sable::commands::doc::commands_markdown`:
//! the command table with its notes, the style tables of pair, fix and compute with their notes,
//! the dump columns, thermo keywords and the lists of what sable does not have yet), so that it
//! cannot drift from the code. `SABLE_BLESS=1 cargo test --test docs` rewrites it.

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/commands.md");

#[test]
fn commands_md_is_generated_from_the_tables() {
    let want = sable::commands::doc::commands_markdown();
    let have = std::fs::read_to_string(PATH).unwrap_or_default();
    if have == want {
        return;
    }
    if std::env::var_os("SABLE_BLESS").is_some_and(|v| !v.is_empty() && v != "0") {
        std::fs::write(PATH, &want).unwrap();
        eprintln!("docs/commands.md rewritten from the tables");
        return;
    }
    let (line, old, new) = have
        .lines()
        .map(Some)
        .chain(std::iter::repeat(None))
        .zip(want.lines().map(Some).chain(std::iter::repeat(None)))
        .take(have.lines().count().max(want.lines().count()) + 1)
        .enumerate()
        .find(|(_, (a, b))| a != b)
        .map(|(i, (a, b))| {
            (
                i + 1,
                a.unwrap_or("(end of file)"),
                b.unwrap_or("(end of text)"),
            )
        })
        .unwrap_or((0, "", "(a difference in line ends)"));
    panic!(
        "docs/commands.md is not the text generated from sable's tables.\n\
         First difference, line {line}:\n  file:      {old}\n  generated: {new}\n\
         Edit the tables (src/commands/mod.rs, src/commands/doc.rs, the style tables), not the \
         file, then regenerate it:\n  SABLE_BLESS=1 cargo test --test docs\n\
         or\n  cargo run --release -- commands --markdown > docs/commands.md"
    );
}

#[test]
fn every_style_has_its_notes() {
    let p = sable::commands::doc::problems();
    assert!(p.is_empty(), "{}", p.join("\n"));
}

/// Every command and style of the tables is named in docs/commands.md (true by construction of
/// the generator; this guards the generator itself).
#[test]
fn every_command_and_style_is_documented() {
    let doc = sable::commands::doc::commands_markdown();
    let mut missing = Vec::new();
    let names = sable::commands::table()
        .keys()
        .chain(sable::pair::table::styles().keys())
        .chain(sable::fix::table::styles().keys())
        .chain(sable::compute::table::styles().keys());
    for n in names {
        if !doc.contains(&format!("`{n}`")) {
            missing.push(*n);
        }
    }
    assert!(missing.is_empty(), "not in docs/commands.md: {missing:?}");
}
