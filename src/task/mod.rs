//! Tasks: the 136 predicates, goals, the 5 task types and episodes.

mod episode;
mod goal;
mod predicates;
mod rules;
mod tasks;

pub use episode::{check_achievable, Episode, EpisodeError, EpisodeSpec};
pub use goal::{describe, ClassGoal, Goal, GoalPred, Rel};
pub use predicates::{counts, pred_index, pred_name, pred_pair, room_pred_index, Counts, MAX_COUNT, N_CONT, N_OBJ, N_PRED};
pub use rules::{MAX_STEPS, STUCK_REPEATS, WARMUP};
pub use tasks::{enumerate, sample, TaskInfo, TaskType};
