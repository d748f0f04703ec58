// The jsPsych plugin in the helper seat (role "helper"), with the real jsPsych 8, in
// headless Chromium: a timeline where a person first plays the main agent's seat of an
// episode (its task card tells the test the goal's words), then helps the main agent on the
// same episode from the helper seat by clicking and pressing W, the trial's screen holding
// none of those words at any step; the trial's data (role, main, rollout seed, guesses, the
// step rows); and simulation of the seat by HP_RG and by a noisy NOPA, in data-only and
// visual mode, which must play the same trajectory, and again the same.
//
//   node --test e2e/jspsych-seat.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { WAIT } from "./harness.mjs";
import { accepting, HOST, move, openPage } from "./jspsych-page.mjs";

const EP = { apartment: 3, task: "setup_table", seed: 1 };
const OWAH = new URL("../target/debug/owah", import.meta.url).pathname;

/** What of the goal the trial's screen holds now: any of `words` in its shadow root, a checklist, a task card shown. */
async function goalLeaks(page, words) {
  return page.evaluate((words) => {
    const root = document.querySelector(".nopa-owah-host")?.shadowRoot;
    if (!root) return [];
    const html = root.innerHTML;
    const found = words.filter((w) => html.includes(w));
    if (root.querySelector("[data-need], [data-have], [data-part=goal] li")) found.push("a goal checklist item");
    if ((root.querySelector("[data-part=goal-text]")?.textContent ?? "").trim()) found.push("the goal text");
    if (!root.querySelector("[data-part=task-card]")?.hidden) found.push("the task card");
    return found;
  }, words);
}

