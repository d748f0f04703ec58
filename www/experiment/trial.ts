/**
 * One trial of the study being played, in either seat: its game loaded (fresh, or replayed
 * from its stored steps after a reload, resume.ts), the trial runner on the page's screen,
 * each step's row stored before the next input, the guess box of a helper-role trial with
 * guesses, and its end, which moves on to the questions (after-trial.ts).
 *
 * @module
 */
import { byId } from "../core/dom";
import { message } from "../core/text";
import type { Choice, HelperView, Row, StepRow, TrialPlan, View } from "../core/types";
import { chooseLayout, planSize } from "../plan/layout";
import { mountGuesses } from "../trial/guesses";
import { STEP_MS, TrialRunner, type Resumed } from "../trial/runner";
import { HELPER_SEAT, MAIN_SEAT, type TrialSeat } from "../trial/seat";
import type { AnyView, PlayedGame, SeatGame } from "../worker/client";
import { askQuestions } from "./after-trial";
import type { StudyPage } from "./page";
import { loadTrial, stepRowsOf } from "./resume";
import { fail, show } from "./screens";

declare global {
  interface Window {
    /** The trial being played, for tools and simulated participants (its seat's operations). */
    nopaTrialGame?: PlayedGame<AnyView>;
  }
}

/** The trial being played: its plan, its game and the runner that plays it on the page. */
export class TrialPlay {
  constructor(
    private readonly page: StudyPage,
    private readonly t: TrialPlan,
    private readonly game: PlayedGame<AnyView>,
    readonly runner: TrialRunner<AnyView>,
  ) {}

  /** Plays the participant's choice; the trial's end moves on to the questions. */
  async choose(c: Choice): Promise<void> {
    await this.go(() => this.runner.choose(c));
  }

  /** Plays a step of the trial (a choice, or the steps that need none); its end moves on to the questions. */
  async go(play: () => Promise<{ end: string } | null>): Promise<void> {
    try {
      const walk = await play();
      if (walk?.end === "finished") await this.end();
    } catch (e) {
      this.page.view.status.textContent = `Something went wrong: ${message(e)}. Reload the page to go on where you stopped.`;
    }
  }

  /** Ends the trial: no more input, the progress at its questions, which come after a pause. */
  async end(): Promise<void> {
    const page = this.page;
    this.runner.stop();
    const v = this.runner.view;
    page.view.status.textContent = v.success ? `Task complete in ${v.step} steps.` : `The ${v.max_steps} steps are up.`;
    if (page.study.progress.stage !== "questions") await page.saveProgress({ ...page.study.progress, stage: "questions", trialEndedAt: Date.now() });
    page.trial = null;
    page.finished = { trial: this.t.trial_index, game: this.game };
    await new Promise((res) => setTimeout(res, 600));
    await askQuestions(page, this.t);
  }
}

/** Stores a step's row; the last step moves the participant on to the questions in the same transaction. */
async function storeStep(page: StudyPage, step: StepRow, v: View | HelperView): Promise<void> {
  const pr = page.study.progress;
  const row: Row = { trial_type: "nopa-step", ...step };
  await page.store(row, v.finished ? { ...pr, stage: "questions", trialEndedAt: Date.now() } : undefined);
  page.state.played.push({ trial: row.trial_index, step: row.step, hash: row.hash });
}

/**
 * The time since the last stored row of trial `t`, the page having been away (closed,
 * crashed) meanwhile; added to the progress's time away.
 */
async function keepAway(page: StudyPage, t: TrialPlan): Promise<number> {
  const s = page.study;
  const steps = stepRowsOf(await s.db.rowsOf(s.progress.study, s.progress.participant), t.trial_index);
  const lastAt = s.progress.trialStartedAt + (s.progress.awayMs ?? 0) + (steps[steps.length - 1]?.time_elapsed ?? 0);
  const awayMs = Math.max(0, Date.now() - lastAt);
  await page.saveProgress({ ...s.progress, awayMs: (s.progress.awayMs ?? 0) + awayMs });
  return awayMs;
}

