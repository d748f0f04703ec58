//! GoalInf: the "contains" rule case by case, open / close and grabs rejecting particles, the
//! T_prop clock counted by hand, and survivors that explain the observed actions.

use crate::common;
use common::*;
use nopa::agents::HelperKind;
use nopa::eval::{run_episode, testset, RunConfig};
use nopa::nopa::contains::contains;
use nopa::gpn::N_COUNT;
use nopa::gpn::ProposalModel;
use nopa::nopa::{GoalInf, GoalInfConfig, Particle};
use nopa::planner::Prediction;
use nopa::task::{pred_index, Counts, Goal, GoalPred, Rel, N_PRED};
use nopa::world::*;

fn walk_f(f: FurnId) -> Action {
    Action::Walktowards { target: Target::Furniture(f) }
}
fn walk_o(o: ObjId) -> Action {
    Action::Walktowards { target: Target::Object(o) }
}

#[test]
fn contains_cases() {
    let sc = scene();
    let s = state(&sc);
    // A plan: walk to the apple (in the fridge), open the fridge, grab it, walk to the table, put it on.
    let plan = [walk_o(APPLE), Action::Open { furniture: FRIDGE }, Action::Grab { obj: APPLE }, walk_f(TABLE), Action::Putback { obj: APPLE, furniture: TABLE }];
    let states: Vec<&State> = std::iter::repeat_n(&s, plan.len()).collect();
    let c = |a: Action| contains(&sc, &s, &a, &plan, &states);
    assert!(c(walk_o(APPLE)), "same walk");
    assert!(c(walk_f(FRIDGE)), "walking to the fridge heads where the plan's walk to the apple ends");
    assert!(c(walk_f(TABLE)));
    assert!(!c(walk_f(SOFA)), "a walk the plan never makes");
    assert!(!c(walk_o(REMOTE)), "a walk to an object of another class, elsewhere");
    assert!(c(Action::Walktowards { target: Target::Room(LIVING) }), "walks to rooms carry no evidence");
    assert!(c(Action::Noop));
    assert!(c(Action::Open { furniture: FRIDGE }));
    assert!(!c(Action::Open { furniture: DISHWASHER }));
    assert!(!c(Action::Close { furniture: FRIDGE }));
    assert!(c(Action::Grab { obj: APPLE }));
    assert!(!c(Action::Grab { obj: PLATE }), "another class");
    assert!(c(Action::Putback { obj: APPLE, furniture: TABLE }));
    assert!(!c(Action::Putback { obj: APPLE, furniture: SOFA }), "another container");
    assert!(!c(Action::Putin { obj: APPLE, furniture: TABLE }), "another relation");
    assert!(!c(Action::Putback { obj: PLATE, furniture: TABLE }), "another class");
}

