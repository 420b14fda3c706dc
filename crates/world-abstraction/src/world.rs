//! The topological world file of `docs/contract.md` §2: rooms, spaces, nodes, edges,
//! objects and the robot, as RON or JSON, or in the binary form of
//! [`world_binary`](crate::world_binary) (chosen by the file's extension).
//!
//! Loading checks what the contract requires: every name unique in its list, every
//! reference resolved, finite coordinates. Errors name the file, and the line and column
//! (of the syntax error, or of the offending name).

use crate::error::parse_ron;
use crate::error::{FileError, locate_quoted};
use rustc_hash::FxHashMap as HashMap;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// World files larger than this are refused.
pub const MAX_WORLD_BYTES: u64 = 512 * 1024 * 1024;

/// A space of a room (L1): a part of a room, such as a kitchen or a living area.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// Unique name.
    pub name: String,
    /// The room it belongs to.
    pub room: String,
}

/// A navigation node (L0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// Unique name.
    pub name: String,
    /// The space it belongs to.
    pub space: String,
    /// Position, metres.
    pub x: f64,
    /// Position, metres.
    pub y: f64,
    /// Distance to the nearest obstacle, metres (written by `world build`; optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<f64>,
}

/// An object, at a node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Object {
    /// Unique name.
    pub name: String,
    /// The node where it is.
    pub node: String,
}

/// The robot's start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// The node where it starts.
    pub node: String,
    /// Heading in degrees, 0 along +x, counter-clockwise positive (REP 103).
    pub heading: f64,
}

/// A world model, as in the world file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct World {
    /// Room names (L2).
    pub rooms: Vec<String>,
    /// Spaces (L1).
    pub spaces: Vec<Space>,
    /// Nodes (L0).
    pub nodes: Vec<Node>,
    /// Undirected edges between nodes.
    pub edges: Vec<(String, String)>,
    /// Objects at nodes.
    #[serde(default)]
    pub objects: Vec<Object>,
    /// The robot.
    pub robot: Robot,
    /// Floors (L3), an addition to the contract: each names its rooms. Optional; when
    /// given, every room is on exactly one floor.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub floors: Vec<Floor>,
}

/// A floor: a named set of rooms (the fourth level, above rooms).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Floor {
    /// Its name.
    pub name: String,
    /// Its rooms.
    pub rooms: Vec<String>,
}

/// An error reading or checking a world file.
pub type WorldError = FileError;

/// The world file's format, from its extension.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.ron`
    Ron,
    /// `.json`
    Json,
    /// `.hwb`: the binary form, [`crate::world_binary`].
    Binary,
}

/// The format of a world file by its extension, or the error that names the ones there
/// are.
pub fn format_of(path: &Path) -> Result<Format, WorldError> {
    Format::of(path)
        .ok_or_else(|| FileError::whole(path, "a world file must end in .ron, .json or .hwb"))
}

impl Format {
    /// The format of a path by its extension.
    pub fn of(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "ron" => Some(Format::Ron),
            "json" => Some(Format::Json),
            "hwb" => Some(Format::Binary),
            _ => None,
        }
    }
}

/// A world with its derived relations: indices by name, adjacency, entry nodes.
#[derive(Clone, Debug)]
pub struct CheckedWorld {
    /// The world as read.
    pub world: World,
    node_index: HashMap<String, usize>,
    space_index: HashMap<String, usize>,
    /// Neighbours of each node (by index), in edge order.
    pub adjacency: Vec<Vec<usize>>,
}

impl CheckedWorld {
    /// Index of the node called `name`.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.node_index.get(name).copied()
    }

    /// Index of the space called `name`.
    pub fn space(&self, name: &str) -> Option<usize> {
        self.space_index.get(name).copied()
    }

    /// Whether node `i` is an entry node: it has a neighbour in another space.
    pub fn is_entry(&self, i: usize) -> bool {
        let s = &self.world.nodes[i].space;
        self.adjacency[i]
            .iter()
            .any(|&j| &self.world.nodes[j].space != s)
    }

    /// The entry nodes, in node order.
    pub fn entry_nodes(&self) -> Vec<usize> {
        (0..self.world.nodes.len())
            .filter(|&i| self.is_entry(i))
            .collect()
    }
}

