// Plays an episode to success in the built page (dist/) the way a person would: read the
// goal list, click an object chip of a needed class, walk there, open its container if it
// is closed, grab it, click the goal furniture, walk, open it if needed, put it on/in.
// Plus a keyboard-only check. Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/
import { test } from "node:test";
import assert from "node:assert/strict";
import { openDemo, screenshot, settled, WAIT, ready, stepNow } from "./harness.mjs";

/** A short episode (about 60 steps) that also needs one closed container opened. */
const EPISODE = "/?apartment=0&task=watch_tv&seed=2&helper=none";

/** Waits until the last choice has played: the step counter moved and nothing is in progress. */
async function waitSettled(page, before) {
  await page.waitForFunction(
    (b) => {
      const m = /Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "");
      const stop = document.querySelector("#stop");
      return m && Number(m[1]) > b && stop && stop.disabled;
    },
    before,
    { timeout: WAIT, polling: 100 },
  );
}

async function menuLabels(page) {
  await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
  return page.$$eval("#menu button.menu-item", (bs) => bs.map((b) => b.textContent ?? ""));
}

async function choose(page, label) {
  await page.locator("#menu button.menu-item", { hasText: label }).first().click();
  await page.waitForSelector("#menu", { state: "hidden", timeout: WAIT });
}

/**
 * Clicks `selector` and takes the choice matching `want`; if it is not offered yet, walks
 * there first (the menu's "Walk to ...") and tries again. Returns the label chosen.
 */
async function act(page, selector, want, log) {
  for (let attempt = 0; attempt < 3; attempt++) {
    await page.click(selector, { timeout: WAIT });
    const labels = await menuLabels(page);
    const hit = labels.find((l) => want.test(l));
    const walk = labels.find((l) => /^Walk to /.test(l));
    const label = hit ?? walk;
    assert.ok(label, `menu of ${selector} offers neither ${want} nor a walk: ${JSON.stringify(labels)}`);
    const before = await stepNow(page);
    await choose(page, label);
    await waitSettled(page, before);
    log.push(`${label} (now step ${await stepNow(page)})`);
    if (hit) return hit;
  }
  assert.fail(`${selector}: still no ${want} after walking there`);
}

/** "bags of chips" names chips labelled "bag of chips"; "water glasses" names "water glass"; ... */
function names(label, plural) {
  return [label, `${label}s`, `${label}es`, label.replace(/^(\S+)/, "$1s")].includes(plural);
}

async function readGoals(page) {
  return page.$$eval("#goal li", (lis) =>
    lis.map((li) => ({
      have: Number(li.dataset.have),
      need: Number(li.dataset.need),
      text: li.querySelector(".what")?.textContent ?? "",
    })),
  );
}

async function furnitureInfo(page, sel) {
  return page.$eval(sel, (e) => ({
    id: Number(e.dataset.id),
    label: e.dataset.label,
    openable: e.dataset.openable === "true",
    open: e.dataset.open === "true",
  }));
}

test("play an episode to success with the mouse", { timeout: 15 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: EPISODE });
  const log = [];
  try {
    await ready(page);
    assert.equal(await stepNow(page), 0);
    assert.match(await page.textContent("#goal-text"), /^Put /);
    // Speed up the walks, as an impatient visitor would: focus the slider, press End.
    await page.focus("#speed");
    await page.keyboard.press("End");
    assert.match(await page.textContent("#speed-out"), /^20 /);

    for (let round = 0; round < 20 && !(await page.isVisible("#success")); round++) {
      const goals = await readGoals(page);
      assert.ok(goals.length > 0, "the goal list is empty");
      const goal = goals.find((g) => g.have < g.need);
      assert.ok(goal, `every goal is met but no success dialog: ${JSON.stringify(goals)}`);
      const m = /^(.+?) (on|in) (.+)$/.exec(goal.text);
      assert.ok(m, `cannot read goal "${goal.text}"`);
      const [, what, rel, where] = m;
      const targetSel = `#plan [data-kind="furniture"][data-label="${where}"]`;
      const target = await furnitureInfo(page, targetSel);

      // An object chip of the needed class that is not already where it should be.
      const chips = await page.$$eval('#plan [data-kind="object"]', (els) =>
        els.map((e) => ({
          id: e.dataset.id,
          label: e.dataset.label,
          cls: e.dataset.class,
          rel: e.dataset.rel,
          furniture: Number(e.dataset.furniture),
        })),
      );
      const chip = chips.find((c) => names(c.label, what) && !(c.furniture === target.id && c.rel === rel));
      assert.ok(chip, `no object chip for "${what}" among ${chips.map((c) => c.label).join(", ")}`);
      log.push(`goal "${goal.text}" (${goal.have}/${goal.need}): take the ${chip.label} #${chip.id}`);
      const chipSel = `#plan [data-kind="object"][data-id="${chip.id}"]`;

      // Inside a closed container? Open it first.
      const home = await furnitureInfo(page, `#plan [data-kind="furniture"][data-id="${chip.furniture}"]`);
      if (chip.rel === "in" && home.openable && !home.open) {
        await act(page, `#plan [data-kind="furniture"][data-id="${home.id}"]`, /^Open the /, log);
        assert.equal((await furnitureInfo(page, `#plan [data-kind="furniture"][data-id="${home.id}"]`)).open, true);
      }
      await act(page, chipSel, /^Grab the /, log);
      assert.match(await page.textContent("#you-holds"), new RegExp(chip.label));
      // And on the plan, in You's hands: the object's picture by the dot.
      assert.ok((await page.locator("#plan .agent-main use.held-icon").count()) >= 1, "what You hold is drawn in your hands");
      if (round === 0) await screenshot(page, "play-holding", { fullPage: false });

      // Put it on/in the goal furniture, opening that first if it is a closed container.
      const t = await furnitureInfo(page, targetSel);
      if (rel === "in" && t.openable && !t.open) await act(page, targetSel, /^Open the /, log);
      await act(page, targetSel, new RegExp(`^Put the .+ ${rel} the ${where.replace(/[.*+?^${}()|[\]\\]/g, "\\$&")}$`), log);
      const lastMain = await page.textContent("#you-last");
      assert.doesNotMatch(lastMain, /failed/, `last action failed: ${lastMain}`);
    }

    const dialog = page.locator("#success");
    await dialog.waitFor({ state: "visible", timeout: WAIT });
    const text = await dialog.textContent();
    const m = /Task complete in (\d+) steps?/.exec(text ?? "");
    assert.ok(m, `success dialog reads: ${text}`);
    assert.equal(Number(m[1]), await stepNow(page), "the dialog's step count equals the step counter");
    const goals = await readGoals(page);
    assert.ok(goals.every((g) => g.have >= g.need), `goal list not all done: ${JSON.stringify(goals)}`);
    const file = await screenshot(page, "play-success", { fullPage: false });
    console.log(`played in ${m[1]} steps; screenshot ${file}\n  ${log.join("\n  ")}`);

    // "Play again" restarts the same episode from step 0.
    await page.click("#play-again");
    await dialog.waitFor({ state: "hidden", timeout: WAIT });
    assert.equal(await stepNow(page), 0);
    assert.match(page.url(), /apartment=0&task=watch_tv&seed=2&helper=none/);
  } catch (e) {
    await screenshot(page, "play-failure").catch(() => undefined);
    console.log(`log:\n  ${log.join("\n  ")}`);
    throw e;
  } finally {
    await close();
  }
});

