/**
 * A typed facade over nopa's raw wasm-bindgen exports (`pkg/nopa.js`), in the style of
 * rapier.js: the raw layer passes plain JSON-compatible values, this module gives them
 * TypeScript types that mirror the Rust serde shapes and turns errors into `Error`s.
 *
 * The page talks only to this module:
 *
 * ```ts
 * await initNopa();
 * const game = Game.create(0, "setup_table", 1, "hp_gt");
 * const v = game.view();
 * const choices = game.options({ kind: "furniture", id: 3 });
 * game.choose(choices[0].action);
 * while (game.busy) game.tick();
 * game.free();
 * ```
 *
 * Planning (the helper's, and the main agent's in watch mode) can take tens of
 * milliseconds a step, so the page runs this module in a Web Worker (`worker.ts`) and
 * talks to it through `worker-client.ts`; nothing here depends on the DOM.
 *
 * Coordinates are metres; a rect is `[x0, y0, x1, y1]` and y grows downwards on screen.
 *
 * @module
 */
import init, * as raw from "../pkg/nopa.js";

/** Index of a room in {@link ApartmentView.rooms}. */
export type RoomId = number;
/** Index of a piece of furniture in {@link ApartmentView.furniture}. */
export type FurnId = number;
/** Index of an object in {@link View.objects}. */
export type ObjId = number;

/** The two agents: `"main"` has the goal (the visitor plays it), `"helper"` assists. */
export type AgentId = "main" | "helper";
/** A hand; grabs fill the right hand first, as in VirtualHome. */
export type Hand = "right" | "left";

/** What a walk heads for (walking to an object means walking to its furniture; to an
 * agent, to where it stands at the start of the step). */
export type Target = { room: RoomId } | { furniture: FurnId } | { object: ObjId } | { agent: AgentId };

/**
 * One agent's action for one step, as the Rust `Action` enum serialises
 * (`#[serde(tag = "type", rename_all = "lowercase")]`).
 */
export type Action =
  | { type: "noop" }
  | { type: "walktowards"; target: Target }
  | { type: "grab"; obj: ObjId }
  | { type: "open"; furniture: FurnId }
  | { type: "close"; furniture: FurnId }
  /** Put ON a surface. */
  | { type: "putback"; obj: ObjId; furniture: FurnId }
  /** Put INSIDE a container. */
  | { type: "putin"; obj: ObjId; furniture: FurnId }
  /** Hand a held object to the other agent (same room, within 1.5 m, a free hand). */
  | { type: "give"; obj: ObjId };

/** Where an object is: ON a surface, INSIDE a container, or in one hand of one agent. */
export type Placement = { on: FurnId } | { in: FurnId } | { held: [AgentId, Hand] };

/** What a successful action did. */
export type Effect = "nothing" | "walking" | "arrived" | "grabbed" | "opened" | "closed" | "put" | "given";

/** Why an action failed (the `reason` tag of the Rust `Failure` enum). A failed action changes nothing. */
export type FailureReason =
  | "unknown_room"
  | "unknown_furniture"
  | "unknown_object"
  | "held_by"
  | "already_holding"
  | "not_holding"
  | "not_close"
  | "inside_closed"
  | "hands_full"
  | "not_openable"
  | "already_open"
  | "already_closed"
  | "not_surface"
  | "not_container"
  | "container_closed"
  | "conflict"
  | "other_hands_full"
  | "too_far"
  | "walk_to_self";

/** A failure with its extra fields (`room`, `furniture`, `obj`, `holder` or `container`, depending on the reason). */
export interface Failure {
  reason: FailureReason;
  room?: RoomId;
  furniture?: FurnId;
  obj?: ObjId;
  holder?: AgentId;
  container?: FurnId;
}

/** The result of one action in one step: `{Ok: effect}` or `{Err: failure}` (serde's `Result`). */
export type Outcome = { Ok: Effect } | { Err: Failure };

/** Something on the floor plan a visitor can click. */
export type Entity = { kind: "room"; id: RoomId } | { kind: "furniture"; id: FurnId } | { kind: "object"; id: ObjId };

