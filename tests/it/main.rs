//! The native integration tests, one crate (so the library is linked once, not once a file):
//! each module is what a file of `tests/` was. `tests/wasm.rs` runs the wasm ones in Chromium.
#![cfg(not(target_arch = "wasm32"))]

mod common;
#[path = "../golden/helpers.rs"]
#[allow(dead_code)]
mod helpers;
#[path = "../golden/rollout.rs"]
mod golden_rollout;
#[path = "../golden/gpn_forward.rs"]
mod gpn_forward;

mod actions;
mod collect;
mod conformance;
mod determinism;
mod eval_protocol;
mod figures;
mod goalinf;
mod gpn;
mod help;
mod helper_seat;
mod layers;
mod lessons;
mod mains;
mod metrics;
mod no_peeking;
mod planner;
mod properties;
mod recording;
mod registry;
mod rollout;
mod rules;
mod seat_guess;
mod study;
mod tasks;
mod ts_types;
mod vh_import;
mod weights;
