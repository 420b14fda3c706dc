//! `hipawo plan`: the contract's §1 and §3.

use crate::shipped;
use clap::ValueEnum;
use hipawo_refine::{Limits, PlanReport, PlannerKind, Status, TreeNode, parse_goal, plan};
use jah_domain::WorldModel;
use jah_domain::hierarchy::{load_hierarchy, load_hierarchy_with};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct PlanArgs {
    /// The world file (.ron, .json or .hwb); default: the shipped world of the paper's Figure 6.
    #[arg(long)]
    pub world: Option<PathBuf>,
    /// The goal, such as `Reported(cup)` or `At(n8)`.
    #[arg(long)]
    pub goal: String,
    /// A hierarchical domain folder (with hierarchy.ron), or the name of a shipped one
    /// (fetch-report, navigation, deliver, fetch-report-floors); default: fetch-report.
    #[arg(long)]
    pub domain: Option<String>,
    /// The planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Hipawo)]
    pub planner: PlannerArg,
    /// Use only the N lowest levels of the domain (2: the paper's L0/L1 experiments).
    #[arg(long)]
    pub levels: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = crate::Format::Text)]
    pub format: crate::Format,
    /// Iterative-deepening bound of every AEC call.
    #[arg(long, default_value_t = 64)]
    pub max_depth: usize,
    /// Wall-clock budget in milliseconds for the whole request.
    #[arg(long)]
    pub timeout_ms: Option<u64>,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
pub enum PlannerArg {
    Hipawo,
    Hp,
    Ca,
    Flat,
}

impl PlannerArg {
    fn kind(self) -> PlannerKind {
        match self {
            PlannerArg::Hipawo => PlannerKind::Hipawo,
            PlannerArg::Hp => PlannerKind::Hp,
            PlannerArg::Ca => PlannerKind::Ca,
            PlannerArg::Flat => PlannerKind::Flat,
        }
    }
}

pub fn run(args: &PlanArgs) -> Result<ExitCode, String> {
    let name = args.domain.as_deref().unwrap_or(shipped::DEFAULT_DOMAIN);
    let path = Path::new(name);
    let mut hierarchy = if path.exists() {
        load_hierarchy(path).map_err(|e| e.to_string())?
    } else if let Some(manifest) = shipped::domain(name) {
        load_hierarchy_with(&manifest, &shipped::read).map_err(|e| e.to_string())?
    } else {
        return Err(format!(
            "{name}: no such domain folder (shipped domains: fetch-report, navigation, deliver, fetch-report-floors)"
        ));
    };
    if let Some(n) = args.levels {
        hierarchy = hierarchy.lowest(n).ok_or_else(|| {
            format!(
                "--levels {n}: domain `{}` has {} levels",
                hierarchy.name,
                hierarchy.levels.len()
            )
        })?;
    }
    let world = match &args.world {
        Some(p) => world_model::world::load_world(p).map_err(|e| e.to_string())?,
        None => {
            let text =
                shipped::read(Path::new(shipped::DEFAULT_WORLD)).map_err(|e| e.to_string())?;
            world_model::world::parse_world(
                &text,
                world_model::world::Format::Ron,
                Path::new(shipped::DEFAULT_WORLD),
            )
            .map_err(|e| e.to_string())?
        }
    };
    let model = WorldModel::new(world);
    let goal = parse_goal(&args.goal, &model).map_err(|e| format!("--goal: {e}"))?;
    let limits = Limits {
        max_depth: args.max_depth,
        timeout: args.timeout_ms.map(Duration::from_millis),
        max_steps: None,
    };
    let report = plan(&hierarchy, &model, &goal, args.planner.kind(), &limits)
        .map_err(|e| format!("--goal: {e}"))?;
    match args.format {
        crate::Format::Json => out!("{}", report_json(&report)?),
        crate::Format::Text => out!("{}", report_text(&report, &hierarchy.name).trim_end()),
    }
    let code = if report.status == Status::Found {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    };
    // The process ends here: its memory goes back to the system at once, without
    // freeing the world model's hundreds of thousands of names and terms one by one
    // (4.5 M instructions, 1.5 % of the process, at 10,000 nodes).
    std::mem::forget((model, hierarchy, report));
    Ok(code)
}

/// A node of the plan tree, written straight to the output (its fields in the order
/// of the names, as the JSON has always had them).
struct TreeJson<'a>(&'a TreeNode);

impl serde::Serialize for TreeJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        struct Children<'a>(&'a [TreeNode]);
        impl serde::Serialize for Children<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_seq(self.0.iter().map(TreeJson))
            }
        }
        let mut m = s.serialize_struct("Tree", 3)?;
        // Written through `collect_str`: the term's text straight into the output.
        struct Text<'a>(&'a ec_logic::Term);
        impl serde::Serialize for Text<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(self.0)
            }
        }
        m.serialize_field("action", &Text(&self.0.action))?;
        m.serialize_field("children", &Children(&self.0.children))?;
        m.serialize_field("level", &self.0.level)?;
        m.end()
    }
}

/// The plan JSON of the contract (§3), with more statistics; fields in the order of
/// their names.
#[derive(serde::Serialize)]
struct ReportJson<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    budget: Option<&'a str>,
    goal: &'a str,
    planner: &'a str,
    primitives: Vec<crate::ActionJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'a str>,
    stats: StatsJson,
    status: &'a str,
    tree: Option<TreeJson<'a>>,
}

#[derive(serde::Serialize)]
struct StatsJson {
    expansions: u64,
    facts: u64,
    subproblems: u64,
    wall_ms: f64,
}

/// The plan JSON of the contract (§3), with more statistics, as text.
pub fn report_json(r: &PlanReport) -> Result<String, String> {
    let report = ReportJson {
        budget: r.stats.budget.as_deref(),
        goal: &r.goal.text,
        planner: r.planner.name(),
        primitives: r.primitives.iter().map(crate::ActionJson).collect(),
        reason: r.reason.as_deref(),
        stats: StatsJson {
            expansions: r.stats.expansions,
            facts: r.stats.facts,
            subproblems: r.stats.subproblems,
            wall_ms: r.stats.wall_ms,
        },
        status: r.status.as_str(),
        tree: r.tree.as_ref().map(TreeJson),
    };
    serde_json::to_string_pretty(&report).map_err(|e| e.to_string())
}

fn report_text(r: &PlanReport, domain: &str) -> String {
    let mut s = String::new();
    match (&r.tree, r.status) {
        (Some(tree), Status::Found) => {
            s += &format!(
                "plan for {} ({}, domain {domain}):\n",
                r.goal.text,
                r.planner.name()
            );
            for line in tree.text().lines() {
                s += &format!("  {line}\n");
            }
            s += "primitives:\n";
            for (i, a) in r.primitives.iter().enumerate() {
                s += &format!("  {:>3}. {a}\n", i + 1);
            }
        }
        _ => {
            s += &format!(
                "{}: {} ({}, domain {domain}): {}\n",
                r.status.as_str(),
                r.goal.text,
                r.planner.name(),
                r.reason.as_deref().unwrap_or("no plan")
            );
        }
    }
    s += &format!(
        "{} expansions, {} sub-problems, {} facts, {:.3} ms\n",
        r.stats.expansions, r.stats.subproblems, r.stats.facts, r.stats.wall_ms
    );
    s
}
