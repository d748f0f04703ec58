// Helpers, watch mode and the worker, in the built page (dist/), driven as a person would:
// the helper selector, the Play/Watch toggle, the Play/Pause/Step buttons. Plus checks that
// the game (wasm) lives in a Web Worker and that input pressed while a step is being
// computed is queued, not lost. Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { DIST, assertClean, launch, newPage, openDemo, runTimers, screenshot, serveDist, settled, WAIT, ready, stepNow } from "./harness.mjs";

const HP_GT_EPISODE = "/?apartment=3&task=setup_table&seed=1&helper=hp_gt";

async function waitStep(page, n) {
  await page.waitForFunction(
    (want) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) >= want,
    n,
    { timeout: WAIT, polling: 50 },
  );
}

/** Waits until nothing is in progress any more (the Stop button is disabled again). */
async function waitIdle(page) {
  await page.waitForFunction(() => document.querySelector("#stop")?.disabled === true, null, { timeout: WAIT, polling: 50 });
}

/** Whether Watch mode's planner plays on, as the page shows it (Pause enabled, Play not). */
async function running(page) {
  return page.evaluate(() => ({
    running: document.querySelector("#transport")?.dataset.running,
    play: document.querySelector("#watch-play")?.disabled,
    pause: document.querySelector("#watch-pause")?.disabled,
  }));
}
const PAUSED = { running: "false", play: false, pause: true };

async function fastest(page) {
  await page.focus("#speed");
  await page.keyboard.press("End");
  assert.match(await page.textContent("#speed-out"), /^20 /);
}

/** The helper's dot on the plan: its CSS transform (position) and the panel's "Last action". */
async function helperState(page) {
  return page.evaluate(() => ({
    pos: document.querySelector("#plan .agent-helper")?.style.transform ?? "",
    last: document.querySelector("#helper-last")?.textContent ?? "",
    holds: document.querySelector("#helper-holds")?.textContent ?? "",
  }));
}

/** The room ids on the plan, and the one "You" are in (from the menu detail). */
async function rooms(page) {
  return page.$$eval("#plan [data-kind=room]", (els) => els.map((e) => e.getAttribute("data-id")));
}

test("watch mode with HP_GT reaches the success screen", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: HP_GT_EPISODE });
  try {
    await ready(page);
    assert.equal(await stepNow(page), 0);
    assert.equal(await page.inputValue("#helper"), "hp_gt");
    assert.equal(await page.getAttribute("#mode-play", "aria-pressed"), "true");
    assert.equal(await page.isVisible("#transport"), false, "watch controls are hidden in Play mode");
    await fastest(page);

    // Switch to Watch: the controls appear, paused; the URL says so.
    await page.click("#mode-watch");
    await page.locator("#transport").waitFor({ state: "visible", timeout: WAIT });
    assert.equal(await page.getAttribute("#mode-watch", "aria-pressed"), "true");
    assert.match(page.url(), /[?&]mode=watch(&|$)/);
    assert.match(page.url(), /[?&]helper=hp_gt(&|$)/);
    assert.match(await page.textContent("#status"), /Watch mode/);
    assert.match(await page.textContent("#you-who"), /planner plays it/);
    assert.equal(await stepNow(page), 0, "switching to Watch does not play by itself");

    await page.click("#watch-play");
    const dialog = page.locator("#success");
    await dialog.waitFor({ state: "visible", timeout: WAIT });
    const text = await dialog.textContent();
    const m = /Task complete in (\d+) steps?/.exec(text ?? "");
    assert.ok(m, `success dialog reads: ${text}`);
    const steps = await stepNow(page);
    assert.equal(Number(m[1]), steps, "the dialog's step count equals the step counter");
    assert.ok(steps > 2 && steps < 250, `finished in ${steps} steps`);
    const goals = await page.$$eval("#goal li", (lis) => lis.map((li) => [Number(li.dataset.have), Number(li.dataset.need)]));
    assert.ok(goals.length > 0 && goals.every(([h, n]) => h >= n), `goal list not all done: ${JSON.stringify(goals)}`);
    // The episode is over: Play and Step are off, the helper took part.
    assert.equal(await page.isDisabled("#watch-play"), true);
    assert.equal(await page.isDisabled("#watch-step"), true);
    assert.notEqual((await helperState(page)).last, "—", "the helper never acted");
    const file = await screenshot(page, "watch-success", { fullPage: false });
    console.log(`watch mode with HP_GT: success in ${steps} steps; screenshot ${file}`);

    // "Watch again" restarts the same episode, still in Watch mode, and plays it.
    assert.match(await page.textContent("#play-again"), /Watch again/);
    await page.click("#play-again");
    await waitStep(page, 1);
    assert.match(page.url(), /apartment=3&task=setup_table&seed=1&helper=hp_gt&mode=watch/);
    await dialog.waitFor({ state: "visible", timeout: WAIT });
    assert.equal(await stepNow(page), steps, "the same episode, with the same seeds, plays the same way");
  } catch (e) {
    await screenshot(page, "watch-failure").catch(() => undefined);
    throw e;
  } finally {
    await close();
  }
});

