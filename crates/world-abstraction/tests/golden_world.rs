//! Golden world models: a real map and a drawn scene, built into world files exactly as
//! `hipawo world build` builds them, kept under `tests/snapshots/` (`INSTA_UPDATE=always
//! cargo test` rewrites them after a change that is meant to change them).

use std::path::Path;
use world_abstraction::build::build_world;
use world_abstraction::gvd::GvdParams;
use world_abstraction::segmentation::SegmentationParams;

fn repo(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn world_text(grid: &world_abstraction::OccupancyGrid) -> String {
    let built = build_world(
        grid,
        &GvdParams::default(),
        &SegmentationParams::default(),
        None,
    )
    .unwrap();
    ron::ser::to_string_pretty(&built.world, ron::ser::PrettyConfig::default()).unwrap()
}

#[test]
fn the_small_house_map_gives_its_world() {
    let grid = world_abstraction::load_map(&repo("maps/aws_small_house/map.yaml")).unwrap();
    insta::assert_snapshot!("aws_small_house_world", world_text(&grid));
}

#[test]
fn the_office_scene_gives_its_world() {
    let scene = world_abstraction::scene::load_scene(&repo("maps/scenes/office.ron")).unwrap();
    insta::assert_snapshot!("office_world", world_text(&scene));
}
