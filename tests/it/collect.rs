//! `owah collect` end to end: the real binary on a free port, a temporary site and
//! database, HTTP spoken by hand over std::net.

use nopa::agents::HelperKind;
use nopa::study::{row_id, trials_from_csv, Answer, Row, StepRow, TrialRow};
use nopa::world::{Action, Effect, RoomId, Target};
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const SESSION: &str = "k7Hq2mZx";

/// A fresh directory with a small site in `site/` and a file just outside it.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nopa-collect-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("site/sub")).unwrap();
    std::fs::write(dir.join("site/index.html"), "<!doctype html><title>study</title>").unwrap();
    std::fs::write(dir.join("site/worker.js"), "self.onmessage = () => {};").unwrap();
    std::fs::write(dir.join("site/app.wasm"), b"\0asm\x01\0\0\0").unwrap();
    std::fs::write(dir.join("site/sub/index.html"), "<p>sub</p>").unwrap();
    std::fs::write(dir.join("secret.txt"), "outside the site").unwrap();
    dir
}

struct Reply {
    status: u16,
    headers: Vec<(String, String)>,
    body: String,
}

impl Reply {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }
    fn json(&self) -> Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.body))
    }
}

/// One request on a fresh connection; the whole answer (the server closes after it).
fn request(port: u16, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> std::io::Result<Reply> {
    let mut s = TcpStream::connect(("127.0.0.1", port))?;
    s.set_read_timeout(Some(Duration::from_secs(20)))?;
    let mut head = format!("{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n");
    if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("content-length")) && (method == "POST" || !body.is_empty()) {
        head.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    for (k, v) in headers {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    head.push_str("\r\n");
    s.write_all(head.as_bytes())?;
    s.write_all(body)?;
    let mut raw = Vec::new();
    s.read_to_end(&mut raw)?;
    let text = String::from_utf8_lossy(&raw).to_string();
    let (head, body) = text.split_once("\r\n\r\n").ok_or_else(|| std::io::Error::other(format!("no head in {text:?}")))?;
    let mut lines = head.split("\r\n");
    let status = lines.next().and_then(|l| l.split(' ').nth(1)).and_then(|c| c.parse().ok()).ok_or_else(|| std::io::Error::other(format!("no status in {head:?}")))?;
    let headers = lines.filter_map(|l| l.split_once(':')).map(|(k, v)| (k.trim().to_string(), v.trim().to_string())).collect();
    Ok(Reply { status, headers, body: body.to_string() })
}

struct Collector {
    child: Child,
    port: u16,
    log: Arc<Mutex<String>>,
}

fn owah() -> Command {
    Command::new(env!("CARGO_BIN_EXE_owah"))
}

impl Collector {
    fn start(db: &Path, site: &Path, extra: &[&str]) -> Collector {
        let mut child = owah()
            .args(["collect", "--db", db.to_str().unwrap(), "--site", site.to_str().unwrap(), "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let log = Arc::new(Mutex::new(String::new()));
        let (mut err, sink) = (child.stderr.take().unwrap(), log.clone());
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n @ 1..) = err.read(&mut buf) {
                sink.lock().unwrap().push_str(&String::from_utf8_lossy(&buf[..n]));
            }
        });
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut line = String::new();
        out.read_line(&mut line).unwrap();
        let port = line
            .strip_prefix("listening on http://127.0.0.1:")
            .and_then(|r| r.strip_suffix("/\n"))
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("first line {line:?}; stderr: {}", log.lock().unwrap()));
        std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));
        Collector { child, port, log }
    }

    fn send(&self, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> Reply {
        request(self.port, method, path, headers, body).unwrap_or_else(|e| panic!("{method} {path}: {e}"))
    }

    fn post_row(&self, row: &Row) -> Reply {
        self.send("POST", "/collect", &[("Content-Type", "application/json"), ("Idempotency-Key", row.row_id())], serde_json::to_string(row).unwrap().as_bytes())
    }

    fn post_json(&self, path: &str, body: &Value) -> Reply {
        self.send("POST", path, &[("Content-Type", "application/json")], body.to_string().as_bytes())
    }

    fn status(&self) -> Value {
        self.send("GET", "/collect/status", &[], b"").json()
    }

    /// Waits (a little) for `text` on the collector's stderr.
    fn logged(&self, text: &str) -> bool {
        let until = Instant::now() + Duration::from_secs(5);
        while Instant::now() < until {
            if self.log.lock().unwrap().contains(text) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }
}

impl Drop for Collector {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn step(participant: &str, trial_index: u32, step: u32) -> Row {
    Row::Step(StepRow {
        row_id: row_id("s", participant, SESSION, trial_index, Some(step)),
        study: "s".into(), participant: participant.into(), session: SESSION.into(), trial_index, practice: false,
        episode: "test:0".into(), condition: "nopa".into(), helper: HelperKind::Nopa, step,
        main_action: Action::Walktowards { target: Target::Room(RoomId(2)) }, helper_action: Action::Noop,
        main_outcome: Ok(Effect::Walking), helper_outcome: Ok(Effect::Nothing), hash: format!("{step:016x}"),
        time_elapsed: 1200.5 * step as f64, rt: 800.0, resumed: false, away_ms: 0.0, helper_ms: Some(3.5),
        belief_top3: vec![("1 plate on the kitchen table".into(), 0.5)], role: Default::default(),
    })
}

fn trial(participant: &str, trial_index: u32, condition: &str, helper: HelperKind, length: u32) -> TrialRow {
    TrialRow {
        row_id: row_id("s", participant, SESSION, trial_index, None),
        study: "s".into(), participant: participant.into(), session: SESSION.into(), trial_index, practice: false,
        episode: "test:0".into(), condition: condition.into(), helper, length, success: true, max_steps: 250,
        started_at: 1.7e12, time_elapsed: 9000.0, away_ms: 0.0,
        answers: [("helpful".to_string(), Answer::Rating(6)), ("notes".to_string(), Answer::Text("it said \"hi\", then,\nleft".into()))].into(),
        hash: "cd".into(), recording: "{\"format\":\"nopa-recording/1\"}".into(),
        role: Default::default(), main: None, rollout_seed: None, guesses: None,
    }
}

fn export(db: &Path, file: &Path) -> std::process::Output {
    owah().args(["collect", "--db", db.to_str().unwrap(), "--export", file.to_str().unwrap()]).output().unwrap()
}

fn exported_rows(db: &Path, dir: &Path) -> (Vec<Row>, String) {
    let file = dir.join("export.json");
    let out = export(db, &file);
    assert!(out.status.success(), "export failed: {}", String::from_utf8_lossy(&out.stderr));
    (serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap(), String::from_utf8_lossy(&out.stdout).to_string())
}

#[test]
fn rows_are_stored_once_a_conflict_is_kept_aside_and_bad_rows_are_refused() {
    let dir = scratch("rows");
    let db = dir.join("study.sqlite");
    let c = Collector::start(&db, &dir.join("site"), &[]);
    let rows = vec![step("p1", 1, 1), step("p1", 1, 2), step("p1", 1, 3), Row::Trial(trial("p1", 1, "nopa", HelperKind::Nopa, 3))];
    for r in &rows {
        let a = c.post_row(r);
        assert_eq!((a.status, a.json()["stored"].as_str()), (200, Some("new")), "{}", a.body);
    }
    // The same row again, as the page retries it (and once more with other spacing): stored once.
    let again = c.post_row(&rows[1]);
    assert_eq!((again.status, again.json()["stored"].as_str()), (200, Some("duplicate")));
    let pretty = serde_json::to_string_pretty(&rows[1]).unwrap();
    let again = c.send("POST", "/collect", &[("Idempotency-Key", rows[1].row_id())], pretty.as_bytes());
    assert_eq!(again.json()["stored"], "duplicate");
    let s = c.status();
    assert_eq!((s["rows"].as_u64(), s["conflicts"].as_u64(), s["sessions"].as_u64(), s["duplicates"].as_u64()), (Some(4), Some(0), Some(1), Some(2)), "{s}");

    // Another body under a stored key: answered 200 (the page stops retrying), kept aside, logged.
    let Row::Step(mut other) = rows[2].clone() else { unreachable!() };
    other.rt = 1234.0;
    let a = c.post_row(&Row::Step(other));
    assert_eq!((a.status, a.json()["stored"].as_str()), (200, Some("conflict")));
    assert!(c.logged(&format!("conflict: row {}", rows[2].row_id())), "stderr: {}", c.log.lock().unwrap());
    let s = c.status();
    assert_eq!((s["rows"].as_u64(), s["conflicts"].as_u64()), (Some(4), Some(1)));

    // Refused, each with its reason.
    let body = serde_json::to_string(&rows[0]).unwrap();
    let a = c.send("POST", "/collect", &[("Idempotency-Key", "s/p1/other/1/1")], body.as_bytes());
    assert_eq!(a.status, 400);
    assert!(a.body.contains("Idempotency-Key 's/p1/other/1/1' is not the row's row_id"), "{}", a.body);
    let a = c.send("POST", "/collect", &[], body.as_bytes());
    assert!(a.status == 400 && a.body.contains("no Idempotency-Key"), "{}", a.body);
    let a = c.send("POST", "/collect", &[("Idempotency-Key", "x")], b"{\"trial_type\": \"nopa-step\",");
    assert!(a.status == 400 && a.body.contains("not a nopa row"), "{}", a.body);
    let a = c.send("POST", "/collect", &[("Idempotency-Key", "x")], b"{\"trial_type\": \"nopa-mood\"}");
    assert!(a.status == 400 && a.body.contains("unknown variant"), "{}", a.body);
    let Row::Step(mut bad) = step("p1", 1, 4) else { unreachable!() };
    bad.session = "has space".into();
    bad.row_id = "s/p1/has space/1/4".into();
    let a = c.post_row(&Row::Step(bad));
    assert!(a.status == 400 && a.body.contains("session 'has space' is not a session id"), "{}", a.body);
    // A body over 8 MB, announced or sent, gets 413 before it is read; so does a length no
    // one could send, and the collector is still there afterwards.
    for len in ["9000000", "100000000000000", "18446744073709551615"] {
        let a = c.send("POST", "/collect", &[("Content-Length", len), ("Idempotency-Key", "x")], b"");
        assert_eq!(a.status, 413, "Content-Length {len}: {}", a.body);
    }
    let big = vec![b' '; 9 * 1024 * 1024];
    let a = c.send("POST", "/collect", &[("Idempotency-Key", "x")], &big);
    assert_eq!(a.status, 413);
    assert_eq!(c.send("GET", "/collect", &[], b"").status, 405);
    let s = c.status();
    assert_eq!((s["rows"].as_u64(), s["conflicts"].as_u64()), (Some(4), Some(1)));

    // The export has each row once, with its first body, and names the conflict.
    let (got, summary) = exported_rows(&db, &dir);
    assert_eq!(got, rows);
    assert!(summary.contains("exported 4 rows (1 participant, 1 session)"), "{summary}");
    assert!(summary.contains("conflicts: 1") && summary.contains(rows[2].row_id()), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_acknowledged_row_survives_a_sigkill_exactly_once() {
    let dir = scratch("kill");
    let db = dir.join("study.sqlite");
    let site = dir.join("site");
    let rows: Vec<Row> = (1..=200).map(|k| step("p7", 1 + k / 50, k)).collect();
    let c = Collector::start(&db, &site, &[]);
    // Rows go in one after another until the collector is killed mid-study.
    let acked = Arc::new(Mutex::new(Vec::<String>::new()));
    let sender = {
        let (rows, acked, port) = (rows.clone(), acked.clone(), c.port);
        std::thread::spawn(move || {
            for r in &rows {
                let body = serde_json::to_string(r).unwrap();
                match request(port, "POST", "/collect", &[("Idempotency-Key", r.row_id())], body.as_bytes()) {
                    Ok(a) if a.status == 200 => acked.lock().unwrap().push(r.row_id().to_string()),
                    _ => return,
                }
            }
        })
    };
    let until = Instant::now() + Duration::from_secs(30);
    while acked.lock().unwrap().len() < 20 && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(2));
    }
    drop(c); // SIGKILL (Child::kill on Unix), then wait
    sender.join().unwrap();
    let acked = acked.lock().unwrap().clone();
    assert!(acked.len() >= 20 && acked.len() < rows.len(), "{} rows acknowledged before the kill", acked.len());

    // Restarted on the same database: every acknowledged row is there.
    let c = Collector::start(&db, &site, &[]);
    assert!(c.status()["rows"].as_u64().unwrap() >= acked.len() as u64);
    // The page sends what it has no acknowledgement for, and some acknowledged rows again.
    let n = acked.len();
    for r in rows.iter().skip(n - 5) {
        assert_eq!(c.post_row(r).status, 200);
    }
    let (got, _) = exported_rows(&db, &dir);
    let ids: Vec<&str> = got.iter().map(Row::row_id).collect();
    let unique: std::collections::BTreeSet<&str> = ids.iter().copied().collect();
    assert_eq!(unique.len(), ids.len(), "a row twice");
    assert_eq!(got.len(), rows.len());
    for r in &rows {
        assert!(got.contains(r), "{} missing or changed", r.row_id());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn assign(c: &Collector, study: &str, participant: &str, session: &str, slots: u32, cutoff: u32) -> Value {
    let a = c.post_json("/assign", &json!({"study": study, "participant": participant, "session": session, "slots": slots, "cutoff_minutes": cutoff}));
    assert_eq!(a.status, 200, "{}", a.body);
    a.json()
}

fn session(k: usize) -> String {
    format!("session-{k:04}")
}

fn now_ms() -> i64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_millis() as i64
}

#[test]
fn assign_balances_slots_repeats_the_answer_and_lists_other_sessions() {
    let dir = scratch("assign");
    let c = Collector::start(&dir.join("study.sqlite"), &dir.join("site"), &[]);
    let before = now_ms();
    let slots: Vec<u64> = (0..8).map(|k| assign(&c, "s", &format!("p{k}"), &session(k), 4, 30)["slot"].as_u64().unwrap()).collect();
    assert_eq!(slots, vec![0, 1, 2, 3, 0, 1, 2, 3]);
    // The same session again: the same slot and start, no second entry.
    let first = assign(&c, "s", "p2", &session(2), 4, 30);
    let again = assign(&c, "s", "p2", &session(2), 4, 30);
    assert_eq!((first["slot"].as_u64(), &first["started_at"]), (Some(2), &again["started_at"]));
    let started = first["started_at"].as_i64().unwrap();
    assert!((before..=now_ms()).contains(&started), "started_at {started}");
    assert_eq!(c.status()["assignments"].as_u64(), Some(8));
    assert_eq!(first["others"], json!([]));

    // A second session of p0 lists the first; complete once /assign/done says so.
    let second = assign(&c, "s", "p0", "second-session", 4, 30);
    assert_eq!(second["others"], json!([{"session": session(0), "complete": false}]));
    let done = json!({"study": "s", "participant": "p0", "session": session(0)});
    assert_eq!(c.post_json("/assign/done", &done).status, 200);
    assert_eq!(c.post_json("/assign/done", &done).status, 200, "done twice is fine");
    let second = assign(&c, "s", "p0", "second-session", 4, 30);
    assert_eq!(second["others"], json!([{"session": session(0), "complete": true}]));
    let a = c.post_json("/assign/done", &json!({"study": "s", "participant": "p0", "session": "never-assigned"}));
    assert_eq!(a.status, 404, "{}", a.body);

    // With the protocol's repeats rule, a session the rule would not count gets no slot and
    // holds none: p0 completed elsewhere; p1 has one under way and the rule excludes repeats.
    let count = c.status()["assignments"].as_u64().unwrap();
    let ask = |p: &str, s: &str, repeats: &str| c.post_json("/assign", &json!({"study": "s", "participant": p, "session": s, "slots": 4, "repeats": repeats})).json();
    let late = ask("p0", "third-session", "first_complete");
    assert_eq!((&late["slot"], &late["started_at"]), (&Value::Null, &Value::Null), "{late}");
    assert_eq!(late["others"], json!([{"session": session(0), "complete": true}, {"session": "second-session", "complete": false}]));
    assert_eq!(ask("p1", "another-one", "exclude")["slot"], Value::Null);
    assert_eq!(c.status()["assignments"].as_u64(), Some(count), "a refused session is not recorded");
    // first_complete lets a second start in while the first is unfinished; it is recorded.
    assert!(ask("p1", "another-one", "first_complete")["slot"].is_u64());
    assert_eq!(c.status()["assignments"].as_u64(), Some(count + 1));
    let bad = c.post_json("/assign", &json!({"study": "s", "participant": "p5", "session": session(5), "slots": 4, "repeats": "never"}));
    assert!(bad.status == 400 && bad.body.contains("repeats: \"never\""), "{}", bad.body);

    // The cut-off comes from the request: with 0 minutes an incomplete session holds no slot,
    // so everyone gets slot 0 until one completes.
    let quick: Vec<u64> = (0..3).map(|k| assign(&c, "quick", &format!("q{k}"), &session(k), 4, 0)["slot"].as_u64().unwrap()).collect();
    assert_eq!(quick, vec![0, 0, 0]);
    assert_eq!(c.post_json("/assign/done", &json!({"study": "quick", "participant": "q1", "session": session(1)})).status, 200);
    assert_eq!(assign(&c, "quick", "q3", &session(3), 4, 0)["slot"], 1);

    // Participants arriving at once are counted one after another.
    let port = c.port;
    let got: Vec<u64> = (0..8)
        .map(|k| {
            std::thread::spawn(move || {
                let body = json!({"study": "rush", "participant": format!("r{k}"), "session": session(k), "slots": 4, "cutoff_minutes": 30}).to_string();
                request(port, "POST", "/assign", &[], body.as_bytes()).unwrap().json()["slot"].as_u64().unwrap()
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|t| t.join().unwrap())
        .collect();
    let mut got = got;
    got.sort();
    assert_eq!(got, vec![0, 0, 1, 1, 2, 2, 3, 3]);

    // Malformed bodies name the field.
    for (body, field) in [
        (json!({"study": "s", "participant": "p9", "session": session(9), "cutoff_minutes": 30}), "slots: missing"),
        (json!({"study": "s", "participant": "p9", "session": session(9), "slots": "4"}), "slots: \"4\" is not a whole number"),
        (json!({"study": "s", "participant": "p9", "session": session(9), "slots": 0}), "slots: 0 is not a whole number"),
        (json!({"study": "s", "participant": "p9", "session": "short", "slots": 4}), "session: 'short' is not a session id"),
        (json!({"study": "s", "participant": "a b", "session": session(9), "slots": 4}), "participant:"),
        (json!({"participant": "p9", "session": session(9), "slots": 4}), "study: missing"),
        (json!({"study": "s", "participant": "p9", "session": session(9), "slots": 4, "cutoff": 3}), "unknown field 'cutoff'"),
        (json!(["s"]), "not a JSON object"),
    ] {
        let a = c.post_json("/assign", &body);
        assert!(a.status == 400 && a.body.contains(field), "{body}: {} {}", a.status, a.body);
    }
    let a = c.send("POST", "/assign", &[], b"slots=4");
    assert!(a.status == 400 && a.body.contains("not JSON"), "{}", a.body);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_site_is_served_as_serve_mjs_serves_it() {
    let dir = scratch("site");
    let c = Collector::start(&dir.join("study.sqlite"), &dir.join("site"), &[]);
    let index = std::fs::read_to_string(dir.join("site/index.html")).unwrap();
    let a = c.send("GET", "/index.html", &[], b"");
    assert_eq!((a.status, a.body.as_str()), (200, index.as_str()));
    assert_eq!(a.header("Content-Type"), Some("text/html; charset=utf-8"));
    assert_eq!(a.header("Cache-Control"), Some("no-cache"));
    assert_eq!(a.header("X-Content-Type-Options"), Some("nosniff"));
    assert_eq!(a.header("Content-Length"), Some(index.len().to_string().as_str()));
    assert_eq!(a.header("Content-Security-Policy"), None);
    for path in ["/", "/index.html?x=1", "/./index.html", "/sub/../index.html", "/%69ndex.html"] {
        assert_eq!(c.send("GET", path, &[], b"").body, index, "{path}");
    }
    for path in ["/sub", "/sub/"] {
        assert_eq!(c.send("GET", path, &[], b"").body, "<p>sub</p>", "{path}");
    }
    let head = c.send("HEAD", "/index.html", &[], b"");
    assert_eq!((head.status, head.body.as_str(), head.header("Content-Length")), (200, "", Some(index.len().to_string().as_str())));
    let w = c.send("GET", "/worker.js", &[], b"");
    assert_eq!(w.header("Content-Type"), Some("text/javascript; charset=utf-8"));
    assert_eq!(w.header("Content-Security-Policy"), Some("default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; connect-src 'self'; object-src 'none'"));
    assert_eq!(c.send("GET", "/app.wasm", &[], b"").header("Content-Type"), Some("application/wasm"));
    // Nothing outside the site, however the way up is spelled.
    for path in ["/../secret.txt", "/..%2fsecret.txt", "/%2e%2e/secret.txt", "/sub/../../secret.txt", "/missing.html", "/%zz", "/index.html%00"] {
        let a = c.send("GET", path, &[], b"");
        assert_eq!((a.status, a.body.as_str(), a.header("Content-Type")), (404, "not found\n", Some("text/plain; charset=utf-8")), "{path}");
    }
    let a = c.send("PUT", "/index.html", &[], b"x");
    assert_eq!((a.status, a.header("Allow")), (405, Some("GET, HEAD")));
    drop(c);

    // No site: a clear error at the start.
    let out = owah().args(["collect", "--db", dir.join("other.sqlite").to_str().unwrap(), "--site", dir.join("nowhere").to_str().unwrap(), "--port", "0"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nowhere: no such directory"), "{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cors_answers_the_allowed_origin_only() {
    let dir = scratch("cors");
    let ok = "http://127.0.0.1:5173";
    let c = Collector::start(&dir.join("study.sqlite"), &dir.join("site"), &["--allow-origin", ok, "--allow-origin", "https://study.example"]);
    let preflight = |origin: &str, path: &str| {
        c.send("OPTIONS", path, &[("Origin", origin), ("Access-Control-Request-Method", "POST"), ("Access-Control-Request-Headers", "content-type,idempotency-key")], b"")
    };
    for path in ["/collect", "/assign", "/assign/done"] {
        let a = preflight(ok, path);
        assert!((200..300).contains(&a.status), "{path}: {}", a.status);
        assert_eq!(a.header("Access-Control-Allow-Origin"), Some(ok), "{path}");
        assert_eq!(a.header("Access-Control-Allow-Methods"), Some("POST"));
        assert_eq!(a.header("Access-Control-Allow-Headers"), Some("Content-Type, Idempotency-Key"));
        assert_eq!(a.header("Vary"), Some("Origin"));
        let other = preflight("http://evil.example", path);
        for h in ["Access-Control-Allow-Origin", "Access-Control-Allow-Methods", "Access-Control-Allow-Headers"] {
            assert_eq!(other.header(h), None, "{path}: {h}");
        }
    }
    let r = step("p1", 1, 1);
    let body = serde_json::to_string(&r).unwrap();
    let a = c.send("POST", "/collect", &[("Origin", ok), ("Idempotency-Key", r.row_id())], body.as_bytes());
    assert_eq!((a.status, a.header("Access-Control-Allow-Origin"), a.header("Vary")), (200, Some(ok), Some("Origin")));
    let a = c.send("POST", "/collect", &[("Origin", "http://evil.example"), ("Idempotency-Key", r.row_id())], body.as_bytes());
    assert_eq!(a.header("Access-Control-Allow-Origin"), None);
    let a = c.send("POST", "/collect", &[("Origin", ok), ("Idempotency-Key", "wrong")], body.as_bytes());
    assert_eq!((a.status, a.header("Access-Control-Allow-Origin")), (400, Some(ok)), "the page can read why");
    drop(c);
    let out = owah().args(["collect", "--db", dir.join("x.sqlite").to_str().unwrap(), "--site", dir.join("site").to_str().unwrap(), "--allow-origin", "http://a.example/"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--allow-origin 'http://a.example/'"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_exports_are_what_owah_analyze_and_the_csv_reader_read() {
    let dir = scratch("export");
    let db = dir.join("study.sqlite");
    let c = Collector::start(&db, &dir.join("site"), &[]);
    let (alone, helped) = (trial("p1", 1, "alone", HelperKind::None, 40), trial("p1", 2, "nopa", HelperKind::Nopa, 30));
    for r in [step("p1", 1, 1), Row::Trial(alone.clone()), step("p1", 2, 1), Row::Trial(helped.clone())] {
        assert_eq!(c.post_row(&r).status, 200);
    }
    drop(c);

    let json_file = dir.join("rows.json");
    let out = export(&db, &json_file);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("exported 4 rows (1 participant, 1 session)") && summary.contains("conflicts: 0"), "{summary}");
    let results = dir.join("analysis");
    let run = owah().args(["analyze", json_file.to_str().unwrap(), "--no-planner", "--out", results.to_str().unwrap()]).output().unwrap();
    assert!(run.status.success(), "owah analyze: {}", String::from_utf8_lossy(&run.stderr));
    let a: Value = serde_json::from_str(&std::fs::read_to_string(results.join("analysis.json")).unwrap()).unwrap();
    assert_eq!((a["trials"].as_u64(), a["alone"].as_str()), (Some(2), Some("alone")));
    // 40 steps alone, 30 helped: speedup 40/30 − 1.
    assert!((a["conditions"]["nopa"]["speedup"]["mean"].as_f64().unwrap() - (40.0 / 30.0 - 1.0)).abs() < 1e-9, "{a}");

    let csv_file = dir.join("rows.CSV");
    let out = export(&db, &csv_file);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(trials_from_csv(&std::fs::read_to_string(&csv_file).unwrap()).unwrap(), vec![alone, helped]);

    // Errors, not panics: no database, not a database, an unknown extension.
    for (db, file, says) in [
        (dir.join("missing.sqlite"), dir.join("x.json"), "no database at"),
        (json_file.clone(), dir.join("x.json"), "not a database of owah collect"),
        (db.clone(), dir.join("x.txt"), "must end in .json or .csv"),
    ] {
        let out = export(&db, &file);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(says) && !err.contains("panicked"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn silent_and_half_sent_requests_hold_up_no_one() {
    let dir = scratch("slow");
    let c = Collector::start(&dir.join("study.sqlite"), &dir.join("site"), &[]);
    // More idle connections than workers (a browser's preconnects, a participant's lost
    // wifi), half a head, half a body: the next participant is still answered at once.
    let mut idle = Vec::new();
    for k in 0..12 {
        let mut s = TcpStream::connect(("127.0.0.1", c.port)).unwrap();
        match k % 3 {
            0 => {}
            1 => s.write_all(b"POST /collect HTTP/1.1\r\nHost: x\r\n").unwrap(),
            _ => s.write_all(b"POST /collect HTTP/1.1\r\nHost: x\r\nContent-Length: 5000\r\nIdempotency-Key: x\r\n\r\n{\"trial_").unwrap(),
        }
        idle.push(s);
    }
    std::thread::sleep(Duration::from_millis(100));
    let t0 = Instant::now();
    let r = step("p1", 1, 1);
    assert_eq!(c.post_row(&r).json()["stored"], "new");
    assert_eq!(c.send("GET", "/", &[], b"").status, 200);
    assert!(t0.elapsed() < Duration::from_secs(2), "answered after {:?}", t0.elapsed());
    // A garbled head is a 400, not silence.
    let mut s = TcpStream::connect(("127.0.0.1", c.port)).unwrap();
    s.write_all(b"NOT HTTP AT ALL\r\n\r\n").unwrap();
    let mut answer = String::new();
    s.read_to_string(&mut answer).unwrap();
    assert!(answer.starts_with("HTTP/1.1 400 "), "{answer:?}");
    drop(idle);
    let _ = std::fs::remove_dir_all(&dir);
}
