//! Agent policies. A helper sees the world state and the main agent's actions —
//! never the goal. Only the oracle HP_GT gets it, wrapped in [`OracleGoal`] so the
//! type says so.

pub mod baselines;
pub mod nopa_helper;
pub mod planner_agent;
pub mod random_goal;
pub mod registry;

pub use planner_agent::PlannerAgent;
pub use random_goal::random_goal;
pub use registry::{Family, HelperEntry, HelperInfo, HelperKind, OptionRange, OptionSpec, OPTIONS, REGISTRY};

use crate::gpn::propose::ProposalModel;
use crate::nopa::{GoalInfConfig, HelpConfig};
use crate::task::Goal;
use std::sync::Arc;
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

/// A helper's belief after one decision, as plain data (the page's belief panel).
#[derive(Clone, Debug, serde::Serialize, ts_rs::TS)]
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

#[derive(Clone, Debug, serde::Serialize, ts_rs::TS)]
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
    fn act(&mut self, _: &Observation<'_>) -> Action {
        Action::Noop
    }
}

/// Overrides of a NOPA-family helper's settings (the page's sliders, `owah eval
/// --options`); unset fields keep the method's own values. AF_GPN takes the GoalInf
/// ones (k, t_prop, sims, inverse_planning); other helpers ignore them.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, ts_rs::TS)]
#[serde(default, deny_unknown_fields)]
#[ts(optional_fields)]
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
    /// Plan for the belief's whole goal at this share of agreeing particles (0: off).
    pub whole_goal: Option<f64>,
    /// Propose from the main agent's changes alone.
    pub main_view: Option<bool>,
}

/// Calls `$m!(args; field, …)` with every field of [`HelperOptions`] in [`OPTIONS`] order:
/// the one list `values`, `over` and `restricted_to` are written from. A field missing
/// here fails to compile in `over`; a different order fails `options_are_listed_once`.
macro_rules! option_fields {
    ($m:ident!($($args:tt)*)) => {
        $m!($($args)*; k, t_prop, w_r, w_c, w_m, sims, threshold, inverse_planning, return_edges, offer_edges, uniform, whole_goal, main_view)
    };
}

/// An option's value as the number its range is checked on (booleans as 0 and 1).
trait AsNumber {
    fn number(self) -> f64;
}
impl AsNumber for usize {
    fn number(self) -> f64 {
        self as f64
    }
}
impl AsNumber for u32 {
    fn number(self) -> f64 {
        self as f64
    }
}
impl AsNumber for f64 {
    fn number(self) -> f64 {
        self
    }
}
impl AsNumber for bool {
    fn number(self) -> f64 {
        self as u8 as f64
    }
}

impl HelperOptions {
    /// Parses and range-checks options; the error names the bad field.
    pub fn from_json(s: &str) -> Result<Self, String> {
        let o: HelperOptions = serde_json::from_str(s).map_err(|e| format!("helper options: {e}"))?;
        o.validate()?;
        Ok(o)
    }
    /// Each set option with its value as a number (booleans as 0/1), in [`OPTIONS`] order.
    fn values(&self) -> [(&'static str, Option<f64>); OPTIONS.len()] {
        macro_rules! values { ($o:expr; $($f:ident),*) => { [$((stringify!($f), $o.$f.map(AsNumber::number))),*] } }
        option_fields!(values!(self))
    }
    /// These options laid over `base`: what is set here wins, the rest comes from `base`
    /// (a recording stores a helper's full settings, so it replays after a default changes).
    pub fn over(&self, base: &HelperOptions) -> HelperOptions {
        macro_rules! over { ($o:expr, $b:expr; $($f:ident),*) => { HelperOptions { $($f: $o.$f.or($b.$f)),* } } }
        option_fields!(over!(self, base))
    }
    /// The keys of the options that are set.
    pub fn set_keys(&self) -> Vec<&'static str> {
        self.values().into_iter().filter(|(_, v)| v.is_some()).map(|(k, _)| k).collect()
    }
    /// Checks every set option against its range in [`OPTIONS`]; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        for ((key, v), spec) in self.values().into_iter().zip(OPTIONS.iter()) {
            let Some(x) = v else { continue };
            let ok = match spec.range {
                OptionRange::Int { min, max } => x >= min as f64 && x <= max as f64,
                OptionRange::Float { min, max } => x.is_finite() && x >= min && x <= max,
                OptionRange::Bool => true,
            };
            if !ok {
                let range = match spec.range {
                    OptionRange::Int { min, max } => format!("a whole number from {min} to {max}"),
                    OptionRange::Float { min, max } => format!("a finite number from {min} to {max}"),
                    OptionRange::Bool => "true or false".into(),
                };
                return Err(format!("helper options: {key} must be {range}"));
            }
        }
        Ok(())
    }
    /// Checks that `kind` takes every set option; the error names the first it does not.
    pub fn check_for(&self, kind: HelperKind) -> Result<(), String> {
        match self.set_keys().into_iter().find(|k| !kind.takes(k)) {
            None => Ok(()),
            Some(k) => {
                let takes = kind.info().options;
                let list = if takes.is_empty() { "none".to_string() } else { takes.join(", ") };
                Err(format!("helper options: {} does not take {k} (it takes: {list})", kind.key()))
            }
        }
    }
    /// The options that `kind` takes, the others left unset (`owah eval` over several helpers).
    pub fn restricted_to(&self, kind: HelperKind) -> HelperOptions {
        let mut o = self.clone();
        macro_rules! restrict { ($o:expr; $($f:ident),*) => { $(if !kind.takes(stringify!($f)) { $o.$f = None })* } }
        option_fields!(restrict!(o));
        o
    }
    fn apply(&self, gi: &mut GoalInfConfig, help: &mut HelpConfig) {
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
        if let Some(x) = self.whole_goal {
            help.whole_goal = (x > 0.0).then_some(x);
        }
        if let Some(b) = self.main_view {
            gi.main_view = b;
        }
    }
}

