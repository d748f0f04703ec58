//! The one episode loop. Every surface that plays an episode drives a [`Rollout`]: the
//! evaluation (`owah run`, `owah eval`), GPN data generation, the benchmarks, the page's
//! session and the npm package. It owns the episode rules of [`crate::task::rules`]
//! (warm-up, step limit, stuck rule) and derives every random generator from one seed
//! ([`seeds`]), so the same (episode, helper, seed, main) is the same trajectory everywhere.
//!
//! A rollout is plain data that can be cloned: a clone is an exact snapshot (world,
//! both policies' RNGs and plans, GoalInf's particles), which is how the page steps back.

use crate::agents::{make_helper_with, BuildError, Belief, Choice, HelperKind, HelperOptions, NoisyMain, Observation, OracleGoal, PlannerAgent, Policy};
use crate::task::{Episode, MAX_STEPS, STUCK_REPEATS, WARMUP};
use crate::world::{check, step_mut, Action, AgentId, Effect, Failure, Outcome, Scene, State};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How each random generator of a rollout is derived from its seed.
pub mod seeds {
    fn sub(seed: u64, k: u64) -> u64 {
        crate::world::mix64(seed.wrapping_add(k.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
    }
    /// The world's coin for two actions on the same thing (docs/original.md §2.4).
    pub fn conflict(seed: u64) -> u64 {
        sub(seed, 0)
    }
    /// The main agent's planner.
    pub fn main(seed: u64) -> u64 {
        sub(seed, 1)
    }
    /// The helper's own generator.
    pub fn helper(seed: u64) -> u64 {
        sub(seed, 2)
    }
    /// A noisy main agent's subgoal choices (the Boltzmann draws, docs/mains.md).
    pub fn main_noise(seed: u64) -> u64 {
        sub(seed, 3)
    }
    /// A noisy main agent's lapses (whether, which, how long, where to).
    pub fn main_lapse(seed: u64) -> u64 {
        sub(seed, 4)
    }
    /// A simulated participant's noise in the helper seat (a noisy helper's waits), at `step`.
    pub fn seat_noise(seed: u64, step: u32) -> u64 {
        sub(sub(seed, 5), step as u64)
    }
}

/// One played step: the joint action and what came of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct StepRecord {
    /// The step number after this step.
    pub step: u32,
    pub actions: [Action; 2],
    pub outcomes: [Outcome; 2],
    /// State hash after the step.
    pub hash: String,
}

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum End {
    /// The main agent's goal holds.
    Success,
    /// The step limit was reached.
    StepLimit,
    /// The main agent repeated the same grab/put [`STUCK_REPEATS`] times.
    Stuck,
}

/// Why [`Rollout::step`] did not play a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Halt {
    #[error("the episode has ended ({0:?})")]
    Ended(End),
    #[error("the main agent has no action: choose one first")]
    AwaitingInput,
    #[error("the helper has no action: choose one first (or wait)")]
    AwaitingHelper,
}

/// Why a rollout could not be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RolloutError {
    #[error(transparent)]
    Helper(#[from] BuildError),
    #[error("helper speed {0}: {1}")]
    Speed(f64, String),
    #[error("max_steps must be 1–{MAX_STEPS}, not {0}")]
    MaxSteps(u32),
    #[error("main agent '{0}' needs its actions chosen one at a time; to play by itself use planner, boltzmann[:T], distracted[:p] or human[:T,p]")]
    NotAutonomous(MainKind),
    #[error("an external helper is chosen from outside: helper must be 'none', not '{0}'")]
    ExternalHelperKind(HelperKind),
}

/// Who plays the main agent. Written and read as `KIND[:params]` (`planner`,
/// `boltzmann:2`, `human:2,0.1`: [`MainKind::parse`], and `Display` writes the same), in
/// JSON as that string; the noisy kinds stand in for people (docs/mains.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, ts_rs::TS)]
#[ts(type = "\"planner\" | \"external\" | \"boltzmann\" | `boltzmann:${number}` | \"distracted\" | `distracted:${number}` | \"human\" | `human:${number},${number}`")]
pub enum MainKind {
    /// The built-in planner, knowing the goal (evaluation, watch mode).
    #[default]
    Planner,
    /// Actions chosen from outside, one at a time: a visitor, a script, a recording.
    External,
    /// Boltzmann-rational subgoal choice: p ∝ exp(−cost / T), cost in world steps.
    Boltzmann { temperature: f64 },
    /// The planner with lapses (pause, detour, change of mind) at `rate` per step.
    Distracted { rate: f64 },
    /// Both: Boltzmann subgoal choice and lapses.
    Human { temperature: f64, rate: f64 },
}

