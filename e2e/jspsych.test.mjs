// The jsPsych plugin (npm/jspsych.js) with the real jsPsych 8 and its official plugins,
// in headless Chromium: a timeline played as a participant plays it (clicks on the plan
// and menus, a Likert answer), the data jsPsych collects, simulation in both modes, bad
// parameters, on_step awaited before the next input, and what is left after a trial.
//
//   node --test e2e/jspsych.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { assertClean, openDemo, WAIT } from "./harness.mjs";
import { accepting, HOST, move, noWorkers, openPage, playToEnd } from "./jspsych-page.mjs";

/** The fields `info.data` declares. */
const FIELDS = ["episode", "condition", "helper", "length", "success", "max_steps", "hash", "recording", "steps", "unsaved_steps", "error"];

test("a timeline of instructions, two O-WAH trials and a Likert survey runs to the end as a participant plays it", { timeout: 5 * 60_000 }, async () => {
  const { page, close, wasmRequests } = await openPage();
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
      // The page load's session (random, 16 letters and digits) is in every row's id.
      assert.match(d.steps[0].session, /^[0-9A-Za-z]{16}$/);
      assert.equal(d.steps[0].row_id, `s1/p1/${d.steps[0].session}/${d.trial_index}/1`);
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
    // After the trials: nothing of them left on the page; the page's one worker stays for
    // any later trial.
    assert.equal(await page.evaluate(() => document.querySelectorAll(".nopa-owah-host").length), 0);
    assert.equal(page.workers().length, 1, "one worker, the page's");
    assert.equal(await page.evaluate(() => window.workersStarted), 1, "both trials had the same worker");
    assert.equal(wasmRequests.length, 1, `the wasm fetched once: ${wasmRequests.join(", ")}`);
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
    assert.deepEqual(a.unsaved_steps, []);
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
    assert.equal(page.workers().length, 1, "the three trials had the page's one worker");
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
      // In the helper seat the participant is the helper: no helper policy beside them, no belief to show.
      [{ apartment: 3, task: "setup_table", seed: 1, role: "helper", main: "planner", helper: "nopa" }, /parameter 'helper': /],
      [{ apartment: 3, task: "setup_table", seed: 1, role: "helper", main: "planner", show_belief: true }, /parameter 'show_belief': not in the helper seat/],
      [{ apartment: 3, task: "setup_table", seed: 1, role: "helper" }, /parameter 'main': missing/],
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
          const stage = document.querySelector(".nopa-owah-host")?.shadowRoot;
          return { ok: false, error: e.message, shown: stage?.querySelector(".nopa-owah-error")?.textContent ?? "" };
        }
      }, params);
      assert.equal(r.ok, false, `${JSON.stringify(params)} should fail`);
      assert.match(r.error, re);
      assert.match(r.shown, re, "and the message is on screen");
    }
    // A bad parameter is no fault of the worker: the page keeps its one.
    assert.ok(page.workers().length <= 1, `${page.workers().length} workers`);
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
    const host = await page.$(HOST);
    // Working alone (helper "none"): no partner on the plan, in the legend or the agents card.
    assert.equal(await page.isVisible(`${HOST} #plan .agent-main`), true);
    assert.equal(await page.isVisible(`${HOST} #plan .agent-helper`), false);
    assert.equal(await page.isVisible(`${HOST} [data-part=partner-name]`), false);
    assert.equal(await page.isVisible(`${HOST} [data-part=legend-partner]`), false);
    await recordStatus(page);
    // A move to another room: a walk of several steps; the first step waits for its store.
    await move(page, host, 1);
    await page.waitForFunction(() => window.releases.length === 1, null, { timeout: WAIT });
    assert.equal(await page.getAttribute(HOST, "data-accepting"), "false");
    assert.equal(await page.getAttribute(HOST, "data-step"), "1");
    // Input is not taken while the row is being stored: a click opens no menu.
    await (await host.$$("#plan [data-kind=room].ent"))[0].click();
    assert.equal(await page.isVisible(`${HOST} #menu`), false, "no menu while a row is being stored");
    // The store fails: the trial says so and tries again by itself a second later.
    await page.evaluate(() => window.releases.shift()());
    await page.waitForFunction(() => window.releases.length === 1, null, { timeout: WAIT });
    assert.ok(
      (await page.evaluate(() => window.statusLog)).some((t) => /^Could not save step 1: network down\. Trying again in 1 s \(attempt 2 of 5\)\. Try again now$/.test(t)),
      "the participant saw the failure and the retry coming",
    );
    assert.equal(await page.getAttribute(HOST, "data-step"), "1");
    // Each later store succeeds as the test releases it.
    for (let i = 0; i < 3; i++) {
      await page.waitForFunction((h) => window.releases.length === 1 || h.dataset.accepting === "true", host, { timeout: WAIT });
      if ((await page.evaluate(() => window.releases.length)) === 0) {
        // The walk ended before the step limit: another move.
        await move(page, host, 2);
        await page.waitForFunction(() => window.releases.length === 1, null, { timeout: WAIT });
      }
      await page.evaluate(() => window.releases.shift()());
    }
    await page.waitForFunction(() => window.stored.length === 3, null, { timeout: WAIT });
    assert.equal(await page.evaluate(() => window.finished), "done");
    const d = await page.evaluate(() => window.jsPsych.data.get().values()[0]);
    assert.deepEqual(await page.evaluate(() => window.stored), d.steps.map((r) => r.row_id), "each step stored once, in order");
    assert.equal(d.error, null);
    assert.deepEqual(d.unsaved_steps, []);
  } finally {
    await close();
  }
});

