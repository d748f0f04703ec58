/** The page's one worker (jspsych/page-worker.ts): lent to trial after trial, stopped only when asked, replaced once unusable. */
import { expect, test } from "vitest";
import type { NopaWorker } from "../worker/client";
import { leaseWorker } from "../jspsych/page-worker";

function fakeWorker() {
  const w = { alive: true, stopped: 0, terminate: () => ((w.stopped += 1), (w.alive = false)) };
  return w;
}

test("trials in turn share one worker; a stop from an earlier trial cannot stop a later one's", () => {
  const started: ReturnType<typeof fakeWorker>[] = [];
  const start = () => {
    const w = fakeWorker();
    started.push(w);
    return w as unknown as NopaWorker;
  };
  const a = leaseWorker(start);
  a.release(false);
  const b = leaseWorker(start);
  expect(b.worker).toBe(a.worker);
  expect(started).toHaveLength(1);
  // Trial b was ended from outside, but a trial c had it already: c keeps it.
  const c = leaseWorker(start);
  b.release(true);
  expect(started[0]!.stopped).toBe(0);
  // c ended from outside: stopped; the next trial gets a new one.
  c.release(true);
  expect(started[0]!.stopped).toBe(1);
  const d = leaseWorker(start);
  expect(started).toHaveLength(2);
  expect(d.worker).toBe(started[1]);
  d.release(false);
});

test("a worker that can no longer answer is stopped and replaced", () => {
  const start = () => fakeWorker() as unknown as NopaWorker;
  // The module's worker lives on from the test before: whichever it is, it fails now.
  const a = leaseWorker(start);
  a.release(false);
  const first = a.worker as unknown as ReturnType<typeof fakeWorker>;
  first.alive = false;
  const b = leaseWorker(start);
  expect(first.stopped).toBe(1);
  expect(b.worker).not.toBe(a.worker);
  b.release(false);
});
