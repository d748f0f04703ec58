//! Hierarchical MCTS over subgoals (docs/original.md §4.3): UCT with unvisited children first,
//! random rollouts of up to 5 subgoal steps (discount 0.95), undiscounted backup of
//! reward gains minus costs, and the plan read off the most-visited path. Ties are
//! broken by the caller's seeded RNG.

use super::config::PlannerConfig;
use super::sim::sim;
use super::subgoal::{script, subgoals, Subgoal};
use crate::task::Goal;
use crate::world::{Action, AgentId, ObjId, Scene, State};
use rand::{Rng, RngExt};

/// A plan: primitive actions with the subgoal each one serves.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    pub actions: Vec<Action>,
    pub subgoals: Vec<Subgoal>,
}

struct Node {
    sg: Option<Subgoal>,
    /// State after this node's script (computed on first visit).
    state: Option<State>,
    /// Reward gain minus cost of the script.
    delta: f64,
    script: Vec<Action>,
    children: Vec<usize>,
    expanded: bool,
    visits: u32,
    value: f64,
    depth: u32,
}

impl Node {
    fn new(sg: Option<Subgoal>, state: Option<State>, depth: u32) -> Node {
        Node { sg, state, delta: 0.0, script: Vec::new(), children: Vec::new(), expanded: false, visits: 0, value: 0.0, depth }
    }
}

/// One planning problem: who plans, towards what, from where.
pub struct Problem<'a> {
    pub scene: &'a Scene,
    pub goal: &'a Goal,
    pub agent: AgentId,
    /// Objects left alone (e.g. the one the other agent is heading for).
    pub exclude: &'a [ObjId],
}

struct Search<'a, 'b, R: Rng> {
    p: &'b Problem<'a>,
    cfg: &'b PlannerConfig,
    rng: &'b mut R,
    nodes: Vec<Node>,
    sgbuf: Vec<Subgoal>,
    actbuf: Vec<Action>,
}

/// Runs `cfg.simulations` MCTS simulations from `root` and returns the most-visited
/// plan, at most `cfg.plan_length` actions long.
pub fn plan(p: &Problem<'_>, root: &State, cfg: &PlannerConfig, rng: &mut impl Rng) -> Plan {
    let mut s = Search { p, cfg, rng, nodes: Vec::with_capacity(256), sgbuf: Vec::new(), actbuf: Vec::new() };
    s.nodes.push(Node::new(None, Some(root.clone()), 0));
    for _ in 0..cfg.simulations {
        s.simulate();
    }
    s.best_plan()
}

impl<R: Rng> Search<'_, '_, R> {
    fn reward(&self, st: &State) -> f64 {
        self.p.goal.progress(self.p.scene, st) as f64
    }

    /// Applies a subgoal's script to `st`; returns (reward gain − cost, script) or None
    /// if the script cannot run.
    fn run_subgoal(&mut self, st: &mut State, sg: &Subgoal) -> Option<f64> {
        let before = self.reward(st);
        script(self.p.scene, st, self.p.agent, sg, &mut self.actbuf);
        if self.actbuf.is_empty() {
            return None;
        }
        let mut cost = 0.0;
        for a in &self.actbuf {
            cost += sim(self.p.scene, st, self.p.agent, a, self.cfg).ok()?;
        }
        Some(self.reward(st) - before - cost)
    }

    fn expand(&mut self, n: usize) {
        self.nodes[n].expanded = true;
        if self.nodes[n].depth >= self.cfg.horizon {
            return;
        }
        let Some(st) = self.nodes[n].state.as_ref() else { return };
        subgoals(self.p.scene, st, self.p.goal, self.p.agent, self.p.exclude, &mut self.sgbuf);
        let depth = self.nodes[n].depth + 1;
        let kids: Vec<Subgoal> = std::mem::take(&mut self.sgbuf);
        for sg in &kids {
            let id = self.nodes.len();
            self.nodes.push(Node::new(Some(*sg), None, depth));
            self.nodes[n].children.push(id);
        }
        self.sgbuf = kids;
    }

