//! The 5 O-WAH task types, their sampling rules (paper Table I, docs/original.md §3.2) and the
//! enumeration of the goal space: 12 + 315 + 315 + 18 + 1 = 661 class-level goals.

use super::goal::ClassGoal;
use crate::world::{ContainerClass as C, GoalClass as G};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Task types, named as in the original code (paper names in `title`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "snake_case")]
pub enum TaskType {
    SetupTable,
    PutDishwasher,
    PutFridge,
    PrepareFood,
    WatchTv,
}

impl TaskType {
    pub const ALL: [TaskType; 5] =
        [TaskType::SetupTable, TaskType::PutDishwasher, TaskType::PutFridge, TaskType::PrepareFood, TaskType::WatchTv];

    pub fn name(self) -> &'static str {
        match self {
            TaskType::SetupTable => "setup_table",
            TaskType::PutDishwasher => "put_dishwasher",
            TaskType::PutFridge => "put_fridge",
            TaskType::PrepareFood => "prepare_food",
            TaskType::WatchTv => "watch_tv",
        }
    }
    /// The paper's name.
    pub fn title(self) -> &'static str {
        match self {
            TaskType::SetupTable => "Set table",
            TaskType::PutDishwasher => "Put dishwasher",
            TaskType::PutFridge => "Stock fridge",
            TaskType::PrepareFood => "Prepare meal",
            TaskType::WatchTv => "Get snacks",
        }
    }
    /// Accepts the code names and the paper's names ("set_table", "stock fridge", …).
    pub fn parse(s: &str) -> Option<TaskType> {
        let k: String = s.trim().to_lowercase().chars().map(|c| if c == ' ' || c == '-' { '_' } else { c }).collect();
        TaskType::ALL.into_iter().find(|t| t.name() == k || t.aliases().contains(&k.as_str()))
    }
    /// The parse error, naming the value and the accepted names.
    pub fn unknown(s: &str) -> String {
        let names: Vec<String> = TaskType::ALL.iter().map(|t| format!("{} ({})", t.name(), t.title())).collect();
        format!("unknown task '{s}': use {}", names.join(", "))
    }
    /// The paper's other names for it, as [`TaskType::parse`] accepts them.
    pub fn aliases(self) -> &'static [&'static str] {
        match self {
            TaskType::SetupTable => &["set_table"],
            TaskType::PutDishwasher => &[],
            TaskType::PutFridge => &["stock_fridge"],
            TaskType::PrepareFood => &["prepare_meal"],
            TaskType::WatchTv => &["get_snacks"],
        }
    }
    /// Candidate goal container classes, in the order of the sampling rules.
    pub fn containers(self) -> &'static [C] {
        match self {
            TaskType::SetupTable => &[C::Kitchentable, C::Coffeetable],
            TaskType::PrepareFood => &[C::Kitchentable, C::Coffeetable, C::Stove],
            TaskType::PutDishwasher => &[C::Dishwasher],
            TaskType::PutFridge => &[C::Fridge],
            TaskType::WatchTv => &[C::Coffeetable],
        }
    }
    /// Upper bound on the number of instances placed for goal class `g` needing `n`
    /// (the original's `env_max_num`, docs/original.md §3.2).
    pub fn max_instances(self, g: G, n: u8) -> u8 {
        match self {
            TaskType::SetupTable | TaskType::PrepareFood => 4.max(n),
            TaskType::PutDishwasher | TaskType::PutFridge => n,
            TaskType::WatchTv => match g {
                G::Remotecontrol => 1,
                _ => 3,
            },
        }
    }
}

const DISH_POOL: [G; 4] = [G::Plate, G::Waterglass, G::Wineglass, G::Cutleryfork];
const FOOD_POOL: [G; 4] = [G::Pudding, G::Cupcake, G::Salmon, G::Apple];

fn pool(t: TaskType) -> &'static [G; 4] {
    if t == TaskType::PutDishwasher {
        &DISH_POOL
    } else {
        &FOOD_POOL
    }
}

