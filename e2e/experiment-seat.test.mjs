// The study page (/experiment/) with the helper-role protocol (examples/protocols/helper-seat.json),
// acted as a participant would, in the built page (dist/): consent → instructions → the
// practice and two trials in the helper seat beside a main agent that knows the goal, each
// followed by its questions → debrief → the downloaded rows → `owah analyze`. The person
// mostly waits (the Wait button, or W) and now and then clicks an object and takes an action
// from its menu; in the middle of the first test trial the page is reloaded, and the trial goes
// on at the same step with the same hash, no row lost or doubled. At every step the page's
// markup is kept, and checked against the goal's words once the recordings tell them: the
// participant's page never holds the goal (its text, its parts, its task), nor a checklist.
// Needs a build (npm run build), target/debug/owah and /usr/bin/chromium.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { assertClean, launch, lcg, newPage, serveDist, visible, WAIT } from "./harness.mjs";

const URL_PATH = "/experiment/?protocol=helper-seat&PROLIFIC_PID=seat01&n=0";
const OWAH = new URL("../target/debug/owah", import.meta.url).pathname;

/** What a page that shows nothing of the goal must not have: a checklist item, a filled task card. */
async function goalParts(page) {
  return page.evaluate(() => {
    const found = [];
    if (document.querySelector("[data-need], [data-have], [data-part=goal] li")) found.push("a goal checklist item");
    if ((document.querySelector("[data-part=goal-text]")?.textContent ?? "").trim()) found.push("the goal text");
    if ((document.querySelector("[data-part=task-title]")?.textContent ?? "").trim()) found.push("the task title");
    const card = document.querySelector("[data-part=task-card]");
    if (card && !card.hidden) found.push("the task card");
    return found;
  });
}

/** The goal of an episode as `owah episode-sample` gives it (the test's, never the page's). */
function goalOf(apartment, task, seed) {
  return JSON.parse(execFileSync(OWAH, ["episode-sample", "--apartment", String(apartment), "--task", task, "--seed", String(seed)], { encoding: "utf8", maxBuffer: 64 << 20 })).goal;
}

/**
 * Saves a guess through the guess box as a person does: the selects of its first row (class
 * first, as the counts offered depend on it), then Save guess. Resolves once the page takes
 * input again, with the progress record IndexedDB holds then.
 */
async function saveGuess(page, { obj, rel, container, count }) {
  const card = "[data-part=guess-card]";
  const before = await page.$$eval(`${card} .guess-saved li`, (l) => l.length);
  const sel = (f) => `${card} .guess-row[data-row="0"] select[data-field=${f}]`;
  if (obj !== undefined) await page.selectOption(sel("obj"), obj);
  if (container !== undefined) await page.selectOption(sel("container"), String(container));
  if (rel !== undefined) await page.selectOption(sel("rel"), rel);
  if (count !== undefined) await page.selectOption(sel("count"), String(count));
  const chosen = { obj: await page.inputValue(sel("obj")), rel: await page.inputValue(sel("rel")), container: Number(await page.inputValue(sel("container"))), count: Number(await page.inputValue(sel("count"))) };
  await page.click(`${card} button[data-act=save]`);
  await page.waitForFunction(([c, n]) => document.querySelectorAll(`${c} .guess-saved li`).length > n, [card, before], { timeout: WAIT });
  await page.waitForFunction(() => window.nopaStudy.accepting === true, null, { timeout: WAIT });
  const progress = await page.evaluate(
    () =>
      new Promise((resolve, reject) => {
        const open = indexedDB.open("nopa-study");
        open.onerror = () => reject(open.error);
        open.onsuccess = () => {
          const q = open.result.transaction("progress").objectStore("progress").getAll();
          q.onsuccess = () => resolve(q.result[0]);
        };
      }),
  );
  return { progress, chosen };
}

/** The F1 of a one-predicate guess against `truth`, worked by hand: precision m/count, recall m/T, m the overlap. */
function handF1(g, truth) {
  const T = truth.preds.reduce((n, p) => n + p.count, 0);
  const p = truth.preds.find((x) => x.rel === g.rel && x.obj === g.obj && x.container === g.container);
  const m = p ? Math.min(p.count, g.count) : 0;
  if (m === 0) return 0;
  const [P, R] = [m / g.count, m / T];
  return (2 * P * R) / (P + R);
}

/** Waits until the trial takes input again, or its questions come. */
async function replied(page) {
  await page.waitForFunction(() => window.nopaStudy?.accepting === true || window.nopaStudy?.stage === "questions", null, { timeout: WAIT, polling: 50 });
}

