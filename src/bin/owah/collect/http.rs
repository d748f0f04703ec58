//! A small HTTP/1.1 server on `std::net`: one request per connection (`Connection: close`),
//! read and answered by the connection's own thread with every read and write under a
//! timeout, the head at most 64 KB, the body at most [`MAX_BODY`] (413 before reading it);
//! the request, once read in full, is handled by a fixed pool of worker threads. Whatever
//! happens, a client that is still there gets an answer (a handler that panics answers 500),
//! and no worker ever waits on a client.

use std::io::{BufWriter, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

/// The largest request body accepted (8 MB: a trial row carries its whole recording).
pub const MAX_BODY: usize = 8 * 1024 * 1024;
const MAX_HEAD: usize = 64 * 1024;
const MAX_HEADERS: usize = 64;
/// One read from a silent client gives up after this long; the whole request after `DEADLINE`.
const READ_TIMEOUT: Duration = Duration::from_secs(10);
const DEADLINE: Duration = Duration::from_secs(60);
const WRITE_TIMEOUT: Duration = Duration::from_secs(30);
/// After answering before the whole request was read (413, 431, …): how long to read and
/// drop what the client still sends, so that closing does not reset the connection before
/// the client has read the answer.
const LINGER: Duration = Duration::from_secs(2);

/// A request as the handler sees it: header names in lower case, the whole body read.
pub struct Request {
    pub method: String,
    /// The request target as sent ("/collect", "/a%20b/?x=1").
    pub target: String,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Request {
    /// The first header of that name (case-insensitive).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }

    /// The target's path: without the query and fragment, and without the scheme and host of
    /// an absolute-form target.
    pub fn path(&self) -> &str {
        let mut t = self.target.as_str();
        for scheme in ["http://", "https://"] {
            if let Some(rest) = t.strip_prefix(scheme) {
                t = rest.find('/').map_or("/", |i| &rest[i..]);
            }
        }
        t.split(['?', '#']).next().unwrap_or("")
    }
}

pub enum Body {
    Bytes(Vec<u8>),
    /// A file and the number of bytes to send from it.
    File(std::fs::File, u64),
}

pub struct Response {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Body,
}

impl Response {
    /// A plain-text answer (errors, 404): `text` and a newline.
    pub fn text(status: u16, text: &str) -> Response {
        Response { status, headers: vec![("Content-Type".into(), "text/plain; charset=utf-8".into())], body: Body::Bytes(format!("{text}\n").into_bytes()) }
    }

    pub fn json(status: u16, value: &serde_json::Value) -> Response {
        Response {
            status,
            headers: vec![("Content-Type".into(), "application/json; charset=utf-8".into()), ("Cache-Control".into(), "no-store".into())],
            body: Body::Bytes(format!("{value}\n").into_bytes()),
        }
    }

    pub fn empty(status: u16) -> Response {
        Response { status, headers: Vec::new(), body: Body::Bytes(Vec::new()) }
    }

    pub fn with_header(mut self, name: &str, value: &str) -> Response {
        self.headers.push((name.into(), value.into()));
        self
    }
}

pub type Handler = dyn Fn(&Request) -> Response + Send + Sync;

/// A request read in full, and where its answer goes.
type Job = (Request, mpsc::Sender<Response>);

/// Connections open at once (each read and written by its own short-lived thread); past
/// this a new one is answered 503 at once.
const MAX_CONNECTIONS: usize = 256;

/// Serves `listener` until the process ends: each connection is read and answered by a
/// thread of its own, under the timeouts, and its request handled by one of `workers`
/// threads, so a slow or silent client never holds a worker.
pub fn run(listener: TcpListener, workers: usize, handler: Arc<Handler>) {
    let (jobs, queue) = mpsc::sync_channel::<Job>(64);
    let queue = Arc::new(Mutex::new(queue));
    for i in 0..workers.max(1) {
        let (queue, handler) = (queue.clone(), handler.clone());
        let spawned = std::thread::Builder::new().name(format!("collect-{i}")).spawn(move || loop {
            let next = queue.lock().unwrap_or_else(PoisonError::into_inner).recv();
            let Ok((req, reply)) = next else { return };
            // A handler that panics (a bug) answers 500; the worker goes on.
            let response = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| handler(&req))).unwrap_or_else(|_| Response::text(500, "internal error"));
            let _ = reply.send(response);
        });
        if let Err(e) = spawned {
            eprintln!("owah collect: cannot start worker {i}: {e}");
        }
    }
    let open = Arc::new(AtomicUsize::new(0));
    let mut last_error: Option<Instant> = None;
    let mut complain = |what: String| {
        if last_error.is_none_or(|t| t.elapsed() > Duration::from_secs(10)) {
            eprintln!("owah collect: {what}");
            last_error = Some(Instant::now());
        }
    };
    for conn in listener.incoming() {
        let mut stream = match conn {
            Ok(s) => s,
            // Out of file descriptors, a connection reset before accept, …: keep listening.
            Err(e) => {
                complain(format!("accept: {e}"));
                std::thread::sleep(Duration::from_millis(50));
                continue;
            }
        };
        if open.load(Ordering::SeqCst) >= MAX_CONNECTIONS {
            let _ = stream.set_write_timeout(Some(Duration::from_millis(200)));
            let _ = write_response(&mut stream, Response::text(503, "busy: try again").with_header("Retry-After", "1"), false);
            continue;
        }
        open.fetch_add(1, Ordering::SeqCst);
        let guard = Open(open.clone());
        let jobs = jobs.clone();
        let spawned = std::thread::Builder::new().stack_size(256 * 1024).spawn(move || {
            let _guard = guard;
            connection(stream, &jobs);
        });
        if let Err(e) = spawned {
            complain(format!("cannot start a thread for a connection: {e}"));
        }
    }
}

