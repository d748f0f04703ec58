//! An interactive episode, as the page plays it: a visitor (or, in watch mode, the
//! built-in planner) chooses the main agent's actions, a helper policy fills the other
//! slot, and a walk goes on by itself, one step per tick, until it arrives. All rules
//! stay in Rust; the UI only renders a [`View`] and sends back one of the [`Choice`]s
//! it was offered.

use crate::agents::{Belief, HelperKind, HelperOptions};
use crate::rollout::{ChooseError, MainKind, Rollout, RolloutConfig, RolloutError, StepRecord};
use crate::task::{Episode, Goal};
use crate::world::{check, Action, AgentId, ContainerClass, FurnId, ObjId, RoomId, Scene, State, Target};
use serde::{Deserialize, Serialize};

/// Something on the floor plan a visitor can click.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "kind", content = "id", rename_all = "lowercase")]
pub enum Entity {
    Room(RoomId),
    Furniture(FurnId),
    Object(ObjId),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct Choice {
    pub label: String,
    pub action: Action,
}

mod belief;
mod guess;
mod partner;
mod recording;
mod replay;
mod seat;
mod shadow;
mod view;
pub use belief::{BeliefSummary, BeliefView, CandidateView, LogEntry, ParticleView, PosteriorRow};
pub use guess::{check_guess, GuessClass, GuessContainer, GuessOptions};
pub use recording::{RecordedStep, Recording, RECORDING_FORMAT};
pub use replay::{BeliefPoint, Hypothesis};
pub use seat::Seat;
pub use shadow::HelperSuggestion;
pub use view::{AgentView, ApartmentView, FurnitureView, GoalView, HelperView, LastView, ObjectView, RoomView, SceneView, View};

/// What step back restores: the whole rollout before a step (world, both policies'
/// generators and plans, the helper's particles) and how long the logs were then.
#[derive(Clone)]
struct Undo {
    before: Rollout,
    log_len: usize,
    partner_len: usize,
    f1_len: usize,
    kind: StepKind,
}

/// Where a step's outside input came from (what [`Session::step_back_choice`] undoes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum StepKind {
    /// It played an action chosen just before it.
    Chosen,
    /// It went on with an earlier choice (a walk under way).
    Continued,
    /// No outside input: the planner's step, or the helper seat's warm-up.
    Own,
}

pub struct Session {
    now: Rollout,
    /// One snapshot per played step, newest last.
    undo: Vec<Undo>,
    /// The helper's events in words, newest last.
    log: Vec<LogEntry>,
    /// The main agent's events in words ("walked to the fridge"), newest last: what a
    /// person in the helper seat is told of its partner.
    partner: Vec<LogEntry>,
    /// An action was chosen from outside since the last step.
    chosen: bool,
    /// F1 of the helper's belief against the true goal after each step (teacher view).
    f1: Vec<f64>,
    /// The helper's belief summary at each step (for exported recordings).
    beliefs: Vec<Option<BeliefSummary>>,
    history: Vec<StepRecord>,
    /// The helper policy [`Session::suggest_helper`] asks, following the episode.
    shadow: Option<shadow::Shadow>,
}

