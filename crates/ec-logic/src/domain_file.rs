//! Domain files: a theory (and optionally a problem) as RON, with errors that give
//! file:line:column.
//!
//! ```ron
//! (
//!     fluents: ["At(room)"],
//!     primitives: ["Go(from, to)"],
//!     statics: ["Next(from, to)"],
//!     axioms: [
//!         "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
//!         "Terminates(Go(X, Y), At(X), T)",
//!     ],
//!     facts: ["Next(r1, r2)", "Next(r2, r1)"],
//!     initially: ["At(r1)"],
//!     goal: ["At(r2)"],
//! )
//! ```
//!
//! Every clause is a string in the syntax of [`crate::syntax`]; an error inside one is
//! reported at its line and column in the file. See `docs/domain-language.md`.

use crate::syntax;
use crate::theory::{ActionKind, ClauseError, NameKind, Origin, Problem, Theory};
use file_error::FileError;
use file_error::location::{LineIndex, parse_ron};
use serde::Deserialize;
use std::path::Path;

/// Domain files larger than this are refused.
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// The RON form of a domain file.
#[derive(Debug, Default, Deserialize)]
#[serde(rename = "Theory", deny_unknown_fields)]
pub struct TheoryFile {
    /// A short name.
    #[serde(default)]
    pub name: String,
    /// What the domain is.
    #[serde(default)]
    pub description: String,
    /// Fluent signatures, e.g. `"At(room)"`.
    #[serde(default)]
    pub fluents: Vec<String>,
    /// Primitive action signatures.
    #[serde(default)]
    pub primitives: Vec<String>,
    /// Compound action signatures.
    #[serde(default)]
    pub compounds: Vec<String>,
    /// Static predicate signatures.
    #[serde(default)]
    pub statics: Vec<String>,
    /// Clauses: effect axioms, compound-action definitions, static rules, `Initially(F)`.
    #[serde(default)]
    pub axioms: Vec<String>,
    /// Ground static facts.
    #[serde(default)]
    pub facts: Vec<String>,
    /// Initial fluents of the problem.
    #[serde(default)]
    pub initially: Vec<String>,
    /// Goal literals of the problem.
    #[serde(default)]
    pub goal: Vec<String>,
    /// Actions that must happen, in this order (ground action terms): a compound one is
    /// decomposed, as a hierarchical planner refines an abstract step.
    #[serde(default)]
    pub tasks: Vec<String>,
}

/// A loaded domain file.
#[derive(Clone, Debug)]
pub struct DomainFile {
    /// Its name, from the file or the file name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// The theory.
    pub theory: Theory,
    /// The problem (initial state and goal; both may be empty).
    pub problem: Problem,
}

/// Reads a domain file's text: size-capped, UTF-8 checked.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    file_error::reading::read_capped(path, MAX_FILE_BYTES, "a domain file")
}

/// Reads and loads a domain file.
pub fn load_file(path: &Path) -> Result<DomainFile, FileError> {
    let text = read_text(path)?;
    let default_name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    load_str(&text, path, &default_name)
}

/// Reads and loads several domain files into one theory, in order: a later file may use
/// the names an earlier one declares (a shared navigation theory, then a task's own
/// actions). The problem parts are concatenated; the theory is checked once, at the end.
/// The name and description are the last file's that has one.
pub fn load_files(paths: &[&Path]) -> Result<DomainFile, FileError> {
    let mut texts = Vec::with_capacity(paths.len());
    for p in paths {
        texts.push(read_text(p)?);
    }
    let parts: Vec<(&str, &Path)> = texts
        .iter()
        .map(String::as_str)
        .zip(paths.iter().copied())
        .collect();
    let default_name = paths
        .last()
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    load_texts(&parts, &default_name)
}

/// Loads a domain file's text; `path` is used in messages only.
pub fn load_str(text: &str, path: &Path, default_name: &str) -> Result<DomainFile, FileError> {
    load_texts(&[(text, path)], default_name)
}

