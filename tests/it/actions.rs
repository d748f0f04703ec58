//! Precondition/effect tables for every action (original code: docs/original.md §2.2): each
//! case gives the state before, the main agent's action, the expected outcome and the state
//! after.

use crate::common;
use common::*;
use nopa::world::*;

const M: AgentId = AgentId::Main;
const H: AgentId = AgentId::Helper;

fn run(sc: &Scene, s: &State, a: Action) -> (State, Outcome) {
    let (n, out) = step(sc, s, [a, Action::Noop]);
    assert_eq!(out[1], Ok(Effect::Nothing));
    (n, out[0])
}

/// A failed action changes nothing but the step counter.
fn assert_unchanged(before: &State, after: &State) {
    let mut b = before.clone();
    b.step += 1;
    assert_eq!(&b, after);
}

struct Case {
    name: &'static str,
    before: fn(&Scene) -> State,
    action: Action,
    expect: Outcome,
    after: fn(&Scene, &State) -> bool,
}

fn same(_: &Scene, _: &State) -> bool {
    true
}

fn cases() -> Vec<Case> {
    use Failure as F;
    vec![
        // grab
        Case { name: "grab at table", before: |sc| at(sc, state(sc), M, TABLE), action: Action::Grab { obj: PLATE }, expect: Ok(Effect::Grabbed),
               after: |_, s| s.objects[PLATE.index()] == Placement::Held(M, Hand::Right) },
        Case { name: "grab second fills left hand", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Grab { obj: FORK }, expect: Ok(Effect::Grabbed), after: |_, s| s.objects[FORK.index()] == Placement::Held(M, Hand::Left) },
        Case { name: "grab far away", before: |sc| state(sc), action: Action::Grab { obj: PLATE }, expect: Err(F::NotClose), after: same },
        Case { name: "grab at other furniture", before: |sc| at(sc, state(sc), M, FRIDGE), action: Action::Grab { obj: PLATE }, expect: Err(F::NotClose), after: same },
        Case { name: "grab inside closed fridge", before: |sc| at(sc, state(sc), M, FRIDGE), action: Action::Grab { obj: APPLE }, expect: Err(F::InsideClosed { container: FRIDGE }), after: same },
        Case { name: "grab inside open fridge", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.open[FRIDGE.index()] = true; s },
               action: Action::Grab { obj: APPLE }, expect: Ok(Effect::Grabbed), after: |_, s| s.objects[APPLE.index()] == Placement::Held(M, Hand::Right) },
        Case { name: "grab with both hands full", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[REMOTE.index()] = Placement::Held(M, Hand::Right); s.objects[BOOK.index()] = Placement::Held(M, Hand::Left); s },
               action: Action::Grab { obj: PLATE }, expect: Err(F::HandsFull), after: same },
        Case { name: "grab already held", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Grab { obj: PLATE }, expect: Err(F::AlreadyHolding), after: same },
        Case { name: "grab from the helper's hand", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[PLATE.index()] = Placement::Held(H, Hand::Right); s },
               action: Action::Grab { obj: PLATE }, expect: Err(F::HeldBy { holder: H }), after: same },
        Case { name: "grab unknown object", before: |sc| state(sc), action: Action::Grab { obj: ObjId(99) }, expect: Err(F::UnknownObject { obj: ObjId(99) }), after: same },
        // open / close
        Case { name: "open fridge", before: |sc| at(sc, state(sc), M, FRIDGE), action: Action::Open { furniture: FRIDGE }, expect: Ok(Effect::Opened), after: |_, s| s.open[FRIDGE.index()] },
        Case { name: "open far away", before: |sc| state(sc), action: Action::Open { furniture: FRIDGE }, expect: Err(F::NotClose), after: same },
        Case { name: "open open fridge", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.open[FRIDGE.index()] = true; s }, action: Action::Open { furniture: FRIDGE }, expect: Err(F::AlreadyOpen), after: same },
        Case { name: "open with full hands", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s.objects[FORK.index()] = Placement::Held(M, Hand::Left); s },
               action: Action::Open { furniture: FRIDGE }, expect: Err(F::HandsFull), after: same },
        Case { name: "open a table", before: |sc| at(sc, state(sc), M, TABLE), action: Action::Open { furniture: TABLE }, expect: Err(F::NotOpenable), after: same },
        Case { name: "open unknown furniture", before: |sc| state(sc), action: Action::Open { furniture: FurnId(50) }, expect: Err(F::UnknownFurniture { furniture: FurnId(50) }), after: same },
        Case { name: "close open fridge with full hands", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.open[FRIDGE.index()] = true; s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s.objects[FORK.index()] = Placement::Held(M, Hand::Left); s },
               action: Action::Close { furniture: FRIDGE }, expect: Ok(Effect::Closed), after: |_, s| !s.open[FRIDGE.index()] },
        Case { name: "close closed fridge", before: |sc| at(sc, state(sc), M, FRIDGE), action: Action::Close { furniture: FRIDGE }, expect: Err(F::AlreadyClosed), after: same },
        Case { name: "close far away", before: |sc| { let mut s = state(sc); s.open[FRIDGE.index()] = true; s }, action: Action::Close { furniture: FRIDGE }, expect: Err(F::NotClose), after: same },
        // putback (ON)
        Case { name: "put plate on table", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[APPLE.index()] = Placement::Held(M, Hand::Left); s },
               action: Action::Putback { obj: APPLE, furniture: TABLE }, expect: Ok(Effect::Put), after: |_, s| s.objects[APPLE.index()] == Placement::On(TABLE) && s.hands(M) == [None, None] },
        Case { name: "put without holding", before: |sc| at(sc, state(sc), M, TABLE), action: Action::Putback { obj: PLATE, furniture: TABLE }, expect: Err(F::NotHolding), after: same },
        Case { name: "put on a fridge", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Putback { obj: PLATE, furniture: FRIDGE }, expect: Err(F::NotSurface), after: same },
        Case { name: "put on far table", before: |sc| { let mut s = at(sc, state(sc), M, FRIDGE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Putback { obj: PLATE, furniture: TABLE }, expect: Err(F::NotClose), after: same },
        Case { name: "put the helper's object", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[PLATE.index()] = Placement::Held(H, Hand::Right); s },
               action: Action::Putback { obj: PLATE, furniture: TABLE }, expect: Err(F::NotHolding), after: same },
        // putin (INSIDE)
        Case { name: "putin open dishwasher", before: |sc| { let mut s = at(sc, state(sc), M, DISHWASHER); s.open[DISHWASHER.index()] = true; s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Putin { obj: PLATE, furniture: DISHWASHER }, expect: Ok(Effect::Put), after: |_, s| s.objects[PLATE.index()] == Placement::In(DISHWASHER) },
        Case { name: "putin closed dishwasher", before: |sc| { let mut s = at(sc, state(sc), M, DISHWASHER); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Putin { obj: PLATE, furniture: DISHWASHER }, expect: Err(F::ContainerClosed), after: same },
        Case { name: "putin a table", before: |sc| { let mut s = at(sc, state(sc), M, TABLE); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s },
               action: Action::Putin { obj: PLATE, furniture: TABLE }, expect: Err(F::NotContainer), after: same },
        // walk
        Case { name: "walk one metre", before: |sc| state(sc), action: Action::Walktowards { target: Target::Furniture(SOFA) }, expect: Ok(Effect::Walking),
               after: |_, s| { let p = s.agents[0].pos; ((p.x - 1.0).powi(2) + (p.y - 3.0).powi(2) - 1.0).abs() < 1e-9 && s.agents[0].near.is_none() } },
        Case { name: "walk arrives when close", before: |sc| { let mut s = state(sc); let t = sc.apartment.stand(TABLE); s.agents[0].pos = Vec2::new(t.x - 0.6, t.y + 0.5); s }, action: Action::Walktowards { target: Target::Furniture(TABLE) },
               expect: Ok(Effect::Arrived), after: |sc, s| s.agents[0].near == Some(TABLE) && s.agents[0].pos == sc.apartment.stand(TABLE) },
        Case { name: "walk to an object goes to its furniture", before: |sc| { let mut s = state(sc); let t = sc.apartment.stand(FRIDGE); s.agents[0].pos = Vec2::new(t.x, t.y + 0.9); s }, action: Action::Walktowards { target: Target::Object(APPLE) },
               expect: Ok(Effect::Arrived), after: |_, s| s.agents[0].near == Some(FRIDGE) },
        Case { name: "walk to a room", before: |sc| { let mut s = state(sc); s.agents[0].pos = Vec2::new(2.0, 2.5); s }, action: Action::Walktowards { target: Target::Room(KITCHEN) },
               expect: Ok(Effect::Arrived), after: |_, s| s.agents[0].pos == Vec2::new(2.5, 2.0) && s.agents[0].near.is_none() },
        Case { name: "walk leaves the furniture", before: |sc| at(sc, state(sc), M, TABLE), action: Action::Walktowards { target: Target::Furniture(SOFA) }, expect: Ok(Effect::Walking),
               after: |_, s| s.agents[0].near.is_none() },
        Case { name: "walk to own held object", before: |sc| { let mut s = state(sc); s.objects[PLATE.index()] = Placement::Held(M, Hand::Right); s }, action: Action::Walktowards { target: Target::Object(PLATE) },
               expect: Err(F::AlreadyHolding), after: same },
        Case { name: "walk to unknown room", before: |sc| state(sc), action: Action::Walktowards { target: Target::Room(RoomId(9)) }, expect: Err(F::UnknownRoom { room: RoomId(9) }), after: same },
        Case { name: "noop", before: |sc| state(sc), action: Action::Noop, expect: Ok(Effect::Nothing), after: same },
    ]
}

#[test]
fn action_table() {
    let sc = scene();
    for c in cases() {
        let before = (c.before)(&sc);
        before.validate(&sc).unwrap_or_else(|e| panic!("{}: bad fixture: {e}", c.name));
        let (after, out) = run(&sc, &before, c.action);
        assert_eq!(out, c.expect, "case '{}'", c.name);
        if out.is_err() {
            assert_unchanged(&before, &after);
        }
        assert!((c.after)(&sc, &after), "case '{}': state after is wrong: {:?}", c.name, after);
        after.validate(&sc).unwrap_or_else(|e| panic!("{}: invalid state after: {e}", c.name));
    }
}

#[test]
fn walk_crosses_the_door_and_arrives() {
    let sc = scene();
    let mut s = state(&sc);
    let mut steps = 0;
    loop {
        let (n, out) = run(&sc, &s, Action::Walktowards { target: Target::Furniture(SOFA) });
        s = n;
        steps += 1;
        if out == Ok(Effect::Arrived) {
            break;
        }
        assert_eq!(out, Ok(Effect::Walking));
        assert!(steps < 20, "never arrived");
    }
    let path = sc.apartment.nav().distance(Vec2::new(1.0, 3.0), KITCHEN, sc.apartment.stand(SOFA), LIVING);
    assert_eq!(steps, path.ceil() as usize, "1 m per step along a {path:.2} m path");
    assert_eq!(s.agents[0].room, LIVING);
    assert_eq!(s.agents[0].near, Some(SOFA));
}

#[test]
fn speed_is_per_agent() {
    let base = scene();
    let sc = Scene::new(base.apartment.clone(), base.objects().to_vec(), [AgentSpec { speed: 1.0 }, AgentSpec { speed: 3.0 }]).unwrap();
    let s = state(&sc);
    let (n, _) = step(&sc, &s, [Action::Walktowards { target: Target::Room(LIVING) }, Action::Walktowards { target: Target::Room(KITCHEN) }]);
    assert!((n.agents[0].pos.dist(s.agents[0].pos) - 1.0).abs() < 1e-9);
    assert!((n.agents[1].pos.dist(s.agents[1].pos) - 3.0).abs() < 1e-9);
}

#[test]
fn same_object_conflict_lets_exactly_one_act() {
    let sc = scene();
    let mut wins = [0, 0];
    for seed in 0..40 {
        let mut s = at(&sc, at(&sc, state(&sc), M, TABLE), H, TABLE);
        s.rng = rand::SeedableRng::seed_from_u64(seed);
        let (n, out) = step(&sc, &s, [Action::Grab { obj: PLATE }, Action::Grab { obj: PLATE }]);
        let ok: Vec<bool> = out.iter().map(|o| o.is_ok()).collect();
        assert_eq!(ok.iter().filter(|x| **x).count(), 1, "exactly one grab succeeds: {out:?}");
        let winner = if ok[0] { 0 } else { 1 };
        assert_eq!(out[1 - winner], Err(Failure::Conflict));
        assert_eq!(n.objects[PLATE.index()], Placement::Held(AgentId::BOTH[winner], Hand::Right));
        wins[winner] += 1;
    }
    assert!(wins[0] > 5 && wins[1] > 5, "the RNG picks both agents: {wins:?}");
}

#[test]
fn two_walks_to_the_same_place_do_not_conflict() {
    let sc = scene();
    let s = state(&sc);
    let w = Action::Walktowards { target: Target::Furniture(TABLE) };
    let (_, out) = step(&sc, &s, [w, w]);
    assert!(out.iter().all(|o| o.is_ok()), "{out:?}");
}

#[test]
fn walk_and_grab_of_the_same_object_conflict() {
    let sc = scene();
    let s = at(&sc, state(&sc), M, TABLE);
    let (_, out) = step(&sc, &s, [Action::Grab { obj: PLATE }, Action::Walktowards { target: Target::Object(PLATE) }]);
    assert_eq!(out.iter().filter(|o| **o == Err(Failure::Conflict)).count(), 1, "{out:?}");
}

#[test]
fn both_agents_act_in_one_step() {
    let sc = scene();
    let mut s = at(&sc, at(&sc, state(&sc), M, FRIDGE), H, SOFA);
    s.open[FRIDGE.index()] = false;
    let (n, out) = step(&sc, &s, [Action::Open { furniture: FRIDGE }, Action::Grab { obj: REMOTE }]);
    assert_eq!(out, [Ok(Effect::Opened), Ok(Effect::Grabbed)]);
    assert!(n.open[FRIDGE.index()]);
    assert_eq!(n.objects[REMOTE.index()], Placement::Held(H, Hand::Right));
    assert_eq!(n.step, 1);
}

/// Give (the handover that replaces the original's `offer`, which only marked the object:
/// docs/original.md §2.2): the giver holds the object, both stand in the same room
/// within REACH metres, and the other has a free hand; otherwise nothing changes.
#[test]
fn give_needs_the_same_room_reach_and_a_free_hand() {
    let sc = scene();
    let holding = |main: Vec2, main_room: RoomId, helper: Vec2, helper_room: RoomId| {
        let mut s = state(&sc);
        s.objects[PLATE.index()] = Placement::Held(M, Hand::Right);
        s.agents[M.index()] = AgentState { pos: main, room: main_room, near: None };
        s.agents[H.index()] = AgentState { pos: helper, room: helper_room, near: None };
        s
    };
    let give = Action::Give { obj: PLATE };
    // 1 m apart in the kitchen: handed over, into the helper's first free hand.
    let s = holding(Vec2::new(1.0, 3.0), KITCHEN, Vec2::new(2.0, 3.0), KITCHEN);
    let (n, out) = run(&sc, &s, give);
    assert_eq!(out, Ok(Effect::Given));
    assert_eq!(n.objects[PLATE.index()], Placement::Held(H, Hand::Right));
    // 3 m apart in the same room: too far.
    let s = holding(Vec2::new(1.0, 3.0), KITCHEN, Vec2::new(4.0, 3.0), KITCHEN);
    let (n, out) = run(&sc, &s, give);
    assert_eq!(out, Err(Failure::TooFar));
    assert_unchanged(&s, &n);
    // 0.4 m apart but on either side of the kitchen/living-room wall: too far as well.
    let s = holding(Vec2::new(4.8, 1.0), KITCHEN, Vec2::new(5.2, 1.0), LIVING);
    let (n, out) = run(&sc, &s, give);
    assert_eq!(out, Err(Failure::TooFar));
    assert_unchanged(&s, &n);
    // Close, but the helper's hands are full.
    let mut s = holding(Vec2::new(1.0, 3.0), KITCHEN, Vec2::new(2.0, 3.0), KITCHEN);
    s.objects[APPLE.index()] = Placement::Held(H, Hand::Right);
    s.objects[FORK.index()] = Placement::Held(H, Hand::Left);
    let (n, out) = run(&sc, &s, give);
    assert_eq!(out, Err(Failure::OtherHandsFull));
    assert_unchanged(&s, &n);
    // Close, but nothing in hand.
    let mut s = holding(Vec2::new(1.0, 3.0), KITCHEN, Vec2::new(2.0, 3.0), KITCHEN);
    s.objects[PLATE.index()] = Placement::On(TABLE);
    let (n, out) = run(&sc, &s, give);
    assert_eq!(out, Err(Failure::NotHolding));
    assert_unchanged(&s, &n);
}

/// A walk to the furniture the agent already stands at arrives at once, and moves nothing.
#[test]
fn a_walk_to_where_the_agent_already_stands_arrives_at_once() {
    let sc = scene();
    let s = at(&sc, state(&sc), M, TABLE);
    let (n, out) = run(&sc, &s, Action::Walktowards { target: Target::Furniture(TABLE) });
    assert_eq!(out, Ok(Effect::Arrived));
    assert_eq!(n.agents[M.index()], s.agents[M.index()]);
}
