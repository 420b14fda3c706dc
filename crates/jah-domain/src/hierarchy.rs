//! A hierarchical domain as data: `domains/<name>/hierarchy.ron` lists the levels, highest
//! first, each with the world level it plans over and the theory files that make it.
//!
//! ```ron
//! (
//!     name: "fetch-report",
//!     description: "Find object O, come back to the start, report: Reported(O).",
//!     levels: [
//!         (world: rooms, theories: ["../navigation/rooms.ron", "rooms.ron"]),
//!         (world: spaces, theories: ["../navigation/spaces.ron", "spaces.ron"]),
//!         (world: nodes, theories: ["../navigation/nodes.ron", "nodes.ron"]),
//!     ],
//!     legs: [(action: "FindInRoom", target: Object(0)), (action: "Report", target: Home)],
//!     goals: ["Reported(object)"],
//! )
//! ```
//!
//! Loading reads every theory, then checks the JAH property between each pair of
//! adjacent levels ([`crate::jah`]).

use crate::model::WorldLevel;
use crate::roles::Roles;
use ec_logic::Theory;
use ec_logic::domain_file;
use file_error::FileError;
use file_error::location::locate_quoted;
use file_error::location::parse_ron;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The file a hierarchical domain folder must hold.
pub const MANIFEST: &str = "hierarchy.ron";

#[derive(Debug, Deserialize)]
#[serde(rename = "Hierarchy", deny_unknown_fields)]
struct HierarchyFile {
    #[serde(default)]
    name: String,
    #[serde(default)]
    description: String,
    levels: Vec<LevelFile>,
    #[serde(default)]
    legs: Vec<LegRule>,
    #[serde(default)]
    goals: Vec<String>,
    #[serde(default)]
    roles: Roles,
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Level", deny_unknown_fields)]
struct LevelFile {
    world: WorldLevel,
    theories: Vec<String>,
}

/// Where a leg of the route ends: a step (and the steps before it in the same plan)
/// heads for this target. Used only to order choices (see [`crate::vocabulary`]).
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename = "Leg", deny_unknown_fields)]
pub struct LegRule {
    /// The action's name, at any level.
    pub action: String,
    /// Its target.
    pub target: LegTarget,
}

/// A leg's target, from the step's arguments.
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
pub enum LegTarget {
    /// The node of the object that is argument `i`.
    Object(usize),
    /// The robot's start node.
    Home,
    /// The node that is argument `i`.
    Node(usize),
    /// The nodes of the space that is argument `i`.
    Space(usize),
}

/// One level of a hierarchical domain.
#[derive(Clone, Debug)]
pub struct Level {
    /// The level's number: 0 is the lowest (nodes).
    pub number: usize,
    /// The world level it plans over.
    pub world: WorldLevel,
    /// Its theory, without world facts (UpdateDomainTheory adds them).
    pub theory: Theory,
    /// The files it was read from.
    pub files: Vec<PathBuf>,
    /// Their text, for messages.
    pub sources: Vec<String>,
}

/// A hierarchical domain: one theory per level, joined by shared actions.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    /// Its name.
    pub name: String,
    /// What it is.
    pub description: String,
    /// The folder it was read from.
    pub dir: PathBuf,
    /// Levels, lowest (L0) first.
    pub levels: Vec<Level>,
    /// Where each leg of a route ends.
    pub legs: Vec<LegRule>,
    /// The goal forms the domain documents, such as `Reported(object)`.
    pub goals: Vec<String>,
    /// The roles of its names: the robot's pose fluents, the motion primitives, where
    /// objects are.
    pub roles: Roles,
}

impl Hierarchy {
    /// The highest level's number.
    pub fn top(&self) -> usize {
        self.levels.len() - 1
    }

    /// The same domain with only its `n` lowest levels (`1..=levels`).
    pub fn lowest(&self, n: usize) -> Option<Hierarchy> {
        if n == 0 || n > self.levels.len() {
            return None;
        }
        let mut h = self.clone();
        h.levels.truncate(n);
        Some(h)
    }
}

/// Reads a hierarchical domain folder (or its `hierarchy.ron`), its theories, and checks
/// it.
pub fn load_hierarchy(path: &Path) -> Result<Hierarchy, FileError> {
    let manifest = if path.is_dir() {
        path.join(MANIFEST)
    } else if path.file_name().is_some_and(|n| n == MANIFEST) {
        path.to_owned()
    } else {
        return Err(FileError::whole(
            path,
            format!("a domain is a folder holding `{MANIFEST}`, or that file itself"),
        ));
    };
    load_hierarchy_with(&manifest, &|p: &Path| domain_file::read_text(p))
}

