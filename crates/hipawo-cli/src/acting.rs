//! `hipawo repair` and `hipawo simulate`: a plan carried out while the world changes
//! (docs/cli.md). The repair itself is the library's ([`hipawo_refine::repair`]).

use crate::inputs::{self, Failure};
use crate::plan_command::{BudgetArgs, PlannerArg};
use hipawo_refine::plan_file::{Event, FullReplanFile, PlanFile, Start};
use hipawo_refine::{
    Limits, PlanReport, RepairReport, Status, Worlds, parse_goal, plan_from, repair, start_state,
    validate,
};
use jah_domain::{Hierarchy, WorldModel};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use world_model::changes::ChangeSet;
use world_model::world::CheckedWorld;

#[derive(clap::Args)]
pub struct RepairArgs {
    /// The world file the plan was made for (before its `events`, if it has any).
    #[arg(long)]
    world: PathBuf,
    /// The plan JSON (as `hipawo plan --format json` writes).
    #[arg(long)]
    plan: PathBuf,
    /// How many of the plan's primitives the robot has executed.
    #[arg(long)]
    done: usize,
    /// The change set (JSON or RON) that became true after them.
    #[arg(long)]
    changes: PathBuf,
    /// The plan's domain: a folder or a shipped one's name; default: the plan's own
    /// `domain`, else fetch-report.
    #[arg(long)]
    domain: Option<String>,
    /// Also plan the rest of the task afresh from the same state, and report both.
    #[arg(long)]
    compare_full: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = crate::Format::Text)]
    format: crate::Format,
    #[command(flatten)]
    budget: BudgetArgs,
}

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read (before the plan is made).
    #[arg(long)]
    changes: Option<PathBuf>,
    /// The goal, as `hipawo plan` takes it.
    #[arg(long, required = true)]
    goal: Vec<String>,
    /// The world's changes as the robot goes: a JSON or RON list of
    /// `{"after": K, "changes": {…}}`, each change set becoming true after the K-th
    /// primitive executed.
    #[arg(long)]
    events: PathBuf,
    /// A hierarchical domain folder or a shipped one's name; default: fetch-report.
    #[arg(long)]
    domain: Option<String>,
    /// The planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Hipawo)]
    planner: PlannerArg,
    /// Start from node NODE (heading HEADING degrees) instead of the world's start.
    #[arg(long, value_name = "NODE[:HEADING]")]
    from: Option<String>,
    /// A task fluent that already holds; repeatable.
    #[arg(long)]
    holds: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = crate::Format::Text)]
    format: crate::Format,
    #[command(flatten)]
    budget: BudgetArgs,
}

/// `hipawo repair`.
pub fn repair_command(args: &RepairArgs) -> Result<ExitCode, Failure> {
    let plan = PlanFile::load(&args.plan)?;
    let path = args.plan.display();
    if plan.status != "found" {
        return Err(Failure::Input(format!(
            "{path}: holds no plan ({}) to repair",
            plan.status
        )));
    }
    let domain = args
        .domain
        .clone()
        .or_else(|| plan.domain.clone())
        .unwrap_or_else(|| crate::shipped::DEFAULT_DOMAIN.to_owned());
    let hierarchy = inputs::domain(&domain, None)?;
    let world = inputs::world(Some(&args.world), None)?;
    if let Some(e) = plan.events.iter().find(|e| e.after > args.done) {
        return Err(Failure::Input(format!(
            "{path}: its world changed after {} primitives, later than --done {}",
            e.after, args.done
        )));
    }
    let (set, text) = world_model::changes::load_changes(&args.changes)?;
    let mut history = History::new(world, &plan, &args.plan)?;
    for e in &plan.events {
        history.change(e.after, &e.changes, "", &args.plan)?;
    }
    let limits = args.budget.limits();
    let (report, file) = history.repair(
        &hierarchy,
        (&plan, &args.plan),
        (args.done, &set, &text, &args.changes),
        &limits,
    )?;
    let mut file = file;
    if args.compare_full && report.status == Status::Found {
        let fresh = history.plan_rest(&hierarchy, &plan, &report, &limits)?;
        if let Some(last) = file.repaired.last_mut() {
            last.full_replan = Some(FullReplanFile {
                expansions: fresh.stats.expansions,
                primitives: fresh.primitives.len(),
                status: fresh.status.as_str().to_owned(),
                subproblems: fresh.stats.subproblems,
                wall_ms: fresh.stats.wall_ms,
            });
        }
    }
    match args.format {
        crate::Format::Json => out!("{}", file.to_json()),
        crate::Format::Text => out!("{}", repair_text(&report, &file).trim_end()),
    }
    let status = report.status;
    // The process ends here: its memory goes back whole, not structure by structure.
    std::mem::forget((history, hierarchy, report, file));
    Ok(exit_of(status))
}

