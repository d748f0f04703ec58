// NOPA in the built page (dist/), driven as a person would: the belief panel during a
// watched episode (posterior bars, hypotheses, the helper's log and its live region),
// exporting the episode, importing it back through the file input (the worker replays it
// and checks every state hash), a tampered file's error, and Step back. Long tasks on the
// main thread during the NOPA episode go to artifacts/longtasks.json (reported, never
// asserted). Needs a build (npm run build) and /usr/bin/chromium.
//
//   node --test e2e/belief.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdir, readFile, writeFile } from "node:fs/promises";
import path from "node:path";
import { ARTIFACTS, assertClean, episodesShown, launch, newEpisode, newPage, openDemo, screenshot, serveDist, WAIT, ready, stepNow } from "./harness.mjs";

const NOPA_EPISODE = "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch";

async function waitStep(page, n) {
  await page.waitForFunction(
    (want) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) >= want,
    n,
    { timeout: WAIT, polling: 50 },
  );
}

async function fastest(page) {
  await page.focus("#speed");
  await page.keyboard.press("End");
  assert.match(await page.textContent("#speed-out"), /^20 /);
}

/** Goal-class words of a posterior row ("2 plates on the kitchen table" → "plates"). */
function rowNoun(text) {
  const m = /^\d+ (.+?) (on|in) the .+$/.exec(text);
  return m ? m[1] : null;
}

/** Whether `noun` (singular or plural, as the posterior says it) names something in the goal. */
function namesGoalClass(noun, goalText, goalItems) {
  const forms = new Set([noun, noun.replace(/e?s$/, ""), noun.replace(/^(\S+?)e?s\b/, "$1")]);
  const hay = [goalText, ...goalItems].map((s) => s.toLowerCase());
  return [...forms].some((f) => f.length > 1 && hay.some((h) => h.includes(f.toLowerCase())));
}

