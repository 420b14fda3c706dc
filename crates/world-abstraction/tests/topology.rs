//! The navigation graph of synthetic scenes and of the real maps.

use petgraph::algo::connected_components;
use std::path::Path;
use world_abstraction::gvd::GvdParams;
use world_abstraction::occupancy::{OccupancyGrid, load_map};
use world_abstraction::topology::{NodeGraph, NodeKind, node_graph};

const RES: f64 = 0.05;

/// A grid of obstacles with the given rectangles (x0, y0, x1, y1 in cells, exclusive) free.
fn scene(
    w: usize,
    h: usize,
    free: &[(usize, usize, usize, usize)],
    blocked: &[(usize, usize, usize, usize)],
) -> OccupancyGrid {
    let mut g = OccupancyGrid::filled(w, h, RES, 100);
    for &(x0, y0, x1, y1) in free {
        for y in y0..y1 {
            for x in x0..x1 {
                g.set(x, y, 0);
            }
        }
    }
    for &(x0, y0, x1, y1) in blocked {
        for y in y0..y1 {
            for x in x0..x1 {
                g.set(x, y, 100);
            }
        }
    }
    g
}

fn count(g: &NodeGraph, kind: NodeKind) -> usize {
    g.node_weights().filter(|n| n.kind == kind).count()
}

