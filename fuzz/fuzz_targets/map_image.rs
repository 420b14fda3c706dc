//! A map image (PGM or PNG bytes): decodes under the size caps, or fails with an error.
//! A small decoded map goes on through the GVD and the node graph.
#![no_main]
use libfuzzer_sys::fuzz_target;
use world_abstraction::occupancy::{Mode, decode_image};

fuzz_target!(|data: &[u8]| {
    for name in ["fuzz.pgm", "fuzz.png"] {
        if let Ok(mut grid) = decode_image(
            data,
            std::path::Path::new(name),
            Mode::Trinary,
            false,
            0.65,
            0.196,
        ) {
            if grid.width() * grid.height() <= 64 * 64 {
                grid.resolution = 0.05;
                let _ = world_abstraction::topology::node_graph(
                    &grid,
                    &world_abstraction::gvd::GvdParams::default(),
                );
            }
        }
    }
});
