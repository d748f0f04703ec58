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

/// The predicates at least `tau` of `particles` share, each with the largest count that
/// `tau` of them reach; empty when no particle is alive.
pub fn consensus_goal(particles: &[&Particle], tau: f64) -> Goal {
    let n = particles.len();
    if n == 0 {
        return Goal::default();
    }
    let mut asks: BTreeMap<(crate::task::Rel, crate::world::GoalClass, crate::world::FurnId), Vec<u8>> = BTreeMap::new();
    for p in particles {
        for g in &p.goal.preds {
            asks.entry((g.rel, g.obj, g.container)).or_default().push(g.count);
        }
    }
    let need = (tau * n as f64 - 1e-9).ceil().max(1.0) as usize;
    let mut preds: Vec<GoalPred> = asks
        .into_iter()
        .filter_map(|((rel, obj, container), mut counts)| {
            if counts.len() < need {
                return None;
            }
            // The need-th largest count: reached by at least `need` particles.
            counts.sort_unstable_by(|a, b| b.cmp(a));
            let count = counts[need - 1];
            (count > 0).then_some(GoalPred { rel, obj, container, count })
        })
        .collect();
    preds.sort();
    Goal { preds }
}
