//! GoalInf (paper Alg. 2): K particles, each a goal proposal with the main agent's
//! predicted T_prop-step plan and its intermediate states, predicted again from the
//! current state after every step.
//!
//! Two filters, chosen by ε (`GoalInfConfig::epsilon`):
//! - **ε = 0, hard rejection** (the paper's Alg. 2 and the original code): a particle whose
//!   plan does not contain the main agent's action is rejected; when none is left or
//!   T_prop steps have passed, K new goals are proposed from q(g | s⁰, sᵗ). The live
//!   particles weigh the same.
//! - **ε > 0, soft inverse planning** (resample–move, as SIPS: Zhi-Xuan et al., NeurIPS
//!   2020): the likelihood of an action is 1 when the particle's plan contains it and ε
//!   when it does not. People take second-best choices, pause and change their minds; a
//!   particle that misses one action loses weight instead of dying, and its plan is
//!   predicted again from where the main agent now is. When the effective sample size
//!   falls below K/2 the particles are resampled. Every T_prop steps the belief is
//!   rejuvenated: K fresh GPN proposals, each weighted by its likelihood of the actions
//!   since the last round, take the share `refresh` of the mass, and K particles are
//!   drawn from old and fresh together.
//!
//! The posterior, p(e) and the whole goal come from the weights.

use super::contains::contains;
use crate::gpn::{covers, note_grab, propose, propose_argmax, ProposalModel};
use crate::planner::{predict, PlannerConfig, Prediction, Problem};
use crate::task::{Goal, N_PRED};
use crate::world::{Action, AgentId, GoalClass, Outcome, Scene, State};
use rand::SeedableRng;
use rand_pcg::Pcg32;
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct GoalInfConfig {
    /// K: particles per proposal round.
    pub k: usize,
    /// T_prop: steps between proposal rounds, and the predicted plan length.
    pub t_prop: usize,
    /// Weigh (ε > 0) or reject (ε = 0) particles by inverse planning. Off: every
    /// likelihood is 1 (the Ours_-InvPlan ablation); with ε = 0 nothing then keeps a
    /// particle between steps and the GPN reproposes every step (HP_GPN, Empowerment).
    pub inverse_planning: bool,
    /// The main agent's model: the built-in planner with the main agent's settings.
    pub main_planner: PlannerConfig,
    /// One particle, the GPN's most probable goal, instead of K samples (HP_GPN).
    pub argmax: bool,
    /// Propose from what the main agent alone changed (`main_view`), not the whole state.
    pub main_view: bool,
    /// ε: the likelihood of an action the particle's predicted plan does not contain.
    /// 0 rejects the particle (the paper's hard rejection); above 0, the soft filter.
    pub epsilon: f64,
    /// Soft filter: the share of the belief given to fresh GPN proposals at each
    /// T_prop round (the rest stays with the particles, by their weights).
    pub refresh: f64,
}

impl Default for GoalInfConfig {
    fn default() -> Self {
        GoalInfConfig { k: 20, t_prop: 15, inverse_planning: true, main_planner: PlannerConfig::main(), argmax: false, main_view: true, epsilon: 0.0, refresh: 0.5 }
    }
}

#[derive(Clone, Debug)]
pub struct Particle {
    pub goal: Goal,
    pub plan: Prediction,
    /// The observed action that rejected it, if it was rejected this round (ε = 0).
    pub rejected_by: Option<Action>,
    /// Its share of the belief: the live particles' weights sum to 1; 0 once rejected.
    pub weight: f64,
}

impl Particle {
    pub fn alive(&self) -> bool {
        self.weight > 0.0
    }
}

/// What a proposal round reads: the GPN, the scene, s⁰, sᵗ and the GPN's view of sᵗ.
struct Proposing<'a> {
    model: &'a dyn ProposalModel,
    scene: &'a Scene,
    s0: &'a State,
    now: &'a State,
    gpn_now: &'a State,
}

/// The soft filter resamples when the effective sample size falls below this share of
/// the particles (SIPS' default).
const RESAMPLE_ESS: f64 = 0.5;

#[derive(Clone)]
pub struct GoalInf {
    pub cfg: GoalInfConfig,
    pub particles: Vec<Particle>,
    steps_since: usize,
    /// Goal classes the main agent has grabbed: every proposal must contain them.
    pub grabbed: Vec<GoalClass>,
    rng: Pcg32,
    /// Proposal rounds so far.
    pub rounds: u32,
    /// Soft filter: the state at the start of this round and every main-agent action
    /// since, with the state it was taken in (what fresh proposals are weighted by).
    window: Option<(State, Vec<(State, Action)>)>,
}

impl GoalInf {
    pub fn new(cfg: GoalInfConfig, seed: u64) -> Self {
        GoalInf { cfg, particles: Vec::new(), steps_since: 0, grabbed: Vec::new(), rng: Pcg32::seed_from_u64(seed), rounds: 0, window: None }
    }

