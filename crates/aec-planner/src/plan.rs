//! What the planner returns: the narrative (a partially ordered set of events with their
//! decomposition tree), a total order of its primitives, and statistics.

use ec_logic::{ActionKind, GoalLiteral, Term, TimePoint};
use std::fmt::{self, Write as _};

/// Which budget ran out.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Budget {
    /// Iterative deepening reached the depth cap.
    Depth,
    /// The residue reached its event cap (a runaway decomposition).
    Events,
    /// The wall-clock budget.
    Time,
    /// The resolution-step budget.
    Steps,
}

impl fmt::Display for Budget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Budget::Depth => "depth",
            Budget::Events => "events",
            Budget::Time => "time",
            Budget::Steps => "steps",
        })
    }
}

/// The result of a planning call.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// A plan that replays valid.
    Found(Plan),
    /// The search space was exhausted below every bound: no plan exists (within the
    /// event cap and up to the loop check).
    NoPlan,
    /// A budget ran out first.
    BudgetExhausted(Budget),
}

impl Outcome {
    /// The plan, if one was found.
    pub fn plan(&self) -> Option<&Plan> {
        match self {
            Outcome::Found(p) => Some(p),
            _ => None,
        }
    }

    /// `found`, `no_plan` or `budget_exhausted`, as in the plan JSON.
    pub fn status(&self) -> &'static str {
        match self {
            Outcome::Found(_) => "found",
            Outcome::NoPlan => "no_plan",
            Outcome::BudgetExhausted(_) => "budget_exhausted",
        }
    }
}

/// Deterministic counts of the search's work, and its wall time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Resolution steps: every alternative tried for every goal, plus the steps of static
    /// proofs. Deterministic: the `expansions` of the plan JSON.
    pub resolution_steps: u64,
    /// Events abduced by search over the whole search (all rounds).
    pub abduced_events: u64,
    /// Compound-action decompositions made over the whole search.
    pub refinements: u64,
    /// Iterative-deepening rounds.
    pub deepening_rounds: u32,
    /// The bound at which the plan was found.
    pub final_bound: usize,
    /// Choice points backtracked into.
    pub backtracks: u64,
    /// Decompositions refused by the loop check.
    pub loop_cuts: u64,
    /// Complete candidate plans whose replay failed (a domain whose compound actions'
    /// declared effects disagree with their decompositions).
    pub validation_failures: u64,
    /// Complete plans the caller refused ([`crate::Planner::plan_with`]).
    pub refused_plans: u64,
    /// Wall-clock milliseconds.
    pub wall_ms: f64,
}

/// One event of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanEvent {
    /// The ground action.
    pub action: Term,
    /// Start time point.
    pub start: TimePoint,
    /// End time point (equal to `start` for a primitive).
    pub end: TimePoint,
    /// Primitive or compound.
    pub kind: ActionKind,
    /// The compound event this one is part of.
    pub parent: Option<u32>,
    /// Abduced by search (counted against the depth bound) rather than by decomposition.
    pub abduced: bool,
}

/// A plan: the narrative and a total order of its primitives.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Every event, compound ones included.
    pub events: Vec<PlanEvent>,
    /// The explicit orderings between time points.
    pub orderings: Vec<(TimePoint, TimePoint)>,
    /// Indices into `events` of the primitive events, in execution order.
    pub order: Vec<usize>,
    /// Position of each time point in the chosen linearization.
    pub time_rank: Vec<usize>,
    /// The goal as proved (variables bound).
    pub goal: Vec<GoalLiteral>,
    /// The fluents that hold after the primitives, from the validating replay (no
    /// particular order).
    pub final_state: Vec<Term>,
}

impl Plan {
    /// The primitive actions in execution order.
    pub fn primitives(&self) -> Vec<Term> {
        self.order
            .iter()
            .map(|&i| self.events[i].action.clone())
            .collect()
    }

    /// Events with no parent, in execution order.
    pub fn roots(&self) -> Vec<usize> {
        self.sorted((0..self.events.len()).filter(|&i| self.events[i].parent.is_none()))
    }

    /// The sub-events of compound event `e`, in execution order.
    pub fn children(&self, e: usize) -> Vec<usize> {
        self.sorted((0..self.events.len()).filter(|&i| self.events[i].parent == Some(e as u32)))
    }

    fn sorted(&self, ids: impl Iterator<Item = usize>) -> Vec<usize> {
        let mut v: Vec<usize> = ids.collect();
        v.sort_by_key(|&i| (self.time_rank[self.events[i].start.0 as usize], i));
        v
    }

    /// The decomposition tree, indented, one event per line.
    pub fn tree_text(&self) -> String {
        let mut out = String::new();
        for r in self.roots() {
            self.write_tree(r, 0, &mut out);
        }
        out
    }

    fn write_tree(&self, e: usize, depth: usize, out: &mut String) {
        let _ = writeln!(
            out,
            "{:indent$}{}",
            "",
            self.events[e].action,
            indent = depth * 2
        );
        for c in self.children(e) {
            self.write_tree(c, depth + 1, out);
        }
    }
}
