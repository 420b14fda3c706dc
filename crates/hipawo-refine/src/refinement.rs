//! GenerateHighestAbsPlan and ActionRefinement, with backtracking to the level above.
//!
//! The goal is planned at the highest level; each step of that plan, in order, is refined
//! one level down from the state the steps before it left, down to L0. When a step cannot
//! be refined (its sub-problem has no plan, or none whose own steps can be refined), the
//! plan it belongs to is given up and its level's search is asked for its next plan — the
//! plans already tried refused — and so up to the highest level.
//!
//! A goal of several literals is first served one literal after another, in the orders
//! the world's distances make shortest ([`crate::ordering`]): the literals served so far
//! must still hold when the next is planned. When no such order works out, all literals
//! are planned at once, in whatever order the search finds.
//!
//! What `no_plan` proves (besides a goal that asks for a fluent and its negation, answered
//! before any search: [`Goal::contradiction`]): either relaxed reachability
//! ([`aec_planner::reachability`]) shows that no sequence of the goal level's actions can
//! reach the goal from the robot's state, or the goal level's search ended with every alternative exhausted, every plan it gave
//! having failed to refine with every sub-problem's search exhausted as well. A step is
//! refined from the state the steps before it left: which of their refinements was
//! chosen is not revisited for a later step's sake (the robot's element, and so the
//! sub-problem's region and task, are the same whichever was chosen). Anything else —
//! a budget, a search whose iterative deepening was cut at its depth bound — is
//! `budget_exhausted`.

use crate::goal::Goal;
use crate::ordering::{ORDERS_TRIED, literal_orders};
use crate::procedure::{Fail, PlannerKind, Run, Solution, abduction_modes};
use crate::state::TaskState;
use crate::tree::{TreeNode, tree_of_plan};
use aec_planner::{Abduce, Effort, Plan, Reachability, relaxed_reachability};
use ec_logic::narrative;
use ec_logic::{GoalLiteral, NameKind, Problem, Term, Theory};
use rustc_hash::{FxHashMap, FxHashSet};

/// Work allowed to relaxed reachability before it gives up (candidate fluents and static
/// proof steps): when a search has failed, and up front for a goal of several literals
/// (before any order of them is tried; kept small, as a plan is the likelier answer).
const REACHABILITY_WORK: u64 = 2_000_000;
const REACHABILITY_WORK_UP_FRONT: u64 = 100_000;

/// The search of one level for a goal, asked for one plan after another.
struct LevelSearch {
    level: usize,
    /// The robot's node when the search starts.
    robot_node: u32,
    theory: Theory,
    problem: Problem,
    modes: Vec<Abduce>,
    mode: usize,
    tried: FxHashSet<Vec<Term>>,
    what: String,
    /// Whether an end of this search is an answer about the whole task (the goal's search
    /// from the start), so that relaxed reachability may prove it.
    proves: bool,
    /// Whether every mode that ended so far ended with its search space exhausted.
    exhausted: bool,
    /// Whether relaxed reachability was asked about this search's goal (its answer does
    /// not change from one mode to the next).
    reachability_asked: bool,
    /// The last failure of a mode.
    last: Option<Fail>,
}

impl Drop for LevelSearch {
    fn drop(&mut self) {
        drop_in_background(std::mem::take(&mut self.theory));
    }
}

/// A plan of some level refined down to L0.
struct Refined {
    trees: Vec<TreeNode>,
    primitives: Vec<Term>,
    end: TaskState,
}

