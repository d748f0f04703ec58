//! The GPN's training data format (docs/original.md §5): per distinct main-agent action the
//! increase of the 136 predicate counts over the start, Δs = max(0, counts_t − counts_0);
//! the target is max(0, final − initial). Stored sparse, one JSON line per episode. The
//! episodes are played in `eval::gpn_data` (playing needs the agents, a layer above).

use crate::task::{Counts, TaskType, N_PRED};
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
