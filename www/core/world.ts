/**
 * The O-WAH world as a plain step function a script drives (`src/wasm/world.rs`): an
 * {@link Episode}, its {@link World}, any {@link Helper} and the built-in {@link Planner} as
 * policies. The npm package's classes (`www/package/api.ts` re-exports them); each owns wasm
 * memory until its `free()`.
 *
 * @module
 */
import * as raw from "./raw";
import type { Action, AgentId, Belief, HelperKind, HelperOptions, Outcome, State, TaskType } from "./types";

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

