// The page loads, draws every apartment, keeps the episode in the URL, and stays
// self-contained (harness: no console errors, no third-party requests).
//
//   node --test e2e/
import { test } from "node:test";
import assert from "node:assert/strict";
import { episodesShown, newEpisode, openDemo, screenshot, WAIT, ready, stepNow } from "./harness.mjs";


/** Clicks a room's name on the plan and waits for its menu (it opens after a round trip to the worker). */
async function openRoomMenu(page, id) {
  await page.click(`#plan [data-kind=room][data-id="${id}"]`);
  await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
}

/** Pairs of label boxes (furniture headers, object chips, room names) on the plan that overlap. */
async function labelOverlaps(page) {
  return page.evaluate(() => {
    const els = [...document.querySelectorAll("#plan .ent")];
    const boxes = els.map((e) => {
      const r = e.querySelector(".bg").getBoundingClientRect();
      return { name: `${e.getAttribute("data-kind")} ${e.getAttribute("data-label")}`, r };
    });
    const out = [];
    for (let i = 0; i < boxes.length; i++)
      for (let j = i + 1; j < boxes.length; j++) {
        const a = boxes[i].r;
        const b = boxes[j].r;
        const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
        const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
        if (w > 1 && h > 1) out.push(`${boxes[i].name} / ${boxes[j].name}`);
      }
    return out;
  });
}

test("the page loads with the defaults and puts them in the URL", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo();
  try {
    await ready(page);
    const u = new URL(page.url());
    assert.equal(u.searchParams.get("apartment"), "0");
    assert.equal(u.searchParams.get("task"), "setup_table");
    assert.equal(u.searchParams.get("seed"), "1");
    assert.equal(await page.textContent("#step"), "Step 0");
    assert.match(await page.textContent("#goal-text"), /^Put .+ on the kitchen table|^Put /);
    assert.ok((await page.locator("#goal li").count()) > 0);
    assert.match(await page.textContent("#status"), /Your turn/);
    assert.equal(await page.locator("#plan [data-kind=room]").count(), 4);
    assert.ok((await page.locator("#plan [data-kind=furniture]").count()) >= 10);
    assert.ok((await page.locator("#plan [data-kind=object]").count()) >= 10);
    // Everything on the plan is focusable and named; the plan is one Tab stop (roving
    // tabindex: the arrow keys move between its things, e2e/keyboard.test.mjs).
    const tabs = await page.$$eval("#plan .ent", (els) => ({
      bad: els.filter((e) => !["0", "-1"].includes(e.getAttribute("tabindex")) || !e.getAttribute("aria-label")).length,
      stops: els.filter((e) => e.getAttribute("tabindex") === "0").length,
    }));
    assert.equal(tabs.bad, 0);
    assert.equal(tabs.stops, 1);
    // Openables say whether they are open, in the label and in the accessible name.
    const fridge = page.locator('#plan [data-kind=furniture][data-class="fridge"]');
    assert.match(await fridge.textContent(), /\((closed|open)\)$/);
    assert.match(await fridge.getAttribute("aria-label"), /fridge, (closed|open), in the kitchen/);
    // The helper selector: NOPA (the default) first, then none, HP_GT, HP_RG, the baselines and ablations.
    assert.equal(u.searchParams.get("helper"), "nopa");
    assert.equal(await page.locator("#helper option").count(), 12);
    assert.equal(await page.inputValue("#helper"), "nopa");
    assert.match(await page.textContent("#helper"), /NOPA: infers the goal/);
    assert.match(await page.textContent("#helper"), /None: no helper/);
  } finally {
    await close();
  }
});

