//! Episode runner, metrics and the fixed test set.

#[cfg(not(target_arch = "wasm32"))]
pub mod evaluate;
pub mod gpn_data;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpn_eval;
pub mod metrics;
#[cfg(not(target_arch = "wasm32"))]
pub mod plots;
mod runner;
pub mod testset;

pub use runner::{check_helper, hash_of_records, run_episode, trajectory_hash, unnecessary_changes, RunConfig, Trajectory};
