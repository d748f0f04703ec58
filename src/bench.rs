//! Measurements for `owah bench`: medians over repeated batches, never asserted in tests.

use crate::task::{Episode, TaskType};
use crate::world::random::random_action;
use crate::world::{canonical, step_mut, Action, AgentId, State};
use rand::SeedableRng;
use serde::Serialize;
use std::time::Instant;

#[derive(Debug, Serialize)]
pub struct Figure {
    pub name: &'static str,
    pub unit: &'static str,
    pub median: f64,
    pub p99: f64,
    pub samples: usize,
}

fn summarise(name: &'static str, unit: &'static str, mut v: Vec<f64>) -> Figure {
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |p: f64| v.get((v.len().saturating_sub(1) as f64 * p).round() as usize).copied().unwrap_or(f64::NAN);
    Figure { name, unit, median: q(0.5), p99: q(0.99), samples: v.len() }
}

/// Times `f` over `reps` batches of `batch` calls; per-call nanoseconds.
fn time_batches(reps: usize, batch: usize, mut f: impl FnMut(usize)) -> Vec<f64> {
    (0..reps)
        .map(|r| {
            let t = Instant::now();
            for i in 0..batch {
                f(r * batch + i);
            }
            t.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect()
}

/// Microseconds since the first call (a monotonic clock for the samplers).
pub fn now_us() -> f64 {
    static T0: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    T0.get_or_init(Instant::now).elapsed().as_nanos() as f64 / 1000.0
}

/// Planner latency per call (main: 100 simulations; helper: 50).
pub fn planner() -> Result<Vec<Figure>, String> {
    let p = crate::bench_common::planner_samples(30, now_us)?;
    let g = crate::bench_common::gpn_samples(10, 20, now_us)?;
    let mut v = vec![summarise("planner_main_100sims", "us", p.main_us), summarise("planner_helper_50sims", "us", p.helper_us)];
    v.push(summarise("gpn_propose_k20", "us", g));
    v.push(summarise("nopa_decision", "us", crate::bench_common::nopa_samples(10, now_us)?));
    Ok(v)
}

/// World figures: a joint step on recorded random play, the state hash, episode sampling.
pub fn world() -> Vec<Figure> {
    let apt = canonical::canonical(3).expect("canonical apartment 3");
    let ep = Episode::sample(&apt, Some(3), TaskType::SetupTable, 1).expect("episode");
    let sc = &ep.scene;
    // Record a random joint trajectory once, then replay it: the timing excludes choosing actions.
    let mut rng = rand_pcg::Pcg32::seed_from_u64(1);
    let mut s = ep.init.clone();
    let mut traj: Vec<(State, [Action; 2])> = Vec::new();
    for _ in 0..4096 {
        let a = [random_action(sc, &s, AgentId::Main, &mut rng), random_action(sc, &s, AgentId::Helper, &mut rng)];
        traj.push((s.clone(), a));
        let _ = step_mut(sc, &mut s, a);
    }
    let mut work = traj.iter().map(|(s, _)| s.clone()).collect::<Vec<_>>();
    let step_ns = time_batches(200, 1000, |i| {
        let k = i % traj.len();
        let _ = std::hint::black_box(step_mut(sc, &mut work[k], traj[k].1));
    });
    let hash_ns = time_batches(50, 200, |i| {
        std::hint::black_box(traj[i % traj.len()].0.hash());
    });
    let sample_us = time_batches(30, 20, |i| {
        std::hint::black_box(Episode::sample(&apt, Some(3), TaskType::ALL[i % 5], i as u64).ok());
    })
    .into_iter()
    .map(|ns| ns / 1000.0)
    .collect();
    let med_step = summarise("world_step", "ns", step_ns);
    let sps = 1e9 / med_step.median;
    vec![
        med_step,
        Figure { name: "world_steps_per_second", unit: "1/s", median: sps, p99: sps, samples: 1 },
        summarise("state_hash", "ns", hash_ns),
        summarise("episode_sample", "us", sample_us),
    ]
}
