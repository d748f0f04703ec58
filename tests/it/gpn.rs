//! The GPN: training lowers the loss, proposals respect grabbed classes and depend on
//! the observed changes, not the true goal, and the shipped weights give the golden forward pass (which the wasm
//! test checks too).

use crate::gpn_forward;

use nopa::gpn::data::load_dir;
use nopa::gpn::{covers, propose, Uniform};
use nopa::gpn::train::{train, TrainConfig};
use nopa::gpn::{Dims, Gpn};
use nopa::task::{Episode, Goal, GoalPred, Rel, TaskType};
use nopa::agents::HelperKind;
use nopa::eval::{run_episode, RunConfig};
use nopa::world::{canonical, step, AgentId, GoalClass, State};
use rand::SeedableRng;

#[test]
fn training_on_the_fixture_lowers_the_loss() {
    let recs = load_dir(std::path::Path::new("tests/fixtures/gpn_data"), None).unwrap();
    assert_eq!(recs.len(), 20);
    let cfg = TrainConfig { dims: Dims { d: 8, h: 8, hidden: 16 }, epochs: 8, batch: 32, lr: 3e-3, seed: 1, ..TrainConfig::default() };
    let (_, _, report) = train(&recs, &cfg, &|_, _, _| {}).unwrap();
    println!("loss {:?}", report.loss);
    assert!(report.loss.last().unwrap() < &(report.loss[0] * 0.8), "{:?}", report.loss);
}

#[test]
fn malformed_data_is_refused_with_the_file_and_line() {
    let dir = std::env::temp_dir().join(format!("nopa-bad-data-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("shard_00000.jsonl"), "{\"id\": 1}\n").unwrap();
    let e = load_dir(&dir, None).unwrap_err();
    assert!(e.contains("shard_00000.jsonl line 1"), "{e}");
    let e = load_dir(std::path::Path::new("/nonexistent/nopa"), None).unwrap_err();
    assert!(e.contains("/nonexistent/nopa"), "{e}");
}

fn two_episodes_differing_only_in_goal() -> (Episode, Episode) {
    let apt = canonical::canonical(3).unwrap();
    let a = Episode::sample(&apt, Some(3), TaskType::SetupTable, 4).unwrap();
    let mut spec = a.spec().clone();
    let c = spec.goal.preds[0].container;
    spec.goal = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: c, count: 1 }] };
    let b: Episode = Episode::try_from(spec).unwrap();
    (a, b)
}

/// The states of an episode played by the main agent alone (the planner, driven by the
/// episode's true goal), from s⁰ on.
fn played(ep: &Episode) -> Vec<State> {
    let traj = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() }).expect("runs");
    let mut states = vec![ep.init.clone()];
    for rec in &traj.steps {
        let next = step(&ep.scene, states.last().unwrap(), rec.actions).0;
        states.push(next);
    }
    states
}

