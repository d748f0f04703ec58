//! Training data for the GPN (docs/original.md §5): main-agent-alone planner episodes on training
//! apartments only — the canonical train split 0, 1, 2, 4, 5 and procedurally generated
//! ones, never the test apartments 3 and 6 — played by the one [`Rollout`], recorded per
//! distinct main-agent action (consecutive identical walks condensed, as in the original).

use crate::gpn::data::{increase, sparse, EpisodeRecord};
use crate::rollout::{MainKind, Rollout, RolloutConfig};
use crate::task::{counts, Episode, TaskType};
use crate::world::{canonical, gen, Action};

/// Which apartment episode `id` uses: half canonical train apartments, half generated.
fn apartment_for(id: u64) -> Result<(String, crate::world::Apartment), String> {
    if id % 2 == 0 {
        let a = canonical::TRAIN[((id / 2) % 5) as usize];
        Ok((format!("canonical-{a}"), canonical::canonical(a)?))
    } else {
        // Generated apartments are never the test apartments (those are fixed data).
        let seed = 1_000_000 + id / 2;
        Ok((format!("generated-{seed}"), gen::generate(seed, None)))
    }
}

/// Plays training episode `id` (rollout seed `id`) with the main planner agent alone
/// and records it; `None` if no episode of that task can be sampled in its apartment.
pub fn record_episode(id: u64) -> Result<Option<EpisodeRecord>, String> {
    let (name, apt) = apartment_for(id)?;
    let task = TaskType::ALL[(id % 5) as usize];
    let Ok(ep) = Episode::sample(&apt, None, task, id) else { return Ok(None) };
    play(&ep, id, name).map(Some)
}

fn play(ep: &Episode, id: u64, apartment: String) -> Result<EpisodeRecord, String> {
    let scene = &ep.scene;
    let c0 = counts(scene, &ep.init);
    let mut r = Rollout::new(ep, MainKind::Planner, RolloutConfig { seed: id, ..Default::default() }).map_err(|e| e.to_string())?;
    let mut steps = Vec::new();
    let mut prev: Option<Action> = None;
    while let Ok(rec) = r.step() {
        let a = rec.actions[0];
        if prev != Some(a) {
            steps.push(sparse(&increase(&counts(scene, r.state()), &c0)));
        }
        prev = Some(a);
    }
    Ok(EpisodeRecord {
        id,
        apartment,
        task: ep.task,
        success: r.success(),
        length: r.state().step,
        goal: sparse(&ep.goal.counts(scene)),
        target: sparse(&increase(&counts(scene, r.state()), &c0)),
        steps,
    })
}