/// Loads a hierarchical domain whose files `read` supplies (by path, the theory paths
/// joined to the manifest's folder and normalised): for domains embedded in a binary.
pub fn load_hierarchy_with(
    manifest: &Path,
    read: &dyn Fn(&Path) -> Result<String, FileError>,
) -> Result<Hierarchy, FileError> {
    let manifest = manifest.to_owned();
    let dir = manifest.parent().unwrap_or(Path::new(".")).to_owned();
    let text = read(&manifest)?;
    let file: HierarchyFile = parse_ron(&text, &manifest)?;
    let at = |needle: &str, message: String| {
        let (line, column) = locate_quoted(&text, None, needle, 0);
        FileError {
            file: manifest.clone(),
            line,
            column,
            message,
        }
    };
    if file.levels.is_empty() {
        return Err(FileError::whole(
            &manifest,
            "`levels` is empty: a domain needs at least the L0 level",
        ));
    }
    // Highest first in the file; levels must be consecutive and end at nodes.
    let count = file.levels.len();
    let mut levels = Vec::with_capacity(count);
    for (i, lf) in file.levels.iter().enumerate().rev() {
        levels.push(load_level(lf, (i, count), (&manifest, &text), read)?);
    }
    for rule in &file.legs {
        let known = levels.iter().any(|l| {
            l.theory.declarations().any(|(s, _, k)| {
                s.as_str() == rule.action && matches!(k, ec_logic::NameKind::Action(_))
            })
        });
        if !known {
            return Err(at(
                &rule.action,
                format!(
                    "leg rule for `{}`: no level declares an action of that name",
                    rule.action
                ),
            ));
        }
    }
    let h = Hierarchy {
        name: if file.name.is_empty() {
            dir.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        } else {
            file.name
        },
        description: file.description,
        dir,
        levels,
        legs: file.legs,
        goals: file.goals,
        roles: file.roles,
    };
    crate::jah::check(&h)?;
    Ok(h)
}

/// The level the manifest lists `i`-th of `count` (highest first): its theory files read
/// and compiled, its initial fluents kept, a goal refused.
fn load_level(
    lf: &LevelFile,
    (i, count): (usize, usize),
    (manifest, text): (&Path, &str),
    read: &dyn Fn(&Path) -> Result<String, FileError>,
) -> Result<Level, FileError> {
    let number = count - 1 - i;
    let dir = manifest.parent().unwrap_or(Path::new("."));
    let at_level = |message: String| {
        let (line, column) = nth_level_position(text, i);
        FileError {
            file: manifest.to_owned(),
            line,
            column,
            message,
        }
    };
    if lf.world.index() != number {
        return Err(at_level(format!(
            "level {i} of the list plans over {:?}, but the levels must be, highest first, {}",
            lf.world,
            ["floors", "rooms", "spaces", "nodes"][4 - count.min(4)..].join(", ")
        )));
    }
    if lf.theories.is_empty() {
        return Err(at_level("a level needs at least one theory file".into()));
    }
    let files: Vec<PathBuf> = lf
        .theories
        .iter()
        .map(|t| normalise(&dir.join(t)))
        .collect();
    let mut sources = Vec::with_capacity(files.len());
    for (t, f) in lf.theories.iter().zip(&files) {
        match read(f) {
            Ok(text) => sources.push(text),
            Err(e) if e.line == 0 => {
                let (line, column) = locate_quoted(text, None, t, 0);
                return Err(FileError {
                    file: manifest.to_owned(),
                    line,
                    column,
                    message: format!("theory file `{}`: {}", f.display(), e.message),
                });
            }
            Err(e) => return Err(e),
        }
    }
    let parts: Vec<(&str, &Path)> = sources
        .iter()
        .map(String::as_str)
        .zip(files.iter().map(PathBuf::as_path))
        .collect();
    let loaded = domain_file::load_texts(&parts, "")?;
    // A level's goal is the request's; its initial fluents hold at the start of every
    // sub-problem of the level, as `Initially(F)` axioms do.
    if !loaded.problem.goal.is_empty() {
        return Err(problem_part_error(
            &parts,
            "goal",
            "a level's theory states no goal: the goal is the request's (`hipawo plan --goal`)",
        ));
    }
    if !loaded.problem.tasks.is_empty() {
        return Err(problem_part_error(
            &parts,
            "tasks",
            "a level's theory states no tasks: HiPAWO makes each sub-problem's",
        ));
    }
    let mut theory = loaded.theory;
    theory.initially.extend(loaded.problem.initially);
    Ok(Level {
        number,
        world: lf.world,
        theory,
        files,
        sources,
    })
}

