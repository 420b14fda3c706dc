//! `hipawo plan`: a task planned with a hierarchical domain, from the world's start or
//! from the robot's current state (docs/cli.md).

use crate::dump::Dump;
use crate::inputs::{self, Failure};
use clap::ValueEnum;
use hipawo_refine::plan_file::{PlanFile, Start};
use hipawo_refine::{
    Limits, PlanReport, PlannerKind, Status, parse_goal, plan_from, plan_watched, start_state,
};
use jah_domain::FactOrder;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct PlanArgs {
    /// The world file (.ron, .json or .hwb); default: the shipped world of the paper's Figure 6.
    #[arg(long)]
    pub world: Option<PathBuf>,
    /// A change set (JSON or RON) applied to the world as it is read.
    #[arg(long)]
    pub changes: Option<PathBuf>,
    /// The goal, such as `Reported(cup)`; several literals separated by commas
    /// (`Delivered(cup, n9), Delivered(book, n3)`), or the option repeated: all must hold.
    #[arg(long, required = true)]
    pub goal: Vec<String>,
    /// A hierarchical domain folder (with hierarchy.ron) or that file, or the name of a
    /// shipped one (fetch-report, navigation, deliver, fetch-report-floors, tidy, doors,
    /// inspect); default: fetch-report.
    #[arg(long)]
    pub domain: Option<String>,
    /// The planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Hipawo)]
    pub planner: PlannerArg,
    /// Use only the N lowest levels of the domain (2: the paper's L0/L1 experiments).
    #[arg(long)]
    pub levels: Option<usize>,
    /// Plan from node NODE (heading HEADING degrees, REP 103; the world's heading if
    /// omitted) instead of the world's start.
    #[arg(long, value_name = "NODE[:HEADING]")]
    pub from: Option<String>,
    /// A task fluent that already holds, such as `Found(cup)`; repeatable.
    #[arg(long)]
    pub holds: Vec<String>,
    /// Output format: the plan as text or JSON, or for an executor — a BehaviorTree.CPP
    /// v4 tree of nav2 actions (`bt-xml`), the moves as nav2 pose lists (`nav2-poses`),
    /// the plan tree for Graphviz (`dot`).
    #[arg(long, value_enum, default_value_t = PlanFormat::Text)]
    pub format: PlanFormat,
    /// The robot's speed for estimated durations (`bt-xml`, `nav2-poses`, `dot`), metres per
    /// second.
    #[arg(long, default_value_t = 0.5)]
    pub speed: f64,
    /// The robot's turn rate for estimated durations, degrees per second.
    #[arg(long, default_value_t = 90.0)]
    pub turn_rate: f64,
    /// How the world's facts order the planner's choices of move and entry node: the
    /// shortest route first (`route`), as the world file lists them (`world`, the
    /// condition of the paper's experiments), or shuffled by a seed (`shuffled:SEED`).
    /// Plans are proved either way; the order changes how much the search backtracks.
    #[arg(long, value_name = "route|world|shuffled:SEED", default_value = "route", value_parser = FactOrder::parse)]
    pub ordering: FactOrder,
    #[command(flatten)]
    pub budget: BudgetArgs,
    /// Write every call of the abductive planner into folder DIR (made if missing) as a
    /// domain file `subproblem-NNN.ron`, with `subproblems.json` saying how each was
    /// searched: `hipawo aec` plans one again alone.
    #[arg(long, value_name = "DIR")]
    pub dump_subproblems: Option<PathBuf>,
}

