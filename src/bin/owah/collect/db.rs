//! The collector's SQLite database: every row once by its `row_id` (`rows`), a row that came
//! again with a different body kept aside (`conflicts`), and the sessions of balanced
//! assignment (`assignments`). Each write is one transaction, committed (WAL with
//! `synchronous=FULL`, or the rollback journal where WAL is unavailable) before the call
//! returns, so before the request is answered.

use nopa::study::balance::{next_slot, second_session, SlotEntry, Verdict};
use nopa::study::Repeats;
use nopa::study::Row;
use rusqlite::{params, Connection, OpenFlags, OptionalExtension, TransactionBehavior};
use std::path::Path;

const SCHEMA: &str = "
CREATE TABLE IF NOT EXISTS rows(
    row_id TEXT PRIMARY KEY, study TEXT NOT NULL, participant TEXT NOT NULL, session TEXT NOT NULL,
    trial_type TEXT NOT NULL, body TEXT NOT NULL, received_at INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS conflicts(
    row_id TEXT NOT NULL, body TEXT NOT NULL, received_at INTEGER NOT NULL, UNIQUE(row_id, body));
CREATE TABLE IF NOT EXISTS assignments(
    study TEXT NOT NULL, participant TEXT NOT NULL, session TEXT NOT NULL, slot INTEGER NOT NULL,
    started_at INTEGER NOT NULL, complete INTEGER NOT NULL DEFAULT 0,
    PRIMARY KEY(study, participant, session));
";

pub struct Store {
    conn: Connection,
}

/// What storing a row did.
#[derive(Debug, PartialEq)]
pub enum Put {
    New,
    /// The same row again: already stored.
    Same,
    /// Another body under a stored key: kept in `conflicts` (`fresh`: not seen before).
    Conflict { fresh: bool },
}

/// A session's slot as `/assign` answers it.
pub struct Assigned {
    /// `None`: the protocol's repeats rule refused this session (it holds no slot).
    pub slot: Option<u32>,
    pub started_at: Option<i64>,
    /// The participant's other sessions in the study: (session, complete), oldest first.
    pub others: Vec<(String, bool)>,
}

/// Who a session is: (study, participant, session).
pub type SessionKey<'a> = (&'a str, &'a str, &'a str);

#[derive(Debug, Default)]
pub struct Counts {
    pub rows: u64,
    pub conflicts: u64,
    /// Distinct (study, participant) among the rows.
    pub participants: u64,
    /// Distinct (study, participant, session) among the rows.
    pub sessions: u64,
    pub assignments: u64,
}

fn db_err(e: rusqlite::Error) -> String {
    format!("database: {e}")
}

/// (study, participant, session, trial_type) of a row.
pub fn row_parts(row: &Row) -> (&str, &str, &str, &'static str) {
    match row {
        Row::Step(s) => (&s.study, &s.participant, &s.session, "nopa-step"),
        Row::Trial(t) => (&t.study, &t.participant, &t.session, "nopa-trial"),
    }
}

impl Store {
    /// Opens the database at `path`, creating it and its tables when missing.
    pub fn open(path: &Path) -> Result<Store, String> {
        let conn = Connection::open(path).map_err(|e| format!("cannot open the database {}: {e}", path.display()))?;
        let store = Store { conn };
        store.init().map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(store)
    }