impl MainKind {
    // The defaults make each noisy main about 20–25 % slower alone than the planner on
    // the validation set, still always succeeding (docs/mains.md has the table).
    /// `boltzmann`'s temperature when none is given, in world steps.
    pub const BOLTZMANN_T: f64 = 10.0;
    /// `distracted`'s lapse rate per step when none is given.
    pub const DISTRACTED_P: f64 = 0.1;
    /// `human`'s temperature and lapse rate when none are given.
    pub const HUMAN_T: f64 = 4.0;
    pub const HUMAN_P: f64 = 0.1;
    /// The accepted forms, for error messages and `--help`.
    pub const FORMS: &'static str = "planner, external, boltzmann[:T], distracted[:p] or human[:T,p]";

    /// Reads `KIND[:params]`: `planner`, `external`, `boltzmann[:T]` (T a finite
    /// number, T > 0), `distracted[:p]` (p in [0, 1)), `human[:T,p]`; without parameters
    /// a noisy kind takes its defaults. The error names the part that is wrong.
    pub fn parse(text: &str) -> Result<MainKind, String> {
        let s = text.trim();
        let (kind, params) = match s.split_once(':') {
            Some((k, p)) => (k.trim(), Some(p.split(',').map(str::trim).collect::<Vec<_>>())),
            None => (s, None),
        };
        let bad = |why: String| format!("main agent '{text}': {why}");
        let number = |what: &str, v: &str| -> Result<f64, String> {
            v.parse::<f64>().map_err(|_| bad(format!("{what} '{v}' is not a number")))
        };
        let temperature = |v: &str| {
            let t = number("temperature", v)?;
            if t.is_finite() && t > 0.0 {
                Ok(t)
            } else {
                Err(bad(format!("temperature {v} must be a finite number > 0 (world steps)")))
            }
        };
        let rate = |v: &str| {
            let p = number("rate", v)?;
            if (0.0..1.0).contains(&p) {
                Ok(p)
            } else {
                Err(bad(format!("rate {v} must be in [0, 1) (lapses per step)")))
            }
        };
        let params = params.as_deref();
        match (kind, params) {
            ("planner", None) => Ok(MainKind::Planner),
            ("external", None) => Ok(MainKind::External),
            ("planner" | "external", Some(_)) => Err(bad(format!("{kind} takes no parameters"))),
            ("boltzmann", None) => Ok(MainKind::Boltzmann { temperature: Self::BOLTZMANN_T }),
            ("boltzmann", Some([t])) => Ok(MainKind::Boltzmann { temperature: temperature(t)? }),
            ("boltzmann", Some(_)) => Err(bad("boltzmann takes one parameter, the temperature T: boltzmann:T".into())),
            ("distracted", None) => Ok(MainKind::Distracted { rate: Self::DISTRACTED_P }),
            ("distracted", Some([p])) => Ok(MainKind::Distracted { rate: rate(p)? }),
            ("distracted", Some(_)) => Err(bad("distracted takes one parameter, the lapse rate p: distracted:p".into())),
            ("human", None) => Ok(MainKind::Human { temperature: Self::HUMAN_T, rate: Self::HUMAN_P }),
            ("human", Some([t, p])) => Ok(MainKind::Human { temperature: temperature(t)?, rate: rate(p)? }),
            ("human", Some(_)) => Err(bad("human takes two parameters, the temperature T and the lapse rate p: human:T,p".into())),
            _ => Err(bad(format!("unknown kind '{kind}': use {}", Self::FORMS))),
        }
    }

    /// Whether it plays by itself (every kind but `external`).
    pub fn autonomous(self) -> bool {
        self != MainKind::External
    }
}

impl std::fmt::Display for MainKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // `{}` of an f64 is the shortest text that reads back as the same number.
        match *self {
            MainKind::Planner => f.write_str("planner"),
            MainKind::External => f.write_str("external"),
            MainKind::Boltzmann { temperature } => write!(f, "boltzmann:{temperature}"),
            MainKind::Distracted { rate } => write!(f, "distracted:{rate}"),
            MainKind::Human { temperature, rate } => write!(f, "human:{temperature},{rate}"),
        }
    }
}

