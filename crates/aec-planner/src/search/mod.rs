//! The abductive proof procedure: a depth-first search over goals with explicit choice
//! points, inside iterative deepening on the number of abduced events.
//!
//! A proof state is the variable bindings, the [`Residue`], and a list of goals. Goals:
//!
//! - `HoldsAt(F, T)`: F holds initially and stays unclipped until T; or an event already
//!   in the residue initiates it before T (reuse); or a new event does (abduction: one
//!   more event against the depth bound). Each way protects the interval with a link and
//!   proves the chosen effect axiom's preconditions. `not HoldsAt` is symmetric.
//! - `Happens(A, T1, T2)` from a decomposition body: a new sub-event; a compound one is
//!   decomposed in place, a primitive one must have its preconditions proved.
//! - `T1 < T2`, static atoms and comparisons, `not Clipped(T1, F, T2)`.
//! - Threat checks: when an event or link is added, every event that could terminate a
//!   protected fluent inside its interval is ordered before or after it (two choices).
//!
//! An alternative that could only fail at once, binding nothing, is not listed: reusing
//! an event ordered after the goal's time, abducing at the depth bound (the round is
//! still marked cut), an ordering that would make a cycle, a ground fluent against other
//! ground fluents. The search tree is the same; its dead leaves are not visited (nor
//! counted as resolution steps).
//!
//! When every event of a plan is abduced (no compound action can enter it), relaxed
//! reachability's rounds bound the search ([`Config::reachability_bound`]): a ground
//! `HoldsAt` goal whose fluent needs more events than the bound leaves fails, the round
//! marked cut.
//!
//! When no goal is left, the earliest compound event still abstract is decomposed
//! (refinement); when none is left, the remaining threats are resolved, and the totally
//! ordered primitives are replayed by [`ec_logic::narrative::replay`] before the plan is
//! returned.

use crate::plan::{Budget, Outcome, Plan, PlanEvent, Stats};
use crate::reachability::{Effort, Layers, relaxed_layers};
use crate::residue::{
    END, Event, EventId, GroundEffects, KeyTerm, Link, LinkId, Residue, ResidueMark, id_mask,
    name_bit,
};
use ec_logic::bindings::Mark;
use ec_logic::statics::{Flow, StaticGoal, StaticLimits};
use ec_logic::theory::{EffectKind, Literal};
use ec_logic::{
    ActionKind, Bindings, Env, GoalLiteral, NameKind, Problem, Term, Theory, TimePoint,
};
use std::rc::Rc;
use std::time::{Duration, Instant};

mod alternatives;
mod apply;
mod completion;
mod decomposition;
mod ground_terms;
mod threats;

use ground_terms::GroundTerms;

/// Limits and options of one planning call.
#[derive(Clone, Debug)]
pub struct Config {
    /// Iterative deepening stops after this bound on abduced events.
    pub max_depth: usize,
    /// The first bound tried (0: the goal may already hold).
    pub start_depth: usize,
    /// Most events in the residue, decomposition included: bounds recursive compound
    /// actions.
    pub max_events: usize,
    /// Wall-clock budget.
    pub timeout: Option<Duration>,
    /// Budget of resolution steps.
    pub max_steps: Option<u64>,
    /// Refuse a recursive decomposition that repeats an ancestor's action from the same
    /// state (the ancestor's guards at its start).
    pub loop_check: bool,
    /// Which actions a `HoldsAt` goal may be established by abducing.
    pub abduce: Abduce,
    /// Cut a branch whose plan would need more events than the depth bound allows, as
    /// relaxed reachability counts them: a fluent the relaxation first reaches in round
    /// k needs k primitives before it holds, and every event ordered at or after the
    /// goal's time comes on top (a fluent never reached fails at once). An effect axiom's
    /// static conditions that have an argument bound are then proved before its fluent
    /// conditions, so that these are ground when judged. Used when every event of a plan
    /// is abduced (no task, and no compound action may be abduced). Only branches that
    /// cannot succeed within the bound are cut: iterative deepening still finds a plan
    /// of fewest events, of the same length as without the bound (not always the same
    /// plan: the conditions' order differs).
    pub reachability_bound: bool,
}

