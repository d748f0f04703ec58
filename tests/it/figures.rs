//! The evaluation's figures (`owah eval`'s speedup.svg and f1.svg, `owah gpn-eval`'s
//! SVG) read back as XML, with every coordinate worked out by hand from the layout:
//!
//! - speedup bars (paper Fig. 4a): 640 wide, a 130 px label column and 20 px right margin,
//!   so the value axis is 490 px from x = 130; rows of 24 px from y = 20, the bar 18 px
//!   high 3 px below the row's top, the whisker through the row's middle; the axis runs
//!   from the lowest mean − SE to the highest mean + SE (0 always in), rounded out to
//!   tenths, with a tick every 0.1, or every 0.2 beyond 12 tenths.
//! - F1 over time (Fig. 4b): 640 × 400 with the plot at x 60…490 and y 20…350 (430 × 330),
//!   bin k of 20 at x = 60 + 430 · (k + ½) / 20 and F1 f at y = 350 − 330 · f.

use crate::common;

use nopa::agents::HelperKind;
use nopa::eval::evaluate::{summarise_runs, Results};
use nopa::eval::gpn_eval::{svg, Table, BINS};
use nopa::eval::plots::{f1_lines, speedup_bars};
use nopa::gpn::metrics::Prf;
use std::collections::BTreeMap;

/// Every element named `tag`, as attribute maps (plus its text under the key "text").
fn elements(svg: &str, tag: &str) -> Vec<BTreeMap<String, String>> {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("the SVG is not well-formed XML: {e}\n{svg}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.tag_name().name() == tag)
        .map(|n| {
            let mut m: BTreeMap<String, String> = n.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect();
            if let Some(t) = n.text() {
                m.insert("text".into(), t.to_string());
            }
            m
        })
        .collect()
}

fn anchor(e: &BTreeMap<String, String>) -> &str {
    e.get("text-anchor").map_or("start", String::as_str)
}

fn num(e: &BTreeMap<String, String>, key: &str) -> f64 {
    e.get(key).unwrap_or_else(|| panic!("no {key} in {e:?}")).parse().unwrap_or_else(|_| panic!("{key} is not a number in {e:?}"))
}

/// Coordinates are written to one decimal.
#[track_caller]
fn at(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 0.051, "{what}: got {got}, want {want}");
}

fn results(lengths: &[(HelperKind, &[u32])]) -> Results {
    summarise_runs(&common::runs::one_run_each(lengths)).unwrap()
}

