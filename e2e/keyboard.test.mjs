// Keyboard play in few keys: Tab reaches the plan in a few presses (the plan is one Tab
// stop), arrow keys move to the nearest thing in that direction, G goes through what the
// goal needs, Enter opens the menu; a whole episode is played from the keyboard alone.
// Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/keyboard.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { openDemo, WAIT, ready, stepNow } from "./harness.mjs";

/** A short episode (about 60 steps) that also needs a closed container opened. */
const EPISODE = "/?apartment=0&task=watch_tv&seed=2&helper=none";

const focused = (page) =>
  page.evaluate(() => {
    const e = document.activeElement;
    return { kind: e?.getAttribute("data-kind") ?? null, id: e?.getAttribute("data-id") ?? null, text: e?.textContent ?? "", menu: !!e?.matches("#menu button.menu-item") };
  });

test("arrow keys move to the nearest thing in that direction; the plan is one Tab stop", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: EPISODE, viewport: { width: 1366, height: 768 } });
  try {
    await ready(page);
    let tabs = 0;
    while (tabs < 30 && (await focused(page)).kind === null) {
      await page.keyboard.press("Tab");
      tabs++;
    }
    assert.ok(tabs <= 8, `the plan is reached in ${tabs} Tabs`);
    const stops = await page.$$eval("#plan .ent", (els) => els.filter((e) => e.getAttribute("tabindex") === "0").length);
    assert.equal(stops, 1, "one Tab stop on the plan (roving)");
    const centre = () =>
      page.evaluate(() => {
        const r = (document.activeElement.querySelector(".bg") ?? document.activeElement).getBoundingClientRect();
        return { x: r.left + r.width / 2, y: r.top + r.height / 2, key: `${document.activeElement.dataset.kind}:${document.activeElement.dataset.id}` };
      });
    for (const [key, axis, sign] of [["ArrowRight", "x", 1], ["ArrowDown", "y", 1], ["ArrowLeft", "x", -1], ["ArrowUp", "y", -1]]) {
      const a = await centre();
      await page.keyboard.press(key);
      const b = await centre();
      assert.notEqual(b.key, a.key, `${key} moved focus`);
      assert.ok((b[axis] - a[axis]) * sign > 0, `${key} went the right way: ${JSON.stringify([a, b])}`);
    }
    // Tab leaves the plan at once (it is a single stop), Shift+Tab comes back to the same thing.
    const here = await centre();
    await page.keyboard.press("Tab");
    assert.equal((await focused(page)).kind, null);
    await page.keyboard.press("Shift+Tab");
    assert.equal((await centre()).key, here.key);
  } finally {
    await close();
  }
});

test("play a whole episode from the keyboard: G to what the goal needs, Enter, arrows in the menu", { timeout: 15 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: EPISODE, viewport: { width: 1366, height: 768 } });
  const log = [];
  let keys = 0;
  const press = async (k) => {
    keys++;
    await page.keyboard.press(k);
  };
  try {
    await ready(page);
    // Fastest walks, by keyboard too.
    await page.focus("#speed");
    await press("End");

    /** G until `key` ("object:5") has focus. */
    const goTo = async (key) => {
      for (let i = 0; i < 40; i++) {
        const f = await focused(page);
        if (`${f.kind}:${f.id}` === key) return;
        await press("g");
      }
      assert.fail(`G never reached ${key}`);
    };
    /** Enter on the focused thing; the item matching `want` (else "Walk to …") with arrows and Enter; waits for the step(s). */
    const act = async (key, want) => {
      for (let attempt = 0; attempt < 3; attempt++) {
        await goTo(key);
        await press("Enter");
        await page.waitForFunction(() => document.activeElement?.matches("#menu button.menu-item") === true, null, { timeout: WAIT });
        const labels = await page.$$eval("#menu button.menu-item", (bs) => bs.map((b) => b.textContent ?? ""));
        let i = labels.findIndex((l) => want.test(l));
        const hit = i >= 0;
        if (!hit) i = labels.findIndex((l) => /^Walk to /.test(l));
        assert.ok(i >= 0, `${key}: neither ${want} nor a walk in ${JSON.stringify(labels)}`);
        for (let k = 0; k < i; k++) await press("ArrowDown");
        assert.equal((await focused(page)).text, labels[i]);
        const before = await stepNow(page);
        await press("Enter");
        await page.waitForFunction(
          (b) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > b && document.querySelector("#stop")?.disabled,
          before,
          { timeout: WAIT, polling: 100 },
        );
        log.push(`${labels[i]} (step ${await stepNow(page)})`);
        if (hit) return;
      }
      assert.fail(`${key}: still no ${want}`);
    };

    for (let round = 0; round < 20 && !(await page.isVisible("#success")); round++) {
      const goals = await page.$$eval("#goal li", (lis) => lis.map((li) => ({ ...li.dataset })));
      const g = goals.find((x) => Number(x.have) < Number(x.need));
      assert.ok(g, "a goal part is left");
      const rel = g.rel === "on" ? "on" : "in";
      // An object of the goal's class not yet there (G goes through exactly those).
      const o = await page.$$eval(
        `#plan [data-kind=object][data-class="${g.class}"]`,
        (els, [fid, rel]) => els.map((e) => ({ ...e.dataset })).find((d) => !(d.furniture === fid && d.rel === rel)),
        [g.furniture, rel],
      );
      assert.ok(o, `an object for ${g.text}`);
      const box = await page.$eval(`#plan [data-kind=furniture][data-id="${o.furniture}"]`, (e) => ({ ...e.dataset }));
      if (o.rel === "in" && box.openable === "true" && box.open !== "true") await act(`furniture:${o.furniture}`, /^Open the /);
      const f = { id: o.id };
      const obj = `object:${f.id}`;
      await act(obj, /^Grab the /);
      const target = `furniture:${g.furniture}`;
      const t = await page.$eval(`#plan [data-kind=furniture][data-id="${g.furniture}"]`, (e) => ({ ...e.dataset }));
      if (rel === "in" && t.openable === "true" && t.open !== "true") await act(target, /^Open the /);
      await act(target, new RegExp(`^Put the .+ ${rel} the `));
    }
    await page.locator("#success").waitFor({ state: "visible", timeout: WAIT });
    console.log(`keyboard episode: ${await stepNow(page)} steps, ${keys} key presses\n  ${log.join("\n  ")}`);
    assert.ok(keys < 84, `fewer key presses than before (84 for 4 actions): ${keys}`);
  } catch (e) {
    console.log(`log:\n  ${log.join("\n  ")}`);
    throw e;
  } finally {
    await close();
  }
});
