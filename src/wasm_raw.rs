//! The `Raw*` classes behind the npm package's facade (`www/package/api.ts`: `Episode`, `World`,
//! `Helper`, `Planner`, as rapier.js mirrors its raw layer): the world as a plain step
//! function a script drives, with any helper and the built-in planner as policies. Each
//! class owns wasm memory until its `free()`; errors are JS `Error`s naming what is wrong.

use crate::agents::{make_helper_with, HelperKind, HelperOptions, Observation, OracleGoal, PlannerAgent, Policy};
use crate::rollout::{seeds, MainKind, Rollout, RolloutConfig};
use crate::task::{describe, Episode, TaskType};
use crate::world::{check, step_mut, Action, AgentId, Outcome, State};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

fn action(v: JsValue, who: &str) -> Result<Action, JsError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("{who}: not an action: {e}")))
}

fn agent(name: &str) -> Result<AgentId, JsError> {
    match name {
        "main" => Ok(AgentId::Main),
        "helper" => Ok(AgentId::Helper),
        _ => Err(JsError::new(&format!("unknown agent '{name}': use main or helper"))),
    }
}

/// An episode: apartment, objects, initial state and the main agent's goal.
#[wasm_bindgen]
pub struct RawEpisode {
    ep: Episode,
}

#[wasm_bindgen]
impl RawEpisode {
    /// Samples an episode of a canonical apartment (0–6) and task type.
    pub fn sample(apartment: u32, task: &str, seed: u32) -> Result<RawEpisode, JsError> {
        sample_episode(apartment, task, seed).map(|ep| RawEpisode { ep }).map_err(|e| JsError::new(&e))
    }
    /// Reads an episode file (as `toJson` writes it); the error names the bad field.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(json: &str) -> Result<RawEpisode, JsError> {
        serde_json::from_str(json).map(|ep| RawEpisode { ep }).map_err(|e| JsError::new(&format!("episode file: {e}")))
    }
    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> Result<String, JsError> {
        serde_json::to_string(&self.ep).map_err(|e| JsError::new(&format!("episode: {e}")))
    }
    /// The main agent's goal in words ("Put 2 plates on the kitchen table").
    #[wasm_bindgen(js_name = goalText)]
    pub fn goal_text(&self) -> String {
        describe(&self.ep.scene, &self.ep.goal)
    }
}

#[derive(Clone, Serialize, Deserialize)]
struct Snapshot {
    state: State,
    last: [Option<(Action, Outcome)>; 2],
}

/// The world of one episode: its state and both agents' last actions. `step` is the
/// pure transition applied in place.
#[wasm_bindgen]
pub struct RawWorld {
    ep: Episode,
    now: Snapshot,
}

#[wasm_bindgen]
impl RawWorld {
    /// The episode's initial state; `seed` seeds the conflict coin (docs/original.md §2.4) as a
    /// `Rollout` with this seed does.
    #[wasm_bindgen(constructor)]
    pub fn new(episode: &RawEpisode, seed: u32) -> RawWorld {
        let mut state = episode.ep.init.clone();
        state.rng = rand_pcg::Pcg32::seed_from_u64(seeds::conflict(seed as u64));
        RawWorld { ep: episode.ep.clone(), now: Snapshot { state, last: [None, None] } }
    }
    /// Plays one joint step; returns both outcomes (`{Ok: effect}` or `{Err: {reason}}`).
    pub fn step(&mut self, main: JsValue, helper: JsValue) -> Result<JsValue, JsError> {
        let a = [action(main, "main")?, action(helper, "helper")?];
        let out = step_mut(&self.ep.scene, &mut self.now.state, a);
        self.now.last = [Some((a[0], out[0])), Some((a[1], out[1]))];
        to_js(&out)
    }
    /// Why `agent` ("main" or "helper") cannot do `action` now, or `null` if it can.
    pub fn check(&self, agent_name: &str, a: JsValue) -> Result<Option<String>, JsError> {
        let who = agent(agent_name)?;
        let a = action(a, agent_name)?;
        Ok(check(&self.ep.scene, &self.now.state, who, &a).err().map(|e| e.to_string()))
    }
    pub fn hash(&self) -> String {
        self.now.state.hash_hex()
    }
    #[wasm_bindgen(getter)]
    pub fn steps(&self) -> u32 {
        self.now.state.step
    }
    /// Whether the main agent's goal holds.
    pub fn success(&self) -> bool {
        self.ep.goal.is_satisfied(&self.ep.scene, &self.now.state)
    }
    /// The state as plain data (objects' placements, agents, open containers, step).
    pub fn state(&self) -> Result<JsValue, JsError> {
        to_js(&self.now.state)
    }
    /// The state and last actions as bytes, for `restore`.
    pub fn snapshot(&self) -> Result<Vec<u8>, JsError> {
        serde_json::to_vec(&self.now).map_err(|e| JsError::new(&format!("snapshot: {e}")))
    }
    /// Goes back to a `snapshot` of this episode's world.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), JsError> {
        let s: Snapshot = serde_json::from_slice(bytes).map_err(|e| JsError::new(&format!("snapshot: {e}")))?;
        if s.state.objects.len() != self.ep.scene.num_objects() || s.state.open.len() != self.ep.scene.apartment.furniture().len() {
            return Err(JsError::new("snapshot: it belongs to another episode (object or furniture count differs)"));
        }
        self.now = s;
        Ok(())
    }
}

