//! The `hipawo` command. Thin: argument parsing and wiring of the library crates.
//!
//! - `hipawo plan --world W --goal G [--domain D] [--planner P] [--from N[:H]] [--holds F]…`
//!   plans a task with a hierarchical domain (docs/cli.md).
//! - `hipawo validate --world W --plan P.json [--domain D] [--changes C]` checks a plan of
//!   any domain on a world.
//! - `hipawo repair --world W --plan P.json --done K --changes C` repairs a plan begun when
//!   the world changes; `hipawo simulate --world W --goal G --events E` carries a plan out
//!   through a list of changes, repairing it after each.
//! - `hipawo aec [DOMAIN.ron]` plans the problem of a single-level event-calculus domain.
//! - `hipawo world build|show|convert|apply|export`: world files from maps, as JSON, in
//!   another form, with a change set applied, for other stacks (nav2's route graph).
//! - `hipawo render --world W [--plan P.json] [--map M.yaml|--scene S.ron] --out F.svg`
//!   draws a world and a plan's path, over the map it came from if given; `hipawo view
//!   --world W [--plan P.json] [--map M.yaml|--scene S.ron] --out F.html` writes the
//!   same as a page to pan, zoom and select the plan's steps in.
//! - `hipawo export-pddl --world W --goal G --out DIR` writes the task as flat PDDL and HDDL.

use aec_planner::{Abduce, Config, Outcome, Planner, Stats};
use clap::{Parser, Subcommand, ValueEnum};
use ec_logic::domain_file::{self, DomainFile};
use hipawo_refine::plan_file::PlanFile;
use inputs::Failure;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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

mod acting;
mod dump;
mod inputs;
mod pictures;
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
    /// World files: build from a map, show, convert, apply a change set.
    #[command(subcommand)]
    World(WorldCommand),
    /// Draw a world file (and a plan's path on it) as SVG.
    Render(pictures::RenderArgs),
    /// Write a world (and a plan) as one self-contained HTML page: the world's levels over
    /// its map, the plan's tree beside it; select a step to see its part of the route.
    View(pictures::ViewArgs),
    /// Check a plan of any domain on a world: exit 0 only if every primitive is
    /// executable (motion by its geometry, the rest by the domain's L0 theory) and the
    /// goal holds at its end.
    Validate(ValidateArgs),
    /// Repair a plan the robot has begun when the world changes: the sub-trees of the plan
    /// the change breaks are refined again, the rest kept.
    Repair(acting::RepairArgs),
    /// Carry out a plan while the world changes as an events file says, repairing it
    /// after each change as an executive would; the executed trace.
    Simulate(acting::SimulateArgs),
}

#[derive(clap::Args)]
struct ExportPddlArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read.
    #[arg(long)]
    changes: Option<PathBuf>,
    /// The goal: Reported(O), Found(O), At(N) or Delivered(O, N), or several of them
    /// separated by commas (or the option repeated).
    #[arg(long, required = true)]
    goal: Vec<String>,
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
    /// The plan JSON (as `hipawo plan --format json` writes).
    #[arg(long)]
    plan: PathBuf,
    /// The plan's domain: a folder or a shipped one's name; default: the plan's own
    /// `domain`, else fetch-report.
    #[arg(long)]
    domain: Option<String>,
    /// A change set that became true after the plan's `done` primitives (after none if
    /// the plan has no `done`).
    #[arg(long)]
    changes: Option<PathBuf>,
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
    /// Write the world with a change set applied (edges blocked or reopened, nodes
    /// closed, objects moved).
    Apply(ApplyArgs),
    /// Write the world for another stack: its node graph as the nav2 Route Server's
    /// GeoJSON (`nav2-route`), its rooms, spaces and doors as JSON (`rooms-json`).
    Export(ExportArgs),
}

#[derive(clap::Args)]
struct ExportArgs {
    /// The world file to read.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read.
    #[arg(long)]
    changes: Option<PathBuf>,
    /// What to write.
    #[arg(long, value_enum)]
    format: ExportFormat,
    /// The file to write; default: stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum ExportFormat {
    Nav2Route,
    RoomsJson,
}

