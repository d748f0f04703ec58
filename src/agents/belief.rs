//! What a NOPA-family helper believes after a decision, as plain data (the page's belief panel).

use crate::nopa::Candidate;
use crate::task::Goal;
use crate::world::Action;

/// A helper's belief after one decision, as plain data (the page's belief panel).
#[derive(Clone, Debug, serde::Serialize, ts_rs::TS)]
pub struct Belief {
    /// Proposal rounds so far.
    pub rounds: u32,
    /// Every particle of the current round: goal, alive, and the observed action that
    /// rejected it.
    pub particles: Vec<ParticleInfo>,
    /// (predicate index, count, fraction of live particles), most supported first.
    pub posterior: Vec<(usize, u8, f64)>,
    /// The scored candidates, best first (at most 8).
    pub candidates: Vec<Candidate>,
    /// The candidate acted on, if any.
    pub chosen: Option<Candidate>,
}

#[derive(Clone, Debug, serde::Serialize, ts_rs::TS)]
pub struct ParticleInfo {
    pub goal: Goal,
    pub alive: bool,
    pub rejected_by: Option<Action>,
    /// Its share of the belief (the live particles' weights sum to 1).
    pub weight: f64,
}

impl Belief {
    /// The belief's F1 against `goal` (paper Fig. 4b): the weighted mean F1 of the live
    /// particles' goals.
    pub fn f1(&self, scene: &crate::world::Scene, goal: &Goal) -> f64 {
        let gt = goal.counts(scene);
        let live: Vec<(crate::task::Counts, f64)> = self.particles.iter().filter(|p| p.alive).map(|p| (p.goal.counts(scene), p.weight)).collect();
        crate::gpn::metrics::weighted_f1(&live, &gt)
    }
}
