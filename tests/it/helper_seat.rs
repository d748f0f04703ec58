//! The helper seat played from outside (a person, a script): the rules of the main seat
//! (one queued action, walks go on until they arrive), the helper's warm-up, and what the
//! seat is shown: the scene and the main agent's actions, never the goal. Expectations are
//! the rules' (docs/original.md §2.4 for the warm-up) or another path to the same
//! trajectory (a policy choosing the same actions).

use crate::helpers;

use helpers::{cases, episode, external_helper, play, play_external};
use nopa::agents::HelperKind;
use nopa::rollout::{ChooseError, Halt, MainKind, Rollout, RolloutConfig, RolloutError};
use nopa::session::Session;
use nopa::task::{describe, WARMUP};
use nopa::world::{Action, AgentId, Target};

/// The room whose centre is farthest from agent `a`: a walk of several steps.
fn far_room(sc: &nopa::world::Scene, st: &nopa::world::State, a: AgentId) -> Action {
    let p = st.agent(a).pos;
    let d = |r: &nopa::world::Room| {
        let c = r.rect.center();
        (c.x - p.x).hypot(c.y - p.y)
    };
    let rooms = sc.apartment.rooms();
    let far = (0..rooms.len()).max_by(|&i, &j| d(&rooms[i]).total_cmp(&d(&rooms[j]))).expect("rooms");
    Action::Walktowards { target: Target::Room(nopa::world::RoomId(far as u16)) }
}

fn seat(c: &helpers::Case) -> Rollout {
    Rollout::new(&episode(c), MainKind::Planner, RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }).expect("rollout")
}

/// The helper's action at every step of `helper`'s rollout on `c`.
fn actions_of(c: &helpers::Case, helper: HelperKind) -> Vec<Action> {
    let mut r = Rollout::new(&episode(c), MainKind::Planner, RolloutConfig { helper, seed: c.seed, ..Default::default() }).expect("rollout");
    r.run().iter().map(|s| s.actions[1]).collect()
}

#[test]
fn every_helpers_actions_played_from_outside_give_that_helpers_trajectory() {
    for c in cases() {
        for h in [HelperKind::Nopa, HelperKind::HpRg, HelperKind::AfGpn, HelperKind::None] {
            assert_eq!(play_external(&c, &actions_of(&c, h)), play(&c, h), "{h} on {} {}", c.task, c.seed);
        }
    }
}

#[test]
fn the_seat_waits_only_after_the_warm_up_and_a_halt_changes_nothing() {
    let c = &cases()[0];
    let mut r = seat(c);
    for _ in 0..WARMUP {
        assert_eq!(r.awaiting(), None, "the warm-up plays without the helper");
        let rec = r.step().expect("warm-up step");
        assert_eq!(rec.actions[1], Action::Noop);
    }
    assert_eq!(r.awaiting(), Some(AgentId::Helper));
    let hash = r.state().hash_hex();
    for _ in 0..3 {
        assert_eq!(r.step(), Err(Halt::AwaitingHelper));
    }
    assert_eq!(r.state().hash_hex(), hash, "a halted step plays nothing");
    // The main planner did not act while the seat waited: waiting now is the policy
    // `none`'s step 3 exactly.
    r.choose_helper(Action::Noop).expect("waiting is always allowed");
    let rec = r.step().expect("step 3");
    let mut alone = Rollout::new(&episode(c), MainKind::Planner, RolloutConfig { seed: c.seed, ..Default::default() }).expect("alone");
    let want = alone.run()[WARMUP as usize].clone();
    assert_eq!(rec, want);
    assert_eq!(r.awaiting(), Some(AgentId::Helper), "a wait is one step");
}

