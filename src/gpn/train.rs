//! Training the GPN natively: cross-entropy over the 9 count classes of every predicate
//! against max(0, final − initial), at every recorded step, plus the task-type head.
//! Adam, lr 9e-4, batch 256 (the paper's). Initialisation and batch order come from
//! one seed, so a run is reproducible.

use super::data::{dense, EpisodeRecord};
use super::model::{one_hot, Dims, Gpn, N_COUNT};
use crate::task::{Counts, N_PRED};
use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;
use serde::Serialize;

#[derive(Clone, Debug)]
pub struct TrainConfig {
    pub dims: Dims,
    pub epochs: usize,
    pub batch: usize,
    pub lr: f64,
    pub seed: u64,
    /// Stop after this many seconds (at the end of a batch).
    pub max_seconds: f64,
    /// Samples drawn (without replacement) per epoch; all when larger than the data.
    pub samples_per_epoch: usize,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            dims: Dims::PAPER,
            epochs: 10,
            batch: 256,
            lr: 9e-4,
            seed: 0,
            max_seconds: f64::INFINITY,
            samples_per_epoch: usize::MAX,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct TrainReport {
    pub dims: Dims,
    pub parameters: usize,
    pub episodes: usize,
    pub samples: usize,
    pub epochs_done: f64,
    pub seconds: f64,
    /// Mean training loss per epoch.
    pub loss: Vec<f64>,
    /// Loss on the held-out 5 % of episodes, per epoch.
    pub val_loss: Vec<f64>,
}

struct Sample {
    x: Counts,
    y: Counts,
    task: u32,
}

fn samples(records: &[&EpisodeRecord]) -> Vec<Sample> {
    let mut v = Vec::new();
    for r in records {
        let y = dense(&r.target);
        for s in &r.steps {
            v.push(Sample { x: dense(s), y, task: r.task as u32 });
        }
    }
    v
}

fn batch_loss(model: &Gpn, batch: &[&Sample], dev: &Device) -> candle_core::Result<Tensor> {
    let xs: Vec<Counts> = batch.iter().map(|s| s.x).collect();
    let x = one_hot(&xs, dev)?;
    let (logits, task) = model.forward(&x)?;
    let y: Vec<u32> = batch.iter().flat_map(|s| s.y.iter().map(|&c| (c as u32).min(N_COUNT as u32 - 1))).collect();
    let y = Tensor::from_vec(y, batch.len() * N_PRED, dev)?;
    let t = Tensor::from_vec(batch.iter().map(|s| s.task).collect::<Vec<u32>>(), batch.len(), dev)?;
    let main = candle_nn::loss::cross_entropy(&logits.reshape((batch.len() * N_PRED, N_COUNT))?, &y)?;
    let aux = candle_nn::loss::cross_entropy(&task, &t)?;
    main + aux
}

/// Overwrites candle's (unseeded) initialisation: uniform ±1/√fan_in weights, zero biases.
fn seeded_init(vm: &VarMap, rng: &mut Pcg32) -> candle_core::Result<()> {
    let data = vm.data().lock().map_err(|_| candle_core::Error::Msg("varmap lock".into()))?;
    let mut names: Vec<&String> = data.keys().collect();
    names.sort();
    for n in names {
        let var = &data[n];
        let dims = var.dims().to_vec();
        let count: usize = dims.iter().product();
        let vals: Vec<f32> = if dims.len() == 2 {
            let bound = 1.0 / (dims[1] as f32).sqrt();
            (0..count).map(|_| (rng.random::<f32>() * 2.0 - 1.0) * bound).collect()
        } else {
            vec![0.0; count]
        };
        var.set(&Tensor::from_vec(vals, dims.as_slice(), var.device())?)?;
    }
    Ok(())
}

pub fn train(
    records: &[EpisodeRecord],
    cfg: &TrainConfig,
    progress: &dyn Fn(usize, usize, f64),
) -> candle_core::Result<(VarMap, Gpn, TrainReport)> {
    let dev = Device::Cpu;
    let t0 = std::time::Instant::now();
    let mut rng = Pcg32::seed_from_u64(cfg.seed);
    let mut order: Vec<&EpisodeRecord> = records.iter().filter(|r| r.success).collect();
    order.shuffle(&mut rng);
    let n_val = (order.len() / 20).max(1).min(order.len().saturating_sub(1));
    let (val_eps, train_eps) = order.split_at(n_val);
    let train_s = samples(train_eps);
    let val_s = samples(val_eps);
    let vm = VarMap::new();
    let model = Gpn::new(VarBuilder::from_varmap(&vm, DType::F32, &dev), cfg.dims)?;
    seeded_init(&vm, &mut rng)?;
    let mut opt = AdamW::new(vm.all_vars(), ParamsAdamW { lr: cfg.lr, weight_decay: 0.0, ..ParamsAdamW::default() })?;
    let mut report = TrainReport {
        dims: cfg.dims,
        parameters: Gpn::parameters(cfg.dims),
        episodes: train_eps.len(),
        samples: train_s.len(),
        epochs_done: 0.0,
        seconds: 0.0,
        loss: Vec::new(),
        val_loss: Vec::new(),
    };
    let mut idx: Vec<usize> = (0..train_s.len()).collect();
    let per_epoch = cfg.samples_per_epoch.min(idx.len());
    let batches = per_epoch.div_ceil(cfg.batch).max(1);
    'outer: for epoch in 0..cfg.epochs {
        idx.shuffle(&mut rng);
        let mut sum = 0.0;
        let mut n = 0;
        for (b, chunk) in idx[..per_epoch].chunks(cfg.batch).enumerate() {
            let batch: Vec<&Sample> = chunk.iter().map(|&i| &train_s[i]).collect();
            let loss = batch_loss(&model, &batch, &dev)?;
            opt.backward_step(&loss)?;
            sum += loss.to_scalar::<f32>()? as f64;
            n += 1;
            progress(epoch, b, sum / n as f64);
            if t0.elapsed().as_secs_f64() > cfg.max_seconds {
                report.epochs_done = epoch as f64 + (b + 1) as f64 / batches as f64;
                report.loss.push(sum / n as f64);
                break 'outer;
            }
        }
        report.epochs_done = (epoch + 1) as f64;
        report.loss.push(sum / n.max(1) as f64);
        let mut vs = 0.0;
        let mut vn = 0;
        for chunk in val_s.chunks(1024) {
            let batch: Vec<&Sample> = chunk.iter().collect();
            vs += batch_loss(&model, &batch, &dev)?.to_scalar::<f32>()? as f64;
            vn += 1;
        }
        report.val_loss.push(vs / vn.max(1) as f64);
    }
    report.seconds = t0.elapsed().as_secs_f64();
    Ok((vm, model, report))
}

/// Writes the weights as safetensors in f16 (or f32), with the dims as a tensor.
pub fn save(vm: &VarMap, dims: Dims, path: &std::path::Path, half: bool) -> candle_core::Result<()> {
    let data = vm.data().lock().map_err(|_| candle_core::Error::Msg("varmap lock".into()))?;
    let dt = if half { DType::F16 } else { DType::F32 };
    let mut m = std::collections::HashMap::new();
    for (k, v) in data.iter() {
        m.insert(k.clone(), v.as_tensor().to_dtype(dt)?);
    }
    let d = Tensor::from_vec(vec![dims.d as f32, dims.h as f32, dims.hidden as f32], 3, &Device::Cpu)?;
    m.insert("dims".to_string(), d);
    candle_core::safetensors::save(&m, path)
}
