//! What the command-line test files share: running the binary.

use std::process::Command;

/// Runs `opspace ARGS`: its exit code (−1 when killed), stdout and stderr, which must be
/// UTF-8.
pub fn opspace(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_opspace"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8 output"),
        String::from_utf8(out.stderr).expect("UTF-8 errors"),
    )
}
