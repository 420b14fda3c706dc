//! The binary form of the world file (`.hwb`): the same fields as the RON and JSON forms,
//! encoded with [postcard](https://docs.rs/postcard), for worlds of 10⁵ nodes that should
//! load in a few milliseconds rather than a tenth of a second.
//!
//! Layout: the eight bytes `HIPAWO-W`, a format version (one byte), then the postcard
//! encoding of the world (strings and lists length-prefixed, numbers as varints,
//! coordinates as IEEE doubles). Version 2 names each element
//! once: a space's room, a node's space, an edge's two nodes, an object's node, the
//! robot's node and a floor's rooms are indices into the lists before them, so a
//! 100,000-node world decodes 100,000 names instead of 600,000 and its edges need no look-up.
//! Version 3 adds, after them, the world's `initially` and `facts` (lists of strings);
//! versions 1 (every reference a name) and 2 are still read. Reading checks the header,
//! decodes, refuses trailing bytes and out-of-range indices, and then runs the same
//! checks as for the text forms.

use crate::world::{Floor, Node, Object, References, Robot, Space, World};
use rustc_hash::FxHashMap;
use serde::{Deserialize, Serialize};

/// The first bytes of every binary world file.
pub const MAGIC: &[u8; 8] = b"HIPAWO-W";
/// The format version written (versions 1 and 2 are read too).
pub const VERSION: u8 = 3;

/// A node as encoded: every field always present (postcard has no field names, so the
/// text forms' optional `clearance` is an explicit option here).
#[derive(Serialize, Deserialize)]
struct EncodedNode<S> {
    name: S,
    space: S,
    x: f64,
    y: f64,
    clearance: Option<f64>,
}

/// The world as encoded: [`World`]'s fields in its order, `floors` always present.
#[derive(Serialize, Deserialize)]
struct Encoded<R, Sp, N, E, O, Ro, F> {
    rooms: R,
    spaces: Sp,
    nodes: N,
    edges: E,
    objects: O,
    robot: Ro,
    floors: F,
}

/// A node in version 2: its space by index.
#[derive(Serialize, Deserialize)]
struct NodeV2<S> {
    name: S,
    space: u32,
    x: f64,
    y: f64,
    clearance: Option<f64>,
}

/// The world in version 2: every reference an index into an earlier list (as written;
/// it is read as [`DecodedV2`]).
#[derive(Serialize)]
struct EncodedV2<S> {
    rooms: Vec<S>,
    /// Name, room.
    spaces: Vec<(S, u32)>,
    nodes: Vec<NodeV2<S>>,
    edges: Vec<(u32, u32)>,
    /// Name, node.
    objects: Vec<(S, u32)>,
    /// Node, heading.
    robot: (u32, f64),
    /// Name, rooms.
    floors: Vec<(S, Vec<u32>)>,
}

/// [`EncodedV2`] as read: the nodes decoded one by one into the world's form.
#[derive(Deserialize)]
struct DecodedV2 {
    rooms: Vec<String>,
    spaces: Vec<(String, u32)>,
    nodes: DecodedNodes,
    edges: Vec<(u32, u32)>,
    objects: Vec<(String, u32)>,
    robot: (u32, f64),
    floors: Vec<(String, Vec<u32>)>,
}

/// Version 2's nodes as the world's nodes (their space names left empty), and each one's
/// space by index: no list of [`NodeV2`] is made on the way.
struct DecodedNodes {
    nodes: Vec<Node>,
    spaces: Vec<u32>,
}

impl<'de> Deserialize<'de> for DecodedNodes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Nodes;
        impl<'de> serde::de::Visitor<'de> for Nodes {
            type Value = DecodedNodes;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of nodes")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<DecodedNodes, A::Error> {
                // The count the file gives, within reason (a corrupt count must not
                // reserve gigabytes: the list then grows as it is read).
                let n = seq.size_hint().unwrap_or(0).min(1 << 17);
                let mut out = DecodedNodes {
                    nodes: Vec::with_capacity(n),
                    spaces: Vec::with_capacity(n),
                };
                while let Some(v) = seq.next_element::<NodeV2<String>>()? {
                    out.spaces.push(v.space);
                    out.nodes.push(Node {
                        name: v.name,
                        space: String::new(),
                        x: v.x,
                        y: v.y,
                        clearance: v.clearance,
                    });
                }
                Ok(out)
            }
        }
        d.deserialize_seq(Nodes)
    }
}

/// The binary form of `world` (version 3). Every reference must name an element of
/// its list (a world that passed the checks does).
pub fn encode(world: &World) -> Result<Vec<u8>, String> {
    encode_indexed(world, VERSION)
}

