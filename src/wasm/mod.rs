//! The thin wasm-bindgen layer (`Raw*`, as in rapier.js), one file per part of the facade
//! that `www/core/` mirrors file for file: [`meta`] (apartments, tasks, the helper registry),
//! [`bench`], [`study`] (protocols, assignment, CSV), [`game`] (the main agent's seat),
//! [`seat`] (the helper seat), [`world`] and [`rollout`] (the npm package's step function and
//! episode loop). Values cross as plain JSON-compatible objects; errors as JS `Error`s whose
//! message names what is wrong.

pub mod bench;
pub mod game;
pub mod meta;
mod played;
pub mod rollout;
pub mod seat;
pub mod study;
pub mod world;

use crate::session::Entity;
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// `v` as a plain JS value (objects, arrays, numbers; maps as objects).
pub(crate) fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// A JS value read as `T`; the error names `what` it was meant to be.
pub(crate) fn from_js<T: DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// A JSON text read as `T`; the error names `what` it was meant to be.
pub(crate) fn from_json<T: DeserializeOwned>(json: &str, what: &str) -> Result<T, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// An error in words as a JS `Error`.
pub(crate) fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// `performance.now()` in microseconds (window or worker); 0 if unavailable.
pub(crate) fn now_us() -> f64 {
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

/// A clicked entity: `kind` is "room", "furniture" or "object".
pub(crate) fn entity(kind: &str, id: u16) -> Result<Entity, JsError> {
    serde_json::from_value(serde_json::json!({"kind": kind, "id": id}))
        .map_err(|_| JsError::new(&format!("unknown entity kind '{kind}': use room, furniture or object")))
}

/// A canonical apartment's episode by task name (code or paper name); the error names
/// the bad value and what is accepted.
pub(crate) fn sample_episode(apartment: u32, task: &str, seed: u32) -> Result<crate::task::Episode, JsError> {
    let t = crate::task::TaskType::parse(task).ok_or_else(|| err(crate::task::TaskType::unknown(task)))?;
    crate::task::Episode::canonical(apartment, t, seed as u64).map_err(err)
}
