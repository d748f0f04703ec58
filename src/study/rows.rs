//! The rows a study stores: one [`StepRow`] per played step, one [`TrialRow`] per trial.
//! This is the one schema of every sink (IndexedDB, the CSV/JSON download, the HTTP POST
//! endpoint, JATOS) and of any other front-end that runs nopa trials (a jsPsych plugin):
//! `www/gen/Row.ts`, `StepRow.ts`, `TrialRow.ts` are generated from it. Column names
//! follow jsPsych where one exists (`trial_type`, `trial_index`, `time_elapsed`, `rt`).
//!
//! `row_id` is the row's idempotency key, unique per study, participant, session, trial and
//! step: a sink that sees a key twice keeps one row, and two browsers of one participant
//! (two sessions) never share a key. Exports made before sessions have no `session` (read
//! as "") and keys without it; they load as they are.

use super::protocol::Role;
use crate::agents::HelperKind;
use crate::rollout::MainKind;
use crate::task::Goal;
use crate::world::{Action, Outcome};
use serde::{Deserialize, Serialize};
use indexmap::IndexMap;

/// A stored row; `trial_type` says which kind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "trial_type")]
pub enum Row {
    #[serde(rename = "nopa-step")]
    Step(StepRow),
    #[serde(rename = "nopa-trial")]
    Trial(TrialRow),
}

impl Row {
    pub fn row_id(&self) -> &str {
        match self {
            Row::Step(r) => &r.row_id,
            Row::Trial(r) => &r.row_id,
        }
    }
}

/// One played step of a trial, stored before the participant's next input is accepted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct StepRow {
    /// `{study}/{participant}/{session}/{trial_index}/{step}`: the idempotency key.
    pub row_id: String,
    pub study: String,
    /// The participant id exactly as given (or generated).
    pub participant: String,
    /// Random per start of the study in a browser ([`is_session_id`]); "" in exports made
    /// before sessions.
    #[serde(default)]
    pub session: String,
    /// Position in the participant's sequence (the practice is 0 when there is one).
    pub trial_index: u32,
    pub practice: bool,
    /// "test:3", "a3/setup_table/7", or "file:" and a hash of an episode file.
    pub episode: String,
    /// The condition's key; the helper's method key is in `helper`. Never shown.
    pub condition: String,
    pub helper: HelperKind,
    /// The step number after this step (1 for the first).
    pub step: u32,
    pub main_action: Action,
    pub helper_action: Action,
    #[ts(type = "{ Ok: import(\"./Effect\").Effect } | { Err: import(\"./Failure\").Failure }")]
    pub main_outcome: Outcome,
    #[ts(type = "{ Ok: import(\"./Effect\").Effect } | { Err: import(\"./Failure\").Failure }")]
    pub helper_outcome: Outcome,
    /// State hash after the step (a replay must reproduce it).
    pub hash: String,
    /// Milliseconds from the trial's start (its first screen) to this step's result, the
    /// time the page was away left out.
    pub time_elapsed: f64,
    /// The participant's think time for this step in ms: from the moment input was
    /// accepted to the choice (0 for the later steps of a walk, which go on by themselves).
    /// Time the page was closed is not in it (it is in `away_ms`).
    pub rt: f64,
    /// True on the first row after the trial was resumed (a reload, a crash, a closed tab).
    #[serde(default)]
    pub resumed: bool,
    /// On a resumed row: ms the page was away (from the last stored row to the resume),
    /// kept out of `rt` and `time_elapsed`; 0 otherwise.
    #[serde(default)]
    pub away_ms: f64,
    /// The helper's decision time at this step, ms (measured in the worker).
    pub helper_ms: Option<f64>,
    /// The helper's three most supported goal predicates with their share of live
    /// particles, best first (empty for helpers without a belief). Never shown.
    pub belief_top3: Vec<(String, f64)>,
    /// The participant's seat (absent: the main agent). In the helper role `helper_action`
    /// is the participant's (the step record's `actions[1]`), `main_action` the main agent's,
    /// and `helper` is `none`.
    #[serde(default, skip_serializing_if = "Role::is_main")]
    pub role: Role,
}

