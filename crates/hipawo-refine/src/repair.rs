//! Local repair of a hierarchical plan when the world changes while the robot carries it
//! out: `hipawo repair`, and the executive of `hipawo simulate`.
//!
//! The robot has executed the first `done` primitives of a plan on the world as it was;
//! then the world changes (an edge is blocked, a node closed, an object moved). The rest
//! of the plan is executed in thought on the changed world, from the state the executed
//! part left, as `hipawo validate` executes a plan. At the first primitive that cannot be
//! executed, the smallest sub-tree of the plan tree that holds it and was refined by a
//! sub-problem of its own — an abstract step and what it became one level down — is
//! refined again, by the same ActionRefinement the plan was made with, from the state
//! where the sub-tree begins (where the robot is, if it is inside the sub-tree already),
//! over the step's region of the changed world. When the step cannot be refined there (the
//! change cut its region), the step above it is refined again, and so on; when no step can
//! be, the goal is planned afresh from where the robot is. The new sub-plan takes the old
//! one's place, every other sub-plan stays as it was, and the rest is executed in thought
//! again: a later primitive that no longer fits (the robot arrives facing another way)
//! makes its own sub-tree the next to repair.
//!
//! A plan without a tree of sub-problems (CA, flat) is planned afresh from where the robot
//! is. Task fluents that only the levels above L0 declare are not followed through the
//! executed part: they are as they were at the plan's start.

use crate::goal::{Goal, parse_goal};
use crate::plan_file::{PlanFile, TreeFile};
use crate::procedure::{Fail, Limits, PlannerKind, RequestError, Run, RunStats, Status};
use crate::refinement::goal_term;
use crate::state::TaskState;
use crate::tree::TreeNode;
use crate::validation::{Mark, Replay, Worlds, plan_start};
use ec_logic::{ActionKind, Term, Theory};
use jah_domain::{Hierarchy, WorldLevel, WorldModel, read_world_statements};
use rustc_hash::FxHashSet;
use std::time::Instant;

/// A repaired plan.
#[derive(Clone, Debug)]
pub struct RepairReport {
    /// `Found`: `primitives` is a plan from the start whose first `done` primitives are
    /// those executed. `NoPlan`: the task cannot be finished on the changed world
    /// (proved); `BudgetExhausted`: a budget ran out first.
    pub status: Status,
    /// The planner that made the plan, and repaired it.
    pub planner: PlannerKind,
    /// The executed primitives, then the new rest of the task (empty without a plan).
    pub primitives: Vec<Term>,
    /// The plan tree with the repaired sub-trees in place (`None` without a plan, or when
    /// the plan had none).
    pub tree: Option<TreeNode>,
    /// How many primitives had been executed.
    pub done: usize,
    /// The sub-trees refined again, in the order they were.
    pub repaired: Vec<RepairedStep>,
    /// The turns aimed anew (by their place in `primitives`): turns toward the node they
    /// were toward, which the robot now begins facing another way.
    pub turns_aimed: Vec<usize>,
    /// The repair's own work: its calls of the abductive planner.
    pub stats: RunStats,
    /// Why there is no plan, when there is none.
    pub reason: Option<String>,
    /// The robot's state after the executed part: where a fresh plan of the rest starts.
    pub now: TaskState,
}

/// One sub-tree refined again, or the goal planned afresh.
#[derive(Clone, Debug, PartialEq)]
pub struct RepairedStep {
    /// The step whose refinement was made again (the goal, planned afresh).
    pub step: Term,
    /// Its level (its new refinement is one level down).
    pub level: usize,
    /// Calls of the abductive planner it made.
    pub subproblems: u64,
    /// Their resolution steps.
    pub expansions: u64,
    /// Where its new primitives lie in the repaired plan: `from..to`.
    pub primitives: (usize, usize),
    /// Whether it is the goal planned afresh from where the robot is.
    pub whole: bool,
}

