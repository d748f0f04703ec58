//! The evaluation protocol: a validation set apart from the test apartments, paired
//! differences worked by hand, and shards that merge into exactly one run's tables.

use nopa::agents::HelperKind;
use nopa::eval::evaluate::{merge, paired, play, summarise_runs};
use nopa::eval::testset::{build_split, load_split, Split};
use nopa::eval::RunConfig;
use nopa::world::canonical;

#[test]
fn the_validation_set_never_uses_the_test_apartments_and_reproduces() {
    let v = load_split(Split::Validation).expect("data/validation_set.json regenerates with its hashes");
    assert_eq!(v.len(), 100);
    assert!(v.iter().all(|(t, _)| canonical::TRAIN.contains(&t.apartment) && !canonical::TEST.contains(&t.apartment)));
    let t = load_split(Split::Test).expect("test set");
    assert!(t.iter().all(|(e, _)| canonical::TEST.contains(&e.apartment)));
    let seeds: std::collections::BTreeSet<u64> = t.iter().map(|(e, _)| e.seed).collect();
    assert!(v.iter().all(|(e, _)| !seeds.contains(&e.seed) && e.seed >= 6_000), "no seed shared with the test set or GPN training (ids < 6,000)");
    // The same task shares as the test set (22/22/21/16/19).
    for task in nopa::task::TaskType::ALL {
        let n = |s: &[(nopa::eval::testset::TestEntry, nopa::task::Episode)]| s.iter().filter(|(e, _)| e.task == task).count();
        assert_eq!(n(&v), n(&t), "{task:?}");
    }
    let entries: Vec<_> = v.iter().map(|(e, _)| e.clone()).collect();
    assert_eq!(build_split(Split::Validation), entries, "the committed list is what build_split makes");
    let entries: Vec<_> = t.iter().map(|(e, _)| e.clone()).collect();
    assert_eq!(build_split(Split::Test), entries, "and the test list too");
}

#[test]
fn a_paired_difference_is_the_mean_and_numpy_se_of_per_episode_differences() {
    // Episodes 1 and 2 pair (differences 0.5 and 0.0); episode 3 has no speedup for A.
    let a = [Some(1.0), Some(0.5), None];
    let b = [Some(0.5), Some(0.5), Some(2.0)];
    let p = paired(&a, &b);
    assert_eq!(p.episodes, 2);
    assert!((p.mean - 0.25).abs() < 1e-12);
    // std with ddof 0 is 0.25; SE = 0.25 / √2.
    assert!((p.se - 0.25 / 2f64.sqrt()).abs() < 1e-12, "{}", p.se);
}

#[test]
fn two_shards_merged_give_the_tables_of_one_run() {
    let set = load_split(Split::Validation).unwrap();
    let set = &set[..4];
    let helpers = [HelperKind::HpGt, HelperKind::HpRg];
    let cfg = RunConfig::default();
    let whole = play(Split::Validation, set, &helpers, 2, &cfg, None, &|| ()).unwrap();
    let a = play(Split::Validation, set, &helpers, 2, &cfg, Some((1, 2)), &|| ()).unwrap();
    let b = play(Split::Validation, set, &helpers, 2, &cfg, Some((2, 2)), &|| ()).unwrap();
    assert_eq!(a.cells.len() + b.cells.len(), whole.cells.len());
    assert!(!a.cells.is_empty() && !b.cells.is_empty());
    assert!(summarise_runs(&a).is_err(), "a shard alone is not the tables");
    let merged = merge(&[b.clone(), a.clone()]).unwrap();
    assert_eq!(merged.cells, whole.cells);
    let strip = |r: &nopa::eval::evaluate::Results| {
        let mut v = serde_json::to_value(r).unwrap();
        v["seconds"] = serde_json::json!(0);
        v
    };
    assert_eq!(strip(&summarise_runs(&merged).unwrap()), strip(&summarise_runs(&whole).unwrap()));
    // The wall time is the parts' sum.
    let (mut a2, mut b2) = (a.clone(), b.clone());
    (a2.seconds, b2.seconds) = (2.5, 4.0);
    assert_eq!(merge(&[a2, b2]).unwrap().seconds, 6.5);
    // A shard is i/n with 1 ≤ i ≤ n.
    for bad in [(0, 2), (3, 2), (1, 0)] {
        let e = play(Split::Validation, set, &helpers, 1, &cfg, Some(bad), &|| ()).unwrap_err();
        assert_eq!(e, format!("--shard {}/{}: use i/n with 1 ≤ i ≤ n", bad.0, bad.1));
    }
    // A shard missing, or one given twice, is an error that says so.
    assert!(merge(&[a.clone()]).unwrap_err().contains("missing"));
    assert!(merge(&[a.clone(), a.clone(), b.clone()]).unwrap_err().contains("two parts"));
    let other = play(Split::Validation, set, &helpers, 1, &cfg, Some((2, 2)), &|| ()).unwrap();
    assert!(merge(&[a, other]).unwrap_err().contains("another set"));
}

