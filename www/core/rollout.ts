/**
 * A whole episode played by the one episode loop (`src/wasm/rollout.rs`): the npm package's
 * {@link Rollout}, and {@link playEpisode} for the pages (what a person's help is set against).
 *
 * @module
 */
import * as raw from "./raw";
import type { Episode } from "./world";
import type { Action, Belief, End, HelperKind, MainKind, RolloutConfig, StepRecord, TaskType } from "./types";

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

export const ROLLOUT_OPS = {
  /**
   * Plays a whole episode with `helper` beside `main` (the `Rollout` of `owah run` for the same
   * apartment, task, seed and main), replacing no game: what a person's help is set against,
   * e.g. the main agent alone (`"none"`) and NOPA on the same episode and seed.
   */
  playEpisode: (apartment: number, task: TaskType | string, seed: number, helper: HelperKind, main: MainKind = "planner"): WholeRun => {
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
  },
};
