// The Teach card in the built page (dist/), driven as a person would: the sliders and
// checkboxes of a NOPA-family helper (K in the URL and back from it, invalid URL values
// ignored, disabled for other helpers, Copy link), uniform proposals against the GPN's
// (the F1 chart of the belief panel), and "Compare with": a second game with another
// helper in lock-step, both reaching success in watch mode. Needs a build (npm run build)
// and /usr/bin/chromium.
//
//   node --test e2e/teach.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { drawnWith, openDemo, screenshot, WAIT, ready, stepNow } from "./harness.mjs";

const NOPA_EPISODE = "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch";

/** Presses Step `n` times, waiting for each step to come back. */
async function stepTimes(page, n) {
  const s0 = await stepNow(page);
  for (let i = 1; i <= n; i++) {
    await page.click("#watch-step");
    await page.waitForFunction(
      (want) =>
        Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) >= want &&
        document.querySelector("#watch-step")?.disabled === false,
      s0 + i,
      { timeout: WAIT, polling: 50 },
    );
  }
}

/** Waits until the episode was started again with `want` in its link (step 0, nothing in progress). */
async function restarted(page, want) {
  await drawnWith(page, want);
  await page.waitForFunction(() => document.querySelector("#step")?.textContent === "Step 0", null, { timeout: WAIT });
}

async function fastest(page) {
  await page.focus("#speed");
  await page.keyboard.press("End");
  assert.match(await page.textContent("#speed-out"), /^20 /);
}

async function belief(page) {
  return page.evaluate(() => ({
    particles: document.querySelectorAll("#particles li.particle").length,
    summary: document.querySelector("#belief-summary")?.textContent ?? "",
    top: document.querySelector("#posterior li.post-row")?.dataset.text ?? null,
    topP: Number(document.querySelector("#posterior li.post-row")?.dataset.p ?? NaN),
    points: Number(document.querySelector("#f1-chart")?.dataset.points ?? 0),
    last: Number(document.querySelector("#f1-chart")?.dataset.last || NaN),
    polyline: document.querySelector("#f1-chart polyline")?.getAttribute("points") ?? "",
  }));
}

