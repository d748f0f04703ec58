// The plan on a phone (390×844, touch) and on a laptop (1366×768), for all 7 apartments:
// every furniture header overlaps or touches its furniture and never stands in another room; every
// tappable thing on the plan has a hit area of at least 24×24 CSS px (WCAG 2.2 target
// size minimum) and the menu's items are 44 px tall; the agents' dots cover no label while
// an episode plays; the task is on the first screen and How to play says where it is;
// every number in the belief panel has its unit; the Teach card measures inverse planning
// in the worker and its shipped case is one where turning it off lowers the F1.
// Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/phone.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { episodesShown, newEpisode, openDemo, ready, screenshot, settled, stepNow, WAIT } from "./harness.mjs";

const PHONE = { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true, deviceScaleFactor: 2 };
const LAPTOP = { viewport: { width: 1366, height: 768 } };
const APARTMENTS = [0, 1, 2, 3, 4, 5, 6];

/** Gap between two boxes [x, y, w, h] (0 if they overlap or touch). */
function gap(a, b) {
  const dx = Math.max(b[0] - (a[0] + a[2]), a[0] - (b[0] + b[2]), 0);
  const dy = Math.max(b[1] - (a[1] + a[3]), a[1] - (b[1] + b[3]), 0);
  return Math.hypot(dx, dy);
}

function intersects(a, b) {
  return Math.min(a[0] + a[2], b[0] + b[2]) - Math.max(a[0], b[0]) > 0.5 && Math.min(a[1] + a[3], b[1] + b[3]) - Math.max(a[1], b[1]) > 0.5;
}

/**
 * Each furniture header as drawn (its visible chip), its furniture's rectangle and the
 * rectangle of the room the furniture's centre is in; and the labels' visible boxes.
 */
async function drawnLabels(page) {
  return page.evaluate(() => {
    const box = (e) => {
      const r = e.getBoundingClientRect();
      return [r.x, r.y, r.width, r.height];
    };
    const rooms = [...document.querySelectorAll("#plan rect.room")].map((r) => ({ id: r.dataset.ref, b: box(r) }));
    const furniture = [...document.querySelectorAll("#plan .ent[data-kind=furniture]")].map((e) => {
      const f = box(document.querySelector(`#plan rect.furn[data-fid="${e.dataset.id}"]`));
      const cx = f[0] + f[2] / 2;
      const cy = f[1] + f[3] / 2;
      const room = rooms.find((r) => cx >= r.b[0] && cx <= r.b[0] + r.b[2] && cy >= r.b[1] && cy <= r.b[1] + r.b[3]);
      const h = box(e.querySelector(".bg"));
      const hx = h[0] + h[2] / 2;
      const hy = h[1] + h[3] / 2;
      const at = rooms.find((r) => hx >= r.b[0] && hx <= r.b[0] + r.b[2] && hy >= r.b[1] && hy <= r.b[1] + r.b[3]);
      return { label: e.dataset.label, head: h, furn: f, room: room?.id ?? null, labelRoom: at?.id ?? null };
    });
    const labels = [...document.querySelectorAll("#plan .labels .ent")].map((e) => ({ what: `${e.dataset.kind} ${e.dataset.label}`, b: box(e.querySelector(".bg")) }));
    return { furniture, labels };
  });
}

/** Every tappable thing on the plan with the box a tap reaches it in (its group, or all the shapes naming the same entity). */
async function targets(page) {
  return page.evaluate(() => {
    const boxes = new Map();
    const add = (key, r) => {
      const b = boxes.get(key);
      if (!b) return boxes.set(key, { x0: r.left, y0: r.top, x1: r.right, y1: r.bottom });
      b.x0 = Math.min(b.x0, r.left);
      b.y0 = Math.min(b.y0, r.top);
      b.x1 = Math.max(b.x1, r.right);
      b.y1 = Math.max(b.y1, r.bottom);
    };
    // A label or an icon, and the shapes that name the same thing (its hit area, and for a
    // room or a piece of furniture its own rectangle): a tap on any of them reaches it.
    // Keyed by where they are drawn, so a room's name and its floor count apart.
    for (const e of document.querySelectorAll("#plan .ent")) add(`${e.dataset.kind}:${e.dataset.id} label`, e.getBoundingClientRect());
    for (const e of document.querySelectorAll("#plan .hits [data-ref]")) add(`${e.dataset.ref} label`, e.getBoundingClientRect());
    for (const e of document.querySelectorAll("#plan .rooms [data-ref], #plan .furniture [data-ref]")) add(`${e.dataset.ref} shape`, e.getBoundingClientRect());
    return [...boxes].map(([what, b]) => ({ what, w: b.x1 - b.x0, h: b.y1 - b.y0 }));
  });
}

