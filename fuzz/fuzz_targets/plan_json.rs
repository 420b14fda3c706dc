//! A plan JSON for `hipawo validate`: parses, and its primitives replay on the Figure 6
//! world with the fetch-and-report domain (valid or not), without panicking.
#![no_main]
use hipawo_refine::{PlanFile, Worlds, validate};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use world_model::world::{Format, parse_world};

fn setup() -> &'static (Hierarchy, WorldModel) {
    static S: OnceLock<(Hierarchy, WorldModel)> = OnceLock::new();
    S.get_or_init(|| {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let h = load_hierarchy(&root.join("domains/fetch-report")).expect("shipped domain");
        let w = parse_world(
            include_str!("../../domains/worlds/figure6.ron"),
            Format::Ron,
            std::path::Path::new("figure6.ron"),
        )
        .expect("shipped world");
        (h, WorldModel::new(w))
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(plan) = PlanFile::parse(text, std::path::Path::new("fuzz.json")) {
        let (h, model) = setup();
        let worlds = Worlds {
            first: model,
            then: Vec::new(),
        };
        let _ = validate(h, &worlds, &plan);
    }
});
