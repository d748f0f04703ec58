//! What the apartment holds: furniture INSIDE a room that can hold things, and the
//! grabbable objects placed ON or INSIDE it.

use super::graph::Graph;
use super::layout::RoomIndex;
use super::{counts_text, Skips};
use crate::world::apartment::Furniture;
use crate::world::classes::furniture_caps;
use crate::world::geom::Rect;
use crate::world::ids::{FurnId, RoomId};
use crate::world::scene::ObjectSpec;
use crate::world::state::Placement;
use std::collections::{BTreeMap, HashMap};

/// O-WAH `clean_house_obj` drops ON edges onto these classes.
const WEIRD_ON_TARGETS: &[&str] =
    &["dishwasher", "kitchencounterdrawer", "dishbowl", "mousemat", "wine", "plate"];
/// Minimum furniture footprint side (metres).
const MIN_FURN_SIZE: f64 = 0.2;

/// The kept furniture in `FurnId` order, with the node each came from.
pub(super) struct Furnishing {
    pub(super) furniture: Vec<Furniture>,
    /// Furniture index of each kept node.
    pub(super) of_node: HashMap<usize, usize>,
    /// Node of each piece of furniture.
    pub(super) node: Vec<usize>,
}

/// Keeps the non-grabbable nodes directly INSIDE a room that are a surface or a container.
pub(super) fn furniture(g: &Graph, at: &RoomIndex, skips: &mut Skips) -> Furnishing {
    let nodes = &g.nodes;
    let mut furniture: Vec<Furniture> = Vec::new();
    let mut of_node: HashMap<usize, usize> = HashMap::new();
    let mut node: Vec<usize> = Vec::new();
    let mut structure = 0;
    let mut no_room = 0;
    let mut no_box = 0;
    let mut small_box = 0;
    let mut made_container: BTreeMap<String, usize> = BTreeMap::new();
    let mut cannot_hold: BTreeMap<String, usize> = BTreeMap::new();
    let mut other_nodes: BTreeMap<String, usize> = BTreeMap::new();
    for (i, n) in nodes.iter().enumerate() {
        if n.is_room() || n.is_door() || n.is_character() || n.is_dropped() || n.has_prop("GRABBABLE") {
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
        let Some(&room) = at.in_room.get(&i) else {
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
        of_node.insert(i, furniture.len());
        node.push(i);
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
    Furnishing { furniture, of_node, node }
}

/// Places each grabbable node INSIDE a kept container or ON a kept surface; `furn` is the
/// apartment's furniture, indexed as `furn_of_node`.
pub(super) fn objects(
    g: &Graph,
    at: &RoomIndex,
    furn_of_node: &HashMap<usize, usize>,
    furn: &[Furniture],
    skips: &mut Skips,
) -> (Vec<ObjectSpec>, Vec<Placement>) {
    let nodes = &g.nodes;
    // ON / INSIDE parents per node in edge order: (inside, target, edge dropped as O-WAH
    // `clean_house_obj` does).
    let mut parents: HashMap<usize, Vec<(bool, usize, bool)>> = HashMap::new();
    for &(f, inside, t) in &g.on_inside {
        let weird = !inside && WEIRD_ON_TARGETS.contains(&nodes[t].class.as_str());
        parents.entry(f).or_default().push((inside, t, weird));
    }
    let mut objects: Vec<ObjectSpec> = Vec::new();
    let mut placements: Vec<Placement> = Vec::new();
    let (mut on_object, mut on_unkept, mut on_weird, mut no_parent) = (0, 0, 0, 0);
    let (mut on_to_in, mut in_to_on) = (0, 0);
    for (i, n) in nodes.iter().enumerate() {
        if !n.has_prop("GRABBABLE") || n.is_dropped() || n.is_room() || n.is_character() {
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
                    .filter(|(t, _)| !at.of_node.contains_key(t))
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
    (objects, placements)
}

/// `furniture_caps`, also for plural class names such as VirtualHome's `kitchencabinets`.
fn class_caps(class: &str) -> (bool, bool, bool) {
    let caps = furniture_caps(class);
    match class.strip_suffix('s') {
        Some(single) if caps == (false, false, false) => furniture_caps(single),
        _ => caps,
    }
}
