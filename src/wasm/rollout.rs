//! A whole episode played by the one episode loop (`www/core/rollout.ts`, the npm package's
//! `Rollout`): the same (episode, helper, seed, main) is the same trajectory as `owah run` and
//! the demo page.

use super::to_js;
use super::world::RawEpisode;
use crate::rollout::{MainKind, Rollout, RolloutConfig};
use crate::world::AgentId;
use wasm_bindgen::prelude::*;

/// A whole episode played by the one episode loop (the same as `owah run` and the page
/// for the same episode, helper and seed): the built-in planner, a noisy main or the script
/// plays the main agent, the helper the other, with the warm-up, step limit and stuck rule.
#[wasm_bindgen]
pub struct RawRollout {
    r: Rollout,
    history: Vec<crate::rollout::StepRecord>,
}

#[wasm_bindgen]
impl RawRollout {
    /// `main` is "planner", "external" (the script chooses with `choose`) or a noisy
    /// main, "boltzmann[:T]", "distracted[:p]" or "human[:T,p]" (docs/mains.md); `config`
    /// is JSON `{helper, seed, options, helper_speed, max_steps, external_helper}`, every
    /// field optional (`external_helper: true`: the script plays the helper with
    /// `chooseHelper`).
    #[wasm_bindgen(constructor)]
    pub fn new(episode: &RawEpisode, main: &str, config: &str) -> Result<RawRollout, JsError> {
        let main = MainKind::parse(main).map_err(|e| JsError::new(&e))?;
        let cfg: RolloutConfig = serde_json::from_str(config).map_err(|e| JsError::new(&format!("rollout config: {e}")))?;
        cfg.options.validate().map_err(|e| JsError::new(&e))?;
        let r = Rollout::new(&episode.ep, main, cfg).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(RawRollout { r, history: Vec::new() })
    }
    /// Queues the main agent's next action (external main); throws if it cannot be done.
    pub fn choose(&mut self, a: JsValue) -> Result<(), JsError> {
        let a = super::world::action(a, "main")?;
        self.r.choose(a).map_err(|e| JsError::new(&e.to_string()))
    }
    /// Queues the helper's next action (`external_helper: true` in the config;
    /// `{type: "noop"}` waits a step); throws if it cannot be done.
    #[wasm_bindgen(js_name = chooseHelper)]
    pub fn choose_helper(&mut self, a: JsValue) -> Result<(), JsError> {
        let a = super::world::action(a, "helper")?;
        self.r.choose_helper(a).map_err(|e| JsError::new(&e.to_string()))
    }
    /// "main" or "helper": the seat whose action the next step waits for, or `null`.
    pub fn awaiting(&self) -> Option<String> {
        self.r.awaiting().map(|a| if a == AgentId::Main { "main" } else { "helper" }.to_string())
    }
    /// Plays one step: the record `{step, actions, outcomes, hash}`, or `null` if the
    /// episode has ended or an external seat has no action queued (see `awaiting`).
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        match self.r.step() {
            Ok(rec) => {
                let v = to_js(&rec);
                self.history.push(rec);
                v
            }
            Err(_) => Ok(JsValue::NULL),
        }
    }
    /// Plays to the end (planner main); returns the number of steps played.
    pub fn run(&mut self) -> u32 {
        let recs = self.r.run();
        let n = recs.len() as u32;
        self.history.extend(recs);
        n
    }
    /// The state hash now.
    pub fn hash(&self) -> String {
        self.r.state().hash_hex()
    }
    /// One hash over every step's state hash so far (`owah run --json`'s trajectory hash).
    #[wasm_bindgen(js_name = trajectoryHash)]
    pub fn trajectory_hash(&self) -> String {
        crate::eval::hash_of_records(&self.history)
    }
    #[wasm_bindgen(getter)]
    pub fn steps(&self) -> u32 {
        self.r.state().step
    }
    /// "success", "step_limit", "stuck", or `null` while it goes on.
    pub fn end(&self) -> Option<String> {
        self.r.end().map(|e| serde_json::to_value(e).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default())
    }
    pub fn success(&self) -> bool {
        self.r.success()
    }
    /// Steps counted for the speedup (the step limit on failure).
    pub fn length(&self) -> u32 {
        self.r.length()
    }
    /// The helper's belief after its last decision, or `null`.
    pub fn belief(&self) -> Result<JsValue, JsError> {
        match self.r.belief() {
            Some(b) => to_js(&b),
            None => Ok(JsValue::NULL),
        }
    }
    /// The helper's belief's F1 against the episode's goal now (paper Fig. 4b), or `null`
    /// for a helper without a belief: called after each `step`, NOPA's F1 curve.
    #[wasm_bindgen(js_name = beliefF1)]
    pub fn belief_f1(&self) -> Option<f64> {
        self.r.belief().map(|b| b.f1(self.r.scene(), &self.r.episode().goal))
    }
    /// Every step record so far.
    pub fn history(&self) -> Result<JsValue, JsError> {
        to_js(&self.history)
    }
}
