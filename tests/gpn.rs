//! The GPN: training lowers the loss, proposals respect grabbed classes and never see
//! the true goal, and the shipped weights give the golden forward pass (which the wasm
//! test checks too).
#![cfg(not(target_arch = "wasm32"))]

#[path = "golden/gpn_forward.rs"]
mod gpn_forward;

use nopa::gpn::data::load_dir;
use nopa::gpn::propose::{covers, propose, Uniform};
use nopa::gpn::train::{train, TrainConfig};
use nopa::gpn::{Dims, Gpn};
use nopa::task::{Episode, Goal, GoalPred, Rel, TaskType};
use nopa::world::{canonical, GoalClass};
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

#[test]
fn proposals_do_not_depend_on_the_true_goal() {
    // `propose` takes no episode and no goal: the same scene and states give the same
    // proposals whatever the goal is.
    let (a, b) = two_episodes_differing_only_in_goal();
    assert_ne!(a.goal, b.goal);
    let model = Gpn::load(include_bytes!("../assets/gpn.safetensors")).unwrap();
    let run = |ep: &Episode| {
        let mut rng = rand_pcg::Pcg32::seed_from_u64(8);
        propose(&model, &ep.scene, &ep.init, &ep.init, &[], 20, &mut rng)
    };
    assert_eq!(run(&a), run(&b));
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

/// Regenerates tests/golden/gpn_forward.json after retraining: `cargo test --test gpn -- --ignored`.
#[test]
#[ignore]
fn write_golden_forward() {
    let model = Gpn::load(include_bytes!("../assets/gpn.safetensors")).unwrap();
    let p: Vec<f32> = model.probs(&gpn_forward::input()).unwrap().into_iter().flatten().collect();
    std::fs::write("tests/golden/gpn_forward.json", serde_json::to_string(&p).unwrap()).unwrap();
}
