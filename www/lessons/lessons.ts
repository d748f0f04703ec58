// Guided lessons (/lessons/): a recorded episode shown step by step with a sentence of
// explanation per part and the belief panel highlighted where it matters, ending with a
// "your turn" question answered from the panel. Lessons are data: `index.json` lists
// them, `<id>.json` is one lesson (see docs/lessons.md), its `recording` an episode
// exported from the demo ("Export episode"). Each part replays the recording up to its
// step in the worker (every state hash is checked there), so what is shown is the real
// helper, not a picture of it. A part may hide the goal (`goalHidden`): it is shown as the
// helper seat sees the episode, and while it is shown the page holds nothing of the goal
// (no belief panel, no F1, no answers, no teacher notes); its demo link opens the seat.
import { BeliefPanel } from "../plan/belief";
import { byId } from "../core/dom";
import { F1Chart } from "../plan/f1chart";
import { Plan } from "../plan/plan";
import { capital, message } from "../core/text";
import type { HelperKind } from "../core/types";
import type { Meta } from "../core/meta";
import { NopaWorker, type MainGame } from "../worker/client";
import { registerOffline } from "../offline/register";
import { ZONES, checkLesson, countOf, evaluate, meets, type Check, type CheckResult, type Exercise, type Lesson, type Shown } from "./format";
import { demoHref, differingSettings, recordedPosition, recordingInfo, valueWords, type RecordingInfo, type Setting } from "./links";

const ui = {
  list: byId<HTMLOListElement>("lesson-list"),
  card: byId<HTMLElement>("lesson-card"),
  title: byId<HTMLElement>("lesson-title"),
  intro: byId<HTMLElement>("lesson-intro"),
  settings: byId<HTMLElement>("lesson-settings"),
  step: byId<HTMLElement>("lesson-step"),
  part: byId<HTMLElement>("lesson-part"),
  parts: byId<HTMLElement>("lesson-parts"),
  say: byId<HTMLElement>("lesson-say"),
  checkFailed: byId<HTMLElement>("lesson-check-failed"),
  checked: byId<HTMLElement>("lesson-checked"),
  open: byId<HTMLAnchorElement>("lesson-open"),
  back: byId<HTMLButtonElement>("lesson-back"),
  next: byId<HTMLButtonElement>("lesson-next"),
  quiz: byId<HTMLElement>("quiz"),
  quizQ: byId<HTMLElement>("quiz-q"),
  quizChoices: byId<HTMLElement>("quiz-choices"),
  quizResult: byId<HTMLElement>("quiz-result"),
  exercise: byId<HTMLElement>("exercise"),
  exerciseQ: byId<HTMLElement>("exercise-q"),
  exerciseOpen: byId<HTMLAnchorElement>("exercise-open"),
  exerciseForm: byId<HTMLFormElement>("exercise-form"),
  exerciseAnswer: byId<HTMLInputElement>("exercise-answer"),
  exerciseResult: byId<HTMLElement>("exercise-result"),
  teacher: byId<HTMLDetailsElement>("teacher"),
  teacherBody: byId<HTMLElement>("teacher-body"),
  beliefCard: byId<HTMLElement>("belief"),
  sheetParts: byId<HTMLOListElement>("sheet-parts"),
  sheetQ: byId<HTMLElement>("sheet-q"),
  sheetChoices: byId<HTMLUListElement>("sheet-choices"),
  sheetExercise: byId<HTMLElement>("sheet-exercise"),
  error: byId<HTMLElement>("lesson-error"),
  planBox: byId<HTMLElement>("plan-box"),
  youLast: byId<HTMLElement>("you-last"),
  helperLast: byId<HTMLElement>("helper-last"),
};

declare global {
  interface Window {
    /** Lesson part shown (0-based) once drawn, for tests. */
    nopaLessonPart?: number;
    /** The checks of the part shown, evaluated against the page, for tests. */
    nopaLessonChecks?: CheckResult[];
  }
}

