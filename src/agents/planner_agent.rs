//! An agent that acts by the hierarchical planner towards a goal it knows: the main
//! agent of every episode, and the HP helpers (HP_GT with the true goal, HP_RG with a
//! random one). The plan is kept and followed, a walk over several world steps until
//! the target is close, and replanned by the rule of the original planner (docs/original.md §4.5).

use super::{Observation, Policy};
use crate::planner::{plan, PlannerConfig, Problem};
use crate::task::Goal;
use crate::world::{check, Action, AgentId, Effect, ObjId, Placement, Scene, State, Target};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use std::collections::VecDeque;

#[derive(Clone)]
pub struct PlannerAgent {
    goal: Goal,
    pub cfg: PlannerConfig,
    rng: Pcg32,
    plan: VecDeque<Action>,
    /// Leave alone the object the other agent is heading for (helpers do; the main
    /// agent, standing for a person, does not model its helper).
    avoid_other_target: bool,
    /// Replan at every step (the helper copies in the original).
    pub must_replan: bool,
    /// Planner calls so far (for benchmarks and tests).
    pub calls: u32,
}

impl PlannerAgent {
    pub fn main(goal: Goal, seed: u64) -> Self {
        PlannerAgent::new(goal, PlannerConfig::main(), seed, false)
    }
    pub fn helper(goal: Goal, seed: u64) -> Self {
        PlannerAgent::new(goal, PlannerConfig::helper(), seed, true)
    }
    pub fn new(goal: Goal, cfg: PlannerConfig, seed: u64, avoid_other_target: bool) -> Self {
        PlannerAgent {
            goal,
            cfg,
            rng: Pcg32::seed_from_u64(seed),
            plan: VecDeque::new(),
            avoid_other_target,
            must_replan: false,
            calls: 0,
        }
    }
    /// Plans for `goal` from now on; a different goal drops the plan under way.
    pub fn set_goal(&mut self, goal: Goal) {
        if goal != self.goal {
            self.goal = goal;
            self.plan.clear();
        }
    }
    pub fn current_plan(&self) -> impl Iterator<Item = &Action> {
        self.plan.iter()
    }
    pub(super) fn goal(&self) -> &Goal {
        &self.goal
    }
    /// Follows `actions` from now on instead of the plan under way (a change of mind of
    /// the noisy mains, `noisy_main.rs`); the usual replanning rule still applies.
    pub(super) fn set_plan(&mut self, actions: Vec<Action>) {
        self.plan = actions.into();
    }

    fn replan(&mut self, scene: &Scene, state: &State, me: AgentId, exclude: &[ObjId]) {
        let p = Problem { scene, goal: &self.goal, agent: me, exclude };
        self.calls += 1;
        self.plan = plan(&p, state, &self.cfg, &mut self.rng).actions.into();
    }
}

/// Whether a walk's target is reached (the agent is close to it).
fn arrived(state: &State, me: AgentId, t: Target) -> bool {
    let a = state.agent(me);
    match t {
        Target::Room(r) => a.room == r && a.near.is_none(),
        Target::Furniture(f) => a.near == Some(f),
        Target::Object(o) => state.objects.get(o.index()).and_then(|p| p.furniture()).is_some_and(|f| a.near == Some(f)),
        Target::Agent(x) => within_reach(state, me, x),
    }
}

pub(super) fn within_reach(state: &State, a: AgentId, b: AgentId) -> bool {
    let (x, y) = (state.agent(a), state.agent(b));
    x.room == y.room && x.pos.dist(y.pos) <= crate::world::REACH
}

/// With nothing left to plan while the other agent holds an object the goal still
/// needs, go and take it: walk to the other agent, then wait for the handover.
pub(super) fn fetch_from_other(goal: &Goal, sc: &Scene, st: &State, me: AgentId) -> Action {
    let other = me.other();
    let needed = st.hands(other).into_iter().flatten().any(|o| {
        goal.preds.iter().enumerate().any(|(k, p)| sc.goal_class(o) == Some(p.obj) && goal.satisfied_count(sc, st, k) < p.count)
    });
    if needed && st.free_hand(me).is_some() && !within_reach(st, me, other) {
        Action::Walktowards { target: Target::Agent(other) }
    } else {
        Action::Noop
    }
}

