//! What the command's tests share: running `hipawo`, the repository's files, a fresh
//! folder per test, its JSON output. (Each test binary uses a part of it.)
#![allow(dead_code)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `hipawo` run with `args`.
pub fn hipawo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hipawo"))
        .args(args)
        .output()
        .expect("runs")
}

/// What `hipawo` printed to stdout for `args`; the run must succeed.
pub fn stdout(args: &[&str]) -> String {
    let out = hipawo(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The path of `rel` in the repository.
pub fn repo(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
        .to_string_lossy()
        .into_owned()
}

/// An empty folder of its own for test `name` of the file `kind`.
pub fn fresh_dir(kind: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hipawo-{kind}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The JSON `hipawo` printed.
pub fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}