/// Over test episodes played by the main agent alone: whenever a round of particles
/// survives an observed put, every survivor's goal has that (class, container) predicate,
/// and every survivor's goal has a predicate for each goal class the main agent has
/// grabbed so far (docs/nopa.md: "a particle survives if its goal names every class the
/// main agent has grabbed"), with the grabbed classes read off the trajectory here, not
/// from GoalInf; rejected ones name the action.
#[test]
fn survivors_explain_the_observed_actions() {
    let model = nopa::gpn::shipped(false).unwrap();
    let set = testset::load().unwrap();
    let (mut checked_puts, mut rejections, mut checked_grabs) = (0, 0, 0);
    for (t, ep) in set.iter().step_by(9) {
        let traj = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() }).expect("runs");
        let mut gi = GoalInf::new(GoalInfConfig::default(), t.id as u64);
        let mut s = ep.init.clone();
        // Goal classes of the objects the main agent has grabbed, from its own actions.
        let mut grabbed: Vec<GoalClass> = Vec::new();
        for rec in &traj.steps {
            let next = step(&ep.scene, &s, rec.actions).0;
            if let (Action::Grab { obj }, Ok(Effect::Grabbed)) = (rec.actions[0], rec.outcomes[0]) {
                if let Some(g) = ep.scene.goal_class(obj) {
                    if !grabbed.contains(&g) {
                        grabbed.push(g);
                    }
                }
            }
            let round = gi.rounds;
            gi.observe(&model, &ep.scene, &ep.init, &s, &next, Some((rec.actions[0], rec.outcomes[0])));
            for p in gi.alive() {
                for g in &grabbed {
                    assert!(
                        p.goal.preds.iter().any(|pred| pred.obj == *g),
                        "survivor {:?} has no predicate for {g:?}, which the main agent grabbed",
                        p.goal
                    );
                }
            }
            checked_grabs += grabbed.len() * gi.alive().count();
            if gi.rounds == round {
                rejections += gi.particles.iter().filter(|p| p.rejected_by == Some(rec.actions[0])).count();
                if let (Action::Putback { obj, furniture } | Action::Putin { obj, furniture }, Ok(_)) = (rec.actions[0], rec.outcomes[0]) {
                    let class = ep.scene.goal_class(obj);
                    for p in gi.alive() {
                        assert!(p.goal.preds.iter().any(|g| Some(g.obj) == class && g.container == furniture), "survivor {:?} ignores the put", p.goal);
                    }
                    checked_puts += 1;
                }
            }
            s = next;
        }
    }
    assert!(checked_puts > 5 && rejections > 20 && checked_grabs > 20, "puts checked {checked_puts}, rejections {rejections}, grabbed classes checked {checked_grabs}");
}

/// A proposal model that always proposes "1 apple ON the kitchen table" (in the tiny
/// scene the only kitchentable is TABLE, and the apple starts in the fridge).
struct AppleOnTable;

impl ProposalModel for AppleOnTable {
    fn name(&self) -> &'static str {
        "apple-on-table"
    }
    fn probs(&self, _: &Counts) -> Vec<[f32; N_COUNT]> {
        let apple_table = pred_index(GoalClass::Apple, ContainerClass::Kitchentable);
        (0..N_PRED)
            .map(|i| {
                let mut p = [0f32; N_COUNT];
                p[usize::from(i == apple_table)] = 1.0;
                p
            })
            .collect()
    }
}

/// The proposal round after each of `n` observed main-agent `Noop`s (a noop is no
/// evidence and rejects no particle, so only the T_prop clock can bring a new round).
fn rounds_after_noops(cfg: GoalInfConfig, n: usize) -> Vec<u32> {
    let sc = scene();
    let s = state(&sc);
    let mut gi = GoalInf::new(cfg, 3);
    (0..n)
        .map(|_| {
            gi.observe(&AppleOnTable, &sc, &s, &s, &s, Some((Action::Noop, Ok(Effect::Nothing))));
            assert!(gi.alive().count() > 0, "the apple-on-table proposals are never empty");
            gi.rounds
        })
        .collect()
}

/// Reproposal "after T_prop steps" (paper Alg. 2; in the original code,
/// docs/original.md §6 step 3, filtering continues while steps_since < T_prop, and at
/// T_prop the particles are re-proposed), counted by hand for T_prop = 3:
///
/// | observe | what happens                                    | rounds |
/// |---------|-------------------------------------------------|--------|
/// | 1       | no particles yet: round 1 is proposed            | 1      |
/// | 2, 3, 4 | the 1st, 2nd, 3rd action checked against round 1 | 1      |
/// | 5       | T_prop = 3 steps have passed: round 2            | 2      |
/// | 6, 7, 8 | checked against round 2                          | 2      |
/// | 9       | round 3                                          | 3      |
#[test]
fn reproposal_comes_after_exactly_t_prop_checked_steps() {
    let cfg = GoalInfConfig { k: 2, t_prop: 3, ..GoalInfConfig::default() };
    assert_eq!(rounds_after_noops(cfg, 9), vec![1, 1, 1, 1, 2, 2, 2, 2, 3]);
}

