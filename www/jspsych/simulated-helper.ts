/**
 * Who plays the helper seat when jsPsych simulates a helper-role trial: a helper policy's
 * choice at each turn (`Session::simulated_helper` in the worker: HP_RG, or NOPA), and for
 * NOPA a "noisy NOPA": with probability `epsilon` the simulated person waits instead of
 * taking NOPA's choice. Rust draws it from the trial's rollout seed and the step, so the same
 * trial simulates the same way in data-only and visual mode, and again.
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
