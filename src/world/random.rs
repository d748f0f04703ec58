//! Seeded random actions: for property tests, determinism rollouts and benchmarks.
//! Mostly sensible actions (so rollouts reach interesting states), some nonsense ones
//! (unknown ids, impossible puts) so failures are exercised too.

use super::action::{Action, Target};
use super::ids::{AgentId, FurnId, ObjId, RoomId};
use super::scene::Scene;
use super::state::State;
use super::step::step_mut;
use rand::{Rng, RngExt, SeedableRng};
use rand_pcg::Pcg32;

pub fn random_action(scene: &Scene, s: &State, agent: AgentId, rng: &mut impl Rng) -> Action {
    let nf = scene.apartment.furniture().len() as u16;
    let no = scene.num_objects() as u16;
    let nr = scene.apartment.rooms().len() as u16;
    let me = s.agent(agent);
    let furn = |rng: &mut dyn rand::Rng| FurnId(rng.random_range(0..nf.max(1)));
    let obj = |rng: &mut dyn rand::Rng| ObjId(rng.random_range(0..no.max(1)));
    let held: Vec<ObjId> = s.hands(agent).into_iter().flatten().collect();
    let here = me.near.unwrap_or_else(|| furn(rng));
    match rng.random_range(0..100) {
        0..=24 => Action::Walktowards { target: Target::Furniture(furn(rng)) },
        25..=34 => Action::Walktowards { target: Target::Object(obj(rng)) },
        35..=39 => Action::Walktowards { target: Target::Room(RoomId(rng.random_range(0..nr))) },
        40..=54 => {
            // Something at the furniture the agent stands at, if any.
            let local: Vec<ObjId> = s.contents(here).map(|(o, _)| o).collect();
            let o = if local.is_empty() { obj(rng) } else { local[rng.random_range(0..local.len())] };
            Action::Grab { obj: o }
        }
        55..=64 => Action::Open { furniture: here },
        65..=69 => Action::Close { furniture: here },
        70..=89 => {
            let o = if held.is_empty() { obj(rng) } else { held[rng.random_range(0..held.len())] };
            if rng.random_bool(0.5) {
                Action::Putin { obj: o, furniture: here }
            } else {
                Action::Putback { obj: o, furniture: here }
            }
        }
        90..=94 => Action::Noop,
        // Out-of-range ids: must fail cleanly.
        _ => match rng.random_range(0..4) {
            0 => Action::Grab { obj: ObjId(no + rng.random_range(0..5)) },
            1 => Action::Open { furniture: FurnId(nf + rng.random_range(0..5)) },
            2 => Action::Walktowards { target: Target::Room(RoomId(nr + rng.random_range(0..5))) },
            _ => Action::Putin { obj: ObjId(no + 1), furniture: FurnId(nf + 1) },
        },
    }
}

/// Plays `steps` random joint steps from `init` and returns the final state.
pub fn random_rollout(scene: &Scene, init: &State, seed: u64, steps: usize) -> State {
    let mut rng = Pcg32::seed_from_u64(seed);
    let mut s = init.clone();
    for _ in 0..steps {
        let a = [random_action(scene, &s, AgentId::Main, &mut rng), random_action(scene, &s, AgentId::Helper, &mut rng)];
        let _ = step_mut(scene, &mut s, a);
    }
    s
}
