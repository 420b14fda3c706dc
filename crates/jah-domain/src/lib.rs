//! # jah-domain — hierarchical domains joined by shared actions (JAH)
//!
//! A hierarchical domain is one event-calculus theory per level — rooms, spaces, nodes —
//! as data under `domains/<name>/`, joined by shared actions: each primitive action of a
//! level is a root compound action of the level below (the *Joint of Action
//! Hierarchies*, paper §4), checked when the domain is loaded ([`jah`]). The world model
//! of each level ([`model`]) supplies the static facts of that level's theory for each
//! (sub-)problem: UpdateDomainTheory ([`vocabulary`]).
//!
//! This crate knows the world's levels and the predicates it generates from them; it does
//! not plan (that is `aec-planner`) nor refine (that is `hipawo-refine`).
//!
//! ```
//! use jah_domain::{load_hierarchy, model::WorldModel};
//! use std::path::Path;
//!
//! let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report");
//! let h = load_hierarchy(&dir).unwrap();
//! assert_eq!(h.levels.len(), 3); // L0 nodes, L1 spaces, L2 rooms
//!
//! let world = world_model::world::parse_world(
//!     r#"(rooms: ["r1"], spaces: [(name: "s1", room: "r1")],
//!         nodes: [(name: "n1", space: "s1", x: 0.0, y: 0.0),
//!                 (name: "n2", space: "s1", x: 1.0, y: 0.0)],
//!         edges: [("n1", "n2")], objects: [(name: "cup", node: "n2")],
//!         robot: (node: "n1", heading: 0.0))"#,
//!     world_model::world::Format::Ron,
//!     Path::new("tiny.ron"),
//! ).unwrap();
//! let model = WorldModel::new(world);
//! assert_eq!(model.levels[1].names, ["s1"]);
//! assert_eq!(model.heading_toward(0, 1), 0);
//! ```

#![forbid(unsafe_code)]

pub mod distances;
mod element_facts;
pub mod hierarchy;
pub mod jah;
pub mod lists;
pub mod model;
mod node_facts;
pub mod roles;
pub mod vocabulary;
pub mod world_statements;

pub use hierarchy::{Hierarchy, LegRule, LegTarget, Level, load_hierarchy};
pub use model::{WorldLevel, WorldModel};
pub use roles::Roles;
pub use vocabulary::{Scope, update_domain_theory};
pub use world_statements::{WorldStatements, read_world_statements};
