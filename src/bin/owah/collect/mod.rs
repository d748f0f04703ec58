//! `owah collect`: the collector a lab runs for a study. It serves the built site, stores
//! each row the pages POST to `/collect` once by its `row_id` in SQLite (committed before
//! the answer), keeps a row that comes again with another body aside, balances assignment
//! (`/assign`, `/assign/done`, the rule of `nopa::study::balance`), and exports the rows as
//! the JSON or CSV that `owah analyze` reads.

mod db;
mod http;
mod routes;
mod site;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Requests handled at once; the database is used by one at a time.
const WORKERS: usize = 4;

pub struct Serve {
    pub db: PathBuf,
    pub site: PathBuf,
    pub host: String,
    pub port: u16,
    pub allow_origins: Vec<String>,
}

/// An origin as a browser sends it: scheme, host and maybe a port, no path.
fn check_origin(o: &str) -> Result<(), String> {
    let rest = o.strip_prefix("http://").or_else(|| o.strip_prefix("https://"));
    match rest {
        Some(host) if !host.is_empty() && !host.contains(['/', '?', '#', ' ']) => Ok(()),
        _ => Err(format!("--allow-origin '{o}': give an exact origin, scheme://host[:port] with no path (e.g. http://127.0.0.1:5173)")),
    }
}

/// Serves until the process is stopped. The first line on stdout is `listening on URL`.
pub fn serve(o: &Serve) -> Result<(), String> {
    for a in &o.allow_origins {
        check_origin(a)?;
    }
    if !o.site.is_dir() {
        return Err(format!("--site {}: no such directory (build the site with `npm run build`, or give --site DIR)", o.site.display()));
    }
    let site = std::fs::canonicalize(&o.site).map_err(|e| format!("--site {}: {e}", o.site.display()))?;
    let store = db::Store::open(&o.db)?;
    let listener = std::net::TcpListener::bind((o.host.as_str(), o.port)).map_err(|e| format!("cannot listen on {}:{}: {e}", o.host, o.port))?;
    let port = listener.local_addr().map_err(|e| e.to_string())?.port();
    let host = if o.host.contains(':') { format!("[{}]", o.host) } else { o.host.clone() };
    let mut out = std::io::stdout();
    let _ = writeln!(out, "listening on http://{host}:{port}/").and_then(|_| out.flush());
    eprintln!("owah collect: site {}, rows into {}; POST /collect, /assign, /assign/done; GET /collect/status", site.display(), o.db.display());
    let app = Arc::new(routes::App { store: std::sync::Mutex::new(store), site, origins: o.allow_origins.clone(), duplicates: Default::default() });
    http::run(listener, WORKERS, Arc::new(move |req: &http::Request| app.handle(req)));
    Err("stopped listening".into())
}

/// Writes every stored row to `file` (.json: an array of rows; .csv) and says what it wrote.
pub fn export(db: &Path, file: &Path) -> Result<String, String> {
    let ext = file.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let csv = match ext.as_deref() {
        Some("csv") => true,
        Some("json") => false,
        _ => return Err(format!("--export {}: the file name must end in .json or .csv", file.display())),
    };
    let store = db::Store::open_existing(db)?;
    let rows = store.rows()?;
    let counts = store.counts()?;
    let conflicts = store.conflicts()?;
    let text = if csv {
        nopa::study::to_csv(&rows)
    } else {
        let lines: Vec<String> = rows.iter().map(serde_json::to_string).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
        if lines.is_empty() {
            "[]\n".to_string()
        } else {
            format!("[\n{}\n]\n", lines.join(",\n"))
        }
    };
    std::fs::write(file, text).map_err(|e| format!("cannot write {}: {e}", file.display()))?;
    let n = |k: u64, one: &str| if k == 1 { format!("1 {one}") } else { format!("{k} {one}s") };
    let mut s = format!("exported {} ({}, {}) to {}\n", n(rows.len() as u64, "row"), n(counts.participants, "participant"), n(counts.sessions, "session"), file.display());
    if conflicts.is_empty() {
        s.push_str("conflicts: 0\n");
    } else {
        s.push_str(&format!("conflicts: {} (another body under a stored row_id; the first is exported, the others are in the conflicts table):\n", conflicts.len()));
        for id in conflicts {
            s.push_str(&format!("  {id}\n"));
        }
    }
    Ok(s)
}
