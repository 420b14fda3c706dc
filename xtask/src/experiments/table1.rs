//! Table 1: one deep search against several shallow ones. Formula (8) for the paper's two
//! rows beside the measured expansions of the flat chain of rooms (one search for 12 `Go`
//! actions, three for 4 each), and the same split measured on the hierarchy itself: the
//! one L0 search of a whole route (CA) against the sum of HiPAWO's L0 sub-searches, for
//! every point of the Figure 7 and Figure 10 worlds, under the paper's ordering and ours.

use super::split;
use hipawo_benches::experiments::points;
use hipawo_refine::PlannerKind;
use jah_domain::{FactOrder, Hierarchy, WorldModel};
use std::fmt::Write as _;
use std::path::Path;

/// The chain's rows: (trees, branching, depth, formula (8), measured expansions).
pub type ChainRow = (usize, usize, usize, f64, u64);

/// One point of the hierarchy's measurement.
pub struct HierarchyRow {
    pub world: &'static str,
    pub ordering: FactOrder,
    pub nodes: usize,
    /// CA's expansions: one search of the whole route on the L0 world.
    pub one_search: u64,
    /// HiPAWO's L0 sub-searches: how many, and their expansions in all.
    pub sub_searches: usize,
    pub sub_expansions: u64,
    /// HiPAWO's searches above L0, expansions in all.
    pub above: u64,
}

pub struct Table1 {
    pub chain: Vec<ChainRow>,
    pub hierarchy: Vec<HierarchyRow>,
}

fn formula8(b: f64, k: usize) -> f64 {
    b.powi(k as i32) * (b / (b - 1.0)).powi(2)
}

/// The flat chain's resolution steps, searched as the paper's AEC does: iterative
/// deepening without the reachability bound (which plans the chain without a wrong turn
/// and so leaves nothing for formula (8) to count).
fn steps_of_chain(moves: usize) -> u64 {
    // `cargo xtask aec-chain`'s measure: one plan, found or a panic naming the chain.
    crate::measure(moves + 1, false, 1, false).0
}

pub fn measure(h: &Hierarchy, small: &WorldModel, large: &WorldModel) -> Table1 {
    let deep = steps_of_chain(12);
    let shallow = 3 * steps_of_chain(4);
    let mut hierarchy = Vec::new();
    for (name, model) in [("figure7", small), ("figure10", large)] {
        for order in [FactOrder::World, FactOrder::Route] {
            let model = model.clone().with_order(order);
            for p in points(&model) {
                let (Some(ca), Some(hi)) = (
                    split::searches(h, &model, &p, PlannerKind::Ca),
                    split::searches(h, &model, &p, PlannerKind::Hipawo),
                ) else {
                    continue;
                };
                hierarchy.push(HierarchyRow {
                    world: name,
                    ordering: order,
                    nodes: p.nodes,
                    one_search: ca.0 + ca.2,
                    sub_searches: hi.1,
                    sub_expansions: hi.0,
                    above: hi.2,
                });
            }
        }
    }
    Table1 {
        chain: vec![
            (1, 2, 12, formula8(2.0, 12), deep),
            (3, 2, 4, 3.0 * formula8(2.0, 4), shallow),
        ],
        hierarchy,
    }
}

pub fn write_csv(path: &Path, t: &Table1) -> Result<(), String> {
    let mut s = String::from("trees,branching,depth,formula8,measured_expansions\n");
    for (n, b, k, f, m) in &t.chain {
        let _ = writeln!(s, "{n},{b},{k},{f:.0},{m}");
    }
    std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut s = String::from(
        "world,ordering,nodes_navigated,one_l0_search,l0_sub_searches,l0_sub_expansions,above_l0_expansions\n",
    );
    for r in &t.hierarchy {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            r.world, r.ordering, r.nodes, r.one_search, r.sub_searches, r.sub_expansions, r.above
        );
    }
    let path = path.with_file_name("table1-hierarchy.csv");
    std::fs::write(&path, s).map_err(|e| format!("{}: {e}", path.display()))
}
