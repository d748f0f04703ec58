//! What the selectors list: the canonical apartments, the task types, the helper registry and
//! every helper option (`www/core/meta.ts`).

use super::to_js;
use crate::agents::{defaults, HelperEntry, OPTIONS, REGISTRY};
use crate::task::TaskType;
use crate::world::canonical;
use wasm_bindgen::prelude::*;

/// The canonical apartments: `[{id, name, split}]`.
#[wasm_bindgen(js_name = rawApartments)]
pub fn raw_apartments() -> Result<JsValue, JsError> {
    to_js(&canonical::list())
}

/// The helper registry: `[{kind, key, label, description, family, reads_goal, options,
/// defaults}]`, NOPA first (the page's menu and Teach card read it).
#[wasm_bindgen(js_name = rawHelpers)]
pub fn raw_helpers() -> Result<JsValue, JsError> {
    let v: Vec<_> = REGISTRY.iter().map(|h| HelperEntry { info: *h, defaults: defaults(h.kind) }).collect();
    to_js(&v)
}

/// Every helper option with its label, description and accepted range.
#[wasm_bindgen(js_name = rawOptions)]
pub fn raw_options() -> Result<JsValue, JsError> {
    to_js(&OPTIONS)
}

/// The task types: `[{id, title}]`.
#[wasm_bindgen(js_name = rawTasks)]
pub fn raw_tasks() -> Result<JsValue, JsError> {
    let v: Vec<_> = TaskType::ALL.iter().map(|t| t.info()).collect();
    to_js(&v)
}

/// The task id a name stands for (code or paper name, any case, spaces or hyphens for
/// underscores, as the CLI reads it), or `null`.
#[wasm_bindgen(js_name = rawParseTask)]
pub fn raw_parse_task(name: &str) -> Option<String> {
    TaskType::parse(name).map(|t| t.name().to_string())
}
