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

use super::apartment::{Apartment, ApartmentError, ApartmentSpec, Door, Furniture, Room, DOOR_TOL};
use super::classes::{furniture_caps, RoomKind};
use super::geom::{Rect, Vec2};
use super::ids::{FurnId, RoomId};
use super::scene::{AgentSpec, ObjectSpec, Scene, SceneError};
use super::state::{AgentState, Placement, State, StateError};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};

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

// ---------------------------------------------------------------------------------------
// Lenient input structs: unknown fields are ignored, everything optional is checked below.

#[derive(Deserialize)]
struct RawTop {
    #[serde(default)]
    nodes: Option<Vec<RawNode>>,
    #[serde(default)]
    edges: Option<Vec<RawEdge>>,
    #[serde(default)]
    graph: Option<RawGraph>,
}

#[derive(Deserialize)]
struct RawGraph {
    #[serde(default)]
    nodes: Option<Vec<RawNode>>,
    #[serde(default)]
    edges: Option<Vec<RawEdge>>,
}

#[derive(Deserialize)]
struct RawNode {
    #[serde(default)]
    id: Option<i64>,
    #[serde(default)]
    class_name: Option<String>,
    #[serde(default)]
    category: Option<String>,
    #[serde(default)]
    bounding_box: Option<RawBbox>,
    #[serde(default)]
    properties: Option<Vec<String>>,
    #[serde(default)]
    states: Option<Vec<String>>,
}

#[derive(Deserialize)]
struct RawBbox {
    #[serde(default)]
    center: Option<Vec<f64>>,
    #[serde(default)]
    size: Option<Vec<f64>>,
}

#[derive(Deserialize)]
struct RawEdge {
    #[serde(default)]
    from_id: Option<i64>,
    #[serde(default)]
    relation_type: Option<String>,
    #[serde(default)]
    to_id: Option<i64>,
}

/// A checked node.
struct Node {
    id: i64,
    class: String,
    category: String,
    bbox: Option<RawBbox>,
    props: Vec<String>,
    states: Vec<String>,
}

impl Node {
    fn has_prop(&self, p: &str) -> bool {
        self.props.iter().any(|q| q.eq_ignore_ascii_case(p))
    }
    fn has_state(&self, s: &str) -> bool {
        self.states.iter().any(|q| q.eq_ignore_ascii_case(s))
    }
    fn is_category(&self, c: &str) -> bool {
        self.category.eq_ignore_ascii_case(c)
    }
    fn is_room(&self) -> bool {
        self.is_category("Rooms")
    }
    fn is_door(&self) -> bool {
        self.is_category("Doors") || self.class == "door" || self.class == "doorjamb"
    }
    fn is_character(&self) -> bool {
        self.is_category("Characters") || self.class == "character"
    }
    fn is_structure(&self) -> bool {
        STRUCTURE_CLASSES.contains(&self.class.as_str())
            || STRUCTURE_CATEGORIES.iter().any(|c| self.is_category(c))
    }
    fn is_dropped(&self) -> bool {
        DROPPED_CLASSES.contains(&self.class.as_str())
    }
    fn is_furniture_like(&self) -> bool {
        FURNITURE_CATEGORIES.iter().any(|c| self.is_category(c))
            || self.has_prop("SURFACES")
            || self.has_prop("CONTAINERS")
    }
    /// Whether the node can end up in the scene or locate something that does; the
    /// furniture and object passes below ignore every other node with all its edges.
    fn is_used(&self) -> bool {
        if self.is_dropped() {
            return false;
        }
        if self.is_room() || self.is_character() || self.has_prop("GRABBABLE") {
            return true;
        }
        !self.is_door() && !self.is_structure() && self.is_furniture_like()
    }
    /// Floor-plan centre and size (x, z) of the bounding box, if it has a usable one.
    fn plan_box(&self) -> Result<(Vec2, f64, f64), String> {
        let Some(bb) = &self.bbox else { return Err("no bounding_box".into()) };
        let (Some(c), Some(s)) = (&bb.center, &bb.size) else {
            return Err("bounding_box needs \"center\" and \"size\"".into());
        };
        if c.len() < 3 || s.len() < 3 {
            return Err(format!("bounding_box center/size need 3 numbers, got {} and {}", c.len(), s.len()));
        }
        let (cx, cz, sx, sz) = (c[0], c[2], s[0], s[2]);
        if ![cx, cz, sx, sz].iter().all(|v| v.is_finite()) {
            return Err("bounding_box has a non-finite number".into());
        }
        Ok((Vec2::new(cx, cz), sx.abs(), sz.abs()))
    }
}

