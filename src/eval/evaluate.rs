//! `owah eval`: every (episode, method, run) in parallel with rayon; per-episode
//! speedups against the main agent alone; a Markdown table and `results.json`.

use super::metrics::{mean_se, speedup};
use super::runner::{check_helper, run_episode, RunConfig};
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
    /// Mean objects left moved but serving no goal predicate, per run.
    pub unnecessary: f64,
    /// Mean helper grabs of objects already in a goal place, per run.
    pub undone: f64,
    /// Mean helper actions other than waiting, per run.
    pub helper_actions: f64,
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
    /// Per method with a belief: mean F1 in 20 bins of time normalized by the main
    /// agent's length alone (paper Fig. 4b).
    pub f1_curves: BTreeMap<String, Vec<f64>>,
    /// Seconds of wall time for the whole evaluation.
    pub seconds: f64,
}

/// What the summary needs of one run.
#[derive(Clone, Debug, Default)]
pub struct RunStats {
    pub length: u32,
    pub success: bool,
    pub unnecessary: u32,
    pub undone: u32,
    pub helper_actions: u32,
    pub f1: Vec<(u32, f64)>,
}

/// Indexed [episode][run].
type Runs = Vec<Vec<RunStats>>;

fn summarise(idx: &[usize], alone: &Runs, helped: &Runs) -> Summary {
    let pairs = |r: &Vec<RunStats>| r.iter().map(|x| (x.length, x.success)).collect::<Vec<_>>();
    let sp: Vec<f64> = idx.iter().filter_map(|&i| speedup(&pairs(&alone[i]), &pairs(&helped[i]))).collect();
    let runs: Vec<&RunStats> = idx.iter().flat_map(|&i| helped[i].iter()).collect();
    let n = runs.len().max(1) as f64;
    let s = mean_se(&sp);
    let avg = |f: fn(&RunStats) -> f64| runs.iter().map(|r| f(r)).sum::<f64>() / n + 0.0;
    Summary {
        speedup_mean: s.mean,
        speedup_se: s.se,
        success_rate: avg(|r| r.success as u8 as f64),
        mean_length: avg(|r| r.length as f64),
        unnecessary: avg(|r| r.unnecessary as f64),
        undone: avg(|r| r.undone as f64),
        helper_actions: avg(|r| r.helper_actions as f64),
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
) -> Result<Results, String> {
    let t0 = std::time::Instant::now();
    let mut kinds = vec![HelperKind::None];
    kinds.extend(methods.iter().copied().filter(|m| *m != HelperKind::None));
    let jobs: Vec<(usize, usize, u32)> =
        (0..kinds.len()).flat_map(|k| (0..set.len()).flat_map(move |e| (0..runs).map(move |r| (k, e, r)))).collect();
    // A helper that cannot be built fails the whole evaluation before any run.
    if let Some((_, ep)) = set.first() {
        for k in &kinds {
            let c = RunConfig { options: cfg.options.restricted_to(*k), ..cfg.clone() };
            check_helper(ep, *k, &c).map_err(|e| e.to_string())?;
        }
    }
    let out: Vec<((usize, usize, u32), RunStats)> = jobs
        .par_iter()
        .map(|&(k, e, r)| {
            let c = RunConfig { options: cfg.options.restricted_to(kinds[k]), ..cfg.clone() };
            let t = run_episode(&set[e].1, kinds[k], r as u64, &c).map_err(|e| e.to_string())?;
            tick();
            let st = RunStats {
                length: t.length,
                success: t.success,
                unnecessary: t.unnecessary,
                undone: t.undone,
                helper_actions: t.helper_actions,
                f1: t.f1,
            };
            Ok(((k, e, r), st))
        })
        .collect::<Result<_, String>>()?;
    let mut table: Vec<Runs> = vec![vec![vec![RunStats::default(); runs as usize]; set.len()]; kinds.len()];
    for ((k, e, r), v) in out {
        table[k][e][r as usize] = v;
    }
    let all: Vec<usize> = (0..set.len()).collect();
    let mut methods_out = BTreeMap::new();
    let mut f1_curves = BTreeMap::new();
    for (k, kind) in kinds.iter().enumerate() {
        if let Some(c) = f1_curve(&table[0], &table[k]) {
            f1_curves.insert(kind.key().to_string(), c);
        }
    }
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
    Ok(Results { episodes: set.len(), runs, helper_speed: cfg.helper_speed, methods: methods_out, f1_curves, seconds: t0.elapsed().as_secs_f64() })
}

/// Bins of normalized time for the F1 curves.
pub const F1_BINS: usize = 20;

/// Mean F1 per bin of t / L_alone (the episode's mean successful length alone); bins
/// past the end of a run keep its last value. None if no run has a belief.
fn f1_curve(alone: &Runs, helped: &Runs) -> Option<Vec<f64>> {
    let mut sum = [0.0; F1_BINS];
    let mut n = [0usize; F1_BINS];
    for (a, h) in alone.iter().zip(helped) {
        let ok: Vec<f64> = a.iter().filter(|r| r.success).map(|r| r.length as f64).collect();
        if ok.is_empty() {
            continue;
        }
        let la = ok.iter().sum::<f64>() / ok.len() as f64;
        for run in h.iter().filter(|r| !r.f1.is_empty()) {
            let mut per = [None; F1_BINS];
            for &(t, f) in &run.f1 {
                let b = ((t as f64 / la) * F1_BINS as f64) as usize;
                if b < F1_BINS {
                    per[b] = Some(f);
                }
            }
            let mut last = run.f1[0].1;
            for b in 0..F1_BINS {
                last = per[b].unwrap_or(last);
                sum[b] += last;
                n[b] += 1;
            }
        }
    }
    (n[0] > 0).then(|| (0..F1_BINS).map(|b| sum[b] / n[b].max(1) as f64).collect())
}

/// The results as Markdown tables (overall, then speedup per task type).
pub fn markdown(r: &Results) -> String {
    let mut s = format!(
        "{} test episodes × {} runs, helper speed {} m/step ({:.0} s).\n\n| method | speedup ± SE | success rate | mean length | unnecessary changes | goal objects undone | helper actions |\n|---|---|---|---|---|---|---|\n",
        r.episodes, r.runs, r.helper_speed, r.seconds
    );
    for (k, m) in &r.methods {
        s += &format!(
            "| {k} | {:.3} ± {:.3} | {:.3} | {:.1} | {:.2} | {:.2} | {:.1} |\n",
            m.all.speedup_mean, m.all.speedup_se, m.all.success_rate, m.all.mean_length, m.all.unnecessary, m.all.undone, m.all.helper_actions
        );
    }
    let per_task = |title: &str, f: fn(&Summary) -> String| {
        let mut s = format!("\n{title}:\n\n| method |");
        for t in TaskType::ALL {
            s += &format!(" {} |", t.name());
        }
        s += "\n|---|";
        s += &"---|".repeat(TaskType::ALL.len());
        s += "\n";
        for (k, m) in &r.methods {
            s += &format!("| {k} |");
            for t in TaskType::ALL {
                s += &format!(" {} |", f(&m.per_task[t.name()]));
            }
            s += "\n";
        }
        s
    };
    s += &per_task("Speedup per task type", |x| format!("{:.2} ± {:.2}", x.speedup_mean, x.speedup_se));
    s += &per_task("Success rate per task type", |x| format!("{:.2}", x.success_rate));
    s += &per_task("Unnecessary state changes per run, per task type", |x| format!("{:.2}", x.unnecessary));
    if !r.f1_curves.is_empty() {
        s += "\nMean F1 of the helper's live particles against the true goal (20 bins of time normalized by the main agent's length alone):\n\n| method | mean | t=0.1 | t=0.3 | t=0.5 | t=0.7 | t=0.9 |\n|---|---|---|---|---|---|---|\n";
        for (k, c) in &r.f1_curves {
            let mean = c.iter().sum::<f64>() / c.len() as f64;
            s += &format!("| {k} | {mean:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |\n", c[2], c[6], c[10], c[14], c[18]);
        }
    }
    s
}
