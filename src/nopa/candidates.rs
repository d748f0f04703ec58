//! The HelpPlanner's candidate list (paper §IV-C): every subgoal edge the particles
//! suggest, scored by V = w_r·(L_M − L_H)·p − w_c·L_back·(1 − p) − w_m·(1 − p)·D, plus
//! handovers (`offer`) and putting back what the helper moved (return edges).

use super::help::{disturbance, edge_stats, edges, helper_plan, wanted_where_it_is, Candidate, Edge, HelpConfig, HelpEdge, HelpInput};
use crate::planner::PlannerConfig;

/// Scores every candidate; sorted best first.
pub fn candidates(cfg: &HelpConfig, planner: &PlannerConfig, inp: &HelpInput<'_>) -> Vec<Candidate> {
    let HelpInput { scene, s0, st, me, particles, moved } = *inp;
    let now: Vec<Edge> = edges(scene, st);
    let (l_m, p) = edge_stats(cfg, scene, particles);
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
        let value = cfg.w_r * (lm - lh).min(cfg.benefit_cap) * pe.min(1.0) - cfg.w_c * back * (1.0 - pe).max(0.0) - cfg.w_m * (1.0 - pe).max(0.0) * d;
        out.push(Candidate { edge: HelpEdge::Place(*e), back: false, p: pe, l_m: lm, l_h: lh, disturbance: d, value, first });
    }
    if cfg.offer_edges {
        out.extend(super::offer::offer_candidates(cfg, planner, inp, &l_m));
    }
    if cfg.return_edges && cfg.w_m > 0.001 {
        // Unlike the original, which offered every initial edge back, only objects this
        // helper moved and no particle wants where they are now: otherwise the helper
        // undid the main agent's finished subgoals whenever the belief drifted.
        for e in edges(scene, s0) {
            if now.contains(&e) || !moved.contains(&e.obj) || wanted_where_it_is(scene, st, particles, e.obj) {
                continue;
            }
            let d = disturbance(scene, s0, st, &e);
            let Some((first, lh, _)) = helper_plan(scene, st, me, &e, planner) else { continue };
            if d == 0.0 || lh == 0.0 {
                continue;
            }
            let value = -cfg.w_c * lh - cfg.w_m * d;
            out.push(Candidate { edge: HelpEdge::Place(e), back: true, p: 1.0, l_m: 0.0, l_h: lh, disturbance: d, value, first });
        }
    }
    out.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.l_h.total_cmp(&b.l_h)));
    out
}
