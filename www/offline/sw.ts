/**
 * The site's service worker: after one visit every built file (pages, wasm, worker,
 * lessons and their recordings, protocols, examples) is served from a cache named by the
 * build's content hash, so a classroom with bad Wi-Fi keeps working offline and a page
 * never mixes files of two builds. A new build installs beside the old one and waits; the
 * page offers "A new version is ready — reload" (www/offline/register.ts), which activates
 * it. Protocols go to the network first (a researcher's edit is never hidden by the cache;
 * offline, the build's copy), and anything not built here (POSTs, JATOS's jatos.js, other
 * origins) passes through untouched.
 *
 * A hand-written worker rather than Workbox's: the whole site is precached as it is, with
 * one cache per build and no runtime routes to configure, which is this file; the build
 * writes the list and the hash into it (scripts/build.mjs).
 */
/// <reference lib="webworker" />
export {};
declare const self: ServiceWorkerGlobalScope;

/** Filled in by the build: every file of dist/ (relative to this script) and the build's hash. */
const PRECACHE: string[] = JSON.parse("__NOPA_PRECACHE__");
const VERSION: string = "__NOPA_VERSION__";
const CACHE = `nopa-${VERSION}`;
const base = new URL("./", self.location.href);

self.addEventListener("install", (e) => {
  e.waitUntil(caches.open(CACHE).then((c) => c.addAll(PRECACHE.map((f) => new Request(new URL(f, base), { cache: "reload" })))));
});

self.addEventListener("activate", (e) => {
  e.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith("nopa-") && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener("message", (e) => {
  if ((e.data as { type?: string } | null)?.type === "skip-waiting") void self.skipWaiting();
  if ((e.data as { type?: string } | null)?.type === "version") e.ports[0]?.postMessage(VERSION);
});

/**
 * The cached file a request for `url` means (directories are their index.html; the query
 * is ignored), or `{ slash }` for a directory asked for without its slash: its page's
 * relative links need the slash, so the answer is a redirect to it.
 */
function cachedPath(url: URL): string | { slash: string } | null {
  if (url.origin !== base.origin || !url.pathname.startsWith(base.pathname)) return null;
  let rel = decodeURIComponent(url.pathname.slice(base.pathname.length));
  if (rel === "" || rel.endsWith("/")) rel += "index.html";
  if (PRECACHE.includes(rel)) return rel;
  return PRECACHE.includes(`${rel}/index.html`) ? { slash: `${url.pathname}/${url.search}` } : null;
}

self.addEventListener("fetch", (e) => {
  const req = e.request;
  if (req.method !== "GET") return;
  const rel = cachedPath(new URL(req.url));
  if (!rel) return;
  if (typeof rel !== "string") {
    e.respondWith(Response.redirect(new URL(rel.slash, base).href, 301));
    return;
  }
  const key = new URL(rel, base).href;
  if (/^experiment\/protocols\/[^/]+\.json$/.test(rel)) {
    // Network first: the protocol as the server has it now; the build's copy offline.
    e.respondWith(fetch(req).catch(async () => (await caches.match(key, { cacheName: CACHE })) ?? Response.error()));
    return;
  }
  e.respondWith(caches.match(key, { cacheName: CACHE }).then((hit) => hit ?? fetch(req)));
});
