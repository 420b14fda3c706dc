//! An obstacle scene: parses or fails with an error; a scene that parses (of at most a
//! million cells, to keep runs fast) rasterises without a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = world_abstraction::scene::parse_scene(text, std::path::Path::new("fuzz.ron"))
    else {
        return;
    };
    let cells = (scene.size.0 / scene.resolution) * (scene.size.1 / scene.resolution);
    if cells <= 1e6 && scene.obstacles.len() <= 64 {
        let grid = world_abstraction::scene::rasterise(&scene);
        assert!(grid.width() * grid.height() <= 1_100_000);
    }
});
