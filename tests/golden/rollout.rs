//! Shared by the native and the wasm determinism tests.
use nopa::task::{Episode, TaskType};
use nopa::world::{canonical, random::random_rollout};

#[derive(serde::Deserialize)]
pub struct Golden {
    pub apartment: u32,
    pub task: String,
    pub seed: u64,
    pub actions_seed: u64,
    pub steps: usize,
    pub hash: String,
}

/// (computed hash, golden hash)
pub fn run() -> (String, String) {
    let g: Golden = serde_json::from_str(include_str!("rollout.json")).expect("golden file parses");
    let apt = canonical::canonical(g.apartment).expect("apartment");
    let ep = Episode::sample(&apt, Some(g.apartment), TaskType::parse(&g.task).expect("task"), g.seed).expect("episode");
    let s = random_rollout(&ep.scene, &ep.init, g.actions_seed, g.steps);
    (s.hash_hex(), g.hash)
}

#[derive(serde::Deserialize)]
pub struct GoldenTrajectory {
    pub episode: u32,
    pub helper: String,
    pub seed: u64,
    pub hash: String,
    /// The same episode and seed under noisy main agents (docs/mains.md), with a helper.
    #[serde(default)]
    pub noisy: Vec<NoisyGolden>,
}

#[derive(serde::Deserialize)]
pub struct NoisyGolden {
    pub main: String,
    pub helper: String,
    pub hash: String,
}

/// The planner-driven episode's trajectory hash: (computed, golden).
pub fn run_trajectory() -> (String, String) {
    use nopa::agents::HelperKind;
    use nopa::eval::{run_episode, testset, trajectory_hash, RunConfig};
    let g: GoldenTrajectory = serde_json::from_str(include_str!("trajectory.json")).expect("golden file parses");
    let set = testset::load().expect("test set");
    let (_, ep) = set.iter().find(|(t, _)| t.id == g.episode).expect("episode");
    let kind = HelperKind::parse(&g.helper).expect("helper");
    let t = run_episode(ep, kind, g.seed, &RunConfig { record: true, ..RunConfig::default() }).expect("runs");
    (trajectory_hash(&t), g.hash)
}

/// The noisy mains' trajectories of the golden episode: (main, computed, golden) each.
pub fn run_noisy_trajectories() -> Vec<(String, String, String)> {
    use nopa::agents::HelperKind;
    use nopa::eval::{run_episode, testset, trajectory_hash, RunConfig};
    use nopa::rollout::MainKind;
    let g: GoldenTrajectory = serde_json::from_str(include_str!("trajectory.json")).expect("golden file parses");
    let set = testset::load().expect("test set");
    let (_, ep) = set.iter().find(|(t, _)| t.id == g.episode).expect("episode");
    g.noisy
        .iter()
        .map(|n| {
            let main = MainKind::parse(&n.main).expect("main");
            let kind = HelperKind::parse(&n.helper).expect("helper");
            let t = run_episode(ep, kind, g.seed, &RunConfig { record: true, main, ..RunConfig::default() }).expect("runs");
            (n.main.clone(), trajectory_hash(&t), n.hash.clone())
        })
        .collect()
}
