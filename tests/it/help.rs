//! HelpPlanner on hand-built states: disturbance, candidate set, values worked by hand
//! (Eq. 1 with w_m and p < 1), the commitment to last step's edge, the choice.

use crate::common;
use common::*;
use nopa::nopa::candidates::candidates;
use nopa::nopa::{choose, disturbance, Candidate, Edge, HelpConfig, HelpEdge, HelpInput};
use nopa::nopa::Particle;
use nopa::planner::{PlannerConfig, Prediction};
use nopa::task::{Goal, GoalPred, Rel};
use nopa::world::*;

fn particle(obj: GoalClass, furniture: FurnId, rel: Rel) -> Particle {
    Particle { goal: Goal { preds: vec![GoalPred { rel, obj, container: furniture, count: 1 }] }, plan: Prediction::default(), rejected_by: None, weight: 1.0 }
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
fn a_certain_goal_edge_is_chosen_and_an_uncertain_target_is_not_guessed() {
    let sc = scene();
    let s0 = state(&sc);
    let cfg = HelpConfig::default();
    let pc = PlannerConfig::helper();
    // All 4 particles want the plate in the dishwasher.
    let ps: Vec<Particle> = (0..4).map(|_| particle(GoalClass::Plate, DISHWASHER, Rel::Inside)).collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let c = candidates(&cfg, &pc, &HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] });
    let best = &c[0];
    assert_eq!(best.edge, HelpEdge::Place(Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside }));
    assert_eq!((best.p, best.l_m, best.disturbance), (1.0, 100.0, 2.0));
    // Only in the goal: its L_M is the L_max placeholder, and the panel must say so.
    assert!(best.beyond_plans(&cfg));
    let seen = Candidate { l_m: 7.0, ..best.clone() };
    assert!(!seen.beyond_plans(&cfg), "an edge a plan reaches in 7 steps");
    assert!(!Candidate { back: true, ..best.clone() }.beyond_plans(&cfg), "putting back saves the main agent nothing, it is no placeholder");
    // L_H by hand (stand points 0.35 m off the footprint side with the most space, walks
    // rounded to whole steps): the helper at (8, 2) walks via the door (5, 2) to the
    // table's stand (1.65, 1.95): 3 + √(3.35² + 0.05²) = 6.35 m → 6; grab 1; walk to the
    // dishwasher's stand (3.65, 0.4): √(2² + 1.55²) = 2.53 m → 3; open 1; put in 1.
    assert_eq!(best.l_h, 12.0);
    // p = 1: no cost and no disturbance (both are scaled by 1 − p):
    // V = 1·min(100 − 12, 100)·1 − 1·L_back·0 − 5·0·2 = 88.
    assert_eq!(best.value, 88.0);
    let chosen = choose(&c, &cfg, None).expect("a certain far edge beats the threshold 3");
    assert_eq!(chosen.first, Action::Walktowards { target: Target::Object(PLATE) });
    let ps: Vec<Particle> = [DISHWASHER, SOFA, TABLE]
        .into_iter()
        .map(|f| particle(GoalClass::Apple, f, if f == SOFA || f == TABLE { Rel::On } else { Rel::Inside }))
        .collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let c = candidates(&cfg, &pc, &HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] });
    assert!(c.iter().all(|x| x.p <= 1.0 / 3.0 + 1e-9 || matches!(x.edge, HelpEdge::Offer(APPLE))));
    // Split evenly over 3 containers, the helper does not guess one: it hands the apple over.
    let chosen = choose(&c, &cfg, None).expect("the apple is certainly needed");
    assert_eq!(chosen.edge, HelpEdge::Offer(APPLE), "{c:?}");
}

#[test]
fn a_moved_object_no_longer_needed_is_put_back() {
    let sc = scene();
    let s0 = state(&sc);
    // The helper holds the plate it took from the table, next to the table; no particle wants it.
    let mut st = at(&sc, s0.clone(), AgentId::Helper, TABLE);
    st.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    let cfg = HelpConfig::default();
    let inp = HelpInput { scene: &sc, s0: &s0, st: &st, me: AgentId::Helper, particles: &[], moved: &[PLATE] };
    let c = candidates(&cfg, &PlannerConfig::helper(), &inp);
    let chosen = choose(&c, &cfg, None).expect("putting back is worth it");
    assert!(chosen.back);
    assert_eq!(chosen.first, Action::Putback { obj: PLATE, furniture: TABLE });
    // "Put back" off (the Teach card's toggle, `return_edges: false`): no return edge at all.
    let off = HelpConfig { return_edges: false, ..HelpConfig::default() };
    assert!(off.w_m > 0.0, "w_m alone does not bring return edges back");
    assert!(candidates(&off, &PlannerConfig::helper(), &inp).iter().all(|c| !c.back));
    // Only what this helper moved goes back: the plate the main agent put on the sofa stays
    // there, though no particle wants it (the original offered every initial edge back).
    let mut by_main = s0.clone();
    by_main.objects[PLATE.index()] = Placement::On(SOFA);
    let backs = |moved: &[ObjId]| {
        let inp = HelpInput { scene: &sc, s0: &s0, st: &by_main, me: AgentId::Helper, particles: &[], moved };
        candidates(&cfg, &PlannerConfig::helper(), &inp).into_iter().filter(|c| c.back).count()
    };
    assert_eq!(backs(&[]), 0, "the main agent's move is not undone");
    assert_eq!(backs(&[PLATE]), 1, "the same move by the helper is");
}

