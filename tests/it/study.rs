//! The human-study pipeline natively: simulated participants (the built-in planner with
//! noise: now and then it walks to a random room instead) play the pilot protocol's
//! Latin-square sequences, their rows are exported as CSV, and `owah analyze` turns them
//! into the table, analysis.json and the Fig. 4d SVG (one participant's earlier, incomplete
//! session left out); `owah protocol check` names a bad field.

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
                rollout_seed: None,
                guesses: None,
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
    for f in ["paper", "pilot", "helper-seat"] {
        let path = format!("{}/examples/protocols/{f}.json", env!("CARGO_MANIFEST_DIR"));
        let out = Command::new(env!("CARGO_BIN_EXE_owah")).args(["protocol", "check", &path]).output().unwrap();
        assert!(out.status.success(), "{f}: {}", String::from_utf8_lossy(&out.stderr));
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(said.contains("valid"));
        // Each condition in words.
        let lines: &[&str] = match f {
            "helper-seat" => &[
                "  help_planner: the participant helps the built-in planner as the main agent, without seeing its goal; asked to guess its goal",
                "  help_noisy: the participant helps the noisy main 'boltzmann:10' (docs/mains.md) as the main agent, without seeing its goal; asked to guess its goal",
            ],
            _ => &["  alone: the participant plays the main agent alone", "  nopa: the participant plays the main agent, helped by NOPA"],
        };
        for l in lines {
            assert!(said.lines().any(|x| x == *l), "{f}: no line {l:?} in\n{said}");
        }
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

/// A person in the helper seat who takes HP_RG's choice at every step (`suggest_helper`,
/// seeded as the trial's rollout seeds its helper). Returns the session and the actions
/// chosen, by step; with a `book`, each step's row as the page stores it (times by step).
fn play_the_helper_seat_with(t: &nopa::study::TrialPlan, mut book: Option<&mut nopa::study::TrialBook>) -> (nopa::session::Session, Vec<(u32, nopa::world::Action)>, Vec<Row>) {
    let mut s = t.session().unwrap();
    let (mut chosen, mut rows) = (Vec::new(), Vec::new());
    while !s.finished() {
        let sug = s.suggest_helper(nopa::agents::HelperKind::HpRg, t.rollout_seed).unwrap().expect("a suggestion while the episode runs");
        if let Some(e) = sug.entity {
            assert!(s.helper_options(e).contains(&sug.choice), "{:?} is not on the helper's menu of {e:?}", sug.choice);
        }
        if s.state().step >= nopa::task::WARMUP {
            s.choose_helper(sug.choice.action).unwrap();
            chosen.push((s.state().step, sug.choice.action));
        } else {
            assert_eq!(sug.choice.action, nopa::world::Action::Noop, "every helper waits in the warm-up");
        }
        let step = s.tick().expect("a step").step;
        if let Some(b) = book.as_deref_mut() {
            rows.push(Row::Step(b.step_row(&s, step, nopa::study::StepTimes { time_elapsed: 500.0 * step as f64, rt: 300.0, away_ms: None }).unwrap()));
        }
    }
    (s, chosen, rows)
}

fn play_the_helper_seat(t: &nopa::study::TrialPlan) -> (nopa::session::Session, Vec<(u32, nopa::world::Action)>) {
    let (s, chosen, _) = play_the_helper_seat_with(t, None);
    (s, chosen)
}

/// Length and success of `helper` beside `main` (rollout seed 0, limit 250), played directly.
fn rollout_of(ep: &nopa::task::Episode, main: MainKind, helper: nopa::agents::HelperKind) -> (u32, bool) {
    let mut r = Rollout::new(ep, main, RolloutConfig { helper, ..Default::default() }).unwrap();
    r.run();
    (r.state().step, r.success())
}

#[test]
fn a_simulated_helper_seat_study_goes_through_rows_and_owah_analyze() {
    use nopa::agents::HelperKind;
    use nopa::study::{Guess, Role};
    use nopa::task::{Goal, WARMUP};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/protocols/helper-seat.json")).unwrap();
    let p = Protocol::parse(&text).unwrap();
    let mut rows = Vec::new();
    // The lengths each trial had, and the hand-worked runs of its episode: (condition, episode) →
    // (person, alone, NOPA), each counted under the failure rule.
    let mut cells = std::collections::BTreeMap::new();
    let mut f1_at_10 = Vec::new();
    // Participants 0–3 of the 2-condition, 4-episode Latin square play every cell once.
    for n in 0..4u64 {
        let (pid, session) = (format!("seat{n}"), format!("session{n}x"));
        for t in assign(&p, n).into_iter().filter(|t| !t.practice) {
            assert_eq!((t.role, t.helper, t.guess), (Role::Helper, HelperKind::None, true));
            let main = t.main.expect("a helper-role plan names its main");
            let mut book = nopa::study::TrialBook::new(t.clone(), nopa::study::Owner { study: p.study_id.clone(), participant: pid.clone(), session: session.clone() }).unwrap();
            let (s, chosen, step_rows) = play_the_helper_seat_with(&t, Some(&mut book));
            let ep = t.episode.episode().unwrap();
            // Taking HP_RG's choice at every step is HP_RG's own rollout beside the same main.
            let mut same = Rollout::new(&ep, main, RolloutConfig { helper: HelperKind::HpRg, ..Default::default() }).unwrap();
            let recs = same.run();
            assert_eq!((s.state().step, s.state().hash_hex()), (same.state().step, same.state().hash_hex()), "{} beside {main}", t.episode.id);
            // The step records: the person's action in the helper column, the main's in the main's.
            for (i, rec) in s.history().iter().enumerate() {
                let want = chosen.iter().find(|(at, _)| *at == i as u32).map_or(nopa::world::Action::Noop, |c| c.1);
                assert_eq!(rec.actions[1], want, "step {}", i + 1);
                assert_eq!(rec.actions, recs[i].actions);
                assert!(i as u32 >= WARMUP || rec.actions[1] == nopa::world::Action::Noop);
            }
            let mut guesses = Vec::new();
            for at in [10u32, 40] {
                if at <= s.state().step {
                    let g: Guess = nopa::study::guess(&ep.scene, &ep.goal, at, Goal { preds: vec![ep.goal.preds[0]] }).unwrap();
                    if at == 10 {
                        f1_at_10.push(g.f1);
                    }
                    guesses.push(nopa::study::GuessAt { step: g.step, goal: g.goal });
                }
            }
            // The rows as the page stores them, made by Rust from the session.
            assert_eq!(step_rows.len(), s.history().len());
            rows.extend(step_rows);
            let times: nopa::study::TrialTimes = serde_json::from_value(serde_json::json!({"started_at": 1.7e12 + 1e6 * (10 * n + t.trial_index as u64) as f64, "time_elapsed": 500.0 * s.state().step as f64, "away_ms": 0.0})).unwrap();
            let row = book.trial_row(&s, [("understood".to_string(), Answer::Rating(4 + n as i64 % 3))].into(), guesses, times).unwrap();
            let back = nopa::session::Session::replay(&nopa::session::Recording::parse(&row.recording).unwrap(), None).unwrap();
            assert_eq!(back.state().hash_hex(), s.state().hash_hex(), "the trial's recording replays");
            rows.push(Row::Trial(row));
            let counted = |(len, ok): (u32, bool)| if ok { len as f64 } else { t.max_steps as f64 };
            let person = counted((s.state().step, s.success()));
            let alone = counted(rollout_of(&ep, main, HelperKind::None));
            let nopa = counted(rollout_of(&ep, main, HelperKind::Nopa));
            assert!(cells.insert((t.condition.clone(), t.episode.id.clone()), (person, alone, nopa)).is_none(), "one trial per cell");
        }
    }
    assert_eq!(cells.len(), 8);
    let dir = std::env::temp_dir().join(format!("nopa-analyze-seat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, json) = (dir.join("a.csv"), dir.join("b.json"));
    let half = rows.len() / 2;
    std::fs::write(&csv, to_csv(&rows[..half])).unwrap();
    std::fs::write(&json, serde_json::to_string(&rows[half..]).unwrap()).unwrap();
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_owah"))
        .args(["analyze", csv.to_str().unwrap(), json.to_str().unwrap(), "--out", out.to_str().unwrap(), "--protocol", concat!(env!("CARGO_MANIFEST_DIR"), "/examples/protocols/helper-seat.json")])
        .output()
        .unwrap();
    assert!(run.status.success(), "owah analyze failed: {}", String::from_utf8_lossy(&run.stderr));
    let a: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    let md = std::fs::read_to_string(out.join("analysis.md")).unwrap();
    eprintln!("{md}");
    assert_eq!((a["participants"].as_u64(), a["trials"].as_u64()), (Some(4), Some(8)));
    for cond in ["help_planner", "help_noisy"] {
        let s = &a["helper_seat"][cond];
        assert_eq!(s["trials"], 4, "{cond}");
        // Per episode: person − NOPA = (L_alone / L_person − 1) − (L_alone / L_nopa − 1), from
        // the runs' lengths above.
        let mut diffs = Vec::new();
        for ((c, e), (person, alone, nopa)) in &cells {
            if c != cond {
                continue;
            }
            let want = alone / person - alone / nopa;
            let got = s["minus_nopa_per_episode"][e].as_f64().unwrap_or_else(|| panic!("{cond} {e}: no difference in {s}"));
            assert!((got - want).abs() < 1e-12, "{cond} {e}: {got} ≠ {want}");
            assert_eq!(s["alone_length"][e].as_f64().unwrap(), *alone);
            diffs.push(want);
        }
        assert_eq!(diffs.len(), 4);
        let mean = diffs.iter().sum::<f64>() / 4.0;
        let se = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / 3.0 / 4.0).sqrt();
        assert!((s["minus_nopa"]["mean"].as_f64().unwrap() - mean).abs() < 1e-12);
        assert!((s["minus_nopa"]["se"].as_f64().unwrap() - se).abs() < 1e-12);
        assert!(md.contains(&format!("| {cond} | {} | 4 |", s["main"].as_str().unwrap())), "{md}");
    }
    // Guesses at step 10 in all 8 trials: their mean F1 over both conditions' trials.
    let at10: Vec<f64> = ["help_planner", "help_noisy"].iter().map(|c| a["helper_seat"][c]["guess_f1"]["10"]["mean"].as_f64().unwrap() * 4.0).collect();
    assert!((at10.iter().sum::<f64>() - f1_at_10.iter().sum::<f64>()).abs() < 1e-9, "{at10:?} vs {f1_at_10:?}");
    assert!(md.contains("## The participant as the helper") && md.contains("Goal guesses in `help_noisy`"));
    let _ = std::fs::remove_dir_all(&dir);
}

fn protocol(name: &str) -> Protocol {
    Protocol::parse(&std::fs::read_to_string(format!("{}/examples/protocols/{name}.json", env!("CARGO_MANIFEST_DIR"))).unwrap()).unwrap()
}

fn owner(p: &Protocol) -> nopa::study::Owner {
    nopa::study::Owner { study: p.study_id.clone(), participant: "p-1.x".into(), session: "k7Hq2mZx".into() }
}

fn times(time_elapsed: f64, rt: f64, away_ms: Option<f64>) -> nopa::study::StepTimes {
    nopa::study::StepTimes { time_elapsed, rt, away_ms }
}

fn trial_times() -> nopa::study::TrialTimes {
    serde_json::from_value(serde_json::json!({ "started_at": 1.7e12, "time_elapsed": 9000.5, "away_ms": 1200.0 })).unwrap()
}

/// The rows of a trial come from Rust (`TrialBook`): a step row is the last step the session
/// played, keyed `{study}/{participant}/{session}/{trial_index}/{step}`, with the page's times
/// (rt and the time away rounded to whole ms, as the page rounded them); the helper seat's rows
/// say `role: helper` and carry no decision time (a person decided).
#[test]
fn a_step_row_is_the_last_step_played_with_the_pages_times() {
    use nopa::study::{Role, TrialBook};
    use nopa::world::Action;
    let p = protocol("helper-seat");
    let t = assign(&p, 0).into_iter().find(|t| !t.practice).unwrap();
    let ti = t.trial_index;
    let mut book = TrialBook::new(t, owner(&p)).unwrap();
    let mut s = book.session(&[]).unwrap();
    assert!(book.step_row(&s, 1, times(1.0, 1.0, None)).unwrap_err().contains("no step has been played"));
    s.tick().expect("step 1 (the warm-up)");
    let r = book.step_row(&s, 1, times(1234.5, 812.6, None)).unwrap();
    assert_eq!(r.row_id, format!("helper-seat/p-1.x/k7Hq2mZx/{ti}/1"));
    let rec = &s.history()[0];
    assert_eq!((r.step, r.main_action, r.helper_action, r.hash.as_str()), (1, rec.actions[0], Action::Noop, rec.hash.as_str()));
    assert_eq!((r.time_elapsed, r.rt, r.resumed, r.away_ms), (1234.5, 813.0, false, 0.0));
    assert_eq!((r.role, r.helper_ms, r.belief_top3.len()), (Role::Helper, None, 0));
    s.tick().expect("step 2");
    assert!(book.step_row(&s, 1, times(1.0, 1.0, None)).unwrap_err().contains("the last step played is 2"));
    // The first row after a resume says so, with the time away.
    let r = book.step_row(&s, 2, serde_json::from_str(r#"{"time_elapsed": 70000, "rt": 0, "away_ms": 65000.4}"#).unwrap()).unwrap();
    assert_eq!((r.resumed, r.away_ms, r.rt), (true, 65000.0, 0.0));
    assert!(book.step_row(&s, 2, times(f64::NAN, 0.0, None)).unwrap_err().contains("time_elapsed"));
    let json = serde_json::to_value(Row::Step(r)).unwrap();
    assert_eq!((json["trial_type"].as_str(), json["role"].as_str()), (Some("nopa-step"), Some("helper")));

    // A main-role trial beside NOPA, its helper timed: the decision time and its top 3 hypotheses.
    let pilot = protocol("pilot");
    let t = assign(&pilot, 1).into_iter().find(|t| t.helper == nopa::agents::HelperKind::Nopa).unwrap();
    let mut book = TrialBook::new(t, owner(&pilot)).unwrap();
    let mut s = book.session(&[]).unwrap();
    // A clock that moves 1500 µs each time it is read: each decision (read before and after) takes 1.5 ms.
    static NOW: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    s.set_clock(|| NOW.fetch_add(1500, std::sync::atomic::Ordering::SeqCst) as f64);
    for _ in 0..3 {
        s.choose(Action::Noop).unwrap();
        s.tick().expect("a step");
    }
    let r = book.step_row(&s, 3, times(10.0, 5.0, None)).unwrap();
    assert_eq!(r.helper_ms, Some(1.5), "1500 µs of the helper's decision, in ms");
    assert!(!r.belief_top3.is_empty() && r.belief_top3.len() <= 3, "{:?}", r.belief_top3);
    assert!(r.belief_top3.windows(2).all(|w| w[0].1 >= w[1].1) && r.belief_top3.iter().all(|(_, p)| *p > 0.0 && *p <= 1.0));
    assert!(serde_json::to_value(Row::Step(r)).unwrap().get("role").is_none(), "a main-role row has no role");
}

/// A trial row is written once the episode is over, never before (its recording holds the
/// goal): the answers in the order asked, the recording of the session, and in the helper
/// seat the guesses scored against the goal, F1 = 2c/(T + c) for one true predicate of count
/// c of a goal of T objects (precision 1, recall c/T).
#[test]
fn a_trial_row_waits_for_the_end_and_scores_the_seats_guesses() {
    use nopa::study::{GuessAt, TrialBook};
    use nopa::task::Goal;
    let p = protocol("helper-seat");
    let t = assign(&p, 0).into_iter().find(|t| !t.practice).unwrap();
    let book = TrialBook::new(t.clone(), owner(&p)).unwrap();
    let (s, _) = play_the_helper_seat(&t);
    let goal = t.episode.episode().unwrap().goal.clone();
    let guess = GuessAt { step: 10, goal: Goal { preds: vec![goal.preds[0]] } };
    let answers: indexmap::IndexMap<String, Answer> = [("understood".to_string(), Answer::Rating(5)), ("comments".to_string(), Answer::Text("ok".into()))].into();
    let early = book.session(&s.history().iter().take(5).map(|r| nopa::session::RecordedStep { main: r.actions[0], helper: r.actions[1], hash: r.hash.clone(), belief: None }).collect::<Vec<_>>()).unwrap();
    // Without guesses too: the refusal is the row's, not the scoring's.
    for g in [vec![], vec![guess.clone()]] {
        let e = book.trial_row(&early, answers.clone(), g, trial_times()).unwrap_err();
        assert!(e.starts_with("the trial row is written once the episode is over"), "{e}");
    }
    let row = book.trial_row(&s, answers, vec![guess], trial_times()).unwrap();
    let (c, total) = (goal.preds[0].count as f64, goal.preds.iter().map(|p| p.count as f64).sum::<f64>());
    assert_eq!(row.guesses().len(), 1);
    assert!((row.guesses()[0].f1 - 2.0 * c / (total + c)).abs() < 1e-12, "{} vs 2·{c}/({total} + {c})", row.guesses()[0].f1);
    // A helper-seat row always says its seed and its guesses, 0 and none included.
    assert_eq!(row.rollout_seed, Some(t.rollout_seed));
    assert_eq!((row.length, row.success, row.hash.clone()), (s.state().step, s.success(), s.state().hash_hex()));
    assert_eq!(row.recording, serde_json::to_string(&s.recording().unwrap()).unwrap());
    assert_eq!((row.row_id.as_str(), row.main, row.started_at, row.time_elapsed, row.away_ms), (format!("helper-seat/p-1.x/k7Hq2mZx/{}/trial", t.trial_index).as_str(), t.main, 1.7e12, 9000.5, 1200.0));
    let text = serde_json::to_string(&Row::Trial(row)).unwrap();
    assert!(text.contains(r#""answers":{"understood":5,"comments":"ok"}"#), "the answers in the order asked: {text}");
}

/// The plugin's data: at the end as the trial row's, and for a trial that stopped early the
/// step rows made with those after the first `handed` named unsaved; a helper-seat trial that
/// stopped early carries no recording and its guesses unscored.
#[test]
fn the_plugins_data_of_a_stopped_seat_trial_hold_nothing_of_the_goal() {
    use nopa::study::{GuessAt, StepTimes, TrialBook};
    use nopa::task::Goal;
    use nopa::world::Action;
    let p = protocol("helper-seat");
    let t = assign(&p, 0).into_iter().find(|t| !t.practice).unwrap();
    let goal = t.episode.episode().unwrap().goal.clone();
    let guess = GuessAt { step: 3, goal: Goal { preds: vec![goal.preds[0]] } };
    let mut book = TrialBook::new(t.clone(), owner(&p)).unwrap();
    let mut s = book.session(&[]).unwrap();
    for k in 1..=4u32 {
        if s.state().step >= nopa::task::WARMUP {
            s.choose_helper(Action::Noop).unwrap();
        }
        s.tick().expect("a step");
        book.step_row(&s, k, StepTimes { time_elapsed: k as f64, rt: 0.0, away_ms: None }).unwrap();
    }
    let d = book.trial_data(&s, 3, Some("on_step failed".into()), vec![guess.clone()]).unwrap();
    assert_eq!((d.recording.as_str(), d.length, d.success), ("", 4, false));
    assert_eq!((d.steps.len(), d.unsaved_steps.clone(), d.error.as_deref()), (4, vec![4], Some("on_step failed")));
    assert_eq!((d.guesses.clone(), d.unscored_guesses.clone()), (Some(Vec::new()), Some(vec![guess.clone()])));
    let v = serde_json::to_value(&d).unwrap();
    assert_eq!((v["role"].as_str(), v["rollout_seed"].as_u64()), (Some("helper"), Some(t.rollout_seed)));
    // Played to its end: the recording and the guesses scored, nothing unscored.
    let (end, _) = play_the_helper_seat(&t);
    let d = book.trial_data(&end, 4, None, vec![guess]).unwrap();
    assert!(d.recording.contains("nopa-recording/1") && d.unscored_guesses.is_none());
    assert_eq!(d.guesses.map(|g| g.len()), Some(1));
    // A main-role trial stopped early keeps its recording (the participant knew the goal) and
    // has none of the seat's fields.
    let pilot = protocol("pilot");
    let t = assign(&pilot, 0).into_iter().find(|t| !t.practice).unwrap();
    let book = TrialBook::new(t, owner(&pilot)).unwrap();
    let s = book.session(&[]).unwrap();
    let v = serde_json::to_value(book.trial_data(&s, 0, Some("stopped".into()), Vec::new()).unwrap()).unwrap();
    assert!(v["recording"].as_str().unwrap().contains("nopa-recording/1"));
    for k in ["role", "main", "rollout_seed", "guesses", "unscored_guesses"] {
        assert!(v.get(k).is_none(), "{k} in a main-role trial's data");
    }
}

#[test]
fn a_trials_owner_is_refused_for_ids_a_row_key_cannot_carry() {
    use nopa::study::{Owner, TrialBook};
    let p = protocol("pilot");
    let t = assign(&p, 0).remove(0);
    let ok = owner(&p);
    assert!(TrialBook::new(t.clone(), Owner { session: String::new(), ..ok.clone() }).is_ok(), "a participant who started before sessions");
    for (bad, field) in [(Owner { participant: "a/b".into(), ..ok.clone() }, "participant"), (Owner { session: "short".into(), ..ok.clone() }, "session"), (Owner { study: String::new(), ..ok }, "study")] {
        let e = TrialBook::new(t.clone(), bad).unwrap_err();
        assert!(e.starts_with(field), "{e}");
    }
}