impl std::str::FromStr for MainKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        MainKind::parse(s)
    }
}

impl Serialize for MainKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for MainKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        MainKind::parse(&s).map_err(serde::de::Error::custom)
    }
}

/// A visitor's (or a script's) choices as one seat's policy: the chosen action is
/// played at the next step; a walk goes on by itself until it arrives or fails.
#[derive(Clone, Debug, Default)]
pub struct Visitor {
    pending: Option<Action>,
}

impl Visitor {
    /// Forgets the action once played, unless it is a walk that goes on.
    fn played(&mut self, a: Action, out: Outcome) {
        if !(a.is_walk() && out == Ok(Effect::Walking)) {
            self.pending = None;
        }
    }
}

/// Who fills the helper seat: a policy of the registry, or choices from outside (a
/// person playing the helper, a script). The external seat is never handed the goal:
/// what it is shown is the `Seat`'s (src/session/seat.rs).
#[derive(Clone)]
enum Helper {
    Policy(Box<dyn Policy>),
    External(Visitor),
}

#[derive(Clone)]
enum Main {
    Planner(PlannerAgent),
    Visitor(Visitor),
    Noisy(Box<NoisyMain>),
}

/// Setup of a rollout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(default, deny_unknown_fields)]
pub struct RolloutConfig {
    pub helper: HelperKind,
    /// Seeds every generator (see [`seeds`]).
    pub seed: u64,
    /// Overrides of the helper's settings; options the helper does not take are an error.
    pub options: HelperOptions,
    /// The helper's walking speed in metres per step (the main agent keeps the episode's).
    /// The original's helper walked about 3 m per step (`:3:`, docs/original.md §2.3).
    pub helper_speed: Option<f64>,
    /// Step limit (default [`MAX_STEPS`]; a shorter one for experiments and tests).
    pub max_steps: u32,
    /// The helper's actions are chosen from outside, one at a time
    /// ([`Rollout::choose_helper`]): a person plays the helper. `helper` is then `none`.
    /// The seat waits during the warm-up, as every helper does.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub external_helper: bool,
}

impl Default for RolloutConfig {
    fn default() -> Self {
        RolloutConfig { helper: HelperKind::None, seed: 0, options: HelperOptions::default(), helper_speed: None, max_steps: MAX_STEPS, external_helper: false }
    }
}

/// Counters kept while playing (the evaluation's metrics).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct Tally {
    /// Helper actions other than waiting.
    pub helper_actions: u32,
    /// Helper grabs of an object that was already where some goal predicate wants it.
    pub undone: u32,
    /// Main-agent planner calls (all planners that played the main agent).
    pub main_planner_calls: u32,
}

/// One episode being played.
#[derive(Clone)]
pub struct Rollout {
    ep: Arc<Episode>,
    cfg: RolloutConfig,
    state: State,
    main: Main,
    main_kind: MainKind,
    helper: Helper,
    last: [Option<(Action, Outcome)>; 2],
    repeats: u32,
    end: Option<End>,
    tally: Tally,
    /// Planner calls of main-agent planners replaced by a switch of [`Rollout::set_main`].
    retired_calls: u32,
    clock: Option<Clock>,
    helper_us: Option<f64>,
}

/// A monotonic clock in microseconds (`Instant` natively, `performance.now()` in a
/// browser), for timing the helper's decisions; never part of the trajectory.
pub type Clock = fn() -> f64;

impl Rollout {
    /// Resets to the episode's start. Only HP_GT is handed the goal.
    pub fn new(episode: &Episode, main: MainKind, cfg: RolloutConfig) -> Result<Rollout, RolloutError> {
        Rollout::with_oracle(episode, main, cfg, OracleGoal(episode.goal.clone()))
    }

