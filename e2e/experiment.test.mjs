// The study page (/experiment/) acted as a participant would, in the built page (dist/):
// consent → instructions → practice → 4 trials with questions → debrief, then the
// downloaded rows are checked against what was played (count, steps, hashes, condition
// keys from the hand-worked Latin square, recordings that replay) and the participant's
// screen never names the helper. Then: a tab closed mid-trial reopens at the same step
// with the same hash and no row lost or doubled; a flaky POST endpoint (refusals, dropped
// connections) gets every row exactly once; declining consent stores nothing; a refused
// participant id is an error on screen; the researcher page lists, exports and clears.
// Needs a build (npm run build) and /usr/bin/chromium.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { createServer } from "node:http";
import { assertClean, launch, lcg, newPage, prolificIds, serveDist, studyActOnce, visible, WAIT } from "./harness.mjs";
import { withConnectSrc } from "../scripts/csp.mjs";

const PILOT = "/experiment/?protocol=pilot";

/** Every method key and label a participant must never see. */
const METHOD_WORDS = /\b(nopa|hp_gpn|hp_rg|hp_gt|ours_\w+|af_gpn|empowerment)\b|helper/i;

const actOnce = studyActOnce;

/** Plays the trial on screen until its questions come (the pilot's trials end after 6 steps). */
async function playTrial(page, rnd, { blind = true } = {}) {
  await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
  for (let i = 0; i < 200 && (await page.evaluate(() => window.nopaStudy.stage)) === "trial"; i++) {
    if (blind) {
      const text = await page.evaluate(() => document.body.innerText);
      assert.doesNotMatch(text, METHOD_WORDS, "the participant's screen names the helper");
    }
    await actOnce(page, rnd);
  }
  await visible(page, "s-questions");
}

async function answer(page, rating, note) {
  for (const name of await page.$$eval("#q-form .likert input", (is) => [...new Set(is.map((i) => i.name))])) {
    await page.check(`#q-form input[name="${name}"][value="${rating}"]`);
  }
  if (note) await page.fill("#q-form textarea", note);
  await page.click("#q-next");
}

async function downloadText(page, button) {
  const [dl] = await Promise.all([page.waitForEvent("download", { timeout: WAIT }), page.click(button)]);
  return readFile(await dl.path(), "utf8");
}

async function start(t, pathname, { init, ...options } = {}) {
  const server = await serveDist(options);
  const context = await launch();
  if (init) await context.addInitScript(init);
  const page = await newPage(context);
  t.after(async () => {
    await context.close();
    await server.close();
  });
  await page.goto(new URL(pathname, server.url).href);
  return { server, context, page };
}

