/**
 * The scripting API of the npm package: whole episodes played by the one episode loop
 * ({@link Rollout}: the same (episode, helper, seed) is the same trajectory as `owah run`
 * and the demo page), and the O-WAH world as a step function with any helper and the
 * built-in planner as policies — for researchers who drive episodes from JavaScript (see
 * `www/package/examples/`). Mirrors the raw wasm classes (`RawEpisode`, `RawRollout`, `RawWorld`,
 * `RawHelper`, `RawPlanner`) as rapier.js does: each class owns wasm memory until you call
 * `free()`; errors are `Error`s naming what is wrong.
 *
 * ```js
 * import { init, Episode, Rollout } from "nopa-owah";
 * await init();
 * const ep = Episode.sample(3, "setup_table", 1);
 * const r = new Rollout(ep, { helper: "nopa", seed: 1 }); // planner main, warm-up, 250-step limit, stuck rule
 * while (r.step()) console.log(r.steps, r.belief()?.posterior.slice(0, 3));
 * console.log(r.end(), r.length(), r.trajectoryHash());    // = owah run --apartment 3 --task setup_table --seed 1 --helper nopa --json
 * [r, ep].forEach((x) => x.free());
 * ```
 *
 * The pieces, for loops of your own (seeds derived as a `Rollout` derives them):
 *
 * ```js
 * const world = new World(ep, 1), main = new Planner(ep, 1), helper = new Helper(ep, "nopa", 1);
 * while (!world.success() && world.steps < 250)
 *   world.step(main.act(world), world.steps < 2 ? { type: "noop" } : helper.act(world));
 * ```
 *
 * @module
 */
import initWasm, * as raw from "../../pkg/nopa.js";
import type { Action, AgentId, Effect, Failure, FurnId, Hand, HelperKind, HelperOptions, ObjId, Outcome, Placement, RoomId, StepRecord, Target, TaskType } from "../core/nopa";
import type { AgentState } from "../gen/AgentState";
import type { Belief } from "../gen/Belief";
import type { Candidate } from "../gen/Candidate";
import type { End } from "../gen/End";
import type { Goal } from "../gen/Goal";
import type { MainKind } from "../gen/MainKind";
import type { HelpEdge } from "../gen/HelpEdge";
import type { ParticleInfo } from "../gen/ParticleInfo";
import type { RolloutConfig } from "../gen/RolloutConfig";
import type { State } from "../gen/State";

// Every type a signature below names, so a user can name it too (the API report lists them).
export type { Action, AgentId, AgentState, Belief, Candidate, Effect, End, Failure, FurnId, Goal, Hand, HelpEdge, HelperKind, HelperOptions, MainKind, ObjId, Outcome, ParticleInfo, Placement, RolloutConfig, RoomId, State, StepRecord, Target, TaskType };


let ready: Promise<unknown> | null = null;

/** Loads the wasm module (once). By default `nopa_bg.wasm` next to the glue, found
 * through `import.meta.url` (which Vite and plain browsers both resolve); pass a URL,
 * a `Response` or the bytes to load it from elsewhere. */
export async function init(wasm?: string | URL | Request | Response | BufferSource | WebAssembly.Module): Promise<void> {
  ready ??= initWasm(wasm === undefined ? undefined : { module_or_path: wasm });
  await ready;
}

/** An episode: apartment, objects, initial state and the main agent's goal. */
export class Episode {
  /** @internal */ raw: raw.RawEpisode;
  private constructor(r: raw.RawEpisode) {
    this.raw = r;
  }
  /** Samples an episode of canonical apartment 0–6 (test apartments: 3 and 6). */
  static sample(apartment: number, task: TaskType, seed: number): Episode {
    return new Episode(raw.RawEpisode.sample(apartment, task, seed));
  }
  /** Reads an episode file as {@link Episode.toJson} writes it. */
  static fromJson(json: string): Episode {
    return new Episode(raw.RawEpisode.fromJson(json));
  }
  toJson(): string {
    return this.raw.toJson();
  }
  /** The main agent's goal in words. */
  get goalText(): string {
    return this.raw.goalText();
  }
  free(): void {
    this.raw.free();
  }
}

/** The world of one episode; {@link World.step} is the pure transition applied in place. */
export class World {
  /** @internal */ raw: raw.RawWorld;
  /** `seed` seeds the coin that settles two agents acting on the same thing. */
  constructor(episode: Episode, seed = 0) {
    this.raw = new raw.RawWorld(episode.raw, seed);
  }
  /** Plays one joint step; returns [main, helper] outcomes. */
  step(main: Action, helper: Action): [Outcome, Outcome] {
    return this.raw.step(main, helper) as [Outcome, Outcome];
  }
  /** Why `agent` cannot do `action` now, or `null` if it can. */
  check(agent: AgentId, action: Action): string | null {
    return this.raw.check(agent, action) ?? null;
  }
  /** Steps played so far. */
  get steps(): number {
    return this.raw.steps;
  }
  /** Whether the main agent's goal holds. */
  success(): boolean {
    return this.raw.success();
  }
  /** 16 hex digits; equal states have equal hashes, natively and in wasm. */
  hash(): string {
    return this.raw.hash();
  }
  /** The state as plain data (its `rng` is opaque). */
  state(): State {
    return this.raw.state() as State;
  }
  /** The state and last actions as bytes, for {@link World.restore}. */
  snapshot(): Uint8Array {
    return this.raw.snapshot();
  }
  restore(bytes: Uint8Array): void {
    this.raw.restore(bytes);
  }
  free(): void {
    this.raw.free();
  }
}

