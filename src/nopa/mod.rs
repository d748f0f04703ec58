//! NOPA (paper Alg. 1): online goal inference by GPN proposals and inverse planning
//! ([`goalinf`]), and — next — the uncertainty-aware helping planner.

pub mod contains;
pub mod goalinf;
pub mod help;

pub use goalinf::{GoalInf, GoalInfConfig, Particle};
pub use help::{Candidate, Edge, HelpConfig, HelpEdge};
