//! The reference rollout's state hash is a golden value: the wasm test checks the same
//! value in the browser, so native and wasm must agree bit for bit.
#![cfg(not(target_arch = "wasm32"))]

#[path = "golden/rollout.rs"]
mod rollout;

#[test]
fn reference_rollout_matches_the_golden_hash() {
    let (got, want) = rollout::run();
    assert_eq!(got, want, "native rollout hash changed; if the world rules changed on purpose, update tests/golden/rollout.json");
}

#[test]
fn planner_trajectory_matches_the_golden_hash() {
    let (got, want) = rollout::run_trajectory();
    assert_eq!(got, want, "trajectory hash changed; if the planner changed on purpose, update tests/golden/trajectory.json");
}
