// The jsPsych plugin (npm/jspsych.js) with the real jsPsych 8 and its official plugins,
// in headless Chromium: a timeline played as a participant plays it (clicks on the plan
// and menus, a Likert answer), the data jsPsych collects, simulation in both modes, bad
// parameters, on_step awaited before the next input, and what is left after a trial.
//
//   node --test e2e/jspsych.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { assertClean, openDemo, WAIT } from "./harness.mjs";

/** A page next to the example's vendor/ files: jsPsych + plugins as script tags, the O-WAH plugin imported. */
const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>jsPsych test</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="vendor/jspsych.css">
<script src="vendor/jspsych.js"></script>
<script src="vendor/plugin-instructions.js"></script>
<script src="vendor/plugin-survey-likert.js"></script>
<script type="module">
  import jsPsychOwah from "../../npm/jspsych.js";
  window.jsPsychOwah = jsPsychOwah;
  window.pluginReady = true;
</script></head><body></body></html>`;

/** The test page at /examples/jspsych/test.html (same origin as the package's files). */
async function openPage() {
  const d = await openDemo({ pathname: "/" });
  await d.page.route("**/examples/jspsych/test.html", (r) => r.fulfill({ status: 200, contentType: "text/html", body: PAGE }));
  await d.page.goto(new URL("/examples/jspsych/test.html", d.url).href);
  await d.page.waitForFunction(() => window.pluginReady === true, null, { timeout: WAIT });
  return d;
}

/** Resolves once every worker of the page has closed (Playwright lists a worker until its close event). */
async function noWorkers(page, what = "each trial stops its worker") {
  const closed = Promise.all(page.workers().map((w) => new Promise((res) => w.once("close", res))));
  await Promise.race([closed, new Promise((res) => setTimeout(res, 30_000))]);
  assert.equal(page.workers().length, 0, what);
}

/** The fields `info.data` declares. */
const FIELDS = ["episode", "condition", "helper", "length", "success", "max_steps", "hash", "recording", "steps", "error"];

/** Waits until the O-WAH trial on screen takes input (its root says so) and returns its step. */
async function accepting(page) {
  await page.waitForSelector(".nopa-owah[data-accepting=true]", { timeout: WAIT });
  return Number(await page.getAttribute(".nopa-owah", "data-step"));
}

/** Plays a short trial as a person: a room on the plan, then the menu's first choice, until that trial ends. */
async function playToEnd(page) {
  await accepting(page);
  const root = await page.$(".nopa-owah");
  let moves = 0;
  for (;;) {
    const state = await page.waitForFunction((r) => (!r.isConnected ? "ended" : r.dataset.accepting === "true" ? "turn" : null), root, { timeout: WAIT });
    if ((await state.jsonValue()) === "ended") return moves;
    // Rooms in turn, so each move walks somewhere new.
    const rooms = await root.$$("#plan [data-kind=room].ent");
    assert.ok(rooms.length >= 2, "the plan shows its rooms");
    await rooms[moves % rooms.length].click();
    await page.waitForSelector("#menu:not([hidden]) .menu-item", { timeout: WAIT });
    await page.click("#menu .menu-item");
    moves += 1;
    assert.ok(moves < 50, "the trial should end within its step limit");
  }
}

test("a timeline of instructions, two O-WAH trials and a Likert survey runs to the end as a participant plays it", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    const saved = await page.evaluate(() => {
      window.rows = [];
      const jsPsych = initJsPsych();
      window.jsPsych = jsPsych;
      const trial = (seed, helper) => ({ type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed, helper, max_steps: 4, participant: "p1", study: "s1", on_step: (r) => void window.rows.push(r) });
      window.finished = jsPsych.run([
        { type: jsPsychInstructions, pages: ["<p id='instr'>Play two short episodes.</p>"], show_clickable_nav: true },
        trial(1, "nopa"),
        trial(2, "hp_gt"),
        { type: jsPsychSurveyLikert, questions: [{ prompt: "How helpful was your partner?", name: "helpful", labels: ["1", "2", "3", "4", "5"], required: true }] },
      ]).then(() => "done", (e) => `failed: ${e.message}`);
      return true;
    });
    assert.ok(saved);
    await page.waitForSelector("#instr", { timeout: WAIT });
    await page.click("#jspsych-instructions-next");
    // Blind by default: no belief panel, no method name.
    await accepting(page);
    assert.equal(await page.$("#belief"), null, "no belief panel unless show_belief");
    assert.match(await page.textContent(".nopa-owah .agents"), /Your partner/);
    assert.equal(await page.isVisible(".nopa-owah #plan .agent-helper"), true, "the partner's dot is drawn");
    assert.doesNotMatch(await page.textContent(".nopa-owah"), /NOPA/);
    const m1 = await playToEnd(page);
    const m2 = await playToEnd(page);
    assert.ok(m1 >= 1 && m2 >= 1);
    await page.waitForSelector("#jspsych-survey-likert-form", { timeout: WAIT });
    // The third label ("3"): jsPsych records its index, 2.
    await page.check("input[name='Q0'][value='2']");
    await page.click("#jspsych-survey-likert-next");
    assert.equal(await page.evaluate(() => window.finished), "done");

    const data = await page.evaluate(() => window.jsPsych.data.get().values());
    const owah = data.filter((d) => d.trial_type === "owah");
    assert.equal(owah.length, 2);
    for (const [i, d] of owah.entries()) {
      assert.deepEqual(FIELDS.filter((f) => !(f in d)), [], `trial ${i} has every declared field`);
      assert.equal(d.episode, `a3/setup_table/${i + 1}`);
      assert.equal(d.helper, ["nopa", "hp_gt"][i]);
      assert.equal(d.condition, d.helper, "the condition defaults to the helper key");
      assert.equal(d.max_steps, 4);
      assert.equal(d.length, 4, "a short trial ends at its step limit");
      assert.equal(d.success, false);
      assert.match(d.hash, /^[0-9a-f]{16}$/);
      // One row per step, numbered 1…length, the last one's hash the trial's.
      assert.deepEqual(d.steps.map((r) => r.step), [1, 2, 3, 4]);
      assert.equal(d.steps.at(-1).hash, d.hash);
      assert.equal(d.steps[0].row_id, `s1/p1/${d.trial_index}/1`);
      assert.equal(d.steps[0].rt > 0, true, "the first step of a move has the participant's think time");
      const rec = JSON.parse(d.recording);
      assert.equal(rec.steps.length, 4);
      assert.equal(rec.steps.at(-1).hash, d.hash);
    }
    // on_step got the same rows, in order, each once.
    const rows = await page.evaluate(() => window.rows);
    assert.deepEqual(rows.map((r) => r.row_id), owah.flatMap((d) => d.steps.map((r) => r.row_id)));
    const survey = data.find((d) => d.trial_type === "survey-likert");
    assert.deepEqual(survey.response, { helpful: 2 });
    // CSV: a column per declared field, the steps as JSON in their cell.
    const csv = await page.evaluate(() => window.jsPsych.data.get().filter({ trial_type: "owah" }).csv());
    const head = csv.split("\r\n")[0].split(",").map((h) => h.replace(/"/g, ""));
    assert.deepEqual(FIELDS.filter((f) => !head.includes(f)), [], `CSV header: ${head.join(", ")}`);
    // After the trials: no worker left, no menu left in <body>.
    await page.waitForFunction(() => document.querySelectorAll(".nopa-owah-menu-host").length === 0, null, { timeout: WAIT });
    await noWorkers(page);
  } finally {
    await close();
  }
});

test("simulate: data-only and visual play the same episode to success with the same fields", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    const runs = {};
    for (const mode of ["data-only", "visual"]) {
      runs[mode] = await page.evaluate(async (mode) => {
        document.body.replaceChildren();
        const jsPsych = initJsPsych();
        await jsPsych.simulate([{ type: window.jsPsychOwah, episode: { test: 0 }, helper: "hp_gt", show_belief: true }], mode);
        const d = jsPsych.data.get().values()[0];
        return { keys: Object.keys(d).sort(), ...d, steps: d.steps.length, lastRow: d.steps.at(-1) };
      }, mode);
    }
    const [a, b] = [runs["data-only"], runs.visual];
    assert.deepEqual(a.keys, b.keys, "the same data fields in both modes");
    assert.deepEqual(FIELDS.filter((f) => !a.keys.includes(f)), []);
    assert.equal(a.success, true, "the built-in planner reaches the goal");
    assert.equal(a.episode, "test:0");
    assert.equal(a.steps, a.length);
    // The planner's moves through the real menus give the same trajectory as without a screen.
    assert.equal(b.hash, a.hash);
    assert.equal(b.length, a.length);
    assert.equal(a.lastRow.hash, a.hash);
    // The episode as a file (here the one the recording carries) plays the same trajectory.
    const file = await page.evaluate(async (recording) => {
      document.body.replaceChildren();
      const jsPsych = initJsPsych();
      const episode_json = JSON.parse(recording).episode_json;
      await jsPsych.simulate([{ type: window.jsPsychOwah, episode_json, helper: "hp_gt" }], "data-only");
      return jsPsych.data.get().values()[0];
    }, a.recording);
    assert.match(file.episode, /^file:[0-9a-f]{16}$/);
    assert.equal(file.hash, a.hash, "the file's episode is the test episode it was exported from");
    assert.equal(file.length, a.length);
    await noWorkers(page);
  } finally {
    await close();
  }
});

test("a bad parameter fails the trial with a message naming it", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    const cases = [
      [{ apartment: 3, task: "cook", seed: 1 }, /parameter 'task': unknown task 'cook'/],
      [{ apartment: 3, task: "setup_table", seed: 1, helper: "nopa2" }, /parameter 'helper': unknown helper 'nopa2'/],
      [{ apartment: 3, task: "setup_table", seed: 1, helper_options: { k: 0 } }, /parameter 'helper_options': /],
      [{ apartment: 3, task: "setup_table" }, /parameter 'seed': missing/],
      [{ episode: { test: 100 } }, /parameter 'episode.test': no test episode 100/],
      [{ apartment: 3, task: "setup_table", seed: 1, max_steps: 0 }, /parameter 'max_steps': must be 1–250/],
      [{ apartment: 3, task: "setup_table", seed: 1, helper_option: { k: 5 } }, /parameter 'helper_option': unknown parameter/],
      [{ apartment: 3, task: "setup_table", seed: 1, on_step: "save" }, /parameter 'on_step': is not a function/],
      [{ apartment: 3, task: "setup_table", seed: 1, show_belief: "yes" }, /parameter 'show_belief': "yes" is not true or false/],
      [{ apartment: 3, task: "setup_table", seed: 1, participant: "a b" }, /parameter 'participant': /],
      [{ episode_json: '{"task": "setup_table"}' }, /parameter 'episode_json': not a valid episode: missing field/],
      [{ episode_json: "{}", seed: 1 }, /parameter 'episode_json': give either episode_json or apartment \+ task \+ seed/],
      [{ episode_json: { task: "setup_table" } }, /parameter 'episode_json': give the episode file's text, not a parsed object/],
    ];
    for (const [params, re] of cases) {
      const r = await page.evaluate(async (params) => {
        document.body.replaceChildren();
        const jsPsych = initJsPsych();
        try {
          await jsPsych.run([{ type: window.jsPsychOwah, ...params }]);
          return { ok: true };
        } catch (e) {
          return { ok: false, error: e.message, shown: document.querySelector(".nopa-owah-error")?.textContent ?? "" };
        }
      }, params);
      assert.equal(r.ok, false, `${JSON.stringify(params)} should fail`);
      assert.match(r.error, re);
      assert.match(r.shown, re, "and the message is on screen");
    }
    await noWorkers(page, "a failed trial stops its worker too");
  } finally {
    await close();
  }
});

test("on_step is awaited before the next input, and a failed save is retried, never lost or doubled", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    await page.evaluate(() => {
      window.stored = [];
      window.failNext = 1;
      window.releases = [];
      const jsPsych = initJsPsych();
      window.jsPsych = jsPsych;
      window.finished = jsPsych.run([
        {
          type: window.jsPsychOwah,
          apartment: 3,
          task: "setup_table",
          seed: 1,
          helper: "none",
          max_steps: 3,
          // A slow store that the test releases; its first attempt fails.
          on_step: (row) =>
            new Promise((res, rej) => {
              window.releases.push(() => {
                if (window.failNext-- > 0) return rej(new Error("network down"));
                window.stored.push(row.row_id);
                res();
              });
            }),
        },
      ]).then(() => "done");
    });
    await accepting(page);
    // Working alone (helper "none"): no partner on the plan, in the legend or the agents card.
    assert.equal(await page.isVisible(".nopa-owah #plan .agent-main"), true);
    assert.equal(await page.isVisible(".nopa-owah #plan .agent-helper"), false);
    assert.equal(await page.isVisible(".nopa-owah [data-part=partner-name]"), false);
    assert.equal(await page.isVisible(".nopa-owah [data-part=legend-partner]"), false);
    // A move to another room: a walk of several steps; the first step waits for its store.
    const rooms = await page.$$(".nopa-owah #plan [data-kind=room].ent");
    await rooms[1].click();
    await page.waitForSelector("#menu:not([hidden]) .menu-item", { timeout: WAIT });
    await page.click("#menu .menu-item");
    await page.waitForFunction(() => window.releases.length === 1, null, { timeout: WAIT });
    assert.equal(await page.getAttribute(".nopa-owah", "data-accepting"), "false");
    assert.equal(await page.getAttribute(".nopa-owah", "data-step"), "1");
    // The store fails: the trial says so and offers to try again; nothing goes on meanwhile.
    // Input is not taken while the row is being stored: a click opens no menu.
    await (await page.$$(".nopa-owah #plan [data-kind=room].ent"))[0].click();
    assert.equal(await page.isVisible("#menu"), false, "no menu while a row is being stored");
    await page.evaluate(() => window.releases.shift()());
    await page.waitForSelector(".nopa-owah .status button", { timeout: WAIT });
    assert.match(await page.textContent(".nopa-owah .status"), /Could not save step 1: network down/);
    assert.equal(await page.getAttribute(".nopa-owah", "data-step"), "1");
    await page.click(".nopa-owah .status button");
    // Each later store succeeds as the test releases it.
    for (let i = 0; i < 3; i++) {
      await page.waitForFunction(() => window.releases.length === 1 || document.querySelector(".nopa-owah")?.dataset.accepting === "true", null, { timeout: WAIT });
      if ((await page.evaluate(() => window.releases.length)) === 0) {
        // The walk ended before the step limit: another move.
        await (await page.$$(".nopa-owah #plan [data-kind=room].ent"))[2].click();
        await page.waitForSelector("#menu:not([hidden]) .menu-item", { timeout: WAIT });
        await page.click("#menu .menu-item");
        await page.waitForFunction(() => window.releases.length === 1, null, { timeout: WAIT });
      }
      await page.evaluate(() => window.releases.shift()());
    }
    await page.waitForFunction(() => window.stored.length === 3, null, { timeout: WAIT });
    assert.equal(await page.evaluate(() => window.finished), "done");
    const d = await page.evaluate(() => window.jsPsych.data.get().values()[0]);
    assert.deepEqual(await page.evaluate(() => window.stored), d.steps.map((r) => r.row_id), "each step stored once, in order");
  } finally {
    await close();
  }
});

test("the example study runs to its data download, helpers counterbalanced, every step kept as it was played", { timeout: 8 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/examples/jspsych/?n=1&participant=p7&simulate=visual" });
  try {
    await page.waitForSelector("#download", { timeout: 6 * 60_000 });
    const data = await page.evaluate(() => JSON.parse(JSON.stringify(window.jsPsychExample.data.get().values())));
    const owah = data.filter((d) => d.trial_type === "owah");
    // Row 1 of the 3 × 3 Latin square: HP_GPN, alone, NOPA on test episodes 0, 1, 2.
    assert.deepEqual(owah.map((d) => [d.episode, d.condition, d.helper]), [
      ["test:0", "hp_gpn", "hp_gpn"],
      ["test:1", "alone", "none"],
      ["test:2", "nopa", "nopa"],
    ]);
    for (const d of owah) assert.equal(d.success, true, `${d.episode}: the simulated participant finishes`);
    assert.equal(data.filter((d) => d.trial_type === "survey-likert").length, 3, "a question after each episode");
    // Every step row was stored as it was played, once, in order.
    const kept = await page.evaluate(() => JSON.parse(localStorage.getItem("owah-example-steps")));
    assert.deepEqual(kept.map((r) => r.row_id), owah.flatMap((d) => d.steps.map((r) => r.row_id)));
    assert.ok(kept.every((r) => r.participant === "p7" && r.study === "owah-example"));
    // The download: one CSV row per trial of the timeline.
    const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#download")]);
    const csv = await (await import("node:fs/promises")).readFile(await dl.path(), "utf8");
    const lines = csv.trim().split(/\r?\n/);
    assert.equal(lines.length - 1, data.length);
    assert.equal(lines.filter((l) => l.includes('"owah"')).length, 3);
  } finally {
    await close();
  }
});

test("a trial jsPsych ends itself stops at once: no more steps, rows, worker or listeners", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    const out = await page.evaluate(async () => {
      const rows = [];
      const jsPsych = initJsPsych();
      await jsPsych.simulate(
        [
          {
            type: window.jsPsychOwah,
            apartment: 3,
            task: "setup_table",
            seed: 1,
            helper: "nopa",
            on_step: (r) => {
              rows.push(r.step);
              if (rows.length === 2) jsPsych.abortExperiment("Stopped by the test.");
            },
          },
        ],
        "visual",
      );
      return { rows, shown: document.body.textContent, data: jsPsych.data.get().values() };
    });
    assert.match(out.shown, /Stopped by the test\./);
    await noWorkers(page, "the ended trial stopped its worker");
    const later = await page.evaluate(() => document.querySelectorAll(".nopa-owah-menu-host, .nopa-owah").length);
    assert.equal(later, 0, "nothing of the trial is left on the page");
    assert.deepEqual(out.rows, [1, 2], "no row after the end");
    assert.ok(out.data.every((d) => !("hash" in d)), "the ended trial finished with jsPsych's data only, never ours on top");
  } finally {
    await close();
  }
});

test("a trial that cannot go on mid-way is finished with its steps so far and the reason, and the timeline goes on", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    const d = await page.evaluate(async () => {
      const jsPsych = initJsPsych();
      const failing = (r) => {
        if (r.step === 3) throw new Error("disk full");
      };
      await jsPsych.simulate([{ type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed: 1, helper: "hp_gt", on_step: failing }, { type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed: 2, helper: "none", max_steps: 2 }], "data-only");
      return jsPsych.data.get().values();
    });
    assert.equal(d.length, 2, "the second trial ran");
    assert.match(d[0].error, /on_step failed at step 3: disk full/);
    assert.equal(d[0].success, false);
    assert.deepEqual(d[0].steps.map((r) => r.step), [1, 2, 3]);
    assert.equal(d[0].length, 3);
    assert.equal(d[1].error, null);
    assert.equal(d[1].length, 2);
    // The reason also goes to the console, for the researcher piloting the study.
    assertClean(page, { allowConsoleErrors: [/on_step failed at step 3: disk full/] });
  } finally {
    await close({ check: false });
  }
});
