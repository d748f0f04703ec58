//! The thin wasm-bindgen layer (`Raw*`, as in rapier.js). Values cross as plain JSON-
//! compatible objects; errors as JS `Error`s whose message names what is wrong. The
//! typed, documented TypeScript facade over this lives in `www/core/nopa.ts`.

use crate::agents::{defaults, HelperEntry, HelperKind, OPTIONS, REGISTRY};
use crate::session::{Entity, Session};
use crate::task::{Episode, TaskType};
use crate::world::{canonical, Action};
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// The canonical apartments: `[{id, name, split}]`.
#[wasm_bindgen(js_name = rawApartments)]
pub fn raw_apartments() -> Result<JsValue, JsError> {
    to_js(&canonical::list())
}

/// The helper registry: `[{kind, key, label, description, family, reads_goal, options,
/// defaults}]`, NOPA first (the page's menu and Teach card read it).
#[wasm_bindgen(js_name = rawHelpers)]
pub fn raw_helpers() -> Result<JsValue, JsError> {
    let v: Vec<_> = REGISTRY.iter().map(|h| HelperEntry { info: *h, defaults: defaults(h.kind) }).collect();
    to_js(&v)
}

/// Every helper option with its label, description and accepted range.
#[wasm_bindgen(js_name = rawOptions)]
pub fn raw_options() -> Result<JsValue, JsError> {
    to_js(&OPTIONS)
}

/// Planner latency in this wasm instance: `{main_us: [...], helper_us: [...]}` per call
/// over states of the first test episodes (for the benchmark page; never asserted).
#[wasm_bindgen(js_name = rawBenchPlanner)]
pub fn raw_bench_planner(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::planner_samples(episodes as usize, now_us).map_err(|e| JsError::new(&e))?)
}

/// GPN latency in this wasm instance: microseconds per forward pass + K-goal sampling.
#[wasm_bindgen(js_name = rawBenchGpn)]
pub fn raw_bench_gpn(episodes: u32, k: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::gpn_samples(episodes as usize, k as usize, now_us).map_err(|e| JsError::new(&e))?)
}

/// NOPA decision latency in this wasm instance: microseconds per helper decision over
/// the first test episodes (for the benchmark page; never asserted).
#[wasm_bindgen(js_name = rawBenchNopa)]
pub fn raw_bench_nopa(episodes: u32) -> Result<JsValue, JsError> {
    to_js(&crate::bench_common::nopa_samples(episodes as usize, now_us).map_err(|e| JsError::new(&e))?)
}

/// `performance.now()` in microseconds (window or worker); 0 if unavailable.
pub(crate) fn now_us() -> f64 {
    use wasm_bindgen::JsCast;
    let g = js_sys::global();
    js_sys::Reflect::get(&g, &"performance".into())
        .ok()
        .and_then(|p| {
            let f: js_sys::Function = js_sys::Reflect::get(&p, &"now".into()).ok()?.dyn_into().ok()?;
            f.call0(&p).ok()?.as_f64()
        })
        .map_or(0.0, |ms| ms * 1000.0)
}

/// The task types: `[{id, title}]`.
#[wasm_bindgen(js_name = rawTasks)]
pub fn raw_tasks() -> Result<JsValue, JsError> {
    let v: Vec<_> = TaskType::ALL.iter().map(|t| t.info()).collect();
    to_js(&v)
}

/// The task id a name stands for (code or paper name, any case, spaces or hyphens for
/// underscores, as the CLI reads it), or `null`.
#[wasm_bindgen(js_name = rawParseTask)]
pub fn raw_parse_task(name: &str) -> Option<String> {
    TaskType::parse(name).map(|t| t.name().to_string())
}

