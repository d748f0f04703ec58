//! The input graph: lenient raw structs, checked nodes and edges, the containment-cycle check.

use super::{Skips, VhError};
use crate::world::geom::Vec2;
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};

// Lenient input structs: unknown fields are ignored, everything optional is checked in `parse`.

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
pub(super) struct RawBbox {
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
pub(super) struct Node {
    pub(super) id: i64,
    pub(super) class: String,
    pub(super) category: String,
    pub(super) bbox: Option<RawBbox>,
    pub(super) props: Vec<String>,
    pub(super) states: Vec<String>,
}

impl Node {
    pub(super) fn has_prop(&self, p: &str) -> bool {
        self.props.iter().any(|q| q.eq_ignore_ascii_case(p))
    }
    pub(super) fn has_state(&self, s: &str) -> bool {
        self.states.iter().any(|q| q.eq_ignore_ascii_case(s))
    }
    pub(super) fn is_category(&self, c: &str) -> bool {
        self.category.eq_ignore_ascii_case(c)
    }
    pub(super) fn is_room(&self) -> bool {
        self.is_category("Rooms")
    }
    pub(super) fn is_door(&self) -> bool {
        self.is_category("Doors") || self.class == "door" || self.class == "doorjamb"
    }
    pub(super) fn is_character(&self) -> bool {
        self.is_category("Characters") || self.class == "character"
    }
    pub(super) fn is_structure(&self) -> bool {
        STRUCTURE_CLASSES.contains(&self.class.as_str())
            || STRUCTURE_CATEGORIES.iter().any(|c| self.is_category(c))
    }
    pub(super) fn is_dropped(&self) -> bool {
        DROPPED_CLASSES.contains(&self.class.as_str())
    }
    pub(super) fn is_furniture_like(&self) -> bool {
        FURNITURE_CATEGORIES.iter().any(|c| self.is_category(c))
            || self.has_prop("SURFACES")
            || self.has_prop("CONTAINERS")
    }
    /// Whether the node can end up in the scene or locate something that does; the
    /// furniture and object stages ignore every other node with all its edges.
    pub(super) fn is_used(&self) -> bool {
        if self.is_dropped() {
            return false;
        }
        if self.is_room() || self.is_character() || self.has_prop("GRABBABLE") {
            return true;
        }
        !self.is_door() && !self.is_structure() && self.is_furniture_like()
    }
    /// Floor-plan centre and size (x, z) of the bounding box, if it has a usable one.
    pub(super) fn plan_box(&self) -> Result<(Vec2, f64, f64), String> {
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
const FURNITURE_CATEGORIES: &[&str] = &["Furniture", "Appliances", "Electronics"];

/// The nodes in input order and their ON/INSIDE edges by node index.
pub(super) struct Graph {
    pub(super) nodes: Vec<Node>,
    /// (from node, relation is INSIDE, to node) in edge order.
    pub(super) on_inside: Vec<(usize, bool, usize)>,
    /// Other relations, only counted for the report.
    other_rel: BTreeMap<String, usize>,
}

/// Parses either graph form and checks every node and edge; the error names the first bad one.
pub(super) fn parse(json: &str) -> Result<Graph, VhError> {
    let top: RawTop = serde_json::from_str(json)?;
    let (raw_nodes, raw_edges) = match (top.nodes, top.edges, top.graph) {
        (Some(n), Some(e), _) => (n, e),
        (None, None, Some(g)) => {
            (g.nodes.ok_or(VhError::MissingList("nodes"))?, g.edges.ok_or(VhError::MissingList("edges"))?)
        }
        (None, _, _) => return Err(VhError::MissingList("nodes")),
        (Some(_), None, _) => return Err(VhError::MissingList("edges")),
    };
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
    Ok(Graph { nodes, on_inside, other_rel })
}

/// Refuses an ON/INSIDE cycle among used nodes and notes one through ignored nodes: a cycle
/// has no consistent placement, and the later stages would each drop some edge of it
/// without saying so. Also notes the nodes dropped as O-WAH drops them.
pub(super) fn check(g: &Graph, skips: &mut Skips) -> Result<(), VhError> {
    let nodes = &g.nodes;
    let mut adj: Vec<Vec<(usize, bool)>> = vec![Vec::new(); nodes.len()];
    for &(f, inside, t) in &g.on_inside {
        adj[f].push((t, inside));
    }
    if let Some(mut c) = find_cycle(&adj, |i| nodes[i].is_used()) {
        // Start from the first node in node order so the message does not depend on DFS order.
        let first = (0..c.len()).min_by_key(|&k| c[k].0).unwrap_or(0);
        c.rotate_left(first);
        let ids = c.iter().map(|&(i, _)| nodes[i].id).collect();
        return Err(VhError::ContainmentCycle { ids, path: cycle_text(nodes, &c) });
    }
    if let Some(c) = find_cycle(&adj, |_| true) {
        skips.note(format!(
            "ON/INSIDE cycles through ignored nodes left as they are (e.g. {})",
            cycle_text(nodes, &c)
        ));
    }
    skips.add(
        nodes.iter().filter(|n| n.is_dropped()).count(),
        "garbagecan/clothespile nodes dropped (as the O-WAH episode loader does)",
    );
    Ok(())
}

impl Graph {
    /// Report lines for the relations other than ON/INSIDE.
    pub(super) fn note_other_relations(&self, skips: &mut Skips) {
        for (rel, n) in &self.other_rel {
            skips.add(*n, format!("{rel} edges ignored"));
        }
    }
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
