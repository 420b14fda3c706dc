//! The HiPAWO procedure (paper §5) and its baselines (§6), over a [`Hierarchy`] and a
//! [`WorldModel`].
//!
//! - **HiPAWO.** StateAbstractionChains: the robot's L0 state (node, heading) and the
//!   task fluents (`Found(cup)`, …) give each level's initial state (its node's space,
//!   room). UpdateDomainTheory: each (sub-)problem's theory gets the static facts of its
//!   level's world model, over the region the problem concerns. GenerateHighestAbsPlan:
//!   the AEC plans the goal at the highest level. ActionRefinement: every step of a plan
//!   at level k, in order, is refined at level k−1 by *decomposing the compound action of
//!   the same name* (a task of the sub-problem), from the state the previous steps left;
//!   down to L0, whose primitives are the plan. The robot's heading and the task fluents
//!   are threaded from one sub-plan to the next.
//! - **HP.** The same world abstraction and refinement order, but each refinement is a
//!   fresh search for the step's effects (abducing primitives only, iterative deepening),
//!   without the compound actions.
//! - **CA.** The compound actions, on the L0 world at once: one search with the L0
//!   theory over every node.
//! - **flat.** The AEC on the L0 primitives alone, over every node.
//!
//! The region of a refinement is the robot's current element (its children one level
//! down) plus, when the step names another element of its level (`GotoRoom(r1, r2)`), the
//! children of that element adjacent to the current one. World abstraction is what keeps
//! every sub-problem small.

use crate::goal::Goal;
use aec_planner::{Abduce, Config, Outcome, Plan, Planner};
use ec_logic::narrative;
use ec_logic::{GoalLiteral, NameKind, Problem, Sym, Term, Theory};

use jah_domain::distances::distances_from;
use jah_domain::{Hierarchy, LegTarget, Scope, WorldLevel, WorldModel, update_domain_theory};
use rustc_hash::FxHashMap;
use std::fmt;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The planners of the paper's experiments.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// World and operator abstraction (JAH).
    Hipawo,
    /// World abstraction only: each refinement a fresh search.
    Hp,
    /// Operator abstraction only: compound actions on the L0 world at once.
    Ca,
    /// Neither: the AEC on L0 primitives.
    Flat,
}

impl PlannerKind {
    /// The name `--planner` spells.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Hipawo => "hipawo",
            PlannerKind::Hp => "hp",
            PlannerKind::Ca => "ca",
            PlannerKind::Flat => "flat",
        }
    }

    /// The planner called `name`.
    pub fn from_name(name: &str) -> Option<PlannerKind> {
        [
            PlannerKind::Hipawo,
            PlannerKind::Hp,
            PlannerKind::Ca,
            PlannerKind::Flat,
        ]
        .into_iter()
        .find(|p| p.name() == name)
    }
}

/// Budgets of one planning request.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Iterative-deepening bound of every AEC call.
    pub max_depth: usize,
    /// Wall-clock budget of the whole request.
    pub timeout: Option<Duration>,
    /// Budget of resolution steps of the whole request (deterministic).
    pub max_steps: Option<u64>,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_depth: 64,
            timeout: None,
            max_steps: None,
        }
    }
}

/// How a request ended.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// A plan was found.
    Found,
    /// There is no plan: the search ended without one.
    NoPlan,
    /// A budget ran out.
    BudgetExhausted,
}

impl Status {
    /// As in the plan JSON: `found`, `no_plan`, `budget_exhausted`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Found => "found",
            Status::NoPlan => "no_plan",
            Status::BudgetExhausted => "budget_exhausted",
        }
    }
}

/// A node of the hierarchical plan.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    /// The action.
    pub action: Term,
    /// The level of the theory it belongs to (a step refined from level k is shown at k).
    pub level: usize,
    /// Its sub-actions, in order; empty for an L0 primitive.
    pub children: Vec<TreeNode>,
}

impl TreeNode {
    /// The tree, indented two spaces per level, one action per line, with its level.
    pub fn text(&self) -> String {
        let mut out = String::new();
        self.write(0, &mut out);
        out
    }

    fn write(&self, depth: usize, out: &mut String) {
        use std::fmt::Write;
        let _ = writeln!(
            out,
            "{:w$}{}  [L{}]",
            "",
            self.action,
            self.level,
            w = depth * 2
        );
        for c in &self.children {
            c.write(depth + 1, out);
        }
    }
}

