//! The static part of an episode: the apartment, the objects in it and the agents'
//! speeds. Everything that changes lives in [`super::State`].

use super::apartment::{Apartment, ApartmentSpec};
use super::classes::GoalClass;
use super::ids::ObjId;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectSpec {
    pub class: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentSpec {
    /// Metres walked per step by `walktowards` (default 1 m, docs/original.md §2.3).
    pub speed: f64,
}

impl Default for AgentSpec {
    fn default() -> Self {
        AgentSpec { speed: 1.0 }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneSpec {
    pub apartment: ApartmentSpec,
    pub objects: Vec<ObjectSpec>,
    #[serde(default)]
    pub agents: [AgentSpec; 2],
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SceneSpec", into = "SceneSpec")]
pub struct Scene {
    pub apartment: Apartment,
    objects: Vec<ObjectSpec>,
    goal_class: Vec<Option<GoalClass>>,
    pub agents: [AgentSpec; 2],
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    #[error("invalid apartment: {0}")]
    Apartment(#[from] super::apartment::ApartmentError),
    #[error("object {0} has an empty class name")]
    EmptyClass(usize),
    #[error("{0} objects; at most 65535 are supported")]
    TooMany(usize),
    #[error("agent {0} has speed {1}; it must be a positive number of metres per step")]
    BadSpeed(usize, f64),
}

impl TryFrom<SceneSpec> for Scene {
    type Error = SceneError;
    fn try_from(s: SceneSpec) -> Result<Self, SceneError> {
        Scene::new(Apartment::new(s.apartment)?, s.objects, s.agents)
    }
}
impl From<Scene> for SceneSpec {
    fn from(s: Scene) -> Self {
        SceneSpec { apartment: s.apartment.spec().clone(), objects: s.objects, agents: s.agents }
    }
}

impl Scene {
    pub fn new(apartment: Apartment, objects: Vec<ObjectSpec>, agents: [AgentSpec; 2]) -> Result<Self, SceneError> {
        if objects.len() > u16::MAX as usize {
            return Err(SceneError::TooMany(objects.len()));
        }
        if let Some(i) = objects.iter().position(|o| o.class.trim().is_empty()) {
            return Err(SceneError::EmptyClass(i));
        }
        for (i, a) in agents.iter().enumerate() {
            if !(a.speed.is_finite() && a.speed > 0.0) {
                return Err(SceneError::BadSpeed(i, a.speed));
            }
        }
        let goal_class = objects.iter().map(|o| GoalClass::from_name(&o.class)).collect();
        Ok(Scene { apartment, objects, goal_class, agents })
    }
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.objects
    }
    pub fn num_objects(&self) -> usize {
        self.objects.len()
    }
    pub fn class(&self, o: ObjId) -> &str {
        &self.objects[o.index()].class
    }
    pub fn goal_class(&self, o: ObjId) -> Option<GoalClass> {
        self.goal_class[o.index()]
    }
    pub fn object_ids(&self) -> impl Iterator<Item = ObjId> {
        (0..self.objects.len() as u16).map(ObjId)
    }
}
