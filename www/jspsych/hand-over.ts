/**
 * Handing a step's row to the trial's `on_step`, with retries: a store that rejects (or
 * throws) is tried again after 1, 2, 4 and 8 s, so a connection that drops for a few
 * seconds loses nothing, and a store that keeps failing ends the trial after about 15 s
 * instead of holding the participant for ever. The same rule in a live trial and in
 * simulation; only the waiting differs (a live trial shows it and lets the participant
 * try again at once).
 *
 * @module
 */
import type { StepRow } from "../gen/StepRow";
import { message } from "../core/text";

/** The waits between the attempts (ms): one attempt, then one more after each. */
export const RETRY_DELAYS_MS: readonly number[] = [1000, 2000, 4000, 8000];

/** An attempt that failed, with what comes next. */
export interface Failure {
  step: number;
  /** The attempt that failed (1 is the first). */
  attempt: number;
  /** How many attempts there are in all. */
  attempts: number;
  error: string;
  /** The wait before the next attempt (ms). */
  delayMs: number;
}

/** `on_step` did not take a row in any of its attempts: the trial ends with this. */
export class OnStepFailed extends Error {
  constructor(
    readonly step: number,
    readonly attempts: number,
    why: string,
  ) {
    super(`jsPsychOwah: on_step failed at step ${step} after ${attempts} attempts: ${why}`);
  }
}

/**
 * Hands `row` to `onStep` until it takes it (its Promise resolves, or it returns). After
 * a failure, `wait` is awaited before the next attempt (it may end sooner than the delay
 * it is given). Resolves `true` once the row is taken, `false` if `stopped()` turned true
 * meanwhile (the trial is gone; nothing more is tried); rejects with {@link OnStepFailed}
 * after the last attempt.
 */
export async function handOver(
  row: StepRow,
  onStep: (row: StepRow) => void | Promise<void>,
  wait: (f: Failure) => Promise<void>,
  stopped: () => boolean,
  delays: readonly number[] = RETRY_DELAYS_MS,
): Promise<boolean> {
  const attempts = delays.length + 1;
  for (let attempt = 1; ; attempt++) {
    if (stopped()) return false;
    try {
      await onStep(row);
      return true;
    } catch (e) {
      if (stopped()) return false;
      if (attempt === attempts) throw new OnStepFailed(row.step, attempts, message(e));
      await wait({ step: row.step, attempt, attempts, error: message(e), delayMs: delays[attempt - 1]! });
    }
  }
}
