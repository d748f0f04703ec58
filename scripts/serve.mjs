#!/usr/bin/env node
// Tiny static file server for dist/ (node:http only).
//   node scripts/serve.mjs            # PORT (default 8080), HOST (default 127.0.0.1)
//   import { startServer } from "./serve.mjs"; const { url, close } = await startServer({ port: 0 });
import { createReadStream, statSync } from "node:fs";
import { createServer } from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
export const DIST = path.join(ROOT, "dist");

export const MIME = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json; charset=utf-8",
  ".map": "application/json; charset=utf-8",
  ".wasm": "application/wasm",
  ".svg": "image/svg+xml",
  ".png": "image/png",
  ".jpg": "image/jpeg",
  ".jpeg": "image/jpeg",
  ".gif": "image/gif",
  ".webp": "image/webp",
  ".ico": "image/x-icon",
  ".txt": "text/plain; charset=utf-8",
  ".woff2": "font/woff2",
  ".woff": "font/woff",
  ".ttf": "font/ttf",
  ".bin": "application/octet-stream",
  ".safetensors": "application/octet-stream",
};

function send(res, status, text) {
  res.writeHead(status, { "Content-Type": "text/plain; charset=utf-8", "Content-Length": Buffer.byteLength(text) });
  res.end(text);
}

/** Map a request URL path to a file under root, or null (outside root / not a file). */
function resolveFile(root, urlPath) {
  let rel;
  try {
    rel = decodeURIComponent(urlPath.split("?")[0].split("#")[0]);
  } catch {
    return null;
  }
  if (rel.includes("\0")) return null;
  const file = path.resolve(root, "." + path.posix.normalize("/" + rel));
  if (file !== root && !file.startsWith(root + path.sep)) return null;
  for (const candidate of [file, path.join(file, "index.html")]) {
    try {
      if (statSync(candidate).isFile()) return candidate;
    } catch {
      // try next
    }
  }
  return null;
}

/** The nopa worker's policy: its own scripts, the wasm module, requests to this origin only. */
export const WORKER_CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; connect-src 'self'; object-src 'none'";

/**
 * Start serving `root` (default dist/). port 0 picks a free port. `handle(req, res)`, if given,
 * sees every request first and returns true when it answered it.
 * @returns {Promise<{url: string, port: number, server: import("node:http").Server, close: () => Promise<void>}>}
 */
export function startServer({ port = 8080, root = DIST, host = "127.0.0.1", quiet = true, handle = null } = {}) {
  const base = path.resolve(root);
  const server = createServer((req, res) => {
    // A test's own routes first (e.g. a study's POST endpoint); `handle` returns true if it answered.
    if (handle && handle(req, res)) return;
    if (req.method !== "GET" && req.method !== "HEAD") {
      res.setHeader("Allow", "GET, HEAD");
      return send(res, 405, "method not allowed\n");
    }
    const file = resolveFile(base, new URL(req.url || "/", "http://x").pathname);
    if (!file) {
      if (!quiet) console.log(`404 ${req.url}`);
      return send(res, 404, "not found\n");
    }
    const { size } = statSync(file);
    res.writeHead(200, {
      "Content-Type": MIME[path.extname(file).toLowerCase()] || "application/octet-stream",
      "Content-Length": size,
      "Cache-Control": "no-cache",
      "X-Content-Type-Options": "nosniff",
      // A worker gets its policy from its own response, not from the page's <meta> tag
      // (unless a test's `handle` set one of its own for every file).
      ...(path.basename(file) === "worker.js" && !res.hasHeader("Content-Security-Policy") ? { "Content-Security-Policy": WORKER_CSP } : {}),
    });
    if (req.method === "HEAD") return res.end();
    createReadStream(file)
      .on("error", () => res.destroy())
      .pipe(res);
  });
  return new Promise((resolve, reject) => {
    server.once("error", reject);
    server.listen(port, host, () => {
      server.off("error", reject);
      const actual = server.address().port;
      const shown = host.includes(":") ? `[${host}]` : host;
      resolve({
        url: `http://${shown}:${actual}/`,
        port: actual,
        server,
        close: () =>
          new Promise((done) => {
            server.close(() => done());
            server.closeAllConnections?.();
          }),
      });
    });
  });
}

/** Run until SIGINT/SIGTERM; prints the demo URL. */
export async function serveForever({ port = Number(process.env.PORT ?? 8080), host = process.env.HOST || "127.0.0.1" } = {}) {
  try {
    statSync(path.join(DIST, "index.html"));
  } catch {
    console.error("serve: dist/index.html missing: run `npm run build` first");
  }
  const srv = await startServer({ port, host, quiet: false });
  const shownHost = host === "127.0.0.1" || host === "::1" || host === "localhost" ? "localhost" : host;
  console.log(`nopa demo: http://${shownHost}:${srv.port}/`);
  const stop = async () => {
    await srv.close();
    process.exit(0);
  };
  process.once("SIGINT", stop);
  process.once("SIGTERM", stop);
  return srv;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  serveForever().catch((e) => {
    console.error(`serve: ${e.message}`);
    process.exit(1);
  });
}
