/**
 * The page's side of the worker's messages (`messages.ts`): {@link NopaWorker} starts the
 * module worker and matches responses to requests; {@link WorkerGame} is an async proxy
 * with the methods of the facade's `Game`, each returning a Promise. The wasm module is
 * loaded only in the worker: this file imports nothing but types from `./nopa`.
 *
 * ```ts
 * const nw = NopaWorker.start(workerUrl); // the worker's URL, made in the page's entry module
 * const { inWorker } = await nw.ready;
 * const game = await WorkerGame.create(nw, 0, "setup_table", 1, "hp_gt");
 * await game.choose(choices[0].action);
 * const { record, view, belief, log } = await game.exchange([], true); // or: await game.tick()
 * ```
 *
 * @module
 */
import type {
  Row,
  SlotEntry,
  TrialPlan,
  Verdict,
  Action,
  BeliefView,
  Choice,
  Entity,
  HelperKind,
  HelperOptions,
  LogEntry,
  StepRecord,
  TaskType,
  View,
  HelperView,
  HelperSuggestion,
  MainKind,
  WholeRun,
  PlayedStep,
  Goal,
  Guess,
  GuessAt,
  GuessOptions,
  BeliefPoint,
} from "../core/nopa";
import type { PlannerSamples } from "../core/bench";
import type { Assigned, CheckedProtocol } from "../core/study";
import {
  isHello,
  type AnyView,
  type Created,
  type Diag,
  type Input,
  type Meta,
  type Op,
  type Ops,
  type Request,
  type Snapshot,
  type SteppedBack,
  type TickResult,
  type WorkerMessage,
} from "./messages";

interface Pending {
  resolve: (v: unknown) => void;
  reject: (e: Error) => void;
}

/** A running nopa worker: one wasm instance, one game at a time. */
export class NopaWorker {
  private readonly w: Worker;
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();
  private dead: Error | null = null;
  /** Set when the worker said its wasm module failed to load (every request would fail). */
  private unloaded = false;
  /** Resolves with what the worker reported once its wasm module is loaded; rejects if it failed to load. */
  readonly ready: Promise<{ inWorker: boolean }>;

