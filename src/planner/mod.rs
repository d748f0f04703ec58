//! The built-in hierarchical planner (docs/original.md §4): the main agent of every benchmark
//! episode, the model of rational behaviour NOPA inverts (MCTS(s^t, ĝ_k, T_prop) in
//! Alg. 2), and the helper's own planner (MCTS(s^t, {e}, ∞) in Alg. 3).

mod config;
mod mcts;
mod predict;
pub mod sim;
mod subgoal;

pub use config::PlannerConfig;
pub use mcts::{plan, Plan, Problem};
pub use predict::{predict, Prediction};
pub use subgoal::{script, subgoals, valid, Subgoal};
