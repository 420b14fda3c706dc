//! # world-abstraction — from an occupancy map to the hierarchy of places
//!
//! Today: [`occupancy`] reads ROS `map_server` maps (YAML + PGM/PNG) exactly as
//! `map_server` does, into an [`OccupancyGrid`] with the origin at the lower-left cell and
//! y up.
//!
//! ```
//! use world_abstraction::occupancy::load_map;
//! use std::path::Path;
//!
//! let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/ipa_lab_ipa/map.yaml");
//! let grid = load_map(&root).unwrap();
//! assert_eq!((grid.width(), grid.height()), (864, 768));
//! assert_eq!(grid.resolution, 0.05);
//! assert!(grid.free_count() > 100_000);
//! ```
//!
//! To come (issue "World abstraction"): obstacle scenes; the generalized Voronoi diagram of
//! the free space (distance transform, skeleton with the robot radius as clearance, pruned
//! spurs); the L0 node graph (junctions, dead ends, nodes along long edges; edges with
//! length and bearing); spaces and rooms, from a semantics file or by room segmentation;
//! entry nodes; the world file of `docs/contract.md` §2 and its pictures.
//!
//! Architecture invariant: this crate knows nothing of the event calculus or planning.
//! It builds and exports world models; the planner never sees a map.

#![forbid(unsafe_code)]

pub mod build;
pub mod distance;
pub mod error;
pub mod execution;
pub mod gvd;
pub mod occupancy;
pub mod picture;
pub mod segmentation;
pub mod semantics;
pub mod synthetic;
pub mod topology;
pub mod world;

pub use error::FileError;
pub use occupancy::{MapError, OccupancyGrid, load_map};
