/**
 * Who plays the helper seat when jsPsych simulates a helper-role trial: a helper policy's
 * choice at each turn (`Session::suggest_helper` in the worker: HP_RG, or NOPA), and for
 * NOPA a "noisy NOPA": with probability `epsilon` the simulated person waits instead of
 * taking NOPA's choice. The draws come from a generator seeded with the trial's rollout
 * seed, so the same trial simulates the same way in data-only and visual mode, and again.
 *
 * @module
 */

/** The simulated participant of a helper-seat trial (`simulation_options.helper`, `simulation_options.epsilon`). */
export interface SimulatedHelper {
  kind: "hp_rg" | "nopa";
  /** Probability of a Wait instead of NOPA's choice at each turn (0: NOPA's every choice). */
  epsilon: number;
}

const bad = (name: string, why: string) => new Error(`jsPsychOwah: simulation_options '${name}': ${why}`);

/** Reads the simulated helper from jsPsych's `simulation_options`; a wrong value is named, never replaced. */
export function simulatedHelper(options: Record<string, unknown>): SimulatedHelper {
  const kind = options.helper ?? "nopa";
  if (kind !== "hp_rg" && kind !== "nopa") throw bad("helper", `${JSON.stringify(kind)} is not a simulated helper: use "hp_rg" or "nopa"`);
  const epsilon = options.epsilon ?? 0;
  if (typeof epsilon !== "number" || !(epsilon >= 0 && epsilon <= 1)) throw bad("epsilon", `${JSON.stringify(epsilon)} is not a probability from 0 to 1`);
  if (kind === "hp_rg" && epsilon > 0) throw bad("epsilon", "only NOPA is made noisy (HP_RG already guesses at random)");
  return { kind, epsilon };
}

/** Uniform draws in [0, 1) from `seed` (mulberry32: 32-bit state, the same sequence everywhere). */
export function draws(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Whether the simulated person waits this turn instead of taking the policy's choice. */
export function waitsInstead(h: SimulatedHelper, draw: () => number): boolean {
  // A draw per turn even at ε = 0, so the sequence does not depend on ε.
  const u = draw();
  return h.kind === "nopa" && u < h.epsilon;
}
