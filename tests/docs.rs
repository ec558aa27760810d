//! docs/commands.md lists every command and style sable's tables hold (the tables are the one
//! place that defines them; this keeps the document in step).

#[test]
fn every_command_and_style_is_documented() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/commands.md")).unwrap();
    let mut missing = Vec::new();
    let names = sable::commands::table()
        .keys()
        .chain(sable::pair::styles().keys())
        .chain(sable::fix::styles().keys())
        .chain(sable::compute::styles().keys());
    for n in names {
        if !doc.contains(&format!("`{n}`")) {
            missing.push(*n);
        }
    }
    assert!(missing.is_empty(), "not in docs/commands.md: {missing:?}");
}