  private constructor(w: Worker) {
    this.w = w;
    let ok!: (v: { inWorker: boolean }) => void;
    let fail!: (e: Error) => void;
    this.ready = new Promise((res, rej) => {
      ok = res;
      fail = rej;
    });
    // Callers that only await requests should not see an unhandled rejection of `ready`.
    this.ready.catch(() => undefined);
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
      if (m.ok) p.resolve(m.result);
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
   * Starts the module worker.
   *
   * @param url the bundled worker script, resolved against `import.meta.url` in the page's
   *   entry module, whose bundle stays where the page loads it (this module may end up in a
   *   shared chunk elsewhere, so it cannot say where the worker is). No URL expression is
   *   spelled out in these comments: the plugin's bundle carries them, and a bundler that
   *   scans it for such expressions would look for files that are not in the package.
   */
  static start(url: string | URL): NopaWorker {
    return new NopaWorker(new Worker(url, { type: "module", name: "nopa" }));
  }

  /** Talks to a worker started elsewhere (one running `worker.ts`; bundlers find the worker's file only where its URL is written next to `new Worker`). */
  static from(w: Worker): NopaWorker {
    return new NopaWorker(w);
  }

  /**
   * Sends one request; resolves with its result or rejects with the worker's error.
   * Requests are answered in the order they were sent.
   *
   * @param game the game number, for operations on a game
   */
  call<K extends Op>(op: K, args: Ops[K]["args"], game?: number): Promise<Ops[K]["result"]> {
    if (this.dead) return Promise.reject(this.dead);
    const id = this.nextId++;
    const req: Request<K> = game === undefined ? { id, op, args } : { id, op, game, args };
    return new Promise<Ops[K]["result"]>((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (v: unknown) => void, reject });
      this.w.postMessage(req);
    });
  }

  /** Whether requests can still be answered: not stopped, not failed, its wasm module not refused. */
  get alive(): boolean {
    return this.dead === null && !this.unloaded;
  }

  /** The apartments, tasks and helpers, for the selectors. */
  meta(): Promise<Meta> {
    return this.call("meta", []);
  }

  /** A task name read by Rust's `TaskType::parse`: its id, or `null`. */
  parseTask(name: string): Promise<TaskType | null> {
    return this.call("parseTask", [name]);
  }

  /** GPN forward + K-goal sampling latency (µs) measured in the worker (slow; benchmarks only). */
  benchGpn(episodes: number, k = 20): Promise<number[]> {
    return this.call("benchGpn", [episodes, k]);
  }

  /** NOPA decision latency (µs per helper decision) measured in the worker (slow; benchmarks only). */
  benchNopa(episodes: number): Promise<number[]> {
    return this.call("benchNopa", [episodes]);
  }

  /** Planner latency samples measured in the worker (slow; for `npm run bench:wasm`). */
  benchPlanner(episodes: number): Promise<PlannerSamples> {
    return this.call("benchPlanner", [episodes]);
  }

  /** Validates a study protocol in the worker (the Rust code of `owah protocol check`); rejects with "protocol: FIELD: why". */
  checkProtocol(json: string): Promise<CheckedProtocol> {
    return this.call("checkProtocol", [json]);
  }

  /** The debrief's completion link for the study link's `query`, or `null`; rejects naming a field the link lacks. */
  completionLink(json: string, query: string): Promise<string | null> {
    return this.call("completionLink", [json, query]);
  }

  /** The protocol's collectors the page at `pageOrigin` cannot reach under its CSP `policy`, each named. */
  blockedCollectors(json: string, policy: string, pageOrigin: string): Promise<string[]> {
    return this.call("blockedCollectors", [json, policy, pageOrigin]);
  }

  /** The least-filled slot by the counts `entries` (JATOS's batch session) at `nowMs`. */
  nextSlot(json: string, entries: SlotEntry[], nowMs: number): Promise<number> {
    return this.call("nextSlot", [json, entries, nowMs]);
  }

  /** What a second session of a participant may do, by the protocol's `repeats`. */
  secondSession(json: string, others: boolean[]): Promise<Verdict> {
    return this.call("secondSession", [json, others]);
  }

  /** A participant's sequence of trials; rejects if the protocol is invalid or the id is refused. */
  assign(json: string, id: string, number?: number): Promise<Assigned> {
    return this.call("assign", number === undefined ? [json, id] : [json, id, number]);
  }

  /** A jsPsych trial's parameters checked by Rust; rejects with "jsPsychOwah: parameter 'NAME': why". */
  trialPlan(params: Record<string, unknown>, trialIndex: number): Promise<TrialPlan> {
    return this.call("trialPlan", [params, trialIndex]);
  }

  /** A whole episode played in the worker (the `Rollout` of `owah run`), e.g. alone or with NOPA; replaces no game. */
  playEpisode(apartment: number, task: TaskType | string, seed: number, helper: HelperKind, main: MainKind = "planner"): Promise<WholeRun> {
    return this.call("playEpisode", [apartment, task, seed >>> 0, helper, main]);
  }

  /** What the built-in planner would do next as the main agent in the worker's game, or `null`. */
  suggest(seed: number): Promise<{ entity: Entity; choice: Choice } | null> {
    return this.call("suggest", [seed]);
  }

  /** Rows as CSV (jsPsych-style columns), made in the worker. */
  rowsCsv(rows: Row[]): Promise<string> {
    return this.call("rowsCsv", [JSON.stringify(rows)]);
  }

  /** Where the worker runs and what it fetched (for tests). */
  diag(): Promise<Diag> {
    return this.call("diag", []);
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

/**
 * One episode living in the worker: the methods of the facade's `Game` (or, for a helper
 * seat, its `HelperSeat`), returning Promises. The worker holds one game at a time, so
 * creating another one makes this one unusable (its calls reject). State-changing calls
 * resolve with the fresh view — a {@link View} for the main agent's seat, a
 * {@link HelperView} (no goal) for the helper seat — also kept in {@link WorkerGame.lastView}.
 */
export class WorkerGame<V extends AnyView = View> {
  private readonly nw: NopaWorker;
  /** The game number in the worker. */
  readonly game: number;
  private v: V;
  private b: BeliefView | null;
  private f: number[] = [];
  private readonly entries: LogEntry[] = [];

  private constructor(nw: NopaWorker, c: Created<V>) {
    this.nw = nw;
    this.game = c.game;
    this.v = c.view;
    this.b = c.belief;
    this.note(c);
  }

  /**
   * Samples an episode in the worker and starts it (replacing the worker's previous game).
   *
   * @param helper helper policy; default `"none"`
   * @throws Error (rejects) if the apartment, task or helper is unknown or no episode could be sampled
   */
  static async create(
    nw: NopaWorker,
    apartment: number,
    task: TaskType | string,
    seed: number,
    helper: HelperKind = "none",
    options: HelperOptions = {},
  ): Promise<WorkerGame> {
    return new WorkerGame(nw, await nw.call("create", [apartment, task, seed >>> 0, helper, options]));
  }

  /**
   * Seats the visitor as the helper beside `main` in the worker (replacing its previous
   * game): every reply carries a {@link HelperView}, and nothing of the goal until
   * {@link WorkerGame.revealedGoal} at the end.
   */
  static async createSeat(nw: NopaWorker, apartment: number, task: TaskType | string, seed: number, main: MainKind = "planner"): Promise<WorkerGame<HelperView>> {
    return new WorkerGame<HelperView>(nw, await nw.call("createSeat", [apartment, task, seed >>> 0, main]));
  }

  /** Replays a recording of the helper seat in the worker into a new seat game; every hash is checked. */
  static async seatFromRecording(nw: NopaWorker, json: string, upto?: number): Promise<WorkerGame<HelperView>> {
    return new WorkerGame<HelperView>(nw, await nw.call("seatFromRecording", upto === undefined ? [json] : [json, upto]));
  }

  /**
   * Starts a main-role study trial in the worker (replacing the worker's previous game);
   * `steps` (its stored steps) are played on first, every action and hash checked.
   */
  static async forTrial(nw: NopaWorker, plan: TrialPlan, steps?: PlayedStep[]): Promise<WorkerGame> {
    if (plan.role === "helper") throw new Error("trial: a helper-role trial is played in the helper seat (WorkerGame.seatForTrial)");
    return new WorkerGame<View>(nw, (await nw.call("forTrial", steps ? [plan, steps] : [plan])) as Created<View>);
  }

  /**
   * Starts a helper-role study trial in the worker (replacing the worker's previous game):
   * every reply carries a {@link HelperView}. `steps` (its stored steps) are played on
   * first, every action and hash checked, the main agent deciding again as it did.
   */
  static async seatForTrial(nw: NopaWorker, plan: TrialPlan, steps?: PlayedStep[]): Promise<WorkerGame<HelperView>> {
    if (plan.role !== "helper") throw new Error("trial: a main-role trial is played in the main agent's seat (WorkerGame.forTrial)");
    return new WorkerGame<HelperView>(nw, (await nw.call("forTrial", steps ? [plan, steps] : [plan])) as Created<HelperView>);
  }

  /**
   * Replays an exported recording ({@link WorkerGame.recordingJson}) in the worker,
   * replacing the worker's previous game; every state hash is checked.
   *
   * @param upto stop after this many steps (default: all)
   * @throws Error (rejects) naming the first step that differs, or why the JSON is not a recording
   */
  static async fromRecording(nw: NopaWorker, json: string, upto?: number): Promise<WorkerGame> {
    return new WorkerGame(nw, await nw.call("fromRecording", upto === undefined ? [json] : [json, upto]));
  }

  /** Keeps the view, belief and log of a reply. */
  private note(s: Snapshot<AnyView>): void {
    // The worker answers a game with the view of its seat (see `createSeat`).
    this.v = s.view as V;
    this.b = s.belief;
    this.f = s.f1;
    if (s.logFrom === 0) this.entries.length = 0;
    else if (s.logFrom !== this.entries.length) this.entries.length = Math.min(this.entries.length, s.logFrom);
    this.entries.push(...s.log);
  }

  private call<K extends Op>(op: K, args: Ops[K]["args"]): Promise<Ops[K]["result"]> {
    return this.nw.call(op, args, this.game);
  }

  private keep(v: AnyView): V {
    this.v = v as V;
    return this.v;
  }

  /** The view of the last reply (no round trip). */
  get lastView(): V {
    return this.v;
  }

  /** The helper's belief as of the last reply (no round trip); `null` for helpers without one. */
  get lastBelief(): BeliefView | null {
    return this.b;
  }

  /** The belief's F1 against the true goal after each step, as of the last reply (no round trip). */
  get lastF1(): readonly number[] {
    return this.f;
  }

  /** The helper's event log as of the last reply, oldest first (no round trip). */
  get lastLog(): readonly LogEntry[] {
    return this.entries;
  }

  /** Whether ticking would play a step, as of the last reply (no round trip). */
  get busy(): boolean {
    return this.v.busy;
  }

  /** Everything to draw, now. */
  async view(): Promise<V> {
    return this.keep(await this.call("view", []));
  }

  /** The actions that make sense for the main agent at `entity` right now. */
  options(entity: Entity): Promise<Choice[]> {
    return this.call("options", [entity]);
  }

  /** Queues an action for the main agent; rejects with the reason if it cannot be done now. */
  async choose(a: Action): Promise<V> {
    return this.keep(await this.call("choose", [a]));
  }

  /** Cancels the queued action (e.g. stops a walk). */
  async cancel(): Promise<V> {
    return this.keep(await this.call("cancel", []));
  }

  /** Watch mode on or off (the built-in planner plays the main agent). */
  async setAutopilot(on: boolean): Promise<V> {
    return this.keep(await this.call("setAutopilot", [on]));
  }

  /** Plays one step if anything is queued; resolves with its record, or `null` if the world waited. */
  async tick(): Promise<StepRecord | null> {
    return (await this.exchange([], true)).record;
  }

  /**
   * Applies `inputs` in order, then (if `step`) plays one step, in one round trip: how the
   * page sends what the visitor did while the previous step was being computed.
   */
  async exchange(inputs: Input[], step: boolean): Promise<TickResult<V>> {
    const r = await this.call("exchange", [{ inputs, step }]);
    this.note(r);
    return r as TickResult<V>;
  }

  /** Goes back one step (the worker restores its snapshot from before that step); resolves with the view, belief and whole log. */
  async stepBack(): Promise<SteppedBack<V>> {
    const r = await this.call("stepBack", []);
    this.note(r);
    return r as SteppedBack<V>;
  }

  /** A helper seat's goal in words once its episode is over, else `null`. */
  revealedGoal(): Promise<string | null> {
    return this.call("revealedGoal", []);
  }

  /**
   * A helper seat: what helper policy `kind` would do now (its RNG seeded as in a rollout with
   * seed `seed`), having watched every step: a simulated participant's next choice, or `null`
   * once the episode is over.
   */
  suggestHelper(kind: HelperKind, seed: number, epsilon = 0): Promise<HelperSuggestion | null> {
    return this.call("suggestHelper", [kind, seed, epsilon]);
  }

  /** What a guess of the goal may be made of in this game's scene (never the goal). */
  guessOptions(): Promise<GuessOptions> {
    return this.call("guessOptions", []);
  }

  /** Checks a guess without scoring it; rejects naming the predicate that could not be a goal's. */
  async checkGuess(goal: Goal): Promise<void> {
    await this.call("checkGuess", [goal]);
  }

  /** The guesses with their F1 against the true goal; rejects while the episode goes on. */
  scoreGuesses(guesses: GuessAt[]): Promise<Guess[]> {
    return this.call("scoreGuesses", [guesses]);
  }

  /** A helper seat's replay of NOPA's belief at each step the visitor chose; rejects before the end. */
  beliefReplay(): Promise<BeliefPoint[]> {
    return this.call("beliefReplay", []);
  }

  /** The helper's belief now, or `null` for helpers that infer no goal. */
  async belief(): Promise<BeliefView | null> {
    this.b = await this.call("belief", []);
    return this.b;
  }

  /** The helper's event log from entry `from` on (oldest first). */
  log(from = 0): Promise<LogEntry[]> {
    return this.call("log", [from]);
  }

  /** The belief's F1 against the true goal after each step. */
  f1(): Promise<number[]> {
    return this.call("f1", []);
  }

  /** The episode so far as a replayable recording ({@link WorkerGame.fromRecording}). */
  recordingJson(): Promise<string> {
    return this.call("recordingJson", []);
  }

  /** Every step played so far, oldest first (both agents' actions and the hash after each); a helper seat's too. */
  history(): Promise<StepRecord[]> {
    return this.call("history", []);
  }

  /** Hex hash of the current world state. */
  async hash(): Promise<string> {
    return (await this.view()).hash;
  }

  /** The episode as JSON, to replay it. */
  episodeJson(): Promise<string> {
    return this.call("episodeJson", []);
  }

  /** Releases the game in the worker (a no-op if it was already replaced). */
  async free(): Promise<void> {
    await this.call("free", []);
  }
}
