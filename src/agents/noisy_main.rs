//! Noisy main agents: stand-ins for people, who are not the planner NOPA inverts
//! (docs/mains.md). Two sources of noise, alone or together:
//!
//! - **Boltzmann-rational subgoal choice**: whenever the agent picks its next subgoal it
//!   draws among the open ones with probability ∝ exp(−cost / T), cost = the world steps
//!   the subgoal's script takes from now, and keeps it until the script is done or
//!   impossible.
//! - **Lapses** at a rate p per step: a pause (1–3 waits), a detour (one step towards
//!   another piece of furniture) or a change of mind (another open subgoal, at random).
//!
//! Every draw comes from the agent's own seeded generators, so a rollout stays a
//! function of its seed (rollout.rs `seeds`).

use super::planner_agent::fetch_from_other;
use super::{Observation, PlannerAgent, Policy};
use crate::planner::sim::walk_distance;
use crate::planner::{script, subgoals, Subgoal};
use crate::task::{Goal, Rel};
use crate::world::{apply_instant, check, Action, AgentId, Effect, FurnId, ObjId, Scene, State, Target};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;

/// World steps a walk of `d` metres takes at `speed` metres per step. A walk is at least
/// one step: even arriving where one already stands is a step (world/step.rs `walk`).
pub fn walk_steps(d: f64, speed: f64) -> u32 {
    ((d / speed - 1e-9).ceil().max(1.0)) as u32
}

/// The planner's script for subgoal `sg` from `s` (`planner::script`: fetching — walk,
/// open, grab — while the object is not in hand, else delivering — walk, open, put) and
/// the world steps it takes: walks at the agent's speed, rounded up, + 1 per grab, open
/// or put. `None` if it cannot run from `s`.
///
/// A subgoal's script is one of its two halves, as the planner's subgoal steps are
/// (docs/original.md §4.2): with a hand free the agent may fetch a second object on the
/// way before delivering, as the planner does and people do.
pub fn script_steps(scene: &Scene, s: &State, me: AgentId, sg: &Subgoal) -> Option<(Vec<Action>, u32)> {
    let speed = scene.agents[me.index()].speed;
    let mut st = s.clone();
    let mut actions = Vec::new();
    script(scene, &st, me, sg, &mut actions);
    let mut steps = 0u32;
    for a in &actions {
        check(scene, &st, me, a).ok()?;
        steps += match *a {
            Action::Walktowards { target } => walk_steps(walk_distance(scene, &st, me, target), speed),
            Action::Noop => 0,
            _ => 1,
        };
        apply_instant(scene, &mut st, me, a);
    }
    (!actions.is_empty()).then_some((actions, steps))
}

/// The subgoals a noisy main chooses among: [`subgoals`] (the planner's), less fetching
/// an object the goal no longer needs counting those already in hand (the planner's search
/// sees such a fetch earns nothing; a softmax over costs would not), plus putting where
/// its class goes an object in hand whose predicate got satisfied meanwhile (by the
/// helper). So the hands never fill with objects no subgoal wants, and a hand stays free
/// while something in hand waits for a closed container to be opened.
pub fn open_subgoals(sc: &Scene, st: &State, goal: &Goal, me: AgentId, out: &mut Vec<Subgoal>) {
    subgoals(sc, st, goal, me, &[], out);
    let held: Vec<ObjId> = st.hands(me).into_iter().flatten().collect();
    let pred = |sg: &Subgoal| {
        let Subgoal::Put { obj, furniture, rel } = *sg;
        goal.preds.iter().position(|p| p.container == furniture && p.rel == rel && sc.goal_class(obj) == Some(p.obj))
    };
    out.retain(|sg| {
        in_hand(st, me, sg)
            || pred(sg).is_none_or(|k| {
                let carried = held.iter().filter(|o| sc.goal_class(**o) == Some(goal.preds[k].obj)).count();
                (goal.satisfied_count(sc, st, k) as usize) + carried < goal.preds[k].count as usize
            })
    });
    for &o in &held {
        if out.iter().any(|sg| sg.obj() == o) {
            continue;
        }
        if let Some(p) = goal.preds.iter().find(|p| sc.goal_class(o) == Some(p.obj)) {
            out.push(Subgoal::Put { obj: o, furniture: p.container, rel: p.rel });
        }
    }
    let closed = |f: FurnId| sc.apartment.furniture()[f.index()].openable && !st.is_open(f);
    let waits_for_opening = |sg: &Subgoal| {
        let Subgoal::Put { furniture, rel, .. } = *sg;
        in_hand(st, me, sg) && rel == Rel::Inside && closed(furniture)
    };
    match held.len() {
        // Opening needs a free hand: with both full, no delivery into a closed container.
        2 => out.retain(|sg| !waits_for_opening(sg)),
        1 if out.iter().any(waits_for_opening) => out.retain(|sg| in_hand(st, me, sg)),
        _ => {}
    }
}

