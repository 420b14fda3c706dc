//! `cargo xtask crates-alone [CRATE…]`: each library crate copied out of the workspace,
//! alone, and its doc examples run there (`cargo test --doc`): an example that reads a
//! file outside its crate fails. The copy's manifest is the crate's own, with what it
//! inherits from the workspace written in (its dependencies on other crates of the
//! workspace by absolute path, the others at the workspace's versions, under the
//! workspace's `Cargo.lock`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Copies every library crate of the workspace under `crates/` (or those named) out of
/// the workspace and runs its doc tests there; the names of those that fail.
pub fn run(names: &[String]) -> Result<(), String> {
    let root = crate::architecture::root()
        .canonicalize()
        .map_err(|e| e.to_string())?;
    let workspace = std::fs::read_to_string(root.join("Cargo.toml")).map_err(|e| e.to_string())?;
    let out = std::env::temp_dir().join(format!("hipawo-crates-alone-{}", std::process::id()));
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .map_err(|e| e.to_string())?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.join("src/lib.rs").exists())
        // A crate that is a workspace of its own (the Python module) stands alone already.
        .filter(|p| {
            std::fs::read_to_string(p.join("Cargo.toml"))
                .is_ok_and(|m| !m.lines().any(|l| l.trim() == "[workspace]"))
        })
        .filter(|p| {
            names.is_empty()
                || names
                    .iter()
                    .any(|n| p.file_name().is_some_and(|f| f.to_string_lossy() == *n))
        })
        .collect();
    crates.sort();
    let mut failed = Vec::new();
    for dir in &crates {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let copy = out.join(&name);
        copy_dir(dir, &copy)?;
        let manifest =
            std::fs::read_to_string(dir.join("Cargo.toml")).map_err(|e| e.to_string())?;
        std::fs::write(
            copy.join("Cargo.toml"),
            standalone(&manifest, &workspace, &root),
        )
        .map_err(|e| e.to_string())?;
        std::fs::copy(root.join("Cargo.lock"), copy.join("Cargo.lock"))
            .map_err(|e| e.to_string())?;
        println!("{name}: cargo test --doc in {}", copy.display());
        let status = Command::new(std::env::var("CARGO").unwrap_or("cargo".into()))
            .args(["test", "--doc", "--offline", "-q"])
            .current_dir(&copy)
            .env("CARGO_TARGET_DIR", out.join("target"))
            .status()
            .map_err(|e| e.to_string())?;
        if !status.success() {
            failed.push(name);
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    if failed.is_empty() {
        println!("every crate's doc examples pass alone ({})", crates.len());
        Ok(())
    } else {
        Err(format!("doc examples fail alone: {}", failed.join(", ")))
    }
}

/// `dir` copied to `to`, without its `target/`.
fn copy_dir(dir: &Path, to: &Path) -> Result<(), String> {
    std::fs::create_dir_all(to).map_err(|e| e.to_string())?;
    for e in std::fs::read_dir(dir).map_err(|e| e.to_string())? {
        let p = e.map_err(|e| e.to_string())?.path();
        let target = to.join(p.file_name().unwrap());
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "target") {
                copy_dir(&p, &target)?;
            }
        } else {
            std::fs::copy(&p, &target).map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// The crate's manifest with what it takes from the workspace written in, and an empty
/// `[workspace]` of its own.
fn standalone(manifest: &str, workspace: &str, root: &Path) -> String {
    let shared = |key: &str| {
        workspace
            .lines()
            .find(|l| l.starts_with(&format!("{key} = ")))
            .map(|l| l.to_owned())
    };
    let mut out = String::new();
    for line in manifest.lines() {
        let trimmed = line.trim();
        if let Some(key) = trimmed.strip_suffix(".workspace = true") {
            match shared(key) {
                Some(l) => {
                    // A workspace crate by absolute path; a package field or a registry
                    // dependency as the workspace gives it.
                    let l = l.replace("path = \"", &format!("path = \"{}/", root.display()));
                    out.push_str(&l);
                }
                None => out.push_str(line),
            }
        } else if trimmed == "[lints]" || trimmed.starts_with("workspace = true") {
            // The workspace's lints stay behind.
            if trimmed == "[lints]" {
                out.push_str("[lints.rust]");
            }
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out.push_str("\n[workspace]\n");
    out
}
