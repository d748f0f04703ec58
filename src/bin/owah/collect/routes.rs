//! What each request gets: `POST /collect` (a row), `POST /assign` and `/assign/done`
//! (balanced assignment), `GET /collect/status`, CORS preflights for the POST routes from
//! the allowed origins; anything else is a file of the site.

use super::db::{Put, SessionKey, Store};
use super::http::{Request, Response};
use nopa::study::{is_session_id, sanitize_participant, Row};
use serde_json::{json, Map, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, PoisonError};

pub struct App {
    /// One connection, one request at a time.
    pub store: Mutex<Store>,
    pub site: PathBuf,
    /// Exact origins (`http://127.0.0.1:5173`) whose pages may POST here.
    pub origins: Vec<String>,
    /// Rows that came again with the same body, since the start.
    pub duplicates: AtomicU64,
}

const POST_ROUTES: [&str; 3] = ["/collect", "/assign", "/assign/done"];

fn now_ms() -> i64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis() as i64)
}

impl App {
    pub fn handle(&self, req: &Request) -> Response {
        let path = req.path();
        if POST_ROUTES.contains(&path) {
            let answer = match req.method.as_str() {
                "OPTIONS" => return self.preflight(req),
                "POST" => match path {
                    "/collect" => self.collect(req),
                    "/assign" => self.assign(req),
                    _ => self.done(req),
                },
                _ => Response::text(405, &format!("{path} takes POST")).with_header("Allow", "POST, OPTIONS"),
            };
            return self.cors(req, answer);
        }
        if path == "/collect/status" {
            return match req.method.as_str() {
                "GET" | "HEAD" => self.status(),
                _ => Response::text(405, "/collect/status takes GET").with_header("Allow", "GET, HEAD"),
            };
        }
        super::site::serve(&self.site, req)
    }

    fn allowed_origin<'a>(&self, req: &'a Request) -> Option<&'a str> {
        req.header("origin").filter(|o| self.origins.iter().any(|a| a == o))
    }

    /// `Access-Control-Allow-Origin` on an answer to an allowed origin.
    fn cors(&self, req: &Request, mut r: Response) -> Response {
        if let Some(o) = self.allowed_origin(req) {
            r = r.with_header("Access-Control-Allow-Origin", o);
        }
        if !self.origins.is_empty() {
            r = r.with_header("Vary", "Origin");
        }
        r
    }

    fn preflight(&self, req: &Request) -> Response {
        let r = Response::empty(204).with_header("Allow", "POST, OPTIONS");
        match self.allowed_origin(req) {
            Some(o) => r
                .with_header("Access-Control-Allow-Origin", o)
                .with_header("Access-Control-Allow-Methods", "POST")
                .with_header("Access-Control-Allow-Headers", "Content-Type, Idempotency-Key")
                .with_header("Vary", "Origin"),
            None if !self.origins.is_empty() => r.with_header("Vary", "Origin"),
            None => r,
        }
    }

    fn store(&self) -> std::sync::MutexGuard<'_, Store> {
        // A panic while holding it rolled its transaction back: the store is still whole.
        self.store.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn failed(&self, e: String) -> Response {
        eprintln!("owah collect: {e}");
        Response::text(500, &format!("{e}; nothing was stored, send it again"))
    }

    /// One row, its `row_id` as the `Idempotency-Key`; acknowledged once committed.
    fn collect(&self, req: &Request) -> Response {
        let row: Row = match serde_json::from_slice(&req.body) {
            Ok(r) => r,
            Err(e) => return Response::text(400, &format!("the body is not a nopa row: {e}")),
        };
        let id = row.row_id();
        match req.header("idempotency-key") {
            None => return Response::text(400, &format!("no Idempotency-Key header: send the row's row_id ('{id}')")),
            Some(k) if k != id => return Response::text(400, &format!("the Idempotency-Key '{k}' is not the row's row_id '{id}'")),
            Some(_) => {}
        }
        if id.is_empty() {
            return Response::text(400, "the row's row_id is empty");
        }
        let (_, _, session, _) = super::db::row_parts(&row);
        if !session.is_empty() && !is_session_id(session) {
            return Response::text(400, &format!("session '{session}' is not a session id (8–64 letters, digits, '_' or '-'; \"\" in rows made before sessions)"));
        }
        // Compared and stored as the row's own JSON, so a row sent again compares equal
        // whatever its spacing or key order.
        let body = match serde_json::to_string(&row) {
            Ok(b) => b,
            Err(e) => return self.failed(format!("cannot write row {id} as JSON: {e}")),
        };
        let put = self.store().put_row(&row, &body, now_ms());
        match put {
            Ok(Put::New) => Response::json(200, &json!({"stored": "new", "row_id": id})),
            Ok(Put::Same) => {
                self.duplicates.fetch_add(1, Ordering::Relaxed);
                Response::json(200, &json!({"stored": "duplicate", "row_id": id}))
            }
            Ok(Put::Conflict { fresh }) => {
                if fresh {
                    eprintln!("owah collect: conflict: row {id} came again with a different body; the first stays in rows, this one is kept in conflicts");
                }
                Response::json(200, &json!({"stored": "conflict", "row_id": id}))
            }
            Err(e) => self.failed(e),
        }
    }

    fn assign(&self, req: &Request) -> Response {
        let f = match Fields::parse(&req.body, &["study", "participant", "session", "slots", "cutoff_minutes", "repeats"]) {
            Ok(f) => f,
            Err(e) => return Response::text(400, &e),
        };
        let ((study, participant, session), slots, cutoff) = match f.assign_request() {
            Ok(c) => c,
            Err(e) => return Response::text(400, &e),
        };
        // The protocol's rule for a second session, if the page sends it: a refused one holds no slot.
        let repeats = match f.0.get("repeats") {
            None => None,
            Some(v) => match serde_json::from_value::<nopa::study::Repeats>(v.clone()) {
                Ok(r) => Some(r),
                Err(_) => return Response::text(400, &format!("repeats: {v} is not \"first_complete\" or \"exclude\"")),
            },
        };
        let got = self.store().assign((study, participant, session), slots, cutoff, now_ms(), repeats);
        match got {
            Ok(a) => Response::json(
                200,
                &json!({
                    "slot": a.slot,
                    "started_at": a.started_at,
                    "others": a.others.iter().map(|(s, c)| json!({"session": s, "complete": c})).collect::<Vec<_>>(),
                }),
            ),
            Err(e) => self.failed(e),
        }
    }

    fn done(&self, req: &Request) -> Response {
        let key = Fields::parse(&req.body, &["study", "participant", "session"]).and_then(|f| f.session_key().map(|(a, b, c)| (a.to_string(), b.to_string(), c.to_string())));
        let (study, participant, session) = match key {
            Ok(k) => k,
            Err(e) => return Response::text(400, &e),
        };
        let done = self.store().complete((&study, &participant, &session));
        match done {
            Ok(true) => Response::json(200, &json!({"complete": true})),
            Ok(false) => Response::text(404, &format!("session {session} of participant {participant} in study {study} was never assigned (POST /assign first)")),
            Err(e) => self.failed(e),
        }
    }

    fn status(&self) -> Response {
        let counts = self.store().counts();
        match counts {
            Ok(c) => Response::json(
                200,
                &json!({
                    "rows": c.rows, "conflicts": c.conflicts, "sessions": c.sessions, "participants": c.participants,
                    "assignments": c.assignments, "duplicates": self.duplicates.load(Ordering::Relaxed),
                }),
            ),
            Err(e) => self.failed(e),
        }
    }
}