/// The binary form of `world` in version 2 (without `initially` and `facts`): for
/// reading old files in tests.
#[doc(hidden)]
pub fn encode_v2(world: &World) -> Result<Vec<u8>, String> {
    encode_indexed(world, 2)
}

/// Version 2 or 3 of the binary form.
fn encode_indexed(world: &World, version: u8) -> Result<Vec<u8>, String> {
    fn index<'a>(names: impl Iterator<Item = &'a str>) -> FxHashMap<&'a str, u32> {
        let mut m = FxHashMap::default();
        for (i, n) in names.enumerate() {
            m.entry(n).or_insert(i as u32);
        }
        m
    }
    let rooms = index(world.rooms.iter().map(String::as_str));
    let spaces = index(world.spaces.iter().map(|s| s.name.as_str()));
    let nodes = index(world.nodes.iter().map(|n| n.name.as_str()));
    let find = |m: &FxHashMap<&str, u32>, what: &str, name: &str| {
        m.get(name).copied().ok_or_else(|| {
            format!("cannot encode: {what} `{name}` is not in the world's list of them")
        })
    };
    let encoded = EncodedV2 {
        rooms: world.rooms.iter().map(String::as_str).collect(),
        spaces: world
            .spaces
            .iter()
            .map(|s| Ok((s.name.as_str(), find(&rooms, "room", &s.room)?)))
            .collect::<Result<_, String>>()?,
        nodes: world
            .nodes
            .iter()
            .map(|n| {
                Ok(NodeV2 {
                    name: n.name.as_str(),
                    space: find(&spaces, "space", &n.space)?,
                    x: n.x,
                    y: n.y,
                    clearance: n.clearance,
                })
            })
            .collect::<Result<_, String>>()?,
        edges: world
            .edges
            .iter()
            .map(|(a, b)| Ok((find(&nodes, "node", a)?, find(&nodes, "node", b)?)))
            .collect::<Result<_, String>>()?,
        objects: world
            .objects
            .iter()
            .map(|o| Ok((o.name.as_str(), find(&nodes, "node", &o.node)?)))
            .collect::<Result<_, String>>()?,
        robot: (
            find(&nodes, "node", &world.robot.node)?,
            world.robot.heading,
        ),
        floors: world
            .floors
            .iter()
            .map(|f| {
                let rs = f.rooms.iter().map(|r| find(&rooms, "room", r));
                Ok((f.name.as_str(), rs.collect::<Result<_, String>>()?))
            })
            .collect::<Result<_, String>>()?,
    };
    let mut out = MAGIC.to_vec();
    out.push(version);
    let written = if version == 2 {
        postcard::to_io(&encoded, &mut out).map(|_| ())
    } else {
        postcard::to_io(&(encoded, &world.initially, &world.facts), &mut out).map(|_| ())
    };
    written.map_err(|e| format!("cannot encode: {e}"))?;
    Ok(out)
}

/// The binary form of `world` in version 1 (every reference a name): for reading old
/// files in tests.
#[doc(hidden)]
pub fn encode_v1(world: &World) -> Result<Vec<u8>, String> {
    let nodes: Vec<EncodedNode<&str>> = world
        .nodes
        .iter()
        .map(|n| EncodedNode {
            name: n.name.as_str(),
            space: n.space.as_str(),
            x: n.x,
            y: n.y,
            clearance: n.clearance,
        })
        .collect();
    let encoded = Encoded {
        rooms: &world.rooms,
        spaces: &world.spaces,
        nodes,
        edges: &world.edges,
        objects: &world.objects,
        robot: &world.robot,
        floors: &world.floors,
    };
    let mut out = MAGIC.to_vec();
    out.push(1);
    postcard::to_io(&encoded, &mut out).map_err(|e| format!("cannot encode: {e}"))?;
    Ok(out)
}

type Decoded = Encoded<
    Vec<String>,
    Vec<Space>,
    Vec<EncodedNode<String>>,
    Vec<(String, String)>,
    Vec<Object>,
    Robot,
    Vec<Floor>,
>;

/// The world in `bytes` with every name, checked as a world file is
/// ([`crate::world::decode_world`], whose messages name no file).
pub fn decode(bytes: &[u8]) -> Result<World, String> {
    crate::world::decode_world(bytes, std::path::Path::new(""))
        .map(crate::world::CheckedWorld::into_world)
        .map_err(|e| e.message)
}

