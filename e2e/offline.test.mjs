// Offline and installable (www/offline/): after one visit the service worker has precached
// the whole built site, so with the server gone `/`, `/lessons/`, `/experiment/?protocol=pilot`
// and `/examples/` still work (the demo plays, its wasm from the cache); a new build waits
// beside the old one and the page says "A new version is ready" until the visitor reloads
// onto it. Needs a build (npm run build) and /usr/bin/chromium.
import { test } from "node:test";
import assert from "node:assert/strict";
import { cpSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { startServer } from "../scripts/serve.mjs";
import { DIST, launch, newPage, ready, WAIT } from "./harness.mjs";

/** Every file a page can ask for: dist/ without source maps, tarballs, the build's size report and the worker itself. */
function builtFiles(root) {
  const out = [];
  const walk = (d) => {
    for (const e of readdirSync(d, { withFileTypes: true })) {
      const p = path.join(d, e.name);
      if (e.isDirectory()) walk(p);
      else if (!/\.(map|tgz)$/.test(e.name) && !(d === root && ["sizes.json", "sw.js"].includes(e.name))) out.push(path.relative(root, p).split(path.sep).join("/"));
    }
  };
  walk(root);
  return out;
}

/** The version the controlling worker runs (its cache is `nopa-VERSION`). */
const controllerVersion = (page) =>
  page.evaluate(
    () =>
      new Promise((resolve) => {
        const ch = new MessageChannel();
        ch.port1.onmessage = (e) => resolve(e.data);
        navigator.serviceWorker.controller.postMessage({ type: "version" }, [ch.port2]);
      }),
  );

test("after one visit the site works with the server gone, and a new build waits for the visitor's reload", { timeout: 600_000 }, async (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), "nopa-offline-"));
  const root = path.join(dir, "site");
  cpSync(DIST, root, { recursive: true });
  let server = await startServer({ port: 0, root, host: "127.0.0.1" });
  const port = server.port;
  const context = await launch({ serviceWorkers: "allow" });
  t.after(async () => {
    await context.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  });
  const page = await newPage(context);
  const at = (p) => `http://127.0.0.1:${port}${p}`;
  await page.goto(at("/"));
  await ready(page);
  // Active only once its install (every file fetched into the cache) succeeded.
  const cached = await page.evaluate(async () => {
    await navigator.serviceWorker.ready;
    const names = (await caches.keys()).filter((k) => k.startsWith("nopa-"));
    const keys = await (await caches.open(names[0])).keys();
    return { names, files: keys.map((r) => new URL(r.url).pathname.slice(1)).sort() };
  });
  // The build's version, as the build wrote it into the worker.
  const version = readFileSync(path.join(root, "sw.js"), "utf8").match(/"([0-9a-f]{16})"/)[1];
  assert.deepEqual(cached.names, [`nopa-${version}`]);
  assert.deepEqual(cached.files, builtFiles(root).sort(), "every built file precached");
  const manifest = await page.evaluate(async () => (await fetch(document.querySelector('link[rel="manifest"]').href)).json());
  assert.equal(manifest.display, "standalone");
  assert.ok(manifest.icons.length >= 1);

  // The server is gone: nothing can come from the network.
  await server.close();
  await context.setOffline(true);
  await page.reload();
  await ready(page);
  assert.match(await page.textContent("#step"), /Step 0/);
  await page.goto(at("/lessons/"));
  await page.waitForSelector("#lesson-list li", { timeout: WAIT });
  await page.goto(at("/experiment/?protocol=pilot"));
  await page.waitForSelector("#s-consent:not([hidden])", { timeout: WAIT });
  assert.match(await page.textContent("#consent-text"), /five-minute/);
  await page.goto(at("/examples/"));
  assert.match(await page.textContent("h1"), /Scripting a helper/);
  // A directory without its slash is sent to it, so the page's relative files load.
  await page.goto(at("/lessons?x=1"));
  await page.waitForSelector("#lesson-list li", { timeout: WAIT });
  assert.equal(new URL(page.url()).pathname + new URL(page.url()).search, "/lessons/?x=1");
  assert.deepEqual(page.problems.pageErrors, []);

  // A new build on the same origin: the old pages keep the old build until the visitor reloads.
  await context.setOffline(false);
  writeFileSync(path.join(root, "sw.js"), readFileSync(path.join(root, "sw.js"), "utf8").replaceAll(version, "0123456789abcdef"));
  server = await startServer({ port, root, host: "127.0.0.1" });
  await page.goto(at("/"));
  await ready(page);
  await page.waitForSelector("#nopa-update", { timeout: WAIT });
  assert.match(await page.textContent("#nopa-update"), /A new version is ready/);
  assert.equal(await controllerVersion(page), version, "the page runs on the old build until it reloads");
  await Promise.all([page.waitForEvent("load", { timeout: WAIT }), page.click("#nopa-update button")]);
  await ready(page);
  assert.equal(await controllerVersion(page), "0123456789abcdef");
  assert.equal(await page.$("#nopa-update"), null);
  const left = await page.evaluate(async () => (await caches.keys()).filter((k) => k.startsWith("nopa-")));
  assert.deepEqual(left, ["nopa-0123456789abcdef"], "the old build's cache is gone");
});