/// The same count with the default T_prop = 15 (docs/nopa.md; the original's
/// `reset_steps` = 15): observe 1 proposes, observes 2–16 are the 15 checked steps,
/// observe 17 proposes round 2, observes 18–32 are checked, observe 33 proposes round 3.
#[test]
fn default_t_prop_is_15_steps() {
    let cfg = GoalInfConfig { k: 2, ..GoalInfConfig::default() };
    let mut want = vec![1u32; 16];
    want.extend([2u32; 16]);
    want.push(3);
    assert_eq!(rounds_after_noops(cfg, 33), want);
}

fn hand_particle(goal: Goal, actions: Vec<Action>, s: &State) -> Particle {
    let n = actions.len();
    Particle {
        goal,
        plan: Prediction { actions, subgoals: Vec::new(), states: vec![s.clone(); n], metres: vec![0.0; n] },
        rejected_by: None,
        weight: 1.0,
    }
}

/// contains.rs: an observed open / close is in a plan only if the plan opens / closes
/// that same furniture instance. Particles whose plan does not are rejected by GoalInf,
/// the others survive, and the round goes on (no reproposal while one survives).
#[test]
fn open_and_close_reject_particles_whose_plan_lacks_them() {
    let sc = scene();
    let s = state(&sc);
    let apple = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Apple, container: TABLE, count: 1 }] };
    let plate = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Plate, container: DISHWASHER, count: 1 }] };
    let fridge_plan = vec![walk_f(FRIDGE), Action::Open { furniture: FRIDGE }, Action::Grab { obj: APPLE }, Action::Close { furniture: FRIDGE }];
    let fridge_open_only = vec![walk_f(FRIDGE), Action::Open { furniture: FRIDGE }, Action::Grab { obj: APPLE }, walk_f(TABLE)];
    let dishwasher_plan = vec![walk_o(PLATE), Action::Grab { obj: PLATE }, walk_f(DISHWASHER), Action::Open { furniture: DISHWASHER }];
    let no_opening = vec![walk_o(PLATE), Action::Grab { obj: PLATE }, walk_f(SOFA), Action::Putback { obj: PLATE, furniture: SOFA }];
    let cfg = GoalInfConfig { k: 2, ..GoalInfConfig::default() };

    // The main agent opens the fridge.
    let open = Action::Open { furniture: FRIDGE };
    let mut opened = s.clone();
    opened.open[FRIDGE.index()] = true;
    let mut gi = GoalInf::new(cfg.clone(), 1);
    gi.particles = vec![
        hand_particle(apple.clone(), fridge_plan.clone(), &s),
        hand_particle(plate.clone(), dishwasher_plan.clone(), &s),
        hand_particle(plate.clone(), no_opening.clone(), &s),
    ];
    gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
    let rejected: Vec<Option<Action>> = gi.particles.iter().map(|p| p.rejected_by).collect();
    assert_eq!(rejected, vec![None, Some(open), Some(open)], "only the plan that opens the fridge survives");
    assert_eq!(gi.rounds, 0, "a particle survived: no new round");

    // Later it closes the fridge: a plan that only opens it does not contain the close.
    let close = Action::Close { furniture: FRIDGE };
    let mut gi = GoalInf::new(cfg, 1);
    gi.particles = vec![
        hand_particle(apple.clone(), fridge_plan, &opened),
        hand_particle(apple, fridge_open_only, &opened),
        hand_particle(plate, dishwasher_plan, &opened),
    ];
    gi.observe(&AppleOnTable, &sc, &s, &opened, &s, Some((close, Ok(Effect::Closed))));
    let rejected: Vec<Option<Action>> = gi.particles.iter().map(|p| p.rejected_by).collect();
    assert_eq!(rejected, vec![None, Some(close), Some(close)], "only the plan that closes the fridge survives");
    assert_eq!(gi.rounds, 0);
}

