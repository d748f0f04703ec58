/**
 * The demo's side of a position in the link (core/position.ts): reopen an episode at a
 * step by replaying the main agent's actions in the worker (the helper decides again at
 * every step, as when a recording is replayed) and check the state hash the link names;
 * and the position of the game now, for "Copy link".
 *
 * @module
 */
import type { Action } from "../core/nopa";
import { positionFragment, type Position } from "../core/position";
import type { WorkerGame } from "../worker/client";

/**
 * Plays `pos` in `g` (a game just created with the link's episode and settings). Resolves
 * with `null` when it reached the link's hash, else with why not (the step that could not
 * be played, or the hash that differs). `progress` hears each step played.
 */
export async function replayPosition(g: WorkerGame, pos: Position, progress?: (done: number) => void): Promise<string | null> {
  for (const [i, a] of pos.actions.entries()) {
    if (g.lastView.finished) return `the episode had already ended before step ${i + 1} of ${pos.actions.length}`;
    const r = await g.exchange([{ kind: "choose", action: a }], true);
    const applied = r.applied[0];
    if (applied && !applied.ok) return `step ${i + 1}: the main agent's action cannot be done (${applied.error})`;
    if (!r.record) return `step ${i + 1}: the world did not step`;
    progress?.(i + 1);
  }
  const got = g.lastView.hash;
  return got === pos.hash ? null : `after ${pos.actions.length} steps the state hash is ${got}, the link's is ${pos.hash}`;
}

/**
 * The position a recording's JSON (`Export episode`'s format) ends at: the main agent's
 * action and the state hash of each step; `start` is the hash before the first step
 * (the recording has none of its own).
 */
export function recordedPosition(json: string, start: string): Position {
  const r = JSON.parse(json) as { steps?: { main: Action; hash: string }[] };
  const st = r.steps ?? [];
  return { actions: st.map((s) => s.main), hash: st.at(-1)?.hash ?? start };
}

/** `#at=…` for the game now (its recording as the worker has it). */
export async function currentFragment(g: WorkerGame): Promise<string> {
  const start = g.lastView.hash;
  return positionFragment(recordedPosition(await g.recordingJson(), start));
}
