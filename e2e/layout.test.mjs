// The page around the plan: on a laptop screen the plan, the goal card and the helper's
// belief are in view together; on a phone the plan fits the width, the status and the last
// actions stay in view and every control is at least 44 px tall; "How to play" is at the
// top until dismissed (remembered); the page has a favicon and a Content-Security-Policy
// that it keeps (no violation). Screenshots: artifacts/desktop-1366.png, artifacts/phone-390.png.
//
//   node --test e2e/layout.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { assertClean, episodesShown, launch, newEpisode, newPage, screenshot, serveDist, settled, WAIT, ready, stepNow } from "./harness.mjs";

/** Opens `pathname` in a fresh browser with `options`; CSP violations are recorded in window.cspViolations. */
async function open(pathname, options) {
  const server = await serveDist();
  const context = await launch(options);
  await context.addInitScript(() => {
    window.cspViolations = [];
    document.addEventListener("securitypolicyviolation", (e) => window.cspViolations.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  const page = await newPage(context);
  await page.goto(new URL(pathname, server.url).href);
  return {
    page,
    url: server.url,
    close: async () => {
      try {
        assertClean(page);
      } finally {
        await context.close();
        await server.close();
      }
    },
  };
}

/** The box of `sel` on screen, and whether it is inside the viewport entirely (`whole`) or its top part (`top`, px) is. */
async function inView(page, sel, top = 0) {
  return page.$eval(
    sel,
    (e, top) => {
      const r = e.getBoundingClientRect();
      const W = window.innerWidth;
      const H = window.innerHeight;
      return {
        r: [Math.round(r.left), Math.round(r.top), Math.round(r.right), Math.round(r.bottom)],
        whole: r.left >= 0 && r.top >= 0 && r.right <= W + 0.5 && r.bottom <= H + 0.5,
        top: r.top >= 0 && r.top + top <= H && r.left >= 0 && r.right <= W + 0.5,
      };
    },
    top,
  );
}

test("desktop 1366×768: plan, goal card and belief in view at once; favicon and CSP; How to play is remembered", { timeout: 5 * 60_000 }, async () => {
  const { page, url, close } = await open("/?apartment=0&task=setup_table&seed=1&helper=nopa", { viewport: { width: 1366, height: 768 } });
  try {
    await ready(page);
    assert.equal(await page.isVisible("#howto"), true, "How to play shows on a first visit");
    const plan = await inView(page, "#plan");
    assert.ok(plan.whole, `the whole plan is in view: ${plan.r}`);
    const goal = await inView(page, ".task-card");
    assert.ok(goal.whole, `the goal card is in view: ${goal.r}`);
    const belief = await inView(page, "#belief", 260);
    assert.ok(belief.top, `the belief panel's first 260 px are in view: ${belief.r}`);
    assert.ok(await page.isVisible("#belief-about"), "What is the helper doing? is next to the belief");
    assert.equal(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), true, "no sideways scrolling");
    // The same after some steps (the belief fills up).
    await page.click("#mode-watch");
    for (let i = 0; i < 8; i++) {
      const s0 = await stepNow(page);
      await page.click("#watch-step");
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s0, { timeout: WAIT });
    }
    await settled(page);
    assert.ok((await inView(page, "#plan")).whole);
    assert.ok((await inView(page, "#belief", 260)).top);
    // The panel explains itself without hover: what a percentage is, what p(e), L_M, L_H, V are,
    // and what the helper is up to (also in the log before its first finished action).
    assert.match(await page.textContent("#posterior-key"), /share of the helper's live hypotheses that include this part/);
    assert.ok(await page.isVisible("#terms-key"));
    assert.match(await page.textContent("#terms-key"), /p\(e\).*L_M.*L_H.*V/s);
    const now = await page.textContent("#belief-now");
    assert.match(now, /^(Waiting|Exploring|Helping|Handing over|Tidying up):/);
    const log = await page.$$eval("#events li", (lis) => lis.map((l) => l.textContent));
    if (log.length === 1 && /No finished helper action yet/.test(log[0])) assert.ok(log[0].includes(now), "the empty log says what the panel says");
    await screenshot(page, "desktop-1366", { fullPage: false });

    // A long, flat apartment: the plan gets the width, the task and the belief start under it, in view.
    const before = await episodesShown(page);
    await page.selectOption("#apartment", "1");
    assert.match(await newEpisode(page, before), /^1\//);
    await page.evaluate(() => window.scrollTo(0, 0));
    assert.ok((await inView(page, "#plan")).whole, "apartment 1: the whole plan is in view");
    assert.ok((await inView(page, ".task-card", 150)).top, "apartment 1: the goal card is in view");
    assert.ok((await inView(page, "#belief", 200)).top, `apartment 1: the belief's first 200 px are in view: ${(await inView(page, "#belief")).r}`);
    await screenshot(page, "desktop-1366-apartment1", { fullPage: false });

    // Favicon and CSP.
    const icon = await page.$eval('link[rel="icon"]', (l) => l.href);
    const res = await page.request.get(icon);
    assert.equal(res.status(), 200);
    assert.match(res.headers()["content-type"], /svg/);
    const csp = await page.$eval('meta[http-equiv="Content-Security-Policy"]', (m) => m.content);
    for (const want of ["default-src 'self'", "'wasm-unsafe-eval'", "worker-src 'self'"]) assert.ok(csp.includes(want), `CSP has ${want}: ${csp}`);
    assert.deepEqual(await page.evaluate(() => window.cspViolations), [], "nothing the page does breaks its CSP");
    // The worker has a policy of its own (a <meta> tag does not reach it), and works under it.
    const workerCsp = (await page.request.get(new URL("/worker.js", url).href)).headers()["content-security-policy"] ?? "";
    for (const want of ["default-src 'self'", "'wasm-unsafe-eval'", "connect-src 'self'"]) assert.ok(workerCsp.includes(want), `worker CSP has ${want}: ${workerCsp}`);

    // How to play: dismissed, it stays dismissed after a reload; the footer link brings it back.
    await page.click("#howto-close");
    assert.equal(await page.isVisible("#howto"), false);
    await page.goto(new URL("/?apartment=0&task=setup_table&seed=1", url).href);
    await ready(page);
    assert.equal(await page.isVisible("#howto"), false, "dismissed is remembered");
    await page.click("#howto-show");
    assert.equal(await page.isVisible("#howto"), true);
  } finally {
    await close();
  }
});

test("phone 390×844: the plan fits the width, status and last actions stay in view, targets ≥ 44 px", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await open("/?apartment=0&task=setup_table&seed=1&helper=nopa", {
    viewport: { width: 390, height: 844 },
    isMobile: true,
    hasTouch: true,
    deviceScaleFactor: 2,
  });
  try {
    await ready(page);
    const widths = await page.evaluate(() => ({
      plan: document.querySelector("#plan").getBoundingClientRect().width,
      box: document.querySelector("#plan-box").clientWidth,
      page: document.documentElement.scrollWidth,
      W: window.innerWidth,
    }));
    assert.ok(widths.plan <= widths.box + 0.5, `the plan (${widths.plan} px) fits its box (${widths.box} px)`);
    assert.ok(widths.page <= widths.W, `no sideways scrolling (${widths.page} > ${widths.W})`);

    // Every control that can be tapped is at least 44 px tall (and the plan's icons at least get 44 px of tap area, below).
    const small = await page.evaluate(() =>
      [...document.querySelectorAll("button, select, input, summary, a[href]")]
        .filter((e) => e.getClientRects().length > 0 && !e.closest("[hidden], dialog:not([open]), #menu"))
        // A checkbox is tapped through its label.
        .map((e) => ({ e: e.id || e.textContent.trim().slice(0, 20) || e.tagName, h: (e.type === "checkbox" && e.closest("label") ? e.closest("label") : e).getBoundingClientRect().height }))
        .filter((x) => x.h < 43.5),
    );
    assert.deepEqual(small, [], "targets under 44 px");

    // Tap a room, walk there: the status and the last action are on screen afterwards.
    await page.locator("#plan [data-kind=room]").nth(3).tap();
    await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
    const items = await page.$$eval("#menu button.menu-item", (bs) => bs.map((b) => b.getBoundingClientRect().height));
    assert.ok(items.every((h) => h >= 43.5), `menu items ≥ 44 px: ${items}`);
    await page.locator("#menu button.menu-item", { hasText: /^Walk to / }).first().tap();
    await page.waitForFunction(() => document.querySelector("#stop")?.disabled === true && !/Step 0$/.test(document.querySelector("#step")?.textContent ?? ""), null, { timeout: WAIT });
    await settled(page);
    const status = await inView(page, "#status");
    assert.ok(status.whole, `the status line is in view after the tap: ${status.r}`);
    assert.ok((await inView(page, "#now-last")).whole, "the last actions are in view");
    assert.match(await page.textContent("#now-last"), /You: Walk/);
    // A tap just beside an object's icon (within 22 px) still reaches it.
    const near = await page.$eval("#plan [data-kind=object]", (e) => {
      const r = e.querySelector(".bg").getBoundingClientRect();
      return { x: r.right + 6, y: r.top + r.height / 2, id: e.dataset.id, label: e.dataset.label };
    });
    await page.touchscreen.tap(near.x, near.y);
    await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
    const title = await page.textContent("#menu .menu-title");
    await screenshot(page, "phone-390-menu", { fullPage: false });
    await page.keyboard.press("Escape");
    assert.ok(title.length > 0);
    await screenshot(page, "phone-390", { fullPage: false });
    await screenshot(page, "phone-390-full", { fullPage: true });
  } finally {
    await close();
  }
});
