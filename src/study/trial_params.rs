//! One trial given as parameters rather than by a protocol file: what the jsPsych plugin
//! `jsPsychOwah` (www/jspsych/) passes in. Checked here, in Rust, so the plugin, the
//! experiment page and `owah protocol check` share one set of rules (episode references,
//! helper keys, the registry's option ranges, the step limit); every error names the
//! plugin parameter that is wrong.

use super::assign::TrialPlan;
use super::protocol::{check_seat, resolve, EpisodeRef, ResolvedEpisode, Role};
use crate::agents::{HelperKind, HelperOptions};
use crate::task::{TaskType, MAX_STEPS};
use serde_json::{Map, Value};

/// The parameters the plugin understands (its `info.parameters` in www/jspsych/info.ts).
pub const PARAMETERS: &[&str] = &[
    "apartment",
    "task",
    "seed",
    "episode",
    "episode_json",
    "helper",
    "helper_options",
    "max_steps",
    "condition",
    "partner_name",
    "rollout_seed",
    "role",
    "main",
    "guess",
];

/// A wrong parameter: which one and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub parameter: String,
    pub why: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "jsPsychOwah: parameter '{}': {}", self.parameter, self.why)
    }
}

fn bad(parameter: &str, why: impl Into<String>) -> ParamError {
    ParamError { parameter: parameter.to_string(), why: why.into() }
}

/// A whole number in `0..=max`, or absent (`null` counts as absent: jsPsych's defaults).
fn uint(m: &Map<String, Value>, key: &str, max: u64) -> Result<Option<u64>, ParamError> {
    match m.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Number(n)) => match n.as_u64() {
            Some(x) if x <= max => Ok(Some(x)),
            _ => Err(bad(key, format!("{n} is not a whole number from 0 to {max}"))),
        },
        Some(v) => Err(bad(key, format!("{v} is not a number"))),
    }
}

fn string<'a>(m: &'a Map<String, Value>, key: &str) -> Result<Option<&'a str>, ParamError> {
    match m.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(bad(key, format!("{v} is not a string"))),
    }
}

/// The episode: `episode` (`{"test": id}` or `{"apartment", "task", "seed"}`), or the three
/// top-level parameters; never both, never a part of the three.
fn episode(m: &Map<String, Value>) -> Result<EpisodeRef, ParamError> {
    let apartment = uint(m, "apartment", u32::MAX as u64)?;
    let task = match string(m, "task")? {
        None => None,
        Some(s) => Some(TaskType::parse(s).ok_or_else(|| bad("task", TaskType::unknown(s)))?),
    };
    let seed = uint(m, "seed", u32::MAX as u64)?;
    let given = match m.get("episode") {
        None | Some(Value::Null) => None,
        Some(Value::Object(e)) => Some(e),
        Some(v) => return Err(bad("episode", format!("{v} is not an object: use {{\"test\": id}} or {{\"apartment\", \"task\", \"seed\"}}"))),
    };
    if let Some(e) = given {
        if apartment.is_some() || task.is_some() || seed.is_some() {
            return Err(bad("episode", "give either episode or apartment + task + seed, not both"));
        }
        for k in e.keys() {
            if !["test", "apartment", "task", "seed"].contains(&k.as_str()) {
                return Err(bad("episode", format!("unknown key '{k}': use test, or apartment, task and seed")));
            }
        }
        let task = match e.get("task") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(TaskType::parse(s).ok_or_else(|| bad("episode.task", TaskType::unknown(s)))?),
            Some(v) => return Err(bad("episode.task", format!("{v} is not a string"))),
        };
        let n = |k: &str| uint(e, k, u32::MAX as u64).map_err(|x| bad(&format!("episode.{k}"), x.why));
        return Ok(EpisodeRef { test: n("test")?.map(|x| x as u32), apartment: n("apartment")?.map(|x| x as u32), task, seed: n("seed")? });
    }
    match (apartment, task, seed) {
        (Some(a), Some(t), Some(s)) => Ok(EpisodeRef { test: None, apartment: Some(a as u32), task: Some(t), seed: Some(s) }),
        (None, None, None) => Err(bad("episode", "no episode: give apartment, task and seed (or episode: {\"test\": id})")),
        _ => {
            let missing: Vec<&str> = [("apartment", apartment.is_none()), ("task", task.is_none()), ("seed", seed.is_none())]
                .into_iter()
                .filter_map(|(k, m)| m.then_some(k))
                .collect();
            Err(bad(missing[0], format!("missing: apartment, task and seed are given together (missing {})", missing.join(", "))))
        }
    }
}

