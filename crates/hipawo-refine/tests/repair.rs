//! Local repair of a plan the robot has begun (`hipawo repair`), on generated buildings:
//! what a change breaks is refined again at the lowest level that can, the rest of the
//! plan stays as it was, and every repaired plan executes on the changed world.

use hipawo_refine::plan_file::{ArgFile, Event, TreeFile};
use hipawo_refine::{Limits, PlannerKind, RepairReport, Status, parse_goal, plan, repair};
use hipawo_refine::{PlanFile, Worlds, plan_from, validate};
use jah_domain::{Hierarchy, WorldModel, load_hierarchy};
use std::collections::{BTreeSet, VecDeque};
use std::path::Path;
use world_model::changes::ChangeSet;
use world_model::synthetic::{BuildingParams, SplitMix64, building};
use world_model::world::{CheckedWorld, check_world};

fn domain() -> Hierarchy {
    load_hierarchy(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../domains/fetch-report"))
        .unwrap()
}

/// A building of `rooms` rooms of 6 × 5 nodes, two spaces each.
fn world(rooms: (usize, usize), seed: u64) -> CheckedWorld {
    let p = BuildingParams {
        rooms,
        room_nodes: (6, 5),
        spaces_per_room: 2,
        extra_doors: 0.6,
        seed,
        ..BuildingParams::default()
    };
    check_world(building(&p), "generated").unwrap()
}

/// A task planned on `w`, as its plan file.
struct Task {
    h: Hierarchy,
    world: CheckedWorld,
    model: WorldModel,
    file: PlanFile,
}

fn task(w: CheckedWorld, goal: &str) -> Task {
    let h = domain();
    let model = WorldModel::new(w.clone());
    let g = parse_goal(goal, &model).unwrap();
    let r = plan(&h, &model, &g, PlannerKind::Hipawo, &Limits::default()).unwrap();
    assert_eq!(r.status, Status::Found, "{:?}", r.reason);
    let file = PlanFile::of_report(&r, &h.name);
    Task {
        h,
        world: w,
        model,
        file,
    }
}

impl Task {
    /// The node the robot is at before each primitive, and after the last.
    fn nodes(&self) -> Vec<String> {
        let mut at = self.world.world().robot.node.clone();
        let mut out = vec![at.clone()];
        for p in &self.file.primitives {
            if p.action == "Goto" {
                at = match &p.args[0] {
                    ArgFile::Name(n) => n.clone(),
                    a => panic!("{a:?}"),
                };
            }
            out.push(at.clone());
        }
        out
    }

    fn space_of(&self, node: &str) -> String {
        let w = self.world.world();
        w.nodes[self.world.node(node).unwrap()].space.clone()
    }

    fn room_of(&self, node: &str) -> String {
        let space = self.space_of(node);
        let w = self.world.world();
        w.spaces
            .iter()
            .find(|s| s.name == space)
            .unwrap()
            .room
            .clone()
    }

    /// The changed world and its repair after `done` primitives.
    fn repair(&self, done: usize, changes: &ChangeSet) -> (WorldModel, RepairReport) {
        let after = WorldModel::new(changes.apply_to(&self.world, "", Path::new("c")).unwrap());
        let worlds = Worlds {
            first: &self.model,
            then: Vec::new(),
        };
        let r = repair(
            &self.h,
            (&worlds, &after),
            &self.file,
            done,
            &Limits::default(),
        )
        .unwrap();
        (after, r)
    }

    fn repaired_file(&self, r: &RepairReport, changes: &ChangeSet) -> PlanFile {
        let event = Event {
            after: r.done,
            changes: changes.clone(),
        };
        PlanFile::of_repair(&self.file, r, event)
    }

    /// Checks that a repaired plan keeps the `done` primitives and executes on the world
    /// as it was, then as changed; its metres driven.
    fn check_valid(&self, after: &WorldModel, r: &RepairReport, changes: &ChangeSet) -> f64 {
        assert_eq!(r.status, Status::Found, "{:?}", r.reason);
        let old: Vec<String> = self
            .file
            .primitives
            .iter()
            .map(|a| format!("{:?}", a))
            .collect();
        let file = self.repaired_file(r, changes);
        let new: Vec<String> = file.primitives.iter().map(|a| format!("{:?}", a)).collect();
        assert_eq!(
            old[..r.done],
            new[..r.done],
            "the executed primitives are kept"
        );
        let worlds = Worlds {
            first: &self.model,
            then: vec![(r.done, after)],
        };
        validate(&self.h, &worlds, &file)
            .unwrap()
            .unwrap_or_else(|e| panic!("the repaired plan is not valid: {e}"))
            .distance
    }
}

fn edge(a: &str, b: &str) -> ChangeSet {
    ChangeSet {
        blocked_edges: vec![(a.to_owned(), b.to_owned())],
        ..ChangeSet::default()
    }
}

/// Whether `to` can be reached from `from` in `w` through nodes that `inside` admits.
fn reachable(w: &CheckedWorld, from: &str, to: &str, inside: &dyn Fn(&str) -> bool) -> bool {
    let world = w.world();
    let mut seen = BTreeSet::from([from.to_owned()]);
    let mut queue = VecDeque::from([from.to_owned()]);
    while let Some(n) = queue.pop_front() {
        if n == to {
            return true;
        }
        for (a, b) in &world.edges {
            let next = if *a == n {
                b
            } else if *b == n {
                a
            } else {
                continue;
            };
            if inside(next) && seen.insert(next.clone()) {
                queue.push_back(next.clone());
            }
        }
    }
    false
}

/// Every sub-tree refined by a sub-problem of its own, as its file form, each turn's
/// angle left out: a turn toward the same node that the robot begins facing another way
/// after a repair is aimed anew (`turns_aimed`), the sub-plan otherwise as it was.
fn subplans(t: &TreeFile, out: &mut Vec<String>) {
    fn without_angles(t: &TreeFile) -> TreeFile {
        let action = match t.action.strip_prefix("Turn(") {
            Some(rest) => format!("Turn({})", rest.split(',').next().unwrap()),
            None => t.action.clone(),
        };
        TreeFile {
            action,
            children: t.children.iter().map(without_angles).collect(),
            ..t.clone()
        }
    }
    if t.subproblem.is_some() {
        out.push(serde_json::to_string(&without_angles(t)).unwrap());
    }
    for c in &t.children {
        subplans(c, out);
    }
}

/// How many times the plan drives along edge {a, b}.
fn traversals(nodes: &[String], a: &str, b: &str) -> usize {
    nodes
        .windows(2)
        .filter(|w| (w[0] == a && w[1] == b) || (w[0] == b && w[1] == a))
        .count()
}

/// Metres the primitives from `from` on drive (the distance argument of each Goto, cm).
fn metres_from(primitives: &[hipawo_refine::plan_file::Action], from: usize) -> f64 {
    primitives[from..]
        .iter()
        .filter(|p| p.action == "Goto")
        .map(|p| match p.args[1] {
            ArgFile::Int(cm) => cm as f64 / 100.0,
            ref a => panic!("{a:?}"),
        })
        .sum()
}

/// A trip to the building's last node (across it, from the robot's start): a plan that
/// drives each edge once.
fn far_trip(seed: u64) -> (Task, String) {
    let w = world((3, 2), seed);
    let target = w.world().nodes.last().unwrap().name.clone();
    (task(w, &format!("At({target})")), target)
}

#[test]
fn a_blocked_edge_inside_a_space_is_repaired_inside_it() {
    let (mut cases, mut alone) = (0, 0);
    for seed in 1..=8 {
        let (t, _) = far_trip(seed);
        let nodes = t.nodes();
        // The first edge driven once, inside one space, that the space stays connected
        // without.
        let chosen = (1..t.file.primitives.len()).find(|&i| {
            let (a, b) = (&nodes[i], &nodes[i + 1]);
            let space = t.space_of(a);
            t.file.primitives[i].action == "Goto"
                && t.space_of(b) == space
                && traversals(&nodes, a, b) == 1
                && {
                    let cut = edge(a, b).apply_to(&t.world, "", Path::new("c")).unwrap();
                    reachable(&cut, a, b, &|n| t.space_of(n) == space)
                }
        });
        let Some(i) = chosen else { continue };
        cases += 1;
        let c = edge(&nodes[i], &nodes[i + 1]);
        let (after, r) = t.repair(i, &c);
        t.check_valid(&after, &r, &c);
        // The space's own step is refined again at L0, by one sub-problem. When the
        // detour reaches the next space by another entry node, the step after it is
        // refined again from there too, and so on: each at L0, none above.
        let first = &r.repaired[0];
        assert_eq!(first.step.to_string(), step_of(&t, i), "seed {seed}");
        assert_eq!(first.subproblems, 1, "seed {seed}: one L0 sub-problem");
        for (k, step) in r.repaired.iter().enumerate() {
            assert!(!step.whole && step.level == 1, "seed {seed}: {step:?}");
            if k > 0 {
                assert_eq!(
                    step.primitives.0,
                    r.repaired[k - 1].primitives.1,
                    "seed {seed}"
                );
            }
        }
        if r.repaired.len() == 1 {
            alone += 1;
        }
        assert!(
            r.turns_aimed.len() <= r.repaired.len(),
            "seed {seed}: one per new sub-plan's end"
        );
        // Every other sub-plan as it was, byte for byte: those that changed are the steps
        // refined again and the steps that hold them.
        let file = t.repaired_file(&r, &c);
        let (mut old, mut new) = (Vec::new(), Vec::new());
        subplans(t.file.tree.as_ref().unwrap(), &mut old);
        subplans(file.tree.as_ref().unwrap(), &mut new);
        let names: Vec<String> = r.repaired.iter().map(|s| s.step.to_string()).collect();
        for changed in old.iter().filter(|s| !new.contains(s)) {
            let changed: TreeFile = serde_json::from_str(changed).unwrap();
            assert!(
                names.iter().any(|n| contains(&changed, n)),
                "seed {seed}: `{}` changed",
                changed.action
            );
        }
        // The primitives before and after the new sub-plans are the old ones.
        let (from, to) = (first.primitives.0, r.repaired.last().unwrap().primitives.1);
        let old_to = to + t.file.primitives.len() - file.primitives.len();
        assert_eq!(file.primitives[..from], t.file.primitives[..from]);
        assert_eq!(file.primitives.len() - to, t.file.primitives.len() - old_to);
        for (k, (a, b)) in file.primitives[to..]
            .iter()
            .zip(&t.file.primitives[old_to..])
            .enumerate()
        {
            assert!(
                a == b || r.turns_aimed.contains(&(to + k)),
                "seed {seed}: {a:?} was {b:?}"
            );
        }
    }
    eprintln!("{cases} blocked edges inside a space: {alone} repaired by their space's step alone");
    assert!(alone >= 1);
    assert!(cases >= 5, "{cases} buildings with such an edge");
}

/// The level-1 step whose sub-plan holds primitive `i`.
fn step_of(t: &Task, i: usize) -> String {
    fn find(n: &TreeFile, i: usize, first: &mut usize) -> Option<String> {
        if n.children.is_empty() && n.level == 0 {
            *first += 1;
            return None;
        }
        let start = *first;
        for c in &n.children {
            if let Some(s) = find(c, i, first) {
                return Some(s);
            }
        }
        (n.level == 1 && n.subproblem.is_some() && (start..*first).contains(&i))
            .then(|| n.action.clone())
    }
    find(t.file.tree.as_ref().unwrap(), i, &mut 0).unwrap()
}

fn contains(t: &TreeFile, action: &str) -> bool {
    t.action == action || t.children.iter().any(|c| contains(c, action))
}

#[test]
fn a_blocked_door_makes_the_repair_climb() {
    let mut cases = 0;
    for seed in 1..=12 {
        let (t, target) = far_trip(seed);
        let nodes = t.nodes();
        let w = t.world.world();
        // The first door driven through that is the only edge between its two spaces,
        // and without which the cup can still be reached.
        let chosen = (1..t.file.primitives.len()).find(|&i| {
            let (a, b) = (&nodes[i], &nodes[i + 1]);
            let (sa, sb) = (t.space_of(a), t.space_of(b));
            let between = w
                .edges
                .iter()
                .filter(|(x, y)| {
                    let (sx, sy) = (t.space_of(x), t.space_of(y));
                    (sx == sa && sy == sb) || (sx == sb && sy == sa)
                })
                .count();
            t.file.primitives[i].action == "Goto"
                && t.room_of(a) != t.room_of(b)
                && between == 1
                && {
                    let cut = edge(a, b).apply_to(&t.world, "", Path::new("c")).unwrap();
                    reachable(&cut, a, &target, &|_| true)
                }
        });
        let Some(i) = chosen else { continue };
        cases += 1;
        let c = edge(&nodes[i], &nodes[i + 1]);
        let (after, r) = t.repair(i, &c);
        t.check_valid(&after, &r, &c);
        let first = &r.repaired[0];
        assert!(
            first.whole || first.level >= 2,
            "seed {seed}: the door's space step cannot be refined again without it: {:?}",
            r.repaired
        );
    }
    assert!(cases >= 3, "{cases} buildings with such a door");
}

#[test]
fn an_object_moved_to_another_room_changes_the_abstract_plan() {
    let mut cases = 0;
    for seed in 1..=6 {
        let t = task(world((3, 2), seed), "Reported(cup)");
        let w = t.world.world();
        let cup = w
            .objects
            .iter()
            .find(|o| o.name == "cup")
            .unwrap()
            .node
            .clone();
        let (home, cup_room) = (w.robot.node.clone(), t.room_of(&cup));
        // To the first node of the first room that holds neither the cup nor the robot.
        let Some(to) = w.nodes.iter().find(|n| {
            let room = t.room_of(&n.name);
            room != cup_room && room != t.room_of(&home)
        }) else {
            continue;
        };
        cases += 1;
        let c = ChangeSet {
            moved_objects: [("cup".to_owned(), to.name.clone())].into(),
            ..ChangeSet::default()
        };
        let (after, r) = t.repair(1, &c);
        t.check_valid(&after, &r, &c);
        let abstract_steps = |f: &PlanFile| {
            let mut out = BTreeSet::new();
            level_steps(f.tree.as_ref().unwrap(), 2, &mut out);
            out
        };
        let new = abstract_steps(&t.repaired_file(&r, &c));
        assert_ne!(abstract_steps(&t.file), new, "seed {seed}");
        let new_room = t.room_of(&to.name);
        assert!(
            new.iter().any(|s| s.contains(&format!("({new_room})"))),
            "seed {seed}: {new:?} does not go to {new_room}"
        );
    }
    assert!(cases >= 4);
}

fn level_steps(t: &TreeFile, level: usize, out: &mut BTreeSet<String>) {
    if t.level == level {
        out.insert(t.action.clone());
    }
    for c in &t.children {
        level_steps(c, level, out);
    }
}

#[test]
fn a_change_that_leaves_no_way_is_no_plan() {
    for seed in 1..=4 {
        let t = task(world((3, 2), seed), "Reported(cup)");
        let w = t.world.world();
        let cup = w
            .objects
            .iter()
            .find(|o| o.name == "cup")
            .unwrap()
            .node
            .clone();
        if cup == w.robot.node {
            continue;
        }
        let c = ChangeSet {
            closed_nodes: vec![cup],
            ..ChangeSet::default()
        };
        let (_, r) = t.repair(1, &c);
        assert_ne!(r.status, Status::Found, "seed {seed}");
        assert!(r.primitives.is_empty() && r.reason.is_some());
    }
}

/// Random buildings, executed prefixes and blocked edges ahead of the robot: the repaired
/// plan keeps the prefix and is valid exactly when there is still a way; the rest it
/// drives is within 1.10× of a fresh plan's from the same state, 1.02× in the median.
#[test]
fn repairs_on_random_buildings_are_valid_and_near_a_fresh_plan() {
    // A fixed pseudo-random sequence: the same cases each run.
    let mut rng = SplitMix64(21);
    let mut ratios = Vec::new();
    let mut no_way = 0;
    for case in 0..60 {
        let seed = rng.next_u64() % 10_000;
        let rooms = (1 + rng.below(3), 1 + rng.below(3));
        let t = task(world(rooms, seed), "Reported(cup)");
        let nodes = t.nodes();
        let n = t.file.primitives.len();
        let done = rng.below(n);
        let ahead: Vec<usize> = (done..n)
            .filter(|&i| t.file.primitives[i].action == "Goto")
            .collect();
        if ahead.is_empty() {
            continue;
        }
        let i = ahead[rng.below(ahead.len())];
        let c = edge(&nodes[i], &nodes[i + 1]);
        let (after, r) = t.repair(done, &c);
        let cut = c.apply_to(&t.world, "", Path::new("c")).unwrap();
        let w = t.world.world();
        let cup = &w.objects.iter().find(|o| o.name == "cup").unwrap().node;
        let found_before = t.nodes()[..=done].contains(cup);
        let possible = (found_before || reachable(&cut, &nodes[done], cup, &|_| true))
            && reachable(
                &cut,
                if found_before { &nodes[done] } else { cup },
                &w.robot.node,
                &|_| true,
            );
        let what = format!(
            "case {case}: seed {seed}, rooms {rooms:?}, done {done}, blocked {:?}",
            c.blocked_edges
        );
        assert_eq!(
            r.status == Status::Found,
            possible,
            "{what}: {:?}",
            r.reason
        );
        if !possible {
            no_way += 1;
            continue;
        }
        t.check_valid(&after, &r, &c);
        let file = t.repaired_file(&r, &c);
        let goal = parse_goal("Reported(cup)", &after).unwrap();
        let fresh = plan_from(
            &t.h,
            &after,
            &goal,
            PlannerKind::Hipawo,
            &Limits::default(),
            &r.now,
        )
        .unwrap();
        assert_eq!(fresh.status, Status::Found, "{what}");
        let fresh = PlanFile::of_report(&fresh, &t.h.name);
        let (rest, best) = (
            metres_from(&file.primitives, done),
            metres_from(&fresh.primitives, 0),
        );
        let ratio = if best == 0.0 { 1.0 } else { rest / best };
        assert!(
            ratio <= 1.10 + 1e-9,
            "{what}: {rest:.2} m against a fresh plan's {best:.2} m"
        );
        ratios.push(ratio);
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    eprintln!(
        "{} repairs ({no_way} with no way left): rest / fresh plan's median {median:.4}, max {:.4}",
        ratios.len(),
        ratios.last().unwrap()
    );
    assert!(ratios.len() >= 40, "{} cases", ratios.len());
    assert!(median <= 1.02, "median {median}");
}

#[test]
fn a_plan_without_its_tree_is_planned_afresh_from_where_the_robot_is() {
    let (mut t, _) = far_trip(3);
    t.file.tree = None;
    let nodes = t.nodes();
    let i = (2..t.file.primitives.len())
        .find(|&i| t.file.primitives[i].action == "Goto")
        .unwrap();
    let c = edge(&nodes[i], &nodes[i + 1]);
    let (after, r) = t.repair(2, &c);
    t.check_valid(&after, &r, &c);
    assert!(r.repaired.iter().all(|s| s.whole), "{:?}", r.repaired);
    let tree = r.tree.as_ref().unwrap();
    let leaves: Vec<String> = tree.leaves().iter().map(|l| l.to_string()).collect();
    let primitives: Vec<String> = r.primitives.iter().map(|p| p.to_string()).collect();
    assert_eq!(
        leaves, primitives,
        "the tree holds the executed part and the new plan"
    );
}
