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
#[cfg(not(target_arch = "wasm32"))]
use candle_core::D;
use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{linear, Linear, VarBuilder};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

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
        Gpn::build(dims, |i, o, name| linear(i, o, vb.pp(name)))
    }

    /// The layers, each `lin(inputs, outputs, name)`.
    fn build(dims: Dims, mut lin: impl FnMut(usize, usize, &str) -> Result<Linear>) -> Result<Gpn> {
        let Dims { d, h, hidden } = dims;
        Ok(Gpn {
            dims,
            enc1: lin(N_COUNT, d, "enc1")?,
            enc2: lin(d, d, "enc2")?,
            enc3: lin(N_PRED * d, hidden, "enc3")?,
            enc4: lin(hidden, hidden, "enc4")?,
            dec1: lin(hidden, hidden, "dec1")?,
            dec2: lin(hidden, N_PRED * h, "dec2")?,
            proj1: lin(h, hidden, "proj1")?,
            proj2: lin(hidden, hidden, "proj2")?,
            out1: lin(hidden, hidden, "out1")?,
            out2: lin(hidden, N_COUNT, "out2")?,
            task: lin(hidden, N_TASK, "task")?,
        })
    }

    /// The network on loaded f32 tensors (`enc1.weight` `(out, in)`, `enc1.bias` `(out)`, …):
    /// the layers `candle_nn::linear` would build from a `VarBuilder` over them, without the
    /// builder's dtype conversions (never needed here: [`tensors`] gives f32).
    fn from_tensors(mut ts: HashMap<String, Tensor>, dims: Dims) -> Result<Gpn> {
        Gpn::build(dims, |i, o, name| {
            let mut take = |part: &str, shape: &[usize]| -> Result<Tensor> {
                let key = format!("{name}.{part}");
                let t = ts.remove(&key).ok_or_else(|| candle_core::Error::Msg(format!("cannot find tensor {key}")))?;
                if t.dims() != shape || t.dtype() != DType::F32 {
                    return Err(candle_core::Error::Msg(format!(
                        "shape mismatch for {key}: expected {shape:?} f32, got {:?} {:?}",
                        t.dims(),
                        t.dtype()
                    )));
                }
                Ok(t)
            };
            Ok(Linear::new(take("weight", &[o, i])?, Some(take("bias", &[o])?)))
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
        // In wasm, candle's softmax over the last dim is exactly softmax_rows (its scalar
        // kernels: max then x − max, exp, a sequential sum from 0, a division); computing it
        // here keeps candle's reductions out of the wasm. Natively candle may sum with AVX,
        // so it keeps doing it there.
        #[cfg(target_arch = "wasm32")]
        let p = softmax_rows(logits.squeeze(0)?.to_vec2::<f32>()?);
        #[cfg(not(target_arch = "wasm32"))]
        let p = candle_nn::ops::softmax(&logits, D::Minus1)?.squeeze(0)?.to_vec2::<f32>()?;
        Ok(p.into_iter().map(|r| std::array::from_fn(|i| r.get(i).copied().unwrap_or(0.0))).collect())
    }

    /// Loads weights saved by `train` (f32 or f16 safetensors, with the dims inside).
    pub fn load(bytes: &[u8]) -> Result<Gpn> {
        let mut ts = tensors(bytes)?;
        let dims = match ts.remove("dims").map(|t| t.to_vec1::<f32>()).transpose()?.as_deref() {
            Some(&[d, h, hidden]) => Dims { d: d as usize, h: h as usize, hidden: hidden as usize },
            _ => return Err(candle_core::Error::Msg("safetensors: no dims tensor of 3 values".into())),
        };
        let gpn = Gpn::from_tensors(ts, dims)?;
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

/// The tensors of a safetensors file, as f32 on the CPU: what candle's safetensors reader
/// and `to_dtype(F32)` give (tests/it/weights.rs compares the two bit for bit), without
/// linking that reader's conversions between every pair of dtypes into the wasm (~180 KB).
/// f16, bf16 and f32 widen exactly; f64 rounds as `as f32` does. The file must be whole:
/// the header's offsets in bounds, each tensor's bytes its shape's worth, the tensors
/// covering the data without gaps to its end (as the `safetensors` crate checks).
pub fn tensors(bytes: &[u8]) -> Result<HashMap<String, Tensor>> {
    use candle_core::Error::Msg;
    let bad = |why: String| Msg(format!("safetensors: {why}"));
    let n = bytes.get(..8).ok_or_else(|| bad("shorter than its 8-byte header length".into()))?;
    let n = u64::from_le_bytes(n.try_into().expect("8 bytes")) as usize;
    let header = bytes.get(8..8usize.saturating_add(n)).ok_or_else(|| bad(format!("header of {n} bytes past the end")))?;
    let data = &bytes[8 + n..];
    let header: serde_json::Map<String, serde_json::Value> =
        serde_json::from_slice(header).map_err(|e| bad(format!("header: {e}")))?;
    let mut spans = Vec::new();
    let mut out = HashMap::new();
    for (name, info) in &header {
        if name == "__metadata__" {
            continue;
        }
        let field = |key: &str| info.get(key).ok_or_else(|| bad(format!("{name}: no {key}")));
        let dtype = field("dtype")?.as_str().ok_or_else(|| bad(format!("{name}: dtype not a string")))?;
        let nums = |key: &str| -> Result<Vec<usize>> {
            field(key)?
                .as_array()
                .and_then(|a| a.iter().map(|v| v.as_u64().map(|v| v as usize)).collect::<Option<Vec<_>>>())
                .ok_or_else(|| bad(format!("{name}: {key} not a list of integers")))
        };
        let shape = nums("shape")?;
        let (start, end) = match nums("data_offsets")?[..] {
            [s, e] if s <= e && e <= data.len() => (s, e),
            _ => return Err(bad(format!("{name}: data_offsets outside the {} data bytes", data.len()))),
        };
        let size = match dtype {
            "F16" | "BF16" => 2,
            "F32" => 4,
            "F64" => 8,
            _ => return Err(bad(format!("{name}: dtype {dtype} (f16, bf16, f32 or f64 expected)"))),
        };
        let numel = shape.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        if numel.and_then(|k| k.checked_mul(size)) != Some(end - start) {
            return Err(bad(format!("{name}: {} bytes for shape {shape:?} of {dtype}", end - start)));
        }
        let raw = &data[start..end];
        let v: Vec<f32> = match size {
            2 => raw
                .chunks_exact(2)
                .map(|c| {
                    let h = u16::from_le_bytes([c[0], c[1]]);
                    if dtype == "F16" { f16_to_f32(h) } else { f32::from_bits((h as u32) << 16) }
                })
                .collect(),
            4 => raw.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes"))).collect(),
            _ => raw.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")) as f32).collect(),
        };
        spans.push((start, end));
        out.insert(name.clone(), Tensor::from_vec(v, shape, &Device::Cpu)?);
    }
    spans.sort_unstable();
    let mut at = 0;
    for (start, end) in spans {
        if start != at {
            return Err(bad(format!("tensor data does not start at byte {at} of the data")));
        }
        at = end;
    }
    if at != data.len() {
        return Err(bad(format!("tensors cover {at} of {} data bytes", data.len())));
    }
    Ok(out)
}

/// Softmax of each row as candle's CPU kernels compute it without SIMD: the max by
/// `f32::max` from the first element, `exp(x − max)`, their sum in order from 0, each
/// divided by that sum.
pub fn softmax_rows(mut rows: Vec<Vec<f32>>) -> Vec<Vec<f32>> {
    for r in &mut rows {
        let Some(&first) = r.first() else { continue };
        let max = r[1..].iter().fold(first, |m, &v| m.max(v));
        let mut sum = 0f32;
        for v in r.iter_mut() {
            *v = (*v - max).exp();
            sum += *v;
        }
        for v in r.iter_mut() {
            *v /= sum;
        }
    }
    rows
}

/// IEEE binary16 → binary32, exactly (as the `half` crate's conversion, NaNs quieted).
fn f16_to_f32(h: u16) -> f32 {
    let sign = ((h & 0x8000) as u32) << 16;
    let exp = ((h >> 10) & 0x1f) as u32;
    let man = (h & 0x3ff) as u32;
    match (exp, man) {
        (0, 0) => f32::from_bits(sign),
        (0, _) => {
            // Subnormal: man · 2⁻²⁴, exact in f32.
            let v = man as f32 * (1.0 / 16_777_216.0);
            if sign != 0 { -v } else { v }
        }
        (0x1f, 0) => f32::from_bits(sign | 0x7f80_0000),
        (0x1f, _) => f32::from_bits(sign | 0x7fc0_0000 | (man << 13)),
        _ => f32::from_bits(sign | ((exp + 112) << 23) | (man << 13)),
    }
}
