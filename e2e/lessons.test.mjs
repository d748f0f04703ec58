// Guided lessons (/lessons/): every lesson in www/lessons/index.json plays to its end in
// the built page: each part replays the recording to its step (the worker checks every
// state hash), says its sentence, highlights its zone of the belief panel and passes every
// check of its text against what the page shows; the last part asks the "your turn"
// question and, where there is one, the exercise, whose answer the page computes in the
// worker. Also: a lesson loaded at run time (?src=), the notices for bad ones, a lesson
// whose text claims a wrong count, "Open this step in the demo", the demo's own link with
// its position, the helper seat's link with the helper's actions, a lesson that hides the
// goal in its first parts (nothing of it in the page there; their links open the helper
// seat), the worksheet in print, and the zone on screen with the text on a phone.
//
//   node --test e2e/lessons.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { assertClean, launch, lcg, newPage, openDemo, ready, serveDist, stepNow, WAIT } from "./harness.mjs";

const LESSONS = path.join(path.dirname(fileURLToPath(import.meta.url)), "..", "www", "lessons");
const index = JSON.parse(await readFile(path.join(LESSONS, "index.json"), "utf8"));
const ZONE = { posterior: "#hl-posterior", chosen: "#hl-chosen", particles: "#hl-particles", log: "#hl-log", f1: "#hl-f1" };
const readLesson = async (id) => JSON.parse(await readFile(path.join(LESSONS, `${id}.json`), "utf8"));
const readRecording = async (l) => JSON.parse(await readFile(path.join(LESSONS, l.recording), "utf8"));

const waitPart = (page, i) => page.waitForFunction((i) => window.nopaLessonPart === i, i, { timeout: WAIT });
const failedOrLoaded = (page) => page.waitForFunction(() => window.nopaLessonPart !== undefined || !document.querySelector("#lesson-error").hidden, null, { timeout: WAIT });

/** The part's checks as the page evaluated them: there are some, and every one holds. */
async function checksHold(page, label) {
  const results = await page.evaluate(() => window.nopaLessonChecks);
  assert.ok(results.length > 0, `${label} has checks`);
  assert.deepEqual(results.filter((r) => !r.ok), [], `${label}: every check holds`);
  assert.equal(await page.isVisible("#lesson-check-failed"), false, `${label} shows no failed check`);
}

/** The demo's step and state hash once the page (opened by a link) has drawn its episode. */
async function demoAt(page) {
  await page.waitForFunction(() => window.nopaReady === true, null, { timeout: WAIT });
  return { step: await stepNow(page), hash: (await page.textContent("#hash")).trim(), position: await page.evaluate(() => document.body.dataset.position ?? null) };
}

