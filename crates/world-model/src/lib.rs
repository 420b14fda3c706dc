//! # world-model — places, objects and the robot, as data
//!
//! The world model a planner plans over, as the world file holds it: rooms, spaces and
//! navigation nodes with their edges, objects at nodes, the robot's start, and optional
//! floors. [`world`] reads the text forms (RON, JSON) and writes them, [`checking`]
//! checks what is read;
//! [`world_binary`] is the compact binary form for large worlds; [`execution`] is what
//! the motion primitives `Turn` and `Goto` mean, as `hipawo validate` checks them;
//! [`changes`] are changes to a world while a robot acts in it (edges blocked, nodes
//! closed, objects moved); [`synthetic`] generates buildings of any size. Every reader
//! returns a located [`FileError`].
//!
//! This crate is what a program that only reads or writes world files needs: it does not
//! build worlds from maps (that is `world-abstraction`) and knows nothing of planning.
//!
//! ```
//! use world_model::world::{Format, parse_world};
//! use std::path::Path;
//!
//! let world = parse_world(
//!     r#"(rooms: ["r1"], spaces: [(name: "s1", room: "r1")],
//!         nodes: [(name: "n1", space: "s1", x: 0.0, y: 0.0),
//!                 (name: "n2", space: "s1", x: 1.5, y: 0.0)],
//!         edges: [("n1", "n2")], objects: [(name: "cup", node: "n2")],
//!         robot: (node: "n1", heading: 0.0))"#,
//!     Format::Ron,
//!     Path::new("tiny.ron"),
//! )
//! .unwrap();
//! assert_eq!(world.node("n2"), Some(1));
//! assert_eq!(world.adjacency[0], [1]);
//!
//! // A reference that does not resolve is an error at its line and column.
//! let bad = parse_world(
//!     "(rooms: [], spaces: [], nodes: [], edges: [],\n robot: (node: \"n9\", heading: 0.0))",
//!     Format::Ron,
//!     Path::new("bad.ron"),
//! )
//! .unwrap_err();
//! assert_eq!((bad.line, bad.column), (2, 16));
//! ```

#![forbid(unsafe_code)]

pub mod changes;
pub mod checking;
pub mod execution;
pub mod nav2_route;
pub mod rooms_json;
pub mod synthetic;
pub mod world;
pub mod world_binary;

pub use file_error::FileError;
