//! What the command-line test files share: running the binary, and a folder for its files.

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

/// A fresh folder for one test's files, `opspace-NAME-PID` in the system's temporary folder.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("opspace-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}
