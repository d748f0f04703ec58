/**
 * The lesson file (www/lessons/format.ts): checkLesson names what is wrong in a file, the
 * checks read what is shown, and the demo links carry the recording's episode, settings
 * and position (www/lessons/links.ts). Expected values are worked out by hand.
 */
import { describe, expect, test } from "vitest";
import type { BeliefView, OptionSpec, View } from "../core/types";
import { checkLesson, evaluate, type Lesson, type Shown } from "../lessons/format";
import { demoHref, differingSettings, recordedPosition, recordingInfo } from "../lessons/links";

const LESSON: Lesson = {
  id: "x",
  title: "X",
  intro: "",
  recording: "x.rec.json",
  parts: [{ step: 3, text: "Two plates.", checks: [{ count: "on", object: "plate", place: "kitchen table", equals: 2 }] }],
  question: { text: "?", choices: ["a", "b"], answer: 1, explain: "" },
};
const withPart = (p: unknown) => ({ ...LESSON, parts: [p] }) as unknown as Lesson;

describe("checkLesson", () => {
  test("a good lesson passes", () => {
    expect(checkLesson(LESSON)).toBeNull();
  });

  test("each bad check is named with its part and its place in the list", () => {
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ count: "cups", equals: 1 }] }))).toBe(
      'part 1, check 1: count "cups" is not one of alive, hypotheses, on, in, held, f1, done',
    );
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ count: "alive", equals: 1 }, { count: "alive" }] }))).toBe('part 1, check 2: the alive check needs exactly one of "equals", "atLeast" or "atMost": a number');
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ count: "on", object: "plate", equals: 1 }] }))).toBe(
      'part 1, check 1: the on check needs "place": a piece of furniture such as "kitchen table"',
    );
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ selector: "#events" }] }))).toBe("part 1, check 1: the check on #events needs exactly one of contains or lacks (a text)");
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ selector: "#events", contains: "x", colour: 1 }] }))).toBe(
      'part 1, check 1: a selector check has no field "colour" (it takes selector, attribute and contains or lacks)',
    );
    expect(checkLesson(withPart({ step: 1, text: "", checks: {} }))).toBe("part 1: checks must be a list");
    expect(checkLesson(withPart({ step: 1, text: "", checks: ["alive"] }))).toBe("part 1, check 1: a check is an object");
  });

  test("the exercise, the question's check and the teacher notes are checked too", () => {
    expect(checkLesson({ ...LESSON, exercise: { text: "", explain: "", options: { k: "2" }, until: { count: "alive", equals: 0 } } } as unknown as Lesson)).toMatch(/options are settings/);
    expect(checkLesson({ ...LESSON, exercise: { text: "", explain: "", options: { k: 2 }, until: { selector: "#x", contains: "y" } } } as unknown as Lesson)).toBe(
      "the exercise's until must be a count check (the page computes it in the worker)",
    );
    expect(checkLesson({ ...LESSON, question: { ...LESSON.question, check: { selector: "" } } } as unknown as Lesson)).toMatch(/^the question's check: /);
    expect(checkLesson({ ...LESSON, teacher: { goal: "g", minutes: "ten", ask: [], answers: [] } } as unknown as Lesson)).toMatch(/^the teacher notes need/);
  });

  test("a part that hides the goal: no zone of the panel, no count of the belief, never the last part", () => {
    const hidden = { step: 2, text: "What does it want?", goalHidden: true, checks: [{ count: "held", object: "plate", by: "main", equals: 1 }] };
    const shownPart = LESSON.parts[0]!;
    expect(checkLesson({ ...LESSON, parts: [hidden, shownPart] } as unknown as Lesson)).toBeNull();
    expect(checkLesson({ ...LESSON, parts: [shownPart, hidden] } as unknown as Lesson)).toBe("the last part (2) hides the goal, but its question is answered from the belief panel");
    expect(checkLesson({ ...LESSON, parts: [{ ...hidden, highlight: "posterior" }, shownPart] } as unknown as Lesson)).toBe('part 1 hides the goal, so it has no belief panel to highlight ("posterior")');
    expect(checkLesson({ ...LESSON, parts: [{ ...hidden, checks: [{ selector: "#you-last", contains: "Grab" }, { count: "f1", atLeast: 0.5 }] }, shownPart] } as unknown as Lesson)).toBe(
      "part 1, check 2: the part hides the goal, so it cannot count f1 (the belief panel is not shown)",
    );
    expect(checkLesson({ ...LESSON, parts: [{ ...hidden, goalHidden: "yes" }, shownPart] } as unknown as Lesson)).toBe("part 1: goalHidden must be true or false");
  });

  test("an exercise in the helper seat takes no settings", () => {
    const ex = { text: "", explain: "", seat: true, options: {}, until: { count: "done", equals: 1 } };
    expect(checkLesson({ ...LESSON, exercise: ex } as unknown as Lesson)).toBeNull();
    expect(checkLesson({ ...LESSON, exercise: { ...ex, options: { k: 2 } } } as unknown as Lesson)).toBe("the exercise is played in the helper seat, which takes no settings: its options must be {} (it has k)");
    expect(checkLesson({ ...LESSON, exercise: { ...ex, seat: 1 } } as unknown as Lesson)).toBe("the exercise's seat must be true or false");
  });
});