/// At most this many sub-trees are refined again in one repair; then the goal is planned
/// afresh.
const MAX_LOCAL_REPAIRS: usize = 64;

/// A repair that leaves the rest of the plan at most this many times as long as it was
/// planned (a blocked edge's detour counted straight) is good: no larger sub-tree is
/// refined again. When none is, the shortest is compared with the goal planned afresh,
/// and the shorter taken.
const GOOD: f64 = 1.08;

/// A new sub-plan, or the whole rest planned afresh, before it is put in the plan.
struct Proposal {
    /// The sub-tree it replaces; `None` for the rest of the task planned afresh.
    at: Option<Candidate>,
    /// The first primitive it replaces.
    from: usize,
    /// The new sub-tree (what was executed of the old one first), or the new tree.
    node: TreeNode,
    /// Its primitives.
    primitives: Vec<Term>,
    /// The metres the plan drives after the executed part with it in place.
    metres: f64,
    /// What it is, for the report (its primitives set when it is put in place).
    repaired: RepairedStep,
}

/// Repairs `plan` (of domain `h`): its first `done` primitives were executed on the worlds
/// `before` (the world it started in, changed as it went), and the world is now `after`
/// (the same world changed again). Every model starts where the plan does (its `from`).
/// `Err` is a request the plan's fields do not make.
pub fn repair(
    h: &Hierarchy,
    (before, after): (&Worlds<'_>, &WorldModel),
    plan: &PlanFile,
    done: usize,
    limits: &Limits,
) -> Result<RepairReport, RequestError> {
    let started = Instant::now();
    let planner = PlannerKind::from_name(&plan.planner).unwrap_or(PlannerKind::Hipawo);
    let primitives = plan
        .primitives
        .iter()
        .enumerate()
        .map(|(i, a)| {
            a.term().ok_or_else(|| {
                RequestError::State(format!(
                    "primitive {i}: an argument is not an integer or a name"
                ))
            })
        })
        .collect::<Result<Vec<Term>, _>>()?;
    if done > primitives.len() {
        return Err(RequestError::State(format!(
            "{done} primitives done, but the plan has {}",
            primitives.len()
        )));
    }
    let tree = match &plan.tree {
        Some(t) => Some(tree_of_file(t, h, &primitives)?),
        None => None,
    };
    let goal = parse_goal(&plan.goal, after).map_err(|e| RequestError::Goal(e.to_string()))?;
    // The executed part, on the world as it was.
    let start = plan_start(h, before.first, plan)?;
    // The facts of the spaces a part of the plan passes through are all its primitives
    // read: the executed part's on the world as it was, the rest's on the world now.
    let nodes = nodes_around(before.first, &primitives[..done], start.node);
    let mut replay = Replay::around(h, before.first, &start, Some(nodes))?;
    let mut changes = before.then.iter().peekable();
    for (i, p) in primitives[..done].iter().enumerate() {
        while let Some((_, world)) = changes.next_if(|(k, _)| *k <= i) {
            replay.change_world(world)?;
        }
        replay.step_term(p).map_err(|m| {
            RequestError::State(format!(
                "the {done} primitives done do not execute on the world as it was: primitive {i}: {m}"
            ))
        })?;
    }
    let now = replay.task_state();
    replay.change_world_around(after, nodes_around(after, &primitives[done..], now.node))?;
    let statements = read_world_statements(h, after).map_err(RequestError::World)?;
    let h_after = h.with_facts(&statements.facts);
    let mut repair = Repair {
        h: &h_after,
        model: after,
        limits,
        goal: &goal,
        planner,
        started,
        primitives,
        tree,
        done,
        repaired: Vec::new(),
        turns_aimed: Vec::new(),
        stats: RunStats::default(),
    };
    let outcome = repair.run(&mut replay);
    let mut stats = repair.stats;
    stats.wall_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(match outcome {
        Ok(()) => RepairReport {
            status: Status::Found,
            planner,
            primitives: repair.primitives,
            tree: repair.tree,
            done,
            repaired: repair.repaired,
            turns_aimed: repair.turns_aimed,
            stats,
            reason: None,
            now,
        },
        Err(f) => {
            stats.budget = f.budget.clone();
            RepairReport {
                status: f.status(),
                planner,
                primitives: Vec::new(),
                tree: None,
                done,
                repaired: repair.repaired,
                turns_aimed: Vec::new(),
                stats,
                reason: Some(f.reason),
                now,
            }
        }
    })
}

/// A plan being repaired, and what the repair works with.
struct Repair<'a> {
    h: &'a Hierarchy,
    model: &'a WorldModel,
    limits: &'a Limits,
    goal: &'a Goal,
    planner: PlannerKind,
    started: Instant,
    primitives: Vec<Term>,
    tree: Option<TreeNode>,
    done: usize,
    repaired: Vec<RepairedStep>,
    turns_aimed: Vec<usize>,
    stats: RunStats,
}

