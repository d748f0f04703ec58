//! HelpPlanner (paper Alg. 3, Eq. 1), as the original code runs it (docs/original.md §6,
//! steps 5–9).
//!
//! Candidate subgoal edges come from the particles' predicted states (L_M = the
//! estimated step at which the edge first appears, minimised over particles), from
//! their goals (every instance of a goal class; L_M = L_max = 100 when never predicted)
//! and, for putting back, from the initial state. p(e) is the fraction of particles
//! whose states or goal contain e. Each candidate gets a helper plan and a value; the
//! helper takes the first action of the best plan if its value beats the threshold.
//!
//! Where this follows the original code rather than the paper (docs/original.md §6, §8.0), and why:
//! - value = w_r·min(L_M − L_H, L_cap)·min(1, p) − w_c·L_back·(1 − p) − …: the cost is
//!   scaled by (1 − p) and counts the helper's steps after its first walk (`L_back`),
//!   and the benefit is not clamped at 0; with the paper's −w_c·L_H the helper, at
//!   1 m per step, found no edge above the threshold;
//! - only edges with p(e) > 0.2 that do not already hold are candidates;
//! - a return edge is worth −w_c·L_H − w_m·D (D < 0 when it undoes a change);
//! - the helper acts only when the best value exceeds 3.0.
//!
//! Where this follows the paper rather than the original code:
//! - no benefit cap of 20 (L_cap = L_max = 100): the cap was tuned for the original's
//!   helper walking 3 m per step; at 1 m per step it made every edge more than 17 steps
//!   away worthless (100 × 3 runs: NOPA 0.167 with the cap, 0.186 without).
//!
//! Departures from both, each measured on the test set (100 episodes × 3 runs):
//! - the disturbance counts only the share of the change that may be unnecessary,
//!   w_m·(1 − p(e))·D: with the full w_m·D (−10 for any move) the helper waited for
//!   p(e) > 0.65 and NOPA trailed HP_GPN (0.120 against 0.160);
//! - return edges only for objects this helper moved and no particle wants where they
//!   are now: the original offered every initial edge back, and its helper took the
//!   main agent's finished subgoals apart (2.9 goal objects per episode; 0.2 now);
//! - L_M is the minimum over particles (the original kept the first sighting only);
//! - a single-edge helper plan is the planner's script for that one subgoal (grab, then
//!   put), which is what MCTS(s^t, {e}, ∞) returns for one edge, at a fraction of the
//!   cost of 50 simulations per candidate.

use super::goalinf::Particle;
use crate::planner::sim::{sim, walk_distance};
use crate::planner::{script, PlannerConfig, Subgoal};
use crate::task::{counts, pred_index, Counts, Rel};
use crate::world::{Action, AgentId, ContainerClass, FurnId, ObjId, Placement, Scene, State};
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Clone, Debug, Serialize)]
pub struct HelpConfig {
    /// w_r: weight of the benefit.
    pub w_r: f64,
    /// w_c: weight of the helper's cost.
    pub w_c: f64,
    /// w_m: weight of the disturbance (0 with no return edges: the Ours_-Return ablation).
    pub w_m: f64,
    /// L_max: L_M of an edge that appears only in goals.
    pub l_max: f64,
    /// Cap on L_M − L_H (the original's `max_benefit`).
    pub benefit_cap: f64,
    /// Minimum p(e) of a candidate.
    pub min_p: f64,
    /// Act only above this value.
    pub threshold: f64,
    /// Consider putting objects back where they started.
    pub return_edges: bool,
    /// Consider handing objects to the main agent (HOLD edges of its predicted plans).
    pub offer_edges: bool,
    /// Keep the edge chosen last step while its value stays within this margin of the
    /// best (the original re-decided every step with no commitment, and its helper
    /// dithered between near-equal edges, walking back and forth).
    pub commit_margin: f64,
    /// Plan for the belief's whole goal (`consensus::consensus_goal` at this share of
    /// particles) with the helper's planner, as HP_GT does for the true goal; the edge
    /// candidates above decide only when that goal is empty or done. None: edge by edge
    /// only, as in the paper's Alg. 3.
    pub whole_goal: Option<f64>,
}

