//! The topological world file (docs/file-formats.md): rooms, spaces, nodes, edges,
//! objects and the robot, as RON or JSON, or in the binary form of
//! [`world_binary`](crate::world_binary) (chosen by the file's extension).
//!
//! Loading checks what the world file requires ([`crate::checking`]): every name unique
//! in its list, every reference resolved, finite coordinates. Errors name the file, and
//! the line and column (of the syntax error, or of the offending name).

use crate::checking::{NameIndex, check};
pub use crate::checking::{check_atom, check_world};
use file_error::FileError;
use file_error::location::parse_ron;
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
    /// Floors (L3), each names its rooms. Optional; when
    /// given, every room is on exactly one floor.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub floors: Vec<Floor>,
    /// Task fluents that hold at the start, such as `Locked(study)` or `Holding(box)`:
    /// ground atoms in the domain language's syntax. Optional; a domain must declare
    /// each one's fluent to plan with the world.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub initially: Vec<String>,
    /// Static facts about the world's elements, such as `KeyOf(key1, study)` or
    /// `Charger(n7)`: ground atoms. Optional; each level of a domain that declares a
    /// fact's predicate gets it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub facts: Vec<String>,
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

/// A world with its derived relations: indices by name, every reference resolved to an
/// index, adjacency, entry nodes.
///
/// A binary world file gives its references by index, and they are not written out as
/// names until [`CheckedWorld::world`] is first asked for: planning needs the indices
/// only, and a 10,000-node world's edges alone are 40,000 names.
#[derive(Clone, Debug)]
pub struct CheckedWorld {
    /// The world as read: for a binary file, its references' names are empty.
    pub(crate) read: World,
    /// Whether `read` lacks the references' names.
    pub(crate) unnamed: bool,
    /// For an unnamed world: the edges by node index, and the world with every name,
    /// once asked for.
    pub(crate) edge_nodes: Vec<(u32, u32)>,
    pub(crate) named: std::sync::OnceLock<World>,
    pub(crate) node_index: NameIndex,
    pub(crate) space_index: NameIndex,
    /// Neighbours of each node (by index), in edge order.
    pub adjacency: Vec<Vec<usize>>,
    /// Each node's space, by index into `world.spaces`.
    pub node_space: Vec<u32>,
    /// Each space's room, by index into `world.rooms`.
    pub space_room: Vec<u32>,
    /// Each floor's rooms, by index into `world.rooms`.
    pub floor_rooms: Vec<Vec<u32>>,
    /// Each object's node, by index into `world.nodes`.
    pub object_node: Vec<u32>,
    /// The robot's start node, by index into `world.nodes`.
    pub robot_node: u32,
    /// Where the world was read from (a path, or a name for a world made in memory).
    pub origin: std::path::PathBuf,
    /// Line and column of each of `initially`'s strings in the file (`(0, 0)` where the
    /// form has none).
    pub initially_at: Vec<(usize, usize)>,
    /// Likewise for `facts`.
    pub facts_at: Vec<(usize, usize)>,
}

impl CheckedWorld {
    /// The world, every reference a name as in the file's text forms.
    pub fn world(&self) -> &World {
        if self.unnamed {
            self.named
                .get_or_init(|| self.with_names(self.read.clone()))
        } else {
            &self.read
        }
    }

    /// [`CheckedWorld::world`], taken.
    pub fn into_world(mut self) -> World {
        match self.named.take() {
            Some(w) => w,
            None if self.unnamed => self.with_names(self.read.clone()),
            None => self.read,
        }
    }

    /// The world's elements: the rooms, spaces, nodes (with their positions), objects and
    /// floors with their own names, and the robot's heading — without the references'
    /// names, which may be empty (a binary file's): those are the index fields
    /// (`node_space`, `space_room`, `floor_rooms`, `object_node`, `robot_node`,
    /// `adjacency`).
    pub fn elements(&self) -> &World {
        &self.read
    }

    /// `w` (the world as read) with its references' names written from the indices.
    fn with_names(&self, mut w: World) -> World {
        for (s, &r) in w.spaces.iter_mut().zip(&self.space_room) {
            s.room = self.read.rooms[r as usize].clone();
        }
        for (n, &s) in w.nodes.iter_mut().zip(&self.node_space) {
            n.space = self.read.spaces[s as usize].name.clone();
        }
        let name = |n: u32| self.read.nodes[n as usize].name.clone();
        w.edges = self
            .edge_nodes
            .iter()
            .map(|&(a, b)| (name(a), name(b)))
            .collect();
        for (o, &n) in w.objects.iter_mut().zip(&self.object_node) {
            o.node = name(n);
        }
        w.robot.node = name(self.robot_node);
        for (f, rooms) in w.floors.iter_mut().zip(&self.floor_rooms) {
            f.rooms = rooms
                .iter()
                .map(|&r| self.read.rooms[r as usize].clone())
                .collect();
        }
        w
    }

