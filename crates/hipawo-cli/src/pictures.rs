//! `hipawo render` (an SVG of a world, a plan's route on it) and `hipawo view` (the same as
//! one self-contained HTML page to pan, zoom and select a plan's steps in).

use crate::input;
use crate::inputs::{self, Failure};
use clap::ValueEnum;
use hipawo_refine::plan_file::PlanFile;
use std::path::PathBuf;
use std::process::ExitCode;
use world_abstraction::occupancy::OccupancyGrid;
use world_abstraction::picture::{Level, Mark, WorldPicture};
use world_model::world::CheckedWorld;

/// The level `hipawo render --level` draws.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum LevelArg {
    /// Rooms: their nodes' extent, names and doors.
    Rooms,
    /// Spaces: the same for spaces, and the edges between them.
    Spaces,
    /// Navigation nodes and their edges, entry nodes ringed (the default).
    Nodes,
}

/// What a picture shows: the world, a plan on it, the map under it.
#[derive(clap::Args)]
pub(crate) struct Shown {
    /// The world file.
    #[arg(long)]
    world: PathBuf,
    /// A change set applied to the world as it is read.
    #[arg(long)]
    changes: Option<PathBuf>,
    /// A plan JSON (as `hipawo plan --format json` writes): its route is drawn on top, from
    /// its start, with its goal sites and every `RecgObject` and `Speak` marked (and in
    /// `view`, its tree beside the picture).
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Draw the world over this map (ROS map_server YAML), in the map's frame.
    #[arg(long, conflicts_with = "scene")]
    map: Option<PathBuf>,
    /// Or over this obstacle scene (RON), rasterised.
    #[arg(long)]
    scene: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(crate) struct RenderArgs {
    #[command(flatten)]
    shown: Shown,
    /// The level of the abstraction to draw.
    #[arg(long, value_enum, default_value = "nodes")]
    level: LevelArg,
    /// The SVG to write.
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args)]
pub(crate) struct ViewArgs {
    #[command(flatten)]
    shown: Shown,
    /// The HTML file to write.
    #[arg(long)]
    out: PathBuf,
}

/// The motion primitive whose first argument is the node it goes to.
fn goto() -> String {
    jah_domain::Roles::default().goto
}

/// What a picture draws: the world, the plan if given with its route, and the map or
/// scene if given.
type Read = (
    CheckedWorld,
    Option<(PlanFile, Vec<usize>)>,
    Option<OccupancyGrid>,
);

/// The world, the plan if given with its route, and the map or scene if given.
fn read(shown: &Shown) -> Result<Read, Failure> {
    let world = inputs::world(Some(&shown.world), shown.changes.as_deref())?;
    let plan = shown
        .plan
        .as_deref()
        .map(|p| {
            let plan = PlanFile::load(p)?;
            // A plan whose moves the world lacks is named here, with the file.
            let route = plan
                .route(&world, &goto())
                .map_err(|e| input(format!("{}: {e}", p.display())))?;
            Ok::<_, Failure>((plan, route))
        })
        .transpose()?;
    let grid = match (&shown.map, &shown.scene) {
        (Some(m), _) => Some(world_abstraction::occupancy::load_map(m)?),
        (None, Some(sc)) => Some(world_abstraction::scene::load_scene(sc)?),
        (None, None) => None,
    };
    Ok((world, plan, grid))
}

pub(crate) fn render(args: &RenderArgs) -> Result<ExitCode, Failure> {
    let (world, plan, grid) = read(&args.shown)?;
    let goto = goto();
    let mut picture = WorldPicture::new(&world);
    picture.level = match args.level {
        LevelArg::Rooms => Level::Rooms,
        LevelArg::Spaces => Level::Spaces,
        LevelArg::Nodes => Level::Nodes,
    };
    picture.map = grid.as_ref();
    if let Some((plan, route)) = plan {
        let at = plan.positions(&route, &goto);
        picture.route = route;
        picture.marks = plan
            .primitives
            .iter()
            .zip(at)
            .filter(|(p, _)| p.action == "RecgObject" || p.action == "Speak")
            .map(|(p, node)| Mark {
                node,
                text: hipawo_refine::executors::action_text(p),
            })
            .collect();
    }
    let svg = picture.svg();
    file_error::writing::write_atomically(&args.out, svg.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

pub(crate) fn view(args: &ViewArgs) -> Result<ExitCode, Failure> {
    let (world, plan, grid) = read(&args.shown)?;
    let map = grid.as_ref().map(world_abstraction::picture::map_image);
    let map = map.map(|(png, origin, size)| hipawo_refine::viewer::MapImage { png, origin, size });
    let plan = plan.as_ref().map(|(p, _)| p);
    let html =
        hipawo_refine::viewer::view_html(&world, plan, map.as_ref(), &goto()).map_err(input)?;
    file_error::writing::write_atomically(&args.out, html.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}