/// A participant's guess of the main agent's goal (helper role with `guess`), as given at
/// `step`, with its F1 against the true goal ([`super::guess::guess_f1`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Guess {
    /// The step the world was at when the guess was given (0 before the first step).
    pub step: u32,
    /// The guessed predicates, in the episode's own ids (`{rel, obj, container, count}`).
    pub goal: Goal,
    /// Class-level F1 against the true goal, as the helper's belief is scored (paper Fig. 4b).
    pub f1: f64,
}

/// An answer to a post-trial question.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(untagged)]
pub enum Answer {
    Rating(i64),
    Text(String),
}

/// One trial: how it ended and the answers given after it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct TrialRow {
    /// `{study}/{participant}/{session}/{trial_index}/trial`: the idempotency key.
    pub row_id: String,
    pub study: String,
    pub participant: String,
    /// As in [`StepRow::session`].
    #[serde(default)]
    pub session: String,
    pub trial_index: u32,
    pub practice: bool,
    pub episode: String,
    pub condition: String,
    pub helper: HelperKind,
    /// Steps played.
    pub length: u32,
    pub success: bool,
    /// The trial's step limit (a failed trial counts this long in the analysis, as in the paper).
    pub max_steps: u32,
    /// When the trial started: Unix ms by the participant's clock (orders a participant's
    /// sessions); 0 in exports made before sessions.
    #[serde(default)]
    pub started_at: f64,
    /// Milliseconds from the trial's start to its end, the time the page was away left out.
    pub time_elapsed: f64,
    /// Ms the page was away during the trial (the sum of its rows' `away_ms`).
    #[serde(default)]
    pub away_ms: f64,
    /// By question id, in the order they were asked.
    pub answers: IndexMap<String, Answer>,
    /// Final state hash.
    pub hash: String,
    /// The trial as a `nopa-recording/1` file (JSON text): the demo's Import replays it.
    pub recording: String,
    /// The participant's seat (absent: the main agent).
    #[serde(default, skip_serializing_if = "Role::is_main")]
    pub role: Role,
    /// Helper role: who played the main agent (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub main: Option<MainKind>,
    /// Helper role: the trial's rollout seed (the plan's `rollout_seed`, 0 for every protocol
    /// trial), which the analysis's planner runs use; absent otherwise (read as 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub rollout_seed: Option<u64>,
    /// Helper role: the goal guesses given during the trial, in order (none without `guess`);
    /// absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub guesses: Option<Vec<Guess>>,
}

impl TrialRow {
    /// The rollout seed the trial played (0 when the row has none).
    pub fn seed(&self) -> u64 {
        self.rollout_seed.unwrap_or(0)
    }
    /// The goal guesses of a helper-role trial (none for others).
    pub fn guesses(&self) -> &[Guess] {
        self.guesses.as_deref().unwrap_or(&[])
    }
}

/// The CSV columns of step and trial rows, in order; `q_<id>` columns follow for answers.
pub const CSV_COLUMNS: [&str; 31] = [
    "trial_type", "row_id", "study", "participant", "session", "trial_index", "practice", "episode", "condition", "helper", "step",
    "main_action", "helper_action", "main_outcome", "helper_outcome", "hash", "time_elapsed", "rt", "resumed", "away_ms", "helper_ms",
    "belief_top3", "length", "success", "max_steps", "started_at", "recording", "role", "main", "rollout_seed", "guesses",
];

/// A session id as the page makes them: 8–64 letters, digits, `_`, `-` (no `/`, so the
/// `row_id` splits back into its parts).
pub fn is_session_id(s: &str) -> bool {
    (8..=64).contains(&s.len()) && s.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
}

