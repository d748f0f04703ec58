/**
 * The operation tables' shape, and the operations both seats' games share (the methods of
 * `src/wasm/played.rs`). A seat's table (`game.ts`, `seat.ts`) declares each operation once:
 * its name, its arguments and result (the function's own types) and, by the table it is in,
 * which seat may call it. The worker dispatches to it (`www/worker/worker.ts`) and the page's
 * client methods are typed from it (`www/worker/client.ts`); neither is written by hand.
 *
 * @module
 */
import type {
  Action,
  Answer,
  AnyView,
  BeliefView,
  Choice,
  Entity,
  GuessAt,
  LogEntry,
  StepRecord,
  StepRow,
  StepTimes,
  TrialData,
  TrialRow,
  TrialTimes,
} from "./types";

/**
 * What the helper thinks, as of a reply: the view, the belief and the entries of its event log
 * the page has not had yet. `logFrom` is the index of `log[0]` in the whole log: 0 means "this
 * is the whole log" (replace), anything else "append these".
 */
export interface Snapshot<V extends AnyView = AnyView> {
  view: V;
  /** `null` for helpers that infer no goal (and in the helper seat). */
  belief: BeliefView | null;
  log: LogEntry[];
  logFrom: number;
  /** The belief's F1 against the true goal after each step so far (empty without a belief, and in the helper seat). */
  f1: number[];
}

/**
 * One input of the visitor's, applied by `exchange` in order before the step: choose an action
 * for the seat's agent, cancel the queued one (stop walking), or switch watch mode.
 */
export type Input = { kind: "choose"; action: Action } | { kind: "cancel" } | { kind: "autopilot"; on: boolean };

/** How one {@link Input} went: `choose` fails with the reason when the action cannot be done now. */
export type InputResult = { ok: true } | { ok: false; error: string };

/** The result of `exchange` (the page gets it with the reply's {@link Snapshot}). */
export interface Exchanged {
  /** One per input, in order. */
  applied: InputResult[];
  /** The step played, or `null` if none was (not asked, nothing queued, or the episode is over). */
  record: StepRecord | null;
}

/**
 * What a reply carries besides the result: the game's fresh {@link Snapshot} with the log
 * entries the page has not had (`"new"`), or with the whole log (`"whole"`, after a step back
 * shortened it). Operations without it change nothing the page draws. The page gets the
 * result and the snapshot as one object (`client.ts`), so such a result is an object or `null`.
 */
export type Refresh = "new" | "whole";

/** An operation on a game of raw type `G`: called with the game and the request's arguments. */
export type GameOp<G> = ((g: G, ...args: never[]) => unknown) & { refresh?: Refresh };

/** Marks an operation whose reply carries the game's fresh snapshot (it changes the state). */
export function refreshes<F extends (g: never, ...args: never[]) => unknown>(f: F, refresh: Refresh = "new"): F & { refresh: Refresh } {
  return Object.assign(f, { refresh });
}

/**
 * One seat's table: how its games start (each a wasm game of raw type `G`), what may be asked
 * of them, and the snapshot its replies carry (view `V`).
 */
export interface SeatTable<G extends { free(): void }, V extends AnyView> {
  /** The constructors: each returns a new game, which replaces the worker's current one. */
  starts: Record<string, (...args: never[]) => G>;
  ops: Record<string, GameOp<G>>;
  /** The snapshot of `g` with its log from entry `logFrom` on. */
  snapshot(g: G, logFrom: number): Snapshot<V>;
}

/** The methods both wasm game classes have (the `played!` macro of `src/wasm/played.rs`). */
export interface RawPlayed {
  options(kind: string, id: number): unknown;
  choose(action: unknown): void;
  cancel(): void;
  tick(): unknown;
  busy(): boolean;
  hash(): string;
  history(): unknown;
  stepBack(): number;
  log(from: number): unknown;
  stepRow(step: number, timeElapsed: number, rt: number, awayMs?: number | null): unknown;
  trialRow(answers: string, guesses: string, startedAt: number, timeElapsed: number, awayMs: number): unknown;
  trialData(handed: number, error: string | null | undefined, guesses: string): unknown;
  free(): void;
}

