// Helpers for browser tests (node --test e2e/*.test.mjs), driving Debian's /usr/bin/chromium
// through playwright-core (never `playwright install`: no browser downloads here).
//
//   import { launch, serveDist, newPage, assertClean, screenshot } from "./harness.mjs";
//   const browser = await launch();           // persistent context in a fresh temp profile
//   const server = await serveDist();         // dist/ on 127.0.0.1:<random>
//   const page = await newPage(browser);      // records console errors + third-party requests
//   await page.goto(server.url);
//   ...
//   assertClean(page);                        // throws on console/page errors or non-local requests
//   await screenshot(page, "smoke");          // artifacts/smoke.png
//   await browser.close(); await server.close();
//
// or, in one go: const { page, url, close } = await openDemo(); ... await close(); (close asserts clean)
import assert from "node:assert/strict";
import { mkdir, mkdtemp, rm } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../scripts/serve.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
export const ARTIFACTS = path.join(ROOT, "artifacts");
export const DIST = path.join(ROOT, "dist");
export const CHROMIUM_PATH = process.env.CHROMIUM_PATH || "/usr/bin/chromium";
export const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--headless",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];
const LOCAL_HOSTS = new Set(["localhost", "127.0.0.1", "[::1]", "::1"]);

/** True for URLs that stay on this machine (or never hit the network: data:, blob:, about:, ...). */
export function isLocalUrl(url) {
  let u;
  try {
    u = new URL(url);
  } catch {
    return false;
  }
  if (u.protocol !== "http:" && u.protocol !== "https:" && u.protocol !== "ws:" && u.protocol !== "wss:") return true;
  return LOCAL_HOSTS.has(u.hostname) || u.hostname.endsWith(".localhost");
}

/**
 * Launch headless Chromium with a fresh temporary user-data-dir.
 * Returns the playwright BrowserContext; its close() also deletes the profile directory.
 * Requests to non-local hosts are aborted and recorded on every page (see newPage / assertClean).
 * The site's service worker is blocked unless `serviceWorkers: "allow"`: a test that serves
 * its own version of a page must get that page, not the precached one (e2e/offline.test.mjs
 * tests the worker itself).
 */
export async function launch({ viewport = { width: 1280, height: 800 }, serviceWorkers = "block", ...options } = {}) {
  const userDataDir = await mkdtemp(path.join(tmpdir(), "nopa-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM_PATH,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport,
    serviceWorkers,
    ...options,
  });
  context.nopaExternal = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (isLocalUrl(url)) return route.continue();
    context.nopaExternal.push(url);
    return route.abort("blockedbyclient");
  });
  const close = context.close.bind(context);
  context.close = async (...args) => {
    try {
      await close(...args);
    } finally {
      await rm(userDataDir, { recursive: true, force: true });
    }
  };
  context.userDataDir = userDataDir;
  return context;
}

/** Serve dist/ on 127.0.0.1 with a random port. Resolves to { url, port, close }. */
export async function serveDist({ root = DIST, handle = null } = {}) {
  return startServer({ port: 0, root, host: "127.0.0.1", handle });
}

/**
 * Attach recorders to a page: page.problems = { consoleErrors, pageErrors, externalRequests, failedRequests }.
 * (The first page of a persistent context is reused if it is still blank.)
 */
export function watch(page) {
  const problems = { consoleErrors: [], pageErrors: [], externalRequests: [], failedRequests: [] };
  page.on("console", (msg) => {
    if (msg.type() === "error") {
      const loc = msg.location();
      problems.consoleErrors.push(`${msg.text()}${loc?.url ? ` (${loc.url}:${loc.lineNumber})` : ""}`);
    }
  });
  page.on("pageerror", (err) => problems.pageErrors.push(String(err?.stack || err)));
  page.on("request", (req) => {
    if (!isLocalUrl(req.url())) problems.externalRequests.push(req.url());
  });
  page.on("response", (res) => {
    if (res.status() >= 400 && isLocalUrl(res.url())) problems.failedRequests.push(`${res.status()} ${res.url()}`);
  });
  page.problems = problems;
  return page;
}