/// Classes that are never furniture or objects.
const STRUCTURE_CLASSES: &[&str] = &["floor", "wall", "ceiling", "window", "door", "doorjamb"];
const STRUCTURE_CATEGORIES: &[&str] = &["Floor", "Floors", "Walls", "Ceiling", "Windows", "Doors"];
/// Removed by the O-WAH episode loader.
const DROPPED_CLASSES: &[&str] = &["garbagecan", "clothespile"];
/// O-WAH `clean_house_obj` drops ON edges onto these classes.
const WEIRD_ON_TARGETS: &[&str] =
    &["dishwasher", "kitchencounterdrawer", "dishbowl", "mousemat", "wine", "plate"];
const FURNITURE_CATEGORIES: &[&str] = &["Furniture", "Appliances", "Electronics"];

/// Door nodes closer than this are one door.
const DOOR_MERGE: f64 = 0.5;
/// A door belongs to the rooms whose rectangles, grown by this, contain its centre.
const DOOR_ROOM_TOL: f64 = 0.5;
/// Two room walls at most this far apart form one shared wall (each is then within
/// `DOOR_TOL` of the midline).
const WALL_GAP: f64 = 2.0 * DOOR_TOL * 0.95;
/// Keep snapped doors this far from the ends of the shared wall when there is room.
const DOOR_END_MARGIN: f64 = 0.45;
/// Shortest shared wall that gets a door when rooms are otherwise disconnected.
const MIN_SHARED_WALL: f64 = 0.8;
/// Minimum furniture footprint side (metres).
const MIN_FURN_SIZE: f64 = 0.2;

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

/// `furniture_caps`, also for plural class names such as VirtualHome's `kitchencabinets`.
fn class_caps(class: &str) -> (bool, bool, bool) {
    let caps = furniture_caps(class);
    match class.strip_suffix('s') {
        Some(single) if caps == (false, false, false) => furniture_caps(single),
        _ => caps,
    }
}

fn room_kind(class: &str) -> (RoomKind, bool) {
    match class {
        "kitchen" => (RoomKind::Kitchen, true),
        "livingroom" | "living_room" => (RoomKind::Livingroom, true),
        "bedroom" | "kids_bedroom" => (RoomKind::Bedroom, true),
        "bathroom" => (RoomKind::Bathroom, true),
        _ => (RoomKind::Livingroom, false),
    }
}

/// Same test as the apartment validation: `p` within `DOOR_TOL` of the rectangle's boundary.
fn near_boundary(r: &Rect, p: Vec2) -> bool {
    if !r.contains(p, DOOR_TOL) {
        return false;
    }
    let d = (p.x - r.x0).abs().min((p.x - r.x1).abs()).min((p.y - r.y0).abs()).min((p.y - r.y1).abs());
    d <= DOOR_TOL
}

/// The point on the wall shared by `a` and `b` nearest to `p`, if they share one.
fn snap_door(p: Vec2, a: &Rect, b: &Rect) -> Option<Vec2> {
    let mut best: Option<(f64, Vec2)> = None;
    let mut consider = |q: Vec2| {
        if q.is_finite() && near_boundary(a, q) && near_boundary(b, q) {
            let d = p.dist(q);
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, q));
            }
        }
    };
    // Walls at constant x.
    for (ea, eb) in [(a.x1, b.x0), (a.x0, b.x1)] {
        let (lo, hi) = (a.y0.max(b.y0), a.y1.min(b.y1));
        if (ea - eb).abs() <= WALL_GAP && hi >= lo {
            let m = DOOR_END_MARGIN.min((hi - lo) / 2.0);
            consider(Vec2::new((ea + eb) / 2.0, p.y.clamp(lo + m, hi - m)));
        }
    }
    // Walls at constant y.
    for (ea, eb) in [(a.y1, b.y0), (a.y0, b.y1)] {
        let (lo, hi) = (a.x0.max(b.x0), a.x1.min(b.x1));
        if (ea - eb).abs() <= WALL_GAP && hi >= lo {
            let m = DOOR_END_MARGIN.min((hi - lo) / 2.0);
            consider(Vec2::new(p.x.clamp(lo + m, hi - m), (ea + eb) / 2.0));
        }
    }
    best.map(|(_, q)| q)
}

