/**
 * The lesson file (docs/lessons.md): its shape, the checks that pin each part's text to
 * what the page shows, and {@link checkLesson}, which names the first thing wrong in a
 * file. A check reads either an element's text or a number of the view, belief or F1 the
 * worker sent; nothing here works out a rule of the world.
 *
 * @module
 */
import type { BeliefView, View } from "../core/types";

/** The belief panel's zones a part can highlight. */
export const ZONES = { posterior: "hl-posterior", chosen: "hl-chosen", particles: "hl-particles", log: "hl-log", f1: "hl-f1" } as const;
export type Zone = keyof typeof ZONES;

/**
 * What a number check counts: `alive` live hypotheses, `hypotheses` all of them (live and
 * rejected, the "Hypotheses (N)" list), `on` / `in` objects of a class on / in a piece of
 * furniture (by its label), `held` objects of a class in a hand (`by` "main" or "helper"),
 * `f1` the F1 after the last step played, `done` 1 once the task is done, else 0.
 */
export const COUNTS = ["alive", "hypotheses", "on", "in", "held", "f1", "done"] as const;
export type CountKind = (typeof COUNTS)[number];

/** A fact a part's text states, checked against the page when the part is shown. */
export type Check =
  | { selector: string; attribute?: string; contains: string }
  | { selector: string; attribute?: string; lacks: string }
  | CountCheck;

/** A number the page shows, compared with exactly one of `equals`, `atLeast` or `atMost`. */
export interface CountCheck {
  count: CountKind;
  object?: string;
  place?: string;
  by?: "main" | "helper";
  equals?: number;
  atLeast?: number;
  atMost?: number;
}

/** One part: the episode after `step` steps, a sentence, a zone of the panel, the facts it states. */
export interface LessonPart {
  step: number;
  text: string;
  highlight?: Zone;
  checks?: Check[];
  /**
   * Shown as the helper seat sees it: the plan and what the agents did, but no belief
   * panel, F1 or anything else of the goal (the visitor guesses it); its demo link opens
   * the helper seat at this step.
   */
  goalHidden?: boolean;
}

/** What a part that hides the goal cannot count: numbers of the belief and the F1, which it does not show. */
export const BELIEF_COUNTS: readonly CountKind[] = ["alive", "hypotheses", "f1"];

/**
 * The lesson's exercise: run the recording's episode in Watch mode with some settings
 * changed, and give the first step at which `until` holds. The page computes the answer
 * in the worker when the visitor answers.
 */
export interface Exercise {
  text: string;
  /** Settings over the recording's, by their URL keys (`k`, `t_prop`, `inverse_planning` …). */
  options: Record<string, number | boolean>;
  until: CountCheck;
  /**
   * The exercise is played in the helper seat: its link opens the episode in the demo as
   * the helper (`role=helper`), whose end card sets the visitor's steps against the main
   * agent alone and with NOPA. Its `options` must then be empty (the seat has no helper policy to set).
   */
  seat?: boolean;
  /** Said once answered right (the step is added). */
  explain: string;
}

/** Shown under "For teachers". */
export interface TeacherNotes {
  goal: string;
  minutes: number;
  ask: string[];
  answers: string[];
}

export interface Lesson {
  id: string;
  title: string;
  intro: string;
  /** The recording's file name, relative to the lesson file. */
  recording: string;
  parts: LessonPart[];
  question: { text: string; choices: string[]; answer: number; explain: string; check?: Check };
  exercise?: Exercise;
  teacher?: TeacherNotes;
}

/** What the page shows now, for the checks. */
export interface Shown {
  view: View;
  belief: BeliefView | null;
  f1: readonly number[];
  /** The text (or the `attribute`) of the element `selector` names, or `null` if there is none. */
  text(selector: string, attribute?: string): string | null;
}

/** A check's result: `ok`, and in words what was expected and what the page shows. */
export interface CheckResult {
  ok: boolean;
  want: string;
  got: string;
}

