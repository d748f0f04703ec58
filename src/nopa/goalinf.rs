//! GoalInf (paper Alg. 2): K particles, each a goal proposal with the main agent's
//! predicted T_prop-step plan and its intermediate states. After each main-agent action
//! the particles whose plan does not contain it are rejected; when none is left or
//! T_prop steps have passed, K new goals are proposed from q(g | s⁰, sᵗ) and each plan
//! is predicted again. All particles weigh the same: the posterior is the surviving
//! fraction (as in the original; no likelihood weighting, no resampling).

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
    /// Reject particles by inverse planning (off: the Ours_-InvPlan ablation, which
    /// reproposes every step).
    pub inverse_planning: bool,
    /// The main agent's model: the built-in planner with the main agent's settings.
    pub main_planner: PlannerConfig,
    /// One particle, the GPN's most probable goal, instead of K samples (HP_GPN).
    pub argmax: bool,
    /// Propose from what the main agent alone changed (`main_view`), not the whole state.
    pub main_view: bool,
}

impl Default for GoalInfConfig {
    fn default() -> Self {
        GoalInfConfig { k: 20, t_prop: 15, inverse_planning: true, main_planner: PlannerConfig::main(), argmax: false, main_view: true }
    }
}

#[derive(Clone, Debug)]
pub struct Particle {
    pub goal: Goal,
    pub plan: Prediction,
    /// The observed action that rejected it, if it was rejected this round.
    pub rejected_by: Option<Action>,
}

impl Particle {
    pub fn alive(&self) -> bool {
        self.rejected_by.is_none()
    }
}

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
}

impl GoalInf {
    pub fn new(cfg: GoalInfConfig, seed: u64) -> Self {
        GoalInf { cfg, particles: Vec::new(), steps_since: 0, grabbed: Vec::new(), rng: Pcg32::seed_from_u64(seed), rounds: 0 }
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
        // Rejected particles stay listed (for the UI) only until the next round.
        let filter = self.cfg.inverse_planning && !self.particles.is_empty() && self.steps_since < self.cfg.t_prop;
        if filter {
            if let Some((a, _)) = main_last {
                for p in self.particles.iter_mut().filter(|p| p.alive()) {
                    let covers = covers(&p.goal, &self.grabbed);
                    let states: Vec<&State> = std::iter::once(before).chain(p.plan.states.iter()).collect();
                    if !covers || !contains(scene, before, &a, &p.plan.actions, &states) {
                        p.rejected_by = Some(a);
                    }
                }
            }
        }
        if !filter || self.alive().next().is_none() {
            self.repropose(model, scene, s0, now, gpn_now);
        } else {
            self.steps_since += 1;
            self.repredict(scene, now);
        }
    }

    fn repropose(&mut self, model: &dyn ProposalModel, scene: &Scene, s0: &State, now: &State, gpn_now: &State) {
        self.steps_since = 0;
        self.rounds += 1;
        let goals = if self.cfg.argmax {
            propose_argmax(model, scene, s0, gpn_now, &self.grabbed, &mut self.rng).into_iter().collect()
        } else {
            propose(model, scene, s0, gpn_now, &self.grabbed, self.cfg.k, &mut self.rng)
        };
        self.particles = goals
            .into_iter()
            .map(|goal| Particle { goal, plan: Prediction::default(), rejected_by: None })
            .collect();
        self.repredict(scene, now);
    }

    /// Predicts every live particle's plan from the current state.
    fn repredict(&mut self, scene: &Scene, now: &State) {
        let cfg = &self.cfg;
        for p in self.particles.iter_mut().filter(|p| p.alive()) {
            let prob = Problem { scene, goal: &p.goal, agent: AgentId::Main, exclude: &[] };
            p.plan = predict(&prob, now, cfg.t_prop, &cfg.main_planner, &mut self.rng);
        }
    }

    /// The posterior: per predicate and count, the fraction of live particles whose goal
    /// has that count (class level); rows with no support are left out.
    pub fn posterior(&self, scene: &Scene) -> Vec<(usize, u8, f64)> {
        let alive: Vec<&Particle> = self.alive().collect();
        if alive.is_empty() {
            return Vec::new();
        }
        let mut tally = vec![[0u32; 9]; N_PRED];
        for p in &alive {
            let c = p.goal.counts(scene);
            for (i, &v) in c.iter().enumerate() {
                if v > 0 {
                    tally[i][(v as usize).min(8)] += 1;
                }
            }
        }
        let n = alive.len() as f64;
        let mut out = Vec::new();
        for (i, row) in tally.iter().enumerate() {
            for (c, &t) in row.iter().enumerate() {
                if t > 0 {
                    out.push((i, c as u8, t as f64 / n));
                }
            }
        }
        out.sort_by(|a, b| b.2.total_cmp(&a.2));
        out
    }
}