    /// Computes a child's state on its first visit; false if its script fails.
    fn materialise(&mut self, parent: usize, c: usize) -> bool {
        if self.nodes[c].state.is_some() {
            return true;
        }
        let Some(sg) = self.nodes[c].sg else { return false };
        let Some(mut st) = self.nodes[parent].state.clone() else { return false };
        match self.run_subgoal(&mut st, &sg) {
            Some(d) => {
                self.nodes[c].delta = d;
                self.nodes[c].script = self.actbuf.clone();
                self.nodes[c].state = Some(st);
                true
            }
            None => false,
        }
    }

    fn select(&mut self, n: usize) -> Option<usize> {
        let node = &self.nodes[n];
        let k = node.children.len() as f64;
        let big_n = node.visits as f64;
        let explore = (libm::log((1.0 + big_n + self.cfg.c_base) / self.cfg.c_base) + self.cfg.c_init) * big_n.sqrt() / k;
        let mut best = f64::NEG_INFINITY;
        let mut ties: Vec<usize> = Vec::new();
        for &c in &node.children {
            let ch = &self.nodes[c];
            let score = if ch.visits == 0 { 1e6 } else { ch.value / ch.visits as f64 + explore / (1.0 + ch.visits as f64) };
            if score > best + 1e-12 {
                best = score;
                ties.clear();
                ties.push(c);
            } else if (score - best).abs() <= 1e-12 {
                ties.push(c);
            }
        }
        if ties.is_empty() {
            None
        } else {
            Some(ties[self.rng.random_range(0..ties.len())])
        }
    }

    fn simulate(&mut self) {
        let mut path = vec![0usize];
        let mut cur = 0usize;
        loop {
            if !self.nodes[cur].expanded {
                self.expand(cur);
                break;
            }
            let Some(c) = self.select(cur) else { break };
            if !self.materialise(cur, c) {
                // A subgoal whose script cannot run is a dead end: drop it.
                self.nodes[cur].children.retain(|&x| x != c);
                continue;
            }
            let fresh = self.nodes[c].visits == 0;
            path.push(c);
            cur = c;
            if fresh {
                self.expand(c);
                break;
            }
        }
        let mut g = self.rollout(cur);
        for &n in path.iter().rev() {
            let node = &mut self.nodes[n];
            if n != 0 {
                g += node.delta;
            }
            node.value += g;
            node.visits += 1;
        }
    }

    /// Random subgoal steps from a node's state; keeps the previous subgoal while valid.
    fn rollout(&mut self, n: usize) -> f64 {
        let Some(mut st) = self.nodes[n].state.clone() else { return 0.0 };
        let mut prev: Option<Subgoal> = self.nodes[n].sg;
        let mut value = 0.0;
        let mut disc = 1.0;
        for _ in 0..self.cfg.rollout_depth {
            subgoals(self.p.scene, &st, self.p.goal, self.p.agent, self.p.exclude, &mut self.sgbuf);
            if self.sgbuf.is_empty() {
                break;
            }
            let sg = match prev {
                Some(p) if self.sgbuf.contains(&p) => p,
                _ => self.sgbuf[self.rng.random_range(0..self.sgbuf.len())],
            };
            let Some(d) = self.run_subgoal(&mut st, &sg) else { break };
            value += disc * d;
            disc *= self.cfg.discount;
            prev = Some(sg);
        }
        value
    }

    fn best_plan(&mut self) -> Plan {
        let mut out = Plan::default();
        let mut cur = 0usize;
        while out.actions.len() < self.cfg.plan_length {
            let visited: Vec<usize> =
                self.nodes[cur].children.iter().copied().filter(|&c| self.nodes[c].visits > 0 && self.nodes[c].state.is_some()).collect();
            let Some(most) = visited.iter().map(|&c| self.nodes[c].visits).max() else { break };
            let ties: Vec<usize> = visited.into_iter().filter(|&c| self.nodes[c].visits == most).collect();
            let c = ties[self.rng.random_range(0..ties.len())];
            let sg = self.nodes[c].sg;
            for a in &self.nodes[c].script {
                if out.actions.len() >= self.cfg.plan_length {
                    break;
                }
                out.actions.push(*a);
                if let Some(sg) = sg {
                    out.subgoals.push(sg);
                }
            }
            cur = c;
        }
        out
    }
}
