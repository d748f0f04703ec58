/**
 * The page's side of the worker (`messages.ts`): {@link NopaWorker} starts the module worker
 * and matches responses to requests. Its methods are the worker's tables (`ops.ts`), typed
 * from them and sent by one function: the operations on no game (`nw.meta()`,
 * `nw.checkProtocol(json)`, …), each seat's constructors (`nw.main.create(…)`,
 * `nw.seat.forTrial(…)`) and, on the game a constructor resolves with, its seat's operations
 * ({@link MainGame}, {@link SeatGame}), each returning a Promise. The wasm module is loaded only
 * in the worker: this file imports nothing but types from `core/`.
 *
 * ```ts
 * const nw = NopaWorker.start(workerUrl); // the worker's URL, made in the page's entry module
 * const { inWorker } = await nw.ready;
 * const game = await nw.main.create(0, "setup_table", 1, "hp_gt");
 * const { record, view, belief } = await game.exchange([{ kind: "choose", action }], true);
 * game.lastView === view;                 // the reply's snapshot is kept on the game too
 * ```
 *
 * @module
 */
import type { GAME } from "../core/game";
import type { SEAT } from "../core/seat";
import type { Exchanged, Input, PlayedOps, Refresh, Snapshot } from "../core/played";
import type { AnyView, BeliefView, LogEntry } from "../core/types";
import type { SeatKind, STATIC } from "./ops";
import { isHello, type Request, type Response, type WorkerMessage } from "./messages";

/**
 * An operation on a game as the page calls it: the game is the worker's, the result a Promise;
 * an operation whose reply carries the snapshot (`refreshes`) gives it with the result.
 */
type OnGame<F, V extends AnyView> = F extends (g: never, ...args: infer A) => infer R
  ? (...args: A) => Promise<F extends { refresh: Refresh } ? (R extends null ? unknown : R) & Snapshot<V> : R>
  : never;
/** An operation on no game as the page calls it. */
type OnNone<F> = F extends (...args: infer A) => infer R ? (...args: A) => Promise<R> : never;
type ViewOf<S> = S extends { snapshot(g: never, logFrom: number): Snapshot<infer V> } ? V : never;

/** What the page keeps of a game between replies (no round trip to read it). */
export interface GameState<V extends AnyView> {
  /** The game's number in the worker. */
  readonly id: number;
  /** The view of the last reply that carried one. */
  readonly lastView: V;
  /** The helper's belief as of that reply; `null` for helpers without one (and in the helper seat). */
  readonly lastBelief: BeliefView | null;
  /** The belief's F1 against the true goal after each step, as of that reply. */
  readonly lastF1: readonly number[];
  /** The helper's event log as of the last reply, oldest first. */
  readonly lastLog: readonly LogEntry[];
  /** Whether ticking would play a step, as of the last reply. */
  readonly busy: boolean;
  /** Releases the game in the worker (a no-op if it was already replaced). */
  free(): Promise<null>;
}

/** A game in the worker, with the operations of its seat's table `S`. */
export type WorkerGame<S extends { ops: object }> = GameState<ViewOf<S>> & { [K in keyof S["ops"]]: OnGame<S["ops"][K], ViewOf<S>> };
/** A game in the main agent's seat (`core/game.ts`): its view has the goal. */
export type MainGame = WorkerGame<typeof GAME>;
/** A game in the helper seat (`core/seat.ts`): no operation tells the goal before the end. */
export type SeatGame = WorkerGame<typeof SEAT>;
/** Either seat's game, seen through the operations both have (the trial runner, the driver). */
export type PlayedGame<V extends AnyView> = GameState<V> & { [K in keyof PlayedOps]: OnGame<PlayedOps[K], V> };

/** The reply to `exchange`: the inputs' results, the step played, and the fresh snapshot. */
export type TickResult<V extends AnyView> = Exchanged & Snapshot<V>;
/** The reply to `stepBack`: the step now, and the snapshot with the whole log as it was. */
export type SteppedBack<V extends AnyView> = { step: number } & Snapshot<V>;
export type { AnyView, Input, Snapshot };