/// Why a helper could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("{0}")]
    Options(String),
    /// The GPN weights compiled into the binary do not load: a corrupt build.
    #[error("{helper}: the shipped GPN{small} weights do not load: {why}")]
    Weights { helper: &'static str, small: &'static str, why: String },
}

fn load_gpn(kind: HelperKind, small: bool) -> Result<Arc<dyn ProposalModel + Send + Sync>, BuildError> {
    crate::gpn::shipped(small).map(|m| Arc::new(m) as Arc<dyn ProposalModel + Send + Sync>).map_err(|e| BuildError::Weights {
        helper: kind.key(),
        small: if small { "-S" } else { "" },
        why: e.to_string(),
    })
}

/// Builds a helper. Only `HpGt` reads the oracle goal; the others get the scene and
/// the initial state, which is all the paper allows. Options `kind` does not take are
/// an error, as are shipped weights that do not load.
pub fn make_helper_with(
    kind: HelperKind,
    opts: &HelperOptions,
    scene: &Scene,
    init: &State,
    oracle: &OracleGoal,
    seed: u64,
) -> Result<Box<dyn Policy>, BuildError> {
    opts.validate().map_err(BuildError::Options)?;
    opts.check_for(kind).map_err(BuildError::Options)?;
    Ok(match kind {
        HelperKind::None => Box::new(Idle),
        HelperKind::HpGt => Box::new(PlannerAgent::helper(oracle.0.clone(), seed)),
        HelperKind::HpRg => Box::new(PlannerAgent::helper(random_goal(scene, init, seed), seed)),
        HelperKind::Empowerment => Box::new(baselines::Empowerment::new(init, seed)),
        HelperKind::AfGpn => {
            let (gi, _) = configs(kind, opts);
            Box::new(baselines::AfGpn::with_config(load_gpn(kind, false)?, init, gi, seed))
        }
        k => {
            let (gi, help) = configs(k, opts);
            let model: Arc<dyn ProposalModel + Send + Sync> = if uses_uniform(k, opts) {
                Arc::new(crate::gpn::Uniform)
            } else {
                load_gpn(k, matches!(k, HelperKind::NopaGpns | HelperKind::HpGpnGpns))?
            };
            Box::new(nopa_helper::NopaHelper::new(model, init, gi, help, seed))
        }
    })
}

fn uses_uniform(kind: HelperKind, opts: &HelperOptions) -> bool {
    opts.uniform.unwrap_or(kind == HelperKind::OursRg)
}

/// The GoalInf and HelpPlanner settings of a helper of the NOPA family (paper §V: one
/// helper, different settings) or AF_GPN, with `opts` applied.
fn configs(kind: HelperKind, opts: &HelperOptions) -> (GoalInfConfig, HelpConfig) {
    let mut gi = GoalInfConfig::default();
    let mut help = HelpConfig::default();
    // Settings tuned on the validation set (docs/nopa.md, issue 11), each method on its own:
    // NOPA and its ablations plan for what half the particles agree on, with T_prop = 5
    // (0.204 → 0.267); HP_GPN predicts 5 steps (0.162 → 0.174); AF_GPN filters over 8
    // (0.235 → 0.282). Empowerment keeps the paper's 15 (its K goals are new every step).
    let nopa_family = matches!(kind, HelperKind::Nopa | HelperKind::OursRg | HelperKind::OursNoinvplan | HelperKind::OursNoreturn | HelperKind::NopaGpns);
    if nopa_family {
        gi.t_prop = 5;
        help.whole_goal = Some(0.5);
    }
    match kind {
        // HP_GPN: the argmax goal at every step, no filtering, the same helping planner
        // (edge by edge: HP_GT's whole-goal planner on the argmax goal measured 0.114
        // against 0.162 on validation, so the stronger edge version is HP_GPN).
        HelperKind::HpGpn | HelperKind::HpGpnGpns => {
            gi.argmax = true;
            gi.inverse_planning = false;
            gi.t_prop = 5;
        }
        HelperKind::AfGpn => gi.t_prop = 8,
        HelperKind::OursNoinvplan => gi.inverse_planning = false,
        HelperKind::OursNoreturn => {
            help.w_m = 0.0;
            help.return_edges = false;
        }
        _ => {}
    }
    opts.apply(&mut gi, &mut help);
    (gi, help)
}

