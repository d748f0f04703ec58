//! The helper registry is the one list: every helper once, its options named in the
//! option specs, the ranges enforced, and each helper's defaults the paper's settings.

use nopa::agents::{defaults, HelperKind, HelperOptions, OptionRange, OPTIONS, REGISTRY};

#[test]
fn every_helper_has_one_entry_and_its_key_parses_back() {
    assert_eq!(REGISTRY.len(), 12);
    for h in HelperKind::ALL {
        assert_eq!(REGISTRY.iter().filter(|e| e.kind == h).count(), 1, "{h:?}");
        assert_eq!(HelperKind::parse(h.key()), Some(h));
        assert_eq!(HelperKind::parse(&format!(" {} ", h.key().to_uppercase())), Some(h));
        assert_eq!(serde_json::to_value(h).unwrap(), h.key(), "the serde name is the key");
    }
    assert_eq!(REGISTRY[0].key, "nopa", "NOPA first: the page's default");
    assert!(HelperKind::parse("evil").is_none());
    assert!(HelperKind::unknown("evil").contains("nopa, none, hp_gt"), "the error lists the keys");
    let oracles: Vec<&str> = REGISTRY.iter().filter(|e| e.reads_goal).map(|e| e.key).collect();
    assert_eq!(oracles, ["hp_gt"], "only the oracle is handed the goal");
}

#[test]
fn options_named_by_helpers_exist_and_the_nopa_family_takes_all_of_them() {
    let keys: Vec<&str> = OPTIONS.iter().map(|o| o.key).collect();
    for e in REGISTRY {
        for o in e.options {
            assert!(keys.contains(o), "{} takes unknown option {o}", e.key);
        }
    }
    for k in ["nopa", "hp_gpn", "ours_rg", "ours_noinvplan", "ours_noreturn", "nopa_gpns", "hp_gpn_gpns"] {
        assert_eq!(HelperKind::parse(k).unwrap().info().options.len(), OPTIONS.len(), "{k}");
    }
    assert_eq!(HelperKind::AfGpn.info().options, ["k", "t_prop", "sims", "inverse_planning", "main_view", "epsilon", "refresh"]);
    for k in ["none", "hp_gt", "hp_rg", "empowerment"] {
        assert!(HelperKind::parse(k).unwrap().info().options.is_empty(), "{k}");
    }
}

#[test]
fn validation_uses_the_spec_ranges_at_their_edges() {
    let ok = |j: &str| HelperOptions::from_json(j).is_ok();
    assert!(ok(r#"{"k":1}"#) && ok(r#"{"k":200}"#) && !ok(r#"{"k":0}"#) && !ok(r#"{"k":201}"#));
    assert!(ok(r#"{"t_prop":100}"#) && !ok(r#"{"t_prop":101}"#));
    assert!(ok(r#"{"sims":2000}"#) && !ok(r#"{"sims":2001}"#));
    assert!(ok(r#"{"w_m":-1000}"#) && !ok(r#"{"w_m":1000.5}"#));
    assert!(!ok(r#"{"kk":1}"#), "unknown fields are an error");
    let e = HelperOptions::from_json(r#"{"sims":5000}"#).unwrap_err();
    assert!(e.contains("sims") && e.contains("1 to 2000"), "{e}");
    let spec = OPTIONS.iter().find(|o| o.key == "k").unwrap();
    assert_eq!(spec.range, OptionRange::Int { min: 1, max: 200 });
}

#[test]
fn a_helper_refuses_options_it_does_not_take() {
    let o = HelperOptions { w_m: Some(2.0), ..Default::default() };
    assert!(o.check_for(HelperKind::Nopa).is_ok());
    let e = o.check_for(HelperKind::AfGpn).unwrap_err();
    assert!(e.contains("af_gpn does not take w_m") && e.contains("k, t_prop, sims, inverse_planning, main_view"), "{e}");
    assert!(o.check_for(HelperKind::HpGt).unwrap_err().contains("it takes: none"));
    assert_eq!(o.restricted_to(HelperKind::HpGt), HelperOptions::default());
}

#[test]
fn defaults_are_the_papers_settings_of_each_variant() {
    let d = defaults(HelperKind::Nopa);
    // Paper §V: K = 20; our w_m = 5 (docs/nopa.md); 100 main-model simulations. Tuned on
    // the validation set (docs/nopa.md): T_prop = 5 (the paper's 15), the whole
    // goal at half the particles, proposals from the main agent's changes.
    assert_eq!((d.k, d.t_prop, d.w_r, d.w_c, d.w_m, d.sims), (Some(20), Some(5), Some(1.0), Some(1.0), Some(5.0), Some(100)));
    assert_eq!((d.whole_goal, d.main_view), (Some(0.5), Some(true)));
    assert_eq!((defaults(HelperKind::HpGpn).t_prop, defaults(HelperKind::HpGpn).whole_goal), (Some(5), Some(0.0)), "HP_GPN: edge by edge");
    assert_eq!(defaults(HelperKind::AfGpn).t_prop, Some(8));
    for k in [HelperKind::OursNoinvplan, HelperKind::OursNoreturn, HelperKind::NopaGpns, HelperKind::OursRg] {
        let a = defaults(k);
        assert_eq!((a.t_prop, a.whole_goal), (d.t_prop, d.whole_goal), "{k}: an ablation keeps NOPA's other settings");
    }
    assert_eq!((d.inverse_planning, d.return_edges, d.offer_edges, d.uniform), (Some(true), Some(true), Some(true), Some(false)));
    let r = defaults(HelperKind::OursNoreturn);
    assert_eq!((r.w_m, r.return_edges), (Some(0.0), Some(false)), "Ours_-Return: no disturbance term, no return edges");
    assert_eq!(defaults(HelperKind::OursNoinvplan).inverse_planning, Some(false));
    assert_eq!(defaults(HelperKind::HpGpn).inverse_planning, Some(false));
    assert_eq!(defaults(HelperKind::OursRg).uniform, Some(true));
    let af = defaults(HelperKind::AfGpn);
    assert_eq!((af.k, af.w_m), (Some(20), None), "AF_GPN lists only what it takes");
    assert_eq!(defaults(HelperKind::HpGt), HelperOptions::default());
}

/// `HelperKind::ALL` is the registry's kinds, in its order, each once: the lists that run
/// "every helper" (no_peeking, the goldens, `owah eval`) rest on it.
#[test]
fn all_helper_kinds_are_the_registry_s_in_order() {
    let kinds: Vec<HelperKind> = REGISTRY.iter().map(|h| h.kind).collect();
    assert_eq!(HelperKind::ALL.to_vec(), kinds);
    let mut keys: Vec<&str> = HelperKind::ALL.iter().map(|k| k.key()).collect();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), 12, "12 distinct helpers: {keys:?}");
    // Messages name a helper by its key ("runs: helper nopa is not in the list").
    assert_eq!(format!("{} {}", HelperKind::Nopa, HelperKind::HpGpnGpns), "nopa hp_gpn_gpns");
    for k in ["none", "hp_gt", "nopa", "hp_gpn", "af_gpn", "empowerment"] {
        assert!(keys.contains(&k), "{k}");
    }
}
