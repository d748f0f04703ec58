//! The NOPA helper (paper Alg. 1): GoalInf over the main agent's actions, then the
//! HelpPlanner's best edge. It sees the scene, the initial and current states and the
//! main agent's actions — never the goal.

use super::{Observation, PlannerAgent, Policy};
use crate::gpn::ProposalModel;
use crate::nopa::candidates::candidates;
use crate::nopa::main_view::MainView;
use crate::nopa::{choose, second_object, Candidate, HelpConfig, HelpEdge, HelpInput};
use crate::nopa::{GoalInf, GoalInfConfig};
use crate::planner::PlannerConfig;
use crate::world::{Action, ObjId, State};
use std::sync::Arc;

#[derive(Clone)]
pub struct NopaHelper {
    pub goalinf: GoalInf,
    pub help: HelpConfig,
    pub planner: PlannerConfig,
    model: Arc<dyn ProposalModel + Send + Sync>,
    s0: State,
    prev: Option<State>,
    /// The last decision's candidates, best first (for the belief panel).
    pub last_candidates: Vec<Candidate>,
    /// The candidate acted on at the last decision.
    pub last_chosen: Option<Candidate>,
    /// The edge the helper is working on.
    pub committed: Option<HelpEdge>,
    /// A second object to fetch before carrying the first one to its container.
    pub detour: Option<ObjId>,
    /// The GPN's input (what the main agent alone changed) and the objects this helper
    /// has grabbed (the only ones it may put back).
    main_view: MainView,
    /// The helper's planner on the belief's whole goal (`HelpConfig::whole_goal`).
    whole: Option<PlannerAgent>,
}

impl NopaHelper {
    pub fn new(model: Arc<dyn ProposalModel + Send + Sync>, init: &State, gi: GoalInfConfig, help: HelpConfig, seed: u64) -> Self {
        NopaHelper {
            goalinf: GoalInf::new(gi, seed),
            help: help.clone(),
            planner: PlannerConfig::helper(),
            model,
            s0: init.clone(),
            prev: None,
            last_candidates: Vec::new(),
            last_chosen: None,
            committed: None,
            detour: None,
            main_view: MainView::default(),
            whole: help.whole_goal.map(|_| PlannerAgent::helper(crate::task::Goal::default(), seed ^ 0x5e11)),
        }
    }
}

impl NopaHelper {
    /// The step towards a second object for the trip (see `second_object`), kept until
    /// it is grabbed or no longer worth it.
    fn fetch_second(&mut self, o: &Observation<'_>, chosen: &Candidate) -> Option<Action> {
        let worth = |d: &ObjId| self.last_candidates.iter().any(|x| x.edge.obj() == *d && !x.back && x.value > self.help.threshold);
        let fetch = self
            .detour
            .filter(worth)
            .or_else(|| second_object(o.scene, o.state, o.me, &self.last_candidates, chosen, self.help.threshold));
        self.detour = fetch.filter(|d| o.state.objects[d.index()].holder().is_none() && o.state.free_hand(o.me).is_some());
        let d = self.detour?;
        let grab = Action::Grab { obj: d };
        if crate::world::check(o.scene, o.state, o.me, &grab).is_ok() {
            self.detour = None;
            Some(grab)
        } else {
            Some(Action::Walktowards { target: crate::world::Target::Object(d) })
        }
    }
}