/// Loads texts (each with the path used in its messages) into one theory, as
/// [`load_files`] does with files.
pub fn load_texts(parts: &[(&str, &Path)], default_name: &str) -> Result<DomainFile, FileError> {
    let mut theory = Theory::new();
    let mut problem = Problem::default();
    let mut compound_at: Vec<(String, &Path, (usize, usize))> = Vec::new();
    let mut name = String::new();
    let mut description = String::new();
    for &(text, path) in parts {
        let file = add_part(&mut theory, &mut problem, &mut compound_at, text, path)?;
        if !file.name.is_empty() {
            name = file.name;
        }
        if !file.description.is_empty() {
            description = file.description;
        }
    }
    if let Err(errors) = theory.check() {
        let first = &errors[0];
        let (path, (line, column)) = compound_at
            .iter()
            .find(|(s, _, _)| {
                syntax::parse_signature(s).is_ok_and(|(n, a)| format!("{n}/{a}") == first.name)
            })
            .map_or(
                (parts.last().map_or(Path::new(""), |p| p.1), (0, 0)),
                |(_, p, pos)| (*p, *pos),
            );
        return Err(FileError {
            file: path.to_owned(),
            line,
            column,
            message: first.message.clone(),
        });
    }
    Ok(DomainFile {
        name: if name.is_empty() {
            default_name.to_owned()
        } else {
            name
        },
        description,
        theory,
        problem,
    })
}

/// Adds one file's declarations, clauses, facts and problem to `theory` and `problem`.
fn add_part<'p>(
    theory: &mut Theory,
    problem: &mut Problem,
    compound_at: &mut Vec<(String, &'p Path, (usize, usize))>,
    text: &str,
    path: &'p Path,
) -> Result<TheoryFile, FileError> {
    let file: TheoryFile = parse_ron(text, path)?;
    let literals = StringLiterals::scan(text);
    let mut cursor = literals.cursor();
    // Each string is taken from the file in turn, so that an error in the second of two
    // equal strings points at the second.
    let mut at = |s: &str| -> Located<'_> {
        let idx = cursor.take(s);
        Located {
            literals: &literals,
            idx,
            text,
            path,
        }
    };

    let groups: [(&Vec<String>, NameKind); 4] = [
        (&file.fluents, NameKind::Fluent),
        (&file.primitives, NameKind::Action(ActionKind::Primitive)),
        (&file.compounds, NameKind::Action(ActionKind::Compound)),
        (&file.statics, NameKind::Static),
    ];
    for (list, kind) in groups {
        for sig in list {
            let loc = at(sig);
            if kind == NameKind::Action(ActionKind::Compound) {
                compound_at.push((sig.clone(), path, loc.position(0)));
            }
            theory
                .declare_signature(sig, kind)
                .map_err(|e| loc.error(e))?;
        }
    }
    for clause in &file.axioms {
        let loc = at(clause);
        let (line, column) = loc.position(0);
        let origin = Origin(format!("{}:{line}:{column}", path.display()));
        theory
            .add_clause(clause, origin)
            .map_err(|e| loc.error(e))?;
    }
    for fact in &file.facts {
        let loc = at(fact);
        let t = theory.parse_ground_term(fact).map_err(|e| loc.error(e))?;
        theory
            .add_fact(t)
            .map_err(|message| loc.error(ClauseError { offset: 0, message }))?;
    }
    for f in &file.initially {
        let loc = at(f);
        problem
            .initially
            .push(theory.parse_fluent(f).map_err(|e| loc.error(e))?);
    }
    for g in &file.goal {
        let loc = at(g);
        problem
            .goal
            .push(theory.parse_goal(g).map_err(|e| loc.error(e))?.0);
    }
    for a in &file.tasks {
        let loc = at(a);
        let t = theory.parse_ground_term(a).map_err(|e| loc.error(e))?;
        if theory.action_kind(&t).is_none() {
            return Err(loc.error(ClauseError {
                offset: 0,
                message: format!("task `{a}` is not a declared action"),
            }));
        }
        problem.tasks.push(t);
    }
    Ok(file)
}

/// The string literals of a RON text, in order, with where their contents start.
struct StringLiterals {
    items: Vec<Literal>,
    /// Where the text's lines start.
    lines: LineIndex,
}

struct Literal {
    value: String,
    /// File byte offset of each decoded byte of `value` (plus one past the end).
    offsets: Vec<usize>,
}

struct Cursor<'a> {
    literals: &'a StringLiterals,
    used: Vec<bool>,
}