/// Statistics of a request.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Wall-clock time, milliseconds.
    pub wall_ms: f64,
    /// Resolution steps of every AEC call: the deterministic measure of search work.
    pub expansions: u64,
    /// AEC calls made.
    pub subproblems: u64,
    /// Static facts generated by UpdateDomainTheory, over all calls: those stored up
    /// front, and the L0 ones produced on demand for the AEC calls that asked for them.
    pub facts: u64,
    /// Which budget ran out, if one did.
    pub budget: Option<String>,
}

/// The result of a request.
#[derive(Clone, Debug)]
pub struct PlanReport {
    /// How it ended.
    pub status: Status,
    /// The planner.
    pub planner: PlannerKind,
    /// The goal.
    pub goal: Goal,
    /// The L0 plan, in order (empty unless found).
    pub primitives: Vec<Term>,
    /// The hierarchical plan (when found).
    pub tree: Option<TreeNode>,
    /// Statistics.
    pub stats: RunStats,
    /// Why there is no plan, in words, when there is none.
    pub reason: Option<String>,
}

/// An error in the request itself (not a planning failure).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RequestError(pub String);

impl fmt::Display for RequestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RequestError {}

/// Plans `goal` in `model` with `planner`.
pub fn plan(
    hierarchy: &Hierarchy,
    model: &WorldModel,
    goal: &Goal,
    planner: PlannerKind,
    limits: &Limits,
) -> Result<PlanReport, RequestError> {
    let started = Instant::now();
    let level_of_goal = match planner {
        PlannerKind::Hipawo | PlannerKind::Hp => hierarchy.top(),
        PlannerKind::Ca | PlannerKind::Flat => 0,
    };
    let theory = &hierarchy.levels[level_of_goal].theory;
    let (name, arity) = goal.fluent.functor().expect("a goal is a fluent");
    if theory.kind_of(name, arity) != Some(NameKind::Fluent) {
        return Err(RequestError(format!(
            "goal `{}`: `{name}/{arity}` is not a fluent of level L{level_of_goal} of domain `{}` (goals it documents: {})",
            goal.text,
            hierarchy.name,
            if hierarchy.goals.is_empty() {
                "none".to_owned()
            } else {
                hierarchy.goals.join(", ")
            }
        )));
    }
    let mut run = Run {
        h: hierarchy,
        model,
        goal,
        planner,
        limits,
        deadline: limits.timeout.map(|t| started + t),
        stats: RunStats::default(),
        primitives: Vec::new(),
        node: model.start,
        heading: 0,
        task_fluents: Vec::new(),
        task_nodes: goal
            .objects
            .iter()
            .chain(&goal.nodes)
            .chain([&model.start])
            .copied()
            .collect(),
        potentials: FxHashMap::default(),
    };
    let result = match planner {
        PlannerKind::Hipawo | PlannerKind::Hp => run.hierarchical(),
        PlannerKind::Ca | PlannerKind::Flat => run.single_level(),
    };
    let mut stats = run.stats;
    stats.wall_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(match result {
        Ok(tree) => PlanReport {
            status: Status::Found,
            planner,
            goal: goal.clone(),
            primitives: run.primitives,
            tree: Some(tree),
            stats,
            reason: None,
        },
        Err(fail) => {
            if let Some(b) = &fail.budget {
                stats.budget = Some(b.clone());
            }
            PlanReport {
                status: fail.status,
                planner,
                goal: goal.clone(),
                primitives: Vec::new(),
                tree: None,
                stats,
                reason: Some(fail.reason),
            }
        }
    })
}

struct Fail {
    status: Status,
    budget: Option<String>,
    reason: String,
}

struct Run<'a> {
    h: &'a Hierarchy,
    model: &'a WorldModel,
    goal: &'a Goal,
    planner: PlannerKind,
    limits: &'a Limits,
    deadline: Option<Instant>,
    stats: RunStats,
    primitives: Vec<Term>,
    /// The robot's node and heading after the primitives so far.
    node: u32,
    heading: i64,
    /// Fluents other than the robot's pose that hold after the primitives so far.
    task_fluents: Vec<Term>,
    /// The L0 nodes the task is about: the goal's objects and nodes, the robot's start.
    task_nodes: Vec<u32>,
    potentials: FxHashMap<Vec<u32>, Arc<Vec<f64>>>,
}

