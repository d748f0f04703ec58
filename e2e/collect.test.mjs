// The study page against the reference collector, `owah collect` (the real binary serving a
// copy of dist/ with a study protocol, rows into SQLite), acted as participants would:
// 8 participants with Prolific-style ids get every Latin-square row exactly twice from its
// assign; one id in two browsers writes two sessions whose row ids never collide, and
// `owah analyze` keeps the first complete one; the collector killed (SIGKILL) and restarted
// mid-study loses and doubles nothing: the outbox sends the rest.
// Needs a build (npm run build), target/debug/owah (cargo test builds it) and /usr/bin/chromium.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawn } from "node:child_process";
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { createInterface } from "node:readline";
import { assertClean, DIST, launch, lcg, newPage, prolificIds, studyActOnce, visible, WAIT } from "./harness.mjs";

const ROOT = new URL("..", import.meta.url).pathname;
const OWAH = path.join(ROOT, "target/debug/owah");

/** The pilot protocol, short, with rows to /collect and rows assigned by /assign. */
function protocol(studyId, maxSteps) {
  const p = JSON.parse(readFileSync(path.join(ROOT, "examples/protocols/pilot.json"), "utf8"));
  delete p.practice;
  return { ...p, study_id: studyId, max_steps: maxSteps, sinks: [{ kind: "download" }, { kind: "post", url: "/collect" }], assign: { url: "/assign" } };
}

/** A copy of dist/ with `protocols` added, and an empty database path, in a fresh directory. */
function site(protocols) {
  const dir = mkdtempSync(path.join(tmpdir(), "nopa-collect-e2e-"));
  cpSync(DIST, path.join(dir, "site"), { recursive: true });
  for (const [name, p] of Object.entries(protocols)) writeFileSync(path.join(dir, "site/experiment/protocols", `${name}.json`), JSON.stringify(p));
  return { dir, site: path.join(dir, "site"), db: path.join(dir, "study.sqlite") };
}

/** Starts `owah collect` (port 0: a free one) and resolves once it says where it listens. */
function collector(s, port = 0) {
  const child = spawn(OWAH, ["collect", "--db", s.db, "--site", s.site, "--port", String(port)], { stdio: ["ignore", "pipe", "pipe"] });
  let err = "";
  child.stderr.on("data", (c) => (err += c));
  return new Promise((resolve, reject) => {
    const lines = createInterface({ input: child.stdout });
    lines.once("line", (line) => {
      const m = /^listening on (http:\/\/[^/]+\/)$/.exec(line);
      if (!m) return reject(new Error(`owah collect said: ${line}`));
      resolve({ child, url: m[1], port: Number(new URL(m[1]).port), stderr: () => err });
    });
    child.once("exit", (code) => reject(new Error(`owah collect exited (${code}): ${err}`)));
  });
}

const stop = (c) => new Promise((r) => (c.child.exitCode !== null ? r() : (c.child.once("exit", () => r()), c.child.kill("SIGKILL"))));

/** Every row the collector holds, through its export. */
function exported(s) {
  const out = path.join(s.dir, `export-${Date.now()}.json`);
  execFileSync(OWAH, ["collect", "--db", s.db, "--export", out], { encoding: "utf8" });
  return JSON.parse(readFileSync(out, "utf8"));
}

const actOnce = studyActOnce;

/** From a trial's intro through its questions (answered) to the next screen. */
async function playTrial(page, rnd) {
  await page.click("#intro-start");
  await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
  while ((await page.evaluate(() => window.nopaStudy.stage)) === "trial") await actOnce(page, rnd);
  await visible(page, "s-questions");
  for (const name of await page.$$eval("#q-form .likert input", (is) => [...new Set(is.map((i) => i.name))])) {
    await page.check(`#q-form input[name="${name}"][value="4"]`);
  }
  await page.click("#q-next");
  await page.waitForFunction(() => ["trial-intro", "debrief"].includes(window.nopaStudy?.stage), null, { timeout: WAIT });
}

/** Consent and instructions: the page asks the collector for a row at consent. */
async function begin(page, url) {
  await page.goto(url);
  await visible(page, "s-consent");
  await page.click("#consent-yes");
  await visible(page, "s-instructions");
  await page.click("#instr-next");
  await visible(page, "s-trial-intro");
}

test("8 participants with Prolific ids through owah collect's assign use every Latin-square row exactly twice", { timeout: 600_000 }, async (t) => {
  const s = site({ "collect-a": protocol("collect-a", 3) });
  const c = await collector(s);
  t.after(async () => {
    await stop(c);
    rmSync(s.dir, { recursive: true, force: true });
  });
  const got = [];
  for (const id of prolificIds(8, 21)) {
    const context = await launch();
    try {
      const page = await newPage(context);
      await begin(page, `${c.url}experiment/?protocol=collect-a&PROLIFIC_PID=${id}`);
      got.push(await page.evaluate(() => window.nopaStudy.assigned));
      assertClean(page);
    } finally {
      await context.close();
    }
  }
  assert.ok(got.every((a) => a.by === "server"), JSON.stringify(got));
  const counts = [0, 0, 0, 0];
  for (const a of got) counts[a.number % 4] += 1;
  assert.deepEqual(counts, [2, 2, 2, 2], `rows ${got.map((a) => a.number)}`);
});