/// Which actions the planner may abduce to establish a fluent (actions added by
/// decomposition are not affected).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Abduce {
    /// Primitive and compound actions (a compound one by its abstract effects).
    #[default]
    Any,
    /// Primitive actions only: planning without operator abstraction (the HP and flat
    /// baselines).
    Primitives,
    /// Compound actions only: every primitive comes from a decomposition, so a search
    /// whose decompositions are finite ends, and a failure proves there is no plan.
    Compounds,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            max_depth: 64,
            start_depth: 0,
            max_events: 100_000,
            timeout: None,
            max_steps: None,
            loop_check: true,
            abduce: Abduce::Any,
            reachability_bound: true,
        }
    }
}

/// The abductive event-calculus planner for one theory.
#[derive(Clone, Debug)]
pub struct Planner<'t> {
    theory: &'t Theory,
    config: Config,
}

impl<'t> Planner<'t> {
    /// A planner for `theory`.
    pub fn new(theory: &'t Theory, config: Config) -> Planner<'t> {
        Planner { theory, config }
    }

    /// Plans for `problem`: the initial fluents are the problem's and the theory's
    /// `Initially` clauses.
    pub fn plan(&self, problem: &Problem) -> (Outcome, Stats) {
        self.plan_with(problem, &mut |_| true)
    }

    /// Plans for `problem`, returning the first plan `accept` takes: a plan it refuses is
    /// backtracked over as a failed proof is, and the search goes on. Called with the
    /// plans already returned refused, it gives the next plan in the search's order — the
    /// alternatives a caller tries when a plan proves useless to it. A plan found again
    /// at a deeper bound of the iterative deepening is refused by the same test.
    pub fn plan_with(
        &self,
        problem: &Problem,
        accept: &mut dyn FnMut(&Plan) -> bool,
    ) -> (Outcome, Stats) {
        let started = Instant::now();
        let mut initially = self.theory.initially.clone();
        initially.extend(problem.initially.iter().cloned());
        let layers = self.layers(problem, &problem.initially, started);
        let mut search = Search {
            theory: self.theory,
            config: &self.config,
            initially,
            problem_goal: problem.goal.clone(),
            problem_tasks: problem.tasks.clone(),
            goal: Vec::new(),
            tasks: Vec::new(),
            bindings: Bindings::with_capacity(256),
            residue: Residue::new(),
            // Room for a small search's goals and choices without regrowing.
            choices: Vec::with_capacity(64),
            cells: Vec::with_capacity(256),
            pending: Vec::with_capacity(16),
            holds_alts: Vec::with_capacity(64),
            solutions: Vec::with_capacity(64),
            undecided: Vec::new(),
            bound: 0,
            hit_depth: false,
            hit_events: false,
            stats: Stats::default(),
            deadline: self.config.timeout.map(|t| started + t),
            env: Env::default(),
            determined: self
                .theory
                .effects
                .iter()
                .map(fluent_determined_by_action)
                .collect(),
            // Room for a small search's memos without rehashing.
            establishers: rustc_hash::FxHashMap::with_capacity_and_hasher(8, Default::default()),
            effects_memo: rustc_hash::FxHashMap::with_capacity_and_hasher(32, Default::default()),
            affects_memo: rustc_hash::FxHashMap::with_capacity_and_hasher(32, Default::default()),
            term_ids: GroundTerms::with_capacity(64),
            work: 0,
            candidates: Vec::with_capacity(16),
            layers,
            layer_of: Vec::new(),
            accept,
        };
        let outcome = search.iterate();
        search.stats.wall_ms = started.elapsed().as_secs_f64() * 1000.0;
        (outcome, search.stats)
    }

    /// The relaxation's layers for [`Config::reachability_bound`], when it applies: every
    /// event of a plan is abduced (no task, and no compound action may be abduced), and
    /// the relaxation ends within its effort.
    fn layers(&self, problem: &Problem, initially: &[Term], started: Instant) -> Option<Layers> {
        let compounds_enter = match self.config.abduce {
            Abduce::Primitives => false,
            Abduce::Any | Abduce::Compounds => self
                .theory
                .declarations()
                .any(|d| d.2 == NameKind::Action(ActionKind::Compound)),
        };
        if !self.config.reachability_bound || compounds_enter || !problem.tasks.is_empty() {
            return None;
        }
        let effort = Effort {
            work: RELAXATION_WORK,
            deadline: self.config.timeout.map(|t| started + t),
        };
        relaxed_layers(self.theory, initially, effort)
    }
}

/// Units of work the relaxation for [`Config::reachability_bound`] may spend before the
/// search goes on without it.
const RELAXATION_WORK: u64 = 50_000;

/// A goal list: the index of its first cell in [`Search::cells`], or [`NO_GOALS`].
///
/// Goal lists share their tails, as in a Prolog machine's heap: a cell is made once and
/// never changed, and every cell made after a choice point is dropped when the search
/// backtracks to it (the cells vector is cut back to the choice point's mark), so a list
/// costs no reference counting and no allocation of its own.
type Goals = u32;

/// The empty goal list.
const NO_GOALS: Goals = u32::MAX;

struct Cell {
    goal: Goal,
    next: Goals,
}

/// A goal's time argument: a time point, or a variable that is (or will be bound to)
/// one. A word, not a term: goal cells are copied and dropped on every step.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum TimeArg {
    Point(TimePoint),
    Var(ec_logic::Var),
    /// Not a time (a clause that gives a constant as a time): the goal fails.
    Other,
}

