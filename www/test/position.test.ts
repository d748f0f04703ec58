/**
 * The position in a link (core/position.ts): a hand-worked fragment, round trips of every
 * kind of action, the notices for fragments that do not read, and the position the demo
 * copies from the steps played (demo/resume.ts) in either seat.
 */
import { describe, expect, test } from "vitest";
import type { Action } from "../core/types";
import { decodePosition, encodePosition, positionFragment, readPositionFragment } from "../core/position";
import { playedPosition } from "../demo/resume";

const HASH = "c2ddc48c373b18ec";
const walk8: Action = { type: "walktowards", target: { object: 8 } };

describe("encodePosition", () => {
  test("a hand-worked position: five steps of one walk, a grab, a walk to furniture, a putback", () => {
    const actions: Action[] = [
      walk8,
      walk8,
      walk8,
      walk8,
      walk8,
      { type: "grab", obj: 8 },
      { type: "walktowards", target: { furniture: 18 } },
      { type: "walktowards", target: { furniture: 18 } },
      { type: "putback", obj: 8, furniture: 18 },
    ];
    expect(encodePosition({ actions, hash: HASH })).toBe(`9.${HASH}.wo8*5.g8.wf18*2.bp8f18`);
    expect(positionFragment({ actions, hash: HASH })).toBe(`#at=9.${HASH}.wo8*5.g8.wf18*2.bp8f18`);
  });

  test("no steps: the count and the hash alone", () => {
    expect(encodePosition({ actions: [], hash: HASH })).toBe(`0.${HASH}`);
    expect(decodePosition(`0.${HASH}`)).toEqual({ actions: [], hash: HASH });
  });

  test("every kind of action comes back as it went", () => {
    const actions: Action[] = [
      { type: "noop" },
      { type: "noop" },
      { type: "walktowards", target: { room: 3 } },
      { type: "walktowards", target: { furniture: 14 } },
      { type: "walktowards", target: { object: 21 } },
      { type: "walktowards", target: { agent: "helper" } },
      { type: "walktowards", target: { agent: "main" } },
      { type: "grab", obj: 0 },
      { type: "give", obj: 12 },
      { type: "open", furniture: 7 },
      { type: "close", furniture: 7 },
      { type: "putback", obj: 3, furniture: 14 },
      { type: "putin", obj: 5, furniture: 13 },
      { type: "putin", obj: 5, furniture: 13 },
    ];
    const s = encodePosition({ actions, hash: HASH });
    expect(s).toBe(`14.${HASH}.n*2.wr3.wf14.wo21.wah.wam.g0.v12.o7.c7.bp3f14.bi5f13*2`);
    expect(decodePosition(s)).toEqual({ actions, hash: HASH });
    expect(readPositionFragment(`#at=${s}`)).toEqual({ actions, hash: HASH });
  });

  test("250 steps of walks and grabs fit in a short fragment", () => {
    const actions: Action[] = [];
    for (let i = 0; actions.length < 250; i++) {
      for (let k = 0; k < 7 && actions.length < 249; k++) actions.push({ type: "walktowards", target: { object: i % 30 } });
      actions.push({ type: "grab", obj: i % 30 });
    }
    const f = positionFragment({ actions, hash: HASH });
    expect(f.length).toBeLessThan(600);
    expect(readPositionFragment(f)).toEqual({ actions, hash: HASH });
  });
});

describe("fragments that do not read", () => {
  test("no position in the fragment", () => {
    expect(readPositionFragment("")).toBeNull();
    expect(readPositionFragment("#other=1")).toBeNull();
  });

  test("each is named", () => {
    expect(() => decodePosition("x.c2ddc48c373b18ec")).toThrow(/does not start with a number of steps/);
    expect(() => decodePosition("2.c2ddc48c")).toThrow(/"c2ddc48c" is not a state hash/);
    expect(() => decodePosition(`2.${HASH}.wo8.zz9`)).toThrow(/piece 2, "zz9", is not an action/);
    expect(() => decodePosition(`2.${HASH}.wo8*0`)).toThrow(/piece 1, "wo8\*0", is not an action/);
    expect(() => decodePosition(`3.${HASH}.wo8*2`)).toThrow(/it says 3 steps but its actions make 2/);
    expect(() => readPositionFragment(`#at=1.${HASH}.bp8`)).toThrow(/"bp8", is not an action/);
  });
});

describe("playedPosition (the demo's Copy link, either seat)", () => {
  const walk = { type: "walktowards", target: { object: 8 } } as const;
  const records = [
    { actions: [walk, { type: "noop" }], hash: "00000000000000a1" },
    { actions: [walk, { type: "noop" }], hash: "00000000000000a2" },
    { actions: [{ type: "grab", obj: 8 }, { type: "open", furniture: 10 }], hash: "00000000000000a3" },
  ] as Parameters<typeof playedPosition>[0];

  test("the main seat's link holds the main agent's actions, the helper seat's the helper's, each with the last hash", () => {
    expect(encodePosition(playedPosition(records, "main", "ffffffffffffffff"))).toBe("3.00000000000000a3.wo8*2.g8");
    expect(encodePosition(playedPosition(records, "helper", "ffffffffffffffff"))).toBe("3.00000000000000a3.n*2.o10");
  });

  test("no step played: the hash before the first step", () => {
    expect(encodePosition(playedPosition([], "helper", "ffffffffffffffff"))).toBe("0.ffffffffffffffff");
  });
});
