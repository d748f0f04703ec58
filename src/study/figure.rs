//! Fig. 4d as plain SVG: speedup ± SE by helper, the human main agent beside the built-in
//! planner as main agent on the same episodes. Sizes come from the content (how many
//! conditions, how long their labels), so nothing is clipped whatever the study's design.

use super::analyze::{Analysis, ConditionResult};
use super::stats::SampleMean;
use crate::agents::HelperKind;

const HUMAN: &str = "#d62728";
const PLANNER: &str = "#1f77b4";
/// Text is 12 px sans-serif; 7 px per character is wider than its average glyph, so
/// estimated boxes hold the text.
const CHAR_W: f64 = 7.0;
const BAR_W: f64 = 34.0;
const BAR_GAP: f64 = 6.0;
const TOP: f64 = 20.0;
const PLOT_H: f64 = 220.0;
const RIGHT: f64 = 10.0;
const SWATCH: f64 = 10.0;
const LEGEND_ROW: f64 = 18.0;

fn text_w(s: &str) -> f64 {
    CHAR_W * s.chars().count() as f64
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The value axis: ticks at whole multiples of a 1-2-5 step, from a multiple at or below
/// min(0, lowest mean − SE) to one at or above max(0, highest mean + SE), so 0 is a tick.
/// Returns (first tick index, last tick index, step, decimals).
pub fn axis(lo: f64, hi: f64) -> (i64, i64, f64, usize) {
    let (lo, hi) = (lo.min(0.0), hi.max(0.0));
    let span = if hi - lo > 1e-9 { hi - lo } else { 1.0 };
    let raw = span / 5.0;
    let mut exp = raw.log10().floor() as i32;
    let mult = [1.0, 2.0, 5.0, 10.0].into_iter().find(|m| m * 10f64.powi(exp) >= raw * (1.0 - 1e-9)).unwrap_or(10.0);
    if mult == 10.0 {
        exp += 1;
    }
    let step = if mult == 10.0 { 1.0 } else { mult } * 10f64.powi(exp);
    // Whole tick indices, so labels are exact (no "-0.00" from adding steps up); the slack
    // keeps a value on a tick (0 above all) from adding a tick beyond it.
    let first = (lo / step + 1e-9).floor() as i64;
    let last = ((hi / step - 1e-9).ceil() as i64).max(first + 1);
    (first, last, step, (-exp).max(0) as usize)
}

/// The conditions drawn: every one with a human or a planner speedup.
fn shown(a: &Analysis) -> Vec<(String, &ConditionResult)> {
    let rows: Vec<(&String, &ConditionResult)> = a.conditions.iter().filter(|(_, c)| c.speedup.is_some() || c.planner_speedup.is_some()).collect();
    let shared = |h: HelperKind| rows.iter().filter(|(_, c)| c.helper == h).count() > 1;
    // The helper's name, as in the paper; the key too when two conditions share a helper.
    rows.iter().map(|(k, c)| (if shared(c.helper) { format!("{} ({k})", c.helper.label()) } else { c.helper.label().to_string() }, *c)).collect()
}

/// Fig. 4d.
pub fn fig4d(a: &Analysis) -> String {
    let rows = shown(a);
    let ends = |m: &SampleMean| [m.mean - m.se.unwrap_or(0.0), m.mean + m.se.unwrap_or(0.0)];
    let vals: Vec<f64> = rows.iter().flat_map(|(_, c)| [c.speedup, c.planner_speedup]).flatten().flat_map(|m| ends(&m)).collect();
    let (first, last, step, decimals) = axis(vals.iter().copied().fold(0.0, f64::min), vals.iter().copied().fold(0.0, f64::max));
    let (lo, hi) = (first as f64 * step, last as f64 * step);
    let label = |i: i64| format!("{:.*}", decimals, i as f64 * step);
    let tick_w = (first..=last).map(|i| text_w(&label(i))).fold(0.0, f64::max);
    // The rotated axis title, the tick labels, the ticks.
    let l = 24.0 + tick_w + 10.0;
    let group = rows.iter().map(|(name, _)| text_w(name) + 12.0).fold(2.0 * BAR_W + BAR_GAP + 24.0, f64::max);
    let plot_right = l + group * rows.len().max(1) as f64;
    let legend = [(HUMAN, "human main agent"), (PLANNER, "planner main agent")];
    let item_w = |t: &str| SWATCH + 4.0 + text_w(t);
    let widest = legend.iter().map(|(_, t)| item_w(t)).fold(0.0, f64::max);
    let w = (plot_right + RIGHT).max(l + widest + RIGHT).ceil();
    // Legend items left to right from under the axis, onto a new row when the next one
    // would pass the right margin.
    let legend_top = TOP + PLOT_H + 34.0;
    let mut placed = Vec::new();
    let (mut x, mut row) = (l, 0usize);
    for (fill, t) in legend {
        if x > l && x + item_w(t) > w - RIGHT {
            (x, row) = (l, row + 1);
        }
        placed.push((x, legend_top + LEGEND_ROW * row as f64, fill, t));
        x += item_w(t) + 16.0;
    }
    let h = legend_top + LEGEND_ROW * (row + 1) as f64;
    let y = |v: f64| TOP + PLOT_H * (hi - v) / (hi - lo);
    let y0 = y(0.0);
    let mut s = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12" role="img"><title>Speedup by helper, human and planner main agents (mean ± SE over episodes)</title>"##
    );
    s += &format!(r##"<text x="12" y="{0:.1}" transform="rotate(-90 12 {0:.1})" text-anchor="middle">speedup (± SE)</text>"##, TOP + PLOT_H / 2.0);
    s += r#"<g class="axis">"#;
    s += &format!(r##"<line x1="{l}" x2="{l}" y1="{TOP}" y2="{:.1}" stroke="black"/>"##, TOP + PLOT_H);
    for i in first..=last {
        let v = i as f64 * step;
        s += &format!(
            r##"<line x1="{:.1}" x2="{l}" y1="{1:.1}" y2="{1:.1}" stroke="black"/><text x="{2:.1}" y="{3:.1}" text-anchor="end">{4}</text>"##,
            l - 4.0,
            y(v),
            l - 6.0,
            y(v) + 4.0,
            label(i)
        );
    }
    s += "</g>";
    s += &format!(r##"<line class="zero" x1="{l}" x2="{plot_right:.1}" y1="{y0:.1}" y2="{y0:.1}" stroke="black"/>"##);
    for (i, (name, c)) in rows.iter().enumerate() {
        let x0 = l + group * i as f64 + (group - 2.0 * BAR_W - BAR_GAP) / 2.0;
        for (j, (m, fill, who)) in [(c.speedup, HUMAN, "human"), (c.planner_speedup, PLANNER, "planner")].into_iter().enumerate() {
            let x = x0 + (BAR_W + BAR_GAP) * j as f64;
            let Some(m) = m else {
                // The pair keeps its slot, so human and planner bars never swap places.
                s += &format!(
                    r##"<rect class="bar {who} missing" x="{x:.1}" y="{y0:.1}" width="{BAR_W}" height="0" fill="none" stroke="{fill}"><title>{}, {who} main agent: no speedup</title></rect><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{fill}">n/a</text>"##,
                    esc(name),
                    x + BAR_W / 2.0,
                    y0 - 4.0
                );
                continue;
            };
            // Drawn from 0 towards the mean: up for a speedup, down for a slowdown.
            let (ya, yb) = (y(m.mean).min(y0), y(m.mean).max(y0));
            let se = m.se.map_or("n/a".to_string(), |se| format!("{se:.3}"));
            s += &format!(
                r##"<rect class="bar {who}" x="{x:.1}" y="{ya:.1}" width="{BAR_W}" height="{:.1}" fill="{fill}"><title>{}, {who} main agent: {:.3} ± {se} (n {})</title></rect>"##,
                (yb - ya).max(1.0),
                esc(name),
                m.mean,
                m.n
            );
            if let Some(se) = m.se {
                s += &format!(
                    r##"<line x1="{0:.1}" x2="{0:.1}" y1="{1:.1}" y2="{2:.1}" stroke="black"/><line x1="{3:.1}" x2="{4:.1}" y1="{1:.1}" y2="{1:.1}" stroke="black"/><line x1="{3:.1}" x2="{4:.1}" y1="{2:.1}" y2="{2:.1}" stroke="black"/>"##,
                    x + BAR_W / 2.0,
                    y(m.mean + se),
                    y(m.mean - se),
                    x + BAR_W / 2.0 - 5.0,
                    x + BAR_W / 2.0 + 5.0
                );
            }
        }
        s += &format!(r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##, l + group * (i as f64 + 0.5), TOP + PLOT_H + 18.0, esc(name));
    }
    s += r#"<g class="legend">"#;
    for (x, y, fill, t) in placed {
        // textLength holds each label to its estimated width, so the legend fits whatever the font.
        s += &format!(
            r##"<rect x="{x:.1}" y="{:.1}" width="{SWATCH}" height="{SWATCH}" fill="{fill}"/><text x="{:.1}" y="{y:.1}" textLength="{:.1}" lengthAdjust="spacingAndGlyphs">{t}</text>"##,
            y - 9.0,
            x + SWATCH + 4.0,
            text_w(t)
        );
    }
    s + "</g></svg>\n"
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::study::protocol::Repeats;
    use std::collections::BTreeMap;

    fn m(mean: f64, se: Option<f64>, n: usize) -> Option<SampleMean> {
        Some(SampleMean { mean, se, n })
    }

    fn analysis(conds: &[(&str, HelperKind, Option<SampleMean>, Option<SampleMean>)]) -> Analysis {
        let conditions = conds
            .iter()
            .map(|(k, helper, speedup, planner_speedup)| {
                let c = ConditionResult {
                    helper: *helper, trials: 1, success_rate: 1.0, speedup: *speedup, per_episode: BTreeMap::new(), answers: BTreeMap::new(),
                    planner_speedup: *planner_speedup, planner_per_episode: BTreeMap::new(),
                };
                (k.to_string(), c)
            })
            .collect();
        Analysis {
            participants: 1, trials: 1, episodes: vec![], alone: "alone".into(), failure_rule: String::new(), repeats: Repeats::FirstComplete,
            exclusions: vec![], conflicting_rows: vec![], warnings: vec![], conditions, nopa_human_vs_planner: None, helper_seat: BTreeMap::new(),
        }
    }

    /// The hand-made study of `analyze`'s tests: NOPA 16/27 ± 7/27 (planner 0.5 ± 0.5/√3),
    /// HP_RG −1/3 ± 1/(6√3) (planner −0.3 ± √(0.07/3)); the alone condition has none.
    fn hand_study() -> Analysis {
        analysis(&[
            ("alone", HelperKind::None, None, None),
            ("hp_rg", HelperKind::HpRg, m(-1.0 / 3.0, Some(1.0 / (6.0 * 3f64.sqrt())), 3), m(-0.3, Some((0.07f64 / 3.0).sqrt()), 3)),
            ("nopa", HelperKind::Nopa, m(16.0 / 27.0, Some(7.0 / 27.0), 3), m(0.5, Some(0.5 / 3f64.sqrt()), 3)),
        ])
    }

    struct El {
        tag: String,
        attrs: BTreeMap<String, String>,
        text: String,
        title: Option<String>,
        class: String,
        parent_class: String,
    }

    impl El {
        fn num(&self, k: &str) -> f64 {
            self.attrs.get(k).unwrap_or_else(|| panic!("no {k}")).parse().unwrap_or_else(|_| panic!("{k} is not a number"))
        }
    }

    fn elements(svg: &str) -> (f64, Vec<El>) {
        let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML: {e}\n{svg}"));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        let w: f64 = root.attribute("width").unwrap().parse().unwrap();
        let els = root
            .descendants()
            .filter(|n| n.is_element())
            .map(|n| El {
                tag: n.tag_name().name().to_string(),
                attrs: n.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect(),
                text: n.text().unwrap_or_default().to_string(),
                title: n.children().find(|c| c.tag_name().name() == "title").and_then(|c| c.text()).map(str::to_string),
                class: n.attribute("class").unwrap_or_default().to_string(),
                parent_class: n.parent_element().and_then(|p| p.attribute("class")).unwrap_or_default().to_string(),
            })
            .collect();
        (w, els)
    }

    fn bars<'a>(els: &'a [El], name: &str) -> Vec<&'a El> {
        els.iter().filter(|e| e.tag == "rect" && e.title.as_deref().is_some_and(|t| t.starts_with(&format!("{name},")))).collect()
    }

    #[track_caller]
    fn legend_fits(w: f64, els: &[El]) {
        let legend: Vec<&El> = els.iter().filter(|e| e.parent_class == "legend").collect();
        assert_eq!(legend.iter().filter(|e| e.tag == "text").count(), 2);
        for e in legend {
            let right = if e.tag == "text" { e.num("x") + e.num("textLength") } else { e.num("x") + e.num("width") };
            assert!(right <= w, "{} '{}' ends at {right} > width {w}", e.tag, e.text);
        }
    }

    #[test]
    fn the_axis_steps_by_one_two_five_and_always_has_zero() {
        // Lowest mean − SE of the hand study: −0.3 − 0.1528 = −0.4528; highest 16/27 + 7/27 =
        // 0.8519. Span 1.3047 / 5 = 0.26 → step 0.5; ticks −0.5 (index −1) … 1.0 (index 2).
        assert_eq!(axis(-0.4528, 0.8519), (-1, 2, 0.5, 1));
        // Nothing to show: 0…1 / 5 = 0.2 → ticks 0, 0.2.
        assert_eq!(axis(0.0, 0.0), (0, 1, 0.2, 1));
        // 0…3.2: 0.64 → the next 1-2-5 step is 1; ticks 0…4, no decimals.
        assert_eq!(axis(0.0, 3.2), (0, 4, 1.0, 0));
        // All positive still starts at 0: 0.3…0.45 is 0…0.45, 0.09 → 0.1; ticks 0 … 0.5.
        assert_eq!(axis(0.3, 0.45), (0, 5, 0.1, 1));
    }

    #[test]
    fn every_condition_with_a_value_has_a_bar_pair_and_negative_speedups_go_below_zero() {
        let (w, els) = elements(&fig4d(&hand_study()));
        // Two bars with titles for NOPA and HP_RG; none for the alone condition.
        for name in ["NOPA", "HP_RG"] {
            let b = bars(&els, name);
            assert_eq!(b.len(), 2, "{name}");
            assert!(b[0].class.contains("human") && b[1].class.contains("planner"));
        }
        assert!(bars(&els, "None").is_empty());
        assert!(bars(&els, "NOPA")[0].title.as_deref().unwrap().contains("0.593 ± 0.259 (n 3)"));
        // The ticks of the axis above, as labels.
        let ticks: Vec<&str> = els.iter().filter(|e| e.parent_class == "axis" && e.tag == "text").map(|e| e.text.as_str()).collect();
        assert_eq!(ticks, ["-0.5", "0.0", "0.5", "1.0"]);
        // The zero line: y = 20 + 220 · (1.0 − 0)/(1.0 − (−0.5)) = 166.7; HP_RG's human bar
        // from there down to −1/3: 20 + 220 · (4/3)/1.5 = 215.6, height 48.9.
        let zero = els.iter().find(|e| e.class == "zero").unwrap();
        assert!((zero.num("y1") - 166.7).abs() < 0.051);
        let rg = bars(&els, "HP_RG")[0];
        assert!((rg.num("y") - 166.7).abs() < 0.051 && (rg.num("height") - 48.9).abs() < 0.051, "{:?}", rg.attrs);
        // A tick below 0 sits below the zero line.
        let below: Vec<&El> = els.iter().filter(|e| e.parent_class == "axis" && e.tag == "text" && e.text.parse::<f64>().unwrap() < 0.0).collect();
        assert!(below.iter().all(|e| e.num("y") > zero.num("y1")) && !below.is_empty());
        legend_fits(w, &els);
    }

    #[test]
    fn a_condition_with_only_a_planner_value_keeps_its_pair_and_the_legend_fits_any_width() {
        let one = analysis(&[("alone", HelperKind::None, None, None), ("hp_gpn", HelperKind::HpGpn, None, m(-0.2, None, 1))]);
        let (w, els) = elements(&fig4d(&one));
        let b = bars(&els, "HP_GPN");
        assert_eq!(b.len(), 2);
        assert!(b[0].class.contains("missing") && b[0].title.as_deref().unwrap().contains("no speedup"));
        assert!(b[1].title.as_deref().unwrap().contains("-0.200 ± n/a (n 1)"));
        // One condition is narrower than both legend items: they wrap onto two rows.
        let rows: std::collections::BTreeSet<String> = els.iter().filter(|e| e.parent_class == "legend" && e.tag == "text").map(|e| e.attrs["y"].clone()).collect();
        assert_eq!(rows.len(), 2);
        legend_fits(w, &els);
        // Twelve conditions, two sharing a helper (named by key too): wide, one legend row.
        let mut conds = vec![("alone", HelperKind::None, None, None)];
        let keys: Vec<String> = (0..12).map(|i| format!("c{i}")).collect();
        for (i, k) in keys.iter().enumerate() {
            conds.push((k.as_str(), if i < 2 { HelperKind::Nopa } else { HelperKind::HpRg }, m(i as f64 / 10.0, Some(0.05), 2), m(0.1, Some(0.05), 2)));
        }
        let (w, els) = elements(&fig4d(&analysis(&conds)));
        assert_eq!(els.iter().filter(|e| e.tag == "rect" && e.class.starts_with("bar")).count(), 24);
        assert!(!bars(&els, "NOPA (c0)").is_empty());
        legend_fits(w, &els);
    }
}
