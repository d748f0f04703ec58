//! The episode rules of the one loop, each on a case worked by hand.

use crate::common;

use nopa::agents::{HelperKind, HelperOptions};
use nopa::rollout::{ChooseError, End, Halt, MainKind, Rollout, RolloutConfig, RolloutError};
use nopa::task::{MAX_STEPS, WARMUP};
use nopa::world::{Action, AgentId, Effect, FurnId, Target};

use common::fridge_episode as episode;

#[test]
fn the_helper_waits_exactly_the_warm_up_steps() {
    let mut r = Rollout::new(&episode(), MainKind::Planner, RolloutConfig { helper: HelperKind::HpGt, seed: 1, ..Default::default() }).unwrap();
    let recs = r.run();
    assert_eq!(WARMUP, 2);
    assert!(recs[..2].iter().all(|s| s.actions[1] == Action::Noop), "steps 1 and 2: the helper waits");
    assert_ne!(recs[2].actions[1], Action::Noop, "HP_GT acts from step 3 on");
}

#[test]
fn the_step_limit_ends_the_episode_and_counts_as_its_length() {
    let cfg = RolloutConfig { max_steps: 5, seed: 1, ..Default::default() };
    let mut r = Rollout::new(&episode(), MainKind::Planner, cfg).unwrap();
    assert_eq!(r.run().len(), 5);
    assert_eq!(r.end(), Some(End::StepLimit));
    assert_eq!((r.success(), r.length()), (false, 5));
    assert_eq!(r.step(), Err(Halt::Ended(End::StepLimit)), "nothing plays after the end");
    for bad in [0, MAX_STEPS + 1] {
        let e = Rollout::new(&episode(), MainKind::Planner, RolloutConfig { max_steps: bad, ..Default::default() }).err();
        assert_eq!(e, Some(RolloutError::MaxSteps(bad)));
    }
}

#[test]
fn a_successful_episode_counts_the_step_it_succeeded_at() {
    let mut r = Rollout::new(&episode(), MainKind::Planner, RolloutConfig { seed: 10056, ..Default::default() }).unwrap();
    let n = r.run().len() as u32;
    assert_eq!(r.end(), Some(End::Success));
    assert_eq!(r.length(), n);
    assert!(r.episode().goal.is_satisfied(r.scene(), r.state()));
}

#[test]
fn bad_setups_are_errors_that_say_what_is_wrong() {
    let ep = episode();
    let opts = HelperOptions { k: Some(5), ..Default::default() };
    let e = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper: HelperKind::HpRg, options: opts, ..Default::default() }).err().unwrap();
    assert!(e.to_string().contains("hp_rg does not take k"), "{e}");
    let e = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper_speed: Some(-1.0), ..Default::default() }).err().unwrap();
    assert!(e.to_string().contains("helper speed -1"), "{e}");
    let opts = HelperOptions { k: Some(0), ..Default::default() };
    let e = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper: HelperKind::Nopa, options: opts, ..Default::default() }).err().unwrap();
    assert!(e.to_string().contains("k must be"), "{e}");
}