/// Reads and validates a study protocol (the same code as `owah protocol check`);
/// returns `{protocol, consent_html, instructions_html, debrief_html}` (the texts as safe
/// HTML, from Markdown or whitelisted HTML) or throws
/// "protocol: FIELD: why".
#[wasm_bindgen(js_name = rawProtocol)]
pub fn raw_protocol(json: &str) -> Result<JsValue, JsError> {
    let p = crate::study::Protocol::parse(json).map_err(|e| JsError::new(&e.to_string()))?;
    let instructions: Vec<(String, String)> = p.instructions.iter().map(|i| (i.title.clone(), p.html(&i.body))).collect();
    to_js(&serde_json::json!({
        "consent_html": p.html(&p.consent),
        "instructions_html": instructions,
        "debrief_html": p.html(&p.debrief),
        "slots": p.slots(),
        "assignment_note": p.assignment_note(),
        "protocol": p,
    }))
}

/// Each collector of the protocol (POST sinks, assign server) that the page at
/// `page_origin` could not reach under its Content-Security-Policy `policy`, named with
/// its field and origin; empty when all can.
#[wasm_bindgen(js_name = rawBlockedCollectors)]
pub fn raw_blocked_collectors(protocol: &str, policy: &str, page_origin: &str) -> Result<Vec<String>, JsError> {
    let p = crate::study::Protocol::parse(protocol).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(p.blocked_collectors(policy, page_origin))
}

/// The slot (participant number) for a new participant from the counts kept in JATOS's
/// batch session (`entries`: a JSON array of `SlotEntry`), by the protocol's cut-off.
#[wasm_bindgen(js_name = rawNextSlot)]
pub fn raw_next_slot(protocol: &str, entries: &str, now_ms: f64) -> Result<u32, JsError> {
    use crate::study::balance;
    let p = crate::study::Protocol::parse(protocol).map_err(|e| JsError::new(&e.to_string()))?;
    let slots = p.slots().ok_or_else(|| JsError::new("the seeded scheme has no rows to balance"))?;
    let entries: Vec<balance::SlotEntry> = serde_json::from_str(entries).map_err(|e| JsError::new(&format!("the batch session's counts: {e}")))?;
    let cutoff = p.assign.as_ref().map_or(balance::DEFAULT_CUTOFF_MINUTES, |a| a.cutoff_minutes);
    Ok(balance::next_slot(slots, &entries, now_ms, cutoff as f64 * 60_000.0))
}

/// What a new session may do when the participant has other sessions (`others`: a JSON
/// array of their `complete` flags), by the protocol's `repeats` rule.
#[wasm_bindgen(js_name = rawSecondSession)]
pub fn raw_second_session(protocol: &str, others: &str) -> Result<JsValue, JsError> {
    let p = crate::study::Protocol::parse(protocol).map_err(|e| JsError::new(&e.to_string()))?;
    let others: Vec<bool> = serde_json::from_str(others).map_err(|e| JsError::new(&format!("others: {e}")))?;
    to_js(&crate::study::balance::second_session(p.repeats, &others))
}

/// The debrief's completion link with its `{NAME}` fields filled from the study link's
/// query parameters (`query`: a JSON array of `[name, value]`); `null` when the protocol
/// has none; throws naming a field the link does not carry.
#[wasm_bindgen(js_name = rawCompletionLink)]
pub fn raw_completion_link(protocol: &str, query: &str) -> Result<Option<String>, JsError> {
    let p = crate::study::Protocol::parse(protocol).map_err(|e| JsError::new(&e.to_string()))?;
    let pairs: Vec<(String, String)> = serde_json::from_str(query).map_err(|e| JsError::new(&format!("query: {e}")))?;
    // The first value of a parameter given twice, as URLSearchParams.get reads it.
    let mut params = std::collections::BTreeMap::new();
    for (k, v) in pairs {
        params.entry(k).or_insert(v);
    }
    p.completion.map(|c| c.link(&params)).transpose().map_err(|e| JsError::new(&e))
}

