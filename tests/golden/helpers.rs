//! Golden trajectories of every helper in the registry on two page episodes (apartment,
//! task, seed: the seed samples the episode and seeds the rollout, as on the page).
//! Checked natively (the rollout, `owah run`, the page's session), in wasm, and in the
//! browser (the npm package and the page). Regenerate on purpose, after a change of a
//! helper's behaviour, with:
//!
//!     UPDATE_GOLDEN=1 cargo test --test it conformance::
use nopa::agents::HelperKind;
use nopa::rollout::{MainKind, Rollout, RolloutConfig};
use nopa::task::{Episode, TaskType};
use nopa::world::canonical;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const JSON: &str = include_str!("helpers.json");

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Steps played.
    pub steps: u32,
    pub success: bool,
    /// The state hash at the end.
    pub final_hash: String,
    /// One hash over every step's state hash (`owah run --json`'s `trajectory_hash`).
    pub trajectory_hash: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Case {
    pub apartment: u32,
    pub task: String,
    pub seed: u64,
    /// Per helper key.
    pub helpers: BTreeMap<String, Outcome>,
}

pub fn cases() -> Vec<Case> {
    serde_json::from_str(JSON).expect("tests/golden/helpers.json parses")
}

pub fn episode(c: &Case) -> Episode {
    let apt = canonical::canonical(c.apartment).expect("apartment");
    Episode::sample(&apt, Some(c.apartment), TaskType::parse(&c.task).expect("task"), c.seed).expect("episode")
}

/// Plays `c` with `helper` through the rollout, the planner as the main agent.
pub fn play(c: &Case, helper: HelperKind) -> Outcome {
    let mut r = Rollout::new(&episode(c), MainKind::Planner, RolloutConfig { helper, seed: c.seed, ..Default::default() }).expect("helper builds");
    let recs = r.run();
    Outcome {
        steps: r.state().step,
        success: r.success(),
        final_hash: r.state().hash_hex(),
        trajectory_hash: nopa::eval::hash_of_records(&recs),
    }
}

/// The external-helper golden (`tests/golden/external_helper.json`): a fixed list of
/// helper actions, one per step, played from outside in the helper seat beside the planner.
/// The list is what a helper policy of the registry chose on a case of `helpers.json`, so
/// the expected trajectory is that policy's golden there: the seat must not care whether a
/// policy or a person chose the same actions.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ExternalHelper {
    /// Index into `helpers.json`.
    pub case: usize,
    /// The helper whose choices the list is, and whose golden outcome it must give.
    pub same_as: String,
    /// The helper's action at every step (the warm-up's waits included).
    pub actions: Vec<nopa::world::Action>,
}

pub const EXTERNAL_JSON: &str = include_str!("external_helper.json");

pub fn external_helper() -> ExternalHelper {
    serde_json::from_str(EXTERNAL_JSON).expect("tests/golden/external_helper.json parses")
}

/// Plays `actions` in the external helper seat of case `c`, the planner as the main agent:
/// each step, the step's action is chosen (after the warm-up), then the step is played.
pub fn play_external(c: &Case, actions: &[nopa::world::Action]) -> Outcome {
    let cfg = RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() };
    let mut r = Rollout::new(&episode(c), MainKind::Planner, cfg).expect("rollout");
    let mut recs = Vec::new();
    for (i, &a) in actions.iter().enumerate() {
        if r.finished() {
            break;
        }
        if r.state().step >= nopa::task::WARMUP {
            r.choose_helper(a).unwrap_or_else(|e| panic!("step {}: {a:?}: {e}", i + 1));
        }
        recs.push(r.step().unwrap_or_else(|e| panic!("step {}: {e}", i + 1)));
    }
    Outcome { steps: r.state().step, success: r.success(), final_hash: r.state().hash_hex(), trajectory_hash: nopa::eval::hash_of_records(&recs) }
}