/// docs/nopa.md: "a particle survives if its goal names every class the main agent has
/// grabbed *and* its plan contains the action". Both particles' plans contain the grab of
/// the plate; only the one whose goal has a plate predicate survives.
#[test]
fn a_grab_rejects_particles_whose_goal_does_not_name_the_class() {
    let sc = scene();
    let s = at(&sc, state(&sc), AgentId::Main, TABLE);
    let plan = vec![Action::Grab { obj: PLATE }, walk_f(DISHWASHER), Action::Open { furniture: DISHWASHER }];
    let plate = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Plate, container: DISHWASHER, count: 1 }] };
    let fork = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Cutleryfork, container: DISHWASHER, count: 1 }] };
    let grab = Action::Grab { obj: PLATE };
    let mut held = s.clone();
    held.objects[PLATE.index()] = Placement::Held(AgentId::Main, Hand::Right);
    let mut gi = GoalInf::new(GoalInfConfig { k: 2, ..GoalInfConfig::default() }, 1);
    gi.particles = vec![hand_particle(plate, plan.clone(), &s), hand_particle(fork, plan, &s)];
    gi.observe(&AppleOnTable, &sc, &s, &s, &held, Some((grab, Ok(Effect::Grabbed))));
    let rejected: Vec<Option<Action>> = gi.particles.iter().map(|p| p.rejected_by).collect();
    assert_eq!(rejected, vec![None, Some(grab)], "the fork goal does not name the grabbed plate");
    assert_eq!(gi.rounds, 0);
}

/// The posterior (the belief panel's bars, a step row's `belief_top3`): per class-level
/// predicate and count, the share of live particles with that count; rejected particles
/// and counts of 0 are left out (worked by hand over 4 particles, 3 alive).
#[test]
fn the_posterior_is_the_share_of_live_particles_per_predicate_and_count() {
    let sc = scene();
    let part = |preds: &[(GoalClass, FurnId, Rel, u8)], rejected: bool| Particle {
        goal: Goal { preds: preds.iter().map(|&(obj, container, rel, count)| GoalPred { rel, obj, container, count }).collect() },
        plan: Prediction::default(),
        rejected_by: rejected.then_some(Action::Noop),
        weight: if rejected { 0.0 } else { 1.0 / 3.0 },
    };
    let plates = |n| (GoalClass::Plate, DISHWASHER, Rel::Inside, n);
    let fork = (GoalClass::Cutleryfork, TABLE, Rel::On, 1);
    let apple = (GoalClass::Apple, FRIDGE, Rel::Inside, 3);
    let mut gi = GoalInf::new(GoalInfConfig::default(), 0);
    gi.particles = vec![part(&[plates(2)], false), part(&[plates(2), fork], false), part(&[plates(1)], false), part(&[apple], true)];
    let post = gi.posterior(&sc);
    let plate_dw = pred_index(GoalClass::Plate, ContainerClass::Dishwasher);
    let fork_table = pred_index(GoalClass::Cutleryfork, ContainerClass::Kitchentable);
    // Best first: 2 plates in the dishwasher (2 of 3 live particles), then the two 1-of-3 rows.
    assert_eq!(post[0].0, plate_dw);
    assert_eq!(post[0].1, 2);
    assert!((post[0].2 - 2.0 / 3.0).abs() < 1e-12, "{post:?}");
    let mut rest: Vec<(usize, u8)> = post[1..].iter().map(|r| (r.0, r.1)).collect();
    rest.sort();
    let mut want = vec![(plate_dw, 1), (fork_table, 1)];
    want.sort();
    assert_eq!(rest, want, "the rejected particle's apples are not in it");
    assert!(post[1..].iter().all(|r| (r.2 - 1.0 / 3.0).abs() < 1e-12), "{post:?}");
    // No live particle: no posterior.
    for p in &mut gi.particles {
        p.rejected_by = Some(Action::Noop);
        p.weight = 0.0;
    }
    assert!(gi.posterior(&sc).is_empty());
}

