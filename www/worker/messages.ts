/**
 * The messages between the page (`client.ts`) and the Web Worker that owns the wasm game
 * (`worker.ts`): the envelope of every operation of `ops.ts`, and one guard ({@link isHello}).
 *
 * - Once its wasm module is instantiated the worker posts one {@link Hello}
 *   (`{ready: true, inWorker}`), or `{ready: false, error}` if loading failed.
 * - Then the page sends {@link Request}s; the worker answers each with exactly one
 *   {@link Response}, in the order the requests came (it handles one message at a time).
 * - A request names its operation and arguments, and which table it is for: a seat's
 *   constructor (`start`: `"main"` or `"helper"`), an operation on the worker's game (`game`:
 *   its number), or neither (the operations on no game).
 * - The worker holds one game at a time. A constructor replaces (and frees) the previous one;
 *   its reply carries the new game's number and seat. A request for a game that was replaced
 *   fails instead of acting on the new one, and an operation the game's seat does not have
 *   fails naming the seat: the helper seat has no operation that tells the goal.
 * - The reply to a constructor, and to an operation that changes what the page draws, carries
 *   the game's fresh snapshot (view, belief, new log entries, F1), so a step needs one round trip.
 *
 * @module
 */
import type { Snapshot } from "../core/played";
import type { SeatKind } from "./ops";

/** A request from the page. `id` is unique per page and echoed in the response. */
export interface Request {
  id: number;
  op: string;
  args: unknown[];
  /** The game number, for an operation on the worker's game. */
  game?: number;
  /** The seat whose constructor `op` is. */
  start?: SeatKind;
}

/** The worker's answer to the request with the same `id`. */
export type Response =
  | {
      id: number;
      ok: true;
      result: unknown;
      /** The game's fresh snapshot (constructors, and operations that change the state). */
      snapshot?: Snapshot;
      /** A constructor's new game: its number and seat. */
      created?: { game: number; seat: SeatKind };
    }
  | { id: number; ok: false; error: string };

/** The worker's first message, once the wasm module is loaded (or failed to load). */
export type Hello = { ready: true; inWorker: boolean } | { ready: false; error: string };

/** Anything the worker posts. */
export type WorkerMessage = Hello | Response;

/** True for the worker's {@link Hello} (it has `ready` and no `id`). */
export function isHello(m: WorkerMessage): m is Hello {
  return "ready" in m && !("id" in m);
}
