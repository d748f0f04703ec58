/**
 * Every operation the worker answers, by table: the calls that need no game (what the
 * selectors list, a study's protocol and assignment, whole episodes played, the benchmarks,
 * where the worker runs) and the two seats' games (`core/game.ts`, `core/seat.ts`). The worker
 * dispatches to these (`worker.ts`); the page's client is typed from them (`client.ts`).
 *
 * @module
 */
import { BENCH_OPS } from "../core/bench";
import { GAME } from "../core/game";
import { META_OPS } from "../core/meta";
import { ROLLOUT_OPS } from "../core/rollout";
import { SEAT } from "../core/seat";
import { STUDY_OPS } from "../core/study";

/** What the worker can tell about where it runs (for tests and the status line). */
export interface Diag {
  /** `self instanceof WorkerGlobalScope`. */
  inWorker: boolean;
  /** URLs the worker fetched (its own `performance` resource timeline): includes `nopa_bg.wasm`. */
  resources: { name: string; initiatorType: string }[];
}

/** Whether this code runs in a Web Worker. */
export function inWorker(): boolean {
  // Read off the global, so the module's types need no WebWorker library (the plugin's do not have it).
  const scope = (globalThis as { WorkerGlobalScope?: abstract new () => unknown }).WorkerGlobalScope;
  return scope !== undefined && globalThis instanceof scope;
}

/** The operations on no game. */
export const STATIC = {
  ...META_OPS,
  ...STUDY_OPS,
  ...ROLLOUT_OPS,
  ...BENCH_OPS,
  /** Where the worker runs and what it fetched (for tests). */
  diag: (): Diag => ({
    inWorker: inWorker(),
    resources: performance.getEntriesByType("resource").map((e) => ({ name: e.name, initiatorType: (e as PerformanceResourceTiming).initiatorType })),
  }),
};

/** The seats, by the `start` a request names: the main agent's and the helper's. */
export const SEATS = { main: GAME, helper: SEAT };

/** A seat's name. */
export type SeatKind = keyof typeof SEATS;
