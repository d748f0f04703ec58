/** A step's row (trial/step-row.ts) as src/study/rows.rs defines its columns, filled by hand. */
import { expect, test } from "vitest";
import type { StepRecord, TrialPlan } from "../core/nopa";
import { newSessionId, rowId, stepRow } from "../trial/step-row";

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
  questions: ["helpful"],
};
const rec: StepRecord = {
  step: 12,
  actions: [{ type: "grab", obj: 4 }, { type: "noop" }],
  outcomes: [{ Ok: "grabbed" }, { Err: { reason: "busy" } as never }],
  hash: "ab12",
};

test("every column comes from where the schema says", () => {
  const row = stepRow({ study: "pilot", participant: "p-1", session: "k7Hq2mZxk7Hq2mZx", trial: plan }, rec, 5400, 812.6, 3.5, [["on(plate, table)", 0.5]]);
  expect(row).toEqual({
    row_id: "pilot/p-1/k7Hq2mZxk7Hq2mZx/3/12",
    study: "pilot",
    participant: "p-1",
    session: "k7Hq2mZxk7Hq2mZx",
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
    resumed: false,
    away_ms: 0,
    helper_ms: 3.5,
    belief_top3: [["on(plate, table)", 0.5]],
  });
});

test("the row id is unique per study, participant, session, trial and step; rt is rounded to whole ms", () => {
  const a = stepRow({ study: "s", participant: "p", session: "", trial: { ...plan, trial_index: 0, practice: true } }, { ...rec, step: 1 }, 0, 0.4, null, []);
  // A participant who started before sessions keeps the keys of then.
  expect(a.row_id).toBe("s/p/0/1");
  expect(a.practice).toBe(true);
  expect(a.rt).toBe(0);
  expect(a.helper_ms).toBeNull();
  expect(stepRow({ study: "s", participant: "p", session: "", trial: plan }, rec, 0, 1.5, null, []).rt).toBe(2);
  expect(rowId("s", "p", "abcdefgh12345678", 3, "trial")).toBe("s/p/abcdefgh12345678/3/trial");
});

test("a resumed row says so and how long the page was away", () => {
  const r = stepRow({ study: "s", participant: "p", session: "abcdefgh12345678", trial: plan }, rec, 100, 5, null, [], { awayMs: 65000.4 });
  expect([r.resumed, r.away_ms]).toEqual([true, 65000]);
});

test("session ids are 16 letters and digits, different bytes different ids", () => {
  const zero = newSessionId(new Uint8Array(12));
  expect(zero).toBe("0".repeat(16));
  const a = newSessionId(Uint8Array.from({ length: 12 }, (_, i) => i * 21 + 1));
  const b = newSessionId(Uint8Array.from({ length: 12 }, (_, i) => i * 21 + 2));
  expect(a).toMatch(/^[0-9A-Za-z]{16}$/);
  expect(a).not.toBe(b);
  // 0xff × 12 = 2^96 − 1; 62^16 > 2^95, so the top bits still change the id.
  expect(newSessionId(new Uint8Array(12).fill(255))).not.toBe(newSessionId(Uint8Array.from({ length: 12 }, (_, i) => (i === 0 ? 127 : 255))));
});

test("a helper-seat row says its role; the person's action is the helper's; a main-role row has no role", () => {
  const seat: TrialPlan = { ...plan, condition: "help_planner", helper: "none", role: "helper", main: "planner", guess: true };
  const walk: StepRecord = { ...rec, actions: [{ type: "grab", obj: 4 }, { type: "open", furniture: 2 } as never] };
  const r = stepRow({ study: "s", participant: "p", session: "", trial: seat }, walk, 0, 0, null, []);
  expect([r.role, r.helper, r.helper_action, r.main_action]).toEqual(["helper", "none", { type: "open", furniture: 2 }, { type: "grab", obj: 4 }]);
  expect("role" in stepRow({ study: "s", participant: "p", session: "", trial: plan }, rec, 0, 0, null, [])).toBe(false);
});
