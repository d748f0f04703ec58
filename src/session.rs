//! An interactive episode, as the page plays it: a visitor (or, in watch mode, the
//! built-in planner) chooses the main agent's actions, a helper policy fills the other
//! slot, and a walk goes on by itself, one step per tick, until it arrives. All rules
//! stay in Rust; the UI only renders a [`View`] and sends back one of the [`Choice`]s
//! it was offered.

use crate::agents::{make_helper_with, Belief, HelperKind, HelperOptions, Observation, OracleGoal, PlannerAgent, Policy};
use crate::eval::WARMUP;
use crate::task::{describe, Episode, Goal};
use crate::world::{
    check, step_mut, Action, AgentId, ContainerClass, Effect, FurnId, ObjId, Outcome, Placement, RoomId,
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

    /// Logs what the helper did, in words, with the share of hypotheses behind it, and
    /// the belief's F1 against the true goal.
    fn note_helper(&mut self, a: Action, out: Outcome) {
        let belief = self.belief();
        self.beliefs.push(belief.as_ref().map(|b| self.summary(b)));
        if let Some(b) = &belief {
            let live: Vec<crate::task::Counts> =
                b.particles.iter().filter(|p| p.alive).map(|p| p.goal.counts(self.scene())).collect();
            let gt = self.goal().counts(self.scene());
            self.f1.push(crate::gpn::metrics::mean_prf(&live, &gt).f1);
        }
        if a == Action::Noop || out.is_err() || a.is_walk() && out != Ok(Effect::Arrived) {
            return;
        }
        let what = match (a, out) {
            (Action::Walktowards { .. }, _) => format!("Helper {}", self.action_text(&a).replacen("walk", "walked", 1)),
            (_, Ok(Effect::Grabbed)) => format!("Helper grabbed the {}", self.object_label(a_obj(&a))),
            (_, Ok(Effect::Put)) => format!("Helper {}", self.action_text(&a)),
            (_, Ok(Effect::Given)) => format!("Helper handed over the {}", self.object_label(a_obj(&a))),
            _ => format!("Helper: {}", self.action_text(&a)),
        };
        let why = belief.as_ref().and_then(|b| b.chosen.as_ref()).map(|c| {
            let pct = (c.p * 100.0).round();
            let class = self.object_label(c.edge.obj());
            match c.edge {
                _ if c.back => format!("putting the {class} back: no hypothesis needs it there"),
                crate::nopa::HelpEdge::Offer(_) => format!("{pct} % of its hypotheses need a {class}, but not where"),
                crate::nopa::HelpEdge::Place(e) => {
                    format!("{pct} % of its hypotheses need a {class} {} the {}", rel_word(e.rel), self.furniture_label(e.furniture))
                }
            }
        });
        let text = match why {
            Some(w) => format!("{what}: {w}."),
            None => format!("{what}."),
        };
        self.log.push(LogEntry { step: self.state.step, text });
    }

    pub fn options_used(&self) -> &HelperOptions {
        &self.options
    }

    /// The episode so far as a replayable recording.
    pub fn recording(&self) -> Recording {
        Recording {
            format: RECORDING_FORMAT.into(),
            helper: self.helper_kind,
            helper_seed: self.helper_seed,
            options: self.options.clone(),
            apartment: self.episode.apartment_id,
            task: self.episode.task,
            seed: self.episode.seed,
            episode_json: serde_json::to_string(&self.episode).unwrap_or_default(),
            steps: self
                .history
                .iter()
                .zip(self.beliefs.iter().chain(std::iter::repeat(&None)))
                .map(|(r, b)| RecordedStep { main: r.actions[0], helper: r.actions[1], hash: r.hash.clone(), belief: b.clone() })
                .collect(),
        }
    }

    /// Replays a recording: the main agent's actions are taken from it, the helper
    /// decides again, and every state hash must match (the error names the first step
    /// that differs). `upto` stops early (stepping back).
    pub fn replay(rec: &Recording, upto: Option<usize>) -> Result<Session, String> {
        if rec.format != RECORDING_FORMAT {
            return Err(format!("recording: format '{}' is not '{RECORDING_FORMAT}'", rec.format));
        }
        rec.options.validate()?;
        let ep: Episode = serde_json::from_str(&rec.episode_json).map_err(|e| format!("recording: episode_json: {e}"))?;
        let mut s = Session::with_options(ep, rec.helper, rec.helper_seed, rec.options.clone());
        let n = upto.unwrap_or(rec.steps.len()).min(rec.steps.len());
        for (i, st) in rec.steps.iter().take(n).enumerate() {
            crate::world::check(s.scene(), &s.state, AgentId::Main, &st.main)
                .map_err(|e| format!("recording: step {}: the main agent's action cannot be done: {e}", i + 1))?;
            let Some(r) = s.tick_forced(st.main) else {
                return Err(format!("recording: step {}: the episode had already ended", i + 1));
            };
            if r.actions[1] != st.helper {
                return Err(format!("recording: step {}: the helper chose {:?}, the recording says {:?}", i + 1, r.actions[1], st.helper));
            }
            if r.hash != st.hash {
                return Err(format!("recording: step {}: state hash {} differs from the recording's {}", i + 1, r.hash, st.hash));
            }
        }
        Ok(s)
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

    /// Everything the page draws, as plain data.
    pub fn view(&self) -> View {
        let sc = self.scene();
        let apt = &sc.apartment;
        let s = &self.state;
        View {
            step: s.step,
            max_steps: self.max_steps,
            success: self.success(),
            finished: self.finished(),
            busy: self.busy(),
            helper: self.helper_kind,
            autopilot: self.autopilot(),
            hash: s.hash_hex(),
            task: self.episode.task.name().into(),
            task_title: self.episode.task.title().into(),
            goal_text: describe(sc, self.goal()),
            goal: (0..self.goal().preds.len())
                .map(|k| {
                    let p = self.goal().preds[k];
                    GoalView {
                        text: format!("{} {} {}", p.obj.words().1, if p.rel == crate::task::Rel::On { "on" } else { "in" }, self.furniture_label(p.container)),
                        have: self.goal().satisfied_count(sc, s, k).min(p.count),
                        need: p.count,
                    }
                })
                .collect(),
            apartment: ApartmentView {
                name: apt.name().into(),
                bounds: apt.bounds().into(),
                rooms: apt
                    .rooms()
                    .iter()
                    .enumerate()
                    .map(|(i, r)| RoomView { id: i as u16, label: self.room_label(RoomId(i as u16)), rect: r.rect.into() })
                    .collect(),
                doors: apt.doors().iter().map(|d| d.at.into()).collect(),
                furniture: apt
                    .furniture()
                    .iter()
                    .enumerate()
                    .map(|(i, f)| {
                        let id = FurnId(i as u16);
                        FurnitureView {
                            id: i as u16,
                            class: f.class.clone(),
                            label: self.furniture_label(id),
                            rect: f.rect.into(),
                            stand: apt.stand(id).into(),
                            openable: f.openable,
                            open: s.is_open(id),
                        }
                    })
                    .collect(),
            },
            objects: sc
                .object_ids()
                .map(|o| ObjectView { id: o.0, class: sc.class(o).into(), label: self.object_label(o), place: s.objects[o.index()] })
                .collect(),
            agents: AgentId::BOTH
                .map(|a| {
                    let st = s.agent(a);
                    AgentView {
                        id: a,
                        pos: st.pos.into(),
                        room: st.room.0,
                        near: st.near.map(|f| f.0),
                        hands: s.hands(a).map(|h| h.map(|o| o.0)),
                        last: self.last[a.index()].map(|(act, out)| LastView {
                            text: self.action_text(&act),
                            ok: out.is_ok(),
                            why: out.err().map(|e| e.to_string()),
                        }),
                    }
                })
                .to_vec(),
        }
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

fn a_obj(a: &Action) -> ObjId {
    match *a {
        Action::Grab { obj } | Action::Putback { obj, .. } | Action::Putin { obj, .. } | Action::Give { obj } => obj,
        _ => ObjId(u16::MAX),
    }
}

fn rel_word(r: crate::task::Rel) -> &'static str {
    if r == crate::task::Rel::On {
        "on"
    } else {
        "in"
    }
}

/// The format tag of exported recordings.
pub const RECORDING_FORMAT: &str = "nopa-recording/1";

/// An exported episode: everything needed to replay it exactly.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recording {
    /// Always [`RECORDING_FORMAT`].
    pub format: String,
    pub helper: HelperKind,
    pub helper_seed: u64,
    #[serde(default)]
    pub options: HelperOptions,
    /// The canonical apartment, task and seed the episode was sampled from, for UIs.
    pub apartment: Option<u32>,
    pub task: crate::task::TaskType,
    pub seed: u64,
    /// The episode file as text: its state holds 64-bit RNG words that JavaScript
    /// numbers cannot carry, and a string survives any JSON tool that re-saves the file.
    pub episode_json: String,
    pub steps: Vec<RecordedStep>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedStep {
    pub main: Action,
    pub helper: Action,
    /// State hash after the step.
    pub hash: String,
    /// What the helper believed when it chose (not needed to replay).
    #[serde(default)]
    pub belief: Option<BeliefSummary>,
}

/// The belief in a few numbers and words, per step of a recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BeliefSummary {
    pub alive: usize,
    pub particles: usize,
    /// The most supported predicates: (text, share of live particles).
    pub top: Vec<(String, f64)>,
    pub chosen: Option<String>,
}

/// The belief panel's data, in words.
#[derive(Clone, Debug, Serialize)]
pub struct BeliefView {
    pub rounds: u32,
    pub alive: usize,
    pub particles: Vec<ParticleView>,
    /// The posterior's most supported predicate counts, best first.
    pub posterior: Vec<PosteriorRow>,
    pub chosen: Option<CandidateView>,
    pub candidates: Vec<CandidateView>,
}
#[derive(Clone, Debug, Serialize)]
pub struct ParticleView {
    pub goal: String,
    pub alive: bool,
    /// The observed main-agent action that rejected it, in words.
    pub rejected_by: Option<String>,
}
#[derive(Clone, Debug, Serialize)]
pub struct PosteriorRow {
    /// Index into the 136 predicates.
    pub pred: usize,
    pub count: u8,
    pub text: String,
    pub p: f64,
}
#[derive(Clone, Debug, Serialize)]
pub struct CandidateView {
    pub text: String,
    pub offer: bool,
    pub back: bool,
    pub p: f64,
    pub l_m: f64,
    pub l_h: f64,
    pub value: f64,
}
#[derive(Clone, Debug, Serialize)]
pub struct LogEntry {
    pub step: u32,
    pub text: String,
}

impl Session {
    fn candidate_view(&self, c: &crate::nopa::Candidate) -> CandidateView {
        let text = match c.edge {
            crate::nopa::HelpEdge::Offer(o) => format!("hand the {} to the main agent", self.object_label(o)),
            crate::nopa::HelpEdge::Place(e) => format!(
                "{} the {} {} the {}",
                if c.back { "put back" } else { "put" },
                self.object_label(e.obj),
                rel_word(e.rel),
                self.furniture_label(e.furniture)
            ),
        };
        CandidateView { text, offer: matches!(c.edge, crate::nopa::HelpEdge::Offer(_)), back: c.back, p: c.p, l_m: c.l_m, l_h: c.l_h, value: c.value }
    }

    fn posterior_rows(&self, b: &Belief, n: usize) -> Vec<PosteriorRow> {
        b.posterior
            .iter()
            .filter_map(|&(pred, count, p)| {
                let (g, c) = crate::task::pred_pair(pred)?;
                let (one, many) = g.words();
                let rel = rel_word(crate::task::Rel::for_container(c));
                let text = format!("{count} {} {rel} the {}", if count == 1 { one } else { many }, c.words());
                Some(PosteriorRow { pred, count, text, p })
            })
            .take(n)
            .collect()
    }

    fn summary(&self, b: &Belief) -> BeliefSummary {
        BeliefSummary {
            alive: b.particles.iter().filter(|p| p.alive).count(),
            particles: b.particles.len(),
            top: self.posterior_rows(b, 5).into_iter().map(|r| (r.text, r.p)).collect(),
            chosen: b.chosen.as_ref().map(|c| self.candidate_view(c).text),
        }
    }

    /// The belief panel (None for helpers without a belief).
    pub fn belief_view(&self) -> Option<BeliefView> {
        let b = self.belief()?;
        Some(BeliefView {
            rounds: b.rounds,
            alive: b.particles.iter().filter(|p| p.alive).count(),
            particles: b
                .particles
                .iter()
                .map(|p| ParticleView {
                    goal: describe(self.scene(), &p.goal),
                    alive: p.alive,
                    rejected_by: p.rejected_by.map(|a| self.action_text(&a)),
                })
                .collect(),
            posterior: self.posterior_rows(&b, 10),
            chosen: b.chosen.as_ref().map(|c| self.candidate_view(c)),
            candidates: b.candidates.iter().take(5).map(|c| self.candidate_view(c)).collect(),
        })
    }

    /// The helper's event log, newest last.
    pub fn log(&self) -> &[LogEntry] {
        &self.log
    }

    /// The belief's F1 against the true goal after each step (teacher view).
    pub fn f1_series(&self) -> &[f64] {
        &self.f1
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

#[derive(Clone, Debug, Serialize)]
pub struct View {
    pub step: u32,
    pub max_steps: u32,
    pub success: bool,
    pub finished: bool,
    pub busy: bool,
    pub helper: HelperKind,
    pub autopilot: bool,
    pub hash: String,
    pub task: String,
    pub task_title: String,
    pub goal_text: String,
    pub goal: Vec<GoalView>,
    pub apartment: ApartmentView,
    pub objects: Vec<ObjectView>,
    pub agents: Vec<AgentView>,
}
#[derive(Clone, Debug, Serialize)]
pub struct GoalView {
    pub text: String,
    pub have: u8,
    pub need: u8,
}
#[derive(Clone, Debug, Serialize)]
pub struct ApartmentView {
    pub name: String,
    pub bounds: [f64; 4],
    pub rooms: Vec<RoomView>,
    pub doors: Vec<[f64; 2]>,
    pub furniture: Vec<FurnitureView>,
}
#[derive(Clone, Debug, Serialize)]
pub struct RoomView {
    pub id: u16,
    pub label: String,
    pub rect: [f64; 4],
}
#[derive(Clone, Debug, Serialize)]
pub struct FurnitureView {
    pub id: u16,
    pub class: String,
    pub label: String,
    pub rect: [f64; 4],
    pub stand: [f64; 2],
    pub openable: bool,
    pub open: bool,
}
#[derive(Clone, Debug, Serialize)]
pub struct ObjectView {
    pub id: u16,
    pub class: String,
    pub label: String,
    pub place: Placement,
}
#[derive(Clone, Debug, Serialize)]
pub struct AgentView {
    pub id: AgentId,
    pub pos: [f64; 2],
    pub room: u16,
    pub near: Option<u16>,
    pub hands: [Option<u16>; 2],
    pub last: Option<LastView>,
}
#[derive(Clone, Debug, Serialize)]
pub struct LastView {
    pub text: String,
    pub ok: bool,
    pub why: Option<String>,
}