/// Every node and every straight edge keeps the robot radius from every occupied cell
/// (checked here by brute force: distance from points to the obstacle squares).
fn assert_clear(grid: &OccupancyGrid, g: &NodeGraph, radius: f64) {
    let obstacles: Vec<(f64, f64)> = (0..grid.height())
        .flat_map(|y| (0..grid.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| !grid.is_free(x, y))
        .map(|(x, y)| grid.cell_to_world(x as f64, y as f64))
        .collect();
    // Distance from a point to an obstacle cell (a square of side RES).
    let clearance = |px: f64, py: f64| {
        obstacles
            .iter()
            .map(|&(ox, oy)| {
                let dx = ((px - ox).abs() - RES / 2.0).max(0.0);
                let dy = ((py - oy).abs() - RES / 2.0).max(0.0);
                (dx * dx + dy * dy).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
            // The map's outside is an obstacle too.
            .min(px - grid.origin[0])
            .min(py - grid.origin[1])
            .min(grid.origin[0] + grid.width() as f64 * RES - px)
            .min(grid.origin[1] + grid.height() as f64 * RES - py)
    };
    for n in g.node_weights() {
        assert!(
            clearance(n.x, n.y) >= radius,
            "node at ({}, {}) has clearance {}",
            n.x,
            n.y,
            clearance(n.x, n.y)
        );
        assert!(n.clearance >= radius && n.clearance <= clearance(n.x, n.y) + 1e-9);
    }
    for e in g.edge_indices() {
        let (a, b) = g.edge_endpoints(e).unwrap();
        let (a, b) = (&g[a], &g[b]);
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let (x, y) = (a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            assert!(
                clearance(x, y) >= radius,
                "edge point ({x}, {y}) has clearance {}",
                clearance(x, y)
            );
        }
        let edge = &g[e];
        assert!(edge.clearance >= radius);
        assert!((edge.length - ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt()).abs() < 1e-9);
    }
}

#[test]
fn corridor_is_one_path() {
    // 1 m wide, 15 m long.
    let grid = scene(320, 40, &[(10, 10, 310, 30)], &[]);
    let p = GvdParams::default();
    let g = node_graph(&grid, &p);
    assert_eq!(connected_components(&g), 1);
    assert_eq!(count(&g, NodeKind::Junction), 0, "{g:?}");
    assert_eq!(count(&g, NodeKind::DeadEnd), 2);
    assert_eq!(g.edge_count(), g.node_count() - 1, "a path");
    // Nodes about every metre along the centre line.
    assert!((13..=17).contains(&g.node_count()), "{}", g.node_count());
    for n in g.node_weights() {
        assert!(
            (n.y - grid.cell_to_world(0.0, 19.5).1).abs() < 0.06,
            "off-centre node {n:?}"
        );
    }
    assert_clear(&grid, &g, p.robot_radius);
}

#[test]
fn t_junction_has_one_junction() {
    let grid = scene(320, 200, &[(10, 10, 310, 30), (150, 30, 170, 190)], &[]);
    let p = GvdParams::default();
    let g = node_graph(&grid, &p);
    assert_eq!(connected_components(&g), 1);
    assert_eq!(count(&g, NodeKind::Junction), 1);
    assert_eq!(count(&g, NodeKind::DeadEnd), 3);
    assert_eq!(g.edge_count(), g.node_count() - 1, "a tree");
    assert_clear(&grid, &g, p.robot_radius);
}

#[test]
fn two_rooms_joined_by_a_door() {
    // Two 4 m × 4 m rooms; a 0.8 m door in the 0.2 m wall between them.
    let grid = scene(
        180,
        90,
        &[(5, 5, 85, 85), (89, 5, 169, 85), (85, 37, 89, 53)],
        &[],
    );
    let p = GvdParams::default();
    let g = node_graph(&grid, &p);
    assert_eq!(connected_components(&g), 1);
    let wall = grid.cell_to_world(87.0, 0.0).0;
    let crosses = g.edge_indices().any(|e| {
        let (a, b) = g.edge_endpoints(e).unwrap();
        (g[a].x - wall) * (g[b].x - wall) < 0.0
    });
    assert!(crosses, "an edge passes through the door");
    assert!(g.node_weights().any(|n| n.x < wall) && g.node_weights().any(|n| n.x > wall));
    assert_clear(&grid, &g, p.robot_radius);
}

#[test]
fn pillar_in_a_hall_makes_a_loop() {
    // A 6 m hall with a 1.5 m pillar in the middle.
    let grid = scene(130, 130, &[(5, 5, 125, 125)], &[(50, 50, 80, 80)]);
    let p = GvdParams::default();
    let g = node_graph(&grid, &p);
    assert_eq!(connected_components(&g), 1);
    // One independent cycle: around the pillar.
    assert_eq!(
        g.edge_count() + 1,
        g.node_count() + 1,
        "cycle rank 1: {} edges, {} nodes",
        g.edge_count(),
        g.node_count()
    );
    assert_clear(&grid, &g, p.robot_radius);
}

#[test]
fn narrow_gap_is_not_crossed() {
    // Two rooms joined by a 0.3 m slit: too narrow for a 0.2 m radius robot.
    let grid = scene(
        180,
        90,
        &[(5, 5, 85, 85), (89, 5, 169, 85), (85, 42, 89, 48)],
        &[],
    );
    let g = node_graph(&grid, &GvdParams::default());
    assert_eq!(connected_components(&g), 2);
}

#[test]
fn real_maps_give_clear_graphs() {
    for name in [
        "ipa_lab_ipa",
        "ipa_lab_intel",
        "ipa_freiburg79",
        "aws_small_house",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../maps")
            .join(name)
            .join("map.yaml");
        let grid = load_map(&path).unwrap();
        let p = GvdParams::default();
        let g = node_graph(&grid, &p);
        assert!(g.node_count() > 20, "{name}: {} nodes", g.node_count());
        for n in g.node_weights() {
            assert!(grid.is_free(n.cell.0, n.cell.1));
            assert!(n.clearance >= p.robot_radius, "{name}: {n:?}");
        }
        for e in g.edge_weights() {
            assert!(e.clearance >= p.robot_radius, "{name}: {e:?}");
        }
        eprintln!(
            "{name}: {} nodes, {} edges, {} components",
            g.node_count(),
            g.edge_count(),
            connected_components(&g)
        );
    }
}

/// The graphs `world build` makes of the shared maps, furnished or not, with shortcuts and
/// without: no dead-end branch shorter than the clearance at its junction, no node outside
/// the largest piece of the graph but where the free space at the robot's radius is
/// itself apart (bridges join the rest), no two nodes in one cell.
#[test]
fn built_graphs_have_no_spurs_and_no_stranded_nodes_where_the_robot_fits() {
    use world_abstraction::build::build_world;
    use world_abstraction::distance::DistanceField;
    use world_abstraction::occupancy::{Mode, load_image};
    use world_abstraction::quality::{QualityParams, measure};
    use world_abstraction::segmentation::SegmentationParams;
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps");
    for (name, furnished) in [
        ("ipa_lab_ipa", Some("lab_ipa_furnitures.png")),
        ("ipa_lab_intel", Some("lab_intel_furnitures.png")),
        ("ipa_freiburg79", Some("Freiburg79_scan_furnitures.png")),
        ("aws_small_house", None),
    ] {
        let plain = load_map(&maps.join(name).join("map.yaml")).unwrap();
        let mut grids = vec![(name.to_owned(), plain.clone())];
        if let Some(f) = furnished {
            let mut furn = load_image(
                &maps.join(name).join(f),
                Mode::Trinary,
                false,
                0.0197,
                0.0197,
            )
            .unwrap();
            furn.resolution = plain.resolution;
            furn.origin = plain.origin;
            grids.push((format!("{name} (furnished)"), furn));
        }
        // By default, and with the GVD's edges alone (no shortcut joins a dead end).
        let gvd_only = GvdParams {
            shortcut_length: 0.0,
            ..GvdParams::default()
        };
        let builds = grids
            .iter()
            .flat_map(|g| [(g, GvdParams::default()), (g, gvd_only)]);
        for ((label, grid), params) in builds {
            let built = build_world(grid, &params, &SegmentationParams::default(), None).unwrap();
            let field = DistanceField::of_free_space(grid);
            let q = measure(
                grid,
                &field,
                &built.graph,
                &QualityParams {
                    robot_radius: params.robot_radius,
                    sources: 0,
                    coverage_samples: 0,
                    ..QualityParams::default()
                },
            );
            assert_eq!(q.short_spurs, 0, "{label}");
            assert_eq!(q.stranded, q.stranded_apart, "{label}");
            // Paths that leave a large cluster of the skeleton share cells: they share
            // their nodes there too, so no two nodes are in one cell and no edge is
            // shorter than a cell.
            assert_eq!(q.crowded.1, 0, "{label}: {:?}", q.crowded);
            for e in built.graph.edge_weights() {
                assert!(e.length >= grid.resolution * 0.999, "{label}: {e:?}");
            }
        }
    }
}

/// Components (8-connected) of the cells with at least `min_sq` squared clearance, each
/// given as a representative label per cell (usize::MAX outside).
fn clear_space_labels(
    field: &world_abstraction::distance::DistanceField,
    min_sq: u64,
) -> Vec<usize> {
    let (w, h) = (field.width(), field.height());
    let mut label = vec![usize::MAX; w * h];
    let mut next = 0;
    for start in 0..w * h {
        if label[start] != usize::MAX || field.squared(start % w, start / w) < min_sq {
            continue;
        }
        label[start] = next;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let j = ny as usize * w + nx as usize;
                    if label[j] == usize::MAX && field.squared(nx as usize, ny as usize) >= min_sq {
                        label[j] = next;
                        stack.push(j);
                    }
                }
            }
        }
        next += 1;
    }
    label
}

