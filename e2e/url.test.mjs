// Bad values in a link are not used, and the status line says which and what was used
// instead; the paper's task names are accepted and written back as the task's id.
//
//   node --test e2e/url.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { openDemo, ready, WAIT } from "./harness.mjs";

test("a link with bad values says what it used instead; paper task names are accepted", { timeout: 5 * 60_000 }, async () => {
  const { page, url, close } = await openDemo({ pathname: "/?apartment=99&seed=abc&task=get%20snacks&helper=evil" });
  try {
    await ready(page);
    // The status line stays short; the notice lists each value on its own line.
    assert.match(await page.textContent("#status"), /^3 values of the link could not be used: see the notice at the top\.$/);
    const items = await page.$$eval("#notice li", (lis) => lis.map((li) => li.textContent));
    assert.equal(items.length, 3, items.join(" | "));
    const status = items.join(" | ");
    for (const want of [
      "apartment=99 is not an apartment (0–6); apartment 0 is used",
      "seed=abc is not a seed",
      "seed 1 is used",
      "helper=evil is not a helper",
      "helper nopa is used",
    ]) {
      assert.ok(status.includes(want), `the notice says "${want}": ${status}`);
    }
    assert.doesNotMatch(status, /task=/, "a paper task name is not a bad value");
    // The same, in the notice under the header (it stays; the status line moves on).
    assert.equal(await page.isVisible("#notice"), true);
    const notice = await page.textContent("#notice");
    assert.ok(notice.includes("apartment=99 is not an apartment (0–6); apartment 0 is used"), notice);
    assert.ok(notice.includes("helper=evil is not a helper"), notice);
    // Each line is short enough for a phone, and the notice can be dismissed.
    assert.ok(items.every((t) => t.length <= 120), items.join(" | "));
    await page.click("#notice .notice-close");
    assert.equal(await page.isVisible("#notice"), false);
    assert.equal(await page.inputValue("#task"), "watch_tv");
    assert.equal(await page.inputValue("#apartment"), "0");
    assert.equal(await page.inputValue("#seed"), "1");
    assert.equal(await page.inputValue("#helper"), "nopa");
    const u = new URL(page.url());
    assert.equal(u.searchParams.get("task"), "watch_tv");
    assert.equal(u.searchParams.get("apartment"), "0");
    assert.equal(u.searchParams.get("seed"), "1");
    assert.equal(u.searchParams.get("helper"), "nopa");

    // Other spellings of the paper's names, and the remaining checks.
    await page.goto(new URL("/?task=Stock-Fridge&seed=5", url).href);
    await ready(page);
    assert.equal(await page.inputValue("#task"), "put_fridge");
    assert.equal(new URL(page.url()).searchParams.get("task"), "put_fridge");
    assert.match(await page.textContent("#status"), /Your turn/, "a good link has no notice");
    assert.equal(await page.isVisible("#notice"), false, "a good link has no notice");

    await page.goto(new URL("/?task=nonsense&mode=xyz&compare=bogus", url).href);
    await ready(page);
    const status2 = await page.textContent("#notice");
    for (const want of ["task=nonsense is not a task", "task setup_table is used", "mode=xyz is not a mode", "play mode is used", "compare=bogus is not a helper"]) {
      assert.ok(status2.includes(want), `the notice says "${want}": ${status2}`);
    }
    const u2 = new URL(page.url());
    assert.equal(u2.searchParams.get("task"), "setup_table");
    assert.equal(u2.searchParams.get("mode"), "play");
    assert.equal(u2.searchParams.get("compare"), null);
  } finally {
    await close();
  }
});

test("a Teach value out of range and bad Seed box values get a notice naming them and what was used", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=1&task=prepare_meal&seed=4&k=100000" });
  try {
    await ready(page);
    assert.equal(await page.inputValue("#task"), "prepare_food", "the paper's name, read by Rust's TaskType::parse");
    const notice = await page.textContent("#notice");
    assert.match(notice, /k=100000 .*the helper's own value is used/);
    // A restart does not repeat the link's notice; the values shown are the ones used.
    await page.fill("#seed", "-1");
    await page.press("#seed", "Enter");
    await page.waitForFunction(() => /Seed -1 /.test(document.querySelector("#notice")?.textContent ?? ""), null, { timeout: WAIT });
    assert.match(await page.textContent("#notice"), /Seed -1 is not a seed .*; seed 1 is used/);
    assert.doesNotMatch(await page.textContent("#notice"), /k=100000/);
    assert.equal(await page.inputValue("#seed"), "1");
    assert.equal(new URL(page.url()).searchParams.get("seed"), "1");
    await page.fill("#seed", "");
    await page.press("#seed", "Enter");
    await page.waitForFunction(() => /Seed \(empty\)/.test(document.querySelector("#notice")?.textContent ?? ""), null, { timeout: WAIT });
    assert.match(await page.textContent("#notice"), /seed 1 is used/);
    assert.equal(await page.inputValue("#seed"), "1");
    // A good value clears the notice.
    await page.fill("#seed", "7");
    await page.press("#seed", "Enter");
    await page.waitForFunction(() => new URL(location.href).searchParams.get("seed") === "7" && document.querySelector("#notice")?.hidden === true, null, { timeout: WAIT });
  } finally {
    await close();
  }
});
