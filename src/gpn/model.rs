//! The goal proposal network q(g | s⁰, sᵗ) of the paper (Fig. 2b; docs/original.md §5), in candle:
//! the same code trains natively and infers in wasm.
//!
//! Input Δs = max(0, countsᵗ − counts⁰), one-hot p × c (136 × 9). A per-predicate
//! encoder c→d→d shared by all predicates; the concatenation p·d → hidden → hidden;
//! expansion hidden → hidden → p·h; per predicate h → hidden → hidden → hidden → c
//! logits over the counts 0..8. An auxiliary head predicts the task type from the
//! latent (the original put it on a separate encoder of the true goal, where it could
//! not shape the proposals).

use crate::task::{Counts, N_PRED};
use candle_core::{DType, Device, Module, Tensor, D};
use candle_nn::{linear, Linear, VarBuilder};
use serde::{Deserialize, Serialize};

/// Count classes, c in the paper.
pub const N_COUNT: usize = 9;
pub const N_TASK: usize = 5;

/// Layer widths: the paper's are d = 100, h = 128, hidden = 100.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Dims {
    pub d: usize,
    pub h: usize,
    pub hidden: usize,
}

impl Dims {
    pub const PAPER: Dims = Dims { d: 100, h: 128, hidden: 100 };
    /// A compact variant for the page's weight budget and a browser's CPU.
    pub const COMPACT: Dims = Dims { d: 16, h: 16, hidden: 32 };
}

pub struct Gpn {
    pub dims: Dims,
    enc1: Linear,
    enc2: Linear,
    enc3: Linear,
    enc4: Linear,
    dec1: Linear,
    dec2: Linear,
    proj1: Linear,
    proj2: Linear,
    out1: Linear,
    out2: Linear,
    task: Linear,
}

pub type Result<T> = std::result::Result<T, candle_core::Error>;

impl Gpn {
    pub fn new(vb: VarBuilder, dims: Dims) -> Result<Gpn> {
        let Dims { d, h, hidden } = dims;
        Ok(Gpn {
            dims,
            enc1: linear(N_COUNT, d, vb.pp("enc1"))?,
            enc2: linear(d, d, vb.pp("enc2"))?,
            enc3: linear(N_PRED * d, hidden, vb.pp("enc3"))?,
            enc4: linear(hidden, hidden, vb.pp("enc4"))?,
            dec1: linear(hidden, hidden, vb.pp("dec1"))?,
            dec2: linear(hidden, N_PRED * h, vb.pp("dec2"))?,
            proj1: linear(h, hidden, vb.pp("proj1"))?,
            proj2: linear(hidden, hidden, vb.pp("proj2"))?,
            out1: linear(hidden, hidden, vb.pp("out1"))?,
            out2: linear(hidden, N_COUNT, vb.pp("out2"))?,
            task: linear(hidden, N_TASK, vb.pp("task"))?,
        })
    }

    /// Logits `(B, 136, 9)` over the final count increase, and task logits `(B, 5)`.
    pub fn forward(&self, x: &Tensor) -> Result<(Tensor, Tensor)> {
        let b = x.dim(0)?;
        let Dims { d, h, .. } = self.dims;
        // Per-predicate layers run on (B·136, ·) matrices: one big matmul each, not B small ones.
        let x = x.reshape((b * N_PRED, N_COUNT))?;
        let e = self.enc2.forward(&self.enc1.forward(&x)?.relu()?)?.relu()?;
        let z = self.enc4.forward(&self.enc3.forward(&e.reshape((b, N_PRED * d))?)?.relu()?)?;
        let task = self.task.forward(&z.relu()?)?;
        let y = self.dec2.forward(&self.dec1.forward(&z)?.relu()?)?.reshape((b * N_PRED, h))?;
        let y = self.proj2.forward(&self.proj1.forward(&y)?.relu()?)?.relu()?;
        let logits = self.out2.forward(&self.out1.forward(&y)?.relu()?)?.reshape((b, N_PRED, N_COUNT))?;
        Ok((logits, task))
    }

    /// Per-predicate probabilities over counts 0..8 for one Δs.
    pub fn probs(&self, delta: &Counts) -> Result<Vec<[f32; N_COUNT]>> {
        let x = one_hot(&[*delta], &Device::Cpu)?;
        let (logits, _) = self.forward(&x)?;
        let p = candle_nn::ops::softmax(&logits, D::Minus1)?.squeeze(0)?.to_vec2::<f32>()?;
        Ok(p.into_iter().map(|r| std::array::from_fn(|i| r.get(i).copied().unwrap_or(0.0))).collect())
    }

    /// Loads weights saved by `train` (f32 or f16 safetensors, with the dims inside).
    pub fn load(bytes: &[u8]) -> Result<Gpn> {
        let vb = VarBuilder::from_buffered_safetensors(bytes.to_vec(), DType::F32, &Device::Cpu)?;
        let dims = vb.get(3, "dims")?.to_vec1::<f32>()?;
        let dims = Dims { d: dims[0] as usize, h: dims[1] as usize, hidden: dims[2] as usize };
        let gpn = Gpn::new(vb, dims)?;
        // Weights that load but do not fit together fail here, when the helper is built,
        // not at its first proposal.
        gpn.probs(&[0; N_PRED])?;
        Ok(gpn)
    }

    /// Number of weights.
    pub fn parameters(dims: Dims) -> usize {
        let Dims { d, h, hidden } = dims;
        let l = |i: usize, o: usize| i * o + o;
        l(N_COUNT, d) + l(d, d) + l(N_PRED * d, hidden) + l(hidden, hidden) * 3 + l(hidden, N_PRED * h) + l(h, hidden)
            + l(hidden, N_COUNT) + l(hidden, N_TASK) + l(hidden, hidden)
    }
}

/// One-hot `(B, 136, 9)` of count vectors (counts capped at 8).
pub fn one_hot(batch: &[Counts], dev: &Device) -> Result<Tensor> {
    let mut v = vec![0f32; batch.len() * N_PRED * N_COUNT];
    for (b, c) in batch.iter().enumerate() {
        for (i, &k) in c.iter().enumerate() {
            v[(b * N_PRED + i) * N_COUNT + (k as usize).min(N_COUNT - 1)] = 1.0;
        }
    }
    Tensor::from_vec(v, (batch.len(), N_PRED, N_COUNT), dev)
}