/** A seat's constructors as the page calls them: each resolves with the new game `G`. */
type Starts<S extends { starts: object }, G> = { [K in keyof S["starts"]]: S["starts"][K] extends (...args: infer A) => unknown ? (...args: A) => Promise<G> : never };

/** A running nopa worker with the operations on no game. */
export type NopaWorker = WorkerLink & { [K in keyof typeof STATIC]: OnNone<(typeof STATIC)[K]> };

interface Pending {
  resolve: (m: Extract<Response, { ok: true }>) => void;
  reject: (e: Error) => void;
}

/** Names a proxy never sends: a promise's `then` (so it is never taken for one) and `toJSON`. */
const NOT_OPS = new Set(["then", "toJSON"]);

/** Methods by name, sent as operations; the target's own members stay its own. */
function sender<T extends object>(target: T, send: (op: string, args: unknown[]) => Promise<unknown>): T {
  return new Proxy(target, {
    get(t, k, r) {
      if (typeof k !== "string" || k in t || NOT_OPS.has(k)) return Reflect.get(t, k, r);
      return (...args: unknown[]) => send(k, args);
    },
  });
}

/** A game's state on the page, kept from the snapshots its replies carry. */
class GameHandle<V extends AnyView> {
  private v: V;
  private b: BeliefView | null;
  private f: number[];
  private readonly entries: LogEntry[] = [];

  constructor(
    private readonly link: WorkerLink,
    readonly id: number,
    s: Snapshot,
  ) {
    this.v = s.view as V;
    this.b = s.belief;
    this.f = s.f1;
    this.note(s);
  }

  /** Keeps the view, belief, F1 and log of a reply. */
  note(s: Snapshot): void {
    // The worker answers a game with the view of its seat.
    this.v = s.view as V;
    this.b = s.belief;
    this.f = s.f1;
    if (s.logFrom === 0) this.entries.length = 0;
    else if (s.logFrom !== this.entries.length) this.entries.length = Math.min(this.entries.length, s.logFrom);
    this.entries.push(...s.log);
  }

  get lastView(): V {
    return this.v;
  }
  get lastBelief(): BeliefView | null {
    return this.b;
  }
  get lastF1(): readonly number[] {
    return this.f;
  }
  get lastLog(): readonly LogEntry[] {
    return this.entries;
  }
  get busy(): boolean {
    return this.v.busy;
  }

  free(): Promise<null> {
    return this.link.send("free", [], { game: this.id, handle: this }) as Promise<null>;
  }
}

/** The connection: one wasm instance in one worker, one game at a time. */
class WorkerLink {
  private readonly w: Worker;
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();
  private dead: Error | null = null;
  /** Set when the worker said its wasm module failed to load (every request would fail). */
  private unloaded = false;
  /** Resolves with what the worker reported once its wasm module is loaded; rejects if it failed to load. */
  readonly ready: Promise<{ inWorker: boolean }>;
  /** The main agent's seat: `create`, `fromRecording`, `forTrial` (`core/game.ts`). */
  readonly main: Starts<typeof GAME, MainGame>;
  /** The helper seat: `create`, `fromRecording`, `forTrial` (`core/seat.ts`). */
  readonly seat: Starts<typeof SEAT, SeatGame>;