/** The number a count check reads from what is shown. */
export function countOf(c: CountCheck, s: Shown): number {
  const v = s.view;
  const furniture = (id: number) => v.apartment.furniture.find((f) => f.id === id)?.label;
  const ofClass = v.objects.filter((o) => o.class === c.object);
  switch (c.count) {
    case "alive":
      return s.belief?.alive ?? 0;
    case "hypotheses":
      return s.belief?.particles.length ?? 0;
    case "on":
      return ofClass.filter((o) => "on" in o.place && furniture(o.place.on) === c.place).length;
    case "in":
      return ofClass.filter((o) => "in" in o.place && furniture(o.place.in) === c.place).length;
    case "held":
      return ofClass.filter((o) => "held" in o.place && o.place.held[0] === c.by).length;
    case "f1":
      return s.f1.at(-1) ?? 0;
    case "done":
      return v.success ? 1 : 0;
  }
}

/** A count check in words: "2 live hypotheses", "3 × plate on the kitchen table", "F1 ≥ 0.50". */
export function describeCount(c: CountCheck, n: number | string): string {
  switch (c.count) {
    case "alive":
      return `${n} live hypotheses`;
    case "hypotheses":
      return `${n} hypotheses in all`;
    case "on":
    case "in":
      return `${n} × ${c.object} ${c.count} the ${c.place}`;
    case "held":
      return `${n} × ${c.object} held by ${c.by === "main" ? "You" : "the helper"}`;
    case "f1":
      return `F1 ${n}`;
    case "done":
      return n === 1 || n === "1" ? "the task done" : "the task not done";
  }
}

/** The comparison of a count check: the bound's name and number. */
function bound(c: CountCheck): { op: "=" | "≥" | "≤"; to: number } {
  if (c.atLeast !== undefined) return { op: "≥", to: c.atLeast };
  if (c.atMost !== undefined) return { op: "≤", to: c.atMost };
  return { op: "=", to: c.equals ?? NaN };
}

/** Whether the number `n` shown meets a count check (F1 at the two decimals the chart shows). */
export function meets(c: CountCheck, n: number): boolean {
  const { op, to } = bound(c);
  const [a, b] = c.count === "f1" ? [Math.round(n * 100), Math.round(to * 100)] : [n, to];
  return op === "=" ? a === b : op === "≥" ? a >= b : a <= b;
}

/** Whether the page shows what `c` says. */
export function evaluate(c: Check, s: Shown): CheckResult {
  if ("selector" in c) {
    const t = s.text(c.selector, c.attribute);
    const what = c.attribute ? `${c.selector} [${c.attribute}]` : c.selector;
    const shown = t === null ? `no ${what}` : `${what} shows "${t.trim().slice(0, 160)}"`;
    if ("contains" in c) return { ok: t !== null && t.includes(c.contains), want: `${what} shows "${c.contains}"`, got: shown };
    return { ok: t !== null && !t.includes(c.lacks), want: `${what} does not show "${c.lacks}"`, got: shown };
  }
  const n = countOf(c, s);
  const { op, to } = bound(c);
  const f = (x: number) => (c.count === "f1" ? x.toFixed(2) : String(x));
  return { ok: meets(c, n), want: describeCount(c, op === "=" ? f(to) : `${op} ${f(to)}`), got: describeCount(c, f(n)) };
}

const KEYS = {
  selector: ["selector", "attribute", "contains", "lacks"],
  count: ["count", "object", "place", "by", "equals", "atLeast", "atMost"],
};

/** Why `c` is not a check (`null` if it is one). */
export function badCheck(c: unknown): string | null {
  if (!c || typeof c !== "object") return "a check is an object";
  const o = c as Record<string, unknown>;
  if ("selector" in o) {
    const extra = Object.keys(o).filter((k) => !KEYS.selector.includes(k));
    if (extra.length) return `a selector check has no field "${extra[0]}" (it takes selector, attribute and contains or lacks)`;
    if (typeof o.selector !== "string" || !o.selector) return "a check's selector must be a CSS selector (text)";
    if (o.attribute !== undefined && (typeof o.attribute !== "string" || !o.attribute)) return `the check on ${o.selector}: attribute must be an attribute's name`;
    const n = ["contains", "lacks"].filter((k) => typeof o[k] === "string").length;
    if (n !== 1) return `the check on ${o.selector} needs exactly one of contains or lacks (a text)`;
    return null;
  }
  if ("count" in o) {
    const extra = Object.keys(o).filter((k) => !KEYS.count.includes(k));
    if (extra.length) return `a count check has no field "${extra[0]}" (it takes count, object, place, by and one of equals, atLeast, atMost)`;
    if (!(COUNTS as readonly string[]).includes(o.count as string)) return `count "${String(o.count)}" is not one of ${COUNTS.join(", ")}`;
    const bounds = ["equals", "atLeast", "atMost"].filter((k) => k in o);
    if (bounds.length !== 1 || typeof o[bounds[0]!] !== "number" || !Number.isFinite(o[bounds[0]!])) return `the ${o.count} check needs exactly one of "equals", "atLeast" or "atMost": a number`;
    if (["on", "in", "held"].includes(o.count as string) && typeof o.object !== "string") return `the ${o.count} check needs "object": an object class such as "plate"`;
    if ((o.count === "on" || o.count === "in") && typeof o.place !== "string") return `the ${o.count} check needs "place": a piece of furniture such as "kitchen table"`;
    if (o.count === "held" && o.by !== "main" && o.by !== "helper") return `the held check needs "by": "main" or "helper"`;
    return null;
  }
  return 'a check has either "selector" (with contains or lacks) or "count" (with equals, atLeast or atMost)';
}