/** One action offered for an entity, with its label ("Walk to the fridge"). */
export interface Choice {
  label: string;
  action: Action;
}

/** One played step: the joint action `[main, helper]` and what came of it. */
export interface StepRecord {
  /** The step count after this step. */
  step: number;
  actions: [Action, Action];
  outcomes: [Outcome, Outcome];
  /** Hex hash of the world state after the step. */
  hash: string;
}

/** Progress on one goal predicate, e.g. `{text: "plates on kitchen table", have: 1, need: 2}`. */
export interface GoalView {
  text: string;
  have: number;
  need: number;
}

/** A room: its label ("living room") and rect in metres. */
export interface RoomView {
  id: RoomId;
  label: string;
  rect: [number, number, number, number];
}

/** A piece of furniture. `stand` is where an agent stands to use it. */
export interface FurnitureView {
  id: FurnId;
  /** VirtualHome class name, e.g. "kitchencabinet". */
  class: string;
  /** Label for people, e.g. "kitchen cabinet 2". */
  label: string;
  rect: [number, number, number, number];
  stand: [number, number];
  openable: boolean;
  open: boolean;
}

/** The apartment's static layout. */
export interface ApartmentView {
  name: string;
  /** `[x0, y0, x1, y1]` of the whole apartment. */
  bounds: [number, number, number, number];
  rooms: RoomView[];
  /** Door points, each on the wall between two rooms. */
  doors: [number, number][];
  furniture: FurnitureView[];
}

/** An object and where it is now. */
export interface ObjectView {
  id: ObjId;
  class: string;
  label: string;
  place: Placement;
}

/** What an agent did last step, in words, and why it failed if it did. */
export interface LastView {
  text: string;
  ok: boolean;
  why: string | null;
}

/** One agent's position, room, the furniture it stands at, and what it holds (right, left). */
export interface AgentView {
  id: AgentId;
  pos: [number, number];
  room: RoomId;
  near: FurnId | null;
  hands: [ObjId | null, ObjId | null];
  last: LastView | null;
}

/** Everything the page draws, as the Rust `View` serialises. */
export interface View {
  step: number;
  max_steps: number;
  success: boolean;
  /** Success, or the step limit was reached. */
  finished: boolean;
  /**
   * Whether ticking would play a step: a chosen action (e.g. a walk) is still being
   * carried out, or (in watch mode) the episode is not over yet.
   */
  busy: boolean;
  /** The helper policy of this episode. */
  helper: HelperId;
  /** Watch mode: the built-in planner plays the main agent (see {@link Game.setAutopilot}). */
  autopilot: boolean;
  hash: string;
  task: TaskId;
  task_title: string;
  /** The task in words: "Put 1 bag of chips … on the coffee table". */
  goal_text: string;
  goal: GoalView[];
  apartment: ApartmentView;
  objects: ObjectView[];
  /** `[main, helper]`. */
  agents: AgentView[];
}

/** The task types. */
export type TaskId = "setup_table" | "put_dishwasher" | "put_fridge" | "prepare_food" | "watch_tv";

/** A canonical apartment; `split` says whether it is in the training or the test set. */
export interface ApartmentInfo {
  id: number;
  name: string;
  split: "train" | "test";
}

/** A task type and its title ("Set table"). */
export interface TaskInfo {
  id: TaskId;
  title: string;
}

/**
 * The helper policies (method keys of `owah eval`), in the menu order of {@link helpers}:
 *
 * - `"nopa"`: infers the goal from the main agent's actions (GPN proposals + inverse
 *   planning, a particle filter) and helps by the helping planner; the page's default.
 * - `"none"`: stands still.
 * - `"hp_gt"`: plans with the true goal (the oracle of the paper).
 * - `"hp_rg"`: plans for a random goal.
 * - `"hp_gpn"`: plans for the GPN's most likely goal.
 * - `"af_gpn"`: does the most frequent first action of the GPN's goals.
 * - `"empowerment"`: uniform goals, frequent edges.
 * - `"ours_rg"`: NOPA with uniform proposals instead of the GPN.
 * - `"ours_noinvplan"`: NOPA without inverse planning.
 * - `"ours_noreturn"`: NOPA without putting things back (w_m = 0).
 * - `"nopa_gpns"`, `"hp_gpn_gpns"`: NOPA and HP_GPN with the small GPN (GPN-S).
 *
 * During the first 2 steps of an episode the helper waits (the original's warm-up).
 */
