//! The static site (the built `dist/`), served as scripts/serve.mjs serves it: the same MIME
//! types and headers (`Cache-Control: no-cache`, `X-Content-Type-Options: nosniff`, the
//! worker's own Content-Security-Policy), a directory by its index.html, a plain-text 404.
//! A path that climbs above the root with `..` is a 404 too.

use super::http::{Body, Request, Response};
use std::path::{Path, PathBuf};

/// The nopa worker's policy (as in scripts/serve.mjs): its own scripts, the wasm module,
/// requests to this origin only.
pub const WORKER_CSP: &str = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; connect-src 'self'; object-src 'none'";

/// The Content-Type of a file, by its extension (scripts/serve.mjs's table).
pub fn mime(file: &Path) -> &'static str {
    let ext = file.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    match ext.as_str() {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "json" | "map" => "application/json; charset=utf-8",
        "wasm" => "application/wasm",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "jpg" | "jpeg" => "image/jpeg",
        "gif" => "image/gif",
        "webp" => "image/webp",
        "ico" => "image/x-icon",
        "txt" => "text/plain; charset=utf-8",
        "woff2" => "font/woff2",
        "woff" => "font/woff",
        "ttf" => "font/ttf",
        _ => "application/octet-stream",
    }
}

/// `%XX` escapes decoded, as `decodeURIComponent` (a malformed escape is `None`).
fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

/// The file under `root` for a URL path: decoded, `.` and `..` segments applied (a `..`
/// above the root is `None`), a directory by its index.html; `None` unless it is a file.
pub fn resolve(root: &Path, url_path: &str) -> Option<PathBuf> {
    let rel = String::from_utf8(percent_decode(url_path)?).ok()?;
    if rel.contains('\0') {
        return None;
    }
    let mut parts: Vec<&str> = Vec::new();
    for seg in rel.split('/') {
        match seg {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            s => parts.push(s),
        }
    }
    let file = parts.iter().fold(root.to_path_buf(), |p, s| p.join(s));
    [file.clone(), file.join("index.html")].into_iter().find(|c| c.is_file())
}

/// GET or HEAD of a file of the site.
pub fn serve(root: &Path, req: &Request) -> Response {
    if req.method != "GET" && req.method != "HEAD" {
        return Response::text(405, "method not allowed").with_header("Allow", "GET, HEAD");
    }
    let Some(file) = resolve(root, req.path()) else { return Response::text(404, "not found") };
    let opened = std::fs::File::open(&file).and_then(|f| f.metadata().map(|m| (f, m.len())));
    let Ok((f, len)) = opened else { return Response::text(404, "not found") };
    let mut r = Response { status: 200, headers: Vec::new(), body: Body::File(f, len) }
        .with_header("Content-Type", mime(&file))
        .with_header("Cache-Control", "no-cache")
        .with_header("X-Content-Type-Options", "nosniff");
    // A worker gets its policy from its own response, not from the page's <meta> tag.
    if file.file_name().is_some_and(|n| n == "worker.js") {
        r = r.with_header("Content-Security-Policy", WORKER_CSP);
    }
    r
}
