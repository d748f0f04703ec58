//! The helper seat's guess of the goal and its belief replay (src/session/guess.rs,
//! src/session/replay.rs, `study::score_guesses`): what a guess may be made of comes from the
//! scene alone, a guess is scored only once the episode is over (by the hand-counted F1 of
//! one true predicate), and NOPA replayed beside the episode as played says, at each step the
//! visitor chose, what NOPA itself chose there when the visitor's choices were NOPA's.

use crate::helpers;

use helpers::{cases, episode};
use nopa::agents::HelperKind;
use nopa::rollout::{MainKind, Rollout, RolloutConfig};
use nopa::session::Session;
use nopa::study::{score_guesses, GuessAt};
use nopa::task::{Goal, GoalPred, Rel, WARMUP};
use nopa::world::{Action, FurnId};

fn seat_of(ep: &nopa::task::Episode, seed: u64) -> Session {
    Session::start(ep, RolloutConfig { seed, external_helper: true, ..Default::default() }, MainKind::Planner).expect("session")
}

/// Plays the seat to the end, the visitor choosing `pick(step)` at every step after the warm-up.
fn play_to_end(s: &mut Session, mut pick: impl FnMut(usize) -> Action) {
    for i in 0..400usize {
        if s.finished() {
            return;
        }
        if s.state().step >= WARMUP {
            s.choose_helper(pick(i)).unwrap_or_else(|e| panic!("step {i}: {e}"));
        }
        s.tick().expect("a step");
    }
    panic!("the episode did not end");
}

#[test]
fn a_guess_is_refused_its_f1_before_the_end_and_scored_after_it_by_hand() {
    let c = &cases()[0];
    let ep = episode(c);
    let truth = ep.goal.clone();
    let first = truth.preds[0];
    let total: u32 = truth.preds.iter().map(|p| p.count as u32).sum();
    assert!(truth.preds.len() >= 2, "{truth:?}");
    let mut s = seat_of(&ep, c.seed);
    let one = || vec![GuessAt { step: 3, goal: Goal { preds: vec![first] } }];
    for _ in 0..5 {
        s.tick();
        s.choose_helper(Action::Noop).ok();
    }
    // During play: a guess may be checked, not scored; NOPA's belief is not replayed.
    assert_eq!(s.check_guess(&Goal { preds: vec![first] }), Ok(()));
    let e = score_guesses(&s, one()).unwrap_err();
    assert!(e.contains("over"), "{e}");
    assert!(s.belief_replay().unwrap_err().contains("not over"));
    assert!(s.finished_goal().is_none());
    play_to_end(&mut s, |_| Action::Noop);
    // One true predicate of count c out of T: precision 1, recall c/T, F1 = 2c/(T + c).
    let got = score_guesses(&s, one()).expect("scored after the end");
    let cnt = first.count as f64;
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].step, 3);
    assert!((got[0].f1 - 2.0 * cnt / (total as f64 + cnt)).abs() < 1e-12, "{}", got[0].f1);
    let whole = score_guesses(&s, vec![GuessAt { step: 9, goal: truth.clone() }]).unwrap();
    assert_eq!(whole[0].f1, 1.0);
    // A bad guess among good ones is named by its place in the list and its predicate.
    let e = score_guesses(&s, vec![one().remove(0), GuessAt { step: 4, goal: Goal { preds: vec![first, GoalPred { count: 0, ..first }] } }]).unwrap_err();
    assert!(e.starts_with("guess 1: guess: ") && e.contains('1'), "{e}");
}

#[test]
fn what_a_guess_may_be_made_of_is_the_scenes_and_passes_the_check() {
    for c in cases() {
        let ep = episode(&c);
        let s = seat_of(&ep, c.seed);
        let o = s.guess_options();
        assert!(!o.classes.is_empty() && !o.containers.is_empty());
        // Another goal in the same scene: the same choices (nothing of the goal is in them).
        let mut spec: nopa::task::EpisodeSpec = (*ep).clone();
        spec.goal = Goal { preds: vec![GoalPred { count: 1, ..ep.goal.preds[0] }] };
        let other = nopa::task::Episode::try_from(spec).expect("another goal of the scene");
        assert_eq!(seat_of(&other, c.seed).guess_options(), o);
        // Every class is in the scene as often as it may be counted; every offered
        // predicate passes the check, the relation it does not offer fails it.
        for k in &o.classes {
            let have = ep.scene.object_ids().filter(|&x| ep.scene.goal_class(x) == Some(k.class)).count();
            assert_eq!(k.max_count as usize, have.min(8), "{:?}", k.class);
            for f in &o.containers {
                for rel in [Rel::On, Rel::Inside] {
                    let g = Goal { preds: vec![GoalPred { rel, obj: k.class, container: FurnId(f.furniture), count: k.max_count }] };
                    assert_eq!(s.check_guess(&g).is_ok(), f.rels.contains(&rel), "{:?} {rel:?} {}", k.class, f.label);
                }
            }
        }
        // The goal's own predicates are among the choices.
        for p in &ep.goal.preds {
            assert!(o.classes.iter().any(|k| k.class == p.obj && k.max_count >= p.count));
            assert!(o.containers.iter().any(|f| f.furniture == p.container.0 && f.rels.contains(&p.rel)));
        }
        // A furniture that is no goal container is not offered and is refused by name.
        if let Some(f) = (0..ep.scene.apartment.furniture().len() as u16).find(|&f| ep.scene.apartment.pred_class(FurnId(f)).is_none() && ep.scene.apartment.furn(FurnId(f)).is_some_and(|x| x.surface)) {
            assert!(o.containers.iter().all(|x| x.furniture != f));
            let e = s.check_guess(&Goal { preds: vec![GoalPred { rel: Rel::On, obj: o.classes[0].class, container: FurnId(f), count: 1 }] }).unwrap_err();
            assert!(e.contains(&format!("furniture {f}")), "{e}");
        }
    }
}

