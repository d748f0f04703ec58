//! Which trial rows `owah analyze` uses: one row per `row_id` (sinks may deliver a row more
//! than once), and one session per participant. A participant who started the study in two
//! browsers played some trials twice; the protocol's [`Repeats`] says which session counts.

use super::protocol::Repeats;
use super::rows::{is_session_id, TrialRow};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// A participant some or all of whose sessions were left out, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Exclusion {
    pub study: String,
    pub participant: String,
    pub sessions_dropped: Vec<String>,
    /// `None` when the whole participant was left out.
    pub kept: Option<String>,
    pub reason: String,
}

/// The rows to analyse.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Test trials of the kept sessions, in input order.
    pub trials: Vec<TrialRow>,
    pub exclusions: Vec<Exclusion>,
    /// `row_id`s that came with different contents (the first one read was kept).
    pub conflicting: Vec<String>,
}

/// Refuses a session id the page cannot have made ("" is an export made before sessions).
pub fn check_session_ids(rows: &[TrialRow]) -> Result<(), String> {
    match rows.iter().find(|t| !t.session.is_empty() && !is_session_id(&t.session)) {
        Some(t) => Err(format!(
            "trial row '{}': session '{}' is not a session id (8–64 letters, digits, '_' or '-'; empty in exports made before sessions)",
            t.row_id, t.session
        )),
        None => Ok(()),
    }
}

/// The first row of each `row_id`, and the ids whose copies differ: those are reported, not
/// silently dropped, since a copy that differs is not a re-delivery.
pub fn dedup(rows: &[TrialRow]) -> (Vec<&TrialRow>, Vec<String>) {
    let mut first: BTreeMap<&str, &TrialRow> = BTreeMap::new();
    let (mut out, mut conflicting) = (Vec::new(), BTreeSet::new());
    for t in rows {
        match first.get(t.row_id.as_str()) {
            None => {
                first.insert(&t.row_id, t);
                out.push(t);
            }
            Some(f) if *f != t => {
                conflicting.insert(t.row_id.clone());
            }
            Some(_) => {}
        }
    }
    (out, conflicting.into_iter().collect())
}

