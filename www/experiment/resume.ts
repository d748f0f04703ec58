/**
 * Going on after a reload: the trial's stored step rows are played on in the worker from the
 * trial's start (`forTrial` with its steps: every action and state hash checked there, the
 * helper and the main agent deciding again), and the game must end where the rows end (same
 * step, same state hash), or the trial is not restored at all. The page never rebuilds a
 * recording: in the helper seat a recording holds the goal.
 *
 * @module
 */
import type { PlayedStep, Row, StepRow, TrialPlan } from "../core/types";
import type { AnyView, NopaWorker, PlayedGame } from "../worker/client";
import type { Study } from "./study";

/** The step rows of trial `trialIndex` among a participant's rows, in the order stored. */
export function stepRowsOf(rows: Row[], trialIndex: number): (Row & StepRow)[] {
  return rows.filter((r): r is Row & StepRow => r.trial_type === "nopa-step" && r.trial_index === trialIndex);
}

/** The stored steps as the worker plays them on: each step's two actions and state hash. */
export function playedSteps(steps: StepRow[]): PlayedStep[] {
  return steps.map((r) => ({ main: r.main_action, helper: r.helper_action, hash: r.hash }));
}

/** Throws unless the replay ended where the stored rows end. */
export function checkResumed(reached: { step: number; hash: string }, steps: StepRow[]): void {
  const last = steps[steps.length - 1];
  if (!last) return;
  if (reached.hash !== last.hash || reached.step !== last.step) {
    throw new Error(`the replayed trial is at step ${reached.step} with hash ${reached.hash}, the stored rows end at step ${last.step} with ${last.hash}`);
  }
}

/**
 * The trial's game as the rows left it: `open` starts it with the stored steps played on (none:
 * a fresh trial), and the game it gives must have reached the last row.
 */
export async function resume<G extends { lastView: { step: number; hash: string } }>(open: (steps: PlayedStep[]) => Promise<G>, steps: StepRow[]): Promise<{ game: G; replayed: number }> {
  const game = await open(playedSteps(steps));
  checkResumed(game.lastView, steps);
  return { game, replayed: steps.length };
}

/**
 * The game of trial `t` of the study: started fresh, then (after a reload) replayed from its
 * stored steps. A helper seat is played on in the worker from its steps (its recording holds
 * the goal, so the page gets none before the end), the main agent deciding again as it did.
 */
export async function loadTrial(nw: NopaWorker, s: Study, t: TrialPlan): Promise<{ game: PlayedGame<AnyView>; replayed: number }> {
  const steps = stepRowsOf(await s.db.rowsOf(s.progress.study, s.progress.participant), t.trial_index);
  const pr = s.progress;
  const owner = { study: pr.study, participant: pr.participant, session: pr.session ?? "" };
  return resume<PlayedGame<AnyView>>((played) => (t.role === "helper" ? nw.seat.forTrial(t, owner, played) : nw.main.forTrial(t, owner, played)), steps);
}