impl RawWorld {
    fn obs(&self, me: AgentId) -> Observation<'_> {
        Observation {
            scene: &self.ep.scene,
            state: &self.now.state,
            me,
            own_last: self.now.last[me.index()],
            other_last: self.now.last[me.other().index()],
        }
    }
}

/// A helper policy by its method key; it sees the world and the main agent's actions,
/// never the goal (only "hp_gt", the oracle, is given it).
#[wasm_bindgen]
pub struct RawHelper {
    p: Box<dyn Policy>,
}

#[wasm_bindgen]
impl RawHelper {
    /// `seed` seeds the helper as a `Rollout` with this seed does.
    #[wasm_bindgen(constructor)]
    pub fn new(episode: &RawEpisode, kind: &str, seed: u32, options: &str) -> Result<RawHelper, JsError> {
        let k = HelperKind::parse(kind).ok_or_else(|| JsError::new(&HelperKind::unknown(kind)))?;
        let opts = HelperOptions::from_json(options).map_err(|e| JsError::new(&e))?;
        let ep = &episode.ep;
        let p = make_helper_with(k, &opts, &ep.scene, &ep.init, &OracleGoal(ep.goal.clone()), seeds::helper(seed as u64))
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(RawHelper { p })
    }
    /// The helper's next action in `world`.
    pub fn act(&mut self, world: &RawWorld) -> Result<JsValue, JsError> {
        to_js(&self.p.act(&world.obs(AgentId::Helper)))
    }
    /// The belief after the last `act` (particles, posterior, candidates), or `null`.
    pub fn belief(&self, world: &RawWorld) -> Result<JsValue, JsError> {
        match self.p.belief(&world.ep.scene) {
            Some(b) => to_js(&b),
            None => Ok(JsValue::NULL),
        }
    }
}

/// The built-in hierarchical planner playing the main agent towards the episode's goal.
#[wasm_bindgen]
pub struct RawPlanner {
    p: PlannerAgent,
}

#[wasm_bindgen]
impl RawPlanner {
    /// `seed` seeds the planner as a `Rollout` with this seed does.
    #[wasm_bindgen(constructor)]
    pub fn new(episode: &RawEpisode, seed: u32) -> RawPlanner {
        RawPlanner { p: PlannerAgent::main(episode.ep.goal.clone(), seeds::main(seed as u64)) }
    }
    /// The main agent's next action in `world`.
    pub fn act(&mut self, world: &RawWorld) -> Result<JsValue, JsError> {
        to_js(&self.p.act(&world.obs(AgentId::Main)))
    }
}

/// A canonical apartment's episode by task name (code or paper name); the error names
/// the bad value and what is accepted.
pub(crate) fn sample_episode(apartment: u32, task: &str, seed: u32) -> Result<Episode, String> {
    let t = TaskType::parse(task).ok_or_else(|| TaskType::unknown(task))?;
    Episode::canonical(apartment, t, seed as u64)
}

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
    pub fn choose(&mut self, action: JsValue) -> Result<(), JsError> {
        let a = self::action(action, "main")?;
        self.r.choose(a).map_err(|e| JsError::new(&e.to_string()))
    }
    /// Queues the helper's next action (`external_helper: true` in the config;
    /// `{type: "noop"}` waits a step); throws if it cannot be done.
    #[wasm_bindgen(js_name = chooseHelper)]
    pub fn choose_helper(&mut self, action: JsValue) -> Result<(), JsError> {
        let a = self::action(action, "helper")?;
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
