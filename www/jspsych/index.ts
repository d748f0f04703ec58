/**
 * **jsPsychOwah**: an Online Watch-And-Help trial as a jsPsych 8 plugin. The participant
 * is the main agent in a home, a helper (NOPA by default, or any method of the registry)
 * infers the goal from what the participant does and helps; the trial ends when the goal
 * is reached or `max_steps` are up.
 *
 * ```js
 * import { initJsPsych } from "jspsych";
 * import jsPsychOwah from "nopa-owah/jspsych";
 * const jsPsych = initJsPsych();
 * await jsPsych.run([{ type: jsPsychOwah, apartment: 3, task: "setup_table", seed: 1, helper: "nopa" }]);
 * jsPsych.data.get().csv(); // episode, condition, helper, length, success, hash, recording, steps, …
 * ```
 *
 * The episode runs in the page's Web Worker (`pkg/worker.js` of the package), started by
 * the first O-WAH trial and lent to each later one, so the wasm module is fetched once per
 * page; a trial jsPsych ends from outside stops it (the next trial starts another). The
 * trial draws in an open shadow root of its own in jsPsych's display element, so the host
 * page's styles and ids and the trial's never meet. Parameters are checked by the same
 * Rust code as the experiment mode's protocol files; a wrong one fails the trial with
 * "jsPsychOwah: parameter 'NAME': why" (shown, and the rejection of `jsPsych.run`).
 * A row `on_step` rejects is offered again after 1, 2, 4 and 8 s; then the trial ends
 * with `error` set and every row played in its data.
 *
 * `simulate` plays the built-in planner as the participant: in `data-only` mode without a
 * screen, in `visual` mode by clicking through the real floor plan and menus. Both modes
 * give the trial's data with the same fields, and the same episode for the same inputs.
 *
 * With `role: "helper"` the participant plays the helper seat beside `main`, never shown the
 * goal: the partner card tells what the main agent did, Wait (the button, or W) lets a step
 * pass. Simulated, a helper policy plays that seat (`Session::suggest_helper`, seeded with the
 * trial's `rollout_seed`): `simulation_options.helper` is `"nopa"` (default) or `"hp_rg"`, and
 * `simulation_options.epsilon` (0–1, default 0) makes NOPA noisy: at each turn, with that
 * probability, the simulated person waits instead of taking NOPA's choice (drawn in Rust,
 * `Session::simulated_helper`, from the rollout seed and the step, so a simulation repeats).
 *
 * @module
 */
import type { JsPsych, JsPsychPlugin, TrialType } from "jspsych";
import type { Choice, Entity } from "../core/types";
import { info, PAGE_PARAMETERS } from "./info";
import { STEP_MS } from "../trial/runner";
import { PAGE_IDS } from "./page-ids";
import { OwahRun, TrialEnded, type OwahData } from "./run";
import type { RunSettings } from "./settings";
import { showError } from "./stage";
import { simulatedHelper, type SimulatedHelper } from "./simulated-helper";

/** The plugin's `info`: its name, version, parameters and data. */
export type OwahInfo = typeof info;
/** One trial's parameters as a timeline gives them. */
export type OwahTrial = TrialType<OwahInfo>;
export type { OwahData, OwahPlugin };
export type { StepRow } from "../gen/StepRow";
// The types a StepRow names.
export type { Action, Effect, Failure, Guess, HelperKind, MainKind } from "../core/types";
// The types a helper seat's guess names.
export type { Goal } from "../gen/Goal";
export type { GoalPred } from "../gen/GoalPred";
export type { GoalClass } from "../gen/GoalClass";
export type { Rel } from "../gen/Rel";
export type { GuessHandOver } from "./settings";
export type { GuessAt } from "../gen/GuessAt";
// The types the trial's data (Rust's TrialData) names.
export type { TrialData } from "../gen/TrialData";
export type { Role } from "../gen/Role";

/** How jsPsych simulates a trial: drawn and clicked, or data alone. */
export type SimulationMode = "visual" | "data-only";


/**
 * jsPsych 8.3's own keys of a trial or timeline description (its docs: "Plugins",
 * "Timelines", "Simulation"); with `info.parameters` they are all a trial may have here,
 * so a misspelled parameter is an error, not a silent default.
 */
const JSPSYCH_KEYS: readonly string[] = [
  "type", "data", "on_start", "on_finish", "on_load", "css_classes", "post_trial_gap", "save_trial_parameters",
  "save_timeline_variables", "record_data", "simulation_options", "simulate", "extensions", "timeline",
  "timeline_variables", "conditional_function", "loop_function", "repetitions", "randomize_order", "sample",
  "on_timeline_start", "on_timeline_finish",
];

