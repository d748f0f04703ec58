//! Property tests: random joint steps over random episodes never panic, keep every
//! object in exactly one place (one hand slot per object, at most 2 per agent, valid
//! furniture), and a seeded rollout repeated gives the same state hash.

use nopa::task::{Episode, TaskType};
use nopa::world::random::{random_action, random_rollout};
use nopa::world::*;
use proptest::prelude::*;
use rand::SeedableRng;

const CASES: u32 = 64;
const STEPS: usize = 200; // 64 × 200 = 12,800 joint steps

fn episode(apt: u32, generated: Option<u64>, task: usize, seed: u64) -> Episode {
    let a = match generated {
        Some(g) => gen::generate(g, None),
        None => canonical::canonical(apt).unwrap(),
    };
    Episode::sample(&a, generated.is_none().then_some(apt), TaskType::ALL[task], seed).unwrap()
}

fn check_invariants(sc: &Scene, s: &State) -> Result<(), TestCaseError> {
    s.validate(sc).map_err(|e| TestCaseError::fail(e.to_string()))?;
    for a in AgentId::BOTH {
        let held = s.objects.iter().filter(|p| p.holder() == Some(a)).count();
        prop_assert!(held <= 2, "{a:?} holds {held}");
        let st = s.agent(a);
        let room = sc.apartment.room(st.room).unwrap();
        prop_assert!(room.rect.contains(st.pos, 0.4), "{a:?} at {:?} outside its room {:?}", st.pos, room.rect);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn random_joint_steps_keep_the_world_valid(
        apt in 0u32..7, gen_seed in proptest::option::of(0u64..1000), task in 0usize..5, seed in 0u64..10_000, act_seed in any::<u64>()
    ) {
        let ep = episode(apt, gen_seed, task, seed);
        let sc = &ep.scene;
        let mut s = ep.init.clone();
        let mut rng = rand_pcg::Pcg32::seed_from_u64(act_seed);
        for _ in 0..STEPS {
            let a = [random_action(sc, &s, AgentId::Main, &mut rng), random_action(sc, &s, AgentId::Helper, &mut rng)];
            let before = s.clone();
            let out = step_mut(sc, &mut s, a);
            check_invariants(sc, &s)?;
            // Failed actions change nothing of theirs: with both failing the state is as before.
            if out.iter().all(|o| o.is_err()) {
                let mut b = before.clone();
                b.step += 1;
                b.rng = s.rng.clone();
                prop_assert_eq!(&b, &s);
            }
        }
        prop_assert_eq!(s.step as usize, STEPS);
    }

    #[test]
    fn seeded_rollouts_repeat(apt in 0u32..7, task in 0usize..5, seed in 0u64..1000, act_seed in any::<u64>()) {
        let ep = episode(apt, None, task, seed);
        let a = random_rollout(&ep.scene, &ep.init, act_seed, 150);
        let b = random_rollout(&ep.scene, &ep.init, act_seed, 150);
        prop_assert_eq!(a.hash(), b.hash());
        prop_assert_eq!(a, b);
    }
}
