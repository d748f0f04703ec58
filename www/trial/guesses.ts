/**
 * A helper-role trial's guesses of the goal (`guess: true`), as the experiment page and the
 * jsPsych plugin keep them: the guess box (`guess.ts`) in the trial screen's guess card,
 * each guess checked in Rust and handed to the page's `keep` (IndexedDB, or the plugin's
 * memory) while input is refused, so it is kept before the next input is taken. The page never
 * scores a guess: the worker does, once the trial is over (the F1 derives from the goal).
 *
 * @module
 */
import type { GuessAt, HelperView } from "../core/types";
import type { SeatGame } from "../worker/client";
import { GuessBox, type SavedGuess } from "./guess";
import type { TrialRunner } from "./runner";
import type { TrialView } from "./view";

/** A guess as a page keeps it until the trial is over: its step, its predicates and their words. */
export type KeptGuess = SavedGuess;

/**
 * Mounts the guess box of a trial and loads its choices. `keep` stores a checked guess (the
 * box shows it as saved only once `keep` resolves; a rejection is shown as not saved);
 * `kept` are the guesses of this trial stored before (a reload).
 */
export async function mountGuesses(
  view: TrialView,
  game: SeatGame,
  runner: TrialRunner<HelperView>,
  keep: (g: KeptGuess) => Promise<void>,
  kept: readonly KeptGuess[],
): Promise<GuessBox> {
  view.guessCard.hidden = false;
  const source = {
    guessOptions: () => game.guessOptions(),
    // Checked and stored with input refused: the world cannot move on meanwhile.
    checkGuess: (goal: GuessAt["goal"]) =>
      runner.hold(async () => {
        await game.checkGuess(goal);
        await keep({ step: runner.view.step, goal, text: box.draftText() });
      }),
  };
  const box: GuessBox = new GuessBox(view.guessCard, source, { step: () => runner.view.step });
  await box.load();
  box.restore(kept);
  return box;
}

/** The guesses to score (the seat game's `scoreGuesses`, its `trialRow` and `trialData`): their steps and predicates. */
export function toScore(kept: readonly KeptGuess[]): GuessAt[] {
  return kept.map(({ step, goal }) => ({ step, goal }));
}
