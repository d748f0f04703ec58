//! The helper seat: a session whose helper a person (or a script) plays beside a main agent
//! that plays by itself towards a goal the seat is never told. [`Seat`] wraps the session and
//! hands out only what a helper may see (paper §III: the world state and the main agent's
//! actions): the [`HelperView`], the helper's menus, the partner's actions, the scene's guess
//! choices. What derives from the goal (the goal in words, the recording, which holds the
//! episode file, the guesses' F1, NOPA's belief beside the person) is refused until the
//! episode is over; the main seat's `View`, the belief panel and the episode file have no
//! method here at all.

use super::{BeliefPoint, Choice, Entity, GuessOptions, HelperSuggestion, HelperView, LogEntry, RecordedStep, Recording, Session};
use crate::agents::HelperKind;
use crate::rollout::{ChooseError, MainKind, RolloutConfig, StepRecord};
use crate::task::{Episode, Goal};
use crate::world::Action;

/// One episode played from the helper seat.
pub struct Seat {
    s: Session,
}

impl Seat {
    /// The episode with `main` playing the main agent ("planner" or a noisy main) and the seat
    /// played from outside; `seed` seeds the rollout as `owah run` does.
    pub fn start(episode: &Episode, seed: u64, main: MainKind) -> Result<Seat, String> {
        if !main.autonomous() {
            return Err("main: the helper seat needs a main agent that plays by itself: planner, boltzmann[:T], distracted[:p] or human[:T,p]".into());
        }
        let cfg = RolloutConfig { seed, external_helper: true, ..Default::default() };
        Seat::of(Session::start(episode, cfg, main).map_err(|e| e.to_string())?)
    }

    /// The seat of a session whose helper is played from outside; refused for any other.
    pub fn of(s: Session) -> Result<Seat, String> {
        if !s.external_helper() {
            return Err(format!("this episode's helper is the policy '{}', not a person: it is played from the main agent's seat", s.helper_kind().key()));
        }
        Ok(Seat { s })
    }

    /// Replays a recording of the helper seat (its helper's actions are the recording's),
    /// every state hash checked; a recording whose helper was a policy is refused.
    pub fn from_recording(rec: &Recording, upto: Option<usize>) -> Result<Seat, String> {
        if !rec.external_helper {
            return Err("this recording's helper was a helper policy, not a person: open it in the main agent's seat".into());
        }
        Seat::of(Session::replay(rec, upto)?)
    }

    /// The session, for the study's bookkeeping of this crate (rows need its steps and, once
    /// the episode is over, its recording); never handed to the page.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub(crate) fn session(&self) -> &Session {
        &self.s
    }

    /// What the seat sees now: the scene and the main agent's actions, no goal.
    pub fn view(&self) -> HelperView {
        self.s.helper_view()
    }
    /// The helper's actions that make sense at `e` now.
    pub fn options(&self, e: Entity) -> Vec<Choice> {
        self.s.helper_options(e)
    }
    /// Queues the helper's next action ([`Action::Noop`] waits a step).
    pub fn choose(&mut self, a: Action) -> Result<(), ChooseError> {
        self.s.choose_helper(a)
    }
    pub fn cancel(&mut self) {
        self.s.cancel();
    }
    pub fn tick(&mut self) -> Option<&StepRecord> {
        self.s.tick()
    }
    pub fn busy(&self) -> bool {
        self.s.busy()
    }
    pub fn finished(&self) -> bool {
        self.s.finished()
    }
    pub fn step(&self) -> u32 {
        self.s.state().step
    }
    pub fn hash(&self) -> String {
        self.s.state().hash_hex()
    }
    /// Every step so far: both agents' actions and the hash after (the main agent's actions
    /// are what the seat watches anyway).
    pub fn history(&self) -> &[StepRecord] {
        self.s.history()
    }
    /// Undoes the seat's last choice (a whole walk, or one action); returns the step now.
    pub fn step_back(&mut self) -> u32 {
        self.s.step_back_choice();
        self.step()
    }
    /// The helper's actions in words (a person plays it: no belief behind them).
    pub fn log(&self) -> &[LogEntry] {
        self.s.log()
    }
    /// Plays stored steps on (a study's trial resumed after a reload), every action and hash
    /// checked; the main agent decides again.
    pub fn replay_steps(&mut self, steps: &[RecordedStep]) -> Result<(), String> {
        self.s.replay_steps(steps)
    }

    /// The goal in words once the episode is over (the end card's reveal), else `None`.
    pub fn revealed_goal(&self) -> Option<String> {
        self.s.revealed_goal()
    }

    /// The episode as a replayable recording, once it is over: it holds the episode file,
    /// goal included, so it is refused while the episode goes on.
    pub fn recording(&self) -> Result<Recording, String> {
        if !self.finished() {
            return Err("the helper seat's recording holds the goal: it is given once the episode is over".into());
        }
        self.s.recording()
    }

    /// What a guess of the goal may be made of: the scene's, never the goal's.
    pub fn guess_options(&self) -> GuessOptions {
        self.s.guess_options()
    }
    pub fn check_guess(&self, goal: &Goal) -> Result<(), String> {
        self.s.check_guess(goal)
    }
    /// NOPA's belief beside the person's choices; refused before the end.
    pub fn belief_replay(&self) -> Result<Vec<BeliefPoint>, String> {
        self.s.belief_replay()
    }
    /// A helper policy's (not HP_GT's) next choice here, or a wait with probability `epsilon`.
    pub fn simulated_helper(&mut self, kind: HelperKind, seed: u64, epsilon: f64) -> Result<Option<HelperSuggestion>, String> {
        self.s.simulated_helper(kind, seed, epsilon)
    }
}
