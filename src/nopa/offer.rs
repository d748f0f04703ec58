//! Offer edges (the original's HOLD → `offer`): when the object is certain and its
//! place is not, the helper hands the object to the main agent (paper Fig. 1).

use super::help::{edges, shares, speed, steps_at, wanted_where_it_is, Candidate, Edge, HelpConfig, HelpEdge, HelpInput, Tally};
use crate::planner::sim::walk_distance;
use crate::planner::{script, PlannerConfig, Subgoal};
use crate::task::Rel;
use crate::world::{Action, AgentId, FurnId, ObjId, Scene, State};
use std::collections::BTreeMap;

/// The helper's plan to hand `o` over: grab it (unless held), walk to the main agent,
/// give; returns (first action, estimated steps, steps after the first walk, steps of
/// the main agent's walk to the meeting point).
pub fn offer_plan(scene: &Scene, st: &State, me: AgentId, o: ObjId, cfg: &PlannerConfig) -> Option<(Action, f64, f64, f64)> {
    let mut s = st.clone();
    let mut acts = Vec::new();
    if s.objects[o.index()].holder() != Some(me) {
        let f = s.objects[o.index()].furniture()?;
        script(scene, &s, me, &Subgoal::Put { obj: o, furniture: f, rel: Rel::On }, &mut acts);
    }
    acts.push(Action::Walktowards { target: crate::world::Target::Agent(me.other()) });
    acts.push(Action::Give { obj: o });
    let mut t = Tally::default();
    t.run(scene, &mut s, me, &acts, cfg)?;
    Some((t.first?, t.steps, t.steps - t.first_walk, t.meet))
}

/// Offer candidates, per goal class c (the instance is the planner's arbitrary choice):
/// p = the weighted share of particles whose predicted plan has the main agent holding a c
/// or whose goal still needs one; the benefit is the step at which a c would land in
/// place without help (L_M, min over its edges) minus the helper's handover and the
/// main agent's remaining walk (back from the meeting point) and put (mean over the
/// particles needing c).
pub(super) fn offer_candidates(cfg: &HelpConfig, planner: &PlannerConfig, inp: &HelpInput<'_>, l_m: &BTreeMap<Edge, f64>) -> Vec<Candidate> {
    let HelpInput { scene, st, me, particles, .. } = *inp;
    let now = edges(scene, st);
    let mut out = Vec::new();
    for c in crate::world::GoalClass::ALL.iter().copied() {
        let mut p = 0.0;
        let mut rest = Vec::new();
        for (part, share) in shares(particles) {
            let holds = part.plan.states.iter().any(|s| {
                s.hands(AgentId::Main).into_iter().flatten().any(|o| scene.goal_class(o) == Some(c))
            });
            let needs: Vec<FurnId> = (0..part.goal.preds.len())
                .filter(|&g| part.goal.preds[g].obj == c && part.goal.satisfied_count(scene, st, g) < part.goal.preds[g].count)
                .map(|g| part.goal.preds[g].container)
                .collect();
            if holds || !needs.is_empty() {
                p += share;
            }
            for f in needs {
                rest.push(steps_at(walk_distance(scene, st, AgentId::Main, crate::world::Target::Furniture(f)), speed(scene, AgentId::Main)) + 1.0);
            }
        }
        if p <= cfg.min_p || rest.is_empty() {
            continue;
        }
        let rest = rest.iter().sum::<f64>() / rest.len() as f64;
        let lm = l_m.iter().filter(|(e, _)| scene.goal_class(e.obj) == Some(c) && !now.contains(e)).map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
        if !lm.is_finite() {
            continue;
        }
        for o in scene.object_ids().filter(|&o| scene.goal_class(o) == Some(c)) {
            let pl = st.objects[o.index()];
            if pl.holder() == Some(me.other()) || (pl.holder().is_none() && wanted_where_it_is(scene, st, particles, o)) {
                continue;
            }
            let Some((first, lh, back, meet)) = offer_plan(scene, st, me, o, planner) else { continue };
            let rest = rest + meet;
            let d = 2.0; // the original's disturbance of an offer edge
            let value = cfg.w_r * (lm - lh - rest).min(cfg.benefit_cap) * p.min(1.0)
                - cfg.w_c * back * (1.0 - p).max(0.0)
                - cfg.w_m * (1.0 - p).max(0.0) * d;
            out.push(Candidate { edge: HelpEdge::Offer(o), back: false, p, l_m: lm, l_h: lh + rest, disturbance: d, value, first });
        }
    }
    out
}