impl Session {
    /// An episode with no helper, the visitor playing.
    pub fn new(episode: Episode) -> Result<Self, RolloutError> {
        Session::start(&episode, RolloutConfig::default(), MainKind::External)
    }
    /// An episode with a helper and its settings; `seed` seeds the rollout (see
    /// [`crate::rollout::seeds`]): the same seed is `owah run`'s episode.
    pub fn with_options(episode: Episode, kind: HelperKind, seed: u64, options: HelperOptions) -> Result<Self, RolloutError> {
        Session::start(&episode, RolloutConfig { helper: kind, seed, options, ..Default::default() }, MainKind::External)
    }
    pub fn start(episode: &Episode, cfg: RolloutConfig, main: MainKind) -> Result<Self, RolloutError> {
        Ok(Session {
            now: Rollout::new(episode, main, cfg)?,
            undo: Vec::new(),
            log: Vec::new(),
            partner: Vec::new(),
            chosen: false,
            f1: Vec::new(),
            beliefs: Vec::new(),
            history: Vec::new(),
            shadow: None,
        })
    }
    /// Times every helper decision with `clock` (see [`Session::helper_us`]).
    pub fn set_clock(&mut self, clock: crate::rollout::Clock) {
        self.now = self.now.clone().with_clock(clock);
    }
    /// How long the helper took to decide at the last step, µs (with a clock).
    pub fn helper_us(&self) -> Option<f64> {
        self.now.helper_us()
    }
    /// Watch mode on or off: the built-in planner plays the main agent.
    pub fn set_autopilot(&mut self, on: bool) {
        self.now.set_main(if on { MainKind::Planner } else { MainKind::External });
    }
    pub fn autopilot(&self) -> bool {
        self.now.main_kind() == MainKind::Planner
    }
    pub fn rollout(&self) -> &Rollout {
        &self.now
    }
    pub fn helper_kind(&self) -> HelperKind {
        self.now.helper_kind()
    }
    pub fn seed(&self) -> u64 {
        self.now.config().seed
    }
    pub fn max_steps(&self) -> u32 {
        self.now.config().max_steps
    }
    pub fn episode(&self) -> &Episode {
        self.now.episode()
    }
    pub fn state(&self) -> &State {
        self.now.state()
    }
    pub fn scene(&self) -> &Scene {
        self.now.scene()
    }
    fn goal(&self) -> &Goal {
        &self.episode().goal
    }
    pub fn history(&self) -> &[StepRecord] {
        &self.history
    }
    pub fn success(&self) -> bool {
        self.now.success()
    }
    pub fn finished(&self) -> bool {
        self.now.finished()
    }
    /// Whether the next tick plays a step: a chosen action is still being carried out,
    /// or no seat waits for a choice (always in watch mode with a helper policy).
    pub fn busy(&self) -> bool {
        !self.finished() && self.now.awaiting().is_none()
    }

    /// Whether a person or a script plays the helper seat.
    pub fn external_helper(&self) -> bool {
        self.now.external_helper()
    }

    /// The actions that make sense for the main agent at `e` right now.
    pub fn options(&self, e: Entity) -> Vec<Choice> {
        self.options_for(AgentId::Main, e)
    }

    /// The actions that make sense for the helper at `e` right now (external helper).
    pub fn helper_options(&self, e: Entity) -> Vec<Choice> {
        self.options_for(AgentId::Helper, e)
    }