/// Whether `me` holds the object of `sg`: the script under way is the delivery.
fn in_hand(st: &State, me: AgentId, sg: &Subgoal) -> bool {
    st.objects[sg.obj().index()].holder() == Some(me)
}

/// A main agent that chooses its subgoals Boltzmann-rationally (softmax of −cost / T)
/// and follows the chosen one's script to its end.
#[derive(Clone)]
pub struct BoltzmannMain {
    goal: Goal,
    /// In world steps: at T → 0 the cheapest subgoal, at T → ∞ any open one alike.
    temperature: f64,
    rng: Pcg32,
    /// The subgoal under way, and whether its object was in hand when it was chosen
    /// (the script under way delivers it; else it fetches it).
    current: Option<(Subgoal, bool)>,
    /// Subgoal choices so far (draws of the softmax).
    pub choices: u32,
    open: Vec<Subgoal>,
}

impl BoltzmannMain {
    /// `temperature` must be a finite number > 0 (`MainKind::parse` checks it).
    pub fn new(goal: Goal, temperature: f64, seed: u64) -> Self {
        debug_assert!(temperature.is_finite() && temperature > 0.0, "temperature {temperature}");
        BoltzmannMain { goal, temperature, rng: Pcg32::seed_from_u64(seed), current: None, choices: 0, open: Vec::new() }
    }

    /// The subgoal it is carrying out, if any.
    pub fn current(&self) -> Option<Subgoal> {
        self.current.map(|c| c.0)
    }

    /// Draws one of `among` with probability ∝ exp(−cost / T); those that cannot be done
    /// are left out. Costs are shifted by their minimum so the weights never underflow
    /// all at once.
    fn choose(&mut self, sc: &Scene, st: &State, me: AgentId, among: &[Subgoal]) -> Option<Subgoal> {
        let costed: Vec<(Subgoal, f64)> = among.iter().filter_map(|sg| script_steps(sc, st, me, sg).map(|(_, c)| (*sg, c as f64))).collect();
        let min = costed.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
        // libm, not std: the same weights natively and in wasm.
        let w: Vec<f64> = costed.iter().map(|c| libm::exp(-(c.1 - min) / self.temperature)).collect();
        let mut u = self.rng.random::<f64>() * w.iter().sum::<f64>();
        let pick = costed.iter().zip(&w).find(|(_, &wi)| {
            u -= wi;
            u < 0.0
        });
        // Rounding can leave u ≥ 0 after the last weight: then the last one.
        let sg = pick.map(|p| p.0 .0).or(costed.last().map(|c| c.0))?;
        self.choices += 1;
        Some(sg)
    }

    /// Switches to another open subgoal than the current one, at random (a change of
    /// mind); false if there is none.
    fn change_mind(&mut self, sc: &Scene, st: &State, me: AgentId, rng: &mut Pcg32) -> bool {
        open_subgoals(sc, st, &self.goal, me, &mut self.open);
        let others: Vec<Subgoal> =
            self.open.iter().copied().filter(|sg| Some(*sg) != self.current() && script_steps(sc, st, me, sg).is_some()).collect();
        if others.is_empty() {
            return false;
        }
        let sg = others[rng.random_range(0..others.len())];
        self.current = Some((sg, in_hand(st, me, &sg)));
        true
    }
}

