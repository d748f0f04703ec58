//! What both seats' games share, written once: stepping, stepping back, the menus, the
//! state hash, the history and log, and a study trial's rows. [`Inner`] says how each seat
//! does it (the main agent's [`Session`], the helper's [`Seat`]); [`played!`] gives both
//! wasm classes the same methods over it.

use crate::rollout::{ChooseError, StepRecord};
use crate::session::{Choice, Entity, Seat, Session};
use crate::world::Action;

/// The seat-specific half of a played game.
pub(crate) trait Inner {
    fn session(&self) -> &Session;
    /// The choices of this seat's agent at `e`.
    fn options_at(&self, e: Entity) -> Vec<Choice>;
    /// Queues this seat's agent's next action.
    fn queue(&mut self, a: Action) -> Result<(), ChooseError>;
    fn cancel_queued(&mut self);
    fn play_step(&mut self) -> Option<&StepRecord>;
    /// Undoes the last choice; the step now.
    fn undo_choice(&mut self) -> u32;
}

impl Inner for Session {
    fn session(&self) -> &Session {
        self
    }
    fn options_at(&self, e: Entity) -> Vec<Choice> {
        self.options(e)
    }
    fn queue(&mut self, a: Action) -> Result<(), ChooseError> {
        self.choose(a)
    }
    fn cancel_queued(&mut self) {
        self.cancel();
    }
    fn play_step(&mut self) -> Option<&StepRecord> {
        self.tick()
    }
    fn undo_choice(&mut self) -> u32 {
        self.step_back_choice();
        self.state().step
    }
}

impl Inner for Seat {
    fn session(&self) -> &Session {
        Seat::session(self)
    }
    fn options_at(&self, e: Entity) -> Vec<Choice> {
        self.options(e)
    }
    fn queue(&mut self, a: Action) -> Result<(), ChooseError> {
        self.choose(a)
    }
    fn cancel_queued(&mut self) {
        self.cancel();
    }
    fn play_step(&mut self) -> Option<&StepRecord> {
        self.tick()
    }
    fn undo_choice(&mut self) -> u32 {
        self.step_back()
    }
}

/// The shared methods of a wasm game class with fields `inner: impl Inner` and
/// `book: Option<TrialBook>` (a study trial's bookkeeping).
macro_rules! played {
    ($raw:ident) => {
        #[wasm_bindgen]
        impl $raw {
            /// The seat's choices at a clicked entity (`kind`: "room", "furniture" or "object").
            pub fn options(&self, kind: &str, id: u16) -> Result<JsValue, JsError> {
                $crate::wasm::to_js(&$crate::wasm::played::Inner::options_at(&self.inner, $crate::wasm::entity(kind, id)?))
            }

            /// Queues one of the offered actions for the seat's agent (`{type: "noop"}` waits a
            /// step); throws saying why it cannot be done now.
            pub fn choose(&mut self, action: JsValue) -> Result<(), JsError> {
                let a: $crate::world::Action = $crate::wasm::from_js(action, "not an action")?;
                $crate::wasm::played::Inner::queue(&mut self.inner, a).map_err($crate::wasm::err)
            }

            /// Cancels the queued action (stops a walk).
            pub fn cancel(&mut self) {
                $crate::wasm::played::Inner::cancel_queued(&mut self.inner);
            }

            /// Plays one step if nothing waits for a choice; the step record or `null`.
            pub fn tick(&mut self) -> Result<JsValue, JsError> {
                match $crate::wasm::played::Inner::play_step(&mut self.inner) {
                    Some(r) => $crate::wasm::to_js(r),
                    None => Ok(JsValue::NULL),
                }
            }

            /// Whether the next tick plays a step.
            pub fn busy(&self) -> bool {
                $crate::wasm::played::Inner::session(&self.inner).busy()
            }

            /// Hex hash of the world state now (the same natively and in wasm).
            pub fn hash(&self) -> String {
                $crate::wasm::played::Inner::session(&self.inner).state().hash_hex()
            }

            /// Every step played so far, oldest first: both agents' actions, what came of them
            /// and the state hash after (nothing of the goal).
            pub fn history(&self) -> Result<JsValue, JsError> {
                $crate::wasm::to_js(&$crate::wasm::played::Inner::session(&self.inner).history())
            }

            /// Undoes the seat's last choice exactly (a whole walk, or one action; one step in
            /// watch mode); returns the step now.
            #[wasm_bindgen(js_name = stepBack)]
            pub fn step_back(&mut self) -> u32 {
                $crate::wasm::played::Inner::undo_choice(&mut self.inner)
            }

            /// The helper's event log from entry `from` on: `[{step, text}]`.
            pub fn log(&self, from: u32) -> Result<JsValue, JsError> {
                $crate::wasm::to_js(&$crate::wasm::played::Inner::session(&self.inner).log().get(from as usize..).unwrap_or(&[]))
            }

            /// A study trial: the row of step `step` (the last one played) with the page's times in
            /// ms (`StepTimes`: `away_ms` on the first row after a resume); throws for a game that
            /// is no trial, or another step.
            #[wasm_bindgen(js_name = stepRow)]
            pub fn step_row(&mut self, step: u32, time_elapsed: f64, rt: f64, away_ms: Option<f64>) -> Result<JsValue, JsError> {
                let t = $crate::study::StepTimes { time_elapsed, rt, away_ms };
                let book = self.book.as_mut().ok_or_else(|| $crate::wasm::err("stepRow: this game is no study trial"))?;
                $crate::wasm::to_js(&book.step_row($crate::wasm::played::Inner::session(&self.inner), step, t).map_err($crate::wasm::err)?)
            }

            /// A study trial's row once it is over: `answers` (JSON, by question id, in the
            /// order asked), the helper seat's `guesses` (JSON `GuessAt[]`, scored here) and the
            /// page's times in ms (`TrialTimes`); throws before the end.
            #[wasm_bindgen(js_name = trialRow)]
            pub fn trial_row(&self, answers: &str, guesses: &str, started_at: f64, time_elapsed: f64, away_ms: f64) -> Result<JsValue, JsError> {
                let book = self.book.as_ref().ok_or_else(|| $crate::wasm::err("trialRow: this game is no study trial"))?;
                let times = $crate::study::TrialTimes { started_at, time_elapsed, away_ms };
                let row = book
                    .trial_row($crate::wasm::played::Inner::session(&self.inner), $crate::wasm::from_json(answers, "answers")?, $crate::wasm::from_json(guesses, "guesses")?, times)
                    .map_err($crate::wasm::err)?;
                $crate::wasm::to_js(&row)
            }

            /// The jsPsych plugin's data of the trial (`TrialData`), at its end or when it stopped
            /// early (`error`): the step rows made, those after the first `handed` named unsaved,
            /// and the helper seat's `guesses` (JSON `GuessAt[]`), scored once it is over.
            #[wasm_bindgen(js_name = trialData)]
            pub fn trial_data(&self, handed: u32, error: Option<String>, guesses: &str) -> Result<JsValue, JsError> {
                let book = self.book.as_ref().ok_or_else(|| $crate::wasm::err("trialData: this game is no study trial"))?;
                let data = book
                    .trial_data($crate::wasm::played::Inner::session(&self.inner), handed as usize, error, $crate::wasm::from_json(guesses, "guesses")?)
                    .map_err($crate::wasm::err)?;
                $crate::wasm::to_js(&data)
            }
        }
    };
}
pub(crate) use played;
