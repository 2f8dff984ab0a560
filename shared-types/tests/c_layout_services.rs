//! The C header's messages agree with the Rust layout, field by field: the C
//! program is generated from the field lists the Rust side checks with
//! `offset_of!` (`common/fields.rs`, also the Python mirrors' source), for
//! all eight messages. Without a C compiler the test says SKIPPED loudly.
use common::fields::messages;

mod common;

#[test]
fn c_header_messages_match_rust_layout() {
    let ls = messages();
    let mut prog = String::from(
        "#include <stdio.h>\n#include <stddef.h>\n#include \"ldvnav_types.h\"\nint main(void) {\n",
    );
    for (_, c, _, _, _, fields) in &ls {
        prog += &format!("  printf(\"{c} %zu\\n\", sizeof({c}));\n");
        for (f, _, _) in fields {
            prog += &format!("  printf(\"{c}.{f} %zu\\n\", offsetof({c}, {f}));\n");
        }
    }
    prog += "  return 0;\n}\n";
    let Some(c) = common::run_c(&prog, "C header message layout test") else {
        return;
    };
    // The sizes docs/messages.md states.
    let sizes: Vec<usize> = ls.iter().map(|l| l.2).collect();
    assert_eq!(
        sizes,
        [96, 48, 96, 144, 248, 216, 152, 120],
        "update docs/messages.md"
    );
    let mut checked = 0;
    for (_, ct, size, _, _, fields) in &ls {
        assert_eq!(c.get(*ct), Some(size), "{ct} size");
        for (f, _, off) in fields {
            assert_eq!(c.get(&format!("{ct}.{f}")), Some(off), "{ct}.{f}");
            checked += 1;
        }
    }
    println!("C header matches {checked} fields of {} messages", ls.len());
}
