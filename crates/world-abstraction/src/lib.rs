//! # world-abstraction — from an occupancy map to the hierarchy of places
//!
//! The pipeline: [`occupancy`] reads ROS `map_server` maps (YAML + PGM/PNG) exactly as
//! `map_server` does, into an [`OccupancyGrid`] with the origin at the lower-left cell and
//! y up, or [`scene`] rasterises a building drawn as parry2d shapes; [`distance`] is the
//! exact Euclidean distance transform; [`gvd`] the generalized Voronoi diagram with the
//! robot radius as clearance; [`topology`] the L0 node graph (junctions, dead ends, nodes
//! along long edges, one a cell; edges with length, bearing and clearance); [`segmentation`] rooms by
//! Voronoi critical points, regions of alike width ([`thickness`]) and openings in walls
//! ([`wall_ends`]), into [`labels`], scored against a ground truth by [`scoring`];
//! [`bridges`] join the graph's pieces where the robot fits through a gap the GVD leaves
//! out, [`corners`] add nodes beside the obstacles' corners and [`shortcuts`] straight
//! edges within a room and through a door; [`semantics`] spaces and
//! objects from a named-regions file; [`build`] the world model with entry nodes, as a
//! `world_model::world::World`; [`quality`] a graph measured against its map; [`picture`]
//! SVG and PNG pictures. The world file and its forms are the `world-model` crate's.
//!
//! ```
//! use world_abstraction::build::build_world;
//! use world_abstraction::gvd::GvdParams;
//! use world_abstraction::scene::{parse_scene, rasterise};
//! use world_abstraction::segmentation::SegmentationParams;
//! use std::path::Path;
//!
//! // Two rooms of 4 m × 3 m, a wall between them with a 0.9 m door, drawn as shapes and
//! // rasterised at 5 cm (a map read with `occupancy::load_map` serves the same way).
//! let scene = parse_scene(
//!     "(resolution: 0.05, size: (8.2, 3.2), obstacles: [
//!         Wall(from: (0.0, 0.05), to: (8.2, 0.05), thickness: 0.1),
//!         Wall(from: (0.0, 3.15), to: (8.2, 3.15), thickness: 0.1),
//!         Wall(from: (0.05, 0.0), to: (0.05, 3.2), thickness: 0.1),
//!         Wall(from: (8.15, 0.0), to: (8.15, 3.2), thickness: 0.1),
//!         Wall(from: (4.1, 0.0), to: (4.1, 1.15), thickness: 0.1),
//!         Wall(from: (4.1, 2.05), to: (4.1, 3.2), thickness: 0.1),
//!     ])",
//!     Path::new("two-rooms.ron"),
//! )
//! .unwrap();
//! let grid = rasterise(&scene);
//! assert_eq!((grid.width(), grid.height()), (164, 64));
//! assert!(!grid.is_free(82, 10) && grid.is_free(82, 32));
//!
//! let built = build_world(&grid, &GvdParams::default(), &SegmentationParams::default(), None)
//!     .unwrap();
//! let world = &built.world;
//! assert_eq!(world.rooms, ["r1", "r2"]);
//! // Nodes of the generalized Voronoi diagram in both rooms, joined through the door.
//! let room_of = |n: &str| {
//!     let node = world.nodes.iter().find(|m| m.name == n).unwrap();
//!     world.spaces.iter().find(|s| s.name == node.space).unwrap().room.clone()
//! };
//! assert!(world.edges.iter().any(|(a, b)| room_of(a) != room_of(b)));
//! ```
//!
//! Architecture invariant: this crate knows nothing of the event calculus or planning.
//! It builds and exports world models; the planner never sees a map.

#![forbid(unsafe_code)]

pub mod bridges;
pub mod build;
pub mod corners;
pub mod distance;
pub mod gvd;
pub mod labels;
pub mod occupancy;
pub mod picture;
pub mod quality;
pub mod scene;
pub mod scoring;
pub mod segmentation;
pub mod semantics;
pub mod shortcuts;
pub mod thickness;
pub mod topology;
pub mod wall_ends;
mod waypoints;

pub use occupancy::{MapError, OccupancyGrid, load_map};
