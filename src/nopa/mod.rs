//! NOPA (paper Alg. 1): online goal inference by GPN proposals and inverse planning
//! ([`goalinf`], [`contains`]), and the uncertainty-aware helping planner ([`help`],
//! with hand-overs in [`offer`]).

pub mod contains;
pub mod goalinf;
pub mod help;
pub mod offer;

pub use goalinf::{GoalInf, GoalInfConfig, Particle};
pub use help::{Candidate, Edge, HelpConfig, HelpEdge};
