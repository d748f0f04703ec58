//! Benchmark pieces that run natively and in wasm (the clock is passed in: `Instant`
//! natively, `performance.now()` in the browser).

use crate::agents::HelperKind;
use crate::eval::{run_episode, testset, RunConfig};
use crate::planner::{plan, PlannerConfig, Problem};
use crate::world::{step, AgentId, State};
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

/// Times the planner on every 5th state the main agent meets in the first `episodes`
/// test episodes played alone. `now_us` is a monotonic clock in microseconds.
pub fn planner_samples(episodes: usize, now_us: &dyn Fn() -> f64) -> PlannerSamples {
    let Ok(set) = testset::load() else { return PlannerSamples::default() };
    let mut cases: Vec<(usize, State)> = Vec::new();
    for (i, (_, ep)) in set.iter().take(episodes).enumerate() {
        let t = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() });
        let mut s = ep.init.clone();
        for (k, rec) in t.steps.iter().enumerate() {
            if k % 5 == 0 {
                cases.push((i, s.clone()));
            }
            s = step(&ep.scene, &s, rec.actions).0;
        }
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
    out
}

/// Microseconds per GPN forward pass plus K-goal sampling, over the states the main
/// agent meets in the first `episodes` test episodes.
pub fn gpn_samples(episodes: usize, k: usize, now_us: &dyn Fn() -> f64) -> Vec<f64> {
    let Ok(model) = crate::gpn::shipped(false) else { return Vec::new() };
    let Ok(set) = testset::load() else { return Vec::new() };
    let mut rng = rand_pcg::Pcg32::seed_from_u64(3);
    let mut out = Vec::new();
    for (_, ep) in set.iter().take(episodes) {
        let t = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() });
        let mut s = ep.init.clone();
        for (i, rec) in t.steps.iter().enumerate() {
            if i % 3 == 0 {
                let t0 = now_us();
                for _ in 0..REPS {
                    std::hint::black_box(crate::gpn::propose(&model, &ep.scene, &ep.init, &s, &[], k, &mut rng));
                }
                out.push((now_us() - t0) / REPS as f64);
            }
            s = step(&ep.scene, &s, rec.actions).0;
        }
    }
    out
}

/// Microseconds per NOPA helper decision (GoalInf update + HelpPlanner), one sample
/// per step of the first `episodes` test episodes played with the main planner agent.
pub fn nopa_samples(episodes: usize, now_us: &dyn Fn() -> f64) -> Vec<f64> {
    use crate::agents::{make_helper, Observation, OracleGoal, PlannerAgent, Policy};
    let Ok(set) = testset::load() else { return Vec::new() };
    let mut out = Vec::new();
    for (i, (_, ep)) in set.iter().take(episodes).enumerate() {
        let sc = &ep.scene;
        let mut s = ep.init.clone();
        let mut main = PlannerAgent::main(ep.goal.clone(), i as u64);
        let mut help = make_helper(HelperKind::Nopa, sc, &ep.init, &OracleGoal(crate::task::Goal::default()), i as u64);
        let mut last = [None, None];
        while !ep.goal.is_satisfied(sc, &s) && s.step < crate::eval::MAX_STEPS {
            let a = main.act(&Observation { scene: sc, state: &s, me: AgentId::Main, own_last: last[0], other_last: last[1] });
            let t0 = now_us();
            let h = help.act(&Observation { scene: sc, state: &s, me: AgentId::Helper, own_last: last[1], other_last: last[0] });
            out.push(now_us() - t0);
            let (n, o) = step(sc, &s, [a, h]);
            last = [Some((a, o[0])), Some((h, o[1]))];
            s = n;
        }
    }
    out
}