/// A long house for the paper's Fig. 1: the fridge (with the apple) at the west end of
/// the kitchen, the kitchen table and the coffee table at the east end of the living
/// room, 20 m away; the helper stands at the fridge, the main agent between the tables.
fn long_house() -> (Scene, State) {
    let f = furniture;
    let spec = ApartmentSpec {
        name: "long".into(),
        rooms: vec![
            Room { kind: RoomKind::Kitchen, rect: Rect::new(0.0, 0.0, 12.0, 4.0) },
            Room { kind: RoomKind::Livingroom, rect: Rect::new(12.0, 0.0, 24.0, 4.0) },
        ],
        doors: vec![Door { rooms: [RoomId(0), RoomId(1)], at: Vec2::new(12.0, 2.0) }],
        furniture: vec![
            f("fridge", 0, Rect::new(0.1, 0.1, 0.9, 0.8), false, true, true),
            f("kitchentable", 1, Rect::new(20.0, 0.2, 21.5, 1.0), true, false, false),
            f("coffeetable", 1, Rect::new(20.0, 3.0, 21.5, 3.8), true, false, false),
        ],
    };
    let sc = Scene::new(
        Apartment::new(spec).expect("long apartment is valid"),
        vec![ObjectSpec { class: "apple".into() }],
        [AgentSpec::default(); 2],
    )
    .expect("long scene is valid");
    let (fridge, kt) = (FurnId(0), FurnId(1));
    let mut s = State::new(
        vec![Placement::In(fridge)],
        3,
        [
            AgentState { pos: Vec2::new(21.0, 2.0), room: RoomId(1), near: None },
            AgentState { pos: Vec2::new(1.0, 1.5), room: RoomId(0), near: None },
        ],
        3,
    );
    s = at(&sc, s, AgentId::Helper, fridge);
    let _ = kt;
    (sc, s)
}

#[test]
fn fig1_certain_object_ambiguous_target_is_handed_over() {
    use nopa::planner::{predict, Problem};
    use rand::SeedableRng;
    let (sc, s0) = long_house();
    let apple = ObjId(0);
    let (kt, ct) = (FurnId(1), FurnId(2));
    let mut rng = rand_pcg::Pcg32::seed_from_u64(1);
    // Half the particles put the apple on the kitchen table, half on the coffee table;
    // every predicted plan fetches the apple first.
    let ps: Vec<Particle> = [kt, kt, ct, ct]
        .into_iter()
        .map(|f| {
            let goal = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Apple, container: f, count: 1 }] };
            let prob = Problem { scene: &sc, goal: &goal, agent: AgentId::Main, exclude: &[] };
            let plan = predict(&prob, &s0, 15, &PlannerConfig::main(), &mut rng);
            Particle { goal, plan, rejected_by: None, weight: 1.0 }
        })
        .collect();
    assert!(ps.iter().all(|p| p.plan.actions.contains(&Action::Grab { obj: apple })), "each plan fetches the apple");
    let refs: Vec<&Particle> = ps.iter().collect();
    let cfg = HelpConfig::default();
    let pc = PlannerConfig::helper();
    let inp = HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] };
    let c = candidates(&cfg, &pc, &inp);
    let chosen = choose(&c, &cfg, None).expect("handing the apple over is worth it");
    assert_eq!(chosen.edge, HelpEdge::Offer(apple), "{c:#?}");
    assert_eq!(chosen.p, 1.0, "every particle needs the apple");
    assert_eq!(chosen.first, Action::Open { furniture: FurnId(0) });
    let put = c.iter().find(|x| matches!(x.edge, HelpEdge::Place(e) if e.furniture == kt)).expect("the guess is a candidate");
    assert!((put.p - 0.5).abs() < 1e-9 && put.value < chosen.value, "guessing a table is worth less: {put:?}");
    // With a certain target the helper puts the apple there itself.
    let certain: Vec<&Particle> = vec![&ps[0], &ps[1]];
    let inp = HelpInput { particles: &certain, ..inp };
    let c = candidates(&cfg, &pc, &inp);
    let chosen = choose(&c, &cfg, None).expect("a certain edge is worth acting on");
    assert_eq!(chosen.edge, HelpEdge::Place(Edge { obj: apple, furniture: kt, rel: Rel::On }), "{c:#?}");
}

