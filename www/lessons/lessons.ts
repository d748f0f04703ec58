// Guided lessons (/lessons/): a recorded episode shown step by step with a sentence of
// explanation per part and the belief panel highlighted where it matters, ending with a
// "your turn" question answered from the panel. Lessons are data: `index.json` lists
// them, `<id>.json` is one lesson (see docs/lessons.md), its `recording` an episode
// exported from the demo ("Export episode"). Each part replays the recording up to its
// step in the worker (every state hash is checked there), so what is shown is the real
// helper, not a picture of it.
import { BeliefPanel } from "../plan/belief";
import { byId } from "../core/dom";
import { Plan } from "../plan/plan";
import { capital, message } from "../core/text";
import { NopaWorker, WorkerGame } from "../worker/client";
import { registerOffline } from "../offline/register";

/** One part of a lesson: show the episode after `step` steps, say `text`, highlight a zone of the panel. */
export interface LessonPart {
  step: number;
  text: string;
  /** "posterior", "chosen", "particles" or "log" (the belief panel's zones), or none. */
  highlight?: "posterior" | "chosen" | "particles" | "log";
}

/** A lesson file. */
export interface Lesson {
  id: string;
  title: string;
  intro: string;
  /** The recording's file name, next to the lesson. */
  recording: string;
  parts: LessonPart[];
  question: { text: string; choices: string[]; answer: number; explain: string };
}

const ui = {
  list: byId<HTMLOListElement>("lesson-list"),
  title: byId<HTMLElement>("lesson-title"),
  intro: byId<HTMLElement>("lesson-intro"),
  step: byId<HTMLElement>("lesson-step"),
  part: byId<HTMLElement>("lesson-part"),
  parts: byId<HTMLElement>("lesson-parts"),
  say: byId<HTMLElement>("lesson-say"),
  back: byId<HTMLButtonElement>("lesson-back"),
  next: byId<HTMLButtonElement>("lesson-next"),
  quiz: byId<HTMLElement>("quiz"),
  quizQ: byId<HTMLElement>("quiz-q"),
  quizChoices: byId<HTMLElement>("quiz-choices"),
  quizResult: byId<HTMLElement>("quiz-result"),
  error: byId<HTMLElement>("lesson-error"),
  planBox: byId<HTMLElement>("plan-box"),
  youLast: byId<HTMLElement>("you-last"),
  helperLast: byId<HTMLElement>("helper-last"),
};

declare global {
  interface Window {
    /** Lesson part shown (0-based) once drawn, for tests. */
    nopaLessonPart?: number;
  }
}

const plan = new Plan(document.getElementById("plan") as unknown as SVGSVGElement);
plan.stepMs = 0;
// The lessons mark zones of the panel, so they keep their own markup of it.
const belief = new BeliefPanel(byId<HTMLElement>("belief"));
const ZONES = { posterior: "hl-posterior", chosen: "hl-chosen", particles: "hl-particles", log: "hl-log" } as const;

async function getJson<T>(url: string): Promise<T> {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
  return (await r.json()) as T;
}

/** Checks a lesson file's shape, naming the first thing wrong. */
export function checkLesson(l: Lesson): string | null {
  if (!l || typeof l.title !== "string" || typeof l.recording !== "string") return "a lesson needs a title and a recording";
  if (!Array.isArray(l.parts) || !l.parts.length) return "a lesson needs parts";
  for (const [i, p] of l.parts.entries()) {
    if (!Number.isInteger(p.step) || p.step < 0 || typeof p.text !== "string") return `part ${i + 1} needs a step (a whole number) and a text`;
    if (p.highlight && !(p.highlight in ZONES)) return `part ${i + 1}: highlight "${p.highlight}" is not one of ${Object.keys(ZONES).join(", ")}`;
  }
  const q = l.question;
  if (!q || !Array.isArray(q.choices) || !Number.isInteger(q.answer) || q.answer < 0 || q.answer >= q.choices.length) return "the question needs choices and the index of the right one";
  return null;
}

async function main(): Promise<void> {
  const index = await getJson<{ lessons: { id: string; title: string }[] }>("./index.json");
  const q = new URLSearchParams(location.search);
  const id = q.get("lesson") ?? index.lessons[0]?.id ?? "";
  ui.list.replaceChildren(
    ...index.lessons.map((l, i) => {
      const li = document.createElement("li");
      const a = document.createElement("a");
      a.href = `?lesson=${encodeURIComponent(l.id)}`;
      a.textContent = `${i + 1}. ${l.title}`;
      if (l.id === id) a.setAttribute("aria-current", "page");
      li.append(a);
      return li;
    }),
  );
  if (!index.lessons.some((l) => l.id === id)) throw new Error(`lesson=${id} is not a lesson here; pick one above`);
  const lesson = await getJson<Lesson>(`./${encodeURIComponent(id)}.json`);
  const bad = checkLesson(lesson);
  if (bad) throw new Error(`${id}.json: ${bad}`);
  const res = await fetch(`./${lesson.recording}`);
  if (!res.ok) throw new Error(`${id}.json: its recording ${lesson.recording} could not be loaded (HTTP ${res.status})`);
  const rec = await res.text();
  ui.title.textContent = lesson.title;
  ui.intro.textContent = lesson.intro;
  ui.parts.textContent = String(lesson.parts.length);
  const nw = NopaWorker.start(new URL("../worker.js", import.meta.url));
  await nw.ready;

  let at = -1;
  let token = 0;
  let drawn = false;
  /** The game shown now: each part replays into a new one, and the old one is freed. */
  let shown: WorkerGame | null = null;
  const show = async (i: number) => {
    const t = ++token;
    ui.back.disabled = true;
    ui.next.disabled = true;
    const part = lesson.parts[i]!;
    const g = await WorkerGame.fromRecording(nw, rec, part.step);
    if (t !== token) {
      await g.free();
      return;
    }
    const prev = shown;
    shown = g;
    if (prev) await prev.free();
    const v = g.lastView;
    if (!drawn) {
      plan.draw(v, { width: ui.planBox.clientWidth, height: Math.max(360, window.innerHeight - 160) });
      drawn = true;
    } else plan.update(v);
    belief.reset();
    belief.render(g.lastBelief, g.lastLog);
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
    at = i;
    ui.back.disabled = i === 0;
    ui.next.disabled = i === lesson.parts.length - 1;
    ui.quiz.hidden = i !== lesson.parts.length - 1;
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

  ui.quizQ.textContent = lesson.question.text;
  ui.quizChoices.replaceChildren(
    ...lesson.question.choices.map((c, i) => {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = c;
      b.dataset.index = String(i);
      b.addEventListener("click", () => {
        const right = i === lesson.question.answer;
        b.classList.add(right ? "right" : "wrong");
        ui.quizResult.className = `quiz-result ${right ? "ok" : "bad"}`;
        ui.quizResult.textContent = right ? `Right. ${lesson.question.explain}` : "Not quite: look at the highlighted part of the panel and try again.";
      });
      return b;
    }),
  );
  await show(0);
}

function fail(e: unknown): void {
  ui.error.textContent = `Could not show this lesson: ${message(e)}`;
  ui.error.hidden = false;
  console.error(e);
}

registerOffline(new URL("../sw.js", import.meta.url));
main().catch(fail);
