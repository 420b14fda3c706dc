//! `cargo xtask graph-quality [--shortcut-length M] [--no-corner-nodes] [--seed S]`: the node graph of every shared map (furnished or not) and
//! scene measured against the map's free space (`world_abstraction::quality`), one row
//! each.

use world_abstraction::build::build_world;
use world_abstraction::distance::DistanceField;
use world_abstraction::gvd::GvdParams;
use world_abstraction::occupancy::{Mode, OccupancyGrid, load_image, load_map};
use world_abstraction::quality::{QualityParams, measure};
use world_abstraction::segmentation::SegmentationParams;

/// Every grid measured: the shared maps, the ipa maps furnished, the scenes.
fn grids() -> Result<Vec<(String, OccupancyGrid)>, String> {
    let maps = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps");
    let mut out = Vec::new();
    for (name, furnished) in [
        ("ipa_lab_ipa", Some("lab_ipa_furnitures.png")),
        ("ipa_lab_intel", Some("lab_intel_furnitures.png")),
        ("ipa_freiburg79", Some("Freiburg79_scan_furnitures.png")),
        ("aws_small_house", None),
    ] {
        let dir = maps.join(name);
        let plain = load_map(&dir.join("map.yaml")).map_err(|e| e.to_string())?;
        if let Some(f) = furnished {
            let mut furn = load_image(&dir.join(f), Mode::Trinary, false, 0.0197, 0.0197)
                .map_err(|e| e.to_string())?;
            furn.resolution = plain.resolution;
            furn.origin = plain.origin;
            out.push((format!("{name} (furnished)"), furn));
        }
        out.push((name.to_owned(), plain));
    }
    let scenes = maps.join("scenes");
    let mut files: Vec<_> = std::fs::read_dir(&scenes)
        .map_err(|e| format!("{}: {e}", scenes.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    for f in files {
        let grid = world_abstraction::scene::load_scene(&f).map_err(|e| e.to_string())?;
        let name = f
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        out.push((format!("scene {name}"), grid));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

pub fn graph_quality(args: &[String]) -> Result<(), String> {
    let usage =
        "usage: cargo xtask graph-quality [--shortcut-length M] [--no-corner-nodes] [--seed S]";
    let mut gvd = GvdParams::default();
    let mut seed = QualityParams::default().seed;
    let mut rest = args;
    while let Some((flag, more)) = rest.split_first() {
        rest = match (flag.as_str(), more) {
            ("--shortcut-length", [m, tail @ ..]) => {
                gvd.shortcut_length = m.parse().map_err(|_| usage.to_owned())?;
                tail
            }
            ("--seed", [s, tail @ ..]) => {
                seed = s.parse().map_err(|_| usage.to_owned())?;
                tail
            }
            ("--no-corner-nodes", tail) => {
                gvd.corner_nodes = false;
                tail
            }
            _ => return Err(usage.into()),
        };
    }
    let params = QualityParams {
        seed,
        ..QualityParams::default()
    };
    println!(
        "Robot radius {} m; shortcuts up to {} m; corner nodes {}; coverage over {} sampled cells; stretch over {} pairs ({} cells × {} each); seed {}.\n",
        params.robot_radius,
        gvd.shortcut_length,
        if gvd.corner_nodes { "on" } else { "off" },
        params.coverage_samples,
        params.sources * params.targets_per_source,
        params.sources,
        params.targets_per_source,
        params.seed
    );
    println!(
        "| map | rooms | nodes | dead ends | nodes / room | dead ends / room | coverage | stretch median | p95 | max | pairs (unrouted) | spurs shorter than their clearance | node pairs a cell apart (in one cell) | nodes outside the largest component (free space apart) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (name, grid) in grids()? {
        let built = build_world(&grid, &gvd, &SegmentationParams::default(), None)
            .map_err(|e| format!("{name}: {e}"))?;
        let field = DistanceField::of_free_space(&grid);
        let q = measure(&grid, &field, &built.graph, &params);
        let rooms = built.world.rooms.len().max(1) as f64;
        println!(
            "| {name} | {} | {} | {} | {:.1} | {:.1} | {:.4} | {:.3} | {:.3} | {:.3} | {} ({}) | {} | {} ({}) | {} ({}) |",
            built.world.rooms.len(),
            q.nodes,
            q.dead_ends,
            q.nodes as f64 / rooms,
            q.dead_ends as f64 / rooms,
            q.coverage,
            q.stretch_quantile(0.5),
            q.stretch_quantile(0.95),
            q.stretch_quantile(1.0),
            q.stretch.len(),
            q.unrouted,
            q.short_spurs,
            q.crowded.0,
            q.crowded.1,
            q.stranded,
            q.stranded_apart
        );
    }
    Ok(())
}