/// The paired table's set (tests/it/metrics.rs): alone 100 steps on 3 episodes; NOPA 50
/// (speedup 1 ± 0), HP_GT 100 (0 ± 0), HP_RG 25 (3 ± 0), HP_GPN 40, 60, 50 (1.5, 2/3, 1:
/// mean 1.0556, np.std 0.34247 over √3 = SE 0.19772). The axis is 0…3, x(v) = 130 + 490·v/3.
#[test]
fn speedup_bars_are_drawn_best_first_on_an_axis_from_zero_to_the_best_plus_its_se() {
    use HelperKind::*;
    let r = results(&[(None, &[100; 3]), (Nopa, &[50; 3]), (HpGt, &[100; 3]), (HpRg, &[25; 3]), (HpGpn, &[40, 60, 50])]);
    let s = speedup_bars(&r);
    let root = &elements(&s, "svg")[0];
    // 4 rows (alone is the reference, not a bar): 20 + 4 · 24 + 40.
    at(num(root, "height"), 156.0, "height");
    at(num(root, "width"), 640.0, "width");

    let labels: Vec<_> = elements(&s, "text").into_iter().filter(|t| t["text-anchor"] == "end").collect();
    let names: Vec<&str> = labels.iter().map(|t| t["text"].as_str()).collect();
    assert_eq!(names, ["hp_rg", "hp_gpn", "nopa", "hp_gt"], "best first, no bar for alone");
    for (i, t) in labels.iter().enumerate() {
        at(num(t, "x"), 124.0, "label x");
        at(num(t, "y"), 20.0 + 24.0 * i as f64 + 15.6, "label y");
    }

    let rects = elements(&s, "rect");
    assert_eq!(rects.len(), 4);
    // Width 490 · m / 3 from x = 130; HP_GT's zero bar keeps a 0.5 px sliver.
    let widths = [490.0, 172.407, 163.333, 0.5];
    for (i, (rect, w)) in rects.iter().zip(widths).enumerate() {
        at(num(rect, "x"), 130.0, &format!("bar {i} x"));
        at(num(rect, "y"), 23.0 + 24.0 * i as f64, &format!("bar {i} y"));
        at(num(rect, "height"), 18.0, &format!("bar {i} height"));
        at(num(rect, "width"), w, &format!("bar {i} ({}) width", names[i]));
    }
    let fills: Vec<&str> = rects.iter().map(|r| r["fill"].as_str()).collect();
    assert_eq!(fills, ["#1f77b4", "#1f77b4", "#d62728", "#1f77b4"], "NOPA in red");

    let lines = elements(&s, "line");
    let (grid, rest): (Vec<_>, Vec<_>) = lines.iter().partition(|l| l.get("stroke").map(String::as_str) == Some("#ddd"));
    // 30 tenths > 12: a tick every 0.2, 0.0 … 3.0.
    assert_eq!(grid.len(), 16, "ticks");
    let ticks: Vec<String> = elements(&s, "text").into_iter().filter(|t| t["text-anchor"] == "middle" && num(t, "y") == 136.0).map(|t| t["text"].clone()).collect();
    let want: Vec<String> = (0..16).map(|i| format!("{:.1}", i as f64 * 0.2)).collect();
    assert_eq!(ticks, want);
    for (i, g) in grid.iter().enumerate() {
        at(num(g, "x1"), 130.0 + 490.0 * 0.2 * i as f64 / 3.0, &format!("tick {i}"));
        at(num(g, "y1"), 20.0, "tick top");
        at(num(g, "y2"), 121.0, "tick bottom");
    }
    // The zero line, then one whisker per row.
    assert_eq!(rest.len(), 5);
    at(num(rest[0], "x1"), 130.0, "zero line");
    at(num(rest[0], "x2"), 130.0, "zero line");
    let whisker = |i: usize| (num(rest[1 + i], "x1"), num(rest[1 + i], "x2"), num(rest[1 + i], "y1"));
    let (a, b, y) = whisker(1);
    at(a, 130.0 + 490.0 * (1.05556 - 0.19772) / 3.0, "HP_GPN whisker left");
    at(b, 130.0 + 490.0 * (1.05556 + 0.19772) / 3.0, "HP_GPN whisker right");
    at(y, 20.0 + 24.0 + 12.0, "HP_GPN whisker y");
    let (a, b, _) = whisker(0);
    at(a, 620.0, "HP_RG: no spread");
    at(b, 620.0, "HP_RG: no spread");
    let axis = elements(&s, "text").into_iter().find(|t| t["text"] == "speedup (± SE)").expect("axis title");
    at(num(&axis, "x"), 375.0, "axis title x");
    at(num(&axis, "y"), 152.0, "axis title y");
}

/// A helper that slows the main agent down draws leftwards from zero. Alone 100 steps on 2
/// episodes; NOPA 80 (0.25 ± 0), NOPA with GPN-S 125 (−0.2 ± 0), HP_GT 100 and 50 (0 and 1:
/// 0.5 ± 0.5/√2 = 0.35355). The axis: −0.2 … 0.85355 rounded out to 0.9, 11 tenths, a tick
/// every 0.1; x(v) = 130 + 490 · (v + 0.2) / 1.1, so zero is at 219.09.
#[test]
fn a_negative_speedup_is_a_bar_left_of_zero_and_small_ranges_tick_every_tenth() {
    use HelperKind::*;
    let r = results(&[(None, &[100, 100]), (Nopa, &[80, 80]), (NopaGpns, &[125, 125]), (HpGt, &[100, 50])]);
    let s = speedup_bars(&r);
    let x = |v: f64| 130.0 + 490.0 * (v + 0.2) / 1.1;
    let rects = elements(&s, "rect");
    let names: Vec<String> = elements(&s, "text").into_iter().filter(|t| t["text-anchor"] == "end").map(|t| t["text"].clone()).collect();
    assert_eq!(names, ["hp_gt", "nopa", "nopa_gpns"]);
    // HP_GT 0 … 0.5, NOPA 0 … 0.25, NOPA-GPN-S −0.2 … 0: the bar starts at the smaller end.
    let spans = [(x(0.0), x(0.5)), (x(0.0), x(0.25)), (x(-0.2), x(0.0))];
    for (i, (rect, (x0, x1))) in rects.iter().zip(spans).enumerate() {
        at(num(rect, "x"), x0, &format!("{} x", names[i]));
        at(num(rect, "width"), x1 - x0, &format!("{} width", names[i]));
    }
    assert_eq!(rects[2]["fill"], "#9ecae1", "the GPN-S variant in light blue");
    let ticks: Vec<String> = elements(&s, "text").into_iter().filter(|t| t["text-anchor"] == "middle" && t["text"] != "speedup (± SE)").map(|t| t["text"].clone()).collect();
    assert_eq!(ticks, ["-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9"]);
    let lines = elements(&s, "line");
    let zero = lines.iter().find(|l| l["stroke"] == "black").unwrap();
    at(num(zero, "x1"), 219.09, "zero line");
    let hp_gt_whisker = &lines.iter().filter(|l| l["stroke"] == "black").collect::<Vec<_>>()[1];
    at(num(hp_gt_whisker, "x1"), x(0.5 - 0.35355), "HP_GT whisker left");
    at(num(hp_gt_whisker, "x2"), x(0.5 + 0.35355), "HP_GT whisker right");
    at(num(hp_gt_whisker, "y1"), 32.0, "HP_GT whisker y");
}

