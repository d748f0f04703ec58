/**
 * The Teach card's measurement of inverse planning: one episode played twice in a worker
 * of its own, the built-in planner playing the main agent, once with inverse planning and
 * once without (every other setting as the card has it), and the helper's F1 after each
 * step of each run, as the worker computes it. Nothing is estimated here: the figures the
 * card shows are the worker's series.
 *
 * @module
 */
import type { HelperKind, HelperOptions, TaskType } from "../core/types";
import { NopaWorker } from "../worker/client";

export interface MeasuredEpisode {
  apartment: number;
  task: TaskType;
  seed: number;
  helper: HelperKind;
}

/** The F1 after each step (from step 1) with inverse planning (`on`) and without (`off`). */
export interface InversePlanningRuns {
  on: number[];
  off: number[];
}

/**
 * Plays `ep` for up to `steps` steps (fewer if the task is done first) with `options` and
 * inverse planning on, then off, in a worker started from `workerUrl` and ended after.
 * `progress` hears each run's step count as it goes. Rejects with the worker's message.
 */
export async function measureInversePlanning(
  workerUrl: URL,
  ep: MeasuredEpisode,
  options: HelperOptions,
  steps: number,
  progress: (run: "on" | "off", step: number) => void = () => undefined,
): Promise<InversePlanningRuns> {
  const nw = NopaWorker.start(workerUrl);
  try {
    await nw.ready;
    const run = async (on: boolean): Promise<number[]> => {
      const g = await nw.main.create(ep.apartment, ep.task, ep.seed, ep.helper, { ...options, inverse_planning: on });
      await g.setAutopilot(true);
      while (!g.lastView.finished && g.lastView.step < steps) {
        const r = await g.exchange([], true);
        if (!r.record) break;
        progress(on ? "on" : "off", g.lastView.step);
      }
      return [...g.lastF1];
    };
    const on = await run(true);
    const off = await run(false);
    return { on, off };
  } finally {
    nw.terminate();
  }
}

/** The F1 after step `s` of a run (its last value if the task was done before), or `null` if it never got a step. */
export function f1At(series: readonly number[], s: number): number | null {
  if (!series.length) return null;
  return series[Math.min(s, series.length) - 1] ?? null;
}
