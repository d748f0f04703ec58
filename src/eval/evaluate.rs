//! `owah eval`: every (episode, method, run) in parallel with rayon; per-episode
//! speedups against the main agent alone; a Markdown table and `results.json`.

use super::metrics::{mean_se, speedup};
use super::runner::{run_episode, RunConfig};
use super::testset::TestEntry;
use crate::agents::HelperKind;
use crate::task::{Episode, TaskType};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub speedup_mean: f64,
    pub speedup_se: f64,
    pub success_rate: f64,
    pub mean_length: f64,
    /// Episodes with a speedup (the main agent succeeded alone at least once).
    pub episodes: usize,
}

#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    #[serde(flatten)]
    pub all: Summary,
    pub per_task: BTreeMap<String, Summary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Results {
    pub episodes: usize,
    pub runs: u32,
    pub helper_speed: f64,
    pub methods: BTreeMap<String, MethodResult>,
    /// Seconds of wall time for the whole evaluation.
    pub seconds: f64,
}

/// (length, success) per run, indexed [episode][run].
type Runs = Vec<Vec<(u32, bool)>>;

fn summarise(idx: &[usize], alone: &Runs, helped: &Runs) -> Summary {
    let sp: Vec<f64> = idx.iter().filter_map(|&i| speedup(&alone[i], &helped[i])).collect();
    let runs: Vec<&(u32, bool)> = idx.iter().flat_map(|&i| helped[i].iter()).collect();
    let n = runs.len().max(1) as f64;
    let s = mean_se(&sp);
    Summary {
        speedup_mean: s.mean,
        speedup_se: s.se,
        success_rate: runs.iter().filter(|r| r.1).count() as f64 / n,
        mean_length: runs.iter().map(|r| r.0 as f64).sum::<f64>() / n,
        episodes: sp.len(),
    }
}

/// Runs the evaluation; `tick` is called once per finished run (for a progress bar).
pub fn evaluate(
    set: &[(TestEntry, Episode)],
    methods: &[HelperKind],
    runs: u32,
    cfg: &RunConfig,
    tick: &(dyn Fn() + Sync),
) -> Results {
    let t0 = std::time::Instant::now();
    let mut kinds = vec![HelperKind::None];
    kinds.extend(methods.iter().copied().filter(|m| *m != HelperKind::None));
    let jobs: Vec<(usize, usize, u32)> =
        (0..kinds.len()).flat_map(|k| (0..set.len()).flat_map(move |e| (0..runs).map(move |r| (k, e, r)))).collect();
    let out: Vec<((usize, usize, u32), (u32, bool))> = jobs
        .par_iter()
        .map(|&(k, e, r)| {
            let t = run_episode(&set[e].1, kinds[k], r as u64, cfg);
            tick();
            ((k, e, r), (t.length, t.success))
        })
        .collect();
    let mut table: Vec<Runs> = vec![vec![vec![(0, false); runs as usize]; set.len()]; kinds.len()];
    for ((k, e, r), v) in out {
        table[k][e][r as usize] = v;
    }
    let all: Vec<usize> = (0..set.len()).collect();
    let mut methods_out = BTreeMap::new();
    for (k, kind) in kinds.iter().enumerate() {
        if *kind == HelperKind::None && !methods.contains(&HelperKind::None) {
            continue;
        }
        let per_task = TaskType::ALL
            .iter()
            .map(|t| {
                let idx: Vec<usize> = all.iter().copied().filter(|&i| set[i].0.task == *t).collect();
                (t.name().to_string(), summarise(&idx, &table[0], &table[k]))
            })
            .collect();
        methods_out.insert(kind.key().to_string(), MethodResult { all: summarise(&all, &table[0], &table[k]), per_task });
    }
    Results { episodes: set.len(), runs, helper_speed: cfg.helper_speed, methods: methods_out, seconds: t0.elapsed().as_secs_f64() }
}

/// The results as Markdown tables (overall, then speedup per task type).
pub fn markdown(r: &Results) -> String {
    let mut s = format!(
        "{} test episodes × {} runs, helper speed {} m/step ({:.0} s).\n\n| method | speedup ± SE | success rate | mean length |\n|---|---|---|---|\n",
        r.episodes, r.runs, r.helper_speed, r.seconds
    );
    for (k, m) in &r.methods {
        s += &format!(
            "| {k} | {:.3} ± {:.3} | {:.3} | {:.1} |\n",
            m.all.speedup_mean, m.all.speedup_se, m.all.success_rate, m.all.mean_length
        );
    }
    s += "\nSpeedup per task type:\n\n| method |";
    for t in TaskType::ALL {
        s += &format!(" {} |", t.name());
    }
    s += "\n|---|";
    s += &"---|".repeat(TaskType::ALL.len());
    s += "\n";
    for (k, m) in &r.methods {
        s += &format!("| {k} |");
        for t in TaskType::ALL {
            let x = &m.per_task[t.name()];
            s += &format!(" {:.2} ± {:.2} |", x.speedup_mean, x.speedup_se);
        }
        s += "\n";
    }
    s
}