const bad = (name: string, why: string) => new Error(`jsPsychOwah: parameter '${name}': ${why}`);

/** Checks what Rust does not see: the page's own parameters, and keys no one knows. */
function checkPageParams(trial: Record<string, unknown>, description: Record<string, unknown> | undefined): void {
  for (const k of Object.keys(description ?? {})) {
    if (!(k in info.parameters) && !JSPSYCH_KEYS.includes(k)) throw bad(k, `unknown parameter (known: ${Object.keys(info.parameters).join(", ")})`);
  }
  for (const k of ["show_belief", "show_helper_name"]) if (typeof trial[k] !== "boolean") throw bad(k, `${JSON.stringify(trial[k])} is not true or false`);
  // In the helper seat the participant is the helper: there is no helper's belief or name to show.
  if (trial.role === "helper") for (const k of ["show_belief", "show_helper_name"]) if (trial[k]) throw bad(k, "not in the helper seat (role 'helper'): the participant is the helper");
  if (typeof trial.on_step !== "function") throw bad("on_step", "is not a function");
  if (typeof trial.on_guess !== "function") throw bad("on_guess", "is not a function");
  if (typeof trial.study !== "string" || !/^[\w.-]{1,64}$/.test(trial.study)) throw bad("study", "use 1–64 letters, digits, '_', '-' or '.'");
  if (typeof trial.participant !== "string" || !/^[\w.-]{0,64}$/.test(trial.participant)) throw bad("participant", "use up to 64 letters, digits, '_', '-' or '.' (empty: an id for this page load)");
}

function planParams(trial: OwahTrial): Record<string, unknown> {
  const out: Record<string, unknown> = {};
  for (const k of Object.keys(info.parameters)) {
    if (!PAGE_PARAMETERS.includes(k)) out[k] = (trial as Record<string, unknown>)[k];
  }
  return out;
}

class OwahPlugin implements JsPsychPlugin<OwahInfo> {
  static info = info;

  constructor(private readonly jsPsych: JsPsych) {}

  /** The run's settings; throws "jsPsychOwah: parameter 'NAME': why" (shown in `display`). */
  private settings(trial: OwahTrial, display: HTMLElement | null, stepMs: number): RunSettings {
    const t = trial as OwahTrial & Record<string, unknown>;
    try {
      checkPageParams(t, this.jsPsych.getCurrentTrial() as Record<string, unknown> | undefined);
    } catch (e) {
      if (display) showError(display, e);
      throw e;
    }
    return {
      display,
      params: planParams(trial),
      trialIndex: this.jsPsych.getProgress().current_trial_global,
      study: t.study as string,
      participant: (t.participant as string) || PAGE_IDS.anonymous(),
      session: PAGE_IDS.session(),
      showBelief: t.show_belief as boolean,
      showHelperName: t.show_helper_name as boolean,
      onStep: t.on_step as RunSettings["onStep"],
      onGuess: t.on_guess as RunSettings["onGuess"],
      stepMs,
    };
  }

  async trial(display_element: HTMLElement, trial: OwahTrial, on_load?: () => void): Promise<void> {
    const run = await OwahRun.start(this.settings(trial, display_element, STEP_MS)).catch(ignoreEnded);
    if (!run) return;
    on_load?.();
    await this.finishWith(run);
  }

  /**
   * Waits for the run's end and finishes the trial with its data. A trial jsPsych ended
   * itself gets nothing more; one that could not go on mid-way (`on_step` kept failing,
   * or the worker did) is finished with the steps played so far and `error` set, so the
   * study (and its data) goes on.
   */
  private async finishWith(run: OwahRun, extra?: (d: OwahData) => Record<string, unknown>): Promise<void> {
    let data: OwahData | null = null;
    try {
      data = await run.done;
    } catch (e) {
      if (!(e instanceof TrialEnded)) {
        data = await run.failedData(e);
        if (!data) {
          run.destroy();
          throw e;
        }
        console.error(e);
      }
    }
    // Destroyed before this line: jsPsych ended the trial meanwhile, and has its own data.
    const ended = run.isDestroyed;
    run.destroy();
    if (data && !ended) this.jsPsych.finishTrial(extra ? { ...data, ...extra(data) } : data);
  }

  simulate(trial: OwahTrial, simulation_mode: SimulationMode, simulation_options: { data?: Record<string, unknown> } & Record<string, unknown>, load_callback?: () => void): Promise<void> {
    return simulation_mode === "visual" ? this.simulateVisual(trial, simulation_options, load_callback) : this.simulateData(trial, simulation_options, load_callback);
  }