/// What `hipawo plan` writes.
#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
pub enum PlanFormat {
    Text,
    Json,
    BtXml,
    Nav2Poses,
    Dot,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
pub enum PlannerArg {
    Hipawo,
    Hp,
    Ca,
    Flat,
}

impl PlannerArg {
    pub fn kind(self) -> PlannerKind {
        match self {
            PlannerArg::Hipawo => PlannerKind::Hipawo,
            PlannerArg::Hp => PlannerKind::Hp,
            PlannerArg::Ca => PlannerKind::Ca,
            PlannerArg::Flat => PlannerKind::Flat,
        }
    }
}

/// The budgets of a request to the hierarchical planners (`plan`, `repair`, `simulate`).
#[derive(clap::Args)]
pub struct BudgetArgs {
    /// Iterative-deepening bound of every AEC call.
    #[arg(long, default_value_t = 64)]
    pub max_depth: usize,
    /// Wall-clock budget in milliseconds of each request: the plan, or the repair (in
    /// `simulate`, the first plan and each repair); 0 for none.
    #[arg(long, default_value_t = 10_000)]
    pub timeout_ms: u64,
}

impl BudgetArgs {
    /// The limits they give.
    pub fn limits(&self) -> Limits {
        Limits {
            max_depth: self.max_depth,
            timeout: timeout(self.timeout_ms),
            max_steps: None,
        }
    }
}

/// The time budget `--timeout-ms` gives.
pub fn timeout(ms: u64) -> Option<Duration> {
    (ms > 0).then(|| Duration::from_millis(ms))
}

pub fn run(args: &PlanArgs) -> Result<ExitCode, Failure> {
    let domain_name = args
        .domain
        .clone()
        .unwrap_or_else(|| crate::shipped::DEFAULT_DOMAIN.to_owned());
    let hierarchy = inputs::domain(&domain_name, args.levels)?;
    let world = inputs::world(args.world.as_deref(), args.changes.as_deref())?;
    let (start, heading) = inputs::start(&world, args.from.as_deref())?;
    let model = jah_domain::WorldModel::new(world)
        .with_start(start, heading)
        .with_order(args.ordering);
    let goal = parse_goal(&args.goal.join(", "), &model)
        .map_err(|e| Failure::Input(format!("--goal: {e}")))?;
    let holds = inputs::holds(&args.holds)?;
    let state = start_state(&hierarchy, &model, &holds)
        .map_err(|e| Failure::Input(format!("--holds: {e}")))?;
    let limits = args.budget.limits();
    let request = (&goal, args.planner.kind(), &limits);
    let report = match &args.dump_subproblems {
        None => plan_from(&hierarchy, &model, &goal, request.1, &limits, &state),
        Some(dir) => {
            let mut dump = Dump::new(dir)?;
            let report = plan_watched(&hierarchy, &model, request, &state, &mut |s| dump.write(s));
            dump.finish()?;
            report
        }
    }
    .map_err(|e| Failure::Input(format!("--goal: {e}")))?;
    let mut file = PlanFile::of_report(&report, &domain_name);
    if args.from.is_some() {
        file.from = Some(Start {
            node: model.levels[0].names[model.start as usize].to_owned(),
            heading: model.heading,
        });
    }
    file.holds = args.holds.clone();
    match args.format {
        PlanFormat::Json => out!("{}", file.to_json()),
        PlanFormat::Text => out!("{}", report_text(&report, &hierarchy.name).trim_end()),
        PlanFormat::BtXml | PlanFormat::Nav2Poses | PlanFormat::Dot => {
            if !(args.speed > 0.0 && args.turn_rate > 0.0) {
                return Err(Failure::Input(
                    "--speed and --turn-rate must be positive".into(),
                ));
            }
            if report.status != Status::Found {
                eprintln!(
                    "hipawo: {}: {}",
                    report.status.as_str(),
                    report.reason.as_deref().unwrap_or("no plan")
                );
            } else {
                out!(
                    "{}",
                    executor_text(&file, &model, &hierarchy, args).trim_end()
                );
            }
        }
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

/// The plan in one of the executors' formats.
fn executor_text(
    file: &PlanFile,
    model: &jah_domain::WorldModel,
    h: &jah_domain::Hierarchy,
    args: &PlanArgs,
) -> String {
    use hipawo_refine::executors::{self, Pace};
    let pace = Pace {
        speed: args.speed,
        turn_rate: args.turn_rate,
    };
    let steps = executors::steps(file, &model.world, &h.roles, pace)
        .expect("a plan made on the world names its nodes");
    let tree = executors::plan_tree(file, &steps);
    match args.format {
        PlanFormat::BtXml => executors::behavior_tree::behavior_tree_xml(&tree, &steps),
        PlanFormat::Nav2Poses => executors::nav2_poses::nav2_poses_yaml(&steps),
        _ => executors::dot::plan_dot(&tree, &steps),
    }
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
