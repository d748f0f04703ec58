//! Balanced assignment, as psiTurk does it: the next participant gets a least-filled slot,
//! counting the sessions that completed plus those that started within a cut-off (a
//! session that started long ago and never finished gives its slot back). One rule for
//! every place that keeps the counts: `owah collect`'s database, JATOS's batch session
//! (the page, through the wasm facade).
//!
//! A slot is a participant number of the Latin square, taken modulo its period lcm(C, E)
//! (conditions C, episodes E): numbers a period apart play the same sequence, and the
//! slots 0…E−1 cover every (episode, condition) cell of each block once (see
//! [`super::assign`]). Ties go to the lowest slot, so participants fill 0, 1, 2, … in
//! order, which is what makes E consecutive participants cover every cell.

use super::protocol::{Protocol, Repeats};
#[cfg(test)]
use super::protocol::Assignment;
use serde::{Deserialize, Serialize};

/// A session as the counts keep it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct SlotEntry {
    pub participant: String,
    pub session: String,
    pub slot: u32,
    /// Unix ms when the slot was given.
    pub started_at: f64,
    /// The session reached the debrief.
    pub complete: bool,
}

pub use super::protocol::DEFAULT_CUTOFF_MINUTES;

/// How many sessions hold each slot now: complete ones, and incomplete ones that
/// started less than `cutoff_ms` before `now_ms`.
pub fn slot_counts(slots: u32, entries: &[SlotEntry], now_ms: f64, cutoff_ms: f64) -> Vec<u32> {
    let mut n = vec![0u32; slots as usize];
    for e in entries {
        if (e.slot as usize) < n.len() && (e.complete || now_ms - e.started_at < cutoff_ms) {
            n[e.slot as usize] += 1;
        }
    }
    n
}

/// The slot for the next participant: the least-filled, the lowest of those on a tie.
pub fn next_slot(slots: u32, entries: &[SlotEntry], now_ms: f64, cutoff_ms: f64) -> u32 {
    let n = slot_counts(slots, entries, now_ms, cutoff_ms);
    n.iter().enumerate().min_by_key(|(i, c)| (**c, *i)).map_or(0, |(i, _)| i as u32)
}

/// What a new session of a participant who already has sessions elsewhere may do, by
/// the protocol's [`Repeats`] rule (the analysis applies the same one afterwards).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// No other session, or one that the rule lets this one replace.
    Go,
    /// Another session completed: this one would be left out of the analysis.
    AlreadyComplete,
    /// Another session is under way and the rule leaves out participants with two: go on there.
    ContinueThere,
}

/// The verdict for a participant whose other sessions are `others` (`complete` each).
pub fn second_session(repeats: Repeats, others: &[bool]) -> Verdict {
    match (repeats, others.iter().any(|c| *c), others.is_empty()) {
        (_, _, true) => Verdict::Go,
        (_, true, _) => Verdict::AlreadyComplete,
        // first_complete: a session that never finished does not count, so this one may be the first complete.
        (Repeats::FirstComplete, false, false) => Verdict::Go,
        (Repeats::Exclude, false, false) => Verdict::ContinueThere,
    }
}

impl Protocol {
    /// How participants get their row, in words for `owah protocol check` and the
    /// researcher's page: exact balance needs a server or JATOS; a hash balances only in
    /// expectation, with the chance that a study of S, 2S, 4S participants uses every row.
    pub fn assignment_note(&self) -> String {
        let Some(s) = self.slots() else {
            return "assignment: a seeded shuffle per participant (conditions balanced within each participant; nothing to balance across them)".into();
        };
        if s == 1 {
            return "assignment: one row (one condition and one episode cycle): every participant plays the same sequence, nothing to balance".into();
        }
        let jatos = self.sinks.iter().any(|k| matches!(k, super::protocol::Sink::Jatos));
        if let Some(a) = &self.assign {
            return format!("assignment: balanced by the server at {} (the least-filled of {s} rows; a session that does not complete holds its row for {} minutes)", a.url, a.cutoff_minutes);
        }
        let pct = |k: u32| format!("{:.1} %", 100.0 * hash_coverage(s, k));
        let hash = format!(
            "a hash of the participant id picks one of {s} rows, so it balances only in expectation: {s} participants use every row with probability {} ({}: {}, {}: {}). For exact balance add \"assign\" (owah collect serves it), run inside JATOS, or give each link its own n=",
            pct(s), 2 * s, pct(2 * s), 4 * s, pct(4 * s)
        );
        if jatos {
            format!("assignment: inside JATOS, balanced through the batch session (the least-filled of {s} rows); outside JATOS {hash}")
        } else {
            format!("assignment: {hash}")
        }
    }
}