impl TimeArg {
    fn of(t: &Term) -> TimeArg {
        match *t {
            Term::Time(tp) => TimeArg::Point(tp),
            Term::Var(v) => TimeArg::Var(v),
            _ => TimeArg::Other,
        }
    }
}

#[derive(Clone, Debug)]
enum Goal {
    HoldsAt {
        fluent: Term,
        time: TimeArg,
        positive: bool,
    },
    Happens {
        action: Term,
        start: TimeArg,
        end: TimeArg,
        /// The compound event being decomposed; `None` for a task of the problem.
        parent: Option<EventId>,
    },
    Before(TimeArg, TimeArg),
    Protect {
        from: TimeArg,
        fluent: Term,
        to: TimeArg,
        positive: bool,
    },
    Static(StaticGoal),
    /// Prove the bodies of every Initiates axiom of the event's action, but the one
    /// already being proved.
    Preconditions(EventId, Option<usize>),
    CheckEvent(EventId),
    CheckLink(LinkId),
    Resolve(EventId, LinkId),
    Refine(EventId),
    LoopCheck(EventId, Vec<Term>),
}

#[derive(Copy, Clone, Debug)]
enum HoldsAlt {
    Initially(usize),
    Reuse(EventId, usize),
    New(usize),
}

#[derive(Clone)]
enum Alts<'a> {
    One,
    /// `len` alternatives from `start` in [`Search::holds_alts`], listed so far: while
    /// `unscanned` is not zero, the events below that number are still to be scanned for
    /// reuse, and the initial state's and new events' alternatives come after them (see
    /// [`Search::alt_exists`]).
    Holds {
        start: u32,
        len: u32,
        unscanned: u32,
    },
    /// A static atom's `count` solutions: its `vars` open variables from `start` in
    /// [`Search::solutions`], then their values, `vars` per solution.
    Solutions {
        start: u32,
        vars: u32,
        count: u32,
    },
    Axioms(&'a [usize]),
    /// The orderings that resolve a threat and can still be added: the event before the
    /// link (demotion), after it (promotion), in that order.
    Orders {
        demote: bool,
        promote: bool,
    },
}

