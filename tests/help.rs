//! HelpPlanner on a hand-built state: disturbance, candidate set, values, the choice.
#![cfg(not(target_arch = "wasm32"))]

mod common;
use common::*;
use nopa::nopa::help::{candidates, choose, disturbance, Edge, HelpConfig};
use nopa::nopa::Particle;
use nopa::planner::{PlannerConfig, Prediction};
use nopa::task::{Goal, GoalPred, Rel};
use nopa::world::*;

fn particle(obj: GoalClass, furniture: FurnId, rel: Rel) -> Particle {
    Particle { goal: Goal { preds: vec![GoalPred { rel, obj, container: furniture, count: 1 }] }, plan: Prediction::default(), rejected_by: None }
}

#[test]
fn disturbance_counts_class_edges_moved_from_the_start() {
    let sc = scene();
    let s0 = state(&sc);
    let to_dw = Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside };
    assert_eq!(disturbance(&sc, &s0, &s0, &to_dw), 2.0, "one class edge removed, one added");
    let mut moved = s0.clone();
    moved.objects[PLATE.index()] = Placement::In(DISHWASHER);
    let back = Edge { obj: PLATE, furniture: TABLE, rel: Rel::On };
    assert_eq!(disturbance(&sc, &s0, &moved, &back), -2.0, "putting back undoes the change");
    let mut held = s0.clone();
    held.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    assert_eq!(disturbance(&sc, &s0, &held, &to_dw), 2.0, "from the hand: +1, and +1 for the lost ON edge");
}

#[test]
fn a_certain_goal_edge_is_chosen_and_an_uncertain_one_is_not() {
    let sc = scene();
    let s0 = state(&sc);
    let cfg = HelpConfig::default();
    let pc = PlannerConfig::helper();
    // All 4 particles want the plate in the dishwasher.
    let ps: Vec<Particle> = (0..4).map(|_| particle(GoalClass::Plate, DISHWASHER, Rel::Inside)).collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let c = candidates(&cfg, &pc, &sc, &s0, &s0, AgentId::Helper, &refs);
    let best = &c[0];
    assert_eq!(best.edge, Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside });
    assert_eq!((best.p, best.l_m, best.disturbance), (1.0, 100.0, 2.0));
    assert_eq!(best.value, cfg.w_r * (best.l_m - best.l_h).min(cfg.benefit_cap) - cfg.w_m * 2.0);
    let chosen = choose(&c, &cfg, None).expect("value 10 beats the threshold 3");
    assert_eq!(chosen.first, Action::Walktowards { target: Target::Object(PLATE) });
    // Split evenly over 4 containers, no edge is worth acting on.
    let ps: Vec<Particle> = [DISHWASHER, FRIDGE, SOFA, TABLE]
        .into_iter()
        .map(|f| particle(GoalClass::Apple, f, if f == SOFA || f == TABLE { Rel::On } else { Rel::Inside }))
        .collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let c = candidates(&cfg, &pc, &sc, &s0, &s0, AgentId::Helper, &refs);
    assert!(c.iter().all(|x| x.p <= 0.25 + 1e-9 || x.back));
    assert!(choose(&c, &cfg, None).is_none(), "{:?}", c.first());
}

#[test]
fn a_moved_object_no_longer_needed_is_put_back() {
    let sc = scene();
    let s0 = state(&sc);
    // The helper holds the plate it took from the table, next to the table; no particle wants it.
    let mut st = at(&sc, s0.clone(), AgentId::Helper, TABLE);
    st.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    let cfg = HelpConfig::default();
    let c = candidates(&cfg, &PlannerConfig::helper(), &sc, &s0, &st, AgentId::Helper, &[]);
    let chosen = choose(&c, &cfg, None).expect("putting back is worth it");
    assert!(chosen.back);
    assert_eq!(chosen.first, Action::Putback { obj: PLATE, furniture: TABLE });
}
