//! The 136 predicates of O-WAH in the original order (docs/original.md §3.3): 12 objects × 11
//! containers (index 11·i_obj + i_cont), then character-in-room for the 4 room kinds.

use crate::world::{AgentId, ContainerClass, GoalClass, Placement, RoomKind, Scene, State};

pub const N_OBJ: usize = 12;
pub const N_CONT: usize = 11;
/// Number of predicates, p in the paper.
pub const N_PRED: usize = N_OBJ * N_CONT + 4;
/// Count classes 0..=8 (c = 9 in the paper).
pub const MAX_COUNT: u8 = 8;

/// A predicate count vector, one value in 0..=8 per predicate.
pub type Counts = [u8; N_PRED];

pub fn pred_index(obj: GoalClass, cont: ContainerClass) -> usize {
    N_CONT * obj.index() + cont.index()
}

pub fn room_pred_index(room: RoomKind) -> usize {
    N_OBJ * N_CONT + room.index()
}

/// The (object, container) pair of an object-container predicate.
pub fn pred_pair(i: usize) -> Option<(GoalClass, ContainerClass)> {
    (i < N_OBJ * N_CONT).then(|| (GoalClass::ALL[i / N_CONT], ContainerClass::ALL[i % N_CONT]))
}

/// The original's predicate names, e.g. `on_plate_kitchentable`, `inside_salmon_fridge`,
/// `holds_plate_character`, `inside_character_kitchen`.
pub fn pred_name(i: usize) -> String {
    match pred_pair(i) {
        Some((o, c)) => {
            let rel = if c == ContainerClass::Character {
                "holds"
            } else if c.is_surface_goal() {
                "on"
            } else {
                "inside"
            };
            format!("{rel}_{}_{}", o.name(), c.name())
        }
        None => format!("inside_character_{}", RoomKind::ALL[i - N_OBJ * N_CONT].name()),
    }
}

/// Counts of ON/INSIDE/HOLD edges from goal-class objects to predicate containers, and
/// of agents per room kind, each capped at 8. An object ON a stove and one INSIDE it
/// both count for (object, stove), as the original counts edges by class pair.
pub fn counts(scene: &Scene, state: &State) -> Counts {
    let mut c = [0u8; N_PRED];
    let apt = &scene.apartment;
    for (i, p) in state.objects.iter().enumerate() {
        let Some(g) = scene.goal_class(crate::world::ObjId(i as u16)) else { continue };
        let cont = match *p {
            Placement::On(f) | Placement::In(f) => apt.pred_class(f),
            Placement::Held(..) => Some(ContainerClass::Character),
        };
        if let Some(k) = cont {
            let v = &mut c[pred_index(g, k)];
            *v = (*v + 1).min(MAX_COUNT);
        }
    }
    for a in AgentId::BOTH {
        if let Some(r) = apt.room(state.agent(a).room) {
            let v = &mut c[room_pred_index(r.kind)];
            *v = (*v + 1).min(MAX_COUNT);
        }
    }
    c
}
