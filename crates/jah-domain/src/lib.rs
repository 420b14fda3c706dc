//! # jah-domain — hierarchical domains joined by shared actions (JAH)
//!
//! Will hold (issue "JAH hierarchical domains"): one `ec_logic` theory per level, loaded
//! from `domains/<name>/`, checked at load time for the JAH property (each primitive of
//! level k+1 is a root compound action of level k with matching arguments and pre/post
//! conditions), and UpdateDomainTheory: the static facts of each level (next node, entry
//! node, next space, membership, object locations, turn and distance values) generated
//! from that level's world model.
//!
//! Architecture invariant: depends on `ec-logic` and on the world model's data types
//! only; it does not plan.
//!
//! Nothing is implemented here yet.

#![forbid(unsafe_code)]
