//! The dynamic world state: plain serde data, hashed identically natively and in wasm.

use super::geom::Vec2;
use super::ids::{AgentId, FurnId, Hand, ObjId, RoomId};
use super::scene::Scene;
use rand::SeedableRng;
use rand_pcg::Pcg32;
use serde::{Deserialize, Serialize};

/// Where an object is. Exactly one place by construction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// ON a surface.
    On(FurnId),
    /// INSIDE a container.
    In(FurnId),
    /// In one hand of one agent.
    Held(AgentId, Hand),
}

impl Placement {
    pub fn furniture(self) -> Option<FurnId> {
        match self {
            Placement::On(f) | Placement::In(f) => Some(f),
            Placement::Held(..) => None,
        }
    }
    pub fn holder(self) -> Option<AgentId> {
        match self {
            Placement::Held(a, _) => Some(a),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct AgentState {
    /// `[x, y]` in metres.
    #[ts(as = "[f64; 2]")]
    pub pos: Vec2,
    pub room: RoomId,
    /// The furniture the agent stands at (VirtualHome's CLOSE), if any.
    pub near: Option<FurnId>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct State {
    /// World steps taken so far.
    pub step: u32,
    /// Placement of each object, indexed by `ObjId`.
    pub objects: Vec<Placement>,
    /// OPEN (true) / CLOSED per furniture; always false for furniture that cannot open.
    pub open: Vec<bool>,
    pub agents: [AgentState; 2],
    /// Resolves conflicting actions (docs/original.md §2.4); part of the state so a step is a pure function.
    /// Its 64-bit words do not fit a JavaScript number: treat it as opaque there.
    #[ts(type = "unknown")]
    pub rng: Pcg32,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    #[error("state has {got} object placements, the scene has {want} objects")]
    ObjectCount { got: usize, want: usize },
    #[error("state has {got} open flags, the apartment has {want} pieces of furniture")]
    OpenCount { got: usize, want: usize },
    #[error("object {0} is placed on/in furniture {1}, which does not exist")]
    NoFurniture(u16, u16),
    #[error("object {0} is ON furniture {1} ({2}), which is not a surface")]
    NotSurface(u16, u16, String),
    #[error("object {0} is INSIDE furniture {1} ({2}), which is not a container")]
    NotContainer(u16, u16, String),
    #[error("objects {0} and {1} are both in the {3:?} hand of the {2:?} agent")]
    SameHand(u16, u16, AgentId, Hand),
    #[error("furniture {0} ({1}) is marked open but cannot open")]
    OpenNotOpenable(u16, String),
    #[error("{0:?} agent is in room {1}, which does not exist")]
    AgentRoom(AgentId, u16),
    #[error("{0:?} agent position is not a finite point")]
    AgentPos(AgentId),
    #[error("{0:?} agent stands at furniture {1}, which does not exist")]
    AgentNear(AgentId, u16),
}

impl State {
    /// A state with all openables closed and the RNG seeded from `seed`.
    pub fn new(objects: Vec<Placement>, n_furniture: usize, agents: [AgentState; 2], seed: u64) -> Self {
        State { step: 0, objects, open: vec![false; n_furniture], agents, rng: Pcg32::seed_from_u64(seed) }
    }

    pub fn agent(&self, a: AgentId) -> &AgentState {
        &self.agents[a.index()]
    }
    pub fn place(&self, o: ObjId) -> Option<Placement> {
        self.objects.get(o.index()).copied()
    }
    /// What the agent holds, right hand first.
    pub fn hands(&self, a: AgentId) -> [Option<ObjId>; 2] {
        let mut h = [None, None];
        for (i, p) in self.objects.iter().enumerate() {
            if let Placement::Held(b, hand) = p {
                if *b == a {
                    h[*hand as usize] = Some(ObjId(i as u16));
                }
            }
        }
        h
    }
    pub fn free_hand(&self, a: AgentId) -> Option<Hand> {
        match self.hands(a) {
            [None, _] => Some(Hand::Right),
            [Some(_), None] => Some(Hand::Left),
            _ => None,
        }
    }
    pub fn is_open(&self, f: FurnId) -> bool {
        self.open.get(f.index()).copied().unwrap_or(false)
    }
    /// Objects ON or INSIDE a piece of furniture.
    pub fn contents(&self, f: FurnId) -> impl Iterator<Item = (ObjId, Placement)> + '_ {
        self.objects
            .iter()
            .enumerate()
            .filter(move |(_, p)| p.furniture() == Some(f))
            .map(|(i, p)| (ObjId(i as u16), *p))
    }

    /// FNV-1a 64 of the canonical JSON: identical natively and in wasm.
    pub fn hash(&self) -> u64 {
        // Serialising plain data to a Vec cannot fail.
        let bytes = serde_json::to_vec(self).unwrap_or_default();
        fnv1a(&bytes)
    }
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash())
    }

    /// Checks a state read from outside against its scene.
    pub fn validate(&self, scene: &Scene) -> Result<(), StateError> {
        use StateError as E;
        let apt = &scene.apartment;
        let nf = apt.furniture().len();
        if self.objects.len() != scene.num_objects() {
            return Err(E::ObjectCount { got: self.objects.len(), want: scene.num_objects() });
        }
        if self.open.len() != nf {
            return Err(E::OpenCount { got: self.open.len(), want: nf });
        }
        let mut hands: [[Option<u16>; 2]; 2] = [[None; 2]; 2];
        for (i, p) in self.objects.iter().enumerate() {
            let i = i as u16;
            match *p {
                Placement::On(f) | Placement::In(f) => {
                    let Some(fu) = apt.furn(f) else { return Err(E::NoFurniture(i, f.0)) };
                    if matches!(p, Placement::On(_)) && !fu.surface {
                        return Err(E::NotSurface(i, f.0, fu.class.clone()));
                    }
                    if matches!(p, Placement::In(_)) && !fu.container {
                        return Err(E::NotContainer(i, f.0, fu.class.clone()));
                    }
                }
                Placement::Held(a, h) => {
                    let slot = &mut hands[a.index()][h as usize];
                    if let Some(j) = *slot {
                        return Err(E::SameHand(j, i, a, h));
                    }
                    *slot = Some(i);
                }
            }
        }
        for (i, &o) in self.open.iter().enumerate() {
            if o && !apt.furniture()[i].openable {
                return Err(E::OpenNotOpenable(i as u16, apt.furniture()[i].class.clone()));
            }
        }
        for a in AgentId::BOTH {
            let s = self.agent(a);
            if apt.room(s.room).is_none() {
                return Err(E::AgentRoom(a, s.room.0));
            }
            if !s.pos.is_finite() {
                return Err(E::AgentPos(a));
            }
            if let Some(f) = s.near {
                if apt.furn(f).is_none() {
                    return Err(E::AgentNear(a, f.0));
                }
            }
        }
        Ok(())
    }
}

pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// SplitMix64's finaliser: spreads nearby seeds into unrelated ones.
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
