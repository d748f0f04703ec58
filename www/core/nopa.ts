/**
 * A typed facade over nopa's raw wasm-bindgen exports (`pkg/nopa.js`), in the style of
 * rapier.js: the raw layer passes plain JSON-compatible values, this module gives them
 * TypeScript types that mirror the Rust serde shapes and turns errors into `Error`s.
 *
 * The page talks only to this module:
 *
 * ```ts
 * await initNopa(new URL("./nopa_bg.wasm", import.meta.url));
 * const game = Game.create(0, "setup_table", 1, "hp_gt");
 * const v = game.view();
 * const choices = game.options({ kind: "furniture", id: 3 });
 * game.choose(choices[0].action);
 * while (game.busy) game.tick();
 * game.free();
 * ```
 *
 * Planning (the helper's, and the main agent's in watch mode) can take tens of
 * milliseconds a step, so the page runs this module in a Web Worker (`www/worker/worker.ts`) and
 * talks to it through `www/worker/client.ts`; nothing here depends on the DOM.
 *
 * Coordinates are metres; a rect is `[x0, y0, x1, y1]` and y grows downwards on screen.
 *
 * @module
 */
import init, * as raw from "../../pkg/nopa.js";
import { asError, call } from "./call";

import type { Action } from "../gen/Action";
import type { AgentId } from "../gen/AgentId";
import type { AgentView } from "../gen/AgentView";
import type { ApartmentInfo } from "../gen/ApartmentInfo";
import type { ApartmentView } from "../gen/ApartmentView";
import type { BeliefView } from "../gen/BeliefView";
import type { CandidateView } from "../gen/CandidateView";
import type { Choice } from "../gen/Choice";
import type { Effect } from "../gen/Effect";
import type { Entity } from "../gen/Entity";
import type { Failure } from "../gen/Failure";
import type { FurnId } from "../gen/FurnId";
import type { FurnitureView } from "../gen/FurnitureView";
import type { GoalView } from "../gen/GoalView";
import type { Hand } from "../gen/Hand";
import type { HelperEntry } from "../gen/HelperEntry";
import type { HelperKind } from "../gen/HelperKind";
import type { HelperOptions } from "../gen/HelperOptions";
import type { LastView } from "../gen/LastView";
import type { LogEntry } from "../gen/LogEntry";
import type { ObjId } from "../gen/ObjId";
import type { ObjectView } from "../gen/ObjectView";
import type { OptionSpec } from "../gen/OptionSpec";
import type { ParticleView } from "../gen/ParticleView";
import type { Placement } from "../gen/Placement";
import type { PosteriorRow } from "../gen/PosteriorRow";
import type { RoomId } from "../gen/RoomId";
import type { RoomView } from "../gen/RoomView";
import type { StepRecord } from "../gen/StepRecord";
import type { Target } from "../gen/Target";
import type { TaskInfo } from "../gen/TaskInfo";
import type { TaskType } from "../gen/TaskType";
import type { View } from "../gen/View";
import type { HelperView } from "../gen/HelperView";
import type { HelperSuggestion } from "../gen/HelperSuggestion";
import type { SceneView } from "../gen/SceneView";
import type { MainKind } from "../gen/MainKind";
import type { Protocol } from "../gen/Protocol";
import type { Question } from "../gen/Question";
import type { Row } from "../gen/Row";
import type { StepRow } from "../gen/StepRow";
import type { TrialRow } from "../gen/TrialRow";
import type { TrialPlan } from "../gen/TrialPlan";
import type { Answer } from "../gen/Answer";
import type { SlotEntry } from "../gen/SlotEntry";
import type { Verdict } from "../gen/Verdict";
import type { Guess } from "../gen/Guess";
import type { Goal } from "../gen/Goal";
import type { GoalPred } from "../gen/GoalPred";
import type { GuessAt } from "../gen/GuessAt";
import type { GuessOptions } from "../gen/GuessOptions";
import type { BeliefPoint } from "../gen/BeliefPoint";

