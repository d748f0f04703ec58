//! The protocol file of a study (`nopa-protocol/1`): what a participant sees and plays,
//! and where the data goes. [`Protocol::parse`] reads and validates it; an error names
//! the field and why (`conditions[1].options: …`). `owah protocol check FILE` and the
//! page (through the wasm facade) run this same code.

use crate::agents::{HelperKind, HelperOptions};
use crate::rollout::MainKind;
use crate::task::{TaskType, MAX_STEPS};
use serde::{Deserialize, Serialize};

/// The schema version this code reads.
pub const PROTOCOL_FORMAT: &str = "nopa-protocol/1";

/// A study's protocol (see `examples/protocols/paper.json` and the README's "Run a study").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Protocol {
    /// Always [`PROTOCOL_FORMAT`].
    pub format: String,
    /// Names the study in every row: letters, digits, `_`, `-`, `.`; 1–64 characters.
    pub study_id: String,
    /// Consent text in [`Protocol::text_format`] (rendered safely either way).
    pub consent: String,
    /// Pages shown after consent, in order.
    #[serde(default)]
    pub instructions: Vec<Page>,
    /// A practice trial before the test trials (logged with `practice: true`).
    #[serde(default)]
    pub practice: Option<Practice>,
    /// The episodes trials are drawn from; default: 10 of the test set, 2 per task.
    #[serde(default = "default_episodes")]
    pub episodes: Vec<EpisodeRef>,
    /// The conditions; default: none, nopa, hp_gpn, hp_rg (the paper's §V-C).
    #[serde(default = "default_conditions")]
    pub conditions: Vec<Condition>,
    /// Test trials per participant (each on a different episode).
    pub trials_per_participant: u32,
    #[serde(default)]
    pub assignment: Assignment,
    /// A server that balances the Latin square's rows across participants (`owah collect`
    /// implements it); without one, inside JATOS the batch session keeps the counts, and
    /// elsewhere a hash of the id picks the row (balanced only in expectation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub assign: Option<AssignServer>,
    /// Asked after the trials each names in its `after` (every trial when it names none).
    #[serde(default)]
    pub questions: Vec<Question>,
    /// Shown at the end, Markdown.
    pub debrief: String,
    /// Where the debrief's button sends the participant once every row is stored at every
    /// sink (Prolific's completion URL with its code).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub completion: Option<Completion>,
    /// What `owah analyze` does with a participant who has more than one session (the
    /// study started in two browsers).
    #[serde(default)]
    pub repeats: Repeats,
    /// Where rows go besides this browser's IndexedDB (a download is always offered).
    #[serde(default = "default_sinks")]
    pub sinks: Vec<Sink>,
    /// How the partner is named on screen (never by its method).
    #[serde(default)]
    pub partner: PartnerNames,
    /// How consent, instructions and debrief are written: Markdown (default) or HTML
    /// (reduced to a whitelist of bare tags, see [`super::markdown::sanitize_html`]).
    #[serde(default)]
    pub text_format: TextFormat,
    /// Step limit of a trial (default [`MAX_STEPS`]).
    #[serde(default = "default_max_steps")]
    pub max_steps: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Page {
    pub title: String,
    /// Markdown.
    pub body: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Practice {
    pub episode: EpisodeRef,
    /// A condition key of [`Protocol::conditions`].
    pub condition: String,
}

/// An episode: a test-set id (`{"test": 3}`), or a canonical apartment, task and seed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct EpisodeRef {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub test: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub apartment: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub task: Option<TaskType>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub seed: Option<u64>,
}

/// An episode as the page starts it: sampled (a test-set id or apartment + task + seed), or
/// a whole episode file (the jsPsych plugin's `episode_json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct ResolvedEpisode {
    /// "test:3", "a3/setup_table/7", or "file:" and the FNV-1a of the file's episode.
    pub id: String,
    /// The canonical apartment; for a file, the file's own label (`apartment_id`, not
    /// checked against its scene; none for an apartment of its own).
    pub apartment: Option<u32>,
    pub task: TaskType,
    pub seed: u64,
    /// The whole episode (as `Game.episodeJson` and the demo's Download episode write it), for a file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub json: Option<String>,
}