/// The first ON/INSIDE cycle among nodes with `keep`, as (node, relation to the next node is
/// INSIDE) around it. Iterative DFS in node and edge order, so the answer is deterministic.
fn find_cycle(adj: &[Vec<(usize, bool)>], keep: impl Fn(usize) -> bool) -> Option<Vec<(usize, bool)>> {
    const NEW: u8 = 0;
    const OPEN: u8 = 1;
    const DONE: u8 = 2;
    let mut color = vec![NEW; adj.len()];
    for s in (0..adj.len()).filter(|&s| keep(s)) {
        if color[s] != NEW {
            continue;
        }
        color[s] = OPEN;
        // (node, number of its edges tried); the last tried edge leads to the next frame.
        let mut stack: Vec<(usize, usize)> = vec![(s, 0)];
        while let Some(&(u, k)) = stack.last() {
            let Some(&(v, _)) = adj[u].get(k) else {
                color[u] = DONE;
                stack.pop();
                continue;
            };
            if let Some(top) = stack.last_mut() {
                top.1 += 1;
            }
            if !keep(v) {
                continue;
            }
            match color[v] {
                NEW => {
                    color[v] = OPEN;
                    stack.push((v, 0));
                }
                OPEN => {
                    let start = stack.iter().position(|&(w, _)| w == v).unwrap_or(0);
                    return Some(stack[start..].iter().map(|&(w, k)| (w, adj[w][k - 1].1)).collect());
                }
                _ => {}
            }
        }
    }
    None
}

