//! The transition function. Both agents' actions are checked against the state before
//! the step, conflicts on the same subject are settled by the state's RNG (docs/original.md §2.4),
//! then the valid actions are applied. A failed action changes nothing.

use super::action::{Action, Effect, Failure, Outcome, Target, REACH};
use super::geom::Vec2;
use super::ids::{AgentId, FurnId, ObjId, RoomId};
use super::scene::Scene;
use super::state::{Placement, State};
use rand::Rng;

/// A walk ends this close to the target point.
const ARRIVE_EPS: f64 = 1e-9;

/// Pure step: returns the next state and each agent's outcome (`[main, helper]`).
pub fn step(scene: &Scene, state: &State, actions: [Action; 2]) -> (State, [Outcome; 2]) {
    let mut next = state.clone();
    let out = step_mut(scene, &mut next, actions);
    (next, out)
}

/// In-place step, for hot loops.
pub fn step_mut(scene: &Scene, state: &mut State, actions: [Action; 2]) -> [Outcome; 2] {
    let mut ok = [check(scene, state, AgentId::Main, &actions[0]), check(scene, state, AgentId::Helper, &actions[1])];
    // Same first subject, fewer than two walks: only one randomly chosen agent acts.
    if let (Some(a), Some(b)) = (actions[0].subject(), actions[1].subject()) {
        let walks = actions.iter().filter(|x| x.is_walk()).count();
        if a == b && walks < 2 && ok[0].is_ok() && ok[1].is_ok() {
            let loser = (state.rng.next_u32() & 1) as usize;
            ok[loser] = Err(Failure::Conflict);
        }
    }
    // Walk targets are resolved on the state before the step.
    let plans: [Result<Plan, Failure>; 2] = [0, 1].map(|i| ok[i].map(|_| plan(scene, state, &actions[i])));
    let mut out: [Outcome; 2] = [Ok(Effect::Nothing); 2];
    for (i, p) in plans.into_iter().enumerate() {
        out[i] = p.map(|p| apply(scene, state, AgentId::BOTH[i], p));
    }
    state.step += 1;
    out
}

/// Whether `agent` may do `action` now; `Ok` carries nothing, `apply` computes the effect.
pub fn check(scene: &Scene, s: &State, agent: AgentId, action: &Action) -> Result<(), Failure> {
    let apt = &scene.apartment;
    let obj = |o: ObjId| s.place(o).ok_or(Failure::UnknownObject { obj: o });
    let furn = |f: FurnId| apt.furn(f).ok_or(Failure::UnknownFurniture { furniture: f });
    let near = s.agent(agent).near;
    match *action {
        Action::Noop => Ok(()),
        Action::Walktowards { target } => match target {
            Target::Room(r) => apt.room(r).map(|_| ()).ok_or(Failure::UnknownRoom { room: r }),
            Target::Furniture(f) => furn(f).map(|_| ()),
            Target::Object(o) => match obj(o)? {
                Placement::Held(h, _) => Err(if h == agent { Failure::AlreadyHolding } else { Failure::HeldBy { holder: h } }),
                _ => Ok(()),
            },
            Target::Agent(a) if a == agent => Err(Failure::WalkToSelf),
            Target::Agent(_) => Ok(()),
        },
        Action::Give { obj: o } => {
            if obj(o)?.holder() != Some(agent) {
                return Err(Failure::NotHolding);
            }
            let (me, other) = (s.agent(agent), s.agent(agent.other()));
            if me.room != other.room || me.pos.dist(other.pos) > REACH {
                return Err(Failure::TooFar);
            }
            s.free_hand(agent.other()).map(|_| ()).ok_or(Failure::OtherHandsFull)
        }
        Action::Grab { obj: o } => {
            let p = obj(o)?;
            if let Placement::Held(h, _) = p {
                return Err(if h == agent { Failure::AlreadyHolding } else { Failure::HeldBy { holder: h } });
            }
            let f = p.furniture().ok_or(Failure::NotClose)?;
            if near != Some(f) {
                return Err(Failure::NotClose);
            }
            if matches!(p, Placement::In(_)) && furn(f)?.openable && !s.is_open(f) {
                return Err(Failure::InsideClosed { container: f });
            }
            s.free_hand(agent).map(|_| ()).ok_or(Failure::HandsFull)
        }
        Action::Open { furniture: f } => {
            if !furn(f)?.openable {
                return Err(Failure::NotOpenable);
            }
            if near != Some(f) {
                return Err(Failure::NotClose);
            }
            if s.free_hand(agent).is_none() {
                return Err(Failure::HandsFull);
            }
            if s.is_open(f) {
                return Err(Failure::AlreadyOpen);
            }
            Ok(())
        }
        Action::Close { furniture: f } => {
            if !furn(f)?.openable {
                return Err(Failure::NotOpenable);
            }
            if near != Some(f) {
                return Err(Failure::NotClose);
            }
            if !s.is_open(f) {
                return Err(Failure::AlreadyClosed);
            }
            Ok(())
        }
        Action::Putback { obj: o, furniture: f } | Action::Putin { obj: o, furniture: f } => {
            let inside = matches!(action, Action::Putin { .. });
            let p = obj(o)?;
            let fu = furn(f)?;
            if p.holder() != Some(agent) {
                return Err(Failure::NotHolding);
            }
            if inside && !fu.container {
                return Err(Failure::NotContainer);
            }
            if !inside && !fu.surface {
                return Err(Failure::NotSurface);
            }
            if near != Some(f) {
                return Err(Failure::NotClose);
            }
            if inside && fu.openable && !s.is_open(f) {
                return Err(Failure::ContainerClosed);
            }
            Ok(())
        }
    }
}

