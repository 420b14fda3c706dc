//! The `hipawo` command. Thin: argument parsing and wiring of the library crates.
//!
//! - `hipawo aec [DOMAIN.ron]` plans the problem of a single-level event-calculus domain
//!   with the abductive planner (default: the shipped paper-navigation domain).
//! - `hipawo world build --map M.yaml|--scene S.ron --out W.ron|W.json [--svg F.svg]
//!   [--labels F.png]` builds a world file from a map or an obstacle scene; `hipawo world show --world W --format json` prints one.
//!
//! - `hipawo render --world W [--plan P.json] [--map M.yaml|--scene S.ron] --out F.svg`
//!   draws a world and a plan's path, over the map it came from if given.
//!
//! - `hipawo validate --world W --plan P.json` replays a plan's L0 primitives (contract §4).
//!
//! - `hipawo plan --world W --goal G [--domain D] [--planner P]` plans a task with a
//!   hierarchical domain (contract §1, §3).
//! - `hipawo export-pddl --world W --goal G --out DIR` writes the task as flat PDDL.

use aec_planner::{Config, Outcome, Plan, Planner, Stats};
use clap::{Parser, Subcommand, ValueEnum};
use ec_logic::domain_file::{self, DomainFile};
use ec_logic::{GoalLiteral, Term};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// Prints a line to stdout. When stdout is a closed pipe (`hipawo plan … | head`) the
/// program ends quietly rather than panicking; another write error is reported (exit 2).
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($t)*) {
            $crate::stdout_failed(e);
        }
    }};
}

mod plan_command;
mod shipped;

/// mimalloc: the planner allocates and frees many small terms and goal lists; glibc's
/// allocator was a fifth of the time on large worlds (docs/performance.md). Built
/// without transparent huge pages (the workspace's `no_thp` feature).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Ends the program after a failed write to stdout.
pub(crate) fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("hipawo: cannot write the output: {e}");
    std::process::exit(2);
}

/// The domain `hipawo aec` plans when given no file.
const DEFAULT_DOMAIN: &str = include_str!("../../../domains/aec/paper-navigation.ron");

#[derive(Parser)]
#[command(
    name = "hipawo",
    version,
    about = "Hierarchical task planning for mobile robots (HiPAWO)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a goal in a world with a hierarchical domain (HiPAWO, or a baseline).
    Plan(plan_command::PlanArgs),
    /// Write the task as flat PDDL (domain.pddl, problem.pddl) for other planners.
    ExportPddl(ExportPddlArgs),
    /// Plan the problem of a single-level event-calculus domain file with the abductive
    /// planner (AEC).
    Aec(AecArgs),
    /// World files: build from a map, show, convert.
    #[command(subcommand)]
    World(WorldCommand),
    /// Draw a world file (and a plan's path on it) as SVG.
    Render(RenderArgs),
    /// Replay a plan's primitives on a world: exit 0 only if it is executable and reaches
    /// its goal.
    Validate(ValidateArgs),
}

#[derive(clap::Args)]
struct ExportPddlArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// The goal: Reported(O), Found(O), At(N) or Delivered(O, N).
    #[arg(long)]
    goal: String,
    /// The folder to write domain.pddl and problem.pddl into (made if missing).
    #[arg(long)]
    out: PathBuf,
    /// Moves cost their length in centimetres (`:action-costs`); default: unit costs,
    /// plain STRIPS.
    #[arg(long)]
    action_costs: bool,
}

#[derive(clap::Args)]
struct ValidateArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// The plan JSON (its `primitives` and `goal`).
    #[arg(long)]
    plan: PathBuf,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// A plan JSON (as `hipawo plan --format json` writes): its Goto primitives are drawn
    /// as the robot's path from its start.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Draw the world over this map (ROS map_server YAML), in the map's frame.
    #[arg(long, conflicts_with = "scene")]
    map: Option<PathBuf>,
    /// Or over this obstacle scene (RON), rasterised.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// The SVG to write.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Subcommand)]
