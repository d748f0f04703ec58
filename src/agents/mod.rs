//! Agent policies. A helper sees the world state and the main agent's actions —
//! never the goal. Only the oracle HP_GT gets it, wrapped in [`OracleGoal`] so the
//! type says so.

pub mod baselines;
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
    HpGpn,
    OursRg,
    OursNoinvplan,
    OursNoreturn,
    NopaGpns,
    HpGpnGpns,
    AfGpn,
    Empowerment,
}

impl HelperKind {
    pub const ALL: [HelperKind; 12] = [
        HelperKind::None,
        HelperKind::HpGt,
        HelperKind::HpRg,
        HelperKind::Nopa,
        HelperKind::HpGpn,
        HelperKind::OursRg,
        HelperKind::OursNoinvplan,
        HelperKind::OursNoreturn,
        HelperKind::NopaGpns,
        HelperKind::HpGpnGpns,
        HelperKind::AfGpn,
        HelperKind::Empowerment,
    ];
    pub fn key(self) -> &'static str {
        match self {
            HelperKind::None => "none",
            HelperKind::HpGt => "hp_gt",
            HelperKind::HpRg => "hp_rg",
            HelperKind::Nopa => "nopa",
            HelperKind::HpGpn => "hp_gpn",
            HelperKind::OursRg => "ours_rg",
            HelperKind::OursNoinvplan => "ours_noinvplan",
            HelperKind::OursNoreturn => "ours_noreturn",
            HelperKind::NopaGpns => "nopa_gpns",
            HelperKind::HpGpnGpns => "hp_gpn_gpns",
            HelperKind::AfGpn => "af_gpn",
            HelperKind::Empowerment => "empowerment",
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
        HelperKind::Empowerment => Box::new(baselines::Empowerment::new(init, seed)),
        HelperKind::AfGpn => match crate::gpn::shipped(false) {
            Ok(m) => Box::new(baselines::AfGpn::new(Box::new(m), init, seed)),
            Err(_) => Box::new(Idle),
        },
        k => nopa_variant(k, init, seed),
    }
}

/// NOPA and its ablations and GPN baselines (paper §V): one helper, different settings.
fn nopa_variant(kind: HelperKind, init: &State, seed: u64) -> Box<dyn Policy> {
    use crate::gpn::propose::ProposalModel;
    use crate::nopa::{GoalInfConfig, HelpConfig};
    let small = matches!(kind, HelperKind::NopaGpns | HelperKind::HpGpnGpns);
    let model: Box<dyn ProposalModel + Send> = match kind {
        HelperKind::OursRg => Box::new(crate::gpn::Uniform),
        // The shipped weights are part of the binary; failing to load them is a corrupt build.
        _ => match crate::gpn::shipped(small) {
            Ok(m) => Box::new(m),
            Err(_) => return Box::new(Idle),
        },
    };
    let mut gi = GoalInfConfig::default();
    let mut help = HelpConfig::default();
    match kind {
        // HP_GPN: the argmax goal at every step, no filtering, the same helping planner.
        HelperKind::HpGpn | HelperKind::HpGpnGpns => {
            gi.argmax = true;
            gi.inverse_planning = false;
        }
        HelperKind::OursNoinvplan => gi.inverse_planning = false,
        HelperKind::OursNoreturn => {
            help.w_m = 0.0;
            help.return_edges = false;
        }
        _ => {}
    }
    Box::new(nopa_helper::NopaHelper::new(model, init, gi, help, seed))
}