#[test]
fn a_choice_made_in_the_warm_up_waits_for_it_and_a_walk_goes_on_until_it_arrives() {
    let c = &cases()[0];
    let mut r = seat(c);
    let walk = far_room(r.scene(), r.state(), AgentId::Helper);
    let Action::Walktowards { target: Target::Room(room) } = walk else { unreachable!() };
    r.choose_helper(walk).expect("a walk is legal");
    for _ in 0..WARMUP {
        assert_eq!(r.step().expect("warm-up").actions[1], Action::Noop, "the warm-up: the helper waits");
    }
    assert_eq!(r.pending_helper(), Some(walk), "still queued after the warm-up");
    let mut walked = 0;
    while r.awaiting().is_none() && !r.finished() {
        let rec = r.step().expect("walking");
        assert_eq!(rec.actions[1], walk);
        walked += 1;
        assert!(walked < 100, "the walk arrives");
    }
    assert!(walked >= 2, "a walk of several steps ({walked})");
    assert_eq!(r.state().agent(AgentId::Helper).room, room, "the helper arrived");
}

#[test]
fn the_seat_refuses_what_it_cannot_do() {
    let c = &cases()[0];
    let mut policy = Rollout::new(&episode(c), MainKind::Planner, RolloutConfig { helper: HelperKind::Nopa, seed: c.seed, ..Default::default() }).expect("rollout");
    assert_eq!(policy.choose_helper(Action::Noop), Err(ChooseError::HelperPolicyPlays(HelperKind::Nopa)));
    let cfg = RolloutConfig { helper: HelperKind::Nopa, external_helper: true, ..Default::default() };
    assert_eq!(Rollout::new(&episode(c), MainKind::Planner, cfg).err(), Some(RolloutError::ExternalHelperKind(HelperKind::Nopa)));
    let mut r = seat(c);
    // An object far from the helper cannot be grabbed from where it stands.
    let o = r.scene().object_ids().find(|&o| nopa::world::check(r.scene(), r.state(), AgentId::Helper, &Action::Grab { obj: o }).is_err()).expect("an object out of reach");
    assert!(matches!(r.choose_helper(Action::Grab { obj: o }), Err(ChooseError::Illegal(_))));
    assert_eq!(r.pending_helper(), None, "a refused choice queues nothing");
}

#[test]
fn the_helper_seats_view_carries_nothing_of_the_goal_and_tells_what_the_partner_did() {
    for c in cases() {
        let ep = episode(&c);
        let mut s = Session::start(&ep, RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, MainKind::Planner).expect("session");
        let goal_text = describe(&ep.scene, &ep.goal);
        let goal_parts: Vec<String> = s.view().goal.iter().map(|g| g.text.clone()).collect();
        let mut grabbed = false;
        for _ in 0..60 {
            if s.finished() {
                break;
            }
            if !s.busy() {
                s.choose_helper(Action::Noop).expect("wait");
            }
            let rec = s.tick().expect("a step").clone();
            grabbed |= matches!(rec.actions[0], Action::Grab { .. }) && rec.outcomes[0].is_ok();
            let json = serde_json::to_value(s.helper_view()).expect("serialises");
            let obj = json.as_object().expect("an object");
            for key in ["goal", "goal_text", "task", "task_title", "helper", "autopilot"] {
                assert!(!obj.contains_key(key), "the helper seat's view has no '{key}'");
            }
            let text = json.to_string();
            assert!(!text.contains(&goal_text), "no goal text");
            for p in &goal_parts {
                assert!(!text.contains(p.as_str()), "no goal part '{p}'");
            }
        }
        assert!(grabbed, "the planner grabbed something in 60 steps");
        let log = s.partner_log();
        assert!(log.iter().any(|e| e.text.starts_with("Your partner grabbed the ")), "{log:?}");
        assert!(log.iter().any(|e| e.text.starts_with("Your partner walked to the ")), "{log:?}");
    }
}

#[test]
fn a_recording_of_the_helper_seat_replays_with_every_hash() {
    let c = &cases()[0];
    let g = external_helper();
    let mut s = Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, MainKind::Planner).expect("session");
    for &a in g.actions.iter().take(40) {
        if s.state().step >= WARMUP {
            s.choose_helper(a).expect("legal");
        }
        s.tick().expect("a step");
    }
    let rec = s.recording().expect("recording");
    assert!(rec.external_helper);
    let json = serde_json::to_string(&rec).expect("json");
    let back = Session::replay(&nopa::session::Recording::parse(&json).expect("parses"), None).expect("replays");
    assert_eq!(back.state().hash_hex(), s.state().hash_hex());
    assert!(back.external_helper());
}