impl Alts<'_> {
    fn len(&self) -> usize {
        match self {
            Alts::One => 1,
            Alts::Orders { demote, promote } => *demote as usize + *promote as usize,
            Alts::Holds { len, .. } => *len as usize,
            Alts::Solutions { count, .. } => *count as usize,
            Alts::Axioms(a) => a.len(),
        }
    }
}

/// Where the search was, to undo to: bindings, residue, and how many goal cells,
/// `HoldsAt` alternatives, static solutions and undecided threat pairs there were.
#[derive(Copy, Clone)]
struct SearchMark {
    bindings: Mark,
    residue: ResidueMark,
    cells: usize,
    holds_alts: usize,
    solutions: usize,
    undecided: usize,
}

struct Choice<'a> {
    mark: SearchMark,
    cell: Goals,
    alts: Alts<'a>,
    next: usize,
}

enum Stop {
    Budget(Budget),
}

/// Whether an event may clip (or declip) a protected link inside its interval.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Threat {
    /// No, and it stays so as bindings and orderings grow.
    No,
    /// Yes: to be resolved by an ordering.
    Yes,
    /// Perhaps: only if the event's or the link's open variables are bound so.
    Maybe,
    /// No as the bindings stand, because an effect axiom's static conditions failed
    /// while variables were open (a negation or a `!=` may hold once they are bound):
    /// to be checked again when the plan is otherwise complete.
    Unsettled,
}

impl Threat {
    /// Whether it is (or may be) a threat.
    fn is_threat(self) -> bool {
        matches!(self, Threat::Yes | Threat::Maybe)
    }
}

struct Search<'a> {
    theory: &'a Theory,
    config: &'a Config,
    initially: Vec<Term>,
    /// The goal and tasks as given (their variables are clause-local).
    problem_goal: Vec<GoalLiteral>,
    problem_tasks: Vec<Term>,
    /// The goal and tasks of the current round, with run-time variables.
    goal: Vec<GoalLiteral>,
    tasks: Vec<Term>,
    bindings: Bindings,
    residue: Residue,
    choices: Vec<Choice<'a>>,
    /// Every goal cell of the current proof (see [`Goals`]).
    cells: Vec<Cell>,
    /// The goals an alternative adds, in order, before they are put in front of the rest.
    pending: Vec<Goal>,
    /// The alternatives of the `HoldsAt` goals being tried, cut back like `cells`.
    holds_alts: Vec<HoldsAlt>,
    /// The solutions of the static atoms being tried (their open variables, then their
    /// values), cut back like `cells`.
    solutions: Vec<Term>,
    /// The (link, event) pairs whose threat check is not settled, cut back like `cells`:
    /// those that answered [`Threat::Maybe`] or [`Threat::Unsettled`]. Every other pair
    /// checked is settled: a threat was resolved by an ordering, and the `No`s (no match,
    /// ordered outside the interval, the known effects of ground terms) stay `No` as
    /// bindings and orderings only grow (a check made after a choice point is made again
    /// when the search backtracks to it).
    undecided: Vec<(LinkId, EventId)>,
    bound: usize,
    hit_depth: bool,
    hit_events: bool,
    stats: Stats,
    deadline: Option<Instant>,
    env: Env,
    /// Per effect axiom: whether its fluent's variables all occur in its action.
    determined: Vec<bool>,
    establishers: rustc_hash::FxHashMap<EstablisherKey, Rc<[usize]>>,
    /// The effects of each ground action met so far, by its number (`term_ids`): they
    /// depend on the theory alone, so they outlive backtracking and deepening rounds.
    effects_memo: rustc_hash::FxHashMap<u32, Rc<GroundEffects>>,
    /// For ground actions whose effects are open (a fluent not fixed by the action):
    /// whether the action may terminate (`true`: a positive link) or initiate the ground
    /// fluent, by the theory alone.
    affects_memo: rustc_hash::FxHashMap<(u32, u32, bool), bool>,
    /// Every ground action and fluent met, numbered: threat checks compare numbers.
    term_ids: GroundTerms,
    /// Work done since the clock was last read (threat scans, candidate scans): a step
    /// can be long in a large residue, so the clock is read by work as well as by steps.
    work: u64,
    /// The links or events a threat check or a search for establishers looks at (see
    /// [`Residue::links_touched`]), taken while in use.
    candidates: Vec<u32>,
    /// The relaxation's layers, when [`Config::reachability_bound`] applies.
    layers: Option<Layers>,
    /// Each ground fluent's layer, by its number (`term_ids`), once asked: `NOT_ASKED`,
    /// `UNREACHED`, or the layer.
    layer_of: Vec<u32>,
    /// Whether the caller takes a complete plan (see [`Planner::plan_with`]).
    accept: &'a mut dyn FnMut(&Plan) -> bool,
}