/// A participant's sequence: `{participant, number, trials: TrialPlan[]}`. `id` is taken
/// as given or refused (the error says why); `number` overrides the one derived from it.
#[wasm_bindgen(js_name = rawAssign)]
pub fn raw_assign(protocol: &str, id: &str, number: Option<f64>) -> Result<JsValue, JsError> {
    let p = crate::study::Protocol::parse(protocol).map_err(|e| JsError::new(&e.to_string()))?;
    let participant = crate::study::sanitize_participant(id).map_err(|e| JsError::new(&e))?;
    let n = match number {
        Some(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 4_294_967_296.0 => x as u64,
        Some(x) => return Err(JsError::new(&format!("participant number {x}: use a whole number from 0 to 4294967295"))),
        None => crate::study::participant_number(&participant),
    };
    to_js(&serde_json::json!({ "participant": participant, "number": n, "trials": crate::study::assign(&p, n) }))
}

/// A jsPsych trial's parameters (JSON) checked and read into the `TrialPlan` that
/// `RawGame.forTrial` starts; throws "jsPsychOwah: parameter 'NAME': why".
#[wasm_bindgen(js_name = rawTrialPlan)]
pub fn raw_trial_plan(params: &str, trial_index: u32) -> Result<JsValue, JsError> {
    let plan = crate::study::trial_params::trial_plan(params, trial_index).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&plan)
}

/// Rows (a JSON array of `Row`) as CSV with jsPsych-style columns.
#[wasm_bindgen(js_name = rawRowsCsv)]
pub fn raw_rows_csv(rows_json: &str) -> Result<String, JsError> {
    let rows: Vec<crate::study::Row> = serde_json::from_str(rows_json).map_err(|e| JsError::new(&format!("rows: {e}")))?;
    Ok(crate::study::to_csv(&rows))
}

/// A clicked entity: `kind` is "room", "furniture" or "object".
fn entity(kind: &str, id: u16) -> Result<Entity, JsError> {
    serde_json::from_value(serde_json::json!({"kind": kind, "id": id}))
        .map_err(|_| JsError::new(&format!("unknown entity kind '{kind}': use room, furniture or object")))
}

/// One interactive episode.
#[wasm_bindgen]
pub struct RawGame {
    s: Session,
}

#[wasm_bindgen]
impl RawGame {
    /// Samples the episode (apartment id, task name, seed) and starts it.
    #[wasm_bindgen(constructor)]
    pub fn new(apartment: u32, task: &str, seed: u32) -> Result<RawGame, JsError> {
        RawGame::with_helper(apartment, task, seed, "none")
    }

    /// As `new`, with a helper by its method key (see `rawHelpers`).
    #[wasm_bindgen(js_name = withHelper)]
    pub fn with_helper(apartment: u32, task: &str, seed: u32, helper: &str) -> Result<RawGame, JsError> {
        RawGame::with_options(apartment, task, seed, helper, "{}")
    }

    /// As `withHelper`, with NOPA-family settings as JSON: k, t_prop, w_r, w_c, w_m,
    /// sims, threshold, inverse_planning, return_edges, offer_edges, uniform.
    #[wasm_bindgen(js_name = withOptions)]
    pub fn with_options(apartment: u32, task: &str, seed: u32, helper: &str, options: &str) -> Result<RawGame, JsError> {
        let kind = HelperKind::parse(helper).ok_or_else(|| JsError::new(&HelperKind::unknown(helper)))?;
        let opts = crate::agents::HelperOptions::from_json(options).map_err(|e| JsError::new(&e))?;
        let ep = crate::wasm_raw::sample_episode(apartment, task, seed).map_err(|e| JsError::new(&e))?;
        let s = Session::with_options(ep, kind, seed as u64, opts).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(RawGame { s })
    }