#[test]
fn step_back_undoes_a_whole_walk_or_one_action() {
    let c = &cases()[0];
    let ep = episode(c);
    let mut s = Session::with_options(ep.clone(), HelperKind::None, c.seed, Default::default()).expect("session");
    let start = s.state().hash_hex();
    s.choose(far_room(s.scene(), s.state(), AgentId::Main)).expect("walk");
    let mut walked = 0;
    while s.busy() {
        s.tick().expect("walking");
        walked += 1;
    }
    assert!(walked >= 2, "a walk of several steps ({walked})");
    let arrived = s.state().hash_hex();
    s.choose(Action::Noop).expect("wait");
    s.tick().expect("a wait");
    assert_eq!(s.step_back_choice(), 1, "the wait alone");
    assert_eq!(s.state().hash_hex(), arrived);
    assert_eq!(s.step_back_choice(), walked, "the whole walk");
    assert_eq!(s.state().hash_hex(), start);
    assert_eq!(s.step_back_choice(), 0, "nothing before the start");
    // Watch mode: nobody chose, so one step.
    s.set_autopilot(true);
    for _ in 0..5 {
        s.tick().expect("a planner step");
    }
    assert_eq!(s.step_back_choice(), 1);
    assert_eq!(s.state().step, 4);
}

#[test]
fn a_suggested_helper_answers_from_the_episode_so_far_not_from_the_questions_asked() {
    // Two sessions play the same steps (NOPA's own choices, taken every step); one asks its
    // shadow NOPA at every step, the other only every fifth step and after stepping back. A
    // shadow that missed the steps it was not asked about would answer differently.
    let c = &cases()[0];
    let start = || Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, MainKind::Planner).expect("session");
    let (mut every, mut sometimes) = (start(), start());
    let mut asked = 0;
    for i in 0..40u32 {
        if every.finished() {
            break;
        }
        let a = every.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action;
        if i % 5 == 0 {
            assert_eq!(sometimes.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action, a, "step {i}");
            asked += 1;
        }
        if i >= WARMUP {
            every.choose_helper(a).expect("legal");
            sometimes.choose_helper(a).expect("legal");
        }
        every.tick().expect("a step");
        sometimes.tick().expect("a step");
    }
    assert!(asked >= 4);
    assert_eq!(every.state().hash_hex(), sometimes.state().hash_hex());
    // NOPA's own rollout: the same steps.
    let nopa = actions_of(c, HelperKind::Nopa);
    assert_eq!(every.history().iter().map(|r| r.actions[1]).collect::<Vec<_>>(), nopa[..every.history().len()]);
    // Back three steps: the suggestion is the one NOPA made at that state.
    let n = every.history().len();
    for _ in 0..3 {
        sometimes.step_back();
    }
    assert_eq!(sometimes.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action, nopa[n - 3]);
    // `every` was asked at every step: back three steps, then two waits nobody asked about.
    // Its shadow must answer from the branch played, as one that saw only this branch does.
    for _ in 0..3 {
        every.step_back();
    }
    let mut branch = start();
    for &h in &nopa[..n - 3] {
        if branch.state().step >= WARMUP {
            branch.choose_helper(h).expect("legal");
        }
        branch.tick().expect("a step");
    }
    for _ in 0..2 {
        every.choose_helper(Action::Noop).expect("wait");
        every.tick().expect("a wait");
        branch.choose_helper(Action::Noop).expect("wait");
        branch.tick().expect("a wait");
    }
    assert_eq!(every.state().hash_hex(), branch.state().hash_hex());
    assert_eq!(
        every.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action,
        branch.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action,
        "after a step back and steps not asked about"
    );
    // Another helper or seed is another shadow: HP_RG's first choice after the warm-up.
    let mut fresh = start();
    for _ in 0..WARMUP {
        assert_eq!(fresh.suggest_helper(HelperKind::HpRg, c.seed).unwrap().expect("waits").choice.action, Action::Noop);
        fresh.tick().expect("warm-up");
    }
    assert_eq!(fresh.suggest_helper(HelperKind::HpRg, c.seed).unwrap().expect("a suggestion").choice.action, actions_of(c, HelperKind::HpRg)[WARMUP as usize]);
    // HP_GT is given the true goal: the seat's answers never carry it, so it is refused, in words.
    let e = fresh.suggest_helper(HelperKind::HpGt, c.seed).expect_err("HP_GT reads the goal");
    assert!(e.contains("hp_gt") && e.contains("true goal"), "{e}");
}