    /// Index of the node called `name`.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.node_index
            .get(name, |i| self.read.nodes[i].name.as_str())
    }

    /// Index of the space called `name`.
    pub fn space(&self, name: &str) -> Option<usize> {
        self.space_index
            .get(name, |i| self.read.spaces[i].name.as_str())
    }

    /// Whether node `i` is an entry node: it has a neighbour in another space.
    pub fn is_entry(&self, i: usize) -> bool {
        let s = self.node_space[i];
        self.adjacency[i].iter().any(|&j| self.node_space[j] != s)
    }

    /// Each edge once, as its nodes' indices (the lower first), in node order.
    pub fn node_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.adjacency
            .iter()
            .enumerate()
            .flat_map(|(a, next)| next.iter().filter(move |&&b| b > a).map(move |&b| (a, b)))
    }

    /// The entry nodes, in node order.
    pub fn entry_nodes(&self) -> Vec<usize> {
        (0..self.read.nodes.len())
            .filter(|&i| self.is_entry(i))
            .collect()
    }
}

/// A world's references as indices, when its file gives them so (a version-2 binary
/// file; [`crate::world_binary`]): every index is in range, and the [`World`] beside them
/// leaves the references' names empty (`space.room`, `node.space`, `edges`,
/// `object.node`, `robot.node`, `floor.rooms`).
#[derive(Clone, Debug, Default)]
pub(crate) struct References {
    /// Each space's room.
    pub space_room: Vec<u32>,
    /// Each node's space.
    pub node_space: Vec<u32>,
    /// Each edge's two nodes.
    pub edges: Vec<(u32, u32)>,
    /// Each object's node.
    pub object_node: Vec<u32>,
    /// The robot's node.
    pub robot_node: u32,
    /// Each floor's rooms.
    pub floor_rooms: Vec<Vec<u32>>,
}

/// Parses a world from text in `format`; `path` is used in messages.
pub fn parse_world(text: &str, format: Format, path: &Path) -> Result<CheckedWorld, WorldError> {
    let world: World = match format {
        Format::Binary => return decode_world(text.as_bytes(), path),
        Format::Ron => parse_ron(text, path)?,
        Format::Json => file_error::location::parse_json(text, path)?,
    };
    check(world, text, path, None)
}

/// Reads a world from its binary form; `path` is used in messages (which have no line
/// and column: there are none in the binary form).
pub fn decode_world(bytes: &[u8], path: &Path) -> Result<CheckedWorld, WorldError> {
    let (world, references) =
        crate::world_binary::decode_indexed(bytes).map_err(|m| FileError::whole(path, m))?;
    check(world, "", path, references)
}

/// Reads a world file (`.ron`, `.json` or `.hwb`).
pub fn load_world(path: &Path) -> Result<CheckedWorld, WorldError> {
    let format = format_of(path)?;
    if format == Format::Binary {
        let bytes = file_error::reading::read_capped_bytes(path, MAX_WORLD_BYTES, "a world file")?;
        return decode_world(&bytes, path);
    }
    let text = file_error::reading::read_capped(path, MAX_WORLD_BYTES, "a world file")?;
    parse_world(&text, format, path)
}

/// Writes a world file in the format its extension names, through a temporary file, so
/// that a failure leaves no partial file.
pub fn save_world(world: &World, path: &Path) -> Result<(), WorldError> {
    let whole = |message: String| FileError::whole(path, message);
    // The text forms end with a newline.
    let text = |t: String| (t + "\n").into_bytes();
    let bytes = match format_of(path)? {
        // One element a line (`(name: "n1", space: "s1", x: 0.0, y: 0.0),`): as easy to
        // read and diff as the fully indented form, and several times less whitespace for
        // a reader to skip.
        Format::Ron => text(
            ron::ser::to_string_pretty(world, ron::ser::PrettyConfig::default().depth_limit(2))
                .map_err(|e| whole(e.to_string()))?,
        ),
        Format::Json => {
            text(serde_json::to_string_pretty(world).map_err(|e| whole(e.to_string()))?)
        }
        Format::Binary => crate::world_binary::encode(world).map_err(whole)?,
    };
    file_error::writing::write_atomically(path, &bytes)
}
