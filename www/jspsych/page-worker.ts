/**
 * The page's one nopa worker, lent to one O-WAH trial at a time: the wasm module is fetched
 * and compiled once per page, not once per trial (each trial starts its own game in it,
 * which replaces the last one). A worker that failed or was stopped is replaced by a new
 * one at the next trial.
 *
 * @module
 */
import type { NopaWorker } from "../worker/client";

/** One trial's use of the page's worker. */
export interface WorkerLease {
  readonly worker: NopaWorker;
  /**
   * Gives the worker back. With `stop` (the trial was ended from outside, perhaps while the
   * helper was thinking) the worker is stopped at once, unless a later trial holds it by now.
   */
  release(stop: boolean): void;
}

/** The page's worker, and the lease of the trial that holds it now. */
const page: { shared: NopaWorker | null; holder: WorkerLease | null } = { shared: null, holder: null };

/** The page's worker, started by `start` if there is none that can still answer. */
export function leaseWorker(start: () => NopaWorker): WorkerLease {
  if (!page.shared?.alive) {
    // One whose wasm module was refused still runs, idle: stopped, not left behind.
    page.shared?.terminate();
    page.shared = start();
  }
  const worker = page.shared;
  const lease: WorkerLease = {
    worker,
    release(stop) {
      if (page.holder !== lease) return;
      page.holder = null;
      if (stop && page.shared === worker) {
        worker.terminate();
        page.shared = null;
      }
    },
  };
  page.holder = lease;
  return lease;
}