/// `hipawo simulate`.
pub fn simulate_command(args: &SimulateArgs) -> Result<ExitCode, Failure> {
    let domain = args
        .domain
        .clone()
        .unwrap_or_else(|| crate::shipped::DEFAULT_DOMAIN.to_owned());
    let hierarchy = inputs::domain(&domain, None)?;
    let world = inputs::world(Some(&args.world), args.changes.as_deref())?;
    let (events, text) = hipawo_refine::plan_file::load_events(&args.events)?;
    let (start, heading) = inputs::start(&world, args.from.as_deref())?;
    let model = WorldModel::new(world.clone()).with_start(start, heading);
    let goal = parse_goal(&args.goal.join(", "), &model)
        .map_err(|e| Failure::Input(format!("--goal: {e}")))?;
    let holds = inputs::holds(&args.holds)?;
    let state = start_state(&hierarchy, &model, &holds)
        .map_err(|e| Failure::Input(format!("--holds: {e}")))?;
    let limits = args.budget.limits();
    let report = plan_from(
        &hierarchy,
        &model,
        &goal,
        args.planner.kind(),
        &limits,
        &state,
    )
    .map_err(|e| Failure::Input(format!("--goal: {e}")))?;
    let mut plan = PlanFile::of_report(&report, &domain);
    if args.from.is_some() {
        plan.from = Some(Start {
            node: model.levels[0].names[model.start as usize].to_owned(),
            heading: model.heading,
        });
    }
    plan.holds = args.holds.clone();
    let mut lines = vec![format!(
        "planned {} ({}): {} primitives, {} sub-problems, {:.3} ms",
        goal.text,
        report.planner.name(),
        report.primitives.len(),
        report.stats.subproblems,
        report.stats.wall_ms
    )];
    let mut history = History::new(world, &plan, &args.events)?;
    let mut status = report.status;
    for event in &events {
        if status != Status::Found {
            break;
        }
        if event.after > plan.primitives.len() {
            lines.push(format!(
                "after {}: not reached (the plan ended after {} primitives): its changes are not applied",
                event.after,
                plan.primitives.len()
            ));
            continue;
        }
        let (report, next) = history.repair(
            &hierarchy,
            (&plan, &args.events),
            (event.after, &event.changes, &text, &args.events),
            &limits,
        )?;
        lines.push(format!("after {}: {}", event.after, summary(&report)));
        status = report.status;
        plan = match report.status {
            Status::Found => next,
            // The robot stops where it is: the trace is what it executed.
            _ => PlanFile {
                primitives: plan.primitives[..event.after].to_vec(),
                tree: None,
                ..next
            },
        };
    }
    plan.done = None;
    match args.format {
        crate::Format::Json => out!("{}", plan.to_json()),
        crate::Format::Text => {
            for l in &lines {
                out!("{l}");
            }
            out!("executed:");
            for (i, a) in plan.primitives.iter().enumerate() {
                out!(
                    "  {:>3}. {}",
                    i + 1,
                    a.term().map_or_else(String::new, |t| t.to_string())
                );
            }
            if status == Status::Found {
                out!("{}", history.check(&hierarchy, &plan)?);
            } else {
                out!("stopped: {}", plan.reason.as_deref().unwrap_or("no plan"));
            }
        }
    }
    Ok(exit_of(status))
}

/// The world a plan runs through: the world it started in, then each change (`hipawo
/// validate`, `repair` and `simulate`).
pub(crate) struct History {
    first: WorldModel,
    then: Vec<(usize, WorldModel)>,
    start: (u32, f64),
}

impl History {
    /// `world`, the plan starting where its `from` says.
    pub(crate) fn new(
        world: CheckedWorld,
        plan: &PlanFile,
        path: &Path,
    ) -> Result<History, Failure> {
        let start = match &plan.from {
            Some(from) => {
                let n = world.node(&from.node).ok_or_else(|| {
                    Failure::Input(format!(
                        "{}: `from` node `{}` is not a node of the world",
                        path.display(),
                        from.node
                    ))
                })?;
                (n as u32, from.heading)
            }
            None => (world.robot_node, world.elements().robot.heading),
        };
        Ok(History {
            first: WorldModel::new(world).with_start(start.0, start.1),
            then: Vec::new(),
            start,
        })
    }

    /// The world as it is now, after every change so far.
    fn current(&self) -> &CheckedWorld {
        self.then
            .last()
            .map_or(&self.first.world, |(_, m)| &m.world)
    }