for (const { id } of index.lessons) {
  test(`lesson ${id} plays to its end, every part's text holds on the page, its question is answered from the panel`, { timeout: 5 * 60_000 }, async (t) => {
    const lesson = await readLesson(id);
    const rec = await readRecording(lesson);
    const { page, close } = await openDemo({ pathname: `/lessons/?lesson=${id}` });
    try {
      await waitPart(page, 0);
      assert.equal(await page.textContent("#lesson-title"), lesson.title);
      // The recording's settings are named, with a link that opens them in the demo.
      const settingsLink = new URL(await page.getAttribute("#lesson-settings-open", "href"));
      for (const [k, v] of Object.entries({ apartment: rec.apartment, task: rec.task, seed: rec.seed, helper: rec.helper })) assert.equal(settingsLink.searchParams.get(k), String(v), `settings link ${k}`);
      for (const [i, part] of lesson.parts.entries()) {
        if (i > 0) {
          await page.click("#lesson-next");
          await waitPart(page, i);
        }
        assert.equal(await page.textContent("#lesson-say"), part.text);
        assert.equal(await page.textContent("#lesson-step"), `Step ${part.step}`);
        const lit = await page.$$eval(".hl-focus", (els) => els.map((e) => `#${e.id}`));
        assert.deepEqual(lit, part.highlight ? [ZONE[part.highlight]] : [], `part ${i + 1} highlights ${part.highlight}`);
        assert.equal(await page.isVisible("#quiz"), i === lesson.parts.length - 1);
        await checksHold(page, `${id} part ${i + 1}`);
        // "Open this step in the demo": the recording's actions up to the part's step and the hash there.
        const open = new URL(await page.getAttribute("#lesson-open", "href"));
        const [n, hash] = new URLSearchParams(open.hash.slice(1)).get("at").split(".");
        assert.equal(Number(n), part.step);
        if (part.step > 0) assert.equal(hash, rec.steps[part.step - 1].hash, `part ${i + 1}'s link names the recording's hash at step ${part.step}`);
      }
      assert.equal(await page.isDisabled("#lesson-next"), true, "the last part");
      const q = lesson.question;
      const wrong = q.choices.findIndex((_, k) => k !== q.answer);
      await page.click(`#quiz-choices button[data-index="${wrong}"]`);
      assert.match(await page.textContent("#quiz-result"), /^Not quite/);
      await page.click(`#quiz-choices button[data-index="${q.answer}"]`);
      assert.match(await page.textContent("#quiz-result"), /^Right\./);
      assert.equal(await page.isVisible("#exercise"), Boolean(lesson.exercise));
      if (lesson.exercise) {
        // Step 0 never answers an exercise (each asks for something the helper does).
        await page.fill("#exercise-answer", "0");
        await page.click("#exercise-check");
        await page.waitForFunction(() => document.querySelector("#exercise-result").dataset.answered !== undefined, null, { timeout: WAIT });
        assert.match(await page.textContent("#exercise-result"), /^Not quite: step 0 is not it/);
        // The right answer, found as a student would: open the exercise's link in the demo and play.
        const n = await exerciseInDemo(page, lesson.exercise);
        t.diagnostic(`${id}: the exercise's answer, found in the demo, is step ${n}`);
        await page.fill("#exercise-answer", String(n));
        await page.click("#exercise-check");
        await page.waitForFunction(() => document.querySelector("#exercise-result").dataset.answered === "true", null, { timeout: WAIT });
        assert.match(await page.textContent("#exercise-result"), new RegExp(`^Right: step ${n}\\.`));
      }
      // Back goes to the part before.
      if (lesson.parts.length > 1) {
        await page.click("#lesson-back");
        await waitPart(page, lesson.parts.length - 2);
        assert.equal(await page.textContent("#lesson-say"), lesson.parts.at(-2).text);
      }
      // The teacher notes are there on demand.
      assert.equal(await page.isVisible("#teacher"), Boolean(lesson.teacher));
      assert.ok(lesson.teacher, `${id} has teacher notes`);
      assert.equal(await page.isVisible("#teacher-body"), false, "closed until asked for");
      await page.click("#teacher summary");
      assert.ok((await page.textContent("#teacher-body")).includes(lesson.teacher.answers[0]));
    } finally {
      await close();
    }
  });
}

/**
 * Opens the exercise's demo link next to the lesson (Watch mode, the exercise's settings)
 * and steps until the demo shows what the exercise asks for; resolves with that step. An
 * exercise of the helper seat is played there (waiting at every turn) to its end card,
 * which gives the step at which NOPA finished the task.
 */
