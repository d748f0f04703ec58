//! The thin wasm-bindgen layer (`Raw*`, as in rapier.js). Values cross as plain JSON-
//! compatible objects; errors as JS `Error`s whose message names what is wrong. The
//! typed, documented TypeScript facade over this lives in `www/nopa.ts`.

use crate::agents::HelperKind;
use crate::session::{Entity, Session};
use crate::task::{Episode, TaskType};
use crate::world::{canonical, Action};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// The canonical apartments: `[{id, name, split}]`.
#[wasm_bindgen(js_name = rawApartments)]
pub fn raw_apartments() -> Result<JsValue, JsError> {
    let v: Vec<_> = (0..canonical::COUNT)
        .map(|id| serde_json::json!({"id": id, "split": canonical::split(id), "name": format!("Apartment {id}")}))
        .collect();
    to_js(&v)
}

/// The helpers: `[{id, title}]`.
#[wasm_bindgen(js_name = rawHelpers)]
pub fn raw_helpers() -> Result<JsValue, JsError> {
    // NOPA first: it is the page's default.
    let v = serde_json::json!([
        {"id": "nopa", "title": "NOPA (infers the goal)"},
        {"id": "none", "title": "None (stands still)"},
        {"id": "hp_gt", "title": "HP_GT (oracle: knows the goal)"},
        {"id": "hp_rg", "title": "HP_RG (random goal)"},
        {"id": "hp_gpn", "title": "HP_GPN (the GPN's most likely goal)"},
        {"id": "af_gpn", "title": "AF_GPN (most frequent first action)"},
        {"id": "empowerment", "title": "Empowerment (uniform goals, frequent edges)"},
        {"id": "ours_rg", "title": "NOPA with uniform proposals (Ours_RG)"},
        {"id": "ours_noinvplan", "title": "NOPA without inverse planning"},
        {"id": "ours_noreturn", "title": "NOPA without putting back (w_m = 0)"},
        {"id": "nopa_gpns", "title": "NOPA with the small GPN (GPN-S)"},
        {"id": "hp_gpn_gpns", "title": "HP_GPN with the small GPN (GPN-S)"},
    ]);
    to_js(&v)
}

/// Planner latency in this wasm instance: `{main_us: [...], helper_us: [...]}` per call
/// over states of the first test episodes (for the benchmark page; never asserted).
#[wasm_bindgen(js_name = rawBenchPlanner)]
pub fn raw_bench_planner(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::planner_samples(episodes as usize, &now_us))
}

/// GPN latency in this wasm instance: microseconds per forward pass + K-goal sampling.
#[wasm_bindgen(js_name = rawBenchGpn)]
pub fn raw_bench_gpn(episodes: u32, k: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::gpn_samples(episodes as usize, k as usize, &now_us))
}

/// NOPA decision latency in this wasm instance: microseconds per helper decision over
/// the first test episodes (for the benchmark page; never asserted).
#[wasm_bindgen(js_name = rawBenchNopa)]
pub fn raw_bench_nopa(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::nopa_samples(episodes as usize, &now_us))
}

/// `performance.now()` in microseconds (window or worker); 0 if unavailable.
fn now_us() -> f64 {
    use wasm_bindgen::JsCast;
    let g = js_sys::global();
    js_sys::Reflect::get(&g, &"performance".into())
        .ok()
        .and_then(|p| {
            let f: js_sys::Function = js_sys::Reflect::get(&p, &"now".into()).ok()?.dyn_into().ok()?;
            f.call0(&p).ok()?.as_f64()
        })
        .map_or(0.0, |ms| ms * 1000.0)
}

/// The task types: `[{id, title}]`.
#[wasm_bindgen(js_name = rawTasks)]
pub fn raw_tasks() -> Result<JsValue, JsError> {
    let v: Vec<_> = TaskType::ALL.iter().map(|t| serde_json::json!({"id": t.name(), "title": t.title()})).collect();
    to_js(&v)
}

/// One interactive episode.
#[wasm_bindgen]
pub struct RawGame {
    s: Session,
}

#[wasm_bindgen]
impl RawGame {
    /// Samples the episode (apartment id, task name, seed) and starts it.
    #[wasm_bindgen(constructor)]
    pub fn new(apartment: u32, task: &str, seed: u32) -> Result<RawGame, JsError> {
        RawGame::with_helper(apartment, task, seed, "none")
    }

    /// As `new`, with a helper by its method key (see `rawHelpers`).
    #[wasm_bindgen(js_name = withHelper)]
    pub fn with_helper(apartment: u32, task: &str, seed: u32, helper: &str) -> Result<RawGame, JsError> {
        RawGame::with_options(apartment, task, seed, helper, "{}")
    }

