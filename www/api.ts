/**
 * The scripting API of the npm package: the O-WAH world as a step function, any helper
 * (NOPA by default) and the built-in planner as policies — for researchers who drive
 * episodes from JavaScript (see `www/examples/`). Mirrors the raw wasm classes
 * (`RawEpisode`, `RawWorld`, `RawHelper`, `RawPlanner`) as rapier.js does: each class
 * owns wasm memory until you call `free()`; errors are `Error`s naming what is wrong.
 *
 * ```js
 * import { init, Episode, World, Helper, Planner } from "nopa";
 * await init();
 * const ep = Episode.sample(3, "setup_table", 1);
 * const world = new World(ep, 0);
 * const main = new Planner(ep, 0);      // the built-in planner plays the main agent
 * const helper = new Helper(ep, "nopa"); // infers the goal from the main agent's actions
 * while (!world.success() && world.steps < 250) world.step(main.act(world), helper.act(world));
 * console.log(world.steps, world.hash(), helper.belief(world)?.posterior.slice(0, 3));
 * [helper, main, world, ep].forEach((x) => x.free());
 * ```
 *
 * @module
 */
import initWasm, * as raw from "../pkg/nopa.js";
import type { Action, AgentId, HelperId, HelperOptions, Outcome, TaskId } from "./nopa";

export type { Action, AgentId, HelperId, HelperOptions, Outcome, TaskId };

/** The helpers by method key (the evaluation's names). */
export type HelperKey = HelperId;

/** A helper's belief after its last decision, as the Rust `Belief` serialises. */
export interface Belief {
  rounds: number;
  particles: { goal: { preds: { rel: "on" | "inside"; obj: string; container: number; count: number }[] }; alive: boolean; rejected_by: Action | null }[];
  /** [predicate index (0–135), count, share of live particles], best first. */
  posterior: [number, number, number][];
  candidates: unknown[];
  chosen: unknown | null;
}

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
  static sample(apartment: number, task: TaskId, seed: number): Episode {
    return new Episode(raw.RawEpisode.sample(apartment, task, seed));
  }
  /** Reads an episode file as {@link toJson} writes it. */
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

/** The world of one episode; {@link step} is the pure transition applied in place. */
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
  /** The state as plain data. */
  state(): unknown {
    return this.raw.state();
  }
  /** The state and last actions as bytes, for {@link restore}. */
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
  constructor(episode: Episode, kind: HelperKey = "nopa", seed = 0, options: HelperOptions = {}) {
    this.raw = new raw.RawHelper(episode.raw, kind, seed, JSON.stringify(options));
  }
  /** The helper's next action in `world` (call once per step, before {@link World.step}). */
  act(world: World): Action {
    return this.raw.act(world.raw) as Action;
  }
  /** The belief after the last {@link act}, or `null` for helpers that infer nothing. */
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
