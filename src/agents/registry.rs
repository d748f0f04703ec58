//! The one list of helpers: key, label, description, family and the options each takes,
//! with their ranges. The CLI, the wasm facade, the page's menu and its Teach card all
//! read it; adding a helper is one entry here (and its arm in `make_helper_with`, in
//! `factory.rs`).

use serde::{Deserialize, Serialize};

/// A helper by its method key (the paper's names, §V-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, ts_rs::TS)]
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

/// What kind of helper it is (for grouping in menus and tables).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// No helper: the main agent alone.
    None,
    /// Plans with the hierarchical planner towards one known goal (HP_GT, HP_RG).
    Planner,
    /// GoalInf + HelpPlanner with different settings (NOPA, its ablations, HP_GPN).
    Nopa,
    /// Other baselines of §V-B (AF_GPN, Empowerment).
    Baseline,
}

/// One helper's entry.
#[derive(Clone, Copy, Debug, Serialize, ts_rs::TS)]
pub struct HelperInfo {
    pub kind: HelperKind,
    pub key: &'static str,
    /// As the paper writes it ("HP_GT", "Ours_-InvPlan").
    pub label: &'static str,
    pub description: &'static str,
    pub family: Family,
    /// Whether it is handed the true goal (only the oracle is).
    pub reads_goal: bool,
    /// The options it takes, by key (see [`OPTIONS`]).
    pub options: &'static [&'static str],
}

/// Every option's key, from [`OPTIONS`].
const ALL_OPTS: &[&str] = &{
    let mut keys = [""; OPTIONS.len()];
    let mut i = 0;
    while i < keys.len() {
        keys[i] = OPTIONS[i].key;
        i += 1;
    }
    keys
};
/// AF_GPN has GoalInf but no value function.
const GOALINF_OPTS: &[&str] = &["k", "t_prop", "sims", "inverse_planning", "main_view", "epsilon", "refresh"];

const fn e(
    kind: HelperKind,
    key: &'static str,
    label: &'static str,
    description: &'static str,
    family: Family,
    options: &'static [&'static str],
) -> HelperInfo {
    HelperInfo { kind, key, label, description, family, reads_goal: false, options }
}

/// Every helper, NOPA first (the page's default).
pub const REGISTRY: [HelperInfo; 12] = {
    use Family as F;
    use HelperKind as H;
    [
        e(H::Nopa, "nopa", "NOPA", "infers the goal online (GPN proposals, inverse planning) and helps where it is sure", F::Nopa, ALL_OPTS),
        e(H::None, "none", "None", "no helper: the main agent alone", F::None, &[]),
        HelperInfo { reads_goal: true, ..e(H::HpGt, "hp_gt", "HP_GT", "oracle: knows the true goal and plans for all of it", F::Planner, &[]) },
        e(H::HpRg, "hp_rg", "HP_RG", "plans for a goal drawn at random at the start", F::Planner, &[]),
        e(H::HpGpn, "hp_gpn", "HP_GPN", "helps towards the GPN's single most likely goal, no inverse planning", F::Nopa, ALL_OPTS),
        e(H::AfGpn, "af_gpn", "AF_GPN", "takes the most frequent first action of plans for the GPN's goals", F::Baseline, GOALINF_OPTS),
        e(H::Empowerment, "empowerment", "Empowerment", "uniform goals each step; helps with the edges their plans share most", F::Baseline, &[]),
        e(H::OursRg, "ours_rg", "Ours_RG", "NOPA with uniform goal proposals instead of the GPN", F::Nopa, ALL_OPTS),
        e(H::OursNoinvplan, "ours_noinvplan", "Ours_-InvPlan", "NOPA without inverse planning: the same filter, every likelihood equal", F::Nopa, ALL_OPTS),
        e(H::OursNoreturn, "ours_noreturn", "Ours_-Return", "NOPA that never puts things back (w_m = 0)", F::Nopa, ALL_OPTS),
        e(H::NopaGpns, "nopa_gpns", "NOPA, GPN-S", "NOPA with the GPN trained on 300 episodes", F::Nopa, ALL_OPTS),
        e(H::HpGpnGpns, "hp_gpn_gpns", "HP_GPN, GPN-S", "HP_GPN with the GPN trained on 300 episodes", F::Nopa, ALL_OPTS),
    ]
};

