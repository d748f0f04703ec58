//! Goal space, sampling rules, predicates and episodes.

use crate::common;
use nopa::task::*;
use nopa::world::*;
use rand::SeedableRng;
use std::collections::BTreeSet;

#[test]
fn goal_space_matches_table_one() {
    let n: Vec<usize> = TaskType::ALL.iter().map(|t| enumerate(*t).len()).collect();
    assert_eq!(n, vec![12, 315, 315, 18, 1]);
    assert_eq!(n.iter().sum::<usize>(), 661);
}

#[test]
fn sampled_goals_lie_in_the_enumerated_space_and_cover_it() {
    let mut rng = rand_pcg::Pcg32::seed_from_u64(3);
    for t in TaskType::ALL {
        let space: BTreeSet<ClassGoal> = enumerate(t).into_iter().collect();
        let mut seen = BTreeSet::new();
        for _ in 0..20_000 {
            let g = sample(t, &mut rng, |_| true).expect("all containers present");
            assert!(space.contains(&g), "{t:?} sampled {g:?} outside the goal space");
            seen.insert(g);
        }
        // Every goal is reachable by the rule (the rarest fridge/dishwasher goals are ~1e-4).
        assert!(seen.len() as f64 >= 0.95 * space.len() as f64, "{t:?}: saw {} of {}", seen.len(), space.len());
    }
}

#[test]
fn sampling_respects_missing_containers() {
    let mut rng = rand_pcg::Pcg32::seed_from_u64(1);
    for _ in 0..200 {
        let g = sample(TaskType::SetupTable, &mut rng, |c| c != ContainerClass::Coffeetable).unwrap();
        assert!(g.preds.iter().all(|p| p.1 == ContainerClass::Kitchentable));
    }
    assert!(sample(TaskType::PutFridge, &mut rng, |c| c != ContainerClass::Fridge).is_none());
}

#[test]
fn predicate_order_is_the_original() {
    assert_eq!(N_PRED, 136);
    assert_eq!(pred_name(0), "inside_apple_bathroomcabinet");
    assert_eq!(pred_index(GoalClass::Plate, ContainerClass::Kitchentable), 11 * 6 + 7);
    assert_eq!(pred_name(11 * 6 + 7), "on_plate_kitchentable");
    assert_eq!(pred_name(11 * 9 + 5), "inside_salmon_fridge");
    assert_eq!(pred_name(131), "inside_wineglass_stove");
    assert_eq!(pred_name(132), "inside_character_bathroom");
    assert_eq!(pred_name(135), "inside_character_livingroom");
}

#[test]
fn counts_follow_the_state() {
    let sc = common::scene();
    let mut s = common::state(&sc);
    let c = counts(&sc, &s);
    assert_eq!(c[pred_index(GoalClass::Plate, ContainerClass::Kitchentable)], 1);
    assert_eq!(c[pred_index(GoalClass::Cutleryfork, ContainerClass::Kitchentable)], 1);
    assert_eq!(c[pred_index(GoalClass::Apple, ContainerClass::Fridge)], 1);
    assert_eq!(c[pred_index(GoalClass::Remotecontrol, ContainerClass::Sofa)], 1);
    assert_eq!(c[132 + RoomKind::Kitchen.index()], 1);
    assert_eq!(c[132 + RoomKind::Livingroom.index()], 1);
    assert_eq!(c.iter().map(|x| *x as u32).sum::<u32>(), 6, "the book is no goal class");
    s.objects[0] = Placement::Held(AgentId::Main, Hand::Right);
    let c = counts(&sc, &s);
    assert_eq!(c[pred_index(GoalClass::Plate, ContainerClass::Character)], 1);
    assert_eq!(c[pred_index(GoalClass::Plate, ContainerClass::Kitchentable)], 0);
}