test("a store that keeps failing is retried with backoff, the participant can try at once, and the trial ends with its row kept", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    await page.evaluate(() => {
      window.calls = [];
      const jsPsych = initJsPsych();
      window.jsPsych = jsPsych;
      const trial = { type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed: 1, helper: "none", max_steps: 3 };
      const down = (row) => {
        window.calls.push({ step: row.step, at: performance.now() });
        return Promise.reject(new Error("server down"));
      };
      window.finished = jsPsych.run([{ ...trial, on_step: down }, { ...trial, seed: 2 }]).then(() => "done", (e) => `failed: ${e.message}`);
    });
    await accepting(page);
    const host = await page.$(HOST);
    await recordStatus(page);
    await move(page, host, 1);
    // The fourth failure is followed by the longest wait (8 s): the participant does not wait.
    await page.waitForFunction(() => window.statusLog.some((t) => /\(attempt 5 of 5\)/.test(t)), null, { timeout: WAIT });
    const shownAt = await page.evaluate(() => window.statusTimes[window.statusLog.findIndex((t) => /\(attempt 5 of 5\)/.test(t))]);
    await page.click(`${HOST} #status button`);
    // The trial ends, and the timeline goes on to the next one.
    const next = await accepting(page);
    assert.equal(next, 0, "the next trial starts");
    const calls = await page.evaluate(() => window.calls);
    assert.deepEqual(calls.map((c) => c.step), [1, 1, 1, 1, 1], "five attempts at the row of step 1, no more");
    assert.ok(calls[4].at - shownAt < 7000, `the last attempt came with the click, ${Math.round(calls[4].at - shownAt)} ms after the wait began, not after the wait`);
    const log = await page.evaluate(() => window.statusLog);
    for (const [n, secs] of [[2, 1], [3, 2], [4, 4], [5, 8]]) {
      assert.ok(log.some((t) => t.includes(`Could not save step 1: server down. Trying again in ${secs} s (attempt ${n} of 5).`)), `attempt ${n} announced`);
    }
    assert.ok(log.some((t) => t.startsWith("Saving step 1 again")), "each retry is shown");
    assert.ok(log.some((t) => /^The trial cannot go on: .*on_step failed at step 1 after 5 attempts: server down/.test(t)), "and the end, with why");
    const d = await page.evaluate(() => window.jsPsych.data.get().values()[0]);
    assert.match(d.error, /^jsPsychOwah: on_step failed at step 1 after 5 attempts: server down$/);
    assert.deepEqual(d.steps.map((r) => r.step), [1], "the row on_step never took is in the data");
    assert.deepEqual(d.unsaved_steps, [1]);
    assert.equal(JSON.parse(d.recording).steps.length, 1, "and so is the recording");
    assert.equal(d.length, 1);
    assertClean(page, { allowConsoleErrors: [/on_step failed at step 1 after 5 attempts: server down/] });
  } finally {
    await close({ check: false });
  }
});