    /// The world changes by `set` (read from `text` of `file`) after `after` primitives.
    pub(crate) fn change(
        &mut self,
        after: usize,
        set: &ChangeSet,
        text: &str,
        file: &Path,
    ) -> Result<(), Failure> {
        let world = set.apply_to(self.current(), text, file)?;
        let model = WorldModel::new(world).with_start(self.start.0, self.start.1);
        self.then.push((after, model));
        Ok(())
    }

    /// The worlds so far, each model starting where the plan does.
    pub(crate) fn worlds(&self) -> Worlds<'_> {
        Worlds {
            first: &self.first,
            then: self.then.iter().map(|(k, m)| (*k, m)).collect(),
        }
    }

    /// Repairs `plan` (read from `source`) after its first `done` primitives, when `set`
    /// (read from `text` of `file`) becomes true; the change is then part of the history.
    fn repair(
        &mut self,
        h: &Hierarchy,
        (plan, source): (&PlanFile, &Path),
        (done, set, text, file): (usize, &ChangeSet, &str, &Path),
        limits: &Limits,
    ) -> Result<(RepairReport, PlanFile), Failure> {
        let after = set.apply_to(self.current(), text, file)?;
        let after = WorldModel::new(after).with_start(self.start.0, self.start.1);
        let report = repair(h, (&self.worlds(), &after), plan, done, limits)
            .map_err(|e| Failure::Input(format!("{}: {e}", source.display())))?;
        let event = Event {
            after: done,
            changes: set.clone(),
        };
        let file_out = PlanFile::of_repair(plan, &report, event);
        self.then.push((done, after));
        Ok((report, file_out))
    }

    /// The rest of the task planned afresh from where `report` has the robot, on the world
    /// as it is now.
    fn plan_rest(
        &self,
        h: &Hierarchy,
        plan: &PlanFile,
        report: &RepairReport,
        limits: &Limits,
    ) -> Result<PlanReport, Failure> {
        let (_, now) = self.then.last().expect("a repair changed the world");
        let goal = parse_goal(&plan.goal, now).map_err(|e| Failure::Input(e.to_string()))?;
        plan_from(h, now, &goal, report.planner, limits, &report.now)
            .map_err(|e| Failure::Input(e.to_string()))
    }

    /// Whether `plan` executes through the history and reaches its goal, in words.
    fn check(&self, h: &Hierarchy, plan: &PlanFile) -> Result<String, Failure> {
        Ok(
            match validate(h, &self.worlds(), plan).map_err(|e| Failure::Input(e.to_string()))? {
                Ok(v) => format!(
                    "the trace executes on the changing world: {} primitives, {:.2} m driven, {} holds",
                    v.primitives, v.distance, plan.goal
                ),
                Err(e) => format!("the trace does not execute: {e}"),
            },
        )
    }
}

fn exit_of(status: Status) -> ExitCode {
    if status == Status::Found {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// A repair in one line.
fn summary(r: &RepairReport) -> String {
    if r.status != Status::Found {
        return format!(
            "{}: {}",
            r.status.as_str(),
            r.reason.as_deref().unwrap_or("no plan")
        );
    }
    let parts: Vec<String> = r
        .repaired
        .iter()
        .map(|s| {
            let what = if s.whole {
                "the goal planned afresh".to_owned()
            } else {
                format!("`{}` (L{}) refined again", s.step, s.level)
            };
            format!(
                "{what}: primitives {}..{}, {} sub-problem{}",
                s.primitives.0 + 1,
                s.primitives.1,
                s.subproblems,
                if s.subproblems == 1 { "" } else { "s" }
            )
        })
        .collect();
    let what = if parts.is_empty() {
        "the plan stands".to_owned()
    } else {
        parts.join("; ")
    };
    format!(
        "{what} ({} expansions, {:.3} ms)",
        r.stats.expansions, r.stats.wall_ms
    )
}

fn repair_text(r: &RepairReport, file: &PlanFile) -> String {
    let mut s = format!("after {} primitives: {}\n", r.done, summary(r));
    if let Some(f) = file.repaired.last().and_then(|x| x.full_replan.as_ref()) {
        s += &format!(
            "planned afresh instead: {} primitives, {} sub-problems, {} expansions, {:.3} ms ({})\n",
            f.primitives, f.subproblems, f.expansions, f.wall_ms, f.status
        );
    }
    if r.status == Status::Found {
        s += "primitives (executed first):\n";
        for (i, a) in r.primitives.iter().enumerate() {
            let mark = if i < r.done { '*' } else { ' ' };
            s += &format!(" {mark}{:>3}. {a}\n", i + 1);
        }
    }
    s
}