/// Counts an open connection until it is dropped (also when its thread panics or never starts).
struct Open(Arc<AtomicUsize>);

impl Drop for Open {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// What reading a request ended with, short of a request.
enum Failed {
    /// Answer this and close (the request was not read to its end).
    Answer(Response),
    /// The client went away or never sent anything: nothing to answer.
    Gone,
}

fn connection(mut stream: TcpStream, jobs: &mpsc::SyncSender<Job>) {
    let _ = stream.set_read_timeout(Some(READ_TIMEOUT));
    let _ = stream.set_write_timeout(Some(WRITE_TIMEOUT));
    let _ = stream.set_nodelay(true);
    let (response, head_only, linger) = match read_request(&mut stream) {
        Ok(req) => {
            let head_only = req.method == "HEAD";
            let (reply, answer) = mpsc::channel();
            let response = match jobs.send((req, reply)) {
                Ok(()) => answer.recv().unwrap_or_else(|_| Response::text(500, "internal error")),
                Err(_) => Response::text(503, "shutting down"),
            };
            (response, head_only, false)
        }
        Err(Failed::Answer(r)) => (r, false, true),
        Err(Failed::Gone) => return,
    };
    if write_response(&mut stream, response, head_only).is_err() {
        return;
    }
    let _ = stream.shutdown(Shutdown::Write);
    if linger {
        let until = Instant::now() + LINGER;
        let _ = stream.set_read_timeout(Some(Duration::from_millis(200)));
        let mut sink = [0u8; 16 * 1024];
        while Instant::now() < until {
            match stream.read(&mut sink) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut | std::io::ErrorKind::Interrupted) => {}
                Err(_) => break,
            }
        }
    }
}

fn timed_out(e: &std::io::Error) -> bool {
    matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut)
}