/// Where a walk to `target` ends: the point, its room, and the furniture it makes the
/// agent close to. `check` must have accepted the walk.
pub fn walk_goal(scene: &Scene, s: &State, target: Target) -> (Vec2, RoomId, Option<FurnId>) {
    let apt = &scene.apartment;
    let f = match target {
        Target::Room(r) => return (apt.rooms()[r.index()].rect.center(), r, None),
        Target::Furniture(f) => f,
        Target::Object(o) => s.objects[o.index()].furniture().unwrap_or(FurnId(0)),
        Target::Agent(a) => {
            let x = s.agent(a);
            return (x.pos, x.room, x.near);
        }
    };
    (apt.stand(f), apt.furniture()[f.index()].room, Some(f))
}

/// Applies a checked action at once, a walk included (the planner's symbolic step:
/// walking is a teleport there, as in the original's planning simulator).
pub fn apply_instant(scene: &Scene, s: &mut State, agent: AgentId, action: &Action) -> Effect {
    match *action {
        Action::Walktowards { target } => {
            let (to, room, near) = walk_goal(scene, s, target);
            let a = &mut s.agents[agent.index()];
            a.pos = to;
            a.room = room;
            a.near = near;
            Effect::Arrived
        }
        a => apply(scene, s, agent, Plan::Act(a)),
    }
}

/// A checked action with its walk goal resolved.
enum Plan {
    Act(Action),
    Walk { to: Vec2, room: RoomId, near: Option<FurnId> },
}

fn plan(scene: &Scene, s: &State, action: &Action) -> Plan {
    match *action {
        Action::Walktowards { target } => {
            let (to, room, near) = walk_goal(scene, s, target);
            Plan::Walk { to, room, near }
        }
        a => Plan::Act(a),
    }
}

fn apply(scene: &Scene, s: &mut State, agent: AgentId, plan: Plan) -> Effect {
    match plan {
        Plan::Walk { to, room, near } => walk(scene, s, agent, to, room, near),
        Plan::Act(Action::Grab { obj }) => {
            if let Some(hand) = s.free_hand(agent) {
                s.objects[obj.index()] = Placement::Held(agent, hand);
            }
            Effect::Grabbed
        }
        Plan::Act(Action::Open { furniture }) => {
            s.open[furniture.index()] = true;
            Effect::Opened
        }
        Plan::Act(Action::Close { furniture }) => {
            s.open[furniture.index()] = false;
            Effect::Closed
        }
        Plan::Act(Action::Putback { obj, furniture }) => {
            s.objects[obj.index()] = Placement::On(furniture);
            Effect::Put
        }
        Plan::Act(Action::Putin { obj, furniture }) => {
            s.objects[obj.index()] = Placement::In(furniture);
            Effect::Put
        }
        // Checked before the step; if the other agent filled its last hand in the same
        // step (it acts first), the object stays with the giver.
        Plan::Act(Action::Give { obj }) => match s.free_hand(agent.other()) {
            Some(hand) => {
                s.objects[obj.index()] = Placement::Held(agent.other(), hand);
                Effect::Given
            }
            None => Effect::Nothing,
        },
        Plan::Act(_) => Effect::Nothing,
    }
}

fn walk(scene: &Scene, s: &mut State, agent: AgentId, to: Vec2, to_room: RoomId, near: Option<FurnId>) -> Effect {
    let me = s.agents[agent.index()];
    if me.room == to_room && me.pos.dist(to) <= ARRIVE_EPS && (near.is_none() || me.near == near) {
        s.agents[agent.index()].near = near;
        return Effect::Arrived;
    }
    let route = scene.apartment.nav().route(me.pos, me.room, to, to_room);
    let mut left = scene.agents[agent.index()].speed;
    let (mut pos, mut room) = (me.pos, me.room);
    let mut arrived = false;
    for (k, w) in route.iter().enumerate() {
        room = w.room;
        let d = pos.dist(w.at);
        if d <= left + ARRIVE_EPS {
            left -= d;
            pos = w.at;
            match route.get(k + 1) {
                Some(nx) => room = nx.room,
                None => arrived = true,
            }
        } else {
            pos = pos.towards(w.at, left);
            break;
        }
    }
    let a = &mut s.agents[agent.index()];
    a.pos = pos;
    a.room = room;
    if arrived {
        a.near = near;
        Effect::Arrived
    } else {
        a.near = None;
        Effect::Walking
    }
}