test("a participant plays the pilot study; the exported rows are what was played, and the screen stays blind", { timeout: 900_000 }, async (t) => {
  // Main-thread long tasks (> 50 ms) during trials are measured and reported, not asserted.
  const init = () => {
    window.nopaLongTasks = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.nopaLongTasks.push({ ms: Math.round(e.duration), stage: window.nopaStudy?.stage, step: window.nopaStudy?.step });
    }).observe({ type: "longtask", buffered: true });
  };
  const { server, context, page } = await start(t, `${PILOT}&PROLIFIC_PID=tester01&n=1`, { init });
  const rnd = lcg(1);
  await visible(page, "s-consent");
  assert.match(await page.textContent("#consent-text"), /five-minute/);
  await page.click("#consent-yes");
  await visible(page, "s-instructions");
  await page.click("#instr-next");
  const progress = [];
  for (let k = 0; k < 5; k++) {
    await visible(page, "s-trial-intro");
    progress.push(await page.textContent("#progress"));
    assert.doesNotMatch(await page.evaluate(() => document.body.innerText), METHOD_WORDS);
    await page.click("#intro-start");
    await visible(page, "s-trial");
    await playTrial(page, rnd);
    // The partner questions follow only the trials with a partner (the practice and
    // trial 4 are alone for participant 1).
    const asked = await page.textContent("#q-form");
    assert.equal(/How helpful was your partner/.test(asked), k !== 0 && k !== 4, `trial ${k}: ${asked}`);
    await answer(page, 2 + k, k === 2 ? 'it said "hi", then, left' : "");
  }
  assert.deepEqual(progress, ["Practice", "Trial 1 of 4", "Trial 2 of 4", "Trial 3 of 4", "Trial 4 of 4"]);
  await visible(page, "s-debrief");
  await page.waitForFunction(() => /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });

  const rows = JSON.parse(await downloadText(page, "#dl-json"));
  const csv = await downloadText(page, "#dl-csv");
  const played = await page.evaluate(() => window.nopaStudy.played);
  const steps = rows.filter((r) => r.trial_type === "nopa-step");
  const trials = rows.filter((r) => r.trial_type === "nopa-trial");
  // One row per step played, in order, with the page's hashes; one per trial.
  assert.deepEqual(
    steps.map((r) => ({ trial: r.trial_index, step: r.step, hash: r.hash })),
    played,
  );
  assert.equal(new Set(rows.map((r) => r.row_id)).size, rows.length, "a row_id twice");
  // One session for this browser's start, in every row and its key.
  const session = rows[0].session;
  assert.match(session, /^[0-9A-Za-z]{16}$/);
  assert.ok(rows.every((r) => r.session === session && r.row_id.startsWith(`pilot/tester01/${session}/`)));
  assert.ok(rows.every((r) => r.trial_type === "nopa-trial" || (r.resumed === false && r.away_ms === 0)), "nothing was resumed");
  assert.equal(trials.length, 5);
  for (const tr of trials) {
    const mine = steps.filter((s) => s.trial_index === tr.trial_index);
    assert.deepEqual(mine.map((s) => s.step), Array.from({ length: 6 }, (_, i) => i + 1), `trial ${tr.trial_index} steps`);
    assert.equal(tr.length, 6);
    assert.equal(tr.hash, mine.at(-1).hash);
    assert.ok(mine.every((s) => s.participant === "tester01" && s.study === "pilot" && typeof s.rt === "number" && typeof s.time_elapsed === "number"));
  }
  // Participant number 1 of the cyclic Latin square (C = E = 4): conditions (1 + t) mod 4,
  // episodes (1 + c) mod 4 → nopa on test:44, hp_gpn on test:65, hp_rg on test:0, alone on test:22.
  assert.deepEqual(
    trials.map((r) => [r.trial_index, r.practice, r.condition, r.helper, r.episode]),
    [
      [0, true, "alone", "none", "a0/setup_table/1"],
      [1, false, "nopa", "nopa", "test:44"],
      [2, false, "hp_gpn", "hp_gpn", "test:65"],
      [3, false, "hp_rg", "hp_rg", "test:0"],
      [4, false, "alone", "none", "test:22"],
    ],
  );
  assert.deepEqual(trials[2].answers, { helpful: 4, in_the_way: 4, comments: 'it said "hi", then, left' });
  assert.deepEqual(trials[3].answers, { helpful: 5, in_the_way: 5 });
  assert.deepEqual([trials[0].answers, trials[4].answers], [{}, {}], "alone trials: no partner question, no comment written");
  // NOPA's rows carry its (hidden) belief and decision time.
  const nopaSteps = steps.filter((s) => s.condition === "nopa");
  assert.ok(nopaSteps.some((s) => s.belief_top3.length > 0 && s.belief_top3.length <= 3));
  assert.ok(nopaSteps.every((s) => typeof s.helper_ms === "number"));
  // The CSV has the same rows, jsPsych-style columns, and the quoted answer.
  const head = csv.split("\r\n")[0];
  assert.match(head, /^trial_type,row_id,study,participant,session,trial_index,/);
  assert.match(head, /,q_comments,q_helpful,q_in_the_way$/);
  assert.equal(csv.trimEnd().split("\r\n").filter((l) => /^nopa-(step|trial),/.test(l)).length, rows.length);
  assert.ok(csv.includes('"it said ""hi"", then, left"'));
  // Each trial's recording replays in the worker (the demo's importer), to the same hash.
  for (const tr of trials) {
    const hash = await page.evaluate(async (rec) => (await window.nopaClient.main.fromRecording(rec)).lastView.hash, tr.recording);
    assert.equal(hash, tr.hash);
  }
  // The page's exports are what `owah analyze` reads (built by `cargo test`, which npm test runs first).
  const owah = new URL("../target/debug/owah", import.meta.url).pathname;
  assert.ok(existsSync(owah), "target/debug/owah is missing: run cargo test (or cargo build --bin owah) first");
  const dir = await mkdtemp(path.join(tmpdir(), "nopa-export-"));
  try {
    await writeFile(path.join(dir, "p.json"), JSON.stringify(rows));
    await writeFile(path.join(dir, "p.csv"), csv);
    for (const f of ["p.json", "p.csv"]) {
      const md = execFileSync(owah, ["analyze", path.join(dir, f), "--no-planner", "--out", path.join(dir, f + "-out")], { encoding: "utf8" });
      // One participant, 4 test trials (the practice is left out), one per condition.
      assert.match(md, /1 participants, 4 test trials, 4 episodes/);
      assert.match(md, /\| nopa \| NOPA \| 1 \| 0% \|/);
      assert.ok(existsSync(path.join(dir, f + "-out", "fig4d.svg")));
    }
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
  const long = await page.evaluate(() => window.nopaLongTasks);
  const during = long.filter((x) => x.stage === "trial" && x.step > 0);
  t.diagnostic(`main-thread long tasks: ${long.length} in all, ${during.length} during trials after the first step (${JSON.stringify(during)})`);
  assertClean(page);

  // The researcher page lists this browser's data, exports it and clears it.
  const data = await newPage(context);
  await data.goto(new URL("/experiment/data/", server.url).href);
  await data.waitForFunction(() => window.nopaDataReady === true, null, { timeout: WAIT });
  assert.deepEqual(await data.$$eval("#sessions tbody td", (tds) => tds.map((td) => td.textContent)), ["pilot", "tester01", session, "link (row 1)", "debrief", "5", String(rows.length), "0"]);
  assert.equal(await data.isVisible("#balance-note"), false, "n= in the link: nothing to warn about");
  const all = JSON.parse(await downloadText(data, "#export-json"));
  assert.deepEqual(all, rows);
  data.once("dialog", (d) => void d.accept());
  await data.click("#clear");
  await data.waitForFunction(() => /^0 participants, 0 rows/.test(document.querySelector("#summary")?.textContent ?? ""), null, { timeout: WAIT });
  assertClean(data);
});