impl Policy for NopaHelper {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let before = self.prev.take().unwrap_or_else(|| o.state.clone());
        self.main_view.observe(o.own_last, o.other_last);
        let view = if self.goalinf.cfg.main_view { self.main_view.view(&self.s0, o.state) } else { o.state.clone() };
        self.goalinf.observe_view(self.model.as_ref(), o.scene, &self.s0, &before, o.state, &view, o.other_last);
        let alive: Vec<_> = self.goalinf.alive().collect();
        let inp = HelpInput { scene: o.scene, s0: &self.s0, st: o.state, me: o.me, particles: &alive, moved: self.main_view.grabbed() };
        self.last_candidates = candidates(&self.help, &self.planner, &inp);
        self.prev = Some(o.state.clone());
        if let (Some(tau), Some(pa)) = (self.help.whole_goal, self.whole.as_mut()) {
            let goal = crate::nopa::consensus::consensus_goal(&alive, tau);
            pa.set_goal(goal.clone());
            let a = pa.act(o);
            if a != Action::Noop {
                self.committed = None;
                self.detour = None;
                // The panel and the log show the scored edge this step works on.
                self.last_chosen = serving(o, &goal, &a).and_then(|e| self.last_candidates.iter().find(|c| c.edge == HelpEdge::Place(e) && !c.back).cloned());
                return a;
            }
        }
        let c = choose(&self.last_candidates, &self.help, self.committed).cloned();
        self.committed = c.as_ref().map(|c| c.edge);
        let a = match c.as_ref() {
            Some(c) => self.fetch_second(o, c).unwrap_or(c.first),
            None => Action::Noop,
        };
        self.last_chosen = c;
        a
    }

    fn belief(&self, scene: &crate::world::Scene) -> Option<super::Belief> {
        let gi = &self.goalinf;
        Some(super::Belief {
            rounds: gi.rounds,
            particles: gi
                .particles
                .iter()
                .map(|p| super::ParticleInfo { goal: p.goal.clone(), alive: p.alive(), rejected_by: p.rejected_by, weight: p.weight })
                .collect(),
            posterior: gi.posterior(scene),
            candidates: self.last_candidates.iter().take(8).cloned().collect(),
            chosen: self.last_chosen.clone(),
        })
    }
}

/// The goal edge an action of the whole-goal plan works on: the object it walks to,
/// grabs or puts (a walk to furniture: the held object that goes there), with the
/// container the goal wants it in.
fn serving(o: &Observation<'_>, goal: &crate::task::Goal, a: &Action) -> Option<crate::nopa::Edge> {
    use crate::world::Target;
    let edge_for = |x: ObjId, at: Option<crate::world::FurnId>| {
        let class = o.scene.goal_class(x)?;
        let p = goal.preds.iter().find(|p| p.obj == class && at.is_none_or(|f| f == p.container))?;
        Some(crate::nopa::Edge { obj: x, furniture: p.container, rel: p.rel })
    };
    match *a {
        Action::Walktowards { target: Target::Object(x) } | Action::Grab { obj: x } => edge_for(x, None),
        Action::Putback { obj, furniture } | Action::Putin { obj, furniture } => edge_for(obj, Some(furniture)),
        Action::Walktowards { target: Target::Furniture(f) } => o.state.hands(o.me).into_iter().flatten().find_map(|x| edge_for(x, Some(f))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nopa::Edge;
    use crate::task::{Episode, Goal, GoalPred, Rel, TaskType};
    use crate::world::{AgentId, ContainerClass, GoalClass, Hand, Placement, Target};

    /// Which goal edge each kind of action works on, for the panel: a plate goes on the
    /// kitchen table (a0/setup_table/1's furniture).
    #[test]
    fn serving_names_the_goal_edge_an_action_works_on() {
        let ep = Episode::canonical(0, TaskType::SetupTable, 1).unwrap();
        let table = ep.scene.apartment.furniture_of(ContainerClass::Kitchentable)[0];
        let sofa = ep.scene.apartment.furniture_of(ContainerClass::Sofa)[0];
        let plate = ep.scene.object_ids().find(|&o| ep.scene.goal_class(o) == Some(GoalClass::Plate)).unwrap();
        let fork = ep.scene.object_ids().find(|&o| ep.scene.goal_class(o) == Some(GoalClass::Cutleryfork)).unwrap();
        let goal = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: table, count: 2 }] };
        let mut st = ep.init.clone();
        st.objects[plate.index()] = Placement::Held(AgentId::Helper, Hand::Left);
        let o = Observation { scene: &ep.scene, state: &st, me: AgentId::Helper, own_last: None, other_last: None };
        let edge = Some(Edge { obj: plate, furniture: table, rel: Rel::On });
        let serves = |a: Action| serving(&o, &goal, &a);
        assert_eq!(serves(Action::Walktowards { target: Target::Object(plate) }), edge, "walking to the plate");
        assert_eq!(serves(Action::Grab { obj: plate }), edge, "grabbing it");
        assert_eq!(serves(Action::Putback { obj: plate, furniture: table }), edge, "putting it on the table");
        assert_eq!(serves(Action::Walktowards { target: Target::Furniture(table) }), edge, "carrying it to the table");
        assert_eq!(serves(Action::Putback { obj: plate, furniture: sofa }), None, "the sofa is not in the goal");
        assert_eq!(serves(Action::Walktowards { target: Target::Furniture(sofa) }), None);
        assert_eq!(serves(Action::Grab { obj: fork }), None, "forks are not in the goal");
        assert_eq!(serves(Action::Noop), None);
    }
}