test("NOPA in watch mode: the belief panel names the goal, the log and live region speak", { timeout: 15 * 60_000 }, async () => {
  const server = await serveDist();
  const context = await launch();
  try {
    const page = await newPage(context);
    // Long tasks on the page's main thread, from the very start (reported, not asserted).
    await page.addInitScript(() => {
      window.__longtasks = [];
      try {
        new PerformanceObserver((list) => {
          for (const e of list.getEntries()) window.__longtasks.push({ start: e.startTime, duration: e.duration });
        }).observe({ type: "longtask", buffered: true });
      } catch {
        window.__longtasks = null;
      }
    });
    await page.goto(new URL(NOPA_EPISODE, server.url).href);
    await ready(page);
    assert.equal(await page.inputValue("#helper"), "nopa");
    assert.equal(await page.getAttribute("#mode-watch", "aria-pressed"), "true");
    assert.equal(await page.isVisible("#belief"), true);
    assert.equal(await page.isVisible("#belief-none"), false, "NOPA has a belief");
    assert.equal(await page.getAttribute("#helper-live", "aria-live"), "polite");
    assert.equal(await page.getAttribute("#helper-live", "role"), "status");
    await fastest(page);

    const t0 = await page.evaluate(() => performance.now());
    await page.click("#watch-play");
    // Mid-episode: the posterior shows labelled bars with percentages.
    await page.waitForFunction(
      () => document.querySelectorAll("#posterior li.post-row").length > 0 || document.querySelector("#success")?.open === true,
      null,
      { timeout: WAIT, polling: 100 },
    );
    const mid = await page.$$eval("#posterior li.post-row", (lis) =>
      lis.map((li) => ({ text: li.querySelector(".post-text")?.textContent ?? "", p: li.querySelector(".post-p")?.textContent ?? "" })),
    );
    assert.ok(mid.length > 0, "no posterior rows while NOPA played");
    assert.ok(mid.every((r) => r.text.length > 0 && /^\d+%$/.test(r.p)), JSON.stringify(mid));
    await screenshot(page, "belief-mid", { fullPage: true });

    const dialog = page.locator("#success");
    await dialog.waitFor({ state: "visible", timeout: 10 * 60_000 });
    const steps = await stepNow(page);
    const t1 = await page.evaluate(() => performance.now());
    assert.match((await dialog.textContent()) ?? "", new RegExp(`Task complete in ${steps} steps?`));

    // At the end, the top posterior row names an object class of the goal.
    const goalText = (await page.textContent("#goal-text")) ?? "";
    const goalItems = await page.$$eval("#goal li .what", (xs) => xs.map((x) => x.textContent ?? ""));
    const rows = await page.$$eval("#posterior li.post-row", (lis) => lis.map((li) => li.dataset.text ?? ""));
    assert.ok(rows.length > 0, "no posterior rows at the end");
    const noun = rowNoun(rows[0]);
    assert.ok(noun, `cannot read the top posterior row "${rows[0]}"`);
    assert.ok(namesGoalClass(noun, goalText, goalItems), `top row "${rows[0]}" names nothing in the goal "${goalText}" ${JSON.stringify(goalItems)}`);

    // The hypotheses list says which are alive and what rejected the others.
    const particles = await page.$$eval("#particles li.particle", (lis) =>
      lis.map((li) => ({ alive: li.dataset.alive === "true", text: li.textContent ?? "" })),
    );
    assert.ok(particles.length > 0, "no hypotheses listed");
    assert.ok(particles.every((p) => p.alive || /rejected/.test(p.text)), JSON.stringify(particles.slice(0, 5)));
    assert.match((await page.textContent("#chosen")) ?? "", /\S/);

    // The event log (newest first) and the live region got words.
    const events = await page.$$eval("#events li.event", (lis) =>
      lis.map((li) => ({ step: Number(li.dataset.step), text: li.querySelector(".ev-text")?.textContent ?? "" })),
    );
    assert.ok(events.length > 0, "the helper's log is empty");
    assert.ok(events.every((e) => e.text.trim().length > 0));
    for (let i = 1; i < events.length; i++) assert.ok(events[i - 1].step >= events[i].step, "the log is newest first");
    const live = ((await page.textContent("#helper-live")) ?? "").trim();
    assert.ok(live.length > 0, "the live region never announced anything");
    await screenshot(page, "belief-success", { fullPage: true });

    const lt = await page.evaluate(() => window.__longtasks);
    const during = (lt ?? []).filter((e) => e.start >= t0 && e.start <= t1);
    const report = {
      episode: NOPA_EPISODE,
      steps,
      episode_ms: Math.round(t1 - t0),
      supported: lt !== null,
      count: during.length,
      max_ms: during.length ? Math.max(...during.map((e) => e.duration)) : 0,
      total_ms: Math.round(during.reduce((s, e) => s + e.duration, 0)),
      count_whole_page: (lt ?? []).length,
      entries: during,
    };
    await mkdir(ARTIFACTS, { recursive: true });
    await writeFile(path.join(ARTIFACTS, "longtasks.json"), JSON.stringify(report, null, 1));
    console.log(
      `NOPA watch: success in ${steps} steps (${report.episode_ms} ms); top row "${rows[0]}"; ` +
        `${events.length} log entries; main-thread long tasks: ${report.count}, max ${report.max_ms} ms (artifacts/longtasks.json)`,
    );
    assertClean(page);
  } finally {
    await context.close();
    await server.close();
  }
});