/// A ground fluent whose layer was not asked yet, in [`Search::layer_of`].
const NOT_ASKED: u32 = u32::MAX;
/// A ground fluent the relaxation does not reach.
const UNREACHED: u32 = u32::MAX - 1;

/// [`Search::statics_hold`], on the parts of the search it uses (so that a caller can
/// keep borrowing the residue).
fn statics_hold(
    theory: &Theory,
    b: &mut Bindings,
    stats: &mut Stats,
    body: &[Literal],
    env: &mut Env,
) -> bool {
    let mut statics = body
        .iter()
        .filter(|lit| matches!(lit, Literal::Static { .. } | Literal::Compare { .. }))
        .peekable();
    if statics.peek().is_none() {
        return true;
    }
    // Ground atoms of fact tables and of fact sources are looked up, not proved (one step
    // each, as the proof counts them: up to the first that fails).
    let looked_up: Option<smallvec::SmallVec<[bool; 4]>> = statics
        .clone()
        .map(|lit| match lit {
            Literal::Static {
                atom,
                positive: true,
            } => theory
                .statics
                .ground_fact(atom, env, b)
                .or_else(|| theory.statics.ground_on_demand(atom, env, b)),
            _ => None,
        })
        .collect();
    if let Some(answers) = looked_up {
        let reached = answers
            .iter()
            .position(|&a| !a)
            .map_or(answers.len(), |i| i + 1);
        stats.resolution_steps += reached as u64;
        return answers.iter().all(|&a| a);
    }
    let statics: Vec<StaticGoal> = statics.map(|lit| lit.to_static_goal(b, env)).collect();
    let mut steps = 0;
    let ok = theory
        .statics
        .provable(&statics, b, StaticLimits::default(), &mut steps)
        .unwrap_or(true);
    stats.resolution_steps += steps;
    ok
}

/// Units of scan work between two readings of the clock.
const WORK_PER_CLOCK_READING: u64 = 1 << 16;

/// A term's functor and arity (`None` for a variable, an integer or a time point).
type Functor = Option<(ec_logic::Sym, usize)>;

/// A fluent's functor, and whether it is to be initiated (else terminated).
type EstablisherKey = (Functor, bool);

fn fluent_determined_by_action(ax: &ec_logic::EffectAxiom) -> bool {
    let mut in_action = Vec::new();
    ax.action.for_each_var(&mut |v| in_action.push(v));
    let mut ok = true;
    ax.fluent
        .for_each_var(&mut |v| ok &= in_action.contains(&v));
    ok
}

impl<'a> Search<'a> {
    fn iterate(&mut self) -> Outcome {
        let mut bound = self.config.start_depth;
        loop {
            self.stats.deepening_rounds += 1;
            self.bound = bound;
            self.hit_depth = false;
            self.hit_events = false;
            match self.round() {
                Ok(Some(plan)) => {
                    self.stats.final_bound = bound;
                    return Outcome::Found(plan);
                }
                Ok(None) => {}
                Err(Stop::Budget(b)) => return Outcome::BudgetExhausted(b),
            }
            if self.hit_events {
                return Outcome::BudgetExhausted(Budget::Events);
            }
            if !self.hit_depth {
                return Outcome::NoPlan;
            }
            if bound >= self.config.max_depth {
                return Outcome::BudgetExhausted(Budget::Depth);
            }
            bound += 1;
        }
    }

