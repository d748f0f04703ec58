//! The main agent's seat (`www/core/game.ts`): the visitor (or, in watch mode, the built-in
//! planner) plays the main agent, a helper policy the helper; its view carries the goal, the
//! helper's belief and the F1 of it, and its recording and episode file may be had at any time.

use super::played::played;
use super::{err, from_json, now_us, sample_episode, to_js};
use crate::agents::{HelperKind, HelperOptions};
use crate::session::{RecordedStep, Recording, Session};
use crate::study::{Owner, Role, TrialBook, TrialPlan};
use wasm_bindgen::prelude::*;

/// One interactive episode in the main agent's seat.
#[wasm_bindgen]
pub struct RawGame {
    inner: Session,
    book: Option<TrialBook>,
}

impl RawGame {
    fn of(inner: Session) -> RawGame {
        RawGame { inner, book: None }
    }
}

#[wasm_bindgen]
impl RawGame {
    /// Samples the episode (apartment id, task name, seed) and starts it with helper `helper`
    /// (a method key of `rawHelpers`) and NOPA-family settings `options` as JSON: k, t_prop,
    /// w_r, w_c, w_m, sims, threshold, inverse_planning, return_edges, offer_edges, uniform.
    #[wasm_bindgen(js_name = withOptions)]
    pub fn with_options(apartment: u32, task: &str, seed: u32, helper: &str, options: &str) -> Result<RawGame, JsError> {
        let kind = HelperKind::parse(helper).ok_or_else(|| err(HelperKind::unknown(helper)))?;
        let opts = HelperOptions::from_json(options).map_err(err)?;
        let ep = sample_episode(apartment, task, seed)?;
        Ok(RawGame::of(Session::with_options(ep, kind, seed as u64, opts).map_err(err)?))
    }

    /// Replays an exported recording (as `recordingJson` writes it), checking every state
    /// hash; `upto` stops after that many steps. Throws, naming the first step that differs,
    /// if the recording does not replay.
    #[wasm_bindgen(js_name = fromRecording)]
    pub fn from_recording(json: &str, upto: Option<u32>) -> Result<RawGame, JsError> {
        let rec = Recording::parse(json).map_err(err)?;
        let mut s = Session::replay(&rec, upto.map(|n| n as usize)).map_err(err)?;
        s.set_clock(now_us);
        Ok(RawGame::of(s))
    }

    /// A main-role study trial (`plan`: a `TrialPlan` as JSON) played by `study`, `participant`
    /// and `session` (the `Owner`): its episode, helper, options, rollout seed and step limit;
    /// every helper decision is timed for the rows. `steps` (JSON `[{main, helper, hash}]`, the
    /// trial's stored step rows) are played on first, every action and hash checked. A
    /// helper-role plan is refused: it is played in the helper seat (`RawSeat.forTrial`), which
    /// is not shown the goal.
    #[wasm_bindgen(js_name = forTrial)]
    pub fn for_trial(plan: &str, study: &str, participant: &str, session: &str, steps: Option<String>) -> Result<RawGame, JsError> {
        let plan: TrialPlan = from_json(plan, "trial")?;
        if plan.role == Role::Helper {
            return Err(err("trial: a helper-role trial is played in the helper seat (RawSeat.forTrial), which is not shown the goal"));
        }
        let owner = Owner { study: study.into(), participant: participant.into(), session: session.into() };
        let book = TrialBook::new(plan, owner).map_err(|e| err(format!("trial: {e}")))?;
        let steps: Vec<RecordedStep> = steps.map(|j| from_json(&j, "trial: the stored steps")).transpose()?.unwrap_or_default();
        let mut s = book.session(&steps).map_err(|e| err(format!("trial: {e}")))?;
        s.set_clock(now_us);
        Ok(RawGame { inner: s, book: Some(book) })
    }

    /// Everything to draw for the main agent's seat, goal included (`View` in
    /// `src/session/view.rs`).
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.view())
    }

    /// The helper's belief panel (posterior, particles, chosen edge), or `null`.
    pub fn belief(&self) -> Result<JsValue, JsError> {
        match self.inner.belief_view() {
            Some(b) => to_js(&b),
            None => Ok(JsValue::NULL),
        }
    }

    /// The belief's F1 against the true goal after each step (teacher view).
    pub fn f1(&self) -> Vec<f64> {
        self.inner.f1_series().to_vec()
    }

    /// Watch mode: the built-in planner plays the main agent (on) or the visitor does (off).
    #[wasm_bindgen(js_name = setAutopilot)]
    pub fn set_autopilot(&mut self, on: bool) {
        self.inner.set_autopilot(on);
    }

    /// What the built-in planner would do next as the main agent: `{entity, choice}` (the
    /// entity to click and the menu choice there), or `null`. For simulated participants.
    pub fn suggest(&self, seed: u32) -> Result<JsValue, JsError> {
        match self.inner.suggest(seed as u64) {
            Some((entity, choice)) => to_js(&serde_json::json!({ "entity": entity, "choice": choice })),
            None => Ok(JsValue::NULL),
        }
    }

    /// The episode so far as JSON: episode, helper, seed, options, per-step joint actions,
    /// state hashes and belief summaries.
    #[wasm_bindgen(js_name = recordingJson)]
    pub fn recording_json(&self) -> Result<String, JsError> {
        let rec = self.inner.recording().map_err(err)?;
        serde_json::to_string(&rec).map_err(|e| err(format!("recording: {e}")))
    }

    /// The episode file (scene, initial state, goal) as JSON.
    #[wasm_bindgen(js_name = episodeJson)]
    pub fn episode_json(&self) -> Result<String, JsError> {
        serde_json::to_string(self.inner.episode()).map_err(|e| err(format!("episode: {e}")))
    }
}

played!(RawGame);
