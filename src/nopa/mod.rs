//! NOPA (paper Alg. 1): online goal inference by GPN proposals and inverse planning
//! ([`goalinf`], [`contains`]), and the uncertainty-aware helping planner: the values
//! of [`help`], hand-overs in [`offer`], and the scored list of [`candidates`].

pub mod candidates;
pub mod consensus;
pub mod contains;
mod goalinf;
mod help;
pub mod main_view;
pub mod offer;

pub use goalinf::{GoalInf, GoalInfConfig, Particle};
pub use help::{choose, disturbance, edges, helper_plan, second_object, Candidate, Edge, HelpConfig, HelpEdge, HelpInput};
