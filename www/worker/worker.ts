/**
 * The module Web Worker that owns the wasm game: the page's main thread never plans. It
 * loads the wasm module, posts a {@link Hello}, then answers each {@link Request} with one
 * {@link Response}, one message at a time, in order (see `messages.ts`), by the tables of
 * `ops.ts`: one dispatcher, no operation written here. Started by `client.ts` with
 * `new Worker(new URL("./worker.js", import.meta.url), { type: "module" })`.
 *
 * @module
 */
import { initNopa } from "../core/raw";
import type { GameOp, SeatTable, Snapshot } from "../core/played";
import type { AnyView } from "../core/types";
import { message } from "../core/text";
import { SEATS, STATIC, inWorker, type SeatKind } from "./ops";
import type { Hello, Request, Response } from "./messages";

const scope = self as unknown as DedicatedWorkerGlobalScope;

/** A wasm game, as the dispatcher holds it: the tables type the rest. */
interface Game {
  free(): void;
}
type AnySeat = SeatTable<Game, AnyView>;
type AnyOp = (...args: unknown[]) => unknown;

/** The one game this worker holds, its seat and number, and how many entries of its log the page has had. */
let held: { game: Game; seat: SeatKind; no: number; logSent: number } | null = null;
let gameNo = 0;

function seat(kind: SeatKind): AnySeat {
  return SEATS[kind] as unknown as AnySeat;
}

/** The snapshot of the held game: its log from where the page's copy ends, or all of it (`whole`). */
function snapshot(h: NonNullable<typeof held>, whole: boolean): Snapshot {
  const from = whole ? 0 : h.logSent;
  const snap = seat(h.seat).snapshot(h.game, from);
  h.logSent = from + snap.log.length;
  return snap;
}

function answer(req: Request): Response {
  const { id, op, args } = req;
  if (req.start !== undefined) {
    const make = Object.hasOwn(SEATS, req.start) ? (seat(req.start).starts[op] as AnyOp | undefined) : undefined;
    if (!make) return { id, ok: false, error: `unknown constructor '${op}' of seat '${req.start}'` };
    const game = make(...args) as Game;
    held?.game.free();
    held = { game, seat: req.start, no: ++gameNo, logSent: 0 };
    return { id, ok: true, result: null, snapshot: snapshot(held, true), created: { game: held.no, seat: held.seat } };
  }
  if (req.game !== undefined) {
    const h = held;
    if (!h || h.no !== req.game) {
      // Freeing a game that is gone already is no error.
      if (op === "free") return { id, ok: true, result: null };
      return { id, ok: false, error: "this game was freed or replaced by a newer one" };
    }
    if (op === "free") {
      h.game.free();
      held = null;
      return { id, ok: true, result: null };
    }
    const ops = seat(h.seat).ops;
    const f = Object.hasOwn(ops, op) ? (ops[op] as GameOp<Game>) : undefined;
    if (!f) {
      const why = h.seat === "helper" ? "the helper seat has no such operation (it is not told the goal, nor NOPA's belief)" : "the main agent's seat has no such operation";
      return { id, ok: false, error: `${op}: ${why}` };
    }
    const result = (f as unknown as AnyOp)(h.game, ...args);
    return f.refresh ? { id, ok: true, result, snapshot: snapshot(h, f.refresh === "whole") } : { id, ok: true, result };
  }
  const f = Object.hasOwn(STATIC, op) ? (STATIC[op as keyof typeof STATIC] as AnyOp) : undefined;
  if (!f) return { id, ok: false, error: `unknown op '${op}'` };
  return { id, ok: true, result: f(...args) };
}

/** Set if the wasm module failed to load: every request fails with it. */
let unloaded: string | null = null;

function handle(req: Request): Response {
  if (unloaded !== null) return { id: req.id, ok: false, error: `nopa did not load: ${unloaded}` };
  try {
    return answer(req);
  } catch (e) {
    return { id: req.id, ok: false, error: message(e) };
  }
}

// Requests that arrive while the wasm module loads wait here, in order.
const early: Request[] = [];
let loaded = false;

scope.addEventListener("message", (e: MessageEvent<Request>) => {
  if (!loaded) early.push(e.data);
  else scope.postMessage(handle(e.data));
});

// Next to this script (the page's worker.js, or npm/pkg/worker.js beside the glue).
initNopa(new URL("./nopa_bg.wasm", import.meta.url)).then(
  () => {
    loaded = true;
    const hello: Hello = { ready: true, inWorker: inWorker() };
    scope.postMessage(hello);
    for (const r of early.splice(0)) scope.postMessage(handle(r));
  },
  (e: unknown) => {
    const hello: Hello = { ready: false, error: message(e) };
    scope.postMessage(hello);
    // Nothing can be answered properly: fail whatever is waiting and whatever comes.
    unloaded = hello.error;
    loaded = true;
    for (const r of early.splice(0)) scope.postMessage(handle(r));
  },
);
