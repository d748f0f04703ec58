//! What NOPA believed where the person in the helper seat acted ([`Session::belief_replay`]):
//! after the end, a fresh NOPA policy watches the main agent of this very episode, as it was
//! played, step by step from the undo snapshots (as the shadow policy of `shadow.rs` catches
//! up), and at each step where the visitor chose the helper's action it says what it
//! believed then and what it would have done. Its belief is scored against the goal, so it
//! is refused while the episode goes on.

use super::{Session, StepKind};
use crate::agents::{make_helper_with, HelperKind, HelperOptions, Observation, OracleGoal};
use crate::task::describe;
use crate::world::AgentId;
use serde::Serialize;

/// How many of NOPA's hypotheses a point shows.
const TOP: usize = 3;

/// One step where the visitor chose the helper's action, and NOPA beside it.
#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct BeliefPoint {
    /// The step the world was at when the visitor chose (as the page showed it); the action
    /// was played in the next one.
    pub step: u32,
    /// What the visitor did, in words ("grab the plate", "wait").
    pub you: String,
    /// What NOPA would have done in the same state, in words.
    pub nopa: String,
    /// NOPA's most likely goals then (equal goals merged), with their share of the live
    /// particles, most likely first.
    pub hypotheses: Vec<Hypothesis>,
    /// Live particles of all.
    pub alive: usize,
    pub particles: usize,
    /// Its belief's F1 against the true goal then (paper Fig. 4b).
    pub f1: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct Hypothesis {
    pub goal: String,
    pub weight: f64,
}

impl Session {
    /// For each step where the visitor chose the helper seat's action (a walk's later steps
    /// and the warm-up are not choices), what NOPA, with its default settings and this
    /// episode's rollout seed, believed and would have done there, watching the main agent
    /// as it played here. Refused (saying why) before the end, and for a game whose helper
    /// seat a policy played.
    pub fn belief_replay(&self) -> Result<Vec<BeliefPoint>, String> {
        if !self.external_helper() {
            return Err("belief replay: a helper policy played this episode's helper seat, not a person".into());
        }
        let goal = self.finished_goal().ok_or("belief replay: the episode is not over (NOPA's belief is scored against the goal)")?;
        let ep = self.episode();
        let sc = self.scene();
        let mut nopa = make_helper_with(HelperKind::Nopa, &HelperOptions::default(), sc, &ep.init, &OracleGoal(goal.clone()), crate::rollout::seeds::helper(self.seed()))
            .map_err(|e| format!("belief replay: {e}"))?;
        let mut out = Vec::new();
        for (t, u) in self.undo.iter().enumerate() {
            let at = &u.before;
            // NOPA sees each state from the end of the warm-up, as the rollout shows a helper.
            if at.state().step < crate::task::WARMUP {
                continue;
            }
            let last = at.last();
            let obs = Observation { scene: sc, state: at.state(), me: AgentId::Helper, own_last: last[1], other_last: last[0] };
            let would = nopa.act(&obs);
            if u.kind != StepKind::Chosen {
                continue;
            }
            let Some(rec) = self.history.get(t) else { break };
            let b = nopa.belief(sc).ok_or("belief replay: NOPA gave no belief")?;
            let mut hyps: Vec<Hypothesis> = Vec::new();
            for p in b.particles.iter().filter(|p| p.alive) {
                let goal = describe(sc, &p.goal);
                match hyps.iter_mut().find(|h| h.goal == goal) {
                    Some(h) => h.weight += p.weight,
                    None => hyps.push(Hypothesis { goal, weight: p.weight }),
                }
            }
            hyps.sort_by(|a, b| b.weight.total_cmp(&a.weight));
            hyps.truncate(TOP);
            out.push(BeliefPoint {
                step: at.state().step,
                you: self.action_text(&rec.actions[1]),
                nopa: self.action_text(&would),
                hypotheses: hyps,
                alive: b.particles.iter().filter(|p| p.alive).count(),
                particles: b.particles.len(),
                f1: b.f1(sc, goal),
            });
        }
        Ok(out)
    }
}