impl ResolvedEpisode {
    /// The episode to play: the file's, or sampled as the page samples it.
    pub fn episode(&self) -> Result<crate::task::Episode, String> {
        if let Some(j) = &self.json {
            return serde_json::from_str(j).map_err(|e| format!("episode file: {e}"));
        }
        let a = self.apartment.ok_or_else(|| format!("episode {}: no apartment and no episode file", self.id))?;
        crate::task::Episode::canonical(a, self.task, self.seed)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// The condition's key in the data (e.g. "nopa"); never shown to participants.
    pub key: String,
    /// The helper policy beside the participant (main role; required there), or `none` in
    /// the helper role, where the participant is the helper (may be left out there).
    #[serde(default = "no_helper")]
    pub helper: HelperKind,
    /// Overrides of the helper's settings, checked against the registry.
    #[serde(default)]
    pub options: HelperOptions,
    /// Which seat the participant plays: the main agent (default) or the helper.
    #[serde(default, skip_serializing_if = "Role::is_main")]
    pub role: Role,
    /// Helper role only, and required there: who plays the main agent, `planner` or a noisy
    /// main (`boltzmann:10`, `human`, docs/mains.md); never `external`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub main: Option<MainKind>,
    /// Helper role only: ask the participant for guesses of the main agent's goal (data only).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub guess: bool,
}

fn no_helper() -> HelperKind {
    HelperKind::None
}

/// The seat a participant plays in a trial.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// The main agent, who knows the goal; a helper policy (or none) helps.
    #[default]
    Main,
    /// The helper seat, beside a main agent that plays by itself; the goal is not shown.
    Helper,
}

impl Role {
    pub fn is_main(&self) -> bool {
        *self == Role::Main
    }
    pub fn key(self) -> &'static str {
        match self {
            Role::Main => "main",
            Role::Helper => "helper",
        }
    }
    /// Reads "main" or "helper"; the error names the accepted values.
    pub fn parse(s: &str) -> Result<Role, String> {
        match s {
            "main" => Ok(Role::Main),
            "helper" => Ok(Role::Helper),
            _ => Err(format!("'{s}' is not a role: use \"main\" (the participant plays the main agent) or \"helper\" (the participant helps it)")),
        }
    }
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// Checks a condition's seat against its other fields (the protocol's conditions and the
/// jsPsych plugin's parameters alike): the helper role needs a main that plays by itself and
/// no helper policy; the main role takes neither `main` nor `guess`. Returns the main agent
/// (`External` in the main role: the participant) or the field that is wrong and why.
pub fn check_seat(role: Role, helper: HelperKind, main: Option<MainKind>, guess: bool) -> Result<MainKind, (&'static str, String)> {
    match role {
        Role::Main => {
            if let Some(m) = main {
                return Err(("main", format!("'{m}' names who plays the main agent, but the participant plays it here: main is for \"role\": \"helper\" only")));
            }
            if guess {
                return Err(("guess", "goal guesses are asked of a participant in the helper seat: guess is for \"role\": \"helper\" only".into()));
            }
            Ok(MainKind::External)
        }
        Role::Helper => {
            if helper != HelperKind::None {
                return Err(("helper", format!("'{helper}': the participant plays the helper seat here, so the helper must be absent or \"none\"")));
            }
            match main {
                None => Err(("main", format!("missing: a helper-role condition names who plays the main agent (planner, boltzmann[:T], distracted[:p] or human[:T,p])"))),
                Some(m) if !m.autonomous() => Err(("main", format!("'{m}': nobody chooses for the main agent while the participant plays the helper; use planner, boltzmann[:T], distracted[:p] or human[:T,p]"))),
                Some(m) => Ok(m),
            }
        }
    }
}

impl Condition {
    /// Whether the participant plays with nobody beside them (main role, helper `none`).
    pub fn alone(&self) -> bool {
        self.role == Role::Main && self.helper == HelperKind::None
    }

    /// What the condition is, in words (`owah protocol check`).
    pub fn describe(&self) -> String {
        let options = if self.options == HelperOptions::default() { String::new() } else { format!(" (options {})", serde_json::to_string(&self.options).unwrap_or_default()) };
        match (self.role, self.main) {
            (Role::Helper, Some(m)) => {
                let who = if m == MainKind::Planner { "the built-in planner".to_string() } else { format!("the noisy main '{m}' (docs/mains.md)") };
                let guess = if self.guess { "; asked to guess its goal" } else { "" };
                format!("the participant helps {who} as the main agent, without seeing its goal{guess}")
            }
            _ if self.helper == HelperKind::None => "the participant plays the main agent alone".into(),
            _ => format!("the participant plays the main agent, helped by {}{options}", self.helper.label()),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "scheme", rename_all = "snake_case")]
pub enum Assignment {
    /// Condition order from a cyclic Latin square row (participant number mod conditions),
    /// episodes rotated by participant number (see [`super::assign`]).
    #[default]
    LatinSquare,
    /// A seeded shuffle per participant (episodes without repetition, conditions balanced
    /// within the participant).
    Seeded { seed: u64 },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Question {
    /// A rating from `min` to `max` (default 1–7) with labelled ends.
    Likert {
        id: String,
        text: String,
        #[serde(default = "one")]
        min: u8,
        #[serde(default = "seven")]
        max: u8,
        #[serde(default)]
        left: String,
        #[serde(default)]
        right: String,
        #[serde(default)]
        after: Vec<String>,
    },
    /// Free text (optional unless `required`).
    Text {
        id: String,
        text: String,
        #[serde(default)]
        required: bool,
        #[serde(default)]
        after: Vec<String>,
    },
}

/// In a question's `after`: every test trial with a partner (a helper policy, or the main
/// agent beside a participant in the helper seat).
pub const AFTER_PARTNER: &str = "partner";
/// In a question's `after`: every test trial without one.
pub const AFTER_ALONE: &str = "alone";
/// In a question's `after`: the practice trial.
pub const AFTER_PRACTICE: &str = "practice";

impl Question {
    pub fn id(&self) -> &str {
        match self {
            Question::Likert { id, .. } | Question::Text { id, .. } => id,
        }
    }

