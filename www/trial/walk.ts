/**
 * A participant's choice played out: the choice, then the rest of its walk one step at a
 * time, each step drawn and its row stored (awaited) before the worker is asked for the
 * next. The one walk loop of the experiment page and the jsPsych plugin, in either seat;
 * each page keeps its own storage (IndexedDB, `on_step`) and its own ending.
 *
 * @module
 */
import type { Choice, StepRecord } from "../core/types";
import type { PlayedGame } from "../worker/client";
import type { AnyView, TickResult } from "../worker/client";

export interface WalkHooks<V extends AnyView> {
  /** Draws the worker's reply. */
  draw(v: V): void;
  /** Stores one step's row; the walk waits for it. `think` is the reaction time (ms) on the choice's first step, 0 after. */
  store(rec: StepRecord, think: number, v: V): Promise<void>;
  /** Shows a line in the status bar. */
  status(text: string): void;
  /** What the status bar says after a step (`null`: leave it as it is), by the seat's rule. */
  said(rec: StepRecord, v: V): string | null;
  /** The pause between the steps of a walk (ms), so that it is seen; 0 for none. */
  stepMs: number;
  /** True once the trial is gone: nothing more is drawn, stored or asked of the worker. */
  stopped?: () => boolean;
}

/** How a choice ended: refused (the reason is on the status bar), the episode over, the walk over (take input again), or the trial gone. */
export type WalkEnd<V extends AnyView> = { end: "refused"; error: string } | { end: "finished"; view: V } | { end: "idle"; view: V } | { end: "stopped" };

/** Plays `c` and the rest of its walk; a worker or storage failure rejects. */
export async function playChoice<V extends AnyView>(game: PlayedGame<V>, c: Choice, think: number, h: WalkHooks<V>): Promise<WalkEnd<V>> {
  const stopped = h.stopped ?? (() => false);
  h.status(`${c.label}…`);
  const r = await game.exchange([{ kind: "choose", action: c.action }], true);
  if (stopped()) return { end: "stopped" };
  const applied = r.applied[0];
  if (applied && !applied.ok) {
    h.draw(r.view);
    h.status(`Can't ${c.label.toLowerCase()}: ${applied.error}.`);
    return { end: "refused", error: applied.error };
  }
  return goOn(game, r, think, h);
}

/**
 * Plays the steps that need no input (the helper seat's warm-up, a walk under way) until the
 * world waits for the participant or the episode is over.
 */
export async function playOn<V extends AnyView>(game: PlayedGame<V>, h: WalkHooks<V>): Promise<WalkEnd<V>> {
  const r = await game.exchange([], true);
  if (h.stopped?.()) return { end: "stopped" };
  return goOn(game, r, 0, h);
}

async function goOn<V extends AnyView>(game: PlayedGame<V>, r: TickResult<V>, think: number, h: WalkHooks<V>): Promise<WalkEnd<V>> {
  const stopped = h.stopped ?? (() => false);
  while (r.record) {
    h.draw(r.view);
    await h.store(r.record, think, r.view);
    if (stopped()) return { end: "stopped" };
    think = 0;
    const text = h.said(r.record, r.view);
    if (text !== null) h.status(text);
    if (r.view.finished || !r.view.busy) break;
    if (h.stepMs > 0) await new Promise((res) => setTimeout(res, h.stepMs));
    if (stopped()) return { end: "stopped" };
    r = await game.exchange([], true);
    if (stopped()) return { end: "stopped" };
  }
  return r.view.finished ? { end: "finished", view: r.view } : { end: "idle", view: r.view };
}
