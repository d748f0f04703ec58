//! The metrics of paper §V-A and the original evaluation (docs/original.md §7), each on
//! numbers worked by hand: speedup = L_alone / L_helped − 1 per episode, L_alone = the mean
//! length of the successful alone runs, L_helped = the mean length of all helped runs (a
//! failure counting 250), then the mean ± standard error over episodes with numpy's std
//! (ddof 0) over √N.

use crate::common;

use nopa::agents::{HelperKind, HelperOptions};
use nopa::eval::evaluate::{summarise_runs, Cell, RawRuns, RunStats};
use nopa::eval::metrics::{alone_length, mean_se, speedup};
use nopa::eval::testset::{Split, TestEntry};
use nopa::task::TaskType;

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() < 1e-12
}

#[track_caller]
fn assert_close(got: f64, want: f64, what: &str) {
    assert!(close(got, want), "{what}: got {got}, want {want}");
}

#[track_caller]
fn assert_speedup(got: Option<f64>, want: f64, what: &str) {
    let got = got.unwrap_or_else(|| panic!("{what}: no speedup"));
    assert_close(got, want, what);
}

#[test]
fn speedup_is_l_alone_over_l_helped_minus_one() {
    // Alone 50 steps, helped 25: twice as fast, speedup 50/25 − 1 = 1.
    assert_speedup(speedup(&[(50, true)], &[(25, true)]), 1.0, "50 alone, 25 helped");
    // A helper that slows the main agent down: 30/60 − 1 = −0.5.
    assert_speedup(speedup(&[(30, true)], &[(60, true)]), -0.5, "30 alone, 60 helped");
    // No change: 0.
    assert_speedup(speedup(&[(40, true)], &[(40, true)]), 0.0, "40 alone, 40 helped");
}

#[test]
fn failed_alone_runs_are_left_out_of_l_alone() {
    // Alone: 40 and 60 succeed, one run fails (250): L_alone = (40 + 60) / 2 = 50, not 350/3.
    let alone = [(40, true), (250, false), (60, true)];
    assert_eq!(alone_length(&alone), Some(50.0));
    assert_speedup(speedup(&alone, &[(25, true)]), 1.0, "50 / 25 − 1");
}

#[test]
fn an_episode_the_main_agent_never_finishes_alone_has_no_speedup() {
    let alone = [(250, false), (250, false), (250, false)];
    assert_eq!(alone_length(&alone), None);
    assert_eq!(speedup(&alone, &[(30, true), (40, true), (50, true)]), None);
}

#[test]
fn a_failed_helped_run_counts_as_250_steps() {
    // Helped: 50 steps, and a failure at the 250-step limit: L_helped = (50 + 250) / 2 = 150.
    // Alone 100: speedup 100/150 − 1 = −1/3.
    assert_speedup(speedup(&[(100, true)], &[(50, true), (250, false)]), -1.0 / 3.0, "100 / 150 − 1");
    // Every helped run failing: 100/250 − 1 = −0.6.
    assert_speedup(speedup(&[(100, true)], &[(250, false), (250, false)]), -0.6, "100 / 250 − 1");
}

#[test]
fn runs_are_averaged_into_lengths_before_the_ratio() {
    // Two runs each (docs/original.md §7: L_A = mean over the successful alone seeds,
    // L_B = mean over the helper seeds, SP_ep = L_A/L_B − 1).
    // Alone: 60 and 40 → L_alone = 50. Helped: 20 and 30 → L_helped = 25.
    // SP = 50/25 − 1 = 1.0. (Averaging per-run ratios instead would give
    // ((60/20 − 1) + (40/30 − 1)) / 2 = (2 + 1/3) / 2 = 7/6.)
    let sp = speedup(&[(60, true), (40, true)], &[(20, true), (30, true)]);
    assert_speedup(sp, 1.0, "(60+40)/2 over (20+30)/2, minus 1");
}