#[test]
fn replayed_beside_nopas_own_choices_nopa_would_have_done_what_was_done() {
    let c = &cases()[0];
    let ep = episode(c);
    let mut r = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper: HelperKind::Nopa, seed: c.seed, ..Default::default() }).expect("rollout");
    let nopa: Vec<Action> = r.run().iter().map(|s| s.actions[1]).collect();
    let mut s = seat_of(&ep, c.seed);
    play_to_end(&mut s, |i| nopa[i]);
    assert_eq!(s.history().len(), nopa.len(), "NOPA's own rollout");
    let points = s.belief_replay().expect("after the end");
    // Every step after the warm-up was chosen (one action each): one point each.
    assert_eq!(points.len(), nopa.len() - WARMUP as usize);
    for (k, p) in points.iter().enumerate() {
        let t = WARMUP as usize + k;
        assert_eq!(p.step as usize, t);
        assert_eq!(p.you, s.action_text(&nopa[t]));
        assert_eq!(p.nopa, p.you, "at step {t}");
        assert!((0.0..=1.0).contains(&p.f1));
        assert!(p.alive >= 1 && p.alive <= p.particles);
        assert!(!p.hypotheses.is_empty() && p.hypotheses.len() <= 3);
        assert!(p.hypotheses.windows(2).all(|w| w[0].weight >= w[1].weight));
        assert!(p.hypotheses.iter().map(|h| h.weight).sum::<f64>() <= 1.0 + 1e-9);
    }
    // The same NOPA in the rollout's helper seat: its belief's F1 after each of its decisions.
    let mut m = Session::start(&ep, RolloutConfig { helper: HelperKind::Nopa, seed: c.seed, ..Default::default() }, MainKind::Planner).expect("session");
    while m.tick().is_some() {}
    let f1 = m.f1_series();
    for p in &points {
        let i = p.step as usize + f1.len() - nopa.len();
        assert!((f1[i] - p.f1).abs() < 1e-12, "step {}: {} vs {}", p.step, f1[i], p.f1);
    }
}

#[test]
fn a_walk_is_one_choice_in_the_replay_and_waits_are_choices() {
    let c = &cases()[1];
    let ep = episode(c);
    let mut s = seat_of(&ep, c.seed);
    for _ in 0..WARMUP {
        s.tick();
    }
    // A walk to the farthest furniture from the helper: several steps, one choice.
    let st = s.state().clone();
    let me = st.agent(nopa::world::AgentId::Helper).pos;
    let apt = &ep.scene.apartment;
    let far = (0..apt.furniture().len() as u16)
        .map(FurnId)
        .max_by(|a, b| {
            let d = |f: FurnId| (apt.stand(f).x - me.x).hypot(apt.stand(f).y - me.y);
            d(*a).total_cmp(&d(*b))
        })
        .unwrap();
    s.choose_helper(Action::Walktowards { target: nopa::world::Target::Furniture(far) }).expect("walk");
    let start = s.state().step;
    while s.tick().is_some_and(|r| r.outcomes[1] != Ok(nopa::world::Effect::Arrived)) {}
    let walked = s.state().step - start;
    assert!(walked >= 2, "a walk of {walked} steps");
    play_to_end(&mut s, |_| Action::Noop);
    let points = s.belief_replay().expect("after the end");
    assert_eq!(points[0].step, start);
    assert!(points[0].you.starts_with("walk to the"), "{}", points[0].you);
    // After the walk, every step was a wait chosen by the visitor.
    assert_eq!(points.len() as u32, 1 + s.state().step - start - walked);
    assert!(points[1..].iter().all(|p| p.you == "wait"));
    assert_eq!(points[1].step, start + walked);
}
