//! Which episode and condition each trial of a participant plays, from the protocol and
//! the participant's number alone (pure: a reload or a second tab gets the same list).
//!
//! Latin square (default), with C conditions, E episodes, T trials, participant p:
//! trial t plays condition c = (p + t) mod C (row p mod C of the cyclic Latin square) on
//! episode e = (p + c + C·⌊t / C⌋) mod E. Every participant plays each episode at most
//! once (the offsets c + C·⌊t / C⌋ are distinct and below E), and any E consecutive
//! participants play every (episode, condition) cell of each block exactly once: the
//! paper's 10 participants × 4 trials cover its 10 episodes × 4 conditions.

use super::protocol::{Assignment, Protocol, ResolvedEpisode, Role};
use crate::agents::{HelperKind, HelperOptions};
use crate::rollout::{MainKind, RolloutConfig};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// One trial of a participant's sequence, as the page starts it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct TrialPlan {
    /// Position in the sequence (the practice, if any, is 0).
    pub trial_index: u32,
    pub practice: bool,
    pub episode: ResolvedEpisode,
    /// The condition's key (data only, never shown).
    pub condition: String,
    pub helper: HelperKind,
    pub options: HelperOptions,
    /// What the participant calls the partner ("your partner", "partner B").
    pub partner: String,
    /// Seeds the rollout (run 0 of `owah eval`, so planner runs compare).
    pub rollout_seed: u64,
    pub max_steps: u32,
    /// The ids of the protocol's questions asked after this trial (each question's `after`).
    pub questions: Vec<String>,
    /// The participant's seat (absent: the main agent).
    #[serde(default, skip_serializing_if = "Role::is_main")]
    pub role: Role,
    /// Helper role: who plays the main agent (`planner`, a noisy main); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub main: Option<MainKind>,
    /// Helper role: ask for goal guesses during the trial (rows' `guesses`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub guess: bool,
}

impl TrialPlan {
    /// Who plays the main agent: the participant (`External`) in the main role, else the
    /// plan's main.
    pub fn main_kind(&self) -> MainKind {
        match self.role {
            Role::Main => MainKind::External,
            Role::Helper => self.main.unwrap_or_default(),
        }
    }

    /// The rollout the trial plays: the plan's helper (main role) or the helper seat played
    /// from outside (helper role), with the trial's rollout seed and step limit.
    pub fn rollout_config(&self) -> RolloutConfig {
        RolloutConfig {
            helper: self.helper,
            seed: self.rollout_seed,
            options: self.options.clone(),
            max_steps: self.max_steps,
            external_helper: self.role == Role::Helper,
            ..Default::default()
        }
    }

    /// The trial's session, as the page starts it.
    pub fn session(&self) -> Result<crate::session::Session, String> {
        let ep = self.episode.episode()?;
        crate::session::Session::start(&ep, self.rollout_config(), self.main_kind()).map_err(|e| e.to_string())
    }
}

/// A participant id as given (URL `PROLIFIC_PID`, `pid`, …): letters, digits, `_`, `-`,
/// `.`, 1–64 characters. Anything else is refused (never altered or replaced).
pub fn sanitize_participant(raw: &str) -> Result<String, String> {
    if super::protocol::is_token(raw, 64) {
        Ok(raw.to_string())
    } else if raw.is_empty() {
        Err("the participant id is empty".into())
    } else if raw.len() > 64 {
        Err(format!("the participant id is {} characters long; at most 64 are accepted", raw.len()))
    } else {
        Err("the participant id may contain only letters, digits, '_', '-' and '.'".into())
    }
}