    fn mark(&self) -> SearchMark {
        SearchMark {
            bindings: self.bindings.mark(),
            residue: self.residue.mark(),
            cells: self.cells.len(),
            holds_alts: self.holds_alts.len(),
            solutions: self.solutions.len(),
            undecided: self.undecided.len(),
        }
    }

    fn undo(&mut self, m: SearchMark) {
        self.bindings.undo(m.bindings);
        self.residue.undo(m.residue);
        self.cells.truncate(m.cells);
        self.holds_alts.truncate(m.holds_alts);
        self.solutions.truncate(m.solutions);
        self.undecided.truncate(m.undecided);
    }

    /// Puts the pending goals, in order, in front of `rest`.
    fn push_pending(&mut self, mut rest: Goals) -> Goals {
        while let Some(goal) = self.pending.pop() {
            let id = u32::try_from(self.cells.len()).expect("fewer than 2^32 goal cells");
            self.cells.push(Cell { goal, next: rest });
            rest = id;
        }
        rest
    }

    fn tick(&mut self) -> Result<(), Stop> {
        self.stats.resolution_steps += 1;
        if let Some(max) = self.config.max_steps
            && self.stats.resolution_steps > max
        {
            return Err(Stop::Budget(Budget::Steps));
        }
        if (self.stats.resolution_steps.is_multiple_of(256) || self.work >= WORK_PER_CLOCK_READING)
            && let Some(d) = self.deadline
        {
            self.work = 0;
            if Instant::now() >= d {
                return Err(Stop::Budget(Budget::Time));
            }
        }
        Ok(())
    }

    /// One depth-first round at the current bound.
    fn round(&mut self) -> Result<Option<Plan>, Stop> {
        self.bindings.clear();
        self.residue.reset();
        self.choices.clear();
        self.cells.clear();
        self.pending.clear();
        self.holds_alts.clear();
        self.solutions.clear();
        self.undecided.clear();
        // The problem's variables (`At(X)`) become run-time variables of this round, one
        // per name, shared between the goal and the tasks.
        let mut nvars = 0u32;
        for t in self
            .problem_goal
            .iter()
            .map(|g| &g.fluent)
            .chain(&self.problem_tasks)
        {
            t.for_each_var(&mut |v| nvars = nvars.max(v.0 + 1));
        }
        let mut env = Env::new(nvars as usize);
        self.goal = self
            .problem_goal
            .iter()
            .map(|g| GoalLiteral {
                fluent: self.bindings.instantiate(&g.fluent, &mut env),
                positive: g.positive,
            })
            .collect();
        self.tasks = self
            .problem_tasks
            .iter()
            .map(|t| self.bindings.instantiate(t, &mut env))
            .collect();
        // Tasks first, in order: each a fresh interval after the previous one.
        let mut previous: Option<TimePoint> = None;
        for task in self.tasks.clone() {
            let (start, end) = (self.residue.new_time(), self.residue.new_time());
            if let Some(p) = previous {
                self.pending
                    .push(Goal::Before(TimeArg::Point(p), TimeArg::Point(start)));
            }
            previous = Some(end);
            self.pending.push(Goal::Happens {
                action: task,
                start: TimeArg::Point(start),
                end: TimeArg::Point(end),
                parent: None,
            });
        }
        for g in &self.goal {
            self.pending.push(Goal::HoldsAt {
                fluent: g.fluent.clone(),
                time: TimeArg::Point(END),
                positive: g.positive,
            });
        }
        let mut goals = self.push_pending(NO_GOALS);
        loop {
            let cell = match goals {
                NO_GOALS => match self.next_stage_goal() {
                    Some(g) => {
                        self.pending.push(g);
                        self.push_pending(NO_GOALS)
                    }
                    None => {
                        match self.finish() {
                            Some(plan) if (self.accept)(&plan) => return Ok(Some(plan)),
                            Some(_) => self.stats.refused_plans += 1,
                            None => self.stats.validation_failures += 1,
                        }
                        match self.backtrack()? {
                            Some(g) => {
                                goals = g;
                                continue;
                            }
                            None => return Ok(None),
                        }
                    }
                },
                c => c,
            };
            let cells = std::mem::take(&mut self.cells);
            let alts = self.alternatives(&cells[cell as usize].goal);
            self.cells = cells;
            goals = match self.try_alts(cell, alts, 0)? {
                Some(g) => g,
                None => match self.backtrack()? {
                    Some(g) => g,
                    None => return Ok(None),
                },
            };
        }
    }