#[test]
fn handover_moves_the_object_into_the_free_hand() {
    let sc = scene();
    let mut s = state(&sc);
    s.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    let give = Action::Give { obj: PLATE };
    assert_eq!(step(&sc, &s, [Action::Noop, give]).1[1], Err(Failure::TooFar), "rooms apart");
    // Walking to the other agent closes the gap; then the handover works.
    let mut t = s.clone();
    for _ in 0..12 {
        t = step(&sc, &t, [Action::Noop, Action::Walktowards { target: Target::Agent(AgentId::Main) }]).0;
    }
    assert!(t.agent(AgentId::Helper).pos.dist(t.agent(AgentId::Main).pos) <= REACH);
    let (u, out) = step(&sc, &t, [Action::Noop, give]);
    assert_eq!(out[1], Ok(Effect::Given));
    assert_eq!(u.objects[PLATE.index()].holder(), Some(AgentId::Main));
    assert_eq!(step(&sc, &t, [Action::Noop, Action::Give { obj: FORK }]).1[1], Err(Failure::NotHolding));
    let mut full = t.clone();
    full.objects[APPLE.index()] = Placement::Held(AgentId::Main, Hand::Right);
    full.objects[FORK.index()] = Placement::Held(AgentId::Main, Hand::Left);
    assert_eq!(step(&sc, &full, [Action::Noop, give]).1[1], Err(Failure::OtherHandsFull));
    assert_eq!(
        step(&sc, &t, [Action::Walktowards { target: Target::Agent(AgentId::Main) }, Action::Noop]).1[0],
        Err(Failure::WalkToSelf)
    );
}

#[test]
fn carrying_one_object_the_helper_fetches_a_second_for_the_same_trip() {
    use nopa::nopa::second_object;
    let sc = scene();
    let s0 = state(&sc);
    // The helper holds the plate at the table, where the fork also lies; every particle
    // wants both on the sofa (a closed dishwasher could not be opened with both hands full).
    let mut st = at(&sc, s0.clone(), AgentId::Helper, TABLE);
    st.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    let goal = Goal {
        preds: vec![
            GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: SOFA, count: 1 },
            GoalPred { rel: Rel::On, obj: GoalClass::Cutleryfork, container: SOFA, count: 1 },
        ],
    };
    let ps: Vec<Particle> = (0..3).map(|_| Particle { goal: goal.clone(), plan: Prediction::default(), rejected_by: None, weight: 1.0 }).collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let cfg = HelpConfig::default();
    let inp = HelpInput { scene: &sc, s0: &s0, st: &st, me: AgentId::Helper, particles: &refs, moved: &[PLATE] };
    let c = candidates(&cfg, &PlannerConfig::helper(), &inp);
    let chosen = choose(&c, &cfg, None).expect("carrying the plate is worth it");
    assert_eq!(chosen.edge, HelpEdge::Place(Edge { obj: PLATE, furniture: SOFA, rel: Rel::On }), "{c:?}");
    assert!(chosen.first.is_walk());
    assert_eq!(second_object(&sc, &st, AgentId::Helper, &c, chosen, cfg.threshold), Some(FORK), "{c:?}");
    // With both hands full there is nothing to add.
    let mut full = st.clone();
    full.objects[APPLE.index()] = Placement::Held(AgentId::Helper, Hand::Left);
    let inp = HelpInput { st: &full, ..inp };
    let c = candidates(&cfg, &PlannerConfig::helper(), &inp);
    let chosen = choose(&c, &cfg, None).expect("still worth carrying");
    assert_eq!(second_object(&sc, &full, AgentId::Helper, &c, chosen, cfg.threshold), None);
    // A fork shut in the fridge is no second object: the helper's hands would be full at a
    // closed door. (The fridge is as near as the table: only the rule keeps it out.)
    let mut shut = st.clone();
    shut.objects[FORK.index()] = Placement::In(FRIDGE);
    assert!(!shut.is_open(FRIDGE));
    let inp = HelpInput { st: &shut, ..inp };
    let c = candidates(&cfg, &PlannerConfig::helper(), &inp);
    let chosen = choose(&c, &cfg, None).expect("still worth carrying");
    assert!(c.iter().any(|x| x.edge.obj() == FORK && x.value > cfg.threshold), "the fork is a candidate: {c:?}");
    assert_eq!(second_object(&sc, &shut, AgentId::Helper, &c, chosen, cfg.threshold), None);
    // Open, the same fork is worth the detour.
    let mut open = shut.clone();
    open.open[FRIDGE.index()] = true;
    let inp = HelpInput { st: &open, ..inp };
    let c = candidates(&cfg, &PlannerConfig::helper(), &inp);
    let chosen = choose(&c, &cfg, None).expect("still worth carrying");
    assert_eq!(second_object(&sc, &open, AgentId::Helper, &c, chosen, cfg.threshold), Some(FORK));
}

