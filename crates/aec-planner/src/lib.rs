//! # aec-planner — Shanahan's abductive event-calculus planner
//!
//! Planning as abduction: to prove `HoldsAt(goal, end)`, the planner abduces `Happens`
//! and ordering facts, protects each fluent it relies on against clipping (a causal link),
//! and decomposes compound actions (Definition 1 of the HiPAWO paper) down to primitives,
//! inside iterative deepening on the number of abduced events (bounded, for plans of
//! abduced primitives only, by relaxed reachability's count of the events a fluent
//! needs: [`Config::reachability_bound`]). It is a partial-order
//! planner; the answer is a narrative plus one total order of its primitives, replayed by
//! [`ec_logic::narrative::replay`] before it is returned.
//!
//! The planner knows nothing of robots: every fact comes from the [`ec_logic::Theory`].
//!
//! ```
//! use aec_planner::{Config, Outcome, Planner};
//! use ec_logic::domain_file::load_str;
//! use std::path::Path;
//!
//! let d = load_str(r#"(
//!     fluents: ["At(room)"],
//!     primitives: ["Go(from, to)"],
//!     compounds: ["GoTo(room)"],
//!     statics: ["Next(from, to)"],
//!     axioms: [
//!         "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
//!         "Terminates(Go(X, Y), At(X), T)",
//!         // GoTo(Y): nothing to do when at Y; else one step and GoTo(Y) again.
//!         "Initiates(GoTo(Y), At(Y), T)",
//!         "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
//!         "Happens(GoTo(Y), T1, T4) <- HoldsAt(At(X), T1), Next(X, Z), \
//!              Happens(Go(X, Z), T2), T1 < T2, T2 < T3, Happens(GoTo(Y), T3, T4)",
//!     ],
//!     facts: ["Next(r1, r2)", "Next(r2, r3)"],
//!     initially: ["At(r1)"],
//!     goal: ["At(r3)"],
//! )"#, Path::new("rooms.ron"), "rooms").unwrap();
//! let (outcome, stats) = Planner::new(&d.theory, Config::default()).plan(&d.problem);
//! let Outcome::Found(plan) = outcome else { panic!("no plan") };
//! let steps: Vec<String> = plan.primitives().iter().map(|a| a.to_string()).collect();
//! assert_eq!(steps, ["Go(r1, r2)", "Go(r2, r3)"]);
//! assert_eq!(stats.final_bound, 1); // one abduced GoTo, decomposed into two steps
//! ```

#![forbid(unsafe_code)]

pub mod plan;
pub mod reachability;
mod residue;
mod search;

pub use plan::{Budget, Outcome, Plan, PlanEvent, Stats};
pub use reachability::{Effort, Reachability, relaxed_reachability};
pub use search::{Abduce, Config, Planner};