test("the game runs in a Web Worker, not on the page's main thread", { timeout: 5 * 60_000 }, async () => {
  const server = await serveDist();
  const context = await launch();
  try {
    const page = await newPage(context);
    // Count every way of compiling or instantiating wasm on the page's main thread.
    // (Init scripts run in the page's frames only, not in its workers.)
    await page.addInitScript(() => {
      window.__wasmCalls = [];
      for (const k of ["instantiate", "instantiateStreaming", "compile", "compileStreaming"]) {
        const f = WebAssembly[k];
        WebAssembly[k] = function (...a) {
          window.__wasmCalls.push(k);
          return f.apply(this, a);
        };
      }
      const M = WebAssembly.Module;
      const I = WebAssembly.Instance;
      WebAssembly.Module = function (...a) {
        window.__wasmCalls.push("Module");
        return new M(...a);
      };
      WebAssembly.Instance = function (...a) {
        window.__wasmCalls.push("Instance");
        return new I(...a);
      };
    });
    await page.goto(new URL(HP_GT_EPISODE, server.url).href);
    await ready(page);

    // The flag the page sets from the worker's first message, {ready: true, inWorker}.
    assert.equal(await page.evaluate(() => window.nopaWorker), true);
    assert.equal(await page.getAttribute("body", "data-engine"), "worker");
    assert.match(await page.textContent("#engine"), /Web Worker/);

    // Exactly one worker, from worker.js; it runs in a WorkerGlobalScope and fetched the wasm.
    const workers = page.workers();
    assert.equal(workers.length, 1, `workers: ${workers.map((w) => w.url()).join(", ")}`);
    assert.match(workers[0].url(), /\/worker\.js$/);
    const inside = await workers[0].evaluate(() => ({
      scope: typeof WorkerGlobalScope !== "undefined" && self instanceof WorkerGlobalScope,
      wasm: performance
        .getEntriesByType("resource")
        .filter((e) => /\/nopa_bg\.wasm$/.test(e.name))
        .map((e) => e.initiatorType),
    }));
    assert.equal(inside.scope, true);
    assert.equal(inside.wasm.length, 1, "the worker fetched nopa_bg.wasm once");
    // The same, asked through the protocol ("diag").
    const diag = await page.evaluate(() => window.nopaClient.diag());
    assert.equal(diag.inWorker, true);
    assert.ok(diag.resources.some((r) => /\/nopa_bg\.wasm$/.test(r.name)), JSON.stringify(diag.resources));

    // The main thread fetched the worker script but not the wasm, and never compiled any.
    const mainRes = await page.evaluate(() => performance.getEntriesByType("resource").map((e) => e.name));
    assert.ok(mainRes.some((n) => /\/worker\.js$/.test(n)), `main-thread resources: ${mainRes.join(", ")}`);
    assert.ok(!mainRes.some((n) => /nopa_bg\.wasm/.test(n)), `the page itself fetched the wasm: ${mainRes.join(", ")}`);
    assert.deepEqual(await page.evaluate(() => window.__wasmCalls), []);
    // Nor does the page's bundle contain the wasm-bindgen glue (no Game of its own).
    const mainJs = await readFile(path.join(DIST, "main.js"), "utf8");
    assert.doesNotMatch(mainJs, /__wbindgen|RawGame|nopa_bg\.wasm/);

    // Playing still works through the worker, and still compiles nothing on the page.
    await page.click("#mode-watch");
    await page.click("#watch-step");
    await waitStep(page, 1);
    assert.deepEqual(await page.evaluate(() => window.__wasmCalls), []);
    assertClean(page);
  } finally {
    await context.close();
    await server.close();
  }
});