/** The pilot with 20-step trials, so a tab can be closed well within one. */
async function longPilot() {
  const p = JSON.parse(await readFile(new URL("../examples/protocols/pilot.json", import.meta.url), "utf8"));
  return { ...p, study_id: "resume-test", max_steps: 20 };
}

/** Calls `then` with the request's whole body as text. */
function withBody(req, then) {
  let body = "";
  req.on("data", (c) => (body += c));
  req.on("end", () => then(body));
}

/** Serves `protocol` at /experiment/protocols/NAME.json. */
function serving(name, protocol) {
  return (req, res) => {
    if (new URL(req.url, "http://x").pathname !== `/experiment/protocols/${name}.json`) return false;
    res.writeHead(200, { "Content-Type": "application/json" });
    res.end(JSON.stringify(protocol));
    return true;
  };
}

test("a tab closed mid-trial reopens at the same step with the same hash; a second tab waits; no row lost or doubled", { timeout: 600_000 }, async (t) => {
  const url = "/experiment/?protocol=resume-test&PROLIFIC_PID=tester02";
  const { server, context, page } = await start(t, url, { handle: serving("resume-test", await longPilot()) });
  const rnd = lcg(2);
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await page.click("#instr-next");
  await page.click("#intro-start");
  await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
  while ((await page.evaluate(() => window.nopaStudy.step)) < 2) await actOnce(page, rnd);
  const before = await page.evaluate(() => ({ step: window.nopaStudy.step, hash: window.nopaStudy.hash, played: window.nopaStudy.played }));
  assert.ok(before.step < 20, "the practice ended before the tab was closed");
  // A second tab of the same participant waits for the first instead of playing along.
  const again = await newPage(context);
  await again.goto(new URL(url, server.url).href);
  await again.waitForFunction(() => window.nopaStudy?.stage === "waiting", null, { timeout: WAIT });
  assert.match(await again.textContent("#s-loading"), /open in another tab/);
  assertClean(page);
  await page.close();
  // Closing the first tab lets the second go on: the trial replayed from the stored rows.
  await again.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
  const after = await again.evaluate(() => ({ stage: window.nopaStudy.stage, trial: window.nopaStudy.trial, step: window.nopaStudy.step, hash: window.nopaStudy.hash, resumed: window.nopaStudy.resumed }));
  assert.deepEqual(after, { stage: "trial", trial: 0, step: before.step, hash: before.hash, resumed: before.step });
  assert.equal(await again.textContent("#step"), `Step ${before.step}`);
  assert.equal(await again.textContent("#progress"), "Practice");

  // Closed again right after a choice, while its walk may still be going on: what was
  // stored is replayed, and nothing after it is counted twice.
  const sels = await again.$$eval('#plan [data-kind="room"]', (els) => els.map((e) => `#plan [data-kind="room"][data-id="${e.getAttribute("data-id")}"]`));
  for (const sel of sels) {
    await again.focus(sel);
    await again.keyboard.press("Enter");
    await again.waitForSelector("#menu:not([hidden]) button.menu-item", { timeout: WAIT });
    const walk = again.locator("#menu button.menu-item", { hasText: /^Walk to/ });
    if ((await walk.count()) > 0) {
      await walk.first().click();
      break;
    }
    await again.locator("#menu button.menu-item.cancel").click();
  }
  await again.close();
  const third = await newPage(context);
  await third.goto(new URL(url, server.url).href);
  await third.waitForFunction(() => window.nopaStudy?.accepting === true || window.nopaStudy?.stage === "questions", null, { timeout: WAIT });
  if ((await third.evaluate(() => window.nopaStudy.stage)) === "trial") await playTrial(third, rnd);
  await answer(third, 4, "");
  await visible(third, "s-trial-intro");
  const rows = await third.evaluate(
    () =>
      new Promise((resolve, reject) => {
        const open = indexedDB.open("nopa-study");
        open.onerror = () => reject(open.error);
        open.onsuccess = () => {
          const q = open.result.transaction("rows").objectStore("rows").getAll();
          q.onsuccess = () => resolve(q.result);
        };
      }),
  );
  const steps = rows.filter((r) => r.trial_type === "nopa-step" && r.trial_index === 0).sort((a, b) => a.step - b.step);
  assert.deepEqual(steps.map((r) => r.step), Array.from({ length: 20 }, (_, i) => i + 1), "the practice's steps, each once");
  for (const p of before.played) assert.equal(steps[p.step - 1].hash, p.hash, `step ${p.step} changed`);
  const trial = rows.find((r) => r.trial_type === "nopa-trial" && r.trial_index === 0);
  assert.equal(trial.hash, steps[19].hash);
  // The first row played after the first resume says so, with the time away (the tab was
  // closed for at least the second tab's start); the time away is not in its times.
  const first = steps[before.step];
  assert.equal(first.resumed, true, `step ${first.step} after the resume`);
  assert.ok(first.away_ms > 0, `away ${first.away_ms} ms`);
  assert.ok(steps.filter((r) => r.resumed).length <= 2, "at most one resumed row per resume");
  assert.ok(steps.filter((r) => !r.resumed).every((r) => r.away_ms === 0));
  const lastBefore = steps[before.step - 1];
  // Time away left out: the clock goes on from the last row before the close, not from the wall.
  assert.ok(first.time_elapsed >= lastBefore.time_elapsed);
  assert.ok(trial.away_ms >= first.away_ms, "the trial's time away sums its resumes");
  assert.equal(new Set(rows.map((r) => r.session)).size, 1, "the same browser keeps its session across reloads");
  assertClean(third);
});