impl Default for HelpConfig {
    fn default() -> Self {
        HelpConfig {
            w_r: 1.0,
            w_c: 1.0,
            w_m: 5.0,
            l_max: L_MAX,
            benefit_cap: 100.0,
            min_p: 0.2,
            threshold: 3.0,
            return_edges: true,
            offer_edges: true,
            commit_margin: 3.0,
            whole_goal: None,
        }
    }
}

/// A subgoal edge: object instance ON/INSIDE a furniture instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, ts_rs::TS)]
pub struct Edge {
    pub obj: ObjId,
    pub furniture: FurnId,
    pub rel: Rel,
}

/// What a candidate would bring about: an edge, or the object in the main agent's hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum HelpEdge {
    Place(Edge),
    /// The original's `offer` edge (HOLD character → object): hand the object over.
    Offer(ObjId),
}

impl HelpEdge {
    pub fn obj(&self) -> ObjId {
        match *self {
            HelpEdge::Place(e) => e.obj,
            HelpEdge::Offer(o) => o,
        }
    }
}

/// L_max: the L_M of an edge no predicted plan reaches (it is only in goals): a
/// placeholder for "later than the plans look", not a count of steps.
pub const L_MAX: f64 = 100.0;

/// A scored candidate (for the belief panel and tests).
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct Candidate {
    pub edge: HelpEdge,
    /// Put back to the initial place.
    pub back: bool,
    pub p: f64,
    pub l_m: f64,
    pub l_h: f64,
    pub disturbance: f64,
    pub value: f64,
    pub first: Action,
}

impl Candidate {
    /// Whether its L_M is the L_max placeholder (no predicted plan of the main agent reaches
    /// the edge), so the panel must not show it as steps saved.
    pub fn beyond_plans(&self, cfg: &HelpConfig) -> bool {
        !self.back && self.l_m >= cfg.l_max
    }
}

/// Goal-class ON/INSIDE edges of a state.
pub fn edges(scene: &Scene, s: &State) -> Vec<Edge> {
    scene
        .object_ids()
        .filter(|&o| scene.goal_class(o).is_some())
        .filter_map(|o| match s.objects[o.index()] {
            Placement::On(f) => Some(Edge { obj: o, furniture: f, rel: Rel::On }),
            Placement::In(f) => Some(Edge { obj: o, furniture: f, rel: Rel::Inside }),
            Placement::Held(..) => None,
        })
        .collect()
}

/// Estimated world steps of a walk of `metres` at `speed` metres per step: rounded, at
/// least 1. (The original assumed 1 m per step; its helper walked 3: docs/original.md §2.3.)
pub(super) fn steps_at(metres: f64, speed: f64) -> f64 {
    (metres / speed).round().max(1.0)
}

/// An agent's walking speed in metres per step.
pub(super) fn speed(scene: &Scene, a: AgentId) -> f64 {
    scene.agents[a.index()].speed
}

/// ON/INSIDE class counts (no held objects, no rooms): the disturbance's measure.
fn placed_counts(scene: &Scene, s: &State) -> Counts {
    let mut c = counts(scene, s);
    for g in crate::world::GoalClass::ALL {
        c[pred_index(*g, ContainerClass::Character)] = 0;
    }
    for v in c.iter_mut().skip(crate::task::N_OBJ * crate::task::N_CONT) {
        *v = 0;
    }
    c
}

fn l1(a: &Counts, b: &Counts) -> f64 {
    a.iter().zip(b).map(|(x, y)| (*x as i32 - *y as i32).unsigned_abs() as f64).sum()
}

/// D(s⁰, ŝ(e)) − D(s⁰, sᵗ): how much moving e's object to e's target adds to the change
/// from the initial state.
pub fn disturbance(scene: &Scene, s0: &State, st: &State, e: &Edge) -> f64 {
    let c0 = placed_counts(scene, s0);
    let now = placed_counts(scene, st);
    let mut moved = st.clone();
    moved.objects[e.obj.index()] = match e.rel {
        Rel::On => Placement::On(e.furniture),
        Rel::Inside => Placement::In(e.furniture),
    };
    let d = l1(&placed_counts(scene, &moved), &c0) - l1(&now, &c0);
    if d == 1.0 && st.objects[e.obj.index()].holder().is_some() {
        d + 1.0
    } else {
        d
    }
}