test("Teach: K set with the slider goes into the URL and comes back from it", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: NOPA_EPISODE });
  try {
    await ready(page);
    assert.equal(await page.isDisabled("#teach-k"), false, "NOPA's settings can be changed");
    assert.equal(await page.inputValue("#teach-k"), "20", "K starts at the paper's 20");
    assert.equal(await page.textContent("#teach-k-out"), "20");
    assert.equal(await page.textContent("label[for=teach-k] .teach-name"), "K");
    assert.doesNotMatch(page.url(), /[?&]k=/, "defaults stay out of the URL");

    // K down to 5 with the keyboard: Home (1), then four steps right.
    await page.focus("#teach-k");
    await page.keyboard.press("Home");
    for (let i = 0; i < 4; i++) await page.keyboard.press("ArrowRight");
    assert.equal(await page.textContent("#teach-k-out"), "5");
    await restarted(page, { k: "5" });
    const u = new URL(page.url());
    assert.equal(u.searchParams.get("helper"), "nopa");
    assert.equal(u.searchParams.get("seed"), "1");
    for (const k of ["t_prop", "w_r", "w_c", "w_m", "sims", "inverse_planning", "return_edges", "offer_edges", "uniform"]) {
      assert.equal(u.searchParams.get(k), null, `${k} is at its default: not in the URL`);
    }

    // The shared link: reloading it restores the slider, and NOPA runs with K = 5.
    await page.goto(page.url());
    await ready(page);
    assert.equal(await page.inputValue("#teach-k"), "5");
    assert.equal(await page.textContent("#teach-k-out"), "5");
    await stepTimes(page, 20);
    const b = await belief(page);
    assert.ok(b.particles > 0 && b.particles <= 5, `hypotheses listed with K = 5: ${b.particles} (${b.summary})`);
    assert.match(b.summary, /of [1-5] hypotheses/);

    // Copy link: copied, or (without clipboard access) shown selected for Ctrl+C.
    await page.click("#copy-link");
    await page.waitForFunction(() => /\S/.test(document.querySelector("#link-note")?.textContent ?? ""), null, { timeout: WAIT });
    const note = await page.textContent("#link-note");
    assert.match(note, /Link copied|Ctrl\+C/);
    // The link is the page's URL and, after "#at=", the position (e2e/lessons.test.mjs reopens one).
    const copied = await page.inputValue("#link-field");
    assert.equal(copied.split("#")[0], page.url());
    assert.match(new URL(copied).hash, /^#at=\d+\.[0-9a-f]{16}/);
    await screenshot(page, "teach-k5", { fullPage: true });

    // Invalid values in a link are not used, and the page says which and why; valid ones are kept.
    // The ranges are the Rust ones: sims 15 is fine, 5000 is not.
    await page.goto(new URL(`${NOPA_EPISODE}&k=0&w_m=abc&uniform=maybe&t_prop=7&sims=5000`, page.url()).href);
    await ready(page);
    assert.match(await page.textContent("#status"), /^4 values of the link could not be used/);
    const status = await page.textContent("#notice");
    for (const bad of ["k=0 must be a whole number from 1 to 200", "w_m=abc", "uniform=maybe", "sims=5000 must be a whole number from 1 to 2000"]) {
      assert.ok(status.includes(bad), `the notice names ${bad}: ${status}`);
    }
    assert.equal(await page.inputValue("#teach-k"), "20");
    assert.equal(await page.inputValue("#teach-t_prop"), "7");
    assert.equal(await page.inputValue("#teach-w_m"), "5");
    assert.equal(await page.inputValue("#teach-sims"), "100");
    assert.equal(await page.isChecked("#teach-uniform"), false);
    const u2 = new URL(page.url());
    assert.equal(u2.searchParams.get("t_prop"), "7");
    for (const k of ["k", "w_m", "uniform", "sims"]) assert.equal(u2.searchParams.get(k), null, `${k} was invalid`);

    // Other helpers ignore these settings: the controls are disabled, with a note.
    await page.selectOption("#helper", "hp_gt");
    await restarted(page, { helper: "hp_gt" });
    assert.equal(await page.isDisabled("#teach-k"), true);
    assert.equal(await page.isDisabled("#teach-uniform"), true);
    assert.match(await page.textContent("#teach-note"), /apply to NOPA/);
    assert.equal(new URL(page.url()).searchParams.get("t_prop"), null);
    // AF_GPN takes the GoalInf settings only (the Rust registry says which).
    await page.selectOption("#helper", "af_gpn");
    await restarted(page, { helper: "af_gpn" });
    for (const k of ["k", "t_prop", "sims", "inverse_planning"]) assert.equal(await page.isDisabled(`#teach-${k}`), false, `AF_GPN takes ${k}`);
    for (const k of ["w_r", "w_m", "uniform", "offer_edges"]) assert.equal(await page.isDisabled(`#teach-${k}`), true, `AF_GPN does not take ${k}`);
    assert.equal(new URL(page.url()).searchParams.get("t_prop"), "7", "AF_GPN runs with T_prop = 7 too");
    // The card names them as the paper does, not by their URL keys.
    const card = await page.textContent("#teach-note");
    assert.match(card, /takes: K, T_prop, .*inverse planning/);
    assert.doesNotMatch(card, /\bt_prop\b|inverse_planning/);
    // Back to NOPA: the setting is still there.
    await page.selectOption("#helper", "nopa");
    await restarted(page, { helper: "nopa" });
    assert.equal(await page.isDisabled("#teach-k"), false);
    assert.equal(new URL(page.url()).searchParams.get("t_prop"), "7");
  } finally {
    await close();
  }
});

test("Teach: uniform proposals instead of the GPN, seen in the belief panel and the F1 chart", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: NOPA_EPISODE });
  try {
    await ready(page);
    assert.match(await page.textContent("#f1-caption"), /hypotheses match the true goal/);
    assert.equal(await page.getAttribute("#f1-chart", "data-points"), "0");
    await stepTimes(page, 20);
    const gpn = await belief(page);
    assert.equal(gpn.points, 20, "one F1 point per step");
    assert.ok(gpn.polyline.split(" ").length === 20, "the chart draws them");
    assert.ok(gpn.particles > 0 && gpn.top, `GPN run: ${JSON.stringify(gpn)}`);
    assert.ok(gpn.last >= 0 && gpn.last <= 1);

    // Uniform proposals: the episode starts again with them (and the URL says so).
    await page.check("#teach-uniform");
    await restarted(page, { uniform: "1" });
    assert.equal(await page.getAttribute("#f1-chart", "data-points"), "0", "the chart starts again");
    await stepTimes(page, 20);
    const uni = await belief(page);
    assert.equal(uni.points, 20);
    assert.ok(uni.particles > 0 && uni.top, `uniform run: ${JSON.stringify(uni)}`);
    // The same episode, the same seeds: guessing goals at random does worse than the GPN here.
    assert.ok(uni.last < gpn.last, `F1 after 20 steps: uniform ${uni.last} vs GPN ${gpn.last}`);
    assert.ok(uni.top !== gpn.top || uni.topP < gpn.topP, `top row: uniform "${uni.top}" ${uni.topP} vs GPN "${gpn.top}" ${gpn.topP}`);
    console.log(`F1 after 20 steps: GPN ${gpn.last.toFixed(2)} ("${gpn.top}"), uniform ${uni.last.toFixed(2)} ("${uni.top}")`);
    await screenshot(page, "teach-uniform", { fullPage: true });

    // Reset to defaults: back to the GPN, out of the URL.
    await page.click("#teach-reset");
    await restarted(page, { uniform: null });
    assert.equal(await page.isChecked("#teach-uniform"), false);
  } finally {
    await close();
  }
});