/// Where the rest of a plan first fails on the changed world.
enum Check {
    /// It executes and reaches the goal.
    Stands,
    /// Primitive `.0` cannot be executed (the plan's length: the goal does not hold at
    /// its end).
    FailsAt(usize),
}

/// A sub-tree refined by a sub-problem of its own: where it is in the tree, and which
/// primitives of the plan it holds.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Candidate {
    path: Vec<usize>,
    range: (usize, usize),
}

impl<'a> Repair<'a> {
    /// Repairs until the rest of the plan executes and reaches the goal, from `replay`
    /// (the robot after the executed part, on the changed world).
    fn run(&mut self, replay: &mut Replay<'_>) -> Result<(), Fail> {
        let now = replay.task_state();
        // `marks[i]`: the replay before primitive `done + i`, as far as it was checked.
        let mut marks = vec![replay.mark()];
        let mut checked_to = self.done;
        let mut tried: FxHashSet<Candidate> = FxHashSet::default();
        let mut planned_afresh = false;
        for round in 0..=MAX_LOCAL_REPAIRS {
            let Check::FailsAt(failed) = self.check(replay, &mut marks, checked_to) else {
                return Ok(());
            };
            if planned_afresh {
                return Err(not_executable(failed));
            }
            // The rest as planned, detours of blocked edges counted straight: what a good
            // repair drives about as far as.
            let planned = self.metres(&self.primitives[self.done..], now.node);
            let local = match round < MAX_LOCAL_REPAIRS {
                true => self.repair_locally(failed, (replay, &marks), &mut tried, planned)?,
                false => None,
            };
            let chosen = match local {
                Some(p) if p.metres <= GOOD * planned => p,
                local => match (self.propose_afresh(&now), local) {
                    (Ok(fresh), Some(p)) if p.metres <= fresh.metres => p,
                    (Ok(fresh), _) => fresh,
                    (Err(f), _) if f.stop => return Err(f),
                    (Err(_), Some(p)) => p,
                    (Err(f), None) => return Err(f),
                },
            };
            planned_afresh = chosen.at.is_none();
            // What comes before the new part stands as checked.
            checked_to = chosen.from;
            let added = nodes_around(self.model, &chosen.primitives, now.node);
            self.apply(chosen);
            replay
                .widen(&added, &marks[checked_to - self.done])
                .map_err(|e| Fail {
                    proved: false,
                    stop: true,
                    budget: None,
                    reason: e.to_string(),
                })?;
        }
        // The last round planned afresh: that plan is checked like any other.
        match self.check(replay, &mut marks, checked_to) {
            Check::Stands => Ok(()),
            Check::FailsAt(failed) => Err(not_executable(failed)),
        }
    }