/// q(g | s⁰, sᵗ) sees the observed changes only: the GPN reads the increases of the
/// predicate counts (docs/original.md §5) and instances come from where objects are, never
/// from the true goal. Two episodes with the same scene and start but different true goals
/// ("a plate ON the kitchen table" / "a plate ON the stove") are played by the main agent
/// itself; it heads for different plates, so where it stands differs, but until the first
/// object is moved or opened every object is where it started and each agent is in the
/// same room in both. At every such step the proposals must be the same.
#[test]
fn proposals_depend_on_the_observed_changes_not_on_the_true_goal() {
    let apt = canonical::canonical(3).unwrap();
    let base = Episode::sample(&apt, Some(3), TaskType::SetupTable, 4).unwrap();
    let with_goal = |container| {
        let mut spec = base.spec().clone();
        spec.goal = Goal { preds: vec![GoalPred { rel: Rel::On, obj: GoalClass::Plate, container, count: 1 }] };
        Episode::try_from(spec).unwrap()
    };
    let table = base.scene.apartment.furniture_named("kitchentable")[0];
    let stove = base.scene.apartment.furniture_named("stove")[0];
    let (a, b) = (with_goal(table), with_goal(stove));
    assert_eq!((&a.scene, &a.init), (&b.scene, &b.init));
    assert_ne!(a.goal, b.goal);
    let model = Gpn::load(include_bytes!("../../assets/gpn.safetensors")).unwrap();
    let run = |ep: &Episode, st: &State| {
        let mut rng = rand_pcg::Pcg32::seed_from_u64(8);
        propose(&model, &ep.scene, &ep.init, st, &[], 20, &mut rng)
    };
    let rooms = |s: &State| [s.agent(AgentId::Main).room, s.agent(AgentId::Helper).room];
    let same_changes = |x: &State, y: &State| x.objects == y.objects && x.open == y.open && rooms(x) == rooms(y);
    let (sa, sb) = (played(&a), played(&b));
    let (mut compared, mut apart) = (0, 0);
    for (t, (x, y)) in sa.iter().zip(&sb).enumerate().take_while(|(_, (x, y))| same_changes(x, y)) {
        let (pa, pb) = (run(&a, x), run(&b, y));
        assert!(!pa.is_empty());
        assert_eq!(pa, pb, "step {t}: the same observed changes, different proposals");
        compared += 1;
        if x.agent(AgentId::Main).pos != y.agent(AgentId::Main).pos {
            apart += 1;
        }
    }
    // The goals did drive the main agent apart before anything was moved.
    assert!(compared >= 3 && apart >= 2, "compared {compared} steps, {apart} with the main agent elsewhere");
}

#[test]
fn proposals_keep_every_grabbed_class() {
    let (a, _) = two_episodes_differing_only_in_goal();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(2);
    let grabbed = [GoalClass::Plate, GoalClass::Cutleryfork];
    let props = propose(&Uniform, &a.scene, &a.init, &a.init, &grabbed, 400, &mut rng);
    assert!(!props.is_empty());
    assert!(props.len() < 400, "uniform proposals without both classes are dropped");
    assert!(props.iter().all(|g| covers(g, &grabbed)));
}

#[test]
fn shipped_weights_give_the_golden_forward_pass() {
    let (got, want) = gpn_forward::run();
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-5, "{g} vs {w}");
    }
}

/// Regenerates tests/golden/gpn_forward.json after retraining: `cargo test --test it gpn:: -- --ignored`.
#[test]
#[ignore]
fn write_golden_forward() {
    let model = Gpn::load(include_bytes!("../../assets/gpn.safetensors")).unwrap();
    let p: Vec<f32> = model.probs(&gpn_forward::input()).unwrap().into_iter().flatten().collect();
    std::fs::write("tests/golden/gpn_forward.json", serde_json::to_string(&p).unwrap()).unwrap();
}

/// Truncated GPN-S weights once left the helper standing still without a word.
/// Every cut of either shipped file is an error at load, and a loaded model runs.
#[test]
fn truncated_weights_are_an_error_at_load() {
    for (name, bytes) in [("gpn", nopa::gpn::SHIPPED), ("gpn-s", nopa::gpn::SHIPPED_SMALL)] {
        assert!(Gpn::load(bytes).is_ok(), "{name}: the shipped file loads");
        for cut in [0, 8, bytes.len() / 4, bytes.len() / 2, bytes.len() - 1] {
            assert!(Gpn::load(&bytes[..cut]).is_err(), "{name} cut at {cut} of {} bytes loaded", bytes.len());
        }
    }
}

/// The GPN's training episodes (main agent alone, training apartments only, as in the
/// original: docs/original.md §5): even ids cycle through the canonical training apartments
/// 0, 1, 2, 4, 5 (never 3 or 6), odd ids use generated apartments seeded from
/// 1 000 000 + id / 2, and the task cycles through the five task types with the id.
#[test]
fn training_episodes_cycle_apartments_and_tasks_as_specified() {
    use nopa::eval::gpn_data::record_episode;
    let want = [
        (0, "canonical-0", TaskType::ALL[0]),
        (2, "canonical-1", TaskType::ALL[2]),
        (8, "canonical-5", TaskType::ALL[3]),
        (10, "canonical-0", TaskType::ALL[0]),
        (1, "generated-1000000", TaskType::ALL[1]),
        (7, "generated-1000003", TaskType::ALL[2]),
    ];
    let mut recorded = 0;
    for (id, apartment, task) in want {
        // None: no episode of that task fits the apartment (some generated ones lack a container).
        let Some(r) = record_episode(id).unwrap() else { continue };
        assert_eq!((r.id, r.apartment.as_str(), r.task), (id, apartment, task), "episode {id}");
        recorded += 1;
    }
    assert!(recorded >= 5, "only {recorded} of 6 recorded");
}

