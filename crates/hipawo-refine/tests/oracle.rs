//! HiPAWO against an oracle written here: on random small buildings with locked rooms,
//! keys lying anywhere (in another locked room, or behind their own door) and an object
//! to fetch, a breadth-first search over the ground state space (the robot's node, the
//! keys it holds, the rooms still locked, whether the object was found) decides whether
//! `Reported(cup)` can be achieved with the doors domain's meaning. HiPAWO must find a
//! plan exactly when the oracle does — within its budget, which no possible case may
//! need — and every plan it finds must validate.
//!
//! `cargo test -p hipawo-refine --test oracle -- --nocapture` prints how many cases ran
//! and how many were impossible.

use hipawo_refine::{Limits, PlanFile, PlannerKind, Status, Worlds, parse_goal, plan, validate};
use jah_domain::{WorldModel, load_hierarchy};
use std::collections::{HashSet, VecDeque};
use std::path::Path;
use std::time::Duration;
use world_model::synthetic::{BuildingParams, SplitMix64 as Rng, building};
use world_model::world::{CheckedWorld, Object, check_world};

/// A case: a building of 2–5 rooms and at most 40 nodes, some rooms locked (never the
/// robot's), a key for each somewhere, the cup somewhere.
fn case(seed: u64) -> CheckedWorld {
    let mut rng = Rng(seed);
    let rooms = [(2, 1), (1, 2), (3, 1), (2, 2), (4, 1), (5, 1)][rng.below(6)];
    let count = rooms.0 * rooms.1;
    let room_nodes = if count >= 4 {
        [(2, 2), (2, 3), (3, 2)][rng.below(3)]
    } else {
        [(2, 2), (3, 3), (2, 3)][rng.below(3)]
    };
    let p = BuildingParams {
        rooms,
        room_nodes,
        spaces_per_room: 1 + rng.below(2),
        isolated_rooms: usize::from(rng.below(6) == 0),
        extra_doors: 0.3,
        objects: 1,
        seed,
        ..BuildingParams::default()
    };
    let mut w = building(&p);
    assert!(w.nodes.len() <= 40);
    let robot_room = {
        let space = &w
            .nodes
            .iter()
            .find(|n| n.name == w.robot.node)
            .unwrap()
            .space;
        w.spaces
            .iter()
            .find(|s| &s.name == space)
            .unwrap()
            .room
            .clone()
    };
    let mut key = 0;
    for r in w.rooms.clone() {
        if r == robot_room || rng.below(2) == 0 {
            continue;
        }
        key += 1;
        let at = w.nodes[rng.below(w.nodes.len())].name.clone();
        w.objects.push(Object {
            name: format!("key{key}"),
            node: at,
        });
        w.initially.push(format!("Locked({r})"));
        w.facts.push(format!("KeyOf(key{key}, {r})"));
    }
    check_world(w, &format!("case {seed}")).unwrap()
}

/// Whether `Reported(cup)` can be achieved: breadth-first over (node, keys held, rooms
/// locked, cup found), the doors domain's actions read from the world itself.
fn oracle(world: &CheckedWorld) -> bool {
    let w = world.world();
    let room_of = |n: usize| world.space_room[world.node_space[n] as usize] as usize;
    let locks: Vec<usize> = w
        .initially
        .iter()
        .map(|f| {
            let r = f.trim_start_matches("Locked(").trim_end_matches(')');
            w.rooms.iter().position(|x| x == r).unwrap()
        })
        .collect();
    // key i (bit i) opens room locks[i] and lies at keys[i].
    let keys: Vec<usize> = (0..locks.len())
        .map(|i| {
            let o = w
                .objects
                .iter()
                .find(|o| o.name == format!("key{}", i + 1))
                .unwrap();
            world.node(&o.node).unwrap()
        })
        .collect();
    let cup = world.node(&w.objects[0].node).unwrap();
    let home = world.robot_node as usize;
    let locked_room = |locked: u32, r: usize| {
        locks
            .iter()
            .enumerate()
            .any(|(i, &lr)| lr == r && locked & (1 << i) != 0)
    };
    let start = (home, 0u32, (1u32 << locks.len()) - 1, false);
    let mut seen = HashSet::from([start]);
    let mut queue = VecDeque::from([start]);
    while let Some((n, held, locked, found)) = queue.pop_front() {
        if found && n == home {
            return true; // Speak(cup)
        }
        let mut next = Vec::new();
        for &m in &world.adjacency[n] {
            if !locked_room(locked, room_of(m)) {
                next.push((m, held, locked, found));
            }
        }
        for (i, &k) in keys.iter().enumerate() {
            if k == n {
                next.push((n, held | (1 << i), locked, found));
            }
            // Unlock room locks[i] from a node next to one of its nodes, outside it.
            let r = locks[i];
            if held & (1 << i) != 0
                && locked & (1 << i) != 0
                && room_of(n) != r
                && world.adjacency[n].iter().any(|&m| room_of(m) == r)
            {
                next.push((n, held, locked & !(1 << i), found));
            }
        }
        if n == cup {
            next.push((n, held, locked, true));
        }
        for s in next {
            if seen.insert(s) {
                queue.push_back(s);
            }
        }
    }
    false
}

#[test]
fn hipawo_finds_a_plan_exactly_when_the_oracle_does() {
    let h =
        load_hierarchy(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/doors")).unwrap();
    let limits = Limits {
        timeout: Some(Duration::from_secs(20)),
        ..Limits::default()
    };
    let (mut cases, mut impossible, mut proved, mut locks) = (0, 0, 0, 0);
    for seed in 1..=400u64 {
        let world = case(seed);
        locks += world.world().initially.len();
        let possible = oracle(&world);
        let model = WorldModel::new(world.clone());
        let goal = parse_goal("Reported(cup)", &model).unwrap();
        let r = plan(&h, &model, &goal, PlannerKind::Hipawo, &limits).unwrap();
        cases += 1;
        if possible {
            assert_eq!(r.status, Status::Found, "seed {seed}: {:?}", r.reason);
            let file = PlanFile::of_report(&r, "doors");
            let worlds = Worlds {
                first: &model,
                then: Vec::new(),
            };
            validate(&h, &worlds, &file)
                .unwrap()
                .unwrap_or_else(|e| panic!("seed {seed}: not valid: {e}"));
        } else {
            impossible += 1;
            assert_ne!(
                r.status,
                Status::Found,
                "seed {seed}: a plan the oracle says cannot be"
            );
            if r.status == Status::NoPlan {
                proved += 1;
            }
        }
    }
    eprintln!(
        "{cases} cases ({locks} locked rooms in all): {} possible, all planned and valid; {impossible} impossible, {proved} of them proved (no_plan), {} ended by the budget",
        cases - impossible,
        impossible - proved
    );
    assert!(
        impossible >= 10 && cases - impossible >= 50,
        "{impossible} of {cases}"
    );
}
