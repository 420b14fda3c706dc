//! Whether a plan of any domain does what it says on a world: `hipawo validate`.
//!
//! The robot starts where the plan says (the world's start unless it gives `from`), with
//! the world's initial task fluents and the plan's `holds`. Each primitive in turn:
//!
//! - a **motion primitive** (`Turn`, `Goto`: the domain's [`jah_domain::Roles`]) must be
//!   executable by its geometry, as docs/file-formats.md defines it
//!   ([`world_model::execution`]); what the domain's L0 theory adds to it (a locked door
//!   cannot be driven through) must hold as well — checked with the robot's pose as the
//!   geometry has it;
//! - **any other primitive** must be executable by the domain's own L0 theory over the
//!   whole world: the body of each of its `Initiates` axioms holds when it happens, and
//!   its effects follow.
//!
//! At the end, every literal of the plan's goal must hold. A world change (a door shut)
//! that became true after some primitive applies from there on: the primitives after it
//! are checked against the world as changed.

use crate::goal::parse_goal;
use crate::plan_file::{Action, PlanFile};
use crate::procedure::{RequestError, start_state};
use crate::state::{TaskState, abstract_state};
use ec_logic::narrative::{self, State};
use ec_logic::{Sym, Term, Theory};
use jah_domain::model::turn_between;
use jah_domain::{Hierarchy, Scope, WorldLevel, WorldModel, read_world_statements};
use world_model::execution::{self, MotionNames, Pose};

/// A plan that executes and reaches its goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Validated {
    /// How many primitives it has.
    pub primitives: usize,
    /// Metres driven.
    pub distance: f64,
    /// The L0 fluents that hold at its end, sorted.
    pub end: Vec<Term>,
}

/// Why a plan does not execute or does not reach its goal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Invalid {
    /// The primitive that fails (the plan's length for the goal).
    pub step: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "primitive {}: {}", self.step, self.message)
    }
}

/// The worlds a plan runs through: the world before any change, then each changed world
/// from the primitive it applies after (ascending).
pub struct Worlds<'a> {
    /// The world the plan starts in (its `start` and `heading` where the plan starts).
    pub first: &'a WorldModel,
    /// `(k, world)`: from primitive `k` on (after the first `k`), `world`.
    pub then: Vec<(usize, &'a WorldModel)>,
}

/// Validates `plan` (of domain `h`) in `worlds`. `Err` is a request the plan's fields do
/// not make (a goal the world cannot state); `Ok(Err(_))` a plan that is not valid.
pub fn validate(
    h: &Hierarchy,
    worlds: &Worlds<'_>,
    plan: &PlanFile,
) -> Result<Result<Validated, Invalid>, RequestError> {
    let model = worlds.first;
    let goal = parse_goal(&plan.goal, model).map_err(|e| RequestError::Goal(e.to_string()))?;
    let l0 = &h.levels[0].theory;
    for (lit, text) in goal.literals.iter().zip(&goal.literal_texts) {
        let (name, arity) = lit.fluent.functor().expect("a goal literal is a fluent");
        if l0.kind_of(name, arity) != Some(ec_logic::NameKind::Fluent) {
            return Err(RequestError::Goal(format!(
                "goal `{text}`: `{name}/{arity}` is not a fluent of domain `{}`'s L0 theory, whose final state is checked",
                h.name
            )));
        }
    }
    let start = plan_start(h, model, plan)?;
    let mut replay = Replay::new(h, model, &start)?;
    let mut next_change = 0;
    for (i, p) in plan.primitives.iter().enumerate() {
        while next_change < worlds.then.len() && worlds.then[next_change].0 <= i {
            replay.change_world(worlds.then[next_change].1)?;
            next_change += 1;
        }
        if let Err(message) = replay.step(p) {
            return Ok(Err(Invalid { step: i, message }));
        }
    }
    if let Some(g) = replay.state.unsatisfied(&goal.literals) {
        return Ok(Err(Invalid {
            step: plan.primitives.len(),
            message: format!(
                "the plan executes but `{}{}` does not hold at its end",
                if g.positive { "" } else { "not " },
                crate::goal::written(&g.fluent)
            ),
        }));
    }
    Ok(Ok(Validated {
        primitives: plan.primitives.len(),
        distance: replay.distance,
        end: replay.state.sorted(),
    }))
}

