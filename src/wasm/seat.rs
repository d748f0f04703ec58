//! The helper seat (`www/core/seat.ts`): a person plays the helper beside a main agent that
//! plays by itself towards a goal the seat is never told. This class's methods are the
//! seat-safe ones only ([`Seat`]): the `HelperView`, the helper's menus, Wait (a chosen
//! `noop`), guesses and their choices, and, once the episode is over, the goal in words, the
//! guesses' F1, NOPA's belief beside the person and the recording. There is no method that
//! returns the main seat's `View`, the belief, its F1 or the episode file.

use super::played::played;
use super::{err, from_json, sample_episode, to_js};
use crate::agents::HelperKind;
use crate::rollout::MainKind;
use crate::session::{RecordedStep, Recording, Seat};
use crate::study::{Owner, Role, TrialBook, TrialPlan};
use wasm_bindgen::prelude::*;

/// One interactive episode in the helper seat.
#[wasm_bindgen]
pub struct RawSeat {
    inner: Seat,
    book: Option<TrialBook>,
}

#[wasm_bindgen]
impl RawSeat {
    /// Samples the episode (as `RawGame.withOptions`: the same apartment, task and seed give
    /// the same episode) and seats the visitor as the helper beside `main`: "planner" or a
    /// noisy main ("boltzmann[:T]", "distracted[:p]", "human[:T,p]", docs/mains.md).
    pub fn create(apartment: u32, task: &str, seed: u32, main: &str) -> Result<RawSeat, JsError> {
        let main = MainKind::parse(main).map_err(err)?;
        let ep = sample_episode(apartment, task, seed)?;
        Ok(RawSeat { inner: Seat::start(&ep, seed as u64, main).map_err(err)?, book: None })
    }

    /// Replays a recording of the helper seat (one with `external_helper`), every hash
    /// checked; throws for a recording whose helper was a policy.
    #[wasm_bindgen(js_name = fromRecording)]
    pub fn from_recording(json: &str, upto: Option<u32>) -> Result<RawSeat, JsError> {
        let rec = Recording::parse(json).map_err(err)?;
        Ok(RawSeat { inner: Seat::from_recording(&rec, upto.map(|n| n as usize)).map_err(err)?, book: None })
    }

    /// A helper-role study trial (`plan`: a `TrialPlan` as JSON) played by `study`, `participant`
    /// and `session` (the `Owner`): its episode, main agent, rollout seed and step limit.
    /// `steps` (JSON `[{main, helper, hash}]`, the trial's stored step rows) are played on
    /// first, every action and hash checked, the main agent deciding again. A main-role plan is
    /// refused.
    #[wasm_bindgen(js_name = forTrial)]
    pub fn for_trial(plan: &str, study: &str, participant: &str, session: &str, steps: Option<String>) -> Result<RawSeat, JsError> {
        let plan: TrialPlan = from_json(plan, "trial")?;
        if plan.role != Role::Helper {
            return Err(err("trial: a main-role trial is played in the main agent's seat (RawGame.forTrial)"));
        }
        let owner = Owner { study: study.into(), participant: participant.into(), session: session.into() };
        let book = TrialBook::new(plan, owner).map_err(|e| err(format!("trial: {e}")))?;
        let steps: Vec<RecordedStep> = steps.map(|j| from_json(&j, "trial: the stored steps")).transpose()?.unwrap_or_default();
        // No clock: the seat's decisions are a person's (the rows' helper_ms is null).
        let inner = Seat::of(book.session(&steps).map_err(|e| err(format!("trial: {e}")))?).map_err(err)?;
        Ok(RawSeat { inner, book: Some(book) })
    }

    /// What the helper seat is shown: the scene and the main agent's actions in words, no
    /// goal (`HelperView` in `src/session/view.rs`).
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.view())
    }

    /// The goal in words once the episode is over (the end card's reveal), else `null`.
    #[wasm_bindgen(js_name = revealedGoal)]
    pub fn revealed_goal(&self) -> Option<String> {
        self.inner.revealed_goal()
    }

    /// The episode as a replayable recording, once it is over; throws while it goes on (it
    /// holds the episode file, goal included).
    #[wasm_bindgen(js_name = recordingJson)]
    pub fn recording_json(&self) -> Result<String, JsError> {
        let rec = self.inner.recording().map_err(err)?;
        serde_json::to_string(&rec).map_err(|e| err(format!("recording: {e}")))
    }

    /// A simulated participant's next choice (`Session::simulated_helper`): what helper policy
    /// `kind` (default settings, seeded from rollout seed `seed`) would do now, having watched
    /// every step, or with probability `epsilon` a wait, drawn from the seed and the step.
    /// `null` once the episode is over; throws for an unknown kind, HP_GT (it is given the
    /// goal) or an `epsilon` that is no probability.
    #[wasm_bindgen(js_name = simulatedHelper)]
    pub fn simulated_helper(&mut self, kind: &str, seed: u32, epsilon: Option<f64>) -> Result<JsValue, JsError> {
        let k = HelperKind::parse(kind).ok_or_else(|| err(format!("simulatedHelper: {}", HelperKind::unknown(kind))))?;
        to_js(&self.inner.simulated_helper(k, seed as u64, epsilon.unwrap_or(0.0)).map_err(|e| err(format!("simulatedHelper: {e}")))?)
    }

    /// What a guess of the goal may be composed of here: `{classes, containers}` (the
    /// scene's, never the goal's).
    #[wasm_bindgen(js_name = guessOptions)]
    pub fn guess_options(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.guess_options())
    }

    /// Checks a guess (a `Goal` as JSON) as a study's rows check it, without scoring it:
    /// throws naming the predicate that could not be one of this scene's goals.
    #[wasm_bindgen(js_name = checkGuess)]
    pub fn check_guess(&self, goal: &str) -> Result<(), JsError> {
        self.inner.check_guess(&from_json(goal, "guess")?).map_err(err)
    }

    /// The guesses given during the episode (JSON `[{step, goal}]`), each with its F1 against
    /// the true goal (`Guess[]`); throws while the episode goes on.
    #[wasm_bindgen(js_name = scoreGuesses)]
    pub fn score_guesses(&self, guesses: &str) -> Result<JsValue, JsError> {
        let g = from_json(guesses, "guesses")?;
        to_js(&crate::study::score_guesses(self.inner.session(), g).map_err(err)?)
    }

    /// After the end, what NOPA believed and would have done at each step where the visitor
    /// chose (`BeliefPoint[]`, `src/session/replay.rs`); throws before the end.
    #[wasm_bindgen(js_name = beliefReplay)]
    pub fn belief_replay(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.belief_replay().map_err(err)?)
    }
}

played!(RawSeat);