async function exerciseInDemo(lessonPage, ex) {
  const href = await lessonPage.getAttribute("#exercise-open", "href");
  const u = new URL(href);
  if (ex.seat) return seatExercise(lessonPage, href, ex);
  assert.equal(u.searchParams.get("mode"), "watch");
  for (const [k, v] of Object.entries(ex.options)) assert.equal(u.searchParams.get(k), typeof v === "boolean" ? (v ? "1" : "0") : String(v));
  const demo = await newPage(lessonPage.context());
  try {
    await demo.goto(href);
    await demo.waitForFunction(() => window.nopaReady === true, null, { timeout: WAIT });
    assert.equal(await demo.isVisible("#notice"), false, "every value of the exercise's link is used");
    // What the demo shows: the F1 caption's value, or the success dialog.
    assert.ok(["f1", "done"].includes(ex.until.count), `the test reads ${ex.until.count} in the demo`);
    const reached = (c) => {
      const n = { f1: () => Number(document.querySelector("#f1-caption").dataset.last || 0), done: () => (document.querySelector("#success").open ? 1 : 0) }[c.count]();
      const [a, b] = c.count === "f1" ? [Math.round(n * 100), Math.round((c.atLeast ?? c.atMost ?? c.equals) * 100)] : [n, c.atLeast ?? c.atMost ?? c.equals];
      return c.atLeast !== undefined ? a >= b : c.atMost !== undefined ? a <= b : a === b;
    };
    for (;;) {
      if (await demo.evaluate(reached, ex.until)) return await stepNow(demo);
      assert.equal(await demo.isDisabled("#watch-step"), false, `the episode ended before ${JSON.stringify(ex.until)}`);
      const s0 = await stepNow(demo);
      await demo.click("#watch-step");
      await demo.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step").textContent)?.[1]) > s, s0, { timeout: WAIT });
    }
  } finally {
    await demo.close();
  }
}

/** The seat exercise: the link opens the helper seat; a helper who only waits plays it to the end card, which names NOPA's steps. */
async function seatExercise(lessonPage, href, ex) {
  const u = new URL(href);
  assert.equal(u.searchParams.get("role"), "helper");
  assert.equal(u.searchParams.get("mode"), "play");
  assert.deepEqual(ex.until, { count: "done", equals: 1 }, "the end card tells when NOPA got the task done");
  const demo = await newPage(lessonPage.context());
  try {
    await demo.goto(href);
    await demo.waitForFunction(() => document.body.dataset.role === "helper" && /\/seat$/.test(document.body.dataset.episode ?? ""), null, { timeout: WAIT });
    assert.equal(await demo.isVisible("#notice"), false, "every value of the exercise's link is used");
    for (let turn = 0; turn < 400; turn++) {
      await demo.waitForFunction(() => !document.querySelector("#wait").disabled || !document.querySelector("#seat-end").hidden, null, { timeout: WAIT, polling: 50 });
      if (!(await demo.isHidden("#seat-end"))) break;
      const s = await stepNow(demo);
      await demo.keyboard.press("w");
      await demo.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s || !document.querySelector("#seat-end").hidden, s, { timeout: WAIT, polling: 50 });
    }
    await demo.waitForFunction(() => document.querySelector("#seat-end")?.dataset.nopa !== undefined, null, { timeout: WAIT });
    return Number(await demo.$eval("#seat-end", (e) => e.dataset.nopa));
  } finally {
    await demo.close();
  }
}

/** Everything of an episode's goal the main seat's page shows: its text and its parts' texts. */
async function goalWordsOf(context, base, pathname) {
  const page = await newPage(context);
  try {
    await page.goto(new URL(pathname, base).href);
    await ready(page);
    return page.evaluate(() => [document.querySelector("#goal-text")?.textContent ?? "", ...[...document.querySelectorAll("#goal li")].map((li) => li.dataset.text ?? "")].filter((t) => t.trim()));
  } finally {
    await page.close();
  }
}

/** A server of dist/ that also serves `files` ({ "/lessons/x.json": text }). */
const extra = (files) => ({
  handle: (req, res) => {
    const body = files[new URL(req.url, "http://x").pathname];
    if (body === undefined) return false;
    res.writeHead(200, { "content-type": "application/json" });
    res.end(body);
    return true;
  },
});