  constructor(w: Worker) {
    this.w = w;
    let ok!: (v: { inWorker: boolean }) => void;
    let fail!: (e: Error) => void;
    this.ready = new Promise((res, rej) => {
      ok = res;
      fail = rej;
    });
    // Callers that only await requests should not see an unhandled rejection of `ready`.
    this.ready.catch(() => undefined);
    this.main = sender({} as Starts<typeof GAME, MainGame>, (op, args) => this.open("main", op, args));
    this.seat = sender({} as Starts<typeof SEAT, SeatGame>, (op, args) => this.open("helper", op, args));
    w.addEventListener("message", (e: MessageEvent<WorkerMessage>) => {
      const m = e.data;
      if (isHello(m)) {
        if (m.ready) ok({ inWorker: m.inWorker });
        else {
          this.unloaded = true;
          fail(new Error(`nopa did not load in the worker: ${m.error}`));
        }
        return;
      }
      const p = this.pending.get(m.id);
      if (!p) return;
      this.pending.delete(m.id);
      if (m.ok) p.resolve(m);
      else p.reject(new Error(m.error));
    });
    const die = (why: string) => {
      this.dead = new Error(why);
      fail(this.dead);
      for (const p of this.pending.values()) p.reject(this.dead);
      this.pending.clear();
    };
    w.addEventListener("error", (e: ErrorEvent) => {
      e.preventDefault();
      die(`the nopa worker failed: ${e.message || "could not start it"}`);
    });
    w.addEventListener("messageerror", () => die("the nopa worker sent a message that could not be read"));
  }

  /**
   * Sends one request; resolves with its result or rejects with the worker's error. Requests
   * are answered in the order they were sent. A reply's snapshot goes to the game's `handle`.
   */
  send(op: string, args: unknown[], to: { game?: number; start?: SeatKind; handle?: GameHandle<AnyView> } = {}): Promise<unknown> {
    return this.request(op, args, to).then((m) => {
      if (!m.snapshot) return m.result;
      to.handle?.note(m.snapshot);
      return { ...(m.result as object | null), ...m.snapshot };
    });
  }

  private request(op: string, args: unknown[], to: { game?: number; start?: SeatKind }): Promise<Extract<Response, { ok: true }>> {
    if (this.dead) return Promise.reject(this.dead);
    const id = this.nextId++;
    // Trailing arguments left out are sent as left out, so the table's defaults apply.
    while (args.length > 0 && args[args.length - 1] === undefined) args = args.slice(0, -1);
    const req: Request = { id, op, args, ...(to.game !== undefined ? { game: to.game } : {}), ...(to.start ? { start: to.start } : {}) };
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.w.postMessage(req);
    });
  }

  /** Starts a game of `seat` in the worker (replacing its previous one). */
  private async open(seat: SeatKind, op: string, args: unknown[]): Promise<unknown> {
    const m = await this.request(op, args, { start: seat });
    if (!m.created || !m.snapshot) throw new Error(`${op}: the worker started no game`);
    const handle = new GameHandle<AnyView>(this, m.created.game, m.snapshot);
    return sender(handle, (o, a) => this.send(o, a, { game: handle.id, handle }));
  }

  /** Whether requests can still be answered: not stopped, not failed, its wasm module not refused. */
  get alive(): boolean {
    return this.dead === null && !this.unloaded;
  }

  /** Stops the worker; pending and later requests reject. */
  terminate(): void {
    this.w.terminate();
    const err = new Error("the nopa worker was stopped");
    this.dead = err;
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
  }
}

function link(w: Worker): NopaWorker {
  const l = new WorkerLink(w);
  return sender(l, (op, args) => l.send(op, args)) as NopaWorker;
}

export const NopaWorker = {
  /**
   * Starts the module worker.
   *
   * @param url the bundled worker script, resolved against `import.meta.url` in the page's
   *   entry module, whose bundle stays where the page loads it (this module may end up in a
   *   shared chunk elsewhere, so it cannot say where the worker is). No URL expression is
   *   spelled out in these comments: the plugin's bundle carries them, and a bundler that
   *   scans it for such expressions would look for files that are not in the package.
   */
  start(url: string | URL): NopaWorker {
    return link(new Worker(url, { type: "module", name: "nopa" }));
  },
  /** Talks to a worker started elsewhere (one running `worker.ts`; bundlers find the worker's file only where its URL is written next to `new Worker`). */
  from(w: Worker): NopaWorker {
    return link(w);
  },
};
