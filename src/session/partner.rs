//! The main agent's actions in words, as a person in the helper seat is told them: what
//! it did ("walked to the kitchen cabinet", "grabbed the plate"), never what it wants.

use super::{LogEntry, Session};
use crate::world::{Action, Effect, Outcome};

impl Session {
    /// Notes the main agent's action if something came of it: a walk when it arrives,
    /// a grab, a put, an opened or closed door, a hand-over. Waits, steps of a walk and
    /// failed actions are not news.
    pub(super) fn note_main(&mut self, a: Action, out: Outcome) {
        let Ok(effect) = out else { return };
        let did = match (a, effect) {
            (Action::Walktowards { .. }, Effect::Arrived) => self.action_text(&a).replacen("walk", "walked", 1),
            (_, Effect::Grabbed) => self.action_text(&a).replacen("grab", "grabbed", 1),
            (_, Effect::Put) => self.action_text(&a),
            (_, Effect::Opened) => self.action_text(&a).replacen("open", "opened", 1),
            (_, Effect::Closed) => self.action_text(&a).replacen("close", "closed", 1),
            (_, Effect::Given) => self.action_text(&a).replacen("hand over", "handed over", 1),
            _ => return,
        };
        self.partner.push(LogEntry { step: self.state().step, text: format!("Your partner {did}.") });
    }

    /// The main agent's events in words, oldest first.
    pub fn partner_log(&self) -> &[LogEntry] {
        &self.partner
    }
}