/// `owah gpn-eval`'s 20 time bins by hand: step t of an episode of `len` steps falls in bin
/// ⌊20·t/len⌋; a bin's value is the mean over its steps (none: no value); the table's is
/// the mean over the episodes that have the bin.
#[test]
fn gpn_eval_bins_steps_by_normalized_time_and_averages_them() {
    use nopa::eval::gpn_eval::{add_to, bin_means, bin_of, mean_over_episodes, BINS};
    use nopa::gpn::metrics::Prf;
    assert_eq!(BINS, 20);
    // 40 steps: two per bin; 10 steps: every other bin; step 39 of 40 is in the last bin.
    assert_eq!((bin_of(0, 40), bin_of(1, 40), bin_of(2, 40), bin_of(39, 40)), (0, 0, 1, 19));
    assert_eq!((bin_of(1, 10), bin_of(5, 10), bin_of(9, 10)), (2, 10, 18));
    let prf = |p, r, f| Prf { precision: p, recall: r, f1: f };
    let mut sums = vec![(Prf::default(), 0); BINS];
    add_to(&mut sums[3], prf(0.5, 1.0, 0.6));
    add_to(&mut sums[3], prf(1.0, 0.0, 0.2));
    add_to(&mut sums[4], prf(0.25, 0.75, 0.5));
    let m = bin_means(&sums);
    assert_eq!(m[3], Some(prf(0.75, 0.5, 0.4)));
    assert_eq!(m[4], Some(prf(0.25, 0.75, 0.5)));
    assert_eq!(m[0], None, "no step in bin 0");
    // Two episodes: bin 3 in both (mean), bin 4 in one only (its value), bin 0 in none (0).
    let mut other = vec![None; BINS];
    other[3] = Some(prf(0.25, 0.5, 0.2));
    let t = mean_over_episodes(&[m, other]);
    assert_eq!(t[3], prf(0.5, 0.5, 0.30000000000000004));
    assert_eq!(t[4], prf(0.25, 0.75, 0.5));
    assert_eq!(t[0], Prf::default());
}

/// The classes proposals must cover are those the main agent grabbed: each once, in order,
/// not from a failed grab or an object of no goal class.
#[test]
fn grabbed_classes_are_noted_once_from_the_main_agents_successful_grabs() {
    use nopa::gpn::note_grab;
    use nopa::world::{Action, Effect, Failure, ObjId};
    let ep = Episode::canonical(0, TaskType::SetupTable, 1).unwrap();
    let of = |c: GoalClass| ep.scene.object_ids().find(|&o| ep.scene.goal_class(o) == Some(c)).unwrap();
    let (plate, fork) = (of(GoalClass::Plate), of(GoalClass::Cutleryfork));
    let plain = ep.scene.object_ids().find(|&o| ep.scene.goal_class(o).is_none());
    let grab = |o: ObjId| Some((Action::Grab { obj: o }, Ok(Effect::Grabbed)));
    let mut g = Vec::new();
    note_grab(&mut g, &ep.scene, grab(plate));
    note_grab(&mut g, &ep.scene, grab(plate));
    note_grab(&mut g, &ep.scene, Some((Action::Grab { obj: fork }, Err(Failure::HandsFull))));
    note_grab(&mut g, &ep.scene, None);
    if let Some(o) = plain {
        note_grab(&mut g, &ep.scene, grab(o));
    }
    assert_eq!(g, [GoalClass::Plate]);
    note_grab(&mut g, &ep.scene, grab(fork));
    assert_eq!(g, [GoalClass::Plate, GoalClass::Cutleryfork]);
}

