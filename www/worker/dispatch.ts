/**
 * The worker's one dispatcher: it answers each {@link Request} by the tables it is given (the
 * seats' constructors and operations, the operations on no game) and holds the one game. It
 * knows no operation by name but `free`, and loads no wasm itself (`worker.ts` gives it the
 * tables of `ops.ts`), so it can be tried on tables of stand-ins.
 *
 * @module
 */
import type { GameOp, SeatTable, Snapshot } from "../core/played";
import type { AnyView } from "../core/types";
import type { Request, Response } from "./messages";

/** A game as the dispatcher holds it: the tables type the rest. */
export interface Game {
  free(): void;
}
type AnySeat = SeatTable<Game, AnyView>;
type AnyOp = (...args: unknown[]) => unknown;

/** What the worker says of a seat's game asked for an operation its table lacks. */
const LACKS: Record<string, string> = {
  helper: "the helper seat has no such operation (it is not told the goal, nor NOPA's belief)",
  main: "the main agent's seat has no such operation",
};

export class Dispatcher {
  /** The one game, its seat and number, and how many entries of its log the page has had. */
  private held: { game: Game; seat: string; no: number; logSent: number } | null = null;
  private gameNo = 0;

  constructor(
    private readonly seats: Record<string, unknown>,
    private readonly statics: Record<string, unknown>,
  ) {}

  private seat(kind: string): AnySeat {
    return this.seats[kind] as AnySeat;
  }

  /** The snapshot of the held game: its log from where the page's copy ends, or all of it (`whole`). */
  private snapshot(h: NonNullable<Dispatcher["held"]>, whole: boolean): Snapshot {
    const from = whole ? 0 : h.logSent;
    const snap = this.seat(h.seat).snapshot(h.game, from);
    h.logSent = from + snap.log.length;
    return snap;
  }

  /** The response to `req`; a table's function that throws is the caller's to turn into an error response. */
  answer(req: Request): Response {
    const { id, op, args } = req;
    if (req.start !== undefined) {
      const make = Object.hasOwn(this.seats, req.start) && Object.hasOwn(this.seat(req.start).starts, op) ? (this.seat(req.start).starts[op] as AnyOp) : undefined;
      if (!make) return { id, ok: false, error: `unknown constructor '${op}' of seat '${req.start}'` };
      const game = make(...args) as Game;
      this.held?.game.free();
      this.held = { game, seat: req.start, no: ++this.gameNo, logSent: 0 };
      return { id, ok: true, result: null, snapshot: this.snapshot(this.held, true), created: { game: this.held.no, seat: req.start } };
    }
    if (req.game !== undefined) {
      const h = this.held;
      if (!h || h.no !== req.game) {
        // Freeing a game that is gone already is no error.
        if (op === "free") return { id, ok: true, result: null };
        return { id, ok: false, error: "this game was freed or replaced by a newer one" };
      }
      if (op === "free") {
        h.game.free();
        this.held = null;
        return { id, ok: true, result: null };
      }
      const ops = this.seat(h.seat).ops;
      const f = Object.hasOwn(ops, op) ? (ops[op] as GameOp<Game>) : undefined;
      if (!f) return { id, ok: false, error: `${op}: ${LACKS[h.seat] ?? `seat '${h.seat}' has no such operation`}` };
      const result = (f as unknown as AnyOp)(h.game, ...args);
      return f.refresh ? { id, ok: true, result, snapshot: this.snapshot(h, f.refresh === "whole") } : { id, ok: true, result };
    }
    const f = Object.hasOwn(this.statics, op) ? (this.statics[op] as AnyOp) : undefined;
    if (!f) return { id, ok: false, error: `unknown op '${op}'` };
    return { id, ok: true, result: f(...args) };
  }
}