    /// Executes the plan's primitives from `from` on in thought, from `marks[from - done]`
    /// (those before stand as checked); `marks[i]` becomes the replay before primitive
    /// `done + i`, as far as they execute. A turn toward a node that the robot now reaches
    /// facing another way is aimed anew (the same target, the angle from the heading it
    /// has): a turn's angle is the robot's to compute, not the plan's to keep.
    fn check(&mut self, replay: &mut Replay<'_>, marks: &mut Vec<Mark>, from: usize) -> Check {
        marks.truncate(from - self.done + 1);
        replay.restore(&marks[from - self.done]);
        for i in from..self.primitives.len() {
            if replay.step_term(&self.primitives[i]).is_err() {
                replay.restore(marks.last().expect("the mark before it"));
                let Some(turn) = replay
                    .aimed_turn(&self.primitives[i])
                    .filter(|t| replay.step_term(t).is_ok())
                else {
                    return Check::FailsAt(i);
                };
                if let Some(tree) = &mut self.tree {
                    leaf_mut(tree, i).action = turn.clone();
                }
                self.primitives[i] = turn;
                self.turns_aimed.push(i);
            }
            marks.push(replay.mark());
        }
        match replay.state.unsatisfied(&self.goal.literals) {
            None => Check::Stands,
            Some(_) => Check::FailsAt(self.primitives.len()),
        }
    }

    /// New sub-plans for the sub-trees holding primitive `failed`, from the smallest up
    /// (those not tried before), until one leaves the rest of the plan no more than
    /// [`GOOD`] × `planned` metres long; the shortest found.
    fn repair_locally(
        &mut self,
        failed: usize,
        (replay, marks): (&Replay<'_>, &[Mark]),
        tried: &mut FxHashSet<Candidate>,
        planned: f64,
    ) -> Result<Option<Proposal>, Fail> {
        let now = replay.task_state_at(&marks[0]).node;
        let candidates = match &self.tree {
            Some(t) if failed < self.primitives.len() => refinable_ancestors(t, failed),
            _ => Vec::new(),
        };
        let mut best: Option<Proposal> = None;
        for c in candidates {
            if !tried.insert(c.clone()) {
                continue;
            }
            let from = c.range.0.max(self.done);
            let state = replay.task_state_at(&marks[from - self.done]);
            match self.propose_local(c, from, &state, now) {
                Ok(p) => {
                    if best.as_ref().is_none_or(|b| p.metres < b.metres) {
                        best = Some(p);
                    }
                    if best.as_ref().is_some_and(|b| b.metres <= GOOD * planned) {
                        break;
                    }
                }
                Err(f) if f.stop => return Err(f),
                Err(_) => {}
            }
        }
        Ok(best)
    }

    /// Metres that `primitives` drive from node `from`: each move the length of its edge,
    /// or, for an edge the change removed, the straight line.
    fn metres(&self, primitives: &[Term], from: u32) -> f64 {
        let model = self.model;
        let goto = ec_logic::Sym::new(&self.h.roles.goto);
        let mut at = from;
        let mut total = 0.0;
        for p in primitives {
            let Some(to) = p
                .functor()
                .filter(|&(n, _)| n == goto)
                .and_then(|_| p.args().first()?.as_sym())
                .and_then(|s| model.levels[0].find_sym(s))
            else {
                continue;
            };
            total += match model.edges[at as usize].iter().find(|e| e.0 == to) {
                Some(e) => e.1,
                None => {
                    let ((x0, y0), (x1, y1)) = (model.xy[at as usize], model.xy[to as usize]);
                    (x1 - x0).hypot(y1 - y0)
                }
            };
            at = to;
        }
        total
    }

    /// A run of the planner over the changed world from `state`, its sub-problems numbered
    /// after those of the plan.
    fn run_from(&self, state: &TaskState) -> Run<'a> {
        let mut run = Run::new(
            self.h,
            self.model,
            self.goal,
            self.planner,
            self.limits,
            self.started,
            state,
        );
        run.stats.subproblems = self
            .tree
            .as_ref()
            .and_then(TreeNode::last_subproblem)
            .map_or(0, |n| u64::from(n) + 1)
            .max(self.stats.subproblems);
        run
    }