#[derive(clap::Args)]
struct ApplyArgs {
    /// The world file to read.
    #[arg(long)]
    world: PathBuf,
    /// The change set (JSON or RON).
    #[arg(long)]
    changes: PathBuf,
    /// The world file to write (.ron, .json or .hwb).
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args)]
struct ConvertArgs {
    /// The world file to read.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read.
    #[arg(long)]
    changes: Option<PathBuf>,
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
    /// Longest straight shortcut between two nodes of one room, or of two rooms through
    /// their door, metres (0: the GVD's edges only).
    #[arg(long, default_value_t = 8.0)]
    shortcut_length: f64,
    /// No nodes beside the obstacles' corners: the GVD's nodes (and bridges) only.
    #[arg(long)]
    no_corner_nodes: bool,
}

#[derive(clap::Args)]
struct ShowArgs {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read.
    #[arg(long)]
    changes: Option<PathBuf>,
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
    /// What a fluent of the goal or of a precondition may be established by abducing:
    /// any action, primitive actions only, or compound actions only (as HiPAWO's
    /// sub-problems do; `subproblems.json` of `plan --dump-subproblems` says which).
    #[arg(long, value_enum, default_value_t = AbduceArg::Any)]
    abduce: AbduceArg,
    /// Wall-clock budget in milliseconds; 0 for none.
    #[arg(long, default_value_t = 10_000)]
    timeout_ms: u64,
    /// Search without the reachability bound (as `hipawo plan`'s calls do): the same
    /// plans' length, more resolution steps.
    #[arg(long)]
    no_reachability_bound: bool,
}

#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum AbduceArg {
    Any,
    Primitives,
    Compounds,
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
        Command::World(WorldCommand::Apply(args)) => world_apply(&args),
        Command::World(WorldCommand::Export(args)) => world_export(&args),
        Command::Render(args) => pictures::render(&args),
        Command::View(args) => pictures::view(&args),
        Command::Validate(args) => validate(&args),
        Command::Repair(args) => acting::repair_command(&args),
        Command::Simulate(args) => acting::simulate_command(&args),
    };
    match result {
        Ok(code) => code,
        Err(Failure::Input(message)) => {
            eprintln!("hipawo: {message}");
            ExitCode::from(2)
        }
    }
}

/// A failure with this message.
pub(crate) fn input(message: impl Into<String>) -> Failure {
    Failure::Input(message.into())
}

