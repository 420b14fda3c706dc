//! A world's node graph as the nav2 Route Server's GeoJSON graph (`hipawo world export
//! --format nav2-route`).
//!
//! A `FeatureCollection` in the world's frame (`map`, metres): each node a `Point` feature
//! with an `id` (its position in the world file) and, in `metadata`, its name, space and
//! room; each edge two `MultiLineString` features, one each way (the Route Server's edges
//! are directed), with `startid`, `endid` and its length as `cost`. Ids are unique across
//! nodes and edges: the edges' follow the nodes'.

use crate::world::CheckedWorld;
use serde_json::{Value, json};

/// The GeoJSON text of `world`'s graph.
pub fn route_graph_geojson(world: &CheckedWorld) -> String {
    let w = world.world();
    let room_of = |space: &str| {
        w.spaces
            .iter()
            .find(|s| s.name == space)
            .map_or("", |s| s.room.as_str())
    };
    let mut features: Vec<Value> = w
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            json!({
                "type": "Feature",
                "properties": {
                    "id": i,
                    "frame": "map",
                    "metadata": {"name": n.name, "space": n.space, "room": room_of(&n.space)},
                },
                "geometry": {"type": "Point", "coordinates": [n.x, n.y]},
            })
        })
        .collect();
    let mut id = w.nodes.len();
    for (a, b) in &w.edges {
        let (i, j) = (
            world.node(a).expect("a checked edge's node"),
            world.node(b).expect("a checked edge's node"),
        );
        let (p, q) = (&w.nodes[i], &w.nodes[j]);
        let length = (q.x - p.x).hypot(q.y - p.y);
        for (s, e, from, to) in [(i, j, p, q), (j, i, q, p)] {
            features.push(json!({
                "type": "Feature",
                "properties": {"id": id, "startid": s, "endid": e, "cost": length},
                "geometry": {
                    "type": "MultiLineString",
                    "coordinates": [[[from.x, from.y], [to.x, to.y]]],
                },
            }));
            id += 1;
        }
    }
    let graph = json!({"type": "FeatureCollection", "name": "graph", "features": features});
    serde_json::to_string_pretty(&graph).expect("a graph serializes")
}
