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
use crate::repair::RepairReport;
use crate::tree::TreeNode;
use aec_planner::{Outcome, Plan, Stats};
use ec_logic::Term;
use ec_logic::TimePoint;
use file_error::FileError;
use serde::{Deserialize, Serialize};
use std::path::Path;
use world_model::world::CheckedWorld;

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
    pub narrative: Option<Narrative>,
    /// The planner.
    #[serde(default)]
    pub planner: String,
    /// The executable primitives, in order.
    pub primitives: Vec<Action>,
    /// Why there is no plan, when there is none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// What a repair planned again (a repaired plan's; a simulated trace's, each repair).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub repaired: Vec<RepairFile>,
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

/// A partially ordered narrative: every event with its time points, and the orderings
/// between time points (`t0` is the start; `t1`, the end, follows all).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Narrative {
    /// The events, in the order they were abduced.
    pub events: Vec<NarrativeEvent>,
    /// Pairs of time points, the first before the second.
    pub orderings: Vec<(String, String)>,
}

/// An event of a narrative.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NarrativeEvent {
    /// The action, as a term.
    pub action: String,
    /// Whether the action is compound (decomposed by the events whose parent it is).
    pub compound: bool,
    /// Its end time point.
    pub end: String,
    /// The compound event it is part of (an index into `events`).
    pub parent: Option<u32>,
    /// Its start time point.
    pub start: String,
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

/// One repair: the sub-trees it refined again, after how many primitives, and its work.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepairFile {
    /// How many primitives had been executed when the world changed.
    pub after: usize,
    /// Resolution steps of all its calls of the abductive planner.
    pub expansions: u64,
    /// What planning the task afresh from the same state took, when asked for
    /// (`--compare-full`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub full_replan: Option<FullReplanFile>,
    /// `found`, `no_plan` or `budget_exhausted`.
    pub status: String,
    /// Its calls of the abductive planner.
    pub subproblems: u64,
    /// The sub-trees refined again, in order.
    pub subtrees: Vec<RepairedStepFile>,
    /// Wall-clock milliseconds.
    pub wall_ms: f64,
}

/// A sub-tree refined again by a repair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepairedStepFile {
    /// Resolution steps of its calls of the abductive planner.
    pub expansions: u64,
    /// Its first primitive in the repaired plan.
    pub from: usize,
    /// Its level (the new refinement is one level down).
    pub level: usize,
    /// The step refined again, or the goal (`whole`).
    pub step: String,
    /// Its calls of the abductive planner.
    pub subproblems: u64,
    /// One past its last primitive in the repaired plan.
    pub to: usize,
    /// Whether the task was planned afresh from where the robot was.
    pub whole: bool,
}

/// A fresh plan of the rest of the task, beside a repair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullReplanFile {
    /// Resolution steps.
    pub expansions: u64,
    /// Its primitives (the rest of the task alone).
    pub primitives: usize,
    /// `found`, `no_plan` or `budget_exhausted`.
    pub status: String,
    /// Calls of the abductive planner.
    pub subproblems: u64,
    /// Wall-clock milliseconds.
    pub wall_ms: f64,
}

impl RepairFile {
    /// The file form of a repair of a plan after its first `after` primitives.
    pub fn of(report: &RepairReport) -> RepairFile {
        RepairFile {
            after: report.done,
            expansions: report.stats.expansions,
            full_replan: None,
            status: report.status.as_str().to_owned(),
            subproblems: report.stats.subproblems,
            subtrees: report
                .repaired
                .iter()
                .map(|r| RepairedStepFile {
                    expansions: r.expansions,
                    from: r.primitives.0,
                    level: r.level,
                    step: r.step.to_string(),
                    subproblems: r.subproblems,
                    to: r.primitives.1,
                    whole: r.whole,
                })
                .collect(),
            wall_ms: report.stats.wall_ms,
        }
    }
}

/// Events files larger than this are refused.
pub const MAX_EVENTS_BYTES: u64 = 64 * 1024 * 1024;

/// Parses an events file's text (`hipawo simulate --events`): a list of [`Event`]s in
/// `format` (JSON or RON), ordered by `after` (stably); `path` is used in messages.
pub fn parse_events(
    text: &str,
    format: world_model::world::Format,
    path: &Path,
) -> Result<Vec<Event>, FileError> {
    use world_model::world::Format;
    let mut events: Vec<Event> = match format {
        Format::Ron => file_error::location::parse_ron(text, path)?,
        Format::Json => file_error::location::parse_json(text, path)?,
        Format::Binary => {
            return Err(FileError::whole(
                path,
                "an events file is a .json or .ron file",
            ));
        }
    };
    events.sort_by_key(|e| e.after);
    Ok(events)
}