    /// A person plays the helper seat (`chooseHelper`) beside `main` as the main agent:
    /// "planner" or a noisy main ("boltzmann[:T]", "distracted[:p]", "human[:T,p]",
    /// docs/mains.md). Draw it from `helperView`, which carries no goal.
    #[wasm_bindgen(js_name = asHelper)]
    pub fn as_helper(apartment: u32, task: &str, seed: u32, main: &str) -> Result<RawGame, JsError> {
        let main = crate::rollout::MainKind::parse(main).map_err(|e| JsError::new(&e))?;
        if !main.autonomous() {
            return Err(JsError::new("main: the helper seat needs a main agent that plays by itself: planner, boltzmann[:T], distracted[:p] or human[:T,p]"));
        }
        let ep = crate::wasm_raw::sample_episode(apartment, task, seed).map_err(|e| JsError::new(&e))?;
        let cfg = crate::rollout::RolloutConfig { seed: seed as u64, external_helper: true, ..Default::default() };
        let s = Session::start(&ep, cfg, main).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(RawGame { s })
    }

    /// A study trial (a `TrialPlan` as JSON): its episode, helper, options, rollout seed
    /// and step limit, in the participant's seat (`role`: a helper-role trial is drawn from
    /// `helperView`); every helper decision is timed (`helperMs`). `steps` (JSON
    /// `[{main, helper, hash}]`, the trial's stored step rows) are played on first, every
    /// action and hash checked: a trial resumed after a reload goes on with its own main
    /// agent and helper as they were.
    #[wasm_bindgen(js_name = forTrial)]
    pub fn for_trial(plan: &str, steps: Option<String>) -> Result<RawGame, JsError> {
        let t: crate::study::TrialPlan = serde_json::from_str(plan).map_err(|e| JsError::new(&format!("trial: {e}")))?;
        let mut s = t.session().map_err(|e| JsError::new(&format!("trial: {e}")))?;
        s.set_clock(now_us);
        if let Some(json) = steps {
            let steps: Vec<crate::session::RecordedStep> = serde_json::from_str(&json).map_err(|e| JsError::new(&format!("trial: the stored steps: {e}")))?;
            s.replay_steps(&steps).map_err(|e| JsError::new(&format!("trial: the stored steps do not replay: {e}")))?;
        }
        Ok(RawGame { s })
    }

    /// What the built-in planner would do next as the main agent: `{entity, choice}` (the
    /// entity to click and the menu choice there), or `null`. For simulated participants.
    pub fn suggest(&self, seed: u32) -> Result<JsValue, JsError> {
        match self.s.suggest(seed as u64) {
            Some((entity, choice)) => to_js(&serde_json::json!({ "entity": entity, "choice": choice })),
            None => Ok(JsValue::NULL),
        }
    }

    /// The helper's decision time at the last step in ms, if timed.
    #[wasm_bindgen(js_name = helperMs)]
    pub fn helper_ms(&self) -> Option<f64> {
        self.s.helper_us().map(|us| us / 1000.0)
    }

    /// The belief's three most supported predicates `[[text, share]]` after the last step.
    #[wasm_bindgen(js_name = beliefTop3)]
    pub fn belief_top3(&self) -> Result<JsValue, JsError> {
        let top: Vec<(String, f64)> = self.s.belief_summary().map(|b| b.top.into_iter().take(3).collect()).unwrap_or_default();
        to_js(&top)
    }

    /// Replays an exported recording (as `recordingJson` writes it), checking every
    /// state hash; `upto` stops after that many steps. Throws, naming the first step
    /// that differs, if the recording does not replay.
    #[wasm_bindgen(js_name = fromRecording)]
    pub fn from_recording(json: &str, upto: Option<u32>) -> Result<RawGame, JsError> {
        let rec = crate::session::Recording::parse(json).map_err(|e| JsError::new(&e))?;
        let mut s = Session::replay(&rec, upto.map(|n| n as usize)).map_err(|e| JsError::new(&e))?;
        s.set_clock(now_us);
        Ok(RawGame { s })
    }