/// Parses a world from text in `format`; `path` is used in messages.
pub fn parse_world(text: &str, format: Format, path: &Path) -> Result<CheckedWorld, WorldError> {
    let world: World = match format {
        Format::Binary => return decode_world(text.as_bytes(), path),
        Format::Ron => parse_ron(text, path)?,
        Format::Json => serde_json::from_str(text).map_err(|e| WorldError {
            file: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: {
                let m = e.to_string();
                // serde_json appends " at line L column C": the position is reported already.
                m.rsplit_once(" at line ")
                    .map_or(m.clone(), |(head, _)| head.to_owned())
            },
        })?,
    };
    check(world, text, path)
}

/// Reads a world from its binary form; `path` is used in messages (which have no line
/// and column: there are none in the binary form).
pub fn decode_world(bytes: &[u8], path: &Path) -> Result<CheckedWorld, WorldError> {
    let (world, edges) =
        crate::world_binary::decode_indexed(bytes).map_err(|m| FileError::whole(path, m))?;
    check_resolved(world, "", path, edges.as_deref())
}

/// Reads a world file (`.ron`, `.json` or `.hwb`).
pub fn load_world(path: &Path) -> Result<CheckedWorld, WorldError> {
    let format = format_of(path)?;
    if format == Format::Binary {
        let bytes = crate::error::read_capped_bytes(path, MAX_WORLD_BYTES, "a world file")?;
        return decode_world(&bytes, path);
    }
    let text = crate::error::read_capped(path, MAX_WORLD_BYTES, "a world file")?;
    parse_world(&text, format, path)
}

/// Writes a world file in the format its extension names, through a temporary file, so
/// that a failure leaves no partial file.
pub fn save_world(world: &World, path: &Path) -> Result<(), WorldError> {
    let whole = |message: String| FileError::whole(path, message);
    // The text forms end with a newline.
    let text = |t: String| (t + "\n").into_bytes();
    let bytes = match format_of(path)? {
        Format::Ron => text(
            ron::ser::to_string_pretty(world, ron::ser::PrettyConfig::default())
                .map_err(|e| whole(e.to_string()))?,
        ),
        Format::Json => {
            text(serde_json::to_string_pretty(world).map_err(|e| whole(e.to_string()))?)
        }
        Format::Binary => crate::world_binary::encode(world).map_err(whole)?,
    };
    let tmp = path.with_file_name(format!(
        ".{}.tmp",
        path.file_name()
            .map_or_else(|| "world".into(), |n| n.to_string_lossy().into_owned())
    ));
    std::fs::write(&tmp, bytes).map_err(|e| whole(format!("cannot write: {e}")))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        whole(format!("cannot write: {e}"))
    })
}

/// Checks a world made in memory (by a generator, say); `name` is used in messages.
pub fn check_world(world: World, name: &str) -> Result<CheckedWorld, WorldError> {
    check(world, "", Path::new(name))
}

fn check(world: World, text: &str, path: &Path) -> Result<CheckedWorld, WorldError> {
    check_resolved(world, text, path, None)
}