/// The `row_id` of a step (`Some(step)`) or of the trial (`None`); without the session
/// part for rows made before sessions (`session` "").
pub fn row_id(study: &str, participant: &str, session: &str, trial_index: u32, step: Option<u32>) -> String {
    let last = step.map_or("trial".to_string(), |s| s.to_string());
    if session.is_empty() {
        format!("{study}/{participant}/{trial_index}/{last}")
    } else {
        format!("{study}/{participant}/{session}/{trial_index}/{last}")
    }
}

fn json<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Rows as CSV (RFC 4180): one header, then one line per row; JSON-valued cells (actions,
/// outcomes, the belief, the recording) hold compact JSON.
pub fn to_csv(rows: &[Row]) -> String {
    let qs: std::collections::BTreeSet<&String> = rows.iter().filter_map(|r| if let Row::Trial(t) = r { Some(t.answers.keys()) } else { None }).flatten().collect();
    let mut out: Vec<String> = vec![CSV_COLUMNS.iter().map(|s| s.to_string()).chain(qs.iter().map(|q| format!("q_{q}"))).collect::<Vec<_>>().join(",")];
    for r in rows {
        let mut cells: Vec<String> = match r {
            Row::Step(s) => vec![
                "nopa-step".into(), s.row_id.clone(), s.study.clone(), s.participant.clone(), s.session.clone(), s.trial_index.to_string(), s.practice.to_string(),
                s.episode.clone(), s.condition.clone(), s.helper.key().into(), s.step.to_string(), json(&s.main_action), json(&s.helper_action),
                json(&s.main_outcome), json(&s.helper_outcome), s.hash.clone(), s.time_elapsed.to_string(), s.rt.to_string(),
                s.resumed.to_string(), s.away_ms.to_string(), s.helper_ms.map(|x| x.to_string()).unwrap_or_default(), json(&s.belief_top3), String::new(), String::new(), String::new(), String::new(),
                String::new(), s.role.key().into(), String::new(), String::new(), String::new(),
            ],
            Row::Trial(t) => vec![
                "nopa-trial".into(), t.row_id.clone(), t.study.clone(), t.participant.clone(), t.session.clone(), t.trial_index.to_string(), t.practice.to_string(),
                t.episode.clone(), t.condition.clone(), t.helper.key().into(), String::new(), String::new(), String::new(), String::new(), String::new(),
                t.hash.clone(), t.time_elapsed.to_string(), String::new(), String::new(), t.away_ms.to_string(), String::new(), String::new(), t.length.to_string(), t.success.to_string(),
                t.max_steps.to_string(), t.started_at.to_string(), t.recording.clone(), t.role.key().into(), t.main.map(|m| m.to_string()).unwrap_or_default(),
                t.seed().to_string(), if t.guesses().is_empty() { String::new() } else { json(&t.guesses()) },
            ],
        };
        for q in &qs {
            let a = if let Row::Trial(t) = r { t.answers.get(*q) } else { None };
            cells.push(match a {
                Some(Answer::Rating(n)) => n.to_string(),
                Some(Answer::Text(s)) => s.clone(),
                None => String::new(),
            });
        }
        out.push(cells.iter().map(|c| quote(c)).collect::<Vec<_>>().join(","));
    }
    out.join("\r\n") + "\r\n"
}

/// Parses RFC 4180 CSV into records (quoted fields may hold commas, quotes and newlines).
pub fn parse_csv(text: &str) -> Result<Vec<Vec<String>>, String> {
    let mut recs = Vec::new();
    let (mut rec, mut field) = (Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    let mut line = 1;
    while let Some(c) = chars.next() {
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => quoted = false,
                c => {
                    if c == '\n' {
                        line += 1;
                    }
                    field.push(c)
                }
            }
            continue;
        }
        match c {
            '"' if field.is_empty() => quoted = true,
            ',' => rec.push(std::mem::take(&mut field)),
            '\r' => {}
            '\n' => {
                line += 1;
                rec.push(std::mem::take(&mut field));
                recs.push(std::mem::take(&mut rec));
            }
            c => field.push(c),
        }
    }
    if quoted {
        return Err(format!("line {line}: a quoted field is not closed"));
    }
    if !field.is_empty() || !rec.is_empty() {
        rec.push(field);
        recs.push(rec);
    }
    Ok(recs)
}

