//! The evaluation's figures as plain SVG: speedup bars with standard errors (paper
//! Fig. 4a) and the belief's F1 over normalized time per method (Fig. 4b).

use super::evaluate::Results;
use crate::gpn::metrics::Prf;

/// Horizontal speedup bars, best first, with ±SE whiskers.
pub fn speedup_bars(r: &Results) -> String {
    let mut rows: Vec<(&String, f64, f64)> =
        r.methods.iter().filter(|(k, _)| k.as_str() != "none").map(|(k, m)| (k, m.all.speedup_mean, m.all.speedup_se)).collect();
    rows.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (lo, hi) = rows.iter().fold((0.0f64, 0.0f64), |(lo, hi), r| (lo.min(r.1 - r.2), hi.max(r.1 + r.2)));
    // The axis in whole tenths, so that ticks are exact (no "-0.0" from adding 0.1s up).
    let (lo_t, hi_t) = ((lo * 10.0).floor() as i64, (hi * 10.0).ceil() as i64);
    let (lo, hi) = (lo_t as f64 / 10.0, hi_t as f64 / 10.0);
    let (w, bar, l, top, r_pad) = (640.0, 24.0, 130.0, 20.0, 20.0);
    let h = top + bar * rows.len() as f64 + 40.0;
    let pw = w - l - r_pad;
    let x = |v: f64| l + pw * (v - lo) / (hi - lo).max(1e-9);
    let mut s = format!(r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"##);
    let step: i64 = if hi_t - lo_t > 12 { 2 } else { 1 };
    // Ticks on multiples of the step, so that 0 is always one of them.
    let first = lo_t + (step - lo_t.rem_euclid(step)) % step;
    for t in (first..=hi_t).step_by(step as usize) {
        let v = t as f64 / 10.0;
        s += &format!(
            r##"<line x1="{0:.1}" x2="{0:.1}" y1="{top}" y2="{1:.1}" stroke="#ddd"/><text x="{0:.1}" y="{2:.1}" text-anchor="middle">{v:.1}</text>"##,
            x(v),
            h - 35.0,
            h - 20.0
        );
    }
    s += &format!(r##"<line x1="{0:.1}" x2="{0:.1}" y1="{top}" y2="{1:.1}" stroke="black"/>"##, x(0.0), h - 35.0);
    s += &format!(r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">speedup (± SE)</text>"##, l + pw / 2.0, h - 4.0);
    for (i, (k, m, se)) in rows.iter().enumerate() {
        let y = top + bar * i as f64;
        let (x0, x1) = (x(0.0).min(x(*m)), x(0.0).max(x(*m)));
        let fill = if k.as_str() == "nopa" { "#d62728" } else if k.ends_with("gpns") { "#9ecae1" } else { "#1f77b4" };
        s += &format!(r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{k}</text>"##, l - 6.0, y + bar * 0.65);
        s += &format!(r##"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"##, y + 3.0, (x1 - x0).max(0.5), bar - 6.0);
        s += &format!(
            r##"<line x1="{:.1}" x2="{:.1}" y1="{2:.1}" y2="{2:.1}" stroke="black"/>"##,
            x(m - se),
            x(m + se),
            y + bar / 2.0
        );
    }
    s + "</svg>"
}

/// F1 over normalized time, one line per method with a belief.
pub fn f1_lines(r: &Results) -> String {
    let models = r
        .f1_curves
        .iter()
        .map(|(k, v)| (k.clone(), v.iter().map(|&f1| Prf { precision: 0.0, recall: 0.0, f1 }).collect()))
        .collect();
    super::gpn_eval::svg(&super::gpn_eval::Table { episodes: r.episodes, k: 20, models })
}