#[test]
fn one_connected_graph_per_free_region_on_real_maps() {
    use std::collections::{HashMap, HashSet};
    use world_abstraction::distance::DistanceField;
    for name in [
        "ipa_lab_ipa",
        "ipa_lab_intel",
        "ipa_freiburg79",
        "aws_small_house",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../maps")
            .join(name)
            .join("map.yaml");
        let grid = load_map(&path).unwrap();
        let p = GvdParams::default();
        let g = node_graph(&grid, &p);
        let field = DistanceField::of_free_space(&grid);
        let floor = p.robot_radius / grid.resolution + 1.5;
        let labels = clear_space_labels(&field, (floor * floor).ceil() as u64);
        // Graph component of each node, and the free region it stands in.
        let mut uf = petgraph::unionfind::UnionFind::<usize>::new(g.node_count());
        for e in g.edge_indices() {
            let (a, b) = g.edge_endpoints(e).unwrap();
            uf.union(a.index(), b.index());
        }
        let mut region_of_component: HashMap<usize, usize> = HashMap::new();
        let mut components_of_region: HashMap<usize, HashSet<usize>> = HashMap::new();
        for n in g.node_indices() {
            let c = uf.find(n.index());
            let (x, y) = g[n].cell;
            let region = labels[y * grid.width() + x];
            assert_ne!(
                region,
                usize::MAX,
                "{name}: node outside the robot's free space"
            );
            let r = *region_of_component.entry(c).or_insert(region);
            assert_eq!(
                r, region,
                "{name}: one graph component spans two free regions"
            );
            components_of_region.entry(region).or_default().insert(c);
        }
        for (region, comps) in &components_of_region {
            assert_eq!(
                comps.len(),
                1,
                "{name}: free region {region} holds {} graph components",
                comps.len()
            );
        }
        eprintln!(
            "{name}: {} free regions with nodes, {} graph components",
            components_of_region.len(),
            connected_components(&g)
        );
    }
}