    /// The step of sub-tree `c` refined again from `state`, the robot before primitive
    /// `from` (and at node `now` after the executed part).
    fn propose_local(
        &mut self,
        c: Candidate,
        from: usize,
        state: &TaskState,
        now: u32,
    ) -> Result<Proposal, Fail> {
        let mut run = self.run_from(state);
        let first = run.stats.subproblems;
        let tree = self.tree.as_ref().expect("a candidate is in the tree");
        let node = tree.at(&c.path);
        let (step, level) = (node.action.clone(), node.level);
        let leg = leg_along(&run, tree, &c.path);
        // What of the sub-tree was executed stays in it, before the new part.
        let mut children = executed_part(node, c.range.0, from);
        let upper = self.upper_theory(&mut run, level, state, &step)?;
        let result = run.refine_step(&step, level, &upper, leg, state);
        let work = (run.stats.subproblems - first, run.stats.expansions);
        self.add_stats(&run.stats, first);
        let (new_node, primitives, _) = result?;
        children.extend(new_node.children);
        let rest: Vec<Term> = self.primitives[self.done..from]
            .iter()
            .chain(&primitives)
            .chain(&self.primitives[c.range.1..])
            .cloned()
            .collect();
        Ok(Proposal {
            metres: self.metres(&rest, now),
            at: Some(c),
            from,
            node: TreeNode {
                children,
                ..new_node
            },
            primitives,
            repaired: RepairedStep {
                step,
                level,
                subproblems: work.0,
                expansions: work.1,
                primitives: (0, 0),
                whole: false,
            },
        })
    }

    /// Puts proposal `p` in the plan.
    fn apply(&mut self, p: Proposal) {
        let Proposal {
            at,
            from,
            node,
            primitives,
            mut repaired,
            ..
        } = p;
        let to = from + primitives.len();
        match at {
            Some(c) => {
                self.primitives
                    .splice(from..c.range.1, primitives)
                    .for_each(drop);
                let tree = self.tree.as_mut().expect("a candidate is in the tree");
                *tree.at_mut(&c.path) = node;
            }
            None => {
                self.primitives.truncate(from);
                self.primitives.extend(primitives);
                self.tree = Some(node);
            }
        }
        repaired.primitives = (from, to);
        self.repaired.push(repaired);
    }

    /// The theory of `level` a refinement of one of its steps reads: the level's own
    /// axioms for HiPAWO, which decomposes the step; with the facts of the whole level for
    /// HP, which plans for the step's effects, and where the levels above keep fluents of
    /// their own, whose effects the step has.
    fn upper_theory(
        &self,
        run: &mut Run<'_>,
        level: usize,
        state: &TaskState,
        step: &Term,
    ) -> Result<Theory, Fail> {
        if !run.upper_only && self.planner != PlannerKind::Hp {
            return Ok(self.h.levels[level].theory.clone());
        }
        let n = self.model.levels[run.world_level(level).index()].len() as u32;
        let scope = run.scope(level, (0..n).collect(), Vec::new(), None, state);
        run.theory_for(level, &scope, &format!("`{step}` at level L{level}"))
    }