const plan = new Plan(document.getElementById("plan") as unknown as SVGSVGElement);
plan.stepMs = 0;
// The lessons mark zones of the panel, so they keep their own markup of it.
const belief = new BeliefPanel(byId<HTMLElement>("belief"));
const f1Chart = new F1Chart(document.getElementById("f1-chart") as unknown as SVGSVGElement, byId<HTMLElement>("f1-caption"));
/** One column (phones, narrow windows): the text card stays on top and the zone it talks about is scrolled under it. */
const narrow = window.matchMedia("(max-width: 1100px)");

async function getJson<T>(url: URL | string, what: string): Promise<T> {
  let r: Response;
  try {
    r = await fetch(url);
  } catch (e) {
    throw new Error(`${what} could not be loaded (${message(e)})`);
  }
  if (!r.ok) throw new Error(`${what} could not be loaded (HTTP ${r.status} ${r.statusText})`);
  const text = await r.text();
  try {
    return JSON.parse(text) as T;
  } catch {
    throw new Error(`${what} is not JSON`);
  }
}

/**
 * Where the lesson file is: `?src=URL` (a lesson of this site added without a rebuild;
 * another origin is refused by name), else `?lesson=ID` of index.json, else its first.
 */
function lessonUrl(q: URLSearchParams, index: { lessons: { id: string }[] }): { url: URL; name: string; id: string | null } {
  const src = q.get("src");
  if (src !== null) {
    let url: URL;
    try {
      url = new URL(src, location.href);
    } catch {
      throw new Error(`src=${src} is not a URL`);
    }
    if (url.protocol !== "http:" && url.protocol !== "https:") throw new Error(`src=${src} is not an http(s) URL`);
    if (url.origin !== location.origin) throw new Error(`src=${src} is on another site (${url.origin}); a lesson must come from this site (${location.origin}), as a path such as /lessons/mine.json`);
    return { url, name: src, id: null };
  }
  const id = q.get("lesson") ?? index.lessons[0]?.id ?? "";
  if (!index.lessons.some((l) => l.id === id)) throw new Error(`lesson=${id} is not a lesson here; pick one above`);
  return { url: new URL(`./${encodeURIComponent(id)}.json`, location.href), name: `${id}.json`, id };
}

function li(text: string): HTMLLIElement {
  const e = document.createElement("li");
  e.textContent = text;
  return e;
}

/** The settings line: what the recording ran with that the demo does not, and a link with them. */
function showSettings(settings: Setting[], href: string): void {
  ui.settings.replaceChildren();
  const a = document.createElement("a");
  a.id = "lesson-settings-open";
  a.href = href;
  if (!settings.length) {
    ui.settings.append("Recorded with the demo's own settings. ");
    a.textContent = "Watch it in the demo";
  } else {
    const words = settings.map((s) => `${s.label} ${valueWords(s.value)} (demo: ${valueWords(s.demo)})`).join(", ");
    ui.settings.append(`Recorded with settings that are not the demo's: ${words}. `);
    a.textContent = "Open the demo with these settings";
  }
  ui.settings.append(a);
  ui.settings.hidden = false;
}

/** The first part that shows the goal's side (NOPA's belief), 1-based, for the notes withheld before it. */
function firstShown(l: Lesson): number {
  return l.parts.findIndex((p) => !p.goalHidden) + 1;
}

/** The teacher notes; while a part hides the goal (`open` false) only that they come later (their answers name it). */
function showTeacher(l: Lesson, open: boolean): void {
  const t = l.teacher;
  ui.teacher.hidden = !t;
  if (!t) return;
  const p = (text: string) => Object.assign(document.createElement("p"), { textContent: text });
  if (!open) {
    ui.teacherBody.replaceChildren(p(`These notes name the goal, which this part hides: they are shown from part ${firstShown(l)} on.`));
    return;
  }
  const h = (text: string) => Object.assign(document.createElement("h4"), { textContent: text });
  const list = (items: string[]) => {
    const ol = document.createElement("ol");
    ol.append(...items.map(li));
    return ol;
  };
  ui.teacherBody.replaceChildren(p(`Goal: ${t.goal}`), p(`Time: about ${t.minutes} minutes.`), h("Questions to ask"), list(t.ask), h("Answers"), list(t.answers));
}