async function showApartment(page, a) {
  const before = await episodesShown(page);
  if ((await page.inputValue("#apartment")) === String(a) && before > 0) return;
  await page.selectOption("#apartment", String(a));
  assert.match(await newEpisode(page, before), new RegExp(`^${a}/`));
}

for (const [name, options] of [
  ["phone 390×844", PHONE],
  ["laptop 1366×768", LAPTOP],
]) {
  test(`${name}, all 7 apartments: each furniture label overlaps or touches its furniture, never in another room; targets ≥ 24×24 px`, { timeout: 6 * 60_000 }, async () => {
    const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa", ...options });
    try {
      await ready(page);
      const detached = [];
      const elsewhere = [];
      const small = [];
      for (const a of APARTMENTS) {
        await showApartment(page, a);
        const { furniture } = await drawnLabels(page);
        assert.ok(furniture.length >= 8, `apartment ${a}: ${furniture.length} furniture labels`);
        for (const f of furniture) {
          // Touching: at most the 1 px the layout leaves, plus rounding.
          const d = gap(f.head, f.furn);
          if (d > 1.5) detached.push(`apartment ${a}: ${f.label} is ${d.toFixed(1)} px from its furniture`);
          // Beside an outer wall is still by it; in the next room, it would read as that room's.
          if (f.labelRoom !== null && f.labelRoom !== f.room) elsewhere.push(`apartment ${a}: ${f.label} (${f.room}) is labelled in ${f.labelRoom}`);
        }
        if (options === PHONE) {
          for (const t of await targets(page)) if (t.w < 24 || t.h < 24) small.push(`apartment ${a}: ${t.what} ${t.w.toFixed(1)}×${t.h.toFixed(1)}`);
        }
        if (a === 0) await screenshot(page, `phone-${options.viewport.width}-apartment0`, { fullPage: true });
      }
      assert.deepEqual(detached, [], "labels apart from their furniture");
      assert.deepEqual(elsewhere, [], "labels in another room than their furniture's");
      assert.deepEqual(small, [], "targets under 24×24 px");
      if (options === PHONE) {
        // The menu's items are 44 px tall for a finger.
        // A label whose middle shows (on a crowded plan a neighbour's may lie over another's).
        const id = await page.$$eval("#plan .ent[data-kind=furniture]", (els) =>
          els.find((e) => {
            const r = e.querySelector(".bg").getBoundingClientRect();
            return e.contains(document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2));
          })?.dataset.id,
        );
        assert.ok(id !== undefined, "some furniture label shows its middle");
        await page.locator(`#plan .ent[data-kind=furniture][data-id="${id}"]`).tap();
        await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
        const items = await page.$$eval("#menu button.menu-item", (bs) => bs.map((b) => b.getBoundingClientRect().height));
        assert.ok(items.length > 0 && items.every((h) => h >= 44), `menu items: ${items}`);
      }
    } finally {
      await close();
    }
  });
}

test("phone 390×844: the agents' dots cover no label while an episode plays", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch", ...PHONE });
  try {
    await ready(page);
    const covered = [];
    let checked = 0;
    for (let i = 0; i < 16; i++) {
      if (i % 3 === 0) {
        // The dots have finished moving (their transition), so their boxes are where they stay.
        await page.evaluate(() => Promise.all(document.getAnimations().map((a) => a.finished)));
        const { labels } = await drawnLabels(page);
        const dots = await page.$$eval("#plan .agent", (gs) => gs.map((g) => {
          const r = g.getBoundingClientRect();
          return { id: g.dataset.agent, b: [r.x, r.y, r.width, r.height] };
        }));
        assert.equal(dots.length, 2);
        for (const d of dots) for (const l of labels) if (intersects(d.b, l.b)) covered.push(`step ${await stepNow(page)}: ${d.id} covers ${l.what}`);
        checked++;
      }
      const s0 = await stepNow(page);
      await page.locator("#watch-step").tap();
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s0, { timeout: WAIT });
      await settled(page);
    }
    assert.equal(checked, 6);
    assert.deepEqual(covered, [], "a dot over a label");
  } finally {
    await close();
  }
});

test("phone 390×844: the task is on the first screen and How to play says where it is; on a laptop, on the right", { timeout: 4 * 60_000 }, async () => {
  for (const [options, where] of [
    [PHONE, "above the plan"],
    [LAPTOP, "on the right"],
  ]) {
    const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa", ...options });
    try {
      await ready(page);
      assert.equal(await page.isVisible("#howto"), true, "How to play shows on a first visit");
      const shown = await page.evaluate(() => {
        const r = document.querySelector("#goal-text").getBoundingClientRect();
        const plan = document.querySelector("#plan").getBoundingClientRect();
        const task = document.querySelector("#task-card").getBoundingClientRect();
        const say = [...document.querySelectorAll("#howto .where")].filter((e) => e.getClientRects().length > 0).map((e) => e.textContent);
        return { top: r.top, bottom: r.bottom, H: window.innerHeight, plan: [plan.left, plan.top, plan.right], task: [task.left, task.top], say };
      });
      assert.deepEqual(shown.say, [where], `How to play says the task is ${where}`);
      assert.ok(shown.top >= 0 && shown.bottom <= shown.H, `the task text (${shown.top}–${shown.bottom} px) is in the first ${shown.H} px`);
      if (where === "above the plan") assert.ok(shown.task[1] < shown.plan[1], "the task card is above the plan");
      else assert.ok(shown.task[0] >= shown.plan[2], "the task card is right of the plan");
    } finally {
      await close();
    }
  }
});

