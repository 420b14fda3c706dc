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
//! When no goal is left, the earliest compound event still abstract is decomposed
//! (refinement); when none is left, the remaining threats are resolved, and the totally
//! ordered primitives are replayed by [`ec_logic::narrative::replay`] before the plan is
//! returned.

use crate::plan::{Budget, Outcome, Plan, PlanEvent, Stats};
use crate::residue::{
    ANY_FLUENT, END, Event, EventId, GroundEffects, KeyTerm, Link, LinkId, Residue, ResidueMark,
    id_mask,
};
use ec_logic::bindings::Mark;
use ec_logic::statics::{Flow, StaticGoal, StaticLimits};
use ec_logic::theory::{EffectKind, Literal};
use ec_logic::{ActionKind, Bindings, Env, GoalLiteral, Problem, Term, Theory, TimePoint};
use std::rc::Rc;
use std::time::{Duration, Instant};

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
        let mut search = Search {
            theory: self.theory,
            config: &self.config,
            initially,
            problem_goal: problem.goal.clone(),
            problem_tasks: problem.tasks.clone(),
            goal: Vec::new(),
            tasks: Vec::new(),
            b: Bindings::with_capacity(256),
            r: Residue::new(),
            // Room for a small search's goals and choices without regrowing.
            choices: Vec::with_capacity(64),
            cells: Vec::with_capacity(256),
            pending: Vec::with_capacity(16),
            holds_alts: Vec::with_capacity(64),
            solutions: Vec::with_capacity(64),
            maybe: Vec::new(),
            unsettled: false,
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
            accept,
        };
        let outcome = search.iterate();
        search.stats.wall_ms = started.elapsed().as_secs_f64() * 1000.0;
        (outcome, search.stats)
    }
}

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
    /// `len` alternatives from `start` in [`Search::holds_alts`].
    Holds {
        start: u32,
        len: u32,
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
    maybe: usize,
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

#[derive(Copy, Clone, PartialEq, Eq)]
enum Threat {
    No,
    Yes,
    Maybe,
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
    b: Bindings,
    r: Residue,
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
    /// those that answered `Maybe`, and those that answered `No` only because an effect
    /// axiom's static conditions failed while variables were open (a negation or a `!=`
    /// may hold once they are bound). Every other pair checked is settled: a threat was
    /// resolved by an ordering, and the other `No`s (no match, ordered outside the
    /// interval, the known effects of ground terms) stay `No` as bindings and orderings
    /// only grow (a check made after a choice point is made again when the search
    /// backtracks to it).
    maybe: Vec<(LinkId, EventId)>,
    /// Set by a threat check whose `No` is not settled (see `maybe`).
    unsettled: bool,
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
    /// Whether the caller takes a complete plan (see [`Planner::plan_with`]).
    accept: &'a mut dyn FnMut(&Plan) -> bool,
}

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
    // Ground atoms of fact tables are looked up, not proved (one step each, as the proof
    // counts them: up to the first that fails).
    let looked_up: Option<smallvec::SmallVec<[bool; 4]>> = statics
        .clone()
        .map(|lit| match lit {
            Literal::Static {
                atom,
                positive: true,
            } => theory.statics.ground_fact(atom, env, b),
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

/// Ground terms met, numbered: found from a term under the search's bindings without
/// resolving it first (a term is resolved once, when it is first met).
#[derive(Default)]
struct GroundTerms {
    index: hashbrown::HashTable<u32>,
    terms: Vec<Term>,
}

impl GroundTerms {
    fn with_capacity(n: usize) -> GroundTerms {
        GroundTerms {
            index: hashbrown::HashTable::with_capacity(n),
            terms: Vec::with_capacity(n),
        }
    }

    /// `t` under `b` as a term of a loop-check key.
    fn key_term(&mut self, t: &Term, b: &Bindings) -> KeyTerm {
        match self.id(t, b) {
            Some(id) => KeyTerm::Ground(id),
            None => KeyTerm::Open(b.resolve(t)),
        }
    }

    /// The number of `t` under `b`, numbered if new; `None` if `t` is not ground.
    fn id(&mut self, t: &Term, b: &Bindings) -> Option<u32> {
        use std::hash::{BuildHasher, Hasher};
        let hash_of = |t: &Term, b: &Bindings| {
            let mut h = rustc_hash::FxBuildHasher.build_hasher();
            b.hash_resolved(t, &mut h).then(|| h.finish())
        };
        let hash = hash_of(t, b)?;
        let terms = &self.terms;
        if let Some(&id) = self
            .index
            .find(hash, |&id| b.is_resolved_form(&terms[id as usize], t))
        {
            return Some(id);
        }
        let id = u32::try_from(self.terms.len()).expect("fewer than 2^32 ground terms");
        self.terms.push(b.resolve(t));
        let empty = Bindings::new();
        let terms = &self.terms;
        self.index.insert_unique(hash, id, |&i| {
            hash_of(&terms[i as usize], &empty).expect("a resolved ground term")
        });
        Some(id)
    }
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
            bindings: self.b.mark(),
            residue: self.r.mark(),
            cells: self.cells.len(),
            holds_alts: self.holds_alts.len(),
            solutions: self.solutions.len(),
            maybe: self.maybe.len(),
        }
    }

    fn undo(&mut self, m: SearchMark) {
        self.b.undo(m.bindings);
        self.r.undo(m.residue);
        self.cells.truncate(m.cells);
        self.holds_alts.truncate(m.holds_alts);
        self.solutions.truncate(m.solutions);
        self.maybe.truncate(m.maybe);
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
        self.b.clear();
        self.r.reset();
        self.choices.clear();
        self.cells.clear();
        self.pending.clear();
        self.holds_alts.clear();
        self.solutions.clear();
        self.maybe.clear();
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
                fluent: self.b.instantiate(&g.fluent, &mut env),
                positive: g.positive,
            })
            .collect();
        self.tasks = self
            .problem_tasks
            .iter()
            .map(|t| self.b.instantiate(t, &mut env))
            .collect();
        // Tasks first, in order: each a fresh interval after the previous one.
        let mut previous: Option<TimePoint> = None;
        for task in self.tasks.clone() {
            let (start, end) = (self.r.new_time(), self.r.new_time());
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
        alts: Alts<'a>,
        start: usize,
    ) -> Result<Option<Goals>, Stop> {
        let n = alts.len();
        for i in start..n {
            self.tick()?;
            // The last alternative needs no mark: no choice point is left for it, and if
            // it fails the search backtracks to an earlier mark, which undoes it too.
            let last = i + 1 == n;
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
        if let Some(e) = self.r.first_unrefined() {
            return Some(Goal::Refine(e));
        }
        // Only the pairs left undecided can threaten now (see `maybe`); the first of them
        // in link-then-event order, as a scan of every pair would find it.
        let mut pairs = self.maybe.clone();
        pairs.sort_unstable();
        pairs.dedup();
        self.work += pairs.len() as u64;
        pairs
            .into_iter()
            .find(|&(l, e)| self.threat(e, l) != Threat::No)
            .map(|(l, e)| Goal::Resolve(e, l))
    }

    /// Time point of a goal's time, making one for an unbound variable.
    fn time(&mut self, t: TimeArg) -> Option<TimePoint> {
        let TimeArg::Var(v) = t else {
            return self.time_now(t);
        };
        match *self.b.deref(&Term::Var(v)) {
            Term::Time(tp) => Some(tp),
            Term::Var(v) => {
                let tp = self.r.new_time();
                let ok = self.b.unify(&Term::Var(v), &Term::Time(tp));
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
            TimeArg::Var(v) => match *self.b.deref(&Term::Var(v)) {
                Term::Time(tp) => Some(tp),
                _ => None,
            },
            TimeArg::Other => None,
        }
    }

    fn alternatives(&mut self, goal: &Goal) -> Alts<'a> {
        match goal {
            Goal::HoldsAt {
                fluent,
                time,
                positive,
            } => {
                // The goal is not in `self` (see `round`): only a bound variable's value,
                // which lives in the bindings, is copied out.
                let bound;
                let fluent = match fluent {
                    Term::Var(_) => {
                        bound = self.b.deref(fluent).clone();
                        &bound
                    }
                    f => f,
                };
                let first = self.holds_alts.len();
                let mut alts = std::mem::take(&mut self.holds_alts);
                let goal_time = self.time_now(*time);
                let axioms = if goal_time == Some(TimePoint::START) {
                    Rc::from(Vec::new())
                } else {
                    self.establishers(fluent, *positive)
                };
                let functor = fluent.functor();
                // A fluent ground under the bindings, by its number among the ground terms.
                let ground = self.term_ids.id(fluent, &self.b);
                // The action each establishing axiom is about.
                let by_action: smallvec::SmallVec<[(usize, Functor); 4]> = axioms
                    .iter()
                    .map(|&ax| (ax, self.theory.effects[ax].action.functor()))
                    .collect();
                self.work += self.r.events.len() as u64;
                // Reuse first, the most recent event first: it is the likeliest not to
                // be clipped before the goal's time. Reuse adds no event, so the order
                // among these alternatives does not change a plan's length.
                for e in (0..self.r.events.len() as EventId).rev() {
                    let ev = &self.r.events[e as usize];
                    if let Some(id) = ground
                        && !ev.may_touch(*positive, id)
                    {
                        // A ground event whose effects do not include the fluent.
                        continue;
                    }
                    if let Some(t) = goal_time {
                        // An event ordered after the goal's time cannot be ordered before
                        // it (the alternative would fail at its ordering, binding nothing).
                        if t == ev.end || t == ev.start || self.r.precedes(t, ev.end) {
                            continue;
                        }
                    }
                    // A ground event's effects are known: skip it unless one may match.
                    if let Some(fx) = ev.effects.as_ref().filter(|fx| !fx.open) {
                        let (list, ids) = if *positive {
                            (&fx.initiates, &fx.initiates_ids)
                        } else {
                            (&fx.terminates, &fx.terminates_ids)
                        };
                        let may_match = match ground {
                            Some(id) => ids.contains(&id),
                            None => list.iter().any(|f| f.functor() == functor),
                        };
                        if !may_match {
                            continue;
                        }
                    }
                    let action = self.b.deref(&ev.action).functor();
                    for &(ax, about) in &by_action {
                        if about == action {
                            alts.push(HoldsAlt::Reuse(e, ax));
                        }
                    }
                }
                if *positive {
                    for (i, f) in self.initially.iter().enumerate() {
                        // A ground fluent is only itself (initial fluents are ground as a
                        // rule; one that is not is tried by unification).
                        let may_be = if ground.is_some() && f.is_ground() {
                            self.b.is_resolved_form(f, fluent)
                        } else {
                            f.functor() == functor || matches!(fluent, Term::Var(_))
                        };
                        if may_be {
                            alts.push(HoldsAlt::Initially(i));
                        }
                    }
                } else {
                    // Closed world: `not F` holds initially when no initial fluent unifies.
                    let m = self.b.mark();
                    let any = self.initially.iter().any(|f| {
                        let u = self.b.unify(fluent, f);
                        self.b.undo(m);
                        u
                    });
                    if !any {
                        alts.push(HoldsAlt::Initially(usize::MAX));
                    }
                }
                let wanted = match self.config.abduce {
                    Abduce::Any => None,
                    Abduce::Primitives => Some(ActionKind::Primitive),
                    Abduce::Compounds => Some(ActionKind::Compound),
                };
                // At the depth bound no event can be abduced: the round is cut there (it
                // is to be tried again deeper), and the alternatives are not listed.
                let at_bound = self.r.abduced() >= self.bound;
                for &ax in axioms.iter() {
                    let action = &self.theory.effects[ax].action;
                    if wanted.is_none_or(|k| self.theory.action_kind(action) == Some(k)) {
                        if at_bound {
                            self.hit_depth = true;
                        } else {
                            alts.push(HoldsAlt::New(ax));
                        }
                    }
                }
                self.holds_alts = alts;
                Alts::Holds {
                    start: first as u32,
                    len: (self.holds_alts.len() - first) as u32,
                }
            }
            Goal::Static(static_goal @ StaticGoal::Atom(atom, true)) => {
                // The atom as it is (the proof follows its bindings), its open variables.
                let start = self.solutions.len();
                let mut out = std::mem::take(&mut self.solutions);
                self.b.for_each_unbound(atom, &mut |v| {
                    let t = Term::Var(v);
                    if !out[start..].contains(&t) {
                        out.push(t);
                    }
                });
                let vars = out.len() - start;
                let mut count = 0u32;
                let mut steps = 0;
                let r = self.theory.statics.solve(
                    std::slice::from_ref(static_goal),
                    &mut self.b,
                    StaticLimits::default(),
                    &mut steps,
                    &mut |b| {
                        for k in start..start + vars {
                            let value = b.resolve(&out[k]);
                            out.push(value);
                        }
                        count += 1;
                        Flow::Continue
                    },
                );
                self.solutions = out;
                self.stats.resolution_steps += steps;
                self.work += steps;
                if r.is_err() {
                    count = 0;
                }
                Alts::Solutions {
                    start: start as u32,
                    vars: vars as u32,
                    count,
                }
            }
            Goal::Refine(e) => Alts::Axioms(
                self.theory
                    .decompositions_of(&self.r.events[*e as usize].action),
            ),
            Goal::Resolve(e, l) => {
                if self.threat(*e, *l) == Threat::No {
                    Alts::One
                } else {
                    // An ordering that would make a cycle is not listed.
                    let at = self.r.events[*e as usize].end;
                    let link = &self.r.links[*l as usize];
                    Alts::Orders {
                        demote: self.r.can_order(at, link.from),
                        promote: self.r.can_order(link.to, at),
                    }
                }
            }
            _ => Alts::One,
        }
    }

    /// Tries alternative `i` of the goal in `cell`. On success, the goals it adds are in
    /// `pending`, in order, and the list they go in front of is returned.
    fn apply(&mut self, cell: &Cell, alts: &Alts, i: usize) -> Option<Goals> {
        let rest = cell.next;
        match (&cell.goal, alts) {
            (
                Goal::HoldsAt {
                    fluent,
                    time,
                    positive,
                },
                Alts::Holds { start, .. },
            ) => {
                let t = self.time(*time)?;
                let alt = self.holds_alts[*start as usize + i];
                self.holds_alt(fluent, t, *positive, alt, rest)
            }
            (
                Goal::Happens {
                    action,
                    start,
                    end,
                    parent,
                },
                _,
            ) => {
                let s = self.time(*start)?;
                let e = self.time(*end)?;
                let kind = self.theory.action_kind(self.b.deref(action))?;
                if kind == ActionKind::Primitive {
                    if let Some(existing) = self.r.primitive_at(s) {
                        let other = self.r.events[existing as usize].action.clone();
                        return self.b.unify(&other, action).then_some(rest);
                    }
                    let id = self.add_event(action.clone(), s, s, kind, *parent, false)?;
                    self.pending.push(Goal::Preconditions(id, None));
                    self.pending.push(Goal::CheckEvent(id));
                    Some(rest)
                } else {
                    if !self.r.add_before(s, e) {
                        return None;
                    }
                    let id = self.add_event(action.clone(), s, e, kind, *parent, false)?;
                    self.pending.push(Goal::CheckEvent(id));
                    self.pending.push(Goal::Refine(id));
                    Some(rest)
                }
            }
            (Goal::Before(a, b), _) => {
                let (a, b) = (self.time(*a)?, self.time(*b)?);
                self.r.add_before(a, b).then_some(rest)
            }
            (
                Goal::Protect {
                    from,
                    fluent,
                    to,
                    positive,
                },
                _,
            ) => {
                let (from, to) = (self.time(*from)?, self.time(*to)?);
                let l = self.r.add_link(Link {
                    from,
                    fluent: fluent.clone(),
                    to,
                    positive: *positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            (Goal::Static(StaticGoal::Atom(_, true)), &Alts::Solutions { start, vars, .. }) => {
                let (start, n) = (start as usize, vars as usize);
                let values = start + n + i * n;
                for k in 0..n {
                    let (v, val) = (&self.solutions[start + k], &self.solutions[values + k]);
                    if !self.b.unify(v, val) {
                        return None;
                    }
                }
                Some(rest)
            }
            (Goal::Static(StaticGoal::Atom(atom, false)), _) => {
                let mut steps = 0;
                let goal = [StaticGoal::Atom(atom.clone(), true)];
                let provable = self.theory.statics.provable(
                    &goal,
                    &mut self.b,
                    StaticLimits::default(),
                    &mut steps,
                );
                self.stats.resolution_steps += steps;
                (provable == Ok(false)).then_some(rest)
            }
            (Goal::Static(StaticGoal::Compare(op, l, r, positive)), _) => {
                let mark = self.b.mark();
                let holds = ec_logic::statics::compare(*op, l, r, &mut self.b).ok()?;
                if !*positive {
                    // `not X = Y` keeps no binding.
                    self.b.undo(mark);
                }
                (holds == *positive).then_some(rest)
            }
            (Goal::Preconditions(e, skip), _) => {
                let theory = self.theory;
                let start = self.r.events[*e as usize].start;
                for &ax_id in theory.effects_of(&self.r.events[*e as usize].action) {
                    let ax = &theory.effects[ax_id];
                    if ax.kind != EffectKind::Initiates || Some(ax_id) == *skip {
                        continue;
                    }
                    let mut env = Env::new(ax.nvars);
                    env.set(ax.time, Term::Time(start));
                    let mark = self.b.mark();
                    let action = &self.r.events[*e as usize].action;
                    if !self.b.unify_pattern(&ax.action, &mut env, action) {
                        // The axiom is about other instances of the action.
                        self.b.undo(mark);
                        continue;
                    }
                    let fluent = self.b.instantiate(&ax.fluent, &mut env);
                    self.r.add_instance(*e, ax_id, fluent);
                    self.body_goals(&ax.body, &mut env, None);
                }
                self.r.set_supported(*e);
                Some(rest)
            }
            (Goal::CheckEvent(e), _) => {
                self.work += self.r.links.len() as u64;
                self.check_event(*e);
                Some(rest)
            }
            (Goal::CheckLink(l), _) => {
                self.work += self.r.events.len() as u64;
                self.check_link(*l);
                Some(rest)
            }
            (Goal::Resolve(..), Alts::One) => Some(rest),
            (Goal::Resolve(e, l), &Alts::Orders { demote, .. }) => {
                let at = self.r.events[*e as usize].end;
                let link = &self.r.links[*l as usize];
                let (from, to) = (link.from, link.to);
                let ok = if demote && i == 0 {
                    self.r.add_before(at, from)
                } else {
                    self.r.add_before(to, at)
                };
                ok.then_some(rest)
            }
            (Goal::Refine(e), Alts::Axioms(ids)) => self.refine(*e, ids[i], rest),
            (Goal::LoopCheck(e, guards), _) => {
                let ids = &mut self.term_ids;
                let ev = &self.r.events[*e as usize];
                let action = if ev.ground {
                    KeyTerm::Ground(ev.term_id)
                } else {
                    ids.key_term(&ev.action, &self.b)
                };
                let guards = guards.iter().map(|g| ids.key_term(g, &self.b)).collect();
                let key = (action, guards);
                let mut up = self.r.events[*e as usize].parent;
                while let Some(p) = up {
                    if self.r.loop_key(p) == Some(&key) {
                        self.stats.loop_cuts += 1;
                        return None;
                    }
                    up = self.r.events[p as usize].parent;
                }
                self.r.set_loop_key(*e, key);
                Some(rest)
            }
            _ => None,
        }
    }

    fn add_event(
        &mut self,
        action: Term,
        start: TimePoint,
        end: TimePoint,
        kind: ActionKind,
        parent: Option<EventId>,
        abduced: bool,
    ) -> Option<EventId> {
        if self.r.events.len() >= self.config.max_events {
            self.hit_events = true;
            return None;
        }
        self.r.add_event(Event {
            action,
            start,
            end,
            kind,
            parent,
            abduced,
            ground: false,
            term_id: 0,
            effects: None,
            masks: ANY_FLUENT,
        })
    }

    fn holds_alt(
        &mut self,
        fluent: &Term,
        t: TimePoint,
        positive: bool,
        alt: HoldsAlt,
        rest: Goals,
    ) -> Option<Goals> {
        match alt {
            HoldsAlt::Initially(i) => {
                if positive && !self.b.unify(fluent, &self.initially[i]) {
                    return None;
                }
                if t == TimePoint::START {
                    return Some(rest);
                }
                let l = self.r.add_link(Link {
                    from: TimePoint::START,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            HoldsAlt::Reuse(e, ax_id) => {
                let ax = &self.theory.effects[ax_id];
                let ev = &self.r.events[e as usize];
                let (ev_start, ev_end) = (ev.start, ev.end);
                let mut env = Env::new(ax.nvars);
                env.set(ax.time, Term::Time(ev_start));
                if !self.b.unify_pattern(&ax.action, &mut env, &ev.action)
                    || !self.b.unify_pattern(&ax.fluent, &mut env, fluent)
                {
                    return None;
                }
                if !self.r.add_before(ev_end, t) {
                    return None;
                }
                // The event's preconditions for this axiom are proved (and protected)
                // already: do not prove them again. When the fluent's variables are not
                // all in the action (`Heading(H2)` of `Turn(N, LR, R)`), the proof bound
                // them: the fluent must be the instance it recorded.
                let proved = self.r.supported(e)
                    && (self.determined[ax_id]
                        || match self.r.instance(e, ax_id).cloned() {
                            Some(f) => {
                                if !self.b.unify(&f, fluent) {
                                    return None;
                                }
                                true
                            }
                            None => false,
                        });
                if !proved {
                    self.body_goals(&ax.body, &mut env, None);
                }
                let l = self.r.add_link(Link {
                    from: ev_end,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::CheckLink(l));
                Some(rest)
            }
            HoldsAlt::New(ax_id) => {
                // Listed below the bound only (see `alternatives`), and tried in the state
                // they were listed in.
                debug_assert!(self.r.abduced() < self.bound);
                let ax = &self.theory.effects[ax_id];
                let mut env = Env::new(ax.nvars);
                let action = self.b.instantiate(&ax.action, &mut env);
                if !self.b.unify_pattern(&ax.fluent, &mut env, fluent) {
                    return None;
                }
                let kind = self.theory.action_kind(&action)?;
                let start = self.r.new_time();
                let end = match kind {
                    ActionKind::Primitive => start,
                    ActionKind::Compound => self.r.new_time(),
                };
                if (kind == ActionKind::Compound && !self.r.add_before(start, end))
                    || !self.r.add_before(end, t)
                {
                    return None;
                }
                // The event keeps the instantiated action, whose variables the body binds.
                let e = self.add_event(action, start, end, kind, None, true)?;
                self.r.set_supported(e);
                env.set(ax.time, Term::Time(start));
                self.body_goals(&ax.body, &mut env, None);
                let l = self.r.add_link(Link {
                    from: end,
                    fluent: fluent.clone(),
                    to: t,
                    positive,
                    ground: false,
                    term_id: 0,
                });
                self.pending.push(Goal::Preconditions(e, Some(ax_id)));
                self.pending.push(Goal::CheckEvent(e));
                self.pending.push(Goal::CheckLink(l));
                self.stats.abduced_events += 1;
                Some(rest)
            }
        }
    }

    fn refine(&mut self, e: EventId, decomposition: usize, rest: Goals) -> Option<Goals> {
        let d = &self.theory.decompositions[decomposition];
        let ev = &self.r.events[e as usize];
        let ev_start = ev.start;
        let mut env = Env::new(d.nvars);
        env.set(d.start, Term::Time(ev.start));
        env.set(d.end, Term::Time(ev.end));
        if !self.b.unify_pattern(&d.action, &mut env, &ev.action) {
            return None;
        }
        self.r.set_refined(e);
        self.stats.refinements += 1;
        let first = self.pending.len();
        self.body_goals(&d.body, &mut env, Some(e));
        if self.config.loop_check {
            // The key is the action and its guards (HoldsAt at the start); check it as
            // soon as the guards are proved, before any sub-action is decomposed.
            let goals = &self.pending[first..];
            let guards: Vec<Term> = goals
                .iter()
                .filter_map(|g| match g {
                    Goal::HoldsAt { fluent, time, .. } if *time == TimeArg::Point(ev_start) => {
                        Some(fluent.clone())
                    }
                    _ => None,
                })
                .collect();
            let at = goals
                .iter()
                .position(|g| matches!(g, Goal::Happens { .. }))
                .unwrap_or(goals.len());
            self.pending.insert(first + at, Goal::LoopCheck(e, guards));
        }
        Some(rest)
    }

    /// A clause's time argument in run-time form.
    fn time_arg(&mut self, t: &Term, env: &mut Env) -> TimeArg {
        TimeArg::of(&self.b.instantiate(t, env))
    }

    /// Adds to `pending` the run-time goals for a clause body; `parent` is the compound
    /// event being decomposed.
    fn body_goals(&mut self, body: &[Literal], env: &mut Env, parent: Option<EventId>) {
        for lit in body {
            let g = match lit {
                Literal::HoldsAt {
                    fluent,
                    time,
                    positive,
                } => Goal::HoldsAt {
                    fluent: self.b.instantiate(fluent, env),
                    time: self.time_arg(time, env),
                    positive: *positive,
                },
                Literal::Happens { action, start, end } => Goal::Happens {
                    action: self.b.instantiate(action, env),
                    start: self.time_arg(start, env),
                    end: self.time_arg(end, env),
                    parent,
                },
                Literal::Before { earlier, later } => {
                    Goal::Before(self.time_arg(earlier, env), self.time_arg(later, env))
                }
                Literal::NotClipped { from, fluent, to } => Goal::Protect {
                    from: self.time_arg(from, env),
                    fluent: self.b.instantiate(fluent, env),
                    to: self.time_arg(to, env),
                    positive: true,
                },
                Literal::Static { .. } | Literal::Compare { .. } => {
                    Goal::Static(lit.to_static_goal(&mut self.b, env))
                }
            };
            self.pending.push(g);
        }
    }

    /// The effect axioms that may initiate (`positive`) or terminate a fluent like
    /// `fluent`, in clause order; computed once per fluent functor.
    fn establishers(&mut self, fluent: &Term, positive: bool) -> Rc<[usize]> {
        let key = (fluent.functor(), positive);
        if let Some(list) = self.establishers.get(&key) {
            return list.clone();
        }
        let list = if positive {
            self.theory.initiators_of(fluent)
        } else {
            self.theory.terminators_of(fluent)
        };
        let list: Rc<[usize]> = list.into();
        self.establishers.insert(key, list.clone());
        list
    }

    /// Whether the static and comparison literals of an effect axiom's body hold under
    /// `env`. Its fluent conditions are not looked at, and a failed proof counts as
    /// holding: both err on the side of seeing an effect (a threat). Callers undo the
    /// bindings.
    fn statics_hold(&mut self, body: &[Literal], env: &mut Env) -> bool {
        statics_hold(self.theory, &mut self.b, &mut self.stats, body, env)
    }

    /// Caches event `e`'s action in resolved form once it is ground.
    fn ground_event(&mut self, e: EventId) -> bool {
        let ev = &self.r.events[e as usize];
        if ev.ground {
            return true;
        }
        let Some(id) = self.term_ids.id(&ev.action, &self.b) else {
            return false;
        };
        let effects = match self.effects_memo.get(&id) {
            Some(fx) => fx.clone(),
            None => {
                let a = self.term_ids.terms[id as usize].clone();
                let fx = Rc::new(self.ground_effects(&a));
                self.effects_memo.insert(id, fx.clone());
                fx
            }
        };
        self.r.set_ground_action(e, id, effects);
        true
    }

    /// The number of a ground, resolved term (the same for equal terms).
    fn term_id(&mut self, t: &Term) -> u32 {
        self.term_ids.id(t, &self.b).expect("a ground term")
    }

    /// The fluents a ground action terminates and initiates, whatever the state: effect
    /// axioms whose static conditions hold (fluent conditions are assumed to hold, which
    /// errs on the side of seeing a threat).
    fn ground_effects(&mut self, action: &Term) -> GroundEffects {
        let mut out = GroundEffects::default();
        let mut env = std::mem::take(&mut self.env);
        for &ax_id in self.theory.effects_of(action) {
            let ax = &self.theory.effects[ax_id];
            if !self.determined[ax_id] {
                out.open = true;
                continue;
            }
            env.reset(ax.nvars);
            if !ec_logic::bindings::match_ground(&ax.action, &mut env, action) {
                continue;
            }
            let mark = self.b.mark();
            if self.statics_hold(&ax.body, &mut env) {
                let f = self.b.instantiate(&ax.fluent, &mut env);
                let f = self.b.resolve(&f);
                let id = self.term_id(&f);
                match ax.kind {
                    EffectKind::Terminates => {
                        out.terminates.push(f);
                        out.terminates_ids.push(id);
                    }
                    EffectKind::Initiates => {
                        out.initiates.push(f);
                        out.initiates_ids.push(id);
                    }
                }
            }
            self.b.undo(mark);
        }
        self.env = env;
        out.masks = [id_mask(&out.terminates_ids), id_mask(&out.initiates_ids)];
        out
    }

    /// Caches link `l`'s fluent in resolved form once it is ground.
    fn ground_link(&mut self, l: LinkId) -> bool {
        let link = &self.r.links[l as usize];
        if link.ground {
            return true;
        }
        let Some(id) = self.term_ids.id(&link.fluent, &self.b) else {
            return false;
        };
        self.r.set_ground_fluent(l, id);
        true
    }

    /// [`Self::check_pair`] of event `e` with every link, in order (a new event); a pair
    /// of a ground event with known effects and a ground link is decided here.
    fn check_event(&mut self, e: EventId) {
        let ev = &self.r.events[e as usize];
        if ev.kind == ActionKind::Compound && self.r.is_refined(e) {
            return;
        }
        let at = ev.end;
        // Whether the event is ground with known effects, found at the first link it could
        // affect (as the pair checks would: grounding it proves its effects' conditions).
        let mut closed = None;
        for l in 0..self.r.links.len() as LinkId {
            let link = &self.r.links[l as usize];
            if at == link.from || at == link.to {
                continue;
            }
            let closed = *closed.get_or_insert_with(|| {
                self.ground_event(e)
                    && self.r.events[e as usize]
                        .effects
                        .as_ref()
                        .is_some_and(|fx| !fx.open)
            });
            if !closed {
                self.check_pair(e, l);
                continue;
            }
            let link = &self.r.links[l as usize];
            // A ground link the event's effects do not touch: settled by the masks.
            if link.ground && !self.r.events[e as usize].may_touch(!link.positive, link.term_id) {
                continue;
            }
            if self.ground_link(l) {
                self.check_ground_pair(e, l);
            } else {
                self.check_pair(e, l);
            }
        }
    }

    /// [`Self::check_pair`] of every event with link `l`, in order (a new link), as
    /// [`Self::check_event`] does.
    fn check_link(&mut self, l: LinkId) {
        // The link's grounding does not change during the scan (a pair check undoes the
        // bindings it makes), so it is found once.
        let ground = self.ground_link(l);
        let link = &self.r.links[l as usize];
        let (from, to, id, positive) = (link.from, link.to, link.term_id, link.positive);
        for e in 0..self.r.events.len() as EventId {
            let ev = &self.r.events[e as usize];
            // A closed event whose effects do not touch the ground link: settled by the
            // masks alone (most pairs).
            if ground && !ev.may_touch(!positive, id) {
                continue;
            }
            if ev.end == from
                || ev.end == to
                || ev.kind == ActionKind::Compound && self.r.is_refined(e)
            {
                continue;
            }
            if ground && ev.ground && ev.effects.as_ref().is_some_and(|fx| !fx.open) {
                self.check_ground_pair(e, l);
            } else {
                self.check_pair(e, l);
            }
        }
    }

    /// [`Self::check_pair`] for a ground event whose effects are known and a ground link
    /// (neither ending where the other begins or ends, the event not a refined compound).
    fn check_ground_pair(&mut self, e: EventId, l: LinkId) {
        if self.closed_threat(e, l) == Threat::Yes {
            self.pending.push(Goal::Resolve(e, l));
        }
    }

    /// [`Self::threat`] of a ground event whose effects are known and a ground link: a
    /// threat when the event terminates (initiates) the link's fluent and is not ordered
    /// outside its interval.
    fn closed_threat(&self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.r.events[e as usize];
        let link = &self.r.links[l as usize];
        let effects = ev.effects.as_ref().expect("known effects");
        if !ev.may_touch(!link.positive, link.term_id) {
            return Threat::No;
        }
        let list = if link.positive {
            &effects.terminates_ids
        } else {
            &effects.initiates_ids
        };
        let (at, from, to) = (ev.end, link.from, link.to);
        if list.contains(&link.term_id) && !(self.r.precedes(at, from) || self.r.precedes(to, at)) {
            Threat::Yes
        } else {
            Threat::No
        }
    }

    /// Checks event `e` against link `l`: a threat is to be resolved next (a pending
    /// goal), a possible one is left for when the plan is otherwise complete.
    fn check_pair(&mut self, e: EventId, l: LinkId) {
        self.unsettled = false;
        match self.threat(e, l) {
            Threat::Yes => self.pending.push(Goal::Resolve(e, l)),
            Threat::Maybe => self.maybe.push((l, e)),
            Threat::No if self.unsettled => self.maybe.push((l, e)),
            Threat::No => {}
        }
    }

    /// Whether event `e` may clip (or declip) link `l` inside its interval.
    fn threat(&mut self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.r.events[e as usize];
        if ev.kind == ActionKind::Compound && self.r.is_refined(e) {
            return Threat::No;
        }
        let (at, from, to) = (
            ev.end,
            self.r.links[l as usize].from,
            self.r.links[l as usize].to,
        );
        if at == from || at == to {
            return Threat::No;
        }
        if self.ground_event(e) && self.ground_link(l) {
            return self.ground_threat(e, l);
        }
        self.general_threat(e, l)
    }

    /// [`Self::threat`] when both the action and the fluent are ground: one-sided matching,
    /// no allocation.
    fn ground_threat(&mut self, e: EventId, l: LinkId) -> Threat {
        let ev = &self.r.events[e as usize];
        let link = &self.r.links[l as usize];
        if ev.effects.as_ref().is_some_and(|fx| !fx.open) {
            return self.closed_threat(e, l);
        }
        let key = (ev.term_id, link.term_id, link.positive);
        let (at, from, to) = (ev.end, link.from, link.to);
        let affects = match self.affects_memo.get(&key) {
            Some(&a) => a,
            None => {
                let terms = &self.term_ids.terms;
                let (action, fluent) = (
                    terms[ev.term_id as usize].clone(),
                    terms[link.term_id as usize].clone(),
                );
                let a = self.may_affect(&action, &fluent, link.positive);
                self.affects_memo.insert(key, a);
                a
            }
        };
        if affects && !(self.r.precedes(at, from) || self.r.precedes(to, at)) {
            Threat::Yes
        } else {
            Threat::No
        }
    }

    /// Whether the ground `action` may terminate (`positive`) or initiate the ground
    /// `fluent`: some effect axiom matches both and its static conditions hold.
    fn may_affect(&mut self, action: &Term, fluent: &Term, positive: bool) -> bool {
        let wanted = if positive {
            EffectKind::Terminates
        } else {
            EffectKind::Initiates
        };
        let mut env = std::mem::take(&mut self.env);
        let mut result = false;
        for &ax_id in self.theory.effects_of(action) {
            let ax = &self.theory.effects[ax_id];
            if ax.kind != wanted
                || ax
                    .fluent
                    .functor()
                    .is_some_and(|f| Some(f) != fluent.functor())
            {
                continue;
            }
            env.reset(ax.nvars);
            if !(ec_logic::bindings::match_ground(&ax.action, &mut env, action)
                && ec_logic::bindings::match_ground(&ax.fluent, &mut env, fluent))
            {
                continue;
            }
            let mark = self.b.mark();
            let ok = self.statics_hold(&ax.body, &mut env);
            self.b.undo(mark);
            if ok {
                result = true;
                break;
            }
        }
        self.env = env;
        result
    }

    /// [`Self::threat`] with variables still unbound: a match that needs a binding is a
    /// possible threat (`Maybe`), decided later.
    fn general_threat(&mut self, e: EventId, l: LinkId) -> Threat {
        // The event and the link are borrowed from the residue while the bindings change.
        let Search {
            theory,
            r,
            b,
            env,
            stats,
            unsettled,
            ..
        } = self;
        let (ev, link) = (&r.events[e as usize], &r.links[l as usize]);
        let (at, from, to) = (ev.end, link.from, link.to);
        if at == from || at == to {
            return Threat::No;
        }
        // An event ordered outside the interval is no threat whatever it does: that test
        // first, before matching its effects (the orderings only grow, the matching may
        // bind variables).
        if r.precedes(at, from) || r.precedes(to, at) {
            return Threat::No;
        }
        let (ev, link) = (&r.events[e as usize], &r.links[l as usize]);
        let wanted = if link.positive {
            EffectKind::Terminates
        } else {
            EffectKind::Initiates
        };
        let mut result = Threat::No;
        for &ax_id in theory.effects_of(&ev.action) {
            let ax = &theory.effects[ax_id];
            if ax.kind != wanted {
                continue;
            }
            let mark = b.mark();
            env.reset(ax.nvars);
            let matched = b.unify_pattern(&ax.action, env, &ev.action)
                && b.unify_pattern(&ax.fluent, env, &link.fluent);
            let bound_runtime = b.mark() != mark;
            let verdict = if !matched {
                Threat::No
            } else {
                match (statics_hold(theory, b, stats, &ax.body, env), bound_runtime) {
                    (false, _) => {
                        // Under the open variables: it may hold once they are bound.
                        *unsettled = true;
                        Threat::No
                    }
                    (true, true) => Threat::Maybe,
                    (true, false) => Threat::Yes,
                }
            };
            b.undo(mark);
            if verdict == Threat::Yes {
                result = Threat::Yes;
                break;
            }
            if verdict == Threat::Maybe {
                result = Threat::Maybe;
            }
        }
        result
    }

    /// The plan, if its primitives replay from the initial state to the goal.
    fn finish(&mut self) -> Option<Plan> {
        let order = self.r.linearize();
        let mut rank = vec![0usize; order.len()];
        for (i, t) in order.iter().enumerate() {
            rank[t.0 as usize] = i;
        }
        let events: Vec<PlanEvent> = self
            .r
            .events
            .iter()
            .map(|e| PlanEvent {
                action: self.b.resolve(&e.action),
                start: e.start,
                end: e.end,
                kind: e.kind,
                parent: e.parent,
                abduced: e.abduced,
            })
            .collect();
        let mut primitives: Vec<usize> = (0..events.len())
            .filter(|&i| events[i].kind == ActionKind::Primitive)
            .collect();
        primitives.sort_by_key(|&i| rank[events[i].start.0 as usize]);
        let actions: Vec<Term> = primitives
            .iter()
            .map(|&i| events[i].action.clone())
            .collect();
        let goal: Vec<GoalLiteral> = self
            .goal
            .iter()
            .map(|g| GoalLiteral {
                fluent: self.b.resolve(&g.fluent),
                positive: g.positive,
            })
            .collect();
        // The goal as given: a negated goal's variables are checked by negation as
        // failure (no instance holds), whatever the search bound them to.
        let end =
            ec_logic::narrative::replay(self.theory, &self.initially, &actions, &self.problem_goal)
                .ok()?;
        Some(Plan {
            events,
            orderings: self.r.orderings(),
            order: primitives,
            time_rank: rank,
            goal,
            final_state: end.into_fluents(),
        })
    }
}
