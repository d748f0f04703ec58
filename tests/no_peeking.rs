//! Helpers see only what the paper allows: the world state and the main agent's
//! actions. The type says so (an `Observation` has no goal; only HP_GT is built from
//! an `OracleGoal`), and behaviour confirms it: handing every other helper a decoy goal
//! changes nothing it does.
#![cfg(not(target_arch = "wasm32"))]

use nopa::agents::{make_helper, HelperKind, Observation, OracleGoal, PlannerAgent, Policy};
use nopa::eval::testset;
use nopa::task::{Episode, Goal, GoalPred, Rel};
use nopa::world::{step, Action, AgentId, GoalClass};

/// Plays `ep` with the main planner and `kind` built from `oracle`; the state hashes.
fn play(ep: &Episode, kind: HelperKind, oracle: &Goal, steps: u32) -> Vec<String> {
    let sc = &ep.scene;
    let mut s = ep.init.clone();
    let mut main = PlannerAgent::main(ep.goal.clone(), 5);
    let mut help = make_helper(kind, sc, &ep.init, &OracleGoal(oracle.clone()), 5);
    let mut last = [None, None];
    let mut out = Vec::new();
    while s.step < steps && !ep.goal.is_satisfied(sc, &s) {
        let a = main.act(&Observation { scene: sc, state: &s, me: AgentId::Main, own_last: last[0], other_last: last[1] });
        let h = if s.step < 2 { Action::Noop } else { help.act(&Observation { scene: sc, state: &s, me: AgentId::Helper, own_last: last[1], other_last: last[0] }) };
        let (n, o) = step(sc, &s, [a, h]);
        last = [Some((a, o[0])), Some((h, o[1]))];
        s = n;
        out.push(s.hash_hex());
    }
    out
}

#[test]
fn no_helper_but_the_oracle_reads_the_goal_it_is_built_with() {
    let set = testset::load().expect("test set");
    let ep = &set.iter().find(|(t, _)| t.task == nopa::task::TaskType::PutFridge).expect("a fridge episode").1;
    // A decoy: a different class in a container of the same apartment.
    let decoy = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Remotecontrol, container: ep.goal.preds[0].container, count: 1 }] };
    assert_ne!(decoy, ep.goal);
    for kind in [HelperKind::HpRg, HelperKind::Nopa, HelperKind::HpGpn, HelperKind::OursNoinvplan] {
        assert_eq!(play(ep, kind, &ep.goal, 30), play(ep, kind, &decoy, 30), "{} changed with the goal it was handed", kind.key());
    }
    // The oracle does read it: with the decoy it helps with something else.
    assert_ne!(play(ep, HelperKind::HpGt, &ep.goal, 30), play(ep, HelperKind::HpGt, &decoy, 30));
}