test("a lesson added at run time (?src=) plays under the service worker, and one whose text claims a wrong count shows the failed check", { timeout: 4 * 60_000 }, async () => {
  const lesson = await readLesson("goal-proposals");
  // The same lesson from another folder, its recording next to it; its second part claims a plate too many.
  const wrong = structuredClone(lesson);
  const claim = wrong.parts[2].checks.find((c) => c.count === "on");
  assert.ok(claim, "goal-proposals part 3 counts objects on a piece of furniture");
  claim.equals += 1;
  const server = await serveDist(
    extra({
      "/mine/right.json": JSON.stringify(lesson),
      "/mine/wrong.json": JSON.stringify(wrong),
      [`/mine/${lesson.recording}`]: await readFile(path.join(LESSONS, lesson.recording), "utf8"),
    }),
  );
  // With the site's service worker in control: a file it did not precache goes to the network.
  const context = await launch({ serviceWorkers: "allow" });
  try {
    const page = await newPage(context);
    await page.goto(new URL("/lessons/", server.url).href);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.goto(new URL("/lessons/?src=/mine/right.json", server.url).href);
    await waitPart(page, 0);
    assert.ok(await page.evaluate(() => navigator.serviceWorker.controller !== null), "the service worker serves the page");
    assert.equal(await page.textContent("#lesson-title"), lesson.title);
    await checksHold(page, "the runtime lesson's part 1");
    await page.goto(new URL("/lessons/?src=/mine/wrong.json", server.url).href);
    await waitPart(page, 0);
    await page.click("#lesson-next");
    await waitPart(page, 1);
    await page.click("#lesson-next");
    await waitPart(page, 2);
    const results = await page.evaluate(() => window.nopaLessonChecks);
    assert.equal(results.filter((r) => !r.ok).length, 1, "the wrong count fails, the others hold");
    assert.ok(await page.isVisible("#lesson-check-failed"));
    const notice = await page.textContent("#lesson-check-failed");
    assert.match(notice, new RegExp(`it says ${claim.equals} × ${claim.object} on the ${claim.place}, the page shows ${claim.equals - 1} × ${claim.object}`));
    assertClean(page);
  } finally {
    await context.close();
    await server.close();
  }
});

