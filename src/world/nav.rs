//! Shortest walkable paths. Rooms are convex (axis-aligned rectangles), so inside a
//! room an agent walks straight; between rooms it passes through door points. The
//! door-to-door distances are precomputed (Floyd–Warshall over a handful of doors).
//!
//! Works on plain door points so that it does not depend on the apartment that owns it.

use super::geom::Vec2;
use super::ids::RoomId;

#[derive(Clone, Debug)]
pub struct NavGraph {
    doors: Vec<(Vec2, [RoomId; 2])>,
    /// Doors of each room.
    room_doors: Vec<Vec<usize>>,
    dist: Vec<f64>,
    next: Vec<usize>,
}

/// A waypoint of a route and the room the agent is in while walking to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    pub at: Vec2,
    pub room: RoomId,
}

/// A door as navigation sees it: where it crosses the wall and the two rooms it joins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Portal {
    pub at: Vec2,
    pub rooms: [RoomId; 2],
}

const NONE: usize = usize::MAX;

impl NavGraph {
    /// Rooms `0..num_rooms` joined by `doors`; every door room must be below `num_rooms`.
    pub fn new(num_rooms: usize, doors: &[Portal]) -> Self {
        let n = doors.len();
        let mut room_doors = vec![Vec::new(); num_rooms];
        for (i, d) in doors.iter().enumerate() {
            for r in d.rooms {
                if let Some(v) = room_doors.get_mut(r.index()) {
                    v.push(i);
                }
            }
        }
        let mut dist = vec![f64::INFINITY; n * n];
        let mut next = vec![NONE; n * n];
        for i in 0..n {
            dist[i * n + i] = 0.0;
            next[i * n + i] = i;
            for k in 0..n {
                if i != k && shared_room(&doors[i].rooms, &doors[k].rooms).is_some() {
                    dist[i * n + k] = doors[i].at.dist(doors[k].at);
                    next[i * n + k] = k;
                }
            }
        }
        for m in 0..n {
            for i in 0..n {
                for k in 0..n {
                    let via = dist[i * n + m] + dist[m * n + k];
                    if via < dist[i * n + k] {
                        dist[i * n + k] = via;
                        next[i * n + k] = next[i * n + m];
                    }
                }
            }
        }
        NavGraph { doors: doors.iter().map(|d| (d.at, d.rooms)).collect(), room_doors, dist, next }
    }

    /// Rooms that cannot be reached from `from`.
    pub fn unreachable_from(&self, from: RoomId) -> Vec<RoomId> {
        let nr = self.room_doors.len();
        let mut seen = vec![false; nr];
        let mut stack = vec![from.index()];
        seen[from.index()] = true;
        while let Some(r) = stack.pop() {
            for &d in &self.room_doors[r] {
                for o in self.doors[d].1 {
                    if !seen[o.index()] {
                        seen[o.index()] = true;
                        stack.push(o.index());
                    }
                }
            }
        }
        (0..nr).filter(|&r| !seen[r]).map(|r| RoomId(r as u16)).collect()
    }

    /// Best (first door, last door, length) between two points in different rooms.
    fn best_pair(&self, p: Vec2, a: RoomId, q: Vec2, b: RoomId) -> Option<(usize, usize, f64)> {
        let n = self.doors.len();
        let mut best: Option<(usize, usize, f64)> = None;
        for &i in self.room_doors.get(a.index())? {
            let pi = p.dist(self.doors[i].0);
            for &j in self.room_doors.get(b.index())? {
                let len = pi + self.dist[i * n + j] + self.doors[j].0.dist(q);
                if best.is_none_or(|(_, _, l)| len < l) {
                    best = Some((i, j, len));
                }
            }
        }
        best.filter(|b| b.2.is_finite())
    }

    /// Length of the shortest walk from `p` in room `a` to `q` in room `b`.
    pub fn distance(&self, p: Vec2, a: RoomId, q: Vec2, b: RoomId) -> f64 {
        if a == b {
            return p.dist(q);
        }
        self.best_pair(p, a, q, b).map_or(f64::INFINITY, |x| x.2)
    }

    /// The waypoints of the shortest walk (the last one is `q`); empty if unreachable.
    pub fn route(&self, p: Vec2, a: RoomId, q: Vec2, b: RoomId) -> Vec<Waypoint> {
        if a == b {
            return vec![Waypoint { at: q, room: b }];
        }
        let Some((i, j, _)) = self.best_pair(p, a, q, b) else { return Vec::new() };
        let n = self.doors.len();
        let mut out = vec![Waypoint { at: self.doors[i].0, room: a }];
        let mut cur = i;
        while cur != j {
            let nx = self.next[cur * n + j];
            let room = shared_room(&self.doors[cur].1, &self.doors[nx].1).unwrap_or(a);
            out.push(Waypoint { at: self.doors[nx].0, room });
            cur = nx;
        }
        out.push(Waypoint { at: q, room: b });
        out
    }
}

fn shared_room(a: &[RoomId; 2], b: &[RoomId; 2]) -> Option<RoomId> {
    let mut best: Option<RoomId> = None;
    for x in a {
        if b.contains(x) && best.is_none_or(|y| *x < y) {
            best = Some(*x);
        }
    }
    best
}