/** Checks a lesson file's shape, naming the first thing wrong. */
export function checkLesson(l: Lesson): string | null {
  if (!l || typeof l.title !== "string" || typeof l.recording !== "string") return "a lesson needs a title and a recording";
  if (!Array.isArray(l.parts) || !l.parts.length) return "a lesson needs parts";
  for (const [i, p] of l.parts.entries()) {
    if (!Number.isInteger(p.step) || p.step < 0 || typeof p.text !== "string") return `part ${i + 1} needs a step (a whole number) and a text`;
    if (p.highlight && !(p.highlight in ZONES)) return `part ${i + 1}: highlight "${p.highlight}" is not one of ${Object.keys(ZONES).join(", ")}`;
    if (p.goalHidden !== undefined && typeof p.goalHidden !== "boolean") return `part ${i + 1}: goalHidden must be true or false`;
    if (p.goalHidden && p.highlight) return `part ${i + 1} hides the goal, so it has no belief panel to highlight ("${p.highlight}")`;
    if (p.checks !== undefined) {
      if (!Array.isArray(p.checks)) return `part ${i + 1}: checks must be a list`;
      for (const [k, c] of p.checks.entries()) {
        const bad = badCheck(c);
        if (bad) return `part ${i + 1}, check ${k + 1}: ${bad}`;
        if (p.goalHidden && "count" in c && BELIEF_COUNTS.includes(c.count)) return `part ${i + 1}, check ${k + 1}: the part hides the goal, so it cannot count ${c.count} (the belief panel is not shown)`;
      }
    }
  }
  if (l.parts.at(-1)!.goalHidden) return `the last part (${l.parts.length}) hides the goal, but its question is answered from the belief panel`;
  const q = l.question;
  if (!q || !Array.isArray(q.choices) || !Number.isInteger(q.answer) || q.answer < 0 || q.answer >= q.choices.length) return "the question needs choices and the index of the right one";
  if (q.check !== undefined) {
    const bad = badCheck(q.check);
    if (bad) return `the question's check: ${bad}`;
  }
  const e = l.exercise;
  if (e !== undefined) {
    if (!e || typeof e.text !== "string" || typeof e.explain !== "string") return "the exercise needs a text and an explain";
    if (!e.options || typeof e.options !== "object" || Object.values(e.options).some((v) => typeof v !== "number" && typeof v !== "boolean")) return "the exercise's options are settings by URL key, each a number or true/false";
    const bad = badCheck(e.until);
    if (bad) return `the exercise's until: ${bad}`;
    if (!("count" in e.until)) return "the exercise's until must be a count check (the page computes it in the worker)";
    if (e.seat !== undefined && typeof e.seat !== "boolean") return "the exercise's seat must be true or false";
    if (e.seat && Object.keys(e.options).length) return `the exercise is played in the helper seat, which takes no settings: its options must be {} (it has ${Object.keys(e.options).join(", ")})`;
  }
  const t = l.teacher;
  if (t !== undefined) {
    if (!t || typeof t.goal !== "string" || !Number.isFinite(t.minutes) || !Array.isArray(t.ask) || !Array.isArray(t.answers)) return "the teacher notes need goal (text), minutes (a number), ask and answers (lists of texts)";
  }
  return null;
}
