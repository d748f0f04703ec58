//! Training data for the GPN (spec §5): main-agent-alone planner episodes on training
//! apartments only — the canonical train split 0, 1, 2, 4, 5 and procedurally generated
//! ones, never the test apartments 3 and 6. Per distinct main-agent action (consecutive
//! identical walks condensed, as in the original) the increase of the 136 predicate
//! counts over the start, Δs = max(0, counts_t − counts_0); the target is
//! max(0, final − initial). Stored sparse, one JSON line per episode.

use crate::agents::{Idle, Observation, PlannerAgent, Policy};
use crate::task::{counts, Counts, Episode, TaskType, N_PRED};
use crate::world::{canonical, gen, step_mut, Action, AgentId, Outcome};
use serde::{Deserialize, Serialize};

/// A sparse count vector: (predicate index, count) for the non-zero entries.
pub type Sparse = Vec<(u16, u8)>;

pub fn sparse(c: &Counts) -> Sparse {
    c.iter().enumerate().filter(|(_, v)| **v > 0).map(|(i, v)| (i as u16, *v)).collect()
}

pub fn dense(s: &Sparse) -> Counts {
    let mut c = [0u8; N_PRED];
    for &(i, v) in s {
        if let Some(x) = c.get_mut(i as usize) {
            *x = v;
        }
    }
    c
}

/// Δ = max(0, a − b) per predicate.
pub fn increase(a: &Counts, b: &Counts) -> Counts {
    let mut c = [0u8; N_PRED];
    for i in 0..N_PRED {
        c[i] = a[i].saturating_sub(b[i]);
    }
    c
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    pub id: u64,
    /// "canonical-N" or "generated-SEED".
    pub apartment: String,
    pub task: TaskType,
    pub success: bool,
    pub length: u32,
    /// The goal as class-level counts.
    pub goal: Sparse,
    /// max(0, final − initial) counts: the training target.
    pub target: Sparse,
    /// Δs after each distinct main-agent action.
    pub steps: Vec<Sparse>,
}

/// Which apartment episode `id` uses: half canonical train apartments, half generated.
fn apartment_for(id: u64) -> (String, crate::world::Apartment) {
    if id % 2 == 0 {
        let a = canonical::TRAIN[((id / 2) % 5) as usize];
        (format!("canonical-{a}"), canonical::canonical(a).unwrap_or_else(|_| gen::generate(a as u64, None)))
    } else {
        // Generated apartments are never the test apartments (those are fixed data).
        let seed = 1_000_000 + id / 2;
        (format!("generated-{seed}"), gen::generate(seed, None))
    }
}

/// Plays training episode `id` with the main planner agent alone and records it.
pub fn record_episode(id: u64) -> Option<EpisodeRecord> {
    let (name, apt) = apartment_for(id);
    let task = TaskType::ALL[(id % 5) as usize];
    let ep = Episode::sample(&apt, None, task, id).ok()?;
    Some(play(&ep, id, name))
}

fn play(ep: &Episode, id: u64, apartment: String) -> EpisodeRecord {
    let scene = &ep.scene;
    let mut state = ep.init.clone();
    let c0 = counts(scene, &state);
    let mut main = PlannerAgent::main(ep.goal.clone(), id ^ 0x6a7a);
    let mut idle = Idle;
    let mut last: [Option<(Action, Outcome)>; 2] = [None, None];
    let mut steps = Vec::new();
    let mut prev: Option<Action> = None;
    let max = crate::eval::MAX_STEPS;
    while !ep.goal.is_satisfied(scene, &state) && state.step < max {
        let obs = |me: AgentId| Observation { scene, state: &state, me, own_last: last[me.index()], other_last: last[me.other().index()] };
        let a = main.act(&obs(AgentId::Main));
        let h = idle.act(&obs(AgentId::Helper));
        let out = step_mut(scene, &mut state, [a, h]);
        last = [Some((a, out[0])), Some((h, out[1]))];
        if prev != Some(a) {
            steps.push(sparse(&increase(&counts(scene, &state), &c0)));
        }
        prev = Some(a);
    }
    let success = ep.goal.is_satisfied(scene, &state);
    EpisodeRecord {
        id,
        apartment,
        task: ep.task,
        success,
        length: state.step,
        goal: sparse(&ep.goal.counts(scene)),
        target: sparse(&increase(&counts(scene, &state), &c0)),
        steps,
    }
}

/// Episodes per shard file.
pub const SHARD: u64 = 100;

pub fn shard_name(k: u64) -> String {
    format!("shard_{k:05}.jsonl")
}

/// Reads every shard in `dir` (episodes sorted by id); `limit` keeps ids below it.
pub fn load_dir(dir: &std::path::Path, limit: Option<u64>) -> Result<Vec<EpisodeRecord>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read data directory {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("shard_") && n.ends_with(".jsonl")))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("no shard_*.jsonl files in {}", dir.display()));
    }
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        for (n, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let r: EpisodeRecord = serde_json::from_str(line).map_err(|e| format!("{} line {}: {e}", f.display(), n + 1))?;
            if limit.is_none_or(|l| r.id < l) {
                out.push(r);
            }
        }
    }
    out.sort_by_key(|r| r.id);
    Ok(out)
}
