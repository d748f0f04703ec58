//! A helper's option overrides (the page's sliders, `owah eval --options`), checked against
//! the ranges of [`OPTIONS`], and the settings they override.

use super::registry::{HelperKind, OptionRange, OPTIONS};
use crate::nopa::{GoalInfConfig, HelpConfig};

/// What a helper of the NOPA family (or AF_GPN) runs with: everything an option can override.
#[derive(Clone, Debug, serde::Serialize)]
pub(super) struct Settings {
    pub(super) goalinf: GoalInfConfig,
    pub(super) help: HelpConfig,
    /// Uniform proposals instead of the GPN.
    pub(super) uniform: bool,
}

/// How an option's value is kept in the setting it overrides.
trait Setting<T> {
    fn put(&mut self, v: T);
    fn get(&self) -> T;
}
impl<T: Copy> Setting<T> for T {
    fn put(&mut self, v: T) {
        *self = v;
    }
    fn get(&self) -> T {
        *self
    }
}
/// A share that 0 turns off (`whole_goal`).
impl Setting<f64> for Option<f64> {
    fn put(&mut self, v: f64) {
        *self = (v > 0.0).then_some(v);
    }
    fn get(&self) -> f64 {
        self.unwrap_or(0.0)
    }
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

/// Writes [`HelperOptions`] and every method that goes over its fields from its one list of
/// fields, each with its type and the [`Settings`] field it overrides. The list is in
/// [`OPTIONS`] order: a field missing there fails to compile in `values`, a different order
/// fails `options_are_listed_once`. Adding an option is a line here and its [`OPTIONS`] entry.
macro_rules! helper_options {
    (
        $(#[$meta:meta])*
        pub struct HelperOptions {
            $($(#[$doc:meta])* $f:ident: $t:ty => $($place:ident).+,)*
        }
    ) => {
        $(#[$meta])*
        pub struct HelperOptions {
            $($(#[$doc])* pub $f: Option<$t>,)*
        }

        impl HelperOptions {
            /// Each option with its value as a number (booleans as 0/1), in [`OPTIONS`] order.
            pub(super) fn values(&self) -> [(&'static str, Option<f64>); OPTIONS.len()] {
                [$((stringify!($f), self.$f.map(AsNumber::number))),*]
            }
            /// These options laid over `base`: what is set here wins, the rest comes from `base`
            /// (a recording stores a helper's full settings, so it replays after a default changes).
            pub fn over(&self, base: &HelperOptions) -> HelperOptions {
                HelperOptions { $($f: self.$f.or(base.$f)),* }
            }
            /// The options that `kind` takes, the others left unset (`owah eval` over several helpers).
            pub fn restricted_to(&self, kind: HelperKind) -> HelperOptions {
                let mut o = self.clone();
                $(if !kind.takes(stringify!($f)) {
                    o.$f = None;
                })*
                o
            }
            /// Overrides the settings of the options that are set.
            pub(super) fn apply(&self, s: &mut Settings) {
                $(if let Some(v) = self.$f {
                    Setting::<$t>::put(&mut s.$($place).+, v);
                })*
            }
            /// Every option set to its value in `s`.
            pub(super) fn read(s: &Settings) -> HelperOptions {
                HelperOptions { $($f: Some(Setting::<$t>::get(&s.$($place).+))),* }
            }
        }
    };
}

helper_options! {
    /// Overrides of a NOPA-family helper's settings (the page's sliders, `owah eval
    /// --options`); unset fields keep the method's own values. AF_GPN takes the GoalInf
    /// ones (k, t_prop, sims, inverse_planning); other helpers ignore them.
    #[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, ts_rs::TS)]
    #[serde(default, deny_unknown_fields)]
    #[ts(optional_fields)]
    pub struct HelperOptions {
        /// K: particles per proposal round.
        k: usize => goalinf.k,
        /// T_prop: steps between proposal rounds.
        t_prop: usize => goalinf.t_prop,
        /// w_r, w_c, w_m of Eq. 1.
        w_r: f64 => help.w_r,
        w_c: f64 => help.w_c,
        w_m: f64 => help.w_m,
        /// MCTS simulations of the main-agent model used by inverse planning.
        sims: u32 => goalinf.main_planner.simulations,
        /// Act only above this value.
        threshold: f64 => help.threshold,
        /// Ablation toggles.
        inverse_planning: bool => goalinf.inverse_planning,
        return_edges: bool => help.return_edges,
        offer_edges: bool => help.offer_edges,
        /// Uniform proposals instead of the GPN (Ours_RG).
        uniform: bool => uniform,
        /// Plan for the belief's whole goal at this share of agreeing particles (0: off).
        whole_goal: f64 => help.whole_goal,
        /// Propose from the main agent's changes alone.
        main_view: bool => goalinf.main_view,
        /// ε: likelihood of an action the predicted plan misses (0: hard rejection).
        epsilon: f64 => goalinf.epsilon,
        /// The soft filter's share of fresh proposals per round.
        refresh: f64 => goalinf.refresh,
    }
}

impl HelperOptions {
    /// Parses and range-checks options; the error names the bad field.
    pub fn from_json(s: &str) -> Result<Self, String> {
        let o: HelperOptions = serde_json::from_str(s).map_err(|e| format!("helper options: {e}"))?;
        o.validate()?;
        Ok(o)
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
}