  /** The planner (or, in the helper seat, the simulated helper) plays through the worker; nothing is drawn. */
  private async simulateData(trial: OwahTrial, options: { data?: Record<string, unknown> } & Record<string, unknown>, load?: () => void): Promise<void> {
    const helper = this.simulated(trial, options, null);
    const run = await OwahRun.start(this.settings(trial, null, 0)).catch(ignoreEnded);
    if (!run) return;
    load?.();
    void this.play(run, helper, async (s) => run.choose(s.choice));
    await this.finishWith(run, () => this.jsPsych.pluginAPI.mergeSimulationData({}, options));
  }

  /** The planner's (or the simulated helper's) moves as clicks on the drawn plan, its menus and Wait. */
  private async simulateVisual(trial: OwahTrial, options: { data?: Record<string, unknown> } & Record<string, unknown>, load?: () => void): Promise<void> {
    const display = this.jsPsych.getDisplayElement();
    const helper = this.simulated(trial, options, display);
    const run = await OwahRun.start(this.settings(trial, display, 0)).catch(ignoreEnded);
    if (!run) return;
    load?.();
    const api = this.jsPsych.pluginAPI;
    void this.play(run, helper, async (s) => {
      if (!s.entity) {
        // Wait is a button; an action no menu offers (a hand-over) is chosen as it is.
        const wait = run.waitButton();
        if (s.choice.action.type === "noop" && wait) api.clickTarget(wait);
        else await run.choose(s.choice);
        return;
      }
      const target = run.element(s.entity);
      if (!target) throw new Error(`jsPsychOwah simulation: ${s.entity.kind} ${s.entity.id} is not on the plan`);
      const opened = run.whenMenuOpen();
      api.clickTarget(target);
      const menu = await opened;
      if (!menu) throw new Error(`jsPsychOwah simulation: a click on ${s.entity.kind} ${s.entity.id} opened no menu`);
      const item = [...menu.querySelectorAll<HTMLButtonElement>("button.menu-item")].find((b) => b.textContent === s.choice.label);
      if (!item) throw new Error(`jsPsychOwah simulation: the menu of ${s.entity.kind} ${s.entity.id} has no "${s.choice.label}"`);
      api.clickTarget(item);
    });
    await this.finishWith(run, () => api.mergeSimulationData({}, options));
  }

  /** The simulated helper of a helper-seat trial (`simulation_options`), or `null` in the main seat; a bad one is shown and thrown. */
  private simulated(trial: OwahTrial, options: Record<string, unknown>, display: HTMLElement | null): SimulatedHelper | null {
    if ((trial as Record<string, unknown>).role !== "helper") return null;
    try {
      return simulatedHelper(options);
    } catch (e) {
      if (display) showError(display, e);
      throw e;
    }
  }

  /**
   * Asks for each move while the trial takes input, and makes it: the planner's as the main
   * agent, or in the helper seat the simulated helper's (a noisy NOPA waits instead with
   * probability ε, drawn from the trial's rollout seed). A failure ends the trial with it.
   */
  private async play(run: OwahRun, helper: SimulatedHelper | null, move: (s: { entity: Entity | null; choice: Choice }) => Promise<void>): Promise<void> {
    try {
      for (;;) {
        await Promise.race([run.whenAccepting(), run.done]);
        if (!run.isAccepting) return;
        const v = run.lastView;
        if (v.finished) return;
        let s: { entity: Entity | null; choice: Choice } | null;
        if (helper) {
          // A noisy NOPA's waits are drawn in Rust, from the rollout seed and the step.
          s = await run.simulatedHelper(helper.kind, run.rolloutSeed, helper.epsilon);
        } else s = await run.suggest(v.step);
        if (!s) throw new Error(`jsPsychOwah simulation: ${helper ? helper.kind : "the planner"} has no move at step ${v.step}`);
        const step = v.step;
        await move(s);
        // A refused move leaves the step where it was; it must not repeat for ever.
        await Promise.race([run.whenAccepting(), run.done]);
        if (run.isAccepting && run.lastView.step === step) throw new Error(`jsPsychOwah simulation: the move "${s.choice.label}" at step ${step} was refused`);
      }
    } catch (e) {
      run.abandon(e instanceof Error ? e : new Error(String(e)));
    }
  }
}

/** A start that jsPsych cut short (it ended the trial meanwhile) is no error: nothing to do. */
function ignoreEnded(e: unknown): null {
  if (e instanceof TrialEnded) return null;
  throw e;
}

/** The plugin class, as jsPsych timelines take it: `{ type: jsPsychOwah, … }`. */
const jsPsychOwah = OwahPlugin;
export default jsPsychOwah;