#[test]
fn episodes_for_every_apartment_and_task_are_achievable_and_not_done() {
    for id in 0..canonical::COUNT {
        let apt = canonical::canonical(id).unwrap();
        for t in TaskType::ALL {
            for seed in 0..15 {
                let ep = Episode::sample(&apt, Some(id), t, seed).unwrap_or_else(|e| panic!("apt {id} {t:?} {seed}: {e}"));
                ep.init.validate(&ep.scene).unwrap();
                check_achievable(&ep.scene, &ep.goal).unwrap();
                assert_eq!(ep.goal.progress(&ep.scene, &ep.init), 0, "goal objects never start in place");
                assert!(!ep.goal.is_satisfied(&ep.scene, &ep.init));
                let cg = ClassGoal::new(
                    ep.goal.preds.iter().map(|p| (p.obj, ep.scene.apartment.pred_class(p.container).unwrap(), p.count)).collect(),
                );
                assert!(enumerate(t).contains(&cg), "{cg:?} not in the {t:?} space");
                // Every goal predicate shares one container instance of a class the task allows.
                let c0 = ep.goal.preds[0].container;
                assert!(ep.goal.preds.iter().all(|p| p.container == c0));
                for p in &ep.goal.preds {
                    let n = ep.objects_of(p.obj).len();
                    assert!(n >= p.count as usize && n <= t.max_instances(p.obj, p.count) as usize, "{t:?} {p:?}: {n} instances");
                }
            }
        }
    }
}

#[test]
fn same_seed_same_episode_other_seed_other_episode() {
    let apt = canonical::canonical(0).unwrap();
    let a = Episode::sample(&apt, Some(0), TaskType::PutFridge, 5).unwrap();
    let b = Episode::sample(&apt, Some(0), TaskType::PutFridge, 5).unwrap();
    let c = Episode::sample(&apt, Some(0), TaskType::PutFridge, 6).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.init.hash(), c.init.hash());
}

#[test]
fn episode_json_round_trips() {
    let apt = canonical::canonical(3).unwrap();
    for t in TaskType::ALL {
        let ep = Episode::sample(&apt, Some(3), t, 11).unwrap();
        let js = serde_json::to_string(&ep).unwrap();
        let back: Episode = serde_json::from_str(&js).unwrap();
        assert_eq!(ep, back);
        assert_eq!(ep.init.hash(), back.init.hash());
        assert_eq!(serde_json::to_string(&back).unwrap(), js);
    }
}

#[test]
fn malformed_episode_files_are_refused_with_a_reason() {
    let apt = canonical::canonical(1).unwrap();
    let ep = Episode::sample(&apt, Some(1), TaskType::SetupTable, 2).unwrap();
    let good: serde_json::Value = serde_json::to_value(&ep).unwrap();
    let bad = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        f(&mut v);
        serde_json::from_value::<Episode>(v).unwrap_err().to_string()
    };
    let e = bad(&|v| v["goal"]["preds"][0]["container"] = 999.into());
    assert!(e.contains("furniture 999"), "{e}");
    let e = bad(&|v| v["init"]["objects"][0] = serde_json::json!({"on": 500}));
    assert!(e.contains("furniture 500"), "{e}");
    let e = bad(&|v| v["init"]["objects"].as_array_mut().unwrap().pop().map(|_| ()).unwrap());
    assert!(e.contains("object placements"), "{e}");
    let e = bad(&|v| v["scene"]["apartment"]["doors"][0]["rooms"] = serde_json::json!([0, 42]));
    assert!(e.contains("room 42"), "{e}");
    let e = bad(&|v| v["scene"]["agents"][1]["speed"] = (-1.0).into());
    assert!(e.contains("speed"), "{e}");
    let e = bad(&|v| v["task"] = "make_coffee".into());
    assert!(e.contains("make_coffee"), "{e}");
}

#[test]
fn task_text_reads_like_table_i_of_the_paper() {
    let sc = common::scene();
    let goal = Goal {
        preds: vec![
            GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: common::TABLE, count: 2 },
            GoalPred { rel: Rel::On, obj: GoalClass::Cutleryfork, container: common::TABLE, count: 2 },
            GoalPred { rel: Rel::On, obj: GoalClass::Wineglass, container: common::TABLE, count: 2 },
        ],
    };
    assert_eq!(describe(&sc, &goal), "Put 2 plates, 2 forks and 2 wine glasses on the kitchen table");
}