// A view with three plates: two on the kitchen table (furniture 4), one in the helper's hand.
const VIEW = {
  step: 18,
  success: false,
  apartment: { furniture: [{ id: 4, label: "kitchen table" }, { id: 5, label: "dishwasher" }] },
  objects: [
    { id: 1, class: "plate", label: "plate", place: { on: 4 } },
    { id: 2, class: "plate", label: "plate", place: { on: 4 } },
    { id: 3, class: "plate", label: "plate", place: { held: ["helper", "right"] } },
    { id: 6, class: "fork", label: "fork", place: { in: 5 } },
  ],
} as unknown as View;
const BELIEF = { alive: 2, particles: [{}, {}, {}] } as unknown as BeliefView;
const shown = (text: string | null = null): Shown => ({ view: VIEW, belief: BELIEF, f1: [0, 0.25, 0.666], text: () => text });

describe("evaluate", () => {
  test("counts of the view and the belief", () => {
    expect(evaluate({ count: "on", object: "plate", place: "kitchen table", equals: 2 }, shown())).toEqual({ ok: true, want: "2 × plate on the kitchen table", got: "2 × plate on the kitchen table" });
    expect(evaluate({ count: "on", object: "plate", place: "kitchen table", equals: 3 }, shown()).ok).toBe(false);
    expect(evaluate({ count: "held", object: "plate", by: "helper", equals: 1 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "held", object: "plate", by: "main", equals: 0 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "in", object: "fork", place: "dishwasher", equals: 1 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "alive", equals: 2 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "hypotheses", equals: 3 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "done", equals: 0 }, shown()).ok).toBe(true);
  });

  test("bounds", () => {
    expect(evaluate({ count: "alive", atLeast: 2 }, shown())).toEqual({ ok: true, want: "≥ 2 live hypotheses", got: "2 live hypotheses" });
    expect(evaluate({ count: "alive", atMost: 1 }, shown()).ok).toBe(false);
    expect(evaluate({ count: "f1", atLeast: 0.67 }, shown()).ok).toBe(true);
    expect(evaluate({ count: "f1", atLeast: 0.68 }, shown()).ok).toBe(false);
    expect(checkLesson(withPart({ step: 1, text: "", checks: [{ count: "alive", equals: 1, atLeast: 1 }] }))).toMatch(/exactly one of "equals", "atLeast" or "atMost"/);
  });

  test("F1 at the chart's two decimals", () => {
    expect(evaluate({ count: "f1", equals: 0.67 }, shown())).toEqual({ ok: true, want: "F1 0.67", got: "F1 0.67" });
    expect(evaluate({ count: "f1", equals: 0.66 }, shown()).ok).toBe(false);
  });

  test("texts", () => {
    expect(evaluate({ selector: "#events", contains: "putting the plate back" }, shown("Step 26: putting the plate back")).ok).toBe(true);
    expect(evaluate({ selector: "#events", lacks: "No hypotheses" }, shown("No hypotheses yet")).ok).toBe(false);
    expect(evaluate({ selector: "#none", contains: "x" }, shown(null))).toEqual({ ok: false, want: '#none shows "x"', got: "no #none" });
    expect(evaluate({ selector: "#f1-chart", attribute: "aria-label", contains: "highest 0.95" }, shown("F1 0.95 after step 48, highest 0.95")).want).toBe('#f1-chart [aria-label] shows "highest 0.95"');
  });
});