test("export the episode, import it back, a tampered file fails, Step back undoes a step", { timeout: 10 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: NOPA_EPISODE });
  try {
    await ready(page);
    assert.equal(await page.isDisabled("#step-back"), true, "nothing to undo at step 0");
    // Six steps, one Step press at a time, keeping the hash after each.
    const hashes = [await page.textContent("#hash")];
    for (let i = 1; i <= 6; i++) {
      await page.click("#watch-step");
      await waitStep(page, i);
      await page.waitForFunction(() => document.querySelector("#watch-step")?.disabled === false, null, { timeout: WAIT });
      hashes.push(await page.textContent("#hash"));
    }
    assert.equal(await stepNow(page), 6);

    // Step back: step 5 again, with step 5's state.
    await page.click("#step-back");
    await page.waitForFunction(() => document.querySelector("#step")?.textContent === "Step 5", null, { timeout: WAIT });
    assert.equal(await page.textContent("#hash"), hashes[5]);
    assert.match(await page.textContent("#status"), /Stepped back to step 5/);
    // The planner plays on from there.
    await page.click("#watch-step");
    await waitStep(page, 6);

    // Export: the page offers a .json download with the recording.
    const before = await page.textContent("#hash");
    const [download] = await Promise.all([page.waitForEvent("download", { timeout: WAIT }), page.click("#export")]);
    assert.match(download.suggestedFilename(), /\.json$/);
    const file = path.join(ARTIFACTS, "belief-recording.json");
    await mkdir(ARTIFACTS, { recursive: true });
    await download.saveAs(file);
    const json = await readFile(file, "utf8");
    const rec = JSON.parse(json);
    assert.equal(rec.steps.length, 6);
    assert.equal(rec.steps[5].hash, before);

    // Another episode, then import the file: the same state as before the export.
    await page.fill("#seed", "2");
    const shown = await episodesShown(page);
    await page.click("#new-episode");
    assert.match(await newEpisode(page, shown), /\/2\/[a-z_]+$/);
    assert.equal(await page.textContent("#step"), "Step 0");
    assert.notEqual(await page.textContent("#hash"), before);
    await page.setInputFiles("#import", file);
    await page.waitForFunction(() => /Imported/.test(document.querySelector("#status")?.textContent ?? ""), null, { timeout: WAIT });
    assert.equal(await page.textContent("#hash"), before, "the imported episode's state hash equals the exported one's");
    assert.equal(await stepNow(page), 6);
    assert.match(page.url(), /apartment=0&task=setup_table&seed=1&helper=nopa/);
    assert.equal(await page.isVisible("#import-error"), false);
    assert.equal(await page.isVisible("#belief-body"), true, "the replayed NOPA has its belief");

    // A tampered recording: the worker's message (naming the step) shows in the page. (Edited
    // as text: the file holds u64 RNG words that JSON.parse would round.)
    const h4 = `"hash":"${rec.steps[3].hash}"`;
    assert.equal(json.split(h4).length, 2, "step 4's hash occurs once");
    const bad = json.replace(h4, '"hash":"0000000000000000"');
    await page.setInputFiles("#import", { name: "tampered.json", mimeType: "application/json", buffer: Buffer.from(bad) });
    await page.locator("#import-error").waitFor({ state: "visible", timeout: WAIT });
    const err = (await page.textContent("#import-error")) ?? "";
    assert.match(err, /tampered\.json/);
    assert.match(err, /step 4/);
    // The episode shown is still the imported one.
    assert.equal(await page.textContent("#hash"), before);
    // Not JSON at all.
    await page.setInputFiles("#import", { name: "junk.json", mimeType: "application/json", buffer: Buffer.from("not json") });
    await page.waitForFunction(() => /junk\.json/.test(document.querySelector("#import-error")?.textContent ?? ""), null, { timeout: WAIT });
    await screenshot(page, "belief-import-error", { fullPage: false });
  } finally {
    await close();
  }
});

test("helpers without a belief say so", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=hp_gt&mode=watch" });
  try {
    await ready(page);
    await page.locator("#belief-none").waitFor({ state: "visible", timeout: WAIT });
    assert.match(await page.textContent("#belief-none"), /No belief: this helper does not infer goals/);
    assert.equal(await page.isVisible("#belief-body"), false);
    // Switching to NOPA through the selector brings the belief back.
    const shown = await episodesShown(page);
    await page.selectOption("#helper", "nopa");
    assert.match(await newEpisode(page, shown), /\/nopa$/);
    await page.locator("#belief-body").waitFor({ state: "visible", timeout: WAIT });
    assert.equal(await page.isVisible("#belief-none"), false);
  } finally {
    await close();
  }
});
