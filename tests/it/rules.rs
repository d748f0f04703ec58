//! The episode rules and the per-run counts of the evaluation, on hand-built cases.
//! (The stuck rule, the warm-up and the undone count need the loop's private parts and
//! are tested in `src/rollout.rs`; the step limit's own tests are in tests/it/rollout.rs.)

use crate::common;

use nopa::agents::HelperKind;
use nopa::eval::{run_episode, unnecessary_changes, RunConfig};
use nopa::rollout::{End, MainKind, Rollout, RolloutConfig};
use nopa::task::{Episode, Rel, MAX_STEPS, STUCK_REPEATS, WARMUP};
use nopa::world::{Action, AgentId, FurnId, Hand, ObjId, Placement};

use common::fridge_episode as episode;

#[test]
fn the_rules_have_the_originals_numbers() {
    // docs/original.md §2.4: 250-step limit; two warm-up steps; 10 identical puts/grabs in a row.
    assert_eq!((MAX_STEPS, WARMUP, STUCK_REPEATS), (250, 2, 10));
}

/// Some furniture other than `not` that objects can be put ON.
fn a_surface(ep: &Episode, not: &[FurnId]) -> FurnId {
    let furn = ep.scene.apartment.furniture();
    (0..furn.len() as u16).map(FurnId).find(|f| furn[f.index()].surface && !not.contains(f)).expect("a surface")
}

#[test]
fn unnecessary_changes_count_moved_objects_that_serve_no_goal_predicate() {
    let ep = episode();
    let p = ep.goal.preds[0];
    assert_eq!(p.rel, Rel::Inside);
    let fridge = p.container;
    let goal_obj = ep.objects_of(p.obj)[0];
    // A goal-class object of a class the goal does not mention ("noise"), and a distractor.
    let noise = ep
        .scene
        .object_ids()
        .find(|&o| ep.scene.goal_class(o).is_some_and(|c| ep.goal.preds.iter().all(|q| q.obj != c)))
        .expect("a noise object");
    let distractor = ep.scene.object_ids().find(|&o| ep.scene.goal_class(o).is_none()).expect("a distractor");
    let others: Vec<ObjId> = ep.scene.object_ids().filter(|o| ![goal_obj, noise, distractor].contains(o)).collect();
    let held = others[0];
    let init = |o: ObjId| ep.init.objects[o.index()];
    assert!(init(goal_obj) != Placement::In(fridge) && init(noise) != Placement::In(fridge));

    // Nothing moved: 0.
    assert_eq!(unnecessary_changes(&ep, &ep.init), 0, "nothing moved");

    // A goal object put where the goal wants it: a necessary change, 0.
    let mut s = ep.init.clone();
    s.objects[goal_obj.index()] = Placement::In(fridge);
    assert_eq!(unnecessary_changes(&ep, &s), 0, "the goal object in the fridge serves the goal");

    // A distractor moved to another surface: 1.
    let elsewhere = a_surface(&ep, &[fridge, init(distractor).furniture().unwrap()]);
    let mut s = ep.init.clone();
    s.objects[distractor.index()] = Placement::On(elsewhere);
    assert_eq!(unnecessary_changes(&ep, &s), 1, "a moved distractor");

    // An object left in a hand (helper's or main's) is away from its place: 1 each.
    let mut s = ep.init.clone();
    s.objects[held.index()] = Placement::Held(AgentId::Helper, Hand::Left);
    assert_eq!(unnecessary_changes(&ep, &s), 1, "an object still held by the helper");
    s.objects[goal_obj.index()] = Placement::Held(AgentId::Main, Hand::Right);
    assert_eq!(unnecessary_changes(&ep, &s), 2, "a held goal object is not in a goal place either");

    // All at once, plus the noise object put in the fridge (not a goal place for its
    // class) and an object moved and put back where it started (no change):
    //   goal object in fridge 0 + distractor 1 + held 1 + noise in fridge 1 + back 0 = 3.
    let mut s = ep.init.clone();
    s.objects[goal_obj.index()] = Placement::In(fridge);
    s.objects[distractor.index()] = Placement::On(elsewhere);
    s.objects[held.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    s.objects[noise.index()] = Placement::In(fridge);
    let back = others[1];
    s.objects[back.index()] = init(back);
    assert_eq!(unnecessary_changes(&ep, &s), 3);
}

#[test]
fn a_trajectory_counts_its_length_the_helpers_actions_after_the_warm_up_and_its_end_state() {
    let ep = episode();
    let cfg = RunConfig { record: true, ..Default::default() };
    let t = run_episode(&ep, HelperKind::HpGt, 1, &cfg).unwrap();
    // Replay the same rollout to see its end state (the same seed is the same trajectory).
    let mut r = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper: HelperKind::HpGt, seed: 1, helper_speed: Some(1.0), ..Default::default() }).unwrap();
    let recs = r.run();
    assert_eq!(recs, t.steps);
    let n = t.steps.len() as u32;
    assert_eq!(r.end(), Some(End::Success));
    assert!(t.success);
    assert_eq!(t.length, n, "success: the step the goal first held");
    // The helper waits at steps 1 and 2; its actions are the non-waits from step 3 on.
    assert!(t.steps[..WARMUP as usize].iter().all(|s| s.actions[1] == Action::Noop));
    let acts = t.steps.iter().filter(|s| s.actions[1] != Action::Noop).count() as u32;
    assert!(acts > 0);
    assert_eq!(t.helper_actions, acts);
    // Unnecessary changes are those of the final state, by the rule above.
    assert_eq!(t.unnecessary, unnecessary_changes(&ep, r.state()));
    assert!(ep.goal.is_satisfied(&ep.scene, r.state()));
}
