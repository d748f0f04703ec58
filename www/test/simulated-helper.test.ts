/**
 * The simulated participant of a helper-seat trial (www/jspsych/simulated-helper.ts): which
 * helper and how noisy. Its waits are drawn in Rust (tests/it/helper_seat.rs, the noisy helper).
 */
import { describe, expect, test } from "vitest";
import { simulatedHelper } from "../jspsych/simulated-helper";

describe("simulation_options of a helper-seat trial", () => {
  test("NOPA, noiseless, unless told otherwise", () => {
    expect(simulatedHelper({})).toEqual({ kind: "nopa", epsilon: 0 });
    expect(simulatedHelper({ helper: "hp_rg" })).toEqual({ kind: "hp_rg", epsilon: 0 });
    expect(simulatedHelper({ helper: "nopa", epsilon: 0.25 })).toEqual({ kind: "nopa", epsilon: 0.25 });
  });

  test("a wrong value is named, never replaced", () => {
    expect(() => simulatedHelper({ helper: "hp_gt" })).toThrow(`jsPsychOwah: simulation_options 'helper': "hp_gt" is not a simulated helper: use "hp_rg" or "nopa"`);
    expect(() => simulatedHelper({ epsilon: 1.5 })).toThrow("simulation_options 'epsilon': 1.5 is not a probability from 0 to 1");
    expect(() => simulatedHelper({ epsilon: "0.1" })).toThrow("simulation_options 'epsilon'");
    expect(() => simulatedHelper({ epsilon: Number.NaN })).toThrow("simulation_options 'epsilon'");
    expect(() => simulatedHelper({ helper: "hp_rg", epsilon: 0.2 })).toThrow("only NOPA is made noisy");
  });
});
