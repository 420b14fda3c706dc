//! Problems shared by the criterion benchmarks and `cargo xtask` reports.
//!
//! Every program linking this crate (the benchmarks, their examples, `xtask`) allocates
//! with mimalloc, as the `hipawo` binary does: the planner makes and drops many small
//! terms, and the figures are to be those of the tool as shipped.

/// The allocator of the `hipawo` binary (see the crate doc).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use ec_logic::DomainFile;
use ec_logic::domain_file::load_str;
use std::path::Path;

/// A robot in a chain of `n` rooms n1 – … – nN, at n1, goal `At(nN)`: the flat problem
/// (primitive `Go` only), or with the recursive compound `GoTo` of
/// `domains/aec/rooms-chain-compound.ron`.
pub fn rooms_chain(n: usize, compound: bool) -> DomainFile {
    let facts: Vec<String> = (1..n)
        .map(|i| format!("\"Next(n{i}, n{})\", \"Next(n{}, n{i})\"", i + 1, i + 1))
        .collect();
    let (decl, rules) = if compound {
        (
            r#""GoTo(room)""#,
            r#""Initiates(GoTo(Y), At(Y), T)",
            "Happens(GoTo(Y), T1, T2) <- HoldsAt(At(Y), T1)",
            "Happens(GoTo(Y), T1, T4) <- HoldsAt(At(X), T1), Next(X, Z), Happens(Go(X, Z), T2), T1 < T2, T2 < T3, Happens(GoTo(Y), T3, T4)","#,
        )
    } else {
        ("", "")
    };
    let text = format!(
        r#"(
        fluents: ["At(room)"],
        primitives: ["Go(from, to)"],
        compounds: [{decl}],
        statics: ["Next(from, to)"],
        axioms: [
            "Initiates(Go(X, Y), At(Y), T) <- HoldsAt(At(X), T), Next(X, Y)",
            "Terminates(Go(X, Y), At(X), T)",
            {rules}
        ],
        facts: [{}],
        initially: ["At(n1)"],
        goal: ["At(n{n})"],
    )"#,
        facts.join(", ")
    );
    load_str(&text, Path::new("rooms-chain.ron"), "rooms-chain").expect("generated domain loads")
}

pub mod repair_case;

/// The experiments of the paper's §6, shared by `cargo xtask reproduce-experiments` and
/// the criterion benchmark `experiments`.
pub mod experiments {
    use hipawo_refine::{Limits, PlanReport, PlannerKind, parse_goal, plan};
    use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
    use std::path::{Path, PathBuf};
    use world_model::world::{Node, Object, Robot, Space, World, check_world, load_world};

    /// The repository's root.
    pub fn repo() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// The fetch-and-report domain on two levels (L0 nodes, L1 spaces), as in the paper's
    /// experiments.
    pub fn domain() -> Hierarchy {
        load_hierarchy(&repo().join("domains/fetch-report"))
            .expect("shipped domain")
            .lowest(2)
            .expect("two levels")
    }

    /// A world of `domains/worlds/`.
    pub fn world(name: &str) -> WorldModel {
        WorldModel::new(
            load_world(&repo().join("domains/worlds").join(name)).expect("shipped world"),
        )
    }

    /// One point of a sweep: the goal `Reported(object)` and the nodes it makes the robot
    /// navigate (start, each node reached, repeats included, as the paper counts them).
    #[derive(Clone, Debug)]
    pub struct Point {
        /// Nodes navigated by the plan.
        pub nodes: usize,
        /// The object to find and report.
        pub object: String,
    }

    /// The points of a world whose objects are named `p<K>`: K nodes navigated.
    pub fn points(model: &WorldModel) -> Vec<Point> {
        let mut v: Vec<Point> = model
            .object_list
            .iter()
            .filter_map(|(name, _)| {
                let k = name.strip_prefix('p')?.parse().ok()?;
                Some(Point {
                    nodes: k,
                    object: name.clone(),
                })
            })
            .collect();
        v.sort_by_key(|p| p.nodes);
        v
    }

    /// The large environment's pattern continued: `spaces` spaces of five nodes in a
    /// serpentine (as `domains/worlds/figure10.ron`), the robot at the first node, one
    /// object `p<2k+1>` at hop k for each k in `hops`.
    pub fn serpentine(spaces: usize, hops: &[usize]) -> WorldModel {
        let mut nodes = Vec::new();
        for s in 0..spaces {
            for j in 0..5 {
                let y = if s % 2 == 0 { j } else { 4 - j };
                nodes.push(Node {
                    name: format!("n{}", 5 * s + j + 1),
                    space: format!("s{}", s + 1),
                    x: 2.0 * s as f64,
                    y: 1.5 * y as f64,
                    clearance: None,
                });
            }
        }
        let edges = (1..nodes.len())
            .map(|i| (nodes[i - 1].name.clone(), nodes[i].name.clone()))
            .collect();
        let objects = hops
            .iter()
            .filter(|&&k| k < nodes.len())
            .map(|&k| Object {
                name: format!("p{}", 2 * k + 1),
                node: nodes[k].name.clone(),
            })
            .collect();
        let world = World {
            rooms: vec!["hall".into()],
            spaces: (0..spaces)
                .map(|s| Space {
                    name: format!("s{}", s + 1),
                    room: "hall".into(),
                })
                .collect(),
            robot: Robot {
                node: nodes[0].name.clone(),
                heading: 90.0,
            },
            nodes,
            edges,
            objects,
            floors: Vec::new(),
            initially: Vec::new(),
            facts: Vec::new(),
        };
        WorldModel::new(check_world(world, "serpentine").expect("generated world"))
    }

    /// Plans one point.
    pub fn run(
        h: &Hierarchy,
        model: &WorldModel,
        point: &Point,
        planner: PlannerKind,
        limits: &Limits,
    ) -> PlanReport {
        let goal =
            parse_goal(&format!("Reported({})", point.object), model).expect("the point's object");
        plan(h, model, &goal, planner, limits).expect("a well-formed request")
    }
}
