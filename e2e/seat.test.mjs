// The demo's helper seat (role=helper): a person-like script plays the helper by clicking
// and pressing W, beside the planner as the main agent, to the end of an episode. At every
// step the page holds nothing of the goal (its text, its parts, its counts); the end card
// then reveals it and sets the person's steps against the main agent alone and NOPA on the
// same episode and seed, which must be `owah run`'s lengths.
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

/** What of the goal is in the page now: any of `words` in its markup, a goal checklist item, a count. */
async function goalLeaks(page, words) {
  return page.evaluate((words) => {
    const html = document.documentElement.outerHTML;
    const found = words.filter((w) => html.includes(w));
    if (document.querySelector("[data-need], [data-have], #goal li")) found.push("a goal checklist item");
    if ((document.querySelector("#goal-text")?.textContent ?? "").trim()) found.push("the goal text");
    return found;
  }, words);
}

test("a person plays the helper seat to the end; the page never holds the goal; the end card matches owah run", { timeout: 10 * 60_000 }, async () => {
  const alone = owahLength("none");
  const nopa = owahLength("nopa");
  const { page, close } = await openDemo({ pathname: `/?apartment=${EP.apartment}&task=${EP.task}&seed=${EP.seed}` });
  try {
    await ready(page);
    const words = await goalWords(page);
    assert.ok(words.length >= 2, `the main seat shows the goal (${words})`);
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
    for (let turn = 0; turn < 400; turn++) {
      // The page's reply: the world waits for the helper (Wait enabled), or the episode is over.
      await page.waitForFunction(() => !document.querySelector("#wait").disabled || !document.querySelector("#seat-end").hidden, null, { timeout: WAIT, polling: 50 });
      const step = await stepNow(page);
      assert.ok(step > lastStep || turn === 0, `the world moved on (step ${step})`);
      lastStep = step;
      // The end card reveals the goal: that is the one place it may be.
      if (!(await page.isHidden("#seat-end"))) break;
      assert.deepEqual(await goalLeaks(page, words), [], `nothing of the goal at step ${step}`);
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
          // A walk goes on by itself: wait for the page to give the turn back.
          await page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s || !document.querySelector("#seat-end").hidden, step, { timeout: WAIT, polling: 50 });
          continue;
        }
        await page.keyboard.press("Escape");
      }
      await page.keyboard.press("w");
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
