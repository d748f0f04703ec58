//! The layering the README promises, enforced: every `crate::` path in `src/` points down
//! the order world → task → planner → gpn → nopa → agents → rollout → eval → session →
//! study → the wasm facades, and no two submodules of one layer import each other in a cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Layer of each top-level module of `src/`; a module may use only lower layers (and itself).
const LAYERS: &[(&str, u32)] = &[
    ("world", 0),
    ("task", 1),
    ("planner", 2),
    ("gpn", 3),
    ("nopa", 4),
    ("agents", 5),
    ("rollout", 6),
    ("eval", 7),
    ("bench_common", 8),
    ("bench", 9),
    ("session", 8),
    // Human studies: protocols, assignment, rows, analysis (uses eval and session).
    ("study", 9),
    ("wasm", 10),
];

fn layer(m: &str) -> Option<u32> {
    LAYERS.iter().find(|(n, _)| *n == m).map(|(_, l)| *l)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src/ readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The code of a file without comments (doc comments name modules too).
fn code(text: &str) -> String {
    text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// Names after `prefix` in `text`: `prefix::name` and `prefix::{a, b::c}`.
fn paths_after(text: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let pat = format!("{prefix}::");
    let mut rest = text;
    while let Some(i) = rest.find(&pat) {
        // Not part of a longer path such as `foo_crate::x`.
        let ok = i == 0 || !rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        rest = &rest[i + pat.len()..];
        if !ok {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let name: String = item.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !name.is_empty() {
                    out.insert(name);
                }
            }
        } else {
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// (file, its top module, its submodule within that module, the file's code)
fn sources() -> Vec<(String, String, Option<String>, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files
        .into_iter()
        .filter_map(|p| {
            let rel = p.strip_prefix(&src).ok()?.to_string_lossy().replace('\\', "/");
            let parts: Vec<&str> = rel.trim_end_matches(".rs").split('/').collect();
            if parts[0] == "lib" || parts[0] == "bin" {
                return None; // the crate root and the CLI sit on top
            }
            let sub = parts.get(1).filter(|s| **s != "mod").map(|s| s.to_string());
            Some((rel.clone(), parts[0].to_string(), sub, code(&std::fs::read_to_string(&p).ok()?)))
        })
        .collect()
}

fn violations() -> Vec<String> {
    let mut bad = Vec::new();
    for (file, module, _, text) in sources() {
        let Some(mine) = layer(&module) else {
            bad.push(format!("{file}: module '{module}' has no layer in tests/it/layers.rs"));
            continue;
        };
        for used in paths_after(&text, "crate") {
            match layer(&used) {
                Some(l) if l < mine || used == module => {}
                Some(l) => bad.push(format!("{file}: {module} (layer {mine}) uses crate::{used} (layer {l})")),
                None => bad.push(format!("{file}: uses crate::{used}, which has no layer")),
            }
        }
    }
    bad
}

/// Cycles among the submodules of each top module (`super::x`, `crate::module::x`).
fn cycles() -> Vec<String> {
    let mut graph: BTreeMap<(String, String), BTreeSet<String>> = BTreeMap::new();
    for (_, module, sub, text) in sources() {
        let Some(sub) = sub else { continue };
        let mut deps = paths_after(&text, "super");
        deps.extend(paths_after(&text, &format!("crate::{module}")));
        deps.remove(&sub);
        graph.entry((module, sub)).or_default().extend(deps);
    }
    let mut out = Vec::new();
    for ((m, a), deps) in &graph {
        for b in deps {
            let back = graph.get(&(m.clone(), b.clone())).is_some_and(|d| reaches(&graph, m, d, a, &mut BTreeSet::new()));
            if back && a < b {
                out.push(format!("{m}::{a} and {m}::{b} import each other (directly or through others)"));
            }
        }
    }
    out
}

fn reaches(g: &BTreeMap<(String, String), BTreeSet<String>>, m: &str, from: &BTreeSet<String>, to: &str, seen: &mut BTreeSet<String>) -> bool {
    from.iter().any(|x| {
        x == to || (seen.insert(x.clone()) && g.get(&(m.to_string(), x.clone())).is_some_and(|d| reaches(g, m, d, to, seen)))
    })
}

#[test]
fn imports_point_down_the_layers() {
    let bad = violations();
    assert!(bad.is_empty(), "imports against the layer order:\n{}", bad.join("\n"));
}

#[test]
fn no_two_submodules_import_each_other() {
    let bad = cycles();
    assert!(bad.is_empty(), "import cycles:\n{}", bad.join("\n"));
}

#[test]
fn the_checker_sees_grouped_and_nested_paths() {
    let t = "use crate::{world::X, task};\nlet y = crate::eval::run();\nfoo_crate::zzz;\nuse super::{a, b::c};";
    assert_eq!(paths_after(t, "crate"), ["eval", "task", "world"].map(String::from).into());
    assert_eq!(paths_after(t, "super"), ["a", "b"].map(String::from).into());
    assert!(code("let a = 1; // crate::eval").find("eval").is_none());
}
