//! `cargo xtask check-architecture`: the architecture as ARCHITECTURE.md draws it is the
//! architecture as built.
//!
//! - **Layering.** The list under ARCHITECTURE.md's "Layering" (`crate ─▶ a, b`) is each
//!   workspace crate's dependencies on the others, as `cargo metadata` reports them
//!   (normal dependencies: what a user of the crate compiles).
//! - **Sizes.** No source file over [`MAX_FILE_LINES`] lines, no function over
//!   [`MAX_FUNCTION_LINES`] lines outside tests (a module `tests.rs`, or the code after a
//!   file's `#[cfg(test)]`).
//!
//! The workspace's tests run both checks (`tests` below), so `cargo test --workspace`
//! fails when the code and the drawing part.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Longest source file, lines.
pub const MAX_FILE_LINES: usize = 800;
/// Longest function outside tests, lines.
pub const MAX_FUNCTION_LINES: usize = 120;

/// Each crate's dependencies on the other crates of the workspace.
pub type Layering = BTreeMap<String, BTreeSet<String>>;

/// The workspace's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs both checks; every difference found, in words.
pub fn check() -> Result<(), String> {
    let root = root();
    let mut problems = Vec::new();
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md"))
        .map_err(|e| format!("ARCHITECTURE.md: {e}"))?;
    let drawn = drawn_layering(&text)?;
    let built = built_layering(&root)?;
    problems.extend(layering_differences(&drawn, &built));
    problems.extend(too_long(&root)?);
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}

/// The layering ARCHITECTURE.md lists: the first `text` block after its "## Layering"
/// heading whose lines read `crate ─▶ a, b` (or `crate` alone, for none).
pub fn drawn_layering(text: &str) -> Result<Layering, String> {
    let section = text
        .split_once("\n## Layering")
        .ok_or("ARCHITECTURE.md has no `## Layering` section")?
        .1;
    let mut blocks = section.split("```text\n").skip(1);
    let list = blocks
        .find_map(|b| {
            let block = b.split("```").next().unwrap_or("");
            block.lines().any(|l| l.contains(" ─▶ ")).then_some(block)
        })
        .ok_or("ARCHITECTURE.md's Layering has no list of `crate ─▶ dependencies`")?;
    let mut out = Layering::new();
    for line in list.lines().filter(|l| !l.trim().is_empty()) {
        let (name, deps) = line.split_once(" ─▶ ").unwrap_or((line, ""));
        let deps = deps
            .split(',')
            .map(str::trim)
            .filter(|d| !d.is_empty())
            .map(str::to_owned)
            .collect();
        out.insert(name.trim().to_owned(), deps);
    }
    Ok(out)
}

/// The layering `cargo metadata` reports for the workspace at `root`.
pub fn built_layering(root: &Path) -> Result<Layering, String> {
    let out = std::process::Command::new(std::env::var("CARGO").unwrap_or("cargo".into()))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root)
        .output()
        .map_err(|e| format!("cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata: {e}"))?;
    let packages = meta["packages"]
        .as_array()
        .ok_or("cargo metadata: no packages")?;
    let names: BTreeSet<&str> = packages.iter().filter_map(|p| p["name"].as_str()).collect();
    let mut layering = Layering::new();
    for p in packages {
        let deps = p["dependencies"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|d| d["kind"].is_null())
            .filter_map(|d| d["name"].as_str())
            .filter(|d| names.contains(d))
            .map(str::to_owned)
            .collect();
        layering.insert(p["name"].as_str().unwrap_or_default().to_owned(), deps);
    }
    Ok(layering)
}

/// Where the drawing and the build differ, in words.
pub fn layering_differences(drawn: &Layering, built: &Layering) -> Vec<String> {
    let mut out = Vec::new();
    for (name, deps) in built {
        match drawn.get(name) {
            None => out.push(format!("ARCHITECTURE.md's layering lacks crate `{name}`")),
            Some(d) if d != deps => {
                let missing: Vec<_> = deps.difference(d).map(String::as_str).collect();
                let extra: Vec<_> = d.difference(deps).map(String::as_str).collect();
                out.push(format!(
                    "`{name}`: ARCHITECTURE.md lacks dependencies [{}], draws ones it does not have [{}]",
                    missing.join(", "),
                    extra.join(", ")
                ));
            }
            Some(_) => {}
        }
    }
    for name in drawn.keys().filter(|n| !built.contains_key(*n)) {
        out.push(format!(
            "ARCHITECTURE.md draws crate `{name}`, which the workspace does not have"
        ));
    }
    out
}

