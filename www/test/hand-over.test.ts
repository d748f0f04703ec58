/** Handing a row to `on_step` (jspsych/hand-over.ts): how often, after which waits, and when it gives up. */
import { expect, test } from "vitest";
import type { StepRow } from "../gen/StepRow";
import { handOver, OnStepFailed, RETRY_DELAYS_MS, type Failure } from "../jspsych/hand-over";

const row = { step: 7 } as StepRow;

/** An `on_step` that fails its first `n` calls (rejecting, or throwing when `sync`), then takes the row. */
function failing(n: number, sync = false) {
  const calls: number[] = [];
  const fn = (r: StepRow) => {
    calls.push(r.step);
    if (calls.length > n) return;
    if (sync) throw new Error(`no ${calls.length}`);
    return Promise.reject(new Error(`no ${calls.length}`));
  };
  return { fn, calls };
}

test("a row taken at once waits for nothing", async () => {
  const waits: Failure[] = [];
  const s = failing(0);
  expect(await handOver(row, s.fn, async (f) => void waits.push(f), () => false)).toBe(true);
  expect(s.calls).toEqual([7]);
  expect(waits).toEqual([]);
});

test("each failure waits 1, 2, 4, 8 s before the next attempt, and says which attempt comes", async () => {
  const waits: Failure[] = [];
  const s = failing(3, true);
  expect(await handOver(row, s.fn, async (f) => void waits.push(f), () => false)).toBe(true);
  expect(s.calls).toEqual([7, 7, 7, 7]);
  expect(waits.map((w) => [w.attempt, w.delayMs, w.error])).toEqual([
    [1, 1000, "no 1"],
    [2, 2000, "no 2"],
    [3, 4000, "no 3"],
  ]);
  expect(waits.every((w) => w.attempts === 5 && w.step === 7)).toBe(true);
  expect(RETRY_DELAYS_MS).toEqual([1000, 2000, 4000, 8000]);
});

test("after five failures it gives up, naming the step, the attempts and the last reason", async () => {
  const s = failing(99);
  const err = await handOver(row, s.fn, async () => undefined, () => false).catch((e: unknown) => e);
  expect(err).toBeInstanceOf(OnStepFailed);
  expect((err as Error).message).toBe("jsPsychOwah: on_step failed at step 7 after 5 attempts: no 5");
  expect(s.calls).toHaveLength(5);
});

test("a trial that is gone tries no more and reports the row untaken", async () => {
  let gone = false;
  const s = failing(99);
  const taken = await handOver(row, s.fn, async () => void (gone = true), () => gone);
  expect(taken).toBe(false);
  expect(s.calls).toHaveLength(1);
});
