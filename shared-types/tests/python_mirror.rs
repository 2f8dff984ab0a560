//! The Python client's ctypes mirrors (`clients/python/ldvnav/messages.py`)
//! are generated from the Rust layout here and compared with the committed
//! file (the field lists are `common/fields.rs`, shared with the C header
//! test): every message's fields with their Rust offsets (which must tile the
//! struct exactly, so no field is left out), its size, its iceoryx2 type name
//! and its services. Regenerate on purpose with
//! `UPDATE_PYTHON=1 cargo test -p ldvnav-types --test python_mirror`.
use common::fields::{ctype_size, messages};
use ldvnav_types::SCHEMA_VERSION;
use std::fmt::Write;

mod common;

fn generate() -> String {
    let sources = [
        include_str!("../src/lib.rs"),
        include_str!("../src/fusion.rs"),
    ]
    .concat();
    let mut py = String::from(
        "\"\"\"ctypes mirrors of the ldv-nav messages (docs/messages.md).\n\n\
         GENERATED from the Rust layout by shared-types/tests/python_mirror.rs; do not edit.\n\
         Regenerate: UPDATE_PYTHON=1 cargo test -p ldvnav-types --test python_mirror\n\"\"\"\n\n\
         import ctypes\n\n",
    );
    let _ = writeln!(py, "SCHEMA_VERSION = {SCHEMA_VERSION}\n");
    let all = messages();
    for (name, _, size, svc, event, fields) in &all {
        // The fields tile the struct, each as long as its ctypes type (the
        // Rust size is the distance to the next field): none left out, none
        // misplaced, none of another width.
        assert_eq!(fields[0].2, 0, "{name}: its first field is missing");
        for (k, (f, c, off)) in fields.iter().enumerate() {
            let end = fields.get(k + 1).map_or(*size, |x| x.2);
            assert_eq!(
                end - off,
                ctype_size(c),
                "{name}.{f}: not {c}, or a field after it is missing"
            );
        }
        let type_name = format!("ldvnav::{name}.v{SCHEMA_VERSION}");
        assert!(
            sources.contains(&format!("#[type_name(\"{type_name}\")]")),
            "{name}: its iceoryx2 type name is not {type_name}"
        );
        let _ = writeln!(py, "\nclass {name}(ctypes.Structure):");
        let _ = writeln!(
            py,
            "    \"\"\"`ldvnav_types::{name}`, service `{svc}`.\"\"\"\n"
        );
        let _ = writeln!(py, "    _fields_ = [");
        for (f, c, _) in fields {
            let _ = writeln!(py, "        (\"{f}\", {c}),");
        }
        let _ = writeln!(py, "    ]");
        let _ = writeln!(py, "    SERVICE = \"{svc}\"");
        let _ = writeln!(py, "    EVENT = \"{event}\"");
        let _ = writeln!(py, "    RUST_SIZE = {size}");
        let offs: Vec<String> = fields
            .iter()
            .map(|(f, _, o)| format!("\"{f}\": {o}"))
            .collect();
        let _ = writeln!(py, "    RUST_OFFSETS = {{{}}}", offs.join(", "));
        let _ = writeln!(py, "\n    @staticmethod\n    def type_name() -> str:");
        let _ = writeln!(
            py,
            "        \"\"\"The iceoryx2 type name the Rust side registers.\"\"\""
        );
        let _ = writeln!(py, "        return \"{type_name}\"\n");
    }
    let names: Vec<&str> = all.iter().map(|m| m.0).collect();
    let _ = writeln!(py, "\nMESSAGES = [{}]", names.join(", "));
    py
}

#[test]
fn python_mirrors_are_generated_from_the_rust_layout() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../clients/python/ldvnav/messages.py"
    );
    let want = generate();
    if std::env::var_os("UPDATE_PYTHON").is_some() {
        std::fs::write(path, &want).unwrap();
    }
    let have = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        have == want,
        "{path} is not what the Rust layout gives; regenerate with UPDATE_PYTHON=1"
    );
    println!("{} message types mirrored", messages().len());
}