/// Rows from a JSON export: an array of rows (the page's export, `owah collect --export`,
/// JATOS's result after the debrief), or one row per line (JATOS's result of a participant
/// who stopped before the debrief: each trial appended as it ended). An error names the line.
pub fn rows_from_json(text: &str) -> Result<Vec<Row>, String> {
    if text.trim_start().starts_with('[') {
        return serde_json::from_str(text).map_err(|e| e.to_string());
    }
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| serde_json::from_str(l).map_err(|e| format!("line {}: {e}", i + 1)))
        .collect()
}

/// The trial rows of a CSV export (step rows are skipped: the analysis needs trials only).
pub fn trials_from_csv(text: &str) -> Result<Vec<TrialRow>, String> {
    let recs = parse_csv(text)?;
    let Some((head, body)) = recs.split_first() else { return Ok(Vec::new()) };
    let col = |name: &str| head.iter().position(|h| h == name).ok_or_else(|| format!("no column '{name}'"));
    let idx: Vec<usize> = ["trial_type", "row_id", "study", "participant", "trial_index", "practice", "episode", "condition", "helper", "length", "success", "max_steps", "hash", "time_elapsed"]
        .iter()
        .map(|c| col(c))
        .collect::<Result<_, _>>()?;
    // Optional: exports made before sessions have neither column.
    let opt = |name: &str| head.iter().position(|h| h == name);
    let (rec_col, session_col, away_col, started_col) = (opt("recording"), opt("session"), opt("away_ms"), opt("started_at"));
    // Optional too: exports made before the helper seat.
    let (role_col, main_col, seed_col, guesses_col) = (opt("role"), opt("main"), opt("rollout_seed"), opt("guesses"));
    let qcols: Vec<(usize, String)> = head.iter().enumerate().filter_map(|(i, h)| h.strip_prefix("q_").map(|q| (i, q.to_string()))).collect();
    let mut out = Vec::new();
    for (n, r) in body.iter().enumerate() {
        let at = |k: usize| r.get(idx[k]).map(String::as_str).unwrap_or("");
        if at(0) != "nopa-trial" {
            continue;
        }
        let line = n + 2;
        let num = |k: usize| at(k).parse::<u32>().map_err(|_| format!("row {line}: {} '{}' is not a whole number", head[idx[k]], at(k)));
        let boolean = |k: usize| at(k).parse::<bool>().map_err(|_| format!("row {line}: {} '{}' is not true/false", head[idx[k]], at(k)));
        let ms = |v: &str, name: &str| v.parse::<f64>().map_err(|_| format!("row {line}: {name} '{v}' is not a number of milliseconds"));
        let helper = HelperKind::parse(at(8)).ok_or_else(|| format!("row {line}: {}", HelperKind::unknown(at(8))))?;
        let role = match role_col.and_then(|i| r.get(i)) {
            Some(v) if !v.is_empty() => Role::parse(v).map_err(|e| format!("row {line}: role {e}"))?,
            _ => Role::Main,
        };
        let mut answers = IndexMap::new();
        for (i, q) in &qcols {
            let v = r.get(*i).map(String::as_str).unwrap_or("");
            if !v.is_empty() {
                answers.insert(q.clone(), v.parse::<i64>().map(Answer::Rating).unwrap_or_else(|_| Answer::Text(v.to_string())));
            }
        }
        out.push(TrialRow {
            row_id: at(1).into(),
            study: at(2).into(),
            participant: at(3).into(),
            session: session_col.and_then(|i| r.get(i)).cloned().unwrap_or_default(),
            trial_index: num(4)?,
            practice: boolean(5)?,
            episode: at(6).into(),
            condition: at(7).into(),
            helper,
            length: num(9)?,
            success: boolean(10)?,
            max_steps: num(11)?,
            hash: at(12).into(),
            time_elapsed: ms(at(13), "time_elapsed")?,
            away_ms: match away_col.and_then(|i| r.get(i)) {
                Some(v) if !v.is_empty() => ms(v, "away_ms")?,
                _ => 0.0,
            },
            started_at: match started_col.and_then(|i| r.get(i)) {
                Some(v) if !v.is_empty() => ms(v, "started_at")?,
                _ => 0.0,
            },
            answers,
            recording: rec_col.and_then(|i| r.get(i)).cloned().unwrap_or_default(),
            role,
            main: match main_col.and_then(|i| r.get(i)) {
                Some(v) if !v.is_empty() => Some(MainKind::parse(v).map_err(|e| format!("row {line}: main: {e}"))?),
                _ => None,
            },
            rollout_seed: match seed_col.and_then(|i| r.get(i)) {
                _ if role != Role::Helper => None,
                Some(v) if !v.is_empty() => Some(v.parse().map_err(|_| format!("row {line}: rollout_seed '{v}' is not a whole number"))?),
                _ => Some(0),
            },
            guesses: match guesses_col.and_then(|i| r.get(i)) {
                _ if role != Role::Helper => None,
                Some(v) if !v.is_empty() => Some(serde_json::from_str(v).map_err(|e| format!("row {line}: guesses: {e}"))?),
                _ => Some(Vec::new()),
            },
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Effect, Target};

    fn step() -> StepRow {
        StepRow {
            row_id: "s/p1/k7Hq2mZx/1/1".into(), study: "s".into(), participant: "p1".into(), session: "k7Hq2mZx".into(), trial_index: 1, practice: false,
            episode: "test:0".into(), condition: "nopa".into(), helper: HelperKind::Nopa, step: 1,
            main_action: Action::Walktowards { target: Target::Room(crate::world::RoomId(2)) }, helper_action: Action::Noop,
            main_outcome: Ok(Effect::Walking), helper_outcome: Ok(Effect::Nothing), hash: "ab".into(), time_elapsed: 1200.5,
            rt: 800.0, resumed: true, away_ms: 65000.0, helper_ms: Some(3.5), belief_top3: vec![("plate on table".into(), 0.5)], role: Role::Main,
        }
    }

    fn trial() -> TrialRow {
        TrialRow {
            row_id: "s/p1/k7Hq2mZx/1/trial".into(), study: "s".into(), participant: "p1".into(), session: "k7Hq2mZx".into(), trial_index: 1, practice: false,
            episode: "test:0".into(), condition: "nopa".into(), helper: HelperKind::Nopa, length: 40, success: true, max_steps: 250,
            started_at: 1.7e12, time_elapsed: 9000.0, away_ms: 65000.0, answers: [("helpful".to_string(), Answer::Rating(6)), ("notes".to_string(), Answer::Text("it said \"hi\", then,\nleft".into()))].into(),
            hash: "cd".into(), recording: "{\"format\":\"nopa-recording/1\"}".into(), role: Role::Main, main: None, rollout_seed: None, guesses: None,
        }
    }

    #[test]
    fn rows_carry_their_trial_type_tag() {
        let v = serde_json::to_value(Row::Step(step())).unwrap();
        assert_eq!(v["trial_type"], "nopa-step");
        assert_eq!(v["main_outcome"], serde_json::json!({"Ok": "walking"}));
        let back: Row = serde_json::from_value(v).unwrap();
        assert_eq!(back, Row::Step(step()));
    }

    #[test]
    fn csv_round_trips_trials_with_quotes_commas_and_newlines() {
        let csv = to_csv(&[Row::Step(step()), Row::Trial(trial())]);
        let head = csv.lines().next().unwrap();
        assert!(head.starts_with("trial_type,row_id,study,participant,session,trial_index"));
        assert!(head.ends_with(",q_helpful,q_notes"));
        let recs = parse_csv(&csv).unwrap();
        assert_eq!(recs.len(), 3);
        let at = |name: &str| head.split(',').position(|h| h == name).unwrap();
        assert_eq!(recs[1][at("main_action")], serde_json::to_string(&step().main_action).unwrap());
        assert_eq!(recs[1][at("main_outcome")], "{\"Ok\":\"walking\"}");
        assert_eq!((recs[1][at("session")].as_str(), recs[1][at("resumed")].as_str(), recs[1][at("away_ms")].as_str()), ("k7Hq2mZx", "true", "65000"));
        assert_eq!(trials_from_csv(&csv).unwrap(), vec![trial()]);
    }

    /// A helper-seat trial beside a noisy main, with two guesses.
    fn helper_trial() -> TrialRow {
        let pred = |count| crate::task::GoalPred { rel: crate::task::Rel::On, obj: crate::world::GoalClass::Plate, container: crate::world::FurnId(3), count };
        TrialRow {
            condition: "seat".into(),
            helper: HelperKind::None,
            role: Role::Helper,
            main: Some(MainKind::Boltzmann { temperature: 10.0 }),
            rollout_seed: Some(7),
            guesses: Some(vec![Guess { step: 5, goal: Goal { preds: vec![pred(1)] }, f1: 0.5 }, Guess { step: 20, goal: Goal { preds: vec![pred(2)] }, f1: 1.0 }]),
            ..trial()
        }
    }

    #[test]
    fn a_helper_seat_trial_says_whose_seat_it_was_in_json_and_csv() {
        let t = helper_trial();
        let v = serde_json::to_value(Row::Trial(t.clone())).unwrap();
        assert_eq!((v["role"].as_str(), v["main"].as_str(), v["rollout_seed"].as_u64()), (Some("helper"), Some("boltzmann:10"), Some(7)));
        assert_eq!(v["guesses"][1], serde_json::json!({"step": 20, "goal": {"preds": [{"rel": "on", "obj": "plate", "container": 3, "count": 2}]}, "f1": 1.0}));
        assert_eq!(serde_json::from_value::<Row>(v).unwrap(), Row::Trial(t.clone()));
        // A main-role row is written as before: none of the new keys.
        let v = serde_json::to_value(Row::Trial(trial())).unwrap();
        for k in ["role", "main", "rollout_seed", "guesses"] {
            assert!(v.get(k).is_none(), "{k} in {v}");
        }
        let mut s = step();
        s.role = Role::Helper;
        let csv = to_csv(&[Row::Step(s), Row::Step(step()), Row::Trial(t.clone()), Row::Trial(trial())]);
        let recs = parse_csv(&csv).unwrap();
        let at = |name: &str| recs[0].iter().position(|h| h == name).unwrap();
        assert_eq!([&recs[1][at("role")], &recs[2][at("role")], &recs[3][at("role")], &recs[4][at("role")]], ["helper", "main", "helper", "main"]);
        assert_eq!((recs[3][at("main")].as_str(), recs[3][at("rollout_seed")].as_str(), recs[4][at("main")].as_str()), ("boltzmann:10", "7", ""));
        assert_eq!(trials_from_csv(&csv).unwrap(), vec![t, trial()]);
        let bad = csv.replace(",boltzmann:10,", ",boltzmann:0,");
        assert!(trials_from_csv(&bad).unwrap_err().contains("row 4: main"), "{}", trials_from_csv(&bad).unwrap_err());
    }

    #[test]
    fn exports_made_before_sessions_still_load() {
        // A step row and a trial row as the page wrote them before sessions and resumes.
        let old_step = r#"{"trial_type":"nopa-step","row_id":"s/p1/1/1","study":"s","participant":"p1","trial_index":1,"practice":false,
            "episode":"test:0","condition":"nopa","helper":"nopa","step":1,"main_action":{"type":"noop"},"helper_action":{"type":"noop"},
            "main_outcome":{"Ok":"nothing"},"helper_outcome":{"Ok":"nothing"},"hash":"ab","time_elapsed":1.0,"rt":1.0,"helper_ms":null,"belief_top3":[]}"#;
        let Row::Step(s) = serde_json::from_str::<Row>(old_step).unwrap() else { panic!("not a step") };
        assert_eq!((s.session.as_str(), s.resumed, s.away_ms), ("", false, 0.0));
        let csv = "trial_type,row_id,study,participant,trial_index,practice,episode,condition,helper,step,main_action,helper_action,main_outcome,helper_outcome,hash,time_elapsed,rt,helper_ms,belief_top3,length,success,max_steps,recording,q_helpful\r\n\
                   nopa-trial,s/p1/1/trial,s,p1,1,false,test:0,nopa,nopa,,,,,,cd,9000,,,,40,true,250,,6\r\n";
        let t = trials_from_csv(csv).unwrap();
        assert_eq!((t[0].session.as_str(), t[0].row_id.as_str(), t[0].length, t[0].away_ms), ("", "s/p1/1/trial", 40, 0.0));
        assert_eq!(t[0].answers["helpful"], Answer::Rating(6));
        assert_eq!((t[0].role, t[0].main, t[0].rollout_seed, t[0].guesses.is_none()), (Role::Main, None, None, true));
        assert_eq!(s.role, Role::Main);
    }

    #[test]
    fn json_exports_as_an_array_or_a_row_per_line() {
        let rows = vec![Row::Step(step()), Row::Trial(trial())];
        assert_eq!(rows_from_json(&serde_json::to_string(&rows).unwrap()).unwrap(), rows);
        let lines = rows.iter().map(|r| serde_json::to_string(r).unwrap()).collect::<Vec<_>>().join("\n") + "\n\n";
        assert_eq!(rows_from_json(&lines).unwrap(), rows);
        let e = rows_from_json(&format!("{}\nnot json\n", serde_json::to_string(&rows[0]).unwrap())).unwrap_err();
        assert!(e.starts_with("line 2:"), "{e}");
    }

    #[test]
    fn row_ids_carry_the_session_and_split_back() {
        assert_eq!(row_id("s", "p", "k7Hq2mZx", 3, Some(12)), "s/p/k7Hq2mZx/3/12");
        assert_eq!(row_id("s", "p", "k7Hq2mZx", 3, None), "s/p/k7Hq2mZx/3/trial");
        assert_eq!(row_id("s", "p", "", 3, None), "s/p/3/trial");
        assert!(is_session_id("k7Hq2mZx") && is_session_id("a-b_c-d_"));
        assert!(!is_session_id("short") && !is_session_id("has/slash1") && !is_session_id(&"x".repeat(65)));
    }

    #[test]
    fn a_csv_time_that_is_not_a_number_is_named() {
        let csv = to_csv(&[Row::Trial(trial())]).replace(",9000,", ",soon,");
        let e = trials_from_csv(&csv).unwrap_err();
        assert!(e.contains("row 2") && e.contains("time_elapsed 'soon'"), "{e}");
    }

    #[test]
    fn the_csv_parser_reads_rfc4180_by_hand() {
        let r = parse_csv("a,\"b,c\",\"d\"\"e\"\r\n1,,\"x\ny\"\n").unwrap();
        assert_eq!(r, vec![vec!["a", "b,c", "d\"e"], vec!["1", "", "x\ny"]]);
        assert!(parse_csv("a,\"b").is_err());
    }
}