/// The soft filter (ε > 0), worked by hand: the main agent opens the fridge; the apple
/// particle's plan contains it (likelihood 1), the plate particle's does not (ε = 0.2).
/// Weights 0.5 · 1 and 0.5 · 0.2, normalised: 1 / 1.2 and 0.2 / 1.2. Nobody is rejected,
/// no new round starts, and the missing particle's plan is predicted again from the
/// state after the open (a person who left the predicted plan replans).
#[test]
fn the_soft_filter_weighs_a_missed_action_by_epsilon_and_replans() {
    let sc = scene();
    let s = state(&sc);
    let apple = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Apple, container: TABLE, count: 1 }] };
    let plate = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Plate, container: DISHWASHER, count: 1 }] };
    let fridge_plan = vec![walk_f(FRIDGE), Action::Open { furniture: FRIDGE }, Action::Grab { obj: APPLE }];
    let dishwasher_plan = vec![walk_o(PLATE), Action::Grab { obj: PLATE }, walk_f(DISHWASHER)];
    let open = Action::Open { furniture: FRIDGE };
    let mut opened = s.clone();
    opened.open[FRIDGE.index()] = true;
    let cfg = GoalInfConfig { k: 2, epsilon: 0.2, ..GoalInfConfig::default() };
    let fresh = |cfg: &GoalInfConfig| {
        let mut gi = GoalInf::new(cfg.clone(), 1);
        gi.particles = vec![
            Particle { weight: 0.5, ..hand_particle(apple.clone(), fridge_plan.clone(), &s) },
            Particle { weight: 0.5, ..hand_particle(plate.clone(), dishwasher_plan.clone(), &s) },
        ];
        gi
    };
    let mut gi = fresh(&cfg);
    gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
    let w: Vec<f64> = gi.particles.iter().map(|p| p.weight).collect();
    assert!((w[0] - 1.0 / 1.2).abs() < 1e-12 && (w[1] - 0.2 / 1.2).abs() < 1e-12, "{w:?}");
    assert!(gi.particles.iter().all(|p| p.rejected_by.is_none() && p.alive()));
    assert_eq!(gi.rounds, 0, "no round: the round's clock has not run out");
    assert_eq!(gi.particles[1].goal, plate, "the plate goal is kept");
    let replanned = &gi.particles[1].plan;
    assert!(!replanned.states.is_empty() && replanned.states.iter().all(|st| st.open[FRIDGE.index()]), "planned again from the open fridge");
    // The posterior is the weights: 1 plate in the dishwasher at 0.2 / 1.2.
    let plate_dw = pred_index(GoalClass::Plate, ContainerClass::Dishwasher);
    let row = gi.posterior(&sc).into_iter().find(|r| r.0 == plate_dw).expect("the plate row");
    assert!((row.2 - 0.2 / 1.2).abs() < 1e-12, "{row:?}");

    // Ours_-InvPlan: the same filter with every likelihood equal: the weights stay even.
    let mut gi = fresh(&GoalInfConfig { inverse_planning: false, ..cfg.clone() });
    gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
    assert!(gi.particles.iter().all(|p| (p.weight - 0.5).abs() < 1e-12), "equal likelihoods change no weight");
    assert_eq!(gi.rounds, 0);

    // ε = 0 is hard rejection (the paper's Alg. 2): the plate particle dies.
    let mut gi = fresh(&GoalInfConfig { epsilon: 0.0, ..cfg });
    gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
    assert_eq!(gi.particles.iter().map(|p| p.rejected_by).collect::<Vec<_>>(), vec![None, Some(open)]);
    assert_eq!(gi.particles.iter().map(|p| p.weight).collect::<Vec<_>>(), vec![1.0, 0.0]);
}