impl Run<'_> {
    /// HiPAWO and HP: plan at the highest level, refine every step down to L0.
    pub(crate) fn hierarchical(&mut self, start: &TaskState) -> Result<Solution, Fail> {
        let top = self.h.top();
        self.serve(start, top, &mut |run, plan, theory, state| {
            run.refine_plan(plan, top, theory, None, state)
                .map(|r| (r.trees, r.primitives, r.end))
        })
    }

    /// CA and flat: one search on the L0 world, its first plan the answer.
    pub(crate) fn single_level(&mut self, start: &TaskState) -> Result<Solution, Fail> {
        let h = self.h;
        let model = self.model;
        self.serve(start, 0, &mut |_, plan, _, state| {
            let end = TaskState::after(
                state,
                &plan.final_state,
                &h.roles,
                model,
                &h.levels[0].theory,
            );
            let leaves = plan
                .order
                .iter()
                .map(|&e| (e, TreeNode::primitive(plan.events[e].action.clone())))
                .collect();
            Ok((tree_of_plan(plan, 0, leaves), plan.primitives(), end))
        })
    }

    /// The goal served at `level`: literal by literal in the best few orders, then all at
    /// once; each plan the level's search gives passed to `refine`, which turns it into
    /// trees, primitives and an end state, or fails (the search then gives its next plan).
    fn serve(
        &mut self,
        start: &TaskState,
        level: usize,
        refine: &mut RefineFn<'_>,
    ) -> Result<Solution, Fail> {
        let goal = self.goal;
        let literals = goal.literals.len();
        let orders = if literals >= 2 {
            literal_orders(self.model, goal, start.node, ORDERS_TRIED)
        } else {
            Vec::new()
        };
        if !orders.is_empty() {
            // A proof that the literals together cannot be reached, before any order is
            // tried.
            let all: Vec<usize> = (0..literals).collect();
            let search = self.level_search(level, &all, start, true)?;
            if search.level > 0
                && let Some(f) = self.unreachable(&search, REACHABILITY_WORK_UP_FRONT)
            {
                return Err(f);
            }
        }
        for (i, order) in orders.iter().enumerate() {
            self.sites = order.iter().flat_map(|&l| goal.sites[l].clone()).collect();
            // Each order gets a share of the time left, so that planning the literals
            // together keeps one too.
            let deadline = self.deadline;
            if let Some(d) = deadline {
                let left = d.saturating_duration_since(std::time::Instant::now());
                let share = left / (orders.len() - i + 1) as u32;
                self.deadline = Some(std::time::Instant::now() + share);
            }
            let tried = self.one_after_another(order, start, level, refine);
            self.deadline = deadline;
            match tried {
                Ok(s) => return Ok(s),
                Err(f) if f.stop && f.budget.as_deref() != Some("time") => return Err(f),
                Err(f) if f.stop && deadline.is_none_or(|d| std::time::Instant::now() >= d) => {
                    return Err(f);
                }
                Err(_) => {}
            }
        }
        if let Some(best) = orders.first() {
            self.sites = best.iter().flat_map(|&l| goal.sites[l].clone()).collect();
        }
        let all: Vec<usize> = orders
            .first()
            .cloned()
            .unwrap_or_else(|| (0..literals).collect());
        self.all_at_once(&all, start, level, refine)
    }

    /// The literals in `order` served one after another: each search plans the literals
    /// so far from the state the last one left.
    fn one_after_another(
        &mut self,
        order: &[usize],
        start: &TaskState,
        level: usize,
        refine: &mut RefineFn<'_>,
    ) -> Result<Solution, Fail> {
        let mut state = start.clone();
        let (mut trees, mut primitives) = (Vec::new(), Vec::new());
        for j in 0..order.len() {
            let literals: Vec<usize> = order[..=j].to_vec();
            let mut search = self.level_search(level, &literals, &state, false)?;
            loop {
                let Some(plan) = self.next_plan(&mut search)? else {
                    let mut f = search.last.take().unwrap_or_else(|| Fail {
                        proved: false,
                        stop: false,
                        budget: None,
                        reason: String::new(),
                    });
                    f.proved = false;
                    return Err(f);
                };
                match refine(self, &plan, &search.theory, &state) {
                    Ok((t, p, end)) => {
                        trees.extend(t);
                        primitives.extend(p);
                        state = end;
                        break;
                    }
                    Err(f) if f.stop => return Err(f),
                    Err(_) => self.stats.backtracks += 1,
                }
            }
        }
        Ok(self.solution(trees, primitives, state, level))
    }

    /// The literals planned together; the search's end here is the request's answer.
    fn all_at_once(
        &mut self,
        order: &[usize],
        start: &TaskState,
        level: usize,
        refine: &mut RefineFn<'_>,
    ) -> Result<Solution, Fail> {
        let mut search = self.level_search(level, order, start, true)?;
        let mut refinements_proved = true;
        let mut last_refinement: Option<Fail> = None;
        loop {
            let Some(plan) = self.next_plan(&mut search)? else {
                let proved = search.exhausted && refinements_proved;
                let reason = match (&last_refinement, &search.last) {
                    (Some(r), _) => format!(
                        "{} gave no plan whose steps could all be refined; the last failed: {}",
                        search.what, r.reason
                    ),
                    (None, Some(s)) => s.reason.clone(),
                    (None, None) => format!("no plan for {}", search.what),
                };
                let budget = last_refinement
                    .as_ref()
                    .and_then(|r| r.budget.clone())
                    .or_else(|| search.last.as_ref().and_then(|s| s.budget.clone()));
                return Err(Fail {
                    proved,
                    stop: false,
                    budget: if proved { None } else { budget },
                    reason,
                });
            };
            match refine(self, &plan, &search.theory, start) {
                Ok((t, p, end)) => return Ok(self.solution(t, p, end, level)),
                Err(f) if f.stop => return Err(f),
                Err(f) => {
                    self.stats.backtracks += 1;
                    refinements_proved &= f.proved;
                    last_refinement = Some(f);
                }
            }
        }
    }

    fn solution(
        &self,
        mut trees: Vec<TreeNode>,
        primitives: Vec<Term>,
        end: TaskState,
        level: usize,
    ) -> Solution {
        let tree = if trees.len() == 1 {
            trees.pop().expect("one root")
        } else {
            TreeNode::new(goal_term(self.goal), level, trees)
        };
        Solution {
            tree,
            primitives,
            end,
        }
    }

    /// The search of `level` for the goal's literals `literals`, from `state`.
    fn level_search(
        &mut self,
        level: usize,
        literals: &[usize],
        state: &TaskState,
        proves: bool,
    ) -> Result<LevelSearch, Fail> {
        let n = self.model.levels[self.world_level(level).index()].len() as u32;
        let all: Vec<u32> = (0..n).collect();
        let targets = self.task_elements(level);
        let mut scope = self.scope(level, all, targets, None, state);
        scope.sources = self.site_sources(level, state.node);
        let goal: Vec<GoalLiteral> = literals
            .iter()
            .map(|&i| self.goal.literals[i].clone())
            .collect();
        let text: Vec<&str> = literals
            .iter()
            .map(|&i| self.goal.literal_texts[i].as_str())
            .collect();
        let what = if level == 0 && self.h.top() != 0 || self.planner_is_single_level() {
            format!("`{}` on the L0 world", text.join(", "))
        } else {
            format!("`{}` at level L{level}", text.join(", "))
        };
        let theory = self.theory_for(level, &scope, &what)?;
        let sub_goal = Goal {
            literals: goal.clone(),
            ..self.goal.clone()
        };
        Ok(LevelSearch {
            level,
            robot_node: state.node,
            modes: abduction_modes(&theory, &sub_goal, self.planner),
            problem: Problem {
                initially: self.abstract_state(level, state),
                goal,
                tasks: Vec::new(),
            },
            theory,
            mode: 0,
            tried: FxHashSet::default(),
            what,
            proves,
            exhausted: true,
            reachability_asked: false,
            last: None,
        })
    }

    fn planner_is_single_level(&self) -> bool {
        matches!(self.planner, PlannerKind::Ca | PlannerKind::Flat)
    }

    /// The search's next plan, or `None` when it has none left (its modes all tried).
    fn next_plan(&mut self, s: &mut LevelSearch) -> Result<Option<Plan>, Fail> {
        while s.mode < s.modes.len() {
            let mode = s.modes[s.mode];
            // Before a search that may not end, a proof that it cannot succeed: above L0
            // (where the analysis is cheap), or at L0 once a search has failed.
            if mode != Abduce::Compounds
                && (s.level > 0 || s.mode > 0)
                && let Some(f) = self.unreachable_once(s)
            {
                return Err(f);
            }
            // Compound actions alone: one abduced per goal literal (a compound action
            // that could establish its own guard would otherwise go on forever).
            let depth = if mode == Abduce::Compounds {
                s.problem.goal.len()
            } else {
                usize::MAX
            };
            match self.solve(
                &s.theory,
                &s.problem,
                (mode, depth),
                (s.level, &s.what),
                &s.tried,
            ) {
                Ok(plan) => {
                    s.tried.insert(plan.primitives());
                    return Ok(Some(plan));
                }
                Err(f) if f.stop => return Err(f),
                Err(f) => {
                    s.exhausted &= f.proved;
                    s.last = Some(f);
                    s.mode += 1;
                }
            }
        }
        // Every mode ran out of a budget (the depth or events bound) without the proof
        // asked for: one now answers `no_plan` where the budget alone would answer
        // `budget_exhausted`.
        if !s.exhausted
            && let Some(f) = self.unreachable_once(s)
        {
            return Err(f);
        }
        Ok(None)
    }

    /// [`Run::unreachable`] for `s`'s goal, when `s` ends in an answer about the whole
    /// task, no plan of it has been returned yet, and the analysis was not asked before.
    fn unreachable_once(&mut self, s: &mut LevelSearch) -> Option<Fail> {
        if !s.proves || !s.tried.is_empty() || s.reachability_asked {
            return None;
        }
        s.reachability_asked = true;
        self.unreachable(s, REACHABILITY_WORK)
    }

    /// A proof that `s`'s goal is unreachable, when relaxed reachability finds one within
    /// `work`.
    fn unreachable(&mut self, s: &LevelSearch, work: u64) -> Option<Fail> {
        let effort = Effort {
            work,
            deadline: self.deadline,
        };
        match relaxed_reachability(&s.theory, &s.problem.initially, &s.problem.goal, effort) {
            Reachability::Unreachable(lit) => Some(Fail {
                proved: true,
                stop: false,
                budget: None,
                reason: format!(
                    "no sequence of level L{}'s primitive actions makes `{}{}` hold from the robot's state, even ignoring what actions undo (relaxed reachability){}",
                    s.level,
                    if lit.positive { "" } else { "not " },
                    crate::goal::written(&lit.fluent),
                    self.stranded_robot(s.robot_node)
                ),
            }),
            Reachability::Unknown => None,
        }
    }

    /// What an answer that nothing reaches the goal adds when the robot's node has no
    /// edge: a change set closed it, or it stands apart from the rest of the graph.
    fn stranded_robot(&self, node: u32) -> String {
        if self.model.edges[node as usize].is_empty() {
            format!(
                "; the robot's node `{}` has no edge to another node (a closed node keeps none)",
                self.model.levels[0].names[node as usize]
            )
        } else {
            String::new()
        }
    }

    /// The tree of a plan at `level`, each of its primitives refined in order (at the
    /// level below, or emitted when `level` is 0), from `state`.
    fn refine_plan(
        &mut self,
        plan: &Plan,
        level: usize,
        theory: &Theory,
        parent_leg: Option<Vec<u32>>,
        state: &TaskState,
    ) -> Result<Refined, Fail> {
        if level == 0 {
            let end = TaskState::after(
                state,
                &plan.final_state,
                &self.h.roles,
                self.model,
                &self.h.levels[0].theory,
            );
            let leaves = plan
                .order
                .iter()
                .map(|&e| (e, TreeNode::primitive(plan.events[e].action.clone())))
                .collect();
            return Ok(Refined {
                trees: tree_of_plan(plan, 0, leaves),
                primitives: plan.primitives(),
                end,
            });
        }
        let order = &plan.order;
        let mut legs: Vec<Option<Vec<u32>>> = vec![None; order.len()];
        let mut next = parent_leg;
        for (i, &e) in order.iter().enumerate().rev() {
            if let Some(l) = self.leg_of(&plan.events[e].action) {
                next = Some(l);
            }
            legs[i] = next.clone();
        }
        let mut state = state.clone();
        let mut primitives = Vec::new();
        let mut refined: FxHashMap<usize, TreeNode> = FxHashMap::default();
        for (i, &e) in order.iter().enumerate() {
            let step = plan.events[e].action.clone();
            let (node, p, end) = self.refine_step(&step, level, theory, legs[i].clone(), &state)?;
            primitives.extend(p);
            state = end;
            refined.insert(e, node);
        }
        Ok(Refined {
            trees: tree_of_plan(plan, level, refined),
            primitives,
            end: state,
        })
    }

    /// ActionRefinement of `step`, a primitive of `level`, at `level - 1`, from `state`:
    /// its node of the tree, its primitives, the state they leave.
    pub(crate) fn refine_step(
        &mut self,
        step: &Term,
        level: usize,
        theory: &Theory,
        leg: Option<Vec<u32>>,
        state: &TaskState,
    ) -> Result<(TreeNode, Vec<Term>, TaskState), Fail> {
        let lower = level - 1;
        let (elements, entries) = self.region(step, level, state.node);
        let mut targets = entries;
        for t in self.task_elements(lower) {
            if elements.binary_search(&t).is_ok() {
                targets.push(t);
            }
        }
        targets.sort_unstable();
        targets.dedup();
        let leg_potential = leg.as_ref().map(|l| self.potential(l));
        let scope = self.scope(lower, elements, targets, leg_potential, state);
        let what = format!("`{step}` at level L{lower}");
        let sub_theory = self.theory_for(lower, &scope, &what)?;
        let initially = self.abstract_state(lower, state);
        let upper_state = self.abstract_state(level, state);
        let (problem, abduce) = if self.planner == PlannerKind::Hipawo {
            (
                Problem {
                    initially,
                    goal: Vec::new(),
                    tasks: vec![step.clone()],
                },
                Abduce::Compounds,
            )
        } else {
            // HP: a fresh search for what the step achieves, as fluents of the lower level.
            let state = narrative::State::new(upper_state.clone());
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
                    initially,
                    goal,
                    tasks: Vec::new(),
                },
                Abduce::Primitives,
            )
        };
        let mut tried: FxHashSet<Vec<Term>> = FxHashSet::default();
        let mut proved = true;
        let mut last: Option<Fail> = None;
        loop {
            let id = self.stats.subproblems as u32;
            let plan = match self.solve(
                &sub_theory,
                &problem,
                (abduce, usize::MAX),
                (lower, &what),
                &tried,
            ) {
                Ok(p) => p,
                Err(mut f) => {
                    if let Some(l) = last.filter(|_| !f.stop) {
                        f.reason = format!(
                            "{what} has no plan whose steps can all be refined; the last failed: {}",
                            l.reason
                        );
                    }
                    f.proved &= proved;
                    return Err(f);
                }
            };
            tried.insert(plan.primitives());
            let refined = match self.refine_plan(&plan, lower, &sub_theory, leg.clone(), state) {
                Ok(r) => r,
                Err(f) if f.stop => return Err(f),
                Err(f) => {
                    self.stats.backtracks += 1;
                    proved &= f.proved;
                    last = Some(f);
                    continue;
                }
            };
            let mut children = refined.trees;
            // HiPAWO's sub-plan has one root, the step's own decomposition: show its
            // sub-actions under the step.
            if self.planner == PlannerKind::Hipawo
                && children.len() == 1
                && children[0].action == *step
                && children[0].subproblem.is_none()
            {
                children = std::mem::take(&mut children[0].children);
            }
            let mut end = refined.end;
            if self.upper_only {
                self.apply_upper_effects(theory, step, &upper_state, &mut end);
            }
            let node = TreeNode {
                subproblem: Some(id),
                ..TreeNode::new(step.clone(), level, children)
            };
            return Ok((node, refined.primitives, end));
        }
    }

    /// The effects of `step` on the fluents L0 does not declare: those kept only at the
    /// levels above, which the refinement below cannot have changed.
    fn apply_upper_effects(
        &self,
        theory: &Theory,
        step: &Term,
        upper_state: &[Term],
        end: &mut TaskState,
    ) {
        let l0 = &self.h.levels[0].theory;
        let upper_only = |f: &Term| {
            f.functor().is_some_and(|(n, a)| {
                l0.kind_of(n, a) != Some(NameKind::Fluent) && !self.h.roles.is_pose(n.as_str())
            })
        };
        let state = narrative::State::new(upper_state.to_vec());
        if let Ok(Some(fx)) = narrative::effects(theory, &state, step) {
            end.fluents
                .retain(|f| !(upper_only(f) && fx.terminated.contains(f)));
            for f in fx.initiated {
                if upper_only(&f) && !end.fluents.contains(&f) {
                    end.fluents.push(f);
                }
            }
            end.fluents.sort_by_cached_key(|t| t.to_string());
        }
    }

    /// The region of a refinement of `step` (of `level`) with the robot at `node`: the
    /// elements one level down of the robot's element, and of each element the step names
    /// (at this level or above) those next to the robot's element — the latter also
    /// returned as targets.
    fn region(&self, step: &Term, level: usize, node: u32) -> (Vec<u32>, Vec<u32>) {
        let m = self.model;
        let w_up = self.world_level(level).index();
        let w_low = self.world_level(level - 1).index();
        let up = &m.levels[w_up];
        let low = &m.levels[w_low];
        let here = m.element_of(w_up, node);
        let mut elements: Vec<u32> = up.children[here as usize].to_vec();
        let mut entries = Vec::new();
        for a in step.args() {
            let Some(name) = a.as_sym() else { continue };
            for q in w_up..4 {
                let Some(e) = m.levels[q].find_sym(name) else {
                    continue;
                };
                let robot_at = m.element_of(q, node);
                if e == robot_at {
                    continue;
                }
                // The lower elements in `e` next to the robot's element.
                for &c in &up.children[here as usize] {
                    for &n in &low.neighbours[c as usize] {
                        let first = low.members[n as usize][0];
                        if m.element_of(q, first) == e && low.parent[n as usize] != here {
                            entries.push(n);
                        }
                    }
                }
            }
        }
        entries.sort_unstable();
        entries.dedup();
        elements.extend(&entries);
        elements.sort_unstable();
        elements.dedup();
        (elements, entries)
    }
}

/// What turns a plan of the goal's level into trees, primitives and the state they end in.
type RefineFn<'r> = dyn FnMut(
        &mut Run<'_>,
        &Plan,
        &Theory,
        &TaskState,
    ) -> Result<(Vec<TreeNode>, Vec<Term>, TaskState), Fail>
    + 'r;

/// The root of a plan of several roots: the goal (a conjunction as `Goal(L1, L2, …)`).
pub(crate) fn goal_term(goal: &Goal) -> Term {
    let lit = |l: &GoalLiteral| {
        if l.positive {
            l.fluent.clone()
        } else {
            Term::app("not", [l.fluent.clone()])
        }
    };
    match goal.literals.as_slice() {
        [one] => lit(one),
        many => Term::app("Goal", many.iter().map(lit)),
    }
}

/// Frees a theory of the whole L0 world (hundreds of thousands of facts, tens of
/// milliseconds to free) on another thread, so that the answer, and a budget's end, do
/// not wait for it.
pub(crate) fn drop_in_background(theory: Theory) {
    if theory.statics.len() > 50_000 {
        jah_domain::vocabulary::free_later(theory);
    }
}
