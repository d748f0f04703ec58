//! HelpPlanner (paper Alg. 3, Eq. 1), as the original code runs it (spec §6 steps 5–9).
//!
//! Candidate subgoal edges come from the particles' predicted states (L_M = the
//! estimated step at which the edge first appears, minimised over particles), from
//! their goals (every instance of a goal class; L_M = L_max = 100 when never predicted)
//! and, for putting back, from the initial state. p(e) is the fraction of particles
//! whose states or goal contain e. Each candidate gets a helper plan and a value; the
//! helper takes the first action of the best plan if its value beats the threshold.
//!
//! Where this follows the original code rather than the paper, and why (each was needed
//! for the helper to act at all with w_m = 5, or is how the reported numbers were made):
//! - value = w_r·min(L_M − L_H, L_cap)·min(1, p) − w_c·L_back·(1 − p) − w_m·D: the
//!   cost is scaled by (1 − p) and counts the helper's steps after its first walk into
//!   a room (`L_back`); the paper's −w_c·L_H would, with the disturbance of any move
//!   (D = 2, i.e. −10), leave no edge above the threshold;
//! - the benefit is capped at L_cap = 20 and not clamped at 0;
//! - only edges with p(e) > 0.2 that do not already hold are candidates;
//! - a return edge is worth −w_c·L_H − w_m·D (D < 0 when it undoes a change);
//! - the helper acts only when the best value exceeds 3.0.
//!
//! Departures from the original: L_M is the minimum over particles (the original kept the
//! first sighting only); a single-edge helper plan is the planner's script for that one
//! subgoal (grab, then put), which is what MCTS(s^t, {e}, ∞) returns for one edge, at a
//! fraction of the cost of 50 simulations per candidate.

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
    /// Keep the edge chosen last step while its value stays within this margin of the
    /// best (the original re-decided every step with no commitment, and its helper
    /// dithered between near-equal edges, walking back and forth).
    pub commit_margin: f64,
}

impl Default for HelpConfig {
    fn default() -> Self {
        HelpConfig {
            w_r: 1.0,
            w_c: 1.0,
            w_m: 5.0,
            l_max: 100.0,
            benefit_cap: 20.0,
            min_p: 0.2,
            threshold: 3.0,
            return_edges: true,
            commit_margin: 3.0,
        }
    }
}

/// A subgoal edge: object instance ON/INSIDE a furniture instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Edge {
    pub obj: ObjId,
    pub furniture: FurnId,
    pub rel: Rel,
}

