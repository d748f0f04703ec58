//! The goal proposal network (GPN) q(g | s⁰, sᵗ): training data, the network, K-goal
//! proposals and goal-inference metrics.

pub mod data;
pub mod metrics;
mod model;
mod propose;
#[cfg(not(target_arch = "wasm32"))]
pub mod train;

pub use model::{softmax_rows, tensors, Dims, Gpn, N_COUNT};
pub use propose::{covers, note_grab, propose, propose_argmax, ProposalModel, Uniform};

pub mod packed;

const RAW: &[u8] = include_bytes!("../../assets/gpn.safetensors");
const RAW_SMALL: &[u8] = include_bytes!("../../assets/gpn-s.safetensors");
/// What the binary holds: the two files as byte planes ([`packed`]), made at compile time.
static PACKED: [u8; RAW.len()] = packed::pack_array::<{ RAW.len() }>(RAW);
static PACKED_SMALL: [u8; RAW_SMALL.len()] = packed::pack_array::<{ RAW_SMALL.len() }>(RAW_SMALL);

/// The weights shipped with nopa (`assets/gpn.safetensors`, GPN trained on the large set),
/// as the file reads. Native only: the wasm holds the packed planes, not these bytes.
#[cfg(not(target_arch = "wasm32"))]
pub const SHIPPED: &[u8] = RAW;
/// GPN-S: the same architecture trained on the 300-episode subset.
#[cfg(not(target_arch = "wasm32"))]
pub const SHIPPED_SMALL: &[u8] = RAW_SMALL;

/// The shipped weight file (GPN or GPN-S), restored from the planes the binary holds:
/// the same bytes as `assets/gpn.safetensors` / `assets/gpn-s.safetensors`.
pub fn shipped_bytes(small: bool) -> Vec<u8> {
    packed::unpack(if small { &PACKED_SMALL } else { &PACKED })
}

/// Loads the shipped GPN (or GPN-S).
pub fn shipped(small: bool) -> Result<Gpn, candle_core::Error> {
    Gpn::load(&shipped_bytes(small))
}