/// The seat with `main` played to the end, taking `helper`'s action at every step after the warm-up.
fn seat_played(c: &helpers::Case, main: MainKind, helper: &[Action], from: Option<Session>) -> Session {
    let mut s = from.unwrap_or_else(|| Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, main).expect("session"));
    while !s.finished() {
        let i = s.state().step as usize;
        if s.state().step >= WARMUP {
            s.choose_helper(helper.get(i).copied().unwrap_or(Action::Noop)).expect("legal");
        }
        s.tick().expect("a step");
    }
    s
}

#[test]
fn a_seat_trial_replayed_from_its_stored_steps_goes_on_as_it_would_have() {
    use nopa::session::RecordedStep;
    let c = &cases()[0];
    let helper = actions_of(c, HelperKind::HpRg);
    for main in [MainKind::Planner, MainKind::parse("boltzmann:10").expect("a noisy main")] {
        let whole = seat_played(c, main, &helper, None);
        let rows: Vec<RecordedStep> = whole.history().iter().map(|r| RecordedStep { main: r.actions[0], helper: r.actions[1], hash: r.hash.clone(), belief: None }).collect();
        assert!(rows.len() > 12, "{main}: a short episode ({} steps)", rows.len());
        // A reload in the warm-up, and one later: the main agent (its plans, its random draws) goes on as it was.
        for k in [1, 12] {
            let mut s = Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, main).expect("session");
            s.replay_steps(&rows[..k]).expect("the stored steps replay");
            assert_eq!(s.state().step as usize, k);
            let rest = seat_played(c, main, &helper, Some(s));
            let got: Vec<_> = rest.history().iter().map(|r| (r.actions, r.hash.clone())).collect();
            let want: Vec<_> = whole.history().iter().map(|r| (r.actions, r.hash.clone())).collect();
            assert_eq!(got, want, "{main}: resumed after {k} steps");
        }
        // A stored hash that the world does not reach is refused, naming its step.
        let mut bad = rows[..8].to_vec();
        bad[5].hash = "0".repeat(16);
        let mut s = Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, main).expect("session");
        let err = s.replay_steps(&bad).expect_err("a wrong hash");
        assert!(err.starts_with("step 6: state hash "), "{err}");
        // A stored helper action the person did not take is refused too.
        let mut other = rows[..8].to_vec();
        other[4].helper = far_room(&episode(c).scene, &episode(c).init, AgentId::Helper);
        let mut s = Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, main).expect("session");
        assert!(s.replay_steps(&other).is_err());
    }
}