fn read_request(stream: &mut TcpStream) -> Result<Request, Failed> {
    let start = Instant::now();
    let late = || Failed::Answer(Response::text(408, "request timeout: the request did not arrive in time"));
    let mut buf: Vec<u8> = Vec::with_capacity(4096);
    let mut chunk = [0u8; 8192];
    // The head: up to the blank line.
    let head_end = loop {
        if let Some(i) = find_blank_line(&buf) {
            break i;
        }
        if buf.len() > MAX_HEAD {
            return Err(Failed::Answer(Response::text(431, "the request head is over 64 KB")));
        }
        if start.elapsed() > DEADLINE {
            return Err(late());
        }
        match stream.read(&mut chunk) {
            Ok(0) => return Err(Failed::Gone),
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) if timed_out(&e) && !buf.is_empty() => return Err(late()),
            Err(_) => return Err(Failed::Gone),
        }
    };
    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut parsed = httparse::Request::new(&mut headers);
    match parsed.parse(&buf[..head_end]) {
        Ok(httparse::Status::Complete(_)) => {}
        Ok(httparse::Status::Partial) => return Err(Failed::Answer(Response::text(400, "malformed request head"))),
        Err(httparse::Error::TooManyHeaders) => return Err(Failed::Answer(Response::text(431, "too many request headers"))),
        Err(e) => return Err(Failed::Answer(Response::text(400, &format!("malformed request head: {e}")))),
    }
    let method = parsed.method.unwrap_or("").to_string();
    let target = parsed.path.unwrap_or("").to_string();
    let headers: Vec<(String, String)> = parsed.headers.iter().map(|h| (h.name.to_ascii_lowercase(), String::from_utf8_lossy(h.value).trim().to_string())).collect();
    if headers.iter().any(|(k, _)| k == "transfer-encoding") {
        return Err(Failed::Answer(Response::text(411, "send the body with a Content-Length (no Transfer-Encoding)")));
    }
    let lengths: Vec<&str> = headers.iter().filter(|(k, _)| k == "content-length").map(|(_, v)| v.as_str()).collect();
    let length = match lengths.as_slice() {
        [] => 0,
        [first, rest @ ..] if rest.iter().all(|v| v == first) => match first.parse::<u64>() {
            Ok(n) => n,
            Err(_) => return Err(Failed::Answer(Response::text(400, &format!("Content-Length '{first}' is not a number of bytes")))),
        },
        _ => return Err(Failed::Answer(Response::text(400, "the request has several different Content-Length headers"))),
    };
    if length > MAX_BODY as u64 {
        return Err(Failed::Answer(Response::text(413, &format!("the body is {length} bytes; at most {MAX_BODY} (8 MB) are accepted"))));
    }
    let length = length as usize;
    let mut body = buf.split_off(head_end);
    body.truncate(length);
    if body.len() < length && headers.iter().any(|(k, v)| k == "expect" && v.eq_ignore_ascii_case("100-continue")) {
        let _ = stream.write_all(b"HTTP/1.1 100 Continue\r\n\r\n");
    }
    while body.len() < length {
        if start.elapsed() > DEADLINE {
            return Err(late());
        }
        let want = (length - body.len()).min(chunk.len());
        match stream.read(&mut chunk[..want]) {
            Ok(0) => return Err(Failed::Answer(Response::text(400, "the body ended before its Content-Length"))),
            Ok(n) => body.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) if timed_out(&e) => return Err(late()),
            Err(_) => return Err(Failed::Gone),
        }
    }
    Ok(Request { method, target, headers, body })
}

/// The end of the head (just past "\r\n\r\n"), once it has all arrived.
fn find_blank_line(buf: &[u8]) -> Option<usize> {
    buf.windows(4).position(|w| w == b"\r\n\r\n").map(|i| i + 4)
}

fn reason(status: u16) -> &'static str {
    match status {
        100 => "Continue",
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        _ => "",
    }
}

fn write_response(stream: &mut TcpStream, response: Response, head_only: bool) -> std::io::Result<()> {
    let mut w = BufWriter::new(stream);
    write!(w, "HTTP/1.1 {} {}\r\n", response.status, reason(response.status))?;
    for (k, v) in &response.headers {
        write!(w, "{k}: {v}\r\n")?;
    }
    let length = match &response.body {
        Body::Bytes(b) => b.len() as u64,
        Body::File(_, n) => *n,
    };
    // A 204 has no body and no Content-Length (RFC 9110 §8.6).
    if response.status != 204 {
        write!(w, "Content-Length: {length}\r\n")?;
    }
    w.write_all(b"Connection: close\r\n\r\n")?;
    if !head_only && response.status != 204 {
        match response.body {
            Body::Bytes(b) => w.write_all(&b)?,
            Body::File(f, n) => {
                std::io::copy(&mut f.take(n), &mut w)?;
            }
        }
    }
    w.flush()
}
