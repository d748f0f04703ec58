/**
 * What the plugin gives one trial's run (`run.ts`): the parameters checked, the ids of the
 * page load, the trial's hooks; and what its `on_guess` hook gets.
 *
 * @module
 */
import type { GuessAt, StepRow } from "../core/types";

export interface RunSettings {
  /** Where to draw; `null` plays without a screen (simulation, data-only). */
  display: HTMLElement | null;
  /** The trial's parameters that Rust checks and reads (see `info.ts`). */
  params: Record<string, unknown>;
  trialIndex: number;
  study: string;
  participant: string;
  /** This page load's session (every row's `session`). */
  session: string;
  showBelief: boolean;
  showHelperName: boolean;
  onStep: (row: StepRow) => void | Promise<void>;
  /** Hears each goal guess as it is saved, before the next input (helper seat with `guess`). */
  onGuess?: (guess: GuessHandOver) => void | Promise<void>;
  /** Milliseconds between the steps of a walk (each is animated); 0 without a screen. */
  stepMs: number;
}

/** A goal guess as `on_guess` gets it: whose, at which step, its predicates and their words; unscored. */
export interface GuessHandOver extends GuessAt {
  /** The trial's `study`. */
  study: string;
  /** The trial's `participant`. */
  participant: string;
  /** This page load's session (the rows' `session`). */
  session: string;
  /** The trial's index in the timeline (the rows' `trial_index`). */
  trial_index: number;
  /** The guess in the scene's words ("3 plates on the kitchen table; …"). */
  text: string;
}
