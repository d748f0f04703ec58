// Guided lessons (/lessons/): every lesson in www/lessons/index.json plays to its end in
// the built page: each part replays the recording to its step (the worker checks every
// state hash), says its sentence and highlights its zone of the belief panel; the last part
// asks the "your turn" question, whose right answer the panel shows (the lesson's `check`).
//
//   node --test e2e/lessons.test.mjs
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { openDemo, WAIT } from "./harness.mjs";

const LESSONS = path.join(path.dirname(fileURLToPath(import.meta.url)), "..", "www", "lessons");
const index = JSON.parse(await readFile(path.join(LESSONS, "index.json"), "utf8"));
const ZONE = { posterior: "#hl-posterior", chosen: "#hl-chosen", particles: "#hl-particles", log: "#hl-log" };

const waitPart = (page, i) => page.waitForFunction((i) => window.nopaLessonPart === i, i, { timeout: WAIT });

for (const { id } of index.lessons) {
  test(`lesson ${id} plays to its end and its question is answered from the panel`, { timeout: 5 * 60_000 }, async () => {
    const lesson = JSON.parse(await readFile(path.join(LESSONS, `${id}.json`), "utf8"));
    const { page, close } = await openDemo({ pathname: `/lessons/?lesson=${id}` });
    try {
      await waitPart(page, 0);
      assert.equal(await page.textContent("#lesson-title"), lesson.title);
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
      }
      assert.equal(await page.isDisabled("#lesson-next"), true, "the last part");
      // The panel shows what the right answer says.
      const q = lesson.question;
      const shown = await page.textContent(q.check.selector);
      assert.ok(shown.includes(q.check.contains), `${q.check.selector} says "${q.check.contains}": ${shown}`);
      const wrong = q.choices.findIndex((_, k) => k !== q.answer);
      await page.click(`#quiz-choices button[data-index="${wrong}"]`);
      assert.match(await page.textContent("#quiz-result"), /^Not quite/);
      await page.click(`#quiz-choices button[data-index="${q.answer}"]`);
      assert.match(await page.textContent("#quiz-result"), /^Right\./);
      // Back goes to the part before.
      if (lesson.parts.length > 1) {
        await page.click("#lesson-back");
        await waitPart(page, lesson.parts.length - 2);
        assert.equal(await page.textContent("#lesson-say"), lesson.parts.at(-2).text);
      }
    } finally {
      await close();
    }
  });
}
