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
import { initNopa } from "../core/raw";
import type { Action, AgentId, AgentState, Belief, Candidate, Effect, End, Failure, FurnId, Goal, Hand, HelpEdge, HelperKind, HelperOptions, MainKind, ObjId, Outcome, ParticleInfo, Placement, RolloutConfig, RoomId, State, StepRecord, Target, TaskType } from "../core/types";

export { Episode, Helper, Planner, World } from "../core/world";
export { Rollout } from "../core/rollout";
// Every type a signature names, so a user can name it too (the API report lists them).
export type { Action, AgentId, AgentState, Belief, Candidate, Effect, End, Failure, FurnId, Goal, Hand, HelpEdge, HelperKind, HelperOptions, MainKind, ObjId, Outcome, ParticleInfo, Placement, RolloutConfig, RoomId, State, StepRecord, Target, TaskType };

/** Loads the wasm module (once). By default `nopa_bg.wasm` next to the glue, found
 * through `import.meta.url` (which Vite and plain browsers both resolve); pass a URL,
 * a `Response` or the bytes to load it from elsewhere. */
export async function init(wasm?: string | URL | Request | Response | BufferSource | WebAssembly.Module): Promise<void> {
  await initNopa(wasm);
}