/// Beyond 12 tenths the ticks are every 0.2 on even tenths, 0 among them, wherever the axis
/// starts: alone 100 steps; NOPA 40 (1.5), HP_GT 130 (100/130 − 1 = −0.231). The axis is
/// −0.3 … 1.5 (18 tenths), ticks −0.2, 0.0, …, 1.4; x(v) = 130 + 490 · (v + 0.3) / 1.8.
#[test]
fn wide_axes_tick_every_0_2_on_even_tenths_through_zero() {
    use HelperKind::*;
    let r = results(&[(None, &[100]), (Nopa, &[40]), (HpGt, &[130])]);
    let s = speedup_bars(&r);
    let ticks: Vec<_> = elements(&s, "text").into_iter().filter(|t| t["text-anchor"] == "middle" && t["text"] != "speedup (± SE)").collect();
    let labels: Vec<&str> = ticks.iter().map(|t| t["text"].as_str()).collect();
    assert_eq!(labels, ["-0.2", "0.0", "0.2", "0.4", "0.6", "0.8", "1.0", "1.2", "1.4"]);
    at(num(&ticks[1], "x"), 130.0 + 490.0 * 0.3 / 1.8, "the 0.0 tick");
    let bars = elements(&s, "rect");
    at(num(&bars[0], "width"), 490.0 * 1.5 / 1.8, "NOPA's bar reaches the axis' end");
    at(num(&bars[1], "x"), 130.0 + 490.0 * (0.3 - 0.23077) / 1.8, "HP_GT's bar starts at −0.231");
}

fn flat(f1: f64) -> Vec<Prf> {
    vec![Prf { precision: 0.0, recall: 0.0, f1 }; BINS]
}