test("with HP_GT in play mode the helper moves while the visitor walks", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: HP_GT_EPISODE });
  try {
    await ready(page);
    await fastest(page);
    assert.equal(await page.getAttribute("#mode-play", "aria-pressed"), "true");
    const before = await helperState(page);
    assert.equal(before.last, "—");
    const ids = await rooms(page);
    const seen = [];
    // Walk between two rooms a few times (each walk is several steps): the world only
    // plays while the visitor does something, and the helper acts in every step after
    // its 2-step warm-up.
    for (let i = 0; i < 6 && (await stepNow(page)) < 12; i++) {
      await page.click(`#plan [data-kind=room][data-id="${ids[i % 2 === 0 ? 0 : ids.length - 1]}"]`);
      const item = page.locator("#menu button.menu-item", { hasText: /^Walk to / });
      await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
      if ((await item.count()) === 0) {
        await page.keyboard.press("Escape");
        continue;
      }
      const s0 = await stepNow(page);
      await item.first().click();
      await waitStep(page, s0 + 1);
      await waitIdle(page);
      seen.push(await helperState(page));
    }
    assert.ok((await stepNow(page)) > 2, "the visitor never got past the warm-up");
    const after = await helperState(page);
    assert.notEqual(after.pos, before.pos, `the helper did not move: ${JSON.stringify(seen)}`);
    assert.ok(
      seen.some((s) => s.last !== "—" && !/^Wait$/i.test(s.last)),
      `the helper only waited: ${JSON.stringify(seen.map((s) => s.last))}`,
    );
    await screenshot(page, "play-helper", { fullPage: false });
  } finally {
    await close();
  }
});

test("watch mode: plan clicks do not act, Play mode hands control back, helper and mode are in the URL", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=none&mode=watch", clock: true });
  try {
    await ready(page);
    // The mode comes from the URL; the helper selector offers NOPA first, then none / HP_GT / HP_RG and the rest.
    assert.equal(await page.getAttribute("#mode-watch", "aria-pressed"), "true");
    assert.equal(await page.isVisible("#transport"), true);
    const helpers = await page.$$eval("#helper option", (os) => os.map((o) => [o.value, o.textContent]));
    assert.deepEqual(
      helpers.map((h) => h[0]),
      [
        "nopa",
        "none",
        "hp_gt",
        "hp_rg",
        "hp_gpn",
        "af_gpn",
        "empowerment",
        "ours_rg",
        "ours_noinvplan",
        "ours_noreturn",
        "nopa_gpns",
        "hp_gpn_gpns",
      ],
    );
    assert.equal(await page.inputValue("#helper"), "none", "the URL's helper=none wins over the default");
    assert.match(helpers[0][1], /NOPA/);
    assert.match(helpers[2][1], /HP_GT/);
    assert.match(helpers[3][1], /HP_RG/);

    // A click on the plan opens a menu that offers nothing but leaving watch mode.
    const ids = await rooms(page);
    await page.click(`#plan [data-kind=room][data-id="${ids[ids.length - 1]}"]`);
    await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
    assert.match(await page.textContent("#menu"), /Watch mode is on/);
    assert.equal(await page.locator("#menu button.menu-item", { hasText: /^Walk to / }).count(), 0);
    await page.keyboard.press("Escape");
    assert.equal(await stepNow(page), 0);

    // Step plays exactly one step: once its reply is drawn, the page shows itself paused,
    // and firing every timer it set (a next step would be due within 1/speed s) sends
    // nothing more to the worker.
    await page.click("#watch-step");
    await waitStep(page, 1);
    assert.deepEqual(await running(page), PAUSED, "Step leaves the planner paused");
    assert.equal(await runTimers(page), 0, "Step played on: the page asked the worker for more steps");
    assert.equal(await stepNow(page), 1, "Step plays one step, then waits");
    // Play and Pause: the step on its way when Pause is pressed still comes back; after it
    // the page shows itself paused and its timers send nothing more.
    await page.click("#watch-play");
    await waitStep(page, 3);
    await page.click("#watch-pause");
    await settled(page);
    const paused = await stepNow(page);
    assert.ok(paused >= 3, `step ${paused}`);
    assert.deepEqual(await running(page), PAUSED, "Pause leaves the planner paused");
    assert.equal(await runTimers(page), 0, "after Pause the page still asked the worker for steps");
    assert.equal(await stepNow(page), paused, "Pause stops the planner");

    // The menu's "Switch to Play mode" hands control to the visitor, mid-episode.
    await page.click(`#plan [data-kind=room][data-id="${ids[0]}"]`);
    await page.locator("#menu button.menu-item", { hasText: "Switch to Play mode" }).click();
    await page.waitForFunction(() => document.querySelector("#mode-play")?.getAttribute("aria-pressed") === "true", null, { timeout: WAIT });
    assert.match(page.url(), /[?&]mode=play(&|$)/);
    assert.equal(await page.isVisible("#transport"), false);
    assert.equal(await stepNow(page), paused, "switching mode keeps the episode");
    await page.click(`#plan [data-kind=room][data-id="${ids[ids.length - 1]}"]`);
    await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
    const walk = page.locator("#menu button.menu-item", { hasText: /^Walk to / });
    if ((await walk.count()) === 0) {
      // Already there: any other room will do.
      await page.keyboard.press("Escape");
      await page.click(`#plan [data-kind=room][data-id="${ids[0]}"]`);
      await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
    }
    await walk.first().click();
    await waitStep(page, paused + 1);
    await waitIdle(page);

    // Changing the helper restarts the episode with it and puts it in the URL.
    await page.selectOption("#helper", "hp_rg");
    await page.waitForFunction(() => new URL(location.href).searchParams.get("helper") === "hp_rg", null, { timeout: WAIT });
    await page.waitForFunction(() => document.querySelector("#step")?.textContent === "Step 0", null, { timeout: WAIT });
    assert.equal(await page.getAttribute("#plan", "data-helper"), "hp_rg");
    // A link with ?helper= reproduces it; nonsense falls back to the default, NOPA.
    await page.goto(new URL("/?apartment=0&task=setup_table&seed=1&helper=bogus&mode=nope", page.url()).href);
    await ready(page);
    assert.equal(await page.inputValue("#helper"), "nopa");
    assert.match(page.url(), /helper=nopa&mode=play/);
  } finally {
    await close();
  }
});

