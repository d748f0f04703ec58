// The floor plan stays put: furniture labels and room names do not move while an episode
// plays (the layout is computed once); both agents stay visible, side by side when they
// share a spot; what an agent holds is drawn in its hands; the plan is drawn with
// furniture pictures and object icons. Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/plan.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { openDemo, settled, WAIT, ready, stepNow } from "./harness.mjs";

/** Screen boxes of the room names and furniture headers, by entity key. */
export async function labelBoxes(page) {
  return page.$$eval("#plan [data-kind=room], #plan [data-kind=furniture]", (els) =>
    Object.fromEntries(
      els.map((e) => {
        const r = (e.querySelector(".bg") ?? e).getBoundingClientRect();
        return [`${e.getAttribute("data-kind")}:${e.getAttribute("data-id")}`, [r.x, r.y, r.width, r.height]];
      }),
    ),
  );
}

/** The agents' dots: centre and radius on screen, and how many objects are drawn in their hands. */
async function agentDots(page) {
  return page.$$eval("#plan .agent", (gs) =>
    gs.map((g) => {
      const c = g.querySelector("circle.body").getBoundingClientRect();
      return { id: g.getAttribute("data-agent"), x: c.x + c.width / 2, y: c.y + c.height / 2, r: c.width / 2, held: g.querySelectorAll("use.held-icon").length };
    }),
  );
}

/** How many objects each agent holds, as the side panel says. */
async function heldCounts(page) {
  return page.evaluate(() =>
    ["#you-holds", "#helper-holds"].map((s) => {
      const t = document.querySelector(s)?.textContent ?? "";
      return t === "nothing" ? 0 : document.querySelectorAll(`${s} .held`).length;
    }),
  );
}

test("furniture labels and room names do not move during a 20-step episode; both agents stay visible", { timeout: 10 * 60_000 }, async () => {
  // The watched episode: the planner plays You, NOPA helps (it grabs and puts things).
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch", viewport: { width: 1366, height: 768 } });
  try {
    await ready(page);
    // Pictures, not text bubbles: every piece of furniture has a drawing, every object an icon.
    const pics = await page.evaluate(() => ({
      furniture: document.querySelectorAll("#plan rect.furn").length,
      drawn: document.querySelectorAll("#plan g.fp").length,
      objects: document.querySelectorAll("#plan [data-kind=object]").length,
      icons: document.querySelectorAll("#plan [data-kind=object] use.icon").length,
      symbols: document.querySelectorAll("#plan defs symbol").length,
    }));
    assert.equal(pics.drawn, pics.furniture);
    assert.equal(pics.icons, pics.objects);
    assert.ok(pics.symbols >= 23, `object pictures: ${pics.symbols}`);

    const first = await labelBoxes(page);
    assert.ok(Object.keys(first).length >= 20);
    let worst = { d: 0, key: "", step: 0 };
    let moves = 0;
    let shared = 0;
    let heldSeen = 0;
    const placesBefore = await page.$$eval("#plan [data-kind=object]", (els) => els.map((e) => `${e.dataset.id}@${e.dataset.furniture}`).sort().join());
    for (let i = 0; i < 20; i++) {
      const s0 = await stepNow(page);
      await page.click("#watch-step");
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s0, { timeout: WAIT });
      await settled(page);
      const now = await labelBoxes(page);
      assert.deepEqual(Object.keys(now).sort(), Object.keys(first).sort(), "the same labels are drawn");
      for (const [k, b] of Object.entries(now)) {
        const a = first[k];
        const d = Math.max(Math.abs(a[0] - b[0]), Math.abs(a[1] - b[1]));
        if (d > worst.d) worst = { d, key: k, step: await stepNow(page) };
      }
      // Both dots visible: never one exactly on the other.
      const dots = await agentDots(page);
      assert.equal(dots.length, 2);
      const [a, b] = dots;
      const gap = Math.hypot(a.x - b.x, a.y - b.y);
      assert.ok(gap >= a.r, `step ${await stepNow(page)}: the dots are ${gap.toFixed(1)} px apart (radius ${a.r.toFixed(1)})`);
      if (gap < 3 * a.r) shared++;
      // What the panel says they hold is drawn in their hands.
      const [you, helper] = await heldCounts(page);
      assert.equal(dots.find((d) => d.id === "main").held, you, "You: icons in hand = objects held");
      assert.equal(dots.find((d) => d.id === "helper").held, helper, "Helper: icons in hand = objects held");
      heldSeen += you + helper;
    }
    const placesAfter = await page.$$eval("#plan [data-kind=object]", (els) => els.map((e) => `${e.dataset.id}@${e.dataset.furniture}`).sort().join());
    if (placesAfter !== placesBefore) moves++;
    console.log(`20 steps: largest label movement ${worst.d.toFixed(2)} px (${worst.key || "none"}); objects moved: ${moves ? "yes" : "no"}; steps with the agents close: ${shared}; objects seen in hands: ${heldSeen}`);
    assert.ok(heldSeen > 0, "some object was held during the 20 steps (so the hands were checked)");
    assert.ok(worst.d < 0.5, `a label moved ${worst.d.toFixed(1)} px: ${worst.key} at step ${worst.step}`);
  } finally {
    await close();
  }
});

test("before it has a confident hypothesis the helper is said to be exploring, in the panel and in the log", { timeout: 5 * 60_000 }, async () => {
  // Apartment 0, stock the fridge, seed 1, with the paper's hard rejection (ε 0) and edge-by-edge HelpPlanner (T_prop 15,
  // no whole-goal plan, the GPN fed the whole state: the settings this case was found with):
  // NOPA first goes for an apple that 29 % of its hypotheses need.
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=put_fridge&seed=1&helper=nopa&mode=watch&t_prop=15&whole_goal=0&main_view=0&epsilon=0" });
  try {
    await ready(page);
    assert.match(await page.textContent("#belief-now"), /^Waiting: no hypotheses yet/);
    assert.match(await page.textContent("#events"), /No finished helper action yet\. Now: Waiting/);
    let exploring = false;
    for (let i = 0; i < 8; i++) {
      const s0 = await stepNow(page);
      await page.click("#watch-step");
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s0, { timeout: WAIT });
      await settled(page);
      if (/^Exploring: no confident hypothesis yet; it is fetching what \d+ ?% of its hypotheses need/.test(await page.textContent("#belief-now"))) exploring = true;
    }
    assert.ok(exploring, "the panel said Exploring while the helper walked");
    const log = await page.$$eval("#events li.event .ev-text", (els) => els.map((e) => e.textContent));
    assert.ok(log.some((t) => /^Helper walked to the apple: exploring, 29 % of its hypotheses need an apple /.test(t)), log.join("\n"));
  } finally {
    await close();
  }
});
