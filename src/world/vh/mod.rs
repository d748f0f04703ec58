//! Importer for VirtualHome environment graphs (`{"nodes":[...],"edges":[...]}`, or the
//! logged `{"graph":{...}}` form), turning a VH apartment into a [`Scene`] and its initial
//! [`State`].
//!
//! Mapping (floor plan x = VH x, floor plan y = VH z; VH y is up):
//! - rooms: nodes of category `Rooms`, rectangle from the bounding box;
//! - doors: `Doors` nodes (door, doorjamb), merged when within 0.5 m, joined to the two rooms
//!   around their centre and snapped onto the shared wall; touching rooms that are still
//!   disconnected get a door in the middle of their shared wall;
//! - furniture: non-grabbable nodes directly INSIDE a room that can hold objects;
//! - objects: GRABBABLE nodes ON a kept surface or INSIDE a kept container.
//!
//! An ON/INSIDE cycle among the nodes the importer uses (rooms, characters, objects, furniture
//! candidates) is an error; cycles through ignored nodes (VH has some between overlapping
//! curtains) only get a report line.
//!
//! Everything dropped on the way is counted in [`VhReport::skipped`].
//!
//! [`import_vh`] runs the stages in order, each adding its report lines: `graph` (parse and
//! check), `layout` (rooms and doors), `contents` (furniture and objects), then the agents'
//! start and the initial state here.

mod contents;
mod graph;
mod layout;

use super::apartment::{Apartment, ApartmentError, ApartmentSpec};
use super::geom::Vec2;
use super::ids::RoomId;
use super::scene::{AgentSpec, ObjectSpec, Scene, SceneError};
use super::state::{AgentState, Placement, State, StateError};
use std::collections::BTreeMap;

/// The result of an import: a validated scene, its initial state and what was kept/dropped.
#[derive(Debug, Clone)]
pub struct VhImport {
    pub scene: Scene,
    pub state: State,
    pub report: VhReport,
}

