//! # world-abstraction — from an occupancy map to the hierarchy of places
//!
//! The pipeline: [`occupancy`] reads ROS `map_server` maps (YAML + PGM/PNG) exactly as
//! `map_server` does, into an [`OccupancyGrid`] with the origin at the lower-left cell and
//! y up, or [`scene`] rasterises a building drawn as parry2d shapes; [`distance`] is the
//! exact Euclidean distance transform; [`gvd`] the generalized Voronoi diagram with the
//! robot radius as clearance; [`topology`] the L0 node graph (junctions, dead ends, nodes
//! along long edges; edges with length, bearing and clearance); [`segmentation`] rooms by
//! Voronoi critical points, regions of alike width ([`thickness`]) and openings in walls
//! ([`wall_ends`]), into [`labels`], scored against a ground truth by [`scoring`]; [`semantics`] spaces and objects from a named-regions file;
//! [`build`] the world model with entry nodes, as a `world_model::world::World`;
//! [`picture`] SVG and PNG pictures. The world file and its forms are the
//! `world-model` crate's.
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
//!
//! // A scene: one wall with a door, rasterised at 5 cm.
//! let scene = world_abstraction::scene::parse_scene(
//!     "(resolution: 0.05, size: (4.0, 2.0), obstacles: [
//!         Wall(from: (2.0, 0.0), to: (2.0, 0.8), thickness: 0.1),
//!         Wall(from: (2.0, 1.6), to: (2.0, 2.0), thickness: 0.1),
//!     ])",
//!     Path::new("door.ron"),
//! )
//! .unwrap();
//! let grid = world_abstraction::scene::rasterise(&scene);
//! assert_eq!((grid.width(), grid.height()), (80, 40));
//! assert!(!grid.is_free(40, 5) && grid.is_free(40, 24) && grid.is_free(10, 10));
//! ```
//!
//! Architecture invariant: this crate knows nothing of the event calculus or planning.
//! It builds and exports world models; the planner never sees a map.

#![forbid(unsafe_code)]

pub mod build;
pub mod distance;
pub mod gvd;
pub mod labels;
pub mod occupancy;
pub mod picture;
pub mod scene;
pub mod scoring;
pub mod segmentation;
pub mod semantics;
pub mod thickness;
pub mod topology;
pub mod wall_ends;

pub use occupancy::{MapError, OccupancyGrid, load_map};