/// Where `plan` starts in `model` (whose start the caller has set to the plan's `from`):
/// the world's task fluents and the plan's `holds`.
pub(crate) fn plan_start(
    h: &Hierarchy,
    model: &WorldModel,
    plan: &PlanFile,
) -> Result<TaskState, RequestError> {
    let holds = plan
        .holds
        .iter()
        .map(|f| {
            ec_logic::ground::parse_ground_atom(f)
                .map_err(|e| RequestError::State(format!("`{f}` in `holds`: {}", e.message)))
        })
        .collect::<Result<Vec<Term>, _>>()?;
    start_state(h, model, &holds)
}

/// Primitives executed one after another on a world: by their geometry and the domain's
/// L0 theory, as [`validate`] checks them.
pub(crate) struct Replay<'a> {
    h: Hierarchy,
    world: &'a WorldModel,
    /// The L0 nodes whose facts the theory holds, ascending (`None`: every node).
    nodes: Option<Vec<u32>>,
    theory: Theory,
    /// The names of the domain's motion primitives and heading fluent.
    motion: MotionSyms,
    /// The L0 fluents that hold.
    pub state: State,
    pose: Pose,
    start: TaskState,
    /// Metres driven.
    pub distance: f64,
}

impl<'a> Replay<'a> {
    /// At `start` in `model`, the theory holding the facts of every node.
    pub fn new(
        h: &Hierarchy,
        model: &'a WorldModel,
        start: &TaskState,
    ) -> Result<Replay<'a>, RequestError> {
        Replay::around(h, model, start, None)
    }

    /// At `start` in `model`, the theory holding the facts of `nodes` (ascending) only, or
    /// of every node: a primitive that needs a fact of another node fails, as it would if
    /// the fact did not hold.
    pub fn around(
        h: &Hierarchy,
        model: &'a WorldModel,
        start: &TaskState,
        nodes: Option<Vec<u32>>,
    ) -> Result<Replay<'a>, RequestError> {
        let statements = read_world_statements(h, model).map_err(RequestError::World)?;
        let h = h.with_facts(&statements.facts);
        let theory = world_theory(&h, model, start, nodes.as_deref())?;
        let state = State::new(abstract_state(&h, model, 0, start));
        Ok(Replay {
            pose: Pose {
                node: start.node as usize,
                heading: model.heading + start.heading as f64,
            },
            motion: MotionSyms::of(&h.roles),
            h,
            world: model,
            nodes,
            theory,
            state,
            start: start.clone(),
            distance: 0.0,
        })
    }

    /// From here on, the world is `world` (the same world changed).
    pub fn change_world(&mut self, world: &'a WorldModel) -> Result<(), RequestError> {
        // The robot where it is, facing where it faces: the theory's turns are those
        // from its pose.
        let here = self.task_state();
        self.world = world;
        self.theory = world_theory(&self.h, world, &here, self.nodes.as_deref())?;
        Ok(())
    }

    /// From here on, the world is `world` (the same world changed) and the theory holds
    /// the facts of `nodes` (ascending) only.
    pub fn change_world_around(
        &mut self,
        world: &'a WorldModel,
        nodes: Vec<u32>,
    ) -> Result<(), RequestError> {
        self.nodes = Some(nodes);
        self.change_world(world)
    }

    /// The theory holds the facts of `nodes` too, from `at` on (where the replay goes
    /// back to: the turns the theory knows are those from the robot's pose there).
    pub fn widen(&mut self, nodes: &[u32], at: &Mark) -> Result<(), RequestError> {
        self.restore(at);
        let Some(have) = &self.nodes else {
            return Ok(());
        };
        if nodes.iter().all(|n| have.binary_search(n).is_ok()) {
            return Ok(());
        }
        let mut all = have.clone();
        all.extend_from_slice(nodes);
        all.sort_unstable();
        all.dedup();
        self.nodes = Some(all);
        self.change_world(self.world)
    }

    /// Where the replay is: to come back to with [`Replay::restore`].
    pub fn mark(&self) -> Mark {
        Mark {
            state: self.state.clone(),
            pose: self.pose,
            distance: self.distance,
        }
    }

    /// Back to `mark` (of this replay, on the world it has now).
    pub fn restore(&mut self, mark: &Mark) {
        self.state = mark.state.clone();
        self.pose = mark.pose;
        self.distance = mark.distance;
    }

    /// The robot's state at `mark`.
    pub fn task_state_at(&self, mark: &Mark) -> TaskState {
        TaskState::after(
            &self.start,
            &mark.state.sorted(),
            &self.h.roles,
            self.world,
            &self.h.levels[0].theory,
        )
    }

    /// The robot's state: where it is and the task fluents that hold.
    pub fn task_state(&self) -> TaskState {
        TaskState::after(
            &self.start,
            &self.state.sorted(),
            &self.h.roles,
            self.world,
            &self.h.levels[0].theory,
        )
    }

    /// `p`, a turn of the domain toward an adjacent node, as the robot's heading now needs
    /// it: the same target, the direction and angle from where it faces. `None` for
    /// another primitive, or a node not adjacent.
    pub fn aimed_turn(&self, p: &Term) -> Option<Term> {
        let m = &self.motion;
        if p.functor()? != (m.turn, 3) {
            return None;
        }
        let from = self.pose.node as u32;
        let to = p.args()[0]
            .as_sym()
            .and_then(|s| self.world.levels[0].find_sym(s))?;
        if !self.world.edges[from as usize].iter().any(|e| e.0 == to) {
            return None;
        }
        let heading = m.heading_in(&self.state)?;
        let (lr, r) = turn_between(heading, self.world.heading_toward(from, to));
        Some(m.turn(p.args()[0].clone(), lr, r))
    }

    /// Executes `p`; what is wrong if it cannot be.
    pub fn step(&mut self, p: &Action) -> Result<(), String> {
        let Some(action) = p.term() else {
            return Err(format!(
                "`{}`: an argument is not an integer or a name",
                p.action
            ));
        };
        self.step_term(&action)
    }

    /// [`Replay::step`] of a primitive given as a term.
    pub fn step_term(&mut self, action: &Term) -> Result<(), String> {
        use world_model::execution::{Arg, Primitive};
        let Some((name, _)) = action.functor() else {
            return Err(format!("`{action}` is not an action"));
        };
        let primitive = Primitive {
            action: name.as_str().to_owned(),
            args: action
                .args()
                .iter()
                .map(|a| match (a.as_int(), a.as_sym()) {
                    (Some(i), _) => Ok(Arg::Number(i as f64)),
                    (_, Some(s)) => Ok(Arg::Name(s.as_str().to_owned())),
                    _ => Err(format!(
                        "`{action}`: an argument is not an integer or a name"
                    )),
                })
                .collect::<Result<_, _>>()?,
        };
        self.step_checked(action, &primitive)
    }

    fn step_checked(
        &mut self,
        action: &Term,
        primitive: &world_model::execution::Primitive,
    ) -> Result<(), String> {
        let h = &self.h;
        let names = MotionNames {
            turn: &h.roles.turn,
            goto: &h.roles.goto,
        };
        let checked = match execution::step(&self.world.world, self.pose, primitive, names)? {
            Some((after, metres)) => {
                let theory_action = motion_in_theory(
                    &self.motion,
                    self.world,
                    &mut self.state,
                    action,
                    self.pose.node as u32,
                );
                self.distance += metres;
                self.pose = after;
                theory_action
            }
            None => action.clone(),
        };
        match self.theory.action_kind(&checked) {
            Some(ec_logic::ActionKind::Primitive) => {}
            Some(ec_logic::ActionKind::Compound) => {
                return Err(format!("`{action}` is a compound action, not executable"));
            }
            None => {
                return Err(format!(
                    "`{action}` is not a primitive action of domain `{}`'s L0 theory",
                    h.name
                ));
            }
        }
        if narrative::execute(&self.theory, &mut self.state, &checked)? {
            Ok(())
        } else {
            Err(format!(
                "`{action}` is not executable here: {}",
                failed_precondition(&self.theory, &self.state, &checked)
            ))
        }
    }
}