enum WorldCommand {
    /// Build a world file from a ROS map_server map: GVD nodes, rooms from the room
    /// segmentation, one space per room.
    Build(BuildArgs),
    /// Print a world file (.ron, .json or .hwb) as JSON, with the same fields as the RON form.
    Show(ShowArgs),
    /// Write a world file in another form (by the extensions: .ron, .json, or the binary
    /// .hwb that loads fastest), after checking it.
    Convert(ConvertArgs),
}

#[derive(clap::Args)]
struct ConvertArgs {
    /// The world file to read.
    #[arg(long)]
    world: PathBuf,
    /// The world file to write (.ron, .json or .hwb).
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["map", "scene"])))]
struct BuildArgs {
    /// The map's YAML file (ROS map_server form).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Or an obstacle scene (RON: walls, boxes, discs, polygons), rasterised at its
    /// resolution.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// The world file to write (.ron, .json or .hwb).
    #[arg(long)]
    out: PathBuf,
    /// Also draw the world as SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Also write a 16-bit PNG with one id per space (0 elsewhere), the map's size.
    #[arg(long)]
    labels: Option<PathBuf>,
    /// Semantics file (RON): named regions that become spaces, objects, the robot's start.
    #[arg(long)]
    semantics: Option<PathBuf>,
    /// Robot radius, metres.
    #[arg(long, default_value_t = 0.2)]
    robot_radius: f64,
}

#[derive(clap::Args)]
struct ShowArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// Output format (JSON only).
    #[arg(long, value_enum, default_value_t = WorldFormat::Json)]
    format: WorldFormat,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum WorldFormat {
    Json,
}

#[derive(clap::Args)]
struct AecArgs {
    /// The domain file (RON); default: the shipped paper-navigation domain.
    domain: Option<PathBuf>,
    /// Goal literal, replacing the file's goal; repeat for a conjunction.
    #[arg(long)]
    goal: Vec<String>,
    /// Initial fluent, replacing the file's initial state; repeatable.
    #[arg(long)]
    initially: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Cap on the number of abduced actions (iterative deepening bound).
    #[arg(long, default_value_t = 64)]
    max_depth: usize,
    /// Wall-clock budget in milliseconds.
    #[arg(long)]
    timeout_ms: Option<u64>,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    Text,
    Json,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Plan(args) => plan_command::run(&args),
        Command::ExportPddl(args) => export_pddl(&args),
        Command::Aec(args) => aec(&args),
        Command::World(WorldCommand::Show(args)) => world_show(&args),
        Command::World(WorldCommand::Build(args)) => world_build(&args),
        Command::World(WorldCommand::Convert(args)) => world_convert(&args),
        Command::Render(args) => render(&args),
        Command::Validate(args) => validate(&args),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("hipawo: {message}");
            ExitCode::from(2)
        }
    }
}

fn aec(args: &AecArgs) -> Result<ExitCode, String> {
    let mut d: DomainFile = match &args.domain {
        Some(path) => domain_file::load_file(path).map_err(|e| e.to_string())?,
        None => domain_file::load_str(
            DEFAULT_DOMAIN,
            Path::new("<shipped>/paper-navigation.ron"),
            "paper-navigation",
        )
        .map_err(|e| e.to_string())?,
    };
    if !args.initially.is_empty() {
        d.problem.initially = args
            .initially
            .iter()
            .map(|f| {
                d.theory.parse_fluent(f).map_err(|e| {
                    format!("--initially `{f}`: column {}: {}", e.offset + 1, e.message)
                })
            })
            .collect::<Result<_, _>>()?;
    }
    if !args.goal.is_empty() {
        d.problem.goal =
            args.goal
                .iter()
                .map(|g| {
                    d.theory.parse_goal(g).map(|(lit, _)| lit).map_err(|e| {
                        format!("--goal `{g}`: column {}: {}", e.offset + 1, e.message)
                    })
                })
                .collect::<Result<_, _>>()?;
    }
    if d.problem.goal.is_empty() {
        return Err(format!(
            "domain `{}` states no goal: give one with --goal",
            d.name
        ));
    }
    let config = Config {
        max_depth: args.max_depth,
        timeout: args.timeout_ms.map(Duration::from_millis),
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    let goal_text = goal_text(&d.problem.goal);
    match args.format {
        Format::Json => {
            let out = plan_json(&outcome, &stats, &goal_text);
            out!(
                "{}",
                serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?
            );
        }
        Format::Text => print_text(&outcome, &stats, &goal_text, &d.name),
    }
    Ok(if outcome.plan().is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Writes `bytes` to `path` through a temporary file, so nothing half-written is left.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = path.with_file_name(format!(
        ".{}.tmp",
        path.file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned())
    ));
    std::fs::write(&tmp, bytes).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: cannot write: {e}", path.display())
    })
}