/// An error at the first string of a theory file's `section` (such as `goal`), in the
/// file of `parts` that has one.
fn problem_part_error(parts: &[(&str, &Path)], section: &str, message: &str) -> FileError {
    let key = format!("{section}:");
    for &(text, path) in parts {
        let Some(at) = text.find(&key) else { continue };
        let Some(quote) = text[at..].find('"') else {
            continue;
        };
        // An empty list (`goal: []`) states nothing.
        if text[at..at + quote].contains(']') {
            continue;
        }
        let (line, column) = file_error::location::line_col(text, at + quote);
        return FileError {
            file: path.to_owned(),
            line,
            column,
            message: message.to_owned(),
        };
    }
    FileError::whole(parts.last().map_or(Path::new(""), |p| p.1), message)
}

/// Position of the `i`-th `world:` key in the manifest.
fn nth_level_position(text: &str, i: usize) -> (usize, usize) {
    match text.match_indices("world:").nth(i) {
        Some((off, _)) => file_error::location::line_col(text, off),
        None => (0, 0),
    }
}

/// `a/b/../c` → `a/c`, lexically (no file system access).
pub fn normalise(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const MANIFEST: &str = r#"(levels: [(world: nodes, theories: ["nodes.ron"])])"#;

    fn load(theory: &str) -> Result<Hierarchy, FileError> {
        load_manifest(MANIFEST, theory)
    }

    fn load_manifest(manifest: &str, theory: &str) -> Result<Hierarchy, FileError> {
        let files = [
            ("d/hierarchy.ron", manifest.to_owned()),
            ("d/nodes.ron", theory.to_owned()),
        ];
        load_hierarchy_with(Path::new("d/hierarchy.ron"), &|p: &Path| {
            files
                .iter()
                .find(|(f, _)| Path::new(f) == p)
                .map(|(_, t)| t.clone())
                .ok_or_else(|| FileError::whole(p, "no such file"))
        })
    }

    #[test]
    fn a_level_files_initial_fluents_hold_and_its_goal_is_refused() {
        let h = load(r#"(fluents: ["Lit(lamp)"], initially: ["Lit(lamp)"])"#).unwrap();
        let lit = ec_logic::Term::app("Lit", [ec_logic::Term::sym("lamp")]);
        assert_eq!(h.levels[0].theory.initially, [lit]);
        let e = load("(fluents: [\"Lit(lamp)\"],\n goal: [\"Lit(lamp)\"])").unwrap_err();
        assert_eq!((e.line, e.column), (2, 9), "{e}");
        assert!(e.message.contains("the goal is the request's"), "{e}");
        assert!(e.to_string().starts_with("d/nodes.ron:2:9: "), "{e}");
    }

    #[test]
    fn a_domain_is_a_folder_or_its_manifest() {
        let e = load_hierarchy(Path::new("Cargo.toml")).unwrap_err();
        assert!(e.message.contains("a domain is a folder"), "{e}");
    }

    #[test]
    fn a_manifests_levels_are_checked_where_they_are_written() {
        let theory = r#"(fluents: ["Lit(lamp)"])"#;
        let e = load_manifest(
            "(levels: [\n (world: spaces, theories: [\"nodes.ron\"])])",
            theory,
        )
        .unwrap_err();
        assert_eq!((e.line, e.column), (2, 3), "{e}");
        assert!(e.message.contains("highest first, nodes"), "{e}");
        let e = load_manifest("(levels: [(world: nodes, theories: [])])", theory).unwrap_err();
        assert!(e.message.contains("at least one theory file"), "{e}");
        let e = load_manifest(
            "(levels: [(world: nodes,\n theories: [\"gone.ron\"])])",
            theory,
        )
        .unwrap_err();
        assert_eq!(
            (e.file.as_path(), e.line),
            (Path::new("d/hierarchy.ron"), 2),
            "{e}"
        );
        assert!(
            e.message.contains("theory file `d/gone.ron`: no such file"),
            "{e}"
        );
        let e = load_manifest(
            "(levels: [(world: nodes, theories: [\"nodes.ron\"])],\n legs: [(action: \"Fly\", target: Home)])",
            theory,
        )
        .unwrap_err();
        assert!(
            e.message
                .contains("no level declares an action of that name"),
            "{e}"
        );
    }
}