test("keyboard only: Tab to a room, Enter, Enter on Walk to", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=none" });
  try {
    await ready(page);
    assert.equal(await stepNow(page), 0);
    let kind = null;
    for (let i = 0; i < 60 && kind !== "room"; i++) {
      await page.keyboard.press("Tab");
      kind = await page.evaluate(() => document.activeElement?.getAttribute("data-kind") ?? null);
    }
    assert.equal(kind, "room", "Tab never reached a room on the plan");
    const room = await page.evaluate(() => document.activeElement?.getAttribute("data-label"));

    // Enter opens the menu with its first item focused; arrows move; Escape closes and gives focus back.
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => document.activeElement?.matches("#menu button.menu-item") === true, null, { timeout: WAIT });
    const first = await page.evaluate(() => document.activeElement?.textContent);
    assert.equal(first, `Walk to the ${room}`);
    await page.keyboard.press("ArrowDown");
    assert.notEqual(await page.evaluate(() => document.activeElement?.textContent), first);
    await page.keyboard.press("Escape");
    await page.waitForSelector("#menu", { state: "hidden", timeout: WAIT });
    assert.equal(await page.evaluate(() => document.activeElement?.getAttribute("data-label")), room);

    // Space opens it too, without also pressing the first item, even held down (as a person
    // does) until the menu has focused that item. Had the key pressed it, its choice would
    // be on its way to the worker by now: once every reply is in, nothing was played.
    await page.keyboard.down(" ");
    await page.waitForFunction(() => document.activeElement?.matches("#menu button.menu-item") === true, null, { timeout: WAIT });
    await page.keyboard.up(" ");
    assert.equal(await settled(page), 0, "Space also sent the menu's first choice to the worker");
    assert.equal(await stepNow(page), 0);
    assert.equal(await page.isVisible("#menu"), true);
    assert.equal(await page.evaluate(() => document.activeElement?.textContent), first, "focus stays on the first item");
    await page.keyboard.press("Escape");
    await page.waitForSelector("#menu", { state: "hidden", timeout: WAIT });

    await page.keyboard.press("Enter");
    await page.waitForFunction(() => document.activeElement?.matches("#menu button.menu-item") === true, null, { timeout: WAIT });
    assert.match(await page.evaluate(() => document.activeElement?.textContent ?? ""), /^Walk to /);
    await page.keyboard.press("Enter");
    await page.waitForFunction(
      () => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > 0,
      null,
      { timeout: WAIT },
    );
    // Focus went back to the room, so Enter again would open its menu.
    assert.equal(await page.evaluate(() => document.activeElement?.getAttribute("data-kind")), "room");
  } finally {
    await close();
  }
});

test("Wait lets one step pass: the helper acts, you do nothing (button and W key)", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1" });
  try {
    await ready(page);
    assert.equal(await stepNow(page), 0);
    await page.click("#wait");
    await waitSettled(page, 0);
    assert.equal(await stepNow(page), 1);
    assert.equal(await page.textContent("#you-last"), "Wait");
    assert.notEqual(await page.textContent("#helper-last"), "—", "the helper did not act in the step you waited");
    // The key does the same, from anywhere but a text field or an open menu.
    await page.locator("body").focus();
    await page.keyboard.press("w");
    await waitSettled(page, 1);
    assert.equal(await stepNow(page), 2);
    assert.equal(await page.textContent("#you-last"), "Wait");
    // Watch mode has no Wait: the planner plays.
    await page.click("#mode-watch");
    assert.equal(await page.isVisible("#wait"), false);
  } finally {
    await close();
  }
});
