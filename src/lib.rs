//! nopa: the Online Watch-And-Help world and the NOPA helper (Puig, Shu, Tenenbaum,
//! Torralba, ICRA 2023), for native use and WebAssembly.
//!
//! Layers, imports pointing one way: [`world`] → [`task`] → planner → gpn → nopa →
//! [`agents`] → eval; [`session`] and the wasm facade sit on top.

pub mod agents;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;
pub mod bench_common;
pub mod eval;
pub mod gpn;
pub mod nopa;
pub mod planner;
pub mod session;
pub mod task;
pub mod world;

#[cfg(target_arch = "wasm32")]
pub mod wasm_api;
#[cfg(target_arch = "wasm32")]
pub mod wasm_raw;