    /// As [`Rollout::new`], but the helper is built with `oracle` as the goal it may be
    /// handed (the no-peeking test gives every helper a decoy: only HP_GT may change).
    pub fn with_oracle(episode: &Episode, main: MainKind, cfg: RolloutConfig, oracle: OracleGoal) -> Result<Rollout, RolloutError> {
        if !(1..=MAX_STEPS).contains(&cfg.max_steps) {
            return Err(RolloutError::MaxSteps(cfg.max_steps));
        }
        let mut ep = episode.clone();
        if let Some(v) = cfg.helper_speed {
            // The scene refuses a speed that is not a positive number (NaN included).
            if ep.scene.agents[1].speed != v {
                ep = ep.with_speed(AgentId::Helper, v).map_err(|e| RolloutError::Speed(v, e.to_string()))?;
            }
        }
        let mut state = ep.init.clone();
        state.rng = rand_pcg::Pcg32::seed_from_u64(seeds::conflict(cfg.seed));
        let helper = if cfg.external_helper {
            if cfg.helper != HelperKind::None {
                return Err(RolloutError::ExternalHelperKind(cfg.helper));
            }
            cfg.options.check_for(HelperKind::None).map_err(|e| RolloutError::Helper(BuildError::Options(e)))?;
            Helper::External(Visitor::default())
        } else {
            Helper::Policy(make_helper_with(cfg.helper, &cfg.options, &ep.scene, &ep.init, &oracle, seeds::helper(cfg.seed))?)
        };
        let mut r = Rollout {
            main: Main::Visitor(Visitor::default()),
            main_kind: MainKind::External,
            ep: Arc::new(ep),
            cfg,
            state,
            helper,
            last: [None, None],
            repeats: 0,
            end: None,
            tally: Tally::default(),
            retired_calls: 0,
            clock: None,
            helper_us: None,
        };
        r.set_main(main);
        r.end = r.ep.goal.is_satisfied(&r.ep.scene, &r.state).then_some(End::Success);
        Ok(r)
    }

    /// Times every helper decision with `clock` (see [`Rollout::helper_us`]).
    pub fn with_clock(mut self, clock: Clock) -> Self {
        self.clock = Some(clock);
        self
    }
    /// How long the helper took to decide at the last step, in µs (with a clock).
    pub fn helper_us(&self) -> Option<f64> {
        self.helper_us
    }

    /// Switches who plays the main agent (the page's Watch/Play). A new planner always
    /// starts from [`seeds::main`] (a noisy main from [`seeds::main_noise`] and
    /// [`seeds::main_lapse`] too), so watching from step 0 is `owah run`'s episode.
    pub fn set_main(&mut self, kind: MainKind) {
        if self.main_kind == kind {
            return;
        }
        self.retired_calls += self.main_calls();
        let (goal, seed) = (self.ep.goal.clone(), self.cfg.seed);
        let noisy = |choice, rate| Main::Noisy(Box::new(NoisyMain::new(goal.clone(), choice, rate, seeds::main_lapse(seed))));
        self.main = match kind {
            MainKind::Planner => Main::Planner(PlannerAgent::main(goal.clone(), seeds::main(seed))),
            MainKind::External => Main::Visitor(Visitor::default()),
            MainKind::Boltzmann { temperature } => noisy(Choice::Boltzmann { temperature, seed: seeds::main_noise(seed) }, 0.0),
            MainKind::Distracted { rate } => noisy(Choice::Planner { seed: seeds::main(seed) }, rate),
            MainKind::Human { temperature, rate } => noisy(Choice::Boltzmann { temperature, seed: seeds::main_noise(seed) }, rate),
        };
        self.main_kind = kind;
    }

    pub fn main_kind(&self) -> MainKind {
        self.main_kind
    }

    /// Planner calls of the main agent's policy now.
    fn main_calls(&self) -> u32 {
        match &self.main {
            Main::Planner(p) => p.calls,
            Main::Noisy(n) => n.planner_calls(),
            Main::Visitor(_) => 0,
        }
    }

    /// The noisy main agent's lapses so far (`None` for the other kinds).
    pub fn main_lapses(&self) -> Option<crate::agents::Lapses> {
        match &self.main {
            Main::Noisy(n) => Some(n.lapses()),
            _ => None,
        }
    }

    /// The subgoal a Boltzmann-choosing main is carrying out (`None` for other kinds).
    pub fn main_subgoal(&self) -> Option<crate::planner::Subgoal> {
        match &self.main {
            Main::Noisy(n) => n.current_subgoal(),
            _ => None,
        }
    }

    /// Queues the main agent's next action (external main only); refused with the
    /// reason if it cannot be done now.
    pub fn choose(&mut self, a: Action) -> Result<(), ChooseError> {
        let Main::Visitor(v) = &mut self.main else { return Err(ChooseError::PlannerPlays) };
        check(&self.ep.scene, &self.state, AgentId::Main, &a).map_err(ChooseError::Illegal)?;
        v.pending = Some(a);
        Ok(())
    }