/** The POST protocol: one short trial, rows to /collect. */
const POST_PROTOCOL = {
  format: "nopa-protocol/1",
  study_id: "post-test",
  consent: "Agree?",
  debrief: "Thanks.",
  episodes: [{ test: 0 }],
  conditions: [{ key: "rg", helper: "hp_rg" }],
  trials_per_participant: 1,
  questions: [{ kind: "likert", id: "helpful", text: "How helpful was your partner?" }],
  sinks: [{ kind: "download" }, { kind: "post", url: "/collect" }],
  max_steps: 6,
};

test("a flaky POST endpoint (refusals, dropped connections) receives every row exactly once", { timeout: 600_000 }, async (t) => {
  const got = new Map();
  const log = { requests: 0, refused: 0, dropped: 0, repeats: 0, badKeys: 0 };
  const handle = (req, res) => {
    const path = new URL(req.url, "http://x").pathname;
    if (path === "/experiment/protocols/post-test.json") {
      res.writeHead(200, { "Content-Type": "application/json" });
      res.end(JSON.stringify(POST_PROTOCOL));
      return true;
    }
    if (path !== "/collect") return false;
    withBody(req, (body) => {
      log.requests += 1;
      if (log.requests <= 3) {
        log.refused += 1;
        res.writeHead(503, { "Content-Type": "text/plain" });
        res.end("busy");
        return;
      }
      const row = JSON.parse(body);
      const key = req.headers["idempotency-key"];
      if (key !== row.row_id) log.badKeys += 1;
      if (got.has(key)) log.repeats += 1;
      else got.set(key, row);
      // Every third stored request loses its reply: the page must retry, the key dedupes.
      if (log.requests % 3 === 0) {
        log.dropped += 1;
        req.socket.destroy();
        return;
      }
      res.writeHead(204);
      res.end();
    });
    return true;
  };
  const { page } = await start(t, "/experiment/?protocol=post-test&pid=poster1", { handle });
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await page.click("#intro-start");
  await playTrial(page, lcg(3));
  await answer(page, 6, "");
  await visible(page, "s-debrief");
  await page.waitForFunction(() => window.nopaStudy.pending === 0 && /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, {
    timeout: WAIT,
  });
  const rows = JSON.parse(await downloadText(page, "#dl-json"));
  assert.equal(rows.length, 7, "6 steps and 1 trial");
  assert.deepEqual([...got.keys()].sort(), rows.map((r) => r.row_id).sort());
  for (const r of rows) assert.deepEqual(got.get(r.row_id), r);
  assert.equal(log.badKeys, 0);
  assert.equal(log.refused, 3);
  assert.ok(log.dropped >= 2 && log.repeats >= 2, `the endpoint dropped ${log.dropped} replies and saw ${log.repeats} retries of stored rows`);
  assert.deepEqual(page.problems.pageErrors, []);
  assert.deepEqual([...new Set([...page.problems.externalRequests, ...page.context().nopaExternal])], []);
});

