//! Builds a helper from its kind and options, handing it only what the paper lets it see.

use super::options::HelperOptions;
use super::registry::HelperKind;
use super::tuning::settings;
use super::{baselines, nopa_helper, random_goal, Idle, OracleGoal, PlannerAgent, Policy};
use crate::gpn::ProposalModel;
use crate::world::{Scene, State};
use std::sync::Arc;

/// Why a helper could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("{0}")]
    Options(String),
    /// The GPN weights compiled into the binary do not load: a corrupt build.
    #[error("{helper}: the shipped GPN{small} weights do not load: {why}")]
    Weights { helper: &'static str, small: &'static str, why: String },
}

fn load_gpn(kind: HelperKind, small: bool) -> Result<Arc<dyn ProposalModel + Send + Sync>, BuildError> {
    crate::gpn::shipped(small).map(|m| Arc::new(m) as Arc<dyn ProposalModel + Send + Sync>).map_err(|e| BuildError::Weights {
        helper: kind.key(),
        small: if small { "-S" } else { "" },
        why: e.to_string(),
    })
}

/// Builds a helper. Only `HpGt` reads the oracle goal; the others get the scene and
/// the initial state, which is all the paper allows. Options `kind` does not take are
/// an error, as are shipped weights that do not load.
pub fn make_helper_with(
    kind: HelperKind,
    opts: &HelperOptions,
    scene: &Scene,
    init: &State,
    oracle: &OracleGoal,
    seed: u64,
) -> Result<Box<dyn Policy>, BuildError> {
    opts.validate().map_err(BuildError::Options)?;
    opts.check_for(kind).map_err(BuildError::Options)?;
    Ok(match kind {
        HelperKind::None => Box::new(Idle),
        HelperKind::HpGt => Box::new(PlannerAgent::helper(oracle.0.clone(), seed)),
        HelperKind::HpRg => Box::new(PlannerAgent::helper(random_goal(scene, init, seed), seed)),
        HelperKind::Empowerment => Box::new(baselines::Empowerment::new(init, seed)),
        HelperKind::AfGpn => {
            let s = settings(kind, opts);
            Box::new(baselines::AfGpn::with_config(load_gpn(kind, false)?, init, s.goalinf, seed))
        }
        k => {
            let s = settings(k, opts);
            let model: Arc<dyn ProposalModel + Send + Sync> = if s.uniform {
                Arc::new(crate::gpn::Uniform)
            } else {
                load_gpn(k, matches!(k, HelperKind::NopaGpns | HelperKind::HpGpnGpns))?
            };
            Box::new(nopa_helper::NopaHelper::new(model, init, s.goalinf, s.help, seed))
        }
    })
}
