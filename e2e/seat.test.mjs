// The demo's helper seat (role=helper): a person-like script plays the helper by clicking
// and pressing W, beside the planner as the main agent, to the end of an episode, and saves
// a guess of the goal mid-play by choosing it in the guess box. At every step the page holds
// nothing of the goal (its text, its parts, its counts) besides the person's own guess; the
// end card then reveals it, sets the person's steps against the main agent alone and NOPA on
// the same episode and seed (which must be `owah run`'s lengths), scores the guess (one true
// predicate of count c out of a goal of T things: F1 = 2c/(T + c), c and T read from the
// revealed goal), draws NOPA's F1 curve, and steps through NOPA's belief at exactly the
// steps where the person acted.
//
//   node --test e2e/seat.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { lcg, openDemo, ready, stepNow, WAIT } from "./harness.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const OWAH = path.join(ROOT, "target", "debug", "owah");
const EP = { apartment: 0, task: "setup_table", seed: 1 };

/** `owah run --json`'s length of the episode with `helper` (the planner as the main agent). */
function owahLength(helper) {
  const out = execFileSync(OWAH, ["run", "--json", "--apartment", String(EP.apartment), "--task", EP.task, "--seed", String(EP.seed), "--helper", helper], { encoding: "utf8", maxBuffer: 64 << 20 });
  return JSON.parse(out).trajectory.length;
}

/** Everything of the goal the page could show: its text and its parts' texts, as the main seat's page shows them. */
async function goalWords(page) {
  return page.evaluate(() => [document.querySelector("#goal-text")?.textContent ?? "", ...[...document.querySelectorAll("#goal li")].map((li) => li.dataset.text ?? "")].filter((t) => t.trim()));
}

/** The main seat's goal parts as the page draws them: `{class, furniture, rel, need}`. */
async function goalParts(page) {
  return page.$$eval("#goal li", (lis) => lis.map((li) => ({ cls: li.dataset.class, furniture: li.dataset.furniture, rel: li.dataset.rel, need: Number(li.dataset.need) })));
}

/**
 * What of the goal is in the page now: any of `words` in its markup, a goal checklist item, a
 * count. The person's own saved guesses are left out (they may be right); each must read
 * exactly as the person composed it, so nothing else can hide there.
 */
async function goalLeaks(page, words, guesses = []) {
  return page.evaluate(({ words, guesses }) => {
    const found = [];
    const saved = [...document.querySelectorAll("#seat-guess .guess-saved li")].map((li) => li.textContent);
    if (JSON.stringify(saved) !== JSON.stringify(guesses)) found.push(`saved guesses ${JSON.stringify(saved)}`);
    const doc = document.documentElement.cloneNode(true);
    doc.querySelectorAll("#seat-guess .guess-saved li").forEach((li) => li.remove());
    const html = doc.outerHTML;
    found.push(...words.filter((w) => html.includes(w)));
    if (document.querySelector("[data-need], [data-have], #goal li")) found.push("a goal checklist item");
    if ((document.querySelector("#goal-text")?.textContent ?? "").trim()) found.push("the goal text");
    // Nothing scored or replayed before the end.
    if (document.querySelector("#seat-guesses li, #replay-hyps li, #seat-f1-chart polyline")) found.push("a score or NOPA's belief");
    return found;
  }, { words, guesses });
}