/// One straight kitchen, 12 m × 4 m, with three surfaces whose stands lie on the line
/// y = 1: the coffee table at x = 1, the kitchen table at x = 6, the stove at x = 11.
/// Two plates: plate 0 starts on the kitchen table, plate 1 on the stove.
fn straight_kitchen() -> (Scene, [FurnId; 3]) {
    let surface = |class: &str, x: f64| Furniture {
        stand: Some(Vec2::new(x, 1.0)),
        ..furniture(class, 0, Rect::new(x - 0.5, 2.0, x + 0.5, 3.0), true, false, false)
    };
    let spec = ApartmentSpec {
        name: "straight".into(),
        rooms: vec![Room { kind: RoomKind::Kitchen, rect: Rect::new(0.0, 0.0, 12.0, 4.0) }],
        doors: vec![],
        furniture: vec![surface("kitchentable", 6.0), surface("coffeetable", 1.0), surface("stove", 11.0)],
    };
    let sc = Scene::new(
        Apartment::new(spec).expect("straight kitchen is valid"),
        vec![ObjectSpec { class: "plate".into() }, ObjectSpec { class: "plate".into() }],
        [AgentSpec::default(); 2],
    )
    .expect("straight scene is valid");
    (sc, [FurnId(0), FurnId(1), FurnId(2)])
}

/// Eq. 1 as docs/nopa.md states it, V = w_r·min(L_M − L_H, L_cap)·p − w_c·L_back·(1 − p)
/// − w_m·(1 − p)·D, on two candidates that differ only in D, with p = 1/2.
///
/// s⁰: plate 0 ON kitchentable, plate 1 ON stove. sᵗ: the main agent has picked plate 1
/// up. The helper stands at the kitchen table. Two particles: "a plate ON the stove" and
/// "a plate ON the coffee table" (goal-only, so L_M = L_max = 100 and p = 1/2 for each).
///
/// - e₁ = plate 0 → stove. Class counts ON: s⁰ {table 1, stove 1}; sᵗ {table 1} (held
///   objects do not count): |sᵗ − s⁰| = 1. After e₁ {stove 1}: 1. D = 1 − 1 = 0.
/// - e₂ = plate 0 → coffee table. After e₂ {coffee table 1}: 1 + 1 + 1 = 3. D = 2.
/// - Both helper plans: grab 1, walk 5 m → 5, put 1: L_H = 7; the plan does not start
///   with a walk, so L_back = 7.
///
/// V(e₁) = 1·min(100 − 7, 100)·0.5 − 1·7·0.5 − 5·0.5·0 = 46.5 − 3.5 − 0 = 43
/// V(e₂) = 46.5 − 3.5 − 5·0.5·2                         = 46.5 − 3.5 − 5 = 38
///
/// With w_m = 0 the two are worth the same (43); with w_m = 1, V(e₂) = 42.
#[test]
fn disturbance_weighs_in_with_w_m_when_p_is_below_one() {
    let (sc, [kt, ct, stove]) = straight_kitchen();
    let (p0, p1) = (ObjId(0), ObjId(1));
    let mut s0 = State::new(
        vec![Placement::On(kt), Placement::On(stove)],
        3,
        [
            AgentState { pos: Vec2::new(6.0, 3.5), room: RoomId(0), near: None },
            AgentState { pos: Vec2::new(6.0, 1.0), room: RoomId(0), near: None },
        ],
        5,
    );
    s0 = at(&sc, s0, AgentId::Helper, kt);
    let mut st = s0.clone();
    st.objects[p1.index()] = Placement::Held(AgentId::Main, Hand::Right);
    let ps = [particle(GoalClass::Plate, stove, Rel::On), particle(GoalClass::Plate, ct, Rel::On)];
    let refs: Vec<&Particle> = ps.iter().collect();
    let inp = HelpInput { scene: &sc, s0: &s0, st: &st, me: AgentId::Helper, particles: &refs, moved: &[] };
    let pc = PlannerConfig::helper();
    let (e1, e2) = (Edge { obj: p0, furniture: stove, rel: Rel::On }, Edge { obj: p0, furniture: ct, rel: Rel::On });

    let place_values = |cfg: &HelpConfig| {
        let c = candidates(cfg, &pc, &inp);
        let get = |e: Edge| c.iter().find(|x| x.edge == HelpEdge::Place(e)).unwrap_or_else(|| panic!("{e:?} is a candidate: {c:#?}")).clone();
        (get(e1), get(e2), c)
    };
    let cfg = HelpConfig { offer_edges: false, ..HelpConfig::default() };
    assert_eq!((cfg.w_r, cfg.w_c, cfg.w_m), (1.0, 1.0, 5.0), "docs/nopa.md weights");
    let (c1, c2, c) = place_values(&cfg);
    // The fixture: what the hand computation above assumes.
    for x in [&c1, &c2] {
        assert_eq!((x.p, x.l_m, x.l_h), (0.5, 100.0, 7.0), "{x:?}");
        assert_eq!(x.first, Action::Grab { obj: p0 });
    }
    assert_eq!((c1.disturbance, c2.disturbance), (0.0, 2.0));
    assert_eq!((c1.value, c2.value), (43.0, 38.0), "V(e1) = 46.5 − 3.5 − 0, V(e2) = 46.5 − 3.5 − 5");
    let chosen = choose(&c, &cfg, None).expect("43 beats the threshold 3");
    assert_eq!(chosen.edge, HelpEdge::Place(e1), "the edge that disturbs less wins: {c:#?}");

    let (c1, c2, _) = place_values(&HelpConfig { w_m: 0.0, ..cfg.clone() });
    assert_eq!((c1.value, c2.value), (43.0, 43.0), "without w_m, D does not count");
    let (c1, c2, _) = place_values(&HelpConfig { w_m: 1.0, ..cfg.clone() });
    assert_eq!((c1.value, c2.value), (43.0, 42.0), "w_m = 1: V(e2) = 46.5 − 3.5 − 1·0.5·2");
}