    /// Drops the queued action (stops a walk in progress).
    pub fn cancel(&mut self) {
        if let Main::Visitor(v) = &mut self.main {
            v.pending = None;
        }
    }

    /// The queued main-agent action, if any (external main).
    pub fn pending(&self) -> Option<Action> {
        match &self.main {
            Main::Visitor(v) => v.pending,
            Main::Planner(_) | Main::Noisy(_) => None,
        }
    }

    /// Queues the helper's next action (external helper only; [`Action::Noop`] waits a
    /// step); refused with the reason if it cannot be done now. Chosen during the warm-up,
    /// it waits until the warm-up is over.
    pub fn choose_helper(&mut self, a: Action) -> Result<(), ChooseError> {
        let Helper::External(v) = &mut self.helper else { return Err(ChooseError::HelperPolicyPlays(self.cfg.helper)) };
        check(&self.ep.scene, &self.state, AgentId::Helper, &a).map_err(ChooseError::Illegal)?;
        v.pending = Some(a);
        Ok(())
    }

    /// Queues the helper's recorded action as it was played, failed or not (replaying a
    /// recording: a walk towards an object the other agent took meanwhile failed then, and
    /// must fail again; the state hashes check the rest). External helper only.
    pub(crate) fn replay_helper(&mut self, a: Action) -> Result<(), ChooseError> {
        let Helper::External(v) = &mut self.helper else { return Err(ChooseError::HelperPolicyPlays(self.cfg.helper)) };
        v.pending = Some(a);
        Ok(())
    }

    /// Drops the helper's queued action (external helper).
    pub fn cancel_helper(&mut self) {
        if let Helper::External(v) = &mut self.helper {
            v.pending = None;
        }
    }

    /// The helper's queued action, if any (external helper).
    pub fn pending_helper(&self) -> Option<Action> {
        match &self.helper {
            Helper::External(v) => v.pending,
            Helper::Policy(_) => None,
        }
    }

    /// Whether the helper seat is played from outside ([`RolloutConfig::external_helper`]).
    pub fn external_helper(&self) -> bool {
        matches!(self.helper, Helper::External(_))
    }

    /// The seat whose action the next step waits for (an external seat with nothing
    /// queued; the helper seat not during the warm-up), or `None` if a step can be played.
    pub fn awaiting(&self) -> Option<AgentId> {
        if matches!(&self.main, Main::Visitor(v) if v.pending.is_none()) {
            return Some(AgentId::Main);
        }
        match &self.helper {
            Helper::External(v) if v.pending.is_none() && self.state.step >= WARMUP => Some(AgentId::Helper),
            _ => None,
        }
    }

    /// Plays one joint step: the main agent's action, the helper's (waiting during the
    /// warm-up), the world's transition, then the episode rules.
    pub fn step(&mut self) -> Result<StepRecord, Halt> {
        if let Some(e) = self.end {
            return Err(Halt::Ended(e));
        }
        // Both seats' inputs are checked before any policy acts, so a halted step leaves
        // every planner as it was.
        match self.awaiting() {
            Some(AgentId::Main) => return Err(Halt::AwaitingInput),
            Some(AgentId::Helper) => return Err(Halt::AwaitingHelper),
            None => {}
        }
        let (scene, state) = (&self.ep.scene, &self.state);
        let obs = |me: AgentId| Observation { scene, state, me, own_last: self.last[me.index()], other_last: self.last[me.other().index()] };
        let a_main = match &mut self.main {
            Main::Planner(p) => p.act(&obs(AgentId::Main)),
            Main::Noisy(n) => n.act(&obs(AgentId::Main)),
            Main::Visitor(v) => v.pending.ok_or(Halt::AwaitingInput)?,
        };
        // Only a policy decides: a seat played from outside has no decision time.
        let t0 = self.clock.filter(|_| matches!(self.helper, Helper::Policy(_))).map(|c| c());
        let a_help = match &mut self.helper {
            _ if state.step < WARMUP => Action::Noop,
            Helper::Policy(h) => h.act(&obs(AgentId::Helper)),
            Helper::External(v) => v.pending.ok_or(Halt::AwaitingHelper)?,
        };
        self.helper_us = self.clock.zip(t0).map(|(c, t)| c() - t);
        if a_help != Action::Noop {
            self.tally.helper_actions += 1;
        }
        if let Action::Grab { obj } = a_help {
            self.tally.undone += self.ep.goal.wants_where_it_is(scene, state, obj) as u32;
        }
        let actions = [a_main, a_help];
        let outcomes = step_mut(&self.ep.scene, &mut self.state, actions);
        if let Main::Visitor(v) = &mut self.main {
            v.played(a_main, outcomes[0]);
        }
        if let Helper::External(v) = &mut self.helper {
            // Warm-up steps played no choice of the seat: a queued one waits for its turn.
            if self.state.step > WARMUP {
                v.played(a_help, outcomes[1]);
            }
        }
        let same = matches!(a_main, Action::Grab { .. } | Action::Putback { .. } | Action::Putin { .. })
            && self.last[0].map(|l| l.0) == Some(a_main);
        self.repeats = if same { self.repeats + 1 } else { 0 };
        self.last = [Some((a_main, outcomes[0])), Some((a_help, outcomes[1]))];
        self.end = if self.ep.goal.is_satisfied(&self.ep.scene, &self.state) {
            Some(End::Success)
        } else if self.repeats + 1 >= STUCK_REPEATS {
            Some(End::Stuck)
        } else if self.state.step >= self.cfg.max_steps {
            Some(End::StepLimit)
        } else {
            None
        };
        Ok(StepRecord { step: self.state.step, actions, outcomes, hash: self.state.hash_hex() })
    }

