//! Goals: predicate → count over container instances (docs/original.md §3.1), their satisfaction,
//! and their class-level form used for the goal space (Table I).

use super::predicates::{pred_index, Counts, N_PRED};
use crate::world::{ContainerClass, FurnId, GoalClass, Placement, Scene, State};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ts_rs::TS)]
#[serde(rename_all = "lowercase")]
pub enum Rel {
    On,
    Inside,
}

impl Rel {
    pub fn for_container(c: ContainerClass) -> Rel {
        if c.is_surface_goal() {
            Rel::On
        } else {
            Rel::Inside
        }
    }
    pub fn holds(self, p: Placement, f: FurnId) -> bool {
        match self {
            Rel::On => p == Placement::On(f),
            Rel::Inside => p == Placement::In(f),
        }
    }
}

/// One goal predicate: at least `count` objects of class `obj` `rel` furniture `container`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ts_rs::TS)]
pub struct GoalPred {
    pub rel: Rel,
    pub obj: GoalClass,
    pub container: FurnId,
    pub count: u8,
}

/// An instance-level goal, e.g. {on_plate_kitchentable.3: 2, on_cutleryfork_kitchentable.3: 2}.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, ts_rs::TS)]
pub struct Goal {
    pub preds: Vec<GoalPred>,
}

impl Goal {
    /// Objects satisfying predicate `k` right now.
    pub fn satisfied_count(&self, scene: &Scene, state: &State, k: usize) -> u8 {
        let g = self.preds[k];
        let n = scene
            .object_ids()
            .filter(|&o| scene.goal_class(o) == Some(g.obj) && g.rel.holds(state.objects[o.index()], g.container))
            .count();
        n.min(u8::MAX as usize) as u8
    }
    /// Whether `o` is where some predicate wants an object of its class.
    pub fn wants_where_it_is(&self, scene: &Scene, state: &State, o: crate::world::ObjId) -> bool {
        let class = scene.goal_class(o);
        self.preds.iter().any(|p| Some(p.obj) == class && p.rel.holds(state.objects[o.index()], p.container))
    }
    /// Number of satisfied goal edges, each predicate counting at most `count` (the
    /// planner's reward in the original).
    pub fn progress(&self, scene: &Scene, state: &State) -> u32 {
        (0..self.preds.len()).map(|k| self.satisfied_count(scene, state, k).min(self.preds[k].count) as u32).sum()
    }
    /// All predicates hold at once (success, docs/original.md §2.4).
    pub fn is_satisfied(&self, scene: &Scene, state: &State) -> bool {
        (0..self.preds.len()).all(|k| self.satisfied_count(scene, state, k) >= self.preds[k].count)
    }
    /// The goal as a class-level count vector (the GPN's target form).
    pub fn counts(&self, scene: &Scene) -> Counts {
        let mut c = [0u8; N_PRED];
        for p in &self.preds {
            if let Some(k) = scene.apartment.pred_class(p.container) {
                let v = &mut c[pred_index(p.obj, k)];
                *v = v.saturating_add(p.count).min(super::predicates::MAX_COUNT);
            }
        }
        c
    }
}

/// A goal over container classes: what the goal space of Table I enumerates.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ClassGoal {
    /// (object class, container class, count), sorted, counts > 0.
    pub preds: Vec<(GoalClass, ContainerClass, u8)>,
}

impl ClassGoal {
    pub fn new(mut preds: Vec<(GoalClass, ContainerClass, u8)>) -> Self {
        preds.retain(|p| p.2 > 0);
        preds.sort();
        ClassGoal { preds }
    }
}

/// "Put 2 plates, 2 forks and 2 wine glasses on the kitchen table".
pub fn describe(scene: &Scene, goal: &Goal) -> String {
    let mut groups: Vec<(Rel, FurnId, Vec<String>)> = Vec::new();
    for p in &goal.preds {
        let (one, many) = p.obj.words();
        let item = if p.count == 1 { format!("1 {one}") } else { format!("{} {many}", p.count) };
        match groups.iter_mut().find(|g| g.0 == p.rel && g.1 == p.container) {
            Some(g) => g.2.push(item),
            None => groups.push((p.rel, p.container, vec![item])),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(rel, f, items)| {
            let class = &scene.apartment.furniture()[f.index()].class;
            let place = ContainerClass::from_name(class).map(|c| c.words().to_string()).unwrap_or_else(|| class.clone());
            let same = scene.apartment.furniture_named(class).len();
            let which = if same > 1 { format!(" #{}", f.0) } else { String::new() };
            let prep = if *rel == Rel::On { "on" } else { "in" };
            format!("{} {prep} the {place}{which}", join_and(items))
        })
        .collect();
    let s = join_and(&parts);
    let mut c = s.chars();
    match c.next() {
        Some(f) => format!("Put {}{}", f.to_lowercase(), c.as_str()),
        None => "Nothing to do".into(),
    }
}

fn join_and(v: &[String]) -> String {
    match v.len() {
        0 => String::new(),
        1 => v[0].clone(),
        n => format!("{} and {}", v[..n - 1].join(", "), v[n - 1]),
    }
}
