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
    use nopa::wasm::game::RawGame;
    use wasm_bindgen::JsValue;
    let mut g = RawGame::with_options(0, "setup_table", 1, "none", "{}").unwrap_or_else(|_| panic!("game"));
    assert!(RawGame::with_options(9, "setup_table", 1, "none", "{}").is_err());
    assert!(RawGame::with_options(0, "make_coffee", 1, "none", "{}").is_err());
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

/// The noisy mains (docs/mains.md) with NOPA's soft filter: the native golden hashes.
#[wasm_bindgen_test]
fn noisy_main_trajectories_match_the_native_golden_hashes() {
    for (main, got, want) in rollout::run_noisy_trajectories() {
        assert_eq!(got, want, "{main}");
    }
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

/// The external-helper golden: the fixed action list in the helper seat gives, in wasm,
/// the trajectory of the helper that chose it (tests/golden/external_helper.json).
#[wasm_bindgen_test]
fn the_external_helpers_golden_action_list_gives_its_trajectory_in_wasm() {
    let g = helpers::external_helper();
    let c = &helpers::cases()[g.case];
    assert_eq!(helpers::play_external(c, &g.actions), c.helpers[&g.same_as]);
}

/// `Gpn::probs` in wasm computes the softmax itself (`softmax_rows`); on any logits it must
/// give candle's softmax bit for bit (both run here on the same wasm float ops).
#[wasm_bindgen_test]
fn softmax_rows_equals_candles_softmax_bit_for_bit() {
    use candle_core::{Device, Tensor, D};
    let mut x = 0x9e37_79b9u32;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        (x as f32 / u32::MAX as f32 - 0.5) * 40.0
    };
    for rows in [1usize, 136, 500] {
        let v: Vec<f32> = (0..rows * 9).map(|_| next()).collect();
        let t = Tensor::from_vec(v.clone(), (1, rows, 9), &Device::Cpu).unwrap();
        let want = candle_nn::ops::softmax(&t, D::Minus1).unwrap().squeeze(0).unwrap().to_vec2::<f32>().unwrap();
        let got = nopa::gpn::softmax_rows(v.chunks(9).map(|c| c.to_vec()).collect());
        for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
            assert_eq!(g.to_bits(), w.to_bits());
        }
    }
}

/// The facade's helper seat, taking `simulatedHelper`'s choice at every step after the warm-up
/// (how the plugin's simulated participant plays), plays that helper's golden rollout: the
/// suggestion is the policy's own next action, seen through the seat.
#[wasm_bindgen_test]
fn the_seats_suggested_helper_plays_that_helpers_golden_trajectory_in_wasm() {
    use js_sys::Reflect;
    use nopa::wasm::seat::RawSeat;
    use wasm_bindgen::JsValue;
    let c = &helpers::cases()[0];
    for h in ["hp_rg", "nopa"] {
        let mut g = RawSeat::create(c.apartment, &c.task, c.seed as u32, "planner").unwrap_or_else(|_| panic!("seat"));
        let mut steps = 0u32;
        loop {
            let s = g.simulated_helper(h, c.seed as u32, None).unwrap_or_else(|_| panic!("simulatedHelper {h}"));
            if s.is_null() || s.is_undefined() {
                break;
            }
            if steps >= 2 {
                let choice = Reflect::get(&s, &JsValue::from_str("choice")).unwrap();
                if let Err(e) = g.choose(Reflect::get(&choice, &JsValue::from_str("action")).unwrap()) {
                    panic!("{h} step {steps}: {:?}", JsValue::from(e));
                }
            }
            if g.tick().unwrap_or_else(|_| panic!("tick")).is_null() {
                break;
            }
            steps += 1;
        }
        let want = &c.helpers[h];
        assert_eq!((steps, g.hash()), (want.steps, want.final_hash.clone()), "{h} suggested in the seat");
    }
    let mut g = RawSeat::create(c.apartment, &c.task, c.seed as u32, "planner").unwrap_or_else(|_| panic!("seat"));
    assert!(g.simulated_helper("hp_nobody", 1, None).is_err(), "an unknown helper kind is refused");
    assert!(g.simulated_helper("hp_gt", 1, None).is_err(), "HP_GT, given the true goal, is refused in the seat");
    assert!(g.simulated_helper("nopa", 1, Some(1.5)).is_err(), "an epsilon that is no probability is refused");
}