test("the completion link appears only once the collector has acknowledged the last row, filled from the study link", { timeout: 600_000 }, async (t) => {
  const protocol = {
    ...POST_PROTOCOL,
    study_id: "done-test",
    // Two rows to choose from, so that how the row was chosen matters.
    episodes: [{ test: 0 }, { test: 22 }],
    conditions: [
      { key: "rg", helper: "hp_rg" },
      { key: "alone", helper: "none" },
    ],
    debrief: "Thanks. The [study's page](https://example.org/study) says more.",
    completion: { url: "https://app.prolific.com/submissions/complete?cc=C0DE42&pid={PROLIFIC_PID}&study={STUDY_ID}", label: "Back to Prolific" },
  };
  let open = false;
  const got = new Set();
  const protocolRoute = serving("done-test", protocol);
  const handle = (req, res) => {
    if (protocolRoute(req, res)) return true;
    if (new URL(req.url, "http://x").pathname !== "/collect") return false;
    withBody(req, (body) => {
      // The collector is down until the test lets it answer.
      if (!open) {
        res.writeHead(503);
        res.end();
        return;
      }
      got.add(JSON.parse(body).row_id);
      res.writeHead(204);
      res.end();
    });
    return true;
  };
  const { page } = await start(t, "/experiment/?protocol=done-test&PROLIFIC_PID=5f1a&STUDY_ID=s+1", { handle });
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await page.click("#intro-start");
  await playTrial(page, lcg(5));
  // Answered, then away to another page and back in history: the answer is still there.
  await page.check('#q-form input[name="q0"][value="3"]');
  // Leaving with rows unsent asks first (the collector is down): the person leaves anyway.
  page.once("dialog", (d) => void d.accept());
  await page.goto(new URL("/lessons/", page.url()).href);
  await page.goBack();
  await visible(page, "s-questions");
  assert.equal(await page.isChecked('#q-form input[name="q0"][value="3"]'), true, "the answer was dropped");
  await page.click("#q-next");
  await visible(page, "s-debrief");
  await page.waitForFunction(() => /7 rows left/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });
  assert.equal(await page.isVisible("#complete"), false, "the completion link before the rows arrived");
  const a = await page.$eval("#debrief-text a", (e) => ({ href: e.getAttribute("href"), rel: e.getAttribute("rel"), target: e.getAttribute("target"), text: e.textContent }));
  assert.deepEqual(a, { href: "https://example.org/study", rel: "noopener noreferrer", target: "_blank", text: "study's page" });
  open = true;
  await page.waitForSelector("#complete:not([hidden])", { timeout: WAIT });
  assert.equal(got.size, 7, "every row acknowledged before the link shows");
  // "+" in a query is a space: STUDY_ID "s 1", percent-encoded into the link.
  assert.equal(await page.getAttribute("#complete", "href"), "https://app.prolific.com/submissions/complete?cc=C0DE42&pid=5f1a&study=s%201");
  assert.equal(await page.textContent("#complete"), "Back to Prolific");
  assert.match(await page.textContent("#saved-note"), /All your data are saved/);
  // The collector's refusals are 503s on purpose: only page errors and third-party requests count here.
  assert.deepEqual(page.problems.pageErrors, []);
  assert.deepEqual([...new Set([...page.problems.externalRequests, ...page.context().nopaExternal])], []);

  // Its row came from a hash of the id: the researcher's page says what that means for balance.
  const data = await newPage(page.context());
  await data.goto(new URL("/experiment/data/", page.url()).href);
  await data.waitForFunction(() => window.nopaDataReady === true, null, { timeout: WAIT });
  assert.match(await data.textContent("#balance-note"), /done-test: assignment: a hash of the participant id picks one of 2 rows, so it balances only in expectation: 2 participants use every row with probability 50\.0 %/);

  // A link without the field the completion URL needs is refused before consent.
  const other = await newPage(page.context());
  await other.goto(new URL("/experiment/?protocol=done-test&PROLIFIC_PID=x1", page.url()).href);
  await visible(other, "s-error");
  assert.match(await other.textContent("#error-text"), /needs \{STUDY_ID\}.*no 'STUDY_ID' parameter.*Nothing was recorded/);
});