    /// Opens a database that `owah collect` made (for `--export`): a missing file, or one that
    /// is not such a database, is an error.
    pub fn open_existing(path: &Path) -> Result<Store, String> {
        if !path.is_file() {
            return Err(format!("no database at {}", path.display()));
        }
        let conn = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_NO_MUTEX)
            .map_err(|e| format!("cannot open the database {}: {e}", path.display()))?;
        let _ = conn.busy_timeout(std::time::Duration::from_secs(5));
        let tables: i64 = conn
            .query_row("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('rows', 'conflicts')", [], |r| r.get(0))
            .map_err(|e| format!("{}: not a database of owah collect ({e})", path.display()))?;
        if tables != 2 {
            return Err(format!("{}: not a database of owah collect (no rows and conflicts tables)", path.display()));
        }
        Ok(Store { conn })
    }

    fn init(&self) -> Result<(), String> {
        self.conn.busy_timeout(std::time::Duration::from_secs(5)).map_err(db_err)?;
        // WAL where the file system has it (else the rollback journal stays); FULL syncs each commit.
        let _mode: String = self.conn.query_row("PRAGMA journal_mode = WAL", [], |r| r.get(0)).map_err(db_err)?;
        self.conn.execute_batch("PRAGMA synchronous = FULL;").map_err(db_err)?;
        self.conn.execute_batch(SCHEMA).map_err(db_err)
    }

    /// Stores `row` (its canonical JSON is `body`) under its `row_id`, once.
    pub fn put_row(&mut self, row: &Row, body: &str, now_ms: i64) -> Result<Put, String> {
        let (study, participant, session, trial_type) = row_parts(row);
        let tx = self.conn.transaction_with_behavior(TransactionBehavior::Immediate).map_err(db_err)?;
        let added = tx
            .execute(
                "INSERT OR IGNORE INTO rows(row_id, study, participant, session, trial_type, body, received_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                params![row.row_id(), study, participant, session, trial_type, body, now_ms],
            )
            .map_err(db_err)?;
        let put = if added == 1 {
            Put::New
        } else {
            let first: String = tx.query_row("SELECT body FROM rows WHERE row_id = ?1", [row.row_id()], |r| r.get(0)).map_err(db_err)?;
            if first == body {
                Put::Same
            } else {
                let n = tx.execute("INSERT OR IGNORE INTO conflicts(row_id, body, received_at) VALUES (?1, ?2, ?3)", params![row.row_id(), body, now_ms]).map_err(db_err)?;
                Put::Conflict { fresh: n == 1 }
            }
        };
        tx.commit().map_err(db_err)?;
        Ok(put)
    }

    /// The session's slot: the one it was given, or (its first request) the least-filled slot
    /// of the study's sessions now, recorded as started now and incomplete. One IMMEDIATE
    /// transaction, so no two sessions are counted against the same snapshot.
    /// With `repeats`, a new session the rule would not count (the participant completed
    /// elsewhere, or has one under way and the rule excludes repeats) is answered with its
    /// others and no slot, and nothing is recorded: it never holds a row.
    pub fn assign(&mut self, (study, participant, session): SessionKey<'_>, slots: u32, cutoff_minutes: u32, now_ms: i64, repeats: Option<Repeats>) -> Result<Assigned, String> {
        let tx = self.conn.transaction_with_behavior(TransactionBehavior::Immediate).map_err(db_err)?;
        let had: Option<(u32, i64)> = tx
            .query_row("SELECT slot, started_at FROM assignments WHERE study = ?1 AND participant = ?2 AND session = ?3", params![study, participant, session], |r| Ok((r.get(0)?, r.get(1)?)))
            .optional()
            .map_err(db_err)?;
        let others = {
            let mut q = tx
                .prepare("SELECT session, complete FROM assignments WHERE study = ?1 AND participant = ?2 AND session <> ?3 ORDER BY started_at, session")
                .map_err(db_err)?;
            let it = q.query_map(params![study, participant, session], |r| Ok((r.get(0)?, r.get(1)?))).map_err(db_err)?;
            it.collect::<Result<Vec<(String, bool)>, _>>().map_err(db_err)?
        };
        let refused = had.is_none() && repeats.is_some_and(|r| second_session(r, &others.iter().map(|o| o.1).collect::<Vec<_>>()) != Verdict::Go);
        if refused {
            tx.commit().map_err(db_err)?;
            return Ok(Assigned { slot: None, started_at: None, others });
        }
        let (slot, started_at) = match had {
            Some(s) => s,
            None => {
                let entries: Vec<SlotEntry> = {
                    let mut q = tx.prepare("SELECT participant, session, slot, started_at, complete FROM assignments WHERE study = ?1").map_err(db_err)?;
                    let it = q
                        .query_map([study], |r| Ok(SlotEntry { participant: r.get(0)?, session: r.get(1)?, slot: r.get(2)?, started_at: r.get::<_, i64>(3)? as f64, complete: r.get(4)? }))
                        .map_err(db_err)?;
                    it.collect::<Result<_, _>>().map_err(db_err)?
                };
                let slot = next_slot(slots, &entries, now_ms as f64, cutoff_minutes as f64 * 60_000.0);
                tx.execute(
                    "INSERT INTO assignments(study, participant, session, slot, started_at, complete) VALUES (?1, ?2, ?3, ?4, ?5, 0)",
                    params![study, participant, session, slot, now_ms],
                )
                .map_err(db_err)?;
                (slot, now_ms)
            }
        };
        tx.commit().map_err(db_err)?;
        Ok(Assigned { slot: Some(slot), started_at: Some(started_at), others })
    }

    /// Marks a session complete; false when it was never assigned.
    pub fn complete(&mut self, (study, participant, session): SessionKey<'_>) -> Result<bool, String> {
        let n = self
            .conn
            .execute("UPDATE assignments SET complete = 1 WHERE study = ?1 AND participant = ?2 AND session = ?3", params![study, participant, session])
            .map_err(db_err)?;
        Ok(n > 0)
    }

    pub fn counts(&self) -> Result<Counts, String> {
        let count = |sql: &str| self.conn.query_row(sql, [], |r| r.get::<_, i64>(0)).map(|n| n as u64).map_err(db_err);
        Ok(Counts {
            rows: count("SELECT count(*) FROM rows")?,
            conflicts: count("SELECT count(*) FROM conflicts")?,
            participants: count("SELECT count(*) FROM (SELECT DISTINCT study, participant FROM rows)")?,
            sessions: count("SELECT count(*) FROM (SELECT DISTINCT study, participant, session FROM rows)")?,
            assignments: count("SELECT count(*) FROM assignments").unwrap_or(0),
        })
    }

    /// Every stored row, in the order they arrived.
    pub fn rows(&self) -> Result<Vec<Row>, String> {
        let mut q = self.conn.prepare("SELECT row_id, body FROM rows ORDER BY rowid").map_err(db_err)?;
        let it = q.query_map([], |r| Ok((r.get::<_, String>(0)?, r.get::<_, String>(1)?))).map_err(db_err)?;
        let mut out = Vec::new();
        for pair in it {
            let (id, body) = pair.map_err(db_err)?;
            out.push(serde_json::from_str::<Row>(&body).map_err(|e| format!("stored row {id} does not read back as a row: {e}"))?);
        }
        Ok(out)
    }

    /// The keys of the conflicting bodies kept aside, in the order they arrived.
    pub fn conflicts(&self) -> Result<Vec<String>, String> {
        let mut q = self.conn.prepare("SELECT row_id FROM conflicts ORDER BY rowid").map_err(db_err)?;
        let it = q.query_map([], |r| r.get::<_, String>(0)).map_err(db_err)?;
        it.collect::<Result<_, _>>().map_err(db_err)
    }
}