/// A scored candidate (for the belief panel and tests).
#[derive(Clone, Debug, Serialize)]
pub struct Candidate {
    pub edge: Edge,
    /// Put back to the initial place.
    pub back: bool,
    pub p: f64,
    pub l_m: f64,
    pub l_h: f64,
    pub disturbance: f64,
    pub value: f64,
    pub first: Action,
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

/// Estimated world steps of an action: its metres walked, rounded, at least 1.
fn steps_of(metres: f64) -> f64 {
    metres.round().max(1.0)
}

/// ON/INSIDE class counts (no held objects, no rooms): the disturbance's measure.
fn placed_counts(scene: &Scene, s: &State) -> Counts {
    let mut c = counts(scene, s);
    for g in crate::world::GoalClass::ALL {
        c[pred_index(*g, ContainerClass::Character)] = 0;
    }
    for v in c.iter_mut().skip(crate::task::predicates::N_OBJ * crate::task::predicates::N_CONT) {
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

/// The helper's plan for one edge: the subgoal's script, repeated (grab, then put),
/// simulated; returns (first action, estimated steps, steps after the first walk into
/// place) or None if it cannot be done.
pub fn helper_plan(scene: &Scene, st: &State, me: AgentId, e: &Edge, cfg: &PlannerConfig) -> Option<(Action, f64, f64)> {
    let sg = Subgoal::Put { obj: e.obj, furniture: e.furniture, rel: e.rel };
    let mut s = st.clone();
    let mut buf = Vec::new();
    let mut first = None;
    let (mut steps, mut first_walk) = (0.0, 0.0);
    for _ in 0..2 {
        script(scene, &s, me, &sg, &mut buf);
        if buf.is_empty() {
            break;
        }
        for a in &buf {
            let n = match *a {
                Action::Walktowards { target } => steps_of(walk_distance(scene, &s, me, target)),
                _ => 1.0,
            };
            if steps == 0.0 && a.is_walk() {
                first_walk = n;
            }
            sim(scene, &mut s, me, a, cfg).ok()?;
            first.get_or_insert(*a);
            steps += n;
        }
        let done = match e.rel {
            Rel::On => s.objects[e.obj.index()] == Placement::On(e.furniture),
            Rel::Inside => s.objects[e.obj.index()] == Placement::In(e.furniture),
        };
        if done {
            return Some((first?, steps, steps - first_walk));
        }
    }
    None
}

/// Scores every candidate; sorted best first.
pub fn candidates(
    cfg: &HelpConfig,
    planner: &PlannerConfig,
    scene: &Scene,
    s0: &State,
    st: &State,
    me: AgentId,
    particles: &[&Particle],
) -> Vec<Candidate> {
    let now: Vec<Edge> = edges(scene, st);
    let mut l_m: BTreeMap<Edge, f64> = BTreeMap::new();
    let mut p: BTreeMap<Edge, f64> = BTreeMap::new();
    let k = particles.len().max(1) as f64;
    for part in particles {
        let mut seen: std::collections::BTreeSet<Edge> = Default::default();
        let mut t = 0.0;
        for (a, (s, m)) in part.plan.actions.iter().zip(part.plan.states.iter().zip(&part.plan.metres)) {
            t += if a.is_walk() { steps_of(*m) } else { 1.0 };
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
            *p.entry(e).or_insert(0.0) += 1.0 / k;
        }
    }
    let mut out = Vec::new();
    for (e, &lm) in &l_m {
        let pe = p.get(e).copied().unwrap_or(0.0);
        if lm <= 1.0 || pe <= cfg.min_p || now.contains(e) {
            continue;
        }
        let d = disturbance(scene, s0, st, e);
        if d < 0.0 {
            continue;
        }
        let Some((first, lh, back)) = helper_plan(scene, st, me, e, planner) else { continue };
        let value = cfg.w_r * (lm - lh).min(cfg.benefit_cap) * pe.min(1.0) - cfg.w_c * back * (1.0 - pe).max(0.0) - cfg.w_m * d;
        out.push(Candidate { edge: *e, back: false, p: pe, l_m: lm, l_h: lh, disturbance: d, value, first });
    }
    if cfg.return_edges && cfg.w_m > 0.001 {
        for e in edges(scene, s0) {
            if now.contains(&e) {
                continue;
            }
            let d = disturbance(scene, s0, st, &e);
            let Some((first, lh, _)) = helper_plan(scene, st, me, &e, planner) else { continue };
            if d == 0.0 || lh == 0.0 {
                continue;
            }
            let value = -cfg.w_c * lh - cfg.w_m * d;
            out.push(Candidate { edge: e, back: true, p: 1.0, l_m: 0.0, l_h: lh, disturbance: d, value, first });
        }
    }
    out.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.l_h.total_cmp(&b.l_h)));
    out
}

/// The chosen candidate: the best above the threshold, or the previous step's edge while
/// it is still above the threshold and within `commit_margin` of the best.
pub fn choose<'a>(cands: &'a [Candidate], cfg: &HelpConfig, last: Option<Edge>) -> Option<&'a Candidate> {
    let best = cands.first().filter(|c| c.value > cfg.threshold)?;
    let kept = last.and_then(|e| cands.iter().find(|c| c.edge == e && c.value > cfg.threshold && c.value >= best.value - cfg.commit_margin));
    Some(kept.unwrap_or(best))
}