    pub fn alive(&self) -> impl Iterator<Item = &Particle> {
        self.particles.iter().filter(|p| p.alive())
    }

    /// Updates the belief after the main agent's last action (`before` is the state it
    /// acted in, `now` the state after the step).
    pub fn observe(
        &mut self,
        model: &dyn ProposalModel,
        scene: &Scene,
        s0: &State,
        before: &State,
        now: &State,
        main_last: Option<(Action, Outcome)>,
    ) {
        self.observe_view(model, scene, s0, before, now, now, main_last)
    }

    /// As [`observe`](Self::observe), with the GPN's proposals made from `gpn_now` instead
    /// of `now` (the state without the helper's own moves: the GPN was trained on the main
    /// agent alone, and a helper reading its own moves as evidence confirms itself).
    #[allow(clippy::too_many_arguments)]
    pub fn observe_view(
        &mut self,
        model: &dyn ProposalModel,
        scene: &Scene,
        s0: &State,
        before: &State,
        now: &State,
        gpn_now: &State,
        main_last: Option<(Action, Outcome)>,
    ) {
        note_grab(&mut self.grabbed, scene, main_last);
        let at = Proposing { model, scene, s0, now, gpn_now };
        if self.cfg.epsilon > 0.0 {
            return self.observe_soft(&at, before, main_last.map(|m| m.0));
        }
        // Rejected particles stay listed (for the UI) only until the next round.
        let filter = self.cfg.inverse_planning && !self.particles.is_empty() && self.steps_since < self.cfg.t_prop;
        if filter {
            if let Some((a, _)) = main_last {
                for p in self.particles.iter_mut().filter(|p| p.alive()) {
                    let covers = covers(&p.goal, &self.grabbed);
                    let states: Vec<&State> = std::iter::once(before).chain(p.plan.states.iter()).collect();
                    if !covers || !contains(scene, before, &a, &p.plan.actions, &states) {
                        p.rejected_by = Some(a);
                        p.weight = 0.0;
                    }
                }
                // The live ones weigh the same (exactly, so edge shares add up as counts).
                let n = self.alive().count();
                self.particles.iter_mut().filter(|p| p.alive()).for_each(|p| p.weight = 1.0 / n as f64);
            }
        }
        if !filter || self.alive().next().is_none() {
            self.repropose(&at);
        } else {
            self.steps_since += 1;
            self.repredict(scene, now);
        }
    }

    fn repropose(&mut self, at: &Proposing<'_>) {
        let Proposing { model, scene, s0, now, gpn_now } = *at;
        self.steps_since = 0;
        self.rounds += 1;
        let goals = if self.cfg.argmax {
            propose_argmax(model, scene, s0, gpn_now, &self.grabbed, &mut self.rng).into_iter().collect()
        } else {
            propose(model, scene, s0, gpn_now, &self.grabbed, self.cfg.k, &mut self.rng)
        };
        let w = 1.0 / goals.len().max(1) as f64;
        self.particles = goals
            .into_iter()
            .map(|goal| Particle { goal, plan: Prediction::default(), rejected_by: None, weight: w })
            .collect();
        self.window = Some((now.clone(), Vec::new()));
        self.repredict(scene, now);
    }

    /// The soft filter's step (see the module's docs).
    fn observe_soft(&mut self, at: &Proposing<'_>, before: &State, main_last: Option<Action>) {
        let (scene, now) = (at.scene, at.now);
        if self.particles.is_empty() {
            return self.repropose(at);
        }
        if let Some(a) = main_last {
            for i in 0..self.particles.len() {
                let p = &self.particles[i];
                let l = self.likelihood(scene, before, &a, &p.goal, &p.plan);
                self.particles[i].weight *= l;
            }
            normalise(&mut self.particles);
            if let Some((_, acts)) = self.window.as_mut() {
                acts.push((before.clone(), a));
            }
        }
        self.steps_since += 1;
        if self.steps_since >= self.cfg.t_prop {
            self.rejuvenate(at);
        } else if ess(&self.particles) < RESAMPLE_ESS * self.particles.len() as f64 {
            let pool = std::mem::take(&mut self.particles);
            self.particles = resample(pool, self.cfg.k, &mut self.rng);
        }
        self.repredict(scene, now);
    }

    /// The likelihood of the main agent's action `a`, taken in `before`, under a goal and
    /// the plan predicted for it there: 1 when the plan contains it (and the goal names
    /// every class grabbed so far), ε otherwise; 1 for any action without inverse
    /// planning (the Ours_-InvPlan ablation: the same filter, every likelihood equal).
    fn likelihood(&self, scene: &Scene, before: &State, a: &Action, goal: &Goal, plan: &Prediction) -> f64 {
        if !self.cfg.inverse_planning {
            return 1.0;
        }
        let states: Vec<&State> = std::iter::once(before).chain(plan.states.iter()).collect();
        if covers(goal, &self.grabbed) && contains(scene, before, a, &plan.actions, &states) {
            1.0
        } else {
            self.cfg.epsilon
        }
    }

