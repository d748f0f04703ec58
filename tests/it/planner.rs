//! The built-in planner: solves the test set alone, its predictions re-simulate in the
//! world, HP_GT never undoes a satisfied goal edge. (Determinism: tests/it/conformance.rs.)

use nopa::agents::HelperKind;
use nopa::eval::{run_episode, testset, RunConfig};
use nopa::planner::{predict, PlannerConfig, Problem};
use nopa::world::*;
use rand::SeedableRng;

#[test]
fn planner_alone_solves_the_test_set() {
    let set = testset::load().expect("test set regenerates");
    assert_eq!(set.len(), 100);
    let ok = set.iter().filter(|(_, ep)| run_episode(ep, HelperKind::None, 0, &RunConfig::default()).expect("runs").success).count();
    let rate = ok as f64 / set.len() as f64;
    println!("planner alone: success rate {rate:.2}");
    assert!(rate >= 0.98, "success rate {rate}");
}

/// Walks (over as many world steps as it takes) or does `a` in the real world.
fn execute(sc: &Scene, s: &mut State, a: Action) {
    for _ in 0..200 {
        let out = step_mut(sc, s, [a, Action::Noop]);
        match out[0] {
            Ok(Effect::Walking) => continue,
            Ok(_) => return,
            Err(e) => panic!("predicted action {a:?} failed in the world: {e}"),
        }
    }
    panic!("walk {a:?} never arrived");
}

#[test]
fn predicted_states_equal_resimulating_in_the_world() {
    let set = testset::load().unwrap();
    let cfg = PlannerConfig { plan_length: 15, ..PlannerConfig::main() };
    let mut checked = 0;
    for (_, ep) in set.iter().step_by(7) {
        let p = Problem { scene: &ep.scene, goal: &ep.goal, agent: AgentId::Main, exclude: &[] };
        let mut rng = rand_pcg::Pcg32::seed_from_u64(5);
        let pred = predict(&p, &ep.init, 15, &cfg, &mut rng);
        assert!(!pred.actions.is_empty());
        assert_eq!(pred.actions.len(), pred.states.len());
        let mut s = ep.init.clone();
        for (a, want) in pred.actions.iter().zip(&pred.states) {
            execute(&ep.scene, &mut s, *a);
            assert_eq!(s.objects, want.objects, "objects after {a:?}");
            assert_eq!(s.open, want.open, "containers after {a:?}");
            assert_eq!(s.agents[0].near, want.agents[0].near);
            assert_eq!(s.agents[0].room, want.agents[0].room);
            assert!(s.agents[0].pos.dist(want.agents[0].pos) < 1e-9);
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} actions checked");
}

#[test]
fn hp_gt_never_undoes_a_satisfied_goal_edge() {
    let set = testset::load().unwrap();
    let cfg = RunConfig { record: true, ..RunConfig::default() };
    for (t, ep) in set.iter().step_by(3) {
        let traj = run_episode(ep, HelperKind::HpGt, 1, &cfg).expect("runs");
        let mut s = ep.init.clone();
        // The rollout's coin for conflicts, so the replay is the played episode.
        s.rng = rand_pcg::Pcg32::seed_from_u64(nopa::rollout::seeds::conflict(1));
        for rec in &traj.steps {
            if let (Action::Grab { obj }, Ok(_)) = (rec.actions[1], rec.outcomes[1]) {
                let p = s.objects[obj.index()];
                let undoes = ep.goal.preds.iter().any(|g| Some(g.obj) == ep.scene.goal_class(obj) && g.rel.holds(p, g.container));
                assert!(!undoes, "episode {}: HP_GT took {obj} out of its goal place at step {}", t.id, rec.step);
            }
            s = step(&ep.scene, &s, rec.actions).0;
        }
    }
}

#[test]
fn helpers_make_the_main_agent_faster_on_average() {
    let set = testset::load().unwrap();
    let cfg = RunConfig::default();
    let mean = |h| set.iter().map(|(_, ep)| run_episode(ep, h, 0, &cfg).expect("runs").length as f64).sum::<f64>() / set.len() as f64;
    let alone = mean(HelperKind::None);
    let gt = mean(HelperKind::HpGt);
    println!("mean length alone {alone:.1}, with HP_GT {gt:.1}");
    assert!(gt < alone * 0.9, "HP_GT {gt} vs alone {alone}");
}

/// The planner agent's replanning rule (docs/original.md §4.5): it plans anew when its own
/// last action failed, or when the other agent changed an object or a container; not when
/// the other only walked, and not when its own last action worked (it keeps its plan).
#[test]
fn the_planner_replans_on_its_own_failure_and_on_the_others_changes_only() {
    use nopa::agents::{Observation, PlannerAgent, Policy};
    let ep = nopa::task::Episode::sample(&canonical::canonical(3).unwrap(), Some(3), nopa::task::TaskType::SetupTable, 1).unwrap();
    let (sc, st) = (&ep.scene, &ep.init);
    let mut p = PlannerAgent::main(ep.goal.clone(), 1);
    let obs = |own: Option<(Action, Outcome)>, other: Option<(Action, Outcome)>| Observation { scene: sc, state: st, me: AgentId::Main, own_last: own, other_last: other };
    let first = p.act(&obs(None, None));
    assert!(first.is_walk(), "{first:?}");
    assert_eq!(p.calls, 1);
    // Its walk went on; the other agent walked too: the same plan.
    assert_eq!(p.act(&obs(Some((first, Ok(Effect::Walking))), Some((Action::Walktowards { target: Target::Agent(AgentId::Main) }, Ok(Effect::Walking))))), first);
    assert_eq!(p.calls, 1, "no replanning for walks");
    // Its own action failed: a new plan, although the next action is still possible.
    p.act(&obs(Some((Action::Grab { obj: ObjId(0) }, Err(Failure::TooFar))), None));
    assert_eq!(p.calls, 2, "its own failure");
    // The other agent opened something: a new plan.
    p.act(&obs(Some((first, Ok(Effect::Walking))), Some((Action::Open { furniture: FurnId(0) }, Ok(Effect::Opened)))));
    assert_eq!(p.calls, 3, "the other's change");
    // The other agent's failed or empty action changes nothing: the same plan.
    p.act(&obs(Some((first, Ok(Effect::Walking))), Some((Action::Grab { obj: ObjId(0) }, Err(Failure::TooFar)))));
    p.act(&obs(Some((first, Ok(Effect::Walking))), Some((Action::Noop, Ok(Effect::Nothing)))));
    assert_eq!(p.calls, 3);
}
