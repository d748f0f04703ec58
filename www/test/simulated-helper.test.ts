/**
 * The simulated participant of a helper-seat trial (www/jspsych/simulated-helper.ts): which
 * helper, how noisy, and that its draws repeat from the seed.
 */
import { describe, expect, test } from "vitest";
import { draws, simulatedHelper, waitsInstead } from "../jspsych/simulated-helper";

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

describe("the noisy NOPA's waits", () => {
  test("the same seed draws the same sequence; another seed another", () => {
    const a = draws(7);
    const b = draws(7);
    const c = draws(8);
    const xs = Array.from({ length: 5 }, () => a());
    expect(Array.from({ length: 5 }, () => b())).toEqual(xs);
    expect(Array.from({ length: 5 }, () => c())).not.toEqual(xs);
    expect(xs.every((x) => x >= 0 && x < 1)).toBe(true);
  });

  test("ε = 0 never waits, ε = 1 always does, and ε = 0.3 waits about 30% of 10 000 turns", () => {
    const count = (epsilon: number) => {
      const d = draws(3);
      let n = 0;
      for (let i = 0; i < 10_000; i++) n += waitsInstead({ kind: "nopa", epsilon }, d) ? 1 : 0;
      return n;
    };
    expect(count(0)).toBe(0);
    expect(count(1)).toBe(10_000);
    // Binomial(10 000, 0.3): SD 46; 5 SD either side.
    expect(Math.abs(count(0.3) - 3000)).toBeLessThan(230);
  });

  test("HP_RG is never made to wait", () => {
    const d = draws(1);
    expect(Array.from({ length: 100 }, () => waitsInstead({ kind: "hp_rg", epsilon: 0 }, d)).some(Boolean)).toBe(false);
  });
});
