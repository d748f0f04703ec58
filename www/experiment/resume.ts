/**
 * Going on after a reload: the trial's stored step rows are replayed in the worker from
 * the trial's start, every state hash checked there, and the replay must end where the
 * rows end (same step, same state hash), or the trial is not restored at all.
 *
 * @module
 */
import type { Row, StepRow } from "../core/nopa";

/** The step rows of trial `trialIndex` among a participant's rows, in the order stored. */
export function stepRowsOf(rows: Row[], trialIndex: number): (Row & StepRow)[] {
  return rows.filter((r): r is Row & StepRow => r.trial_type === "nopa-step" && r.trial_index === trialIndex);
}

/** The recording of a fresh trial (`startJson`, the worker's) with the stored steps as its steps. */
export function recordingOf(startJson: string, steps: StepRow[]): string {
  const rec = JSON.parse(startJson) as { steps: unknown[] };
  rec.steps = steps.map((r) => ({ main: r.main_action, helper: r.helper_action, hash: r.hash }));
  return JSON.stringify(rec);
}

/** Throws unless the replay ended where the stored rows end. */
export function checkResumed(reached: { step: number; hash: string }, steps: StepRow[]): void {
  const last = steps[steps.length - 1];
  if (!last) return;
  if (reached.hash !== last.hash || reached.step !== last.step) {
    throw new Error(`the replayed trial is at step ${reached.step} with hash ${reached.hash}, the stored rows end at step ${last.step} with ${last.hash}`);
  }
}

/** What resuming needs of the worker: the fresh trial's recording, and a replay of one. */
export interface Replayer<G> {
  fresh: G;
  recordingJson(g: G): Promise<string>;
  replay(json: string): Promise<G>;
  reached(g: G): { step: number; hash: string };
}

/** The trial's game as the rows left it: the fresh game if none were stored, else the checked replay. */
export async function resume<G>(r: Replayer<G>, steps: StepRow[]): Promise<{ game: G; replayed: number }> {
  if (!steps.length) return { game: r.fresh, replayed: 0 };
  const game = await r.replay(recordingOf(await r.recordingJson(r.fresh), steps));
  checkResumed(r.reached(game), steps);
  return { game, replayed: steps.length };
}
