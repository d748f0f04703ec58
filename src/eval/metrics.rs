//! Metrics of the original evaluation (docs/original.md §7): per-episode speedup
//! L_alone / L_helped − 1 (L_alone = mean of the successful alone runs, L_helped = mean of
//! the helped runs, a failure counting 250), mean ± standard error over episodes (numpy's
//! std, ddof 0, over √N), success.

use serde::Serialize;

#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct MeanSe {
    pub mean: f64,
    pub se: f64,
    pub n: usize,
}

pub fn mean_se(v: &[f64]) -> MeanSe {
    if v.is_empty() {
        return MeanSe::default();
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    MeanSe { mean: m, se: var.sqrt() / n.sqrt(), n: v.len() }
}

/// Mean length of the successful runs, or None if none succeeded.
pub fn alone_length(lengths: &[(u32, bool)]) -> Option<f64> {
    let ok: Vec<f64> = lengths.iter().filter(|x| x.1).map(|x| x.0 as f64).collect();
    (!ok.is_empty()).then(|| ok.iter().sum::<f64>() / ok.len() as f64)
}

/// Speedup of one episode; `None` when the main agent never succeeded alone.
pub fn speedup(alone: &[(u32, bool)], helped: &[(u32, bool)]) -> Option<f64> {
    let la = alone_length(alone)?;
    if helped.is_empty() {
        return None;
    }
    let lb = helped.iter().map(|x| x.0 as f64).sum::<f64>() / helped.len() as f64;
    Some(la / lb - 1.0)
}
