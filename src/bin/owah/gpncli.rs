//! `owah gen-data`, `owah train-gpn`, `owah gpn-eval`.

use nopa::eval::gpn_data::record_episode;
use nopa::gpn::data::{load_dir, shard_name, SHARD};
use nopa::gpn::{train, Dims};
use rayon::prelude::*;
use std::path::Path;
use std::process::ExitCode;

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("owah: {msg}");
    ExitCode::from(2)
}

fn bar(n: u64, what: &str) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new(n);
    let t = format!("{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {what}, eta {{eta}}");
    b.set_style(indicatif::ProgressStyle::with_template(&t).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
    b
}

/// Shards of 100 episodes, written atomically (temp file + rename): a rerun skips the
/// shards that exist, so an interrupted run resumes.
pub fn gen_data(episodes: u64, out: &Path) -> ExitCode {
    if let Err(e) = std::fs::create_dir_all(out) {
        return fail(format!("cannot create {}: {e}", out.display()));
    }
    let shards: Vec<u64> = (0..episodes.div_ceil(SHARD)).filter(|k| !out.join(shard_name(*k)).exists()).collect();
    let todo: u64 = shards.iter().map(|k| (episodes - k * SHARD).min(SHARD)).sum();
    if todo == 0 {
        println!("gen-data: all {episodes} episodes already in {}", out.display());
        return ExitCode::SUCCESS;
    }
    let t0 = std::time::Instant::now();
    let pb = bar(todo, "episodes");
    let res: Result<Vec<(u64, u64)>, String> = shards
        .par_iter()
        .map(|&k| {
            let mut text = String::new();
            let mut ok = 0;
            let end = ((k + 1) * SHARD).min(episodes);
            for id in k * SHARD..end {
                if let Some(r) = record_episode(id)? {
                    ok += r.success as u64;
                    text += &serde_json::to_string(&r).map_err(|e| e.to_string())?;
                    text.push('\n');
                }
                pb.inc(1);
            }
            let tmp = out.join(format!(".{}.tmp", shard_name(k)));
            std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, out.join(shard_name(k)))).map_err(|e| e.to_string())?;
            Ok((end - k * SHARD, ok))
        })
        .collect();
    pb.finish_and_clear();
    match res {
        Ok(v) => {
            let (n, ok): (u64, u64) = v.iter().fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
            println!("gen-data: {n} episodes ({ok} successful) in {:.1} s → {}", t0.elapsed().as_secs_f64(), out.display());
            ExitCode::SUCCESS
        }
        Err(e) => fail(format!("gen-data: {e}")),
    }
}

fn small_path(out: &Path) -> std::path::PathBuf {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("gpn");
    let ext = out.extension().and_then(|s| s.to_str()).unwrap_or("safetensors");
    out.with_file_name(format!("{stem}-s.{ext}"))
}

#[allow(clippy::too_many_arguments)]
pub fn train_gpn(
    data: &Path,
    out: &Path,
    arch: &str,
    epochs: usize,
    seed: u64,
    max_seconds: f64,
    samples_per_epoch: usize,
    half: bool,
    small: bool,
) -> ExitCode {
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        // Read by candle when it first sizes its thread pool, which has not happened yet.
        std::env::set_var("RAYON_NUM_THREADS", "1");
    }
    let dims = match arch {
        "paper" => Dims::PAPER,
        "compact" => Dims::COMPACT,
        o => return fail(format!("unknown --arch '{o}': use paper or compact")),
    };
    let all = match load_dir(data, None) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let mut runs = vec![(out.to_path_buf(), all.clone())];
    if small {
        // GPN-S: the fixed subset of the first 300 episodes.
        runs.push((small_path(out), all.iter().filter(|r| r.id < 300).cloned().collect()));
    }
    // One thread per model, both at once: on 2 cores this beats one model using both
    // (candle's small matmuls spend more time synchronising than computing).
    let multi = indicatif::MultiProgress::new();
    let results: Vec<_> = std::thread::scope(|sc| {
        let handles: Vec<_> = runs
            .iter()
            .map(|(path, recs)| {
                let pb = multi.add(bar(epochs as u64, &format!("epochs {}", path.display())));
                sc.spawn(move || {
                    let cfg = train::TrainConfig { dims, epochs, seed, max_seconds, samples_per_epoch, ..train::TrainConfig::default() };
                    let r = train::train(recs, &cfg, &|e, _, loss| {
                        pb.set_position(e as u64);
                        pb.set_message(format!("{loss:.4}"));
                    });
                    pb.finish_and_clear();
                    r
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().map_err(|_| "training thread panicked".to_string())).collect()
    });
    let mut reports = Vec::new();
    for ((path, _), res) in runs.into_iter().zip(results) {
        let (vm, _, report) = match res {
            Ok(Ok(x)) => x,
            Ok(Err(e)) => return fail(format!("training failed: {e}")),
            Err(e) => return fail(e),
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Err(e) = train::save(&vm, dims, &path, half) {
            return fail(format!("cannot write {}: {e}", path.display()));
        }
        let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        println!(
            "train-gpn: {} — {} episodes, {} samples, {:.1} epochs in {:.0} s, loss {:?}, val {:?}, {} bytes",
            path.display(), report.episodes, report.samples, report.epochs_done, report.seconds,
            report.loss.iter().map(|x| (x * 1000.0).round() / 1000.0).collect::<Vec<_>>(),
            report.val_loss.iter().map(|x| (x * 1000.0).round() / 1000.0).collect::<Vec<_>>(), bytes
        );
        reports.push(serde_json::json!({"path": path, "report": report, "bytes": bytes}));
    }
    println!("{}", serde_json::Value::Array(reports));
    ExitCode::SUCCESS
}

pub fn gpn_eval(models: &str, k: usize, out: &Path) -> ExitCode {
    let mut named: Vec<(String, Box<dyn nopa::gpn::ProposalModel + Sync>)> = Vec::new();
    for pair in models.split(',').filter(|p| !p.is_empty()) {
        let Some((name, path)) = pair.split_once('=') else { return fail(format!("--models wants name=path, got '{pair}'")) };
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => return fail(format!("cannot read {path}: {e}")),
        };
        match nopa::gpn::Gpn::load(&bytes) {
            Ok(m) => named.push((name.to_string(), Box::new(m))),
            Err(e) => return fail(format!("{path}: not GPN weights: {e}")),
        }
    }
    named.push(("uniform".into(), Box::new(nopa::gpn::Uniform)));
    let set = match nopa::eval::testset::load() {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let table = match nopa::eval::gpn_eval::f1_over_time(&set, &named, k, 0) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let svg = nopa::eval::gpn_eval::svg(&table);
    let _ = std::fs::create_dir_all(out);
    let json = serde_json::to_string_pretty(&table).unwrap_or_default();
    if let Err(e) = std::fs::write(out.join("gpn_f1.svg"), svg).and_then(|_| std::fs::write(out.join("gpn_f1.json"), &json)) {
        return fail(format!("cannot write to {}: {e}", out.display()));
    }
    println!("{}", nopa::eval::gpn_eval::markdown(&table));
    ExitCode::SUCCESS
}
