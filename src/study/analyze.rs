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
//!
//! Helper-role trials (the participant in the helper seat, docs/study.md) are analysed
//! apart, in [`Analysis::helper_seat`]: there is no human alone trial, so L_alone is a
//! planner run of the trial's main agent alone (same episode, rollout seed and step limit),
//! and the person's speedup is set beside NOPA's in the same seat (a NOPA run with the same
//! main), paired over episodes as NOPA's human and planner speedups are.

use super::protocol::{resolve, EpisodeRef, Protocol, Repeats, Role};
use super::rows::{Answer, TrialRow};
use crate::rollout::MainKind;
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
    /// The helper-role conditions by key (absent without any).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub helper_seat: BTreeMap<String, SeatResult>,
}

/// A helper-role condition: the participant helped `main` from the helper seat.
#[derive(Clone, Debug, Serialize)]
pub struct SeatResult {
    pub main: MainKind,
    pub trials: usize,
    pub success_rate: f64,
    /// L_alone / L_person − 1 over episodes, L_alone from a planner run of the main alone.
    pub speedup: Option<SampleMean>,
    pub per_episode: BTreeMap<String, Option<f64>>,
    /// NOPA in the same seat beside the same main, on the same episodes, seeds and limits.
    pub nopa_speedup: Option<SampleMean>,
    pub nopa_per_episode: BTreeMap<String, Option<f64>>,
    /// The person's speedup − NOPA's, per episode that has both (mean ± SE, n − 1).
    pub minus_nopa: Option<SampleMean>,
    pub minus_nopa_per_episode: BTreeMap<String, f64>,
    /// The same differences' paired t-test.
    pub vs_nopa: Option<TTest>,
    /// The main agent alone (planner runs), per episode: the L_alone used.
    pub alone_length: BTreeMap<String, u32>,
    /// NOPA's run length per episode (a failure counts its limit).
    pub nopa_length: BTreeMap<String, u32>,
    pub answers: BTreeMap<String, SampleMean>,
    /// Mean F1 of the participants' goal guesses at each step they were given, one per trial
    /// (the last guess of that step), over trials (none without guesses).
    pub guess_f1: BTreeMap<u32, SampleMean>,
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

/// One run with an autonomous main agent: `helper` beside `main` on the episode `episode`
/// with the rollout seed `seed` and the step limit `max_steps`.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec<'a> {
    pub episode: &'a str,
    pub helper: HelperKind,
    pub options: &'a HelperOptions,
    pub main: MainKind,
    pub seed: u64,
    pub max_steps: u32,
}

/// Plays a run: its length and success.
pub type PlannerRun<'a> = &'a dyn Fn(&RunSpec) -> Result<(u32, bool), String>;

/// The native run (the page's trials play rollout seed 0 unless the plugin gives another).
pub fn planner_run(r: &RunSpec) -> Result<(u32, bool), String> {
    let e = resolve(&episode_ref(r.episode)?, r.episode).map_err(|e| e.to_string())?;
    let ep = e.episode()?;
    let cfg = crate::eval::RunConfig { options: r.options.clone(), max_steps: r.max_steps, main: r.main, ..Default::default() };
    let t = crate::eval::run_episode(&ep, r.helper, r.seed, &cfg).map_err(|e| e.to_string())?;
    Ok((t.length, t.success))
}

/// A run's length under the failure rule: a failure counts its step limit.
fn counted(length: u32, success: bool, max_steps: u32) -> (u32, bool) {
    (if success { length } else { max_steps }, success)
}

/// Whether answers to question `q` count for `condition`.
/// (`alone`: a main-role trial without a helper.)
fn asked_after(protocol: Option<&Protocol>, q: &str, condition: &str, alone: bool) -> bool {
    match protocol.and_then(|p| p.questions.iter().find(|x| x.id() == q)) {
        Some(q) => q.follows(condition, alone, false),
        None => !alone,
    }
}