impl Policy for PlannerAgent {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let (sc, st, me) = (o.scene, o.state, o.me);
        if self.goal.is_satisfied(sc, st) {
            self.plan.clear();
            return Action::Noop;
        }
        let exclude: Vec<ObjId> = if self.avoid_other_target {
            o.other_target().into_iter().filter(|x| st.objects.get(x.index()).map(|p| p.holder()) != Some(Some(me))).collect()
        } else {
            Vec::new()
        };
        // Replanning rule (docs/original.md §4.5): own action failed, the other agent changed
        // objects or containers, or replanning is forced.
        let own_failed = matches!(o.own_last, Some((_, Err(_))));
        let other_changed = matches!(o.other_last, Some((a, Ok(e))) if !a.is_walk() && e != Effect::Nothing);
        let mut fresh = false;
        if self.plan.is_empty() || own_failed || other_changed || self.must_replan {
            self.replan(sc, st, me, &exclude);
            fresh = true;
        }
        loop {
            match self.plan.front().copied() {
                None if !fresh => {
                    self.replan(sc, st, me, &exclude);
                    fresh = true;
                }
                None => return fetch_from_other(&self.goal, sc, st, me),
                Some(Action::Walktowards { target }) if arrived(st, me, target) => {
                    self.plan.pop_front();
                }
                Some(a) => {
                    // A next action that became impossible (the object moved, a container
                    // was opened or closed by someone else) calls for a new plan.
                    let ok = check(sc, st, me, &a).is_ok() && !exclude.iter().any(|x| grabs(&a, *x, st));
                    if ok {
                        if !a.is_walk() {
                            self.plan.pop_front();
                        }
                        return a;
                    }
                    if fresh {
                        self.plan.clear();
                        return Action::Noop;
                    }
                    self.replan(sc, st, me, &exclude);
                    fresh = true;
                }
            }
        }
    }
}

fn grabs(a: &Action, x: ObjId, st: &State) -> bool {
    matches!(*a, Action::Grab { obj } if obj == x) && !matches!(st.objects.get(x.index()), Some(Placement::Held(..)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{Episode, GoalPred, Rel, TaskType};
    use crate::world::{ContainerClass, FurnId, GoalClass, Hand, Placement, RoomId};

    /// The page's a0/setup_table/1, with one plate on the kitchen table and another in the
    /// helper's hand; the agents apart.
    fn plates() -> (Episode, State, FurnId) {
        let ep = Episode::canonical(0, TaskType::SetupTable, 1).unwrap();
        let table = ep.scene.apartment.furniture_of(ContainerClass::Kitchentable)[0];
        let ps: Vec<ObjId> = ep.scene.object_ids().filter(|&o| ep.scene.goal_class(o) == Some(GoalClass::Plate)).collect();
        let mut st = ep.init.clone();
        st.objects[ps[0].index()] = Placement::On(table);
        st.objects[ps[1].index()] = Placement::Held(AgentId::Helper, Hand::Right);
        // The helper in the middle of another room than the main agent's.
        let main_room = st.agent(AgentId::Main).room;
        let (r, room) = ep.scene.apartment.rooms().iter().enumerate().find(|(i, _)| RoomId(*i as u16) != main_room).unwrap();
        st.agents[AgentId::Helper.index()] = crate::world::AgentState { pos: room.rect.center(), room: RoomId(r as u16), near: None };
        assert!(!within_reach(&st, AgentId::Main, AgentId::Helper), "the agents start apart");
        (ep, st, table)
    }

    #[test]
    fn the_main_agent_comes_for_what_the_helper_holds_only_while_the_goal_needs_its_class() {
        let (ep, st, table) = plates();
        let on_table = |count| Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: table, count }] };
        // One plate wanted and one there: the helper's plate is not needed.
        assert_eq!(fetch_from_other(&on_table(1), &ep.scene, &st, AgentId::Main), Action::Noop);
        // Two wanted: the main agent goes to take it.
        assert_eq!(fetch_from_other(&on_table(2), &ep.scene, &st, AgentId::Main), Action::Walktowards { target: Target::Agent(AgentId::Helper) });
    }

    #[test]
    fn a_walk_to_a_room_has_arrived_in_that_room_away_from_furniture() {
        let (_, mut st, table) = plates();
        let me = *st.agent(AgentId::Main);
        let other = RoomId(if me.room.0 == 0 { 1 } else { 0 });
        assert!(me.near.is_none());
        assert!(arrived(&st, AgentId::Main, Target::Room(me.room)));
        assert!(!arrived(&st, AgentId::Main, Target::Room(other)), "another room is not reached by standing free");
        st.agents[AgentId::Main.index()].near = Some(table);
        assert!(!arrived(&st, AgentId::Main, Target::Room(me.room)), "at furniture, not yet in the room's open space");
    }

    #[test]
    fn a_plan_used_up_by_arriving_is_replanned_in_the_same_step() {
        let (ep, _, _) = plates();
        let st = ep.init.clone();
        let mut p = PlannerAgent::main(ep.goal.clone(), 1);
        // A plan whose last step was a walk to where the agent already is.
        let here = st.agent(AgentId::Main).room;
        assert!(st.agent(AgentId::Main).near.is_none());
        p.plan = [Action::Walktowards { target: Target::Room(here) }].into();
        let o = Observation { scene: &ep.scene, state: &st, me: AgentId::Main, own_last: None, other_last: None };
        let a = p.act(&o);
        assert_ne!(a, Action::Noop, "the goal is not reached: the agent acts on a new plan, not a wasted step");
        assert_eq!(p.calls, 1, "one replan");
    }
}
