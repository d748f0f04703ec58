//! Episodes: (apartment, task type, seed) → scene, initial state and goal, placed as in
//! the original generator (docs/original.md §3.2) and checked achievable.

use super::goal::{ClassGoal, Goal, GoalPred, Rel};
use super::tasks::{sample, TaskType};
use crate::world::{
    AgentId, AgentSpec, AgentState, Apartment, FurnId, GoalClass, ObjId, ObjectSpec, Placement, RoomId, Scene, State,
};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeSpec {
    /// Canonical apartment id, if the apartment is one of them.
    #[serde(default)]
    pub apartment_id: Option<u32>,
    pub task: TaskType,
    pub seed: u64,
    pub scene: Scene,
    pub init: State,
    pub goal: Goal,
}

/// A validated episode. The goal is the main agent's; helpers never get it (only
/// the oracle, later, through a type that says so).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "EpisodeSpec", into = "EpisodeSpec")]
pub struct Episode(EpisodeSpec);

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EpisodeError {
    #[error("apartment '{apartment}' has no {need} for task {task}")]
    NoContainer { apartment: String, task: &'static str, need: String },
    #[error("no furniture in apartment '{0}' can hold a {1}")]
    NowhereToPlace(String, String),
    #[error("invalid initial state: {0}")]
    State(#[from] crate::world::StateError),
    #[error("goal predicate {0} names furniture {1}, which does not exist")]
    GoalFurniture(usize, u16),
    #[error("goal predicate {0} puts objects {1:?} furniture {2} ({3}), which cannot hold them that way")]
    GoalRel(usize, Rel, u16, String),
    #[error("goal predicate {0} needs {1} × {2} but the episode has {3}")]
    NotEnough(usize, u8, &'static str, usize),
    #[error("goal predicate {0} has count 0")]
    ZeroCount(usize),
}

impl TryFrom<EpisodeSpec> for Episode {
    type Error = EpisodeError;
    fn try_from(s: EpisodeSpec) -> Result<Self, EpisodeError> {
        s.init.validate(&s.scene)?;
        check_achievable(&s.scene, &s.goal)?;
        Ok(Episode(s))
    }
}
impl From<Episode> for EpisodeSpec {
    fn from(e: Episode) -> Self {
        e.0
    }
}

impl std::ops::Deref for Episode {
    type Target = EpisodeSpec;
    fn deref(&self) -> &EpisodeSpec {
        &self.0
    }
}

/// The goal can be reached: its containers exist and can hold objects that way, and
/// there are enough objects of each class.
pub fn check_achievable(scene: &Scene, goal: &Goal) -> Result<(), EpisodeError> {
    let apt = &scene.apartment;
    for (k, p) in goal.preds.iter().enumerate() {
        let f = apt.furn(p.container).ok_or(EpisodeError::GoalFurniture(k, p.container.0))?;
        let ok = match p.rel {
            Rel::On => f.surface,
            Rel::Inside => f.container,
        };
        if !ok {
            return Err(EpisodeError::GoalRel(k, p.rel, p.container.0, f.class.clone()));
        }
        if p.count == 0 {
            return Err(EpisodeError::ZeroCount(k));
        }
        let have = scene.object_ids().filter(|&o| scene.goal_class(o) == Some(p.obj)).count();
        if have < p.count as usize {
            return Err(EpisodeError::NotEnough(k, p.count, p.obj.name(), have));
        }
    }
    Ok(())
}

/// Where objects of a class may start (furniture classes, most likely first).
fn start_places(class: &str) -> &'static [&'static str] {
    match class {
        "apple" | "cupcake" => &["fridge", "kitchencounter", "kitchentable", "kitchencabinet", "coffeetable"],
        "pudding" => &["fridge", "kitchencabinet", "kitchencounter"],
        "salmon" => &["fridge", "kitchencounter", "microwave", "stove"],
        "chips" => &["kitchencabinet", "kitchencounter", "cabinet", "desk", "bookshelf"],
        "condimentbottle" | "condimentshaker" => &["kitchencabinet", "kitchencounter", "kitchentable", "fridge"],
        "plate" | "cutleryfork" | "wineglass" => &["kitchencabinet", "kitchencounter", "dishwasher", "kitchentable"],
        "waterglass" => &["kitchencabinet", "kitchencounter", "dishwasher", "bathroomcounter", "nightstand"],
        "remotecontrol" => &["sofa", "tvstand", "coffeetable", "bookshelf", "nightstand"],
        "book" => &["bookshelf", "desk", "nightstand", "coffeetable", "bed"],
        "mug" => &["kitchencabinet", "kitchencounter", "desk", "coffeetable"],
        "towel" | "toothbrush" | "soap" => &["bathroomcounter", "bathroomcabinet"],
        "cellphone" => &["desk", "nightstand", "sofa", "bed"],
        "candle" => &["coffeetable", "tvstand", "nightstand", "bathroomcounter"],
        "pillow" => &["sofa", "bed"],
        "cereal" | "bananas" => &["kitchencabinet", "kitchencounter", "kitchentable"],
        "folder" => &["desk", "bookshelf", "cabinet"],
        _ => &[],
    }
}

/// Objects that are never part of a goal.
pub const DISTRACTORS: [&str; 11] =
    ["book", "mug", "towel", "toothbrush", "soap", "cellphone", "candle", "pillow", "cereal", "bananas", "folder"];

/// A start placement for an object of `class`, never in `exclude`.
fn place(apt: &Apartment, class: &str, exclude: &[FurnId], rng: &mut Pcg32) -> Option<Placement> {
    let ok = |i: usize| {
        let f = &apt.furniture()[i];
        (f.surface || f.container) && !exclude.contains(&FurnId(i as u16))
    };
    let named: Vec<usize> = (0..apt.furniture().len())
        .filter(|&i| ok(i) && start_places(class).contains(&apt.furniture()[i].class.as_str()))
        .collect();
    // Imported apartments may lack the usual furniture: fall back to anything that holds objects.
    let cands = if named.is_empty() { (0..apt.furniture().len()).filter(|&i| ok(i)).collect() } else { named };
    if cands.is_empty() {
        return None;
    }
    let i = cands[rng.random_range(0..cands.len())];
    let f = &apt.furniture()[i];
    let inside = f.container && (!f.surface || rng.random_bool(0.5));
    Some(if inside { Placement::In(FurnId(i as u16)) } else { Placement::On(FurnId(i as u16)) })
}

fn mix(seed: u64, apt: u32, task: TaskType) -> u64 {
    crate::world::mix64(seed ^ ((apt as u64) << 40) ^ ((task as u64) << 56) ^ 0x9e37_79b9_7f4a_7c15)
}

impl Episode {
    pub fn spec(&self) -> &EpisodeSpec {
        &self.0
    }

    /// The page's episode (and `owah run`'s, and a protocol's): canonical apartment
    /// `apartment` (0–6), sampled with `seed`. The one way an episode is named by numbers.
    pub fn canonical(apartment: u32, task: TaskType, seed: u64) -> Result<Episode, String> {
        let apt = crate::world::canonical::canonical(apartment)?;
        Episode::sample(&apt, Some(apartment), task, seed).map_err(|e| e.to_string())
    }

    /// Samples an episode. `apartment_id` only labels it (and salts the seed).
    pub fn sample(apt: &Apartment, apartment_id: Option<u32>, task: TaskType, seed: u64) -> Result<Episode, EpisodeError> {
        let mut rng = Pcg32::seed_from_u64(mix(seed, apartment_id.unwrap_or(u32::MAX), task));
        let cg: ClassGoal = sample(task, &mut rng, |c| !apt.furniture_of(c).is_empty()).ok_or_else(|| {
            let need: Vec<&str> = task.containers().iter().map(|c| c.name()).collect();
            EpisodeError::NoContainer { apartment: apt.name().to_string(), task: task.name(), need: need.join(" or ") }
        })?;
        // Container instance: a random one of the class (all predicates share it).
        let cclass = cg.preds[0].1;
        let insts = apt.furniture_of(cclass);
        let container = insts[rng.random_range(0..insts.len())];
        let goal = Goal {
            preds: cg
                .preds
                .iter()
                .map(|&(obj, c, count)| GoalPred { rel: Rel::for_container(c), obj, container, count })
                .collect(),
        };

        // Goal objects: U{count..max} instances each, never starting in the goal container.
        let mut classes: Vec<String> = Vec::new();
        for p in &goal.preds {
            let n = rng.random_range(p.count..=task.max_instances(p.obj, p.count));
            classes.extend((0..n).map(|_| p.obj.name().to_string()));
        }
        // Noise: goal-class objects the goal does not mention, and distractors.
        let unused: Vec<GoalClass> =
            GoalClass::ALL.iter().copied().filter(|g| goal.preds.iter().all(|p| p.obj != *g)).collect();
        for _ in 0..rng.random_range(2..=5) {
            classes.push(unused[rng.random_range(0..unused.len())].name().to_string());
        }
        for _ in 0..rng.random_range(5..=10) {
            classes.push(DISTRACTORS[rng.random_range(0..DISTRACTORS.len())].to_string());
        }
        // Shuffle so object ids say nothing about the goal.
        classes.shuffle(&mut rng);
        let mut placements = Vec::with_capacity(classes.len());
        for c in &classes {
            let p = place(apt, c, &[container], &mut rng)
                .ok_or_else(|| EpisodeError::NowhereToPlace(apt.name().to_string(), c.clone()))?;
            placements.push(p);
        }

        let nr = apt.rooms().len();
        let start = |rng: &mut Pcg32, dx: f64| {
            let r = RoomId(rng.random_range(0..nr) as u16);
            let rect = apt.rooms()[r.index()].rect;
            let c = rect.center();
            AgentState { pos: rect.clamp(crate::world::Vec2::new(c.x + dx, c.y), 0.2), room: r, near: None }
        };
        let agents = [start(&mut rng, -0.35), start(&mut rng, 0.35)];
        let objects = classes.into_iter().map(|class| ObjectSpec { class }).collect();
        // The scene is built from a valid apartment and object names, so this cannot fail;
        // map the error anyway rather than panic.
        let scene = Scene::new(apt.clone(), objects, [AgentSpec::default(); 2])
            .map_err(|e| EpisodeError::NowhereToPlace(apt.name().to_string(), e.to_string()))?;
        let init = State::new(placements, apt.furniture().len(), agents, rng.random());
        Episode::try_from(EpisodeSpec { apartment_id, task, seed, scene, init, goal })
    }

    /// The agents' start rooms `[main, helper]`.
    pub fn init_rooms(&self) -> [RoomId; 2] {
        [self.init.agent(AgentId::Main).room, self.init.agent(AgentId::Helper).room]
    }

    /// Sets an agent's walking speed (metres per step).
    pub fn with_speed(mut self, agent: AgentId, speed: f64) -> Result<Episode, crate::world::SceneError> {
        let mut agents = self.0.scene.agents;
        agents[agent.index()].speed = speed;
        self.0.scene = Scene::new(self.0.scene.apartment.clone(), self.0.scene.objects().to_vec(), agents)?;
        Ok(self)
    }

    pub fn objects_of(&self, g: GoalClass) -> Vec<ObjId> {
        self.scene.object_ids().filter(|&o| self.scene.goal_class(o) == Some(g)).collect()
    }
}
