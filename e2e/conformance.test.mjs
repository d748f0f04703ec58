// Same seed, same episode, on every surface (PettingZoo's api_test is the model): for every
// helper of the registry, the npm package (its Rollout, and a loop of World, Planner and
// Helper) and the demo page played in Watch mode give the golden trajectories of
// tests/golden/helpers.json, which `cargo test --test it conformance::` checks natively against
// the rollout, `owah run --json` and the page's session. Plus Step back as a visitor uses
// it: undo then step again is the same step, in Watch and in Play mode, past a walk.
//
//   node --test e2e/conformance.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { openDemo, ready, stepNow, WAIT } from "./harness.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const golden = JSON.parse(await readFile(path.join(ROOT, "tests", "golden", "helpers.json"), "utf8"));
const helpers = Object.keys(golden[0].helpers).sort();
const external = JSON.parse(await readFile(path.join(ROOT, "tests", "golden", "external_helper.json"), "utf8"));

test("the npm package gives the golden trajectory of every helper", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/examples/" });
  try {
    const got = await page.evaluate(async (cases) => {
      const api = await import("/npm/api.js");
      await api.init();
      const out = [];
      for (const c of cases) {
        for (const h of Object.keys(c.helpers)) {
          const ep = api.Episode.sample(c.apartment, c.task, c.seed);
          const r = new api.Rollout(ep, { helper: h, seed: c.seed });
          r.run();
          // The same episode from the pieces, with the warm-up written out.
          const world = new api.World(ep, c.seed);
          const main = new api.Planner(ep, c.seed);
          const helper = new api.Helper(ep, h, c.seed);
          while (!world.success() && world.steps < 250) world.step(main.act(world), world.steps < 2 ? { type: "noop" } : helper.act(world));
          out.push({ task: c.task, helper: h, steps: r.steps, success: r.success(), final: r.hash(), trajectory: r.trajectoryHash(), pieces: world.hash(), piecesSteps: world.steps });
          [r, world, main, helper, ep].forEach((x) => x.free());
        }
      }
      return out;
    }, golden);
    assert.equal(got.length, golden.length * helpers.length);
    for (const g of got) {
      const want = golden.find((c) => c.task === g.task).helpers[g.helper];
      assert.equal(g.trajectory, want.trajectory_hash, `${g.helper} on ${g.task}: Rollout`);
      assert.equal(g.final, want.final_hash, `${g.helper} on ${g.task}: final state`);
      assert.equal(g.steps, want.steps);
      assert.equal(g.pieces, want.final_hash, `${g.helper} on ${g.task}: World + Planner + Helper`);
      assert.equal(g.piecesSteps, want.steps);
    }
  } finally {
    await close();
  }
});

test("the npm package's Rollout with an external helper plays the golden action list to its trajectory", { timeout: 5 * 60_000 }, async () => {
  const c = golden[external.case];
  const want = c.helpers[external.same_as];
  const { page, close } = await openDemo({ pathname: "/examples/" });
  try {
    const got = await page.evaluate(async ({ c, actions }) => {
      const api = await import("/npm/api.js");
      await api.init();
      const ep = api.Episode.sample(c.apartment, c.task, c.seed);
      const r = new api.Rollout(ep, { seed: c.seed, external_helper: true });
      const waits = [];
      for (const a of actions) {
        if (r.end()) break;
        waits.push(r.awaiting());
        if (r.steps >= 2) r.chooseHelper(a);
        r.step();
      }
      // A script that chooses nothing is waited for, and the step plays nothing.
      const out = { steps: r.steps, success: r.success(), final: r.hash(), trajectory: r.trajectoryHash(), waits };
      [r, ep].forEach((x) => x.free());
      return out;
    }, { c, actions: external.actions });
    assert.equal(got.trajectory, want.trajectory_hash, `the actions of ${external.same_as}, chosen from outside`);
    assert.equal(got.final, want.final_hash);
    assert.equal(got.steps, want.steps);
    assert.deepEqual(got.waits.slice(0, 3), [null, null, "helper"], "the warm-up plays by itself; then the helper seat is waited for");
  } finally {
    await close();
  }
});

/** Sets the watch speed to its fastest (End on the slider, as a person would). */
async function fastest(page) {
  await page.focus("#speed");
  await page.keyboard.press("End");
}

