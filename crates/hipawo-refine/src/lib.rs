//! # hipawo-refine — the HiPAWO procedure and its baselines
//!
//! HiPAWO (paper §5): abstract the robot's state level by level, plan the goal at the
//! highest level with the abductive event-calculus planner, then refine each abstract
//! step one level down by decomposing the compound action of the same name (JAH), until
//! only L0 primitives remain. The baselines of the paper's experiments (§6) share the
//! code: `hp` (world abstraction, each refinement a fresh search), `ca` (compound actions
//! on the L0 world at once) and `flat` (the AEC on L0 primitives). See [`procedure`].
//! [`pddl`] writes the same task as flat PDDL for other planners, [`hddl`] as HDDL (the
//! world's hierarchy as compound tasks) for HTN planners.
//!
//! ```
//! use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan};
//! use jah_domain::{WorldModel, load_hierarchy};
//! use std::path::Path;
//!
//! let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let domain = load_hierarchy(&root.join("domains/fetch-report")).unwrap();
//! let world = world_model::world::load_world(&root.join("domains/worlds/figure6.ron")).unwrap();
//! let model = WorldModel::new(world);
//! let goal = parse_goal("Reported(cup)", &model).unwrap();
//! let report = plan(&domain, &model, &goal, PlannerKind::Hipawo, &Limits::default()).unwrap();
//! assert_eq!(report.status, Status::Found);
//! let last = report.primitives.last().unwrap().to_string();
//! assert_eq!(last, "Speak(cup)");
//! ```

#![forbid(unsafe_code)]

pub mod goal;
pub mod hddl;
mod ordering;
pub mod pddl;
pub mod plan_file;
pub mod procedure;
mod refinement;
pub mod state;
pub mod subproblem;
pub mod tree;
pub mod validation;

pub use goal::{Goal, GoalError, parse_goal};
pub use plan_file::PlanFile;
pub use procedure::{
    DEFAULT_TIMEOUT, Limits, PlanReport, PlannerKind, RequestError, RunStats, Status, plan,
    plan_from, plan_watched, start_state,
};
pub use state::TaskState;
pub use subproblem::SubProblem;
pub use tree::TreeNode;
pub use validation::{Invalid, Validated, Worlds, validate};
