//! The episode runner: the main planner agent alone or with a helper, 250-step limit,
//! two warm-up steps in which only the main agent acts (as in the original NOPA loop),
//! the joint trajectory recorded as serde data.

use crate::agents::{make_helper_with, HelperKind, Idle, Observation, OracleGoal, PlannerAgent, Policy};
use crate::task::Episode;
use crate::world::{step_mut, Action, AgentId, Outcome};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};

pub const MAX_STEPS: u32 = 250;
/// Steps at the start in which the helper does nothing.
pub const WARMUP: u32 = 2;
/// The main agent repeating the same grab/put this many times ends the episode.
pub const STUCK_REPEATS: u32 = 10;

/// One played step: the joint action and what came of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// The step number after this step.
    pub step: u32,
    pub actions: [Action; 2],
    pub outcomes: [Outcome; 2],
    /// State hash after the step.
    pub hash: String,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trajectory {
    pub helper: HelperKind,
    pub seed: u64,
    pub success: bool,
    /// Steps until the goal held (MAX_STEPS on failure).
    pub length: u32,
    /// Main-agent planner calls.
    pub main_planner_calls: u32,
    /// Helper actions other than waiting, after the warm-up.
    #[serde(default)]
    pub helper_actions: u32,
    /// Objects away from their initial place at the end that serve no goal predicate
    /// (the paper's "unnecessary state changes").
    #[serde(default)]
    pub unnecessary: u32,
    /// Helper grabs of an object that was already in a goal place.
    #[serde(default)]
    pub undone: u32,
    /// (step, mean F1 of the helper's live particles against the true goal), for
    /// helpers with a belief (paper Fig. 4b).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub f1: Vec<(u32, f64)>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepRecord>,
}

fn sub_seed(seed: u64, k: u64) -> u64 {
    crate::world::state::mix64(seed.wrapping_add(k.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
}

/// How episodes are played.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// The helper's walking speed in metres per step (the main agent keeps the
    /// episode's, 1 m). The original's helper walked faster (`:3:`, spec §2.3).
    pub helper_speed: f64,
    /// Record every step (actions, outcomes, hashes).
    pub record: bool,
    /// Overrides of the NOPA-family helpers' settings.
    #[serde(default)]
    pub options: crate::agents::HelperOptions,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig { helper_speed: 1.0, record: false, options: Default::default() }
    }
}

/// Plays one episode with the main planner agent and `helper` (None = main alone).
pub fn run_episode(ep: &Episode, helper: HelperKind, seed: u64, cfg: &RunConfig) -> Trajectory {
    let record = cfg.record;
    let faster;
    let ep = if ep.scene.agents[1].speed != cfg.helper_speed {
        match ep.clone().with_speed(AgentId::Helper, cfg.helper_speed) {
            Ok(e) => {
                faster = e;
                &faster
            }
            Err(_) => ep,
        }
    } else {
        ep
    };
    let scene = &ep.scene;
    let mut state = ep.init.clone();
    state.rng = rand_pcg::Pcg32::seed_from_u64(sub_seed(seed, 0));
    let mut main = PlannerAgent::main(ep.goal.clone(), sub_seed(seed, 1));
    let mut help: Box<dyn Policy> = match helper {
        HelperKind::None => Box::new(Idle),
        k => make_helper_with(k, &cfg.options, scene, &ep.init, &OracleGoal(ep.goal.clone()), sub_seed(seed, 2)),
    };
    let mut last: [Option<(Action, Outcome)>; 2] = [None, None];
    let mut steps = Vec::new();
    let mut repeats = 0;
    let (mut helper_actions, mut undone) = (0, 0);
    let mut f1 = Vec::new();
    let goal_counts = ep.goal.counts(scene);
    let mut success = ep.goal.is_satisfied(scene, &state);
    while !success && state.step < MAX_STEPS {
        let obs = |me: AgentId| Observation {
            scene,
            state: &state,
            me,
            own_last: last[me.index()],
            other_last: last[me.other().index()],
        };
        let a_main = main.act(&obs(AgentId::Main));
        let a_help = if state.step < WARMUP { Action::Noop } else { help.act(&obs(AgentId::Helper)) };
        if let Some(b) = (state.step >= WARMUP).then(|| help.belief(scene)).flatten() {
            let live: Vec<crate::task::Counts> = b.particles.iter().filter(|p| p.alive).map(|p| p.goal.counts(scene)).collect();
            f1.push((state.step, crate::gpn::metrics::mean_prf(&live, &goal_counts).f1));
        }
        let actions = [a_main, a_help];
        if a_help != Action::Noop {
            helper_actions += 1;
        }
        if let Action::Grab { obj } = a_help {
            undone += in_goal_place(ep, &state, obj) as u32;
        }
        let outcomes = step_mut(scene, &mut state, actions);
        let same = matches!(a_main, Action::Grab { .. } | Action::Putback { .. } | Action::Putin { .. })
            && last[0].map(|l| l.0) == Some(a_main);
        repeats = if same { repeats + 1 } else { 0 };
        last = [Some((a_main, outcomes[0])), Some((a_help, outcomes[1]))];
        if record {
            steps.push(StepRecord { step: state.step, actions, outcomes, hash: state.hash_hex() });
        }
        success = ep.goal.is_satisfied(scene, &state);
        if repeats + 1 >= STUCK_REPEATS {
            break;
        }
    }
    Trajectory {
        helper,
        seed,
        success,
        length: if success { state.step } else { MAX_STEPS },
        main_planner_calls: main.calls,
        helper_actions,
        unnecessary: unnecessary_changes(ep, &state),
        undone,
        f1,
        steps,
    }
}

/// `o` is where some goal predicate wants an object of its class.
fn in_goal_place(ep: &Episode, s: &crate::world::State, o: crate::world::ObjId) -> bool {
    ep.goal.wants_where_it_is(&ep.scene, s, o)
}

/// Objects moved from their initial place that are not in a goal place (held ones count).
pub fn unnecessary_changes(ep: &Episode, s: &crate::world::State) -> u32 {
    ep.scene
        .object_ids()
        .filter(|&o| s.objects[o.index()] != ep.init.objects[o.index()] && !in_goal_place(ep, s, o))
        .count() as u32
}

/// The final state hash of a recorded trajectory.
pub fn trajectory_hash(t: &Trajectory) -> String {
    let joined: String = t.steps.iter().map(|s| s.hash.as_str()).collect::<Vec<_>>().join(",");
    format!("{:016x}", crate::world::state::fnv1a(joined.as_bytes()))
}
