//! The Online Watch-And-Help world: a 2D apartment, objects in exactly one place each,
//! two agents with two hands, and a pure joint step function.

mod action;
mod apartment;
pub mod canonical;
mod classes;
pub mod gen;
mod geom;
mod ids;
pub mod nav;
pub mod random;
mod scene;
mod state;
mod step;
pub mod vh;

pub use action::{Action, Effect, Failure, Outcome, Subject, Target, REACH};
pub use apartment::{Apartment, ApartmentError, ApartmentSpec, Door, Furniture, Room};
pub use classes::{ContainerClass, GoalClass, RoomKind};
pub use geom::{Rect, Vec2};
pub use ids::{AgentId, FurnId, Hand, ObjId, RoomId};
pub use scene::{AgentSpec, ObjectSpec, Scene, SceneError, SceneSpec};
pub use state::{fnv1a, mix64, AgentState, Placement, State, StateError};
pub use step::{apply_instant, check, step, step_mut, walk_goal};