/// A noisy simulated helper (`Session::simulated_helper`): ε = 0 is the policy's choice, ε = 1
/// always a wait; in between, whether it waits at a step depends on the seed and the step
/// alone, not on how often the seat was asked.
#[test]
fn a_noisy_simulated_helper_waits_by_the_step_not_by_the_question() {
    let c = &cases()[0];
    let start = || Session::start(&episode(c), RolloutConfig { seed: c.seed, external_helper: true, ..Default::default() }, MainKind::Planner).expect("session");
    let (mut a, mut b) = (start(), start());
    let mut waits = Vec::new();
    for i in 0..40u32 {
        if a.finished() {
            break;
        }
        let plain = a.suggest_helper(HelperKind::Nopa, c.seed).unwrap().expect("a suggestion").choice.action;
        assert_eq!(a.simulated_helper(HelperKind::Nopa, c.seed, 0.0).unwrap().expect("a suggestion").choice.action, plain, "ε = 0 at step {i}");
        assert_eq!(a.simulated_helper(HelperKind::Nopa, c.seed, 1.0).unwrap().expect("a suggestion").choice.action, Action::Noop, "ε = 1 at step {i}");
        let noisy = a.simulated_helper(HelperKind::Nopa, c.seed, 0.5).unwrap().expect("a suggestion").choice.action;
        // Asked again, and in the other session only now: the same answer.
        assert_eq!(a.simulated_helper(HelperKind::Nopa, c.seed, 0.5).unwrap().unwrap().choice.action, noisy);
        if i % 3 == 0 {
            assert_eq!(b.simulated_helper(HelperKind::Nopa, c.seed, 0.5).unwrap().unwrap().choice.action, noisy, "step {i}");
        }
        if i >= WARMUP {
            waits.push(noisy == Action::Noop && plain != Action::Noop);
            a.choose_helper(plain).expect("legal");
            b.choose_helper(plain).expect("legal");
        }
        a.tick().expect("a step");
        b.tick().expect("a step");
    }
    // Seeded draws at ε = 1/2 over the steps played: some waits, and not all.
    let n = waits.iter().filter(|&&w| w).count();
    assert!(n >= 3 && n + 3 <= waits.len(), "{n} waits of {}", waits.len());
    let e = a.simulated_helper(HelperKind::Nopa, c.seed, 1.5).expect_err("no probability");
    assert!(e.contains("1.5"), "{e}");
}

/// The `Seat` (what the page's seat game wraps) withholds everything that derives from the
/// goal until the episode is over: the goal in words, the recording (it holds the episode
/// file) and NOPA's belief replay; then it gives them. Each assertion before the end is the
/// test of one guard (docs/testing.md, "The helper seat's guards").
#[test]
fn the_seat_gives_nothing_of_the_goal_before_the_end_and_all_of_it_after() {
    use nopa::session::Seat;
    let c = &cases()[0];
    let ep = episode(c);
    let mut seat = Seat::start(&ep, c.seed, MainKind::Planner).expect("seat");
    let helper = actions_of(c, HelperKind::HpRg);
    while !seat.finished() {
        assert_eq!(seat.revealed_goal(), None, "step {}: the goal in words before the end", seat.step());
        let e = seat.recording().err();
        assert!(e.as_deref().is_some_and(|e| e.contains("holds the goal")), "step {}: the recording before the end ({e:?})", seat.step());
        assert!(seat.belief_replay().is_err(), "step {}: NOPA's belief replay before the end", seat.step());
        let json = serde_json::to_string(&seat.view()).expect("view");
        assert!(!json.contains(&describe(&ep.scene, &ep.goal)), "the seat's view holds the goal text");
        if seat.step() >= WARMUP {
            seat.choose(helper.get(seat.step() as usize).copied().unwrap_or(Action::Noop)).expect("legal");
        }
        seat.tick().expect("a step");
    }
    assert_eq!(seat.revealed_goal(), Some(describe(&ep.scene, &ep.goal)), "the end card's reveal");
    let rec = seat.recording().expect("the recording once over");
    assert!(rec.external_helper && rec.steps.len() == seat.history().len());
    assert_eq!(Seat::from_recording(&rec, None).expect("replays").hash(), seat.hash());
    assert!(!seat.belief_replay().expect("the replay once over").is_empty());
}

