//! Exported recordings replay exactly, survive a JavaScript JSON round trip, and say
//! which step differs when they do not.

use nopa::agents::HelperKind;
use nopa::session::{Recording, Session};
use nopa::task::{Episode, TaskType};
use nopa::world::canonical;

fn played(steps: usize) -> Session {
    let apt = canonical::canonical(0).expect("apartment 0");
    let ep = Episode::sample(&apt, Some(0), TaskType::SetupTable, 1).expect("episode");
    let mut s = Session::with_options(ep, HelperKind::Nopa, 3, Default::default()).expect("session");
    s.set_autopilot(true);
    for _ in 0..steps {
        s.tick();
    }
    s
}

/// What `JSON.parse` then `JSON.stringify` does to a file: every number becomes an f64.
fn through_javascript(json: &str) -> String {
    fn f64ify(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Number(n) => {
                let x = n.as_f64().expect("a number");
                *v = serde_json::Number::from_f64(x).map(|n| if x.fract() == 0.0 && x.abs() < 9.0e15 { serde_json::json!(x as i64) } else { serde_json::Value::Number(n) }).unwrap_or_default();
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(f64ify),
            serde_json::Value::Object(o) => o.values_mut().for_each(f64ify),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_str(json).expect("valid JSON");
    f64ify(&mut v);
    v.to_string()
}

#[test]
fn a_recording_replays_to_the_same_hashes_even_after_javascript_resaves_it() {
    let s = played(25);
    let rec = s.recording().expect("recording");
    assert_eq!(rec.steps.len(), 25);
    assert!(rec.steps.iter().skip(3).any(|st| st.belief.is_some()), "NOPA's belief is summarised per step");
    let json = through_javascript(&serde_json::to_string(&rec).expect("serialises"));
    let back: Recording = serde_json::from_str(&json).expect("parses");
    let r = Session::replay(&back, None).expect("replays");
    assert_eq!(r.state().hash_hex(), s.state().hash_hex());
    assert_eq!(r.history().len(), 25);
    // Stepping back: replaying all but the last step lands on the step before.
    let b = Session::replay(&back, Some(24)).expect("replays part");
    assert_eq!(b.state().hash_hex(), s.history()[23].hash);
}

#[test]
fn a_tampered_recording_names_the_step_that_differs() {
    let mut rec = played(12).recording().expect("recording");
    rec.steps[6].hash = "0000000000000000".into();
    let err = Session::replay(&rec, None).err().expect("must fail");
    assert!(err.contains("step 7") && err.contains("hash"), "{err}");
    let mut rec = played(5).recording().expect("recording");
    rec.format = "something else".into();
    assert!(Session::replay(&rec, None).err().expect("must fail").contains("format"));
    assert!(serde_json::from_str::<Recording>("{\"format\": \"nopa-recording/1\"}").is_err(), "missing fields are an error");
}

#[test]
fn the_event_log_says_what_the_helper_did_and_how_many_hypotheses_back_it() {
    let s = played(40);
    let log = s.log();
    let grab = log.iter().find(|e| e.text.starts_with("Helper grabbed the ")).expect("NOPA grabbed something in 40 steps");
    assert!(grab.text.contains(" % of its hypotheses need"), "{}", grab.text);
    assert!(log.windows(2).all(|w| w[0].step <= w[1].step), "in step order");
    assert_eq!(s.f1_series().len(), s.history().len(), "one F1 per step");
    let b = s.belief_view().expect("NOPA has a belief");
    assert!(b.posterior.windows(2).all(|w| w[0].p >= w[1].p), "best first");
    assert!(b.particles.iter().filter(|p| !p.alive).all(|p| p.rejected_by.is_some()), "rejected ones say by what");
}

/// The view's goal parts list the objects still missing (what the page's G key visits):
/// the objects of the part's class that are not in place. Worked on the fridge episode, in
/// which no object starts in the fridge: at first every object of a goal class is missing;
/// one put in the fridge leaves the list.
#[test]
fn goal_parts_list_the_objects_not_in_place() {
    use nopa::world::{Action, Placement};
    let apt = canonical::canonical(3).unwrap();
    let ep = Episode::sample(&apt, Some(3), TaskType::PutFridge, 10056).unwrap();
    let mut s = Session::with_options(ep.clone(), HelperKind::None, 1, Default::default()).unwrap();
    let v = s.view();
    for g in &v.goal {
        let of_class: Vec<u16> = v.scene.objects.iter().filter(|o| o.class == g.class).map(|o| o.id).collect();
        assert!(!of_class.is_empty());
        assert_eq!(g.missing, of_class, "{}: nothing is in the fridge yet", g.text);
    }
    // Carry one object of the first part into the fridge, through the session as a player would.
    let (obj, fridge) = (v.goal[0].missing[0], v.goal[0].furniture);
    let o = nopa::world::ObjId(obj);
    let f = nopa::world::FurnId(fridge);
    for a in [Action::Walktowards { target: nopa::world::Target::Object(o) }, Action::Grab { obj: o }, Action::Walktowards { target: nopa::world::Target::Furniture(f) }, Action::Open { furniture: f }, Action::Putin { obj: o, furniture: f }] {
        s.choose(a).unwrap();
        while s.tick().is_some() && s.view().scene.busy {}
    }
    assert_eq!(s.state().objects[obj as usize], Placement::In(f), "the object is in the fridge");
    let v = s.view();
    assert!(!v.goal[0].missing.contains(&obj), "{:?}", v.goal[0].missing);
    assert_eq!(v.goal[0].missing.len() + 1, v.scene.objects.iter().filter(|o| o.class == v.goal[0].class).count());
}

#[test]
fn a_file_that_is_no_recording_says_what_it_is() {
    use nopa::session::Recording;
    let e = Recording::parse("GIF89a\u{1}\u{0}garbage").unwrap_err();
    assert!(e.starts_with("this file is not a nopa recording: it is not JSON ("), "{e}");
    let e = Recording::parse(r#"{"apartment": 3, "task": "setup_table"}"#).unwrap_err();
    assert!(e.contains("JSON but not a nopa recording") && e.contains("nopa-recording/1"), "{e}");
    let e = Recording::parse(r#"{"format": "nopa-recording/0"}"#).unwrap_err();
    assert!(e.contains("format 'nopa-recording/0' is not 'nopa-recording/1'"), "{e}");
    // The right format with a field missing: serde names it.
    let e = Recording::parse(r#"{"format": "nopa-recording/1"}"#).unwrap_err();
    assert!(e.starts_with("recording: missing field"), "{e}");
    // A real one reads back.
    let json = serde_json::to_string(&played(3).recording().unwrap()).unwrap();
    assert_eq!(Recording::parse(&json).unwrap().steps.len(), 3);
}
