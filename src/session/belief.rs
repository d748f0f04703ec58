//! The helper's belief in words for the page: the posterior's top predicates, the
//! particles and what rejected them, the chosen edge, the event log and its F1.

use super::Session;
use crate::agents::Belief;
use crate::task::describe;
use crate::world::{Action, Effect, ObjId, Outcome};
use serde::{Deserialize, Serialize};

impl Session {
    /// Logs what the helper did, in words, with the share of hypotheses behind it, and
    /// the belief's F1 against the true goal.
    pub(super) fn note_helper(&mut self, a: Action, out: Outcome) {
        let belief = self.belief();
        self.beliefs.push(belief.as_ref().map(|b| self.summary(b)));
        if let Some(b) = &belief {
            self.f1.push(b.f1(self.scene(), self.goal()));
        }
        if a == Action::Noop || out.is_err() || a.is_walk() && out != Ok(Effect::Arrived) {
            return;
        }
        let what = match (a, out) {
            (Action::Walktowards { .. }, _) => format!("Helper {}", self.action_text(&a).replacen("walk", "walked", 1)),
            (_, Ok(Effect::Grabbed)) => format!("Helper grabbed the {}", self.object_label(a_obj(&a))),
            (_, Ok(Effect::Put)) => format!("Helper {}", self.action_text(&a)),
            (_, Ok(Effect::Given)) => format!("Helper handed over the {}", self.object_label(a_obj(&a))),
            _ => format!("Helper: {}", self.action_text(&a)),
        };
        let why = belief.as_ref().and_then(|b| b.chosen.as_ref()).map(|c| {
            let pct = (c.p * 100.0).round();
            let class = self.object_label(c.edge.obj());
            let a = if class.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
            // Under half of the hypotheses behind the move: no confident guess yet, so say so.
            let unsure = if c.p < 0.5 { "exploring, " } else { "" };
            match c.edge {
                _ if c.back => format!("putting the {class} back: no hypothesis needs it there"),
                crate::nopa::HelpEdge::Offer(_) => format!("{unsure}{pct} % of its hypotheses need {a} {class}, but not where"),
                crate::nopa::HelpEdge::Place(e) => {
                    format!("{unsure}{pct} % of its hypotheses need {a} {class} {} the {}", rel_word(e.rel), self.furniture_label(e.furniture))
                }
            }
        });
        let text = match why {
            Some(w) => format!("{what}: {w}."),
            None => format!("{what}."),
        };
        self.log.push(LogEntry { step: self.state().step, text });
    }
}

fn a_obj(a: &Action) -> ObjId {
    match *a {
        Action::Grab { obj } | Action::Putback { obj, .. } | Action::Putin { obj, .. } | Action::Give { obj } => obj,
        _ => ObjId(u16::MAX),
    }
}

fn rel_word(r: crate::task::Rel) -> &'static str {
    if r == crate::task::Rel::On {
        "on"
    } else {
        "in"
    }
}

/// The belief in a few numbers and words, per step of a recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct BeliefSummary {
    pub alive: usize,
    pub particles: usize,
    /// The most supported predicates: (text, share of live particles).
    pub top: Vec<(String, f64)>,
    pub chosen: Option<String>,
}

/// The belief panel's data, in words.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct BeliefView {
    pub rounds: u32,
    pub alive: usize,
    pub particles: Vec<ParticleView>,
    /// The posterior's most supported predicate counts, best first.
    pub posterior: Vec<PosteriorRow>,
    pub chosen: Option<CandidateView>,
    pub candidates: Vec<CandidateView>,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct ParticleView {
    pub goal: String,
    pub alive: bool,
    /// The observed main-agent action that rejected it, in words.
    pub rejected_by: Option<String>,
    /// Its share of the belief (the live ones' sum to 1).
    pub weight: f64,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct PosteriorRow {
    /// Index into the 136 predicates.
    pub pred: usize,
    pub count: u8,
    pub text: String,
    pub p: f64,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct CandidateView {
    pub text: String,
    pub offer: bool,
    pub back: bool,
    pub p: f64,
    pub l_m: f64,
    /// L_M is the L_max placeholder: no predicted plan reaches the edge (show it as such, not as steps).
    pub l_m_beyond_plans: bool,
    pub l_h: f64,
    pub value: f64,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct LogEntry {
    pub step: u32,
    pub text: String,
}

impl Session {
    fn candidate_view(&self, c: &crate::nopa::Candidate) -> CandidateView {
        let text = match c.edge {
            crate::nopa::HelpEdge::Offer(o) => format!("hand the {} to the main agent", self.object_label(o)),
            crate::nopa::HelpEdge::Place(e) => format!(
                "{} the {} {} the {}",
                if c.back { "put back" } else { "put" },
                self.object_label(e.obj),
                rel_word(e.rel),
                self.furniture_label(e.furniture)
            ),
        };
        let beyond = c.beyond_plans(&crate::nopa::HelpConfig::default());
        CandidateView { text, offer: matches!(c.edge, crate::nopa::HelpEdge::Offer(_)), back: c.back, p: c.p, l_m: c.l_m, l_m_beyond_plans: beyond, l_h: c.l_h, value: c.value }
    }

    fn posterior_rows(&self, b: &Belief, n: usize) -> Vec<PosteriorRow> {
        b.posterior
            .iter()
            .filter_map(|&(pred, count, p)| {
                let (g, c) = crate::task::pred_pair(pred)?;
                let (one, many) = g.words();
                let rel = rel_word(crate::task::Rel::for_container(c));
                let text = format!("{count} {} {rel} the {}", if count == 1 { one } else { many }, c.words());
                Some(PosteriorRow { pred, count, text, p })
            })
            .take(n)
            .collect()
    }

    fn summary(&self, b: &Belief) -> BeliefSummary {
        BeliefSummary {
            alive: b.particles.iter().filter(|p| p.alive).count(),
            particles: b.particles.len(),
            top: self.posterior_rows(b, 5).into_iter().map(|r| (r.text, r.p)).collect(),
            chosen: b.chosen.as_ref().map(|c| self.candidate_view(c).text),
        }
    }

    /// The belief summary recorded at the last step (None before any, or without a belief).
    pub fn belief_summary(&self) -> Option<BeliefSummary> {
        self.beliefs.last().cloned().flatten()
    }

    /// The belief panel (None for helpers without a belief).
    pub fn belief_view(&self) -> Option<BeliefView> {
        let b = self.belief()?;
        Some(BeliefView {
            rounds: b.rounds,
            alive: b.particles.iter().filter(|p| p.alive).count(),
            particles: b
                .particles
                .iter()
                .map(|p| ParticleView {
                    goal: describe(self.scene(), &p.goal),
                    alive: p.alive,
                    rejected_by: p.rejected_by.map(|a| self.action_text(&a)),
                    weight: p.weight,
                })
                .collect(),
            posterior: self.posterior_rows(&b, 10),
            chosen: b.chosen.as_ref().map(|c| self.candidate_view(c)),
            candidates: b.candidates.iter().take(5).map(|c| self.candidate_view(c)).collect(),
        })
    }

    /// The helper's event log, newest last.
    pub fn log(&self) -> &[LogEntry] {
        &self.log
    }

    /// The belief's F1 against the true goal after each step (teacher view).
    pub fn f1_series(&self) -> &[f64] {
        &self.f1
    }
}