/**
 * The paper worksheet (print only): every part's text, the question with boxes, the
 * exercise; while a part hides the goal (`open` false), only the parts that hide it.
 */
function showWorksheet(l: Lesson, open: boolean): void {
  ui.sheetParts.replaceChildren(...l.parts.filter((p) => open || p.goalHidden).map((p) => li(`Step ${p.step}: ${p.text}`)));
  ui.sheetQ.textContent = open ? l.question.text : HELD_BACK;
  ui.sheetChoices.replaceChildren(...(open ? l.question.choices : []).map((c) => li(`☐ ${c}`)));
  ui.sheetExercise.textContent = l.exercise ? `Exercise: ${l.exercise.text} Step: ______` : "";
}

/**
 * The exercise's answer, computed in a worker of its own (the lesson's stays on its
 * part): the recording's episode with the exercise's settings in Watch mode, stepped
 * until `until` holds; `null` if it never does before the episode ends.
 */
async function exerciseAnswer(r: RecordingInfo, settings: Setting[], e: Exercise): Promise<number | null> {
  const nw = NopaWorker.start(new URL("../worker.js", import.meta.url));
  try {
    await nw.ready;
    const options: Record<string, number | boolean> = {};
    for (const s of settings) options[s.key] = s.value;
    Object.assign(options, e.options);
    const g = await nw.main.create(r.apartment, r.task, r.seed, r.helper as HelperKind, options);
    await g.setAutopilot(true);
    for (;;) {
      const shown: Shown = { view: g.lastView, belief: g.lastBelief, f1: g.lastF1, text: () => null };
      if (meets(e.until, countOf(e.until, shown))) return g.lastView.step;
      if (g.lastView.finished) return null;
      if (!(await g.exchange([], true)).record) return null;
    }
  } finally {
    nw.terminate();
  }
}

