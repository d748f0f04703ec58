//! `owah analyze`: the human study's table and Fig. 4d from exported trial rows of many
//! participants. Per condition: speedup L_alone / L_helped − 1 per episode against the
//! same episode's alone trials (L_alone = mean length of its successful alone trials, a
//! failed helped trial counting its step limit, as in the original evaluation:
//! docs/original.md §7), mean ± SE over episodes; success rate; mean answers. With planner
//! runs: the same speedups with the built-in planner as the main agent on the same episodes
//! (rollout seed 0), and the paired t-test of NOPA's human speedups against its planner
//! speedups over episodes.

use super::protocol::{resolve, EpisodeRef};
use super::rows::{Answer, TrialRow};
use super::stats::{paired_t, TTest};
use crate::agents::{HelperKind, HelperOptions};
use crate::eval::metrics::{mean_se, speedup, MeanSe};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

#[derive(Clone, Debug, Serialize)]
pub struct ConditionResult {
    pub helper: HelperKind,
    pub trials: usize,
    pub success_rate: f64,
    /// Over the episodes that have both alone and helped trials (`None` for the alone condition).
    pub speedup: Option<MeanSe>,
    pub per_episode: BTreeMap<String, Option<f64>>,
    /// Mean of each rating question.
    pub answers: BTreeMap<String, MeanSe>,
    /// The planner as the main agent on the same episodes.
    pub planner_speedup: Option<MeanSe>,
    pub planner_per_episode: BTreeMap<String, Option<f64>>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    pub participants: usize,
    pub trials: usize,
    pub episodes: Vec<String>,
    /// The condition whose helper is `none`.
    pub alone: String,
    pub conditions: BTreeMap<String, ConditionResult>,
    /// NOPA with humans vs NOPA with the planner, paired over episodes.
    pub nopa_human_vs_planner: Option<TTest>,
}

/// Episode ids as the rows write them ("test:3", "a3/setup_table/7") back to episodes.
pub fn episode_ref(id: &str) -> Result<EpisodeRef, String> {
    if let Some(n) = id.strip_prefix("test:") {
        return n.parse().map(|t| EpisodeRef { test: Some(t), ..Default::default() }).map_err(|_| format!("episode '{id}': not a test-set id"));
    }
    let parts: Vec<&str> = id.split('/').collect();
    if let [a, t, s] = parts.as_slice() {
        let a = a.strip_prefix('a').and_then(|x| x.parse().ok());
        let task = crate::task::TaskType::parse(t);
        if let (Some(a), Some(task), Ok(seed)) = (a, task, s.parse()) {
            return Ok(EpisodeRef { apartment: Some(a), task: Some(task), seed: Some(seed), ..Default::default() });
        }
    }
    Err(format!("episode '{id}': use test:N or aA/task/seed"))
}

/// Runs the planner as the main agent: the length and success of one run of `helper` on
/// the episode `id`.
pub type PlannerRun<'a> = &'a dyn Fn(&str, HelperKind, &HelperOptions) -> Result<(u32, bool), String>;

/// The native planner run (rollout seed 0, as the page's trials).
pub fn planner_run(id: &str, helper: HelperKind, options: &HelperOptions) -> Result<(u32, bool), String> {
    let r = resolve(&episode_ref(id)?, id).map_err(|e| e.to_string())?;
    let ep = r.episode()?;
    let cfg = crate::eval::RunConfig { options: options.clone(), ..Default::default() };
    let t = crate::eval::run_episode(&ep, helper, 0, &cfg).map_err(|e| e.to_string())?;
    Ok((t.length, t.success))
}

fn counted(t: &TrialRow) -> (u32, bool) {
    (if t.success { t.length } else { t.max_steps }, t.success)
}