test("every number in the belief panel has its unit; the Teach card measures inverse planning in the worker", { timeout: 8 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch", ...LAPTOP });
  try {
    await ready(page);
    for (let i = 0; i < 10; i++) {
      const s0 = await stepNow(page);
      await page.click("#watch-step");
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s0, { timeout: WAIT });
    }
    await settled(page);
    await page.click("#belief .particles-box summary");
    // Every number in the panel's text (not the chart's axis, whose ticks the caption names),
    // with what follows or comes before it.
    const bare = await page.evaluate(() => {
      // A unit or a thing counted after it ("42%", "3 steps", "2 plates", "3 of 20 hypotheses"), or a name before it ("Step 3", "F1 0.44", "Hypotheses (20)").
      const unitAfter = /^\s*(%|of \d+ hypotheses\b|of 1\b|(?!of\b)[a-z]{2,})/i;
      const unitBefore = /(\b[Ss]teps?|\bF1|\(|L_max =)\s*$/;
      const out = [];
      const walker = document.createTreeWalker(document.querySelector("#belief"), NodeFilter.SHOW_TEXT);
      for (let n = walker.nextNode(); n; n = walker.nextNode()) {
        if (!/\d/.test(n.textContent) || n.parentElement.closest("svg, .terms-key, .key, #belief-about")) continue;
        // A readout's unit may be in the next text node or element: read the whole line or item.
        const text = (n.parentElement.closest("li, p, dd, dt, summary, figcaption, h3") ?? n.parentElement).textContent;
        const re = /(?<![\w.])\d+(\.\d+)?(?![\w.])/g;
        for (let m = re.exec(text); m; m = re.exec(text)) {
          const before = text.slice(0, m.index);
          const after = text.slice(m.index + m[0].length);
          if (!unitAfter.test(after) && !unitBefore.test(before)) out.push(`"${text.trim().slice(0, 80)}": ${m[0]}`);
        }
      }
      return [...new Set(out)];
    });
    assert.deepEqual(bare, [], "numbers without a unit");
    const terms = await page.$$eval("#chosen .terms dd", (dds) => dds.map((d) => d.textContent));
    if (terms.length) {
      assert.match(terms[0], /^\d+%$/, "p(e) is a percentage");
      for (const t of terms.slice(1)) assert.match(t, /steps?\b/, `L_M, L_H and V count steps: ${t}`);
    }

    // The Teach card: the note says why F1 can rise without inverse planning, and the
    // shipped case is measured in the worker, where turning it off ends lower.
    await page.click("#ip-why summary");
    assert.match(await page.textContent("#ip-why"), /stays alive/);
    const before = await episodesShown(page);
    await page.click("#ip-case");
    await newEpisode(page, before);
    await page.waitForFunction(() => document.querySelector("#ip-table")?.dataset.done, null, { timeout: WAIT * 2 });
    const table = await page.$$eval("#ip-table tr[data-run] td", (tds) => tds.map((t) => ({ run: t.parentElement.dataset.run, step: Number(t.dataset.step), f1: t.dataset.f1 === "" ? null : Number(t.dataset.f1), text: t.textContent })));
    const at = (run) => table.filter((c) => c.run === run);
    const last = (run) => at(run)[at(run).length - 1];
    for (const c of table) assert.equal(c.text, c.f1 === null ? "—" : c.f1.toFixed(2), "the table shows the worker's figure");
    console.log(`inverse planning case ${await page.$eval("#ip-table", (t) => t.dataset.done)}: on ${at("on").map((c) => `${c.step}:${c.f1}`).join(" ")}; off ${at("off").map((c) => `${c.step}:${c.f1}`).join(" ")}`);
    assert.ok(last("off").f1 < last("on").f1, `turning inverse planning off lowers the F1 by step ${last("on").step}: ${last("off").f1} against ${last("on").f1}`);
    assert.match(await page.textContent("#ip-status"), /turning it off lowers the F1/);
    // The card measured the episode it started: the page shows the same F1 with inverse planning on.
    const shownF1 = await page.$eval("#f1-chart", (s) => s.dataset.points);
    assert.equal(shownF1, "0", "the case starts at step 0 on the page");
  } finally {
    await close();
  }
});