    /// The goal planned afresh from `state`, where the robot is after the executed part.
    fn propose_afresh(&mut self, state: &TaskState) -> Result<Proposal, Fail> {
        let mut run = self.run_from(state);
        let first = run.stats.subproblems;
        let result = match self.planner {
            PlannerKind::Hipawo | PlannerKind::Hp => run.hierarchical(state),
            PlannerKind::Ca | PlannerKind::Flat => run.single_level(state),
        };
        let work = (run.stats.subproblems - first, run.stats.expansions);
        self.add_stats(&run.stats, first);
        let solution = result?;
        let goal = goal_term(self.goal);
        let tree = if self.done == 0 {
            solution.tree
        } else {
            // What was executed, then the fresh plan, under the goal.
            let (mut children, root) = match &self.tree {
                Some(old) => (executed_part(old, 0, self.done), Some(&old.action)),
                None => (
                    self.primitives[..self.done]
                        .iter()
                        .cloned()
                        .map(TreeNode::primitive)
                        .collect(),
                    None,
                ),
            };
            let fresh = solution.tree;
            if root == Some(&fresh.action) && fresh.subproblem.is_none() {
                children.extend(fresh.children);
            } else {
                children.push(fresh);
            }
            TreeNode::new(goal.clone(), self.h.top(), children)
        };
        Ok(Proposal {
            metres: self.metres(&solution.primitives, state.node),
            at: None,
            from: self.done,
            node: tree,
            primitives: solution.primitives,
            repaired: RepairedStep {
                step: goal,
                level: self.h.top(),
                subproblems: work.0,
                expansions: work.1,
                primitives: (0, 0),
                whole: true,
            },
        })
    }

    /// Counts a run's work in the repair's (its sub-problems from number `first` on).
    fn add_stats(&mut self, s: &RunStats, first: u64) {
        self.stats.expansions += s.expansions;
        self.stats.subproblems += s.subproblems - first;
        self.stats.facts += s.facts;
        self.stats.backtracks += s.backtracks;
    }
}

/// The L0 nodes of every space that `primitives` (from node `start`) name a node of, with
/// their neighbours, ascending.
fn nodes_around(model: &WorldModel, primitives: &[Term], start: u32) -> Vec<u32> {
    let spaces = WorldLevel::Spaces.index();
    let mut seen = FxHashSet::default();
    let mut listed = vec![false; model.node_count()];
    let mut out = Vec::new();
    let named = primitives
        .iter()
        .flat_map(|p| p.args())
        .filter_map(|a| model.levels[0].find_sym(a.as_sym()?));
    for node in std::iter::once(start).chain(named) {
        let space = model.element_of(spaces, node);
        if !seen.insert(space) {
            continue;
        }
        for &n in &model.levels[spaces].members[space as usize] {
            for m in std::iter::once(n).chain(model.edges[n as usize].iter().map(|e| e.0)) {
                if !std::mem::replace(&mut listed[m as usize], true) {
                    out.push(m);
                }
            }
        }
    }
    out.sort_unstable();
    out
}

/// A repaired plan that still does not execute: the repair's own fault, reported.
fn not_executable(failed: usize) -> Fail {
    Fail {
        proved: false,
        stop: true,
        budget: None,
        reason: format!(
            "the plan made afresh does not execute on the changed world (primitive {failed})"
        ),
    }
}

/// The sub-trees refined by sub-problems of their own that hold primitive `failed`, from
/// the smallest up.
fn refinable_ancestors(tree: &TreeNode, failed: usize) -> Vec<Candidate> {
    let mut out = Vec::new();
    let mut path = Vec::new();
    let (mut node, mut first) = (tree, 0);
    if tree.subproblem.is_some() && tree.level > 0 {
        out.push(Candidate {
            path: Vec::new(),
            range: (0, tree.primitive_count()),
        });
    }
    loop {
        let mut a = first;
        let mut next = None;
        for (i, c) in node.children.iter().enumerate() {
            let b = a + c.primitive_count();
            if (a..b).contains(&failed) {
                next = Some((i, a, b));
                break;
            }
            a = b;
        }
        let Some((i, a, b)) = next else { break };
        path.push(i);
        node = &node.children[i];
        first = a;
        if node.subproblem.is_some() && node.level > 0 {
            out.push(Candidate {
                path: path.clone(),
                range: (a, b),
            });
        }
    }
    out.reverse();
    out
}

