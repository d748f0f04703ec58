//! Parameters of the hierarchical MCTS planner (docs/original.md §4.1).

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerConfig {
    /// MCTS simulations per call: 100 for the main agent, 50 for helper plans.
    pub simulations: u32,
    /// Subgoal steps of a random rollout.
    pub rollout_depth: u32,
    /// Maximum tree depth in subgoals.
    pub horizon: u32,
    /// UCT exploration: U = (ln((1 + N + c_base) / c_base) + c_init) · sqrt(N) / (k (1 + n)).
    pub c_init: f64,
    pub c_base: f64,
    /// Discount of rollout rewards.
    pub discount: f64,
    /// Cost per metre walked (at least 1 m is charged per walk).
    pub walk_cost: f64,
    pub grab_cost: f64,
    pub put_cost: f64,
    pub open_cost: f64,
    /// Primitive actions returned per plan (10 when acting, 15 for inverse planning).
    pub plan_length: usize,
}

impl PlannerConfig {
    /// The main agent's planner: 100 simulations.
    pub fn main() -> Self {
        PlannerConfig {
            simulations: 100,
            rollout_depth: 5,
            horizon: 20,
            c_init: 0.1,
            c_base: 100.0,
            discount: 0.95,
            walk_cost: 0.05,
            grab_cost: 0.05,
            put_cost: 0.05,
            open_cost: 0.0,
            plan_length: 10,
        }
    }
    /// The helper's planner: 50 simulations.
    pub fn helper() -> Self {
        PlannerConfig { simulations: 50, ..PlannerConfig::main() }
    }
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig::main()
    }
}