/** A new watched page in the context returned by launch(). */
export async function newPage(context) {
  const blank = context.pages().find((p) => p.url() === "about:blank" && !p.problems);
  return watch(blank || (await context.newPage()));
}

/** Fail (AssertionError) if the page logged errors, threw, had local 4xx/5xx responses or asked for a third-party host. */
export function assertClean(page, { allowConsoleErrors = [] } = {}) {
  const p = page.problems;
  assert.ok(p, "page is not watched: use newPage()/watch()");
  const external = [...new Set([...p.externalRequests, ...(page.context().nopaExternal || [])])];
  const consoleErrors = p.consoleErrors.filter((e) => !allowConsoleErrors.some((re) => re.test(e)));
  assert.deepEqual(external, [], `page made third-party requests:\n  ${external.join("\n  ")}`);
  assert.deepEqual(p.pageErrors, [], `uncaught page errors:\n  ${p.pageErrors.join("\n  ")}`);
  assert.deepEqual(p.failedRequests, [], `failed requests:\n  ${p.failedRequests.join("\n  ")}`);
  assert.deepEqual(consoleErrors, [], `console errors:\n  ${consoleErrors.join("\n  ")}`);
}

/** Save a PNG to artifacts/NAME.png (git-ignored). Returns the path. */
export async function screenshot(page, name, { fullPage = true } = {}) {
  await mkdir(ARTIFACTS, { recursive: true });
  const file = path.join(ARTIFACTS, `${name.replace(/[^\w.-]+/g, "_")}.png`);
  await page.screenshot({ path: file, fullPage });
  return file;
}

/**
 * Browser + server + watched page on `pathname` (default "/"), waiting for `waitUntil` (default "load").
 * With `clock`, the page's timers run on Playwright's clock (time flows as usual until
 * {@link runTimers}); it also fakes `performance`, whose resource entries then read empty.
 * close() asserts the page is clean (unless { check: false }), then shuts everything down.
 */
export async function openDemo({ pathname = "/", waitUntil = "load", clock = false, ...launchOptions } = {}) {
  const server = await serveDist();
  let context;
  try {
    context = await launch(launchOptions);
    if (clock) await context.clock.install();
    const page = await newPage(context);
    await page.goto(new URL(pathname, server.url).href, { waitUntil });
    return {
      page,
      context,
      url: server.url,
      close: async ({ check = true } = {}) => {
        try {
          if (check) assertClean(page);
        } finally {
          await context.close();
          await server.close();
        }
      },
    };
  } catch (e) {
    await context?.close();
    await server.close();
    throw e;
  }
}

/** Generous: the machine is slow and shared. These are waits, not timing assertions. */
export const WAIT = 120_000;

/** Waits until the page has drawn its first view. */
export async function ready(page) {
  await page.waitForFunction(() => window.nopaReady === true, null, { timeout: WAIT });
}

/** How many episodes the demo has drawn so far (its `body[data-episodes]`); hand it to {@link newEpisode}. */
export async function episodesShown(page) {
  return page.evaluate(() => Number(document.body.dataset.episodes ?? 0));
}

/**
 * Waits for the demo's own signal that it drew an episode after the `before`-th one
 * (`body[data-episodes]`, set once the worker's episode is on the plan), never for the URL,
 * which is written before the episode exists. Resolves with the episode's key,
 * "apartment/task/seed/helper" (`body[data-episode]`).
 */
export async function newEpisode(page, before) {
  await page.waitForFunction((n) => Number(document.body.dataset.episodes ?? 0) > n, before, { timeout: WAIT });
  return page.evaluate(() => document.body.dataset.episode);
}

/**
 * Waits until the episode the demo has drawn was started with a link whose parameters
 * match `want` (`{k: "5", uniform: null}`: null for "not in the link"); the page's own
 * signal (`body[data-link]`, set when the episode is drawn), never the address bar, which
 * is written before the worker has made the episode.
 */