fn scored(edge: HelpEdge, value: f64) -> Candidate {
    Candidate { edge, back: false, p: 1.0, l_m: 100.0, l_h: 5.0, disturbance: 0.0, value, first: Action::Noop }
}

/// docs/nopa.md: "The helper takes the first action of the best candidate above the
/// threshold [3]. While it is within 3 of the best, the helper keeps the edge it chose
/// the step before."
#[test]
fn the_helper_keeps_last_steps_edge_while_it_is_within_the_margin() {
    let cfg = HelpConfig::default();
    assert_eq!((cfg.threshold, cfg.commit_margin), (3.0, 3.0));
    let a = HelpEdge::Place(Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside });
    let b = HelpEdge::Place(Edge { obj: FORK, furniture: SOFA, rel: Rel::On });
    let other = HelpEdge::Offer(APPLE);
    let pick = |vals: &[(HelpEdge, f64)], last: Option<HelpEdge>| {
        let c: Vec<Candidate> = vals.iter().map(|&(e, v)| scored(e, v)).collect();
        choose(&c, &cfg, last).map(|x| x.edge)
    };
    // Best first, as `candidates` sorts them.
    assert_eq!(pick(&[(a, 10.0), (b, 8.0)], None), Some(a), "no previous edge: the best");
    assert_eq!(pick(&[(a, 10.0), (b, 8.0)], Some(b)), Some(b), "10 − 8 = 2 ≤ 3: keep b");
    assert_eq!(pick(&[(a, 10.0), (b, 7.5)], Some(b)), Some(b), "10 − 7.5 = 2.5 ≤ 3: keep b");
    assert_eq!(pick(&[(a, 10.0), (b, 6.5)], Some(b)), Some(a), "10 − 6.5 = 3.5 > 3: switch to a");
    assert_eq!(pick(&[(a, 10.0), (b, 8.0)], Some(a)), Some(a), "the best is kept");
    assert_eq!(pick(&[(a, 10.0), (b, 8.0)], Some(other)), Some(a), "the previous edge is no longer a candidate");
    assert_eq!(pick(&[(a, 5.0), (b, 2.5)], Some(b)), Some(a), "within 3 of the best but not above the threshold 3");
    assert_eq!(pick(&[(a, 2.5), (b, 2.0)], Some(b)), None, "nothing above the threshold: wait");
    // "Above" is strict for the kept edge too: worth exactly 3 it is dropped, 3.01 kept.
    assert_eq!(pick(&[(a, 5.0), (b, 3.0)], Some(b)), Some(a), "b at the threshold, not above it");
    assert_eq!(pick(&[(a, 5.0), (b, 3.01)], Some(b)), Some(b), "b just above it, within 3 of the best");
    assert_eq!(pick(&[(a, 3.0), (b, 3.0)], None), None, "the best at the threshold: wait");
}

#[test]
fn the_helpers_steps_count_its_own_speed() {
    // The case above with the helper at 3 m per step (the original's `:3:`, docs/original.md §2.3):
    // walks of 6.35 m → 6.35 / 3 = 2.1 → 2 steps and 2.53 m → 0.84 → 1 step; grab, open
    // and put 1 each: L_H = 6 (12 at 1 m per step), and V = 100 − 6 = 94.
    let mut sc = scene();
    sc.agents[AgentId::Helper.index()].speed = 3.0;
    let s0 = state(&sc);
    let ps: Vec<Particle> = (0..4).map(|_| particle(GoalClass::Plate, DISHWASHER, Rel::Inside)).collect();
    let refs: Vec<&Particle> = ps.iter().collect();
    let inp = HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] };
    let c = candidates(&HelpConfig::default(), &PlannerConfig::helper(), &inp);
    let best = &c[0];
    assert_eq!(best.edge, HelpEdge::Place(Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside }));
    assert_eq!((best.l_h, best.value), (6.0, 94.0));
}