#[test]
fn mean_and_standard_error_use_numpys_std_with_ddof_0() {
    // x = 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squared deviations 9+1+1+1+0+0+4+16 = 32,
    // np.std(x) = √(32/8) = 2 (ddof 0; ddof 1 would be √(32/7) ≈ 2.138),
    // SE = std / √N = 2 / √8 = 1/√2 ≈ 0.7071.
    let s = mean_se(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
    assert_eq!(s.n, 8);
    assert_close(s.mean, 5.0, "mean");
    assert_close(s.se, std::f64::consts::FRAC_1_SQRT_2, "SE = 2 / √8");
    // Two values 1 and 0: mean 0.5, std 0.5, SE = 0.5 / √2 ≈ 0.3536.
    let s = mean_se(&[1.0, 0.0]);
    assert_close(s.mean, 0.5, "mean of 1, 0");
    assert_close(s.se, 0.5 / 2f64.sqrt(), "SE of 1, 0");
    // One value: no spread.
    let s = mean_se(&[0.3]);
    assert_eq!((s.mean, s.se, s.n), (0.3, 0.0, 1));
}

fn run(length: u32, success: bool, unnecessary: u32, undone: u32) -> RunStats {
    RunStats { length, success, unnecessary, undone, helper_actions: 0, f1: Vec::new() }
}

/// Three episodes × two runs, alone and with HP_GT:
///
/// | episode | alone      | L_alone | HP_GT          | L_helped | speedup        |
/// |---------|------------|---------|----------------|----------|----------------|
/// | 0       | 60, 40     | 50      | 20, 30         | 25       | 50/25 − 1 = 1  |
/// | 1       | 150, fail  | 150     | 50, fail (250) | 150      | 150/150 − 1 = 0|
/// | 2       | fail, fail | —       | 100, fail      | 175      | none           |
fn hand_built_runs() -> RawRuns {
    let alone = [[run(60, true, 0, 0), run(40, true, 0, 0)], [run(150, true, 0, 0), run(250, false, 0, 0)], [
        run(250, false, 0, 0),
        run(250, false, 0, 0),
    ]];
    let helped = [[run(20, true, 1, 0), run(30, true, 0, 1)], [run(50, true, 2, 0), run(250, false, 0, 0)], [
        run(100, true, 0, 1),
        run(250, false, 3, 1),
    ]];
    let tasks = [TaskType::SetupTable, TaskType::SetupTable, TaskType::PutFridge];
    let entries = (0..3).map(|i| TestEntry { id: i, apartment: 3, task: tasks[i as usize], seed: 10_000 + i as u64, hash: String::new() }).collect();
    let mut cells = Vec::new();
    for (helper, table) in [(HelperKind::None, &alone), (HelperKind::HpGt, &helped)] {
        for (episode, runs) in table.iter().enumerate() {
            for (r, stats) in runs.iter().enumerate() {
                cells.push(Cell { helper, episode, run: r as u32, stats: stats.clone() });
            }
        }
    }
    RawRuns {
        set: Split::Test,
        entries,
        helpers: vec![HelperKind::None, HelperKind::HpGt],
        runs: 2,
        main: nopa::rollout::MainKind::Planner,
        helper_speed: 1.0,
        options: HelperOptions::default(),
        shard: None,
        cells,
        seconds: 0.0,
    }
}

#[test]
fn the_evaluation_table_of_a_hand_built_set_of_runs() {
    let res = summarise_runs(&hand_built_runs()).unwrap();
    let per = &res.per_episode["hp_gt"];
    assert_eq!(per.len(), 3);
    assert_speedup(per[0], 1.0, "episode 0: 50/25 − 1");
    assert_speedup(per[1], 0.0, "episode 1: 150/150 − 1 (the failed helped run counts 250)");
    assert_eq!(per[2], None, "episode 2: the main agent never succeeded alone");
    let m = &res.methods["hp_gt"].all;
    // Speedups over the 2 episodes that have one: 1 and 0 → mean 0.5, SE = 0.5 / √2.
    assert_eq!(m.episodes, 2);
    assert_close(m.speedup_mean, 0.5, "mean speedup");
    assert_close(m.speedup_se, 0.5 / 2f64.sqrt(), "SE: np.std([1, 0]) = 0.5 over √2");
    // Per run, over all 6 helped runs: 4 successes; lengths 20+30+50+250+100+250 = 700;
    // unnecessary changes 1+0+2+0+0+3 = 6; undone 0+1+0+0+1+1 = 3.
    assert_close(m.success_rate, 4.0 / 6.0, "success rate");
    assert_close(m.mean_length, 700.0 / 6.0, "mean length");
    assert_close(m.unnecessary, 1.0, "unnecessary changes per run");
    assert_close(m.undone, 0.5, "undone per run");
    // The main agent "helping" itself: episode 1 is 150 / ((150 + 250) / 2) − 1 = −0.25,
    // because a failed run counts 250 on the helped side and is left out on the alone side.
    let own = &res.per_episode["none"];
    assert_speedup(own[0], 0.0, "alone vs alone, episode 0");
    assert_speedup(own[1], -0.25, "alone vs alone, episode 1");
    assert_eq!(own[2], None);
    // Per task: set table holds episodes 0 and 1, stock fridge only episode 2 (no speedup).
    let st = &res.methods["hp_gt"].per_task[TaskType::SetupTable.name()];
    assert_eq!(st.episodes, 2);
    assert_close(st.speedup_mean, 0.5, "set table mean");
    let fr = &res.methods["hp_gt"].per_task[TaskType::PutFridge.name()];
    assert_eq!(fr.episodes, 0);
    assert_close(fr.success_rate, 0.5, "stock fridge success rate: 1 of 2 runs");
    assert_close(fr.mean_length, 175.0, "stock fridge mean length: (100 + 250) / 2");
}

/// Fig. 4b's F1 curve: per bin of t / L_alone (20 bins), the mean over runs of each run's
/// F1 at its latest report in or before the bin (its first report before that); runs
/// without a belief give no curve. Worked by hand on episode 0 (L_alone = 50, bin = 2.5
/// steps): run A reports 0.2 at t = 1 (bin 0), 0.6 at t = 10 (bin 4), 1.0 at t = 20 (bin
/// 8); run B 0.5 at t = 5 (bin 2). Bins 0–3: (0.2 + 0.5)/2, 4–7: (0.6 + 0.5)/2, 8–19:
/// (1 + 0.5)/2.
#[test]
fn the_f1_curve_of_hand_built_reports() {
    let base = summarise_runs(&hand_built_runs()).unwrap();
    assert!(base.f1_curves.is_empty(), "no run reported an F1: no curve ({:?})", base.f1_curves);
    let mut raw = hand_built_runs();
    for c in raw.cells.iter_mut().filter(|c| c.helper == HelperKind::HpGt && c.episode == 0) {
        c.stats.f1 = if c.run == 0 { vec![(1, 0.2), (10, 0.6), (20, 1.0)] } else { vec![(5, 0.5)] };
    }
    let res = summarise_runs(&raw).unwrap();
    let curve = &res.f1_curves["hp_gt"];
    assert_eq!(curve.len(), 20);
    for (b, &f) in curve.iter().enumerate() {
        let want = if b < 4 { 0.35 } else if b < 8 { 0.55 } else { 0.75 };
        assert_close(f, want, &format!("bin {b}"));
    }
    // The report's row: the mean over the 20 bins, (4·0.35 + 4·0.55 + 12·0.75) / 20 = 0.63,
    // then bins 2, 6, 10, 14, 18 (t = 0.1, 0.3, …, 0.9).
    let md = nopa::eval::evaluate::markdown(&res);
    assert!(md.contains("\n| hp_gt | 0.630 | 0.350 | 0.550 | 0.750 | 0.750 | 0.750 |\n"), "{md}");
}

/// The paired table's verdicts, NOPA − method over the same episodes (2 SE): by hand over
/// 3 episodes, each run alone in 100 steps. NOPA takes 50 (speedup 1); HP_GT 100 (0):
/// +1 ± 0, "yes"; HP_RG 25 (3): −2 ± 0, "it beats NOPA"; HP_GPN 40, 60, 50 (1.5, 2/3, 1):
/// differences −0.5, 1/3, 0, mean −0.056 ± 0.198 (np.std over √3), "a tie".
#[test]
fn the_paired_table_says_who_beats_whom() {
    use nopa::eval::evaluate::markdown;
    use HelperKind::*;
    let raw = common::runs::one_run_each(&[(None, &[100; 3]), (Nopa, &[50; 3]), (HpGt, &[100; 3]), (HpRg, &[25; 3]), (HpGpn, &[40, 60, 50])]);
    let res = summarise_runs(&raw).unwrap();
    assert!(!res.paired_vs_nopa.contains_key("nopa"), "NOPA is not compared with itself");
    let gpn = &res.paired_vs_nopa["hp_gpn"];
    assert_close(gpn.mean, (-0.5 + 1.0 / 3.0 + 0.0) / 3.0, "HP_GPN: mean difference");
    let md = markdown(&res);
    let row = |k: &str| md.lines().find(|l| l.starts_with(&format!("| {k} | ")) && l.contains(" | 3 | ")).unwrap_or_else(|| panic!("no paired row for {k}:\n{md}")).to_string();
    assert!(row("hp_gt").ends_with("| yes |"), "{}", row("hp_gt"));
    assert!(row("hp_rg").ends_with("| no: it beats NOPA |"), "{}", row("hp_rg"));
    assert!(row("hp_gpn").ends_with("| no: a tie |"), "{}", row("hp_gpn"));
    assert!(row("hp_gt").starts_with("| hp_gt | +1.000 ± 0.000 |"), "{}", row("hp_gt"));
    // "Beats" is strictly beyond 2 SE: exactly 2 SE either way is a tie.
    let mut edge = res.clone();
    use nopa::eval::evaluate::Paired;
    edge.paired_vs_nopa = [("hp_gt", 0.2), ("hp_rg", -0.2), ("hp_gpn", 0.2000001)].into_iter().map(|(k, mean)| (k.to_string(), Paired { mean, se: 0.1, episodes: 3 })).collect();
    let md = markdown(&edge);
    let row = |k: &str| md.lines().find(|l| l.starts_with(&format!("| {k} | ")) && l.contains(" | 3 | ")).unwrap().to_string();
    assert!(row("hp_gt").ends_with("| no: a tie |"), "{}", row("hp_gt"));
    assert!(row("hp_rg").ends_with("| no: a tie |"), "{}", row("hp_rg"));
    assert!(row("hp_gpn").ends_with("| yes |"), "{}", row("hp_gpn"));
}
