//! `cargo xtask`: the project's tasks that cargo does not do.
//!
//! - `cargo xtask check-architecture`: the layering ARCHITECTURE.md draws against the
//!   crates' dependencies, and the lengths of files and functions ([`architecture`]).
//! - `cargo xtask crates-alone [CRATE…]`: each library crate's doc examples run in a copy
//!   of the crate alone, outside the workspace ([`crates_alone`]).
//! - `cargo xtask aec-chain [--reps N]`: the abductive planner on chains of rooms, flat
//!   and compound; prints a Markdown table of deterministic resolution steps beside the
//!   median wall time, and the growth per room compared with formula (8).
//! - `cargo xtask world-pictures [--out DIR]`: the GVD and node graph of each shared map,
//!   its world at each level and a plan on it as `hipawo render` draws them,
//!   and the world `hipawo world build` makes of it, as SVG (default `docs/images/`), with
//!   a line of figures per map.
//! - `cargo xtask graph-quality [--shortcut-length M] [--no-corner-nodes] [--seed S]`: the node graph of every shared map (furnished or not)
//!   and scene against the map's free space: coverage, stretch, nodes and dead ends per
//!   room, short spurs, stranded nodes (`world_abstraction::quality`).
//! - `cargo xtask reproduce-experiments [--quick] [--out DIR]`: the paper's Figures 9 and
//!   11 and Table 1 from real runs, and the sweep continued past the paper, under the
//!   paper's orderings of the world's facts (`world`, `shuffled` by ten seeds) and ours
//!   (`route`); CSV, SVG and PNG plots and a report checking each claim under each
//!   (default `target/experiments/`). Run twice into one folder, the second report
//!   compares every expansion count with the first's.
//! - `cargo xtask fuzz [--seconds N] [--target T]`: runs each cargo-fuzz target of
//!   `fuzz/` for N seconds (default 20) from its regression corpus, on the stable
//!   toolchain (no sanitizer); fails on a crash. Needs `cargo install cargo-fuzz`.
//! - `cargo xtask gen-world --out W.ron [--seed S] [--rooms 3x2] [--room-nodes 4x4]
//!   [--spaces 2] [--objects 3] [--isolated 0] [--floors 1]`: a generated building
//!   (`world_model::synthetic`) as a world file; with `--family F --nodes N` instead, a
//!   building of one of the families (`lattice`, `patches`, `corridors`, `halls`,
//!   `floors`) of about N nodes.

mod architecture;
mod crates_alone;
mod experiments;
mod graph_quality;

use aec_planner::{Config, Outcome, Planner};
use hipawo_benches::rooms_chain;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("aec-chain") => {
            let reps = args
                .iter()
                .position(|a| a == "--reps")
                .and_then(|i| args.get(i + 1))
                .and_then(|r| r.parse().ok())
                .unwrap_or(15);
            aec_chain(reps);
            ExitCode::SUCCESS
        }
        Some("world-pictures") => {
            let out = args
                .iter()
                .position(|a| a == "--out")
                .and_then(|i| args.get(i + 1))
                .map_or_else(
                    || std::path::PathBuf::from("docs/images"),
                    std::path::PathBuf::from,
                );
            match world_pictures(&out) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("xtask: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Some("graph-quality") => match graph_quality::graph_quality(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask graph-quality: {e}");
                ExitCode::FAILURE
            }
        },
        Some("reproduce-experiments") => match experiments::reproduce(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask reproduce-experiments: {e}");
                ExitCode::from(1)
            }
        },
        Some("fuzz") => match fuzz(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask fuzz: {e}");
                ExitCode::from(1)
            }
        },
        Some("gen-world") => match gen_world(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask gen-world: {e}");
                ExitCode::from(2)
            }
        },
        Some("check-architecture") => match architecture::check() {
            Ok(()) => {
                println!(
                    "the layering is as ARCHITECTURE.md draws it; no file or function too long"
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask check-architecture:\n{e}");
                ExitCode::from(1)
            }
        },
        Some("crates-alone") => match crates_alone::run(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask crates-alone: {e}");
                ExitCode::from(1)
            }
        },
        Some("repair-case") => match repair_case(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask: {e}");
                ExitCode::from(1)
            }
        },
        Some("segmentation-scores") => match segmentation_scores(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask: {e}");
                ExitCode::from(1)
            }
        },
        _ => {
            eprintln!(
                "usage: cargo xtask check-architecture | crates-alone [CRATE...] | aec-chain [--reps N] | world-pictures [--out DIR] | segmentation-scores [--pictures DIR] [--per-room] | graph-quality [--shortcut-length M] [--no-corner-nodes] [--seed S] | reproduce-experiments [--quick] [--out DIR] | fuzz [--seconds N] [--target T] | repair-case --rooms AxB --out DIR | gen-world --out W.ron [--seed S] ([--family lattice|patches|corridors|halls|floors] [--nodes N] | [--rooms AxB] [--room-nodes AxB] [--spaces K] [--objects N] [--isolated K] [--floors F])"
            );
            ExitCode::from(2)
        }
    }
}