test("declining consent stores nothing; a refused participant id or a bad protocol is an error on screen", { timeout: 300_000 }, async (t) => {
  const { server, page } = await start(t, `${PILOT}&PROLIFIC_PID=decliner`);
  await visible(page, "s-consent");
  await page.click("#consent-no");
  await visible(page, "s-declined");
  const stored = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const open = indexedDB.open("nopa-study");
        open.onsuccess = () => {
          const tx = open.result.transaction(["rows", "progress", "ids", "outbox"]);
          const counts = ["rows", "progress", "ids", "outbox"].map((s) => tx.objectStore(s).count());
          tx.oncomplete = () => resolve(counts.map((c) => c.result));
        };
      }),
  );
  assert.deepEqual(stored, [0, 0, 0, 0]);
  assertClean(page);

  await page.goto(new URL(`${PILOT}&PROLIFIC_PID=${encodeURIComponent("bad id<1>")}`, server.url).href);
  await visible(page, "s-error");
  assert.match(await page.textContent("#error-text"), /participant id .*refused.*only letters, digits/);

  // Without the trailing slash the page still finds its protocols.
  await page.goto(new URL("/experiment?protocol=pilot&pid=noslash", server.url).href);
  await visible(page, "s-consent");
  await page.goto(new URL("/experiment/?protocol=nope", server.url).href);
  await visible(page, "s-error");
  assert.match(await page.textContent("#error-text"), /protocols\/nope\.json: HTTP 404/);
  // A helper-seat protocol is read and asks for consent (it is played in e2e/experiment-seat.test.mjs).
  await page.goto(new URL("/experiment/?protocol=helper-seat&pid=seat1", server.url).href);
  await visible(page, "s-consent");
});

test("inside JATOS, each trial is appended to the result and all rows are submitted at the end", { timeout: 300_000 }, async (t) => {
  const protocol = { ...POST_PROTOCOL, study_id: "jatos-test", sinks: [{ kind: "jatos" }] };
  // A stand-in for JATOS's jatos.js, recording what the page hands it.
  // JATOS hands the study link's parameters over as urlQueryParameters, not in the page's URL.
  const fake = `window.jatos = { appended: [], submitted: null, urlQueryParameters: { PROLIFIC_PID: "fromjatos1" },
    appendResultData(d) { this.appended.push(d); return Promise.resolve(); },
    submitResultData(d) { this.submitted = d; return Promise.resolve(); } };`;
  const protocolRoute = serving("jatos-test", protocol);
  const handle = (req, res) => {
    if (new URL(req.url, "http://x").pathname === "/experiment/jatos.js") {
      res.writeHead(200, { "Content-Type": "text/javascript" });
      res.end(fake);
      return true;
    }
    return protocolRoute(req, res);
  };
  const { page } = await start(t, "/experiment/?protocol=jatos-test", { handle });
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await page.click("#intro-start");
  await playTrial(page, lcg(4));
  await answer(page, 3, "");
  await visible(page, "s-debrief");
  await page.waitForFunction(() => window.jatos?.submitted !== null, null, { timeout: WAIT });
  const rows = JSON.parse(await downloadText(page, "#dl-json"));
  const { appended, submitted } = await page.evaluate(() => ({ appended: window.jatos.appended, submitted: window.jatos.submitted }));
  assert.equal(appended.length, 1, "one append per trial");
  assert.deepEqual(appended[0].trimEnd().split("\n").map((l) => JSON.parse(l)), rows);
  assert.deepEqual(JSON.parse(submitted), rows);
  assert.ok(rows.every((r) => r.participant === "fromjatos1"), "the id from JATOS's urlQueryParameters");
  assertClean(page);
});

/** A JATOS stand-in whose batch session lives on the test server, versioned as JATOS's is: a write based on an old version is refused. */
function jatosWithBatch(protocolName, protocol) {
  const batch = { version: 0, data: {} };
  const fake = `window.jatos = (() => {
    let version = 0, data = {};
    const ready = fetch("/jatos-batch").then((r) => r.json()).then((b) => { version = b.version; data = b.data; });
    return {
      appended: [], submitted: null,
      appendResultData(d) { this.appended.push(d); return Promise.resolve(); },
      submitResultData(d) { this.submitted = d; return Promise.resolve(); },
      onLoad(cb) { ready.then(cb); },
      batchSession: {
        get(name) { return data[name]; },
        async set(name, value) {
          const r = await fetch("/jatos-batch", { method: "POST", body: JSON.stringify({ version, name, value }) });
          const b = await r.json();
          version = b.version; data = b.data;
          if (!r.ok) throw new Error("batch session version conflict");
        },
      },
    };
  })();`;
  const protocolRoute = serving(protocolName, protocol);
  const reply = (res, status) => {
    res.writeHead(status, { "Content-Type": "application/json" });
    res.end(JSON.stringify(batch));
  };
  const write = ({ w, res }) => {
    if (w.version !== batch.version) {
      batch.conflicts = (batch.conflicts ?? 0) + 1;
      return reply(res, 409);
    }
    batch.data[w.name] = w.value;
    batch.version += 1;
    reply(res, 200);
  };
  // A page's first read of the batch session is answered only once a second page has asked
  // too (or after 30 s): the two read the same version, so their writes race and the
  // second is refused, as when two participants start at once.
  let held = [];
  let timer = null;
  const flush = () => {
    clearTimeout(timer);
    const now = held;
    held = [];
    for (const res of now) reply(res, 200);
  };
  const handle = (req, res) => {
    const pathname = new URL(req.url, "http://x").pathname;
    if (pathname === "/experiment/jatos.js") {
      res.writeHead(200, { "Content-Type": "text/javascript" });
      res.end(fake);
      return true;
    }
    if (pathname !== "/jatos-batch") return protocolRoute(req, res);
    withBody(req, (body) => {
      if (req.method === "POST") return write({ w: JSON.parse(body), res });
      held.push(res);
      if (held.length >= 2) flush();
      else timer = setTimeout(flush, 30_000);
    });
    return true;
  };
  return { handle, batch };
}

