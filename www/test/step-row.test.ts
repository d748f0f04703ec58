/** A step's row (trial/step-row.ts) as src/study/rows.rs defines its columns, filled by hand. */
import { expect, test } from "vitest";
import type { StepRecord, TrialPlan } from "../core/nopa";
import { stepRow } from "../trial/step-row";

const plan: TrialPlan = {
  trial_index: 3,
  practice: false,
  episode: { id: "test:7", apartment: 3, task: "put_fridge", seed: 10056 },
  condition: "nopa",
  helper: "nopa",
  options: {},
  partner: "your partner",
  rollout_seed: 10056,
  max_steps: 250,
};
const rec: StepRecord = {
  step: 12,
  actions: [{ type: "grab", obj: 4 }, { type: "noop" }],
  outcomes: [{ Ok: "grabbed" }, { Err: { reason: "busy" } as never }],
  hash: "ab12",
};

test("every column comes from where the schema says", () => {
  const row = stepRow({ study: "pilot", participant: "p-1", trial: plan }, rec, 5400, 812.6, 3.5, [["on(plate, table)", 0.5]]);
  expect(row).toEqual({
    row_id: "pilot/p-1/3/12",
    study: "pilot",
    participant: "p-1",
    trial_index: 3,
    practice: false,
    episode: "test:7",
    condition: "nopa",
    helper: "nopa",
    step: 12,
    main_action: { type: "grab", obj: 4 },
    helper_action: { type: "noop" },
    main_outcome: { Ok: "grabbed" },
    helper_outcome: { Err: { reason: "busy" } },
    hash: "ab12",
    time_elapsed: 5400,
    rt: 813,
    helper_ms: 3.5,
    belief_top3: [["on(plate, table)", 0.5]],
  });
});

test("the row id is unique per study, participant, trial and step; rt is rounded to whole ms", () => {
  const a = stepRow({ study: "s", participant: "p", trial: { ...plan, trial_index: 0, practice: true } }, { ...rec, step: 1 }, 0, 0.4, null, []);
  expect(a.row_id).toBe("s/p/0/1");
  expect(a.practice).toBe(true);
  expect(a.rt).toBe(0);
  expect(a.helper_ms).toBeNull();
  expect(stepRow({ study: "s", participant: "p", trial: plan }, rec, 0, 1.5, null, []).rt).toBe(2);
});