export type HelperId =
  | "nopa"
  | "none"
  | "hp_gt"
  | "hp_rg"
  | "hp_gpn"
  | "af_gpn"
  | "empowerment"
  | "ours_rg"
  | "ours_noinvplan"
  | "ours_noreturn"
  | "nopa_gpns"
  | "hp_gpn_gpns";

/**
 * Overrides of a NOPA-family helper's settings (the Rust `HelperOptions`); a field left
 * out keeps the method's own value. Other helpers ignore them. `{}` means the defaults.
 */
export interface HelperOptions {
  /** K: particles per proposal round. */
  k?: number;
  /** T_prop: steps between proposal rounds. */
  t_prop?: number;
  /** w_r (reward), w_c (cost) and w_m (disturbance) of the helping objective (Eq. 1). */
  w_r?: number;
  w_c?: number;
  w_m?: number;
  /** MCTS simulations of the main-agent model used by inverse planning. */
  sims?: number;
  /** The helper acts only above this value. */
  threshold?: number;
  /** Ablation toggles. */
  inverse_planning?: boolean;
  return_edges?: boolean;
  offer_edges?: boolean;
  /** Uniform proposals instead of the GPN (Ours_RG). */
  uniform?: boolean;
}

/** One particle (a goal hypothesis) of the helper's belief, in words. */
export interface ParticleView {
  /** The hypothesised goal, e.g. "2 plates on the kitchen table, …". */
  goal: string;
  alive: boolean;
  /** The observed main-agent action that rejected it, in words, or `null` if it is alive. */
  rejected_by: string | null;
}

/** One row of the posterior: a goal predicate with a count and its share of live particles. */
export interface PosteriorRow {
  /** Index into the 136 predicates. */
  pred: number;
  count: number;
  /** "2 plates on the kitchen table". */
  text: string;
  /** Share of live particles, 0–1. */
  p: number;
}

/** A helping move the helper considered, with the terms of its value. */
export interface CandidateView {
  /** "put the plate on the kitchen table", "hand the cup to the main agent". */
  text: string;
  /** A handover to the main agent. */
  offer: boolean;
  /** Putting something back where it was. */
  back: boolean;
  /** p(e): the belief's probability that the move is part of the goal. */
  p: number;
  /** L_M: the main agent's cost saved. */
  l_m: number;
  /** L_H: the helper's cost. */
  l_h: number;
  /** V: the move's value. */
  value: number;
}

/** The helper's belief (the Rust `BeliefView`), for the belief panel. */
export interface BeliefView {
  /** Proposal rounds so far. */
  rounds: number;
  /** Live particles. */
  alive: number;
  particles: ParticleView[];
  /** The posterior's most supported predicates, best first. */
  posterior: PosteriorRow[];
  /** The move the helper chose, or `null` if it is waiting. */
  chosen: CandidateView | null;
  /** The best moves considered, best first. */
  candidates: CandidateView[];
}

/** One entry of the helper's event log, in words. */
export interface LogEntry {
  step: number;
  text: string;
}

/** A helper policy and its title ("HP_GT (oracle: knows the goal)"). */
export interface HelperInfo {
  id: HelperId;
  title: string;
}

/**
 * Planner latency samples, microseconds per planner call, one per sampled state
 * (`main_us`: the main agent's planner; `helper_us`: the helper's, with fewer simulations).
 */
export interface PlannerSamples {
  main_us: number[];
  helper_us: number[];
}

let ready: Promise<void> | null = null;

/**
 * Loads and instantiates the wasm module; call (and await) once before anything else.
 * Later calls return the same promise.
 *
 * @param wasmUrl where `nopa_bg.wasm` is; defaults to next to the bundled script.
 */
