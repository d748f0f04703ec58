/**
 * One O-WAH trial inside jsPsych: the page's worker lent to it (the helper thinks there,
 * never on the page's thread), the trial screen of the experiment mode drawn on a stage
 * of its own in jsPsych's display element (or nothing, for data-only simulation), the
 * participant's choices, and one {@link StepRow} per step handed to `on_step` and awaited
 * before the next input.
 *
 * @module
 */
import type { Choice, Entity, HelperKind, HelperSuggestion, HelperView, StepRow, Suggestion, TrialData, TrialPlan } from "../core/types";
import { message } from "../core/text";
import { TrialRunner } from "../trial/runner";
import { HELPER_SEAT, MAIN_SEAT, WAIT_CHOICE, type TrialSeat } from "../trial/seat";
import type { WalkEnd } from "../trial/walk";
import { mountGuesses, toScore, type KeptGuess } from "../trial/guesses";
import type { AnyView, MainGame, NopaWorker, PlayedGame, SeatGame } from "../worker/client";
import { startWorker, stylesheetUrl } from "./files";
import { handOver, type Failure } from "./hand-over";
import { leaseWorker, type WorkerLease } from "./page-worker";
import { retryPause } from "./retry-pause";
import { mountScreen, showLoading, type Screen } from "./screen";
import type { RunSettings } from "./settings";
import { openStage, showError, type Stage } from "./stage";

/** What the plugin writes to jsPsych's data for one trial (`info.data`): made in Rust (`TrialData`, src/study/trial.rs). */
export type OwahData = TrialData;

/** The trial was ended from outside (jsPsych's `finishTrial`, `abortExperiment`): nothing more is played or stored. */
export class TrialEnded extends Error {
  constructor() {
    super("jsPsychOwah: the trial was ended by jsPsych");
  }
}

const pause = (ms: number) => new Promise<void>((res) => setTimeout(res, ms));

/** A running trial. {@link OwahRun.start} it, await {@link done}; always {@link destroy} it. */
export class OwahRun {
  /** Resolves with the trial's data once the episode is over; rejects if it cannot go on. */
  readonly done: Promise<OwahData>;
  private finish!: (d: OwahData) => void;
  private fail!: (e: Error) => void;
  /** Whether the run came to an end of its own (its data, or a failure), not ended from outside. */
  private settled = false;
  private readonly abort = new AbortController();
  private readonly nw: NopaWorker;
  private stage: Stage | null = null;
  private screen: Screen | null = null;
  private game: PlayedGame<AnyView> | null = null;
  /** The same game, by its seat: the main agent's (`suggest`) or the helper's (guesses, the simulated helper). */
  private mainGame: MainGame | null = null;
  private seatGame: SeatGame | null = null;
  private plan: TrialPlan | null = null;
  private runner: TrialRunner<AnyView> | null = null;
  /** How many step rows were made (Rust keeps them for the data). */
  private made = 0;
  /** The helper seat's goal guesses so far (`guess: true`), scored into the data at the end. */
  private readonly guesses: KeptGuess[] = [];
  /** How many of the rows made `on_step` has taken, in order. */
  private handed = 0;
  private menuWaiters: ((menu: HTMLElement | null) => void)[] = [];
  private destroyed = false;
  private observer: MutationObserver | null = null;

  private constructor(
    private readonly s: RunSettings,
    private readonly lease: WorkerLease,
  ) {
    this.nw = lease.worker;
    this.done = new Promise((res, rej) => {
      this.finish = (d) => {
        this.settled = true;
        res(d);
      };
      this.fail = (e) => {
        this.settled = true;
        rej(e);
      };
    });
    this.done.catch(() => undefined);
  }

  /**
   * Checks the parameters (in Rust, in the worker), starts the episode and, with a
   * display, draws it. Rejects with "jsPsychOwah: parameter 'NAME': why" on a bad one.
   */
  static async start(s: RunSettings): Promise<OwahRun> {
    const run = new OwahRun(s, leaseWorker(startWorker));
    try {
      await run.begin();
      return run;
    } catch (e) {
      const ended = run.destroyed;
      // A bad parameter is no fault of the worker: it stays for the next trial.
      run.settled = true;
      run.destroy();
      if (ended) throw new TrialEnded();
      if (s.display) showError(s.display, e);
      throw e instanceof Error ? e : new Error(message(e));
    }
  }

