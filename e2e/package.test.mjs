// The npm package's scripting API, as a researcher uses it: the example page loads
// npm/api.js with no bundler, and a click plays a whole episode with NOPA helping.
//
//   node --test e2e/package.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtemp, rm } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { launch, newPage, assertClean, openDemo, serveDist, WAIT } from "./harness.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");

test("the example page scripts a NOPA helper from plain JavaScript", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/examples/" });
  try {
    await page.waitForSelector("#run:not([disabled])", { timeout: WAIT });
    await page.selectOption("#apartment", "3");
    await page.selectOption("#task", "setup_table");
    await page.fill("#seed", "2");
    await page.selectOption("#helper", "nopa");
    await page.click("#run");
    await page.waitForFunction(() => document.querySelector("#out")?.dataset.success !== undefined, null, { timeout: WAIT });
    const out = await page.$eval("#out", (e) => ({ text: e.textContent, ...e.dataset }));
    assert.equal(out.success, "true", out.text);
    assert.match(out.text, /^Goal: Put /);
    assert.match(out.hash, /^[0-9a-f]{16}$/);
    assert.match(out.text, /Belief: \d+ of \d+ particles alive/);
    // The second part: a script in the helper seat, beside the planner, to the end.
    assert.match(out.text, /Helper seat \(a script that follows the main agent\): (success|step_limit|stuck) after \d+ steps; trajectory [0-9a-f]{16}/);
    // Playing it again from the same inputs gives the same trajectory.
    await page.click("#run");
    await page.waitForFunction((h) => document.querySelector("#out")?.textContent.startsWith("Goal") && document.querySelector("#out").dataset.hash === h, out.hash, { timeout: WAIT });
    const again = await page.$eval("#out", (e) => e.dataset.steps);
    assert.equal(again, out.steps, "same seed, same trajectory");
  } finally {
    await close();
  }
});

test("the package works bundled by Vite, wasm asset included", { timeout: 5 * 60_000 }, async () => {
  const { build } = await import("vite");
  const out = await mkdtemp(path.join(tmpdir(), "nopa-vite-"));
  let server;
  let browser;
  try {
    await build({
      root: path.join(ROOT, "e2e", "fixtures", "vite-app"),
      logLevel: "warn",
      configFile: false,
      resolve: { alias: { "nopa-owah": path.join(ROOT, "npm", "api.js") } },
      build: { outDir: out, emptyOutDir: true },
    });
    server = await serveDist({ root: out });
    browser = await launch();
    const page = await newPage(browser);
    await page.goto(server.url);
    await page.waitForFunction(() => document.querySelector("#out")?.textContent !== "loading", null, { timeout: WAIT });
    const r = JSON.parse(await page.textContent("#out"));
    assert.equal(r.success, true);
    assert.match(r.hash, /^[0-9a-f]{16}$/);
    assertClean(page);
  } finally {
    await browser?.close();
    await server?.close();
    await rm(out, { recursive: true, force: true });
  }
});
