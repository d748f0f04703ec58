//! Benchmark pieces that run natively and in wasm (the clock is passed in: `Instant`
//! natively, `performance.now()` in the browser).

use crate::agents::HelperKind;
use crate::eval::testset;
use crate::planner::{plan, PlannerConfig, Problem};
use crate::rollout::{Clock, MainKind, Rollout, RolloutConfig};
use crate::task::Episode;
use crate::world::{AgentId, State};
use rand::SeedableRng;
use serde::Serialize;

#[derive(Debug, Default, Serialize)]
pub struct PlannerSamples {
    /// Microseconds per main-agent planner call (100 simulations), one per state.
    pub main_us: Vec<f64>,
    /// Microseconds per helper planner call (50 simulations).
    pub helper_us: Vec<f64>,
}

/// Calls per timed sample: browsers coarsen `performance.now()` (to 100 µs in pages
/// that are not cross-origin isolated), so each sample averages a few calls.
const REPS: usize = 8;

/// The states the main agent meets in an episode played alone (seed 0), before each step.
fn states_alone(ep: &Episode) -> Result<Vec<State>, String> {
    let mut r = Rollout::new(ep, MainKind::Planner, RolloutConfig::default()).map_err(|e| e.to_string())?;
    let mut out = vec![r.state().clone()];
    while r.step().is_ok() {
        out.push(r.state().clone());
    }
    out.pop();
    Ok(out)
}

/// Times the planner on every 5th state the main agent meets in the first `episodes`
/// test episodes played alone.
pub fn planner_samples(episodes: usize, now_us: Clock) -> Result<PlannerSamples, String> {
    let set = testset::load()?;
    let mut cases: Vec<(usize, State)> = Vec::new();
    for (i, (_, ep)) in set.iter().take(episodes).enumerate() {
        cases.extend(states_alone(ep)?.into_iter().step_by(5).map(|s| (i, s)));
    }
    let mut out = PlannerSamples::default();
    for (main, cfg) in [(true, PlannerConfig::main()), (false, PlannerConfig::helper())] {
        let mut rng = rand_pcg::Pcg32::seed_from_u64(9);
        for (i, s) in &cases {
            let ep = &set[*i].1;
            let p = Problem { scene: &ep.scene, goal: &ep.goal, agent: AgentId::Main, exclude: &[] };
            let t = now_us();
            for _ in 0..REPS {
                std::hint::black_box(plan(&p, s, &cfg, &mut rng));
            }
            let us = (now_us() - t) / REPS as f64;
            if main {
                out.main_us.push(us);
            } else {
                out.helper_us.push(us);
            }
        }
    }
    Ok(out)
}

/// Microseconds per GPN forward pass plus K-goal sampling, over every 3rd state the
/// main agent meets in the first `episodes` test episodes.
pub fn gpn_samples(episodes: usize, k: usize, now_us: Clock) -> Result<Vec<f64>, String> {
    let model = crate::gpn::shipped(false).map_err(|e| format!("the shipped GPN weights do not load: {e}"))?;
    let set = testset::load()?;
    let mut rng = rand_pcg::Pcg32::seed_from_u64(3);
    let mut out = Vec::new();
    for (_, ep) in set.iter().take(episodes) {
        for s in states_alone(ep)?.iter().step_by(3) {
            let t0 = now_us();
            for _ in 0..REPS {
                std::hint::black_box(crate::gpn::propose(&model, &ep.scene, &ep.init, s, &[], k, &mut rng));
            }
            out.push((now_us() - t0) / REPS as f64);
        }
    }
    Ok(out)
}

/// Microseconds per NOPA helper decision (GoalInf update + HelpPlanner), one sample
/// per step after the warm-up of the first `episodes` test episodes (seed = index).
pub fn nopa_samples(episodes: usize, now_us: Clock) -> Result<Vec<f64>, String> {
    let set = testset::load()?;
    let mut out = Vec::new();
    for (i, (_, ep)) in set.iter().take(episodes).enumerate() {
        let cfg = RolloutConfig { helper: HelperKind::Nopa, seed: i as u64, ..Default::default() };
        let mut r = Rollout::new(ep, MainKind::Planner, cfg).map_err(|e| e.to_string())?.with_clock(now_us);
        while let Ok(rec) = r.step() {
            if rec.step > crate::task::WARMUP {
                out.extend(r.helper_us());
            }
        }
    }
    Ok(out)
}