/// The helper's F1 over an episode (Fig. 4b): one entry per decision after the warm-up, at
/// the 0-based step it was made: 2, 3, …, length − 1 (the last step's decision counts).
#[test]
fn a_runs_f1_is_scored_from_the_first_decision_after_the_warm_up_to_the_last() {
    let set: Vec<_> = nopa::eval::testset::load().unwrap().into_iter().take(1).collect();
    let t = run_episode(&set[0].1, HelperKind::HpGpn, 0, &RunConfig::default()).unwrap();
    let at: Vec<u32> = t.f1.iter().map(|x| x.0).collect();
    let want: Vec<u32> = (nopa::task::WARMUP..t.length).collect();
    assert_eq!(at, want);
    assert!(t.f1.iter().all(|x| (0.0..=1.0).contains(&x.1)));
}

/// `owah gpn-eval`'s table: the mean F1 over the 20 bins, then every fourth bin at its
/// middle (t = 0.025, 0.225, …). F1 k/20 in bin k: mean (0 + 1 + … + 19)/400 = 0.475.
#[test]
fn the_gpn_eval_table_lists_the_mean_and_every_fourth_bin() {
    use nopa::eval::gpn_eval::{markdown, Table, BINS};
    use nopa::gpn::metrics::Prf;
    let bins: Vec<Prf> = (0..BINS).map(|k| Prf { precision: 0.0, recall: 0.0, f1: k as f64 / 20.0 }).collect();
    let t = Table { episodes: 3, k: 20, models: [("gpn".to_string(), bins)].into_iter().collect() };
    assert_eq!(
        markdown(&t),
        "F1 of 20 proposals over normalized time, 3 test episodes (main agent alone)\n\n\
         | model | mean F1 | t=0.025 | t=0.225 | t=0.425 | t=0.625 | t=0.825 |\n|---|---|---|---|---|---|---|\n\
         | gpn | 0.475 | 0.000 | 0.200 | 0.400 | 0.600 | 0.800 |\n"
    );
}

/// `owah gpn-eval` (paper Fig. 4b's measure) on one test episode played alone: a model that
/// always proposes the true goal's counts scores precision = recall = F1 = 1 in each of the
/// 20 time bins; one that proposes nothing (every count 0, so no goal) scores 0 in each.
#[test]
fn gpn_eval_scores_the_true_goal_one_and_no_goal_zero_in_every_bin() {
    use nopa::eval::gpn_eval::{f1_over_time, BINS};
    use nopa::gpn::N_COUNT;
    use nopa::gpn::ProposalModel;
    use nopa::task::Counts;
    struct Fixed(Counts);
    impl ProposalModel for Fixed {
        fn name(&self) -> &'static str {
            "fixed"
        }
        fn probs(&self, _: &Counts) -> Vec<[f32; N_COUNT]> {
            self.0.iter().map(|&c| std::array::from_fn(|i| if i == c as usize { 1.0 } else { 0.0 })).collect()
        }
    }
    let set: Vec<_> = nopa::eval::testset::load().unwrap().into_iter().take(1).collect();
    let ep = &set[0].1;
    let alone = run_episode(ep, HelperKind::None, 0, &RunConfig::default()).unwrap();
    assert!(alone.length as usize >= BINS, "every bin has a step ({} steps)", alone.length);
    let truth = ep.goal.counts(&ep.scene);
    let models: Vec<(String, Box<dyn ProposalModel + Sync>)> = vec![("nothing".into(), Box::new(Fixed([0; nopa::task::N_PRED]))), ("truth".into(), Box::new(Fixed(truth)))];
    let t = f1_over_time(&set, &models, 10, 1).unwrap();
    assert_eq!(t.episodes, 1);
    for (name, want) in [("truth", 1.0), ("nothing", 0.0)] {
        let bins = &t.models[name];
        assert_eq!(bins.len(), BINS);
        for (b, p) in bins.iter().enumerate() {
            assert_eq!((p.precision, p.recall, p.f1), (want, want, want), "{name}, bin {b}");
        }
    }
}