/** Keeps every text the trial's status line shows (`window.statusLog`, and when: `statusTimes`), as a person reads them. */
async function recordStatus(page) {
  await page.evaluate((sel) => {
    window.statusLog = [];
    window.statusTimes = [];
    const status = document.querySelector(sel).shadowRoot.querySelector("#status");
    new MutationObserver(() => {
      window.statusLog.push(status.textContent);
      window.statusTimes.push(performance.now());
    }).observe(status, { childList: true, characterData: true, subtree: true });
  }, HOST);
}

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
    const later = await page.evaluate(() => document.querySelectorAll(".nopa-owah-host").length);
    assert.equal(later, 0, "nothing of the trial is left on the page");
    assert.deepEqual(out.rows, [1, 2], "no row after the end");
    assert.ok(out.data.every((d) => !("hash" in d)), "the ended trial finished with jsPsych's data only, never ours on top");
  } finally {
    await close();
  }
});

test("in simulation too, a failing store is retried with backoff: a row taken late is kept once, one never taken ends the trial with its steps, and the timeline goes on", { timeout: 5 * 60_000 }, async () => {
  const { page, close } = await openPage();
  try {
    for (const mode of ["data-only", "visual"]) {
      const out = await page.evaluate(async (mode) => {
        document.body.replaceChildren();
        const jsPsych = initJsPsych();
        const stored = [];
        let failures = 0;
        // Step 2's row is refused twice, then taken.
        const flaky = (r) => {
          if (r.step === 2 && failures++ < 2) return Promise.reject(new Error("busy"));
          stored.push(r.row_id);
        };
        const calls = [];
        const failing = (r) => {
          calls.push(r.step);
          if (r.step === 3) throw new Error("disk full");
        };
        const ep = { type: window.jsPsychOwah, apartment: 3, task: "setup_table", seed: 1, helper: "hp_gt", max_steps: 6 };
        await jsPsych.simulate([{ ...ep, on_step: flaky }, { ...ep, on_step: failing }, { ...ep, seed: 2, helper: "none", max_steps: 2 }], mode);
        return { d: jsPsych.data.get().values(), stored, calls };
      }, mode);
      const { d, stored, calls } = out;
      assert.equal(d.length, 3, `${mode}: the third trial ran`);
      assert.equal(d[0].error, null, `${mode}: a row taken at the third attempt is no error`);
      assert.deepEqual(d[0].unsaved_steps, []);
      assert.deepEqual(stored, d[0].steps.map((r) => r.row_id), `${mode}: each row stored once, in order`);
      assert.match(d[1].error, /^jsPsychOwah: on_step failed at step 3 after 5 attempts: disk full$/, mode);
      assert.deepEqual(calls, [1, 2, 3, 3, 3, 3, 3], `${mode}: step 3's row offered five times, nothing after it`);
      assert.equal(d[1].success, false);
      assert.deepEqual(d[1].steps.map((r) => r.step), [1, 2, 3], `${mode}: every row played is in the data`);
      assert.deepEqual(d[1].unsaved_steps, [3]);
      assert.equal(d[1].length, 3);
      assert.equal(JSON.parse(d[1].recording).steps.length, 3, `${mode}: the recording is kept too`);
      assert.equal(d[1].hash, d[1].steps.at(-1).hash);
      assert.equal(d[2].error, null);
      assert.equal(d[2].length, 2);
    }
    // The reason also goes to the console, for the researcher piloting the study.
    assertClean(page, { allowConsoleErrors: [/on_step failed at step 3 after 5 attempts: disk full/] });
  } finally {
    await close({ check: false });
  }
});
