//! The evaluation's episode runner: the main agent (the planner, or a noisy stand-in for a
//! person, docs/mains.md) alone or with a helper,
//! played by the one [`Rollout`], with the trajectory and the metrics as serde data.

use crate::agents::{HelperKind, HelperOptions};
use crate::rollout::{MainKind, Rollout, RolloutConfig, RolloutError};
use crate::task::{Episode, MAX_STEPS, WARMUP};
use serde::{Deserialize, Serialize};

use crate::rollout::StepRecord;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trajectory {
    pub helper: HelperKind,
    pub seed: u64,
    pub success: bool,
    /// Steps until the goal held (the step limit on failure).
    pub length: u32,
    /// Main-agent planner calls.
    pub main_planner_calls: u32,
    /// Helper actions other than waiting, after the warm-up.
    #[serde(default)]
    pub helper_actions: u32,
    /// Objects away from their initial place at the end that serve no goal predicate
    /// (the paper's "unnecessary state changes").
    #[serde(default)]
    pub unnecessary: u32,
    /// Helper grabs of an object that was already in a goal place.
    #[serde(default)]
    pub undone: u32,
    /// (step, mean F1 of the helper's live particles against the true goal), for
    /// helpers with a belief (paper Fig. 4b).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub f1: Vec<(u32, f64)>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepRecord>,
}

/// How episodes are played.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// The helper's walking speed in metres per step (the main agent keeps the
    /// episode's, 1 m). The original's helper walked faster (`:3:`, docs/original.md §2.3).
    pub helper_speed: f64,
    /// Record every step (actions, outcomes, hashes).
    pub record: bool,
    /// Overrides of the NOPA-family helpers' settings.
    #[serde(default)]
    pub options: HelperOptions,
    /// Who plays the main agent, alone and helped alike (the speedup compares the same
    /// main with and without a helper). Absent in older files: the planner.
    #[serde(default)]
    pub main: MainKind,
    /// Step limit (the benchmark's [`MAX_STEPS`]; the human study's planner runs take its
    /// trials' limit, so a failure counts the same for people and the planner).
    #[serde(default = "max_steps")]
    pub max_steps: u32,
}

fn max_steps() -> u32 {
    MAX_STEPS
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig { helper_speed: 1.0, record: false, options: Default::default(), main: MainKind::Planner, max_steps: MAX_STEPS }
    }
}

fn rollout_config(helper: HelperKind, seed: u64, cfg: &RunConfig) -> RolloutConfig {
    RolloutConfig { helper, seed, options: cfg.options.clone(), helper_speed: Some(cfg.helper_speed), max_steps: cfg.max_steps, ..Default::default() }
}

/// Whether `helper` can be set up with `cfg` (its options, its weights, the speed).
pub fn check_helper(ep: &Episode, helper: HelperKind, cfg: &RunConfig) -> Result<(), RolloutError> {
    Rollout::new(ep, cfg.main, rollout_config(helper, 0, cfg)).map(drop)
}

/// Plays one episode with the main agent of `cfg.main` and `helper` (None = main alone).
/// An external main has no one to choose its actions here: the episode would not move,
/// so it is refused.
pub fn run_episode(ep: &Episode, helper: HelperKind, seed: u64, cfg: &RunConfig) -> Result<Trajectory, RolloutError> {
    if !cfg.main.autonomous() {
        return Err(RolloutError::NotAutonomous(cfg.main));
    }
    let mut r = Rollout::new(ep, cfg.main, rollout_config(helper, seed, cfg))?;
    let (mut steps, mut f1) = (Vec::new(), Vec::new());
    while let Ok(rec) = r.step() {
        let decided_at = rec.step - 1;
        if let Some(b) = (decided_at >= WARMUP).then(|| r.belief()).flatten() {
            f1.push((decided_at, b.f1(&ep.scene, &ep.goal)));
        }
        if cfg.record {
            steps.push(rec);
        }
    }
    let tally = r.tally();
    Ok(Trajectory {
        helper,
        seed,
        success: r.success(),
        length: r.length(),
        main_planner_calls: tally.main_planner_calls,
        helper_actions: tally.helper_actions,
        unnecessary: unnecessary_changes(ep, r.state()),
        undone: tally.undone,
        f1,
        steps,
    })
}

/// Objects moved from their initial place that are not in a goal place (held ones count).
pub fn unnecessary_changes(ep: &Episode, s: &crate::world::State) -> u32 {
    ep.scene
        .object_ids()
        .filter(|&o| s.objects[o.index()] != ep.init.objects[o.index()] && !ep.goal.wants_where_it_is(&ep.scene, s, o))
        .count() as u32
}

/// The final state hash of a recorded trajectory.
pub fn trajectory_hash(t: &Trajectory) -> String {
    hash_of_records(&t.steps)
}

/// One hash over a sequence of step records (their state hashes in order): equal
/// trajectories, and only those, have equal hashes.
pub fn hash_of_records(steps: &[StepRecord]) -> String {
    let joined: String = steps.iter().map(|s| s.hash.as_str()).collect::<Vec<_>>().join(",");
    format!("{:016x}", crate::world::fnv1a(joined.as_bytes()))
}