test("a person helps the main agent from the helper seat in a jsPsych timeline, guesses its goal; the screen never holds the goal", { timeout: 8 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    await page.evaluate((ep) => {
      window.rows = [];
      window.guessRows = [];
      const jsPsych = initJsPsych();
      window.jsPsych = jsPsych;
      const base = { type: window.jsPsychOwah, ...ep, participant: "p1", study: "s1", on_step: (r) => void window.rows.push(r) };
      window.finished = jsPsych.run([
        { ...base, helper: "none", max_steps: 1 },
        {
          ...base,
          role: "helper",
          main: "planner",
          guess: true,
          max_steps: 40,
          // The page's store refuses the first guess (offline), then takes them.
          on_guess: (g) => {
            if (!window.guessRefused) {
              window.guessRefused = true;
              throw new Error("the store is offline");
            }
            window.guessRows.push(g);
          },
        },
      ]).then(() => "done", (e) => `failed: ${e.message}`);
    }, EP);
    // The main agent's seat first: its task card says the goal.
    await accepting(page);
    const words = await page.evaluate(() => {
      const root = document.querySelector(".nopa-owah-host").shadowRoot;
      return [root.querySelector("[data-part=goal-text]").textContent, root.querySelector("[data-part=task-title]").textContent, ...[...root.querySelectorAll("[data-part=goal] li")].map((li) => li.dataset.text)].filter((t) => t && t.trim());
    });
    assert.ok(words.length >= 3, `the main seat shows the goal (${words})`);
    const first = await page.$(HOST);
    await move(page, first, 0);
    await page.waitForFunction((h) => !h.isConnected, first, { timeout: WAIT });
    // The helper seat: the partner card and Wait, you as Y and the partner as P.
    await page.waitForSelector(`${HOST} [data-part=partner-card]:not([hidden])`, { timeout: WAIT });
    const host = await page.$(HOST);
    let waits = 0;
    let clicks = 0;
    // A guess at the first turn: the goal's first predicate (the test reads it from owah, the page never has it).
    const truth = JSON.parse(execFileSync(OWAH, ["episode-sample", "--apartment", String(EP.apartment), "--task", EP.task, "--seed", String(EP.seed)], { encoding: "utf8", maxBuffer: 64 << 20 })).goal;
    const p0 = truth.preds[0];
    await accepting(page);
    const guessStep = Number(await host.getAttribute("data-step"));
    const sel = (f) => `${HOST} [data-part=guess-card] .guess-row[data-row="0"] select[data-field=${f}]`;
    await page.selectOption(sel("obj"), p0.obj);
    await page.selectOption(sel("container"), String(p0.container));
    await page.selectOption(sel("rel"), p0.rel);
    await page.selectOption(sel("count"), String(p0.count));
    await page.click(`${HOST} [data-part=guess-card] button[data-act=save]`);
    // on_guess refused it: the box says so and keeps nothing; saved again, it is taken.
    await page.waitForFunction((sel) => /not saved.*offline/.test(document.querySelector(".nopa-owah-host").shadowRoot.querySelector(sel)?.textContent ?? ""), "[data-part=guess-card]", { timeout: WAIT });
    assert.equal(await page.$(`${HOST} [data-part=guess-card] .guess-saved li`), null, "a refused guess is not shown as saved");
    await accepting(page);
    await page.click(`${HOST} [data-part=guess-card] button[data-act=save]`);
    await page.waitForSelector(`${HOST} [data-part=guess-card] .guess-saved li`, { timeout: WAIT });
    await accepting(page);
    assert.equal(Number(await host.getAttribute("data-step")), guessStep, "the world waited for the guess");
    const handed = await page.evaluate(() => window.guessRows);
    assert.equal(handed.length, 1, "on_guess took the guess once, before the next input");
    assert.deepEqual([handed[0].study, handed[0].participant, handed[0].step, handed[0].goal], ["s1", "p1", guessStep, { preds: [p0] }]);
    assert.ok(!("f1" in handed[0]) && handed[0].text.length > 0, "handed over in words, unscored");
    for (let turn = 0; turn < 200; turn++) {
      const state = await page.waitForFunction((h) => (!h.isConnected ? "ended" : h.dataset.accepting === "true" ? "turn" : null), host, { timeout: WAIT, polling: 50 });
      if ((await state.jsonValue()) === "ended") break;
      const step = Number(await host.getAttribute("data-step"));
      assert.deepEqual(await goalLeaks(page, words), [], `nothing of the goal at step ${step}`);
      assert.ok(step >= 2, "the warm-up played by itself");
      assert.equal(await page.textContent(`${HOST} #plan .agent-you .agent-letter`), "Y");
      assert.equal(await page.textContent(`${HOST} #plan .agent-main .agent-letter`), "P");
      if (turn % 4 === 1) {
        const objs = await host.$$("#plan [data-kind=object]");
        const o = objs[turn % objs.length];
        // A small icon may lie under a label: then, as a person would, from the keyboard.
        if (!(await o.click({ timeout: 2_000 }).then(() => true, () => false))) {
          await o.focus();
          await page.keyboard.press("Enter");
        }
        const item = await host.waitForSelector("#menu:not([hidden]) .menu-item", { timeout: WAIT });
        await item.click();
        clicks += 1;
      } else if (turn % 2 === 0) {
        await page.keyboard.press("w");
        waits += 1;
      } else {
        await host.$("[data-part=wait]").then((b) => b.click());
        waits += 1;
      }
      await page.waitForFunction(([h, s]) => !h.isConnected || Number(h.dataset.step) > s || h.dataset.accepting === "true", [host, step], { timeout: WAIT, polling: 50 });
    }
    assert.ok(waits >= 2 && clicks >= 1, `${waits} waits, ${clicks} clicks`);
    assert.equal(await page.evaluate(() => window.finished), "done");
    const d = await page.evaluate(() => window.jsPsych.data.get().values().filter((x) => x.trial_type === "owah")[1]);
    assert.equal(d.role, "helper");
    assert.equal(d.main, "planner");
    assert.equal(d.rollout_seed, 0);
    // Scored once the trial was over: one true predicate of count c out of T, F1 = 2c/(T + c).
    const T = truth.preds.reduce((n, p) => n + p.count, 0);
    assert.equal(d.guesses.length, 1);
    assert.equal(d.guesses[0].step, guessStep);
    assert.deepEqual(d.guesses[0].goal, { preds: [p0] });
    assert.ok(Math.abs(d.guesses[0].f1 - (2 * p0.count) / (T + p0.count)) < 1e-12, `F1 ${d.guesses[0].f1}, by hand ${(2 * p0.count) / (T + p0.count)}`);
    assert.equal(d.helper, "none");
    assert.equal(d.condition, "helper_seat");
    assert.deepEqual(d.steps.map((r) => r.step), Array.from({ length: d.length }, (_, i) => i + 1));
    assert.ok(d.steps.every((r) => r.role === "helper"));
    assert.deepEqual(d.steps.slice(0, 2).map((r) => r.helper_action.type), ["noop", "noop"], "the helper waits in the warm-up");
    assert.ok(d.steps.some((r) => r.helper_action.type !== "noop"), "the person's clicks are the helper's actions");
    // The recording (given once the trial is over) replays as a helper seat's.
    const rec = JSON.parse(d.recording);
    assert.equal(rec.external_helper, true);
    assert.equal(rec.steps.at(-1).hash, d.hash);
    const rows = await page.evaluate(() => window.rows);
    assert.deepEqual(rows.slice(1).map((r) => r.row_id), d.steps.map((r) => r.row_id), "on_step had every row of the seat, once");
  } finally {
    await close();
  }
});