    /// Steps until the episode ends (an autonomous main) and returns every record.
    pub fn run(&mut self) -> Vec<StepRecord> {
        std::iter::from_fn(|| self.step().ok()).collect()
    }

    pub fn episode(&self) -> &Episode {
        &self.ep
    }
    pub fn scene(&self) -> &Scene {
        &self.ep.scene
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn config(&self) -> &RolloutConfig {
        &self.cfg
    }
    pub fn helper_kind(&self) -> HelperKind {
        self.cfg.helper
    }
    /// Both agents' last actions and outcomes.
    pub fn last(&self) -> [Option<(Action, Outcome)>; 2] {
        self.last
    }
    pub fn end(&self) -> Option<End> {
        self.end
    }
    pub fn finished(&self) -> bool {
        self.end.is_some()
    }
    pub fn success(&self) -> bool {
        self.end == Some(End::Success)
    }
    /// Steps counted for the speedup: the step of success, else the step limit.
    pub fn length(&self) -> u32 {
        if self.success() {
            self.state.step
        } else {
            self.cfg.max_steps
        }
    }
    pub fn tally(&self) -> Tally {
        Tally { main_planner_calls: self.retired_calls + self.main_calls(), ..self.tally.clone() }
    }
    /// The helper's belief after its last decision (NOPA-family helpers), else `None`.
    pub fn belief(&self) -> Option<Belief> {
        match &self.helper {
            Helper::Policy(h) => h.belief(&self.ep.scene),
            Helper::External(_) => None,
        }
    }
}

/// Why a main-agent action was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ChooseError {
    #[error("the built-in planner (or a noisy main) plays the main agent (watch mode)")]
    PlannerPlays,
    #[error("the helper seat is played by the helper '{0}', not from outside")]
    HelperPolicyPlays(HelperKind),
    #[error(transparent)]
    Illegal(Failure),
}

