//! The static floor plan: rooms, doors, furniture. Validated on construction and on
//! deserialisation, so every `Apartment` in the program is well formed.

use super::classes::{ContainerClass, RoomKind};
use super::geom::{Rect, Vec2};
use super::ids::{FurnId, RoomId};
use super::nav::{NavGraph, Portal};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Room {
    pub kind: RoomKind,
    pub rect: Rect,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Door {
    pub rooms: [RoomId; 2],
    /// Where the door crosses the wall; lies on the boundary of both rooms.
    pub at: Vec2,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Furniture {
    pub class: String,
    pub room: RoomId,
    /// Footprint on the floor plan.
    pub rect: Rect,
    /// Objects can be put ON it.
    #[serde(default)]
    pub surface: bool,
    /// Objects can be put INSIDE it.
    #[serde(default)]
    pub container: bool,
    /// Has an OPEN/CLOSED state; its inside is reachable only when open.
    #[serde(default)]
    pub openable: bool,
    /// Where an agent stands to use it; computed when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stand: Option<Vec2>,
}

/// What an apartment file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ApartmentSpec {
    pub name: String,
    pub rooms: Vec<Room>,
    pub doors: Vec<Door>,
    pub furniture: Vec<Furniture>,
}

/// A validated apartment with its derived navigation data.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "ApartmentSpec", into = "ApartmentSpec")]
pub struct Apartment {
    spec: ApartmentSpec,
    /// Stand point per furniture (spec value or computed).
    stands: Vec<Vec2>,
    /// Predicate container class per furniture, if it is one of the 10 goal containers.
    pred_class: Vec<Option<ContainerClass>>,
    nav: NavGraph,
}

impl PartialEq for Apartment {
    fn eq(&self, o: &Self) -> bool {
        self.spec == o.spec
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ApartmentError {
    #[error("apartment has no rooms")]
    NoRooms,
    #[error("apartment has {0} rooms; at most 64 are supported")]
    TooMany(usize),
    #[error("room {0} has an invalid rectangle {1:?} (need finite x0 < x1, y0 < y1)")]
    BadRoomRect(usize, Rect),
    #[error("door {door} names room {room}, but the apartment has {n} rooms")]
    DoorRoom { door: usize, room: u16, n: usize },
    #[error("door {0} joins room {1} to itself")]
    DoorSelf(usize, u16),
    #[error("door {door} at ({x:.2}, {y:.2}) is not on the boundary of room {room}")]
    DoorOff { door: usize, room: u16, x: f64, y: f64 },
    #[error("furniture {furn} ({class}) is in room {room}, but the apartment has {n} rooms")]
    FurnRoom { furn: usize, class: String, room: u16, n: usize },
    #[error("furniture {0} ({1}) has an invalid footprint {2:?}")]
    BadFurnRect(usize, String, Rect),
    #[error("furniture {0} has an empty class name")]
    EmptyClass(usize),
    #[error("furniture {0} ({1}) is openable but neither surface nor container")]
    OpenableNothing(usize, String),
    #[error("furniture {0} ({1}) has its stand point outside room {2}")]
    StandOff(usize, String, u16),
    #[error("rooms {0:?} cannot be reached from room 0 through the doors")]
    Disconnected(Vec<u16>),
}

/// How far a door may sit from a room's boundary and still join it (metres).
pub const DOOR_TOL: f64 = 0.35;
/// Gap between a furniture footprint and the stand point in front of it.
const STAND_GAP: f64 = 0.35;

impl TryFrom<ApartmentSpec> for Apartment {
    type Error = ApartmentError;
    fn try_from(spec: ApartmentSpec) -> Result<Self, ApartmentError> {
        Apartment::new(spec)
    }
}
impl From<Apartment> for ApartmentSpec {
    fn from(a: Apartment) -> Self {
        a.spec
    }
}

impl Apartment {
    pub fn new(spec: ApartmentSpec) -> Result<Self, ApartmentError> {
        use ApartmentError as E;
        let n = spec.rooms.len();
        if n == 0 {
            return Err(E::NoRooms);
        }
        if n > 64 || spec.furniture.len() > u16::MAX as usize || spec.doors.len() > 256 {
            return Err(E::TooMany(n));
        }
        for (i, r) in spec.rooms.iter().enumerate() {
            if !r.rect.is_valid() {
                return Err(E::BadRoomRect(i, r.rect));
            }
        }
        for (i, d) in spec.doors.iter().enumerate() {
            for r in d.rooms {
                if r.index() >= n {
                    return Err(E::DoorRoom { door: i, room: r.0, n });
                }
                let rect = spec.rooms[r.index()].rect;
                if !d.at.is_finite() || !on_boundary(&rect, d.at) {
                    return Err(E::DoorOff { door: i, room: r.0, x: d.at.x, y: d.at.y });
                }
            }
            if d.rooms[0] == d.rooms[1] {
                return Err(E::DoorSelf(i, d.rooms[0].0));
            }
        }
        let mut stands = Vec::with_capacity(spec.furniture.len());
        for (i, f) in spec.furniture.iter().enumerate() {
            if f.class.trim().is_empty() {
                return Err(E::EmptyClass(i));
            }
            if f.room.index() >= n {
                return Err(E::FurnRoom { furn: i, class: f.class.clone(), room: f.room.0, n });
            }
            if !f.rect.is_valid() {
                return Err(E::BadFurnRect(i, f.class.clone(), f.rect));
            }
            if f.openable && !f.surface && !f.container {
                return Err(E::OpenableNothing(i, f.class.clone()));
            }
            let room = spec.rooms[f.room.index()].rect;
            let stand = match f.stand {
                Some(p) if p.is_finite() && room.contains(p, 1e-9) => p,
                Some(_) => return Err(E::StandOff(i, f.class.clone(), f.room.0)),
                None => stand_point(&room, &f.rect),
            };
            stands.push(stand);
        }
        let portals: Vec<Portal> = spec.doors.iter().map(|d| Portal { at: d.at, rooms: d.rooms }).collect();
        let nav = NavGraph::new(n, &portals);
        let unreached = nav.unreachable_from(RoomId(0));
        if !unreached.is_empty() {
            return Err(E::Disconnected(unreached.into_iter().map(|r| r.0).collect()));
        }
        let pred_class = spec
            .furniture
            .iter()
            .map(|f| ContainerClass::from_name(&f.class).filter(|c| *c != ContainerClass::Character))
            .collect();
        Ok(Apartment { spec, stands, pred_class, nav })
    }

    pub fn spec(&self) -> &ApartmentSpec {
        &self.spec
    }
    pub fn name(&self) -> &str {
        &self.spec.name
    }
    pub fn rooms(&self) -> &[Room] {
        &self.spec.rooms
    }
    pub fn doors(&self) -> &[Door] {
        &self.spec.doors
    }
    pub fn furniture(&self) -> &[Furniture] {
        &self.spec.furniture
    }
    pub fn furn(&self, f: FurnId) -> Option<&Furniture> {
        self.spec.furniture.get(f.index())
    }
    pub fn room(&self, r: RoomId) -> Option<&Room> {
        self.spec.rooms.get(r.index())
    }
    pub fn stand(&self, f: FurnId) -> Vec2 {
        self.stands[f.index()]
    }
    pub fn pred_class(&self, f: FurnId) -> Option<ContainerClass> {
        self.pred_class[f.index()]
    }
    pub fn nav(&self) -> &NavGraph {
        &self.nav
    }
    /// All furniture of a predicate container class, in id order.
    pub fn furniture_of(&self, c: ContainerClass) -> Vec<FurnId> {
        (0..self.spec.furniture.len())
            .filter(|&i| self.pred_class[i] == Some(c))
            .map(|i| FurnId(i as u16))
            .collect()
    }
    /// All furniture whose class name is `class`.
    pub fn furniture_named(&self, class: &str) -> Vec<FurnId> {
        (0..self.spec.furniture.len())
            .filter(|&i| self.spec.furniture[i].class == class)
            .map(|i| FurnId(i as u16))
            .collect()
    }
    /// Bounding box of all rooms.
    pub fn bounds(&self) -> Rect {
        let mut b = self.spec.rooms[0].rect;
        for r in &self.spec.rooms {
            b = Rect::new(b.x0.min(r.rect.x0), b.y0.min(r.rect.y0), b.x1.max(r.rect.x1), b.y1.max(r.rect.y1));
        }
        b
    }
}

fn on_boundary(r: &Rect, p: Vec2) -> bool {
    if !r.contains(p, DOOR_TOL) {
        return false;
    }
    let d = (p.x - r.x0).abs().min((p.x - r.x1).abs()).min((p.y - r.y0).abs()).min((p.y - r.y1).abs());
    d <= DOOR_TOL
}

/// A point in front of the footprint's side that faces the room centre.
fn stand_point(room: &Rect, f: &Rect) -> Vec2 {
    let c = f.center();
    let rc = room.center();
    // Space between each side of the footprint and the room wall it faces.
    let sides = [
        (f.x0 - room.x0, Vec2::new(f.x0 - STAND_GAP, c.y)),
        (room.x1 - f.x1, Vec2::new(f.x1 + STAND_GAP, c.y)),
        (f.y0 - room.y0, Vec2::new(c.x, f.y0 - STAND_GAP)),
        (room.y1 - f.y1, Vec2::new(c.x, f.y1 + STAND_GAP)),
    ];
    let mut best = sides[0];
    for s in sides {
        // Prefer the side with the most room; break near-ties towards the room centre.
        let better = s.0 > best.0 + 0.3 || ((s.0 - best.0).abs() <= 0.3 && s.1.dist(rc) < best.1.dist(rc));
        if better {
            best = s;
        }
    }
    room.clamp(best.1, 0.2)
}
