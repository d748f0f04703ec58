//! A study's calls that need no game (`www/core/study.ts`): a protocol read and checked, the
//! collectors a page's CSP blocks, balanced slots, a participant's sequence, a jsPsych
//! trial's parameters, rows as CSV. The same Rust code as `owah protocol` and `owah analyze`.

use super::{err, from_json, to_js};
use crate::study::{balance, Protocol};
use wasm_bindgen::prelude::*;

fn protocol(json: &str) -> Result<Protocol, JsError> {
    Protocol::parse(json).map_err(err)
}

/// Reads and validates a study protocol (the same code as `owah protocol check`);
/// returns `{protocol, consent_html, instructions_html, debrief_html, slots,
/// assignment_note}` (the texts as safe HTML, from Markdown or whitelisted HTML) or throws
/// "protocol: FIELD: why".
#[wasm_bindgen(js_name = rawProtocol)]
pub fn raw_protocol(json: &str) -> Result<JsValue, JsError> {
    let p = protocol(json)?;
    let instructions: Vec<(String, String)> = p.instructions.iter().map(|i| (i.title.clone(), p.html(&i.body))).collect();
    to_js(&serde_json::json!({
        "consent_html": p.html(&p.consent),
        "instructions_html": instructions,
        "debrief_html": p.html(&p.debrief),
        "slots": p.slots(),
        "assignment_note": p.assignment_note(),
        "protocol": p,
    }))
}

/// Each collector of the protocol (POST sinks, assign server) that the page at
/// `page_origin` could not reach under its Content-Security-Policy `policy`, named with
/// its field and origin; empty when all can.
#[wasm_bindgen(js_name = rawBlockedCollectors)]
pub fn raw_blocked_collectors(protocol_json: &str, policy: &str, page_origin: &str) -> Result<Vec<String>, JsError> {
    Ok(protocol(protocol_json)?.blocked_collectors(policy, page_origin))
}

/// The slot (participant number) for a new participant from the counts kept in JATOS's
/// batch session (`entries`: a JSON array of `SlotEntry`), by the protocol's cut-off.
#[wasm_bindgen(js_name = rawNextSlot)]
pub fn raw_next_slot(protocol_json: &str, entries: &str, now_ms: f64) -> Result<u32, JsError> {
    let p = protocol(protocol_json)?;
    let slots = p.slots().ok_or_else(|| err("the seeded scheme has no rows to balance"))?;
    let entries: Vec<balance::SlotEntry> = from_json(entries, "the batch session's counts")?;
    let cutoff = p.assign.as_ref().map_or(balance::DEFAULT_CUTOFF_MINUTES, |a| a.cutoff_minutes);
    Ok(balance::next_slot(slots, &entries, now_ms, cutoff as f64 * 60_000.0))
}

/// What a new session may do when the participant has other sessions (`others`: a JSON
/// array of their `complete` flags), by the protocol's `repeats` rule.
#[wasm_bindgen(js_name = rawSecondSession)]
pub fn raw_second_session(protocol_json: &str, others: &str) -> Result<JsValue, JsError> {
    let p = protocol(protocol_json)?;
    let others: Vec<bool> = from_json(others, "others")?;
    to_js(&balance::second_session(p.repeats, &others))
}

/// The debrief's completion link with its `{NAME}` fields filled from the study link's
/// query parameters (`query`: a JSON array of `[name, value]`); `null` when the protocol
/// has none; throws naming a field the link does not carry.
#[wasm_bindgen(js_name = rawCompletionLink)]
pub fn raw_completion_link(protocol_json: &str, query: &str) -> Result<Option<String>, JsError> {
    let p = protocol(protocol_json)?;
    let pairs: Vec<(String, String)> = from_json(query, "query")?;
    // The first value of a parameter given twice, as URLSearchParams.get reads it.
    let mut params = std::collections::BTreeMap::new();
    for (k, v) in pairs {
        params.entry(k).or_insert(v);
    }
    p.completion.map(|c| c.link(&params)).transpose().map_err(err)
}

/// A participant's sequence: `{participant, number, trials: TrialPlan[]}`. `id` is taken
/// as given or refused (the error says why); `number` overrides the one derived from it.
#[wasm_bindgen(js_name = rawAssign)]
pub fn raw_assign(protocol_json: &str, id: &str, number: Option<f64>) -> Result<JsValue, JsError> {
    let p = protocol(protocol_json)?;
    let participant = crate::study::sanitize_participant(id).map_err(err)?;
    let n = match number {
        Some(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 4_294_967_296.0 => x as u64,
        Some(x) => return Err(err(format!("participant number {x}: use a whole number from 0 to 4294967295"))),
        None => crate::study::participant_number(&participant),
    };
    to_js(&serde_json::json!({ "participant": participant, "number": n, "trials": crate::study::assign(&p, n) }))
}

/// A jsPsych trial's parameters (JSON) checked and read into the `TrialPlan` that
/// `RawGame.forTrial` or `RawSeat.forTrial` starts; throws "jsPsychOwah: parameter 'NAME': why".
#[wasm_bindgen(js_name = rawTrialPlan)]
pub fn raw_trial_plan(params: &str, trial_index: u32) -> Result<JsValue, JsError> {
    to_js(&crate::study::trial_params::trial_plan(params, trial_index).map_err(err)?)
}

/// Rows (a JSON array of `Row`) as CSV with jsPsych-style columns.
#[wasm_bindgen(js_name = rawRowsCsv)]
pub fn raw_rows_csv(rows_json: &str) -> Result<String, JsError> {
    let rows: Vec<crate::study::Row> = from_json(rows_json, "rows")?;
    Ok(crate::study::to_csv(&rows))
}
