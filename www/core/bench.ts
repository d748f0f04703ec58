/**
 * Latency samples taken in this wasm instance (`src/wasm/bench.rs`), for `npm run bench:wasm`.
 * Slow (seconds to minutes): run them in a worker; never assert on the figures.
 *
 * @module
 */
import * as raw from "./raw";
import { u32 } from "./played";

/**
 * Planner latency samples, microseconds per planner call, one per sampled state
 * (`main_us`: the main agent's planner; `helper_us`: the helper's, with fewer simulations).
 */
export interface PlannerSamples {
  main_us: number[];
  helper_us: number[];
}

export const BENCH_OPS = {
  /** The planners timed over states of the first `episodes` test episodes (each sample averages a few calls). */
  benchPlanner: (episodes: number) => raw.rawBenchPlanner(u32(episodes)) as PlannerSamples,
  /** GPN latency: microseconds per forward pass plus sampling of `k` goals, over the first `episodes` test episodes. */
  benchGpn: (episodes: number, k = 20) => raw.rawBenchGpn(u32(episodes), Math.max(1, u32(k))) as number[],
  /** NOPA decision latency: microseconds per helper decision over the first `episodes` test episodes. */
  benchNopa: (episodes: number) => Array.from(raw.rawBenchNopa(u32(episodes)) as ArrayLike<number>),
};