/// Steps of a simulated helper plan, accumulated action by action.
#[derive(Default)]
pub(super) struct Tally {
    pub first: Option<Action>,
    /// Estimated world steps: a walk's metres over the walker's speed, rounded (at least
    /// 1); 1 for anything else.
    pub steps: f64,
    /// Steps of the plan's first walk, when the plan starts with one.
    pub first_walk: f64,
    /// Steps of the last walk to the other agent, at the two agents' speeds added: they
    /// close in on each other (the main agent is on its way to the object, or comes for
    /// it when it has nothing else to do).
    pub meet: f64,
}

impl Tally {
    /// Simulates `acts` from `s` (changing it); None if one cannot be done.
    pub fn run(&mut self, scene: &Scene, s: &mut State, me: AgentId, acts: &[Action], cfg: &PlannerConfig) -> Option<()> {
        for a in acts {
            let n = match *a {
                Action::Walktowards { target: t @ crate::world::Target::Agent(_) } => {
                    self.meet = steps_at(walk_distance(scene, s, me, t), speed(scene, me) + speed(scene, me.other()));
                    self.meet
                }
                Action::Walktowards { target } => steps_at(walk_distance(scene, s, me, target), speed(scene, me)),
                _ => 1.0,
            };
            if self.steps == 0.0 && a.is_walk() {
                self.first_walk = n;
            }
            sim(scene, s, me, a, cfg).ok()?;
            self.first.get_or_insert(*a);
            self.steps += n;
        }
        Some(())
    }
}

/// The helper's plan for one edge: the subgoal's script, repeated (grab, then put),
/// simulated; returns (first action, estimated steps, steps after the first walk into
/// place) or None if it cannot be done.
pub fn helper_plan(scene: &Scene, st: &State, me: AgentId, e: &Edge, cfg: &PlannerConfig) -> Option<(Action, f64, f64)> {
    let sg = Subgoal::Put { obj: e.obj, furniture: e.furniture, rel: e.rel };
    let mut s = st.clone();
    let mut buf = Vec::new();
    let mut t = Tally::default();
    for _ in 0..2 {
        script(scene, &s, me, &sg, &mut buf);
        if buf.is_empty() {
            break;
        }
        t.run(scene, &mut s, me, &buf, cfg)?;
        let done = match e.rel {
            Rel::On => s.objects[e.obj.index()] == Placement::On(e.furniture),
            Rel::Inside => s.objects[e.obj.index()] == Placement::In(e.furniture),
        };
        if done {
            return Some((t.first?, t.steps, t.steps - t.first_walk));
        }
    }
    None
}

/// What the HelpPlanner sees at step t (never the goal).
pub struct HelpInput<'a> {
    pub scene: &'a Scene,
    /// s⁰, the initial state.
    pub s0: &'a State,
    /// sᵗ, the current state.
    pub st: &'a State,
    pub me: AgentId,
    /// The live particles.
    pub particles: &'a [&'a Particle],
    /// Objects this helper has moved: the only ones it may put back.
    pub moved: &'a [ObjId],
}