test("8 participants with Prolific ids through JATOS's batch session use every Latin-square row exactly twice", { timeout: 600_000 }, async (t) => {
  const pilot = JSON.parse(await readFile(new URL("../examples/protocols/pilot.json", import.meta.url), "utf8"));
  const protocol = { ...pilot, study_id: "jatos-balance", sinks: [{ kind: "jatos" }] };
  const { handle, batch } = jatosWithBatch("jatos-balance", protocol);
  const server = await serveDist({ handle });
  t.after(() => server.close());
  const ids = prolificIds(8, 11);
  const numbers = [];
  // Two at a time, so that writes race: the loser reads the winner's counts and chooses again.
  for (let k = 0; k < 8; k += 2) {
    const got = await Promise.all(
      ids.slice(k, k + 2).map(async (id) => {
        const context = await launch();
        try {
          const page = await newPage(context);
          await page.goto(new URL(`/experiment/?protocol=jatos-balance&PROLIFIC_PID=${id}`, server.url).href);
          await visible(page, "s-consent");
          await page.click("#consent-yes");
          await visible(page, "s-instructions");
          const a = await page.evaluate(() => window.nopaStudy.assigned);
          // The stand-in's 409s are the race on purpose; nothing else may fail.
          assert.deepEqual(page.problems.pageErrors, []);
          assert.deepEqual(page.problems.failedRequests.filter((r) => !/^409 .*\/jatos-batch$/.test(r)), []);
          assert.deepEqual(page.problems.consoleErrors.filter((e) => !/409/.test(e)), []);
          return a;
        } finally {
          await context.close();
        }
      }),
    );
    numbers.push(...got);
  }
  assert.ok(numbers.every((a) => a.by === "jatos"), JSON.stringify(numbers));
  const counts = [0, 0, 0, 0];
  for (const a of numbers) counts[a.number % 4] += 1;
  assert.deepEqual(counts, [2, 2, 2, 2], `rows ${JSON.stringify(numbers.map((a) => a.number))}`);
  const entries = batch.data["nopa-slots-jatos-balance"];
  assert.deepEqual(entries.map((e) => e.participant).sort(), [...ids].sort(), "one entry per participant");
  assert.ok((batch.conflicts ?? 0) >= 1, "no write lost a race: the retry was not exercised");
  t.diagnostic(`batch-session write conflicts retried: ${batch.conflicts}`);
});

/** A collector on its own origin (another port), answering CORS for `pageOrigin` as `owah collect --allow-origin` does. */
async function foreignCollector(pageOrigin) {
  const got = new Map();
  const server = createServer((req, res) => {
    const cors = { "Access-Control-Allow-Origin": pageOrigin, Vary: "Origin" };
    if (req.method === "OPTIONS") {
      res.writeHead(204, { ...cors, "Access-Control-Allow-Methods": "POST", "Access-Control-Allow-Headers": "Content-Type, Idempotency-Key" });
      res.end();
      return;
    }
    withBody(req, (body) => {
      got.set(req.headers["idempotency-key"], JSON.parse(body));
      res.writeHead(204, cors);
      res.end();
    });
  });
  await new Promise((r) => server.listen(0, "127.0.0.1", r));
  return { got, origin: `http://127.0.0.1:${server.address().port}`, close: () => new Promise((r) => server.close(r)) };
}