/// Scores the room segmentation of each ipa map (and its furnished variant) against its
/// ground truth, as `maps/README.md` describes.
fn segmentation_scores(args: &[String]) -> Result<(), String> {
    use world_abstraction::occupancy::{Mode, load_image, load_map};
    let usage = "usage: cargo xtask segmentation-scores [--pictures DIR] [--per-room]";
    let (mut pictures, mut per_room) = (None, false);
    let mut rest = args.iter();
    while let Some(a) = rest.next() {
        match a.as_str() {
            "--pictures" => {
                pictures = Some(std::path::PathBuf::from(rest.next().ok_or(usage)?));
            }
            "--per-room" => per_room = true,
            _ => return Err(usage.into()),
        }
    }
    if let Some(dir) = &pictures {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    use world_abstraction::{distance::DistanceField, gvd, segmentation as seg};
    let maps = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps");
    println!(
        "| map | segments | rooms | precision (per segment) | recall (per room) | precision (pooled) | recall (pooled) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for (name, furnished) in [
        ("ipa_lab_ipa", "lab_ipa_furnitures.png"),
        ("ipa_lab_intel", "lab_intel_furnitures.png"),
        ("ipa_freiburg79", "Freiburg79_scan_furnitures.png"),
    ] {
        let dir = maps.join(name);
        let truth = world_abstraction::labels::load_label_image(&dir.join("gt_labels.png"))?;
        let plain = load_map(&dir.join("map.yaml")).map_err(|e| e.to_string())?;
        let mut furn = load_image(&dir.join(furnished), Mode::Trinary, false, 0.0197, 0.0197)
            .map_err(|e| e.to_string())?;
        furn.resolution = plain.resolution;
        furn.origin = plain.origin;
        for (variant, grid) in [("", plain), (" (furnished)", furn)] {
            let field = DistanceField::of_free_space(&grid);
            let skeleton = world_abstraction::topology::pruned_skeleton(
                &gvd::skeleton(&field, grid.resolution, &gvd::GvdParams::default()),
                &field,
                &gvd::GvdParams::default(),
            );
            let (labels, _) = seg::segment_rooms(
                &grid,
                &field,
                &skeleton,
                &seg::SegmentationParams::default(),
            );
            let s = world_abstraction::scoring::score(&labels, &truth);
            if per_room {
                per_room_scores(&format!("{name}{variant}"), &grid, &truth, &labels);
            }
            if let Some(dir) = &pictures {
                let file = dir.join(format!(
                    "segmentation-{name}{}.png",
                    if variant.is_empty() { "" } else { "-furnished" }
                ));
                std::fs::write(
                    &file,
                    world_abstraction::picture::labels_png(&grid, &labels),
                )
                .map_err(|e| format!("{}: {e}", file.display()))?;
            }
            println!(
                "| {name}{variant} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} |",
                s.segments,
                s.rooms,
                s.precision_per_segment,
                s.recall_per_room,
                s.precision_pooled,
                s.recall_pooled
            );
        }
    }
    Ok(())
}

/// To stderr: each room's recall, and the share of the rooms' pixels that are free (a
/// furnished map's furniture counts against every segmentation's recall: the ground
/// truth is drawn on the empty map).
fn per_room_scores(
    name: &str,
    grid: &world_abstraction::OccupancyGrid,
    truth: &world_abstraction::labels::Labels,
    labels: &world_abstraction::labels::Labels,
) {
    let mut ov: std::collections::HashMap<(u32, u32), usize> = Default::default();
    let mut ra: std::collections::HashMap<u32, (usize, usize, usize, usize)> = Default::default();
    for y in 0..truth.height() {
        for x in 0..truth.width() {
            let t = truth.get(x, y);
            if t == 0 {
                continue;
            }
            let e = ra.entry(t).or_default();
            e.0 += 1;
            e.1 += x;
            e.2 += y;
            e.3 += usize::from(grid.is_free(x, y));
            *ov.entry((t, labels.get(x, y))).or_default() += 1;
        }
    }
    let (mut fr, mut all) = (0usize, 0usize);
    for y in 0..truth.height() {
        for x in 0..truth.width() {
            if truth.get(x, y) != 0 {
                all += 1;
                if grid.is_free(x, y) {
                    fr += 1;
                }
            }
        }
    }
    eprintln!(
        "{name}: free share of the rooms' pixels {:.3}",
        fr as f64 / all as f64
    );
    let mut rooms: Vec<_> = ra.into_iter().collect();
    rooms.sort();
    for (t, (a, sx, sy, free)) in rooms {
        let best = ov
            .iter()
            .filter(|((tt, s), _)| *tt == t && *s != 0)
            .map(|(_, &n)| n)
            .max()
            .unwrap_or(0);
        eprintln!(
            "{name} room {t} at ({}, {}) area {a}: recall {:.3} (free {:.3})",
            sx / a,
            truth.height() - 1 - sy / a,
            best as f64 / a as f64,
            free as f64 / a as f64
        );
    }
}

/// Writes `gvd-<map>.svg` for each shared map and prints its figures.
fn world_pictures(out: &std::path::Path) -> Result<(), String> {
    use world_abstraction::{distance::DistanceField, gvd, occupancy::load_map, picture, topology};
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let maps = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../maps");
    println!("| map | cells | GVD cells | nodes | edges | junctions | dead ends | components |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for name in [
        "ipa_lab_ipa",
        "ipa_lab_intel",
        "ipa_freiburg79",
        "aws_small_house",
    ] {
        let grid = load_map(&maps.join(name).join("map.yaml")).map_err(|e| e.to_string())?;
        let params = gvd::GvdParams::default();
        let field = DistanceField::of_free_space(&grid);
        let skeleton = gvd::skeleton(&field, grid.resolution, &params);
        let (graph, _) = topology::topology_of(&grid, &field, &skeleton, &params);
        let kind = |k| graph.node_weights().filter(|n| n.kind == k).count();
        println!(
            "| {name} | {}×{} | {} | {} | {} | {} | {} | {} |",
            grid.width(),
            grid.height(),
            skeleton.len(),
            graph.node_count(),
            graph.edge_count(),
            kind(topology::NodeKind::Junction),
            kind(topology::NodeKind::DeadEnd),
            petgraph::algo::connected_components(&graph)
        );
        let built = world_abstraction::build::build_world(
            &grid,
            &params,
            &world_abstraction::segmentation::SegmentationParams::default(),
            None,
        )
        .map_err(|e| e.to_string())?;
        for (file, svg) in [
            (
                format!("gvd-{name}.svg"),
                picture::graph_svg(&grid, Some(&skeleton), &graph),
            ),
            (
                format!("world-{name}.svg"),
                picture::world_svg(&grid, &built),
            ),
        ] {
            write_picture(&out.join(file), &svg)?;
        }
        level_pictures(name, &grid, &built, out)?;
    }
    Ok(())
}

fn write_picture(path: &std::path::Path, svg: &str) -> Result<(), String> {
    let tmp = path.with_extension("svg.tmp");
    std::fs::write(&tmp, svg).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The built world of map `name` as `hipawo render` draws it at each level
/// (`levels-NAME-LEVEL.svg`), and with a plan on it: the navigation domain's `At` the node
/// farthest from the start along the graph (`plan-NAME.svg`).
fn level_pictures(
    name: &str,
    grid: &world_abstraction::occupancy::OccupancyGrid,
    built: &world_abstraction::build::BuiltWorld,
    out: &std::path::Path,
) -> Result<(), String> {
    use world_abstraction::picture::{Level, WorldPicture};
    let world =
        world_model::world::check_world(built.world.clone(), name).map_err(|e| e.to_string())?;
    let mut picture = WorldPicture::new(&world);
    picture.map = Some(grid);
    for (level, file) in [
        (Level::Rooms, "rooms"),
        (Level::Spaces, "spaces"),
        (Level::Nodes, "nodes"),
    ] {
        picture.level = level;
        write_picture(
            &out.join(format!("levels-{name}-{file}.svg")),
            &picture.svg(),
        )?;
    }
    // The goal: the reachable node with the most edges between it and the start.
    let start = world.robot_node as usize;
    let mut hops = vec![usize::MAX; world.adjacency.len()];
    hops[start] = 0;
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(a) = queue.pop_front() {
        for &b in &world.adjacency[a] {
            if hops[b] == usize::MAX {
                hops[b] = hops[a] + 1;
                queue.push_back(b);
            }
        }
    }
    let far = (0..hops.len())
        .filter(|&i| hops[i] != usize::MAX)
        .max_by_key(|&i| hops[i])
        .unwrap_or(start);
    let h =
        jah_domain::load_hierarchy(&hipawo_benches::experiments::repo().join("domains/navigation"))
            .map_err(|e| e.to_string())?;
    let model = jah_domain::WorldModel::new(world.clone());
    let goal = hipawo_refine::parse_goal(&format!("At({})", world.world().nodes[far].name), &model)
        .map_err(|e| e.to_string())?;
    let report = hipawo_refine::plan(
        &h,
        &model,
        &goal,
        hipawo_refine::PlannerKind::Hipawo,
        &hipawo_refine::Limits::default(),
    )
    .map_err(|e| e.to_string())?;
    let plan = hipawo_refine::plan_file::PlanFile::of_report(&report, "navigation");
    let goto = jah_domain::Roles::default().goto;
    picture.level = Level::Rooms;
    picture.route = plan.route(&world, &goto)?;
    write_picture(&out.join(format!("plan-{name}.svg")), &picture.svg())?;
    eprintln!(
        "{name}: At({}) planned, {} primitives, {} status",
        world.world().nodes[far].name,
        plan.primitives.len(),
        plan.status
    );
    Ok(())
}

/// Median wall time (ms) over `reps` runs, and the deterministic step count; with the
/// planner's reachability bound or without it (the search of the paper's AEC).
fn measure(n: usize, compound: bool, reps: usize, bound: bool) -> (u64, usize, f64) {
    let d = rooms_chain(n, compound);
    let config = Config {
        reachability_bound: bound,
        ..Config::default()
    };
    let planner = Planner::new(&d.theory, config);
    let mut times = Vec::new();
    let mut steps = 0;
    let mut len = 0;
    for _ in 0..reps {
        let t = Instant::now();
        let (outcome, stats) = planner.plan(&d.problem);
        times.push(t.elapsed().as_secs_f64() * 1000.0);
        steps = stats.resolution_steps;
        len = match outcome {
            Outcome::Found(p) => p.primitives().len(),
            other => panic!("chain {n}: {}", other.status()),
        };
    }
    times.sort_by(f64::total_cmp);
    (steps, len, times[times.len() / 2])
}

fn aec_chain(reps: usize) {
    for (compound, sizes) in [
        (false, vec![4, 6, 8, 10, 12, 14, 16]),
        (true, vec![4, 8, 10, 16, 24, 32, 40]),
    ] {
        let rows: Vec<(usize, usize, u64, f64)> = sizes
            .iter()
            .map(|&n| {
                let (steps, len, ms) = measure(n, compound, reps, false);
                (n, len, steps, ms)
            })
            .collect();
        let (first, last) = (rows[0], rows[rows.len() - 1]);
        if compound {
            println!("\n### With the recursive compound GoTo (median of {reps} runs)\n");
            // Polynomial fit steps ≈ c·N^p from the first and last rows.
            let p = (last.2 as f64 / first.2 as f64).ln() / (last.0 as f64 / first.0 as f64).ln();
            println!("| N | plan length | resolution steps | growth per room | median ms |");
            println!("|---:|---:|---:|---:|---:|");
            for (i, r) in rows.iter().enumerate() {
                println!(
                    "| {} | {} | {} | {} | {:.3} |",
                    r.0,
                    r.1,
                    r.2,
                    per_room(&rows, i),
                    r.3
                );
            }
            println!(
                "\nSteps grow as N^{p:.2} (fitted between N = {} and N = {}): polynomial, not exponential.",
                first.0, last.0
            );
        } else {
            println!(
                "\n### Flat, primitive Go only (median of {reps} runs); the search as the paper's, and with the reachability bound\n"
            );
            // Effective branching factor b from the first and last rows; depth k = N - 1.
            let b = (last.2 as f64 / first.2 as f64).powf(1.0 / (last.0 - first.0) as f64);
            let formula = |k: usize| b.powi(k as i32) * (b / (b - 1.0)).powi(2);
            println!(
                "| N | plan length | resolution steps | growth per room | formula (8), b = {b:.2}, k = N−1 | steps ÷ formula | median ms | bounded: steps | bounded: median ms |"
            );
            println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
            for (i, r) in rows.iter().enumerate() {
                let f = formula(r.0 - 1);
                let (bounded_steps, bounded_len, bounded_ms) = measure(r.0, false, reps, true);
                assert_eq!(
                    bounded_len, r.1,
                    "N = {}: the bound changed the plan's length",
                    r.0
                );
                println!(
                    "| {} | {} | {} | {} | {:.0} | {:.2} | {:.3} | {} | {:.3} |",
                    r.0,
                    r.1,
                    r.2,
                    per_room(&rows, i),
                    f,
                    r.2 as f64 / f,
                    r.3,
                    bounded_steps,
                    bounded_ms
                );
            }
        }
    }
}

/// Growth factor per room between row `i - 1` and row `i`.
fn per_room(rows: &[(usize, usize, u64, f64)], i: usize) -> String {
    if i == 0 {
        return "–".into();
    }
    let (pn, ps) = (rows[i - 1].0, rows[i - 1].2);
    let (n, s) = (rows[i].0, rows[i].2);
    format!("×{:.2}", (s as f64 / ps as f64).powf(1.0 / (n - pn) as f64))
}

/// The repair benchmark's task as files, for `hipawo repair` and `hipawo plan` on the
/// whole process: DIR/world.hwb, DIR/plan.json, DIR/changes.json; prints the commands.
fn repair_case(args: &[String]) -> Result<(), String> {
    let usage = "usage: cargo xtask repair-case --rooms AxB --out DIR";
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .ok_or(usage)
    };
    let (a, b) = value("--rooms")?.split_once('x').ok_or(usage)?;
    let rooms = (a.parse().map_err(|_| usage)?, b.parse().map_err(|_| usage)?);
    let dir = std::path::PathBuf::from(value("--out")?);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let case = hipawo_benches::repair_case::repair_case(rooms);
    let world = dir.join("world.hwb");
    world_model::world::save_world(case.world.world(), &world).map_err(|e| e.to_string())?;
    let write = |name: &str, text: String| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    write("plan.json", case.plan.to_json())?;
    write(
        "changes.json",
        serde_json::to_string(&case.changes).map_err(|e| e.to_string())?,
    )?;
    let d = dir.display();
    println!(
        "hipawo repair --world {d}/world.hwb --plan {d}/plan.json --done {} --changes {d}/changes.json --compare-full",
        case.done
    );
    Ok(())
}

fn gen_world(args: &[String]) -> Result<(), String> {
    use world_model::synthetic::{BuildingParams, building};
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .map(|i| {
                args.get(i + 1)
                    .cloned()
                    .ok_or(format!("{flag} needs a value"))
            })
            .transpose()
    };
    let pair = |flag: &str, default: (usize, usize)| -> Result<(usize, usize), String> {
        match value(flag)? {
            None => Ok(default),
            Some(v) => {
                let (a, b) = v
                    .split_once('x')
                    .ok_or(format!("{flag} {v}: expected AxB"))?;
                Ok((
                    a.parse().map_err(|_| format!("{flag} {v}: expected AxB"))?,
                    b.parse().map_err(|_| format!("{flag} {v}: expected AxB"))?,
                ))
            }
        }
    };
    let number = |flag: &str, default: u64| -> Result<u64, String> {
        value(flag)?.map_or(Ok(default), |v| {
            v.parse().map_err(|_| format!("{flag} {v}: not a number"))
        })
    };
    let out = value("--out")?.ok_or("--out W.ron is required")?;
    let family = value("--family")?
        .map(|f| f.parse::<world_model::synthetic::Family>())
        .transpose()?;
    let nodes = value("--nodes")?
        .map(|v| {
            v.parse::<usize>()
                .map_err(|_| format!("--nodes {v}: not a number"))
        })
        .transpose()?;
    let d = BuildingParams::default();
    let p = BuildingParams {
        rooms: pair("--rooms", d.rooms)?,
        room_nodes: pair("--room-nodes", d.room_nodes)?,
        spaces_per_room: number("--spaces", d.spaces_per_room as u64)? as usize,
        objects: number("--objects", d.objects as u64)? as usize,
        isolated_rooms: number("--isolated", 0)? as usize,
        floors: number("--floors", 1)?.max(1) as usize,
        seed: number("--seed", d.seed)?,
        ..d
    };
    let world = match (family, nodes) {
        (None, None) => building(&p),
        (family, nodes) => world_model::synthetic::family_building(
            family.unwrap_or(world_model::synthetic::Family::Lattice),
            nodes.unwrap_or(1_600),
            p.seed,
        ),
    };
    world_model::world::save_world(&world, std::path::Path::new(&out))
        .map_err(|e| e.to_string())?;
    let floors = match world.floors.len() {
        0 | 1 => String::new(),
        n => format!("{n} floors, "),
    };
    eprintln!(
        "{out}: {floors}{} rooms, {} spaces, {} nodes, {} edges",
        world.rooms.len(),
        world.spaces.len(),
        world.nodes.len(),
        world.edges.len()
    );
    Ok(())
}