async function main(): Promise<void> {
  const index = await getJson<{ lessons: { id: string; title: string }[] }>("./index.json", "index.json");
  const q = new URLSearchParams(location.search);
  const src = lessonUrl(q, index);
  ui.list.replaceChildren(
    ...index.lessons.map((l, i) => {
      const item = document.createElement("li");
      const a = document.createElement("a");
      a.href = `?lesson=${encodeURIComponent(l.id)}`;
      a.textContent = `${i + 1}. ${l.title}`;
      if (l.id === src.id) a.setAttribute("aria-current", "page");
      item.append(a);
      return item;
    }),
  );
  const lesson = await getJson<Lesson>(src.url, src.name);
  const bad = checkLesson(lesson);
  if (bad) throw new Error(`${src.name}: ${bad}`);
  const recUrl = new URL(lesson.recording, src.url);
  let res: Response;
  try {
    res = await fetch(recUrl);
  } catch (e) {
    throw new Error(`${src.name}: its recording ${lesson.recording} could not be loaded (${message(e)})`);
  }
  if (!res.ok) throw new Error(`${src.name}: its recording ${lesson.recording} could not be loaded (HTTP ${res.status})`);
  const rec = await res.text();
  let info: RecordingInfo;
  try {
    info = recordingInfo(rec);
  } catch (e) {
    throw new Error(`${src.name}: its recording ${lesson.recording}: ${message(e)}`);
  }
  ui.title.textContent = lesson.title;
  ui.intro.textContent = lesson.intro;
  ui.parts.textContent = String(lesson.parts.length);
  // A lesson that hides the goal somewhere draws the plan as the helper seat does: no
  // slots kept free for what the goal will bring.
  const hides = lesson.parts.some((p) => p.goalHidden);
  /** Whether the answers, the notes and the whole worksheet are in the page (not while a part hides the goal). */
  let answersIn: boolean | null = null;
  const answers = (open: boolean) => {
    if (open === answersIn) return;
    answersIn = open;
    showTeacher(lesson, open);
    showWorksheet(lesson, open);
    showQuiz(lesson, open);
  };
  const nw = NopaWorker.start(new URL("../worker.js", import.meta.url));
  await nw.ready;
  const meta: Meta = await nw.meta();
  const defaults = (meta.helpers.find((h) => h.kind === info.helper)?.defaults ?? {}) as Record<string, unknown>;
  // The settings the worker replays the recording with (every one, ε included for a
  // recording made before ε existed), not only those the file names.
  const g0 = await nw.main.fromRecording(rec, 0);
  const used = recordingInfo(await g0.recordingJson()).options;
  await g0.free();
  const settings = differingSettings(used, meta.options, defaults);
  const demo = new URL("../", location.href);
  showSettings(settings, demoHref(demo, info, settings, { mode: "watch" }));

  let at = -1;
  let token = 0;
  let drawn = false;
  /** The game shown now: each part replays into a new one, and the old one is freed. */
  let shown: MainGame | null = null;
  const show = async (i: number) => {
    const t = ++token;
    ui.back.disabled = true;
    ui.next.disabled = true;
    const part = lesson.parts[i]!;
    const g = await nw.main.fromRecording(rec, part.step);
    if (t !== token) {
      await g.free();
      return;
    }
    const prev = shown;
    shown = g;
    if (prev) await prev.free();
    const v = g.lastView;
    const hidden = part.goalHidden === true;
    if (!drawn) {
      plan.draw(hides ? { ...v, goal: [] } : v, { width: ui.planBox.clientWidth, height: Math.max(360, window.innerHeight - 160) });
      drawn = true;
    } else plan.update(v);
    // Hidden, not only out of sight: emptied, as the demo's helper seat empties it.
    belief.reset();
    belief.render(hidden ? null : g.lastBelief, hidden ? [] : g.lastLog);
    if (hidden) f1Chart.reset();
    else f1Chart.render(g.lastF1, v.step);
    ui.beliefCard.hidden = hidden;
    ui.settings.hidden = hidden;
    answers(!hidden);
    ui.youLast.textContent = `You: ${capital(v.agents[0]?.last?.text ?? "—")}`;
    ui.helperLast.textContent = `Helper: ${capital(v.agents[1]?.last?.text ?? "—")}`;
    for (const [k, zid] of Object.entries(ZONES)) {
      const z = byId<HTMLElement>(zid);
      z.classList.toggle("hl-focus", part.highlight === k);
      if (part.highlight === k && z instanceof HTMLDetailsElement) z.open = true;
    }
    ui.step.textContent = `Step ${v.step}`;
    ui.part.textContent = String(i + 1);
    ui.say.textContent = part.text;
    const role = hidden ? "helper" : "main";
    ui.open.href = demoHref(demo, info, settings, { role, position: recordedPosition(info, part.step, role, v.hash) });
    ui.open.textContent = hidden ? "Open this step in the demo as the helper" : "Open this step in the demo";
    at = i;
    const last = i === lesson.parts.length - 1;
    ui.back.disabled = i === 0;
    ui.next.disabled = last;
    ui.quiz.hidden = !last;
    ui.exercise.hidden = !last || !lesson.exercise;
    const checks: Check[] = [...(part.checks ?? []), ...(last && lesson.question.check ? [lesson.question.check] : [])];
    showChecks(checks.map((c) => evaluate(c, { view: v, belief: g.lastBelief, f1: g.lastF1, text: (sel, attr) => {
      const e = document.querySelector(sel);
      return e === null ? null : attr ? e.getAttribute(attr) : e.textContent;
    } })));
    if (narrow.matches) bringIntoView(part.highlight ? byId<HTMLElement>(ZONES[part.highlight]) : null, last);
    window.nopaLessonPart = i;
  };
  // A part that cannot be shown says why and leaves the other parts reachable.
  const failPart = (e: unknown) => {
    fail(e);
    ui.back.disabled = at <= 0;
    ui.next.disabled = at >= lesson.parts.length - 1;
  };
  ui.next.addEventListener("click", () => void show(at + 1).catch(failPart));
  ui.back.addEventListener("click", () => void show(at - 1).catch(failPart));

  const ex = lesson.exercise;
  if (ex) {
    ui.exerciseQ.textContent = ex.text;
    ui.exerciseOpen.href = demoHref(demo, info, settings, ex.seat ? { role: "helper" } : { mode: "watch", over: ex.options });
    ui.exerciseOpen.textContent = ex.seat ? "Open the episode in the demo as the helper" : "Open the episode with these settings in the demo (Watch mode)";
    let answer: Promise<number | null> | null = null;
    ui.exerciseForm.addEventListener("submit", (e) => {
      e.preventDefault();
      const typed = Number(ui.exerciseAnswer.value);
      ui.exerciseResult.className = "quiz-result";
      ui.exerciseResult.textContent = "Checking in the worker…";
      answer ??= exerciseAnswer(info, settings, ex);
      answer.then(
        (n) => {
          const right = n !== null && typed === n;
          ui.exerciseResult.className = `quiz-result ${right ? "ok" : "bad"}`;
          ui.exerciseResult.textContent =
            n === null
              ? "This exercise has no answer: what it asks for never happens in this episode (tell the lesson's author)."
              : right
                ? `Right: step ${n}. ${ex.explain}`
                : `Not quite: step ${typed} is not it. Step through the episode in the demo and watch the panel.`;
          ui.exerciseResult.dataset.answered = String(right);
        },
        (err: unknown) => {
          answer = null;
          ui.exerciseResult.className = "quiz-result bad";
          ui.exerciseResult.textContent = `Could not check the answer: ${message(err)}`;
        },
      );
    });
  }
  await show(0);
}

