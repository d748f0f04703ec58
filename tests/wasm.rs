//! Tests that run inside wasm (headless Chromium via wasm-bindgen-test-runner).
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::*;
wasm_bindgen_test_configure!(run_in_browser);

#[path = "golden/rollout.rs"]
mod rollout;

#[wasm_bindgen_test]
fn reference_rollout_matches_the_native_golden_hash() {
    let (got, want) = rollout::run();
    assert_eq!(got, want);
}

#[wasm_bindgen_test]
fn facade_plays_a_step_and_refuses_bad_input() {
    use nopa::wasm_api::RawGame;
    use wasm_bindgen::JsValue;
    let mut g = RawGame::new(0, "setup_table", 1).unwrap_or_else(|_| panic!("game"));
    assert!(RawGame::new(9, "setup_table", 1).is_err());
    assert!(RawGame::new(0, "make_coffee", 1).is_err());
    let before = g.hash();
    let walk = js_sys::JSON::parse(r#"{"type":"walktowards","target":{"furniture":0}}"#).unwrap();
    if let Err(e) = g.choose(walk) {
        panic!("choose: {:?}", JsValue::from(e));
    }
    assert!(g.busy());
    assert!(!g.tick().unwrap_or_else(|_| panic!("tick")).is_null());
    assert_ne!(g.hash(), before);
    let bad = js_sys::JSON::parse(r#"{"type":"grab","obj":9999}"#).unwrap();
    assert!(g.choose(bad).is_err());
}

#[wasm_bindgen_test]
fn planner_trajectory_matches_the_native_golden_hash() {
    let (got, want) = rollout::run_trajectory();
    assert_eq!(got, want);
}

#[path = "golden/gpn_forward.rs"]
mod gpn_forward;

#[wasm_bindgen_test]
fn gpn_forward_matches_native_within_1e5() {
    let (got, want) = gpn_forward::run();
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-5, "{g} vs {w}");
    }
}

#[path = "golden/helpers.rs"]
mod helpers;

#[wasm_bindgen_test]
fn every_helper_gives_its_native_golden_trajectory_in_wasm() {
    for c in helpers::cases() {
        for h in nopa::agents::HelperKind::ALL {
            assert_eq!(helpers::play(&c, h), c.helpers[h.key()], "{h} on {} {}", c.task, c.seed);
        }
    }
}
