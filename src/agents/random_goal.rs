//! HP_RG's goal: one goal drawn uniformly from the 661-goal space at the start,
//! with container instances chosen at random — no look at the true goal.

use crate::task::{enumerate, Goal, GoalPred, Rel, TaskType};
use crate::world::{Scene, State};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

pub fn random_goal(scene: &Scene, _init: &State, seed: u64) -> Goal {
    let mut rng = Pcg32::seed_from_u64(seed ^ 0x5eed_4a11);
    let apt = &scene.apartment;
    let space: Vec<_> = TaskType::ALL
        .iter()
        .flat_map(|t| enumerate(*t))
        .filter(|g| g.preds.iter().all(|p| !apt.furniture_of(p.1).is_empty()))
        .collect();
    if space.is_empty() {
        return Goal::default();
    }
    let g = &space[rng.random_range(0..space.len())];
    let mut chosen = std::collections::BTreeMap::new();
    let preds = g
        .preds
        .iter()
        .map(|&(obj, c, count)| {
            let container = *chosen.entry(c).or_insert_with(|| {
                let insts = apt.furniture_of(c);
                insts[rng.random_range(0..insts.len())]
            });
            GoalPred { rel: Rel::for_container(c), obj, container, count }
        })
        .collect();
    Goal { preds }
}
