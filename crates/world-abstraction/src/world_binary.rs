//! The binary form of the world file (`.hwb`): the same fields as the RON and JSON forms,
//! encoded with [postcard](https://docs.rs/postcard), for worlds of 10⁵ nodes that should
//! load in a few milliseconds rather than a tenth of a second.
//!
//! Layout: the eight bytes `HIPAWO-W`, a format version (one byte, now 1), then the
//! postcard encoding of the world (strings and lists length-prefixed, numbers as
//! varints, coordinates as IEEE doubles). Reading checks the header, decodes, refuses
//! trailing bytes, and then runs the same checks as for the text forms.

use crate::world::{Floor, Node, Object, Robot, Space, World};
use serde::{Deserialize, Serialize};

/// The first bytes of every binary world file.
pub const MAGIC: &[u8; 8] = b"HIPAWO-W";
/// The format version written, and the only one read.
pub const VERSION: u8 = 1;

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

/// The binary form of `world`.
pub fn encode(world: &World) -> Result<Vec<u8>, String> {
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
    out.push(VERSION);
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

/// The world in `bytes`, or what is wrong with them (not yet the world's own checks).
pub fn decode(bytes: &[u8]) -> Result<World, String> {
    let Some(rest) = bytes.strip_prefix(&MAGIC[..]) else {
        return Err(format!(
            "not a binary world file: it should start with `{}`",
            String::from_utf8_lossy(MAGIC)
        ));
    };
    match rest.first() {
        Some(&VERSION) => {}
        Some(v) => {
            return Err(format!(
                "binary world format version {v}; this hipawo reads version {VERSION}"
            ));
        }
        None => return Err("truncated binary world file: no format version".into()),
    }
    let (d, trailing): (Decoded, &[u8]) = postcard::take_from_bytes(&rest[1..])
        .map_err(|e| format!("corrupt or truncated binary world file: {e}"))?;
    match trailing.len() {
        0 => {}
        1 => return Err("corrupt binary world file: 1 byte after the world".into()),
        n => {
            return Err(format!(
                "corrupt binary world file: {n} bytes after the world"
            ));
        }
    }
    Ok(World {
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
    })
}
