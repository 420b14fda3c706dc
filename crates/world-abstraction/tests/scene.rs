//! Obstacle scenes: rasterisation, errors, and the navigation graph checked against the
//! exact geometry of the shapes (not the raster).

use parry2d::math::{Pose, Vector};
use parry2d::shape::Segment;
use petgraph::algo::connected_components;
use petgraph::visit::EdgeRef;
use std::path::Path;
use world_abstraction::build::build_world;
use world_abstraction::gvd::GvdParams;
use world_abstraction::scene::{Scene, load_scene, parse_scene, rasterise};
use world_abstraction::segmentation::SegmentationParams;

fn office() -> (Scene, std::path::PathBuf) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/scenes/office.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    (parse_scene(&text, &path).unwrap(), path)
}

/// Distance from a point or a segment to the nearest obstacle, by parry2d on the shapes.
fn exact_clearance(scene: &Scene, a: (f64, f64), b: (f64, f64)) -> f64 {
    let seg = Segment::new(
        Vector::new(a.0 as f32, a.1 as f32),
        Vector::new(b.0 as f32, b.1 as f32),
    );
    let mut best = f64::INFINITY;
    for o in &scene.obstacles {
        let (shape, pose) = o.shape();
        let d = parry2d::query::distance(&pose, shape.as_ref(), &Pose::IDENTITY, &seg).unwrap();
        best = best.min(f64::from(d.distance));
        // A segment inside a polygon is at distance 0 from nothing on its outline.
        if o.contains(a.0, a.1) || o.contains(b.0, b.1) {
            best = 0.0;
        }
    }
    // The map's border is a wall too.
    let (x0, y0) = scene.origin;
    let (x1, y1) = (x0 + scene.size.0, y0 + scene.size.1);
    for p in [a, b] {
        best = best.min((p.0 - x0).min(x1 - p.0).min(p.1 - y0).min(y1 - p.1));
    }
    best
}

#[test]
fn the_office_scene_gives_its_rooms_and_keeps_the_robot_off_every_shape() {
    let (scene, _) = office();
    let grid = rasterise(&scene);
    assert_eq!((grid.width(), grid.height()), (240, 160));
    let params = GvdParams::default();
    let built = build_world(&grid, &params, &SegmentationParams::default(), None).unwrap();
    // Five rooms and the corridor.
    assert_eq!(built.world.rooms.len(), 6, "{:?}", built.world.rooms);
    assert_eq!(connected_components(&built.graph), 1);
    for n in built.graph.node_weights() {
        let d = exact_clearance(&scene, (n.x, n.y), (n.x, n.y));
        assert!(
            d >= params.robot_radius,
            "node at ({}, {}) is {d} m from an obstacle",
            n.x,
            n.y
        );
    }
    for e in built.graph.edge_references() {
        let (a, b) = (&built.graph[e.source()], &built.graph[e.target()]);
        let d = exact_clearance(&scene, (a.x, a.y), (b.x, b.y));
        assert!(
            d >= params.robot_radius,
            "edge ({}, {})–({}, {}) passes {d} m from an obstacle",
            a.x,
            a.y,
            b.x,
            b.y
        );
    }
}

#[test]
fn a_wall_thinner_than_a_cell_still_blocks() {
    // A 1 cm wall across a 2 m × 1 m map at 5 cm cells, off the cell boundaries.
    let scene = parse_scene(
        "(resolution: 0.05, size: (2.0, 1.0), obstacles: [Wall(from: (1.013, 0.0), to: (1.013, 1.0), thickness: 0.01)])",
        Path::new("thin.ron"),
    )
    .unwrap();
    let grid = rasterise(&scene);
    for y in 0..grid.height() {
        assert!(!grid.is_free(20, y), "row {y} is open");
    }
    assert!(grid.is_free(19, 10) && grid.is_free(21, 10));
}

#[test]
fn shapes_land_where_they_are_drawn() {
    let scene = parse_scene(
        "(resolution: 0.1, origin: (-1.0, 2.0), size: (4.0, 2.0), obstacles: [
            Disc(centre: (0.0, 3.0), radius: 0.3),
            Box(centre: (2.0, 3.0), size: (0.4, 1.0), angle: 90.0),
            Polygon([(2.5, 2.0), (3.0, 2.0), (3.0, 4.0)]),
        ])",
        Path::new("shapes.ron"),
    )
    .unwrap();
    let grid = rasterise(&scene);
    let occupied = |x: f64, y: f64| {
        let (i, j) = (((x + 1.0) / 0.1) as usize, ((y - 2.0) / 0.1) as usize);
        !grid.is_free(i, j)
    };
    // The disc at its centre and not 0.5 m away.
    assert!(occupied(0.0, 3.0) && !occupied(0.55, 3.0));
    // The box turned a quarter: 1 m wide along x, 0.4 m along y.
    assert!(occupied(2.45, 3.05) && !occupied(2.05, 3.35));
    // Inside the triangle, and outside its slanted side.
    assert!(occupied(2.95, 3.5) && !occupied(2.6, 3.5));
}

#[test]
fn scene_errors_name_the_file_and_the_obstacle() {
    let bad = parse_scene(
        "(\n  resolution: 0.05,\n  size: (2.0, 1.0),\n  obstacles: [\n    Disc(centre: (1.0, 0.5), radius: 0.2),\n    Disc(centre: (1.0, 0.5), radius: -0.2),\n  ],\n)",
        Path::new("bad.ron"),
    )
    .unwrap_err();
    assert_eq!((bad.line, bad.column), (6, 5), "{bad}");
    assert!(
        bad.to_string()
            .starts_with("bad.ron:6:5: obstacle 2 (Disc): its radius"),
        "{bad}"
    );
    let syntax = parse_scene(
        "(resolution: 0.05, size: (2.0, 1.0), obstacles: [Circle(r: 1.0)])",
        Path::new("s.ron"),
    )
    .unwrap_err();
    assert_eq!(syntax.line, 1, "{syntax}");
    assert!(syntax.column > 1, "{syntax}");
    let huge = parse_scene(
        "(resolution: 0.0001, size: (10000.0, 10000.0))",
        Path::new("h.ron"),
    )
    .unwrap_err();
    assert!(huge.to_string().contains("cells"), "{huge}");
    // Found by `cargo xtask fuzz --target scene`: a size this large overflowed the cell
    // count (a panic) before it was refused.
    let vast = parse_scene(
        "(resolution: 0.05, size: (12.0, 1e200))",
        Path::new("v.ron"),
    )
    .unwrap_err();
    assert!(vast.to_string().contains("cells"), "{vast}");
    let missing = load_scene(Path::new("/nonexistent/scene.ron")).unwrap_err();
    assert!(
        missing
            .to_string()
            .starts_with("/nonexistent/scene.ron: cannot read"),
        "{missing}"
    );
}
