//! Human experiments (the paper's §V-C study, Fig. 4d): a versioned [`Protocol`] file and
//! its validation, the [`assign`]ment of episodes and conditions to a participant, the
//! per-step and per-trial [`rows`] every browser sink stores (one documented schema,
//! generated for TypeScript), and the [`analyze`] of exported data (the [`sessions`] it
//! keeps, Fig. 4d as a [`figure`]). All pure: the page
//! reaches it through the wasm facade, `owah protocol check` and `owah analyze` natively.

pub mod analyze;
mod assign;
pub mod balance;
pub mod csp;
pub mod figure;
mod guess;
pub mod markdown;
mod protocol;
mod rows;
pub mod sessions;
pub mod stats;
mod trial;
pub mod trial_params;

pub use assign::{assign, participant_number, sanitize_participant, TrialPlan};
pub use protocol::{
    AssignServer, Assignment, Completion, Condition, EpisodeRef, Page, PartnerNames, Practice, Protocol, ProtocolError, Question, Repeats, ResolvedEpisode, Role, Sink, TextFormat,
    PROTOCOL_FORMAT,
};
pub use rows::{is_session_id, row_id, rows_from_json, to_csv, trials_from_csv, Answer, Guess, Row, StepRow, TrialRow};
pub use guess::{guess, guess_f1, score_guesses, GuessAt};
pub use trial::{Owner, StepTimes, TrialBook, TrialData, TrialTimes};
