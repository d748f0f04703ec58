//! `owah eval`: every (episode, method, run) in parallel with rayon; per-episode
//! speedups against the main agent alone; a Markdown table and `results.json`.

use super::metrics::{mean_se, speedup};
use super::runner::{check_helper, run_episode, RunConfig};
use super::testset::{Split, TestEntry};
use crate::agents::{HelperKind, HelperOptions};
use crate::rollout::MainKind;
use crate::task::{Episode, TaskType};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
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

/// A paired difference of per-episode speedups, A − B over the episodes both have
/// (same episodes, same seeds): the claim "A beats B" is this mean against its SE.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Paired {
    pub mean: f64,
    pub se: f64,
    pub episodes: usize,
}

#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Which fixed set: "test" or "validation".
    pub set: Split,
    pub episodes: usize,
    pub runs: u32,
    /// Who played the main agent, alone and helped (`planner`, `boltzmann:2`, …).
    pub main: MainKind,
    pub helper_speed: f64,
    pub methods: BTreeMap<String, MethodResult>,
    /// Per method with a belief: mean F1 in 20 bins of time normalized by the main
    /// agent's length alone (paper Fig. 4b).
    pub f1_curves: BTreeMap<String, Vec<f64>>,
    /// Per method, the episode's speedup (mean over runs; `None` where the main agent
    /// never succeeded alone), in set order.
    pub per_episode: BTreeMap<String, Vec<Option<f64>>>,
    /// NOPA − each other method, paired by episode (when NOPA is evaluated).
    pub paired_vs_nopa: BTreeMap<String, Paired>,
    /// Seconds of wall time for the whole evaluation (summed over shards).
    pub seconds: f64,
}

/// What the summary needs of one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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

/// One played run of the evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub helper: HelperKind,
    /// Index into the set.
    pub episode: usize,
    pub run: u32,
    pub stats: RunStats,
}

/// Every run an evaluation (or one shard of it) played, with its setup: what
/// `owah eval` writes as `runs.json` and `owah eval-merge` reads back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RawRuns {
    pub set: Split,
    /// The set's entries (ids, tasks, seeds, hashes), in order.
    pub entries: Vec<TestEntry>,
    /// The methods, `none` (the main agent alone) first.
    pub helpers: Vec<HelperKind>,
    pub runs: u32,
    /// Who played the main agent (absent in older files: the planner).
    #[serde(default)]
    pub main: MainKind,
    pub helper_speed: f64,
    pub options: HelperOptions,
    /// `(i, n)`: this holds the jobs whose index is i modulo n (1-based i), or all.
    pub shard: Option<(usize, usize)>,
    pub cells: Vec<Cell>,
    pub seconds: f64,
}

