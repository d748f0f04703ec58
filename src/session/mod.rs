//! An interactive episode, as the page plays it: a visitor (or, in watch mode, the
//! built-in planner) chooses the main agent's actions, a helper policy fills the other
//! slot, and a walk goes on by itself, one step per tick, until it arrives. All rules
//! stay in Rust; the UI only renders a [`View`] and sends back one of the [`Choice`]s
//! it was offered.

use crate::agents::{make_helper_with, Belief, HelperKind, HelperOptions, Observation, OracleGoal, PlannerAgent, Policy};
use crate::eval::WARMUP;
use crate::task::{Episode, Goal};
use crate::world::{
    check, step_mut, Action, AgentId, ContainerClass, Effect, FurnId, ObjId, Outcome, RoomId,
    Scene, State, Target,
};
use serde::{Deserialize, Serialize};

/// Something on the floor plan a visitor can click.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "id", rename_all = "lowercase")]
pub enum Entity {
    Room(RoomId),
    Furniture(FurnId),
    Object(ObjId),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Choice {
    pub label: String,
    pub action: Action,
}

pub use crate::eval::StepRecord;

mod belief;
mod recording;
mod view;
pub use belief::{BeliefSummary, BeliefView, CandidateView, LogEntry, ParticleView, PosteriorRow};
pub use recording::{RecordedStep, Recording, RECORDING_FORMAT};
pub use view::{AgentView, ApartmentView, FurnitureView, GoalView, LastView, ObjectView, RoomView, View};

pub struct Session {
    episode: Episode,
    state: State,
    helper: Box<dyn Policy>,
    helper_kind: HelperKind,
    helper_seed: u64,
    options: HelperOptions,
    /// The helper's events in words, newest last.
    log: Vec<LogEntry>,
    /// F1 of the helper's belief against the true goal after each step (teacher view).
    f1: Vec<f64>,
    /// The helper's belief summary at each step (for exported recordings).
    beliefs: Vec<Option<BeliefSummary>>,
    /// Watch mode: the built-in planner plays the main agent.
    autopilot: Option<PlannerAgent>,
    /// The main agent's chosen action; a walk stays here until it arrives or fails.
    pending: Option<Action>,
    last: [Option<(Action, Outcome)>; 2],
    history: Vec<StepRecord>,
    /// Step limit of O-WAH episodes.
    pub max_steps: u32,
}

pub use crate::eval::MAX_STEPS;

impl Session {
    pub fn new(episode: Episode) -> Self {
        Session::with_helper(episode, HelperKind::None, 0)
    }
    /// An episode with a helper; `seed` seeds the helper's (and autopilot's) planner.
    pub fn with_helper(episode: Episode, kind: HelperKind, seed: u64) -> Self {
        Session::with_options(episode, kind, seed, HelperOptions::default())
    }
    /// As `with_helper`, with NOPA-family settings overridden (the page's sliders).
    pub fn with_options(episode: Episode, kind: HelperKind, seed: u64, options: HelperOptions) -> Self {
        let state = episode.init.clone();
        // Only the HP_GT oracle reads the goal; `make_helper_with` hands it to no one else.
        let helper = make_helper_with(kind, &options, &episode.scene, &episode.init, &OracleGoal(episode.goal.clone()), seed);
        Session {
            episode,
            state,
            helper,
            helper_kind: kind,
            helper_seed: seed,
            options,
            log: Vec::new(),
            f1: Vec::new(),
            beliefs: Vec::new(),
            autopilot: None,
            pending: None,
            last: [None, None],
            history: Vec::new(),
            max_steps: MAX_STEPS,
        }
    }
    /// Watch mode on or off: the built-in planner plays the main agent.
    pub fn set_autopilot(&mut self, on: bool, seed: u64) {
        self.pending = None;
        self.autopilot = on.then(|| PlannerAgent::main(self.episode.goal.clone(), seed));
    }
    pub fn autopilot(&self) -> bool {
        self.autopilot.is_some()
    }
    pub fn helper_kind(&self) -> HelperKind {
        self.helper_kind
    }
    pub fn episode(&self) -> &Episode {
        &self.episode
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn scene(&self) -> &Scene {
        &self.episode.scene
    }
    fn goal(&self) -> &Goal {
        &self.episode.goal
    }
    pub fn history(&self) -> &[StepRecord] {
        &self.history
    }
    pub fn success(&self) -> bool {
        self.goal().is_satisfied(self.scene(), &self.state)
    }
    pub fn finished(&self) -> bool {
        self.success() || self.state.step >= self.max_steps
    }
    /// Whether a chosen action is still being carried out (always, in watch mode).
    pub fn busy(&self) -> bool {
        !self.finished() && (self.pending.is_some() || self.autopilot.is_some())
    }

    /// The actions that make sense for the main agent at `e` right now.
    pub fn options(&self, e: Entity) -> Vec<Choice> {
        let sc = self.scene();
        let me = AgentId::Main;
        let mut v = Vec::new();
        let mut push = |label: String, action: Action| {
            if check(sc, &self.state, me, &action).is_ok() {
                v.push(Choice { label, action });
            }
        };
        let held: Vec<ObjId> = self.state.hands(me).into_iter().flatten().collect();
        let near = self.state.agent(me).near;
        match e {
            Entity::Room(r) => push(format!("Walk to the {}", self.room_label(r)), Action::Walktowards { target: Target::Room(r) }),
            Entity::Furniture(f) => {
                let name = self.furniture_label(f);
                if near != Some(f) {
                    push(format!("Walk to the {name}"), Action::Walktowards { target: Target::Furniture(f) });
                }
                push(format!("Open the {name}"), Action::Open { furniture: f });
                push(format!("Close the {name}"), Action::Close { furniture: f });
                for &o in &held {
                    let on = self.object_label(o);
                    push(format!("Put the {on} on the {name}"), Action::Putback { obj: o, furniture: f });
                    push(format!("Put the {on} in the {name}"), Action::Putin { obj: o, furniture: f });
                }
            }
            Entity::Object(o) => {
                let name = self.object_label(o);
                if self.state.place(o).and_then(|p| p.furniture()) != near || near.is_none() {
                    push(format!("Walk to the {name}"), Action::Walktowards { target: Target::Object(o) });
                }
                push(format!("Grab the {name}"), Action::Grab { obj: o });
                if let (Some(f), true) = (near, held.contains(&o)) {
                    let fname = self.furniture_label(f);
                    push(format!("Put the {name} on the {fname}"), Action::Putback { obj: o, furniture: f });
                    push(format!("Put the {name} in the {fname}"), Action::Putin { obj: o, furniture: f });
                }
            }
        }
        v
    }

    /// Queues the main agent's next action; refused (with the reason) if it cannot be done now.
    pub fn choose(&mut self, a: Action) -> Result<(), crate::world::Failure> {
        check(self.scene(), &self.state, AgentId::Main, &a)?;
        self.pending = Some(a);
        Ok(())
    }

    /// Cancels a walk in progress.
    pub fn cancel(&mut self) {
        self.pending = None;
    }

    /// Plays one step if the main agent has something to do; the world waits otherwise.
    pub fn tick(&mut self) -> Option<&StepRecord> {
        if self.finished() {
            self.pending = None;
            return None;
        }
        let obs = |me: AgentId| Observation {
            scene: &self.episode.scene,
            state: &self.state,
            me,
            own_last: self.last[me.index()],
            other_last: self.last[me.other().index()],
        };
        let main = match self.autopilot.as_mut() {
            Some(p) => p.act(&obs(AgentId::Main)),
            None => self.pending?,
        };
        // The original's two warm-up steps: only the main agent acts.
        let helper = if self.state.step < WARMUP { Action::Noop } else { self.helper.act(&obs(AgentId::Helper)) };
        let actions = [main, helper];
        let outcomes = step_mut(&self.episode.scene, &mut self.state, actions);
        self.last = [Some((main, outcomes[0])), Some((helper, outcomes[1]))];
        // A walk continues until it arrives; anything else is done after one step.
        if !(main.is_walk() && outcomes[0] == Ok(Effect::Walking)) {
            self.pending = None;
        }
        self.history.push(StepRecord { step: self.state.step, actions, outcomes, hash: self.state.hash_hex() });
        self.note_helper(helper, outcomes[1]);
        self.history.last()
    }

    /// Plays one step with the main agent's action given (replaying a recording).
    fn tick_forced(&mut self, main: Action) -> Option<&StepRecord> {
        let auto = self.autopilot.take();
        self.pending = Some(main);
        let r = self.tick().is_some();
        self.autopilot = auto;
        if r {
            self.history.last()
        } else {
            None
        }
    }

    /// The helper's belief after its last decision (NOPA-family helpers).
    pub fn belief(&self) -> Option<Belief> {
        self.helper.belief(self.scene())
    }

    pub fn room_label(&self, r: RoomId) -> String {
        self.scene().apartment.room(r).map_or_else(|| format!("room {r}"), |x| x.kind.name().replace("livingroom", "living room"))
    }
    pub fn furniture_label(&self, f: FurnId) -> String {
        furniture_label(self.scene(), f)
    }
    pub fn object_label(&self, o: ObjId) -> String {
        object_label(self.scene(), o)
    }
    /// "walk to the fridge", "grab the plate", …
    pub fn action_text(&self, a: &Action) -> String {
        match *a {
            Action::Noop => "wait".into(),
            Action::Walktowards { target: Target::Room(r) } => format!("walk to the {}", self.room_label(r)),
            Action::Walktowards { target: Target::Furniture(f) } => format!("walk to the {}", self.furniture_label(f)),
            Action::Walktowards { target: Target::Object(o) } => format!("walk to the {}", self.object_label(o)),
            Action::Walktowards { target: Target::Agent(AgentId::Main) } => "walk to the main agent".into(),
            Action::Walktowards { target: Target::Agent(AgentId::Helper) } => "walk to the helper".into(),
            Action::Give { obj } => format!("hand over the {}", self.object_label(obj)),
            Action::Grab { obj } => format!("grab the {}", self.object_label(obj)),
            Action::Open { furniture } => format!("open the {}", self.furniture_label(furniture)),
            Action::Close { furniture } => format!("close the {}", self.furniture_label(furniture)),
            Action::Putback { obj, furniture } => format!("put the {} on the {}", self.object_label(obj), self.furniture_label(furniture)),
            Action::Putin { obj, furniture } => format!("put the {} in the {}", self.object_label(obj), self.furniture_label(furniture)),
        }
    }
}

/// "kitchen table", or "kitchen cabinet 2" when the apartment has several.
pub fn furniture_label(sc: &Scene, f: FurnId) -> String {
    let Some(fu) = sc.apartment.furn(f) else { return format!("furniture {f}") };
    let base = ContainerClass::from_name(&fu.class).map(|c| c.words().to_string()).unwrap_or_else(|| spaced(&fu.class));
    let same = sc.apartment.furniture_named(&fu.class);
    if same.len() > 1 {
        let k = same.iter().position(|x| *x == f).unwrap_or(0) + 1;
        format!("{base} {k}")
    } else {
        base
    }
}

pub fn object_label(sc: &Scene, o: ObjId) -> String {
    if o.index() >= sc.num_objects() {
        return format!("object {o}");
    }
    sc.goal_class(o).map(|g| g.words().0.to_string()).unwrap_or_else(|| spaced(sc.class(o)))
}

fn spaced(class: &str) -> String {
    match class {
        "kitchencounter" => "kitchen counter".into(),
        "tvstand" => "TV stand".into(),
        "bathroomcounter" => "bathroom counter".into(),
        "cellphone" => "cell phone".into(),
        c => c.to_string(),
    }
}
