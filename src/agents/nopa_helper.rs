//! The NOPA helper (paper Alg. 1): GoalInf over the main agent's actions, then the
//! HelpPlanner's best edge. It sees the scene, the initial and current states and the
//! main agent's actions — never the goal.

use super::{Observation, Policy};
use crate::gpn::propose::ProposalModel;
use crate::nopa::help::{candidates, choose, Candidate, Edge, HelpConfig};
use crate::nopa::{GoalInf, GoalInfConfig};
use crate::planner::PlannerConfig;
use crate::world::{Action, State};

pub struct NopaHelper {
    pub goalinf: GoalInf,
    pub help: HelpConfig,
    pub planner: PlannerConfig,
    model: Box<dyn ProposalModel + Send>,
    s0: State,
    prev: Option<State>,
    /// The last decision's candidates, best first (for the belief panel).
    pub last_candidates: Vec<Candidate>,
    /// The edge the helper is working on.
    pub committed: Option<Edge>,
}

impl NopaHelper {
    pub fn new(model: Box<dyn ProposalModel + Send>, init: &State, gi: GoalInfConfig, help: HelpConfig, seed: u64) -> Self {
        NopaHelper {
            goalinf: GoalInf::new(gi, seed),
            help,
            planner: PlannerConfig::helper(),
            model,
            s0: init.clone(),
            prev: None,
            last_candidates: Vec::new(),
            committed: None,
        }
    }
}

impl Policy for NopaHelper {
    fn name(&self) -> &'static str {
        "nopa"
    }

    fn act(&mut self, o: &Observation<'_>) -> Action {
        let before = self.prev.take().unwrap_or_else(|| o.state.clone());
        self.goalinf.observe(self.model.as_ref(), o.scene, &self.s0, &before, o.state, o.other_last);
        let alive: Vec<_> = self.goalinf.alive().collect();
        self.last_candidates = candidates(&self.help, &self.planner, o.scene, &self.s0, o.state, o.me, &alive);
        self.prev = Some(o.state.clone());
        let c = choose(&self.last_candidates, &self.help, self.committed);
        self.committed = c.map(|c| c.edge);
        c.map_or(Action::Noop, |c| c.first)
    }
}
