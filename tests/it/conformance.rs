//! Same seed, same episode, on every surface (PettingZoo's `api_test` is the model): for
//! every helper in the registry, the rollout, `owah run --json` and the page's session in
//! watch mode give the golden trajectory of `tests/golden/helpers.json`. The wasm test
//! and the browser tests (`e2e/conformance.test.mjs`: the npm package and the page)
//! check the same file.

use crate::helpers;

use helpers::{cases, episode, external_helper, play, play_external, Outcome};
use nopa::agents::HelperKind;
use nopa::session::Session;

#[test]
fn every_helper_replays_its_golden_trajectory_through_the_rollout() {
    let mut cs = cases();
    let mut changed = Vec::new();
    for c in cs.iter_mut() {
        for h in HelperKind::ALL {
            let got = play(c, h);
            if c.helpers.get(h.key()) != Some(&got) {
                changed.push(format!("{} {} {}: {h}: {:?} → {got:?}", c.apartment, c.task, c.seed, c.helpers.get(h.key())));
                c.helpers.insert(h.key().to_string(), got);
            }
        }
    }
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/helpers.json");
        std::fs::write(path, serde_json::to_string_pretty(&cs).expect("serialises") + "\n").expect("writes the golden file");
        println!("rewrote {path}: {} changed\n{}", changed.len(), changed.join("\n"));
        return;
    }
    assert!(
        changed.is_empty(),
        "{} trajectories differ from tests/golden/helpers.json (if a helper changed on purpose: UPDATE_GOLDEN=1 cargo test --test it conformance::):\n{}",
        changed.len(),
        changed.join("\n")
    );
}

/// The external-helper golden (tests/golden/external_helper.json): a fixed action list in
/// the helper seat, played from outside, gives the trajectory of the helper that chose it.
#[test]
fn the_golden_action_list_in_the_external_seat_is_the_trajectory_of_the_helper_that_chose_it() {
    let cs = cases();
    let mut g = external_helper();
    let c = &cs[g.case];
    let h = HelperKind::parse(&g.same_as).expect("helper key");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        let cfg = nopa::rollout::RolloutConfig { helper: h, seed: c.seed, ..Default::default() };
        let mut r = nopa::rollout::Rollout::new(&episode(c), nopa::rollout::MainKind::Planner, cfg).expect("rollout");
        g.actions = r.run().iter().map(|s| s.actions[1]).collect();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/external_helper.json");
        std::fs::write(path, serde_json::to_string(&g).expect("serialises") + "\n").expect("writes");
        return;
    }
    assert!(g.actions.iter().any(|a| matches!(a, nopa::world::Action::Grab { .. })), "the list does something: it grabs");
    assert_eq!(play_external(c, &g.actions), c.helpers[&g.same_as], "the external seat with {}'s actions", g.same_as);
}

#[test]
fn owah_run_gives_the_golden_trajectory_for_every_helper() {
    for c in cases() {
        for h in HelperKind::ALL {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_owah"))
                .args(["run", "--json", "--apartment", &c.apartment.to_string(), "--task", &c.task, "--seed", &c.seed.to_string()])
                .args(["--helper", h.key()])
                .output()
                .expect("owah runs");
            assert!(out.status.success(), "owah run failed: {}", String::from_utf8_lossy(&out.stderr));
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
            let want = &c.helpers[h.key()];
            assert_eq!(v["trajectory_hash"], want.trajectory_hash.as_str(), "{h} on {} {}", c.task, c.seed);
            assert_eq!(v["trajectory"]["success"], want.success);
        }
    }
}

#[test]
fn the_pages_session_in_watch_mode_gives_the_golden_trajectory_for_every_helper() {
    for c in cases() {
        for h in HelperKind::ALL {
            let mut s = Session::with_options(episode(&c), h, c.seed, Default::default()).expect("session");
            s.set_autopilot(true);
            while s.tick().is_some() {}
            let got = Outcome {
                steps: s.state().step,
                success: s.success(),
                final_hash: s.state().hash_hex(),
                trajectory_hash: nopa::eval::hash_of_records(s.history()),
            };
            assert_eq!(got, c.helpers[h.key()], "{h} on {} {}", c.task, c.seed);
        }
    }
}

#[test]
fn step_back_then_step_is_the_same_step_in_watch_and_in_play_mode() {
    let c = &cases()[0];
    for h in [HelperKind::Nopa, HelperKind::None, HelperKind::HpGt, HelperKind::AfGpn] {
        // Watch: every step undone and replayed gives the same record.
        let mut s = Session::with_options(episode(c), h, c.seed, Default::default()).expect("session");
        s.set_autopilot(true);
        for _ in 0..12 {
            let first = s.tick().cloned().expect("a step");
            assert!(s.step_back());
            assert_eq!(s.state().step, first.step - 1);
            let again = s.tick().cloned().expect("a step");
            assert_eq!(again, first, "{h}: step {} differs after a step back", first.step);
        }
        let watched = s.history().to_vec();
        // Play: the visitor's walk stops on a step back, and choosing it again replays exactly.
        let mut p = Session::with_options(episode(c), h, c.seed, Default::default()).expect("session");
        let far = (0..p.scene().apartment.furniture().len() as u16)
            .map(|f| nopa::world::Action::Walktowards { target: nopa::world::Target::Furniture(nopa::world::FurnId(f)) })
            .max_by(|a, b| walk_len(&p, a).total_cmp(&walk_len(&p, b)))
            .expect("furniture");
        p.choose(far).expect("a walk");
        let a = p.tick().cloned().expect("step 1");
        let b = p.tick().cloned().expect("step 2");
        assert!(p.busy(), "the walk goes on by itself");
        assert!(p.step_back());
        assert!(!p.busy(), "stepping back stops the walk");
        assert_eq!(p.tick(), None, "nothing plays until the visitor chooses again");
        p.choose(far).expect("the walk again");
        assert_eq!(p.tick().cloned(), Some(b), "{h}");
        assert!(p.step_back() && p.step_back() && !p.step_back(), "three steps back from step 2 stops at the start");
        assert_eq!(p.state().hash_hex(), episode_start_hash(c, h));
        p.choose(far).expect("the walk");
        assert_eq!(p.tick().cloned(), Some(a));
        assert!(!watched.is_empty());
    }
}

fn walk_len(s: &Session, a: &nopa::world::Action) -> f64 {
    let nopa::world::Action::Walktowards { target: nopa::world::Target::Furniture(f) } = *a else { return 0.0 };
    let fu = s.scene().apartment.furn(f).expect("furniture");
    fu.rect.center().dist(s.state().agent(nopa::world::AgentId::Main).pos)
}

fn episode_start_hash(c: &helpers::Case, h: HelperKind) -> String {
    Session::with_options(episode(c), h, c.seed, Default::default()).expect("session").state().hash_hex()
}
