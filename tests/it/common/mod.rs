//! A tiny hand-built scene for table tests: two rooms, one door, a fridge, a table,
//! a dishwasher and a sofa, and a few objects.
#![allow(dead_code)]

use nopa::world::*;

pub mod runs;

pub const FRIDGE: FurnId = FurnId(0);
pub const TABLE: FurnId = FurnId(1);
pub const DISHWASHER: FurnId = FurnId(2);
pub const SOFA: FurnId = FurnId(3);
pub const TV: FurnId = FurnId(4);
pub const PLATE: ObjId = ObjId(0);
pub const APPLE: ObjId = ObjId(1);
pub const FORK: ObjId = ObjId(2);
pub const REMOTE: ObjId = ObjId(3);
pub const BOOK: ObjId = ObjId(4);
pub const KITCHEN: RoomId = RoomId(0);
pub const LIVING: RoomId = RoomId(1);

/// A piece of furniture: class, room, footprint, and whether it is a surface, a
/// container, openable.
pub fn furniture(class: &str, room: u16, rect: Rect, surface: bool, container: bool, openable: bool) -> Furniture {
    Furniture { class: class.into(), room: RoomId(room), rect, surface, container, openable, stand: None }
}

pub fn scene() -> Scene {
    let f = furniture;
    let spec = ApartmentSpec {
        name: "tiny".into(),
        rooms: vec![
            Room { kind: RoomKind::Kitchen, rect: Rect::new(0.0, 0.0, 5.0, 4.0) },
            Room { kind: RoomKind::Livingroom, rect: Rect::new(5.0, 0.0, 10.0, 4.0) },
        ],
        doors: vec![Door { rooms: [KITCHEN, LIVING], at: Vec2::new(5.0, 2.0) }],
        furniture: vec![
            f("fridge", 0, Rect::new(0.1, 0.1, 0.9, 0.8), false, true, true),
            f("kitchentable", 0, Rect::new(2.0, 1.5, 3.4, 2.4), true, false, false),
            f("dishwasher", 0, Rect::new(4.0, 0.1, 4.6, 0.7), false, true, true),
            f("sofa", 1, Rect::new(7.0, 3.0, 9.0, 3.9), true, false, false),
            f("tv", 1, Rect::new(7.0, 0.1, 8.0, 0.4), false, false, false),
        ],
    };
    let objs = ["plate", "apple", "cutleryfork", "remotecontrol", "book"];
    Scene::new(
        Apartment::new(spec).expect("tiny apartment is valid"),
        objs.iter().map(|c| ObjectSpec { class: c.to_string() }).collect(),
        [AgentSpec::default(); 2],
    )
    .expect("tiny scene is valid")
}

pub fn state(scene: &Scene) -> State {
    let agents = [
        AgentState { pos: Vec2::new(1.0, 3.0), room: KITCHEN, near: None },
        AgentState { pos: Vec2::new(8.0, 2.0), room: LIVING, near: None },
    ];
    State::new(
        vec![Placement::On(TABLE), Placement::In(FRIDGE), Placement::On(TABLE), Placement::On(SOFA), Placement::On(SOFA)],
        scene.apartment.furniture().len(),
        agents,
        7,
    )
}

/// The main agent standing at `f`.
pub fn at(scene: &Scene, mut s: State, who: AgentId, f: FurnId) -> State {
    let a = &mut s.agents[who.index()];
    a.pos = scene.apartment.stand(f);
    a.room = scene.apartment.furniture()[f.index()].room;
    a.near = Some(f);
    s
}

/// Apartment 3, "stock fridge", seed 10056 (a golden episode): every goal predicate is
/// INSIDE the one fridge, and no object starts in it.
pub fn fridge_episode() -> nopa::task::Episode {
    let apt = canonical::canonical(3).expect("apartment 3");
    nopa::task::Episode::sample(&apt, Some(3), nopa::task::TaskType::PutFridge, 10056).expect("episode")
}
