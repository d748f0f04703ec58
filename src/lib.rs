//! nopa: the Online Watch-And-Help world and the NOPA helper (Puig, Shu, Tenenbaum,
//! Torralba, ICRA 2023), for native use and WebAssembly.
//!
//! Layers, imports pointing one way (`tests/it/layers.rs` checks it): [`world`] → [`task`] →
//! [`planner`] → [`gpn`] → [`nopa`] → [`agents`] → [`rollout`] → [`eval`] → [`session`] →
//! [`study`] → the wasm facade (`wasm`, mirrored by `www/core/`) and the CLI.

pub mod agents;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;
mod bench_common;
pub mod eval;
pub mod gpn;
pub mod nopa;
pub mod planner;
pub mod rollout;
pub mod session;
pub mod study;
pub mod task;
pub mod world;

#[cfg(target_arch = "wasm32")]
pub mod wasm;