/// The world in `bytes`, or what is wrong with them (not yet the world's own checks),
/// and for a version-2 file the references as indices (the world then leaves their
/// names empty).
pub(crate) fn decode_indexed(bytes: &[u8]) -> Result<(World, Option<References>), String> {
    let Some(rest) = bytes.strip_prefix(&MAGIC[..]) else {
        return Err(format!(
            "not a binary world file: it should start with `{}`",
            String::from_utf8_lossy(MAGIC)
        ));
    };
    match rest.first() {
        Some(1) => take_all::<Decoded>(&rest[1..]).map(|d| (v1_world(d), None)),
        Some(2) => v2_world(take_all(&rest[1..])?).map(|(w, r)| (w, Some(r))),
        Some(3) => {
            let (v2, initially, facts): (DecodedV2, Vec<String>, Vec<String>) =
                take_all(&rest[1..])?;
            let (mut w, r) = v2_world(v2)?;
            w.initially = initially;
            w.facts = facts;
            Ok((w, Some(r)))
        }
        Some(v) => Err(format!(
            "binary world format version {v}; this hipawo reads versions 1 to {VERSION}"
        )),
        None => Err("truncated binary world file: no format version".into()),
    }
}

/// The value encoded in `bytes`, which must be all of them.
fn take_all<'a, T: Deserialize<'a>>(bytes: &'a [u8]) -> Result<T, String> {
    let (d, trailing): (T, &[u8]) = postcard::take_from_bytes(bytes)
        .map_err(|e| format!("corrupt or truncated binary world file: {e}"))?;
    match trailing.len() {
        0 => Ok(d),
        1 => Err("corrupt binary world file: 1 byte after the world".into()),
        n => Err(format!(
            "corrupt binary world file: {n} bytes after the world"
        )),
    }
}

fn v1_world(d: Decoded) -> World {
    World {
        rooms: d.rooms,
        spaces: d.spaces,
        nodes: d
            .nodes
            .into_iter()
            .map(|n| Node {
                name: n.name,
                space: n.space,
                x: n.x,
                y: n.y,
                clearance: n.clearance,
            })
            .collect(),
        edges: d.edges,
        objects: d.objects,
        robot: d.robot,
        floors: d.floors,
        initially: Vec::new(),
        facts: Vec::new(),
    }
}

/// The world of a version-2 file without its references' names, and the references by
/// index (an index out of range is a corrupt file).
fn v2_world(d: DecodedV2) -> Result<(World, References), String> {
    /// That `i` is a position in a list of `len`, or the error that names what is missing.
    fn check(i: u32, len: usize, what: &str) -> Result<u32, String> {
        if (i as usize) < len {
            Ok(i)
        } else {
            Err(format!(
                "corrupt binary world file: {what} {i} does not exist (there are {len})"
            ))
        }
    }
    let (rooms, spaces, nodes) = (d.rooms.len(), d.spaces.len(), d.nodes.nodes.len());
    let mut world = World {
        rooms: d.rooms,
        spaces: Vec::with_capacity(spaces),
        nodes: d.nodes.nodes,
        edges: Vec::new(),
        objects: Vec::with_capacity(d.objects.len()),
        robot: Robot {
            node: String::new(),
            heading: d.robot.1,
        },
        floors: Vec::with_capacity(d.floors.len()),
        initially: Vec::new(),
        facts: Vec::new(),
    };
    let mut r = References {
        space_room: Vec::with_capacity(spaces),
        node_space: Vec::new(),
        edges: d.edges,
        object_node: Vec::with_capacity(d.objects.len()),
        robot_node: 0,
        floor_rooms: Vec::with_capacity(d.floors.len()),
    };
    for (name, room) in d.spaces {
        r.space_room.push(check(room, rooms, "room")?);
        world.spaces.push(Space {
            name,
            room: String::new(),
        });
    }
    for &s in &d.nodes.spaces {
        check(s, spaces, "space")?;
    }
    r.node_space = d.nodes.spaces;
    for &(a, b) in &r.edges {
        check(a, nodes, "node")?;
        check(b, nodes, "node")?;
    }
    for (name, node) in d.objects {
        r.object_node.push(check(node, nodes, "node")?);
        world.objects.push(Object {
            name,
            node: String::new(),
        });
    }
    r.robot_node = check(d.robot.0, nodes, "node")?;
    for (name, list) in d.floors {
        for &room in &list {
            check(room, rooms, "room")?;
        }
        r.floor_rooms.push(list);
        world.floors.push(Floor {
            name,
            rooms: Vec::new(),
        });
    }
    Ok((world, r))
}
