//! The noisy main agents (docs/mains.md), stand-ins for people: what `--main KIND[:params]`
//! reads, and each kind's rule on canonical and hand-built episodes. Expectations come from
//! the rules (a cost counted here by hand from the floor plan, uniform frequencies, the
//! planner's own trajectory), not from the agents' code.

use nopa::agents::noisy_main::open_subgoals;
use nopa::agents::{BoltzmannMain, HelperKind, Observation, Policy};
use nopa::eval::{run_episode, trajectory_hash, RunConfig};
use nopa::planner::{subgoals, Subgoal};
use nopa::rollout::{MainKind, Rollout, RolloutConfig};
use nopa::task::{Episode, TaskType, MAX_STEPS};
use nopa::world::{AgentId, Hand, ObjId, Placement, State};

fn kind(s: &str) -> MainKind {
    MainKind::parse(s).unwrap_or_else(|e| panic!("{e}"))
}

/// Ten canonical episodes: every task in a training and a test apartment.
fn episodes() -> Vec<Episode> {
    [0, 3].iter().flat_map(|&a| TaskType::ALL.iter().map(move |&t| Episode::canonical(a, t, 1).expect("episode"))).collect()
}

fn alone(ep: &Episode, main: MainKind, seed: u64) -> nopa::eval::Trajectory {
    run_episode(ep, HelperKind::None, seed, &RunConfig { main, record: true, ..Default::default() }).expect("runs")
}