/**
 * Plays trial `t`; `resuming` when the page opened on a trial already started (a reload,
 * a crash): the time since the last stored row is away time, kept out of `rt` and
 * `time_elapsed` and written on the first row played now.
 */
export async function playTrial(page: StudyPage, t: TrialPlan, resuming: boolean): Promise<void> {
  const { state, view } = page;
  const s = page.study;
  const helper = t.role === "helper";
  view.namePartner(t.partner, helper);
  view.setAlone(!helper && t.helper === "none");
  byId("s-loading").textContent = "Getting the episode ready…";
  show(state, "s-loading");
  let loaded: { game: PlayedGame<AnyView>; replayed: number };
  try {
    loaded = await loadTrial(page.nw, s, t);
  } catch (e) {
    fail(state, `This trial could not be restored: ${message(e)}. Your data so far are kept in this browser.`);
    return;
  }
  const v = loaded.game.lastView;
  state.resumed = loaded.replayed ? loaded.replayed : state.resumed;
  const awayMs = resuming ? await keepAway(page, t) : 0;
  show(state, "s-trial");
  chooseLayout(v, view.planBox);
  view.plan.draw(v, planSize(view.planBox));
  const seat = (helper ? HELPER_SEAT : MAIN_SEAT) as TrialSeat<AnyView>;
  const runner = trialRunner(page, t, loaded.game, seat, resuming ? { awayMs } : null);
  const play = new TrialPlay(page, t, loaded.game, runner);
  page.trial = play;
  window.nopaTrialGame = loaded.game;
  runner.draw(v);
  if (helper && t.guess && !v.finished && !(await guessBox(page, loaded.game as SeatGame, runner as TrialRunner<HelperView>))) return;
  if (v.finished) return play.end();
  view.status.textContent = loaded.replayed
    ? `Welcome back: you are at step ${v.step}. Go on where you stopped.`
    : helper
      ? `${view.plan.names.partner} starts; watch what it does, then click to help.`
      : seat.turn;
  await play.go(() => runner.start());
}

/** The runner of trial `t` on the page's screen, its rows stored by the page, what it draws told to tools. */
function trialRunner(page: StudyPage, t: TrialPlan, game: PlayedGame<AnyView>, seat: TrialSeat<AnyView>, resumed: Resumed | null): TrialRunner<AnyView> {
  const { state, view } = page;
  const pr = page.study.progress;
  return new TrialRunner<AnyView>({
    game,
    seat,
    startedAt: pr.trialStartedAt,
    awayMs: pr.awayMs ?? 0,
    resumed,
    screen: { view, menu: page.menu, belief: null },
    stepMs: STEP_MS,
    store: (row, after) => storeStep(page, row, after),
    onAccepting: (on) => (state.accepting = on),
    onDraw: (d) => {
      window.nopaReplies = (window.nopaReplies ?? 0) + 1;
      state.step = d.step;
      state.hash = d.hash;
      state.trial = t.trial_index;
    },
  });
}

/**
 * Mounts the guess box of a helper-role trial (with the guesses stored before a reload);
 * each guess is stored with the progress before the next input. False when it could not be
 * set up (the error is on screen).
 */
async function guessBox(page: StudyPage, game: SeatGame, runner: TrialRunner<HelperView>): Promise<boolean> {
  const s = page.study;
  try {
    const box = await mountGuesses(page.view, game, runner, (g) => page.saveProgress({ ...s.progress, guesses: [...(s.progress.guesses ?? []), g] }), s.progress.guesses ?? []);
    runner.onTaking = (on) => box.setEnabled(on);
    box.setEnabled(runner.accepting);
    return true;
  } catch (e) {
    fail(page.state, `The guess box could not be set up: ${message(e)}. Your data so far are kept in this browser.`);
    return false;
  }
}
