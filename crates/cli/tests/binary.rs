//! Smoke test of the built binary. Its presence also makes `cargo test --workspace` build
//! `target/<profile>/shutter`, which the end-to-end tests in the top-level `tests/` run.

use std::process::Command;

#[test]
fn help_lists_every_command() {
    let out = Command::new(env!("CARGO_BIN_EXE_shutter"))
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in ["render", "compare", "path", "info"] {
        assert!(text.contains(cmd), "`{cmd}` missing from --help:\n{text}");
    }
}

#[test]
fn unknown_flag_is_bad_input() {
    let out = Command::new(env!("CARGO_BIN_EXE_shutter"))
        .args(["render", "x.toml", "--bogus"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
