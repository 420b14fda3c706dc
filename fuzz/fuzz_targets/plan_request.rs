//! A goal string on the Figure 6 world, planned by every planner with a step budget: a
//! checked goal or an error, and a plan, `no_plan` or `budget_exhausted` — never a panic.
#![no_main]
use hipawo_refine::{Limits, PlannerKind, parse_goal, plan};
use jah_domain::{Hierarchy, WorldModel};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn setup() -> &'static (Hierarchy, WorldModel) {
    static S: OnceLock<(Hierarchy, WorldModel)> = OnceLock::new();
    S.get_or_init(|| {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let h =
            jah_domain::load_hierarchy(&root.join("domains/fetch-report")).expect("shipped domain");
        let w = world_model::world::load_world(&root.join("domains/worlds/figure6.ron"))
            .expect("shipped world");
        (h, WorldModel::new(w))
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (h, model) = setup();
    if let Ok(goal) = parse_goal(text, model) {
        let limits = Limits {
            max_steps: Some(20_000),
            max_depth: 6,
            ..Limits::default()
        };
        for p in [
            PlannerKind::Hipawo,
            PlannerKind::Hp,
            PlannerKind::Ca,
            PlannerKind::Flat,
        ] {
            let _ = plan(h, model, &goal, p, &limits);
        }
    }
});