/// Reads an events file (`.json` or `.ron`), with its text (for locating names when the
/// changes are applied).
pub fn load_events(path: &Path) -> Result<(Vec<Event>, String), FileError> {
    use world_model::world::Format;
    let format = Format::of(path)
        .filter(|f| *f != Format::Binary)
        .ok_or_else(|| FileError::whole(path, "an events file is a .json or .ron file"))?;
    let text = file_error::reading::read_capped(path, MAX_EVENTS_BYTES, "an events file")?;
    Ok((parse_events(&text, format, path)?, text))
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
            repaired: Vec::new(),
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

    /// `old` repaired by `report` after world change `event`: its first `report.done`
    /// primitives, then the new rest; `done` and the event recorded, the repair added to
    /// `repaired`. Without a plan, the file says why and holds no primitives.
    pub fn of_repair(old: &PlanFile, report: &RepairReport, event: Event) -> PlanFile {
        let mut file = old.clone();
        file.budget = report.stats.budget.clone();
        file.done = Some(report.done);
        file.events.push(event);
        file.primitives = report.primitives.iter().map(Action::of).collect();
        file.reason = report.reason.clone();
        file.repaired.push(RepairFile::of(report));
        file.status = report.status.as_str().to_owned();
        file.tree = report.tree.as_ref().map(TreeFile::of);
        file
    }

    /// The plan file of a single-level plan of the abductive planner (`hipawo aec`),
    /// for goal `goal`.
    pub fn of_aec(outcome: &Outcome, stats: &Stats, goal: &str) -> PlanFile {
        let plan = outcome.plan();
        let point = |t: TimePoint| format!("t{}", t.0);
        let narrative = plan.map(|p| Narrative {
            events: p
                .events
                .iter()
                .map(|e| NarrativeEvent {
                    action: e.action.to_string(),
                    compound: e.kind == ec_logic::ActionKind::Compound,
                    end: point(e.end),
                    parent: e.parent,
                    start: point(e.start),
                })
                .collect(),
            orderings: p
                .orderings
                .iter()
                .map(|&(a, b)| (point(a), point(b)))
                .collect(),
        });
        fn tree_of_event(p: &Plan, e: usize) -> TreeFile {
            TreeFile {
                action: p.events[e].action.to_string(),
                children: p
                    .children(e)
                    .into_iter()
                    .map(|c| tree_of_event(p, c))
                    .collect(),
                level: 0,
                subproblem: None,
            }
        }
        let children = plan.map_or_else(Vec::new, |p| {
            p.roots().into_iter().map(|r| tree_of_event(p, r)).collect()
        });
        PlanFile {
            budget: match outcome {
                Outcome::BudgetExhausted(b) => Some(b.to_string()),
                _ => None,
            },
            done: None,
            domain: None,
            events: Vec::new(),
            from: None,
            goal: goal.to_owned(),
            goals: Vec::new(),
            holds: Vec::new(),
            narrative,
            planner: "aec".into(),
            primitives: plan.map_or_else(Vec::new, |p| {
                p.primitives().iter().map(Action::of).collect()
            }),
            reason: None,
            repaired: Vec::new(),
            stats: StatsFile {
                abduced_events: Some(stats.abduced_events),
                backtracks: Some(stats.backtracks),
                deepening_rounds: Some(u64::from(stats.deepening_rounds)),
                expansions: stats.resolution_steps,
                loop_cuts: Some(stats.loop_cuts),
                refinements: Some(stats.refinements),
                wall_ms: stats.wall_ms,
                ..StatsFile::default()
            },
            status: outcome.status().into(),
            tree: Some(TreeFile {
                action: goal.to_owned(),
                children,
                level: 1,
                subproblem: None,
            }),
        }
    }

    /// The nodes the plan visits in `world`: where it starts (`from`, or the world's
    /// start), then the node of each motion primitive `goto`. An error names the
    /// primitive (by its index) or the start that `world` does not have.
    pub fn route(&self, world: &CheckedWorld, goto: &str) -> Result<Vec<usize>, String> {
        let start = match &self.from {
            Some(f) => world
                .node(&f.node)
                .ok_or_else(|| format!("`from` node `{}` is not a node of the world", f.node))?,
            None => world.robot_node as usize,
        };
        let mut path = vec![start];
        for (i, p) in self
            .primitives
            .iter()
            .enumerate()
            .filter(|(_, p)| p.action == goto)
        {
            let Some(ArgFile::Name(name)) = p.args.first() else {
                return Err(format!("primitive {i}: {goto} without a node name"));
            };
            let node = world.node(name).ok_or_else(|| {
                format!("primitive {i}: {goto} to `{name}`, which is not a node of the world")
            })?;
            path.push(node);
        }
        Ok(path)
    }

    /// The node the robot is at after each primitive, on its `route` (as [`Self::route`]
    /// gives it): the node of the last motion primitive `goto` up to it (the start before
    /// the first).
    pub fn positions(&self, route: &[usize], goto: &str) -> Vec<usize> {
        let mut k = 0;
        self.primitives
            .iter()
            .map(|p| {
                k += usize::from(p.action == goto);
                route[k]
            })
            .collect()
    }

    /// The JSON text, pretty-printed.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan file serializes")
    }

    /// Parses a plan file's text; `path` is used in messages (with line:column).
    pub fn parse(text: &str, path: &Path) -> Result<PlanFile, FileError> {
        file_error::location::parse_json(text, path)
    }

    /// Reads and parses a plan file.
    pub fn load(path: &Path) -> Result<PlanFile, FileError> {
        let text = file_error::reading::read_capped(path, MAX_PLAN_BYTES, "a plan file")?;
        PlanFile::parse(&text, path)
    }
}