    /// As `withHelper`, with NOPA-family settings as JSON: k, t_prop, w_r, w_c, w_m,
    /// sims, threshold, inverse_planning, return_edges, offer_edges, uniform.
    #[wasm_bindgen(js_name = withOptions)]
    pub fn with_options(apartment: u32, task: &str, seed: u32, helper: &str, options: &str) -> Result<RawGame, JsError> {
        let kind = HelperKind::parse(helper).ok_or_else(|| {
            let keys: Vec<&str> = HelperKind::ALL.iter().map(|k| k.key()).collect();
            JsError::new(&format!("unknown helper '{helper}': use {}", keys.join(", ")))
        })?;
        let opts = crate::agents::HelperOptions::from_json(options).map_err(|e| JsError::new(&e))?;
        let t = TaskType::parse(task).ok_or_else(|| {
            JsError::new(&format!("unknown task '{task}': use setup_table, put_dishwasher, put_fridge, prepare_food or watch_tv"))
        })?;
        let apt = canonical::canonical(apartment).map_err(|e| JsError::new(&e))?;
        let ep = Episode::sample(&apt, Some(apartment), t, seed as u64).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(RawGame { s: Session::with_options(ep, kind, seed as u64, opts) })
    }

    /// Replays an exported recording (as `recordingJson` writes it), checking every
    /// state hash; `upto` stops after that many steps. Throws, naming the first step
    /// that differs, if the recording does not replay.
    #[wasm_bindgen(js_name = fromRecording)]
    pub fn from_recording(json: &str, upto: Option<u32>) -> Result<RawGame, JsError> {
        let rec: crate::session::Recording = serde_json::from_str(json).map_err(|e| JsError::new(&format!("recording: {e}")))?;
        Session::replay(&rec, upto.map(|n| n as usize)).map(|s| RawGame { s }).map_err(|e| JsError::new(&e))
    }

    /// The episode so far as JSON: episode, helper, seed, options, per-step joint
    /// actions, state hashes and belief summaries.
    #[wasm_bindgen(js_name = recordingJson)]
    pub fn recording_json(&self) -> String {
        serde_json::to_string(&self.s.recording()).unwrap_or_default()
    }

    /// Goes back one step by replaying the episode from its seed; returns the new step.
    #[wasm_bindgen(js_name = stepBack)]
    pub fn step_back(&mut self) -> Result<u32, JsError> {
        let rec = self.s.recording();
        let n = rec.steps.len().saturating_sub(1);
        let auto = self.s.autopilot();
        self.s = Session::replay(&rec, Some(n)).map_err(|e| JsError::new(&e))?;
        if auto {
            self.set_autopilot(true);
        }
        Ok(self.s.state().step)
    }

    /// The helper's belief panel (posterior, particles, chosen edge), or `null`.
    pub fn belief(&self) -> Result<JsValue, JsError> {
        match self.s.belief_view() {
            Some(b) => to_js(&b),
            None => Ok(JsValue::NULL),
        }
    }

    /// The helper's event log from entry `from` on: `[{step, text}]`.
    pub fn log(&self, from: u32) -> Result<JsValue, JsError> {
        to_js(&self.s.log().get(from as usize..).unwrap_or(&[]))
    }

    /// The belief's F1 against the true goal after each step (teacher view).
    pub fn f1(&self) -> Vec<f64> {
        self.s.f1_series().to_vec()
    }

    /// Watch mode: the built-in planner plays the main agent (on) or the visitor does (off).
    #[wasm_bindgen(js_name = setAutopilot)]
    pub fn set_autopilot(&mut self, on: bool) {
        let seed = self.s.state().step as u64 ^ 0xa070;
        self.s.set_autopilot(on, seed);
    }

    /// Starts an episode from its JSON (as `episodeJson` writes it).
    #[wasm_bindgen(js_name = fromEpisodeJson)]
    pub fn from_episode_json(json: &str) -> Result<RawGame, JsError> {
        let ep: Episode = serde_json::from_str(json).map_err(|e| JsError::new(&format!("episode file: {e}")))?;
        Ok(RawGame { s: Session::new(ep) })
    }

    /// Everything to draw (see `View` in `src/session.rs`).
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.view())
    }

    /// Choices for a clicked entity: `kind` is "room", "furniture" or "object".
    pub fn options(&self, kind: &str, id: u16) -> Result<JsValue, JsError> {
        let e: Entity = serde_json::from_value(serde_json::json!({"kind": kind, "id": id}))
            .map_err(|_| JsError::new(&format!("unknown entity kind '{kind}': use room, furniture or object")))?;
        to_js(&self.s.options(e))
    }

    /// Queues one of the offered actions for the main agent; throws if it cannot be done now.
    pub fn choose(&mut self, action: JsValue) -> Result<(), JsError> {
        let a: Action = serde_wasm_bindgen::from_value(action).map_err(|e| JsError::new(&format!("not an action: {e}")))?;
        self.s.choose(a).map_err(|e| JsError::new(&e.to_string()))
    }

    pub fn cancel(&mut self) {
        self.s.cancel();
    }

    /// Plays one step if an action is queued; returns the step record or `null`.
    pub fn tick(&mut self) -> Result<JsValue, JsError> {
        match self.s.tick() {
            Some(r) => to_js(r),
            None => Ok(JsValue::NULL),
        }
    }

    pub fn busy(&self) -> bool {
        self.s.busy()
    }

    pub fn hash(&self) -> String {
        self.s.state().hash_hex()
    }

    #[wasm_bindgen(js_name = episodeJson)]
    pub fn episode_json(&self) -> String {
        serde_json::to_string(self.s.episode()).unwrap_or_default()
    }
}