fn with_goal(preds: &[(GoalClass, FurnId, Rel, u8)]) -> Particle {
    let preds = preds.iter().map(|&(obj, container, rel, count)| GoalPred { rel, obj, container, count }).collect();
    Particle { goal: Goal { preds }, plan: Prediction::default(), rejected_by: None, weight: 1.0 }
}

/// The belief's whole goal keeps a predicate with the largest count that a share tau of
/// the particles ask for (worked by hand over 4 particles).
#[test]
fn the_whole_goal_keeps_what_a_share_tau_of_the_particles_agree_on() {
    use nopa::nopa::consensus::consensus_goal;
    let pl = |n| (GoalClass::Plate, DISHWASHER, Rel::Inside, n);
    let fork = (GoalClass::Cutleryfork, TABLE, Rel::On, 1);
    let apple = (GoalClass::Apple, FRIDGE, Rel::Inside, 1);
    let ps = [with_goal(&[pl(2), fork]), with_goal(&[pl(1)]), with_goal(&[pl(2)]), with_goal(&[apple])];
    let refs: Vec<&Particle> = ps.iter().collect();
    let g = |tau| consensus_goal(&refs, tau).preds.iter().map(|p| (p.obj, p.container, p.rel, p.count)).collect::<Vec<_>>();
    // tau = 0.5: 2 of 4 must agree. Plates in the dishwasher: asked 2, 1, 2 → two ask for
    // at least 2. The fork and the apple have one particle each.
    assert_eq!(g(0.5), vec![pl(2)]);
    // tau = 0.75: 3 of 4 → the plate predicate with the count all three reach, 1.
    assert_eq!(g(0.75), vec![pl(1)]);
    // tau = 1: nothing all four share.
    assert_eq!(g(1.0), vec![]);
    // tau = 0.25: one particle suffices, each with its largest count.
    let mut all = g(0.25);
    all.sort();
    let mut want = vec![pl(2), fork, apple];
    want.sort();
    assert_eq!(all, want);
    assert!(consensus_goal(&[], 0.5).preds.is_empty(), "no particle, no goal");
    // A predicate asked for with count 0 (already-satisfied parts of a goal file) is no
    // part of the whole goal, however many particles carry it.
    let zero = [with_goal(&[pl(0)]), with_goal(&[pl(0)])];
    let zrefs: Vec<&Particle> = zero.iter().collect();
    assert!(consensus_goal(&zrefs, 0.5).preds.is_empty(), "a count of 0 asks for nothing");
}

/// With weights, the whole goal and p(e) are shares of the belief's mass, not of the
/// particle count (worked by hand): one particle of weight 0.6 wants 2 plates in the
/// dishwasher, three of weight 0.4 / 3 each want 1 plate there or an apple on the table.
#[test]
fn the_whole_goal_and_p_of_an_edge_follow_the_weights() {
    use nopa::nopa::consensus::consensus_goal;
    let pl = |n| (GoalClass::Plate, DISHWASHER, Rel::Inside, n);
    let apple = (GoalClass::Apple, TABLE, Rel::On, 1);
    let weighed = |preds: &[(GoalClass, FurnId, Rel, u8)], w: f64| Particle { weight: w, ..with_goal(preds) };
    let third = 0.4 / 3.0;
    let ps = [weighed(&[pl(2)], 0.6), weighed(&[pl(1)], third), weighed(&[apple], third), weighed(&[apple], third)];
    let refs: Vec<&Particle> = ps.iter().collect();
    let g = |tau| consensus_goal(&refs, tau).preds.iter().map(|p| (p.obj, p.container, p.rel, p.count)).collect::<Vec<_>>();
    // tau 0.5: the one heavy particle alone is 0.6 of the belief, and asks for 2 plates;
    // by count it would be 1 of 4 and out. The apple has 0.27.
    assert_eq!(g(0.5), vec![pl(2)]);
    // tau 0.7: the plate predicate reaches 0.6 + 0.13 = 0.73 only at a count of 1.
    assert_eq!(g(0.7), vec![pl(1)]);
    assert_eq!(g(0.8), vec![]);
    // p(e) of the plate in the dishwasher: 0.6 + 0.133 = 0.733 (by count it would be 0.5);
    // the apple on the table: 0.267.
    let sc = scene();
    let s0 = state(&sc);
    let cfg = HelpConfig::default();
    let c = candidates(&cfg, &PlannerConfig::helper(), &HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] });
    let p_of = |e: Edge| c.iter().find(|x| x.edge == HelpEdge::Place(e)).map(|x| x.p);
    let plate = p_of(Edge { obj: PLATE, furniture: DISHWASHER, rel: Rel::Inside }).expect("the plate edge is a candidate");
    assert!((plate - (0.6 + third)).abs() < 1e-12, "{plate}");
    let apple = p_of(Edge { obj: APPLE, furniture: TABLE, rel: Rel::On }).expect("the apple edge is a candidate");
    assert!((apple - 2.0 * third).abs() < 1e-12, "{apple}");
}

