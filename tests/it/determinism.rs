//! The reference rollout's state hash is a golden value: the wasm test checks the same
//! value in the browser, so native and wasm must agree bit for bit.

use crate::golden_rollout as rollout;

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

/// The noisy mains with NOPA helping: the golden hashes, which the wasm test checks too.
#[test]
fn noisy_main_trajectories_match_the_golden_hashes() {
    for (main, got, want) in rollout::run_noisy_trajectories() {
        assert_eq!(got, want, "{main}: trajectory hash changed; if it changed on purpose, update tests/golden/trajectory.json");
    }
}

/// A noisy main's every draw comes from generators seeded by the rollout seed
/// (`rollout::seeds::main_noise`, `main_lapse`): the same (episode, helper, seed, main) is
/// the same trajectory on every run, a snapshot taken midway goes on the same way, and
/// another seed plays another trajectory.
#[test]
fn a_noisy_main_replays_the_same_trajectory_for_the_same_seed() {
    use nopa::agents::HelperKind;
    use nopa::rollout::{MainKind, Rollout, RolloutConfig};
    use nopa::task::{Episode, TaskType};
    let ep = Episode::canonical(3, TaskType::PrepareFood, 2).unwrap();
    for main in ["boltzmann", "distracted", "human", "boltzmann:0.7", "human:4,0.2"] {
        let main = MainKind::parse(main).unwrap();
        let hashes = |seed: u64| {
            let mut r = Rollout::new(&ep, main, RolloutConfig { helper: HelperKind::HpGt, seed, ..Default::default() }).unwrap();
            let first: Vec<String> = (0..12).map_while(|_| r.step().ok()).map(|s| s.hash).collect();
            let mut snapshot = r.clone();
            let rest: Vec<String> = r.run().into_iter().map(|s| s.hash).collect();
            let again: Vec<String> = snapshot.run().into_iter().map(|s| s.hash).collect();
            assert_eq!(rest, again, "{main}: a snapshot goes on the same way");
            [first, rest].concat()
        };
        assert_eq!(hashes(7), hashes(7), "{main}: same seed, same trajectory");
        assert!((8..12).any(|s| hashes(s) != hashes(7)), "{main}: other seeds, other trajectories");
    }
}
