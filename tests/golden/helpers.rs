//! Golden trajectories of every helper in the registry on two page episodes (apartment,
//! task, seed: the seed samples the episode and seeds the rollout, as on the page).
//! Checked natively (the rollout, `owah run`, the page's session), in wasm, and in the
//! browser (the npm package and the page). Regenerate on purpose, after a change of a
//! helper's behaviour, with:
//!
//!     UPDATE_GOLDEN=1 cargo test --test conformance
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
