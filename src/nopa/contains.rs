//! When does a particle's predicted plan "contain" the main agent's observed action
//! (GoalInf, paper Alg. 2)? The original compared action strings; here:
//!
//! - `grab`: some planned grab of an object of the same class;
//! - `putback` / `putin`: some planned put of the same class into the same container
//!   instance, with the same relation;
//! - `open` / `close`: the same furniture instance is opened / closed in the plan;
//! - `walktowards`: the walk heads for a goal-relevant target of the plan — an object
//!   of a class the plan walks to, or the furniture a planned walk ends at (a planned
//!   walk to an object ends at that object's furniture). Walks to rooms carry no
//!   evidence about the goal and reject nothing;
//! - `noop` rejects nothing.
//!
//! Unlike the string rule, a walk to the fridge matches a plan that walks to the salmon
//! inside it, and a grab matches any instance of the class (the planner's choice of
//! instance is arbitrary).

use crate::world::{Action, FurnId, Scene, State, Target};

/// Where a walk to `t` ends, in `s`, and the class of its object target if any.
fn destination<'a>(scene: &'a Scene, s: &State, t: Target) -> (Option<FurnId>, Option<&'a str>) {
    match t {
        Target::Room(_) | Target::Agent(_) => (None, None),
        Target::Furniture(f) => (Some(f), None),
        Target::Object(o) => {
            let f = s.objects.get(o.index()).and_then(|p| p.furniture());
            let class = (o.index() < scene.num_objects()).then(|| scene.class(o));
            (f, class)
        }
    }
}

/// Whether `observed` (done in `now`) is part of `plan` (predicted from `then`, with
/// `states[i]` the state before `plan[i]` is `then` for i = 0, else `states[i-1]`).
pub fn contains(scene: &Scene, now: &State, observed: &Action, plan: &[Action], before: &[&State]) -> bool {
    let class = |o: crate::world::ObjId| (o.index() < scene.num_objects()).then(|| scene.class(o));
    match *observed {
        // A handover or a walk to the other agent says nothing about the main agent's goal.
        Action::Noop | Action::Give { .. } | Action::Walktowards { target: Target::Room(_) | Target::Agent(_) } => true,
        Action::Walktowards { target } => {
            let (f, c) = destination(scene, now, target);
            plan.iter().zip(before).any(|(a, s)| match *a {
                Action::Walktowards { target: pt } => {
                    let (pf, pc) = destination(scene, s, pt);
                    (f.is_some() && f == pf) || (c.is_some() && c == pc)
                }
                _ => false,
            })
        }
        Action::Grab { obj } => plan.iter().any(|a| matches!(*a, Action::Grab { obj: p } if class(p) == class(obj))),
        Action::Putback { obj, furniture } => plan
            .iter()
            .any(|a| matches!(*a, Action::Putback { obj: p, furniture: f } if f == furniture && class(p) == class(obj))),
        Action::Putin { obj, furniture } => plan
            .iter()
            .any(|a| matches!(*a, Action::Putin { obj: p, furniture: f } if f == furniture && class(p) == class(obj))),
        Action::Open { furniture } => plan.iter().any(|a| matches!(*a, Action::Open { furniture: f } if f == furniture)),
        Action::Close { furniture } => plan.iter().any(|a| matches!(*a, Action::Close { furniture: f } if f == furniture)),
    }
}