// The boundary types are generated from the Rust types by ts-rs (`cargo test --test
// ts_types` writes www/gen/); none is written again by hand here.
export type {
  Action,
  AgentId,
  AgentView,
  ApartmentInfo,
  ApartmentView,
  BeliefView,
  CandidateView,
  Choice,
  Effect,
  Entity,
  Failure,
  FurnId,
  FurnitureView,
  GoalView,
  Hand,
  HelperEntry,
  HelperKind,
  HelperOptions,
  HelperSuggestion,
  LastView,
  LogEntry,
  ObjId,
  ObjectView,
  OptionSpec,
  ParticleView,
  Placement,
  PosteriorRow,
  RoomId,
  RoomView,
  StepRecord,
  Target,
  TaskInfo,
  TaskType,
  View,
  HelperView,
  SceneView,
  MainKind,
  Protocol,
  Question,
  Row,
  StepRow,
  TrialRow,
  SlotEntry,
  Verdict,
  TrialPlan,
  Answer,
  Guess,
  Goal,
  GoalPred,
  GuessAt,
  GuessOptions,
  BeliefPoint,
};

/** One played step as a study keeps it (a step row's two actions and state hash), to play a trial on after a reload. */
export interface PlayedStep {
  main: Action;
  helper: Action;
  hash: string;
}

/** The result of one action in one step: `{Ok: effect}` or `{Err: failure}` (serde's `Result`). */
export type Outcome = StepRecord["outcomes"][number];
/** Why an action failed (the `reason` tag of the Rust `Failure` enum). */
export type FailureReason = Failure["reason"];

let ready: Promise<void> | null = null;

/**
 * Loads and instantiates the wasm module; call (and await) once before anything else.
 * Later calls return the same promise.
 *
 * @param wasmUrl where `nopa_bg.wasm` is, as the entry module (the worker) says: this module
 *   may be bundled into a chunk elsewhere.
 */