fn export_pddl(args: &ExportPddlArgs) -> Result<ExitCode, String> {
    let world = world_model::world::load_world(&args.world).map_err(|e| e.to_string())?;
    let model = jah_domain::WorldModel::new(world);
    let goal = hipawo_refine::parse_goal(&args.goal, &model).map_err(|e| format!("--goal: {e}"))?;
    let task = hipawo_refine::pddl::export(&model, &goal, args.action_costs)
        .map_err(|e| format!("--goal: {e}"))?;
    let htn = hipawo_refine::hddl::export(&model, &goal).map_err(|e| format!("--goal: {e}"))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("{}: cannot make the folder: {e}", args.out.display()))?;
    write_atomically(&args.out.join("domain.pddl"), task.domain.as_bytes())?;
    write_atomically(&args.out.join("problem.pddl"), task.problem.as_bytes())?;
    write_atomically(&args.out.join("domain.hddl"), htn.domain.as_bytes())?;
    write_atomically(&args.out.join("problem.hddl"), htn.problem.as_bytes())?;
    eprintln!(
        "{}: domain.pddl, problem.pddl, domain.hddl, problem.hddl ({} nodes)",
        args.out.display(),
        model.node_count()
    );
    Ok(ExitCode::SUCCESS)
}

fn world_build(args: &BuildArgs) -> Result<ExitCode, String> {
    use world_abstraction::{
        build, gvd::GvdParams, occupancy, picture, segmentation::SegmentationParams,
    };
    use world_model::world;
    world::format_of(&args.out).map_err(|e| e.to_string())?;
    if !(args.robot_radius.is_finite() && args.robot_radius > 0.0) {
        return Err(format!(
            "--robot-radius must be a positive number of metres, not {}",
            args.robot_radius
        ));
    }
    let semantics = match &args.semantics {
        Some(p) => {
            Some(world_abstraction::semantics::load_semantics(p).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    let (grid, input) = match (&args.map, &args.scene) {
        (Some(map), _) => (occupancy::load_map(map).map_err(|e| e.to_string())?, map),
        (None, Some(scene)) => (
            world_abstraction::scene::load_scene(scene).map_err(|e| e.to_string())?,
            scene,
        ),
        (None, None) => return Err("give --map or --scene".into()),
    };
    if grid.free_count() == 0 {
        return Err(format!("{}: no free cell", input.display()));
    }
    let params = GvdParams {
        robot_radius: args.robot_radius,
        ..GvdParams::default()
    };
    let built = build::build_world(
        &grid,
        &params,
        &SegmentationParams::default(),
        semantics.as_ref(),
    )
    .map_err(|e| match &args.semantics {
        Some(s) if e.starts_with("region") => format!("{}: {e}", s.display()),
        _ => format!("{}: {e}", input.display()),
    })?;
    // Render everything first, write after: a failure leaves no partial output.
    let svg = args.svg.as_ref().map(|_| picture::world_svg(&grid, &built));
    let labels = args
        .labels
        .as_ref()
        .map(|_| build::labels_png(&built, grid.width(), grid.height()));
    world::save_world(&built.world, &args.out).map_err(|e| e.to_string())?;
    if let (Some(path), Some(svg)) = (&args.svg, svg) {
        write_atomically(path, svg.as_bytes())?;
    }
    if let (Some(path), Some(png)) = (&args.labels, labels) {
        write_atomically(path, &png)?;
    }
    eprintln!(
        "{}: {} rooms, {} nodes, {} edges",
        args.out.display(),
        built.world.rooms.len(),
        built.world.nodes.len(),
        built.world.edges.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// Reads a plan JSON file: its goal and primitives (errors give line:column).
fn read_primitives(
    plan: &Path,
) -> Result<(Option<String>, Vec<world_model::execution::Primitive>), String> {
    use world_model::execution::{MAX_PLAN_BYTES, parse_plan};
    let text = world_model::error::read_capped(plan, MAX_PLAN_BYTES, "a plan file")
        .map_err(|e| e.to_string())?;
    let p = parse_plan(&text, plan).map_err(|e| e.to_string())?;
    Ok((p.goal, p.primitives))
}

fn validate(args: &ValidateArgs) -> Result<ExitCode, String> {
    use world_model::execution::{execute, goal_holds};
    let world = world_model::world::load_world(&args.world).map_err(|e| e.to_string())?;
    let (goal, plan) = read_primitives(&args.plan)?;
    let bad = |m: String| format!("{}: {m}", args.plan.display());
    let goal = goal.ok_or_else(|| bad("no `goal`".into()))?;
    let goal = goal.as_str();
    match execute(&world, &plan) {
        Err(e) => {
            out!("invalid: {e}");
            Ok(ExitCode::from(1))
        }
        Ok(state) => {
            if goal_holds(&world, &state, goal).map_err(bad)? {
                out!(
                    "valid: {} primitives, {:.2} m driven, {goal} holds",
                    plan.len(),
                    state.distance
                );
                Ok(ExitCode::SUCCESS)
            } else {
                out!("invalid: the plan executes but {goal} does not hold at its end");
                Ok(ExitCode::from(1))
            }
        }
    }
}

/// The nodes a plan visits: the robot's start, then the node of each `Goto`.
fn plan_path(world: &world_model::world::CheckedWorld, plan: &Path) -> Result<Vec<usize>, String> {
    use world_model::execution::Arg;
    let (_, primitives) = read_primitives(plan)?;
    let start = world.robot_node as usize;
    let mut path = vec![start];
    for (i, p) in primitives
        .iter()
        .enumerate()
        .filter(|(_, p)| p.action == "Goto")
    {
        let Some(Arg::Name(name)) = p.args.first() else {
            return Err(format!(
                "{}: primitive {i}: Goto without a node name",
                plan.display()
            ));
        };
        let node = world.node(name).ok_or_else(|| {
            format!(
                "{}: primitive {i}: Goto to `{name}`, which is not a node of the world",
                plan.display()
            )
        })?;
        path.push(node);
    }
    Ok(path)
}

fn render(args: &RenderArgs) -> Result<ExitCode, String> {
    let world = world_model::world::load_world(&args.world).map_err(|e| e.to_string())?;
    let path = match &args.plan {
        Some(p) => plan_path(&world, p)?,
        None => Vec::new(),
    };
    let grid = match (&args.map, &args.scene) {
        (Some(m), _) => Some(world_abstraction::occupancy::load_map(m).map_err(|e| e.to_string())?),
        (None, Some(sc)) => {
            Some(world_abstraction::scene::load_scene(sc).map_err(|e| e.to_string())?)
        }
        (None, None) => None,
    };
    let svg = world_abstraction::picture::world_file_svg_over(&world, &path, grid.as_ref());
    write_atomically(&args.out, svg.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

fn world_show(args: &ShowArgs) -> Result<ExitCode, String> {
    let WorldFormat::Json = args.format;
    let w = world_model::world::load_world(&args.world).map_err(|e| e.to_string())?;
    out!(
        "{}",
        serde_json::to_string_pretty(w.world()).map_err(|e| e.to_string())?
    );
    Ok(ExitCode::SUCCESS)
}

fn world_convert(args: &ConvertArgs) -> Result<ExitCode, String> {
    use world_model::world;
    world::format_of(&args.out).map_err(|e| e.to_string())?;
    let w = world::load_world(&args.world).map_err(|e| e.to_string())?;
    world::save_world(w.world(), &args.out).map_err(|e| e.to_string())?;
    Ok(ExitCode::SUCCESS)
}

fn goal_text(goal: &[GoalLiteral]) -> String {
    goal.iter()
        .map(|g| g.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A primitive action as the plan JSON of contract §3 has it: `{"action": "Goto",
/// "args": ["n5", 150]}` (integers as numbers, other arguments as text), written
/// straight to the output.
pub(crate) struct ActionJson<'a>(pub &'a Term);

impl serde::Serialize for ActionJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{SerializeSeq, SerializeStruct};
        struct Args<'a>(&'a [Term]);
        impl serde::Serialize for Args<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let mut seq = s.serialize_seq(Some(self.0.len()))?;
                for a in self.0 {
                    match a {
                        Term::Int(i) => seq.serialize_element(i)?,
                        Term::Sym(sym) => seq.serialize_element(sym.as_str())?,
                        other => seq.serialize_element(&other.to_string())?,
                    }
                }
                seq.end()
            }
        }
        let t = self.0;
        let mut m = s.serialize_struct("Action", 2)?;
        match t.functor() {
            Some((f, _)) => m.serialize_field("action", f.as_str())?,
            None => m.serialize_field("action", &t.to_string())?,
        }
        m.serialize_field("args", &Args(t.args()))?;
        m.end()
    }
}

pub(crate) fn action_json(t: &Term) -> Value {
    serde_json::to_value(ActionJson(t)).expect("an action serializes")
}

fn tree_json(p: &Plan, e: usize) -> Value {
    let children: Vec<Value> = p.children(e).into_iter().map(|c| tree_json(p, c)).collect();
    json!({"action": p.events[e].action.to_string(), "level": 0, "children": children})
}

fn stats_json(s: &Stats) -> Value {
    json!({
        "wall_ms": s.wall_ms,
        "expansions": s.resolution_steps,
        "abduced_events": s.abduced_events,
        "refinements": s.refinements,
        "deepening_rounds": s.deepening_rounds,
        "backtracks": s.backtracks,
        "loop_cuts": s.loop_cuts,
    })
}

fn plan_json(outcome: &Outcome, stats: &Stats, goal: &str) -> Value {
    let (primitives, children) = match outcome.plan() {
        Some(p) => (
            p.primitives().iter().map(action_json).collect::<Vec<_>>(),
            p.roots()
                .into_iter()
                .map(|r| tree_json(p, r))
                .collect::<Vec<_>>(),
        ),
        None => (Vec::new(), Vec::new()),
    };
    let mut out = json!({
        "status": outcome.status(),
        "planner": "aec",
        "goal": goal,
        "primitives": primitives,
        "tree": {"action": goal, "level": 1, "children": children},
        "stats": stats_json(stats),
    });
    if let Some(p) = outcome.plan() {
        // The partially ordered narrative: every event with its time points, and the
        // orderings between time points (t0 is the start; t1, the end, follows all).
        let events: Vec<Value> = p
            .events
            .iter()
            .map(|e| {
                json!({
                    "action": e.action.to_string(),
                    "start": format!("t{}", e.start.0),
                    "end": format!("t{}", e.end.0),
                    "compound": e.kind == ec_logic::ActionKind::Compound,
                    "parent": e.parent,
                })
            })
            .collect();
        let orderings: Vec<Value> = p
            .orderings
            .iter()
            .map(|(a, b)| json!([format!("t{}", a.0), format!("t{}", b.0)]))
            .collect();
        out["narrative"] = json!({"events": events, "orderings": orderings});
    }
    if let Outcome::BudgetExhausted(b) = outcome {
        out["budget"] = json!(b.to_string());
    }
    out
}

fn print_text(outcome: &Outcome, stats: &Stats, goal: &str, name: &str) {
    match outcome {
        Outcome::Found(p) => {
            out!("plan for {goal} in domain {name}:");
            for line in p.tree_text().lines() {
                out!("  {line}");
            }
            out!("primitives:");
            for (i, a) in p.primitives().iter().enumerate() {
                out!("  {:>3}. {a}", i + 1);
            }
        }
        Outcome::NoPlan => {
            out!("no plan for {goal} in domain {name}: the search space is exhausted")
        }
        Outcome::BudgetExhausted(b) => {
            out!("no plan for {goal} in domain {name}: the {b} budget ran out")
        }
    }
    out!(
        "{} resolution steps, {} refinements, {} deepening rounds, {:.3} ms",
        stats.resolution_steps,
        stats.refinements,
        stats.deepening_rounds,
        stats.wall_ms
    );
}