/// Analyses test trials (practice rows are left out); `planner` adds the planner columns.
/// `options` are each condition's helper options (from the protocol), for the planner runs.
pub fn analyze(rows: &[TrialRow], options: &BTreeMap<String, HelperOptions>, planner: Option<PlannerRun>) -> Result<Analysis, String> {
    let mut seen = BTreeSet::new();
    let trials: Vec<&TrialRow> = rows.iter().filter(|t| !t.practice && seen.insert(t.row_id.clone())).collect();
    if trials.is_empty() {
        return Err("no test trials in the data (practice trials are not analysed)".into());
    }
    let alones: BTreeSet<&str> = trials.iter().filter(|t| t.helper == HelperKind::None).map(|t| t.condition.as_str()).collect();
    let alone = match alones.len() {
        1 => alones.into_iter().next().unwrap_or_default().to_string(),
        0 => return Err("no alone trials (helper none): speedups need each episode's length alone".into()),
        _ => return Err(format!("several conditions without a helper ({}): keep one", alones.into_iter().collect::<Vec<_>>().join(", "))),
    };
    let episodes: Vec<String> = trials.iter().map(|t| t.episode.clone()).collect::<BTreeSet<_>>().into_iter().collect();
    let by = |cond: &str, ep: &str| -> Vec<(u32, bool)> { trials.iter().filter(|t| t.condition == cond && t.episode == ep).map(|t| counted(t)).collect() };
    let mut planner_alone: BTreeMap<String, Vec<(u32, bool)>> = BTreeMap::new();
    if let Some(run) = planner {
        for e in &episodes {
            planner_alone.insert(e.clone(), vec![run(e, HelperKind::None, &HelperOptions::default())?]);
        }
    }
    let mut conditions = BTreeMap::new();
    let keys: BTreeSet<&str> = trials.iter().map(|t| t.condition.as_str()).collect();
    for key in keys {
        let mine: Vec<&&TrialRow> = trials.iter().filter(|t| t.condition == key).collect();
        let helper = mine[0].helper;
        if let Some(other) = mine.iter().find(|t| t.helper != helper) {
            return Err(format!("condition '{key}' has trials with helper {} and {}", helper, other.helper));
        }
        let mut answers: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for t in &mine {
            for (q, a) in &t.answers {
                if let Answer::Rating(n) = a {
                    answers.entry(q.clone()).or_default().push(*n as f64);
                }
            }
        }
        let helped = key != alone;
        let mut per_episode = BTreeMap::new();
        let mut planner_per_episode = BTreeMap::new();
        if helped {
            for e in &episodes {
                let h = by(key, e);
                if h.is_empty() {
                    continue;
                }
                per_episode.insert(e.clone(), speedup(&by(&alone, e), &h));
                if let Some(run) = planner {
                    let opts = options.get(key).cloned().unwrap_or_default();
                    let r = run(e, helper, &opts)?;
                    planner_per_episode.insert(e.clone(), speedup(&planner_alone[e], &[(if r.1 { r.0 } else { crate::task::MAX_STEPS }, r.1)]));
                }
            }
        }
        let vals = |m: &BTreeMap<String, Option<f64>>| -> Vec<f64> { m.values().flatten().copied().collect() };
        conditions.insert(
            key.to_string(),
            ConditionResult {
                helper,
                trials: mine.len(),
                success_rate: mine.iter().filter(|t| t.success).count() as f64 / mine.len() as f64,
                // None, not 0 ± 0, where no episode has a speedup (no successful alone trial).
                speedup: helped.then(|| mean_se(&vals(&per_episode))).filter(|m| m.n > 0),
                planner_speedup: (helped && planner.is_some()).then(|| mean_se(&vals(&planner_per_episode))).filter(|m| m.n > 0),
                per_episode,
                planner_per_episode,
                answers: answers.into_iter().map(|(q, v)| (q, mean_se(&v))).collect(),
            },
        );
    }
    let nopa_human_vs_planner = conditions.values().find(|c| c.helper == HelperKind::Nopa).and_then(|c| {
        let (h, p): (Vec<f64>, Vec<f64>) = c
            .per_episode
            .iter()
            .filter_map(|(e, h)| Some(((*h)?, (*c.planner_per_episode.get(e)?)?)))
            .unzip();
        paired_t(&h, &p)
    });
    Ok(Analysis {
        participants: trials.iter().map(|t| &t.participant).collect::<BTreeSet<_>>().len(),
        trials: trials.len(),
        episodes,
        alone,
        conditions,
        nopa_human_vs_planner,
    })
}

/// The table in Markdown.
pub fn markdown(a: &Analysis) -> String {
    let mut s = format!(
        "# Human study\n\n{} participants, {} test trials, {} episodes; speedup against the same episode's alone trials (condition `{}`), mean ± SE over episodes.\n\n",
        a.participants, a.trials, a.episodes.len(), a.alone
    );
    let qs: BTreeSet<&String> = a.conditions.values().flat_map(|c| c.answers.keys()).collect();
    s += "| condition | helper | trials | success | speedup (human) | speedup (planner) |";
    for q in &qs {
        s += &format!(" {q} |");
    }
    s += "\n|---|---|---|---|---|---|";
    s += &"---|".repeat(qs.len());
    s += "\n";
    let ms = |m: &Option<MeanSe>| m.map_or("—".to_string(), |m| format!("{:.2} ± {:.2} (n {})", m.mean, m.se, m.n));
    for (k, c) in &a.conditions {
        s += &format!("| {k} | {} | {} | {:.0}% | {} | {} |", c.helper.label(), c.trials, 100.0 * c.success_rate, ms(&c.speedup), ms(&c.planner_speedup));
        for q in &qs {
            s += &c.answers.get(*q).map_or(" — |".to_string(), |m| format!(" {:.2} ± {:.2} |", m.mean, m.se));
        }
        s += "\n";
    }
    match &a.nopa_human_vs_planner {
        Some(t) => s += &format!("\nNOPA, human vs planner main agent (paired over {} episodes): t({}) = {:.2}, p = {:.2}; mean difference {:.3}.\n", t.n, t.df, t.t, t.p, t.mean),
        None => s += "\nNOPA, human vs planner: no paired test (needs NOPA trials, planner runs and at least 2 episodes with both).\n",
    }
    s
}