/// Resampling when the effective sample size 1 / Σw² falls below K/2, by hand: K = 4,
/// one of four plans contains the open, ε = 0.1. Weights 1/1.3 and three of 0.1/1.3:
/// ESS = 1.69 / 1.03 = 1.64 < 2. Systematic resampling at u, u + ¼, u + ½, u + ¾ (u < ¼)
/// copies the apple particle (mass 0.77) 3 or 4 times; every weight is then ¼.
#[test]
fn the_soft_filter_resamples_below_half_the_effective_sample_size() {
    let sc = scene();
    let s = state(&sc);
    let apple = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Apple, container: TABLE, count: 1 }] };
    let plate = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Plate, container: DISHWASHER, count: 1 }] };
    let fridge_plan = vec![walk_f(FRIDGE), Action::Open { furniture: FRIDGE }];
    let dishwasher_plan = vec![walk_o(PLATE), Action::Grab { obj: PLATE }];
    let open = Action::Open { furniture: FRIDGE };
    let mut opened = s.clone();
    opened.open[FRIDGE.index()] = true;
    for seed in 0..8 {
        let mut gi = GoalInf::new(GoalInfConfig { k: 4, epsilon: 0.1, ..GoalInfConfig::default() }, seed);
        gi.particles = std::iter::once(hand_particle(apple.clone(), fridge_plan.clone(), &s))
            .chain((0..3).map(|_| hand_particle(plate.clone(), dishwasher_plan.clone(), &s)))
            .map(|p| Particle { weight: 0.25, ..p })
            .collect();
        gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
        assert_eq!(gi.particles.len(), 4);
        assert!(gi.particles.iter().all(|p| p.weight == 0.25), "seed {seed}");
        let apples = gi.particles.iter().filter(|p| p.goal == apple).count();
        assert!((3..=4).contains(&apples), "seed {seed}: {apples} copies of the apple particle");
    }
    // Two of four plans contain it: ESS = 1 / (2·(1/2.2)² + 2·(0.1/2.2)²) = 2.38 ≥ 2, no resampling.
    let mut gi = GoalInf::new(GoalInfConfig { k: 4, epsilon: 0.1, ..GoalInfConfig::default() }, 0);
    gi.particles = [&apple, &apple, &plate, &plate]
        .iter()
        .map(|g| Particle { weight: 0.25, ..hand_particle((*g).clone(), if **g == apple { fridge_plan.clone() } else { dishwasher_plan.clone() }, &s) })
        .collect();
    gi.observe(&AppleOnTable, &sc, &s, &s, &opened, Some((open, Ok(Effect::Opened))));
    let w: Vec<f64> = gi.particles.iter().map(|p| p.weight).collect();
    assert!((w[0] - 1.0 / 2.2).abs() < 1e-12 && (w[3] - 0.1 / 2.2).abs() < 1e-12, "{w:?}");
}

/// The soft filter's rounds: one every T_prop observed actions, each action counted as
/// evidence (unlike hard rejection, whose round-ending action checks nothing). T_prop = 3:
/// observe 1 proposes round 1; observes 2–4 are its three actions and the 4th starts
/// round 2; 5–7, round 3.
#[test]
fn the_soft_filter_starts_a_round_every_t_prop_actions() {
    let cfg = GoalInfConfig { k: 2, t_prop: 3, epsilon: 0.1, ..GoalInfConfig::default() };
    assert_eq!(rounds_after_noops(cfg, 7), vec![1, 1, 1, 2, 2, 2, 3]);
}

/// At a round, `refresh` is the fresh proposals' share: with 1 every particle is a fresh
/// GPN goal (here always the apple), with 0 the particles' goals are kept.
#[test]
fn a_round_gives_fresh_proposals_the_refresh_share() {
    let sc = scene();
    let s = state(&sc);
    let plate = Goal { preds: vec![GoalPred { rel: Rel::Inside, obj: GoalClass::Plate, container: DISHWASHER, count: 1 }] };
    let goals_after_round = |refresh: f64| {
        let mut gi = GoalInf::new(GoalInfConfig { k: 4, t_prop: 1, epsilon: 0.1, refresh, ..GoalInfConfig::default() }, 5);
        gi.particles = (0..4).map(|_| Particle { weight: 0.25, ..hand_particle(plate.clone(), vec![Action::Noop], &s) }).collect();
        gi.observe(&AppleOnTable, &sc, &s, &s, &s, Some((Action::Noop, Ok(Effect::Nothing))));
        assert_eq!(gi.rounds, 1);
        gi.particles.iter().filter(|p| p.goal == plate).count()
    };
    assert_eq!(goals_after_round(1.0), 0, "all fresh");
    assert_eq!(goals_after_round(0.0), 4, "all kept");
    // Half and half (a Noop is no evidence: the fresh ones weigh as much as the old):
    // systematic resampling of 4 from masses ½ and ½ gives exactly 2 of each.
    assert_eq!(goals_after_round(0.5), 2);
}