/// The step limit and rollout seed of one (condition, episode) cell of human trials: a
/// planner run replays the cell's setting, so the cell must have one.
fn step_limit(cell: &[&TrialRow], cond: &str, ep: &str) -> Result<Option<(u32, u64)>, String> {
    let limits: BTreeSet<u32> = cell.iter().map(|t| t.max_steps).collect();
    let seeds: BTreeSet<u64> = cell.iter().map(|t| t.seed()).collect();
    let listed = |v: Vec<String>| v.join(" and ");
    if limits.len() > 1 {
        return Err(format!("condition '{cond}', episode {ep}: trials with step limits {}; a speedup compares trials under one limit", listed(limits.iter().map(u32::to_string).collect())));
    }
    if seeds.len() > 1 {
        return Err(format!("condition '{cond}', episode {ep}: trials with rollout seeds {}; the planner runs replay one seed per episode", listed(seeds.iter().map(u64::to_string).collect())));
    }
    Ok(limits.into_iter().next().zip(seeds.into_iter().next()))
}

/// The episodes where both `a` and `b` have a value, in episode order: (episode, a, b).
fn paired<'m>(a: &'m BTreeMap<String, Option<f64>>, b: &BTreeMap<String, Option<f64>>) -> Vec<(&'m str, f64, f64)> {
    a.iter().filter_map(|(e, x)| Some((e.as_str(), (*x)?, (*b.get(e)?)?))).collect()
}

