/**
 * `jsPsychOwah.info`: the plugin's parameters and data, as jsPsych 8 reads them. The
 * parameters that make the trial (episode, helper, options, step limit, condition,
 * partner name) are checked by the Rust code (`src/study/trial_params.rs`), which names
 * the parameter that is wrong.
 *
 * @module
 */
import type { ParameterType } from "jspsych";

/**
 * jsPsych's `ParameterType` values. Written out, not imported, so the plugin has no bare
 * import and loads from a plain `<script type="module">` next to jsPsych's own script
 * tag; each is typed as the member it stands for, so a jsPsych whose enum changed fails
 * to compile here.
 */
const T = {
  BOOL: 0 as const satisfies ParameterType.BOOL,
  STRING: 1 as const satisfies ParameterType.STRING,
  INT: 2 as const satisfies ParameterType.INT,
  FUNCTION: 4 as const satisfies ParameterType.FUNCTION,
  OBJECT: 12 as const satisfies ParameterType.OBJECT,
} as unknown as {
  BOOL: ParameterType.BOOL;
  STRING: ParameterType.STRING;
  INT: ParameterType.INT;
  FUNCTION: ParameterType.FUNCTION;
  OBJECT: ParameterType.OBJECT;
};

export const VERSION = "0.1.0";

export const info = {
  name: "owah",
  version: VERSION,
  parameters: {
    /** Canonical apartment 0–6 (3 and 6 are the test apartments). With `task` and `seed`; or give `episode`. */
    apartment: { type: T.INT, default: null as number | null },
    /**
     * Task type: setup_table, put_dishwasher, put_fridge, prepare_food, watch_tv, or the
     * paper's names set_table (or "Set table"), stock_fridge, prepare_meal, get_snacks; any
     * case, with spaces or hyphens for underscores. The data names the task by its code name.
     */
    task: { type: T.STRING, default: null as string | null },
    /** Episode seed (0 … 2³² − 1): the same apartment, task and seed is the same episode as on the demo page and in `owah run`. */
    seed: { type: T.INT, default: null as number | null },
    /** Instead of the three above: `{test: 0–99}` (an episode of the test set) or `{apartment, task, seed}`. */
    episode: { type: T.OBJECT, default: null as { test?: number; apartment?: number; task?: string; seed?: number } | null },
    /**
     * Instead of a reference: a whole episode file's text (apartment, objects, start state,
     * goal), as the demo's "Download episode", `Game.episodeJson()` and `owah episode-sample`
     * write it. Text, not a parsed object: JavaScript numbers cannot carry its 64-bit random
     * state. Checked like any episode file; the data's `episode` is "file:" and a hash of it.
     */
    episode_json: { type: T.STRING, default: null as string | null },
    /** The helper by method key (`nopa`, `hp_gt`, `hp_gpn`, `none`, …: the registry's keys). Unset: `nopa`, or `none` in the helper seat (the participant is the helper). */
    helper: { type: T.STRING, default: null as string | null },
    /** The helper's settings (`k`, `t_prop`, `w_r`, …), checked against the ranges of the registry; unset ones are the helper's defaults. */
    helper_options: { type: T.OBJECT, default: {} as Record<string, number | boolean> },
    /**
     * The participant's seat: `"main"` (default), or `"helper"`: the participant helps `main`
     * without being told its goal (the screen shows the partner's actions and a Wait button,
     * W; no goal, and no helper belief). The data then has `role`, `main`, `rollout_seed` and
     * `guesses`, as the experiment mode's trial rows (docs/study.md).
     */
    role: { type: T.STRING, default: "main" },
    /** Helper seat only: who plays the main agent, `planner` or a noisy main (`human`, `boltzmann:10`, docs/mains.md). */
    main: { type: T.STRING, default: null as string | null },
    /**
     * Helper seat only: shows a "guess the goal" box (count × object × on/in × place, from the
     * scene); each guess is kept with its step before the next input is taken, and scored in
     * the data's `guesses` once the trial is over.
     */
    guess: { type: T.BOOL, default: false },
    /** Step limit of the trial (1–250; the benchmark's is 250). */
    max_steps: { type: T.INT, default: 250 },
    /** The condition's name in the data (default: the helper key). Never shown. */
    condition: { type: T.STRING, default: null as string | null },
    /** What the participant calls the helper on screen. */
    partner_name: { type: T.STRING, default: "your partner" },
    /** Shows the helper's belief (its goal hypotheses and chosen move), as the demo does. Off for studies. */
    show_belief: { type: T.BOOL, default: false },
    /** Shows the helper's method name (e.g. "NOPA") instead of `partner_name`. Off for blind studies. */
    show_helper_name: { type: T.BOOL, default: false },
    /** Seeds the helper's randomness (0: the evaluation's first run, so planner runs compare). */
    rollout_seed: { type: T.INT, default: 0 },
    /** The study's id in each step row (`row_id` = study/participant/session/trial_index/step; the session is random per page load). */
    study: { type: T.STRING, default: "jspsych" },
    /**
     * The participant's id in each step row (jsPsych's `data.addProperties` does not reach
     * `on_step`). Empty: an id made for this page load ("anon-…"), so a reload's rows never
     * share ids with the first load's.
     */
    participant: { type: T.STRING, default: "" },
    /**
     * Called with each step's row as soon as the step is played; a returned Promise is
     * awaited before the participant's next input is taken (so a row can be stored first).
     * If it rejects (or throws), the row is offered again after 1, 2, 4 and 8 s (a live
     * trial shows this, with a button to try at once); after the fifth failure the trial
     * ends with `error` set, the row kept in `steps` and named in `unsaved_steps`.
     */
    on_step: { type: T.FUNCTION, default: (() => undefined) as (row: import("../gen/StepRow").StepRow) => void | Promise<void> },
    /**
     * Helper seat with `guess` only: called with each goal guess as it is saved
     * (`{study, participant, session, trial_index, step, goal, text}`, unscored: the F1 is
     * the data's, at the end). A returned Promise is awaited before the next input is taken;
     * if it rejects, the box says the guess was not saved and the participant may save it again.
     */
    on_guess: { type: T.FUNCTION, default: (() => undefined) as (guess: import("./settings").GuessHandOver) => void | Promise<void> },
  },
  data: {
    /** "a3/setup_table/7", "test:3", or "file:" and a hash of the `episode_json` given. */
    episode: { type: T.STRING },
    /** The condition's name (the helper key unless given). */
    condition: { type: T.STRING },
    /** The helper's method key. */
    helper: { type: T.STRING },
    /** Steps played. */
    length: { type: T.INT },
    /** Whether the goal was reached within `max_steps`. */
    success: { type: T.BOOL },
    /** The trial's step limit (a failed trial counts this long, as in the paper). */
    max_steps: { type: T.INT },
    /** State hash after the last step (a replay must reproduce it). */
    hash: { type: T.STRING },
    /** The trial as a `nopa-recording/1` JSON text: the demo's Import and `owah analyze` replay it. */
    recording: { type: T.STRING },
    /** One row per step, the experiment mode's `StepRow` schema. */
    steps: { type: T.OBJECT, array: true },
    /** The steps whose row `on_step` never took, after its retries (their rows are in `steps`); empty unless `error` is set. */
    unsaved_steps: { type: T.INT, array: true },
    /** `null`, or why the trial stopped early (`on_step` kept failing, or the worker did; then `recording` is empty). */
    error: { type: T.STRING },
    /** Helper seat only (absent otherwise): `"helper"`. */
    role: { type: T.STRING },
    /** Helper seat only: who played the main agent (`planner`, a noisy main). */
    main: { type: T.STRING },
    /** Helper seat only: the rollout seed (the analysis's planner runs use it). */
    rollout_seed: { type: T.INT },
    /**
     * Helper seat only: the goal guesses given (`guess: true`), `{step, goal, f1}` each, scored
     * by the worker once the trial is over (the F1 derives from the goal, so never during play).
     */
    guesses: { type: T.OBJECT, array: true },
    /** Helper seat only, on a trial that stopped before its end: its guesses, `{step, goal}`, unscored. */
    unscored_guesses: { type: T.OBJECT, array: true },
  },
} as const;

/**
 * The parameters only the page uses; every other one of `info.parameters` goes to Rust,
 * which refuses one it does not know (so the two lists cannot drift apart unnoticed).
 */
export const PAGE_PARAMETERS: readonly string[] = ["show_belief", "show_helper_name", "study", "participant", "on_step", "on_guess"];