    fn try_alts(
        &mut self,
        cell: Goals,
        mut alts: Alts<'a>,
        start: usize,
    ) -> Result<Option<Goals>, Stop> {
        let mut i = start;
        while self.alt_exists(cell, &mut alts, i) {
            self.tick()?;
            // The last alternative needs no mark: no choice point is left for it, and if
            // it fails the search backtracks to an earlier mark, which undoes it too.
            let last = !self.alt_exists(cell, &mut alts, i + 1);
            let mark = if last { None } else { Some(self.mark()) };
            // The cells are not changed while an alternative is applied (its new goals
            // wait in `pending`), so the goal is borrowed from them, not copied.
            let cells = std::mem::take(&mut self.cells);
            let applied = self.apply(&cells[cell as usize], &alts, i);
            self.cells = cells;
            if let Some(rest) = applied {
                let new_goals = self.push_pending(rest);
                if let Some(mark) = mark {
                    self.choices.push(Choice {
                        mark,
                        cell,
                        alts,
                        next: i + 1,
                    });
                }
                return Ok(Some(new_goals));
            }
            self.pending.clear();
            if let Some(mark) = mark {
                self.undo(mark);
            }
            i += 1;
        }
        Ok(None)
    }

    fn backtrack(&mut self) -> Result<Option<Goals>, Stop> {
        while let Some(cp) = self.choices.pop() {
            self.stats.backtracks += 1;
            self.undo(cp.mark);
            if let Some(g) = self.try_alts(cp.cell, cp.alts, cp.next)? {
                return Ok(Some(g));
            }
        }
        Ok(None)
    }

    /// With no goal left: decompose the earliest abstract event, or resolve a threat
    /// that was not decidable earlier; `None` when the plan is complete.
    fn next_stage_goal(&mut self) -> Option<Goal> {
        if let Some(e) = self.residue.first_unrefined() {
            return Some(Goal::Refine(e));
        }
        // Only the pairs left undecided can threaten now (see `maybe`); the first of them
        // in link-then-event order, as a scan of every pair would find it.
        let mut pairs = self.undecided.clone();
        pairs.sort_unstable();
        pairs.dedup();
        self.work += pairs.len() as u64;
        pairs
            .into_iter()
            .find(|&(l, e)| self.threat(e, l).is_threat())
            .map(|(l, e)| Goal::Resolve(e, l))
    }

    /// Time point of a goal's time, making one for an unbound variable.
    fn time(&mut self, t: TimeArg) -> Option<TimePoint> {
        let TimeArg::Var(v) = t else {
            return self.time_now(t);
        };
        match *self.bindings.deref(&Term::Var(v)) {
            Term::Time(tp) => Some(tp),
            Term::Var(v) => {
                let tp = self.residue.new_time();
                let ok = self.bindings.unify(&Term::Var(v), &Term::Time(tp));
                debug_assert!(ok);
                Some(tp)
            }
            _ => None,
        }
    }

    /// Time point of a goal's time if it has one yet.
    fn time_now(&self, t: TimeArg) -> Option<TimePoint> {
        match t {
            TimeArg::Point(tp) => Some(tp),
            TimeArg::Var(v) => match *self.bindings.deref(&Term::Var(v)) {
                Term::Time(tp) => Some(tp),
                _ => None,
            },
            TimeArg::Other => None,
        }
    }
}
