//! A seeded procedural apartment generator: four rooms (kitchen, living room, bedroom,
//! bathroom) in one of three layouts, doors on shared walls (a random spanning tree,
//! sometimes one more), and furniture along the walls. Every goal container appears,
//! so every goal of the 661 is possible.

use super::apartment::{Apartment, ApartmentSpec, Door, Furniture, Room};
use super::classes::{furniture_caps, RoomKind};
use super::geom::{Rect, Vec2};
use super::ids::RoomId;
use rand::{Rng, RngExt, SeedableRng};
use rand_pcg::Pcg32;

/// Room arrangements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Two rows of two.
    Grid,
    /// Four in a row.
    Row,
    /// Three in a row and one above an end or the middle.
    Ell,
}

/// (class, long side, short side, against a wall).
type Piece = (&'static str, f64, f64, bool);

fn pieces(kind: RoomKind, rng: &mut Pcg32) -> Vec<Piece> {
    let mut v: Vec<Piece> = match kind {
        RoomKind::Kitchen => vec![
            ("fridge", 0.8, 0.7, true),
            ("stove", 0.8, 0.65, true),
            ("dishwasher", 0.6, 0.6, true),
            ("microwave", 0.6, 0.45, true),
            ("kitchencabinet", 1.2, 0.5, true),
            ("kitchencounter", 1.6, 0.6, true),
            ("kitchentable", 1.4, 0.9, false),
        ],
        RoomKind::Livingroom => vec![
            ("sofa", 2.0, 0.9, true),
            ("tvstand", 1.4, 0.45, true),
            ("cabinet", 1.0, 0.5, true),
            ("bookshelf", 1.0, 0.4, true),
            ("coffeetable", 1.1, 0.6, false),
        ],
        RoomKind::Bedroom => vec![
            ("bed", 2.0, 1.6, true),
            ("nightstand", 0.5, 0.45, true),
            ("desk", 1.2, 0.6, true),
            ("cabinet", 1.0, 0.5, true),
        ],
        RoomKind::Bathroom => vec![
            ("bathroomcounter", 1.2, 0.55, true),
            ("bathroomcabinet", 0.8, 0.4, true),
            ("toilet", 0.7, 0.5, true),
        ],
    };
    // Some apartments have a second kitchen cabinet: instance ambiguity matters for NOPA.
    if kind == RoomKind::Kitchen && rng.random_bool(0.5) {
        v.push(("kitchencabinet", 1.0, 0.5, true));
    }
    v
}

fn dim(rng: &mut Pcg32, lo: f64, hi: f64) -> f64 {
    let steps = ((hi - lo) / 0.5) as u32;
    lo + 0.5 * rng.random_range(0..=steps) as f64
}

fn room_rects(layout: Layout, rng: &mut Pcg32) -> Vec<Rect> {
    match layout {
        Layout::Grid => {
            let (w0, w1) = (dim(rng, 4.5, 7.5), dim(rng, 4.5, 7.5));
            let (h0, h1) = (dim(rng, 4.5, 7.0), dim(rng, 4.5, 7.0));
            vec![
                Rect::new(0.0, 0.0, w0, h0),
                Rect::new(w0, 0.0, w0 + w1, h0),
                Rect::new(0.0, h0, w0, h0 + h1),
                Rect::new(w0, h0, w0 + w1, h0 + h1),
            ]
        }
        Layout::Row => {
            let h = dim(rng, 5.0, 7.0);
            let mut x = 0.0;
            (0..4)
                .map(|_| {
                    let w = dim(rng, 4.0, 6.5);
                    let r = Rect::new(x, 0.0, x + w, h);
                    x += w;
                    r
                })
                .collect()
        }
        Layout::Ell => {
            let h = dim(rng, 4.5, 7.0);
            let mut x = 0.0;
            let mut v: Vec<Rect> = (0..3)
                .map(|_| {
                    let w = dim(rng, 4.5, 7.0);
                    let r = Rect::new(x, 0.0, x + w, h);
                    x += w;
                    r
                })
                .collect();
            let base = v[rng.random_range(0..3)];
            let h2 = dim(rng, 4.0, 6.0);
            v.push(Rect::new(base.x0, -h2, base.x1, 0.0));
            v
        }
    }
}

/// Generates an apartment; the same seed gives the same apartment.
pub fn generate(seed: u64, layout: Option<Layout>) -> Apartment {
    let mut rng = Pcg32::seed_from_u64(seed);
    let layout = layout.unwrap_or([Layout::Grid, Layout::Row, Layout::Ell][rng.random_range(0..3)]);
    loop {
        if let Some(a) = try_generate(&mut rng, layout, seed) {
            return a;
        }
    }
}

fn try_generate(rng: &mut Pcg32, layout: Layout, seed: u64) -> Option<Apartment> {
    let rects = room_rects(layout, rng);
    let mut kinds = RoomKind::ALL.to_vec();
    for i in (1..kinds.len()).rev() {
        kinds.swap(i, rng.random_range(0..=i));
    }
    let rooms: Vec<Room> = rects.iter().zip(&kinds).map(|(r, k)| Room { kind: *k, rect: *r }).collect();

    // Candidate doors between touching rooms; a random spanning tree plus maybe one more.
    let mut pairs = Vec::new();
    for i in 0..rooms.len() {
        for j in i + 1..rooms.len() {
            if let Some(seg) = rooms[i].rect.shared_edge(&rooms[j].rect, 1e-9, 1.6) {
                pairs.push((i, j, seg));
            }
        }
    }
    for i in (1..pairs.len()).rev() {
        pairs.swap(i, rng.random_range(0..=i));
    }
    let mut comp: Vec<usize> = (0..rooms.len()).collect();
    let mut doors = Vec::new();
    let mut spare = Vec::new();
    for (i, j, seg) in pairs {
        let (ci, cj) = (comp[i], comp[j]);
        if ci != cj {
            comp.iter_mut().filter(|c| **c == cj).for_each(|c| *c = ci);
            doors.push(door(i, j, seg, rng));
        } else {
            spare.push((i, j, seg));
        }
    }
    if let Some(&(i, j, seg)) = spare.first() {
        if rng.random_bool(0.5) {
            doors.push(door(i, j, seg, rng));
        }
    }

    let mut furniture = Vec::new();
    for (ri, room) in rooms.iter().enumerate() {
        let mut placed: Vec<Rect> = Vec::new();
        let blocked: Vec<Rect> =
            doors.iter().filter(|d: &&Door| d.rooms.contains(&RoomId(ri as u16))).map(|d| Rect::centered(d.at, 2.0, 2.0)).collect();
        for (class, long, short, wall) in pieces(room.kind, rng) {
            let r = (0..300).find_map(|_| {
                let r = if wall { against_wall(&room.rect, long, short, rng) } else { in_middle(&room.rect, long, short, rng)? };
                let clear = |o: &Rect| !r.expand(0.45).overlaps(o);
                (placed.iter().all(clear) && blocked.iter().all(|b| !r.overlaps(b))).then_some(r)
            })?;
            placed.push(r);
            let (surface, container, openable) = furniture_caps(class);
            furniture.push(Furniture {
                class: class.to_string(),
                room: RoomId(ri as u16),
                rect: r,
                surface,
                container,
                openable,
                stand: None,
            });
        }
    }
    let spec = ApartmentSpec { name: format!("generated-{seed}"), rooms, doors, furniture };
    let apt = Apartment::new(spec).ok()?;
    // Nobody should have to stand inside another piece of furniture.
    let ok = (0..apt.furniture().len()).all(|i| {
        let s = apt.stand(super::ids::FurnId(i as u16));
        apt.furniture().iter().all(|f| !f.rect.contains(s, 0.05))
    });
    ok.then_some(apt)
}

fn door(i: usize, j: usize, (a, b): (Vec2, Vec2), rng: &mut Pcg32) -> Door {
    let len = a.dist(b);
    let t = 0.8 + rng.random::<f64>() * (len - 1.6).max(0.0);
    Door { rooms: [RoomId(i as u16), RoomId(j as u16)], at: a.towards(b, t) }
}

fn against_wall(room: &Rect, long: f64, short: f64, rng: &mut impl Rng) -> Rect {
    let m = 0.05;
    match rng.random_range(0..4) {
        0 | 1 => {
            let x = room.x0 + m + rng.random::<f64>() * (room.width() - long - 2.0 * m).max(0.0);
            let y = if rng.random_bool(0.5) { room.y0 + m } else { room.y1 - m - short };
            Rect::new(x, y, x + long, y + short)
        }
        _ => {
            let y = room.y0 + m + rng.random::<f64>() * (room.height() - long - 2.0 * m).max(0.0);
            let x = if rng.random_bool(0.5) { room.x0 + m } else { room.x1 - m - short };
            Rect::new(x, y, x + short, y + long)
        }
    }
}

fn in_middle(room: &Rect, long: f64, short: f64, rng: &mut impl Rng) -> Option<Rect> {
    let inner = room.expand(-1.1);
    if !inner.is_valid() || inner.width() < long || inner.height() < short {
        return None;
    }
    let x = inner.x0 + rng.random::<f64>() * (inner.width() - long);
    let y = inner.y0 + rng.random::<f64>() * (inner.height() - short);
    Some(Rect::new(x, y, x + long, y + short))
}
