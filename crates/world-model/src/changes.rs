//! Changes to a world while a robot acts in it, as data: edges blocked or reopened, nodes
//! closed, objects moved. A change set is a JSON or RON file, every field optional:
//!
//! ```json
//! {"blocked_edges": [["n4", "n5"]], "reopened_edges": [], "closed_nodes": ["n9"],
//!  "moved_objects": {"cup": "n12"}}
//! ```
//!
//! A blocked edge cannot be traversed in either direction; a closed node cannot be
//! entered (its edges are gone); a reopened edge is there again (an edge the world never
//! had is added); a moved object is at its new node. Applying a change set to a world
//! gives the changed world, checked as any world is.

use crate::world::{CheckedWorld, Format, World, check_world};
use file_error::FileError;
use file_error::location::{locate_quoted, parse_ron};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Change-set files larger than this are refused.
pub const MAX_CHANGES_BYTES: u64 = 64 * 1024 * 1024;

/// A change set.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChangeSet {
    /// Edges that can no longer be traversed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blocked_edges: Vec<(String, String)>,
    /// Edges that can be traversed again.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reopened_edges: Vec<(String, String)>,
    /// Nodes that can no longer be entered.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub closed_nodes: Vec<String>,
    /// Objects at a new node, by name.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub moved_objects: BTreeMap<String, String>,
}

impl ChangeSet {
    /// Whether it changes nothing.
    pub fn is_empty(&self) -> bool {
        self.blocked_edges.is_empty()
            && self.reopened_edges.is_empty()
            && self.closed_nodes.is_empty()
            && self.moved_objects.is_empty()
    }

    /// `world` with the changes made. Every name must be the world's: an edge's two
    /// nodes, a closed node, a moved object and its node; `text` and `path` (the change
    /// set's) locate the errors.
    pub fn apply_to(
        &self,
        world: &CheckedWorld,
        text: &str,
        path: &Path,
    ) -> Result<CheckedWorld, FileError> {
        let at = |section: &str, name: &str, message: String| {
            let (line, column) = locate_quoted(text, Some(section), name, 0);
            FileError {
                file: path.to_owned(),
                line,
                column,
                message,
            }
        };
        let node = |section: &str, n: &str| {
            world
                .node(n)
                .ok_or_else(|| at(section, n, format!("`{n}` is not a node of the world")))
        };
        let key = |a: usize, b: usize| (a.min(b), a.max(b));
        let mut blocked = std::collections::BTreeSet::new();
        for (a, b) in &self.blocked_edges {
            let (ia, ib) = (node("blocked_edges", a)?, node("blocked_edges", b)?);
            if !world.adjacency[ia].contains(&ib) {
                return Err(at(
                    "blocked_edges",
                    b,
                    format!("the world has no edge ({a}, {b}) to block"),
                ));
            }
            blocked.insert(key(ia, ib));
        }
        let mut reopened = Vec::new();
        for (a, b) in &self.reopened_edges {
            let (ia, ib) = (node("reopened_edges", a)?, node("reopened_edges", b)?);
            if ia == ib {
                return Err(at(
                    "reopened_edges",
                    a,
                    format!("edge ({a}, {b}) joins a node to itself"),
                ));
            }
            if blocked.contains(&key(ia, ib)) {
                return Err(at(
                    "reopened_edges",
                    b,
                    format!("edge ({a}, {b}) is both blocked and reopened"),
                ));
            }
            reopened.push((a.clone(), b.clone()));
        }
        let mut closed = std::collections::BTreeSet::new();
        for n in &self.closed_nodes {
            closed.insert(node("closed_nodes", n)?);
        }
        let mut w: World = world.world().clone();
        for (o, n) in &self.moved_objects {
            node("moved_objects", n)?;
            let Some(obj) = w.objects.iter_mut().find(|x| &x.name == o) else {
                return Err(at(
                    "moved_objects",
                    o,
                    format!("`{o}` is not an object of the world"),
                ));
            };
            obj.node = n.clone();
        }
        let kept = |a: &String, b: &String| {
            let (ia, ib) = (world.node(a), world.node(b));
            match (ia, ib) {
                (Some(ia), Some(ib)) => {
                    !blocked.contains(&key(ia, ib))
                        && !closed.contains(&ia)
                        && !closed.contains(&ib)
                }
                _ => true,
            }
        };
        w.edges.retain(|(a, b)| kept(a, b));
        for (a, b) in reopened {
            let there = w
                .edges
                .iter()
                .any(|(x, y)| (x == &a && y == &b) || (x == &b && y == &a));
            if !there && kept(&a, &b) {
                w.edges.push((a, b));
            }
        }
        let mut changed = check_world(w, &world.origin.to_string_lossy())?;
        // The statements are the world file's, where they were written.
        changed.initially_at = world.initially_at.clone();
        changed.facts_at = world.facts_at.clone();
        Ok(changed)
    }
}

/// Parses a change set's text in `format` (JSON or RON); `path` is used in messages.
pub fn parse_changes(text: &str, format: Format, path: &Path) -> Result<ChangeSet, FileError> {
    match format {
        Format::Ron => parse_ron(text, path),
        Format::Json => file_error::location::parse_json(text, path),
        Format::Binary => Err(FileError::whole(
            path,
            "a change set is a .json or .ron file",
        )),
    }
}

/// Reads a change set file (`.json` or `.ron`), with its text (for locating errors when
/// it is applied).
pub fn load_changes(path: &Path) -> Result<(ChangeSet, String), FileError> {
    let format = Format::of(path)
        .filter(|f| *f != Format::Binary)
        .ok_or_else(|| FileError::whole(path, "a change set is a .json or .ron file"))?;
    let text = file_error::reading::read_capped(path, MAX_CHANGES_BYTES, "a change set")?;
    let changes = parse_changes(&text, format, path)?;
    Ok((changes, text))
}
