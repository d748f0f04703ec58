//! `owah gpn-eval`: precision, recall and F1 of K proposals against the true goal,
//! in 20 normalized time bins over the test episodes played by the main agent alone.

use super::testset::TestEntry;
use super::{run_episode, RunConfig};
use crate::agents::HelperKind;
use crate::gpn::metrics::{mean_prf, Prf};
use crate::gpn::{note_grab, propose, ProposalModel};
use crate::task::{Episode, Goal};
use crate::world::{step, GoalClass};
use rand::SeedableRng;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

pub const BINS: usize = 20;

#[derive(Clone, Debug, Serialize)]
pub struct Table {
    pub episodes: usize,
    pub k: usize,
    /// Per model, per bin: mean over episodes of the per-episode bin means.
    pub models: BTreeMap<String, Vec<Prf>>,
}

fn goal_counts(ep: &Episode, g: &Goal) -> crate::task::Counts {
    g.counts(&ep.scene)
}

/// Per-bin mean P/R/F1 of one model on one episode.
fn episode_bins(ep: &Episode, model: &dyn ProposalModel, k: usize, seed: u64) -> Result<Vec<Option<Prf>>, String> {
    let traj = run_episode(ep, HelperKind::None, 0, &RunConfig { record: true, ..RunConfig::default() }).map_err(|e| e.to_string())?;
    let gt = goal_counts(ep, &ep.goal);
    let len = traj.steps.len().max(1);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(seed);
    let mut sums: Vec<(Prf, usize)> = vec![(Prf::default(), 0); BINS];
    let mut s = ep.init.clone();
    let mut grabbed: Vec<GoalClass> = Vec::new();
    for (t, rec) in traj.steps.iter().enumerate() {
        let props = propose(model, &ep.scene, &ep.init, &s, &grabbed, k, &mut rng);
        let pc: Vec<_> = props.iter().map(|g| goal_counts(ep, g)).collect();
        add_to(&mut sums[bin_of(t, len)], mean_prf(&pc, &gt));
        note_grab(&mut grabbed, &ep.scene, Some((rec.actions[0], rec.outcomes[0])));
        s = step(&ep.scene, &s, rec.actions).0;
    }
    Ok(bin_means(&sums))
}

/// The time bin of step `t` of an episode of `len` steps: ⌊t · BINS / len⌋.
pub fn bin_of(t: usize, len: usize) -> usize {
    (t * BINS / len).min(BINS - 1)
}

/// Adds one step's P/R/F1 to a bin's (sum, count).
pub fn add_to(bin: &mut (Prf, usize), m: Prf) {
    bin.0.precision += m.precision;
    bin.0.recall += m.recall;
    bin.0.f1 += m.f1;
    bin.1 += 1;
}

/// Each bin's mean over its steps; `None` for a bin no step fell in (a short episode).
pub fn bin_means(sums: &[(Prf, usize)]) -> Vec<Option<Prf>> {
    sums.iter().map(|&(p, n)| (n > 0).then(|| Prf { precision: p.precision / n as f64, recall: p.recall / n as f64, f1: p.f1 / n as f64 })).collect()
}

/// Per bin, the mean over the episodes that have that bin.
pub fn mean_over_episodes(per_ep: &[Vec<Option<Prf>>]) -> Vec<Prf> {
    (0..BINS)
        .map(|b| {
            let v: Vec<Prf> = per_ep.iter().filter_map(|e| e[b]).collect();
            let n = v.len().max(1) as f64;
            Prf { precision: v.iter().map(|x| x.precision).sum::<f64>() / n, recall: v.iter().map(|x| x.recall).sum::<f64>() / n, f1: v.iter().map(|x| x.f1).sum::<f64>() / n }
        })
        .collect()
}

pub fn f1_over_time(
    set: &[(TestEntry, Episode)],
    models: &[(String, Box<dyn ProposalModel + Sync>)],
    k: usize,
    seed: u64,
) -> Result<Table, String> {
    let mut out = BTreeMap::new();
    for (name, m) in models {
        let per_ep: Vec<Vec<Option<Prf>>> =
            set.par_iter().map(|(t, ep)| episode_bins(ep, m.as_ref(), k, seed ^ t.id as u64)).collect::<Result<_, _>>()?;
        out.insert(name.clone(), mean_over_episodes(&per_ep));
    }
    Ok(Table { episodes: set.len(), k, models: out })
}

pub fn markdown(t: &Table) -> String {
    let mut s = format!("F1 of {} proposals over normalized time, {} test episodes (main agent alone)\n\n| model | mean F1 |", t.k, t.episodes);
    for b in (0..BINS).step_by(4) {
        s += &format!(" t={:.3} |", (b as f64 + 0.5) / BINS as f64);
    }
    s += "\n|---|---|";
    s += &"---|".repeat(BINS.div_ceil(4));
    s += "\n";
    for (name, bins) in &t.models {
        let mean = bins.iter().map(|p| p.f1).sum::<f64>() / BINS as f64;
        s += &format!("| {name} | {mean:.3} |");
        for b in (0..BINS).step_by(4) {
            s += &format!(" {:.3} |", bins[b].f1);
        }
        s += "\n";
    }
    s
}

/// F1 against normalized time, one line per model (plain SVG, no dependencies).
pub fn svg(t: &Table) -> String {
    let (w, h, l, b, r, top) = (640.0, 400.0, 60.0, 50.0, 150.0, 20.0);
    let pw = w - l - r;
    let ph = h - b - top;
    let colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
    let mut s = format!(r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"##);
    s += &format!(r##"<rect x="{l}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"##);
    for i in 0..=5 {
        let y = top + ph - ph * i as f64 / 5.0;
        s += &format!(r##"<text x="{}" y="{}" text-anchor="end">{:.1}</text><line x1="{l}" x2="{}" y1="{y}" y2="{y}" stroke="#ddd"/>"##, l - 6.0, y + 4.0, i as f64 / 5.0, l + pw);
        let x = l + pw * i as f64 / 5.0;
        s += &format!(r##"<text x="{x}" y="{}" text-anchor="middle">{:.1}</text>"##, top + ph + 18.0, i as f64 / 5.0);
    }
    s += &format!(r##"<text x="{}" y="{}" text-anchor="middle">normalized time</text>"##, l + pw / 2.0, h - 10.0);
    s += &format!(r##"<text x="15" y="{}" transform="rotate(-90 15 {})" text-anchor="middle">F1</text>"##, top + ph / 2.0, top + ph / 2.0);
    for (i, (name, bins)) in t.models.iter().enumerate() {
        let c = colors[i % colors.len()];
        let pts: Vec<String> = bins
            .iter()
            .enumerate()
            .map(|(k, p)| format!("{:.1},{:.1}", l + pw * (k as f64 + 0.5) / BINS as f64, top + ph - ph * p.f1))
            .collect();
        s += &format!(r##"<polyline fill="none" stroke="{c}" stroke-width="2" points="{}"/>"##, pts.join(" "));
        let y = top + 20.0 + 20.0 * i as f64;
        s += &format!(r##"<line x1="{}" x2="{}" y1="{y}" y2="{y}" stroke="{c}" stroke-width="2"/><text x="{}" y="{}">{name}</text>"##, l + pw + 10.0, l + pw + 30.0, l + pw + 35.0, y + 4.0);
    }
    s + "</svg>"
}
