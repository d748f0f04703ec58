//! Each method's settings: the NOPA family is one helper with different settings (paper §V),
//! each method tuned on the validation set on its own.

use super::options::{HelperOptions, Settings};
use super::registry::{HelperInfo, HelperKind};
use crate::nopa::{GoalInfConfig, HelpConfig};
use serde::Serialize;

/// The settings of a helper of the NOPA family or AF_GPN, with `opts` applied.
pub(super) fn settings(kind: HelperKind, opts: &HelperOptions) -> Settings {
    let mut s = Settings { goalinf: GoalInfConfig::default(), help: HelpConfig::default(), uniform: kind == HelperKind::OursRg };
    let (gi, help) = (&mut s.goalinf, &mut s.help);
    // Tuned on the validation set (docs/nopa.md, "Tuned on the validation set"): NOPA and
    // its ablations plan for what half the particles agree on, with T_prop = 5
    // (0.204 → 0.267); HP_GPN predicts 5 steps (0.162 → 0.174); AF_GPN filters over 8
    // (0.235 → 0.282). Empowerment keeps the paper's 15 (its K goals are new every step).
    let nopa_family = matches!(kind, HelperKind::Nopa | HelperKind::OursRg | HelperKind::OursNoinvplan | HelperKind::OursNoreturn | HelperKind::NopaGpns);
    // With the soft filter (ε = 0.05, refresh 0.7: docs/nopa.md, "Soft inverse
    // planning") NOPA gained 0.01–0.03 over hard rejection under every main agent.
    if nopa_family {
        gi.t_prop = 5;
        help.whole_goal = Some(0.5);
        gi.epsilon = 0.05;
        gi.refresh = 0.7;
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
    opts.apply(&mut s);
    s
}

/// Every option `kind` takes with the value it uses when not overridden (the Teach
/// card's starting positions); unset for options it does not take.
pub fn defaults(kind: HelperKind) -> HelperOptions {
    HelperOptions::read(&settings(kind, &HelperOptions::default())).restricted_to(kind)
}

/// A registry entry with the values its options take when not overridden.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct HelperEntry {
    #[serde(flatten)]
    pub info: HelperInfo,
    pub defaults: HelperOptions,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agents::{OptionRange, OPTIONS};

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
        let of = |o: &HelperOptions| serde_json::to_value(settings(HelperKind::Nopa, o)).unwrap();
        let base = of(&HelperOptions::default());
        for spec in OPTIONS.iter() {
            assert_ne!(of(&only(spec.key)), base, "{} changes NOPA's settings", spec.key);
        }
        assert!(settings(HelperKind::Nopa, &only("uniform")).uniform && !settings(HelperKind::Nopa, &HelperOptions::default()).uniform);
        // whole_goal: a share in (0, 1] plans for the whole goal at that share; 0 turns it off.
        let whole = |x: f64| settings(HelperKind::Nopa, &HelperOptions { whole_goal: Some(x), ..Default::default() }).help.whole_goal;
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
            let goalinf = ["k", "t_prop", "sims", "inverse_planning", "main_view", "epsilon", "refresh"].contains(&spec.key);
            assert_eq!(kept.len(), goalinf as usize, "{} for AF_GPN", spec.key);
            assert!(o.restricted_to(HelperKind::HpGt).set_keys().is_empty(), "HP_GT takes no option");
        }
    }

    #[test]
    fn defaults_read_back_the_settings() {
        // Every option of NOPA, read from its settings, reproduces them when applied.
        let d = defaults(HelperKind::Nopa);
        assert_eq!(d.set_keys().len(), OPTIONS.len());
        let of = |o: &HelperOptions| serde_json::to_value(settings(HelperKind::Nopa, o)).unwrap();
        assert_eq!(of(&d), of(&HelperOptions::default()));
    }
}
