//! The repair benchmark's task: a generated building of rooms of 10 × 10 nodes,
//! `Reported(cup)` planned with HiPAWO's three levels, the robot a third of the way to the
//! cup, and the first edge ahead of it inside one space blocked.

use hipawo_refine::plan_file::{ArgFile, PlanFile};
use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use world_model::changes::ChangeSet;
use world_model::synthetic::{BuildingParams, building};
use world_model::world::{CheckedWorld, check_world};

/// A plan begun, and the change that breaks it.
pub struct RepairCase {
    /// The fetch-and-report domain, three levels.
    pub h: Hierarchy,
    /// The world as it was.
    pub world: CheckedWorld,
    /// Its model.
    pub before: WorldModel,
    /// The world with `changes` applied.
    pub after: WorldModel,
    /// The plan (JSON form).
    pub plan: PlanFile,
    /// How many of its primitives were executed.
    pub done: usize,
    /// The blocked edge.
    pub changes: ChangeSet,
}

/// The case on a building of `rooms` rooms (10 × 10 nodes each, two spaces per room,
/// seed 3).
pub fn repair_case(rooms: (usize, usize)) -> RepairCase {
    let h = load_hierarchy(&crate::experiments::repo().join("domains/fetch-report"))
        .expect("shipped domain");
    let p = BuildingParams {
        rooms,
        room_nodes: (10, 10),
        spaces_per_room: 2,
        seed: 3,
        ..BuildingParams::default()
    };
    let world = check_world(building(&p), "generated").expect("a generated world checks");
    let before = WorldModel::new(world.clone());
    let goal = parse_goal("Reported(cup)", &before).expect("the cup");
    let report = plan(&h, &before, &goal, PlannerKind::Hipawo, &Limits::default())
        .expect("a request the world makes");
    assert_eq!(report.status, Status::Found, "{:?}", report.reason);
    let plan = PlanFile::of_report(&report, "fetch-report");
    // The node before each primitive.
    let mut at = world.world().robot.node.clone();
    let mut nodes = vec![at.clone()];
    for a in &plan.primitives {
        if let (true, Some(ArgFile::Name(n))) = (a.action == "Goto", a.args.first()) {
            at = n.clone();
        }
        nodes.push(at.clone());
    }
    let space = |n: &str| {
        world.world().nodes[world.node(n).expect("a node")]
            .space
            .clone()
    };
    let third = plan.primitives.len() / 3;
    let i = (third..plan.primitives.len())
        .find(|&i| plan.primitives[i].action == "Goto" && space(&nodes[i]) == space(&nodes[i + 1]))
        .expect("a move inside a space");
    let changes = ChangeSet {
        blocked_edges: vec![(nodes[i].clone(), nodes[i + 1].clone())],
        ..ChangeSet::default()
    };
    let after = WorldModel::new(
        changes
            .apply_to(&world, "", std::path::Path::new("changes"))
            .expect("the change applies"),
    );
    RepairCase {
        h,
        world,
        before,
        after,
        plan,
        done: i,
        changes,
    }
}