impl Run<'_> {
    fn world_level(&self, level: usize) -> WorldLevel {
        self.h.levels[level].world
    }

    /// StateAbstractionChains: the state at `level`, from the L0 state.
    fn abstract_state(&self, level: usize) -> Vec<Term> {
        let t = &self.h.levels[level].theory;
        let m = self.model;
        let declared = |name: &str| t.kind_of(Sym::new(name), 1) == Some(NameKind::Fluent);
        let mut s = Vec::new();
        let node = self.node;
        if declared("AtNode") {
            s.push(Term::app(
                "AtNode",
                [m.levels[0].terms[node as usize].clone()],
            ));
        }
        if declared("Heading") {
            s.push(Term::app("Heading", [Term::Int(self.heading)]));
        }
        if declared("AtSpace") {
            s.push(Term::app(
                "AtSpace",
                [m.levels[1].terms[m.element_of(1, node) as usize].clone()],
            ));
        }
        if declared("AtRoom") {
            s.push(Term::app(
                "AtRoom",
                [m.levels[2].terms[m.element_of(2, node) as usize].clone()],
            ));
        }
        if declared("AtFloor") {
            s.push(Term::app(
                "AtFloor",
                [m.levels[3].terms[m.element_of(3, node) as usize].clone()],
            ));
        }
        if self.world_level(level) == WorldLevel::Nodes && declared("At") {
            s.push(Term::app("At", [m.levels[0].terms[node as usize].clone()]));
        }
        for f in &self.task_fluents {
            if let Some((n, a)) = f.functor()
                && t.kind_of(n, a) == Some(NameKind::Fluent)
            {
                s.push(f.clone());
            }
        }
        s
    }

    /// The elements of `level` the task is about: the goal's objects, nodes and spaces,
    /// and the robot's start.
    fn task_elements(&self, level: usize) -> Vec<u32> {
        let m = self.model;
        let w = self.world_level(level).index();
        let mut out: Vec<u32> = Vec::new();
        for &n in &self.task_nodes {
            out.push(m.element_of(w, n));
        }
        for &s in &self.goal.spaces {
            for &n in &m.levels[1].members[s as usize] {
                out.push(m.element_of(w, n));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Where the robot comes from on its way to each site of the task, at `level`: the
    /// sites in the order the goal names them, from the robot's node, then home.
    fn site_sources(&self, level: usize) -> Vec<(u32, u32)> {
        let w = self.world_level(level).index();
        let mut out = Vec::new();
        let mut from = self.node;
        for &s in self.goal.sites.iter().chain([&self.model.start]) {
            let e = self.model.element_of(w, s);
            if !out.iter().any(|&(t, _)| t == e) {
                out.push((e, from));
            }
            from = s;
        }
        out
    }

    fn scope(
        &self,
        level: usize,
        elements: Vec<u32>,
        targets: Vec<u32>,
        leg: Option<Arc<Vec<f64>>>,
    ) -> Scope {
        Scope {
            deadline: self.deadline,
            sources: Vec::new(),
            level: self.world_level(level),
            elements,
            node: self.node,
            heading: self.heading,
            leg,
            targets,
            goal_nodes: self.goal.nodes.clone(),
            goal_spaces: self.goal.spaces.clone(),
            task_nodes: self.task_nodes.clone(),
            object: Sym::new(&self.h.roles.object),
        }
    }

    fn config(&self, abduce: Abduce) -> Result<Config, Fail> {
        let timeout = match self.deadline {
            Some(d) => {
                let now = Instant::now();
                if now >= d {
                    return Err(budget_fail("time"));
                }
                Some(d - now)
            }
            None => None,
        };
        let max_steps = match self.limits.max_steps {
            Some(max) if self.stats.expansions >= max => return Err(budget_fail("steps")),
            Some(max) => Some(max - self.stats.expansions),
            None => None,
        };
        Ok(Config {
            max_depth: self.limits.max_depth,
            timeout,
            max_steps,
            abduce,
            ..Config::default()
        })
    }

    /// One AEC call.
    fn solve(
        &mut self,
        theory: &Theory,
        problem: &Problem,
        abduce: Abduce,
        what: &str,
    ) -> Result<Plan, Fail> {
        let config = self.config(abduce)?;
        let (outcome, stats) = Planner::new(theory, config).plan(problem);
        self.stats.subproblems += 1;
        self.stats.expansions += stats.resolution_steps;
        // The L0 facts the call asked for, produced on demand.
        self.stats.facts += theory.statics.produced_on_demand() as u64;
        match outcome {
            Outcome::Found(plan) => Ok(plan),
            Outcome::NoPlan => Err(Fail {
                status: Status::NoPlan,
                budget: None,
                reason: format!("no plan for {what}"),
            }),
            Outcome::BudgetExhausted(b) => {
                let name = format!("{b:?}").to_lowercase();
                Err(Fail {
                    status: Status::BudgetExhausted,
                    reason: format!("the {name} budget ran out on {what}"),
                    budget: Some(name),
                })
            }
        }
    }

    fn theory_for(&mut self, level: usize, scope: &Scope) -> Result<Theory, Fail> {
        let (theory, generated) =
            update_domain_theory(&self.h.levels[level].theory, self.model, scope)
                .ok_or_else(|| budget_fail("time"))?;
        self.stats.facts += generated.facts as u64;
        Ok(theory)
    }

    /// Distance from every node to the end of a leg.
    fn potential(&mut self, target: &[u32]) -> Arc<Vec<f64>> {
        if let Some(p) = self.potentials.get(target) {
            return p.clone();
        }
        let p = distances_from(self.model, target);
        self.potentials.insert(target.to_vec(), p.clone());
        p
    }

    /// The L0 nodes a step's leg ends at, by the domain's leg rules.
    fn leg_of(&self, step: &Term) -> Option<Vec<u32>> {
        let (name, _) = step.functor()?;
        let rule = self.h.legs.iter().find(|r| r.action == name.as_str())?;
        let m = self.model;
        let arg = |i: usize| {
            step.args()
                .get(i)
                .and_then(Term::as_sym)
                .map(|s| s.as_str())
        };
        match rule.target {
            LegTarget::Home => Some(vec![m.start]),
            LegTarget::Object(i) => arg(i).and_then(|o| m.objects.get(o)).map(|&n| vec![n]),
            LegTarget::Node(i) => arg(i).and_then(|n| m.levels[0].find(n)).map(|n| vec![n]),
            LegTarget::Space(i) => arg(i)
                .and_then(|s| m.levels[1].find(s))
                .map(|s| m.levels[1].members[s as usize].to_vec()),
        }
    }

    /// HiPAWO and HP: plan at the highest level, refine every step down to L0.
    fn hierarchical(&mut self) -> Result<TreeNode, Fail> {
        let top = self.h.top();
        let all: Vec<u32> =
            (0..self.model.levels[self.world_level(top).index()].len() as u32).collect();
        let targets = self.task_elements(top);
        let mut scope = self.scope(top, all, targets, None);
        scope.sources = self.site_sources(top);
        let theory = self.theory_for(top, &scope)?;
        let problem = Problem {
            initially: self.abstract_state(top),
            goal: vec![GoalLiteral {
                fluent: self.goal.fluent.clone(),
                positive: true,
            }],
            tasks: Vec::new(),
        };
        let abduce = abduction(&theory, &self.goal.fluent, self.planner);
        let what = format!("`{}` at level L{top}", self.goal.text);
        let plan = self.solve(&theory, &problem, abduce, &what)?;
        if top == 0 {
            // One level only: the plan is already executable.
            self.advance(&plan);
        }
        let mut roots = self.build(&plan, top, &theory, None)?;
        Ok(if roots.len() == 1 {
            roots.pop().expect("one root")
        } else {
            TreeNode {
                action: self.goal.fluent.clone(),
                level: top,
                children: roots,
            }
        })
    }

    /// The tree of a plan at `level`, refining its primitives in order (each at the
    /// level below, or emitted when `level` is 0).
    fn build(
        &mut self,
        plan: &Plan,
        level: usize,
        theory: &Theory,
        parent_leg: Option<Vec<u32>>,
    ) -> Result<Vec<TreeNode>, Fail> {
        let order = plan.order.clone();
        let mut legs: Vec<Option<Vec<u32>>> = vec![None; order.len()];
        let mut next: Option<Vec<u32>> = parent_leg;
        for (i, &e) in order.iter().enumerate().rev() {
            if let Some(l) = self.leg_of(&plan.events[e].action) {
                next = Some(l);
            }
            legs[i] = next.clone();
        }
        let mut refined: FxHashMap<usize, TreeNode> = FxHashMap::default();
        if level == 0 {
            for &e in &order {
                let a = plan.events[e].action.clone();
                refined.insert(
                    e,
                    TreeNode {
                        action: a,
                        level: 0,
                        children: Vec::new(),
                    },
                );
            }
        } else {
            for (i, &e) in order.iter().enumerate() {
                let step = plan.events[e].action.clone();
                let node = self.refine(&step, level, theory, legs[i].clone())?;
                refined.insert(e, node);
            }
        }
        let kids = children_index(plan);
        let mut out = Vec::new();
        for r in plan.roots() {
            out.push(tree_of(plan, &kids, r, level, &mut refined));
        }
        Ok(out)
    }

    /// ActionRefinement of `step`, a primitive of `level`, at `level - 1`.
    fn refine(
        &mut self,
        step: &Term,
        level: usize,
        theory: &Theory,
        leg: Option<Vec<u32>>,
    ) -> Result<TreeNode, Fail> {
        let lower = level - 1;
        let m = self.model;
        let w_up = self.world_level(level).index();
        let w_low = self.world_level(lower).index();
        let up = &m.levels[w_up];
        let here = m.element_of(w_up, self.node);
        // The region: the current element's children, and the children of another
        // element the step names that touch them.
        let mut elements: Vec<u32> = up.children[here as usize].to_vec();
        let low = &m.levels[w_low];
        let mut entries = Vec::new();
        for a in step.args() {
            let Some(name) = a.as_sym() else { continue };
            let Some(e) = up.find_sym(name) else {
                continue;
            };
            if e == here {
                continue;
            }
            for &c in &up.children[e as usize] {
                if low.neighbours[c as usize]
                    .iter()
                    .any(|&n| low.parent[n as usize] == here)
                {
                    entries.push(c);
                }
            }
        }
        elements.extend(&entries);
        elements.sort_unstable();
        elements.dedup();
        let mut targets = entries;
        for t in self.task_elements(lower) {
            if elements.binary_search(&t).is_ok() {
                targets.push(t);
            }
        }
        targets.sort_unstable();
        targets.dedup();
        let leg_potential = leg.as_ref().map(|l| self.potential(l));
        let scope = self.scope(lower, elements, targets, leg_potential);
        let sub_theory = self.theory_for(lower, &scope)?;
        let initially = self.abstract_state(lower);
        let what = format!("`{step}` at level L{lower}");
        let (problem, abduce) = if self.planner == PlannerKind::Hipawo {
            (
                Problem {
                    initially: initially.clone(),
                    goal: Vec::new(),
                    tasks: vec![step.clone()],
                },
                Abduce::Compounds,
            )
        } else {
            // HP: a fresh search for what the step achieves, as fluents of the lower level.
            let state = narrative::State::new(self.abstract_state(level));
            let goal: Vec<GoalLiteral> = match narrative::effects(theory, &state, step) {
                Ok(Some(fx)) => fx
                    .initiated
                    .into_iter()
                    .filter(|f| {
                        f.functor().is_some_and(|(n, a)| {
                            sub_theory.kind_of(n, a) == Some(NameKind::Fluent)
                        })
                    })
                    .map(|fluent| GoalLiteral {
                        fluent,
                        positive: true,
                    })
                    .collect(),
                _ => Vec::new(),
            };
            (
                Problem {
                    initially: initially.clone(),
                    goal,
                    tasks: Vec::new(),
                },
                Abduce::Primitives,
            )
        };
        let plan = self.solve(&sub_theory, &problem, abduce, &what)?;
        if lower == 0 {
            self.advance(&plan);
        }
        let mut children = self.build(&plan, lower, &sub_theory, leg)?;
        // HiPAWO's sub-plan has one root, the step's own decomposition: show its
        // sub-actions under the step.
        if self.planner == PlannerKind::Hipawo && children.len() == 1 && children[0].action == *step
        {
            children = std::mem::take(&mut children[0].children);
        }
        Ok(TreeNode {
            action: step.clone(),
            level,
            children,
        })
    }

    /// Executes an L0 sub-plan: its primitives join the plan, and the robot's state
    /// becomes the replayed final state.
    fn advance(&mut self, plan: &Plan) {
        // The planner replayed the sub-plan before returning it: its final state is the
        // robot's state now.
        self.primitives.extend(plan.primitives());
        let mut task = Vec::new();
        let mut end = plan.final_state.clone();
        end.sort_by_cached_key(|t| t.to_string());
        for f in end {
            match f.functor().map(|(s, _)| s.as_str()) {
                Some("AtNode") => {
                    if let Some(n) = f.args()[0]
                        .as_sym()
                        .and_then(|s| self.model.levels[0].find_sym(s))
                    {
                        self.node = n;
                    }
                }
                Some("Heading") => {
                    if let Some(h) = f.args()[0].as_int() {
                        self.heading = h;
                    }
                }
                Some(name) if self.h.roles.is_pose(name) => {}
                _ => task.push(f),
            }
        }
        self.task_fluents = task;
    }

    /// CA and flat: one search on the L0 world.
    fn single_level(&mut self) -> Result<TreeNode, Fail> {
        let all: Vec<u32> = (0..self.model.node_count() as u32).collect();
        let targets = self.task_elements(0);
        let leg = None;
        let mut scope = self.scope(0, all, targets, leg);
        scope.sources = self.site_sources(0);
        let theory = self.theory_for(0, &scope)?;
        let initially = self.abstract_state(0);
        let problem = Problem {
            initially: initially.clone(),
            goal: vec![GoalLiteral {
                fluent: self.goal.fluent.clone(),
                positive: true,
            }],
            tasks: Vec::new(),
        };
        let abduce = abduction(&theory, &self.goal.fluent, self.planner);
        let what = format!("`{}` on the L0 world", self.goal.text);
        let result = self.solve(&theory, &problem, abduce, &what);
        let plan = match result {
            Ok(plan) => plan,
            Err(fail) => {
                drop_in_background(theory);
                return Err(fail);
            }
        };
        self.advance(&plan);
        let mut roots = self.build(&plan, 0, &theory, None)?;
        drop_in_background(theory);
        Ok(if roots.len() == 1 {
            roots.pop().expect("one root")
        } else {
            TreeNode {
                action: self.goal.fluent.clone(),
                level: 0,
                children: roots,
            }
        })
    }
}

/// Frees a theory of the whole L0 world (hundreds of thousands of facts, tens of
/// milliseconds to free) on another thread, so that the answer, and a budget's end, do
/// not wait for it.
fn drop_in_background(theory: Theory) {
    if theory.statics.len() > 50_000 {
        jah_domain::vocabulary::free_later(theory);
    }
}

/// What a planner abduces for the goal: HiPAWO and CA compound actions only (every
/// primitive then comes from a decomposition, and a failure is a proof), unless no
/// compound action establishes the goal (`Found(cup)` in fetch-report, whose root is
/// `FindObjandReport`) — then primitives too; HP and flat primitives only.
fn abduction(theory: &Theory, goal: &Term, planner: PlannerKind) -> Abduce {
    let compound_root = theory.initiators_of(goal).iter().any(|&ax| {
        theory.action_kind(&theory.effects[ax].action) == Some(ec_logic::ActionKind::Compound)
    });
    match planner {
        PlannerKind::Hipawo | PlannerKind::Ca if compound_root => Abduce::Compounds,
        PlannerKind::Hipawo | PlannerKind::Ca => Abduce::Any,
        PlannerKind::Hp | PlannerKind::Flat => Abduce::Primitives,
    }
}

fn budget_fail(name: &str) -> Fail {
    Fail {
        status: Status::BudgetExhausted,
        budget: Some(name.to_owned()),
        reason: format!("the {name} budget ran out"),
    }
}

/// Each event's sub-events in execution order.
fn children_index(plan: &Plan) -> Vec<Vec<usize>> {
    let mut kids: Vec<Vec<usize>> = vec![Vec::new(); plan.events.len()];
    for (i, ev) in plan.events.iter().enumerate() {
        if let Some(p) = ev.parent {
            kids[p as usize].push(i);
        }
    }
    for k in &mut kids {
        k.sort_by_key(|&i| (plan.time_rank[plan.events[i].start.0 as usize], i));
    }
    kids
}

/// The tree of event `e`. A recursive decomposition is shown flat: when a compound
/// action's last sub-action is the same action again (`TravelTo(n8)` → `GoToNode(n6,
/// n7)`, `TravelTo(n8)`), that sub-action's children take its place, so a route of many
/// steps is one list, not a nest as deep as the route is long.
fn tree_of(
    plan: &Plan,
    kids: &[Vec<usize>],
    e: usize,
    level: usize,
    refined: &mut FxHashMap<usize, TreeNode>,
) -> TreeNode {
    if let Some(t) = refined.remove(&e) {
        return t;
    }
    let action = plan.events[e].action.clone();
    let mut children: Vec<TreeNode> = kids[e]
        .iter()
        .map(|&c| tree_of(plan, kids, c, level, refined))
        .collect();
    if children
        .last()
        .is_some_and(|c| c.action == action && c.level == level)
    {
        let last = children.pop().expect("a last child");
        children.extend(last.children);
    }
    TreeNode {
        action,
        level,
        children,
    }
}
