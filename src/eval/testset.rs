//! The fixed episode sets, 100 episodes each in the original test-split task proportions
//! (65/64/63/46/55 of 293 → 22/22/21/16/19), fixed by seeds and committed with each
//! episode's initial-state hash, so every method meets the same episodes and drift is
//! caught:
//! - the test set (`data/test_set.json`): the test apartments 3 and 6, seeds 10 000 + id;
//!   run once for the committed tables;
//! - the validation set (`data/validation_set.json`): the training apartments 0, 1, 2, 4,
//!   5, seeds 20 000 + id (GPN training episodes use seeds below 6 000); every choice,
//!   weight and threshold is tuned on it.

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

/// Which fixed set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    Test,
    Validation,
}

impl Split {
    pub fn name(self) -> &'static str {
        match self {
            Split::Test => "test",
            Split::Validation => "validation",
        }
    }
    pub fn parse(s: &str) -> Result<Split, String> {
        match s.trim() {
            "test" => Ok(Split::Test),
            "validation" | "val" => Ok(Split::Validation),
            _ => Err(format!("unknown set '{s}': use test or validation")),
        }
    }
    fn apartments(self) -> &'static [u32] {
        match self {
            Split::Test => &canonical::TEST,
            Split::Validation => &canonical::TRAIN,
        }
    }
    fn first_seed(self) -> u64 {
        match self {
            Split::Test => 10_000,
            Split::Validation => 20_000,
        }
    }
    /// The committed list as JSON text.
    pub fn data(self) -> &'static str {
        match self {
            Split::Test => include_str!("../../data/test_set.json"),
            Split::Validation => include_str!("../../data/validation_set.json"),
        }
    }
}

/// Builds a set's list: per task type in turn, apartments round robin, seeds counting up.
pub fn build_split(split: Split) -> Vec<TestEntry> {
    let apts = split.apartments();
    let mut out = Vec::new();
    for (t, n) in SHARE {
        for k in 0..n {
            let id = out.len() as u32;
            let apartment = apts[(k as usize) % apts.len()];
            let seed = split.first_seed() + id as u64;
            let hash = episode_of(apartment, t, seed).map(|e| e.init.hash_hex()).unwrap_or_default();
            out.push(TestEntry { id, apartment, task: t, seed, hash });
        }
    }
    out
}

fn episode_of(apartment: u32, task: TaskType, seed: u64) -> Result<Episode, String> {
    Episode::canonical(apartment, task, seed)
}

/// The committed test set, each entry's episode regenerated and checked against its hash.
pub fn load() -> Result<Vec<(TestEntry, Episode)>, String> {
    load_split(Split::Test)
}

/// A committed set, each entry's episode regenerated and checked against its hash.
pub fn load_split(split: Split) -> Result<Vec<(TestEntry, Episode)>, String> {
    let file = format!("data/{}_set.json", split.name());
    let entries: Vec<TestEntry> = serde_json::from_str(split.data()).map_err(|e| format!("{file}: {e}"))?;
    entries
        .into_iter()
        .map(|t| {
            let ep = episode_of(t.apartment, t.task, t.seed)?;
            if ep.init.hash_hex() != t.hash {
                return Err(format!("{file}: episode {} regenerates differently (hash {} != {})", t.id, ep.init.hash_hex(), t.hash));
            }
            Ok((t, ep))
        })
        .collect()
}