/// A JSON object body with known fields, each checked with an error that names it.
struct Fields(Map<String, Value>);

impl Fields {
    fn parse(body: &[u8], known: &[&str]) -> Result<Fields, String> {
        let shape = format!("{{{}}}", known.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(", "));
        let v: Value = serde_json::from_slice(body).map_err(|e| format!("the body is not JSON ({e}); send {shape}"))?;
        let Value::Object(m) = v else { return Err(format!("the body is not a JSON object; send {shape}")) };
        if let Some(k) = m.keys().find(|k| !known.contains(&k.as_str())) {
            return Err(format!("unknown field '{k}' (the fields are {})", known.join(", ")));
        }
        Ok(Fields(m))
    }

    fn string(&self, name: &str) -> Result<&str, String> {
        match self.0.get(name) {
            Some(Value::String(s)) if !s.is_empty() => Ok(s),
            Some(Value::String(_)) => Err(format!("{name}: empty")),
            Some(_) => Err(format!("{name}: not a string")),
            None => Err(format!("{name}: missing")),
        }
    }

    /// (study, participant, session), each checked.
    fn session_key(&self) -> Result<SessionKey<'_>, String> {
        let study = self.string("study")?;
        let participant = self.string("participant")?;
        sanitize_participant(participant).map_err(|e| format!("participant: {e}"))?;
        let session = self.string("session")?;
        if !is_session_id(session) {
            return Err(format!("session: '{session}' is not a session id (8–64 letters, digits, '_' or '-')"));
        }
        Ok((study, participant, session))
    }

    /// `/assign`'s (session, slots, cutoff_minutes); the cut-off defaults to psiTurk's 30.
    fn assign_request(&self) -> Result<(SessionKey<'_>, u32, u32), String> {
        let key = self.session_key()?;
        let slots = self.whole("slots", 1, 1_000_000)?.ok_or("slots: missing (the number of slots, at least 1)")?;
        let cutoff = self.whole("cutoff_minutes", 0, u32::MAX as u64)?.unwrap_or(nopa::study::balance::DEFAULT_CUTOFF_MINUTES as u64);
        Ok((key, slots as u32, cutoff as u32))
    }

    /// A whole number in lo..=hi, `None` when absent.
    fn whole(&self, name: &str, lo: u64, hi: u64) -> Result<Option<u64>, String> {
        match self.0.get(name) {
            None => Ok(None),
            Some(v) => match v.as_u64() {
                Some(n) if (lo..=hi).contains(&n) => Ok(Some(n)),
                _ => Err(format!("{name}: {v} is not a whole number from {lo} to {hi}")),
            },
        }
    }
}
