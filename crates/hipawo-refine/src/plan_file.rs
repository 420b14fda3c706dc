//! The plan JSON (`hipawo plan --format json`): what the planners write and what
//! `validate`, `render` and `repair` read.
//!
//! ```json
//! {
//!   "domain": "fetch-report",
//!   "goal": "Reported(cup)",
//!   "goals": ["Reported(cup)"],
//!   "planner": "hipawo",
//!   "primitives": [{"action": "Goto", "args": ["n5", 150]}, {"action": "RecgObject", "args": ["cup"]}],
//!   "stats": {"backtracks": 0, "expansions": 427, "facts": 97, "subproblems": 7, "wall_ms": 0.4},
//!   "status": "found",
//!   "tree": {"action": "FindObjandReport(cup)", "level": 2, "children": []}
//! }
//! ```
//!
//! Fields are written in the order of their names. `goal` is the goal as one string
//! (its literals joined by `, `), `goals` each literal; `from` and `holds` say where the
//! robot started and which task fluents held when they differ from the world's start;
//! a tree node refined by a sub-problem of its own carries that sub-problem's number.

use crate::procedure::PlanReport;
use crate::tree::TreeNode;
use ec_logic::Term;
use serde::{Deserialize, Serialize};
use std::path::Path;
use world_model::FileError;

/// Plan files larger than this are refused.
pub const MAX_PLAN_BYTES: u64 = 256 * 1024 * 1024;

/// A plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    /// Which budget ran out, when one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<String>,
    /// How many of `primitives` were executed before a repair (repaired plans).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub done: Option<usize>,
    /// The domain: a shipped one's name, or the folder given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<String>,
    /// World changes that became true during the plan, each after a number of its
    /// primitives (a repaired plan's, a simulated trace's).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<Event>,
    /// Where the robot started, when not at the world's start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<Start>,
    /// The goal, its literals joined by `, ` (empty in a file that states none).
    #[serde(default)]
    pub goal: String,
    /// The goal's literals.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goals: Vec<String>,
    /// Task fluents said to hold at the start besides the world's.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holds: Vec<String>,
    /// A single-level plan's partially ordered narrative (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub narrative: Option<serde_json::Value>,
    /// The planner.
    #[serde(default)]
    pub planner: String,
    /// The executable primitives, in order.
    pub primitives: Vec<Action>,
    /// Why there is no plan, when there is none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// What a repair re-planned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repaired: Option<serde_json::Value>,
    /// Statistics.
    #[serde(default)]
    pub stats: StatsFile,
    /// `found`, `no_plan` or `budget_exhausted` (a file of primitives alone is a plan).
    #[serde(default = "found")]
    pub status: String,
    /// The hierarchical plan (`null` without a plan).
    #[serde(default)]
    pub tree: Option<TreeFile>,
}

fn found() -> String {
    "found".into()
}

/// A change to the world that became true after the first `after` primitives.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// How many primitives had been executed.
    pub after: usize,
    /// What changed.
    pub changes: world_model::changes::ChangeSet,
}

/// Where a plan starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// The heading, degrees (REP 103).
    pub heading: f64,
    /// The node.
    pub node: String,
}

/// A primitive: `{"action": "Goto", "args": ["n5", 150]}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Action {
    /// Its name.
    pub action: String,
    /// Its arguments.
    pub args: Vec<ArgFile>,
}

/// An argument: an integer, another number, or a name.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ArgFile {
    /// An integer.
    Int(i64),
    /// A number with a fraction (not a term of the domain language).
    Number(f64),
    /// A name.
    Name(String),
}