    /// The trials it follows: condition keys, or [`AFTER_PARTNER`], [`AFTER_ALONE`],
    /// [`AFTER_PRACTICE`]; empty: every trial.
    pub fn after(&self) -> &[String] {
        match self {
            Question::Likert { after, .. } | Question::Text { after, .. } => after,
        }
    }

    /// Whether it is asked after a trial of `condition` (`alone`: without a partner, see
    /// [`Condition::alone`]; a participant in the helper seat has the main agent as one),
    /// the practice or not. A condition key names the trials of that condition, the
    /// practice among them.
    pub fn follows(&self, condition: &str, alone: bool, practice: bool) -> bool {
        let after = self.after();
        after.is_empty()
            || after.iter().any(|a| match a.as_str() {
                AFTER_PRACTICE => practice,
                AFTER_PARTNER => !practice && !alone,
                AFTER_ALONE => !practice && alone,
                key => key == condition,
            })
    }
}

/// The debrief's completion link: `url` with `{NAME}` fields filled from the study link's
/// query parameters of that name (`{PROLIFIC_PID}`, `{STUDY_ID}`, `{SESSION_ID}`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Completion {
    /// An https:// URL (http:// only for 127.0.0.1 and localhost).
    pub url: String,
    /// The button's text.
    #[serde(default = "default_completion_label")]
    pub label: String,
}

fn default_completion_label() -> String {
    "Finish the study".into()
}

impl Completion {
    /// The `{NAME}` fields of the URL, in order.
    pub fn fields(&self) -> Vec<&str> {
        let mut out = Vec::new();
        let mut rest = self.url.as_str();
        while let Some(i) = rest.find('{') {
            let Some(j) = rest[i..].find('}') else { break };
            out.push(&rest[i + 1..i + j]);
            rest = &rest[i + j + 1..];
        }
        out
    }