test("the demo page in Watch mode gives the golden trajectory of every helper", { timeout: 15 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?mode=watch" });
  try {
    for (const c of golden) {
      for (const h of helpers) {
        const want = c.helpers[h];
        await page.goto(new URL(`/?apartment=${c.apartment}&task=${c.task}&seed=${c.seed}&helper=${h}&mode=watch`, page.url()).href);
        await ready(page);
        assert.equal(await stepNow(page), 0);
        await fastest(page);
        await page.click("#watch-play");
        // Every golden episode ends in success: the success dialog says so.
        assert.equal(want.success, true);
        await page.waitForFunction(() => document.querySelector("#success")?.open === true, null, { timeout: WAIT, polling: 50 });
        await page.waitForFunction((n) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) === n, want.steps, { timeout: WAIT, polling: 50 });
        assert.equal(await page.textContent("#hash"), want.final_hash, `${h} on ${c.task} ${c.seed}`);
      }
    }
  } finally {
    await close();
  }
});

/** Waits until the page shows step `n` (the worker's reply has been drawn). */
async function atStep(page, n) {
  await page.waitForFunction((want) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) === want, n, { timeout: WAIT, polling: 50 });
}

test("Step back then Step repeats the same step, in Watch and in Play mode", { timeout: 10 * 60_000 }, async () => {
  const c = golden[0];
  const base = `/?apartment=${c.apartment}&task=${c.task}&seed=${c.seed}&helper=nopa`;
  const { page, close } = await openDemo({ pathname: `${base}&mode=watch` });
  try {
    // Watch: nine steps, each undone and played again.
    await ready(page);
    for (let n = 1; n <= 9; n++) {
      await page.click("#watch-step");
      await atStep(page, n);
      const first = await page.textContent("#hash");
      await page.click("#step-back");
      await atStep(page, n - 1);
      await page.click("#watch-step");
      await atStep(page, n);
      assert.equal(await page.textContent("#hash"), first, `watch: step ${n} differs after Step back`);
    }
    // Play: a long walk goes on by itself; Step back in the middle of it undoes the whole
    // walk (one choice of the visitor's), and choosing the walk again replays it exactly.
    await page.goto(new URL(`${base}&mode=play`, page.url()).href);
    await ready(page);
    // Every (step, hash) the page draws, as it draws them.
    await page.evaluate(() => {
      window.__seen = {};
      const note = () => {
        const n = Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]);
        window.__seen[n] = document.querySelector("#hash")?.textContent;
      };
      new MutationObserver(note).observe(document.querySelector("#hash"), { childList: true, characterData: true, subtree: true });
      note();
    });
    // The room farthest from "You" on the plan: a walk of several steps.
    const far = await page.evaluate(() => {
      const you = document.querySelector("#plan .agent-main")?.getBoundingClientRect();
      const rooms = [...document.querySelectorAll("#plan [data-kind=room]")];
      const d = (e) => {
        const r = e.getBoundingClientRect();
        return Math.hypot(r.x + r.width / 2 - you.x, r.y + r.height / 2 - you.y);
      };
      return rooms.sort((a, b) => d(b) - d(a))[0].getAttribute("data-id");
    });
    const walk = async () => {
      await page.click(`#plan [data-kind=room][data-id="${far}"]`);
      await page.locator("#menu button", { hasText: /^Walk to/ }).first().click();
    };
    await walk();
    await atStep(page, 2);
    await page.click("#step-back");
    await page.waitForFunction(() => /Stepped back to step/.test(document.querySelector("#status")?.textContent ?? ""), null, { timeout: WAIT });
    // Stopped: nothing is in progress, and the walk is undone from its first step.
    await page.waitForFunction(() => document.querySelector("#stop")?.disabled === true, null, { timeout: WAIT, polling: 50 });
    const seen = await page.evaluate(() => window.__seen);
    assert.ok(seen[2], `the walk had played 2 steps (seen: ${Object.keys(seen)})`);
    assert.equal(await stepNow(page), 0, "one press undoes the whole walk");
    assert.equal(await page.textContent("#hash"), seen[0], "Step back shows the state before the walk");
    await walk();
    await atStep(page, 2);
    assert.equal(await page.textContent("#hash"), seen[2], "play: the walk's step 2 differs after Step back");
    // A wait is one choice of one step (after Stop has come back: Wait is enabled again).
    await page.click("#stop");
    await page.waitForFunction(() => document.querySelector("#stop")?.disabled === true && document.querySelector("#wait")?.disabled === false, null, { timeout: WAIT, polling: 50 });
    const at = await stepNow(page);
    await page.keyboard.press("w");
    await atStep(page, at + 1);
    await page.click("#step-back");
    await atStep(page, at);
  } finally {
    await close();
  }
});
