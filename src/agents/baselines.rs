//! Two baselines of the paper that are not NOPA settings (§V):
//! - AF_GPN: GPN particles with the inverse-planning filter; the helper plans towards each
//!   particle's whole goal and takes the most frequent first action (no edges, no values,
//!   no return edges; docs/original.md §6, the baselines table).
//! - Empowerment: K uniform goals at every step; their predicted plans' intermediate
//!   states vote for edges, and the most frequent edge not yet true is the subgoal.

use super::{Observation, Policy};
use crate::gpn::ProposalModel;
use crate::nopa::{edges, helper_plan, Edge};
use crate::nopa::main_view::MainView;
use crate::nopa::{GoalInf, GoalInfConfig};
use crate::planner::{plan, PlannerConfig, Problem};
use crate::world::{Action, ObjId, State};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use std::collections::BTreeMap;
use std::sync::Arc;

#[derive(Clone)]
pub struct AfGpn {
    goalinf: GoalInf,
    model: Arc<dyn ProposalModel + Send + Sync>,
    planner: PlannerConfig,
    s0: State,
    prev: Option<State>,
    rng: Pcg32,
    /// The GPN's input: what the main agent alone changed (as NOPA's).
    main_view: MainView,
}

impl AfGpn {
    pub fn new(model: Arc<dyn ProposalModel + Send + Sync>, init: &State, seed: u64) -> Self {
        AfGpn::with_config(model, init, GoalInfConfig::default(), seed)
    }
    /// With GoalInf settings (K, T_prop, …) of its own.
    pub fn with_config(model: Arc<dyn ProposalModel + Send + Sync>, init: &State, gi: GoalInfConfig, seed: u64) -> Self {
        AfGpn {
            goalinf: GoalInf::new(gi, seed),
            model,
            planner: PlannerConfig::helper(),
            s0: init.clone(),
            prev: None,
            rng: Pcg32::seed_from_u64(seed ^ 0xaf),
            main_view: MainView::default(),
        }
    }
}

impl Policy for AfGpn {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let before = self.prev.replace(o.state.clone()).unwrap_or_else(|| o.state.clone());
        self.main_view.observe(o.own_last, o.other_last);
        let view = if self.goalinf.cfg.main_view { self.main_view.view(&self.s0, o.state) } else { o.state.clone() };
        self.goalinf.observe_view(self.model.as_ref(), o.scene, &self.s0, &before, o.state, &view, o.other_last);
        let exclude: Vec<ObjId> = o.other_target().into_iter().collect();
        // Each particle votes with its weight (equal weights under hard rejection).
        let mut votes: Vec<(Action, f64)> = Vec::new();
        for p in self.goalinf.alive() {
            let prob = Problem { scene: o.scene, goal: &p.goal, agent: o.me, exclude: &exclude };
            if let Some(a) = plan(&prob, o.state, &self.planner, &mut self.rng).actions.first() {
                match votes.iter_mut().find(|v| v.0 == *a) {
                    Some(v) => v.1 += p.weight,
                    None => votes.push((*a, p.weight)),
                }
            }
        }
        // The most voted first action; the earliest among equals (no votes: wait).
        let best = votes.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max);
        votes.into_iter().find(|v| v.1 == best).map_or(Action::Noop, |v| v.0)
    }
}

#[derive(Clone)]
pub struct Empowerment {
    goalinf: GoalInf,
    planner: PlannerConfig,
    s0: State,
    prev: Option<State>,
}

impl Empowerment {
    pub fn new(init: &State, seed: u64) -> Self {
        let cfg = GoalInfConfig { inverse_planning: false, ..GoalInfConfig::default() };
        Empowerment { goalinf: GoalInf::new(cfg, seed), planner: PlannerConfig::helper(), s0: init.clone(), prev: None }
    }
}

impl Policy for Empowerment {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let before = self.prev.replace(o.state.clone()).unwrap_or_else(|| o.state.clone());
        self.goalinf.observe(&crate::gpn::Uniform, o.scene, &self.s0, &before, o.state, o.other_last);
        let now = edges(o.scene, o.state);
        let held: Vec<ObjId> = o.state.hands(o.me).into_iter().flatten().collect();
        let mut freq: BTreeMap<Edge, usize> = BTreeMap::new();
        for p in self.goalinf.alive() {
            let mut seen: Vec<Edge> = p.plan.states.iter().flat_map(|s| edges(o.scene, s)).filter(|e| !now.contains(e)).collect();
            // The main agent's plans place other instances of what this helper holds (it
            // cannot grab those): each such edge is also an edge for the held object of
            // the same class. Without it held objects were never candidates, and a
            // helper with both hands full waited for ever.
            let subst: Vec<Edge> = seen
                .iter()
                .flat_map(|e| held.iter().filter(|&&x| x != e.obj && o.scene.goal_class(x) == o.scene.goal_class(e.obj)).map(move |&x| Edge { obj: x, ..*e }))
                .collect();
            seen.extend(subst);
            seen.sort();
            seen.dedup();
            for e in seen {
                *freq.entry(e).or_insert(0) += 1;
            }
        }
        let mut ranked: Vec<(Edge, usize)> = freq.into_iter().collect();
        ranked.sort_by(|a, b| b.1.cmp(&a.1));
        for (e, _) in ranked {
            if let Some((first, _, _)) = helper_plan(o.scene, o.state, o.me, &e, &self.planner) {
                return first;
            }
        }
        // Nothing to do with what it holds: put it back where it started, freeing a hand.
        for x in held {
            if let Some(e) = edges(o.scene, &self.s0).into_iter().find(|e| e.obj == x) {
                if let Some((first, _, _)) = helper_plan(o.scene, o.state, o.me, &e, &self.planner) {
                    return first;
                }
            }
        }
        Action::Noop
    }
}