/// A point of a [`Replay`].
pub(crate) struct Mark {
    state: State,
    pose: Pose,
    distance: f64,
}

/// The domain's L0 theory with the facts of `nodes` (ascending; every node if `None`),
/// the robot at `state`: those of the statics its effect axioms read, all that executing
/// a primitive looks up.
fn world_theory(
    h: &Hierarchy,
    model: &WorldModel,
    state: &TaskState,
    nodes: Option<&[u32]>,
) -> Result<Theory, RequestError> {
    let whole = Scope::whole_level(model, WorldLevel::Nodes);
    let scope = Scope {
        node: state.node,
        heading: state.heading,
        object: Sym::new(&h.roles.object),
        elements: nodes.map_or(whole.elements.clone(), <[u32]>::to_vec),
        only: Some(h.levels[0].theory.statics_read_by_effects()),
        ..whole
    };
    jah_domain::update_domain_theory(&h.levels[0].theory, model, &scope)
        .map(|(t, _)| t)
        .ok_or_else(|| RequestError::State("the world's facts could not be made".into()))
}

/// The theory's form of motion primitive `action` (checked by its geometry) from node
/// `from`: a turn toward N by the theory's own rotation, a move by the theory's distance;
/// before a move the theory's heading is set to the bearing it faces (the geometry has
/// checked it within 1°).
fn motion_in_theory(
    m: &MotionSyms,
    model: &WorldModel,
    state: &mut State,
    action: &Term,
    from: u32,
) -> Term {
    let Some(to) = action
        .args()
        .first()
        .and_then(Term::as_sym)
        .and_then(|s| model.levels[0].find_sym(s))
    else {
        return action.clone();
    };
    let bearing = model.heading_toward(from, to);
    let heading_now = m.heading_in(state);
    if action.functor().is_some_and(|(f, _)| f == m.turn) {
        let (lr, r) = turn_between(heading_now.unwrap_or(bearing), bearing);
        return m.turn(action.args()[0].clone(), lr, r);
    }
    // A move: the heading as the theory has it for facing `to`.
    if heading_now.is_some_and(|h| h != bearing) {
        let fluents = state.iter().map(|f| {
            if f.functor() == Some((m.heading, 1)) {
                Term::App(m.heading, [Term::Int(bearing)].into_iter().collect())
            } else {
                f.clone()
            }
        });
        *state = State::new(fluents.collect::<Vec<_>>());
    }
    let cm = model.edges[from as usize]
        .iter()
        .find(|e| e.0 == to)
        .map_or(0, |e| (e.1 * 100.0).round() as i64);
    Term::App(
        m.goto,
        [action.args()[0].clone(), Term::Int(cm)]
            .into_iter()
            .collect(),
    )
}