/// The leaf of primitive `i`.
fn leaf_mut(tree: &mut TreeNode, i: usize) -> &mut TreeNode {
    let mut node = tree;
    let mut first = 0;
    while !node.primitive {
        let mut a = first;
        let k = node
            .children
            .iter()
            .position(|c| {
                let b = a + c.primitive_count();
                let here = (a..b).contains(&i);
                if !here {
                    a = b;
                }
                here
            })
            .expect("the tree holds every primitive");
        first = a;
        node = &mut node.children[k];
    }
    node
}

/// The part of `node`'s sub-tree (whose first primitive is number `first`) executed
/// before primitive `upto`: its children that end by then, and the executed part of one
/// that is half done.
fn executed_part(node: &TreeNode, first: usize, upto: usize) -> Vec<TreeNode> {
    let mut out = Vec::new();
    let mut a = first;
    for c in &node.children {
        let b = a + c.primitive_count();
        if b <= upto {
            out.push(c.clone());
        } else if a < upto {
            let mut part = c.clone();
            part.children = executed_part(c, a, upto);
            out.push(part);
        }
        a = b;
    }
    out
}

/// The leg of the step at `path`: its own, else that of the next step after it that has
/// one, else its parent's — as the refinement handed legs down.
fn leg_along(run: &Run<'_>, tree: &TreeNode, path: &[usize]) -> Option<Vec<u32>> {
    for depth in (1..=path.len()).rev() {
        let parent = tree.at(&path[..depth - 1]);
        for sibling in &parent.children[path[depth - 1]..] {
            if let Some(l) = run.leg_of(&sibling.action) {
                return Some(l);
            }
        }
    }
    None
}

/// The plan tree of a plan file, its actions read back as terms; a leaf is an L0
/// primitive when the domain's L0 theory says its action is one. Its primitives must be
/// the plan's, in order.
fn tree_of_file(
    t: &TreeFile,
    h: &Hierarchy,
    primitives: &[Term],
) -> Result<TreeNode, RequestError> {
    let mut leaves = Leaves {
        primitives,
        next: 0,
        text: String::new(),
    };
    let tree = node_of_file(t, h, &mut leaves);
    let ours = tree.leaves();
    if ours.len() != primitives.len() || ours.iter().zip(primitives).any(|(a, b)| *a != b) {
        return Err(RequestError::State(
            "the plan's tree does not hold its primitives as its leaves, in order".into(),
        ));
    }
    Ok(tree)
}

/// The plan's primitives, as the tree's leaves are read: a leaf written as the next
/// primitive is written is that primitive, not read again.
struct Leaves<'p> {
    primitives: &'p [Term],
    next: usize,
    text: String,
}

impl Leaves<'_> {
    /// The next primitive, if `written` is how it is written.
    fn next_if_written(&mut self, written: &str) -> Option<Term> {
        use std::fmt::Write;
        let p = self.primitives.get(self.next)?;
        self.text.clear();
        write!(self.text, "{p}").expect("a term is written to a string");
        (self.text == written).then(|| {
            self.next += 1;
            p.clone()
        })
    }
}

fn node_of_file(t: &TreeFile, h: &Hierarchy, leaves: &mut Leaves<'_>) -> TreeNode {
    let leaf = t.children.is_empty() && t.level == 0;
    // The root may be the goal as the user wrote it (`not F`, several literals): it is
    // shown, not planned with.
    let action = leaf
        .then(|| leaves.next_if_written(&t.action))
        .flatten()
        .unwrap_or_else(|| {
            ec_logic::ground::parse_ground_atom(&t.action).unwrap_or_else(|_| Term::sym(&t.action))
        });
    let children: Vec<TreeNode> = t
        .children
        .iter()
        .map(|c| node_of_file(c, h, leaves))
        .collect();
    let primitive = leaf && h.levels[0].theory.action_kind(&action) == Some(ActionKind::Primitive);
    TreeNode {
        action,
        level: t.level,
        children,
        subproblem: t.subproblem,
        primitive,
    }
}
