//! GoalInf: the "contains" rule case by case, and survivors that explain the observed actions.
#![cfg(not(target_arch = "wasm32"))]

mod common;
use common::*;
use nopa::agents::HelperKind;
use nopa::eval::{run_episode, testset, RunConfig};
use nopa::nopa::contains::contains;
use nopa::nopa::{GoalInf, GoalInfConfig};
use nopa::world::*;

fn walk_f(f: FurnId) -> Action {
    Action::Walktowards { target: Target::Furniture(f) }
}
fn walk_o(o: ObjId) -> Action {
    Action::Walktowards { target: Target::Object(o) }
}

#[test]
fn contains_cases() {
    let sc = scene();
    let s = state(&sc);
    // A plan: walk to the apple (in the fridge), open the fridge, grab it, walk to the table, put it on.
    let plan = [walk_o(APPLE), Action::Open { furniture: FRIDGE }, Action::Grab { obj: APPLE }, walk_f(TABLE), Action::Putback { obj: APPLE, furniture: TABLE }];
    let states: Vec<&State> = std::iter::repeat_n(&s, plan.len()).collect();
    let c = |a: Action| contains(&sc, &s, &a, &plan, &states);
    assert!(c(walk_o(APPLE)), "same walk");
    assert!(c(walk_f(FRIDGE)), "walking to the fridge heads where the plan's walk to the apple ends");
    assert!(c(walk_f(TABLE)));
    assert!(!c(walk_f(SOFA)), "a walk the plan never makes");
    assert!(!c(walk_o(REMOTE)), "a walk to an object of another class, elsewhere");
    assert!(c(Action::Walktowards { target: Target::Room(LIVING) }), "walks to rooms carry no evidence");
    assert!(c(Action::Noop));
    assert!(c(Action::Open { furniture: FRIDGE }));
    assert!(!c(Action::Open { furniture: DISHWASHER }));
    assert!(!c(Action::Close { furniture: FRIDGE }));
    assert!(c(Action::Grab { obj: APPLE }));
    assert!(!c(Action::Grab { obj: PLATE }), "another class");
    assert!(c(Action::Putback { obj: APPLE, furniture: TABLE }));
    assert!(!c(Action::Putback { obj: APPLE, furniture: SOFA }), "another container");
    assert!(!c(Action::Putin { obj: APPLE, furniture: TABLE }), "another relation");
    assert!(!c(Action::Putback { obj: PLATE, furniture: TABLE }), "another class");
}

/// Over test episodes played by the main agent alone: whenever a round of particles
/// survives an observed put, every survivor's goal has that (class, container) predicate,
/// and every survivor's goal covers all grabbed classes; rejected ones name the action.
#[test]
fn survivors_explain_the_observed_actions() {
    let model = nopa::gpn::shipped(false).unwrap();
    let set = testset::load().unwrap();
    let (mut checked_puts, mut rejections) = (0, 0);
    for (t, ep) in set.iter().step_by(9) {
        let traj = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() }).expect("runs");
        let mut gi = GoalInf::new(GoalInfConfig::default(), t.id as u64);
        let mut s = ep.init.clone();
        for rec in &traj.steps {
            let next = step(&ep.scene, &s, rec.actions).0;
            let round = gi.rounds;
            gi.observe(&model, &ep.scene, &ep.init, &s, &next, Some((rec.actions[0], rec.outcomes[0])));
            for p in gi.alive() {
                assert!(nopa::gpn::propose::covers(&p.goal, &gi.grabbed), "a survivor lacks a grabbed class");
            }
            if gi.rounds == round {
                rejections += gi.particles.iter().filter(|p| p.rejected_by == Some(rec.actions[0])).count();
                if let (Action::Putback { obj, furniture } | Action::Putin { obj, furniture }, Ok(_)) = (rec.actions[0], rec.outcomes[0]) {
                    let class = ep.scene.goal_class(obj);
                    for p in gi.alive() {
                        assert!(p.goal.preds.iter().any(|g| Some(g.obj) == class && g.container == furniture), "survivor {:?} ignores the put", p.goal);
                    }
                    checked_puts += 1;
                }
            }
            s = next;
        }
    }
    assert!(checked_puts > 5 && rejections > 20, "puts checked {checked_puts}, rejections {rejections}");
}