export function initNopa(wasmUrl?: string | URL): Promise<void> {
  if (!ready) {
    const url = wasmUrl ?? new URL("./nopa_bg.wasm", import.meta.url);
    ready = init({ module_or_path: url }).then(
      () => undefined,
      (e: unknown) => {
        ready = null;
        throw asError(e);
      },
    );
  }
  return ready;
}

/** The canonical apartments (ids 0–6), with their train/test split. */
export function apartments(): ApartmentInfo[] {
  return call(() => raw.rawApartments() as ApartmentInfo[]);
}

/** The five task types, in the order of the original benchmark. */
export function tasks(): TaskInfo[] {
  return call(() => raw.rawTasks() as TaskInfo[]);
}

/** The helper policies, in menu order (NOPA, the page's default, first). */
export function helpers(): HelperInfo[] {
  return call(() => raw.rawHelpers() as HelperInfo[]);
}

/**
 * GPN latency in this wasm instance: microseconds per forward pass plus sampling of
 * `k` goals, over the states of the first `episodes` test episodes. Slow; benchmarks only.
 */
export function benchGpn(episodes: number, k = 20): number[] {
  return call(() => raw.rawBenchGpn(Math.max(0, Math.trunc(episodes)) >>> 0, Math.max(1, Math.trunc(k)) >>> 0) as number[]);
}

/**
 * Times the planners in this wasm instance over states of the first `episodes` test
 * episodes (each sample averages a few calls). Slow (seconds to minutes): run it in a
 * worker. For benchmarks only; never assert on the figures.
 */
export function benchPlanner(episodes: number): PlannerSamples {
  return call(() => raw.rawBenchPlanner(Math.max(0, Math.trunc(episodes)) >>> 0) as PlannerSamples);
}

/**
 * NOPA decision latency in this wasm instance: microseconds per helper decision over the
 * first `episodes` test episodes. Slow; benchmarks only, never assert on the figures.
 */
export function benchNopa(episodes: number): number[] {
  return call(() => Array.from(raw.rawBenchNopa(Math.max(0, Math.trunc(episodes)) >>> 0) as ArrayLike<number>));
}

/** Turns anything thrown by the raw layer into an `Error` with a readable message. */
function asError(e: unknown): Error {
  if (e instanceof Error) return e;
  return new Error(typeof e === "string" ? e : String(e));
}

function call<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw asError(e);
  }
}

/**
 * One interactive episode. The visitor chooses the main agent's actions; a walk goes on
 * by itself, one step per {@link Game.tick}, until it arrives; the world waits (no steps)
 * while nothing is queued. The helper (if any) acts in every step that is played. In watch
 * mode ({@link Game.setAutopilot}) the built-in planner plays the main agent instead, and
 * every tick plays a step until the episode ends. Call {@link Game.free} when done with it.
 */
export class Game {
  private g: raw.RawGame | null;

  private constructor(g: raw.RawGame) {
    this.g = g;
  }

  private get raw(): raw.RawGame {
    if (!this.g) throw new Error("this game was freed");
    return this.g;
  }

  /**
   * Samples an episode and starts it.
   *
   * @param apartment canonical apartment id (0–6)
   * @param task task type
   * @param seed episode seed (u32): same apartment, task and seed give the same episode
   *   (and, with the same helper, the same helper behaviour)
   * @param helper helper policy, see {@link HelperId}; default `"none"` (use
   *   {@link Game.withOptions} for NOPA settings)
   * @throws Error if the apartment, task or helper is unknown or no episode could be sampled
   */
  static create(apartment: number, task: TaskId | string, seed: number, helper: HelperId | string = "none"): Game {
    return call(() => new Game(raw.RawGame.withHelper(apartment, task, seed >>> 0, helper)));
  }