    /// A proposal round of the soft filter: K fresh GPN goals, each weighted by its
    /// likelihood of the round's actions under the plan predicted for it at the round's
    /// start, share `refresh` of the mass against the particles' 1 − `refresh`; K
    /// particles are drawn from both.
    fn rejuvenate(&mut self, at: &Proposing<'_>) {
        let Proposing { model, scene, s0, now, gpn_now } = *at;
        self.steps_since = 0;
        self.rounds += 1;
        let (start, acts) = self.window.take().unwrap_or_else(|| (now.clone(), Vec::new()));
        let goals = propose(model, scene, s0, gpn_now, &self.grabbed, self.cfg.k, &mut self.rng);
        let mut fresh: Vec<Particle> = Vec::with_capacity(goals.len());
        for goal in goals {
            let prob = Problem { scene, goal: &goal, agent: AgentId::Main, exclude: &[] };
            let plan = predict(&prob, &start, self.cfg.t_prop.max(acts.len()), &self.cfg.main_planner, &mut self.rng);
            let weight = acts.iter().map(|(b, a)| self.likelihood(scene, b, a, &goal, &plan)).product();
            fresh.push(Particle { goal, plan: Prediction::default(), rejected_by: None, weight });
        }
        let share = if fresh.is_empty() { 0.0 } else { self.cfg.refresh.clamp(0.0, 1.0) };
        normalise(&mut fresh);
        let mut pool = std::mem::take(&mut self.particles);
        pool.iter_mut().for_each(|p| p.weight *= 1.0 - share);
        pool.extend(fresh.into_iter().map(|mut p| {
            p.weight *= share;
            p
        }));
        self.particles = resample(pool, self.cfg.k, &mut self.rng);
        self.window = Some((now.clone(), Vec::new()));
    }

    /// Predicts every live particle's plan from the current state.
    fn repredict(&mut self, scene: &Scene, now: &State) {
        let cfg = &self.cfg;
        for p in self.particles.iter_mut().filter(|p| p.alive()) {
            let prob = Problem { scene, goal: &p.goal, agent: AgentId::Main, exclude: &[] };
            p.plan = predict(&prob, now, cfg.t_prop, &cfg.main_planner, &mut self.rng);
        }
    }

    /// The posterior: per predicate and count, the weight of the live particles whose
    /// goal has that count (class level); rows with no support are left out.
    pub fn posterior(&self, scene: &Scene) -> Vec<(usize, u8, f64)> {
        let mut tally = vec![[0f64; 9]; N_PRED];
        for p in self.alive() {
            let c = p.goal.counts(scene);
            for (i, &v) in c.iter().enumerate() {
                if v > 0 {
                    tally[i][(v as usize).min(8)] += p.weight;
                }
            }
        }
        let mut out = Vec::new();
        for (i, row) in tally.iter().enumerate() {
            for (c, &t) in row.iter().enumerate() {
                if t > 0.0 {
                    out.push((i, c as u8, t));
                }
            }
        }
        out.sort_by(|a, b| b.2.total_cmp(&a.2));
        out
    }
}

/// Scales the weights to sum to 1 (all equal if they sum to 0).
fn normalise(ps: &mut [Particle]) {
    let total: f64 = ps.iter().map(|p| p.weight).sum();
    let n = ps.len() as f64;
    for p in ps.iter_mut() {
        p.weight = if total > 0.0 { p.weight / total } else { 1.0 / n };
    }
}

/// The effective sample size 1 / Σ w² of normalised weights.
fn ess(ps: &[Particle]) -> f64 {
    let s: f64 = ps.iter().map(|p| p.weight * p.weight).sum();
    if s > 0.0 {
        1.0 / s
    } else {
        0.0
    }
}

/// Systematic resampling: `k` particles drawn from `pool` in proportion to its (summing
/// to 1) weights, each then weighing 1/k.
fn resample(pool: Vec<Particle>, k: usize, rng: &mut Pcg32) -> Vec<Particle> {
    use rand::RngExt;
    let total: f64 = pool.iter().map(|p| p.weight).sum();
    if pool.is_empty() || k == 0 || total <= 0.0 {
        return pool;
    }
    let step = total / k as f64;
    let mut u = rng.random::<f64>() * step;
    let (mut out, mut acc, mut i) = (Vec::with_capacity(k), pool[0].weight, 0);
    while out.len() < k {
        while acc <= u && i + 1 < pool.len() {
            i += 1;
            acc += pool[i].weight;
        }
        out.push(Particle { weight: 1.0 / k as f64, ..pool[i].clone() });
        u += step;
    }
    out
}