#[test]
fn shortcuts_keep_the_robot_radius_too() {
    // Two halls with pillars and an L-shaped room, joined by doors: the world
    // `hipawo world build` makes, with its shortcuts, checked edge by edge.
    let grid = scene(
        260,
        140,
        &[
            (5, 5, 120, 135),
            (125, 5, 255, 60),
            (125, 60, 180, 135),
            (120, 20, 125, 40),
            (150, 60, 170, 65),
        ],
        &[(40, 40, 60, 60), (70, 90, 85, 110), (200, 20, 215, 35)],
    );
    let p = GvdParams::default();
    let built = world_abstraction::build::build_world(
        &grid,
        &p,
        &world_abstraction::segmentation::SegmentationParams::default(),
        None,
    )
    .unwrap();
    let gvd_only = node_graph(&grid, &p);
    assert!(
        built.graph.edge_count() > gvd_only.edge_count(),
        "{} edges, the GVD's {}",
        built.graph.edge_count(),
        gvd_only.edge_count()
    );
    assert_clear(&grid, &built.graph, p.robot_radius);
}

/// A segment's clearance against the obstacle squares, where it asks for the robot's
/// radius: never above the segment's true distance to the nearest square (sampled densely
/// by brute force), refused only when that distance is within the sampling's slack of the
/// radius, and accepted wherever the cell-by-cell bound of `segment_clearance` is — and
/// where it is not but the squares keep the radius.
#[test]
fn segment_clearance_at_least_is_a_bound_against_the_squares_and_refuses_only_near_them() {
    use world_abstraction::distance::DistanceField;
    use world_abstraction::topology::{segment_clearance, segment_clearance_at_least};
    // Scattered obstacle cells and a wall with gaps.
    let obstacle =
        |x: usize, y: usize| (x * 7 + y * 11).is_multiple_of(97) || (y == 30 && x % 12 < 3);
    let (w, h) = (48, 40);
    let field = DistanceField::compute(w, h, obstacle);
    let square = |(x, y): (f64, f64)| {
        let mut best = f64::INFINITY;
        for sy in -1..=h as i64 {
            for sx in -1..=w as i64 {
                let outside = sx < 0 || sy < 0 || sx >= w as i64 || sy >= h as i64;
                if outside || obstacle(sx as usize, sy as usize) {
                    let dx = ((sx as f64 - x).abs() - 0.5).max(0.0);
                    let dy = ((sy as f64 - y).abs() - 0.5).max(0.0);
                    best = best.min(dx.hypot(dy));
                }
            }
        }
        best
    };
    let (mut accepted, mut refused, mut tighter) = (0, 0, 0);
    for (i, a) in [(3, 3), (10, 20), (24, 5), (40, 35), (2, 37), (30, 28)]
        .into_iter()
        .enumerate()
    {
        for b in [(45, 2), (12, 33), (20, 20), (44, 38), (5, 15), (33, 10)]
            .into_iter()
            .skip(i % 2)
        {
            let len = ((a.0 as f64 - b.0 as f64).hypot(a.1 as f64 - b.1 as f64) * 64.0) as usize;
            let truth = (0..=len.max(1))
                .map(|k| {
                    let t = k as f64 / len.max(1) as f64;
                    square((
                        a.0 as f64 + t * (b.0 as f64 - a.0 as f64),
                        a.1 as f64 + t * (b.1 as f64 - a.1 as f64),
                    ))
                })
                .fold(f64::INFINITY, f64::min);
            for least in [0.5, 1.0, 1.5, 2.5] {
                match segment_clearance_at_least(&field, a, b, least) {
                    Some(c) => {
                        accepted += 1;
                        tighter += usize::from(segment_clearance(&field, a, b) < least);
                        assert!(
                            c >= least && c <= truth + 1e-9,
                            "{a:?}–{b:?}: {c} against {truth}"
                        );
                    }
                    None => {
                        refused += 1;
                        assert!(
                            truth < least + 0.13,
                            "{a:?}–{b:?} refused at {least}: {truth}"
                        );
                        assert!(segment_clearance(&field, a, b) < least);
                    }
                }
            }
        }
    }
    // Some are accepted only for the squares measured: the cell-by-cell bound refuses them.
    assert!(
        tighter > 0 && refused > 0,
        "{accepted} accepted ({tighter} below the cell-by-cell bound), {refused} refused"
    );
}
