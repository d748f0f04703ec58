//! The floor plan: rooms from their bounding boxes (clipped to their floor tiles), doors
//! from door nodes snapped onto shared walls, and doors added where rooms stay disconnected.

use super::graph::Graph;
use super::{Skips, VhError};
use crate::world::apartment::{Door, Room, DOOR_TOL};
use crate::world::classes::RoomKind;
use crate::world::geom::{Rect, Vec2};
use crate::world::ids::RoomId;
use std::collections::HashMap;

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

/// Which room each node is in, and how rooms are named in the report and messages.
pub(super) struct RoomIndex {
    /// One per room in `RoomId` order, e.g. `"kitchen (11)"`.
    pub(super) names: Vec<String>,
    /// Room of each room node.
    pub(super) of_node: HashMap<usize, usize>,
    /// Room a node is directly INSIDE (its first such edge).
    pub(super) in_room: HashMap<usize, usize>,
}

/// The rooms in node order; every room node needs a usable bounding box.
pub(super) fn rooms(g: &Graph, skips: &mut Skips) -> Result<(Vec<Room>, RoomIndex), VhError> {
    let nodes = &g.nodes;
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
    clip_to_floors(g, &mut rooms, &room_names, &room_of_node, skips);
    if rooms.len() > 64 {
        return Err(VhError::TooManyRooms { n: rooms.len() });
    }
    let mut in_room: HashMap<usize, usize> = HashMap::new();
    for &(f, inside, t) in &g.on_inside {
        if inside {
            if let Some(&r) = room_of_node.get(&t) {
                in_room.entry(f).or_insert(r);
            }
        }
    }
    Ok((rooms, RoomIndex { names: room_names, of_node: room_of_node, in_room }))
}

/// VH room boxes often reach past the walls (into the next room); the floor tiles INSIDE
/// a room mark its real extent, so clip the box to them when there are any.
fn clip_to_floors(
    g: &Graph,
    rooms: &mut [Room],
    room_names: &[String],
    room_of_node: &HashMap<usize, usize>,
    skips: &mut Skips,
) {
    let nodes = &g.nodes;
    let mut floor_ext: Vec<Option<Rect>> = vec![None; rooms.len()];
    for &(f, inside, t) in &g.on_inside {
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
}

/// A door for each distinct door node between two rooms, then doors through shared walls
/// until every room is reachable from the first.
pub(super) fn doors(g: &Graph, rooms: &[Room], names: &[String], skips: &mut Skips) -> Result<Vec<Door>, VhError> {
    let nodes = &g.nodes;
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

    connect(rooms, names, &mut doors, skips)?;
    Ok(doors)
}

/// Joins what the door nodes left disconnected with doors in the middle of shared walls;
/// a room still unreachable from the first is an error.
fn connect(rooms: &[Room], room_names: &[String], doors: &mut Vec<Door>, skips: &mut Skips) -> Result<(), VhError> {
    let nr = rooms.len();
    let mut parent: Vec<usize> = (0..nr).collect();
    for d in doors.iter() {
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
    Ok(())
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

/// Union-find root, halving the path on the way.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}