impl StringLiterals {
    fn scan(text: &str) -> StringLiterals {
        let b = text.as_bytes();
        let mut items = Vec::new();
        let mut i = 0;
        while i < b.len() {
            match b[i] {
                b'/' if b.get(i + 1) == Some(&b'/') => {
                    while i < b.len() && b[i] != b'\n' {
                        i += 1;
                    }
                }
                b'/' if b.get(i + 1) == Some(&b'*') => {
                    let mut depth = 1;
                    i += 2;
                    while i < b.len() && depth > 0 {
                        if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                            depth += 1;
                            i += 2;
                        } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                            depth -= 1;
                            i += 2;
                        } else {
                            i += 1;
                        }
                    }
                }
                b'r' if matches!(b.get(i + 1), Some(b'"' | b'#'))
                    && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
                {
                    let mut j = i + 1;
                    let mut hashes = 0;
                    while b.get(j) == Some(&b'#') {
                        hashes += 1;
                        j += 1;
                    }
                    if b.get(j) != Some(&b'"') {
                        i = j;
                        continue;
                    }
                    let start = j + 1;
                    let close: String = std::iter::once('"')
                        .chain(std::iter::repeat_n('#', hashes))
                        .collect();
                    let end = text[start..].find(&close).map_or(b.len(), |k| start + k);
                    let value = text[start..end].to_owned();
                    let offsets = (start..=end).collect();
                    items.push(Literal { value, offsets });
                    i = end + close.len();
                }
                b'\'' => {
                    // A char literal: skip it.
                    let mut j = i + 1;
                    while j < b.len() && b[j] != b'\'' && b[j] != b'\n' {
                        j += if b[j] == b'\\' { 2 } else { 1 };
                    }
                    i = j + 1;
                }
                b'"' => {
                    let mut value = String::new();
                    let mut offsets = Vec::new();
                    let mut j = i + 1;
                    while j < b.len() && b[j] != b'"' {
                        let ch_start = j;
                        if b[j] == b'\\' {
                            let (s, len) = unescape(&text[j..]);
                            j += len;
                            offsets.extend(std::iter::repeat_n(ch_start, s.len()));
                            value.push_str(&s);
                        } else {
                            // A run of plain characters: each byte at the offset of
                            // the character it is part of.
                            let run = b[j..]
                                .iter()
                                .position(|&c| c == b'"' || c == b'\\')
                                .map_or(b.len(), |k| j + k);
                            let plain = &text[j..run];
                            value.push_str(plain);
                            if plain.is_ascii() {
                                offsets.extend(j..run);
                            } else {
                                for (k, c) in plain.char_indices() {
                                    offsets.extend(std::iter::repeat_n(j + k, c.len_utf8()));
                                }
                            }
                            j = run;
                        }
                    }
                    offsets.push(j);
                    items.push(Literal { value, offsets });
                    i = j + 1;
                }
                _ => i += 1,
            }
        }
        StringLiterals {
            items,
            lines: LineIndex::new(text),
        }
    }

    fn cursor(&self) -> Cursor<'_> {
        Cursor {
            literals: self,
            used: vec![false; self.items.len()],
        }
    }
}

impl Cursor<'_> {
    /// The first literal equal to `s` not taken yet (or, failing that, the first equal).
    fn take(&mut self, s: &str) -> Option<usize> {
        let idx = (0..self.literals.items.len())
            .find(|&i| !self.used[i] && self.literals.items[i].value == s)
            .or_else(|| self.literals.items.iter().position(|l| l.value == s))?;
        self.used[idx] = true;
        Some(idx)
    }
}

/// Where one string of the file is, to report errors inside it.
struct Located<'a> {
    literals: &'a StringLiterals,
    idx: Option<usize>,
    text: &'a str,
    path: &'a Path,
}

impl Located<'_> {
    /// Line and column of byte `offset` of the string's contents (0, 0 if not found).
    fn position(&self, offset: usize) -> (usize, usize) {
        self.idx.map_or((0, 0), |i| {
            let l = &self.literals.items[i];
            self.literals
                .lines
                .line_col(self.text, l.offsets[offset.min(l.offsets.len() - 1)])
        })
    }

    fn error(&self, e: ClauseError) -> FileError {
        let (line, column) = self.position(e.offset);
        FileError {
            file: self.path.to_owned(),
            line,
            column,
            message: e.message,
        }
    }
}