impl Policy for BoltzmannMain {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let (sc, st, me) = (o.scene, o.state, o.me);
        if self.goal.is_satisfied(sc, st) {
            self.current = None;
            return Action::Noop;
        }
        open_subgoals(sc, st, &self.goal, me, &mut self.open);
        // Kept until its script is done (fetched: now in hand; delivered: no longer open)
        // or impossible (the other agent took the object, the hands cannot do it now):
        // no dithering between steps.
        if self.current.is_some_and(|(sg, held)| !self.open.contains(&sg) || in_hand(st, me, &sg) != held) {
            self.current = None;
        }
        let mut tried: Vec<Subgoal> = Vec::new();
        loop {
            if self.current.is_none() {
                let among: Vec<Subgoal> = self.open.iter().copied().filter(|sg| !tried.contains(sg)).collect();
                self.current = self.choose(sc, st, me, &among).map(|sg| (sg, in_hand(st, me, &sg)));
            }
            // Nothing left to do by itself: the planner's rule for what the other holds.
            let Some((sg, _)) = self.current else { return fetch_from_other(&self.goal, sc, st, me) };
            // The script is read again each step from the state, so a walk goes on over
            // several steps until the agent is close, as PlannerAgent's does.
            match script_steps(sc, st, me, &sg) {
                Some((acts, _)) => return acts[0],
                None => {
                    tried.push(sg);
                    self.current = None;
                }
            }
        }
    }
}

/// How the noisy main picks its subgoals.
#[derive(Clone)]
enum Chooser {
    /// The built-in planner (MCTS), as `MainKind::Planner`.
    Planner(PlannerAgent),
    Boltzmann(BoltzmannMain),
}

/// Lapses so far, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lapses {
    pub pauses: u32,
    pub detours: u32,
    pub changes_of_mind: u32,
}

/// Who picks the subgoals of a [`NoisyMain`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Choice {
    /// The built-in planner, seeded with `seed`.
    Planner { seed: u64 },
    /// Boltzmann-rational choice at `temperature` (world steps), seeded with `seed`.
    Boltzmann { temperature: f64, seed: u64 },
}

/// A main agent with human lapses at `rate` per step over a subgoal chooser.
#[derive(Clone)]
pub struct NoisyMain {
    chooser: Chooser,
    rate: f64,
    rng: Pcg32,
    /// Waits still to come of a pause under way.
    pause_left: u32,
    /// The other agent moved or opened something while a lapse kept the planner from
    /// looking: its replanning rule (docs/original.md §4.5) would have fired.
    missed_change: bool,
    lapses: Lapses,
}

impl NoisyMain {
    /// `rate` must be in [0, 1) (`MainKind::parse` checks it): a lapse never lasts for
    /// ever, so the episode stays possible.
    pub fn new(goal: Goal, choice: Choice, rate: f64, lapse_seed: u64) -> Self {
        debug_assert!((0.0..1.0).contains(&rate), "rate {rate}");
        let chooser = match choice {
            Choice::Planner { seed } => Chooser::Planner(PlannerAgent::main(goal, seed)),
            Choice::Boltzmann { temperature, seed } => Chooser::Boltzmann(BoltzmannMain::new(goal, temperature, seed)),
        };
        NoisyMain { chooser, rate, rng: Pcg32::seed_from_u64(lapse_seed), pause_left: 0, missed_change: false, lapses: Lapses::default() }
    }

    /// MCTS calls of the planner chooser (none for the Boltzmann one).
    pub fn planner_calls(&self) -> u32 {
        match &self.chooser {
            Chooser::Planner(p) => p.calls,
            Chooser::Boltzmann(_) => 0,
        }
    }

    pub fn lapses(&self) -> Lapses {
        self.lapses
    }

    /// The Boltzmann chooser's current subgoal (`None` for the planner chooser).
    pub fn current_subgoal(&self) -> Option<Subgoal> {
        match &self.chooser {
            Chooser::Boltzmann(b) => b.current(),
            Chooser::Planner(_) => None,
        }
    }

    fn goal(&self) -> &Goal {
        match &self.chooser {
            Chooser::Planner(p) => p.goal(),
            Chooser::Boltzmann(b) => &b.goal,
        }
    }

