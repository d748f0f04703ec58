//! A participant's guess of the main agent's goal (a helper-role trial with `guess`): checked
//! against the episode's scene and scored as the helper's belief is, by class-level F1 against
//! the true goal (paper Fig. 4b), so a person's guesses and NOPA's particles share one scale.

use super::rows::Guess;
use crate::session::Session;
use crate::task::Goal;
use crate::world::Scene;
use serde::{Deserialize, Serialize};

/// F1 of one goal against the true goal: a belief of one particle, scored by the belief's own
/// rule ([`crate::agents::Belief::f1`]).
pub fn guess_f1(scene: &Scene, guess: &Goal, truth: &Goal) -> f64 {
    crate::gpn::metrics::weighted_f1(&[(guess.counts(scene), 1.0)], &truth.counts(scene))
}

/// The guess given at `step`, checked and scored; an error names the predicate that is wrong.
pub fn guess(scene: &Scene, truth: &Goal, step: u32, goal: Goal) -> Result<Guess, String> {
    crate::session::check_guess(scene, &goal)?;
    let f1 = guess_f1(scene, &goal, truth);
    Ok(Guess { step, goal, f1 })
}

/// A guess as the page keeps it before the end: the step it was given at and its predicates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
#[serde(deny_unknown_fields)]
pub struct GuessAt {
    pub step: u32,
    pub goal: Goal,
}

/// The guesses given during `session`'s episode, each checked and scored ([`guess`]).
/// Refused while the episode goes on, since the F1 derives from the goal; an error names
/// the guess and its predicate.
pub fn score_guesses(session: &Session, guesses: Vec<GuessAt>) -> Result<Vec<Guess>, String> {
    let truth = session.finished_goal().ok_or("guesses are scored once the episode is over (their F1 derives from the goal)")?;
    guesses.into_iter().enumerate().map(|(i, g)| guess(session.scene(), truth, g.step, g.goal).map_err(|e| format!("guess {i}: {e}"))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{Episode, GoalPred, TaskType};

    /// Apartment 3, "stock fridge", seed 10056: every predicate is INSIDE the one fridge.
    fn episode() -> Episode {
        Episode::canonical(3, TaskType::PutFridge, 10056).unwrap()
    }

    #[test]
    fn a_guess_is_scored_by_hand_counted_f1() {
        let ep = episode();
        let truth = &ep.goal;
        let total: u32 = truth.preds.iter().map(|p| p.count as u32).sum();
        assert!(truth.preds.len() >= 2 && total >= 3, "{truth:?}");
        // The true goal: precision 1, recall 1.
        assert_eq!(guess(&ep.scene, truth, 0, truth.clone()).unwrap().f1, 1.0);
        // Its first predicate alone, count c of a total T: precision 1, recall c/T,
        // F1 = 2·(c/T)/(1 + c/T) = 2c/(T + c).
        let first = truth.preds[0];
        let g = guess(&ep.scene, truth, 7, Goal { preds: vec![first] }).unwrap();
        let c = first.count as f64;
        assert!((g.f1 - 2.0 * c / (total as f64 + c)).abs() < 1e-12, "{}", g.f1);
        assert_eq!(g.step, 7);
        // A class the goal does not have, where the goal puts things: nothing in common, F1 0.
        let absent = crate::world::GoalClass::ALL.iter().copied().find(|c| truth.preds.iter().all(|p| p.obj != *c) && ep.scene.object_ids().any(|o| ep.scene.goal_class(o) == Some(*c)));
        if let Some(obj) = absent {
            let g = guess(&ep.scene, truth, 1, Goal { preds: vec![GoalPred { obj, count: 1, ..first }] }).unwrap();
            assert_eq!(g.f1, 0.0);
        }
    }

    #[test]
    fn a_guess_that_cannot_be_a_goal_is_refused_by_predicate() {
        let ep = episode();
        let first = ep.goal.preds[0];
        assert!(guess(&ep.scene, &ep.goal, 0, Goal::default()).unwrap_err().contains("at least one"));
        let e = guess(&ep.scene, &ep.goal, 0, Goal { preds: vec![first, GoalPred { count: 0, ..first }] }).unwrap_err();
        assert!(e.starts_with("guess: ") && e.contains("1"), "{e}");
        let e = guess(&ep.scene, &ep.goal, 0, Goal { preds: vec![GoalPred { container: crate::world::FurnId(9999), ..first }] }).unwrap_err();
        assert!(e.contains("9999"), "{e}");
        let e = guess(&ep.scene, &ep.goal, 0, Goal { preds: vec![GoalPred { rel: crate::task::Rel::On, ..first }] }).unwrap_err();
        assert!(e.starts_with("guess: "), "{e}");
    }
}
