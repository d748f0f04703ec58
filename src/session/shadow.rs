//! What a helper policy would do in the helper seat ([`Session::suggest_helper`]): a
//! simulated participant in that seat plays HP_RG, NOPA or any registry helper through the
//! same menus a person uses.
//!
//! A fresh policy per question would be wrong for most helpers: HP_RG draws its random goal
//! once, when it is built, and NOPA's belief is the filter of every action it has seen. So
//! the session keeps one shadow policy per (helper, seed) and lets it see every step, as the
//! rollout shows a helper policy its observations: nothing in the warm-up, then the state and
//! both agents' last actions at each step. Steps it has not seen yet (walks, which go on
//! without a question) are shown to it from the session's undo snapshots when it is next
//! asked; after a step back past its last decision it is built anew and shown the steps
//! again, so its answer depends only on the episode so far, never on the questions asked.

use super::{Choice, Entity, Session};
use crate::agents::{make_helper_with, HelperKind, HelperOptions, Observation, OracleGoal, Policy};
use crate::world::{Action, AgentId, Target};
use serde::Serialize;

/// The shadow policy and how far it has followed the episode.
#[derive(Clone)]
pub(super) struct Shadow {
    kind: HelperKind,
    seed: u64,
    policy: Box<dyn Policy>,
    /// The states it has been shown: steps 0..seen.
    seen: u32,
    /// Its decision at state `seen − 1` (none in the warm-up).
    last: Option<Action>,
}

/// A helper policy's next action in the helper seat: where to click and which menu choice
/// to take there. `entity` is `None` for an action no floor-plan menu offers (waiting, a
/// hand-over): send `choice.action` to `choose_helper` as it is.
#[derive(Clone, Debug, PartialEq, Serialize, ts_rs::TS)]
pub struct HelperSuggestion {
    pub entity: Option<Entity>,
    pub choice: Choice,
}

impl Session {
    /// What helper policy `kind` (default settings), seeded as a rollout with seed `seed`
    /// seeds its helper, would do now in the helper seat; `None` once the episode is over.
    /// A helper that is given the true goal (HP_GT, `reads_goal` in the registry) is refused:
    /// the seat's answers carry nothing of the goal. A policy that cannot be built is an
    /// error naming why, never a quiet `None`.
    /// In the warm-up it is to wait, as every helper does. Taking its choice at every step
    /// (one queued action per step, beside the same main agent and rollout seed) plays that
    /// helper's own rollout; taking it only when the seat waits lets a walk go on where the
    /// policy might have turned.
    pub fn suggest_helper(&mut self, kind: HelperKind, seed: u64) -> Result<Option<HelperSuggestion>, String> {
        if kind.info().reads_goal {
            return Err(format!("{}: it is given the true goal, which the helper seat is never told; simulate the seat with a helper that infers it (hp_rg, nopa, …)", kind.key()));
        }
        if self.finished() {
            return Ok(None);
        }
        let now = self.state().step;
        let fresh = match &self.shadow {
            Some(s) => s.kind != kind || s.seed != seed || s.seen > now + 1,
            None => true,
        };
        if fresh {
            let ep = self.now.episode();
            let policy = make_helper_with(kind, &HelperOptions::default(), &ep.scene, &ep.init, &OracleGoal(ep.goal.clone()), crate::rollout::seeds::helper(seed)).map_err(|e| format!("{}: {e}", kind.key()))?;
            self.shadow = Some(Shadow { kind, seed, policy, seen: 0, last: None });
        }
        let Some(mut sh) = self.shadow.take() else { return Ok(None) };
        while sh.seen <= now {
            let t = sh.seen;
            // The state at step t: an undo snapshot for a past step, the session now for this one.
            let at = if t == now { &self.now } else { &self.undo.get(t as usize).ok_or_else(|| format!("the helper seat has no snapshot of step {t} to show {}", kind.key()))?.before };
            sh.last = (t >= crate::task::WARMUP).then(|| {
                let last = at.last();
                let obs = Observation { scene: at.scene(), state: at.state(), me: AgentId::Helper, own_last: last[1], other_last: last[0] };
                sh.policy.act(&obs)
            });
            sh.seen += 1;
        }
        let a = sh.last.unwrap_or(Action::Noop);
        self.shadow = Some(sh);
        Ok(Some(self.helper_suggestion(a)))
    }

    /// A simulated participant in the helper seat: helper policy `kind`'s choice now (as
    /// [`Session::suggest_helper`]), or, with probability `epsilon`, a wait instead (a noisy
    /// helper, e.g. the plugin's "noisy NOPA"). The draw at a step comes from a generator
    /// seeded by the rollout seed and that step, so it depends on the step alone, never on how
    /// often or in which mode (data-only, visual) the seat was asked. The warm-up is waited
    /// out as always.
    pub fn simulated_helper(&mut self, kind: HelperKind, seed: u64, epsilon: f64) -> Result<Option<HelperSuggestion>, String> {
        if !(0.0..=1.0).contains(&epsilon) {
            return Err(format!("epsilon {epsilon} is not a probability from 0 to 1"));
        }
        let Some(s) = self.suggest_helper(kind, seed)? else { return Ok(None) };
        let step = self.state().step;
        if epsilon > 0.0 && step >= crate::task::WARMUP {
            use rand::{RngExt, SeedableRng};
            let mut rng = rand_pcg::Pcg32::seed_from_u64(crate::rollout::seeds::seat_noise(seed, step));
            if rng.random::<f64>() < epsilon {
                return Ok(Some(self.helper_suggestion(Action::Noop)));
            }
        }
        Ok(Some(s))
    }

    /// Drops the shadow policy if it has seen states past the step now (after a step back):
    /// the steps played from here on may differ from those it saw.
    pub(super) fn rewind_shadow(&mut self) {
        let step = self.state().step;
        if self.shadow.as_ref().is_some_and(|s| s.seen > step + 1) {
            self.shadow = None;
        }
    }

    /// The action as a menu choice of the helper seat.
    fn helper_suggestion(&self, a: Action) -> HelperSuggestion {
        let e = match a {
            Action::Walktowards { target: Target::Room(r) } => Some(Entity::Room(r)),
            Action::Walktowards { target: Target::Furniture(f) } => Some(Entity::Furniture(f)),
            Action::Walktowards { target: Target::Object(o) } | Action::Grab { obj: o } => Some(Entity::Object(o)),
            Action::Open { furniture: f } | Action::Close { furniture: f } | Action::Putback { furniture: f, .. } | Action::Putin { furniture: f, .. } => Some(Entity::Furniture(f)),
            _ => None,
        };
        if let Some(c) = e.and_then(|e| self.helper_options(e).into_iter().find(|c| c.action == a)) {
            return HelperSuggestion { entity: e, choice: c };
        }
        let mut label = self.action_text(&a);
        if let Some(first) = label.get(..1) {
            label = first.to_uppercase() + &label[1..];
        }
        HelperSuggestion { entity: None, choice: Choice { label, action: a } }
    }
}
