//! `owah analyze`: the human study's table and Fig. 4d from exported trial rows of many
//! participants. Per condition: speedup L_alone / L_helped − 1 per episode against the
//! same episode's alone trials (L_alone = mean length of its successful alone trials, a
//! failed helped trial counting its step limit, as in the original evaluation:
//! docs/original.md §7), mean ± SE over episodes (the sample SD, n − 1, over √n); success
//! rate; mean answers to the questions asked after that condition's trials. With planner
//! runs: the same speedups with the built-in planner as the main agent on the same episodes
//! (rollout seed 0) under the same step limits, and the paired t-test of NOPA's human
//! speedups against its planner speedups over episodes. Which rows count (one per
//! `row_id`, one session per participant) is [`super::sessions`]'s job.

use super::protocol::{resolve, EpisodeRef, Protocol, Repeats};
use super::rows::{Answer, TrialRow};
use super::sessions::{select, Exclusion};
use super::stats::{paired_t, sample_mean_se, SampleMean, TTest};
use crate::agents::{HelperKind, HelperOptions};
use crate::eval::metrics::speedup;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// The failure rule, as the report states it.
pub const FAILURE_RULE: &str = "A failed helped trial counts as its step limit (the trial's `max_steps`), for human trials and planner runs alike (the planner runs use the step limit of the human trials of the same episode and condition); L_alone is the mean of the successful alone trials, so a failed alone trial is left out, and an episode with none has no speedup.";

/// The answer rule, as the report states it.
pub const ANSWER_RULE: &str = "Answer means count a question only for the conditions whose trials it follows (the protocol's `after`); without a protocol, or for a question the protocol does not list, the alone condition has no answer means (older protocols asked about the partner after alone trials too).";

