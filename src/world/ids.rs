//! Typed indices. Serialised as plain numbers; `u16` keeps them the same width
//! natively and in wasm (a `usize` would hash differently on the two).

use serde::{Deserialize, Serialize};

macro_rules! id {
    ($(#[$m:meta])* $name:ident) => {
        $(#[$m])*
        // A newtype serialises as its number (serde's newtype rule; no `transparent` needed).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ts_rs::TS)]
        pub struct $name(pub u16);
        impl $name {
            pub fn index(self) -> usize { self.0 as usize }
        }
        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result { write!(f, "{}", self.0) }
        }
    };
}

id!(/// A room of the apartment.
    RoomId);
id!(/// A piece of furniture (surface and/or container) of the apartment.
    FurnId);
id!(/// An object of the episode (goal classes and distractors).
    ObjId);

/// The two agents. `Main` is the one with the goal; `Helper` assists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum AgentId {
    Main = 0,
    Helper = 1,
}

impl AgentId {
    pub const BOTH: [AgentId; 2] = [AgentId::Main, AgentId::Helper];
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn other(self) -> AgentId {
        match self {
            AgentId::Main => AgentId::Helper,
            AgentId::Helper => AgentId::Main,
        }
    }
}

/// A hand. Grabs fill the right hand first, as in VirtualHome.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum Hand {
    Right = 0,
    Left = 1,
}
