//! Helpers of the end-to-end tests that run the `shutter` binary.

use std::path::PathBuf;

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