/// A seat is only ever a seat: a session whose helper is a policy, a recording of one, and a
/// main agent nobody plays are refused in words.
#[test]
fn a_seat_is_refused_for_a_policys_episode_and_a_main_nobody_plays() {
    use nopa::session::Seat;
    let c = &cases()[0];
    let ep = episode(c);
    let policy = Session::with_options(ep.clone(), HelperKind::Nopa, c.seed, Default::default()).expect("session");
    let e = Seat::of(policy).err().expect("a policy's episode");
    assert!(e.contains("'nopa'") && e.contains("main agent's seat"), "{e}");
    let rec = Session::with_options(ep.clone(), HelperKind::Nopa, c.seed, Default::default()).expect("session").recording().expect("recording");
    assert!(Seat::from_recording(&rec, None).err().expect("a policy's recording").contains("helper policy"));
    assert!(Seat::start(&ep, c.seed, MainKind::External).err().expect("an external main").contains("plays by itself"));
}

/// The `Seat` plays by its own methods: NOPA's suggested choice taken at every step (from the
/// menu of the entity it names) plays NOPA's golden trajectory; a choice makes the next tick
/// play, Stop ends a walk, a step back undoes a whole walk, the log says what the helper did, a
/// guess of a class the scene lacks is refused, and stored steps that do not replay are refused.
#[test]
fn the_seat_plays_nopas_golden_trajectory_by_its_own_methods() {
    use nopa::session::{RecordedStep, Seat};
    let c = &cases()[0];
    let ep = episode(c);
    let mut seat = Seat::start(&ep, c.seed, MainKind::Planner).expect("seat");
    while let Some(s) = seat.simulated_helper(HelperKind::Nopa, c.seed, 0.0).expect("a policy") {
        if seat.step() >= WARMUP {
            if let Some(e) = s.entity {
                assert!(seat.options(e).contains(&s.choice), "step {}: {:?} is on the menu of {e:?}", seat.step(), s.choice);
            }
            seat.choose(s.choice.action).expect("legal");
            assert!(seat.busy(), "a chosen action plays at the next tick");
        }
        seat.tick().expect("a step");
    }
    let want = &c.helpers["nopa"];
    assert_eq!((seat.step(), seat.hash(), seat.finished()), (want.steps, want.final_hash.clone(), true));
    assert!(seat.log().iter().any(|e| e.text.starts_with("Helper ")), "the log says what the helper did: {:?}", seat.log());

    // A walk, stopped: the seat waits again. Then a step back undoes the walk's steps.
    let mut seat = Seat::start(&ep, c.seed, MainKind::Planner).expect("seat");
    while seat.step() < WARMUP {
        seat.tick().expect("warm-up");
    }
    assert!(!seat.busy(), "after the warm-up the world waits for the seat");
    seat.choose(far_room(&ep.scene, &ep.init, AgentId::Helper)).expect("a walk");
    seat.tick().expect("step 3");
    seat.tick().expect("step 4");
    assert!(seat.busy(), "the walk goes on by itself");
    seat.cancel();
    assert!(!seat.busy(), "Stop: the seat waits again");
    assert_eq!(seat.step_back(), WARMUP, "the whole walk undone: back at the end of the warm-up");
    assert_eq!(seat.history().len(), WARMUP as usize);

    let lacking = nopa::world::GoalClass::ALL.iter().copied().find(|&k| ep.scene.object_ids().all(|o| ep.scene.goal_class(o) != Some(k))).expect("a class the scene lacks");
    let container = ep.goal.preds[0].container;
    let guess = nopa::task::Goal { preds: vec![nopa::task::GoalPred { rel: ep.goal.preds[0].rel, obj: lacking, container, count: 1 }] };
    assert!(seat.check_guess(&guess).is_err(), "a guess of {lacking:?}, which the scene lacks");
    assert!(seat.check_guess(&nopa::task::Goal { preds: vec![ep.goal.preds[0]] }).is_ok());

    let mut fresh = Seat::start(&ep, c.seed, MainKind::Planner).expect("seat");
    let bad = [RecordedStep { main: Action::Noop, helper: Action::Noop, hash: "0".repeat(16), belief: None }];
    assert!(fresh.replay_steps(&bad).is_err(), "stored steps that do not replay");
}