/// Every class-level goal of a task type, sorted.
pub fn enumerate(t: TaskType) -> Vec<ClassGoal> {
    let mut out = Vec::new();
    match t {
        TaskType::SetupTable => {
            for c in t.containers() {
                for glass in [G::Wineglass, G::Waterglass] {
                    for n in 1..=3 {
                        out.push(ClassGoal::new(vec![(G::Plate, *c, n), (G::Cutleryfork, *c, n), (glass, *c, n)]));
                    }
                }
            }
        }
        TaskType::PrepareFood => {
            for c in t.containers() {
                for sweet in [G::Cupcake, G::Pudding] {
                    for n in 1..=3 {
                        out.push(ClassGoal::new(vec![(G::Salmon, *c, n), (G::Apple, *c, n), (sweet, *c, n)]));
                    }
                }
            }
        }
        TaskType::PutDishwasher | TaskType::PutFridge => {
            let c = t.containers()[0];
            let p = pool(t);
            for m in 3u8..=7 {
                for a in 0..=m {
                    for b in 0..=m - a {
                        for d in 0..=m - a - b {
                            let e = m - a - b - d;
                            out.push(ClassGoal::new(vec![(p[0], c, a), (p[1], c, b), (p[2], c, d), (p[3], c, e)]));
                        }
                    }
                }
            }
        }
        TaskType::WatchTv => {
            let c = C::Coffeetable;
            out.push(ClassGoal::new(vec![(G::Chips, c, 1), (G::Remotecontrol, c, 1), (G::Condimentbottle, c, 1)]));
        }
    }
    out.sort();
    out.dedup();
    out
}

/// Draws a class-level goal by the task's sampling rule. `has(c)` tells whether the
/// apartment has a container of class `c`; `None` if it has none the task can use.
pub fn sample(t: TaskType, rng: &mut impl Rng, has: impl Fn(C) -> bool) -> Option<ClassGoal> {
    let avail: Vec<C> = t.containers().iter().copied().filter(|c| has(*c)).collect();
    if avail.is_empty() {
        return None;
    }
    let c = avail[rng.random_range(0..avail.len())];
    Some(match t {
        TaskType::SetupTable => {
            let n = rng.random_range(1..=3u8);
            let glass = if rng.random_bool(0.5) { G::Wineglass } else { G::Waterglass };
            ClassGoal::new(vec![(G::Plate, c, n), (G::Cutleryfork, c, n), (glass, c, n)])
        }
        TaskType::PrepareFood => {
            let n = rng.random_range(1..=3u8);
            let sweet = if rng.random_bool(0.5) { G::Cupcake } else { G::Pudding };
            ClassGoal::new(vec![(G::Salmon, c, n), (G::Apple, c, n), (sweet, c, n)])
        }
        TaskType::PutDishwasher | TaskType::PutFridge => {
            // k classes drawn with replacement, then m objects drawn from them.
            let p = pool(t);
            let k = rng.random_range(1..=4usize);
            let classes: Vec<G> = (0..k).map(|_| p[rng.random_range(0..4)]).collect();
            let m = rng.random_range(3..=7u8);
            let mut counts = [0u8; 4];
            for _ in 0..m {
                let g = classes[rng.random_range(0..classes.len())];
                counts[p.iter().position(|x| *x == g).unwrap_or(0)] += 1;
            }
            ClassGoal::new((0..4).map(|i| (p[i], c, counts[i])).collect())
        }
        TaskType::WatchTv => ClassGoal::new(vec![(G::Chips, c, 1), (G::Remotecontrol, c, 1), (G::Condimentbottle, c, 1)]),
    })
}

/// A task type as menus list it: its code name, the paper's title and other names.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct TaskInfo {
    pub id: TaskType,
    pub title: &'static str,
    pub aliases: &'static [&'static str],
}

impl TaskType {
    pub fn info(self) -> TaskInfo {
        TaskInfo { id: self, title: self.title(), aliases: self.aliases() }
    }
}