#[test]
fn task_text_groups_by_place_and_numbers_furniture_that_looks_alike() {
    // Two places with the same relation stay apart (grouping needs relation and place).
    let sc = common::scene();
    let goal = Goal {
        preds: vec![
            GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: common::TABLE, count: 1 },
            GoalPred { rel: Rel::On, obj: GoalClass::Remotecontrol, container: common::SOFA, count: 1 },
            GoalPred { rel: Rel::Inside, obj: GoalClass::Apple, container: common::FRIDGE, count: 2 },
        ],
    };
    assert_eq!(describe(&sc, &goal), "Put 1 plate on the kitchen table, 1 remote control on the sofa and 2 apples in the fridge");
    // Two kitchen tables: the text says which one (by its id); a unique fridge gets no number.
    let mut spec = sc.apartment.spec().clone();
    spec.furniture.push(common::furniture("kitchentable", 1, Rect::new(5.5, 0.5, 6.5, 1.2), true, false, false));
    let twin = Scene::new(Apartment::new(spec).unwrap(), sc.objects().to_vec(), [AgentSpec::default(); 2]).unwrap();
    let goal = Goal {
        preds: vec![
            GoalPred { rel: Rel::On, obj: GoalClass::Plate, container: FurnId(5), count: 1 },
            GoalPred { rel: Rel::Inside, obj: GoalClass::Apple, container: common::FRIDGE, count: 1 },
        ],
    };
    assert_eq!(describe(&twin, &goal), "Put 1 plate on the kitchen table #5 and 1 apple in the fridge");
}

#[test]
fn generator_is_seeded_and_always_valid() {
    for seed in 0..60 {
        let a = gen::generate(seed, None);
        assert_eq!(a, gen::generate(seed, None));
        assert_eq!(a.rooms().len(), 4);
        for c in ContainerClass::ALL.iter().filter(|c| **c != ContainerClass::Character) {
            assert!(!a.furniture_of(*c).is_empty(), "seed {seed}: no {c:?}");
        }
        for t in TaskType::ALL {
            Episode::sample(&a, None, t, seed).unwrap();
        }
    }
}

#[test]
fn canonical_apartments_are_distinct_and_split_like_the_original() {
    let apts: Vec<_> = (0..7).map(|i| canonical::canonical(i).unwrap()).collect();
    for i in 0..7 {
        for j in i + 1..7 {
            assert_ne!(apts[i].spec().rooms, apts[j].spec().rooms, "apartments {i} and {j} share a layout");
        }
    }
    assert_eq!(canonical::TEST, [3, 6]);
    assert!(canonical::canonical(7).unwrap_err().contains("0–6"));
}

#[test]
fn task_names_are_read_as_the_paper_and_the_page_write_them() {
    // The original's keys and the paper's words (any case, spaces or dashes), nothing else.
    for (s, t) in [
        ("setup_table", TaskType::SetupTable),
        ("Set table", TaskType::SetupTable),
        ("put dishwasher", TaskType::PutDishwasher),
        ("stock-fridge", TaskType::PutFridge),
        ("PREPARE MEAL", TaskType::PrepareFood),
        (" get snacks ", TaskType::WatchTv),
        ("watch_tv", TaskType::WatchTv),
    ] {
        assert_eq!(TaskType::parse(s), Some(t), "{s}");
    }
    for s in ["xyzzy", "", "set", "fridge"] {
        assert_eq!(TaskType::parse(s), None, "{s}");
    }
    // What a wrong name is told (the CLI, protocol files and the jsPsych plugin say it).
    assert_eq!(
        TaskType::unknown("cook"),
        "unknown task 'cook': use setup_table (Set table), put_dishwasher (Put dishwasher), put_fridge (Stock fridge), prepare_food (Prepare meal), watch_tv (Get snacks)"
    );
}
