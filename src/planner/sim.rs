//! The planner's symbolic transition: actions apply instantly (a walk teleports) and cost
//! as in the original (docs/original.md §4.4), except that each agent's walk is measured
//! from its own position (the original always read the main agent's room).

use super::config::PlannerConfig;
use crate::world::{apply_instant, check, walk_goal, Action, AgentId, Failure, Scene, State};

/// Applies `a` for `agent`; returns its cost.
pub fn sim(scene: &Scene, s: &mut State, agent: AgentId, a: &Action, cfg: &PlannerConfig) -> Result<f64, Failure> {
    check(scene, s, agent, a)?;
    let cost = action_cost(scene, s, agent, a, cfg);
    apply_instant(scene, s, agent, a);
    Ok(cost)
}

/// Cost of `a` from `s` (before applying it).
pub fn action_cost(scene: &Scene, s: &State, agent: AgentId, a: &Action, cfg: &PlannerConfig) -> f64 {
    match *a {
        Action::Walktowards { target } => cfg.walk_cost * walk_distance(scene, s, agent, target).max(1.0),
        Action::Grab { .. } => cfg.grab_cost,
        Action::Putback { .. } | Action::Putin { .. } | Action::Give { .. } => cfg.put_cost,
        Action::Open { .. } | Action::Close { .. } => cfg.open_cost,
        Action::Noop => 0.0,
    }
}

/// Metres along the shortest path from the agent to where a walk to `target` ends.
pub fn walk_distance(scene: &Scene, s: &State, agent: AgentId, target: crate::world::Target) -> f64 {
    let me = s.agent(agent);
    let (to, room, _) = walk_goal(scene, s, target);
    scene.apartment.nav().distance(me.pos, me.room, to, room)
}