    /// The episode so far as JSON: episode, helper, seed, options, per-step joint
    /// actions, state hashes and belief summaries.
    #[wasm_bindgen(js_name = recordingJson)]
    pub fn recording_json(&self) -> Result<String, JsError> {
        let rec = self.s.recording().map_err(|e| JsError::new(&e))?;
        serde_json::to_string(&rec).map_err(|e| JsError::new(&format!("recording: {e}")))
    }

    /// Undoes the visitor's last choice exactly (world, both policies, the helper's
    /// belief): a whole walk, or one action; one step in watch mode. Returns the step now.
    #[wasm_bindgen(js_name = stepBack)]
    pub fn step_back(&mut self) -> u32 {
        self.s.step_back_choice();
        self.s.state().step
    }

    /// The helper's belief panel (posterior, particles, chosen edge), or `null`.
    pub fn belief(&self) -> Result<JsValue, JsError> {
        match self.s.belief_view() {
            Some(b) => to_js(&b),
            None => Ok(JsValue::NULL),
        }
    }

    /// The helper's event log from entry `from` on: `[{step, text}]`.
    pub fn log(&self, from: u32) -> Result<JsValue, JsError> {
        to_js(&self.s.log().get(from as usize..).unwrap_or(&[]))
    }

    /// The belief's F1 against the true goal after each step (teacher view).
    pub fn f1(&self) -> Vec<f64> {
        self.s.f1_series().to_vec()
    }

    /// Watch mode: the built-in planner plays the main agent (on) or the visitor does (off).
    #[wasm_bindgen(js_name = setAutopilot)]
    pub fn set_autopilot(&mut self, on: bool) {
        self.s.set_autopilot(on);
    }

    /// Starts an episode from its JSON (as `episodeJson` writes it).
    #[wasm_bindgen(js_name = fromEpisodeJson)]
    pub fn from_episode_json(json: &str) -> Result<RawGame, JsError> {
        let ep: Episode = serde_json::from_str(json).map_err(|e| JsError::new(&format!("episode file: {e}")))?;
        Ok(RawGame { s: Session::new(ep).map_err(|e| JsError::new(&e.to_string()))? })
    }