test("input pressed while a step is being computed is queued, not lost", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: `${HP_GT_EPISODE}&mode=watch`, clock: true });
  try {
    await ready(page);
    // Three Step presses in one go: the first sends a tick, the other two arrive while it
    // is in flight and must each play a step afterwards.
    await page.evaluate(() => {
      const b = document.querySelector("#watch-step");
      b.click();
      b.click();
      b.click();
    });
    await waitStep(page, 3);
    // Exactly three: every reply is in (a fourth step would have been asked for at once or
    // by a timer, and fired now), and the page shows itself paused.
    assert.equal(await runTimers(page), 0, "after the third step the page still asked the worker for steps");
    assert.equal(await stepNow(page), 3, "three Step presses played more than three steps");
    assert.deepEqual(await running(page), PAUSED);

    // Play mode: choose a walk and press Stop before its first step has come back. The
    // walk plays that one step, then the queued Stop ends it.
    await page.click("#mode-play");
    await page.waitForFunction(() => document.querySelector("#mode-play")?.getAttribute("aria-pressed") === "true", null, { timeout: WAIT });
    const ids = await rooms(page);
    let walk = null;
    for (const id of [...ids].reverse()) {
      await page.click(`#plan [data-kind=room][data-id="${id}"]`);
      await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
      const item = page.locator("#menu button.menu-item", { hasText: /^Walk to / });
      if ((await item.count()) > 0) {
        walk = item.first();
        break;
      }
      await page.keyboard.press("Escape");
    }
    assert.ok(walk, "no room to walk to");
    await walk.evaluate((b) => {
      b.click();
      document.querySelector("#stop").click();
    });
    await waitStep(page, 4);
    // Stop is disabled again once the worker's reply says the walk is over (after the
    // Stop, or, if it was lost, at the end of the walk); then the page's timers send nothing more.
    await waitIdle(page);
    assert.equal(await runTimers(page), 0, "after the walk stopped the page still asked the worker for steps");
    assert.equal(await stepNow(page), 4, "the walk went on after Stop");
    assert.match(await page.textContent("#status"), /Stopped/);
  } finally {
    await close();
  }
});
