//! The order in which a goal's literals are served is the planner's: on random tidying
//! tasks of 2–4 objects on buildings of at most 200 nodes, the plan's travelled distance
//! is within 1.10× of the best order's — found here by brute force, each order planned
//! literal after literal — and within 1.02× at the median.
//!
//! `cargo test -p hipawo-refine --test goal_order -- --nocapture` prints the figures.

use ec_logic::Term;
use hipawo_refine::{
    Limits, PlanFile, PlannerKind, Status, TaskState, Worlds, parse_goal, plan, plan_from,
    start_state, validate,
};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use std::path::Path;
use world_model::synthetic::{BuildingParams, building};
use world_model::world::check_world;

/// Metres the `Goto`s of `primitives` drive (their distances are whole centimetres).
fn driven(primitives: &[Term]) -> f64 {
    primitives
        .iter()
        .filter(|p| p.functor().is_some_and(|(f, _)| f.as_str() == "Goto"))
        .map(|p| p.args()[1].as_int().unwrap() as f64 / 100.0)
        .sum()
}

fn permutations(n: usize) -> Vec<Vec<usize>> {
    if n == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for p in permutations(n - 1) {
        for i in 0..=p.len() {
            let mut q = p.clone();
            q.insert(i, n - 1);
            out.push(q);
        }
    }
    out
}

/// The distance of serving `literals` in `order`, each planned alone from where the last
/// left the robot (tidying one object leaves the others where they are: checked at the
/// end).
fn in_order(
    h: &Hierarchy,
    model: &WorldModel,
    literals: &[String],
    order: &[usize],
    start: &TaskState,
) -> f64 {
    let mut state = start.clone();
    let mut total = 0.0;
    for &i in order {
        let goal = parse_goal(&literals[i], model).unwrap();
        let r = plan_from(
            h,
            model,
            &goal,
            PlannerKind::Hipawo,
            &Limits::default(),
            &state,
        )
        .unwrap();
        assert_eq!(r.status, Status::Found, "{}: {:?}", literals[i], r.reason);
        total += driven(&r.primitives);
        state = r.end;
    }
    for l in literals {
        let f = ec_logic::ground::parse_ground_atom(l).unwrap();
        assert!(
            state.fluents.contains(&f),
            "{l} no longer holds after {order:?}"
        );
    }
    total
}

#[test]
fn the_goal_order_is_near_the_best() {
    let h =
        load_hierarchy(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/tidy")).unwrap();
    let mut ratios = Vec::new();
    for seed in 1..=24u64 {
        let s = seed as usize;
        let objects = 2 + s % 3;
        let p = BuildingParams {
            rooms: (2 + s % 3, 2 + (s / 3) % 2),
            room_nodes: (3 + s % 2, 3 + (s / 2) % 2),
            spaces_per_room: 1 + s % 2,
            objects,
            seed,
            ..BuildingParams::default()
        };
        let world = check_world(building(&p), "generated").unwrap();
        let nodes = world.world().nodes.len();
        assert!(nodes <= 200);
        // Each object to a node far from most (a fixed stride through the nodes).
        let literals: Vec<String> = world
            .world()
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let to = &world.world().nodes[(seed as usize * 7 + i * 37) % nodes].name;
                format!("ObjectAt({}, {to})", o.name)
            })
            .collect();
        let model = WorldModel::new(world);
        let goal = parse_goal(&literals.join(", "), &model).unwrap();
        let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
        assert_eq!(r.status, Status::Found, "seed {seed}: {:?}", r.reason);
        let worlds = Worlds {
            first: &model,
            then: Vec::new(),
        };
        let v = validate(&h, &worlds, &PlanFile::of_report(&r, "tidy"))
            .unwrap()
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let start = start_state(&h, &model, &[]).unwrap();
        let best = permutations(literals.len())
            .iter()
            .map(|o| in_order(&h, &model, &literals, o, &start))
            .fold(f64::INFINITY, f64::min);
        let ratio = if best == 0.0 { 1.0 } else { v.distance / best };
        assert!(
            ratio <= 1.10,
            "seed {seed}: {:.2} m against the best order's {best:.2} m",
            v.distance
        );
        ratios.push(ratio);
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    eprintln!(
        "{} tasks of 2-4 objects: distance / best order's median {median:.4}, max {:.4}",
        ratios.len(),
        ratios[ratios.len() - 1]
    );
    assert!(median <= 1.02, "median {median}");
}