export async function drawnWith(page, want) {
  await page.waitForFunction(
    (w) => {
      const q = new URLSearchParams(document.body.dataset.link ?? "");
      return Object.entries(w).every(([k, v]) => q.get(k) === v);
    },
    want,
    { timeout: WAIT, polling: 50 },
  );
}

/** On the study page: waits for its reply to the last input (input accepted again, or the trial over). */
export async function studyReplied(page) {
  await page.waitForFunction(() => window.nopaStudy?.accepting === true || window.nopaStudy?.stage === "questions", null, { timeout: WAIT, polling: 50 });
}

/**
 * On the study page: opens the menu of the plan entity `sel` by keyboard and takes the item
 * labelled `label` (or the first action); with no action there, closes the menu. Resolves
 * with whether an action was taken, once the page has replied.
 */
export async function studyTake(page, sel, label = null) {
  await page.focus(sel);
  await page.keyboard.press("Enter");
  await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
  const items = label ? page.locator("#menu button.menu-item", { hasText: label }) : page.locator("#menu button.menu-item:not(.cancel)");
  if ((await items.count()) === 0) {
    await page.locator("#menu button.menu-item.cancel").click();
    return false;
  }
  await items.first().click();
  await studyReplied(page);
  return true;
}

/** The step counter as a number. */
export async function stepNow(page) {
  const t = await page.textContent("#step");
  const m = /Step (\d+)/.exec(t ?? "");
  if (!m) throw new Error(`#step reads "${t}"`);
  return Number(m[1]);
}

/**
 * Waits until the worker has answered every request the page's game sent, and the page has
 * drawn the replies. A probe request (`diag`) is answered after everything sent before it;
 * if the game's driver drew replies meanwhile (`window.nopaReplies`), one of them may have
 * sent the next request at once, so it probes again. Resolves with the number of replies
 * the driver drew meanwhile (0: nothing was on its way).
 *
 * A step the page has only scheduled (a timer, at the chosen speed) is not waited for: use
 * {@link runTimers} for "nothing more will play".
 */
export async function settled(page) {
  return page.evaluate(async () => {
    const count = () => window.nopaReplies ?? 0;
    const start = count();
    for (;;) {
      const before = count();
      await window.nopaClient.diag();
      if (count() === before) return before - start;
    }
  });
}

/**
 * Fires at once every timer the page has set for the next `ms` of its clock (the next step
 * at the chosen speed, even at 1 step/s), then waits, as {@link settled} does, for the
 * worker's replies to whatever that sent. Needs `openDemo({ clock: true })`. Resolves with
 * the number of replies the game's driver drew meanwhile.
 */
export async function runTimers(page, ms = 5_000) {
  const replies = () => page.evaluate(() => window.nopaReplies ?? 0);
  const before = await replies();
  // Replies can come in while the clock runs (it yields between timers): count from before.
  await page.clock.runFor(ms);
  await settled(page);
  return (await replies()) - before;
}

/** A small seeded generator for simulated participants' picks (test-side only). */
export function lcg(seed) {
  let s = seed >>> 0;
  return () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32);
}

/** `n` Prolific-style participant ids (24 hex digits) from a seeded generator. */
export function prolificIds(n, seed) {
  const rnd = lcg(seed);
  return Array.from({ length: n }, () => Array.from({ length: 24 }, () => Math.floor(rnd() * 16).toString(16)).join(""));
}

/** Waits until the study page's screen `#id` is shown. */
export async function visible(page, id) {
  await page.waitForSelector(`#${id}:not([hidden])`, { timeout: WAIT });
}

/** One study choice by keyboard: a random room or piece of furniture, Enter, its first action. */
export async function studyActOnce(page, rnd) {
  const sels = await page.$$eval('#plan [data-kind="room"], #plan [data-kind="furniture"]', (els) =>
    els.map((e) => `#plan [data-kind="${e.getAttribute("data-kind")}"][data-id="${e.getAttribute("data-id")}"]`),
  );
  return studyTake(page, sels[Math.floor(rnd() * sels.length)]);
}
