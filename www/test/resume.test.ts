/**
 * Going on after a reload (experiment/resume.ts): the stored steps are replayed and the
 * trial is restored only if the replay ends where the rows end.
 */
import { describe, expect, test } from "vitest";
import type { Row, StepRow } from "../core/types";
import { checkResumed, loadTrial, playedSteps, resume, stepRowsOf } from "../experiment/resume";
import type { NopaWorker } from "../worker/client";
import type { Study } from "../experiment/study";
import type { TrialPlan } from "../core/types";

const step = (trial: number, n: number, hash: string) =>
  ({ trial_type: "nopa-step", trial_index: trial, step: n, hash, main_action: { type: "noop" }, helper_action: { type: "grab", obj: n } }) as unknown as Row & StepRow;
const trialRow = (trial: number) => ({ trial_type: "nopa-trial", trial_index: trial }) as unknown as Row;

describe("stepRowsOf", () => {
  test("the step rows of one trial, in stored order, without trial rows", () => {
    const rows = [step(0, 1, "a"), trialRow(0), step(1, 1, "b"), trialRow(1), step(1, 2, "c"), step(2, 1, "d")];
    expect(stepRowsOf(rows, 1).map((r) => r.hash)).toEqual(["b", "c"]);
    expect(stepRowsOf(rows, 3)).toEqual([]);
  });
});

describe("playedSteps", () => {
  test("the rows' actions and hashes, in order, as the worker plays them on", () => {
    expect(playedSteps([step(0, 1, "h1"), step(0, 2, "h2")])).toEqual([
      { main: { type: "noop" }, helper: { type: "grab", obj: 1 }, hash: "h1" },
      { main: { type: "noop" }, helper: { type: "grab", obj: 2 }, hash: "h2" },
    ]);
  });
});

describe("checkResumed", () => {
  const steps = [step(0, 1, "h1"), step(0, 2, "h2")];
  test("passes where the replay reached the last row", () => {
    expect(() => checkResumed({ step: 2, hash: "h2" }, steps)).not.toThrow();
    expect(() => checkResumed({ step: 0, hash: "x" }, [])).not.toThrow();
  });
  test("another hash or another step: an error naming both", () => {
    expect(() => checkResumed({ step: 2, hash: "zz" }, steps)).toThrow("the replayed trial is at step 2 with hash zz, the stored rows end at step 2 with h2");
    expect(() => checkResumed({ step: 1, hash: "h2" }, steps)).toThrow(/is at step 1 with hash h2/);
  });
});

describe("resume", () => {
  /** A worker stand-in whose game, opened with stored steps, reaches `reach` (with none: step 0). */
  function opener(reach: { step: number; hash: string }) {
    const opened: unknown[][] = [];
    const open = async (steps: unknown[]) => {
      opened.push(steps);
      return { lastView: steps.length ? reach : { step: 0, hash: "start" } };
    };
    return { opened, open };
  }

  test("no rows: the fresh game, nothing played on", async () => {
    const o = opener({ step: 0, hash: "" });
    expect(await resume(o.open, [])).toEqual({ game: { lastView: { step: 0, hash: "start" } }, replayed: 0 });
    expect(o.opened).toEqual([[]]);
  });

  test("rows whose replay matches: the game with them played on", async () => {
    const o = opener({ step: 2, hash: "h2" });
    expect(await resume(o.open, [step(0, 1, "h1"), step(0, 2, "h2")])).toEqual({ game: { lastView: { step: 2, hash: "h2" } }, replayed: 2 });
    expect(o.opened[0]).toHaveLength(2);
  });

  test("rows whose replay ends elsewhere: no game at all", async () => {
    await expect(resume(opener({ step: 2, hash: "other" }).open, [step(0, 1, "h1"), step(0, 2, "h2")])).rejects.toThrow(/stored rows end at step 2 with h2/);
  });
});

describe("loadTrial", () => {
  /** A worker stand-in whose seats note what they were asked to start and reach the last row given. */
  function worker() {
    const asked: { seat: string; plan: unknown; owner: unknown; steps: unknown[] }[] = [];
    const start = (seat: string) => ({
      forTrial: async (plan: unknown, owner: unknown, steps: { hash: string }[]) => {
        asked.push({ seat, plan, owner, steps });
        return { lastView: steps.length ? { step: steps.length, hash: steps[steps.length - 1]!.hash } : { step: 0, hash: "start" } };
      },
    });
    return { asked, nw: { main: start("main"), seat: start("helper") } as unknown as NopaWorker };
  }
  const study = (rows: Row[], session?: string) =>
    ({ progress: { study: "s1", participant: "p1", ...(session === undefined ? {} : { session }) }, db: { rowsOf: async (st: string, p: string) => (st === "s1" && p === "p1" ? rows : []) } }) as unknown as Study;
  const rows = [step(2, 1, "h1"), step(3, 1, "x"), step(2, 2, "h2")];

  test("a helper-role trial starts in the helper seat, with its own stored steps and the participant's session", async () => {
    const w = worker();
    const plan = { trial_index: 2, role: "helper" } as TrialPlan;
    const got = await loadTrial(w.nw, study(rows, "k7Hq2mZxk7Hq2mZx"), plan);
    expect(got.replayed).toBe(2);
    expect(w.asked).toEqual([{ seat: "helper", plan, owner: { study: "s1", participant: "p1", session: "k7Hq2mZxk7Hq2mZx" }, steps: playedSteps([rows[0]!, rows[2]!]) }]);
  });

  test("a main-role trial starts in the main agent's seat; a progress from before sessions has session \"\"", async () => {
    const w = worker();
    const plan = { trial_index: 3 } as TrialPlan;
    await loadTrial(w.nw, study(rows), plan);
    expect(w.asked.map((a) => [a.seat, (a.owner as { session: string }).session, a.steps.length])).toEqual([["main", "", 1]]);
  });
});