/// Fig. 4d: speedup ± SE per helped condition, human and planner main agents side by side.
pub fn figure(a: &Analysis) -> String {
    let rows: Vec<(&String, &ConditionResult)> = a.conditions.iter().filter(|(_, c)| c.speedup.is_some()).collect();
    let vals: Vec<f64> = rows.iter().flat_map(|(_, c)| [c.speedup, c.planner_speedup]).flatten().flat_map(|m| [m.mean - m.se, m.mean + m.se]).collect();
    let lo = vals.iter().copied().fold(0.0f64, f64::min).min(0.0);
    let hi = vals.iter().copied().fold(0.1f64, f64::max);
    let (w, h, l, top, bottom) = (120.0 + 110.0 * rows.len() as f64, 300.0, 50.0, 20.0, 60.0);
    let ph = h - top - bottom;
    let y = |v: f64| top + ph * (hi - v) / (hi - lo).max(1e-9);
    let mut s = format!(r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12" role="img" aria-label="Speedup by helper, human and planner main agents">"##);
    s += &format!(r##"<line x1="{l}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="black"/>"##, w - 10.0, y(0.0), y(0.0));
    s += &format!(r##"<text x="12" y="{:.1}" transform="rotate(-90 12 {:.1})" text-anchor="middle">speedup (± SE)</text>"##, top + ph / 2.0, top + ph / 2.0);
    for v in [lo, (lo + hi) / 2.0, hi] {
        s += &format!(r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.2}</text>"##, l - 4.0, y(v) + 4.0);
    }
    for (i, (k, c)) in rows.iter().enumerate() {
        let x0 = l + 20.0 + 110.0 * i as f64;
        for (j, (m, fill, who)) in [(c.speedup, "#d62728", "human"), (c.planner_speedup, "#1f77b4", "planner")].into_iter().enumerate() {
            let Some(m) = m else { continue };
            let x = x0 + 40.0 * j as f64;
            let (ya, yb) = (y(m.mean).min(y(0.0)), y(m.mean).max(y(0.0)));
            s += &format!(r##"<rect x="{x:.1}" y="{ya:.1}" width="34" height="{:.1}" fill="{fill}"><title>{k}, {who}: {:.3} ± {:.3}</title></rect>"##, (yb - ya).max(0.5), m.mean, m.se);
            s += &format!(r##"<line x1="{0:.1}" x2="{0:.1}" y1="{1:.1}" y2="{2:.1}" stroke="black"/>"##, x + 17.0, y(m.mean + m.se), y(m.mean - m.se));
        }
        s += &format!(r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##, x0 + 37.0, h - bottom + 18.0, c.helper.label());
    }
    s += &format!(r##"<rect x="{l}" y="{:.1}" width="10" height="10" fill="#d62728"/><text x="{:.1}" y="{:.1}">human main agent</text>"##, h - 22.0, l + 14.0, h - 13.0);
    s += &format!(r##"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="#1f77b4"/><text x="{:.1}" y="{:.1}">planner main agent</text>"##, l + 140.0, h - 22.0, l + 154.0, h - 13.0);
    s + "</svg>\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(p: &str, cond: &str, helper: HelperKind, ep: &str, len: u32, ok: bool, helpful: Option<i64>) -> TrialRow {
        TrialRow {
            row_id: format!("s/{p}/{cond}/{ep}"), study: "s".into(), participant: p.into(), session: String::new(), trial_index: 1, practice: false,
            episode: ep.into(), condition: cond.into(), helper, length: len, success: ok, max_steps: 100, started_at: 0.0, time_elapsed: 0.0, away_ms: 0.0,
            answers: helpful.map(|h| ("helpful".to_string(), Answer::Rating(h))).into_iter().collect(), hash: String::new(), recording: String::new(),
        }
    }

    #[test]
    fn speedups_success_and_answers_by_hand() {
        use HelperKind::{None as Alone, Nopa};
        let rows = vec![
            t("p1", "alone", Alone, "test:0", 60, true, None),
            t("p2", "alone", Alone, "test:0", 40, true, None),
            t("p1", "nopa", Nopa, "test:1", 30, true, Some(6)),
            t("p2", "alone", Alone, "test:1", 45, true, None),
            // Episode 0 helped: 50 → L_alone 50 / 50 − 1 = 0; episode 1: a failure counts 100 → 45/100 − 1 = −0.55
            // and 30 → 45/30 − 1 = 0.5; its L_helped is the mean (30 + 100)/2 = 65 → 45/65 − 1.
            t("p3", "nopa", Nopa, "test:0", 50, true, Some(4)),
            t("p3", "nopa", Nopa, "test:1", 80, false, Some(2)),
        ];
        let a = analyze(&rows, &BTreeMap::new(), None).unwrap();
        assert_eq!((a.participants, a.trials, a.alone.as_str()), (3, 6, "alone"));
        let n = &a.conditions["nopa"];
        assert_eq!(n.per_episode["test:0"], Some(0.0));
        let e1 = 45.0 / 65.0 - 1.0;
        assert!((n.per_episode["test:1"].unwrap() - e1).abs() < 1e-12);
        let s = n.speedup.unwrap();
        assert!((s.mean - e1 / 2.0).abs() < 1e-12);
        // numpy SE (ddof 0): |e1 − 0| / 2 / √2.
        assert!((s.se - e1.abs() / 2.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((n.success_rate - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(n.answers["helpful"].mean, 4.0);
        assert!(a.conditions["alone"].speedup.is_none());
        assert!(a.nopa_human_vs_planner.is_none());
    }

    #[test]
    fn the_paired_test_uses_the_planner_runs() {
        use HelperKind::{None as Alone, Nopa};
        let mut rows = Vec::new();
        for (i, (alone, helped)) in [(60, 40), (50, 45), (80, 50)].into_iter().enumerate() {
            let ep = format!("test:{i}");
            rows.push(t("a", "alone", Alone, &ep, alone, true, None));
            rows.push(t("b", "nopa", Nopa, &ep, helped, true, None));
        }
        // The planner: alone 100 everywhere, NOPA 80, 50, 100 → speedups 0.25, 1, 0.
        let run = |e: &str, h: HelperKind, _: &HelperOptions| -> Result<(u32, bool), String> {
            Ok(match (h, e) {
                (HelperKind::None, _) => (100, true),
                (_, "test:0") => (80, true),
                (_, "test:1") => (50, true),
                _ => (100, true),
            })
        };
        let a = analyze(&rows, &BTreeMap::new(), Some(&run)).unwrap();
        let human = [60.0 / 40.0 - 1.0, 50.0 / 45.0 - 1.0, 80.0 / 50.0 - 1.0];
        let t = a.nopa_human_vs_planner.unwrap();
        let want = paired_t(&human, &[0.25, 1.0, 0.0]).unwrap();
        assert_eq!((t.df, t.n), (2, 3));
        assert!((t.t - want.t).abs() < 1e-12);
        let md = markdown(&a);
        assert!(md.contains("| nopa | NOPA | 3 | 100% |"), "{md}");
        assert!(md.contains("t(2) = "));
        let svg = figure(&a);
        assert!(svg.starts_with("<svg") && svg.contains("NOPA") && svg.matches("<rect").count() >= 4);
    }

    #[test]
    fn data_without_alone_trials_is_refused() {
        let rows = vec![t("p", "nopa", HelperKind::Nopa, "test:0", 10, true, None)];
        assert!(analyze(&rows, &BTreeMap::new(), None).unwrap_err().contains("alone"));
        // Alone trials that all failed: no L_alone, so no speedup (not 0 ± 0).
        let rows = vec![t("p", "alone", HelperKind::None, "test:0", 100, false, None), t("p", "nopa", HelperKind::Nopa, "test:0", 10, true, None)];
        let a = analyze(&rows, &BTreeMap::new(), None).unwrap();
        assert_eq!(a.conditions["nopa"].per_episode["test:0"], None);
        assert!(a.conditions["nopa"].speedup.is_none());
        assert!(markdown(&a).contains("| nopa | NOPA | 1 | 100% | — | — |"));
    }

    #[test]
    fn episode_ids_read_back() {
        assert_eq!(episode_ref("test:7").unwrap().test, Some(7));
        let e = episode_ref("a3/setup_table/12").unwrap();
        assert_eq!((e.apartment, e.seed), (Some(3), Some(12)));
        assert!(episode_ref("x").is_err());
    }
}
