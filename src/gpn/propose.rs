//! Goal proposals: K goals drawn from q(g | s⁰, sᵗ), an independent categorical per
//! predicate (docs/original.md §5), mapped to container instances from what the helper may see —
//! the state — never from the true goal (the original leaked the true container id).
//! Proposals lacking a class the main agent has already grabbed are dropped.
//!
//! The signature is the guard: `propose` takes the scene, the two states and the
//! grabbed classes; no episode and no goal reach it.

use super::data::increase;
use super::model::N_COUNT;
use crate::task::{counts, pred_pair, Counts, Goal, GoalPred, Rel, N_PRED};
use crate::world::{Action, ContainerClass, Effect, FurnId, GoalClass, Outcome, Scene, State};
use rand::{Rng, RngExt};

/// A distribution over final count increases, per predicate.
pub trait ProposalModel {
    fn name(&self) -> &'static str;
    /// `probs[i][c]`: probability that predicate `i` ends `c` above its start.
    fn probs(&self, delta: &Counts) -> Vec<[f32; N_COUNT]>;
}

impl ProposalModel for super::model::Gpn {
    fn name(&self) -> &'static str {
        "gpn"
    }
    fn probs(&self, delta: &Counts) -> Vec<[f32; N_COUNT]> {
        // `Gpn::load` ran this forward pass on the same shapes, so it cannot fail here; if it
        // ever did, stopping beats proposing from a silent uniform stand-in.
        super::model::Gpn::probs(self, delta).expect("the GPN's forward pass was checked when its weights were loaded")
    }
}

/// The per-predicate maximum counts seen in data (`UniformModel.max_vec`, docs/original.md §3.3).
pub fn max_vec() -> Counts {
    use ContainerClass as C;
    use GoalClass as G;
    let mut m = [0u8; N_PRED];
    let table: [(G, [(C, u8); 5]); 11] = [
        (G::Apple, [(C::Coffeetable, 2), (C::Fridge, 5), (C::Kitchentable, 3), (C::Stove, 2), (C::Dishwasher, 0)]),
        (G::Chips, [(C::Coffeetable, 1), (C::Fridge, 0), (C::Kitchentable, 0), (C::Stove, 0), (C::Dishwasher, 0)]),
        (G::Condimentbottle, [(C::Coffeetable, 1), (C::Fridge, 0), (C::Kitchentable, 0), (C::Stove, 0), (C::Dishwasher, 0)]),
        (G::Cupcake, [(C::Coffeetable, 2), (C::Fridge, 7), (C::Kitchentable, 2), (C::Stove, 2), (C::Dishwasher, 0)]),
        (G::Cutleryfork, [(C::Coffeetable, 3), (C::Dishwasher, 7), (C::Kitchentable, 3), (C::Fridge, 0), (C::Stove, 0)]),
        (G::Plate, [(C::Coffeetable, 3), (C::Dishwasher, 7), (C::Kitchentable, 3), (C::Fridge, 0), (C::Stove, 0)]),
        (G::Pudding, [(C::Coffeetable, 2), (C::Fridge, 6), (C::Kitchentable, 3), (C::Stove, 2), (C::Dishwasher, 0)]),
        (G::Remotecontrol, [(C::Coffeetable, 1), (C::Fridge, 0), (C::Kitchentable, 0), (C::Stove, 0), (C::Dishwasher, 0)]),
        (G::Salmon, [(C::Coffeetable, 2), (C::Fridge, 7), (C::Kitchentable, 3), (C::Stove, 2), (C::Dishwasher, 0)]),
        (G::Waterglass, [(C::Coffeetable, 2), (C::Dishwasher, 6), (C::Kitchentable, 3), (C::Fridge, 0), (C::Stove, 0)]),
        (G::Wineglass, [(C::Coffeetable, 3), (C::Dishwasher, 6), (C::Kitchentable, 3), (C::Fridge, 0), (C::Stove, 0)]),
    ];
    for (g, row) in table {
        for (c, v) in row {
            m[crate::task::pred_index(g, c)] = v;
        }
    }
    m
}

/// Uniform proposals (Ours_RG's q): each predicate uniform on 0..=max_vec.
pub struct Uniform;

impl ProposalModel for Uniform {
    fn name(&self) -> &'static str {
        "uniform"
    }
    fn probs(&self, _: &Counts) -> Vec<[f32; N_COUNT]> {
        max_vec()
            .iter()
            .map(|&m| {
                let mut p = [0f32; N_COUNT];
                for x in p.iter_mut().take(m as usize + 1) {
                    *x = 1.0 / (m as f32 + 1.0);
                }
                p
            })
            .collect()
    }
}