/// Empowerment's candidates once came only from the main agent's predicted plans, which
/// never place what the helper holds; with both hands full it waited for ever (success 0.49
/// on the test set). Now it frees a hand within a few steps.
#[test]
fn empowerment_with_both_hands_full_does_not_wait_for_ever() {
    use nopa::agents::baselines::Empowerment;
    use nopa::agents::{Observation, Policy};
    let sc = scene();
    let s0 = state(&sc);
    let mut st = at(&sc, s0.clone(), AgentId::Helper, TABLE);
    st.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    st.objects[FORK.index()] = Placement::Held(AgentId::Helper, Hand::Left);
    let mut helper = Empowerment::new(&s0, 7);
    let mut own = None;
    let main = Some((Action::Noop, Ok(Effect::Nothing)));
    let mut freed = None;
    for t in 0..20 {
        let a = helper.act(&Observation { scene: &sc, state: &st, me: AgentId::Helper, own_last: own, other_last: main });
        let [_, out] = step_mut(&sc, &mut st, [Action::Noop, a]);
        own = Some((a, out));
        if st.free_hand(AgentId::Helper).is_some() {
            freed = Some(t);
            break;
        }
    }
    assert!(freed.is_some(), "the helper still holds both objects after 20 steps");
}

/// The GPN's input is what the main agent alone changed: an object the helper moved is
/// seen where it started, until the main agent takes it (or puts what it was handed).
#[test]
fn the_main_view_hides_the_helpers_own_moves_until_the_main_agent_takes_over() {
    use nopa::nopa::main_view::MainView;
    let sc = scene();
    let s0 = state(&sc);
    let mut st = s0.clone();
    st.objects[PLATE.index()] = Placement::In(DISHWASHER); // the helper put it there
    st.objects[FORK.index()] = Placement::On(SOFA); // the main agent put it there
    let mut v = MainView::default();
    let grabbed = |o| Some((Action::Grab { obj: o }, Ok(Effect::Grabbed)));
    v.observe(grabbed(PLATE), grabbed(FORK));
    let seen = v.view(&s0, &st);
    assert_eq!(seen.objects[PLATE.index()], Placement::On(TABLE), "the helper's move is not evidence");
    assert_eq!(seen.objects[FORK.index()], Placement::On(SOFA), "the main agent's is");
    // A failed grab by the main agent changes nothing; its put of the plate makes it its own.
    v.observe(None, Some((Action::Grab { obj: PLATE }, Err(Failure::HeldBy { holder: AgentId::Helper }))));
    assert_eq!(v.view(&s0, &st).objects[PLATE.index()], Placement::On(TABLE));
    v.observe(None, Some((Action::Putin { obj: PLATE, furniture: DISHWASHER }, Ok(Effect::Put))));
    assert_eq!(v.view(&s0, &st).objects[PLATE.index()], Placement::In(DISHWASHER));
    // What the helper may put back is everything it ever grabbed, the main agent's take
    // or not; once each, in order, and not what only the main agent or a failed grab touched.
    assert_eq!(v.grabbed(), [PLATE]);
    v.observe(Some((Action::Grab { obj: FORK }, Err(Failure::HeldBy { holder: AgentId::Main }))), None);
    v.observe(grabbed(PLATE), None);
    v.observe(grabbed(APPLE), None);
    assert_eq!(v.grabbed(), [PLATE, APPLE]);
}

/// A handover's walk to the main agent counts both agents closing in (the main agent comes
/// for the object too): its steps are the gap over the sum of their speeds, rounded, at
/// least 1; then one step to give.
#[test]
fn a_handover_walk_counts_both_agents_closing_in() {
    use nopa::nopa::offer::offer_plan;
    use nopa::planner::sim::walk_distance;
    let sc = scene();
    let mut st = state(&sc);
    // The main agent at the far end of the living room, the helper in the kitchen.
    st.agents[AgentId::Main.index()] = AgentState { pos: Vec2::new(9.5, 0.5), room: LIVING, near: None };
    st.agents[AgentId::Helper.index()] = AgentState { pos: Vec2::new(0.5, 3.5), room: KITCHEN, near: None };
    st.objects[PLATE.index()] = Placement::Held(AgentId::Helper, Hand::Right);
    let (first, steps, _, meet) = offer_plan(&sc, &st, AgentId::Helper, PLATE, &PlannerConfig::helper()).expect("a handover plan");
    assert_eq!(first, Action::Walktowards { target: Target::Agent(AgentId::Main) });
    let gap = walk_distance(&sc, &st, AgentId::Helper, Target::Agent(AgentId::Main));
    let both = sc.agents[0].speed + sc.agents[1].speed;
    assert!(gap > 2.0 * both, "a gap of several steps: {gap} m");
    assert_eq!(meet, (gap / both).round().max(1.0));
    assert_eq!(steps, meet + 1.0, "the walk, then the give");
    assert!(meet < (gap / sc.agents[1].speed).round(), "fewer steps than the helper walking alone");
}