test("a collector on another origin works when the build allows it, and is refused at consent, named, when not", { timeout: 600_000 }, async (t) => {
  let protocol;
  let allowed = null;
  const studyPage = await readFile(new URL("../dist/experiment/index.html", import.meta.url), "utf8");
  const handle = (req, res) => {
    const pathname = new URL(req.url, "http://x").pathname;
    if (pathname === "/experiment/protocols/away.json") {
      res.writeHead(200, { "Content-Type": "application/json" });
      res.end(JSON.stringify(protocol));
      return true;
    }
    // The study page as the build writes it with NOPA_CONNECT_SRC set to the collector (the build's own function).
    if (allowed && pathname === "/experiment/") {
      res.writeHead(200, { "Content-Type": "text/html; charset=utf-8" });
      res.end(withConnectSrc(studyPage, [allowed]));
      return true;
    }
    return false;
  };
  const server = await serveDist({ handle });
  const pageOrigin = new URL(server.url).origin;
  const collector = await foreignCollector(pageOrigin);
  t.after(async () => {
    await collector.close();
    await server.close();
  });
  protocol = { ...POST_PROTOCOL, study_id: "away", sinks: [{ kind: "download" }, { kind: "post", url: `${collector.origin}/collect` }] };

  // The build as shipped allows only its own origin: refused before consent, the origin named.
  const context = await launch();
  t.after(() => context.close());
  const page = await newPage(context);
  await page.goto(new URL("/experiment/?protocol=away&pid=far1", server.url).href);
  await visible(page, "s-error");
  const why = await page.textContent("#error-text");
  assert.ok(why.includes(`sinks[1].url: ${collector.origin} is not in the page's connect-src ('self')`), why);
  assert.match(why, /Nothing was recorded/);
  assert.equal(collector.got.size, 0);

  // Built with the collector's origin allowed: every row arrives there.
  allowed = collector.origin;
  await page.goto(new URL("/experiment/?protocol=away&pid=far2", server.url).href);
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await page.click("#intro-start");
  await playTrial(page, lcg(6));
  await answer(page, 2, "");
  await visible(page, "s-debrief");
  await page.waitForFunction(() => /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });
  const rows = JSON.parse(await downloadText(page, "#dl-json"));
  assert.deepEqual([...collector.got.keys()].sort(), rows.map((r) => r.row_id).sort());
  assertClean(page);
});

test("rows stored by the page before sessions are listed, exported and analysed as they are", { timeout: 300_000 }, async (t) => {
  const server = await serveDist();
  const context = await launch();
  t.after(async () => {
    await context.close();
    await server.close();
  });
  const page = await newPage(context);
  await page.goto(new URL("/experiment/data/", server.url).href);
  await page.waitForFunction(() => window.nopaDataReady === true, null, { timeout: WAIT });
  // A participant's progress and trial rows as the page wrote them before sessions existed.
  const step = (n) => ({
    trial_type: "nopa-step", row_id: `old/p9/1/${n}`, study: "old", participant: "p9", trial_index: 1, practice: false, episode: "test:0",
    condition: "alone", helper: "none", step: n, main_action: { type: "noop" }, helper_action: { type: "noop" },
    main_outcome: { Ok: "nothing" }, helper_outcome: { Ok: "nothing" }, hash: `h${n}`, time_elapsed: 100 * n, rt: 50, helper_ms: null, belief_top3: [],
  });
  const trial = (i, condition, helper, length) => ({
    trial_type: "nopa-trial", row_id: `old/p9/${i}/trial`, study: "old", participant: "p9", trial_index: i, practice: false, episode: "test:0",
    condition, helper, length, success: true, max_steps: 250, time_elapsed: 9000, answers: {}, hash: "h", recording: "",
  });
  const old = [step(1), step(2), trial(1, "alone", "none", 40), trial(2, "nopa", "nopa", 30)];
  await page.evaluate(
    (rows) =>
      new Promise((resolve, reject) => {
        const open = indexedDB.open("nopa-study");
        open.onerror = () => reject(open.error);
        open.onsuccess = () => {
          const tx = open.result.transaction(["rows", "progress"], "readwrite");
          for (const r of rows) tx.objectStore("rows").put(r);
          tx.objectStore("progress").put({ study: "old", participant: "p9", number: 3, stage: "debrief", trial: 2, trialStartedAt: 0, page: 0, trialEndedAt: 0 });
          tx.oncomplete = () => resolve();
          tx.onerror = () => reject(tx.error);
        };
      }),
    old,
  );
  await page.reload();
  await page.waitForFunction(() => window.nopaDataReady === true, null, { timeout: WAIT });
  assert.deepEqual(await page.$$eval("#sessions tbody td", (tds) => tds.map((td) => td.textContent)), ["old", "p9", "(before sessions)", "—", "debrief", "2", "4", "0"]);
  const all = JSON.parse(await downloadText(page, "#export-json"));
  assert.deepEqual(all, old);
  const csv = await downloadText(page, "#export-csv");
  const owah = new URL("../target/debug/owah", import.meta.url).pathname;
  const dir = await mkdtemp(path.join(tmpdir(), "nopa-old-"));
  try {
    for (const [f, text] of [["old.json", JSON.stringify(all)], ["old.csv", csv]]) {
      await writeFile(path.join(dir, f), text);
      const md = execFileSync(owah, ["analyze", path.join(dir, f), "--no-planner", "--out", path.join(dir, f + "-out")], { encoding: "utf8" });
      // 40 steps alone, 30 with NOPA on the same episode: 40/30 − 1.
      assert.match(md, /1 participants, 2 test trials, 1 episodes/);
      assert.match(md, /\| nopa \| NOPA \| 1 \| 100% \| 0\.33 ± n\/a/);
    }
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
  assertClean(page);
});
