/**
 * Latency samples taken in this wasm instance, for `npm run bench:wasm` and the worker's
 * bench calls. Slow (seconds to minutes): run them in a worker; never assert on the figures.
 *
 * @module
 */
import * as raw from "../../pkg/nopa.js";
import { call } from "./call";

/**
 * Planner latency samples, microseconds per planner call, one per sampled state
 * (`main_us`: the main agent's planner; `helper_us`: the helper's, with fewer simulations).
 */
export interface PlannerSamples {
  main_us: number[];
  helper_us: number[];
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