fn unescape(s: &str) -> (String, usize) {
    let b = s.as_bytes();
    match b.get(1) {
        Some(b'n') => ("\n".into(), 2),
        Some(b't') => ("\t".into(), 2),
        Some(b'r') => ("\r".into(), 2),
        Some(b'0') => ("\0".into(), 2),
        Some(b'u') if b.get(2) == Some(&b'{') => {
            let end = s.find('}').unwrap_or(s.len() - 1);
            let c = u32::from_str_radix(&s[3..end], 16)
                .ok()
                .and_then(char::from_u32)
                .unwrap_or('\u{fffd}');
            (c.to_string(), end + 1)
        }
        Some(b'x') if s.len() >= 4 => {
            let c = u8::from_str_radix(&s[2..4], 16).map_or('\u{fffd}', char::from);
            (c.to_string(), 4)
        }
        Some(&c) if c.is_ascii() => ((c as char).to_string(), 2),
        _ => ("\\".into(), 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<DomainFile, FileError> {
        load_str(text, Path::new("t.ron"), "t")
    }

    const OK: &str = r#"(
    fluents: ["At(room)"],
    primitives: ["Go(from, to)"],
    statics: ["Next(from, to)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
        "Terminates(Go(X, Y), At(X), T)",
    ],
    facts: ["Next(r1, r2)"],
    initially: ["At(r1)"],
    goal: ["At(r2)"],
)"#;

    #[test]
    fn literal_positions_are_those_of_counting_from_the_start() {
        // The literals' offsets and the line index against `line_col` at every character
        // boundary, on a text of several lines, escapes, raw strings and letters beyond
        // ASCII.
        let text =
            "(\n  fluents: [\"Ö(x)\", r#\"B\"#],\n\n  // é\n  axioms: [\"a\\\"b\", \"ü ü\"],\n)";
        let literals = StringLiterals::scan(text);
        assert_eq!(literals.items.len(), 4);
        for offset in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            let counted = file_error::location::line_col(text, offset);
            assert_eq!(literals.lines.line_col(text, offset), counted, "{offset}");
        }
        for l in &literals.items {
            assert!(l.offsets.iter().all(|&o| text.is_char_boundary(o)));
            assert_eq!(l.offsets.len(), l.value.len() + 1);
        }
    }

    #[test]
    fn shipped_domain_files_are_plain_ron_read_as_ron_reads_them() {
        // Every domain file of the repository (not the hierarchies, not the worlds) is
        // read by the fast reader, to the value `ron` gives.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut dirs = vec![root.join("domains"), root.join("fuzz/corpus/domain_file")];
        let mut read = 0;
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                let name = path.file_name().unwrap().to_str().unwrap();
                if path.is_dir() && name != "worlds" {
                    dirs.push(path);
                } else if name.ends_with(".ron") && name != "hierarchy.ron" {
                    let text = std::fs::read_to_string(&path).unwrap();
                    let plain = file_error::plain_ron::from_str::<TheoryFile>(&text);
                    let by_ron = ron::Options::default().from_str::<TheoryFile>(&text);
                    assert!(plain.is_some(), "{}", path.display());
                    assert_eq!(
                        plain.map(|f| format!("{f:?}")),
                        by_ron.ok().map(|f| format!("{f:?}")),
                        "{}",
                        path.display()
                    );
                    read += 1;
                }
            }
        }
        assert!(read >= 25, "{read} files");
    }

    #[test]
    fn loads_a_small_domain() {
        let d = load(OK).unwrap();
        assert_eq!(d.theory.effects.len(), 2);
        assert_eq!(d.problem.goal.len(), 1);
    }

    #[test]
    fn ron_syntax_error_has_position() {
        let e = load("(\n  fluents: [\"At(room)\"\n  primitives: [],\n)").unwrap_err();
        assert_eq!((e.line, e.file.to_str().unwrap()), (3, "t.ron"), "{e}");
    }

    #[test]
    fn clause_error_points_inside_the_string() {
        let bad = OK.replace("HoldsAt(At(X), T), Next", "HoldsAt(At(X) T), Next");
        let e = load(&bad).unwrap_err();
        assert_eq!((e.line, e.column), (6, 57), "{e}");
        assert!(e.message.contains("expected `,` or `)`"), "{e}");
    }

    #[test]
    fn wrong_arity_is_named() {
        let bad = OK.replace("Next(X, Y)\"", "Next(X)\"");
        let e = load(&bad).unwrap_err();
        assert!(e.message.contains("`Next` takes 2 arguments, not 1"), "{e}");
        assert_eq!(e.line, 6);
    }

    #[test]
    fn escapes_keep_columns() {
        let bad = OK.replace(
            "\"Terminates(Go(X, Y), At(X), T)\"",
            "\"Term\\u{69}nates(Go(X, Y), At(X), T) <- Zz(X)\"",
        );
        let e = load(&bad).unwrap_err();
        assert!(e.message.contains("unknown static predicate `Zz/1`"), "{e}");
        assert_eq!((e.line, e.column), (7, 49), "{e}");
    }

    #[test]
    fn compound_without_base_case() {
        let text = r#"(
    fluents: ["At(room)"],
    primitives: ["Go(from, to)"],
    compounds: ["Wander(to)"],
    axioms: [
        "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T)",
        "Happens(Wander(Y), T1, T3) <- Happens(Go(X, Y), T1), T1 < T2, Happens(Wander(Y), T2, T3)",
    ],
)"#;
        let e = load(text).unwrap_err();
        assert!(e.message.contains("no base case"), "{e}");
        assert_eq!((e.line, e.column), (4, 18));
    }
}
