//! The O-WAH world as a plain step function a script drives (`www/core/world.ts`, the npm
//! package's `Episode`, `World`, `Helper`, `Planner`): any helper and the built-in planner as
//! policies. Each class owns wasm memory until its `free()`; errors are JS `Error`s naming
//! what is wrong.

use super::{sample_episode, to_js};
use crate::agents::{make_helper_with, HelperKind, HelperOptions, Observation, OracleGoal, PlannerAgent, Policy};
use crate::rollout::seeds;
use crate::task::{describe, Episode};
use crate::world::{check, step_mut, Action, AgentId, Outcome, State};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// A JS value read as an action of `who`.
pub(super) fn action(v: JsValue, who: &str) -> Result<Action, JsError> {
    super::from_js(v, &format!("{who}: not an action"))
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
    pub(super) ep: Episode,
}

#[wasm_bindgen]
impl RawEpisode {
    /// Samples an episode of a canonical apartment (0–6) and task type.
    pub fn sample(apartment: u32, task: &str, seed: u32) -> Result<RawEpisode, JsError> {
        sample_episode(apartment, task, seed).map(|ep| RawEpisode { ep })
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