#[test]
fn the_f1_figure_puts_bin_k_at_its_middle_and_f1_on_a_0_to_1_axis() {
    let mut rising = flat(0.5);
    rising[0].f1 = 0.0;
    rising[BINS - 1].f1 = 1.0;
    let models = BTreeMap::from([("gpn".to_string(), rising), ("gpn_s".to_string(), flat(0.25))]);
    let s = svg(&Table { episodes: 3, k: 20, models });
    let frame = &elements(&s, "rect")[0];
    for (k, want) in [("x", 60.0), ("y", 20.0), ("width", 430.0), ("height", 330.0)] {
        at(num(frame, k), want, &format!("frame {k}"));
    }
    let lines = elements(&s, "polyline");
    assert_eq!(lines.len(), 2);
    let points = |i: usize| -> Vec<(f64, f64)> {
        lines[i]["points"]
            .split(' ')
            .map(|p| {
                let (a, b) = p.split_once(',').unwrap();
                (a.parse().unwrap(), b.parse().unwrap())
            })
            .collect()
    };
    let (a, b) = (points(0), points(1));
    assert_eq!((a.len(), b.len()), (20, 20));
    for k in 0..BINS {
        at(a[k].0, 70.75 + 21.5 * k as f64, &format!("bin {k} x"));
        at(b[k].0, 70.75 + 21.5 * k as f64, &format!("bin {k} x"));
        at(b[k].1, 267.5, &format!("F1 0.25 at bin {k}"));
    }
    at(a[0].1, 350.0, "F1 0 is the bottom");
    at(a[1].1, 185.0, "F1 0.5 is the middle");
    at(a[19].1, 20.0, "F1 1 is the top");
    assert_eq!(lines[0]["stroke"], "#1f77b4");
    assert_eq!(lines[1]["stroke"], "#ff7f0e");

    // Axes: 0.0 … 1.0 on both, y labels right-aligned at x = 54, x labels at y = 368.
    let texts = elements(&s, "text");
    let y_labels: Vec<_> = texts.iter().filter(|t| anchor(t) == "end").collect();
    let x_labels: Vec<_> = texts.iter().filter(|t| anchor(t) == "middle" && num(t, "y") == 368.0).collect();
    assert_eq!(y_labels.len(), 6);
    assert_eq!(x_labels.len(), 6);
    for i in 0..6 {
        let v = format!("{:.1}", i as f64 / 5.0);
        assert_eq!((y_labels[i]["text"].as_str(), x_labels[i]["text"].as_str()), (v.as_str(), v.as_str()));
        at(num(y_labels[i], "x"), 54.0, "y label x");
        at(num(y_labels[i], "y"), 354.0 - 66.0 * i as f64, "y label y");
        at(num(x_labels[i], "x"), 60.0 + 86.0 * i as f64, "x label x");
    }
    let grid: Vec<_> = elements(&s, "line").into_iter().filter(|l| l["stroke"] == "#ddd").collect();
    assert_eq!(grid.len(), 6);
    for (i, g) in grid.iter().enumerate() {
        at(num(g, "y1"), 350.0 - 66.0 * i as f64, "grid y");
        at(num(g, "x1"), 60.0, "grid from");
        at(num(g, "x2"), 490.0, "grid to");
    }
    let title = texts.iter().find(|t| t["text"] == "normalized time").unwrap();
    at(num(title, "x"), 275.0, "x title");
    at(num(title, "y"), 390.0, "x title y");
    let f1 = texts.iter().find(|t| t["text"] == "F1").unwrap();
    at(num(f1, "y"), 185.0, "F1 title y");
    assert_eq!(f1["transform"], "rotate(-90 15 185)");

    // The legend: a 20 px stroke of each colour at x 500…520, the name at 525, rows 20 px apart.
    let legend: Vec<_> = elements(&s, "line").into_iter().filter(|l| l["stroke"] != "#ddd").collect();
    let names: Vec<_> = texts.iter().filter(|t| anchor(t) == "start").collect();
    assert_eq!(legend.len(), 2);
    for i in 0..2 {
        at(num(&legend[i], "x1"), 500.0, "legend from");
        at(num(&legend[i], "x2"), 520.0, "legend to");
        at(num(&legend[i], "y1"), 40.0 + 20.0 * i as f64, "legend y");
        at(num(names[i], "x"), 525.0, "legend name x");
        at(num(names[i], "y"), 44.0 + 20.0 * i as f64, "legend name y");
    }
    assert_eq!(legend[1]["stroke"], "#ff7f0e");
    assert_eq!((names[0]["text"].as_str(), names[1]["text"].as_str()), ("gpn", "gpn_s"));
}

/// `owah eval`'s f1.svg is the same figure, fed with the evaluation's curves.
#[test]
fn the_evaluations_f1_figure_draws_its_curves() {
    use HelperKind::*;
    let mut r = results(&[(None, &[100]), (HpGt, &[50])]);
    r.f1_curves = BTreeMap::from([("hp_gt".to_string(), vec![0.5; BINS])]);
    let s = f1_lines(&r);
    let lines = elements(&s, "polyline");
    assert_eq!(lines.len(), 1);
    let ys: Vec<f64> = lines[0]["points"].split(' ').map(|p| p.split_once(',').unwrap().1.parse().unwrap()).collect();
    assert_eq!(ys.len(), 20);
    assert!(ys.iter().all(|&y| (y - 185.0).abs() < 0.051), "{ys:?}");
    assert!(elements(&s, "text").iter().any(|t| t["text"] == "hp_gt"), "named in the legend");
}
