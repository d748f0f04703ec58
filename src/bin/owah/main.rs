//! `owah`: the native command line — goal space, apartments, episodes, import, bench.

#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(not(target_arch = "wasm32"))]
mod collect;
#[cfg(not(target_arch = "wasm32"))]
mod gpncli;

/// `owah analyze`: reads every file (CSV by extension, else JSON rows), writes the outputs.
#[cfg(not(target_arch = "wasm32"))]
fn analyze(files: &[std::path::PathBuf], out: &std::path::Path, protocol: Option<&std::path::Path>, planner: bool) -> Result<String, String> {
    use nopa::study::{analyze as an, sessions, trials_from_csv};
    let mut trials = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
        let got = if f.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv")) {
            trials_from_csv(&text)
        } else {
            nopa::study::rows_from_json(&text).map(|v| v.into_iter().filter_map(|r| if let nopa::study::Row::Trial(t) = r { Some(t) } else { None }).collect())
        };
        // Checked per file, so the error names the file that holds the bad row.
        let got = got.and_then(|t| sessions::check_session_ids(&t).map(|_| t)).map_err(|e| format!("{}: {e}", f.display()))?;
        trials.extend(got);
    }
    let protocol = match protocol {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            Some(nopa::study::Protocol::parse(&text).map_err(|e| format!("{}: {e}", p.display()))?)
        }
        None => None,
    };
    let run: an::PlannerRun = &an::planner_run;
    let a = an::analyze(&trials, protocol.as_ref(), planner.then_some(run))?;
    for w in &a.warnings {
        eprintln!("warning: {w}");
    }
    let md = an::markdown(&a);
    let json = serde_json::to_string_pretty(&a).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out)
        .and_then(|_| std::fs::write(out.join("analysis.json"), json))
        .and_then(|_| std::fs::write(out.join("analysis.md"), &md))
        .and_then(|_| std::fs::write(out.join("fig4d.svg"), nopa::study::figure::fig4d(&a)))
        .map_err(|e| format!("cannot write to {}: {e}", out.display()))?;
    Ok(md)
}

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use clap::{Parser, Subcommand};
    use nopa::agents::HelperKind;
    use nopa::task::{enumerate, Episode, TaskType};
    use nopa::world::{canonical, gen};
    use std::process::ExitCode;

    #[derive(Parser)]
    #[command(name = "owah", about = "Online Watch-And-Help: world, tasks and benchmarks")]
    struct Cli {
        #[command(subcommand)]
        cmd: Cmd,
    }

    #[derive(Subcommand)]
    enum Cmd {
        /// The goal space of the 5 task types.
        Goals {
            /// Print only the counts as JSON.
            #[arg(long)]
            summary: bool,
        },
        /// List the canonical apartments.
        Apartments {
            #[arg(long)]
            json: bool,
        },
        /// Print a sampled episode as JSON.
        EpisodeSample {
            #[arg(long)]
            apartment: u32,
            /// setup_table, put_dishwasher, put_fridge, prepare_food, watch_tv, or the
            /// paper's names ("set table", "stock fridge", "prepare meal", "get snacks").
            #[arg(long, value_parser = parse_task)]
            task: TaskType,
            #[arg(long, default_value_t = 0)]
            seed: u64,
        },
        /// Play one episode with the main agent (--main) and a helper: a test-set episode
        /// (--episode), or the page's episode of --apartment, --task and --seed (the
        /// same seed samples the episode and seeds the rollout, as on the page).
        Run {
            /// Episode id (0–99) of the fixed set (--set).
            #[arg(long, conflicts_with_all = ["apartment", "task"], required_unless_present = "apartment")]
            episode: Option<u32>,
            /// Which fixed set --episode is from: test or validation.
            #[arg(long, default_value = "test", value_parser = parse_split, requires = "episode")]
            set: nopa::eval::testset::Split,
            /// A canonical apartment (0–6), with --task.
            #[arg(long, requires = "task")]
            apartment: Option<u32>,
            /// setup_table, put_dishwasher, put_fridge, prepare_food, watch_tv, or the
            /// paper's names ("set table", "stock fridge", "prepare meal", "get snacks").
            #[arg(long, requires = "apartment", value_parser = parse_task)]
            task: Option<TaskType>,
            #[arg(long, value_enum, default_value_t = HelperKind::None)]
            helper: HelperKind,
            /// Seeds the rollout (conflicts, the main planner, the helper).
            #[arg(long, default_value_t = 0)]
            seed: u64,
            /// Print the whole trajectory and metrics as JSON.
            #[arg(long)]
            json: bool,
            /// The helper's walking speed, metres per step.
            #[arg(long, default_value_t = 1.0)]
            helper_speed: f64,
            /// JSON overrides of the helper's settings, e.g. '{"k":10}'.
            #[arg(long, default_value = "{}")]
            options: String,
            /// Who plays the main agent: planner (the built-in planner), or a noisy stand-in
            /// for a person (docs/mains.md): boltzmann[:T], distracted[:p], human[:T,p].
            #[arg(long, default_value = "planner", value_parser = parse_main)]
            main: nopa::rollout::MainKind,
        },
        /// Evaluate helpers on the test set: speedup ± SE, success rate, mean length.
        Eval {
            /// Comma-separated helper keys, or "all".
            #[arg(long, value_enum, value_delimiter = ',', default_value = "none,hp_gt,hp_rg")]
            helpers: Vec<Pick>,
            #[arg(long, default_value_t = 100)]
            episodes: usize,
            #[arg(long, default_value_t = 3)]
            runs: u32,
            /// The helper's walking speed, metres per step.
            #[arg(long, default_value_t = 1.0)]
            helper_speed: f64,
            /// Directory for results.md and results.json.
            #[arg(long)]
            out: std::path::PathBuf,
            /// JSON overrides of the NOPA-family settings, e.g. '{"w_c":0.5,"k":10}'.
            #[arg(long, default_value = "{}")]
            options: String,
            /// Which fixed set: validation (tune on it) or test (run once for the tables).
            #[arg(long, default_value = "test", value_parser = parse_split)]
            set: nopa::eval::testset::Split,
            /// Play only shard i of n (jobs whose index is i modulo n), e.g. 2/8 as one task
            /// of a job array; it writes runs.json for `owah eval-merge`.
            #[arg(long, value_parser = parse_shard)]
            shard: Option<(usize, usize)>,
            /// Who plays the main agent, alone and helped: planner (the built-in planner), or a noisy stand-in
            /// for a person (docs/mains.md): boltzmann[:T], distracted[:p], human[:T,p].
            #[arg(long, default_value = "planner", value_parser = parse_main)]
            main: nopa::rollout::MainKind,
        },
        /// Merge the runs.json of the shards of one evaluation into the same tables as one run.
        EvalMerge {
            /// The shards' output directories.
            #[arg(required = true)]
            dirs: Vec<std::path::PathBuf>,
            #[arg(long)]
            out: std::path::PathBuf,
        },
        /// Generate GPN training data: main-agent-alone episodes on training apartments.
        GenData {
            #[arg(long, default_value_t = 6000)]
            episodes: u64,
            #[arg(long)]
            out: std::path::PathBuf,
        },
        /// Train the GPN (large on all episodes, small GPN-S on the first 300).
        TrainGpn {
            #[arg(long)]
            data: std::path::PathBuf,
            /// Output weights; GPN-S goes next to it with `-s` before the extension.
            #[arg(long)]
            out: std::path::PathBuf,
            /// paper (d 100, h 128) or compact (d 16, h 16).
            #[arg(long, default_value = "paper")]
            arch: String,
            #[arg(long, default_value_t = 10)]
            epochs: usize,
            #[arg(long, default_value_t = 0)]
            seed: u64,
            /// Time budget per model, seconds.
            #[arg(long, default_value_t = 420.0)]
            max_seconds: f64,
            /// Training samples per epoch (random, without replacement).
            #[arg(long, default_value_t = 30_000)]
            samples_per_epoch: usize,
            /// Save f32 instead of f16.
            #[arg(long)]
            f32: bool,
            /// Train only the large model.
            #[arg(long)]
            no_small: bool,
        },
        /// Goal-inference precision/recall/F1 over normalized time on the test set.
        GpnEval {
            /// name=weights.safetensors pairs, comma-separated (e.g. gpn=a.st,gpn_s=b.st).
            #[arg(long, default_value = "gpn=assets/gpn.safetensors,gpn_s=assets/gpn-s.safetensors")]
            models: String,
            #[arg(long, default_value_t = 20)]
            k: usize,
            /// Where to write the SVG plot and the JSON table.
            #[arg(long, default_value = "docs")]
            out: std::path::PathBuf,
        },
        /// Rebuild a fixed set's list (data/test_set.json, data/validation_set.json) and print it.
        TestSet {
            /// test or validation.
            #[arg(long, default_value = "test", value_parser = parse_split)]
            set: nopa::eval::testset::Split,
        },
        /// Benchmarks: medians and p99 over repeated batches.
        Bench {
            #[arg(long)]
            json: bool,
        },
        /// Import a VirtualHome environment graph JSON and summarise it.
        ImportVh {
            file: std::path::PathBuf,
            /// Print the imported scene and state as JSON instead of a summary.
            #[arg(long)]
            json: bool,
        },
        /// Human-study protocols (see the README's "Run a study").
        Protocol {
            #[command(subcommand)]
            cmd: ProtocolCmd,
        },
        /// Analyse exported study data (CSV or JSON files of many participants): per
        /// condition speedup ± SE against the same episode's alone trials, success, answers,
        /// the planner-main speedups on the same episodes, NOPA's paired human-vs-planner
        /// t-test; writes DIR/analysis.json, analysis.md and fig4d.svg.
        Analyze {
            #[arg(required = true)]
            data: Vec<std::path::PathBuf>,
            #[arg(long)]
            out: std::path::PathBuf,
            /// The study's protocol: the repeats rule, the number of test trials, the questions'
            /// `after` and each condition's helper options for the planner runs.
            #[arg(long)]
            protocol: Option<std::path::PathBuf>,
            /// Skip the planner runs (and the paired test).
            #[arg(long)]
            no_planner: bool,
        },
        /// A study's collector: serves the built site (--site) and stores each row POSTed to
        /// /collect once by its row_id in SQLite (--db), committed before the answer; a row
        /// that comes again with another body is kept aside (conflicts). Balanced assignment:
        /// POST /assign, /assign/done. GET /collect/status counts. The first line printed is
        /// `listening on http://HOST:PORT/`. With --export FILE (.json or .csv): writes every
        /// stored row for `owah analyze` and stops.
        Collect {
            /// The SQLite database (created when serving, if missing).
            #[arg(long)]
            db: std::path::PathBuf,
            /// The built site to serve (npm run build).
            #[arg(long, default_value = "dist", conflicts_with = "export")]
            site: std::path::PathBuf,
            #[arg(long, default_value = "127.0.0.1", conflicts_with = "export")]
            host: String,
            /// 0 picks a free port.
            #[arg(long, default_value_t = 8090, conflicts_with = "export")]
            port: u16,
            /// An origin whose pages may POST here (CORS), exactly as the browser sends it,
            /// e.g. http://127.0.0.1:5173; repeat for several.
            #[arg(long = "allow-origin", value_name = "ORIGIN", conflicts_with = "export")]
            allow_origin: Vec<String>,
            /// Write every stored row to FILE (.json: rows as `owah analyze` reads them; .csv)
            /// and print a summary with the conflicts, instead of serving.
            #[arg(long, value_name = "FILE")]
            export: Option<std::path::PathBuf>,
        },
        /// Generate a procedural apartment and print it as JSON.
        GenApartment {
            #[arg(long, default_value_t = 0)]
            seed: u64,
            /// grid, row or ell (default: chosen by the seed).
            #[arg(long)]
            layout: Option<String>,
            #[arg(long)]
            name: Option<String>,
        },
    }

    #[derive(Subcommand)]
    enum ProtocolCmd {
        /// Validate a protocol file; the error names the field and why. With `--site`, also
        /// that the built study page's Content-Security-Policy lets it reach every collector.
        Check {
            file: std::path::PathBuf,
            /// The built site (dist): its experiment/index.html's connect-src is checked.
            #[arg(long)]
            site: Option<std::path::PathBuf>,
            /// The origin the site is served from (default: collectors given as paths only count as its own).
            #[arg(long)]
            origin: Option<String>,
        },
    }

    /// One helper of the registry, or all of them.
    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Pick {
        All,
        One(HelperKind),
    }

    const PICKS: [Pick; 13] = {
        let mut out = [Pick::All; 13];
        let mut i = 0;
        while i < 12 {
            out[i + 1] = Pick::One(HelperKind::ALL[i]);
            i += 1;
        }
        out
    };

    impl clap::ValueEnum for Pick {
        fn value_variants<'a>() -> &'a [Self] {
            &PICKS
        }
        fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
            match self {
                Pick::All => Some(clap::builder::PossibleValue::new("all").help("every helper")),
                Pick::One(k) => k.to_possible_value(),
            }
        }
    }

    fn parse_shard(s: &str) -> Result<(usize, usize), String> {
        let bad = || format!("--shard {s}: use i/n with 1 ≤ i ≤ n, e.g. 2/8");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if i == 0 || n == 0 || i > n {
            return Err(bad());
        }
        Ok((i, n))
    }

    /// Writes runs.json, results.json, results.md and the figures of a complete evaluation.
    fn write_results(raw: &nopa::eval::evaluate::RawRuns, out: &std::path::Path) -> Result<String, String> {
        let res = nopa::eval::evaluate::summarise_runs(raw)?;
        let md = nopa::eval::evaluate::markdown(&res);
        let runs = serde_json::to_string(raw).map_err(|e| e.to_string())?;
        let results = serde_json::to_string_pretty(&res).map_err(|e| e.to_string())?;
        std::fs::create_dir_all(out)
            .and_then(|_| std::fs::write(out.join("results.md"), &md))
            .and_then(|_| std::fs::write(out.join("results.json"), results))
            .and_then(|_| std::fs::write(out.join("runs.json"), runs))
            .and_then(|_| std::fs::write(out.join("speedup.svg"), nopa::eval::plots::speedup_bars(&res)))
            .and_then(|_| if res.f1_curves.is_empty() { Ok(()) } else { std::fs::write(out.join("f1.svg"), nopa::eval::plots::f1_lines(&res)) })
            .map_err(|e| format!("cannot write to {}: {e}", out.display()))?;
        Ok(md)
    }

    /// `MainKind::parse`, refusing `external`: nothing on the command line chooses its actions.
    fn parse_main(s: &str) -> Result<nopa::rollout::MainKind, String> {
        let k = nopa::rollout::MainKind::parse(s)?;
        if !k.autonomous() {
            return Err(format!("main agent '{s}' needs a visitor or a script to choose its actions; use {}", nopa::rollout::MainKind::FORMS.replace("external, ", "")));
        }
        Ok(k)
    }

    fn parse_split(s: &str) -> Result<nopa::eval::testset::Split, String> {
        nopa::eval::testset::Split::parse(s)
    }

    fn parse_task(s: &str) -> Result<TaskType, String> {
        TaskType::parse(s).ok_or_else(|| TaskType::unknown(s))
    }

    fn fail(msg: impl std::fmt::Display) -> ExitCode {
        eprintln!("owah: {msg}");
        ExitCode::from(2)
    }

    pub fn main() -> ExitCode {
        let cli = Cli::parse();
        match cli.cmd {
            Cmd::Goals { summary } => {
                let mut by_task = serde_json::Map::new();
                let mut total = 0;
                let mut all = Vec::new();
                for t in TaskType::ALL {
                    let g = enumerate(t);
                    total += g.len();
                    by_task.insert(t.name().into(), g.len().into());
                    all.push(serde_json::json!({"task": t.name(), "goals": g}));
                }
                let out = if summary {
                    serde_json::json!({"total": total, "by_task": by_task})
                } else {
                    serde_json::json!({"total": total, "by_task": by_task, "goals": all})
                };
                println!("{out}");
                ExitCode::SUCCESS
            }
            Cmd::Apartments { json } => {
                let mut rows = Vec::new();
                for id in 0..canonical::COUNT {
                    let a = match canonical::canonical(id) {
                        Ok(a) => a,
                        Err(e) => return fail(e),
                    };
                    rows.push(serde_json::json!({
                        "id": id, "name": a.name(), "split": canonical::split(id),
                        "rooms": a.rooms().iter().map(|r| r.kind.name()).collect::<Vec<_>>(),
                        "doors": a.doors().len(), "furniture": a.furniture().len(),
                        "size_m": [a.bounds().width(), a.bounds().height()],
                    }));
                }
                if json {
                    println!("{}", serde_json::Value::Array(rows));
                } else {
                    println!("{:<3} {:<14} {:<6} {:>5} {:>9}  size (m)", "id", "name", "split", "doors", "furniture");
                    for r in rows {
                        println!(
                            "{:<3} {:<14} {:<6} {:>5} {:>9}  {:.1} x {:.1}",
                            r["id"].as_u64().unwrap_or(0), r["name"].as_str().unwrap_or(""), r["split"].as_str().unwrap_or(""),
                            r["doors"].as_u64().unwrap_or(0), r["furniture"].as_u64().unwrap_or(0), r["size_m"][0].as_f64().unwrap_or(0.0), r["size_m"][1].as_f64().unwrap_or(0.0)
                        );
                    }
                }
                ExitCode::SUCCESS
            }
            Cmd::EpisodeSample { apartment, task: t, seed } => {
                match Episode::canonical(apartment, t, seed) {
                    Ok(ep) => {
                        println!("{}", serde_json::to_string_pretty(&ep).unwrap_or_default());
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(e),
                }
            }
            Cmd::EvalMerge { dirs, out } => {
                let mut parts = Vec::new();
                for d in &dirs {
                    let f = d.join("runs.json");
                    let text = match std::fs::read_to_string(&f) {
                        Ok(t) => t,
                        Err(e) => return fail(format!("cannot read {}: {e}", f.display())),
                    };
                    match serde_json::from_str::<nopa::eval::evaluate::RawRuns>(&text) {
                        Ok(r) => parts.push(r),
                        Err(e) => return fail(format!("{}: not the runs of an evaluation: {e}", f.display())),
                    }
                }
                match nopa::eval::evaluate::merge(&parts).and_then(|raw| write_results(&raw, &out).map(|md| (raw, md))) {
                    Ok((raw, md)) => {
                        println!("{md}");
                        eprintln!("owah: merged {} shards, {} runs → {}", parts.len(), raw.cells.len(), out.display());
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(e),
                }
            }
            Cmd::Eval { helpers, episodes, runs, helper_speed, out, options, set: split, shard, main } => {
                let options = match nopa::agents::HelperOptions::from_json(&options) {
                    Ok(o) => o,
                    Err(e) => return fail(e),
                };
                let kinds: Vec<HelperKind> = if helpers.contains(&Pick::All) {
                    HelperKind::ALL.to_vec()
                } else {
                    helpers.iter().filter_map(|p| if let Pick::One(k) = p { Some(*k) } else { None }).collect()
                };
                let ignored: Vec<&str> = kinds.iter().filter(|k| options.check_for(**k).is_err()).map(|k| k.key()).collect();
                if !options.set_keys().is_empty() && !ignored.is_empty() {
                    eprintln!("owah: note: --options apply only where a helper takes them; not to {}", ignored.join(", "));
                }
                if !(helper_speed.is_finite() && helper_speed > 0.0) {
                    return fail("--helper-speed must be a positive number of metres per step");
                }
                let set = match nopa::eval::testset::load_split(split) {
                    Ok(s) => s,
                    Err(e) => return fail(e),
                };
                let set = &set[..episodes.min(set.len())];
                let total = (set.len() * (kinds.iter().filter(|k| **k != nopa::agents::HelperKind::None).count() + 1)) as u64 * runs as u64;
                let bar = indicatif::ProgressBar::new(total);
                bar.set_style(
                    indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs, eta {eta}")
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                let cfg = nopa::eval::RunConfig { helper_speed, record: false, options, main, ..Default::default() };
                let raw = match nopa::eval::evaluate::play(split, set, &kinds, runs, &cfg, shard, &|| bar.inc(1)) {
                    Ok(r) => r,
                    Err(e) => return fail(e),
                };
                bar.finish_and_clear();
                if let Some((i, n)) = shard {
                    let json = serde_json::to_string(&raw).map_err(|e| e.to_string());
                    return match json.and_then(|j| {
                        std::fs::create_dir_all(&out).and_then(|_| std::fs::write(out.join("runs.json"), j)).map_err(|e| format!("cannot write to {}: {e}", out.display()))
                    }) {
                        Ok(()) => {
                            eprintln!("owah: shard {i}/{n}: {} runs → {}/runs.json; merge all shards with owah eval-merge", raw.cells.len(), out.display());
                            ExitCode::SUCCESS
                        }
                        Err(e) => fail(e),
                    };
                }
                match write_results(&raw, &out) {
                    Ok(md) => {
                        println!("{md}");
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(e),
                }
            }
            Cmd::GenData { episodes, out } => super::gpncli::gen_data(episodes, &out),
            Cmd::TrainGpn { data, out, arch, epochs, seed, max_seconds, samples_per_epoch, f32, no_small } => {
                super::gpncli::train_gpn(&data, &out, &arch, epochs, seed, max_seconds, samples_per_epoch, !f32, !no_small)
            }
            Cmd::GpnEval { models, k, out } => super::gpncli::gpn_eval(&models, k, &out),
            Cmd::TestSet { set } => match serde_json::to_string_pretty(&nopa::eval::testset::build_split(set)) {
                Ok(j) => {
                    println!("{j}");
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            },
            Cmd::Run { episode, set: split, apartment, task, helper: h, seed, json, helper_speed, options, main } => {
                let options = match nopa::agents::HelperOptions::from_json(&options) {
                    Ok(o) => o,
                    Err(e) => return fail(e),
                };
                let (entry, ep) = match (episode, apartment, task) {
                    (Some(id), _, _) => {
                        let set = match nopa::eval::testset::load_split(split) {
                            Ok(s) => s,
                            Err(e) => return fail(e),
                        };
                        let Some((entry, ep)) = set.into_iter().find(|(t, _)| t.id == id) else {
                            return fail(format!("no {} episode {id}: ids are 0–99", split.name()));
                        };
                        (serde_json::to_value(&entry).unwrap_or_default(), ep)
                    }
                    (None, Some(a), Some(t)) => {
                        let ep = match Episode::canonical(a, t, seed) {
                            Ok(ep) => ep,
                            Err(e) => return fail(e),
                        };
                        (serde_json::json!({"apartment": a, "task": t.name(), "seed": seed}), ep)
                    }
                    _ => return fail("give --episode, or --apartment and --task"),
                };
                let t0 = std::time::Instant::now();
                let cfg = nopa::eval::RunConfig { helper_speed, record: json, options, main, ..Default::default() };
                let traj = match nopa::eval::run_episode(&ep, h, seed, &cfg) {
                    Ok(t) => t,
                    Err(e) => return fail(e),
                };
                let secs = t0.elapsed().as_secs_f64();
                if json {
                    let hash = nopa::eval::trajectory_hash(&traj);
                    println!("{}", serde_json::json!({"episode": entry, "main": main, "trajectory": traj, "trajectory_hash": hash, "seconds": secs}));
                } else {
                    println!(
                        "episode {entry}: main {main}, helper {h} seed {seed}: {} in {} steps ({} main planner calls, {:.2} s)",
                        if traj.success { "success" } else { "FAILED" }, traj.length, traj.main_planner_calls, secs
                    );
                }
                ExitCode::SUCCESS
            }
            Cmd::Bench { json } => {
                let mut figs = nopa::bench::world();
                match nopa::bench::planner() {
                    Ok(f) => figs.extend(f),
                    Err(e) => return fail(e),
                }
                if json {
                    let m: serde_json::Map<String, serde_json::Value> = figs
                        .iter()
                        .map(|f| (f.name.to_string(), serde_json::json!({"median": f.median, "p99": f.p99, "unit": f.unit})))
                        .collect();
                    println!("{}", serde_json::Value::Object(m));
                } else {
                    println!("{:<24} {:>12} {:>12}  unit", "figure", "median", "p99");
                    for f in figs {
                        println!("{:<24} {:>12.1} {:>12.1}  {}", f.name, f.median, f.p99, f.unit);
                    }
                }
                ExitCode::SUCCESS
            }
            Cmd::ImportVh { file, json } => {
                let text = match std::fs::read_to_string(&file) {
                    Ok(t) => t,
                    Err(e) => return fail(format!("cannot read {}: {e}", file.display())),
                };
                match nopa::world::vh::import_vh(&text) {
                    Ok(imp) if json => {
                        println!("{}", serde_json::json!({"scene": imp.scene, "state": imp.state, "report": imp.report}));
                        ExitCode::SUCCESS
                    }
                    Ok(imp) => {
                        println!("{}", serde_json::to_string_pretty(&imp.report).unwrap_or_default());
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(format!("{}: {e}", file.display())),
                }
            }
            Cmd::Protocol { cmd: ProtocolCmd::Check { file, site, origin } } => {
                let text = match std::fs::read_to_string(&file) {
                    Ok(t) => t,
                    Err(e) => return fail(format!("cannot read {}: {e}", file.display())),
                };
                match nopa::study::Protocol::parse(&text) {
                    Ok(p) => {
                        println!(
                            "{}: valid ({}, study {}: {} conditions, {} episodes, {} trials per participant{})",
                            file.display(), nopa::study::PROTOCOL_FORMAT, p.study_id, p.conditions.len(), p.episodes.len(), p.trials_per_participant,
                            if p.practice.is_some() { " + practice" } else { "" }
                        );
                        for c in &p.conditions {
                            println!("  {}: {}", c.key, c.describe());
                        }
                        println!("{}", p.assignment_note());
                        if let Some(site) = site {
                            let page = site.join("experiment").join("index.html");
                            let Ok(html) = std::fs::read_to_string(&page) else { return fail(format!("cannot read {}: is --site a built site (npm run build)?", page.display())) };
                            let Some(policy) = nopa::study::csp::meta_policy(&html) else { return fail(format!("{}: no Content-Security-Policy meta tag", page.display())) };
                            let blocked = p.blocked_collectors(&policy, origin.as_deref().unwrap_or("(the site's own origin)"));
                            if !blocked.is_empty() {
                                return fail(format!(
                                    "{}: the built study page would block {}. Rebuild with NOPA_CONNECT_SRC=\"ORIGIN …\" (or put the protocol in examples/protocols/ before building).",
                                    file.display(),
                                    blocked.join("; ")
                                ));
                            }
                            println!("{}: the built study page may reach every collector", site.display());
                        }
                        ExitCode::SUCCESS
                    }
                    Err(e) => fail(format!("{}: {e}", file.display())),
                }
            }
            Cmd::Analyze { data, out, protocol, no_planner } => super::analyze(&data, &out, protocol.as_deref(), !no_planner).map_or_else(fail, |md| {
                println!("{md}");
                ExitCode::SUCCESS
            }),
            Cmd::Collect { db, site, host, port, allow_origin, export } => match export {
                Some(file) => super::collect::export(&db, &file).map_or_else(fail, |summary| {
                    print!("{summary}");
                    ExitCode::SUCCESS
                }),
                None => super::collect::serve(&super::collect::Serve { db, site, host, port, allow_origins: allow_origin }).map_or_else(fail, |()| ExitCode::SUCCESS),
            },
            Cmd::GenApartment { seed, layout, name } => {
                let layout = match layout.as_deref() {
                    None => None,
                    Some("grid") => Some(gen::Layout::Grid),
                    Some("row") => Some(gen::Layout::Row),
                    Some("ell") => Some(gen::Layout::Ell),
                    Some(o) => return fail(format!("unknown layout '{o}': use grid, row or ell")),
                };
                let mut spec = gen::generate(seed, layout).spec().clone();
                if let Some(n) = name {
                    spec.name = n;
                }
                println!("{}", serde_json::to_string_pretty(&spec).unwrap_or_default());
                ExitCode::SUCCESS
            }
        }
    }
}