export function initNopa(wasmUrl: string | URL): Promise<void> {
  if (!ready) {
    ready = init({ module_or_path: wasmUrl }).then(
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

/**
 * The task id `name` stands for, read by Rust's `TaskType::parse` (as the CLI reads it:
 * the code names and the paper's, any case, spaces or hyphens for underscores), or `null`.
 */
export function parseTask(name: string): TaskType | null {
  return call(() => (raw.rawParseTask(name) ?? null) as TaskType | null);
}

/** The helper registry, in menu order (NOPA, the page's default, first). */
export function helpers(): HelperEntry[] {
  return call(() => raw.rawHelpers() as HelperEntry[]);
}

/** Every helper option with its label, description and accepted range (the Rust `OPTIONS`). */
export function helperOptions(): OptionSpec[] {
  return call(() => raw.rawOptions() as OptionSpec[]);
}

/**
 * What both seats' games share: the wasm game they own, stepping, stepping back, the state
 * hash and the helper's log in words (never the goal; a recording holds the episode file, so
 * only the main seat's {@link Game} gives one).
 */
abstract class Played {
  private g: raw.RawGame | null;

  protected constructor(g: raw.RawGame) {
    this.g = g;
  }

  protected get raw(): raw.RawGame {
    if (!this.g) throw new Error("this game was freed");
    return this.g;
  }

  /** Cancels the queued action (e.g. stops a walk). */
  cancel(): void {
    this.raw.cancel();
  }

  /** Plays one step if nothing waits for a choice; returns its record, or `null` if the world waited. */
  tick(): StepRecord | null {
    return call(() => (this.raw.tick() as StepRecord | null) ?? null);
  }

  /** Whether ticking would play a step (a chosen action still being carried out, the planner's turn, the warm-up). */
  get busy(): boolean {
    return this.raw.busy();
  }

  /** Hex hash of the current world state (identical natively and in wasm). */
  hash(): string {
    return this.raw.hash();
  }

  /**
   * Undoes the visitor's last choice exactly: a whole walk, or one action (in watch mode,
   * one step). The world, both agents' planners and the helper's belief are as they were
   * before it, so choosing again repeats it; watch mode stays as it is.
   *
   * @returns the step count now
   */
  stepBack(): number {
    return call(() => this.raw.stepBack());
  }

  /**
   * Every step played so far, oldest first: both agents' actions, what came of them, the
   * state hash after. It holds nothing of the goal, so a helper seat has it too.
   */
  history(): StepRecord[] {
    return call(() => this.raw.history() as StepRecord[]);
  }

  /** The helper's event log from entry `from` on (oldest first); `log(0)` is all of it. */
  log(from = 0): LogEntry[] {
    return call(() => this.raw.log(Math.max(0, Math.trunc(from)) >>> 0) as LogEntry[]);
  }

  /** What a guess of the goal may be made of here: the scene's goal classes and goal containers (never the goal). */
  guessOptions(): GuessOptions {
    return call(() => this.raw.guessOptions() as GuessOptions);
  }

  /**
   * Checks a guess of the goal without scoring it.
   *
   * @throws Error naming the predicate that could not be one of this scene's goals
   */
  checkGuess(goal: Goal): void {
    call(() => this.raw.checkGuess(JSON.stringify(goal)));
  }

  /**
   * The guesses given during the episode, each with its F1 against the true goal.
   *
   * @throws Error while the episode goes on (the F1 derives from the goal), or naming a bad guess
   */
  scoreGuesses(guesses: GuessAt[]): Guess[] {
    return call(() => this.raw.scoreGuesses(JSON.stringify(guesses)) as Guess[]);
  }

  /** Releases the wasm memory; the game cannot be used afterwards. Safe to call twice. */
  free(): void {
    this.g?.free();
    this.g = null;
  }
}

/**
 * One interactive episode. The visitor chooses the main agent's actions; a walk goes on
 * by itself, one step per {@link Game.tick}, until it arrives; the world waits (no steps)
 * while nothing is queued. The helper (if any) acts in every step that is played. In watch
 * mode ({@link Game.setAutopilot}) the built-in planner plays the main agent instead, and
 * every tick plays a step until the episode ends. Call {@link Game.free} when done with it.
 */
export class Game extends Played {
  private constructor(g: raw.RawGame) {
    super(g);
  }

  /**
   * Samples an episode and starts it.
   *
   * @param apartment canonical apartment id (0–6)
   * @param task task type
   * @param seed episode seed (u32): same apartment, task and seed give the same episode
   *   (and, with the same helper, the same helper behaviour)
   * @param helper helper policy, see {@link HelperKind}; default `"none"` (use
   *   {@link Game.withOptions} for NOPA settings)
   * @throws Error if the apartment, task or helper is unknown or no episode could be sampled
   */
  static create(apartment: number, task: TaskType | string, seed: number, helper: HelperKind | string = "none"): Game {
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
    task: TaskType | string,
    seed: number,
    helper: HelperKind | string = "nopa",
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
   * A study trial in the main agent's seat: its episode, helper, options, rollout seed and
   * step limit; helper decisions are timed. `steps` (the trial's stored steps) are played
   * on first, every action and hash checked.
   *
   * @throws Error for a helper-role plan (its seat is {@link HelperSeat.forTrial}: this view has the goal)
   */
  static forTrial(plan: TrialPlan, steps?: PlayedStep[]): Game {
    if (plan.role === "helper") throw new Error("trial: a helper-role trial is played in the helper seat (HelperSeat.forTrial), which is not shown the goal");
    return call(() => new Game(raw.RawGame.forTrial(JSON.stringify(plan), steps && JSON.stringify(steps))));
  }

  /**
   * What the built-in planner would do next as the main agent: the entity to click and the
   * menu choice to take there, or `null` (a simulated participant's next move).
   */
  suggest(seed = 0): { entity: Entity; choice: Choice } | null {
    return call(() => (this.raw.suggest(seed >>> 0) as { entity: Entity; choice: Choice } | null) ?? null);
  }

  /** The helper's decision time at the last step, ms (games from {@link Game.forTrial} or {@link Game.fromRecording}). */
  helperMs(): number | null {
    return this.raw.helperMs() ?? null;
  }

  /** The helper's three most supported goal predicates after the last step, `[text, share]`, best first. */
  beliefTop3(): [string, number][] {
    return call(() => this.raw.beliefTop3() as [string, number][]);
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

  /** The episode (scene, initial state, goal) as JSON, to replay it with {@link Game.fromEpisodeJson}. */
  episodeJson(): string {
    return this.raw.episodeJson();
  }

  /**
   * The episode so far as a replayable recording (episode, helper, seed, options, the joint
   * actions, state hashes and belief summaries per step), for {@link Game.fromRecording}.
   */
  recordingJson(): string {
    return call(() => this.raw.recordingJson());
  }

  /** The helper's belief (posterior, particles, chosen move), or `null` for helpers that infer no goal. */
  belief(): BeliefView | null {
    return call(() => (this.raw.belief() as BeliefView | null) ?? null);
  }

  /** The belief's F1 against the true goal after each step (a teacher's view; empty without a belief). */
  f1(): Float64Array {
    return call(() => this.raw.f1());
  }

}

/** How a whole episode played by the one episode loop ended ({@link playEpisode}). */
export interface WholeRun {
  /** Steps counted for the speedup: the step of success, else the step limit. */
  length: number;
  success: boolean;
  /** `owah run --json`'s `trajectory_hash`. */
  trajectoryHash: string;
  /**
   * The helper's belief's F1 against the goal after each step (index 0: after step 1), `null`
   * where it had none yet; all `null` for a helper without a belief.
   */
  f1: (number | null)[];
}

/**
 * Plays a whole episode with `helper` beside `main` (the `Rollout` of `owah run` for the
 * same apartment, task, seed and main): what a person's help is set against, e.g. the
 * main agent alone (`"none"`) and NOPA on the same episode and seed.
 */
export function playEpisode(apartment: number, task: TaskType | string, seed: number, helper: HelperKind, main: MainKind = "planner"): WholeRun {
  return call(() => {
    const ep = raw.RawEpisode.sample(apartment, task, seed >>> 0);
    try {
      const r = new raw.RawRollout(ep, main, JSON.stringify({ helper, seed: seed >>> 0 }));
      try {
        const f1: (number | null)[] = [];
        // Step by step, to read the belief after each step (`run` plays to the end at once).
        while (r.step() !== null) f1.push(r.beliefF1() ?? null);
        return { length: r.length(), success: r.success(), trajectoryHash: r.trajectoryHash(), f1 };
      } finally {
        r.free();
      }
    } finally {
      ep.free();
    }
  });
}

/**
 * One interactive episode with the visitor in the helper seat: the built-in planner (or a
 * noisy, human-like main, docs/mains.md) plays the main agent towards a goal the visitor
 * is never told. What this class hands out is what a helper may see: the scene and the
 * main agent's actions ({@link HelperView}); it has no method that returns the goal. The
 * helper waits during the first 2 steps, as every helper does; after that the world waits
 * for the visitor's choice each step ({@link HelperSeat.wait} lets it move on), and a walk
 * goes on by itself until it arrives.
 *
 * ```ts
 * const seat = HelperSeat.create(0, "setup_table", 1);
 * while (seat.busy) seat.tick();          // the warm-up
 * seat.choose(seat.options({ kind: "furniture", id: 3 })[0].action);
 * ```
 */
export class HelperSeat extends Played {
  private constructor(g: raw.RawGame) {
    super(g);
  }

  /**
   * Samples the episode (as {@link Game.create}: the same apartment, task and seed give the
   * same episode and the same main agent) and seats the visitor as the helper.
   *
   * @param main who plays the main agent: `"planner"` (default) or a noisy main
   * @throws Error if the apartment, task or main is unknown or no episode could be sampled
   */
  static create(apartment: number, task: TaskType | string, seed: number, main: MainKind = "planner"): HelperSeat {
    return call(() => new HelperSeat(raw.RawGame.asHelper(apartment, task, seed >>> 0, main)));
  }

  /** Replays a recording of the helper seat (one with `external_helper`), every hash checked. */
  static fromRecording(json: string, upto?: number): HelperSeat {
    const n = upto === undefined ? undefined : Math.max(0, Math.trunc(upto)) >>> 0;
    const g = call(() => raw.RawGame.fromRecording(json, n));
    if (!(g.helperView() as HelperView).external_helper) {
      g.free();
      throw new Error("this recording's helper was a helper policy, not a person: open it with Game.fromRecording");
    }
    return new HelperSeat(g);
  }

  /**
   * A helper-role study trial: its episode, its main agent (`plan.main`), rollout seed and
   * step limit, the participant in the helper seat. `steps` (the trial's stored steps) are
   * played on first, every action and hash checked, the main agent deciding again: it goes
   * on as it was.
   *
   * @throws Error for a main-role plan, or steps that do not replay (naming the first that differs)
   */
  static forTrial(plan: TrialPlan, steps?: PlayedStep[]): HelperSeat {
    if (plan.role !== "helper") throw new Error("trial: a main-role trial is played in the main agent's seat (Game.forTrial)");
    return call(() => new HelperSeat(raw.RawGame.forTrial(JSON.stringify(plan), steps && JSON.stringify(steps))));
  }

  /**
   * The episode as a replayable recording, once it is over (a study's trial row keeps it).
   * It holds the episode file, goal included, so it is refused while the episode goes on.
   */
  recordingJson(): string {
    if (!this.view().finished) throw new Error("recordingJson: the helper seat's recording holds the goal; it is given once the episode is over");
    return call(() => this.raw.recordingJson());
  }

  /** What the helper seat sees now: the scene and the main agent's actions; no goal. */
  view(): HelperView {
    return call(() => this.raw.helperView() as HelperView);
  }

  /** The helper's actions that make sense at `entity` right now (may be empty). */
  options(entity: Entity): Choice[] {
    return call(() => this.raw.helperOptions(entity.kind, entity.id) as Choice[]);
  }

  /**
   * Queues the helper's next action (replacing a walk in progress); chosen during the
   * warm-up it waits for its turn.
   *
   * @throws Error saying why it cannot be done now
   */
  choose(a: Action): void {
    call(() => this.raw.chooseHelper(a));
  }

  /** Lets one step pass without acting. */
  wait(): void {
    this.choose({ type: "noop" } as Action);
  }

  /** The goal in words once the episode is over (the end card's reveal); `null` while it goes on. */
  revealedGoal(): string | null {
    return this.raw.revealedGoal() ?? null;
  }

  /**
   * What helper policy `kind` would do now in this seat (default settings, its RNG seeded as
   * in a rollout with seed `seed`), having watched every step so far: a simulated
   * participant's next choice. Click `entity` and take `choice`, or (`entity` null) send
   * `choice.action` as it is. `null` once the episode is over. With `epsilon`, a wait instead
   * that often (a noisy simulated helper; drawn in Rust from the seed and the step).
   *
   * @throws Error if `kind` is not a helper key, is HP_GT (it is given the goal), or `epsilon` is no probability
   */
  suggest(kind: HelperKind, seed: number, epsilon = 0): HelperSuggestion | null {
    return call(() => (this.raw.suggestHelper(kind, seed >>> 0, epsilon) as HelperSuggestion | undefined) ?? null);
  }

  /**
   * After the end, what NOPA (default settings, this episode's seed), watching the main agent
   * as it played here, believed and would have done at each step where the visitor chose.
   *
   * @throws Error while the episode goes on
   */
  beliefReplay(): BeliefPoint[] {
    return call(() => this.raw.beliefReplay() as BeliefPoint[]);
  }

}