/// `episode_json`: a whole episode file as text (the demo's "Download episode",
/// `Game.episodeJson()`, `owah episode-sample`) instead of a reference. Its id is the
/// FNV-1a of its canonical JSON, so the same episode has the same id however it was written.
fn episode_file(m: &Map<String, Value>, v: &Value) -> Result<ResolvedEpisode, ParamError> {
    let why = |w: String| bad("episode_json", w);
    if let Some(k) = ["episode", "apartment", "task", "seed"].into_iter().find(|k| !matches!(m.get(*k), None | Some(Value::Null))) {
        return Err(why(format!("give either episode_json or {}, not both", if k == "episode" { "episode" } else { "apartment + task + seed" })));
    }
    let text = match v {
        Value::String(s) => s,
        // JSON.parse rounds the 64-bit words of the start state's random generator: the
        // episode would change without a word.
        Value::Object(_) => return Err(why("give the episode file's text, not a parsed object: JavaScript numbers cannot carry its 64-bit random state".into())),
        _ => return Err(why(format!("{} is not an episode file's text", kind(v)))),
    };
    let ep: crate::task::Episode = serde_json::from_str(text).map_err(|e| {
        let recording = serde_json::from_str::<Value>(text).is_ok_and(|v| v.get("episode_json").is_some() && v.get("steps").is_some());
        if recording {
            why("this is a recording (the demo's Export episode): give its episode_json, or the demo's Download episode file".into())
        } else {
            why(format!("not a valid episode: {e}"))
        }
    })?;
    if ep.seed > u32::MAX as u64 {
        return Err(why(format!("the episode's seed {} does not fit in 32 bits (as on the page)", ep.seed)));
    }
    let json = serde_json::to_string(&ep).map_err(|e| why(format!("the episode does not serialise: {e}")))?;
    let id = format!("file:{:016x}", super::assign::fnv1a64(&json));
    Ok(ResolvedEpisode { id, apartment: ep.apartment_id, task: ep.task, seed: ep.seed, json: Some(json) })
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Reads the plugin's parameters (a JSON object) into the trial the worker starts.
/// `trial_index` is jsPsych's position of the trial in the timeline.
pub fn trial_plan(json: &str, trial_index: u32) -> Result<TrialPlan, ParamError> {
    let v: Value = serde_json::from_str(json).map_err(|e| bad("(all)", format!("not JSON: {e}")))?;
    let Value::Object(m) = v else { return Err(bad("(all)", "the parameters are not an object")) };
    if let Some(k) = m.keys().find(|k| !PARAMETERS.contains(&k.as_str())) {
        return Err(bad(k, format!("unknown parameter (known: {})", PARAMETERS.join(", "))));
    }
    let episode = match m.get("episode_json") {
        None | Some(Value::Null) => {
            let ep = episode(&m)?;
            // resolve() names "episode.apartment"; given at the top level, the parameter is "apartment".
            let nested = matches!(m.get("episode"), Some(Value::Object(_)));
            resolve(&ep, "episode").map_err(|e| bad(if nested { &e.field } else { e.field.trim_start_matches("episode.") }, e.why))?
        }
        Some(v) => episode_file(&m, v)?,
    };
    let role = match string(&m, "role")? {
        None => Role::Main,
        Some(r) => Role::parse(r).map_err(|e| bad("role", e))?,
    };
    let main = match string(&m, "main")? {
        None => None,
        Some(k) => Some(crate::rollout::MainKind::parse(k).map_err(|e| bad("main", e))?),
    };
    let guess = match m.get("guess") {
        None | Some(Value::Null) => false,
        Some(Value::Bool(b)) => *b,
        Some(v) => return Err(bad("guess", format!("{v} is not true or false"))),
    };
    // The participant in the helper seat has no helper policy beside them.
    let key = string(&m, "helper")?.unwrap_or(if role == Role::Helper { "none" } else { "nopa" });
    let helper = HelperKind::parse(key).ok_or_else(|| bad("helper", HelperKind::unknown(key)))?;
    check_seat(role, helper, main, guess).map_err(|(field, why)| bad(field, why))?;
    let options = match m.get("helper_options") {
        None | Some(Value::Null) => HelperOptions::default(),
        Some(o @ Value::Object(_)) => {
            let o = HelperOptions::from_json(&o.to_string()).map_err(|e| bad("helper_options", e))?;
            o.check_for(helper).map_err(|e| bad("helper_options", e))?;
            o
        }
        Some(v) => return Err(bad("helper_options", format!("{v} is not an object"))),
    };
    let max_steps = uint(&m, "max_steps", u32::MAX as u64)?.unwrap_or(MAX_STEPS as u64);
    if !(1..=MAX_STEPS as u64).contains(&max_steps) {
        return Err(bad("max_steps", format!("must be 1–{MAX_STEPS}, not {max_steps}")));
    }
    let condition = string(&m, "condition")?.unwrap_or(if role == Role::Helper { "helper_seat" } else { helper.key() }).to_string();
    if !super::protocol::is_token(&condition, 32) {
        return Err(bad("condition", "use 1–32 letters, digits, '_', '-' or '.'"));
    }
    let partner = string(&m, "partner_name")?.unwrap_or("your partner").trim().to_string();
    if partner.is_empty() || partner.chars().count() > 40 {
        return Err(bad("partner_name", "use 1–40 characters"));
    }
    Ok(TrialPlan {
        trial_index,
        practice: false,
        episode,
        condition,
        helper,
        options,
        partner,
        rollout_seed: uint(&m, "rollout_seed", u64::MAX)?.unwrap_or(0),
        max_steps: max_steps as u32,
        // The plugin asks nothing: the host timeline's own plugins ask.
        questions: Vec::new(),
        role,
        main,
        guess,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(v: Value) -> Result<TrialPlan, ParamError> {
        trial_plan(&v.to_string(), 4)
    }

    fn fails_on(v: Value) -> String {
        plan(v).unwrap_err().parameter
    }

    #[test]
    fn apartment_task_and_seed_make_the_page_s_episode_id() {
        let p = plan(serde_json::json!({"apartment": 3, "task": "set table", "seed": 7})).unwrap();
        assert_eq!(p.episode.id, "a3/setup_table/7");
        assert_eq!((p.trial_index, p.helper, p.condition.as_str(), p.max_steps), (4, HelperKind::Nopa, "nopa", 250));
        assert_eq!((p.partner.as_str(), p.rollout_seed, p.practice), ("your partner", 0, false));
    }

    #[test]
    fn a_test_episode_is_the_protocol_s_reference() {
        let p = plan(serde_json::json!({"episode": {"test": 0}, "helper": "hp_gt", "condition": "oracle", "max_steps": 60})).unwrap();
        assert_eq!(p.episode.id, "test:0");
        assert_eq!((p.helper, p.condition.as_str(), p.max_steps), (HelperKind::HpGt, "oracle", 60));
    }

    #[test]
    fn jspsych_nulls_are_defaults() {
        let p = plan(serde_json::json!({"apartment": 0, "task": "watch_tv", "seed": 1, "episode": null, "helper_options": null, "condition": null})).unwrap();
        assert_eq!(p.condition, "nopa");
    }

    #[test]
    fn each_wrong_parameter_is_named() {
        let ok = || serde_json::json!({"apartment": 3, "task": "setup_table", "seed": 1});
        let with = |k: &str, v: Value| {
            let mut o = ok();
            o[k] = v;
            o
        };
        assert_eq!(fails_on(with("apartment", serde_json::json!(9))), "apartment");
        assert_eq!(fails_on(serde_json::json!({"episode": {"apartment": 9, "task": "setup_table", "seed": 1}})), "episode.apartment");
        assert_eq!(fails_on(with("apartment", serde_json::json!(1.5))), "apartment");
        assert_eq!(fails_on(with("apartment", serde_json::json!("3"))), "apartment");
        assert_eq!(fails_on(with("task", serde_json::json!("cook"))), "task");
        assert_eq!(fails_on(with("seed", serde_json::json!(-1))), "seed");
        assert_eq!(fails_on(with("seed", serde_json::json!(4_294_967_296u64))), "seed");
        assert_eq!(fails_on(with("helper", serde_json::json!("nopa2"))), "helper");
        assert_eq!(fails_on(with("helper_options", serde_json::json!({"k": 0}))), "helper_options");
        assert_eq!(fails_on(with("helper_options", serde_json::json!({"bogus": 1}))), "helper_options");
        assert_eq!(fails_on(with("helper_options", serde_json::json!([]))), "helper_options");
        assert_eq!(fails_on(with("max_steps", serde_json::json!(0))), "max_steps");
        assert_eq!(fails_on(with("max_steps", serde_json::json!(251))), "max_steps");
        assert_eq!(fails_on(with("condition", serde_json::json!("a b"))), "condition");
        assert_eq!(fails_on(with("partner_name", serde_json::json!(" "))), "partner_name");
        assert_eq!(fails_on(with("stimulus", serde_json::json!(1))), "stimulus");
        assert_eq!(fails_on(with("episode", serde_json::json!({"test": 0}))), "episode");
        assert_eq!(fails_on(serde_json::json!({"apartment": 3, "task": "setup_table"})), "seed");
        assert_eq!(fails_on(serde_json::json!({"seed": 3})), "apartment");
        assert_eq!(fails_on(serde_json::json!({})), "episode");
        assert_eq!(fails_on(serde_json::json!({"episode": {"test": 100}})), "episode.test");
        assert_eq!(fails_on(serde_json::json!({"episode": {"test": 1, "seed": 2}})), "episode");
        assert_eq!(fails_on(serde_json::json!({"episode": {"apartment": 3, "task": "x", "seed": 2}})), "episode.task");
        assert_eq!(fails_on(serde_json::json!({"episode": "test:3"})), "episode");
    }

    /// An episode file as the demo's Download episode writes it: the page's a3/setup_table/7.
    fn file(seed: u64) -> String {
        serde_json::to_string_pretty(&crate::task::Episode::canonical(3, TaskType::SetupTable, seed).unwrap()).unwrap()
    }

    #[test]
    fn an_episode_file_is_played_as_given_with_an_id_of_its_own() {
        let p = plan(serde_json::json!({"episode_json": file(7), "helper": "hp_gt"})).unwrap();
        assert!(p.episode.id.starts_with("file:") && p.episode.id.len() == 5 + 16, "{}", p.episode.id);
        assert_eq!((p.episode.apartment, p.episode.task, p.episode.seed), (Some(3), TaskType::SetupTable, 7));
        // The same episode as the reference samples, however the file was written.
        let sampled = plan(serde_json::json!({"apartment": 3, "task": "setup_table", "seed": 7})).unwrap().episode.episode().unwrap();
        assert_eq!(p.episode.episode().unwrap(), sampled);
        let compact = serde_json::to_string(&sampled).unwrap();
        assert_ne!(compact, file(7));
        assert_eq!(plan(serde_json::json!({"episode_json": compact})).unwrap().episode.id, p.episode.id);
        // Another episode, another id.
        assert_ne!(plan(serde_json::json!({"episode_json": file(8)})).unwrap().episode.id, p.episode.id);
    }

    #[test]
    fn a_bad_episode_file_is_named_with_what_is_wrong() {
        let why = |v: Value| plan(v).unwrap_err();
        let e = why(serde_json::json!({"episode_json": "{\"task\": \"setup_table\"}"}));
        assert_eq!(e.parameter, "episode_json");
        assert!(e.why.starts_with("not a valid episode: missing field"), "{}", e.why);
        // A goal predicate of count 0 is refused by the episode's own check.
        let mut bad: Value = serde_json::from_str(&file(7)).unwrap();
        bad["goal"]["preds"][0]["count"] = serde_json::json!(0);
        let e = why(serde_json::json!({"episode_json": bad.to_string()}));
        assert!(e.why.contains("count 0"), "{}", e.why);
        // A parsed object has lost its random state's low bits: refused, with the reason.
        let as_object: Value = serde_json::from_str(&file(7)).unwrap();
        assert!(why(serde_json::json!({"episode_json": as_object})).why.starts_with("give the episode file's text, not a parsed object"));
        assert_eq!(why(serde_json::json!({"episode_json": 3})).why, "a number is not an episode file's text");
        // A recording is not an episode file, and the message says which part to give.
        let rec = serde_json::json!({"format": "nopa-recording/1", "episode_json": file(7), "steps": []}).to_string();
        assert!(why(serde_json::json!({"episode_json": rec})).why.starts_with("this is a recording"));
        let mut big: Value = serde_json::from_str(&file(7)).unwrap();
        big["seed"] = serde_json::json!(1u64 << 40);
        assert_eq!(why(serde_json::json!({"episode_json": big.to_string()})).why, "the episode's seed 1099511627776 does not fit in 32 bits (as on the page)");
        let both = why(serde_json::json!({"episode_json": file(7), "seed": 7}));
        assert_eq!((both.parameter.as_str(), both.why.as_str()), ("episode_json", "give either episode_json or apartment + task + seed, not both"));
        assert_eq!(why(serde_json::json!({"episode_json": file(7), "episode": {"test": 0}})).why, "give either episode_json or episode, not both");
    }

    #[test]
    fn the_helper_seat_is_a_role_beside_a_main_that_plays_by_itself() {
        let ok = serde_json::json!({"episode": {"test": 0}, "role": "helper", "main": "boltzmann:10", "guess": true});
        let p = plan(ok.clone()).unwrap();
        assert_eq!((p.role, p.main, p.guess, p.helper), (Role::Helper, Some(crate::rollout::MainKind::Boltzmann { temperature: 10.0 }), true, HelperKind::None));
        // Without a condition key the data says whose seat it was, not a helper's name.
        assert_eq!(p.condition, "helper_seat");
        let cfg = p.rollout_config();
        assert!(cfg.external_helper && cfg.helper == HelperKind::None);
        assert_eq!(p.main_kind(), crate::rollout::MainKind::Boltzmann { temperature: 10.0 });
        // An explicit "none" is the same seat.
        assert_eq!(plan(serde_json::json!({"episode": {"test": 0}, "role": "helper", "main": "planner", "helper": "none"})).unwrap().helper, HelperKind::None);
        let with = |k: &str, v: Value| {
            let mut o = ok.clone();
            o[k] = v;
            plan(o).unwrap_err()
        };
        let e = with("helper", serde_json::json!("nopa"));
        assert_eq!(e.parameter, "helper");
        assert!(e.why.contains("absent or \"none\""), "{}", e.why);
        let e = with("main", serde_json::json!("external"));
        assert_eq!(e.parameter, "main");
        assert!(e.why.contains("nobody chooses for the main agent"), "{}", e.why);
        let e = with("main", serde_json::json!("boltzmann:-1"));
        assert_eq!(e.parameter, "main");
        assert!(e.why.contains("temperature"), "{}", e.why);
        assert_eq!(with("role", serde_json::json!("watcher")).parameter, "role");
        assert_eq!(with("guess", serde_json::json!("yes")).parameter, "guess");
        assert_eq!(fails_on(serde_json::json!({"episode": {"test": 0}, "role": "helper"})), "main");
        // The main role takes neither a main nor guesses.
        assert_eq!(fails_on(serde_json::json!({"episode": {"test": 0}, "main": "planner"})), "main");
        assert_eq!(fails_on(serde_json::json!({"episode": {"test": 0}, "guess": true})), "guess");
        let p = plan(serde_json::json!({"episode": {"test": 0}, "role": "main"})).unwrap();
        assert_eq!((p.role, p.main, p.main_kind()), (Role::Main, None, crate::rollout::MainKind::External));
        assert!(!p.rollout_config().external_helper);
    }

    #[test]
    fn options_a_helper_does_not_take_are_refused() {
        // HP_GT has no GPN: k is not its option (the registry says which it takes).
        let e = plan(serde_json::json!({"apartment": 3, "task": "setup_table", "seed": 1, "helper": "hp_gt", "helper_options": {"k": 10}})).unwrap_err();
        assert_eq!(e.parameter, "helper_options");
        assert!(e.to_string().starts_with("jsPsychOwah: parameter 'helper_options': "), "{e}");
        let p = plan(serde_json::json!({"apartment": 3, "task": "setup_table", "seed": 1, "helper_options": {"k": 10, "t_prop": 3}})).unwrap();
        assert_eq!((p.options.k, p.options.t_prop), (Some(10), Some(3)));
    }
}
