//! A world's rooms and spaces with their topology, as JSON (`hipawo world export --format
//! rooms-json`): for each room and each space its nodes' bounding box and the convex hull
//! of its nodes (area in square metres), a reachable centre (its node nearest the nodes'
//! centroid), its entry nodes (those with an edge to another space or room), and the
//! doors: each edge between two rooms, with its nodes and position.

use crate::world::CheckedWorld;
use serde_json::{Value, json};
use std::collections::BTreeMap;

/// The JSON text of `world`'s rooms, spaces and doors.
pub fn rooms_json(world: &CheckedWorld) -> String {
    let w = world.world();
    let room_of_space: BTreeMap<&str, &str> = w
        .spaces
        .iter()
        .map(|s| (s.name.as_str(), s.room.as_str()))
        .collect();
    let room_of = |node: usize| room_of_space[w.nodes[node].space.as_str()];
    let mut crossing: Vec<(usize, usize)> = Vec::new();
    let mut entry_space = vec![false; w.nodes.len()];
    let mut entry_room = vec![false; w.nodes.len()];
    for (a, b) in &w.edges {
        let (i, j) = (
            world.node(a).expect("a checked edge's node"),
            world.node(b).expect("a checked edge's node"),
        );
        if w.nodes[i].space != w.nodes[j].space {
            entry_space[i] = true;
            entry_space[j] = true;
        }
        if room_of(i) != room_of(j) {
            entry_room[i] = true;
            entry_room[j] = true;
            crossing.push((i, j));
        }
    }
    let element = |name: &str, members: &[usize], entries: &[bool]| -> Value {
        let points: Vec<(f64, f64)> = members
            .iter()
            .map(|&i| (w.nodes[i].x, w.nodes[i].y))
            .collect();
        let (cx, cy) = centroid(&points);
        let centre = members
            .iter()
            .min_by(|&&a, &&b| {
                let d = |i: usize| (w.nodes[i].x - cx).hypot(w.nodes[i].y - cy);
                d(a).total_cmp(&d(b))
            })
            .map(|&i| w.nodes[i].name.as_str());
        let (lo, hi) = bounds(&points);
        json!({
            "name": name,
            "nodes": members.len(),
            "bounding_box": {"min": [lo.0, lo.1], "max": [hi.0, hi.1]},
            "hull_area_m2": hull_area(&points),
            "centre": centre,
            "entry_nodes": members.iter().filter(|&&i| entries[i]).map(|&i| w.nodes[i].name.as_str()).collect::<Vec<_>>(),
        })
    };
    let spaces: Vec<Value> = w
        .spaces
        .iter()
        .map(|s| {
            let members: Vec<usize> = (0..w.nodes.len())
                .filter(|&i| w.nodes[i].space == s.name)
                .collect();
            let mut v = element(&s.name, &members, &entry_space);
            v["room"] = json!(s.room);
            v
        })
        .collect();
    let rooms: Vec<Value> = w
        .rooms
        .iter()
        .map(|r| {
            let members: Vec<usize> = (0..w.nodes.len()).filter(|&i| room_of(i) == r).collect();
            let mut v = element(r, &members, &entry_room);
            v["spaces"] = json!(
                w.spaces
                    .iter()
                    .filter(|s| &s.room == r)
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
            );
            v
        })
        .collect();
    let doors: Vec<Value> = crossing
        .iter()
        .map(|&(i, j)| {
            let (p, q) = (&w.nodes[i], &w.nodes[j]);
            json!({
                "rooms": [room_of(i), room_of(j)],
                "nodes": [p.name, q.name],
                "position": [(p.x + q.x) / 2.0, (p.y + q.y) / 2.0],
            })
        })
        .collect();
    let out = json!({"frame": "map", "rooms": rooms, "spaces": spaces, "doors": doors});
    serde_json::to_string_pretty(&out).expect("rooms serialize")
}

fn centroid(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len().max(1) as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    (sx / n, sy / n)
}

fn bounds(points: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    points.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                (lo.0.min(p.0), lo.1.min(p.1)),
                (hi.0.max(p.0), hi.1.max(p.1)),
            )
        },
    )
}

/// The area of the convex hull of `points` (0 for fewer than three, or collinear ones).
fn hull_area(points: &[(f64, f64)]) -> f64 {
    let mut p: Vec<(f64, f64)> = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return 0.0;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    // Andrew's monotone chain.
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let n = hull.len();
    (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

#[cfg(test)]
mod tests {
    use super::hull_area;

    #[test]
    fn hull_areas() {
        let square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (1.0, 1.0)];
        assert!((hull_area(&square) - 4.0).abs() < 1e-12);
        assert_eq!(hull_area(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]), 0.0);
        assert_eq!(hull_area(&[(0.0, 0.0)]), 0.0);
    }
}