    /// The actions that make sense for agent `me` at `e` right now.
    fn options_for(&self, me: AgentId, e: Entity) -> Vec<Choice> {
        let sc = self.scene();
        let mut v = Vec::new();
        let mut push = |label: String, action: Action| {
            if check(sc, self.state(), me, &action).is_ok() {
                v.push(Choice { label, action });
            }
        };
        let held: Vec<ObjId> = self.state().hands(me).into_iter().flatten().collect();
        let near = self.state().agent(me).near;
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
                if self.state().place(o).and_then(|p| p.furniture()) != near || near.is_none() {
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

    /// What the built-in planner would do next as the main agent, as the entity to click
    /// and the menu choice to take there (a simulated participant drives the page with
    /// it); `None` when the episode is over or its action is on no menu. `seed` seeds the
    /// planner (a new one each call: it replans from the state).
    pub fn suggest(&self, seed: u64) -> Option<(Entity, Choice)> {
        if self.finished() {
            return None;
        }
        let mut p = crate::agents::PlannerAgent::main(self.goal().clone(), seed);
        let obs = crate::agents::Observation { scene: self.scene(), state: self.state(), me: AgentId::Main, own_last: None, other_last: None };
        let a = crate::agents::Policy::act(&mut p, &obs);
        let e = match a {
            Action::Walktowards { target: Target::Room(r) } => Entity::Room(r),
            Action::Walktowards { target: Target::Furniture(f) } => Entity::Furniture(f),
            Action::Walktowards { target: Target::Object(o) } | Action::Grab { obj: o } => Entity::Object(o),
            Action::Open { furniture: f } | Action::Close { furniture: f } | Action::Putback { furniture: f, .. } | Action::Putin { furniture: f, .. } => Entity::Furniture(f),
            _ => return None,
        };
        let c = self.options(e).into_iter().find(|c| c.action == a)?;
        Some((e, c))
    }

    /// Queues the main agent's next action; refused (with the reason) if it cannot be
    /// done now or the planner plays the main agent.
    pub fn choose(&mut self, a: Action) -> Result<(), ChooseError> {
        self.now.choose(a)?;
        self.chosen = true;
        Ok(())
    }

    /// Queues the helper's next action (external helper; [`Action::Noop`] waits a step);
    /// refused (with the reason) if it cannot be done now.
    pub fn choose_helper(&mut self, a: Action) -> Result<(), ChooseError> {
        self.now.choose_helper(a)?;
        self.chosen = true;
        Ok(())
    }

    /// Queues a recorded helper action as it was played (see `Rollout::replay_helper`).
    pub(super) fn replay_helper(&mut self, a: Action) -> Result<(), ChooseError> {
        self.now.replay_helper(a)?;
        self.chosen = true;
        Ok(())
    }

    /// Cancels a walk in progress (of either seat played from outside).
    pub fn cancel(&mut self) {
        self.now.cancel();
        self.now.cancel_helper();
    }

    /// Plays one step if no seat waits for a choice; the world waits otherwise.
    pub fn tick(&mut self) -> Option<&StepRecord> {
        if self.finished() {
            self.cancel();
            return None;
        }
        if self.now.awaiting().is_some() {
            return None;
        }
        // The outside seat's input is played unless the helper seat is in its warm-up.
        let played = self.now.pending().is_some() || self.now.pending_helper().is_some() && self.state().step >= crate::task::WARMUP;
        let kind = match (played, self.chosen) {
            (false, _) => StepKind::Own,
            (true, true) => StepKind::Chosen,
            (true, false) => StepKind::Continued,
        };
        let before = Undo { before: self.now.clone(), log_len: self.log.len(), partner_len: self.partner.len(), f1_len: self.f1.len(), kind };
        let rec = self.now.step().ok()?;
        if played {
            self.chosen = false;
        }
        self.undo.push(before);
        let [main, helper] = rec.actions;
        let [main_out, helper_out] = rec.outcomes;
        self.history.push(rec);
        self.note_main(main, main_out);
        self.note_helper(helper, helper_out);
        self.history.last()
    }

    /// Undoes the last step exactly: the world, both policies and the helper's belief are
    /// as they were before it, so the next step is the same step again. The mode (watch
    /// or play) stays as it is now; a walk that was under way stops. Returns false at
    /// the start.
    pub fn step_back(&mut self) -> bool {
        let Some(u) = self.undo.pop() else { return false };
        let main = self.now.main_kind();
        self.now = u.before;
        self.now.set_main(main);
        self.cancel();
        self.chosen = false;
        self.log.truncate(u.log_len);
        self.partner.truncate(u.partner_len);
        self.history.pop();
        self.f1.truncate(u.f1_len);
        self.beliefs.truncate(self.history.len());
        self.rewind_shadow();
        true
    }

    /// Undoes the last choice made from outside: every step back to the one that played
    /// it (a whole walk, or one action), so the world is as it was when it was chosen. A
    /// step nobody chose (watch mode, the warm-up) is undone alone. Returns the steps
    /// undone.
    pub fn step_back_choice(&mut self) -> u32 {
        let mut n = 0;
        while let Some(kind) = self.undo.last().map(|u| u.kind) {
            if n > 0 && kind != StepKind::Continued && kind != StepKind::Chosen {
                break;
            }
            self.step_back();
            n += 1;
            if kind != StepKind::Continued {
                break;
            }
        }
        n
    }

    /// The helper's belief after its last decision (NOPA-family helpers).
    pub fn belief(&self) -> Option<Belief> {
        self.now.belief()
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