/// The evaluation checks each helper's setup before playing (so a bad option or speed is
/// one clear error, not 300 failed runs), and the splits are named as `--set` reads them.
#[test]
fn a_helper_that_cannot_be_set_up_is_refused_before_the_runs() {
    use nopa::eval::check_helper;
    let apt = canonical::canonical(3).unwrap();
    let ep = nopa::task::Episode::sample(&apt, Some(3), nopa::task::TaskType::SetupTable, 1).unwrap();
    assert!(check_helper(&ep, HelperKind::Nopa, &RunConfig::default()).is_ok());
    let slow = RunConfig { helper_speed: 0.0, ..Default::default() };
    let e = check_helper(&ep, HelperKind::Nopa, &slow).expect_err("a helper that cannot walk");
    assert!(e.to_string().contains("speed"), "{e}");
    let mut bad = RunConfig::default();
    bad.options.k = Some(0);
    assert!(check_helper(&ep, HelperKind::Nopa, &bad).is_err(), "k = 0 is out of range");
    assert_eq!((Split::Test.name(), Split::Validation.name()), ("test", "validation"));
}

/// `owah eval --k 5` over several helpers: each gets only the options it takes (HP_GT has
/// no particles, so `k` is not its option and must not reach it, or its runs could not start).
#[test]
fn options_reach_only_the_helpers_that_take_them() {
    let set = load_split(Split::Validation).unwrap();
    let set = &set[..1];
    let mut cfg = RunConfig::default();
    cfg.options.k = Some(5);
    let raw = play(Split::Validation, set, &[HelperKind::HpGt], 1, &cfg, None, &|| ()).expect("k is simply not HP_GT's option");
    assert_eq!(raw.cells.len(), 2, "alone and HP_GT");
}

/// `owah eval --main KIND`: the alone runs and the helped runs are played by the same
/// main agent, and runs.json, results.json and results.md say which one.
#[test]
fn the_evaluation_plays_and_names_its_main_agent() {
    use nopa::rollout::MainKind;
    let set = load_split(Split::Validation).unwrap();
    let set = &set[..3];
    let main = MainKind::parse("boltzmann:3").unwrap();
    let cfg = RunConfig { main, ..Default::default() };
    let raw = play(Split::Validation, set, &[HelperKind::HpGt], 1, &cfg, None, &|| ()).unwrap();
    assert_eq!(raw.main, main);
    for c in &raw.cells {
        let t = nopa::eval::run_episode(&set[c.episode].1, c.helper, c.run as u64, &cfg).unwrap();
        assert_eq!((c.stats.length, c.stats.success), (t.length, t.success), "{} episode {}: played by {main}", c.helper, c.episode);
    }
    let planner = play(Split::Validation, set, &[HelperKind::HpGt], 1, &RunConfig::default(), None, &|| ()).unwrap();
    let alone = |r: &nopa::eval::evaluate::RawRuns| r.cells.iter().filter(|c| c.helper == HelperKind::None).map(|c| c.stats.length).collect::<Vec<_>>();
    assert_ne!(alone(&raw), alone(&planner), "the alone runs are the noisy main's too");
    let res = summarise_runs(&raw).unwrap();
    assert_eq!(serde_json::to_value(&res).unwrap()["main"], "boltzmann:3");
    assert!(nopa::eval::evaluate::markdown(&res).starts_with("3 validation episodes × 1 runs, main agent boltzmann:3, "));
    // runs.json of before the main was recorded: the planner's.
    let mut old = serde_json::to_value(&planner).unwrap();
    old.as_object_mut().unwrap().remove("main");
    assert_eq!(serde_json::from_value::<nopa::eval::evaluate::RawRuns>(old).unwrap().main, MainKind::Planner);
    // Shards of two mains are not one evaluation.
    let a = play(Split::Validation, set, &[HelperKind::HpGt], 1, &cfg, Some((1, 2)), &|| ()).unwrap();
    let b = play(Split::Validation, set, &[HelperKind::HpGt], 1, &RunConfig::default(), Some((2, 2)), &|| ()).unwrap();
    assert!(merge(&[a, b]).unwrap_err().contains("main agent"));
}
