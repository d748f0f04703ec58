//! A study trial's rows, made where their schema lives: [`TrialBook`] keeps the plan a trial
//! plays and whose it is, and writes each played step's [`StepRow`], the trial's [`TrialRow`]
//! and the jsPsych plugin's [`TrialData`] from the session. The page adds only what it alone
//! knows: its clock's times ([`StepTimes`], [`TrialTimes`]) and the answers to its questions.
//!
//! Whatever derives from the goal waits for the end: a trial row (its recording holds the
//! episode file) is refused before it, and a helper-seat trial's data before it carry no
//! recording and no scored guesses.

use super::guess::{score_guesses, GuessAt};
use super::protocol::{is_token, Role};
use super::rows::{is_session_id, row_id, Answer, Guess, StepRow, TrialRow};
use super::TrialPlan;
use crate::agents::HelperKind;
use crate::rollout::MainKind;
use crate::session::{RecordedStep, Session};
use indexmap::IndexMap;
use serde::{Deserialize, Serialize};

/// Whose trial it is: the ids only the page knows (every row's key is made of them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Owner {
    /// The protocol's `study_id` (the plugin's `study`).
    pub study: String,
    /// The participant id as given or generated.
    pub participant: String,
    /// This start of the study in a browser ([`is_session_id`]), or "" for a participant who
    /// started before sessions.
    pub session: String,
}

impl Owner {
    /// Refuses ids a row key could not be split back into (the error names the id).
    pub fn check(&self) -> Result<(), String> {
        if !is_token(&self.study, 64) {
            return Err(format!("study '{}': use 1–64 letters, digits, '_', '-' or '.'", self.study));
        }
        if !is_token(&self.participant, 64) {
            return Err(format!("participant '{}': use 1–64 letters, digits, '_', '-' or '.'", self.participant));
        }
        if !self.session.is_empty() && !is_session_id(&self.session) {
            return Err(format!("session '{}': use 8–64 letters, digits, '_' or '-'", self.session));
        }
        Ok(())
    }
}

/// The page's times of one step's row, in ms by its clock.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct StepTimes {
    /// From the trial's start to this step's result, the time away left out.
    pub time_elapsed: f64,
    /// The participant's think time for the step (0 for a walk's later steps).
    pub rt: f64,
    /// Set on the first row after the trial was resumed: how long the page was away.
    #[serde(default)]
    #[ts(optional)]
    pub away_ms: Option<f64>,
}

/// The page's times of a trial's row, in ms by its clock.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct TrialTimes {
    /// When the trial started (Unix ms).
    pub started_at: f64,
    /// From its start to its end, the time away left out.
    pub time_elapsed: f64,
    /// The time the page was away during the trial.
    pub away_ms: f64,
}

/// What the jsPsych plugin writes to jsPsych's data for one trial (its `info.data`).
#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct TrialData {
    /// "test:3", "a3/setup_table/7", or "file:" and a hash of an episode file.
    pub episode: String,
    pub condition: String,
    pub helper: HelperKind,
    /// Steps played.
    pub length: u32,
    pub success: bool,
    pub max_steps: u32,
    /// Final state hash.
    pub hash: String,
    /// The trial as a `nopa-recording/1` file; "" for a helper-seat trial that stopped before its
    /// end (the recording holds the goal).
    pub recording: String,
    /// Every step's row, in order.
    pub steps: Vec<StepRow>,
    /// The steps whose row `on_step` never took (their rows are in `steps`); empty unless `error` says why.
    pub unsaved_steps: Vec<u32>,
    /// Why the trial stopped before its end (`on_step` kept failing, or the worker did), else `null`.
    pub error: Option<String>,
    /// Helper seat only: the participant's seat, `"helper"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub role: Option<Role>,
    /// Helper seat only: who played the main agent.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub main: Option<MainKind>,
    /// Helper seat only: the rollout seed (the analysis's planner runs use it).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub rollout_seed: Option<u64>,
    /// Helper seat only: the participant's goal guesses with their F1, scored once the trial is over.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub guesses: Option<Vec<Guess>>,
    /// Helper seat only, on a trial that stopped before its end: the guesses given, unscored (no F1 before the end).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub unscored_guesses: Option<Vec<GuessAt>>,
}

/// A study trial beside its session: the plan it plays, whose it is, and the step rows made.
#[derive(Clone, Debug)]
pub struct TrialBook {
    plan: TrialPlan,
    owner: Owner,
    made: Vec<StepRow>,
}

/// `x` as a time in ms, or an error naming `what`. Any finite number: a wall clock set back
/// mid-trial gives a negative one, and the row is kept as the page measured it.
fn millis(x: f64, what: &str) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{what} {x}: not a time in ms"))
    }
}

impl TrialBook {
    /// The trial of `plan` played by `owner` (ids checked).
    pub fn new(plan: TrialPlan, owner: Owner) -> Result<TrialBook, String> {
        owner.check()?;
        Ok(TrialBook { plan, owner, made: Vec::new() })
    }

    pub fn plan(&self) -> &TrialPlan {
        &self.plan
    }