#[derive(Clone, Debug, Serialize)]
pub struct ConditionResult {
    pub helper: HelperKind,
    pub trials: usize,
    pub success_rate: f64,
    /// Over the episodes that have both alone and helped trials (`None` for the alone condition).
    pub speedup: Option<SampleMean>,
    pub per_episode: BTreeMap<String, Option<f64>>,
    /// Mean of each rating question that follows this condition's trials.
    pub answers: BTreeMap<String, SampleMean>,
    /// The planner as the main agent on the same episodes.
    pub planner_speedup: Option<SampleMean>,
    pub planner_per_episode: BTreeMap<String, Option<f64>>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    /// Participants analysed (the ones left out entirely are not counted).
    pub participants: usize,
    pub trials: usize,
    pub episodes: Vec<String>,
    /// The condition whose helper is `none`.
    pub alone: String,
    pub failure_rule: String,
    /// The rule applied to participants with several sessions.
    pub repeats: Repeats,
    pub exclusions: Vec<Exclusion>,
    /// `row_id`s read with different contents (the first copy read was analysed).
    pub conflicting_rows: Vec<String>,
    pub warnings: Vec<String>,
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
/// the episode `id` with the step limit `max_steps`.
pub type PlannerRun<'a> = &'a dyn Fn(&str, HelperKind, &HelperOptions, u32) -> Result<(u32, bool), String>;

/// The native planner run (rollout seed 0, as the page's trials).
pub fn planner_run(id: &str, helper: HelperKind, options: &HelperOptions, max_steps: u32) -> Result<(u32, bool), String> {
    let r = resolve(&episode_ref(id)?, id).map_err(|e| e.to_string())?;
    let ep = r.episode()?;
    let cfg = crate::eval::RunConfig { options: options.clone(), max_steps, ..Default::default() };
    let t = crate::eval::run_episode(&ep, helper, 0, &cfg).map_err(|e| e.to_string())?;
    Ok((t.length, t.success))
}

/// A run's length under the failure rule: a failure counts its step limit.
fn counted(length: u32, success: bool, max_steps: u32) -> (u32, bool) {
    (if success { length } else { max_steps }, success)
}

/// Whether answers to question `q` count for `condition`.
fn asked_after(protocol: Option<&Protocol>, q: &str, condition: &str, helper: HelperKind) -> bool {
    match protocol.and_then(|p| p.questions.iter().find(|x| x.id() == q)) {
        Some(q) => q.follows(condition, helper == HelperKind::None, false),
        None => helper != HelperKind::None,
    }
}

/// The step limit of one (condition, episode) cell of human trials.
fn step_limit(cell: &[&TrialRow], cond: &str, ep: &str) -> Result<Option<u32>, String> {
    let limits: BTreeSet<u32> = cell.iter().map(|t| t.max_steps).collect();
    match limits.len() {
        0 | 1 => Ok(limits.into_iter().next()),
        _ => Err(format!(
            "condition '{cond}', episode {ep}: trials with step limits {}; a speedup compares trials under one limit",
            limits.iter().map(u32::to_string).collect::<Vec<_>>().join(" and ")
        )),
    }
}

/// Analyses the test trials (practice rows are left out) of one session per participant;
/// `protocol` gives the repeats rule, the number of test trials, the questions' `after` and
/// each condition's helper options; `planner` adds the planner columns.
pub fn analyze(rows: &[TrialRow], protocol: Option<&Protocol>, planner: Option<PlannerRun>) -> Result<Analysis, String> {
    let repeats = protocol.map(|p| p.repeats).unwrap_or_default();
    let selection = select(rows, repeats, protocol.map(|p| p.trials_per_participant))?;
    let trials: Vec<&TrialRow> = selection.trials.iter().collect();
    if trials.is_empty() {
        return Err("no test trials in the data (practice trials are not analysed)".into());
    }
    let alones: BTreeSet<&str> = trials.iter().filter(|t| t.helper == HelperKind::None).map(|t| t.condition.as_str()).collect();
    let alone = match alones.len() {
        1 => alones.into_iter().next().unwrap_or_default().to_string(),
        0 => return Err("no alone trials (helper none): speedups need each episode's length alone".into()),
        _ => return Err(format!("several conditions without a helper ({}): keep one", alones.into_iter().collect::<Vec<_>>().join(", "))),
    };
    let options = |cond: &str| protocol.and_then(|p| p.condition(cond)).map(|(_, c)| c.options.clone()).unwrap_or_default();
    let episodes: Vec<String> = trials.iter().map(|t| t.episode.clone()).collect::<BTreeSet<_>>().into_iter().collect();
    let cell = |cond: &str, ep: &str| -> Vec<&TrialRow> { trials.iter().copied().filter(|t| t.condition == cond && t.episode == ep).collect() };
    let lengths = |c: &[&TrialRow]| -> Vec<(u32, bool)> { c.iter().map(|t| counted(t.length, t.success, t.max_steps)).collect() };
    // The planner alone on each episode that has human alone trials, under their limit (an
    // episode without them has no human speedup to compare with either).
    let mut planner_alone: BTreeMap<&str, (u32, bool)> = BTreeMap::new();
    if let Some(run) = planner {
        for e in &episodes {
            if let Some(limit) = step_limit(&cell(&alone, e), &alone, e)? {
                let (len, ok) = run(e, HelperKind::None, &options(&alone), limit)?;
                planner_alone.insert(e, counted(len, ok, limit));
            }
        }
    }
    let mut conditions = BTreeMap::new();
    let keys: BTreeSet<&str> = trials.iter().map(|t| t.condition.as_str()).collect();
    for key in keys {
        let mine: Vec<&TrialRow> = trials.iter().copied().filter(|t| t.condition == key).collect();
        let helper = mine[0].helper;
        if let Some(other) = mine.iter().find(|t| t.helper != helper) {
            return Err(format!("condition '{key}' has trials with helper {} and {}", helper, other.helper));
        }
        let mut answers: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for t in &mine {
            for (q, a) in &t.answers {
                if let (Answer::Rating(n), true) = (a, asked_after(protocol, q, key, helper)) {
                    answers.entry(q.clone()).or_default().push(*n as f64);
                }
            }
        }
        let helped = key != alone;
        let mut per_episode = BTreeMap::new();
        let mut planner_per_episode = BTreeMap::new();
        if helped {
            for e in &episodes {
                let h = cell(key, e);
                if h.is_empty() {
                    continue;
                }
                per_episode.insert(e.clone(), speedup(&lengths(&cell(&alone, e)), &lengths(&h)));
                if let Some(run) = planner {
                    let p = match (planner_alone.get(e.as_str()), step_limit(&h, key, e)?) {
                        (Some(a), Some(limit)) => {
                            let (len, ok) = run(e, helper, &options(key), limit)?;
                            speedup(&[*a], &[counted(len, ok, limit)])
                        }
                        _ => None,
                    };
                    planner_per_episode.insert(e.clone(), p);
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
                speedup: sample_mean_se(&vals(&per_episode)),
                planner_speedup: sample_mean_se(&vals(&planner_per_episode)),
                per_episode,
                planner_per_episode,
                answers: answers.into_iter().filter_map(|(q, v)| Some((q, sample_mean_se(&v)?))).collect(),
            },
        );
    }
    let nopa_human_vs_planner = conditions.values().find(|c| c.helper == HelperKind::Nopa).and_then(|c| {
        let (h, p): (Vec<f64>, Vec<f64>) = c.per_episode.iter().filter_map(|(e, h)| Some(((*h)?, (*c.planner_per_episode.get(e)?)?))).unzip();
        paired_t(&h, &p)
    });
    let mut warnings = Vec::new();
    if !selection.conflicting.is_empty() {
        warnings.push(format!(
            "{} row_id(s) came with different contents; the first copy read of each was analysed: {}",
            selection.conflicting.len(),
            selection.conflicting.join(", ")
        ));
    }
    Ok(Analysis {
        participants: trials.iter().map(|t| &t.participant).collect::<BTreeSet<_>>().len(),
        trials: trials.len(),
        episodes,
        alone,
        failure_rule: FAILURE_RULE.into(),
        repeats,
        exclusions: selection.exclusions,
        conflicting_rows: selection.conflicting,
        warnings,
        conditions,
        nopa_human_vs_planner,
    })
}

/// "m ± se (n k)", the SE "n/a" below 2 values.
fn mean_se_text(m: &SampleMean, digits: usize) -> String {
    let se = m.se.map_or("n/a".to_string(), |se| format!("{se:.digits$}"));
    format!("{:.digits$} ± {se} (n {})", m.mean, m.n)
}

fn session_text(s: &str) -> String {
    if s.is_empty() {
        "\"\" (an export made before sessions)".into()
    } else {
        format!("`{s}`")
    }
}

/// The table in Markdown.
pub fn markdown(a: &Analysis) -> String {
    let mut s = format!(
        "# Human study\n\n{} participants, {} test trials, {} episodes; speedup against the same episode's alone trials (condition `{}`), mean ± SE over episodes (SE: the sample standard deviation, n − 1, over √n; n/a below 2 values).\n\n",
        a.participants, a.trials, a.episodes.len(), a.alone
    );
    s += &format!("{}\n\n{}\n\n", a.failure_rule, ANSWER_RULE);
    let qs: BTreeSet<&String> = a.conditions.values().flat_map(|c| c.answers.keys()).collect();
    s += "| condition | helper | trials | success | speedup (human) | speedup (planner) |";
    for q in &qs {
        s += &format!(" {q} |");
    }
    s += "\n|---|---|---|---|---|---|";
    s += &"---|".repeat(qs.len());
    s += "\n";
    let ms = |m: &Option<SampleMean>| m.as_ref().map_or("—".to_string(), |m| mean_se_text(m, 2));
    for (k, c) in &a.conditions {
        s += &format!("| {k} | {} | {} | {:.0}% | {} | {} |", c.helper.label(), c.trials, 100.0 * c.success_rate, ms(&c.speedup), ms(&c.planner_speedup));
        for q in &qs {
            s += &format!(" {} |", ms(&c.answers.get(*q).copied()));
        }
        s += "\n";
    }
    match &a.nopa_human_vs_planner {
        Some(t) => s += &format!("\nNOPA, human vs planner main agent (paired over {} episodes): t({}) = {:.2}, p = {:.2}; mean difference {:.3}.\n", t.n, t.df, t.t, t.p, t.mean),
        None => s += "\nNOPA, human vs planner: no paired test (needs NOPA trials, planner runs and at least 2 episodes with both).\n",
    }
    if !a.exclusions.is_empty() {
        s += &format!("\n## Participants with several sessions (repeats: {})\n\n", serde_json::to_value(a.repeats).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default());
        for e in &a.exclusions {
            let dropped: Vec<String> = e.sessions_dropped.iter().map(|x| session_text(x)).collect();
            let kept = e.kept.as_deref().map_or("none (left out)".to_string(), session_text);
            s += &format!("- `{}`: kept {kept}; left out {}. {}.\n", e.participant, dropped.join(", "), e.reason);
        }
    }
    if !a.warnings.is_empty() {
        s += "\n## Warnings\n\n";
        for w in &a.warnings {
            s += &format!("- {w}\n");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::row_id;
    use std::cell::RefCell;

    fn helper_of(cond: &str) -> HelperKind {
        match cond {
            "alone" => HelperKind::None,
            "nopa" => HelperKind::Nopa,
            "hp_rg" => HelperKind::HpRg,
            _ => HelperKind::HpGpn,
        }
    }

    /// A test trial of participant `p` in `session`, trial `index`, its ratings `answers`.
    #[allow(clippy::too_many_arguments)]
    fn row(p: &str, session: &str, index: u32, cond: &str, ep: &str, len: u32, ok: bool, started_at: f64, answers: &[(&str, i64)]) -> TrialRow {
        TrialRow {
            row_id: row_id("s", p, session, index, None), study: "s".into(), participant: p.into(), session: session.into(), trial_index: index, practice: false,
            episode: ep.into(), condition: cond.into(), helper: helper_of(cond), length: len, success: ok, max_steps: 100, started_at, time_elapsed: 0.0, away_ms: 0.0,
            answers: answers.iter().map(|(q, a)| (q.to_string(), Answer::Rating(*a))).collect(), hash: String::new(), recording: String::new(),
            role: Default::default(), main: None, rollout_seed: 0, guesses: Vec::new(),
        }
    }

    const E0: &str = "test:0";
    const E1: &str = "test:1";
    const E2: &str = "test:2";

    /// Four participants on three episodes, alone + NOPA + HP_RG, step limit 100:
    ///
    /// | participant (session)      | test:0        | test:1          | test:2        |
    /// |----------------------------|---------------|-----------------|---------------|
    /// | p1 (p1sessio)              | alone 60      | nopa 40         | hp_rg 80      |
    /// | p2 (p2sessio)              | nopa 30       | hp_rg failed    | alone 50      |
    /// | p3 (p3first0, started 1st) | hp_rg 10      | alone 20        | —             |
    /// | p3 (p3second)              | hp_rg 75      | alone 50        | nopa 25       |
    /// | p4 ("", an old export)     | alone 40      | nopa 50         | hp_rg 40      |
    ///
    /// p3's first session has 2 of the 3 test trials: the second, complete one is analysed.
    /// p1 also has a practice row; p1's trial 2 arrives twice (identical), p2's trial 1 twice
    /// with different lengths (the first, 30, counts; the copy is reported).
    fn study_rows() -> Vec<TrialRow> {
        let mut practice = row("p1", "p1sessio", 0, "alone", "a0/setup_table/1", 5, true, 999.0, &[("helpful", 1), ("effort", 1)]);
        practice.practice = true;
        let p2_first = row("p2", "p2sessio", 1, "nopa", E0, 30, true, 1100.0, &[("helpful", 6)]);
        let mut p2_copy = p2_first.clone();
        p2_copy.length = 99;
        let p1_nopa = row("p1", "p1sessio", 2, "nopa", E1, 40, true, 1001.0, &[("helpful", 5), ("effort", 5)]);
        vec![
            practice,
            row("p1", "p1sessio", 1, "alone", E0, 60, true, 1000.0, &[("helpful", 7), ("effort", 2)]),
            p1_nopa.clone(),
            row("p1", "p1sessio", 3, "hp_rg", E2, 80, true, 1002.0, &[("helpful", 4), ("fun", 6)]),
            p2_first,
            row("p2", "p2sessio", 2, "hp_rg", E1, 100, false, 1101.0, &[("helpful", 1), ("fun", 4)]),
            row("p2", "p2sessio", 3, "alone", E2, 50, true, 1102.0, &[("fun", 4)]),
            row("p3", "p3first0", 1, "hp_rg", E0, 10, true, 2000.0, &[("helpful", 1)]),
            row("p3", "p3first0", 2, "alone", E1, 20, true, 2001.0, &[("effort", 7)]),
            row("p3", "p3second", 1, "hp_rg", E0, 75, true, 3000.0, &[("helpful", 3)]),
            row("p3", "p3second", 2, "alone", E1, 50, true, 3001.0, &[("effort", 3)]),
            row("p3", "p3second", 3, "nopa", E2, 25, true, 3002.0, &[("helpful", 6), ("fun", 2)]),
            row("p4", "", 1, "alone", E0, 40, true, 0.0, &[("effort", 4)]),
            row("p4", "", 2, "nopa", E1, 50, true, 0.0, &[("helpful", 7)]),
            row("p4", "", 3, "hp_rg", E2, 40, true, 0.0, &[]),
            p1_nopa,
            p2_copy,
        ]
    }

    /// `helpful` follows the partner's trials only, `effort` every trial; `fun` (in the data)
    /// is not listed.
    fn protocol(repeats: &str) -> Protocol {
        Protocol::parse(
            &serde_json::json!({
                "format": "nopa-protocol/1", "study_id": "s", "consent": "c", "debrief": "d",
                "episodes": [{"test": 0}, {"test": 1}, {"test": 2}],
                "conditions": [{"key": "alone", "helper": "none"}, {"key": "nopa", "helper": "nopa"}, {"key": "hp_rg", "helper": "hp_rg"}],
                "trials_per_participant": 3, "max_steps": 100, "repeats": repeats,
                "questions": [
                    {"kind": "likert", "id": "helpful", "text": "Helpful?", "after": ["partner"]},
                    {"kind": "likert", "id": "effort", "text": "Effort?"}
                ]
            })
            .to_string(),
        )
        .unwrap()
    }

    /// The planner: alone 50, 60, 40 steps on test:0, 1, 2; NOPA 25, 40, 40; HP_RG 50, a
    /// failure, 80. It must be given the human trials' limit, 100.
    fn fake_planner(calls: &RefCell<Vec<(String, HelperKind, u32)>>) -> impl Fn(&str, HelperKind, &HelperOptions, u32) -> Result<(u32, bool), String> + '_ {
        move |e: &str, h: HelperKind, _: &HelperOptions, max_steps: u32| {
            calls.borrow_mut().push((e.to_string(), h, max_steps));
            Ok(match (h, e) {
                (HelperKind::None, E0) => (50, true),
                (HelperKind::None, E1) => (60, true),
                (HelperKind::None, _) => (40, true),
                (HelperKind::Nopa, E0) => (25, true),
                (HelperKind::Nopa, _) => (40, true),
                (_, E0) => (50, true),
                (_, E1) => (max_steps, false),
                _ => (80, true),
            })
        }
    }

    #[track_caller]
    fn close(got: f64, want: f64) {
        assert!((got - want).abs() < 1e-12, "got {got}, want {want}");
    }

    #[track_caller]
    fn mean_se(m: Option<SampleMean>, mean: f64, se: Option<f64>, n: usize) {
        let m = m.expect("a mean");
        close(m.mean, mean);
        assert_eq!(m.n, n);
        match (m.se, se) {
            (Some(a), Some(b)) => close(a, b),
            (a, b) => assert_eq!(a, b, "se"),
        }
    }

    #[test]
    fn the_hand_made_study_with_a_protocol_and_planner_runs() {
        let calls = RefCell::new(Vec::new());
        let run = fake_planner(&calls);
        let p = protocol("first_complete");
        let a = analyze(&study_rows(), Some(&p), Some(&run)).unwrap();
        // p1, p2, p3 (its second session), p4: 3 test trials each (the practice is not analysed).
        assert_eq!((a.participants, a.trials, a.alone.as_str()), (4, 12, "alone"));
        assert_eq!(a.episodes, [E0, E1, E2]);
        assert_eq!(a.repeats, Repeats::FirstComplete);
        assert_eq!(
            a.exclusions,
            vec![Exclusion { study: "s".into(), participant: "p3".into(), sessions_dropped: vec!["p3first0".into()], kept: Some("p3second".into()), reason: "2 sessions: kept the first complete one (repeats: first_complete)".into() }]
        );
        assert_eq!(a.conflicting_rows, ["s/p2/p2sessio/1/trial"]);
        assert_eq!(a.warnings.len(), 1);
        assert!(a.warnings[0].starts_with("1 row_id(s) came with different contents") && a.warnings[0].ends_with("s/p2/p2sessio/1/trial"), "{:?}", a.warnings);

        // L_alone: test:0 (60 + 40)/2 = 50; test:1 50 (p3's dropped 20 is not in); test:2 50.
        let alone = &a.conditions["alone"];
        assert_eq!((alone.trials, alone.success_rate), (4, 1.0));
        assert!(alone.speedup.is_none() && alone.planner_speedup.is_none() && alone.per_episode.is_empty());
        // Alone: `helpful` follows partners only (p1's 7 is left out), `fun` is not in the
        // protocol; `effort` follows every trial: 2, 3, 4 → mean 3, squared deviations 1 + 0 + 1
        // = 2, sample variance 2/2 = 1, SE √(1/3).
        assert_eq!(alone.answers.keys().collect::<Vec<_>>(), ["effort"]);
        mean_se(alone.answers.get("effort").copied(), 3.0, Some((1.0f64 / 3.0).sqrt()), 3);

        // NOPA: test:0 50/30 − 1 = 2/3 (the conflicting copy's 99 is not in); test:1 (40 + 50)/2
        // = 45 → 50/45 − 1 = 1/9; test:2 50/25 − 1 = 1. Mean (18 + 3 + 27)/27 / 3 = 16/27;
        // deviations 2/27, −13/27, 11/27 → squares (4 + 169 + 121)/729 = 294/729; sample
        // variance 147/729; SE √(147/729 / 3) = √(49/729) = 7/27.
        let nopa = &a.conditions["nopa"];
        assert_eq!((nopa.trials, nopa.success_rate), (4, 1.0));
        close(nopa.per_episode[E0].unwrap(), 2.0 / 3.0);
        close(nopa.per_episode[E1].unwrap(), 1.0 / 9.0);
        close(nopa.per_episode[E2].unwrap(), 1.0);
        mean_se(nopa.speedup, 16.0 / 27.0, Some(7.0 / 27.0), 3);
        // helpful 6, 5, 7, 6: mean 6, squares 0 + 1 + 1 + 0 = 2, variance 2/3, SE √(2/3 / 4) = √(1/6).
        mean_se(nopa.answers.get("helpful").copied(), 6.0, Some((1.0f64 / 6.0).sqrt()), 4);
        // effort only from p1 (5), fun only from p3 (2): n 1, no SE.
        mean_se(nopa.answers.get("effort").copied(), 5.0, None, 1);
        mean_se(nopa.answers.get("fun").copied(), 2.0, None, 1);
        // The planner: 50/25 − 1 = 1, 60/40 − 1 = 0.5, 40/40 − 1 = 0: mean 0.5, squares
        // 0.25 + 0 + 0.25 = 0.5, variance 0.25, SE √(0.25/3) = 0.5/√3.
        close(nopa.planner_per_episode[E0].unwrap(), 1.0);
        close(nopa.planner_per_episode[E1].unwrap(), 0.5);
        close(nopa.planner_per_episode[E2].unwrap(), 0.0);
        mean_se(nopa.planner_speedup, 0.5, Some(0.5 / 3f64.sqrt()), 3);

        // HP_RG: test:0 50/75 − 1 = −1/3; test:1 the failure counts its limit 100 → 50/100 − 1
        // = −1/2; test:2 (80 + 40)/2 = 60 → 50/60 − 1 = −1/6. Mean −1/3; deviations 0, −1/6,
        // 1/6 → squares 2/36, variance 1/36, SE √(1/36 / 3) = 1/(6√3).
        let rg = &a.conditions["hp_rg"];
        assert_eq!((rg.trials, rg.success_rate), (4, 0.75));
        close(rg.per_episode[E0].unwrap(), -1.0 / 3.0);
        close(rg.per_episode[E1].unwrap(), -0.5);
        close(rg.per_episode[E2].unwrap(), -1.0 / 6.0);
        mean_se(rg.speedup, -1.0 / 3.0, Some(1.0 / (6.0 * 3f64.sqrt())), 3);
        // helpful 3, 1, 4 (p3's dropped 1 is not in): mean 8/3, deviations 1/3, −5/3, 4/3 →
        // squares 42/9, variance 21/9, SE √(21/9 / 3) = √7/3. fun 6, 4: mean 5, SE √(2/1 / 2) = 1.
        mean_se(rg.answers.get("helpful").copied(), 8.0 / 3.0, Some(7f64.sqrt() / 3.0), 3);
        mean_se(rg.answers.get("fun").copied(), 5.0, Some(1.0), 2);
        assert!(!rg.answers.contains_key("effort"));
        // The planner: 50/50 − 1 = 0; the failed run counts the limit 100 (not the benchmark's
        // 250): 60/100 − 1 = −0.4; 40/80 − 1 = −0.5. Mean −0.3; deviations 0.3, −0.1, −0.2 →
        // squares 0.14, variance 0.07, SE √(0.07/3).
        close(rg.planner_per_episode[E0].unwrap(), 0.0);
        close(rg.planner_per_episode[E1].unwrap(), -0.4);
        close(rg.planner_per_episode[E2].unwrap(), -0.5);
        mean_se(rg.planner_speedup, -0.3, Some((0.07f64 / 3.0).sqrt()), 3);

        // Every planner run had the trials' limit: 3 alone + 3 NOPA + 3 HP_RG runs.
        assert_eq!(calls.borrow().len(), 9);
        assert!(calls.borrow().iter().all(|c| c.2 == 100), "{:?}", calls.borrow());

        // NOPA human − planner per episode: 2/3 − 1 = −6/18, 1/9 − 1/2 = −7/18, 1 − 0 = 18/18.
        // Mean 5/54; deviations −23/54, −26/54, 49/54 → squares 3606/2916; variance 1803/2916;
        // SE² 601/2916 → SE √601/54; t = (5/54)/(√601/54) = 5/√601, df 2; for df 2,
        // p = 1 − t/√(t² + 2) = 1 − 5/√1227.
        let t = a.nopa_human_vs_planner.unwrap();
        assert_eq!((t.df, t.n), (2, 3));
        close(t.mean, 5.0 / 54.0);
        close(t.t, 5.0 / 601f64.sqrt());
        assert!((t.p - (1.0 - 5.0 / 1227f64.sqrt())).abs() < 1e-9, "{}", t.p);

        // analysis.json: the SE of a single answer is null; the exclusion as written.
        let j = serde_json::to_value(&a).unwrap();
        assert_eq!(j["conditions"]["nopa"]["answers"]["effort"], serde_json::json!({"mean": 5.0, "se": null, "n": 1}));
        assert_eq!(j["exclusions"][0]["kept"], "p3second");
        assert_eq!(j["repeats"], "first_complete");
        assert_eq!(j["participants"], 4);

        let md = markdown(&a);
        // 16/27 = 0.59, 7/27 = 0.26; 0.5 ± 0.29; −1/3 ± 0.096; −0.3 ± 0.15.
        assert!(md.contains("| nopa | NOPA | 4 | 100% | 0.59 ± 0.26 (n 3) | 0.50 ± 0.29 (n 3) |"), "{md}");
        assert!(md.contains("| hp_rg | HP_RG | 4 | 75% | -0.33 ± 0.10 (n 3) | -0.30 ± 0.15 (n 3) |"), "{md}");
        // Columns effort, fun, helpful: NOPA's effort 5 has no SE; alone has effort only.
        assert!(md.contains("| 5.00 ± n/a (n 1) | 2.00 ± n/a (n 1) | 6.00 ± 0.41 (n 4) |"), "{md}");
        assert!(md.contains("| alone | None | 4 | 100% | — | — | 3.00 ± 0.58 (n 3) | — | — |"), "{md}");
        assert!(md.contains(FAILURE_RULE) && md.contains(ANSWER_RULE));
        assert!(md.contains("- `p3`: kept `p3second`; left out `p3first0`. 2 sessions: kept the first complete one (repeats: first_complete)."), "{md}");
        assert!(md.contains("## Warnings") && md.contains("s/p2/p2sessio/1/trial"));
        assert!(md.contains("t(2) = 0.20, p = 0.86"), "{md}");
    }

    #[test]
    fn without_a_protocol_the_alone_condition_has_no_answer_means() {
        let a = analyze(&study_rows(), None, None).unwrap();
        // The same sessions: without a protocol, complete = the fullest session's 3 test trials.
        assert_eq!((a.participants, a.trials), (4, 12));
        assert_eq!(a.exclusions[0].kept.as_deref(), Some("p3second"));
        assert!(a.conditions["alone"].answers.is_empty());
        // Helped conditions count every rating: NOPA's helpful 6, 5, 7, 6 as with the protocol.
        mean_se(a.conditions["nopa"].answers.get("helpful").copied(), 6.0, Some((1.0f64 / 6.0).sqrt()), 4);
        mean_se(a.conditions["hp_rg"].answers.get("fun").copied(), 5.0, Some(1.0), 2);
        assert!(a.conditions.values().all(|c| c.planner_speedup.is_none() && c.planner_per_episode.is_empty()));
        assert!(a.nopa_human_vs_planner.is_none());
        assert!(markdown(&a).contains("| alone | None | 4 | 100% | — | — | — | — | — |"));
    }

    #[test]
    fn exclude_leaves_the_repeat_participant_out_and_single_episodes_have_no_se() {
        let p = protocol("exclude");
        let a = analyze(&study_rows(), Some(&p), None).unwrap();
        // Without p3: p1, p2, p4, 9 test trials; test:1 has no alone trial left.
        assert_eq!((a.participants, a.trials), (3, 9));
        assert_eq!(
            a.exclusions,
            vec![Exclusion { study: "s".into(), participant: "p3".into(), sessions_dropped: vec!["p3first0".into(), "p3second".into()], kept: None, reason: "2 sessions: participant left out (repeats: exclude)".into() }]
        );
        // NOPA: test:0 50/30 − 1 = 2/3; test:1 no alone trial → none. One episode: 2/3, no SE.
        let nopa = &a.conditions["nopa"];
        assert_eq!(nopa.per_episode[E1], None);
        mean_se(nopa.speedup, 2.0 / 3.0, None, 1);
        // HP_RG: test:1 none; test:2 50/60 − 1 = −1/6; successes 2 of 3.
        let rg = &a.conditions["hp_rg"];
        mean_se(rg.speedup, -1.0 / 6.0, None, 1);
        close(rg.success_rate, 2.0 / 3.0);
        let md = markdown(&a);
        assert!(md.contains("| nopa | NOPA | 3 | 100% | 0.67 ± n/a (n 1) | — |"), "{md}");
        assert!(md.contains("3 participants, 9 test trials, 3 episodes"));
        assert!(md.contains("- `p3`: kept none (left out); left out `p3first0`, `p3second`. 2 sessions: participant left out (repeats: exclude)."), "{md}");
        assert_eq!(serde_json::to_value(&a).unwrap()["conditions"]["nopa"]["speedup"]["se"], serde_json::Value::Null);
    }

    #[test]
    fn a_bad_session_id_is_refused_by_row_and_value() {
        let mut rows = study_rows();
        rows[3].session = "two words".into();
        let e = analyze(&rows, None, None).unwrap_err();
        assert!(e.contains("'s/p1/p1sessio/3/trial'") && e.contains("session 'two words'"), "{e}");
    }

    #[test]
    fn trials_under_two_step_limits_in_one_cell_are_refused() {
        let mut rows = study_rows();
        rows[1].max_steps = 250;
        let calls = RefCell::new(Vec::new());
        let run = fake_planner(&calls);
        let e = analyze(&rows, None, Some(&run)).unwrap_err();
        assert!(e.contains("condition 'alone', episode test:0") && e.contains("100 and 250"), "{e}");
    }

    #[test]
    fn data_without_alone_trials_is_refused() {
        let rows = vec![row("p", "", 1, "nopa", E0, 10, true, 0.0, &[])];
        assert!(analyze(&rows, None, None).unwrap_err().contains("alone"));
        // Alone trials that all failed: no L_alone, so no speedup (not 0 ± 0).
        let rows = vec![row("p", "", 1, "alone", E0, 100, false, 0.0, &[]), row("p", "", 2, "nopa", E0, 10, true, 0.0, &[])];
        let a = analyze(&rows, None, None).unwrap();
        assert_eq!(a.conditions["nopa"].per_episode[E0], None);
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
