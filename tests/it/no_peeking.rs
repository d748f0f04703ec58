//! Helpers see only what the paper allows: the world state and the main agent's
//! actions. The type says so (an `Observation` has no goal; only HP_GT is built from
//! an `OracleGoal`), and behaviour confirms it: handing every other helper in the
//! registry a decoy goal changes nothing it does, over a whole episode.

use nopa::agents::{HelperKind, OracleGoal};
use nopa::rollout::{MainKind, Rollout, RolloutConfig};
use nopa::task::{Episode, Goal, GoalPred, Rel};

use crate::helpers;
use nopa::world::{Action, GoalClass};

/// Plays `ep` to its end with the main planner and `kind` built from `oracle`: the
/// state hashes and how many steps the helper did something.
fn play(ep: &Episode, kind: HelperKind, oracle: &Goal) -> (Vec<String>, usize) {
    let cfg = RolloutConfig { helper: kind, seed: 5, ..Default::default() };
    let mut r = Rollout::with_oracle(ep, MainKind::Planner, cfg, OracleGoal(oracle.clone())).expect("every helper builds");
    let recs = r.run();
    let acted = recs.iter().filter(|s| s.actions[1] != Action::Noop).count();
    (recs.into_iter().map(|s| s.hash).collect(), acted)
}

#[test]
fn no_helper_but_the_oracle_reads_the_goal_it_is_built_with() {
    // The two golden episodes (a fridge and a TV one): every helper plays both whole in
    // seconds, and each acts in at least one of them.
    let eps: Vec<Episode> = helpers::cases().iter().map(helpers::episode).collect();
    for kind in HelperKind::ALL.into_iter().filter(|k| !matches!(k, HelperKind::HpGt | HelperKind::None)) {
        let mut acted = 0;
        for ep in &eps {
            // A decoy: a different class in a container of the same apartment.
            let decoy = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Remotecontrol, container: ep.goal.preds[0].container, count: 1 }] };
            assert_ne!(decoy, ep.goal);
            let (honest, n) = play(ep, kind, &ep.goal);
            acted += n;
            assert_eq!(honest, play(ep, kind, &decoy).0, "{kind} changed with the goal it was handed");
        }
        assert!(acted > 0, "{kind} never acted: a helper standing still proves nothing");
    }
    // The oracle does read it: with the decoy it helps with something else.
    let ep = &eps[0];
    let decoy = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Remotecontrol, container: ep.goal.preds[0].container, count: 1 }] };
    assert_ne!(play(ep, HelperKind::HpGt, &ep.goal).0, play(ep, HelperKind::HpGt, &decoy).0);
}
