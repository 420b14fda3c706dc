//! # hipawo-refine — the HiPAWO procedure and its baselines
//!
//! HiPAWO (paper §5): abstract the robot's state level by level, plan the goal at the
//! highest level with the abductive event-calculus planner, then refine each abstract
//! step one level down by decomposing the compound action of the same name (JAH), until
//! only L0 primitives remain. The baselines of the paper's experiments (§6) share the
//! code: `hp` (world abstraction, each refinement a fresh search), `ca` (compound actions
//! on the L0 world at once) and `flat` (the AEC on L0 primitives). See [`procedure`].
//! [`validation`] checks a plan of any domain on a world; [`repair`] carries a begun plan
//! on when the world changes, refining again only the sub-trees the change breaks.
//! [`pddl`] writes the same task as flat PDDL for other planners, [`hddl`] as HDDL (the
//! world's hierarchy as compound tasks) for HTN planners. [`executors`] writes plans for
//! behaviour-tree executors and nav2; [`viewer`] writes a world and a plan as one
//! self-contained HTML page.
//!
//! ```
//! use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan};
//! use jah_domain::WorldModel;
//! use jah_domain::hierarchy::load_hierarchy_with;
//! use std::path::Path;
//!
//! // Two levels: between spaces (L1), GotoSpace; between nodes (L0), GotoSpace is a
//! // compound action: travel to the next space's entry node, one Goto at a time.
//! let files = [
//!     ("d/hierarchy.ron", r#"(levels: [
//!         (world: spaces, theories: ["spaces.ron"]),
//!         (world: nodes, theories: ["nodes.ron"])])"#),
//!     ("d/spaces.ron", r#"(fluents: ["AtSpace(space)"], primitives: ["GotoSpace(from, to)"],
//!         statics: ["NextSpace(a, b)"], axioms: [
//!         "Initiates(GotoSpace(S1, S2), AtSpace(S2), T) <- HoldsAt(AtSpace(S1), T), NextSpace(S1, S2)",
//!         "Terminates(GotoSpace(S1, S2), AtSpace(S1), T)"])"#),
//!     ("d/nodes.ron", r#"(fluents: ["AtNode(node)", "AtSpace(space)"], primitives: ["Goto(node)"],
//!         compounds: ["GotoSpace(from, to)", "TravelTo(node)"],
//!         statics: ["NextNode(a, b)", "NextNodeToward(a, b, target)",
//!                   "EntryNode(s1, node, s2)", "InSpace(node, space)"],
//!         axioms: [
//!         "Happens(GotoSpace(S1, S2), T1, T2) <- EntryNode(S1, N, S2), Happens(TravelTo(N), T1, T2)",
//!         "Happens(TravelTo(N), T1, T2) <- HoldsAt(AtNode(N), T1)",
//!         "Happens(TravelTo(N), T1, T4) <- HoldsAt(AtNode(M), T1), NextNodeToward(M, M2, N), Happens(Goto(M2), T2), T1 < T2, T2 < T3, Happens(TravelTo(N), T3, T4)",
//!         "Initiates(Goto(N), AtNode(N), T) <- HoldsAt(AtNode(M), T), NextNode(M, N)",
//!         "Terminates(Goto(N), AtNode(M), T) <- NextNode(M, N)",
//!         "Initiates(Goto(N), AtSpace(S), T) <- InSpace(N, S)",
//!         "Terminates(Goto(N), AtSpace(S), T) <- HoldsAt(AtSpace(S), T), InSpace(N, S2), S != S2"])"#),
//! ];
//! let read = |p: &Path| {
//!     let found = files.iter().find(|(f, _)| Path::new(f) == p);
//!     found.map(|(_, t)| t.to_string()).ok_or_else(|| file_error::FileError::whole(p, "absent"))
//! };
//! let domain = load_hierarchy_with(Path::new("d/hierarchy.ron"), &read).unwrap();
//!
//! // Three spaces in a row, two nodes in each.
//! let world = world_model::world::parse_world(
//!     r#"(rooms: ["r1"], spaces: [(name: "hall", room: "r1"), (name: "office", room: "r1"),
//!                                 (name: "lab", room: "r1")],
//!         nodes: [(name: "n1", space: "hall", x: 0.0, y: 0.0), (name: "n2", space: "hall", x: 1.0, y: 0.0),
//!                 (name: "n3", space: "office", x: 2.0, y: 0.0), (name: "n4", space: "office", x: 3.0, y: 0.0),
//!                 (name: "n5", space: "lab", x: 4.0, y: 0.0), (name: "n6", space: "lab", x: 5.0, y: 0.0)],
//!         edges: [("n1", "n2"), ("n2", "n3"), ("n3", "n4"), ("n4", "n5"), ("n5", "n6")],
//!         robot: (node: "n1", heading: 0.0))"#,
//!     world_model::world::Format::Ron,
//!     Path::new("world.ron"),
//! )
//! .unwrap();
//! let model = WorldModel::new(world);
//! let goal = parse_goal("AtSpace(lab)", &model).unwrap();
//! let report = plan(&domain, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
//! assert_eq!(report.status, Status::Found);
//! let steps: Vec<String> = report.primitives.iter().map(|p| p.to_string()).collect();
//! assert_eq!(steps, ["Goto(n2)", "Goto(n3)", "Goto(n4)", "Goto(n5)"]);
//! // The L1 plan, each step refined by a sub-problem of its own at L0.
//! let tree = report.tree.unwrap();
//! assert_eq!(tree.children[0].action.to_string(), "GotoSpace(hall, office)");
//! assert_eq!(report.stats.subproblems, 3);
//! ```

#![forbid(unsafe_code)]

pub mod executors;
pub mod goal;
pub mod hddl;
mod ordering;
pub mod pddl;
pub mod plan_file;
pub mod procedure;
mod refinement;
pub mod repair;
pub mod state;
pub mod subproblem;
pub mod tree;
pub mod validation;
pub mod viewer;

pub use goal::{Goal, GoalError, parse_goal};
pub use plan_file::PlanFile;
pub use procedure::{
    DEFAULT_TIMEOUT, Limits, PlanReport, PlannerKind, RequestError, RunStats, Status, plan,
    plan_from, plan_watched, start_state,
};
pub use repair::{RepairReport, RepairedStep, repair};
pub use state::TaskState;
pub use subproblem::SubProblem;
pub use tree::TreeNode;
pub use validation::{Invalid, Validated, Worlds, validate};
