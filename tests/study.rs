//! The human-study pipeline natively: simulated participants (the built-in planner with
//! noise: now and then it walks to a random room instead) play the pilot protocol's
//! Latin-square sequences, their rows are exported as CSV, and `owah analyze` turns them
//! into the table, analysis.json and the Fig. 4d SVG (one participant's earlier, incomplete
//! session left out); `owah protocol check` names a bad field.
#![cfg(not(target_arch = "wasm32"))]

use nopa::rollout::{MainKind, Rollout, RolloutConfig};
use nopa::study::{assign, row_id, to_csv, Answer, Protocol, Row, TrialRow};
use std::process::Command;

fn pilot() -> (String, Protocol) {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/protocols/pilot.json")).unwrap();
    let mut p = Protocol::parse(&text).unwrap();
    // Whole episodes (the pilot's trials stop after 6 steps), so speedups mean something.
    p.max_steps = 250;
    (serde_json::to_string(&p).unwrap(), p)
}

/// Plays one trial as a simulated participant: the human-like main agent of docs/mains.md
/// (Boltzmann subgoal choice and lapses), its noise drawn from the participant's `seed`.
fn simulate(p: &Protocol, t: &nopa::study::TrialPlan, seed: u64) -> (u32, bool) {
    let r = &t.episode;
    let ep = r.episode().unwrap();
    let cfg = RolloutConfig { helper: t.helper, seed: t.rollout_seed ^ seed, options: t.options.clone(), max_steps: p.max_steps, ..Default::default() };
    let mut ro = Rollout::new(&ep, MainKind::parse("human").unwrap(), cfg).unwrap();
    ro.run();
    (ro.state().step, ro.success())
}