/// An offer (the handover) is valued by Eq. 1 like any edge, with p below 1 here so every
/// term counts: V = w_r·min(L_M − L_H, cap)·p − w_c·L_back·(1 − p) − w_m·(1 − p)·D, where
/// L_H is the helper's handover plus the main agent's walk on from the meeting point and
/// its put (the mean over the particles needing an apple), and D = 2 (the original's).
#[test]
fn an_offer_is_valued_by_eq_1_with_the_main_agents_walk_on() {
    use nopa::nopa::offer::offer_plan;
    use nopa::planner::sim::walk_distance;
    let sc = scene();
    let s0 = state(&sc);
    let cfg = HelpConfig::default();
    let pc = PlannerConfig::helper();
    // 3 of 4 particles need an apple, each in another place; the fourth only a plate.
    let mut ps: Vec<Particle> = [DISHWASHER, SOFA, TABLE]
        .into_iter()
        .map(|f| particle(GoalClass::Apple, f, if f == DISHWASHER { Rel::Inside } else { Rel::On }))
        .collect();
    ps.push(particle(GoalClass::Plate, DISHWASHER, Rel::Inside));
    let refs: Vec<&Particle> = ps.iter().collect();
    let c = candidates(&cfg, &pc, &HelpInput { scene: &sc, s0: &s0, st: &s0, me: AgentId::Helper, particles: &refs, moved: &[] });
    let offer = c.iter().find(|x| x.edge == HelpEdge::Offer(APPLE)).expect("an offer of the apple");
    assert_eq!((offer.p, offer.disturbance, offer.l_m), (0.75, 2.0, 100.0), "3 of 4 need it; never predicted: L_max");
    let (_, handover, back, meet) = offer_plan(&sc, &s0, AgentId::Helper, APPLE, &pc).expect("a handover plan");
    assert!(back > 0.0 && meet >= 1.0);
    // The main agent's walk on, per needing particle: its walk to the place (whole steps,
    // at least 1) and the put; the mean, plus the walk to meet the helper.
    let on = |f: FurnId| (walk_distance(&sc, &s0, AgentId::Main, Target::Furniture(f)) / sc.agents[0].speed).round().max(1.0) + 1.0;
    let rest = (on(DISHWASHER) + on(SOFA) + on(TABLE)) / 3.0 + meet;
    assert!((offer.l_h - (handover + rest)).abs() < 1e-9, "L_H {} = {handover} + {rest}", offer.l_h);
    let v = cfg.w_r * (offer.l_m - offer.l_h).min(cfg.benefit_cap) * 0.75 - cfg.w_c * back * 0.25 - cfg.w_m * 0.25 * 2.0;
    assert!((offer.value - v).abs() < 1e-9, "V {} by Eq. 1: {v}", offer.value);
}

/// The belief panel's "chosen" is the scored edge the helper's action works on: a put of x
/// into f names x going to f, whether the whole-goal plan or Alg. 3's choice made it.
/// Played with NOPA and the planner as the main agent on the page's a0/setup_table/1.
#[test]
fn the_panel_names_the_edge_each_put_of_the_helper_works_on() {
    use nopa::agents::HelperKind;
    use nopa::rollout::{MainKind, Rollout, RolloutConfig};
    let ep = nopa::task::Episode::canonical(0, nopa::task::TaskType::SetupTable, 1).unwrap();
    let mut ro = Rollout::new(&ep, MainKind::Planner, RolloutConfig { helper: HelperKind::Nopa, seed: 1, ..Default::default() }).unwrap();
    let mut named = 0;
    while !ro.finished() {
        let rec = ro.step().expect("a step");
        let (Action::Putin { obj, furniture } | Action::Putback { obj, furniture }) = rec.actions[1] else { continue };
        let chosen = ro.belief().expect("NOPA has a belief").chosen;
        if let Some(c) = chosen {
            let HelpEdge::Place(e) = c.edge else { panic!("step {}: a put, but the panel names {:?}", rec.step, c.edge) };
            assert_eq!((e.obj, e.furniture), (obj, furniture), "step {}: the panel names another edge than the put's", rec.step);
            named += 1;
        }
    }
    assert!(named >= 2, "the helper's puts were named ({named})");
}