/// The fuzz targets of `fuzz/Cargo.toml`.
const FUZZ_TARGETS: [&str; 11] = [
    "domain_file",
    "world_file",
    "world_binary",
    "changes",
    "hierarchy",
    "map_yaml",
    "map_image",
    "semantics",
    "scene",
    "plan_json",
    "plan_request",
];

/// `fuzz`: each target for a while, from its corpus; a table of executions.
fn fuzz(args: &[String]) -> Result<(), String> {
    use std::process::Command;
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
    };
    let seconds: u64 = value("--seconds").map_or(Ok(20), |v| {
        v.parse()
            .map_err(|_| format!("--seconds {v}: not a number"))
    })?;
    let only = value("--target");
    if let Some(t) = only
        && !FUZZ_TARGETS.contains(&t.as_str())
    {
        return Err(format!(
            "--target {t}: not one of {}",
            FUZZ_TARGETS.join(", ")
        ));
    }
    let ok = Command::new("cargo")
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        return Err("cargo-fuzz is not installed: cargo install cargo-fuzz --locked".into());
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz");
    let build = Command::new("cargo")
        .current_dir(&dir)
        .args(["fuzz", "build", "-s", "none"])
        .status()
        .map_err(|e| e.to_string())?;
    if !build.success() {
        return Err("the fuzz targets do not build".into());
    }
    println!("| target | executions | seconds | result |\n|---|---:|---:|---|");
    let mut failed = Vec::new();
    for t in FUZZ_TARGETS.iter().filter(|t| only.is_none_or(|o| o == *t)) {
        let work = dir.join("target/corpus").join(t);
        std::fs::create_dir_all(&work).map_err(|e| e.to_string())?;
        let seeds = dir.join("corpus").join(t);
        let started = Instant::now();
        let out = Command::new("cargo")
            .current_dir(&dir)
            .args(["fuzz", "run", "-s", "none", t])
            .arg(&work)
            .arg(&seeds)
            .args([
                "--",
                &format!("-max_total_time={seconds}"),
                "-rss_limit_mb=3072",
                "-timeout=20",
            ])
            .output()
            .map_err(|e| e.to_string())?;
        let log = String::from_utf8_lossy(&out.stderr);
        let runs = log
            .lines()
            .rev()
            .find_map(|l| {
                l.strip_prefix("Done ")
                    .and_then(|r| r.split_whitespace().next())
            })
            .unwrap_or("?")
            .to_owned();
        let result = if out.status.success() {
            "no crash".to_string()
        } else {
            failed.push(*t);
            let artifact = log
                .lines()
                .find_map(|l| l.split("Test unit written to ").nth(1))
                .unwrap_or("see the log");
            let tail: Vec<&str> = log.lines().rev().take(30).collect();
            eprintln!(
                "{t}: {}",
                tail.into_iter().rev().collect::<Vec<_>>().join("\n")
            );
            format!("CRASH: {artifact}")
        };
        println!(
            "| {t} | {runs} | {:.0} | {result} |",
            started.elapsed().as_secs_f64()
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("crashes in {}", failed.join(", ")))
    }
}