/// [`check`], with the edges' nodes given by index when they are known (a version-2
/// binary file names them so): `edge_nodes[k]` are the indices of the nodes `edges[k]`
/// names.
fn check_resolved(
    world: World,
    text: &str,
    path: &Path,
    edge_nodes: Option<&[(u32, u32)]>,
) -> Result<CheckedWorld, WorldError> {
    let error_at = |section: &str, name: &str, message: String| {
        let (line, column) = locate_quoted(text, Some(section), name, 0);
        WorldError {
            file: path.to_owned(),
            line,
            column,
            message,
        }
    };
    /// The index of `names`, or the first name given twice.
    fn index_of<'a>(
        names: impl ExactSizeIterator<Item = &'a str>,
        what: &str,
    ) -> Result<HashMap<String, usize>, (String, String, usize)> {
        let mut index = HashMap::with_capacity_and_hasher(names.len(), Default::default());
        for (i, n) in names.enumerate() {
            if index.insert(n.to_owned(), i).is_some() {
                return Err((n.to_owned(), format!("{what} `{n}` is defined twice"), 1));
            }
        }
        Ok(index)
    }
    let duplicate = |(name, message, nth): (String, String, usize), section: &str| {
        let (line, column) = locate_quoted(text, Some(section), &name, nth);
        WorldError {
            file: path.to_owned(),
            line,
            column,
            message,
        }
    };
    // Every list's names are unique; the rooms', spaces' and nodes' indexes are kept.
    let rooms = index_of(world.rooms.iter().map(String::as_str), "room")
        .map_err(|e| duplicate(e, "rooms"))?;
    let space_index = index_of(world.spaces.iter().map(|s| s.name.as_str()), "space")
        .map_err(|e| duplicate(e, "spaces"))?;
    let node_index = index_of(world.nodes.iter().map(|n| n.name.as_str()), "node")
        .map_err(|e| duplicate(e, "nodes"))?;
    index_of(world.objects.iter().map(|o| o.name.as_str()), "object")
        .map_err(|e| duplicate(e, "objects"))?;
    index_of(world.floors.iter().map(|f| f.name.as_str()), "floor")
        .map_err(|e| duplicate(e, "floors"))?;
    for s in &world.spaces {
        if !rooms.contains_key(s.room.as_str()) {
            return Err(error_at(
                "spaces",
                &s.room,
                format!(
                    "space `{}` is in room `{}`, which is not in `rooms`",
                    s.name, s.room
                ),
            ));
        }
    }
    if !world.floors.is_empty() {
        let mut floor_of: HashMap<&str, &str> = HashMap::default();
        for f in &world.floors {
            for r in &f.rooms {
                if !rooms.contains_key(r.as_str()) {
                    return Err(error_at(
                        "floors",
                        r,
                        format!("floor `{}` has room `{r}`, which is not in `rooms`", f.name),
                    ));
                }
                if let Some(other) = floor_of.insert(r, &f.name) {
                    return Err(error_at(
                        "floors",
                        &f.name,
                        format!("room `{r}` is on floor `{other}` and on floor `{}`", f.name),
                    ));
                }
            }
        }
        if let Some(r) = world
            .rooms
            .iter()
            .find(|r| !floor_of.contains_key(r.as_str()))
        {
            return Err(error_at(
                "rooms",
                r,
                format!("room `{r}` is on no floor (with `floors`, every room is on one)"),
            ));
        }
    }
    for n in &world.nodes {
        if !space_index.contains_key(&n.space) {
            return Err(error_at(
                "nodes",
                &n.space,
                format!(
                    "node `{}` is in space `{}`, which is not in `spaces`",
                    n.name, n.space
                ),
            ));
        }
        if !(n.x.is_finite() && n.y.is_finite()) {
            return Err(error_at(
                "nodes",
                &n.name,
                format!(
                    "node `{}` has a coordinate that is not a finite number",
                    n.name
                ),
            ));
        }
    }
    let mut adjacency = vec![Vec::new(); world.nodes.len()];
    for (k, (a, b)) in world.edges.iter().enumerate() {
        let (ia, ib) = if let Some(&(ia, ib)) = edge_nodes.and_then(|e| e.get(k)) {
            (ia as usize, ib as usize)
        } else {
            let ia = *node_index.get(a).ok_or_else(|| {
                error_at(
                    "edges",
                    a,
                    format!("edge ({a}, {b}) names node `{a}`, which is not in `nodes`"),
                )
            })?;
            let ib = *node_index.get(b).ok_or_else(|| {
                error_at(
                    "edges",
                    b,
                    format!("edge ({a}, {b}) names node `{b}`, which is not in `nodes`"),
                )
            })?;
            (ia, ib)
        };
        if ia == ib {
            return Err(error_at(
                "edges",
                a,
                format!("edge ({a}, {b}) joins a node to itself"),
            ));
        }
        if !adjacency[ia].contains(&ib) {
            adjacency[ia].push(ib);
            adjacency[ib].push(ia);
        }
    }
    for o in &world.objects {
        if !node_index.contains_key(&o.node) {
            return Err(error_at(
                "objects",
                &o.node,
                format!(
                    "object `{}` is at node `{}`, which is not in `nodes`",
                    o.name, o.node
                ),
            ));
        }
    }
    if !node_index.contains_key(&world.robot.node) {
        return Err(error_at(
            "robot",
            &world.robot.node,
            format!(
                "the robot starts at node `{}`, which is not in `nodes`",
                world.robot.node
            ),
        ));
    }
    if !world.robot.heading.is_finite() {
        return Err(error_at(
            "robot",
            "heading",
            "the robot's heading is not a finite number".into(),
        ));
    }
    Ok(CheckedWorld {
        world,
        node_index,
        space_index,
        adjacency,
    })
}
