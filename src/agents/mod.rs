//! Agent policies. A helper sees the world state and the main agent's last action —
//! never the goal (only the oracle HP_GT will, through its own type).

use crate::world::{Action, Outcome, Scene, State};

/// What a policy observes each step.
pub struct Observation<'a> {
    pub scene: &'a Scene,
    pub state: &'a State,
    /// The other agent's last action and its outcome, if any.
    pub other_last: Option<(Action, Outcome)>,
}

pub trait Policy {
    fn name(&self) -> &'static str;
    fn act(&mut self, obs: &Observation<'_>) -> Action;
}

/// The helper of the first issue: stands still.
#[derive(Debug, Default, Clone)]
pub struct Idle;

impl Policy for Idle {
    fn name(&self) -> &'static str {
        "none"
    }
    fn act(&mut self, _: &Observation<'_>) -> Action {
        Action::Noop
    }
}