/**
 * While a part hides the goal, the question is held back with its choices: its words may
 * name a part of the goal (which objects, where) that the hidden parts ask students to infer.
 */
const HELD_BACK = "The question comes after the parts that hide the goal.";

/** The question and its choices; while a part hides the goal (`open` false), neither. */
function showQuiz(l: Lesson, open: boolean): void {
  ui.quizQ.textContent = open ? l.question.text : HELD_BACK;
  ui.quizResult.textContent = "";
  ui.quizChoices.replaceChildren(
    ...(open ? l.question.choices : []).map((c, i) => {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = c;
      b.dataset.index = String(i);
      b.addEventListener("click", () => {
        const right = i === l.question.answer;
        b.classList.add(right ? "right" : "wrong");
        ui.quizResult.className = `quiz-result ${right ? "ok" : "bad"}`;
        ui.quizResult.textContent = right ? `Right. ${l.question.explain}` : "Not quite: look at the highlighted part of the panel and try again.";
      });
      return b;
    }),
  );
}

/** The part's checks: a visible notice naming each failed one (for the lesson's author), a quiet line when all hold. */
function showChecks(results: CheckResult[]): void {
  window.nopaLessonChecks = results;
  const failed = results.filter((r) => !r.ok);
  ui.checkFailed.hidden = failed.length === 0;
  ui.checkFailed.textContent = failed.length
    ? `This part's text does not match the page: ${failed.map((r) => `it says ${r.want}, the page shows ${r.got}`).join("; ")}.`
    : "";
  ui.checked.textContent = results.length && !failed.length ? `✓ ${results.length === 1 ? "1 fact" : `${results.length} facts`} of this part checked against the page.` : "";
}

/**
 * One column: the text card is sticky at the top (CSS), so the zone the part talks about
 * is scrolled to just under it, and on the last part the card shows its question.
 */
function bringIntoView(zone: HTMLElement | null, last: boolean): void {
  // The card is the quiz's offsetParent (sticky is positioned).
  // The part's own lines first (the title and intro are above, in the card's scroll); on
  // the last part, as much of them as leaves the whole question in view.
  const from = ui.step.parentElement!.offsetTop - 8;
  const quizEnd = ui.quiz.offsetTop + ui.quiz.offsetHeight + 8 - ui.card.clientHeight;
  ui.card.scrollTop = last ? Math.max(from, quizEnd) : from;
  if (!zone) return;
  const below = ui.card.getBoundingClientRect().height + 8;
  window.scrollTo({ top: Math.max(0, zone.getBoundingClientRect().top + window.scrollY - below), behavior: "instant" });
}

function fail(e: unknown): void {
  ui.error.textContent = `Could not show this lesson: ${message(e)}`;
  ui.error.hidden = false;
  console.error(e);
}

registerOffline(new URL("../sw.js", import.meta.url));
main().catch(fail);
