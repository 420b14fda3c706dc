//! # world-abstraction — from an occupancy map to the hierarchy of places
//!
//! Will hold (issue "World abstraction"): ROS map_server input (YAML + PGM/PNG) and
//! obstacle scenes; the generalized Voronoi diagram of the free space (distance
//! transform, skeleton with the robot radius as clearance, pruned spurs); the L0 node
//! graph (junctions, dead ends, nodes along long edges; edges with length and bearing);
//! spaces and rooms, from a semantics file or by room segmentation; entry nodes; the world
//! file of `docs/contract.md` §2 and its pictures.
//!
//! Architecture invariant: this crate knows nothing of the event calculus or planning.
//! It builds and exports world models; the planner never sees a map.
//!
//! Nothing is implemented here yet: the crate exists so that the workspace has its final
//! shape and its dependency rules can be checked from the start.

#![forbid(unsafe_code)]
