//! HiPAWO on generated buildings: every plan replays valid (the checks of `hipawo
//! validate`), its distance is close to the shortest, and a plan is found exactly when
//! the object is reachable.

use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan};
use hipawo_refine::{PlanFile, Validated, Worlds, validate};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use petgraph::algo::dijkstra;
use petgraph::graph::{NodeIndex, UnGraph};
use std::path::Path;
use world_model::synthetic::{BuildingParams, building};
use world_model::world::{CheckedWorld, check_world};

fn domain() -> Hierarchy {
    load_hierarchy(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report"))
        .unwrap()
}

fn params(seed: u64) -> BuildingParams {
    // Sizes from tens to a few thousand nodes: every tenth seed a large building.
    let s = seed as usize;
    let large = s.is_multiple_of(10);
    BuildingParams {
        rooms: if large {
            (4 + s % 4, 3 + s % 3)
        } else {
            (1 + s % 5, 1 + (s / 5) % 4)
        },
        room_nodes: if large {
            (8 + s % 5, 7 + s % 4)
        } else {
            (2 + s % 7, 2 + (s / 3) % 6)
        },
        spaces_per_room: 1 + s % 4,
        seed,
        ..BuildingParams::default()
    }
}

/// The reference: shortest distances from the robot's start, by petgraph's Dijkstra.
fn shortest_from_start(w: &CheckedWorld) -> Vec<f64> {
    let n = w.world().nodes.len();
    let mut g = UnGraph::<(), f64>::with_capacity(n, w.world().edges.len());
    for _ in 0..n {
        g.add_node(());
    }
    for (a, b) in &w.world().edges {
        let (i, j) = (w.node(a).unwrap(), w.node(b).unwrap());
        let (p, q) = (&w.world().nodes[i], &w.world().nodes[j]);
        g.add_edge(
            NodeIndex::new(i),
            NodeIndex::new(j),
            ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt(),
        );
    }
    let start = w.node(&w.world().robot.node).unwrap();
    let d = dijkstra(&g, NodeIndex::new(start), None, |e| *e.weight());
    (0..n)
        .map(|i| d.get(&NodeIndex::new(i)).copied().unwrap_or(f64::INFINITY))
        .collect()
}

/// The plan of `r` checked as `hipawo validate` checks it; it must be valid.
fn validated(
    h: &Hierarchy,
    model: &WorldModel,
    r: &hipawo_refine::PlanReport,
    seed: u64,
) -> Validated {
    let file = PlanFile::of_report(r, &h.name);
    let worlds = Worlds {
        first: model,
        then: Vec::new(),
    };
    validate(h, &worlds, &file)
        .unwrap()
        .unwrap_or_else(|e| panic!("seed {seed}: the plan is not valid: {e}"))
}

/// Checks that a found plan executes under `hipawo validate`'s rules and reaches
/// `Reported(cup)`, and returns its distance over the shortest round trip (start → cup →
/// start), which must lie in [1, 1.10].
fn round_trip_ratio(
    h: &Hierarchy,
    model: &WorldModel,
    r: &hipawo_refine::PlanReport,
    to_cup: f64,
    seed: u64,
) -> f64 {
    assert_eq!(r.status, Status::Found, "seed {seed}: {:?}", r.reason);
    let done = validated(h, model, r, seed);
    let best = 2.0 * to_cup;
    let ratio = if best == 0.0 {
        1.0
    } else {
        done.distance / best
    };
    assert!(
        ratio >= 1.0 - 1e-9,
        "seed {seed}: shorter than the shortest? {ratio}"
    );
    assert!(
        ratio <= 1.10,
        "seed {seed}: {:.2} m against the shortest {best:.2} m",
        done.distance
    );
    ratio
}

#[test]
fn plans_are_valid_and_near_shortest() {
    let h = domain();
    let mut ratios = Vec::new();
    let mut sizes = Vec::new();
    for seed in 1..=120u64 {
        let world = check_world(building(&params(seed)), "generated").unwrap();
        let d = shortest_from_start(&world);
        let cup = world.node(&world.world().objects[0].node).unwrap();
        let model = WorldModel::new(world.clone());
        sizes.push(model.node_count());
        let goal = parse_goal("Reported(cup)", &model).unwrap();
        let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
        ratios.push(round_trip_ratio(&h, &model, &r, d[cup], seed));
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    sizes.sort_unstable();
    eprintln!(
        "{} worlds of {}..{} nodes: distance / shortest median {median:.4}, max {:.4}",
        ratios.len(),
        sizes[0],
        sizes[sizes.len() - 1],
        ratios[ratios.len() - 1]
    );
    assert!(median <= 1.02, "median {median}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(96))]

    /// Buildings with rooms cut off: HiPAWO finds a plan exactly when the cup is
    /// reachable from the robot's start, and otherwise proves there is none (`no_plan`,
    /// not a budget).
    #[test]
    fn found_exactly_when_reachable(
        seed in 0u64..1_000_000,
        rooms in (1usize..5, 1usize..4),
        nodes in (1usize..6, 1usize..6),
        spaces in 1usize..5,
        isolated in 0usize..3,
        diagonals in 0.0f64..0.5,
    ) {
        let p = BuildingParams {
            rooms,
            room_nodes: nodes,
            spaces_per_room: spaces,
            isolated_rooms: isolated,
            diagonals,
            seed,
            ..BuildingParams::default()
        };
        let world = check_world(building(&p), "generated").unwrap();
        let reachable = shortest_from_start(&world)
            [world.node(&world.world().objects[0].node).unwrap()]
            .is_finite();
        let model = WorldModel::new(world.clone());
        let goal = parse_goal("Reported(cup)", &model).unwrap();
        let h = domain();
        let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
        if reachable {
            proptest::prop_assert_eq!(r.status, Status::Found, "{:?}", r.reason);
            validated(&h, &model, &r, seed);
        } else {
            proptest::prop_assert_eq!(r.status, Status::NoPlan, "{:?}", r.reason);
        }
    }
}

#[test]
fn buildings_of_floors_plan_valid_and_near_shortest_with_four_levels() {
    let floors = load_hierarchy(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report-floors"),
    )
    .unwrap();
    assert_eq!(floors.levels.len(), 4);
    let mut ratios = Vec::new();
    for seed in 1..=24u64 {
        let p = BuildingParams {
            floors: 2 + seed as usize % 4,
            ..params(seed)
        };
        let world = check_world(building(&p), "generated").unwrap();
        assert_eq!(world.world().floors.len(), p.floors, "seed {seed}");
        let d = shortest_from_start(&world);
        let cup = world.node(&world.world().objects[0].node).unwrap();
        let model = WorldModel::new(world.clone());
        assert_eq!(
            model.levels[3].len(),
            p.floors,
            "seed {seed}: {:?}",
            model.splits
        );
        let goal = parse_goal("Reported(cup)", &model).unwrap();
        let r = plan(
            &floors,
            &model,
            &goal,
            PlannerKind::Hipawo,
            &Limits::default(),
        )
        .unwrap();
        assert_eq!(r.status, Status::Found, "seed {seed}: {:?}", r.reason);
        assert!(
            r.tree
                .as_ref()
                .is_some_and(|t| t.level == 3 && t.children.iter().any(|c| c.level == 3)),
            "seed {seed}: no L3 step"
        );
        ratios.push(round_trip_ratio(&floors, &model, &r, d[cup], seed));
    }
    ratios.sort_by(f64::total_cmp);
    eprintln!(
        "{} buildings of 2–5 floors: distance / shortest median {:.4}, max {:.4}",
        ratios.len(),
        ratios[ratios.len() / 2],
        ratios[ratios.len() - 1]
    );
}

#[test]
fn every_family_of_buildings_plans_valid_and_near_shortest() {
    use world_model::synthetic::{Family, family_building};
    let h = domain();
    let mut ratios = Vec::new();
    for family in Family::ALL {
        for seed in 1..=4u64 {
            let nodes = if seed == 4 { 1_600 } else { 400 };
            let world = check_world(family_building(family, nodes, seed), "generated").unwrap();
            let d = shortest_from_start(&world);
            let cup = world.node(&world.world().objects[0].node).unwrap();
            let model = WorldModel::new(world.clone());
            let goal = parse_goal("Reported(cup)", &model).unwrap();
            let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
            ratios.push(round_trip_ratio(&h, &model, &r, d[cup], seed));
        }
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    eprintln!(
        "{} buildings of every family: distance / shortest median {median:.4}, max {:.4}",
        ratios.len(),
        ratios[ratios.len() - 1]
    );
    assert!(median <= 1.02, "median {median}");
}
