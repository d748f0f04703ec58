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

pub trait Policy: Send {
    fn name(&self) -> &'static str;
    fn act(&mut self, obs: &Observation<'_>) -> Action;
    /// What the helper believes after its last decision (NOPA-family helpers only).
    fn belief(&self, _scene: &Scene) -> Option<Belief> {
        None
    }
}

/// A helper's belief after one decision, as plain data (the page's belief panel).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Belief {
    /// Proposal rounds so far.
    pub rounds: u32,
    /// Every particle of the current round: goal, alive, and the observed action that
    /// rejected it.
    pub particles: Vec<ParticleInfo>,
    /// (predicate index, count, fraction of live particles), most supported first.
    pub posterior: Vec<(usize, u8, f64)>,
    /// The scored candidates, best first (at most 8).
    pub candidates: Vec<crate::nopa::Candidate>,
    /// The candidate acted on, if any.
    pub chosen: Option<crate::nopa::Candidate>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ParticleInfo {
    pub goal: Goal,
    pub alive: bool,
    pub rejected_by: Option<Action>,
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

/// Overrides of a NOPA-family helper's settings (the page's sliders, `owah eval
/// --options`); unset fields keep the method's own values. AF_GPN takes the GoalInf
/// ones (k, t_prop, sims, inverse_planning); other helpers ignore them.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HelperOptions {
    /// K: particles per proposal round.
    pub k: Option<usize>,
    /// T_prop: steps between proposal rounds.
    pub t_prop: Option<usize>,
    /// w_r, w_c, w_m of Eq. 1.
    pub w_r: Option<f64>,
    pub w_c: Option<f64>,
    pub w_m: Option<f64>,
    /// MCTS simulations of the main-agent model used by inverse planning.
    pub sims: Option<u32>,
    /// Act only above this value.
    pub threshold: Option<f64>,
    /// Ablation toggles.
    pub inverse_planning: Option<bool>,
    pub return_edges: Option<bool>,
    pub offer_edges: Option<bool>,
    /// Uniform proposals instead of the GPN (Ours_RG).
    pub uniform: Option<bool>,
}

impl HelperOptions {
    /// Parses and range-checks options; the error names the bad field.
    pub fn from_json(s: &str) -> Result<Self, String> {
        let o: HelperOptions = serde_json::from_str(s).map_err(|e| format!("helper options: {e}"))?;
        o.validate()?;
        Ok(o)
    }
    pub fn validate(&self) -> Result<(), String> {
        let bad = |name: &str, why: &str| Err(format!("helper options: {name} {why}"));
        if matches!(self.k, Some(k) if !(1..=200).contains(&k)) {
            return bad("k", "must be 1–200");
        }
        if matches!(self.t_prop, Some(t) if !(1..=100).contains(&t)) {
            return bad("t_prop", "must be 1–100");
        }
        if matches!(self.sims, Some(n) if !(1..=2000).contains(&n)) {
            return bad("sims", "must be 1–2000");
        }
        for (name, v) in [("w_r", self.w_r), ("w_c", self.w_c), ("w_m", self.w_m), ("threshold", self.threshold)] {
            if matches!(v, Some(x) if !x.is_finite() || x.abs() > 1000.0) {
                return bad(name, "must be a finite number within ±1000");
            }
        }
        Ok(())
    }
    fn apply(&self, gi: &mut crate::nopa::GoalInfConfig, help: &mut crate::nopa::HelpConfig) {
        if let Some(k) = self.k {
            gi.k = k;
        }
        if let Some(t) = self.t_prop {
            gi.t_prop = t;
        }
        if let Some(n) = self.sims {
            gi.main_planner.simulations = n;
        }
        if let Some(b) = self.inverse_planning {
            gi.inverse_planning = b;
        }
        let set = |dst: &mut f64, v: Option<f64>| {
            if let Some(x) = v {
                *dst = x;
            }
        };
        set(&mut help.w_r, self.w_r);
        set(&mut help.w_c, self.w_c);
        set(&mut help.w_m, self.w_m);
        set(&mut help.threshold, self.threshold);
        if let Some(b) = self.return_edges {
            help.return_edges = b;
        }
        if let Some(b) = self.offer_edges {
            help.offer_edges = b;
        }
    }
}

/// Builds a helper. Only `HpGt` reads the oracle goal; the others get the scene and
/// the initial state, which is all the paper allows.
pub fn make_helper(kind: HelperKind, scene: &Scene, init: &State, oracle: &OracleGoal, seed: u64) -> Box<dyn Policy> {
    make_helper_with(kind, &HelperOptions::default(), scene, init, oracle, seed)
}

/// As [`make_helper`], with NOPA-family settings overridden by `opts`.
pub fn make_helper_with(
    kind: HelperKind,
    opts: &HelperOptions,
    scene: &Scene,
    init: &State,
    oracle: &OracleGoal,
    seed: u64,
) -> Box<dyn Policy> {
    match kind {
        HelperKind::None => Box::new(Idle),
        HelperKind::HpGt => Box::new(PlannerAgent::helper(oracle.0.clone(), seed).named("hp_gt")),
        HelperKind::HpRg => Box::new(PlannerAgent::helper(random_goal(scene, init, seed), seed).named("hp_rg")),
        HelperKind::Empowerment => Box::new(baselines::Empowerment::new(init, seed)),
        HelperKind::AfGpn => match crate::gpn::shipped(false) {
            Ok(m) => {
                // GoalInf settings apply as to NOPA; AF_GPN has no value function.
                let mut gi = crate::nopa::GoalInfConfig::default();
                opts.apply(&mut gi, &mut crate::nopa::HelpConfig::default());
                Box::new(baselines::AfGpn::with_config(Box::new(m), init, gi, seed))
            }
            Err(_) => Box::new(Idle),
        },
        k => nopa_variant(k, opts, init, seed),
    }
}

/// NOPA and its ablations and GPN baselines (paper §V): one helper, different settings.
fn nopa_variant(kind: HelperKind, opts: &HelperOptions, init: &State, seed: u64) -> Box<dyn Policy> {
    use crate::gpn::propose::ProposalModel;
    use crate::nopa::{GoalInfConfig, HelpConfig};
    let small = matches!(kind, HelperKind::NopaGpns | HelperKind::HpGpnGpns);
    let uniform = opts.uniform.unwrap_or(kind == HelperKind::OursRg);
    let model: Box<dyn ProposalModel + Send> = match kind {
        _ if uniform => Box::new(crate::gpn::Uniform),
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
    opts.apply(&mut gi, &mut help);
    Box::new(nopa_helper::NopaHelper::new(model, init, gi, help, seed))
}
