//! Shared by the C-layout tests: compile a program against
//! `include/ldvnav_types.h` with the system C compiler, run it, and read its
//! `key value` lines.
#![allow(dead_code)] // each test uses part of it
pub mod fields;

use std::collections::HashMap;
use std::io::Write;

/// The program's output as a map; `None`, after a loud SKIPPED line naming
/// `what`, when there is no C compiler.
pub fn run_c(prog: &str, what: &str) -> Option<HashMap<String, usize>> {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("layout.c");
    std::fs::write(&src, prog).unwrap();
    let exe = dir.path().join("layout");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let inc = concat!(env!("CARGO_MANIFEST_DIR"), "/include");
    let out = match std::process::Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Werror", "-I", inc])
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .output()
    {
        Ok(o) => o,
        Err(e) => {
            let _ = writeln!(
                std::io::stderr(),
                "\n!! SKIPPED {what}: no C compiler '{cc}': {e}\n"
            );
            return None;
        }
    };
    assert!(
        out.status.success(),
        "C compile failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text =
        String::from_utf8(std::process::Command::new(&exe).output().unwrap().stdout).unwrap();
    Some(
        text.lines()
            .map(|l| l.split_once(' ').unwrap())
            .map(|(k, v)| (k.to_string(), v.parse().unwrap()))
            .collect(),
    )
}