/** A count the wasm side takes as a u32. */
export function u32(n: number): number {
  return Math.max(0, Math.trunc(n)) >>> 0;
}

/**
 * The operations of both seats, on a game of raw type `G`; `autopilot` switches watch mode
 * (the main seat's only: in the helper seat an `autopilot` input fails).
 */
export function playedOps<G extends RawPlayed>(autopilot?: (g: G, on: boolean) => void) {
  return {
    /** The seat's actions that make sense at `entity` right now (may be empty). */
    options: (g: G, entity: Entity) => g.options(entity.kind, entity.id) as Choice[],
    /** Queues the seat's next action (replacing a walk in progress); fails saying why it cannot be done now. */
    choose: refreshes((g: G, action: Action) => {
      g.choose(action);
      return null;
    }),
    /** Cancels the queued action (e.g. stops a walk). */
    cancel: refreshes((g: G) => {
      g.cancel();
      return null;
    }),
    /**
     * Applies `inputs` in order, then (if `step` and the game is busy) plays one step, in one
     * round trip: how the page sends what the visitor did while the last step was computed.
     */
    exchange: refreshes((g: G, inputs: Input[], step: boolean): Exchanged => {
      const applied: InputResult[] = inputs.map((inp) => {
        try {
          if (inp.kind === "choose") g.choose(inp.action);
          else if (inp.kind === "cancel") g.cancel();
          else if (autopilot) autopilot(g, inp.on);
          else throw new Error("the helper seat has no watch mode");
          return { ok: true };
        } catch (e) {
          return { ok: false, error: e instanceof Error ? e.message : String(e) };
        }
      });
      const record = step && g.busy() ? ((g.tick() as StepRecord | null) ?? null) : null;
      return { applied, record };
    }),
    /**
     * Undoes the visitor's last choice exactly (a whole walk, or one action; in watch mode one
     * step): the world, both agents' planners and the helper's belief are as they were before it.
     * Gives the step now; the reply carries the whole log as it was.
     */
    stepBack: refreshes((g: G) => ({ step: g.stepBack() }), "whole"),
    /** Every step played so far, oldest first: both agents' actions, what came of them, the hash after (nothing of the goal). */
    history: (g: G) => g.history() as StepRecord[],
    /** The helper's event log from entry `from` on (oldest first). */
    log: (g: G, from: number) => g.log(u32(from)) as LogEntry[],
    /** Hex hash of the world state now (identical natively and in wasm). */
    hash: (g: G) => g.hash(),
    /** A study trial: the row of step `step` (the last one played) with the page's times. */
    stepRow: (g: G, step: number, times: StepTimes) => g.stepRow(u32(step), times.time_elapsed, times.rt, times.away_ms) as StepRow,
    /** A study trial's row once it is over: the answers (in the order asked), the helper seat's guesses (scored in Rust), the page's times. */
    trialRow: (g: G, answers: Record<string, Answer>, guesses: GuessAt[], times: TrialTimes) =>
      g.trialRow(JSON.stringify(answers), JSON.stringify(guesses), times.started_at, times.time_elapsed, times.away_ms) as TrialRow,
    /** The jsPsych plugin's data of the trial: at its end, or when it stopped early (`error`), `handed` rows taken by `on_step`. */
    trialData: (g: G, handed: number, error: string | null, guesses: GuessAt[]) => g.trialData(u32(handed), error, JSON.stringify(guesses)) as TrialData,
  };
}

/** The operations both seats' games have. */
export type PlayedOps = ReturnType<typeof playedOps<RawPlayed>>;

/** A game's log from entry `from` on, as both seats read it. */
export function logOf(g: RawPlayed, from: number): LogEntry[] {
  return g.log(u32(from)) as LogEntry[];
}
