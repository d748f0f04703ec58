//! Goal-inference accuracy (docs/original.md §8.2): precision Σmin(pred, gt)/Σpred and recall
//! Σmin(pred, gt)/Σgt over the object-container counts, F1 from the two, averaged
//! over the particles.

use crate::task::Counts;

#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Prf {
    pub precision: f64,
    pub recall: f64,
    pub f1: f64,
}

pub fn prf(pred: &Counts, gt: &Counts) -> Prf {
    let n = crate::task::N_OBJ * crate::task::N_CONT;
    let (mut inter, mut sp, mut sg) = (0u32, 0u32, 0u32);
    for i in 0..n {
        inter += pred[i].min(gt[i]) as u32;
        sp += pred[i] as u32;
        sg += gt[i] as u32;
    }
    let precision = if sp == 0 { 0.0 } else { inter as f64 / sp as f64 };
    let recall = if sg == 0 { 0.0 } else { inter as f64 / sg as f64 };
    let f1 = if precision + recall == 0.0 { 0.0 } else { 2.0 * precision * recall / (precision + recall) };
    Prf { precision, recall, f1 }
}

/// The weighted mean F1 of proposals (counts, weight) against one goal; 0 without any.
pub fn weighted_f1(preds: &[(Counts, f64)], gt: &Counts) -> f64 {
    let total: f64 = preds.iter().map(|p| p.1).sum();
    if preds.is_empty() || total <= 0.0 {
        return 0.0;
    }
    preds.iter().map(|(c, w)| prf(c, gt).f1 * w).sum::<f64>() / total
}

/// Mean precision, recall and F1 of several proposals against one goal.
pub fn mean_prf(preds: &[Counts], gt: &Counts) -> Prf {
    if preds.is_empty() {
        return Prf::default();
    }
    let n = preds.len() as f64;
    let v: Vec<Prf> = preds.iter().map(|p| prf(p, gt)).collect();
    Prf {
        precision: v.iter().map(|x| x.precision).sum::<f64>() / n,
        recall: v.iter().map(|x| x.recall).sum::<f64>() / n,
        f1: v.iter().map(|x| x.f1).sum::<f64>() / n,
    }
}
