//! Subgoals of the hierarchical planner and their heuristic action scripts (docs/original.md §4.2).

use crate::task::{Goal, Rel};
use crate::world::{check, Action, AgentId, FurnId, ObjId, Placement, Scene, State, Target};
use serde::{Deserialize, Serialize};

/// A tree node of the planner: bring one object instance to one container instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Subgoal {
    /// put / putIn `obj` on / in `furniture`. While the object is not held, the
    /// script ends with the grab (grabbing is its own subgoal step, as in the original).
    Put { obj: ObjId, furniture: FurnId, rel: Rel },
}

impl Subgoal {
    pub fn obj(&self) -> ObjId {
        match *self {
            Subgoal::Put { obj, .. } => obj,
        }
    }
}

/// The subgoals open to `agent` towards `goal`: every instance of an unsatisfied
/// predicate's class not already in place, except objects the other agent holds and
/// objects in `exclude` (e.g. the one the other agent is heading for). With both
/// hands full only subgoals about held objects remain, and none that need opening.
///
/// Unlike the original, the last free hand is not filled while a held object still
/// waits for a closed container to be opened: opening needs a free hand, and the
/// original planner could deadlock holding two objects before a closed dishwasher.
pub fn subgoals(scene: &Scene, s: &State, goal: &Goal, agent: AgentId, exclude: &[ObjId], out: &mut Vec<Subgoal>) {
    out.clear();
    let hands = s.hands(agent);
    let full = hands.iter().all(|h| h.is_some());
    let one_free = hands.iter().filter(|h| h.is_none()).count() == 1;
    let keep_hand_free = one_free && held_needs_open(scene, s, goal, agent);
    for (k, p) in goal.preds.iter().enumerate() {
        if goal.satisfied_count(scene, s, k) >= p.count {
            continue;
        }
        for o in scene.object_ids() {
            if scene.goal_class(o) != Some(p.obj) || exclude.contains(&o) {
                continue;
            }
            let pl = s.objects[o.index()];
            if p.rel.holds(pl, p.container) {
                continue;
            }
            match pl.holder() {
                Some(h) if h != agent => continue,
                None if full || keep_hand_free => continue,
                _ => {}
            }
            let sg = Subgoal::Put { obj: o, furniture: p.container, rel: p.rel };
            if full && needs_open(scene, s, agent, &sg) {
                continue;
            }
            if !out.contains(&sg) {
                out.push(sg);
            }
        }
    }
}

/// Some held object's unsatisfied goal container is closed.
fn held_needs_open(scene: &Scene, s: &State, goal: &Goal, agent: AgentId) -> bool {
    s.hands(agent).into_iter().flatten().any(|o| {
        goal.preds.iter().enumerate().any(|(k, p)| {
            scene.goal_class(o) == Some(p.obj)
                && p.rel == Rel::Inside
                && scene.apartment.furniture()[p.container.index()].openable
                && !s.is_open(p.container)
                && goal.satisfied_count(scene, s, k) < p.count
        })
    })
}

fn needs_open(scene: &Scene, s: &State, agent: AgentId, sg: &Subgoal) -> bool {
    let Subgoal::Put { obj, furniture, rel } = *sg;
    let closed = |f: FurnId| scene.apartment.furniture()[f.index()].openable && !s.is_open(f);
    match s.objects[obj.index()] {
        Placement::Held(a, _) if a == agent => rel == Rel::Inside && closed(furniture),
        Placement::In(g) => closed(g),
        _ => false,
    }
}

/// The primitive actions that carry out (one step of) a subgoal from `s`:
/// find (walk, open the container) + grab, or walk + open + put.
pub fn script(scene: &Scene, s: &State, agent: AgentId, sg: &Subgoal, out: &mut Vec<Action>) {
    out.clear();
    let Subgoal::Put { obj, furniture, rel } = *sg;
    let near = s.agent(agent).near;
    let closed = |f: FurnId| scene.apartment.furniture()[f.index()].openable && !s.is_open(f);
    match s.objects[obj.index()] {
        Placement::Held(a, _) if a == agent => {
            if near != Some(furniture) {
                out.push(Action::Walktowards { target: Target::Furniture(furniture) });
            }
            if rel == Rel::Inside && closed(furniture) {
                out.push(Action::Open { furniture });
            }
            out.push(match rel {
                Rel::On => Action::Putback { obj, furniture },
                Rel::Inside => Action::Putin { obj, furniture },
            });
        }
        Placement::Held(..) => {}
        p => {
            let g = p.furniture().unwrap_or(furniture);
            if near != Some(g) {
                out.push(Action::Walktowards { target: Target::Object(obj) });
            }
            if matches!(p, Placement::In(_)) && closed(g) {
                out.push(Action::Open { furniture: g });
            }
            out.push(Action::Grab { obj });
        }
    }
}

/// Whether `a` can be done now, treating a walk as always possible once checked.
pub fn valid(scene: &Scene, s: &State, agent: AgentId, a: &Action) -> bool {
    check(scene, s, agent, a).is_ok()
}
