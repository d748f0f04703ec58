//! The fixed test set: 100 episodes on the test apartments 3 and 6, the 5 task types in
//! the original test-split proportions (65/64/63/46/55 of 293 → 22/22/21/16/19), fixed
//! by seeds and committed as `data/test_set.json` with each episode's initial-state
//! hash, so every method meets the same episodes and drift is caught.

use crate::task::{Episode, TaskType};
use crate::world::canonical;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TestEntry {
    pub id: u32,
    pub apartment: u32,
    pub task: TaskType,
    pub seed: u64,
    /// Hash of the episode's initial state.
    pub hash: String,
}

const SHARE: [(TaskType, u32); 5] = [
    (TaskType::SetupTable, 22),
    (TaskType::PutDishwasher, 22),
    (TaskType::PutFridge, 21),
    (TaskType::PrepareFood, 16),
    (TaskType::WatchTv, 19),
];

/// Builds the list (used once to write the data file; tests check it reproduces).
pub fn build() -> Vec<TestEntry> {
    let mut out = Vec::new();
    for (t, n) in SHARE {
        for k in 0..n {
            let id = out.len() as u32;
            let apartment = canonical::TEST[(k % 2) as usize];
            let seed = 10_000 + id as u64;
            let hash = episode_of(apartment, t, seed).map(|e| e.init.hash_hex()).unwrap_or_default();
            out.push(TestEntry { id, apartment, task: t, seed, hash });
        }
    }
    out
}

fn episode_of(apartment: u32, task: TaskType, seed: u64) -> Result<Episode, String> {
    let apt = canonical::canonical(apartment)?;
    Episode::sample(&apt, Some(apartment), task, seed).map_err(|e| e.to_string())
}

/// The committed test set, each entry's episode regenerated and checked against its hash.
pub fn load() -> Result<Vec<(TestEntry, Episode)>, String> {
    let entries: Vec<TestEntry> =
        serde_json::from_str(include_str!("../../data/test_set.json")).map_err(|e| format!("data/test_set.json: {e}"))?;
    entries
        .into_iter()
        .map(|t| {
            let ep = episode_of(t.apartment, t.task, t.seed)?;
            if ep.init.hash_hex() != t.hash {
                return Err(format!("test episode {} regenerates differently (hash {} != {})", t.id, ep.init.hash_hex(), t.hash));
            }
            Ok((t, ep))
        })
        .collect()
}
