//! Primitive actions and their outcomes (original code: docs/original.md §2.1–2.2).

use super::ids::{AgentId, FurnId, ObjId, RoomId};
use serde::{Deserialize, Serialize};

/// What a walk heads for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    Room(RoomId),
    Furniture(FurnId),
    /// Walking to an object means walking to the furniture it is on or in.
    Object(ObjId),
    /// Walking to the other agent: to where it stands at the start of the step.
    Agent(AgentId),
}

/// One agent's action for one step. Names follow the original scripts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, ts_rs::TS)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Action {
    Noop,
    /// Moves at most the agent's speed along the shortest path; arriving makes it close.
    Walktowards { target: Target },
    Grab { obj: ObjId },
    Open { furniture: FurnId },
    Close { furniture: FurnId },
    /// Put ON a surface.
    Putback { obj: ObjId, furniture: FurnId },
    /// Put INSIDE a container.
    Putin { obj: ObjId, furniture: FurnId },
    /// Hand a held object to the other agent (the original's `offer`, made a real
    /// handover): both in the same room within [`REACH`] metres, the other with a free hand.
    Give { obj: ObjId },
}

/// How close two agents must stand to hand an object over, in metres.
pub const REACH: f64 = 1.5;

/// The thing an action is first about; two agents acting on the same one conflict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Subject {
    Room(RoomId),
    Furniture(FurnId),
    Object(ObjId),
}

impl Action {
    pub fn subject(&self) -> Option<Subject> {
        match *self {
            Action::Noop => None,
            Action::Walktowards { target: Target::Room(r) } => Some(Subject::Room(r)),
            Action::Walktowards { target: Target::Furniture(f) } => Some(Subject::Furniture(f)),
            Action::Walktowards { target: Target::Object(o) } => Some(Subject::Object(o)),
            Action::Walktowards { target: Target::Agent(_) } => None,
            Action::Grab { obj } | Action::Putback { obj, .. } | Action::Putin { obj, .. } | Action::Give { obj } => {
                Some(Subject::Object(obj))
            }
            Action::Open { furniture } | Action::Close { furniture } => Some(Subject::Furniture(furniture)),
        }
    }
    pub fn is_walk(&self) -> bool {
        matches!(self, Action::Walktowards { .. })
    }
}

/// What a successful action did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum Effect {
    Nothing,
    /// Walked this step and is not there yet.
    Walking,
    /// Reached the walk target (now close to it).
    Arrived,
    Grabbed,
    Opened,
    Closed,
    Put,
    /// Handed the object over.
    Given,
}

/// Why an action failed. A failed action changes nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error, ts_rs::TS)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Failure {
    #[error("there is no room {room}")]
    UnknownRoom { room: RoomId },
    #[error("there is no furniture {furniture}")]
    UnknownFurniture { furniture: FurnId },
    #[error("there is no object {obj}")]
    UnknownObject { obj: ObjId },
    #[error("the object is held by the {holder:?} agent")]
    HeldBy { holder: AgentId },
    #[error("the agent already holds this object")]
    AlreadyHolding,
    #[error("the agent does not hold this object")]
    NotHolding,
    #[error("the agent is not close enough; walk there first")]
    NotClose,
    #[error("the object is inside a closed container")]
    InsideClosed { container: FurnId },
    #[error("both hands are full")]
    HandsFull,
    #[error("this cannot be opened or closed")]
    NotOpenable,
    #[error("it is already open")]
    AlreadyOpen,
    #[error("it is already closed")]
    AlreadyClosed,
    #[error("nothing can be put on this")]
    NotSurface,
    #[error("nothing can be put inside this")]
    NotContainer,
    #[error("the container is closed; open it first")]
    ContainerClosed,
    #[error("the other agent acted on the same thing this step and went first")]
    Conflict,
    #[error("the other agent's hands are full")]
    OtherHandsFull,
    #[error("the other agent is too far away to hand it over; walk to it first")]
    TooFar,
    #[error("an agent cannot walk to itself")]
    WalkToSelf,
}

pub type Outcome = Result<Effect, Failure>;