/// The domain's motion primitives and heading fluent, by their interned names.
struct MotionSyms {
    turn: Sym,
    goto: Sym,
    heading: Sym,
    left: Term,
    right: Term,
}

impl MotionSyms {
    fn of(roles: &jah_domain::Roles) -> MotionSyms {
        MotionSyms {
            turn: Sym::new(&roles.turn),
            goto: Sym::new(&roles.goto),
            heading: Sym::new(&roles.heading),
            left: Term::sym("left"),
            right: Term::sym("right"),
        }
    }

    /// The heading the theory has in `state`.
    fn heading_in(&self, state: &State) -> Option<i64> {
        state
            .iter()
            .find(|f| f.functor() == Some((self.heading, 1)))
            .and_then(|f| f.args()[0].as_int())
    }

    /// `Turn(to, lr, r)`.
    fn turn(&self, to: Term, lr: &str, r: i64) -> Term {
        let lr = if lr == "left" {
            &self.left
        } else {
            &self.right
        };
        Term::App(
            self.turn,
            [to, lr.clone(), Term::Int(r)].into_iter().collect(),
        )
    }
}

/// Which of `action`'s preconditions does not hold in `state`, in words.
fn failed_precondition(theory: &Theory, state: &State, action: &Term) -> String {
    match narrative::unmet_precondition(theory, state, action) {
        Some(origin) => format!("its precondition at {} does not hold", origin.0),
        None => "its preconditions do not hold".into(),
    }
}