    /// The trial's session with `steps` (its stored step rows' actions and hashes) played
    /// on, every action and hash checked: a trial resumed after a reload goes on with its
    /// main agent and helper as they were.
    pub fn session(&self, steps: &[RecordedStep]) -> Result<Session, String> {
        let mut s = self.plan.session()?;
        s.replay_steps(steps).map_err(|e| format!("the stored steps do not replay: {e}"))?;
        Ok(s)
    }

    /// The row of step `step`, the last one `s` played, with the page's times. In the helper
    /// seat `helper_action` is the participant's and the row says `role: helper`.
    pub fn step_row(&mut self, s: &Session, step: u32, t: StepTimes) -> Result<StepRow, String> {
        let rec = s.history().last().filter(|r| r.step == step).ok_or_else(|| match s.history().last() {
            Some(r) => format!("step row {step}: the last step played is {}", r.step),
            None => format!("step row {step}: no step has been played"),
        })?;
        let (p, o) = (&self.plan, &self.owner);
        let row = StepRow {
            row_id: row_id(&o.study, &o.participant, &o.session, p.trial_index, Some(step)),
            study: o.study.clone(),
            participant: o.participant.clone(),
            session: o.session.clone(),
            trial_index: p.trial_index,
            practice: p.practice,
            episode: p.episode.id.clone(),
            condition: p.condition.clone(),
            helper: p.helper,
            step,
            main_action: rec.actions[0],
            helper_action: rec.actions[1],
            main_outcome: rec.outcomes[0],
            helper_outcome: rec.outcomes[1],
            hash: rec.hash.clone(),
            time_elapsed: millis(t.time_elapsed, "time_elapsed")?,
            rt: millis(t.rt, "rt")?.round(),
            resumed: t.away_ms.is_some(),
            away_ms: t.away_ms.map(|a| millis(a, "away_ms")).transpose()?.map_or(0.0, f64::round),
            helper_ms: s.helper_us().map(|us| us / 1000.0),
            belief_top3: s.belief_summary().map(|b| b.top.into_iter().take(3).collect()).unwrap_or_default(),
            role: p.role,
        };
        self.made.push(row.clone());
        Ok(row)
    }

    /// The trial's row once its episode is over: how it ended, the answers given after it,
    /// the recording, and (helper seat) the guesses scored. Refused before the end.
    pub fn trial_row(&self, s: &Session, answers: IndexMap<String, Answer>, guesses: Vec<GuessAt>, t: TrialTimes) -> Result<TrialRow, String> {
        if !s.finished() {
            return Err("the trial row is written once the episode is over (its recording holds the goal)".into());
        }
        let (p, o) = (&self.plan, &self.owner);
        let seat = p.role == Role::Helper;
        Ok(TrialRow {
            row_id: row_id(&o.study, &o.participant, &o.session, p.trial_index, None),
            study: o.study.clone(),
            participant: o.participant.clone(),
            session: o.session.clone(),
            trial_index: p.trial_index,
            practice: p.practice,
            episode: p.episode.id.clone(),
            condition: p.condition.clone(),
            helper: p.helper,
            length: s.state().step,
            success: s.success(),
            max_steps: p.max_steps,
            started_at: millis(t.started_at, "started_at")?,
            time_elapsed: millis(t.time_elapsed, "time_elapsed")?,
            away_ms: millis(t.away_ms, "away_ms")?,
            answers,
            hash: s.state().hash_hex(),
            recording: serde_json::to_string(&s.recording()?).map_err(|e| format!("recording: {e}"))?,
            role: p.role,
            main: if seat { p.main } else { None },
            rollout_seed: seat.then_some(p.rollout_seed),
            guesses: if seat { Some(score_guesses(s, guesses)?) } else { None },
        })
    }

    /// The plugin's data for the trial: at its end, or when it stopped early (`error`), with
    /// the step rows made so far, those after the first `handed` named as unsaved. Before
    /// the end a helper-seat trial gives no recording and its guesses unscored.
    pub fn trial_data(&self, s: &Session, handed: usize, error: Option<String>, guesses: Vec<GuessAt>) -> Result<TrialData, String> {
        let p = &self.plan;
        let seat = p.role == Role::Helper;
        let over = s.finished();
        let recording = if seat && !over { String::new() } else { serde_json::to_string(&s.recording()?).map_err(|e| format!("recording: {e}"))? };
        let (scored, unscored) = match (seat, over) {
            (false, _) => (None, None),
            (true, true) => (Some(score_guesses(s, guesses)?), None),
            (true, false) => (Some(Vec::new()), (!guesses.is_empty()).then_some(guesses)),
        };
        Ok(TrialData {
            episode: p.episode.id.clone(),
            condition: p.condition.clone(),
            helper: p.helper,
            length: s.state().step,
            success: s.success(),
            max_steps: p.max_steps,
            hash: s.state().hash_hex(),
            recording,
            steps: self.made.clone(),
            unsaved_steps: self.made.iter().skip(handed).map(|r| r.step).collect(),
            error,
            role: seat.then_some(Role::Helper),
            main: if seat { p.main } else { None },
            rollout_seed: seat.then_some(p.rollout_seed),
            guesses: scored,
            unscored_guesses: unscored,
        })
    }
}
