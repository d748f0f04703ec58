//! The guided lessons (www/lessons/) replay their recordings exactly: every step's
//! helper action and state hash, and the steps each part points at exist. A change of
//! a helper's behaviour that would break a lesson on the page fails here, naming the step.

use nopa::session::{Recording, Session};
use serde_json::Value;

#[test]
fn every_lesson_replays_its_recording_to_the_end() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("www/lessons");
    let index: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).unwrap()).unwrap();
    let lessons = index["lessons"].as_array().expect("index.json lists lessons");
    assert!(lessons.len() >= 4, "at least four lessons");
    for l in lessons {
        let id = l["id"].as_str().unwrap();
        let lesson: Value = serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{id}.json"))).unwrap()).unwrap();
        let file = lesson["recording"].as_str().unwrap();
        let rec: Recording = serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap_or_else(|e| panic!("{id}: {file}: {e}"));
        // Recordings pin every setting, so a new default cannot change what they show.
        assert!(rec.options.set_keys().len() >= 11, "{id}: {file} must pin the helper's settings: {:?}", rec.options);
        let s = Session::replay(&rec, None).unwrap_or_else(|e| panic!("lesson {id}: {e}"));
        assert_eq!(s.history().len(), rec.steps.len());
        for part in lesson["parts"].as_array().unwrap() {
            let step = part["step"].as_u64().unwrap() as usize;
            assert!(step <= rec.steps.len(), "{id}: a part points at step {step} of {}", rec.steps.len());
        }
    }
}