/// One session per participant by `repeats`. A session is complete with test trials for all
/// `trials_per_participant` (without a protocol: as many as the fullest session has).
pub fn select(rows: &[TrialRow], repeats: Repeats, trials_per_participant: Option<u32>) -> Result<Selection, String> {
    check_session_ids(rows)?;
    let (rows, conflicting) = dedup(rows);
    // (study, participant) → session → its rows (practice included: starting again is a
    // repeat even before the first test trial). By study too: one Prolific id in two
    // studies of an export is two people's worth of sessions, not a repeat.
    let mut by: BTreeMap<(&str, &str), BTreeMap<&str, Vec<&TrialRow>>> = BTreeMap::new();
    for t in &rows {
        by.entry((&t.study, &t.participant)).or_default().entry(&t.session).or_default().push(t);
    }
    let tests = |v: &[&TrialRow]| v.iter().filter(|t| !t.practice).map(|t| t.trial_index).collect::<BTreeSet<_>>().len();
    let target = match trials_per_participant {
        Some(n) => n as usize,
        None => by.values().flat_map(|s| s.values()).map(|v| tests(v)).max().unwrap_or(0),
    };
    let mut kept: BTreeSet<((&str, &str), &str)> = BTreeSet::new();
    let mut exclusions = Vec::new();
    for (p, sessions) in &by {
        if sessions.len() == 1 {
            kept.extend(sessions.keys().map(|s| (*p, *s)));
            continue;
        }
        // First = the earliest trial start (the participant's clock), then the id.
        let mut order: Vec<(&str, f64)> = sessions.iter().map(|(s, v)| (*s, v.iter().map(|t| t.started_at).fold(f64::INFINITY, f64::min))).collect();
        order.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(b.0)));
        let all: Vec<String> = order.iter().map(|(s, _)| s.to_string()).collect();
        let k = all.len();
        let (keep, reason) = match repeats {
            Repeats::Exclude => (None, format!("{k} sessions: participant left out (repeats: exclude)")),
            Repeats::FirstComplete => match order.iter().find(|(s, _)| tests(&sessions[s]) >= target) {
                Some((s, _)) => (Some(*s), format!("{k} sessions: kept the first complete one (repeats: first_complete)")),
                None => (Some(order[0].0), format!("{k} sessions, none complete ({target} test trials): kept the first one (repeats: first_complete)")),
            },
        };
        kept.extend(keep.map(|s| (*p, s)));
        exclusions.push(Exclusion {
            study: p.0.to_string(),
            participant: p.1.to_string(),
            sessions_dropped: all.into_iter().filter(|s| Some(s.as_str()) != keep).collect(),
            kept: keep.map(str::to_string),
            reason,
        });
    }
    let trials = rows.into_iter().filter(|t| !t.practice && kept.contains(&((t.study.as_str(), t.participant.as_str()), t.session.as_str()))).cloned().collect();
    Ok(Selection { trials, exclusions, conflicting })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agents::HelperKind;

    fn t(p: &str, session: &str, index: u32, started_at: f64) -> TrialRow {
        TrialRow {
            row_id: crate::study::row_id("s", p, session, index, None), study: "s".into(), participant: p.into(), session: session.into(), trial_index: index,
            practice: index == 0, episode: format!("test:{index}"), condition: "alone".into(), helper: HelperKind::None, length: 10, success: true, max_steps: 100,
            started_at, time_elapsed: 0.0, away_ms: 0.0, answers: Default::default(), hash: String::new(), recording: String::new(),
            role: Default::default(), main: None, rollout_seed: None, guesses: None,
        }
    }

    fn sessions_of(s: &Selection, p: &str) -> BTreeSet<String> {
        s.trials.iter().filter(|t| t.participant == p).map(|t| t.session.clone()).collect()
    }

    #[test]
    fn one_id_in_two_studies_is_no_repeat() {
        // The same Prolific id took part in study "s" and in study "other": one session each.
        let mut other = vec![t("p1", "sessionB", 1, 9.0), t("p1", "sessionB", 2, 9.0)];
        for r in &mut other {
            r.study = "other".into();
            r.row_id = crate::study::row_id("other", "p1", "sessionB", r.trial_index, None);
        }
        let rows: Vec<TrialRow> = [t("p1", "sessionA", 1, 1.0), t("p1", "sessionA", 2, 1.0)].into_iter().chain(other).collect();
        for repeats in [Repeats::FirstComplete, Repeats::Exclude] {
            let sel = select(&rows, repeats, Some(2)).unwrap();
            assert!(sel.exclusions.is_empty(), "{:?}", sel.exclusions);
            assert_eq!(sel.trials.len(), 4);
        }
    }

    #[test]
    fn the_first_complete_session_is_kept_even_when_another_started_earlier() {
        // p1: "earlier1" started at 1 with 1 of 2 test trials; "later002" at 5 with both → later002.
        // p2: one session, no exclusion. p3: neither complete → the earliest, "aaaaaaa3" (at 3).
        let rows = vec![
            t("p1", "earlier1", 0, 1.0), t("p1", "earlier1", 1, 2.0), t("p1", "later002", 1, 5.0), t("p1", "later002", 2, 6.0),
            t("p2", "only0002", 1, 1.0), t("p2", "only0002", 2, 2.0),
            t("p3", "zzzzzzz3", 1, 4.0), t("p3", "aaaaaaa3", 2, 3.0),
        ];
        let s = select(&rows, Repeats::FirstComplete, Some(2)).unwrap();
        assert_eq!(sessions_of(&s, "p1"), ["later002".to_string()].into());
        assert_eq!(sessions_of(&s, "p2"), ["only0002".to_string()].into());
        assert_eq!(sessions_of(&s, "p3"), ["aaaaaaa3".to_string()].into());
        // The practice row of earlier1 is never a trial to analyse: 2 + 2 + 1 test rows.
        assert_eq!(s.trials.len(), 5);
        assert_eq!(
            s.exclusions,
            vec![
                Exclusion { study: "s".into(), participant: "p1".into(), sessions_dropped: vec!["earlier1".into()], kept: Some("later002".into()), reason: "2 sessions: kept the first complete one (repeats: first_complete)".into() },
                Exclusion { study: "s".into(), participant: "p3".into(), sessions_dropped: vec!["zzzzzzz3".into()], kept: Some("aaaaaaa3".into()), reason: "2 sessions, none complete (2 test trials): kept the first one (repeats: first_complete)".into() },
            ]
        );
    }

    #[test]
    fn ties_in_start_time_go_to_the_smaller_session_id_and_old_exports_are_one_session() {
        // Both complete and both started at 7: "bbbbbbbb" < "cccccccc". The "" rows of p2 (an
        // export made before sessions, started_at 0) are one session: no exclusion.
        let rows = vec![t("p1", "cccccccc", 1, 7.0), t("p1", "bbbbbbbb", 1, 7.0), t("p2", "", 1, 0.0), t("p2", "", 2, 0.0)];
        // Without a protocol, complete = as many test trials as the fullest session (p2's 2):
        // neither p1 session is complete, so the first one is kept by the same order.
        let s = select(&rows, Repeats::FirstComplete, None).unwrap();
        assert_eq!(sessions_of(&s, "p1"), ["bbbbbbbb".to_string()].into());
        assert_eq!(s.exclusions.len(), 1);
        assert!(s.exclusions[0].reason.contains("none complete (2 test trials)"), "{:?}", s.exclusions);
        assert_eq!(sessions_of(&s, "p2"), ["".to_string()].into());
        let s = select(&rows, Repeats::FirstComplete, Some(1)).unwrap();
        assert_eq!(s.exclusions[0].kept.as_deref(), Some("bbbbbbbb"));
        assert_eq!(s.exclusions[0].reason, "2 sessions: kept the first complete one (repeats: first_complete)");
    }

    #[test]
    fn exclude_leaves_the_whole_participant_out() {
        let rows = vec![t("p1", "first001", 1, 1.0), t("p1", "second01", 1, 2.0), t("p2", "only0002", 1, 1.0)];
        let s = select(&rows, Repeats::Exclude, Some(1)).unwrap();
        assert!(s.trials.iter().all(|t| t.participant == "p2"));
        assert_eq!(
            s.exclusions,
            vec![Exclusion { study: "s".into(), participant: "p1".into(), sessions_dropped: vec!["first001".into(), "second01".into()], kept: None, reason: "2 sessions: participant left out (repeats: exclude)".into() }]
        );
    }

    #[test]
    fn a_bad_session_id_names_the_row_and_the_value() {
        let mut r = t("p1", "abcdefgh", 1, 1.0);
        r.session = "no/slash".into();
        let e = select(&[r], Repeats::FirstComplete, None).unwrap_err();
        assert!(e.contains("'s/p1/abcdefgh/1/trial'") && e.contains("session 'no/slash'"), "{e}");
    }

    #[test]
    fn copies_of_a_row_collapse_and_differing_copies_are_reported() {
        let a = t("p1", "abcdefgh", 1, 1.0);
        let mut b = a.clone();
        b.length = 11;
        let c = t("p1", "abcdefgh", 2, 2.0);
        let rows = [a.clone(), a.clone(), b, c.clone(), c];
        let (kept, conflicting) = dedup(&rows);
        assert_eq!(kept.iter().map(|t| t.length).collect::<Vec<_>>(), [10, 10]);
        assert_eq!(conflicting, vec![a.row_id]);
    }
}
