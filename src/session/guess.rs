//! A guess of the main agent's goal, as a person in the helper seat composes it: the
//! predicates it may be made of (this scene's goal classes, its goal containers and the
//! relations each allows) and the check a guess must pass. Both read the scene only, never
//! the goal, so they may be asked at any step; scoring a guess needs the goal and waits for
//! the end (`study::score_guesses`).

use super::Session;
use crate::task::{check_achievable, Goal, GoalPred, Rel};
use crate::world::{FurnId, GoalClass, Scene};
use serde::Serialize;

/// What a guess may be composed of in this episode (the same for either seat: it is the
/// scene's, not the goal's).
#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct GuessOptions {
    /// The goal object classes this scene has objects of, in the vocabulary's order.
    pub classes: Vec<GuessClass>,
    /// The furniture a goal predicate can name (this apartment's goal containers), in id order.
    pub containers: Vec<GuessContainer>,
}

#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct GuessClass {
    pub class: GoalClass,
    /// Its words, singular and plural ("fork", "forks").
    pub one: String,
    pub many: String,
    /// The largest count a predicate may ask of it: the objects of the class in the scene,
    /// at most the counts the F1 tells apart ([`crate::task::MAX_COUNT`]).
    pub max_count: u8,
}

#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct GuessContainer {
    pub furniture: u16,
    /// As the floor plan labels it ("kitchen cabinet 2").
    pub label: String,
    /// The relations a predicate may have with it (on a surface, in a container; a stove both).
    pub rels: Vec<Rel>,
}

/// Whether `goal` could be one of this scene's goals, as a guess: at least one predicate,
/// each achievable ([`check_achievable`]) and about a goal container (the F1 counts by
/// container class, so any other furniture would be dropped from it without a word). The
/// error names the predicate.
pub fn check_guess(scene: &Scene, goal: &Goal) -> Result<(), String> {
    if goal.preds.is_empty() {
        return Err("a guess names at least one predicate".into());
    }
    check_achievable(scene, goal).map_err(|e| format!("guess: {e}"))?;
    if let Some((k, p)) = goal.preds.iter().enumerate().find(|(_, p)| scene.apartment.pred_class(p.container).is_none()) {
        let class = scene.apartment.furn(p.container).map_or("?", |f| f.class.as_str());
        return Err(format!("guess: predicate {k}: furniture {} ({class}) is no goal's container", p.container.0));
    }
    Ok(())
}

impl Session {
    /// What a guess of the goal may be composed of here (see [`GuessOptions`]); every
    /// predicate it offers passes [`check_guess`].
    pub fn guess_options(&self) -> GuessOptions {
        let sc = self.scene();
        let classes: Vec<GuessClass> = GoalClass::ALL
            .iter()
            .filter_map(|&c| {
                let have = sc.object_ids().filter(|&o| sc.goal_class(o) == Some(c)).count();
                let (one, many) = c.words();
                (have > 0).then(|| GuessClass { class: c, one: one.into(), many: many.into(), max_count: have.min(crate::task::MAX_COUNT as usize) as u8 })
            })
            .collect();
        let containers = match classes.first() {
            None => Vec::new(),
            Some(any) => (0..sc.apartment.furniture().len() as u16)
                .map(FurnId)
                .filter(|&f| sc.apartment.pred_class(f).is_some())
                .filter_map(|f| {
                    // The relations the check itself accepts, so the two cannot disagree.
                    let rels: Vec<Rel> = [Rel::On, Rel::Inside]
                        .into_iter()
                        .filter(|&rel| check_guess(sc, &Goal { preds: vec![GoalPred { rel, obj: any.class, container: f, count: 1 }] }).is_ok())
                        .collect();
                    (!rels.is_empty()).then(|| GuessContainer { furniture: f.0, label: self.furniture_label(f), rels })
                })
                .collect(),
        };
        GuessOptions { classes, containers }
    }

    /// [`check_guess`] in this episode's scene.
    pub fn check_guess(&self, goal: &Goal) -> Result<(), String> {
        check_guess(self.scene(), goal)
    }

    /// The true goal, once the episode is over (what a guess is scored against); `None`
    /// while it goes on, so nothing derived from the goal can be had during play.
    pub fn finished_goal(&self) -> Option<&Goal> {
        self.finished().then(|| self.goal())
    }
}