/// `node 7 (kitchentable) INSIDE node 9 (plate) ON node 7 (kitchentable)`.
fn cycle_text(nodes: &[Node], cycle: &[(usize, bool)]) -> String {
    let name = |i: usize| format!("node {} ({})", nodes[i].id, nodes[i].class);
    let mut out = String::new();
    for &(i, inside) in cycle {
        out += &format!("{} {} ", name(i), if inside { "INSIDE" } else { "ON" });
    }
    out + &name(cycle[0].0)
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Imports a VirtualHome environment graph.
pub fn import_vh(json: &str) -> Result<VhImport, VhError> {
    let top: RawTop = serde_json::from_str(json)?;
    let (raw_nodes, raw_edges) = match (top.nodes, top.edges, top.graph) {
        (Some(n), Some(e), _) => (n, e),
        (None, None, Some(g)) => {
            (g.nodes.ok_or(VhError::MissingList("nodes"))?, g.edges.ok_or(VhError::MissingList("edges"))?)
        }
        (None, _, _) => return Err(VhError::MissingList("nodes")),
        (Some(_), None, _) => return Err(VhError::MissingList("edges")),
    };

    // ---- nodes and edges -----------------------------------------------------------------
    let mut nodes = Vec::with_capacity(raw_nodes.len());
    let mut by_id: HashMap<i64, usize> = HashMap::with_capacity(raw_nodes.len());
    for (index, n) in raw_nodes.into_iter().enumerate() {
        let id = n.id.ok_or(VhError::NodeField { index, field: "id" })?;
        let class = n.class_name.ok_or(VhError::NodeField { index, field: "class_name" })?;
        let class = class.trim().to_string();
        if class.is_empty() {
            return Err(VhError::EmptyClass { index, id });
        }
        if let Some(&first) = by_id.get(&id) {
            return Err(VhError::DuplicateId { id, first, second: index });
        }
        by_id.insert(id, index);
        nodes.push(Node {
            id,
            class,
            category: n.category.unwrap_or_default(),
            bbox: n.bounding_box,
            props: n.properties.unwrap_or_default(),
            states: n.states.unwrap_or_default(),
        });
    }
    // (from node, relation, to node) for ON / INSIDE; other relations are only counted.
    let mut on_inside: Vec<(usize, bool, usize)> = Vec::new();
    let mut other_rel: BTreeMap<String, usize> = BTreeMap::new();
    for (index, e) in raw_edges.into_iter().enumerate() {
        let rel = e.relation_type.ok_or(VhError::EdgeField { index, field: "relation_type" })?;
        let from = e.from_id.ok_or(VhError::EdgeField { index, field: "from_id" })?;
        let to = e.to_id.ok_or(VhError::EdgeField { index, field: "to_id" })?;
        let rel = rel.trim().to_ascii_uppercase();
        let lookup = |id: i64, field: &'static str| {
            by_id.get(&id).copied().ok_or_else(|| VhError::UnknownNode {
                index,
                relation: rel.clone(),
                id,
                field,
            })
        };
        let f = lookup(from, "from_id")?;
        let t = lookup(to, "to_id")?;
        match rel.as_str() {
            "ON" => on_inside.push((f, false, t)),
            "INSIDE" => on_inside.push((f, true, t)),
            _ => *other_rel.entry(rel).or_default() += 1,
        }
    }

    let mut skips = Skips::default();
    // A cycle has no consistent placement; the passes below would each drop some edge of it
    // without saying so, so refuse it when it matters and report it when it does not.
    let mut adj: Vec<Vec<(usize, bool)>> = vec![Vec::new(); nodes.len()];
    for &(f, inside, t) in &on_inside {
        adj[f].push((t, inside));
    }
    if let Some(mut c) = find_cycle(&adj, |i| nodes[i].is_used()) {
        // Start from the first node in node order so the message does not depend on DFS order.
        let first = (0..c.len()).min_by_key(|&k| c[k].0).unwrap_or(0);
        c.rotate_left(first);
        let ids = c.iter().map(|&(i, _)| nodes[i].id).collect();
        return Err(VhError::ContainmentCycle { ids, path: cycle_text(&nodes, &c) });
    }
    if let Some(c) = find_cycle(&adj, |_| true) {
        skips.note(format!(
            "ON/INSIDE cycles through ignored nodes left as they are (e.g. {})",
            cycle_text(&nodes, &c)
        ));
    }
    let dropped = |n: &Node| n.is_dropped();
    skips.add(
        nodes.iter().filter(|n| dropped(n)).count(),
        "garbagecan/clothespile nodes dropped (as the O-WAH episode loader does)",
    );

    // ---- rooms ---------------------------------------------------------------------------
    let mut rooms: Vec<Room> = Vec::new();
    let mut room_names: Vec<String> = Vec::new();
    let mut room_of_node: HashMap<usize, usize> = HashMap::new();
    for (i, n) in nodes.iter().enumerate().filter(|(_, n)| n.is_room()) {
        let (c, w, h) = match n.plan_box() {
            Ok(b) => b,
            Err(_) if n.bbox.is_none() => {
                return Err(VhError::RoomNoBbox { id: n.id, class: n.class.clone() })
            }
            Err(why) => return Err(VhError::RoomBadBbox { id: n.id, class: n.class.clone(), why }),
        };
        if !(w > 0.0 && h > 0.0) {
            return Err(VhError::RoomBadBbox {
                id: n.id,
                class: n.class.clone(),
                why: format!("floor size {w} x {h} is not positive"),
            });
        }
        let (kind, exact) = room_kind(&n.class);
        if !exact || n.class != kind.name() {
            skips.note(format!("room {} \"{}\" imported as {}", n.id, n.class, kind.name()));
        }
        room_of_node.insert(i, rooms.len());
        room_names.push(format!("{} ({})", kind.name(), n.id));
        rooms.push(Room { kind, rect: Rect::centered(c, w, h) });
    }
    if rooms.is_empty() {
        return Err(VhError::NoRooms);
    }
    // VH room boxes often reach past the walls (into the next room); the floor tiles INSIDE
    // a room mark its real extent, so clip the box to them when there are any.
    let mut floor_ext: Vec<Option<Rect>> = vec![None; rooms.len()];
    for &(f, inside, t) in &on_inside {
        let (true, Some(&r)) = (inside, room_of_node.get(&t)) else { continue };
        let n = &nodes[f];
        if !(n.class == "floor" || n.is_category("Floor") || n.is_category("Floors")) {
            continue;
        }
        let Ok((c, w, h)) = n.plan_box() else { continue };
        let b = Rect::centered(c, w, h);
        floor_ext[r] = Some(match floor_ext[r] {
            None => b,
            Some(e) => Rect::new(e.x0.min(b.x0), e.y0.min(b.y0), e.x1.max(b.x1), e.y1.max(b.y1)),
        });
    }
    let mut trimmed = Vec::new();
    for (r, ext) in floor_ext.iter().enumerate() {
        let Some(e) = ext else { continue };
        let a = rooms[r].rect;
        let clip = Rect::new(a.x0.max(e.x0), a.y0.max(e.y0), a.x1.min(e.x1), a.y1.min(e.y1));
        if clip.is_valid() && clip.width() >= 1.0 && clip.height() >= 1.0 && clip != a {
            rooms[r].rect = clip;
            trimmed.push(room_names[r].clone());
        }
    }
    if !trimmed.is_empty() {
        skips.note(format!(
            "{} room rectangles clipped to the extent of their floor nodes ({})",
            trimmed.len(),
            trimmed.join(", ")
        ));
    }
    if rooms.len() > 64 {
        return Err(VhError::TooManyRooms { n: rooms.len() });
    }

    // ---- doors ---------------------------------------------------------------------------
    let mut door_points: Vec<Vec2> = Vec::new();
    let (mut door_no_box, mut door_merged, mut door_unmatched) = (0, 0, 0);
    for n in nodes.iter().filter(|n| n.is_door() && !n.is_room()) {
        match n.plan_box() {
            Ok((c, _, _)) => {
                if door_points.iter().any(|p| p.dist(c) < DOOR_MERGE) {
                    door_merged += 1;
                } else {
                    door_points.push(c);
                }
            }
            Err(_) => door_no_box += 1,
        }
    }
    let mut doors: Vec<Door> = Vec::new();
    for &p in &door_points {
        let cand: Vec<usize> =
            (0..rooms.len()).filter(|&r| rooms[r].rect.expand(DOOR_ROOM_TOL).contains(p, 0.0)).collect();
        let mut best: Option<(f64, usize, usize, Vec2)> = None;
        for (k, &a) in cand.iter().enumerate() {
            for &b in &cand[k + 1..] {
                if let Some(q) = snap_door(p, &rooms[a].rect, &rooms[b].rect) {
                    let d = p.dist(q);
                    if best.is_none_or(|bb| d < bb.0) {
                        best = Some((d, a, b, q));
                    }
                }
            }
        }
        match best {
            Some((_, a, b, q)) => doors.push(Door { rooms: [RoomId(a as u16), RoomId(b as u16)], at: q }),
            None => door_unmatched += 1,
        }
    }
    skips.add(door_no_box, "door nodes without a usable bounding_box");
    skips.add(door_merged, format!("door nodes merged into a door node within {DOOR_MERGE} m"));
    skips.add(door_unmatched, "doors not on a wall between two rooms (exterior doors)");

    // Connect what the door nodes left disconnected through shared walls.
    let nr = rooms.len();
    let mut parent: Vec<usize> = (0..nr).collect();
    for d in &doors {
        let (a, b) = (find(&mut parent, d.rooms[0].index()), find(&mut parent, d.rooms[1].index()));
        parent[a] = b;
    }
    let mut added = 0;
    for a in 0..nr {
        for b in a + 1..nr {
            if find(&mut parent, a) == find(&mut parent, b) {
                continue;
            }
            let (ra, rb) = (rooms[a].rect, rooms[b].rect);
            let Some((e0, e1)) = ra.shared_edge(&rb, WALL_GAP, MIN_SHARED_WALL) else { continue };
            let mid = Vec2::new((e0.x + e1.x) / 2.0, (e0.y + e1.y) / 2.0);
            let Some(q) = snap_door(mid, &ra, &rb) else { continue };
            doors.push(Door { rooms: [RoomId(a as u16), RoomId(b as u16)], at: q });
            added += 1;
            let (fa, fb) = (find(&mut parent, a), find(&mut parent, b));
            parent[fa] = fb;
        }
    }
    if added > 0 {
        skips.note(format!("{added} doors added in the middle of shared walls to connect rooms"));
    }
    let root0 = find(&mut parent, 0);
    let unreached: Vec<String> =
        (0..nr).filter(|&r| find(&mut parent, r) != root0).map(|r| room_names[r].clone()).collect();
    if !unreached.is_empty() {
        return Err(VhError::Disconnected { start: room_names[0].clone(), unreached: unreached.join(", ") });
    }

    // ---- furniture -----------------------------------------------------------------------
    // Direct INSIDE-room parent of each node (first such edge).
    let mut in_room: HashMap<usize, usize> = HashMap::new();
    for &(f, inside, t) in &on_inside {
        if inside {
            if let Some(&r) = room_of_node.get(&t) {
                in_room.entry(f).or_insert(r);
            }
        }
    }
    let mut furniture: Vec<Furniture> = Vec::new();
    let mut furn_of_node: HashMap<usize, usize> = HashMap::new();
    let mut furn_node: Vec<usize> = Vec::new();
    let mut structure = 0;
    let mut no_room = 0;
    let mut no_box = 0;
    let mut small_box = 0;
    let mut made_container: BTreeMap<String, usize> = BTreeMap::new();
    let mut cannot_hold: BTreeMap<String, usize> = BTreeMap::new();
    let mut other_nodes: BTreeMap<String, usize> = BTreeMap::new();
    for (i, n) in nodes.iter().enumerate() {
        if n.is_room() || n.is_door() || n.is_character() || dropped(n) || n.has_prop("GRABBABLE") {
            continue;
        }
        if n.is_structure() {
            structure += 1;
            continue;
        }
        if !n.is_furniture_like() {
            let cat = if n.category.is_empty() { "no category" } else { n.category.as_str() };
            *other_nodes.entry(cat.to_string()).or_default() += 1;
            continue;
        }
        let Some(&room) = in_room.get(&i) else {
            no_room += 1;
            continue;
        };
        let (surface, mut container, openable) =
            if n.has_prop("SURFACES") || n.has_prop("CONTAINERS") || n.has_prop("CAN_OPEN") {
                (n.has_prop("SURFACES"), n.has_prop("CONTAINERS"), n.has_prop("CAN_OPEN"))
            } else {
                class_caps(&n.class)
            };
        if openable && !container && (class_caps(&n.class).1 || !surface) {
            // Its inside exists: it opens, and either its class is a container or it is
            // nothing else.
            container = true;
            *made_container.entry(n.class.clone()).or_default() += 1;
        }
        if !surface && !container {
            *cannot_hold.entry(n.class.clone()).or_default() += 1;
            continue;
        }
        let Ok((c, w, h)) = n.plan_box() else {
            no_box += 1;
            continue;
        };
        if w < MIN_FURN_SIZE || h < MIN_FURN_SIZE {
            small_box += 1;
        }
        furn_of_node.insert(i, furniture.len());
        furn_node.push(i);
        furniture.push(Furniture {
            class: n.class.clone(),
            room: RoomId(room as u16),
            rect: Rect::centered(c, w.max(MIN_FURN_SIZE), h.max(MIN_FURN_SIZE)),
            surface,
            container,
            openable,
            stand: None,
        });
    }
    skips.add(structure, "floor/wall/ceiling/window nodes ignored");
    if !other_nodes.is_empty() {
        let n: usize = other_nodes.values().sum();
        skips.note(format!(
            "{n} non-grabbable nodes that are not furniture ignored ({})",
            counts_text(&other_nodes, 6)
        ));
    }
    skips.add(no_room, "furniture nodes not directly INSIDE a room");
    if !cannot_hold.is_empty() {
        let n: usize = cannot_hold.values().sum();
        skips.note(format!(
            "{n} furniture nodes that are neither surface nor container ({})",
            counts_text(&cannot_hold, 8)
        ));
    }
    skips.add(no_box, "furniture nodes without a usable bounding_box");
    if small_box > 0 {
        skips.note(format!("{small_box} furniture footprints enlarged to at least {MIN_FURN_SIZE} m"));
    }
    if !made_container.is_empty() {
        let n: usize = made_container.values().sum();
        skips.note(format!(
            "{n} openable furniture without CONTAINERS made containers ({})",
            counts_text(&made_container, 8)
        ));
    }

    let apartment =
        Apartment::new(ApartmentSpec { name: "VirtualHome import".to_string(), rooms, doors, furniture })?;
    let furn = apartment.furniture();

    // ---- objects -------------------------------------------------------------------------
    // ON / INSIDE parents per node, in edge order.
    // (inside, target, edge dropped like O-WAH `clean_house_obj` does).
    let mut parents: HashMap<usize, Vec<(bool, usize, bool)>> = HashMap::new();
    for &(f, inside, t) in &on_inside {
        let weird = !inside && WEIRD_ON_TARGETS.contains(&nodes[t].class.as_str());
        parents.entry(f).or_default().push((inside, t, weird));
    }
    let mut objects: Vec<ObjectSpec> = Vec::new();
    let mut placements: Vec<Placement> = Vec::new();
    let (mut on_object, mut on_unkept, mut on_weird, mut no_parent) = (0, 0, 0, 0);
    let (mut on_to_in, mut in_to_on) = (0, 0);
    for (i, n) in nodes.iter().enumerate() {
        if !n.has_prop("GRABBABLE") || dropped(n) || n.is_room() || n.is_character() {
            continue;
        }
        let ps = parents.get(&i).map(Vec::as_slice).unwrap_or(&[]);
        let kept = |want_inside: bool| {
            ps.iter().find_map(|&(inside, t, weird)| {
                let fi = *furn_of_node.get(&t)?;
                (inside == want_inside && !weird).then_some(fi)
            })
        };
        // INSIDE a container first, then ON a surface, then a mismatched edge adapted to what
        // the target can do.
        let inside_c = kept(true).filter(|&f| furn[f].container);
        let on_s = kept(false).filter(|&f| furn[f].surface);
        let place = if let Some(f) = inside_c {
            Some(Placement::In(FurnId(f as u16)))
        } else if let Some(f) = on_s {
            Some(Placement::On(FurnId(f as u16)))
        } else if let Some(f) = kept(true).or(kept(false)) {
            // Only possible when the relation does not match the capability.
            if furn[f].surface {
                in_to_on += 1;
                Some(Placement::On(FurnId(f as u16)))
            } else {
                on_to_in += 1;
                Some(Placement::In(FurnId(f as u16)))
            }
        } else {
            None
        };
        match place {
            Some(p) => {
                objects.push(ObjectSpec { class: n.class.clone() });
                placements.push(p);
            }
            None => {
                let non_room: Vec<(usize, bool)> = ps
                    .iter()
                    .map(|&(_, t, w)| (t, w))
                    .filter(|(t, _)| !room_of_node.contains_key(t))
                    .collect();
                if non_room.iter().any(|&(t, _)| nodes[t].has_prop("GRABBABLE")) {
                    on_object += 1;
                } else if non_room.iter().any(|&(_, w)| !w) {
                    on_unkept += 1;
                } else if !non_room.is_empty() {
                    on_weird += 1;
                } else {
                    no_parent += 1;
                }
            }
        }
    }
    skips.add(on_object, "objects ON/INSIDE another object");
    skips.add(on_unkept, "objects ON/INSIDE furniture that was not kept");
    skips.add(
        on_weird,
        "objects only ON dishwasher/kitchencounterdrawer/mousemat (edges dropped as O-WAH clean_house_obj does)",
    );
    skips.add(no_parent, "objects with no ON/INSIDE furniture parent");
    if on_to_in > 0 {
        skips.note(format!("{on_to_in} objects ON container-only furniture placed INSIDE it"));
    }
    if in_to_on > 0 {
        skips.note(format!("{in_to_on} objects INSIDE surface-only furniture placed ON it"));
    }
    for (rel, n) in &other_rel {
        skips.add(*n, format!("{rel} edges ignored"));
    }

    // ---- agents and state ----------------------------------------------------------------
    let character = nodes
        .iter()
        .position(|n| n.id == 1 && n.is_character())
        .or_else(|| nodes.iter().position(|n| n.is_character()));
    let mut agent_room = 0usize;
    match character {
        Some(ci) => {
            if let Some(&r) = in_room.get(&ci) {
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
    let agents = [agent_at(-0.3), agent_at(0.3)];
    let n_furn = furn.len();
    let mut state = State::new(placements, n_furn, agents, 0);
    for (fi, &ni) in furn_node.iter().enumerate() {
        state.open[fi] = furn[fi].openable && nodes[ni].has_state("OPEN");
    }

    let mut furniture_by_class: BTreeMap<String, usize> = BTreeMap::new();
    for f in furn {
        *furniture_by_class.entry(f.class.clone()).or_default() += 1;
    }
    let mut objects_by_class: BTreeMap<String, usize> = BTreeMap::new();
    for o in &objects {
        *objects_by_class.entry(o.class.clone()).or_default() += 1;
    }
    let report = VhReport {
        rooms: room_names,
        doors: apartment.doors().len(),
        furniture: n_furn,
        objects: objects.len(),
        furniture_by_class,
        objects_by_class,
        skipped: skips.lines,
    };
    let scene = Scene::new(apartment, objects, [AgentSpec::default(); 2])?;
    state.validate(&scene)?;
    Ok(VhImport { scene, state, report })
}