  /** Opens the stage, gets the plan, starts the game in its seat, draws it and starts play. */
  private async begin(): Promise<void> {
    const s = this.s;
    if (s.display) {
      this.stage = openStage(s.display, stylesheetUrl());
      showLoading(this.stage);
      this.watch(s.display, this.stage.host);
    }
    await Promise.all([this.nw.ready, this.stage?.styled]);
    this.check();
    const plan = await this.nw.trialPlan(s.params, s.trialIndex);
    this.check();
    this.plan = plan;
    const owner = { study: s.study, participant: s.participant, session: s.session };
    if (plan.role === "helper") this.game = this.seatGame = await this.nw.seat.forTrial(plan, owner);
    else this.game = this.mainGame = await this.nw.main.forTrial(plan, owner);
    this.check();
    if (this.stage) this.screen = await this.mount(this.stage, plan, this.game);
    this.check();
    const runner = (this.runner = this.newRunner(this.game, plan));
    runner.draw(this.game.lastView);
    if (this.seatGame && plan.guess && this.screen) await this.mountGuessBox(this.seatGame, runner as TrialRunner<HelperView>, this.screen);
    // The helper seat's warm-up plays by itself; then (in either seat) input is taken.
    void this.play(() => runner.start());
  }

  /** Ends this run if jsPsych empties its display element (the trial was ended from outside). */
  private watch(display: HTMLElement, mine: HTMLElement): void {
    this.observer = new MutationObserver(() => {
      if (!mine.isConnected) this.destroy();
    });
    this.observer.observe(display, { childList: true });
  }

  /** Throws {@link TrialEnded} once the run is destroyed (checked after each await). */
  private check(): void {
    if (this.destroyed) throw new TrialEnded();
  }

  /** The trial's screen on the stage, its input going to this run. */
  private mount(stage: Stage, plan: TrialPlan, game: PlayedGame<AnyView>): Promise<Screen> {
    const helperName = async () => {
      const meta = await this.nw.meta();
      this.check();
      return meta.helpers.find((h) => h.kind === plan.helper)?.label ?? plan.helper;
    };
    const input = {
      helperName: this.s.showHelperName ? helperName : null,
      choose: (c: Choice) => void this.choose(c),
      open: (entity: Entity, anchor: DOMRect) => void this.openMenu(entity, anchor),
      wait: () => this.wait(),
    };
    return mountScreen(stage, plan, game.lastView, this.s, input, this.abort.signal);
  }

  /** The runner of the trial's seat: it draws on the screen (if any) and hands each row to {@link keep}. */
  private newRunner(game: PlayedGame<AnyView>, plan: TrialPlan): TrialRunner<AnyView> {
    const host = this.stage?.host;
    return new TrialRunner<AnyView>({
      game,
      seat: (plan.role === "helper" ? HELPER_SEAT : MAIN_SEAT) as TrialSeat<AnyView>,
      startedAt: Date.now(),
      screen: this.screen?.trial ?? null,
      stepMs: this.s.stepMs,
      store: (row) => this.keep(row),
      onAccepting: (on) => {
        if (host) host.dataset.accepting = String(on);
      },
      onDraw: (v) => {
        if (host) host.dataset.step = String(v.step);
      },
      stopped: () => this.destroyed,
    });
  }

  /** The helper seat's guess box (`guess: true`): each guess goes to `on_guess`, then is kept for the data. */
  private async mountGuessBox(game: SeatGame, runner: TrialRunner<HelperView>, screen: Screen): Promise<void> {
    const s = this.s;
    const box = await mountGuesses(screen.trial.view, game, runner, async (g) => {
      // Handed over first: a guess the page's store refused is not kept as saved.
      await s.onGuess?.({ study: s.study, participant: s.participant, session: s.session, trial_index: s.trialIndex, ...g });
      this.guesses.push(g);
    }, []);
    this.check();
    runner.onTaking = (on) => box.setEnabled(on);
    box.setEnabled(false);
  }

  /** Wait in the helper seat (its button, W): a step passes. */
  wait(): void {
    if (!this.runner?.accepting) return;
    this.screen?.trial.menu.close(false);
    void this.choose(WAIT_CHOICE);
  }

  /** The helper seat's Wait button (for simulated clicks), or `null`. */
  waitButton(): HTMLButtonElement | null {
    return this.screen?.trial.view.wait ?? null;
  }

  /** The plan's rollout seed (a simulated helper is seeded with it). */
  get rolloutSeed(): number {
    return this.plan?.rollout_seed ?? 0;
  }

  /** Whether the next input is taken now. */
  get isAccepting(): boolean {
    return this.runner?.accepting ?? false;
  }

  /** The view as of the last reply. */
  get lastView(): AnyView {
    return this.runner?.view ?? this.game!.lastView;
  }

  /** Resolves when the trial takes the next input (at once if it does now). */
  whenAccepting(): Promise<void> {
    return this.runner!.whenAccepting();
  }