/// Draws one count vector: an independent categorical per object-container predicate
/// (character predicates are never goals).
pub fn sample_counts(probs: &[[f32; N_COUNT]], rng: &mut impl Rng) -> Counts {
    let mut c = [0u8; N_PRED];
    for (i, p) in probs.iter().enumerate() {
        let Some((_, cont)) = pred_pair(i) else { continue };
        if cont == ContainerClass::Character {
            continue;
        }
        let total: f32 = p.iter().sum();
        let mut u = rng.random::<f32>() * total;
        for (k, &pk) in p.iter().enumerate() {
            if u < pk || k == N_COUNT - 1 {
                c[i] = k as u8;
                break;
            }
            u -= pk;
        }
    }
    c
}

/// The argmax count vector (HP_GPN's goal).
pub fn argmax_counts(probs: &[[f32; N_COUNT]]) -> Counts {
    let mut c = [0u8; N_PRED];
    for (i, p) in probs.iter().enumerate() {
        if pred_pair(i).is_some_and(|(_, k)| k != ContainerClass::Character) {
            let mut best = 0;
            for k in 1..N_COUNT {
                if p[k] > p[best] {
                    best = k;
                }
            }
            c[i] = best as u8;
        }
    }
    c
}

/// Instance goal from class counts. The container instance of each class is the one
/// that gained objects of that predicate since s⁰ (the main agent's visible progress),
/// else one drawn at random; classes the apartment lacks are dropped.
pub fn to_goal(scene: &Scene, s0: &State, st: &State, c: &Counts, rng: &mut impl Rng) -> Goal {
    let apt = &scene.apartment;
    let mut preds = Vec::new();
    for (i, &n) in c.iter().enumerate() {
        let Some((obj, cont)) = pred_pair(i) else { continue };
        if n == 0 || cont == ContainerClass::Character {
            continue;
        }
        let insts = apt.furniture_of(cont);
        if insts.is_empty() {
            continue;
        }
        let rel = Rel::for_container(cont);
        let gained = |f: FurnId| {
            let count = |s: &State| scene.object_ids().filter(|&o| scene.goal_class(o) == Some(obj) && rel.holds(s.objects[o.index()], f)).count();
            count(st) > count(s0)
        };
        let container = insts.iter().copied().find(|&f| gained(f)).unwrap_or_else(|| insts[rng.random_range(0..insts.len())]);
        preds.push(GoalPred { rel, obj, container, count: n });
    }
    Goal { preds }
}

/// Notes the class of what the main agent just grabbed (its last action and outcome):
/// proposals must then cover it (`covers`). Each class once, in the order first grabbed.
pub fn note_grab(grabbed: &mut Vec<GoalClass>, scene: &Scene, main_last: Option<(Action, Outcome)>) {
    if let Some((Action::Grab { obj }, Ok(Effect::Grabbed))) = main_last {
        if let Some(g) = scene.goal_class(obj) {
            if !grabbed.contains(&g) {
                grabbed.push(g);
            }
        }
    }
}

/// Whether the goal mentions every class in `grabbed`.
pub fn covers(goal: &Goal, grabbed: &[GoalClass]) -> bool {
    grabbed.iter().all(|g| goal.preds.iter().any(|p| p.obj == *g))
}

/// K proposals from `model` given s⁰ and sᵗ; those missing a grabbed class are dropped,
/// so fewer than K may come back.
pub fn propose(
    model: &dyn ProposalModel,
    scene: &Scene,
    s0: &State,
    st: &State,
    grabbed: &[GoalClass],
    k: usize,
    rng: &mut impl Rng,
) -> Vec<Goal> {
    let delta = increase(&counts(scene, st), &counts(scene, s0));
    let probs = model.probs(&delta);
    (0..k)
        .map(|_| to_goal(scene, s0, st, &sample_counts(&probs, rng), rng))
        .filter(|g| !g.preds.is_empty() && covers(g, grabbed))
        .collect()
}

/// The most probable goal under `model` (HP_GPN's, paper §V): the argmax count of every
/// predicate. `None` if it is empty or misses a grabbed class.
pub fn propose_argmax(
    model: &dyn ProposalModel,
    scene: &Scene,
    s0: &State,
    st: &State,
    grabbed: &[GoalClass],
    rng: &mut impl Rng,
) -> Option<Goal> {
    let delta = increase(&counts(scene, st), &counts(scene, s0));
    let g = to_goal(scene, s0, st, &argmax_counts(&model.probs(&delta)), rng);
    (!g.preds.is_empty() && covers(&g, grabbed)).then_some(g)
}
