// The plugin in someone else's page: the host page, under the strict policy the package
// README gives, has elements with the trial's ids (status, menu, plan, step, side) and rules
// for h2, #status and svg. Two trials played as a
// person leave the host's elements as they were, and look exactly as they do in a plain
// page: the trial draws in a shadow root of its own (www/jspsych/stage.ts).
//
//   node --test e2e/jspsych-host.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { WAIT } from "./harness.mjs";
import { accepting, HOST, move, openPage, playToEnd } from "./jspsych-page.mjs";

const RULES = "h2 { color: rgb(255, 0, 0) } #status { display: none } svg { background: rgb(0, 255, 0) }";
const IDS = ["status", "menu", "plan", "step", "side"];
/** The host page's own elements, one per id the trial uses too, and jsPsych's place below them. */
/** The policy the package README gives, on top of nothing allowed (font-src for jsPsych's own stylesheet, which embeds its fonts). */
const STRICT = "default-src 'none'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; style-src 'self'; connect-src 'self'; img-src 'self' data:; font-src data:";
const HOSTILE = {
  csp: STRICT,
  css: RULES,
  head: `<link rel="stylesheet" href="host.css">`,
  body: `<header>${IDS.map((id) => `<div id="${id}">the host's ${id}</div>`).join("")}<h2>The host's heading</h2><svg width="20" height="20"></svg></header><main id="target"></main>`,
};
const PLAIN = { body: `<main id="target"></main>` };

/** Properties compared between the two pages. */
const PROPS = ["color", "display", "background-color", "font-size", "font-family", "font-weight", "line-height", "visibility"];

/** The computed style of the trial's heading, status line, plan and step counter. */
function trialStyles(page) {
  return page.evaluate(
    ([host, props]) => {
      const root = document.querySelector(host).shadowRoot;
      const pick = (sel) => {
        const cs = getComputedStyle(root.querySelector(sel));
        return Object.fromEntries(props.map((p) => [p, cs.getPropertyValue(p)]));
      };
      return { h2: pick("h2"), status: pick("#status"), svg: pick("svg#plan"), step: pick("#step") };
    },
    [HOST, PROPS],
  );
}

/** The host page's own elements with those ids, as the page's scripts see them. */
function hostElements(page) {
  return page.evaluate((ids) => ids.map((id) => [id, document.querySelectorAll(`#${id}`).length, document.getElementById(id)?.textContent]), IDS);
}

/** Starts a timeline of `n` short trials in the page's #target. */
function startTrials(page, n) {
  return page.evaluate((n) => {
    const jsPsych = initJsPsych({ display_element: document.getElementById("target") });
    window.jsPsych = jsPsych;
    const trial = (seed) => ({ type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed, helper: "nopa", max_steps: 3 });
    window.finished = jsPsych.run(Array.from({ length: n }, (_, i) => trial(i + 1))).then(() => "done", (e) => `failed: ${e.message}`);
  }, n);
}

test("in a page with its own #status, #menu, #plan, #step and #side and rules for h2, #status and svg, two trials leave the page's elements alone and look as in a plain page", { timeout: 5 * 60_000 }, async () => {
  const plain = await openPage(PLAIN);
  let want;
  try {
    await startTrials(plain.page, 1);
    await accepting(plain.page);
    want = await trialStyles(plain.page);
    await playToEnd(plain.page);
    assert.equal(await plain.page.evaluate(() => window.finished), "done");
  } finally {
    await plain.close();
  }
  assert.equal(want.status.display, "block", "the plain page shows the trial's status line");

  const { page, close } = await openPage(HOSTILE);
  try {
    const before = await hostElements(page);
    assert.deepEqual(before, IDS.map((id) => [id, 1, `the host's ${id}`]));
    await startTrials(page, 2);
    for (let trial = 0; trial < 2; trial++) {
      await accepting(page);
      const host = await page.$(HOST);
      assert.deepEqual(await trialStyles(page), want, `trial ${trial + 1}: the trial's heading, status, plan and step look as in a plain page`);
      // The trial's status line is seen, and says what happens.
      const status = page.locator(HOST).locator("#status");
      assert.equal(await status.isVisible(), true, "the trial's status line is shown");
      const first = await status.textContent();
      assert.match(first, /^Your turn/);
      await move(page, host, 1);
      await page.waitForFunction((h) => !h.isConnected || h.dataset.accepting === "true", host, { timeout: WAIT });
      if (await host.evaluate((h) => h.isConnected)) {
        assert.notEqual(await status.textContent(), first, "the status line follows the move");
        assert.equal(await status.isVisible(), true);
      }
      // Meanwhile the page's own elements are the page's, still styled by its rules.
      assert.deepEqual(await hostElements(page), before, "the host's elements are still there, alone with their ids, with their text");
      const hostStyles = await page.evaluate(() => ({
        status: getComputedStyle(document.getElementById("status")).display,
        h2: getComputedStyle(document.querySelector("header h2")).color,
        svg: getComputedStyle(document.querySelector("header svg")).backgroundColor,
      }));
      assert.deepEqual(hostStyles, { status: "none", h2: "rgb(255, 0, 0)", svg: "rgb(0, 255, 0)" }, "the page's rules still apply to its own elements");
      if (await host.evaluate((h) => h.isConnected)) await playToEnd(page);
    }
    assert.equal(await page.evaluate(() => window.finished), "done");
    assert.deepEqual(await hostElements(page), before);
    const data = await page.evaluate(() => window.jsPsych.data.get().values());
    assert.deepEqual(data.map((d) => d.length), [3, 3], "both trials played to their step limit");
    // Under the strict policy nothing was blocked, and both trials shared one worker.
    assert.deepEqual(await page.evaluate(() => window.cspViolations), []);
    assert.equal(await page.evaluate(() => window.workersStarted), 1, "one worker for both trials");
  } finally {
    await close();
  }
});

test("inside the trial's shadow root the keyboard works as on the study page: arrows between entities, Enter opens the menu on its first item, Escape gives the focus back", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage(HOSTILE);
  try {
    await startTrials(page, 1);
    await accepting(page);
    const focused = () =>
      page.evaluate((h) => {
        const a = document.querySelector(h).shadowRoot.activeElement;
        return a ? { kind: a.getAttribute("data-kind"), menuItem: a.classList.contains("menu-item"), text: a.textContent } : null;
      }, HOST);
    await page.focus(`${HOST} #plan .ent[data-kind=room]`);
    assert.equal((await focused())?.kind, "room");
    await page.keyboard.press("ArrowRight");
    const entity = await focused();
    assert.ok(entity?.kind, "an arrow moves the focus to another entity of the plan");
    await page.keyboard.press("Enter");
    await page.waitForFunction((h) => document.querySelector(h).shadowRoot.activeElement?.classList.contains("menu-item"), HOST, { timeout: WAIT });
    assert.equal(await page.isVisible(`${HOST} #menu`), true);
    await page.keyboard.press("Escape");
    assert.equal(await page.isHidden(`${HOST} #menu`), true);
    assert.deepEqual(await focused(), entity, "the focus is back where the menu came from");
    // A press outside the menu closes it (a press on its items does not: every move() clicks one).
    await page.keyboard.press("Enter");
    await page.waitForSelector(`${HOST} #menu:not([hidden])`, { timeout: WAIT });
    await page.mouse.click(2, 2);
    assert.equal(await page.isHidden(`${HOST} #menu`), true);
    assert.deepEqual(await hostElements(page), IDS.map((id) => [id, 1, `the host's ${id}`]), "the page's own elements are left alone");
  } finally {
    await close();
  }
});