/// Every option `kind` takes with the value it uses when not overridden (the Teach
/// card's starting positions); unset for options it does not take.
pub fn defaults(kind: HelperKind) -> HelperOptions {
    let (gi, help) = configs(kind, &HelperOptions::default());
    let all = HelperOptions {
        k: Some(gi.k),
        t_prop: Some(gi.t_prop),
        w_r: Some(help.w_r),
        w_c: Some(help.w_c),
        w_m: Some(help.w_m),
        sims: Some(gi.main_planner.simulations),
        threshold: Some(help.threshold),
        inverse_planning: Some(gi.inverse_planning),
        return_edges: Some(help.return_edges),
        offer_edges: Some(help.offer_edges),
        uniform: Some(uses_uniform(kind, &HelperOptions::default())),
        whole_goal: Some(help.whole_goal.unwrap_or(0.0)),
        main_view: Some(gi.main_view),
    };
    all.restricted_to(kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One option set by its JSON key, inside its range and unlike NOPA's own value.
    fn only(key: &str) -> HelperOptions {
        let spec = OPTIONS.iter().find(|o| o.key == key).unwrap();
        let base = defaults(HelperKind::Nopa).values().iter().find(|v| v.0 == key).unwrap().1.unwrap();
        let v = match spec.range {
            OptionRange::Int { min, .. } => serde_json::json!(if (min + 1) as f64 == base { min + 2 } else { min + 1 }),
            OptionRange::Float { max, .. } => serde_json::json!(if max / 2.0 == base { max / 4.0 } else { max / 2.0 }),
            OptionRange::Bool => serde_json::json!(base == 0.0),
        };
        HelperOptions::from_json(&serde_json::json!({ key: v }).to_string()).unwrap()
    }

    #[test]
    fn options_are_listed_once() {
        // Every field, by its serialized name, is an option of the range table, in its order.
        let json = serde_json::to_value(defaults(HelperKind::Nopa)).unwrap();
        let mut fields: Vec<&str> = json.as_object().unwrap().keys().map(String::as_str).collect();
        fields.sort();
        let mut keys: Vec<&str> = OPTIONS.iter().map(|o| o.key).collect();
        let listed: Vec<&str> = defaults(HelperKind::Nopa).values().iter().map(|v| v.0).collect();
        assert_eq!(listed, keys, "values() in OPTIONS order");
        keys.sort();
        assert_eq!(fields, keys, "a field per option");
    }

    #[test]
    fn each_option_reaches_the_setting_it_names() {
        let of = |o: &HelperOptions| serde_json::to_value(configs(HelperKind::Nopa, o)).unwrap();
        let base = of(&HelperOptions::default());
        for spec in OPTIONS.iter().filter(|s| s.key != "uniform") {
            // `uniform` picks the proposal model, not a setting (`uses_uniform`).
            assert_ne!(of(&only(spec.key)), base, "{} changes NOPA's settings", spec.key);
        }
        assert!(uses_uniform(HelperKind::Nopa, &only("uniform")) && !uses_uniform(HelperKind::Nopa, &HelperOptions::default()));
        // whole_goal: a share in (0, 1] plans for the whole goal at that share; 0 turns it off.
        let whole = |x: f64| configs(HelperKind::Nopa, &HelperOptions { whole_goal: Some(x), ..Default::default() }).1.whole_goal;
        assert_eq!((whole(0.7), whole(0.0), whole(1.0)), (Some(0.7), None, Some(1.0)));
    }

    #[test]
    fn each_option_is_set_laid_over_and_restricted_on_its_own() {
        let base = defaults(HelperKind::Nopa);
        assert_eq!(HelperOptions::default().over(&base), base, "nothing set: the base");
        let value = |o: &HelperOptions, key: &str| o.values().iter().find(|v| v.0 == key).unwrap().1;
        for spec in OPTIONS.iter() {
            let o = only(spec.key);
            assert_eq!(o.set_keys(), [spec.key]);
            assert_ne!(value(&o, spec.key), value(&base, spec.key), "{}: a value unlike the base's", spec.key);
            let over = o.over(&base);
            assert_eq!(over.set_keys().len(), OPTIONS.len(), "{}: the rest from the base", spec.key);
            assert_eq!(value(&over, spec.key), value(&o, spec.key), "{} wins over the base", spec.key);
            for other in OPTIONS.iter().filter(|x| x.key != spec.key) {
                assert_eq!(value(&over, other.key), value(&base, other.key), "{} keeps the base's {}", spec.key, other.key);
            }
            // AF_GPN takes the GoalInf options only.
            let kept = o.restricted_to(HelperKind::AfGpn).set_keys();
            let goalinf = ["k", "t_prop", "sims", "inverse_planning", "main_view"].contains(&spec.key);
            assert_eq!(kept.len(), goalinf as usize, "{} for AF_GPN", spec.key);
            assert!(o.restricted_to(HelperKind::HpGt).set_keys().is_empty(), "HP_GT takes no option");
        }
    }
}