test("every apartment draws, selectors update the URL, a link reproduces the episode", { timeout: 10 * 60_000 }, async () => {
  const { page, url, close } = await openDemo({ pathname: "/?apartment=0&task=put_fridge&seed=3&helper=none" });
  try {
    await ready(page);
    assert.equal(await page.inputValue("#task"), "put_fridge");
    assert.equal(await page.inputValue("#seed"), "3");
    const labels = await page.$$eval("#apartment option", (os) => os.map((o) => o.textContent));
    assert.equal(labels.length, 7);
    assert.ok(labels.every((l) => /^\d \((train|test)\)$/.test(l)), labels.join(", "));
    assert.equal(await page.locator("#task option").count(), 5);

    const overlaps = {};
    for (let a = 0; a < 7; a++) {
      const before = await episodesShown(page);
      await page.selectOption("#apartment", String(a));
      assert.match(await newEpisode(page, before), new RegExp(`^${a}/put_fridge/3/none$`));
      assert.equal(new URL(page.url()).searchParams.get("apartment"), String(a));
      assert.equal(await page.textContent("#step"), "Step 0");
      assert.ok((await page.locator("#plan [data-kind=room]").count()) >= 4);
      const o = await labelOverlaps(page);
      if (o.length) overlaps[a] = o;
    }
    if (Object.keys(overlaps).length) console.log(`label overlaps (not an error): ${JSON.stringify(overlaps, null, 1)}`);
    await screenshot(page, "smoke-apartment6", { fullPage: false });

    // Task and seed go into the URL too; the "New episode" button restarts with them.
    await page.selectOption("#task", "prepare_food");
    await page.fill("#seed", "17");
    const before = await episodesShown(page);
    await page.click("#new-episode");
    assert.equal(await newEpisode(page, before), "6/prepare_food/17/none");
    const link = page.url();
    assert.match(link, /apartment=6&task=prepare_food&seed=17/);
    const goal = await page.textContent("#goal-text");
    const hash = await page.textContent("#hash");

    // Same link, fresh load: same episode.
    await page.goto(new URL(new URL(link).search, url).href);
    await ready(page);
    assert.equal(await page.textContent("#goal-text"), goal);
    assert.equal(await page.textContent("#hash"), hash);
    assert.equal(await page.inputValue("#apartment"), "6");

    // Nonsense in the URL falls back to the defaults instead of breaking.
    await page.goto(new URL("/?apartment=99&task=nope&seed=-4", url).href);
    await ready(page);
    assert.match(page.url(), /apartment=0&task=setup_table&seed=1/);
  } finally {
    await close();
  }
});

test("walking until the step limit shows the failure note", { timeout: 15 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=none" });
  try {
    await ready(page);
    await page.focus("#speed");
    await page.keyboard.press("End");
    const rooms = await page.$$eval("#plan [data-kind=room]", (els) => els.map((e) => e.getAttribute("data-id")));
    // Walk back and forth between two rooms, as a person would: click the room's name, wait
    // for its menu (it opens once the worker has said what can be done there), choose the
    // walk, and wait until it has played out (the step counter moved and the world is idle).
    for (let i = 0; i < 200 && !(await page.isVisible("#failure")); i++) {
      await openRoomMenu(page, rooms[i % 2 === 0 ? 0 : 3]);
      const item = page.locator("#menu button.menu-item", { hasText: /^Walk to / });
      if ((await item.count()) === 0) {
        await page.keyboard.press("Escape");
        await page.waitForSelector("#menu", { state: "hidden", timeout: WAIT });
        continue;
      }
      const s0 = await stepNow(page);
      await item.first().click();
      await page.waitForFunction(
        (s0) => {
          if (document.querySelector("#failure")?.hidden === false) return true;
          const n = Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]);
          return n > s0 && document.querySelector("#plan")?.getAttribute("data-busy") === "false";
        },
        s0,
        { timeout: WAIT, polling: 50 },
      );
    }
    assert.ok(await page.isVisible("#failure"), `no failure note (${await page.textContent("#step")})`);
    assert.equal(await page.textContent("#step"), "Step 250");
    assert.equal(await page.isVisible("#success"), false);
    await screenshot(page, "step-limit", { fullPage: false });
    // The world is over: menus offer nothing, and "Try again" restarts.
    await openRoomMenu(page, rooms[1]);
    assert.equal(await page.locator("#menu button.menu-item", { hasText: /^Walk to / }).count(), 0);
    assert.match(await page.textContent("#menu"), /over/);
    await page.keyboard.press("Escape");
    await page.waitForSelector("#menu", { state: "hidden", timeout: WAIT });
    await page.click("#failure button");
    await page.waitForFunction(() => document.querySelector("#step")?.textContent === "Step 0", null, { timeout: WAIT });
    assert.equal(await page.isVisible("#failure"), false);
  } finally {
    await close();
  }
});
