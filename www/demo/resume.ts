/**
 * The demo's side of a position in the link (core/position.ts): reopen an episode at a
 * step by replaying the visitor's actions in the worker and check the state hash the link
 * names; and the position of the game now, for "Copy link". The visitor's actions are the
 * main agent's in the main seat (the helper decides again at every step, as when a
 * recording is replayed) and the helper's in the helper seat (the planner plays the main
 * agent again); the worker's game applies a choice to the seat it was made for.
 *
 * @module
 */
import type { Action, StepRecord } from "../core/types";
import { positionFragment, type Position } from "../core/position";
import type { PlayedGame } from "../worker/client";
import type { AnyView } from "../worker/client";
import type { Role } from "./url-state";

/** Whose actions a position holds, in words for its messages. */
const WHOSE: Record<Role, string> = { main: "the main agent's", helper: "the helper's" };

const same = (a: Action, b: Action) => JSON.stringify(a) === JSON.stringify(b);

/**
 * Plays `pos` in `g` (a game just created with the link's episode and settings, in the
 * seat `role`). Resolves with `null` when it reached the link's hash, else with why not
 * (the step that could not be played, or the hash that differs). `progress` hears each
 * step played.
 */
export async function replayPosition<V extends AnyView>(g: PlayedGame<V>, pos: Position, role: Role = "main", progress?: (done: number) => void): Promise<string | null> {
  let last: Action | null = null;
  for (const [i, a] of pos.actions.entries()) {
    if (g.lastView.finished) return `the episode had already ended before step ${i + 1} of ${pos.actions.length}`;
    // A walk still under way (or the helper seat's warm-up wait) goes on by itself: chosen
    // again it would count as a new choice, which Step back undoes alone, and a walk that
    // fails at this step (its object taken meanwhile) would be refused as a choice.
    const goesOn = last !== null && g.lastView.busy && same(last, a);
    const r = await g.exchange(goesOn ? [] : [{ kind: "choose", action: a }], true);
    const applied = r.applied[0];
    if (applied && !applied.ok) return `step ${i + 1}: ${WHOSE[role]} action cannot be done (${applied.error})`;
    if (!r.record) return `step ${i + 1}: the world did not step`;
    last = a;
    progress?.(i + 1);
  }
  const got = g.lastView.hash;
  return got === pos.hash ? null : `after ${pos.actions.length} steps the state hash is ${got}, the link's is ${pos.hash}`;
}

/**
 * The position steps played end at: the seat's action and the state hash of each step
 * (`role`: the main agent's actions, or the helper's); `start` is the hash before the
 * first step (for none).
 */
export function playedPosition(records: readonly Pick<StepRecord, "actions" | "hash">[], role: Role, start: string): Position {
  const seat = role === "main" ? 0 : 1;
  return { actions: records.map((r) => r.actions[seat]), hash: records.at(-1)?.hash ?? start };
}

/** `#at=…` for the game now, in the seat `role` (the steps as the worker has them). */
export async function currentFragment<V extends AnyView>(g: PlayedGame<V>, role: Role = "main"): Promise<string> {
  const start = g.lastView.hash;
  return positionFragment(playedPosition(await g.history(), role, start));
}