/// Analyses the test trials (practice rows are left out) of one session per participant;
/// `protocol` gives the repeats rule, the number of test trials, the questions' `after` and
/// each condition's helper options; `planner` adds the planner columns.
pub fn analyze(rows: &[TrialRow], protocol: Option<&Protocol>, planner: Option<PlannerRun>) -> Result<Analysis, String> {
    let repeats = protocol.map(|p| p.repeats).unwrap_or_default();
    let selection = select(rows, repeats, protocol.map(|p| p.trials_per_participant))?;
    let all: Vec<&TrialRow> = selection.trials.iter().collect();
    if all.is_empty() {
        return Err("no test trials in the data (practice trials are not analysed)".into());
    }
    let (seat_trials, trials): (Vec<&TrialRow>, Vec<&TrialRow>) = all.iter().copied().partition(|t| t.role == Role::Helper);
    if let Some(t) = seat_trials.iter().find(|t| t.helper != HelperKind::None) {
        return Err(format!("'{}': a helper-role trial with helper {}; the participant is the helper there", t.row_id, t.helper));
    }
    let alones: BTreeSet<&str> = trials.iter().filter(|t| t.helper == HelperKind::None).map(|t| t.condition.as_str()).collect();
    let alone = match alones.len() {
        1 => alones.into_iter().next().unwrap_or_default().to_string(),
        // Only helper-role trials: their L_alone comes from planner runs.
        0 if trials.is_empty() => String::new(),
        0 => return Err("no alone trials (helper none): speedups need each episode's length alone".into()),
        _ => return Err(format!("several conditions without a helper ({}): keep one", alones.into_iter().collect::<Vec<_>>().join(", "))),
    };
    let options = |cond: &str| protocol.and_then(|p| p.condition(cond)).map(|(_, c)| c.options.clone()).unwrap_or_default();
    let episodes: Vec<String> = all.iter().map(|t| t.episode.clone()).collect::<BTreeSet<_>>().into_iter().collect();
    let cell = |cond: &str, ep: &str| -> Vec<&TrialRow> { trials.iter().copied().filter(|t| t.condition == cond && t.episode == ep).collect() };
    let lengths = |c: &[&TrialRow]| -> Vec<(u32, bool)> { c.iter().map(|t| counted(t.length, t.success, t.max_steps)).collect() };
    // The planner alone on each episode that has human alone trials, under their limit (an
    // episode without them has no human speedup to compare with either).
    let mut planner_alone: BTreeMap<&str, (u32, bool)> = BTreeMap::new();
    if let Some(run) = planner {
        for e in &episodes {
            if let Some((limit, seed)) = step_limit(&cell(&alone, e), &alone, e)? {
                let (len, ok) = run(&RunSpec { episode: e, helper: HelperKind::None, options: &options(&alone), main: MainKind::Planner, seed, max_steps: limit })?;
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
                if let (Answer::Rating(n), true) = (a, asked_after(protocol, q, key, helper == HelperKind::None)) {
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
                        (Some(a), Some((limit, seed))) => {
                            let (len, ok) = run(&RunSpec { episode: e, helper, options: &options(key), main: MainKind::Planner, seed, max_steps: limit })?;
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
        let (h, p): (Vec<f64>, Vec<f64>) = paired(&c.per_episode, &c.planner_per_episode).into_iter().map(|(_, h, p)| (h, p)).unzip();
        paired_t(&h, &p)
    });
    let helper_seat = seat_results(&seat_trials, &episodes, protocol, planner)?;
    let mut warnings = Vec::new();
    if !selection.conflicting.is_empty() {
        warnings.push(format!(
            "{} row_id(s) came with different contents; the first copy read of each was analysed: {}",
            selection.conflicting.len(),
            selection.conflicting.join(", ")
        ));
    }
    Ok(Analysis {
        participants: all.iter().map(|t| &t.participant).collect::<BTreeSet<_>>().len(),
        trials: all.len(),
        episodes,
        alone,
        failure_rule: FAILURE_RULE.into(),
        repeats,
        exclusions: selection.exclusions,
        conflicting_rows: selection.conflicting,
        warnings,
        conditions,
        nopa_human_vs_planner,
        helper_seat,
    })
}

/// The helper-role conditions (see the module's notes): per condition and episode, the main
/// agent alone and NOPA beside it, each one planner run with the cell's main, rollout seed
/// and step limit; without `planner`, no speedups.
fn seat_results(trials: &[&TrialRow], episodes: &[String], protocol: Option<&Protocol>, planner: Option<PlannerRun>) -> Result<BTreeMap<String, SeatResult>, String> {
    let mut out = BTreeMap::new();
    let keys: BTreeSet<&str> = trials.iter().map(|t| t.condition.as_str()).collect();
    // One run per setting: conditions that share a main share its alone runs.
    let mut runs: BTreeMap<(String, &str, String, u64, u32), (u32, bool)> = BTreeMap::new();
    for key in keys {
        let mine: Vec<&TrialRow> = trials.iter().copied().filter(|t| t.condition == key).collect();
        let from_protocol = protocol.and_then(|p| p.condition(key)).and_then(|(_, c)| c.main);
        let main_of = |t: &TrialRow| t.main.or(from_protocol).ok_or_else(|| format!("'{}': a helper-role trial that does not say who played the main agent (main)", t.row_id));
        let main = main_of(mine[0])?;
        for t in &mine {
            let m = main_of(t)?;
            if m != main {
                return Err(format!("condition '{key}' has helper-role trials beside main agents {main} and {m}"));
            }
        }
        let mut s = SeatResult {
            main,
            trials: mine.len(),
            success_rate: mine.iter().filter(|t| t.success).count() as f64 / mine.len() as f64,
            speedup: None,
            per_episode: BTreeMap::new(),
            nopa_speedup: None,
            nopa_per_episode: BTreeMap::new(),
            minus_nopa: None,
            minus_nopa_per_episode: BTreeMap::new(),
            vs_nopa: None,
            alone_length: BTreeMap::new(),
            nopa_length: BTreeMap::new(),
            answers: BTreeMap::new(),
            guess_f1: BTreeMap::new(),
        };
        let mut answers: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let mut f1: BTreeMap<u32, Vec<f64>> = BTreeMap::new();
        for t in &mine {
            for (q, a) in &t.answers {
                if let (Answer::Rating(n), true) = (a, asked_after(protocol, q, key, false)) {
                    answers.entry(q.clone()).or_default().push(*n as f64);
                }
            }
            // One value per trial and step, so the SE is over trials: a guess revised at the
            // same step counts as its last revision.
            let mut last: BTreeMap<u32, f64> = BTreeMap::new();
            for g in t.guesses() {
                last.insert(g.step, g.f1);
            }
            for (step, v) in last {
                f1.entry(step).or_default().push(v);
            }
        }
        s.answers = answers.into_iter().filter_map(|(q, v)| Some((q, sample_mean_se(&v)?))).collect();
        s.guess_f1 = f1.into_iter().filter_map(|(k, v)| Some((k, sample_mean_se(&v)?))).collect();
        if let Some(run) = planner {
            let none = HelperOptions::default();
            for e in episodes {
                let h: Vec<&TrialRow> = mine.iter().copied().filter(|t| &t.episode == e).collect();
                let Some((limit, seed)) = step_limit(&h, key, e)? else { continue };
                let mut play = |helper: HelperKind| -> Result<(u32, bool), String> {
                    let k = (e.clone(), helper.key(), main.to_string(), seed, limit);
                    if let Some(r) = runs.get(&k) {
                        return Ok(*r);
                    }
                    let (len, ok) = run(&RunSpec { episode: e, helper, options: &none, main, seed, max_steps: limit })?;
                    Ok(*runs.entry(k).or_insert(counted(len, ok, limit)))
                };
                let alone = play(HelperKind::None)?;
                let nopa = play(HelperKind::Nopa)?;
                let person: Vec<(u32, bool)> = h.iter().map(|t| counted(t.length, t.success, t.max_steps)).collect();
                s.alone_length.insert(e.clone(), alone.0);
                s.nopa_length.insert(e.clone(), nopa.0);
                s.per_episode.insert(e.clone(), speedup(&[alone], &person));
                s.nopa_per_episode.insert(e.clone(), speedup(&[alone], &[nopa]));
            }
        }
        let vals = |m: &BTreeMap<String, Option<f64>>| -> Vec<f64> { m.values().flatten().copied().collect() };
        s.speedup = sample_mean_se(&vals(&s.per_episode));
        s.nopa_speedup = sample_mean_se(&vals(&s.nopa_per_episode));
        let pairs = paired(&s.per_episode, &s.nopa_per_episode);
        s.minus_nopa_per_episode = pairs.iter().map(|(e, h, n)| (e.to_string(), h - n)).collect();
        s.minus_nopa = sample_mean_se(&s.minus_nopa_per_episode.values().copied().collect::<Vec<_>>());
        let (h, n): (Vec<f64>, Vec<f64>) = pairs.iter().map(|(_, h, n)| (*h, *n)).unzip();
        s.vs_nopa = paired_t(&h, &n);
        out.insert(key.to_string(), s);
    }
    Ok(out)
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

/// The rule of the helper-seat table, as the report states it.
pub const SEAT_RULE: &str = "The participant played the helper seat beside the main agent named, without seeing its goal. L_alone is a planner run of that main agent alone on the same episode, rollout seed and step limit; NOPA is a planner run with NOPA in the same seat beside the same main. Speedup L_alone / L_helped − 1 per episode; person − NOPA is their difference per episode, mean ± SE over the episodes that have both (SE: sample SD, n − 1, over √n), with its paired t-test.";

/// The helper-seat section in Markdown.
fn seat_markdown(a: &Analysis) -> String {
    let ms = |m: &Option<SampleMean>| m.as_ref().map_or("—".to_string(), |m| mean_se_text(m, 2));
    let mut s = format!("\n## The participant as the helper\n\n{SEAT_RULE}\n\n");
    s += "| condition | main agent | trials | success | speedup (person) | speedup (NOPA) | person − NOPA | paired test |\n|---|---|---|---|---|---|---|---|\n";
    for (k, c) in &a.helper_seat {
        let t = c.vs_nopa.map_or("—".to_string(), |t| format!("t({}) = {:.2}, p = {:.2}", t.df, t.t, t.p));
        s += &format!("| {k} | {} | {} | {:.0}% | {} | {} | {} | {t} |\n", c.main, c.trials, 100.0 * c.success_rate, ms(&c.speedup), ms(&c.nopa_speedup), ms(&c.minus_nopa));
    }
    for (k, c) in a.helper_seat.iter().filter(|(_, c)| !c.answers.is_empty()) {
        let list: Vec<String> = c.answers.iter().map(|(q, m)| format!("{q} {}", mean_se_text(m, 2))).collect();
        s += &format!("\nAnswers after `{k}`: {}.\n", list.join("; "));
    }
    for (k, c) in a.helper_seat.iter().filter(|(_, c)| !c.guess_f1.is_empty()) {
        s += &format!("\nGoal guesses in `{k}`, F1 against the true goal by step (mean ± SE over trials):\n\n| step | F1 |\n|---|---|\n");
        for (step, m) in &c.guess_f1 {
            s += &format!("| {step} | {} |\n", mean_se_text(m, 2));
        }
    }
    s
}

/// The table in Markdown.
pub fn markdown(a: &Analysis) -> String {
    if a.conditions.is_empty() {
        // Only helper-role trials: no main-role table to head.
        let mut s = format!("# Human study\n\n{} participants, {} test trials, {} episodes.\n", a.participants, a.trials, a.episodes.len());
        s += &seat_markdown(a);
        return s + &notes_markdown(a);
    }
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
    if !a.helper_seat.is_empty() {
        s += &seat_markdown(a);
    }
    s + &notes_markdown(a)
}

/// Who was left out, and the warnings.
fn notes_markdown(a: &Analysis) -> String {
    let mut s = String::new();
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
            role: Default::default(), main: None, rollout_seed: None, guesses: None,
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
    fn fake_planner(calls: &RefCell<Vec<(String, HelperKind, u32)>>) -> impl Fn(&RunSpec) -> Result<(u32, bool), String> + '_ {
        move |r: &RunSpec| {
            let (e, h, max_steps) = (r.episode, r.helper, r.max_steps);
            assert_eq!((r.main, r.seed), (MainKind::Planner, 0), "main-role planner runs: the planner, seed 0");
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

    const BOLTZMANN: MainKind = MainKind::Boltzmann { temperature: 10.0 };

    /// A helper-role trial: the participant helped a Boltzmann main (rollout seed 7).
    fn seat_row(p: &str, index: u32, ep: &str, len: u32, ok: bool, guesses: &[(u32, f64)]) -> TrialRow {
        let mut t = row(p, &format!("{p}sessio"), index, "seat", ep, len, ok, 5000.0 + index as f64, &[("helpful", 5)]);
        t.helper = HelperKind::None;
        t.role = Role::Helper;
        t.main = Some(BOLTZMANN);
        t.rollout_seed = Some(7);
        t.guesses = Some(guesses.iter().map(|&(step, f1)| crate::study::Guess { step, goal: Default::default(), f1 }).collect());
        t
    }

    /// Person in the seat: test:0 40 and 60 steps, test:1 30, test:2 a failure (limit 100).
    fn seat_rows() -> Vec<TrialRow> {
        vec![
            // At step 5 h1 first saved a guess of F1 0, then revised it: the revision counts.
            seat_row("h1", 1, E0, 40, true, &[(5, 0.0), (5, 0.5), (10, 1.0)]),
            seat_row("h1", 2, E1, 30, true, &[]),
            seat_row("h2", 1, E0, 60, true, &[(5, 0.25)]),
            seat_row("h2", 2, E2, 77, false, &[]),
        ]
    }

    /// Beside the Boltzmann main: alone 100, 60, 50 steps on test:0, 1, 2; NOPA 80, 40, 50.
    /// Main-role runs as [`fake_planner`].
    fn fake_seat_planner(calls: &RefCell<Vec<(String, HelperKind, u32)>>) -> impl Fn(&RunSpec) -> Result<(u32, bool), String> + '_ {
        move |r: &RunSpec| {
            if r.main == MainKind::Planner {
                return fake_planner(calls)(r);
            }
            assert_eq!((r.main, r.seed, r.max_steps), (BOLTZMANN, 7, 100), "the trial's main, seed and limit");
            calls.borrow_mut().push((r.episode.to_string(), r.helper, r.max_steps));
            Ok(match (r.helper, r.episode) {
                (HelperKind::None, E0) => (100, true),
                (HelperKind::None, E1) => (60, true),
                (HelperKind::None, _) => (50, true),
                (HelperKind::Nopa, E0) => (80, true),
                (HelperKind::Nopa, E1) => (40, true),
                (HelperKind::Nopa, _) => (50, true),
                (h, _) => panic!("no {h} run in the helper seat's analysis"),
            })
        }
    }

    #[test]
    fn the_person_in_the_helper_seat_against_the_main_alone_and_nopa_by_hand() {
        let calls = RefCell::new(Vec::new());
        let run = fake_seat_planner(&calls);
        let a = analyze(&seat_rows(), None, Some(&run)).unwrap();
        // Only helper-role trials: no alone condition is needed, and none of the main-role table.
        assert_eq!((a.participants, a.trials, a.alone.as_str()), (2, 4, ""));
        assert!(a.conditions.is_empty());
        let s = &a.helper_seat["seat"];
        assert_eq!((s.main, s.trials, s.success_rate), (BOLTZMANN, 4, 0.75));
        // One alone and one NOPA run per episode: 6.
        assert_eq!(calls.borrow().len(), 6, "{:?}", calls.borrow());
        assert_eq!(s.alone_length.values().copied().collect::<Vec<_>>(), [100, 60, 50]);
        assert_eq!(s.nopa_length.values().copied().collect::<Vec<_>>(), [80, 40, 50]);
        // Person: test:0 100/50 − 1 = 1; test:1 60/30 − 1 = 1; test:2 the failure counts 100:
        // 50/100 − 1 = −1/2. Mean 1/2; deviations 1/2, 1/2, −1 → squares 3/2, variance 3/4,
        // SE √(3/4 / 3) = 1/2.
        close(s.per_episode[E0].unwrap(), 1.0);
        close(s.per_episode[E2].unwrap(), -0.5);
        mean_se(s.speedup, 0.5, Some(0.5), 3);
        // NOPA: 100/80 − 1 = 1/4, 60/40 − 1 = 1/2, 50/50 − 1 = 0: mean 1/4.
        mean_se(s.nopa_speedup, 0.25, Some((0.0625f64 / 3.0).sqrt()), 3);
        // Person − NOPA: 3/4, 1/2, −1/2; mean 1/4; deviations 1/2, 1/4, −3/4 → squares 7/8,
        // variance 7/16, SE √(7/48); t = (1/4)/√(7/48), df 2.
        close(s.minus_nopa_per_episode[E0], 0.75);
        close(s.minus_nopa_per_episode[E1], 0.5);
        close(s.minus_nopa_per_episode[E2], -0.5);
        mean_se(s.minus_nopa, 0.25, Some((7.0f64 / 48.0).sqrt()), 3);
        let t = s.vs_nopa.unwrap();
        assert_eq!((t.df, t.n), (2, 3));
        close(t.mean, 0.25);
        close(t.t, 0.25 / (7.0f64 / 48.0).sqrt());
        // Guesses, one per trial and step (h1's revision at step 5, not its first try): step 5
        // F1 1/2 and 1/4 → 3/8 ± √((1/32)/2) = 1/8; step 10 one guess, no SE.
        mean_se(s.guess_f1.get(&5).copied(), 0.375, Some(0.125), 2);
        mean_se(s.guess_f1.get(&10).copied(), 1.0, None, 1);
        // Answers after a helper-role trial count as after a trial with a partner.
        mean_se(s.answers.get("helpful").copied(), 5.0, Some(0.0), 4);
        let j = serde_json::to_value(&a).unwrap();
        assert_eq!(j["helper_seat"]["seat"]["main"], "boltzmann:10");
        assert_eq!(j["helper_seat"]["seat"]["minus_nopa"]["n"], 3);
        let md = markdown(&a);
        assert!(md.starts_with("# Human study\n\n2 participants, 4 test trials, 3 episodes.\n\n## The participant as the helper"), "{md}");
        // 1/4 ± √(7/48) = 0.25 ± 0.38; t = 0.6547, p for df 2 = 1 − t/√(t² + 2) = 0.58.
        assert!(md.contains("| seat | boltzmann:10 | 4 | 75% | 0.50 ± 0.50 (n 3) | 0.25 ± 0.14 (n 3) | 0.25 ± 0.38 (n 3) | t(2) = 0.65, p = 0.58 |"), "{md}");
        assert!(md.contains(SEAT_RULE));
        assert!(md.contains("| 5 | 0.38 ± 0.12 (n 2) |") && md.contains("| 10 | 1.00 ± n/a (n 1) |"), "{md}");
        // Without planner runs: no speedups, the rest stays.
        let a = analyze(&seat_rows(), None, None).unwrap();
        assert!(a.helper_seat["seat"].speedup.is_none() && a.helper_seat["seat"].minus_nopa.is_none());
        assert_eq!(a.helper_seat["seat"].guess_f1.len(), 2);
    }

    #[test]
    fn a_main_role_analysis_is_the_same_beside_helper_role_trials() {
        let p = protocol("first_complete");
        let calls = RefCell::new(Vec::new());
        let alone = analyze(&study_rows(), Some(&p), Some(&fake_planner(&calls))).unwrap();
        let both: Vec<TrialRow> = study_rows().into_iter().chain(seat_rows()).collect();
        let mixed = analyze(&both, Some(&p), Some(&fake_seat_planner(&calls))).unwrap();
        assert_eq!(serde_json::to_value(&mixed.conditions).unwrap(), serde_json::to_value(&alone.conditions).unwrap());
        assert_eq!(mixed.nopa_human_vs_planner, alone.nopa_human_vs_planner);
        assert_eq!((mixed.trials, mixed.participants), (alone.trials + 4, alone.participants + 2));
        assert!(serde_json::to_value(&alone).unwrap().get("helper_seat").is_none(), "a main-role analysis.json has no helper_seat");
        // A helper-role trial that names no main, and whose protocol does not either, is refused.
        let mut rows = seat_rows();
        rows[1].main = None;
        let e = analyze(&rows, None, None).unwrap_err();
        assert!(e.contains("s/h1/h1sessio/2/trial") && e.contains("main"), "{e}");
        rows[1].main = Some(MainKind::Planner);
        assert!(analyze(&rows, None, None).unwrap_err().contains("boltzmann:10 and planner"));
        let mut rows = seat_rows();
        rows[0].helper = HelperKind::Nopa;
        assert!(analyze(&rows, None, None).unwrap_err().contains("helper-role trial with helper nopa"));
        let mut rows = seat_rows();
        rows[2].rollout_seed = Some(8);
        let e = analyze(&rows, None, Some(&fake_seat_planner(&calls))).unwrap_err();
        assert!(e.contains("condition 'seat', episode test:0") && e.contains("rollout seeds 7 and 8"), "{e}");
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
