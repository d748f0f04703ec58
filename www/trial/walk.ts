/**
 * A participant's choice played out: the choice, then the rest of its walk one step at a
 * time, each step drawn and its row stored (awaited) before the worker is asked for the
 * next. The one walk loop of the experiment page and the jsPsych plugin; each keeps its
 * own storage (IndexedDB, `on_step`) and its own ending.
 *
 * @module
 */
import type { Choice, StepRecord, View } from "../core/nopa";
import { stepMessage } from "../plan/panel";
import type { WorkerGame } from "../worker/client";

export interface WalkHooks {
  /** Draws the worker's reply. */
  draw(v: View): void;
  /** Stores one step's row; the walk waits for it. `think` is the reaction time (ms) on the choice's first step, 0 after. */
  store(rec: StepRecord, think: number, helperMs: number | null, top3: [string, number][], v: View): Promise<void>;
  /** Shows a line in the status bar. */
  status(text: string): void;
  /** The pause between the steps of a walk (ms), so that it is seen; 0 for none. */
  stepMs: number;
  /** True once the trial is gone: nothing more is drawn, stored or asked of the worker. */
  stopped?: () => boolean;
}

/** How a choice ended: refused (the reason is on the status bar), the episode over, the walk over (take input again), or the trial gone. */
export type WalkEnd = { end: "refused"; error: string } | { end: "finished"; view: View } | { end: "idle"; view: View } | { end: "stopped" };

/** Plays `c` and the rest of its walk; a worker or storage failure rejects. */
export async function playChoice(game: WorkerGame, c: Choice, think: number, h: WalkHooks): Promise<WalkEnd> {
  const stopped = h.stopped ?? (() => false);
  h.status(`${c.label}…`);
  let r = await game.exchange([{ kind: "choose", action: c.action }], true);
  if (stopped()) return { end: "stopped" };
  const applied = r.applied[0];
  if (applied && !applied.ok) {
    h.draw(r.view);
    h.status(`Can't ${c.label.toLowerCase()}: ${applied.error}.`);
    return { end: "refused", error: applied.error };
  }
  while (r.record) {
    h.draw(r.view);
    await h.store(r.record, think, r.helperMs, r.top3, r.view);
    if (stopped()) return { end: "stopped" };
    think = 0;
    const text = stepMessage(r.record, r.view);
    if (text !== null) h.status(text);
    if (r.view.finished || !r.view.busy) break;
    if (h.stepMs > 0) await new Promise((res) => setTimeout(res, h.stepMs));
    if (stopped()) return { end: "stopped" };
    r = await game.exchange([], true);
    if (stopped()) return { end: "stopped" };
  }
  return r.view.finished ? { end: "finished", view: r.view } : { end: "idle", view: r.view };
}
