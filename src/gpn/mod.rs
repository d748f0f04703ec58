//! The goal proposal network (GPN) q(g | s⁰, sᵗ): training data, the network, K-goal
//! proposals and goal-inference metrics.

pub mod data;
pub mod metrics;
mod model;
mod propose;
#[cfg(not(target_arch = "wasm32"))]
pub mod train;

pub use model::{Dims, Gpn, N_COUNT};
pub use propose::{covers, note_grab, propose, propose_argmax, ProposalModel, Uniform};

/// The weights shipped with nopa (`assets/gpn.safetensors`, GPN trained on the large set).
pub const SHIPPED: &[u8] = include_bytes!("../../assets/gpn.safetensors");
/// GPN-S: the same architecture trained on the 300-episode subset.
pub const SHIPPED_SMALL: &[u8] = include_bytes!("../../assets/gpn-s.safetensors");

/// Loads the shipped GPN (or GPN-S).
pub fn shipped(small: bool) -> Result<Gpn, candle_core::Error> {
    Gpn::load(if small { SHIPPED_SMALL } else { SHIPPED })
}
