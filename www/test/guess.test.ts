/** Composing a guess of the goal (trial/guess.ts): rows stay within the choices Rust offers, and the check's refusal is shown, not the guess kept. */
import { expect, test } from "vitest";
import type { Goal, GuessOptions } from "../core/types";
import { checkDraft, GuessDraft, predText, type GuessSource } from "../trial/guess";

/** A scene with 3 plates and 1 fork; a kitchen table (on), a fridge (in) and a stove (either). */
const options: GuessOptions = {
  classes: [
    { class: "cutleryfork", one: "fork", many: "forks", max_count: 1 },
    { class: "plate", one: "plate", many: "plates", max_count: 3 },
  ],
  containers: [
    { furniture: 4, label: "kitchen table", rels: ["on"] },
    { furniture: 7, label: "fridge", rels: ["inside"] },
    { furniture: 9, label: "stove", rels: ["on", "inside"] },
  ],
};

test("a new row is the first class, once, at the first container in its relation", () => {
  const d = new GuessDraft(options);
  expect(d.add()).toEqual({ count: 1, obj: "cutleryfork", rel: "on", container: 4 });
  expect(d.goal()).toEqual({ preds: [{ rel: "on", obj: "cutleryfork", container: 4, count: 1 }] });
  expect(d.text()).toBe("1 fork on the kitchen table");
});

test("counts go up to what the scene has of the class; a class with fewer takes its largest", () => {
  const d = new GuessDraft(options);
  d.add();
  d.set(0, { obj: "plate" });
  expect(d.counts(0)).toEqual([1, 2, 3]);
  d.set(0, { count: 3 });
  expect(d.rows[0]!.count).toBe(3);
  d.set(0, { obj: "cutleryfork" });
  expect(d.counts(0)).toEqual([1]);
  expect(d.rows[0]!.count).toBe(1);
});

test("a container keeps the relation it allows and replaces one it does not", () => {
  const d = new GuessDraft(options);
  d.add();
  d.set(0, { container: 9, rel: "inside" });
  expect(d.rels(0)).toEqual(["on", "inside"]);
  expect(d.rows[0]!.rel).toBe("inside");
  d.set(0, { container: 7 });
  expect(d.rows[0]!.rel).toBe("inside");
  d.set(0, { container: 4 });
  expect(d.rows[0]!.rel).toBe("on");
  expect(d.rels(0)).toEqual(["on"]);
});

test("rows are added and removed; their words and goal follow, in order", () => {
  const d = new GuessDraft(options);
  d.add();
  d.add();
  d.add();
  d.set(1, { obj: "plate", count: 2, container: 7 });
  d.set(2, { obj: "plate", container: 9, rel: "inside" });
  expect(d.text()).toBe("1 fork on the kitchen table; 2 plates in the fridge; 1 plate in the stove");
  d.remove(0);
  expect(d.goal().preds.map((p) => [p.obj, p.container, p.count])).toEqual([
    ["plate", 7, 2],
    ["plate", 9, 1],
  ]);
  expect(predText(options, { count: 2, obj: "plate", rel: "on", container: 99 })).toBe("2 plates on the furniture 99");
});

test("a scene with nothing to guess says so instead of making a row", () => {
  expect(() => new GuessDraft({ classes: [], containers: [] }).add()).toThrow("nothing to guess");
});

/** A source whose check refuses goals with no predicates or a count above 2, as Rust words it. */
function source(): GuessSource & { checked: Goal[] } {
  const checked: Goal[] = [];
  return {
    checked,
    guessOptions: async () => options,
    checkGuess: async (g) => {
      checked.push(g);
      if (!g.preds.length) throw new Error("a guess names at least one predicate");
      const k = g.preds.findIndex((p) => p.count > 2);
      if (k >= 0) throw new Error(`guess: predicate ${k}: not enough`);
    },
  };
}

test("a draft is kept only once the check passes; a refusal comes back in its own words", async () => {
  const s = source();
  const d = new GuessDraft(options);
  d.add();
  d.set(0, { obj: "plate", count: 3 });
  expect(await checkDraft(d, s)).toEqual({ ok: false, error: "guess: predicate 0: not enough" });
  d.set(0, { count: 2 });
  expect(await checkDraft(d, s)).toEqual({ ok: true, goal: { preds: [{ rel: "on", obj: "plate", container: 4, count: 2 }] }, text: "2 plates on the kitchen table" });
  d.remove(0);
  expect(await checkDraft(d, s)).toEqual({ ok: false, error: "a guess names at least one predicate" });
  // Every save asked the check, with the rows as they were.
  expect(s.checked.map((g) => g.preds.length)).toEqual([1, 1, 0]);
});
