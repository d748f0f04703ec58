//! Agent policies: the main agent (the planner, or a noisy stand-in for a person in
//! `noisy_main`) and the helpers. A helper sees the world state and the main agent's actions —
//! never the goal. Only the oracle HP_GT gets it, wrapped in [`OracleGoal`] so the
//! type says so.
//!
//! The helpers are listed in `registry`, built in `factory` with each method's settings
//! from `tuning`, overridden by `options`.

pub mod baselines;
mod belief;
mod factory;
pub mod noisy_main;
pub mod nopa_helper;
mod options;
mod planner_agent;
mod random_goal;
mod registry;
mod tuning;

pub use belief::{Belief, ParticleInfo};
pub use factory::{make_helper_with, BuildError};
pub use options::HelperOptions;
pub use noisy_main::{BoltzmannMain, Choice, Lapses, NoisyMain};
pub use planner_agent::PlannerAgent;
pub use random_goal::random_goal;
pub use registry::{Family, HelperInfo, HelperKind, OptionRange, OptionSpec, OPTIONS, REGISTRY};
pub use tuning::{defaults, HelperEntry};

use crate::task::Goal;
use crate::world::{Action, AgentId, ObjId, Outcome, Scene, State, Target};

/// What a policy observes each step: the world and the last actions, never the goal.
/// A helper cannot get at the goal through it:
///
/// ```compile_fail
/// fn peek<'a>(o: &'a nopa::agents::Observation<'a>) -> &'a nopa::task::Goal {
///     &o.goal // no such field
/// }
/// ```
pub struct Observation<'a> {
    pub scene: &'a Scene,
    pub state: &'a State,
    /// Which agent this policy controls.
    pub me: AgentId,
    /// This agent's last action and its outcome.
    pub own_last: Option<(Action, Outcome)>,
    /// The other agent's last action and its outcome.
    pub other_last: Option<(Action, Outcome)>,
}

impl Observation<'_> {
    /// The object the other agent last walked to or grabbed: the one it is after, which
    /// helpers leave alone (AF_GPN, HP_GT's planner with `avoid_other_target`).
    pub fn other_target(&self) -> Option<ObjId> {
        match self.other_last?.0 {
            Action::Walktowards { target: Target::Object(x) } | Action::Grab { obj: x } => Some(x),
            _ => None,
        }
    }
}

/// Policies are plain data that can be cloned, so a whole episode can be snapshotted
/// (the page's exact Step back).
pub trait Policy: Send + dyn_clone::DynClone {
    fn act(&mut self, obs: &Observation<'_>) -> Action;
    /// What the helper believes after its last decision (NOPA-family helpers only).
    fn belief(&self, _scene: &Scene) -> Option<Belief> {
        None
    }
}

dyn_clone::clone_trait_object!(Policy);

/// The true goal, handed only to the oracle helper (HP_GT) and the main agent.
#[derive(Clone, Debug)]
pub struct OracleGoal(pub Goal);

/// No helper: stands still.
#[derive(Debug, Default, Clone)]
pub struct Idle;

impl Policy for Idle {
    fn act(&mut self, _: &Observation<'_>) -> Action {
        Action::Noop
    }
}
