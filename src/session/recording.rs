//! Exported episodes: a recording replays exactly, checking every state hash.

use super::{BeliefSummary, Session};
use crate::agents::{HelperKind, HelperOptions};
use crate::task::Episode;
use crate::world::Action;
use serde::{Deserialize, Serialize};

impl Session {
    pub fn options_used(&self) -> &HelperOptions {
        &self.now.config().options
    }

    /// The episode so far as a replayable recording.
    pub fn recording(&self) -> Result<Recording, String> {
        Ok(Recording {
            format: RECORDING_FORMAT.into(),
            helper: self.helper_kind(),
            helper_seed: self.seed(),
            // Every setting, defaults included: the recording replays after a default changes.
            options: self.options_used().over(&crate::agents::defaults(self.helper_kind())),
            apartment: self.episode().apartment_id,
            task: self.episode().task,
            seed: self.episode().seed,
            max_steps: (self.max_steps() != crate::task::MAX_STEPS).then_some(self.max_steps()),
            external_helper: self.external_helper(),
            episode_json: serde_json::to_string(self.episode()).map_err(|e| format!("recording: the episode does not serialise: {e}"))?,
            steps: self
                .history
                .iter()
                .zip(self.beliefs.iter().chain(std::iter::repeat(&None)))
                .map(|(r, b)| RecordedStep { main: r.actions[0], helper: r.actions[1], hash: r.hash.clone(), belief: b.clone() })
                .collect(),
        })
    }

    /// Replays a recording: the main agent's actions are taken from it, the helper
    /// decides again, and every state hash must match (the error names the first step
    /// that differs). `upto` stops early (stepping back).
    pub fn replay(rec: &Recording, upto: Option<usize>) -> Result<Session, String> {
        if rec.format != RECORDING_FORMAT {
            return Err(format!("recording: format '{}' is not '{RECORDING_FORMAT}'", rec.format));
        }
        rec.options.validate()?;
        let ep: Episode = serde_json::from_str(&rec.episode_json).map_err(|e| format!("recording: episode_json: {e}"))?;
        let mut options = rec.options.clone();
        // Recordings made before ε existed filtered by hard rejection, its ε = 0; newer
        // ones store every setting, ε included.
        if options.epsilon.is_none() && rec.helper.takes("epsilon") {
            options.epsilon = Some(0.0);
        }
        let cfg = crate::rollout::RolloutConfig {
            helper: rec.helper,
            seed: rec.helper_seed,
            options,
            max_steps: rec.max_steps.unwrap_or(crate::task::MAX_STEPS),
            external_helper: rec.external_helper,
            ..Default::default()
        };
        let mut s = Session::start(&ep, cfg, crate::rollout::MainKind::External).map_err(|e| format!("recording: {e}"))?;
        let n = upto.unwrap_or(rec.steps.len()).min(rec.steps.len());
        s.replay_steps(&rec.steps[..n]).map_err(|e| format!("recording: {e}"))?;
        Ok(s)
    }

    /// Plays `steps` (each step's two actions and its state hash, as a study's step rows
    /// keep them) on from where this session is: a seat played from outside takes its
    /// recorded action, a seat played by a policy (the helper, or the helper seat's planner
    /// or noisy main) decides again, so a trial resumed after a reload goes on with every
    /// policy as it was. Each step's actions and hash must be the recorded ones (the error
    /// names the first step that differs).
    pub fn replay_steps(&mut self, steps: &[RecordedStep]) -> Result<(), String> {
        for st in steps {
            let n = self.state().step + 1;
            if self.finished() {
                return Err(format!("step {n}: the episode had already ended"));
            }
            if self.rollout().main_kind() == crate::rollout::MainKind::External {
                self.choose(st.main).map_err(|e| format!("step {n}: the main agent's action cannot be done: {e}"))?;
            }
            if self.external_helper() && self.state().step >= crate::task::WARMUP {
                self.replay_helper(st.helper).map_err(|e| format!("step {n}: {e}"))?;
            }
            let Some(r) = self.tick() else {
                return Err(format!("step {n}: no step could be played"));
            };
            if r.actions[0] != st.main {
                return Err(format!("step {n}: the main agent chose {:?}, the recorded step says {:?}", r.actions[0], st.main));
            }
            if r.actions[1] != st.helper {
                return Err(format!("step {n}: the helper chose {:?}, the recorded step says {:?}", r.actions[1], st.helper));
            }
            if r.hash != st.hash {
                return Err(format!("step {n}: state hash {} differs from the recorded {}", r.hash, st.hash));
            }
        }
        Ok(())
    }
}

/// The format tag of exported recordings.
pub const RECORDING_FORMAT: &str = "nopa-recording/1";

/// An exported episode: everything needed to replay it exactly.
#[derive(Clone, Debug, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct Recording {
    /// Always [`RECORDING_FORMAT`].
    pub format: String,
    pub helper: HelperKind,
    pub helper_seed: u64,
    #[serde(default)]
    pub options: HelperOptions,
    /// The canonical apartment, task and seed the episode was sampled from, for UIs.
    pub apartment: Option<u32>,
    pub task: crate::task::TaskType,
    pub seed: u64,
    /// The step limit when not the default (a study's trials may be shorter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub max_steps: Option<u32>,
    /// The episode file as text: its state holds 64-bit RNG words that JavaScript
    /// numbers cannot carry, and a string survives any JSON tool that re-saves the file.
    pub episode_json: String,
    /// A person (or a script) played the helper seat: replaying takes its actions from
    /// the recording, as it takes the main agent's.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub external_helper: bool,
    pub steps: Vec<RecordedStep>,
}

#[derive(Clone, Debug, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct RecordedStep {
    pub main: Action,
    pub helper: Action,
    /// State hash after the step.
    pub hash: String,
    /// What the helper believed when it chose (not needed to replay).
    #[serde(default)]
    pub belief: Option<BeliefSummary>,
}

impl Recording {
    /// Reads a recording file, saying in words what is wrong with one that is not: not
    /// JSON at all (a picture, a text), JSON of something else, another format, or a field
    /// that does not fit (named by serde).
    pub fn parse(json: &str) -> Result<Recording, String> {
        let v: serde_json::Value = serde_json::from_str(json).map_err(|e| format!("this file is not a nopa recording: it is not JSON ({e})"))?;
        match v.get("format").and_then(|f| f.as_str()) {
            None => Err(format!("this file is JSON but not a nopa recording: it has no \"format\": \"{RECORDING_FORMAT}\" (Export episode writes one)")),
            Some(f) if f != RECORDING_FORMAT => Err(format!("recording: format '{f}' is not '{RECORDING_FORMAT}'")),
            Some(_) => serde_json::from_value(v).map_err(|e| format!("recording: {e}")),
        }
    }
}