describe("demo links", () => {
  const rec = JSON.stringify({
    helper: "nopa",
    apartment: 3,
    task: "setup_table",
    seed: 2,
    options: { k: 20, t_prop: 15, main_view: false },
    steps: [
      { main: { type: "grab", obj: 8 }, helper: { type: "noop" }, hash: "0852828faf924d2d" },
      { main: { type: "walktowards", target: { furniture: 4 } }, helper: { type: "noop" }, hash: "1c6b8d4e0a9f2b37" },
      { main: { type: "walktowards", target: { furniture: 4 } }, helper: { type: "grab", obj: 3 }, hash: "77aa00c3e5d1f9b2" },
    ],
  });
  const specs = [
    { key: "k", label: "K" },
    { key: "t_prop", label: "T_prop" },
    { key: "main_view", label: "main view" },
  ] as OptionSpec[];

  test("only the settings that are not the demo's, by their paper names", () => {
    const s = differingSettings(recordingInfo(rec).options, specs, { k: 20, t_prop: 5, main_view: true });
    expect(s).toEqual([
      { key: "t_prop", label: "T_prop", value: 15, demo: 5 },
      { key: "main_view", label: "main view", value: false, demo: true },
    ]);
  });

  test("the link carries the episode, the settings (toggles as 1/0), the mode and the position", () => {
    const r = recordingInfo(rec);
    const s = differingSettings(r.options, specs, { k: 20, t_prop: 5, main_view: true });
    const href = demoHref(new URL("https://x.test/"), r, s, { over: { k: 2 }, position: { actions: [r.steps[0]!.main], hash: r.steps[0]!.hash } });
    expect(href).toBe("https://x.test/?apartment=3&task=setup_table&seed=2&helper=nopa&mode=play&t_prop=15&main_view=0&k=2#at=1.0852828faf924d2d.g8");
  });

  test("in the helper seat: role=helper, Play mode, no helper settings, the helper's actions as the position", () => {
    const r = recordingInfo(rec);
    const s = differingSettings(r.options, specs, { k: 20, t_prop: 5, main_view: true });
    const pos = recordedPosition(r, 3, "helper", "77aa00c3e5d1f9b2");
    expect(pos.actions).toEqual([{ type: "noop" }, { type: "noop" }, { type: "grab", obj: 3 }]);
    expect(demoHref(new URL("https://x.test/"), r, s, { mode: "watch", role: "helper", position: pos })).toBe(
      "https://x.test/?apartment=3&task=setup_table&seed=2&helper=nopa&mode=play&role=helper#at=3.77aa00c3e5d1f9b2.n*2.g3",
    );
    expect(recordedPosition(r, 2, "main", "1c6b8d4e0a9f2b37").actions).toEqual([{ type: "grab", obj: 8 }, { type: "walktowards", target: { furniture: 4 } }]);
  });

  test("a recording without its episode's names is refused by name", () => {
    expect(() => recordingInfo("{}")).toThrow(/names no apartment, task, seed or helper/);
  });
});
