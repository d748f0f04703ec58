// Simulated participants drive the study page as a person would (keyboard and menus): at
// each choice they take what the built-in planner would do (asked of the worker, as the
// planner of Watch mode would decide), and now and then something random instead. Two
// participants play a 2 × 2 Latin square (alone, NOPA) over two short test episodes; their
// downloaded files go through `owah analyze`, which must give the table with speedups for
// both episodes, the paired human-vs-planner test and the Fig. 4d SVG.
// Needs a build (npm run build), target/debug/owah (cargo test builds it) and /usr/bin/chromium.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import path from "node:path";
import { assertClean, launch, lcg, newPage, serveDist, studyTake, WAIT } from "./harness.mjs";

const PROTOCOL = {
  format: "nopa-protocol/1",
  study_id: "sim",
  consent: "Agree?",
  debrief: "Thanks.",
  episodes: [{ test: 82 }, { test: 83 }],
  conditions: [
    { key: "alone", helper: "none" },
    { key: "nopa", helper: "nopa" },
  ],
  trials_per_participant: 2,
  questions: [{ kind: "likert", id: "helpful", text: "How helpful was your partner?" }],
};


/** One choice of the noisy planner: 10 % a random room or piece of furniture, else the planner's. */
async function choose(page, rnd) {
  const step = await page.evaluate(() => window.nopaStudy.step);
  const s = rnd() < 0.1 ? null : await page.evaluate((seed) => window.nopaTrialGame.suggest(seed), step);
  const sel = s && `#plan [data-kind="${s.entity.kind}"][data-id="${s.entity.id}"]`;
  if (s && (await page.$(sel))) return studyTake(page, sel, s.choice.label);
  const all = await page.$$eval('#plan [data-kind="room"], #plan [data-kind="furniture"]', (els) =>
    els.map((e) => `#plan [data-kind="${e.getAttribute("data-kind")}"][data-id="${e.getAttribute("data-id")}"]`),
  );
  return studyTake(page, all[Math.floor(rnd() * all.length)]);
}

async function participant(context, url, pid, n, rnd) {
  const page = await newPage(context);
  await page.goto(new URL(`/experiment/?protocol=sim&pid=${pid}&n=${n}`, url).href);
  await page.waitForSelector("#s-consent:not([hidden])", { timeout: WAIT });
  await page.click("#consent-yes");
  for (let k = 0; k < 2; k++) {
    await page.waitForSelector("#s-trial-intro:not([hidden])", { timeout: WAIT });
    await page.click("#intro-start");
    await page.waitForFunction(() => window.nopaStudy?.accepting === true, null, { timeout: WAIT });
    for (let i = 0; i < 400 && (await page.evaluate(() => window.nopaStudy.stage)) === "trial"; i++) await choose(page, rnd);
    await page.waitForSelector("#s-questions:not([hidden])", { timeout: WAIT });
    await page.check('#q-form input[value="5"]');
    await page.click("#q-next");
  }
  await page.waitForSelector("#s-debrief:not([hidden])", { timeout: WAIT });
  const [dl] = await Promise.all([page.waitForEvent("download", { timeout: WAIT }), page.click("#dl-json")]);
  const text = await readFile(await dl.path(), "utf8");
  assertClean(page);
  await page.close();
  return text;
}

test("simulated participants (a noisy planner on the page) give data owah analyze turns into the table and Fig. 4d", { timeout: 900_000 }, async (t) => {
  const owah = new URL("../target/debug/owah", import.meta.url).pathname;
  assert.ok(existsSync(owah), "target/debug/owah is missing: run cargo test (or cargo build --bin owah) first");
  const handle = (req, res) => {
    if (new URL(req.url, "http://x").pathname !== "/experiment/protocols/sim.json") return false;
    res.writeHead(200, { "Content-Type": "application/json" });
    res.end(JSON.stringify(PROTOCOL));
    return true;
  };
  const server = await serveDist({ handle });
  const context = await launch();
  const dir = await mkdtemp(path.join(tmpdir(), "nopa-sim-"));
  t.after(async () => {
    await context.close();
    await server.close();
    await rm(dir, { recursive: true, force: true });
  });
  const rnd = lcg(12);
  const files = [];
  for (const n of [0, 1]) {
    const text = await participant(context, server.url, `sim${n}`, n, rnd);
    const rows = JSON.parse(text);
    const trials = rows.filter((r) => r.trial_type === "nopa-trial");
    assert.equal(trials.length, 2);
    for (const tr of trials) assert.equal(rows.filter((r) => r.trial_type === "nopa-step" && r.trial_index === tr.trial_index).length, tr.length);
    const f = path.join(dir, `sim${n}.json`);
    await writeFile(f, text);
    files.push(f);
  }
  await writeFile(path.join(dir, "protocol.json"), JSON.stringify(PROTOCOL));
  const out = path.join(dir, "out");
  const md = execFileSync(owah, ["analyze", ...files, "--protocol", path.join(dir, "protocol.json"), "--out", out], { encoding: "utf8" });
  for (const line of md.trimEnd().split("\n")) t.diagnostic(line);
  assert.match(md, /2 participants, 4 test trials, 2 episodes/);
  assert.match(md, /\| alone \| None \| 2 \|/);
  // NOPA's speedup over both episodes, with the human and the planner main agent.
  assert.match(md, /\| nopa \| NOPA \| 2 \| \d+% \| -?\d+\.\d\d ± \d+\.\d\d \(n 2\) \| -?\d+\.\d\d ± \d+\.\d\d \(n 2\) \|/);
  const a = JSON.parse(await readFile(path.join(out, "analysis.json"), "utf8"));
  const tt = a.nopa_human_vs_planner;
  assert.ok(tt, `no paired test:\n${md}`);
  assert.equal(tt.df, 1);
  assert.ok(tt.p >= 0 && tt.p <= 1);
  const svg = await readFile(path.join(out, "fig4d.svg"), "utf8");
  assert.ok(svg.startsWith("<svg") && svg.includes("NOPA") && svg.includes("human main agent"));
});