#[test]
fn an_external_main_agent_waits_for_input_and_a_walk_goes_on_until_it_arrives() {
    let ep = episode();
    let mut r = Rollout::new(&ep, MainKind::External, RolloutConfig::default()).unwrap();
    assert_eq!(r.step(), Err(Halt::AwaitingInput), "the world waits for the visitor");
    // The furniture farthest from the main agent: a walk of several steps at 1 m per step.
    let me = r.state().agent(AgentId::Main).pos;
    let far = (0..ep.scene.apartment.furniture().len() as u16)
        .map(FurnId)
        .max_by(|a, b| {
            let d = |f: &FurnId| ep.scene.apartment.furn(*f).unwrap().rect.center().dist(me);
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let walk = Action::Walktowards { target: Target::Furniture(far) };
    r.choose(walk).unwrap();
    let mut steps = 0;
    while let Ok(rec) = r.step() {
        steps += 1;
        assert_eq!(rec.actions[0], walk, "the walk continues by itself");
        if rec.outcomes[0] == Ok(Effect::Arrived) {
            break;
        }
    }
    assert!(steps >= 3, "a walk of {steps} steps");
    assert_eq!(r.pending(), None, "arrived: nothing queued");
    assert_eq!(r.step(), Err(Halt::AwaitingInput));
    // An illegal action is refused with the world's reason; nothing is queued.
    let grab_far = Action::Grab { obj: nopa::world::ObjId(9999) };
    assert!(matches!(r.choose(grab_far), Err(ChooseError::Illegal(_))));
    let mut p = Rollout::new(&ep, MainKind::Planner, RolloutConfig::default()).unwrap();
    assert_eq!(p.choose(walk), Err(ChooseError::PlannerPlays));
}

#[test]
fn a_clone_is_an_exact_snapshot() {
    let mut r = Rollout::new(&episode(), MainKind::Planner, RolloutConfig { helper: HelperKind::Nopa, seed: 3, ..Default::default() }).unwrap();
    for _ in 0..6 {
        r.step().unwrap();
    }
    let mut snap = r.clone();
    let a: Vec<_> = r.run();
    let b: Vec<_> = snap.run();
    assert_eq!(a, b, "the snapshot plays on exactly as the original");
    assert!(!a.is_empty());
}

#[test]
fn the_helper_walks_at_the_configured_speed() {
    let ep = episode();
    let cfg = RolloutConfig { helper: HelperKind::HpGt, helper_speed: Some(3.0), seed: 1, ..Default::default() };
    let mut r = Rollout::new(&ep, MainKind::Planner, cfg).unwrap();
    assert_eq!(r.scene().agents[AgentId::Helper.index()].speed, 3.0);
    assert_eq!(r.scene().agents[AgentId::Main.index()].speed, 1.0, "the main agent keeps its speed");
    // Every step the helper walks covers at most 3 m, and some walk covers more than 1 m.
    let mut longest: f64 = 0.0;
    for _ in 0..20 {
        let before = r.state().agent(AgentId::Helper).pos;
        let Ok(rec) = r.step() else { break };
        let moved = r.state().agent(AgentId::Helper).pos.dist(before);
        if rec.actions[1].is_walk() {
            assert!(moved <= 3.0 + 1e-9, "{moved} m in one step");
            longest = longest.max(moved);
        }
    }
    assert!(longest > 1.0 + 1e-9, "the helper never walked faster than 1 m per step ({longest} m)");
}

static TICKS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
/// A clock that advances 5 µs at every reading.
fn fake_clock() -> f64 {
    TICKS.fetch_add(5, std::sync::atomic::Ordering::SeqCst) as f64
}

#[test]
fn the_helpers_decision_is_timed_only_with_a_clock() {
    let ep = episode();
    let cfg = RolloutConfig { helper: HelperKind::HpGt, seed: 1, ..Default::default() };
    let mut plain = Rollout::new(&ep, MainKind::Planner, cfg.clone()).unwrap();
    plain.step().unwrap();
    assert_eq!(plain.helper_us(), None);
    let mut timed = Rollout::new(&ep, MainKind::Planner, cfg).unwrap().with_clock(fake_clock);
    timed.step().unwrap();
    // One reading before the helper decides and one after: 5 µs apart.
    assert_eq!(timed.helper_us(), Some(5.0));
}

#[test]
fn planner_calls_add_up_over_a_switch_to_play_and_back() {
    let ep = episode();
    let mut r = Rollout::new(&ep, MainKind::Planner, RolloutConfig { seed: 1, ..Default::default() }).unwrap();
    for _ in 0..3 {
        r.step().unwrap();
    }
    let first = r.tally().main_planner_calls;
    assert!(first >= 1);
    r.set_main(MainKind::External);
    assert_eq!(r.tally().main_planner_calls, first, "the retired planner's calls still count");
    r.set_main(MainKind::Planner);
    r.step().unwrap();
    let after = r.tally().main_planner_calls;
    // A fresh planner plans once on its first step (its plan is empty).
    assert_eq!(after, first + 1, "{first} before the switch, then one new plan");
}