    /// During a lapse the chooser does not look: remember what it would have replanned on.
    fn note_missed(&mut self, o: &Observation<'_>) {
        self.missed_change |= matches!(o.other_last, Some((a, Ok(e))) if !a.is_walk() && e != Effect::Nothing);
    }

    /// A random piece of furniture other than the one the agent stands at.
    fn detour_target(&mut self, sc: &Scene, st: &State, me: AgentId) -> Option<FurnId> {
        let near = st.agent(me).near;
        let n = sc.apartment.furniture().len();
        let others: Vec<FurnId> = (0..n).map(|i| FurnId(i as u16)).filter(|f| Some(*f) != near).collect();
        (!others.is_empty()).then(|| others[self.rng.random_range(0..others.len())])
    }

    /// Another open subgoal than the one under way, at random; false if there is none.
    fn change_mind(&mut self, sc: &Scene, st: &State, me: AgentId) -> bool {
        match &mut self.chooser {
            Chooser::Boltzmann(b) => b.change_mind(sc, st, me, &mut self.rng),
            Chooser::Planner(p) => {
                let mut open = Vec::new();
                open_subgoals(sc, st, p.goal(), me, &mut open);
                // The subgoal under way: the first object the plan acts on or walks to.
                let now = p.current_plan().find_map(|a| match *a {
                    Action::Grab { obj } | Action::Putback { obj, .. } | Action::Putin { obj, .. } => Some(obj),
                    Action::Walktowards { target: Target::Object(obj) } => Some(obj),
                    _ => None,
                });
                let others: Vec<Vec<Action>> =
                    open.iter().filter(|sg| Some(sg.obj()) != now).filter_map(|sg| script_steps(sc, st, me, sg).map(|p| p.0)).collect();
                if others.is_empty() {
                    return false;
                }
                let k = self.rng.random_range(0..others.len());
                p.set_plan(others[k].clone());
                true
            }
        }
    }

    fn chooser_act(&mut self, o: &Observation<'_>) -> Action {
        match &mut self.chooser {
            Chooser::Planner(p) => {
                // Back from a lapse during which the other agent changed something: the
                // replan the planner's rule would have made then.
                let forced = std::mem::take(&mut self.missed_change);
                p.must_replan = forced;
                let a = p.act(o);
                p.must_replan = false;
                a
            }
            Chooser::Boltzmann(b) => b.act(o),
        }
    }
}

impl Policy for NoisyMain {
    fn act(&mut self, o: &Observation<'_>) -> Action {
        let (sc, st, me) = (o.scene, o.state, o.me);
        if self.goal().is_satisfied(sc, st) {
            return self.chooser_act(o);
        }
        if self.pause_left > 0 {
            self.pause_left -= 1;
            self.note_missed(o);
            return Action::Noop;
        }
        // No draw at all at rate 0: `distracted:0` is the planner's trajectory exactly.
        if self.rate > 0.0 && self.rng.random_bool(self.rate) {
            match self.rng.random_range(0..3u32) {
                0 => {
                    self.lapses.pauses += 1;
                    self.pause_left = self.rng.random_range(0..3u32);
                    self.note_missed(o);
                    return Action::Noop;
                }
                1 => {
                    if let Some(f) = self.detour_target(sc, st, me) {
                        self.lapses.detours += 1;
                        self.note_missed(o);
                        // One step of the walk; the chooser takes over again next step.
                        return Action::Walktowards { target: Target::Furniture(f) };
                    }
                }
                _ => {
                    if self.change_mind(sc, st, me) {
                        self.lapses.changes_of_mind += 1;
                    }
                }
            }
        }
        self.chooser_act(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_takes_its_metres_at_the_speed_rounded_up_and_at_least_one_step() {
        assert_eq!(walk_steps(0.0, 1.0), 1, "arriving where one stands is a step");
        assert_eq!(walk_steps(0.4, 1.0), 1);
        assert_eq!(walk_steps(1.0, 1.0), 1);
        assert_eq!(walk_steps(1.01, 1.0), 2);
        assert_eq!(walk_steps(5.5, 1.0), 6);
        assert_eq!(walk_steps(5.5, 3.0), 2);
    }
}