/// Plays every (method, episode, run) of the evaluation, or those of one shard; `tick`
/// is called once per finished run (for a progress bar). Run r uses rollout seed r.
pub fn play(
    split: Split,
    set: &[(TestEntry, Episode)],
    methods: &[HelperKind],
    runs: u32,
    cfg: &RunConfig,
    shard: Option<(usize, usize)>,
    tick: &(dyn Fn() + Sync),
) -> Result<RawRuns, String> {
    let t0 = std::time::Instant::now();
    let mut kinds = vec![HelperKind::None];
    kinds.extend(methods.iter().copied().filter(|m| *m != HelperKind::None));
    if let Some((i, n)) = shard {
        if n == 0 || i == 0 || i > n {
            return Err(format!("--shard {i}/{n}: use i/n with 1 ≤ i ≤ n"));
        }
    }
    let jobs: Vec<(usize, usize, u32)> = (0..kinds.len())
        .flat_map(|k| (0..set.len()).flat_map(move |e| (0..runs).map(move |r| (k, e, r))))
        .enumerate()
        .filter(|(j, _)| shard.is_none_or(|(i, n)| j % n == i - 1))
        .map(|(_, job)| job)
        .collect();
    // A helper that cannot be built fails the whole evaluation before any run.
    if let Some((_, ep)) = set.first() {
        for k in &kinds {
            let c = RunConfig { options: cfg.options.restricted_to(*k), ..cfg.clone() };
            check_helper(ep, *k, &c).map_err(|e| e.to_string())?;
        }
    }
    let cells: Vec<Cell> = jobs
        .par_iter()
        .map(|&(k, e, r)| {
            let c = RunConfig { options: cfg.options.restricted_to(kinds[k]), ..cfg.clone() };
            let t = run_episode(&set[e].1, kinds[k], r as u64, &c).map_err(|e| e.to_string())?;
            tick();
            let stats = RunStats {
                length: t.length,
                success: t.success,
                unnecessary: t.unnecessary,
                undone: t.undone,
                helper_actions: t.helper_actions,
                f1: t.f1,
            };
            Ok(Cell { helper: kinds[k], episode: e, run: r, stats })
        })
        .collect::<Result<_, String>>()?;
    Ok(RawRuns {
        set: split,
        entries: set.iter().map(|(t, _)| t.clone()).collect(),
        helpers: kinds,
        runs,
        main: cfg.main,
        helper_speed: cfg.helper_speed,
        options: cfg.options.clone(),
        shard,
        cells,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Joins the shards of one evaluation; an error names what does not fit (another setup,
/// a run missing or played twice).
pub fn merge(parts: &[RawRuns]) -> Result<RawRuns, String> {
    let Some(first) = parts.first() else { return Err("eval-merge: no runs to merge".into()) };
    let mut out = RawRuns { shard: None, cells: Vec::new(), seconds: 0.0, ..first.clone() };
    for (i, p) in parts.iter().enumerate() {
        let same = p.set == first.set
            && p.entries == first.entries
            && p.helpers == first.helpers
            && p.runs == first.runs
            && p.main == first.main
            && p.helper_speed == first.helper_speed
            && p.options == first.options;
        if !same {
            return Err(format!("eval-merge: part {} was played with another set, helpers, runs, main agent, speed or options than part 1", i + 1));
        }
        out.cells.extend(p.cells.iter().cloned());
        out.seconds += p.seconds;
    }
    out.cells.sort_by_key(|c| (out.helpers.iter().position(|h| *h == c.helper), c.episode, c.run));
    let want = out.helpers.len() * out.entries.len() * out.runs as usize;
    for w in out.cells.windows(2) {
        if (w[0].helper, w[0].episode, w[0].run) == (w[1].helper, w[1].episode, w[1].run) {
            return Err(format!("eval-merge: {} episode {} run {} is in two parts", w[0].helper, w[0].episode, w[0].run));
        }
    }
    if out.cells.len() != want {
        return Err(format!("eval-merge: {} of {want} runs; a shard is missing", out.cells.len()));
    }
    Ok(out)
}

/// Runs the whole evaluation and summarises it.
pub fn evaluate(
    set: &[(TestEntry, Episode)],
    methods: &[HelperKind],
    runs: u32,
    cfg: &RunConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Results, String> {
    summarise_runs(&play(Split::Test, set, methods, runs, cfg, None, tick)?)
}

/// The tables of a complete evaluation (one run, or merged shards).
pub fn summarise_runs(raw: &RawRuns) -> Result<Results, String> {
    if raw.shard.is_some() {
        return Err("a shard holds part of the runs: merge all shards with owah eval-merge".into());
    }
    let kinds = &raw.helpers;
    let runs = raw.runs;
    let n_ep = raw.entries.len();
    let mut table: Vec<Runs> = vec![vec![vec![RunStats::default(); runs as usize]; n_ep]; kinds.len()];
    for c in &raw.cells {
        let k = kinds.iter().position(|h| *h == c.helper).ok_or_else(|| format!("runs: helper {} is not in the list", c.helper))?;
        let slot = table.get_mut(k).and_then(|t| t.get_mut(c.episode)).and_then(|e| e.get_mut(c.run as usize));
        *slot.ok_or_else(|| format!("runs: episode {} run {} is out of range", c.episode, c.run))? = c.stats.clone();
    }
    let all: Vec<usize> = (0..n_ep).collect();
    let mut methods_out = BTreeMap::new();
    let mut f1_curves = BTreeMap::new();
    let mut per_episode = BTreeMap::new();
    for (k, kind) in kinds.iter().enumerate() {
        if let Some(c) = f1_curve(&table[0], &table[k]) {
            f1_curves.insert(kind.key().to_string(), c);
        }
        per_episode.insert(kind.key().to_string(), episode_speedups(&table[0], &table[k]));
    }
    for (k, kind) in kinds.iter().enumerate() {
        let per_task = TaskType::ALL
            .iter()
            .map(|t| {
                let idx: Vec<usize> = all.iter().copied().filter(|&i| raw.entries[i].task == *t).collect();
                (t.name().to_string(), summarise(&idx, &table[0], &table[k]))
            })
            .collect();
        methods_out.insert(kind.key().to_string(), MethodResult { all: summarise(&all, &table[0], &table[k]), per_task });
    }
    let mut paired_vs_nopa = BTreeMap::new();
    if let Some(nopa) = per_episode.get("nopa") {
        for (k, v) in &per_episode {
            if k != "nopa" {
                paired_vs_nopa.insert(k.clone(), paired(nopa, v));
            }
        }
    }
    Ok(Results {
        set: raw.set,
        episodes: n_ep,
        runs,
        main: raw.main,
        helper_speed: raw.helper_speed,
        methods: methods_out,
        f1_curves,
        per_episode,
        paired_vs_nopa,
        seconds: raw.seconds,
    })
}

/// Each episode's speedup of `helped` over `alone` (runs averaged as the paper does).
fn episode_speedups(alone: &Runs, helped: &Runs) -> Vec<Option<f64>> {
    let pairs = |r: &Vec<RunStats>| r.iter().map(|x| (x.length, x.success)).collect::<Vec<_>>();
    alone.iter().zip(helped).map(|(a, h)| speedup(&pairs(a), &pairs(h))).collect()
}

/// A − B over the episodes where both have a speedup.
pub fn paired(a: &[Option<f64>], b: &[Option<f64>]) -> Paired {
    let d: Vec<f64> = a.iter().zip(b).filter_map(|(x, y)| Some((*x)? - (*y)?)).collect();
    let s = mean_se(&d);
    Paired { mean: s.mean, se: s.se, episodes: d.len() }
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
        "{} {} episodes × {} runs, main agent {}, helper speed {} m/step ({:.0} s).\n\n| method | speedup ± SE | success rate | mean length | unnecessary changes | goal objects undone | helper actions |\n|---|---|---|---|---|---|---|\n",
        r.episodes, r.set.name(), r.runs, r.main, r.helper_speed, r.seconds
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
    if !r.paired_vs_nopa.is_empty() {
        s += "\nPaired differences of per-episode speedups, NOPA − method (same episodes, same seeds; \"beats\" means the mean exceeds 2 SE):\n\n| method | NOPA − method ± SE | episodes | NOPA beats it |\n|---|---|---|---|\n";
        for (k, p) in &r.paired_vs_nopa {
            let verdict = if p.mean > 2.0 * p.se { "yes" } else if p.mean < -2.0 * p.se { "no: it beats NOPA" } else { "no: a tie" };
            s += &format!("| {k} | {:+.3} ± {:.3} | {} | {verdict} |\n", p.mean, p.se, p.episodes);
        }
    }
    if !r.f1_curves.is_empty() {
        s += "\nMean F1 of the helper's live particles against the true goal (20 bins of time normalized by the main agent's length alone):\n\n| method | mean | t=0.1 | t=0.3 | t=0.5 | t=0.7 | t=0.9 |\n|---|---|---|---|---|---|---|\n";
        for (k, c) in &r.f1_curves {
            let mean = c.iter().sum::<f64>() / c.len() as f64;
            s += &format!("| {k} | {mean:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |\n", c[2], c[6], c[10], c[14], c[18]);
        }
    }
    s
}