/** The counts of the revealed goal "Put 2 plates, 1 fork … on the kitchen table #12": `[count, words]` per thing (a "#12" names furniture, not a count). */
function goalCounts(text) {
  return [...text.replace(/#\d+/g, "").matchAll(/(\d+) ([a-z ]+?)(?=,| and | on | in |$)/g)].map((m) => [Number(m[1]), m[2]]);
}

test("a person plays the helper seat to the end; the page never holds the goal; the end card matches owah run", { timeout: 10 * 60_000 }, async () => {
  const alone = owahLength("none");
  const nopa = owahLength("nopa");
  const { page, close } = await openDemo({ pathname: `/?apartment=${EP.apartment}&task=${EP.task}&seed=${EP.seed}` });
  try {
    await ready(page);
    const words = await goalWords(page);
    assert.ok(words.length >= 2, `the main seat shows the goal (${words})`);
    // The person will guess the first part of the goal the main seat showed: one true predicate.
    const part = (await goalParts(page))[0];
    assert.ok(part?.cls && part.need >= 1, JSON.stringify(part));
    // The seat switch, as a person uses it.
    await page.click("#role-helper");
    await page.waitForFunction(() => document.body.dataset.role === "helper" && /\/seat$/.test(document.body.dataset.episode ?? ""), null, { timeout: WAIT });
    assert.match(page.url(), /role=helper/);
    assert.deepEqual(await goalLeaks(page, words), [], "nothing of the goal once seated as the helper");
    // Both agents are drawn (you as Y, your partner as P); the task is not named on the page.
    await page.waitForFunction(() => document.querySelector("#plan .agent-you .agent-letter")?.textContent === "Y", null, { timeout: WAIT });
    assert.equal(await page.isVisible("#plan .agent-helper"), true);
    assert.equal(await page.isVisible("#plan .agent-main"), true);
    assert.equal(await page.textContent("#plan .agent-main .agent-letter"), "P");
    assert.equal(await page.isVisible("#task"), false, "the task selector is not shown in the helper seat");
    // G, which goes through what the goal needs in the main seat, goes nowhere here.
    await page.focus("#plan [data-kind=object]");
    const before = await page.evaluate(() => document.activeElement?.getAttribute("data-id"));
    await page.keyboard.press("g");
    assert.equal(await page.evaluate(() => document.activeElement?.getAttribute("data-id")), before, "G does not visit the goal's objects");
    const rnd = lcg(7);
    let acted = 0;
    let lastStep = -1;
    /** The steps at which the person chose an action (W included), and its saved guesses as the box lists them. */
    const chosenAt = [];
    const saved = [];
    for (let turn = 0; turn < 400; turn++) {
      // The page's reply: the world waits for the helper (Wait enabled), or the episode is over.
      await page.waitForFunction(() => !document.querySelector("#wait").disabled || !document.querySelector("#seat-end").hidden, null, { timeout: WAIT, polling: 50 });
      const step = await stepNow(page);
      assert.ok(step > lastStep || turn === 0, `the world moved on (step ${step})`);
      lastStep = step;
      // The end card reveals the goal: that is the one place it may be.
      if (!(await page.isHidden("#seat-end"))) break;
      assert.deepEqual(await goalLeaks(page, words, saved), [], `nothing of the goal at step ${step}`);
      // Mid-play, the person composes a guess in the box and saves it.
      if (chosenAt.length === 3 && !saved.length) {
        const row = page.locator("#seat-guess .guess-row").first();
        await row.locator("[data-field=obj]").selectOption(part.cls);
        await row.locator("[data-field=container]").selectOption(part.furniture);
        await row.locator("[data-field=rel]").selectOption(part.rel);
        await row.locator("[data-field=count]").selectOption(String(part.need));
        const what = await row.evaluate((r) => [...r.querySelectorAll("select")].map((s) => s.selectedOptions[0]?.textContent ?? "").join(" "));
        await page.click("#seat-guess [data-act=save]");
        await page.waitForSelector("#seat-guess .guess-saved li", { timeout: WAIT });
        saved.push(`Step ${step}: ${what}`);
        assert.deepEqual(await goalLeaks(page, words, saved), [], `nothing of the goal once the guess is saved, at step ${step}`);
        assert.equal(await page.textContent("#seat-guess .guess-error"), "", "the guess passed the check");
      }
      // A person: mostly watching (W), now and then trying something on an object.
      if (rnd() < 0.25) {
        const objs = await page.$$("#plan [data-kind=object]");
        const o = objs[Math.floor(rnd() * objs.length)];
        await o.click();
        await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
        const choice = page.locator("#menu button[role=menuitem]:not(.extra):not(.cancel)").first();
        if (await choice.count()) {
          await choice.click();
          acted += 1;
          chosenAt.push(step);
          // A walk goes on by itself: wait for the page to give the turn back.
          await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s || !document.querySelector("#seat-end").hidden, step, { timeout: WAIT, polling: 50 });
          continue;
        }
        await page.keyboard.press("Escape");
      }
      await page.keyboard.press("w");
      chosenAt.push(step);
      await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s || !document.querySelector("#seat-end").hidden, step, { timeout: WAIT, polling: 50 });
    }
    assert.ok(acted >= 1, "the person did something besides waiting");
    // The end card: three step counts, the last two from a second worker.
    await page.waitForFunction(() => document.querySelector("#seat-end")?.dataset.nopa !== undefined, null, { timeout: WAIT });
    const end = await page.$eval("#seat-end", (e) => ({ ...e.dataset, text: e.textContent }));
    assert.equal(Number(end.alone), alone, "alone = owah run --helper none");
    assert.equal(Number(end.nopa), nopa, "with NOPA = owah run --helper nopa");
    assert.equal(Number(end.you), await stepNow(page), "your steps are the episode's");
    assert.match(end.text, new RegExp(`You helped: ${end.you} steps.*\\(alone ${alone}, with NOPA ${nopa}\\)`));
    // Now, and only now, the goal is told.
    assert.ok(end.text.includes(words[0]), `the goal is revealed (${end.text})`);
    // The guess, scored by hand from the revealed goal: c of the guessed class out of T.
    assert.equal(saved.length, 1, "one guess was saved");
    const revealed = (await page.textContent("#seat-goal")).replace(/^Your partner's goal was: /, "");
    const counts = goalCounts(revealed);
    const T = counts.reduce((a, [n]) => a + n, 0);
    const guessedWords = /^Step \d+: \d+ (.+?) (?:on|in) the /.exec(saved[0])[1];
    const c = counts.find(([, w]) => w === guessedWords)?.[0];
    assert.ok(c >= 1 && T > c, `c = ${c} of T = ${T} in "${revealed}" (${JSON.stringify(counts)}, guessed ${guessedWords})`);
    const want = (2 * c) / (T + c);
    const li = await page.$eval("#seat-guesses li", (e) => ({ step: Number(e.dataset.step), f1: Number(e.dataset.f1), text: e.textContent }));
    assert.ok(Math.abs(li.f1 - want) < 1e-9, `the guess's F1 ${li.f1} = 2c/(T+c) = ${want}`);
    assert.match(li.text, new RegExp(`F1 ${want.toFixed(2)}$`));
    assert.equal(`Step ${li.step}: ${li.text.split(": ")[1]}`, saved[0], "the guess is listed with its step");
    // NOPA's F1 curve on the same episode and seed, with the guess held from its step.
    await page.waitForFunction(() => document.querySelector("#seat-f1-chart")?.dataset.drawn === "true", null, { timeout: WAIT });
    const chart = await page.$eval("#seat-f1-chart", (e) => ({ points: Number(e.dataset.points), guesses: Number(e.dataset.guesses), line: !!e.querySelector("polyline.f1-line"), you: !!e.querySelector("polyline.f1-you") }));
    assert.ok(chart.line && chart.points >= nopa - 2, `NOPA's curve is drawn (${chart.points} points of ${nopa} steps)`);
    assert.ok(chart.you && chart.guesses === 1, "the guess is drawn");
    // NOPA's belief at each step where the person acted, stepped through with Next.
    await page.waitForFunction(() => document.querySelector("#seat-replay")?.dataset.count !== undefined, null, { timeout: WAIT });
    assert.equal(Number(await page.getAttribute("#seat-replay", "data-count")), chosenAt.length, "one point per choice");
    const visited = [];
    for (let i = 0; i < chosenAt.length; i++) {
      if (i > 0) {
        await page.click("#replay-next");
        await page.waitForFunction((i) => document.querySelector("#seat-replay")?.dataset.index === String(i), i, { timeout: WAIT });
      }
      const p = await page.evaluate(() => ({
        step: Number(document.querySelector("#seat-replay").dataset.step),
        where: document.querySelector("#replay-where").textContent,
        you: document.querySelector("#replay-you").textContent,
        nopa: document.querySelector("#replay-nopa").textContent,
        hyps: [...document.querySelectorAll("#replay-hyps li")].map((li) => li.textContent),
        f1: Number(document.querySelector("#replay-f1").dataset.f1),
      }));
      assert.match(p.where, new RegExp(`^Step ${p.step} \\(${i + 1} of ${chosenAt.length}\\)$`));
      assert.match(p.you, /^You: .+\.$/);
      assert.match(p.nopa, /^NOPA would have: .+\.$/);
      assert.ok(p.hyps.length >= 1 && p.hyps.every((h) => /^Put .+ \(\d+ %\)$/.test(h)), JSON.stringify(p.hyps));
      assert.ok(p.f1 >= 0 && p.f1 <= 1);
      visited.push(p.step);
    }
    assert.deepEqual(visited, chosenAt, "the replay's points are the steps where the person acted");
    assert.equal(await page.isDisabled("#replay-next"), true, "Next stops at the last point");
    await page.click("#replay-prev");
    await page.waitForFunction((i) => document.querySelector("#seat-replay")?.dataset.index === String(i), chosenAt.length - 2, { timeout: WAIT });
    // Once told, the episode cannot be stepped back into.
    assert.equal(await page.isDisabled("#step-back"), true, "no Step back after the reveal");
    assert.equal(await page.isDisabled("#export"), true, "no recording (it holds the episode file) from the helper seat");
    // Back to the main agent's seat: the goal is there again.
    await page.click("#role-main");
    await page.waitForFunction(() => document.body.dataset.role === "main" && (document.querySelector("#goal-text")?.textContent ?? "").trim() !== "", null, { timeout: WAIT });
  } finally {
    await close();
  }
});

test("role=helper in a link opens the helper seat; a bad role is named in the notice", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: `/?apartment=3&task=put_fridge&seed=2&role=helper` });
  try {
    await page.waitForFunction(() => document.body.dataset.role === "helper" && /\/seat$/.test(document.body.dataset.episode ?? ""), null, { timeout: WAIT });
    assert.equal(await page.isVisible("#seat-card"), true);
    assert.equal(await page.isVisible("#task-card"), false);
    assert.equal(await page.isVisible("#belief"), false);
    await page.goto(new URL("/?role=boss", page.url()).href);
    await ready(page);
    assert.match(await page.textContent("#notice"), /role=boss is not a seat \(main or helper\); you play the main agent/);
    assert.equal(await page.evaluate(() => document.body.dataset.role), "main");
  } finally {
    await close();
  }
});

