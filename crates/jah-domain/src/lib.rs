//! # jah-domain — hierarchical domains joined by shared actions (JAH)
//!
//! A hierarchical domain is one event-calculus theory per level — rooms, spaces, nodes —
//! as data (a folder of domain files), joined by shared actions: each primitive action of a
//! level is a root compound action of the level below (the *Joint of Action
//! Hierarchies*, paper §4), checked when the domain is loaded ([`jah`]). The world model
//! of each level ([`model`]) supplies the static facts of that level's theory for each
//! (sub-)problem: UpdateDomainTheory ([`vocabulary`]).
//!
//! This crate knows the world's levels and the predicates it generates from them; it does
//! not plan (that is `aec-planner`) nor refine (that is `hipawo-refine`).
//!
//! ```
//! use jah_domain::hierarchy::load_hierarchy_with;
//! use jah_domain::{Scope, WorldLevel, WorldModel, update_domain_theory};
//! use std::path::Path;
//! use world_model::FileError;
//!
//! // A domain of two levels: spaces, then nodes. L1's primitive GotoSpace is a compound
//! // action of L0, decomposed into moves between nodes (the joint of the hierarchies).
//! let files = [
//!     ("d/hierarchy.ron", r#"(levels: [
//!         (world: spaces, theories: ["spaces.ron"]),
//!         (world: nodes, theories: ["nodes.ron"])])"#),
//!     ("d/spaces.ron", r#"(fluents: ["AtSpace(space)"], primitives: ["GotoSpace(from, to)"],
//!         statics: ["NextSpace(a, b)"], axioms: [
//!         "Initiates(GotoSpace(S1, S2), AtSpace(S2), T) <- HoldsAt(AtSpace(S1), T), NextSpace(S1, S2)",
//!         "Terminates(GotoSpace(S1, S2), AtSpace(S1), T)"])"#),
//!     ("d/nodes.ron", r#"(fluents: ["AtNode(node)"], primitives: ["Goto(node)"],
//!         statics: ["NextNode(a, b)", "EntryNode(s1, n, s2)"],
//!         compounds: ["GotoSpace(from, to)"],
//!         axioms: [
//!         "Happens(GotoSpace(S1, S2), T1, T2) <- HoldsAt(AtNode(M), T1), EntryNode(S1, N, S2), NextNode(M, N), Happens(Goto(N), T1), T1 < T2",
//!         "Initiates(Goto(N), AtNode(N), T) <- HoldsAt(AtNode(M), T), NextNode(M, N)",
//!         "Terminates(Goto(N), AtNode(M), T) <- NextNode(M, N)"])"#),
//! ];
//! let read = |p: &Path| {
//!     let found = files.iter().find(|(f, _)| Path::new(f) == p);
//!     found.map(|(_, t)| t.to_string()).ok_or_else(|| FileError::whole(p, "no such file"))
//! };
//! let h = load_hierarchy_with(Path::new("d/hierarchy.ron"), &read).unwrap();
//! assert_eq!(h.levels.len(), 2);
//!
//! // The world: two spaces of one room, a node in each.
//! let world = world_model::world::parse_world(
//!     r#"(rooms: ["r1"], spaces: [(name: "hall", room: "r1"), (name: "lab", room: "r1")],
//!         nodes: [(name: "n1", space: "hall", x: 0.0, y: 0.0),
//!                 (name: "n2", space: "lab", x: 1.5, y: 0.0)],
//!         edges: [("n1", "n2")], robot: (node: "n1", heading: 0.0))"#,
//!     world_model::world::Format::Ron,
//!     Path::new("world.ron"),
//! )
//! .unwrap();
//! let model = WorldModel::new(world);
//! assert_eq!(model.levels[1].names, ["hall", "lab"]);
//!
//! // UpdateDomainTheory: a level's theory with the static facts of its world model.
//! let scope = Scope::whole_level(&model, WorldLevel::Spaces);
//! let (l1, _) = update_domain_theory(&h.levels[1].theory, &model, &scope).unwrap();
//! let next: Vec<String> = l1
//!     .statics
//!     .facts(ec_logic::Sym::new("NextSpace"), 2)
//!     .map(|f| f.to_string())
//!     .collect();
//! assert_eq!(next, ["NextSpace(hall, lab)", "NextSpace(lab, hall)"]);
//!
//! // A level's primitive that the level below does not decompose breaks the joint.
//! let without = |p: &Path| {
//!     let keep = |l: &&str| !(p.ends_with("nodes.ron") && l.contains("GotoSpace"));
//!     read(p).map(|t| t.lines().filter(keep).collect::<Vec<_>>().join("\n"))
//! };
//! let e = load_hierarchy_with(Path::new("d/hierarchy.ron"), &without).unwrap_err();
//! assert!(e.message.contains("`GotoSpace/2` of level L1 has no compound action"), "{e}");
//! ```

#![forbid(unsafe_code)]

pub mod distances;
mod element_facts;
pub mod fact_order;
pub mod hierarchy;
pub mod jah;
pub mod lists;
pub mod model;
mod node_facts;
pub mod roles;
pub mod vocabulary;
pub mod world_statements;

pub use fact_order::FactOrder;
pub use hierarchy::{Hierarchy, LegRule, LegTarget, Level, load_hierarchy};
pub use model::{WorldLevel, WorldModel};
pub use roles::Roles;
pub use vocabulary::{Scope, update_domain_theory};
pub use world_statements::{WorldStatements, read_world_statements};