/// The workspace's Rust sources (those of the crates, benches and xtask; not the fuzz
/// targets' own workspace).
fn sources(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n != "target") {
                    walk(&p, out);
                }
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    for dir in ["crates", "benches", "xtask"] {
        walk(&root.join(dir), &mut out);
    }
    out
}

/// Files over [`MAX_FILE_LINES`] and functions over [`MAX_FUNCTION_LINES`], in words.
pub fn too_long(root: &Path) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    for path in sources(root) {
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let shown = path
            .strip_prefix(root)
            .unwrap_or(&path)
            .display()
            .to_string();
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            out.push(format!("{shown}: {lines} lines (at most {MAX_FILE_LINES})"));
        }
        let in_tests = path.file_name().is_some_and(|n| n == "tests.rs")
            || path.components().any(|c| c.as_os_str() == "tests");
        if in_tests {
            continue;
        }
        for (name, line, length) in long_functions(&text) {
            out.push(format!(
                "{shown}:{line}: fn {name} is {length} lines (at most {MAX_FUNCTION_LINES})"
            ));
        }
    }
    Ok(out)
}

/// The functions of `text` before its `#[cfg(test)]` longer than [`MAX_FUNCTION_LINES`]:
/// name, first line (1-based), length. Braces are counted outside string and character
/// literals and comments.
pub fn long_functions(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.starts_with("#[cfg(test)]"))
        .unwrap_or(lines.len());
    let mut out = Vec::new();
    for i in 0..end {
        let Some(name) = function_name(lines[i]) else {
            continue;
        };
        let (mut depth, mut started) = (0i64, false);
        let mut j = i;
        'scan: while j < lines.len() {
            let code = code_of(lines[j]);
            if !started && code.contains(';') && !code.contains('{') {
                break;
            }
            for c in code.chars() {
                match c {
                    '{' => {
                        depth += 1;
                        started = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
                if started && depth == 0 {
                    break 'scan;
                }
            }
            j += 1;
        }
        let length = j - i + 1;
        if started && length > MAX_FUNCTION_LINES {
            out.push((name, i + 1, length));
        }
    }
    out
}

/// The name of the function a line declares, if it declares one.
fn function_name(line: &str) -> Option<String> {
    let mut words = line.split_whitespace().peekable();
    while let Some(w) = words.next() {
        match w {
            "fn" => {
                let name: String = words
                    .next()?
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                return (!name.is_empty()).then_some(name);
            }
            "pub" | "const" | "async" | "unsafe" | "extern" => {}
            w if w.starts_with("pub(") => {}
            _ => return None,
        }
    }
    None
}

/// A line without its string and character literals and its comment.
fn code_of(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => break,
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '\'' => {
                // A character literal ('{', '\''), or a lifetime ('a).
                let rest: String = chars.clone().take(3).collect();
                if rest.starts_with('\\') {
                    chars.nth(2);
                } else if rest.chars().nth(1) == Some('\'') {
                    chars.nth(1);
                }
            }
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layering_drawn_is_the_layering_built() {
        let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
        let drawn = drawn_layering(&text).unwrap();
        let built = built_layering(&root()).unwrap();
        let differences = layering_differences(&drawn, &built);
        assert!(differences.is_empty(), "{}", differences.join("\n"));
    }

    #[test]
    fn a_layering_that_differs_is_told() {
        let text = "# A\n\n## Layering\n\n```text\na ─▶ b\nb\n```\n";
        let drawn = drawn_layering(text).unwrap();
        let mut built = drawn.clone();
        assert!(layering_differences(&drawn, &built).is_empty());
        built.get_mut("b").unwrap().insert("c".into());
        built.insert("c".into(), BTreeSet::new());
        let d = layering_differences(&drawn, &built);
        assert_eq!(d.len(), 2, "{d:?}");
        assert!(
            d[0].contains("`b`: ARCHITECTURE.md lacks dependencies [c]"),
            "{d:?}"
        );
    }

    #[test]
    fn no_source_file_or_function_is_too_long() {
        let found = too_long(&root()).unwrap();
        assert!(found.is_empty(), "{}", found.join("\n"));
    }

    #[test]
    fn function_lengths_count_braces_outside_literals() {
        let body = "    let s = \"}}}\"; // }\n    let c = '}';\n".repeat(70);
        let text = format!("fn long<'a>(x: &'a str) {{\n{body}}}\n\nfn short() {{}}\n");
        let found = long_functions(&text);
        assert_eq!(found, [("long".to_owned(), 1, 142)]);
        assert!(long_functions(&format!("#[cfg(test)]\n{text}")).is_empty());
    }
}
