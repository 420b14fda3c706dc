//! Spaces from a semantics file: one room split into a kitchen and a living room.

use std::path::Path;
use world_abstraction::build::build_world;
use world_abstraction::gvd::GvdParams;
use world_abstraction::occupancy::OccupancyGrid;
use world_abstraction::segmentation::SegmentationParams;
use world_abstraction::semantics::parse_semantics;
use world_model::world::parse_world;

/// A 6 m × 3 m room (x 0.25–6.25 m) and a 3 m × 3 m one (x 6.45–9.45 m), joined by a
/// 0.8 m door.
fn two_rooms() -> OccupancyGrid {
    let mut g = OccupancyGrid::filled(200, 70, 0.05, 100);
    for y in 5..65 {
        for x in 5..189 {
            if !(125..129).contains(&x) || (27..43).contains(&y) {
                g.set(x, y, 0);
            }
        }
    }
    g
}

const SEMANTICS: &str = r#"(
    regions: [
        (name: "kitchen", polygon: [(0.0, 0.0), (3.2, 0.0), (3.2, 3.5), (0.0, 3.5)]),
        (name: "living", polygon: [(3.2, 0.0), (6.3, 0.0), (6.3, 3.5), (3.2, 3.5)]),
    ],
    objects: [(name: "cup", x: 1.0, y: 1.5)],
    robot: Some((x: 8.0, y: 1.75, heading: 180.0)),
)"#;

/// The world built from [`two_rooms`] with the semantics file `text`.
fn two_rooms_with(text: &str) -> world_abstraction::build::BuiltWorld {
    let sem = parse_semantics(text, Path::new("s.ron")).unwrap();
    build_world(
        &two_rooms(),
        &GvdParams::default(),
        &SegmentationParams::default(),
        Some(&sem),
    )
    .unwrap()
}

/// The room of space `space`, if the world has that space.
fn room_of(w: &world_model::world::World, space: &str) -> Option<String> {
    w.spaces
        .iter()
        .find(|s| s.name == space)
        .map(|s| s.room.clone())
}

#[test]
fn a_room_split_by_its_objects() {
    let built = two_rooms_with(SEMANTICS);
    let w = &built.world;
    let room_of = |space: &str| room_of(w, space);
    assert_eq!(w.rooms.len(), 2, "{w:?}");
    assert!(
        room_of("kitchen").is_some() && room_of("kitchen") == room_of("living"),
        "kitchen and living room share a room"
    );
    let space_of_node = |name: &str| {
        w.nodes
            .iter()
            .find(|n| n.name == name)
            .unwrap()
            .space
            .clone()
    };
    assert_eq!(space_of_node(&w.objects[0].node), "kitchen");
    let robot_space = space_of_node(&w.robot.node);
    assert!(robot_space != "kitchen" && robot_space != "living");
    assert_ne!(room_of(&robot_space), room_of("kitchen"));
    assert_eq!(w.robot.heading, 180.0);
    // The world passes the world-file checks, and kitchen and living room meet at entry nodes.
    let text = ron::ser::to_string(w).unwrap();
    let checked = parse_world(&text, world_model::world::Format::Ron, Path::new("w.ron")).unwrap();
    let entry_spaces: std::collections::BTreeSet<String> = checked
        .entry_nodes()
        .iter()
        .map(|&i| w.nodes[i].space.clone())
        .collect();
    assert!(
        entry_spaces.contains("kitchen") && entry_spaces.contains("living"),
        "{entry_spaces:?}"
    );
}

#[test]
fn semantics_errors() {
    let e = parse_semantics(
        "(regions: [(name: \"a\", polygon: [(0.0, 0.0)])])",
        Path::new("s.ron"),
    )
    .unwrap_err();
    assert!(
        e.message.contains("at least 3 corners") && e.line == 1 && e.column == 19,
        "{e}"
    );
    let e = parse_semantics("(\n  regions: [],\n  objets: [],\n)", Path::new("s.ron")).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    let far = SEMANTICS.replace(
        "(3.2, 0.0), (6.3, 0.0), (6.3, 3.5), (3.2, 3.5)",
        "(20.0, 20.0), (21.0, 20.0), (21.0, 21.0)",
    );
    let sem = parse_semantics(&far, Path::new("s.ron")).unwrap();
    let err = build_world(
        &two_rooms(),
        &GvdParams::default(),
        &SegmentationParams::default(),
        Some(&sem),
    )
    .unwrap_err();
    assert!(
        matches!(&err, world_abstraction::build::BuildError::Semantics(m) if m.contains("region `living` contains no node")),
        "{err}"
    );
}

#[test]
fn a_room_split_by_marked_objects() {
    // The same two rooms, no regions: a fridge marks the west end of the large room as
    // the kitchen, a sofa its east end as the living room.
    let built = two_rooms_with(
        r#"(objects: [
            (name: "fridge", x: 0.8, y: 1.5, space: Some("kitchen")),
            (name: "sofa", x: 5.6, y: 1.5, space: Some("living")),
            (name: "cup", x: 1.0, y: 1.0),
        ])"#,
    );
    let w = &built.world;
    let room_of = |space: &str| room_of(w, space);
    assert_eq!(w.rooms.len(), 2, "{w:?}");
    assert!(
        room_of("kitchen").is_some() && room_of("kitchen") == room_of("living"),
        "{w:?}"
    );
    // Every node of that room is in the kitchen or the living room, west of east.
    let big = room_of("kitchen").unwrap();
    let (mut west, mut east) = (f64::NEG_INFINITY, f64::INFINITY);
    for n in &w.nodes {
        if room_of(&n.space).as_deref() == Some(big.as_str()) {
            match n.space.as_str() {
                "kitchen" => west = west.max(n.x),
                "living" => east = east.min(n.x),
                other => panic!("node {} in {other}", n.name),
            }
        }
    }
    assert!(
        west < east,
        "kitchen up to x = {west}, living room from x = {east}"
    );
    // The room's default space is gone (no node left in it); the other room keeps its.
    assert_eq!(w.spaces.len(), 3, "{:?}", w.spaces);
    // The world passes the world-file checks.
    let text = ron::ser::to_string(w).unwrap();
    parse_world(&text, world_model::world::Format::Ron, Path::new("w.ron")).unwrap();
    // The labels image agrees: a cell at the fridge is the kitchen's, at the sofa the
    // living room's (ids are 1-based space indices).
    let id = |name: &str| w.spaces.iter().position(|s| s.name == name).unwrap() as u16 + 1;
    let at = |x: f64, y: f64| built.space_of_cell[(y / 0.05) as usize * 200 + (x / 0.05) as usize];
    assert_eq!(at(0.8, 1.5), id("kitchen"));
    assert_eq!(at(5.6, 1.5), id("living"));
}