  /**
   * As {@link Game.create}, with settings for a NOPA-family helper.
   *
   * @param options overrides of the helper's settings; `{}` keeps the method's own
   * @throws Error if the apartment, task or helper is unknown, an option is out of range
   *   (the message names it) or no episode could be sampled
   */
  static withOptions(
    apartment: number,
    task: TaskId | string,
    seed: number,
    helper: HelperId | string = "nopa",
    options: HelperOptions = {},
  ): Game {
    return call(() => new Game(raw.RawGame.withOptions(apartment, task, seed >>> 0, helper, JSON.stringify(options))));
  }

  /**
   * Replays an exported recording ({@link Game.recordingJson}): the main agent's actions
   * come from it, the helper decides again, and every state hash must match.
   *
   * @param upto stop after this many steps (default: all of them)
   * @throws Error naming the first step that differs, or saying why the JSON is not a recording
   */
  static fromRecording(json: string, upto?: number): Game {
    const n = upto === undefined ? undefined : Math.max(0, Math.trunc(upto)) >>> 0;
    return call(() => new Game(raw.RawGame.fromRecording(json, n)));
  }

  /**
   * Starts an episode from its JSON, as {@link Game.episodeJson} writes it.
   *
   * @throws Error if the JSON is not an episode
   */
  static fromEpisodeJson(json: string): Game {
    return call(() => new Game(raw.RawGame.fromEpisodeJson(json)));
  }

  /** Everything to draw, now. */
  view(): View {
    return call(() => this.raw.view() as View);
  }

  /** The actions that make sense for the main agent at `entity` right now (may be empty). */
  options(entity: Entity): Choice[] {
    return call(() => this.raw.options(entity.kind, entity.id) as Choice[]);
  }

  /**
   * Queues an action for the main agent (replacing a walk in progress).
   *
   * @throws Error whose message says why it cannot be done now ("the agent is not close enough; walk there first")
   */
  choose(a: Action): void {
    call(() => this.raw.choose(a));
  }

  /**
   * Watch mode on or off. On: the built-in planner plays the main agent, {@link Game.busy}
   * stays true until the episode ends and each {@link Game.tick} plays one step. Off: the
   * visitor has control again (nothing queued). Either way a queued action is dropped.
   */
  setAutopilot(on: boolean): void {
    this.raw.setAutopilot(on);
  }

  /** Cancels the queued action (e.g. stops a walk). */
  cancel(): void {
    this.raw.cancel();
  }

  /** Plays one step if an action is queued; returns its record, or `null` if the world waited. */
  tick(): StepRecord | null {
    return call(() => (this.raw.tick() as StepRecord | null) ?? null);
  }

  /** Whether a chosen action is still being carried out (ticking would play a step). */
  get busy(): boolean {
    return this.raw.busy();
  }

  /** Hex hash of the current world state (identical natively and in wasm). */
  hash(): string {
    return this.raw.hash();
  }

  /** The episode (scene, initial state, goal) as JSON, to replay it with {@link Game.fromEpisodeJson}. */
  episodeJson(): string {
    return this.raw.episodeJson();
  }

  /** The helper's belief (posterior, particles, chosen move), or `null` for helpers that infer no goal. */
  belief(): BeliefView | null {
    return call(() => (this.raw.belief() as BeliefView | null) ?? null);
  }

  /** The helper's event log from entry `from` on (oldest first); `log(0)` is all of it. */
  log(from = 0): LogEntry[] {
    return call(() => this.raw.log(Math.max(0, Math.trunc(from)) >>> 0) as LogEntry[]);
  }

  /** The belief's F1 against the true goal after each step (a teacher's view; empty without a belief). */
  f1(): Float64Array {
    return call(() => this.raw.f1());
  }

  /**
   * The episode so far as a replayable recording (episode, helper, seed, options, the joint
   * actions, state hashes and belief summaries per step), for {@link Game.fromRecording}.
   */
  recordingJson(): string {
    return call(() => this.raw.recordingJson());
  }

  /**
   * Goes back one step (by replaying the episode from its seed); watch mode stays as it was.
   *
   * @returns the step count now
   */
  stepBack(): number {
    return call(() => this.raw.stepBack());
  }

  /** Releases the wasm memory; the game cannot be used afterwards. Safe to call twice. */
  free(): void {
    this.g?.free();
    this.g = null;
  }
}
