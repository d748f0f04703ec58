/**
 * One played step as a {@link StepRow} (the schema of `src/study/rows.rs`): the one place
 * the row is assembled, for the experiment page and the jsPsych plugin alike.
 *
 * @module
 */
import type { StepRecord, StepRow, TrialPlan } from "../core/nopa";

/** Whose step it is: the study, the participant, their session and the trial being played. */
export interface StepOwner {
  study: string;
  participant: string;
  /** Random per start of the study in a browser (`newSessionId`); "" for a participant who started before sessions. */
  session: string;
  trial: TrialPlan;
}

/** The `row_id` of a step or (`"trial"`) of the trial: `src/study/rows.rs` `row_id`. */
export function rowId(study: string, participant: string, session: string, trialIndex: number, step: number | "trial"): string {
  return session ? `${study}/${participant}/${session}/${trialIndex}/${step}` : `${study}/${participant}/${trialIndex}/${step}`;
}

/** A session id: 16 letters and digits from `random` (12 bytes), as `is_session_id` in Rust accepts. */
export function newSessionId(random: Uint8Array): string {
  const abc = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  let bits = 0n;
  for (const b of random) bits = (bits << 8n) | BigInt(b);
  let s = "";
  for (let i = 0; i < 16; i++) {
    s += abc[Number(bits % 62n)];
    bits /= 62n;
  }
  return s;
}

/** A resumed trial's first row: how long the page was away (ms). */
export interface Resumed {
  awayMs: number;
}

/**
 * The row of step `rec`. `timeElapsed`: ms since the trial started, time away left out;
 * `rt`: the participant's think time (0 for the later steps of a walk); `helperMs`,
 * `top3`: from the worker's reply; `resumed`: on the first row after a resume. In the helper
 * seat `helper_action` is the participant's and the row's `role` is `helper`.
 */
export function stepRow(o: StepOwner, rec: StepRecord, timeElapsed: number, rt: number, helperMs: number | null, top3: [string, number][], resumed: Resumed | null = null): StepRow {
  const t = o.trial;
  return {
    row_id: rowId(o.study, o.participant, o.session, t.trial_index, rec.step),
    study: o.study,
    participant: o.participant,
    session: o.session,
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
    resumed: resumed !== null,
    away_ms: resumed ? Math.round(resumed.awayMs) : 0,
    helper_ms: helperMs,
    belief_top3: top3,
    // The helper seat's rows say so (main-role rows stay as they were before seats).
    ...(t.role === "helper" ? { role: "helper" as const } : {}),
  };
}