#[test]
fn the_parser_reads_every_kind_and_display_writes_what_it_reads() {
    assert_eq!(kind("planner"), MainKind::Planner);
    assert_eq!(kind("external"), MainKind::External);
    assert_eq!(kind("boltzmann:0.5"), MainKind::Boltzmann { temperature: 0.5 });
    assert_eq!(kind(" distracted : 0.25 "), MainKind::Distracted { rate: 0.25 });
    assert_eq!(kind("distracted:0"), MainKind::Distracted { rate: 0.0 });
    assert_eq!(kind("human:3,0.05"), MainKind::Human { temperature: 3.0, rate: 0.05 });
    // Without parameters, the documented defaults.
    assert_eq!(kind("boltzmann"), MainKind::Boltzmann { temperature: MainKind::BOLTZMANN_T });
    assert_eq!(kind("distracted"), MainKind::Distracted { rate: MainKind::DISTRACTED_P });
    assert_eq!(kind("human"), MainKind::Human { temperature: MainKind::HUMAN_T, rate: MainKind::HUMAN_P });
    for s in ["planner", "external", "boltzmann:2", "boltzmann:0.1", "distracted:0.15", "distracted:0", "human:1.5,0.05", "boltzmann:1e-7"] {
        let k = kind(s);
        assert_eq!(kind(&k.to_string()), k, "{s} → {k} reads back");
    }
    assert_eq!(MainKind::Boltzmann { temperature: 2.0 }.to_string(), "boltzmann:2");
    assert_eq!(MainKind::Human { temperature: 2.0, rate: 0.1 }.to_string(), "human:2,0.1");
    // In JSON a main agent is that same string; a results file without one is the planner's.
    assert_eq!(serde_json::to_string(&kind("human:2,0.1")).unwrap(), "\"human:2,0.1\"");
    assert_eq!(serde_json::from_str::<MainKind>("\"distracted:0.2\"").unwrap(), MainKind::Distracted { rate: 0.2 });
    assert!(serde_json::from_str::<MainKind>("\"distracted:2\"").unwrap_err().to_string().contains("rate 2 must be in [0, 1)"));
    let old: RunConfig = serde_json::from_str(r#"{"helper_speed": 1.0, "record": false}"#).unwrap();
    assert_eq!(old.main, MainKind::Planner);
}

#[test]
fn the_parser_names_what_is_wrong() {
    let err = |s: &str| MainKind::parse(s).expect_err(s);
    assert_eq!(err("robot"), "main agent 'robot': unknown kind 'robot': use planner, external, boltzmann[:T], distracted[:p] or human[:T,p]");
    assert_eq!(err("boltzmann:hot"), "main agent 'boltzmann:hot': temperature 'hot' is not a number");
    assert_eq!(err("boltzmann:"), "main agent 'boltzmann:': temperature '' is not a number");
    for t in ["0", "-1", "inf", "NaN"] {
        assert_eq!(err(&format!("boltzmann:{t}")), format!("main agent 'boltzmann:{t}': temperature {t} must be a finite number > 0 (world steps)"));
    }
    for p in ["1", "1.5", "-0.1", "NaN"] {
        assert_eq!(err(&format!("distracted:{p}")), format!("main agent 'distracted:{p}': rate {p} must be in [0, 1) (lapses per step)"));
    }
    assert_eq!(err("human:2,1"), "main agent 'human:2,1': rate 1 must be in [0, 1) (lapses per step)");
    assert_eq!(err("human:0,0.1"), "main agent 'human:0,0.1': temperature 0 must be a finite number > 0 (world steps)");
    assert!(err("human:2").contains("human takes two parameters"));
    assert!(err("boltzmann:1,2").contains("boltzmann takes one parameter"));
    assert!(err("distracted:0.1,0.2").contains("distracted takes one parameter"));
    assert_eq!(err("planner:3"), "main agent 'planner:3': planner takes no parameters");
    // Nothing on the command line chooses an external main's actions.
    let e = run_episode(&episodes()[0], HelperKind::None, 0, &RunConfig { main: MainKind::External, ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("main agent 'external' needs its actions chosen one at a time"), "{e}");
}

/// The steps of a subgoal's script by the rule of docs/mains.md, counted here from the
/// floor plan, for an object lying somewhere (as at an episode's start): walk to it
/// (metres at the speed, rounded up, at least 1; none if already there), open its
/// container if closed, grab.
fn fetch_cost_by_rule(ep: &Episode, st: &State, o: ObjId) -> u32 {
    let apt = &ep.scene.apartment;
    let speed = ep.scene.agents[AgentId::Main.index()].speed;
    // As the world's walk, arriving within 1e-9 m of the point.
    let steps = |d: f64| ((d / speed - 1e-9).ceil() as u32).max(1);
    let fu = |f: nopa::world::FurnId| &apt.furniture()[f.index()];
    let me = st.agent(AgentId::Main);
    let g = st.objects[o.index()].furniture().expect("lying somewhere");
    let mut c = 0;
    if me.near != Some(g) {
        c += steps(apt.nav().distance(me.pos, me.room, apt.stand(g), fu(g).room));
    }
    if matches!(st.objects[o.index()], Placement::In(_)) && fu(g).openable && !st.is_open(g) {
        c += 1;
    }
    c + 1
}

/// The subgoal a fresh Boltzmann main picks at `st` (its first decision).
fn first_choice(ep: &Episode, st: &State, temperature: f64, seed: u64) -> Subgoal {
    let mut b = BoltzmannMain::new(ep.goal.clone(), temperature, seed);
    let o = Observation { scene: &ep.scene, state: st, me: AgentId::Main, own_last: None, other_last: None };
    b.act(&o);
    b.current().expect("a subgoal is open at the start")
}

#[test]
fn at_a_very_low_temperature_the_boltzmann_main_takes_the_cheapest_subgoal() {
    for ep in episodes() {
        let st = &ep.init;
        let mut open = Vec::new();
        subgoals(&ep.scene, st, &ep.goal, AgentId::Main, &[], &mut open);
        let cost = |sg: &Subgoal| fetch_cost_by_rule(&ep, st, sg.obj());
        let best = open.iter().map(cost).min().unwrap();
        // Costs are whole steps: at T = 0.001 the next cheapest weighs e^-1000 = 0.
        for seed in 0..5 {
            let sg = first_choice(&ep, st, 1e-3, seed);
            assert_eq!(cost(&sg), best, "{:?} {}: chose {sg:?} of cost {}, the cheapest costs {best}", ep.spec().task, ep.spec().seed, cost(&sg));
        }
    }
    // By hand: holding a plate at the goal table, putting it down (1 step) beats fetching
    // anything else (a walk and a grab at least).
    let ep = Episode::canonical(0, TaskType::SetupTable, 1).unwrap();
    let p = ep.goal.preds[0];
    let mut st = ep.init.clone();
    let plate = ep.objects_of(p.obj)[0];
    st.objects[plate.index()] = Placement::Held(AgentId::Main, Hand::Right);
    let apt = &ep.scene.apartment;
    let a = &mut st.agents[AgentId::Main.index()];
    (a.pos, a.room, a.near) = (apt.stand(p.container), apt.furniture()[p.container.index()].room, Some(p.container));
    for seed in 0..5 {
        assert_eq!(first_choice(&ep, &st, 1e-3, seed), Subgoal::Put { obj: plate, furniture: p.container, rel: p.rel });
    }
}

#[test]
fn at_a_very_high_temperature_every_open_subgoal_is_about_as_likely() {
    let ep = Episode::canonical(0, TaskType::SetupTable, 1).unwrap();
    let mut open = Vec::new();
    subgoals(&ep.scene, &ep.init, &ep.goal, AgentId::Main, &[], &mut open);
    let n = open.len();
    assert!(n >= 4, "{n} open subgoals");
    let draws = 2000;
    let mut count = vec![0usize; n];
    for seed in 0..draws {
        let sg = first_choice(&ep, &ep.init, 1e9, seed as u64);
        count[open.iter().position(|o| *o == sg).expect("an open subgoal")] += 1;
    }
    // Each within 4 binomial SDs of draws / n.
    let p = 1.0 / n as f64;
    let sd = (draws as f64 * p * (1.0 - p)).sqrt();
    for (sg, &c) in open.iter().zip(&count) {
        assert!((c as f64 - draws as f64 * p).abs() < 4.0 * sd, "{sg:?}: {c} of {draws}, expected {:.0} ± {:.0}: {count:?}", draws as f64 * p, 4.0 * sd);
    }
}

#[test]
fn the_boltzmann_main_keeps_its_subgoal_until_its_script_is_done_or_impossible() {
    let mut switches = 0;
    for ep in episodes().iter().take(6) {
        for helper in [HelperKind::None, HelperKind::HpGt] {
            // A high temperature: were it to choose again each step, it would dither.
            let mut r = Rollout::new(ep, kind("boltzmann:50"), RolloutConfig { helper, seed: 3, ..Default::default() }).unwrap();
            // The subgoal under way and whether its object was in hand when it was chosen.
            let mut under_way: Option<(Subgoal, bool)> = None;
            let mut open = Vec::new();
            while !r.finished() {
                let before = r.state().clone();
                open_subgoals(&ep.scene, &before, &ep.goal, AgentId::Main, &mut open);
                r.step().unwrap();
                let now = r.main_subgoal();
                let held = |sg: &Subgoal| before.objects[sg.obj().index()].holder() == Some(AgentId::Main);
                if let Some((a, was_held)) = under_way.filter(|(a, _)| now != Some(*a)) {
                    // Done: fetched (now in hand) or delivered (no longer open); or impossible.
                    let fetched = !was_held && held(&a);
                    assert!(fetched || !open.contains(&a), "step {}: left {a:?} for {now:?} with its script unfinished", r.state().step);
                    switches += 1;
                }
                if now != under_way.map(|u| u.0) {
                    under_way = now.map(|sg| (sg, held(&sg)));
                }
            }
            assert!(r.success(), "{helper}");
        }
    }
    assert!(switches > 40, "{switches} scripts finished");
}

#[test]
fn every_noisy_main_finishes_canonical_episodes_alone_and_helped() {
    for k in ["boltzmann", "boltzmann:0.5", "boltzmann:8", "distracted", "distracted:0.3", "human"] {
        for (i, ep) in episodes().iter().enumerate() {
            let t = alone(ep, kind(k), i as u64);
            assert!(t.success && t.length <= MAX_STEPS, "{k} alone, {:?} {}: {} steps", ep.spec().task, ep.spec().apartment_id.unwrap(), t.length);
        }
        let ep = &episodes()[0];
        let t = run_episode(ep, HelperKind::HpGt, 1, &RunConfig { main: kind(k), ..Default::default() }).unwrap();
        assert!(t.success, "{k} with HP_GT");
    }
}

#[test]
fn a_distracted_main_at_rate_zero_plays_the_planners_trajectory() {
    for (i, ep) in episodes().iter().enumerate().take(5) {
        for helper in [HelperKind::None, HelperKind::HpGt] {
            let play = |main| run_episode(ep, helper, i as u64, &RunConfig { main, record: true, ..Default::default() }).unwrap();
            let (planner, distracted) = (play(MainKind::Planner), play(kind("distracted:0")));
            assert_eq!(trajectory_hash(&distracted), trajectory_hash(&planner), "{helper} on {:?}", ep.spec().task);
            assert_eq!(distracted.main_planner_calls, planner.main_planner_calls);
        }
    }
}

#[test]
fn a_distracted_main_is_slower_alone_than_the_planner() {
    let eps = episodes();
    let mean = |main: MainKind| eps.iter().enumerate().map(|(i, ep)| alone(ep, main, i as u64).length as f64).sum::<f64>() / eps.len() as f64;
    let (planner, distracted) = (mean(MainKind::Planner), mean(kind("distracted:0.2")));
    assert!(distracted > planner * 1.05, "distracted {distracted:.1} steps, planner {planner:.1}");
    // Every kind of lapse happens.
    let mut lapses = nopa::agents::Lapses::default();
    for (i, ep) in eps.iter().enumerate() {
        let mut r = Rollout::new(ep, kind("distracted:0.2"), RolloutConfig { seed: i as u64, ..Default::default() }).unwrap();
        r.run();
        let l = r.main_lapses().unwrap();
        (lapses.pauses, lapses.detours, lapses.changes_of_mind) = (lapses.pauses + l.pauses, lapses.detours + l.detours, lapses.changes_of_mind + l.changes_of_mind);
    }
    assert!(lapses.pauses > 0 && lapses.detours > 0 && lapses.changes_of_mind > 0, "{lapses:?}");
}
