//! The belief's whole goal (paper Eq. 1's R_H = E_p(g|Γ)[1(s = g)] − c_H, read at the
//! predicate level): the goal the helper can plan for as a whole, as HP_GT plans for the
//! true one, made only of what enough particles agree on.
//!
//! A predicate (relation, object class, container instance) enters with the largest
//! count that at least a share `tau` of the live particles ask for (a particle without
//! the predicate asks for 0). Its expected benefit per object is then at least `tau`
//! of a certain one, and a count some particles do not need is left to the main agent.

use super::goalinf::Particle;
use crate::task::{Goal, GoalPred};
use std::collections::BTreeMap;

/// The predicates a share of at least `tau` of the belief (the particles' weights)
/// shares, each with the largest count that `tau` of it reaches; empty when no particle
/// is alive.
pub fn consensus_goal(particles: &[&Particle], tau: f64) -> Goal {
    if particles.is_empty() {
        return Goal::default();
    }
    let mut asks: BTreeMap<(crate::task::Rel, crate::world::GoalClass, crate::world::FurnId), Vec<(u8, f64)>> = BTreeMap::new();
    for (p, share) in super::help::shares(particles) {
        for g in &p.goal.preds {
            asks.entry((g.rel, g.obj, g.container)).or_default().push((g.count, share));
        }
    }
    let mut preds: Vec<GoalPred> = asks
        .into_iter()
        .filter_map(|((rel, obj, container), mut counts)| {
            // The largest count that particles with a share of at least `tau` ask for
            // (with equal weights: the ⌈tau·n⌉-th largest).
            counts.sort_unstable_by(|a, b| b.0.cmp(&a.0));
            let mut acc = 0.0;
            let count = counts.iter().find(|(_, w)| {
                acc += w;
                acc >= tau - 1e-9
            })?.0;
            (count > 0).then_some(GoalPred { rel, obj, container, count })
        })
        .collect();
    preds.sort();
    Goal { preds }
}