impl<'de> Deserialize<'de> for ArgFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<ArgFile, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = ArgFile;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an argument: a name or a number")
            }
            fn visit_i64<E>(self, v: i64) -> Result<ArgFile, E> {
                Ok(ArgFile::Int(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ArgFile, E> {
                i64::try_from(v)
                    .map(ArgFile::Int)
                    .map_err(|_| E::custom(format!("the integer {v} is too large")))
            }
            fn visit_f64<E>(self, v: f64) -> Result<ArgFile, E> {
                Ok(ArgFile::Number(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<ArgFile, E> {
                Ok(ArgFile::Name(v.to_owned()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A tree node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TreeFile {
    /// The action, as text.
    pub action: String,
    /// Its sub-actions.
    #[serde(default)]
    pub children: Vec<TreeFile>,
    /// Its level.
    pub level: usize,
    /// The sub-problem that refined it, for a step refined one level down.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subproblem: Option<u32>,
}

/// Statistics, as each planner has them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StatsFile {
    /// Events abduced (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub abduced_events: Option<u64>,
    /// Plans given up for their level's next one (the hierarchy), or choice points
    /// backtracked into (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backtracks: Option<u64>,
    /// Iterative-deepening rounds (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deepening_rounds: Option<u64>,
    /// Resolution steps: the deterministic measure of search work.
    #[serde(default)]
    pub expansions: u64,
    /// Static facts generated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub facts: Option<u64>,
    /// Decompositions the loop check refused (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loop_cuts: Option<u64>,
    /// Decompositions made (`hipawo aec`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refinements: Option<u64>,
    /// AEC calls made.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subproblems: Option<u64>,
    /// Wall-clock milliseconds.
    #[serde(default)]
    pub wall_ms: f64,
}

impl Action {
    /// The action of term `t` (integers as numbers, other arguments as text).
    pub fn of(t: &Term) -> Action {
        let action = match t.functor() {
            Some((f, _)) => f.as_str().to_owned(),
            None => t.to_string(),
        };
        let args = t
            .args()
            .iter()
            .map(|a| match a {
                Term::Int(i) => ArgFile::Int(*i),
                Term::Sym(s) => ArgFile::Name(s.as_str().to_owned()),
                other => ArgFile::Name(crate::goal::written(other)),
            })
            .collect();
        Action { action, args }
    }

    /// As a term of the domain language, if it is one (a fractional number is not).
    pub fn term(&self) -> Option<Term> {
        let args: Option<Vec<Term>> = self
            .args
            .iter()
            .map(|a| match a {
                ArgFile::Int(i) => Some(Term::Int(*i)),
                ArgFile::Number(x) if x.fract() == 0.0 && x.abs() < 1e15 => {
                    Some(Term::Int(*x as i64))
                }
                ArgFile::Number(_) => None,
                ArgFile::Name(n) => Some(Term::sym(n)),
            })
            .collect();
        Some(Term::app(&self.action, args?))
    }

    /// As the motion semantics read it.
    pub fn primitive(&self) -> world_model::execution::Primitive {
        use world_model::execution::Arg;
        world_model::execution::Primitive {
            action: self.action.clone(),
            args: self
                .args
                .iter()
                .map(|a| match a {
                    ArgFile::Int(i) => Arg::Number(*i as f64),
                    ArgFile::Number(x) => Arg::Number(*x),
                    ArgFile::Name(n) => Arg::Name(n.clone()),
                })
                .collect(),
        }
    }
}

impl TreeFile {
    /// The file form of `t`.
    pub fn of(t: &TreeNode) -> TreeFile {
        TreeFile {
            action: t.action.to_string(),
            children: t.children.iter().map(TreeFile::of).collect(),
            level: t.level,
            subproblem: t.subproblem,
        }
    }
}

impl PlanFile {
    /// The plan file of `report`, for domain `domain` (as the user named it).
    pub fn of_report(report: &PlanReport, domain: &str) -> PlanFile {
        PlanFile {
            budget: report.stats.budget.clone(),
            done: None,
            domain: Some(domain.to_owned()),
            events: Vec::new(),
            from: None,
            goal: report.goal.text.clone(),
            goals: report.goal.literal_texts.clone(),
            holds: Vec::new(),
            narrative: None,
            planner: report.planner.name().to_owned(),
            primitives: report.primitives.iter().map(Action::of).collect(),
            reason: report.reason.clone(),
            repaired: None,
            stats: StatsFile {
                backtracks: Some(report.stats.backtracks),
                expansions: report.stats.expansions,
                facts: Some(report.stats.facts),
                subproblems: Some(report.stats.subproblems),
                wall_ms: report.stats.wall_ms,
                ..StatsFile::default()
            },
            status: report.status.as_str().to_owned(),
            tree: report.tree.as_ref().map(TreeFile::of),
        }
    }

    /// The JSON text, pretty-printed.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan file serializes")
    }

    /// Parses a plan file's text; `path` is used in messages (with line:column).
    pub fn parse(text: &str, path: &Path) -> Result<PlanFile, FileError> {
        serde_json::from_str(text).map_err(|e| {
            let m = e.to_string();
            FileError {
                file: path.to_owned(),
                line: e.line(),
                column: e.column(),
                message: m
                    .rsplit_once(" at line ")
                    .map_or(m.clone(), |(head, _)| head.to_owned()),
            }
        })
    }

    /// Reads and parses a plan file.
    pub fn load(path: &Path) -> Result<PlanFile, FileError> {
        let text = world_model::error::read_capped(path, MAX_PLAN_BYTES, "a plan file")?;
        PlanFile::parse(&text, path)
    }
}