/// Proposes "1 apple ON the table" and "1 plate INSIDE the dishwasher", each with
/// probability ½ (so a proposal has the apple, the plate, or both).
struct AppleOrPlate;

impl ProposalModel for AppleOrPlate {
    fn name(&self) -> &'static str {
        "apple-or-plate"
    }
    fn probs(&self, _: &Counts) -> Vec<[f32; N_COUNT]> {
        let picks = [pred_index(GoalClass::Apple, ContainerClass::Kitchentable), pred_index(GoalClass::Plate, ContainerClass::Dishwasher)];
        (0..N_PRED)
            .map(|i| {
                let mut p = [0f32; N_COUNT];
                if picks.contains(&i) {
                    p[0] = 0.5;
                    p[1] = 0.5;
                } else {
                    p[0] = 1.0;
                }
                p
            })
            .collect()
    }
}

/// Fresh proposals are weighted by their likelihood of the round's actions: the main
/// agent walked to the fridge (where the apple is) and opened it. Scored against the plan
/// predicted for it at the round's start, a plate-only proposal (about a third of them)
/// misses both actions: with ε = 0.1 and refresh 1 it keeps a share of about
/// 0.01 / 0.67 of the belief, so of 20 particles drawn, expected 0.3 are plate-only, and
/// at most 2 in any seed.
#[test]
fn fresh_proposals_are_weighted_by_the_rounds_actions() {
    let sc = scene();
    let s = state(&sc);
    let walk = walk_f(FRIDGE);
    let there = at(&sc, s.clone(), AgentId::Main, FRIDGE);
    let open = Action::Open { furniture: FRIDGE };
    let mut opened = there.clone();
    opened.open[FRIDGE.index()] = true;
    let plate_only = |g: &Goal| g.preds.iter().all(|p| p.obj == GoalClass::Plate);
    let (mut proposed_plate_only, mut kept_plate_only) = (0, 0);
    for seed in 0..6 {
        let cfg = GoalInfConfig { k: 20, t_prop: 3, epsilon: 0.1, refresh: 1.0, ..GoalInfConfig::default() };
        let mut gi = GoalInf::new(cfg, seed);
        gi.observe(&AppleOrPlate, &sc, &s, &s, &s, None);
        proposed_plate_only += gi.particles.iter().filter(|p| plate_only(&p.goal)).count();
        gi.observe(&AppleOrPlate, &sc, &s, &s, &there, Some((walk, Ok(Effect::Arrived))));
        gi.observe(&AppleOrPlate, &sc, &s, &there, &opened, Some((open, Ok(Effect::Opened))));
        assert_eq!(gi.rounds, 1);
        gi.observe(&AppleOrPlate, &sc, &s, &opened, &opened, Some((Action::Noop, Ok(Effect::Nothing))));
        assert_eq!(gi.rounds, 2, "a round after T_prop = 3 actions");
        let n = gi.particles.iter().filter(|p| plate_only(&p.goal)).count();
        assert!(n <= 2, "seed {seed}: {n} plate-only particles after the walk and the open");
        kept_plate_only += n;
    }
    assert!(proposed_plate_only >= 20, "the model proposes plate-only goals ({proposed_plate_only} of 120)");
    assert!(kept_plate_only * 10 < proposed_plate_only, "{kept_plate_only} kept of {proposed_plate_only} proposed");
}
