//! `predict(state, goal, agent, T)`: the next T primitive actions and the state after
//! each one — what inverse planning and the helping planner need.

use super::config::PlannerConfig;
use super::mcts::{plan, Problem};
use super::sim::sim;
use super::subgoal::Subgoal;
use crate::world::{Action, State};
use rand::Rng;

#[derive(Clone, Debug, Default)]
pub struct Prediction {
    pub actions: Vec<Action>,
    pub subgoals: Vec<Subgoal>,
    /// `states[i]` is the state after `actions[i]` (walks teleport, as in planning).
    pub states: Vec<State>,
    /// Per-action cost estimate in metres walked (0 for other actions), as NOPA uses it.
    pub metres: Vec<f64>,
}

pub fn predict(p: &Problem<'_>, state: &State, t: usize, cfg: &PlannerConfig, rng: &mut impl Rng) -> Prediction {
    let cfg = PlannerConfig { plan_length: t, ..cfg.clone() };
    let pl = plan(p, state, &cfg, rng);
    let mut out = Prediction { subgoals: pl.subgoals, ..Prediction::default() };
    let mut s = state.clone();
    for a in pl.actions {
        let metres = match a {
            Action::Walktowards { target } => super::sim::walk_distance(p.scene, &s, p.agent, target),
            _ => 0.0,
        };
        if sim(p.scene, &mut s, p.agent, &a, &cfg).is_err() {
            break;
        }
        out.actions.push(a);
        out.states.push(s.clone());
        out.metres.push(metres);
    }
    out.subgoals.truncate(out.actions.len());
    out
}
