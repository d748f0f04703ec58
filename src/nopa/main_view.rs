//! What the main agent alone has changed: the GPN's input (the original GPN was trained on
//! episodes of the main agent alone, docs/original.md §5). A helper that fed the GPN the
//! whole state read its own moves as evidence: it put plates on the wrong table, the GPN
//! then proposed that table, and with a helper at 3 m per step the two agents moved the
//! same plates back and forth until the step limit (validation, 3 m/step: success
//! 0.963 → 0.997).

use crate::world::{Action, Effect, ObjId, Outcome, State};

/// What the helper's own grabs did: the objects it has ever grabbed (the only ones it may
/// put back, Alg. 3's return edges) and those whose last grab was its own (the main agent
/// has not touched them since), which the GPN's view puts back where they started.
#[derive(Clone, Debug, Default)]
pub struct MainView {
    grabbed: Vec<ObjId>,
    helper_moved: Vec<ObjId>,
}

impl MainView {
    /// Updates after a step, from both agents' last actions.
    pub fn observe(&mut self, own_last: Option<(Action, Outcome)>, main_last: Option<(Action, Outcome)>) {
        if let Some((Action::Grab { obj }, Ok(Effect::Grabbed))) = own_last {
            if !self.helper_moved.contains(&obj) {
                self.helper_moved.push(obj);
            }
            if !self.grabbed.contains(&obj) {
                self.grabbed.push(obj);
            }
        }
        // The main agent's grab, or its put of what it was handed, makes the object its own.
        if let Some((Action::Grab { obj } | Action::Putback { obj, .. } | Action::Putin { obj, .. }, Ok(_))) = main_last {
            self.helper_moved.retain(|x| *x != obj);
        }
    }

    /// Every object the helper has grabbed, in the order of its first grab.
    pub fn grabbed(&self) -> &[ObjId] {
        &self.grabbed
    }

    /// `st` with every object the helper moved last back where it started.
    pub fn view(&self, s0: &State, st: &State) -> State {
        let mut v = st.clone();
        for x in &self.helper_moved {
            v.objects[x.index()] = s0.objects[x.index()];
        }
        v
    }
}