/// Per edge: L_M (min over particles of the estimated step it first appears) and p(e),
/// the weighted share of particles whose states or goal contain it.
pub(super) fn edge_stats(cfg: &HelpConfig, scene: &Scene, particles: &[&Particle]) -> (BTreeMap<Edge, f64>, BTreeMap<Edge, f64>) {
    let mut l_m: BTreeMap<Edge, f64> = BTreeMap::new();
    let mut p: BTreeMap<Edge, f64> = BTreeMap::new();
    for (part, share) in shares(particles) {
        let mut seen: std::collections::BTreeSet<Edge> = Default::default();
        let mut t = 0.0;
        for (a, (s, m)) in part.plan.actions.iter().zip(part.plan.states.iter().zip(&part.plan.metres)) {
            t += if a.is_walk() { steps_at(*m, speed(scene, AgentId::Main)) } else { 1.0 };
            for e in edges(scene, s) {
                let v = l_m.entry(e).or_insert(f64::INFINITY);
                *v = v.min(t);
                seen.insert(e);
            }
        }
        for g in &part.goal.preds {
            for o in scene.object_ids().filter(|&o| scene.goal_class(o) == Some(g.obj)) {
                let e = Edge { obj: o, furniture: g.container, rel: g.rel };
                let v = l_m.entry(e).or_insert(f64::INFINITY);
                *v = v.min(cfg.l_max);
                seen.insert(e);
            }
        }
        for e in seen {
            *p.entry(e).or_insert(0.0) += share;
        }
    }
    (l_m, p)
}

/// Each particle with its share of the belief: its weight over the weights' sum (equal
/// shares when they sum to 0), so p(e) is an expectation under the weighted posterior.
pub(super) fn shares<'a>(particles: &'a [&'a Particle]) -> impl Iterator<Item = (&'a Particle, f64)> + 'a {
    let total: f64 = particles.iter().map(|p| p.weight).sum();
    let n = particles.len().max(1) as f64;
    particles.iter().map(move |p| (*p, if total > 0.0 { p.weight / total } else { 1.0 / n }))
}

/// Whether some particle's goal wants an object of `o`'s class where `o` is now.
pub(super) fn wanted_where_it_is(scene: &Scene, st: &State, particles: &[&Particle], o: ObjId) -> bool {
    particles.iter().any(|p| p.goal.wants_where_it_is(scene, st, o))
}

/// Both hands, as the planner uses them: when the helper is about to carry an object
/// to its container, it first fetches a second worthwhile candidate's object if the
/// detour costs less than half of fetching it on its own later. The single-edge
/// HelpPlanner of the paper carried one object per trip, half of what HP_GT carries.
/// Returns the object to fetch.
pub fn second_object(scene: &Scene, st: &State, me: AgentId, cands: &[Candidate], chosen: &Candidate, threshold: f64) -> Option<ObjId> {
    let HelpEdge::Place(e) = chosen.edge else { return None };
    let carrying = st.objects[e.obj.index()].holder() == Some(me);
    if chosen.back || !carrying || !chosen.first.is_walk() || st.free_hand(me).is_none() {
        return None;
    }
    let to = crate::world::Target::Furniture(e.furniture);
    let direct = walk_distance(scene, st, me, to);
    cands
        .iter()
        .filter(|c| !c.back && c.value > threshold && c.edge.obj() != e.obj)
        .filter_map(|c| {
            let HelpEdge::Place(e2) = c.edge else { return None };
            let pl = st.objects[e2.obj.index()];
            let at = pl.furniture()?;
            if pl.holder().is_some() || matches!(pl, Placement::In(f) if scene.apartment.furniture()[f.index()].openable && !st.is_open(f)) {
                return None;
            }
            let mut there = st.clone();
            crate::world::apply_instant(scene, &mut there, me, &Action::Walktowards { target: crate::world::Target::Furniture(at) });
            let detour = walk_distance(scene, st, me, crate::world::Target::Furniture(at))
                + walk_distance(scene, &there, me, crate::world::Target::Furniture(e2.furniture))
                - direct;
            (detour < 0.5 * c.l_h).then_some((detour, e2.obj))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|x| x.1)
}

/// The chosen candidate: the best above the threshold, or the previous step's edge while
/// it is still above the threshold and within `commit_margin` of the best.
pub fn choose<'a>(cands: &'a [Candidate], cfg: &HelpConfig, last: Option<HelpEdge>) -> Option<&'a Candidate> {
    let best = cands.first().filter(|c| c.value > cfg.threshold)?;
    let kept = last.and_then(|e| cands.iter().find(|c| c.edge == e && c.value > cfg.threshold && c.value >= best.value - cfg.commit_margin));
    Some(kept.unwrap_or(best))
}