/// What the importer kept and what it dropped.
#[derive(Debug, Clone, serde::Serialize)]
pub struct VhReport {
    /// One entry per room in `RoomId` order, e.g. `"kitchen (11)"` (kind and VH node id).
    pub rooms: Vec<String>,
    pub doors: usize,
    pub furniture: usize,
    pub objects: usize,
    pub furniture_by_class: BTreeMap<String, usize>,
    pub objects_by_class: BTreeMap<String, usize>,
    /// One human-readable line per kind of dropped (or adapted) node/edge, with a count.
    pub skipped: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum VhError {
    #[error("not a valid VirtualHome graph JSON: {0}")]
    Json(#[from] serde_json::Error),
    #[error("VirtualHome graph has no \"{0}\" list (expected {{\"nodes\":[...],\"edges\":[...]}} or {{\"graph\":{{...}}}})")]
    MissingList(&'static str),
    #[error("node #{index} (position in \"nodes\") has no \"{field}\"")]
    NodeField { index: usize, field: &'static str },
    #[error("node #{index} has an empty \"class_name\" (node id {id})")]
    EmptyClass { index: usize, id: i64 },
    #[error("node id {id} appears twice (nodes #{first} and #{second})")]
    DuplicateId { id: i64, first: usize, second: usize },
    #[error("edge #{index} (position in \"edges\") has no \"{field}\"")]
    EdgeField { index: usize, field: &'static str },
    #[error("edge #{index} ({relation}) names unknown node id {id} in \"{field}\"")]
    UnknownNode { index: usize, relation: String, id: i64, field: &'static str },
    #[error("VirtualHome graph has no room nodes (category \"Rooms\")")]
    NoRooms,
    #[error("room node {id} ({class}) has no bounding_box")]
    RoomNoBbox { id: i64, class: String },
    #[error("room node {id} ({class}) has an invalid bounding_box: {why}")]
    RoomBadBbox { id: i64, class: String, why: String },
    #[error("{n} room nodes; at most 64 rooms are supported")]
    TooManyRooms { n: usize },
    /// `ids` are the VH node ids around the cycle, each once, starting from the first in node order.
    #[error("ON/INSIDE edges form a containment cycle: {path}")]
    ContainmentCycle { ids: Vec<i64>, path: String },
    #[error("rooms {unreached} are not connected to {start} by any door or shared wall")]
    Disconnected { start: String, unreached: String },
    #[error("imported apartment is invalid: {0}")]
    Apartment(#[from] ApartmentError),
    #[error("imported scene is invalid: {0}")]
    Scene(#[from] SceneError),
    #[error("imported state is invalid: {0}")]
    State(#[from] StateError),
}

/// Counts of dropped things, turned into report lines.
#[derive(Default)]
struct Skips {
    lines: Vec<String>,
}
impl Skips {
    fn add(&mut self, n: usize, what: impl std::fmt::Display) {
        if n > 0 {
            self.lines.push(format!("{n} {what}"));
        }
    }
    fn note(&mut self, line: String) {
        self.lines.push(line);
    }
}

fn counts_text(m: &BTreeMap<String, usize>, max: usize) -> String {
    let mut v: Vec<(&String, &usize)> = m.iter().collect();
    v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
    let mut parts: Vec<String> = v.iter().take(max).map(|(k, n)| format!("{k} {n}")).collect();
    if v.len() > max {
        parts.push("...".into());
    }
    parts.join(", ")
}

/// Imports a VirtualHome environment graph.
pub fn import_vh(json: &str) -> Result<VhImport, VhError> {
    let g = graph::parse(json)?;
    let mut skips = Skips::default();
    graph::check(&g, &mut skips)?;
    let (rooms, at) = layout::rooms(&g, &mut skips)?;
    let doors = layout::doors(&g, &rooms, &at.names, &mut skips)?;
    let furnishing = contents::furniture(&g, &at, &mut skips);
    let spec = ApartmentSpec { name: "VirtualHome import".to_string(), rooms, doors, furniture: furnishing.furniture };
    let apartment = Apartment::new(spec)?;
    let (objects, placements) =
        contents::objects(&g, &at, &furnishing.of_node, apartment.furniture(), &mut skips);
    g.note_other_relations(&mut skips);
    let agents = start_agents(&g, &at, &apartment, &mut skips);
    let state = initial_state(&g, &apartment, placements, agents, &furnishing.node);
    let report = report(&apartment, &objects, at.names, skips);
    let scene = Scene::new(apartment, objects, [AgentSpec::default(); 2])?;
    state.validate(&scene)?;
    Ok(VhImport { scene, state, report })
}

/// Both agents 0.6 m apart around the centre of the character node's room (the first room
/// without one).
fn start_agents(g: &graph::Graph, at: &layout::RoomIndex, apartment: &Apartment, skips: &mut Skips) -> [AgentState; 2] {
    let (nodes, room_names) = (&g.nodes, &at.names);
    let character = nodes
        .iter()
        .position(|n| n.id == 1 && n.is_character())
        .or_else(|| nodes.iter().position(|n| n.is_character()));
    let mut agent_room = 0usize;
    match character {
        Some(ci) => {
            if let Some(&r) = at.in_room.get(&ci) {
                agent_room = r;
            } else if let Some(r) = nodes[ci]
                .plan_box()
                .ok()
                .and_then(|(c, _, _)| apartment.rooms().iter().position(|room| room.rect.contains(c, 0.0)))
            {
                agent_room = r;
            } else {
                skips.note(format!(
                    "character node {} has no room; agents start in {}",
                    nodes[ci].id, room_names[0]
                ));
            }
            if nodes[ci].id != 1 {
                skips.note(format!(
                    "no character node with id 1; agents start in the room of character node {}",
                    nodes[ci].id
                ));
            }
        }
        None => skips.note(format!("no character node; agents start in {}", room_names[0])),
    }
    let rect = apartment.rooms()[agent_room].rect;
    let c = rect.center();
    let agent_at = |dx: f64| AgentState {
        pos: rect.clamp(Vec2::new(c.x + dx, c.y), 0.1),
        room: RoomId(agent_room as u16),
        near: None,
    };
    [agent_at(-0.3), agent_at(0.3)]
}

/// Step 0, with furniture open where its node is an openable in state OPEN.
fn initial_state(
    g: &graph::Graph,
    apartment: &Apartment,
    placements: Vec<Placement>,
    agents: [AgentState; 2],
    furn_node: &[usize],
) -> State {
    let furn = apartment.furniture();
    let mut state = State::new(placements, furn.len(), agents, 0);
    for (fi, &ni) in furn_node.iter().enumerate() {
        state.open[fi] = furn[fi].openable && g.nodes[ni].has_state("OPEN");
    }
    state
}

fn report(apartment: &Apartment, objects: &[ObjectSpec], rooms: Vec<String>, skips: Skips) -> VhReport {
    let mut furniture_by_class: BTreeMap<String, usize> = BTreeMap::new();
    for f in apartment.furniture() {
        *furniture_by_class.entry(f.class.clone()).or_default() += 1;
    }
    let mut objects_by_class: BTreeMap<String, usize> = BTreeMap::new();
    for o in objects {
        *objects_by_class.entry(o.class.clone()).or_default() += 1;
    }
    VhReport {
        rooms,
        doors: apartment.doors().len(),
        furniture: apartment.furniture().len(),
        objects: objects.len(),
        furniture_by_class,
        objects_by_class,
        skipped: skips.lines,
    }
}
