//! Latency samples taken in this wasm instance, for `npm run bench:wasm` (`www/core/bench.ts`);
//! never asserted.

use super::{err, now_us, to_js};
use wasm_bindgen::prelude::*;

/// Planner latency: `{main_us: [...], helper_us: [...]}` per call over states of the first
/// test episodes.
#[wasm_bindgen(js_name = rawBenchPlanner)]
pub fn raw_bench_planner(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::planner_samples(episodes as usize, now_us).map_err(err)?)
}

/// GPN latency: microseconds per forward pass + K-goal sampling.
#[wasm_bindgen(js_name = rawBenchGpn)]
pub fn raw_bench_gpn(episodes: u32, k: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::gpn_samples(episodes as usize, k as usize, now_us).map_err(err)?)
}

/// NOPA decision latency: microseconds per helper decision over the first test episodes.
#[wasm_bindgen(js_name = rawBenchNopa)]
pub fn raw_bench_nopa(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::nopa_samples(episodes as usize, now_us).map_err(err)?)
}