/**
 * Plays the trial on screen until its questions come, keeping the page's markup at every
 * step (`seen`, by trial index). `reloadAt`: reload once the step reaches it (returns what
 * was seen just before and just after).
 */
async function playTrial(page, rnd, seen, { reloadAt = null, guess = null } = {}) {
  let reload = null;
  await replied(page);
  // A guess at the first turn (the world waits for it: it is stored before the next input).
  if (guess) {
    const step = await page.evaluate(() => window.nopaStudy.step);
    const { progress, chosen } = await saveGuess(page, guess);
    assert.deepEqual(progress.guesses.map((g) => [g.step, g.goal]), [[step, { preds: [chosen] }]], "the guess is in IndexedDB before the next input");
    guess.saved = { step, ...chosen };
    assert.equal(await page.evaluate(() => window.nopaStudy.step), step, "the world waited for the guess");
  }
  for (let i = 0; i < 600 && (await page.evaluate(() => window.nopaStudy.stage)) === "trial"; i++) {
    const at = await page.evaluate(() => ({ trial: window.nopaStudy.trial, step: window.nopaStudy.step, hash: window.nopaStudy.hash, html: document.documentElement.outerHTML }));
    (seen[at.trial] ??= []).push(at.html);
    assert.deepEqual(await goalParts(page), [], `nothing of the goal at trial ${at.trial}, step ${at.step}`);
    // Who is who on the plan: you are Y (the helper), your partner P (the main agent).
    assert.equal(await page.textContent("#plan .agent-you .agent-letter"), "Y");
    assert.equal(await page.textContent("#plan .agent-main .agent-letter"), "P");
    if (reloadAt !== null && !reload && at.step >= reloadAt) {
      const played = await page.evaluate(() => window.nopaStudy.played.length);
      await page.reload();
      await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
      const back = await page.evaluate(() => ({ trial: window.nopaStudy.trial, step: window.nopaStudy.step, hash: window.nopaStudy.hash, resumed: window.nopaStudy.resumed }));
      const guesses = await page.$$eval("[data-part=guess-card] .guess-saved li", (l) => l.map((x) => x.textContent));
      reload = { before: at, after: back, played, guesses };
      continue;
    }
    const step = at.step;
    if (rnd() < 0.2) {
      // A click on an object, and the menu's first action (or Cancel when it has none).
      const objs = await page.$$("#plan [data-kind=object]");
      const o = objs[Math.floor(rnd() * objs.length)];
      // A small icon may lie under a label: then, as a person would, from the keyboard.
      if (!(await o.click({ timeout: 2_000 }).then(() => true, () => false))) {
        await o.focus();
        await page.keyboard.press("Enter");
      }
      await page.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
      const item = page.locator("#menu button.menu-item:not(.cancel)");
      if ((await item.count()) > 0) {
        await item.first().click();
        await replied(page);
        continue;
      }
      await page.locator("#menu button.menu-item.cancel").click();
    }
    if (rnd() < 0.5) await page.keyboard.press("w");
    else await page.click("[data-part=wait]");
    await page.waitForFunction((s) => window.nopaStudy.step > s || window.nopaStudy.stage === "questions", step, { timeout: WAIT, polling: 50 });
    await replied(page);
  }
  await visible(page, "s-questions");
  return reload;
}

async function answer(page, rating) {
  for (const name of await page.$$eval("#q-form .likert input", (is) => [...new Set(is.map((i) => i.name))])) {
    await page.check(`#q-form input[name="${name}"][value="${rating}"]`);
  }
  await page.click("#q-next");
}

