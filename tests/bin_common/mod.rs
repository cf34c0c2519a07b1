//! Helpers of the end-to-end tests that run the `shutter` binary.
// Each test binary uses its own share of these.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// target/<profile>/shutter, next to the running test's own `deps/` folder. `cargo test
/// --workspace` builds it (crates/cli has an integration test).
pub fn binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap();
    let bin = dir.join(format!("shutter{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is missing: run the tests with `cargo test --workspace` (scripts/test), which builds it",
        bin.display()
    );
    bin
}

/// Run the binary with `args` in the repository root.
pub fn run(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// The run's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh folder for one test's files: target/test-output/<suite>/<name>.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let d = root()
        .join("target")
        .join("test-output")
        .join(suite)
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
