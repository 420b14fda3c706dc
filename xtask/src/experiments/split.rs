//! Where a request's expansions go: its searches at L0 against those above, watched one
//! AEC call at a time.

use hipawo_benches::experiments::Point;
use hipawo_refine::{Limits, PlannerKind, Status, parse_goal, plan_watched, start_state};
use jah_domain::{FactOrder, Hierarchy, WorldModel};

/// Expansions of `planner` on point `p`: (at L0, how many L0 calls, above L0); `None` if it
/// found no plan.
pub fn searches(
    h: &Hierarchy,
    model: &WorldModel,
    p: &Point,
    planner: PlannerKind,
) -> Option<(u64, usize, u64)> {
    let goal = parse_goal(&format!("Reported({})", p.object), model).ok()?;
    let state = start_state(h, model, &[]).ok()?;
    let (mut at_l0, mut calls, mut above) = (0, 0, 0);
    let report = plan_watched(
        h,
        model,
        (&goal, planner, &Limits::default()),
        &state,
        &mut |s| {
            if s.level == 0 {
                at_l0 += s.steps;
                calls += 1;
            } else {
                above += s.steps;
            }
        },
    )
    .ok()?;
    (report.status == Status::Found).then_some((at_l0, calls, above))
}

/// HiPAWO's expansions on `point` of `model` under each of `orders`: (order, at L0,
/// above L0), for the orders under which it found a plan within `limits`.
pub fn hipawo_under(
    h: &Hierarchy,
    model: &WorldModel,
    point: &Point,
    orders: &[FactOrder],
) -> Vec<(FactOrder, u64, u64)> {
    orders
        .iter()
        .filter_map(|&o| {
            let m = model.clone().with_order(o);
            searches(h, &m, point, PlannerKind::Hipawo).map(|(l0, _, above)| (o, l0, above))
        })
        .collect()
}