test("a participant plays a helper-seat study to owah analyze; a reload mid-trial loses nothing; the page never holds the goal", { timeout: 1_500_000 }, async (t) => {
  assert.ok(existsSync(OWAH), "target/debug/owah is missing: run cargo build --bin owah first");
  const server = await serveDist();
  const context = await launch();
  const page = await newPage(context);
  t.after(async () => {
    await context.close();
    await server.close();
  });
  await page.goto(new URL(URL_PATH, server.url).href);
  const rnd = lcg(5);
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await visible(page, "s-instructions");
  await page.click("#instr-next");
  const seen = {};
  let reload = null;
  const practiceGoal = goalOf(0, "setup_table", 1);
  assert.ok(practiceGoal.preds.length >= 2, JSON.stringify(practiceGoal));
  const guessed = {};
  for (let k = 0; k < 3; k++) {
    await visible(page, "s-trial-intro");
    if (k > 0) assert.match(await page.textContent("#intro-text"), /you help your partner, who knows the task; you are not told it/);
    await page.click("#intro-start");
    await visible(page, "s-trial");
    // The partner card is there, the task card is not.
    await page.waitForFunction(() => !document.querySelector("[data-part=partner-card]").hidden, null, { timeout: WAIT });
    // The practice (a0/setup_table/1, whose goal the test reads from owah) gets a guess of one
    // true predicate; the first test trial the box's first choices, then the reload.
    const guess = k === 0 ? { ...practiceGoal.preds[1] } : k === 1 ? {} : null;
    const r = await playTrial(page, rnd, seen, { reloadAt: k === 1 ? 8 : null, guess });
    if (guess) guessed[k] = guess.saved;
    reload ??= r;
    // The partner question follows a helper-role test trial (the main agent counts as a partner).
    if (k > 0) assert.match(await page.textContent("#q-form"), /How well did you understand what your partner was doing/);
    await answer(page, 3 + k);
  }
  await visible(page, "s-debrief");
  await page.waitForFunction(() => /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });

  // The reload: the same trial at the same step and hash, every stored step replayed.
  assert.ok(reload, "the page was reloaded in the first test trial");
  assert.deepEqual(
    { trial: reload.after.trial, step: reload.after.step, hash: reload.after.hash },
    { trial: reload.before.trial, step: reload.before.step, hash: reload.before.hash },
    "the resumed trial is where it was",
  );
  assert.equal(reload.after.resumed, reload.before.step, "every stored step of the trial was replayed");
  assert.equal(reload.guesses.length, 1, `the guess saved before the reload is shown after it (${reload.guesses})`);

  const [dl] = await Promise.all([page.waitForEvent("download", { timeout: WAIT }), page.click("#dl-json")]);
  const rows = JSON.parse(await readFile(await dl.path(), "utf8"));
  const steps = rows.filter((r) => r.trial_type === "nopa-step");
  const trials = rows.filter((r) => r.trial_type === "nopa-trial");
  assert.equal(trials.length, 3);
  assert.equal(new Set(rows.map((r) => r.row_id)).size, rows.length, "a row_id twice");
  for (const tr of trials) {
    const mine = steps.filter((s) => s.trial_index === tr.trial_index);
    // Each step once, in order, to the trial's end; the person's actions in the helper column.
    assert.deepEqual(mine.map((s) => s.step), Array.from({ length: tr.length }, (_, i) => i + 1), `trial ${tr.trial_index}'s steps`);
    assert.equal(mine.at(-1).hash, tr.hash);
    assert.ok(mine.every((s) => s.role === "helper" && s.helper === "none"), "step rows of the helper seat");
    // The helper waits in the 2-step warm-up, as every helper does.
    assert.deepEqual(mine.slice(0, 2).map((s) => s.helper_action.type), ["noop", "noop"]);
    assert.ok(mine.some((s) => s.helper_action.type !== "noop"), `trial ${tr.trial_index}: the person did something besides waiting`);
    assert.equal(tr.role, "helper");
    assert.equal(tr.rollout_seed, 0);
    assert.ok(["planner", "boltzmann:10"].includes(tr.main), tr.main);
    if (!tr.practice) assert.equal(typeof tr.answers.understood, "number");
  }
  assert.deepEqual(trials.map((tr) => tr.main).sort(), ["boltzmann:10", "planner", "planner"], "the practice and one trial with the planner, one with the noisy main");
  // The rows played after the reload say so; none before it.
  const resumedRows = steps.filter((s) => s.resumed);
  assert.equal(resumedRows.length, 1);
  assert.deepEqual([resumedRows[0].trial_index, resumedRows[0].step], [reload.before.trial, reload.before.step + 1]);

  // The goal of each trial, only now: its recording replayed in the main agent's seat (the
  // test's, not the participant's page). None of its words was ever in the page.
  for (const tr of trials) {
    const goal = await page.evaluate(async (rec) => {
      const v = (await window.nopaClient.main.fromRecording(rec)).lastView;
      return { hash: v.hash, words: [v.goal_text, v.task_title, ...v.goal.map((g) => g.text)] };
    }, tr.recording);
    assert.equal(goal.hash, tr.hash, "the recording replays to the trial's hash");
    // The guesses, scored once the trial was over: F1 worked by hand from the revealed goal
    // (the practice's: one true predicate of count c out of T, 2c/(T + c)).
    const g = guessed[tr.trial_index];
    if (g) {
      const truth = JSON.parse(JSON.parse(tr.recording).episode_json).goal;
      assert.equal(tr.guesses.length, 1);
      assert.equal(tr.guesses[0].step, g.step);
      assert.deepEqual(tr.guesses[0].goal, { preds: [{ rel: g.rel, obj: g.obj, container: g.container, count: g.count }] });
      const want = handF1(g, truth);
      if (tr.trial_index === 0) {
        const T = truth.preds.reduce((n, p) => n + p.count, 0);
        assert.equal(want, (2 * g.count) / (T + g.count));
        assert.ok(want > 0);
      }
      assert.ok(Math.abs(tr.guesses[0].f1 - want) < 1e-12, `trial ${tr.trial_index}: F1 ${tr.guesses[0].f1}, by hand ${want}`);
      t.diagnostic(`trial ${tr.trial_index}: guess at step ${g.step} (${g.count} ${g.obj} ${g.rel} ${g.container}): F1 ${tr.guesses[0].f1.toFixed(3)}`);
    } else assert.deepEqual(tr.guesses, []);
    assert.ok(goal.words.length >= 3 && goal.words.every((w) => w.trim().length > 3), JSON.stringify(goal.words));
    const pages = seen[tr.trial_index] ?? [];
    assert.ok(pages.length >= 10, `trial ${tr.trial_index}: ${pages.length} steps seen`);
    for (const [i, html] of pages.entries()) {
      const leaked = goal.words.filter((w) => html.includes(w));
      assert.deepEqual(leaked, [], `trial ${tr.trial_index}, page ${i}: the goal's words were in the page`);
    }
  }
  assertClean(page);

  // owah analyze: the person's help against the main agent alone and NOPA in the same seat.
  const dir = await mkdtemp(path.join(tmpdir(), "nopa-seat-"));
  try {
    await writeFile(path.join(dir, "rows.json"), JSON.stringify(rows));
    const md = execFileSync(OWAH, ["analyze", path.join(dir, "rows.json"), "--out", path.join(dir, "out")], { encoding: "utf8", maxBuffer: 64 << 20 });
    const a = JSON.parse(await readFile(path.join(dir, "out", "analysis.json"), "utf8"));
    t.diagnostic(JSON.stringify(a.helper_seat));
    assert.match(md, /## The participant as the helper/);
    const tests = trials.filter((x) => !x.practice);
    for (const tr of tests) {
      const c = a.helper_seat[tr.condition];
      assert.ok(c, `${tr.condition} in the analysis`);
      assert.equal(c.main, tr.main);
      // L_alone and L_NOPA are `owah run`'s lengths of that main agent alone and with NOPA.
      const n = Number(/^test:(\d+)$/.exec(tr.episode)[1]);
      const run = (helper) => JSON.parse(execFileSync(OWAH, ["run", "--json", "--episode", String(n), "--helper", helper, "--main", tr.main, "--seed", "0"], { encoding: "utf8", maxBuffer: 64 << 20 }));
      const [alone, nopa] = [run("none"), run("nopa")].map((r) => (r.trajectory.success ? r.trajectory.length : tr.max_steps));
      assert.equal(c.alone_length[tr.episode], alone, `${tr.episode}: alone`);
      assert.equal(c.nopa_length[tr.episode], nopa, `${tr.episode}: with NOPA`);
      // person − NOPA = (L_alone / L_person − 1) − (L_alone / L_NOPA − 1), worked from the row.
      const person = tr.success ? tr.length : tr.max_steps;
      const want = alone / person - alone / nopa;
      assert.ok(Math.abs(c.minus_nopa_per_episode[tr.episode] - want) < 1e-9, `${tr.episode}: ${c.minus_nopa_per_episode[tr.episode]} vs ${want}`);
      assert.ok(Math.abs(c.minus_nopa.mean - want) < 1e-9);
      t.diagnostic(`${tr.condition} (${tr.main}) on ${tr.episode}: person ${person}, alone ${alone}, NOPA ${nopa}: person − NOPA ${want.toFixed(3)}`);
      // The guesses' F1 by step: here one trial's one guess.
      for (const g of tr.guesses) assert.equal(c.guess_f1[g.step].mean, g.f1, `${tr.condition}: F1 at step ${g.step}`);
    }
    assert.match(md, /\| person − NOPA \|/);
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});