test("Compare with: NOPA and no helper on one episode, both finish in watch mode", { timeout: 20 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: NOPA_EPISODE });
  try {
    await ready(page);
    assert.equal(await page.inputValue("#compare-with"), "", "no comparison by default");
    assert.equal(await page.isVisible("#compare"), false);
    await page.selectOption("#compare-with", "none");
    await page.locator("#compare").waitFor({ state: "visible", timeout: WAIT });
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.state === "running", null, { timeout: WAIT });
    assert.match(await page.textContent("#compare-title"), /Compare with None/i);
    assert.ok((await page.locator("#compare-plan [data-kind=room]").count()) === 4, "the second plan is drawn");

    // Lock-step: a few Step presses move both games.
    await stepTimes(page, 3);
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.step === "3", null, { timeout: WAIT });
    // Step back goes back in both.
    await page.click("#step-back");
    await page.waitForFunction(() => document.querySelector("#step")?.textContent === "Step 2", null, { timeout: WAIT });
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.step === "2", null, { timeout: WAIT });

    await fastest(page);
    await page.click("#watch-play");
    const dialog = page.locator("#success");
    await dialog.waitFor({ state: "visible", timeout: 15 * 60_000 });
    const mainSteps = await stepNow(page);
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.state === "success", null, { timeout: 15 * 60_000, polling: 200 });
    const cmpSteps = Number(await page.getAttribute("#compare", "data-step"));
    assert.ok(mainSteps > 2 && mainSteps < 250, `NOPA: ${mainSteps} steps`);
    assert.ok(cmpSteps > 2 && cmpSteps < 250, `none: ${cmpSteps} steps`);
    // Both counts are shown on the page.
    assert.match(await page.textContent("#compare-result"), new RegExp(`Task complete in ${cmpSteps} steps`));
    assert.match(await page.textContent("#compare-step"), new RegExp(`Step ${cmpSteps}$`));
    assert.match(await page.textContent("#compare-main"), new RegExp(`task complete in ${mainSteps} steps`));
    assert.match((await dialog.textContent()) ?? "", new RegExp(`Task complete in ${mainSteps} steps`));
    console.log(`compare: NOPA ${mainSteps} steps, none ${cmpSteps} steps`);
    await page.click("#success-close");
    await screenshot(page, "teach-compare", { fullPage: true });

    // The link keeps the comparison.
    await page.goto(page.url());
    await ready(page);
    assert.equal(await page.inputValue("#compare-with"), "none");
    await page.locator("#compare").waitFor({ state: "visible", timeout: WAIT });
    // A few steps, then another episode: the second game starts again with it.
    await stepTimes(page, 4);
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.step === "4", null, { timeout: WAIT });
    await page.fill("#seed", "2");
    await page.click("#new-episode");
    await restarted(page, { seed: "2" });
    await page.waitForFunction(
      () => document.querySelector("#compare")?.dataset.state === "running" && document.querySelector("#compare")?.dataset.step === "0",
      null,
      { timeout: WAIT },
    );
    await stepTimes(page, 1);
    await page.waitForFunction(() => document.querySelector("#compare")?.dataset.step === "1", null, { timeout: WAIT });
    // Switching it off hides the second game.
    await page.selectOption("#compare-with", "");
    await page.locator("#compare").waitFor({ state: "hidden", timeout: WAIT });
    assert.equal(new URL(page.url()).searchParams.get("compare"), null);
  } finally {
    await close();
  }
});
