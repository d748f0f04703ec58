// The npm package's scripting API, as a researcher uses it: the example page loads
// npm/api.js with no bundler, and a click plays a whole episode with NOPA helping.
//
//   node --test e2e/package.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { openDemo, WAIT } from "./harness.mjs";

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
    // Playing it again from the same inputs gives the same trajectory.
    await page.click("#run");
    await page.waitForFunction((h) => document.querySelector("#out")?.textContent.startsWith("Goal") && document.querySelector("#out").dataset.hash === h, out.hash, { timeout: WAIT });
    const again = await page.$eval("#out", (e) => e.dataset.steps);
    assert.equal(again, out.steps, "same seed, same trajectory");
  } finally {
    await close();
  }
});
