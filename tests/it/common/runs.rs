//! Hand-built evaluation runs: each helper's lengths on the episodes, one successful run
//! each, as the runner reports them (metrics and figures worked by hand).

use nopa::agents::{HelperKind, HelperOptions};
use nopa::eval::evaluate::{Cell, RawRuns, RunStats};
use nopa::eval::testset::{Split, TestEntry};
use nopa::rollout::MainKind;
use nopa::task::TaskType;

pub fn one_run_each(lengths: &[(HelperKind, &[u32])]) -> RawRuns {
    let n = lengths[0].1.len();
    let mut cells = Vec::new();
    for (h, ls) in lengths {
        for (episode, &length) in ls.iter().enumerate() {
            let stats = RunStats { length, success: true, unnecessary: 0, undone: 0, helper_actions: 0, f1: Vec::new() };
            cells.push(Cell { helper: *h, episode, run: 0, stats });
        }
    }
    let entries = (0..n).map(|i| TestEntry { id: i as u32, apartment: 3, task: TaskType::SetupTable, seed: i as u64, hash: String::new() }).collect();
    let helpers = lengths.iter().map(|(h, _)| *h).collect();
    RawRuns { set: Split::Test, entries, helpers, runs: 1, main: MainKind::Planner, helper_speed: 1.0, options: HelperOptions::default(), shard: None, cells, seconds: 0.0 }
}