test("the guess box names a guess it refuses, and a step back drops the guesses given after it", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: `/?apartment=${EP.apartment}&task=${EP.task}&seed=${EP.seed}&role=helper` });
  try {
    const turn = async (after) =>
      page.waitForFunction((s) => !document.querySelector("#wait").disabled && Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, after, { timeout: WAIT, polling: 50 });
    await turn(1);
    // A guess with no predicate: not kept, and the box says why (in Rust's words).
    await page.click("#seat-guess [data-act=remove]");
    assert.equal(await page.locator("#seat-guess .guess-row").count(), 0);
    await page.click("#seat-guess [data-act=save]");
    await page.waitForFunction(() => (document.querySelector("#seat-guess .guess-error")?.textContent ?? "") !== "", null, { timeout: WAIT });
    assert.match(await page.textContent("#seat-guess .guess-error"), /^This guess was not saved: a guess names at least one predicate$/);
    assert.equal(await page.locator("#seat-guess .guess-saved li").count(), 0);
    // Two rows, saved at step 2; then a wait, a guess at step 3, a wait.
    await page.click("#seat-guess [data-act=add]");
    await page.click("#seat-guess [data-act=add]");
    assert.equal(await page.locator("#seat-guess .guess-row").count(), 2);
    const save = async (n) => {
      await page.click("#seat-guess [data-act=save]");
      await page.waitForFunction((n) => document.querySelectorAll("#seat-guess .guess-saved li").length === n, n, { timeout: WAIT });
    };
    await save(1);
    assert.equal(await page.textContent("#seat-guess .guess-error"), "", "the refusal is gone once a guess is saved");
    await page.keyboard.press("w");
    await turn(2);
    await save(2);
    await page.keyboard.press("w");
    await turn(3);
    const steps = () => page.$$eval("#seat-guess .guess-saved li", (lis) => lis.map((li) => Number(li.dataset.step)));
    assert.deepEqual(await steps(), [2, 3]);
    assert.match((await page.$$eval("#seat-guess .guess-saved li", (lis) => lis.map((li) => li.textContent)))[0], /^Step 2: 1 \S.* (on|in) the .+; 1 .+$/);
    // Back to step 3: the guess given at step 3 stays; back to step 2: it goes, the one at 2 stays.
    await page.click("#step-back");
    await page.waitForFunction(() => /Step 3\b/.test(document.querySelector("#step")?.textContent ?? ""), null, { timeout: WAIT });
    assert.deepEqual(await steps(), [2, 3]);
    await page.click("#step-back");
    await page.waitForFunction(() => /Step 2\b/.test(document.querySelector("#step")?.textContent ?? ""), null, { timeout: WAIT });
    await page.waitForFunction(() => document.querySelectorAll("#seat-guess .guess-saved li").length === 1, null, { timeout: WAIT });
    assert.deepEqual(await steps(), [2]);
  } finally {
    await close();
  }
});