/// FNV-1a, 64-bit.
pub fn fnv1a64(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The participant's number when none is given: FNV-1a of the id folded to 32 bits (a
/// JavaScript number carries it exactly), so the same id always gets the same row.
pub fn participant_number(id: &str) -> u64 {
    let h = fnv1a64(id);
    (h >> 32) ^ (h & 0xffff_ffff)
}

/// Condition and episode index of every test trial of participant `p`.
pub fn cells(p: u64, conditions: usize, episodes: usize, trials: usize, scheme: Assignment) -> Vec<(usize, usize)> {
    let (c, e) = (conditions as u64, episodes as u64);
    match scheme {
        Assignment::LatinSquare => (0..trials as u64)
            .map(|t| {
                let cond = (p % c + t) % c;
                let ep = (p % e + cond + c * (t / c)) % e;
                (cond as usize, ep as usize)
            })
            .collect(),
        Assignment::Seeded { seed } => {
            let mut rng = rand_pcg::Pcg32::seed_from_u64(crate::world::mix64(seed ^ crate::world::mix64(p)));
            let mut eps: Vec<usize> = (0..episodes).collect();
            for i in 0..trials.min(episodes) {
                let j = rng.random_range(i..episodes);
                eps.swap(i, j);
            }
            // Conditions balanced within the participant: shuffled rounds of all of them.
            let mut conds = Vec::new();
            while conds.len() < trials {
                let mut round: Vec<usize> = (0..conditions).collect();
                for i in (1..round.len()).rev() {
                    round.swap(i, rng.random_range(0..=i));
                }
                conds.extend(round);
            }
            (0..trials).map(|t| (conds[t], eps[t])).collect()
        }
    }
}

/// The participant's whole sequence: the practice (if any), then the test trials.
pub fn assign(p: &Protocol, number: u64) -> Vec<TrialPlan> {
    let eps = p.resolved_episodes();
    let plan = |i: u32, practice: bool, ci: usize, episode: ResolvedEpisode| {
        let c = &p.conditions[ci];
        TrialPlan {
            trial_index: i,
            practice,
            episode,
            condition: c.key.clone(),
            helper: c.helper,
            options: c.options.clone(),
            partner: p.partner_name(ci),
            rollout_seed: 0,
            max_steps: p.max_steps,
            questions: p.questions.iter().filter(|q| q.follows(&c.key, c.alone(), practice)).map(|q| q.id().to_string()).collect(),
            role: c.role,
            main: c.main,
            guess: c.guess,
        }
    };
    let mut out = Vec::new();
    if let Some(pr) = &p.practice {
        if let (Ok(ep), Some((ci, _))) = (super::protocol::resolve(&pr.episode, "practice.episode"), p.condition(&pr.condition)) {
            out.push(plan(0, true, ci, ep));
        }
    }
    for (ci, ei) in cells(number, p.conditions.len(), eps.len(), p.trials_per_participant as usize, p.assignment) {
        out.push(plan(out.len() as u32, false, ci, eps[ei].clone()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_worked_latin_square_rows() {
        // C = 4, E = 10, T = 4 (the paper). Participant 0: conditions 0,1,2,3 on episodes 0,1,2,3.
        let ls = Assignment::LatinSquare;
        assert_eq!(cells(0, 4, 10, 4, ls), vec![(0, 0), (1, 1), (2, 2), (3, 3)]);
        // Participant 1: row 1 → conditions 1,2,3,0; episodes (1 + c) mod 10 → 2,3,4,1.
        assert_eq!(cells(1, 4, 10, 4, ls), vec![(1, 2), (2, 3), (3, 4), (0, 1)]);
        // Participant 9: row 1 → 1,2,3,0; episodes (9 + c) mod 10 → 0,1,2,9.
        assert_eq!(cells(9, 4, 10, 4, ls), vec![(1, 0), (2, 1), (3, 2), (0, 9)]);
        // T > C: the second block shifts by C: p 0, C 2, E 5, T 4 → (0,0),(1,1),(0,2),(1,3).
        assert_eq!(cells(0, 2, 5, 4, ls), vec![(0, 0), (1, 1), (0, 2), (1, 3)]);
    }

    #[test]
    fn ten_participants_cover_every_cell_once_and_no_episode_twice() {
        let mut seen = std::collections::BTreeMap::new();
        for p in 0..10 {
            let c = cells(p, 4, 10, 4, Assignment::LatinSquare);
            let eps: std::collections::BTreeSet<usize> = c.iter().map(|x| x.1).collect();
            assert_eq!(eps.len(), 4, "participant {p} repeats an episode");
            let conds: std::collections::BTreeSet<usize> = c.iter().map(|x| x.0).collect();
            assert_eq!(conds.len(), 4, "participant {p} misses a condition");
            for cell in c {
                *seen.entry(cell).or_insert(0) += 1;
            }
        }
        assert_eq!(seen.len(), 40);
        assert!(seen.values().all(|&n| n == 1));
    }

    #[test]
    fn seeded_is_stable_per_participant_and_never_repeats_an_episode() {
        let s = Assignment::Seeded { seed: 7 };
        for p in [0u64, 1, 12345, u64::MAX] {
            let a = cells(p, 4, 10, 8, s);
            assert_eq!(a, cells(p, 4, 10, 8, s));
            let eps: std::collections::BTreeSet<usize> = a.iter().map(|x| x.1).collect();
            assert_eq!(eps.len(), 8);
            for k in 0..4 {
                assert_eq!(a.iter().filter(|x| x.0 == k).count(), 2, "condition {k} not twice in 8 trials");
            }
        }
        assert_ne!(cells(1, 4, 10, 8, s), cells(2, 4, 10, 8, s));
    }

    #[test]
    fn participant_ids_are_refused_not_altered() {
        assert_eq!(sanitize_participant("5f1a_B-9.x").unwrap(), "5f1a_B-9.x");
        assert!(sanitize_participant("a b").is_err());
        assert!(sanitize_participant("<script>").is_err());
        assert!(sanitize_participant("").is_err());
        assert!(sanitize_participant(&"x".repeat(65)).unwrap_err().contains("65"));
        assert!(sanitize_participant("ü").is_err());
    }

    #[test]
    fn fnv1a_matches_the_reference_values() {
        // FNV-1a 64 test vectors: "" → cbf29ce484222325, "a" → af63dc4c8601ec8c.
        assert_eq!(fnv1a64(""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64("a"), 0xaf63dc4c8601ec8c);
        // Folded: the high word XOR the low word.
        assert_eq!(participant_number(""), 0xcbf29ce4 ^ 0x84222325);
        assert_eq!(participant_number("a"), 0x296230c0);
    }

    #[test]
    fn the_sequence_starts_with_the_practice_and_keeps_the_method_in_the_data() {
        let json = serde_json::json!({
            "format": super::super::PROTOCOL_FORMAT, "study_id": "s", "consent": "c", "debrief": "d",
            "trials_per_participant": 4, "partner": "letters",
            "practice": {"episode": {"apartment": 0, "task": "setup_table", "seed": 1}, "condition": "alone"}
        });
        let p = Protocol::parse(&json.to_string()).unwrap();
        let s = assign(&p, 1);
        assert_eq!(s.len(), 5);
        assert!(s[0].practice && s[0].condition == "alone" && s[0].episode.id == "a0/setup_table/1");
        // Participant 1, first test trial: condition 1 (nopa) on episode index 2 (test 22).
        assert_eq!((s[1].trial_index, s[1].condition.as_str(), s[1].episode.id.as_str()), (1, "nopa", "test:22"));
        assert_eq!(s[1].partner, "partner B");
        assert_eq!(s[1].helper, HelperKind::Nopa);
    }

    #[test]
    fn a_helper_role_condition_plans_the_helper_seat_beside_its_main() {
        let json = serde_json::json!({
            "format": super::super::PROTOCOL_FORMAT, "study_id": "s", "consent": "c", "debrief": "d", "trials_per_participant": 2,
            "episodes": [{"test": 0}, {"test": 1}, {"test": 22}, {"test": 23}],
            "conditions": [{"key": "nopa", "helper": "nopa"}, {"key": "seat", "role": "helper", "main": "human", "guess": true}],
            "questions": [{"kind": "likert", "id": "helpful", "text": "Helpful?", "after": ["partner"]}, {"kind": "text", "id": "solo", "text": "Alone?", "after": ["alone"]}]
        });
        let p = Protocol::parse(&json.to_string()).unwrap();
        // Participant 1: row 1 → conditions 1, 0; episodes (1 + c) mod 4 → 2, 1.
        let s = assign(&p, 1);
        let seat = &s[0];
        assert_eq!((seat.condition.as_str(), seat.episode.id.as_str(), seat.role, seat.helper, seat.guess), ("seat", "test:22", Role::Helper, HelperKind::None, true));
        let human = MainKind::Human { temperature: MainKind::HUMAN_T, rate: MainKind::HUMAN_P };
        assert_eq!((seat.main, seat.main_kind()), (Some(human), human));
        // The main agent is the participant's partner: "partner" questions follow, "alone" ones do not.
        assert_eq!(seat.questions, ["helpful"]);
        let cfg = seat.rollout_config();
        assert!(cfg.external_helper);
        assert_eq!((cfg.seed, cfg.max_steps, cfg.helper), (0, 250, HelperKind::None));
        // The session it starts: the helper seat waits after the warm-up, the main plays by itself.
        let mut session = seat.session().unwrap();
        assert!(session.external_helper());
        assert_eq!(session.rollout().main_kind(), human);
        for _ in 0..crate::task::WARMUP {
            assert!(session.tick().is_some(), "the warm-up plays without the seat");
        }
        assert!(session.tick().is_none(), "then the seat is waited for");
        let main_trial = &s[1];
        assert_eq!((main_trial.role, main_trial.main, main_trial.main_kind(), main_trial.guess), (Role::Main, None, MainKind::External, false));
        assert!(!main_trial.rollout_config().external_helper);
        // In JSON a main-role plan has the fields it had before.
        let j = serde_json::to_value(main_trial).unwrap();
        assert!(j.get("role").is_none() && j.get("main").is_none() && j.get("guess").is_none(), "{j}");
        let j = serde_json::to_value(seat).unwrap();
        assert_eq!((j["role"].as_str(), j["main"].as_str(), j["guess"].as_bool()), (Some("helper"), Some("human:4,0.1"), Some(true)));
    }

    #[test]
    fn questions_follow_the_trials_they_name() {
        let json = serde_json::json!({
            "format": super::super::PROTOCOL_FORMAT, "study_id": "s", "consent": "c", "debrief": "d", "trials_per_participant": 4,
            "practice": {"episode": {"apartment": 0, "task": "setup_table", "seed": 1}, "condition": "nopa"},
            "questions": [
                {"kind": "likert", "id": "helpful", "text": "How helpful?", "after": ["partner"]},
                {"kind": "text", "id": "notes", "text": "Notes?"},
                {"kind": "text", "id": "solo", "text": "Alone?", "after": ["alone"]},
                {"kind": "text", "id": "tryout", "text": "Controls?", "after": ["practice", "hp_rg"]}
            ]
        });
        let p = Protocol::parse(&json.to_string()).unwrap();
        // Participant 0: practice (nopa), then alone, nopa, hp_gpn, hp_rg.
        let asked: Vec<(String, Vec<String>)> = assign(&p, 0).into_iter().map(|t| (t.condition, t.questions)).collect();
        let q = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            asked,
            vec![
                ("nopa".into(), q(&["notes", "tryout"])),
                ("alone".into(), q(&["notes", "solo"])),
                ("nopa".into(), q(&["helpful", "notes"])),
                ("hp_gpn".into(), q(&["helpful", "notes"])),
                ("hp_rg".into(), q(&["helpful", "notes", "tryout"])),
            ]
        );
        let mut bad = json.clone();
        bad["questions"][0]["after"] = serde_json::json!(["partners"]);
        let e = Protocol::parse(&bad.to_string()).unwrap_err().to_string();
        assert!(e.contains("questions[0].after[0]") && e.contains("'partners'"), "{e}");
    }
}