#[test]
fn owah_analyze_reads_simulated_participants_and_writes_the_table_and_fig_4d() {
    let (text, p) = pilot();
    let mut trials = Vec::new();
    // Participants 0–3 of the 4 × 4 Latin square play every (episode, condition) cell once.
    for n in 0..4u64 {
        let pid = format!("sim{n}");
        let session = format!("session{n}x");
        for t in assign(&p, n).into_iter().filter(|t| !t.practice) {
            let (length, success) = simulate(&p, &t, 100 * n + t.trial_index as u64);
            trials.push(Row::Trial(TrialRow {
                row_id: row_id(&p.study_id, &pid, &session, t.trial_index, None),
                study: p.study_id.clone(),
                participant: pid.clone(),
                session: session.clone(),
                trial_index: t.trial_index,
                practice: false,
                episode: t.episode.id.clone(),
                condition: t.condition.clone(),
                helper: t.helper,
                length,
                success,
                max_steps: p.max_steps,
                started_at: 1.7e12 + 1e6 * (10 * n + t.trial_index as u64) as f64,
                time_elapsed: 1000.0 * length as f64,
                away_ms: 0.0,
                answers: [("helpful".to_string(), Answer::Rating(1 + (n as i64 + t.trial_index as i64) % 7))].into(),
                hash: String::new(),
                recording: String::new(),
                role: Default::default(),
                main: None,
                rollout_seed: 0,
                guesses: Vec::new(),
            }));
        }
    }
    assert_eq!(trials.len(), 16);
    // sim0 also opened the study in a second browser earlier and played one trial there: that
    // incomplete session is left out (repeats: first_complete), its row never analysed.
    let Row::Trial(first) = &trials[0] else { unreachable!() };
    let mut restart = first.clone();
    restart.session = "restart0x".into();
    restart.row_id = row_id(&p.study_id, "sim0", "restart0x", restart.trial_index, None);
    restart.started_at = 1.0e12;
    restart.length = 1;
    trials.push(Row::Trial(restart));
    let dir = std::env::temp_dir().join(format!("nopa-analyze-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, json) = (dir.join("a.csv"), dir.join("b.json"));
    // Half the participants as CSV, half as JSON: both readers, one analysis.
    std::fs::write(&csv, to_csv(&trials[..8])).unwrap();
    std::fs::write(&json, serde_json::to_string(&trials[8..]).unwrap()).unwrap();
    std::fs::write(dir.join("protocol.json"), &text).unwrap();
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_owah"))
        .args(["analyze", csv.to_str().unwrap(), json.to_str().unwrap(), "--out", out.to_str().unwrap(), "--protocol", dir.join("protocol.json").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(run.status.success(), "owah analyze failed: {}", String::from_utf8_lossy(&run.stderr));
    let md = std::fs::read_to_string(out.join("analysis.md")).unwrap();
    eprintln!("{md}");
    for row in ["| alone | None | 4 |", "| nopa | NOPA | 4 |", "| hp_gpn | HP_GPN | 4 |", "| hp_rg | HP_RG | 4 |"] {
        assert!(md.contains(row), "no row {row} in\n{md}");
    }
    assert!(md.contains("4 participants, 16 test trials, 4 episodes"));
    let a: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    let nopa = &a["conditions"]["nopa"];
    assert_eq!(nopa["per_episode"].as_object().unwrap().len(), 4);
    assert_eq!(nopa["planner_per_episode"].as_object().unwrap().len(), 4);
    // Each rating answer 1 + (n + trial) mod 7: the mean is a plain mean of what was written.
    assert!(nopa["answers"]["helpful"]["mean"].as_f64().unwrap() >= 1.0);
    // Every episode has both speedups, so the paired test has df = 4 episodes − 1.
    let t = a["nopa_human_vs_planner"].as_object().expect("the paired test");
    assert_eq!(t["df"], 3);
    assert!((0.0..=1.0).contains(&t["p"].as_f64().unwrap()));
    assert!(md.contains("t(3) = "));
    assert_eq!(a["participants"], 4);
    assert_eq!(a["exclusions"], serde_json::json!([{"study": "pilot", "participant": "sim0", "sessions_dropped": ["restart0x"], "kept": "session0x", "reason": "2 sessions: kept the first complete one (repeats: first_complete)"}]));
    assert!(md.contains("- `sim0`: kept `session0x`; left out `restart0x`."), "{md}");
    let svg = std::fs::read_to_string(out.join("fig4d.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("HP_GPN") && svg.contains("planner main agent"));
    // Read back as XML: a human and a planner bar (with titles) per helped condition, and the
    // legend inside the width.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let width: f64 = doc.root_element().attribute("width").unwrap().parse().unwrap();
    for name in ["NOPA", "HP_GPN", "HP_RG"] {
        let bars = doc.descendants().filter(|n| n.has_tag_name("rect") && n.children().any(|c| c.has_tag_name("title") && c.text().is_some_and(|t| t.starts_with(&format!("{name},"))))).count();
        assert_eq!(bars, 2, "{name}");
    }
    for n in doc.descendants().filter(|n| n.has_tag_name("text") && n.parent_element().and_then(|p| p.attribute("class")) == Some("legend")) {
        let right = n.attribute("x").unwrap().parse::<f64>().unwrap() + n.attribute("textLength").unwrap().parse::<f64>().unwrap();
        assert!(right <= width, "the legend ends at {right} > {width}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn owah_protocol_check_accepts_the_shipped_files_and_names_a_bad_field() {
    for f in ["paper", "pilot"] {
        let path = format!("{}/examples/protocols/{f}.json", env!("CARGO_MANIFEST_DIR"));
        let out = Command::new(env!("CARGO_BIN_EXE_owah")).args(["protocol", "check", &path]).output().unwrap();
        assert!(out.status.success(), "{f}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains("valid"));
    }
    let bad = std::env::temp_dir().join(format!("nopa-bad-protocol-{}.json", std::process::id()));
    std::fs::write(&bad, r#"{"format":"nopa-protocol/1","study_id":"x","consent":"c","debrief":"d","trials_per_participant":2,"conditions":[{"key":"a","helper":"hp_rg","options":{"k":5}}]}"#).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_owah")).args(["protocol", "check", bad.to_str().unwrap()]).output().unwrap();
    let _ = std::fs::remove_file(&bad);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("protocol: conditions[0].options:") && err.contains("k"), "{err}");
}

#[test]
fn taking_the_planners_suggestions_on_the_menus_finishes_an_episode() {
    // Test episode 82 (watch_tv, 26 steps for the planner alone): a simulated participant that
    // always takes the suggested menu choice succeeds, each choice being one the menu offers.
    let set = nopa::eval::testset::load().unwrap();
    let ep = set.into_iter().find(|(t, _)| t.id == 82).unwrap().1;
    let mut s = nopa::session::Session::new(ep).unwrap();
    let mut choices = 0;
    while !s.finished() && s.state().step < 250 {
        if !s.busy() {
            let (entity, choice) = s.suggest(s.state().step as u64).expect("a suggestion while the episode runs");
            assert!(s.options(entity).contains(&choice), "{choice:?} is not on the menu of {entity:?}");
            s.choose(choice.action).unwrap();
            choices += 1;
        }
        s.tick();
    }
    assert!(s.success(), "not done after {} steps", s.state().step);
    assert!(choices < s.state().step, "walks go on by themselves: {choices} choices for {} steps", s.state().step);
    assert!(s.suggest(0).is_none(), "no suggestion once the episode is over");
}