  /** A helper policy's next move in the helper seat (the entity to click, absent for Wait, and the choice), or `null` once over. */
  simulatedHelper(kind: HelperKind, seed: number, epsilon = 0): Promise<HelperSuggestion | null> {
    if (!this.seatGame) return Promise.reject(new Error("simulatedHelper: not in the helper seat"));
    return this.seatGame.simulatedHelper(kind, seed, epsilon);
  }

  /** The built-in planner's next move as the main agent: the entity to click and the menu choice there. */
  suggest(seed: number): Promise<Suggestion | null> {
    return this.mainGame ? this.mainGame.suggest(seed) : Promise.resolve(null);
  }

  /** The plan element of an entity (for simulated clicks). */
  element(entity: Entity): Element | null {
    return this.runner?.element(entity) ?? null;
  }

  /** Resolves with the menu's element after the next click on an entity (`null`: no menu opened). */
  whenMenuOpen(): Promise<HTMLElement | null> {
    return new Promise((res) => this.menuWaiters.push(res));
  }

  /** Ends the trial with an error (a simulated participant that cannot go on). */
  abandon(e: Error): void {
    this.runner?.stop();
    this.fail(e);
  }

  private async openMenu(entity: Entity, anchor: DOMRect): Promise<void> {
    let opened: HTMLElement | null = null;
    try {
      if (this.runner && !this.destroyed) opened = await this.runner.open(entity, anchor);
    } finally {
      // A simulated click waits for this: it learns at once whether a menu opened.
      for (const w of this.menuWaiters.splice(0)) w(opened);
    }
  }

  /** Plays the choice and the rest of its walk, handing each step's row to `on_step` first. */
  async choose(c: Choice): Promise<void> {
    const runner = this.runner;
    if (!runner) return;
    await this.play(() => runner.choose(c));
  }

  /** Plays steps (a choice, or those that need no input); the episode's end ends the trial, a failure fails it. */
  private async play(steps: () => Promise<WalkEnd<AnyView> | null>): Promise<void> {
    try {
      const walk = await steps();
      if (walk?.end === "finished") return this.end(walk.view);
    } catch (e) {
      if (this.destroyed) return;
      const status = this.screen?.trial.view.status;
      if (status) status.textContent = `The trial cannot go on: ${message(e)}`;
      this.fail(e instanceof Error ? e : new Error(message(e)));
    }
  }

  /**
   * The data of a trial that stopped early (made in Rust): the steps played so far (those
   * `on_step` did not take among them, named in `unsaved_steps`), the state they reached, and
   * why; a helper-seat trial's guesses unscored and no recording (it holds the goal). `null`
   * when the worker cannot be asked (it failed): the rows went to `on_step`, the error is thrown.
   */
  async failedData(e: unknown): Promise<OwahData | null> {
    if (!this.plan || !this.game || !this.nw.alive) return null;
    return this.game.trialData(this.handed, message(e), toScore(this.guesses)).catch(() => null);
  }

  /** Hands the row to `on_step` and waits until it takes it (retried; see hand-over.ts). */
  private async keep(row: StepRow): Promise<void> {
    this.made += 1;
    const wait = (f: Failure) => retryPause(f, this.screen?.trial.view.status ?? null, this.abort.signal, () => this.destroyed);
    if (await handOver(row, this.s.onStep, wait, () => this.destroyed)) this.handed = this.made;
  }

  private async end(v: AnyView): Promise<void> {
    // Made in Rust, the guesses scored now the trial is over (the F1 derives from the goal).
    const data = await this.game!.trialData(this.handed, null, toScore(this.guesses));
    if (this.destroyed) return;
    if (this.screen) {
      this.screen.trial.view.status.textContent = v.success ? `Task complete in ${v.step} steps.` : `The ${v.max_steps} steps are up.`;
      await pause(800);
    }
    if (!this.destroyed) this.finish(data);
  }

  /** Whether this run was stopped (by its end, or by jsPsych ending the trial). */
  get isDestroyed(): boolean {
    return this.destroyed;
  }

  /**
   * Removes the document listeners and gives the worker back (idempotent). Before the
   * trial's end (jsPsych ended it) `done` rejects with {@link TrialEnded}, and the worker
   * is stopped, whatever it was computing; after its end, it waits for the next trial.
   */
  destroy(): void {
    if (this.destroyed) return;
    const fromOutside = !this.settled;
    if (fromOutside) this.fail(new TrialEnded());
    this.destroyed = true;
    this.observer?.disconnect();
    for (const w of this.menuWaiters.splice(0)) w(null);
    this.runner?.stop();
    this.abort.abort();
    this.screen = null;
    // Its memory back until the next trial's game replaces it.
    if (!fromOutside && this.nw.alive) void this.game?.free().catch(() => undefined);
    this.lease.release(fromOutside);
  }
}
