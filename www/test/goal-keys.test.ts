/**
 * What the G key goes through (plan/goal-keys.ts): for each goal part not done, the objects
 * still missing (a closed container first, so Enter can open it), then the part's
 * furniture; each entity once. Worked out by hand on a small view.
 */
import { expect, test } from "vitest";
import type { FurnitureView, GoalView, ObjectView, View } from "../core/types";
import { goalKeys } from "../plan/goal-keys";

const furn = (id: number, openable = false, open = false): FurnitureView => ({ id, class: "f", label: `f${id}`, rect: [0, 0, 1, 1], stand: [0, 0], openable, open });
const obj = (id: number, place: ObjectView["place"]): ObjectView => ({ id, class: "c", label: `o${id}`, place });
const part = (furniture: number, have: number, need: number, missing: number[]): GoalView => ({ text: "", have, need, class: "c", furniture, rel: "on" as GoalView["rel"], missing });

function view(goal: GoalView[]): View {
  return {
    goal,
    objects: [obj(0, { on: 1 }), obj(1, { in: 2 }), obj(2, { in: 3 }), obj(3, { held: ["main", "left"] as never })],
    // 2: a closed fridge; 3: an open cabinet; 1: a table.
    apartment: { furniture: [furn(0), furn(1), furn(2, true, false), furn(3, true, true)] },
  } as unknown as View;
}

test("missing objects, a closed container before its contents, then the furniture", () => {
  expect(goalKeys(view([part(0, 0, 3, [0, 1, 2])]))).toEqual(["object:0", "furniture:2", "object:1", "object:2", "furniture:0"]);
});

test("a part already done is skipped; an entity named twice is visited once", () => {
  expect(goalKeys(view([part(0, 2, 2, [0]), part(1, 0, 2, [1, 3]), part(2, 1, 2, [1])]))).toEqual(["furniture:2", "object:1", "object:3", "furniture:1"]);
});

test("an unknown object id is passed over; nothing to do is no key", () => {
  expect(goalKeys(view([part(0, 0, 1, [9])]))).toEqual(["furniture:0"]);
  expect(goalKeys(view([]))).toEqual([]);
});