/// P(k participants numbered by a uniform hash cover all `slots` slots): the chance that
/// hash assignment fills every Latin-square row at least once (inclusion–exclusion).
pub fn hash_coverage(slots: u32, k: u32) -> f64 {
    let s = slots as f64;
    let mut p = 0.0;
    let mut binom = 1.0;
    for j in 0..=slots {
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        p += sign * binom * ((s - j as f64) / s).powi(k as i32);
        binom = binom * (s - j as f64) / (j as f64 + 1.0);
    }
    p.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(slot: u32, started_at: f64, complete: bool) -> SlotEntry {
        SlotEntry { participant: format!("p{slot}-{started_at}"), session: "s".repeat(8), slot, started_at, complete }
    }

    #[test]
    fn the_period_of_the_latin_square() {
        let p = |c: usize, e: usize| {
            let v = serde_json::json!({
                "format": super::super::PROTOCOL_FORMAT, "study_id": "s", "consent": "c", "debrief": "d", "trials_per_participant": 1,
                "episodes": (0..e).map(|i| serde_json::json!({"test": i})).collect::<Vec<_>>(),
                "conditions": (0..c).map(|i| serde_json::json!({"key": format!("c{i}"), "helper": "none"})).collect::<Vec<_>>(),
            });
            Protocol::parse(&v.to_string()).unwrap()
        };
        // The pilot: 4 × 4 → 4 slots; the paper: 4 conditions × 10 episodes → lcm 20.
        assert_eq!(p(4, 4).slots(), Some(4));
        assert_eq!(p(4, 10).slots(), Some(20));
        assert_eq!(p(3, 7).slots(), Some(21));
        let mut s = p(4, 10);
        s.assignment = Assignment::Seeded { seed: 1 };
        assert_eq!(s.slots(), None);
        // A protocol built in code, never validated, with no conditions: no rows, not Some(0).
        let mut s = p(4, 10);
        s.conditions.clear();
        assert_eq!(s.slots(), None);
        let mut s = p(4, 10);
        s.episodes.clear();
        assert_eq!(s.slots(), None);
    }

    #[test]
    fn least_filled_lowest_first_with_the_cut_off() {
        let min = 60_000.0;
        let now = 100.0 * min;
        assert_eq!(next_slot(4, &[], now, 30.0 * min), 0);
        // Slots 0 and 1 held (complete, and started 10 minutes ago): 2 is next.
        let e = vec![entry(0, 0.0, true), entry(1, now - 10.0 * min, false)];
        assert_eq!(slot_counts(4, &e, now, 30.0 * min), vec![1, 1, 0, 0]);
        assert_eq!(next_slot(4, &e, now, 30.0 * min), 2);
        // Slot 1's session started 40 minutes ago and never finished: its slot is free again.
        let e = vec![entry(0, 0.0, true), entry(1, now - 40.0 * min, false), entry(2, now, false), entry(3, now, false)];
        assert_eq!(slot_counts(4, &e, now, 30.0 * min), vec![1, 0, 1, 1]);
        assert_eq!(next_slot(4, &e, now, 30.0 * min), 1);
        // Entries of a slot outside the range (a changed protocol) are not counted.
        assert_eq!(slot_counts(2, &[entry(5, now, true), entry(2, now, true)], now, 1.0), vec![0, 0]);
        // Exactly the cut-off old: no longer held (it holds for less than the cut-off).
        assert_eq!(slot_counts(2, &[entry(1, now - 30.0 * min, false)], now, 30.0 * min), vec![0, 0]);
        assert_eq!(slot_counts(2, &[entry(1, now - 30.0 * min + 1.0, false)], now, 30.0 * min), vec![0, 1]);
    }

    #[test]
    fn eight_participants_in_turn_use_every_row_twice() {
        let mut e = Vec::new();
        for k in 0..8 {
            let s = next_slot(4, &e, k as f64, 1e9);
            e.push(entry(s, k as f64, false));
        }
        let slots: Vec<u32> = e.iter().map(|x| x.slot).collect();
        assert_eq!(slots, vec![0, 1, 2, 3, 0, 1, 2, 3]);
    }

    #[test]
    fn a_second_session_follows_the_repeats_rule() {
        use Repeats::*;
        assert_eq!(second_session(FirstComplete, &[]), Verdict::Go);
        assert_eq!(second_session(FirstComplete, &[false]), Verdict::Go);
        assert_eq!(second_session(FirstComplete, &[false, true]), Verdict::AlreadyComplete);
        assert_eq!(second_session(Exclude, &[false]), Verdict::ContinueThere);
        assert_eq!(second_session(Exclude, &[true]), Verdict::AlreadyComplete);
        assert_eq!(second_session(Exclude, &[]), Verdict::Go);
    }

    #[test]
    fn the_note_says_how_rows_are_given() {
        let mut p = Protocol::parse(include_str!("../../examples/protocols/pilot.json")).unwrap();
        let n = p.assignment_note();
        assert!(n.contains("only in expectation") && n.contains("4 participants use every row with probability 9.4 %"), "{n}");
        p.assign = Some(super::super::AssignServer { url: "/assign".into(), cutoff_minutes: 30 });
        assert!(p.assignment_note().contains("balanced by the server at /assign"));
        p.assign = None;
        p.sinks.push(super::super::Sink::Jatos);
        assert!(p.assignment_note().starts_with("assignment: inside JATOS, balanced"));
    }

    #[test]
    fn hash_coverage_by_hand() {
        // 4 ids over 4 rows: 4!/4^4 = 24/256 = 9.375 % (the figure measured on the page).
        assert!((hash_coverage(4, 4) - 0.09375).abs() < 1e-12);
        // 2 rows, 3 ids: 1 − 2·(1/2)^3 = 0.75.
        assert!((hash_coverage(2, 3) - 0.75).abs() < 1e-12);
        assert_eq!(hash_coverage(4, 3), 0.0);
        assert_eq!(hash_coverage(1, 1), 1.0);
    }
}
