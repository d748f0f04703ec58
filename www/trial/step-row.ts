/**
 * One played step as a {@link StepRow} (the schema of `src/study/rows.rs`): the one place
 * the row is assembled, for the experiment page and the jsPsych plugin alike.
 *
 * @module
 */
import type { StepRecord, StepRow, TrialPlan } from "../core/nopa";

/** Whose step it is: the study, the participant and the trial being played. */
export interface StepOwner {
  study: string;
  participant: string;
  trial: TrialPlan;
}

/**
 * The row of step `rec`. `timeElapsed`: ms since the trial started; `rt`: the
 * participant's think time (0 for the later steps of a walk); `helperMs`, `top3`: from
 * the worker's reply.
 */
export function stepRow(o: StepOwner, rec: StepRecord, timeElapsed: number, rt: number, helperMs: number | null, top3: [string, number][]): StepRow {
  const t = o.trial;
  return {
    row_id: `${o.study}/${o.participant}/${t.trial_index}/${rec.step}`,
    study: o.study,
    participant: o.participant,
    trial_index: t.trial_index,
    practice: t.practice,
    episode: t.episode.id,
    condition: t.condition,
    helper: t.helper,
    step: rec.step,
    main_action: rec.actions[0],
    helper_action: rec.actions[1],
    main_outcome: rec.outcomes[0],
    helper_outcome: rec.outcomes[1],
    hash: rec.hash,
    time_elapsed: timeElapsed,
    rt: Math.round(rt),
    helper_ms: helperMs,
    belief_top3: top3,
  };
}