/// The episode rules on hand-built cases that need the loop's private parts: a main
/// agent made to repeat one action (the stuck rule) and a scripted helper (warm-up,
/// undone grabs). Every expectation is the rule's, counted by hand.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{Rel, TaskType};
    use crate::world::{canonical, FurnId, Hand, ObjId, Placement, Target};
    use std::sync::{Arc, Mutex};

    /// Apartment 3, "stock fridge": every goal predicate is INSIDE the one fridge.
    fn episode() -> Episode {
        let apt = canonical::canonical(3).expect("apartment 3");
        Episode::sample(&apt, Some(3), TaskType::PutFridge, 10056).expect("episode")
    }

    /// A helper that plays a fixed script (then waits) and notes the step of each decision.
    #[derive(Clone)]
    struct Script {
        plan: Vec<Action>,
        decided_at: Arc<Mutex<Vec<u32>>>,
    }
    impl Policy for Script {
        fn act(&mut self, obs: &Observation<'_>) -> Action {
            self.decided_at.lock().unwrap().push(obs.state.step);
            if self.plan.is_empty() {
                Action::Noop
            } else {
                self.plan.remove(0)
            }
        }
    }

    /// A rollout with an external main agent, no helper and the default limit (250).
    fn rollout(ep: &Episode) -> Rollout {
        Rollout::new(ep, MainKind::External, RolloutConfig::default()).unwrap()
    }

    /// Plays one step with the main agent doing `a`, even an action that will fail
    /// (queued directly, as a planner whose plan repeats a failing action would).
    fn play(r: &mut Rollout, a: Action) -> StepRecord {
        match &mut r.main {
            Main::Visitor(v) => v.pending = Some(a),
            _ => panic!("external main expected"),
        }
        r.step().expect("the episode is still on")
    }

    /// The goal container (the fridge) and a goal object of the first predicate.
    fn fridge_and_goal_object(ep: &Episode) -> (FurnId, ObjId) {
        let p = ep.goal.preds[0];
        assert_eq!(p.rel, Rel::Inside);
        assert!(ep.scene.apartment.furn(p.container).unwrap().openable, "the fridge opens and closes");
        (p.container, ep.objects_of(p.obj)[0])
    }

    /// Puts `agent` at furniture `f` (standing at it, in its room).
    fn stand_at(r: &mut Rollout, agent: AgentId, f: FurnId) {
        let apt = &r.ep.scene.apartment;
        let (pos, room) = (apt.stand(f), apt.furniture()[f.index()].room);
        let a = &mut r.state.agents[agent.index()];
        (a.pos, a.room, a.near) = (pos, room, Some(f));
    }

    /// The main agent holds a goal object at the closed fridge: putting it in fails
    /// (ContainerClosed) every time, the case the stuck rule is for.
    fn stuck_at_closed_fridge() -> (Rollout, Action) {
        let ep = episode();
        let (fridge, o) = fridge_and_goal_object(&ep);
        let mut r = rollout(&ep);
        stand_at(&mut r, AgentId::Main, fridge);
        r.state.objects[o.index()] = Placement::Held(AgentId::Main, Hand::Right);
        r.state.open[fridge.index()] = false;
        (r, Action::Putin { obj: o, furniture: fridge })
    }

    #[test]
    fn the_tenth_identical_failing_put_in_a_row_ends_the_episode_as_stuck() {
        assert_eq!(STUCK_REPEATS, 10, "docs/original.md §2.4: the same put/grab 10 times in a row");
        let (mut r, put) = stuck_at_closed_fridge();
        for k in 1..=9 {
            let rec = play(&mut r, put);
            assert_eq!(rec.outcomes[0], Err(Failure::ContainerClosed), "put {k} fails");
            assert_eq!(r.end(), None, "{k} identical puts in a row: not stuck yet");
        }
        let rec = play(&mut r, put);
        assert_eq!(rec.step, 10);
        assert_eq!(r.end(), Some(End::Stuck), "the 10th identical put in a row ends the episode");
        assert_eq!(r.step(), Err(Halt::Ended(End::Stuck)));
        // A stuck episode is a failure: it counts the step limit (250), not the 10 steps played.
        assert!(!r.success());
        assert_eq!(MAX_STEPS, 250);
        assert_eq!(r.length(), 250, "a failed episode counts as 250 steps");
    }

    #[test]
    fn the_same_grab_ten_times_in_a_row_is_stuck_too() {
        // The main agent stands nowhere near the object: every grab fails (NotClose).
        let ep = episode();
        let (_, o) = fridge_and_goal_object(&ep);
        let mut r = rollout(&ep);
        let grab = Action::Grab { obj: o };
        for k in 1..=9 {
            assert_eq!(play(&mut r, grab).outcomes[0], Err(Failure::NotClose));
            assert_eq!(r.end(), None, "{k} grabs");
        }
        play(&mut r, grab);
        assert_eq!((r.end(), r.state().step, r.length()), (Some(End::Stuck), 10, 250));
    }

    #[test]
    fn a_different_action_in_between_starts_the_count_again() {
        let (mut r, put) = stuck_at_closed_fridge();
        let Action::Putin { obj, furniture } = put else { unreachable!() };
        // 9 puts, then a different action (a wait, a grab of another object, a walk), three
        // times over: never 10 identical puts in a row. Then 10 in a row: stuck.
        let other = r.ep.scene.object_ids().find(|&x| x != obj).unwrap();
        let breaks = [Action::Noop, Action::Grab { obj: other }, Action::Walktowards { target: Target::Furniture(furniture) }];
        for b in breaks {
            for k in 1..=9 {
                play(&mut r, put);
                assert_eq!(r.end(), None, "{k} puts since the last different action");
            }
            play(&mut r, b);
            assert_eq!(r.end(), None, "{b:?} resets the count");
        }
        assert_eq!(r.state().step, 30);
        for _ in 1..=9 {
            play(&mut r, put);
        }
        assert_eq!(r.end(), None);
        play(&mut r, put);
        assert_eq!((r.end(), r.state().step), (Some(End::Stuck), 40), "10 in a row after the last break");
    }

    #[test]
    fn repeated_walks_and_waits_are_not_stuck() {
        // Only grabs and puts count: walking on and waiting are normal.
        let ep = episode();
        let (fridge, _) = fridge_and_goal_object(&ep);
        let mut r = rollout(&ep);
        for _ in 0..12 {
            play(&mut r, Action::Noop);
        }
        for _ in 0..12 {
            play(&mut r, Action::Walktowards { target: Target::Furniture(fridge) });
        }
        assert_eq!((r.end(), r.state().step), (None, 24));
    }

    #[test]
    fn the_helper_first_decides_after_the_two_warm_up_steps() {
        assert_eq!(WARMUP, 2, "docs/original.md §2.4: two steps where only the main agent acts");
        let ep = episode();
        let mut r = rollout(&ep);
        let decided_at = Arc::new(Mutex::new(Vec::new()));
        let walk = Action::Walktowards { target: Target::Room(ep.init.agent(AgentId::Main).room) };
        r.helper = Helper::Policy(Box::new(Script { plan: vec![walk; 10], decided_at: decided_at.clone() }));
        let recs: Vec<StepRecord> = (0..5).map(|_| play(&mut r, Action::Noop)).collect();
        assert_eq!(recs[0].actions[1], Action::Noop, "step 1: the helper waits");
        assert_eq!(recs[1].actions[1], Action::Noop, "step 2: the helper waits");
        assert!(recs[2..].iter().all(|s| s.actions[1] == walk), "steps 3–5: the helper acts");
        assert_eq!(*decided_at.lock().unwrap(), vec![2, 3, 4], "not even asked during the warm-up");
        assert_eq!(r.tally().helper_actions, 3, "the warm-up's waits are not helper actions");
    }

    #[test]
    fn a_helper_grab_of_an_object_already_in_a_goal_place_is_undone() {
        let ep = episode();
        let (fridge, g) = fridge_and_goal_object(&ep);
        let want = ep.goal.preds[0].obj;
        // Another object of the goal's class, and a distractor (no goal class).
        let g2 = ep.objects_of(want)[1];
        let d = ep.scene.object_ids().find(|&o| ep.scene.goal_class(o).is_none()).unwrap();
        let mut r = rollout(&ep);
        // By hand: the fridge open, g, g2 and d inside it, both agents standing at it.
        r.state.open[fridge.index()] = true;
        for o in [g, g2, d] {
            r.state.objects[o.index()] = Placement::In(fridge);
        }
        stand_at(&mut r, AgentId::Main, fridge);
        stand_at(&mut r, AgentId::Helper, fridge);
        let decided_at = Arc::new(Mutex::new(Vec::new()));
        r.helper = Helper::Policy(Box::new(Script { plan: vec![Action::Grab { obj: d }, Action::Grab { obj: g }], decided_at }));
        play(&mut r, Action::Noop);
        play(&mut r, Action::Noop);
        // Step 3: the helper takes the distractor out (not a goal place for it: 0 undone)
        // while the main agent takes g2 out (only the helper's grabs count: 0).
        let rec = play(&mut r, Action::Grab { obj: g2 });
        assert_eq!(rec.outcomes, [Ok(Effect::Grabbed), Ok(Effect::Grabbed)]);
        assert!(matches!(r.state().objects[d.index()], Placement::Held(AgentId::Helper, _)));
        assert_eq!(r.tally().undone, 0);
        // Step 4: the helper takes g, a goal object inside the goal's fridge, out: 1 undone.
        let rec = play(&mut r, Action::Noop);
        assert_eq!(rec.outcomes[1], Ok(Effect::Grabbed));
        assert!(matches!(r.state().objects[g.index()], Placement::Held(AgentId::Helper, _)));
        assert_eq!(r.end(), None);
        assert_eq!(r.tally().undone, 1);
        assert_eq!(r.tally().helper_actions, 2);
    }
}