/// The type and range of an option.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, ts_rs::TS)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum OptionRange {
    Int { min: i64, max: i64 },
    Float { min: f64, max: f64 },
    Bool,
}

/// An option of the NOPA family (paper names in `label`).
#[derive(Clone, Copy, Debug, Serialize, ts_rs::TS)]
pub struct OptionSpec {
    pub key: &'static str,
    pub label: &'static str,
    pub description: &'static str,
    pub range: OptionRange,
}

const fn o(key: &'static str, label: &'static str, description: &'static str, range: OptionRange) -> OptionSpec {
    OptionSpec { key, label, description, range }
}

/// Every option with its accepted range; [`HelperOptions::validate`](super::HelperOptions::validate) checks these.
pub const OPTIONS: [OptionSpec; 15] = {
    use OptionRange::{Bool, Float, Int};
    let w = Float { min: -1000.0, max: 1000.0 };
    [
        o("k", "K", "goal proposals (particles) per round", Int { min: 1, max: 200 }),
        o("t_prop", "T_prop", "steps between proposal rounds, and the predicted plan length", Int { min: 1, max: 100 }),
        o("w_r", "w_r", "weight of the benefit: steps saved for the main agent", w),
        o("w_c", "w_c", "weight of the helper's cost in steps", w),
        o("w_m", "w_m", "weight of the disturbance: moving what may not be wanted", w),
        o("sims", "sims", "MCTS simulations of the main-agent model in inverse planning", Int { min: 1, max: 2000 }),
        o("threshold", "threshold", "act only on a subgoal worth more than this", w),
        o("inverse_planning", "inverse planning", "weigh hypotheses by whether their predicted plan contains the main agent's action (off: every likelihood equal; with ε = 0 the GPN then reproposes every step)", Bool),
        o("return_edges", "put back", "consider putting back what the helper moved and no hypothesis needs", Bool),
        o("offer_edges", "hand over", "hand an object over when its place is uncertain", Bool),
        o("uniform", "uniform proposals", "propose goals uniformly instead of with the GPN (Ours_RG)", Bool),
        o(
            "whole_goal",
            "whole goal",
            "plan for what at least this share of the hypotheses agree on, as HP_GT plans for the true goal (0: subgoal by subgoal only, the paper's Alg. 3)",
            Float { min: 0.0, max: 1.0 },
        ),
        o(
            "main_view",
            "main agent's changes",
            "propose goals from what the main agent alone changed, not from the helper's own moves too",
            Bool,
        ),
        o(
            "epsilon",
            "ε",
            "likelihood of an action a hypothesis's predicted plan does not contain: 0 rejects the hypothesis (the paper's hard rejection), above 0 it only loses weight",
            Float { min: 0.0, max: 1.0 },
        ),
        o(
            "refresh",
            "refresh",
            "with ε above 0: the share of the belief given to fresh GPN proposals every T_prop steps",
            Float { min: 0.0, max: 1.0 },
        ),
    ]
};

impl HelperKind {
    pub const ALL: [HelperKind; 12] = {
        let mut out = [HelperKind::None; 12];
        let mut i = 0;
        while i < 12 {
            out[i] = REGISTRY[i].kind;
            i += 1;
        }
        out
    };
    pub fn info(self) -> &'static HelperInfo {
        // Every kind has exactly one entry (a test checks it).
        REGISTRY.iter().find(|h| h.kind == self).unwrap_or(&REGISTRY[1])
    }
    pub fn key(self) -> &'static str {
        self.info().key
    }
    pub fn label(self) -> &'static str {
        self.info().label
    }
    pub fn parse(s: &str) -> Option<HelperKind> {
        let k = s.trim().to_lowercase();
        REGISTRY.iter().find(|h| h.key == k).map(|h| h.kind)
    }
    /// The parse error, listing the keys.
    pub fn unknown(s: &str) -> String {
        let keys: Vec<&str> = REGISTRY.iter().map(|h| h.key).collect();
        format!("unknown helper '{s}': use {}", keys.join(", "))
    }
    pub fn takes(self, option: &str) -> bool {
        self.info().options.contains(&option)
    }
}

impl std::fmt::Display for HelperKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl clap::ValueEnum for HelperKind {
    fn value_variants<'a>() -> &'a [Self] {
        &HelperKind::ALL
    }
    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let i = self.info();
        Some(clap::builder::PossibleValue::new(i.key).help(format!("{}: {}", i.label, i.description)))
    }
}