    /// The link with every field filled (percent-encoded) from `params`; an error names a
    /// field the study link does not carry.
    pub fn link(&self, params: &std::collections::BTreeMap<String, String>) -> Result<String, String> {
        let mut url = self.url.clone();
        for f in self.fields() {
            let v = params.get(f).ok_or_else(|| format!("the completion link needs {{{f}}}, but the study link has no '{f}' parameter"))?;
            url = url.replacen(&format!("{{{f}}}"), &percent_encode(v), 1);
        }
        Ok(url)
    }
}

/// RFC 3986 percent-encoding of everything but the unreserved characters.
fn percent_encode(s: &str) -> String {
    s.bytes()
        .map(|b| if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~') { (b as char).to_string() } else { format!("%{b:02X}") })
        .collect()
}

/// Where the page asks for a participant's slot (see [`super::balance`]): it POSTs
/// `{study, participant, session, slots, cutoff_minutes}` and reads back `{slot, others}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct AssignServer {
    /// A path on the study's own server ("/assign") or an https:// URL.
    pub url: String,
    /// An incomplete session holds its slot this long after it started.
    #[serde(default = "default_cutoff")]
    pub cutoff_minutes: u32,
}

/// The default cut-off: a session that started more than this long ago and did not
/// complete no longer holds its slot (psiTurk's default is 30 minutes too).
pub const DEFAULT_CUTOFF_MINUTES: u32 = 30;

fn default_cutoff() -> u32 {
    DEFAULT_CUTOFF_MINUTES
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// What the analysis does with a participant who has several sessions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum Repeats {
    /// Keep the session that completed first (by its first trial's start), or the first one
    /// when none completed; leave the others out.
    #[default]
    FirstComplete,
    /// Leave the participant out entirely.
    Exclude,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Sink {
    /// CSV and JSON files offered at the end (always on, listed for clarity).
    Download,
    /// Each row POSTed as JSON to `url` with an `Idempotency-Key` header (its `row_id`),
    /// retried with exponential backoff until acknowledged (2xx).
    Post { url: String },
    /// `jatos.appendResultData` per trial and `submitResultData` at the end, when the page
    /// runs inside JATOS (jatos.js present).
    Jatos,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum TextFormat {
    #[default]
    Markdown,
    Html,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum PartnerNames {
    /// "your partner" in every condition.
    #[default]
    YourPartner,
    /// "partner A", "partner B", … by condition order in the protocol.
    Letters,
}

fn one() -> u8 {
    1
}
fn seven() -> u8 {
    7
}
fn default_max_steps() -> u32 {
    MAX_STEPS
}
fn default_sinks() -> Vec<Sink> {
    vec![Sink::Download]
}

/// Ten test-set episodes, two of each task (the set lists the tasks in blocks of
/// 22/22/21/16/19).
pub const DEFAULT_TEST_IDS: [u32; 10] = [0, 1, 22, 23, 44, 45, 65, 66, 81, 82];

fn default_episodes() -> Vec<EpisodeRef> {
    DEFAULT_TEST_IDS.iter().map(|&t| EpisodeRef { test: Some(t), ..Default::default() }).collect()
}

fn default_conditions() -> Vec<Condition> {
    [("alone", HelperKind::None), ("nopa", HelperKind::Nopa), ("hp_gpn", HelperKind::HpGpn), ("hp_rg", HelperKind::HpRg)]
        .into_iter()
        .map(|(k, h)| Condition { key: k.into(), helper: h, options: HelperOptions::default(), role: Role::Main, main: None, guess: false })
        .collect()
}

/// Why a protocol was refused: the field (a JSON path such as `conditions[1].key`) and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("protocol: {field}: {why}")]
pub struct ProtocolError {
    pub field: String,
    pub why: String,
}

fn bad(field: impl Into<String>, why: impl Into<String>) -> ProtocolError {
    ProtocolError { field: field.into(), why: why.into() }
}

/// Letters, digits, `_`, `-`, `.`; 1–`max` characters.
pub fn is_token(s: &str, max: usize) -> bool {
    !s.is_empty() && s.len() <= max && s.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

impl Protocol {
    /// Reads and validates a protocol file.
    pub fn parse(json: &str) -> Result<Protocol, ProtocolError> {
        let v: serde_json::Value = serde_json::from_str(json).map_err(|e| bad("(file)", format!("not JSON: {e}")))?;
        match v.get("format").and_then(|f| f.as_str()) {
            Some(PROTOCOL_FORMAT) => {}
            Some(f) => return Err(bad("format", format!("'{f}' is not '{PROTOCOL_FORMAT}' (this version reads only that one)"))),
            None => return Err(bad("format", format!("missing: write \"format\": \"{PROTOCOL_FORMAT}\""))),
        }
        // ts-rs cannot carry deny_unknown_fields on the tagged enums: their fields are checked here.
        unknown_keys(&v, "assignment", &["scheme", "seed"])?;
        unknown_list_keys(&v, "questions", &["kind", "id", "text", "min", "max", "left", "right", "required", "after"])?;
        unknown_list_keys(&v, "sinks", &["kind", "url"])?;
        // `helper` may be left out only where the participant is the helper.
        for (i, c) in v.get("conditions").and_then(|x| x.as_array()).into_iter().flatten().enumerate() {
            let main_role = c.get("role").is_none_or(|r| r.as_str() == Some("main"));
            if main_role && c.is_object() && c.get("helper").is_none() {
                return Err(bad(format!("conditions[{i}].helper"), "missing: name the helper beside the participant (\"none\" for alone), or set \"role\": \"helper\""));
            }
        }
        let p: Protocol = serde_json::from_value(v).map_err(|e| bad("(schema)", e.to_string()))?;
        p.validate()?;
        Ok(p)
    }

    /// Checks what the schema cannot: ids, references, ranges, the registry's options.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        if !is_token(&self.study_id, 64) {
            return Err(bad("study_id", "use 1–64 letters, digits, '_', '-' or '.'"));
        }
        if self.consent.trim().is_empty() {
            return Err(bad("consent", "is empty: participants must be told what they agree to"));
        }
        if self.debrief.trim().is_empty() {
            return Err(bad("debrief", "is empty"));
        }
        for (i, p) in self.instructions.iter().enumerate() {
            if p.title.trim().is_empty() {
                return Err(bad(format!("instructions[{i}].title"), "is empty"));
            }
        }
        if !(1..=MAX_STEPS).contains(&self.max_steps) {
            return Err(bad("max_steps", format!("must be 1–{MAX_STEPS}, not {}", self.max_steps)));
        }
        if self.episodes.is_empty() {
            return Err(bad("episodes", "is empty"));
        }
        let mut ids = std::collections::BTreeSet::new();
        for (i, e) in self.episodes.iter().enumerate() {
            let r = resolve(e, &format!("episodes[{i}]"))?;
            if !ids.insert(r.id.clone()) {
                return Err(bad(format!("episodes[{i}]"), format!("episode {} is listed twice", r.id)));
            }
        }
        if self.conditions.is_empty() {
            return Err(bad("conditions", "is empty"));
        }
        let mut keys = std::collections::BTreeSet::new();
        for (i, c) in self.conditions.iter().enumerate() {
            if !is_token(&c.key, 32) {
                return Err(bad(format!("conditions[{i}].key"), "use 1–32 letters, digits, '_', '-' or '.'"));
            }
            if !keys.insert(c.key.as_str()) {
                return Err(bad(format!("conditions[{i}].key"), format!("'{}' is used twice", c.key)));
            }
            check_seat(c.role, c.helper, c.main, c.guess).map_err(|(field, why)| bad(format!("conditions[{i}].{field}"), why))?;
            c.options.validate().map_err(|e| bad(format!("conditions[{i}].options"), e))?;
            c.options.check_for(c.helper).map_err(|e| bad(format!("conditions[{i}].options"), e))?;
        }
        if let Some(pr) = &self.practice {
            resolve(&pr.episode, "practice.episode")?;
            if !keys.contains(pr.condition.as_str()) {
                return Err(bad("practice.condition", format!("'{}' is not a condition key ({})", pr.condition, keys.iter().copied().collect::<Vec<_>>().join(", "))));
            }
        }
        let (t, e, c) = (self.trials_per_participant as usize, self.episodes.len(), self.conditions.len());
        if t == 0 {
            return Err(bad("trials_per_participant", "must be at least 1"));
        }
        if t > e {
            return Err(bad("trials_per_participant", format!("{t} trials need {t} different episodes; the protocol lists {e}")));
        }
        if self.assignment == Assignment::LatinSquare && c * t.div_ceil(c) > e {
            return Err(bad(
                "trials_per_participant",
                format!("the Latin square needs conditions × ⌈trials / conditions⌉ = {} ≤ episodes ({e}); add episodes or use \"scheme\": \"seeded\"", c * t.div_ceil(c)),
            ));
        }
        let mut qids = std::collections::BTreeSet::new();
        for (i, q) in self.questions.iter().enumerate() {
            if !is_token(q.id(), 32) {
                return Err(bad(format!("questions[{i}].id"), "use 1–32 letters, digits, '_', '-' or '.'"));
            }
            if !qids.insert(q.id()) {
                return Err(bad(format!("questions[{i}].id"), format!("'{}' is used twice", q.id())));
            }
            for (j, a) in q.after().iter().enumerate() {
                if ![AFTER_PARTNER, AFTER_ALONE, AFTER_PRACTICE].contains(&a.as_str()) && !keys.contains(a.as_str()) {
                    return Err(bad(
                        format!("questions[{i}].after[{j}]"),
                        format!("'{a}' is not a condition key ({}) nor \"{AFTER_PARTNER}\", \"{AFTER_ALONE}\" or \"{AFTER_PRACTICE}\"", keys.iter().copied().collect::<Vec<_>>().join(", ")),
                    ));
                }
            }
            if let Question::Likert { min, max, text, .. } = q {
                if min >= max || *max > 11 {
                    return Err(bad(format!("questions[{i}]"), format!("min {min} / max {max}: need min < max ≤ 11")));
                }
                if text.trim().is_empty() {
                    return Err(bad(format!("questions[{i}].text"), "is empty"));
                }
            }
        }
        for (i, s) in self.sinks.iter().enumerate() {
            if let Sink::Post { url } = s {
                if !is_server_url(url) {
                    return Err(bad(format!("sinks[{i}].url"), format!("'{url}': use a path on the study's own server (\"/collect\") or an https:// URL")));
                }
            }
        }
        if let Some(a) = &self.assign {
            if !is_server_url(&a.url) {
                return Err(bad("assign.url", format!("'{}': use a path on the study's own server (\"/assign\") or an https:// URL", a.url)));
            }
            if self.slots().is_none() {
                return Err(bad("assign", "balances the Latin square's rows; the seeded scheme has none (drop \"assign\" or use \"latin_square\")"));
            }
            if !(1..=24 * 60).contains(&a.cutoff_minutes) {
                return Err(bad("assign.cutoff_minutes", format!("must be 1–1440, not {}", a.cutoff_minutes)));
            }
        }
        if let Some(c) = &self.completion {
            let u = &c.url;
            if !(u.starts_with("https://") || is_local_http(u)) || u.chars().any(|c| c.is_whitespace() || c == '"' || c == '<' || c == '>') {
                return Err(bad("completion.url", format!("'{u}': use an https:// URL (Prolific's completion URL)")));
            }
            if u.matches('{').count() != u.matches('}').count() {
                return Err(bad("completion.url", "a '{' without its '}' (fields are written {PROLIFIC_PID})"));
            }
            if let Some(f) = c.fields().into_iter().find(|f| !is_token(f, 64)) {
                return Err(bad("completion.url", format!("field {{{f}}}: name a URL parameter (letters, digits, '_', '-', '.')")));
            }
            if c.label.trim().is_empty() {
                return Err(bad("completion.label", "is empty"));
            }
        }
        Ok(())
    }

    /// The number of slots balanced assignment fills (`super::balance`): the Latin square's
    /// period lcm(conditions, episodes); `None` for the seeded scheme (its sequences never
    /// repeat, and it balances conditions within each participant).
    pub fn slots(&self) -> Option<u32> {
        let (c, e) = (self.conditions.len(), self.episodes.len());
        match self.assignment {
            Assignment::LatinSquare if c > 0 && e > 0 => Some((c / gcd(c, e) * e) as u32),
            _ => None,
        }
    }

    /// The episodes, resolved (validated protocols only).
    pub fn resolved_episodes(&self) -> Vec<ResolvedEpisode> {
        self.episodes.iter().enumerate().filter_map(|(i, e)| resolve(e, &format!("episodes[{i}]")).ok()).collect()
    }

    pub fn condition(&self, key: &str) -> Option<(usize, &Condition)> {
        self.conditions.iter().enumerate().find(|(_, c)| c.key == key)
    }

    /// A text of the protocol as safe HTML.
    pub fn html(&self, text: &str) -> String {
        super::markdown::render(text, self.text_format == TextFormat::Html)
    }

    /// What the participant calls the partner in condition number `i`.
    pub fn partner_name(&self, i: usize) -> String {
        match self.partner {
            PartnerNames::YourPartner => "your partner".into(),
            PartnerNames::Letters => format!("partner {}", (b'A' + (i % 26) as u8) as char),
        }
    }
}

/// A path on the page's own server, an https:// URL, or http:// to this machine.
fn is_server_url(url: &str) -> bool {
    let ok = (url.starts_with('/') && !url.starts_with("//")) || url.starts_with("https://") || is_local_http(url);
    ok && !url.chars().any(|c| c.is_whitespace())
}

/// http:// to this machine (a lab's own collector while testing).
fn is_local_http(url: &str) -> bool {
    ["http://127.0.0.1", "http://localhost"].iter().any(|h| url.strip_prefix(h).is_some_and(|r| r.is_empty() || r.starts_with([':', '/'])))
}

fn unknown_keys(v: &serde_json::Value, field: &str, known: &[&str]) -> Result<(), ProtocolError> {
    if let Some(o) = v.get(field).and_then(|x| x.as_object()) {
        if let Some(k) = o.keys().find(|k| !known.contains(&k.as_str())) {
            return Err(bad(field, format!("unknown field `{k}`, expected one of {}", known.join(", "))));
        }
    }
    Ok(())
}

fn unknown_list_keys(v: &serde_json::Value, field: &str, known: &[&str]) -> Result<(), ProtocolError> {
    for (i, x) in v.get(field).and_then(|x| x.as_array()).into_iter().flatten().enumerate() {
        unknown_keys(&serde_json::json!({ "x": x }), "x", known).map_err(|e| bad(format!("{field}[{i}]"), e.why))?;
    }
    Ok(())
}

/// A test-set id or apartment + task + seed, checked.
pub fn resolve(e: &EpisodeRef, field: &str) -> Result<ResolvedEpisode, ProtocolError> {
    match (e.test, e.apartment, e.task, e.seed) {
        (Some(id), None, None, None) => {
            let set: Vec<crate::eval::testset::TestEntry> = serde_json::from_str(crate::eval::testset::Split::Test.data()).map_err(|x| bad(field, x.to_string()))?;
            let t = set.into_iter().find(|t| t.id == id).ok_or_else(|| bad(format!("{field}.test"), format!("no test episode {id}: ids are 0–99")))?;
            Ok(ResolvedEpisode { id: format!("test:{id}"), apartment: Some(t.apartment), task: t.task, seed: t.seed, json: None })
        }
        (None, Some(a), Some(task), Some(seed)) => {
            if a >= crate::world::canonical::COUNT {
                return Err(bad(format!("{field}.apartment"), format!("no apartment {a}: ids are 0–{}", crate::world::canonical::COUNT - 1)));
            }
            if seed > u32::MAX as u64 {
                return Err(bad(format!("{field}.seed"), "must fit in 32 bits (as on the page)"));
            }
            Ok(ResolvedEpisode { id: format!("a{a}/{}/{seed}", task.name()), apartment: Some(a), task, seed, json: None })
        }
        _ => Err(bad(field, "give either {\"test\": id} or {\"apartment\", \"task\", \"seed\"}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn minimal() -> serde_json::Value {
        serde_json::json!({
            "format": PROTOCOL_FORMAT, "study_id": "s1", "consent": "Agree?", "debrief": "Thanks",
            "trials_per_participant": 4
        })
    }

    fn check(v: serde_json::Value) -> Result<Protocol, ProtocolError> {
        Protocol::parse(&v.to_string())
    }

    #[test]
    fn the_defaults_are_the_papers_design() {
        let p = check(minimal()).unwrap();
        let keys: Vec<&str> = p.conditions.iter().map(|c| c.key.as_str()).collect();
        assert_eq!(keys, ["alone", "nopa", "hp_gpn", "hp_rg"]);
        let eps = p.resolved_episodes();
        assert_eq!(eps.len(), 10);
        assert_eq!(eps[0].id, "test:0");
        // Test episode 22 is the first put_dishwasher one (blocks of 22/22/21/16/19).
        assert_eq!(eps[2].task, TaskType::PutDishwasher);
        assert_eq!(eps[8].task, TaskType::WatchTv);
        assert_eq!(p.sinks, vec![Sink::Download]);
        assert_eq!(p.max_steps, MAX_STEPS);
    }

    #[test]
    fn errors_name_the_field_and_why() {
        let cases: Vec<(serde_json::Value, &str)> = vec![
            (serde_json::json!({"format": "nopa-protocol/9"}), "format"),
            (serde_json::json!({"study_id": "has space"}), "study_id"),
            (serde_json::json!({"conditions": [{"key": "a", "helper": "nopa", "options": {"k": 0}}]}), "conditions[0].options"),
            (serde_json::json!({"conditions": [{"key": "a", "helper": "hp_rg", "options": {"k": 5}}]}), "conditions[0].options"),
            (serde_json::json!({"conditions": [{"key": "a", "helper": "none"}, {"key": "a", "helper": "nopa"}]}), "conditions[1].key"),
            (serde_json::json!({"episodes": [{"test": 100}]}), "episodes[0].test"),
            (serde_json::json!({"episodes": [{"test": 1, "seed": 3}]}), "episodes[0]"),
            (serde_json::json!({"trials_per_participant": 11}), "trials_per_participant"),
            (serde_json::json!({"practice": {"episode": {"test": 5}, "condition": "oops"}}), "practice.condition"),
            (serde_json::json!({"questions": [{"kind": "likert", "id": "h", "text": "x", "min": 7, "max": 1}]}), "questions[0]"),
            (serde_json::json!({"sinks": [{"kind": "post", "url": "javascript:alert(1)"}]}), "sinks[0].url"),
            (serde_json::json!({"max_steps": 0}), "max_steps"),
            (serde_json::json!({"consent": "  "}), "consent"),
        ];
        for (patch, field) in cases {
            let mut v = minimal();
            for (k, x) in patch.as_object().unwrap() {
                v[k] = x.clone();
            }
            let e = check(v).expect_err(field);
            assert_eq!(e.field, field, "{e}");
            assert!(!e.why.is_empty());
        }
    }

    #[test]
    fn a_helper_role_condition_names_its_main_and_no_helper() {
        let with = |conds: serde_json::Value| {
            let mut v = minimal();
            v["conditions"] = conds;
            v["trials_per_participant"] = 2.into();
            check(v)
        };
        let p = with(serde_json::json!([
            {"key": "alone", "helper": "none"},
            {"key": "help_planner", "role": "helper", "main": "planner"},
            {"key": "help_noisy", "role": "helper", "main": "boltzmann:10", "helper": "none", "guess": true},
            {"key": "nopa", "helper": "nopa", "role": "main"}
        ]))
        .unwrap();
        let c = &p.conditions;
        assert_eq!((c[1].role, c[1].main, c[1].helper, c[1].guess), (Role::Helper, Some(MainKind::Planner), HelperKind::None, false));
        assert_eq!((c[2].main, c[2].guess), (Some(MainKind::Boltzmann { temperature: 10.0 }), true));
        assert_eq!((c[3].role, c[3].main), (Role::Main, None));
        assert!(c[0].alone() && !c[1].alone() && !c[3].alone());
        assert_eq!(c[1].describe(), "the participant helps the built-in planner as the main agent, without seeing its goal");
        assert_eq!(c[2].describe(), "the participant helps the noisy main 'boltzmann:10' (docs/mains.md) as the main agent, without seeing its goal; asked to guess its goal");
        assert_eq!(c[0].describe(), "the participant plays the main agent alone");
        assert_eq!(c[3].describe(), "the participant plays the main agent, helped by NOPA");
        // Written back, a main-role condition keeps its old form, a helper-role one its fields.
        let back = serde_json::to_value(&p.conditions).unwrap();
        let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(&back[3]), ["helper", "key", "options"]);
        assert_eq!(keys(&back[2]), ["guess", "helper", "key", "main", "options", "role"]);
        assert_eq!((back[2]["role"].as_str(), back[2]["main"].as_str(), back[2]["helper"].as_str()), (Some("helper"), Some("boltzmann:10"), Some("none")));
        assert_eq!(Protocol::parse(&serde_json::to_string(&p).unwrap()).unwrap(), p);

        let fails = |conds: serde_json::Value, field: &str, says: &str| {
            let e = with(conds).expect_err(field);
            assert_eq!(e.field, field, "{e}");
            assert!(e.why.contains(says), "{e}");
        };
        fails(serde_json::json!([{"key": "h", "role": "helper", "main": "planner", "helper": "nopa"}]), "conditions[0].helper", "absent or \"none\"");
        fails(serde_json::json!([{"key": "a", "helper": "none"}, {"key": "h", "role": "helper"}]), "conditions[1].main", "missing");
        fails(serde_json::json!([{"key": "h", "role": "helper", "main": "external"}]), "conditions[0].main", "nobody chooses");
        fails(serde_json::json!([{"key": "n", "helper": "nopa", "main": "planner"}]), "conditions[0].main", "for \"role\": \"helper\" only");
        fails(serde_json::json!([{"key": "n", "helper": "nopa", "guess": true}]), "conditions[0].guess", "helper seat");
        fails(serde_json::json!([{"key": "n"}]), "conditions[0].helper", "missing");
        fails(serde_json::json!([{"key": "n", "role": "main"}]), "conditions[0].helper", "missing");
        // A bad main or role is the schema's error, naming the value.
        let e = with(serde_json::json!([{"key": "h", "role": "helper", "main": "boltzmann:0"}])).unwrap_err();
        assert!(e.why.contains("temperature 0"), "{e}");
        let e = with(serde_json::json!([{"key": "h", "role": "watcher", "main": "planner"}])).unwrap_err();
        assert!(e.why.contains("watcher"), "{e}");
    }

    #[test]
    fn unknown_fields_and_helpers_are_refused_by_name() {
        let mut v = minimal();
        v["colour"] = "red".into();
        assert!(check(v).unwrap_err().why.contains("colour"));
        let mut v = minimal();
        v["conditions"] = serde_json::json!([{"key": "x", "helper": "superbot"}]);
        assert!(check(v).unwrap_err().why.contains("superbot"));
        let mut v = minimal();
        v["questions"] = serde_json::json!([{"kind": "text", "id": "a", "text": "?", "colour": 1}]);
        let e = check(v).unwrap_err();
        assert_eq!(e.field, "questions[0]");
        assert!(e.why.contains("colour"));
    }

    #[test]
    fn texts_render_safely_in_either_format() {
        let p = check(minimal()).unwrap();
        assert_eq!(p.html("**Agree**? <b>x</b>"), "<p><strong>Agree</strong>? &lt;b&gt;x&lt;/b&gt;</p>\n");
        let mut v = minimal();
        v["text_format"] = "html".into();
        let p = check(v).unwrap();
        assert_eq!(p.html("<p>Agree? <b>x</b></p><script>y</script>"), "<p>Agree? <b>x</b></p>&lt;script&gt;y&lt;/script&gt;");
    }

    #[test]
    fn the_completion_link_fills_the_study_links_fields() {
        let mut v = minimal();
        v["completion"] = serde_json::json!({"url": "https://app.prolific.com/submissions/complete?cc=C1A2B3&pid={PROLIFIC_PID}&s={SESSION_ID}"});
        let p = check(v.clone()).unwrap();
        let c = p.completion.as_ref().unwrap();
        assert_eq!(c.fields(), vec!["PROLIFIC_PID", "SESSION_ID"]);
        assert_eq!(c.label, "Finish the study");
        let params: std::collections::BTreeMap<String, String> = [("PROLIFIC_PID", "5f1a"), ("SESSION_ID", "a b&c")].iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        // A value is percent-encoded, so it cannot add parameters of its own.
        assert_eq!(c.link(&params).unwrap(), "https://app.prolific.com/submissions/complete?cc=C1A2B3&pid=5f1a&s=a%20b%26c");
        let e = c.link(&params.into_iter().filter(|(k, _)| k != "SESSION_ID").collect()).unwrap_err();
        assert!(e.contains("{SESSION_ID}") && e.contains("'SESSION_ID'"), "{e}");
        for (url, why) in [
            ("http://example.org/done", "https://"),
            ("javascript:alert(1)", "https://"),
            ("https://x.org/?a={PID", "without its '}'"),
            ("https://x.org/?a={P ID}", "https://"),
            ("https://x.org/?a={P/ID}", "field {P/ID}"),
        ] {
            v["completion"] = serde_json::json!({ "url": url });
            let e = check(v.clone()).unwrap_err();
            assert_eq!(e.field, "completion.url", "{url}");
            assert!(e.why.contains(why), "{url}: {}", e.why);
        }
        v["completion"] = serde_json::json!({"url": "http://127.0.0.1:8080/done"});
        assert!(check(v.clone()).is_ok());
        v["completion"] = serde_json::json!({"url": "http://127.0.0.1.evil.org/done"});
        assert!(check(v).is_err());
    }

    #[test]
    fn the_latin_square_needs_enough_episodes() {
        let mut v = minimal();
        v["episodes"] = serde_json::json!([{"test": 0}, {"test": 1}, {"test": 2}, {"test": 3}, {"test": 4}]);
        v["trials_per_participant"] = 5.into();
        // 4 conditions × ⌈5/4⌉ = 8 > 5 episodes.
        assert_eq!(check(v.clone()).unwrap_err().field, "trials_per_participant");
        v["assignment"] = serde_json::json!({"scheme": "seeded", "seed": 3});
        assert!(check(v).is_ok());
    }

    #[test]
    fn the_shipped_paper_protocol_is_valid() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/protocols/paper.json")).unwrap();
        let p = Protocol::parse(&text).unwrap();
        assert_eq!(p.trials_per_participant, 4);
        assert_eq!(p.episodes.len(), 10);
        assert_eq!(p.conditions.len(), 4);
    }
}