test("simulate in the helper seat: HP_RG and a noisy NOPA, data-only and visual, the same trajectory each time", { timeout: 10 * 60_000 }, async (t) => {
  const { page, close } = await openPage();
  try {
    const sim = (mode, options) =>
      page.evaluate(
        async ([mode, options, ep]) => {
          document.body.replaceChildren();
          const jsPsych = initJsPsych();
          // Rollout seed 1, as `owah run --seed 1` seeds this episode's helper (with seed 0 HP_RG waits throughout).
          await jsPsych.simulate([{ type: window.jsPsychOwah, ...ep, role: "helper", main: "planner", rollout_seed: 1, simulation_options: options }], mode);
          const d = jsPsych.data.get().values()[0];
          return { role: d.role, hash: d.hash, length: d.length, error: d.error, actions: d.steps.map((r) => r.helper_action.type), hashes: d.steps.map((r) => r.hash) };
        },
        [mode, options, EP],
      );
    const rg = { helper: "hp_rg" };
    const [a, b] = [await sim("data-only", rg), await sim("visual", rg)];
    assert.equal(a.role, "helper");
    assert.equal(a.error, null);
    assert.deepEqual(b, a, "HP_RG through the screen plays what it plays without one");
    assert.ok(a.actions.some((x) => x !== "noop"), `HP_RG does something: ${JSON.stringify(a.actions)}`);
    // Not HP_RG's own rollout to the step: the page lets a walk go on by itself where the policy,
    // asked at every step, might have turned (docs/study.md); reported, not asserted.
    const own = JSON.parse(execFileSync(OWAH, ["run", "--json", "--apartment", String(EP.apartment), "--task", EP.task, "--seed", String(EP.seed), "--helper", "hp_rg"], { encoding: "utf8", maxBuffer: 64 << 20 })).trajectory;
    const same = a.hashes.findIndex((h, i) => own.steps[i]?.hash !== h);
    t.diagnostic(`HP_RG simulated: ${a.length} steps; its own rollout (owah run): ${own.length} steps; the same to step ${same < 0 ? a.length : same}`);
    const nopa = await sim("data-only", { helper: "nopa" });
    const noisy = await sim("data-only", { helper: "nopa", epsilon: 0.5 });
    assert.deepEqual(await sim("visual", { helper: "nopa", epsilon: 0.5 }), noisy, "the noisy NOPA's draws are the trial's, not the mode's");
    assert.deepEqual(await sim("data-only", { helper: "nopa", epsilon: 0.5 }), noisy, "and the same again");
    // Waiting half the time is another episode than NOPA's own choices, with more waits.
    const count = (r) => r.actions.filter((x) => x === "noop").length / r.actions.length;
    assert.notEqual(noisy.hash, nopa.hash);
    assert.ok(count(noisy) > count(nopa), `waits: noisy ${count(noisy).toFixed(2)}, NOPA ${count(nopa).toFixed(2)}`);
    // A wrong simulated helper is named, not replaced.
    const bad = await page.evaluate(async (ep) => {
      document.body.replaceChildren();
      const jsPsych = initJsPsych();
      try {
        await jsPsych.simulate([{ type: window.jsPsychOwah, ...ep, role: "helper", main: "planner", simulation_options: { helper: "hp_gt" } }], "data-only");
        return "ran";
      } catch (e) {
        return e.message;
      }
    }, EP);
    assert.match(bad, /simulation_options 'helper': "hp_gt" is not a simulated helper/);
  } finally {
    await close();
  }
});