fn aec(args: &AecArgs) -> Result<ExitCode, Failure> {
    let mut d: DomainFile = match &args.domain {
        Some(path) => domain_file::load_file(path).map_err(|e| input(e.to_string()))?,
        None => domain_file::load_str(
            DEFAULT_DOMAIN,
            Path::new("<shipped>/paper-navigation.ron"),
            "paper-navigation",
        )
        .map_err(|e| input(e.to_string()))?,
    };
    if !args.initially.is_empty() {
        d.problem.initially = args
            .initially
            .iter()
            .map(|f| {
                d.theory.parse_fluent(f).map_err(|e| {
                    input(format!(
                        "--initially `{f}`: column {}: {}",
                        e.offset + 1,
                        e.message
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
    }
    if !args.goal.is_empty() {
        d.problem.goal = args
            .goal
            .iter()
            .map(|g| {
                d.theory.parse_goal(g).map(|(lit, _)| lit).map_err(|e| {
                    input(format!(
                        "--goal `{g}`: column {}: {}",
                        e.offset + 1,
                        e.message
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
    }
    if d.problem.goal.is_empty() && d.problem.tasks.is_empty() {
        return Err(input(format!(
            "domain `{}` states no goal (and no tasks): give one with --goal",
            d.name
        )));
    }
    let config = Config {
        max_depth: args.max_depth,
        timeout: plan_command::timeout(args.timeout_ms),
        abduce: match args.abduce {
            AbduceArg::Any => Abduce::Any,
            AbduceArg::Primitives => Abduce::Primitives,
            AbduceArg::Compounds => Abduce::Compounds,
        },
        reachability_bound: !args.no_reachability_bound,
        ..Config::default()
    };
    let (outcome, stats) = Planner::new(&d.theory, config).plan(&d.problem);
    let goal_text = goal_text(&d.problem);
    match args.format {
        Format::Json => out!(
            "{}",
            PlanFile::of_aec(&outcome, &stats, &goal_text).to_json()
        ),
        Format::Text => print_text(&outcome, &stats, &goal_text, &d.name),
    }
    Ok(if outcome.plan().is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn export_pddl(args: &ExportPddlArgs) -> Result<ExitCode, Failure> {
    let world = inputs::world(Some(&args.world), args.changes.as_deref())?;
    let model = jah_domain::WorldModel::new(world);
    let goal = hipawo_refine::parse_goal(&args.goal.join(", "), &model)
        .map_err(|e| input(format!("--goal: {e}")))?;
    let task = hipawo_refine::pddl::export(&model, &goal, args.action_costs)
        .map_err(|e| input(format!("--goal: {e}")))?;
    let htn =
        hipawo_refine::hddl::export(&model, &goal).map_err(|e| input(format!("--goal: {e}")))?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        input(format!(
            "{}: cannot make the folder: {e}",
            args.out.display()
        ))
    })?;
    file_error::writing::write_atomically(&args.out.join("domain.pddl"), task.domain.as_bytes())?;
    file_error::writing::write_atomically(&args.out.join("problem.pddl"), task.problem.as_bytes())?;
    file_error::writing::write_atomically(&args.out.join("domain.hddl"), htn.domain.as_bytes())?;
    file_error::writing::write_atomically(&args.out.join("problem.hddl"), htn.problem.as_bytes())?;
    eprintln!(
        "{}: domain.pddl, problem.pddl, domain.hddl, problem.hddl ({} nodes)",
        args.out.display(),
        model.node_count()
    );
    Ok(ExitCode::SUCCESS)
}

fn world_build(args: &BuildArgs) -> Result<ExitCode, Failure> {
    use world_abstraction::{
        build, gvd::GvdParams, occupancy, picture, segmentation::SegmentationParams,
    };
    use world_model::world;
    world::format_of(&args.out)?;
    if !(args.robot_radius.is_finite() && args.robot_radius > 0.0) {
        return Err(input(format!(
            "--robot-radius must be a positive number of metres, not {}",
            args.robot_radius
        )));
    }
    let semantics = match &args.semantics {
        Some(p) => Some(world_abstraction::semantics::load_semantics(p)?),
        None => None,
    };
    let (grid, input_path) = match (&args.map, &args.scene) {
        (Some(map), _) => (occupancy::load_map(map)?, map),
        (None, Some(scene)) => (world_abstraction::scene::load_scene(scene)?, scene),
        (None, None) => return Err(input("give --map or --scene")),
    };
    if grid.free_count() == 0 {
        return Err(input(format!("{}: no free cell", input_path.display())));
    }
    if !(args.shortcut_length >= 0.0 && args.shortcut_length.is_finite()) {
        return Err(input(format!(
            "--shortcut-length {}: give a length in metres, 0 or more",
            args.shortcut_length
        )));
    }
    let params = GvdParams {
        robot_radius: args.robot_radius,
        shortcut_length: args.shortcut_length,
        corner_nodes: !args.no_corner_nodes,
        ..GvdParams::default()
    };
    let built = build::build_world(
        &grid,
        &params,
        &SegmentationParams::default(),
        semantics.as_ref(),
    )
    .map_err(|e| match (&args.semantics, e) {
        (Some(s), build::BuildError::Semantics(m)) => input(format!("{}: {m}", s.display())),
        (_, e) => input(format!("{}: {e}", input_path.display())),
    })?;
    // Render everything first, write after: a failure leaves no partial output.
    let svg = args.svg.as_ref().map(|_| picture::world_svg(&grid, &built));
    let labels = args
        .labels
        .as_ref()
        .map(|_| build::labels_png(&built, grid.width(), grid.height()));
    world::save_world(&built.world, &args.out)?;
    if let (Some(path), Some(svg)) = (&args.svg, svg) {
        file_error::writing::write_atomically(path, svg.as_bytes())?;
    }
    if let (Some(path), Some(png)) = (&args.labels, labels) {
        file_error::writing::write_atomically(path, &png)?;
    }
    eprintln!(
        "{}: {} rooms, {} nodes, {} edges",
        args.out.display(),
        built.world.rooms.len(),
        built.world.nodes.len(),
        built.world.edges.len()
    );
    if built.bridges > 0 {
        eprintln!(
            "{}: {} laid where the robot fits through a gap the GVD leaves out",
            args.out.display(),
            counted(built.bridges, "bridge")
        );
    }
    let cut_off = built.cut_off();
    if !cut_off.is_empty() {
        let nodes: usize = cut_off.iter().map(|c| c.0).sum();
        let mut rooms: Vec<String> = cut_off.iter().flat_map(|c| c.1.clone()).collect();
        rooms.sort();
        rooms.dedup();
        eprintln!(
            "{}: {nodes} nodes in {} of the node graph cannot be reached from its largest (in rooms {}): the free space at the robot's radius does not join them, and no plan leads between them and the rest",
            args.out.display(),
            counted(cut_off.len(), "piece"),
            rooms.join(", ")
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `n` things: "1 piece", "3 pieces".
fn counted(n: usize, thing: &str) -> String {
    format!("{n} {thing}{}", if n == 1 { "" } else { "s" })
}

fn validate(args: &ValidateArgs) -> Result<ExitCode, Failure> {
    use hipawo_refine::validation::validate;
    let plan = PlanFile::load(&args.plan)?;
    let path = args.plan.display();
    if plan.goal.trim().is_empty() {
        return Err(input(format!("{path}: no `goal`")));
    }
    if plan.status != "found" {
        out!(
            "invalid: {path} holds no plan ({}{})",
            plan.status,
            plan.reason
                .as_deref()
                .map_or_else(String::new, |r| format!(": {r}"))
        );
        return Ok(ExitCode::from(1));
    }
    let domain = args
        .domain
        .clone()
        .or_else(|| plan.domain.clone())
        .unwrap_or_else(|| shipped::DEFAULT_DOMAIN.to_owned());
    let hierarchy = inputs::domain(&domain, None)?;
    let world = inputs::world(Some(&args.world), None)?;
    // The worlds the plan runs through: its own events, then the change set given after
    // its `done` primitives.
    let mut changes: Vec<(usize, world_model::changes::ChangeSet, String, PathBuf)> = plan
        .events
        .iter()
        .map(|e| (e.after, e.changes.clone(), String::new(), args.plan.clone()))
        .collect();
    if let Some(c) = &args.changes {
        let (set, text) = world_model::changes::load_changes(c)?;
        changes.push((plan.done.unwrap_or(0), set, text, c.clone()));
    }
    changes.sort_by_key(|c| c.0);
    let mut history = acting::History::new(world, &plan, &args.plan)?;
    for (after, set, text, file) in &changes {
        history.change(*after, set, text, file)?;
    }
    let worlds = history.worlds();
    match validate(&hierarchy, &worlds, &plan).map_err(|e| input(format!("{path}: {e}")))? {
        Ok(v) => {
            out!(
                "valid: {} primitives, {:.2} m driven, {} holds",
                v.primitives,
                v.distance,
                plan.goal
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            out!("invalid: {e}");
            Ok(ExitCode::from(1))
        }
    }
}

fn world_show(args: &ShowArgs) -> Result<ExitCode, Failure> {
    let WorldFormat::Json = args.format;
    let w = inputs::world(Some(&args.world), args.changes.as_deref())?;
    out!(
        "{}",
        serde_json::to_string_pretty(w.world()).map_err(|e| input(e.to_string()))?
    );
    Ok(ExitCode::SUCCESS)
}

fn world_convert(args: &ConvertArgs) -> Result<ExitCode, Failure> {
    use world_model::world;
    world::format_of(&args.out)?;
    let w = inputs::world(Some(&args.world), args.changes.as_deref())?;
    world::save_world(w.world(), &args.out)?;
    Ok(ExitCode::SUCCESS)
}

fn world_apply(args: &ApplyArgs) -> Result<ExitCode, Failure> {
    use world_model::world;
    world::format_of(&args.out)?;
    let w = inputs::world(Some(&args.world), Some(&args.changes))?;
    world::save_world(w.world(), &args.out)?;
    Ok(ExitCode::SUCCESS)
}

fn world_export(args: &ExportArgs) -> Result<ExitCode, Failure> {
    let w = inputs::world(Some(&args.world), args.changes.as_deref())?;
    let text = match args.format {
        ExportFormat::Nav2Route => world_model::nav2_route::route_graph_geojson(&w),
        ExportFormat::RoomsJson => world_model::rooms_json::rooms_json(&w),
    };
    match &args.out {
        Some(path) => file_error::writing::write_atomically(path, text.as_bytes())?,
        None => out!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}

/// The goal's literals, then the tasks, joined by `, `.
fn goal_text(problem: &ec_logic::Problem) -> String {
    let goal = problem.goal.iter().map(ToString::to_string);
    let tasks = problem.tasks.iter().map(ToString::to_string);
    goal.chain(tasks).collect::<Vec<_>>().join(", ")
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