/** A helper policy. It sees the world and the main agent's actions, never the goal
 * (only `"hp_gt"`, the oracle, is given it). */
export class Helper {
  /** @internal */ raw: raw.RawHelper;
  constructor(episode: Episode, kind: HelperKind = "nopa", seed = 0, options: HelperOptions = {}) {
    this.raw = new raw.RawHelper(episode.raw, kind, seed, JSON.stringify(options));
  }
  /** The helper's next action in `world` (call once per step, before {@link World.step}). */
  act(world: World): Action {
    return this.raw.act(world.raw) as Action;
  }
  /** The belief after the last {@link Helper.act}, or `null` for helpers that infer nothing. */
  belief(world: World): Belief | null {
    return (this.raw.belief(world.raw) as Belief | null) ?? null;
  }
  free(): void {
    this.raw.free();
  }
}

/** The built-in hierarchical planner playing the main agent towards its goal. */
export class Planner {
  /** @internal */ raw: raw.RawPlanner;
  constructor(episode: Episode, seed = 0) {
    this.raw = new raw.RawPlanner(episode.raw, seed);
  }
  act(world: World): Action {
    return this.raw.act(world.raw) as Action;
  }
  free(): void {
    this.raw.free();
  }
}

/**
 * A whole episode played by the one episode loop: the built-in planner (or a noisy,
 * human-like stand-in such as `"human"` or `"boltzmann:10"`, docs/mains.md, or your script,
 * `main: "external"`, with {@link Rollout.choose}) plays the main agent, the helper the
 * other; the first 2 steps are the helper's warm-up, the episode ends on success, at
 * `max_steps` (250) or when the main agent repeats the same grab/put 10 times. The same
 * episode, helper and seed give the same trajectory as `owah run` and the demo page.
 */
export class Rollout {
  /** @internal */ raw: raw.RawRollout;
  constructor(episode: Episode, config: Partial<RolloutConfig> = {}, main: MainKind = "planner") {
    this.raw = new raw.RawRollout(episode.raw, main, JSON.stringify(config));
  }
  /** Queues the main agent's next action (`main: "external"`); throws if it cannot be done now. */
  choose(a: Action): void {
    this.raw.choose(a);
  }
  /**
   * Queues the helper's next action (`config.external_helper: true`: your script or a
   * person plays the helper, `config.helper` stays `"none"`); `{type: "noop"}` waits a
   * step. The helper waits during the 2 warm-up steps; a choice made then is played
   * after them. A walk goes on by itself until it arrives. Throws if it cannot be done now.
   */
  chooseHelper(a: Action): void {
    this.raw.chooseHelper(a);
  }
  /** The seat whose action the next {@link Rollout.step} waits for, or `null` if it can play. */
  awaiting(): "main" | "helper" | null {
    return (this.raw.awaiting() as "main" | "helper" | undefined) ?? null;
  }
  /** Plays one step; `null` once the episode has ended (or an external seat has no action queued: see {@link Rollout.awaiting}). */
  step(): StepRecord | null {
    return (this.raw.step() as StepRecord | null) ?? null;
  }
  /** Plays to the end; returns the number of steps played. */
  run(): number {
    return this.raw.run();
  }
  get steps(): number {
    return this.raw.steps;
  }
  /** How the episode ended, or `null` while it goes on. */
  end(): End | null {
    return (this.raw.end() as End | undefined) ?? null;
  }
  success(): boolean {
    return this.raw.success();
  }
  /** Steps counted for the speedup: the step of success, else the step limit. */
  length(): number {
    return this.raw.length();
  }
  /** The state hash now (16 hex digits). */
  hash(): string {
    return this.raw.hash();
  }
  /** One hash over every step's state hash (`owah run --json`'s `trajectory_hash`). */
  trajectoryHash(): string {
    return this.raw.trajectoryHash();
  }
  /** Every step record so far. */
  history(): StepRecord[] {
    return this.raw.history() as StepRecord[];
  }
  /** The helper's belief after its last decision, or `null` for helpers that infer nothing. */
  belief(): Belief | null {
    return (this.raw.belief() as Belief | null) ?? null;
  }
  free(): void {
    this.raw.free();
  }
}