/// The helper seat's wasm class has the seat-safe methods only: none returns the main seat's
/// view, the belief, its F1, the episode file or (before the end) the recording or the goal.
/// The list is the class's prototype as JavaScript sees it, so a method added to `RawSeat`
/// fails here until it is judged seat-safe and named below.
#[wasm_bindgen_test]
fn the_seat_class_has_only_the_seat_safe_methods_and_withholds_the_goal_until_the_end() {
    use js_sys::{Object, Reflect};
    use nopa::wasm::seat::RawSeat;
    use wasm_bindgen::JsValue;
    let c = &helpers::cases()[0];
    let mut seat = RawSeat::create(c.apartment, &c.task, c.seed as u32, "planner").unwrap_or_else(|_| panic!("seat"));
    let proto = Object::get_prototype_of(&JsValue::from(RawSeat::create(c.apartment, &c.task, c.seed as u32, "planner").unwrap_or_else(|_| panic!("seat"))));
    let mut names: Vec<String> = Object::get_own_property_names(&proto).iter().filter_map(|v| v.as_string()).collect();
    names.sort();
    let safe = [
        "beliefReplay", "busy", "cancel", "checkGuess", "choose", "constructor", "free", "guessOptions", "hash", "history", "log", "options", "recordingJson", "revealedGoal",
        "scoreGuesses", "simulatedHelper", "stepBack", "stepRow", "tick", "trialData", "trialRow", "view",
    ];
    let extra: Vec<&String> = names.iter().filter(|n| !safe.contains(&n.as_str()) && !n.starts_with("__")).collect();
    assert!(extra.is_empty(), "RawSeat has methods not judged seat-safe: {extra:?}");
    for gone in ["episodeJson", "belief", "f1", "suggest", "setAutopilot"] {
        assert!(!names.iter().any(|n| n == gone), "RawSeat has {gone}");
    }
    // Before the end: no goal in words, no recording, no score, no belief replay, no trial row;
    // the view has no goal field.
    let view = seat.view().unwrap_or_else(|_| panic!("view"));
    for key in ["goal", "goal_text", "task", "task_title"] {
        assert!(!Reflect::has(&view, &JsValue::from_str(key)).unwrap(), "the seat's view has '{key}'");
    }
    assert_eq!(seat.revealed_goal(), None);
    assert!(seat.recording_json().is_err(), "the recording before the end");
    assert!(seat.score_guesses("[]").is_err(), "scores before the end");
    assert!(seat.belief_replay().is_err(), "the belief replay before the end");
    assert!(seat.trial_row("{}", "[]", 0.0, 0.0, 0.0).is_err(), "no trial: no row");
    // Played to the end (waiting), everything is given.
    for _ in 0..=250 {
        if seat_finished(&seat) {
            break;
        }
        if !seat.busy() {
            if let Err(e) = seat.choose(js_sys::JSON::parse(r#"{"type":"noop"}"#).unwrap()) {
                panic!("wait: {:?}", JsValue::from(e));
            }
        }
        seat.tick().unwrap_or_else(|_| panic!("tick"));
    }
    assert!(seat_finished(&seat), "the planner alone ends within 250 steps");
    assert!(seat.revealed_goal().is_some_and(|g| !g.is_empty()));
    assert!(seat.recording_json().is_ok_and(|r| r.contains("nopa-recording/1")));
    assert!(seat.belief_replay().is_ok());
}

fn seat_finished(seat: &nopa::wasm::seat::RawSeat) -> bool {
    let v = seat.view().unwrap_or_else(|_| panic!("view"));
    js_sys::Reflect::get(&v, &wasm_bindgen::JsValue::from_str("finished")).unwrap().as_bool().unwrap_or(false)
}

/// Each seat's trial constructor refuses the other seat's plan, in Rust, before any page could
/// draw a main-seat view of a helper-role trial.
#[wasm_bindgen_test]
fn a_trial_is_started_only_in_its_own_seat() {
    use nopa::wasm::{game::RawGame, seat::RawSeat};
    let plan = |role: &str| {
        let extra = if role == "helper" { r#", "role": "helper", "main": "planner""# } else { "" };
        let params = format!(r#"{{"episode": {{"test": 0}}{extra}}}"#);
        let v = nopa::wasm::study::raw_trial_plan(&params, 0).unwrap_or_else(|_| panic!("plan"));
        js_sys::JSON::stringify(&v).unwrap().as_string().unwrap()
    };
    let owner = ("s", "p", "k7Hq2mZx");
    assert!(RawGame::for_trial(&plan("helper"), owner.0, owner.1, owner.2, None).is_err(), "a helper-role plan in the main seat");
    assert!(RawSeat::for_trial(&plan("main"), owner.0, owner.1, owner.2, None).is_err(), "a main-role plan in the helper seat");
    assert!(RawSeat::for_trial(&plan("helper"), owner.0, owner.1, owner.2, None).is_ok());
    assert!(RawGame::for_trial(&plan("main"), owner.0, owner.1, owner.2, None).is_ok());
    assert!(RawGame::for_trial(&plan("main"), "s", "a/b", "", None).is_err(), "a participant id a row key cannot carry");
}