test("a bad src= gets a notice naming what is wrong", { timeout: 3 * 60_000 }, async () => {
  const server = await serveDist(extra({ "/mine/bad.json": JSON.stringify({ title: "T", recording: "x.json", parts: [{ step: 1, text: "t", checks: [{ count: "plates", equals: 3 }] }] }) }));
  const context = await launch();
  try {
    const page = await newPage(context);
    const cases = [
      ["https://lessons.example/x.json", /src=https:\/\/lessons\.example\/x\.json is on another site \(https:\/\/lessons\.example\); a lesson must come from this site/],
      ["/mine/none.json", /\/mine\/none\.json could not be loaded \(HTTP 404/],
      ["/mine/bad.json", /\/mine\/bad\.json: part 1, check 1: count "plates" is not one of alive/],
    ];
    for (const [src, want] of cases) {
      await page.goto(new URL(`/lessons/?src=${encodeURIComponent(src)}`, server.url).href);
      await failedOrLoaded(page);
      assert.ok(await page.isVisible("#lesson-error"), `${src} is refused`);
      assert.match(await page.textContent("#lesson-error"), want);
    }
    assert.deepEqual(context.nopaExternal, [], "the other site was never asked");
  } finally {
    await context.close();
    await server.close();
  }
});

test("Open this step in the demo reopens the demo at the part's step with the recording's hash", { timeout: 4 * 60_000 }, async () => {
  const lesson = await readLesson("put-back");
  const rec = await readRecording(lesson);
  const last = lesson.parts.length - 1;
  const { page, close } = await openDemo({ pathname: `/lessons/?lesson=put-back` });
  try {
    for (let i = 0; i <= last; i++) {
      if (i > 0) await page.click("#lesson-next");
      await waitPart(page, i);
    }
    const step = lesson.parts[last].step;
    await page.click("#lesson-open");
    const at = await demoAt(page);
    assert.deepEqual(at, { step, hash: rec.steps[step - 1].hash, position: "replayed" });
    assert.equal(await page.isVisible("#notice"), false, "no notice: everything in the link was used");
  } finally {
    await close();
  }
});

test("the demo's Copy link carries the position: step 30 of a watched episode and a whole 250-step one reopen with the same hash", { timeout: 5 * 60_000 }, async (t) => {
  const { page, context, url, close } = await openDemo({ pathname: "/?apartment=0&task=setup_table&seed=1&helper=nopa&mode=watch" });
  try {
    await page.waitForFunction(() => window.nopaReady === true, null, { timeout: WAIT });
    for (let s = 1; s <= 30; s++) {
      await page.click("#watch-step");
      await page.waitForFunction((s) => document.querySelector("#step").textContent.startsWith(`Step ${s}`), s, { timeout: WAIT });
    }
    const hash30 = (await page.textContent("#hash")).trim();
    const link30 = await copiedLink(page);
    assert.match(new URL(link30).hash, /^#at=30\.[0-9a-f]{16}\./);
    const other = await newPage(context);
    await other.goto(link30);
    assert.deepEqual(await demoAt(other), { step: 30, hash: hash30, position: "replayed" });
    // A link whose position does not replay (one hash digit changed) says so and starts at step 0.
    const bent = link30.replace(/#at=30\.(.)/, (_, c) => `#at=30.${c === "0" ? "1" : "0"}`);
    const bad = await newPage(context);
    await bad.goto(bent);
    assert.deepEqual((await demoAt(bad)).step, 0);
    assert.match(await bad.textContent("#notice"), /The position in the link did not replay \(after 30 steps the state hash is [0-9a-f]{16}, the link's is/);
    // One that does not read is named too, also when pasted into the open demo (only the fragment changes: no reload).
    await bad.goto(link30.replace(/#at=.*$/, "#at=30.c2ddc48c"));
    await bad.waitForFunction(() => /is not a state hash/.test(document.querySelector("#notice").textContent), null, { timeout: WAIT });
    assert.equal(await stepNow(bad), 0);
    assert.match(await bad.textContent("#notice"), /position: "c2ddc48c" is not a state hash \(16 hex digits\); the episode starts from step 0/);
    await bad.close();

    // 250 steps (the episode's limit): the main agent walks between two rooms with no helper,
    // played in the page's worker, imported as a recording, then linked.
    const json = await page.evaluate(async () => {
      const nw = window.nopaClient;
      const g = await nw.main.create(0, "setup_table", 1, "none", {});
      const rooms = g.lastView.apartment.rooms.map((_, i) => i);
      let r = 0;
      let step = 0;
      while (step < 250) {
        r = (r + 1) % rooms.length;
        const t = await g.exchange([{ kind: "choose", action: { type: "walktowards", target: { room: rooms[r] } } }], true);
        if (t.applied[0].ok === false || !t.record) continue;
        step = t.view.step;
        for (let k = 0; k < 40 && t.view.busy && step < 250; k++) step = (await g.exchange([], true)).view.step;
      }
      return g.recordingJson();
    });
    const recording = JSON.parse(json);
    assert.equal(recording.steps.length, 250);
    await page.setInputFiles("#import", { name: "walks.json", mimeType: "application/json", buffer: Buffer.from(json) });
    await page.waitForFunction(() => /Imported walks\.json/.test(document.querySelector("#status").textContent), null, { timeout: WAIT });
    const link250 = await copiedLink(page);
    assert.ok(link250.length < 2000, `the 250-step link is ${link250.length} characters`);
    t.diagnostic(`the 250-step link: ${link250.length} characters, its fragment ${new URL(link250).hash.length}`);
    const again = await newPage(context);
    await again.goto(link250);
    assert.deepEqual(await demoAt(again), { step: 250, hash: recording.steps[249].hash, position: "replayed" });
    assert.ok(link250.startsWith(url));
    assertClean(other);
    assertClean(again);
  } finally {
    await close();
  }
});

test("the helper seat's Copy link carries the helper's actions: a person's step ~30 reopens in the seat with the same hash; a changed digit gives the notice", { timeout: 6 * 60_000 }, async (t) => {
  const pathname = "/?apartment=0&task=setup_table&seed=3&role=helper";
  const { page, context, url, close } = await openDemo({ pathname });
  const words = await goalWordsOf(context, url, "/?apartment=0&task=setup_table&seed=3");
  assert.ok(words.length >= 2, `the main seat shows the goal (${words})`);
  const leaks = (p) => p.evaluate((words) => words.filter((w) => document.documentElement.outerHTML.includes(w)), words);
  const seated = (p) => p.waitForFunction(() => document.body.dataset.role === "helper" && /\/seat$/.test(document.body.dataset.episode ?? ""), null, { timeout: WAIT });
  /** The world waits for the helper: its turn (Wait can be pressed). */
  const myTurn = (p) => p.waitForFunction(() => !document.querySelector("#wait").disabled, null, { timeout: WAIT, polling: 50 });
  try {
    await seated(page);
    // A person: mostly waiting, now and then doing something to an object, until step 30 or so.
    const rnd = lcg(11);
    let acted = 0;
    for (let turn = 0; turn < 200; turn++) {
      await myTurn(page);
      const step = await stepNow(page);
      if (step >= 30) break;
      const moved = (s) => page.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, s, { timeout: WAIT, polling: 50 });
      if (step >= 2 && rnd() < 0.35) {
        const objs = await page.$$("#plan [data-kind=object]");
        await objs[Math.floor(rnd() * objs.length)].click();
        await page.waitForSelector("#menu:not([hidden])", { timeout: WAIT });
        const choice = page.locator("#menu button[role=menuitem]:not(.extra):not(.cancel)").first();
        if (await choice.count()) {
          await choice.click();
          acted += 1;
          await moved(step);
          continue;
        }
        await page.keyboard.press("Escape");
      }
      await page.keyboard.press("w");
      await moved(step);
    }
    assert.ok(acted >= 2, `the person did things besides waiting (${acted})`);
    const at = await stepNow(page);
    assert.ok(at >= 30 && at < 60, `stopped at step ${at}`);
    const hash = (await page.textContent("#hash")).trim();
    const link = await copiedLink(page);
    const u = new URL(link);
    assert.equal(u.searchParams.get("role"), "helper");
    const frag = new URLSearchParams(u.hash.slice(1)).get("at");
    assert.ok(frag.startsWith(`${at}.${hash}.`), `the link names step ${at} and its hash: ${frag}`);
    // The helper's actions: the warm-up's two waits first, and things the person did (not only waits).
    assert.match(frag, /^\d+\.[0-9a-f]{16}\.n\*\d+/);
    assert.ok(frag.split(".").slice(2).some((tok) => !tok.startsWith("n")), `the person's actions are in it: ${frag}`);
    t.diagnostic(`the seat's link at step ${at}: ${frag.length} characters of position`);
    const other = await newPage(context);
    await other.goto(link);
    await seated(other);
    await myTurn(other);
    assert.deepEqual(await demoAt(other), { step: at, hash, position: "replayed" });
    assert.equal(await other.isVisible("#notice"), false, "no notice: everything in the link was used");
    assert.deepEqual(await leaks(other), [], "nothing of the goal in the reopened seat");
    // The person plays on from there.
    await other.keyboard.press("w");
    await other.waitForFunction((s) => Number(/Step (\d+)/.exec(document.querySelector("#step")?.textContent ?? "")?.[1]) > s, at, { timeout: WAIT, polling: 50 });
    // One hash digit changed: the notice, and the seat from step 0.
    const bent = link.replace(/#at=(\d+)\.(.)/, (_, n, c) => `#at=${n}.${c === "0" ? "1" : "0"}`);
    const bad = await newPage(context);
    await bad.goto(bent);
    await seated(bad);
    // From step 0: the warm-up's two steps play by themselves, then it is the helper's first turn.
    await myTurn(bad);
    assert.equal((await demoAt(bad)).step, 2);
    assert.equal(await bad.evaluate(() => document.body.dataset.position), "failed");
    assert.match(await bad.textContent("#notice"), new RegExp(`The position in the link did not replay \\(after ${at} steps the state hash is [0-9a-f]{16}, the link's is [0-9a-f]{16}\\); the episode starts from step 0`));
    assertClean(other);
    assertClean(bad);
  } finally {
    await close();
  }
});

test("You are the helper: while a part hides the goal the page holds nothing of it, and its link opens the helper seat at that step", { timeout: 5 * 60_000 }, async () => {
  const lesson = await readLesson("you-are-the-helper");
  const rec = await readRecording(lesson);
  const hidden = lesson.parts.flatMap((p, i) => (p.goalHidden ? [i] : []));
  assert.ok(hidden.length >= 2 && hidden[0] === 0, "the lesson opens with parts that hide the goal");
  const { page, context, url, close } = await openDemo({ pathname: "/lessons/?lesson=you-are-the-helper" });
  try {
    const words = await goalWordsOf(context, url, `/?apartment=${rec.apartment}&task=${rec.task}&seed=${rec.seed}&helper=${rec.helper}`);
    assert.ok(words.length >= 2, `the demo's main seat shows the goal (${words})`);
    /** What of the goal, or of NOPA's belief about it, the lesson page holds now. */
    const held = () =>
      page.evaluate(({ words, question }) => {
        const html = document.documentElement.outerHTML;
        const found = words.filter((w) => html.includes(w));
        // The question names a part of the goal (which objects, where): held back too.
        if (html.includes(question.slice(0, 60))) found.push("the question's text");
        for (const sel of ["#posterior li", "#particles li", "#chosen *", "#f1-chart path, #f1-chart circle, #f1-chart polyline", "#quiz-choices button", "#sheet-choices li"]) if (document.querySelector(sel)) found.push(sel);
        if (/Helper /.test(document.querySelector("#events")?.textContent ?? "")) found.push("the helper's log");
        if (!document.querySelector("#belief").hidden) found.push("the belief panel is shown");
        return found;
      }, { words, question: lesson.question.text });
    for (let i = 0; i < lesson.parts.length; i++) {
      if (i > 0) await page.click("#lesson-next");
      await waitPart(page, i);
      if (lesson.parts[i].goalHidden) {
        assert.deepEqual(await held(), [], `part ${i + 1} (step ${lesson.parts[i].step}) holds nothing of the goal`);
        assert.equal(await page.textContent("#lesson-open"), "Open this step in the demo as the helper");
      } else {
        // The parts after show NOPA's belief: what the hidden ones had not.
        const shown = await held();
        assert.ok(shown.includes("#posterior li") && shown.includes("the belief panel is shown"), `part ${i + 1} shows the belief (${shown})`);
      }
    }
    // The last hidden part's link: the seat at its step with the recording's hash (NOPA's actions, played as the helper's).
    const last = hidden.at(-1);
    for (let i = lesson.parts.length - 1; i > last; i--) {
      await page.click("#lesson-back");
      await waitPart(page, i - 1);
    }
    const step = lesson.parts[last].step;
    const open = new URL(await page.getAttribute("#lesson-open", "href"));
    assert.equal(open.searchParams.get("role"), "helper");
    await page.click("#lesson-open");
    await page.waitForFunction(() => document.body.dataset.role === "helper" && /\/seat$/.test(document.body.dataset.episode ?? ""), null, { timeout: WAIT });
    await page.waitForFunction(() => !document.querySelector("#wait").disabled, null, { timeout: WAIT, polling: 50 });
    assert.deepEqual(await demoAt(page), { step, hash: rec.steps[step - 1].hash, position: "replayed" });
    assert.equal(await page.isVisible("#notice"), false, "no notice: everything in the link was used");
    assert.deepEqual(await page.evaluate((words) => words.filter((w) => document.documentElement.outerHTML.includes(w)), words), [], "nothing of the goal in the seat");
  } finally {
    await close();
  }
});

/** Clicks Copy link and reads the link (the clipboard, or the field shown without one). */
async function copiedLink(page) {
  await page.evaluate(() => (document.querySelector("#link-note").textContent = ""));
  await page.click("#copy-link");
  await page.waitForFunction(() => document.querySelector("#link-note").textContent !== "", null, { timeout: WAIT });
  return page.inputValue("#link-field");
}

test("print: one worksheet page per lesson, without the panel or the buttons", { timeout: 3 * 60_000 }, async () => {
  const { page, close } = await openDemo({ pathname: "/lessons/?lesson=put-back" });
  try {
    const lesson = await readLesson("put-back");
    await waitPart(page, 0);
    await page.emulateMedia({ media: "print" });
    for (const sel of ["#belief", "#plan-box", "#lesson-next", "#quiz", "#teacher", "#lesson-open"]) assert.equal(await page.isVisible(sel), false, `${sel} is not printed`);
    for (const sel of ["#lesson-title", "#lesson-intro", "#worksheet", "#sheet-q"]) assert.equal(await page.isVisible(sel), true, `${sel} is printed`);
    assert.deepEqual(await page.$$eval("#sheet-parts li", (els) => els.map((e) => e.textContent)), lesson.parts.map((p) => `Step ${p.step}: ${p.text}`));
    const pdf = await page.pdf({ format: "A4" });
    const pages = (pdf.toString("latin1").match(/\/Type\s*\/Page[^s]/g) ?? []).length;
    assert.equal(pages, 1, "one page");
  } finally {
    await close();
  }
});

test("on a phone the zone a part talks about is on screen with its text, and the question with its zone", { timeout: 4 * 60_000 }, async () => {
  const lesson = await readLesson("put-back");
  const { page, close } = await openDemo({ pathname: "/lessons/?lesson=put-back", viewport: { width: 390, height: 844 } });
  try {
    // On screen: inside the window and, for what is in the text card, not scrolled out of the card.
    const onScreen = (sel) =>
      page.$eval(sel, (e) => {
        const r = e.getBoundingClientRect();
        const card = document.querySelector("#lesson-card");
        const c = card.contains(e) ? card.getBoundingClientRect() : { top: 0, bottom: window.innerHeight };
        return r.height > 0 && r.top >= Math.max(0, c.top) - 1 && r.bottom <= Math.min(window.innerHeight, c.bottom) + 1;
      });
    const clear = () =>
      page.evaluate(() => {
        // The zone's top is under the text card, not hidden behind it.
        const z = document.querySelector(".hl-focus").getBoundingClientRect();
        const card = document.querySelector("#lesson-card").getBoundingClientRect();
        return z.top >= card.bottom - 2;
      });
    for (const [i, part] of lesson.parts.entries()) {
      if (i > 0) await page.click("#lesson-next");
      await waitPart(page, i);
      // The last part's card shows its question (below); the others their text.
      if (i < lesson.parts.length - 1) assert.ok(await onScreen("#lesson-say"), `part ${i + 1}: its text is on screen`);
      if (part.highlight) {
        assert.ok(await onScreen(".hl-focus"), `part ${i + 1}: ${part.highlight} is on screen`);
        assert.ok(await clear(), `part ${i + 1}: ${part.highlight} is not under the text`);
      }
    }
    assert.ok(await onScreen("#quiz-q"), "the question is on screen");
    assert.ok(await onScreen("#quiz-choices button:first-child"), "and its first answer");
    assert.ok(await onScreen(".hl-focus"), "with its zone");
  } finally {
    await close();
  }
});
