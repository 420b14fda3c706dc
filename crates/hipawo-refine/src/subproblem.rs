//! The stage between refinement and search: each call of the abductive planner a request
//! makes, with the theory UpdateDomainTheory built for it (its level's axioms and the
//! static facts of its region), its problem (the state it starts from, and the goal or
//! the compound action to decompose) and how it was searched. A caller that watches them
//! ([`crate::procedure::plan_watched`]) can write each one out as a domain file
//! ([`ec_logic::domain_text`]) and plan it again alone, with the same steps.

use aec_planner::{Abduce, Outcome};
use ec_logic::{Problem, Theory};

/// One call of the abductive planner.
pub struct SubProblem<'a> {
    /// Its number in the request (the `subproblem` of the plan tree's nodes).
    pub number: u64,
    /// The level of the hierarchy it plans at (0: L0).
    pub level: usize,
    /// What it was for, in words (`` `GotoSpace(s1, s2)` at level L1 ``).
    pub what: &'a str,
    /// Its theory.
    pub theory: &'a Theory,
    /// Its problem.
    pub problem: &'a Problem,
    /// What it abduced to establish a fluent.
    pub abduce: Abduce,
    /// Its bound on abduced events.
    pub max_depth: usize,
    /// How many plans it refused because the request had tried them already (a search
    /// asked for its next plan after a step of the last one could not be refined).
    pub refused: usize,
    /// What it found.
    pub outcome: &'a Outcome,
    /// Its resolution steps.
    pub steps: u64,
}