    /// Everything to draw for the main agent's seat, goal included (see `View` in
    /// `src/session/view.rs`).
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.view())
    }

    /// What the helper seat is shown: the scene and the main agent's actions in words,
    /// no goal (`HelperView` in `src/session/view.rs`).
    #[wasm_bindgen(js_name = helperView)]
    pub fn helper_view(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.helper_view())
    }

    /// The goal in words once the episode is over (the helper seat's end card), else `null`.
    #[wasm_bindgen(js_name = revealedGoal)]
    pub fn revealed_goal(&self) -> Option<String> {
        self.s.revealed_goal()
    }

    /// What helper policy `kind` (default settings, its RNG seeded from rollout seed `seed`)
    /// would do now in the helper seat, watching every step so far (`Session::suggest_helper`
    /// in `src/session/shadow.rs`): a simulated participant's next choice. `null` once the
    /// episode is over; throws for an unknown kind.
    /// With `epsilon` (a probability), a wait instead of the policy's choice that often: a
    /// noisy simulated helper (`Session::simulated_helper`, drawn from the seed and the step).
    #[wasm_bindgen(js_name = suggestHelper)]
    pub fn suggest_helper(&mut self, kind: &str, seed: u32, epsilon: Option<f64>) -> Result<JsValue, JsError> {
        let k = HelperKind::parse(kind).ok_or_else(|| JsError::new(&format!("suggestHelper: {}", HelperKind::unknown(kind))))?;
        to_js(&self.s.simulated_helper(k, seed as u64, epsilon.unwrap_or(0.0)).map_err(|e| JsError::new(&format!("suggestHelper: {e}")))?)
    }

    /// What a guess of the goal may be composed of in this episode: `{classes, containers}`
    /// (`GuessOptions` in `src/session/guess.rs`; the scene's, never the goal's).
    #[wasm_bindgen(js_name = guessOptions)]
    pub fn guess_options(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.guess_options())
    }

    /// Checks a guess (a `Goal` as JSON) as a study's rows check it, without scoring it:
    /// throws naming the predicate that could not be one of this scene's goals.
    #[wasm_bindgen(js_name = checkGuess)]
    pub fn check_guess(&self, goal_json: &str) -> Result<(), JsError> {
        let goal: crate::task::Goal = serde_json::from_str(goal_json).map_err(|e| JsError::new(&format!("guess: {e}")))?;
        self.s.check_guess(&goal).map_err(|e| JsError::new(&e))
    }

    /// The guesses given during the episode (`[{step, goal}]` as JSON), each with its F1
    /// against the true goal (`Guess[]`); throws while the episode goes on, since the F1
    /// derives from the goal.
    #[wasm_bindgen(js_name = scoreGuesses)]
    pub fn score_guesses(&self, guesses_json: &str) -> Result<JsValue, JsError> {
        let guesses: Vec<crate::study::GuessAt> = serde_json::from_str(guesses_json).map_err(|e| JsError::new(&format!("guesses: {e}")))?;
        to_js(&crate::study::score_guesses(&self.s, guesses).map_err(|e| JsError::new(&e))?)
    }

    /// After the end of a helper-seat episode, what NOPA believed and would have done at
    /// each step where the visitor chose (`BeliefPoint[]`, `src/session/replay.rs`);
    /// throws before the end.
    #[wasm_bindgen(js_name = beliefReplay)]
    pub fn belief_replay(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.belief_replay().map_err(|e| JsError::new(&e))?)
    }

    /// Choices of the helper seat for a clicked entity (as `options`).
    #[wasm_bindgen(js_name = helperOptions)]
    pub fn helper_options(&self, kind: &str, id: u16) -> Result<JsValue, JsError> {
        to_js(&self.s.helper_options(entity(kind, id)?))
    }

    /// Queues one of the offered actions for the helper seat (`{type: "noop"}` waits a
    /// step); throws if it cannot be done now or a helper policy plays the seat.
    #[wasm_bindgen(js_name = chooseHelper)]
    pub fn choose_helper(&mut self, action: JsValue) -> Result<(), JsError> {
        let a: Action = serde_wasm_bindgen::from_value(action).map_err(|e| JsError::new(&format!("not an action: {e}")))?;
        self.s.choose_helper(a).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Choices for a clicked entity: `kind` is "room", "furniture" or "object".
    pub fn options(&self, kind: &str, id: u16) -> Result<JsValue, JsError> {
        to_js(&self.s.options(entity(kind, id)?))
    }

    /// Queues one of the offered actions for the main agent; throws if it cannot be done now.
    pub fn choose(&mut self, action: JsValue) -> Result<(), JsError> {
        let a: Action = serde_wasm_bindgen::from_value(action).map_err(|e| JsError::new(&format!("not an action: {e}")))?;
        self.s.choose(a).map_err(|e| JsError::new(&e.to_string()))
    }

    pub fn cancel(&mut self) {
        self.s.cancel();
    }

    /// Every step played so far, oldest first: both agents' actions, what came of them and
    /// the state hash after (nothing of the goal, so the helper seat has it too: its links
    /// carry the helper's actions).
    pub fn history(&self) -> Result<JsValue, JsError> {
        to_js(&self.s.history())
    }

    /// Plays one step if an action is queued; returns the step record or `null`.
    pub fn tick(&mut self) -> Result<JsValue, JsError> {
        match self.s.tick() {
            Some(r) => to_js(r),
            None => Ok(JsValue::NULL),
        }
    }

    pub fn busy(&self) -> bool {
        self.s.busy()
    }

    pub fn hash(&self) -> String {
        self.s.state().hash_hex()
    }

    #[wasm_bindgen(js_name = episodeJson)]
    pub fn episode_json(&self) -> Result<String, JsError> {
        serde_json::to_string(self.s.episode()).map_err(|e| JsError::new(&format!("episode: {e}")))
    }
}
