//! Agent policies. A helper sees the world state and the main agent's actions —
//! never the goal. Only the oracle HP_GT gets it, wrapped in [`OracleGoal`] so the
//! type says so.

pub mod nopa_helper;
pub mod planner_agent;
pub mod random_goal;

pub use planner_agent::PlannerAgent;
pub use random_goal::random_goal;

use crate::task::Goal;
use crate::world::{Action, AgentId, Outcome, Scene, State};

/// What a policy observes each step.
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

pub trait Policy: Send {
    fn name(&self) -> &'static str;
    fn act(&mut self, obs: &Observation<'_>) -> Action;
}

/// The true goal, handed only to the oracle helper (HP_GT) and the main agent.
#[derive(Clone, Debug)]
pub struct OracleGoal(pub Goal);

/// No helper: stands still.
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

/// The helpers of the planner issue, by their method keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HelperKind {
    None,
    HpGt,
    HpRg,
    Nopa,
}

impl HelperKind {
    pub const ALL: [HelperKind; 4] = [HelperKind::None, HelperKind::HpGt, HelperKind::HpRg, HelperKind::Nopa];
    pub fn key(self) -> &'static str {
        match self {
            HelperKind::None => "none",
            HelperKind::HpGt => "hp_gt",
            HelperKind::HpRg => "hp_rg",
            HelperKind::Nopa => "nopa",
        }
    }
    pub fn parse(s: &str) -> Option<HelperKind> {
        HelperKind::ALL.into_iter().find(|k| k.key() == s.trim().to_lowercase())
    }
}

/// Builds a helper. Only `HpGt` reads the oracle goal; the others get the scene and
/// the initial state, which is all the paper allows.
pub fn make_helper(kind: HelperKind, scene: &Scene, init: &State, oracle: &OracleGoal, seed: u64) -> Box<dyn Policy> {
    match kind {
        HelperKind::None => Box::new(Idle),
        HelperKind::HpGt => Box::new(PlannerAgent::helper(oracle.0.clone(), seed).named("hp_gt")),
        HelperKind::HpRg => Box::new(PlannerAgent::helper(random_goal(scene, init, seed), seed).named("hp_rg")),
        HelperKind::Nopa => match crate::gpn::shipped(false) {
            Ok(m) => Box::new(nopa_helper::NopaHelper::new(
                Box::new(m),
                init,
                crate::nopa::GoalInfConfig::default(),
                crate::nopa::HelpConfig::default(),
                seed,
            )),
            // The shipped weights are part of the binary; this cannot fail short of a corrupt build.
            Err(_) => Box::new(Idle),
        },
    }
}