test("one id in two browsers: two sessions, no row id shared, and owah analyze keeps the first complete one", { timeout: 900_000 }, async (t) => {
  const s = site({ "collect-b": protocol("collect-b", 3) });
  const c = await collector(s);
  const [a, b] = [await launch(), await launch()];
  t.after(async () => {
    await Promise.all([a.close(), b.close()]);
    await stop(c);
    rmSync(s.dir, { recursive: true, force: true });
  });
  const url = `${c.url}experiment/?protocol=collect-b&PROLIFIC_PID=twin01`;
  const rnd = lcg(3);
  // The first browser starts and plays one trial, then the person switches browsers.
  const first = await newPage(a);
  await begin(first, url);
  await playTrial(first, rnd);
  // The second browser is let in (the first session is not complete: "first_complete") and finishes.
  const second = await newPage(b);
  await begin(second, url);
  for (let k = 0; k < 4; k++) await playTrial(second, rnd);
  await visible(second, "s-debrief");
  await second.waitForFunction(() => /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });
  // Back in the first browser, the person finishes there too.
  for (let k = 0; k < 3; k++) await playTrial(first, rnd);
  await visible(first, "s-debrief");
  await first.waitForFunction(() => /All your data are saved/.test(document.querySelector("#saved-note")?.textContent ?? ""), null, { timeout: WAIT });
  const [s1, s2] = await Promise.all([first, second].map((p) => p.evaluate(() => window.nopaStudy.played.length)));
  assertClean(first);
  assertClean(second);

  const rows = exported(s);
  const sessions = [...new Set(rows.map((r) => r.session))];
  assert.equal(sessions.length, 2, "two browsers, two sessions");
  assert.equal(new Set(rows.map((r) => r.row_id)).size, rows.length, "a row id collided");
  assert.equal(rows.filter((r) => r.trial_type === "nopa-step").length, s1 + s2, "every step of both sessions, once");
  const status = await (await fetch(`${c.url}collect/status`)).json();
  assert.equal(status.conflicts, 0);
  // The analysis applies the protocol's rule: the first browser's session started first and completed: it is kept.
  const out = path.join(s.dir, "analysis");
  const dataFile = path.join(s.dir, "rows.json");
  writeFileSync(dataFile, JSON.stringify(rows));
  writeFileSync(path.join(s.dir, "protocol.json"), JSON.stringify(protocol("collect-b", 3)));
  execFileSync(OWAH, ["analyze", dataFile, "--protocol", path.join(s.dir, "protocol.json"), "--no-planner", "--out", out], { encoding: "utf8" });
  const an = JSON.parse(readFileSync(path.join(out, "analysis.json"), "utf8"));
  const firstSession = rows.find((r) => r.trial_type === "nopa-trial" && r.trial_index === 0 && r.started_at === Math.min(...rows.filter((x) => x.trial_type === "nopa-trial").map((x) => x.started_at))).session;
  assert.equal(an.exclusions.length, 1, JSON.stringify(an.exclusions));
  assert.equal(an.exclusions[0].participant, "twin01");
  assert.equal(an.exclusions[0].kept, firstSession);
  assert.deepEqual(an.exclusions[0].sessions_dropped, sessions.filter((x) => x !== firstSession));
  assert.equal(an.trials, 4, "one session's test trials");
});

test("the collector killed (SIGKILL) and restarted mid-study: every acknowledged row is there once, the outbox sends the rest", { timeout: 900_000 }, async (t) => {
  const s = site({ "collect-c": protocol("collect-c", 12) });
  let c = await collector(s);
  const context = await launch();
  t.after(async () => {
    await context.close();
    await stop(c);
    rmSync(s.dir, { recursive: true, force: true });
  });
  const page = await newPage(context);
  await begin(page, `${c.url}experiment/?protocol=collect-c&PROLIFIC_PID=killtest1`);
  const rnd = lcg(9);
  await page.click("#intro-start");
  await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
  while ((await page.evaluate(() => window.nopaStudy.step)) < 4) await actOnce(page, rnd);
  await page.waitForFunction(() => window.nopaStudy.pending === 0 && !window.nopaStudy.sending, null, { timeout: WAIT });
  const acknowledged = exported(s).map((r) => r.row_id);
  assert.ok(acknowledged.length >= 4);
  // Killed while the participant plays on: rows wait in the outbox.
  await stop(c);
  while ((await page.evaluate(() => window.nopaStudy.stage)) === "trial" && (await page.evaluate(() => window.nopaStudy.step)) < 8) await actOnce(page, rnd);
  await page.waitForFunction(() => window.nopaStudy.pending > 0, null, { timeout: WAIT });
  // Restarted on the same port and database: the outbox drains.
  c = await collector(s, new URL(page.url()).port);
  while ((await page.evaluate(() => window.nopaStudy.stage)) === "trial") await actOnce(page, rnd);
  await visible(page, "s-questions");
  for (const name of await page.$$eval("#q-form .likert input", (is) => [...new Set(is.map((i) => i.name))])) {
    await page.check(`#q-form input[name="${name}"][value="4"]`);
  }
  await page.click("#q-next");
  await page.waitForFunction(() => window.nopaStudy.stage === "trial-intro", null, { timeout: WAIT });
  await page.waitForFunction(() => window.nopaStudy.pending === 0 && !window.nopaStudy.sending, null, { timeout: WAIT });
  const rows = exported(s);
  const ids = rows.map((r) => r.row_id);
  assert.equal(new Set(ids).size, ids.length, "a row twice");
  for (const id of acknowledged) assert.ok(ids.includes(id), `${id}, acknowledged before the kill, is gone`);
  const played = await page.evaluate(() => window.nopaStudy.played);
  assert.deepEqual(
    rows.filter((r) => r.trial_type === "nopa-step").map((r) => [r.step, r.hash]).sort((x, y) => x[0] - y[0]),
    played.map((p) => [p.step, p.hash]),
    "every played step once, as played",
  );
  assert.equal(rows.filter((r) => r.trial_type === "nopa-trial").length, 1);
  assert.deepEqual(page.problems.pageErrors, []);
});
